"""``robust/comparison.json``: the typed document of a study's nominal-against-robust
comparison (built by :func:`hardpoint.optim.robust.compare_as_built`, written and read here).

The baseline, the nominal optimum and the robust optimum are judged as built: each is
evaluated at its drawn hardpoints and over the same *check* tolerance samples (drawn
afresh, not the samples the robust search optimised over, so the robust design's figures
are not flattered by the samples it was tuned to), and also over the search's own samples.

Keys: ``"kind"``, ``"version"``, ``"settings"`` (the robust settings of the search: samples,
quantile or k_sigma, min_yield, seed, and the check samples and their seed), ``"statistic"``
(e.g. ``"q0.95"``), ``"objectives"`` (expressions), ``"constraints"`` (name, expression,
bounds), ``"tolerances"`` (in words), ``"travel_mm"``, ``"percentiles"``, ``"confidence"``
(of the yields' intervals), ``"executor"`` and ``"designs"`` (per design: label, hardpoints,
responses and objectives as drawn, the robust statistic of each objective over the check
and the search samples, the yield with its binomial interval over both, the share of check
samples meeting each constraint on its own and that assemble, the spread of every objective
and response, and the camber and toe percentile bands over the travel).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.io.codec import Coded, at, decode
from hardpoint.io.documents import Document, Fields, finite_or_none

Row = tuple[float | None, ...]

BASELINE = "baseline"
NOMINAL_OPTIMUM = "nominal optimum"
ROBUST_OPTIMUM = "robust optimum"
"""The labels of a study's three designs."""


def _row(values: npt.ArrayLike) -> Row:
    return tuple(finite_or_none(v) for v in np.asarray(values, dtype=np.float64).ravel())


def _array(rows: Sequence[Row]) -> FloatArray:
    """Rows of numbers or None as a float array (None -> NaN)."""
    return np.array([[np.nan if v is None else v for v in r] for r in rows], dtype=np.float64)


@dataclass(frozen=True)
class Spread(Coded):
    """One quantity over the built corners that assemble: mean, sample standard deviation,
    the percentiles of :attr:`RobustComparison.percentiles` (keys ``"p5"`` ...) and the count."""

    mean: float | None
    std: float | None
    percentiles: dict[str, float | None]
    n: int


@dataclass(frozen=True)
class YieldEstimate(Coded):
    """Share of the samples whose built corner assembles and meets every constraint, with
    its exact binomial (Clopper-Pearson) confidence interval."""

    value: float
    low: float = field(metadata=at("ci_low"))
    high: float = field(metadata=at("ci_high"))
    passed: int
    n: int


@dataclass(frozen=True)
class ConstraintLimit(Coded):
    """One constraint of the yield: bounds (None: open) on a response expression."""

    name: str
    expression: str
    lower: float | None
    upper: float | None


@dataclass(frozen=True)
class BuiltDesign(Coded):
    """One design as drawn and as built.

    Attributes
    ----------
    label : str
        ``"baseline"``, ``"nominal optimum"`` or ``"robust optimum"`` in a study.
    points_mm : tuple of (x, y, z)
        Its 11 hardpoints, mm (order of :data:`hardpoint.names.POINTS`).
    nominal : dict of str to float or None
        Every response as drawn (None: cannot assemble).
    nominal_objectives : tuple of float or None
        Each objective as drawn.
    robust_objectives, search_objectives : tuple of float or None
        The robust statistic of each objective over the check samples and over the
        search's samples (None: fewer than 2 samples assemble).
    yield_, search_yield : YieldEstimate
        Over the check samples and over the search's samples.
    per_constraint : dict of str to float
        Share of the check samples that assemble and meet each constraint on its own.
    assembled_share : float
        Share of the check samples that assemble.
    objective_spread : tuple of Spread
        Each objective over the check samples.
    response_spread : dict of str to Spread
        Each response over the check samples.
    camber_band_deg, toe_band_deg : tuple of rows
        One row per percentile, one value per travel sample (deg).
    nominal_camber_deg, nominal_toe_deg : row
        The curves as drawn.
    """

    label: str
    points_mm: tuple[tuple[float, float, float], ...]
    nominal: dict[str, float | None]
    nominal_objectives: Row
    robust_objectives: Row
    search_objectives: Row
    yield_: YieldEstimate = field(metadata=at("yield"))
    search_yield: YieldEstimate
    per_constraint: dict[str, float]
    assembled_share: float
    objective_spread: tuple[Spread, ...]
    response_spread: dict[str, Spread]
    camber_band_deg: tuple[Row, ...]
    toe_band_deg: tuple[Row, ...]
    nominal_camber_deg: Row
    nominal_toe_deg: Row

    def band(self, metric: str) -> FloatArray:
        """``"camber_deg"`` or ``"toe_deg"`` percentile band, (n_percentiles, n_travel),
        NaN where undefined."""
        return _array(self.camber_band_deg if metric == "camber_deg" else self.toe_band_deg)

    def curve(self, metric: str) -> FloatArray:
        """The drawn design's ``"camber_deg"`` or ``"toe_deg"`` curve, (n_travel,)."""
        return np.asarray(_array([self.nominal_camber_deg if metric == "camber_deg"
                                  else self.nominal_toe_deg])[0], dtype=np.float64)


@dataclass(frozen=True)
class RobustComparison(Document):
    """The document ``robust/comparison.json`` of a study (see the module docstring).

    Attributes
    ----------
    samples, seed : int
        The search's common tolerance samples and their seed.
    quantile, k_sigma : float or None
        The robust statistic (one of them is set).
    min_yield : float or None
        The search's yield constraint.
    check_samples, check_seed : int
        The fresh samples every design is judged over here, and their seed.
    statistic : str
        The statistic in words (``"q0.95"``, ``"mean+2sigma"``).
    objectives : tuple of str
        The objective expressions (minimised).
    constraints : tuple of ConstraintLimit
    tolerances : str
        The tolerances sampled, in words.
    travel_mm : tuple of float
    percentiles : tuple of float
        Of the spreads and the bands, %.
    confidence : float
        Level of the yields' confidence intervals.
    executor : str
        Where the check ran (in-process, a cluster).
    designs : tuple of BuiltDesign
        The baseline first.
    """

    KIND: ClassVar[str] = "hardpoint.robust_comparison"
    VERSION: ClassVar[int] = 1

    samples: int = field(metadata=at("settings.samples"))
    quantile: float | None = field(metadata=at("settings.quantile"))
    k_sigma: float | None = field(metadata=at("settings.k_sigma"))
    min_yield: float | None = field(metadata=at("settings.min_yield"))
    seed: int = field(metadata=at("settings.seed"))
    check_samples: int = field(metadata=at("settings.check_samples"))
    check_seed: int = field(metadata=at("settings.check_seed"))
    statistic: str
    objectives: tuple[str, ...]
    constraints: tuple[ConstraintLimit, ...]
    tolerances: str
    travel_mm: tuple[float, ...]
    percentiles: tuple[float, ...]
    confidence: float
    executor: str
    designs: tuple[BuiltDesign, ...]

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(d.label for d in self.designs)

    def design(self, label: str) -> BuiltDesign:
        """The design called ``label``."""
        for d in self.designs:
            if d.label == label:
                return d
        raise KeyError(label)

    @classmethod
    def _from_fields(cls, f: Fields) -> RobustComparison:
        doc = decode(cls, f)
        rows = f.rows("designs")
        for i, d in enumerate(doc.designs):
            if len(d.points_mm) != 11:
                raise rows[i].fail("points_mm", "must be 11 points of 3 numbers, mm")
            for key, row in (("nominal_objectives", d.nominal_objectives),
                             ("robust_objectives", d.robust_objectives),
                             ("search_objectives", d.search_objectives)):
                if len(row) != len(doc.objectives):
                    raise f.fail("designs", f"{d.label}: {key} needs one value per objective "
                                            f"({len(doc.objectives)})")
        return doc


__all__ = ["BASELINE", "NOMINAL_OPTIMUM", "ROBUST_OPTIMUM", "BuiltDesign", "ConstraintLimit",
           "RobustComparison", "Spread", "YieldEstimate"]
