"""One palette and one set of series for every figure, interactive (plotly) or static (PNG).

Pure data: colours are hex strings understood by both plotly and matplotlib; dash styles
are named once here and translated by :func:`mpl_dash` for matplotlib. The report's HTML
figures and their PNG twins take their colours, labels and panel lists from here, so the
two always draw the same series in the same colours.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Series:
    """How one design (or one kind of line) is drawn in every figure.

    Attributes
    ----------
    key : str
        Stable identifier (``"baseline"``, ``"chosen"``, ...).
    label : str
        Legend text.
    color : str
        ``#rrggbb``.
    dash : str
        ``"solid"``, ``"dash"``, ``"dot"`` or ``"dashdot"``.
    opacity : float
        1 for solid, < 1 for a translucent member set (3-D view).
    """

    key: str
    label: str
    color: str
    dash: str = "solid"
    opacity: float = 1.0


DESIGNS: dict[str, Series] = {
    "baseline": Series("baseline", "baseline", "#1f4e99", "solid", 1.0),
    "chosen": Series("chosen", "chosen (exact mode)", "#d1495b", "solid", 0.55),
    "nominal": Series("nominal", "on-paper optimum (nominal.toml)", "#f28e8e", "dash", 0.4),
    "surrogate": Series("surrogate", "chosen (surrogate mode)", "#2a9d8f", "dash", 0.55),
    "published": Series("published", "published optimised variant", "#8d6a9f", "dot", 0.55),
    "robust": Series("robust", "robust optimum", "#e08e0b", "dashdot", 0.55),
}
"""Designs in the order they are drawn. Baseline solid; the others translucent in 3-D."""

DESIGN_ORDER: tuple[str, ...] = tuple(DESIGNS)

MEMBERS: dict[str, str] = {
    "upper arm": "#e76f51",
    "lower arm": "#264653",
    "steering axis": "#9e9e9e",
    "knuckle": "#f4a261",
    "tie rod": "#2a9d8f",
    "spring/damper": "#8d6a9f",
    "wheel": "#555555",
    "tyre": "#222222",
    "contact patch": "#e9c46a",
    "ground": "#c8c8c8",
    "instant centre": "#d1495b",
    "roll centre": "#1f4e99",
}
"""Member colours of the 3-D view (the same in the PNG twin)."""

CONSTRAINT_BAND = "#2ca02c"
"""Constraint bands on the travel curves (drawn translucent)."""
GUARD_BAND = "#ff9f1c"
"""Guard bands (responses that are checked but not optimised)."""
OPERATING_RANGE = "#bbbbbb"
"""The drive's travel histogram / operating range (shaded)."""
BAND_ALPHA = 0.18

FEASIBLE = "#2a9d8f"
INFEASIBLE = "#d1495b"
NEUTRAL = "#6c757d"
"""Pareto markers: feasible filled, infeasible hollow; other neutral marks."""

TRAINING = "#1f4e99"
HELD_OUT = "#d1495b"
"""Predicted-against-actual plots: training and held-out samples."""

HEATMAP_SCALE = "Blues"
"""Colour scale of the sensitivity heatmap (plotly and matplotlib know this name)."""

TRAVEL_PANELS: tuple[tuple[str, str], ...] = (
    ("camber_deg", "camber, deg (top outboard +)"),
    ("toe_deg", "toe, deg (toe-in +)"),
    ("caster_deg", "caster, deg"),
    ("kpi_deg", "KPI, deg"),
    ("trail_mm", "mechanical trail, mm"),
    ("scrub_radius_mm", "scrub radius, mm"),
    ("half_track_change_mm", "half-track change, wheel centre, mm"),
    ("contact_half_track_change_mm", "half-track change, contact patch, mm"),
    ("wheel_center_x_shift_mm", "wheel-centre x-shift, mm (rearward +)"),
    ("roll_center_height_mm", "roll-centre height, mm"),
    ("motion_ratio", "motion ratio, -"),
    ("camber_gain_deg_per_mm", "camber gain, deg/mm"),
    ("bump_steer_deg_per_mm", "bump steer, deg/mm"),
)
"""The panels of the 'every curve that matters' figure, in order: (Sweep metric, label)."""

BASELINE_PANELS: tuple[tuple[str, str], ...] = TRAVEL_PANELS[:4]
"""The baseline-alignment figure: camber, toe, caster, KPI."""

_MPL_DASH = {"solid": "-", "dash": "--", "dot": ":", "dashdot": "-."}


def mpl_dash(dash: str) -> str:
    """The matplotlib line style of a dash name of :class:`Series`."""
    return _MPL_DASH[dash]


def series(key: str, label: str | None = None) -> Series:
    """The :class:`Series` of design ``key``, optionally with its own legend label."""
    s = DESIGNS[key]
    return s if label is None else Series(s.key, label, s.color, s.dash, s.opacity)


def nth(index: int) -> Series:
    """The design series drawn ``index``-th (0 baseline, 1 chosen, ...; the last repeats)."""
    return DESIGNS[DESIGN_ORDER[min(index, len(DESIGN_ORDER) - 1)]]
