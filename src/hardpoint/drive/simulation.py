"""A drive over generated terrain: bounce, contact loss and tyre wear per kilometre.

The chain
---------
1. :mod:`hardpoint.drive.terrain` generates a seeded profile and the envelope a rigid wheel of the
   corner's unloaded radius sees.
2. :mod:`hardpoint.drive.quarter_car` drives the corner's quarter car (the motion ratio from the
   kinematic sweep) over it with fixed-step RK4: wheel travel and tyre load in time.
3. Along the drive, camber, toe, and the contact point's lateral position follow the travel
   through the kinematic curves of the
   :class:`~hardpoint.kinematics.sweep.Sweep` (linear between its
   samples, held at the end values beyond the stroke). The side slip of the tread is toe
   plus the scrub of the contact point,

       sigma = tan(toe) + (d y_c / d z) * z' / V,

   with ``y_c`` the contact point's lateral displacement (outboard +, which adds to toe-in:
   both move the ground inboard relative to the wheel's heading), ``z'`` the travel rate and
   ``V`` the forward speed. The brush model (:mod:`hardpoint.tyre.model`) turns the slip and the
   camber into wear work at the *instantaneous* load; a wheel in the air wears nothing.

Results per design, seed and speed (arrays of shape (n_designs, n_seeds, n_speeds)):
contact-loss fraction, lift-offs per km, longest airborne distance, dynamic load coefficient
``sigma(Fz) / Fz0`` (``Fz0`` the static corner load), peak and mean tyre load, body
acceleration RMS, travel RMS, maximum and minimum, the time at the stops, histograms of
travel, camber and toe, the wear work per km (J/km), and the comprehensive wear work
weighted by the drive's travel distribution (N mm per contact passage, at the static load).

The statistics of the quarter car are taken at every integration step; the wear work and
the histograms use the recorded (decimated, default 10 ms) samples.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import DRIVE_TERRAIN_PRESET, CamberMode
from hardpoint.drive import integration as integ
from hardpoint.drive import kernel, terrain
from hardpoint.drive import quarter_car as qcar
from hardpoint.drive.tyre_adapter import _brush_wear_nmm, _tyre_model, _wear_energy
from hardpoint.errors import InputError
from hardpoint.kinematics.sweep import Sweep
from hardpoint.values import by_value

SOURCE = "drive"

DEFAULT_TERRAIN_PRESET = DRIVE_TERRAIN_PRESET
"""Named terrain of the default drive (:data:`hardpoint.drive.terrain.TERRAIN_PRESETS`)."""

BODY_DAMPING_WARN = 0.05
"""Warn when the body mode's damping ratio is below this, -."""

UNSEATED_WARN = 0.05
"""Warn when the spring is unseated for more than this share of the drive, -."""

CONSTANT_SPEED = ("constant forward speed: the wheel's position along the path is X0 + V t "
                  "(no traction, braking or pitch: the drive's speed is imposed)")

METRICS: dict[str, str] = {
    "contact_loss_fraction": "share of the drive with no tyre load, -",
    "liftoffs_per_km": "lift-offs (contact to no contact) per km",
    "longest_airborne_m": "longest distance without tyre load, m",
    "dlc": "dynamic load coefficient sigma(Fz) / Fz0 over the whole drive, -",
    "dlc_in_contact": "sigma(Fz) / Fz0 over the time in contact, -",
    "peak_load_n": "largest tyre load, N",
    "mean_tyre_load_n": "time-mean tyre load over the whole drive, N",
    "mean_load_in_contact_n": "mean tyre load over the time in contact, N",
    "body_acc_rms_m_s2": "RMS of the body's vertical acceleration, m/s^2",
    "travel_rms_mm": "RMS wheel travel about the design position, mm",
    "travel_rms_in_contact_mm": "RMS wheel travel over the time in contact, mm",
    "travel_max_mm": "largest jounce, mm",
    "travel_min_mm": "largest rebound (most negative travel), mm",
    "bump_stop_fraction": "share of the drive on the bump stop, -",
    "rebound_stop_fraction": "share of the drive on the rebound stop, -",
    "spring_unseated_fraction": "share of the drive with the spring beyond its free length, -",
    "past_table_fraction": "share of the drive with the travel outside the kinematic sweep, -",
    "max_tyre_deflection_mm": "largest tyre (mesh) deflection, mm: at most the bottoming "
                              "deflection, where the inner frame meets the ground",
    "max_frame_penetration_mm": "largest penetration of the inner frame into the ground "
                                "(its contact compliance; 0 if it never bottoms), mm",
    "peak_frame_load_n": "largest load carried by the inner frame's ground contact (beyond "
                         "the mesh's k_t delta_b), N",
    "tyre_bottoming_fraction": "share of the time in contact with the tyre bottomed: the "
                               "mesh deflected to the inner frame's clearance and the frame "
                               "on the ground (the frame-contact share), -",
    "wear_per_km_j": "brush wear work per km driven at the instantaneous load, J/km",
    "wear_toe_per_km_j": "toe (and scrub) part of wear_per_km_j, J/km",
    "wear_camber_per_km_j": "camber part of wear_per_km_j, J/km",
    "weighted_wear_nmm": "comprehensive wear work per contact passage at the static load, "
                         "weighted by the drive's in-contact travel distribution, N mm",
    "comprehensive_wear_nmm": "comprehensive wear work: the plain mean over the stroke at the "
                              "static load, N mm",
}
"""Every result of :class:`Drive`, with units."""

HISTOGRAMS = ("travel_mm", "camber_deg", "toe_deg")


@by_value
@dataclass(frozen=True)
class Histogram:
    """Histogram of a quantity over the recorded samples of a drive.

    Attributes
    ----------
    edges : ndarray, shape (n_bins + 1,)
        Bin edges (unit in the quantity's name).
    counts : ndarray, shape (n_designs, n_seeds, n_speeds, n_bins)
        Share of all recorded samples in each bin, -.
    contact_counts : ndarray, shape (n_designs, n_seeds, n_speeds, n_bins)
        Share of all recorded samples in each bin with the tyre on the ground, -.
    """

    edges: FloatArray
    counts: FloatArray
    contact_counts: FloatArray


@dataclass(frozen=True, eq=False)
class Drive:
    """Result of :func:`drive`.

    Attributes
    ----------
    corner : Corner
    sweep : Sweep
        The kinematic curves used (batch-shaped).
    profiles : tuple of terrain.Profile
        One per seed.
    simulation : quarter_car.Simulation
    seeds : tuple of int
    speeds_kmh : ndarray, shape (n_speeds,)
    distance_km : float
    camber_mode : str
    metrics : dict of str to ndarray, shape (n_designs, n_seeds, n_speeds)
        See :data:`METRICS`. NaN for a design whose sweep failed.
    histograms : dict of str to Histogram
        ``travel_mm``, ``camber_deg``, ``toe_deg``.
    wear_curve_nmm : ndarray, shape (n_designs, n_travel)
        Wear work per passage along the stroke at the static load, N mm.
    ok : ndarray of bool, shape (n_designs,)
        Designs with complete kinematic curves.
    """

    corner: Corner
    sweep: Sweep
    profiles: tuple[terrain.Profile, ...]
    simulation: integ.Simulation
    seeds: tuple[int, ...]
    speeds_kmh: FloatArray
    distance_km: float
    camber_mode: str
    metrics: dict[str, FloatArray]
    histograms: dict[str, Histogram]
    wear_curve_nmm: FloatArray
    ok: npt.NDArray[np.bool_]
    _valid: npt.NDArray[np.int64] = field(repr=False)
    _overrides: tuple[str, ...] = field(default=(), repr=False)

    @property
    def quarter_car(self) -> qcar.QuarterCar:
        """The quarter cars of the valid designs."""
        return self.simulation.quarter_car

    def scalar(self, name: str, design: int = 0, seed: int = 0, speed: int = 0) -> float:
        """One metric of one design, seed index and speed index."""
        return float(self.metrics[name][design, seed, speed])

    def results(self, design: int = 0, seed: int = 0, speed: int = 0) -> dict[str, float]:
        """Every metric of one lane as plain floats (JSON-ready)."""
        return {name: self.scalar(name, design, seed, speed) for name in METRICS}

    def history(self, design: int = 0, seed: int = 0, speed: int = 0) -> dict[str, FloatArray]:
        """Recorded time history of one lane, boundary units (mm, deg, N).

        Returns
        -------
        dict of str to ndarray, shape (n,)
            ``time_s``, ``distance_m``, ``road_mm``, ``body_mm``, ``wheel_mm``, ``travel_mm``,
            ``tyre_load_n``, ``body_acc_m_s2``, ``camber_deg``, ``toe_deg``, ``slip_deg``,
            ``wear_per_m_j``.
        """
        if not self.ok[design]:
            raise InputError(SOURCE, "design", design, "this design's sweep failed")
        d = int(np.searchsorted(self._valid, design))
        sim = self.simulation
        n = int((sim.steps[d, seed, speed] - 1) // sim.record_every + 1)
        ch = {name: sim.channel(name)[d, seed, speed, :n] for name in integ.CHANNELS}
        t = sim.record_time_s[:n]
        v = sim.speeds_m_s[speed]
        travel = (ch["wheel_m"] - ch["body_m"]) * 1e3
        rate = ch["wheel_m_s"] - ch["body_m_s"]
        curves = _curves(self.sweep, self._valid[d : d + 1])
        camber, toe, slip = _along(curves, travel[None], rate[None], v)
        energy = _wear_energy(self._tyre(), slip, camber, ch["tyre_load_n"][None],
                              self.camber_mode)[0]
        return {
            "time_s": t,
            "distance_m": v * t,
            "road_mm": ch["road_m"] * 1e3,
            "body_mm": ch["body_m"] * 1e3,
            "wheel_mm": ch["wheel_m"] * 1e3,
            "travel_mm": travel,
            "tyre_load_n": ch["tyre_load_n"],
            "body_acc_m_s2": ch["body_acc_m_s2"],
            "camber_deg": camber[0],
            "toe_deg": toe[0],
            "slip_deg": np.degrees(np.arctan(slip[0])),
            "wear_per_m_j": energy[0],
        }

    def terrain_summary(self, seed: int = 0) -> dict[str, object]:
        """:func:`terrain_summary` of the profile of seed index ``seed`` over the drive."""
        return terrain_summary(self.profiles[seed], self.distance_km * 1e3)

    def warnings(self, design: int = 0) -> list[str]:
        """Warnings about one design's drives (every seed and speed), one sentence each.

        The body mode's damping ratio under :data:`BODY_DAMPING_WARN`; the spring unseated
        for more than :data:`UNSEATED_WARN` of a drive; travel outside the kinematic sweep
        (the motion ratio, camber and toe are held at the stroke ends there); the tyre
        bottomed on its inner frame.
        """
        if not self.ok[design]:
            return design_warnings({}, ok=False)
        d = int(np.searchsorted(self._valid, design))
        return design_warnings(
            {k: v[design] for k, v in self.metrics.items()}, ok=True,
            body_damping_ratio=float(qcar.damping_ratios(self.quarter_car).body[d]),
            swept_mm=(float(self.sweep.travel_mm[0]), float(self.sweep.travel_mm[-1])),
            tyre_bottoming_mm=self.quarter_car.tyre_bottoming_mm)

    def _tyre(self) -> Any:
        return _tyre_model(self.corner)

    def _damping_assumption(self) -> str:
        if "tyre_damping_n_s_per_m" in self._overrides:
            return (f"tyre damping {self.quarter_car.tyre_damping_n_s_per_m:g} N s/m "
                    "(given for this drive)")
        return qcar.tyre_damping_n_s_per_m(self.corner)[1]

    def settings(self) -> dict[str, object]:
        """The inputs of the drive, JSON-ready."""
        spec = self.profiles[0].spec
        qc = self.quarter_car
        nf = qcar.natural_frequencies(qc)
        zeta = qcar.damping_ratios(qc)
        return {
            "terrain": _spec_dict(spec),
            "terrain_g0_m3": spec.background_g0_m3,
            "speeds_kmh": [float(s) for s in self.speeds_kmh],
            "distance_km": self.distance_km,
            "seeds": list(self.seeds),
            "dt_s": self.simulation.dt_s,
            "long_step_substeps": sorted({int(n) for n in self.simulation.substeps.ravel()}),
            "record_dt_s": self.simulation.record_dt_s,
            "camber_mode": self.camber_mode,
            "wheel_radius_mm": self.corner.wheel.unloaded_radius_mm,
            "quarter_car": {
                "sprung_mass_kg": qc.sprung_mass_kg,
                "unsprung_mass_kg": qc.unsprung_mass_kg,
                "gravity_m_s2": qc.gravity_m_s2,
                "spring_n_per_m": qc.spring_n_per_m,
                "damper_n_s_per_m": qc.damper_n_s_per_m,
                "tyre_n_per_m": qc.tyre_n_per_m,
                "tyre_damping_n_s_per_m": qc.tyre_damping_n_s_per_m,
                "tyre_bottoming_mm": qc.tyre_bottoming_mm,
                "bump_stop_mm": qc.bump_stop_mm,
                "rebound_stop_mm": qc.rebound_stop_mm,
                "stop_n_per_m": qc.stop_n_per_m,
                "frame_n_per_m": qc.frame_n_per_m,
                "frame_damping_n_s_per_m": qc.frame_damping_n_s_per_m,
                "stop_damping_n_s_per_m": qc.stop_damping_n_s_per_m,
                "spring_can_pull": qc.spring_can_pull,
                "corner_load_n": qc.corner_load_n,
                "preload_n": [float(x) for x in qc.preload_n],
                "spring_static_compression_mm": [float(x) for x in
                                                 qc.spring_static_compression_mm],
                "spring_unseats_at_travel_mm": [float(x) for x in qc.unseat_travel_mm],
                "motion_ratio_at_design": [float(x) for x in qc.motion_ratio_at(0.0)],
                "wheel_rate_n_per_m": [float(x) for x in nf.wheel_rate_n_per_m],
                "wheel_damping_n_s_per_m": [float(x) for x in qc.wheel_damping_n_s_per_m],
                "body_hz": [float(x) for x in nf.body_hz],
                "wheel_hop_hz": [float(x) for x in nf.wheel_hz],
                "body_damping_ratio": [float(x) for x in zeta.body],
                "wheel_hop_damping_ratio": [float(x) for x in zeta.wheel],
            },
            "assumptions": [
                CONSTANT_SPEED,
                self._damping_assumption(),
                qcar.bottoming_deflection_mm(self.corner)[1]
                if "tyre_bottoming_mm" not in self._overrides else
                f"tyre bottoming deflection {qc.tyre_bottoming_mm} mm (given)",
                f"a crater or rock is met when it overlaps the {1e3 * spec.wheel_width_m:g} mm "
                "wide wheel track",
                "the wheel follows the envelope of a rigid wheel of the unloaded radius; the "
                "tyre is a unilateral radial spring and damper whose deflection stops at the "
                "inner frame (the bottoming deflection); beyond it the frame's ground contact "
                f"is a spring of {qc.frame_n_per_m:.3g} N/m (frame and regolith; assumed) "
                f"with {qc.frame_damping_n_s_per_m:.3g} N s/m",
                "spring and damper act along the damper axis through the kinematic motion "
                "ratio; the coil spring cannot pull" if not qc.spring_can_pull else
                "spring and damper act along the damper axis through the kinematic motion "
                "ratio; the spring is captive (can pull)",
                "camber, toe and contact-point lateral position follow the travel through the "
                "sweep, held at the stroke-end values beyond it",
                "slip = tan(toe) + scrub velocity / speed; wear work from the brush model at "
                "the instantaneous load (loads past k_r R are clipped for the contact length)",
                *_tyre_model(self.corner).assumptions,
            ],
        }


def design_warnings(metrics: Mapping[str, FloatArray], *, ok: bool,
                    body_damping_ratio: float = math.nan,
                    swept_mm: tuple[float, float] = (math.nan, math.nan),
                    tyre_bottoming_mm: float | None = None) -> list[str]:
    """The warnings of :meth:`Drive.warnings` for one design from its metrics over every
    seed and speed (arrays (n_seeds, n_speeds)), the body mode's damping ratio, the swept
    travel range (mm) and the tyre's bottoming deflection (mm); ``ok`` false: its sweep
    failed."""
    if not ok:
        return ["this design's kinematic sweep failed: no drive"]
    out = []
    zeta = body_damping_ratio
    if zeta < BODY_DAMPING_WARN:
        out.append(f"body-mode damping ratio {100 * zeta:.2g} % is under "
                   f"{100 * BODY_DAMPING_WARN:g} %: each bounce keeps most of its speed")
    m = metrics
    unseated = float(np.max(m["spring_unseated_fraction"]))
    if unseated > UNSEATED_WARN:
        out.append(f"the spring is unseated (beyond its free length) {100 * unseated:.3g} % "
                   f"of the drive (> {100 * UNSEATED_WARN:g} %)")
    past = float(np.max(m["past_table_fraction"]))
    if past > 0.0:
        lo, hi = np.min(m["travel_min_mm"]), np.max(m["travel_max_mm"])
        out.append(f"travel leaves the swept range {swept_mm[0]:g}..{swept_mm[1]:g} mm for "
                   f"{100 * past:.3g} % of the drive (from {lo:.4g} to {hi:.4g} mm); the "
                   "kinematics are held at the stroke ends there")
    bottomed = float(np.max(m["tyre_bottoming_fraction"]))
    if bottomed > 0.0:
        limit = "?" if tyre_bottoming_mm is None else f"{tyre_bottoming_mm:.4g}"
        out.append(f"the tyre bottoms on its inner frame ({limit} mm) for "
                   f"{100 * bottomed:.3g} % of the time in contact: the frame carries up "
                   f"to {np.max(m['peak_frame_load_n']):.4g} N and penetrates "
                   f"the ground by up to "
                   f"{np.max(m['max_frame_penetration_mm']):.3g} mm")
    return out


def wheel_width_m(corner: Corner) -> float:
    """Tread width of the corner's tyre (``tyre.width_mm``) or the default 0.25 m, m."""
    w = corner.tyre.width_mm
    return terrain.DEFAULT_WHEEL_WIDTH_M if w is None else float(w) * 1e-3


def terrain_summary(profile: terrain.Profile, distance_m: float) -> dict[str, object]:
    """What the drive met on one profile: crossings per km, the share of the path inside a
    feature, and the ISO 8608 class that the background, the ground and the wheel's
    envelope fit (Welch PSD, :func:`hardpoint.drive.terrain.psd`) over ``distance_m``.

    Returns
    -------
    dict
        JSON-ready values; ``effective_class`` is the class of the envelope (what the
        tyre sees), ``terrain_class`` the background's label.
    """
    p = profile
    n = min(round(distance_m / p.spacing_m) + 1, p.x_m.size)
    seg = min(100.0, 0.5 * (n - 1) * p.spacing_m)
    fits = {name: terrain.psd(z[:n], p.spacing_m, segment_m=seg) for name, z in
            (("background", p.background_m), ("ground", p.ground_m), ("envelope", p.envelope_m))}
    km = distance_m * 1e-3
    inside = np.mean(np.abs(p.ground_m[:n] - p.background_m[:n]) > 0.0)
    on_path = {name: f.position_m <= distance_m for name, f in
               (("craters", p.craters), ("rocks", p.rocks))}
    crat = p.craters.diameter_m[on_path["craters"]]
    rock = p.rocks.diameter_m[on_path["rocks"]]
    return {
        "name": p.spec.name,
        "terrain_class": p.spec.terrain_class,
        "effective_class": fits["envelope"].terrain_class,
        "length_m": float(distance_m),
        "spacing_m": p.spacing_m,
        "wheel_width_m": p.spec.wheel_width_m,
        "craters_crossed": int(crat.size),
        "rocks_crossed": int(rock.size),
        "craters_per_km": crat.size / km,
        "rocks_per_km": rock.size / km,
        "largest_crater_m": float(crat.max()) if crat.size else None,
        "largest_rock_m": float(rock.max()) if rock.size else None,
        "feature_path_fraction": float(inside),
        **{f"{name}_fit_g0_m3": f.g0_m3 for name, f in fits.items()},
        **{f"{name}_fit_class": f.terrain_class for name, f in fits.items()},
    }


# ------------------------------------------------------------------------- kinematics


@dataclass(frozen=True, eq=False)
class _Curves:
    travel_mm: FloatArray          # (n_t,)
    camber_deg: FloatArray         # (n_d, n_t)
    toe_deg: FloatArray            # (n_d, n_t)
    contact_y_mm: FloatArray       # (n_d, n_t)
    contact_dy_dz: FloatArray      # (n_d, n_t)


def _curves(sw: Sweep, rows: npt.NDArray[np.int64]) -> _Curves:
    def rows_of(name: str) -> FloatArray:
        return np.atleast_2d(getattr(sw, name))[rows]

    y = rows_of("contact_half_track_change_mm")
    return _Curves(sw.travel_mm, rows_of("camber_deg"), rows_of("toe_deg"), y,
                   np.gradient(y, sw.travel_mm, axis=1))


def _interp_rows(x: FloatArray, xp: FloatArray, fp: FloatArray) -> FloatArray:
    """Row-wise linear interpolation, held at the ends: x (n_d, ...), fp (n_d, n_t)."""
    h = xp[1] - xp[0]
    uniform = np.allclose(np.diff(xp), h)
    if not uniform:
        return np.stack([np.interp(x[i], xp, fp[i]) for i in range(fp.shape[0])])
    f = np.clip((x - xp[0]) / h, 0.0, xp.size - 1.0)
    j = np.minimum(f.astype(np.int64), xp.size - 2)
    u = f - j
    rows = np.arange(fp.shape[0]).reshape((-1,) + (1,) * (x.ndim - 1))
    return np.asarray(fp[rows, j] * (1.0 - u) + fp[rows, j + 1] * u, dtype=np.float64)


def _interp_many(x: FloatArray, xp: FloatArray, tables: list[FloatArray]) -> list[FloatArray]:
    """:func:`_interp_rows` of several tables (n_d, n_t) at the same x (n_d, ...): one
    compiled pass on a uniform grid."""
    h = xp[1] - xp[0]
    if not np.allclose(np.diff(xp), h) or x.ndim < 2:
        return [_interp_rows(x, xp, t) for t in tables]
    flat = np.ascontiguousarray(x.reshape(x.shape[0], -1))
    out = np.empty((len(tables), *flat.shape))
    kernel.interp_rows(flat, float(xp[0]), float(h), np.ascontiguousarray(np.stack(tables)), out)
    return [o.reshape(x.shape) for o in out]


@overload
def _along(c: _Curves, travel_mm: FloatArray, rate_m_s: FloatArray,
           speed_m_s: float | FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]: ...


@overload
def _along(c: _Curves, travel_mm: FloatArray, rate_m_s: FloatArray,
           speed_m_s: float | FloatArray, extra: FloatArray
           ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]: ...


def _along(c: _Curves, travel_mm: FloatArray, rate_m_s: FloatArray,
           speed_m_s: float | FloatArray, extra: FloatArray | None = None
           ) -> tuple[FloatArray, ...]:
    """Camber (deg), toe (deg) and side slip sigma (-) along a drive, arrays (n_d, ...), and
    the table ``extra`` (n_d, n_t) along it when given."""
    tables = [c.camber_deg, c.toe_deg, c.contact_dy_dz]
    if extra is not None:
        tables.append(extra)
    camber, toe, dydz, *rest = _interp_many(travel_mm, c.travel_mm, tables)
    inside = (travel_mm >= c.travel_mm[0]) & (travel_mm <= c.travel_mm[-1])
    scrub = np.where(inside, dydz * rate_m_s, 0.0)  # m/s: (mm/mm) * m/s
    slip = np.tan(np.radians(toe)) + scrub / speed_m_s
    return (camber, toe, slip, *rest)


# ------------------------------------------------------------------------- the drive


def _spec_dict(spec: terrain.TerrainSpec) -> dict[str, object]:
    out = asdict(spec)
    lo, hi = spec.band_cycles_per_m
    out["band_cycles_per_m"] = [lo, hi if math.isfinite(hi) else None]
    return out


def _as_tuple(values: int | float | Sequence[int] | Sequence[float] | npt.ArrayLike,
              key: str) -> FloatArray:
    arr = np.atleast_1d(np.asarray(values, dtype=np.float64))
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise InputError(SOURCE, key, values, "must be one or more finite numbers")
    return arr


def drive(
    corner: Corner,
    sw: Sweep,
    *,
    terrain_spec: terrain.TerrainSpec | None = None,
    speeds_kmh: float | Sequence[float] = 10.0,
    distance_km: float = 1.0,
    seeds: int | Sequence[int] = 1,
    dt_s: float = integ.DEFAULT_DT_S,
    max_substeps: int = integ.DEFAULT_MAX_SUBSTEPS,
    record_dt_s: float = 0.01,
    camber_mode: CamberMode = "parts",
    histogram_bins: int = 48,
    quarter_car: dict[str, float | bool | None] | None = None,
    profiles: Sequence[terrain.Profile] | None = None,
    progress: Callable[[float], None] | None = None,
) -> Drive:
    """Drive a corner (or a batch of designs) over generated terrain.

    Parameters
    ----------
    corner : Corner
        Vehicle, wheel and tyre data (shared by every design).
    sw : Sweep
        Kinematic curves: one corner (:func:`hardpoint.kinematics.sweep.sweep`) or a batch
        (:func:`hardpoint.kinematics.sweep.sweep_batch`); needs ``motion_ratio``, ``camber_deg``,
        ``toe_deg`` and ``contact_half_track_change_mm`` along ``travel_mm``.
    terrain_spec : terrain.TerrainSpec, optional
        Default: the "mare" preset (:func:`hardpoint.drive.terrain.preset`) with the
        corner's tread width (:func:`wheel_width_m`).
    speeds_kmh : float or sequence of float
        Forward speeds, km/h.
    distance_km : float
        Distance of each drive, km.
    seeds : int or sequence of int
        One terrain per seed.
    dt_s, record_dt_s : float
        Fine RK4 step and recording interval (a multiple of the step), s.
    max_substeps : int
        Longest step where the force law is smooth, in fine steps (1: fine steps only; see
        :mod:`hardpoint.drive.kernel`).
    camber_mode : {"parts", "signed", "spin"}
        Camber route of the brush model.
    histogram_bins : int
        Bins of the travel, camber and toe histograms.
    quarter_car : dict, optional
        Overrides of :class:`~hardpoint.drive.quarter_car.QuarterCar` fields (e.g.
        ``{"unsprung_mass_kg": 40.0, "tyre_damping_n_s_per_m": 300.0}``).
    profiles : sequence of terrain.Profile, optional
        Use these profiles (one per seed) instead of generating them.
    progress : callable, optional
        ``progress(fraction)`` during the integration.

    Returns
    -------
    Drive
    """
    from hardpoint.defaults import CAMBER_MODES

    if camber_mode not in CAMBER_MODES:
        raise InputError(SOURCE, "camber_mode", camber_mode,
                         f"expected one of {', '.join(CAMBER_MODES)}")
    speeds = _as_tuple(speeds_kmh, "speeds_kmh")
    if np.any(speeds <= 0.0):
        raise InputError(SOURCE, "speeds_kmh", speeds_kmh, "speeds must be > 0 km/h")
    if not (math.isfinite(distance_km) and distance_km > 0.0):
        raise InputError(SOURCE, "distance_km", distance_km, "must be a finite number > 0")
    seed_list = tuple(int(s) for s in np.atleast_1d(seeds))
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise InputError(SOURCE, "dt_s", dt_s, "must be a finite number > 0")
    if not (math.isfinite(record_dt_s) and record_dt_s >= dt_s):
        raise InputError(SOURCE, "record_dt_s", record_dt_s, f"must be >= dt_s = {dt_s}")
    record_every = round(record_dt_s / dt_s)
    if abs(record_every * dt_s - record_dt_s) > 1e-9 * record_dt_s:
        raise InputError(SOURCE, "record_dt_s", record_dt_s,
                         f"must be a whole multiple of dt_s = {dt_s}")
    if not (isinstance(histogram_bins, int) and histogram_bins >= 1):
        raise InputError(SOURCE, "histogram_bins", histogram_bins, "must be an integer >= 1")

    mr_all = np.atleast_2d(sw.motion_ratio)
    needed = np.stack([np.atleast_2d(getattr(sw, n)) for n in
                       ("motion_ratio", "camber_deg", "toe_deg", "contact_half_track_change_mm")])
    ok = np.all(np.isfinite(needed), axis=(0, 2))
    valid = np.flatnonzero(ok)
    if valid.size == 0:
        raise InputError(SOURCE, "sweep", "all designs",
                         "no design has complete kinematic curves (every sweep failed)")
    overrides = dict(quarter_car or {})
    qc = qcar.QuarterCar.from_corner(corner, sw.travel_mm, mr_all[valid], **overrides)

    distance_m = distance_km * 1e3
    radius_m = corner.wheel.unloaded_radius_mm * 1e-3
    if profiles is None:
        spec = terrain_spec or terrain.preset(DEFAULT_TERRAIN_PRESET,
                                              wheel_width_m=wheel_width_m(corner))
        margin = 2.0 * radius_m + 1.0
        profiles = tuple(terrain.generate(distance_m + margin, spec, wheel_radius_m=radius_m,
                                          seed=s) for s in seed_list)
    else:
        profiles = tuple(profiles)
        if len(profiles) != len(seed_list):
            raise InputError(SOURCE, "profiles", len(profiles),
                             f"need one profile per seed ({len(seed_list)})")
    spacing = profiles[0].spacing_m
    n_x = min(p.envelope_m.size for p in profiles)
    env = np.stack([p.envelope_m[:n_x] for p in profiles])
    sim = integ.simulate(qc, env, spacing, speeds / 3.6, distance_m, dt_s=dt_s,
                         record_every=record_every, max_substeps=max_substeps,
                         progress=progress)

    tyre = _tyre_model(corner)
    curves = _curves(sw, valid)
    metrics, hists = _evaluate(sim, curves, tyre, speeds / 3.6, distance_km, camber_mode,
                               histogram_bins, qc)
    wear_curve = _static_wear_curve(tyre, np.atleast_2d(sw.camber_deg), np.atleast_2d(sw.toe_deg),
                                    camber_mode)
    shape = (ok.size, len(seed_list), speeds.size)
    full = {k: _scatter(v, valid, shape) for k, v in metrics.items()}
    full_h = {k: Histogram(h.edges, _scatter(h.counts, valid, (*shape, h.counts.shape[-1])),
                           _scatter(h.contact_counts, valid, (*shape, h.counts.shape[-1])))
              for k, h in hists.items()}
    return Drive(corner=corner, sweep=sw, profiles=profiles, simulation=sim, seeds=seed_list,
                 speeds_kmh=speeds, distance_km=float(distance_km), camber_mode=camber_mode,
                 metrics=full, histograms=full_h, wear_curve_nmm=wear_curve, ok=ok,
                 _valid=valid, _overrides=tuple(overrides))


def _scatter(values: FloatArray, rows: npt.NDArray[np.int64], shape: tuple[int, ...]
             ) -> FloatArray:
    out = np.full(shape, np.nan)
    out[rows] = values
    return out


def _static_wear_curve(tyre, camber_deg: FloatArray, toe_deg: FloatArray,  # type: ignore[no-untyped-def]
                       mode: str) -> FloatArray:
    ok = np.isfinite(camber_deg) & np.isfinite(toe_deg)
    out = np.full(camber_deg.shape, np.nan)
    if ok.any():
        w_toe, w_cam, _a = _brush_wear_nmm(tyre, toe_deg[ok], camber_deg[ok], None, mode)
        out[ok] = w_toe + w_cam
    return out


def _histogram_edges(sim: integ.Simulation, curves: _Curves, bins: int) -> FloatArray:
    """Edges (3, bins + 1) of the travel (mm), camber and toe (deg) histograms: the stroke
    and every travel the drives reached; the ranges of the kinematic curves."""
    travel_lo = 1e3 * float(np.min(sim.stat("min_x")))
    travel_hi = 1e3 * float(np.max(sim.stat("max_x")))
    out = []
    for lo, hi in ((min(curves.travel_mm[0], travel_lo), max(curves.travel_mm[-1], travel_hi)),
                   (np.min(curves.camber_deg), np.max(curves.camber_deg)),
                   (np.min(curves.toe_deg), np.max(curves.toe_deg))):
        if not hi > lo:
            lo, hi = lo - 0.5, hi + 0.5
        out.append(np.linspace(lo, hi, bins + 1))
    return np.stack(out)


def _wear_sums_fused(sim: integ.Simulation, curves: _Curves, tyre,  # type: ignore[no-untyped-def]
                     speeds_m_s: FloatArray, mode: str, bins: int, w_static: FloatArray
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`_wear_sums_numpy` in one compiled pass (:func:`hardpoint.drive.kernel.wear_pass`)."""
    n_d, n_p, n_v = sim.steps.shape
    rec = sim.record.reshape(n_d * n_p * n_v, *sim.record.shape[-2:])
    lane_design = np.repeat(np.arange(n_d), n_p * n_v)
    lane_speed = np.tile(np.asarray(speeds_m_s, dtype=np.float64), n_d * n_p)
    edges = _histogram_edges(sim, curves, bins)
    scale = 1.0
    if tyre.half_length_given:
        scale = tyre.nominal_half_length_m / _chord_m(tyre, tyre.nominal_load_n)
    params = np.array([tyre.radius_m, tyre.radial_stiffness_n_per_m, tyre.friction_coefficient,
                       tyre.tread_stiffness_n_per_m2,
                       np.nan if tyre.camber_slip_ratio is None else tyre.camber_slip_ratio,
                       scale, tyre.radial_stiffness_n_per_m * tyre.radius_m * (1.0 - 1e-6)])
    tables = np.ascontiguousarray(np.stack([curves.camber_deg, curves.toe_deg,
                                            curves.contact_dy_dz, w_static]))
    sums = np.empty((rec.shape[0], 6))
    counts = np.empty((rec.shape[0], 2, 3, bins))
    t = curves.travel_mm
    kernel.wear_pass(rec, lane_design, lane_speed, float(t[0]), float(t[1] - t[0]), float(t[-1]),
                     tables, params, mode == "signed", edges, sums, counts)
    return (sums.reshape(n_d, n_p, n_v, 6), counts.reshape(n_d, n_p, n_v, 2, 3, bins), edges)


def _chord_m(tyre, load_n: float) -> float:  # type: ignore[no-untyped-def]
    from hardpoint.tyre import brush as tyre_brush

    return float(tyre_brush.chord_half_length_m(load_n, tyre.radius_m,
                                                tyre.radial_stiffness_n_per_m))


def _wear_sums_numpy(sim: integ.Simulation, curves: _Curves, tyre,  # type: ignore[no-untyped-def]
                     speeds_m_s: FloatArray, mode: str, bins: int, w_static: FloatArray
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per-lane sums over the recorded samples (numpy, through the tyre model).

    Returns
    -------
    sums : ndarray, shape (n_d, n_p, n_v, 6)
        Recorded samples, sum of E' (J/m), of its toe part and camber part, contact samples,
        and the sum of the static wear curve over the contact samples (N mm).
    counts : ndarray, shape (n_d, n_p, n_v, 2, 3, bins)
        Histogram counts (all, contact) of travel, camber and toe.
    edges : ndarray, shape (3, bins + 1)
    """
    travel = sim.travel_m * 1e3                      # (n_d, n_p, n_v, n_rec), NaN past the end
    rate = sim.travel_rate_m_s
    fz = sim.channel("tyre_load_n")
    valid = np.isfinite(travel)
    travel0 = np.where(valid, travel, 0.0)
    fz0_arr = np.where(valid, fz, 0.0)
    v = speeds_m_s[None, None, :, None]
    camber, toe, slip, w_at = _along(curves, travel0, np.where(valid, rate, 0.0), v, w_static)
    energy, e_toe, e_cam = _wear_energy(tyre, slip, camber, fz0_arr, mode)
    contact = valid & (fz > 0.0)
    sums = np.stack([valid.sum(axis=-1), energy.sum(axis=-1), e_toe.sum(axis=-1),
                     e_cam.sum(axis=-1), contact.sum(axis=-1),
                     np.where(contact, w_at, 0.0).sum(axis=-1)], axis=-1).astype(np.float64)
    edges = _histogram_edges(sim, curves, bins)
    counts = np.zeros((*travel.shape[:-1], 2, 3, bins))
    flat_counts = counts.reshape(-1, 2, 3, bins)
    fv = valid.reshape(-1, travel.shape[-1])
    fc = contact.reshape(-1, travel.shape[-1])
    for k, values in enumerate((travel0, camber, toe)):
        idx = np.clip(np.searchsorted(edges[k], values, side="right") - 1, 0, bins - 1)
        flat_idx = idx.reshape(-1, idx.shape[-1])
        for lane in range(flat_idx.shape[0]):
            flat_counts[lane, 0, k] = np.bincount(flat_idx[lane][fv[lane]], minlength=bins)
            flat_counts[lane, 1, k] = np.bincount(flat_idx[lane][fc[lane]], minlength=bins)
    return sums, counts, edges


def _evaluate(sim: integ.Simulation, curves: _Curves, tyre, speeds_m_s: FloatArray,  # type: ignore[no-untyped-def]
              distance_km: float, mode: str, bins: int, qc: qcar.QuarterCar
              ) -> tuple[dict[str, FloatArray], dict[str, Histogram]]:
    n = sim.stat("samples")
    fz0 = qc.corner_load_n
    nc = np.maximum(sim.stat("contact_samples"), 1.0)
    mean_c = sim.stat("sum_fz") / nc
    m: dict[str, FloatArray] = {
        "contact_loss_fraction": 1.0 - sim.contact_fraction,
        "dlc_in_contact": np.sqrt(np.maximum(sim.stat("sum_fz2") / nc - mean_c**2, 0.0)) / fz0,
        "mean_load_in_contact_n": mean_c,
        "travel_rms_in_contact_mm": 1e3 * np.sqrt(sim.stat("contact_sum_x2") / nc),
        "past_table_fraction": sim.stat("past_table_samples") / n,
        "tyre_bottoming_fraction": sim.stat("bottomed_samples") / nc,
        "liftoffs_per_km": sim.stat("liftoffs") / distance_km,
        "longest_airborne_m": sim.longest_airborne_m,
        "dlc": sim.tyre_load_std_n / fz0,
        "peak_load_n": sim.stat("max_fz"),
        "mean_tyre_load_n": sim.mean_tyre_load_n,
        "body_acc_rms_m_s2": np.sqrt(sim.stat("sum_acc2") / n),
        "travel_rms_mm": 1e3 * np.sqrt(sim.stat("sum_x2") / n),
        "travel_max_mm": 1e3 * sim.stat("max_x"),
        "travel_min_mm": 1e3 * sim.stat("min_x"),
        "bump_stop_fraction": sim.stat("bump_stop_samples") / n,
        "rebound_stop_fraction": sim.stat("rebound_stop_samples") / n,
        "spring_unseated_fraction": sim.stat("unseated_samples") / n,
        "max_tyre_deflection_mm": 1e3 * sim.stat("max_deflection"),
        "max_frame_penetration_mm": 1e3 * sim.stat("max_frame_penetration"),
        "peak_frame_load_n": sim.stat("max_frame_load"),
    }
    w_static = _static_wear_curve(tyre, curves.camber_deg, curves.toe_deg, mode)  # (n_d, n_t)
    fused = mode != "spin" and np.allclose(np.diff(curves.travel_mm),
                                           curves.travel_mm[1] - curves.travel_mm[0])
    sums, counts, edges = (_wear_sums_fused if fused else _wear_sums_numpy)(
        sim, curves, tyre, speeds_m_s, mode, bins, w_static)
    # each recorded sample stands for the same distance V * record_dt: the wear per km is
    # 1000 m/km times the mean of E' (J/m) over the samples
    n_rec, n_contact = sums[..., 0], sums[..., 4]
    m["wear_per_km_j"] = 1e3 * sums[..., 1] / n_rec
    m["wear_toe_per_km_j"] = 1e3 * sums[..., 2] / n_rec
    m["wear_camber_per_km_j"] = 1e3 * sums[..., 3] / n_rec
    # comprehensive wear, static load, weighted by the in-contact travel distribution
    m["weighted_wear_nmm"] = np.where(n_contact > 0, sums[..., 5] / np.maximum(n_contact, 1),
                                      np.nan)
    span = curves.travel_mm[-1] - curves.travel_mm[0]
    comp = np.trapezoid(w_static, curves.travel_mm, axis=1) / span
    m["comprehensive_wear_nmm"] = np.broadcast_to(comp[:, None, None], n.shape).copy()
    # histograms (shares of the recorded samples)
    total = np.maximum(n_rec[..., None], 1)
    hists = {name: Histogram(edges[k], counts[..., 0, k, :] / total,
                             counts[..., 1, k, :] / total) for k, name in enumerate(HISTOGRAMS)}
    return m, hists


__all__ = ["BODY_DAMPING_WARN", "CONSTANT_SPEED", "DEFAULT_TERRAIN_PRESET", "HISTOGRAMS",
           "METRICS", "UNSEATED_WARN", "Drive", "Histogram", "design_warnings", "drive",
           "terrain_summary", "wheel_width_m"]
