"""The end of an optimisation: the merged optimum sets re-simulated exactly, the feasible
non-dominated designs kept, and the compromise chosen (or the least-violating design).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hardpoint.arrays import FloatArray
from hardpoint.names import RESPONSES
from hardpoint.optim.constraints import ConstraintSet, Slack
from hardpoint.optim.models import (
    ModelOutput,
    ResponseModel,
    compromise_index,
    nondominated,
    penalised,
    violation,
)


@dataclass(frozen=True, eq=False)
class Resimulated:
    """The baseline (row 0) and the kept designs re-simulated exactly.

    Attributes
    ----------
    X : ndarray (n, n_var)
        The kept designs' variables.
    points : ndarray (n + 1, 11, 3)
        The baseline's and the kept designs' hardpoints, mm.
    output : ModelOutput
        Their exact responses, baseline first.
    F_all, G_all : ndarray (n + 1, n_obj), (n + 1, n_g)
        Their objectives and normalised constraints, baseline first.
    """

    X: FloatArray
    points: FloatArray
    output: ModelOutput
    F_all: FloatArray
    G_all: FloatArray


def resimulate(exact: ResponseModel, corner_points: FloatArray, to_points: object,
               optima: Sequence[FloatArray], constraints: ConstraintSet,
               expressions: tuple[str, ...], tolerance: Slack) -> Resimulated:
    """Re-simulate the merged ``optima`` and the baseline exactly, in one batch, and keep
    the feasible non-dominated designs (else the least-violating one); ``to_points`` maps
    variables to hardpoints (:meth:`DesignSpace.to_points`)."""
    assert callable(to_points)
    X_all = np.unique(np.vstack(list(optima)), axis=0)
    pts = np.concatenate([corner_points[None], to_points(X_all)])
    out = exact(pts)
    F_all, G_all = penalised(out, constraints, expressions, tolerance)
    feasible_all = violation(G_all[1:]) <= 0.0
    if feasible_all.any():  # keep the feasible non-dominated designs of the merged sets
        idx = np.flatnonzero(feasible_all)
        keep = idx[nondominated(F_all[1:][idx])]
    else:  # the least-violating design
        keep = np.unique([int(np.argmin(violation(G_all[1:])))])
    rows = np.concatenate([[0], keep + 1])
    out = ModelOutput({k: v[rows] for k, v in out.responses.items()}, out.ok[rows],
                      tuple(out.failure[i] for i in rows))
    return Resimulated(X_all[keep], pts[rows], out, F_all[rows], G_all[rows])


def surrogate_errors(search: ResponseModel, designs: Resimulated
                     ) -> tuple[dict[str, FloatArray], dict[str, tuple[float, float, float,
                                                                         int]]]:
    """The surrogate's prediction of the kept designs and, per response, its error
    against the exact values: ``(max |error|, rms, mean, n)`` over the designs that
    assemble in both."""
    pred = search(designs.points[1:])
    exact = {k: v[1:] for k, v in designs.output.responses.items()}
    both = designs.output.ok[1:] & pred.ok
    errors = {}
    for name in (n for n in RESPONSES if n in pred.responses):
        err = pred.responses[name][both] - exact[name][both]
        errors[name] = ((float(np.max(np.abs(err))), float(np.sqrt(np.mean(err ** 2))),
                         float(np.mean(err)), int(err.size)) if err.size else
                        (math.nan, math.nan, math.nan, 0))
    return pred.responses, errors


def decide(F: FloatArray, G: FloatArray, g_names: tuple[str, ...],
           expressions: tuple[str, ...], weights: tuple[float, ...], decision: str,
           scale: FloatArray, lost_on_resimulation: bool) -> tuple[int, str, bool]:
    """The chosen design among the kept ones, the sentence saying how, and whether any is
    feasible. ``scale`` divides the objectives with ``decision="scaled"``;
    ``lost_on_resimulation`` says that the search found designs feasible on a surrogate."""
    CV = violation(G)
    feasible = CV <= 0.0
    if feasible.any():
        idx = np.flatnonzero(feasible)
        scaled = decision == "scaled"
        chosen = int(idx[compromise_index(F[idx], weights,
                                          scale if scaled else np.ones(len(weights)))])
        how = (f", each divided by its distance from the baseline to its floor "
               f"({', '.join(f'{s:.4g}' for s in scale)})" if scaled
               else ", in their own units")
        return chosen, (f"compromise of {idx.size} feasible Pareto designs: the least "
                        f"weighted sum (weights {', '.join(f'{w:g}' for w in weights)}) of "
                        f"{', '.join(expressions)}{how}"), True
    chosen = int(np.argmin(CV))
    worst = [n for n, g in zip(g_names, G[chosen], strict=True) if g > 0.0]
    what = ("none of the Pareto designs that are feasible on the surrogate is feasible when "
            "re-simulated exactly" if lost_on_resimulation else "no feasible design was found")
    return chosen, (f"{what}; the chosen one is the least-violating design "
                    f"(violation {CV[chosen]:.4g}; violated: {', '.join(worst)})"), False
