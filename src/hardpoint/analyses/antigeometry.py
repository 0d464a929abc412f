"""Side-view geometry and anti-dive, anti-lift and anti-squat of one corner through its stroke.

Definitions (body held, wheel travel x jounce positive; velocities per unit wheel-centre
travel from central differences of the batch kernel's poses, +/- 0.01 mm):

* side-view instant centre (IC): the point of the vertical longitudinal plane through the
  contact point whose velocity has no x and no z component (the knuckle turns about it in
  side view). ``side_view_ic_x_mm`` is its x minus the contact point's (rearward +),
  ``side_view_ic_height_mm`` its height above the ground; ``side_view_swing_arm_mm`` the
  horizontal distance from the contact point (infinite when the knuckle does not pitch).
* a longitudinal force F_x at the wheel does the virtual work ``F_x dx_P/dx`` on the
  suspension, where P is the point whose motion it follows: the knuckle point at the
  contact patch when the brake or drive torque is reacted at the knuckle (outboard brake,
  in-wheel motor) and the wheel centre when it is reacted at the body (inboard brake or
  motor driving through a shaft; the wheel then keeps its angle to the body).
* the anti percentage is the share of the load-transfer deflection that this cancels::

      anti % = 100 * share * (wheelbase / cg_height) * sigma * (dx_P/dx) / (dz_P/dx)

  with sigma = -1 for a front and +1 for a rear axle; share the axle's part of the braking
  (``brake_front_share``, or 1 - it at the rear) or drive force (``drive_front_share``).
  Braking at the front is anti-dive, drive at the front anti-lift; braking at the rear is
  anti-lift, drive at the rear anti-squat. 100 % means no pitch deflection of that axle;
  with P at the contact point it is the classic ``share (e/d) / (h/l)`` of the side-view IC
  at height e and distance d.
* wheel recession: ``wheel_center_x_shift_mm`` and ``contact_x_shift_mm`` as in ``sweep.csv``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.common import (
    contact_on_ground,
    design_contact_point,
    first_failure,
    increasing_grid,
    require_vehicle,
    solve_corner,
)
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError, KinematicsError
from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
from hardpoint.names import AXLES as AXLES  # listed in names.py
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


ANTI_NAMES: dict[str, dict[str, str]] = {
    "front": {"braking": "anti_dive", "drive": "anti_lift"},
    "rear": {"braking": "anti_lift", "drive": "anti_squat"},
}
"""The usual name of the anti effect of each load case on each axle."""


@by_value
@dataclass(frozen=True)
class AntiGeometry:
    """Side-view geometry and anti percentages of one corner (arrays of shape (n_travel,)).

    Attributes
    ----------
    travel_mm : ndarray
    side_view_ic_x_mm, side_view_ic_height_mm, side_view_swing_arm_mm : ndarray
        Side-view instant centre from the contact point (rearward +) and above the ground,
        and the horizontal swing-arm length, mm.
    wheel_center_x_shift_mm, contact_x_shift_mm : ndarray
        Wheel recession (rearward +) of the wheel centre and the contact point, mm.
    braking_knuckle_pct, braking_body_pct, drive_knuckle_pct, drive_body_pct : ndarray
        Anti percentage of braking and of drive with the torque reacted at the knuckle
        (in-wheel motor, outboard brake) and at the body (inboard), %.
    axle : {"front", "rear"}
    name : str
    """

    travel_mm: FloatArray
    side_view_ic_x_mm: FloatArray
    side_view_ic_height_mm: FloatArray
    side_view_swing_arm_mm: FloatArray
    wheel_center_x_shift_mm: FloatArray
    contact_x_shift_mm: FloatArray
    braking_knuckle_pct: FloatArray
    braking_body_pct: FloatArray
    drive_knuckle_pct: FloatArray
    drive_body_pct: FloatArray
    axle: str
    name: str

    def anti_columns(self) -> dict[str, FloatArray]:
        """The four anti percentages under their usual names for this axle, e.g.
        ``anti_dive_knuckle_pct`` (front braking, torque at the knuckle)."""
        names = ANTI_NAMES[self.axle]
        return {f"{names[case]}_{where}_pct": getattr(self, f"{case}_{where}_pct")
                for case in ("braking", "drive") for where in ("knuckle", "body")}

    def columns(self) -> dict[str, FloatArray]:
        """Columns of ``anti.csv`` in order."""
        return {
            "travel_mm": self.travel_mm,
            "side_view_ic_x_mm": self.side_view_ic_x_mm,
            "side_view_ic_height_mm": self.side_view_ic_height_mm,
            "side_view_swing_arm_mm": self.side_view_swing_arm_mm,
            "wheel_center_x_shift_mm": self.wheel_center_x_shift_mm,
            "contact_x_shift_mm": self.contact_x_shift_mm,
            **self.anti_columns(),
        }

    def to_pandas(self) -> pd.DataFrame:
        """One row per travel point."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def at_design(self, name: str) -> float:
        """A column of :meth:`columns` at the design position (travel 0, interpolated)."""
        return float(np.interp(0.0, self.travel_mm, self.columns()[name]))


def _check(travel_mm: npt.ArrayLike | None, axle: str) -> FloatArray:
    if axle not in AXLES:
        raise InputError("anti", "axle", axle, "must be 'front' or 'rear'")
    return increasing_grid(travel_mm, DEFAULT_TRAVEL_MM, "anti", "travel_mm",
                           "must be strictly increasing finite mm")


def anti_geometry(corner: Corner, travel_mm: npt.ArrayLike | None = None, *,
                  axle: str = "front", source: str | None = None) -> AntiGeometry:
    """Side-view IC, swing arm, recession and anti percentages through the stroke.

    Parameters
    ----------
    corner : Corner
        Needs ``[vehicle] wheelbase_mm, cg_height_mm, brake_front_share, drive_front_share``.
    travel_mm : array_like, shape (n,), optional
        Strictly increasing wheel travel, mm (default +/-120 mm, 241 points).
    axle : {"front", "rear"}
        Which axle the corner is on (sets the sign and the share of each force).
    source : str, optional
        File to name in the error for a missing key.

    Raises
    ------
    InputError
        If a needed ``[vehicle]`` key is missing.
    KinematicsError
        If the corner cannot assemble somewhere in the stroke.
    """
    travel = _check(travel_mm, axle)
    require_vehicle(corner, "anti", source)
    v = corner.vehicle
    assert v.wheelbase_mm is not None and v.cg_height_mm is not None
    assert v.brake_front_share is not None and v.drive_front_share is not None
    sol = solve_corner(corner, None, travel, triplet=True)
    if not sol.ok.all():
        labels = [f"travel {t:+.3f} mm" for t in travel]
        raise KinematicsError(f"{corner.name}: {first_failure(sol.status[0], labels, abs(travel))}")
    up = np.array([0.0, 0.0, 1.0])
    p = sol.mid
    contact = contact_on_ground(p.wheel_center, p.spin_axis, corner.wheel.loaded_radius_mm, up)
    v_c = sol.velocity(contact)[0]
    v_w = sol.velocity(p.wheel_center)[0]
    omega = sol.angular_velocity()[0]
    c = contact[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        ic_x = v_c[:, 2] / omega[:, 1]
        ic_z = -v_c[:, 0] / omega[:, 1]
        slope_c = v_c[:, 0] / v_c[:, 2]
        slope_w = v_w[:, 0] / v_w[:, 2]
    sigma = -1.0 if axle == "front" else 1.0
    brake = v.brake_front_share if axle == "front" else 1.0 - v.brake_front_share
    drive = v.drive_front_share if axle == "front" else 1.0 - v.drive_front_share
    ratio = v.wheelbase_mm / v.cg_height_mm
    c0 = design_contact_point(corner)
    wc0 = corner.point("wheel_center")
    return AntiGeometry(
        travel_mm=travel,
        side_view_ic_x_mm=ic_x,
        side_view_ic_height_mm=ic_z,
        side_view_swing_arm_mm=np.abs(ic_x),
        wheel_center_x_shift_mm=p.wheel_center[0, :, 0] - wc0[0],
        contact_x_shift_mm=c[:, 0] - c0[0],
        braking_knuckle_pct=100.0 * brake * ratio * sigma * slope_c,
        braking_body_pct=100.0 * brake * ratio * sigma * slope_w,
        drive_knuckle_pct=100.0 * drive * ratio * sigma * slope_c,
        drive_body_pct=100.0 * drive * ratio * sigma * slope_w,
        axle=axle,
        name=corner.name,
    )


__all__ = ["ANTI_NAMES", "AXLES", "AntiGeometry", "anti_geometry"]
