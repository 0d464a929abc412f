"""Alignment angles and offsets from knuckle poses: every sign convention lives here.

All functions take arrays with the vector components in the last axis (shape (..., 3),
mm or unit vectors in the vehicle frame: x rearward, y right, z up) and return arrays of
the leading shape. ``side`` is +1 for a left corner (outboard = -y) and -1 for a right one.

Conventions (``docs/method.md``, SAE J670 meanings):

* camber: positive when the top of the wheel leans outboard;
  ``camber = -asin(s_z)`` with ``s`` the unit spin axis pointing outboard, so it stays
  right when the wheel is steered.
* toe: positive for toe-in (the front of the wheel points towards the centreline); the
  angle of the spin axis' ground projection from the pure lateral direction.
* caster: positive when the top of the steering axis is rearward (side view).
* KPI: positive when the top of the steering axis is inboard (front view).
* scrub radius: positive when the steering axis meets the ground inboard of the contact
  point; mechanical trail: positive when it meets the ground ahead of the contact point.
  Both are measured in the wheel's own ground-plane directions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hardpoint.arrays import FloatArray
from hardpoint.names import POINT_INDEX

if TYPE_CHECKING:
    from hardpoint.corner import Corner


def camber_deg(spin_axis: FloatArray) -> FloatArray:
    """Camber, deg, from the outboard unit spin axis (..., 3)."""
    return np.degrees(-np.arcsin(np.clip(spin_axis[..., 2], -1.0, 1.0)))


def toe_deg(spin_axis: FloatArray, side: float = 1.0) -> FloatArray:
    """Toe, deg (toe-in positive), from the outboard unit spin axis (..., 3)."""
    return np.degrees(np.arctan2(-spin_axis[..., 0], -side * spin_axis[..., 1]))


def caster_deg(lower_ball_joint: FloatArray, upper_ball_joint: FloatArray) -> FloatArray:
    """Caster, deg (top of the steering axis rearward positive)."""
    k = upper_ball_joint - lower_ball_joint
    return np.degrees(np.arctan2(k[..., 0], k[..., 2]))


def kpi_deg(lower_ball_joint: FloatArray, upper_ball_joint: FloatArray,
            side: float = 1.0) -> FloatArray:
    """Kingpin inclination, deg (top of the steering axis inboard positive)."""
    k = upper_ball_joint - lower_ball_joint
    return np.degrees(np.arctan2(side * k[..., 1], k[..., 2]))


def contact_point(wheel_center: FloatArray, spin_axis: FloatArray,
                  loaded_radius_mm: float) -> FloatArray:
    """Lowest point of the wheel's loaded circle, mm (..., 3): the contact point.

    It lies ``loaded_radius_mm`` from the wheel centre in the wheel plane, straight
    "down" within that plane (the unit vector of -z minus its component along the spin axis).
    """
    down = spin_axis[..., 2:3] * spin_axis
    down[..., 2] -= 1.0
    down /= np.linalg.norm(down, axis=-1, keepdims=True)
    return wheel_center + loaded_radius_mm * down


def ground_directions(spin_axis: FloatArray, side: float = 1.0) -> tuple[FloatArray, FloatArray]:
    """Wheel heading (forward, -x at zero toe) and outboard unit vectors in the ground plane."""
    outboard = spin_axis.copy()
    outboard[..., 2] = 0.0
    outboard /= np.linalg.norm(outboard, axis=-1, keepdims=True)
    forward = side * np.cross(outboard, np.array([0.0, 0.0, 1.0]))
    return forward, outboard


def steering_axis_ground_point(lower_ball_joint: FloatArray, upper_ball_joint: FloatArray,
                               ground_z_mm: FloatArray) -> FloatArray:
    """Where the steering axis meets the horizontal plane z = ground_z_mm, mm (..., 3)."""
    k = upper_ball_joint - lower_ball_joint
    t = (ground_z_mm - lower_ball_joint[..., 2]) / k[..., 2]
    return lower_ball_joint + t[..., None] * k


def scrub_and_trail_mm(lower_ball_joint: FloatArray, upper_ball_joint: FloatArray,
                       contact: FloatArray, spin_axis: FloatArray,
                       side: float = 1.0) -> tuple[FloatArray, FloatArray]:
    """Scrub radius (kingpin offset at the ground) and mechanical trail, mm."""
    ground = steering_axis_ground_point(lower_ball_joint, upper_ball_joint, contact[..., 2])
    forward, outboard = ground_directions(spin_axis, side)
    offset = contact - ground
    scrub = np.sum(offset * outboard, axis=-1)
    trail = -np.sum(offset * forward, axis=-1)
    return scrub, trail


def _front_view_line(pivot_front: FloatArray, pivot_rear: FloatArray,
                     ball_joint: FloatArray) -> FloatArray:
    """Homogeneous front-view (y, z) line of an arm: the ball joint and the point where the
    pivot axis crosses the transverse plane through the ball joint."""
    u = pivot_rear - pivot_front
    t = (ball_joint[..., 0] - pivot_front[..., 0]) / u[..., 0]
    pierce = pivot_front + t[..., None] * u
    a = np.stack([pierce[..., 1], pierce[..., 2], np.ones_like(t)], axis=-1)
    b = np.stack([ball_joint[..., 1], ball_joint[..., 2], np.ones_like(t)], axis=-1)
    return np.cross(a, b)


def roll_center_height_mm(
    lca_front: FloatArray, lca_rear: FloatArray, lca_outer: FloatArray,
    uca_front: FloatArray, uca_rear: FloatArray, uca_outer: FloatArray,
    contact: FloatArray,
) -> FloatArray:
    """Roll-centre height above the ground for parallel travel of a symmetric axle, mm.

    Front-view construction: the instant centre is where the lines of the two arms meet
    (each through its ball joint and the point where its pivot axis pierces the transverse
    plane of that ball joint); the roll centre is where the line from the contact point
    through the instant centre crosses the vehicle centreline y = 0. Homogeneous
    coordinates keep parallel arms (instant centre at infinity) finite.
    """
    upper = _front_view_line(uca_front, uca_rear, uca_outer)
    lower = _front_view_line(lca_front, lca_rear, lca_outer)
    ic = np.cross(upper, lower)
    p = np.stack([contact[..., 1], contact[..., 2], np.ones(contact.shape[:-1])], axis=-1)
    line = np.cross(p, ic)
    centreline = np.broadcast_to(np.array([1.0, 0.0, 0.0]), line.shape)
    rc = np.cross(line, centreline)
    with np.errstate(divide="ignore", invalid="ignore"):
        return rc[..., 1] / rc[..., 2] - contact[..., 2]


def front_view_centres_mm(
    lca_front: FloatArray, lca_rear: FloatArray, lca_outer: FloatArray,
    uca_front: FloatArray, uca_rear: FloatArray, uca_outer: FloatArray,
    contact: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Front-view instant centre and roll centre as (y, z) points, mm, shape (..., 2).

    The same construction as :func:`roll_center_height_mm` (which gives the roll centre's
    height above the ground); NaN where the arms are parallel in front view (instant centre
    at infinity) or the roll-centre line is parallel to the centreline.
    """
    upper = _front_view_line(uca_front, uca_rear, uca_outer)
    lower = _front_view_line(lca_front, lca_rear, lca_outer)
    ic = np.cross(upper, lower)
    p = np.stack([contact[..., 1], contact[..., 2], np.ones(contact.shape[:-1])], axis=-1)
    rc = np.cross(np.cross(p, ic), np.broadcast_to(np.array([1.0, 0.0, 0.0]), ic.shape))
    with np.errstate(divide="ignore", invalid="ignore"):
        return ic[..., :2] / ic[..., 2:3], rc[..., :2] / rc[..., 2:3]


KNUCKLE_POINTS: tuple[str, ...] = ("lca_outer", "uca_outer", "tierod_outer", "wheel_center")
"""The points fixed in the knuckle, whose best-fit rotation turns the spin axis of a built
corner that was not aligned."""


def knuckle_rotation(nominal: FloatArray, built: FloatArray) -> FloatArray:
    """Best-fit rotations (Kabsch) of the knuckle points from the drawing to each built
    corner.

    Parameters
    ----------
    nominal : ndarray, shape (11, 3)
        Drawn hardpoints, mm.
    built : ndarray, shape (n, 11, 3)
        Built hardpoints, mm.

    Returns
    -------
    ndarray, shape (n, 3, 3)
        Rotation matrices R with ``built_knuckle - centroid ~ R (nominal_knuckle - centroid)``.
    """
    rows = [POINT_INDEX[p] for p in KNUCKLE_POINTS]
    a = nominal[rows] - nominal[rows].mean(axis=0)
    b = built[:, rows] - built[:, rows].mean(axis=1, keepdims=True)
    h = np.einsum("pi,npj->nij", a, b)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.einsum("nji,nkj->nik", vt, u)))
    fix = np.ones((built.shape[0], 3))
    fix[:, 2] = d
    return np.asarray(np.einsum("nji,nj,nkj->nik", vt, fix, u), dtype=np.float64)


def as_built_alignment_deg(corner: Corner, nominal: FloatArray, built: FloatArray
                           ) -> tuple[FloatArray, FloatArray]:
    """Static camber and toe (deg, each (n,)) of built corners that were not aligned: the
    drawing's spin axis turned with each knuckle's best-fit rotation."""
    from hardpoint.kinematics.solver import design_spin_axis

    w = corner.wheel
    spin = design_spin_axis(np.radians(w.static_camber_deg), np.radians(w.static_toe_deg),
                            corner.side)
    turned = np.einsum("nij,j->ni", knuckle_rotation(nominal, built), spin)
    side = 1.0 if corner.side == "left" else -1.0
    return camber_deg(turned), toe_deg(turned, side)
