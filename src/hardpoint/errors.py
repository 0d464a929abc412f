"""Exceptions of hardpoint. The command line turns every :class:`HardpointError` into a
one-line message and exit status 2; nothing else should reach the user as a traceback."""

from __future__ import annotations


class HardpointError(Exception):
    """Base class of every error that hardpoint reports to the user."""


MAX_SHOWN_VALUE = 200
"""Longest value (characters of its repr) an :class:`InputError` message quotes in full."""


def shown_value(value: object) -> str:
    """``repr(value)`` as a message quotes it: a longer one than :data:`MAX_SHOWN_VALUE` (a
    number of thousands of digits, a line of junk) is cut, with its length, so a refusal stays
    one short line.

    Examples
    --------
    >>> shown_value(1.5), shown_value("9" * 5000)
    ('1.5', "'99999999999999999999999999999999999999999999999999999999999... (5002 characters)")
    """
    text = repr(value)
    if len(text) <= MAX_SHOWN_VALUE:
        return text
    return f"{text[:60]}... ({len(text)} characters)"


class InputError(HardpointError, ValueError):
    """Bad input in a file or an argument. The message names the source, the key and the value
    (a very long value shortened, see :func:`shown_value`)."""

    def __init__(self, source: str, key: str, value: object, problem: str) -> None:
        self.source = source
        self.key = key
        self.value = value
        self.problem = problem
        super().__init__(f"{source}: {key} = {shown_value(value)}: {problem}")


class KinematicsError(HardpointError):
    """A single corner cannot assemble somewhere in the requested stroke."""


class DeprecatedSpellingWarning(FutureWarning):
    """An old spelling of a key or option, still read for one release; the message names the
    new one."""
