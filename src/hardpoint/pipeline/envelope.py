"""A study's ``envelope`` stage: the spring and damper sizing for the corner's gravity and
the load-weighted wear of the baseline and the chosen design (``envelope/``:
``rates_baseline.json``, ``rates_chosen.json``, ``loaded_wear.json``, ``loaded_wear.csv``,
``tyre_load.png``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pandas as pd

from hardpoint.analyses.envelope import Envelope, envelope
from hardpoint.corner import Corner
from hardpoint.io.files import write_csv
from hardpoint.io.study_folder import StudyFolder
from hardpoint.plotting import save
from hardpoint.plotting.envelope import tyre_load_figure

WEAR_FILE = "loaded_wear.json"
FIGURE = "tyre_load.png"


@dataclass(frozen=True, eq=False)
class EnvelopeRun:
    """Outcome of :func:`run_envelope`: what was computed and every file written."""

    result: Envelope
    files: tuple[Path, ...]


def curves_table(result: Envelope) -> pd.DataFrame:
    """One row per travel point: the tyre load and the wear of each design and spring."""
    columns: dict[str, npt.NDArray[np.float64]] = {"travel_mm": result.curves[0].travel_mm}
    for c in result.curves:
        key = c.label.replace(", ", "_").replace(" ", "_")
        columns[f"{key}_load_n"] = c.load_n
        columns[f"{key}_wear_nmm"] = c.wear_load_nmm
    for label in result.labels:
        first = next(c for c in result.curves if c.label.startswith(label))
        columns[f"{label}_static_load_wear_nmm"] = first.wear_static_nmm
    return pd.DataFrame(columns)


def run_envelope(corner: Corner, chosen: Corner, travel_mm: npt.ArrayLike,
                 out: str | Path) -> EnvelopeRun:
    """Size the spring and damper of ``corner`` and ``chosen`` and compute their ``W`` and
    ``W_load``; write the documents, the curves and the figure into ``out``."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    result = envelope([corner, chosen], StudyFolder.DESIGNS, travel_mm)
    files = [result.rates_reports[label].save(folder / f"rates_{label}.json")
             for label in StudyFolder.DESIGNS]
    files.append(write_csv(folder / "loaded_wear.csv", curves_table(result)))
    save(tyre_load_figure(result.curves, corner.vehicle.corner_load_n), folder / FIGURE)
    files.append(folder / FIGURE)
    files.append(result.wear.save(folder / WEAR_FILE))
    return EnvelopeRun(result, tuple(files))


__all__ = ["FIGURE", "WEAR_FILE", "EnvelopeRun", "curves_table", "run_envelope"]
