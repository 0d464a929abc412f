"""The static equilibrium of a corner with compliant joints (bushings).

Model
-----
Three rigid bodies (lower arm, upper arm, knuckle with the wheel) move from a reference
pose, the rigid corner at the chosen travel. Each body's pose is a translation ``u`` (mm)
of its reference point and a rotation vector ``theta`` (rad, Rodrigues' formula) about it;
a point ``p`` of the body moves to ``p + u + (R(theta) - I)(p - c)``. The tie rod and the
spring/damper unit are two-force members between their two end points; an end whose joint
is a bushing is a free point ("node", 3 unknowns), a rigid end is the mounting point itself.

* A rigid joint is a constraint (the two points coincide); the two rigid pivots of an arm
  form a revolute joint (three equations at the front pivot, the two across the pivot axis
  at the rear one, so that no equation is redundant).
* A bushing stores ``1/2 [d; phi]^T K [d; phi]`` (:mod:`hardpoint.joints`): ``d`` the
  displacement of the wheel-side point from the chassis-side point in the vehicle frame,
  ``phi`` the wheel-side body's rotation vector (chassis pivots only).
* The tie rod keeps its length (a constraint); the spring stores ``1/2 k (L - L0)^2`` with
  ``L0`` its length in the reference pose (the loads are increments on the reference pose).
* Loads are forces fixed in the vehicle frame at points of the knuckle (a moment is a
  couple of two such forces), so the whole system is conservative.

Equilibrium is a stationary point of the energy on the constraints: Newton's method on
``grad E + J^T lambda = 0, g = 0``. The gradient and the constraint Jacobian are exact
(complex-step differentiation, no subtraction error); the Hessian is a central difference
of that exact gradient, so Newton converges to the exact equilibrium of the model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError, KinematicsError
from hardpoint.joints import ARM_PIVOTS, JOINT_DESCRIPTIONS, JointSet
from hardpoint.kinematics.solver import solve
from hardpoint.values import by_value

Num = npt.NDArray[Any]
"""A real or complex (complex-step) array."""

ROTATION_SCALE_MM = 1000.0
"""Unknown rotations are held as ``theta * ROTATION_SCALE_MM`` so every unknown is in mm."""

_H = 1e-20  # complex step
_FD_MM = 1e-4  # central-difference step of the Hessian, mm
BODIES: tuple[str, ...] = ("lca", "uca", "knuckle")


@by_value
@dataclass(frozen=True)
class Element:
    """One joint or link of the model.

    ``kind`` is ``"rigid"`` (constraint directions: the columns of ``axes``),
    ``"bushing"`` (stiffness ``k``),
    ``"rod"`` (tie rod length constraint) or ``"spring"``. ``a`` and ``b`` are the
    chassis-side and the wheel-side member (a body, a node or ``"chassis"``); ``point`` is
    the reference position of the joint (mm); ``point_b`` the far end for rods/springs."""

    name: str
    kind: str
    a: str
    b: str
    point: FloatArray
    point_b: FloatArray | None = None
    k: FloatArray | None = None
    axes: FloatArray | None = None
    length_mm: float = 0.0


@dataclass(eq=False)
class Model:
    """The assembled corner at one travel: unknowns, elements and the reference pose."""

    corner: Corner
    joints: JointSet
    travel_mm: float
    ref: dict[str, FloatArray]
    centre: dict[str, FloatArray]
    slots: dict[str, slice]
    elements: list[Element] = field(default_factory=list)
    n_q: int = 0
    n_g: int = 0

    def member_point(self, q: Num, member: str,
                     p0: FloatArray) -> Num:
        """Position (..., 3) of the point at reference ``p0`` of ``member`` for unknowns
        ``q`` (..., n_q), real or complex."""
        if member == "chassis":
            return np.broadcast_to(p0, (*q.shape[:-1], 3)).astype(q.dtype)
        s = self.slots[member]
        if member not in BODIES:
            return p0 + q[..., s]
        u = q[..., s.start:s.start + 3]
        rot = rotation(q[..., s.start + 3:s.stop] / ROTATION_SCALE_MM)
        arm = p0 - self.centre[member]
        moved: Num = p0 + u + np.einsum("...ij,j->...i", rot, arm) - arm
        return moved

    def rotation_vector(self, q: Num, member: str
                        ) -> Num:
        """Rotation vector (..., 3) of a body, rad (zero for the chassis and nodes)."""
        if member not in BODIES:
            return np.zeros((*q.shape[:-1], 3), dtype=q.dtype)
        s = self.slots[member]
        return q[..., s.start + 3:s.stop] / ROTATION_SCALE_MM


def rotation(theta: Num) -> Num:
    """Rotation matrices (..., 3, 3) of rotation vectors (..., 3) (Rodrigues), complex-safe."""
    t = np.sum(theta * theta, axis=-1)
    small = np.abs(t) < 1e-4
    ts = np.where(small, t, 0.0)
    a_series = 1 - ts / 6 + ts**2 / 120 - ts**3 / 5040 + ts**4 / 362880
    b_series = 0.5 - ts / 24 + ts**2 / 720 - ts**3 / 40320 + ts**4 / 3628800
    tl = np.where(small, 1.0, t)
    s = np.sqrt(tl)
    a = np.where(small, a_series, np.sin(s) / s)
    b = np.where(small, b_series, (1 - np.cos(s)) / tl)
    x, y, z = theta[..., 0], theta[..., 1], theta[..., 2]
    zero = np.zeros_like(x)
    k = np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1),
                  np.stack([-y, x, zero], -1)], -2)
    eye = np.broadcast_to(np.eye(3), k.shape)
    out: Num = eye + a[..., None, None] * k + b[..., None, None] * (k @ k)
    return out


def reference_pose(corner: Corner, travel_mm: float) -> dict[str, FloatArray]:
    """Every named point of the rigid corner at ``travel_mm`` (mm), and its spin axis.

    Raises
    ------
    KinematicsError
        If the rigid corner does not assemble at that travel.
    """
    n = max(2, int(np.ceil(abs(travel_mm) / 5.0)) + 1)
    path = np.linspace(0.0, travel_mm, n) if travel_mm != 0.0 else np.array([0.0])
    poses = solve(corner.points, path, static_camber_deg=corner.wheel.static_camber_deg,
                  static_toe_deg=corner.wheel.static_toe_deg, side=corner.side)
    if not poses.ok[0, -1]:
        raise KinematicsError(f"{corner.name}: {poses.failure(0) or 'does not assemble'} "
                              f"at travel {travel_mm:+g} mm")
    ref = {name: np.array(corner.point(name)) for name in
           ("uca_front", "uca_rear", "lca_front", "lca_rear", "tierod_inner", "top_mount")}
    for name in ("lca_outer", "uca_outer", "tierod_outer", "wheel_center", "lwr_strut_mount",
                 "spin_axis"):
        ref[name] = np.array(getattr(poses, name)[0, -1])
    for arm in ("lca", "uca"):
        ref[f"{arm}_pivot"] = 0.5 * (ref[f"{arm}_front"] + ref[f"{arm}_rear"])
    return ref


def _arm_elements(model: Model, arm: str) -> list[Element]:
    ref, joints = model.ref, model.joints
    pivot = f"{arm}_pivot"
    front, rear = f"{arm}_front", f"{arm}_rear"
    if joints.compliant(pivot):
        for other in (front, rear):
            if joints.compliant(other):
                raise InputError(joints.source, f"{other}", "bushing",
                                 f"give either {pivot} (one bushing) or {front}/{rear}, "
                                 f"not both")
        return [Element(pivot, "bushing", "chassis", arm, ref[pivot],
                        k=joints.stiffness[pivot].matrix)]
    out: list[Element] = []
    axis = ref[rear] - ref[front]
    axis = axis / np.linalg.norm(axis)
    across = np.linalg.svd(np.eye(3) - np.outer(axis, axis))[0][:, :2]
    rigid_front = not joints.compliant(front)
    for name in (front, rear):
        if joints.compliant(name):
            out.append(Element(name, "bushing", "chassis", arm, ref[name],
                               k=joints.stiffness[name].matrix))
        else:
            rows = across if (name == rear and rigid_front) else np.eye(3)
            out.append(Element(name, "rigid", "chassis", arm, ref[name], axes=rows))
    return out


def _two_force(model: Model, name: str, inner: str, outer: str, a: str, b: str,
               kind: str) -> list[Element]:
    """A tie rod or spring between the chassis-side end ``inner`` (on ``a``) and the
    wheel-side end ``outer`` (on ``b``), with its end joints."""
    ref, joints = model.ref, model.joints
    out: list[Element] = []
    ends = []
    for joint, member, node in ((inner, a, f"{name}_inner"), (outer, b, f"{name}_outer")):
        if joints.compliant(joint):
            k = np.zeros((6, 6))
            k[:3, :3] = joints.stiffness[joint].translational_n_per_mm
            pair = (member, node) if joint == inner else (node, member)
            out.append(Element(joint, "bushing", pair[0], pair[1], ref[joint], k=k))
            ends.append(node)
        else:
            ends.append(member)
    length = float(np.linalg.norm(ref[outer] - ref[inner]))
    out.append(Element(name, kind, ends[0], ends[1], ref[inner], point_b=ref[outer],
                       length_mm=length))
    return out


def build(corner: Corner, joints: JointSet, travel_mm: float) -> Model:
    """Assemble the model of ``corner`` with ``joints`` at ``travel_mm``."""
    ref = reference_pose(corner, travel_mm)
    centre = {
        "lca": np.mean([ref[p] for p in ("lca_front", "lca_rear", "lca_outer")], axis=0),
        "uca": np.mean([ref[p] for p in ("uca_front", "uca_rear", "uca_outer")], axis=0),
        "knuckle": np.array(ref["wheel_center"]),
    }
    model = Model(corner, joints, travel_mm, ref, centre, {})
    for arm in ("lca", "uca"):
        model.elements += _arm_elements(model, arm)
    for joint, arm in (("lca_outer", "lca"), ("uca_outer", "uca")):
        if joints.compliant(joint):
            k = np.zeros((6, 6))
            k[:3, :3] = joints.stiffness[joint].translational_n_per_mm
            model.elements.append(Element(joint, "bushing", arm, "knuckle", ref[joint], k=k))
        else:
            model.elements.append(Element(joint, "rigid", arm, "knuckle", ref[joint],
                                          axes=np.eye(3)))
    model.elements += _two_force(model, "tierod", "tierod_inner", "tierod_outer", "chassis",
                                 "knuckle", "rod")
    model.elements += _two_force(model, "spring", "top_mount", "lwr_strut_mount", "chassis",
                                 "lca", "spring")
    members = list(BODIES)
    members += sorted({m for e in model.elements for m in (e.a, e.b)
                       if m not in BODIES and m != "chassis"})
    start = 0
    for m in members:
        width = 6 if m in BODIES else 3
        model.slots[m] = slice(start, start + width)
        start += width
    model.n_q = start
    model.n_g = sum(e.axes.shape[1] if e.axes is not None else 1
                    for e in model.elements if e.kind in ("rigid", "rod"))
    return model


def _ends(model: Model, q: Num, e: Element
          ) -> tuple[Num, Num]:
    pb = e.point_b if e.point_b is not None else e.point
    return model.member_point(q, e.a, e.point), model.member_point(q, e.b, pb)


def deflection(model: Model, q: Num, e: Element
               ) -> Num:
    """A bushing's deflection ``[d; phi]`` (..., 6): mm and rad."""
    xa, xb = _ends(model, q, e)
    phi = model.rotation_vector(q, e.b) - model.rotation_vector(q, e.a)
    return np.concatenate([xb - xa, phi], axis=-1)


def energy(model: Model, q: Num,
           loads: list[tuple[FloatArray, FloatArray]]) -> Num:
    """Total potential energy (...,), N mm: bushings and spring minus the loads' work.

    ``loads`` are (reference point on the knuckle (3,), force (3,) N) pairs."""
    total = np.zeros(q.shape[:-1], dtype=q.dtype)
    spring_k = model.corner.vehicle.spring_stiffness_n_per_mm
    for e in model.elements:
        if e.kind == "bushing":
            z = deflection(model, q, e)
            assert e.k is not None
            total = total + 0.5 * np.einsum("...i,ij,...j->...", z, e.k, z)
        elif e.kind == "spring":
            xa, xb = _ends(model, q, e)
            d = xb - xa
            length = np.sqrt(np.sum(d * d, axis=-1))
            total = total + 0.5 * spring_k * (length - e.length_mm) ** 2
    for p0, force in loads:
        total = total - (model.member_point(q, "knuckle", p0) - p0) @ force
    return total


def constraints(model: Model, q: Num) -> Num:
    """Constraint values (..., n_g): rigid joints (mm) and the tie rod's length (mm)."""
    rows = []
    for e in model.elements:
        if e.kind == "rigid":
            xa, xb = _ends(model, q, e)
            assert e.axes is not None
            rows.append((xb - xa) @ e.axes)
        elif e.kind == "rod":
            xa, xb = _ends(model, q, e)
            d = xb - xa
            rows.append((np.sqrt(np.sum(d * d, axis=-1)) - e.length_mm)[..., None])
    if not rows:
        return np.zeros((*q.shape[:-1], 0), dtype=q.dtype)
    return np.concatenate(rows, axis=-1)


def gradient_and_jacobian(model: Model, q: FloatArray,
                          loads: list[tuple[FloatArray, FloatArray]]
                          ) -> tuple[FloatArray, FloatArray]:
    """Exact (complex-step) energy gradient (..., n_q) and constraint Jacobian
    (..., n_g, n_q) at unknowns ``q`` (..., n_q)."""
    n = model.n_q
    qc = q[..., None, :] + 1j * _H * np.eye(n)
    grad = np.imag(energy(model, qc, loads)) / _H
    jac = np.swapaxes(np.imag(constraints(model, qc)) / _H, -1, -2)
    return grad, jac


@by_value
@dataclass(frozen=True)
class Equilibrium:
    """A solved load case.

    Attributes
    ----------
    q : ndarray, shape (n_q,)
        The unknowns (mm; rotations times :data:`ROTATION_SCALE_MM`).
    multipliers : ndarray, shape (n_g,)
        Constraint forces (N), in the order of :func:`constraints`.
    iterations : int
    residual_n : float
        Largest generalised-force residual at the solution, N.
    """

    q: FloatArray
    multipliers: FloatArray
    iterations: int
    residual_n: float


def _kkt(model: Model, q: FloatArray, lam: FloatArray,
         loads: list[tuple[FloatArray, FloatArray]]) -> tuple[FloatArray, FloatArray]:
    """Residual (n_q + n_g,) and its Jacobian of the equilibrium equations."""
    n, m = model.n_q, model.n_g
    steps = np.concatenate([np.eye(n), -np.eye(n)]) * _FD_MM
    grads, jacs = gradient_and_jacobian(model, np.concatenate([q[None], q + steps]), loads)
    force = grads + np.einsum("...gi,g->...i", jacs, lam)
    hess = (force[1:n + 1] - force[n + 1:]).T / (2 * _FD_MM)
    hess = 0.5 * (hess + hess.T)
    jac = jacs[0]
    matrix = np.block([[hess, jac.T], [jac, np.zeros((m, m))]])
    g = np.real(constraints(model, q.astype(np.complex128)))
    return np.concatenate([force[0], g]), matrix


def mechanism(model: Model) -> str | None:
    """Describe the unresisted motion of the unloaded model, or None when its stiffness on
    the constraints is positive definite."""
    zero = np.zeros(model.n_q)
    _, matrix = _kkt(model, zero, np.zeros(model.n_g), [])
    n = model.n_q
    hess, jac = matrix[:n, :n], matrix[n:, :n]
    _, sv, vt = np.linalg.svd(jac)
    rank = int(np.sum(sv > 1e-9 * sv.max()))
    free = vt[rank:].T
    if free.shape[1] == 0:
        return None
    reduced = free.T @ hess @ free
    w, v = np.linalg.eigh(reduced)
    scale = max(float(np.max(np.abs(np.diag(hess)))), 1.0)
    if w[0] > 1e-9 * scale:
        return None
    mode = free @ v[:, 0]
    moved = max(model.slots, key=lambda mb: float(np.linalg.norm(mode[model.slots[mb]])))
    slack = [e.name for e in model.elements if e.kind == "bushing"
             and np.linalg.norm(deflection(model, 1e-3 * mode, e)) > 1e-9]
    joints = ", ".join(f"{j} ({JOINT_DESCRIPTIONS.get(j, j)})" for j in slack) or \
        "the joints of the " + moved
    return (f"the {moved} can move without resistance (a mechanism under load): the "
            f"stiffness of {joints} is singular in that motion")


def _newton(model: Model, loads: list[tuple[FloatArray, FloatArray]], z: FloatArray,
            max_iterations: int) -> Equilibrium | None:
    n = model.n_q
    scale = 1.0 + sum(float(np.linalg.norm(f)) for _, f in loads)
    for it in range(1, max_iterations + 1):
        r, matrix = _kkt(model, z[:n], z[n:], loads)
        try:
            step = np.linalg.solve(matrix, -r)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(step)):
            return None
        z = z + step
        if np.max(np.abs(step[:n])) < 1e-10 * (1.0 + np.max(np.abs(z[:n]))):
            r, _ = _kkt(model, z[:n], z[n:], loads)
            rotations = np.concatenate([z[model.slots[b]][3:] for b in BODIES
                                        if b in model.slots])
            if np.max(np.abs(r[:n])) > 1e-7 * scale or np.max(np.abs(r[n:]), initial=0.0) > 1e-9 \
                    or np.max(np.abs(rotations)) > 0.5 * ROTATION_SCALE_MM:  # 0.5 rad
                return None
            return Equilibrium(z[:n].copy(), z[n:].copy(), it, float(np.max(np.abs(r[:n]))))
    return None


def equilibrium(model: Model, loads: list[tuple[FloatArray, FloatArray]], *,
                max_iterations: int = 30) -> Equilibrium | None:
    """Solve the equilibrium under ``loads`` from the reference pose (in load steps of
    1, 1/4 or 1/16 of the load, each started from the last); None when Newton's method
    does not converge (the load drives the corner out of assembly)."""
    for n_steps in (1, 4, 16):
        z = np.zeros(model.n_q + model.n_g)
        eq = None
        for step in range(1, n_steps + 1):
            part = [(p, f * step / n_steps) for p, f in loads]
            eq = _newton(model, part, z, max_iterations)
            if eq is None:
                break
            z = np.concatenate([eq.q, eq.multipliers])
        if eq is not None:
            return eq
    return None


def knuckle_points(model: Model, q: FloatArray, points: FloatArray) -> FloatArray:
    """Positions (..., 3) of knuckle points given at their reference positions, mm."""
    return np.stack([np.real(model.member_point(q.astype(np.complex128), "knuckle", p))
                     for p in np.reshape(points, (-1, 3))]).reshape(np.shape(points))


def knuckle_rotation(model: Model, q: FloatArray) -> FloatArray:
    """The knuckle's rotation matrix (3, 3) from the reference pose."""
    return np.real(rotation(model.rotation_vector(q.astype(np.complex128), "knuckle")))


def _end_force(model: Model, q: FloatArray, e: Element, lam: FloatArray | None
               ) -> tuple[FloatArray, float | None]:
    """Force on the wheel-side member ``b`` of element ``e`` (3,), N, and a scalar: the
    tie rod's tension or the spring's compression (N)."""
    qc = q.astype(np.complex128)
    xa, xb = (np.real(x) for x in _ends(model, qc, e))
    if e.kind == "bushing":
        assert e.k is not None
        z = np.real(deflection(model, qc, e))
        return -(e.k @ z)[:3], None
    if e.kind == "rigid":
        assert e.axes is not None and lam is not None
        return -(e.axes @ lam), None
    d = xb - xa
    length = float(np.linalg.norm(d))
    unit = d / length
    if e.kind == "rod":
        assert lam is not None
        return -float(lam[0]) * unit, float(lam[0])
    compression = -model.corner.vehicle.spring_stiffness_n_per_mm * (length - e.length_mm)
    return compression * unit, compression


def element_forces(model: Model, eq: Equilibrium) -> dict[str, tuple[FloatArray, float | None]]:
    """Every joint's and link's force at the equilibrium: the force (3,) N the chassis-side
    member exerts on the wheel-side one (for the tie rod and spring: on the outer end), and
    the tie rod's tension / the spring's compression (N) where it applies."""
    out: dict[str, tuple[FloatArray, float | None]] = {}
    at = 0
    for e in model.elements:
        lam = None
        if e.kind in ("rigid", "rod"):
            width = e.axes.shape[1] if e.axes is not None else 1
            lam = eq.multipliers[at:at + width]
            at += width
        out[e.name] = _end_force(model, eq.q, e, lam)
    return out


def arm_pivots_given(joints: JointSet) -> tuple[str, ...]:
    """The single arm bushings (:data:`hardpoint.joints.ARM_PIVOTS`) ``joints`` uses."""
    return tuple(p for p in ARM_PIVOTS if joints.compliant(p))
