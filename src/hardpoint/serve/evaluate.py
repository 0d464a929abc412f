"""Everything the page shows about a design, beside its baseline.

An :class:`Evaluator` solves the baseline once; each call then solves the current design
through the stroke (:func:`hardpoint.kinematics.sweep.sweep_batch` with the derivative
metrics, so every curve is the one ``hardpoint sweep`` writes), takes all its responses
(:func:`hardpoint.kinematics.responses.responses`: the paper's, the stroke-wide guards and
the wear work), the constraint status with margins, and the brush-model wear work along the
stroke. A design that cannot assemble is reported with where and why; nothing is raised.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint.corner import Corner, Tyre, Vehicle, Wheel
from hardpoint.errors import InputError
from hardpoint.io.corner_file import check_points
from hardpoint.kinematics.responses import baseline_kpi_deg, responses
from hardpoint.kinematics.sweep import METRICS, Sweep, sweep_batch
from hardpoint.names import RESPONSES
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS, ConstraintCheck, ConstraintSet
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import SweepWear, wear_of_sweep

CURVE_METRICS: tuple[str, ...] = (
    "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "trail_mm", "scrub_radius_mm",
    "half_track_change_mm", "wheel_center_x_shift_mm",
)
"""The alignment curves the page draws against travel (the last: the wheel recession, which
the ``recession_range_mm`` guard holds)."""

LABELS = ("baseline", "current")

WEAR_FIGURES: dict[str, str] = {"W": "comprehensive_nmm", "W_camber": "camber_part_nmm",
                                "W_toe": "toe_part_nmm"}
"""The wear responses and the :class:`~hardpoint.tyre.wear.WearSummary` figure each one is."""

KINEMATIC_RESPONSES: tuple[str, ...] = tuple(n for n in RESPONSES if n not in WEAR_FIGURES)


@dataclass(frozen=True)
class Evaluation:
    """Baseline and current design side by side.

    Attributes
    ----------
    sweeps : tuple of Sweep
        Single-corner sweeps of (baseline, current); the current one is NaN from its failing
        travel on.
    failure : str or None
        Where and why the current design cannot assemble (None if it can).
    responses : dict of str to (float, float)
        Each response for (baseline, current), NaN where there is none.
    constraints : tuple of tuple of ConstraintCheck
        Each constraint's check of (baseline, current); ``value`` is None for a design
        that cannot assemble.
    wear : tuple of (SweepWear or None)
        Wear along the stroke of (baseline, current); None for a design that cannot assemble.
    tyre : TyreModel
        The brush model of the baseline's tyre at its static load.
    """

    sweeps: tuple[Sweep, Sweep]
    failure: str | None
    responses: dict[str, tuple[float, float]]
    constraints: tuple[tuple[ConstraintCheck, ...], tuple[ConstraintCheck, ...]]
    wear: tuple[SweepWear | None, SweepWear | None]
    tyre: TyreModel = field(repr=False)

    @property
    def ok(self) -> bool:
        """True if the current design assembles through the whole stroke."""
        return self.failure is None


def _single(batch: Sweep, d: int) -> Sweep:
    """Design ``d`` of a batch sweep as a single-corner sweep (NaN where unsolved)."""
    return Sweep(travel_mm=batch.travel_mm, rack_mm=batch.rack_mm, ok=batch.ok[d],
                 failure=(batch.failure[d],), residual_mm=batch.residual_mm[d],
                 travel_residual_mm=batch.travel_residual_mm[d], poses=batch.poses,
                 **{name: getattr(batch, name)[d] for name in METRICS})


@functools.lru_cache(maxsize=8)
def _tyre_of(wheel: Wheel, vehicle: Vehicle, tyre_data: Tyre, name: str) -> TyreModel:
    return TyreModel.from_corner(Corner(np.zeros((11, 3)), wheel, vehicle, tyre_data, name))


class Evaluator:
    """Evaluations of designs against one baseline, whose own results are computed once.

    Parameters
    ----------
    baseline : Corner
        Supplies wheel, vehicle and tyre data, the KPI that ``Km`` and the scrub curve that
        ``scrub_change_max_mm`` are measured from.
    travel_mm : array_like, optional
        Stroke; default +/-120 mm in 241 points.
    constraints : ConstraintSet
        The constraints to rate (default the method's).
    """

    def __init__(self, baseline: Corner, *, travel_mm: npt.ArrayLike | None = None,
                 constraints: ConstraintSet = DEFAULT_CONSTRAINTS) -> None:
        self.baseline = baseline
        self.travel_mm = travel_mm
        self.constraints = constraints
        self.tyre = _tyre_of(baseline.wheel, baseline.vehicle, baseline.tyre, baseline.name)
        self.kpi_deg = baseline_kpi_deg(baseline)
        batch = sweep_batch(baseline, None, travel_mm, derivatives=True)
        self.scrub_mm = batch.scrub_radius_mm[0]
        self.sweep, self.failure, self.responses, self.wear = self._rate(batch, LABELS[0])
        self.checks = constraints.report({k: np.array([v]) for k, v in self.responses.items()})

    def _rate(self, batch: Sweep, label: str) -> tuple[Sweep, str | None, dict[str, float],
                                                      SweepWear | None]:
        resp = responses(batch, self.kpi_deg, baseline_scrub_mm=self.scrub_mm,
                         names=KINEMATIC_RESPONSES)
        failure = batch.failure[0]
        if failure is None and not bool(batch.ok[0].all()):
            failure = "a travel sample could not be solved"
        single = _single(batch, 0)
        values = {k: float(v[0]) if failure is None else math.nan for k, v in resp.items()}
        # the wear responses are the stroke means of the wear along the sweep (their
        # definition in hardpoint.kinematics.responses); the page needs the curve anyway
        wear = wear_of_sweep(single, self.tyre, name=label) if failure is None else None
        for name, figure in WEAR_FIGURES.items():
            values[name] = (float(getattr(wear.summary, figure)) if wear is not None
                            else math.nan)
        return single, failure, values, wear

    def __call__(self, points: npt.ArrayLike) -> Evaluation:
        """Solve, rate and wear-rate the design ``points`` (11, 3), mm, beside the baseline."""
        current = np.asarray(points, dtype=np.float64)
        try:
            check_points("design", current)
        except InputError as exc:
            # geometry that is no corner at all is not handed to the solver
            nan = np.full(self.sweep.travel_mm.shape, np.nan)
            unsolved: dict[str, Any] = {name: nan for name in METRICS}
            sw = dataclasses.replace(self.sweep, ok=np.zeros(nan.shape, dtype=bool),
                                     failure=(str(exc),), **unsolved)
            failure: str | None = str(exc)
            values = {k: math.nan for k in self.responses}
            wear = None
        else:
            batch = sweep_batch(self.baseline, current[None], self.travel_mm, derivatives=True)
            sw, failure, values, wear = self._rate(batch, LABELS[1])
        checks = self.constraints.report({k: np.array([v]) for k, v in values.items()})
        return Evaluation(
            sweeps=(self.sweep, sw), failure=failure,
            responses={k: (v, values[k]) for k, v in self.responses.items()},
            constraints=(self.checks, checks), wear=(self.wear, wear), tyre=self.tyre)


def evaluate(baseline: Corner, points: npt.ArrayLike, *,
             travel_mm: npt.ArrayLike | None = None,
             constraints: ConstraintSet = DEFAULT_CONSTRAINTS) -> Evaluation:
    """Solve, rate and wear-rate the baseline and the current design ``points`` (11, 3), mm
    (one-off :class:`Evaluator`; see there for the parameters)."""
    return Evaluator(baseline, travel_mm=travel_mm, constraints=constraints)(points)


__all__ = ["CURVE_METRICS", "Evaluation", "Evaluator",
           "evaluate"]
