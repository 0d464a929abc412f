"""Second-order response surfaces of the responses over the selected design variables.

A :class:`ResponseSurface` is the polynomial

    y = a0 + sum_i a_i u_i + sum_{i<j} a_ij u_i u_j  [+ sum_i a_ii u_i^2]

in the *coded* variables ``u_i = (x_i - centre_i) / half_range_i`` (±1 at the bounds of a
design space, so every coefficient is in response units per half-range and the
coefficients are comparable), fitted by least squares. Pure squares are optional
(``squares=True``). The fit reports R², adjusted R² ``1 - (1 - R²)(n - 1)/(n - p)`` with
``p`` terms including the intercept, the training RMSE and, after :meth:`validate`, the
RMSE on a held-out sample; a :class:`PoorFitWarning` is issued when R² or adjusted R² is
below 0.95 (the method's acceptance limit).

Rows whose response is not finite (designs that cannot assemble) are left out of the fit
and counted in ``n_excluded_``, never treated as zeros.

:class:`ResponseSurfaces` holds one surface per response over the same variables and
predicts every response for a whole population at once (the surrogate mode of the
optimiser). :func:`latin_hypercube` and :func:`sample_size` give the designed sample
(at least three samples per term), :func:`fit_surfaces` does sample, evaluate, fit and
validate in one call.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
from scipy.stats import qmc

from hardpoint import defaults
from hardpoint.arrays import FloatArray
from hardpoint.blas import one_blas_thread
from hardpoint.errors import InputError

Evaluate = Callable[[FloatArray], Mapping[str, npt.ArrayLike]]

R2_LIMIT = 0.95
"""The method requires R² and adjusted R² above this."""
MIN_SAMPLES_PER_TERM = defaults.MIN_SAMPLES_PER_TERM
SURFACES_KIND = "hardpoint.response_surfaces"


class PoorFitWarning(UserWarning):
    """A response surface has R² or adjusted R² below :data:`R2_LIMIT`."""


def n_terms(k: int, squares: bool = False) -> int:
    """Number of terms (intercept included) of the second-order surface in ``k`` variables."""
    return 1 + k + k * (k - 1) // 2 + (k if squares else 0)


def sample_size(k: int, squares: bool = False,
                samples_per_term: float = MIN_SAMPLES_PER_TERM) -> int:
    """Training sample size: ``ceil(samples_per_term * n_terms)``, at least 3 per term.

    Raises
    ------
    InputError
        If ``samples_per_term`` < 3.
    """
    if not samples_per_term >= MIN_SAMPLES_PER_TERM:
        raise InputError("response surface", "samples_per_term", samples_per_term,
                         f"the method needs at least {MIN_SAMPLES_PER_TERM} samples per term")
    return math.ceil(samples_per_term * n_terms(k, squares))


def latin_hypercube(lower: npt.ArrayLike, upper: npt.ArrayLike, n_samples: int,
                    seed: int | np.random.Generator | None = 1) -> FloatArray:
    """Latin hypercube sample (scipy.stats.qmc) between bounds.

    Parameters
    ----------
    lower, upper : array_like, shape (k,)
        Bounds of each variable (for example mm).
    n_samples : int
    seed : int, Generator or None

    Returns
    -------
    ndarray, shape (n_samples, k)
    """
    lo = np.asarray(lower, dtype=np.float64)
    hi = np.asarray(upper, dtype=np.float64)
    if lo.ndim != 1 or lo.shape != hi.shape or not np.all(lo < hi):
        raise InputError("response surface", "bounds", [lo.tolist(), hi.tolist()],
                         "need 1-D lower < upper of equal length")
    if n_samples < 1:
        raise InputError("response surface", "n_samples", n_samples, "must be >= 1")
    sampler = qmc.LatinHypercube(d=lo.size, rng=np.random.default_rng(seed))
    return qmc.scale(sampler.random(int(n_samples)), lo, hi)


def _term_pairs(k: int, squares: bool) -> list[tuple[int, int]]:
    """Pairs (i, j) of the product terms; (-1, -1) intercept, (i, -1) linear."""
    pairs: list[tuple[int, int]] = [(-1, -1)]
    pairs += [(i, -1) for i in range(k)]
    pairs += [(i, j) for i in range(k) for j in range(i + 1, k)]
    if squares:
        pairs += [(i, i) for i in range(k)]
    return pairs


def term_names(names: Sequence[str], squares: bool = False) -> list[str]:
    """Term names: ``"1"``, ``"a"``, ``"a*b"``, ``"a^2"``, in coefficient order."""
    out = []
    for i, j in _term_pairs(len(names), squares):
        if i < 0:
            out.append("1")
        elif j < 0:
            out.append(names[i])
        elif i == j:
            out.append(f"{names[i]}^2")
        else:
            out.append(f"{names[i]}*{names[j]}")
    return out


def term_matrix(U: FloatArray, squares: bool = False) -> FloatArray:
    """Model matrix of coded variables ``U`` (n, k): shape (n, n_terms)."""
    n, k = U.shape
    cols = [np.ones(n)]
    cols += [U[:, i] for i in range(k)]
    iu, ju = np.triu_indices(k, 1)
    blocks = [np.column_stack(cols), U[:, iu] * U[:, ju]]
    if squares:
        blocks.append(U * U)
    return np.hstack(blocks)


class ResponseSurface:
    """Second-order polynomial response surface fitted by least squares.

    Parameters
    ----------
    names : sequence of str
        Variable names, k of them (term names are built from them).
    centre, half_range : array_like, shape (k,), optional
        Coding ``u = (x - centre) / half_range``; default the mid-range and half-range of the
        training sample.
    squares : bool
        Include pure squares ``u_i^2``.
    response : str
        Name of the response (labels and messages).

    Attributes
    ----------
    coef_ : ndarray, shape (n_terms,)
        Coefficients in coded units, order of ``term_names_``.
    term_names_ : list of str
    r2_, adj_r2_ : float
        Coefficient of determination and its adjusted form, on the training sample.
    rmse_ : float
        Root-mean-square training residual, response units.
    n_samples_ : int
        Training rows used; ``n_excluded_`` rows with a non-finite response were left out.
    holdout_rmse_, holdout_max_abs_error_ : float
        Set by :meth:`validate` (NaN before).
    n_holdout_ : int
    """

    def __init__(self, names: Sequence[str], *, centre: npt.ArrayLike | None = None,
                 half_range: npt.ArrayLike | None = None, squares: bool = False,
                 response: str = "y") -> None:
        self.names = tuple(names)
        self.centre = None if centre is None else np.asarray(centre, dtype=np.float64)
        self.half_range = None if half_range is None else np.asarray(half_range,
                                                                     dtype=np.float64)
        self.squares = bool(squares)
        self.response = response

    # -- helpers ------------------------------------------------------------------------------
    def _check_X(self, X: npt.ArrayLike) -> FloatArray:
        arr = np.asarray(X, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[1] != len(self.names):
            raise InputError("response surface", f"X ({self.response})",
                             f"array of shape {arr.shape}",
                             f"expected shape (n, {len(self.names)})")
        return arr

    def _coded(self, X: FloatArray) -> FloatArray:
        return (X - self.centre_) / self.half_range_

    def _fitted(self) -> None:
        if not hasattr(self, "coef_"):
            raise InputError("response surface", self.response, "not fitted",
                             "call fit(X, y) first")

    # -- verbs --------------------------------------------------------------------------------
    @one_blas_thread()  # the coefficients must not depend on the core count
    def fit(self, X: npt.ArrayLike, y: npt.ArrayLike) -> ResponseSurface:
        """Fit the surface to ``X`` (n, k) and ``y`` (n,); return ``self``.

        Rows with a non-finite ``y`` are left out (counted in ``n_excluded_``).

        Raises
        ------
        InputError
            On shape mismatch, or with fewer usable rows than terms + 1.

        Warns
        -----
        PoorFitWarning
            If R² or adjusted R² is below :data:`R2_LIMIT`.
        """
        arr = self._check_X(X)
        yv = np.asarray(y, dtype=np.float64)
        if yv.shape != (arr.shape[0],):
            raise InputError("response surface", f"y ({self.response})", f"shape {yv.shape}",
                             f"expected shape ({arr.shape[0]},)")
        keep = np.isfinite(yv) & np.all(np.isfinite(arr), axis=1)
        arr, yv = arr[keep], yv[keep]
        p = n_terms(len(self.names), self.squares)
        n = arr.shape[0]
        if n <= p:
            raise InputError("response surface", f"samples ({self.response})", n,
                             f"need more usable samples than the {p} terms "
                             f"({int((~keep).sum())} left out as failed)")
        if self.centre is not None and self.half_range is not None:
            centre, half = self.centre, self.half_range
        else:
            lo, hi = arr.min(axis=0), arr.max(axis=0)
            centre = 0.5 * (lo + hi) if self.centre is None else self.centre
            half = 0.5 * (hi - lo) if self.half_range is None else self.half_range
        half = np.where(np.asarray(half) > 0.0, half, 1.0)
        self.centre_ = np.array(centre, dtype=np.float64)
        self.half_range_ = np.array(half, dtype=np.float64)
        A = term_matrix(self._coded(arr), self.squares)
        coef, _, rank, _ = np.linalg.lstsq(A, yv, rcond=None)
        if rank < p:
            raise InputError("response surface", f"samples ({self.response})", n,
                             f"the sample does not determine all {p} terms (rank {rank}); "
                             "use a designed sample (Latin hypercube)")
        self.coef_ = coef
        self.term_names_ = term_names(self.names, self.squares)
        residual = yv - A @ coef
        ss_res = float(residual @ residual)
        ss_tot = float(np.sum((yv - yv.mean()) ** 2))
        scale = max(1.0, float(np.abs(yv).max())) ** 2 * n
        if ss_tot <= 1e-24 * scale:  # a constant response: a perfect fit iff residuals vanish
            self.r2_ = 1.0 if ss_res <= 1e-24 * scale else 0.0
        else:
            self.r2_ = 1.0 - ss_res / ss_tot
        self.adj_r2_ = 1.0 - (1.0 - self.r2_) * (n - 1) / (n - p)
        self.rmse_ = math.sqrt(ss_res / n)
        self.n_samples_ = n
        self.n_excluded_ = int((~keep).sum())
        self.holdout_rmse_ = math.nan
        self.holdout_max_abs_error_ = math.nan
        self.n_holdout_ = 0
        self._warn()
        return self

    def _warn(self) -> None:
        if self.r2_ < R2_LIMIT or self.adj_r2_ < R2_LIMIT:
            warnings.warn(
                f"response surface {self.response}: R² = {self.r2_:.4f}, adjusted R² = "
                f"{self.adj_r2_:.4f}; the method needs both above {R2_LIMIT}",
                PoorFitWarning, stacklevel=3)

    def predict(self, X: npt.ArrayLike) -> FloatArray:
        """Predict the response for a population ``X`` (n, k); returns shape (n,)."""
        self._fitted()
        arr = self._check_X(X)
        return np.asarray(term_matrix(self._coded(arr), self.squares) @ self.coef_,
                          dtype=np.float64)

    def rmse(self, X: npt.ArrayLike, y: npt.ArrayLike) -> float:
        """Root-mean-square prediction error on ``X`` (n, k), ``y`` (n,); non-finite y left out."""
        yv = np.asarray(y, dtype=np.float64)
        keep = np.isfinite(yv)
        if not keep.any():
            return math.nan
        err = self.predict(np.asarray(X, dtype=np.float64)[keep]) - yv[keep]
        return math.sqrt(float(np.mean(err * err)))

    def validate(self, X: npt.ArrayLike, y: npt.ArrayLike) -> ResponseSurface:
        """Record the error on a held-out sample (rows with non-finite y left out); ``self``."""
        yv = np.asarray(y, dtype=np.float64)
        keep = np.isfinite(yv)
        arr = self._check_X(X)[keep]
        if keep.any():
            err = self.predict(arr) - yv[keep]
            self.holdout_rmse_ = math.sqrt(float(np.mean(err * err)))
            self.holdout_max_abs_error_ = float(np.max(np.abs(err)))
        self.n_holdout_ = int(keep.sum())
        return self

    def statistics(self) -> dict[str, float | int]:
        """Fit statistics: r2, adj_r2, rmse, n_samples, n_excluded, n_terms, holdout_*."""
        self._fitted()
        return {"r2": self.r2_, "adj_r2": self.adj_r2_, "rmse": self.rmse_,
                "n_samples": self.n_samples_, "n_excluded": self.n_excluded_,
                "n_terms": len(self.coef_), "holdout_rmse": self.holdout_rmse_,
                "holdout_max_abs_error": self.holdout_max_abs_error_,
                "n_holdout": self.n_holdout_}

    # -- serialisation ------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain data of a fitted surface (JSON-ready)."""
        self._fitted()
        return {"response": self.response, "names": list(self.names), "squares": self.squares,
                "centre": self.centre_.tolist(), "half_range": self.half_range_.tolist(),
                "terms": list(self.term_names_), "coef": self.coef_.tolist(),
                "statistics": {k: (None if isinstance(v, float) and math.isnan(v) else v)
                               for k, v in self.statistics().items()}}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<surface>") -> ResponseSurface:
        """Rebuild a fitted surface from :meth:`to_dict` data."""
        try:
            names = [str(n) for n in data["names"]]
            squares = bool(data["squares"])
            surface = cls(names, centre=data["centre"], half_range=data["half_range"],
                          squares=squares, response=str(data["response"]))
            coef = np.asarray(data["coef"], dtype=np.float64)
            centre = np.asarray(data["centre"], dtype=np.float64)
            half = np.asarray(data["half_range"], dtype=np.float64)
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(source, "surface", str(exc), "missing or malformed field") from None
        expected = term_names(names, squares)
        response = surface.response
        if coef.shape != (len(expected),) or not np.all(np.isfinite(coef)):
            raise InputError(source, f"{response}.coef", f"{coef.size} values",
                             f"need {len(expected)} finite coefficients")
        if list(data.get("terms", expected)) != expected:
            raise InputError(source, f"{response}.terms", data.get("terms"),
                             "terms do not match the variables")
        if centre.shape != (len(names),) or half.shape != (len(names),) or np.any(half <= 0):
            raise InputError(source, f"{response}.half_range", half.tolist(),
                             "need one centre and one half-range > 0 per variable")
        surface.centre_, surface.half_range_, surface.coef_ = centre, half, coef
        surface.term_names_ = expected
        stats = data.get("statistics", {}) or {}

        def num(key: str, default: float = math.nan) -> float:
            value = stats.get(key)
            return default if value is None else float(value)

        surface.r2_, surface.adj_r2_, surface.rmse_ = num("r2"), num("adj_r2"), num("rmse")
        surface.n_samples_ = int(num("n_samples", 0))
        surface.n_excluded_ = int(num("n_excluded", 0))
        surface.holdout_rmse_ = num("holdout_rmse")
        surface.holdout_max_abs_error_ = num("holdout_max_abs_error")
        surface.n_holdout_ = int(num("n_holdout", 0))
        return surface


class ResponseSurfaces:
    """One :class:`ResponseSurface` per response over the same variables.

    Parameters
    ----------
    names : sequence of str
        Variable names (k).
    centre, half_range : array_like, shape (k,), optional
        Coding of every surface (for a design space: the baseline and the half-ranges).
    squares : bool
        Include pure squares.
    meta : mapping, optional
        Free data recorded with the surfaces (corner name, travel, seed).

    Attributes
    ----------
    surfaces_ : dict of str to ResponseSurface
    """

    def __init__(self, names: Sequence[str], *, centre: npt.ArrayLike | None = None,
                 half_range: npt.ArrayLike | None = None, squares: bool = False,
                 meta: Mapping[str, Any] | None = None) -> None:
        self.names = tuple(names)
        self.centre = centre
        self.half_range = half_range
        self.squares = bool(squares)
        self.meta = dict(meta or {})

    @property
    def responses(self) -> tuple[str, ...]:
        """Names of the fitted responses."""
        return tuple(self.surfaces_)

    def __getitem__(self, response: str) -> ResponseSurface:
        return self.surfaces_[response]

    def fit(self, X: npt.ArrayLike, Y: Mapping[str, npt.ArrayLike]) -> ResponseSurfaces:
        """Fit one surface per response of ``Y`` ({response: (n,)}) on ``X`` (n, k)."""
        self.surfaces_ = {
            r: ResponseSurface(self.names, centre=self.centre, half_range=self.half_range,
                               squares=self.squares, response=r).fit(X, y)
            for r, y in Y.items()
        }
        return self

    def validate(self, X: npt.ArrayLike, Y: Mapping[str, npt.ArrayLike]) -> ResponseSurfaces:
        """Record the held-out error of every surface whose response is in ``Y``."""
        for r, y in Y.items():
            if r in self.surfaces_:
                self.surfaces_[r].validate(X, y)
        return self

    def predict(self, X: npt.ArrayLike) -> dict[str, FloatArray]:
        """Predict every response for a population ``X`` (n, k): {response: (n,)}."""
        arr = np.asarray(X, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[1] != len(self.names):
            raise InputError("response surfaces", "X", f"array of shape {arr.shape}",
                             f"expected shape (n, {len(self.names)})")
        first = next(iter(self.surfaces_.values()))
        # every surface shares the coding and the terms: build the model matrix once
        A = term_matrix(first._coded(arr), self.squares)
        return {r: A @ s.coef_ for r, s in self.surfaces_.items()}

    def statistics(self) -> dict[str, dict[str, float | int]]:
        """Fit statistics per response (see :meth:`ResponseSurface.statistics`)."""
        return {r: s.statistics() for r, s in self.surfaces_.items()}

    def coefficient_table(self) -> pd.DataFrame:
        """Coefficients (coded units): one row per term, one column per response."""
        first = next(iter(self.surfaces_.values()))
        data = {"term": first.term_names_}
        data.update({r: s.coef_ for r, s in self.surfaces_.items()})
        return pd.DataFrame(data)

    def to_json(self) -> str:
        """Return the surfaces as JSON text."""
        data = {"kind": SURFACES_KIND, "names": list(self.names), "squares": self.squares,
                "meta": self.meta,
                "surfaces": {r: s.to_dict() for r, s in self.surfaces_.items()}}
        return json.dumps(data, indent=2) + "\n"

    @classmethod
    def from_json(cls, text: str, source: str = "<surfaces>") -> ResponseSurfaces:
        """Read surfaces written by :meth:`to_json`; errors name ``source``."""
        from hardpoint.io.files import parse_json_document

        data = parse_json_document(text, source, SURFACES_KIND)
        surfaces = data.get("surfaces")
        if not isinstance(surfaces, dict) or not surfaces:
            raise InputError(source, "surfaces", surfaces, "must be a non-empty table")
        names = [str(n) for n in data.get("names", [])]
        out = cls(names, squares=bool(data.get("squares", False)), meta=data.get("meta", {}))
        out.surfaces_ = {}
        for r, sd in surfaces.items():
            if not isinstance(sd, dict):
                raise InputError(source, f"surfaces.{r}", sd, "must be a table")
            s = ResponseSurface.from_dict(sd, source)
            if list(s.names) != names or s.squares != out.squares:
                raise InputError(source, f"surfaces.{r}.names", list(s.names),
                                 f"every surface must use the variables {names}")
            out.surfaces_[r] = s
        first = next(iter(out.surfaces_.values()))
        for r, s in out.surfaces_.items():
            if not (np.array_equal(s.centre_, first.centre_)
                    and np.array_equal(s.half_range_, first.half_range_)):
                raise InputError(source, f"surfaces.{r}.centre", s.centre_.tolist(),
                                 "every surface must share one coding")
        out.centre, out.half_range = first.centre_, first.half_range_
        return out

    def save(self, path: str | Path) -> Path:
        """Write the surfaces as JSON (atomically, via :mod:`hardpoint.io.files`)."""
        from hardpoint.io.files import write_text

        return write_text(path, self.to_json())

    @classmethod
    def load(cls, path: str | Path) -> ResponseSurfaces:
        """Read a surfaces file; errors name the file, the key and the value."""
        from hardpoint.io.files import read_text

        return cls.from_json(read_text(path), str(path))


@dataclass(frozen=True, eq=False)
class SurfaceFit:
    """Result of :func:`fit_surfaces`: the surfaces and the data they were fitted on.

    Attributes
    ----------
    surfaces : ResponseSurfaces
    X_train, X_test : ndarray, shape (n_train, k), (n_test, k)
    Y_train, Y_test : dict of str to ndarray, shapes (n_train,), (n_test,)
        Evaluated responses, NaN for designs that failed.
    failed_train, failed_test : ndarray of bool
        Designs whose responses were not all finite (left out of fit and validation).
    """

    surfaces: ResponseSurfaces
    X_train: FloatArray
    Y_train: dict[str, FloatArray]
    X_test: FloatArray
    Y_test: dict[str, FloatArray]
    failed_train: npt.NDArray[np.bool_]
    failed_test: npt.NDArray[np.bool_]


def _evaluate(evaluate: Evaluate, X: FloatArray, responses: Sequence[str] | None
              ) -> tuple[dict[str, FloatArray], npt.NDArray[np.bool_]]:
    out = evaluate(X)
    names = tuple(out) if responses is None else tuple(responses)
    Y = {r: np.asarray(out[r], dtype=np.float64) for r in names}
    failed = ~np.all(np.column_stack([np.isfinite(y) for y in Y.values()]), axis=1)
    # a design that fails is left out of every surface, even if some responses were finite
    return {r: np.where(failed, np.nan, y) for r, y in Y.items()}, failed


def fit_surfaces(names: Sequence[str], lower: npt.ArrayLike, upper: npt.ArrayLike,
                 evaluate: Evaluate, *, centre: npt.ArrayLike | None = None,
                 squares: bool = False, samples_per_term: float = MIN_SAMPLES_PER_TERM,
                 n_test: int | None = None, seed: int | None = 1,
                 responses: Sequence[str] | None = None,
                 meta: Mapping[str, Any] | None = None) -> SurfaceFit:
    """Sample, evaluate, fit and validate one surface per response.

    Parameters
    ----------
    names : sequence of str
        Variables (k).
    lower, upper : array_like, shape (k,)
        Bounds of the Latin hypercube samples.
    evaluate : callable
        ``X (n, k) -> {response: y (n,)}``, NaN for a design that cannot be evaluated.
    centre : array_like, shape (k,), optional
        Coding centre (default mid-range); the half-range is ``(upper - lower) / 2`` when
        ``centre`` is the mid-range, else ``max(upper - centre, centre - lower)``.
    squares : bool
        Include pure squares.
    samples_per_term : float
        Training samples per term, >= 3.
    n_test : int, optional
        Held-out sample size (its own Latin hypercube); default a quarter of the training
        size, at least 10.
    seed : int or None
        Seeds both samples.
    responses : sequence of str, optional
        Responses to fit; default all the model returns.
    meta : mapping, optional
        Recorded with the surfaces.
    """
    lo = np.asarray(lower, dtype=np.float64)
    hi = np.asarray(upper, dtype=np.float64)
    names = tuple(names)
    if lo.shape != (len(names),):
        raise InputError("response surface", "bounds", lo.tolist(),
                         f"need one bound per variable ({len(names)})")
    c = 0.5 * (lo + hi) if centre is None else np.asarray(centre, dtype=np.float64)
    half = np.maximum(hi - c, c - lo)
    n_train = sample_size(len(names), squares, samples_per_term)
    n_hold = max(10, n_train // 4) if n_test is None else int(n_test)
    train_rng, test_rng = np.random.default_rng(seed).spawn(2)
    X_train = latin_hypercube(lo, hi, n_train, train_rng)
    X_test = latin_hypercube(lo, hi, n_hold, test_rng) if n_hold > 0 else np.empty((0, lo.size))
    Y_train, failed_train = _evaluate(evaluate, X_train, responses)
    if n_hold > 0:
        Y_test, failed_test = _evaluate(evaluate, X_test, tuple(Y_train))
    else:
        Y_test, failed_test = {r: np.empty(0) for r in Y_train}, np.zeros(0, dtype=bool)
    info = dict(meta or {})
    info.update({"seed": seed, "samples_per_term": samples_per_term, "n_train": n_train,
                 "n_test": n_hold, "n_failed_train": int(failed_train.sum()),
                 "n_failed_test": int(failed_test.sum()),
                 "lower": lo.tolist(), "upper": hi.tolist()})
    surfaces = ResponseSurfaces(names, centre=c, half_range=half, squares=squares, meta=info)
    surfaces.fit(X_train, Y_train)
    if n_hold > 0:
        surfaces.validate(X_test, Y_test)
    return SurfaceFit(surfaces, X_train, Y_train, X_test, Y_test, failed_train, failed_test)
