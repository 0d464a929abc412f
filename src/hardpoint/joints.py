"""Joint stiffness of a corner: which joints are bushings, and their linear 6x6 stiffness.

Every joint of the rigid model is a point connection (:data:`JOINTS`). A joint that is
not listed in :class:`JointSet` is rigid in translation and free in rotation, as in the
kinematics. A listed joint is a linear bushing: its 6x6 stiffness acts on the deflection
``[d; phi]`` of the outer body relative to the inner one, where ``d`` (mm) is the
displacement of the joint point on the outer body from the point on the inner body and
``phi`` (rad) is the rotation vector of the outer body's rotation from the reference pose
(the inner body of a rotational stiffness is always the chassis); the energy is
``1/2 [d; phi]^T K [d; phi]``. See ``docs/compliance.md``.

Units: translational block N/mm, rotational block N mm/rad, coupling block N/rad; the
matrix is held in the vehicle frame (x rearward, y right, z up).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.values import by_value

CHASSIS_PIVOTS: tuple[str, ...] = ("lca_front", "lca_rear", "uca_front", "uca_rear")
"""Pivots of the arms on the chassis: bushings with a full 6x6 stiffness."""

ARM_PIVOTS: tuple[str, ...] = ("lca_pivot", "uca_pivot")
"""One bushing per arm at the midpoint of its two chassis pivots (Chrono's model of an arm
bushing); given instead of that arm's front and rear pivots. Full 6x6 stiffness."""

POINT_JOINTS: tuple[str, ...] = ("lca_outer", "uca_outer", "tierod_inner", "tierod_outer",
                                 "top_mount", "lwr_strut_mount")
"""Ball joints, tie-rod ends and the spring/damper mounts: spherical joints, so only their
translational stiffness (3x3) may be given; they carry no moment."""

JOINTS: tuple[str, ...] = (*CHASSIS_PIVOTS, *ARM_PIVOTS, *POINT_JOINTS)
"""Every joint that may be given a stiffness."""

JOINT_DESCRIPTIONS: dict[str, str] = {
    "lca_front": "lower arm front pivot (chassis bushing)",
    "lca_rear": "lower arm rear pivot (chassis bushing)",
    "uca_front": "upper arm front pivot (chassis bushing)",
    "uca_rear": "upper arm rear pivot (chassis bushing)",
    "lca_pivot": "lower arm bushing at the midpoint of its pivots",
    "uca_pivot": "upper arm bushing at the midpoint of its pivots",
    "lca_outer": "lower ball joint",
    "uca_outer": "upper ball joint",
    "tierod_inner": "tie-rod inner end",
    "tierod_outer": "tie-rod outer end",
    "top_mount": "spring/damper top mount",
    "lwr_strut_mount": "spring/damper lower mount",
}


@by_value
@dataclass(frozen=True)
class JointStiffness:
    """Linear stiffness of one bushing.

    Attributes
    ----------
    matrix : ndarray, shape (6, 6)
        Symmetric stiffness in the vehicle frame acting on ``[d (mm); phi (rad)]``: N/mm,
        N/rad (coupling) and N mm/rad. Its translational block is positive definite; the
        rotational rows are zero for a spherical joint (:data:`POINT_JOINTS`).
    """

    matrix: FloatArray

    def __post_init__(self) -> None:
        m = np.array(self.matrix, dtype=np.float64)
        if m.shape != (6, 6):
            raise ValueError(f"a joint stiffness is 6x6, got {m.shape}")
        m.setflags(write=False)
        object.__setattr__(self, "matrix", m)

    @classmethod
    def diagonal(cls, translational_n_per_mm: npt.ArrayLike,
                 rotational_n_mm_per_rad: npt.ArrayLike = 0.0,
                 axes: npt.ArrayLike | None = None) -> JointStiffness:
        """A bushing with diagonal stiffness in a joint frame.

        Parameters
        ----------
        translational_n_per_mm, rotational_n_mm_per_rad : float or array_like, shape (3,)
            Stiffness along / about the joint frame's axes 1, 2, 3.
        axes : array_like, shape (3, 3), optional
            Columns: the joint frame's unit axes in the vehicle frame (default: the vehicle
            frame itself).
        """
        e = np.eye(3) if axes is None else np.asarray(axes, dtype=np.float64)
        kt = np.broadcast_to(np.asarray(translational_n_per_mm, dtype=np.float64), (3,))
        kr = np.broadcast_to(np.asarray(rotational_n_mm_per_rad, dtype=np.float64), (3,))
        m = np.zeros((6, 6))
        m[:3, :3] = e @ np.diag(kt) @ e.T
        m[3:, 3:] = e @ np.diag(kr) @ e.T
        return cls(m)

    @property
    def translational_n_per_mm(self) -> FloatArray:
        """The translational block, shape (3, 3), N/mm."""
        return self.matrix[:3, :3]

    @property
    def has_rotation(self) -> bool:
        """True if any rotational or coupling entry is nonzero."""
        return bool(np.any(self.matrix[3:, :] != 0.0) or np.any(self.matrix[:, 3:] != 0.0))


@by_value
@dataclass(frozen=True)
class JointSet:
    """The bushings of a corner; every joint not in ``stiffness`` is rigid.

    Attributes
    ----------
    stiffness : dict of str to JointStiffness
        Keys from :data:`JOINTS`.
    source : str
        Where the values come from (a file and table, or "rigid").
    assumption : str or None
        Set when the values are assumptions rather than data: the outputs repeat it.
    """

    stiffness: dict[str, JointStiffness] = field(default_factory=dict)
    source: str = "rigid"
    assumption: str | None = None

    @property
    def rigid(self) -> bool:
        """True when every joint is rigid."""
        return not self.stiffness

    def compliant(self, joint: str) -> bool:
        """True if ``joint`` is a bushing."""
        return joint in self.stiffness


RIGID = JointSet()
"""Every joint rigid (the kinematic model)."""


__all__ = ["ARM_PIVOTS", "CHASSIS_PIVOTS", "JOINTS", "JOINT_DESCRIPTIONS", "POINT_JOINTS",
           "RIGID", "JointSet", "JointStiffness"]
