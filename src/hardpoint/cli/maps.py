"""``hardpoint maps``: alignment on a grid of wheel travel x rack travel."""

from __future__ import annotations

import argparse

from hardpoint.cli.analysis_args import corner_and_source, parse_range, warn, write_outputs
from hardpoint.cli.common import add_corner_args, add_out_arg
from hardpoint.defaults import MAP_RACK_RANGE_MM, MAP_TRAVEL_RANGE_MM, range_text


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "maps", help="camber, toe, caster, KPI, scrub, trail over travel x rack travel",
        description="Solve the corner on a grid of wheel travel x rack travel (one batch sweep "
                    "per rack position) and write maps.csv (one row per grid point, solved "
                    "1/0) and maps.png (contours).")
    add_corner_args(p)
    travel, rack = range_text(MAP_TRAVEL_RANGE_MM), range_text(MAP_RACK_RANGE_MM)
    p.add_argument("--travel", metavar="MIN:MAX:N", default=travel,
                   help=f"wheel travel, mm, jounce + (default {travel})")
    p.add_argument("--rack-mm", metavar="MIN:MAX:N", default=rack,
                   help=f"rack travel, mm (default {rack})")
    add_out_arg(p, "out/maps")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from hardpoint.analyses.maps import MAP_METRICS, steer_map
    from hardpoint.plotting.analyses import map_figure

    corner, _ = corner_and_source(args, ())
    grid = steer_map(corner, parse_range(args.travel, "--travel", "mm"),
                     parse_range(args.rack_mm, "--rack-mm", "mm"))
    wrote = write_outputs(grid.to_pandas(), map_figure(grid), args.out, "maps")
    print(f"{corner.name}: {grid.travel_mm.size} travel x {grid.rack_mm.size} rack points, "
          f"{int(grid.ok.sum())} of {grid.ok.size} solved")
    for m in MAP_METRICS:
        v = grid.values[m][0]
        print(f"  {m:<16} {np.nanmin(v):+9.3f} .. {np.nanmax(v):+9.3f}")
    failure = grid.first_failure()
    if failure:
        warn("maps", failure)
    print(wrote)
    return 0
