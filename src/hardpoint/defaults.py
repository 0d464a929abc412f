"""Every default of the method, defined once (the study file, the commands and the library
read them from here).

>>> OBJECTIVES
('Cx - Cs', 'Tx - Ts')
>>> TRAVEL_TEXT
'-120:120:241'
"""

from __future__ import annotations

from typing import Literal

Side = Literal["left", "right"]
"""Side of a corner: files describe the left one; the right one is its mirror image."""
SIDES: tuple[Side, Side] = ("left", "right")

CamberMode = Literal["parts", "signed", "spin"]
"""Camber route of the brush model (see :mod:`hardpoint.tyre.model`)."""
CAMBER_MODES: tuple[CamberMode, ...] = ("parts", "signed", "spin")
CAMBER_MODE: CamberMode = "parts"

OptimizationMode = Literal["exact", "surrogate"]
"""How the optimiser evaluates a design: the exact kinematics or the response surfaces."""
OPTIMIZATION_MODES: tuple[OptimizationMode, ...] = ("exact", "surrogate")
STUDY_OPTIMIZATION_MODES: tuple[str, ...] = ("exact", "surrogate", "both")
OPTIMIZATION_MODE: OptimizationMode = "exact"

SensitivityMethod = Literal["doe", "morris", "sobol"]
SENSITIVITY_METHODS: tuple[SensitivityMethod, ...] = ("doe", "morris", "sobol")
SENSITIVITY_METHOD: SensitivityMethod = "doe"

OBJECTIVES: tuple[str, str] = ("Cx - Cs", "Tx - Ts")
"""Objectives, both minimised: f1 = Cx - Cs (camber change over the stroke, deg) and
f2 = Tx - Ts (toe change, deg)."""

SELECTION_RESPONSES: tuple[str, ...] = ("Cs", "Cx", "Ts", "Tx")
"""The source study's screening responses (camber and toe); the default screen uses every
response of the objectives and the enabled constraints instead (``by = "used"``)."""

WEIGHTS: tuple[float, float] = (1.0, 1.5)
"""Decision weights of the objectives (camber, toe) for the compromise design, in their own
units (deg) by default (see :data:`DECISION`): toe, which matters most for wear, counts more."""

TRAVEL_MIN_MM = -120.0
TRAVEL_MAX_MM = 120.0
TRAVEL_POINTS = 241
TRAVEL_TEXT = "-120:120:241"
"""The default stroke as ``MIN:MAX:N`` (mm, mm, count), jounce positive."""

ROLL_RANGE_DEG: tuple[float, float, int] = (-6.0, 6.0, 121)
"""The roll analysis's body roll angles (MIN, MAX, N), deg, right side down +."""

RACK_RANGE_MM: tuple[float, float, int] = (-60.0, 60.0, 121)
"""The steering analysis's rack travel (MIN, MAX, N), mm, tie-rod inner points along +y."""

MAP_TRAVEL_RANGE_MM: tuple[float, float, int] = (-120.0, 120.0, 49)
MAP_RACK_RANGE_MM: tuple[float, float, int] = (-60.0, 60.0, 25)
"""The grid lines of the travel x rack maps (MIN, MAX, N), mm."""


def range_text(grid: tuple[float, float, int]) -> str:
    """A grid ``(MIN, MAX, N)`` as the ``MIN:MAX:N`` text the command line takes.

    >>> range_text(ROLL_RANGE_DEG)
    '-6:6:121'
    """
    return f"{grid[0]:g}:{grid[1]:g}:{grid[2]}"

HALF_RANGE_MM = 20.0
"""Half-range of every design variable: baseline ± 20 mm."""

THRESHOLD_PCT = 5.0
"""A variable is selected when its share exceeds this for a selection response, %."""

SEED = 1
POPULATION = 100
GENERATIONS = 200
CHECKPOINT_EVERY = 10

MIN_SAMPLES_PER_TERM = 3
"""Fewest Latin-hypercube training samples per polynomial term of a response surface."""
SAMPLES_PER_TERM = MIN_SAMPLES_PER_TERM
"""Default training samples per term."""
STUDY_HOLDOUT = 60
"""Held-out samples of the study's response-surface fit."""

PAPER_CONSTRAINTS: dict[str, tuple[str, float | None, float | None]] = {
    "Cx-Cs": ("Cx - Cs", 0.0, None),   # camber change positive, deg
    "Tx-Ts": ("Tx - Ts", 0.0, None),   # toe change positive, deg
    "Cs": ("Cs", -4.0, -3.0),          # camber at maximum jounce, deg
    "Cx": ("Cx", 0.0, 1.0),            # camber at maximum rebound, deg
    "Ts": ("Ts", -1.0, 0.0),           # toe at maximum jounce, deg
    "Tx": ("Tx", 1.0, 2.0),            # toe at maximum rebound, deg
    "Sm": ("Sm", 0.0, 15.0),           # |half-track change| at maximum jounce, mm
    "Ctm": ("Ctm", 5.0, 7.0),          # caster at design, deg
    "Km": ("Km", -1.0, 1.0),           # KPI change from the baseline at design, deg
}
"""The source study's constraints: name -> (response expression, lower, upper); None = open."""

GUARD_CONSTRAINTS: dict[str, tuple[str, float | None, float | None]] = {
    "caster_range_deg": ("caster_range_deg", None, 2.0),        # over the stroke, deg
    "kpi_range_deg": ("kpi_range_deg", None, 6.0),              # over the stroke, deg
    "trail_min_mm": ("trail_min_mm", -3.0, None),               # everywhere, mm
    "scrub_change_max_mm": ("scrub_change_max_mm", None, 8.0),  # from the baseline's, mm
    "recession_range_mm": ("recession_range_mm", None, 10.0),   # wheel-centre fore-aft, mm
}
"""Stroke-wide engineering guards, in the same form."""

SIGN_CONSTRAINTS: dict[str, tuple[str, float | None, float | None]] = {
    "Cx-Cs": ("Cx - Cs", 0.0, None),   # camber change positive, deg
    "Tx-Ts": ("Tx - Ts", 0.0, None),   # toe change positive, deg
    "Km": ("Km", -1.0, 1.0),           # KPI change from the baseline at design, deg
}
"""The source study's constraints that hold for any corner (Km is already relative)."""

RELATIVE_CONSTRAINTS: dict[str, tuple[str, float | None, float | None]] = {
    "Cs": ("Cs", -0.5, 0.5),     # camber at max jounce within +/-0.5 deg of the baseline's
    "Cx": ("Cx", -0.5, 0.5),     # camber at max rebound, likewise
    "Sm": ("Sm", None, 0.0),     # no more half-track change at max jounce than the baseline
    "Ctm": ("Ctm", -1.0, 1.0),   # caster at design within +/-1 deg of the baseline's
}
"""Windows around the baseline's own values: (expression, lower, upper) as changes from the
baseline's value (the source's windows are 1 deg wide for camber and 2 deg for caster);
the toe windows are left to the toe-change objective."""

CONSTRAINT_PROFILES: dict[str, tuple[str, ...]] = {
    "paper": ("paper",),
    "paper+guards": ("paper", "guards"),
    "relative+guards": ("signs", "relative", "guards"),
}
"""Named constraint sets, as the groups they hold (``paper``, ``guards``)."""

CONSTRAINT_PROFILE = "paper+guards"
"""The default profile: the paper's constraints and the stroke-wide guards.
``"relative+guards"``: for a corner other than the lunar rover, windows around the
baseline's own values (:data:`RELATIVE_CONSTRAINTS`) instead of the source's absolute
ones."""

PAPER_WINDOWS: tuple[str, ...] = ("Cs", "Cx", "Ts", "Tx", "Sm", "Ctm")
"""The source study's absolute windows, set for the lunar rover: a study of another corner
that keeps them is told so."""

CONSTRAINTS: dict[str, tuple[str, float | None, float | None]] = {
    **PAPER_CONSTRAINTS, **GUARD_CONSTRAINTS}
"""The default constraints (those of :data:`CONSTRAINT_PROFILE`)."""

TOLERANCE_DEG = 1.0e-6
TOLERANCE_MM = 1.0e-4
TOLERANCE_NMM = 1.0e-4
"""Feasibility tolerance: how far outside a bound still counts as met, per unit."""

RESTARTS = 2
"""Independent NSGA-II runs whose optimum sets are merged (seeds seed, seed + 1, ...)."""

FEASIBILITY_STARTS = 8
"""Starts of the feasibility stage (the baseline and a Latin hypercube)."""

DRIVE_TERRAIN_PRESET = "mare"
DRIVE_SPEED_KMH = 10.0
DRIVE_DISTANCE_KM = 1.0

ROBUST_SAMPLES = 32
"""Common tolerance samples per design of a robust optimisation."""
ROBUST_QUANTILE = 0.95
"""The quantile of each objective a robust optimisation minimises."""
ROBUST_MIN_YIELD = 0.99
"""The yield a robust optimisation requires."""
ROBUST_CHECK_SAMPLES = 1000
"""Fresh tolerance samples a study judges its baseline, nominal and robust optimum over
(not those the robust search optimised over)."""

MANUFACTURING_TOLERANCE_MM = 0.5
"""Tolerance of every coordinate when a corner file has no ``[tolerances]`` table: uniform
within +/-0.5 mm."""
TOLERANCE_SAMPLES = 4096
"""Samples of a tolerance Monte Carlo study."""
TOLERANCE_SAMPLERS: tuple[str, ...] = ("sobol", "lhs")
TOLERANCE_SAMPLER = "sobol"
"""Unit-cube design of a tolerance study: scrambled Sobol or Latin hypercube."""
TOLERANCE_METHODS: tuple[str, ...] = ("regression", "sobol")
TOLERANCE_METHOD = "regression"
"""Contributions of a tolerance study: regression on the samples or Sobol indices."""

BUILD_READY = True
"""Whether an optimisation delivers the build-ready design (``chosen.toml``) beside the
on-paper optimum (``nominal.toml``)."""
BUILD_READY_MIN_YIELD = 0.99
"""Share of built corners (to the corner's tolerances, aligned) that must meet every
constraint."""
BUILD_READY_SAMPLES = 2048
"""Common tolerance samples the build-ready search steers by."""
BUILD_READY_CHECK_SAMPLES = 4096
"""Fresh tolerance samples the delivered and the on-paper design are judged on."""
ALIGNMENTS: tuple[str, ...] = ("aligned", "built")
"""How a built corner is judged: aligned after assembly (static camber by a shim, toe by
the tie rod) or as built, unadjusted."""
DRAWING_RESOLUTION_MM = 0.001
"""Grid of the delivered coordinates, mm (the resolution of the source's hardpoint table)."""

DECISIONS: tuple[str, ...] = ("literal", "scaled")
DECISION = "literal"
"""How the compromise design is picked from the Pareto set: ``"literal"`` minimises
``w1 f1 + w2 f2`` in the objectives' own units (deg), as the source study weights them;
``"scaled"`` divides each objective by its baseline-to-floor distance first."""

FIGURE_WORKERS = 2
"""Background processes that draw and write a study's PNG figures while it computes."""
