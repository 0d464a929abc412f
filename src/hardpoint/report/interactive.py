"""Interactive report figures (plotly). The only module that imports plotly.

Every function takes result objects or plain arrays and returns a ``plotly`` Figure; the
report templates embed them. Colours, labels and panels come from :mod:`hardpoint.palette`,
the same definitions the PNG twins in :mod:`hardpoint.plotting` use. No maths and no file
I/O here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from hardpoint import palette
from hardpoint.arrays import FloatArray
from hardpoint.kinematics.outline import PoseOutline
from hardpoint.kinematics.sweep import Sweep
from hardpoint.optim.robust_report import RobustComparison
from hardpoint.palette import Series
from hardpoint.plotting.bands import Band, data_range, range_levels

LAYOUT = {"template": "plotly_white", "margin": {"l": 60, "r": 20, "t": 60, "b": 50}}
_DASH = {"solid": "solid", "dash": "dash", "dot": "dot", "dashdot": "dashdot"}


def _rgba(color: str, alpha: float) -> str:
    r, g, b = (int(color[k:k + 2], 16) for k in (1, 3, 5))
    return f"rgba({r},{g},{b},{alpha})"


# ------------------------------------------------------------------------- travel curves
def travel_curves(sweeps: Sequence[Sweep], series: Sequence[Series], *,
                  panels: Sequence[tuple[str, str]] = palette.TRAVEL_PANELS,
                  bands: Sequence[Band] = (), operating_range_mm: tuple[float, float] | None
                  = None, title: str = "Through the stroke", cols: int = 3) -> go.Figure:
    """Metrics against wheel travel, one panel per metric, one line per design.

    Parameters
    ----------
    sweeps : sequence of Sweep
        Single-corner sweeps, one per design.
    series : sequence of Series
        How each design is drawn (same length as ``sweeps``).
    panels : sequence of (metric, axis label)
    bands : sequence of Band
        Constraint and guard bands; each drawn in the panel of its metric.
    operating_range_mm : (lo, hi), optional
        Travel range of the drive, shaded in every panel.
    """
    cols = min(cols, len(panels))
    rows = (len(panels) + cols - 1) // cols
    fig = make_subplots(rows=rows, cols=cols, subplot_titles=[lab for _, lab in panels],
                        horizontal_spacing=0.07, vertical_spacing=0.28 / rows)
    shown: set[str] = set()
    for k, (metric, label) in enumerate(panels):
        r, c = k // cols + 1, k % cols + 1
        if operating_range_mm is not None:
            fig.add_vrect(x0=operating_range_mm[0], x1=operating_range_mm[1], row=r, col=c,
                          fillcolor=palette.OPERATING_RANGE, opacity=0.25, line_width=0)
        for sw, s in zip(sweeps, series, strict=True):
            fig.add_trace(go.Scatter(
                x=sw.travel_mm, y=getattr(sw, metric), mode="lines", name=s.label,
                legendgroup=s.key, showlegend=s.key not in shown,
                line={"color": s.color, "dash": _DASH[s.dash], "width": 2},
                hovertemplate=f"travel %{{x:.1f}} mm<br>{label}: %{{y:.4f}}"
                              f"<extra>{s.label}</extra>"), row=r, col=c)
            shown.add(s.key)
        for b in bands:
            if b.metric != metric:
                continue
            color = palette.CONSTRAINT_BAND if b.kind == "constraint" else palette.GUARD_BAND
            lo, hi = data_range(sweeps, metric)
            x, y = b.polygon(lo, hi)
            fig.add_trace(go.Scatter(
                x=x, y=y, mode="lines", name=b.label, legendgroup=b.label,
                showlegend=False, fill="toself", fillcolor=_rgba(color, palette.BAND_ALPHA),
                line={"color": color, "width": 1},
                hovertemplate=f"{b.label}<extra>{b.kind}</extra>"), row=r, col=c)
        fig.update_xaxes(title_text="travel, mm (jounce +)", row=r, col=c,
                         title_standoff=2)
    height = 300 * rows
    fig.update_layout(title={"text": title, "y": 1.0, "yanchor": "top", "pad": {"t": 12}},
                      height=height,
                      legend={"orientation": "h", "yanchor": "bottom", "x": 0.0,
                              "y": 1.0 + 36.0 / (height - 180)}, **LAYOUT)
    fig.update_layout(margin={"t": 130})
    return fig


def wear_curves(curves: Mapping[str, tuple[FloatArray, FloatArray]],
                ranges: Sequence[tuple[Series, float, float]], *, title: str, x_title: str
                ) -> go.Figure:
    """Wear work against one angle, with the range each design sweeps below the curve.

    Parameters
    ----------
    curves : {label: (angle_deg, wear_nmm)}
    ranges : sequence of (Series, lo_deg, hi_deg)
        The angle range each design covers over the stroke, drawn as a bar in a band of its
        own below the curve (rows of :func:`hardpoint.plotting.bands.range_levels`).
    """
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.8, 0.2],
                        vertical_spacing=0.05)
    for label, (x, y) in curves.items():
        fig.add_trace(go.Scatter(x=x, y=y, mode="lines", name=label,
                                 line={"color": palette.NEUTRAL, "width": 2}), row=1, col=1)
    levels = range_levels(len(ranges))
    for (s, lo, hi), level in zip(ranges, levels, strict=True):
        fig.add_trace(go.Scatter(x=[lo, hi], y=[level, level], mode="lines+markers",
                                 name=f"{s.label}: {lo:+.2f} .. {hi:+.2f} deg",
                                 line={"color": s.color, "width": 6}), row=2, col=1)
    fig.update_layout(title=title, height=460, **LAYOUT)
    fig.update_yaxes(title_text="wear work per contact passage, N·mm", rangemode="tozero",
                     row=1, col=1)
    fig.update_yaxes(tickvals=levels, ticktext=[s.label for s, _, _ in ranges],
                     range=[-0.5, len(ranges) - 0.5], title_text="range over the stroke",
                     row=2, col=1)
    fig.update_xaxes(title_text=x_title, row=2, col=1)
    return fig


# ------------------------------------------------------------------------------- tables
def heatmap(z: FloatArray, rows: Sequence[str], cols: Sequence[str], *, title: str,
            selected_rows: Sequence[bool], threshold: float) -> go.Figure:
    """Variables (rows) by responses (columns) heatmap of shares, %, selected rows marked."""
    z = np.asarray(z, dtype=float)
    text = [[f"{v:.1f}" for v in row] for row in z]
    labels = [f"{'▶ ' if sel else ''}{name}" for name, sel in zip(rows, selected_rows,
                                                                   strict=True)]
    fig = go.Figure(go.Heatmap(
        z=z, x=list(cols), y=labels, colorscale=palette.HEATMAP_SCALE, text=text,
        texttemplate="%{text}", zmin=0.0, colorbar={"title": "share, %"},
        hovertemplate="%{y} → %{x}: %{z:.2f} %<extra></extra>"))
    fig.update_layout(title=title + f" (▶ selected: share > {threshold:g} % for a selection "
                                    "response)", height=max(420, 24 * len(rows) + 160),
                      yaxis={"autorange": "reversed"}, **LAYOUT)
    fig.update_layout(margin={"l": 170})
    return fig


def pareto_chart(f1: FloatArray, f2: FloatArray, feasible: npt.NDArray[np.bool_],
                 chosen: npt.NDArray[np.bool_], baseline: tuple[float, float], *,
                 x_title: str, y_title: str, hover: Sequence[str]) -> go.Figure:
    """The Pareto set in the objective plane: feasible filled, infeasible hollow."""
    fig = go.Figure()
    for mask, name, symbol, color in (
            (feasible, "Pareto, feasible", "circle", palette.FEASIBLE),
            (~feasible, "Pareto, infeasible", "circle-open", palette.INFEASIBLE)):
        fig.add_trace(go.Scatter(x=f1[mask], y=f2[mask], mode="markers", name=name,
                                 text=[h for h, m in zip(hover, mask, strict=True) if m],
                                 hovertemplate="%{text}<extra></extra>",
                                 marker={"symbol": symbol, "color": color, "size": 8}))
    ch = palette.DESIGNS["chosen"]
    fig.add_trace(go.Scatter(x=f1[chosen], y=f2[chosen], mode="markers", name="chosen",
                             marker={"symbol": "diamond", "color": ch.color, "size": 14,
                                     "line": {"color": "black", "width": 1}}))
    b = palette.DESIGNS["baseline"]
    fig.add_trace(go.Scatter(x=[baseline[0]], y=[baseline[1]], mode="markers",
                             name="baseline", marker={"symbol": "star", "color": b.color,
                                                      "size": 16}))
    fig.update_layout(title="Pareto front (every design re-simulated exactly)",
                      xaxis_title=x_title, yaxis_title=y_title, height=460, **LAYOUT)
    return fig


# ----------------------------------------------------------------------------- 3-D corner
_MEMBER_WIDTH = {"steering axis": 3, "knuckle": 6, "spring/damper": 8}
CAMERAS: dict[str, dict[str, dict[str, float]]] = {
    "iso": {"eye": {"x": -1.5, "y": -1.6, "z": 0.9}, "up": {"x": 0, "y": 0, "z": 1}},
    "front": {"eye": {"x": -2.4, "y": 0.0, "z": 0.0}, "up": {"x": 0, "y": 0, "z": 1}},
    "side": {"eye": {"x": 0.0, "y": -2.4, "z": 0.0}, "up": {"x": 0, "y": 0, "z": 1}},
    "top": {"eye": {"x": 0.0, "y": 0.0, "z": 2.6}, "up": {"x": -1, "y": 0, "z": 0}},
}
"""Camera presets of the 3-D view (front: looking rearward along +x)."""


def _pose_traces(pose: PoseOutline, s: Series, ground_z: float, view_y: tuple[float, float],
                 *, itemised: bool) -> list[go.Scatter3d | go.Mesh3d]:
    """The traces of one design at one pose, in a fixed order (frames update them).

    With ``itemised`` every member has its own legend entry (the baseline); otherwise the
    design has one entry that shows or hides all of it.
    """
    traces: list[go.Scatter3d | go.Mesh3d] = []
    group = {"legendgroup": s.key, "opacity": s.opacity}

    def legend(name: str, first: bool = False) -> dict[str, object]:
        if itemised:
            return {"name": name, "showlegend": True,
                    "legendgrouptitle": {"text": s.label}}
        return {"name": s.label if first else name, "showlegend": first}

    for k, (member, p) in enumerate(pose.members.items()):
        traces.append(go.Scatter3d(
            x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="lines", **group, **legend(member, k == 0),
            line={"color": palette.MEMBERS[member], "width": _MEMBER_WIDTH.get(member, 7)},
            hovertemplate=f"{member}<extra>{s.label}</extra>"))
    names = list(pose.points)
    pts = np.array([pose.points[n] for n in names])
    traces.append(go.Scatter3d(
        x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], mode="markers", **group,
        **legend("hardpoints"), text=names, marker={"size": 3, "color": s.color},
        hovertemplate="%{text}<br>x %{x:.3f}<br>y %{y:.3f}<br>z %{z:.3f} mm"
                      f"<extra>{s.label}</extra>"))
    ring = np.vstack([pose.tyre_inner, pose.tyre_outer])
    n = pose.tyre_inner.shape[0]
    i = np.r_[np.arange(n - 1), np.arange(n - 1)]
    j = np.r_[np.arange(1, n), n + np.arange(n - 1)]
    k = np.r_[n + np.arange(n - 1), n + np.arange(1, n)]
    traces.append(go.Mesh3d(x=ring[:, 0], y=ring[:, 1], z=ring[:, 2], i=i, j=j, k=k,
                            color=palette.MEMBERS["tyre"], legendgroup=s.key,
                            opacity=0.3 * s.opacity, **legend("wheel and tyre"),
                            lighting={"ambient": 1.0, "diffuse": 0.0, "specular": 0.0},
                            flatshading=True, hoverinfo="skip"))
    traces.append(go.Scatter3d(
        x=pose.patch[:, 0], y=pose.patch[:, 1], z=pose.patch[:, 2], mode="lines",
        surfaceaxis=2, surfacecolor=palette.MEMBERS["contact patch"], **group,
        **legend("contact patch"), line={"color": palette.MEMBERS["contact patch"], "width": 4},
        hovertemplate="contact patch<extra>" + s.label + "</extra>"))
    ic, rc, contact = pose.instant_centre, pose.roll_centre, pose.contact
    on_view = bool(np.all(np.isfinite(ic))) and view_y[0] <= ic[1] <= view_y[1]
    line = np.array([contact, rc])
    traces.append(go.Scatter3d(
        x=line[:, 0], y=line[:, 1], z=line[:, 2], mode="lines+markers", **group,
        **legend("roll centre"), line={"color": palette.MEMBERS["roll centre"], "width": 2,
                                       "dash": "dash"},
        marker={"size": [0, 6], "color": palette.MEMBERS["roll centre"]},
        hovertemplate=f"roll centre, height {rc[2] - ground_z:.1f} mm above ground"
                      f"<extra>{s.label}</extra>"))
    ic_draw = ic if on_view else np.full(3, np.nan)
    ic_y = f"{ic[1]:.0f}" if np.isfinite(ic[1]) else "∞"
    traces.append(go.Scatter3d(
        x=[ic_draw[0]], y=[ic_draw[1]], z=[ic_draw[2]], mode="markers", **group,
        **legend("instant centre" + ("" if on_view else f" (off view, y {ic_y} mm)")),
        marker={"size": 6, "symbol": "diamond", "color": palette.MEMBERS["instant centre"]},
        hovertemplate="front-view instant centre<extra>" + s.label + "</extra>"))
    return traces


def corner_3d(designs: Sequence[tuple[Series, Sequence[PoseOutline]]], *,
              start_index: int, title: str = "Corner geometry through the stroke"
              ) -> go.Figure:
    """3-D view of the designs with a travel slider over the solved poses.

    Parameters
    ----------
    designs : sequence of (Series, poses)
        Each design's poses at the same travel samples (from
        :func:`hardpoint.kinematics.outline.pose_outlines`).
    start_index : int
        Pose shown first (the design position).
    """
    poses0 = [p for _, poses in designs for p in poses]
    ground_z = float(min(p.contact[2] for p in poses0))
    ys = np.array([p.points[n][1] for p in poses0 for n in p.points])
    pad = 150.0
    view_y = (float(ys.min() - pad), float(ys.max() + pad))
    travels = [p.travel_mm for p in designs[0][1]]

    def traces_at(k: int) -> list[go.Scatter3d | go.Mesh3d]:
        return [t for n, (s, poses) in enumerate(designs)
                for t in _pose_traces(poses[k], s, ground_z, view_y, itemised=n == 0)]

    data = traces_at(start_index)
    xs = np.array([p.points[n][0] for p in poses0 for n in p.points])
    x0, x1 = float(xs.min() - pad), float(xs.max() + pad)
    data.append(go.Mesh3d(x=[x0, x1, x1, x0], y=[view_y[0], view_y[0], view_y[1], view_y[1]],
                          z=[ground_z] * 4, i=[0, 0], j=[1, 2], k=[2, 3],
                          color=palette.MEMBERS["ground"], opacity=0.35, name="ground",
                          showlegend=True, hoverinfo="skip"))
    n_moving = len(data) - 1
    frames = [go.Frame(name=f"{t:+.0f}", data=traces_at(k), traces=list(range(n_moving)))
              for k, t in enumerate(travels)]
    steps = [{"label": f"{t:+.0f}", "method": "animate",
              "args": [[f"{t:+.0f}"], {"mode": "immediate", "frame": {"duration": 0,
                                                                      "redraw": True},
                                       "transition": {"duration": 0}}]} for t in travels]
    buttons = [{"label": name, "method": "relayout", "args": [{"scene.camera": cam}]}
               for name, cam in CAMERAS.items()]
    fig = go.Figure(data=data, frames=frames)
    fig.update_layout(
        title=title, height=720, showlegend=True,
        legend={"groupclick": "togglegroup", "font": {"size": 11}},
        scene={"xaxis_title": "x, mm (rearward)", "yaxis_title": "y, mm (right)",
               "zaxis_title": "z, mm (up)", "aspectmode": "data",
               "camera": CAMERAS["iso"]},
        sliders=[{"active": start_index, "currentvalue": {"prefix": "wheel travel, mm: "},
                  "pad": {"t": 10}, "steps": steps}],
        updatemenus=[{"type": "buttons", "direction": "right", "x": 0.0, "y": 1.06,
                      "xanchor": "left", "buttons": buttons, "showactive": True}],
        template="plotly_white", margin={"l": 0, "r": 0, "t": 80, "b": 0})
    return fig


# ----------------------------------------------------------------------- robust bands
def robust_bands(doc: RobustComparison, *, title: str) -> go.Figure:
    """Camber and toe against travel of every design of a nominal-against-robust
    comparison: its drawn curve and the 5-95 % band of its built corners (top), and the
    5-95 % band as a deviation from the drawn curve (bottom); the same series as
    :func:`hardpoint.plotting.robust.robust_band_figure`."""
    from hardpoint.plotting.robust import BAND_PANELS, band_index, comparison_series

    t = np.asarray(doc.travel_mm)
    lo, hi = band_index(doc, 5.0), band_index(doc, 95.0)
    fig = make_subplots(rows=2, cols=2, shared_xaxes=True, vertical_spacing=0.1,
                        subplot_titles=[*(lab for _, lab in BAND_PANELS),
                                        *(f"built − drawn, {lab}" for _, lab in BAND_PANELS)])
    for col, (metric, label) in enumerate(BAND_PANELS, start=1):
        for d, s in zip(doc.designs, comparison_series(doc), strict=True):
            band, curve = d.band(metric), d.curve(metric)
            for row, ref in ((1, np.zeros_like(curve)), (2, curve)):
                fig.add_trace(go.Scatter(
                    x=np.concatenate([t, t[::-1]]),
                    y=np.concatenate([band[hi] - ref, (band[lo] - ref)[::-1]]),
                    fill="toself", fillcolor=_rgba(s.color, 0.22), mode="lines",
                    line={"width": 0}, legendgroup=s.key, showlegend=False,
                    hoverinfo="skip"), row=row, col=col)
                fig.add_trace(go.Scatter(
                    x=t, y=curve - ref if row == 1 else band[hi] - ref, mode="lines",
                    name=s.label, legendgroup=s.key, showlegend=row == 1 and col == 1,
                    line={"color": s.color, "dash": _DASH[s.dash], "width": 2 if row == 1
                          else 1},
                    hovertemplate=f"travel %{{x:.1f}} mm<br>{label}: %{{y:.4f}}"
                                  f"<extra>{s.label}{'' if row == 1 else ', 95 %'}</extra>"),
                    row=row, col=col)
        fig.update_xaxes(title_text="travel, mm (jounce +)", row=2, col=col)
    fig.update_layout(title=title, height=720, **LAYOUT)
    return fig
