"""The lunar operating envelope of a baseline and a second design: the spring and damper
sizing for the corner's gravity and the load-weighted wear ``W_load`` beside ``W``, with the
corner's own spring and with the sized one (the study's ``envelope`` stage computes this;
``envelope/loaded_wear.json`` and the two ``rates_<design>.json`` hold it).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.rates import rates
from hardpoint.analyses.rates_report import RatesReport
from hardpoint.analyses.spring_sizing import SizedSpring, SpringSizing, size_spring
from hardpoint.analyses.tyre_load import loaded_wear
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.io.codec import Coded, at
from hardpoint.io.documents import Document
from hardpoint.kinematics.sweep import sweep_batch
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import wear_of_curves
from hardpoint.values import by_value


def with_spring(corner: Corner, spring: SizedSpring) -> Corner:
    """``corner`` with the rate, free length and damper of ``spring``."""
    return dataclasses.replace(corner, vehicle=dataclasses.replace(
        corner.vehicle, spring_stiffness_n_per_mm=spring.spring_rate_n_per_mm,
        spring_free_length_mm=spring.free_length_mm, damper_n_s_per_m=spring.damper_n_s_per_m))


@dataclass(frozen=True)
class DesignWear(Coded):
    """Wear work of one design three ways, N·mm per contact passage.

    Attributes
    ----------
    w_nmm : float
        ``W``: every travel point at the static corner load.
    w_load_nmm : float
        ``W_load`` with the corner's own spring.
    w_load_sized_nmm : float
        ``W_load`` with the spring of the sizing.
    spring_rate_n_per_mm, sized_rate_n_per_mm : float
    unseated_below_mm : float or None
        Travel below which the corner's own spring is unseated, mm (None: seated throughout
        the stroke).
    bottomed_above_mm : float or None
        First travel point of the grid at which the wheel is held at its bottoming load, mm
        (None: never).
    notes : tuple of str
    """

    w_nmm: float = field(metadata=at(null=math.nan))
    w_load_nmm: float = field(metadata=at(null=math.nan))
    w_load_sized_nmm: float = field(metadata=at(null=math.nan))
    spring_rate_n_per_mm: float
    sized_rate_n_per_mm: float
    unseated_below_mm: float | None
    bottomed_above_mm: float | None
    notes: tuple[str, ...]


@dataclass(frozen=True)
class LoadedWearReport(Document):
    """The document ``envelope/loaded_wear.json``: ``W`` and ``W_load`` of each design.

    Attributes
    ----------
    labels : tuple of str
        The designs, baseline first.
    designs : dict of str to DesignWear
    default_objective_note : str
        Which wear figure the default study uses, and why.
    """

    KIND: ClassVar[str] = "hardpoint.loaded_wear"
    VERSION: ClassVar[int] = 1

    labels: tuple[str, ...]
    designs: dict[str, DesignWear]
    default_objective_note: str


DEFAULT_WEAR_NOTE = (
    "The study's objectives are the source's camber and toe changes, and its headline wear "
    "figure is W (every travel point at the static corner load): the source's definition, "
    "comparable with the published study and independent of a spring that the sizing shows "
    "must change. W_load (the brush model at the tyre load the spring gives along the "
    "stroke) is shown beside it because it shows where the wear is really done; it can be "
    "made an objective (objectives \"Cx - Cs, W_load\").")


@by_value
@dataclass(frozen=True)
class LoadCurves:
    """Tyre load and wear work along the stroke of one design and spring (for the figure)."""

    label: str
    travel_mm: FloatArray
    load_n: FloatArray
    wear_static_nmm: FloatArray
    wear_load_nmm: FloatArray


@dataclass(frozen=True, eq=False)
class Envelope:
    """Everything the envelope stage computed.

    Attributes
    ----------
    labels : tuple of str
    sizing : dict of str to SpringSizing
    rates_reports : dict of str to RatesReport
    wear : LoadedWearReport
    curves : tuple of LoadCurves
        Per design: the corner's own spring, then the sized spring.
    """

    labels: tuple[str, ...]
    sizing: dict[str, SpringSizing]
    rates_reports: dict[str, RatesReport]
    wear: LoadedWearReport
    curves: tuple[LoadCurves, ...]


def _first(travel: FloatArray, mask: npt.NDArray[np.bool_]) -> float | None:
    return float(travel[mask].min()) if mask.any() else None


def _one(corner: Corner, label: str, travel: FloatArray, tyre: TyreModel
         ) -> tuple[SpringSizing, RatesReport, DesignWear, list[LoadCurves]]:
    sizing = size_spring(corner, rebound_stroke_mm=float(-travel[0]))
    doc = RatesReport.of(rates(corner, travel), sizing)
    # one sweep serves both springs: the sized spring changes the loads, not the geometry
    sweep = sweep_batch(corner, None, travel)
    own = loaded_wear(corner, sweep, tyre)
    sized = loaded_wear(with_spring(corner, sizing.sized), sweep, tyre)
    static = wear_of_curves(travel, sweep.camber_deg[0], sweep.toe_deg[0], tyre)
    w, static_curve = float(static.summary.comprehensive_nmm), np.asarray(static.wear_nmm)
    load = own.load
    wear = DesignWear(
        w, float(own.w_load_nmm[0]), float(sized.w_load_nmm[0]),
        corner.vehicle.spring_stiffness_n_per_mm, sizing.sized.spring_rate_n_per_mm,
        (None if sizing.current.droop_to_unseat_mm > -travel[0]
         else -sizing.current.droop_to_unseat_mm), _first(travel, load.bottomed[0]),
        tuple(dict.fromkeys(own.notes + sized.notes)))
    curves = []
    for name, lw in ((f"{label}, own spring", own), (f"{label}, sized spring", sized)):
        assert lw.wear is not None
        curves.append(LoadCurves(name, travel, lw.load.load_n[0], static_curve,
                                 np.asarray(lw.wear.wear_nmm)[0]))
    return sizing, doc, wear, curves


def envelope(corners: Sequence[Corner], labels: Sequence[str],
             travel_mm: npt.ArrayLike) -> Envelope:
    """Sizing and load-weighted wear of each corner (the baseline first), its tyre model the
    baseline's (one tyre for every design, as in the wear comparison)."""
    travel = np.asarray(travel_mm, dtype=np.float64)
    tyre = TyreModel.from_corner(corners[0])
    sizing, reports, designs, curves = {}, {}, {}, []
    for corner, label in zip(corners, labels, strict=True):
        s, doc, w, c = _one(corner, label, travel, tyre)
        sizing[label], reports[label], designs[label] = s, doc, w
        curves += c
    return Envelope(tuple(labels), sizing, reports,
                    LoadedWearReport(tuple(labels), designs, DEFAULT_WEAR_NOTE), tuple(curves))


__all__ = ["DEFAULT_WEAR_NOTE", "DesignWear", "Envelope", "LoadCurves", "LoadedWearReport",
           "envelope", "with_spring"]
