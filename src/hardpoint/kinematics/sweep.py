"""Alignment along the wheel's stroke: the ``Sweep`` of one corner or of a batch of designs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import TRAVEL_MAX_MM, TRAVEL_MIN_MM, TRAVEL_POINTS
from hardpoint.errors import InputError, KinematicsError
from hardpoint.kinematics import alignment
from hardpoint.kinematics.solver import Poses, solve
from hardpoint.names import POINT_INDEX, POINTS
from hardpoint.travel import travel_grid
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


DEFAULT_TRAVEL_MM = np.linspace(TRAVEL_MIN_MM, TRAVEL_MAX_MM, TRAVEL_POINTS)
"""The default stroke: parallel wheel travel of +/-120 mm in 241 points."""

DERIVATIVE_STEP_MM = 0.01
"""Half-step of the central differences for camber gain, bump steer and motion ratio, mm."""

METRICS: tuple[str, ...] = (
    "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm", "trail_mm",
    "half_track_change_mm", "contact_half_track_change_mm", "wheel_center_x_shift_mm",
    "contact_x_shift_mm", "spring_length_mm", "motion_ratio", "camber_gain_deg_per_mm",
    "bump_steer_deg_per_mm", "roll_center_height_mm", "lower_arm_angle_deg",
)
"""Every per-travel metric of a :class:`Sweep`, in column order after ``travel_mm``."""

METRIC_DESCRIPTIONS: dict[str, str] = {
    "travel_mm": "wheel-centre vertical travel from design, jounce +, mm",
    "camber_deg": "camber, top of wheel outboard +, deg",
    "toe_deg": "toe, toe-in +, deg",
    "caster_deg": "caster, top of steering axis rearward +, deg",
    "kpi_deg": "kingpin inclination, top of steering axis inboard +, deg",
    "scrub_radius_mm": "scrub radius at the ground, steering axis inboard of contact +, mm",
    "trail_mm": "mechanical trail at the ground, steering axis ahead of contact +, mm",
    "half_track_change_mm": "wheel-centre lateral displacement, outboard +, mm",
    "contact_half_track_change_mm": "contact-point lateral displacement, outboard +, mm",
    "wheel_center_x_shift_mm": "wheel-centre longitudinal displacement (wheelbase change), "
                               "rearward +, mm",
    "contact_x_shift_mm": "contact-point longitudinal displacement, rearward +, mm",
    "spring_length_mm": "spring/damper length top_mount to lwr_strut_mount, mm",
    "motion_ratio": "-d(spring length)/d(travel): spring compression per wheel travel, -",
    "camber_gain_deg_per_mm": "d(camber)/d(travel), deg/mm",
    "bump_steer_deg_per_mm": "d(toe)/d(travel), deg/mm",
    "roll_center_height_mm": "roll-centre height above ground, front-view instant centre, "
                             "parallel travel of the symmetric axle, mm",
    "lower_arm_angle_deg": "lower-arm rotation about lca_front->lca_rear from design, deg",
}


@by_value
@dataclass(frozen=True)
class Sweep:
    """Alignment metrics through the stroke.

    Every metric of :data:`METRICS` is an attribute: an array of shape (n_travel,) for one
    corner (:func:`sweep`) or (n_designs, n_travel) for a batch (:func:`sweep_batch`), NaN
    where the pose could not be solved. See :data:`METRIC_DESCRIPTIONS` for units and signs.

    Attributes
    ----------
    travel_mm : ndarray, shape (n_travel,)
        Wheel travel, jounce positive, mm.
    rack_mm : ndarray, shape (n_travel,)
        Rack travel (tie-rod inner point along +y), mm.
    ok : ndarray of bool, shape like the metrics
        True where the pose was solved.
    failure : tuple of (str or None)
        Per design: where and why it fails, or None.
    residual_mm : ndarray, shape (n_designs,) or ()
        Largest rigid-link length residual of the solved poses, mm.
    travel_residual_mm : ndarray, shape (n_designs,) or ()
        Largest |achieved - requested| travel, mm.
    poses : Poses
        The knuckle poses at the travel samples (always batch-shaped).
    """

    travel_mm: FloatArray
    rack_mm: FloatArray
    camber_deg: FloatArray
    toe_deg: FloatArray
    caster_deg: FloatArray
    kpi_deg: FloatArray
    scrub_radius_mm: FloatArray
    trail_mm: FloatArray
    half_track_change_mm: FloatArray
    contact_half_track_change_mm: FloatArray
    wheel_center_x_shift_mm: FloatArray
    contact_x_shift_mm: FloatArray
    spring_length_mm: FloatArray
    motion_ratio: FloatArray
    camber_gain_deg_per_mm: FloatArray
    bump_steer_deg_per_mm: FloatArray
    roll_center_height_mm: FloatArray
    lower_arm_angle_deg: FloatArray
    ok: npt.NDArray[np.bool_]
    failure: tuple[str | None, ...]
    residual_mm: FloatArray
    travel_residual_mm: FloatArray
    poses: Poses = field(repr=False)

    @property
    def is_batch(self) -> bool:
        """True for a batch of designs (2-D metrics)."""
        return self.camber_deg.ndim == 2

    @property
    def design_ok(self) -> npt.NDArray[np.bool_]:
        """True for a design solved at every travel sample, shape (n_designs,) or ().

        The per-design companion of the per-pose mask ``ok``: a design with any failed
        sample is False (and :attr:`failure` names where and why).
        """
        return np.asarray(self.ok.all(axis=-1))

    def columns(self) -> dict[str, FloatArray]:
        """Return ``{"travel_mm": ..., metric: ...}`` in column order."""
        cols = {"travel_mm": self.travel_mm}
        if np.any(self.rack_mm != 0.0):
            cols["rack_mm"] = self.rack_mm
        cols.update({name: getattr(self, name) for name in METRICS})
        return cols

    def to_pandas(self) -> pd.DataFrame:
        """One row per travel point (one corner only)."""
        import pandas as pd

        if self.is_batch:
            raise ValueError("to_pandas() needs a single-corner sweep; index a design first")
        return pd.DataFrame(self.columns())

    def range(self, metric: str) -> tuple[float, float]:
        """(min, max) of a metric of a single-corner sweep."""
        values = getattr(self, metric)
        return float(np.nanmin(values)), float(np.nanmax(values))


def _metrics(poses: Poses, points: FloatArray, loaded_radius_mm: float) -> dict[str, FloatArray]:
    """Pointwise metrics (no derivatives) of poses, each (n_designs, n_travel)."""
    side = 1.0 if poses.side == "left" else -1.0
    lo, uo, s = poses.lca_outer, poses.uca_outer, poses.spin_axis
    wc = poses.wheel_center
    with np.errstate(invalid="ignore", divide="ignore"):
        contact = alignment.contact_point(wc, s, loaded_radius_mm)
        scrub, trail = alignment.scrub_and_trail_mm(lo, uo, contact, s, side)
        wc0 = points[:, POINT_INDEX["wheel_center"]]
        contact0 = alignment.contact_point(wc0, poses.design_spin_axis, loaded_radius_mm)
        top = points[:, None, POINT_INDEX["top_mount"]]

        def fixed(name: str) -> FloatArray:
            return points[:, None, POINT_INDEX[name]]

        rc = alignment.roll_center_height_mm(
            fixed("lca_front"), fixed("lca_rear"), lo, fixed("uca_front"), fixed("uca_rear"),
            uo, contact)
        return {
            "camber_deg": alignment.camber_deg(s),
            "toe_deg": alignment.toe_deg(s, side),
            "caster_deg": alignment.caster_deg(lo, uo),
            "kpi_deg": alignment.kpi_deg(lo, uo, side),
            "scrub_radius_mm": scrub,
            "trail_mm": trail,
            "half_track_change_mm": -side * (wc[..., 1] - wc0[:, None, 1]),
            "contact_half_track_change_mm": -side * (contact[..., 1] - contact0[:, None, 1]),
            "wheel_center_x_shift_mm": wc[..., 0] - wc0[:, None, 0],
            "contact_x_shift_mm": contact[..., 0] - contact0[:, None, 0],
            "spring_length_mm": np.linalg.norm(top - poses.lwr_strut_mount, axis=-1),
            "roll_center_height_mm": rc,
            "lower_arm_angle_deg": poses.lower_arm_angle_deg,
            "wheel_center_z_mm": wc[..., 2],
        }


def _check_travel(travel_mm: npt.ArrayLike | None) -> FloatArray:
    return travel_grid(travel_mm, DEFAULT_TRAVEL_MM, source="sweep")


def sweep_batch(
    corner: Corner,
    points: npt.ArrayLike | None = None,
    travel_mm: npt.ArrayLike | None = None,
    *,
    rack_mm: float = 0.0,
    derivatives: bool = True,
    static_deg: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
) -> Sweep:
    """Sweep a batch of designs of ``corner`` through the stroke.

    Parameters
    ----------
    corner : Corner
        Supplies the wheel (static alignment, loaded radius) and side; its own points are
        the batch when ``points`` is None.
    points : array_like, shape (n_designs, 11, 3), optional
        Hardpoints of every design, mm.
    travel_mm : array_like, shape (n_travel,), optional
        Strictly increasing wheel travel, jounce positive, mm (default +/-120 mm, 241 points).
    rack_mm : float
        Rack travel held through the sweep, mm.
    derivatives : bool
        Also compute camber gain, bump steer and motion ratio (two extra solves per point,
        at travel +/- :data:`DERIVATIVE_STEP_MM`); otherwise those metrics are NaN.
    static_deg : (camber, toe), each float or array_like (n_designs,), optional
        Static alignment that fixes each design's spin axis in its knuckle, deg (default
        the corner's wheel: every design aligned to it).

    Returns
    -------
    Sweep
        Metrics of shape (n_designs, n_travel). Designs that cannot assemble are flagged in
        ``ok`` and ``failure`` and are NaN from the failing travel on; nothing is raised.
    """
    travel = _check_travel(travel_mm)
    pts = np.asarray(corner.points if points is None else points, dtype=np.float64)
    if pts.ndim == 2:
        pts = pts[None]
    if not np.isfinite(rack_mm):
        raise InputError("sweep", "rack_mm", rack_mm, "must be finite")
    camber, toe = ((corner.wheel.static_camber_deg, corner.wheel.static_toe_deg)
                   if static_deg is None else static_deg)

    def solved(travel_points: FloatArray) -> Poses:
        return solve(pts, travel_points, rack_mm=rack_mm, static_camber_deg=camber,
                     static_toe_deg=toe, side=corner.side)

    n_t = travel.size
    if derivatives:
        h = DERIVATIVE_STEP_MM
        aug = np.stack([travel - h, travel, travel + h], axis=1).ravel()
        poses_all = solved(aug)
        poses = _take(poses_all, slice(1, None, 3), travel)
        minus = _take(poses_all, slice(0, None, 3), travel - h)
        plus = _take(poses_all, slice(2, None, 3), travel + h)
    else:
        poses = solved(travel)
    radius = corner.wheel.loaded_radius_mm
    values = _metrics(poses, pts, radius)
    if derivatives:
        m_minus = _metrics(minus, pts, radius)
        m_plus = _metrics(plus, pts, radius)
        dz = m_plus["wheel_center_z_mm"] - m_minus["wheel_center_z_mm"]
        with np.errstate(invalid="ignore"):
            values["camber_gain_deg_per_mm"] = (m_plus["camber_deg"] - m_minus["camber_deg"]) / dz
            values["bump_steer_deg_per_mm"] = (m_plus["toe_deg"] - m_minus["toe_deg"]) / dz
            values["motion_ratio"] = -(m_plus["spring_length_mm"]
                                       - m_minus["spring_length_mm"]) / dz
        ok = poses.ok & minus.ok & plus.ok
        residual = np.fmax(np.fmax(poses.link_residual_mm(), minus.link_residual_mm()),
                           plus.link_residual_mm())
        # name the failing travel sample itself where it is one (not its +/- h neighbour)
        failures = tuple(poses.failure(d) or poses_all.failure(d) for d in range(pts.shape[0]))
    else:
        nan = np.full((pts.shape[0], n_t), np.nan)
        values.update(camber_gain_deg_per_mm=nan, bump_steer_deg_per_mm=nan, motion_ratio=nan)
        ok = poses.ok
        residual = poses.link_residual_mm()
        failures = poses.failures()
    for name in METRICS:
        values[name] = np.where(ok, values[name], np.nan)
    return Sweep(
        travel_mm=travel,
        rack_mm=poses.rack_mm,
        ok=ok,
        failure=failures,
        residual_mm=residual,
        travel_residual_mm=poses.travel_residual_mm(),
        poses=poses,
        **{name: values[name] for name in METRICS},
    )


def _take(poses: Poses, index: slice, travel: FloatArray) -> Poses:
    """The poses of every third sample of an interleaved solve."""
    return Poses(
        travel_mm=travel,
        rack_mm=poses.rack_mm[index],
        design_points=poses.design_points,
        design_spin_axis=poses.design_spin_axis,
        lca_outer=poses.lca_outer[:, index],
        uca_outer=poses.uca_outer[:, index],
        tierod_outer=poses.tierod_outer[:, index],
        wheel_center=poses.wheel_center[:, index],
        lwr_strut_mount=poses.lwr_strut_mount[:, index],
        spin_axis=poses.spin_axis[:, index],
        lower_arm_angle_deg=poses.lower_arm_angle_deg[:, index],
        status=poses.status[:, index],
        side=poses.side,
    )


def sweep(corner: Corner, travel_mm: npt.ArrayLike | None = None, *,
          rack_mm: float = 0.0) -> Sweep:
    """Sweep one corner through the stroke.

    Parameters
    ----------
    corner : Corner
    travel_mm : array_like, shape (n_travel,), optional
        Strictly increasing wheel travel, jounce positive, mm (default +/-120 mm, 241 points).
    rack_mm : float
        Rack travel held through the sweep (tie-rod inner point along +y), mm.

    Returns
    -------
    Sweep
        Metrics of shape (n_travel,).

    Raises
    ------
    KinematicsError
        If the corner cannot assemble somewhere in the stroke.
    """
    batch = sweep_batch(corner, None, travel_mm, rack_mm=rack_mm)
    if batch.failure[0] is not None or not batch.ok.all():
        reason = batch.failure[0] or "a travel sample could not be solved"
        raise KinematicsError(f"{corner.name}: {reason}")
    return Sweep(
        travel_mm=batch.travel_mm,
        rack_mm=batch.rack_mm,
        ok=batch.ok[0],
        failure=batch.failure,
        residual_mm=batch.residual_mm[0],
        travel_residual_mm=batch.travel_residual_mm[0],
        poses=batch.poses,
        **{name: getattr(batch, name)[0] for name in METRICS},
    )


__all__ = ["DEFAULT_TRAVEL_MM", "METRICS", "METRIC_DESCRIPTIONS", "POINTS", "Sweep", "sweep",
           "sweep_batch"]
