"""``run_study``: the whole method from one :class:`~hardpoint.io.study_file.StudySettings`.

Stages, each written into its own folder of ``out`` by the same stage function as the
single command (so every artefact of those commands is there):

1. ``sweep/``        baseline kinematics through the stroke (:func:`run_sweep`)
2. ``wear/``         baseline tyre wear work (:func:`run_wear`)
3. ``sensitivity/``  ranking and selection of the design variables (:func:`run_sensitivity`)
4. ``fit/``          second-order response surfaces on the selection (:func:`run_fit`)
5. ``optimize/``     NSGA-II, exact mode, and/or ``optimize_surrogate/`` in surrogate mode
   on the fitted surfaces (:func:`run_optimize`); both pick the compromise and re-simulate
   it exactly. With ``[optimization] robust``, also ``optimize_robust/`` (the same search
   with every design judged over common tolerance samples) and ``robust/``: the baseline,
   the nominal and the robust optimum judged as built over the same fresh samples
   (:func:`run_robust_comparison`, ``comparison.json``)
6. ``compare/``      before/after wear work of the chosen design (:func:`run_compare`)
7. ``drive/``        duty-weighted wear of the baseline and the chosen design over the same
   generated terrain, ``drive_wear.json`` (:func:`run_drive_wear`; the study file's
   ``[drive]`` section, skipped with ``enabled = false``)
8. ``analyses/``     standard analyses (roll, steering, anti-geometry, rates, maps) of the
   baseline and the chosen design, ``summary.json``, CSVs and figures
   (:func:`run_analyses`; the study file's ``[analyses]``, skipped with ``enabled = false``)
9. ``report.html``   one self-contained page, plus ``report/*.png``, built from the stages'
   runs in memory (:class:`~hardpoint.report.study_report.StudyOutcome`); ``study.json``
   records the settings and the stage times and ``baseline.toml`` the corner, so that
   ``hardpoint report DIR`` renders the same page from the folder.

The stages hand their outcomes forward in memory: the fit and the optimisations take the
sensitivity's :class:`~hardpoint.doe.sensitivity.Selection` and the fit's surfaces, the
comparison, the drive, the robust comparison and the analyses take the chosen design, and
the comparison reuses the wear work the optimisation computed. The paths are
:class:`~hardpoint.io.study_folder.StudyFolder`'s.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hardpoint import defaults as d
from hardpoint.analyses.compliance import Loads
from hardpoint.analyses.maps import SteerGuards
from hardpoint.corner import Corner
from hardpoint.errors import HardpointError
from hardpoint.executor import Executor
from hardpoint.expressions import parse_expression
from hardpoint.io.corner_file import dump
from hardpoint.io.joints_file import study_joints
from hardpoint.io.study_file import (
    ROBUST_STAGE,
    ConstraintSetting,
    StudySettings,
    foreign_windows,
    foreign_windows_note,
)
from hardpoint.io.study_folder import StudyFolder, StudyRecord
from hardpoint.io.study_keys import study_keys
from hardpoint.optim.build_ready import BuildReadySettings
from hardpoint.optim.constraints import (
    DEFAULT_CONSTRAINTS,
    ConstraintSet,
    Slack,
    baseline_values,
    configured,
    used_responses,
)
from hardpoint.optim.nsga2 import GenerationRecord, find_checkpoint
from hardpoint.optim.robust import RobustSettings
from hardpoint.optim.robust_report import BASELINE, NOMINAL_OPTIMUM, ROBUST_OPTIMUM
from hardpoint.pipeline.analyses import AnalysesRun, run_analyses
from hardpoint.pipeline.compliance import ComplianceRun, run_compliance
from hardpoint.pipeline.drive import DriveWearRun, run_drive_wear
from hardpoint.pipeline.envelope import EnvelopeRun, run_envelope
from hardpoint.pipeline.fit import FitRun, run_fit
from hardpoint.pipeline.optimize import OptimizeRun, run_optimize
from hardpoint.pipeline.options import (
    AnalysesOptions,
    ComplianceCheck,
    ComplianceOptions,
    DriveWearOptions,
    EnvelopeOptions,
    FitOptions,
    OptimizeOptions,
    RobustCompareOptions,
    SensitivityOptions,
    SpaceOptions,
    SweepOptions,
    ThermalOptions,
    Travel,
    WearOptions,
)
from hardpoint.pipeline.robust import RobustCompareRun, run_robust_comparison
from hardpoint.pipeline.sensitivity import Log, SensitivityRun, quiet, run_sensitivity
from hardpoint.pipeline.sweep import SweepRun, run_sweep
from hardpoint.pipeline.thermal import ThermalDesignsRun, run_thermal_designs
from hardpoint.pipeline.wear import run_compare, run_wear
from hardpoint.plotting.background import FigurePool
from hardpoint.report.study_report import LaterStages, OptimizationOutcome, StudyOutcome
from hardpoint.tyre.wear import WearComparison

StageOptions = (SweepOptions | WearOptions | SensitivityOptions | FitOptions | OptimizeOptions
                | RobustCompareOptions | DriveWearOptions | AnalysesOptions | EnvelopeOptions
                | ThermalOptions | ComplianceOptions)


@dataclass(frozen=True)
class Stage:
    """One stage of a study: its folder name in the study folder, title and options."""

    folder: str
    title: str
    options: StageOptions


@dataclass(frozen=True, eq=False)
class StudyRun:
    """Outcome of :func:`run_study`.

    Attributes
    ----------
    settings : StudySettings
    runs : dict of str to stage outcome
        By stage folder: ``SweepRun``, ``WearRun``, ``SensitivityRun``, ``FitRun``,
        ``OptimizeRun`` (``optimize``, ``optimize_surrogate``), ``WearRun`` (``compare``),
        ``DriveWearRun`` (``drive``, when the study's ``[drive]`` is enabled),
        ``AnalysesRun`` (``analyses``, when its ``[analyses]`` is enabled).
    times : tuple of (str, float)
        Wall time of each stage and of the report, s.
    elapsed_s : float
    report : Path
        ``out/report.html``.
    outcome : StudyOutcome or None
        What the report was built from (the runs, in memory).
    figures : int
        PNG figures drawn by the background processes (0 when ``figure_workers=0``).
    figure_cpu_s : float
        CPU time those processes spent drawing them, s.
    """

    settings: StudySettings
    runs: dict[str, Any]
    times: tuple[tuple[str, float], ...]
    elapsed_s: float
    report: Path = field(default_factory=Path)
    figures: int = 0
    figure_cpu_s: float = 0.0
    outcome: StudyOutcome | None = None


BUILD_READY_ROW = "build-ready (in the above)"
"""The stage-time row of the build-ready stage, part of the optimisation stage above it."""


def study_constraints(settings: StudySettings) -> ConstraintSet:
    """The study's constraints over the optimiser's defaults (removed, re-bounded, added);
    the windows of a relative profile placed around the baseline's own values."""
    wanted = {c.name for c in settings.constraints}
    baseline: dict[str, float] = {}
    if any(c.relative for c in settings.constraints):
        baseline = baseline_values(settings.corner(), settings.travel_mm())

    def bound(c: ConstraintSetting, value: float | None) -> float | None:
        if value is None or not c.relative:
            return value
        terms = parse_expression(c.expression, source=settings.source)
        return round(sum(k * baseline[n] for n, k in terms.items()) + value, 12)

    bounds = [(c.expression.replace(" ", ""), bound(c, c.lower), bound(c, c.upper))
              for c in settings.constraints]
    return configured(DEFAULT_CONSTRAINTS, bounds=bounds, source=settings.source,
                      remove=[n for n in DEFAULT_CONSTRAINTS.names if n not in wanted])


_OPTIMIZE_STAGES: tuple[tuple[d.OptimizationMode, str], ...] = (
    ("exact", "optimize"), ("surrogate", "optimize_surrogate"))
"""The optimisation stages of a study: (mode, folder)."""


@study_keys  # a refusal names the study file and its key
def study_stages(settings: StudySettings, out: str | Path, *, resume: bool = False,
                 trust_checkpoint: bool = False) -> tuple[Stage, ...]:
    """The stages of the study ``settings`` writing into ``out``, with their options.

    With ``resume``, an optimisation whose folder holds a checkpoint continues from it; a
    pickle checkpoint of an older hardpoint is read only with ``trust_checkpoint``.

    Raises
    ------
    InputError
        With ``resume``, for a pickle checkpoint without ``trust_checkpoint``.
    """
    folder = StudyFolder(Path(out))
    s = settings
    travel = Travel(s.travel_min_mm, s.travel_max_mm, s.travel_points)
    space = SpaceOptions(s.half_range_mm, dict(s.half_range_override_mm), source=s.source,
                         key="variables.half_range_mm")
    selection = folder.selection_file  # names it: the selection itself is handed over
    wear = WearOptions(travel=travel, camber_mode=s.camber_mode)
    stages = [
        Stage("sweep", "baseline sweep", SweepOptions(travel=travel)),
        Stage("wear", "baseline wear work", wear),
        Stage("sensitivity", "sensitivity and selection", SensitivityOptions(
            method=s.sensitivity_method, space=space, seed=s.sensitivity_seed,
            threshold_pct=s.threshold_pct, travel=travel,
            by=s.screen_by or used_responses(s.objectives, study_constraints(s)))),
        Stage("fit", "response surfaces", FitOptions(
            selection_file=selection, space=space, squares=s.pure_quadratic,
            samples_per_term=s.samples_per_term, holdout=s.holdout, seed=s.surrogate_seed,
            travel=travel)),
    ]

    def optimisation(mode: d.OptimizationMode, name: str, robust: RobustSettings | None = None
                     ) -> OptimizeOptions:
        return OptimizeOptions(
            mode=mode, variables=s.variables,
            selection_file=selection if s.variables == "selected" else None,
            space=space, threshold_pct=s.threshold_pct,
            surrogate_file=folder.surfaces_file if mode == "surrogate" else None,
            constraints=study_constraints(s), objectives=s.objectives,
            weights=s.weights, population=s.population, generations=s.generations,
            seed=s.seed, checkpoint_every=s.checkpoint_every,
            resume=resume and find_checkpoint(folder.stage(name),
                                              trust=trust_checkpoint) is not None,
            trust_checkpoint=trust_checkpoint, travel=travel,
            restarts=s.restarts, feasibility_starts=s.feasibility_starts,
            tolerance=Slack(deg=s.tolerance_deg, mm=s.tolerance_mm),
            steered=None if s.steered_rack_mm is None else SteerGuards(
                s.steered_rack_mm, s.steered_travel_mm),
            robust=robust, decision=s.decision,
            compliance=ComplianceCheck(study_joints(s), s.compliance_lateral_n,
                                       s.compliance_braking_n),
            build_ready=BuildReadySettings(
                min_yield=s.min_yield, drawing_resolution_mm=s.drawing_resolution_mm,
                alignment="built" if s.alignment == "built" else "aligned", seed=s.seed)
            if s.build_ready and robust is None else None)

    for mode, name in _OPTIMIZE_STAGES:
        if s.optimization_mode in (mode, "both"):
            stages.append(Stage(name, f"NSGA-II, {mode} mode", optimisation(mode, name)))
    if s.robust is not None:
        robust = RobustSettings(**s.robust.as_kwargs(), seed=s.seed)
        stages.append(Stage(ROBUST_STAGE, "NSGA-II, robust (exact mode)",
                            optimisation("exact", ROBUST_STAGE, robust)))
        stages.append(Stage("robust", "nominal vs robust, as built",
                            RobustCompareOptions(robust, study_constraints(s), s.objectives,
                                                 travel, s.robust.check_samples)))
    stages.append(Stage("compare", "before/after wear work", wear))
    if s.drive.enabled:
        stages.append(Stage("drive", "duty-weighted wear",
                            DriveWearOptions(drive=s.drive, travel=travel,
                                             camber_mode=s.camber_mode)))
    if s.analyses_enabled:
        stages.append(Stage("analyses", "standard analyses", AnalysesOptions(axle="front")))
    if s.envelope_enabled:
        stages.append(Stage(StudyFolder.ENVELOPE, "spring sizing and W_load",
                            EnvelopeOptions(travel)))
    if s.thermal_enabled:
        stages.append(Stage(StudyFolder.THERMAL, "thermal alignment",
                            ThermalOptions(travel, study_constraints(s))))
    if s.compliance_enabled:
        stages.append(Stage(StudyFolder.COMPLIANCE, "compliance (K&C)",
                            ComplianceOptions(s.compliance_lateral_n, s.compliance_braking_n)))
    return tuple(stages)


def _with_inputs(options: StageOptions, runs: dict[str, Any]) -> StageOptions:
    """``options`` with what the earlier stages handed over: the selection of the
    sensitivity stage and the surfaces of the fit."""
    sens = runs.get(StudyFolder.SENSITIVITY)
    selection = sens.selection if isinstance(sens, SensitivityRun) else None
    if isinstance(options, FitOptions) and selection is not None:
        return dataclasses.replace(options, selection=selection)
    if isinstance(options, OptimizeOptions):
        fit = runs.get(StudyFolder.FIT)
        return dataclasses.replace(
            options,
            selection=selection if options.selection_file is not None else None,
            surfaces=fit.fit.surfaces if options.mode == "surrogate"
            and isinstance(fit, FitRun) else None)
    return options


def _known_wear(stage: Stage, chosen: OptimizeRun) -> WearComparison | None:
    """The optimisation's before/after wear work, when it is the comparison's: the same
    camber mode (the optimisation's is the default) over the same travel."""
    o = stage.options
    assert isinstance(o, WearOptions)
    same = o.camber_mode == d.CAMBER_MODE and np.array_equal(chosen.before.travel_mm,
                                                              o.travel.samples_mm())
    return chosen.wear if same else None


def _run_stage(stage: Stage, settings: StudySettings, corner: Corner, folder: StudyFolder,
               runs: dict[str, Any], log: Log, executor: Executor | None,
               on_generation: Callable[[GenerationRecord], None] | None = None) -> Any:
    where = folder.stage(stage.folder)
    o = _with_inputs(stage.options, runs)
    optimised = runs.get(settings.chosen_stage)
    if stage.folder == StudyFolder.COMPARE:
        assert isinstance(o, WearOptions) and isinstance(optimised, OptimizeRun)
        return run_compare(corner, optimised.chosen, o, where, _known_wear(stage, optimised))
    if isinstance(o, DriveWearOptions):
        assert isinstance(optimised, OptimizeRun)
        return run_drive_wear(corner, optimised.chosen, o, where, executor=executor)
    if isinstance(o, RobustCompareOptions):
        robust = runs[ROBUST_STAGE]
        assert isinstance(optimised, OptimizeRun) and isinstance(robust, OptimizeRun)
        designs = {BASELINE: corner, NOMINAL_OPTIMUM: optimised.chosen,
                   ROBUST_OPTIMUM: robust.chosen}
        return run_robust_comparison(corner, designs, o, where, executor=executor)
    if isinstance(o, AnalysesOptions):
        assert isinstance(optimised, OptimizeRun)
        return run_analyses(corner, optimised.chosen, o, where)
    if isinstance(o, EnvelopeOptions | ThermalOptions | ComplianceOptions):
        assert isinstance(optimised, OptimizeRun)
        try:
            return _judge_designs(o, settings, corner, optimised.chosen, where)
        except HardpointError as exc:  # a judgement the corner does not allow: say so
            log(f"  {stage.title}: not run: {exc}")
            return StageSkipped(stage.title, str(exc))
    if isinstance(o, SweepOptions):
        return run_sweep(corner, o, where)
    if isinstance(o, WearOptions):
        return run_wear(corner, o, where)
    if isinstance(o, SensitivityOptions):
        return run_sensitivity(corner, o, where, executor=executor)
    if isinstance(o, FitOptions):
        return run_fit(corner, o, where, log=log, executor=executor)
    return run_optimize(corner, o, where, log=log, executor=executor,
                        on_generation=on_generation)


@dataclass(frozen=True)
class StageSkipped:
    """A judging stage (envelope, thermal, compliance) the corner does not allow, and why;
    the study goes on and the report names it."""

    title: str
    reason: str


def _judge_designs(o: EnvelopeOptions | ThermalOptions | ComplianceOptions,
                   settings: StudySettings, corner: Corner, chosen: Corner, where: Path
                   ) -> EnvelopeRun | ThermalDesignsRun | ComplianceRun:
    """The stages that judge the baseline and the chosen design side by side."""
    labels = StudyFolder.DESIGNS
    if isinstance(o, EnvelopeOptions):
        return run_envelope(corner, chosen, o.travel.samples_mm(), where)
    if isinstance(o, ThermalOptions):
        return run_thermal_designs(dict(zip(labels, (corner, chosen), strict=True)),
                                   o.constraints, where, o.travel.samples_mm())
    return run_compliance(list(zip(labels, (corner, chosen), strict=True)),
                          study_joints(settings), where,
                          loads=Loads(lateral_n=o.lateral_n, longitudinal_n=o.braking_n))


def run_study(settings: StudySettings, out: str | Path, *, resume: bool = False,
              trust_checkpoint: bool = False, log: Log = quiet,
              on_stage: Callable[[int, int, Stage], None] | None = None,
              on_done: Callable[[int, int, Stage, Any, float], None] | None = None,
              executor: Executor | None = None,
              figure_workers: int = 0,
              on_generation: Callable[[GenerationRecord], None] | None = None) -> StudyRun:
    """Run every stage of the study into ``out`` and write ``out/report.html``.

    Parameters
    ----------
    settings : StudySettings
    out : path
        The study folder.
    resume : bool
        Continue the NSGA-II runs from their checkpoints (the other stages rerun).
    trust_checkpoint : bool
        With ``resume``, read the pickle checkpoints of an older hardpoint (refused
        otherwise: unpickling runs code); the next checkpoints are written as ``.npz``.
    log : callable
        Receives the lines the stages report while running.
    on_stage, on_done : callable, optional
        Called before each stage with ``(k, n, stage)`` and after it with
        ``(k, n, stage, outcome, seconds)`` (``n`` counts the report as the last stage).
    executor : Executor, optional
        Where the batches run: the sensitivity runs, the response-surface samples, the
        robust search's populations and the comparison, the drive's seeds (default: here;
        the numbers are the same on any executor).
    on_generation : callable, optional
        Called after every NSGA-II generation of the optimisation stages (a progress line),
        with generations counted over the restarts of one stage.
    figure_workers : int
        Processes that draw and write the PNG figures while the stages compute
        (:class:`~hardpoint.plotting.background.FigurePool`; the same files); 0 (the
        default here) draws each figure where it is saved. ``hardpoint study`` uses
        :data:`hardpoint.defaults.FIGURE_WORKERS`. The workers are started with the
        ``forkserver`` method on Linux (``spawn`` elsewhere), so a script that asks for
        them must guard its top-level code with ``if __name__ == "__main__":``. The report
        stage waits for the last figure.

    Raises
    ------
    HardpointError
        Naming the stage that failed.
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    stages = study_stages(settings, folder, resume=resume, trust_checkpoint=trust_checkpoint)
    kept = foreign_windows(settings)
    if kept:
        log(foreign_windows_note(kept))
    if figure_workers == 0:
        return _run_stages(settings, folder, stages, log, on_stage, on_done, executor,
                           on_generation)
    with FigurePool(figure_workers) as pool:
        run = _run_stages(settings, folder, stages, log, on_stage, on_done, executor,
                          on_generation)
    return dataclasses.replace(run, figures=pool.figures, figure_cpu_s=pool.worker_cpu_s)


def study_outcome(record: StudyRecord, folder: StudyFolder, runs: dict[str, Any]
                  ) -> StudyOutcome:
    """What the report is built from, taken from the stages' ``runs`` (by stage folder) as
    they are in memory."""
    sweep_run, sens, fit = (runs[StudyFolder.SWEEP], runs[StudyFolder.SENSITIVITY],
                            runs[StudyFolder.FIT])
    assert isinstance(sweep_run, SweepRun) and isinstance(sens, SensitivityRun)
    assert isinstance(fit, FitRun)
    optimizations = {}
    for stage in StudyFolder.OPTIMISATIONS:
        run = runs.get(stage)
        if isinstance(run, OptimizeRun):
            optimizations[stage] = OptimizationOutcome(
                run.summary, run.chosen, run.after, run.result.to_frame(), run.build_ready,
                run.nominal if run.build_ready is not None else None, run.nominal_sweep)
    drive, analyses, robust = (runs.get(StudyFolder.DRIVE), runs.get(StudyFolder.ANALYSES),
                               runs.get(StudyFolder.ROBUST))
    env, thermal, comp = (runs.get(StudyFolder.ENVELOPE), runs.get(StudyFolder.THERMAL),
                          runs.get(StudyFolder.COMPLIANCE))
    labels = StudyFolder.DESIGNS
    extras = LaterStages(
        dict(env.result.rates_reports) if isinstance(env, EnvelopeRun) else None,
        env.result.wear if isinstance(env, EnvelopeRun) else None,
        (thermal.result(labels[0]), thermal.result(labels[1]))
        if isinstance(thermal, ThermalDesignsRun) else None,
        (comp.result(labels[0]), comp.result(labels[1])) if isinstance(comp, ComplianceRun)
        else None, dict(record.skipped))
    return StudyOutcome(
        record, folder, sweep_run.corner, sweep_run.sweep, optimizations, sens.selection,
        sens.result.table(sens.selection.variables), fit.report,
        drive.report if isinstance(drive, DriveWearRun) else None,
        analyses.summary if isinstance(analyses, AnalysesRun) else None,
        robust.comparison if isinstance(robust, RobustCompareRun) else None, extras)


def _run_stages(settings: StudySettings, folder: Path, stages: Sequence[Stage], log: Log,
                on_stage: Callable[[int, int, Stage], None] | None,
                on_done: Callable[[int, int, Stage, Any, float], None] | None,
                executor: Executor | None,
                on_generation: Callable[[GenerationRecord], None] | None = None) -> StudyRun:
    from hardpoint.report.study_report import write_report

    where = StudyFolder(folder)
    n = len(stages) + 1
    started = time.perf_counter()
    times: list[tuple[str, float]] = []
    runs: dict[str, Any] = {}
    corner = settings.corner()  # read once: every stage studies the same corner
    for k, stage in enumerate(stages, start=1):
        if on_stage is not None:
            on_stage(k, n, stage)
        t0 = time.perf_counter()
        try:
            runs[stage.folder] = _run_stage(stage, settings, corner, where, runs, log,
                                            executor, on_generation)
        except HardpointError as exc:
            raise HardpointError(f"stage {k}/{n} ({stage.title}): {exc}") from exc
        seconds = time.perf_counter() - t0
        times.append((stage.title, seconds))
        br = getattr(runs[stage.folder], "build_ready", None)
        if br is not None:  # its share of the stage, on a row of its own
            times.append((BUILD_READY_ROW, float(br.elapsed_s)))
        if on_done is not None:
            on_done(k, n, stage, runs[stage.folder], seconds)
        result = getattr(runs[stage.folder], "result", None)
        if result is not None and getattr(result, "interrupted", False):
            # no later stage and no report from a partial stage: stop the study here
            raise KeyboardInterrupt(f"stage {k}/{n} ({stage.title}) stopped after "
                                    f"{result.generations} generations; its checkpoint is kept")
    report_stage = Stage("report", "report", SweepOptions())
    if on_stage is not None:
        on_stage(n, n, report_stage)
    t0 = time.perf_counter()
    record = StudyRecord(settings, settings.defaulted(), tuple(times),
                         time.perf_counter() - started, time.strftime("%Y-%m-%d %H:%M:%S %Z"),
                         tuple((r.title, r.reason) for r in runs.values()
                               if isinstance(r, StageSkipped)))
    outcome = study_outcome(record, where, runs)
    # for `hardpoint report DIR`: the settings and the corner as this study ran them
    record.save(where.record_file)
    dump(outcome.baseline, where.baseline_file)
    path = write_report(outcome)
    times.append(("report", time.perf_counter() - t0))
    if on_done is not None:
        on_done(n, n, report_stage, path, times[-1][1])
    return StudyRun(settings, runs, tuple(times), time.perf_counter() - started, path,
                    outcome=outcome)
