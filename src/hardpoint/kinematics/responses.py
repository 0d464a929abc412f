"""The design responses of the method (``docs/method.md``, "Responses and objectives"), plus
the stroke-wide guards and the wear work.

Paper responses (:data:`hardpoint.names.PAPER_RESPONSES`):

* ``Cs`` camber at maximum jounce and ``Cx`` camber at maximum rebound, deg;
* ``Ts`` toe at maximum jounce and ``Tx`` toe at maximum rebound, deg;
* ``Sm`` |half-track change| between the design position and maximum jounce, mm;
* ``Ctm`` caster at the design position, deg;
* ``Km`` KPI at the design position minus the baseline design's KPI, deg.

Guard responses over the whole stroke (:data:`hardpoint.names.GUARD_RESPONSES`):

* ``caster_range_deg`` and ``kpi_range_deg``: max - min of caster and of KPI, deg;
* ``trail_min_mm``: the smallest mechanical trail, mm;
* ``scrub_change_max_mm``: the largest |scrub radius - baseline scrub radius| at the same
  travel points, mm (the baseline's scrub curve is an input, as its KPI is for ``Km``);
* ``recession_range_mm``: max - min of the wheel centre's fore-aft (x) position over the
  stroke (wheel recession), mm.

Wear responses (:data:`hardpoint.names.WEAR_RESPONSES`): ``W``, ``W_camber`` and ``W_toe``,
the comprehensive wear work and its camber and toe parts, N·mm per contact passage: the
trapezoid stroke mean of the brush-model wear work along the sweep at the static load,
camber mode ``"parts"``, exactly :func:`hardpoint.tyre.wear.wear_of_sweep`. They are NaN
(the others defined) for a design outside the brush model's domain: a toe of 90 deg or
more, or a camber slip angle ``k_gamma |camber|`` of 90 deg or more, somewhere in the
stroke.

Maximum jounce and rebound are the largest and smallest travel of the sweep. Caster and
KPI at the design position come straight from the design ball joints. A design that fails
to assemble anywhere in the stroke has NaN for **every** response.

Layers: the wear responses use the tyre layer, which sits above the kinematics; the tyre
model is therefore passed in by the caller (a :class:`hardpoint.tyre.model.TyreModel`) and
:mod:`hardpoint.tyre.wear` is imported only when wear is asked for.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.defaults import CamberMode
from hardpoint.errors import InputError
from hardpoint.kinematics import alignment
from hardpoint.kinematics.sweep import Sweep, sweep_batch
from hardpoint.names import PAPER_RESPONSES, POINT_INDEX, RESPONSES, WEAR_RESPONSES

if TYPE_CHECKING:
    from hardpoint.tyre.model import TyreModel


WEAR_MODE: CamberMode = "parts"
"""Camber mode of the wear responses (see :meth:`hardpoint.tyre.model.TyreModel.wear`)."""


def design_caster_kpi_deg(points: npt.ArrayLike,
                          side: str = "left") -> tuple[FloatArray, FloatArray]:
    """Caster and KPI at the design position from hardpoints (..., 11, 3), deg."""
    pts = np.asarray(points, dtype=np.float64)
    lo = pts[..., POINT_INDEX["lca_outer"], :]
    uo = pts[..., POINT_INDEX["uca_outer"], :]
    sgn = 1.0 if side == "left" else -1.0
    return alignment.caster_deg(lo, uo), alignment.kpi_deg(lo, uo, sgn)


def check_names(names: Sequence[str], source: str = "responses") -> tuple[str, ...]:
    """Validate a selection of response names; returns them in :data:`RESPONSES` order."""
    if isinstance(names, str):
        names = (names,)
    bad = [n for n in names if n not in RESPONSES]
    if bad:
        raise InputError(source, "responses", bad[0],
                         f"unknown response (expected: {', '.join(RESPONSES)})")
    return tuple(n for n in RESPONSES if n in names)


def _stroke_wear(result: Sweep, tyre: TyreModel, good: npt.NDArray[np.bool_]
                 ) -> dict[str, FloatArray]:
    """W, W_camber, W_toe of the designs that assemble everywhere (NaN for the others)."""
    from hardpoint.tyre.wear import wear_of_curves  # only when wear is asked for

    camber = np.atleast_2d(result.camber_deg)
    toe = np.atleast_2d(result.toe_deg)
    good_b = np.atleast_1d(good).copy()
    # the brush model's domain: |toe| < 90 deg and a camber slip angle below 90 deg
    k_gamma = float(tyre.camber_slip_ratio_at())
    with np.errstate(invalid="ignore"):
        inside = np.all((np.abs(toe) < 90.0)
                        & (np.radians(k_gamma * np.abs(camber)) < np.pi / 2.0), axis=-1)
    good_b &= inside
    out = {name: np.full(camber.shape[0], np.nan) for name in WEAR_RESPONSES}
    if good_b.any():
        # exactly wear_of_sweep on the designs that have angles at every travel point
        summary = wear_of_curves(result.travel_mm, camber[good_b], toe[good_b], tyre,
                             camber_mode=WEAR_MODE).summary
        out["W"][good_b] = summary.comprehensive_nmm
        out["W_camber"][good_b] = summary.camber_part_nmm
        out["W_toe"][good_b] = summary.toe_part_nmm
    if not result.is_batch:
        return {k: v[0] for k, v in out.items()}
    return out


def responses(
    result: Sweep,
    baseline_kpi_deg: float,
    *,
    baseline_scrub_mm: npt.ArrayLike | None = None,
    tyre: TyreModel | None = None,
    names: Sequence[str] = PAPER_RESPONSES,
) -> dict[str, FloatArray]:
    """Responses of a sweep.

    Parameters
    ----------
    result : Sweep
        One corner or a batch.
    baseline_kpi_deg : float
        KPI of the baseline design at its design position, deg (``Km`` is relative to it).
    baseline_scrub_mm : array_like, shape (n_travel,), optional
        Scrub radius of the baseline design at the sweep's travel points, mm; needed for
        ``scrub_change_max_mm``.
    tyre : TyreModel, optional
        Brush parameters at the static load (``TyreModel.from_corner(corner)``); needed
        for ``W``, ``W_camber`` and ``W_toe``.
    names : sequence of str
        Responses to compute, any of :data:`hardpoint.names.RESPONSES` (default the
        paper's seven).

    Returns
    -------
    dict of str to ndarray
        Each of shape (n_designs,) for a batch or () for one corner, in
        :data:`RESPONSES` order; NaN for every response of a design that cannot assemble
        somewhere in the stroke.
    """
    wanted = check_names(names)
    jounce = int(np.argmax(result.travel_mm))
    rebound = int(np.argmin(result.travel_mm))
    good = result.design_ok
    out: dict[str, FloatArray] = {}
    caster, kpi = design_caster_kpi_deg(result.poses.design_points, result.poses.side)
    if not result.is_batch:
        caster, kpi = caster[0], kpi[0]
    values: dict[str, Callable[[], npt.ArrayLike]] = {
        "Cs": lambda: result.camber_deg[..., jounce],
        "Cx": lambda: result.camber_deg[..., rebound],
        "Ts": lambda: result.toe_deg[..., jounce],
        "Tx": lambda: result.toe_deg[..., rebound],
        "Sm": lambda: np.abs(result.half_track_change_mm[..., jounce]),
        "Ctm": lambda: caster,
        "Km": lambda: kpi - baseline_kpi_deg,
        "caster_range_deg": lambda: _range(result.caster_deg, good),
        "kpi_range_deg": lambda: _range(result.kpi_deg, good),
        "trail_min_mm": lambda: _min(result.trail_mm, good),
        "scrub_change_max_mm": lambda: _scrub_change(result, baseline_scrub_mm, good),
        "recession_range_mm": lambda: _range(result.wheel_center_x_shift_mm, good),
    }
    wear = None
    if any(n in WEAR_RESPONSES for n in wanted):
        if tyre is None:
            raise InputError("responses", "tyre", None,
                             "the wear responses W, W_camber, W_toe need a tyre model")
        wear = _stroke_wear(result, tyre, good)
    for name in wanted:
        value = wear[name] if name in WEAR_RESPONSES and wear is not None else values[name]()
        out[name] = np.where(good, value, np.nan)
    return out


def _range(values: FloatArray, good: npt.NDArray[np.bool_]) -> FloatArray:
    with np.errstate(invalid="ignore"):
        v = np.where(np.asarray(good)[..., None], values, 0.0)
        return np.asarray(v.max(axis=-1) - v.min(axis=-1), dtype=np.float64)


def _min(values: FloatArray, good: npt.NDArray[np.bool_]) -> FloatArray:
    return np.asarray(np.where(np.asarray(good)[..., None], values, 0.0).min(axis=-1),
                      dtype=np.float64)


def _scrub_change(result: Sweep, baseline_scrub_mm: npt.ArrayLike | None,
                  good: npt.NDArray[np.bool_]) -> FloatArray:
    if baseline_scrub_mm is None:
        raise InputError("responses", "baseline_scrub_mm", None,
                         "scrub_change_max_mm needs the baseline design's scrub curve")
    base = np.asarray(baseline_scrub_mm, dtype=np.float64)
    if base.shape != result.travel_mm.shape:
        raise InputError("responses", "baseline_scrub_mm", f"shape {base.shape}",
                         f"must have the shape of the travel points {result.travel_mm.shape}")
    change = np.abs(result.scrub_radius_mm - base)
    return np.asarray(np.where(np.asarray(good)[..., None], change, 0.0).max(axis=-1),
                      dtype=np.float64)


def baseline_kpi_deg(corner: Corner) -> float:
    """KPI of ``corner`` at its design position, deg."""
    return float(design_caster_kpi_deg(corner.points, corner.side)[1])


def baseline_scrub_mm(corner: Corner, travel_mm: npt.ArrayLike | None = None) -> FloatArray:
    """Scrub radius of ``corner`` at the travel points (default stroke), mm, (n_travel,).

    Raises
    ------
    InputError
        If the baseline itself cannot assemble through the whole stroke.
    """
    sw = sweep_batch(corner, None, travel_mm, derivatives=False)
    if not sw.design_ok[0]:
        raise InputError(
            f"corner {corner.name}", "points", "baseline design",
            f"{sw.failure[0]}; scrub_change_max_mm needs the baseline's scrub radius over the "
            "whole stroke (shorten the travel or leave the response out)")
    return np.asarray(sw.scrub_radius_mm[0], dtype=np.float64)


def evaluate_points(
    corner: Corner,
    points: npt.ArrayLike,
    travel_mm: npt.ArrayLike | None = None,
    *,
    derivatives: bool = False,
    names: Sequence[str] = PAPER_RESPONSES,
    tyre: TyreModel | None = None,
    static_deg: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
) -> tuple[dict[str, FloatArray], Sweep]:
    """Responses of a batch of designs derived from ``corner`` (the baseline for ``Km``).

    Parameters
    ----------
    corner : Corner
        Baseline corner: wheel data, side, the KPI that ``Km`` is measured from and the
        scrub curve that ``scrub_change_max_mm`` is measured from; its tyre and static
        load give the wear responses.
    points : array_like, shape (n_designs, 11, 3)
        Hardpoints of each design, mm.
    travel_mm : array_like, shape (n_travel,), optional
        Stroke (default +/-120 mm in 241 points).
    derivatives : bool
        Compute camber gain, bump steer and motion ratio too (slower).
    names : sequence of str
        Responses to compute (default the paper's seven; :data:`RESPONSES` for all).
    tyre : TyreModel, optional
        Brush parameters for the wear responses; default ``TyreModel.from_corner(corner)``.
    static_deg : (camber, toe), optional
        Per-design static alignment, deg (see :func:`~hardpoint.kinematics.sweep.sweep_batch`).

    Returns
    -------
    (dict of str to ndarray (n_designs,), Sweep)
        Responses (NaN for every response of a design that cannot assemble somewhere in
        the stroke) and the batch sweep (whose ``failure`` says why).
    """
    wanted = check_names(names)
    result = sweep_batch(corner, points, travel_mm, derivatives=derivatives,
                         static_deg=static_deg)
    scrub = (baseline_scrub_mm(corner, result.travel_mm)
             if "scrub_change_max_mm" in wanted else None)
    if tyre is None and any(n in WEAR_RESPONSES for n in wanted):
        from hardpoint.tyre.model import TyreModel  # tyre layer: only when wear is asked for

        tyre = TyreModel.from_corner(corner)
    return responses(result, baseline_kpi_deg(corner), baseline_scrub_mm=scrub, tyre=tyre,
                     names=wanted), result
