"""Numerical brush: a tread element marched through the contact patch (any combination
of side slip, longitudinal slip and spin), and the brush with camber spin, in closed
form where it holds and marched elsewhere."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from hardpoint.errors import InputError
from hardpoint.tyre.brush import (
    ARGUMENT,
    MARCH_STEPS,
    BrushState,
    _finite,
    _out,
    _positive,
)

ArrayLike = npt.ArrayLike


def spin_brush(sigma: ArrayLike, spin_per_m: ArrayLike, *, half_length_m: ArrayLike,
               tread_stiffness_n_per_m2: ArrayLike, friction_coefficient: ArrayLike,
               load_n: ArrayLike, n_steps: int = MARCH_STEPS) -> BrushState:
    """Brush with side slip and tread-base spin (camber), closed form where it holds.

    The adhesion deflection is ``v(u) = u [sigma + (phi/2)(2a - u)]``; sliding starts at
    ``u_c = 2a - 2a theta |sigma| / (1 - a theta phi_s)`` with ``phi_s = sgn(sigma) phi``
    (``u_c = 0`` when that is negative: full sliding), and the wear work is
    ``E' = sigma Fy + phi M``. The closed form holds for ``|phi| < 1/(a theta)``; outside
    that range (camber spin alone would make the tread slide) the entries are computed by
    :func:`march` with ``n_steps`` steps.

    Parameters
    ----------
    sigma : array_like
        Side slip ``tan(alpha)``, -, positive inboard.
    spin_per_m : array_like
        Tread-base path curvature phi in the same (inboard) frame, 1/m. For camber
        gamma (positive top outboard) it is ``-sin(gamma) / R``.
    half_length_m, tread_stiffness_n_per_m2, friction_coefficient, load_n : array_like
        a (m), c_py (N/m^2), mu (-), Fz (N).
    n_steps : int
        Steps of the march used outside the closed form's range.

    Returns
    -------
    BrushState
        Arrays of the broadcast shape of the inputs.
    """
    s, phi, a, c, mu, fz = np.broadcast_arrays(
        _finite(sigma, "sigma"), _finite(spin_per_m, "spin_per_m"),
        _positive(half_length_m, "half_length_m"),
        _positive(tread_stiffness_n_per_m2, "tread_stiffness_n_per_m2"),
        _positive(friction_coefficient, "friction_coefficient"), _positive(load_n, "load_n"))
    theta = 2.0 * c * a**2 / (3.0 * mu * fz)
    k = 1.0 / (2.0 * a * theta)                  # v_max(u) = k u (2a - u)
    sgn = np.where(s < 0.0, -1.0, 1.0)           # mirror sigma < 0 onto sigma > 0
    sp = np.abs(s)
    php = sgn * phi
    valid = np.abs(phi) * a * theta < 1.0
    denom = np.where(valid, 1.0 - a * theta * php, 1.0)
    lam = theta * sp / denom
    uc = 2.0 * a * np.maximum(1.0 - lam, 0.0)
    poly = a**2 * uc**2 - a * uc**3 + uc**4 / 4.0  # int_0^uc u (2a-u)(a-u) du
    fy_p = c * (sp * uc**2 / 2.0 + php / 2.0 * (a * uc**2 - uc**3 / 3.0)
                + k * (4.0 * a**3 / 3.0 - a * uc**2 + uc**3 / 3.0))
    m_p = c * (sp * (a * uc**2 / 2.0 - uc**3 / 3.0) + (php / 2.0 - k) * poly)
    energy = np.maximum(sp * fy_p + php * m_p, 0.0)  # friction work >= 0; clip round-off
    fy = sgn * fy_p
    mz = sgn * m_p
    if not valid.all():
        bad = ~valid
        res = march(fz[bad], s[bad], spin_per_m=phi[bad], half_length_m=a[bad],
                    tread_stiffness_n_per_m2=c[bad], friction_coefficient=mu[bad],
                    n_steps=n_steps)
        uc = np.array(uc)
        fy = np.array(fy)
        mz = np.array(mz)
        energy = np.array(energy)
        uc[bad] = res.slide_start_m
        fy[bad] = res.force_n
        mz[bad] = res.moment_nm
        energy[bad] = res.energy_n
    return BrushState(
        slide_start_m=_out(uc), force_n=_out(fy), moment_nm=_out(mz), energy_n=_out(energy),
        wear_nmm=_out(2.0 * a * energy * 1e3), half_length_m=_out(a))


def march(load_n: ArrayLike, sigma: ArrayLike = 0.0, *, sigma_x: ArrayLike = 0.0,
          spin_per_m: ArrayLike = 0.0, half_length_m: ArrayLike,
          tread_stiffness_n_per_m2: ArrayLike, friction_coefficient: ArrayLike,
          n_steps: int = MARCH_STEPS) -> BrushState:
    """General numerical brush: march one tread element through the patch.

    The bristle deflection vector (x, y) starts at zero at the leading edge; over each step
    of length ``h = 2a/n`` it grows by the base slip (``sigma_x h``,
    ``int (sigma + phi (a - u)) du``); it is then clipped radially to the friction limit
    ``v_max = mu q_z / c`` (isotropic tread, ``c_px = c_py``), and the work
    ``mu q_z |clipped slide|`` is added (``q_z`` at the middle of the step). Forces and
    moment are the trapezoid integrals of ``c v``. It checks every closed form and handles
    combined slip.

    Parameters
    ----------
    load_n : array_like
        Vertical load Fz, N.
    sigma : array_like
        Side slip ``tan(alpha)`` (inboard frame), -.
    sigma_x : array_like
        Longitudinal slip ``-kappa / (1 + kappa)``, -.
    spin_per_m : array_like
        Tread-base path curvature phi (inboard frame), 1/m.
    half_length_m, tread_stiffness_n_per_m2, friction_coefficient : array_like
        a (m), c_py = c_px (N/m^2), mu (-).
    n_steps : int
        Number of steps, at least :data:`MARCH_STEPS` (20 000).

    Returns
    -------
    BrushState
        ``slide_start_m`` is the start of the first step that slides (2a if none);
        ``energy_n`` includes the longitudinal sliding work.
    """
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) \
            or n_steps < MARCH_STEPS:
        raise InputError(ARGUMENT, "n_steps", n_steps, f"must be an integer >= {MARCH_STEPS}")
    arrays = np.broadcast_arrays(
        _positive(load_n, "load_n"), _finite(sigma, "sigma"), _finite(sigma_x, "sigma_x"),
        _finite(spin_per_m, "spin_per_m"), _positive(half_length_m, "half_length_m"),
        _positive(tread_stiffness_n_per_m2, "tread_stiffness_n_per_m2"),
        _positive(friction_coefficient, "friction_coefficient"))
    shape = arrays[0].shape
    fz, sy, sx, phi, a, c, mu = (np.array(x, dtype=np.float64).ravel() for x in arrays)
    k = 3.0 * mu * fz / (4.0 * a**3 * c)         # v_max(u) = k u (2a - u)
    h = 2.0 * a / n_steps
    vx = np.zeros_like(fz)
    vy = np.zeros_like(fz)
    fx_sum = np.zeros_like(fz)
    fy_sum = np.zeros_like(fz)
    m_sum = np.zeros_like(fz)
    work = np.zeros_like(fz)
    uc = 2.0 * a
    started = np.zeros(fz.shape, dtype=bool)
    dvx = sx * h
    tol = 1e-12 * k * a**2                       # rounding guard: 1e-12 of the peak v_max
    for i in range(n_steps):
        u0 = i * h
        u1 = (i + 1) * h if i + 1 < n_steps else 2.0 * a
        tx = vx + dvx
        ty = vy + sy * (u1 - u0) + phi * (a * (u1 - u0) - (u1**2 - u0**2) / 2.0)
        vmax = np.maximum(k * u1 * (2.0 * a - u1), 0.0)
        mag = np.hypot(tx, ty)
        over = mag > vmax + tol
        scale = np.where(over, vmax / np.where(over, mag, 1.0), 1.0)
        vx = tx * scale
        vy = ty * scale
        # friction work mu q_z |slide| with q_z at the step's midpoint (second order)
        um = 0.5 * (u0 + u1)
        work += np.where(over, c * k * um * (2.0 * a - um) * (mag - vmax), 0.0)
        newly = over & ~started
        if newly.any():
            uc = np.where(newly, u0, uc)
            started |= over
        weight = h if i + 1 < n_steps else h / 2.0
        fx_sum += c * vx * weight
        fy_sum += c * vy * weight
        m_sum += c * vy * (a - u1) * weight
    res = (uc, fy_sum, m_sum, work, 2.0 * a * work * 1e3, a, fx_sum)
    return BrushState(*(_out(x.reshape(shape)) for x in res))
