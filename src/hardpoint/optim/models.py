"""The response models of the optimisation and what is computed from their output: the
objectives, the normalised constraints, the penalised values NSGA-II sees, the
non-dominated set, the violation and the compromise.

A :class:`ResponseModel` maps hardpoint arrays (n, 11, 3) mm to a :class:`ModelOutput`:
the exact kinematics (:class:`ExactModel`), a surrogate (:class:`SurrogateModel`) or the
robust model of :mod:`hardpoint.optim.robust`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import (
    OBJECTIVES,
    WEIGHTS,
)
from hardpoint.errors import InputError
from hardpoint.names import PAPER_RESPONSES, RESPONSES, variable_index
from hardpoint.optim.constraints import (
    DEFAULT_SLACK,
    ConstraintSet,
    Slack,
    parse_expression,
)
from hardpoint.values import by_value

if TYPE_CHECKING:
    pass


PENALTY = 1.0e3
"""Objective value and normalised violation given to a design that cannot assemble."""

DEFAULT_WEIGHTS = WEIGHTS
"""Decision weights of the normalised objectives (camber, toe): the default
:data:`hardpoint.defaults.WEIGHTS`."""


@by_value
@dataclass(frozen=True)
class ModelOutput:
    """Responses of a batch of designs.

    Attributes
    ----------
    responses : dict of str to ndarray
        Each of :data:`hardpoint.names.RESPONSES` -> (n,) (deg, Sm in mm); NaN if failed.
    ok : ndarray of bool, shape (n,)
        Whether the design assembles through the stroke and all responses are finite.
    failure : tuple of (str or None)
        Why each failed design failed.
    objectives : ndarray (n, n_obj) or None
        Objective values computed by the model itself (a robust model's statistic over
        tolerance samples); None: the objective expressions of ``responses``.
    g : ndarray (n, n_g) or None
        Normalised constraints computed by the model itself, columns as the model's
        ``g_names`` (a robust model's yield); None: the constraint set on ``responses``.
    states : tuple of dict of str to ndarray
        Responses of the same designs in further states where the constraints must hold
        too (the two extreme temperatures of a thermal model), each response -> (n,); their
        constraint columns follow those of ``responses`` (only the constraints on
        :data:`~hardpoint.names.RESPONSES`: :meth:`ConstraintSet.stroke_only`).
    """

    responses: dict[str, FloatArray]
    ok: BoolArray
    failure: tuple[str | None, ...]
    objectives: FloatArray | None = None
    g: FloatArray | None = None
    states: tuple[dict[str, FloatArray], ...] = ()


class ResponseModel(Protocol):
    """Anything that maps hardpoint arrays (n, 11, 3) mm to :class:`ModelOutput`."""

    def __call__(self, points: FloatArray) -> ModelOutput: ...


def _finalise(responses: Mapping[str, npt.ArrayLike], ok: npt.ArrayLike,
              failure: Sequence[str | None]) -> ModelOutput:
    names = [n for n in RESPONSES if n in responses] + sorted(
        n for n in responses if n not in RESPONSES)
    r = {name: np.asarray(responses[name], dtype=np.float64).ravel() for name in names}
    ok_a = np.asarray(ok, dtype=bool).ravel().copy()
    finite = np.all(np.column_stack([np.isfinite(v) for v in r.values()]), axis=1)
    reasons = list(failure)
    for i in np.flatnonzero(ok_a & ~finite):
        reasons[i] = "a response is not finite"
    ok_a &= finite
    return ModelOutput(r, ok_a, tuple(None if ok_a[i] else (reasons[i] or "failed")
                                      for i in range(ok_a.size)))


@dataclass(frozen=True, eq=False)
class ExactModel:
    """Responses from the exact kinematics, every response of a whole batch in one call of
    the fused kernel (:class:`hardpoint.kinematics.response_kernel.FusedResponses`; the same
    values as :func:`hardpoint.kinematics.responses.evaluate_points` to rounding).

    Km and scrub_change_max_mm are measured against ``corner`` (the baseline design).
    """

    corner: Corner
    travel_mm: FloatArray | None = None

    @cached_property
    def kernel(self) -> Any:
        """The fused kernel prepared for this baseline and stroke (built on first use)."""
        from hardpoint.kinematics.response_kernel import (
            FusedResponses,  # the kinematics, imported on use
        )

        return FusedResponses(self.corner, self.travel_mm)

    def __call__(self, points: FloatArray) -> ModelOutput:
        batch = self.kernel(points)
        return _finalise(batch.responses, batch.ok, batch.failures())


@dataclass(frozen=True, eq=False)
class SurrogateModel:
    """Responses predicted by a fitted surrogate from the coordinates of its variables.

    ``predict`` maps ``(n, len(variables))`` absolute coordinates in mm to a dict
    response -> (n,). Every response of :data:`PAPER_RESPONSES` must be predicted.
    """

    variables: tuple[str, ...]
    predict: Callable[[FloatArray], Mapping[str, npt.ArrayLike]]

    def __call__(self, points: FloatArray) -> ModelOutput:
        cols = [variable_index(v) for v in self.variables]
        X = np.column_stack([points[:, r, c] for r, c in cols])
        predicted = self.predict(X)
        missing = [n for n in PAPER_RESPONSES if n not in predicted]
        if missing:
            raise InputError("surrogate", "responses", missing, "the surrogate does not predict")
        return _finalise(predicted, np.ones(X.shape[0], dtype=bool), (None,) * X.shape[0])


def objectives(responses: Mapping[str, npt.ArrayLike],
               expressions: Sequence[str] = OBJECTIVES) -> FloatArray:
    """Objective values, shape (n, len(expressions)); default f1 = Cx - Cs (camber change,
    deg) and f2 = Tx - Ts (toe change, deg)."""
    cols = []
    for text in expressions:
        terms = parse_expression(text, source="objectives")
        cols.append(np.sum([c * np.asarray(responses[name], dtype=np.float64)
                            for name, c in terms.items()], axis=0))
    return np.column_stack(cols)


def model_g(output: ModelOutput, constraints: ConstraintSet,
            tolerance: Slack | None = None) -> FloatArray:
    """Normalised constraints (n, n_g) of a model output: the model's own when it computes
    them (a robust model), else from its responses, strict (``tolerance`` None) or within
    the feasibility tolerance."""
    if output.g is not None:
        return np.array(output.g, dtype=np.float64)

    def g(responses: Mapping[str, npt.ArrayLike], judged: ConstraintSet) -> FloatArray:
        return (judged.g(responses) if tolerance is None
                else judged.g_tolerant(responses, tolerance))

    G = g(output.responses, constraints)
    if not output.states:
        return G
    judged = constraints.stroke_only()
    with np.errstate(invalid="ignore"):
        return np.hstack([G, *(g(r, judged) for r in output.states)])


def model_fg(output: ModelOutput, constraints: ConstraintSet, expressions: Sequence[str],
             tolerance: Slack | None = None) -> tuple[FloatArray, FloatArray]:
    """Objectives (n, n_obj), the model's own when it computes them, and :func:`model_g`."""
    F = (np.array(output.objectives, dtype=np.float64) if output.objectives is not None
         else objectives(output.responses, expressions))
    return F, model_g(output, constraints, tolerance)


def penalised(output: ModelOutput, constraints: ConstraintSet,
              expressions: Sequence[str] = OBJECTIVES,
              tolerance: Slack | None = DEFAULT_SLACK) -> tuple[FloatArray, FloatArray]:
    """Objectives (n, n_obj) and normalised constraints (n, n_g + 1) of a model output.

    With a ``tolerance`` the constraints are :meth:`ConstraintSet.g_tolerant` (``g <= 0``
    means met within the feasibility tolerance: how designs are judged); with None they are
    the strict :meth:`ConstraintSet.g` (how the search sees them, so that it aims inside the
    bounds rather than at the edge of the tolerance). The last column of G is the
    assembly constraint: 0 when the design assembles, :data:`PENALTY` when it does not. A
    failed design also gets :data:`PENALTY` in every objective and every other constraint,
    so it is always worse than an assembling design.
    """
    F, G = model_fg(output, constraints, expressions, tolerance)
    bad = ~output.ok
    F[bad] = PENALTY
    G[bad] = PENALTY
    assembly = np.where(bad, PENALTY, 0.0)
    G = np.column_stack([G, assembly])
    return np.nan_to_num(F, nan=PENALTY), np.nan_to_num(G, nan=PENALTY)


def nondominated(F: npt.ArrayLike) -> BoolArray:
    """Mask of the designs no other design dominates (all objectives minimised).

    Parameters
    ----------
    F : array_like, shape (n, n_obj)

    Returns
    -------
    ndarray of bool, shape (n,)
        Duplicated rows are all kept.

    Examples
    --------
    >>> nondominated([[1, 2], [2, 1], [2, 2], [1, 2]]).tolist()
    [True, True, False, True]
    """
    F_a = np.atleast_2d(np.asarray(F, dtype=np.float64))
    le = np.all(F_a[:, None, :] <= F_a[None, :, :], axis=2)  # le[i, j]: i <= j everywhere
    lt = np.any(F_a[:, None, :] < F_a[None, :, :], axis=2)
    dominated = np.any(le & lt, axis=0)  # some i dominates j
    return np.asarray(~dominated, dtype=bool)


def violation(G: FloatArray) -> FloatArray:
    """Total constraint violation sum(max(g, 0)) per design (pymoo's CV), shape (n,)."""
    return np.clip(G, 0.0, None).sum(axis=1) if G.shape[1] else np.zeros(G.shape[0])


def compromise_index(F: npt.ArrayLike, weights: Sequence[float] = DEFAULT_WEIGHTS,
                     scale: npt.ArrayLike | None = None) -> int:
    """Index of the design minimising the weighted sum of normalised objectives.

    With ``scale`` each objective is divided by its own scale, ``f_j / scale_j`` (the
    optimiser passes each objective's distance from the baseline to the floor the
    constraints allow, so that a unit means "all of the improvement available"). Without
    it each objective is min-max normalised over the given set, ``(f - min) / (max - min)``
    (0 where all are equal). Then ``sum_j w_j f_j`` is minimised; ties go to the first.

    Parameters
    ----------
    F : array_like, shape (n, n_obj)
        Objectives of the candidate set (the feasible Pareto designs).
    weights : sequence of float, length n_obj
        Non-negative weights, default (1, 1.5) for (camber, toe).
    scale : array_like, shape (n_obj,), optional
        Positive scale of each objective.
    """
    F_a = np.atleast_2d(np.asarray(F, dtype=np.float64))
    w = np.asarray(weights, dtype=np.float64)
    if F_a.shape[0] == 0:
        raise ValueError("no candidate designs")
    if w.shape != (F_a.shape[1],) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() == 0:
        raise InputError("optimisation", "weights", tuple(weights),
                         f"need {F_a.shape[1]} non-negative weights, not all zero")
    if scale is not None:
        s = np.asarray(scale, dtype=np.float64)
        if s.shape != w.shape or not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise InputError("optimisation", "scale", s.tolist(),
                             f"need {F_a.shape[1]} positive objective scales")
        return int(np.argmin((F_a / s) @ w))
    lo, hi = F_a.min(axis=0), F_a.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    return int(np.argmin(((F_a - lo) / span) @ w))
