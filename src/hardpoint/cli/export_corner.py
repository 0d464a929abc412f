"""``hardpoint export``: write a corner as an ADAMS/Car, Chrono or table file."""

from __future__ import annotations

import argparse
from pathlib import Path

from hardpoint.cli.common import add_corner_args, add_force_arg, corner_from_args
from hardpoint.names import CORNER_FORMATS


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "export", help="write a corner as an ADAMS/Car .sub, Chrono .json or table file",
        description="Write a corner (a corner file of any readable format, or a preset) as "
                    "an ADAMS/Car subsystem file (.sub), a Project Chrono DoubleWishbone JSON "
                    "(.json, masses and inertias marked as placeholders), a name,x,y,z table "
                    "(.csv, .xlsx) or a corner file (.toml). Coordinates are written exactly "
                    "(XLSX: 16 significant digits): "
                    "importing the file gives the same corner.")
    add_corner_args(p, format_flag="--from-format")
    p.add_argument("--to", metavar="OUT", type=Path, required=True,
                   help="file to write; format from its extension or --format")
    p.add_argument("--format", dest="out_format", choices=tuple(CORNER_FORMATS),
                   help="format of OUT (default: from its extension)")
    add_force_arg(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.io import FORMAT_DESCRIPTIONS, format_of, write_corner

    fmt = format_of(args.to, args.out_format)
    corner = corner_from_args(args)
    write_corner(corner, args.to, format=fmt)
    print(f"wrote {args.to} ({FORMAT_DESCRIPTIONS[fmt]}), corner {corner.name!r}")
    return 0
