"""Stage ``optimize``: NSGA-II for small camber and toe change -> ``pareto.csv``,
``pareto.png``, ``chosen.toml``, ``summary.json``
(:class:`~hardpoint.optim.summary.OptimizationSummary`), ``camber.png``, ``toe.png``,
``history.png``, ``checkpoint.npz`` and, when computed here, ``selection.json`` /
``surfaces.json``. Every reported value is exact: in surrogate mode the Pareto designs are
re-simulated with the kinematics."""

from __future__ import annotations

import hashlib
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from hardpoint.analyses.maps import SteerGuards
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner, Materials
from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.errors import InputError
from hardpoint.executor import Executor
from hardpoint.io import write_beside
from hardpoint.io.corner_file import dump
from hardpoint.io.files import write_csv
from hardpoint.kinematics.sweep import Sweep, sweep
from hardpoint.names import RESPONSES
from hardpoint.optim.build_ready import build_ready, delivered_result, tolerances_of
from hardpoint.optim.build_ready_report import BuildReadySummary
from hardpoint.optim.nsga2 import (
    CHECKPOINT_NAME,
    GenerationRecord,
    NSGA2Settings,
    find_checkpoint,
)
from hardpoint.optim.optimize import (
    ExactModel,
    ModelOutput,
    OptimizationResult,
    ResponseModel,
    SurrogateModel,
    optimize,
    resolve_variables,
)
from hardpoint.optim.robust import RobustModel, describe_tolerances, write_robust_summary
from hardpoint.optim.summary import OptimizationSummary
from hardpoint.pipeline.options import ComplianceCheck, OptimizeOptions
from hardpoint.pipeline.sensitivity import (
    Log,
    doe_selection,
    failure_lines,
    quiet,
    selection_space,
)
from hardpoint.pipeline.thermal import ThermalModel, thermal_model_id, thermal_range_text
from hardpoint.plotting import save
from hardpoint.plotting.optimize import curve_figure, history_figure, pareto_figure
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import WearComparison, compare, wear_of_sweep

OPTIMIZE_FILES = ("pareto.csv", "pareto.png", "chosen.toml", "chosen.sub", "summary.json",
                  "camber.png", "toe.png", "history.png")
"""Files written into the output folder (and ``checkpoint.npz``)."""

BUILD_READY_FILES = ("nominal.toml", "nominal.sub", "build_ready.json")
"""Written beside them by the build-ready stage: the on-paper optimum and the judgement of
both designs (``chosen.toml`` is then the build-ready design)."""


@dataclass(frozen=True, eq=False)
class OptimizeRun:
    """Outcome of :func:`run_optimize`.

    Attributes
    ----------
    result : OptimizationResult
    summary : OptimizationSummary
        Written as ``summary.json``.
    chosen : Corner
        The delivered design, named ``<corner>-optimised`` (written as ``chosen.toml``):
        the build-ready design, or the on-paper optimum when the stage is off.
    nominal : Corner
        The on-paper optimum of the search (``nominal.toml`` when the stage ran).
    nominal_sweep : Sweep or None
        Its exact sweep, when the build-ready stage ran.
    build_ready : BuildReadySummary or None
        The build-ready stage (``build_ready.json``), None when it did not run.
    before, after : Sweep
        Exact sweeps of the baseline and of the chosen design.
    wear : WearComparison
        Wear work before and after (the baseline's tyre).
    space : DesignSpace
    files : tuple of Path
    """

    result: OptimizationResult
    summary: OptimizationSummary
    chosen: Corner
    before: Sweep
    after: Sweep
    wear: WearComparison
    space: DesignSpace
    files: tuple[Path, ...]
    nominal: Corner | None = None
    build_ready: BuildReadySummary | None = None
    nominal_sweep: Sweep | None = None


def optimization_space(corner: Corner, options: OptimizeOptions, out: Path,
                       log: Log = quiet) -> tuple[DesignSpace, str]:
    """The design space and a line saying where its variables came from."""
    if not options.selected:
        choice = options.variables
        text = choice.strip() if isinstance(choice, str) else ",".join(choice)
        return options.space.space(corner, resolve_variables(choice)), f"variables: {text}"
    if options.selection is not None or options.selection_file is not None:
        given = options.selection if options.selection is not None else options.selection_file
        assert given is not None
        return (selection_space(corner, given, options.space, "optimising", log,
                                options.selection_file),
                f"variables: the selection in {options.selection_file or 'memory'}")
    result, selection, evaluator = doe_selection(corner, options.space, options.threshold_pct,
                                                 options.seed, options.travel, out,
                                                 options.screen_by)
    for line in failure_lines(evaluator, result.n_evaluated, "DOE designs"):
        log(line)
    return (options.space.space(corner, selection.variables),
            f"variables: DOE selection run here ({result.n_evaluated} runs, share > "
            f"{options.threshold_pct:g} % for any of {', '.join(options.screen_by)}), saved "
            f"as {out / 'selection.json'}")


def surrogate_model(options: OptimizeOptions, space: DesignSpace, out: Path,
                    log: Log = quiet) -> tuple[SurrogateModel, str, str]:
    """The response surfaces of surrogate mode (``options.surrogate_file``, or fitted here
    and saved as ``out/surfaces.json``): the model, a line naming them and the checkpoint
    model id (a digest of their content, not of where the file lies)."""
    from hardpoint.doe.surrogate import ResponseSurfaces, fit_surfaces

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if options.surfaces is not None:  # handed over by the fit stage
            surfaces = options.surfaces
            source = str(options.surrogate_file or "the fit stage")
        elif options.surrogate_file is not None:
            surfaces = ResponseSurfaces.load(options.surrogate_file)
            source = str(options.surrogate_file)
        else:
            fit = fit_surfaces(space.variables, space.lower_mm, space.upper_mm,
                               KinematicEvaluator(space, options.travel.samples_mm()),
                               centre=space.baseline_mm, responses=RESPONSES,
                               seed=options.seed, meta={"corner": space.corner.name})
            surfaces = fit.surfaces
            surfaces.save(out / "surfaces.json")
            source = f"fitted here, saved as {out / 'surfaces.json'}"
    for w in caught:
        log(f"warning: {w.message}")
    missing = [r for r in RESPONSES if r not in surfaces.responses]
    if missing:
        raise InputError(source, "surfaces", missing, "the surrogate must predict every response")
    stats = surfaces.statistics()
    for r in RESPONSES:
        s = stats[r]
        log(f"  surface {r}: R² {s['r2']:.4f}, adjusted R² {s['adj_r2']:.4f}, "
            f"held-out RMSE {s['holdout_rmse']:.3g}")
    digest = hashlib.sha256(surfaces.to_json().encode()).hexdigest()[:16]
    return (SurrogateModel(tuple(surfaces.names), surfaces.predict),
            f"surrogate: {source} [{digest}]", f"surrogate [{digest}]")


@dataclass(frozen=True, eq=False)
class SteeredModel:
    """The exact model plus the guards at full lock
    (:func:`hardpoint.analyses.maps.steered_responses`) for every design of a batch; a design
    that cannot reach full lock fails with the position and the reason."""

    exact: ExactModel
    guards: SteerGuards

    def __call__(self, points: FloatArray) -> ModelOutput:
        from hardpoint.analyses.maps import steered_responses

        out = self.exact(points)
        extra, why = steered_responses(self.exact.corner, points, self.guards)
        ok = out.ok.copy()
        failure = list(out.failure)
        for i, reason in enumerate(why):
            if reason is not None and ok[i]:
                ok[i] = False
                failure[i] = reason
        return ModelOutput({**out.responses, **extra}, ok, tuple(failure))


@dataclass(frozen=True, eq=False)
class LoadWearModel:
    """A model plus the load-weighted wear ``W_load``
    (:func:`hardpoint.analyses.tyre_load.w_load_of_points`) of every design that assembles;
    a design whose ``W_load`` is not finite fails with that reason."""

    inner: ExactModel | SteeredModel
    corner: Corner
    travel_mm: FloatArray

    def __call__(self, points: FloatArray) -> ModelOutput:
        from hardpoint.analyses.tyre_load import w_load_of_points

        out = self.inner(points)
        w_load = np.full(out.ok.shape, np.nan)
        if out.ok.any():
            w_load[out.ok] = w_load_of_points(self.corner, points[out.ok],
                                              self.travel_mm).w_load_nmm
        ok = out.ok & np.isfinite(w_load)
        failure = tuple(f if ok[i] or not out.ok[i] else "W_load is not finite"
                        for i, f in enumerate(out.failure))
        return ModelOutput({**out.responses, "W_load": w_load}, ok, failure)


@dataclass(frozen=True, eq=False)
class ComplianceModel:
    """A model plus the compliance responses (:data:`hardpoint.names.COMPLIANCE_RESPONSES`)
    of every design that assembles: the static-load analysis of each design at its design
    position (about 0.1 s per design and load case); a design the analysis refuses (a
    mechanism under load, a load out of assembly) fails with that reason."""

    inner: ResponseModel
    corner: Corner
    check: ComplianceCheck
    names: tuple[str, ...]

    def __call__(self, points: FloatArray) -> ModelOutput:
        from hardpoint.analyses.compliance import Loads, compliance
        from hardpoint.errors import HardpointError

        out = self.inner(points)
        values = {n: np.full(out.ok.shape, np.nan) for n in self.names}
        failure = list(out.failure)
        cases = tuple(dict.fromkeys(
            "lateral_contact" if "lateral" in n else "braking_contact" for n in self.names))
        loads = Loads(lateral_n=self.check.lateral_n, longitudinal_n=self.check.braking_n)
        for i in np.flatnonzero(out.ok):
            design = self.corner.with_points(points[i])
            try:
                result = compliance(design, self.check.joints_for(design), 0.0, loads, cases)
            except HardpointError as exc:
                failure[i] = f"compliance: {exc}"
                continue
            for n in self.names:
                case = result.case("lateral_contact" if "lateral" in n else "braking_contact")
                values[n][i] = case.camber_per_load if "camber" in n else case.steer_per_load
        ok = out.ok & np.all(np.column_stack([np.isfinite(v) for v in values.values()]), axis=1)
        return ModelOutput({**out.responses, **values}, ok,
                           tuple(None if ok[i] else (failure[i] or "compliance failed")
                                 for i in range(ok.size)))


def _build_ready_stage(corner: Corner, options: OptimizeOptions, result: OptimizationResult,
                       travel: FloatArray, log: Log
                       ) -> tuple[BuildReadySummary | None, OptimizationResult]:
    """The build-ready stage when it runs (a feasible search, not robust, steered,
    load-weighted or thermal):
    its summary and the result delivering its design; else None and ``result``."""
    steered = options.steered_responses
    loaded = options.load_responses + options.compliance_responses
    if options.build_ready is not None and options.thermal:
        log("  build-ready: skipped (it judges built corners at the reference temperature "
            "only; thermal = true needs the constraints at both extremes): chosen.toml is the "
            "on-paper optimum")
    elif options.build_ready is not None and (steered or loaded):
        why = (f"{', '.join(steered)} need the full-lock evaluation" if steered else
               f"{', '.join(loaded)} need an evaluation beyond the stroke's")
        log(f"  build-ready: skipped (it judges built corners with the stroke's responses at "
            f"the design's steering only; {why}): chosen.toml is the on-paper optimum")
    elif options.build_ready is not None and options.robust is None and result.any_feasible:
        log(f"  build-ready: yield >= {100 * options.build_ready.min_yield:g} % of corners "
            f"built to {describe_tolerances(tolerances_of(corner))}, "
            f"{options.build_ready.alignment}, drawing grid "
            f"{options.build_ready.drawing_resolution_mm:g} mm")
        br = build_ready(result, options.build_ready, tolerances=tolerances_of(corner),
                         travel_mm=travel)
        return BuildReadySummary.of(br), delivered_result(result, br)
    elif options.build_ready is not None and options.robust is None:
        log("  build-ready: skipped (no feasible design to start from)")
    return None, result


def _draw(folder: Path, name: str, result: OptimizationResult,
          br_summary: BuildReadySummary | None, before: Sweep, after: Sweep,
          nominal_sweep: Sweep | None) -> None:
    """``pareto.png``, ``camber.png``, ``toe.png`` and ``history.png`` into ``folder``
    (with the on-paper optimum beside the build-ready design when that stage ran)."""
    delivered_F = None
    if br_summary is not None and len(result.objectives) == 2:
        d = br_summary.designs["delivered"].objectives
        delivered_F = (d[result.objectives[0]], d[result.objectives[1]])
    save(pareto_figure(result, delivered_F), folder / "pareto.png")
    curves, labels = [before, after], [f"baseline {name}", "chosen"]
    if nominal_sweep is not None:
        curves = [before, after, nominal_sweep]
        labels = [f"baseline {name}", "build-ready (chosen.toml)",
                  "on paper (nominal.toml)"]
    save(curve_figure(curves, labels, "camber_deg"), folder / "camber.png")
    save(curve_figure(curves, labels, "toe_deg"), folder / "toe.png")
    save(history_figure(result), folder / "history.png")


ExactModels = (ExactModel | SteeredModel | LoadWearModel | ComplianceModel | RobustModel
               | ThermalModel)
"""The models an exact-mode search evaluates its populations with."""


def _exact_model(corner: Corner, options: OptimizeOptions, travel: FloatArray, log: Log,
                 executor: Executor | None, model_id: str) -> tuple[ExactModels, str]:
    """The exact model of the search: the fused kernel, wrapped for the guards at full
    lock, the load-weighted wear, the compliance responses, the extreme temperatures or the
    tolerance samples its options need; and the model's id for the checkpoint."""
    plain = ExactModel(corner, travel)
    stroke: ExactModel | SteeredModel = (
        plain if options.steered is None else SteeredModel(plain, options.steered))
    loads: ExactModel | SteeredModel | LoadWearModel | ComplianceModel = (
        LoadWearModel(stroke, corner, travel) if options.load_responses else stroke)
    if options.compliance_responses:
        assert options.compliance is not None  # OptimizeOptions refuses it otherwise
        loads = ComplianceModel(loads, corner, options.compliance, options.compliance_responses)
        log(f"  compliance: {', '.join(options.compliance_responses)} by the static-load "
            "analysis of every design (about 0.1 s per design and load case)")
    exact: ExactModels = loads
    if options.thermal:
        materials = corner.materials or Materials()
        exact = ThermalModel(loads, options.constraints, materials)
        model_id = thermal_model_id(materials)
        log(f"  thermal: the constraints also at {thermal_range_text(materials)} (aligned at "
            f"the reference, not re-aligned)")
    if options.robust is not None:
        exact = RobustModel(corner, options.constraints, tuple(options.objectives),
                            options.robust, travel_mm=travel, executor=executor)
        model_id = exact.model_id()
        log(f"  robust: {options.robust.describe()}")
        if options.feasibility_starts:
            log("  robust: no feasibility stage (its one constraint, the yield quantile, is "
                "piecewise constant in the hardpoints: SLSQP's finite differences have "
                "nothing to follow)")
    return exact, model_id


def run_optimize(corner: Corner, options: OptimizeOptions, out: str | Path, *,
                 log: Log = quiet,
                 on_generation: Callable[[GenerationRecord], None] | None = None,
                 executor: Executor | None = None,
                 ) -> OptimizeRun:
    """Optimise ``corner``'s hardpoints with NSGA-II, pick the compromise design,
    re-simulate it exactly and compare it with the baseline; writes
    :data:`OPTIMIZE_FILES` and the checkpoint into ``out``.

    ``log`` receives the lines describing the run before it starts; ``on_generation``
    is called after every generation (a progress bar).
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    space, variables_note = optimization_space(corner, options, folder, log)
    notes: list[str] = []
    surrogate, surrogate_note, model_id = None, None, ""
    if options.mode == "surrogate":
        surrogate, surrogate_note, model_id = surrogate_model(options, space, folder,
                                                              notes.append)
    log(f"{corner.name}: NSGA-II, {options.mode} mode, {space.n_variables} variables, "
        f"population {options.population}, {options.generations} generations, "
        f"seed {options.seed}")
    log(f"  {variables_note}")
    log(f"  {', '.join(space.variables)}")
    for line in notes:
        log(line)
    if options.resume:
        source = find_checkpoint(folder, trust=options.trust_checkpoint)
        log(f"  resuming from {source or folder / CHECKPOINT_NAME}")
    travel = options.travel.samples_mm()
    exact, model_id = _exact_model(corner, options, travel, log, executor, model_id)
    result = optimize(
        corner, space, constraints=options.constraints, weights=options.weights,
        exact_model=exact, mode=options.mode, objective_expressions=options.objectives,
        surrogate=surrogate, travel_mm=travel,
        nsga2=NSGA2Settings(population=options.population, generations=options.generations,
                            seed=options.seed, checkpoint_folder=folder,
                            checkpoint_every=options.checkpoint_every, resume=options.resume,
                            trust_checkpoint=options.trust_checkpoint,
                            on_generation=on_generation),
        model_id=model_id, restarts=options.restarts,
        feasibility_starts=0 if options.robust is not None else options.feasibility_starts,
        tolerance=options.tolerance, decision=options.decision,
        # a screened set may be widened when it cannot meet the constraints; a user's
        # own list of variables is kept as given
        extend_variables=options.selected)

    nominal = result.chosen_corner.with_points(result.chosen_corner.points,
                                               name=f"{corner.name}-nominal")
    nominal = nominal.with_baseline(corner)
    br_summary, delivered = _build_ready_stage(corner, options, result, travel, log)
    chosen = delivered.chosen_corner
    chosen = chosen.with_points(chosen.points, name=f"{corner.name}-optimised")
    chosen = chosen.with_baseline(corner)
    before, after = sweep(corner, travel), sweep(chosen, travel)
    tyre = TyreModel.from_corner(corner)
    wear = compare(wear_of_sweep(before, tyre, name=corner.name),
                   wear_of_sweep(after, tyre, name=chosen.name))
    summary = OptimizationSummary.of(delivered, before, after, wear, tyre.assumptions,
                                     variables_note, surrogate_note)
    # the Pareto set is the search's (pareto.csv), not counting the delivered design
    summary = replace(summary, pareto_designs=len(result.X),
                      pareto_feasible=int(result.feasible.sum()))
    # the shortest exact text of each float
    write_csv(folder / "pareto.csv", result.to_frame(), float_format=None)
    dump(chosen, folder / "chosen.toml")
    write_beside(folder / "chosen.toml", ".sub")  # the same design as an ADAMS/Car subsystem
    summary.save(folder / "summary.json")
    nominal_sweep = None if br_summary is None else sweep(nominal, travel)
    _draw(folder, corner.name, result, br_summary, before, after, nominal_sweep)
    extra: tuple[str, ...] = ()
    if isinstance(exact, RobustModel):
        write_robust_summary(exact, result, folder)
        extra = ("robust.json",)
    if br_summary is not None:
        dump(nominal, folder / "nominal.toml")
        write_beside(folder / "nominal.toml", ".sub")
        br_summary.save(folder / "build_ready.json")
        extra = (*extra, *BUILD_READY_FILES)
    else:
        for name in BUILD_READY_FILES:  # a rerun without the stage: no stale judgement
            (folder / name).unlink(missing_ok=True)
    files = tuple(folder / n for n in (*OPTIMIZE_FILES, CHECKPOINT_NAME, *extra))
    return OptimizeRun(result, summary, chosen, before, after, wear, space, files,
                       nominal=nominal, build_ready=br_summary, nominal_sweep=nominal_sweep)
