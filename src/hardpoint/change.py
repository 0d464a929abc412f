"""The one convention for a relative change, from the terminal to the JSON files:
``change_pct = 100 (after / before - 1)``, negative = smaller (less) after.

>>> round(change_pct(2690.76, 68.36), 4)
-97.4595
>>> change_text(2690.76, 68.36)
'-97.5 % (less)'
>>> change_text(1.0, 1.5), change_text(0.0, 1.0)
('+50.0 % (more)', '–')
"""

from __future__ import annotations

import math

CHANGE_DEFINITION = "change_pct = 100 * (after / before - 1): negative = less after"
"""Stated in every document and table that carries a relative change."""


def change_pct(before: float, after: float) -> float | None:
    """``100 (after / before - 1)``, percent; None when ``before`` is 0 or either value is
    not finite."""
    if before == 0.0 or not (math.isfinite(before) and math.isfinite(after)):
        return None
    return 100.0 * (after / before - 1.0)


def pct_text(pct: float | None, digits: int = 1) -> str:
    """A change in percent as ``-97.5 % (less)``; ``–`` for None."""
    if pct is None or not math.isfinite(pct):
        return "–"
    word = "less" if pct < 0.0 else ("more" if pct > 0.0 else "same")
    return f"{pct:+.{digits}f} % ({word})"


def change_text(before: float, after: float, digits: int = 1) -> str:
    """:func:`pct_text` of :func:`change_pct`."""
    return pct_text(change_pct(before, after), digits)


__all__ = ["CHANGE_DEFINITION", "change_pct", "change_text", "pct_text"]
