"""Pieces shared by the standard analyses: required vehicle data, batched pose solves with
their travel neighbours, knuckle-fixed points and their velocities, contact points on a
tilted ground.

Every function works on the left corner's poses from :func:`hardpoint.kinematics.solver.solve`;
the right corner of the symmetric axle is the mirror image (y -> -y) of the left one at the
same wheel travel and at the opposite rack travel, see :func:`mirror`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.kinematics.solver import (
    FAIL_UNREACHED,
    FAILURE_REASONS,
    OK,
    Poses,
    design_spin_axis,
    solve,
)
from hardpoint.names import POINT_INDEX
from hardpoint.travel import travel_grid
from hardpoint.values import by_value

VELOCITY_STEP_MM = 0.01
"""Half-step in wheel travel of the central differences behind every velocity, mm."""

MAX_ITER = 60
"""Secant iterations allowed to the outer solves of the analyses (the ground's tangency to
both wheels in roll; in steering, the wheel travel that holds the lower arm at its
straight-ahead angle, for the jacking); a point that does not converge within them is
flagged with its status, not returned as a value."""

VEHICLE_KEYS_FOR: dict[str, tuple[str, ...]] = {
    "steer": ("wheelbase_mm",),
    "anti": ("wheelbase_mm", "cg_height_mm", "brake_front_share", "drive_front_share"),
}
"""The ``[vehicle]`` keys each analysis needs (the others need none beyond the defaults)."""


def require_vehicle(corner: Corner, analysis: str, source: str | None = None) -> None:
    """Raise an :class:`InputError` naming the first ``[vehicle]`` key ``analysis`` needs
    that ``corner`` does not give.

    Parameters
    ----------
    corner : Corner
    analysis : {"steer", "anti"}
    source : str, optional
        The file (or preset) to name in the message; default ``corner <name>``.
    """
    for key in VEHICLE_KEYS_FOR.get(analysis, ()):
        if getattr(corner.vehicle, key) is None:
            raise InputError(source or f"corner {corner.name}", f"vehicle.{key}", None,
                             f"missing: the {analysis} analysis needs it (add it to the corner "
                             f"file's [vehicle] table, or give --{key.replace('_', '-')})")


def with_vehicle(corner: Corner, **values: float | None) -> Corner:
    """Return ``corner`` with the given ``[vehicle]`` values set (``None`` keeps the file's).

    Raises
    ------
    InputError
        Naming the field (source ``"vehicle"``) for a value that is not finite, not > 0
        or (``*_share``) not in [0, 1].
    """
    changes: dict[str, Any] = {}
    for key, value in values.items():
        if value is None:
            continue
        if not np.isfinite(value):
            raise InputError("vehicle", key, value, "must be finite")
        if key.endswith("_share"):
            if not 0.0 <= value <= 1.0:
                raise InputError("vehicle", key, value, "must be a fraction in [0, 1]")
        elif value <= 0.0:
            raise InputError("vehicle", key, value, "must be > 0")
        changes[key] = float(value)
    if not changes:
        return corner
    kept = tuple(k for k in corner.vehicle.assumed if k not in changes)  # given: not assumed
    return dataclasses.replace(corner, vehicle=dataclasses.replace(corner.vehicle, **changes,
                                                                   assumed=kept))


def mirror(v: FloatArray) -> FloatArray:
    """Mirror vectors or points (..., 3) in the x-z plane (y -> -y)."""
    out = np.array(v, dtype=np.float64, copy=True)
    out[..., 1] *= -1.0
    return out


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot product of (..., 3) arrays."""
    return np.asarray(np.sum(a * b, axis=-1), dtype=np.float64)


def ground_normal(roll_rad: npt.ArrayLike) -> FloatArray:
    """Unit normal (..., 3) of the ground, in the body frame, when the body is rolled by
    ``roll_rad`` (positive = right side down): (0, -sin(roll), cos(roll))."""
    r = np.asarray(roll_rad, dtype=np.float64)
    return np.stack([np.zeros_like(r), -np.sin(r), np.cos(r)], axis=-1)


def contact_on_ground(wheel_center: FloatArray, spin_axis: FloatArray, radius_mm: float,
                      normal: FloatArray) -> FloatArray:
    """Lowest point of the loaded wheel circle towards a ground of unit ``normal``, mm.

    The point lies ``radius_mm`` from the wheel centre in the wheel plane, along the
    component of ``-normal`` in that plane. With ``normal = (0, 0, 1)`` this is
    :func:`hardpoint.kinematics.alignment.contact_point`.
    """
    n = np.broadcast_to(normal, wheel_center.shape)
    down = n - dot(n, spin_axis)[..., None] * spin_axis
    down = down / np.linalg.norm(down, axis=-1, keepdims=True)
    return np.asarray(wheel_center - radius_mm * down, dtype=np.float64)


def knuckle_frame(poses: Poses) -> FloatArray:
    """Orthonormal knuckle frame (..., 3, 3) of each pose; columns e1 along the steering axis
    (lower to upper ball joint), e2 towards the tie-rod outer point, e3 = e1 x e2."""
    lo, uo, to = poses.lca_outer, poses.uca_outer, poses.tierod_outer
    e1 = uo - lo
    e1 = e1 / np.linalg.norm(e1, axis=-1, keepdims=True)
    rel = to - lo
    e2 = rel - dot(rel, e1)[..., None] * e1
    e2 = e2 / np.linalg.norm(e2, axis=-1, keepdims=True)
    e3 = np.cross(e1, e2)
    return np.stack([e1, e2, e3], axis=-1)


@by_value
@dataclass(frozen=True)
class PoseTriplet:
    """Poses at the requested samples and at wheel travel -/+ :data:`VELOCITY_STEP_MM`.

    Attributes
    ----------
    mid, minus, plus : Poses
        Poses of shape (n_designs, n_samples).
    ok : ndarray of bool, shape (n_designs, n_samples)
        True where all three poses were solved.
    status : ndarray of int8, shape (n_designs, n_samples)
        The first failure code of the three (0 where ``ok``).
    """

    mid: Poses
    minus: Poses
    plus: Poses
    ok: npt.NDArray[np.bool_]
    status: npt.NDArray[np.int8]

    def velocity(self, point_mid: FloatArray) -> FloatArray:
        """Velocity per unit wheel-centre travel of knuckle-fixed points, (..., 3), mm/mm.

        ``point_mid`` (n_designs, n_samples, 3) gives each point where it is in the ``mid``
        pose; it is carried rigidly with the knuckle to the neighbouring poses.
        """
        r0, rm, rp = knuckle_frame(self.mid), knuckle_frame(self.minus), knuckle_frame(self.plus)
        local = np.einsum("...ji,...j->...i", r0, point_mid - self.mid.lca_outer)
        pm = self.minus.lca_outer + np.einsum("...ij,...j->...i", rm, local)
        pp = self.plus.lca_outer + np.einsum("...ij,...j->...i", rp, local)
        dz = self.plus.wheel_center[..., 2] - self.minus.wheel_center[..., 2]
        return np.asarray((pp - pm) / dz[..., None], dtype=np.float64)

    def angular_velocity(self) -> FloatArray:
        """Angular velocity of the knuckle per unit wheel-centre travel, (..., 3), rad/mm."""
        r0, rm, rp = knuckle_frame(self.mid), knuckle_frame(self.minus), knuckle_frame(self.plus)
        dz = self.plus.wheel_center[..., 2] - self.minus.wheel_center[..., 2]
        omega = np.einsum("...ik,...jk->...ij", rp - rm, r0) / dz[..., None, None]
        return np.asarray(0.5 * np.stack([omega[..., 2, 1] - omega[..., 1, 2],
                                          omega[..., 0, 2] - omega[..., 2, 0],
                                          omega[..., 1, 0] - omega[..., 0, 1]], axis=-1),
                          dtype=np.float64)


def take(poses: Poses, index: npt.ArrayLike) -> Poses:
    """The poses at the sample ``index`` (an integer array) of every design."""
    idx = np.asarray(index)
    per_sample = {f.name for f in dataclasses.fields(Poses)} - {
        "travel_mm", "rack_mm", "design_points", "design_spin_axis", "side",
        "pose_evaluations"}
    changes = {name: getattr(poses, name)[:, idx] for name in per_sample}
    return dataclasses.replace(poses, travel_mm=poses.travel_mm[idx], rack_mm=poses.rack_mm[idx],
                               **changes)


def solve_corner(corner: Corner, points: npt.ArrayLike | None, travel_mm: npt.ArrayLike,
                 rack_mm: npt.ArrayLike = 0.0, *, triplet: bool = False) -> PoseTriplet:
    """Solve the left corner (or a batch of its designs) at samples along one path.

    Parameters
    ----------
    corner : Corner
        Supplies the static alignment and the side.
    points : array_like, shape (n_designs, 11, 3), optional
        Designs to solve (default the corner's own points).
    travel_mm, rack_mm : array_like, shape (n_samples,)
        Wheel travel (jounce +) and rack travel of each sample, mm. The kernel marches out
        from the sample nearest the design position in array order, so consecutive samples
        must be close.
    triplet : bool
        Also solve at travel -/+ :data:`VELOCITY_STEP_MM` of every sample (for velocities).

    Returns
    -------
    PoseTriplet
        ``minus`` and ``plus`` are ``mid`` when ``triplet`` is False.
    """
    pts = np.asarray(corner.points if points is None else points, dtype=np.float64)
    travel = np.atleast_1d(np.asarray(travel_mm, dtype=np.float64))
    rack = np.broadcast_to(np.asarray(rack_mm, dtype=np.float64), travel.shape)
    kwargs: dict[str, Any] = {"static_camber_deg": corner.wheel.static_camber_deg,
              "static_toe_deg": corner.wheel.static_toe_deg, "side": corner.side}
    if not triplet:
        poses = solve(pts, travel, rack_mm=rack, **kwargs)
        return PoseTriplet(poses, poses, poses, poses.ok, poses.status)
    h = VELOCITY_STEP_MM
    aug_t = np.stack([travel - h, travel, travel + h], axis=1).ravel()
    aug_r = np.repeat(rack, 3)
    poses = solve(pts, aug_t, rack_mm=aug_r, **kwargs)
    n = travel.size
    minus, mid, plus = (take(poses, np.arange(n) * 3 + k) for k in range(3))
    ok = minus.ok & mid.ok & plus.ok
    st = np.stack([mid.status, minus.status, plus.status], axis=-1)
    # the first real failure of the three (not "unreached"), else "unreached", else ok
    real = (st != OK) & (st != FAIL_UNREACHED)
    status = np.where(real.any(axis=-1), np.take_along_axis(
        st, np.argmax(real, axis=-1)[..., None], axis=-1)[..., 0],
        np.where(ok, OK, FAIL_UNREACHED)).astype(np.int8)
    return PoseTriplet(mid, minus, plus, ok, status)


def first_failure(status: npt.NDArray[np.int8], labels: Sequence[str],
                  distance: FloatArray, reasons: dict[int, str] | None = None) -> str | None:
    """Describe the failure nearest the design position of one design's samples.

    Parameters
    ----------
    status : ndarray of int8, shape (n_samples,)
    labels : sequence of str
        How to name each sample (e.g. ``"roll +4.500 deg"``).
    distance : ndarray, shape (n_samples,)
        Distance of each sample from the design position (any measure).
    """
    bad = np.flatnonzero((status != OK) & (status != FAIL_UNREACHED))
    if bad.size == 0:
        bad = np.flatnonzero(status != OK)
        if bad.size == 0:
            return None
    i = int(bad[np.argmin(distance[bad])])
    code = int(status[i])
    reason = {**FAILURE_REASONS, **(reasons or {})}.get(code, "not solved")
    return f"fails at {labels[i]}: {reason}"


def design_contact_point(corner: Corner) -> FloatArray:
    """Contact point (3,) of the corner at its design position on level ground, mm."""
    s = design_spin_axis(np.radians(corner.wheel.static_camber_deg),
                         np.radians(corner.wheel.static_toe_deg), corner.side)
    wc = corner.points[POINT_INDEX["wheel_center"]]
    return contact_on_ground(wc, s, corner.wheel.loaded_radius_mm, np.array([0.0, 0.0, 1.0]))


def increasing_grid(values: npt.ArrayLike | None, default: FloatArray, source: str, key: str,
                    problem: str, *, least: int = 1,
                    also: Callable[[FloatArray], bool] | None = None) -> FloatArray:
    """An analysis grid (travel, rack, roll): ``values`` (``default`` when None) as a 1-D
    float array of at least ``least`` finite, strictly increasing values that also pass
    ``also``.

    Raises
    ------
    InputError
        ``source: key = values: problem`` otherwise.
    """
    if values is None:
        return default
    return travel_grid(values, source=source, key=key, least=least, problem=problem, also=also)


__all__ = ["MAX_ITER", "VELOCITY_STEP_MM", "PoseTriplet", "contact_on_ground",
           "design_contact_point", "first_failure", "ground_normal", "increasing_grid",
           "knuckle_frame", "mirror", "require_vehicle", "solve_corner", "take", "with_vehicle"]
