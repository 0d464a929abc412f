"""``hardpoint steer``: road-wheel angles, Ackermann and the alignment against rack travel."""

from __future__ import annotations

import argparse

from hardpoint.cli.analysis_args import (
    add_vehicle_args,
    assumption_line,
    corner_and_source,
    parse_range,
    warn,
    write_outputs,
)
from hardpoint.cli.common import add_corner_args, add_out_arg
from hardpoint.defaults import RACK_RANGE_MM, range_text
from hardpoint.errors import InputError

KEYS = ("wheelbase_mm", "rack_travel_per_rev_mm")


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "steer", help="steer the axle through the rack travel",
        description="Steer the symmetric axle: road-wheel angles (left turn +), Ackermann "
                    "(needs [vehicle] wheelbase_mm), steer gain and ratio, camber, toe, "
                    "caster, KPI, scrub and trail of each wheel, and jacking at fixed arms, "
                    "against rack travel. Writes steer.csv and steer.png.")
    add_corner_args(p)
    p.add_argument("--rack-mm", metavar="MIN:MAX:N", default=range_text(RACK_RANGE_MM),
                   help="rack travel, mm, tie-rod inner points along +y (default "
                        f"{range_text(RACK_RANGE_MM)})")
    p.add_argument("--travel", type=float, default=0.0, metavar="MM",
                   help="wheel travel held while steering, mm (default 0)")
    add_vehicle_args(p, KEYS)
    add_out_arg(p, "out/steer")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from hardpoint.analyses.steer import steer_analysis
    from hardpoint.plotting.analyses import steer_figure

    corner, source = corner_and_source(args, KEYS)
    if not np.isfinite(args.travel):
        raise InputError("command line", "--travel", args.travel, "must be finite")
    result = steer_analysis(corner, parse_range(args.rack_mm, "--rack-mm", "mm"),
                            travel_mm=args.travel, source=source)
    wrote = write_outputs(result.to_pandas(), steer_figure([result], [corner.name]),
                          args.out, "steer")
    print(f"{corner.name}: rack {result.rack_mm[0]:+.1f} .. {result.rack_mm[-1]:+.1f} mm at "
          f"travel {result.travel_mm:+.1f} mm, wheelbase {corner.vehicle.wheelbase_mm:g} mm")
    assumed = assumption_line(corner, KEYS)
    if assumed:
        print(assumed)
    for row in result.at_lock().values():
        print(f"  rack {row['rack_mm']:+.1f} mm: road wheels left {row['left_steer_deg']:+.2f}"
              f" / right {row['right_steer_deg']:+.2f} deg, Ackermann "
              f"{row['ackermann_pct']:+.1f} %, left scrub {row['left_scrub_radius_mm']:+.2f} mm,"
              f" trail {row['left_trail_mm']:+.2f} mm, camber {row['left_camber_deg']:+.2f} deg")
    gain = float(np.interp(0.0, result.rack_mm, result.steer_gain_deg_per_mm))
    ratio = ("" if result.steering_ratio is None else
             f", steering ratio {float(np.interp(0.0, result.rack_mm, result.steering_ratio)):.2f}")
    print(f"  steer gain at straight ahead {gain:.4f} deg/mm{ratio}")
    jack = np.nanmax(np.abs(result.left.jacking_mm))
    print(f"  largest steering-axis jacking (left wheel, fixed arms) {jack:.3f} mm")
    if result.failure:
        warn("steer", result.failure)
    print(wrote)
    return 0
