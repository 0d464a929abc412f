"""The design being edited: the baseline it is measured against, the history of designs,
and entry checks.

The page keeps this state in the browser (a ``dcc.Store``) as plain JSON, so the server holds
nothing per user. Every state that comes back from the browser is checked again by
:func:`from_json`: it is untrusted input.

Each step of the history is a design (its hardpoints and name) *and* the baseline it is
measured against (Km and the scrub guard are measured from the baseline's KPI and scrub
curve): an upload (:func:`load`) and :func:`make_baseline` are steps like an edit, so Undo
takes them back.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.io import corner_from_text, corner_to_text
from hardpoint.io.checks import check_name
from hardpoint.io.corner_file import check_points
from hardpoint.names import AXES, POINTS, variable_index
from hardpoint.serve.files import MAX_UPLOAD_BYTES

MAX_HISTORY = 200
"""Designs kept for undo; older ones are dropped."""

MAX_BASELINES = 16
"""Distinct baselines the history may refer to; the oldest steps go first beyond it (each is
a corner file's text in the page's state)."""

DEFAULT_RANGE_MM = 20.0
"""How far an entry may move a coordinate from its baseline value, mm (the design-variable
bound of the optimisation)."""

STATE_VERSION = 2
"""Version 2: every step records its baseline and name (version 1 had one baseline)."""
N_COORDS = 33
STATE_KEYS = frozenset({"version", "baselines", "history", "bases", "names", "index"})


class InvalidState(ValueError):
    """A state sent by the browser that the page itself never produces (bad shape or type)."""


@dataclass(frozen=True)
class EditState:
    """The designs so far, each with the baseline it is measured against.

    Attributes
    ----------
    baselines : tuple of Corner
        The distinct baselines the history refers to; wheel, vehicle and tyre data of a
        design come from its baseline. No baseline records a ``[baseline]`` of its own.
    history : tuple of tuple of float
        Hardpoints of every design so far, each 33 values (11 points x, y, z), mm.
    bases : tuple of int
        For each design, its baseline (an index into ``baselines``).
    names : tuple of str
        For each design, its name (for downloads and the page's title).
    index : int
        The current design in ``history``; designs after it can be redone.
    """

    baselines: tuple[Corner, ...]
    history: tuple[tuple[float, ...], ...]
    bases: tuple[int, ...]
    names: tuple[str, ...]
    index: int

    @property
    def baseline(self) -> Corner:
        """The baseline of the current design."""
        return self.baselines[self.bases[self.index]]

    @property
    def name(self) -> str:
        """The name of the current design."""
        return self.names[self.index]

    @property
    def points(self) -> FloatArray:
        """Hardpoints of the current design, shape (11, 3), mm."""
        return np.array(self.history[self.index], dtype=np.float64).reshape(11, 3)

    @property
    def corner(self) -> Corner:
        """The current design as a corner (its baseline's other data, its own name)."""
        return self.baseline.with_points(self.points, name=self.name)

    @property
    def can_undo(self) -> bool:
        return self.index > 0

    @property
    def can_redo(self) -> bool:
        return self.index < len(self.history) - 1


def _flat(points: npt.ArrayLike) -> tuple[float, ...]:
    return tuple(float(v) for v in np.asarray(points, dtype=np.float64).ravel())


def plain(corner: Corner) -> Corner:
    """``corner`` without a recorded ``[baseline]`` (a baseline is measured against itself)."""
    if corner.baseline_points is None and corner.baseline_name is None:
        return corner
    return dataclasses.replace(corner, baseline_points=None, baseline_name=None)


def initial(corner: Corner) -> EditState:
    """The state of a freshly opened corner: one design, the corner itself, against the
    baseline the corner records (``Corner.reference()``; the corner itself if none)."""
    return EditState(baselines=(plain(corner.reference()),), history=(_flat(corner.points),),
                     bases=(0,), names=(corner.name,), index=0)


def _compact(baselines: tuple[Corner, ...], history: tuple[tuple[float, ...], ...],
             bases: tuple[int, ...], names: tuple[str, ...], index: int) -> EditState:
    """Drop the oldest steps beyond :data:`MAX_HISTORY` or :data:`MAX_BASELINES` and the
    baselines no step refers to."""
    start = max(len(history) - MAX_HISTORY, 0)
    while len(set(bases[start:])) > MAX_BASELINES:
        start += 1
    used = list(dict.fromkeys(bases[start:]))
    remap = {old: new for new, old in enumerate(used)}
    return EditState(tuple(baselines[b] for b in used), history[start:],
                     tuple(remap[b] for b in bases[start:]), names[start:], index - start)


def _step(state: EditState, baseline: Corner, points: npt.ArrayLike, name: str) -> EditState:
    """Add the design ``points`` named ``name`` against ``baseline`` after the current one
    (the redo branch is dropped). A step equal to the current one adds nothing."""
    flat = _flat(points)
    baseline = plain(baseline)
    if (flat == state.history[state.index] and name == state.name
            and baseline == state.baseline):
        return state
    baselines = state.baselines
    found = next((k for k, b in enumerate(baselines) if b == baseline), None)
    if found is None:
        baselines, found = (*baselines, baseline), len(baselines)
    end = state.index + 1
    return _compact(baselines, (*state.history[:end], flat), (*state.bases[:end], found),
                    (*state.names[:end], name), end)


def push(state: EditState, points: npt.ArrayLike) -> EditState:
    """Make ``points`` (11, 3) the current design (same baseline and name); the redo branch
    is dropped. A design equal to the current one adds nothing."""
    return _step(state, state.baseline, points, state.name)


def undo(state: EditState) -> EditState:
    """Step back one design (no-op at the first)."""
    return dataclasses.replace(state, index=max(state.index - 1, 0))


def redo(state: EditState) -> EditState:
    """Step forward one design (no-op at the last)."""
    return dataclasses.replace(state, index=min(state.index + 1, len(state.history) - 1))


def reset(state: EditState) -> EditState:
    """Make the baseline the current design (undo brings the edits back)."""
    return _step(state, state.baseline, state.baseline.points, state.baseline.name)


def make_baseline(state: EditState) -> EditState:
    """Make the current design the baseline, as one step (undo brings the old one back):
    Km and the scrub guard are then measured against it."""
    return _step(state, state.corner, state.points, state.name)


def load(state: EditState, corner: Corner) -> EditState:
    """An uploaded corner as one step: it becomes the current design, against the baseline
    it records (``[baseline]``, :meth:`~hardpoint.corner.Corner.reference`) or, if it
    records none, against the baseline there was. In the latter case the design takes the
    baseline's wheel, vehicle and tyre data (see :func:`differing_data`)."""
    if corner.baseline_points is not None:
        return _step(state, corner.reference(), corner.points, corner.name)
    return _step(state, state.baseline, corner.points, corner.name)


def differing_data(baseline: Corner, corner: Corner) -> tuple[str, ...]:
    """Which of wheel, vehicle and tyre data of ``corner`` differ from the baseline's."""
    return tuple(part for part in ("wheel", "vehicle", "tyre")
                 if getattr(corner, part) != getattr(baseline, part))


def outside_range(state: EditState, range_mm: float = DEFAULT_RANGE_MM) -> tuple[str, ...]:
    """The coordinates of the current design further than ``range_mm`` from the
    baseline's."""
    far = np.abs(state.points - state.baseline.points) > range_mm + 1e-9
    return tuple(f"{p}.{a}" for i, p in enumerate(POINTS) for j, a in enumerate(AXES)
                 if far[i, j])


def check_entry(state: EditState, variable: str, text: object,
                range_mm: float = DEFAULT_RANGE_MM) -> FloatArray:
    """Check one entry of the hardpoint table and return the design it makes.

    Parameters
    ----------
    state : EditState
    variable : str
        The coordinate ``"<point>.<axis>"``.
    text : object
        What was typed (normally a string).
    range_mm : float
        Largest distance from the baseline value, mm.

    Returns
    -------
    ndarray, shape (11, 3)
        The current design with the coordinate set, mm.

    Raises
    ------
    InputError
        Naming the coordinate and the entry: not a number, not finite, outside
        baseline +/- ``range_mm``, or geometry that cannot be a corner (coincident points,
        a ball joint on its pivot axis, ...).
    """
    row, col = variable_index(variable)
    source = "entry"
    if isinstance(text, bool) or not isinstance(text, str | int | float):
        raise InputError(source, variable, text, "must be a number, mm")
    try:
        value = float(text)
    except ValueError:
        raise InputError(source, variable, text, "is not a number (mm)") from None
    if not math.isfinite(value):
        raise InputError(source, variable, text, "must be finite, mm")
    base = float(state.baseline.points[row, col])
    if abs(value - base) > range_mm + 1e-9:
        raise InputError(source, variable, text,
                         f"outside the baseline {base:g} +/- {range_mm:g} mm "
                         f"({base - range_mm:g} .. {base + range_mm:g})")
    points = state.points
    points[row, col] = value
    check_points(source, points)
    return points


# ----------------------------------------------------------------------------- JSON form
@functools.lru_cache(maxsize=32)
def baseline_from_text(text: str) -> Corner:
    """The baseline corner of a state's TOML text (cached: the same text gives the same
    object)."""
    return corner_from_text(text, "toml", source="baseline")


def _check_baseline(text: object) -> Corner:
    if not isinstance(text, str) or len(text) > MAX_UPLOAD_BYTES:
        raise InvalidState("baseline must be corner-file text")
    try:
        corner = baseline_from_text(text)
    except InputError as exc:
        raise InvalidState(str(exc)) from None
    if corner.baseline_points is not None:
        raise InvalidState("a baseline records no baseline of its own")
    return corner


def _check_design(h: object) -> tuple[float, ...]:
    if (not isinstance(h, list) or len(h) != N_COORDS or any(
            isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)
            for v in h)):
        raise InvalidState(f"each design must be {N_COORDS} finite numbers")
    return tuple(float(v) for v in h)


def _check_name(name: object) -> str:
    if not isinstance(name, str):
        raise InvalidState("each design's name must be a string")
    try:
        return check_name("state", "name", name)
    except InputError as exc:
        raise InvalidState(str(exc)) from None


def design_json(state: EditState) -> dict[str, object]:
    """The current design alone (its baseline's text, its name and hardpoints), for the
    page's views."""
    return {"baseline": corner_to_text(state.baseline, "toml"), "name": state.name,
            "points": list(state.history[state.index])}


def design_from_json(data: object) -> tuple[Corner, FloatArray, str]:
    """Check :func:`design_json` data sent back by the browser: (baseline, points (11, 3),
    name).

    Raises
    ------
    InvalidState
        For anything :func:`design_json` would not produce.
    """
    if not isinstance(data, dict) or set(data) != {"baseline", "name", "points"}:
        raise InvalidState("design must be an object with baseline, name and points")
    baseline = _check_baseline(data["baseline"])
    return (baseline, np.array(_check_design(data["points"])).reshape(11, 3),
            _check_name(data["name"]))


def to_json(state: EditState) -> dict[str, object]:
    """The JSON form kept in the browser."""
    return {"version": STATE_VERSION,
            "baselines": [corner_to_text(b, "toml") for b in state.baselines],
            "history": [list(h) for h in state.history], "bases": list(state.bases),
            "names": list(state.names), "index": state.index}


def from_json(data: object) -> EditState:
    """Check and rebuild a state sent back by the browser.

    Raises
    ------
    InvalidState
        For anything :func:`to_json` would not produce: wrong types, sizes or values.
    """
    if not isinstance(data, dict) or set(data) != STATE_KEYS:
        raise InvalidState("state must be an object with " + ", ".join(sorted(STATE_KEYS)))
    if data["version"] != STATE_VERSION:
        raise InvalidState("unknown state version")
    history, index, bases, names = data["history"], data["index"], data["bases"], data["names"]
    baselines = data["baselines"]
    if not isinstance(history, list) or not 1 <= len(history) <= MAX_HISTORY:
        raise InvalidState(f"history must be a list of 1 to {MAX_HISTORY} designs")
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(history):
        raise InvalidState("index must point into the history")
    if not isinstance(baselines, list) or not 1 <= len(baselines) <= MAX_BASELINES:
        raise InvalidState(f"baselines must be a list of 1 to {MAX_BASELINES} corners")
    if (not isinstance(bases, list) or len(bases) != len(history) or any(
            isinstance(b, bool) or not isinstance(b, int) or not 0 <= b < len(baselines)
            for b in bases)):
        raise InvalidState("bases must give each design's baseline")
    if set(bases) != set(range(len(baselines))):
        raise InvalidState("every baseline must be one of a design")
    if not isinstance(names, list) or len(names) != len(history):
        raise InvalidState("names must give each design's name")
    designs = [_check_design(h) for h in history]
    checked_names = [_check_name(n) for n in names]
    corners = [_check_baseline(b) for b in baselines]
    return EditState(tuple(corners), tuple(designs), tuple(bases), tuple(checked_names), index)


__all__ = ["DEFAULT_RANGE_MM", "MAX_BASELINES", "MAX_HISTORY", "EditState", "InvalidState",
           "baseline_from_text", "check_entry", "design_from_json", "design_json",
           "differing_data", "from_json", "initial", "load", "make_baseline", "outside_range",
           "plain", "push", "redo", "reset", "to_json", "undo"]
