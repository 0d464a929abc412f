"""Alignment constraints of the optimisation as data, in the normalised form g <= 0.

A :class:`Constraint` bounds one *response expression*: a response of
:data:`hardpoint.names.RESPONSES` or a sum/difference of them (``"Cx - Cs"``, the camber
change over the stroke). Each side that is given becomes one normalised inequality
``g <= 0`` as pymoo expects:

* lower bound ``lo``: ``g = (lo - y) / scale``
* upper bound ``hi``: ``g = (y - hi) / scale``

``scale`` is, by default, the width ``hi - lo`` of a two-sided band (so ``g = 0.1`` means
"outside the band by a tenth of its width") and 1 response unit (deg or mm) for a one-sided
bound. The method (``docs/method.md``) writes the bounds as strict inequalities
(``-4 < Cs < -3``); a continuous optimiser cannot tell ``<`` from ``<=``, so the boundary
itself counts as satisfied.

The variable bounds (each coordinate within +/-20 mm of its baseline) are not constraints
here: they are the box ``xl``/``xu`` of the optimiser (:mod:`hardpoint.optim.optimize`).

Examples
--------
>>> import numpy as np
>>> cs = Constraint("Cs", "Cs", lower=-4.0, upper=-3.0)
>>> cs.g({"Cs": np.array([-3.5, -2.5])})
array([[-0.5, -0.5],
       [-1.5,  0.5]])
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from hardpoint import defaults
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.expressions import parse_expression
from hardpoint.io.codec import Coded, rest
from hardpoint.io.documents import finite_or_none
from hardpoint.names import (
    EXPRESSION_NAMES,
    LOAD_RESPONSES,
    RESPONSE_UNITS,
    RESPONSES,
    STEERED_RESPONSES,
)


def _unit(terms: Mapping[str, float]) -> str:
    """The unit of a response expression: that of its terms (they must share one)."""
    units = {RESPONSE_UNITS[name] for name in terms}
    if len(units) > 1:
        raise InputError("constraints", "expression", " + ".join(terms),
                         f"mixes units ({', '.join(sorted(units))}); combine responses of "
                         "one unit only")
    return units.pop()


@dataclass(frozen=True)
class Slack:
    """How far outside a bound a value may lie and still count as meeting it: a
    constraint's slack (not a build tolerance, :class:`hardpoint.corner.Tolerances`).

    A continuous search ends on a constraint's boundary up to rounding (Tx = 2 + 2e-9 deg);
    calling that a violation would over-state it. The slack is in each constraint's own
    unit. Options, results and the study file call it ``tolerance`` (``tolerance_deg``,
    ``tolerance_mm``, ``--tolerance-deg``).

    Attributes
    ----------
    deg : float
        For angles, deg (default 1e-6).
    mm : float
        For lengths, mm (default 1e-4).
    nmm : float
        For wear work, N·mm (default 1e-4).
    """

    deg: float = defaults.TOLERANCE_DEG
    mm: float = defaults.TOLERANCE_MM
    nmm: float = defaults.TOLERANCE_NMM

    def __post_init__(self) -> None:
        for key in ("deg", "mm", "nmm"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float) \
                    or not math.isfinite(value) or value < 0.0:
                raise InputError("feasibility tolerance", key, value,
                                 "must be a finite number >= 0")

    def of(self, unit: str) -> float:
        """The slack for a unit ``"deg"``, ``"mm"`` or ``"N·mm"``."""
        return {"deg": self.deg, "mm": self.mm, "N·mm": self.nmm, "deg/kN": self.deg}[unit]


DEFAULT_SLACK = Slack()


def interval_text(lower: float | None, upper: float | None, unit: str = "") -> str:
    """An allowed interval as text, e.g. ``"[-4, -3] deg"``; ``−∞``/``+∞`` for an open side."""
    lo = "−∞" if lower is None else f"{lower:g}"
    hi = "+∞" if upper is None else f"{upper:g}"
    return f"[{lo}, {hi}] {unit}".rstrip()


class Bounded:
    """The text forms of a bounded expression, shared by a :class:`Constraint` and the
    :class:`ConstraintCheck` of one design against it."""

    expression: str
    lower: float | None
    upper: float | None
    if TYPE_CHECKING:  # a field of the check, a property of the constraint
        @property
        def unit(self) -> str: ...

    def describe(self) -> str:
        """Human-readable form, e.g. ``"-4 <= Cs <= -3 deg"``."""
        text = self.expression
        if self.lower is not None:
            text = f"{self.lower:g} <= {text}"
        if self.upper is not None:
            text = f"{text} <= {self.upper:g}"
        return f"{text} {self.unit}"

    @property
    def bounds_text(self) -> str:
        """The allowed interval, e.g. ``"[-4, -3] deg"`` (see :func:`interval_text`)."""
        return interval_text(self.lower, self.upper, self.unit)


@dataclass(frozen=True)
class Constraint(Bounded):
    """Bounds on one response expression.

    Attributes
    ----------
    name : str
        Label in tables and on the command line, e.g. ``"Cs"`` or ``"Cx-Cs"``.
    expression : str
        Responses joined by ``+``/``-``, e.g. ``"Cx - Cs"`` (see :func:`parse_expression`).
    lower, upper : float or None
        Bounds in the response's unit (deg, or mm for ``Sm``); ``None`` = unbounded side.
    scale : float or None
        Normalisation of ``g`` in the response's unit; ``None`` = the band width for a
        two-sided constraint, 1 for a one-sided one.
    """

    name: str
    expression: str
    lower: float | None = None
    upper: float | None = None
    scale: float | None = None
    terms: dict[str, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        source = f"constraint {self.name}"
        object.__setattr__(self, "terms", parse_expression(self.expression, source))
        _unit(self.terms)  # one unit per expression
        for key in ("lower", "upper", "scale"):
            value = getattr(self, key)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                    or not math.isfinite(value):
                raise InputError(source, key, value, "must be a finite number")
            object.__setattr__(self, key, float(value))  # one type, whatever the file gave
        if self.lower is None and self.upper is None:
            raise InputError(source, "lower/upper", None, "give at least one bound")
        if self.lower is not None and self.upper is not None and self.lower >= self.upper:
            raise InputError(source, "lower/upper", (self.lower, self.upper),
                             "the lower bound must be below the upper bound")
        if self.scale is not None and self.scale <= 0.0:
            raise InputError(source, "scale", self.scale, "must be positive")

    @property
    def unit(self) -> str:
        """Unit of the expression's value: ``"deg"`` or ``"mm"``."""
        return _unit(self.terms)

    @property
    def effective_scale(self) -> float:
        """The normalisation actually used (see ``scale``)."""
        if self.scale is not None:
            return float(self.scale)
        if self.lower is not None and self.upper is not None:
            return float(self.upper - self.lower)
        return 1.0

    @property
    def g_names(self) -> tuple[str, ...]:
        """Names of the inequalities this constraint contributes: ``"Cs>=-4"``, ``"Cs<=-3"``."""
        names = []
        if self.lower is not None:
            names.append(f"{self.name}>={self.lower:g}")
        if self.upper is not None:
            names.append(f"{self.name}<={self.upper:g}")
        return tuple(names)

    def value(self, responses: Mapping[str, npt.ArrayLike]) -> FloatArray:
        """Value of the expression, shape (n_designs,), in :attr:`unit`."""
        terms = [c * np.asarray(responses[name], dtype=np.float64)
                 for name, c in self.terms.items()]
        return np.atleast_1d(np.sum(terms, axis=0))

    def g(self, responses: Mapping[str, npt.ArrayLike]) -> FloatArray:
        """Normalised inequalities, shape (n_designs, len(g_names)); <= 0 is satisfied."""
        y = self.value(responses)
        scale = self.effective_scale
        cols = []
        if self.lower is not None:
            cols.append((self.lower - y) / scale)
        if self.upper is not None:
            cols.append((y - self.upper) / scale)
        return np.column_stack(cols)

    def g_tolerant(self, responses: Mapping[str, npt.ArrayLike],
                   tolerance: Slack = DEFAULT_SLACK) -> FloatArray:
        """:meth:`g` less the tolerance (normalised): ``<= 0`` means met within it."""
        return self.g(responses) - tolerance.of(self.unit) / self.effective_scale

    def margin(self, responses: Mapping[str, npt.ArrayLike]) -> FloatArray:
        """Signed distance to the nearer bound, shape (n_designs,), in :attr:`unit`:
        positive inside, negative outside (by how much)."""
        y = self.value(responses)
        sides = []
        if self.lower is not None:
            sides.append(y - self.lower)
        if self.upper is not None:
            sides.append(self.upper - y)
        return np.asarray(np.min(np.column_stack(sides), axis=1), dtype=np.float64)

    def bounded(self, lower: float | None, upper: float | None) -> Constraint:
        """Return a copy with other bounds (``scale`` kept only if it was given)."""
        return replace(self, lower=lower, upper=upper)


@dataclass(frozen=True)
class ConstraintCheck(Bounded, Coded):
    """One constraint evaluated on one design: the one shape of a constraint's outcome, from
    :meth:`ConstraintSet.report` to ``summary.json`` (``constraints.chosen``/``baseline``),
    the report and the design server.

    Attributes
    ----------
    name, expression, lower, upper, unit
        Those of the :class:`Constraint`.
    value : float or None
        The expression's value for the design, in ``unit``; None when the design has none
        (it cannot assemble).
    g : float or None
        The largest normalised inequality (``<= 0`` is met); None without a value.
    satisfied : bool
        Met within ``tolerance`` (``margin >= -tolerance``); False without a value.
    margin : float or None
        Signed distance to the nearer bound in ``unit``: positive inside, negative outside.
    tolerance : float or None
        The constraint slack (:class:`Slack`) that decided ``satisfied``, in ``unit``.
    extra : dict
        Keys a stored row has beyond these (kept, not interpreted).
    """

    name: str
    expression: str
    value: float | None
    lower: float | None
    upper: float | None
    unit: str
    g: float | None
    satisfied: bool
    margin: float | None = None
    tolerance: float | None = None
    extra: dict[str, Any] = field(default_factory=dict, metadata=rest())

    @property
    def assessed(self) -> bool:
        """Whether the design had a value to judge (False: it cannot assemble)."""
        return self.value is not None


@dataclass(frozen=True)
class ConstraintSet:
    """An ordered set of constraints with unique names (immutable; edits return copies)."""

    constraints: tuple[Constraint, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "constraints", tuple(self.constraints))
        seen: set[str] = set()
        for c in self.constraints:
            if c.name in seen:
                raise InputError("constraints", "name", c.name, "appears twice")
            seen.add(c.name)

    def __iter__(self) -> Iterator[Constraint]:
        return iter(self.constraints)

    def __len__(self) -> int:
        return len(self.constraints)

    def __getitem__(self, name: str) -> Constraint:
        for c in self.constraints:
            if c.name == name:
                return c
        raise InputError("constraints", "name", name,
                         f"unknown constraint (expected: {', '.join(self.names)})")

    @property
    def names(self) -> tuple[str, ...]:
        """Constraint names in order."""
        return tuple(c.name for c in self.constraints)

    @property
    def g_names(self) -> tuple[str, ...]:
        """Names of all inequality columns of :meth:`g`, in order."""
        return tuple(n for c in self.constraints for n in c.g_names)

    @property
    def n_g(self) -> int:
        """Number of inequality columns."""
        return len(self.g_names)

    def g(self, responses: Mapping[str, npt.ArrayLike]) -> FloatArray:
        """All normalised inequalities, shape (n_designs, n_g); <= 0 is satisfied.

        With no constraints the result has zero columns; ``n_designs`` is taken from the
        first response.
        """
        if not self.constraints:
            n = np.atleast_1d(np.asarray(next(iter(responses.values())))).shape[0]
            return np.zeros((n, 0))
        return np.hstack([c.g(responses) for c in self.constraints])

    def g_tolerant(self, responses: Mapping[str, npt.ArrayLike],
                   tolerance: Slack = DEFAULT_SLACK) -> FloatArray:
        """:meth:`g` less each constraint's tolerance, shape (n_designs, n_g)."""
        if not self.constraints:
            return self.g(responses)
        return np.hstack([c.g_tolerant(responses, tolerance) for c in self.constraints])

    @property
    def responses(self) -> tuple[str, ...]:
        """The names the constraints use, in :data:`~hardpoint.names.EXPRESSION_NAMES`
        order (the steered guards last)."""
        used = {name for c in self.constraints for name in c.terms}
        return tuple(r for r in EXPRESSION_NAMES if r in used)

    @property
    def steered(self) -> tuple[str, ...]:
        """The guards at steered positions among them (they need a steered evaluation)."""
        return tuple(r for r in self.responses if r in STEERED_RESPONSES)

    def stroke_only(self) -> ConstraintSet:
        """The set without the constraints on responses outside
        :data:`~hardpoint.names.RESPONSES` (the guards at full lock, the load-weighted wear):
        those the stroke's fused kernel decides (judged at the extreme temperatures too)."""
        other = [c.name for c in self.constraints if not set(c.terms) <= set(RESPONSES)]
        return self.without(*other) if other else self

    def values(self, responses: Mapping[str, npt.ArrayLike]) -> dict[str, FloatArray]:
        """Value of each constraint's expression, name -> (n_designs,)."""
        return {c.name: c.value(responses) for c in self.constraints}

    def without(self, *names: str) -> ConstraintSet:
        """Return the set without the named constraints (each must exist)."""
        for name in names:
            self[name]
        return ConstraintSet(tuple(c for c in self.constraints if c.name not in names))

    def with_bounds(self, name: str, lower: float | None, upper: float | None) -> ConstraintSet:
        """Return the set with new bounds on constraint ``name``."""
        target = self[name]
        return ConstraintSet(tuple(c.bounded(lower, upper) if c is target else c
                                   for c in self.constraints))

    def with_constraint(self, constraint: Constraint) -> ConstraintSet:
        """Return the set with ``constraint`` added, or replacing one of the same name."""
        if constraint.name in self.names:
            return ConstraintSet(tuple(constraint if c.name == constraint.name else c
                                       for c in self.constraints))
        return ConstraintSet((*self.constraints, constraint))

    def report(self, responses: Mapping[str, npt.ArrayLike],
               tolerance: Slack = DEFAULT_SLACK) -> tuple[ConstraintCheck, ...]:
        """The :class:`ConstraintCheck` of one design against each constraint, in order.

        ``responses`` holds scalars or arrays of length 1.
        """
        checks = []
        for c in self.constraints:
            g = c.g(responses)[0]
            margin = finite_or_none(c.margin(responses)[0])
            tol = tolerance.of(c.unit)
            checks.append(ConstraintCheck(
                name=c.name, expression=c.expression,
                value=finite_or_none(c.value(responses)[0]), lower=c.lower, upper=c.upper,
                unit=c.unit, g=float(np.max(g)) if np.all(np.isfinite(g)) else None,
                satisfied=margin is not None and margin >= -tol, margin=margin,
                tolerance=tol))
        return tuple(checks)

    def floor(self, expression: str) -> float | None:
        """The least value the constraints allow an expression, or None if unbounded.

        Interval arithmetic over the constraints on single responses and on the
        expression itself: for f1 = Cx - Cs with Cx >= 0 and Cs <= -3, the floor is 3. It
        is a bound, not always attained (the responses are coupled through the
        kinematics).
        """
        terms = parse_expression(expression, source="objectives")
        bounds: dict[str, tuple[float, float]] = {}
        for c in self.constraints:
            if len(c.terms) == 1:
                (name, coef), = c.terms.items()
                lo = -math.inf if c.lower is None else c.lower
                hi = math.inf if c.upper is None else c.upper
                lo, hi = (lo / coef, hi / coef) if coef > 0 else (hi / coef, lo / coef)
                old = bounds.get(name, (-math.inf, math.inf))
                bounds[name] = (max(old[0], lo), min(old[1], hi))
        total = 0.0
        for name, coef in terms.items():
            lo, hi = bounds.get(name, (-math.inf, math.inf))
            total += coef * (lo if coef > 0 else hi)
        best = total if math.isfinite(total) else -math.inf
        for c in self.constraints:
            if c.terms == terms and c.lower is not None:
                best = max(best, c.lower)
        return None if not math.isfinite(best) else float(best)


def _set(table: Mapping[str, tuple[str, float | None, float | None]]) -> ConstraintSet:
    return ConstraintSet(tuple(Constraint(name, expression, lower=lower, upper=upper)
                               for name, (expression, lower, upper) in table.items()))


PAPER_CONSTRAINTS = _set(defaults.PAPER_CONSTRAINTS)
"""The source study's constraints: Cx - Cs > 0; Tx - Ts > 0; -4 < Cs < -3; 0 < Cx < 1;
-1 < Ts < 0; 1 < Tx < 2 (deg); 0 < Sm < 15 (mm); 5 < Ctm < 7; -1 < Km < 1 (deg)."""

GUARD_CONSTRAINTS = _set(defaults.GUARD_CONSTRAINTS)
"""Engineering guards over the whole stroke: caster range <= 2 deg, KPI range <= 6 deg,
mechanical trail >= -3 mm everywhere, scrub radius within 8 mm of the baseline's at every
travel point. The paper checks caster and KPI at the design position only, and an
optimiser exploits that (caster swinging 9 deg to 2 deg, trail going negative)."""

SIGN_CONSTRAINTS = _set(defaults.SIGN_CONSTRAINTS)
"""The source study's constraints that hold for any corner: Cx - Cs > 0, Tx - Ts > 0,
-1 < Km < 1 deg (Km is a change from the baseline)."""

RELATIVE_WINDOWS = _set(defaults.RELATIVE_CONSTRAINTS)
"""Windows around the baseline's own values, as changes from them (resolved against a
baseline by :func:`relative`)."""

_GROUPS = {"paper": PAPER_CONSTRAINTS, "guards": GUARD_CONSTRAINTS,
           "signs": SIGN_CONSTRAINTS, "relative": RELATIVE_WINDOWS}

PROFILES: dict[str, ConstraintSet] = {
    name: ConstraintSet(tuple(c for group in groups for c in _GROUPS[group]))
    for name, groups in defaults.CONSTRAINT_PROFILES.items()}
"""Named constraint sets: ``"paper"`` reproduces the source study; ``"paper+guards"`` (the
default) adds :data:`GUARD_CONSTRAINTS`."""

DEFAULT_PROFILE = defaults.CONSTRAINT_PROFILE

DEFAULT_CONSTRAINTS = PROFILES[DEFAULT_PROFILE]
"""The default constraints: the paper's and the stroke-wide guards."""


def profile(name: str, source: str = "constraints", key: str = "profile",
            baseline: Mapping[str, float] | None = None) -> ConstraintSet:
    """The constraint set of a named profile (see :data:`PROFILES`).

    ``baseline``: the baseline's responses, which a relative profile
    (``"relative+guards"``) places its windows around (:func:`relative`).

    Raises
    ------
    InputError
        For an unknown profile name, or a relative profile without the baseline.
    """
    try:
        base = PROFILES[name]
    except KeyError:
        raise InputError(source, key, name,
                         f"unknown constraint profile (expected: {', '.join(PROFILES)})"
                         ) from None
    if "relative" not in defaults.CONSTRAINT_PROFILES[name]:
        return base
    if baseline is None:
        raise InputError(source, key, name, "a relative profile needs the baseline's responses")
    return relative(base, baseline)


def baseline_values(corner: Corner, travel_mm: npt.ArrayLike | None = None
                    ) -> dict[str, float]:
    """The baseline's responses that the windows of :data:`RELATIVE_WINDOWS` are placed
    around (exact kinematics over ``travel_mm``)."""
    from hardpoint.kinematics.responses import evaluate_points

    names = tuple(dict.fromkeys(r for c in RELATIVE_WINDOWS for r in c.terms))
    r, _ = evaluate_points(corner, corner.points[None], travel_mm, names=names)
    return {k: float(v[0]) for k, v in r.items()}


def relative(constraints: ConstraintSet, baseline: Mapping[str, float]) -> ConstraintSet:
    """``constraints`` with each window of :data:`RELATIVE_WINDOWS` placed around the
    baseline's own value of its expression (its bounds read as changes from that value).

    >>> cs = relative(PROFILES["relative+guards"], {"Cs": -3.78, "Cx": 0.2, "Sm": 15.9,
    ...                                              "Ctm": 5.375})
    >>> (cs["Cs"].lower, cs["Cs"].upper, cs["Sm"].upper, cs["Ctm"].lower)
    (-4.28, -3.28, 15.9, 4.375)
    """
    out = constraints
    for c in RELATIVE_WINDOWS:
        if c.name not in out.names:
            continue
        missing = [r for r in c.terms if r not in baseline]
        if missing:
            raise InputError("constraints", c.name, missing,
                             "the baseline's responses lack these")
        value = float(c.value({k: np.array([v]) for k, v in baseline.items()})[0])
        lo = None if c.lower is None else round(value + c.lower, 12)
        hi = None if c.upper is None else round(value + c.upper, 12)
        if lo is not None and hi is not None and lo >= hi:
            hi = lo + 1e-9
        out = out.with_bounds(c.name, lo, hi)
    return out


def used_responses(objectives: Iterable[str], constraints: ConstraintSet) -> tuple[str, ...]:
    """The responses of the stroke that the objectives and the constraints use, in
    :data:`~hardpoint.names.RESPONSES` order: what a screen must rank the variables by (the
    guards at steered positions are not screened; the load-weighted wear ``W_load`` is
    screened by ``W``, the same wear work at the static load).

    >>> used_responses(["Cx - Cs", "Tx - Ts"], PAPER_CONSTRAINTS)
    ('Cs', 'Cx', 'Ts', 'Tx', 'Sm', 'Ctm', 'Km')
    """
    used = set(constraints.responses)
    for text in objectives:
        used.update(parse_expression(text, source="objectives"))
    if used.intersection(LOAD_RESPONSES):
        used.add("W")
    return tuple(r for r in RESPONSES if r in used)


def parse_bounds(spec: str, source: str = "constraints",
                 key: str = "constraint") -> tuple[str, float | None, float | None]:
    """Parse ``"NAME=LO:HI"`` (either side may be empty) into ``(name, lo, hi)``.

    Examples
    --------
    >>> parse_bounds("Cs=-4.5:-3")
    ('Cs', -4.5, -3.0)
    >>> parse_bounds("Tx-Ts=0:")
    ('Tx-Ts', 0.0, None)
    """
    name, eq, rest = spec.partition("=")
    lo_text, colon, hi_text = rest.partition(":")
    if not eq or not colon or not name.strip():
        raise InputError(source, key, spec, "expected NAME=LO:HI with LO or HI possibly empty")

    def number(text: str) -> float | None:
        if not text.strip():
            return None
        try:
            value = float(text)
        except ValueError:
            raise InputError(source, key, spec, f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise InputError(source, key, spec, "bounds must be finite")
        return value

    return name.strip(), number(lo_text), number(hi_text)


def configured(base: ConstraintSet = DEFAULT_CONSTRAINTS, *,
               bounds: Iterable[tuple[str, float | None, float | None]] = (),
               remove: Iterable[str] = (), source: str = "constraints") -> ConstraintSet:
    """Return ``base`` with new bounds for some constraints and others removed.

    A name in ``bounds`` that is not in ``base`` but is a response expression (``"Km"``,
    ``"Cx - Cs"``) adds a new constraint; both bounds empty removes it.
    """
    out = base
    for name, lo, hi in bounds:
        if lo is None and hi is None:
            out = out.without(name)
        elif name in out.names:
            out = out.with_bounds(name, lo, hi)
        else:
            out = out.with_constraint(Constraint(name, name, lower=lo, upper=hi))
    for name in remove:
        if name not in out.names:
            raise InputError(source, "remove", name,
                             f"unknown constraint (expected: {', '.join(out.names)})")
        out = out.without(name)
    return out


__all__ = ["DEFAULT_CONSTRAINTS", "DEFAULT_PROFILE", "DEFAULT_SLACK", "GUARD_CONSTRAINTS",
           "PAPER_CONSTRAINTS", "PROFILES", "Bounded", "Constraint", "ConstraintCheck",
           "ConstraintSet", "Slack", "configured", "interval_text", "parse_bounds",
           "parse_expression", "profile", "used_responses"]
