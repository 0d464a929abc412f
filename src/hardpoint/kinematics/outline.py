"""The corner drawn as lines: its links, the wheel rim, the tyre, the contact patch and the
front-view centres at each pose (for the 3-D views). Geometry only, no drawing."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.kinematics import alignment
from hardpoint.kinematics.alignment import ground_directions
from hardpoint.kinematics.solver import design_spin_axis
from hardpoint.values import by_value

if TYPE_CHECKING:
    from hardpoint.kinematics.sweep import Sweep


LINKS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("lower arm", ("lca_front", "lca_outer", "lca_rear")),
    ("upper arm", ("uca_front", "uca_outer", "uca_rear")),
    ("steering axis", ("lca_outer", "uca_outer")),
    ("knuckle", ("lca_outer", "tierod_outer", "uca_outer", "wheel_center", "lca_outer")),
    ("tie rod", ("tierod_inner", "tierod_outer")),
    ("spring/damper", ("top_mount", "lwr_strut_mount")),
)


def wheel_circle(corner: Corner, n: int = 73) -> FloatArray:
    """Points (n, 3), mm, of the unloaded wheel rim circle at the design position."""
    spin = design_spin_axis(np.radians(corner.wheel.static_camber_deg),
                            np.radians(corner.wheel.static_toe_deg), corner.side)
    a = np.cross(spin, [0.0, 0.0, 1.0])
    a /= np.linalg.norm(a)
    b = np.cross(spin, a)
    t = np.linspace(0.0, 2.0 * np.pi, n)
    r = corner.wheel.unloaded_radius_mm
    ring = corner.point("wheel_center") + r * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
    return np.asarray(ring, dtype=np.float64)


def tyre_circles(wheel_center: FloatArray, spin_axis: FloatArray, radius_mm: float,
                 width_mm: float, n: int = 37) -> tuple[FloatArray, FloatArray]:
    """Inner and outer sidewall circles (n, 3), mm, of a tyre drawn as a cylinder.

    Parameters
    ----------
    wheel_center : ndarray, shape (3,)
    spin_axis : ndarray, shape (3,)
        Unit spin axis (outboard).
    radius_mm, width_mm : float
        Drawn radius and width of the tyre, mm.
    """
    s = spin_axis / np.linalg.norm(spin_axis)
    a = np.cross(s, [0.0, 0.0, 1.0])
    a /= np.linalg.norm(a)
    b = np.cross(s, a)
    t = np.linspace(0.0, 2.0 * np.pi, n)
    ring = radius_mm * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
    half = 0.5 * width_mm * s
    return wheel_center - half + ring, wheel_center + half + ring


def contact_patch(contact: FloatArray, spin_axis: FloatArray, half_length_mm: float,
                  width_mm: float, side: float = 1.0) -> FloatArray:
    """Corners (5, 3), mm, of the contact patch rectangle on the ground (closed outline).

    ``half_length_mm`` along the wheel heading, ``width_mm`` across it, centred on the
    contact point.
    """
    forward, outboard = ground_directions(spin_axis[None, :], side)
    f, o = forward[0] * half_length_mm, outboard[0] * 0.5 * width_mm
    c = contact
    return np.array([c + f + o, c - f + o, c - f - o, c + f - o, c + f + o])


@by_value
@dataclass(frozen=True)
class PoseOutline:
    """Everything the 3-D view draws of one design at one travel position (mm).

    Attributes
    ----------
    travel_mm : float
    points : dict of str to ndarray (3,)
        The eleven hardpoints at this pose (body points fixed, knuckle points moved).
    members : dict of str to ndarray (k, 3)
        Polyline of each member of :data:`LINKS`.
    tyre_inner, tyre_outer : ndarray, shape (n, 3)
        Sidewall circles of the tyre (loaded radius, drawn width).
    patch : ndarray, shape (5, 3)
        Contact-patch outline on the ground.
    contact : ndarray, shape (3,)
    instant_centre, roll_centre : ndarray, shape (3,)
        Front-view instant centre and roll centre, drawn in the plane x = wheel-centre x;
        NaN when at infinity.
    """

    travel_mm: float
    points: dict[str, FloatArray]
    members: dict[str, FloatArray]
    tyre_inner: FloatArray
    tyre_outer: FloatArray
    patch: FloatArray
    contact: FloatArray
    instant_centre: FloatArray
    roll_centre: FloatArray


def pose_outlines(corner: Corner, result: Sweep, *, tyre_width_mm: float,
                  patch_half_length_mm: float) -> list[PoseOutline]:
    """The outline of ``corner`` at every solved travel sample of its single-corner sweep.

    Parameters
    ----------
    corner : Corner
    result : Sweep
        ``sweep(corner, travel)`` of this corner (one design).
    tyre_width_mm : float
        Drawn width of the tyre and of its contact patch, mm (a drawing size only).
    patch_half_length_mm : float
        Contact half-length a, mm.
    """
    p = result.poses
    sgn = 1.0 if corner.side == "left" else -1.0
    moving = ("lca_outer", "uca_outer", "tierod_outer", "wheel_center", "lwr_strut_mount",
              "tierod_inner")
    out = []
    for i, travel in enumerate(p.travel_mm):
        if not p.ok[0, i]:
            continue
        pts = {name: np.asarray(v, dtype=np.float64) for name, v in corner.point_dict().items()}
        pts.update({name: getattr(p, name)[0, i] for name in moving})
        spin = p.spin_axis[0, i]
        wc = pts["wheel_center"]
        contact = alignment.contact_point(wc, spin, corner.wheel.loaded_radius_mm)
        inner, outer = tyre_circles(wc, spin, corner.wheel.loaded_radius_mm, tyre_width_mm)
        ic, rc = alignment.front_view_centres_mm(
            pts["lca_front"], pts["lca_rear"], pts["lca_outer"], pts["uca_front"],
            pts["uca_rear"], pts["uca_outer"], contact)
        out.append(PoseOutline(
            travel_mm=float(travel), points=pts,
            members={link: np.array([pts[n] for n in names]) for link, names in LINKS},
            tyre_inner=inner, tyre_outer=outer,
            patch=contact_patch(contact, spin, patch_half_length_mm, tyre_width_mm, sgn),
            contact=contact, instant_centre=np.array([wc[0], *ic]),
            roll_centre=np.array([wc[0], *rc])))
    return out
