"""Feasibility stage: find designs that meet every constraint before NSGA-II runs.

The stage minimises the largest normalised constraint value ``max_j g_j(x)`` over the box
of the design variables, in the epigraph form

    minimise t  subject to  g_j(x) <= t  for every j,  xl <= x <= xu,

with scipy's SLSQP from several starts (the baseline, then a seeded Latin hypercube). The
constraint Jacobian is taken by forward differences, all ``n_var + 1`` designs of one
Jacobian evaluated in a single batched call of the model, so each SLSQP iteration costs one
batch. A design is feasible when ``max_j g_j <= 0`` (the caller folds its feasibility
tolerance into ``g``).

When no start reaches a feasible point, :func:`next_steps` explains why: the constraints
that bind together at the best point, the variables sitting on a bound, and concrete
remedies (add a variable, widen a bound), each checked by re-running the stage.

Examples
--------
A box where ``x0 + x1 >= 1.5`` cannot be met with ``x0, x1 <= 0.5``:

>>> import numpy as np
>>> def g(X):
...     return np.column_stack([1.5 - X[:, 0] - X[:, 1]])
>>> res = find_feasible(g, [0.0, 0.0], [0.5, 0.5], g_names=("sum>=1.5",), starts=2)
>>> res.feasible, round(res.best_max_g, 6)
(False, 0.5)
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.blas import one_blas_thread
from hardpoint.doe.design_variables import DesignSpace
from hardpoint.errors import InputError
from hardpoint.names import DESIGN_VARIABLES

GFunction = Callable[[FloatArray], FloatArray]
"""``X (n, n_var) -> G (n, n_g)``: normalised constraints, ``<= 0`` met; NaN = not assembled."""

FAILED_G = 1.0e3
"""Value given to every constraint of a design that cannot assemble."""

BINDING_TOL = 1.0e-3
"""A constraint binds at the best point when its g is within this of the largest g."""

_FD_STEP = 1.0e-6  # forward-difference step on the unit-scaled variables
_INSIDE = 1.0e-7  # how far inside its constraints improve() aims, normalised


@dataclass(frozen=True, eq=False)
class FeasibilityResult:
    """Outcome of :func:`find_feasible`.

    Attributes
    ----------
    feasible : bool
        Whether some start reached ``max g <= 0``.
    best_x : ndarray, shape (n_var,)
        The point with the smallest ``max g`` over all starts, in the model's units (mm).
    best_max_g : float
        Its largest normalised constraint value.
    best_g : ndarray, shape (n_g,)
        Every normalised constraint value at ``best_x``.
    g_names : tuple of str
        Names of the columns of ``best_g``.
    feasible_X : ndarray, shape (k, n_var)
        The distinct feasible end points of the starts (k may be 0), best first.
    binding : tuple of str
        Names of the constraints within :data:`BINDING_TOL` of ``best_max_g``.
    on_bound : tuple of str
        Variables of ``best_x`` within 1e-6 of the box (``"lca_outer.x (upper)"``).
    starts : int
        Starts run.
    evaluations : int
        Designs evaluated in all.
    elapsed_s : float
        Wall time, s.
    """

    feasible: bool
    best_x: FloatArray
    best_max_g: float
    best_g: FloatArray
    g_names: tuple[str, ...]
    feasible_X: FloatArray
    binding: tuple[str, ...]
    on_bound: tuple[str, ...]
    starts: int
    evaluations: int
    elapsed_s: float


def check_box(xl: npt.ArrayLike, xu: npt.ArrayLike, source: str) -> tuple[FloatArray, FloatArray]:
    """The bounds as flat float arrays; refuses mismatched, empty or crossed bounds."""
    lo = np.asarray(xl, dtype=np.float64).ravel()
    hi = np.asarray(xu, dtype=np.float64).ravel()
    if lo.shape != hi.shape or lo.size == 0:
        raise InputError(source, "bounds", (lo.size, hi.size),
                         "need the same, non-zero number of lower and upper bounds")
    if not np.all(lo < hi):
        i = int(np.argmin(hi - lo))
        raise InputError(source, f"bounds[{i}]", (lo[i], hi[i]),
                         "lower bound must be below the upper bound")
    return lo, hi


class _Counted:
    """The model's g on unit-scaled variables, with NaN replaced and calls counted."""

    def __init__(self, g: GFunction, xl: FloatArray, xu: FloatArray) -> None:
        self.g, self.xl, self.span = g, xl, xu - xl
        self.evaluations = 0
        self._key: bytes | None = None
        self._value: tuple[FloatArray, FloatArray] | None = None

    def batch(self, U: FloatArray) -> FloatArray:
        G = np.asarray(self.g(self.xl + U * self.span), dtype=np.float64)
        self.evaluations += U.shape[0]
        return np.where(np.isfinite(G), G, FAILED_G)

    def value_and_jacobian(self, u: FloatArray) -> tuple[FloatArray, FloatArray]:
        """g(u) (n_g,) and dg/du (n_g, n_var) by forward differences, in one batch."""
        key = u.tobytes()
        if self._key != key or self._value is None:
            n = u.size
            # step inwards at the upper bound so every evaluated point stays in the box
            steps = np.where(u + _FD_STEP <= 1.0, _FD_STEP, -_FD_STEP)
            U = np.vstack([u, u + np.diag(steps)])
            G = self.batch(U)
            J = (G[1:] - G[0]).T / steps
            self._key, self._value = key, (G[0], J.reshape(G.shape[1], n))
        return self._value


def _solve_from(model: _Counted, u0: FloatArray, max_iter: int) -> tuple[FloatArray, float]:
    """One SLSQP run of the epigraph problem from ``u0``; returns (u, max g at u)."""
    from scipy.optimize import minimize

    n = u0.size
    g0, _ = model.value_and_jacobian(u0)
    z0 = np.append(u0, float(np.max(g0)))

    def fun(z: FloatArray) -> float:
        return float(z[-1])

    def grad(z: FloatArray) -> FloatArray:
        out = np.zeros_like(z)
        out[-1] = 1.0
        return out

    def cons(z: FloatArray) -> FloatArray:  # t - g_j(x) >= 0
        g, _ = model.value_and_jacobian(np.clip(z[:-1], 0.0, 1.0))
        return np.asarray(z[-1] - g, dtype=np.float64)

    def cons_jac(z: FloatArray) -> FloatArray:
        g, J = model.value_and_jacobian(np.clip(z[:-1], 0.0, 1.0))
        return np.hstack([-J, np.ones((g.size, 1))])

    bounds = [(0.0, 1.0)] * n + [(None, None)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = minimize(fun, z0, jac=grad, method="SLSQP", bounds=bounds,  # type: ignore[call-overload]
                       constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac}],
                       options={"maxiter": max_iter, "ftol": 1e-10})
    u = np.clip(np.asarray(res.x[:-1], dtype=np.float64), 0.0, 1.0)
    g, _ = model.value_and_jacobian(u)
    best_u, best = u, float(np.max(g))
    if best > float(np.max(g0)):  # SLSQP may end worse than it started on a rough model
        best_u, best = u0, float(np.max(g0))
    return best_u, best


@one_blas_thread()
def find_feasible(
    g: GFunction,
    xl: npt.ArrayLike,
    xu: npt.ArrayLike,
    *,
    g_names: Sequence[str],
    variables: Sequence[str] | None = None,
    x0: npt.ArrayLike | None = None,
    starts: int = 8,
    seed: int = 1,
    max_iter: int = 100,
) -> FeasibilityResult:
    """Minimise the largest normalised constraint value from several starts.

    Parameters
    ----------
    g : callable
        ``X (n, n_var) -> G (n, n_g)`` in the model's units; ``G <= 0`` is met; NaN for a
        design that cannot assemble (treated as :data:`FAILED_G`).
    xl, xu : array_like, shape (n_var,)
        The box of the variables, mm.
    g_names : sequence of str
        Names of the columns of ``G``.
    variables : sequence of str, optional
        Names of the variables (for ``on_bound``); default ``x0, x1, ...``.
    x0 : array_like, shape (n_var,), optional
        The first start (e.g. the baseline); the others are a seeded Latin hypercube.
    starts : int
        Number of starts in all (>= 1).
    seed : int
        Seed of the Latin hypercube: the stage is deterministic for a given seed.
    max_iter : int
        SLSQP iterations per start.

    Returns
    -------
    FeasibilityResult
    """
    t0 = time.perf_counter()
    lo, hi = check_box(xl, xu, "feasibility")
    if isinstance(starts, bool) or not isinstance(starts, int) or starts < 1:
        raise InputError("feasibility", "starts", starts, "must be an integer >= 1")
    names = tuple(variables) if variables is not None else tuple(f"x{i}" for i in range(lo.size))
    model = _Counted(g, lo, hi)

    from scipy.stats import qmc

    n_lhs = starts - (0 if x0 is None else 1)
    U0 = qmc.LatinHypercube(d=lo.size, seed=seed).random(n_lhs) if n_lhs else np.empty((0, lo.size))
    if x0 is not None:
        u_first = np.clip((np.asarray(x0, dtype=np.float64).ravel() - lo) / (hi - lo), 0.0, 1.0)
        U0 = np.vstack([u_first, U0])

    ends: list[tuple[float, FloatArray]] = []
    for u0 in U0:
        u, best = _solve_from(model, np.asarray(u0, dtype=np.float64), max_iter)
        ends.append((best, u))
    ends.sort(key=lambda item: item[0])
    best_max_g, best_u = ends[0]
    best_g, _ = model.value_and_jacobian(best_u)
    feasible_U = [u for v, u in ends if v <= 0.0]
    distinct: list[FloatArray] = []
    for u in feasible_U:
        if all(np.max(np.abs(u - d)) > 1e-6 for d in distinct):
            distinct.append(u)
    feasible_X = (lo + np.array(distinct) * (hi - lo)) if distinct else np.empty((0, lo.size))
    binding = tuple(n for n, v in zip(g_names, best_g, strict=True)
                    if v >= best_max_g - BINDING_TOL)
    on_bound = tuple(
        f"{n} ({'lower' if u <= 1e-6 else 'upper'})"
        for n, u in zip(names, best_u, strict=True) if u <= 1e-6 or u >= 1.0 - 1e-6)
    return FeasibilityResult(
        feasible=bool(best_max_g <= 0.0), best_x=lo + best_u * (hi - lo),
        best_max_g=float(best_max_g), best_g=best_g.copy(), g_names=tuple(g_names),
        feasible_X=feasible_X,
        binding=binding, on_bound=on_bound, starts=int(U0.shape[0]),
        evaluations=model.evaluations, elapsed_s=time.perf_counter() - t0)


FGFunction = Callable[[FloatArray], tuple[FloatArray, FloatArray]]
"""``X (n, n_var) -> (F (n, n_obj), G (n, n_g))``; NaN for a design that cannot assemble."""


@one_blas_thread()
def improve(
    fg: FGFunction,
    x0: npt.ArrayLike,
    xl: npt.ArrayLike,
    xu: npt.ArrayLike,
    weights: npt.ArrayLike,
    *,
    max_iter: int = 100,
) -> tuple[FloatArray, FloatArray, float]:
    """Lower the weighted objectives ``sum_j w_j f_j`` from a feasible point, keeping
    ``g <= 0`` (SLSQP, forward-difference gradients of F and G from one batched call).

    Used to put designs near the ends and the knee of the Pareto front into NSGA-II's
    initial population, where a random search in many variables rarely gets.

    Parameters
    ----------
    fg : callable
        ``X -> (F, G)`` in the model's units.
    x0 : array_like, shape (n_var,)
        A feasible start.
    xl, xu : array_like, shape (n_var,)
        The box.
    weights : array_like, shape (n_obj,)
        Weights of the objectives (already divided by each objective's scale).

    Returns
    -------
    (x, F, max_g)
        The end point, its objectives (n_obj,) and its largest g. It is ``x0`` itself
        unless SLSQP ended at a feasible point with a lower weighted objective.
    """
    from scipy.optimize import minimize

    lo = np.asarray(xl, dtype=np.float64)
    span = np.asarray(xu, dtype=np.float64) - lo
    w = np.asarray(weights, dtype=np.float64)
    cache: dict[bytes, tuple[FloatArray, FloatArray, FloatArray, FloatArray]] = {}

    def at(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        u = np.clip(u, 0.0, 1.0)
        key = u.tobytes()
        if key not in cache:
            steps = np.where(u + _FD_STEP <= 1.0, _FD_STEP, -_FD_STEP)
            U = np.vstack([u, u + np.diag(steps)])
            F, G = fg(lo + U * span)
            F = np.where(np.isfinite(F), F, FAILED_G)
            G = np.where(np.isfinite(G), G, FAILED_G)
            s = F @ w
            cache.clear()
            cache[key] = (np.asarray(s[0]), (s[1:] - s[0]) / steps, G[0],
                          ((G[1:] - G[0]).T / steps))
        return cache[key]

    u0 = np.clip((np.asarray(x0, dtype=np.float64) - lo) / span, 0.0, 1.0)
    s0, _, g0, _ = at(u0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = minimize(  # type: ignore[call-overload]
            lambda u: float(at(u)[0]), u0, jac=lambda u: at(u)[1], method="SLSQP",
            bounds=[(0.0, 1.0)] * u0.size,
            # aim a little inside (g <= -1e-7): SLSQP meets its constraints only to its own
            # tolerance, and the end point must be feasible
            constraints=[{"type": "ineq", "fun": lambda u: -at(u)[2] - _INSIDE,
                          "jac": lambda u: -at(u)[3]}],
            options={"maxiter": max_iter, "ftol": 1e-12})
    u = np.clip(np.asarray(res.x, dtype=np.float64), 0.0, 1.0)
    F_end, G_end = fg((lo + u * span)[None])
    F_end, G_end = F_end[0], G_end[0]
    ok = bool(np.all(np.isfinite(F_end)) and np.all(np.isfinite(G_end)))
    if ok and float(np.max(G_end, initial=-np.inf)) <= 0.0 and float(F_end @ w) < float(s0):
        return lo + u * span, F_end, float(np.max(G_end, initial=-np.inf))
    F_start, _ = fg((lo + u0 * span)[None])
    return lo + u0 * span, F_start[0], float(np.max(g0, initial=-np.inf))


@dataclass(frozen=True)
class NextStep:
    """A remedy for an infeasible design space, checked by re-running the stage.

    Attributes
    ----------
    action : {"add", "widen"}
        Add a design variable, or widen the half-range of variables on a bound.
    variables : tuple of str
        The variable added, or the variables whose bound is widened.
    half_range_mm : float
        The (largest) half-range the variables get, mm.
    best_max_g : float
        The largest normalised constraint value the re-run reached (<= 0: feasible).
    text : str
        The step in words, e.g. ``"add lca_outer.x (+/-20 mm)"``.
    """

    action: str
    variables: tuple[str, ...]
    half_range_mm: float
    best_max_g: float
    text: str = field(default="")

    @property
    def feasible(self) -> bool:
        """Whether the re-run found a feasible point."""
        return self.best_max_g <= 0.0


def next_steps(
    space: DesignSpace,
    make_g: Callable[[DesignSpace], GFunction],
    result: FeasibilityResult,
    *,
    candidates: Sequence[str] = DESIGN_VARIABLES,
    widen_factors: Sequence[float] = (1.25, 1.5, 2.0),
    max_iter: int = 100,
) -> tuple[NextStep, ...]:
    """Remedies for an infeasible design space, each checked by re-running the stage.

    Two kinds are tried from the best point of ``result``: adding each coordinate of
    ``candidates`` that is not yet a variable (at the space's usual half-range), and
    widening the half-range of the variables that sit on a bound by each of
    ``widen_factors``. Every remedy is one local run of :func:`find_feasible` from the best
    point (the added coordinate at its baseline value).

    Parameters
    ----------
    space : DesignSpace
        The infeasible space.
    make_g : callable
        ``DesignSpace -> g`` (see :func:`find_feasible`): the normalised constraints of
        designs of that space.
    result : FeasibilityResult
        The stage's outcome on ``space``.

    Returns
    -------
    tuple of NextStep
        Feasible remedies first (adding before widening, then by the reached ``max g``),
        then the others by the reached ``max g``.
    """
    steps: list[NextStep] = []
    half = float(np.median(space.half_range_mm))
    best = dict(zip(space.variables, result.best_x, strict=True))
    overrides = dict(zip(space.variables, space.half_range_mm.tolist(), strict=True))
    for name in candidates:
        if name in space.variables:
            continue
        trial = DesignSpace.from_corner(space.corner, [*space.variables, name],
                                        half_range_override_mm={**overrides, name: half},
                                        source="feasibility")
        x0 = [best.get(v, float(b)) for v, b in zip(trial.variables, trial.baseline_mm,
                                                   strict=True)]
        res = find_feasible(make_g(trial), trial.lower_mm, trial.upper_mm,
                            g_names=result.g_names, variables=trial.variables,
                            x0=x0, starts=1, max_iter=max_iter)
        steps.append(NextStep("add", (name,), half, res.best_max_g,
                              f"add {name} to the design variables (+/-{half:g} mm)"))
    stuck = [item.split(" ")[0] for item in result.on_bound]
    for factor in widen_factors:
        if not stuck:
            break
        widened = {**overrides, **{v: overrides[v] * factor for v in stuck}}
        trial = DesignSpace.from_corner(space.corner, space.variables,
                                        half_range_override_mm=widened, source="feasibility")
        res = find_feasible(make_g(trial), trial.lower_mm, trial.upper_mm,
                            g_names=result.g_names, variables=trial.variables,
                            x0=result.best_x, starts=1, max_iter=max_iter)
        text = "widen " + ", ".join(f"{v} to +/-{widened[v]:g} mm" for v in stuck)
        steps.append(NextStep("widen", tuple(stuck), max(widened[v] for v in stuck),
                              res.best_max_g, text))
        if res.best_max_g <= 0.0:
            break
    steps.sort(key=lambda s: (not s.feasible, s.action != "add", s.best_max_g))
    return tuple(steps)


__all__ = ["BINDING_TOL", "FAILED_G", "FeasibilityResult", "NextStep", "check_box",
           "find_feasible", "improve", "next_steps"]
