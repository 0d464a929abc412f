"""Render and write figures in background processes while the computation goes on.

A study writes about fifty PNG files. Drawing them (text layout, rasterising, PNG encoding)
costs more CPU time than the kinematics, and the computation leaves one of two cores idle
for much of the run (pymoo's bookkeeping, the report's plotly figures). Inside
``with FigurePool(workers):`` :func:`hardpoint.plotting.save` does not draw: it pickles the
finished :class:`~matplotlib.figure.Figure` (a few ms) and a worker process unpickles and
writes it, atomically, exactly as an inline save would (the same bytes). Leaving the block
waits for every figure; :meth:`FigurePool.wait` does so earlier (a report waits before it
embeds the PNGs). A worker's warnings are raised again in the calling process and its
errors name the file. If a worker process dies, the figures it had not written are drawn
in the calling process instead: no figure is lost. When the block ends with an error or
an interruption, the figures queued so far are still written.

The workers run at a lower scheduling priority (``nice``), so that the computation keeps
the cores whenever it can use them and the drawing fills the idle time. They are forked
from a fork server that has imported matplotlib and the plotting modules once
(:data:`PRELOAD`; spawned interpreters on other systems than Linux), and a thread
of the pool hands them their jobs, so that saving a figure never waits for a worker to
start.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import pkgutil
import signal
import sys
import time
import warnings
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any

from matplotlib.figure import Figure

from hardpoint.blas import use_one_blas_thread
from hardpoint.errors import HardpointError

Drawing = Figure | tuple[Callable[..., Figure], tuple[Any, ...], dict[str, Any]]
"""A finished Figure, or ``(draw, args, kwargs)`` to build it with."""

_ACTIVE: list[FigurePool] = []


def active() -> FigurePool | None:
    """The innermost open pool, or None (figures are then drawn where they are saved)."""
    return _ACTIVE[-1] if _ACTIVE else None


def exists(path: str | os.PathLike[str]) -> bool:
    """True if ``path`` is a file, or a figure an open pool is writing to it."""
    pool = active()
    return Path(path).is_file() or (pool is not None and pool.pending(path))


def wait() -> None:
    """Wait for every figure of the open pool (nothing to do without one)."""
    pool = active()
    if pool is not None:
        pool.wait()


def write(job: Drawing, path: str | os.PathLike[str], dpi: int) -> None:
    """Write a Figure, or ``(draw, args, kwargs)``, to ``path``: through the open pool, or
    here and now when there is none."""
    pool = active()
    if pool is None:
        _save_here(job, path, dpi)
    else:
        pool.submit(job, path, dpi)


def _save_here(job: Drawing, path: str | os.PathLike[str], dpi: int) -> None:
    from hardpoint.plotting import save_now

    save_now(_figure(job), path, dpi)


WATCH_INTERVAL_S = 0.5
"""How often a figure worker checks that the process it draws for still runs, s."""


def _watch(caller: int) -> None:
    """End this worker when ``caller`` is gone (killed with SIGKILL, it could not say so):
    the fork server and the resource tracker then end too, as the last process holding
    their pipes is gone, and nothing keeps the dead command's output open."""
    while True:
        time.sleep(WATCH_INTERVAL_S)
        try:
            os.kill(caller, 0)
        except ProcessLookupError:
            os._exit(0)
        except PermissionError:  # alive, but not ours to signal
            pass
        except OSError:
            os._exit(0)


def _init_worker(nice: int, caller: int | None = None) -> None:
    # Ctrl-C is for the caller, which decides; its figures so far are still written
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if caller is not None:
        import threading

        threading.Thread(target=_watch, args=(caller,), daemon=True,
                         name="hardpoint-watch-caller").start()
    use_one_blas_thread()  # idle BLAS threads would spin on the cores the caller needs
    if nice and hasattr(os, "nice"):
        try:
            os.nice(nice)
        except OSError:  # not allowed here: draw at the normal priority
            pass


PRELOAD = (*(f"hardpoint.plotting.{m.name}"
              for m in pkgutil.iter_modules([str(Path(__file__).parent)])),
           "matplotlib.backends.backend_agg")
"""Modules the fork server imports once, so that its workers start with them loaded: every
module of :mod:`hardpoint.plotting` (the drawings and the classes they are sent with) and
matplotlib's raster backend."""


def _context() -> multiprocessing.context.BaseContext:
    """Where the workers come from: a fork server on Linux, else fresh interpreters
    (``spawn``; on macOS, where system libraries such as Accelerate are not safe to use
    after a fork, and on Windows, which cannot fork). Either is safe whatever threads
    (numba, dask) the caller runs: the server is itself a fresh interpreter, started once,
    with no threads. It imports :data:`PRELOAD` once; spawned workers would each import
    them again (about 1.6 s of CPU time per worker)."""
    if not sys.platform.startswith("linux"):
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(PRELOAD))  # no effect once the server runs
    return context


def start_server() -> None:
    """Start the fork server and its imports now, without waiting for them (nothing to do
    where the workers are spawned). A caller that will open a :class:`FigurePool` calls this
    before its own imports, so that the two run on two cores at once."""
    if _context().get_start_method() == "forkserver":
        from multiprocessing import forkserver

        forkserver.ensure_running()


def _figure(job: Drawing) -> Figure:
    """The Figure itself, or ``draw(*args, **kwargs)`` built now."""
    if isinstance(job, Figure):
        return job
    draw, args, kwargs = job
    fig = draw(*args, **kwargs)
    if not isinstance(fig, Figure):
        raise TypeError(f"{getattr(draw, '__name__', draw)} returned {type(fig).__name__}, "
                        "not a matplotlib Figure")
    return fig


def _save(data: bytes, path: str | os.PathLike[str], dpi: int
          ) -> tuple[list[tuple[str, type[Warning]]], float]:
    """Draw and save one pickled figure; its warnings and CPU seconds (worker or caller
    side)."""
    t0 = time.process_time()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _save_here(pickle.loads(data), path, dpi)
    return [(str(w.message), w.category) for w in caught], time.process_time() - t0


def _ready() -> None:
    """A job that does nothing: sent first, it starts a worker before any figure."""


Written = Future[tuple[list[tuple[str, type[Warning]]], float]]


@dataclass
class _Job:
    data: bytes
    dpi: int
    future: Future[Written] | None
    """Done when the job is with the workers; its result is done when the file is."""


@dataclass
class FigurePool:
    """Worker processes that draw and write the figures saved inside the ``with`` block.

    Parameters
    ----------
    workers : int
        Worker processes (at least 1).
    nice : int
        Added to the workers' scheduling niceness (0: same priority as the caller).

    Attributes
    ----------
    figures : int
        Figures written so far through the pool.
    worker_cpu_s : float
        CPU seconds the workers spent drawing them, s.
    drawn_here : int
        Of those, figures the calling process drew because their worker had died.
    """

    workers: int = 2
    nice: int = 10
    figures: int = 0
    worker_cpu_s: float = 0.0
    drawn_here: int = 0
    _jobs: dict[Path, _Job] = field(default_factory=dict, repr=False)
    _executor: ProcessPoolExecutor | None = field(default=None, repr=False)
    _sender: ThreadPoolExecutor | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.workers, bool) or not isinstance(self.workers, int) \
                or self.workers < 1:
            raise HardpointError(f"figure workers = {self.workers!r}: must be a whole "
                                 "number of at least 1")

    def __enter__(self) -> FigurePool:
        self._executor = ProcessPoolExecutor(
            self.workers, mp_context=_context(), initializer=_init_worker,
            initargs=(self.nice, os.getpid()))
        # starting a worker (and a fork server's imports) takes a second or so: a thread
        # hands the jobs over, so that the caller never waits for it
        self._sender = ThreadPoolExecutor(1, thread_name_prefix="hardpoint-figures")
        self._sender.submit(self._executor.submit, _ready)
        _ACTIVE.append(self)
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        _ACTIVE.remove(self)
        try:
            if kind is None:
                self.wait()
            else:  # the figures of the work done so far are kept
                try:
                    self.wait()
                except HardpointError:
                    pass  # the error that ended the block is the one to report
        finally:
            if self._sender is not None:
                self._sender.shutdown(wait=True)
                self._sender = None
            if self._executor is not None:
                self._executor.shutdown(wait=True, cancel_futures=kind is not None)
                self._executor = None

    def submit(self, fig: Drawing, path: str | os.PathLike[str], dpi: int) -> None:
        """Queue ``fig`` to be written to ``path`` (a later figure for the same path wins).

        ``fig`` is a Figure, or ``(draw, args, kwargs)``: the worker then also builds it,
        ``draw(*args, **kwargs)`` (a module-level function and picklable arguments).
        """
        try:
            data = pickle.dumps(fig, pickle.HIGHEST_PROTOCOL)
        except (pickle.PicklingError, TypeError, AttributeError):
            # a figure (or drawing) that cannot travel to a worker is drawn here, now
            _save_here(fig, path, dpi)
            return
        key = Path(path).resolve()
        previous = self._jobs.pop(key, None)
        if previous is not None:  # keep the order of writes to one file
            self._finish(key, previous)
        future = None
        if self._executor is not None and self._sender is not None:
            future = self._sender.submit(self._executor.submit, _save, data, str(path), dpi)
        self._jobs[key] = _Job(data, dpi, future)

    def pending(self, path: str | os.PathLike[str]) -> bool:
        """True while a figure for ``path`` is queued or being written."""
        return Path(path).resolve() in self._jobs

    def wait(self) -> None:
        """Wait until every queued figure is written; raise a worker's error or warnings."""
        while self._jobs:
            key = next(iter(self._jobs))
            self._finish(key, self._jobs.pop(key))

    def _finish(self, key: Path, job: _Job) -> None:
        try:
            if job.future is None:
                raise BrokenProcessPool("no worker")
            caught, cpu_s = job.future.result().result()
        except BrokenProcessPool:  # the worker died: draw it here, nothing is lost
            caught, cpu_s = _save(job.data, key, job.dpi)
            self.drawn_here += 1
        except HardpointError:
            raise
        except Exception as exc:
            raise HardpointError(f"{key}: the figure could not be written: "
                                 f"{type(exc).__name__}: {exc}") from exc
        self.figures += 1
        self.worker_cpu_s += cpu_s
        for message, category in caught:
            warnings.warn(message, category, stacklevel=2)
