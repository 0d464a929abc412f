"""Drive a batch of quarter cars over road profiles: :func:`simulate` and its result.

Lanes are every combination of design, road profile (seed) and speed; the compiled loop
(:mod:`hardpoint.drive.kernel`) runs them in parallel. Statistics are accumulated at every
step (time-weighted, see the kernel's step control); a decimated time history is recorded.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.drive import kernel
from hardpoint.drive.kernel import CHANNELS, STATS
from hardpoint.drive.quarter_car import QuarterCar, _check_number, natural_frequencies
from hardpoint.errors import InputError

SOURCE = "quarter car"

DEFAULT_DT_S = 1e-3
"""Default fine RK4 step, s."""

DEFAULT_MAX_SUBSTEPS = 5
"""Longest step where the force law is smooth, in fine steps (1 = always fine steps)."""

LONG_STEP_HOP_LIMIT = 0.3
"""Bound on ``omega_hop * n_sub * dt`` (rad): a long step resolves the wheel-hop mode."""

LONG_STEP_CELLS = 2.0
"""Bound on ``V * n_sub * dt / spacing``: the RK4 stages of a long step (at its start, middle
and end) sample the road at least once per profile cell."""

_S = {name: i for i, name in enumerate(STATS)}


@dataclass(frozen=True, eq=False)
class Simulation:
    """Result of :func:`simulate`: lanes are (design, profile, speed), C order.

    Attributes
    ----------
    quarter_car : QuarterCar
    speeds_m_s : ndarray, shape (n_speeds,)
        Forward speeds, m/s.
    distance_m : float
        Distance driven by every lane, m.
    dt_s : float
        RK4 step, s.
    record_every : int
        Steps between recorded samples.
    steps : ndarray of int, shape (n_designs, n_profiles, n_speeds)
        Steps integrated per lane (the statistics' sample count).
    stats : ndarray, shape (n_designs, n_profiles, n_speeds, len(STATS))
        Raw accumulators (see :data:`STATS`); use the properties below.
    record : ndarray, shape (n_designs, n_profiles, n_speeds, len(CHANNELS), n_rec)
        Decimated time history (SI, see :data:`CHANNELS`), NaN after a lane's end.
    substeps : ndarray of int, shape (n_designs, n_profiles, n_speeds)
        Fine steps per long step of each lane (see :mod:`hardpoint.drive.kernel`).
    final_state : ndarray, shape (n_designs, n_profiles, n_speeds, 4)
        (z_s, v_s, z_u, v_u) at the end, m and m/s.
    """

    quarter_car: QuarterCar
    speeds_m_s: FloatArray
    distance_m: float
    dt_s: float
    record_every: int
    steps: npt.NDArray[np.int64]
    stats: FloatArray
    record: FloatArray
    final_state: FloatArray
    substeps: npt.NDArray[np.int64]

    def stat(self, name: str) -> FloatArray:
        """Raw accumulator ``name`` of :data:`STATS`, shape (n_designs, n_profiles, n_speeds)."""
        return self.stats[..., _S[name]]

    @property
    def record_dt_s(self) -> float:
        """Time between recorded samples, s."""
        return self.dt_s * self.record_every

    def channel(self, name: str) -> FloatArray:
        """Recorded channel ``name`` of :data:`CHANNELS`, shape (n_d, n_p, n_v, n_rec)."""
        return self.record[..., CHANNELS.index(name), :]

    @property
    def record_time_s(self) -> FloatArray:
        """Time of the recorded samples, s, (n_rec,)."""
        return np.arange(self.record.shape[-1], dtype=np.float64) * self.record_dt_s

    @property
    def travel_m(self) -> FloatArray:
        """Recorded wheel travel ``z_u - z_s``, m, (n_d, n_p, n_v, n_rec)."""
        return self.channel("wheel_m") - self.channel("body_m")

    @property
    def travel_rate_m_s(self) -> FloatArray:
        """Recorded travel rate, m/s, (n_d, n_p, n_v, n_rec)."""
        return self.channel("wheel_m_s") - self.channel("body_m_s")

    @property
    def contact_fraction(self) -> FloatArray:
        """Share of the time with a positive tyre load, -."""
        return self.stat("contact_samples") / self.stat("samples")

    @property
    def mean_tyre_load_n(self) -> FloatArray:
        """Time-mean tyre load, N."""
        return self.stat("sum_fz") / self.stat("samples")

    @property
    def tyre_load_std_n(self) -> FloatArray:
        """Standard deviation of the tyre load over time, N."""
        n = self.stat("samples")
        mean = self.stat("sum_fz") / n
        return np.sqrt(np.maximum(self.stat("sum_fz2") / n - mean**2, 0.0))

    @property
    def longest_airborne_m(self) -> FloatArray:
        """Longest distance travelled without tyre load, m."""
        run = np.maximum(self.stat("longest_airborne_samples"), self.stat("airborne_run"))
        return run * self.dt_s * self.speeds_m_s


def _lanes(n_d: int, n_p: int, n_v: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d, p, v = np.meshgrid(np.arange(n_d), np.arange(n_p), np.arange(n_v), indexing="ij")
    return d.ravel(), p.ravel(), v.ravel()


def _params(qc: QuarterCar) -> FloatArray:
    return kernel.pack(
        qc.sprung_mass_kg, qc.unsprung_mass_kg, qc.gravity_m_s2, qc.spring_n_per_m,
        qc.damper_n_s_per_m, qc.preload_n, qc.tyre_n_per_m, qc.tyre_damping_n_s_per_m,
        qc.stop_n_per_m, qc.rebound_stop_mm * 1e-3,  # type: ignore[operator]
        qc.bump_stop_mm * 1e-3,  # type: ignore[operator]
        qc.spring_can_pull, qc.static_tyre_deflection_m,
        qc.stop_damping_n_s_per_m,  # type: ignore[arg-type]
        math.inf if qc.tyre_bottoming_mm is None else qc.tyre_bottoming_mm * 1e-3,
        qc.frame_n_per_m, qc.frame_damping_n_s_per_m)  # type: ignore[arg-type]


def substeps(qc: QuarterCar, speeds_m_s: FloatArray, spacing_m: float, dt_s: float,
             record_every: int, max_substeps: int) -> npt.NDArray[np.int64]:
    """Fine steps per long step for every (design, speed), shape (n_designs, n_speeds).

    The largest divisor ``n`` of ``record_every`` with ``n <= max_substeps``,
    ``omega_hop n dt <=`` :data:`LONG_STEP_HOP_LIMIT` and ``V n dt <=``
    :data:`LONG_STEP_CELLS` ``* spacing``.
    """
    omega = 2.0 * math.pi * natural_frequencies(qc).wheel_hz
    out = np.ones((qc.n_designs, speeds_m_s.size), dtype=np.int64)
    for d in range(qc.n_designs):
        for j, v in enumerate(speeds_m_s):
            for n in range(min(max_substeps, record_every), 0, -1):
                h = n * dt_s
                if (record_every % n == 0 and omega[d] * h <= LONG_STEP_HOP_LIMIT
                        and v * h <= LONG_STEP_CELLS * spacing_m):
                    out[d, j] = n
                    break
    return out


def simulate(
    qc: QuarterCar,
    profiles_m: npt.ArrayLike,
    spacing_m: float,
    speeds_m_s: npt.ArrayLike,
    distance_m: float,
    *,
    dt_s: float = DEFAULT_DT_S,
    record_every: int = 10,
    start_m: float = 0.0,
    initial_offset: npt.ArrayLike = (0.0, 0.0, 0.0, 0.0),
    chunk_s: float = 20.0,
    max_substeps: int = DEFAULT_MAX_SUBSTEPS,
    progress: Callable[[float], None] | None = None,
) -> Simulation:
    """Drive every design over every profile at every speed (fixed-step RK4).

    Parameters
    ----------
    qc : QuarterCar
        The designs (``n_designs`` rows of motion ratio).
    profiles_m : array_like, shape (n_profiles, n_x) or (n_x,)
        Road height seen by the tyre (the wheel envelope), m, on a uniform grid from 0.
    spacing_m : float
        Grid spacing of the profiles, m.
    speeds_m_s : array_like, shape (n_speeds,) or scalar
        Forward speeds, m/s (> 0).
    distance_m : float
        Distance to drive, m (from ``start_m``; must fit on the profile).
    dt_s : float
        Fine RK4 step, s.
    record_every : int
        Record every this many fine steps.
    start_m : float
        Start position on the profile, m.
    initial_offset : array_like, shape (4,)
        (z_s, v_s, z_u, v_u) added to the start state, m and m/s. The start state is the
        static equilibrium on the road height under the wheel, moving with the road slope.
    chunk_s : float
        Simulated time per compiled call; ``progress`` is called after each with the
        completed fraction.
    max_substeps : int
        Longest step where the force law is smooth, in fine steps (1: fine steps only);
        see :func:`substeps`.
    progress : callable, optional
        ``progress(fraction)``.

    Returns
    -------
    Simulation
    """
    prof = np.atleast_2d(np.asarray(profiles_m, dtype=np.float64))
    speeds = np.atleast_1d(np.asarray(speeds_m_s, dtype=np.float64))
    _check_number("spacing_m", spacing_m, positive=True)
    _check_number("distance_m", distance_m, positive=True)
    _check_number("dt_s", dt_s, positive=True)
    _check_number("start_m", start_m, positive=False)
    if not (isinstance(record_every, int | np.integer) and record_every >= 1):
        raise InputError(SOURCE, "record_every", record_every, "must be an integer >= 1")
    if not (isinstance(max_substeps, int | np.integer) and max_substeps >= 1):
        raise InputError(SOURCE, "max_substeps", max_substeps, "must be an integer >= 1")
    if speeds.ndim != 1 or speeds.size == 0 or not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise InputError(SOURCE, "speeds_m_s", speeds_m_s, "must be finite speeds > 0, m/s")
    if prof.ndim != 2 or prof.shape[1] < 2 or not np.all(np.isfinite(prof)):
        raise InputError(SOURCE, "profiles_m", f"shape {np.shape(profiles_m)}",
                         "must be finite heights, shape (n_profiles, n_x >= 2)")
    length = (prof.shape[1] - 1) * spacing_m
    if start_m + distance_m > length + 1e-9:
        raise InputError(SOURCE, "distance_m", distance_m,
                         f"the drive from {start_m} m runs past the profile's end at {length} m")
    offset = np.asarray(initial_offset, dtype=np.float64)
    if offset.shape != (4,) or not np.all(np.isfinite(offset)):
        raise InputError(SOURCE, "initial_offset", initial_offset, "must be 4 finite numbers")
    n_d, n_p, n_v = qc.n_designs, prof.shape[0], speeds.size
    ld, lp, lv = _lanes(n_d, n_p, n_v)
    n_lanes = ld.size
    steps_v = np.ceil(distance_m / (speeds * dt_s) - 1e-9).astype(np.int64)
    lane_steps = steps_v[lv]
    lane_speed = speeds[lv]
    params = _params(qc)
    mr_tab, s_tab = qc.spring_table()
    t0 = qc.travel_mm[0] * 1e-3
    th = (qc.travel_mm[1] - qc.travel_mm[0]) * 1e-3
    # start at static equilibrium on the local road, moving with its slope
    state = np.empty((n_lanes, 4))
    i0 = min(int(start_m / spacing_m), prof.shape[1] - 2)
    r0 = prof[:, i0] + (prof[:, i0 + 1] - prof[:, i0]) * (start_m / spacing_m - i0)
    slope0 = (prof[:, i0 + 1] - prof[:, i0]) / spacing_m
    state[:, 0] = r0[lp]
    state[:, 1] = slope0[lp] * lane_speed
    state[:, 2] = r0[lp]
    state[:, 3] = slope0[lp] * lane_speed
    state += offset
    lane_sub = substeps(qc, speeds, float(spacing_m), float(dt_s), int(record_every),
                        int(max_substeps))[ld, lv]
    stats = np.zeros((n_lanes, len(STATS)))
    stats[:, _S["in_contact"]] = 1.0
    stats[:, _S["max_fz"]] = -np.inf
    stats[:, _S["max_x"]] = -np.inf
    stats[:, _S["min_x"]] = np.inf
    stats[:, _S["max_deflection"]] = -np.inf
    stats[:, _S["max_frame_penetration"]] = 0.0
    stats[:, _S["max_frame_load"]] = 0.0
    n_rec = int(lane_steps.max() - 1) // record_every + 1
    record = np.empty((n_lanes, len(CHANNELS), n_rec))
    lane_rec = (lane_steps - 1) // record_every + 1     # samples each lane records
    for lane in np.flatnonzero(lane_rec < n_rec):
        record[lane, :, lane_rec[lane]:] = np.nan       # after a lane's end
    lane_x0 = np.full(n_lanes, float(start_m))
    total = int(lane_steps.max())
    chunk = max(int(chunk_s / dt_s) // int(record_every), 1) * int(record_every)
    k = 0
    while k < total:
        k_end = min(k + chunk, total)
        kernel.run(params, mr_tab, s_tab, t0, th, prof, float(spacing_m), ld, lp, lane_speed,
                   lane_x0, lane_steps, lane_sub, float(dt_s), k, k_end, int(record_every),
                   state, stats, record)
        k = k_end
        if progress is not None:
            progress(k / total)
    shape = (n_d, n_p, n_v)
    return Simulation(
        quarter_car=qc, speeds_m_s=speeds, distance_m=float(distance_m), dt_s=float(dt_s),
        record_every=int(record_every), steps=lane_steps.reshape(shape),
        stats=stats.reshape(*shape, len(STATS)),
        record=record.reshape(*shape, len(CHANNELS), n_rec),
        final_state=state.reshape(*shape, 4), substeps=lane_sub.reshape(shape),
    )


def forces(qc: QuarterCar, state: npt.ArrayLike, road_m: npt.ArrayLike,
           road_rate_m_s: npt.ArrayLike, design: int = 0) -> dict[str, FloatArray]:
    """Suspension force and tyre load at states, through the compiled force law.

    Parameters
    ----------
    qc : QuarterCar
    state : array_like, shape (..., 4)
        (z_s, v_s, z_u, v_u), m and m/s.
    road_m, road_rate_m_s : array_like, shape (...)
        Road height under the wheel and its rate of change ``V r'(X)``, m and m/s.
    design : int
        Row of the motion-ratio table.

    Returns
    -------
    dict
        ``suspension_n`` (apart +), ``tyre_load_n`` (the ground's load on the wheel: mesh
        and inner frame), ``travel_m``, ``spring_n`` (along the axis),
        ``tyre_deflection_m`` (of the mesh, at most the bottoming deflection),
        ``frame_penetration_m`` and ``frame_load_n`` (the inner frame's ground contact),
        each of shape (...).
    """
    y = np.asarray(state, dtype=np.float64)
    shape = y.shape[:-1]
    flat = np.ascontiguousarray(y.reshape(-1, 4))
    road = np.ascontiguousarray(np.broadcast_to(road_m, shape), dtype=np.float64).ravel()
    rate = np.ascontiguousarray(np.broadcast_to(road_rate_m_s, shape), dtype=np.float64).ravel()
    mr_tab, s_tab = qc.spring_table()
    out = np.empty((flat.shape[0], 8))
    kernel.forces_at(_params(qc)[design], np.ascontiguousarray(mr_tab[design]),
                     np.ascontiguousarray(s_tab[design]), qc.travel_mm[0] * 1e-3,
                     (qc.travel_mm[1] - qc.travel_mm[0]) * 1e-3, flat, road, rate, out)
    names = ("suspension_n", "tyre_load_n", "travel_m", "spring_n", "tyre_deflection_m",
             None, "frame_penetration_m", "frame_load_n")
    return {name: out[:, j].reshape(shape) for j, name in enumerate(names) if name}


__all__ = ["CHANNELS", "DEFAULT_DT_S", "DEFAULT_MAX_SUBSTEPS", "STATS", "Simulation", "forces",
           "simulate", "substeps"]
