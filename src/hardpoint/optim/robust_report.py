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
from dataclasses import dataclass
from typing import Any, ClassVar, TypeGuard

import numpy as np
import numpy.typing as npt

from hardpoint.io.documents import Document, Fields, finite_or_none

FloatArray = npt.NDArray[np.float64]
Row = tuple[float | None, ...]

BASELINE = "baseline"
NOMINAL_OPTIMUM = "nominal optimum"
ROBUST_OPTIMUM = "robust optimum"
"""The labels of a study's three designs."""


def _row(values: npt.ArrayLike) -> Row:
    return tuple(finite_or_none(v) for v in np.asarray(values, dtype=np.float64).ravel())


def _is_row(value: object) -> TypeGuard[list[float | None]]:
    return isinstance(value, list) and all(
        v is None or (isinstance(v, int | float) and not isinstance(v, bool)) for v in value)


def _nullable_numbers(f: Fields, key: str) -> Row:
    value = f.data.get(key)
    if not _is_row(value):
        raise f.fail(key, "must be a list of numbers or nulls")
    return tuple(None if v is None else float(v) for v in value)


def _number_rows(f: Fields, key: str) -> tuple[Row, ...]:
    value = f.data.get(key)
    if not isinstance(value, list) or not all(_is_row(r) for r in value):
        raise f.fail(key, "must be a list of rows of numbers or nulls")
    return tuple(tuple(None if v is None else float(v) for v in r) for r in value)


def _array(rows: Sequence[Row]) -> FloatArray:
    """Rows of numbers or None as a float array (None -> NaN)."""
    return np.array([[np.nan if v is None else v for v in r] for r in rows], dtype=np.float64)


@dataclass(frozen=True)
class Spread:
    """One quantity over the built corners that assemble: mean, sample standard deviation,
    the percentiles of :attr:`RobustComparison.percentiles` (keys ``"p5"`` ...) and the count."""

    mean: float | None
    std: float | None
    percentiles: dict[str, float | None]
    n: int

    def to_dict(self) -> dict[str, Any]:
        return {"mean": self.mean, "std": self.std, "percentiles": dict(self.percentiles),
                "n": self.n}

    @classmethod
    def from_fields(cls, f: Fields) -> Spread:
        p = f.sub("percentiles")
        return cls(f.number("mean"), f.number("std"), {k: p.number(k) for k in p.data},
                   f.integer("n"))


@dataclass(frozen=True)
class YieldEstimate:
    """Share of the samples whose built corner assembles and meets every constraint, with
    its exact binomial (Clopper-Pearson) confidence interval."""

    value: float
    low: float
    high: float
    passed: int
    n: int

    def to_dict(self) -> dict[str, Any]:
        return {"value": self.value, "ci_low": self.low, "ci_high": self.high,
                "passed": self.passed, "n": self.n}

    @classmethod
    def from_fields(cls, f: Fields) -> YieldEstimate:
        return cls(f.real("value"), f.real("ci_low"), f.real("ci_high"), f.integer("passed"),
                   f.integer("n"))


@dataclass(frozen=True)
class ConstraintLimit:
    """One constraint of the yield: bounds (None: open) on a response expression."""

    name: str
    expression: str
    lower: float | None
    upper: float | None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "expression": self.expression, "lower": self.lower,
                "upper": self.upper}

    @classmethod
    def from_fields(cls, f: Fields) -> ConstraintLimit:
        return cls(f.text("name"), f.text("expression"), f.number("lower"), f.number("upper"))


@dataclass(frozen=True)
class BuiltDesign:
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
    yield_: YieldEstimate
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

    def to_dict(self) -> dict[str, Any]:
        return {
            "label": self.label, "points_mm": [list(p) for p in self.points_mm],
            "nominal": dict(self.nominal), "nominal_objectives": list(self.nominal_objectives),
            "robust_objectives": list(self.robust_objectives),
            "search_objectives": list(self.search_objectives),
            "yield": self.yield_.to_dict(), "search_yield": self.search_yield.to_dict(),
            "per_constraint": dict(self.per_constraint),
            "assembled_share": self.assembled_share,
            "objective_spread": [s.to_dict() for s in self.objective_spread],
            "response_spread": {k: s.to_dict() for k, s in self.response_spread.items()},
            "camber_band_deg": [list(r) for r in self.camber_band_deg],
            "toe_band_deg": [list(r) for r in self.toe_band_deg],
            "nominal_camber_deg": list(self.nominal_camber_deg),
            "nominal_toe_deg": list(self.nominal_toe_deg),
        }

    @classmethod
    def from_fields(cls, f: Fields) -> BuiltDesign:
        pts = f.data.get("points_mm")
        if (not isinstance(pts, list) or len(pts) != 11 or not all(
                isinstance(p, list) and len(p) == 3
                and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)
                for p in pts)):
            raise f.fail("points_mm", "must be 11 points of 3 numbers, mm")
        nominal = f.sub("nominal")
        share = f.sub("per_constraint")

        return cls(
            label=f.text("label"),
            points_mm=tuple((float(p[0]), float(p[1]), float(p[2])) for p in pts),
            nominal={k: nominal.number(k) for k in nominal.data},
            nominal_objectives=_nullable_numbers(f, "nominal_objectives"),
            robust_objectives=_nullable_numbers(f, "robust_objectives"),
            search_objectives=_nullable_numbers(f, "search_objectives"),
            yield_=YieldEstimate.from_fields(f.sub("yield")),
            search_yield=YieldEstimate.from_fields(f.sub("search_yield")),
            per_constraint={k: share.real(k) for k in share.data},
            assembled_share=f.real("assembled_share"),
            objective_spread=tuple(Spread.from_fields(r) for r in f.rows("objective_spread")),
            response_spread={k: Spread.from_fields(s) for k, s in
                             f.sub("response_spread").items()},
            camber_band_deg=_number_rows(f, "camber_band_deg"),
            toe_band_deg=_number_rows(f, "toe_band_deg"),
            nominal_camber_deg=_nullable_numbers(f, "nominal_camber_deg"),
            nominal_toe_deg=_nullable_numbers(f, "nominal_toe_deg"))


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

    samples: int
    quantile: float | None
    k_sigma: float | None
    min_yield: float | None
    seed: int
    check_samples: int
    check_seed: int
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

    def body(self) -> dict[str, Any]:
        return {
            "settings": {"samples": self.samples, "quantile": self.quantile,
                         "k_sigma": self.k_sigma, "min_yield": self.min_yield,
                         "seed": self.seed, "check_samples": self.check_samples,
                         "check_seed": self.check_seed},
            "statistic": self.statistic, "objectives": list(self.objectives),
            "constraints": [c.to_dict() for c in self.constraints],
            "tolerances": self.tolerances, "travel_mm": list(self.travel_mm),
            "percentiles": list(self.percentiles), "confidence": self.confidence,
            "executor": self.executor, "designs": [d.to_dict() for d in self.designs]}

    @classmethod
    def _from_fields(cls, f: Fields) -> RobustComparison:
        s = f.sub("settings")
        designs = tuple(BuiltDesign.from_fields(r) for r in f.rows("designs"))
        objectives = f.texts("objectives")
        for d in designs:
            for key, row in (("nominal_objectives", d.nominal_objectives),
                             ("robust_objectives", d.robust_objectives),
                             ("search_objectives", d.search_objectives)):
                if len(row) != len(objectives):
                    raise f.fail("designs", f"{d.label}: {key} needs one value per objective "
                                            f"({len(objectives)})")
        return cls(
            samples=s.integer("samples"), quantile=s.number("quantile"),
            k_sigma=s.number("k_sigma"), min_yield=s.number("min_yield"),
            seed=s.integer("seed"), check_samples=s.integer("check_samples"),
            check_seed=s.integer("check_seed"), statistic=f.text("statistic"),
            objectives=objectives,
            constraints=tuple(ConstraintLimit.from_fields(r) for r in f.rows("constraints")),
            tolerances=f.text("tolerances"), travel_mm=f.numbers("travel_mm"),
            percentiles=f.numbers("percentiles"), confidence=f.real("confidence"),
            executor=f.text("executor"), designs=designs)


__all__ = ["BASELINE", "NOMINAL_OPTIMUM", "ROBUST_OPTIMUM", "BuiltDesign", "ConstraintLimit",
           "RobustComparison", "Spread", "YieldEstimate"]
