"""Manufacturing-tolerance Monte Carlo: how a built corner's responses scatter.

Each coordinate of a hardpoint with a tolerance (:class:`hardpoint.corner.Tolerances`) is
offset from its nominal value by an independent draw of its distribution. The draws come
from a seeded scrambled Sobol sequence or a Latin hypercube (``scipy.stats.qmc``) on the
unit cube, mapped through each distribution's inverse CDF. Every sample is solved with the
exact kinematics (:func:`hardpoint.kinematics.responses.evaluate_points`) in chunks on an
:mod:`executor <hardpoint.executor>`; the numbers do not depend on the executor.

Outputs (:class:`ToleranceResult`):

* each response's mean, standard deviation and percentiles over the samples that assemble;
* the yield: the share of *all* samples that assemble and meet every constraint, with its
  exact (Clopper-Pearson) binomial confidence interval. A sample that cannot assemble
  counts as a failure of the yield and is reported with its reason, never dropped;
* the contribution of each tolerance to each response's variance. ``"regression"`` (from
  the same samples): a least-squares linear fit of the response on the offsets; for
  independent inputs and a linear response the first-order variance share of input i is
  ``b_i^2 var(x_i) / var(y)``, and ``R^2`` says how linear the response is (the shares
  sum to ``R^2`` but for the cross terms of the samples' small correlations).
  ``"sobol"``: SALib's Sobol first-order and total indices on a Saltelli design
  (``N (d + 2)`` runs for base sample N and d toleranced coordinates);
* percentile bands of the camber and toe curves over the travel, against the nominal curve.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol, overload

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import Corner, Tolerances
from hardpoint.defaults import (
    MANUFACTURING_TOLERANCE_MM,
    TOLERANCE_METHOD,
    TOLERANCE_METHODS,
    TOLERANCE_SAMPLER,
    TOLERANCE_SAMPLERS,
    TOLERANCE_SAMPLES,
)
from hardpoint.errors import InputError
from hardpoint.executor import (
    ChunkPlan,
    Executor,
    InProcessExecutor,
    concatenate,
    in_batches,
    run_chunked,
)
from hardpoint.names import RESPONSES, variable_index
from hardpoint.values import by_value

DEFAULT_TOLERANCE_MM = MANUFACTURING_TOLERANCE_MM
"""Tolerance of every coordinate when a corner file has no ``[tolerances]`` table (see
:mod:`hardpoint.defaults`)."""

DEFAULT_SAMPLES = TOLERANCE_SAMPLES
SAMPLERS: tuple[str, ...] = TOLERANCE_SAMPLERS
METHODS: tuple[str, ...] = TOLERANCE_METHODS
PERCENTILES: tuple[float, ...] = (1.0, 5.0, 50.0, 95.0, 99.0)
"""Percentiles reported for every response and drawn as the curve bands."""

BAND_SAMPLES = 20_000
"""The camber and toe bands are computed from at most this many samples (the first ones;
the curves of more samples would not change a percentile band visibly but cost memory)."""

SUB_BATCH = 256
"""Designs per call of the kinematics inside a chunk: larger batches are slower per design
(their intermediate arrays no longer fit in the caches)."""

CONFIDENCE = 0.95
"""Level of the yield's binomial confidence interval."""

_U_EPS = 2.0 ** -53


class ConstraintLike(Protocol):
    """A constraint on response expressions, such as
    :class:`hardpoint.optim.constraints.Constraint`."""

    @property
    def name(self) -> str: ...

    def g(self, responses: Mapping[str, npt.ArrayLike]) -> FloatArray: ...

    def describe(self) -> str: ...


def coordinate_index(tolerances: Tolerances) -> tuple[tuple[int, int], ...]:
    """``(row, col)`` in the (11, 3) point array of each toleranced coordinate."""
    return tuple(variable_index(v) for v in tolerances.coordinates)


def offsets_from_unit(tolerances: Tolerances, u: npt.ArrayLike) -> FloatArray:
    """Map unit-cube samples to coordinate offsets through the inverse CDFs.

    Parameters
    ----------
    tolerances : Tolerances
    u : array_like, shape (n, d)
        Samples in [0, 1), one column per :attr:`Tolerances.coordinates` entry.

    Returns
    -------
    ndarray, shape (n, d)
        Offsets from the nominal coordinates, mm.
    """
    from scipy.special import ndtri
    from scipy.stats import truncnorm

    u_a = np.clip(np.asarray(u, dtype=np.float64), _U_EPS, 1.0 - _U_EPS)
    idx = coordinate_index(tolerances)
    if u_a.ndim != 2 or u_a.shape[1] != len(idx):
        raise ValueError(f"u must have shape (n, {len(idx)})")
    out = np.empty_like(u_a)
    for k, (r, c) in enumerate(idx):
        kind = tolerances.distribution[r][c]
        scale = float(tolerances.scale_mm[r, c])
        if kind == "uniform":
            out[:, k] = scale * (2.0 * u_a[:, k] - 1.0)
        elif kind == "normal":
            out[:, k] = scale * ndtri(u_a[:, k])
        else:
            b = float(tolerances.limit_mm[r, c]) / scale
            out[:, k] = scale * truncnorm.ppf(u_a[:, k], -b, b)
    return out


def unit_samples(d: int, n: int, seed: int, sampler: str = TOLERANCE_SAMPLER) -> FloatArray:
    """``n`` points of a seeded scrambled Sobol sequence (the first n of 2^m) or Latin
    hypercube in [0, 1)^d, shape (n, d)."""
    from scipy.stats import qmc

    rng = np.random.default_rng(seed)
    if sampler == "sobol":
        m = max(0, math.ceil(math.log2(n)))
        return qmc.Sobol(d, scramble=True, rng=rng).random_base2(m)[:n]
    if sampler == "lhs":
        return qmc.LatinHypercube(d, rng=rng).random(n)
    raise InputError("tolerance", "sampler", sampler, f"expected one of {', '.join(SAMPLERS)}")


def sampled_offsets(tolerances: Tolerances, n: int, seed: int,
                    sampler: str = TOLERANCE_SAMPLER, source: str = "tolerance") -> FloatArray:
    """``n`` seeded draws of ``tolerances`` as offsets of every hardpoint, shape
    (n, 11, 3) mm (zero where a coordinate has no tolerance).

    Raises
    ------
    InputError
        When every tolerance is 0 (nothing varies); ``source`` names the caller.
    """
    coords = tolerances.coordinates
    if not coords:
        raise InputError(source, "tolerances", 0, "every tolerance is 0: nothing varies")
    flat = offsets_from_unit(tolerances, unit_samples(len(coords), n, seed, sampler))
    out = np.zeros((n, *tolerances.scale_mm.shape))
    for k, (r, c) in enumerate(coordinate_index(tolerances)):
        out[:, r, c] = flat[:, k]
    return out


def apply_offsets(corner: Corner, tolerances: Tolerances, offsets: FloatArray) -> FloatArray:
    """Hardpoints (n, 11, 3) mm of the nominal corner moved by ``offsets`` (n, d) mm."""
    pts = np.repeat(np.asarray(corner.points)[None], offsets.shape[0], axis=0)
    for k, (r, c) in enumerate(coordinate_index(tolerances)):
        pts[:, r, c] += offsets[:, k]
    return pts


def evaluate_built(corner: Corner, points: FloatArray, travel_mm: FloatArray | None = None,
                   *, curves: bool = False) -> dict[str, npt.NDArray[Any]]:
    """Every response of built corners (m, 11, 3) mm, solved exactly, in sub-batches of
    :data:`SUB_BATCH` (each design on its own: the numbers do not depend on the batch).

    Returns
    -------
    dict of str to ndarray
        Every response of :data:`~hardpoint.names.RESPONSES` (m,), NaN where the corner
        cannot assemble; ``ok`` (m,): assembles through the stroke and every response is
        finite; ``failure`` (m,) object: None or the reason; with ``curves`` also
        ``camber_deg`` and ``toe_deg`` (m, n_travel).
    """
    return in_batches(_BuiltCorners(corner, travel_mm, curves), points, SUB_BATCH)


@dataclass(frozen=True, eq=False)
class _BuiltCorners:
    corner: Corner
    travel_mm: FloatArray | None
    curves: bool
    drawn: FloatArray | None = None
    """The drawing's points (11, 3), mm, for built corners that are not aligned: their spin
    axis turns with the knuckle (None: aligned after assembly)."""

    def __call__(self, pts: FloatArray) -> dict[str, npt.NDArray[Any]]:
        from hardpoint.kinematics.alignment import as_built_alignment_deg
        from hardpoint.kinematics.responses import evaluate_points

        static = (None if self.drawn is None
                  else as_built_alignment_deg(self.corner, self.drawn, pts))
        responses, sweep = evaluate_points(self.corner, pts, self.travel_mm, names=RESPONSES,
                                           static_deg=static)
        assembles = np.asarray(np.asarray(sweep.ok, dtype=bool).all(axis=-1), dtype=bool)
        finite = np.asarray(np.all([np.isfinite(responses[r]) for r in RESPONSES], axis=0),
                            dtype=bool)
        failure = np.array([None if (a and f) else (sweep.failure[i] or "a response is not "
                                                    "finite")
                            for i, (a, f) in enumerate(zip(assembles, finite, strict=True))],
                           dtype=np.object_)
        out: dict[str, npt.NDArray[Any]] = {r: np.asarray(responses[r], dtype=np.float64)
                                            for r in RESPONSES}
        out.update(ok=assembles & finite, failure=failure)
        if self.curves:
            out.update(camber_deg=np.asarray(sweep.camber_deg),
                       toe_deg=np.asarray(sweep.toe_deg))
        return out


@dataclass(frozen=True, eq=False)
class PointsEvaluator:
    """:func:`evaluate_built` of chunks of hardpoint arrays (m, 11, 3) mm (picklable, for
    any executor)."""

    corner: Corner
    travel_mm: FloatArray | None = None
    curves: bool = False

    def __call__(self, points: FloatArray) -> dict[str, npt.NDArray[Any]]:
        return evaluate_built(self.corner, points, self.travel_mm, curves=self.curves)


@dataclass(frozen=True, eq=False)
class SampleEvaluator:
    """Evaluates chunks of tolerance samples (picklable, for any executor).

    A chunk is an array (m, 1 + d): the global sample index, then the d offsets in mm.
    Returns per chunk: every response (m,), ``ok`` (m,), ``failure`` (m,) object, and the
    camber and toe curves (k, n_travel) of the samples with index < ``band_samples``.
    """

    corner: Corner
    tolerances: Tolerances
    travel_mm: FloatArray | None = None
    band_samples: int = BAND_SAMPLES
    reference: Corner | None = None
    """The baseline Km and the scrub guard are measured against (default ``corner``)."""
    alignment: str = "aligned"
    """``"aligned"``: static camber and toe set after assembly; ``"built"``: not adjusted,
    the spin axis turns with the knuckle as built."""

    def __call__(self, chunk: FloatArray) -> dict[str, npt.NDArray[Any]]:
        return in_batches(self._batch, chunk, SUB_BATCH)

    def _batch(self, chunk: FloatArray) -> dict[str, npt.NDArray[Any]]:
        index, offsets = chunk[:, 0], chunk[:, 1:]
        pts = apply_offsets(self.corner, self.tolerances, offsets)
        drawn = None if self.alignment == "aligned" else np.asarray(self.corner.points)
        out = _BuiltCorners(self.reference or self.corner, self.travel_mm, curves=True,
                            drawn=drawn)(pts)
        band = index < self.band_samples
        out["camber_deg"] = out["camber_deg"][band]
        out["toe_deg"] = out["toe_deg"][band]
        return out


def evaluate_samples(corner: Corner, tolerances: Tolerances, offsets: FloatArray,
                     executor: Executor | None = None, *, travel_mm: npt.ArrayLike | None = None,
                     band_samples: int = BAND_SAMPLES,
                     on_progress: Callable[[int], None] | None = None,
                     reference: Corner | None = None, alignment: str = "aligned",
                     ) -> tuple[dict[str, npt.NDArray[Any]], ChunkPlan]:
    """Solve every sample (offsets (n, d) mm) in chunks on ``executor`` (default here);
    Km and the scrub guard against ``reference`` (default ``corner``)."""
    travel = None if travel_mm is None else np.asarray(travel_mm, dtype=np.float64)
    items = np.column_stack([np.arange(offsets.shape[0], dtype=np.float64), offsets])
    function = SampleEvaluator(corner, tolerances, travel, band_samples, reference,
                               alignment)
    parts, plan = run_chunked(function, items, executor or InProcessExecutor(),
                              on_progress=on_progress)
    return concatenate(parts), plan


@dataclass(frozen=True)
class Statistics:
    """Statistics of one response over the samples that assemble (deg; Sm in mm)."""

    mean: float
    std: float
    percentiles: dict[str, float]
    n: int

    def as_dict(self) -> dict[str, Any]:
        return {"mean": self.mean, "std": self.std, "percentiles": self.percentiles,
                "n": self.n}


def statistics(values: FloatArray) -> Statistics:
    """Mean, sample standard deviation (ddof 1) and :data:`PERCENTILES` of finite values."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        nan = math.nan
        return Statistics(nan, nan, {f"p{p:g}": nan for p in PERCENTILES}, 0)
    q = np.percentile(v, PERCENTILES)
    return Statistics(float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0,
                      {f"p{p:g}": float(x) for p, x in zip(PERCENTILES, q, strict=True)},
                      int(v.size))


@dataclass(frozen=True)
class Yield:
    """Share of samples that assemble and meet every constraint.

    Attributes
    ----------
    value : float
        ``passed / n``.
    low, high : float
        Exact binomial (Clopper-Pearson) confidence interval at :data:`CONFIDENCE`.
    passed, n : int
    per_constraint : dict of str to float
        Share of all samples that assemble and meet each constraint on its own.
    """

    value: float
    low: float
    high: float
    passed: int
    n: int
    per_constraint: dict[str, float]

    def as_dict(self) -> dict[str, Any]:
        return {"value": self.value, "ci_low": self.low, "ci_high": self.high,
                "confidence": CONFIDENCE, "passed": self.passed, "n": self.n,
                "per_constraint": self.per_constraint}


def meets_constraints(responses: Mapping[str, FloatArray], ok: BoolArray,
                      constraints: Iterable[ConstraintLike]
                      ) -> tuple[BoolArray, dict[str, BoolArray]]:
    """Per sample: assembles and meets every constraint; and per constraint."""
    each: dict[str, BoolArray] = {}
    with np.errstate(invalid="ignore"):
        for c in constraints:
            g = c.g(responses)
            each[c.name] = ok & np.all(g <= 0.0, axis=1)
    all_ok = ok.copy()
    for v in each.values():
        all_ok &= v
    return all_ok, each


def yield_of(passed: BoolArray, each: Mapping[str, BoolArray]) -> Yield:
    """The yield of a pass/fail vector with its binomial confidence interval."""
    from scipy.stats import binomtest

    n, k = int(passed.size), int(np.count_nonzero(passed))
    ci = binomtest(k, n).proportion_ci(confidence_level=CONFIDENCE, method="exact")
    return Yield(k / n, float(ci.low), float(ci.high), k, n,
                 {name: float(np.count_nonzero(v)) / n for name, v in each.items()})


def regression_contributions(offsets: FloatArray, responses: Mapping[str, FloatArray],
                             ok: BoolArray, coordinates: tuple[str, ...]) -> dict[str, Any]:
    """First-order variance shares from a linear least-squares fit on the samples.

    Returns ``{response: {"share_pct": {coordinate: %}, "r_squared": R^2}}`` for every
    entry of ``responses`` (any named values, e.g. constraint expressions); the shares of a
    response add up to ``100 R^2`` when the sampled offsets are uncorrelated.
    """
    X = offsets[ok]
    out: dict[str, Any] = {}
    for name in responses:
        y = responses[name][ok]
        if y.size <= X.shape[1] + 1 or not np.var(y) > 0.0:
            out[name] = {"share_pct": dict.fromkeys(coordinates, 0.0), "r_squared": math.nan}
            continue
        A = np.column_stack([np.ones(y.size), X - X.mean(axis=0)])
        coef, *_ = np.linalg.lstsq(A, y, rcond=None)
        b = coef[1:]
        share = b ** 2 * X.var(axis=0) / y.var()
        resid = y - A @ coef
        out[name] = {"share_pct": {c: float(100.0 * s) for c, s in
                                   zip(coordinates, share, strict=True)},
                     "r_squared": float(1.0 - resid.var() / y.var())}
    return out


def sobol_contributions(responses: Mapping[str, FloatArray], ok: BoolArray,
                        coordinates: tuple[str, ...], seed: int) -> dict[str, Any]:
    """Sobol first-order and total indices (SALib) of the runs of a Saltelli design
    (:func:`saltelli_unit`, in its row order)."""
    from hardpoint.doe.sensitivity import sobol_first_total

    d = len(coordinates)
    if not ok.all():
        raise InputError("tolerance", "method", "sobol",
                         f"{np.count_nonzero(~ok)} Saltelli runs cannot assemble; the Sobol "
                         "estimator needs every run (use --method regression)")
    problem = {"num_vars": d, "names": list(coordinates), "bounds": [[0.0, 1.0]] * d}
    out: dict[str, Any] = {}
    for name in RESPONSES:
        y = np.ascontiguousarray(responses[name])
        if not np.ptp(y) > 0.0:
            zero = dict.fromkeys(coordinates, 0.0)
            out[name] = {"share_pct": zero, "S1": zero, "ST": zero, "S1_conf": zero,
                         "ST_conf": zero}
            continue
        si = sobol_first_total(problem, y, seed)
        entry = {key: {c: float(v) for c, v in zip(coordinates, si[key], strict=True)}
                 for key in ("S1", "ST", "S1_conf", "ST_conf")}
        entry["share_pct"] = {c: 100.0 * v for c, v in entry["S1"].items()}
        out[name] = entry
    return out


@by_value
@dataclass(frozen=True)
class ToleranceResult:
    """Outcome of :func:`run_tolerance`.

    Attributes
    ----------
    corner : Corner
        The nominal corner.
    tolerances : Tolerances
    coordinates : tuple of str
        The toleranced coordinates, the columns of ``offsets``.
    offsets : ndarray, shape (n, d)
        Sampled offsets from nominal, mm.
    responses : dict of str to ndarray (n,)
        Responses of every sample, NaN where it cannot assemble.
    ok : ndarray of bool, shape (n,)
    failure : tuple of (str or None)
    passed : ndarray of bool, shape (n,)
        Assembles and meets every constraint.
    stats : dict of str to Statistics
    yield_ : Yield
    nominal : dict of str to float
        Responses of the nominal corner.
    travel_mm : ndarray (n_travel,)
    nominal_camber_deg, nominal_toe_deg : ndarray (n_travel,)
    camber_band_deg, toe_band_deg : ndarray (len(PERCENTILES), n_travel)
        Percentiles over the band samples at each travel.
    band_samples : int
        Samples (that assemble) behind the bands.
    contributions : dict
        See :func:`regression_contributions` / :func:`sobol_contributions`.
    constraints : tuple of str
        Descriptions of the constraints of the yield.
    """

    corner: Corner
    tolerances: Tolerances
    coordinates: tuple[str, ...]
    offsets: FloatArray
    responses: dict[str, FloatArray]
    ok: BoolArray
    failure: tuple[str | None, ...]
    passed: BoolArray
    stats: dict[str, Statistics]
    yield_: Yield
    nominal: dict[str, float]
    travel_mm: FloatArray
    nominal_camber_deg: FloatArray
    nominal_toe_deg: FloatArray
    camber_band_deg: FloatArray
    toe_band_deg: FloatArray
    band_samples: int
    contributions: dict[str, Any]
    constraints: tuple[str, ...]
    constraint_limits: dict[str, tuple[float | None, float | None]]
    method: str
    sampler: str
    seed: int
    executor: str
    seconds_per_sample: float
    chunk_size: int
    elapsed_s: float = field(default=math.nan)
    alignment: str = "aligned"
    reference: str = ""
    """The name of the baseline Km and the scrub guard were measured against."""

    @property
    def n(self) -> int:
        """Samples drawn."""
        return int(self.ok.size)

    @property
    def n_failed(self) -> int:
        """Samples that cannot assemble."""
        return int(np.count_nonzero(~self.ok))

    def table(self) -> Any:
        """One row per sample: index, offsets (mm), responses, assembles, passes, reason."""
        import pandas as pd

        cols: dict[str, Any] = {"sample": np.arange(self.n)}
        for k, name in enumerate(self.coordinates):
            cols[f"{name}_offset_mm"] = self.offsets[:, k]
        for name in RESPONSES:
            cols[name] = self.responses[name]
        cols["assembles"] = self.ok
        cols["meets_constraints"] = self.passed
        cols["failure"] = [f or "" for f in self.failure]
        return pd.DataFrame(cols)

    def summary(self) -> dict[str, Any]:
        """The ``tolerance.json`` document (strict JSON: no NaN)."""
        reasons: dict[str, int] = {}
        for f in self.failure:
            if f is not None:
                reasons[f] = reasons.get(f, 0) + 1
        travel = self.travel_mm
        return json_safe({
            "kind": "hardpoint-tolerance",
            "corner": self.corner.name,
            "samples": self.n,
            "sampler": self.sampler,
            "seed": self.seed,
            "method": self.method,
            "alignment": self.alignment,
            "reference": self.reference,
            "tolerances": {c: self.tolerances.describe(c) for c in self.coordinates},
            "nominal": self.nominal,
            "responses": {name: s.as_dict() for name, s in self.stats.items()},
            "yield": self.yield_.as_dict(),
            "constraints": list(self.constraints),
            "failed_to_assemble": {"count": self.n_failed,
                                   "share": self.n_failed / self.n,
                                   "reasons": dict(sorted(reasons.items(),
                                                          key=lambda kv: -kv[1])[:10])},
            "contributions": {"method": self.method, "responses": self.contributions},
            "bands": {
                "samples": self.band_samples,
                "percentiles": list(PERCENTILES),
                "at_travel_mm": {
                    f"{t:g}": {
                        "camber_deg": dict(zip((f"p{p:g}" for p in PERCENTILES),
                                               self.camber_band_deg[:, i].tolist(),
                                               strict=True)),
                        "toe_deg": dict(zip((f"p{p:g}" for p in PERCENTILES),
                                            self.toe_band_deg[:, i].tolist(), strict=True)),
                    }
                    for i, t in ((int(np.argmin(travel)), float(travel.min())),
                                 (int(np.argmin(np.abs(travel))), 0.0),
                                 (int(np.argmax(travel)), float(travel.max())))
                },
            },
            "executor": self.executor,
            "seconds_per_sample": self.seconds_per_sample,
            "chunk_size": self.chunk_size,
            "elapsed_s": self.elapsed_s,
        })


@overload
def json_safe(value: dict[str, Any]) -> dict[str, Any]: ...
@overload
def json_safe(value: Any) -> Any: ...


def json_safe(value: Any) -> Any:
    """``value`` with every NaN or infinite float replaced by None (strict JSON); a dict
    gives a dict."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    return value


def percentile_band(curves: FloatArray, ok: BoolArray) -> FloatArray:
    """:data:`PERCENTILES` at each travel of the curves (k, n_travel) whose ``ok`` is true
    (``ok`` may be longer than k), shape (len(PERCENTILES), n_travel); NaN if none is."""
    good = curves[ok[: curves.shape[0]]]
    if good.shape[0] == 0:
        return np.full((len(PERCENTILES), curves.shape[1]), np.nan)
    return np.percentile(good, PERCENTILES, axis=0)


def saltelli_unit(d: int, base_samples: int, seed: int) -> FloatArray:
    """SALib's Saltelli design (first and total order) on [0, 1]^d, ``N (d + 2)`` rows."""
    from hardpoint.doe.sensitivity import saltelli_sample

    if base_samples < 2 or base_samples & (base_samples - 1):
        raise InputError("tolerance", "samples", base_samples,
                         "method 'sobol' needs a base sample N that is a power of two >= 2 "
                         "(N (d + 2) runs)")
    problem = {"num_vars": d, "names": [f"u{i}" for i in range(d)],
               "bounds": [[0.0, 1.0]] * d}
    return saltelli_sample(problem, base_samples, seed)


def run_tolerance(
    corner: Corner,
    tolerances: Tolerances | None = None,
    *,
    n_samples: int = DEFAULT_SAMPLES,
    seed: int = 1,
    sampler: str = TOLERANCE_SAMPLER,
    method: str = TOLERANCE_METHOD,
    constraints: Iterable[ConstraintLike] = (),
    travel_mm: npt.ArrayLike | None = None,
    executor: Executor | None = None,
    band_samples: int = BAND_SAMPLES,
    on_progress: Callable[[int, int], None] | None = None,
    reference: Corner | None = None,
    alignment: str = "aligned",
) -> ToleranceResult:
    """Monte Carlo study of the manufacturing tolerances of ``corner``.

    Parameters
    ----------
    corner : Corner
        The nominal design.
    reference : Corner, optional
        The baseline the design was optimised from: Km and the scrub guard are measured
        against it (default ``corner.reference()``: the recorded ``[baseline]``, else the
        design itself).
    alignment : {"aligned", "built"}
        Built corners aligned after assembly (static camber by a shim, toe by the tie rod:
        the spin axis at the design position is the drawing's), or not adjusted (the spin
        axis turns with the knuckle's best-fit rotation, so static camber and toe scatter).
    tolerances : Tolerances or None
        Default: ``corner.tolerances``, or uniform +/- :data:`DEFAULT_TOLERANCE_MM`.
    n_samples : int
        Samples (``method="regression"``), or the Saltelli base sample N, a power of two
        (``method="sobol"``: ``N (d + 2)`` runs).
    seed : int
        Seeds the sampler (and SALib's bootstrap).
    sampler : {"sobol", "lhs"}
        Unit-cube design of the regression method.
    method : {"regression", "sobol"}
        How the contributions are estimated (see the module docstring).
    constraints : iterable of constraints
        Those of the yield (e.g. :data:`hardpoint.optim.constraints.DEFAULT_CONSTRAINTS`).
    travel_mm : array_like, optional
        Stroke, mm (default +/-120 mm in 241 points).
    executor : Executor, optional
        Where the chunks run (default: in this process).
    band_samples : int
        Samples behind the camber/toe bands (the first ones).
    on_progress : callable, optional
        ``on_progress(done, total)`` as samples finish.

    Raises
    ------
    InputError
        For a bad sample count, sampler, method, or no toleranced coordinate.
    """
    start = time.perf_counter()
    tol = tolerances or corner.tolerances or Tolerances.uniform(DEFAULT_TOLERANCE_MM)
    coords = tol.coordinates
    if not coords:
        raise InputError("tolerance", "tolerances", 0, "every tolerance is 0: nothing varies")
    if isinstance(n_samples, bool) or not isinstance(n_samples, int | np.integer) \
            or n_samples < 2:
        raise InputError("tolerance", "samples", n_samples, "must be a whole number >= 2")
    if method not in METHODS:
        raise InputError("tolerance", "method", method, f"expected one of {', '.join(METHODS)}")
    if sampler not in SAMPLERS:
        raise InputError("tolerance", "sampler", sampler,
                         f"expected one of {', '.join(SAMPLERS)}")
    constraint_list = list(constraints)
    if method == "sobol":
        u = saltelli_unit(len(coords), int(n_samples), seed)
    else:
        u = unit_samples(len(coords), int(n_samples), seed, sampler)
    offsets = offsets_from_unit(tol, u)
    total = offsets.shape[0]
    progress = None if on_progress is None else (lambda done: on_progress(done, total))
    if alignment not in ("aligned", "built"):
        raise InputError("tolerance", "alignment", alignment, "expected 'aligned' or 'built'")
    ref = reference if reference is not None else corner.reference()
    values, plan = evaluate_samples(corner, tol, offsets, executor, travel_mm=travel_mm,
                                    band_samples=band_samples, on_progress=progress,
                                    reference=ref, alignment=alignment)
    responses = {r: values[r] for r in RESPONSES}
    ok = values["ok"]
    failure = tuple(values["failure"].tolist())
    passed, each = meets_constraints(responses, ok, constraint_list)

    from hardpoint.kinematics.responses import evaluate_points

    nominal_r, nominal_sweep = evaluate_points(ref, corner.points[None], travel_mm,
                                               names=RESPONSES)
    if method == "sobol":
        contributions = sobol_contributions(responses, ok, coords, seed)
    else:
        contributions = regression_contributions(offsets, responses, ok, coords)
    limits: dict[str, tuple[float | None, float | None]] = {}
    for c in constraint_list:
        expression = getattr(c, "expression", c.name)
        if expression in RESPONSES:
            limits[expression] = (getattr(c, "lower", None), getattr(c, "upper", None))
    return ToleranceResult(
        corner=corner, tolerances=tol, coordinates=coords, offsets=offsets,
        responses=responses, ok=ok, failure=failure, passed=passed,
        stats={r: statistics(responses[r][ok]) for r in RESPONSES},
        yield_=yield_of(passed, each),
        nominal={r: float(v[0]) for r, v in nominal_r.items()},
        travel_mm=np.asarray(nominal_sweep.travel_mm),
        nominal_camber_deg=np.asarray(nominal_sweep.camber_deg)[0],
        nominal_toe_deg=np.asarray(nominal_sweep.toe_deg)[0],
        camber_band_deg=percentile_band(values["camber_deg"], ok),
        toe_band_deg=percentile_band(values["toe_deg"], ok),
        band_samples=int(np.count_nonzero(ok[: values["camber_deg"].shape[0]])),
        contributions=contributions, constraints=tuple(c.describe() for c in constraint_list),
        constraint_limits=limits, method=method, sampler="saltelli" if method == "sobol"
        else sampler, seed=seed, executor=(executor or InProcessExecutor()).description,
        seconds_per_sample=plan.seconds_per_design, chunk_size=plan.chunk_size,
        elapsed_s=time.perf_counter() - start, alignment=alignment, reference=ref.name,
    )


__all__ = [
    "BAND_SAMPLES",
    "DEFAULT_SAMPLES",
    "DEFAULT_TOLERANCE_MM",
    "METHODS",
    "PERCENTILES",
    "SAMPLERS",
    "SUB_BATCH",
    "PointsEvaluator",
    "SampleEvaluator",
    "Statistics",
    "ToleranceResult",
    "Yield",
    "apply_offsets",
    "evaluate_built",
    "evaluate_samples",
    "json_safe",
    "meets_constraints",
    "offsets_from_unit",
    "percentile_band",
    "regression_contributions",
    "run_tolerance",
    "saltelli_unit",
    "sampled_offsets",
    "sobol_contributions",
    "statistics",
    "unit_samples",
    "yield_of",
]
