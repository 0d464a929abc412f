"""NSGA-II hardpoint optimisation: the hardpoint problem on top of the NSGA-II driver
(:mod:`hardpoint.optim.nsga2`, the only module of hardpoint that imports pymoo).

:func:`optimize` builds the problem: variables ``"<point>.<axis>"`` within
+/- ``half_range_mm`` of the baseline, objectives f1 = Cx - Cs (camber change) and
f2 = Tx - Ts (toe change), the constraints of :mod:`hardpoint.optim.constraints`; the whole
population is evaluated in one batched call of a :class:`ResponseModel` (the exact
kinematics, or a surrogate), and :func:`~hardpoint.optim.nsga2.minimize_nsga2` searches.
The Pareto designs are then re-simulated exactly and the compromise design is chosen
(:func:`compromise_index`). Stopping on Ctrl-C, checkpoints and resume are the driver's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.blas import one_blas_thread
from hardpoint.corner import Corner
from hardpoint.defaults import (
    DECISION,
    DECISIONS,
    FEASIBILITY_STARTS,
    OBJECTIVES,
    RESTARTS,
    OptimizationMode,
)
from hardpoint.doe.design_variables import DEFAULT_HALF_RANGE_MM, DesignSpace
from hardpoint.errors import InputError
from hardpoint.names import DESIGN_VARIABLES, RESPONSES
from hardpoint.optim.constraints import (
    DEFAULT_CONSTRAINTS,
    DEFAULT_SLACK,
    ConstraintCheck,
    ConstraintSet,
    Slack,
    parse_expression,
)
from hardpoint.optim.decision import decide, resimulate, surrogate_errors
from hardpoint.optim.feasibility import (
    FeasibilityResult,
    NextStep,
)
from hardpoint.optim.models import (
    DEFAULT_WEIGHTS,
    PENALTY,
    ExactModel,
    ModelOutput,
    ResponseModel,
    SurrogateModel,
    compromise_index,
    model_fg,
    model_g,
    nondominated,
    objectives,
    penalised,
    violation,
)
from hardpoint.optim.nsga2 import (
    DEFAULT_NSGA2,
    GenerationRecord,
    NSGA2Run,
    NSGA2Settings,
    checkpoint_name,
    find_checkpoint,
    minimize_nsga2,
)
from hardpoint.optim.seeding import seed_search

if TYPE_CHECKING:
    import pandas as pd

PUBLISHED_VARIABLES: tuple[str, ...] = (
    "uca_front.y", "uca_front.z", "uca_rear.y", "uca_outer.y", "uca_outer.z", "lca_front.x",
    "lca_outer.y", "lca_outer.z", "tierod_inner.x", "tierod_inner.z", "tierod_outer.x",
    "tierod_outer.y", "tierod_outer.z",
)
"""The 13 coordinates changed by the published optimised lunar-rover corner (preset
``lunar-rover-published-opt``), in DV
order (``variables="published"``)."""

_OBJECTIVE_COLUMNS = {OBJECTIVES[0]: "camber_change_", OBJECTIVES[1]: "toe_change_"}
"""Column stems of the default objectives in :meth:`OptimizationResult.to_frame`."""


# ---------------------------------------------------------------------------------------
# Hardpoint problem
# ---------------------------------------------------------------------------------------

def resolve_variables(variables: str | Sequence[str], source: str = "optimisation",
                      key: str = "variables") -> tuple[str, ...]:
    """Turn ``"all"``, ``"published"``, a comma list or a sequence into DV-ordered ids.

    Raises
    ------
    InputError
        For an unknown or repeated variable, or an empty list.
    """
    if isinstance(variables, str):
        text = variables.strip()
        if text == "all":
            return DESIGN_VARIABLES
        if text == "published":
            return PUBLISHED_VARIABLES
        names = [v.strip() for v in text.split(",") if v.strip()]
    else:
        names = [str(v) for v in variables]
    if not names:
        raise InputError(source, key, variables, "no design variables given")
    for name in names:
        if name not in DESIGN_VARIABLES:
            raise InputError(source, key, name,
                             "unknown design variable; expected '<point>.<axis>' with a point "
                             "of the arms or tie rod, e.g. lca_outer.z")
    if len(set(names)) != len(names):
        raise InputError(source, key, variables, "a variable appears twice")
    return tuple(v for v in DESIGN_VARIABLES if v in names)


def design_space(corner: Corner, variables: str | Sequence[str] | DesignSpace,
                 half_range_mm: float | Mapping[str, float] = DEFAULT_HALF_RANGE_MM) -> DesignSpace:
    """The design space of a run: the variables within +/- ``half_range_mm`` of ``corner``.

    Parameters
    ----------
    corner : Corner
        Baseline design.
    variables : str, sequence of str or DesignSpace
        See :func:`resolve_variables`; a :class:`DesignSpace` (e.g. from a sensitivity
        selection) is used as it is and must be built on ``corner``'s hardpoints.
    half_range_mm : float or mapping
        Half-range of every variable, or per variable (others get the default 20 mm), mm.
    """
    if isinstance(variables, DesignSpace):
        if not np.array_equal(variables.corner.points, corner.points):
            raise InputError("optimisation", "variables", "design space",
                             "the design space was built on a different corner")
        return variables
    names = resolve_variables(variables, source="optimisation", key="variables")
    if isinstance(half_range_mm, Mapping):
        return DesignSpace.from_corner(corner, names, half_range_override_mm=half_range_mm,
                                       source="optimisation")
    return DesignSpace.from_corner(corner, names, half_range_mm=half_range_mm,
                                   source="optimisation")


@dataclass(frozen=True)
class SurrogateError:
    """Surrogate minus exact value of one response over the re-simulated Pareto designs.

    Attributes
    ----------
    max_abs, rms, mean : float
        Largest absolute error, root mean square and mean (bias), deg (Sm: mm).
    n : int
        Designs compared (those that assemble exactly).
    """

    max_abs: float
    rms: float
    mean: float
    n: int


@dataclass(frozen=True)
class RestartRecord:
    """One independent NSGA-II run of :func:`optimize`.

    Attributes
    ----------
    seed : int
    generations, n_eval : int
        Generations completed and evaluations.
    n_optimum : int
        Designs of its optimum set.
    n_feasible : int
        Of those, feasible on the search model.
    history : tuple of GenerationRecord
    """

    seed: int
    generations: int
    n_eval: int
    n_optimum: int
    n_feasible: int
    history: tuple[GenerationRecord, ...] = field(repr=False)


@dataclass(frozen=True, eq=False)
class OptimizationResult:
    """Outcome of :func:`optimize`; every reported value comes from the exact kinematics.

    Attributes
    ----------
    variables : tuple of str
        Design variables, the columns of ``X``.
    X : ndarray, shape (n, n_var)
        The Pareto designs (coordinates, mm), or the one least-violating design when no
        design is feasible.
    F : ndarray, shape (n, n_obj)
        Objectives (default f1 = Cx - Cs and f2 = Tx - Ts, deg), exact.
    G : ndarray, shape (n, n_g + 1)
        Normalised constraints (``g_names``; the last is assembly), exact.
    CV : ndarray, shape (n,)
        Constraint violation sum(max(g, 0)).
    feasible : ndarray of bool, shape (n,)
    responses : dict of str to ndarray
        Exact responses of the designs, each (n,).
    designs : tuple of Corner
        The designs as corners (baseline with ``X`` applied).
    chosen : int
        Index of the chosen design (compromise, or least violating).
    history : tuple of GenerationRecord
    any_feasible : bool
        Whether a feasible design was found (and verified exactly).
    message : str
        One line on how the chosen design was picked.
    baseline : Corner
    baseline_responses : dict of str to float
    baseline_F : ndarray, shape (n_obj,)
    constraints : ConstraintSet
    g_names : tuple of str
    objectives : tuple of str
        The objective expressions, the columns of ``F``.
    weights : tuple of float
    mode : {"exact", "surrogate"}
    seed, population, generations, n_eval : int
    interrupted : bool
    elapsed_s : float
    surrogate_responses : dict or None
        Surrogate predictions for the designs (surrogate mode).
    surrogate_error : dict of str to SurrogateError or None
    failure : tuple of (str or None)
        Why each design of ``X`` fails to assemble (None where it assembles).
    tolerance : Slack
        The feasibility tolerance that decided "met".
    feasibility : FeasibilityResult or None
        The feasibility stage on the final design space (None if it was not run).
    next_steps : tuple of NextStep
        Checked remedies when the feasibility stage found no feasible design.
    notes : tuple of str
        What the run changed on its own (e.g. variables added by the feasibility stage).
    added_variables : tuple of str
        Variables the run added to the given ones (``extend_variables``), in ``variables``.
    restarts : tuple of RestartRecord
        One record per independent NSGA-II run (seed, generations, feasible designs).
    """

    variables: tuple[str, ...]
    X: FloatArray
    F: FloatArray
    G: FloatArray
    CV: FloatArray
    feasible: BoolArray
    responses: dict[str, FloatArray]
    designs: tuple[Corner, ...]
    chosen: int
    history: tuple[GenerationRecord, ...]
    any_feasible: bool
    message: str
    baseline: Corner
    baseline_responses: dict[str, float]
    baseline_F: FloatArray
    constraints: ConstraintSet
    g_names: tuple[str, ...]
    objectives: tuple[str, ...]
    weights: tuple[float, ...]
    mode: str
    seed: int
    population: int
    generations: int
    n_eval: int
    interrupted: bool
    elapsed_s: float
    space: DesignSpace
    surrogate_responses: dict[str, FloatArray] | None = None
    surrogate_error: dict[str, SurrogateError] | None = None
    failure: tuple[str | None, ...] = field(default=())
    tolerance: Slack = DEFAULT_SLACK
    feasibility: FeasibilityResult | None = None
    next_steps: tuple[NextStep, ...] = ()
    notes: tuple[str, ...] = ()
    restarts: tuple[RestartRecord, ...] = ()
    added_variables: tuple[str, ...] = ()

    @property
    def chosen_corner(self) -> Corner:
        """The chosen design as a complete corner."""
        return self.designs[self.chosen]

    @property
    def chosen_responses(self) -> dict[str, float]:
        """Exact responses of the chosen design."""
        return {k: float(v[self.chosen]) for k, v in self.responses.items()}

    def constraint_report(self, index: int | None = None) -> tuple[ConstraintCheck, ...]:
        """The constraint checks (see :meth:`ConstraintSet.report`) of design ``index``
        (default: the chosen one)."""
        i = self.chosen if index is None else index
        return self.constraints.report({k: v[i:i + 1] for k, v in self.responses.items()},
                                       self.tolerance)

    def baseline_constraint_report(self) -> tuple[ConstraintCheck, ...]:
        """The constraint checks of the baseline design."""
        return self.constraints.report({k: np.array([v]) for k, v in
                                        self.baseline_responses.items()}, self.tolerance)

    @property
    def worst_margin(self) -> tuple[str, float, str]:
        """The chosen design's constraint with the smallest signed margin: (name, margin,
        unit); the margin is negative when the constraint is not met (-inf without a
        value)."""
        margins = [(-math.inf if c.margin is None else c.margin, c)
                   for c in self.constraint_report()]
        if not margins:
            return ("", math.inf, "")
        margin, check = min(margins, key=lambda m: m[0])
        return (check.name, margin, check.unit)

    @property
    def on_bound(self) -> tuple[str, ...]:
        """Variables of the chosen design within 1e-6 mm of their box, e.g.
        ``"uca_outer.z (upper)"``."""
        return self.space.on_bound(self.X[self.chosen])

    @property
    def floors(self) -> dict[str, float | None]:
        """The least value the constraints allow each objective (None: unbounded), see
        :meth:`ConstraintSet.floor`."""
        return {text: self.constraints.floor(text) for text in self.objectives}

    def to_frame(self) -> pd.DataFrame:
        """One row per design: ``design``, the variables (mm), the objectives
        (``f1_camber_change_deg``, ``f2_toe_change_deg`` for the default ones), the
        responses, the normalised constraints ``g[...]``, ``violation``, ``feasible`` and
        ``chosen`` (the table ``pareto.csv``)."""
        import pandas as pd

        data: dict[str, Any] = {"design": np.arange(len(self.X))}
        for j, var in enumerate(self.variables):
            data[var] = self.X[:, j]
        for j, text in enumerate(self.objectives):
            data[f"f{j + 1}_{_OBJECTIVE_COLUMNS.get(text, '')}deg"] = self.F[:, j]
        for name in (n for n in RESPONSES if n in self.responses):
            data[name] = self.responses[name]
        for j, name in enumerate(self.g_names):
            data[f"g[{name}]"] = self.G[:, j]
        data["violation"] = self.CV
        data["feasible"] = self.feasible
        data["chosen"] = np.arange(len(self.X)) == self.chosen
        return pd.DataFrame(data)


def _fingerprint(corner: Corner, space: DesignSpace, constraints: ConstraintSet,
                 objectives_t: tuple[str, ...], mode: str, travel_mm: FloatArray | None,
                 model_id: str, tolerance: Slack) -> dict[str, Any]:
    return {
        "tolerance": (tolerance.deg, tolerance.mm, tolerance.nmm),
        "corner_points": np.array(corner.points),
        "variables": space.variables,
        "half_range_mm": np.array(space.half_range_mm),
        "constraints": tuple((c.name, c.expression, c.lower, c.upper, c.scale)
                             for c in constraints),
        "mode": mode,
        "objectives": objectives_t,
        "travel_mm": None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64),
        "model": model_id,
    }


@one_blas_thread()
def optimize(
    corner: Corner,
    variables: str | Sequence[str] | DesignSpace,
    *,
    half_range_mm: float | Mapping[str, float] = DEFAULT_HALF_RANGE_MM,
    constraints: ConstraintSet = DEFAULT_CONSTRAINTS,
    objective_expressions: Sequence[str] = OBJECTIVES,
    weights: Sequence[float] = DEFAULT_WEIGHTS,
    mode: OptimizationMode = "exact",
    surrogate: ResponseModel | None = None,
    exact_model: ResponseModel | None = None,
    travel_mm: npt.ArrayLike | None = None,
    nsga2: NSGA2Settings = DEFAULT_NSGA2,
    restarts: int = RESTARTS,
    feasibility_starts: int = FEASIBILITY_STARTS,
    extend_variables: bool = False,
    tolerance: Slack = DEFAULT_SLACK,
    model_id: str = "",
    decision: str = DECISION,
) -> OptimizationResult:
    """Optimise the hardpoints of ``corner`` for small camber and toe change with NSGA-II.

    The run has three steps:

    1. **Feasibility stage** (:func:`~hardpoint.optim.feasibility.find_feasible`, on the
       exact model): minimise the largest normalised constraint value from
       ``feasibility_starts`` starts (the baseline and a seeded Latin hypercube). Feasible
       end points seed NSGA-II's initial population with the baseline. If none is found,
       checked remedies are computed (:func:`~hardpoint.optim.feasibility.next_steps`);
       with ``extend_variables`` the first "add a variable" remedy that is feasible is
       applied (repeatedly, up to three variables) and said in ``notes``.
    2. **NSGA-II**, ``restarts`` independent runs with seeds ``nsga2.seed, nsga2.seed + 1,
       ...``, their optimum sets merged.
    3. **Decision**: the merged designs are re-simulated exactly; among the feasible
       non-dominated ones the compromise (:func:`compromise_index`) is chosen, else the
       least-violating design.

    Parameters
    ----------
    corner : Corner
        The baseline design; Km and the scrub guard are measured against it.
    variables : str, sequence of str or DesignSpace
        ``"all"``, ``"published"``, a comma list, ids ``"<point>.<axis>"``, or a ready
        :class:`~hardpoint.doe.design_variables.DesignSpace` (e.g. of a sensitivity selection).
    half_range_mm : float or mapping
        Half-width of each variable's box around its baseline value, mm (default 20);
        ignored when ``variables`` is a DesignSpace.
    constraints : ConstraintSet
        Default: the paper's constraints and the stroke-wide guards.
    objective_expressions : sequence of str
        Objectives to minimise, as response expressions; default ``("Cx - Cs", "Tx - Ts")``.
    weights : sequence of float
        Decision weights of the objectives, default (1, 1.5) (camber, toe).
    decision : {"literal", "scaled"}
        ``"literal"`` (default): the compromise minimises ``sum_j w_j f_j`` in the
        objectives' own units (deg), as the source study weights them; ``"scaled"``: each
        objective is divided by its distance from the baseline to its floor first.
    mode : {"exact", "surrogate"}
        ``"exact"`` evaluates every individual with the kinematics; ``"surrogate"`` uses
        ``surrogate`` during the search and re-simulates the Pareto designs exactly.
    surrogate : ResponseModel or None
        Needed in surrogate mode, e.g. a :class:`SurrogateModel`.
    exact_model : ResponseModel or None
        The exact evaluation; default ``ExactModel(corner, travel_mm)``.
    travel_mm : array_like or None
        Travel samples of the exact sweeps, mm; default -120..120 mm in 241 points.
    nsga2 : NSGA2Settings
        Population, generations, seed, checkpoints, resume, callback and Ctrl-C handling of
        each NSGA-II run (as :func:`~hardpoint.optim.nsga2.minimize_nsga2`); the seed also
        seeds the feasibility stage. Restart ``r`` runs with seed ``nsga2.seed + r`` and
        checkpoints to ``checkpoint-<r>.npz`` (restart 0: ``checkpoint.npz``);
        ``on_generation`` sees generations counted over all restarts.
    restarts : int
        Independent NSGA-II runs (seeds ``nsga2.seed .. nsga2.seed + restarts - 1``),
        fronts merged.
    feasibility_starts : int
        Starts of the feasibility stage; 0 skips it (random initial population).
    extend_variables : bool
        Let the feasibility stage add variables when the given ones cannot meet the
        constraints (meant for variables chosen by a screen, not for a user's list).
    tolerance : Slack
        How far outside a bound still counts as met (deg, mm, N·mm).
    model_id : str
        A label of the surrogate that a resumed run must share (e.g. its file's hash).

    Returns
    -------
    OptimizationResult
    """
    _check_run(mode, decision, restarts, feasibility_starts)
    travel = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
    exact = exact_model if exact_model is not None else ExactModel(corner, travel)
    space = design_space(corner, variables, half_range_mm)
    given_variables = space.variables
    expressions = tuple(objective_expressions)
    weights_t = tuple(float(w) for w in weights)
    search = _search_model(mode, surrogate, exact, space, corner, constraints, expressions,
                           weights_t)
    # a model that computes its own constraints (robust: the yield) names them
    model_g_names = tuple(getattr(search, "g_names", constraints.g_names))
    g_names = (*model_g_names, "assembly")

    # 1. feasibility stage (exact model), possibly extending a screened variable set
    seeded = seed_search(exact, corner, space, constraints, expressions, weights_t,
                         model_g_names, feasibility_starts, nsga2.seed, extend_variables)
    space = seeded.space

    # 2. independent NSGA-II runs
    runs, records = _restarts(search, space, constraints, expressions, g_names, nsga2,
                              restarts, seeded.initial,
                              _fingerprint(corner, space, constraints, expressions, mode,
                                           travel, model_id, tolerance))
    interrupted = any(run.interrupted for run in runs)

    # 3. re-simulate the merged optimum sets and the baseline exactly, in one batch; decide
    kept = resimulate(exact, corner.points, space.to_points, [run.X for run in runs],
                      constraints, expressions, tolerance)
    F, G = kept.F_all[1:], kept.G_all[1:]
    CV = violation(G)
    surrogate_responses, surrogate_error = None, None
    if mode == "surrogate":
        surrogate_responses, errors = surrogate_errors(search, kept)
        surrogate_error = {k: SurrogateError(*e) for k, e in errors.items()}
    chosen, message, any_feasible = decide(
        F, G, g_names, expressions, weights_t, decision, seeded.problem.scale,
        mode == "surrogate" and any(run.feasible.any() for run in runs))
    if interrupted:
        message += (f"; stopped after {sum(run.generations for run in runs)} of "
                    f"{restarts * nsga2.generations} generations")
    out = kept.output
    designs = tuple(corner.with_points(p, name=f"{corner.name}-opt-{i}")
                    for i, p in enumerate(kept.points[1:]))
    return OptimizationResult(
        variables=space.variables, X=kept.X, F=F, G=G, CV=CV, feasible=CV <= 0.0,
        responses={k: v[1:] for k, v in out.responses.items()}, designs=designs,
        chosen=chosen, history=runs[0].history, any_feasible=any_feasible, message=message,
        baseline=corner, baseline_responses={k: float(v[0]) for k, v in out.responses.items()},
        baseline_F=kept.F_all[0], constraints=constraints, g_names=g_names,
        objectives=expressions, weights=weights_t, mode=mode, seed=nsga2.seed,
        population=nsga2.population, generations=sum(run.generations for run in runs),
        n_eval=sum(run.n_eval for run in runs), interrupted=interrupted,
        elapsed_s=sum(run.elapsed_s for run in runs), space=space,
        surrogate_responses=surrogate_responses, surrogate_error=surrogate_error,
        failure=out.failure[1:], tolerance=tolerance, feasibility=seeded.feasibility,
        next_steps=seeded.steps, notes=seeded.notes, restarts=tuple(records),
        added_variables=tuple(v for v in space.variables if v not in given_variables),
    )


def _check_run(mode: str, decision: str, restarts: int, feasibility_starts: int) -> None:
    """Refuse an unknown mode or decision, or a count of restarts or starts out of range."""
    if mode not in ("exact", "surrogate"):
        raise InputError("optimisation", "mode", mode, "expected 'exact' or 'surrogate'")
    if decision not in DECISIONS:
        raise InputError("optimisation", "decision", decision,
                         f"expected one of {', '.join(DECISIONS)}")
    for key, value, least in (("restarts", restarts, 1),
                              ("feasibility_starts", feasibility_starts, 0)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < least:
            raise InputError("optimisation", key, value, f"must be an integer >= {least}")


def _search_model(mode: str, surrogate: ResponseModel | None, exact: ResponseModel,
                  space: DesignSpace, corner: Corner, constraints: ConstraintSet,
                  expressions: tuple[str, ...], weights: tuple[float, ...]) -> ResponseModel:
    """The model NSGA-II searches on (the surrogate in surrogate mode, else ``exact``),
    with the objectives, the weights and what the surrogate predicts checked."""
    search: ResponseModel = exact
    if mode == "surrogate":
        if surrogate is None:
            raise InputError("optimisation", "surrogate", None,
                             "surrogate mode needs fitted response surfaces")
        if isinstance(surrogate, SurrogateModel):
            missing = [v for v in space.variables if v not in surrogate.variables]
            if missing:
                raise InputError("optimisation", "variables", missing,
                                 "not variables of the surrogate; refit it or drop them")
        search = surrogate
    if not expressions:
        raise InputError("optimisation", "objectives", (), "give at least one objective")
    for text in expressions:
        parse_expression(text, source="objectives")
    # validates the weights before the run
    compromise_index(np.zeros((1, len(expressions))), weights)
    if mode == "surrogate":
        used = set(constraints.responses).union(
            *(parse_expression(text, source="objectives") for text in expressions))
        predicted = search(corner.points[None]).responses
        missing = [r for r in RESPONSES if r in used and r not in predicted]
        if missing:
            raise InputError("surrogate", "responses", missing,
                             "the constraints or objectives use these responses but the "
                             "surrogate does not predict them; fit it with them")
    return search


def _restarts(search: ResponseModel, space: DesignSpace, constraints: ConstraintSet,
              expressions: tuple[str, ...], g_names: tuple[str, ...], nsga2: NSGA2Settings,
              restarts: int, initial: FloatArray | None, fingerprint: dict[str, Any]
              ) -> tuple[list[NSGA2Run], list[RestartRecord]]:
    """``restarts`` independent NSGA-II runs (seeds ``nsga2.seed + r``), stopping after an
    interrupted one; generations counted over the restarts for ``on_generation``."""

    def evaluate(X: FloatArray) -> tuple[FloatArray, FloatArray]:
        return penalised(search(space.to_points(X)), constraints, expressions, None)

    runs: list[NSGA2Run] = []
    records: list[RestartRecord] = []
    for r in range(restarts):
        offset = r * nsga2.generations

        def progress(record: GenerationRecord, offset: int = offset) -> None:
            if nsga2.on_generation is not None:
                nsga2.on_generation(replace(record, generation=record.generation + offset))

        name = checkpoint_name(r)
        folder = nsga2.checkpoint_folder
        # a run interrupted in restart r left no checkpoint for the later restarts (an
        # untrusted pickle of an older hardpoint is refused here)
        resume_r = nsga2.resume and (r == 0 or (folder is not None and find_checkpoint(
            folder, name, trust=nsga2.trust_checkpoint) is not None))
        run = minimize_nsga2(
            evaluate, space.lower_mm, space.upper_mm, n_obj=len(expressions),
            n_constr=len(g_names),
            settings=replace(nsga2, seed=nsga2.seed + r, resume=resume_r,
                             on_generation=progress),
            fingerprint=fingerprint, initial_X=initial, checkpoint_name=name,
        )
        runs.append(run)
        records.append(RestartRecord(seed=nsga2.seed + r, generations=run.generations,
                                     n_eval=run.n_eval, n_optimum=len(run.X),
                                     n_feasible=int(run.feasible.sum()), history=run.history))
        if run.interrupted:
            break
    return runs, records

__all__ = [
    "DEFAULT_WEIGHTS", "OBJECTIVES", "PENALTY", "PUBLISHED_VARIABLES", "DesignSpace",
    "ExactModel", "ModelOutput", "OptimizationResult", "ResponseModel", "SurrogateError",
    "SurrogateModel", "compromise_index", "design_space", "model_fg", "model_g", "nondominated",
    "objectives", "optimize", "penalised", "resolve_variables", "violation",
]
