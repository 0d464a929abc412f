"""The start of an optimisation: the feasibility stage (possibly widening a screened set of
variables) and the designs NSGA-II's first population is seeded with.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.doe.design_variables import DesignSpace
from hardpoint.names import DESIGN_VARIABLES
from hardpoint.optim.constraints import ConstraintSet
from hardpoint.optim.feasibility import (
    FeasibilityResult,
    NextStep,
    find_feasible,
    improve,
    next_steps,
)
from hardpoint.optim.models import ResponseModel, model_fg, model_g, objectives


def _feasibility_g(model: ResponseModel, space: DesignSpace, constraints: ConstraintSet
                   ) -> Callable[[FloatArray], FloatArray]:
    """``X -> G``: strict normalised constraints of designs of ``space`` (NaN if failed)."""

    def g(X: FloatArray) -> FloatArray:
        out = model(space.to_points(X))
        G = model_g(out, constraints)
        G[~out.ok] = np.nan
        return G

    return g


EXTEND_GAIN = 0.05
"""A coordinate outside a screened set is added when freeing it lowers the decision's
scaled weighted objective by more than this (a share of the baseline-to-floor distance)."""

MAX_EXTENSIONS = 4
"""At most this many coordinates are added to a screened set by the objective check."""


@dataclass(frozen=True, eq=False)
class _Scalarised:
    """The problem seen by the local polish: objectives and constraints of designs of one
    space, objectives scaled by their distance from the baseline to their floor (or by
    their baseline value when the constraints set no floor)."""

    model: ResponseModel
    constraints: ConstraintSet
    expressions: tuple[str, ...]
    weights: tuple[float, ...]
    floor: FloatArray
    scale: FloatArray

    @classmethod
    def of(cls, model: ResponseModel, corner: Corner, constraints: ConstraintSet,
           expressions: tuple[str, ...], weights: tuple[float, ...]) -> _Scalarised:
        base = objectives(model(corner.points[None]).responses, expressions)[0]
        floors = [constraints.floor(text) for text in expressions]
        floor = np.array([0.0 if f is None else f for f in floors])
        scale = np.array([max(abs(b - f) if f is not None else abs(b), 1e-6)
                          for b, f in zip(base, floors, strict=True)])
        return cls(model, constraints, expressions, weights, floor, scale)

    def fg(self, space: DesignSpace) -> Callable[[FloatArray], tuple[FloatArray, FloatArray]]:
        def fg(X: FloatArray) -> tuple[FloatArray, FloatArray]:
            out = self.model(space.to_points(X))
            F, G = model_fg(out, self.constraints, self.expressions)  # strict: aims inside
            F[~out.ok] = np.nan
            G[~out.ok] = np.nan
            return F, G

        return fg

    def value(self, F: FloatArray) -> float:
        """The decision's weighted objective, scaled: 0 on every floor, 1 at the baseline."""
        w = np.asarray(self.weights, dtype=np.float64)
        return float(((F - self.floor) / self.scale) @ w / w.sum())

    def polish(self, space: DesignSpace, x0: npt.ArrayLike,
               weights: npt.ArrayLike | None = None) -> tuple[FloatArray, FloatArray]:
        """:func:`~hardpoint.optim.feasibility.improve` from ``x0``: (x, F)."""
        w = np.asarray(self.weights if weights is None else weights, dtype=np.float64)
        x, F, _ = improve(self.fg(space), x0, space.lower_mm, space.upper_mm, w / self.scale)
        return x, F

    def anchors(self, space: DesignSpace, starts: FloatArray) -> FloatArray:
        """Feasible designs near the ends and the knee of the front, for NSGA-II to start
        from: from each start, each objective alone and the decision's weighted sum are
        lowered, keeping every constraint."""
        n = len(self.expressions)
        directions = [np.eye(n)[j] for j in range(n)]
        if n > 1:
            directions.append(np.asarray(self.weights, dtype=np.float64))
        out = [self.polish(space, x0, w)[0] for x0 in starts for w in directions]
        return np.array(out) if out else np.empty((0, space.n_variables))

    def extend(self, space: DesignSpace, x0: FloatArray
               ) -> tuple[DesignSpace, FloatArray, list[str]]:
        """Add, one at a time, the coordinates outside ``space`` whose freedom lowers the
        polished weighted objective by more than :data:`EXTEND_GAIN`; each candidate is
        checked by a polish from the current best design with it at its baseline value.

        Returns the (possibly wider) space, its best design and a note per addition.
        """
        x, F = self.polish(space, x0)
        current = self.value(F)
        notes: list[str] = []
        half = float(np.median(space.half_range_mm))
        for _ in range(MAX_EXTENSIONS):
            best: tuple[float, str, DesignSpace, FloatArray] | None = None
            for name in DESIGN_VARIABLES:
                if name in space.variables:
                    continue
                trial = DesignSpace.from_corner(
                    space.corner, [*space.variables, name],
                    half_range_override_mm={
                        **dict(zip(space.variables, space.half_range_mm.tolist(),
                                   strict=True)), name: half},
                    source="optimisation")
                known = dict(zip(space.variables, x, strict=True))
                start = np.array([known.get(v, b) for v, b in
                                  zip(trial.variables, trial.baseline_mm, strict=True)])
                x_t, F_t = self.polish(trial, start)
                value = self.value(F_t)
                if current - value > EXTEND_GAIN and (best is None or value < best[0]):
                    best = (value, name, trial, x_t)
            if best is None:
                break
            value, name, space, x = best
            notes.append(f"added {name} (+/-{half:g} mm): freeing it lowers the scaled "
                         f"weighted objective of the polished design from {current:.3f} to "
                         f"{value:.3f} (0 = on every floor, 1 = the baseline)")
            current = value
        return space, x, notes


def _extend(space: DesignSpace, steps: Sequence[NextStep]) -> DesignSpace | None:
    """The space with the first feasible "add" step applied (None if there is none)."""
    for step in steps:
        if step.action == "add" and step.feasible:
            half = dict(zip(space.variables, space.half_range_mm.tolist(), strict=True))
            half.update({v: step.half_range_mm for v in step.variables})
            return DesignSpace.from_corner(space.corner, [*space.variables, *step.variables],
                                           half_range_override_mm=half, source="feasibility")
    return None


@dataclass(frozen=True, eq=False)
class Seeding:
    """Outcome of :func:`seed_search`.

    Attributes
    ----------
    space : DesignSpace
        The space searched (the given one, or widened by the feasibility stage).
    feasibility : FeasibilityResult or None
        The feasibility stage (None when it did not run).
    steps : tuple of NextStep
        Checked remedies when no design was feasible.
    notes : tuple of str
        What was added to the space, and why.
    initial : ndarray (n, n_var) or None
        NSGA-II's seeded designs (None: a random first population).
    problem : _Scalarised
        The scalarised problem (its objective scales serve the decision).
    """

    space: DesignSpace
    feasibility: FeasibilityResult | None
    steps: tuple[NextStep, ...]
    notes: tuple[str, ...]
    initial: FloatArray | None
    problem: _Scalarised


def _feasible_space(exact: ResponseModel, space: DesignSpace, constraints: ConstraintSet,
                    g_names: tuple[str, ...], starts: int, seed: int, extend: bool,
                    notes: list[str]
                    ) -> tuple[DesignSpace, FeasibilityResult | None, tuple[NextStep, ...]]:
    """The feasibility stage from ``starts`` starts; with ``extend`` the first feasible
    "add a variable" remedy is applied while none is feasible (at most four times)."""
    feasibility: FeasibilityResult | None = None
    steps: tuple[NextStep, ...] = ()
    for _ in range(4):
        feasibility = find_feasible(
            _feasibility_g(exact, space, constraints), space.lower_mm, space.upper_mm,
            g_names=g_names, variables=space.variables, x0=space.baseline_mm, starts=starts,
            seed=seed)
        if feasibility.feasible:
            break
        steps = next_steps(space, lambda s: _feasibility_g(exact, s, constraints),
                           feasibility)
        wider = _extend(space, steps) if extend else None
        if wider is None:
            break
        added = [v for v in wider.variables if v not in space.variables]
        notes.append(
            f"the {space.n_variables} variables cannot meet every constraint (best "
            f"largest g {feasibility.best_max_g:+.4g}; binding: "
            f"{', '.join(feasibility.binding)}); added {', '.join(added)}")
        space = wider
    if feasibility is not None and feasibility.feasible:
        steps = ()
    return space, feasibility, steps


def seed_search(exact: ResponseModel, corner: Corner, space: DesignSpace,
                constraints: ConstraintSet, expressions: tuple[str, ...],
                weights: tuple[float, ...], g_names: tuple[str, ...], starts: int, seed: int,
                extend: bool) -> Seeding:
    """Run the feasibility stage on the exact model (when ``starts`` and ``g_names``) and
    seed NSGA-II: the feasible end points, anchors polished from them, the best point and
    the baseline. With ``extend`` a screened set may be widened, by the feasibility
    stage's remedies or by the objective check of :meth:`_Scalarised.extend`."""
    notes: list[str] = []
    feasibility: FeasibilityResult | None = None
    steps: tuple[NextStep, ...] = ()
    if starts and g_names:
        space, feasibility, steps = _feasible_space(exact, space, constraints, g_names,
                                                    starts, seed, extend, notes)
    problem = _Scalarised.of(exact, corner, constraints, expressions, weights)
    if feasibility is None:
        return Seeding(space, None, steps, tuple(notes), None, problem)
    anchors = np.empty((0, space.n_variables))
    if feasibility.feasible:
        first_starts = feasibility.feasible_X[:2]
        if extend:
            wider, best, added = problem.extend(space, first_starts[0])
            if added:
                notes.extend(added)
                space = wider
                first_starts = best[None]
                first = feasibility
                again = find_feasible(  # the stage on the final space, from the polish
                    _feasibility_g(exact, space, constraints), space.lower_mm,
                    space.upper_mm, g_names=g_names, variables=space.variables, x0=best,
                    starts=1, seed=seed)
                # the stage's own starts (as configured); the one start from the polished
                # design on the final variables is said in the notes
                feasibility = replace(
                    again, starts=first.starts,
                    evaluations=first.evaluations + again.evaluations,
                    elapsed_s=first.elapsed_s + again.elapsed_s)
                notes.append("the feasibility stage ran once more, from the polished "
                             f"design on the final {space.n_variables} variables")
        anchors = problem.anchors(space, first_starts)
    initial = np.vstack([anchors, feasibility.feasible_X, feasibility.best_x[None],
                         space.baseline_mm[None]])
    return Seeding(space, feasibility, steps, tuple(notes), initial, problem)
