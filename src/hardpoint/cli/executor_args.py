"""``--workers N`` and ``--scheduler ADDRESS``: where a command's batches run (shared by the
sub-commands that evaluate many designs; see :mod:`hardpoint.executor`)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from hardpoint.errors import InputError

if TYPE_CHECKING:
    from hardpoint.executor import DaskExecutor, InProcessExecutor


def add_executor_args(parser: argparse.ArgumentParser) -> None:
    """Add ``--workers N`` and ``--scheduler ADDRESS`` (at most one of them)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=None, metavar="N",
                       help="start a Dask LocalCluster of N worker processes on this machine "
                            "(default: run in this process)")
    group.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="use an existing Dask cluster, e.g. tcp://host:8786 "
                            "(started with `dask scheduler` and `dask worker ADDRESS`)")


def executor_from_args(args: argparse.Namespace) -> InProcessExecutor | DaskExecutor:
    """The executor the arguments ask for (close it when done)."""
    from hardpoint.executor import make_executor
    from hardpoint.io.checks import check_workers

    if args.workers is not None and args.workers < 1:
        raise InputError("command line", "--workers", args.workers, "must be >= 1")
    if args.workers is not None:
        check_workers(args.workers)  # at most MAX_WORKERS_PER_CORE x the cores
    return make_executor(args.workers, args.scheduler)
