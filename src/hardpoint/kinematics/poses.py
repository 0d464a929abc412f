"""The solved poses of a batch of designs (:class:`Poses`, what
:func:`hardpoint.kinematics.solver.solve` returns) and the solver's status codes with their
one-line reasons."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.names import POINT_INDEX
from hardpoint.values import by_value

OK = 0
FAIL_UPPER_ARM = 1
FAIL_TIE_ROD = 2
FAIL_TRAVEL = 3
FAIL_DESIGN = 4
FAIL_UNREACHED = 5

FAILURE_REASONS: dict[int, str] = {
    FAIL_UPPER_ARM: "upper arm cannot reach the lower ball joint (the arms lock up)",
    FAIL_TIE_ROD: "tie rod cannot reach the steering arm",
    FAIL_TRAVEL: "wheel centre cannot reach this travel (lower arm past its extreme)",
    FAIL_DESIGN: "the design position itself is singular (an arm or the tie rod at a dead point)",
    FAIL_UNREACHED: "not solved: an earlier sample of the sweep failed",
}


@by_value
@dataclass(frozen=True)
class Poses:
    """Knuckle poses of a batch of designs at every travel sample.

    Attributes
    ----------
    travel_mm, rack_mm : ndarray, shape (n_travel,)
        Requested wheel travel (jounce +) and rack travel (tie-rod inner point moved along +y), mm.
    design_points : ndarray, shape (n_designs, 11, 3)
        The design hardpoints, mm.
    design_spin_axis : ndarray, shape (n_designs, 3)
        Outboard unit spin axis at the design position (from the static camber and toe).
    lca_outer, uca_outer, tierod_outer, wheel_center, lwr_strut_mount : ndarray
        Moving points, shape (n_designs, n_travel, 3), mm (NaN where not solved).
    spin_axis : ndarray, shape (n_designs, n_travel, 3)
        Unit wheel spin axis pointing outboard.
    lower_arm_angle_deg : ndarray, shape (n_designs, n_travel)
        Lower-arm rotation about ``lca_front -> lca_rear`` from the design position, deg
        (right-handed about that axis).
    status : ndarray of int8, shape (n_designs, n_travel)
        0 where solved, else a key of :data:`FAILURE_REASONS`.
    side : {"left", "right"}
    pose_evaluations : ndarray of int64, shape (n_designs,), or None
        Pose evaluations the solver used per design (its cost), when known.
    """

    travel_mm: FloatArray
    rack_mm: FloatArray
    design_points: FloatArray
    design_spin_axis: FloatArray
    lca_outer: FloatArray
    uca_outer: FloatArray
    tierod_outer: FloatArray
    wheel_center: FloatArray
    lwr_strut_mount: FloatArray
    spin_axis: FloatArray
    lower_arm_angle_deg: FloatArray
    status: npt.NDArray[np.int8]
    side: str = "left"
    pose_evaluations: npt.NDArray[np.int64] | None = field(default=None, repr=False)

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """True where the pose was solved, shape (n_designs, n_travel)."""
        return np.asarray(self.status == OK, dtype=np.bool_)

    @property
    def tierod_inner(self) -> FloatArray:
        """Tie-rod inner point moved by the rack, shape (n_designs, n_travel, 3), mm."""
        ti = np.repeat(self.design_points[:, None, POINT_INDEX["tierod_inner"], :],
                       self.travel_mm.size, axis=1)
        ti[..., 1] += self.rack_mm
        return ti

    def failure(self, design: int) -> str | None:
        """Describe where and why ``design`` fails, or None if it assembles everywhere."""
        codes = self.status[design]
        bad = np.flatnonzero((codes != OK) & (codes != FAIL_UNREACHED))
        if bad.size == 0:
            return None
        i = int(bad[np.argmin(np.abs(self.travel_mm[bad]))])
        return failure_text(float(self.travel_mm[i]), float(self.rack_mm[i]), int(codes[i]))

    def failures(self) -> tuple[str | None, ...]:
        """:meth:`failure` of every design."""
        return tuple(self.failure(d) for d in range(self.status.shape[0]))

    def link_residual_mm(self) -> FloatArray:
        """Largest deviation of any rigid-link length from its design value, per design, mm.

        Checks the arm radii, the kingpin, the tie rod and the rigid knuckle (all distances
        between its points) and the strut mount on the lower arm. Shape (n_designs,); NaN
        for a design with no solved pose.
        """
        p = self.design_points
        pairs = [
            ("lca_outer", "lca_front"), ("lca_outer", "lca_rear"),
            ("lwr_strut_mount", "lca_front"), ("lwr_strut_mount", "lca_rear"),
            ("lwr_strut_mount", "lca_outer"),
            ("uca_outer", "uca_front"), ("uca_outer", "uca_rear"), ("uca_outer", "lca_outer"),
            ("tierod_outer", "tierod_inner"), ("tierod_outer", "lca_outer"),
            ("tierod_outer", "uca_outer"), ("wheel_center", "lca_outer"),
            ("wheel_center", "uca_outer"), ("wheel_center", "tierod_outer"),
        ]
        moving = {"lca_outer": self.lca_outer, "uca_outer": self.uca_outer,
                  "tierod_outer": self.tierod_outer, "wheel_center": self.wheel_center,
                  "lwr_strut_mount": self.lwr_strut_mount, "tierod_inner": self.tierod_inner}
        worst = np.zeros(self.status.shape)
        for a, b in pairs:
            design = np.linalg.norm(p[:, POINT_INDEX[a]] - p[:, POINT_INDEX[b]], axis=-1)
            pa = moving[a]
            pb = moving.get(b, p[:, None, POINT_INDEX[b]])
            now = np.linalg.norm(pa - pb, axis=-1)
            worst = np.fmax(worst, np.abs(now - design[:, None]))
        # the spin axis stays a unit vector
        worst = np.fmax(worst, np.abs(np.linalg.norm(self.spin_axis, axis=-1) - 1.0))
        worst[~self.ok] = np.nan
        with np.errstate(invalid="ignore"):
            return np.where(self.ok.any(axis=1), np.nanmax(np.where(self.ok, worst, -1.0), axis=1),
                            np.nan)

    def travel_residual_mm(self) -> FloatArray:
        """Largest |achieved - requested| wheel-centre travel per design, mm, shape (n_designs,)."""
        z0 = self.design_points[:, POINT_INDEX["wheel_center"], 2]
        err = np.abs(self.wheel_center[..., 2] - z0[:, None] - self.travel_mm)
        return np.where(self.ok.any(axis=1), np.nanmax(np.where(self.ok, err, -1.0), axis=1),
                        np.nan)


def failure_text(travel_mm: float, rack_mm: float, code: int) -> str:
    """The one-line reason of a failure at a travel sample (code of :data:`FAILURE_REASONS`)."""
    where = f"travel {travel_mm:+.3f} mm"
    if rack_mm != 0.0:
        where += f", rack {rack_mm:+.3f} mm"
    return f"fails at {where}: {FAILURE_REASONS[code]}"
