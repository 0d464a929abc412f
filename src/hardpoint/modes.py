"""The linear two-mass corner (quarter car): natural frequencies and modal damping.

Sprung mass ``m_s`` on the wheel rate ``k_w`` and wheel damping ``c_w`` (the suspension at
the wheel), unsprung mass ``m_u`` on the tyre ``k_t`` and ``c_t``; states
``[z_s, z_u, v_s, v_u]``. One place for the closed-form frequencies and the eigenvalue damping
ratios that the rates, the spring sizing and the drive all use.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray


def two_mass_frequencies_hz(wheel_rate_n_per_m: npt.ArrayLike, tyre_n_per_m: float,
                            sprung_kg: float, unsprung_kg: float) -> tuple[FloatArray, FloatArray]:
    """Undamped body and wheel-hop frequencies, Hz, each of the shape of the wheel rate.

    ``omega^2`` are the roots of ``m_s m_u w^4 - (m_s (k_w + k_t) + m_u k_w) w^2 + k_w k_t = 0``.
    """
    kw = np.asarray(wheel_rate_n_per_m, dtype=np.float64)
    kt, ms, mu = tyre_n_per_m, sprung_kg, unsprung_kg
    b = (kw + kt) / mu + kw / ms
    with np.errstate(invalid="ignore"):
        disc = np.sqrt(b * b - 4.0 * kw * kt / (ms * mu))
        lo = np.sqrt(0.5 * (b - disc)) / (2.0 * math.pi)
        hi = np.sqrt(0.5 * (b + disc)) / (2.0 * math.pi)
    return lo, hi


def two_mass_damping_ratios(wheel_rate_n_per_m: npt.ArrayLike, wheel_damping_n_s_per_m:
                            npt.ArrayLike, tyre_n_per_m: float, tyre_damping_n_s_per_m: float,
                            sprung_kg: float, unsprung_kg: float
                            ) -> tuple[FloatArray, FloatArray]:
    """Damping ratios of the body and the wheel-hop mode, -, each of shape (n,).

    ``zeta = -Re(s) / |s|`` of the complex eigenvalue pairs ``s`` of the state matrix. An
    oscillating pair below the geometric mean of the two undamped frequencies is the body
    mode, one above it the wheel hop; a mode with no oscillating pair is overdamped and
    reports 1. (With a very stiff damper the wheel locks to the body: the two masses then
    bounce together on the tyre, lightly damped, while a fast real root carries the damper.)
    """
    kw = np.atleast_1d(np.asarray(wheel_rate_n_per_m, dtype=np.float64))
    cw = np.broadcast_to(np.asarray(wheel_damping_n_s_per_m, dtype=np.float64), kw.shape)
    kt, ct, ms, mu = tyre_n_per_m, tyre_damping_n_s_per_m, sprung_kg, unsprung_kg
    lo_hz, hi_hz = two_mass_frequencies_hz(kw, kt, ms, mu)
    split = 2.0 * math.pi * np.sqrt(lo_hz * hi_hz)
    body = np.ones(kw.shape)
    wheel = np.ones(kw.shape)
    minv = np.diag([1.0 / ms, 1.0 / mu])
    for d in range(kw.size):
        k = np.array([[kw[d], -kw[d]], [-kw[d], kw[d] + kt]])
        c = np.array([[cw[d], -cw[d]], [-cw[d], cw[d] + ct]])
        a = np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ k, -minv @ c]])
        s = np.linalg.eigvals(a)
        for root in s[s.imag > 0.0]:
            zeta = float(-root.real / abs(root))
            if abs(root) < split[d]:
                body[d] = zeta
            else:
                wheel[d] = zeta
    return body, wheel


__all__ = ["two_mass_damping_ratios", "two_mass_frequencies_hz"]
