"""Figures of the standard analyses (roll, steering, anti-geometry, rates, travel x steer
maps). Each function overlays one line per result (e.g. baseline and chosen design)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from hardpoint.analyses.antigeometry import AntiGeometry
from hardpoint.analyses.maps import MAP_METRICS, SteerMap
from hardpoint.analyses.rates import Rates
from hardpoint.analyses.roll import Roll
from hardpoint.analyses.steer import Steer

_MAP_LABELS = {
    "camber_deg": "camber, deg (top outboard +)", "toe_deg": "toe, deg (toe-in +)",
    "caster_deg": "caster, deg", "kpi_deg": "KPI, deg",
    "scrub_radius_mm": "scrub radius, mm (inboard axis +)",
    "trail_mm": "trail, mm (axis ahead +)",
}


def _panels(n: int, cols: int = 2) -> tuple[Figure, list]:  # type: ignore[type-arg]
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(5.0 * cols, 3.3 * rows), layout="constrained")
    axes = list(fig.subplots(rows, cols, squeeze=False).ravel())
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[:n]:
        ax.grid(True, alpha=0.3)
    return fig, axes[:n]


def _legend(ax, count: int) -> None:  # type: ignore[no-untyped-def]
    if count > 1 or ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small")


def _left_right(ax, x, left, right, name: str) -> None:  # type: ignore[no-untyped-def]
    """The left side solid and the right side dashed."""
    ax.plot(x, left, label=f"{name} left")
    ax.plot(x, right, "--", label=f"{name} right")


def _finish(fig: Figure, axes: list, ylabels: Sequence[str],  # type: ignore[type-arg]
            xlabels: str | Sequence[str], count: int) -> Figure:
    """Label every panel (one x label for all, or one per panel) and add the legends of
    ``count`` overlaid results."""
    xs = [xlabels] * len(axes) if isinstance(xlabels, str) else list(xlabels)
    for ax, ylabel, xlabel in zip(axes, ylabels, xs, strict=True):
        ax.set_ylabel(ylabel)
        ax.set_xlabel(xlabel)
        _legend(ax, count)
    return fig


def roll_figure(rolls: Sequence[Roll], labels: Sequence[str]) -> Figure:
    """Roll: wheel travels, camber to the ground, roll steer, roll centre, track, stiffness."""
    fig, axes = _panels(6)
    for r, name in zip(rolls, labels, strict=True):
        x = r.roll_deg
        _left_right(axes[0], x, r.left_travel_mm, r.right_travel_mm, name)
        _left_right(axes[1], x, r.left_camber_ground_deg, r.right_camber_ground_deg, name)
        _left_right(axes[2], x, r.left_toe_deg, r.right_toe_deg, name)
        axes[3].plot(r.roll_center_y_mm, r.roll_center_height_mm, label=name)
        axes[4].plot(x, r.track_change_mm, label=name)
        axes[5].plot(x, r.roll_stiffness_n_m_per_deg, label=name)
    ylabels = ["wheel travel, mm (jounce +)", "camber to the ground, deg",
               "toe, deg (toe-in +): roll steer", "roll-centre height above ground, mm",
               "track change, mm", "roll stiffness, N m/deg"]
    xlabels = ["roll, deg (right side down +)", "roll, deg", "roll, deg",
               "roll-centre y, mm (right +)", "roll, deg", "roll, deg"]
    return _finish(fig, axes, ylabels, xlabels, len(rolls))


def steer_figure(steers: Sequence[Steer], labels: Sequence[str]) -> Figure:
    """Steering: road-wheel angles, Ackermann, scrub and trail, camber, jacking."""
    fig, axes = _panels(6)
    for s, name in zip(steers, labels, strict=True):
        x = s.rack_mm
        _left_right(axes[0], x, s.left.steer_deg, s.right.steer_deg, name)
        axes[1].plot(x, s.ackermann_pct, label=name)
        axes[2].plot(x, s.left.scrub_radius_mm, label=f"{name} left")
        axes[2].plot(x, s.left.trail_mm, ":", label=f"{name} left trail")
        _left_right(axes[3], x, s.left.camber_deg, s.right.camber_deg, name)
        _left_right(axes[4], x, s.left.jacking_mm, s.right.jacking_mm, name)
        axes[5].plot(x, s.steer_gain_deg_per_mm, label=name)
    ylabels = ["road-wheel angle, deg (left turn +)", "Ackermann, %",
               "scrub radius / trail, mm", "camber, deg (top outboard +)",
               "jacking at fixed arms, mm (body up +)", "steer gain, deg/mm"]
    return _finish(fig, axes, ylabels, "rack travel, mm (+y)", len(steers))


def anti_figure(antis: Sequence[AntiGeometry], labels: Sequence[str]) -> Figure:
    """Anti-geometry: anti percentages, side-view instant centre, wheel recession."""
    fig, axes = _panels(4)
    for a, name in zip(antis, labels, strict=True):
        t = a.travel_mm
        for col, values in a.anti_columns().items():
            style = "-" if "knuckle" in col else "--"
            axes[0].plot(t, values, style, label=f"{name} {col.removesuffix('_pct')}")
        axes[1].plot(t, a.side_view_ic_height_mm, label=name)
        axes[2].plot(t, a.side_view_ic_x_mm, label=name)
        axes[3].plot(t, a.wheel_center_x_shift_mm, label=f"{name} wheel centre")
        axes[3].plot(t, a.contact_x_shift_mm, "--", label=f"{name} contact point")
    ylabels = ["anti, %", "side-view IC height above ground, mm",
               "side-view IC x from contact, mm (rearward +)", "wheel recession, mm (rearward +)"]
    return _finish(fig, axes, ylabels, "wheel travel, mm (jounce +)", len(antis))


def rates_figure(rates: Sequence[Rates], labels: Sequence[str]) -> Figure:
    """Rates: motion ratio, wheel force, wheel and ride rate, natural frequencies."""
    fig, axes = _panels(4)
    for r, name in zip(rates, labels, strict=True):
        t = r.travel_mm
        axes[0].plot(t, r.motion_ratio, label=name)
        axes[1].plot(t, r.wheel_force_n, label=name)
        axes[2].plot(t, r.wheel_rate_n_per_mm, label=f"{name} wheel rate")
        axes[2].plot(t, r.ride_rate_n_per_mm, "--", label=f"{name} ride rate")
        axes[3].plot(t, r.body_frequency_hz, label=f"{name} body")
        axes[3].plot(t, r.wheel_hop_frequency_hz, "--", label=f"{name} wheel hop")
    ylabels = ["motion ratio, -", "wheel force, N", "rate, N/mm", "natural frequency, Hz"]
    return _finish(fig, axes, ylabels, "wheel travel, mm (jounce +)", len(rates))


def map_figure(grid: SteerMap, design: int = 0,
               metrics: Sequence[str] = MAP_METRICS) -> Figure:
    """Contours of each metric over wheel travel (x) and rack travel (y)."""
    fig, axes = _panels(len(metrics))
    t, r = np.meshgrid(grid.travel_mm, grid.rack_mm)
    for ax, m in zip(axes, metrics, strict=True):
        z = np.ma.masked_invalid(grid.values[m][design])
        cs = ax.contourf(t, r, z, levels=14, cmap="viridis")
        ax.contour(t, r, z, levels=cs.levels, colors="k", linewidths=0.3)
        fig.colorbar(cs, ax=ax)
        ax.set_title(_MAP_LABELS.get(m, m), fontsize="medium")
        ax.set_xlabel("wheel travel, mm (jounce +)")
        ax.set_ylabel("rack travel, mm")
        ax.grid(False)
    return fig


__all__ = ["anti_figure", "map_figure", "rates_figure", "roll_figure", "steer_figure"]
