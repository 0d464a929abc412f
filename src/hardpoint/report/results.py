"""The study's results as typed objects, read from the artefacts the stages wrote.

The documents are read by their own typed readers (:class:`OptimizationSummary`,
:class:`FitReport`); this module turns them into the views the sections draw (signed
margins, bound-sitting variables, the feasibility outcome), so no section knows a JSON key.
Optional parts (the feasibility stage, floors, guards) are ``None`` when a run has none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from hardpoint.analyses.summary import AnalysesSummary
from hardpoint.change import CHANGE_DEFINITION
from hardpoint.doe.fit_report import FitReport
from hardpoint.doe.sensitivity import Selection
from hardpoint.drive.report import DriveReport
from hardpoint.drive.wear_report import DriveWearReport
from hardpoint.names import GUARD_RESPONSES
from hardpoint.optim.constraints import ConstraintCheck
from hardpoint.optim.robust_report import RobustComparison
from hardpoint.optim.summary import OnBound, OptimizationSummary
from hardpoint.values import by_value

ON_BOUND_SHARE = 0.01
"""A variable closer to a bound than this share of its range is reported "on the bound"."""


def _num(v: Any) -> float | None:
    return None if v is None else float(v)


def _margin_of(check: ConstraintCheck) -> float | None:
    """The check's signed margin, or its distance inside the bounds for a stored row that
    has none; None without a value."""
    if check.margin is not None or check.value is None:
        return check.margin
    sides = [check.value - check.lower] if check.lower is not None else []
    sides += [check.upper - check.value] if check.upper is not None else []
    return min(sides) if sides else math.inf


@dataclass(frozen=True)
class ConstraintView:
    """One constraint (or guard) of the chosen design beside the baseline, as the report
    shows it: the two :class:`hardpoint.optim.constraints.ConstraintCheck` of the study's
    document, and whether it is an alignment constraint or a stroke-wide guard.

    ``margin`` is signed: the distance inside the allowed range (positive = satisfied, by
    how much; negative = violated, by how much), in the constraint's unit.
    """

    chosen: ConstraintCheck
    baseline: ConstraintCheck | None
    kind: str = "constraint"

    @property
    def name(self) -> str:
        return self.chosen.name

    @property
    def unit(self) -> str:
        return self.chosen.unit

    @property
    def value(self) -> float:
        """The chosen design's value (NaN without one)."""
        return math.nan if self.chosen.value is None else self.chosen.value

    @property
    def satisfied(self) -> bool:
        return self.chosen.satisfied

    @property
    def margin(self) -> float:
        """The chosen design's signed margin (-inf without a value)."""
        m = _margin_of(self.chosen)
        return -math.inf if m is None else m

    @property
    def baseline_value(self) -> float | None:
        return None if self.baseline is None else self.baseline.value

    @property
    def baseline_margin(self) -> float | None:
        return None if self.baseline is None else _margin_of(self.baseline)


@dataclass(frozen=True)
class VariableView:
    """One design variable of the chosen design, as the report shows it (its name, and
    whether it sits on a bound); the document's row is
    :class:`hardpoint.optim.summary.VariableChange`."""

    name: str
    dv: int
    baseline_mm: float
    chosen_mm: float
    lower_mm: float
    upper_mm: float

    @property
    def change_mm(self) -> float:
        return self.chosen_mm - self.baseline_mm

    @property
    def bound(self) -> str | None:
        """"lower" or "upper" when the value sits on that bound (see ON_BOUND_SHARE)."""
        tol = ON_BOUND_SHARE * (self.upper_mm - self.lower_mm)
        if self.chosen_mm - self.lower_mm <= tol:
            return "lower"
        if self.upper_mm - self.chosen_mm <= tol:
            return "upper"
        return None


@dataclass(frozen=True)
class Objective:
    key: str
    definition: str
    before: float
    after: float
    change_pct: float
    floor: float | None = None


@dataclass(frozen=True)
class WearFigure:
    key: str
    before_nmm: float
    after_nmm: float
    change_pct: float


@dataclass(frozen=True)
class FeasibilityOutcome:
    """The feasibility stage's verdict (when the study ran one)."""

    feasible: bool
    binding: tuple[str, ...]
    next_step: str


@dataclass(frozen=True)
class Optimization:
    """The outcome of one optimisation stage (``optimize/`` or ``optimize_surrogate/``)."""

    stage: str
    mode: str
    feasible: bool
    decision: str
    variables_source: str
    objectives: tuple[Objective, ...]
    camber_range_deg: tuple[float, float]
    toe_range_deg: tuple[float, float]
    responses_before: dict[str, float]
    responses_after: dict[str, float]
    constraints: tuple[ConstraintView, ...]
    variables: tuple[VariableView, ...]
    wear: tuple[WearFigure, ...]
    wear_change_definition: str
    n_pareto: int
    n_pareto_feasible: int
    settings: dict[str, Any]
    surrogate_error: dict[str, dict[str, float | str]] | None
    feasibility: FeasibilityOutcome | None
    on_bound: tuple[OnBound, ...] | None

    @property
    def worst(self) -> ConstraintView | None:
        """The constraint with the smallest signed margin (the most violated or tightest)."""
        return min(self.constraints, key=lambda c: c.margin, default=None)

    @property
    def variables_on_bound(self) -> list[VariableView]:
        if self.on_bound is not None:
            names = {item.variable for item in self.on_bound}
            return [v for v in self.variables if v.name in names]
        return [v for v in self.variables if v.bound is not None]

    def wear_figure(self, key: str) -> WearFigure | None:
        return next((w for w in self.wear if w.key == key), None)

    @classmethod
    def of(cls, doc: OptimizationSummary, stage: str) -> Optimization:
        """The view of one ``summary.json`` document (:class:`OptimizationSummary`)."""
        rows = []
        for chosen, base in zip(doc.constraints_chosen, doc.constraints_baseline, strict=True):
            kind = ("guard" if chosen.expression.replace(" ", "") in GUARD_RESPONSES
                    else "constraint")
            rows.append(ConstraintView(chosen, base, kind))
        variables = tuple(VariableView(name, v.dv, v.baseline_mm, v.chosen_mm, v.lower_mm,
                                         v.upper_mm) for name, v in doc.chosen_variables.items())
        search = doc.search
        floors = {} if search is None else search.floors
        objectives = tuple(Objective(k, o.definition, o.before, o.after,
                                     math.nan if o.change_pct is None else o.change_pct,
                                     floors.get(o.expression))
                           for k, o in doc.objectives.items())
        wear = tuple(WearFigure(k, f.before_nmm, f.after_nmm,
                                math.nan if f.change_pct is None else f.change_pct)
                     for k, f in doc.wear.figures.items())
        outcome = None
        if search is not None and search.feasibility is not None:
            steps = [s.text for s in search.next_steps if s.text]
            outcome = FeasibilityOutcome(search.feasibility.feasible,
                                         search.feasibility.binding,
                                         "; ".join(steps))
        err: dict[str, dict[str, float | str]] | None = None
        if doc.surrogate_error is not None:
            err = {r: {"max_abs": math.nan if e.max_abs is None else e.max_abs,
                       "rms": math.nan if e.rms is None else e.rms, "unit": e.unit}
                   for r, e in doc.surrogate_error.items()}
        return cls(
            stage=stage, mode=doc.mode, feasible=doc.feasible, decision=doc.decision,
            variables_source=doc.variables_source, objectives=objectives,
            camber_range_deg=(doc.camber.before_deg, doc.camber.after_deg),
            toe_range_deg=(doc.toe.before_deg, doc.toe.after_deg),
            responses_before={k: v for k, v in doc.responses_before.items() if v is not None},
            responses_after={k: v for k, v in doc.responses_after.items() if v is not None},
            constraints=tuple(rows), variables=variables, wear=wear,
            wear_change_definition=CHANGE_DEFINITION, n_pareto=doc.pareto_designs,
            n_pareto_feasible=doc.pareto_feasible,
            settings=doc.run.to_dict(), surrogate_error=err, feasibility=outcome,
            on_bound=None if search is None else search.on_bound)


@dataclass(frozen=True)
class FitResponse:
    response: str
    r2: float
    adj_r2: float
    rmse: float
    holdout_rmse: float | None
    holdout_max_abs_error: float | None
    n_samples: int
    n_holdout: int
    n_terms: int
    meets_r2_limit: bool


@dataclass(frozen=True)
class FitResult:
    r2_limit: float
    variables: tuple[str, ...]
    responses: tuple[FitResponse, ...]


def fit_result(doc: FitReport) -> FitResult:
    """The view of the fit's statistics (``fit_statistics.json``, :class:`FitReport`)."""
    rows = tuple(FitResponse(r, q.r2, q.adj_r2, q.rmse, q.holdout_rmse,
                             q.holdout_max_abs_error, q.n_samples, q.n_holdout, q.n_terms,
                             q.meets_r2_limit) for r, q in doc.responses.items())
    return FitResult(doc.r2_limit, tuple(doc.meta.get("variables", ())), rows)


@by_value
@dataclass(frozen=True)
class SensitivityView:
    """The sensitivity stage as the report shows it; the computed indices are
    :class:`hardpoint.doe.sensitivity.SensitivityResult`."""

    method: str
    threshold_pct: float
    by: tuple[str, ...]
    selected: tuple[str, ...]
    table: pd.DataFrame


def sensitivity_view(sel: Selection, table: pd.DataFrame) -> SensitivityView:
    """The view of the sensitivity stage: its selection (``selection.json``) and its table
    (``sensitivity.csv``, :meth:`~hardpoint.doe.sensitivity.SensitivityResult.table`)."""
    return SensitivityView(sel.method, sel.threshold_pct, tuple(sel.by), tuple(sel.variables),
                             table)


def load_drive_wear(folder: Path) -> DriveWearReport | None:
    """``drive_wear.json`` of a study's drive stage in ``folder``
    (:class:`DriveWearReport`), or None when the study has none."""
    path = folder / "drive_wear.json"
    return DriveWearReport.load(path) if path.is_file() else None


def load_analyses(folder: Path) -> AnalysesSummary | None:
    """``summary.json`` of a study's analyses stage in ``folder`` (:class:`AnalysesSummary`),
    or None when the study has none."""
    path = folder / "summary.json"
    return AnalysesSummary.load(path) if path.is_file() else None


def load_robust(folder: Path) -> RobustComparison | None:
    """``comparison.json`` of a study's robust stage in ``folder`` (:class:`RobustComparison`),
    or None when the study has none."""
    path = folder / "comparison.json"
    return RobustComparison.load(path) if path.is_file() else None


def operating_range_mm(drive: DriveReport, share: float = 0.005) -> tuple[float, float] | None:
    """Travel range holding all but ``share`` at each end of the drive's samples in contact,
    mm (from its travel histogram); None without one."""
    h = drive.histograms.get("travel_mm")
    if h is None or not h.contact_share or sum(h.contact_share) <= 0.0:
        return None
    cum, total = 0.0, float(sum(h.contact_share))
    lo_i, hi_i = 0, len(h.contact_share) - 1
    for i, s in enumerate(h.contact_share):
        if cum / total <= share:
            lo_i = i
        cum += s
        if cum / total < 1.0 - share:
            hi_i = i + 1
    hi_i = min(hi_i, len(h.contact_share) - 1)
    return float(h.edges[lo_i]), float(h.edges[hi_i + 1])
