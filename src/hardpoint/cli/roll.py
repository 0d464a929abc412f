"""``hardpoint roll``: body roll of the symmetric axle (opposite wheel travel)."""

from __future__ import annotations

import argparse

from hardpoint.cli.analysis_args import corner_and_source, parse_range, warn, write_outputs
from hardpoint.cli.common import add_corner_args, add_out_arg
from hardpoint.defaults import ROLL_RANGE_DEG, range_text


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "roll", help="roll the axle (left wheel -s, mirrored right wheel +s)",
        description="Roll the symmetric axle built from the corner and its mirror image: "
                    "wheel travels, camber to the body and the ground, roll steer, roll "
                    "centre (height and lateral position), track and roll stiffness against "
                    "the body roll angle (right side down +). Writes roll.csv and roll.png.")
    add_corner_args(p)
    p.add_argument("--roll-deg", metavar="MIN:MAX:N", default=range_text(ROLL_RANGE_DEG),
                   help=f"roll angles, deg, right side down + (default "
                        f"{range_text(ROLL_RANGE_DEG)})")
    add_out_arg(p, "out/roll")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.analyses.roll import roll_analysis
    from hardpoint.plotting.analyses import roll_figure

    corner, _ = corner_and_source(args, ())
    result = roll_analysis(corner, parse_range(args.roll_deg, "--roll-deg", "deg"))
    wrote = write_outputs(result.to_pandas(), roll_figure([result], [corner.name]),
                          args.out, "roll")
    c = result.coefficients
    print(f"{corner.name}: roll {result.roll_deg[0]:+.2f} .. {result.roll_deg[-1]:+.2f} deg, "
          f"{result.roll_deg.size} points")
    print(f"  roll centre at zero roll {c['roll_center_height_mm']:.2f} mm above ground, "
          f"lateral migration {c['roll_center_migration_mm_per_deg']:+.2f} mm/deg")
    print(f"  roll camber (left wheel) {c['roll_camber_ground_deg_per_deg']:+.4f} deg/deg to "
          f"the ground, {c['roll_camber_body_deg_per_deg']:+.4f} deg/deg to the body")
    print(f"  roll steer (left toe) {c['roll_steer_deg_per_deg']:+.4f} deg/deg")
    print(f"  roll stiffness at zero roll {c['roll_stiffness_n_m_per_deg']:.1f} N m/deg")
    if result.failure:
        warn("roll", result.failure)
    print(wrote)
    return 0
