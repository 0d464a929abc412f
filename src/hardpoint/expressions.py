"""Response expressions: sums and differences of response names, such as ``"Cx - Cs"``.

The one grammar of every objective and constraint, in files, on the command line and in
the library; parsed here, never evaluated as code.

>>> parse_expression("Cx - Cs")
{'Cx': 1.0, 'Cs': -1.0}
"""

from __future__ import annotations

import re

from hardpoint.errors import InputError
from hardpoint.names import EXPRESSION_NAMES, RESPONSES

MAX_EXPRESSION_TERMS = 100
"""Most terms of one response expression: a corner has a few dozen responses, so a longer sum
repeats them (listed with the other bounds in :mod:`hardpoint.io.checks`)."""

_TERM = re.compile(r"\s*([+-])?\s*([A-Za-z_]\w*)\s*")


def parse_expression(expression: str, source: str = "constraints") -> dict[str, float]:
    """Parse ``"Cx - Cs"`` into ``{"Cx": 1.0, "Cs": -1.0}``.

    Only sums and differences of response names are allowed; no code is evaluated.

    Raises
    ------
    InputError
        If the text is not such a sum or names an unknown response.
    """
    terms: dict[str, float] = {}
    pos = 0
    text = expression.strip()
    if not text:
        raise InputError(source, "expression", expression, "empty expression")
    n_terms = 0
    while pos < len(text):
        n_terms += 1
        if n_terms > MAX_EXPRESSION_TERMS:
            shown = expression if len(expression) <= 40 else \
                f"{expression[:20]}...({len(expression):,} characters)"
            raise InputError(source, "expression", shown,
                             f"has more than {MAX_EXPRESSION_TERMS} terms (a corner has a few "
                             "dozen responses: a longer sum repeats them)")
        match = _TERM.match(text, pos)
        if match is None or match.end() == pos or (pos > 0 and match.group(1) is None):
            raise InputError(source, "expression", expression,
                             "expected responses joined by + or -, e.g. 'Cx - Cs'")
        sign, name = match.group(1), match.group(2)
        if name not in EXPRESSION_NAMES:
            raise InputError(source, "expression", expression,
                             f"unknown response {name!r} (expected: {', '.join(RESPONSES)}, "
                             "or a guard at full lock such as scrub_lock_max_mm)")
        terms[name] = terms.get(name, 0.0) + (-1.0 if sign == "-" else 1.0)
        pos = match.end()
    return terms


__all__ = ["MAX_EXPRESSION_TERMS", "parse_expression"]
