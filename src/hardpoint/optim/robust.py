"""Robust optimisation: designs judged as they will be built, within their tolerances.

:class:`RobustModel` is a :class:`~hardpoint.optim.optimize.ResponseModel` for
:func:`~hardpoint.optim.optimize.optimize`. Every individual is evaluated at its nominal
hardpoints and at S *common random* tolerance samples: the same offsets (drawn once, from a
seed, by :mod:`hardpoint.doe.tolerance`) for every individual of every generation, so that
two designs are compared on the same built corners and the search sees no sampling noise
between generations. From the S built corners of each design it returns:

* robust objectives: for each objective expression, its ``quantile`` (e.g. 0.95: the value
  that 95 % of the built corners do not exceed; objectives are minimised) or its
  ``mean + k_sigma * std`` over the samples that assemble;
* one constraint, the yield: ``yield >= min_yield``, where the yield is the share of the S
  samples that assemble and meet every constraint. It is given to the optimiser as
  ``g = Q_min_yield(v)``, the empirical ``min_yield`` quantile (inverted CDF) of each
  sample's worst normalised violation ``v = max_j g_j`` (a sample that cannot assemble has
  ``v = PENALTY``). ``g <= 0`` holds exactly when at least ``ceil(min_yield S)`` samples
  meet every constraint, i.e. when ``yield >= min_yield``; unlike the yield itself, ``g``
  also says by how much an infeasible design misses, which the search needs.

The nominal responses of each design are returned as its responses (for the tables).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint import defaults
from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import Corner, Tolerances
from hardpoint.doe.tolerance import (
    CONFIDENCE,
    DEFAULT_TOLERANCE_MM,
    PERCENTILES,
    PointsEvaluator,
    Statistics,
    Yield,
    meets_constraints,
    percentile_band,
    sampled_offsets,
    statistics,
    yield_of,
)
from hardpoint.errors import InputError
from hardpoint.executor import Executor, InProcessExecutor, concatenate, run_chunked
from hardpoint.io.checks import MAX_ROBUST_SAMPLES, check_count
from hardpoint.io.documents import finite_or_none
from hardpoint.names import POINTS, RESPONSES
from hardpoint.optim.constraints import ConstraintSet
from hardpoint.optim.optimize import (
    OBJECTIVES,
    PENALTY,
    ModelOutput,
    OptimizationResult,
    objectives,
)
from hardpoint.optim.robust_report import (
    BASELINE,
    ROBUST_OPTIMUM,
    BuiltDesign,
    ConstraintLimit,
    RobustComparison,
    Spread,
    YieldEstimate,
)
from hardpoint.values import by_value

DEFAULT_ROBUST_SAMPLES = defaults.ROBUST_SAMPLES
DEFAULT_QUANTILE = defaults.ROBUST_QUANTILE
DEFAULT_MIN_YIELD = defaults.ROBUST_MIN_YIELD
DEFAULT_CHECK_SAMPLES = defaults.ROBUST_CHECK_SAMPLES


@dataclass(frozen=True)
class RobustSettings:
    """How a design is judged over its tolerances.

    Attributes
    ----------
    samples : int
        Common random tolerance samples per design (S >= 2).
    quantile : float or None
        Objective statistic: this quantile over the samples (0 < q < 1).
    k_sigma : float or None
        Or ``mean + k_sigma * std`` (give exactly one of ``quantile`` and ``k_sigma``).
    min_yield : float or None
        Constraint ``yield >= min_yield`` (0 < y <= 1); None: no yield constraint.
    seed : int
        Seeds the tolerance samples.
    """

    samples: int = DEFAULT_ROBUST_SAMPLES
    quantile: float | None = DEFAULT_QUANTILE
    k_sigma: float | None = None
    min_yield: float | None = DEFAULT_MIN_YIELD
    seed: int = 1

    def __post_init__(self) -> None:
        src = "robust"
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) \
                or self.samples < 2:
            raise InputError(src, "samples", self.samples, "must be a whole number >= 2")
        check_count(src, "samples", self.samples, MAX_ROBUST_SAMPLES, least=2,
                    reason="every design of every generation is evaluated over all of them; "
                           "the quantile has long converged")
        if (self.quantile is None) == (self.k_sigma is None):
            raise InputError(src, "quantile/k_sigma", (self.quantile, self.k_sigma),
                             "give exactly one of quantile and k_sigma")
        if self.quantile is not None and not 0.0 < self.quantile < 1.0:
            raise InputError(src, "quantile", self.quantile, "must be in (0, 1)")
        if self.k_sigma is not None and not (math.isfinite(self.k_sigma)
                                             and self.k_sigma >= 0.0):
            raise InputError(src, "k_sigma", self.k_sigma, "must be a finite number >= 0")
        if self.min_yield is not None and not 0.0 < self.min_yield <= 1.0:
            raise InputError(src, "min_yield", self.min_yield, "must be in (0, 1]")

    @property
    def statistic(self) -> str:
        """The objective statistic in words, e.g. ``"q0.95"`` or ``"mean+2sigma"``."""
        return f"q{self.quantile:g}" if self.quantile is not None \
            else f"mean+{self.k_sigma:g}sigma"

    @property
    def g_names(self) -> tuple[str, ...]:
        """Names of the constraints the model returns."""
        return () if self.min_yield is None else (f"yield>={self.min_yield:g}",)

    def describe(self) -> str:
        """One line, e.g. ``"32 tolerance samples, q0.95 of each objective, yield >= 0.99"``."""
        text = f"{self.samples} common tolerance samples, {self.statistic} of each objective"
        return text + ("" if self.min_yield is None else f", yield >= {self.min_yield:g}")


@by_value
@dataclass(frozen=True)
class RobustAssessment:
    """A design set judged over the common tolerance samples.

    Attributes
    ----------
    nominal : ModelOutput
        Responses of the designs as drawn.
    samples : dict of str to ndarray (n, S)
        Responses of every built corner (NaN where it cannot assemble).
    sample_ok : ndarray of bool, (n, S)
    passed : ndarray of bool, (n, S)
        Built corner assembles and meets every constraint.
    violation : ndarray (n, S)
        Worst normalised constraint of each built corner (PENALTY if it cannot assemble).
    objectives : ndarray (n, n_obj)
        The robust statistic of each objective (NaN if fewer than 2 samples assemble).
    nominal_objectives : ndarray (n, n_obj)
    yields : ndarray (n,)
    g : ndarray (n, len(settings.g_names))
    curves : dict of str to ndarray (n, S + 1, n_travel) or None
        With ``assess(..., curves=True)``: ``camber_deg`` and ``toe_deg`` of each design as
        drawn (index 0) and of its built corners (1 .. S).
    """

    nominal: ModelOutput
    samples: dict[str, FloatArray]
    sample_ok: BoolArray
    passed: BoolArray
    violation: FloatArray
    objectives: FloatArray
    nominal_objectives: FloatArray
    yields: FloatArray
    g: FloatArray
    curves: dict[str, FloatArray] | None = None


@dataclass(frozen=True, eq=False)
class RobustModel:
    """A :class:`~hardpoint.optim.optimize.ResponseModel` of designs as built (see module).

    Attributes
    ----------
    corner : Corner
        The baseline (Km is measured from its KPI).
    constraints : ConstraintSet
        Those a built corner must meet to count in the yield.
    objective_expressions : tuple of str
        As given to :func:`~hardpoint.optim.optimize.optimize`.
    settings : RobustSettings
    tolerances : Tolerances or None
        Default: ``corner.tolerances``, or uniform +/-0.5 mm.
    travel_mm : ndarray or None
    executor : Executor or None
        Where the n (S + 1) sweeps of a population run (default: here).
    """

    corner: Corner
    constraints: ConstraintSet
    objective_expressions: tuple[str, ...] = OBJECTIVES
    settings: RobustSettings = field(default_factory=RobustSettings)
    tolerances: Tolerances | None = None
    travel_mm: FloatArray | None = None
    executor: Executor | None = field(default=None, compare=False)

    @property
    def tolerances_used(self) -> Tolerances:
        """The tolerances of the samples."""
        return (self.tolerances or self.corner.tolerances
                or Tolerances.uniform(DEFAULT_TOLERANCE_MM))

    @property
    def g_names(self) -> tuple[str, ...]:
        """Names of the constraint columns of the output (before ``assembly``)."""
        return self.settings.g_names

    def offsets(self) -> FloatArray:
        """The common tolerance offsets (S, 11, 3), mm: the same on every call (drawn once
        per model; a read-only array)."""
        return self._offsets

    @functools.cached_property
    def _offsets(self) -> FloatArray:
        out = sampled_offsets(self.tolerances_used, self.settings.samples, self.settings.seed,
                              source="robust")
        out.setflags(write=False)
        return out

    def model_id(self) -> str:
        """A label for the checkpoint fingerprint (a resumed run must use the same)."""
        tol = self.tolerances_used
        digest = hashlib.sha256(repr(tol.distribution).encode() + tol.scale_mm.tobytes()
                                + tol.limit_mm.tobytes()).hexdigest()[:16]
        return f"robust:{self.settings!r}:{digest}"

    def assess(self, points: npt.ArrayLike, *, curves: bool = False) -> RobustAssessment:
        """Evaluate designs (n, 11, 3) mm at their nominal points and over the samples
        (with ``curves``, keep the camber and toe curves of every one)."""
        pts = np.asarray(points, dtype=np.float64)
        n, s = pts.shape[0], self.settings.samples
        built = np.concatenate([pts[:, None], pts[:, None] + self.offsets()[None]], axis=1)
        parts, _ = run_chunked(PointsEvaluator(self.corner, self.travel_mm, curves),
                               built.reshape(n * (s + 1), *pts.shape[1:]),
                               self.executor or InProcessExecutor())
        values = concatenate(parts)
        table = {r: values[r].reshape(n, s + 1) for r in RESPONSES}
        ok = values["ok"].reshape(n, s + 1)
        failure = values["failure"].reshape(n, s + 1)
        nominal_r = {r: v[:, 0] for r, v in table.items()}
        nominal_ok = ok[:, 0] & np.all([np.isfinite(v) for v in nominal_r.values()], axis=0)
        nominal = ModelOutput(nominal_r, nominal_ok, tuple(
            None if o else (f or "a response is not finite")
            for o, f in zip(nominal_ok, failure[:, 0].tolist(), strict=True)))
        samples = {r: v[:, 1:] for r, v in table.items()}
        flat = {r: v.reshape(-1) for r, v in samples.items()}
        sample_ok = ok[:, 1:] & np.all([np.isfinite(v) for v in samples.values()], axis=0)
        with np.errstate(invalid="ignore"):
            G = self.constraints.g(flat)
            worst = G.max(axis=1) if G.shape[1] else np.zeros(n * s)
        violation = np.where(sample_ok.reshape(-1), worst, PENALTY).reshape(n, s)
        violation = np.nan_to_num(violation, nan=PENALTY)
        passed = sample_ok & (violation <= 0.0)
        F_samples = objectives(flat, self.objective_expressions).reshape(n, s, -1)
        F = np.full((n, F_samples.shape[2]), np.nan)
        for i in range(n):
            good = F_samples[i][sample_ok[i]]
            if good.shape[0] < 2:
                continue
            if self.settings.quantile is not None:
                F[i] = np.quantile(good, self.settings.quantile, axis=0)
            else:
                assert self.settings.k_sigma is not None
                F[i] = good.mean(axis=0) + self.settings.k_sigma * good.std(axis=0, ddof=1)
        if self.settings.min_yield is not None:
            g = np.quantile(violation, self.settings.min_yield, axis=1,
                            method="inverted_cdf")[:, None]
        else:
            g = np.zeros((n, 0))
        return RobustAssessment(
            nominal=nominal, samples=samples, sample_ok=sample_ok, passed=passed,
            violation=violation, objectives=F,
            nominal_objectives=objectives(nominal.responses, self.objective_expressions),
            yields=passed.mean(axis=1), g=g,
            curves=None if not curves else {
                m: values[m].reshape(n, s + 1, -1) for m in ("camber_deg", "toe_deg")})

    def __call__(self, points: FloatArray) -> ModelOutput:
        a = self.assess(points)
        ok = a.nominal.ok & np.all(np.isfinite(a.objectives), axis=1)
        failure = tuple(f if f is not None or o else "fewer than 2 tolerance samples assemble"
                        for f, o in zip(a.nominal.failure, ok, strict=True))
        return ModelOutput(a.nominal.responses, ok, failure, objectives=a.objectives, g=a.g)


def robust_optimize(corner: Corner, variables: Any, settings: RobustSettings, *,
                    constraints: ConstraintSet,
                    objective_expressions: Sequence[str] = OBJECTIVES,
                    tolerances: Tolerances | None = None, executor: Executor | None = None,
                    travel_mm: npt.ArrayLike | None = None,
                    **kwargs: Any) -> tuple[Any, RobustModel]:
    """:func:`~hardpoint.optim.optimize.optimize` with every individual judged by a
    :class:`RobustModel` (exact kinematics; the model is also the final re-simulation, so
    the result's ``F`` and ``G`` are the robust objectives and the yield constraint, its
    ``responses`` the nominal ones). Other keyword arguments go to ``optimize``.

    Returns
    -------
    (OptimizationResult, RobustModel)
    """
    from hardpoint.optim.optimize import optimize

    if kwargs.get("mode", "exact") != "exact":
        raise InputError("optimisation", "mode", kwargs["mode"],
                         "a robust optimisation evaluates exactly (mode 'exact')")
    travel = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
    model = RobustModel(corner, constraints, tuple(objective_expressions), settings,
                        tolerances, travel, executor)
    result = optimize(corner, variables, constraints=constraints,
                      objective_expressions=objective_expressions, exact_model=model,
                      travel_mm=travel, model_id=model.model_id(), **kwargs)
    return result, model


def write_robust_summary(model: RobustModel, result: OptimizationResult, out: Path, *,
                         check_samples: int = DEFAULT_CHECK_SAMPLES) -> Path:
    """Write ``robust.json``: the baseline and the chosen design of a robust search judged
    as built (:func:`compare_as_built`: over the search's samples and ``check_samples``
    fresh ones, seed the search's + 1), a :class:`RobustComparison` document."""
    doc = compare_as_built(model, {BASELINE: result.baseline.points,
                                   ROBUST_OPTIMUM: result.chosen_corner.points},
                           check_samples=check_samples, check_seed=model.settings.seed + 1)
    return doc.save(out / "robust.json")


def describe_tolerances(tolerances: Tolerances) -> str:
    """The tolerances in words, grouped, e.g. ``"uniform ±0.5 mm on every coordinate"``."""
    groups: dict[str, list[str]] = {}
    for c in tolerances.coordinates:
        groups.setdefault(tolerances.describe(c), []).append(c)
    total = 3 * len(POINTS)
    parts = []
    for text, coords in groups.items():
        where = ("every coordinate" if len(coords) == total else
                 f"{len(coords)} coordinates" if len(coords) > 4 else ", ".join(coords))
        parts.append(f"{text} on {where}")
    held = total - len(tolerances.coordinates)
    if held:
        parts.append(f"{held} coordinates held at nominal")
    return "; ".join(parts)


def _spread(s: Statistics) -> Spread:
    return Spread(finite_or_none(s.mean), finite_or_none(s.std),
                  {k: finite_or_none(v) for k, v in s.percentiles.items()}, s.n)


def _estimate(y: Yield) -> YieldEstimate:
    return YieldEstimate(y.value, y.low, y.high, y.passed, y.n)


def _row(values: npt.ArrayLike) -> tuple[float | None, ...]:
    return tuple(finite_or_none(v) for v in np.asarray(values, dtype=np.float64).ravel())


def compare_as_built(model: RobustModel, designs: Mapping[str, npt.ArrayLike], *,
                     check_samples: int, check_seed: int) -> RobustComparison:
    """Judge designs as built, side by side (the :class:`RobustComparison` document).

    Every design is evaluated at its drawn hardpoints, over ``model``'s own common samples
    (what the robust search saw) and over ``check_samples`` fresh common samples drawn
    with ``check_seed`` (the figures to trust: a design tuned to the search's samples is
    not flattered by them). Over the check samples: the robust statistic of each objective,
    the yield with its binomial interval, each constraint's share, the spread of every
    objective and response, and the camber and toe percentile bands over the travel.

    Parameters
    ----------
    model : RobustModel
        The robust model of the search (constraints, objectives, statistic, tolerances,
        executor).
    designs : mapping of str to array_like (11, 3)
        Hardpoints of each design, mm, by label (e.g. baseline, nominal and robust optimum).
    check_samples : int
        Fresh tolerance samples (>= 2).
    check_seed : int
        Their seed (use one other than the search's).
    """
    labels = list(designs)
    pts = np.stack([np.asarray(designs[k], dtype=np.float64) for k in labels])
    search = model.assess(pts)
    check = dataclasses.replace(model, settings=dataclasses.replace(
        model.settings, samples=check_samples, seed=check_seed))
    a = check.assess(pts, curves=True)
    assert a.curves is not None
    n, s = a.sample_ok.shape
    f = objectives({r: v.reshape(-1) for r, v in a.samples.items()},
                   model.objective_expressions).reshape(n, s, -1)
    rows = []
    for i, label in enumerate(labels):
        ok = a.sample_ok[i]
        responses = {r: v[i] for r, v in a.samples.items()}
        _, each = meets_constraints(responses, ok, model.constraints)
        y = yield_of(a.passed[i], each)
        bands = {m: tuple(_row(r) for r in percentile_band(c[i, 1:], ok))
                 for m, c in a.curves.items()}
        rows.append(BuiltDesign(
            label=label, points_mm=tuple((float(p[0]), float(p[1]), float(p[2]))
                                         for p in pts[i]),
            nominal={r: finite_or_none(v[i]) for r, v in a.nominal.responses.items()},
            nominal_objectives=_row(a.nominal_objectives[i]),
            robust_objectives=_row(a.objectives[i]),
            search_objectives=_row(search.objectives[i]),
            yield_=_estimate(y), search_yield=_estimate(yield_of(search.passed[i], {})),
            per_constraint=dict(y.per_constraint), assembled_share=float(ok.mean()),
            objective_spread=tuple(_spread(statistics(f[i, :, k][ok]))
                                   for k in range(f.shape[2])),
            response_spread={r: _spread(statistics(v[ok])) for r, v in responses.items()},
            camber_band_deg=bands["camber_deg"], toe_band_deg=bands["toe_deg"],
            nominal_camber_deg=_row(a.curves["camber_deg"][i, 0]),
            nominal_toe_deg=_row(a.curves["toe_deg"][i, 0])))
    from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM

    travel = DEFAULT_TRAVEL_MM if model.travel_mm is None else model.travel_mm
    st = model.settings
    return RobustComparison(
        samples=st.samples, quantile=st.quantile, k_sigma=st.k_sigma, min_yield=st.min_yield,
        seed=st.seed, check_samples=check_samples, check_seed=check_seed,
        statistic=st.statistic, objectives=tuple(model.objective_expressions),
        constraints=tuple(ConstraintLimit(c.name, c.expression, c.lower, c.upper)
                          for c in model.constraints),
        tolerances=describe_tolerances(model.tolerances_used),
        travel_mm=tuple(float(t) for t in travel), percentiles=PERCENTILES,
        confidence=CONFIDENCE, executor=(model.executor or InProcessExecutor()).description,
        designs=tuple(rows))


__all__ = ["DEFAULT_CHECK_SAMPLES", "DEFAULT_MIN_YIELD", "DEFAULT_QUANTILE",
           "DEFAULT_ROBUST_SAMPLES", "RobustAssessment", "RobustModel", "RobustSettings",
           "compare_as_built", "describe_tolerances", "robust_optimize",
           "write_robust_summary"]
