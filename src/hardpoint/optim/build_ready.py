"""Build-ready design: the best design whose corners, built to their tolerances and
aligned, meet every constraint with a target yield.

The on-paper optimum of :func:`~hardpoint.optim.optimize.optimize` sits on its
constraints (NSGA-II pushes it there), so about half of its built corners fall outside
each active limit. This stage moves it inside by the margin its build scatter needs, with
sequential optimisation and reliability assessment (SORA; Du and Chen, 2004) on
constraint shifts taken from common tolerance samples:

1. At the current design, solve S built corners (the same S tolerance offsets every time:
   common random numbers) and take each constraint's scatter ``sigma_j``, the standard
   deviation of its expression over the built corners.
2. Tighten every constraint by ``k sigma_j`` (lower bounds up, upper bounds down) and solve
   the nominal problem again from the current design: the feasibility stage's minimax
   (:func:`~hardpoint.optim.feasibility.find_feasible`) to get inside the shifted limits,
   then SLSQP on the decision's weighted objective
   (:func:`~hardpoint.optim.feasibility.improve`). Repeat once with the scatter at the
   new design (the SORA update).
3. Round the design to the drawing grid (``drawing_resolution_mm``) and measure its yield
   on the S samples; it must reach :func:`aim_yield` (the target plus the sampling margin
   of the fresh check). ``k`` starts at ``Phi^-1(1 - (1 - min_yield) / m)`` for the m
   constraint bounds within three sigma of their limits at the on-paper optimum (a
   Bonferroni split of the allowed failures), and is raised until the yield meets the
   target, then bisected down while it still does.

When the design variables cannot reach the target, every hardpoint coordinate of
:data:`~hardpoint.names.DESIGN_VARIABLES` is freed (with the same half-range) and the
search repeated; the result says so. The delivered design is then judged on fresh samples
(a different seed) with its exact binomial interval.

Alignment model (``alignment``):

* ``"aligned"`` (default): the corner is aligned after assembly. Its static camber and toe
  are set back to the drawing's values at the design position (toe by the tie-rod length,
  camber by a shim), so the wheel's spin axis at the design position is the drawing's; the
  links are as built. This is the kinematic model of every built corner in
  :mod:`hardpoint.doe.tolerance`. The tie-rod adjustment itself moves the tie-rod end on
  the knuckle by the toe error times the steering-arm length; that second-order change of
  the toe curve is not modelled.
* ``"built"``: no adjustment. The spin axis stays where the knuckle as built puts it: the
  drawing's spin axis turned with the knuckle's best-fit rotation (Kabsch, over the lower
  and upper ball joints, the tie-rod end and the wheel centre) from its drawn to its built
  position. Static camber and toe then scatter too.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from decimal import Decimal
from functools import cached_property
from typing import TYPE_CHECKING, Literal

import numpy as np
import numpy.typing as npt

from hardpoint import defaults
from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.blas import one_blas_thread
from hardpoint.corner import Corner, Tolerances
from hardpoint.doe.design_variables import DesignSpace
from hardpoint.doe.tolerance import (
    DEFAULT_TOLERANCE_MM,
    Yield,
    coordinate_index,
    meets_constraints,
    regression_contributions,
    sampled_offsets,
    yield_of,
)
from hardpoint.errors import InputError
from hardpoint.kinematics.alignment import as_built_alignment_deg
from hardpoint.names import DESIGN_VARIABLES, RESPONSES, variable_index
from hardpoint.optim.constraints import ConstraintSet
from hardpoint.optim.feasibility import find_feasible, improve
from hardpoint.optim.optimize import ExactModel, OptimizationResult, model_fg, objectives
from hardpoint.optim.shift_search import (
    BISECTIONS,
    K_MAX,
    K_STEP,
    _normal_ppf,
    aim_yield,
    search_shift,
)

if TYPE_CHECKING:  # numba loads when a kernel is first used, not on import
    from hardpoint.kinematics.response_kernel import FusedResponses


Alignment = Literal["aligned", "built"]
ALIGNMENTS: tuple[str, ...] = defaults.ALIGNMENTS


NEAR_SIGMA = 3.0
"""A constraint bound within this many sigma of its limit counts in the first k."""


@dataclass(frozen=True)
class BuildReadySettings:
    """Settings of the build-ready stage.

    Attributes
    ----------
    min_yield : float
        Target share of built corners meeting every constraint, in (0, 1] (default 0.99).
    samples : int
        Common tolerance samples of the search: the scatter and the yield it steers by.
    check_samples : int
        Fresh samples (another seed) the delivered and the on-paper design are judged on.
    drawing_resolution_mm : float
        Grid of the delivered coordinates, mm (default 0.001).
    alignment : {"aligned", "built"}
        Built corners aligned after assembly (default) or not (see the module).
    seed : int
        Seed of the search's samples; the check uses ``seed + 1``.
    """

    min_yield: float = defaults.BUILD_READY_MIN_YIELD
    samples: int = defaults.BUILD_READY_SAMPLES
    check_samples: int = defaults.BUILD_READY_CHECK_SAMPLES
    drawing_resolution_mm: float = defaults.DRAWING_RESOLUTION_MM
    alignment: Alignment = "aligned"
    seed: int = defaults.SEED

    def __post_init__(self) -> None:
        source = "build_ready"
        y = self.min_yield
        if isinstance(y, bool) or not isinstance(y, int | float) or not math.isfinite(y) \
                or not 0.0 < y <= 1.0:
            raise InputError(source, "min_yield", y, "must be a share in (0, 1], e.g. 0.99")
        for key, least in (("samples", 16), ("check_samples", 16)):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < least \
                    or v > 10_000_000:
                raise InputError(source, key, v, f"must be a whole number from {least} to "
                                 "10,000,000")
        r = self.drawing_resolution_mm
        if isinstance(r, bool) or not isinstance(r, int | float) or not math.isfinite(r) \
                or not 1e-9 <= r <= 10.0:
            raise InputError(source, "drawing_resolution_mm", r,
                             "must be a length from 1e-9 to 10 mm")
        if self.alignment not in ALIGNMENTS:
            raise InputError(source, "alignment", self.alignment,
                             f"expected one of {', '.join(ALIGNMENTS)}")


def round_to_grid(points: npt.ArrayLike, resolution_mm: float) -> FloatArray:
    """Coordinates rounded to multiples of ``resolution_mm``, each the double nearest the
    decimal multiple (so ``1717.4499999999998`` on a 0.001 grid is written ``1717.45``).

    >>> round_to_grid([1717.4499999999998, 0.0024999], 0.001).tolist()
    [1717.45, 0.002]
    """
    a = np.asarray(points, dtype=np.float64)
    step = Decimal(repr(float(resolution_mm)))
    steps = np.rint(a / float(resolution_mm))
    flat = [float(Decimal(int(n)) * step) for n in steps.ravel()]
    return np.asarray(flat, dtype=np.float64).reshape(a.shape)


@dataclass(frozen=True, eq=False)
class BuiltCorners:
    """Exact responses of the corners built from one drawing, over fixed tolerance offsets.

    Attributes
    ----------
    baseline : Corner
        The baseline the design was optimised from: its wheel, and the KPI and scrub curve
        that Km and the scrub guard are measured from.
    offsets : ndarray, shape (S, 11, 3)
        Tolerance offsets of the S built corners, mm.
    travel_mm : ndarray or None
    alignment : {"aligned", "built"}
    """

    baseline: Corner
    offsets: FloatArray
    travel_mm: FloatArray | None = None
    alignment: Alignment = "aligned"

    @classmethod
    def sample(cls, baseline: Corner, tolerances: Tolerances, samples: int, seed: int,
               travel_mm: FloatArray | None = None, alignment: Alignment = "aligned"
               ) -> BuiltCorners:
        """``samples`` seeded scrambled-Sobol draws of ``tolerances``."""
        return cls(baseline, sampled_offsets(tolerances, samples, seed, source="build_ready"),
                   travel_mm, alignment)

    @cached_property
    def kernel(self) -> FusedResponses:
        """The fused kernel prepared for the baseline and the stroke (built on first use)."""
        from hardpoint.kinematics.response_kernel import FusedResponses

        return FusedResponses(self.baseline, self.travel_mm)

    def responses(self, points: npt.ArrayLike) -> tuple[dict[str, FloatArray], BoolArray]:
        """Every response of the S built corners of the drawing ``points`` (11, 3) mm:
        name -> (S,), and whether each assembles with finite responses (S,)."""
        kernel = self.kernel
        drawn = np.asarray(points, dtype=np.float64)
        built = drawn[None] + self.offsets
        static = (None if self.alignment == "aligned"
                  else as_built_alignment_deg(self.baseline, drawn, built))
        batch = kernel(built, static_deg=static)
        r = {k: np.asarray(v, dtype=np.float64) for k, v in batch.responses.items()}
        finite = np.all([np.isfinite(r[k]) for k in RESPONSES], axis=0)
        return r, np.asarray(batch.ok & finite, dtype=bool)

    def judge(self, points: npt.ArrayLike, constraints: ConstraintSet) -> Yield:
        """The yield of the drawing ``points`` over these built corners."""
        r, ok = self.responses(points)
        passed, each = meets_constraints(r, ok, constraints)
        return yield_of(passed, each)

    def scatter(self, points: npt.ArrayLike, constraints: ConstraintSet) -> dict[str, float]:
        """Standard deviation of each constraint's expression over the built corners that
        assemble (name -> value in the constraint's unit)."""
        r, ok = self.responses(points)
        out = {}
        for c in constraints:
            v = c.value(r)[ok]
            out[c.name] = float(np.std(v, ddof=1)) if v.size > 1 else math.inf
        return out


def shifted(constraints: ConstraintSet, sigma: Mapping[str, float], k: float
            ) -> tuple[ConstraintSet, tuple[str, ...]]:
    """Every constraint tightened by ``k sigma`` (its normalisation kept), and the names of
    the two-sided ones whose window is narrower than ``2 k sigma``: those are shifted by
    49 % of their width from each side instead."""
    out = []
    capped = []
    for c in constraints:
        s = k * sigma[c.name]
        lo, hi = c.lower, c.upper
        if lo is not None and hi is not None and 2.0 * s >= hi - lo:
            s = 0.49 * (hi - lo)
            capped.append(c.name)
        out.append(replace(c, lower=None if lo is None else lo + s,
                           upper=None if hi is None else hi - s, scale=c.effective_scale))
    return ConstraintSet(tuple(out)), tuple(capped)


@dataclass(frozen=True)
class BuildReadyStep:
    """One shifted solve of the search.

    Attributes
    ----------
    k : float
        The shift, in sigma of each constraint's build scatter.
    variables : int
        Design variables of the solve.
    feasible : bool
        Whether the shifted constraints could be met.
    yield_ : float
        Yield of the rounded design over the search's samples (NaN if not feasible).
    objectives : tuple of float
        Its objectives (NaN if not feasible).
    capped : tuple of str
        Constraints whose window is narrower than the shift.
    """

    k: float
    variables: int
    feasible: bool
    yield_: float
    objectives: tuple[float, ...]
    capped: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class BuildReadyResult:
    """Outcome of :func:`build_ready`.

    Attributes
    ----------
    settings : BuildReadySettings
    tolerances : Tolerances
    baseline : Corner
    nominal : Corner
        The on-paper optimum as the search gave it (not rounded).
    delivered : Corner
        The build-ready design, on the drawing grid; None when no design met the target
        (then ``best`` holds the highest-yield design found).
    best : Corner
        ``delivered``, or the design of the highest yield found.
    met : bool
        Whether the delivered design meets the target over the search's samples.
    k : float
        The shift of the delivered design, sigma.
    sigma : dict of str to float
        Build scatter (standard deviation) of each constraint's expression at ``best``.
    space : DesignSpace
        The variables of the delivered design (wider than the search's when ``widened``).
    widened : tuple of str
        Coordinates freed because the search's variables could not reach the target.
    steps : tuple of BuildReadyStep
    nominal_check, delivered_check : Yield
        Yields over ``check_samples`` fresh samples.
    nominal_responses, delivered_responses : dict of str to float
        Exact responses of the two drawings (the delivered one rounded).
    objective_expressions : tuple of str
    weights : tuple of float
    constraints : ConstraintSet
    notes : tuple of str
    elapsed_s : float
    """

    settings: BuildReadySettings
    tolerances: Tolerances
    baseline: Corner
    nominal: Corner
    delivered: Corner | None
    best: Corner
    met: bool
    k: float
    sigma: dict[str, float]
    space: DesignSpace
    widened: tuple[str, ...]
    steps: tuple[BuildReadyStep, ...]
    nominal_check: Yield
    delivered_check: Yield
    nominal_responses: dict[str, float]
    delivered_responses: dict[str, float]
    objective_expressions: tuple[str, ...]
    weights: tuple[float, ...]
    constraints: ConstraintSet
    notes: tuple[str, ...]
    elapsed_s: float
    travel_mm: FloatArray | None = None
    allocation: Allocation | None = None
    baseline_check: Yield | None = None
    baseline_responses: dict[str, float] = field(default_factory=dict)

    def responses(self, which: str) -> dict[str, float]:
        """Exact responses of ``"baseline"``, ``"nominal"`` or ``"delivered"``."""
        return {"baseline": self.baseline_responses, "nominal": self.nominal_responses,
                "delivered": self.delivered_responses}[which]

    def objectives(self, which: str) -> tuple[float, ...]:
        """Objectives of ``"baseline"``, ``"nominal"`` or ``"delivered"``."""
        r = self.responses(which)
        return tuple(float(v) for v in objectives(
            {k: np.atleast_1d(v) for k, v in r.items()}, self.objective_expressions)[0])

    def margins(self, which: str) -> dict[str, float]:
        """Signed margin of each constraint (its unit) of ``"baseline"``, ``"nominal"`` or
        ``"delivered"``."""
        r = self.responses(which)
        rr = {k: np.atleast_1d(v) for k, v in r.items()}
        return {c.name: float(c.margin(rr)[0]) for c in self.constraints}


@dataclass(frozen=True)
class Tightening:
    """One tolerance halved by the allocation, and the yield after it (fresh samples)."""

    coordinate: str
    from_mm: float
    to_mm: float
    yield_: Yield


@dataclass(frozen=True)
class Allocation:
    """Which tolerance drives each constraint's scatter at the delivered design.

    Attributes
    ----------
    shares : dict of str to dict of str to float
        Constraint name -> toleranced coordinate -> share of the constraint's variance
        (first-order, from a linear regression on the fresh samples; the largest five).
    r2 : dict of str to float
        How linear each constraint is in the offsets (R^2 of that regression).
    tightenings : tuple of Tightening
        Tolerances halved one at a time, largest influence on the failing constraints
        first, while the yield's lower 95 % bound is below the target (at most three).
    """

    shares: dict[str, dict[str, float]]
    r2: dict[str, float]
    tightenings: tuple[Tightening, ...] = ()


TIGHTEN_MAX = 6
"""At most this many halvings of a tolerance by the allocation (one coordinate may be
halved more than once)."""


def allocate(built: BuiltCorners, tolerances: Tolerances, points: FloatArray,
             constraints: ConstraintSet, min_yield: float) -> Allocation:
    """Variance shares of every toleranced coordinate in every constraint at the drawing
    ``points``, and, when the yield's lower 95 % bound misses ``min_yield``, the tolerances
    to halve (each verified by Monte Carlo on the same samples)."""
    cols = [(name, *rc) for name, rc in zip(tolerances.coordinates,
                                             coordinate_index(tolerances), strict=True)]
    X = np.column_stack([built.offsets[:, r, c] for _, r, c in cols])
    r, ok = built.responses(points)
    fits = regression_contributions(X, constraints.values(r), ok, tolerances.coordinates)
    shares: dict[str, dict[str, float]] = {}
    r2: dict[str, float] = {}
    for name, fit in fits.items():
        r2[name] = fit["r_squared"]
        top = sorted(fit["share_pct"].items(), key=lambda kv: kv[1], reverse=True)[:5]
        shares[name] = {} if not math.isfinite(fit["r_squared"]) else {
            coord: pct / 100.0 for coord, pct in top}
    tightenings: list[Tightening] = []
    current = built
    scale = {name: float(tolerances.scale_mm[rr, cc]) for name, rr, cc in cols}
    full = dict(scale)
    now = current.judge(points, constraints)
    while now.low < min_yield and len(tightenings) < TIGHTEN_MAX:
        failing = {name: 1.0 - share for name, share in now.per_constraint.items()
                   if share < 1.0}
        if not failing:
            break
        score: dict[str, float] = {}
        for cname, fail in failing.items():
            for coord, share in shares.get(cname, {}).items():
                # a halved tolerance keeps a quarter of its variance share
                left = (scale[coord] / full[coord]) ** 2
                score[coord] = score.get(coord, 0.0) + fail * share * left
        pick = max(score, key=lambda k: score[k], default=None)
        if pick is None:
            break
        rr, cc = variable_index(pick)
        offsets = np.array(current.offsets)
        offsets[:, rr, cc] *= 0.5
        current = replace(current, offsets=offsets)
        now = current.judge(points, constraints)
        tightenings.append(Tightening(pick, scale[pick], 0.5 * scale[pick], now))
        scale[pick] *= 0.5
    return Allocation(shares, r2, tuple(tightenings))


class _Problem:
    """The nominal problem on one design space: exact responses of its designs."""

    def __init__(self, model: ExactModel, space: DesignSpace, expressions: tuple[str, ...],
                 weights: tuple[float, ...]) -> None:
        self.space = space
        self.model = model
        self.expressions = expressions
        self.weights = np.asarray(weights, dtype=np.float64)

    def solve(self, constraints: ConstraintSet, x0: FloatArray, seed: int
              ) -> FloatArray | None:
        """The design of least weighted objective meeting ``constraints``, from ``x0``
        (None if the constraints cannot be met from there)."""
        space = self.space

        def g(X: FloatArray) -> FloatArray:
            out = self.model(space.to_points(X))
            _, G = model_fg(out, constraints, self.expressions)
            G[~out.ok] = np.nan
            return G

        def fg(X: FloatArray) -> tuple[FloatArray, FloatArray]:
            out = self.model(space.to_points(X))
            F, G = model_fg(out, constraints, self.expressions)
            F[~out.ok] = np.nan
            G[~out.ok] = np.nan
            return F, G

        inside = find_feasible(g, space.lower_mm, space.upper_mm, g_names=constraints.g_names,
                               variables=space.variables, x0=x0, starts=1, seed=seed)
        if not inside.feasible:
            return None
        x, _, _ = improve(fg, inside.best_x, space.lower_mm, space.upper_mm, self.weights,
                          max_iter=200)
        return x


def _near(result: OptimizationResult, constraints: ConstraintSet, sigma: Mapping[str, float]
          ) -> int:
    r = {k: np.atleast_1d(v) for k, v in result.chosen_responses.items()}
    n = 0
    for c in constraints:
        y = float(c.value(r)[0])
        for bound in (c.lower, c.upper):
            if bound is not None and abs(y - bound) < NEAR_SIGMA * sigma[c.name]:
                n += 1
    return max(n, 1)


def _space_of(result: OptimizationResult, everything: bool) -> DesignSpace:
    space = result.space
    if not everything:
        return space
    half = float(np.median(space.half_range_mm))
    known = dict(zip(space.variables, space.half_range_mm.tolist(), strict=True))
    names = [*space.variables, *(v for v in DESIGN_VARIABLES if v not in space.variables)]
    return DesignSpace.from_corner(result.baseline, names,
                                   half_range_override_mm={v: known.get(v, half)
                                                           for v in names},
                                   source="build_ready")


def _x_of(space: DesignSpace, points: FloatArray) -> FloatArray:
    return np.array([points[variable_index(v)] for v in space.variables])


@dataclass(eq=False)
class _Search:
    """What the shift search over one or two design spaces found."""

    found: dict[float, tuple[FloatArray, float]]
    best_points: FloatArray
    space: DesignSpace
    steps: list[BuildReadyStep]
    notes: list[str]


def _responses_of(exact: ExactModel, points: FloatArray) -> dict[str, FloatArray]:
    """Exact responses of one drawing (11, 3) mm: name -> (1,)."""
    return exact(np.asarray(points, dtype=np.float64)[None]).responses


def _search(result: OptimizationResult, exact: ExactModel, search: BuiltCorners,
            constraints: ConstraintSet, expressions: tuple[str, ...],
            w: tuple[float, ...], s: BuildReadySettings, sigma0: dict[str, float], k0: float,
            aim: float) -> _Search:
    """The shift search in the search's variables, then (if the target is missed) in every
    hardpoint coordinate."""
    nominal_points = np.asarray(result.chosen_corner.points, dtype=np.float64)

    steps: list[BuildReadyStep] = []
    notes: list[str] = []
    found: dict[float, tuple[FloatArray, float]] = {}
    best_points, best_yield = round_to_grid(nominal_points, s.drawing_resolution_mm), -1.0
    space = result.space
    every = len(result.space.variables) == len(DESIGN_VARIABLES)
    for everything in ((True,) if every else (False, True)):
        space = _space_of(result, everything)
        problem = _Problem(exact, space, expressions, w)
        start = _x_of(space, nominal_points)

        def attempt(k: float, problem: _Problem = problem, start: FloatArray = start,
                    space: DesignSpace = space) -> tuple[FloatArray, float] | None:
            sigma = sigma0
            x = start
            capped: tuple[str, ...] = ()
            for _ in range(2):  # SORA: solve, then again with the scatter where it landed
                cs, capped = shifted(constraints, sigma, k)
                x_new = problem.solve(cs, x, s.seed)
                if x_new is None:
                    steps.append(BuildReadyStep(k, space.n_variables, False, math.nan,
                                                (math.nan,) * len(expressions), capped))
                    return None
                x = x_new
                sigma = search.scatter(space.to_points(x[None])[0], constraints)
            pts = round_to_grid(space.to_points(x[None])[0], s.drawing_resolution_mm)
            y = search.judge(pts, constraints).value
            F = tuple(float(v) for v in objectives(_responses_of(exact, pts), expressions)[0])
            steps.append(BuildReadyStep(k, space.n_variables, True, y, F, capped))
            return pts, y

        k_low = float(_normal_ppf(s.min_yield)) if s.min_yield < 1.0 else 0.0
        met_here, tried = search_shift(attempt, k0, max(k_low, 0.0), aim)
        for got in tried:
            if got[1] > best_yield:
                best_points, best_yield = got
        found.update(met_here)
        if not met_here:
            reach = (f"reach a yield of at most {100 * best_yield:.1f} %"
                     if best_yield >= 0.0 else
                     f"cannot keep every constraint {k0:.2f} sigma of its build scatter "
                     "inside its limits")
            notes.append(f"the {space.n_variables} variables "
                         + ("of the search " if not everything else "")
                         + f"{reach} (target {100 * s.min_yield:g} %)"
                         + ("; freed every hardpoint coordinate" if not everything else
                            "; see the tolerances to tighten"))
            continue
        break
    return _Search(found, best_points, space, steps, notes)


@one_blas_thread()
def build_ready(result: OptimizationResult, settings: BuildReadySettings | None = None, *,
                tolerances: Tolerances | None = None, travel_mm: npt.ArrayLike | None = None,
                weights: Sequence[float] | None = None) -> BuildReadyResult:
    """Move the on-paper optimum of ``result`` inside its constraints by the margin its
    build scatter needs (see the module).

    Parameters
    ----------
    result : OptimizationResult
        The nominal search; its chosen design is the start, its baseline the reference of
        Km and the scrub guard, its constraints and objectives those of the stage.
    settings : BuildReadySettings, optional
    tolerances : Tolerances, optional
        Default: the baseline's ``[tolerances]``, or uniform +/-0.5 mm everywhere.
    travel_mm : array_like, optional
        The stroke of the search (default +/-120 mm in 241 points).
    weights : sequence of float, optional
        Weights of the objectives in their own units (default: the search's).

    Returns
    -------
    BuildReadyResult
    """
    t0 = time.perf_counter()
    s = settings or BuildReadySettings()
    baseline = result.baseline
    tol = tolerances or tolerances_of(baseline)
    travel = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
    constraints = result.constraints
    expressions = tuple(result.objectives)
    w = tuple(float(v) for v in (weights if weights is not None else result.weights))
    exact = ExactModel(baseline, travel)

    search = BuiltCorners.sample(baseline, tol, s.samples, s.seed, travel, s.alignment)
    check = BuiltCorners.sample(baseline, tol, s.check_samples, s.seed + 1, travel,
                                s.alignment)
    nominal_points = np.asarray(result.chosen_corner.points, dtype=np.float64)
    sigma0 = search.scatter(nominal_points, constraints)
    k0 = float(_normal_ppf(1.0 - (1.0 - s.min_yield) / _near(result, constraints, sigma0)))
    k0 = max(k0, float(_normal_ppf(s.min_yield)) if s.min_yield < 1.0 else k0)
    aim = aim_yield(s.min_yield, s.samples, s.check_samples)

    searched = _search(result, exact, search, constraints, expressions, w, s, sigma0, k0, aim)
    found, best_points, space = searched.found, searched.best_points, searched.space
    steps, notes = searched.steps, searched.notes
    met = bool(found)
    k_best = min(found) if met else math.nan
    # of the designs that meet the target, the one of least weighted objective
    if met:
        scored = []
        for kk, (pts, _) in found.items():
            F = objectives(_responses_of(exact, pts), expressions)[0]
            scored.append((float(np.dot(F, w)), kk, pts))
        _, k_best, best_points = min(scored, key=lambda t: (t[0], t[1]))
    delivered_points = best_points
    name = f"{baseline.name}-build-ready" if met else f"{baseline.name}-best-yield"
    best = baseline.with_points(delivered_points, name=name)
    nominal = baseline.with_points(nominal_points, name=f"{baseline.name}-nominal")
    nominal_r = _responses_of(exact, nominal_points)
    delivered_r = _responses_of(exact, delivered_points)
    widened = tuple(v for v in space.variables if v not in result.space.variables)
    allocation = allocate(check, tol, delivered_points, constraints, s.min_yield)
    base_points = np.asarray(baseline.points, dtype=np.float64)
    if met and widened:
        notes.append(f"build-ready with {space.n_variables} variables: added "
                     f"{', '.join(widened)}")
    return BuildReadyResult(
        settings=s, tolerances=tol, baseline=baseline, nominal=nominal,
        delivered=best if met else None, best=best, met=met, k=float(k_best),
        sigma=search.scatter(delivered_points, constraints), space=space, widened=widened,
        steps=tuple(steps), nominal_check=check.judge(nominal_points, constraints),
        delivered_check=check.judge(delivered_points, constraints),
        nominal_responses={k: float(v[0]) for k, v in nominal_r.items()},
        delivered_responses={k: float(v[0]) for k, v in delivered_r.items()},
        objective_expressions=expressions, weights=w, constraints=constraints,
        notes=tuple(notes), elapsed_s=time.perf_counter() - t0, travel_mm=travel,
        allocation=allocation,
        baseline_check=check.judge(base_points, constraints),
        baseline_responses={k: float(v[0]) for k, v in _responses_of(exact, base_points).items()})


def tolerances_of(corner: Corner) -> Tolerances:
    """The corner's ``[tolerances]``, or uniform +/-0.5 mm on every coordinate."""
    return corner.tolerances or Tolerances.uniform(DEFAULT_TOLERANCE_MM)


def delivered_result(result: OptimizationResult, br: BuildReadyResult) -> OptimizationResult:
    """``result`` with the build-ready design (or the best-yield one) as its chosen design:
    the Pareto designs expressed in the delivered design's variables, the delivered design
    appended and chosen, every value exact."""
    from hardpoint.optim.optimize import penalised

    space = br.space
    designs = [*result.designs, br.best.with_points(br.best.points, name=br.best.name)]
    pts = np.stack([np.asarray(d.points) for d in designs])
    X = np.stack([_x_of(space, p) for p in pts])
    out = ExactModel(result.baseline, None if br.travel_mm is None else br.travel_mm)(pts)
    F, G = penalised(out, result.constraints, result.objectives, result.tolerance)
    CV = np.clip(G, 0.0, None).sum(axis=1)
    d = br.delivered_check
    state = (f"build-ready (yield {100 * d.value:.2f} % [{100 * d.low:.2f}, "
             f"{100 * d.high:.2f}] of {d.n} fresh built corners, target "
             f"{100 * br.settings.min_yield:g} %)" if br.met else
             f"NOT build-ready: no design reached a yield of "
             f"{100 * br.settings.min_yield:g} %; this is the highest-yield design found "
             f"({100 * d.value:.2f} %)")
    message = (f"{state}: the on-paper compromise moved inside every constraint by "
               f"{br.k:.2f} sigma of its build scatter and rounded to "
               f"{br.settings.drawing_resolution_mm:g} mm; on paper: {result.message}")
    return replace(
        result, variables=space.variables, X=X, F=F, G=G, CV=CV, feasible=CV <= 0.0,
        responses={k: np.asarray(v) for k, v in out.responses.items()},
        designs=tuple(designs), chosen=len(designs) - 1, message=message, space=space,
        failure=out.failure, added_variables=tuple(
            v for v in space.variables if v not in result.space.variables
            or v in result.added_variables),
        surrogate_responses=None, surrogate_error=None,
        notes=(*result.notes, *br.notes))


__all__ = [
    "ALIGNMENTS",
    "BISECTIONS",
    "K_MAX",
    "K_STEP",
    "Allocation",
    "BuildReadyResult",
    "BuildReadySettings",
    "BuildReadyStep",
    "BuiltCorners",
    "Tightening",
    "aim_yield",
    "allocate",
    "build_ready",
    "delivered_result",
    "round_to_grid",
    "search_shift",
    "shifted",
    "tolerances_of",
]
