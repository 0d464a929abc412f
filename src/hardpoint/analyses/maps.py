"""Alignment on a grid of wheel travel x rack travel, and guard responses at steered positions.

Each rack column of the grid is one batch sweep (:func:`hardpoint.kinematics.sweep.sweep_batch`
with that rack travel held), so every value is the one ``hardpoint sweep --rack-mm R`` gives
at that travel, with the same signs (``sweep.csv``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.common import increasing_grid
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import MAP_RACK_RANGE_MM, MAP_TRAVEL_RANGE_MM
from hardpoint.errors import InputError
from hardpoint.kinematics.sweep import sweep_batch
from hardpoint.names import STEERED_RESPONSES
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


MAP_METRICS: tuple[str, ...] = ("camber_deg", "toe_deg", "caster_deg", "kpi_deg",
                                "scrub_radius_mm", "trail_mm")
"""The alignment metrics of a travel x steer map."""

DEFAULT_MAP_TRAVEL_MM = np.linspace(*MAP_TRAVEL_RANGE_MM)
DEFAULT_MAP_RACK_MM = np.linspace(*MAP_RACK_RANGE_MM)


@by_value
@dataclass(frozen=True)
class SteerMap:
    """Alignment metrics on the travel x rack grid.

    Attributes
    ----------
    travel_mm : ndarray, shape (n_travel,)
    rack_mm : ndarray, shape (n_rack,)
    values : dict of str to ndarray
        Each metric of :data:`MAP_METRICS`, shape (n_designs, n_rack, n_travel), NaN where
        not solved.
    ok : ndarray of bool, shape (n_designs, n_rack, n_travel)
    failures : list of list of (str or None)
        ``failures[d][j]``: where and why design d fails in rack column j.
    name : str
    """

    travel_mm: FloatArray
    rack_mm: FloatArray
    values: dict[str, FloatArray]
    ok: npt.NDArray[np.bool_]
    failures: list[list[str | None]]
    name: str

    def first_failure(self, design: int = 0) -> str | None:
        """The failure of the rack column nearest straight ahead, or None."""
        order = np.argsort(np.abs(self.rack_mm), kind="stable")
        for j in map(int, order):
            if self.failures[design][j] is not None:
                return self.failures[design][j]
        return None

    def to_pandas(self, design: int = 0) -> pd.DataFrame:
        """Long table: one row per grid point (rack-major), with ``solved`` 1/0."""
        import pandas as pd

        rack, travel = np.meshgrid(self.rack_mm, self.travel_mm, indexing="ij")
        cols: dict[str, npt.ArrayLike] = {"travel_mm": travel.ravel(), "rack_mm": rack.ravel()}
        for m in MAP_METRICS:
            cols[m] = self.values[m][design].ravel()
        cols["solved"] = self.ok[design].ravel().astype(int)
        return pd.DataFrame(cols)


def _grid(values: npt.ArrayLike | None, default: FloatArray, key: str) -> FloatArray:
    return increasing_grid(values, default, "maps", key,
                           "must be at least two strictly increasing finite values, mm", least=2)


def steer_map(corner: Corner, travel_mm: npt.ArrayLike | None = None,
              rack_mm: npt.ArrayLike | None = None, points: npt.ArrayLike | None = None
              ) -> SteerMap:
    """Camber, toe, caster, KPI, scrub and trail on the travel x rack grid.

    Parameters
    ----------
    corner : Corner
    travel_mm, rack_mm : array_like, optional
        Strictly increasing grid lines, mm (default -120:120:49 and -60:60:25).
    points : array_like, shape (n_designs, 11, 3), optional
        A batch of designs (default the corner's own points).

    Returns
    -------
    SteerMap
        Points that cannot assemble are NaN and flagged; nothing is raised for them.
    """
    travel = _grid(travel_mm, DEFAULT_MAP_TRAVEL_MM, "travel_mm")
    rack = _grid(rack_mm, DEFAULT_MAP_RACK_MM, "rack_mm")
    pts = np.asarray(corner.points if points is None else points, dtype=np.float64)
    if pts.ndim == 2:
        pts = pts[None]
    n = pts.shape[0]
    values = {m: np.empty((n, rack.size, travel.size)) for m in MAP_METRICS}
    ok = np.empty((n, rack.size, travel.size), dtype=bool)
    failures: list[list[str | None]] = [[None] * rack.size for _ in range(n)]
    for j, r in enumerate(rack):
        sw = sweep_batch(corner, pts, travel, rack_mm=float(r), derivatives=False)
        for m in MAP_METRICS:
            values[m][:, j] = getattr(sw, m)
        ok[:, j] = sw.ok
        for d in range(n):
            failures[d][j] = sw.failure[d]
    return SteerMap(travel, rack, values, ok, failures, corner.name)


@dataclass(frozen=True)
class SteerGuards:
    """Where the guard responses are evaluated: rack +/- ``rack_mm`` (full lock both ways)
    at each wheel travel of ``travel_mm``.

    Attributes
    ----------
    rack_mm : float
        Full-lock rack travel, mm (> 0).
    travel_mm : tuple of float
        Wheel travels, mm (default the design position only).
    """

    rack_mm: float
    travel_mm: tuple[float, ...] = (0.0,)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rack_mm) and self.rack_mm > 0.0):
            raise InputError("steered", "rack_mm", self.rack_mm, "must be a finite number > 0")
        if not self.travel_mm or not all(np.isfinite(t) for t in self.travel_mm):
            raise InputError("steered", "travel_mm", self.travel_mm,
                             "must be a non-empty list of finite mm")


def steered_responses(corner: Corner, points: npt.ArrayLike | None,
                      guards: SteerGuards) -> tuple[dict[str, FloatArray], list[str | None]]:
    """The guard responses of :data:`hardpoint.names.STEERED_RESPONSES` for a batch.

    Each ``<metric>_lock_min/max`` is the smallest/largest value of the metric over the
    steered positions (rack -R and +R at every guard travel), in the metric's unit.

    Parameters
    ----------
    corner : Corner
        Wheel data and side; its points are the batch when ``points`` is None.
    points : array_like, shape (n_designs, 11, 3), optional
    guards : SteerGuards

    Returns
    -------
    (dict of str to ndarray (n_designs,), list of str or None)
        Responses (NaN for a design that cannot reach a steered position) and, per design,
        where and why it cannot.
    """
    travel = np.unique(np.asarray((0.0, *guards.travel_mm), dtype=np.float64))
    wanted = np.isin(travel, np.asarray(guards.travel_mm, dtype=np.float64))
    if travel.size < 2:  # sweep_batch needs two samples; the extra one is not used
        travel = np.array([0.0, 1e-3])
        wanted = np.array([True, False])
    rack = np.array([-guards.rack_mm, guards.rack_mm])
    grid = steer_map(corner, travel, rack, points)
    n = grid.ok.shape[0]
    out: dict[str, FloatArray] = {}
    bad: npt.NDArray[np.bool_] = ~np.all(grid.ok[:, :, wanted], axis=(1, 2))
    for name in STEERED_RESPONSES:
        metric, _, rest = name.partition("_lock_")
        metric = {"scrub": "scrub_radius_mm", "trail": "trail_mm", "camber": "camber_deg",
                  "toe": "toe_deg", "caster": "caster_deg", "kpi": "kpi_deg"}[metric]
        vals = grid.values[metric][:, :, wanted].reshape(n, -1)
        with np.errstate(invalid="ignore"):
            agg = vals.min(axis=1) if rest.startswith("min") else vals.max(axis=1)
        out[name] = np.where(bad, np.nan, agg)
    failures = [grid.first_failure(d) if bad[d] else None for d in range(n)]
    return out, failures


__all__ = ["MAP_METRICS", "SteerGuards", "SteerMap", "steer_map", "steered_responses"]
