"""``hardpoint compliance``: static-load (K&C) analysis with the corner's bushings."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from hardpoint.cli.analysis_args import corner_and_source
from hardpoint.cli.common import add_corner_args, add_out_arg
from hardpoint.errors import InputError
from hardpoint.io.files import write_csv


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "compliance", help="static-load analysis: compliance steer and camber, stiffness, "
                           "joint forces",
        description="Solve the static equilibrium of the corner with its bushings (the "
                    "[compliance] table of a corner file, a Chrono file's Bushing Data, a "
                    "preset's stated assumptions, or --joints FILE; rigid wherever nothing "
                    "is given) under lateral, longitudinal (braking and drive, torque reacted "
                    "at the knuckle or inboard), vertical loads and an aligning moment. "
                    "Writes compliance.json, compliance.csv, compliance_forces.csv and "
                    "compliance.png. See docs/compliance.md.")
    add_corner_args(p)
    p.add_argument("--joints", metavar="FILE",
                   help="file with the joint stiffness ([compliance] table, or Chrono "
                        "Bushing Data) instead of the corner's own")
    p.add_argument("--rigid", action="store_true", help="every joint rigid")
    p.add_argument("--travel", type=float, default=0.0, metavar="MM",
                   help="wheel travel of the reference pose, jounce +, mm (default 0)")
    p.add_argument("--lateral-n", type=float, default=1000.0, metavar="N",
                   help="lateral force, N (default 1000)")
    p.add_argument("--longitudinal-n", type=float, default=1000.0, metavar="N",
                   help="braking / drive force, N (default 1000)")
    p.add_argument("--vertical-n", type=float, default=1000.0, metavar="N",
                   help="vertical force, N (default 1000)")
    p.add_argument("--aligning-n-m", type=float, default=100.0, metavar="NM",
                   help="aligning moment, N m (default 100)")
    add_out_arg(p, "out/compliance")
    p.set_defaults(func=run)


def _joints(args: argparse.Namespace, corner, source: str):  # type: ignore[no-untyped-def]
    from hardpoint.io.joints_file import joints_rule
    from hardpoint.joints import JointSet

    if args.rigid:
        return JointSet(source="--rigid: every joint rigid")
    if args.joints:
        return joints_rule(args.joints, None)(corner)
    return joints_rule(None if args.preset else source, args.preset)(corner)


def run(args: argparse.Namespace) -> int:
    from hardpoint.analyses.compliance import ComplianceDocument, Loads, compliance
    from hardpoint.plotting import save
    from hardpoint.plotting.compliance import compliance_figure

    corner, source = corner_and_source(args, ())
    joints = _joints(args, corner, source)
    if not math.isfinite(args.travel):
        raise InputError("command line", "--travel", args.travel, "must be finite")
    for flag in ("--lateral-n", "--longitudinal-n", "--vertical-n", "--aligning-n-m"):
        value = getattr(args, flag[2:].replace("-", "_"))
        if not (math.isfinite(value) and value > 0.0):
            raise InputError("command line", flag, value, "must be a finite number > 0")
    loads = Loads(args.lateral_n, args.longitudinal_n, args.vertical_n, args.aligning_n_m)
    result = compliance(corner, joints, args.travel, loads)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ComplianceDocument.of(result).save(out / "compliance.json")
    write_csv(out / "compliance.csv", result.to_pandas())
    write_csv(out / "compliance_forces.csv", result.forces_table())
    save(compliance_figure(result), out / "compliance.png")
    print(f"{corner.name} at travel {args.travel:+g} mm; joints: {joints.source}")
    if joints.assumption:
        print(f"  ASSUMPTION: {joints.assumption}")
    for c in result.cases:
        unit = "kN m" if c.case == "aligning_moment" else "kN"
        print(f"  {c.case:22s} {c.load:8g} {'N m' if unit == 'kN m' else 'N  '}  "
              f"compliance steer {c.steer_per_load:+.5f} deg/{unit}, camber "
              f"{c.camber_per_load:+.5f} deg/{unit}; toe change {c.toe_change_deg:+.5f} deg")
    for label, value in (("lateral stiffness at contact",
                          result.lateral_stiffness_contact_n_per_mm),
                         ("lateral stiffness at wheel centre",
                          result.lateral_stiffness_wheel_center_n_per_mm),
                         ("longitudinal stiffness at contact",
                          result.longitudinal_stiffness_contact_n_per_mm),
                         ("longitudinal stiffness at wheel centre",
                          result.longitudinal_stiffness_wheel_center_n_per_mm)):
        print(f"  {label}: " + ("rigid" if value is None else f"{value:.1f} N/mm"))
    print(f"wrote {out / 'compliance.json'}, compliance.csv, compliance_forces.csv and "
          f"compliance.png", file=sys.stdout)
    return 0
