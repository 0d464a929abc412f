"""``summary.json``: the typed outcome of one optimisation (built, written and read here).

:meth:`OptimizationSummary.of` builds it from an
:class:`~hardpoint.optim.optimize.OptimizationResult`, the exact sweeps of the baseline and
the chosen design and their wear comparison. Keys are those of the file before this class
existed, plus ``"kind"`` and ``"version"``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

import numpy as np

from hardpoint.change import CHANGE_DEFINITION, change_pct
from hardpoint.io.codec import Coded, at, constant, inline
from hardpoint.io.documents import Document, finite_or_none
from hardpoint.kinematics.sweep import Sweep
from hardpoint.names import RESPONSE_UNITS, dv_number
from hardpoint.optim.constraints import Constraint, ConstraintCheck
from hardpoint.optim.feasibility import FeasibilityResult
from hardpoint.optim.optimize import OptimizationResult
from hardpoint.tyre.report import WearChange
from hardpoint.tyre.wear import WearComparison

SUMMARY_KIND = "hardpoint.optimization_summary"
SUMMARY_VERSION = 2
"""Version 2: every change is ``change_pct = 100 (after / before - 1)``, negative = smaller
after (version 1: ``reduction_pct = 100 (1 - after / before)``, positive = smaller)."""


@dataclass(frozen=True)
class RangeChange(Coded):
    """Range (max - min) of an angle over the stroke before and after, deg."""

    before_deg: float = field(metadata=at("range_before_deg"))
    after_deg: float = field(metadata=at("range_after_deg"))
    change_pct: float | None

    @classmethod
    def of(cls, before: Sweep, after: Sweep, metric: str) -> RangeChange:
        b = float(np.max(getattr(before, metric)) - np.min(getattr(before, metric)))
        a = float(np.max(getattr(after, metric)) - np.min(getattr(after, metric)))
        return cls(b, a, change_pct(b, a))


@dataclass(frozen=True)
class ObjectiveChange(Coded):
    """One objective before (baseline) and after (chosen design); ``definition`` is
    ``"<expression>, <unit>"``."""

    definition: str
    before: float
    after: float
    change_pct: float | None

    @property
    def expression(self) -> str:
        """The objective's expression (``definition`` without its unit)."""
        return self.definition.rpartition(", ")[0] or self.definition


@dataclass(frozen=True)
class VariableChange(Coded):
    """One design variable of the chosen design, mm."""

    dv: int
    baseline_mm: float
    chosen_mm: float
    change_mm: float
    lower_mm: float
    upper_mm: float


@dataclass(frozen=True)
class SurrogateCheck(Coded):
    """Surrogate minus exact value of one response over the re-simulated Pareto designs."""

    max_abs: float | None
    rms: float | None
    mean: float | None
    n: int
    unit: str


@dataclass(frozen=True)
class RunFacts(Coded):
    """How the NSGA-II run went."""

    population: int = field(metadata=at("pop"))
    generations_done: int
    evaluations: int
    seed: int
    weights: tuple[float, ...]
    interrupted: bool
    elapsed_s: float
    travel_min_mm: float = field(metadata=at("travel_mm.min"))
    travel_max_mm: float = field(metadata=at("travel_mm.max"))
    travel_points: int = field(metadata=at("travel_mm.n"))


@dataclass(frozen=True)
class OnBound:
    """A design variable sitting on one side of its box, written
    ``"uca_outer.z (upper)"``."""

    variable: str
    side: Literal["lower", "upper"]

    def to_text(self) -> str:
        return f"{self.variable} ({self.side})"

    @classmethod
    def from_text(cls, text: str) -> OnBound:
        variable, _, side = text.rpartition(" (")
        if not variable or side not in ("lower)", "upper)"):
            raise ValueError("must read '<variable> (lower)' or '<variable> (upper)'")
        return cls(variable, "lower" if side == "lower)" else "upper")


def _on_bound(texts: tuple[str, ...]) -> tuple[OnBound, ...]:
    return tuple(OnBound.from_text(t) for t in texts)


@dataclass(frozen=True)
class FeasibilityFacts(Coded):
    """The feasibility stage on the final design space
    (:class:`~hardpoint.optim.feasibility.FeasibilityResult` without its arrays but the
    best point)."""

    feasible: bool
    best_max_g: float | None
    best_x_mm: tuple[float, ...]
    n_feasible_points: int
    binding: tuple[str, ...]
    on_bound: tuple[OnBound, ...]
    starts: int
    evaluations: int
    elapsed_s: float

    @classmethod
    def of(cls, r: FeasibilityResult) -> FeasibilityFacts:
        return cls(bool(r.feasible), finite_or_none(r.best_max_g),
                   tuple(float(v) for v in r.best_x), int(r.feasible_X.shape[0]),
                   tuple(r.binding), _on_bound(r.on_bound), int(r.starts), int(r.evaluations),
                   float(r.elapsed_s))


@dataclass(frozen=True)
class NextStepFacts(Coded):
    """A checked remedy (:class:`~hardpoint.optim.feasibility.NextStep`)."""

    action: str
    variables: tuple[str, ...]
    half_range_mm: float | None
    best_max_g: float | None
    feasible: bool
    text: str


@dataclass(frozen=True)
class SlackFacts(Coded):
    """The slack that decided "met", per unit."""

    deg: float
    mm: float
    nmm: float


@dataclass(frozen=True)
class MarginFacts(Coded):
    """The chosen design's tightest constraint: ``margin`` signed in ``unit`` (negative =
    not met; None when there is no constraint)."""

    name: str
    margin: float | None
    unit: str


@dataclass(frozen=True)
class RestartFacts(Coded):
    """One NSGA-II run of the restarts."""

    seed: int
    generations: int
    evaluations: int
    optimum: int
    feasible: int


@dataclass(frozen=True)
class SearchFacts(Coded):
    """How the search went beyond NSGA-II itself: the feasibility stage, its remedies, the
    tolerance that decided "met", the chosen design's worst margin and bound-sitting
    variables, the floor the constraints put under each objective, and the restarts.

    Attributes
    ----------
    feasibility : FeasibilityFacts or None
        The stage on the final design space (None when it did not run).
    next_steps : tuple of NextStepFacts
        Checked remedies when the stage found no feasible design.
    notes : tuple of str
        What the run changed on its own (variables added).
    tolerance : SlackFacts
    worst_margin : MarginFacts
    on_bound : tuple of OnBound
        Variables of the chosen design sitting on their box.
    floors : dict of str to float or None
        Least value the constraints allow each objective expression.
    restarts : tuple of RestartFacts
    added_variables : tuple of str
        Variables the run added to a screened set (with the reason in ``notes``).
    """

    feasibility: FeasibilityFacts | None
    next_steps: tuple[NextStepFacts, ...]
    notes: tuple[str, ...]
    tolerance: SlackFacts
    worst_margin: MarginFacts
    on_bound: tuple[OnBound, ...]
    floors: dict[str, float | None]
    restarts: tuple[RestartFacts, ...]
    added_variables: tuple[str, ...] = ()

    @classmethod
    def of(cls, result: OptimizationResult) -> SearchFacts:
        name, margin, unit = result.worst_margin
        return cls(
            feasibility=None if result.feasibility is None
            else FeasibilityFacts.of(result.feasibility),
            next_steps=tuple(NextStepFacts(s.action, tuple(s.variables),
                                           finite_or_none(s.half_range_mm),
                                           finite_or_none(s.best_max_g), s.feasible, s.text)
                             for s in result.next_steps),
            notes=tuple(result.notes),
            tolerance=SlackFacts(result.tolerance.deg, result.tolerance.mm,
                                     result.tolerance.nmm),
            worst_margin=MarginFacts(name, finite_or_none(margin), unit),
            on_bound=_on_bound(result.on_bound), floors=dict(result.floors),
            restarts=tuple(RestartFacts(r.seed, r.generations, r.n_eval, r.n_optimum, r.n_feasible)
                           for r in result.restarts),
            added_variables=tuple(result.added_variables))


@dataclass(frozen=True)
class OptimizationSummary(Document):
    """The document ``summary.json`` of one optimisation.

    Attributes
    ----------
    corner : str
        The baseline corner.
    mode : {"exact", "surrogate"}
    feasible : bool
        Whether a feasible design was found (verified exactly).
    decision : str
        How the chosen design was picked.
    variables_source : str
        Where the design variables came from.
    run : RunFacts
    camber, toe : RangeChange
        Range of camber and toe over the stroke, before and after.
    objectives : dict of str to ObjectiveChange
        ``"f1"``, ``"f2"``.
    responses_before, responses_after : dict of str to float or None
        Responses of the baseline and the chosen design.
    constraints_chosen, constraints_baseline : tuple of ConstraintCheck
    constraint_definitions : tuple of str
    chosen_variables : dict of str to VariableChange
    wear : WearChange
        Wear work before and after (same tyre).
    tyre_assumptions : tuple of str
    pareto_designs, pareto_feasible : int
    surrogate : str or None
        The surfaces used (surrogate mode).
    surrogate_error : dict of str to SurrogateCheck or None
    search : SearchFacts or None
        Feasibility stage, remedies, tolerance, margins, floors and restarts.
    """

    corner: str
    mode: str
    feasible: bool
    decision: str
    variables_source: str
    run: RunFacts = field(metadata=at("settings"))
    change_definition: str = field(default=CHANGE_DEFINITION, init=False, compare=False,
                                   metadata=constant())
    camber: RangeChange
    toe: RangeChange
    objectives: dict[str, ObjectiveChange]
    responses_before: dict[str, float | None] = field(metadata=at("responses.before"))
    responses_after: dict[str, float | None] = field(metadata=at("responses.after"))
    constraints_chosen: tuple[ConstraintCheck, ...] = field(metadata=at("constraints.chosen"))
    constraints_baseline: tuple[ConstraintCheck, ...] = field(
        metadata=at("constraints.baseline"))
    constraint_definitions: tuple[str, ...] = field(metadata=at("constraints.definitions"))
    chosen_variables: dict[str, VariableChange]
    wear: WearChange = field(metadata=inline("wear"))
    tyre_assumptions: tuple[str, ...] = field(metadata=at("wear.tyre_assumptions"))
    pareto_designs: int = field(metadata=at("pareto.designs"))
    pareto_feasible: int = field(metadata=at("pareto.feasible"))
    search: SearchFacts | None = field(default=None, metadata=at(omit_none=True))
    surrogate: str | None = field(default=None, metadata=at(omit_none=True))
    surrogate_error: dict[str, SurrogateCheck] | None = field(
        default=None, metadata=at(omit_none=True))

    @classmethod
    def of(cls, result: OptimizationResult, before: Sweep, after: Sweep,
           wear: WearComparison, tyre_assumptions: tuple[str, ...], variables_source: str,
           surrogate: str | None = None) -> OptimizationSummary:
        """Summarise an optimisation whose chosen design swept ``after`` (baseline
        ``before``)."""
        c = result.chosen
        chosen_vars = {
            v: VariableChange(dv_number(v), float(b), float(x), float(x - b), float(lo),
                              float(hi))
            for v, b, x, lo, hi in zip(result.variables, result.space.baseline_mm,
                                       result.X[c], result.space.lower_mm,
                                       result.space.upper_mm, strict=True)}
        objectives = {}
        for j, text in enumerate(result.objectives):
            b, a = float(result.baseline_F[j]), float(result.F[c, j])
            unit = Constraint(text, text, lower=0.0).unit
            objectives[f"f{j + 1}"] = ObjectiveChange(f"{text}, {unit}", b, a,
                                                      change_pct(b, a))
        errors = None
        if result.surrogate_error is not None:
            errors = {r: SurrogateCheck(finite_or_none(e.max_abs), finite_or_none(e.rms),
                                        finite_or_none(e.mean), int(e.n),
                                        RESPONSE_UNITS[r])
                      for r, e in result.surrogate_error.items()}
        return cls(
            corner=result.baseline.name, mode=result.mode, feasible=bool(result.any_feasible),
            decision=result.message, variables_source=variables_source,
            run=RunFacts(int(result.population), int(result.generations), int(result.n_eval),
                         int(result.seed), tuple(float(w) for w in result.weights),
                         bool(result.interrupted), float(result.elapsed_s),
                         float(before.travel_mm[0]), float(before.travel_mm[-1]),
                         int(before.travel_mm.size)),
            camber=RangeChange.of(before, after, "camber_deg"),
            toe=RangeChange.of(before, after, "toe_deg"),
            objectives=objectives,
            responses_before={k: finite_or_none(v) for k, v in
                              result.baseline_responses.items()},
            responses_after={k: finite_or_none(v) for k, v in result.chosen_responses.items()},
            constraints_chosen=result.constraint_report(),
            constraints_baseline=result.baseline_constraint_report(),
            constraint_definitions=tuple(k.describe() for k in result.constraints),
            chosen_variables=chosen_vars, wear=WearChange.of(wear),
            tyre_assumptions=tuple(tyre_assumptions), pareto_designs=len(result.X),
            pareto_feasible=int(result.feasible.sum()),
            surrogate=None if errors is None else surrogate or "", surrogate_error=errors,
            search=SearchFacts.of(result))

    KIND: ClassVar[str] = SUMMARY_KIND
    VERSION: ClassVar[int] = SUMMARY_VERSION


__all__ = [
    "SUMMARY_KIND",
    "SUMMARY_VERSION",
    "ConstraintCheck",
    "FeasibilityFacts",
    "MarginFacts",
    "NextStepFacts",
    "ObjectiveChange",
    "OnBound",
    "OptimizationSummary",
    "RangeChange",
    "RestartFacts",
    "RunFacts",
    "SearchFacts",
    "SlackFacts",
    "SurrogateCheck",
    "VariableChange",
]
