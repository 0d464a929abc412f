"""Exact rigid-link kinematics of a double-wishbone corner, vectorised over designs and travel.

The mechanism
-------------
* The lower arm turns about its pivot axis ``lca_front -> lca_rear`` by the angle theta;
  ``lca_outer`` and ``lwr_strut_mount`` ride on it (circles about that axis).
* The upper ball joint ``uca_outer`` lies on its circle about ``uca_front -> uca_rear`` and
  at the kingpin length from ``lca_outer``: a circle-sphere intersection, solved in closed
  form.
* The knuckle carries both ball joints, ``tierod_outer``, ``wheel_center`` and the spin axis
  rigidly. Given the two ball joints it can only turn about the steering axis; the tie rod
  (fixed length from ``tierod_inner``, which moves along y with the rack) fixes that turn:
  a second circle-sphere intersection in closed form.
* Wheel travel is the wheel-centre z displacement from the design position. For each target
  travel, theta is found by a safeguarded Newton iteration on the wheel-centre height, whose
  derivative d z / d theta comes in closed form through both circle-sphere intersections
  (the knuckle's rigid-body velocity, see ``_pose``), started from a Hermite extrapolation of
  the previous samples (about one pose evaluation per sample), so the solution follows the
  assembly branch from the design position. Every link length is then exact to rounding
  (the closed forms place each point on its spheres); the largest residual of every design
  is reported. The earlier secant iteration stays available (``method="secant"``).

A design that cannot assemble at some travel (the upper arm cannot reach the lower ball
joint, the tie rod cannot reach the steering arm, or the wheel centre cannot reach the
height because the lower arm passes its extreme) is flagged at the first failing sample,
and every sample further from the design position along the sweep is NaN.

Frame and signs: see :mod:`hardpoint.corner`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

# Idle OpenMP workers of numba's parallel kernels sleep instead of spinning: a busy-waiting
# worker takes a core from the Python code between kernel calls (pymoo's bookkeeping in an
# optimisation) on small machines. Read when the first parallel kernel starts; an explicit
# setting of the variable wins.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba as nb
import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.errors import InputError
from hardpoint.kernel_cache import forget_stale
from hardpoint.kinematics.poses import (  # re-exported: the status codes and the poses
    FAIL_DESIGN as FAIL_DESIGN,
)
from hardpoint.kinematics.poses import FAIL_TIE_ROD as FAIL_TIE_ROD
from hardpoint.kinematics.poses import FAIL_TRAVEL as FAIL_TRAVEL
from hardpoint.kinematics.poses import FAIL_UNREACHED as FAIL_UNREACHED
from hardpoint.kinematics.poses import FAIL_UPPER_ARM as FAIL_UPPER_ARM
from hardpoint.kinematics.poses import FAILURE_REASONS as FAILURE_REASONS
from hardpoint.kinematics.poses import OK as OK
from hardpoint.kinematics.poses import Poses as Poses
from hardpoint.kinematics.poses import failure_text as failure_text
from hardpoint.names import POINT_INDEX, POINTS
from hardpoint.values import by_value

# the kernels compile in the status codes of poses.py: a change there retires their cache
forget_stale(__file__, os.path.join(os.path.dirname(__file__), "poses.py"))


METHODS: tuple[str, str] = ("secant", "newton")
"""Iterations of :func:`solve` on the lower-arm angle (index = kernel method code)."""

TRAVEL_TOL_MM = 1e-10
"""Tolerance on the wheel-centre travel of every solved pose, mm."""

_MAX_ITER = 100
_N_OUT = 19  # L(3) U(3) T(3) W(3) spin(3) S(3) theta
_N_BUF = 32  # the pose, d(wheel-centre z)/d theta, and the velocities for _advance

_LF, _LR, _LO = POINT_INDEX["lca_front"], POINT_INDEX["lca_rear"], POINT_INDEX["lca_outer"]
_UF, _UR, _UO = POINT_INDEX["uca_front"], POINT_INDEX["uca_rear"], POINT_INDEX["uca_outer"]
_TI, _TO = POINT_INDEX["tierod_inner"], POINT_INDEX["tierod_outer"]
_SM, _WC = POINT_INDEX["lwr_strut_mount"], POINT_INDEX["wheel_center"]


# ---------------------------------------------------------------- small vector algebra (numba)
@nb.njit(inline="always")
def _sub(a, b):  # type: ignore[no-untyped-def]
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@nb.njit(inline="always")
def _add(a, b):  # type: ignore[no-untyped-def]
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@nb.njit(inline="always")
def _scale(a, k):  # type: ignore[no-untyped-def]
    return (a[0] * k, a[1] * k, a[2] * k)


@nb.njit(inline="always")
def _dot(a, b):  # type: ignore[no-untyped-def]
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@nb.njit(inline="always")
def _cross(a, b):  # type: ignore[no-untyped-def]
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@nb.njit(inline="always")
def _norm(a):  # type: ignore[no-untyped-def]
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@nb.njit(inline="always")
def _combo(c, r, e1, e2, cos_a, sin_a):  # type: ignore[no-untyped-def]
    """c + r (cos_a e1 + sin_a e2)."""
    return (
        c[0] + r * (cos_a * e1[0] + sin_a * e2[0]),
        c[1] + r * (cos_a * e1[1] + sin_a * e2[1]),
        c[2] + r * (cos_a * e1[2] + sin_a * e2[2]),
    )


@nb.njit(inline="always")
def _pt(points, i):  # type: ignore[no-untyped-def]
    return (points[i, 0], points[i, 1], points[i, 2])


@nb.njit(inline="always")
def _put(arr, i, v):  # type: ignore[no-untyped-def]
    arr[i], arr[i + 1], arr[i + 2] = v[0], v[1], v[2]


@nb.njit(inline="always")
def _circle(center_on_axis, axis_unit, p):  # type: ignore[no-untyped-def]
    """Circle of ``p`` about the axis through ``center_on_axis``: (centre, radius, e1, e2)."""
    rel = _sub(p, center_on_axis)
    c = _add(center_on_axis, _scale(axis_unit, _dot(rel, axis_unit)))
    radial = _sub(p, c)
    r = _norm(radial)
    e1 = _scale(radial, 1.0 / r)
    e2 = _cross(axis_unit, e1)
    return c, r, e1, e2


@nb.njit(inline="always")
def _circle_sphere(c, r, e1, e2, q, length, sign):  # type: ignore[no-untyped-def]
    """(cos, sin) of the point of circle (c, r, e1, e2) at distance ``length`` from ``q``.

    |c + r(cos e1 + sin e2) - q|^2 = length^2 reduces to A cos + B sin = D; the two roots
    are (A D -/+ B sqrt(A^2 + B^2 - D^2), B D +/- A sqrt(...)) / (A^2 + B^2); ``sign``
    (+1 or -1) picks the branch. Returns ok = False where no real root exists.
    """
    d = _sub(c, q)
    a = 2.0 * r * _dot(e1, d)
    b = 2.0 * r * _dot(e2, d)
    rhs = length * length - _dot(d, d) - r * r
    rho2 = a * a + b * b
    disc = rho2 - rhs * rhs
    if disc < 0.0 or rho2 == 0.0:
        return False, 1.0, 0.0
    inv = 1.0 / rho2  # independent of the square root: the two overlap
    root = math.sqrt(disc)
    cos_a = (a * rhs - sign * b * root) * inv
    sin_a = (b * rhs + sign * a * root) * inv
    return True, cos_a, sin_a


# ----------------------------------------------------------------------- the per-design model
@nb.njit(cache=True, error_model="numpy")
def _prepare(points, camber_rad, toe_rad, side):  # type: ignore[no-untyped-def]
    """Everything about one design that does not change with travel, as a flat array."""
    lf, lr, lo = _pt(points, _LF), _pt(points, _LR), _pt(points, _LO)
    uf, ur, uo = _pt(points, _UF), _pt(points, _UR), _pt(points, _UO)
    ti, to = _pt(points, _TI), _pt(points, _TO)
    sm, wc = _pt(points, _SM), _pt(points, _WC)
    prm = np.empty(64)
    ul = _sub(lr, lf)
    ul = _scale(ul, 1.0 / _norm(ul))
    cl, rl, e1l, e2l = _circle(lf, ul, lo)
    cs, rs, e1s, e2s = _circle(lf, ul, sm)
    uu = _sub(ur, uf)
    uu = _scale(uu, 1.0 / _norm(uu))
    cu, ru, e1u, e2u = _circle(uf, uu, uo)
    kingpin = _norm(_sub(uo, lo))
    # knuckle frame at design: E1 along the steering axis, E2 towards tierod_outer
    ke1 = _scale(_sub(uo, lo), 1.0 / kingpin)
    t_rel = _sub(to, lo)
    t1 = _dot(t_rel, ke1)
    perp = _sub(t_rel, _scale(ke1, t1))
    t2 = _norm(perp)
    ke2 = _scale(perp, 1.0 / t2)
    ke3 = _cross(ke1, ke2)
    w_rel = _sub(wc, lo)
    spin = (
        -math.sin(toe_rad) * math.cos(camber_rad),
        -side * math.cos(toe_rad) * math.cos(camber_rad),
        -math.sin(camber_rad),
    )
    tie_rod = _norm(_sub(to, ti))
    # layout of prm (indices used by _pose):
    # 0..9 lower ball joint circle, 10..19 strut mount circle, 20..29 upper ball joint circle,
    # 30 kingpin length, 31..32 tie-rod outer point on its circle about the steering axis,
    # 33..35 wheel centre and 36..38 spin axis in the knuckle frame, 39..41 reference
    # direction of the tie-rod circle, 42..44 tie-rod inner point, 45 tie-rod length,
    # 46..47 branches, 48 design wheel-centre height, 49 1 / kingpin length
    for base, (c, r, e1, e2) in ((0, (cl, rl, e1l, e2l)), (10, (cs, rs, e1s, e2s)),
                                 (20, (cu, ru, e1u, e2u))):
        _put(prm, base, c)
        prm[base + 3] = r
        _put(prm, base + 4, e1)
        _put(prm, base + 7, e2)
    prm[30], prm[31], prm[32] = kingpin, t1, t2
    _put(prm, 33, (_dot(w_rel, ke1), _dot(w_rel, ke2), _dot(w_rel, ke3)))
    _put(prm, 36, (_dot(spin, ke1), _dot(spin, ke2), _dot(spin, ke3)))
    _put(prm, 39, ke2)
    _put(prm, 42, ti)
    prm[45] = tie_rod
    prm[48] = wc[2]
    prm[49] = 1.0 / kingpin
    # choose the branches that reproduce the design position
    best_err = np.inf
    prm[46] = 0.0
    for sgn in (1.0, -1.0):
        ok, ca, sa = _circle_sphere(cu, ru, e1u, e2u, lo, kingpin, sgn)
        if ok:
            err = _norm(_sub(_combo(cu, ru, e1u, e2u, ca, sa), uo))
            if err < best_err:
                best_err = err
                prm[46] = sgn
    best_err = np.inf
    best = 0.0
    out = np.empty(_N_BUF)
    for sgn in (1.0, -1.0):
        prm[47] = sgn
        if _pose(prm, 0.0, 0.0, out) == OK:
            err = _norm(_sub((out[6], out[7], out[8]), to))
            if err < best_err:
                best_err = err
                best = sgn
    prm[47] = best
    return prm


@nb.njit(cache=True, error_model="numpy")
def _pose(prm, theta, rack, out):  # type: ignore[no-untyped-def]
    """Fill ``out`` with the pose at lower-arm angle ``theta`` (rad) and rack travel (mm).

    ``out[:19]`` is the pose (see ``_N_OUT``) and ``out[19]`` the derivative of the
    wheel-centre height with respect to theta, mm/rad, in closed form: the knuckle moves as
    a rigid body, so with the lower ball joint's velocity ``v_L`` (along its circle), the
    upper ball joint's ``v_U`` (along its circle, from d/dtheta |U - L|^2 = 0) and the tie
    rod's condition ``(T - T_i) . v_T = 0``, its angular velocity is
    ``w = (k x (v_U - v_L)) / |k|^2 + s k/|k|`` with ``k = U - L`` and ``s`` fixed by the
    tie rod; then ``v_W = v_L + w x (W - L)``. Returns 0, FAIL_UPPER_ARM or FAIL_TIE_ROD.
    """
    ct, st = math.cos(theta), math.sin(theta)
    e1l, e2l = (prm[4], prm[5], prm[6]), (prm[7], prm[8], prm[9])
    lo = _combo((prm[0], prm[1], prm[2]), prm[3], e1l, e2l, ct, st)
    sm = _combo((prm[10], prm[11], prm[12]), prm[13], (prm[14], prm[15], prm[16]),
                (prm[17], prm[18], prm[19]), ct, st)
    cu, ru = (prm[20], prm[21], prm[22]), prm[23]
    e1u, e2u = (prm[24], prm[25], prm[26]), (prm[27], prm[28], prm[29])
    ok, cu_a, su_a = _circle_sphere(cu, ru, e1u, e2u, lo, prm[30], prm[46])
    if not ok:
        return FAIL_UPPER_ARM
    uo = _combo(cu, ru, e1u, e2u, cu_a, su_a)
    kvec = _sub(uo, lo)
    k1 = _scale(kvec, prm[49])  # |U - L| is the kingpin length (exact to rounding)
    ref = (prm[39], prm[40], prm[41])
    a = _sub(ref, _scale(k1, _dot(ref, k1)))
    a = _scale(a, 1.0 / _norm(a))
    b = _cross(k1, a)
    t_center = _add(lo, _scale(k1, prm[31]))
    ti = (prm[42], prm[43] + rack, prm[44])
    ok, ck, sk = _circle_sphere(t_center, prm[32], a, b, ti, prm[45], prm[47])
    if not ok:
        return FAIL_TIE_ROD
    k2 = (ck * a[0] + sk * b[0], ck * a[1] + sk * b[1], ck * a[2] + sk * b[2])
    k3 = _cross(k1, k2)
    to = _add(t_center, _scale(k2, prm[32]))
    w_rel = _add(_scale(k1, prm[33]), _add(_scale(k2, prm[34]), _scale(k3, prm[35])))
    wc = _add(lo, w_rel)
    sp = _add(_scale(k1, prm[36]), _add(_scale(k2, prm[37]), _scale(k3, prm[38])))
    # closed-form d(wheel-centre z)/d theta through both circle-sphere intersections
    v_lo = _combo((0.0, 0.0, 0.0), prm[3], e1l, e2l, -st, ct)
    du = _combo((0.0, 0.0, 0.0), ru, e1u, e2u, -su_a, cu_a)
    dphi = _dot(kvec, v_lo) / _dot(kvec, du)
    dv = _sub(_scale(du, dphi), v_lo)
    w_perp = _scale(_cross(kvec, dv), prm[49] * prm[49])
    r_to = _sub(to, lo)
    q = _sub(to, ti)
    s = -_dot(q, _add(v_lo, _cross(w_perp, r_to))) / _dot(q, _cross(k1, r_to))
    omega = _add(w_perp, _scale(k1, s))
    dz = v_lo[2] + omega[0] * w_rel[1] - omega[1] * w_rel[0]
    v_sm = _combo((0.0, 0.0, 0.0), prm[13], (prm[14], prm[15], prm[16]),
                  (prm[17], prm[18], prm[19]), -st, ct)
    for i in range(3):
        out[i] = lo[i]
        out[3 + i] = uo[i]
        out[6 + i] = to[i]
        out[9 + i] = wc[i]
        out[12 + i] = sp[i]
        out[15 + i] = sm[i]
        out[20 + i] = v_lo[i]
        out[23 + i] = du[i] * dphi
        out[26 + i] = omega[i]
        out[29 + i] = v_sm[i]
    out[18] = theta
    out[19] = dz
    return OK


@nb.njit(inline="always")
def _advance(out, delta):  # type: ignore[no-untyped-def]
    """Move the pose in ``out`` (from :func:`_pose`) to theta + delta to first order.

    Every point moves with its velocity (the lower ball joint and strut mount on their
    circles, the upper ball joint on its circle, the knuckle as a rigid body with angular
    velocity omega). For the Newton step ``delta = -f / f'`` of an accepted pose (|f| <= the
    travel tolerance) the neglected second-order term is of order |p''| delta^2, far below
    rounding, so the pose becomes the exact one at theta + delta and its travel error the
    rounding of z.
    """
    lo = (out[0], out[1], out[2])
    v_lo = (out[20], out[21], out[22])
    w = (out[26], out[27], out[28])
    for base in (6, 9):  # knuckle points: v = v_L + omega x (p - L)
        r = (out[base] - lo[0], out[base + 1] - lo[1], out[base + 2] - lo[2])
        v = _add(v_lo, _cross(w, r))
        out[base] += v[0] * delta
        out[base + 1] += v[1] * delta
        out[base + 2] += v[2] * delta
    ws = _cross(w, (out[12], out[13], out[14]))  # the spin axis turns with the knuckle
    for i in range(3):
        out[12 + i] += ws[i] * delta
        out[i] += v_lo[i] * delta
        out[3 + i] += out[23 + i] * delta
        out[15 + i] += out[29 + i] * delta
    out[18] += delta


@nb.njit(cache=True, error_model="numpy")
def _solve_travel_secant(prm, target_z, rack, theta0, slope0, out):  # type: ignore[no-untyped-def]
    """Reference method (the solver before the Newton one): safeguarded secant iteration.

    ``theta0`` is the solution of the neighbouring sample and ``slope0`` its d theta / dz.
    Returns (code, theta, slope, pose evaluations).
    """
    code = _pose(prm, theta0, rack, out)
    evals = 1
    if code != OK:
        return code, theta0, slope0, evals
    x_prev, f_prev = theta0, out[11] - target_z
    if abs(f_prev) <= TRAVEL_TOL_MM:
        return OK, theta0, slope0, evals
    step = -f_prev * slope0
    last_fail = FAIL_TRAVEL
    x = x_prev + step
    for _ in range(_MAX_ITER):
        code = _pose(prm, x, rack, out)
        evals += 1
        if code != OK:
            last_fail = code
            step *= 0.5  # overshoot into a region that does not assemble: back off
            x = x_prev + step
            if abs(step) < 1e-15:
                break
            continue
        f = out[11] - target_z
        if abs(f) <= TRAVEL_TOL_MM:
            slope = (x - x_prev) / (f - f_prev) if f != f_prev else slope0
            if not (abs(slope) < 1e3):
                slope = slope0
            return OK, x, slope, evals
        if f == f_prev:
            break
        new_step = -f * (x - x_prev) / (f - f_prev)
        if not math.isfinite(new_step):
            break
        # no more than a radian per iteration
        if abs(new_step) > 1.0:
            new_step = math.copysign(1.0, new_step)
        x_prev, f_prev = x, f
        step = new_step
        x = x + step
    return last_fail, x_prev, slope0, evals


@nb.njit(cache=True, error_model="numpy")
def _solve_travel_newton(prm, target_z, rack, x, anchor, branch, out):  # type: ignore[no-untyped-def]
    """Newton iteration on theta for wheel-centre z = target_z, from the predicted ``x``.

    ``anchor`` is an angle known to assemble on the branch (the previous sample); a step
    into a region that does not assemble, or past the lower arm's extreme (dz/dtheta of
    the wrong sign ``branch``), is halved back towards the last assembling iterate, so the
    solution stays on the branch. An accepted pose (|f| within the travel tolerance) is
    moved on by its own Newton step ``-f / f'`` to first order (:func:`_advance`), which
    makes it exact to rounding. Returns (code, theta, d theta / dz, pose evaluations,
    theta) with theta the angle of the returned pose (the predictor's history).
    """
    last_fail = FAIL_TRAVEL
    evals = 0
    for _ in range(_MAX_ITER):
        code = _pose(prm, x, rack, out)
        evals += 1
        if code == OK:
            dz = out[19]
            if dz * branch > 0.0 and math.isfinite(dz):
                f = out[11] - target_z
                if abs(f) <= TRAVEL_TOL_MM:
                    delta = -f / dz
                    _advance(out, delta)
                    return OK, x + delta, 1.0 / dz, evals, x + delta
                anchor = x
                step = -f / dz
                if abs(step) > 1.0:  # no more than a radian per iteration
                    step = math.copysign(1.0, step)
                x = x + step
                continue
            # past the extreme of the wheel-centre height: the reason stays FAIL_TRAVEL
            # unless a step has also left the assembly (as in the secant iteration)
        else:
            last_fail = code
        step = 0.5 * (x - anchor)
        if abs(step) < 1e-15:
            break
        x = anchor + step
    if last_fail == FAIL_TRAVEL:
        # no step left the assembly: the iteration stalled at a limit. At a dead point of the
        # upper arm or the tie rod (dz/dtheta unbounded, so that no angle in floating point
        # meets the tolerance) the mechanism ends just beyond it, on one side or the
        # other; at the lower arm's extreme (dz/dtheta -> 0) it goes on
        probe = 1e-12
        while probe < 2e-3 and last_fail == FAIL_TRAVEL:
            for side in (1.0, -1.0):
                code = _pose(prm, anchor + side * probe, rack, out)
                evals += 1
                if code != OK:
                    last_fail = code
                    break
            probe *= 10.0
    return last_fail, anchor, 0.0, evals, anchor


@nb.njit(inline="always")
def _predict(z, z1, th1, s1, z2, th2, s2, z3, th3, s3, n_hist):  # type: ignore[no-untyped-def]
    """Predicted theta at height ``z`` from the last solved samples (1 = latest).

    Hermite extrapolation through the values and slopes d theta / dz of the last three
    samples (quintic; cubic with two), in Newton's divided-difference form, when the step
    is at most three times the last one and the correction to the tangent is smaller than
    the tangent step itself; otherwise the tangent at the latest sample. ``n_hist`` counts
    the samples that share the rack travel of this one.
    """
    h = z1 - z2
    linear = th1 + s1 * (z - z1)
    if n_hist < 2 or h == 0.0 or abs(z - z1) > 3.0 * abs(h):
        return linear
    ih = 1.0 / h
    a12 = (th1 - th2) * ih
    b2 = (a12 - s2) * ih
    b3 = (s1 - a12) * ih
    c2 = (b3 - b2) * ih
    w2 = z - z2
    w1 = z - z1
    if n_hist < 3 or z2 == z3:
        guess = th2 + s2 * w2 + b2 * w2 * w2 + c2 * w2 * w2 * w1
        return guess if abs(guess - linear) <= abs(linear - th1) else linear
    # nodes x0 = z3, x1 = z2, x2 = z1, each doubled (value and slope)
    ih01 = 1.0 / (z2 - z3)
    ih02 = 1.0 / (z1 - z3)
    a01 = (th2 - th3) * ih01
    b0 = (a01 - s3) * ih01
    b1 = (s2 - a01) * ih01
    c0 = (b1 - b0) * ih01
    c1 = (b2 - b1) * ih02
    e0 = (c1 - c0) * ih02
    e1 = (c2 - c1) * ih02
    g = (e1 - e0) * ih02
    w0 = z - z3
    q0 = w0 * w0
    q1 = q0 * w2
    q2 = q1 * w2
    guess = th3 + s3 * w0 + b0 * q0 + c0 * q1 + e0 * q2 + g * q2 * w1
    # the higher-order terms must stay below the first-order step (else the history does
    # not describe this stretch of the branch)
    return guess if abs(guess - linear) <= abs(linear - th1) else linear


@nb.njit(cache=True, error_model="numpy")
def _march(points, camber_rad, toe_rad, side, target_z, rack, start, method, out, status):  # type: ignore[no-untyped-def]
    """Solve one design at every sample, marching out from sample ``start``.

    ``out`` (n_samples, >= _N_OUT) gets the poses, ``status`` (n_samples,) the codes.
    ``method`` 1 is Newton with the closed-form derivative and a Hermite predictor, 0 the
    reference secant iteration. Returns the number of pose evaluations.
    """
    n_samples = target_z.shape[0]
    prm = _prepare(points, camber_rad, toe_rad, side)
    buf = np.empty(_N_BUF)
    # the design position must reproduce itself (both branches found)
    code = _pose(prm, 0.0, 0.0, buf)
    err = 0.0
    if code == OK:
        for k in range(3):
            err = max(err, abs(buf[3 + k] - points[_UO, k]),
                      abs(buf[6 + k] - points[_TO, k]), abs(buf[9 + k] - points[_WC, k]))
    dz0 = buf[19]
    if code != OK or err > 1e-6 or not (math.isfinite(dz0) and dz0 != 0.0):
        for i in range(n_samples):
            status[i] = FAIL_DESIGN if i == start else FAIL_UNREACHED
            for k in range(_N_OUT):
                out[i, k] = np.nan
        return 1
    evals = 1
    if method == 0:
        # slope d theta / dz at the design position, by a central difference
        h = 1e-6
        _pose(prm, h, 0.0, buf)
        zp = buf[11]
        _pose(prm, -h, 0.0, buf)
        zm = buf[11]
        evals += 2
        slope_design = 2.0 * h / (zp - zm) if zp != zm else 0.0
    else:
        slope_design = 1.0 / dz0
    branch = 1.0 if dz0 > 0.0 else -1.0
    z_design = prm[48]
    for direction in (1, -1):
        th1, s1, z1 = 0.0, slope_design, z_design
        th2, s2, z2 = 0.0, slope_design, z_design
        th3, s3, z3 = 0.0, slope_design, z_design
        n_hist = 1
        anchor = 0.0
        rack1 = 0.0  # rack travel of the latest history sample (the design position: 0)
        failed = False
        i = start if direction == 1 else start - 1
        while 0 <= i < n_samples:
            if failed:
                status[i] = FAIL_UNREACHED
                for k in range(_N_OUT):
                    out[i, k] = np.nan
            else:
                z = z_design + target_z[i]
                if method == 0:
                    code, th, s, ev = _solve_travel_secant(prm, z, rack[i], th1, s1, buf)
                    th_star = th
                else:
                    if rack[i] != rack1:  # other rack travel: another curve theta(z)
                        n_hist = 0  # the tangent of the latest sample only
                    guess = _predict(z, z1, th1, s1, z2, th2, s2, z3, th3, s3, n_hist)
                    code, th, s, ev, th_star = _solve_travel_newton(
                        prm, z, rack[i], guess, anchor, branch, buf)
                evals += ev
                status[i] = code
                if code == OK:
                    for k in range(_N_OUT):
                        out[i, k] = buf[k]
                    anchor = th
                    if z != z1:  # a repeated height adds nothing to the history
                        th3, s3, z3 = th2, s2, z2
                        th2, s2, z2 = th1, s1, z1
                        n_hist += 1
                    th1, s1, z1 = th_star, s, z
                    rack1 = rack[i]
                else:
                    failed = True
                    for k in range(_N_OUT):
                        out[i, k] = np.nan
            i += direction
    return evals


@nb.njit(cache=True, parallel=True, error_model="numpy")
def _solve_batch(points, camber_rad, toe_rad, side, target_z, rack, start, method, out, status,  # type: ignore[no-untyped-def]
                 evals):
    """Solve every design (prange) at every sample, marching out from sample ``start``."""
    for d in nb.prange(points.shape[0]):
        evals[d] = _march(points[d], camber_rad[d], toe_rad[d], side, target_z, rack, start,
                          method, out[d], status[d])


# ------------------------------------------------------------------------------ public API
def design_spin_axis(camber_rad: FloatArray, toe_rad: FloatArray, side: str) -> FloatArray:
    """Outboard unit spin axis for static camber and toe (rad), shape (..., 3).

    s = (-sin(toe) cos(camber), -side cos(toe) cos(camber), -sin(camber)) with side = +1
    for a left corner: camber = -asin(s_z) and toe-in turns the outboard end forward (-x).
    """
    sgn = 1.0 if side == "left" else -1.0
    return np.stack([-np.sin(toe_rad) * np.cos(camber_rad),
                     -sgn * np.cos(toe_rad) * np.cos(camber_rad),
                     -np.sin(camber_rad)], axis=-1)


def _as_batch(points: npt.ArrayLike) -> FloatArray:
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim == 2:
        pts = pts[None]
    if pts.ndim != 3 or pts.shape[1:] != (len(POINTS), 3):
        raise InputError("solve", "points", f"array of shape {pts.shape}",
                         f"expected shape (n_designs, {len(POINTS)}, 3) or ({len(POINTS)}, 3)")
    return np.ascontiguousarray(pts)


def _per_design(value: npt.ArrayLike, n: int, key: str) -> FloatArray:
    arr = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)).copy()
    if not np.all(np.isfinite(arr)):
        raise InputError("solve", key, value, "must be finite")
    return arr


@by_value
@dataclass(frozen=True)
class SolverInputs:
    """Checked inputs of the batch kernels (see :func:`check_inputs`)."""

    points: FloatArray
    travel_mm: FloatArray
    rack_mm: FloatArray
    camber_rad: FloatArray
    toe_rad: FloatArray
    side_sign: float
    start: int


def check_inputs(
    points: npt.ArrayLike,
    travel_mm: npt.ArrayLike,
    *,
    static_camber_deg: npt.ArrayLike = 0.0,
    static_toe_deg: npt.ArrayLike = 0.0,
    rack_mm: npt.ArrayLike = 0.0,
    side: str = "left",
) -> SolverInputs:
    """Check and convert the arguments of :func:`solve` (and of the fused response kernel).

    ``start`` is the sample nearest the design position, where the march begins.

    Raises
    ------
    InputError
        For points of the wrong shape or not finite, an empty or non-finite travel or
        rack, non-finite static angles or a bad side.
    """
    pts = _as_batch(points)
    n = pts.shape[0]
    if not np.all(np.isfinite(pts)):
        d, r, c = np.argwhere(~np.isfinite(pts))[0]
        raise InputError("solve", f"points[{d}].{POINTS[r]}[{c}]", float(pts[d, r, c]),
                         "must be finite")
    travel = np.atleast_1d(np.asarray(travel_mm, dtype=np.float64))
    if travel.ndim != 1 or travel.size == 0 or not np.all(np.isfinite(travel)):
        raise InputError("solve", "travel_mm", travel_mm,
                         "must be a non-empty 1-D array of finite mm")
    rack = np.broadcast_to(np.asarray(rack_mm, dtype=np.float64), travel.shape).copy()
    if not np.all(np.isfinite(rack)):
        raise InputError("solve", "rack_mm", rack_mm, "must be finite")
    if side not in ("left", "right"):
        raise InputError("solve", "side", side, "must be 'left' or 'right'")
    camber = np.radians(_per_design(static_camber_deg, n, "static_camber_deg"))
    toe = np.radians(_per_design(static_toe_deg, n, "static_toe_deg"))
    start = int(np.argmin(np.abs(travel) + np.abs(rack)))
    return SolverInputs(pts, travel, rack, camber, toe, 1.0 if side == "left" else -1.0, start)


def solve(
    points: npt.ArrayLike,
    travel_mm: npt.ArrayLike,
    *,
    static_camber_deg: npt.ArrayLike = 0.0,
    static_toe_deg: npt.ArrayLike = 0.0,
    rack_mm: npt.ArrayLike = 0.0,
    side: str = "left",
    method: str = "newton",
) -> Poses:
    """Solve the corner kinematics of a batch of designs at every travel sample.

    Parameters
    ----------
    points : array_like, shape (n_designs, 11, 3) or (11, 3)
        Hardpoints in mm, rows in the order of :data:`hardpoint.names.POINTS`.
    travel_mm : array_like, shape (n_travel,)
        Wheel-centre vertical displacement from the design position, jounce positive, mm.
        The sweep starts at the sample nearest the design position and marches outwards in
        array order, so consecutive samples should be close (a path through the stroke).
    static_camber_deg, static_toe_deg : float or array_like, shape (n_designs,)
        Alignment at the design position that fixes the spin axis in the knuckle, deg.
    rack_mm : float or array_like, shape (n_travel,)
        Rack travel: the tie-rod inner point moves by this much along +y, mm.
    side : {"left", "right"}
        Which corner the points describe; sets the outboard direction (-y for left).
    method : {"newton", "secant"}
        Iteration on the lower-arm angle: Newton with the closed-form derivative of the
        wheel-centre height and a Hermite predictor from the two previous samples
        (default), or the earlier safeguarded secant iteration (kept as a reference).

    Returns
    -------
    Poses
        Poses with per-sample status; designs that fail are flagged, never raised.
    """
    batch = check_inputs(points, travel_mm, static_camber_deg=static_camber_deg,
                         static_toe_deg=static_toe_deg, rack_mm=rack_mm, side=side)
    pts, travel, rack, camber, toe = (batch.points, batch.travel_mm, batch.rack_mm,
                                      batch.camber_rad, batch.toe_rad)
    n, start = pts.shape[0], batch.start
    out = np.empty((n, travel.size, _N_OUT))
    status = np.empty((n, travel.size), dtype=np.int8)
    if method not in METHODS:
        raise InputError("solve", "method", method, f"expected one of {', '.join(METHODS)}")
    evals = np.zeros(n, dtype=np.int64)
    _solve_batch(pts, camber, toe, batch.side_sign, travel, rack, start,
                 METHODS.index(method), out, status, evals)
    return Poses(
        travel_mm=travel,
        rack_mm=rack,
        design_points=pts,
        design_spin_axis=design_spin_axis(camber, toe, side),
        lca_outer=out[..., 0:3],
        uca_outer=out[..., 3:6],
        tierod_outer=out[..., 6:9],
        wheel_center=out[..., 9:12],
        spin_axis=out[..., 12:15],
        lwr_strut_mount=out[..., 15:18],
        lower_arm_angle_deg=np.degrees(out[..., 18]),
        status=status,
        side=side,
        pose_evaluations=evals,
    )
