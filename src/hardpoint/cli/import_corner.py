"""``hardpoint import``: read a corner from another tool's file and write a corner file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.cli.common import add_corner_format_args, add_force_arg, read_corner_arg
from hardpoint.errors import InputError
from hardpoint.names import MM_PER_UNIT, POINTS, PRESETS

if TYPE_CHECKING:  # the numerical libraries load when the command runs, not for --help
    from hardpoint.corner import Corner


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "import", help="read an ADAMS/Car, Chrono or table file into a corner file",
        description="Read the hardpoints of an ADAMS/Car subsystem or assembly (.sub/.asy), "
                    "a Project Chrono DoubleWishbone JSON (.json) or a name,x,y,z table (.csv, "
                    ".xlsx), and write a corner file (TOML unless --to names another format). "
                    "Hardpoints the corner does not use are listed and ignored; wheel, vehicle "
                    "and tyre data the file lacks come from --vehicle FILE or --preset NAME.")
    p.add_argument("file", metavar="FILE", help="file to read")
    p.add_argument("--to", metavar="OUT", type=Path,
                   help="corner file to write, format from its extension (default: FILE with "
                        ".toml beside it)")
    add_corner_format_args(p, vehicle=False)
    p.add_argument("--units", metavar="UNIT", choices=tuple(MM_PER_UNIT),
                   help="length unit of a table whose header gives none (default mm)")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--vehicle", metavar="FILE", type=Path,
                        help="corner file whose wheel, vehicle and tyre data fill what FILE lacks")
    source.add_argument("--preset", metavar="NAME",
                        help=f"take the missing data from a built-in corner: {', '.join(PRESETS)}")
    add_force_arg(p)
    p.set_defaults(func=run)


def _defaults(args: argparse.Namespace) -> Corner | None:
    # --vehicle FILE is read by read_corner_arg
    from hardpoint.io.corner_file import load_preset

    return load_preset(args.preset) if args.preset is not None else None


def print_points(corner: Corner) -> None:
    """Print the corner's hardpoints, mm."""
    width = max(len(n) for n in POINTS)
    print(f"  {'point':<{width}}  {'x':>12} {'y':>12} {'z':>12}  mm")
    for name in POINTS:
        x, y, z = corner.point(name)
        print(f"  {name:<{width}}  {x:12.3f} {y:12.3f} {z:12.3f}")


def output_path(args: argparse.Namespace) -> Path:
    """The file ``hardpoint import`` writes (``--to``, or FILE with ``.toml``); never the
    file being imported."""
    path = Path(args.file)
    out: Path = args.to if args.to is not None else path.with_suffix(".toml")
    if out.resolve() == path.resolve():
        raise InputError("command line", "--to", str(out),
                         "would overwrite the file being imported: give another --to")
    return out


def run(args: argparse.Namespace) -> int:
    from hardpoint.io import FORMAT_DESCRIPTIONS, format_of, write_corner
    from hardpoint.io.checks import check_input_file

    path = Path(args.file)
    check_input_file(path)  # a folder or a pipe is named as such, whatever its name
    fmt = format_of(path, args.corner_format)
    out = output_path(args)
    corner = read_corner_arg(path, args, defaults=_defaults(args))
    print(f"{path}: {FORMAT_DESCRIPTIONS[fmt]}, corner {corner.name!r}")
    print_points(corner)
    print(f"  static camber {corner.wheel.static_camber_deg:+.3f} deg, toe "
          f"{corner.wheel.static_toe_deg:+.3f} deg")
    write_corner(corner, out)
    print(f"wrote {out} ({FORMAT_DESCRIPTIONS[format_of(out)]})")
    from hardpoint.io.corner_file import plausibility_problems

    failed = sorted(plausibility_problems(corner.points))
    if failed and format_of(out) != "toml":  # a corner file carries them in [checks]
        print(f"{out}: note: an unusual design: read it with "
              f"{' '.join(f'--skip-check {c}' for c in failed)}", file=sys.stderr)
    return 0
