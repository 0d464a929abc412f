"""Quarter car: natural frequencies, static equilibrium, RK4 against solve_ivp with lift-off
and touch-down events, vectorisation and bad input."""

from __future__ import annotations

import dataclasses
import math
from bisect import bisect_right
from collections.abc import Callable

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from hardpoint.drive import integration as integ
from hardpoint.drive import quarter_car as qcar
from hardpoint.errors import InputError
from hardpoint.io.corner_file import load_preset

TRAVEL = np.linspace(-120.0, 120.0, 241)
LUNAR = load_preset("lunar-rover")


def lunar(mr: float | np.ndarray = 0.6, **kw: object) -> qcar.QuarterCar:
    """The preset's quarter car with a constant or given MR table; no tyre damping unless
    given (the checks below are of the undamped tyre; the default is tested on its own)."""
    kw.setdefault("tyre_damping_n_s_per_m", 0.0)
    table = np.broadcast_to(np.asarray(mr, dtype=float), TRAVEL.shape)
    return qcar.QuarterCar.from_corner(LUNAR, TRAVEL, table, **kw)  # type: ignore[arg-type]


def flat(length_m: float, dx: float = 0.01) -> np.ndarray:
    return np.zeros(round(length_m / dx) + 1)


def zero_crossing_period(t: np.ndarray, y: np.ndarray) -> float:
    s = np.signbit(y)
    i = np.flatnonzero(s[1:] != s[:-1])
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return 2.0 * float(np.mean(np.diff(tc)))


def test_preset_quarter_car_data() -> None:
    qc = lunar()
    assert qc.sprung_mass_kg == pytest.approx(455.0)
    assert qc.unsprung_mass_kg == pytest.approx(45.0)
    assert qc.corner_load_n == pytest.approx(LUNAR.vehicle.corner_load_n) == pytest.approx(810.0)
    assert qc.spring_n_per_m == pytest.approx(180e3)
    assert qc.tyre_n_per_m == pytest.approx(16500.0)
    assert qc.preload_n[0] == pytest.approx(455.0 * 1.62 / 0.6)
    assert qc.wheel_rate_n_per_m[0] == pytest.approx(180e3 * 0.36)
    assert qc.wheel_damping_n_s_per_m[0] == pytest.approx(3500.0 * 0.36)
    assert qc.static_tyre_deflection_m == pytest.approx(810.0 / 16500.0)
    assert (qc.bump_stop_mm, qc.rebound_stop_mm) == (120.0, -120.0)


@pytest.mark.parametrize("mode", ["body", "wheel"])
def test_linear_model_oscillates_at_the_closed_form_natural_frequencies(mode: str) -> None:
    # undamped, constant motion ratio, small amplitude: the model is exactly linear
    qc = lunar(0.6, damper_n_s_per_m=0.0)
    nf = qcar.natural_frequencies(qc)
    kw, kt, ms, mu = 180e3 * 0.36, 16500.0, 455.0, 45.0
    # textbook two-mass values
    b = (kw + kt) / mu + kw / ms
    w2 = 0.5 * (b - math.sqrt(b * b - 4 * kw * kt / (ms * mu))), \
        0.5 * (b + math.sqrt(b * b - 4 * kw * kt / (ms * mu)))
    assert nf.body_hz[0] == pytest.approx(math.sqrt(w2[0]) / (2 * math.pi), rel=1e-12)
    assert nf.wheel_hz[0] == pytest.approx(math.sqrt(w2[1]) / (2 * math.pi), rel=1e-12)
    f = nf.body_hz[0] if mode == "body" else nf.wheel_hz[0]
    w_sq = (2 * math.pi * f) ** 2
    ratio = (kw - ms * w_sq) / kw          # mode shape z_u / z_s from the body equation
    amp = 1e-3 / max(1.0, abs(ratio))
    periods = 20.0
    duration = periods / f
    sim = integ.simulate(qc, flat(duration * 1.0 + 1.0), 0.01, 1.0, duration,
                        record_every=1, initial_offset=(amp, 0.0, amp * ratio, 0.0))
    t = sim.record_time_s
    zs = sim.channel("body_m")[0, 0, 0]
    assert zero_crossing_period(t, zs) == pytest.approx(1.0 / f, rel=1e-5)
    # a pure mode: the other mode is absent, so the amplitude stays put
    assert np.max(np.abs(zs)) == pytest.approx(amp, rel=1e-4)


def test_natural_frequencies_include_the_geometric_stiffness() -> None:
    # a rising motion ratio: check the closed form against the eigenvalues of the
    # numerically linearised forces of the model itself
    mr = 0.55 + 0.5e-3 * TRAVEL               # 0.5 per metre of travel
    qc = lunar(mr, damper_n_s_per_m=0.0)
    nf = qcar.natural_frequencies(qc)
    assert qc.wheel_rate_n_per_m[0] == pytest.approx(180e3 * 0.55**2 + qc.preload_n[0] * 0.5)
    h = 1e-6
    k = np.zeros((2, 2))
    for j in range(2):
        state = np.zeros(4)
        state[2 * j] = h
        plus = integ.forces(qc, state, 0.0, 0.0)
        state[2 * j] = -h
        minus = integ.forces(qc, state, 0.0, 0.0)
        dfs = (plus["suspension_n"] - minus["suspension_n"]) / (2 * h)
        dfz = (plus["tyre_load_n"] - minus["tyre_load_n"]) / (2 * h)
        k[0, j] = -dfs                       # body: m_s a_s = F_susp - m_s g
        k[1, j] = -(dfz - dfs)               # wheel: m_u a_u = F_z - F_susp - m_u g
    m = np.diag([qc.sprung_mass_kg, qc.unsprung_mass_kg])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(m, k)).real)
    assert_allclose(np.sqrt(w2) / (2 * math.pi), [nf.body_hz[0], nf.wheel_hz[0]], rtol=1e-6)


def test_start_at_equilibrium_stays_there_with_the_corner_weight() -> None:
    qc = lunar(np.linspace(0.5, 0.56, TRAVEL.size))
    sim = integ.simulate(qc, flat(30.0), 0.01, 2.0, 20.0)
    fz = sim.channel("tyre_load_n")[0, 0, 0]
    travel = sim.travel_m[0, 0, 0]
    assert_allclose(fz, LUNAR.vehicle.corner_load_n, rtol=1e-12)
    assert np.max(np.abs(travel)) < 1e-12


def test_flat_road_settles_at_static_equilibrium_after_a_drop() -> None:
    # dropped 80 mm with the suspension 30 mm extended: the wheel leaves the ground and the
    # spring unseats, then everything settles on the corner weight at the design position
    # (the lunar body mode has ~1 % damping: the soft tyre carries most of its motion, so
    # the drive must last a few hundred seconds)
    qc = lunar(np.linspace(0.5, 0.56, TRAVEL.size))
    assert qcar.damping_ratios(qc).body[0] < 0.02
    sim = integ.simulate(qc, flat(810.0), 0.01, 2.0, 800.0,
                        initial_offset=(0.08, 0.0, 0.05, 0.0))
    assert sim.stat("liftoffs")[0, 0, 0] >= 1
    assert sim.stat("unseated_samples")[0, 0, 0] > 0
    final = integ.forces(qc, sim.final_state[0, 0, 0], 0.0, 0.0)
    assert final["tyre_load_n"] == pytest.approx(LUNAR.vehicle.corner_load_n, rel=1e-6)
    assert abs(final["travel_m"]) < 1e-6
    assert final["suspension_n"] == pytest.approx(455.0 * 1.62, rel=1e-6)


def test_undamped_bounce_conserves_energy() -> None:
    # no damper anywhere: a drop onto a flat road bounces without losing energy
    qc = lunar(0.6, damper_n_s_per_m=0.0, stop_damping_n_s_per_m=0.0, spring_can_pull=True,
               tyre_bottoming_mm=None)  # the energy below has no bottoming term
    sim = integ.simulate(qc, flat(60.0), 0.01, 1.0, 30.0, record_every=1,
                        initial_offset=(0.1, 0.0, 0.1, 0.0))
    ms, mu, g = 455.0, 45.0, 1.62
    kt, kw, d0 = 16500.0, 180e3 * 0.36, 810.0 / 16500.0
    zs, zu = sim.channel("body_m")[0, 0, 0], sim.channel("wheel_m")[0, 0, 0]
    vs, vu = sim.channel("body_m_s")[0, 0, 0], sim.channel("wheel_m_s")[0, 0, 0]
    x = zu - zs
    f0 = 455.0 * 1.62 / 0.6
    delta = np.maximum(d0 - zu, 0.0)
    energy = (0.5 * ms * vs**2 + 0.5 * mu * vu**2 + ms * g * zs + mu * g * zu
              + f0 * 0.6 * x + 0.5 * kw * x**2 + 0.5 * kt * delta**2)
    assert sim.stat("liftoffs")[0, 0, 0] >= 2
    # RK4 is 4th order between the contact kinks and loses a little at each crossing
    assert np.ptp(energy) < 1e-4 * (ms + mu) * g * 0.1


def _interp_scalar(xp: np.ndarray, fp: np.ndarray) -> Callable[[float], float]:
    """``np.interp(x, xp, fp)`` for one float ``x``, bit for bit, without numpy's overhead
    per call (the reference calls it about a million times)."""
    xl, fl = xp.tolist(), fp.tolist()

    def value(x: float) -> float:
        if x >= xl[-1]:
            return fl[-1]
        if x < xl[0]:
            return fl[0]
        j = bisect_right(xl, x) - 1
        return (fl[j + 1] - fl[j]) / (xl[j + 1] - xl[j]) * (x - xl[j]) + fl[j]

    return value


def _reference(qc: qcar.QuarterCar, road, road_slope, speed: float, t_end: float,
               state0: np.ndarray):  # type: ignore[no-untyped-def]
    """An independent solve_ivp integration of the same equations, restarted at every kink
    of the force law (tyre contact, tyre damping limit, spring seat). The motion-ratio
    table must be linear, ``MR(x) = a + b x``.

    Returns a function t -> states (4, n) from the dense output, and the event times.
    """
    ms, mu, g = qc.sprung_mass_kg, qc.unsprung_mass_kg, qc.gravity_m_s2
    k, c, kt, ct = (qc.spring_n_per_m, qc.damper_n_s_per_m, qc.tyre_n_per_m,
                    qc.tyre_damping_n_s_per_m)
    a = float(np.interp(0.0, qc.travel_mm, qc.motion_ratio[0]))
    b = float((qc.motion_ratio[0, 1] - qc.motion_ratio[0, 0])
              / ((qc.travel_mm[1] - qc.travel_mm[0]) * 1e-3))
    f0 = ms * g / a                        # preload for the design ride height
    d0 = (ms + mu) * g / kt                # static tyre deflection

    def spring(x: float) -> float:         # along the damper axis, compression int MR dx
        return f0 + k * (a * x + 0.5 * b * x * x)

    def tyre_linear(t: float, y: np.ndarray) -> float:
        pos = speed * t
        return kt * (d0 + road(pos) - y[2]) + ct * (speed * road_slope(pos) - y[3])

    def rhs(t: float, y: np.ndarray) -> list[float]:
        zs, vs, zu, vu = y
        x, xd = zu - zs, vu - vs
        mr = a + b * x
        fsus = mr * max(spring(x), 0.0) + c * mr * mr * xd
        delta = d0 + road(speed * t) - zu
        fz = max(tyre_linear(t, y), 0.0) if delta > 0.0 else 0.0
        return [vs, (fsus - ms * g) / ms, vu, (fz - fsus - mu * g) / mu]

    def ev_delta(t: float, y: np.ndarray) -> float:
        return d0 + road(speed * t) - y[2]

    def ev_tyre(t: float, y: np.ndarray) -> float:
        return tyre_linear(t, y)

    def ev_spring(t: float, y: np.ndarray) -> float:
        return spring(y[2] - y[0])

    events = [ev_delta, ev_tyre, ev_spring]
    for e in events:
        e.terminal = True  # type: ignore[attr-defined]
    pieces, kinks = [], []
    t0, y0 = 0.0, np.asarray(state0, dtype=float)
    def rk4(t: float, y: np.ndarray, h: float) -> np.ndarray:
        k1 = np.asarray(rhs(t, y))
        k2 = np.asarray(rhs(t + h / 2, y + h / 2 * k1))
        k3 = np.asarray(rhs(t + h / 2, y + h / 2 * k2))
        k4 = np.asarray(rhs(t + h, y + h * k3))
        return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    eps = 1e-7
    for _ in range(1000):
        sol = solve_ivp(rhs, (t0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-13,
                        max_step=5e-3, events=events, dense_output=True)
        assert sol.success
        te = float(sol.t[-1])
        pieces.append((t0, te, sol.sol))
        if sol.status != 1:
            break
        # a grazing contact re-triggers at the restart: step further past it
        eps = eps * 10.0 if te - t0 < 1e-10 else 1e-7
        if te - t0 >= 1e-10:
            kinks.append(te)
        y0 = rk4(te, sol.sol(te), eps)     # bridge the kink with one tiny RK4 step
        t0 = te + eps
    else:
        raise AssertionError("too many events")

    def states(t: np.ndarray) -> np.ndarray:
        out = np.empty((4, t.size))
        for lo, hi, f in pieces:
            sel = (t >= lo) & (t <= hi)
            out[:, sel] = f(t[sel])
        return out

    return states, kinks


@pytest.mark.parametrize("tyre_damping", [0.0, 300.0])
def test_rk4_matches_solve_ivp_with_liftoff_and_touchdown_events(tyre_damping: float) -> None:
    # a smooth 0.12 m, 1.5 m long bump at 10 km/h throws the lunar wheel off the ground
    speed = 10.0 / 3.6
    height, length, start = 0.12, 1.5, 1.0

    def road(x: float | np.ndarray) -> float | np.ndarray:
        u = np.clip((np.asarray(x) - start) / length, 0.0, 1.0)
        return height * np.sin(np.pi * u) ** 4

    def road_slope(x: float | np.ndarray) -> float | np.ndarray:
        u = np.clip((np.asarray(x) - start) / length, 0.0, 1.0)
        return height * 4 * np.sin(np.pi * u) ** 3 * np.cos(np.pi * u) * np.pi / length

    mr = 0.5 + 0.3e-3 * TRAVEL                # a linear table: no kinks inside
    # the reference has no bottoming stop: this bump would reach the default inner frame
    qc = lunar(mr, tyre_damping_n_s_per_m=tyre_damping, tyre_bottoming_mm=None)
    dx = 5e-4
    x = np.arange(0.0, 12.0, dx)
    t_end = 10.0 / speed
    sim = integ.simulate(qc, road(x), dx, speed, 10.0, record_every=1)
    t_rk = sim.record_time_s
    fz_rk = sim.channel("tyre_load_n")[0, 0, 0]
    travel_rk = sim.travel_m[0, 0, 0]
    states, kinks = _reference(qc, lambda p: float(road(p)), lambda p: float(road_slope(p)),
                               speed, t_end, np.zeros(4))
    # the drive must really lose contact, and the travel must stay off the stops
    airborne = fz_rk <= 0.0
    assert airborne.sum() * 1e-3 > 0.1
    takeoffs = np.flatnonzero(~airborne[:-1] & airborne[1:])
    landings = np.flatnonzero(airborne[:-1] & ~airborne[1:])
    assert takeoffs.size >= 1 and landings.size >= 1
    assert np.max(np.abs(travel_rk)) < 0.12
    y_ref = states(t_rk)
    # RK4 at 1 ms across the kinks against the event-located reference: within 0.1 mm
    # on a 120 mm bump, and the same lift-off and touch-down instants within one step
    err_travel = np.max(np.abs((y_ref[2] - y_ref[0]) - travel_rk))
    err_body = np.max(np.abs(y_ref[0] - sim.channel("body_m")[0, 0, 0]))
    err_wheel_speed = np.max(np.abs(y_ref[3] - sim.channel("wheel_m_s")[0, 0, 0]))
    assert err_travel < 1e-4
    assert err_body < 1e-4
    assert err_wheel_speed < 1e-2
    for i in np.concatenate([takeoffs, landings]):
        assert min(abs(t_rk[i] + 0.5e-3 - tk) for tk in kinks) < 1.5e-3


def test_lanes_equal_single_runs() -> None:
    rng = np.random.default_rng(0)
    profiles = np.cumsum(rng.normal(0, 2e-3, (2, 3001)), axis=1)
    mr = np.stack([np.full(TRAVEL.size, 0.55), np.linspace(0.5, 0.6, TRAVEL.size)])
    qc = lunar(0.55)
    qc2 = qcar.QuarterCar.from_corner(LUNAR, TRAVEL, mr)
    speeds = np.array([2.0, 3.0])
    batch = integ.simulate(qc2, profiles, 0.01, speeds, 25.0, record_every=7, chunk_s=0.3)
    for d in range(2):
        one = qcar.QuarterCar.from_corner(LUNAR, TRAVEL, mr[d])
        for p in range(2):
            for v in range(2):
                single = integ.simulate(one, profiles[p], 0.01, speeds[v], 25.0, record_every=7)
                assert_allclose(batch.stats[d, p, v], single.stats[0, 0, 0], rtol=1e-12)
                n = single.record.shape[-1]
                assert_allclose(batch.record[d, p, v, :, :n], single.record[0, 0, 0])
                assert np.all(np.isnan(batch.record[d, p, v, :, n:]))
    assert qc.n_designs == 1
    assert batch.steps[0, 0, 0] == math.ceil(25.0 / (2.0 * 1e-3))


def test_progress_reports_completion() -> None:
    seen: list[float] = []
    integ.simulate(lunar(), flat(10.0), 0.01, 2.0, 8.0, chunk_s=1.0, progress=seen.append)
    assert seen[-1] == pytest.approx(1.0)
    assert len(seen) == 4
    assert seen == sorted(seen)


@pytest.mark.parametrize(("kwargs", "key"), [
    ({"sprung_mass_kg": -1.0}, "sprung_mass_kg"),
    ({"unsprung_mass_kg": 0.0}, "unsprung_mass_kg"),
    ({"damper_n_s_per_m": -5.0}, "damper_n_s_per_m"),
    ({"tyre_n_per_m": float("nan")}, "tyre_n_per_m"),
    ({"bump_stop_mm": -3.0}, "bump_stop_mm"),
    ({"rebound_stop_mm": 5.0}, "rebound_stop_mm"),
    ({"tyre_bottoming_mm": 0.0}, "tyre_bottoming_mm"),
])
def test_bad_parameters_name_the_key(kwargs: dict[str, float], key: str) -> None:
    with pytest.raises(InputError) as err:
        lunar(0.6, **kwargs)
    assert err.value.key == key


def test_bad_tables_and_drives() -> None:
    with pytest.raises(InputError, match=r"motion_ratio\[0, 5\]"):
        mr = np.full(TRAVEL.size, 0.6)
        mr[5] = -0.1
        lunar(mr)
    with pytest.raises(InputError, match="design position"):
        qcar.QuarterCar.from_corner(LUNAR, np.linspace(10, 50, 5), np.full(5, 0.5))
    with pytest.raises(InputError, match="strictly increasing"):
        qcar.QuarterCar.from_corner(LUNAR, [-1.0, 1.0, 0.5], [0.5, 0.5, 0.5])
    with pytest.raises(InputError, match="shape"):
        qcar.QuarterCar.from_corner(LUNAR, TRAVEL, np.full(7, 0.5))
    qc = lunar()
    with pytest.raises(InputError, match="past the profile"):
        integ.simulate(qc, flat(10.0), 0.01, 2.0, 20.0)
    with pytest.raises(InputError, match="speeds_m_s"):
        integ.simulate(qc, flat(10.0), 0.01, [2.0, -1.0], 5.0)
    with pytest.raises(InputError, match="record_every"):
        integ.simulate(qc, flat(10.0), 0.01, 2.0, 5.0, record_every=0)
    with pytest.raises(InputError, match="profiles_m"):
        integ.simulate(qc, np.full(100, np.nan), 0.01, 2.0, 0.5)


def test_non_uniform_table_is_resampled_exactly() -> None:
    travel = np.array([-120.0, -40.0, 0.0, 20.0, 120.0])
    mr = 0.5 + 1e-3 * travel                 # linear: resampling keeps it exact
    qc = qcar.QuarterCar.from_corner(LUNAR, travel, mr)
    steps = np.diff(qc.travel_mm)
    assert_allclose(steps, steps[0])
    assert_allclose(qc.motion_ratio_at([-100.0, 10.0, 77.0])[0], 0.5 + 1e-3 * np.array(
        [-100.0, 10.0, 77.0]))


@pytest.mark.slow
@pytest.mark.parametrize(("cls", "loss_range"), [("C", (0.0005, 0.05)), ("D", (0.02, 0.3))])
def test_iso_roads_match_an_independent_event_located_integration(
        cls: str, loss_range: tuple[float, float]) -> None:
    # pure ISO 8608 roughness seen through the wheel's envelope, 10 km/h, no tyre damping
    # (the wheel really lifts off): the kernel with its default long steps and recording
    # against solve_ivp restarted at every contact event, sampled every 1 ms. The two
    # trajectories separate after the first lift-offs (the motion is sensitive to the
    # touch-down instant), so the statistics are compared within a sampling tolerance:
    # contact loss within 0.01 absolute or 10 % of itself, travel RMS within 3 %.
    from hardpoint.drive import terrain

    speed, distance = 10.0 / 3.6, 150.0
    spec = terrain.preset(cls)
    prof = terrain.generate(distance + 2.0, spec, wheel_radius_m=0.3, seed=2)
    env, dx = prof.envelope_m, prof.spacing_m
    mr = 0.5 + 0.3e-3 * TRAVEL                # a linear table (the reference needs it)
    qc = lunar(mr, tyre_bottoming_mm=None)
    sim = integ.simulate(qc, env, dx, speed, distance)
    assert sim.substeps[0, 0, 0] > 1          # the default path: long steps where smooth
    xs = np.arange(env.size) * dx
    slope = np.diff(env) / dx
    road = _interp_scalar(xs, env)
    probe = np.concatenate([np.random.default_rng(1).uniform(-1.0, xs[-1] + 1.0, 2000),
                            xs[:50]])  # random points and grid points
    assert [road(p) for p in probe.tolist()] == np.interp(probe, xs, env).tolist()

    def road_slope(p: float) -> float:
        i = min(max(int(p / dx), 0), slope.size - 1)
        return float(slope[i])

    r0 = env[0]
    states, _kinks = _reference(qc, road, road_slope, speed, distance / speed,
                                np.array([r0, slope[0] * speed, r0, slope[0] * speed]))
    t = np.arange(int(sim.steps[0, 0, 0])) * 1e-3
    y = states(t)
    delta = qc.static_tyre_deflection_m + np.interp(speed * t, xs, env) - y[2]
    loss_ref = float(np.mean(delta <= 0.0))
    rms_ref = float(np.sqrt(np.mean((y[2] - y[0]) ** 2)))
    loss = float(1.0 - sim.contact_fraction[0, 0, 0])
    rms = float(np.sqrt(sim.stat("sum_x2")[0, 0, 0] / sim.stat("samples")[0, 0, 0]))
    assert loss_range[0] < loss_ref < loss_range[1]
    assert abs(loss - loss_ref) <= max(0.01, 0.1 * loss_ref)
    assert rms == pytest.approx(rms_ref, rel=0.03)


def test_default_tyre_damping_and_bottoming_come_from_the_corner() -> None:
    qc = qcar.QuarterCar.from_corner(LUNAR, TRAVEL, np.full(TRAVEL.size, 0.6))
    assert qc.tyre_damping_n_s_per_m == qcar.DEFAULT_TYRE_DAMPING_N_S_PER_M == 500.0
    static = LUNAR.wheel.unloaded_radius_mm - LUNAR.wheel.loaded_radius_mm
    assert qc.tyre_bottoming_mm == pytest.approx(2.0 * static)
    framed = dataclasses.replace(LUNAR, tyre=dataclasses.replace(
        LUNAR.tyre, inner_frame_radius_mm=220.0, damping_n_s_per_m=350.0))
    qc2 = qcar.QuarterCar.from_corner(framed, TRAVEL, np.full(TRAVEL.size, 0.6))
    assert qc2.tyre_bottoming_mm == pytest.approx(80.0)
    assert qc2.tyre_damping_n_s_per_m == 350.0
    assert "assumed" in qcar.tyre_damping_n_s_per_m(LUNAR)[1]
    assert "assumed" not in qcar.tyre_damping_n_s_per_m(framed)[1]


def test_body_damping_ratio_grows_with_the_tyre_damping() -> None:
    # the body mode rides mostly on the soft tyre: its damping comes from the tyre damper.
    # Check against the free decay of the linear model (logarithmic decrement).
    for ct in (0.0, 500.0):
        qc = lunar(0.6, tyre_damping_n_s_per_m=ct)
        zeta = float(qcar.damping_ratios(qc).body[0])
        nf = qcar.natural_frequencies(qc)
        f = float(nf.body_hz[0])
        w_sq = (2 * math.pi * f) ** 2
        kw = float(qc.wheel_rate_n_per_m[0])
        ratio = (kw - qc.sprung_mass_kg * w_sq) / kw
        amp = 2e-3
        sim = integ.simulate(qc, flat(30.0 / f + 1.0), 0.01, 1.0, 10.0 / f, record_every=1,
                             initial_offset=(amp, 0.0, amp * ratio, 0.0))
        zs = sim.channel("body_m")[0, 0, 0]
        period = round(1e3 / f)
        peaks = [np.max(zs[k * period:(k + 1) * period]) for k in range(1, 8)]
        decrement = np.log(peaks[0] / peaks[-1]) / 6.0
        assert decrement / math.sqrt(4 * math.pi**2 + decrement**2) == pytest.approx(
            zeta, rel=0.05, abs=2e-3)
    assert float(qcar.damping_ratios(lunar(0.6, tyre_damping_n_s_per_m=500.0)).body[0]) > 0.05


def test_tyre_bottoms_on_its_frame_and_the_hub_stays_above_ground() -> None:
    # a 0.2 m step-like bump at 10 km/h drives the hub's approach past the 98 mm frame: the
    # mesh deflection stops at the frame clearance, the frame's ground contact takes the
    # rest within a few mm, the statistics count it, the hub never touches
    qc = lunar(0.5 + 0.3e-3 * TRAVEL, tyre_damping_n_s_per_m=500.0)
    assert qc.tyre_bottoming_mm == pytest.approx(98.1818, rel=1e-4)
    x = np.arange(0.0, 12.0, 0.01)
    road = 0.2 * np.clip((x - 2.0) / 0.3, 0.0, 1.0)
    sim = integ.simulate(qc, road, 0.01, 10.0 / 3.6, 10.0)
    limit = qc.tyre_bottoming_mm * 1e-3
    assert sim.stat("bottomed_samples")[0, 0, 0] > 0
    assert sim.stat("max_deflection")[0, 0, 0] == limit
    penetration = sim.stat("max_frame_penetration")[0, 0, 0]
    assert 0.0 < penetration < 0.03
    assert limit + penetration < LUNAR.wheel.unloaded_radius_mm * 1e-3
    # the largest ground load is met on the frame: the mesh's k_t delta_b plus the frame's
    frame = sim.stat("max_frame_load")[0, 0, 0]
    assert sim.stat("max_fz")[0, 0, 0] == pytest.approx(qc.tyre_n_per_m * limit + frame)
    assert frame > qc.frame_n_per_m * penetration * 0.5
    free = lunar(0.5 + 0.3e-3 * TRAVEL, tyre_damping_n_s_per_m=500.0, tyre_bottoming_mm=None)
    unlimited = integ.simulate(free, road, 0.01, 10.0 / 3.6, 10.0)
    assert unlimited.stat("max_deflection")[0, 0, 0] > limit + penetration
    assert unlimited.stat("bottomed_samples")[0, 0, 0] == 0
    assert unlimited.stat("max_frame_penetration")[0, 0, 0] == 0.0
    assert unlimited.stat("max_frame_load")[0, 0, 0] == 0.0


def test_frame_force_law_saturates_the_mesh_and_adds_the_frame_contact() -> None:
    qc = lunar(0.6, tyre_damping_n_s_per_m=500.0)
    kt, db = qc.tyre_n_per_m, qc.tyre_bottoming_mm * 1e-3
    kf, cf = qc.frame_n_per_m, qc.frame_damping_n_s_per_m
    assert cf == pytest.approx(2 * 0.5 * math.sqrt(kf * qc.unsprung_mass_kg))
    d0 = qc.static_tyre_deflection_m
    # hub approach delta = d0 - z_u (flat road): below, at and beyond the frame clearance
    delta = np.array([0.5 * db, db, db + 0.004, db + 0.004])
    vu = np.array([0.0, 0.0, 0.0, -0.5])         # the last one closes at 0.5 m/s
    state = np.stack([np.zeros(4), np.zeros(4), d0 - delta, vu], axis=-1)
    f = integ.forces(qc, state, 0.0, 0.0)
    np.testing.assert_allclose(f["tyre_deflection_m"], np.minimum(delta, db))
    np.testing.assert_allclose(f["frame_penetration_m"], [0.0, 0.0, 0.004, 0.004], atol=1e-15)
    expected_frame = np.array([0.0, 0.0, kf * 0.004, kf * 0.004 + cf * 0.5])
    np.testing.assert_allclose(f["frame_load_n"], expected_frame, atol=1e-6)
    np.testing.assert_allclose(f["tyre_load_n"], kt * np.minimum(delta, db) + expected_frame,
                               atol=1e-6)


def test_bottoming_drive_agrees_with_a_fine_step_reference() -> None:
    # the default step (1 ms, long steps between the kinks) against 0.05 ms fine steps
    # only, over bumps that bottom the tyre repeatedly
    qc = lunar(0.5 + 0.3e-3 * TRAVEL, tyre_damping_n_s_per_m=500.0)
    x = np.arange(0.0, 40.0, 0.01)
    road = 0.2 * np.clip((x - 2.0) / 0.3, 0.0, 1.0) - 0.2 * np.clip((x - 14.0) / 0.5, 0.0, 1.0)
    road += 0.15 * np.clip((x - 24.0) / 0.2, 0.0, 1.0)
    run = integ.simulate(qc, road, 0.01, 10.0 / 3.6, 38.0)
    ref = integ.simulate(qc, road, 0.01, 10.0 / 3.6, 38.0, dt_s=5e-5, record_every=200,
                         max_substeps=1)
    assert run.stat("long_steps")[0, 0, 0] > 0
    assert ref.stat("bottomed_samples")[0, 0, 0] > 0
    for name, rel in (("max_frame_penetration", 0.02), ("max_frame_load", 0.02),
                      ("max_fz", 0.02), ("max_x", 0.01), ("min_x", 0.01)):
        assert run.stat(name)[0, 0, 0] == pytest.approx(ref.stat(name)[0, 0, 0], rel=rel), name
    share = run.stat("bottomed_samples") / run.stat("samples")
    share_ref = ref.stat("bottomed_samples") / ref.stat("samples")
    assert share[0, 0, 0] == pytest.approx(share_ref[0, 0, 0], rel=0.03)
    assert run.mean_tyre_load_n[0, 0, 0] == pytest.approx(ref.mean_tyre_load_n[0, 0, 0],
                                                            rel=1e-3)
