"""Body roll of the symmetric axle built from a corner and its mirror (opposite wheel travel).

The model
---------
The body is held; the left wheel travels by ``-s`` and the right wheel (the mirror image of
the left corner) by ``+s``. The ground is the plane, normal to the body's x-z plane, that
touches both loaded wheel circles; the **roll angle** phi is the angle of that plane from the
body's y axis, positive when the body's right side is nearer the ground (right side down,
the roll of a left-hand turn; ISO 8855's sense). For each requested phi the travel ``s`` is
found (secant iteration, 1e-9 mm on the tangency), each pose by the batch kernel.

Quantities (per roll angle)
---------------------------
* ``left_travel_mm = -s``, ``right_travel_mm = +s``: wheel-centre travel, jounce +.
* camber relative to the body (as in ``sweep.csv``) and to the ground: ``-asin(s . n)``
  with ``s`` the outboard spin axis and ``n`` the ground normal; top outboard + on each
  side. Toe (toe-in +) of each wheel: its change with roll is the roll steer.
* ``track_mm``: distance between the two contact points along the ground; ``track_change_mm``
  its change from the design position.
* roll centre: each wheel's lateral-force line passes through its contact point,
  perpendicular (front view) to the velocity of the knuckle point at the contact under
  that wheel's travel: a force along it does no work on the suspension, so it passes
  through the wheel's front-view instant centre. The roll centre is where the two lines
  meet; ``roll_center_height_mm`` is its distance above the ground (along the normal) and
  ``roll_center_y_mm`` its lateral position in the body frame (right +, 0 = centreline).
* ``roll_moment_n_m``: the moment M = dU/dphi of the two springs (elastic energy U, the
  preload of :func:`hardpoint.analyses.rates.spring_model` included) resisting the roll;
  ``roll_stiffness_n_m_per_deg = dM/dphi`` (central difference of M over +/- 0.05 deg, M
  itself exact). At phi = 0 it equals ``k_w T_eff^2 / 2`` with ``T_eff = 2 ds/dphi``, the
  textbook ``k_w T^2 / 2`` of the wheel rate and the track.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.common import (
    MAX_ITER,
    PoseTriplet,
    contact_on_ground,
    design_contact_point,
    dot,
    first_failure,
    ground_normal,
    increasing_grid,
    mirror,
    solve_corner,
    take,
)
from hardpoint.analyses.rates import SpringModel, spring_model
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import ROLL_RANGE_DEG
from hardpoint.errors import KinematicsError
from hardpoint.kinematics import alignment
from hardpoint.kinematics.solver import FAIL_UNREACHED, OK
from hardpoint.names import POINT_INDEX
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


DEFAULT_ROLL_DEG = np.linspace(*ROLL_RANGE_DEG)
"""Default roll angles, deg."""

ROLL_STEP_DEG = 0.05
"""Half-step of the central difference of the roll moment (roll stiffness), deg."""

TANGENCY_TOL_MM = 1e-9
"""Tolerance of the ground's tangency to both wheels, mm."""

_NOT_CONVERGED = 99  # status of a roll angle whose tangency did not converge

COLUMNS: tuple[str, ...] = (
    "roll_deg", "left_travel_mm", "right_travel_mm",
    "left_camber_body_deg", "right_camber_body_deg",
    "left_camber_ground_deg", "right_camber_ground_deg",
    "left_toe_deg", "right_toe_deg",
    "track_mm", "track_change_mm",
    "roll_center_height_mm", "roll_center_y_mm",
    "roll_moment_n_m", "roll_stiffness_n_m_per_deg",
)
"""Columns of ``roll.csv``, in order."""


@by_value
@dataclass(frozen=True)
class Roll:
    """Roll analysis of one corner's axle; every column of :data:`COLUMNS` is an attribute of
    shape (n_roll,), NaN where ``ok`` is False.

    Attributes
    ----------
    ok : ndarray of bool, shape (n_roll,)
    failure : str or None
        Where and why the axle cannot reach a roll angle (the one nearest zero).
    coefficients : dict of str to float
        Slopes at zero roll: ``roll_camber_ground_deg_per_deg`` (left wheel, camber to the
        ground per degree of roll), ``roll_camber_body_deg_per_deg``,
        ``roll_steer_deg_per_deg`` (left toe per degree), ``roll_center_migration_mm_per_deg``
        (lateral), and the values ``roll_center_height_mm`` and
        ``roll_stiffness_n_m_per_deg`` at zero roll.
    name : str
    """

    roll_deg: FloatArray
    left_travel_mm: FloatArray
    right_travel_mm: FloatArray
    left_camber_body_deg: FloatArray
    right_camber_body_deg: FloatArray
    left_camber_ground_deg: FloatArray
    right_camber_ground_deg: FloatArray
    left_toe_deg: FloatArray
    right_toe_deg: FloatArray
    track_mm: FloatArray
    track_change_mm: FloatArray
    roll_center_height_mm: FloatArray
    roll_center_y_mm: FloatArray
    roll_moment_n_m: FloatArray
    roll_stiffness_n_m_per_deg: FloatArray
    ok: npt.NDArray[np.bool_]
    failure: str | None
    coefficients: dict[str, float]
    name: str

    def columns(self) -> dict[str, FloatArray]:
        """Columns of ``roll.csv`` in order."""
        return {c: getattr(self, c) for c in COLUMNS}

    def to_pandas(self) -> pd.DataFrame:
        """One row per roll angle."""
        import pandas as pd

        return pd.DataFrame(self.columns())


def _check_roll(roll_deg: npt.ArrayLike | None) -> FloatArray:
    return increasing_grid(roll_deg, DEFAULT_ROLL_DEG, "roll", "roll_deg",
                           "must be strictly increasing finite angles within (-45, 45) deg",
                           also=lambda roll: bool(np.all(np.abs(roll) < 45.0)))


class _Axle:
    """Poses of the left wheel at -s and the mirrored right wheel at +s."""

    def __init__(self, corner: Corner) -> None:
        self.corner = corner
        self.radius = corner.wheel.loaded_radius_mm

    def solve(self, s: FloatArray, *, triplet: bool) -> tuple[PoseTriplet, PoseTriplet]:
        """Left poses at travel -s and left poses at +s (to be mirrored), shape (1, n)."""
        travel = np.concatenate([-s, s])
        order = np.argsort(travel, kind="stable")
        sol = solve_corner(self.corner, None, travel[order], triplet=triplet)
        back = np.empty_like(order)
        back[order] = np.arange(order.size)
        n = s.size
        def part(idx: np.ndarray) -> PoseTriplet:
            return PoseTriplet(take(sol.mid, idx), take(sol.minus, idx), take(sol.plus, idx),
                               sol.ok[:, idx], sol.status[:, idx])

        return part(back[:n]), part(back[n:])

    def contacts(self, left: PoseTriplet, right: PoseTriplet,
                 normal: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Contact points and outboard spin axes of the left and right wheel, (n, 3)."""
        sl = left.mid.spin_axis[0]
        sr = mirror(right.mid.spin_axis[0])
        cl = contact_on_ground(left.mid.wheel_center[0], sl, self.radius, normal)
        cr = contact_on_ground(mirror(right.mid.wheel_center[0]), sr, self.radius, normal)
        return cl, cr, sl, sr

    def tangency(self, s: FloatArray, normal: FloatArray) -> tuple[FloatArray, np.ndarray,
                                                                   np.ndarray]:
        """n . (C_R - C_L) for each s: zero when the ground touches both wheels."""
        left, right = self.solve(s, triplet=False)
        cl, cr, _, _ = self.contacts(left, right, normal)
        ok = left.ok[0] & right.ok[0]
        status = np.where(left.status[0] != OK, left.status[0], right.status[0])
        return np.where(ok, dot(normal, cr - cl), np.nan), ok, status


def _solve_travel(axle: _Axle, roll_rad: FloatArray, half_track: float) -> tuple[
        FloatArray, np.ndarray, np.ndarray]:
    """Travel s of each roll angle (secant on the tangency); converged and kernel status."""
    normal = ground_normal(roll_rad)
    s_prev = half_track * np.tan(roll_rad)
    f_prev, ok_prev, status = axle.tangency(s_prev, normal)
    failed = ~ok_prev
    conv = ~failed & (np.abs(f_prev) <= TANGENCY_TOL_MM)
    s_best = s_prev.copy()
    s_cur = s_prev + 1e-3
    f_cur, ok_cur, st_cur = axle.tangency(np.where(failed | conv, 0.0, s_cur), normal)
    for _ in range(MAX_ITER):
        newly = ~failed & ~conv & ~ok_cur
        status = np.where(newly, st_cur, status)
        failed |= newly
        hit = ~failed & ~conv & (np.abs(f_cur) <= TANGENCY_TOL_MM)
        s_best = np.where(hit, s_cur, s_best)
        conv |= hit
        active = ~failed & ~conv
        if not active.any():
            break
        denom = np.where(active, f_cur - f_prev, 1.0)
        stuck = active & (denom == 0.0)
        failed |= stuck
        status = np.where(stuck, _NOT_CONVERGED, status)
        active &= ~stuck
        step = np.where(active, -f_cur * (s_cur - s_prev) / np.where(denom == 0.0, 1.0, denom),
                        0.0)
        s_prev = np.where(active, s_cur, s_prev)
        f_prev = np.where(active, f_cur, f_prev)
        s_cur = np.where(active, s_cur + step, s_cur)
        f_cur, ok_cur, st_cur = axle.tangency(np.where(active, s_cur, 0.0), normal)
        ok_cur = ok_cur | ~active
    left = ~failed & ~conv
    status = np.where(left, _NOT_CONVERGED, status)
    failed |= left
    status = np.where(failed & (status == OK), FAIL_UNREACHED, status)
    return s_best, conv, status.astype(np.int8)


def _line_intersection(p1: FloatArray, d1: FloatArray, p2: FloatArray,
                       d2: FloatArray) -> FloatArray:
    """Front-view (y, z) intersection of the lines p1 + a d1 and p2 + b d2, (n, 2)."""
    det = d1[:, 0] * (-d2[:, 1]) - d1[:, 1] * (-d2[:, 0])
    rhs = p2 - p1
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (rhs[:, 0] * (-d2[:, 1]) - rhs[:, 1] * (-d2[:, 0])) / det
    return p1 + a[:, None] * d1


def _evaluate(axle: _Axle, roll_rad: FloatArray, s: FloatArray, spring: SpringModel,
              design_track: float) -> dict[str, FloatArray]:
    corner = axle.corner
    normal = ground_normal(roll_rad)
    left, right = axle.solve(s, triplet=True)
    cl, cr, sl, sr = axle.contacts(left, right, normal)
    # velocities of the knuckle points at the contacts; the right one through its mirror
    vl = left.velocity(cl[None])[0]
    vr = mirror(right.velocity(mirror(cr)[None])[0])
    # lateral-force lines: through C, perpendicular (front view) to C's velocity
    dl = np.stack([-vl[:, 2], vl[:, 1]], axis=1)
    dr = np.stack([-vr[:, 2], vr[:, 1]], axis=1)
    rc = _line_intersection(cl[:, 1:], dl, cr[:, 1:], dr)
    rc3 = np.stack([np.zeros(rc.shape[0]), rc[:, 0], rc[:, 1]], axis=1)
    along = np.stack([np.zeros_like(roll_rad), np.cos(roll_rad), np.sin(roll_rad)], axis=1)
    track = dot(cr - cl, along)
    # springs: wheel force F_w = MR F_s at each wheel; M = dU/dphi = F_w,R ds/dphi - F_w,L ds/dphi
    top = corner.points[POINT_INDEX["top_mount"]]

    def spring_state(p: PoseTriplet) -> tuple[FloatArray, FloatArray]:
        lm = np.linalg.norm(p.minus.lwr_strut_mount[0] - top, axis=-1)
        lp = np.linalg.norm(p.plus.lwr_strut_mount[0] - top, axis=-1)
        length = np.linalg.norm(p.mid.lwr_strut_mount[0] - top, axis=-1)
        dz = p.plus.wheel_center[0, :, 2] - p.minus.wheel_center[0, :, 2]
        return length, -(lp - lm) / dz

    len_l, mr_l = spring_state(left)
    len_r, mr_r = spring_state(right)
    fw_l = mr_l * spring.force_n(len_l)
    fw_r = mr_r * spring.force_n(len_r)
    # ds/dphi by implicit differentiation of the tangency n . (C_R(s) - C_L(-s)) = 0
    # (envelope theorem: the lowest point moves like the knuckle point there)
    dn = np.stack([np.zeros_like(roll_rad), -np.cos(roll_rad), -np.sin(roll_rad)], axis=1)
    ds_dphi = -dot(dn, cr - cl) / (dot(normal, vr) + dot(normal, vl))
    moment = (fw_r - fw_l) * ds_dphi * 1e-3  # N mm / rad -> N m / rad
    ok = left.ok[0] & right.ok[0]
    return {
        "left_travel_mm": -s,
        "right_travel_mm": s,
        "left_camber_body_deg": alignment.camber_deg(sl),
        "right_camber_body_deg": alignment.camber_deg(sr),
        "left_camber_ground_deg": np.degrees(-np.arcsin(np.clip(dot(sl, normal), -1, 1))),
        "right_camber_ground_deg": np.degrees(-np.arcsin(np.clip(dot(sr, normal), -1, 1))),
        "left_toe_deg": alignment.toe_deg(sl, 1.0),
        "right_toe_deg": alignment.toe_deg(sr, -1.0),
        "track_mm": track,
        "track_change_mm": track - design_track,
        "roll_center_height_mm": dot(rc3 - cl, normal),
        "roll_center_y_mm": rc3[:, 1],
        "roll_moment_n_m": moment,
        "_ok": ok.astype(float),
        "_status": np.where(left.status[0] != OK, left.status[0], right.status[0]).astype(float),
    }


def _solve_all(corner: Corner, roll: FloatArray) -> tuple[dict[str, FloatArray], np.ndarray,
                                                          np.ndarray, FloatArray]:
    axle = _Axle(corner)
    c0 = design_contact_point(corner)
    design_track = 2.0 * abs(float(c0[1]))
    rad = np.radians(roll)
    s, converged, status = _solve_travel(axle, rad, 0.5 * design_track)
    spring = spring_model(corner)
    values = _evaluate(axle, rad, np.where(converged, s, 0.0), spring, design_track)
    ok = converged & (values.pop("_ok") > 0.5)
    kernel_status = values.pop("_status").astype(np.int8)
    status = np.where(converged, kernel_status, status).astype(np.int8)
    return values, ok, status, s


def roll_analysis(corner: Corner, roll_deg: npt.ArrayLike | None = None) -> Roll:
    """Roll the symmetric axle of ``corner`` through ``roll_deg`` (see the module docstring).

    Parameters
    ----------
    corner : Corner
        The left corner; the right one is its mirror image.
    roll_deg : array_like, shape (n,), optional
        Strictly increasing roll angles, deg, right side down + (default -6:6:121).

    Returns
    -------
    Roll
        Angles the axle cannot reach are NaN, with ``failure`` naming the nearest one.
    """
    roll = _check_roll(roll_deg)
    h = ROLL_STEP_DEG
    aug = np.stack([roll - h, roll, roll + h], axis=1).ravel()
    values, ok_all, status_all, s_all = _solve_all(corner, aug)
    idx = np.arange(roll.size) * 3
    ok = ok_all[idx] & ok_all[idx + 1] & ok_all[idx + 2]
    # M at phi -/+ h gives the roll stiffness; every other column at phi
    moment = values["roll_moment_n_m"]
    stiffness = (moment[idx + 2] - moment[idx]) / np.radians(2.0 * h) * math.pi / 180.0
    out = {name: np.where(ok, values[name][idx + 1], np.nan) for name in values}
    out["roll_stiffness_n_m_per_deg"] = np.where(ok, stiffness, np.nan)
    status = np.where(ok, OK, np.where(status_all[idx + 1] != OK, status_all[idx + 1],
                                       np.where(status_all[idx] != OK, status_all[idx],
                                                status_all[idx + 2]))).astype(np.int8)
    status = np.where(~ok & (status == OK), FAIL_UNREACHED, status).astype(np.int8)
    labels = [f"roll {r:+.3f} deg (tried left travel {-t:+.3f} mm, right {t:+.3f} mm)"
              for r, t in zip(roll, s_all[idx + 1], strict=True)]
    failure = first_failure(status, labels, np.abs(roll), {
        _NOT_CONVERGED: "no ground plane touches both wheels (the roll solve did not converge)"}
    ) if not ok.all() else None
    return Roll(roll_deg=roll, **out, ok=ok, failure=failure,
                coefficients=roll_coefficients(corner), name=corner.name)


def roll_coefficients(corner: Corner) -> dict[str, float]:
    """Slopes and values at zero roll (see :attr:`Roll.coefficients`).

    Raises
    ------
    KinematicsError
        If the axle cannot roll by +/- :data:`ROLL_STEP_DEG` about the design position.
    """
    h = ROLL_STEP_DEG
    aug = np.array([-2 * h, -h, 0.0, h, 2 * h])
    values, ok, _, _ = _solve_all(corner, aug)
    if not ok.all():
        raise KinematicsError(f"{corner.name}: the axle cannot roll by {2 * h} deg about the "
                              "design position")

    def slope(name: str) -> float:
        return float((values[name][3] - values[name][1]) / (2.0 * h))

    stiffness = (values["roll_moment_n_m"][3] - values["roll_moment_n_m"][1]) / np.radians(
        2.0 * h) * math.pi / 180.0
    return {
        "roll_camber_ground_deg_per_deg": slope("left_camber_ground_deg"),
        "roll_camber_body_deg_per_deg": slope("left_camber_body_deg"),
        "roll_steer_deg_per_deg": slope("left_toe_deg"),
        "roll_center_migration_mm_per_deg": slope("roll_center_y_mm"),
        "roll_center_height_mm": float(values["roll_center_height_mm"][2]),
        "roll_stiffness_n_m_per_deg": float(stiffness),
    }


__all__ = ["COLUMNS", "DEFAULT_ROLL_DEG", "Roll", "roll_analysis", "roll_coefficients"]
