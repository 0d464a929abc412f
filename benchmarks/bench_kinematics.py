"""Batch kinematics throughput against the independent pose-by-pose solver of the tests.

Run:  python benchmarks/bench_kinematics.py [--designs 10000] [--travel 241] [--baseline 200]
                                            [--secant-designs 1000]

Solves ``--designs`` perturbed lunar-rover designs (every design point moved uniformly by up
to +/-20 mm) at ``--travel`` points over +/-120 mm with the production batch solver (Newton
on the lower-arm angle), then a sample of ``--baseline`` poses with the generic
least-squares solver (``hardpoint.kinematics.oracle`` if present, else
tests/oracle_kinematics.py), in the same run. It also solves the first ``--secant-designs``
designs with the earlier secant iteration to report pose evaluations per travel sample
before and after. The numba compilation (or cache load) runs before the timing; the batch
is timed ``--repeat`` times (wall and CPU time printed) and the best run counts. The last
line is ``poses_per_s=<float> baseline_poses_per_s=<float> ratio=<float>
evaluations_per_sample=<float> secant_evaluations_per_sample=<float> peak_rss_mb=<float>``.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time
from pathlib import Path

import numpy as np

from hardpoint.kinematics.solver import solve
from workload import perturbed_designs

try:
    from hardpoint.kinematics.oracle import solve_pose_by_pose  # type: ignore[import-not-found]
except ImportError:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from oracle_kinematics import solve_pose_by_pose


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=10_000)
    parser.add_argument("--travel", type=int, default=241)
    parser.add_argument("--baseline", type=int, default=200, help="poses for the baseline")
    parser.add_argument("--secant-designs", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3, help="timed runs (best reported)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    _, points, travel = perturbed_designs(args.designs, args.travel, args.seed)

    solve(points[:2], travel)  # compile (or load the numba cache) outside the timing
    solve(points[:2], travel, method="secant")
    runs = []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), os.times()
        poses = solve(points, travel)
        c1 = os.times()
        runs.append((time.perf_counter() - t0, c1.user - c0.user + c1.system - c0.system))
        if len(runs) < args.repeat:
            del poses  # freed before the next run is timed
    batch_s = min(t for t, _ in runs)
    n_poses = args.designs * args.travel
    failed = int((~poses.ok.all(axis=1)).sum())
    evals = float(poses.pose_evaluations.sum()) / n_poses
    residual = float(np.nanmax(poses.link_residual_mm()))
    del poses

    n_sec = min(args.secant_designs, args.designs)
    t0 = time.perf_counter()
    secant = solve(points[:n_sec], travel, method="secant")
    secant_s = time.perf_counter() - t0
    secant_evals = float(secant.pose_evaluations.sum()) / (n_sec * args.travel)
    del secant

    per_design = max(2, args.travel // 10)
    n_base_designs = max(1, args.baseline // per_design)
    base_travel = np.linspace(-120.0, 120.0, per_design)
    t0 = time.perf_counter()
    for d in range(n_base_designs):
        solve_pose_by_pose(points[d], base_travel)
    base_s = time.perf_counter() - t0
    n_base = n_base_designs * per_design

    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    rate, base_rate = n_poses / batch_s, n_base / base_s
    print(f"batch: {args.designs} designs x {args.travel} travel points = {n_poses} poses "
          f"in {batch_s:.3f} s (best of "
          + ", ".join(f"{t:.3f} s [cpu {c:.2f} s]" for t, c in runs)
          + f"; {os.cpu_count()} cores); {failed} designs flagged as not assembling; "
          f"largest link residual {residual:.2e} mm")
    print(f"pose evaluations per travel sample: Newton {evals:.3f}, secant (before) "
          f"{secant_evals:.3f} ({n_sec} designs, {n_sec * args.travel / secant_s:.3g} poses/s)")
    print(f"baseline: {n_base} poses (least squares, one pose at a time) in {base_s:.3f} s")
    print(f"peak memory (max RSS): {peak_mb:.0f} MB")
    print(f"poses_per_s={rate:.1f} baseline_poses_per_s={base_rate:.1f} "
          f"ratio={rate / base_rate:.1f} evaluations_per_sample={evals:.3f} "
          f"secant_evaluations_per_sample={secant_evals:.3f} peak_rss_mb={peak_mb:.0f}")


if __name__ == "__main__":
    main()
