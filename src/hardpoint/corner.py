"""One suspension corner: hardpoints, wheel, vehicle and tyre data (frozen values).

Frame, units and signs (the one definition, used everywhere in hardpoint)
-----------------------------------------------------------------------
* Vehicle frame as in Adams/Car: **x rearward, y to the right, z up**.
* A corner file describes the **left** corner (y < 0); the right corner is its mirror
  image (y -> -y), see :meth:`Corner.mirrored`.
* Lengths in mm and angles in degrees at every boundary; forces in N, masses in kg,
  stiffness in N/mm or N/m as the field name says, gravity in m/s^2.
* Wheel travel is the vertical displacement of the wheel centre from the design
  position, positive in jounce (wheel up towards the body).
* Camber positive = top of the wheel leans outboard. Toe positive = toe-in. Caster
  positive = top of the steering axis rearward. KPI positive = top of the steering axis
  inboard. The steering axis runs from the lower to the upper ball joint. The angle
  definitions live in :mod:`hardpoint.kinematics.alignment`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.defaults import Side
from hardpoint.names import AXES, POINT_INDEX, POINTS, variable_index
from hardpoint.values import by_value


@dataclass(frozen=True)
class Wheel:
    """Wheel geometry and the static alignment that fixes the spin axis in the knuckle.

    Attributes
    ----------
    unloaded_radius_mm : float
        Free radius of the wheel, mm.
    loaded_radius_mm : float
        Wheel-centre height above the ground under the static load, mm. The ground and
        the contact point used by scrub, trail and roll centre sit this far below the
        wheel centre.
    static_camber_deg, static_toe_deg : float
        Camber and toe at the design position, deg (camber + = top outboard, toe + = in).
    """

    unloaded_radius_mm: float = 300.0
    loaded_radius_mm: float = 300.0
    static_camber_deg: float = 0.0
    static_toe_deg: float = 0.0


@dataclass(frozen=True)
class Vehicle:
    """Vehicle data of one corner's axle, SI units as named.

    Attributes
    ----------
    gravity_m_s2 : float
        Gravitational acceleration, m/s^2 (1.62 on the Moon).
    curb_mass_kg : float
        Whole-vehicle mass carried by ``wheel_count`` wheels, kg.
    wheel_count : int
        Number of wheels sharing ``curb_mass_kg``.
    track_mm : float
        Track width, mm.
    spring_stiffness_n_per_mm, damper_n_s_per_m : float
        Suspension spring rate along the spring axis, N/mm; damper coefficient, N s/m.
    motor_mass_kg : float
        In-wheel motor mass, kg (part of the unsprung mass).
    unsprung_mass_kg : float
        Unsprung mass of the corner (motor, wheel, knuckle, share of the arms), kg.
    wheelbase_mm, cg_height_mm : float or None
        Wheelbase and centre-of-gravity height above the ground, mm (steering and
        anti-geometry analyses; ``None`` = not given).
    brake_front_share, drive_front_share : float or None
        Front axle's share (0..1) of the total braking and of the total drive force, -.
    spring_free_length_mm : float or None
        Free (unloaded) length of the spring, mm (static ride-height check).
    rack_travel_per_rev_mm : float or None
        Rack travel per steering-wheel revolution, mm (steering ratio).
    assumed : tuple of str
        Names of the values above that are assumptions rather than data of the vehicle (the
        reports mark them), e.g. ``("wheelbase_mm", "cg_height_mm")``.
    """

    gravity_m_s2: float = 9.80665
    curb_mass_kg: float = 1000.0
    wheel_count: int = 4
    track_mm: float = 1500.0
    spring_stiffness_n_per_mm: float = 30.0
    damper_n_s_per_m: float = 2000.0
    motor_mass_kg: float = 0.0
    unsprung_mass_kg: float = 40.0
    wheelbase_mm: float | None = None
    cg_height_mm: float | None = None
    brake_front_share: float | None = None
    drive_front_share: float | None = None
    spring_free_length_mm: float | None = None
    rack_travel_per_rev_mm: float | None = None
    assumed: tuple[str, ...] = ()

    @property
    def corner_load_n(self) -> float:
        """Static vertical wheel load Fz = m g / n, N."""
        return self.curb_mass_kg * self.gravity_m_s2 / self.wheel_count

    @property
    def sprung_mass_kg(self) -> float:
        """Sprung mass carried by this corner's spring, kg."""
        return self.curb_mass_kg / self.wheel_count - self.unsprung_mass_kg

    def assumptions(self, keys: tuple[str, ...] | None = None) -> tuple[str, ...]:
        """``"key = value"`` of each assumed value (of ``keys`` only, when given).

        >>> Vehicle(wheelbase_mm=2200.0, assumed=("wheelbase_mm",)).assumptions()
        ('wheelbase_mm = 2200',)
        """
        return tuple(f"{k} = {getattr(self, k):g}" for k in self.assumed
                     if keys is None or k in keys)


@dataclass(frozen=True)
class Tyre:
    """Tyre (or mesh wheel) data for the brush model; see ``docs/method.md``.

    At most one of ``tread_stiffness_n_per_m2``, ``cornering_stiffness_n_per_rad`` and
    ``lateral_stiffness_n_per_m`` is given; with none, the isotropic-mesh assumption
    ``k_y = k_r`` applies. ``None`` means "use the default".

    Attributes
    ----------
    radial_stiffness_n_per_m : float
        Radial (vertical) stiffness of the wheel, N/m.
    friction_coefficient : float
        Tyre-ground friction coefficient, -.
    contact_half_length_mm : float or None
        Measured contact half-length a, mm; default: the chord of the deflected wheel.
    tread_stiffness_n_per_m2 : float or None
        Brush tread stiffness c_py, N/m^2.
    cornering_stiffness_n_per_rad : float or None
        Cornering stiffness C_F_alpha, N/rad; gives c_py = C_F_alpha / (2 a^2).
    lateral_stiffness_n_per_m : float or None
        Lateral wheel stiffness k_y, N/m; gives c_py = k_y / (2 a).
    camber_slip_ratio : float or None
        k_gamma, the slip angle equivalent to one unit of camber; default a / (3 R).
    damping_n_s_per_m : float or None
        Radial tyre damping, N s/m (drive simulation); None: the drive's documented default
        (:data:`hardpoint.drive.quarter_car.DEFAULT_TYRE_DAMPING_N_S_PER_M`), stated in its
        output as an assumption.
    max_deflection_mm : float or None
        Radial deflection at which the wheel bottoms on its inner frame, mm; None: the
        unloaded radius minus ``inner_frame_radius_mm`` (give at most one of the two).
    inner_frame_radius_mm : float or None
        Radius of a rigid inner frame (bump ring) inside a mesh wheel, mm; None with no
        ``max_deflection_mm``: the drive's default, twice the static deflection.
    width_mm : float or None
        Tread width, mm; None: the drive's default (250 mm).
    hub_elastic_modulus_mpa, hub_poisson_ratio, hub_density_kg_m3 : float
        Wheel hub material (recorded with the corner; not used by the brush model).
    """

    radial_stiffness_n_per_m: float = 200_000.0
    friction_coefficient: float = 1.0
    contact_half_length_mm: float | None = None
    tread_stiffness_n_per_m2: float | None = None
    cornering_stiffness_n_per_rad: float | None = None
    lateral_stiffness_n_per_m: float | None = None
    camber_slip_ratio: float | None = None
    damping_n_s_per_m: float | None = None
    max_deflection_mm: float | None = None
    inner_frame_radius_mm: float | None = None
    width_mm: float | None = None
    hub_elastic_modulus_mpa: float | None = None
    hub_poisson_ratio: float | None = None
    hub_density_kg_m3: float | None = None


@dataclass(frozen=True)
class Materials:
    """Thermal data of a corner (the ``[materials]`` table): linear expansion coefficients of
    its three parts and the temperatures it is judged at. ``None`` = the stated default of
    :data:`MATERIAL_DEFAULTS` (an assumption, said so in every output).

    Attributes
    ----------
    chassis_expansion_per_k : float or None
        Linear expansion coefficient of the chassis that carries the inner pickups
        (``uca_front``, ``uca_rear``, ``lca_front``, ``lca_rear``, ``tierod_inner``,
        ``top_mount``), 1/K. Default 23e-6 (aluminium alloy, assumed).
    arms_expansion_per_k : float or None
        Of the control arms and the tie rod (their link lengths), 1/K. Default 8.6e-6
        (Ti-6Al-4V: the source study's arms are titanium).
    knuckle_expansion_per_k : float or None
        Of the knuckle (ball joints, tie-rod end and wheel centre as one body), 1/K.
        Default 23e-6 (aluminium alloy, assumed).
    reference_temperature_c : float or None
        Temperature at which the corner is assembled and aligned (its drawn hardpoints
        hold there), degC. Default +20.
    cold_temperature_c, hot_temperature_c : float or None
        The two extremes it is judged at, degC. Defaults -170 and +120 (the lunar surface
        range).
    """

    chassis_expansion_per_k: float | None = None
    arms_expansion_per_k: float | None = None
    knuckle_expansion_per_k: float | None = None
    reference_temperature_c: float | None = None
    cold_temperature_c: float | None = None
    hot_temperature_c: float | None = None

    def value(self, key: str) -> float:
        """The value of field ``key``: the given one or its default."""
        given = getattr(self, key)
        return float(MATERIAL_DEFAULTS[key][0] if given is None else given)

    @property
    def assumptions(self) -> tuple[str, ...]:
        """One line per defaulted field: its value and why, e.g.
        ``"chassis_expansion_per_k = 2.3e-05 1/K (aluminium alloy chassis, assumed)"``."""
        return tuple(f"{k} = {v:g} {'1/K' if k.endswith('_per_k') else 'degC'} ({why})"
                     for k, (v, why) in MATERIAL_DEFAULTS.items() if getattr(self, k) is None)


MATERIAL_DEFAULTS: dict[str, tuple[float, str]] = {
    "chassis_expansion_per_k": (23e-6, "aluminium alloy chassis, assumed"),
    "arms_expansion_per_k": (8.6e-6, "Ti-6Al-4V arms and tie rod, as the source study's "
                                     "titanium arms"),
    "knuckle_expansion_per_k": (23e-6, "aluminium alloy knuckle, assumed"),
    "reference_temperature_c": (20.0, "assembled and aligned at room temperature, assumed"),
    "cold_temperature_c": (-170.0, "lunar surface night, about -170 degC"),
    "hot_temperature_c": (120.0, "lunar surface day, about +120 degC"),
}
"""Default of each :class:`Materials` field and the reason stated with it."""


TOLERANCE_DISTRIBUTIONS: tuple[str, ...] = ("uniform", "normal", "truncnorm")
"""Distributions of a hardpoint coordinate about its nominal value (see :class:`Tolerances`)."""


@dataclass(frozen=True, eq=False)
class Tolerances:
    """Manufacturing tolerances of the eleven hardpoints, one per coordinate.

    Each coordinate ``points[i, j]`` of a built corner is its nominal value plus an offset
    drawn independently from ``distribution[i][j]``:

    * ``"uniform"``: uniform on [-scale, +scale] (``scale_mm`` is the half-width, mm);
    * ``"normal"``: normal with standard deviation ``scale_mm``, mm;
    * ``"truncnorm"``: that normal truncated to [-limit, +limit] (``limit_mm``, mm).

    A scale of 0 holds the coordinate at its nominal value.

    Attributes
    ----------
    distribution : tuple of 11 tuples of 3 str
        Rows in the order of :data:`hardpoint.names.POINTS`, columns x, y, z.
    scale_mm : ndarray, shape (11, 3)
        Half-width (uniform) or standard deviation (normal, truncnorm), mm, >= 0.
    limit_mm : ndarray, shape (11, 3)
        Truncation half-width of ``"truncnorm"`` entries, mm (inf for the others).
    """

    distribution: tuple[tuple[str, ...], ...]
    scale_mm: FloatArray
    limit_mm: FloatArray

    def __post_init__(self) -> None:
        dist = tuple(tuple(row) for row in self.distribution)
        scale, limit = _readonly(self.scale_mm), _readonly(self.limit_mm)
        shape = (len(POINTS), 3)
        if len(dist) != shape[0] or any(len(r) != 3 for r in dist) or scale.shape != shape \
                or limit.shape != shape:
            raise ValueError(f"tolerances must have shape {shape}")
        if any(d not in TOLERANCE_DISTRIBUTIONS for r in dist for d in r):
            raise ValueError(f"distributions must be one of {TOLERANCE_DISTRIBUTIONS}")
        if not (np.all(np.isfinite(scale)) and np.all(scale >= 0.0)):
            raise ValueError("tolerance scales must be finite and >= 0 mm")
        if np.any(~(limit > 0.0)):
            raise ValueError("truncation limits must be > 0 mm")
        object.__setattr__(self, "distribution", dist)
        object.__setattr__(self, "scale_mm", scale)
        object.__setattr__(self, "limit_mm", limit)

    @classmethod
    def uniform(cls, half_width_mm: float) -> Tolerances:
        """Every coordinate uniform within +/- ``half_width_mm``."""
        shape = (len(POINTS), 3)
        return cls(tuple(("uniform",) * 3 for _ in POINTS), np.full(shape, half_width_mm),
                   np.full(shape, np.inf))

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Names ``"<point>.<axis>"`` of the coordinates with a tolerance > 0, row-major."""
        return tuple(f"{p}.{a}" for i, p in enumerate(POINTS) for j, a in enumerate(AXES)
                     if self.scale_mm[i, j] > 0.0)

    def describe(self, variable: str) -> str:
        """One coordinate's tolerance in words, e.g. ``"uniform ±0.5 mm"``."""
        row, col = variable_index(variable)
        kind, scale = self.distribution[row][col], float(self.scale_mm[row, col])
        if kind == "uniform":
            return f"uniform ±{scale:g} mm"
        if kind == "normal":
            return f"normal sigma {scale:g} mm"
        return f"normal sigma {scale:g} mm truncated at ±{float(self.limit_mm[row, col]):g} mm"


def _readonly(array: npt.ArrayLike) -> FloatArray:
    out = np.array(array, dtype=np.float64)
    out.setflags(write=False)
    return out


@by_value
@dataclass(frozen=True)
class Corner:
    """A double-wishbone corner (left side) with its wheel, vehicle and tyre data.

    Attributes
    ----------
    points : ndarray, shape (11, 3)
        Hardpoints in mm, rows in the order of :data:`hardpoint.names.POINTS`, read-only.
    wheel, vehicle, tyre : Wheel, Vehicle, Tyre
    name : str
        A label for tables and reports.
    side : {"left", "right"}
        ``"left"`` for every file; ``"right"`` only for :meth:`mirrored` corners.
    tolerances : Tolerances or None
        Manufacturing tolerances of the hardpoints (the ``[tolerances]`` table), if given.
    baseline_points : ndarray, shape (11, 3), or None
        Hardpoints of the baseline this design was optimised from (the ``[baseline]``
        table), mm: Km and the scrub guard of the design are measured against it.
    baseline_name : str or None
        That baseline's name.
    materials : Materials or None
        Expansion coefficients and temperatures (the ``[materials]`` table); None = every
        default of :data:`MATERIAL_DEFAULTS` (assumptions).
    """

    points: FloatArray
    wheel: Wheel = field(default_factory=Wheel)
    vehicle: Vehicle = field(default_factory=Vehicle)
    tyre: Tyre = field(default_factory=Tyre)
    name: str = "corner"
    side: Side = "left"
    tolerances: Tolerances | None = None
    baseline_points: FloatArray | None = None
    baseline_name: str | None = None
    materials: Materials | None = None

    def __post_init__(self) -> None:
        pts = _readonly(self.points)
        if pts.shape != (len(POINTS), 3):
            raise ValueError(f"points must have shape ({len(POINTS)}, 3), got {pts.shape}")
        object.__setattr__(self, "points", pts)
        if self.baseline_points is not None:
            base = _readonly(self.baseline_points)
            if base.shape != (len(POINTS), 3):
                raise ValueError(f"baseline_points must have shape ({len(POINTS)}, 3), "
                                 f"got {base.shape}")
            object.__setattr__(self, "baseline_points", base)

    def with_baseline(self, baseline: Corner) -> Corner:
        """Return a copy that records ``baseline`` (its points and name) as the design it
        was optimised from."""
        return dataclasses.replace(self, baseline_points=np.array(baseline.points),
                                   baseline_name=baseline.name)

    def reference(self) -> Corner:
        """The baseline this design was optimised from (the design's wheel, vehicle, tyre
        and tolerances with the recorded baseline points), or the design itself when none
        is recorded. Km and the scrub guard are measured against it."""
        if self.baseline_points is None:
            return self
        return dataclasses.replace(self, points=np.array(self.baseline_points),
                                   name=self.baseline_name or f"{self.name}-baseline",
                                   baseline_points=None, baseline_name=None)

    def point(self, name: str) -> FloatArray:
        """Return the coordinates (3,) in mm of the hardpoint ``name``."""
        return np.asarray(self.points[POINT_INDEX[name]], dtype=np.float64)

    def coordinate(self, variable: str) -> float:
        """Return one coordinate ``"<point>.<axis>"`` in mm."""
        row, col = variable_index(variable)
        return float(self.points[row, col])

    def point_dict(self) -> dict[str, tuple[float, float, float]]:
        """Return the hardpoints as ``{name: (x, y, z)}`` in mm."""
        return {
            n: (float(p[0]), float(p[1]), float(p[2]))
            for n, p in zip(POINTS, self.points, strict=True)
        }

    def with_points(self, points: npt.ArrayLike, name: str | None = None) -> Corner:
        """Return a copy with other hardpoints (shape (11, 3), mm)."""
        return dataclasses.replace(self, points=np.asarray(points, dtype=np.float64),
                                   name=self.name if name is None else name)

    def moved(self, changes_mm: Mapping[str, float], name: str | None = None) -> Corner:
        """Return a copy with coordinates set to new values.

        Parameters
        ----------
        changes_mm : mapping of str to float
            New absolute coordinates, ``{"lca_outer.z": 128.8, ...}``, mm.
        """
        pts = np.array(self.points)
        for variable, value in changes_mm.items():
            row, col = variable_index(variable)
            pts[row, col] = value
        return self.with_points(pts, name)

    def mirrored(self) -> Corner:
        """Return the mirror image in the x-z plane (y -> -y): the right-hand corner."""
        pts = np.array(self.points)
        pts[:, 1] *= -1.0
        side: Side = "right" if self.side == "left" else "left"
        base = None
        if self.baseline_points is not None:
            base = np.array(self.baseline_points)
            base[:, 1] *= -1.0
        return dataclasses.replace(self, points=pts, side=side, baseline_points=base)

    @property
    def side_sign(self) -> float:
        """+1 for a left corner (outboard is -y), -1 for a right corner."""
        return 1.0 if self.side == "left" else -1.0


__all__ = ["AXES", "MATERIAL_DEFAULTS", "POINTS", "TOLERANCE_DISTRIBUTIONS", "Corner", "Materials",
           "Tolerances", "Tyre", "Vehicle", "Wheel"]
