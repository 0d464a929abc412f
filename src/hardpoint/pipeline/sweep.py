"""Stage ``sweep``: the exact kinematics through the stroke -> ``sweep.csv``, ``sweep.png``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from hardpoint.corner import Corner
from hardpoint.io.files import write_csv
from hardpoint.kinematics.sweep import Sweep, sweep
from hardpoint.pipeline.options import SweepOptions
from hardpoint.plotting import save
from hardpoint.plotting.sweep import alignment_figure

SWEEP_FILES = ("sweep.csv", "sweep.png")


@dataclass(frozen=True, eq=False)
class SweepRun:
    """Outcome of :func:`run_sweep`: the sweep and the files written."""

    corner: Corner
    sweep: Sweep
    files: tuple[Path, ...]


def run_sweep(corner: Corner, options: SweepOptions, out: str | Path) -> SweepRun:
    """Sweep ``corner`` through ``options.travel`` and write :data:`SWEEP_FILES` into
    ``out``."""
    folder = Path(out)
    result = sweep(corner, options.travel.samples_mm(), rack_mm=options.rack_mm)
    folder.mkdir(parents=True, exist_ok=True)
    write_csv(folder / "sweep.csv", result.to_pandas())
    save(alignment_figure([result], [corner.name]), folder / "sweep.png")
    return SweepRun(corner, result, tuple(folder / n for n in SWEEP_FILES))
