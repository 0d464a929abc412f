"""Typed options of the pipeline stages (frozen; every default from :mod:`hardpoint.defaults`).

The command line builds these from its arguments, the study from its settings; the stages
of :mod:`hardpoint.pipeline` take them as they are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from hardpoint import defaults as d
from hardpoint.analyses.maps import SteerGuards
from hardpoint.corner import Corner
from hardpoint.doe.design_variables import DesignSpace
from hardpoint.doe.sensitivity import Selection
from hardpoint.doe.surrogate import ResponseSurfaces
from hardpoint.errors import InputError
from hardpoint.io.checks import (
    MAX_SAMPLES,
    check_count,
    check_drive,
    check_drive_memory,
    check_drive_seeds,
    check_optimization,
    check_robust_samples,
    check_sweep_memory,
)
from hardpoint.io.study_file import DriveSettings
from hardpoint.joints import JointSet
from hardpoint.names import COMPLIANCE_RESPONSES, LOAD_RESPONSES, RESPONSES, STEERED_RESPONSES
from hardpoint.optim.build_ready import BuildReadySettings
from hardpoint.optim.constraints import (
    DEFAULT_CONSTRAINTS,
    DEFAULT_SLACK,
    ConstraintSet,
    Slack,
    used_responses,
)
from hardpoint.optim.robust import RobustSettings
from hardpoint.travel import Travel

SCREEN_BY: tuple[str, ...] = used_responses(d.OBJECTIVES, DEFAULT_CONSTRAINTS)
"""The default screening responses: every response of the default objectives and
constraints (the paper's, the guards')."""


OPTIMIZATION = "optimisation"
"""The source an :class:`OptimizeOptions` refusal names (its key is the field)."""


@dataclass(frozen=True)
class SpaceOptions:
    """Half-ranges of the design variables: ``baseline ± half_range_mm``, with per-variable
    ``half_range_override_mm``."""

    half_range_mm: float = d.HALF_RANGE_MM
    half_range_override_mm: dict[str, float] = field(default_factory=dict)
    source: str = field(default="space", compare=False, repr=False)
    key: str = field(default="half_range_mm", compare=False, repr=False)

    def __post_init__(self) -> None:
        if not self.half_range_mm > 0.0:  # also catches NaN
            raise InputError(self.source, self.key, self.half_range_mm,
                             "must be a half-range > 0 mm")

    def space(self, corner: Corner, variables: tuple[str, ...] | None = None,
              extra_mm: dict[str, float] | None = None) -> DesignSpace:
        """The design space of ``variables`` (default all 24) on ``corner``; ``extra_mm``
        (e.g. the half-ranges recorded in a selection) is applied under the overrides."""
        given = {**(extra_mm or {}), **self.half_range_override_mm}
        return DesignSpace.from_corner(corner, variables, half_range_mm=self.half_range_mm,
                                       half_range_override_mm=given, source=self.source)


@dataclass(frozen=True)
class SweepOptions:
    """``hardpoint sweep``: the stroke and a rack travel held through it (mm)."""

    travel: Travel = field(default_factory=Travel)
    rack_mm: float = 0.0


@dataclass(frozen=True)
class WearOptions:
    """``hardpoint wear``: the stroke and the brush model's camber route."""

    travel: Travel = field(default_factory=Travel)
    camber_mode: d.CamberMode = d.CAMBER_MODE

    def __post_init__(self) -> None:
        if self.camber_mode not in d.CAMBER_MODES:
            raise InputError("wear", "camber_mode", self.camber_mode,
                             f"expected one of {', '.join(d.CAMBER_MODES)}")


@dataclass(frozen=True)
class SensitivityOptions:
    """``hardpoint sensitivity``: method, design space, sample size, seed and threshold."""

    method: d.SensitivityMethod = d.SENSITIVITY_METHOD
    space: SpaceOptions = field(default_factory=SpaceOptions)
    samples: int | None = None
    seed: int = d.SEED
    threshold_pct: float = d.THRESHOLD_PCT
    travel: Travel = field(default_factory=Travel)
    by: tuple[str, ...] = SCREEN_BY
    """Responses whose shares select a variable (default: every one the default objectives
    and constraints use; ``defaults.SELECTION_RESPONSES`` is the source study's rule)."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.threshold_pct < 100.0:
            raise InputError("sensitivity", "threshold_pct", self.threshold_pct,
                             "must be in [0, 100)")
        check_by(self.by)
        if self.samples is not None:
            check_count("sensitivity", "samples", self.samples, MAX_SAMPLES,
                        reason="the indices have long converged")
            check_sweep_memory(self.samples, self.travel.points, "sensitivity", "samples")


def check_by(by: tuple[str, ...], source: str = "sensitivity", key: str = "by") -> None:
    """Refuse an empty or unknown list of screening responses."""
    if not by:
        raise InputError(source, key, list(by), "give at least one response")
    for name in by:
        if name not in RESPONSES:
            raise InputError(source, key, name,
                             f"unknown response (expected: {', '.join(RESPONSES)})")


@dataclass(frozen=True)
class FitOptions:
    """``hardpoint fit``: the variables (a selection, a selection file, or a DOE selection
    run here) and the response-surface settings.

    ``selection`` is the sensitivity stage's selection handed over in memory (a study);
    ``selection_file`` is read when it is None, and otherwise only names where it lies."""

    selection_file: Path | None = None
    selection: Selection | None = field(default=None, compare=False)
    space: SpaceOptions = field(default_factory=SpaceOptions)
    threshold_pct: float = d.THRESHOLD_PCT
    squares: bool = False
    samples_per_term: float = d.SAMPLES_PER_TERM
    holdout: int | None = None
    seed: int = d.SEED
    travel: Travel = field(default_factory=Travel)

    def __post_init__(self) -> None:
        if self.holdout is not None and self.holdout < 1:
            raise InputError("fit", "holdout", self.holdout, "must be >= 1")


@dataclass(frozen=True)
class OptimizeOptions:
    """``hardpoint optimize``.

    Attributes
    ----------
    mode : {"exact", "surrogate"}
    variables : str or tuple of str
        ``"selected"`` (the selection file, or a DOE selection run here), ``"all"``,
        ``"published"``, a comma list of ``"<point>.<axis>"`` (the command line) or those
        names as a tuple (a study file's list).
    selection_file, surrogate_file : Path or None
        ``selection.json`` of the sensitivity; ``surfaces.json`` of the fit (surrogate
        mode; default: fitted here).
    selection, surfaces : Selection, ResponseSurfaces or None
        The same handed over in memory by an earlier stage (a study); the file is then
        not read, its path only names where they lie.
    resume : bool
        Continue from the checkpoint in the output folder.
    trust_checkpoint : bool
        With ``resume``, read the pickle checkpoint (``checkpoint.pkl``) of an older
        hardpoint, which is refused otherwise (unpickling runs code); the run's next
        checkpoint is written as ``checkpoint.npz``.
    restarts : int
        Independent NSGA-II runs (seeds ``seed, seed + 1, ...``), fronts merged.
    feasibility_starts : int
        Starts of the feasibility stage (0 skips it).
    tolerance : Slack
        How far outside a bound still counts as met.
    """

    mode: d.OptimizationMode = d.OPTIMIZATION_MODE
    variables: str | tuple[str, ...] = "selected"
    selection_file: Path | None = None
    threshold_pct: float = d.THRESHOLD_PCT
    space: SpaceOptions = field(default_factory=SpaceOptions)
    surrogate_file: Path | None = None
    selection: Selection | None = field(default=None, compare=False)
    surfaces: ResponseSurfaces | None = field(default=None, compare=False)
    constraints: ConstraintSet = DEFAULT_CONSTRAINTS
    objectives: tuple[str, ...] = d.OBJECTIVES
    weights: tuple[float, ...] = d.WEIGHTS
    population: int = d.POPULATION
    generations: int = d.GENERATIONS
    seed: int = d.SEED
    checkpoint_every: int = d.CHECKPOINT_EVERY
    resume: bool = False
    trust_checkpoint: bool = False
    travel: Travel = field(default_factory=Travel)
    restarts: int = d.RESTARTS
    feasibility_starts: int = d.FEASIBILITY_STARTS
    tolerance: Slack = DEFAULT_SLACK
    steered: SteerGuards | None = None
    """Where the guards at full lock (``scrub_lock_max_mm`` ...) are evaluated; needed when
    a constraint or objective uses one."""
    robust: RobustSettings | None = None
    """Judge every design over common tolerance samples (``optimize --robust``)."""
    build_ready: BuildReadySettings | None = field(default_factory=BuildReadySettings)
    """Deliver the build-ready design (``chosen.toml``) beside the on-paper optimum
    (``nominal.toml``); None delivers the on-paper optimum (``build_ready = false``)."""
    decision: str = d.DECISION
    """How the compromise is picked: ``"literal"`` weights in degrees, or ``"scaled"``."""
    thermal: bool = False
    """The constraints must hold at both extreme temperatures of the corner's
    ``[materials]`` too (``thermal = true``, ``optimize --thermal``;
    :class:`~hardpoint.pipeline.thermal.ThermalModel`)."""
    compliance: ComplianceCheck | None = None
    """The joint stiffness and design loads of the compliance responses
    (``compliance_steer_lateral_deg_per_kn`` ...); needed when one is used."""

    @property
    def used_names(self) -> frozenset[str]:
        """Every name the constraints and the objectives use."""
        from hardpoint.expressions import parse_expression

        return frozenset(self.constraints.responses).union(
            n for text in self.objectives for n in parse_expression(text, "objectives"))

    @property
    def steered_responses(self) -> tuple[str, ...]:
        """The guards at full lock the constraints and objectives use (they need the
        ``steered`` evaluation), sorted."""
        return tuple(sorted(self.used_names.intersection(STEERED_RESPONSES)))

    @property
    def compliance_responses(self) -> tuple[str, ...]:
        """The compliance responses the constraints and objectives use (they need the
        static-load analysis of every design, :class:`ComplianceCheck`), sorted."""
        return tuple(sorted(self.used_names.intersection(COMPLIANCE_RESPONSES)))

    @property
    def load_responses(self) -> tuple[str, ...]:
        """The load-weighted responses (``W_load``) the constraints and objectives use (they
        need the load-weighted evaluation, :mod:`hardpoint.analyses.tyre_load`), sorted."""
        return tuple(sorted(self.used_names.intersection(LOAD_RESPONSES)))

    @property
    def selected(self) -> bool:
        """Whether the variables are the screened selection (``variables="selected"``)."""
        return isinstance(self.variables, str) and self.variables.strip() == "selected"

    @property
    def screen_by(self) -> tuple[str, ...]:
        """The responses a DOE selection run for this optimisation ranks the variables by:
        every response its objectives and constraints use."""
        return used_responses(self.objectives, self.constraints)

    def __post_init__(self) -> None:
        lock = self.steered_responses
        if self.compliance_responses and (self.robust is not None or self.mode != "exact"
                                          or self.compliance is None):
            raise InputError("options", "constraints", ", ".join(self.compliance_responses),
                             "the compliance responses are evaluated in exact mode only (not "
                             "robust, not surrogate), with the joints' stiffness given")
        if self.load_responses and (self.robust is not None or self.mode != "exact"):
            raise InputError(OPTIMIZATION, "objectives", ", ".join(self.load_responses),
                             "the load-weighted wear is evaluated in exact mode only (not "
                             "robust, not surrogate)")
        if self.robust is not None and (self.mode != "exact" or self.steered is not None):
            raise InputError(OPTIMIZATION, "robust", self.mode,
                             "a robust optimisation needs mode 'exact' and no full-lock "
                             "guards")
        if self.thermal and (self.mode != "exact" or self.robust is not None):
            raise InputError(OPTIMIZATION, "thermal", True,
                             "the constraints at the extreme temperatures need mode 'exact' "
                             "and no robust search (the surrogate and the robust model judge "
                             "the reference temperature only)")
        if lock and self.steered is None:
            raise InputError(OPTIMIZATION, "steered", None,
                             f"{', '.join(lock)} need the full-lock rack travel "
                             "(a [steered] table in the study file)")
        for key, least in (("restarts", 1), ("feasibility_starts", 0)):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise InputError(OPTIMIZATION, key, value, f"must be an integer >= {least}")
        if self.decision not in d.DECISIONS:
            raise InputError(OPTIMIZATION, "decision", self.decision,
                             f"expected one of {', '.join(d.DECISIONS)}")
        if self.mode not in d.OPTIMIZATION_MODES:
            raise InputError(OPTIMIZATION, "mode", self.mode,
                             f"expected one of {', '.join(d.OPTIMIZATION_MODES)}")
        for key, least in (("population", 4), ("generations", 1), ("checkpoint_every", 1)):
            if getattr(self, key) < least:
                raise InputError(OPTIMIZATION, key, getattr(self, key), f"must be >= {least}")
        check_optimization(self.population, self.generations, self.restarts, OPTIMIZATION)
        check_sweep_memory(self.population, self.travel.points, OPTIMIZATION, "population")
        if self.robust is not None:
            check_robust_samples(self.robust.samples, self.population)
        if not self.selected and (self.selection_file is not None
                                                     or self.selection is not None):
            raise InputError(OPTIMIZATION, "selection_file", str(self.selection_file),
                             "only used with variables 'selected'")


@dataclass(frozen=True)
class DriveOptions:
    """``hardpoint drive``: terrain, speed, distance, seed and tyre options.

    ``terrain_preset`` names the terrain (:data:`hardpoint.drive.terrain.TERRAIN_PRESETS`);
    ``terrain_class`` (ISO 8608 class of the background) and ``rock_population``
    (:data:`hardpoint.drive.terrain.ROCK_POPULATIONS`) override the preset's when given;
    ``craters`` / ``rocks`` false leave the craters / rocks out.
    """

    terrain_preset: str = d.DRIVE_TERRAIN_PRESET
    terrain_class: str | None = None
    rock_population: str | None = None
    craters: bool = True
    rocks: bool = True
    speed_kmh: float = d.DRIVE_SPEED_KMH
    distance_km: float = d.DRIVE_DISTANCE_KM
    seed: int = d.SEED
    tyre_damping_n_s_per_m: float | None = None
    camber_mode: d.CamberMode = d.CAMBER_MODE

    def __post_init__(self) -> None:
        from hardpoint.drive import terrain

        if self.terrain_preset not in terrain.TERRAIN_PRESETS:
            raise InputError("drive", "terrain_preset", self.terrain_preset,
                             f"expected one of {', '.join(terrain.TERRAIN_PRESETS)}")
        if self.terrain_class is not None and self.terrain_class not in terrain.CLASSES:
            raise InputError("drive", "terrain_class", self.terrain_class,
                             f"expected an ISO 8608 class {', '.join(terrain.CLASSES)}")
        if (self.rock_population is not None
                and self.rock_population not in terrain.ROCK_POPULATIONS):
            raise InputError("drive", "rock_population", self.rock_population,
                             f"expected one of {', '.join(terrain.ROCK_POPULATIONS)}")
        for key, value in (("speed_kmh", self.speed_kmh), ("distance_km", self.distance_km)):
            if not (math.isfinite(value) and value > 0.0):
                raise InputError("drive", key, value, "must be a finite number > 0")
        check_drive(self.distance_km, self.speed_kmh)
        check_drive_memory(self.distance_km)
        damping = self.tyre_damping_n_s_per_m
        if damping is not None and not (math.isfinite(damping) and damping >= 0.0):
            raise InputError("drive", "tyre_damping_n_s_per_m", damping,
                             "must be a finite number >= 0, N s/m")
        if self.seed < 0:
            raise InputError("drive", "seed", self.seed, "must be >= 0")


@dataclass(frozen=True)
class DriveWearOptions:
    """A study's ``drive`` stage: the ``[drive]`` section, the study's travel (the sweep of
    both designs) and its camber mode."""

    drive: DriveSettings
    travel: Travel = field(default_factory=Travel)
    camber_mode: d.CamberMode = d.CAMBER_MODE

    def __post_init__(self) -> None:
        # the bounds of the command line and the study file (hardpoint.io.checks)
        drive = self.drive
        check_drive(drive.distance_km, drive.speed_kmh)
        check_drive_seeds(len(drive.seeds))
        check_drive_memory(drive.distance_km)


@dataclass(frozen=True)
class RobustCompareOptions:
    """A study's ``robust`` stage: the baseline, the nominal and the robust optimum judged
    as built over the same fresh tolerance samples
    (:func:`hardpoint.optim.robust.compare_as_built`).

    Attributes
    ----------
    robust : RobustSettings
        The robust search's settings (its samples are evaluated too).
    constraints : ConstraintSet
        Those of the yield.
    objectives : tuple of str
    travel : Travel
    check_samples : int
        The fresh samples.
    check_seed : int or None
        Their seed; default the search's seed + 1 (other samples than the search's).
    """

    robust: RobustSettings
    constraints: ConstraintSet = DEFAULT_CONSTRAINTS
    objectives: tuple[str, ...] = d.OBJECTIVES
    travel: Travel = field(default_factory=Travel)
    check_samples: int = d.ROBUST_CHECK_SAMPLES
    check_seed: int | None = None

    def __post_init__(self) -> None:
        check_count("robust", "check_samples", self.check_samples, MAX_SAMPLES,
                    reason="the yield's interval is already narrow", least=2)
        # the curves of three designs (baseline, nominal and robust optimum) are kept
        check_sweep_memory(3 * self.check_samples, self.travel.points, "robust",
                           "check_samples")

    @property
    def seed(self) -> int:
        """The check samples' seed."""
        return self.robust.seed + 1 if self.check_seed is None else self.check_seed


@dataclass(frozen=True)
class AnalysesOptions:
    """A study's ``analyses`` stage: the standard analyses of the baseline and the chosen
    design; ``axle`` ("front" or "rear") is the corner's axle for the anti-geometry."""

    axle: str = "front"


@dataclass(frozen=True, eq=False)
class ComplianceCheck:
    """What the compliance responses of an optimisation need: each design's joint
    stiffness (``joints_for(corner)``) and the design loads at the contact patch, N."""

    joints_for: Callable[[Corner], JointSet]
    lateral_n: float = 490.0
    braking_n: float = 1000.0


@dataclass(frozen=True)
class EnvelopeOptions:
    """A study's ``envelope`` stage: the spring and damper sizing and the load-weighted
    wear of the baseline and the chosen design over ``travel``."""

    travel: Travel = field(default_factory=Travel)


@dataclass(frozen=True)
class ThermalOptions:
    """A study's ``thermal`` stage: the alignment and the ``constraints`` of the baseline and
    the chosen design at the corner's extreme temperatures, over ``travel``."""

    travel: Travel = field(default_factory=Travel)
    constraints: ConstraintSet = DEFAULT_CONSTRAINTS


@dataclass(frozen=True)
class ComplianceOptions:
    """A study's ``compliance`` stage: the static-load analysis of the baseline and the chosen
    design at the design position, with the design lateral and braking loads, N."""

    lateral_n: float = 490.0
    braking_n: float = 1000.0


__all__ = [
    "AnalysesOptions",
    "ComplianceOptions",
    "DriveOptions",
    "DriveWearOptions",
    "EnvelopeOptions",
    "FitOptions",
    "OptimizeOptions",
    "RobustCompareOptions",
    "SensitivityOptions",
    "SpaceOptions",
    "SweepOptions",
    "ThermalOptions",
    "Travel",
    "WearOptions",
]
