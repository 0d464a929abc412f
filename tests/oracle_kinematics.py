"""An independent kinematics formulation, for tests and the benchmark baseline only.

Each pose is a generic nonlinear solve (scipy least squares, one pose at a time) of every
point-distance constraint of the mechanism, with the moving points as plain unknowns: no
circles, no knuckle frame, no branch bookkeeping. Continuation from the previous pose
keeps it on the assembly branch. The spin axis is carried as a point one millimetre out
along it, tied to the knuckle by its distances.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from hardpoint.names import POINT_INDEX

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

    Returns the moving points {name: (n, 3)} and "spin_axis" (n, 3).
    """
    sgn = 1.0 if side == "left" else -1.0
    fixed = {name: points[i] for name, i in POINT_INDEX.items()}
    spin0 = _design_spin_axis(static_camber_deg, static_toe_deg, sgn)
    design = {name: fixed[name] for name in MOVING[:-1]}
    design["spin_point"] = fixed["wheel_center"] + spin0
    lengths = [np.linalg.norm(design.get(a, fixed.get(a)) - design.get(b, fixed.get(b)))
               for a, b in LINKS]
    z_target0 = fixed["wheel_center"][2]
    travel = np.asarray(travel_mm, dtype=float)
    rack = np.broadcast_to(np.asarray(rack_mm, dtype=float), travel.shape)

    def residual(x: np.ndarray, z_target: float, rack_here: float) -> np.ndarray:
        moving = {name: x[3 * k:3 * k + 3] for k, name in enumerate(MOVING)}
        body = dict(fixed)
        body["tierod_inner"] = fixed["tierod_inner"] + np.array([0.0, rack_here, 0.0])
        out = []
        for (a, b), length in zip(LINKS, lengths, strict=True):
            pa = moving.get(a, body.get(a))
            pb = moving.get(b, body.get(b))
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
