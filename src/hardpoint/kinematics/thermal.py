"""Thermal expansion of a corner: the hardpoints and static alignment at another temperature.

The corner is assembled and aligned at the reference temperature T0 (its drawn hardpoints
and the wheel's static camber and toe hold there) and is not re-aligned. At a temperature T
every part grows about its own mounting by ``s = 1 + alpha (T - T0)`` with its own linear
coefficient ``alpha`` (:class:`~hardpoint.corner.Materials`):

* **chassis** (``uca_front``, ``uca_rear``, ``lca_front``, ``lca_rear``, ``tierod_inner``,
  ``top_mount``): scaled by ``s_c`` about the chassis centre :func:`chassis_centre_mm`, the
  point of the vehicle's centre plane y = 0 at the mean x and z of these six pickups. The
  chassis is symmetric about its centre plane, so a free chassis grows away from it (left
  and right pickups move apart alike). Along x and z a free body has no fixed point; moving
  the centre there only translates the whole corner, which changes no alignment angle, no
  travel (measured from the design position) and no offset measured from the contact point.
* **arms** (each wishbone's two links from its pickups to its ball joint, and the tie rod):
  each link length scaled by ``s_a``. The spring's lower mount ``lwr_strut_mount`` keeps
  its coordinates in the lower arm's frame (pivot axis, ball-joint direction) scaled by
  ``s_a`` about ``lca_front``.
* **knuckle** (``lca_outer``, ``uca_outer``, ``tierod_outer``, ``wheel_center`` and the spin
  axis as one rigid body): its shape scaled by ``s_k``. Where it sits then follows from the
  links, so the centre of that scaling does not matter.

The parts no longer fit the drawn pose, so the corner is re-assembled exactly at the same
lower-arm angle about its pivot axis as at the reference temperature: the lower ball joint
at the link lengths from the two pickups (in the half-plane of the drawn ball joint), the
upper ball joint on its circle at the knuckle's kingpin length from it, and the knuckle
turned about the kingpin axis until the tie rod has its length (each a circle-sphere
intersection in closed form, the root nearest the drawn pose). The knuckle moves as the
rigid rotation ``R`` (times ``s_k``) of its drawn shape, so the wheel's spin axis, fixed in
the knuckle, is ``R`` times the drawn one: the static camber and toe the corner then has,
with the shims and the tie-rod length set at T0 (the :func:`~hardpoint.kinematics.alignment.
as_built_alignment_deg` model of a built corner that was not re-aligned). Wheel travel is
measured from this new design position.

With one coefficient for every part the result is the drawn corner scaled by ``s`` about
the chassis centre, with the same angles at the same arm positions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import Corner, Materials
from hardpoint.errors import KinematicsError
from hardpoint.kinematics.alignment import camber_deg, toe_deg
from hardpoint.names import POINT_INDEX

CHASSIS_POINTS: tuple[str, ...] = ("uca_front", "uca_rear", "lca_front", "lca_rear",
                                   "tierod_inner", "top_mount")
"""The pickups carried by the chassis."""

_CH = [POINT_INDEX[p] for p in CHASSIS_POINTS]
_LF, _LR, _LO = POINT_INDEX["lca_front"], POINT_INDEX["lca_rear"], POINT_INDEX["lca_outer"]
_UF, _UR, _UO = POINT_INDEX["uca_front"], POINT_INDEX["uca_rear"], POINT_INDEX["uca_outer"]
_TI, _TO = POINT_INDEX["tierod_inner"], POINT_INDEX["tierod_outer"]
_SM, _WC = POINT_INDEX["lwr_strut_mount"], POINT_INDEX["wheel_center"]


@dataclass(frozen=True, eq=False)
class ExpandedCorners:
    """Hardpoints and static alignment of a batch of designs at one temperature.

    Attributes
    ----------
    points : ndarray, shape (n, 11, 3)
        Re-assembled hardpoints at the temperature, mm (the drawn ones where not ``ok``).
    static_camber_deg, static_toe_deg : ndarray, shape (n,)
        Camber and toe at the new design position, deg (the drawn ones where not ``ok``).
    rotation : ndarray, shape (n, 3, 3)
        The knuckle's rotation from its drawn pose.
    ok : ndarray of bool, shape (n,)
        Whether the parts assemble at this temperature.
    """

    points: FloatArray
    static_camber_deg: FloatArray
    static_toe_deg: FloatArray
    rotation: FloatArray
    ok: BoolArray


def chassis_centre_mm(points: npt.ArrayLike) -> FloatArray:
    """The chassis centre of hardpoints (..., 11, 3): (mean x, 0, mean z) of the chassis
    pickups, mm, shape (..., 3)."""
    pts = np.asarray(points, dtype=np.float64)
    centre = np.asarray(pts[..., _CH, :].mean(axis=-2), dtype=np.float64)
    centre[..., 1] = 0.0
    return centre


def scale_factors(materials: Materials, temperature_c: float) -> tuple[float, float, float]:
    """``(s_chassis, s_arms, s_knuckle) = 1 + alpha (T - T0)`` of each part, -."""
    dt = float(temperature_c) - materials.value("reference_temperature_c")
    return tuple(1.0 + materials.value(f"{part}_expansion_per_k") * dt  # type: ignore[return-value]
                 for part in ("chassis", "arms", "knuckle"))


def _unit(v: FloatArray) -> FloatArray:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True), dtype=np.float64)


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(np.einsum("...i,...i->...", a, b), dtype=np.float64)


def _radial(origin: FloatArray, axis: FloatArray, p: FloatArray) -> FloatArray:
    """Unit vector from the axis through ``origin`` (unit ``axis``) towards ``p``."""
    rel = p - origin
    return _unit(rel - _dot(rel, axis)[..., None] * axis)


def _on_links(front: FloatArray, rear: FloatArray, a: FloatArray, b: FloatArray,
              direction: FloatArray) -> tuple[FloatArray, BoolArray]:
    """The point at distances ``a`` from ``front`` and ``b`` from ``rear`` in the half-plane
    of the axis towards ``direction`` (unit, normal to the axis), and whether it exists."""
    axis = rear - front
    d = np.linalg.norm(axis, axis=-1)
    t = (a * a - b * b + d * d) / (2.0 * d)
    rho2 = a * a - t * t
    ok = rho2 > 0.0
    rho = np.sqrt(np.where(ok, rho2, 0.0))
    return front + t[..., None] * axis / d[..., None] + rho[..., None] * direction, ok


def _circle_sphere(centre: FloatArray, radius: FloatArray, e1: FloatArray, e2: FloatArray,
                   q: FloatArray, length: FloatArray) -> tuple[FloatArray, BoolArray]:
    """The point of the circle ``centre + radius (cos e1 + sin e2)`` at ``length`` from
    ``q``, the root nearest the angle 0; ``A cos + B sin = D`` solved in closed form."""
    d = centre - q
    a = 2.0 * radius * _dot(e1, d)
    b = 2.0 * radius * _dot(e2, d)
    rhs = length * length - _dot(d, d) - radius * radius
    rho2 = a * a + b * b
    disc = rho2 - rhs * rhs
    ok = (disc >= 0.0) & (rho2 > 0.0)
    root = np.sqrt(np.where(ok, disc, 0.0))
    cos_p, sin_p = (a * rhs - b * root) / rho2, (b * rhs + a * root) / rho2
    cos_m, sin_m = (a * rhs + b * root) / rho2, (b * rhs - a * root) / rho2
    plus = cos_p >= cos_m
    cos_a, sin_a = np.where(plus, cos_p, cos_m), np.where(plus, sin_p, sin_m)
    point = centre + radius[..., None] * (cos_a[..., None] * e1 + sin_a[..., None] * e2)
    return point, ok


def _knuckle_frame(lower: FloatArray, upper: FloatArray, tie: FloatArray) -> FloatArray:
    """Orthonormal frame (..., 3, 3) of the knuckle, columns: the kingpin axis, towards the
    tie-rod end normal to it, and their cross product."""
    k = _unit(upper - lower)
    e = _radial(lower, k, tie)
    return np.stack([k, e, np.cross(k, e)], axis=-1)


def _norm(v: FloatArray) -> FloatArray:
    return np.asarray(np.linalg.norm(v, axis=-1), dtype=np.float64)


def _assemble(p: FloatArray, sc: float, sa: float, sk: float
              ) -> tuple[FloatArray, FloatArray, BoolArray]:
    """The re-assembled hardpoints (n, 11, 3), the knuckle's rotation (n, 3, 3) and whether
    every circle meets its sphere (n,); see the module."""
    centre = chassis_centre_mm(p)[:, None, :]
    new = np.array(p)
    new[:, _CH] = centre + sc * (p[:, _CH] - centre)
    lf, lr, uf, ur, ti = (new[:, i] for i in (_LF, _LR, _UF, _UR, _TI))
    lo_0, uo_0, to_0, wc_0 = (p[:, i] for i in (_LO, _UO, _TO, _WC))
    # the lower ball joint at the same lower-arm angle (chassis scaling keeps the axis)
    u_l = _unit(p[:, _LR] - p[:, _LF])
    e_l = _radial(p[:, _LF], u_l, lo_0)
    lo, ok_l = _on_links(lf, lr, sa * _norm(lo_0 - p[:, _LF]), sa * _norm(lo_0 - p[:, _LR]), e_l)
    # the upper ball joint on its circle, at the knuckle's kingpin length from it
    u_u = _unit(p[:, _UR] - p[:, _UF])
    e_u = _radial(p[:, _UF], u_u, uo_0)
    on_circle, ok_c = _on_links(uf, ur, sa * _norm(uo_0 - p[:, _UF]),
                                sa * _norm(uo_0 - p[:, _UR]), e_u)
    c_u = uf + _dot(on_circle - uf, u_u)[:, None] * u_u
    uo, ok_u = _circle_sphere(c_u, _norm(on_circle - c_u), e_u, np.cross(u_u, e_u), lo,
                              sk * _norm(uo_0 - lo_0))
    # the knuckle turned about the kingpin axis until the tie rod has its length
    frame_0 = _knuckle_frame(lo_0, uo_0, to_0)
    t_local = np.einsum("nji,nj->ni", frame_0, to_0 - lo_0)  # (along k, radial, 0)
    k = _unit(uo - lo)
    e_ref = _radial(lo, k, lo + np.einsum("nij,nj->ni", frame_0, t_local * [0.0, 1.0, 0.0]))
    to, ok_t = _circle_sphere(lo + sk * t_local[:, :1] * k, sk * t_local[:, 1], e_ref,
                              np.cross(k, e_ref), ti, sa * _norm(to_0 - p[:, _TI]))
    rotation = np.einsum("nij,nkj->nik", _knuckle_frame(lo, uo, to), frame_0)
    new[:, _LO], new[:, _UO], new[:, _TO] = lo, uo, to
    new[:, _WC] = lo + sk * np.einsum("nij,nj->ni", rotation, wc_0 - lo_0)
    # the spring's lower mount: the lower arm's frame (pivot axis, ball-joint half-plane) is
    # the drawn one at the same arm angle, so its coordinates there scale about lca_front
    new[:, _SM] = lf + sa * (p[:, _SM] - p[:, _LF])
    return new, rotation, ok_l & ok_c & ok_u & ok_t


def expand_points(points: npt.ArrayLike, scales: tuple[float, float, float],
                  static_deg: tuple[float, float], side: str = "left") -> ExpandedCorners:
    """Re-assemble drawn corners with their parts scaled (see the module).

    Parameters
    ----------
    points : array_like, shape (n, 11, 3) or (11, 3)
        Drawn hardpoints at the reference temperature, mm.
    scales : (s_chassis, s_arms, s_knuckle)
        Length ratio of each part to the reference temperature, -
        (:func:`scale_factors`).
    static_deg : (camber, toe)
        The static alignment set at the reference temperature, deg.
    side : {"left", "right"}

    Returns
    -------
    ExpandedCorners
        Leading shape (n,) (n = 1 for one corner). With every scale exactly 1 (a zero
        coefficient, or the reference temperature) the drawn corners themselves.
    """
    from hardpoint.kinematics.solver import design_spin_axis  # numba loads on first use

    p = np.asarray(points, dtype=np.float64)
    p = p[None] if p.ndim == 2 else p
    sc, sa, sk = (float(s) for s in scales)
    n = p.shape[0]
    if sc == sa == sk == 1.0:  # no growth: the drawn corner itself, exactly
        return ExpandedCorners(np.array(p), np.full(n, float(static_deg[0])),
                               np.full(n, float(static_deg[1])),
                               np.broadcast_to(np.eye(3), (n, 3, 3)).copy(), np.ones(n, bool))
    with np.errstate(invalid="ignore", divide="ignore"):  # a part that cannot reach: not ok
        new, rotation, ok = _assemble(p, sc, sa, sk)
    spin_0 = design_spin_axis(np.radians(static_deg[0]), np.radians(static_deg[1]), side)
    spin = np.einsum("nij,j->ni", rotation, spin_0)
    sign = 1.0 if side == "left" else -1.0
    ok = ok & np.all(np.isfinite(new), axis=(1, 2))
    camber = np.where(ok, camber_deg(spin), static_deg[0])
    toe = np.where(ok, toe_deg(spin, sign), static_deg[1])
    new = np.where(ok[:, None, None], new, p)
    return ExpandedCorners(new, camber, toe, rotation, ok)


def expanded_corner(corner: Corner, temperature_c: float, materials: Materials | None = None,
                    name: str | None = None) -> Corner:
    """``corner`` at ``temperature_c`` degC: the re-assembled hardpoints, and the wheel's
    static camber and toe as the knuckle now carries the spin axis (not re-aligned). The
    baseline it was optimised from stays the one at the reference temperature.

    Raises
    ------
    KinematicsError
        If the parts cannot be assembled at that temperature.
    """
    import dataclasses

    mat = materials if materials is not None else (corner.materials or Materials())
    out = expand_points(corner.points, scale_factors(mat, temperature_c),
                        (corner.wheel.static_camber_deg, corner.wheel.static_toe_deg),
                        corner.side)
    if not out.ok[0]:
        raise KinematicsError(f"{corner.name}: the parts cannot be assembled at "
                              f"{temperature_c:g} degC (an arm or the tie rod no longer "
                              "reaches; check the [materials] coefficients)")
    wheel = dataclasses.replace(corner.wheel, static_camber_deg=float(out.static_camber_deg[0]),
                                static_toe_deg=float(out.static_toe_deg[0]))
    base = corner.reference()
    return dataclasses.replace(corner, points=out.points[0], wheel=wheel,
                               name=name or f"{corner.name}@{temperature_c:g}C",
                               baseline_points=np.array(base.points),
                               baseline_name=base.name)


__all__ = ["CHASSIS_POINTS", "ExpandedCorners", "chassis_centre_mm", "expand_points",
           "expanded_corner", "scale_factors"]
