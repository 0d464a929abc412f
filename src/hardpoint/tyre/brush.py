"""Brush closed forms: contact length, pressure, brush parameter, slide start, side
force and wear work of the single-row brush (units, signs and assumptions in
:mod:`hardpoint.tyre.model`; the method in ``docs/method.md``), and the argument checks
shared by the tyre modules."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.defaults import CAMBER_MODES
from hardpoint.errors import InputError
from hardpoint.values import by_value

ArrayLike = npt.ArrayLike

MARCH_STEPS = 20_000
"""Default (and minimum) number of steps of the numerical march,
:func:`hardpoint.tyre.march.march`."""

ARGUMENT = "argument"
"""Source named in :class:`~hardpoint.errors.InputError` for bad function arguments."""


# --------------------------------------------------------------------------- input checks


def _index_key(key: str, arr: np.ndarray, flat_index: int) -> str:
    if arr.ndim == 0:
        return key
    idx = np.unravel_index(flat_index, arr.shape)
    return f"{key}[{', '.join(str(int(i)) for i in idx)}]"


def _as_float(value: ArrayLike, key: str, source: str) -> FloatArray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(source, key, value, "must be a number or an array of numbers") from None
    return arr


def _finite(value: ArrayLike, key: str, source: str = ARGUMENT) -> FloatArray:
    arr = _as_float(value, key, source)
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise InputError(source, _index_key(key, arr, i), float(arr.ravel()[i]),
                         "must be finite (not NaN or infinite)")
    return arr


def _positive(value: ArrayLike, key: str, source: str = ARGUMENT) -> FloatArray:
    arr = _finite(value, key, source)
    bad = ~(arr > 0.0)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise InputError(source, _index_key(key, arr, i), float(arr.ravel()[i]), "must be > 0")
    return arr


def _angle_deg(value: ArrayLike, key: str, source: str = ARGUMENT) -> FloatArray:
    arr = _finite(value, key, source)
    bad = ~(np.abs(arr) < 90.0)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise InputError(source, _index_key(key, arr, i), float(arr.ravel()[i]),
                         "must be within (-90, 90) deg")
    return arr


def _check_mode(mode: str, source: str = ARGUMENT) -> None:
    if mode not in CAMBER_MODES:
        raise InputError(source, "camber_mode", mode,
                         f"expected one of {', '.join(CAMBER_MODES)}")


def _out(x: FloatArray) -> FloatArray | float:
    """Return a 0-d result as a Python float, anything else as an array."""
    return float(x) if np.ndim(x) == 0 else x


# --------------------------------------------------------------------------- closed forms


def chord_half_length_m(load_n: ArrayLike, radius_m: ArrayLike,
                        radial_stiffness_n_per_m: ArrayLike) -> FloatArray:
    """Contact half-length as the chord of the undeformed wheel, m.

    ``delta = Fz / k_r`` and ``a = sqrt(2 R delta - delta^2)``.

    Parameters
    ----------
    load_n : array_like
        Vertical wheel load Fz, N (> 0).
    radius_m : array_like
        Unloaded wheel radius R, m (> 0).
    radial_stiffness_n_per_m : array_like
        Radial wheel stiffness k_r, N/m (> 0).

    Returns
    -------
    ndarray
        Half-length a, m, broadcast shape of the inputs.

    Raises
    ------
    InputError
        For a non-positive or non-finite input, or a deflection of at least the radius
        (the contact length would reach the wheel diameter).
    """
    fz = _positive(load_n, "load_n")
    r = _positive(radius_m, "radius_m")
    kr = _positive(radial_stiffness_n_per_m, "radial_stiffness_n_per_m")
    delta = fz / kr
    fz, delta, r = np.broadcast_arrays(fz, delta, r)
    bad = delta >= r
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise InputError(
            ARGUMENT, _index_key("load_n", fz, i), float(fz.ravel()[i]),
            f"deflects the wheel by {1e3 * delta.ravel()[i]:.1f} mm, at least its radius "
            f"{1e3 * r.ravel()[i]:.1f} mm: the contact length would reach the wheel diameter",
        )
    return np.sqrt(2.0 * r * delta - delta**2)


def pressure_n_per_m(u_m: ArrayLike, load_n: ArrayLike, half_length_m: ArrayLike) -> FloatArray:
    """Parabolic vertical load per unit length ``q_z(u) = 3 Fz u (2a - u) / (4 a^3)``, N/m.

    Parameters
    ----------
    u_m : array_like
        Position from the leading edge, m, in [0, 2a] (zero outside).
    load_n : array_like
        Vertical load Fz, N.
    half_length_m : array_like
        Contact half-length a, m.
    """
    u = np.asarray(u_m, dtype=np.float64)
    fz = np.asarray(load_n, dtype=np.float64)
    a = np.asarray(half_length_m, dtype=np.float64)
    q = 3.0 * fz / (4.0 * a**3) * u * (2.0 * a - u)
    return np.where((u >= 0.0) & (u <= 2.0 * a), q, 0.0)


def brush_parameter(tread_stiffness_n_per_m2: ArrayLike, half_length_m: ArrayLike,
                    friction_coefficient: ArrayLike, load_n: ArrayLike) -> FloatArray:
    """Brush parameter ``theta = 2 c_py a^2 / (3 mu Fz)``, -.

    ``lambda = theta |sigma|`` reaches 1 at full sliding.
    """
    c = _positive(tread_stiffness_n_per_m2, "tread_stiffness_n_per_m2")
    a = _positive(half_length_m, "half_length_m")
    mu = _positive(friction_coefficient, "friction_coefficient")
    fz = _positive(load_n, "load_n")
    return 2.0 * c * a**2 / (3.0 * mu * fz)


def slide_start_m(sigma: ArrayLike, theta: ArrayLike, half_length_m: ArrayLike) -> FloatArray:
    """Slide-start point ``u_c = 2a (1 - theta |sigma|)`` (0 at full sliding), m.

    Parameters
    ----------
    sigma : array_like
        Theoretical slip ``tan(alpha)`` (or ``sigma_x``), -.
    theta : array_like
        Brush parameter, see :func:`brush_parameter`.
    half_length_m : array_like
        Contact half-length a, m.
    """
    lam = np.asarray(theta, dtype=np.float64) * np.abs(np.asarray(sigma, dtype=np.float64))
    return 2.0 * np.asarray(half_length_m, dtype=np.float64) * np.maximum(1.0 - lam, 0.0)


def brush_force_n(sigma: ArrayLike, theta: ArrayLike, friction_coefficient: ArrayLike,
                  load_n: ArrayLike) -> FloatArray:
    """Side (or longitudinal) force of the brush in pure slip, N.

    ``F = 3 mu Fz theta sigma (1 - lambda + lambda^2/3)`` for ``lambda = theta|sigma| < 1``,
    else ``mu Fz sgn(sigma)`` (full sliding). Positive with ``sigma``.
    """
    s = np.asarray(sigma, dtype=np.float64)
    th = np.asarray(theta, dtype=np.float64)
    mufz = np.asarray(friction_coefficient, dtype=np.float64) * np.asarray(load_n, dtype=np.float64)
    lam = th * np.abs(s)
    partial = 3.0 * mufz * th * s * (1.0 - lam + lam**2 / 3.0)
    return np.where(lam < 1.0, partial, mufz * np.sign(s))


def brush_energy_n(sigma: ArrayLike, theta: ArrayLike, friction_coefficient: ArrayLike,
                   load_n: ArrayLike) -> FloatArray:
    """Wear work per metre travelled ``E' = F sigma``, J/m (= N).

    ``E' = (3 mu Fz / theta) lambda^2 (1 - lambda + lambda^2/3)`` for ``lambda < 1``, else
    ``mu Fz |sigma|``. This is the friction work in the sliding zone,
    ``int_{u_c}^{2a} mu q_z (|sigma| - dv/du) du``.
    """
    s = np.asarray(sigma, dtype=np.float64)
    th = np.asarray(theta, dtype=np.float64)
    mufz = np.asarray(friction_coefficient, dtype=np.float64) * np.asarray(load_n, dtype=np.float64)
    lam = th * np.abs(s)
    partial = 3.0 * mufz / th * lam**2 * (1.0 - lam + lam**2 / 3.0)
    return np.where(lam < 1.0, partial, mufz * np.abs(s))


@by_value
@dataclass(frozen=True)
class BrushState:
    """Steady-state brush response (closed form or march), arrays of one broadcast shape.

    Attributes
    ----------
    slide_start_m : ndarray or float
        Slide-start point u_c from the leading edge, m (2a: no sliding, 0: full sliding).
    force_n : ndarray or float
        Lateral force of the ground on the tyre, N, positive inboard (with ``sigma``).
    moment_nm : ndarray or float
        ``M = int q_y (a - u) du``, N·m: moment of the lateral shear about the patch
        centre (positive when the front half carries more inboard shear).
    energy_n : ndarray or float
        Wear work per metre travelled E', J/m (= N).
    wear_nmm : ndarray or float
        Wear work per contact passage ``W = 2a E'``, N·mm.
    half_length_m : ndarray or float
        Contact half-length a, m.
    longitudinal_force_n : ndarray or float
        Longitudinal force Fx, N (0 unless longitudinal slip was given), same sign as
        ``sigma_x``.
    """

    slide_start_m: FloatArray | float
    force_n: FloatArray | float
    moment_nm: FloatArray | float
    energy_n: FloatArray | float
    wear_nmm: FloatArray | float
    half_length_m: FloatArray | float
    longitudinal_force_n: FloatArray | float = 0.0
