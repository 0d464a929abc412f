"""Rates of one corner through its stroke: spring force, wheel and ride rate, natural
frequencies, and the static ride-height check.

Definitions (travel x jounce positive, mm; spring length L(x) from ``top_mount`` to
``lwr_strut_mount``):

* motion ratio ``MR(x) = -dL/dx`` (spring compression per unit wheel travel, as in
  ``sweep.csv``) and its slope ``dMR/dx = -d2L/dx2``, 1/mm;
* spring force ``F_s(x) = k max(0, L_free - L(x))``, N (compression positive; a coil spring
  seated on its perches cannot pull, so beyond its free length it carries nothing and the
  wheel rate is zero). Without a
  ``[vehicle] spring_free_length_mm`` the free length is *assumed* to be the one that makes
  the design position the static position: ``L_free = L(0) + m_s g / (k MR(0))``;
* wheel force ``F_w(x) = MR(x) F_s(x)``, N: the vertical force at the wheel centre that the
  spring balances (virtual work);
* wheel rate ``k_w(x) = dF_w/dx = k MR^2 + F_s dMR/dx``, N/mm: the spring rate through the
  motion ratio plus the geometric term of the spring force turning with the linkage (zero
  for an unloaded spring or a constant motion ratio);
* ride rate ``k_r = k_w k_t / (k_w + k_t)``, N/mm: wheel rate in series with the tyre's
  radial stiffness ``k_t``;
* natural frequencies of the two-mass corner (sprung ``m_s``, unsprung ``m_u``) about each
  travel: the roots of ``m_s m_u w^4 - (m_s (k_w + k_t) + m_u k_w) w^2 + k_w k_t = 0``, Hz.

The sprung mass of the corner is ``curb_mass_kg / wheel_count - unsprung_mass_kg`` and its
weight ``m_s g`` is what the spring carries at the static position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy.optimize import brentq

from hardpoint.analyses.common import increasing_grid, solve_corner
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner, Vehicle
from hardpoint.errors import KinematicsError
from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
from hardpoint.modes import two_mass_frequencies_hz
from hardpoint.names import POINT_INDEX
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


CURVATURE_STEP_MM = 0.05
"""Half-step of the central differences for the motion ratio and its slope, mm."""


@dataclass(frozen=True)
class SpringModel:
    """A linear coil spring between ``top_mount`` and ``lwr_strut_mount``.

    Attributes
    ----------
    stiffness_n_per_mm : float
        Spring rate along its axis, N/mm.
    design_length_mm : float
        Installed length at the design position, mm.
    free_length_mm : float
        Unloaded length, mm.
    free_length_assumed : bool
        True when the free length was not given and is the one that makes the design
        position static (see the module docstring).
    """

    stiffness_n_per_mm: float
    design_length_mm: float
    free_length_mm: float
    free_length_assumed: bool

    @property
    def design_force_n(self) -> float:
        """Spring force at the design position (the preload), N."""
        return float(self.force_n(self.design_length_mm))

    def compression_mm(self, length_mm: npt.ArrayLike) -> FloatArray:
        """Compression from the free length ``L_free - L`` (negative: longer than free), mm."""
        return self.free_length_mm - np.asarray(length_mm, dtype=np.float64)

    def force_n(self, length_mm: npt.ArrayLike) -> FloatArray:
        """Spring force ``k max(0, L_free - L)`` (compression +), N: a coil spring seated on
        its perches cannot pull, so it carries nothing beyond its free length."""
        return self.stiffness_n_per_mm * np.maximum(self.compression_mm(length_mm), 0.0)

    def energy_n_mm(self, length_mm: npt.ArrayLike) -> FloatArray:
        """Elastic energy ``k max(0, L_free - L)^2 / 2``, N mm."""
        compression = np.maximum(self.compression_mm(length_mm), 0.0)
        return np.asarray(0.5 * self.stiffness_n_per_mm * compression**2, dtype=np.float64)


def _spring_lengths(corner: Corner, travel: FloatArray) -> tuple[FloatArray, np.ndarray, str]:
    """Spring length at travel - H, travel, travel + H: shape (n, 3); ok (n,); failure."""
    h = CURVATURE_STEP_MM
    aug = np.stack([travel - h, travel, travel + h], axis=1).ravel()
    poses = solve_corner(corner, None, aug).mid
    top = corner.points[POINT_INDEX["top_mount"]]
    length = np.linalg.norm(poses.lwr_strut_mount[0] - top, axis=-1).reshape(-1, 3)
    z = poses.wheel_center[0, :, 2].reshape(-1, 3)
    ok = poses.ok[0].reshape(-1, 3).all(axis=1)
    return np.concatenate([length, z], axis=1), ok, poses.failure(0) or ""


def motion_ratio_and_slope(corner: Corner, travel_mm: npt.ArrayLike) -> tuple[
        FloatArray, FloatArray, FloatArray, np.ndarray, str]:
    """Spring length (mm), motion ratio (-) and its slope dMR/dx (1/mm) at each travel.

    Returns
    -------
    length_mm, motion_ratio, slope_per_mm : ndarray, shape (n,)
    ok : ndarray of bool, shape (n,)
    failure : str
        Where and why the corner fails ("" when it assembles everywhere).
    """
    travel = np.atleast_1d(np.asarray(travel_mm, dtype=np.float64))
    data, ok, failure = _spring_lengths(corner, travel)
    lm, l0, lp = data[:, 0], data[:, 1], data[:, 2]
    zm, z0, zp = data[:, 3], data[:, 4], data[:, 5]
    # non-uniform three-point differences in the achieved wheel-centre heights
    a, b = z0 - zm, zp - z0
    mr = -(lp * a * a - lm * b * b + l0 * (b * b - a * a)) / (a * b * (a + b))
    second = 2.0 * (lp * a + lm * b - l0 * (a + b)) / (a * b * (a + b))
    nan = ~ok
    return (np.where(nan, np.nan, l0), np.where(nan, np.nan, mr),
            np.where(nan, np.nan, -second), ok, failure)


def static_preload_n(vehicle: Vehicle, design_motion_ratio: npt.ArrayLike) -> FloatArray:
    """The spring force that carries the sprung mass at the design position,
    ``m_s g / MR(0)``, N, for each motion ratio given (-); infinite for a zero one."""
    with np.errstate(divide="ignore"):
        return np.asarray(vehicle.sprung_mass_kg * vehicle.gravity_m_s2
                          / np.asarray(design_motion_ratio, dtype=np.float64),
                          dtype=np.float64)


def spring_model(corner: Corner, design_motion_ratio: float | None = None) -> SpringModel:
    """The corner's spring: its rate, installed length and free length.

    Raises
    ------
    KinematicsError
        If the motion ratio at the design position is not positive (the spring would not
        carry the corner) and no free length is given.
    """
    v = corner.vehicle
    top = corner.points[POINT_INDEX["top_mount"]]
    design_length = float(np.linalg.norm(corner.points[POINT_INDEX["lwr_strut_mount"]] - top))
    k = v.spring_stiffness_n_per_mm
    if v.spring_free_length_mm is not None:
        return SpringModel(k, design_length, float(v.spring_free_length_mm), False)
    if design_motion_ratio is None:
        design_motion_ratio = float(motion_ratio_and_slope(corner, [0.0])[1][0])
    if not design_motion_ratio > 0.0:
        raise KinematicsError(f"{corner.name}: motion ratio at the design position is "
                              f"{design_motion_ratio:.4g}: the spring cannot carry the corner")
    preload = float(static_preload_n(v, design_motion_ratio))
    return SpringModel(k, design_length, design_length + preload / k, True)


@dataclass(frozen=True)
class StaticCheck:
    """The static ride-height check at the design position.

    Attributes
    ----------
    corner_load_n : float
        Weight of the corner's sprung mass ``m_s g``, N (what the spring must carry).
    required_spring_force_n : float
        Spring force that carries it at the design position, ``m_s g / MR(0)``, N.
    spring_force_n : float
        Spring force at the design position from the free length, N.
    free_length_mm, design_length_mm : float
        Spring free and installed length, mm.
    free_length_assumed : bool
        True when the free length was not given (then the design position is static by
        construction and ``static_travel_mm`` is 0).
    static_travel_mm : float
        Wheel travel at which the spring carries the load (jounce +): the ride-height error
        of the design position, mm; NaN with ``note`` when not inside the stroke.
    spring_unloaded_travel_mm : float
        Rebound travel at which the spring reaches its free length (it cannot pull
        further), mm; NaN when it stays loaded over the whole stroke.
    note : str
        Plain-language outcome.
    """

    corner_load_n: float
    required_spring_force_n: float
    spring_force_n: float
    free_length_mm: float
    design_length_mm: float
    free_length_assumed: bool
    static_travel_mm: float
    spring_unloaded_travel_mm: float
    note: str


@by_value
@dataclass(frozen=True)
class Rates:
    """Rates of one corner against wheel travel (every array of shape (n_travel,)).

    See the module docstring for definitions; units are in the names.
    """

    travel_mm: FloatArray
    spring_length_mm: FloatArray
    motion_ratio: FloatArray
    motion_ratio_slope_per_mm: FloatArray
    spring_force_n: FloatArray
    wheel_force_n: FloatArray
    wheel_rate_n_per_mm: FloatArray
    ride_rate_n_per_mm: FloatArray
    body_frequency_hz: FloatArray
    wheel_hop_frequency_hz: FloatArray
    static: StaticCheck
    spring: SpringModel
    name: str

    COLUMNS = ("travel_mm", "spring_length_mm", "motion_ratio", "motion_ratio_slope_per_mm",
               "spring_force_n", "wheel_force_n", "wheel_rate_n_per_mm", "ride_rate_n_per_mm",
               "body_frequency_hz", "wheel_hop_frequency_hz")

    def columns(self) -> dict[str, FloatArray]:
        """Columns of ``rates.csv`` in order."""
        return {c: getattr(self, c) for c in self.COLUMNS}

    def to_pandas(self) -> pd.DataFrame:
        """One row per travel point."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def at_design(self, name: str) -> float:
        """A column's value at the design position (travel 0, interpolated), in its unit."""
        return float(np.interp(0.0, self.travel_mm, getattr(self, name)))


def _check_travel(travel_mm: npt.ArrayLike | None) -> FloatArray:
    return increasing_grid(travel_mm, DEFAULT_TRAVEL_MM, "rates", "travel_mm",
                           "must be strictly increasing finite mm containing 0 (the design)",
                           least=2, also=lambda travel: bool(travel[0] <= 0.0 <= travel[-1]))


def _wheel_force_at(corner: Corner, spring: SpringModel, x: float) -> float:
    length, mr, _, ok, failure = motion_ratio_and_slope(corner, [x])
    if not ok[0]:
        raise KinematicsError(f"{corner.name}: {failure}")
    return float(mr[0] * spring.force_n(length[0]))


def static_check(corner: Corner, spring: SpringModel, travel: FloatArray,
                 wheel_force: FloatArray, spring_length: FloatArray) -> StaticCheck:
    """The static ride-height check (see :class:`StaticCheck`)."""
    v = corner.vehicle
    load = v.sprung_mass_kg * v.gravity_m_s2
    mr0 = float(motion_ratio_and_slope(corner, [0.0])[1][0])
    required = float(static_preload_n(v, mr0))
    excess = wheel_force - load
    static = math.nan
    note = ""
    if spring.free_length_assumed:
        static = 0.0
        note = (f"free length assumed {spring.free_length_mm:.2f} mm (installed "
                f"{spring.design_length_mm:.2f} mm + preload {required:.1f} N / "
                f"{spring.stiffness_n_per_mm:g} N/mm): the design position is static")
    else:
        sign = np.sign(excess)
        cross = np.flatnonzero(np.isfinite(excess[:-1]) & np.isfinite(excess[1:])
                               & (sign[:-1] * sign[1:] <= 0.0))
        if cross.size:
            j = int(cross[np.argmin(np.abs(travel[cross]))])
            lo, hi = float(travel[j]), float(travel[j + 1])
            if excess[j] == 0.0:
                static = lo
            else:
                static = brentq(lambda x: _wheel_force_at(corner, spring, x) - load, lo, hi,
                                xtol=1e-9)
            note = (f"with the given free length {spring.free_length_mm:.2f} mm the corner "
                    f"settles at travel {static:+.2f} mm (0 = design ride height)")
        else:
            beyond = "jounce" if np.nanmax(excess) < 0.0 else "rebound"
            note = (f"the spring cannot carry the corner load {load:.1f} N inside the stroke: "
                    f"the corner would settle beyond maximum {beyond}")
    unloaded = math.nan
    comp = spring.compression_mm(spring_length)
    cross = np.flatnonzero((comp[:-1] > 0.0) != (comp[1:] > 0.0))
    if cross.size:
        j = int(cross[np.argmin(np.abs(travel[cross]))])

        def compression_at(x: float) -> float:
            length = motion_ratio_and_slope(corner, [x])[0][0]
            return float(spring.compression_mm(length))

        unloaded = float(brentq(compression_at, float(travel[j]), float(travel[j + 1]),
                                xtol=1e-9))
        note += (f"; the spring reaches its free length (unseats) at travel {unloaded:+.2f} mm "
                 "and carries nothing beyond it")
    return StaticCheck(load, required, spring.design_force_n, spring.free_length_mm,
                       spring.design_length_mm, spring.free_length_assumed, float(static),
                       unloaded, note)


def rates(corner: Corner, travel_mm: npt.ArrayLike | None = None) -> Rates:
    """Wheel and ride rate, natural frequencies and the static check through the stroke.

    Parameters
    ----------
    corner : Corner
    travel_mm : array_like, shape (n,), optional
        Strictly increasing wheel travel containing 0, mm (default +/-120 mm, 241 points).

    Raises
    ------
    KinematicsError
        If the corner cannot assemble somewhere in the stroke.
    """
    travel = _check_travel(travel_mm)
    length, mr, slope, ok, failure = motion_ratio_and_slope(corner, travel)
    if not ok.all():
        raise KinematicsError(f"{corner.name}: {failure}")
    mr0 = float(np.interp(0.0, travel, mr)) if 0.0 not in travel else float(
        mr[np.flatnonzero(travel == 0.0)[0]])
    spring = spring_model(corner, mr0)
    k = spring.stiffness_n_per_mm
    fs = spring.force_n(length)
    fw = mr * fs
    seated = spring.compression_mm(length) >= -1e-9  # at the free length: the jounce side
    kw = np.where(seated, k * mr * mr + fs * slope, 0.0)
    kt = corner.tyre.radial_stiffness_n_per_m * 1e-3
    with np.errstate(invalid="ignore", divide="ignore"):
        kr = kw * kt / (kw + kt)
    v = corner.vehicle
    body, hop = two_mass_frequencies_hz(kw * 1e3, kt * 1e3, v.sprung_mass_kg, v.unsprung_mass_kg)
    return Rates(travel, length, mr, slope, fs, fw, kw, kr, body, hop,
                 static_check(corner, spring, travel, fw, length), spring, corner.name)


__all__ = ["Rates", "SpringModel", "StaticCheck", "motion_ratio_and_slope", "rates",
           "spring_model", "static_preload_n", "two_mass_frequencies_hz"]
