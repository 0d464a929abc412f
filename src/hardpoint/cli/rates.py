"""``hardpoint rates``: wheel and ride rate, natural frequencies, static ride-height check."""

from __future__ import annotations

import argparse

from hardpoint.cli.analysis_args import add_vehicle_args, corner_and_source, write_outputs
from hardpoint.cli.common import (
    add_corner_args,
    add_out_arg,
    add_travel_arg,
    parse_travel,
)

KEYS = ("spring_free_length_mm",)


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "rates", help="wheel rate, ride rate, natural frequencies, static check",
        description="Spring force, motion ratio, wheel rate (k MR^2 + F dMR/dx) and ride rate "
                    "(in series with the tyre), body and wheel-hop natural frequencies through "
                    "the stroke, and the static ride-height check. Writes rates.csv and "
                    "rates.png.")
    add_corner_args(p)
    add_travel_arg(p)
    add_vehicle_args(p, KEYS)
    add_out_arg(p, "out/rates")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.analyses.rates import rates
    from hardpoint.plotting.analyses import rates_figure

    corner, _ = corner_and_source(args, KEYS)
    result = rates(corner, parse_travel(args.travel))
    wrote = write_outputs(result.to_pandas(), rates_figure([result], [corner.name]),
                          args.out, "rates")
    s = result.static
    print(f"{corner.name}: spring {result.spring.stiffness_n_per_mm:g} N/mm, corner load "
          f"{s.corner_load_n:.1f} N (sprung mass x gravity)")
    print(f"  at design: motion ratio {result.at_design('motion_ratio'):.4f}, wheel rate "
          f"{result.at_design('wheel_rate_n_per_mm'):.3f} N/mm, ride rate "
          f"{result.at_design('ride_rate_n_per_mm'):.3f} N/mm")
    print(f"  natural frequencies at design: body {result.at_design('body_frequency_hz'):.3f}"
          f" Hz, wheel hop {result.at_design('wheel_hop_frequency_hz'):.3f} Hz")
    print(f"  static check: spring force needed {s.required_spring_force_n:.1f} N, has "
          f"{s.spring_force_n:.1f} N; {s.note}")
    print(wrote)
    return 0
