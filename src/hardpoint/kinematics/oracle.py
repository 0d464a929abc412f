"""An independent kinematics formulation: the library's second, generic solver.

It is used to check the main solver (:mod:`hardpoint.kinematics.solver`): by the tests,
by the benchmark baseline and by the verification section of the study report. Each pose
is a generic nonlinear solve (scipy least squares, one pose at a time) of every
point-distance constraint of the mechanism, with the moving points as plain unknowns: no
circles, no knuckle frame, no branch bookkeeping. Continuation from the previous pose
keeps it on the assembly branch. The spin axis is carried as a point one millimetre out
along it, tied to the knuckle by its distances.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.kinematics import alignment
from hardpoint.names import POINT_INDEX
from hardpoint.values import by_value

# unknown moving points, 3 coordinates each
MOVING = ("lca_outer", "lwr_strut_mount", "uca_outer", "tierod_outer", "wheel_center", "spin_point")

# (point, point) pairs whose distance is fixed; "tierod_inner" is fixed to the body
LINKS = (
    ("lca_outer", "lca_front"), ("lca_outer", "lca_rear"),
    ("lwr_strut_mount", "lca_front"), ("lwr_strut_mount", "lca_rear"),
    ("lwr_strut_mount", "lca_outer"),
    ("uca_outer", "uca_front"), ("uca_outer", "uca_rear"), ("uca_outer", "lca_outer"),
    ("tierod_outer", "tierod_inner"), ("tierod_outer", "lca_outer"), ("tierod_outer", "uca_outer"),
    ("wheel_center", "lca_outer"), ("wheel_center", "uca_outer"), ("wheel_center", "tierod_outer"),
    ("spin_point", "lca_outer"), ("spin_point", "uca_outer"), ("spin_point", "tierod_outer"),
)


def _design_spin_axis(camber_deg: float, toe_deg: float, side: float) -> np.ndarray:
    g, d = np.radians(camber_deg), np.radians(toe_deg)
    return np.array([-np.sin(d) * np.cos(g), -side * np.cos(d) * np.cos(g), -np.sin(g)])


def solve_pose_by_pose(
    points: np.ndarray, travel_mm: np.ndarray, *, static_camber_deg: float = 0.0,
    static_toe_deg: float = 0.0, rack_mm: float = 0.0, side: str = "left",
) -> dict[str, np.ndarray]:
    """Solve one design (11, 3) at each travel (n,), marching out from the design position.

    Parameters
    ----------
    points : ndarray, shape (11, 3)
        Hardpoints, mm, in the order of :data:`hardpoint.names.POINTS`.
    travel_mm : ndarray, shape (n,)
        Wheel-centre travel from the design position, jounce +, mm.
    static_camber_deg, static_toe_deg : float
        Wheel alignment at the design position, deg.
    rack_mm : float or ndarray (n,)
        Rack travel (tie-rod inner point along +y), mm.
    side : {"left", "right"}

    Returns
    -------
    dict of str to ndarray
        The moving points ``{name: (n, 3)}`` and ``"spin_axis"`` (n, 3), unit length.
    """
    sgn = 1.0 if side == "left" else -1.0
    fixed = {name: points[i] for name, i in POINT_INDEX.items()}
    spin0 = _design_spin_axis(static_camber_deg, static_toe_deg, sgn)
    design = {name: fixed[name] for name in MOVING[:-1]}
    design["spin_point"] = fixed["wheel_center"] + spin0
    def where(name: str) -> np.ndarray:
        return np.asarray(design[name] if name in design else fixed[name], dtype=np.float64)

    lengths = [float(np.linalg.norm(where(a) - where(b))) for a, b in LINKS]
    z_target0 = fixed["wheel_center"][2]
    travel = np.asarray(travel_mm, dtype=float)
    rack = np.broadcast_to(np.asarray(rack_mm, dtype=float), travel.shape)

    def residual(x: np.ndarray, z_target: float, rack_here: float) -> np.ndarray:
        moving = {name: x[3 * k:3 * k + 3] for k, name in enumerate(MOVING)}
        body = dict(fixed)
        body["tierod_inner"] = fixed["tierod_inner"] + np.array([0.0, rack_here, 0.0])
        out = []
        for (a, b), length in zip(LINKS, lengths, strict=True):
            pa = moving[a] if a in moving else body[a]
            pb = moving[b] if b in moving else body[b]
            out.append((np.sum((pa - pb) ** 2) - length**2) / (2.0 * length))
        out.append(moving["wheel_center"][2] - z_target)
        return np.array(out)

    x_design = np.concatenate([design[name] for name in MOVING])
    result = np.full((travel.size, len(MOVING) * 3), np.nan)
    start = int(np.argmin(np.abs(travel) + np.abs(rack)))
    for order in (range(start, travel.size), range(start - 1, -1, -1)):
        x = x_design.copy()
        for i in order:
            sol = least_squares(residual, x, args=(z_target0 + travel[i], rack[i]), method="lm",
                                xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
            x = sol.x
            result[i] = x
    out = {name: result[:, 3 * k:3 * k + 3] for k, name in enumerate(MOVING)}
    out["spin_axis"] = out["spin_point"] - out["wheel_center"]
    return out


@by_value
@dataclass(frozen=True)
class Agreement:
    """The oracle against the main solver at sampled poses of one design.

    Attributes
    ----------
    travel_mm : ndarray, shape (n,)
        The sampled travel positions, mm.
    camber_diff_deg, toe_diff_deg : ndarray, shape (n,)
        Main solver minus oracle, deg.
    point_diff_mm : ndarray, shape (n,)
        Largest distance between the two solvers' moving hardpoints, mm.
    """

    travel_mm: FloatArray
    camber_diff_deg: FloatArray
    toe_diff_deg: FloatArray
    point_diff_mm: FloatArray

    @property
    def max_angle_diff_deg(self) -> float:
        """Largest |difference| of camber or toe over the samples, deg."""
        return float(np.max(np.abs(np.concatenate([self.camber_diff_deg, self.toe_diff_deg]))))

    @property
    def max_point_diff_mm(self) -> float:
        """Largest hardpoint distance over the samples, mm."""
        return float(np.max(self.point_diff_mm))


def camber_toe_deg(corner: Corner, travel_mm: npt.ArrayLike) -> tuple[FloatArray, FloatArray,
                                                                      dict[str, FloatArray]]:
    """Camber and toe (n,), deg, of ``corner`` through ``travel_mm`` by the oracle alone."""
    w = corner.wheel
    sol = solve_pose_by_pose(corner.points, np.asarray(travel_mm, dtype=float),
                             static_camber_deg=w.static_camber_deg,
                             static_toe_deg=w.static_toe_deg, side=corner.side)
    sgn = 1.0 if corner.side == "left" else -1.0
    return (alignment.camber_deg(sol["spin_axis"]), alignment.toe_deg(sol["spin_axis"], sgn),
            sol)


def agreement(corner: Corner, travel_mm: npt.ArrayLike) -> Agreement:
    """Compare the main solver with the oracle on the poses ``travel_mm`` (n,) of ``corner``.

    Both solve the same travel positions independently; the differences are those of the
    main solver's camber, toe and moving hardpoints from the oracle's.
    """
    from hardpoint.kinematics.sweep import sweep

    travel = np.asarray(travel_mm, dtype=float)
    camber, toe, sol = camber_toe_deg(corner, travel)
    main = sweep(corner, travel)
    dist = np.zeros(travel.size)
    for name in MOVING[:-1]:
        d = np.linalg.norm(getattr(main.poses, name)[0] - sol[name], axis=-1)
        dist = np.maximum(dist, d)
    return Agreement(travel, np.asarray(main.camber_deg) - camber,
                     np.asarray(main.toe_deg) - toe, dist)
