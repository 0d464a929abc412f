"""Every standard analysis of a list of corners (e.g. baseline and chosen design), for the
report and the study: typed results, the analyses that could not run and why, and a side-by-
side table of the headline numbers."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hardpoint.analyses.antigeometry import AntiGeometry, anti_geometry
from hardpoint.analyses.maps import (
    DEFAULT_MAP_RACK_MM,
    DEFAULT_MAP_TRAVEL_MM,
    SteerMap,
    steer_map,
)
from hardpoint.analyses.rates import Rates, rates
from hardpoint.analyses.roll import DEFAULT_ROLL_DEG, Roll, roll_analysis
from hardpoint.analyses.steer import DEFAULT_RACK_MM, Steer, steer_analysis
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import HardpointError
from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
from hardpoint.values import by_value

ANALYSES: tuple[str, ...] = ("roll", "steer", "anti", "rates", "maps")


@by_value
@dataclass(frozen=True)
class AnalysisSettings:
    """Grids and options of the standard analyses (defaults as the commands').

    Attributes
    ----------
    roll_deg, rack_mm, travel_mm, map_travel_mm, map_rack_mm : ndarray
        Roll angles (deg), steering rack travel (mm), wheel travel of the anti-geometry and
        rates (mm), and the travel x rack grid of the maps (mm).
    steer_travel_mm : float
        Wheel travel held while steering, mm.
    axle : {"front", "rear"}
        Axle of the corner for the anti-geometry.
    """

    roll_deg: FloatArray = field(default_factory=lambda: DEFAULT_ROLL_DEG)
    rack_mm: FloatArray = field(default_factory=lambda: DEFAULT_RACK_MM)
    steer_travel_mm: float = 0.0
    travel_mm: FloatArray = field(default_factory=lambda: DEFAULT_TRAVEL_MM)
    map_travel_mm: FloatArray = field(default_factory=lambda: DEFAULT_MAP_TRAVEL_MM)
    map_rack_mm: FloatArray = field(default_factory=lambda: DEFAULT_MAP_RACK_MM)
    axle: str = "front"


@dataclass(frozen=True)
class StandardAnalyses:
    """The standard analyses of one corner.

    An analysis that could not run is None and ``skipped[name]`` says why (a missing
    ``[vehicle]`` key, or where the corner fails); one that ran but could not reach every
    requested position (roll, steer, maps) has ``skipped[name] = "partly solved: <where>"``.
    Names are those of :data:`ANALYSES`.
    """

    corner: Corner
    roll: Roll | None
    steer: Steer | None
    anti: AntiGeometry | None
    rates: Rates | None
    steer_map: SteerMap | None
    skipped: dict[str, str]

    def headline(self) -> dict[str, float]:
        """The headline numbers of :data:`HEADLINES` (NaN for an analysis that was skipped)."""
        return {key: _value(self, getter) for key, (_, _, getter) in HEADLINES.items()}


def _value(result: StandardAnalyses, getter: Callable[[StandardAnalyses], float]) -> float:
    try:
        return float(getter(result))
    except (AttributeError, KeyError, TypeError, IndexError):
        return math.nan


def _of(attr: str, fn: Callable[[Any], float]) -> Callable[[StandardAnalyses], float]:
    """Getter of a number from one analysis of the result; NaN when it was skipped."""

    def get(result: StandardAnalyses) -> float:
        analysis = getattr(result, attr)
        return math.nan if analysis is None else float(fn(analysis))

    return get


def _lock(column: str) -> Callable[[StandardAnalyses], float]:
    return _of("steer", lambda s: s.at_lock()["max_rack"][column])


HEADLINES: dict[str, tuple[str, str, Callable[[StandardAnalyses], float]]] = {
    "roll_center_height_mm": ("roll-centre height at zero roll", "mm",
                              _of("roll", lambda x: x.coefficients["roll_center_height_mm"])),
    "roll_center_migration_mm_per_deg": (
        "roll-centre lateral migration", "mm/deg",
        _of("roll", lambda x: x.coefficients["roll_center_migration_mm_per_deg"])),
    "roll_camber_ground_deg_per_deg": (
        "roll camber (left wheel, to the ground)", "deg/deg",
        _of("roll", lambda x: x.coefficients["roll_camber_ground_deg_per_deg"])),
    "roll_steer_deg_per_deg": ("roll steer (left toe)", "deg/deg",
                               _of("roll", lambda x: x.coefficients["roll_steer_deg_per_deg"])),
    "roll_stiffness_n_m_per_deg": (
        "roll stiffness at zero roll", "N m/deg",
        _of("roll", lambda x: x.coefficients["roll_stiffness_n_m_per_deg"])),
    "ackermann_pct_at_lock": ("Ackermann at the largest rack travel", "%",
                              _lock("ackermann_pct")),
    "mean_steer_deg_at_lock": ("mean road-wheel angle at the largest rack travel", "deg",
                               _lock("mean_steer_deg")),
    "scrub_radius_mm_at_lock": ("left scrub radius at the largest rack travel", "mm",
                                _lock("left_scrub_radius_mm")),
    "trail_mm_at_lock": ("left trail at the largest rack travel", "mm",
                         _lock("left_trail_mm")),
    "anti_braking_knuckle_pct": ("anti (braking, torque at the knuckle) at design", "%",
                                 _of("anti", lambda x: np.interp(0.0, x.travel_mm,
                                                      x.braking_knuckle_pct))),
    "anti_drive_knuckle_pct": ("anti (drive, torque at the knuckle) at design", "%",
                               _of("anti", lambda x: np.interp(0.0, x.travel_mm,
                                                               x.drive_knuckle_pct))),
    "side_view_swing_arm_mm": ("side-view swing arm at design", "mm",
                               _of("anti", lambda x: x.at_design("side_view_swing_arm_mm"))),
    "wheel_rate_n_per_mm": ("wheel rate at design", "N/mm",
                            _of("rates", lambda x: x.at_design("wheel_rate_n_per_mm"))),
    "ride_rate_n_per_mm": ("ride rate at design", "N/mm",
                           _of("rates", lambda x: x.at_design("ride_rate_n_per_mm"))),
    "body_frequency_hz": ("body natural frequency at design", "Hz",
                          _of("rates", lambda x: x.at_design("body_frequency_hz"))),
    "wheel_hop_frequency_hz": ("wheel-hop natural frequency at design", "Hz",
                               _of("rates", lambda x: x.at_design("wheel_hop_frequency_hz"))),
    "spring_unloaded_travel_mm": ("travel where the spring unseats", "mm",
                                  _of("rates", lambda x: x.static.spring_unloaded_travel_mm)),
}
"""Headline numbers: key -> (description, unit, getter)."""


def analyse_corner(corner: Corner, settings: AnalysisSettings | None = None) -> StandardAnalyses:
    """Run every standard analysis of one corner; one that cannot run is skipped with its
    reason (never raised)."""
    s = settings or AnalysisSettings()
    skipped: dict[str, str] = {}

    def attempt(name: str, fn: Callable[[], Any]) -> Any:
        try:
            return fn()
        except HardpointError as exc:
            skipped[name] = str(exc)
            return None

    roll = attempt("roll", lambda: roll_analysis(corner, s.roll_deg))
    steer = attempt("steer", lambda: steer_analysis(corner, s.rack_mm,
                                                    travel_mm=s.steer_travel_mm))
    anti = attempt("anti", lambda: anti_geometry(corner, s.travel_mm, axle=s.axle))
    rate = attempt("rates", lambda: rates(corner, s.travel_mm))
    grid = attempt("maps", lambda: steer_map(corner, s.map_travel_mm, s.map_rack_mm))
    for name, result in (("roll", roll), ("steer", steer), ("maps", grid)):
        failure = None if result is None else (
            result.first_failure() if isinstance(result, SteerMap) else result.failure)
        if failure is not None:
            skipped.setdefault(name, f"partly solved: {failure}")
    return StandardAnalyses(corner, roll, steer, anti, rate, grid, skipped)


def standard_analyses(corners: Sequence[Corner],
                      settings: AnalysisSettings | None = None) -> list[StandardAnalyses]:
    """:func:`analyse_corner` of each corner (e.g. ``[baseline, chosen]``), in order."""
    return [analyse_corner(c, settings) for c in corners]


def headline_table(results: Sequence[StandardAnalyses],
                   labels: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Side-by-side rows ``{"key", "quantity", "unit", <label>: value, ...}``; the labels
    default to the corner names (e.g. ``["baseline", "chosen"]`` when they clash)."""
    names = list(labels) if labels is not None else [r.corner.name for r in results]
    if len(set(names)) != len(names):
        names = [f"{n} ({i + 1})" for i, n in enumerate(names)]
    rows = []
    values = [r.headline() for r in results]
    for key, (text, unit, _) in HEADLINES.items():
        row: dict[str, Any] = {"key": key, "quantity": text, "unit": unit}
        for name, v in zip(names, values, strict=True):
            row[name] = v[key]
        rows.append(row)
    return rows


__all__ = ["ANALYSES", "HEADLINES", "AnalysisSettings", "StandardAnalyses", "analyse_corner",
           "headline_table", "standard_analyses"]
