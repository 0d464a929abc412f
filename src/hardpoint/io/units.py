"""Exact unit conversion of coordinates read from or written to other tools' files.

A coordinate is converted from its decimal text, not from a binary float: the text is read
as a :class:`decimal.Decimal`, multiplied by an exact factor (25.4 mm per inch is exact) and
rounded once to the nearest double. Written coordinates are the shortest decimal that reads
back to the same double (``repr``), shifted by whole powers of ten for metres. So a value
written by hardpoint and read back is the same double bit for bit.
"""

from __future__ import annotations

import decimal
import math
import re
from decimal import Decimal
from typing import TypeGuard

from hardpoint.names import MM_PER_UNIT as MM_PER_UNIT  # the units, listed in names.py

_LARGEST = Decimal("1e300")
_CONTEXT = decimal.Context(prec=80, traps=[decimal.InvalidOperation])


def length_factor(unit: str) -> Decimal | None:
    """Return the exact number of mm per ``unit`` (case-insensitive), or None if unknown."""
    return MM_PER_UNIT.get(unit.strip().lower())


_PLAIN_DECIMAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
"""A number as files write it: ASCII digits, no ``_`` separators (which :class:`Decimal`
would accept, as it accepts full-width and other Unicode digits)."""


def decimal_of(text: str) -> Decimal | None:
    """Return the finite decimal number written as ``text``, or None if it is not one (or
    so large that it would overflow a double once in mm). Only plain ASCII decimals are
    numbers: ``1_697.45`` and full-width digits are not."""
    if _PLAIN_DECIMAL.fullmatch(text.strip()) is None:
        return None
    try:
        value = Decimal(text.strip())
    except (decimal.InvalidOperation, ValueError):
        return None
    # beyond 1e300 a coordinate (times at most 1e6 mm per unit) would overflow a double
    return value if value.is_finite() and abs(value) <= _LARGEST else None


def usable(value: object) -> TypeGuard[Decimal]:
    """True if ``value`` is a Decimal that :func:`decimal_of` would accept."""
    return isinstance(value, Decimal) and value.is_finite() and abs(value) <= _LARGEST


def to_mm(value: Decimal, factor: Decimal) -> float:
    """Return ``value * factor`` rounded once to the nearest double, mm."""
    return float(_CONTEXT.multiply(value, factor))


def mm_text(value_mm: float, power_of_ten: int = 0, negate: bool = False) -> str:
    """Return the decimal text of ``value_mm / 10**power_of_ten`` (negated if asked), exact.

    With ``power_of_ten=3`` the text is in metres. Reading it back with :func:`decimal_of`
    and :func:`to_mm` (factor ``10**power_of_ten``, negated again) gives ``value_mm`` exactly.
    """
    if not math.isfinite(value_mm):
        raise ValueError(f"cannot write a non-finite coordinate {value_mm!r}")
    value = Decimal(repr(float(value_mm))).scaleb(-power_of_ten, _CONTEXT)
    if negate:
        value = _CONTEXT.minus(value)
    if not value:
        return "-0.0" if value.is_signed() else "0.0"
    value = value.normalize(_CONTEXT)  # 0.7650 -> 0.765 (the same number)
    text = f"{value:f}" if -12 <= value.adjusted() <= 15 else str(value)
    if "." not in text and "E" not in text:
        text += ".0"
    return text
