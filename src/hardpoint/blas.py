"""One BLAS thread, so that the numerical searches give the same result on any number of
cores, and so that idle BLAS threads do not take CPU time from the kernels and figures.

A multi-threaded BLAS (OpenBLAS, as numpy and scipy ship it) splits some products between
its threads, and the split changes the order of the additions: the last bits of a result
change with the number of threads. In one SLSQP polish or one least-squares fit that last
bit is harmless, but NSGA-II starts from the polished designs and turns any difference into
another front; the default study chose designs up to 1e-5 mm apart with one and with two
OpenBLAS threads. With one BLAS thread the searches do not depend on the core count (the
fused kernel is parallel over designs, and a design's values never depend on how the
designs are shared between its threads).

The matrices here are small (tens of rows), so the extra threads never paid for
themselves: in the default study's optimisation their wake-ups and spin-waits took about
5 s of CPU time on the second core, which the kernel and the figure workers now get.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def one_blas_thread(*, load_scipy: bool = True) -> Iterator[None]:
    """Run the block (or, as a decorator, the function) with every BLAS library of this
    process limited to one thread; the previous limits come back on exit, also on an error.

    ``load_scipy=False`` limits only the libraries loaded so far (numpy's) and leaves
    scipy unimported: for a caller that may never need scipy (the CLI, around commands
    such as ``presets``); the searches and fits inside set their own limit, scipy's too.

    The limit is the process's, not the calling thread's: of two blocks entered from two
    threads at once, the first to end restores the earlier limits for the rest of the
    other. hardpoint enters it from one thread (the searches and fits run in the caller's
    thread; executor workers only evaluate designs).
    """
    from threadpoolctl import threadpool_limits

    if load_scipy:
        _load_scipy_blas()
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def use_one_blas_thread() -> None:
    """Limit every BLAS library of this process to one thread for the rest of its life (a
    worker process's initialiser)."""
    from threadpoolctl import threadpool_limits

    _load_scipy_blas()
    threadpool_limits(limits=1, user_api="blas")


def _load_scipy_blas() -> None:
    # scipy brings its own OpenBLAS, loaded with scipy.linalg: a limit set before that
    # would not reach it
    import scipy.linalg  # noqa: F401


__all__ = ["one_blas_thread", "use_one_blas_thread"]
