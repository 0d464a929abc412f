"""Spring and damper sizing for the corner's gravity: the rate, preload, free length and damper
that meet a droop (or body-frequency) target and a body damping ratio.

Definitions (as in :mod:`hardpoint.analyses.rates`; travel x jounce positive, mm; spring
length L(x) from ``top_mount`` to ``lwr_strut_mount``, motion ratio MR = -dL/dx):

* **static balance**: at the design position the spring carries the corner's sprung weight,
  ``F_0 MR(0) = m_s g``, so the preload ``F_0 = m_s g / MR(0)`` does not depend on the rate;
  the free length that keeps the design ride height is ``L_free = L(0) + F_0 / k``;
* **droop to unseat** D: the rebound travel at which the spring reaches its free length,
  ``L(-D) = L_free``. A target D therefore fixes the rate ``k = F_0 / (L(-D) - L(0))``: the
  stiffest spring that stays seated over D of droop (a softer one sags more at the same
  load, a stiffer one unseats sooner; preloading the same spring more only moves the ride
  height);
* **body frequency**: the lower natural frequency of the linear two-mass corner about the
  design position with the wheel rate ``k_w = k MR(0)^2 + F_0 dMR/dx(0)`` and the tyre
  (:func:`hardpoint.modes.two_mass_frequencies_hz`); a target frequency fixes ``k`` instead;
* **damping**: the damper is coaxial with the spring (wheel damping ``c MR(0)^2``); the body
  mode's damping ratio is that of the two-mass eigenvalues with the tyre's damping
  (:func:`hardpoint.modes.two_mass_damping_ratios`). Because the damper only strokes when the
  wheel moves relative to the body, the ratio reaches a maximum at some damper coefficient
  and falls beyond it; the sizing gives the smallest coefficient that meets the target, or
  says the target cannot be met and gives the largest ratio that can.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from hardpoint.analyses.rates import motion_ratio_and_slope, static_preload_n
from hardpoint.corner import Corner
from hardpoint.errors import InputError, KinematicsError
from hardpoint.io.codec import Coded, inline
from hardpoint.modes import two_mass_damping_ratios, two_mass_frequencies_hz
from hardpoint.tyre.radial import tyre_damping_n_s_per_m

DEFAULT_DAMPING_RATIO = 0.3
"""Default target damping ratio of the body mode, -: the middle of the 0.2-0.4 that ride
studies use for a body mode (below 0.1 the body keeps bouncing after a bump)."""

LOW_DAMPING_RATIO = 0.10
"""Below this damping ratio of the body mode the sizing warns, -."""

TRADE_DROOPS_MM = (120.0, 100.0, 80.0, 60.0, 40.0, 20.0)
"""Droop targets of the trade-off table, mm (those inside the stroke are shown)."""

MAX_DAMPER_N_S_PER_M = 1.0e6
"""Upper end of the damper search, N s/m."""


@dataclass(frozen=True)
class SizedSpring(Coded):
    """One spring and damper choice and what it gives (SI units as named).

    Attributes
    ----------
    spring_rate_n_per_mm : float
        Rate along the spring axis, N/mm.
    preload_n : float
        Spring force at the design position (static), N.
    free_length_mm, installed_length_mm : float
        Free length, and length at the design position, mm.
    droop_to_unseat_mm : float
        Rebound travel from the design position at which the spring reaches its free
        length, mm (positive; inf when it never does inside the corner's assembly range).
    wheel_rate_n_per_mm, ride_rate_n_per_mm : float
        At the design position, N/mm.
    body_frequency_hz, wheel_hop_frequency_hz : float
        Undamped natural frequencies, Hz.
    damper_n_s_per_m : float
        Damper coefficient along the damper axis, N s/m.
    body_damping_ratio, wheel_hop_damping_ratio : float
        Damping ratios of the modes with this damper and the tyre's damping, -.
    """

    spring_rate_n_per_mm: float
    preload_n: float
    free_length_mm: float
    installed_length_mm: float
    droop_to_unseat_mm: float
    wheel_rate_n_per_mm: float
    ride_rate_n_per_mm: float
    body_frequency_hz: float
    wheel_hop_frequency_hz: float
    damper_n_s_per_m: float
    body_damping_ratio: float
    wheel_hop_damping_ratio: float

    CODEC_NULL: ClassVar[float] = math.inf
    """A null in the JSON (as written for an infinite droop, never unseating) reads as inf."""


@dataclass(frozen=True)
class SpringSizing(Coded):
    """The corner's own spring judged, the sized spring and damper, and the trade-offs.

    Attributes
    ----------
    target : str
        The target in words ("seated over 120 mm of droop, body damping 0.30").
    current : SizedSpring
        The corner's own spring and damper (its free length set for the design ride height).
    sized : SizedSpring
        The spring and damper that meet the target.
    trade_offs : tuple of SizedSpring
        The sized spring for other droop targets, each with the damper for the same ratio.
    warnings : tuple of str
        The corner's own spring unseating inside the stroke, or its body mode damped at less
        than :data:`LOW_DAMPING_RATIO`, each with by how much.
    notes : tuple of str
        Assumptions (e.g. the tyre damping) and why a target could not be met.
    rebound_stroke_mm : float
        Rebound end of the stroke the sizing was asked to cover, mm (positive).
    """

    target: str
    current: SizedSpring
    sized: SizedSpring = field(metadata=inline())
    trade_offs: tuple[SizedSpring, ...]
    warnings: tuple[str, ...]
    notes: tuple[str, ...]
    rebound_stroke_mm: float

    CODEC_ORDER: ClassVar[tuple[str, ...]] = (
        "target", "sized", "rebound_stroke_mm", "current", "trade_offs", "warnings", "notes")
    """JSON: the sized spring's numbers at the top (``spring_rate_n_per_mm``,
    ``droop_to_unseat_mm``, ``body_damping_ratio`` ...), then the corner's own spring, the
    trade-offs, warnings and notes."""


@dataclass(frozen=True)
class _Corner:
    """What the sizing needs of the corner at its design position."""

    length0_mm: float
    mr0: float
    slope0_per_mm: float
    preload_n: float
    tyre_n_per_m: float
    tyre_damping_n_s_per_m: float
    sprung_kg: float
    unsprung_kg: float


def _spring_length_mm(corner: Corner, travel_mm: float) -> float:
    length, _, _, ok, failure = motion_ratio_and_slope(corner, [travel_mm])
    if not ok[0]:
        raise KinematicsError(f"{corner.name}: {failure}")
    return float(length[0])


def _design(corner: Corner) -> _Corner:
    length, mr, slope, ok, failure = motion_ratio_and_slope(corner, [0.0])
    if not ok[0]:
        raise KinematicsError(f"{corner.name}: {failure}")
    if not mr[0] > 0.0:
        raise KinematicsError(f"{corner.name}: motion ratio at the design position is "
                              f"{mr[0]:.4g}: the spring cannot carry the corner")
    v = corner.vehicle
    return _Corner(float(length[0]), float(mr[0]), float(slope[0]),
                   float(static_preload_n(v, mr[0])),
                   corner.tyre.radial_stiffness_n_per_m, tyre_damping_n_s_per_m(corner)[0],
                   v.sprung_mass_kg, v.unsprung_mass_kg)


def _wheel_rate_n_per_m(c: _Corner, k_n_per_mm: float) -> float:
    return (k_n_per_mm * c.mr0**2 + c.preload_n * c.slope0_per_mm) * 1e3


def _ratios(c: _Corner, kw_n_per_m: float, damper_n_s_per_m: float) -> tuple[float, float]:
    body, hop = two_mass_damping_ratios(kw_n_per_m, damper_n_s_per_m * c.mr0**2,
                                        c.tyre_n_per_m, c.tyre_damping_n_s_per_m,
                                        c.sprung_kg, c.unsprung_kg)
    return float(body[0]), float(hop[0])


def damper_for_ratio(c: _Corner, kw_n_per_m: float, ratio: float) -> tuple[float, str]:
    """Smallest damper coefficient (N s/m) giving the body mode ``ratio``, and a note ("" when
    met; else the coefficient of the largest ratio reachable and why)."""
    def body(log_c: float) -> float:
        return _ratios(c, kw_n_per_m, math.exp(log_c))[0]

    lo, hi = math.log(1.0), math.log(MAX_DAMPER_N_S_PER_M)
    best = minimize_scalar(lambda x: -body(x), bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-6})
    peak_log = float(best.x)
    peak = body(peak_log)
    if peak < ratio:
        return math.exp(peak_log), (
            f"body damping {ratio:.2f} cannot be reached with this spring and tyre: the "
            f"largest is {peak:.3f} at {math.exp(peak_log):.0f} N s/m (a stiffer damper "
            "locks the wheel to the body and the tyre does the suspending)")
    if body(lo) >= ratio:
        return 1.0, ""
    return math.exp(brentq(lambda x: body(x) - ratio, lo, peak_log, xtol=1e-10)), ""


def _unseat_droop_mm(corner: Corner, c: _Corner, free_length_mm: float,
                     rebound_limit_mm: float) -> float:
    """Droop (positive) at which the spring reaches ``free_length_mm``; inf beyond the limit."""
    def extension(x: float) -> float:
        return _spring_length_mm(corner, x) - free_length_mm

    if extension(-rebound_limit_mm) < 0.0:
        return math.inf
    return -float(brentq(extension, -rebound_limit_mm, 0.0, xtol=1e-9))


def _judged(corner: Corner, c: _Corner, k_n_per_mm: float, damper_n_s_per_m: float,
            free_length_mm: float, droop_mm: float) -> SizedSpring:
    kw = _wheel_rate_n_per_m(c, k_n_per_mm)
    body_hz, hop_hz = two_mass_frequencies_hz(kw, c.tyre_n_per_m, c.sprung_kg, c.unsprung_kg)
    zb, zw = _ratios(c, kw, damper_n_s_per_m)
    kt = c.tyre_n_per_m
    return SizedSpring(k_n_per_mm, c.preload_n, free_length_mm, c.length0_mm, droop_mm,
                       kw * 1e-3, kw * kt / (kw + kt) * 1e-3, float(body_hz), float(hop_hz),
                       damper_n_s_per_m, zb, zw)


def _for_droop(corner: Corner, c: _Corner, droop_mm: float, ratio: float
               ) -> tuple[SizedSpring, str]:
    extension = _spring_length_mm(corner, -droop_mm) - c.length0_mm
    if not extension > 0.0:
        raise KinematicsError(f"{corner.name}: the spring does not lengthen over "
                              f"{droop_mm:g} mm of droop (length change {extension:.3g} mm): "
                              "no spring rate keeps it seated")
    k = c.preload_n / extension
    damper, note = damper_for_ratio(c, _wheel_rate_n_per_m(c, k), ratio)
    return _judged(corner, c, k, damper, c.length0_mm + extension, droop_mm), note


def _for_frequency(corner: Corner, c: _Corner, body_hz: float, ratio: float,
                   rebound_limit_mm: float) -> tuple[SizedSpring, str]:
    def excess(k: float) -> float:
        kw = _wheel_rate_n_per_m(c, k)
        return float(two_mass_frequencies_hz(kw, c.tyre_n_per_m, c.sprung_kg,
                                             c.unsprung_kg)[0]) - body_hz

    lo, hi = 1e-6, 1e6
    if not excess(lo) < 0.0 < excess(hi):
        raise InputError("spring sizing", "body_frequency_hz", body_hz,
                         "no spring rate gives this body frequency with this tyre (the body "
                         "mode cannot exceed the tyre's own frequency)")
    k = float(brentq(excess, lo, hi, xtol=1e-12, rtol=1e-12))
    free = c.length0_mm + c.preload_n / k
    damper, note = damper_for_ratio(c, _wheel_rate_n_per_m(c, k), ratio)
    droop = _unseat_droop_mm(corner, c, free, rebound_limit_mm)
    return _judged(corner, c, k, damper, free, droop), note


def _warnings(current: SizedSpring, rebound_mm: float, tyre_note: str,
              damper_only: float) -> tuple[str, ...]:
    out = []
    if current.droop_to_unseat_mm < rebound_mm:
        out.append(f"the corner's spring ({current.spring_rate_n_per_mm:g} N/mm) unseats at "
                   f"{-current.droop_to_unseat_mm:+.2f} mm, "
                   f"{rebound_mm - current.droop_to_unseat_mm:.2f} mm short of the "
                   f"{rebound_mm:g} mm rebound stroke: below it the tyre carries only the "
                   "unsprung weight")
    if current.body_damping_ratio < LOW_DAMPING_RATIO:
        out.append(f"the corner's damper ({current.damper_n_s_per_m:g} N s/m) damps the body "
                   f"mode at {100 * current.body_damping_ratio:.1f} % of critical, "
                   f"{100 * (LOW_DAMPING_RATIO - current.body_damping_ratio):.1f} points below "
                   f"{100 * LOW_DAMPING_RATIO:g} %: {100 * damper_only:.1f} % from the damper "
                   f"alone, the rest from the tyre; {tyre_note}")
    return tuple(out)


def size_spring(corner: Corner, *, droop_mm: float | None = None,
                body_frequency_hz: float | None = None,
                damping_ratio: float = DEFAULT_DAMPING_RATIO,
                rebound_stroke_mm: float = 120.0) -> SpringSizing:
    """Size the spring and damper of ``corner`` for its gravity.

    Parameters
    ----------
    corner : Corner
        Geometry (motion ratio), masses, gravity, tyre, and the spring and damper to judge.
    droop_mm : float, optional
        Droop before the spring unseats, mm (positive); default ``rebound_stroke_mm`` (seated
        over the whole rebound stroke). Give this or ``body_frequency_hz``, not both.
    body_frequency_hz : float, optional
        Target body frequency, Hz, instead of a droop.
    damping_ratio : float
        Target damping ratio of the body mode, - (default :data:`DEFAULT_DAMPING_RATIO`).
    rebound_stroke_mm : float
        Rebound end of the stroke, mm (positive; the sweep's 120 mm by default).

    Raises
    ------
    InputError
        For a target that is not finite and positive, both targets at once, or a frequency no
        spring gives.
    KinematicsError
        When the corner cannot assemble where the sizing needs it.
    """
    for key, value in (("droop_mm", droop_mm), ("body_frequency_hz", body_frequency_hz),
                       ("damping_ratio", damping_ratio),
                       ("rebound_stroke_mm", rebound_stroke_mm)):
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise InputError("spring sizing", key, value, "must be finite and > 0")
    if droop_mm is not None and body_frequency_hz is not None:
        raise InputError("spring sizing", "body_frequency_hz", body_frequency_hz,
                         "give a droop or a body frequency, not both")
    c = _design(corner)
    v = corner.vehicle
    tyre_note = tyre_damping_n_s_per_m(corner)[1]
    k0 = v.spring_stiffness_n_per_mm
    free0 = (v.spring_free_length_mm if v.spring_free_length_mm is not None
             else c.length0_mm + c.preload_n / k0)
    current = _judged(corner, c, k0, v.damper_n_s_per_m, free0,
                      _unseat_droop_mm(corner, c, free0, rebound_stroke_mm))
    damper_only = _ratios(dataclasses.replace(c, tyre_damping_n_s_per_m=0.0),
                          current.wheel_rate_n_per_mm * 1e3, v.damper_n_s_per_m)[0]
    notes = [tyre_note]
    if v.spring_free_length_mm is None:
        notes.append(f"the corner's spring free length assumed {free0:.2f} mm (the design "
                     "position static)")
    if body_frequency_hz is not None:
        sized, why = _for_frequency(corner, c, body_frequency_hz, damping_ratio,
                                    rebound_stroke_mm)
        target = f"body frequency {body_frequency_hz:g} Hz"
    else:
        droop = rebound_stroke_mm if droop_mm is None else droop_mm
        sized, why = _for_droop(corner, c, droop, damping_ratio)
        target = f"seated over {droop:g} mm of droop"
    notes += [why] if why else []
    trades = tuple(_for_droop(corner, c, d, damping_ratio)[0] for d in TRADE_DROOPS_MM
                   if d <= rebound_stroke_mm)
    return SpringSizing(f"{target}, body damping ratio {damping_ratio:.2f}", current, sized,
                        trades, _warnings(current, rebound_stroke_mm, tyre_note, damper_only),
                        tuple(notes),
                        float(rebound_stroke_mm))


def rebound_stroke_of(travel_mm: np.ndarray) -> float:
    """The rebound end of a travel grid as a positive droop, mm."""
    return float(-np.min(travel_mm))


__all__ = ["DEFAULT_DAMPING_RATIO", "LOW_DAMPING_RATIO", "SizedSpring", "SpringSizing",
           "damper_for_ratio", "rebound_stroke_of", "size_spring"]
