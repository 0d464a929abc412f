"""The study report: read a finished study folder, build the sections, write report.html.

Results come from the artefacts the stages wrote, through the typed readers of
:mod:`hardpoint.report.results`; the curves are re-simulated exactly from the baseline and
the chosen corner files (a fraction of a second). Every interactive figure has a PNG twin
in ``DIR/report/`` drawn from the same series (:mod:`hardpoint.palette`).

Order: results first (summary, curves, the chosen design, verification), then how they
were found (3-D view, optimisation, sensitivity, response surfaces), then the optional
drive and analyses sections, then the settings appendix.
"""

from __future__ import annotations

import math
import platform
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from hardpoint import __version__, palette
from hardpoint.analyses.summary import AnalysesSummary
from hardpoint.change import pct_text
from hardpoint.corner import Corner
from hardpoint.drive.report import DriveReport
from hardpoint.drive.wear_report import DriveWearReport
from hardpoint.io.corner_file import load as load_corner
from hardpoint.io.corner_file import load_preset
from hardpoint.io.study_file import ROBUST_STAGE, StudySettings
from hardpoint.kinematics.sweep import Sweep, sweep
from hardpoint.optim.build_ready_report import BuildReadySummary
from hardpoint.optim.robust_report import RobustComparison
from hardpoint.palette import Series
from hardpoint.plotting import background
from hardpoint.report import html as report
from hardpoint.report import sections
from hardpoint.report.results import (
    Optimisation,
    load_analyses,
    load_build_ready,
    load_drive,
    load_drive_wear,
    load_fit,
    load_optimisation,
    load_robust,
    load_sensitivity,
)

PUBLISHED_VARIANT = "lunar-rover-published-opt"
"""Drawn beside the designs when the study's corner is the ``lunar-rover`` preset."""

SLIDER_STEP_MM = 20.0
"""Travel step of the 3-D view's slider, mm."""


@dataclass(frozen=True)
class Design:
    """One design the report draws: its series, corner and exact sweep."""

    series: Series
    corner: Corner
    sweep: Sweep
    stage: str | None = None


@dataclass(frozen=True)
class StudyResults:
    """Everything the sections need, read once."""

    settings: StudySettings
    out: Path
    designs: tuple[Design, ...]
    chosen: Optimisation
    optimisations: dict[str, Optimisation]
    drive: DriveReport | None = None
    drive_wear: DriveWearReport | None = None
    analyses: AnalysesSummary | None = None
    robust: RobustComparison | None = None
    build_ready: BuildReadySummary | None = None

    @property
    def baseline(self) -> Design:
        return self.designs[0]

    def design(self, key: str) -> Design | None:
        return next((d for d in self.designs if d.series.key == key), None)

    @property
    def chosen_design(self) -> Design:
        key = "chosen" if self.settings.chosen_stage == "optimize" else "surrogate"
        d = self.design(key)
        assert d is not None
        return d


def load_results(settings: StudySettings, out: Path) -> StudyResults:
    """Read the study folder ``out`` and re-simulate every design exactly."""
    base = settings.corner()
    travel = settings.travel_mm()
    designs = [Design(palette.series("baseline", f"baseline ({base.name})"), base,
                      sweep(base, travel))]
    optimisations: dict[str, Optimisation] = {}
    for stage, key in (("optimize", "chosen"), ("optimize_surrogate", "surrogate"),
                       (ROBUST_STAGE, "robust")):
        folder = out / stage
        if (folder / "summary.json").is_file():
            optimisations[stage] = load_optimisation(folder)
            corner = load_corner(folder / "chosen.toml")
            label = ("build-ready (chosen.toml)" if key == "chosen"
                     and (folder / "build_ready.json").is_file() else None)
            designs.append(Design(palette.series(key, label), corner, sweep(corner, travel),
                                  stage))
            if key == "chosen" and (folder / "nominal.toml").is_file():
                paper = load_corner(folder / "nominal.toml")
                designs.append(Design(palette.series("nominal"), paper, sweep(paper, travel),
                                      stage))
    if settings.corner_preset == "lunar-rover":
        pub = load_preset(PUBLISHED_VARIANT)
        designs.append(Design(palette.series("published"), pub, sweep(pub, travel)))
    return StudyResults(settings, out, tuple(designs), optimisations[settings.chosen_stage],
                        optimisations, load_drive(out / "drive"),
                        load_drive_wear(out / "drive"), load_analyses(out / "analyses"),
                        load_robust(out / "robust"),
                        load_build_ready(out / settings.chosen_stage))


def build_sections(results: StudyResults, png_dir: Path) -> list[report.Section]:
    """Every section of the study report; saves the PNG twins into ``png_dir``."""
    out = results.out
    verification = sections.verification(results.designs, png_dir)
    parts = [
        sections.summary(results, verification.verdict),
        sections.curves(results, png_dir),
        sections.chosen_design(results),
        *([] if results.build_ready is None else [sections.build_ready(results.build_ready)]),
        *([] if results.robust is None else [sections.robust(results.robust, png_dir)]),
        verification.section,
        sections.geometry(results, png_dir, SLIDER_STEP_MM),
        sections.optimisation(results, png_dir),
        sections.sensitivity(load_sensitivity(out / "sensitivity"), png_dir),
        sections.fit(load_fit(out / "fit"), results.chosen, out / "fit"),
    ]
    if results.drive_wear is not None:
        parts.append(sections.drive_wear(results.drive_wear))
    if results.drive is not None:
        parts.append(sections.drive(results.drive))
    if results.analyses is not None:
        parts.append(sections.analyses(results.analyses, out / "analyses"))
    return parts


def write_report(settings: StudySettings, out: Path, *, stage_times: Sequence[tuple[str, float]],
                 elapsed_s: float) -> Path:
    """Build and write ``out/report.html`` (and ``out/report/*.png``); return its path."""
    png_dir = out / "report"
    png_dir.mkdir(parents=True, exist_ok=True)
    results = load_results(settings, out)
    parts = build_sections(results, png_dir)
    parts.append(sections.appendix(results, stage_times))
    background.wait()  # the PNGs the report embeds, if they are written in the background
    subtitle = [
        f"hardpoint {__version__} · corner {settings.corner_label} · NSGA-II seed "
        f"{settings.seed} · {settings.optimization_mode} mode",
        f"run {time.strftime('%Y-%m-%d %H:%M:%S %Z')} · {elapsed_s:.1f} s · Python "
        f"{platform.python_version()}",
    ]
    return report.write(out / "report.html", f"hardpoint study: {results.baseline.corner.name}",
                        subtitle, parts)


def outcome_lines(settings: StudySettings, out: Path, report_path: Path) -> list[str]:
    """The last lines of a study in the terminal: feasibility, objectives, wear, worst
    margin and the report path (so the outcome does not scroll away)."""
    opt = load_optimisation(out / settings.chosen_stage)
    lines = [("FEASIBLE: " if opt.feasible else "NO FEASIBLE DESIGN: ") + opt.decision]
    if opt.feasibility is not None and opt.feasibility.next_step:
        lines.append(f"  next step: {opt.feasibility.next_step}")
    elif not opt.feasible:
        lines.append(f"  next step: {sections.next_step(opt)}")
    for o in opt.objectives:
        lines.append(f"{o.key} = {o.definition}: {o.before:.4f} -> {o.after:.4f} "
                     f"({pct_text(o.change_pct)})")
    w = opt.wear_figure("comprehensive_nmm")
    if w is not None:
        lines.append(f"wear work, mean over the stroke: {w.before_nmm:.1f} -> {w.after_nmm:.1f} "
                     f"N·mm per contact passage ({pct_text(w.change_pct)})")
    worst = opt.worst
    if worst is not None:
        met = ("met" if worst.margin >= 0.0 else "met within the tolerance") \
            if worst.satisfied else "NOT met"
        lines.append(f"worst constraint margin: {worst.name} {worst.margin:+.4f} {worst.unit} "
                     f"({met})")
    br_path = out / settings.chosen_stage / "build_ready.json"
    if br_path.is_file():
        from hardpoint.optim.build_ready_report import BuildReadySummary, tightening_text

        br = BuildReadySummary.load(br_path)
        d, n = br.designs["delivered"], br.designs["nominal"]
        lines.append(br.headline())
        lines.append("  on paper (nominal.toml): " + ", ".join(
            f"{k} {v:.4f}" for k, v in n.objectives.items())
            + f" deg, W {n.responses.get('W') or math.nan:.1f} N·mm, "
            f"{len(n.near_limits(br.sigma))} constraints within 1 sigma of a limit")
        lines.append("  delivered (chosen.toml): " + ", ".join(
            f"{k} {v:.4f}" for k, v in d.objectives.items())
            + f" deg, W {d.responses.get('W') or math.nan:.1f} N·mm, "
            f"{len(d.near_limits(br.sigma))} within 1 sigma")
        for t in br.tightenings[:1]:
            lines.append(f"  to widen the margin: {tightening_text(t)}")
    lines.append(f"report: {report_path}")
    return lines

