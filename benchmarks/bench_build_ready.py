"""The build-ready stage on the lunar-rover preset, and one 4096-sample yield check.

Run:  python benchmarks/bench_build_ready.py [--gen 200] [--seed 1] [--checks 5]

First the nominal search of the default study is run (the sensitivity screen's variables,
``optimize()`` with its defaults and ``--gen`` generations, untimed). Then, warm (the kernel
compiled and the scipy optimisers imported before the timing):

* ``yield_check_s``: one yield of a drawing over 4096 fresh built corners
  (:meth:`hardpoint.optim.build_ready.BuiltCorners.judge`, exact kinematics of every built
  corner, as aligned), the best of ``--checks`` calls;
* ``build_ready_s``: the whole stage (:func:`hardpoint.optim.build_ready.build_ready` with
  the study's defaults: 2048 search samples, 4096 check samples, the shift search, the
  allocation).

The last line is ``build_ready_s=<float> yield_check_s=<float> solves=<int>
yield=<float> f1=<float> f2=<float> peak_rss_mb=<float>``.
"""

from __future__ import annotations

import argparse
import resource
import time

from hardpoint.corner import Tolerances
from hardpoint.io.corner_file import load_preset
from hardpoint.optim.build_ready import BuildReadySettings, BuiltCorners, build_ready
from hardpoint.optim.nsga2 import NSGA2Settings
from hardpoint.optim.optimize import optimize
from hardpoint.pipeline import SensitivityOptions, run_sensitivity


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gen", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--checks", type=int, default=5)
    parser.add_argument("--out", default="/tmp/bench_build_ready")
    args = parser.parse_args()

    corner = load_preset("lunar-rover")
    selection = run_sensitivity(corner, SensitivityOptions(), args.out).selection
    result = optimize(corner, list(selection.variables), extend_variables=True,
                      nsga2=NSGA2Settings(generations=args.gen, seed=args.seed))
    settings = BuildReadySettings(seed=args.seed)
    check = BuiltCorners.sample(corner, Tolerances.uniform(0.5), settings.check_samples,
                                args.seed + 1)
    points = result.chosen_corner.points
    check.judge(points, result.constraints)  # compile / load the kernel
    times = []
    for _ in range(args.checks):
        t0 = time.perf_counter()
        check.judge(points, result.constraints)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    br = build_ready(result, settings)
    stage_s = time.perf_counter() - t0
    f1, f2 = br.objectives("delivered")
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"nominal: f1 {result.F[result.chosen][0]:.4f}, f2 {result.F[result.chosen][1]:.4f} "
          f"deg, {len(result.variables)} variables")
    for step in br.steps:
        print(f"  k {step.k:.3f}, {step.variables} variables: "
              + (f"yield {100 * step.yield_:.2f} %" if step.feasible else "cannot be met"))
    print(f"delivered: f1 {f1:.4f}, f2 {f2:.4f} deg, yield "
          f"{100 * br.delivered_check.value:.2f} % [{100 * br.delivered_check.low:.2f}, "
          f"{100 * br.delivered_check.high:.2f}]")
    print(f"build_ready_s={stage_s:.3f} yield_check_s={min(times):.3f} solves={len(br.steps)} "
          f"yield={br.delivered_check.value:.4f} f1={f1:.4f} f2={f2:.4f} "
          f"peak_rss_mb={peak_mb:.0f}")


if __name__ == "__main__":
    main()
