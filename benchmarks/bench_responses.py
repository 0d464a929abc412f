"""Fused response kernel throughput: designs per second with every response, wear included.

Run:  python benchmarks/bench_responses.py [--designs 20000] [--travel 241] [--repeat 3]

Evaluates ``--designs`` perturbed lunar-rover designs (every design point moved uniformly by
up to +/-20 mm) at ``--travel`` points over +/-120 mm with
:class:`hardpoint.kinematics.response_kernel.FusedResponses`: the pose solve of every travel
point and all responses (paper, stroke-wide guards, comprehensive wear work by the brush
closed forms), without storing poses. The numba compilation (or cache load) and the
baseline's own sweep run before the timing; the best of ``--repeat`` runs is reported (all
are printed). A sample of designs is checked against the sweep path
(:func:`hardpoint.kinematics.responses.evaluate_points`). The last line is
``designs_per_s=<float> evaluations_per_sample=<float> peak_rss_mb=<float>``.
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from hardpoint.kinematics.response_kernel import FusedResponses
from hardpoint.kinematics.responses import evaluate_points
from hardpoint.names import RESPONSE_UNITS, RESPONSES
from workload import perturbed_designs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=20_000)
    parser.add_argument("--travel", type=int, default=241)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--check", type=int, default=200, help="designs checked vs sweeps")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    corner, points, travel = perturbed_designs(args.designs, args.travel, args.seed)

    kernel = FusedResponses(corner, travel)  # compiles / loads the cache, sweeps the baseline
    kernel(points[:2])
    times = []
    cpu = []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), os.times()
        batch = kernel(points)
        c1 = os.times()
        times.append(time.perf_counter() - t0)
        cpu.append(c1.user - c0.user + c1.system - c0.system)
    best = min(times)
    evals = float(batch.pose_evaluations.sum()) / (args.designs * args.travel)

    n_check = min(args.check, args.designs)
    ref, _ = evaluate_points(corner, points[:n_check], travel, names=RESPONSES)
    worst = {unit: 0.0 for unit in set(RESPONSE_UNITS.values())}
    for name in RESPONSES:
        diff = np.abs(batch.responses[name][:n_check] - ref[name])
        if np.any(np.isnan(diff) != np.isnan(ref[name])):
            raise SystemExit(f"{name}: the kernel and the sweep path disagree on NaN")
        worst[RESPONSE_UNITS[name]] = max(worst[RESPONSE_UNITS[name]], float(np.nanmax(diff)))

    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    n_ok = int(batch.ok.sum())
    print(f"{args.designs} designs x {args.travel} travel points, {len(RESPONSES)} responses "
          f"each ({n_ok} assemble everywhere); runs: "
          + ", ".join(f"{t:.3f} s (cpu {c:.2f} s)" for t, c in zip(times, cpu, strict=True)))
    print(f"pose evaluations per travel sample {evals:.3f}; cores {os.cpu_count()}; "
          f"{args.designs * args.travel / best:.3g} poses/s with responses")
    print("largest difference to the sweep path on "
          f"{n_check} designs: " + ", ".join(f"{v:.1e} {u}" for u, v in sorted(worst.items())))
    print(f"peak memory (max RSS): {peak_mb:.0f} MB")
    print(f"designs_per_s={args.designs / best:.1f} evaluations_per_sample={evals:.3f} "
          f"peak_rss_mb={peak_mb:.0f}")


if __name__ == "__main__":
    main()
