"""NSGA-II hardpoint optimisation: the exact run of ``optimize()`` on the lunar-rover preset.

Run:  python benchmarks/bench_optimize.py [--variables selected|all|published|LIST]
                                          [--pop 100] [--gen 200] [--seed 1] [--travel 241]

The variables: ``selected`` is the paper's screen (two-level main effects of the 24
coordinates, share > 5 % for camber or toe; timed separately; ``hardpoint optimize`` screens
by every response its objectives and constraints use, and may add variables, so it
optimises a wider set). Then ``optimize()`` with its defaults, in exact mode: the
feasibility stage (SLSQP from several starts), the local polish of the starting designs,
``RESTARTS`` independent NSGA-II runs of ``--pop`` x ``--gen`` (every individual through
the fused kernel at ``--travel`` points over +/-120 mm, the whole population in one call
per generation), the exact re-simulation of the Pareto set and the compromise decision
(weights 1, 1.5). The numba compilation (or cache load) and the import of scipy's
optimiser and sampler (the feasibility stage's; about 0.5-1 s, once per process) run
before the timing.

The run is broken down into the time spent in the exact model and everything else
(pymoo's NSGA-II, SLSQP and the objective/constraint glue); each NSGA-II run is timed on
its own (from its first generation's callback to its last, plus one mean generation for
the initial population); pymoo's own cost per generation is also measured alone, with a
free objective function of the same shape (same population, variables, objectives and
constraints). The last line is ``seconds=<float> seconds_per_run=<float>
camber_change_reduction_pct=<float> toe_change_reduction_pct=<float> feasible=<bool>
variables=<int> selection_seconds=<float> model_seconds=<float>
pymoo_ms_per_generation=<float> peak_rss_mb=<float>`` with ``seconds`` the whole
``optimize()`` call, ``seconds_per_run`` the mean NSGA-II run of ``--pop`` x ``--gen``,
and the reductions ``100 (1 - after / before)`` of f1 = Cx - Cs and f2 = Tx - Ts of the
chosen design (the least-violating one when ``feasible=False``).
"""

from __future__ import annotations

import argparse
import resource
import time
from dataclasses import dataclass

import numpy as np

from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.doe.sensitivity import doe_main_effects, select
from hardpoint.io.corner_file import load_preset
from hardpoint.kinematics.responses import evaluate_points
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
from hardpoint.optim.nsga2 import GenerationRecord, NSGA2Settings, minimize_nsga2
from hardpoint.optim.optimize import ExactModel, ModelOutput, optimize, resolve_variables


@dataclass
class TimedModel:
    """The exact model, timing each call."""

    model: ExactModel
    seconds: float = 0.0
    calls: int = 0
    designs: int = 0

    def __call__(self, points: np.ndarray) -> ModelOutput:
        t0 = time.perf_counter()
        out = self.model(points)
        self.seconds += time.perf_counter() - t0
        self.calls += 1
        self.designs += points.shape[0]
        return out


def pymoo_alone(n_var: int, n_obj: int, n_constr: int, pop: int, gen: int,
                seed: int) -> tuple[float, float]:
    """Wall and CPU seconds per generation of pymoo's NSGA-II with a free objective."""
    def free(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        F = np.column_stack([X[:, 0], 1.0 - X[:, 0] + X[:, 1:].mean(axis=1)])[:, :n_obj]
        G = np.repeat(X[:, :1] - 0.9, n_constr, axis=1)
        return F, G

    t0, c0 = time.perf_counter(), time.process_time()
    minimize_nsga2(free, np.zeros(n_var), np.ones(n_var), n_obj=n_obj, n_constr=n_constr,
                   settings=NSGA2Settings(population=pop, generations=gen, seed=seed,
                                          handle_interrupt=False))
    return (time.perf_counter() - t0) / gen, (time.process_time() - c0) / gen


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variables", default="selected")
    parser.add_argument("--pop", type=int, default=100)
    parser.add_argument("--gen", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--travel", type=int, default=241)
    args = parser.parse_args()

    corner = load_preset("lunar-rover")
    travel = np.linspace(-120.0, 120.0, args.travel)
    evaluate_points(corner, corner.points[None], travel)  # compile / load the numba cache
    model = TimedModel(ExactModel(corner, travel))
    model(corner.points[None])  # the fused kernel too
    model.seconds = model.calls = model.designs = 0
    # scipy's optimiser and sampler of the feasibility stage: a one-off import (about 1 s
    # for scipy.stats), paid once per process (a study has imported it before this stage)
    t0 = time.perf_counter()
    import scipy.optimize
    import scipy.stats.qmc  # noqa: F401
    import_s = time.perf_counter() - t0

    t0 = time.perf_counter()
    if args.variables == "selected":
        full = DesignSpace.from_corner(corner)
        selection = select(doe_main_effects(full, KinematicEvaluator(full, travel)),
                           corner=corner.name)
        space = DesignSpace.from_corner(corner, selection.variables)
    else:
        space = DesignSpace.from_corner(corner, resolve_variables(args.variables))
    selection_s = time.perf_counter() - t0

    stamps: list[tuple[int, float]] = []  # (generation within the study, time)

    def on_generation(record: GenerationRecord) -> None:
        stamps.append((record.generation, time.perf_counter()))

    t0, c0 = time.perf_counter(), time.process_time()
    result = optimize(corner, space, travel_mm=travel, exact_model=model,
                      nsga2=NSGA2Settings(population=args.pop, generations=args.gen,
                                          seed=args.seed, handle_interrupt=False,
                                          on_generation=on_generation))
    seconds = time.perf_counter() - t0
    runs = [stamps[k:k + args.gen] for k in range(0, len(stamps), args.gen)]
    run_s = [(r[-1][1] - r[0][1]) * len(r) / max(len(r) - 1, 1) for r in runs if r]
    cpu_s = time.process_time() - c0
    pymoo_s, pymoo_cpu_s = pymoo_alone(space.n_variables, 2, DEFAULT_CONSTRAINTS.n_g + 1, args.pop,
                          args.gen, args.seed)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

    before, after = result.baseline_F, result.F[result.chosen]
    reduction = 100.0 * (1.0 - after / before)
    print(f"corner {corner.name}, {space.n_variables} variables ({args.variables}): "
          f"{', '.join(space.variables)}")
    print(f"NSGA-II exact: pop {args.pop}, {result.generations} generations, {result.n_eval} "
          f"evaluations x {args.travel} travel points in {seconds:.2f} s "
          f"({result.n_eval / seconds:.0f} designs/s; cpu {cpu_s:.2f} s over all threads); "
          f"selection {selection_s:.2f} s; scipy.optimize/stats imported before the timing "
          f"in {import_s:.2f} s")
    print(f"  exact model: {model.calls} calls, {model.designs} designs in {model.seconds:.2f} s "
          f"({model.designs / model.seconds:.0f} designs/s); everything else (pymoo, glue) "
          f"{seconds - model.seconds:.2f} s = {1e3 * (seconds - model.seconds) / args.gen:.1f} "
          f"ms per generation")
    print(f"  pymoo alone (free function of the same shape): {1e3 * pymoo_s:.1f} ms per "
          f"generation at population {args.pop} (cpu {1e3 * pymoo_cpu_s:.1f} ms); peak memory "
          f"(max RSS) {peak_mb:.0f} MB")
    print(f"  NSGA-II runs: {len(run_s)} x {args.gen} generations in "
          f"{', '.join(f'{t:.2f}' for t in run_s)} s; feasibility stage, polish, "
          f"re-simulation and decision the other {seconds - sum(run_s):.2f} s")
    print(result.message)
    print(f"f1 = Cx - Cs: {before[0]:.4f} -> {after[0]:.12f} deg; "
          f"f2 = Tx - Ts: {before[1]:.4f} -> {after[1]:.12f} deg")
    for row in result.constraint_report():
        flag = "ok" if row.satisfied else "VIOLATED"
        print(f"  {row.name:<6} {row.value:>10.4f} {row.unit:<4} {flag}")
    print(f"seconds={seconds:.3f} seconds_per_run={sum(run_s) / max(len(run_s), 1):.3f} "
          f"camber_change_reduction_pct={reduction[0]:.2f} "
          f"toe_change_reduction_pct={reduction[1]:.2f} feasible={result.any_feasible} "
          f"variables={space.n_variables} selection_seconds={selection_s:.3f} "
          f"model_seconds={model.seconds:.3f} pymoo_ms_per_generation={1e3 * pymoo_s:.2f} "
          f"peak_rss_mb={peak_mb:.0f}")


if __name__ == "__main__":
    main()
