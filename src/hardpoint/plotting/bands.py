"""Where a constraint or guard applies on the travel curves: pure data for both renderers.

A constraint on one response is a range of one curve at one travel position (``Cs`` is the
camber at maximum jounce, so ``Cs in [-4, -3]`` is a bar on the camber panel at the top of
the stroke); a whole-stroke guard (``trail_min_mm``) is a band across the stroke.
Expressions of several responses (``Cx - Cs``) have no place on one curve and are not drawn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hardpoint.arrays import FloatArray

if TYPE_CHECKING:
    from hardpoint.kinematics.sweep import Sweep


# response -> (metric of the curve, where along the stroke: "max", "min", "design")
RESPONSE_PLACES: dict[str, tuple[str, str]] = {
    "Cs": ("camber_deg", "max"),
    "Cx": ("camber_deg", "min"),
    "Ts": ("toe_deg", "max"),
    "Tx": ("toe_deg", "min"),
    "Sm": ("half_track_change_mm", "max"),
    "Ctm": ("caster_deg", "design"),
    "Km": ("kpi_deg", "design"),
}
# whole-stroke guards -> (metric, which bound the value is)
GUARD_PLACES: dict[str, tuple[str, str]] = {
    "trail_min_mm": ("trail_mm", "lower"),
}


@dataclass(frozen=True)
class Band:
    """A range of one curve over part of the stroke.

    Attributes
    ----------
    metric : str
        The :class:`~hardpoint.kinematics.sweep.Sweep` metric of the panel.
    label : str
        Legend/hover text, e.g. ``"Cs in [-4, -3] deg at +120 mm"``.
    kind : {"constraint", "guard"}
    x0_mm, x1_mm : float
        Travel span, mm.
    lower, upper : float or None
        Value range; None leaves the side open (drawn to the edge of the data).
    """

    metric: str
    label: str
    kind: str
    x0_mm: float
    x1_mm: float
    lower: float | None
    upper: float | None

    def polygon(self, data_min: float, data_max: float) -> tuple[FloatArray, FloatArray]:
        """Closed outline (x, y) of the band; open sides end at the data range."""
        span = max(data_max - data_min, 1e-9)
        lo = self.lower if self.lower is not None else min(data_min, self.upper or data_min)
        hi = self.upper if self.upper is not None else max(data_max, self.lower or data_max)
        if self.lower is None:
            lo -= 0.05 * span
        if self.upper is None:
            hi += 0.05 * span
        x = np.array([self.x0_mm, self.x1_mm, self.x1_mm, self.x0_mm, self.x0_mm])
        y = np.array([lo, lo, hi, hi, lo])
        return x, y


def data_range(sweeps: Sequence[Sweep], metric: str) -> tuple[float, float]:
    """Smallest and largest finite value of ``metric`` over ``sweeps`` (0, 0 if none)."""
    values = np.concatenate([np.ravel(getattr(s, metric)) for s in sweeps])
    values = values[np.isfinite(values)]
    return (float(values.min()), float(values.max())) if values.size else (0.0, 0.0)


def _fmt(v: float | None) -> str:
    return "open" if v is None else f"{v:g}"


def constraint_bands(constraints: list[dict[str, object]], travel_min_mm: float,
                     travel_max_mm: float, baseline_kpi_deg: float) -> list[Band]:
    """Bands of the single-response constraints (and whole-stroke guards) of a study.

    Parameters
    ----------
    constraints : list of dict
        Each with ``expression`` (or ``name``), ``lower``, ``upper`` (None if open),
        ``unit`` and optionally ``kind`` (``"guard"``).
    travel_min_mm, travel_max_mm : float
        Ends of the stroke, mm.
    baseline_kpi_deg : float
        ``Km`` is measured from this KPI.
    """
    width = 0.025 * (travel_max_mm - travel_min_mm)
    where = {"max": (travel_max_mm - width, travel_max_mm),
             "min": (travel_min_mm, travel_min_mm + width),
             "design": (-0.5 * width, 0.5 * width)}
    label_at = {"max": f"at {travel_max_mm:+g} mm", "min": f"at {travel_min_mm:+g} mm",
                "design": "at design"}
    out: list[Band] = []
    for c in constraints:
        expr = str(c.get("expression", c.get("name"))).replace(" ", "")
        lower = None if c.get("lower") is None else float(c["lower"])  # type: ignore[arg-type]
        upper = None if c.get("upper") is None else float(c["upper"])  # type: ignore[arg-type]
        unit = str(c.get("unit", ""))
        kind = str(c.get("kind", "constraint"))
        text = f"{expr} in [{_fmt(lower)}, {_fmt(upper)}] {unit}".rstrip()
        if expr in RESPONSE_PLACES:
            metric, at = RESPONSE_PLACES[expr]
            lo, hi = lower, upper
            if expr == "Km":
                lo = None if lo is None else lo + baseline_kpi_deg
                hi = None if hi is None else hi + baseline_kpi_deg
            if expr == "Sm":  # |half-track change|: symmetric about zero
                lo, hi = (None, None) if upper is None else (-upper, upper)
            x0, x1 = where[at]
            out.append(Band(metric, f"{text} {label_at[at]}", kind, x0, x1, lo, hi))
        elif expr in GUARD_PLACES:
            metric, _ = GUARD_PLACES[expr]
            out.append(Band(metric, f"{text} over the stroke", "guard", travel_min_mm,
                            travel_max_mm, lower, upper))
    return out


def range_levels(n: int) -> list[float]:
    """Rows of the ``n`` range bars in their own band below a wear curve, the first design
    on top (so the curve's axis keeps its own scale, from 0)."""
    return [float(n - 1 - k) for k in range(n)]


__all__ = ["GUARD_PLACES", "RESPONSE_PLACES", "Band", "constraint_bands", "data_range",
           "range_levels"]
