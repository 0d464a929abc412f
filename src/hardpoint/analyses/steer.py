"""Steering of the symmetric axle: road-wheel angles against rack travel, Ackermann,
steering ratio, scrub and trail at lock, and steering-axis jacking.

Definitions
-----------
* rack travel: both tie-rod inner points move along +y (to the right) by ``rack_mm``; the
  right corner is the mirror image of the left one. The wheel travel is held at
  ``travel_mm`` (wheel-centre height fixed to the body) unless stated.
* road-wheel angle (``left_steer_deg``, ``right_steer_deg``): the heading of the wheel's
  ground-plane direction from straight ahead (-x), positive to the left (a left turn, the
  sense of ISO 8855), static toe included (left wheel: -toe; right wheel: +toe).
* Ackermann: with the rear axle line ``wheelbase_mm`` behind the design contact points, the
  outer wheel's axis (its ground-plane perpendicular through its contact point) meets it at
  the turn centre O; the ideal inner angle is the one whose axis also passes through O.
  ``ackermann_pct = 100 (inner - outer) / (ideal inner - outer)``: 100 % is true Ackermann,
  0 % parallel steer, negative anti-Ackermann. Undefined (blank) straight ahead.
* ``steer_gain_deg_per_mm``: d(mean road-wheel angle)/d(rack); ``steering_ratio``: steering-
  wheel angle per mean road-wheel angle, ``(360 / rack_travel_per_rev_mm) / gain`` (only
  when ``[vehicle] rack_travel_per_rev_mm`` is given).
* camber, toe, caster, KPI, scrub radius and trail of each wheel with its own sign
  conventions (as ``sweep.csv``), at every rack position.
* steering-axis jacking at fixed suspension: the lower arm is held at its angle of the
  straight-ahead pose and the wheel steered; ``*_wheel_center_lift_mm`` is the wheel centre's
  height change (up +) and ``*_jacking_mm`` the body rise a wheel standing on the ground
  would cause (minus the contact point's height change).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.common import (
    MAX_ITER,
    design_contact_point,
    first_failure,
    increasing_grid,
    require_vehicle,
    solve_corner,
    take,
)
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import RACK_RANGE_MM
from hardpoint.errors import InputError
from hardpoint.kinematics import alignment
from hardpoint.kinematics.solver import FAIL_UNREACHED, OK, Poses
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


DEFAULT_RACK_MM = np.linspace(*RACK_RANGE_MM)
"""Default rack travel, mm."""

RACK_STEP_MM = 0.01
"""Half-step in rack travel of the central difference of the steer gain, mm."""

ANGLE_TOL_DEG = 1e-10
_ARM_NOT_HELD = 98  # status: the jacking solve (lower arm at its straight-ahead angle) failed

SIDE_METRICS: tuple[str, ...] = ("steer_deg", "toe_deg", "camber_deg", "caster_deg", "kpi_deg",
                                 "scrub_radius_mm", "trail_mm", "wheel_center_lift_mm",
                                 "jacking_mm")
"""Per-wheel columns; ``steer.csv`` has ``left_<m>`` and ``right_<m>`` of each."""


@by_value
@dataclass(frozen=True)
class WheelSteer:
    """One wheel's columns of :data:`SIDE_METRICS`, each of shape (n_rack,)."""

    steer_deg: FloatArray
    toe_deg: FloatArray
    camber_deg: FloatArray
    caster_deg: FloatArray
    kpi_deg: FloatArray
    scrub_radius_mm: FloatArray
    trail_mm: FloatArray
    wheel_center_lift_mm: FloatArray
    jacking_mm: FloatArray
    contact: FloatArray  # (n_rack, 3), body frame


@by_value
@dataclass(frozen=True)
class Steer:
    """Steering analysis of one corner's axle.

    Attributes
    ----------
    rack_mm : ndarray, shape (n,)
    travel_mm : float
        Wheel travel held, mm.
    left, right : WheelSteer
    mean_steer_deg, ackermann_pct, steer_gain_deg_per_mm : ndarray, shape (n,)
    steering_ratio : ndarray or None
        None without ``[vehicle] rack_travel_per_rev_mm``.
    ok : ndarray of bool, shape (n,)
    failure : str or None
        The rack position nearest straight ahead where a wheel cannot be steered, and why.
    name : str
    """

    rack_mm: FloatArray
    travel_mm: float
    left: WheelSteer
    right: WheelSteer
    mean_steer_deg: FloatArray
    ackermann_pct: FloatArray
    steer_gain_deg_per_mm: FloatArray
    steering_ratio: FloatArray | None
    ok: npt.NDArray[np.bool_]
    failure: str | None
    name: str

    def columns(self) -> dict[str, FloatArray]:
        """Columns of ``steer.csv`` in order."""
        cols: dict[str, FloatArray] = {"rack_mm": self.rack_mm}
        cols["left_steer_deg"] = self.left.steer_deg
        cols["right_steer_deg"] = self.right.steer_deg
        cols["mean_steer_deg"] = self.mean_steer_deg
        cols["ackermann_pct"] = self.ackermann_pct
        cols["steer_gain_deg_per_mm"] = self.steer_gain_deg_per_mm
        if self.steering_ratio is not None:
            cols["steering_ratio"] = self.steering_ratio
        for side, wheel in (("left", self.left), ("right", self.right)):
            for m in SIDE_METRICS[1:]:
                cols[f"{side}_{m}"] = getattr(wheel, m)
        return cols

    def to_pandas(self) -> pd.DataFrame:
        """One row per rack position."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def at_lock(self) -> dict[str, dict[str, float]]:
        """Values of every column at the two ends of the solved rack range:
        ``{"min_rack": {...}, "max_rack": {...}}``."""
        idx = np.flatnonzero(self.ok)
        out: dict[str, dict[str, float]] = {}
        if idx.size == 0:
            return out
        for key, i in (("min_rack", idx[0]), ("max_rack", idx[-1])):
            out[key] = {name: float(col[i]) for name, col in self.columns().items()}
        return out


def _check(rack_mm: npt.ArrayLike | None, travel_mm: float) -> FloatArray:
    rack = increasing_grid(rack_mm, DEFAULT_RACK_MM, "steer", "rack_mm",
                           "must be at least two strictly increasing finite values, mm", least=2)
    if not np.isfinite(travel_mm):
        raise InputError("steer", "travel_mm", travel_mm, "must be finite")
    return rack


def heading_deg(spin_axis: FloatArray, side: float) -> FloatArray:
    """Road-wheel angle of the wheel heading from -x, left +, deg (static toe included)."""
    forward, _ = alignment.ground_directions(spin_axis, side)
    return np.degrees(np.arctan2(-forward[..., 1], -forward[..., 0]))


def _wheel(corner: Corner, poses: Poses, lift: FloatArray, jacking: FloatArray) -> WheelSteer:
    side = corner.side_sign
    lo, uo, s = poses.lca_outer[0], poses.uca_outer[0], poses.spin_axis[0]
    contact = alignment.contact_point(poses.wheel_center[0], s, corner.wheel.loaded_radius_mm)
    scrub, trail = alignment.scrub_and_trail_mm(lo, uo, contact, s, side)
    return WheelSteer(
        steer_deg=heading_deg(s, side), toe_deg=alignment.toe_deg(s, side),
        camber_deg=alignment.camber_deg(s), caster_deg=alignment.caster_deg(lo, uo),
        kpi_deg=alignment.kpi_deg(lo, uo, side), scrub_radius_mm=scrub, trail_mm=trail,
        wheel_center_lift_mm=lift, jacking_mm=jacking, contact=contact)


def _fixed_arm(corner: Corner, rack: FloatArray, travel: float) -> tuple[
        FloatArray, FloatArray, np.ndarray]:
    """Wheel-centre lift and body jacking with the lower arm held at its straight-ahead
    angle, at every rack position (secant on the travel), and where it was solved."""
    radius = corner.wheel.loaded_radius_mm
    base = solve_corner(corner, None, np.array([travel]), np.array([0.0])).mid
    theta0 = float(base.lower_arm_angle_deg[0, 0])
    z0 = alignment.contact_point(base.wheel_center[0], base.spin_axis[0], radius)[0, 2]

    def arm_error(t: FloatArray) -> FloatArray:
        return np.asarray(solve_corner(corner, None, t, rack).mid.lower_arm_angle_deg[0] - theta0,
                          dtype=np.float64)

    t_prev = np.full(rack.size, travel)
    f_prev = arm_error(t_prev)
    failed = ~np.isfinite(f_prev)
    conv = ~failed & (np.abs(f_prev) <= ANGLE_TOL_DEG)
    best = t_prev.copy()
    t_cur = t_prev + 0.1
    for _ in range(MAX_ITER):
        active = ~failed & ~conv
        if not active.any():
            break
        f_cur = arm_error(np.where(active, t_cur, best))
        failed |= active & ~np.isfinite(f_cur)
        hit = active & ~failed & (np.abs(f_cur) <= ANGLE_TOL_DEG)
        best = np.where(hit, t_cur, best)
        conv |= hit
        active &= ~failed & ~conv
        denom = np.where(active, f_cur - f_prev, 1.0)
        failed |= active & (denom == 0.0)
        active &= denom != 0.0
        step = np.where(active, -f_cur * (t_cur - t_prev) / np.where(denom == 0, 1, denom), 0.0)
        t_prev = np.where(active, t_cur, t_prev)
        f_prev = np.where(active, f_cur, f_prev)
        t_cur = np.where(active, t_cur + step, t_cur)
    p = solve_corner(corner, None, best, rack).mid
    ok = p.ok[0] & conv
    contact = alignment.contact_point(p.wheel_center[0], p.spin_axis[0], radius)
    return best - travel, -(contact[:, 2] - z0), ok


def steer_analysis(corner: Corner, rack_mm: npt.ArrayLike | None = None, *,
                   travel_mm: float = 0.0, source: str | None = None) -> Steer:
    """Steer the symmetric axle of ``corner`` through ``rack_mm`` at wheel travel ``travel_mm``.

    Parameters
    ----------
    corner : Corner
        The left corner; needs ``[vehicle] wheelbase_mm`` (Ackermann).
    rack_mm : array_like, shape (n,), optional
        Strictly increasing rack travel, mm (default -60:60:121).
    travel_mm : float
        Wheel travel held while steering, mm.
    source : str, optional
        File to name in the error for a missing key.

    Returns
    -------
    Steer
        Rack positions a wheel cannot reach are NaN, with ``failure`` naming the nearest.
    """
    rack = _check(rack_mm, travel_mm)
    require_vehicle(corner, "steer", source)
    wheelbase = float(corner.vehicle.wheelbase_mm)  # type: ignore[arg-type]
    h = RACK_STEP_MM
    aug_r = np.stack([rack - h, rack, rack + h], axis=1).ravel()
    aug_t = np.full(aug_r.size, float(travel_mm))
    wheels: dict[str, WheelSteer] = {}
    headings: dict[str, FloatArray] = {}
    oks: dict[str, np.ndarray] = {}
    statuses: dict[str, np.ndarray] = {}
    for side, c in (("left", corner), ("right", corner.mirrored())):
        sol = solve_corner(c, None, aug_t, aug_r).mid
        lift, jacking, ok_fixed = _fixed_arm(c, rack, float(travel_mm))
        wheels[side] = _wheel(c, take(sol, np.arange(rack.size) * 3 + 1), lift, jacking)
        headings[side] = heading_deg(sol.spin_axis[0], c.side_sign).reshape(-1, 3)
        st = sol.status[0].reshape(-1, 3)
        oks[side] = (st == OK).all(axis=1) & ok_fixed
        real = (st != OK) & (st != FAIL_UNREACHED)
        first = np.where(real.any(axis=1), st[np.arange(rack.size), np.argmax(real, axis=1)],
                         np.where((st != OK).any(axis=1), FAIL_UNREACHED, OK))
        statuses[side] = np.where(oks[side], OK, np.where(first == OK, _ARM_NOT_HELD, first))
    left, right = wheels["left"], wheels["right"]
    ok = oks["left"] & oks["right"]
    mean = 0.5 * (left.steer_deg + right.steer_deg)
    hl, hr = headings["left"], headings["right"]
    gain = 0.5 * ((hl[:, 2] - hl[:, 0]) + (hr[:, 2] - hr[:, 0])) / (2.0 * h)
    acker = _ackermann(corner, wheelbase, left, right)
    c_factor = corner.vehicle.rack_travel_per_rev_mm
    ratio = None if c_factor is None else (360.0 / c_factor) / gain

    def masked(a: FloatArray) -> FloatArray:
        return np.where(ok, a, np.nan)

    def masked_wheel(w: WheelSteer) -> WheelSteer:
        return WheelSteer(**{k: (v if k == "contact" else masked(v))
                             for k, v in w.__dict__.items()})

    failure = None
    for side in ("left", "right"):
        labels = [f"rack {r:+.3f} mm ({side} wheel, travel {travel_mm:+.3f} mm)" for r in rack]
        msg = first_failure(statuses[side].astype(np.int8), labels, np.abs(rack), {
            _ARM_NOT_HELD: "the steered wheel cannot be held at the straight-ahead arm angle"})
        if msg is not None:
            failure = msg
            break
    return Steer(rack_mm=rack, travel_mm=float(travel_mm), left=masked_wheel(left),
                 right=masked_wheel(right), mean_steer_deg=masked(mean),
                 ackermann_pct=masked(acker), steer_gain_deg_per_mm=masked(gain),
                 steering_ratio=None if ratio is None else masked(ratio), ok=ok,
                 failure=failure, name=corner.name)


def _ackermann(corner: Corner, wheelbase: float, left: WheelSteer,
               right: WheelSteer) -> FloatArray:
    """Ackermann percentage at every rack position (NaN straight ahead)."""
    x_rear = float(design_contact_point(corner)[0]) + wheelbase
    dl, dr = np.radians(left.steer_deg), np.radians(right.steer_deg)
    left_turn = (dl + dr) > 0.0
    d_in, d_out = np.where(left_turn, dl, dr), np.where(left_turn, dr, dl)
    c_in = np.where(left_turn[:, None], left.contact, right.contact)
    c_out = np.where(left_turn[:, None], right.contact, left.contact)
    with np.errstate(divide="ignore", invalid="ignore"):
        # outer axis: c_out + lam (-sin d, cos d) meets x = x_rear
        lam = (c_out[:, 0] - x_rear) / np.sin(d_out)
        o_y = c_out[:, 1] + lam * np.cos(d_out)
        ideal = np.arctan(-(x_rear - c_in[:, 0]) / (o_y - c_in[:, 1]))
        pct = 100.0 * (d_in - d_out) / (ideal - d_out)
    straight = (dl + dr) == 0.0
    return np.where(straight | ~np.isfinite(pct), np.nan, pct)


__all__ = ["DEFAULT_RACK_MM", "SIDE_METRICS", "Steer", "WheelSteer", "heading_deg",
           "steer_analysis"]
