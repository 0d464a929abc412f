"""The page's figures, built with :mod:`hardpoint.report.interactive`, and their fast updates.

A full figure is built when a corner is loaded; an edit only replaces the current design's
data in it (a Dash ``Patch``, sent as ``{trace index: {"y": [...]}}`` here so this module
stays free of Dash), which keeps each update to a few milliseconds.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import plotly.graph_objects as go

from hardpoint import palette
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.kinematics.outline import PoseOutline, pose_outlines
from hardpoint.kinematics.solver import Poses
from hardpoint.optim.constraints import ConstraintSet
from hardpoint.plotting.bands import constraint_bands
from hardpoint.report import interactive
from hardpoint.serve.evaluate import CURVE_METRICS, Evaluation
from hardpoint.tyre.wear import effect_curve

SERIES: tuple[palette.Series, palette.Series] = (palette.series("baseline"),
                                                 palette.series("chosen", "current"))
"""How the baseline and the current design are drawn."""

PANELS: tuple[tuple[str, str], ...] = tuple(
    next(p for p in palette.TRAVEL_PANELS if p[0] == m) for m in CURVE_METRICS)
"""The alignment panels: (metric, axis label), in :data:`CURVE_METRICS` order."""

WEAR_PANEL = (("wear_nmm", "wear work per contact passage, N·mm"),)

CAMERA_ZOOM_OUT = 1.5
"""How much farther the page's 3-D camera stands than the report's: the page's view is
narrower (the legend beside it), and at the report's distance the scene's left part and its
axis labels fell outside the plot."""

WEAR_STROKE_HEIGHT = 380
WEAR_STROKE_MARGIN_TOP = 110
WEAR_LEGEND_TOP_PX = 44
"""Top of the wear-stroke legend below the figure's top, px: under the title (which ends
about 35 px down), above the panel title."""


def jsonable(values: npt.ArrayLike) -> list[float | None]:
    """A float array as a JSON list, NaN as null (a gap in a plotly line)."""
    arr = np.asarray(values, dtype=np.float64).ravel()
    arr = np.where(np.isfinite(arr), arr, np.nan)
    return [None if v != v else v for v in arr.tolist()]


def _named(fig: go.Figure, label: str) -> tuple[int, ...]:
    return tuple(i for i, t in enumerate(fig.data) if t.name == label)


def alignment_figure(ev: Evaluation, constraints: ConstraintSet | None = None,
                     baseline_kpi_deg: float = 0.0) -> go.Figure:
    """Camber, toe, caster, KPI, trail, scrub radius and half-track change against travel,
    baseline and current design, with the bands of the constraints that bound one of them."""
    travel = ev.sweeps[0].travel_mm
    bands = [] if constraints is None else constraint_bands(
        [{"expression": c.expression, "lower": c.lower, "upper": c.upper, "unit": c.unit}
         for c in constraints], float(travel[0]), float(travel[-1]), baseline_kpi_deg)
    fig = interactive.travel_curves(list(ev.sweeps), list(SERIES), panels=PANELS, bands=bands,
                                    title="Through the stroke")
    fig.update_layout(uirevision="alignment")
    return fig


@functools.lru_cache(maxsize=4)
def current_traces(constraints: ConstraintSet | None = None) -> tuple[int, ...]:
    """Indices of the current design's traces in :func:`alignment_figure` drawn with the
    bands of ``constraints``, one per panel of :data:`PANELS` in order (read from a figure
    the builder made)."""
    from hardpoint.io.corner_file import load_preset
    from hardpoint.serve.evaluate import evaluate

    corner = load_preset("lunar-rover")
    found = _named(alignment_figure(evaluate(corner, corner.points), constraints),
                   SERIES[1].label)
    if len(found) != len(PANELS):
        raise RuntimeError("travel_curves no longer draws one line per sweep and panel")
    return found


def alignment_update(ev: Evaluation, constraints: ConstraintSet | None = None
                     ) -> dict[int, dict[str, list[float | None]]]:
    """The current design's curves for the traces of :func:`current_traces`."""
    sw = ev.sweeps[1]
    return {i: {"y": jsonable(getattr(sw, m))}
            for i, (m, _) in zip(current_traces(constraints), PANELS, strict=True)}


# ----------------------------------------------------------------------------- 3-D view
def _pose_at(poses: Poses, index: int) -> Poses:
    """The poses of one travel sample (the travel axis kept, of length 1)."""
    k = slice(index, index + 1)
    return dataclasses.replace(
        poses, travel_mm=poses.travel_mm[k], rack_mm=poses.rack_mm[k],
        lca_outer=poses.lca_outer[:, k], uca_outer=poses.uca_outer[:, k],
        tierod_outer=poses.tierod_outer[:, k], wheel_center=poses.wheel_center[:, k],
        lwr_strut_mount=poses.lwr_strut_mount[:, k], spin_axis=poses.spin_axis[:, k],
        lower_arm_angle_deg=poses.lower_arm_angle_deg[:, k], status=poses.status[:, k])


def posed_outline(baseline: Corner, points: FloatArray, ev: Evaluation, design: int,
           travel_index: int) -> PoseOutline | None:
    """The outline of design ``design`` (0 baseline, 1 current) at one travel sample, or
    None where it was not solved."""
    sw = ev.sweeps[design]
    if not bool(sw.ok[travel_index]):
        return None
    one = dataclasses.replace(sw, poses=_pose_at(sw.poses, travel_index))
    poses = pose_outlines(baseline.with_points(points), one,
                          tyre_width_mm=0.4 * baseline.wheel.loaded_radius_mm,
                          patch_half_length_mm=1e3 * float(ev.tyre.half_length_m()))
    return poses[0] if poses else None


def outline_parts(pose: PoseOutline) -> list[FloatArray]:
    """The coordinate arrays (n, 3), mm, the 3-D view draws of one pose: each member, the
    hardpoints, the tyre (both sidewall circles), the contact patch, the contact-to-roll-
    centre line."""
    return [*pose.members.values(), np.array(list(pose.points.values())),
            np.vstack([pose.tyre_inner, pose.tyre_outer]), pose.patch,
            np.array([pose.contact, pose.roll_centre])]


def _xyz(trace: Any) -> FloatArray:
    return np.column_stack([np.asarray(getattr(trace, a), dtype=float) for a in "xyz"])


@functools.lru_cache(maxsize=1)
def corner_traces() -> dict[tuple[int, int], int]:
    """Where :func:`hardpoint.report.interactive.corner_3d` draws each part of
    :func:`outline_parts` of each design: ``{(design, part): trace index}``, found by
    matching the traces of a figure of two distinct corners against their parts."""
    from hardpoint.io.corner_file import load_preset
    from hardpoint.serve.evaluate import evaluate

    corner = load_preset("lunar-rover")
    other = corner.points + np.array([7.0, -3.0, 5.0])
    ev = evaluate(corner, other)
    poses = [posed_outline(corner, p, ev, d, 120) for d, p in enumerate((corner.points, other))]
    fig = interactive.corner_3d([(SERIES[d], [p]) for d, p in enumerate(poses)
                                 if p is not None], start_index=0)
    found: dict[tuple[int, int], int] = {}
    for i, trace in enumerate(fig.data):
        xyz = _xyz(trace)
        for d, pose in enumerate(poses):
            for k, part in enumerate(outline_parts(pose) if pose is not None else []):
                if part.shape == xyz.shape and np.allclose(part, xyz, rtol=0, atol=1e-9):
                    found.setdefault((d, k), i)
    n_parts = len(outline_parts(poses[0])) if poses[0] is not None else 0
    if n_parts == 0 or len(found) != 2 * n_parts:
        raise RuntimeError("corner_3d no longer draws the members, points, tyre, patch and "
                           "roll-centre line of each design")
    return found


def corner_figure(baseline: Corner, current_points: FloatArray, ev: Evaluation) -> go.Figure:
    """3-D view of the baseline and the current design at the design position (members,
    tyre, contact patch, roll centre as the report draws them); :func:`corner_update` then
    poses it at other travels."""
    index = int(np.argmin(np.abs(ev.sweeps[0].travel_mm)))
    base = posed_outline(baseline, baseline.points, ev, 0, index)
    if base is None:
        fig = go.Figure()
        fig.update_layout(title="The baseline cannot assemble at its design position",
                          template="plotly_white")
        return fig
    # a current design that cannot sit at its design position is drawn there as the
    # baseline; corner_update then empties it
    current = posed_outline(baseline, current_points, ev, 1, index) or base
    fig = interactive.corner_3d([(SERIES[0], [base]), (SERIES[1], [current])], start_index=0)
    # one pose: the page's own travel slider chooses it, so the figure's slider goes
    fig.update_layout(sliders=[], height=600, uirevision="corner",
                      margin={"l": 8, "r": 0, "t": 80, "b": 0},
                      scene_camera=_zoomed_out(fig.layout.scene.camera.to_plotly_json()))
    for menu in fig.layout.updatemenus:
        menu.buttons = [dict(b.to_plotly_json(), args=[{"scene.camera": _zoomed_out(
            b.args[0]["scene.camera"])}]) for b in menu.buttons]
    return fig


def _zoomed_out(camera: dict[str, Any]) -> dict[str, Any]:
    """``camera`` with its eye :data:`CAMERA_ZOOM_OUT` times as far from the centre."""
    eye = {k: CAMERA_ZOOM_OUT * float(v) for k, v in camera["eye"].items()}
    return {**camera, "eye": eye}


def corner_update(baseline: Corner, current_points: FloatArray, ev: Evaluation,
                  travel_index: int) -> tuple[str, dict[int, dict[str, Any]]]:
    """Title and trace coordinates of the 3-D view at ``travel_mm[travel_index]``.

    A design not solved at that travel gets empty traces and the title says so. (The
    instant-centre marker and the ground of the full figure stay at the design position.)
    """
    travel = float(ev.sweeps[0].travel_mm[travel_index])
    title = f"Corner at travel {travel:+.1f} mm"
    where = corner_traces()
    traces: dict[int, dict[str, Any]] = {}
    for d, pts in enumerate((baseline.points, current_points)):
        pose = posed_outline(baseline, pts, ev, d, travel_index)
        if pose is None:
            title += f" (the {SERIES[d].label} design cannot assemble here)"
        parts = outline_parts(pose) if pose is not None else [np.empty((0, 3))] * (
            len(where) // 2)
        for k, part in enumerate(parts):
            traces[where[(d, k)]] = {a: jsonable(part[:, j]) for j, a in enumerate("xyz")}
    return title, traces


# ----------------------------------------------------------------------------- wear
@dataclass(frozen=True, eq=False)
class _WearLine:
    travel_mm: FloatArray
    wear_nmm: FloatArray


def _wear_lines(ev: Evaluation) -> list[_WearLine]:
    travel = ev.sweeps[0].travel_mm
    return [_WearLine(travel, w.wear_nmm if w is not None else np.full(travel.shape, np.nan))
            for w in ev.wear]


def wear_stroke_figure(ev: Evaluation) -> go.Figure:
    """Wear work per contact passage along the stroke, baseline and current design."""
    fig = interactive.travel_curves(_wear_lines(ev), list(SERIES),  # type: ignore[arg-type]
                                    panels=WEAR_PANEL, cols=1,
                                    title="Wear work along the stroke")
    # the builder puts its legend a fixed height above the panel, for its own taller
    # margin: here it is placed below the title in the figure's own coordinates
    fig.update_layout(height=WEAR_STROKE_HEIGHT, uirevision="wear",
                      margin={"t": WEAR_STROKE_MARGIN_TOP},
                      legend={"yref": "container", "yanchor": "top",
                              "y": 1.0 - WEAR_LEGEND_TOP_PX / WEAR_STROKE_HEIGHT})
    return fig


def wear_stroke_update(ev: Evaluation) -> dict[int, dict[str, Any]]:
    """Data of the current design's trace of :func:`wear_stroke_figure`."""
    index = _wear_current_trace()
    return {index: {"y": jsonable(_wear_lines(ev)[1].wear_nmm)}}


@functools.lru_cache(maxsize=1)
def _wear_current_trace() -> int:
    from hardpoint.io.corner_file import load_preset
    from hardpoint.serve.evaluate import evaluate

    corner = load_preset("lunar-rover")
    (index,) = _named(wear_stroke_figure(evaluate(corner, corner.points)), SERIES[1].label)
    return index


ANGLES = {"camber": "camber_deg", "toe": "toe_deg"}


def angle_ranges(ev: Evaluation, angle: str) -> list[tuple[palette.Series, float, float]]:
    """The range of ``angle`` ("camber" or "toe") each design covers over the stroke, deg."""
    out = []
    for s, sw in zip(SERIES, ev.sweeps, strict=True):
        values = np.asarray(getattr(sw, ANGLES[angle]))
        ok = np.isfinite(values)
        lo, hi = ((float(values[ok].min()), float(values[ok].max())) if ok.any()
                  else (float("nan"), float("nan")))
        out.append((s, lo, hi))
    return out


def wear_angle_figure(ev: Evaluation, angle: str) -> go.Figure:
    """Wear work against camber (toe 0) or toe (camber 0), over the angles both designs
    cover (and 0), with the range each design sweeps drawn below the curve."""
    ranges = angle_ranges(ev, angle)
    span = [0.0] + [v for _, lo, hi in ranges for v in (lo, hi) if np.isfinite(v)]
    lo, hi = min(span), max(span)
    pad = 0.1 * max(hi - lo, 1.0)
    curve = effect_curve(ev.tyre, angle, np.linspace(lo - pad, hi + pad, 121))
    other = "toe" if angle == "camber" else "camber"
    fig = interactive.wear_curves({f"{angle} ({other} 0)": (curve.angle_deg, curve.wear_nmm)},
                                  ranges, title=f"Wear work against {angle} ({other} 0)",
                                  x_title=f"{angle}, deg")
    fig.update_layout(height=360, uirevision=f"wear-{angle}")
    return fig


def wear_angle_update(ev: Evaluation, angle: str) -> dict[int, dict[str, Any]]:
    """The current design's range bar of :func:`wear_angle_figure` (trace 2: after the
    curve and the baseline's bar)."""
    s, lo, hi = angle_ranges(ev, angle)[1]
    return {2: {"x": jsonable([lo, hi]), "name": f"{s.label}: {lo:+.2f} .. {hi:+.2f} deg"}}


def figure_dict(fig: go.Figure) -> dict[str, Any]:
    """A figure as the plain dict a dcc.Graph takes."""
    out: dict[str, Any] = fig.to_plotly_json()
    return out


__all__ = [
    "PANELS",
    "SERIES",
    "alignment_figure",
    "alignment_update",
    "angle_ranges",
    "corner_figure",
    "corner_traces",
    "corner_update",
    "current_traces",
    "jsonable",
    "outline_parts", "posed_outline",
    "wear_angle_figure",
    "wear_angle_update",
    "wear_stroke_figure",
    "wear_stroke_update",
]
