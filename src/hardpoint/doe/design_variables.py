"""Design variables: hardpoint coordinates ``"<point>.<axis>"`` with bounds of ± mm.

A :class:`DesignSpace` chooses some of the 24 design variables of
:data:`hardpoint.names.DESIGN_VARIABLES` (the coordinates of the first eight hardpoints,
``DV_1 .. DV_24`` of the method's paper), takes their baseline values from a
:class:`~hardpoint.corner.Corner` and bounds each one to ``baseline ± half_range_mm``
(default ±20 mm, overridable per variable). It turns a population of designs
``X (n_designs, k)`` (absolute coordinates, mm) into hardpoint arrays
``(n_designs, 11, 3)`` built from the baseline corner: coordinates that are not design
variables keep their baseline values.

:class:`KinematicEvaluator` is the bridge to the kinematics: ``X -> responses``, the middle
step that sensitivity, response-surface fitting and optimisation share.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import HALF_RANGE_MM
from hardpoint.errors import InputError
from hardpoint.executor import Executor, concatenate, in_batches, run_chunked
from hardpoint.names import DESIGN_VARIABLES, RESPONSES, dv_number, variable_index

DEFAULT_HALF_RANGE_MM = HALF_RANGE_MM
"""Default bound of every design variable: baseline ± 20 mm."""


def _readonly(values: npt.ArrayLike) -> FloatArray:
    out = np.array(values, dtype=np.float64)
    out.setflags(write=False)
    return out


def _check_half_range(source: str, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise InputError(source, key, value, "must be a number of mm")
    number = float(value)
    if not math.isfinite(number) or number <= 0.0:
        raise InputError(source, key, value, "must be a finite half-range > 0 mm")
    return number


def check_variables(variables: Iterable[object], source: str = "design space",
                    key: str = "variables") -> tuple[str, ...]:
    """Check a list of design-variable names and return it as a tuple.

    Raises
    ------
    InputError
        For an unknown name, a duplicate or an empty list.
    """
    names = tuple(variables)
    if not names:
        raise InputError(source, key, [], "choose at least one design variable")
    seen: set[str] = set()
    for name in names:
        if not isinstance(name, str) or name not in DESIGN_VARIABLES:
            raise InputError(
                source, key, name,
                "unknown design variable; expected '<point>.<axis>' with one of "
                f"{', '.join(DESIGN_VARIABLES)}",
            )
        if name in seen:
            raise InputError(source, key, name, "listed twice")
        seen.add(name)
    return tuple(str(n) for n in names)


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """The chosen design variables of a corner, with their baselines and bounds.

    Build it with :meth:`from_corner`. Variables keep the order given (DV order by default).

    Attributes
    ----------
    corner : Corner
        The baseline corner; every coordinate that is not a design variable keeps its value.
    variables : tuple of str
        Design variables ``"<point>.<axis>"``, k of them.
    half_range_mm : ndarray, shape (k,)
        Bound of each variable: ``baseline ± half_range_mm``, mm (read-only).
    """

    corner: Corner
    variables: tuple[str, ...]
    half_range_mm: FloatArray = field(repr=False)

    def __post_init__(self) -> None:
        names = check_variables(self.variables)
        half = _readonly(self.half_range_mm)
        if half.shape != (len(names),):
            raise InputError("design space", "half_range_mm", half.tolist(),
                             f"needs one value per variable ({len(names)})")
        for name, h in zip(names, half, strict=True):
            _check_half_range("design space", f"half_range_mm[{name}]", float(h))
        object.__setattr__(self, "variables", names)
        object.__setattr__(self, "half_range_mm", half)
        rows, cols = zip(*(variable_index(v) for v in names), strict=True)
        object.__setattr__(self, "_rows", np.array(rows, dtype=np.intp))
        object.__setattr__(self, "_cols", np.array(cols, dtype=np.intp))

    @classmethod
    def from_corner(
        cls,
        corner: Corner,
        variables: Iterable[str] | None = None,
        *,
        half_range_mm: float = DEFAULT_HALF_RANGE_MM,
        half_range_override_mm: Mapping[str, float] | None = None,
        source: str = "design space",
    ) -> DesignSpace:
        """Choose design variables of ``corner`` and their bounds.

        Parameters
        ----------
        corner : Corner
            Baseline design.
        variables : iterable of str, optional
            Design variables ``"<point>.<axis>"``; default all 24 in DV order.
        half_range_mm : float
            Half-range of every variable, mm (bounds ``baseline ± half_range_mm``).
        half_range_override_mm : mapping of str to float, optional
            Per-variable half-ranges, mm, replacing ``half_range_mm`` for those variables.
        source : str
            Names the origin of the values in error messages (a file, or the library's
            area such as ``"space"``).

        Raises
        ------
        InputError
            For an unknown or repeated variable, a half-range that is not a finite number
            > 0, or an override for a variable that is not chosen.
        """
        names = check_variables(DESIGN_VARIABLES if variables is None else variables, source)
        default = _check_half_range(source, "half_range_mm", half_range_mm)
        half = {name: default for name in names}
        for name, value in (half_range_override_mm or {}).items():
            if name not in half:
                raise InputError(source, f"half_range_mm.{name}", value,
                                 "override for a variable that is not a design variable here "
                                 f"(chosen: {', '.join(names)})")
            half[name] = _check_half_range(source, f"half_range_mm.{name}", value)
        return cls(corner=corner, variables=names,
                   half_range_mm=np.array([half[n] for n in names]))

    # -- description ------------------------------------------------------------------------
    @property
    def n_variables(self) -> int:
        """Number k of design variables."""
        return len(self.variables)

    @property
    def dv_numbers(self) -> tuple[int, ...]:
        """DV numbers (1..24) of the variables, the cross-reference to the method's paper."""
        return tuple(dv_number(v) for v in self.variables)

    @property
    def baseline_mm(self) -> FloatArray:
        """Baseline values of the variables, shape (k,), mm."""
        return self.corner.points[self._rows, self._cols].copy()  # type: ignore[attr-defined]

    @property
    def lower_mm(self) -> FloatArray:
        """Lower bounds, shape (k,), mm."""
        return self.baseline_mm - self.half_range_mm

    @property
    def upper_mm(self) -> FloatArray:
        """Upper bounds, shape (k,), mm."""
        return self.baseline_mm + self.half_range_mm

    def subset(self, variables: Iterable[str]) -> DesignSpace:
        """Return the space of some of these variables, with their bounds."""
        names = check_variables(variables)
        half = dict(zip(self.variables, self.half_range_mm, strict=True))
        for name in names:
            if name not in half:
                raise InputError("design space", "variables", name,
                                 f"not in this design space ({', '.join(self.variables)})")
        return DesignSpace(self.corner, names, np.array([half[n] for n in names]))

    def to_salib_problem(self) -> dict[str, Any]:
        """Return the SALib problem ``{"num_vars", "names", "bounds"}`` (bounds in mm)."""
        return {
            "num_vars": self.n_variables,
            "names": list(self.variables),
            "bounds": [[float(lo), float(hi)]
                       for lo, hi in zip(self.lower_mm, self.upper_mm, strict=True)],
        }

    # -- mapping ------------------------------------------------------------------------------
    def check_designs(self, X: npt.ArrayLike, key: str = "X") -> FloatArray:
        """Return ``X`` as a float array of shape (n, k), or raise :class:`InputError`."""
        arr = np.asarray(X, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[1] != self.n_variables or arr.shape[0] == 0:
            raise InputError("design space", key, f"array of shape {arr.shape}",
                             f"expected shape (n_designs >= 1, {self.n_variables})")
        if not np.all(np.isfinite(arr)):
            raise InputError("design space", key, "array with NaN or infinity",
                             "design coordinates must be finite")
        return arr

    def to_points(self, X: npt.ArrayLike) -> FloatArray:
        """Build the hardpoints of a population of designs.

        Parameters
        ----------
        X : array_like, shape (n_designs, k)
            Absolute values of the design variables, mm, columns in :attr:`variables` order.

        Returns
        -------
        ndarray, shape (n_designs, 11, 3)
            Hardpoints, mm: the baseline corner's points with the design variables replaced.
        """
        arr = self.check_designs(X)
        points = np.repeat(self.corner.points[np.newaxis], arr.shape[0], axis=0)
        points[:, self._rows, self._cols] = arr  # type: ignore[attr-defined]
        return points

    def to_corner(self, x: npt.ArrayLike, name: str | None = None) -> Corner:
        """Return the corner of one design ``x`` (shape (k,), mm)."""
        arr = np.asarray(x, dtype=np.float64)
        if arr.shape != (self.n_variables,):
            raise InputError("design space", "x", f"array of shape {arr.shape}",
                             f"expected shape ({self.n_variables},)")
        return self.corner.with_points(self.to_points(arr[np.newaxis])[0], name)

    def from_coded(self, U: npt.ArrayLike) -> FloatArray:
        """Map coded levels ``U`` (n, k) in [-1, 1] to coordinates ``baseline + U h``, mm."""
        u = np.asarray(U, dtype=np.float64)
        return self.baseline_mm + u * self.half_range_mm

    def to_coded(self, X: npt.ArrayLike) -> FloatArray:
        """Map coordinates ``X`` (n, k), mm, to coded levels ``(X - baseline) / h``."""
        return (np.asarray(X, dtype=np.float64) - self.baseline_mm) / self.half_range_mm

    def on_bound(self, x: npt.ArrayLike, within_mm: float = 1e-6) -> tuple[str, ...]:
        """The variables of one design ``x`` (n_variables,) mm within ``within_mm`` of their
        box, e.g. ``"uca_outer.z (upper)"``."""
        out = []
        for name, v, lo, hi in zip(self.variables, np.asarray(x, dtype=np.float64),
                                   self.lower_mm, self.upper_mm, strict=True):
            if v <= lo + within_mm:
                out.append(f"{name} (lower)")
            elif v >= hi - within_mm:
                out.append(f"{name} (upper)")
        return tuple(out)

    def within_bounds(self, X: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Return, per design (n,), whether every variable lies within its bounds."""
        arr = self.check_designs(X)
        tol = 1e-9 * np.maximum(1.0, np.abs(self.baseline_mm))
        inside = np.all((arr >= self.lower_mm - tol) & (arr <= self.upper_mm + tol), axis=1)
        return np.asarray(inside, dtype=np.bool_)


def add_objectives(responses: Mapping[str, FloatArray]) -> dict[str, FloatArray]:
    """Return the responses with the objectives f1 = Cx - Cs and f2 = Tx - Ts added (deg).

    An objective is added only when both of its responses are present.
    """
    out = {k: np.asarray(v, dtype=np.float64) for k, v in responses.items()}
    if "Cs" in out and "Cx" in out:
        out["f1"] = out["Cx"] - out["Cs"]
    if "Ts" in out and "Tx" in out:
        out["f2"] = out["Tx"] - out["Ts"]
    return out


class KinematicEvaluator:
    """Evaluate designs ``X (n, k)`` of a :class:`DesignSpace` with the exact kinematics.

    Calling it returns the responses ``names`` (default every response of
    :data:`hardpoint.names.RESPONSES`: the paper's, the stroke-wide guards and the wear work;
    see :mod:`hardpoint.kinematics.responses`) and the objectives f1, f2, each of shape (n,); every
    response of a design that cannot assemble somewhere in the stroke is NaN. Every
    failure is recorded in :attr:`failures` as ``(x (k,), message)``.

    Parameters
    ----------
    space : DesignSpace
    travel_mm : array_like, shape (n_travel,), optional
        Wheel travel, mm, jounce positive; default that of :func:`hardpoint.kinematics.sweep.sweep`.
    chunk : int
        Designs per call of the batch kinematics (bounds the memory of one call).
    names : sequence of str
        Responses to compute.
    executor : Executor, optional
        Where the designs of a call run, in chunks (default: here, in one go); every
        design is evaluated on its own, so the numbers are the same on any executor.
    """

    def __init__(self, space: DesignSpace, travel_mm: npt.ArrayLike | None = None,
                 chunk: int = 2048, names: Sequence[str] = RESPONSES,
                 executor: Executor | None = None) -> None:
        self.space = space
        self.names = tuple(names)
        self.travel_mm = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
        self.chunk = int(chunk)
        self.executor = executor
        self.failures: list[tuple[FloatArray, str]] = []
        self.n_evaluated = 0

    def __call__(self, X: npt.ArrayLike) -> dict[str, FloatArray]:
        arr = self.space.check_designs(X)
        function = _Batched(_DesignResponses(self.space, self.travel_mm, self.names),
                            self.chunk)
        if self.executor is None:
            merged = function(arr)
        else:  # the same function on chunks of designs (each design on its own)
            merged = concatenate(run_chunked(function, arr, self.executor)[0])
        for i, reason in enumerate(merged.pop("failure")):
            if reason is not None:
                self.failures.append((arr[i].copy(), str(reason)))
        self.n_evaluated += arr.shape[0]
        return add_objectives(merged)


@dataclass(frozen=True, eq=False)
class _DesignResponses:
    """Responses of designs ``X (m, k)`` of a space, NaN for every response of a design that
    fails anywhere in the stroke, and ``failure`` (m,) object: None or the reason."""

    space: DesignSpace
    travel_mm: FloatArray | None
    names: tuple[str, ...]

    def __call__(self, block: FloatArray) -> dict[str, npt.NDArray[Any]]:
        from hardpoint.kinematics.responses import evaluate_points  # imported on use

        resp, sw = evaluate_points(self.space.corner, self.space.to_points(block),
                                   self.travel_mm, names=self.names)
        failed = np.array([m is not None for m in sw.failure], dtype=bool)
        # a design that fails anywhere in the stroke has no responses at all (even the
        # design-position ones), so it can never enter a study half-evaluated
        out: dict[str, npt.NDArray[Any]] = {
            k: np.where(failed, np.nan, np.asarray(v, dtype=np.float64))
            for k, v in resp.items()}
        out["failure"] = np.array([None if not f else str(m)
                                   for f, m in zip(failed, sw.failure, strict=True)],
                                  dtype=np.object_)
        return out


@dataclass(frozen=True, eq=False)
class _Batched:
    """``function`` over sub-batches of ``size`` designs (a chunk on any executor)."""

    function: _DesignResponses
    size: int

    def __call__(self, block: FloatArray) -> dict[str, npt.NDArray[Any]]:
        return in_batches(self.function, block, self.size)
