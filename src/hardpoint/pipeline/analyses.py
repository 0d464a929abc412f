"""A study's ``analyses`` stage: the standard analyses (roll, steering, anti-geometry, rates,
travel x steer maps) of the baseline and the chosen design -> ``summary.json``
(:class:`~hardpoint.analyses.summary.AnalysesSummary`), one CSV per analysis and design, and
a figure per analysis overlaying the designs."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hardpoint.analyses.suite import (
    AnalysisSettings,
    StandardAnalyses,
    headline_table,
    standard_analyses,
)
from hardpoint.analyses.summary import AnalysesSummary
from hardpoint.corner import Corner
from hardpoint.io.files import write_csv
from hardpoint.io.study_folder import StudyFolder
from hardpoint.pipeline.options import AnalysesOptions
from hardpoint.plotting import save
from hardpoint.plotting.analyses import anti_figure, rates_figure, roll_figure, steer_figure

"""The design labels of a study's analyses (file names ``<label>_<analysis>.csv``)."""

SUMMARY_FILE = "summary.json"

_TABLES: tuple[tuple[str, str], ...] = (("roll", "roll"), ("steer", "steer"),
                                        ("anti", "anti"), ("rates", "rates"),
                                        ("maps", "steer_map"))
"""(file stem, attribute of :class:`StandardAnalyses`) of each analysis with a CSV."""

_FIGURES: tuple[tuple[str, str, Callable[[Sequence[Any], Sequence[str]], Any]], ...] = (
    ("roll", "roll", roll_figure), ("steer", "steer", steer_figure),
    ("anti", "anti", anti_figure), ("rates", "rates", rates_figure))


@dataclass(frozen=True, eq=False)
class AnalysesRun:
    """Outcome of :func:`run_analyses`.

    Attributes
    ----------
    summary : AnalysesSummary
        Written as ``summary.json``.
    results : tuple of StandardAnalyses
        The baseline's, then the chosen design's.
    files : tuple of Path
        Every file written, the summary last.
    """

    summary: AnalysesSummary
    results: tuple[StandardAnalyses, ...]
    files: tuple[Path, ...]


def run_analyses(corner: Corner, chosen: Corner, options: AnalysesOptions,
                 out: str | Path) -> AnalysesRun:
    """Run the standard analyses of ``corner`` (the baseline) and ``chosen`` and write the
    summary, the CSVs and the figures into ``out``. An analysis that cannot run for a design
    (e.g. no wheelbase) is left out of its CSVs and figures and named in the summary."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    labels = list(StudyFolder.DESIGNS)
    results = standard_analyses([corner, chosen], AnalysisSettings(axle=options.axle))
    files: list[Path] = []
    for result, label in zip(results, labels, strict=True):
        for stem, attr in _TABLES:
            analysis = getattr(result, attr)
            if analysis is None:
                continue
            path = folder / f"{label}_{stem}.csv"
            write_csv(path, analysis.to_pandas(), float_format="%.8g")
            files.append(path)
    for stem, attr, draw in _FIGURES:
        ran = [(getattr(r, attr), label) for r, label in zip(results, labels, strict=True)
               if getattr(r, attr) is not None]
        if ran:
            path = folder / f"{stem}.png"
            save(draw([a for a, _ in ran], [label for _, label in ran]), path)
            files.append(path)
    summary = AnalysesSummary.of(
        headline_table(results, labels), labels,
        {label: r.skipped for r, label in zip(results, labels, strict=True)},
        axle=options.axle, files=[p.name for p in files],
        assumptions=corner.vehicle.assumptions(ANALYSIS_VEHICLE_KEYS))
    files.append(summary.save(folder / SUMMARY_FILE))
    return AnalysesRun(summary, tuple(results), tuple(files))


ANALYSIS_VEHICLE_KEYS = ("unsprung_mass_kg", "wheelbase_mm", "cg_height_mm",
                         "brake_front_share", "drive_front_share", "rack_travel_per_rev_mm",
                         "spring_free_length_mm")
"""The ``[vehicle]`` values the standard analyses use beyond the corner's geometry."""

__all__ = ["ANALYSIS_VEHICLE_KEYS", "SUMMARY_FILE", "AnalysesRun",
           "run_analyses"]
