"""``hardpoint tolerance``: Monte Carlo over the manufacturing tolerances of the hardpoints.

Every sample is a corner built with its hardpoints offset within their tolerances (the
corner file's ``[tolerances]`` table, or uniform ±0.5 mm on every coordinate), solved
exactly through the stroke. Writes into ``--out`` (default ``out/tolerance``):

* ``tolerance.csv``: one row per sample: the offsets (mm), every response, whether it
  assembles and meets every constraint, and why not;
* ``tolerance.json``: mean, standard deviation and percentiles of each response, the
  yield with its binomial confidence interval, the samples that cannot assemble, the
  contribution of each tolerance and the camber/toe bands at the ends of the stroke;
* ``bands.png``, ``histograms.png``, ``contributions.png``.

``--workers N`` / ``--scheduler ADDRESS`` run the samples on Dask; the files are the same,
bit for bit, as in-process.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.cli.common import (
    add_batch_args,
    add_constraint_args,
    add_corner_args,
    add_seed_arg,
    constraints_from_args,
    corner_from_args,
    parse_travel,
)
from hardpoint.cli.executor_args import executor_from_args
from hardpoint.defaults import (
    MANUFACTURING_TOLERANCE_MM,
    TOLERANCE_METHOD,
    TOLERANCE_METHODS,
    TOLERANCE_SAMPLER,
    TOLERANCE_SAMPLERS,
    TOLERANCE_SAMPLES,
)
from hardpoint.errors import InputError

if TYPE_CHECKING:  # the numerical libraries load when the command runs, not for --help
    import numpy as np

    from hardpoint.corner import Corner, Tolerances
    from hardpoint.doe.tolerance import ToleranceResult

OUTPUTS = ("tolerance.csv", "tolerance.json", "bands.png", "histograms.png",
           "contributions.png")


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "tolerance", help="Monte Carlo over the hardpoint manufacturing tolerances",
        description="Sample corners built within the hardpoint tolerances (the corner "
                    "file's [tolerances] table, or uniform ±0.5 mm on every coordinate), "
                    "solve each exactly through the stroke, and report the scatter of every "
                    "response, the yield (share meeting every constraint) with its "
                    "confidence interval, the bands of the camber and toe curves and which "
                    "tolerance matters most.")
    add_corner_args(p)
    p.add_argument("--samples", type=int, default=TOLERANCE_SAMPLES, metavar="N",
                   help=f"samples (default {TOLERANCE_SAMPLES}); with --method sobol the "
                        "Saltelli base sample, a power of two (N (d + 2) runs)")
    add_seed_arg(p)
    p.add_argument("--sampler", choices=TOLERANCE_SAMPLERS, default=TOLERANCE_SAMPLER,
                   help="unit-cube design: scrambled Sobol (default) or Latin hypercube")
    p.add_argument("--method", choices=TOLERANCE_METHODS, default=TOLERANCE_METHOD,
                   help="contributions: regression on the samples (default) or Sobol indices "
                        "(SALib, Saltelli design)")
    p.add_argument("--baseline", default=None, metavar="FILE|PRESET",
                   help="the corner the design was optimised from, a corner file or a "
                        "preset name: Km and the scrub guard are measured against it "
                        "(default: the file's [baseline] table, which optimize writes into "
                        "chosen.toml and nominal.toml; else the design itself)")
    p.add_argument("--alignment", choices=("aligned", "built"), default="aligned",
                   help="built corners aligned after assembly, static camber by a shim and "
                        "toe by the tie rod (default), or as built, unadjusted (the spin "
                        "axis turns with the knuckle)")
    p.add_argument("--tolerance-mm", type=float, default=None, metavar="MM",
                   help="uniform ±MM on every coordinate, instead of the file's [tolerances] "
                        f"(default when the file has none: {MANUFACTURING_TOLERANCE_MM:g})")
    add_constraint_args(p, change="change or add a constraint of the yield, e.g. Tx=1:2",
                        remove="leave a constraint out of the yield")
    add_batch_args(p, "out/tolerance")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def _reference(args: argparse.Namespace, corner: Corner) -> tuple[Corner, str]:
    """The baseline Km and the scrub guard are measured against, and a line saying which."""
    if args.baseline is not None:
        from hardpoint.io import read_corner
        from hardpoint.io.corner_file import is_preset, load_preset

        text = str(args.baseline)
        base = load_preset(text) if is_preset(text) else read_corner(text)
        return (corner.reference().with_points(base.points, name=base.name),
                f"Km and the scrub guard measured against {base.name} (--baseline {text})")
    if corner.baseline_points is not None:
        ref = corner.reference()
        return ref, (f"Km and the scrub guard measured against {ref.name}, the baseline "
                     "recorded in the file's [baseline] table")
    return corner, ("note: the file records no [baseline]; Km and the scrub guard are "
                    "measured against the design itself (give --baseline FILE|PRESET for the "
                    "corner it was optimised from)")


def _tolerances(args: argparse.Namespace, file_tolerances: Tolerances | None
                ) -> tuple[Tolerances, str]:
    from hardpoint.corner import Tolerances

    if args.tolerance_mm is not None:
        if not args.tolerance_mm > 0.0 or not math.isfinite(args.tolerance_mm):
            raise InputError("command line", "--tolerance-mm", args.tolerance_mm,
                             "must be a finite half-width > 0 mm")
        return Tolerances.uniform(args.tolerance_mm), f"uniform ±{args.tolerance_mm:g} mm " \
            "on every coordinate (--tolerance-mm)"
    if file_tolerances is not None:
        return file_tolerances, "the corner file's [tolerances] table"
    return Tolerances.uniform(MANUFACTURING_TOLERANCE_MM), \
        f"uniform ±{MANUFACTURING_TOLERANCE_MM:g} mm on every coordinate (default)"


def write_outputs(result: ToleranceResult, out: Path) -> None:
    """Write the CSV, JSON and figures of a study into the folder ``out``."""
    from hardpoint.io.files import write_csv, write_text
    from hardpoint.plotting import save
    from hardpoint.plotting.tolerance import band_figure, contribution_figure, histogram_figure

    out.mkdir(parents=True, exist_ok=True)
    # the shortest exact text of each float
    write_csv(out / "tolerance.csv", result.table(), float_format=None)
    write_text(out / "tolerance.json",
               json.dumps(result.summary(), indent=2, allow_nan=False) + "\n")
    save(band_figure(result), out / "bands.png")
    save(histogram_figure(result), out / "histograms.png")
    save(contribution_figure(result), out / "contributions.png")


def _band_line(result: ToleranceResult, band: np.ndarray, i: int, unit: str) -> str:
    from hardpoint.doe.tolerance import PERCENTILES

    ps = ", ".join(f"p{p:g} {band[k, i]:+.4f}" for k, p in enumerate(PERCENTILES))
    return f"{ps} {unit}"


def report(result: ToleranceResult) -> list[str]:
    """The lines printed after a study."""
    import numpy as np

    y = result.yield_
    lines = [
        f"yield: {100 * y.value:.2f} % ({y.passed} of {y.n} samples assemble and meet every "
        f"constraint), {100 * 0.95:.0f} % CI {100 * y.low:.2f} .. {100 * y.high:.2f} %",
    ]
    failing = [f"{n} {100 * v:.1f} %" for n, v in y.per_constraint.items() if v < 1.0]
    if failing:
        lines.append(f"  share meeting each constraint (those below 100 %): "
                     f"{', '.join(failing)}")
    lines.append(f"cannot assemble: {result.n_failed} of {result.n} samples"
                 + ("" if not result.n_failed else
                    f", e.g. {next(f for f in result.failure if f)}"))
    t = result.travel_mm
    for label, idx in (("rebound", int(np.argmin(t))), ("jounce", int(np.argmax(t)))):
        lines.append(f"toe at {t[idx]:+g} mm ({label}): nominal "
                     f"{result.nominal_toe_deg[idx]:+.4f}; "
                     + _band_line(result, result.toe_band_deg, idx, "deg"))
    for label, idx in (("rebound", int(np.argmin(t))), ("jounce", int(np.argmax(t)))):
        lines.append(f"camber at {t[idx]:+g} mm ({label}): nominal "
                     f"{result.nominal_camber_deg[idx]:+.4f}; "
                     + _band_line(result, result.camber_band_deg, idx, "deg"))
    lines.append("response  nominal      mean       std       p1      p99")
    for name, s in result.stats.items():
        lines.append(f"  {name:<4} {result.nominal[name]:9.4f} {s.mean:9.4f} {s.std:9.4f} "
                     f"{s.percentiles['p1']:8.4f} {s.percentiles['p99']:8.4f}")
    lines.append("largest contributions (share of variance):")
    for name in ("Cs", "Cx", "Ts", "Tx"):
        entry = result.contributions[name]
        top = sorted(entry["share_pct"].items(), key=lambda kv: -kv[1])[:3]
        r2 = entry.get("r_squared")
        fit = f" (linear R^2 {r2:.4f})" if r2 is not None else ""
        lines.append(f"  {name:<3}: {', '.join(f'{k} {v:.1f} %' for k, v in top)}{fit}")
    return lines


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.progress import Reporter
    from hardpoint.doe.tolerance import run_tolerance

    start = time.perf_counter()
    corner = corner_from_args(args)
    reference, reference_note = _reference(args, corner)
    tolerances, where = _tolerances(args, corner.tolerances)
    constraints = constraints_from_args(args)
    travel = parse_travel(args.travel)
    if args.samples < 2:
        raise InputError("command line", "--samples", args.samples, "must be >= 2")
    executor = executor_from_args(args)
    print(f"{corner.name}: tolerance Monte Carlo, {len(tolerances.coordinates)} toleranced "
          f"coordinates ({where}), {args.method} contributions, seed {args.seed}, "
          f"{executor.description}")
    print(f"  {reference_note}")
    print("  built corners " + ("aligned after assembly (static camber by a shim, toe by the "
                                "tie rod)" if args.alignment == "aligned" else
                                "as built, not aligned (--alignment built)"))
    try:
        with Reporter("samples", None, enabled=not args.no_progress) as bar:
            result = run_tolerance(corner, tolerances, n_samples=args.samples, seed=args.seed,
                                   sampler=args.sampler, method=args.method,
                                   constraints=constraints, travel_mm=travel,
                                   executor=executor,
                                   on_progress=lambda done, total: bar.update(done, total=total),
                                   reference=reference, alignment=args.alignment)
    finally:
        executor.close()
    write_outputs(result, args.out)
    for line in report(result):
        print(line)
    print(f"{result.n} samples in {result.elapsed_s:.1f} s "
          f"({1e3 * result.seconds_per_sample:.3f} ms per sample measured, chunks of "
          f"{result.chunk_size}); wrote {', '.join(str(args.out / n) for n in OUTPUTS)} "
          f"in {time.perf_counter() - start:.1f} s")
    return 0
