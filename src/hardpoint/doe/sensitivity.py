"""Sensitivity of the responses to the design variables: DOE main effects, Morris, Sobol.

Three methods share one shape: a sample of designs ``X (n, k)`` inside the bounds, an
``evaluate`` function ``X -> {response: y (n,)}`` (NaN for a design that cannot assemble),
and per response and variable a *share* of the total effect, in percent, that ranks the
variables and selects those that matter.

``"doe"``: two-level main effects, as a DOE tool reports them
    The design is a two-level orthogonal fractional factorial of resolution IV, built from a
    Sylvester-Hadamard matrix: with ``m`` the smallest power of two above ``k``, the columns
    ``1..k`` of the Hadamard matrix of order ``m`` form a regular resolution-III fraction
    (a Plackett-Burman-type saturated design); folding it over (appending its negative)
    gives ``2 m`` runs in which every column is balanced, the columns are orthogonal and
    no main effect is aliased with a two-factor interaction. For the 24 hardpoint
    coordinates: ``m = 32``, 64 runs. Levels are ``baseline ± half_range`` (coded ±1).
    The main effect of variable i is ``E_i = mean(y | x_i high) - mean(y | x_i low)``
    (response units, change from the low to the high level). It is computed as twice the
    least-squares slope of ``y`` on the coded column, which equals the mean difference
    exactly for the complete orthogonal design, and stays the right estimate of a
    main-effects model when failed runs have been left out. Because of the fold-over, the
    main effects of any function of the form linear + two-factor interactions + pure
    squares are recovered exactly. Share: ``100 |E_i| / sum_j |E_j|``.

``"morris"``: Morris elementary effects (SALib), share from ``mu_star``
    ``r`` trajectories of ``k + 1`` runs on a ``num_levels`` grid; a trajectory with a
    failed run is left out as a whole.

``"sobol"``: Sobol first-order and total indices (SALib, Saltelli's scheme), share from ``ST``
    ``N (k + 2)`` runs, ``N`` a power of two; a base sample ``j`` (its ``k + 2`` runs) with a
    failed run is left out as a whole.

A design that fails to assemble is never counted as a zero: it is reported
(:attr:`SensitivityResult.failed_X`) and left out.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
import scipy.linalg

from hardpoint.arrays import FloatArray
from hardpoint.defaults import (
    SELECTION_RESPONSES,
    SENSITIVITY_METHODS,
    THRESHOLD_PCT,
    SensitivityMethod,
)
from hardpoint.doe.design_variables import (
    DEFAULT_HALF_RANGE_MM,
    DesignSpace,
    check_variables,
)
from hardpoint.errors import HardpointError, InputError
from hardpoint.names import DESIGN_VARIABLES, dv_number
from hardpoint.values import by_value

Evaluate = Callable[[FloatArray], Mapping[str, npt.ArrayLike]]
"""A model ``X (n, k) -> {response: y (n,)}``, NaN where a design cannot be evaluated."""

METHODS: tuple[str, ...] = SENSITIVITY_METHODS
DEFAULT_THRESHOLD_PCT = THRESHOLD_PCT
DEFAULT_MORRIS_TRAJECTORIES = 20
DEFAULT_MORRIS_LEVELS = 4
DEFAULT_SOBOL_BASE_SAMPLES = 256
SHARE_INDEX = {"doe": "|effect|", "morris": "mu_star", "sobol": "ST"}
"""The index behind the share of each method."""


class SensitivityError(HardpointError):
    """The sample cannot give the indices (for example, too many designs failed)."""


# -- the factor box ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _Box:
    names: tuple[str, ...]
    lower: FloatArray
    upper: FloatArray

    @property
    def problem(self) -> dict[str, Any]:
        return {"num_vars": len(self.names), "names": list(self.names),
                "bounds": [[float(a), float(b)] for a, b in zip(self.lower, self.upper,
                                                                  strict=True)]}


def _box(space: DesignSpace | Mapping[str, Any]) -> _Box:
    """Names and bounds of a DesignSpace or of a SALib problem ``{"names", "bounds"}``."""
    problem: Mapping[str, Any] = (space.to_salib_problem() if isinstance(space, DesignSpace)
                                  else space)
    try:
        names = tuple(str(n) for n in problem["names"])
        bounds = np.asarray(problem["bounds"], dtype=np.float64)
    except (KeyError, TypeError, ValueError):
        raise InputError("sensitivity", "problem", problem,
                         "expected a DesignSpace or {'names': [...], 'bounds': [[lo, hi], ...]}"
                         ) from None
    if not names or bounds.shape != (len(names), 2):
        raise InputError("sensitivity", "bounds", problem.get("bounds"),
                         f"need one [lower, upper] pair per name ({len(names)})")
    if len(set(names)) != len(names):
        raise InputError("sensitivity", "names", list(names), "names must be unique")
    if not np.all(np.isfinite(bounds)) or np.any(bounds[:, 0] >= bounds[:, 1]):
        raise InputError("sensitivity", "bounds", bounds.tolist(),
                         "every bound must be finite with lower < upper")
    return _Box(names, bounds[:, 0].copy(), bounds[:, 1].copy())


# -- the result -------------------------------------------------------------------------------
@by_value
@dataclass(frozen=True)
class SensitivityResult:
    """Indices and shares of one sensitivity study.

    Attributes
    ----------
    method : {"doe", "morris", "sobol"}
    names : tuple of str
        The k variables, in column order.
    responses : tuple of str
        The analysed responses.
    share_pct : dict of str to ndarray, shape (k,)
        Per response, each variable's share of the total effect, percent (sums to 100
        unless every index is zero). DOE: from ``|effect|``; Morris: ``mu_star``; Sobol: ``ST``
        (negative estimates clipped to 0).
    indices : dict of str to dict of str to ndarray, shape (k,)
        Per response, the method's indices. DOE: ``effect`` (response change from the low to
        the high level) and ``effect_per_mm`` (effect / (upper - lower)); Morris: ``mu``,
        ``mu_star``, ``sigma``, ``mu_star_conf``; Sobol: ``S1``, ``S1_conf``, ``ST``,
        ``ST_conf``.
    X : ndarray, shape (n, k)
        Every evaluated design.
    ok : ndarray of bool, shape (n,)
        Whether the design gave finite values for every response.
    used : ndarray of bool, shape (n,)
        Whether the design entered the analysis (Morris and Sobol leave out a whole
        trajectory or base sample around a failed run).
    seed : int or None
    settings : dict
        Method settings (design size, trajectories, levels, base samples).
    """

    method: str
    names: tuple[str, ...]
    responses: tuple[str, ...]
    share_pct: dict[str, FloatArray]
    indices: dict[str, dict[str, FloatArray]]
    X: FloatArray = field(repr=False)
    ok: npt.NDArray[np.bool_] = field(repr=False)
    used: npt.NDArray[np.bool_] = field(repr=False)
    seed: int | None = None
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def n_evaluated(self) -> int:
        """Number of designs evaluated."""
        return int(self.X.shape[0])

    @property
    def n_failed(self) -> int:
        """Number of designs that could not be evaluated (NaN responses)."""
        return int(np.count_nonzero(~self.ok))

    @property
    def failed_X(self) -> FloatArray:
        """The designs that could not be evaluated, shape (n_failed, k)."""
        return self.X[~self.ok]

    def ranking(self, response: str) -> list[tuple[str, float]]:
        """Return ``(variable, share %)`` for one response, largest share first."""
        share = self.share_pct[response]
        order = np.argsort(-share, kind="stable")
        return [(self.names[i], float(share[i])) for i in order]

    def table(self, selected: Iterable[str] = ()) -> pd.DataFrame:
        """Return one row per variable: ``name``, ``dv`` (if a design variable), the share in
        percent per response (columns ``share_<response>_pct``) and ``selected``."""
        chosen = set(selected)
        data: dict[str, Any] = {"name": list(self.names)}
        data["dv"] = [dv_number(n) if n in DESIGN_VARIABLES else None for n in self.names]
        for r in self.responses:
            data[f"share_{r}_pct"] = self.share_pct[r]
        data["selected"] = [n in chosen for n in self.names]
        return pd.DataFrame(data)

    def index_table(self) -> pd.DataFrame:
        """Return every index in long form: ``name, response, index, value``."""
        rows = [(n, r, key, float(v))
                for r in self.responses for key, values in self.indices[r].items()
                for n, v in zip(self.names, values, strict=True)]
        return pd.DataFrame(rows, columns=["name", "response", "index", "value"])


# -- evaluation -------------------------------------------------------------------------------
def _run(evaluate: Evaluate, X: FloatArray, responses: Sequence[str] | None
         ) -> tuple[tuple[str, ...], FloatArray, npt.NDArray[np.bool_]]:
    """Evaluate ``X``; return the response names, Y (n, m) and the mask of finite rows."""
    out = evaluate(X)
    names = tuple(out) if responses is None else tuple(responses)
    if not names:
        raise InputError("sensitivity", "responses", [], "the model returned no responses")
    columns = []
    for name in names:
        if name not in out:
            raise InputError("sensitivity", "responses", name,
                             f"not returned by the model (it returns {', '.join(out)})")
        y = np.asarray(out[name], dtype=np.float64)
        if y.shape != (X.shape[0],):
            raise InputError("sensitivity", f"response {name}", f"shape {y.shape}",
                             f"the model must return shape ({X.shape[0]},)")
        columns.append(y)
    Y = np.column_stack(columns)
    ok = np.all(np.isfinite(Y), axis=1)
    return names, Y, ok


def _share(index: FloatArray) -> FloatArray:
    magnitude = np.abs(index)
    total = float(magnitude.sum())
    return magnitude / total * 100.0 if total > 0.0 else np.zeros_like(magnitude)


# -- DOE ----------------------------------------------------------------------------------------
def two_level_design(k: int) -> FloatArray:
    """Return the fold-over two-level design of resolution IV for ``k`` factors.

    Parameters
    ----------
    k : int
        Number of factors, >= 1.

    Returns
    -------
    ndarray, shape (2 m, k)
        Coded levels ±1, ``m`` the smallest power of two greater than ``k``. Columns are
        balanced and mutually orthogonal, and orthogonal to every two-factor interaction
        column and every squared column.
    """
    if k < 1:
        raise InputError("sensitivity", "k", k, "need at least one factor")
    m = 1 << int(k).bit_length()  # smallest power of two > k
    base = scipy.linalg.hadamard(m).astype(np.float64)[:, 1:k + 1]
    return np.vstack([base, -base])


def doe_main_effects(space: DesignSpace | Mapping[str, Any], evaluate: Evaluate, *,
                     responses: Sequence[str] | None = None) -> SensitivityResult:
    """Two-level main effects and shares (see the module docstring).

    Parameters
    ----------
    space : DesignSpace or SALib problem mapping
        Variables and bounds; the two levels are the bounds.
    evaluate : callable
        ``X (n, k) -> {response: y (n,)}``, NaN for a design that cannot be evaluated.
    responses : sequence of str, optional
        Responses to analyse; default every response the model returns.

    Raises
    ------
    SensitivityError
        If the runs left after excluding failed designs cannot separate the main effects.
    """
    box = _box(space)
    k = len(box.names)
    D = two_level_design(k)
    centre = 0.5 * (box.lower + box.upper)
    half = 0.5 * (box.upper - box.lower)
    X = centre + D * half
    names, Y, ok = _run(evaluate, X, responses)
    A = np.column_stack([np.ones(int(ok.sum())), D[ok]])
    if ok.sum() <= k or np.linalg.matrix_rank(A) < k + 1:
        raise SensitivityError(
            f"{np.count_nonzero(~ok)} of {len(ok)} two-level runs failed; the remaining runs "
            "cannot separate the main effects (narrow the bounds)")
    beta, *_ = np.linalg.lstsq(A, Y[ok], rcond=None)
    effects = np.asarray(2.0 * beta[1:], dtype=np.float64)  # (k, m): low to high level
    share = {r: _share(effects[:, j]) for j, r in enumerate(names)}
    indices = {r: {"effect": effects[:, j], "effect_per_mm": effects[:, j] / (2.0 * half)}
               for j, r in enumerate(names)}
    return SensitivityResult("doe", box.names, names, share, indices, X, ok, ok.copy(), None,
                             {"runs": int(D.shape[0]), "design": "fold-over two-level "
                              "fractional factorial (resolution IV, Sylvester-Hadamard)"})


# -- SALib: Morris and Sobol --------------------------------------------------------------------
def saltelli_sample(problem: Mapping[str, Any], base_samples: int, seed: int | None
                    ) -> FloatArray:
    """SALib's Saltelli design for first and total order indices: ``N (k + 2)`` rows.

    Parameters
    ----------
    problem : mapping
        SALib problem ``{"num_vars", "names", "bounds"}`` (k variables).
    base_samples : int
        Base sample N, a power of two.
    seed : int or None

    Returns
    -------
    ndarray, shape (N (k + 2), k)
    """
    from SALib.sample import sobol as sobol_sample

    return np.asarray(sobol_sample.sample(problem, base_samples, calc_second_order=False,
                                          seed=seed), dtype=np.float64)


def sobol_first_total(problem: Mapping[str, Any], y: FloatArray, seed: int | None
                      ) -> dict[str, FloatArray]:
    """SALib's Sobol first-order and total indices of the runs ``y`` of a
    :func:`saltelli_sample` design (in its row order).

    Returns
    -------
    dict of str to ndarray, each shape (k,)
        ``"S1"``, ``"S1_conf"``, ``"ST"``, ``"ST_conf"`` (bootstrap confidence half-widths).
    """
    from SALib.analyze import sobol as sobol_analyze

    si = sobol_analyze.analyze(problem, y, calc_second_order=False, seed=seed)
    return {key: np.asarray(si[key], dtype=np.float64)
            for key in ("S1", "S1_conf", "ST", "ST_conf")}


def _groups_ok(ok: npt.NDArray[np.bool_], group: int) -> npt.NDArray[np.bool_]:
    return np.repeat(ok.reshape(-1, group).all(axis=1), group)


def salib_indices(space: DesignSpace | Mapping[str, Any], evaluate: Evaluate, method: str, *,
                  n_samples: int | None = None, seed: int | None = 1,
                  num_levels: int = DEFAULT_MORRIS_LEVELS,
                  responses: Sequence[str] | None = None) -> SensitivityResult:
    """Global sensitivity indices through SALib: Morris screening or Sobol indices.

    Parameters
    ----------
    space : DesignSpace or SALib problem mapping
        Variables and bounds (uniform distributions between the bounds).
    evaluate : callable
        ``X (n, k) -> {response: y (n,)}``, NaN for a design that cannot be evaluated.
    method : {"morris", "sobol"}
    n_samples : int, optional
        Morris: number of trajectories r (>= 2; r (k + 1) runs; default 20). Sobol: base
        sample N, a power of two (N (k + 2) runs, first and total order; default 256).
    seed : int or None
        Seeds the sample and the bootstrap of the confidence intervals.
    num_levels : int
        Morris grid levels (even, >= 2).
    responses : sequence of str, optional
        Responses to analyse; default every response the model returns.

    Raises
    ------
    InputError
        For an unknown method or a bad sample size.
    SensitivityError
        If every trajectory (Morris) or base sample (Sobol) contains a failed run.
    """
    from SALib.analyze import morris as morris_analyze
    from SALib.sample import morris as morris_sample

    box = _box(space)
    k = len(box.names)
    problem = box.problem
    rng = np.random.default_rng(seed)
    sample_seed, analyse_seed = (int(s) for s in rng.integers(1, 2**31 - 1, size=2))
    if method == "morris":
        r = DEFAULT_MORRIS_TRAJECTORIES if n_samples is None else int(n_samples)
        if r < 2:
            raise InputError("sensitivity", "n_samples", n_samples,
                             "Morris needs at least 2 trajectories")
        if num_levels < 2 or num_levels % 2:
            raise InputError("sensitivity", "num_levels", num_levels,
                             "Morris needs an even number of levels >= 2")
        X = morris_sample.sample(problem, r, num_levels=num_levels, seed=sample_seed)
        group = k + 1
        settings: dict[str, Any] = {"trajectories": r, "levels": num_levels,
                                    "runs": int(X.shape[0])}
    elif method == "sobol":
        n = DEFAULT_SOBOL_BASE_SAMPLES if n_samples is None else int(n_samples)
        if n < 2 or n & (n - 1):
            raise InputError("sensitivity", "n_samples", n_samples,
                             "Sobol needs a base sample N that is a power of two >= 2")
        X = saltelli_sample(problem, n, sample_seed)
        group = k + 2
        settings = {"base_samples": n, "runs": int(X.shape[0])}
    else:
        raise InputError("sensitivity", "method", method,
                         "SALib methods are 'morris' and 'sobol'")
    names, Y, ok = _run(evaluate, X, responses)
    used = _groups_ok(ok, group)
    if not used.any():
        raise SensitivityError(
            f"{np.count_nonzero(~ok)} of {len(ok)} runs failed and every "
            f"{'trajectory' if method == 'morris' else 'base sample'} contains one "
            "(narrow the bounds)")
    Xu, Yu = X[used], Y[used]
    if method == "morris" and np.count_nonzero(used) < 2 * group:
        raise SensitivityError("fewer than 2 complete Morris trajectories are left")
    share: dict[str, FloatArray] = {}
    indices: dict[str, dict[str, FloatArray]] = {}
    for j, name in enumerate(names):
        y = np.ascontiguousarray(Yu[:, j])
        if method == "morris":
            si = morris_analyze.analyze(problem, Xu, y, num_levels=num_levels,
                                        seed=analyse_seed)
            ind = {key: np.asarray(si[key], dtype=np.float64)
                   for key in ("mu", "mu_star", "sigma", "mu_star_conf")}
            share[name] = _share(ind["mu_star"])
        else:
            if np.ptp(y) <= 1e-12 * max(1.0, float(np.abs(y).max())):
                zero = np.zeros(k)  # a constant response depends on no variable
                ind = {"S1": zero, "S1_conf": zero, "ST": zero, "ST_conf": zero}
            else:
                ind = sobol_first_total(problem, y, analyse_seed)
            share[name] = _share(np.clip(ind["ST"], 0.0, None))
        indices[name] = ind
    return SensitivityResult(method, box.names, names, share, indices, X, ok, used, seed,
                             settings)


def analyse(space: DesignSpace | Mapping[str, Any], evaluate: Evaluate,
            method: SensitivityMethod = "doe",
            *, n_samples: int | None = None, seed: int | None = 1,
            responses: Sequence[str] | None = None) -> SensitivityResult:
    """Run one sensitivity method: ``"doe"`` (default), ``"morris"`` or ``"sobol"``.

    See :func:`doe_main_effects` and :func:`salib_indices`; ``n_samples`` and ``seed`` are
    not used by the (deterministic) DOE.
    """
    if method == "doe":
        return doe_main_effects(space, evaluate, responses=responses)
    if method in ("morris", "sobol"):
        return salib_indices(space, evaluate, method, n_samples=n_samples, seed=seed,
                             responses=responses)
    raise InputError("sensitivity", "method", method, f"expected one of {', '.join(METHODS)}")


# -- selection --------------------------------------------------------------------------------
SELECTION_KIND = "hardpoint.selection"


@dataclass(frozen=True)
class Selection:
    """Variables whose share exceeds a threshold for camber or toe; input of fit and optimise.

    Attributes
    ----------
    variables : tuple of str
        The selected variables, in the order of the study (DV order by default).
    threshold_pct : float
        A variable is selected when its share exceeds this for any response of ``by``, %.
    by : tuple of str
        The responses whose shares select (default Cs, Cx, Ts, Tx).
    method : str
        The sensitivity method that gave the shares.
    seed : int or None
    half_range_mm : dict of str to float
        Bounds ``baseline ± half_range_mm`` of the selected variables, mm.
    share_pct : dict of str to dict of str to float
        Share per analysed variable and response of ``by``, %.
    corner : str
        Name of the corner studied.
    """

    variables: tuple[str, ...]
    threshold_pct: float = DEFAULT_THRESHOLD_PCT
    by: tuple[str, ...] = SELECTION_RESPONSES
    method: str = "doe"
    seed: int | None = None
    half_range_mm: dict[str, float] = field(default_factory=dict)
    share_pct: dict[str, dict[str, float]] = field(default_factory=dict)
    corner: str = ""

    def design_space(self, corner: Any, default_half_range_mm: float = DEFAULT_HALF_RANGE_MM
                     ) -> DesignSpace:
        """Return the :class:`DesignSpace` of the selected variables on ``corner``."""
        if not self.variables:
            raise InputError("selection", "variables", [],
                             f"no variable exceeds {self.threshold_pct} % for "
                             f"{', '.join(self.by)}; lower the threshold")
        overrides = {v: self.half_range_mm[v] for v in self.variables if v in self.half_range_mm}
        return DesignSpace.from_corner(corner, self.variables,
                                       half_range_mm=default_half_range_mm,
                                       half_range_override_mm=overrides, source="selection")

    def to_json(self) -> str:
        """Return the selection as JSON text."""
        data = {
            "kind": SELECTION_KIND,
            "corner": self.corner,
            "method": self.method,
            "seed": self.seed,
            "threshold_pct": self.threshold_pct,
            "by": list(self.by),
            "variables": list(self.variables),
            "dv": [dv_number(v) if v in DESIGN_VARIABLES else None for v in self.variables],
            "half_range_mm": {v: float(h) for v, h in self.half_range_mm.items()},
            "share_pct": {v: {r: float(s) for r, s in shares.items()}
                          for v, shares in self.share_pct.items()},
        }
        return json.dumps(data, indent=2) + "\n"

    @classmethod
    def from_json(cls, text: str, source: str = "<selection>") -> Selection:
        """Read a selection written by :meth:`to_json`.

        Raises
        ------
        InputError
            Naming ``source``, the key and the value of the first problem found.
        """
        from hardpoint.io.files import parse_json_document

        data = parse_json_document(text, source, SELECTION_KIND)
        raw = data.get("variables")
        if not isinstance(raw, list):
            raise InputError(source, "variables", raw, "must be a list of variable names")
        variables = check_variables(raw, source, "variables") if raw else ()
        threshold = data.get("threshold_pct", DEFAULT_THRESHOLD_PCT)
        if isinstance(threshold, bool) or not isinstance(threshold, int | float) \
                or not 0.0 <= threshold < 100.0:
            raise InputError(source, "threshold_pct", threshold, "must be a number in [0, 100)")
        by = data.get("by", list(SELECTION_RESPONSES))
        if not isinstance(by, list) or not all(isinstance(r, str) for r in by):
            raise InputError(source, "by", by, "must be a list of response names")
        half: dict[str, float] = {}
        raw_half = data.get("half_range_mm", {})
        if not isinstance(raw_half, dict):
            raise InputError(source, "half_range_mm", raw_half, "must be a table")
        for v, h in raw_half.items():
            check_variables([v], source, f"half_range_mm.{v}")
            if isinstance(h, bool) or not isinstance(h, int | float) or not math.isfinite(h) \
                    or h <= 0:
                raise InputError(source, f"half_range_mm.{v}", h, "must be a number > 0, mm")
            half[v] = float(h)
        share = data.get("share_pct", {})
        if not isinstance(share, dict) or not all(isinstance(s, dict) for s in share.values()):
            raise InputError(source, "share_pct", share, "must be a table of tables")
        seed = data.get("seed")
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
            raise InputError(source, "seed", seed, "must be an integer or null")
        method = data.get("method", "doe")
        if method not in METHODS:
            raise InputError(source, "method", method, f"expected one of {', '.join(METHODS)}")
        return cls(variables=variables, threshold_pct=float(threshold), by=tuple(by),
                   method=method, seed=seed, half_range_mm=half,
                   share_pct={v: {r: float(x) for r, x in s.items()} for v, s in share.items()},
                   corner=str(data.get("corner", "")))

    def save(self, path: str | Path) -> Path:
        """Write the selection as JSON (atomically, via :mod:`hardpoint.io.files`)."""
        from hardpoint.io.files import write_text

        return write_text(path, self.to_json())

    @classmethod
    def load(cls, path: str | Path) -> Selection:
        """Read a selection file; errors name the file, the key and the value."""
        from hardpoint.io.files import read_text

        return cls.from_json(read_text(path), str(path))


def select(result: SensitivityResult, threshold_pct: float = DEFAULT_THRESHOLD_PCT,
           by: Sequence[str] = SELECTION_RESPONSES,
           half_range_mm: Mapping[str, float] | None = None,
           corner: str = "") -> Selection:
    """Select the variables whose share exceeds ``threshold_pct`` for any response of ``by``.

    Parameters
    ----------
    result : SensitivityResult
    threshold_pct : float
        Threshold, percent (strictly exceeded).
    by : sequence of str
        Responses whose shares count (default camber Cs, Cx and toe Ts, Tx).
    half_range_mm : mapping, optional
        Bounds of the variables to record with the selection, mm.
    corner : str
        Name of the corner, recorded with the selection.
    """
    if not 0.0 <= threshold_pct < 100.0:
        raise InputError("sensitivity", "threshold_pct", threshold_pct, "must be in [0, 100)")
    by = tuple(by)
    for r in by:
        if r not in result.share_pct:
            raise InputError("sensitivity", "by", r,
                             f"not an analysed response ({', '.join(result.responses)})")
    shares = np.column_stack([result.share_pct[r] for r in by])  # (k, len(by))
    chosen = np.any(shares > threshold_pct, axis=1)
    variables = tuple(n for n, c in zip(result.names, chosen, strict=True) if c)
    half = {} if half_range_mm is None else {v: float(half_range_mm[v]) for v in variables
                                              if v in half_range_mm}
    share = {n: {r: float(shares[i, j]) for j, r in enumerate(by)}
             for i, n in enumerate(result.names)}
    return Selection(variables, float(threshold_pct), by, result.method, result.seed, half,
                     share, corner)
