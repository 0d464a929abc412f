"""Stage ``fit``: second-order response surfaces over the selected variables ->
``coefficients.csv``, ``fit_statistics.json`` (:class:`~hardpoint.doe.fit_report.FitReport`),
``surfaces.json`` and ``pred_vs_actual_<response>.png``."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

from hardpoint.corner import Corner
from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.doe.fit_report import FitReport
from hardpoint.doe.surrogate import PoorFitWarning, SurfaceFit, fit_surfaces, n_terms
from hardpoint.executor import Executor
from hardpoint.io.files import write_csv
from hardpoint.pipeline.options import FitOptions
from hardpoint.pipeline.sensitivity import (
    Log,
    doe_selection,
    failure_lines,
    quiet,
    selection_space,
)
from hardpoint.plotting import draw_and_save
from hardpoint.plotting.surrogate import predicted_vs_actual


@dataclass(frozen=True, eq=False)
class FitRun:
    """Outcome of :func:`run_fit`.

    Attributes
    ----------
    space : DesignSpace
        The variables fitted over and their bounds.
    fit : SurfaceFit
        The surfaces and the samples they were fitted on.
    report : FitReport
        Written as ``fit_statistics.json``.
    warnings : tuple of str
        Poor-fit warnings (R² below the limit).
    failures : tuple of str
        Lines about samples that cannot assemble.
    files : tuple of Path
    """

    space: DesignSpace
    fit: SurfaceFit
    report: FitReport
    warnings: tuple[str, ...]
    failures: tuple[str, ...]
    files: tuple[Path, ...]


def fit_space(corner: Corner, options: FitOptions, out: Path, log: Log = quiet
              ) -> DesignSpace:
    """The design space of the fit: the selection's (in memory, or its file), or a DOE
    selection run here."""
    if options.selection is not None:
        return selection_space(corner, options.selection, options.space, "fitting", log,
                               options.selection_file)
    if options.selection_file is not None:
        return selection_space(corner, options.selection_file, options.space, "fitting", log)
    result, selection, evaluator = doe_selection(corner, options.space, options.threshold_pct,
                                                 options.seed, options.travel, out)
    log(f"{corner.name}: DOE sensitivity, {result.n_evaluated} runs "
        f"({result.n_failed} failed)")
    for line in failure_lines(evaluator, result.n_evaluated, "designs"):
        log(line)
    return selection.design_space(corner, options.space.half_range_mm)


def run_fit(corner: Corner, options: FitOptions, out: str | Path, *, log: Log = quiet,
            executor: Executor | None = None) -> FitRun:
    """Fit a surface to every response over the selected variables of ``corner``; writes
    the coefficients, statistics, surfaces and predicted-vs-actual plots into ``out``. The
    training and held-out samples are evaluated on ``executor`` (default here)."""
    folder = Path(out)
    space = fit_space(corner, options, folder, log)
    travel = options.travel.samples_mm()
    evaluator = KinematicEvaluator(space, travel, executor=executor)
    log(f"fitting {n_terms(space.n_variables, options.squares)} terms over "
        f"{space.n_variables} variables: {', '.join(space.variables)}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PoorFitWarning)
        fit = fit_surfaces(space.variables, space.lower_mm, space.upper_mm, evaluator,
                           centre=space.baseline_mm, squares=options.squares,
                           samples_per_term=options.samples_per_term, n_test=options.holdout,
                           seed=options.seed,
                           meta={"corner": corner.name, "variables": list(space.variables),
                                 "dv": list(space.dv_numbers),
                                 "baseline_mm": space.baseline_mm.tolist(),
                                 "half_range_mm": space.half_range_mm.tolist(),
                                 "travel_mm": [float(travel[0]), float(travel[-1]),
                                               int(travel.size)],
                                 "coding": "u = (x - baseline_mm) / half_range_mm"})
    poor = []
    for w in caught:
        if issubclass(w.category, PoorFitWarning):
            poor.append(str(w.message))
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    surfaces = fit.surfaces
    failures = failure_lines(evaluator, fit.X_train.shape[0] + fit.X_test.shape[0], "samples")
    report = FitReport.of(surfaces)
    folder.mkdir(parents=True, exist_ok=True)
    write_csv(folder / "coefficients.csv", surfaces.coefficient_table())
    report.save(folder / "fit_statistics.json")
    surfaces.save(folder / "surfaces.json")
    plots = []
    for response in surfaces.responses:
        plots.append(folder / f"pred_vs_actual_{response}.png")
        draw_and_save(plots[-1], predicted_vs_actual, fit, response)
    files = (folder / "coefficients.csv", folder / "fit_statistics.json",
             folder / "surfaces.json", *plots)
    return FitRun(space, fit, report, tuple(poor), failures, files)
