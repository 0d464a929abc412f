"""Progress that reaches the user whether or not the output is a terminal.

On a terminal (stderr is a TTY) a rich bar with the time remaining; otherwise plain lines
on stderr, at least every :data:`PLAIN_INTERVAL_S` seconds, so a piped or logged run never
goes silent.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:  # rich loads when a progress is shown, not for --help
    from rich.progress import Progress
    from rich.status import Status

PLAIN_INTERVAL_S = 5.0
"""Longest silence of the plain (non-terminal) progress, s."""


class _Plain:
    """Plain progress lines from a timer thread (every ``interval_s``) and on completion.

    A heartbeat (``total`` None) stays quiet while a counted progress is printing.
    """

    counted_active = 0

    def __init__(self, label: str, total: int | None, stream: TextIO, interval_s: float):
        self.label, self.total, self.stream, self.interval_s = label, total, stream, interval_s
        self.completed = 0
        self.status = ""
        self._counted = False
        self.started = time.perf_counter()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def line(self) -> str:
        elapsed = time.perf_counter() - self.started
        text = f"{self.label}: {elapsed:.0f} s"
        if self.total:
            text += f", {self.completed}/{self.total}"
            if self.completed:
                left = elapsed * (self.total - self.completed) / self.completed
                text += f", about {left:.0f} s left"
        return text + (f"; {self.status}" if self.status else "")

    def _emit(self) -> None:
        if self.total is None and _Plain.counted_active:
            return
        with self._lock:
            print(self.line(), file=self.stream, flush=True)

    def _run(self) -> None:
        while not self._stop.wait(self.interval_s):
            self._emit()

    def update(self, completed: int | None = None, status: str = "",
               total: int | None = None) -> None:
        with self._lock:
            if completed is not None:
                self.completed = completed
            if total is not None:
                self.total = total
            self.status = status

    def __enter__(self) -> _Plain:
        # a heartbeat is one not counted when it starts (a count learnt later still prints)
        self._counted = self.total is not None
        if self._counted:
            _Plain.counted_active += 1
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        if self._counted:
            _Plain.counted_active -= 1
        if self.total and self.completed >= self.total:
            self._emit()


class Reporter:
    """``update(completed, status)`` for a bar or for plain lines (see module docstring).

    Parameters
    ----------
    label : str
    total : int or None
        Steps to completion (None: elapsed time only).
    enabled : bool
        False shows nothing.
    terminal : bool, optional
        Force the choice (default: whether stderr is a TTY).
    stream : file, optional
        Where plain lines go (default stderr).
    interval_s : float
        Longest silence of the plain lines, s.
    """

    def __init__(self, label: str, total: int | None, *, enabled: bool = True,
                 terminal: bool | None = None, stream: TextIO | None = None,
                 interval_s: float = PLAIN_INTERVAL_S) -> None:
        self.enabled = enabled
        self.terminal = sys.stderr.isatty() if terminal is None else terminal
        self._bar: Progress | None = None
        self._plain: _Plain | None = None
        if not enabled:
            return
        if self.terminal:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self._bar = Progress(
                TextColumn(f"[bold]{label}"), BarColumn(), MofNCompleteColumn(),
                TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                TextColumn("left"), TimeRemainingColumn(),
                console=Console(stderr=True), transient=False)
            self._task = self._bar.add_task(label, total=total, status="")
        else:
            self._plain = _Plain(label, total, stream or sys.stderr, interval_s)

    def update(self, completed: int | None = None, status: str = "",
               total: int | None = None) -> None:
        """Say how far the work is (``total``: the number of steps, once it is known)."""
        if self._bar is not None:
            self._bar.update(self._task, completed=completed, status=status, total=total)
        elif self._plain is not None:
            self._plain.update(completed, status, total)

    def __enter__(self) -> Reporter:
        if self._bar is not None:
            self._bar.__enter__()
        elif self._plain is not None:
            self._plain.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.__exit__(None, None, None)
        elif self._plain is not None:
            self._plain.__exit__()


class Heartbeat:
    """Started and stopped by hand: while running, plain "still running" lines on stderr
    (at least every ``interval_s``) when stderr is not a TTY, else a rich spinner with the
    elapsed time."""

    def __init__(self, label: str, *, stream: TextIO | None = None,
                 interval_s: float = PLAIN_INTERVAL_S) -> None:
        self.terminal = sys.stderr.isatty() and stream is None
        self.label = label
        self._plain = None if self.terminal else _Plain(label, None, stream or sys.stderr,
                                                       interval_s)
        self._status: Status | None = None
        if self.terminal:
            from rich.console import Console

            self._status = Console(stderr=True).status(f"{label} …")

    def start(self) -> Heartbeat:
        if self._plain is not None:
            self._plain.__enter__()
        elif self._status is not None:
            self._status.start()
        return self

    def update(self, status: str) -> None:
        """Say what the work is at (e.g. the generation and the best objectives)."""
        if self._plain is not None:
            self._plain.status = status
        elif self._status is not None:
            self._status.update(f"{self.label} … {status}")

    def stop(self) -> None:
        if self._plain is not None:
            self._plain.__exit__()
        elif self._status is not None:
            self._status.stop()


@contextmanager
def heartbeat(label: str, *, stream: TextIO | None = None,
              interval_s: float = PLAIN_INTERVAL_S) -> Iterator[None]:
    """Plain "still running" lines while the body runs, only when stderr is not a TTY."""
    if sys.stderr.isatty() and stream is None:
        yield
        return
    with _Plain(label, None, stream or sys.stderr, interval_s):
        yield
