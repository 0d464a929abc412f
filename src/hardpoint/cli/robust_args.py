"""``hardpoint optimize --robust``: the arguments of a robust optimisation and its
``robust.json`` (see :mod:`hardpoint.optim.robust`). Kept apart from ``cli/optimize.py``
so that the optimiser's command stays as it is without ``--robust``."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.cli.executor_args import add_executor_args
from hardpoint.defaults import ROBUST_MIN_YIELD as DEFAULT_MIN_YIELD
from hardpoint.defaults import ROBUST_QUANTILE as DEFAULT_QUANTILE
from hardpoint.defaults import ROBUST_SAMPLES as DEFAULT_ROBUST_SAMPLES
from hardpoint.errors import InputError

if TYPE_CHECKING:
    from hardpoint.optim.robust import RobustSettings
    from hardpoint.optim.robust_report import RobustComparison


def add_robust_args(parser: argparse.ArgumentParser) -> None:
    """Add ``--robust`` and its options, and ``--workers``/``--scheduler``."""
    g = parser.add_argument_group("robust optimisation (designs judged as built, within "
                                  "their tolerances)")
    g.add_argument("--robust", action="store_true",
                   help="evaluate every individual over common random tolerance samples "
                        "(the corner file's [tolerances], or uniform ±0.5 mm) and optimise "
                        "a quantile of each objective, with a yield constraint")
    g.add_argument("--robust-samples", type=int, default=DEFAULT_ROBUST_SAMPLES, metavar="N",
                   help=f"tolerance samples per design (default {DEFAULT_ROBUST_SAMPLES})")
    g.add_argument("--robust-quantile", type=float, default=None, metavar="Q",
                   help=f"optimise this quantile of each objective (default "
                        f"{DEFAULT_QUANTILE:g})")
    g.add_argument("--robust-k-sigma", type=float, default=None, metavar="K",
                   help="optimise mean + K sigma of each objective instead of a quantile")
    g.add_argument("--min-yield", type=float, default=DEFAULT_MIN_YIELD, metavar="Y",
                   help="constraint: at least this share of the built corners meets every "
                        f"constraint (default {DEFAULT_MIN_YIELD:g}; 0 for none)")
    add_executor_args(g)  # type: ignore[arg-type]


def robust_settings_from_args(args: argparse.Namespace) -> RobustSettings | None:
    """The :class:`RobustSettings` of the command line (None without ``--robust``)."""
    from hardpoint.optim.robust import RobustSettings

    if not args.robust:
        if args.workers is not None or args.scheduler is not None:
            raise InputError("command line", "--workers/--scheduler",
                             args.workers or args.scheduler, "only used with --robust")
        return None
    quantile = args.robust_quantile
    if quantile is None and args.robust_k_sigma is None:
        quantile = DEFAULT_QUANTILE
    try:
        return RobustSettings(samples=args.robust_samples, quantile=quantile,
                              k_sigma=args.robust_k_sigma,
                              min_yield=None if args.min_yield == 0 else args.min_yield,
                              seed=args.seed)
    except InputError as exc:
        flag = {"samples": "--robust-samples", "quantile": "--robust-quantile",
                "k_sigma": "--robust-k-sigma", "quantile/k_sigma":
                "--robust-quantile/--robust-k-sigma", "min_yield": "--min-yield"}[exc.key]
        raise InputError("command line", flag, exc.value, exc.problem) from None


def robust_lines(settings: RobustSettings, path: Path) -> list[str]:
    """What the command prints about a robust run (``robust.json`` at ``path``, a
    :class:`~hardpoint.optim.robust_report.RobustComparison`)."""
    from hardpoint.optim.robust_report import RobustComparison

    doc = RobustComparison.load(path)
    return [f"robust: {settings.describe()} ({doc.executor})",
            *comparison_lines(doc, path)]


def comparison_lines(doc: RobustComparison, path: Path) -> list[str]:
    """What ``hardpoint study`` prints about its nominal-against-robust comparison: per
    design the objectives as drawn, their robust statistic and the yield as built."""
    lines = [f"as built: {doc.check_samples} fresh tolerance samples ({doc.tolerances}), "
             f"{doc.executor}"]
    for d in doc.designs:
        objectives = ", ".join(
            f"f{k + 1} {_g(a)} ({doc.statistic} {_g(b)})"
            for k, (a, b) in enumerate(zip(d.nominal_objectives, d.robust_objectives,
                                           strict=True)))
        y = d.yield_
        lines.append(f"  {d.label:<16} {objectives}; yield {100 * y.value:.1f} % "
                     f"[{100 * y.low:.1f}, {100 * y.high:.1f}]")
    lines.append(f"  wrote {path}")
    return lines


def _g(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.4f}"
