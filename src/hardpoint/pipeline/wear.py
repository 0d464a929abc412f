"""Stages ``wear`` and ``compare``: brush-model wear work along the stroke ->
``wear.csv``, ``wear.json`` (:class:`~hardpoint.tyre.report.WearReport`), the effect and
stroke plots, and with a second corner ``wear_compare.csv`` (the effect plots then show
the range of camber and toe each corner sweeps)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pandas as pd

from hardpoint.corner import Corner
from hardpoint.defaults import CamberMode
from hardpoint.io.files import write_csv
from hardpoint.kinematics.sweep import sweep
from hardpoint.palette import Series, series
from hardpoint.pipeline.options import WearOptions
from hardpoint.plotting import draw_and_save, save
from hardpoint.plotting.wear import effect_figure, effect_label, stroke_figure, wear_range_figure
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.report import CornerWear, WearChange, WearReport
from hardpoint.tyre.wear import (
    SweepWear,
    WearComparison,
    compare,
    effect_curve,
    effect_over_ranges,
    wear_of_sweep,
)

WEAR_FILES = ("wear.csv", "wear.json", "wear_camber.png", "wear_toe.png", "wear_stroke.png")
"""Files written into the output folder; ``wear_compare.csv`` as well with a second corner."""


@dataclass(frozen=True, eq=False)
class WearRun:
    """Outcome of :func:`run_wear`.

    Attributes
    ----------
    report : WearReport
        The document written as ``wear.json``.
    wear : SweepWear
        Wear work along the stroke of the corner.
    comparison : WearComparison or None
        Before (the corner) / after (the other corner).
    tyre : TyreModel
    notes : tuple of str
        Remarks for the user (e.g. that the other corner's tyre data were not used).
    files : tuple of Path
    """

    report: WearReport
    wear: SweepWear
    comparison: WearComparison | None
    tyre: TyreModel
    notes: tuple[str, ...]
    files: tuple[Path, ...]


def run_wear(corner: Corner, options: WearOptions, out: str | Path,
             other: Corner | None = None, known: WearComparison | None = None) -> WearRun:
    """Wear work of ``corner`` (and of ``other`` with the same tyre parameters, compared
    before/after) along ``options.travel``; writes :data:`WEAR_FILES` into ``out``.
    ``known`` is that comparison when it is already computed (by the optimisation, in
    ``options.camber_mode`` over ``options.travel``): it is used, not computed again."""
    folder = Path(out)
    travel = options.travel.samples_mm()
    tyre = TyreModel.from_corner(corner)
    comparison = None
    notes: list[str] = []
    if other is not None and TyreModel.from_corner(other) != tyre:
        notes.append(f"note: {other.name} has other tyre data; both corners use the tyre "
                     f"parameters of {corner.name} for the comparison")
    if other is not None and known is not None:
        result, comparison = known.before, known
    else:
        result = wear_of_sweep(sweep(corner, travel), tyre, camber_mode=options.camber_mode,
                               name=corner.name)
    if other is not None and comparison is None:
        comparison = compare(result, wear_of_sweep(sweep(other, travel), tyre,
                                                   camber_mode=options.camber_mode,
                                                   name=other.name))
    report = WearReport(
        corner=corner.name, wear=CornerWear.of(result),
        change=None if comparison is None else WearChange.of(comparison),
        other=None if comparison is None else CornerWear.of(comparison.after))

    folder.mkdir(parents=True, exist_ok=True)
    write_csv(folder / "wear.csv", result.to_pandas())
    names = list(WEAR_FILES)
    if comparison is not None:
        write_csv(folder / "wear_compare.csv",
                  pd.DataFrame([r.to_dict() for r in comparison.rows]))
        names.append("wear_compare.csv")
    report.save(folder / "wear.json")
    modes: list[CamberMode] = [options.camber_mode] if options.camber_mode == "parts" else [
        options.camber_mode, "parts"]
    for angle in ("camber", "toe"):
        if comparison is None:  # the tyre's own curves
            curves = [effect_curve(tyre, angle, camber_mode=m) for m in modes]
            save(effect_figure(curves), folder / f"wear_{angle}.png")
        else:  # the same curves over the range each corner sweeps, with those ranges
            curves_, ranges, title = range_curves(tyre, angle, modes,
                                                  (result, comparison.after))
            draw_and_save(folder / f"wear_{angle}.png", wear_range_figure, curves_, ranges,
                          title=title, x_title=f"{angle}, deg")
    results = [result] if comparison is None else [result, comparison.after]
    save(stroke_figure(results), folder / "wear_stroke.png")
    return WearRun(report, result, comparison, tyre, tuple(notes),
                   tuple(folder / n for n in names))


RangeCurves = tuple[dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]],
                    list[tuple[Series, float, float]], str]
"""``(curves, ranges, title)``, the arguments of
:func:`~hardpoint.plotting.wear.wear_range_figure`."""


def range_curves(tyre: TyreModel, angle: str, modes: list[CamberMode],
                 results: tuple[SweepWear, SweepWear]) -> RangeCurves:
    """Wear work against ``angle`` (deg) in each camber mode over the range both corners
    sweep, and each corner's range: the before corner in the baseline colours, the after
    corner in the chosen colours, each labelled with its name."""
    metric = f"{angle}_deg"
    spans: list[tuple[float, float]] = []
    curves: dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]] = {}
    for mode in modes:
        c, spans = effect_over_ranges(tyre, angle, [getattr(r, metric) for r in results],
                                      camber_mode=mode)
        curves[effect_label(c, with_mode=len(modes) > 1)] = (c.angle_deg, c.wear_nmm)
    ranges = [(series(key, r.name), lo, hi)
              for key, r, (lo, hi) in zip(("baseline", "chosen"), results, spans, strict=True)]
    title = (f"Wear work against {angle}, over the range each corner sweeps "
             f"({', '.join(modes)} mode{'s' if len(modes) > 1 else ''})")
    return curves, ranges, title


def run_compare(corner: Corner, other: Corner, options: WearOptions,
                out: str | Path, known: WearComparison | None = None) -> WearRun:
    """Before (``corner``) / after (``other``) wear work: :func:`run_wear` with a second
    corner (the study's ``compare`` stage, with the comparison its optimisation ``known``
    already has)."""
    return run_wear(corner, options, out, other=other, known=known)
