"""Static figures (matplotlib). Every function takes result objects and returns a Figure;
:func:`save` writes one atomically. No other part of hardpoint imports matplotlib."""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from hardpoint.io.files import atomic_path


class PlotFontWarning(UserWarning):
    """Some characters of a figure's text (e.g. a corner name in another script) are not in
    the plotting font: they are drawn as boxes."""


def save(fig: Figure, path: str | os.PathLike[str], dpi: int = 120) -> None:
    """Save ``fig`` to ``path`` atomically (format from the suffix).

    Inside a :class:`hardpoint.plotting.background.FigurePool` the figure is handed to a
    worker process that writes the same file (the same bytes) while the caller goes on;
    otherwise it is written here, now (:func:`save_now`).
    """
    from hardpoint.plotting import background

    background.write(fig, path, dpi)


def draw_and_save(path: str | os.PathLike[str], draw: Callable[..., Figure], *args: Any,
                  dpi: int = 120, **kwargs: Any) -> None:
    """Save ``draw(*args, **kwargs)`` to ``path``, as :func:`save` does.

    Inside a :class:`~hardpoint.plotting.background.FigurePool` the worker process builds
    the figure too (``draw`` must be a module-level function, the arguments picklable), so
    that the caller does not spend the time laying out its artists.
    """
    from hardpoint.plotting import background

    background.write((draw, args, kwargs), path, dpi)


def save_now(fig: Figure, path: str | os.PathLike[str], dpi: int = 120) -> None:
    """Draw ``fig`` and write it to ``path`` atomically, in this process.

    matplotlib warns once per character its font lacks; those warnings become a single
    :class:`PlotFontWarning` naming the file, and every other warning passes through.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    missing = 0
    for w in caught:
        if "missing from font" in str(w.message):
            missing += 1
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if missing:
        warnings.warn(f"{Path(path).name}: {missing} characters of its text are not in the "
                      "plotting font and are drawn as boxes", PlotFontWarning,
                      stacklevel=2)
