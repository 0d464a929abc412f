"""``hardpoint drive``: drive the corner over generated lunar terrain; bounce, contact loss
and tyre wear per kilometre."""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

from hardpoint.change import change_text
from hardpoint.cli.common import add_corner_args, add_out_arg, add_seed_arg
from hardpoint.cli.executor_args import add_executor_args
from hardpoint.defaults import (
    CAMBER_MODE,
    CAMBER_MODES,
    DRIVE_DISTANCE_KM,
    DRIVE_SPEED_KMH,
    DRIVE_TERRAIN_PRESET,
)
from hardpoint.io.study_file import DRIVE_TERRAIN_PRESETS
from hardpoint.names import PRESETS

if TYPE_CHECKING:
    from hardpoint.drive import terrain
    from hardpoint.pipeline.drive import DriveRun, DriveWearRun
    from hardpoint.pipeline.options import DriveOptions

PROGRESS_MIN_S = 60.0
"""Show a progress bar for drives longer than this much simulated time, s."""

ABBREVIATIONS = ("dlc", "dlc_in_contact")
"""Metrics whose name is an abbreviation: explained under the table."""

SHOWN = ("contact_loss_fraction", "liftoffs_per_km", "longest_airborne_m", "dlc",
         "dlc_in_contact", "peak_load_n", "mean_tyre_load_n", "mean_load_in_contact_n",
         "body_acc_rms_m_s2", "travel_rms_mm", "travel_rms_in_contact_mm", "travel_max_mm",
         "travel_min_mm", "bump_stop_fraction", "rebound_stop_fraction",
         "spring_unseated_fraction", "past_table_fraction", "max_tyre_deflection_mm",
         "tyre_bottoming_fraction", "max_frame_penetration_mm", "peak_frame_load_n",
         "wear_per_km_j", "weighted_wear_nmm",
         "comprehensive_wear_nmm")

_ROCK_POPULATIONS = ("intercrater", "intercrater2", "haworth")
"""Names of :data:`hardpoint.drive.terrain.ROCK_POPULATIONS` (for the help text)."""


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "drive", help="drive the corner over generated terrain: bounce, contact loss, wear/km",
        description="Generate a seeded terrain profile (ISO 8608 class, craters, rocks, seen "
                    "through the wheel's envelope), drive the corner's quarter car over it "
                    "(motion ratio, camber and toe from the kinematics) and report contact "
                    "loss, dynamic load, travel and brush-model wear work per km. Writes "
                    "drive.json, drive.csv and figures.")
    add_corner_args(p)
    p.add_argument("--terrain-preset", metavar="NAME", default=DRIVE_TERRAIN_PRESET,
                   help=f"named terrain: {', '.join(DRIVE_TERRAIN_PRESETS[:3])} (A..H: ISO "
                        f"roughness only; default {DRIVE_TERRAIN_PRESET})")
    p.add_argument("--terrain", metavar="CLASS", default=None,
                   help="ISO 8608 class A..H of the background roughness (default: the "
                        "preset's)")
    p.add_argument("--rocks", metavar="POPULATION", default=None,
                   help=f"rock population {', '.join(_ROCK_POPULATIONS)} (default: the "
                        "preset's)")
    p.add_argument("--speed-kmh", type=float, default=DRIVE_SPEED_KMH, metavar="V",
                   help=f"forward speed, km/h (default {DRIVE_SPEED_KMH:g})")
    p.add_argument("--distance-km", type=float, default=DRIVE_DISTANCE_KM, metavar="D",
                   help=f"distance driven, km (default {DRIVE_DISTANCE_KM:g})")
    add_seed_arg(p, "terrain seed")
    p.add_argument("--compare", metavar="OTHER",
                   help=f"a second corner (file or preset: {', '.join(PRESETS)}) driven over "
                        "the same terrain")
    p.add_argument("--no-craters", action="store_true", help="leave the craters out")
    p.add_argument("--no-rocks", action="store_true", help="leave the rocks out")
    p.add_argument("--tyre-damping", type=float, metavar="C", default=None,
                   help="radial tyre damping, N s/m (default: the corner file's "
                        "tyre.damping_n_s_per_m, else an assumed 500)")
    p.add_argument("--camber-mode", choices=CAMBER_MODES, default=CAMBER_MODE,
                   help=f"camber route of the brush model (default {CAMBER_MODE})")
    fleet = p.add_argument_group(
        "fleet (many terrains)", "drive the corner (and --compare) over one terrain per seed "
        "and write drive_wear.json: wear per km, drive-weighted wear and contact per seed, "
        "their means and the change of --compare; the seeds can run on a Dask cluster")
    fleet.add_argument("--seeds", metavar="LIST", default=None,
                       help="seeds of the fleet, e.g. 1,2,3 or 1-20 (the detailed drive, "
                            "drive.json and the figures, stays on --seed)")
    add_executor_args(fleet)
    add_out_arg(p, "out/drive")
    p.set_defaults(func=run)


def parse_seeds(text: str) -> tuple[int, ...]:
    """``"1,2,5"`` or ``"1-20"`` (or both, ``"1-4,9"``) as whole numbers >= 0, in order.

    >>> parse_seeds("1-3,7")
    (1, 2, 3, 7)
    """
    from hardpoint.errors import InputError

    seeds: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.strip().partition("-")
        try:
            a = int(lo)
            b = int(hi) if hi else a
        except ValueError:
            raise InputError("command line", "--seeds", text,
                             "expected whole numbers and ranges, e.g. 1,2,3 or 1-20") from None
        if a < 0 or b < a or b - a >= 10_000:
            raise InputError("command line", "--seeds", text,
                             "a range is LOW-HIGH with 0 <= LOW <= HIGH, at most 10,000 seeds")
        seeds += range(a, b + 1)
    if len(seeds) != len(set(seeds)):
        raise InputError("command line", "--seeds", text, "a seed is given twice")
    return tuple(seeds)


@contextlib.contextmanager
def _progress(label: str, total_s: float) -> Iterator[Callable[[float], None] | None]:
    """A progress bar on stderr for long drives (none for short ones or without a tty)."""
    if total_s < PROGRESS_MIN_S or not sys.stderr.isatty():
        yield None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                   TextColumn("{task.percentage:>5.1f} %"), TimeRemainingColumn(),
                   transient=True)
    task = bar.add_task(label, total=1.0)
    with bar:
        yield lambda f: bar.update(task, completed=f)


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.common import corner_from_args, other_corner
    from hardpoint.pipeline import DriveOptions, run_drive

    options = DriveOptions(
        terrain_preset=args.terrain_preset,
        terrain_class=None if args.terrain is None else str(args.terrain).upper(),
        rock_population=args.rocks, craters=not args.no_craters, rocks=not args.no_rocks,
        speed_kmh=args.speed_kmh, distance_km=args.distance_km, seed=args.seed,
        tyre_damping_n_s_per_m=args.tyre_damping, camber_mode=args.camber_mode)
    seeds = None if args.seeds is None else parse_seeds(args.seeds)
    if seeds is None and (args.workers is not None or args.scheduler is not None):
        from hardpoint.errors import InputError

        raise InputError("command line", "--workers/--scheduler",
                         args.workers or args.scheduler, "only used with --seeds (a fleet)")
    corner = corner_from_args(args)
    other = other_corner(args.compare) if args.compare else None
    show(run_drive(corner, options, args.out, other, progress=_progress), options)
    if seeds is not None:
        from hardpoint.cli.executor_args import executor_from_args
        from hardpoint.pipeline.drive import run_drive_fleet

        with executor_from_args(args) as executor:
            print(f"fleet: {len(seeds)} seeds, {executor.description}")
            show_wear(run_drive_fleet(corner, options, seeds, args.out, other,
                                      executor=executor))
    return 0


def _population(pop: terrain.RockSpec | terrain.CraterSpec | None) -> str:
    from hardpoint.drive import terrain

    if pop is None:
        return "none"
    if isinstance(pop, terrain.RockSpec):
        return f"'{pop.name}' (N(>D) = {pop.density_coefficient:g} D^{pop.exponent:g} per m^2)"
    return (f"N(>D) = {pop.density_coefficient:g} D^-{pop.exponent:g} per m^2, "
            f"{pop.min_diameter_m:g}..{pop.max_diameter_m:g} m, mean d/D "
            f"{pop.mean_depth_to_diameter:.3g}")


def show(done: DriveRun, options: DriveOptions) -> None:
    """Print the outcome of :func:`hardpoint.pipeline.run_drive`: the terrain and what the
    drive met, the quarter car, the assumptions, each corner's metrics and warnings."""
    spec, report = done.spec, done.report
    t = report.terrain
    print(f"{done.drives[0].corner.name}: {options.distance_km:g} km at "
          f"{options.speed_kmh:g} km/h on terrain '{spec.name}' (seed {options.seed})")
    print(f"  terrain: background ISO class {spec.terrain_class}; craters "
          f"{_population(spec.craters)}; rocks {_population(spec.rocks)}; tread width "
          f"{1e3 * spec.wheel_width_m:g} mm")
    print(f"  met: {t.craters_per_km:.4g} craters/km and {t.rocks_per_km:.4g} rocks/km "
          f"({t.craters_crossed} craters, {t.rocks_crossed} rocks hit), "
          f"{100 * t.feature_path_fraction:.3g} % of the path inside a feature; effective "
          f"ISO class {t.effective_class} (the wheel's envelope fits G(n0) = "
          f"{t.envelope_fit_g0_m3:.3g} m^3; ground {t.ground_fit_class}, background "
          f"{t.background_fit_class})")
    qc = report.settings["quarter_car"]
    print(f"  quarter car: body {qc['body_hz'][0]:.3g} Hz at "
          f"{100 * qc['body_damping_ratio'][0]:.3g} % damping, wheel hop "
          f"{qc['wheel_hop_hz'][0]:.3g} Hz; spring compressed "
          f"{qc['spring_static_compression_mm'][0]:.3g} mm at design, unseats at "
          f"{qc['spring_unseats_at_travel_mm'][0]:.3g} mm travel; tyre bottoms on its "
          f"inner frame at {qc['tyre_bottoming_mm']:.4g} mm")
    print("  assumptions:")
    for line in report.settings["assumptions"][:6]:
        print(f"    - {line}")
    results = [d.results() for d in done.drives]
    width = max(12, *(len(label) for label in done.labels))
    head = f"    {'':<26}" + "".join(f" {label:>{width}}" for label in done.labels)
    if len(results) > 1:
        head += f" {'change':>16}"
    print(head)
    for k in SHOWN:
        row = f"    {k:<26}" + "".join(f" {r[k]:>{width}.6g}" for r in results)
        if len(results) > 1:
            row += f" {change_text(results[0][k], results[-1][k]):>16}"
        print(row)
    if len(results) > 1:
        print(f"    change: {done.labels[-1]} against {done.labels[0]}, "
              "100 (after/before - 1)")
    from hardpoint.drive.simulation import METRICS

    for k in ABBREVIATIONS:  # the names that do not explain themselves
        if k in SHOWN:
            print(f"    {k}: {METRICS[k]}")
    for d, label in zip(done.drives, done.labels, strict=True):
        for w in d.warnings():
            print(f"  warning ({label}): {w}")
    print(f"wrote {done.files[0]}, drive.csv ({done.csv_rows} rows), profile.png, psd.png, "
          "history.png, histograms.png, wear.png")


def show_wear(done: DriveWearRun) -> None:
    """Print the outcome of a study's ``drive`` stage (:func:`hardpoint.pipeline.run_drive_wear`):
    per design the seed means of the wear per km, the drive-weighted and the stroke-mean wear
    work, and their change from the baseline."""
    r = done.report
    s = r.settings
    print(f"  duty-weighted wear: terrain '{s.terrain_preset}', {s.speed_kmh:g} km/h, "
          f"{s.distance_km:g} km x {len(s.seeds)} seeds")
    for d in r.designs:
        parts = []
        for key, unit in (("wear_per_km_j", "J/km"), ("weighted_wear_nmm", "N mm drive-weighted"),
                          ("comprehensive_wear_nmm", "N mm stroke mean")):
            value, change = d.mean[key], d.change_percent[key]
            text = "n/a" if value is None else f"{value:.4g} {unit}"
            if d is not r.designs[0] and change is not None:
                text += f" ({change:+.3g} %)"
            parts.append(text)
        print(f"    {d.label:<9} " + ", ".join(parts))
        for w in d.warnings:
            print(f"    warning ({d.label}): {w}")
    print(f"  wrote {done.files[0]}")
