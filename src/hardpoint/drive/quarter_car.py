"""The two-mass quarter car of one corner: parameters and the linear analysis.

The model (SI units)
--------------------
States: body ``z_s``, ``v_s`` and wheel centre ``z_u``, ``v_u``, absolute heights measured
from the static equilibrium on a level road at height 0. Wheel travel is ``x = z_u - z_s``
(jounce positive; 0 at the design position). The corner's gravity ``g`` acts on both masses.

Suspension (a force between body and wheel, positive pushing them apart)::

    F_susp = MR(x) F_spring(x) + c MR(x)^2 (v_u - v_s) + F_stop(x)
    F_spring(x) = F_0 + k s(x),      s(x) = int_0^x MR(t) dt  (spring compression)

The spring (rate ``k``) and damper (``c``) act along the damper axis; the motion ratio
``MR = -d(spring length)/d(travel)`` from the kinematics maps them to the wheel (virtual
work: a wheel rate ``k MR^2 + F_0 dMR/dx`` and a damping ``c MR^2``). ``MR`` is linear
between the samples of its table and constant beyond its ends, and ``s`` is its exact
integral. The preload ``F_0 = m_s g / MR(0)`` holds the body at the design ride height. A
coil spring seated on its perches cannot pull: beyond its free length it carries nothing
(``spring_can_pull=False``, the default) unless the user says it is captive. Bump and
rebound stops (rate ``stop_n_per_m`` at the wheel) act beyond ``bump_stop_mm`` and
``rebound_stop_mm``, by default the ends of the kinematic stroke; each is a spring and a
damper (``stop_damping_n_s_per_m``, by default a damping ratio of 0.5 on the unsprung
mass) whose force never pulls the other way, so an impact on a stop loses energy as an
elastomer bumper does.

Tyre (unilateral)::

    delta = delta_0 + r(X) - z_u,      delta_0 = (m_s + m_u) g / k_t
    F_z = max(0, k_t delta + c_t (V r'(X) - v_u))             if 0 < delta <= delta_b
    F_z = k_t delta_b + max(0, k_f e + c_f (V r'(X) - v_u))    if delta > delta_b,
          e = delta - delta_b

``r(X)`` is the road (the wheel's envelope of the ground, linear between the profile
samples) at the wheel's position ``X = X_0 + V t`` (constant forward speed ``V``); tyre
damping ``c_t`` never pulls. ``delta`` is the approach of the hub to the ground. A mesh
wheel's rigid inner frame sits ``delta_b`` (``tyre_bottoming_mm``) inside the tread: the
mesh between the frame and the ground cannot deflect further, so the tyre deflection is
``min(delta, delta_b)`` and the mesh carries at most ``k_t delta_b`` (its deflection rate is
zero there, so its damping does not act). The rest of the approach, ``e``, is the frame's
penetration into the ground: the frame-and-regolith contact, a separate spring and damper
(``frame_n_per_m``, ``frame_damping_n_s_per_m``) whose force never pulls, carries the load
beyond ``k_t delta_b``. The hub reaches the ground only if ``e`` reaches the frame radius.

Equations of motion: ``m_s a_s = F_susp - m_s g`` and ``m_u a_u = F_z - F_susp - m_u g``.

The integration lives in :mod:`hardpoint.drive.kernel` (the compiled RK4 step) and
:mod:`hardpoint.drive.integration` (:func:`~hardpoint.drive.integration.simulate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.modes import two_mass_damping_ratios, two_mass_frequencies_hz
from hardpoint.travel import travel_grid
from hardpoint.tyre.radial import (
    DEFAULT_BOTTOMING_LOAD_FACTOR,
    DEFAULT_TYRE_DAMPING_N_S_PER_M,
    bottoming_deflection_mm,
    tyre_damping_n_s_per_m,
)
from hardpoint.values import by_value

SOURCE = "quarter car"

DEFAULT_STOP_N_PER_M = 1.0e6
"""Default bump/rebound stop rate at the wheel, N/m."""

DEFAULT_FRAME_N_PER_M = 1.0e6
"""Default stiffness of the inner frame's contact with the ground (frame and regolith in
series), N/m: about 60 times the lunar mesh tyre's radial rate; an assumption (stated in
every drive's output) until a measured value is given."""

DEFAULT_STOP_DAMPING_RATIO = 0.5
"""Default damping ratio of the stops, on the unsprung mass: ``c = 2 zeta sqrt(k m_u)``."""

@by_value
@dataclass(frozen=True)
class QuarterCar:
    """Parameters of a batch of quarter cars (one per design), SI units.

    Scalars are shared by every design; ``motion_ratio`` has one row per design.

    Attributes
    ----------
    sprung_mass_kg, unsprung_mass_kg : float
        Masses per corner, kg.
    gravity_m_s2 : float
        Gravitational acceleration, m/s^2.
    spring_n_per_m : float
        Spring rate along the damper axis, N/m.
    damper_n_s_per_m : float
        Damper coefficient along the damper axis, N s/m.
    tyre_n_per_m : float
        Radial tyre stiffness, N/m.
    tyre_damping_n_s_per_m : float
        Radial tyre damping, N s/m (never pulls).
    travel_mm : ndarray, shape (n_travel,)
        Uniform, increasing travel grid of the motion-ratio table, containing 0, mm.
    motion_ratio : ndarray, shape (n_designs, n_travel)
        Motion ratio MR = -d(spring length)/d(travel), -, > 0.
    bump_stop_mm, rebound_stop_mm : float
        Travel at which the bump (> 0) and rebound (< 0) stops engage, mm.
    stop_n_per_m : float
        Stop rate at the wheel, N/m (bump and rebound).
    stop_damping_n_s_per_m : float or None
        Stop damping at the wheel, N s/m; None = ``2 * 0.5 * sqrt(stop_n_per_m * m_u)``.
    tyre_bottoming_mm : float or None
        Tyre deflection at which the inner frame meets the ground (the largest deflection
        of the mesh), mm; None = no frame.
    spring_can_pull : bool
        False (default): the spring carries no tension beyond its free length.
    frame_n_per_m : float
        Stiffness of the inner frame's ground contact, N/m.
    frame_damping_n_s_per_m : float or None
        Its damping, N s/m; None = ``2 * 0.5 * sqrt(frame_n_per_m * m_u)``.
    """

    sprung_mass_kg: float
    unsprung_mass_kg: float
    gravity_m_s2: float
    spring_n_per_m: float
    damper_n_s_per_m: float
    tyre_n_per_m: float
    travel_mm: FloatArray
    motion_ratio: FloatArray
    tyre_damping_n_s_per_m: float = 0.0
    bump_stop_mm: float | None = None
    rebound_stop_mm: float | None = None
    stop_n_per_m: float = DEFAULT_STOP_N_PER_M
    stop_damping_n_s_per_m: float | None = None
    tyre_bottoming_mm: float | None = None
    spring_can_pull: bool = False
    frame_n_per_m: float = DEFAULT_FRAME_N_PER_M
    frame_damping_n_s_per_m: float | None = None

    def __post_init__(self) -> None:
        for key in ("sprung_mass_kg", "unsprung_mass_kg", "gravity_m_s2", "spring_n_per_m",
                    "tyre_n_per_m", "stop_n_per_m", "frame_n_per_m"):
            _check_number(key, getattr(self, key), positive=True)
        for key in ("damper_n_s_per_m", "tyre_damping_n_s_per_m"):
            _check_number(key, getattr(self, key), positive=False)
        travel = travel_grid(self.travel_mm, source=SOURCE).copy()
        mr = np.array(self.motion_ratio, dtype=np.float64)
        steps = np.diff(travel)
        if mr.ndim == 1:
            mr = mr[None]
        if mr.ndim != 2 or mr.shape[1] != travel.size:
            raise InputError(SOURCE, "motion_ratio", f"shape {np.shape(self.motion_ratio)}",
                             f"must have shape (n_designs, {travel.size})")
        bad = ~(np.isfinite(mr) & (mr > 0.0))
        if bad.any():
            d, j = np.argwhere(bad)[0]
            raise InputError(SOURCE, f"motion_ratio[{d}, {j}]", float(mr[d, j]),
                             f"must be finite and > 0 (at travel {travel[j]:+.1f} mm)")
        if not travel[0] <= 0.0 <= travel[-1]:
            raise InputError(SOURCE, "travel_mm", f"{travel[0]}..{travel[-1]}",
                             "must contain the design position 0 mm")
        if np.ptp(steps) > 1e-9 * max(1.0, float(np.abs(travel).max())):
            # resample onto a uniform grid at the finest spacing (the table stays linear)
            n = math.ceil((travel[-1] - travel[0]) / steps.min()) + 1
            grid = np.linspace(travel[0], travel[-1], n)
            mr = np.stack([np.interp(grid, travel, row) for row in mr])
            travel = grid
        bump = travel[-1] if self.bump_stop_mm is None else self.bump_stop_mm
        rebound = travel[0] if self.rebound_stop_mm is None else self.rebound_stop_mm
        _check_number("bump_stop_mm", bump, positive=True)
        if not (math.isfinite(rebound) and rebound < 0.0):
            raise InputError(SOURCE, "rebound_stop_mm", rebound, "must be a finite number < 0")
        c_stop = self.stop_damping_n_s_per_m
        if c_stop is None:
            c_stop = 2.0 * DEFAULT_STOP_DAMPING_RATIO * math.sqrt(
                self.stop_n_per_m * self.unsprung_mass_kg)
        _check_number("stop_damping_n_s_per_m", c_stop, positive=False)
        if self.tyre_bottoming_mm is not None:
            _check_number("tyre_bottoming_mm", self.tyre_bottoming_mm, positive=True)
        object.__setattr__(self, "stop_damping_n_s_per_m", float(c_stop))
        c_frame = self.frame_damping_n_s_per_m
        if c_frame is None:
            c_frame = 2.0 * DEFAULT_STOP_DAMPING_RATIO * math.sqrt(
                self.frame_n_per_m * self.unsprung_mass_kg)
        _check_number("frame_damping_n_s_per_m", c_frame, positive=False)
        object.__setattr__(self, "frame_damping_n_s_per_m", float(c_frame))
        travel.setflags(write=False)
        mr.setflags(write=False)
        object.__setattr__(self, "travel_mm", travel)
        object.__setattr__(self, "motion_ratio", mr)
        object.__setattr__(self, "bump_stop_mm", float(bump))
        object.__setattr__(self, "rebound_stop_mm", float(rebound))

    # ------------------------------------------------------------------ constructors

    @classmethod
    def from_corner(
        cls,
        corner: Corner,
        travel_mm: npt.ArrayLike,
        motion_ratio: npt.ArrayLike,
        **overrides: float | bool | None,
    ) -> QuarterCar:
        """Quarter car of ``corner`` with a motion-ratio table (one row per design).

        Parameters
        ----------
        corner : Corner
            Supplies gravity, sprung and unsprung mass, spring rate (N/mm -> N/m), damper,
            tyre stiffness and damping (:func:`tyre_damping_n_s_per_m`), and the tyre
            bottoming deflection (:func:`bottoming_deflection_mm`).
        travel_mm : array_like, shape (n_travel,)
            Travel of the table, mm (e.g. ``Sweep.travel_mm``).
        motion_ratio : array_like, shape (n_travel,) or (n_designs, n_travel)
            Motion ratio, -.
        **overrides
            Any other field of :class:`QuarterCar` (e.g. ``unsprung_mass_kg``).
        """
        v = corner.vehicle
        unsprung = overrides.pop("unsprung_mass_kg", v.unsprung_mass_kg)
        total = v.curb_mass_kg / v.wheel_count
        fields: dict[str, object] = {
            "sprung_mass_kg": total - float(unsprung),  # type: ignore[arg-type]
            "unsprung_mass_kg": unsprung,
            "gravity_m_s2": v.gravity_m_s2,
            "spring_n_per_m": v.spring_stiffness_n_per_mm * 1e3,
            "damper_n_s_per_m": v.damper_n_s_per_m,
            "tyre_n_per_m": corner.tyre.radial_stiffness_n_per_m,
            "tyre_damping_n_s_per_m": tyre_damping_n_s_per_m(corner)[0],
            "tyre_bottoming_mm": bottoming_deflection_mm(corner)[0],
        }
        fields.update(overrides)
        return cls(travel_mm=np.asarray(travel_mm), motion_ratio=np.asarray(motion_ratio),
                   **fields)  # type: ignore[arg-type]

    # ------------------------------------------------------------------ derived values

    @property
    def n_designs(self) -> int:
        """Number of designs (rows of ``motion_ratio``)."""
        return int(self.motion_ratio.shape[0])

    @property
    def corner_load_n(self) -> float:
        """Static tyre load ``(m_s + m_u) g``, N."""
        return (self.sprung_mass_kg + self.unsprung_mass_kg) * self.gravity_m_s2

    @property
    def static_tyre_deflection_m(self) -> float:
        """Static tyre deflection ``(m_s + m_u) g / k_t``, m."""
        return self.corner_load_n / self.tyre_n_per_m

    def motion_ratio_at(self, travel_mm: npt.ArrayLike) -> FloatArray:
        """MR at ``travel_mm`` for every design (linear, constant beyond the table).

        Returns
        -------
        ndarray, shape (n_designs,) + shape of ``travel_mm``
        """
        x = np.asarray(travel_mm, dtype=np.float64)
        return np.stack([np.interp(x, self.travel_mm, row) for row in self.motion_ratio])

    @property
    def preload_n(self) -> FloatArray:
        """Spring force along its axis at the design position ``m_s g / MR(0)``, N, (n_designs,)."""
        return self.sprung_mass_kg * self.gravity_m_s2 / self.motion_ratio_at(0.0)

    def _mr_slope_at_zero(self) -> FloatArray:
        h = self.travel_mm[1] - self.travel_mm[0]
        slope = (self.motion_ratio_at(h) - self.motion_ratio_at(-h)) / (2.0 * h * 1e-3)
        return np.asarray(slope, dtype=np.float64)

    @property
    def wheel_rate_n_per_m(self) -> FloatArray:
        """Linearised suspension rate at the wheel at the design position, N/m, (n_designs,).

        ``k MR(0)^2 + F_0 dMR/dx(0)``: the spring rate through the motion ratio plus the
        geometric stiffness of the preload turning with the linkage (the slope of a
        piecewise-linear table at a sample is the mean of its two sides).
        """
        mr0 = self.motion_ratio_at(0.0)
        return self.spring_n_per_m * mr0**2 + self.preload_n * self._mr_slope_at_zero()

    @property
    def wheel_damping_n_s_per_m(self) -> FloatArray:
        """Damping at the wheel at the design position ``c MR(0)^2``, N s/m, (n_designs,)."""
        return self.damper_n_s_per_m * self.motion_ratio_at(0.0) ** 2

    @property
    def spring_static_compression_mm(self) -> FloatArray:
        """Spring compression at the design position ``F_0 / k``, mm, (n_designs,)."""
        return self.preload_n / self.spring_n_per_m * 1e3

    @property
    def unseat_travel_mm(self) -> FloatArray:
        """Travel (rebound, < 0) at which the spring reaches its free length, mm, (n_designs,).

        The root of ``F_0 + k s(x) = 0``; beyond the table's first sample ``s`` continues
        with the end motion ratio.
        """
        mr, s = self.spring_table()
        x = self.travel_mm * 1e-3
        target = -self.preload_n / self.spring_n_per_m
        out = np.empty(self.n_designs)
        for d in range(self.n_designs):
            if target[d] >= s[d, 0]:
                out[d] = np.interp(target[d], s[d], x)
            else:
                out[d] = x[0] + (target[d] - s[d, 0]) / mr[d, 0]
        return out * 1e3

    def spring_table(self) -> tuple[FloatArray, FloatArray]:
        """Motion ratio and spring compression at the table samples.

        Returns
        -------
        mr : ndarray, shape (n_designs, n_travel)
            Motion ratio, -.
        compression_m : ndarray, shape (n_designs, n_travel)
            ``s(x_j) = int_0^{x_j} MR dx``, m (the exact integral of the linear table).
        """
        x = self.travel_mm * 1e-3
        mr = self.motion_ratio
        cells = 0.5 * (mr[:, 1:] + mr[:, :-1]) * np.diff(x)
        s = np.concatenate([np.zeros((mr.shape[0], 1)), np.cumsum(cells, axis=1)], axis=1)
        return mr, s - _integral_to(x, mr, s, 0.0)[:, None]


def _check_number(key: str, value: object, *, positive: bool) -> None:
    ok = isinstance(value, int | float | np.floating | np.integer) and not isinstance(value, bool)
    if ok:
        v = float(value)  # type: ignore[arg-type]
        ok = math.isfinite(v) and (v > 0.0 if positive else v >= 0.0)
    if not ok:
        raise InputError(SOURCE, key, value, "must be a finite number " +
                         ("> 0" if positive else ">= 0"))


def _integral_to(x: FloatArray, mr: FloatArray, s: FloatArray, x_end: float) -> FloatArray:
    """``s`` (integral from the first sample) evaluated at ``x_end`` inside the table, (n_d,)."""
    h = x[1] - x[0]
    j = min(max(int((x_end - x[0]) // h), 0), x.size - 2)
    u = x_end - x[j]
    slope = (mr[:, j + 1] - mr[:, j]) / h
    return np.asarray(s[:, j] + mr[:, j] * u + 0.5 * slope * u * u, dtype=np.float64)


@by_value
@dataclass(frozen=True)
class NaturalFrequencies:
    """Undamped natural frequencies of the linearised two-mass model (closed form).

    Attributes
    ----------
    body_hz, wheel_hz : ndarray, shape (n_designs,)
        Body (bounce) and wheel-hop frequency, Hz.
    wheel_rate_n_per_m, ride_rate_n_per_m : ndarray, shape (n_designs,)
        Suspension rate at the wheel and its series combination with the tyre, N/m.
    """

    body_hz: FloatArray
    wheel_hz: FloatArray
    wheel_rate_n_per_m: FloatArray
    ride_rate_n_per_m: FloatArray


def natural_frequencies(qc: QuarterCar) -> NaturalFrequencies:
    """Closed-form natural frequencies of the linear two-mass model about the design position.

    With the wheel rate ``k_w`` (:attr:`QuarterCar.wheel_rate_n_per_m`) and the tyre ``k_t``,
    ``omega^2`` are the roots of ``m_s m_u w^4 - (m_s (k_w + k_t) + m_u k_w) w^2 + k_w k_t = 0``.
    """
    kw = qc.wheel_rate_n_per_m
    body, wheel = two_mass_frequencies_hz(kw, qc.tyre_n_per_m, qc.sprung_mass_kg,
                                          qc.unsprung_mass_kg)
    kt = qc.tyre_n_per_m
    return NaturalFrequencies(body, wheel, kw, kw * kt / (kw + kt))


@by_value
@dataclass(frozen=True)
class DampingRatios:
    """Damping ratios of the linearised two-mass model's modes (from its eigenvalues).

    Attributes
    ----------
    body, wheel : ndarray, shape (n_designs,)
        Damping ratio of the body and the wheel-hop mode, - (1 = critical; a mode that is
        overdamped reports the ratio of its slower real root pair).
    """

    body: FloatArray
    wheel: FloatArray


def damping_ratios(qc: QuarterCar) -> DampingRatios:
    """Damping ratios of the linear model about the design position (tyre on the ground).

    The state matrix of ``[z_s, z_u, v_s, v_u]`` with the wheel rate and damping at the
    design position, the tyre rate and the tyre damping; ``zeta = -Re(s) / |s|`` of each
    complex pair, ordered by frequency.
    """
    body, wheel = two_mass_damping_ratios(
        qc.wheel_rate_n_per_m, qc.wheel_damping_n_s_per_m, qc.tyre_n_per_m,
        qc.tyre_damping_n_s_per_m, qc.sprung_mass_kg, qc.unsprung_mass_kg)
    return DampingRatios(body, wheel)


__all__ = [
    "DEFAULT_BOTTOMING_LOAD_FACTOR",
    "DEFAULT_FRAME_N_PER_M",
    "DEFAULT_STOP_N_PER_M",
    "DEFAULT_TYRE_DAMPING_N_S_PER_M",
    "DampingRatios",
    "NaturalFrequencies",
    "QuarterCar",
    "bottoming_deflection_mm",
    "damping_ratios",
    "natural_frequencies",
    "tyre_damping_n_s_per_m",
]
