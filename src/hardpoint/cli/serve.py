"""``hardpoint serve``: edit a corner's hardpoints in the browser (a local web page)."""

from __future__ import annotations

import argparse
import socket
import sys

from hardpoint.cli.common import (
    add_constraint_args,
    add_corner_args,
    constraints_from_args,
    corner_from_args,
)
from hardpoint.errors import InputError
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
from hardpoint.serve.limits import is_loopback_host


def add_parser(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "serve", help="edit the hardpoints in a local web page with live curves and wear",
        description="Start a local web page showing the corner's hardpoint table, alignment "
                    "curves, 3-D view, constraints and tyre wear work, all updated on each "
                    "edit. Files are loaded and saved through the page (upload/download). "
                    "Binds to 127.0.0.1 unless --host is given.")
    add_corner_args(p)
    p.add_argument("--port", type=int, default=8050, help="TCP port (default 8050)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1, this machine only)")
    p.add_argument("--range-mm", type=float, default=20.0, metavar="MM",
                   help="how far an entry may move a coordinate from its baseline, mm "
                        "(default 20)")
    add_constraint_args(p, change="change or add a constraint shown with pass/fail and "
                        "margin, e.g. Cs=-4.5:-3 or a guard such as trail_min_mm=0:",
                        remove="leave out a constraint "
                        f"({', '.join(DEFAULT_CONSTRAINTS.names)})")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    corner = corner_from_args(args)
    if not 0 < args.port < 65536:
        raise InputError("command line", "--port", args.port, "must be 1 .. 65535")
    if not 0.0 < args.range_mm < 1e4:
        raise InputError("command line", "--range-mm", args.range_mm, "must be in (0, 10000)")
    if not is_loopback_host(args.host):
        print(f"hardpoint serve: warning: listening on {args.host}: anyone who can reach "
              "this machine on that network can use the page", file=sys.stderr)
    constraints = constraints_from_args(args)
    _check_can_listen(args.host, args.port)
    from hardpoint.serve.app import create_app  # Dash is imported only to serve
    from hardpoint.serve.app import run as serve_forever

    app = create_app(corner, range_mm=args.range_mm, constraints=constraints, host=args.host,
                     port=args.port)
    serve_forever(app, args.host, args.port)
    return 0


def _check_can_listen(host: str, port: int) -> None:
    """Fail with one line if ``host:port`` cannot be listened on (in use, not ours)."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise InputError("command line", "--host", host, f"unknown address ({exc.strerror})"
                         ) from None
    family, _, _, _, address = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        try:
            probe.bind(address)
        except OSError as exc:
            raise InputError("command line", "--host/--port", f"{host}:{port}",
                             f"cannot listen there: {exc.strerror}") from None
