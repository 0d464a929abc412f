"""Stage ``robust``: the baseline, the nominal optimum and the robust optimum of a study judged
as built, side by side, over the same fresh tolerance samples -> ``comparison.json``
(:class:`~hardpoint.optim.robust_report.RobustComparison`) and ``bands.png``."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from hardpoint.corner import Corner
from hardpoint.executor import Executor
from hardpoint.optim.robust import RobustModel, compare_as_built
from hardpoint.optim.robust_report import RobustComparison
from hardpoint.pipeline.options import RobustCompareOptions
from hardpoint.plotting import save
from hardpoint.plotting.robust import robust_band_figure

COMPARISON_FILE = "comparison.json"
ROBUST_FILES = (COMPARISON_FILE, "bands.png")
"""Files written into the stage's folder."""


@dataclass(frozen=True, eq=False)
class RobustCompareRun:
    """Outcome of :func:`run_robust_comparison`.

    Attributes
    ----------
    comparison : RobustComparison
        Written as ``comparison.json``.
    files : tuple of Path
    """

    comparison: RobustComparison
    files: tuple[Path, ...]


def run_robust_comparison(corner: Corner, designs: Mapping[str, Corner],
                          options: RobustCompareOptions, out: str | Path, *,
                          executor: Executor | None = None) -> RobustCompareRun:
    """Judge ``designs`` (by label, e.g. baseline, nominal and robust optimum) as built
    within ``corner``'s tolerances over the robust search's samples and over
    ``options.check_samples`` fresh ones; write :data:`ROBUST_FILES` into ``out``."""
    folder = Path(out)
    model = RobustModel(corner, options.constraints, tuple(options.objectives), options.robust,
                        travel_mm=options.travel.samples_mm(), executor=executor)
    comparison = compare_as_built(model, {k: c.points for k, c in designs.items()},
                                  check_samples=options.check_samples,
                                  check_seed=options.seed)
    folder.mkdir(parents=True, exist_ok=True)
    path = comparison.save(folder / COMPARISON_FILE)
    save(robust_band_figure(comparison), folder / "bands.png")
    return RobustCompareRun(comparison, (path, folder / "bands.png"))


__all__ = ["COMPARISON_FILE", "ROBUST_FILES", "RobustCompareRun", "run_robust_comparison"]
