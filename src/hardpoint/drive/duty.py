"""Duty-weighted wear: designs of one corner driven over the same generated terrain.

Beside the paper's stroke-mean wear work (the comprehensive wear work: the brush-model
wear per contact passage at the static load, averaged uniformly over the kinematic
stroke), a drive gives two duty-weighted measures for each design (see docs/drive.md):

``wear_per_km_j``
    The brush wear work per km driven, at the instantaneous load, toe plus scrub slip and
    camber along the drive, J/km (zero while the wheel is in the air).
``weighted_wear_nmm``
    The same comprehensive wear curve (static load, N mm per passage) weighted by the
    drive's in-contact travel distribution instead of uniformly over the stroke.

Every design is driven over the same profiles (one per seed), so their difference is not
terrain noise; :class:`DriveWear` gives each design's mean over the seeds and the change
of every design from the first (the baseline) in percent.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import CamberMode
from hardpoint.drive import quarter_car as qcar
from hardpoint.drive import terrain
from hardpoint.drive.simulation import Drive, design_warnings, drive, wheel_width_m
from hardpoint.errors import InputError
from hardpoint.executor import Executor, run_chunked
from hardpoint.io.study_file import DriveSettings
from hardpoint.kinematics.sweep import sweep_batch

WEAR_METRICS = ("wear_per_km_j", "weighted_wear_nmm", "comprehensive_wear_nmm",
                "contact_loss_fraction", "mean_tyre_load_n")
"""The metrics of :class:`DriveWear` (units as in :data:`hardpoint.drive.simulation.METRICS`)."""


@dataclass(frozen=True, eq=False)
class DriveWear:
    """Duty-weighted wear of several designs over the same terrain (:func:`drive_wear`).

    Attributes
    ----------
    labels : tuple of str
        One per design; the first is the baseline of :meth:`change_percent`.
    settings : DriveSettings
    per_seed : dict of str to ndarray, shape (n_designs, n_seeds)
        Every metric of :data:`WEAR_METRICS` for every design and seed (NaN for a design
        whose sweep failed).
    warnings : tuple of tuple of str
        The drive's warnings per design.
    assumptions : tuple of str
        The drive's assumptions (tyre damping, bottoming, constant speed, ...).
    drive : Drive or None
        The full drive result (time histories, histograms) when the drive ran in one
        batch here; None for a fleet on an executor (its seeds ran in chunks elsewhere).
    """

    labels: tuple[str, ...]
    settings: DriveSettings
    per_seed: dict[str, FloatArray]
    warnings: tuple[tuple[str, ...], ...]
    assumptions: tuple[str, ...]
    drive: Drive | None = None

    def mean(self, name: str) -> FloatArray:
        """Mean of metric ``name`` over the seeds, shape (n_designs,)."""
        return np.asarray(np.mean(self.per_seed[name], axis=1), dtype=np.float64)

    def change_percent(self, name: str) -> FloatArray:
        """Change of each design's seed mean from the first design's, %, shape (n_designs,)."""
        m = self.mean(name)
        return np.asarray(100.0 * (m - m[0]) / m[0], dtype=np.float64)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary: settings, per design the seed means, the per-seed values and
        the change from the baseline, the warnings and the assumptions."""
        s = self.settings
        designs = []
        for i, label in enumerate(self.labels):
            designs.append({
                "label": label,
                **{name: _finite(self.mean(name)[i]) for name in WEAR_METRICS},
                "per_seed": {name: [_finite(v) for v in self.per_seed[name][i]]
                             for name in WEAR_METRICS},
                "change_percent": {name: _finite(self.change_percent(name)[i])
                                   for name in WEAR_METRICS},
                "warnings": list(self.warnings[i]),
            })
        return {
            "settings": {"terrain_preset": s.terrain_preset, "speed_kmh": s.speed_kmh,
                         "distance_km": s.distance_km, "seeds": list(s.seeds)},
            "definitions": {
                "comprehensive_wear_nmm": "stroke mean: brush wear work per contact passage "
                                          "at the static load, averaged uniformly over the "
                                          "kinematic stroke, N mm",
                "weighted_wear_nmm": "drive-weighted: the same wear curve weighted by the "
                                     "drive's in-contact travel distribution, N mm",
                "wear_per_km_j": "wear work per km driven at the instantaneous load, toe + "
                                 "scrub slip and camber along the drive, J/km",
            },
            "designs": designs,
            "assumptions": list(self.assumptions),
        }


def _finite(x: float) -> float | None:
    v = float(x)
    return v if np.isfinite(v) else None


def drive_wear(corner: Corner, designs: Sequence[Corner], settings: DriveSettings | None = None,
               *, labels: Sequence[str] | None = None, travel_mm: npt.ArrayLike | None = None,
               camber_mode: CamberMode = "parts", executor: Executor | None = None,
               terrain_spec: terrain.TerrainSpec | None = None,
               quarter_car: dict[str, float | bool | None] | None = None) -> DriveWear:
    """Drive ``designs`` (e.g. the baseline and the chosen corner) over the same terrain.

    Parameters
    ----------
    corner : Corner
        Wheel, vehicle and tyre data shared by the designs (the study's corner).
    designs : sequence of Corner
        The designs (their hardpoints are used; the first is the baseline).
    settings : DriveSettings, optional
        Terrain preset, speed, distance and seeds (default: the study file's defaults).
    labels : sequence of str, optional
        Names of the designs (default: their ``name``).
    travel_mm : array_like, optional
        Travel samples of the kinematic sweep, mm (default: the sweep's default stroke).
    camber_mode : str
        Camber route of the brush model.
    executor : Executor, optional
        Run the seeds in chunks there (a fleet; the same numbers as one batch here, but no
        :attr:`DriveWear.drive`); default: one batch here.
    terrain_spec : TerrainSpec, optional
        Instead of the preset of ``settings`` (e.g. with its craters left out).
    quarter_car : dict, optional
        Overrides of the quarter car's fields (see :func:`hardpoint.drive.simulation.drive`).

    Returns
    -------
    DriveWear
    """
    s = settings or DriveSettings()
    if not designs:
        raise InputError("drive", "designs", [], "need at least one design")
    names = tuple(labels) if labels is not None else tuple(d.name for d in designs)
    if len(names) != len(designs):
        raise InputError("drive", "labels", list(names), f"need one per design ({len(designs)})")
    points = np.stack([d.points for d in designs])
    spec = terrain_spec or terrain.preset(s.terrain_preset, wheel_width_m=wheel_width_m(corner))
    travel = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
    fleet = _SeedDrives(corner, points, travel, spec, s.speed_kmh, s.distance_km, camber_mode,
                        dict(quarter_car or {}))
    if executor is None:
        result = fleet.drive(s.seeds)
        parts = [_FleetPart.of(result)]
    else:
        # one chunk per seed or a few: every lane (design, seed) is integrated on its own,
        # so the numbers do not depend on how the seeds are grouped
        result = None
        parts, _ = run_chunked(fleet, np.asarray(s.seeds, dtype=np.int64), executor,
                               probe=1, min_chunk=1)
    metrics = {k: np.concatenate([p.metrics[k] for p in parts], axis=1)
               for k in parts[0].metrics}
    first = parts[0]
    warns = tuple(tuple(design_warnings(
        {k: v[i] for k, v in metrics.items()}, ok=bool(first.ok[i]),
        body_damping_ratio=float(first.body_damping_ratio[i]), swept_mm=first.swept_mm,
        tyre_bottoming_mm=first.tyre_bottoming_mm)) for i in range(len(designs)))
    per_seed = {name: np.array(metrics[name][:, :, 0]) for name in WEAR_METRICS}
    return DriveWear(labels=names, settings=s, per_seed=per_seed, warnings=warns,
                     assumptions=first.assumptions, drive=result)


@dataclass(frozen=True, eq=False)
class _FleetPart:
    """What a chunk of seeds sends back: every metric (n_designs, n_seeds_of_chunk,
    n_speeds) and what the warnings and assumptions need."""

    metrics: dict[str, FloatArray]
    ok: npt.NDArray[np.bool_]
    body_damping_ratio: FloatArray
    swept_mm: tuple[float, float]
    tyre_bottoming_mm: float | None
    assumptions: tuple[str, ...]

    @classmethod
    def of(cls, d: Drive) -> _FleetPart:
        zeta = np.full(d.ok.size, np.nan)
        zeta[d.ok] = qcar.damping_ratios(d.quarter_car).body
        travel = d.sweep.travel_mm
        return cls({k: np.asarray(v) for k, v in d.metrics.items()}, np.asarray(d.ok), zeta,
                   (float(travel[0]), float(travel[-1])),
                   d.quarter_car.tyre_bottoming_mm,
                   tuple(str(a) for a in d.settings()["assumptions"]))  # type: ignore[attr-defined]


@dataclass(frozen=True, eq=False)
class _SeedDrives:
    """The designs driven over the terrain of a chunk of seeds (picklable, for any
    executor)."""

    corner: Corner
    points: FloatArray
    travel_mm: FloatArray | None
    spec: terrain.TerrainSpec
    speed_kmh: float
    distance_km: float
    camber_mode: CamberMode
    quarter_car: dict[str, float | bool | None]

    def drive(self, seeds: Sequence[int]) -> Drive:
        sw = sweep_batch(self.corner, self.points, self.travel_mm)
        return drive(self.corner, sw, terrain_spec=self.spec, speeds_kmh=self.speed_kmh,
                     distance_km=self.distance_km, seeds=tuple(int(k) for k in seeds),
                     camber_mode=self.camber_mode, quarter_car=self.quarter_car)

    def __call__(self, seeds: npt.NDArray[np.int64]) -> _FleetPart:
        return _FleetPart.of(self.drive(seeds.tolist()))


__all__ = ["WEAR_METRICS", "DriveWear", "drive_wear"]
