"""``hardpoint wear``: brush-model tyre wear work along the stroke, and before/after tables."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from hardpoint.change import pct_text
from hardpoint.cli.common import add_corner_args, add_out_arg, add_travel_arg
from hardpoint.defaults import CAMBER_MODE, CAMBER_MODES
from hardpoint.names import PRESETS

if TYPE_CHECKING:
    from hardpoint.pipeline.wear import WearRun
    from hardpoint.tyre.wear import SweepWear, WearComparison

def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "wear", help="tyre wear work from camber and toe along the stroke (brush model)",
        description="Solve the corner through its stroke, turn camber and toe into brush-model "
                    "wear work per contact passage (N·mm) and write wear.csv, wear.json and "
                    "the effect-of-camber, effect-of-toe and along-the-stroke plots. "
                    "--compare adds a second corner (same tyre parameters) and prints the "
                    "before/after table; change = 100 (1 - after/before), + = less wear.")
    add_corner_args(p)
    p.add_argument("--camber-mode", choices=CAMBER_MODES, default=CAMBER_MODE,
                   help="camber route: parts (toe part + equivalent-slip camber part, "
                        "default), signed (alpha = toe - k_gamma camber) or spin "
                        "(exact camber spin)")
    p.add_argument("--compare", metavar="OTHER",
                   help=f"second corner: a corner file or a preset ({', '.join(PRESETS)})")
    add_travel_arg(p)
    add_out_arg(p, "out/wear")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.common import corner_from_args, other_corner, travel_from_args
    from hardpoint.pipeline import WearOptions, run_wear

    corner = corner_from_args(args)
    options = WearOptions(travel=travel_from_args(args), camber_mode=args.camber_mode)
    other = other_corner(args.compare) if args.compare is not None else None
    show(run_wear(corner, options, args.out, other=other))
    return 0


def _summary_table(results: list[SweepWear]) -> str:
    from hardpoint.tyre.wear import SUMMARY_FIGURES

    width = max(len(desc) for _, desc in SUMMARY_FIGURES)
    cols = [max(len(r.name), 12) for r in results]
    lines = [f"{'wear work per contact passage, N·mm':<{width}}" + "".join(
        f"  {r.name:>{w}}" for r, w in zip(results, cols, strict=True))]
    for figure, desc in SUMMARY_FIGURES:
        lines.append(f"{desc:<{width}}" + "".join(
            f"  {float(getattr(r.summary, figure)):>{w}.6g}"
            for r, w in zip(results, cols, strict=True)))
    return "\n".join(lines)


def comparison_table(comp: WearComparison, head: str | None = None) -> str:
    """The before/after table of a wear comparison (shared with ``hardpoint optimize``)."""
    from hardpoint.tyre.wear import SUMMARY_FIGURES

    width = max(len(desc) for _, desc in SUMMARY_FIGURES)
    b, a = comp.before.name, comp.after.name
    wb, wa = max(len(b), 12), max(len(a), 12)
    if head is None:
        lines = [f"{'before / after, N·mm':<{width}}  {b:>{wb}}  {a:>{wa}}  {'change':>16}"]
    else:
        wb = wa = 12
        lines = [f"{head:<{width}}  {'before':>12}  {'after':>12}  {'change':>16}"]
    for (_, desc), row in zip(SUMMARY_FIGURES, comp.rows, strict=True):
        lines.append(f"{desc:<{width}}  {row.before_nmm:>{wb}.6g}  {row.after_nmm:>{wa}.6g}  "
                     f"{pct_text(row.change_pct, 2):>16}")
    lines.append("change = 100 (after/before - 1): negative = less wear after")
    return "\n".join(lines)


def show(done: WearRun) -> None:
    """Print the outcome of :func:`hardpoint.pipeline.run_wear`."""
    result, comparison, tyre = done.wear, done.comparison, done.tyre
    t = result.travel_mm
    print(f"{result.name}: wear work, {result.mode} mode, travel {t[0]:+.1f} .. "
          f"{t[-1]:+.1f} mm, {t.size} points, Fz = {tyre.nominal_load_n:.6g} N")
    print(_summary_table([result]) if comparison is None else comparison_table(comparison))
    print("assumptions:")
    for line in tyre.assumptions:
        print(f"  - {line}")
    for note in done.notes:
        print(note)
    print(f"wrote {', '.join(str(path) for path in done.files)}")
