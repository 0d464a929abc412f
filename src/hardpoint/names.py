"""The single list of names used from the input file to the report.

Hardpoints are named as in Adams/Car without the side prefix (a file describes one
corner). Design variables are ``"<point>.<axis>"``; ``DV_1 .. DV_24`` of the method's
paper are only a cross-reference, in the order of :data:`DESIGN_VARIABLES`.

:data:`GLOSSARY` defines the project's terms (travel, population, slack, tolerances ...),
one name per concept.
"""

from __future__ import annotations

from decimal import Decimal

POINTS: tuple[str, ...] = (
    "uca_front",  # upper control arm, inner front pivot (body)
    "uca_rear",  # upper control arm, inner rear pivot (body)
    "uca_outer",  # upper ball joint (knuckle)
    "lca_front",  # lower control arm, inner front pivot (body)
    "lca_rear",  # lower control arm, inner rear pivot (body)
    "lca_outer",  # lower ball joint (knuckle)
    "tierod_inner",  # steering rack end (body, moves with the rack)
    "tierod_outer",  # steering arm on the knuckle
    "top_mount",  # spring/damper on the body
    "lwr_strut_mount",  # spring/damper on the lower arm
    "wheel_center",  # wheel centre (knuckle)
)
"""The eleven hardpoints of a corner, in the row order of every ``(..., 11, 3)`` array."""

PRESETS: dict[str, str] = {
    "lunar-rover": "Lunar rover left front corner, the reference design of docs/method.md",
    "lunar-rover-published-opt": "Lunar rover corner with the 13 published optimised coordinates",
}
"""The built-in corners (``hardpoint/presets/NAME.toml``) and what each is."""

POINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(POINTS)}

AXES: tuple[str, str, str] = ("x", "y", "z")

DESIGN_POINTS: tuple[str, ...] = POINTS[:8]
"""The points whose coordinates are design variables."""

DESIGN_VARIABLES: tuple[str, ...] = tuple(f"{p}.{a}" for p in DESIGN_POINTS for a in AXES)
"""The 24 design variables in DV order: ``DESIGN_VARIABLES[k - 1]`` is ``DV_k``."""

PAPER_RESPONSES: tuple[str, ...] = ("Cs", "Cx", "Ts", "Tx", "Sm", "Ctm", "Km")
"""The seven design responses of the method's paper (see :mod:`hardpoint.kinematics.responses`)."""

GUARD_RESPONSES: tuple[str, ...] = (
    "caster_range_deg", "kpi_range_deg", "trail_min_mm", "scrub_change_max_mm",
    "recession_range_mm",
)
"""Stroke-wide guard responses: the paper checks caster and KPI only at the design position."""

WEAR_RESPONSES: tuple[str, ...] = ("W", "W_camber", "W_toe")
"""Comprehensive tyre wear work and its camber and toe parts (brush model, stroke mean)."""

RESPONSES: tuple[str, ...] = PAPER_RESPONSES + GUARD_RESPONSES + WEAR_RESPONSES
"""Every design response: the names usable in objective and constraint expressions."""

RESPONSE_DESCRIPTIONS: dict[str, str] = {
    "Cs": "camber at maximum jounce, deg",
    "Cx": "camber at maximum rebound, deg",
    "Ts": "toe at maximum jounce, deg",
    "Tx": "toe at maximum rebound, deg",
    "Sm": "|half-track change| between design and maximum jounce, mm",
    "Ctm": "caster at the design position, deg",
    "Km": "KPI at the design position minus the baseline design's KPI, deg",
    "caster_range_deg": "max - min of caster over the stroke, deg",
    "kpi_range_deg": "max - min of KPI over the stroke, deg",
    "trail_min_mm": "smallest mechanical trail over the stroke, mm",
    "scrub_change_max_mm": "largest |scrub radius - baseline design's scrub radius| at the same "
                           "travel, over the stroke, mm",
    "recession_range_mm": "max - min of the wheel centre's fore-aft (x) position over the "
                          "stroke (wheel recession), mm",
    "W": "comprehensive wear work: stroke mean of the brush-model wear work, N·mm per contact "
         "passage",
    "W_camber": "camber part of the comprehensive wear work, N·mm per contact passage",
    "W_toe": "toe part of the comprehensive wear work, N·mm per contact passage",
}

RESPONSE_UNITS: dict[str, str] = {
    **{name: "deg" for name in ("Cs", "Cx", "Ts", "Tx", "Ctm", "Km", "caster_range_deg",
                                "kpi_range_deg")},
    **{name: "mm" for name in ("Sm", "trail_min_mm", "scrub_change_max_mm",
                               "recession_range_mm")},
    **{name: "N·mm" for name in WEAR_RESPONSES},
}
"""Unit of each response."""
_LOCK_METRICS = (("scrub", "scrub radius", "mm"), ("trail", "mechanical trail", "mm"),
                 ("camber", "camber", "deg"), ("toe", "toe", "deg"),
                 ("caster", "caster", "deg"), ("kpi", "KPI", "deg"))
STEERED_RESPONSES: dict[str, str] = {
    f"{key}_lock_{end}_{unit}": f"{'smallest' if end == 'min' else 'largest'} {label} at full "
                                f"lock (rack -/+ steered.rack_mm at each steered.travel_mm), "
                                f"{unit}"
    for key, label, unit in _LOCK_METRICS for end in ("min", "max")
}
"""Guard responses at steered positions (computed by :mod:`hardpoint.analyses.maps`), e.g.
``scrub_lock_max_mm``; usable in a study's ``[constraints]`` with a ``[steered]`` table."""

RESPONSE_UNITS.update({name: name.rsplit("_", 1)[-1] for name in STEERED_RESPONSES})

LOAD_RESPONSES: dict[str, str] = {
    "W_load": "load-weighted wear work: stroke mean of the brush-model wear work at the tyre "
              "load the spring gives at each travel point (W uses the static load at every "
              "point), N·mm per contact passage",
}
"""Responses at the tyre load along the stroke (computed by :mod:`hardpoint.analyses.tyre_load`,
only when an objective or constraint uses them)."""

RESPONSE_UNITS.update({name: "N·mm" for name in LOAD_RESPONSES})

COMPLIANCE_RESPONSES: dict[str, str] = {
    "compliance_steer_lateral_deg_per_kn": "compliance steer (elastic toe change per kN) under "
                                           "the design lateral force at the contact patch, "
                                           "deg/kN",
    "compliance_camber_lateral_deg_per_kn": "compliance camber under the design lateral force "
                                            "at the contact patch, deg/kN",
    "compliance_steer_braking_deg_per_kn": "compliance steer under the design braking force at "
                                           "the contact patch (the motor's torque at the "
                                           "knuckle), deg/kN",
}
"""Responses of the static-load (K&C) analysis at the design position (computed by
:mod:`hardpoint.analyses.compliance`, only when a constraint or objective uses them)."""

RESPONSE_UNITS.update({name: "deg/kN" for name in COMPLIANCE_RESPONSES})

EXPRESSION_NAMES: tuple[str, ...] = (RESPONSES + tuple(STEERED_RESPONSES) + tuple(LOAD_RESPONSES)
                                     + tuple(COMPLIANCE_RESPONSES))
"""Every name usable in an objective or constraint expression: the responses of the
stroke (:data:`RESPONSES`), the guards at steered positions (:data:`STEERED_RESPONSES`) and
the load-weighted wear (:data:`LOAD_RESPONSES`), the last two computed only when asked for."""


def dv_number(variable: str) -> int:
    """Return the DV number (1..24) of a design variable such as ``"lca_outer.z"``.

    >>> dv_number("uca_front.x"), dv_number("lca_outer.z")
    (1, 18)

    Raises
    ------
    KeyError
        If ``variable`` is not one of :data:`DESIGN_VARIABLES`.
    """
    try:
        return DESIGN_VARIABLES.index(variable) + 1
    except ValueError:
        raise KeyError(
            f"unknown design variable {variable!r}; expected '<point>.<axis>' with point in "
            f"{', '.join(DESIGN_POINTS)} and axis x, y or z"
        ) from None


def variable_index(variable: str) -> tuple[int, int]:
    """Return ``(point_row, axis_column)`` of a variable ``"<point>.<axis>"`` in a (11, 3) array.

    Any of the eleven points may be addressed (not only design points).

    >>> variable_index("wheel_center.y")
    (10, 1)
    """
    point, _, axis = variable.partition(".")
    if point not in POINT_INDEX or axis not in AXES:
        raise KeyError(
            f"unknown coordinate {variable!r}; expected '<point>.<axis>' with point in "
            f"{', '.join(POINTS)} and axis x, y or z"
        )
    return POINT_INDEX[point], AXES.index(axis)


CORNER_FORMATS: dict[str, tuple[str, ...]] = {
    "toml": (".toml",),
    "adams": (".sub", ".asy"),
    "chrono": (".json",),
    "csv": (".csv",),
    "xlsx": (".xlsx",),
}
"""Corner file formats (:mod:`hardpoint.io`): name -> file extensions, the first written by
default."""


AXLES: tuple[str, str] = ("front", "rear")
"""Axles a corner can be on (:mod:`hardpoint.analyses.antigeometry`)."""

MM_PER_UNIT: dict[str, Decimal] = {
    "mm": Decimal(1),
    "millimeter": Decimal(1),
    "millimetre": Decimal(1),
    "cm": Decimal(10),
    "centimeter": Decimal(10),
    "centimetre": Decimal(10),
    "m": Decimal(1000),
    "meter": Decimal(1000),
    "metre": Decimal(1000),
    "km": Decimal(1_000_000),
    "kilometer": Decimal(1_000_000),
    "kilometre": Decimal(1_000_000),
    "in": Decimal("25.4"),
    "inch": Decimal("25.4"),
    "ft": Decimal("304.8"),
    "foot": Decimal("304.8"),
    "feet": Decimal("304.8"),
}
"""Length units of other tools' files: millimetres per unit, exact (:mod:`hardpoint.io.units`).
Keys are lower case."""

GLOSSARY: dict[str, str] = {
    "corner": "One wheel's double-wishbone suspension: eleven hardpoints, the wheel and tyre "
              "data and the vehicle data (:class:`hardpoint.corner.Corner`); files describe "
              "the left one.",
    "hardpoint": "A joint or mount position of the corner, mm, in the vehicle frame (x "
                 "forward, y left, z up); the names are :data:`POINTS`.",
    "design variable": "One coordinate ``<point>.<axis>`` of a design point "
                       "(:data:`DESIGN_VARIABLES`; ``DV_k`` of the method's paper).",
    "design space": "The box of the design variables, baseline ± half-range, mm "
                    "(:class:`hardpoint.doe.design_variables.DesignSpace`).",
    "baseline": "The corner as given, the design the optimisation starts from and compares "
                "with.",
    "chosen design": "The design the optimisation delivers (``chosen.toml``): the "
                     "build-ready version of the on-paper optimum (``nominal.toml``, the "
                     "compromise picked from the optimum set), or that optimum itself with "
                     "``build_ready = false``.",
    "travel": "Parallel wheel travel, mm, jounce positive, the design position at 0; a "
              "stroke ``MIN:MAX:N`` is a :class:`hardpoint.travel.Travel`, a grid of "
              "samples a ``travel_mm`` array (checked by :func:`hardpoint.travel.travel_grid`).",
    "rack travel": "Steering rack displacement, mm (``rack_mm``).",
    "response": "A number the kinematics or the tyre model gives for a design over the "
                "stroke (:data:`RESPONSES`), usable in objective and constraint expressions.",
    "wear work": "Brush-model tyre wear work per contact passage, N·mm; ``W`` is its stroke "
                 "mean (comprehensive wear work), ``W_camber``/``W_toe`` its parts.",
    "camber mode": "How the brush model turns camber into wear work: ``parts``, ``signed`` or "
                   "``spin`` (:data:`hardpoint.defaults.CamberMode`).",
    "sensitivity": "Screening of the design variables by their share of each response's "
                   "effect, method ``doe``, ``morris`` or ``sobol`` "
                   "(:data:`hardpoint.defaults.SensitivityMethod`); its result is a "
                   "``SensitivityResult``, its decision a ``Selection``.",
    "selection": "The design variables whose share exceeds the threshold, the input of the "
                 "fit and the optimisation.",
    "response surface": "A quadratic polynomial fit of a response over the selected "
                        "variables (the fit stage, ``surfaces.json``).",
    "optimization mode": "How the optimisation judges a design: ``exact`` kinematics or the "
                         "``surrogate`` response surfaces "
                         "(:data:`hardpoint.defaults.OptimizationMode`).",
    "population": "The number of designs per NSGA-II generation (never ``pop_size``).",
    "generations": "The number of NSGA-II generations of a run (never ``n_gen``); a "
                   "``GenerationRecord.generation`` counts those done.",
    "restarts": "Independent NSGA-II runs of one optimisation, seeds ``seed, seed + 1, ...``.",
    "objective": "An expression of responses the optimisation minimises (default "
                 "``Cx - Cs`` and ``Tx - Ts``).",
    "constraint": "An expression of responses with a lower and/or upper bound "
                  "(:class:`hardpoint.optim.constraints.Constraint`); a set of them is a "
                  "``ConstraintSet``, a profile a named set.",
    "guard": "A stroke-wide constraint the paper does not have (:data:`GUARD_RESPONSES`).",
    "slack": "How far outside a bound a value may lie and still meet it, in the constraint's "
             "unit (:class:`hardpoint.optim.constraints.Slack`; ``tolerance_deg``/"
             "``tolerance_mm`` in options and files). Not a build tolerance.",
    "tolerances": "Manufacturing (build) tolerances of the hardpoint coordinates, mm "
                  "(:class:`hardpoint.corner.Tolerances`); the tolerance Monte Carlo and the "
                  "robust search sample them. Not a constraint's slack.",
    "yield": "The share of all tolerance samples (built corners) that assemble and meet "
             "every constraint, with its binomial confidence interval.",
    "robust optimisation": "An optimisation that judges each design over common tolerance "
                           "samples (a quantile or mean + k sigma of each response).",
    "drive": "A quarter-car run over a synthetic terrain, giving duty-weighted wear work per "
             "km.",
    "study": "Every stage from the sweep to the report, set by one study file "
             "(``[optimization]``, ``[travel]`` ...), written into one folder.",
    "stage": "One step of a study (sweep, wear, sensitivity, fit, optimize, compare, drive, "
             "analyses ...), with typed options and a typed run handed forward in memory.",
    "constraint check": "One constraint judged on one design "
                        "(:class:`hardpoint.optim.constraints.ConstraintCheck`: value, "
                        "bounds, signed margin, the slack that decided it, met or not): the "
                        "one shape of a constraint's outcome, from the evaluation to "
                        "``summary.json``, the report and the design server.",
    "view": "A report's shape of a result (``VariableView``, ``ConstraintView``, "
            "``SensitivityView``), built from the documents and runs; the documents' rows are "
            "``VariableChange`` and ``ConstraintCheck`` (a ``ConstraintView`` pairs the "
            "chosen design's check with the baseline's).",
    "source, key": "What an ``InputError`` names: a file or the library's area (``optimisation``,"
                   " ``travel`` ...) and a key or field; the command line and the study loader "
                   "tell the library's fields as flags and study-file keys.",
}
"""The project's terms, one name per concept, as the code, the files and the report use
them. Public names spell ``optimize``/``optimization`` (the command ``hardpoint optimize``,
the study's ``[optimization]``); prose may write "optimisation"."""
