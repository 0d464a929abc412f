"""Tyre wear work along a travel sweep, its comprehensive value and before/after comparisons.

For travel samples ``z_i`` with toe ``toe_i``, camber ``camber_i`` (and optionally the load
``Fz_i``), the wear work per contact passage is ``W_i = W(Fz_i, toe_i, camber_i)`` from the
brush model (:meth:`hardpoint.tyre.model.TyreModel.wear`). The **comprehensive wear work** is
the mean over the stroke,

    W_c = 1/(z_max - z_min) * int W(z) dz          (trapezoid rule),

or, with travel weights ``w(z)`` (how often the wheel sits at each travel),
``int w W dz / int w dz``. The camber part and the toe part are averaged the same way. The
maximum and the values at both ends of the stroke are reported too. The improvement of a
new design is ``100 (1 - W_after / W_before)`` with the same tyre parameters.

Every result here is a frozen dataclass with ``to_dict()``; nothing here plots or writes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.defaults import CAMBER_MODES, CamberMode
from hardpoint.errors import InputError
from hardpoint.io.codec import Encoded
from hardpoint.travel import travel_grid
from hardpoint.tyre.brush import ARGUMENT
from hardpoint.tyre.model import TyreModel
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


class StrokeCurves(Protocol):
    """What :func:`wear_of_sweep` reads of a kinematic
    :class:`~hardpoint.kinematics.sweep.Sweep` (the tyre layer sits below the kinematics)."""

    @property
    def travel_mm(self) -> FloatArray: ...
    @property
    def camber_deg(self) -> FloatArray: ...
    @property
    def toe_deg(self) -> FloatArray: ...

SUMMARY_FIGURES: tuple[tuple[str, str], ...] = (
    ("comprehensive_nmm", "comprehensive wear work (mean over the stroke)"),
    ("camber_part_nmm", "camber part (mean over the stroke)"),
    ("toe_part_nmm", "toe part (mean over the stroke)"),
    ("max_nmm", "maximum along the stroke"),
    ("rebound_end_nmm", "at maximum rebound (travel min)"),
    ("jounce_end_nmm", "at maximum jounce (travel max)"),
)
"""Figures of a :class:`WearSummary`, in table order, with a description of each."""

CSV_COLUMNS: tuple[str, ...] = (
    "travel_mm", "camber_deg", "toe_deg", "wear_camber_nmm", "wear_toe_nmm", "wear_nmm",
)
"""Columns of :meth:`SweepWear.columns` for one corner (plus ``load_n`` if loads were given)."""


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    return value


def _scalar_or_array(x: FloatArray) -> FloatArray | float:
    return float(x) if np.ndim(x) == 0 else x


def _check_finite(values: FloatArray, key: str) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        idx = np.unravel_index(i, values.shape)
        raise InputError(ARGUMENT, f"{key}[{', '.join(str(int(j)) for j in idx)}]",
                         float(values.ravel()[i]), "must be finite (not NaN or infinite)")


def _check_travel(travel_mm: npt.ArrayLike) -> FloatArray:
    return travel_grid(travel_mm, source=ARGUMENT)


def _check_weights(weights: npt.ArrayLike | None, travel: FloatArray) -> FloatArray | None:
    if weights is None:
        return None
    try:
        w = np.asarray(weights, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(ARGUMENT, "weights", weights, "must be an array of numbers") from None
    if w.shape != travel.shape:
        raise InputError(ARGUMENT, "weights", f"shape {w.shape}",
                         f"must have the shape of travel_mm {travel.shape}")
    _check_finite(w, "weights")
    if (w < 0.0).any():
        i = int(np.flatnonzero(w < 0.0)[0])
        raise InputError(ARGUMENT, f"weights[{i}]", float(w[i]), "must be >= 0")
    if not np.trapezoid(w, travel) > 0.0:
        raise InputError(ARGUMENT, "weights", w.tolist(),
                         "must not be zero over the whole stroke")
    return w


def stroke_mean(travel_mm: npt.ArrayLike, values: npt.ArrayLike,
                weights: npt.ArrayLike | None = None) -> FloatArray | float:
    """Mean of ``values`` over the stroke by the trapezoid rule.

    ``int v dz / (z_max - z_min)``, or ``int w v dz / int w dz`` with weights.

    Parameters
    ----------
    travel_mm : array_like, shape (n_travel,)
        Strictly increasing travel, mm.
    values : array_like, shape (..., n_travel)
        Values at each travel point (last axis along the stroke).
    weights : array_like, shape (n_travel,), optional
        Non-negative travel weights w(z), not all zero.

    Returns
    -------
    float or ndarray, shape (...)
    """
    t = _check_travel(travel_mm)
    v = np.asarray(values, dtype=np.float64)
    w = _check_weights(weights, t)
    if w is None:
        return _scalar_or_array(np.asarray(np.trapezoid(v, t, axis=-1) / (t[-1] - t[0])))
    return _scalar_or_array(np.asarray(np.trapezoid(w * v, t, axis=-1) / np.trapezoid(w, t)))


@by_value
@dataclass(frozen=True)
class WearSummary(Encoded):
    """Comprehensive figures of wear work along a stroke, N·mm per contact passage.

    Each field is a float for one corner or an array of shape (n_designs,) for a batch.

    Attributes
    ----------
    comprehensive_nmm : float or ndarray
        Mean wear work over the stroke (weighted if ``weighted``).
    camber_part_nmm, toe_part_nmm : float or ndarray
        Means of the camber part and of the toe part.
    max_nmm : float or ndarray
        Largest wear work along the stroke.
    rebound_end_nmm, jounce_end_nmm : float or ndarray
        Wear work at the stroke's ends: travel min (max rebound) and max (max jounce).
    weighted : bool
        True if travel weights were used for the means.
    """

    comprehensive_nmm: FloatArray | float
    camber_part_nmm: FloatArray | float
    toe_part_nmm: FloatArray | float
    max_nmm: FloatArray | float
    rebound_end_nmm: FloatArray | float
    jounce_end_nmm: FloatArray | float
    weighted: bool = False


@by_value
@dataclass(frozen=True)
class SweepWear:
    """Wear work at every travel point of a stroke and its :class:`WearSummary`.

    Attributes
    ----------
    travel_mm : ndarray, shape (n_travel,)
        Travel, jounce positive, mm.
    camber_deg, toe_deg : ndarray, shape (n_travel,) or (n_designs, n_travel)
        Camber (+ top outboard) and toe (+ toe-in), deg.
    load_n : ndarray or None
        Wheel load per point, N; None = the tyre's nominal load everywhere.
    wear_camber_nmm, wear_toe_nmm, wear_nmm : ndarray, shape like ``camber_deg``
        Camber part, toe part and total wear work per contact passage, N·mm (see
        :class:`hardpoint.tyre.model.WearWork` for the parts in each mode).
    weights : ndarray, shape (n_travel,), or None
        Travel weights used for the means.
    mode : str
        Camber mode, one of :data:`hardpoint.tyre.model.CAMBER_MODES`.
    tyre : TyreModel
        The brush parameters used.
    summary : WearSummary
        Comprehensive figures.
    name : str
        Label of the corner (tables, legends).
    """

    travel_mm: FloatArray
    camber_deg: FloatArray
    toe_deg: FloatArray
    load_n: FloatArray | None
    wear_camber_nmm: FloatArray
    wear_toe_nmm: FloatArray
    wear_nmm: FloatArray
    weights: FloatArray | None
    mode: str
    tyre: TyreModel
    summary: WearSummary
    name: str = ""

    @property
    def is_batch(self) -> bool:
        """True for a batch of designs (2-D arrays)."""
        return self.wear_nmm.ndim == 2

    def columns(self) -> dict[str, FloatArray]:
        """Per-point columns of :data:`CSV_COLUMNS` (and ``load_n``), one corner only."""
        if self.is_batch:
            raise ValueError("columns() needs a single corner; this is a batch of designs")
        cols = {name: np.asarray(getattr(self, name)) for name in CSV_COLUMNS}
        if self.load_n is not None:
            cols["load_n"] = np.broadcast_to(self.load_n, self.travel_mm.shape)
        return cols

    def to_pandas(self) -> pd.DataFrame:
        """One row per travel point (one corner only)."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def to_dict(self, points: bool = False) -> dict[str, Any]:
        """Summary, mode, stroke, tyre parameters and assumptions (JSON-ready).

        Parameters
        ----------
        points : bool
            Also include the per-point columns.
        """
        out: dict[str, Any] = {"name": self.name, "mode": self.mode}
        out.update(self.summary.to_dict())
        out["travel"] = {"min_mm": float(self.travel_mm[0]), "max_mm": float(self.travel_mm[-1]),
                         "n": int(self.travel_mm.size)}
        tyre = _jsonable_dict(self.tyre.to_dict())
        out["assumptions"] = tyre.pop("assumptions")
        out["tyre"] = tyre
        if points:
            cols = {name: getattr(self, name) for name in CSV_COLUMNS}
            if self.load_n is not None:
                cols["load_n"] = self.load_n
            out["points"] = {k: _jsonable(np.asarray(v)) for k, v in cols.items()}
        return out


def _jsonable_dict(d: dict[str, Any]) -> dict[str, Any]:
    return {k: _jsonable(v) for k, v in d.items()}


def wear_of_curves(travel_mm: npt.ArrayLike, camber_deg: npt.ArrayLike, toe_deg: npt.ArrayLike,
               tyre: TyreModel, *, load_n: npt.ArrayLike | None = None,
               camber_mode: CamberMode = "parts", weights: npt.ArrayLike | None = None,
               name: str = "") -> SweepWear:
    """Wear work at every travel point and its comprehensive figures.

    Parameters
    ----------
    travel_mm : array_like, shape (n_travel,)
        Strictly increasing wheel travel, jounce positive, mm.
    camber_deg, toe_deg : array_like, shape (n_travel,) or (n_designs, n_travel)
        Camber (+ top outboard) and toe (+ toe-in) at each travel point, deg.
    tyre : TyreModel
        Brush parameters (e.g. ``TyreModel.from_corner(corner)``).
    load_n : array_like, optional
        Wheel load per point, N, broadcast against ``camber_deg``; default the tyre's
        nominal load.
    camber_mode : {"parts", "signed", "spin"}
        Camber route (:meth:`hardpoint.tyre.model.TyreModel.wear`).
    weights : array_like, shape (n_travel,), optional
        Non-negative travel weights for the means.
    name : str
        Label of the corner.

    Returns
    -------
    SweepWear

    Raises
    ------
    InputError
        For NaN angles, a non-increasing travel, arrays of the wrong shape, bad weights,
        a bad camber_mode or a non-positive load.
    """
    if camber_mode not in CAMBER_MODES:
        raise InputError(ARGUMENT, "camber_mode", camber_mode,
                         f"expected one of {', '.join(CAMBER_MODES)}")
    t = _check_travel(travel_mm)
    arrays = {}
    for key, value in (("camber_deg", camber_deg), ("toe_deg", toe_deg)):
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(ARGUMENT, key, value, "must be an array of numbers") from None
        if arr.ndim not in (1, 2) or arr.shape[-1] != t.size:
            raise InputError(ARGUMENT, key, f"shape {arr.shape}",
                             f"must have shape ({t.size},) or (n_designs, {t.size})")
        _check_finite(arr, key)
        arrays[key] = arr
    camber, toe = np.broadcast_arrays(arrays["camber_deg"], arrays["toe_deg"])
    load = None
    if load_n is not None:
        try:
            load = np.broadcast_to(np.asarray(load_n, dtype=np.float64), camber.shape)
        except ValueError:
            raise InputError(ARGUMENT, "load_n", f"shape {np.shape(load_n)}",
                             f"must broadcast to {camber.shape}") from None
        load = np.array(load)
    w = _check_weights(weights, t)
    work = tyre.wear(toe, camber, load, camber_mode=camber_mode)
    total = np.asarray(work.total_nmm, dtype=np.float64)
    cam_part = np.asarray(work.camber_nmm, dtype=np.float64)
    toe_part = np.asarray(work.toe_nmm, dtype=np.float64)
    summary = WearSummary(
        comprehensive_nmm=stroke_mean(t, total, w),
        camber_part_nmm=stroke_mean(t, cam_part, w),
        toe_part_nmm=stroke_mean(t, toe_part, w),
        max_nmm=_scalar_or_array(total.max(axis=-1)),
        rebound_end_nmm=_scalar_or_array(total[..., 0]),
        jounce_end_nmm=_scalar_or_array(total[..., -1]),
        weighted=w is not None,
    )
    return SweepWear(travel_mm=t, camber_deg=np.array(camber), toe_deg=np.array(toe),
                     load_n=load, wear_camber_nmm=cam_part, wear_toe_nmm=toe_part,
                     wear_nmm=total, weights=w, mode=camber_mode, tyre=tyre, summary=summary,
                     name=name)


def wear_of_sweep(sweep: StrokeCurves, tyre: TyreModel, *, load_n: npt.ArrayLike | None = None,
                  camber_mode: CamberMode = "parts", weights: npt.ArrayLike | None = None,
                  name: str = "") -> SweepWear:
    """:func:`wear_of_curves` on a kinematic :class:`~hardpoint.kinematics.sweep.Sweep`
    (its travel, camber, toe).

    Parameters
    ----------
    sweep : Sweep
        One corner or a batch (failed designs have NaN angles and raise InputError).
    tyre, load_n, camber_mode, weights, name
        As in :func:`wear_of_curves`.
    """
    return wear_of_curves(sweep.travel_mm, sweep.camber_deg, sweep.toe_deg, tyre, load_n=load_n,
                      camber_mode=camber_mode, weights=weights, name=name)


@dataclass(frozen=True)
class ComparisonRow(Encoded):
    """One figure before and after.

    Attributes
    ----------
    figure : str
        Field name of :class:`WearSummary` (e.g. ``"comprehensive_nmm"``).
    before_nmm, after_nmm : float
        Values, N·mm.
    change_pct : float
        ``100 (after / before - 1)``: negative = less wear after; NaN if ``before`` is 0.
    """

    figure: str
    before_nmm: float
    after_nmm: float
    change_pct: float


def relative_change_pct(before: npt.ArrayLike, after: npt.ArrayLike) -> FloatArray | float:
    """``100 (after / before - 1)``, percent, negative = less after (NaN where ``before``
    is 0): :data:`hardpoint.change.CHANGE_DEFINITION`."""
    b = np.asarray(before, dtype=np.float64)
    a = np.asarray(after, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(b != 0.0, 100.0 * (a / np.where(b != 0.0, b, 1.0) - 1.0), np.nan)
    return _scalar_or_array(out)


@dataclass(frozen=True)
class WearComparison:
    """Before/after comparison of two single-corner wear results with the same tyre.

    Attributes
    ----------
    before, after : SweepWear
        The two results (same tyre model, mode and travel).
    rows : tuple of ComparisonRow
        One per figure of :data:`SUMMARY_FIGURES`, in that order.
    """

    before: SweepWear
    after: SweepWear
    rows: tuple[ComparisonRow, ...]

    def row(self, figure: str) -> ComparisonRow:
        """The row of one figure, e.g. ``"comprehensive_nmm"``."""
        for r in self.rows:
            if r.figure == figure:
                return r
        raise KeyError(figure)

    def to_dict(self) -> dict[str, Any]:
        """Names, mode and one entry per figure ``{before_nmm, after_nmm, change_pct}``
        (:class:`hardpoint.tyre.report.WearChange`)."""
        from hardpoint.tyre.report import WearChange

        return WearChange.of(self).to_dict()


def compare(before: SweepWear, after: SweepWear) -> WearComparison:
    """Compare two wear results; the relative change is ``100 (after / before - 1)``.

    Raises
    ------
    InputError
        If either is a batch, or they differ in tyre parameters, mode or travel.
    """
    for key, result in (("before", before), ("after", after)):
        if result.is_batch:
            raise InputError(ARGUMENT, key, result.name, "compare needs single-corner results")
    if before.tyre != after.tyre:
        raise InputError(ARGUMENT, "after.tyre", after.name,
                         "compare needs the same tyre parameters before and after")
    if before.mode != after.mode:
        raise InputError(ARGUMENT, "after.mode", after.mode,
                         f"differs from before.mode = {before.mode!r}")
    if not np.array_equal(before.travel_mm, after.travel_mm):
        raise InputError(ARGUMENT, "after.travel_mm", f"{after.travel_mm.size} points",
                         "compare needs the same travel points before and after")
    if (before.weights is None) != (after.weights is None) or (
            before.weights is not None and after.weights is not None
            and not np.array_equal(before.weights, after.weights)):
        raise InputError(ARGUMENT, "after.weights", after.summary.weighted,
                         "compare needs the same travel weights before and after")
    rows = []
    for figure, _ in SUMMARY_FIGURES:
        b = float(getattr(before.summary, figure))
        a = float(getattr(after.summary, figure))
        rows.append(ComparisonRow(figure, b, a, float(relative_change_pct(b, a))))
    return WearComparison(before=before, after=after, rows=tuple(rows))


@by_value
@dataclass(frozen=True)
class WearCurve(Encoded):
    """Wear work against one angle with the other held at zero (effect-of curves).

    Attributes
    ----------
    angle : {"camber", "toe"}
        The angle varied.
    angle_deg : ndarray, shape (n,)
        Its values, deg.
    wear_nmm : ndarray, shape (n,)
        Wear work per contact passage, N·mm.
    mode : str
        Camber mode used.
    load_n : float
        Wheel load, N.
    """

    angle: str
    angle_deg: FloatArray
    wear_nmm: FloatArray
    mode: str
    load_n: float


def effect_curve(tyre: TyreModel, angle: str, angles_deg: Sequence[float] | FloatArray | None
                 = None, *, camber_mode: CamberMode = "parts", load_n: float | None = None
                 ) -> WearCurve:
    """Wear work against camber (toe 0) or against toe (camber 0).

    Parameters
    ----------
    tyre : TyreModel
    angle : {"camber", "toe"}
        The angle to vary.
    angles_deg : array_like, optional
        Its values, deg; default 0 to 5 deg in 101 steps.
    camber_mode : {"parts", "signed", "spin"}
        Camber route.
    load_n : float, optional
        Wheel load, N; default the tyre's nominal load.
    """
    if angle not in ("camber", "toe"):
        raise InputError(ARGUMENT, "angle", angle, "expected 'camber' or 'toe'")
    x = np.linspace(0.0, 5.0, 101) if angles_deg is None else np.asarray(angles_deg, float)
    if angle == "camber":
        work = tyre.wear(0.0, x, load_n, camber_mode=camber_mode)
    else:
        work = tyre.wear(x, 0.0, load_n, camber_mode=camber_mode)
    fz = tyre.nominal_load_n if load_n is None else float(load_n)
    return WearCurve(angle=angle, angle_deg=np.array(x), mode=camber_mode, load_n=fz,
                     wear_nmm=np.broadcast_to(np.asarray(work.total_nmm), x.shape).copy())


def effect_over_ranges(tyre: TyreModel, angle: str, angles_deg: Sequence[npt.ArrayLike], *,
                       camber_mode: CamberMode = "parts", points: int = 201
                       ) -> tuple[WearCurve, list[tuple[float, float]]]:
    """The effect curve of ``angle`` over every range the designs sweep, and the ranges.

    Parameters
    ----------
    tyre : TyreModel
    angle : {"camber", "toe"}
    angles_deg : sequence of array_like
        Each design's camber or toe over its stroke, deg (NaN where it does not assemble).
    camber_mode : {"parts", "signed", "spin"}
    points : int
        Samples of the curve.

    Returns
    -------
    (curve, ranges)
        The curve from the smallest to the largest angle of any design (0 included),
        padded by 5 % of that span plus 0.1 deg on each side, and each design's
        ``(min, max)``, deg.
    """
    ranges = [(float(np.nanmin(a)), float(np.nanmax(a))) for a in angles_deg]
    lo = min(0.0, *(r[0] for r in ranges))
    hi = max(0.0, *(r[1] for r in ranges))
    pad = 0.05 * (hi - lo) + 0.1
    x = np.linspace(lo - pad, hi + pad, points)
    return effect_curve(tyre, angle, x, camber_mode=camber_mode), ranges


__all__ = [
    "CSV_COLUMNS",
    "SUMMARY_FIGURES",
    "ComparisonRow",
    "SweepWear",
    "WearComparison",
    "WearCurve",
    "WearSummary",
    "compare",
    "effect_curve",
    "effect_over_ranges",
    "relative_change_pct",
    "stroke_mean",
    "wear_of_curves",
    "wear_of_sweep",
]
