"""Thermal alignment: a corner's responses and constraints at its two extreme temperatures.

The corner is aligned at the reference temperature and not re-aligned; at each extreme its
parts grow by their own coefficients and it is re-assembled
(:mod:`hardpoint.kinematics.thermal`). Its responses there come from the same fused kernel
as every other response, with the static alignment the knuckle then carries
(``static_deg``); Km and the scrub guard stay measured against the baseline at the reference
temperature. The constraints on responses outside the stroke's kernel (the guards at full
lock, the load-weighted wear) are judged at the reference temperature only.

:func:`thermal_states` evaluates a batch of designs at the reference and both extremes in
one kernel call (the optimisation's ``thermal = true``); :func:`thermal_alignment` gives
one corner's :class:`ThermalResult` (``thermal.json``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar, NamedTuple

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import MATERIAL_DEFAULTS, Corner, Materials
from hardpoint.io.codec import Coded, at
from hardpoint.io.documents import Document
from hardpoint.kinematics.thermal import expand_points, scale_factors
from hardpoint.names import POINTS, RESPONSES
from hardpoint.optim.constraints import DEFAULT_SLACK, ConstraintSet, Slack

if TYPE_CHECKING:
    from hardpoint.kinematics.response_kernel import FusedResponses


STATES: tuple[str, str, str] = ("cold", "reference", "hot")
"""The temperatures a corner is judged at, in this order."""

TEMPERATURE_KEYS: dict[str, str] = {"cold": "cold_temperature_c",
                                    "reference": "reference_temperature_c",
                                    "hot": "hot_temperature_c"}


def state_suffix(state: str, materials: Materials) -> str:
    """The label of a state's constraint columns, e.g. ``"@-170C"``."""
    return f"@{materials.value(TEMPERATURE_KEYS[state]):+g}C"


@dataclass(frozen=True, eq=False)
class StateBatch:
    """A batch of designs evaluated at several temperatures (see :func:`thermal_states`).

    Attributes
    ----------
    responses : dict of str to dict of str to ndarray
        State -> response -> (n,).
    ok : dict of str to ndarray of bool
        State -> whether each design assembles there with finite responses (n,).
    static_deg : dict of str to (ndarray, ndarray)
        State -> static camber and toe (n,) each, deg.
    points : dict of str to ndarray
        State -> re-assembled hardpoints (n, 11, 3), mm.
    """

    responses: dict[str, dict[str, FloatArray]]
    ok: dict[str, BoolArray]
    static_deg: dict[str, tuple[FloatArray, FloatArray]]
    points: dict[str, FloatArray]


def thermal_states(kernel: FusedResponses, corner: Corner, points: npt.ArrayLike,
                   materials: Materials, states: tuple[str, ...] = STATES) -> StateBatch:
    """Responses of designs (n, 11, 3) mm at ``states``, in one call of ``kernel``.

    ``kernel`` is prepared for ``corner`` (the baseline at the reference temperature);
    ``corner``'s wheel gives the static alignment set at the reference temperature.
    """
    pts = np.asarray(points, dtype=np.float64)
    pts = pts[None] if pts.ndim == 2 else pts
    n, w = pts.shape[0], corner.wheel
    static = (w.static_camber_deg, w.static_toe_deg)
    expanded = [expand_points(pts, scale_factors(materials, materials.value(
        TEMPERATURE_KEYS[state])), static, corner.side) for state in states]
    out = kernel(np.concatenate([e.points for e in expanded]),
                 static_deg=(np.concatenate([e.static_camber_deg for e in expanded]),
                             np.concatenate([e.static_toe_deg for e in expanded])))
    batch = StateBatch({}, {}, {}, {})
    for i, (state, e) in enumerate(zip(states, expanded, strict=True)):
        rows = slice(i * n, (i + 1) * n)
        r = {k: np.asarray(v[rows], dtype=np.float64) for k, v in out.responses.items()}
        finite = np.all([np.isfinite(r[k]) for k in r], axis=0)
        batch.responses[state] = r
        batch.ok[state] = np.asarray(out.ok[rows] & finite & e.ok, dtype=bool)
        batch.static_deg[state] = (e.static_camber_deg, e.static_toe_deg)
        batch.points[state] = e.points
    return batch


class Scales(NamedTuple):
    """Length ratios of the chassis, the arms and the knuckle to the reference, -."""

    chassis: float
    arms: float
    knuckle: float


@dataclass(frozen=True)
class ThermalState(Coded):
    """One corner at one temperature.

    Attributes
    ----------
    state : {"cold", "reference", "hot"}
    temperature_c : float
        degC.
    scales : Scales
        Length ratios of the chassis, the arms and the knuckle to the reference, -.
    static_camber_deg, static_toe_deg : float
        Camber and toe at the design position, deg (the alignment set at the reference
        temperature, as the knuckle then carries it).
    responses : dict of str to float
        Every response of :data:`~hardpoint.names.RESPONSES` (NaN if it cannot assemble).
    constraints : dict of str to float
        Value of each constraint's expression, in its unit.
    margins : dict of str to float
        Signed distance of each to its nearer bound (negative: violated by that much).
    met : bool
        Assembles and meets every constraint within the feasibility tolerance.
    point_shift_mm : dict of str to (float, float, float)
        Each hardpoint's move from the drawing, mm.
    """

    state: str
    temperature_c: float
    scales: Scales
    static_camber_deg: float
    static_toe_deg: float
    responses: dict[str, float] = field(metadata=at(null=math.nan))
    constraints: dict[str, float] = field(metadata=at(null=math.nan))
    margins: dict[str, float] = field(metadata=at(null=math.nan))
    met: bool
    point_shift_mm: dict[str, tuple[float, float, float]]


@dataclass(frozen=True)
class ThermalResult(Document):
    """``thermal.json``: one corner at the reference temperature and at both extremes.

    Attributes
    ----------
    corner : str
    materials : dict of str to float
        Every :class:`~hardpoint.corner.Materials` value used.
    assumptions : tuple of str
        The defaulted ones, with the reason for each.
    constraints : dict of str to str
        Each constraint judged at the extremes, in words.
    reference_only : tuple of str
        Constraints not judged here: those on the guards at full lock or the
        load-weighted wear (the optimiser judges them at the reference temperature only).
    states : tuple of ThermalState
        Cold, reference and hot, in this order.
    """

    KIND: ClassVar[str] = "thermal"
    VERSION: ClassVar[int] = 1

    corner: str
    materials: dict[str, float]
    assumptions: tuple[str, ...]
    constraints: dict[str, str]
    reference_only: tuple[str, ...]
    states: tuple[ThermalState, ...]

    def state(self, name: str) -> ThermalState:
        """The state called ``name`` (``"cold"``, ``"reference"`` or ``"hot"``)."""
        return next(s for s in self.states if s.state == name)

    def change(self, state: str, key: str) -> float:
        """``key`` at ``state`` minus at the reference: a response, a constraint's value, or
        ``"static_camber_deg"`` / ``"static_toe_deg"``."""
        a, b = self.state(state), self.state("reference")
        if key in ("static_camber_deg", "static_toe_deg"):
            return float(getattr(a, key) - getattr(b, key))
        table = "responses" if key in a.responses else "constraints"
        return float(getattr(a, table)[key] - getattr(b, table)[key])


def thermal_alignment(corner: Corner, constraints: ConstraintSet, kernel: FusedResponses,
                      tolerance: Slack = DEFAULT_SLACK) -> ThermalResult:
    """``corner`` at its reference temperature and both extremes.

    Parameters
    ----------
    corner : Corner
        Its ``materials`` (or the defaults) give the coefficients and temperatures.
    constraints : ConstraintSet
        Judged at each temperature (those on the guards at full lock or the
        load-weighted wear only at the reference).
    kernel : FusedResponses
        Prepared for ``corner.reference()`` (the baseline of Km and the scrub guard) and the
        stroke.
    tolerance : Slack
        How far outside a bound still counts as met.
    """
    materials = corner.materials or Materials()
    judged = constraints.stroke_only()
    batch = thermal_states(kernel, corner, corner.points, materials)
    states = []
    for name in STATES:
        t = materials.value(TEMPERATURE_KEYS[name])
        r = batch.responses[name]
        with np.errstate(invalid="ignore"):
            met = bool(batch.ok[name][0] and np.all(judged.g_tolerant(r, tolerance) <= 0.0))
        camber, toe = batch.static_deg[name]
        states.append(ThermalState(
            state=name, temperature_c=t, scales=Scales(*scale_factors(materials, t)),
            static_camber_deg=float(camber[0]), static_toe_deg=float(toe[0]),
            responses={k: float(r[k][0]) for k in RESPONSES if k in r},
            constraints={c.name: float(c.value(r)[0]) for c in judged},
            margins={c.name: float(c.margin(r)[0]) for c in judged}, met=met,
            point_shift_mm={p: (float(d[0]), float(d[1]), float(d[2])) for p, d in
                            zip(POINTS, batch.points[name][0] - corner.points, strict=True)}))
    return ThermalResult(
        corner=corner.name, materials={k: materials.value(k) for k in MATERIAL_DEFAULTS},
        assumptions=materials.assumptions,
        constraints={c.name: c.describe() for c in judged},
        reference_only=tuple(c.name for c in constraints if c.name not in judged.names),
        states=tuple(states))


__all__ = ["STATES", "TEMPERATURE_KEYS", "StateBatch", "ThermalResult", "ThermalState",
           "state_suffix", "thermal_alignment", "thermal_states"]
