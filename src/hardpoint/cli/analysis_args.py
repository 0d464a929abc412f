"""Arguments and output helpers shared by the standard-analysis commands (roll, steer, anti,
rates, maps)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.cli.common import corner_from_args
from hardpoint.io.files import write_csv

if TYPE_CHECKING:  # the numerical libraries load when a command runs, not for --help
    import numpy as np

    from hardpoint.corner import Corner

VEHICLE_OPTIONS: dict[str, str] = {
    "wheelbase_mm": "wheelbase, mm",
    "cg_height_mm": "centre-of-gravity height above the ground, mm",
    "brake_front_share": "front axle's share of the braking force, 0..1",
    "drive_front_share": "front axle's share of the drive force, 0..1",
    "rack_travel_per_rev_mm": "rack travel per steering-wheel revolution, mm (steering ratio)",
    "spring_free_length_mm": "spring free length, mm (static ride-height check)",
}


def add_vehicle_args(parser: argparse.ArgumentParser, keys: tuple[str, ...]) -> None:
    """Add ``--<key>`` options that set (or override) ``[vehicle]`` values of the corner."""
    for key in keys:
        parser.add_argument(f"--{key.replace('_', '-')}", type=float, default=None,
                            metavar="X", help=f"{VEHICLE_OPTIONS[key]} (overrides "
                                              f"[vehicle] {key})")


def corner_and_source(args: argparse.Namespace, keys: tuple[str, ...]) -> tuple[Corner, str]:
    """The corner of ``FILE``/``--preset`` with the ``[vehicle]`` options applied, and the
    name of its source for error messages."""
    from hardpoint.analyses.common import with_vehicle

    corner = corner_from_args(args)
    source = args.file if args.file else f"preset:{args.preset}"
    return with_vehicle(corner, **{k: getattr(args, k) for k in keys}), source


def parse_range(spec: str, option: str, unit: str) -> np.ndarray:
    """Parse ``"MIN:MAX:N"`` (containing 0) into ``np.linspace(MIN, MAX, N)``."""
    from hardpoint.cli.common import parse_range as parse

    return parse(spec, option, unit, example="-6:6:121")


def write_outputs(table, figure, out: Path, name: str) -> str:  # type: ignore[no-untyped-def]
    """Write ``out/<name>.csv`` (the pandas ``table``, as
    :func:`hardpoint.io.files.write_csv`) and
    ``out/<name>.png`` (the matplotlib ``figure``); returns the line naming both, which
    the command prints last."""
    from hardpoint.plotting import save

    out.mkdir(parents=True, exist_ok=True)
    csv, png = out / f"{name}.csv", out / f"{name}.png"
    write_csv(csv, table)
    save(figure, png)
    return f"wrote {csv} and {png}"


def assumption_line(corner: Corner, keys: tuple[str, ...]) -> str | None:
    """The line naming the ``[vehicle]`` values among ``keys`` that are assumptions (None
    when there are none)."""
    assumed = corner.vehicle.assumptions(keys)
    if not assumed:
        return None
    return f"  assumed, not data of this vehicle: {', '.join(assumed)} ([vehicle] assumed)"


def warn(command: str, message: str) -> None:
    """One warning line on stderr (the command still writes what it solved)."""
    print(f"hardpoint {command}: warning: {message}", file=sys.stderr)
