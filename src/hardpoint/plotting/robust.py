"""Figures of a nominal-against-robust comparison
(:class:`hardpoint.optim.robust_report.RobustComparison`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from hardpoint import palette
from hardpoint.optim.robust_report import (
    BASELINE,
    NOMINAL_OPTIMUM,
    ROBUST_OPTIMUM,
    RobustComparison,
)
from hardpoint.palette import Series

BAND_PANELS = (("camber_deg", "camber, deg (top outboard +)"),
               ("toe_deg", "toe, deg (toe-in +)"))
"""The curves whose bands are drawn: (metric, axis label)."""

_KEYS = {BASELINE: "baseline", NOMINAL_OPTIMUM: "chosen", ROBUST_OPTIMUM: "robust"}


def comparison_series(doc: RobustComparison) -> list[Series]:
    """How each design of ``doc`` is drawn (the palette's baseline, chosen and robust)."""
    return [palette.series(_KEYS[d.label], d.label) if d.label in _KEYS
            else palette.series(palette.nth(i).key, d.label) for i, d in enumerate(doc.designs)]


def band_index(doc: RobustComparison, percentile: float) -> int:
    """Row of ``percentile`` in the bands of ``doc``."""
    return doc.percentiles.index(percentile)


def robust_band_figure(doc: RobustComparison) -> Figure:
    """Camber and toe against travel for every design: the 5-95 % band of its built
    corners and its drawn curve (top); the 1-99 % and 5-95 % bands as deviations from the
    drawn curve (bottom), where the scatter of each design shows."""
    fig = Figure(figsize=(10.0, 6.6), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    t = np.asarray(doc.travel_mm)
    lo, hi, lo1, hi1 = (band_index(doc, p) for p in (5.0, 95.0, 1.0, 99.0))
    for col, (metric, label) in enumerate(BAND_PANELS):
        for d, s in zip(doc.designs, comparison_series(doc), strict=True):
            band, curve = d.band(metric), d.curve(metric)
            dash = palette.mpl_dash(s.dash)
            ax = axes[0, col]
            ax.fill_between(t, band[lo], band[hi], color=s.color, alpha=0.25, lw=0)
            ax.plot(t, curve, color=s.color, ls=dash, lw=1.4, label=s.label)
            ax = axes[1, col]
            ax.fill_between(t, band[lo1] - curve, band[hi1] - curve, color=s.color,
                            alpha=0.12, lw=0)
            ax.plot(t, band[lo] - curve, color=s.color, ls=dash, lw=1.0)
            ax.plot(t, band[hi] - curve, color=s.color, ls=dash, lw=1.0)
        axes[0, col].set_ylabel(label, fontsize=8)
        axes[1, col].set_ylabel("built − drawn, " + label, fontsize=8)
        axes[1, col].set_xlabel("wheel travel, mm (jounce +)")
        for ax in axes[:, col]:
            ax.axvline(0.0, color="0.7", lw=0.8)
            ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"Drawn curves and the bands of {doc.check_samples} built corners each "
                 "(top: 5-95 %; bottom: 5-95 % lines, 1-99 % shaded)", fontsize=10)
    return fig


__all__ = ["BAND_PANELS", "band_index", "comparison_series", "robust_band_figure"]
