"""Arguments and helpers shared by the sub-commands (argument text -> typed options)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from hardpoint.defaults import HALF_RANGE_MM, TRAVEL_TEXT
from hardpoint.errors import InputError
from hardpoint.names import CORNER_FORMATS, PRESETS

if TYPE_CHECKING:
    import numpy as np

    from hardpoint.corner import Corner
    from hardpoint.optim.constraints import ConstraintSet
    from hardpoint.pipeline.options import SpaceOptions
    from hardpoint.travel import Travel

DEFAULT_TRAVEL = TRAVEL_TEXT


def add_corner_args(parser: argparse.ArgumentParser, *, required: bool = True,
                    format_flag: str = "--format") -> None:
    """Add ``FILE`` and ``--preset NAME`` (exactly one of them), and how to read FILE:
    ``--format`` (``format_flag``), ``--side`` and ``--vehicle``."""
    parser.add_argument("file", nargs="?", metavar="FILE",
                        help="corner file: .toml, ADAMS/Car .sub/.asy, Chrono .json, .csv, .xlsx")
    parser.add_argument("--preset", metavar="NAME",
                        help=f"built-in corner instead of FILE: {', '.join(PRESETS)}")
    add_corner_format_args(parser, format_flag)
    parser.set_defaults(_corner_required=required)


def add_corner_format_args(parser: argparse.ArgumentParser, format_flag: str = "--format",
                           vehicle: bool = True) -> None:
    """Add ``--format FMT``, ``--side left|right`` and ``--vehicle FILE`` for reading a
    corner file of another tool (see :mod:`hardpoint.io`)."""
    parser.add_argument(format_flag, dest="corner_format", choices=tuple(CORNER_FORMATS),
                        help="format of FILE (default: from its extension)")
    parser.add_argument("--side", choices=("left", "right"),
                        help="corner to take from a file with both sides (the right corner is "
                             "mirrored into the left one)")
    parser.add_argument("--skip-check", dest="skip_check", action="append", default=[],
                        choices=("frame", "size"), metavar="CHECK",
                        help="switch off a plausibility check (frame or size) for an unusual "
                             "design; repeatable (see docs/limits.md)")
    if vehicle:
        parser.add_argument("--vehicle", metavar="FILE", type=Path,
                            help="corner file whose wheel, vehicle and tyre data fill what FILE "
                                 "lacks (ADAMS, Chrono, tables)")


def read_corner_arg(path: str | Path, args: argparse.Namespace,
                    defaults: Corner | None = None) -> Corner:
    """Read the corner file ``path`` as the arguments say; print the reader's notes."""
    from hardpoint.io import import_corner

    if defaults is None and getattr(args, "vehicle", None) is not None:
        defaults = import_corner(args.vehicle).corner
    imported = import_corner(path, format=getattr(args, "corner_format", None),
                             side=getattr(args, "side", None), defaults=defaults,
                             units=getattr(args, "units", None),
                             skip_checks=tuple(getattr(args, "skip_check", None) or ()))
    for note in imported.notes:
        print(f"{path}: note: {note}", file=sys.stderr)
    args._defaulted = [n for n in imported.notes if "default" in n]  # for manifest.json
    check_corner(imported.corner, str(path))
    return imported.corner


def check_corner(corner: Corner, source: str) -> None:
    """Check before any work that the brush model accepts the corner's tyre and vehicle
    data; its refusal names the corner file."""
    from hardpoint.tyre.model import TyreModel

    try:
        TyreModel.from_corner(corner)
    except InputError as exc:
        raise InputError(source, exc.key, exc.value, exc.problem) from None


def corner_from_args(args: argparse.Namespace) -> Corner:
    """Load the corner named by ``FILE`` or ``--preset``."""
    from hardpoint.io.corner_file import load_preset

    if args.file and args.preset:
        raise InputError("command line", "FILE/--preset", f"{args.file} / {args.preset}",
                         "give a corner file or a preset, not both")
    if args.preset:
        return load_preset(args.preset)
    if args.file:
        return read_corner_arg(args.file, args)
    raise InputError("command line", "FILE", None,
                     f"give a corner file or --preset NAME ({', '.join(PRESETS)})")


def add_out_arg(parser: argparse.ArgumentParser, default: str) -> None:
    """Add ``--out DIR``."""
    parser.add_argument("--out", metavar="DIR", type=Path, default=Path(default),
                        help=f"output folder (default: {default})")
    add_force_arg(parser)


def add_force_arg(parser: argparse.ArgumentParser) -> None:
    """Add ``--force``: write into a folder holding another command's output, or over an
    existing file (see :mod:`hardpoint.io.manifest`)."""
    parser.add_argument("--force", action="store_true",
                        help="write even where another command's output or an existing file "
                             "would be overwritten")


def add_travel_arg(parser: argparse.ArgumentParser) -> None:
    """Add ``--travel MIN:MAX:N`` (mm, mm, count)."""
    parser.add_argument("--travel", metavar="MIN:MAX:N", default=DEFAULT_TRAVEL,
                        help=f"wheel travel in mm, jounce positive (default {DEFAULT_TRAVEL})")


def add_seed_arg(parser: argparse.ArgumentParser, what: str = "random seed") -> None:
    """Add ``--seed N`` (default :data:`hardpoint.defaults.SEED`)."""
    from hardpoint.defaults import SEED

    parser.add_argument("--seed", type=int, default=SEED, help=f"{what} (default {SEED})")


def add_threshold_arg(parser: argparse.ArgumentParser, when: str = "") -> None:
    """Add ``--threshold PCT``, the sensitivity share that selects a variable; ``when`` says
    when it applies in this command (e.g. ``"when no --selection is given"``)."""
    from hardpoint.defaults import THRESHOLD_PCT

    parser.add_argument("--threshold", type=float, default=THRESHOLD_PCT, metavar="PCT",
                        help=f"selection threshold{' ' + when if when else ''}, %% "
                             f"(default {THRESHOLD_PCT:g})")


def add_batch_args(parser: argparse.ArgumentParser, out_default: str) -> None:
    """Add what every command that solves a batch of designs takes: ``--travel``, the
    executor (``--workers``/``--scheduler``) and ``--out DIR`` (with ``--force``)."""
    from hardpoint.cli.executor_args import add_executor_args

    add_travel_arg(parser)
    add_executor_args(parser)
    add_out_arg(parser, out_default)


def add_constraint_args(parser: argparse.ArgumentParser, *, change: str, remove: str) -> None:
    """Add ``--constraint NAME=LO:HI`` and ``--no-constraint NAME`` (both repeatable);
    ``change`` and ``remove`` say what each does in this command (their help)."""
    parser.add_argument("--constraint", action="append", default=[], metavar="NAME=LO:HI",
                        help=f"{change} (either side may be empty; repeatable)")
    parser.add_argument("--no-constraint", action="append", default=[], metavar="NAME",
                        help=f"{remove} (repeatable)")


def constraints_from_args(args: argparse.Namespace,
                          base: ConstraintSet | None = None) -> ConstraintSet:
    """``base`` (default: the SPEC constraints) with ``--constraint``/``--no-constraint``
    applied."""
    from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS, configured, parse_bounds

    return configured(DEFAULT_CONSTRAINTS if base is None else base,
                      bounds=[parse_bounds(item) for item in args.constraint],
                      remove=args.no_constraint)


def _min_max_n(spec: str, option: str, unit: str, example: str) -> tuple[float, float, int]:
    """The three numbers of ``"MIN:MAX:N"``; a text of another form is refused naming the
    option."""
    parts = spec.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        return float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise InputError("command line", option, spec,
                         f"expected MIN:MAX:N in {unit}, e.g. {example}") from None


def parse_range(spec: str, option: str, unit: str = "mm", example: str = "-120:120:241"
                ) -> np.ndarray:
    """Parse ``"MIN:MAX:N"`` (a range containing the design position 0) into
    ``np.linspace(MIN, MAX, N)``, with the bounds of :mod:`hardpoint.io.checks` on N."""
    import numpy as np

    from hardpoint.io.checks import check_sweep_memory, check_travel_points

    lo, hi, n = _min_max_n(spec, option, unit, example)
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi or n < 2:
        raise InputError("command line", option, spec, "need finite MIN < MAX and N >= 2")
    if not lo <= 0.0 <= hi:
        raise InputError("command line", option, spec,
                         f"the range must contain the design position (0 {unit})")
    check_travel_points(n, "command line", option)
    check_sweep_memory(1, n, "command line", option)
    return np.linspace(lo, hi, n)


def parse_travel(spec: str, source: str = "--travel") -> np.ndarray:
    """Parse ``"MIN:MAX:N"`` wheel travel into ``np.linspace(MIN, MAX, N)`` (mm), checked
    as a :class:`~hardpoint.travel.Travel`."""
    return parse_stroke(spec, source).samples_mm()


def parse_stroke(spec: str, source: str = "--travel") -> Travel:
    """The :class:`~hardpoint.travel.Travel` of ``"MIN:MAX:N"`` (mm): the text is parsed
    here, the stroke checked by :class:`~hardpoint.travel.Travel` (its refusal is told with
    the flag, :mod:`hardpoint.cli.flags`), then its memory estimate."""
    from hardpoint.errors import translated
    from hardpoint.io.checks import check_sweep_memory
    from hardpoint.travel import TRAVEL_SOURCE, Travel

    lo, hi, n = _min_max_n(spec, source, "mm", "-120:120:241")
    try:
        stroke = Travel(lo, hi, n)
    except InputError as exc:
        told = translated(exc, "command line", {(TRAVEL_SOURCE, exc.key): source})
        raise (told or exc) from None
    check_sweep_memory(1, n, "command line", source)
    return stroke


def travel_from_args(args: argparse.Namespace) -> Travel:
    """The :class:`Travel` of ``--travel MIN:MAX:N``."""
    return parse_stroke(args.travel)


def add_space_args(parser: argparse.ArgumentParser) -> None:
    """Add ``--half-range-mm MM`` and ``--half-range VAR=MM``."""
    parser.add_argument("--half-range-mm", type=float, default=HALF_RANGE_MM, metavar="MM",
                        help="half-range of every design variable: baseline ± MM "
                             f"(default {HALF_RANGE_MM:g})")
    parser.add_argument("--half-range", action="append", default=[], metavar="VAR=MM",
                        help="half-range of one variable, e.g. lca_outer.z=10 (repeatable)")


def space_from_args(args: argparse.Namespace) -> SpaceOptions:
    """The :class:`SpaceOptions` of ``--half-range-mm`` and ``--half-range``."""
    from hardpoint.pipeline.options import SpaceOptions

    given: dict[str, float] = {}
    for item in args.half_range:
        name, sep, value = item.partition("=")
        try:
            if not sep:
                raise ValueError
            given[name.strip()] = float(value)
        except ValueError:
            raise InputError("command line", "--half-range", item,
                             "expected VAR=MM, e.g. lca_outer.z=10") from None
    return SpaceOptions(args.half_range_mm, given)


def other_corner(spec: str, key: str = "--compare") -> Corner:
    """A second corner: a preset name or a corner file (the reader's notes are printed)."""
    from hardpoint.io import import_corner
    from hardpoint.io.corner_file import load_preset

    if spec in PRESETS:
        return load_preset(spec)
    if not Path(spec).exists():
        raise InputError("command line", key, spec,
                         f"neither a corner file nor a preset ({', '.join(PRESETS)})")
    imported = import_corner(spec)
    for note in imported.notes:  # defaulted data is said, as for FILE
        print(f"{spec}: note: {note}", file=sys.stderr)
    return imported.corner
