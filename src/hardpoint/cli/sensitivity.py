"""``hardpoint sensitivity``: rank the 24 hardpoint coordinates by their effect on the responses.

Writes ``sensitivity.csv`` (one row per variable: name, dv, share in percent per response,
selected), ``indices.csv`` (every index of the method, long form), ``selection.json`` (the
variables whose share exceeds the threshold for camber or toe; read by ``hardpoint fit``
and the optimiser) and one ranked bar chart ``share_<response>.png`` per response.
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING

from hardpoint.cli.common import (
    add_batch_args,
    add_corner_args,
    add_seed_arg,
    add_space_args,
    add_threshold_arg,
)
from hardpoint.cli.executor_args import executor_from_args
from hardpoint.defaults import SELECTION_RESPONSES, SENSITIVITY_METHODS

if TYPE_CHECKING:
    from hardpoint.pipeline.options import SensitivityOptions
    from hardpoint.pipeline.sensitivity import SensitivityRun


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "sensitivity", help="rank the hardpoint coordinates by their effect on camber and toe",
        description="Perturb the 24 design variables (the coordinates of the first eight "
                    "hardpoints) within baseline ± half-range, evaluate the responses Cs, Cx, "
                    "Ts, Tx, Sm, Ctm, Km and the objectives f1 = Cx - Cs, f2 = Tx - Ts with "
                    "the exact kinematics, and report each variable's share of the total "
                    "effect per response. The variables whose share exceeds the threshold for "
                    "any response of --by (default: every response the default objectives "
                    "and constraints use, guards included) are selected for the response "
                    "surfaces and the optimiser.")
    add_corner_args(p)
    p.add_argument("--method", choices=SENSITIVITY_METHODS, default="doe",
                   help="doe: two-level main effects (64 runs for 24 variables, default); "
                        "morris: Morris screening; sobol: Sobol first and total indices")
    add_space_args(p)
    p.add_argument("--samples", type=int, default=None, metavar="N",
                   help="morris: trajectories (default 20); sobol: base sample, a power of "
                        "two (default 256); not used by doe")
    add_seed_arg(p)
    add_threshold_arg(p)
    p.add_argument("--by", default=None, metavar="R1,R2,...",
                   help="responses whose shares select a variable (default: those of the "
                        "default objectives and constraints; the source study used "
                        f"{','.join(SELECTION_RESPONSES)})")
    add_batch_args(p, "out/sensitivity")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.common import corner_from_args, space_from_args, travel_from_args
    from hardpoint.pipeline import SensitivityOptions, run_sensitivity

    start = time.perf_counter()
    corner = corner_from_args(args)
    by = {} if args.by is None else {
        "by": tuple(r.strip() for r in args.by.split(",") if r.strip())}
    options = SensitivityOptions(method=args.method, space=space_from_args(args),
                                 samples=args.samples, seed=args.seed,
                                 threshold_pct=args.threshold, travel=travel_from_args(args),
                                 **by)
    with executor_from_args(args) as executor:
        done = run_sensitivity(corner, options, args.out, executor=executor)
    show(done, options, time.perf_counter() - start)
    return 0


def show(done: SensitivityRun, options: SensitivityOptions, seconds: float) -> None:
    """Print the outcome of :func:`hardpoint.pipeline.run_sensitivity`."""
    result, selection, space = done.result, done.selection, done.space
    threshold_pct = options.threshold_pct
    print(f"{selection.corner}: {result.method} sensitivity of {space.n_variables} variables "
          f"(±{options.space.half_range_mm:g} mm), {result.n_evaluated} runs of "
          f"{options.travel.points} travel points")
    for line in done.failures:
        print(line)
    width = max(len(r) for r in selection.by)
    for response in selection.by:
        top = ", ".join(f"{n} {s:.1f}%" for n, s in result.ranking(response)[:5])
        print(f"  {response:>{width}}: {top}")
    print(f"selected (share > {threshold_pct:g} % for any of {', '.join(selection.by)}): "
          f"{', '.join(selection.variables) or 'none'}")
    print(f"wrote {done.files[0]}, {done.files[2]} and {len(result.responses)} charts in "
          f"{seconds:.1f} s")
