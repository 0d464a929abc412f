"""``hardpoint report DIR``: render the report of a finished study again from its folder
(:func:`hardpoint.report.study_report.read_study`, the one reader of a study folder; the
same page the study wrote)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "report", help="render the HTML report of a finished study folder again",
        description="Read the files a finished `hardpoint study` wrote into DIR (study.json, "
                    "baseline.toml and the stages' documents), sweep its designs exactly and "
                    "write DIR/report.html and DIR/report/*.png: the same report the study "
                    "wrote.")
    p.add_argument("folder", metavar="DIR", type=Path, help="the study's --out folder")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from hardpoint.cli.flags import COMMAND_LINE
    from hardpoint.errors import InputError, translated
    from hardpoint.io.checks import OUTPUT
    from hardpoint.io.lock import lock_folder
    from hardpoint.report.study_report import outcome_lines, read_study, write_report

    folder: Path = args.folder
    if not folder.is_dir():
        read_study(folder)  # names what is missing
    # one run per folder: neither a study still writing there nor a second report
    try:
        lock = lock_folder(folder, "report", key="DIR")
    except InputError as exc:
        raise translated(exc, COMMAND_LINE, {(OUTPUT, "DIR"): "DIR"}) or exc from None
    with lock:
        outcome = read_study(folder)
        path = write_report(outcome)
    for line in outcome_lines(outcome, path):
        print(line)
    return 0
