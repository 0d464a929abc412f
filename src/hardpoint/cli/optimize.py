"""``hardpoint optimize``: NSGA-II search for hardpoints with small camber and toe change.

Variables (``--variables``):

* ``selected`` (default): the selection of the sensitivity step. With ``--selection FILE``
  (``selection.json`` of ``hardpoint sensitivity``) those variables and bounds are used;
  without it the DOE selection is run here on the corner itself (two-level main effects of
  all 24 coordinates, the variables above ``--threshold`` percent for camber or toe; 64
  sweeps) and saved as ``DIR/selection.json``.
* ``all``: the 24 coordinates; ``published``: the 13 coordinates of the published optimised
  lunar-rover corner; or a comma list such as ``lca_outer.z,tierod_inner.z``.

Writes into ``--out`` (default ``out/optimize``) the files of
:func:`hardpoint.pipeline.run_optimize`; resume with ``--resume DIR`` and the same corner
and options.
"""

from __future__ import annotations

import argparse
import math
import re
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.change import pct_text
from hardpoint.cli.common import (
    add_constraint_args,
    add_corner_args,
    add_force_arg,
    add_seed_arg,
    add_space_args,
    add_threshold_arg,
    add_travel_arg,
    constraints_from_args,
)
from hardpoint.cli.robust_args import add_robust_args, robust_lines, robust_settings_from_args
from hardpoint.defaults import (
    ALIGNMENTS,
    CHECKPOINT_EVERY,
    CONSTRAINT_PROFILE,
    CONSTRAINT_PROFILES,
    CONSTRAINTS,
    DECISION,
    DECISIONS,
    DRAWING_RESOLUTION_MM,
    FEASIBILITY_STARTS,
    GENERATIONS,
    OBJECTIVES,
    OPTIMIZATION_MODES,
    POPULATION,
    RESTARTS,
    TOLERANCE_DEG,
    TOLERANCE_MM,
    WEIGHTS,
)
from hardpoint.errors import InputError

if TYPE_CHECKING:
    from hardpoint.optim.build_ready_report import BuildReadySummary
    from hardpoint.optim.nsga2 import GenerationRecord
    from hardpoint.optim.optimize import OptimizationResult
    from hardpoint.pipeline.optimize import OptimizeRun
    from hardpoint.pipeline.options import OptimizeOptions

DEFAULT_OUT = "out/optimize"


def _compliance_check(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The joints of the compliance responses: the preset's stated assumptions, or the
    corner file's own stiffness (rigid where it gives none)."""
    from hardpoint.io.joints_file import joints_rule
    from hardpoint.pipeline.options import ComplianceCheck

    return ComplianceCheck(joints_rule(str(args.file) if args.file else None, args.preset))


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "optimize", help="NSGA-II hardpoint optimisation for small camber and toe change",
        description="Search the hardpoints with NSGA-II (pymoo) for small camber change "
                    "f1 = Cx - Cs and toe change f2 = Tx - Ts over the stroke, under the "
                    "alignment constraints of docs/method.md and +/- half-ranges on each "
                    "coordinate; pick the compromise design (by default the least weighted "
                    "sum f1 + 1.5 f2 in degrees over the feasible Pareto set; --decision "
                    "scaled normalises the objectives first), re-simulate it exactly, deliver "
                    "the build-ready design (it meets the constraints when built to the "
                    "tolerances and aligned, rounded to the drawing grid), and compare "
                    "camber, toe and tyre wear work before and after. "
                    "Ctrl-C stops after the current generation and keeps the best designs; "
                    "--resume continues a run.")
    add_corner_args(p)
    p.add_argument("--mode", choices=OPTIMIZATION_MODES, default="exact",
                   help="exact: every individual through the kinematics (default); surrogate: "
                        "second-order response surfaces, Pareto designs re-simulated exactly")
    p.add_argument("--variables", default="selected", metavar="selected|all|published|LIST",
                   help="design variables (default selected: --selection FILE, or the DOE "
                        "selection run here)")
    p.add_argument("--selection", type=Path, metavar="FILE",
                   help="selection.json of 'hardpoint sensitivity' (for --variables selected)")
    add_threshold_arg(p, "when the DOE selection is run here")
    add_space_args(p)
    p.add_argument("--surrogate", type=Path, metavar="FILE",
                   help="surfaces.json of 'hardpoint fit' (surrogate mode; default: fit the "
                        "surfaces here on the variables)")
    p.add_argument("--profile", choices=tuple(CONSTRAINT_PROFILES), default=CONSTRAINT_PROFILE,
                   help="constraint set: paper (the source study's, set for the lunar rover), "
                        "paper+guards (also caster and KPI range, trail, scrub radius and "
                        "wheel recession over the whole stroke; default) or relative+guards "
                        "(for another corner: camber, half-track and caster windows around "
                        "this corner's own values, with the same guards)")
    add_constraint_args(p, change="change a constraint's bounds, e.g. Cs=-4.5:-3 or Tx-Ts=0: "
                        "(NAME=: removes it; a new response expression adds one)",
                        remove=f"remove a constraint ({', '.join(CONSTRAINTS)})")
    p.add_argument("--objectives", default=",".join(OBJECTIVES), metavar="F1,F2,...",
                   help="objectives to minimise, response expressions separated by commas, "
                        "e.g. W (the wear work) or Cx-Cs,Tx-Ts,W "
                        f"(default {','.join(OBJECTIVES)}: camber and toe change)")
    p.add_argument("--weights", default=None, metavar="W1,W2,...",
                   help="decision weights of the objectives (default 1,1.5 for camber and "
                        "toe change, 1 each for other objectives)")
    p.add_argument("--decision", choices=DECISIONS, default=DECISION,
                   help="literal: the weights on the objectives in their own units (deg; "
                        "default); scaled: each objective divided by its baseline-to-floor "
                        "distance first")
    p.add_argument("--thermal", action="store_true",
                   help="the constraints must hold at the cold and hot temperatures of the "
                        "corner's [materials] too (aligned at the reference temperature, not "
                        "re-aligned; exact mode; the build-ready stage is skipped)")
    p.add_argument("--no-build-ready", action="store_true",
                   help="deliver the on-paper optimum as chosen.toml (default: the "
                        "build-ready design, whose built corners meet every constraint with "
                        "--min-yield; the on-paper optimum is then nominal.toml)")
    p.add_argument("--drawing-resolution-mm", type=float, default=DRAWING_RESOLUTION_MM,
                   metavar="MM", help="grid of the delivered coordinates (default "
                                      f"{DRAWING_RESOLUTION_MM:g} mm)")
    p.add_argument("--alignment", choices=ALIGNMENTS, default="aligned",
                   help="built corners aligned after assembly (static camber by a shim, toe "
                        "by the tie rod; default) or as built, unadjusted")
    p.add_argument("--population", "--pop", type=int, default=POPULATION, metavar="N",
                   help=f"population size (default {POPULATION})")
    p.add_argument("--generations", "--gen", type=int, default=GENERATIONS, metavar="N",
                   help=f"generations (default {GENERATIONS})")
    add_seed_arg(p)
    p.add_argument("--restarts", type=int, default=RESTARTS, metavar="N",
                   help="independent NSGA-II runs (seeds SEED, SEED+1, ...) whose fronts are "
                        f"merged (default {RESTARTS})")
    p.add_argument("--feasibility-starts", type=int, default=FEASIBILITY_STARTS, metavar="N",
                   help="starts of the feasibility stage before NSGA-II (0 skips it; default "
                        f"{FEASIBILITY_STARTS})")
    p.add_argument("--tolerance-deg", type=float, default=TOLERANCE_DEG, metavar="DEG",
                   help=f"an angle this far outside a bound still meets it (default "
                        f"{TOLERANCE_DEG:g})")
    p.add_argument("--tolerance-mm", type=float, default=TOLERANCE_MM, metavar="MM",
                   help=f"a length this far outside a bound still meets it (default "
                        f"{TOLERANCE_MM:g})")
    p.add_argument("--checkpoint-every", type=int, default=CHECKPOINT_EVERY, metavar="N",
                   help=f"write DIR/checkpoint.npz every N generations (default "
                        f"{CHECKPOINT_EVERY})")
    p.add_argument("--resume", type=Path, metavar="DIR",
                   help="continue the run checkpointed in DIR (same corner and options)")
    p.add_argument("--trust-checkpoint", action="store_true",
                   help="with --resume: read DIR/checkpoint.pkl, the pickle checkpoint of an "
                        "older hardpoint (refused otherwise: unpickling runs code; only for "
                        "a file you wrote); the next checkpoint is written as checkpoint.npz")
    add_travel_arg(p)
    add_force_arg(p)
    p.add_argument("--out", type=Path, metavar="DIR", default=None,
                   help=f"output folder (default: the --resume folder, else {DEFAULT_OUT})")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_robust_args(p)
    p.set_defaults(func=run)


def _weights(text: str | None, objectives: tuple[str, ...]) -> tuple[float, ...]:
    """Decision weights: as given, or (1, 1.5) for the default objectives and 1 each
    otherwise."""
    if text is None:
        return WEIGHTS if objectives == OBJECTIVES else (1.0,) * len(objectives)
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != len(objectives) or not all(math.isfinite(v) and v >= 0.0
                                                 for v in values) or sum(values) == 0.0:
        raise InputError("command line", "--weights", text,
                         f"expected {len(objectives)} non-negative numbers, not all zero, one "
                         "per objective, e.g. 1,1.5")
    return values


def _objectives(text: str) -> tuple[str, ...]:
    """``"Cx-Cs,Tx-Ts"`` -> ``("Cx - Cs", "Tx - Ts")``: checked, spaced as in the defaults."""
    from hardpoint.optim.constraints import parse_expression

    items = [t for t in text.split(",") if t.strip()]
    if not items:
        raise InputError("command line", "--objectives", text,
                         "expected response expressions F1,F2,..., e.g. Cx-Cs,Tx-Ts or W")
    out = []
    for item in items:
        parse_expression(item, "command line --objectives")
        spaced = re.sub(r"\s*([+-])\s*", r" \1 ", item).strip()
        out.append("-" + spaced[2:] if spaced.startswith("- ") else spaced)
    return tuple(out)


class _Bar:
    """Progress over generations on stderr: a bar with the time left on a terminal, else
    plain lines at least every 5 s (:class:`hardpoint.cli.progress.Reporter`)."""

    def __init__(self, total: int, enabled: bool) -> None:
        from hardpoint.cli.progress import Reporter

        self.progress = Reporter("NSGA-II", total, enabled=enabled)

    def __call__(self, record: GenerationRecord) -> None:
        self.progress.update(record.generation, generation_status(record))


def generation_status(record: GenerationRecord) -> str:
    """The state of an NSGA-II run in a few words: feasible designs and best objectives."""
    if record.n_feasible:
        best = " ".join(f"f{j + 1} {v:.3f}" for j, v in enumerate(record.best_f))
        return f"feasible {record.n_feasible}, best {best}"
    return f"no feasible yet, violation {record.min_cv:.3g}"


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.common import corner_from_args, space_from_args, travel_from_args
    from hardpoint.optim.build_ready import BuildReadySettings
    from hardpoint.optim.constraints import Slack, profile
    from hardpoint.pipeline import OptimizeOptions, run_optimize

    corner = corner_from_args(args)
    baseline = None
    if "relative" in CONSTRAINT_PROFILES.get(args.profile, ()):
        from hardpoint.optim.constraints import baseline_values

        baseline = baseline_values(corner, travel_from_args(args).samples_mm())
    constraints = constraints_from_args(args, profile(args.profile, baseline=baseline))
    if baseline is None and not (args.preset or "").lower().startswith("lunar-rover"):
        from hardpoint.io.study_file import foreign_windows_note, kept_paper_windows

        kept = kept_paper_windows(constraints)
        if kept:
            print(foreign_windows_note(kept, command_line=True))
    objectives = _objectives(args.objectives)
    tolerance = Slack(deg=args.tolerance_deg, mm=args.tolerance_mm)
    options = OptimizeOptions(
        mode=args.mode, variables=args.variables, selection_file=args.selection,
        threshold_pct=args.threshold, space=space_from_args(args),
        surrogate_file=args.surrogate, constraints=constraints,
        objectives=objectives, weights=_weights(args.weights, objectives),
        population=args.population, generations=args.generations, seed=args.seed,
        checkpoint_every=args.checkpoint_every, resume=args.resume is not None,
        trust_checkpoint=args.trust_checkpoint,
        travel=travel_from_args(args), restarts=args.restarts,
        feasibility_starts=args.feasibility_starts, tolerance=tolerance,
        robust=robust_settings_from_args(args), decision=args.decision, thermal=args.thermal,
        compliance=_compliance_check(args),
        build_ready=None if args.no_build_ready or args.robust else BuildReadySettings(
            min_yield=args.min_yield, drawing_resolution_mm=args.drawing_resolution_mm,
            alignment=args.alignment, seed=args.seed))
    out: Path = args.out if args.out is not None else (args.resume or Path(DEFAULT_OUT))
    bar = _Bar(options.generations * options.restarts, enabled=not args.no_progress)
    executor = None
    if options.robust is not None:
        from hardpoint.cli.executor_args import executor_from_args

        executor = executor_from_args(args)
    try:
        with bar.progress:
            done = run_optimize(corner, options, out, log=print, on_generation=bar,
                                executor=executor)
    finally:
        if executor is not None:
            executor.close()
    show(done, options)
    return 130 if done.result.interrupted else 0  # 130: interrupted (Ctrl-C), resumable


def search_lines(result: OptimizationResult) -> list[str]:
    """What the feasibility stage found, what it changed and, when nothing is feasible,
    the checked next steps."""
    lines = []
    feas = result.feasibility
    if feas is not None:
        if feas.feasible:
            lines.append(f"feasibility stage: feasible (largest normalised constraint "
                         f"{feas.best_max_g:+.4g}; {feas.starts} starts, {feas.evaluations} "
                         f"designs, {feas.elapsed_s:.1f} s)")
        else:
            lines.append(f"feasibility stage: NO design meets every constraint (best largest "
                         f"normalised constraint {feas.best_max_g:+.4g} after {feas.starts} "
                         f"starts); binding together: {', '.join(feas.binding)}")
            if feas.on_bound:
                lines.append(f"  variables on a bound there: {', '.join(feas.on_bound)}")
    for note in result.notes:
        lines.append(f"note: {note}")
    if result.next_steps:
        lines.append("next steps (each checked by re-running the feasibility stage):")
        for step in result.next_steps[:5]:
            verdict = "feasible" if step.feasible else "still infeasible"
            lines.append(f"  {step.text}: {verdict} (largest g {step.best_max_g:+.4g})")
    return lines


def build_ready_lines(br: BuildReadySummary) -> list[str]:
    """The build-ready design beside the on-paper optimum: objectives, wear, yield, the
    constraints near their limits and the tolerances to tighten."""
    from hardpoint.optim.build_ready_report import NEAR_BOX_MM, tightening_text

    b, n, d = (br.designs[k] for k in ("baseline", "nominal", "delivered"))
    lines = [br.headline()]
    width = max(len(k) for k in (*d.objectives, "wear work W, N·mm"))
    lines.append(f"{'':<{width}}  {'baseline':>10}  {'on paper':>10}  {'delivered':>10}")
    for key in d.objectives:
        lines.append(f"{key:<{width}}  {b.objectives[key]:>10.4f}  {n.objectives[key]:>10.4f}  "
                     f"{d.objectives[key]:>10.4f}")
    for label, key in (("wear work W, N·mm", "W"), ("recession, mm", "recession_range_mm")):
        vals = [x.responses.get(key) for x in (b, n, d)]
        lines.append(f"{label:<{width}}  " + "  ".join(
            f"{'n/a' if v is None else f'{v:.2f}':>10}" for v in vals))
    lines.append(f"{'yield, %':<{width}}  " + "  ".join(
        f"{100 * x.yield_value:>10.2f}" for x in (b, n, d)))
    near_n = n.near_limits(br.sigma)
    near_d = d.near_limits(br.sigma)
    lines.append(f"within 1 sigma of a limit: on paper {len(near_n)} "
                 f"({', '.join(near_n) or 'none'}), delivered {len(near_d)} "
                 f"({', '.join(near_d) or 'none'}); within {NEAR_BOX_MM:g} mm of the box: on paper "
                 f"{len(n.on_bound)}, delivered {len(d.on_bound)} of {len(br.variables)} "
                 "coordinates")
    cost = br.margin_cost()
    shift = f"k = {br.k:.2f} sigma" if br.met else "no shift met the target"
    lines.append("the margin cost: " + ", ".join(f"{k} {v:+.4f}" for k, v in cost.items())
                 + f" deg against the on-paper optimum ({shift})")
    for note in br.notes:
        lines.append(f"note: {note}")
    lines += [tightening_text(t) for t in br.tightenings]
    return lines


def show(done: OptimizeRun, options: OptimizeOptions) -> None:
    """Print the outcome of :func:`hardpoint.pipeline.run_optimize`."""
    from hardpoint.cli.wear import comparison_table

    result, summary = done.result, done.summary
    out = done.files[0].parent
    if result.interrupted:
        print(f"stopped after {result.generations} of {options.generations} generations; continue "
              f"with --resume {out}")
    for line in search_lines(result):
        print(line)
    print(("" if result.any_feasible else "NO FEASIBLE DESIGN: ") + result.message)
    if not result.any_feasible and not result.next_steps:
        hints = ["--mode exact"] if options.mode == "surrogate" else []
        if done.space.n_variables < 24:
            hints.append("--variables all")
        hints += ["wider --half-range-mm", "looser --constraint bounds", "more --generations"]
        print(f"  (try {', '.join(hints)})")
    floors = result.floors
    for j, text in enumerate(result.objectives):
        f = summary.objectives[f"f{j + 1}"]
        unit = f.definition.rsplit(", ", 1)[-1]
        floor = floors.get(text)
        limit = "" if floor is None else f"; the constraints allow no less than {floor:g}"
        print(f"f{j + 1} = {text}: {f.before:.4f} -> {f.after:.4f} {unit} "
              f"(change {pct_text(f.change_pct)}{limit})")
    print(f"camber range over the stroke: {summary.camber.before_deg:.4f} -> "
          f"{summary.camber.after_deg:.4f} deg; toe range: {summary.toe.before_deg:.4f} -> "
          f"{summary.toe.after_deg:.4f} deg")
    width = max(len(text) for text in summary.constraint_definitions)
    lines = [f"{'constraint':<{width}}  {'baseline':>10}  {'chosen':>10}  {'margin':>11}  met"]
    for text, rb, rc in zip(summary.constraint_definitions, summary.constraints_baseline,
                            summary.constraints_chosen, strict=True):
        b = float("nan") if rb.value is None else rb.value
        c = float("nan") if rc.value is None else rc.value
        m = float("nan") if rc.margin is None else rc.margin
        lines.append(f"{text:<{width}}  {b:>10.4f}  {c:>10.4f}  {m:>+11.6f}  "
                     f"{'yes' if rc.satisfied else 'NO'}")
    facts = summary.search
    if facts is not None:
        worst = facts.worst_margin
        margin = float("nan") if worst.margin is None else worst.margin
        lines.append(f"worst margin: {worst.name} {margin:+.6g} "
                     f"{worst.unit} (met within {result.tolerance.deg:g} deg / "
                     f"{result.tolerance.mm:g} mm)")
        if facts.on_bound:
            lines.append(f"on a bound: {', '.join(b.to_text() for b in facts.on_bound)}")
    print("\n".join(lines))
    if done.build_ready is not None:
        print("\n".join(build_ready_lines(done.build_ready)))
    elif options.build_ready is None and options.robust is None:
        print("build-ready stage off (build_ready = false, --no-build-ready): chosen.toml is "
              "the on-paper optimum; "
              "check its yield with hardpoint tolerance")
    if result.surrogate_error is not None:
        print("surrogate - exact over the Pareto designs (max |error|, rms):")
        for r, e in result.surrogate_error.items():
            print(f"  {r:<4} {e.max_abs:10.4g} {e.rms:10.4g} {'mm' if r == 'Sm' else 'deg'}")
    print(comparison_table(done.wear, head="wear work per contact passage, N·mm"))
    robust = [p for p in done.files if p.name == "robust.json"]
    if robust and options.robust is not None:
        print("\n".join(robust_lines(options.robust, robust[0])))
    print(f"wrote {', '.join(str(path) for path in done.files)}")
