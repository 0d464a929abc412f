"""Figures of tyre wear work: effect-of-camber and effect-of-toe curves, wear along the stroke."""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.figure import Figure

from hardpoint import palette
from hardpoint.arrays import FloatArray
from hardpoint.palette import Series
from hardpoint.plotting.bands import range_levels
from hardpoint.tyre.wear import SweepWear, WearCurve

_ANGLE_LABEL = {"camber": "camber, deg (toe 0)", "toe": "toe, deg (camber 0)"}


def effect_figure(curves: Sequence[WearCurve], labels: Sequence[str] | None = None,
                  title: str | None = None) -> Figure:
    """Wear work per contact passage against one angle (the classic effect-of curves).

    Parameters
    ----------
    curves : sequence of WearCurve
        Curves of the same angle (e.g. from :func:`hardpoint.tyre.wear.effect_curve`),
        one line each.
    labels : sequence of str, optional
        Legend labels; default ``"<mode> mode, Fz = <load> N"``.
    title : str, optional
        Figure title; default ``"Effect of <angle> on wear work"``.
    """
    if not curves:
        raise ValueError("effect_figure needs at least one curve")
    angle = curves[0].angle
    if any(c.angle != angle for c in curves):
        raise ValueError("effect_figure curves must all vary the same angle")
    names = labels or [f"{c.mode} mode, Fz = {c.load_n:.4g} N" for c in curves]
    fig = Figure(figsize=(5.5, 3.8), layout="constrained")
    ax = fig.subplots()
    for curve, name in zip(curves, names, strict=True):
        ax.plot(curve.angle_deg, curve.wear_nmm, label=name)
    ax.set_xlabel(_ANGLE_LABEL[angle])
    ax.set_ylabel("wear work per contact passage, N·mm")
    ax.set_title(title or f"Effect of {angle} on wear work")
    ax.set_xlim(float(min(c.angle_deg.min() for c in curves)),
                float(max(c.angle_deg.max() for c in curves)))
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


def stroke_figure(results: Sequence[SweepWear], labels: Sequence[str] | None = None) -> Figure:
    """Wear work along the stroke: total, toe part and camber part, one colour per corner.

    Parameters
    ----------
    results : sequence of SweepWear
        Single-corner results to overlay (e.g. before and after).
    labels : sequence of str, optional
        Legend labels; default each result's ``name``.
    """
    if not results:
        raise ValueError("stroke_figure needs at least one result")
    names = labels or [r.name or f"corner {i + 1}" for i, r in enumerate(results)]
    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    ax = fig.subplots()
    for i, (res, name) in enumerate(zip(results, names, strict=True)):
        if res.is_batch:
            raise ValueError("stroke_figure needs single-corner results")
        color = palette.nth(i).color
        ax.plot(res.travel_mm, res.wear_nmm, color=color, lw=1.8,
                label=f"{name}: total (mean {res.summary.comprehensive_nmm:.4g} N·mm)")
        ax.plot(res.travel_mm, res.wear_toe_nmm, color=color, lw=1.0, ls="--",
                label=f"{name}: toe part")
        ax.plot(res.travel_mm, res.wear_camber_nmm, color=color, lw=1.0, ls=":",
                label=f"{name}: camber part")
    ax.axvline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("wheel travel, mm (jounce +)")
    ax.set_ylabel("wear work per contact passage, N·mm")
    ax.set_title(f"Wear work along the stroke ({results[0].mode} mode)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def effect_label(curve: WearCurve, *, with_mode: bool = False) -> str:
    """Legend label of an effect curve: ``"W against camber (toe 0), Fz 810 N"``."""
    other = "toe" if curve.angle == "camber" else "camber"
    mode = f", {curve.mode} mode" if with_mode else ""
    return f"W against {curve.angle} ({other} 0){mode}, Fz {curve.load_n:.0f} N"


def wear_range_figure(curves: dict[str, tuple[FloatArray, FloatArray]],
                      ranges: Sequence[tuple[Series, float, float]], *, title: str,
                      x_title: str) -> Figure:
    """Wear work against one angle with each design's range over the stroke shaded.

    The PNG twin of :func:`hardpoint.report.interactive.wear_curves`.

    Parameters
    ----------
    curves : {label: (angle_deg, wear_nmm)}
    ranges : sequence of (Series, lo_deg, hi_deg)
    """
    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    ax, band = fig.subplots(2, 1, sharex=True, height_ratios=[4, 1])
    for label, (x, y) in curves.items():
        ax.plot(x, y, color=palette.NEUTRAL, lw=1.8, label=label)
    levels = range_levels(len(ranges))
    for (s, lo, hi), level in zip(ranges, levels, strict=True):
        band.plot([lo, hi], [level, level], color=s.color, lw=5, marker="o",
                  label=f"{s.label}: {lo:+.2f} .. {hi:+.2f} deg")
    ax.set_ylim(bottom=0.0)
    ax.set_ylabel("wear work per contact passage, N·mm")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    handles = ax.get_lines() + band.get_lines()  # one legend, clear of the bars
    ax.legend(handles=handles, labels=[str(h.get_label()) for h in handles], fontsize=7,
              loc="upper left")
    band.set_yticks(levels, [s.label for s, _, _ in ranges], fontsize=7)
    band.set_ylim(-0.5, len(ranges) - 0.5)
    band.set_xlabel(x_title)
    band.grid(True, axis="x", alpha=0.3)
    return fig


__all__ = ["effect_figure", "effect_label", "stroke_figure", "wear_range_figure"]
