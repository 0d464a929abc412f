"""``hardpoint fit``: second-order response surfaces over the selected variables.

Writes ``coefficients.csv``, ``fit_statistics.json`` (R², adjusted R², RMSE, held-out
error per response), ``surfaces.json`` (read by the optimiser's surrogate mode) and
``pred_vs_actual_<response>.png``.

Coefficients are in coded variables ``u = (x - baseline) / half_range`` (±1 at the bounds).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.cli.common import (
    add_batch_args,
    add_corner_args,
    add_seed_arg,
    add_space_args,
    add_threshold_arg,
)
from hardpoint.cli.executor_args import executor_from_args
from hardpoint.defaults import MIN_SAMPLES_PER_TERM

if TYPE_CHECKING:
    from hardpoint.pipeline.fit import FitRun


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "fit", help="fit second-order response surfaces over the selected variables",
        description="Fit y = a0 + sum a_i x_i + sum a_ij x_i x_j (pure squares with "
                    "--squares) to every response by least squares on a Latin hypercube "
                    "sample of the selected variables (the others stay at their baseline), "
                    "evaluated with the exact kinematics; report R², adjusted R² and the "
                    "RMSE on a held-out sample.")
    add_corner_args(p)
    p.add_argument("--selection", type=Path, metavar="FILE",
                   help="selection.json of 'hardpoint sensitivity' (default: run the DOE "
                        "sensitivity now and select)")
    add_space_args(p)
    add_threshold_arg(p, "when no --selection is given")
    p.add_argument("--squares", action="store_true", help="include pure squares x_i^2")
    p.add_argument("--samples-per-term", type=float, default=MIN_SAMPLES_PER_TERM,
                   metavar="S", help=f"training samples per term, >= {MIN_SAMPLES_PER_TERM} "
                                     f"(default {MIN_SAMPLES_PER_TERM})")
    p.add_argument("--test", type=int, default=None, metavar="N",
                   help="held-out samples (default a quarter of the training sample, >= 10)")
    add_seed_arg(p)
    add_batch_args(p, "out/fit")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.common import corner_from_args, space_from_args, travel_from_args
    from hardpoint.pipeline import FitOptions, run_fit

    start = time.perf_counter()
    corner = corner_from_args(args)
    options = FitOptions(selection_file=args.selection, space=space_from_args(args),
                         threshold_pct=args.threshold, squares=args.squares,
                         samples_per_term=args.samples_per_term, holdout=args.test,
                         seed=args.seed, travel=travel_from_args(args))
    with executor_from_args(args) as executor:
        done = run_fit(corner, options, args.out, log=print, executor=executor)
    show(done, time.perf_counter() - start)
    return 0


def show(done: FitRun, seconds: float | None = None) -> None:
    """Print the outcome of :func:`hardpoint.pipeline.run_fit`."""
    for message in done.warnings:
        print(f"warning: {message}", file=sys.stderr)
    for line in done.failures:
        print(line)
    fit = done.fit
    print(f"{fit.X_train.shape[0]} training + {fit.X_test.shape[0]} held-out samples "
          f"({int(fit.failed_train.sum())} + {int(fit.failed_test.sum())} failed, left out)")
    print(f"  {'resp':>4} {'R2':>8} {'adj R2':>8} {'RMSE':>10} {'held-out':>10}")
    for r, q in done.report.responses.items():
        flag = "" if q.meets_r2_limit else "  < 0.95"
        held = float("nan") if q.holdout_rmse is None else q.holdout_rmse
        print(f"  {r:>4} {q.r2:8.4f} {q.adj_r2:8.4f} {q.rmse:10.4g} {held:10.4g}{flag}")
    took = "" if seconds is None else f" in {seconds:.1f} s"
    print(f"wrote {done.files[0]}, {done.files[1]}, {done.files[2]} and "
          f"{len(done.fit.surfaces.responses)} plots{took}")
