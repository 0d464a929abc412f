"""Stage ``sensitivity``: rank the 24 coordinates and select -> ``sensitivity.csv``,
``indices.csv``, ``selection.json`` and one bar chart per response."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from hardpoint.corner import Corner
from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.doe.sensitivity import (
    Selection,
    SensitivityResult,
    analyse,
    select,
)
from hardpoint.executor import Executor
from hardpoint.io.files import write_csv
from hardpoint.pipeline.options import SCREEN_BY, SensitivityOptions, SpaceOptions, Travel
from hardpoint.plotting import draw_and_save
from hardpoint.plotting.sensitivity import share_bar_chart

Log = Callable[[str], None]


def quiet(_: str) -> None:
    """The default ``log`` of the stages: say nothing."""


@dataclass(frozen=True, eq=False)
class SensitivityRun:
    """Outcome of :func:`run_sensitivity`.

    Attributes
    ----------
    space : DesignSpace
        The variables analysed and their bounds.
    result : SensitivityResult
    selection : Selection
        Written as ``selection.json``.
    failures : tuple of str
        Lines about designs that cannot assemble (empty when all do).
    files : tuple of Path
    """

    space: DesignSpace
    result: SensitivityResult
    selection: Selection
    failures: tuple[str, ...]
    files: tuple[Path, ...]


def failure_lines(evaluator: KinematicEvaluator, n_runs: int, what: str) -> tuple[str, ...]:
    """How many designs failed to assemble, with the first reasons (empty when none)."""
    if not evaluator.failures:
        return ()
    return (f"  {len(evaluator.failures)} of {n_runs} {what} cannot assemble through the "
            "stroke and are left out (not counted as zeros), e.g.:",
            *(f"    {message}" for _, message in evaluator.failures[:3]))


def analyse_and_select(corner: Corner, space: DesignSpace, options: SensitivityOptions,
                       executor: Executor | None = None
                       ) -> tuple[SensitivityResult, Selection, KinematicEvaluator]:
    """Run the study of ``options.method`` on ``space`` and select the variables (its runs
    on ``executor``, default here)."""
    evaluator = KinematicEvaluator(space, options.travel.samples_mm(), executor=executor)
    result = analyse(space, evaluator, options.method, n_samples=options.samples,
                     seed=options.seed)
    selection = select(result, options.threshold_pct, options.by,
                       dict(zip(space.variables, space.half_range_mm.tolist(), strict=True)),
                       corner.name)
    return result, selection, evaluator


def doe_selection(corner: Corner, space: SpaceOptions, threshold_pct: float, seed: int,
                  options_travel: Travel, out: Path, by: tuple[str, ...] = SCREEN_BY,
                  ) -> tuple[SensitivityResult, Selection, KinematicEvaluator]:
    """The DOE selection run inside ``fit`` or ``optimize`` when no selection file is given,
    ranking by the responses ``by``: saved as ``out/selection.json``; fails when nothing is
    selected."""
    result, selection, evaluator = analyse_and_select(
        corner, space.space(corner),
        SensitivityOptions(method="doe", space=space, seed=seed, threshold_pct=threshold_pct,
                           travel=options_travel, by=by))
    if not selection.variables:
        selection.design_space(corner)  # raises: nothing selected
    out.mkdir(parents=True, exist_ok=True)
    selection.save(out / "selection.json")
    return result, selection, evaluator


def selection_space(corner: Corner, selection: Selection | Path, space: SpaceOptions,
                    doing: str, log: Log, name: Path | None = None) -> DesignSpace:
    """The design space of a selection (or of the selection file ``selection``): its
    variables and bounds, with ``space`` for any it does not record. ``doing`` names the
    stage in the note logged when it was made for another corner, ``name`` where it lies."""
    if isinstance(selection, Path):
        name = selection
        selection = Selection.load(name)
    if selection.corner and selection.corner != corner.name:
        log(f"note: {name or 'the selection'} was made for corner {selection.corner!r}, "
            f"{doing} {corner.name!r}")
    if not selection.variables:
        selection.design_space(corner)  # raises: nothing selected
    recorded = {v: selection.half_range_mm[v] for v in selection.variables
                if v in selection.half_range_mm}
    return space.space(corner, selection.variables, recorded)


def run_sensitivity(corner: Corner, options: SensitivityOptions, out: str | Path, *,
                    executor: Executor | None = None) -> SensitivityRun:
    """Sensitivity of every design variable of ``corner``; writes the tables, the selection
    and the charts into ``out``. The runs are evaluated on ``executor`` (default here)."""
    folder = Path(out)
    space = options.space.space(corner)
    result, selection, evaluator = analyse_and_select(corner, space, options, executor)
    folder.mkdir(parents=True, exist_ok=True)
    # every share as it is (the shortest exact text), so the table reads back the same
    write_csv(folder / "sensitivity.csv", result.table(selection.variables), float_format=None)
    write_csv(folder / "indices.csv", result.index_table())
    selection.save(folder / "selection.json")
    charts = []
    for response in result.responses:
        charts.append(folder / f"share_{response}.png")
        draw_and_save(charts[-1], share_bar_chart, result, response,
                      threshold_pct=options.threshold_pct, selected=selection.variables)
    files = (folder / "sensitivity.csv", folder / "indices.csv", folder / "selection.json",
             *charts)
    return SensitivityRun(space, result, selection,
                          failure_lines(evaluator, result.n_evaluated, "designs"), files)
