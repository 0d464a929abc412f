"""Wheel travel, one type and one check: :class:`Travel` (a stroke ``MIN:MAX:N``) and
:func:`travel_grid` (any increasing grid of samples given as an array).

Every other form the library takes (``travel_mm`` arrays of the sweep, the response
evaluator, the wear work, the quarter car and the analyses) is checked by
:func:`travel_grid`, so that a bad grid is refused with the same words everywhere.

>>> Travel(-60.0, 60.0, 5).samples_mm()
array([-60., -30.,   0.,  30.,  60.])
>>> travel_grid([0.0, 1.0, 1.0], source="sweep")
Traceback (most recent call last):
...
hardpoint.errors.InputError: sweep: travel_mm[2] = 1.0: must be a strictly increasing 1-D \
array of at least 2 finite values, mm (it follows 1)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint import defaults as d
from hardpoint.arrays import FloatArray
from hardpoint.errors import InputError

MAX_TRAVEL_POINTS = 100_001
"""Most travel samples of one stroke: 0.0025 mm steps over ±120 mm; more only costs time
and memory, every response is already converged."""

TRAVEL_SOURCE = "travel"
"""The source a refused :class:`Travel` names (the command line and the study loader
translate it, :func:`hardpoint.errors.translated`)."""


@dataclass(frozen=True)
class Travel:
    """Parallel wheel travel ``linspace(min_mm, max_mm, points)``, mm, jounce positive.

    The stroke contains the design position (0 mm); ``2 <= points <=``
    :data:`MAX_TRAVEL_POINTS`.

    Raises
    ------
    InputError
        ``travel: travel = 'MIN:MAX:N': ...`` for a stroke that breaks a rule above.
    """

    min_mm: float = d.TRAVEL_MIN_MM
    max_mm: float = d.TRAVEL_MAX_MM
    points: int = d.TRAVEL_POINTS

    def __post_init__(self) -> None:
        text = f"{self.min_mm:g}:{self.max_mm:g}:{self.points}"
        if not (math.isfinite(self.min_mm) and math.isfinite(self.max_mm)) \
                or self.min_mm >= self.max_mm or self.points < 2:
            raise InputError(TRAVEL_SOURCE, "travel", text, "need finite MIN < MAX and N >= 2")
        if not self.min_mm <= 0.0 <= self.max_mm:
            raise InputError(TRAVEL_SOURCE, "travel", text,
                             "the stroke must contain the design position (0 mm)")
        if isinstance(self.points, bool) or not isinstance(self.points, int):
            raise InputError(TRAVEL_SOURCE, "points", self.points, "must be a whole number")
        if self.points > MAX_TRAVEL_POINTS:
            raise InputError(TRAVEL_SOURCE, "points", self.points,
                             f"must be <= {MAX_TRAVEL_POINTS:,} (finer steps change no "
                             "response; they only cost time and memory)")

    def samples_mm(self) -> FloatArray:
        """The travel samples, mm, shape (points,)."""
        return np.linspace(self.min_mm, self.max_mm, self.points)


def travel_grid(values: npt.ArrayLike | None, default: FloatArray | None = None, *,
                source: str, key: str = "travel_mm", least: int = 2, unit: str = "mm",
                problem: str | None = None,
                also: Callable[[FloatArray], bool] | None = None) -> FloatArray:
    """``values`` (``default`` when None) as a 1-D float array of at least ``least``
    finite, strictly increasing samples that also pass ``also``: the one check of a
    travel grid (and of the other analysis grids: rack travel, roll angle).

    Parameters
    ----------
    values : array_like, shape (n,), or None
        The grid, in ``unit``.
    default : ndarray or None
        The grid when ``values`` is None (then it is not checked again).
    source, key : str
        The library's area and argument a refusal names.
    least : int
        Fewest samples.
    unit : str
        Unit of the grid, in the message.
    problem : str or None
        The message of a refusal (default: the rule above, in words).
    also : callable or None
        A further rule on the grid (e.g. "contains 0").

    Returns
    -------
    ndarray, shape (n,)
        The grid as float64.

    Raises
    ------
    InputError
        ``source: key = values: problem`` for a grid that breaks a rule; a value that is not
        finite or does not increase is named by its index (``travel_mm[3] = nan``).
    """
    if values is None and default is not None:
        return default
    why = problem or (f"must be a strictly increasing 1-D array of at least {least} finite "
                      f"values, {unit}")
    try:
        grid = np.atleast_1d(np.asarray(values, dtype=np.float64))
    except (TypeError, ValueError):
        raise InputError(source, key, values, why) from None
    if grid.ndim != 1 or grid.size < least:
        raise InputError(source, key, grid.tolist() if grid.size <= 12 else values, why)
    finite = np.isfinite(grid)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        raise InputError(source, f"{key}[{i}]", float(grid[i]), f"{why} (not NaN or infinite)")
    rising = np.diff(grid) > 0.0
    if not rising.all():
        i = int(np.flatnonzero(~rising)[0]) + 1
        raise InputError(source, f"{key}[{i}]", float(grid[i]),
                         f"{why} (it follows {float(grid[i - 1]):g})")
    if also is not None and not also(grid):
        raise InputError(source, key, grid.tolist() if grid.size <= 12 else values, why)
    return grid


__all__ = ["MAX_TRAVEL_POINTS", "TRAVEL_SOURCE", "Travel", "travel_grid"]
