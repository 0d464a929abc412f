"""Stage ``drive``: the corner's quarter car over generated terrain -> ``drive.json``
(:class:`~hardpoint.drive.report.DriveReport`), ``drive.csv`` and figures; and a study's
``drive`` stage, the duty-weighted wear of the baseline and the chosen design ->
``drive_wear.json`` (:class:`~hardpoint.drive.wear_report.DriveWearReport`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from hardpoint.corner import Corner
from hardpoint.drive import terrain
from hardpoint.drive.duty import DriveWear, drive_wear
from hardpoint.drive.report import DriveReport
from hardpoint.drive.simulation import Drive, drive, wheel_width_m
from hardpoint.drive.wear_report import DriveWearReport
from hardpoint.errors import InputError
from hardpoint.executor import Executor
from hardpoint.io.files import write_csv
from hardpoint.io.study_file import DriveSettings
from hardpoint.kinematics.sweep import sweep
from hardpoint.pipeline.options import DriveOptions, DriveWearOptions
from hardpoint.plotting import save
from hardpoint.plotting.drive import (
    histograms_figure,
    history_figure,
    profile_figure,
    psd_figure,
    wear_curve_figure,
)

CSV_SPACING_M = 0.1
"""Distance between the rows of drive.csv, m (the recorded history is decimated to it)."""

DRIVE_FILES = ("drive.json", "drive.csv", "profile.png", "psd.png", "history.png",
               "histograms.png", "wear.png")

Progress = Callable[[str, float], AbstractContextManager[Callable[[float], None] | None]]
"""``progress(label, simulated_s)``: a context manager giving a callback of the completed
fraction (or None) for the duration of one drive."""


@dataclass(frozen=True, eq=False)
class DriveRun:
    """Outcome of :func:`run_drive`.

    Attributes
    ----------
    report : DriveReport
        Written as ``drive.json``.
    drives : tuple of Drive
        The corner's drive, and the other corner's.
    labels : tuple of str
        Their legend labels.
    spec : TerrainSpec
    csv_rows : int
        Rows of ``drive.csv``.
    files : tuple of Path
    """

    report: DriveReport
    drives: tuple[Drive, ...]
    labels: tuple[str, ...]
    spec: terrain.TerrainSpec
    csv_rows: int
    files: tuple[Path, ...]


def terrain_spec(options: DriveOptions, corner: Corner) -> terrain.TerrainSpec:
    """The terrain of the options: the named preset (for the corner's tread width), its
    background class and rock population overridden when the options give them, with or
    without craters and rocks; named ``"<preset> (modified)"`` when anything changed."""
    base = terrain.preset(options.terrain_preset, wheel_width_m=wheel_width_m(corner))
    rocks = base.rocks
    if options.rock_population is not None:
        rocks = terrain.ROCK_POPULATIONS[options.rock_population]
    spec = dataclasses.replace(
        base, terrain_class=options.terrain_class or base.terrain_class,
        craters=base.craters if options.craters else None,
        rocks=rocks if options.rocks else None)
    if spec != base:
        spec = dataclasses.replace(spec, name=f"{base.name} (modified)")
    return spec


def _csv(d: Drive, path: Path) -> int:
    h = d.history()
    v = float(d.simulation.speeds_m_s[0])
    stride = max(1, round(CSV_SPACING_M / (v * d.simulation.record_dt_s)))
    frame = pd.DataFrame({k: h[k][::stride] for k in (
        "time_s", "distance_m", "road_mm", "body_mm", "wheel_mm", "travel_mm", "tyre_load_n",
        "body_acc_m_s2", "camber_deg", "toe_deg", "slip_deg", "wear_per_m_j")})
    write_csv(path, frame, float_format="%.8g")
    return len(frame)


def _drive_one(corner: Corner, spec: terrain.TerrainSpec, options: DriveOptions,
               progress: Progress | None) -> Drive:
    overrides: dict[str, float | bool | None] = {}
    if options.tyre_damping_n_s_per_m is not None:
        overrides["tyre_damping_n_s_per_m"] = options.tyre_damping_n_s_per_m
    total_s = options.distance_km * 3600.0 / options.speed_kmh
    bar = nullcontext(None) if progress is None else progress(f"driving {corner.name}", total_s)
    with bar as callback:
        return drive(corner, sweep(corner), terrain_spec=spec, speeds_kmh=options.speed_kmh,
                     distance_km=options.distance_km, seeds=options.seed,
                     camber_mode=options.camber_mode, quarter_car=overrides,
                     progress=callback)


def run_drive(corner: Corner, options: DriveOptions, out: str | Path,
              other: Corner | None = None, *, progress: Progress | None = None) -> DriveRun:
    """Drive ``corner`` (and ``other`` over the same terrain) and write
    :data:`DRIVE_FILES` into ``out``."""
    folder = Path(out)
    spec = terrain_spec(options, corner)
    drives = [_drive_one(corner, spec, options, progress)]
    labels = [corner.name]
    if other is not None:
        drives.append(_drive_one(other, spec, options, progress))
        labels.append(other.name if other.name != corner.name else f"{other.name} (compare)")
    report = DriveReport.of(drives[0], drives[1] if other is not None else None,
                            terrain_preset=options.terrain_preset)
    folder.mkdir(parents=True, exist_ok=True)
    report.save(folder / "drive.json")
    rows = _csv(drives[0], folder / "drive.csv")
    profile = drives[0].profiles[0]
    save(profile_figure(profile, window_m=min(50.0, profile.length_m)), folder / "profile.png")
    save(psd_figure(profile), folder / "psd.png")
    save(history_figure(drives, labels), folder / "history.png")
    save(histograms_figure(drives, labels), folder / "histograms.png")
    save(wear_curve_figure(drives, labels), folder / "wear.png")
    return DriveRun(report, tuple(drives), tuple(labels), spec, rows,
                    tuple(folder / n for n in DRIVE_FILES))


DRIVE_WEAR_FILE = "drive_wear.json"
"""The file of a study's ``drive`` stage and of a fleet of ``hardpoint drive --seeds``."""



@dataclass(frozen=True, eq=False)
class DriveWearRun:
    """Outcome of :func:`run_drive_wear`.

    Attributes
    ----------
    report : DriveWearReport
        Written as ``drive_wear.json``.
    wear : DriveWear
        The drive result behind it (both designs, every seed).
    files : tuple of Path
    """

    report: DriveWearReport
    wear: DriveWear
    files: tuple[Path, ...]


def run_drive_wear(corner: Corner, chosen: Corner, options: DriveWearOptions,
                   out: str | Path, *, executor: Executor | None = None) -> DriveWearRun:
    """A study's ``drive`` stage: drive the baseline ``corner`` and the ``chosen`` design
    over the same terrain (:func:`hardpoint.drive.duty.drive_wear`, labels ``"baseline"``
    and ``"chosen"``; its seeds in chunks on ``executor`` when given) and write
    :data:`DRIVE_WEAR_FILE` into ``out``."""
    folder = Path(out)
    wear = drive_wear(corner, [corner, chosen], options.drive, labels=("baseline", "chosen"),
                      travel_mm=options.travel.samples_mm(), camber_mode=options.camber_mode,
                      executor=executor)
    report = DriveWearReport.of(wear)
    folder.mkdir(parents=True, exist_ok=True)
    path = report.save(folder / DRIVE_WEAR_FILE)
    return DriveWearRun(report, wear, (path,))


def run_drive_fleet(corner: Corner, options: DriveOptions, seeds: Sequence[int],
                    out: str | Path, other: Corner | None = None, *,
                    executor: Executor | None = None) -> DriveWearRun:
    """``hardpoint drive --seeds``: drive ``corner`` (and ``other``) over the terrain of
    every seed (the options' terrain, speed, distance and tyre), the seeds in chunks on
    ``executor`` when given (the same numbers as here), and write :data:`DRIVE_WEAR_FILE`
    (per design and seed the wear and contact metrics, their means and the change of
    ``other`` from ``corner``) into ``out``."""
    if not seeds:
        raise InputError("drive", "seeds", list(seeds), "give at least one seed")
    folder = Path(out)
    spec = terrain_spec(options, corner)
    designs, labels = [corner], [corner.name]
    if other is not None:
        designs.append(other)
        labels.append(other.name if other.name != corner.name else f"{other.name} (compare)")
    overrides: dict[str, float | bool | None] = {}
    if options.tyre_damping_n_s_per_m is not None:
        overrides["tyre_damping_n_s_per_m"] = options.tyre_damping_n_s_per_m
    settings = DriveSettings(terrain_preset=spec.name, speed_kmh=options.speed_kmh,
                             distance_km=options.distance_km,
                             seeds=tuple(int(k) for k in seeds))
    wear = drive_wear(corner, designs, settings, labels=labels,
                      camber_mode=options.camber_mode, executor=executor,
                      terrain_spec=spec, quarter_car=overrides)
    report = DriveWearReport.of(wear)
    folder.mkdir(parents=True, exist_ok=True)
    path = report.save(folder / DRIVE_WEAR_FILE)
    return DriveWearRun(report, wear, (path,))
