"""The fused response kernel: every design response in one pass, without storing poses.

One numba kernel, parallel over designs, solves each design's sweep with the same march as
:func:`hardpoint.kinematics.solver.solve` (so the poses, statuses and failures are the
same) into a small per-design scratch, and accumulates exactly the responses of
:mod:`hardpoint.kinematics.responses`: the paper's seven, the stroke-wide guards and the
comprehensive wear work (the brush model's closed form at each travel point, camber mode
``"parts"``, trapezoid stroke mean). Nothing of size n_designs x n_travel is allocated, so
a population or a DOE costs only its responses.

The brush closed form here is the scalar form of
:func:`hardpoint.tyre.model.brush_energy_n` (the tests hold the two together); the tyre's
constants come from a :class:`hardpoint.tyre.model.TyreModel` given by the caller.

Use :class:`FusedResponses` (prepared once for a baseline corner and a stroke, then called
on batches of hardpoints) or :func:`evaluate_fused`. The path through
:class:`~hardpoint.kinematics.sweep.Sweep` stays for sweeps, reports and plots; both give
the same responses to rounding.

The numba cache of this module is retired on import when :mod:`hardpoint.kinematics.solver`
(whose pose functions it compiles in) changes: :mod:`hardpoint.kernel_cache`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numba as nb
import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.kernel_cache import forget_stale
from hardpoint.kinematics.responses import check_names, design_caster_kpi_deg
from hardpoint.kinematics.solver import (
    _N_OUT,
    _UO,
    _WC,
    FAIL_UNREACHED,
    OK,
    _march,
    check_inputs,
    failure_text,
)
from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
from hardpoint.names import POINT_INDEX, RESPONSES, WEAR_RESPONSES
from hardpoint.travel import travel_grid
from hardpoint.values import by_value

# the fused kernel compiles in the solver's pose functions and status codes: a change to
# either file retires its cache
forget_stale(__file__, *(os.path.join(os.path.dirname(__file__), name)
                         for name in ("solver.py", "poses.py")))

if TYPE_CHECKING:
    from hardpoint.tyre.model import TyreModel


N_RESPONSES = len(RESPONSES)
_R = {name: i for i, name in enumerate(RESPONSES)}
_CS, _CX, _TS, _TX, _SMR, _CTM, _KM = (_R[n] for n in ("Cs", "Cx", "Ts", "Tx", "Sm", "Ctm", "Km"))
_CRNG, _KRNG, _TRMIN, _SCRUB, _RECESS = (_R[n] for n in (
    "caster_range_deg", "kpi_range_deg", "trail_min_mm", "scrub_change_max_mm",
    "recession_range_mm"))
_W, _WCAM, _WTOE = (_R[n] for n in ("W", "W_camber", "W_toe"))
_LF, _LR, _LO = POINT_INDEX["lca_front"], POINT_INDEX["lca_rear"], POINT_INDEX["lca_outer"]
_UF, _UR = POINT_INDEX["uca_front"], POINT_INDEX["uca_rear"]
_TI, _TO, _SM = POINT_INDEX["tierod_inner"], POINT_INDEX["tierod_outer"], \
    POINT_INDEX["lwr_strut_mount"]

# (moving, other) point pairs of fixed distance, as in Poses.link_residual_mm; an index
# >= 100 is a moving point (100 + its pose column / 3), else a body point of the design
_MOVING_COLUMN = {_LO: 0, _UO: 3, _TO: 6, _WC: 9, _SM: 15}
_PAIRS = np.array([
    (_LO, _LF), (_LO, _LR), (_SM, _LF), (_SM, _LR), (_SM, _LO), (_UO, _UF), (_UO, _UR),
    (_UO, _LO), (_TO, _TI), (_TO, _LO), (_TO, _UO), (_WC, _LO), (_WC, _UO), (_WC, _TO),
], dtype=np.int64)
_PAIR_COLUMN = np.array([[_MOVING_COLUMN.get(a, -1), _MOVING_COLUMN.get(b, -1)]
                         for a, b in _PAIRS], dtype=np.int64)


# ------------------------------------------------------------------ brush closed form (scalar)
@nb.njit(inline="always")
def _brush_wear_nmm(sigma_abs, theta, mufz, half_length_m):  # type: ignore[no-untyped-def]
    """Wear work per contact passage ``W = 2a E'`` of pure slip ``|sigma|``, N·mm.

    ``E' = (3 mu Fz / theta) lambda^2 (1 - lambda + lambda^2/3)`` for ``lambda = theta |sigma|
    < 1``, else ``mu Fz |sigma|`` (full sliding): :func:`hardpoint.tyre.model.brush_energy_n`.
    """
    lam = theta * sigma_abs
    if lam < 1.0:
        energy = 3.0 * mufz / theta * (lam * lam) * (1.0 - lam + (lam * lam) / 3.0)
    else:
        energy = mufz * sigma_abs
    return 2.0 * half_length_m * energy * 1e3


@nb.njit(cache=True, error_model="numpy")
def brush_wear_nmm(sigma_abs, theta, mufz, half_length_m):  # type: ignore[no-untyped-def]
    """Compiled :func:`_brush_wear_nmm` for one value (tests compare it with the tyre model)."""
    return _brush_wear_nmm(sigma_abs, theta, mufz, half_length_m)


# --------------------------------------------------------------------------------- the kernel
@nb.njit(cache=True, error_model="numpy")
def _one_design(points, camber_rad, toe_rad, side, target_z, rack, start, travel, radius_mm,  # type: ignore[no-untyped-def]
                base_scrub, kpi_base, tyre, with_wear, with_residual, resp, curve):
    """Responses of one design into ``resp``; returns (code, failing sample, evaluations,
    link residual, travel residual, largest slip angle of the wear, rad: infinite for a toe
    of 90 deg or more)."""
    n = target_z.shape[0]
    scratch = np.empty((n, _N_OUT))
    status = np.empty(n, dtype=np.int8)
    evals = _march(points, camber_rad, toe_rad, side, target_z, rack, start, 1, scratch,
                   status)
    # the failure Poses.failure names: the failing sample nearest the design position
    code = OK
    where = -1
    for i in range(n):
        c = status[i]
        if c != OK and c != FAIL_UNREACHED:
            if where < 0 or abs(travel[i]) < abs(travel[where]):
                where = i
                code = c
    if where >= 0:
        for k in range(resp.shape[0]):
            resp[k] = np.nan
        return code, where, evals, np.nan, np.nan, 0.0
    a_m, theta, mufz, k_gamma = tyre[0], tyre[1], tyre[2], tyre[3]
    wc0y = points[_WC, 1]
    # caster and KPI are monotone in kx / kz and side ky / kz while the steering axis points
    # up (kz > 0): their ranges need two arctangents per design, not two per pose
    c_min, c_max, k_min, k_max = np.inf, -np.inf, np.inf, -np.inf
    axis_up = True
    trail_min, scrub_max = np.inf, 0.0
    wcx_min, wcx_max = np.inf, -np.inf
    scrub_nan = False
    w_sum, wc_sum, wt_sum = 0.0, 0.0, 0.0
    w_prev, wc_prev, wt_prev = 0.0, 0.0, 0.0
    alpha_max = 0.0
    link_res, travel_res = 0.0, 0.0
    for i in range(n):
        row = scratch[i]
        lx, ly, lz = row[0], row[1], row[2]
        kx, ky, kz = row[3] - lx, row[4] - ly, row[5] - lz
        sx, sy, sz = row[12], row[13], row[14]
        if kz > 0.0:
            rc, rk = kx / kz, side * ky / kz
            c_min, c_max = min(c_min, rc), max(c_max, rc)
            k_min, k_max = min(k_min, rk), max(k_max, rk)
        else:
            axis_up = False
        # contact point: the lowest point of the loaded circle in the wheel plane
        dx, dy, dz = sz * sx, sz * sy, sz * sz - 1.0
        dn = math.sqrt(dx * dx + dy * dy + dz * dz)
        cx = row[9] + radius_mm * (dx / dn)
        cy = row[10] + radius_mm * (dy / dn)
        cz = row[11] + radius_mm * (dz / dn)
        # steering axis at the ground, wheel heading and outboard directions
        t = (cz - lz) / kz
        ox, oy = sx, sy
        on = math.sqrt(ox * ox + oy * oy)
        ox, oy = ox / on, oy / on
        fx, fy = side * oy, side * -ox
        offx, offy, offz = cx - (lx + t * kx), cy - (ly + t * ky), cz - (lz + t * kz)
        scrub = offx * ox + offy * oy + offz * 0.0
        trail = -(offx * fx + offy * fy + offz * 0.0)
        trail_min = min(trail_min, trail)
        wcx_min, wcx_max = min(wcx_min, row[9]), max(wcx_max, row[9])
        if curve.shape[0] > 0:
            curve[i] = scrub
        if base_scrub.shape[0] > 0:
            b = base_scrub[i]
            if math.isnan(b):
                scrub_nan = True
            else:
                scrub_max = max(scrub_max, abs(scrub - b))
        if i == 0 or i == n - 1:
            camber = math.degrees(-math.asin(min(max(sz, -1.0), 1.0)))
            toe = math.degrees(math.atan2(-sx, -side * sy))
            if i == 0:
                resp[_CX] = camber
                resp[_TX] = toe
            if i == n - 1:
                resp[_CS] = camber
                resp[_TS] = toe
                resp[_SMR] = abs(-side * (row[10] - wc0y))
        if with_wear:
            camber = math.degrees(-math.asin(min(max(sz, -1.0), 1.0)))
            # tan|toe| straight from the spin axis (toe = atan2(-sx, -side sy), |toe| < 90)
            w_toe = _brush_wear_nmm(abs(sx / (side * sy)), theta, mufz, a_m)
            if side * sy >= 0.0:  # toe of 90 deg or more: the tyre model rejects it
                alpha_max = math.inf
            alpha = math.radians(k_gamma * abs(camber))
            alpha_max = max(alpha_max, alpha)
            w_cam = _brush_wear_nmm(math.tan(alpha), theta, mufz, a_m)
            w_tot = w_toe + w_cam
            if i > 0:
                h = travel[i] - travel[i - 1]
                w_sum += h * (w_tot + w_prev) / 2.0
                wc_sum += h * (w_cam + wc_prev) / 2.0
                wt_sum += h * (w_toe + wt_prev) / 2.0
            w_prev, wc_prev, wt_prev = w_tot, w_cam, w_toe
        if with_residual:
            travel_res = max(travel_res, abs(row[11] - points[_WC, 2] - travel[i]))
            for p in range(_PAIRS.shape[0]):
                pa, pb = _PAIRS[p, 0], _PAIRS[p, 1]
                ca, cb = _PAIR_COLUMN[p, 0], _PAIR_COLUMN[p, 1]
                ex = points[pa, 0] - points[pb, 0]
                ey = points[pa, 1] - points[pb, 1]
                ez = points[pa, 2] - points[pb, 2]
                design = math.sqrt(ex * ex + ey * ey + ez * ez)
                ax, ay, az = row[ca], row[ca + 1], row[ca + 2]
                if cb >= 0:
                    bx, by, bz = row[cb], row[cb + 1], row[cb + 2]
                else:
                    bx, by, bz = points[pb, 0], points[pb, 1] + (rack[i] if pb == _TI else 0.0), \
                        points[pb, 2]
                now = math.sqrt((ax - bx) ** 2 + (ay - by) ** 2 + (az - bz) ** 2)
                link_res = max(link_res, abs(now - design))
            link_res = max(link_res, abs(math.sqrt(sx * sx + sy * sy + sz * sz) - 1.0))
    span = travel[n - 1] - travel[0]
    lo_d = (points[_LO, 0], points[_LO, 1], points[_LO, 2])
    kd = (points[_UO, 0] - lo_d[0], points[_UO, 1] - lo_d[1], points[_UO, 2] - lo_d[2])
    resp[_CTM] = math.degrees(math.atan2(kd[0], kd[2]))
    resp[_KM] = math.degrees(math.atan2(side * kd[1], kd[2])) - kpi_base
    if axis_up:
        resp[_CRNG] = math.degrees(math.atan(c_max)) - math.degrees(math.atan(c_min))
        resp[_KRNG] = math.degrees(math.atan(k_max)) - math.degrees(math.atan(k_min))
    else:  # the steering axis tips over somewhere: every pose's own arctangent
        c_lo, c_hi, k_lo, k_hi = np.inf, -np.inf, np.inf, -np.inf
        for i in range(n):
            row = scratch[i]
            kx, ky, kz = row[3] - row[0], row[4] - row[1], row[5] - row[2]
            caster = math.degrees(math.atan2(kx, kz))
            kpi = math.degrees(math.atan2(side * ky, kz))
            c_lo, c_hi = min(c_lo, caster), max(c_hi, caster)
            k_lo, k_hi = min(k_lo, kpi), max(k_hi, kpi)
        resp[_CRNG] = c_hi - c_lo
        resp[_KRNG] = k_hi - k_lo
    resp[_TRMIN] = trail_min
    resp[_RECESS] = wcx_max - wcx_min
    resp[_SCRUB] = np.nan if (scrub_nan or base_scrub.shape[0] == 0) else scrub_max
    if with_wear and alpha_max < math.pi / 2.0:
        resp[_W] = w_sum / span
        resp[_WCAM] = wc_sum / span
        resp[_WTOE] = wt_sum / span
    else:  # not asked for, or outside the brush model (a slip angle of 90 deg or more)
        resp[_W] = resp[_WCAM] = resp[_WTOE] = np.nan
    return OK, -1, evals, link_res, travel_res, alpha_max


@nb.njit(cache=True, parallel=True, error_model="numpy")
def _responses_batch(points, camber_rad, toe_rad, side, target_z, rack, start, travel,  # type: ignore[no-untyped-def]
                     radius_mm, base_scrub, kpi_base, tyre, with_wear, with_residual, resp,
                     code, where, evals, link_res, travel_res, alpha_max, curves):
    """Every design (prange): responses (n, N_RESPONSES) and per-design diagnostics."""
    for d in nb.prange(points.shape[0]):
        c, w, e, lr, tr, am = _one_design(
            points[d], camber_rad[d], toe_rad[d], side, target_z, rack, start, travel,
            radius_mm, base_scrub, kpi_base, tyre, with_wear, with_residual, resp[d],
            curves[d])
        code[d] = c
        where[d] = w
        evals[d] = e
        link_res[d] = lr
        travel_res[d] = tr
        alpha_max[d] = am


# ------------------------------------------------------------------------------ public API
@by_value
@dataclass(frozen=True)
class ResponseBatch:
    """Responses of a batch of designs from the fused kernel.

    Attributes
    ----------
    responses : dict of str to ndarray, each (n_designs,)
        The requested responses (units in :data:`hardpoint.names.RESPONSE_UNITS`); NaN for
        every response of a design that fails anywhere in the stroke.
    status : ndarray of int8, shape (n_designs,)
        0 for a design that assembles at every travel point, else the code of
        :data:`hardpoint.kinematics.solver.FAILURE_REASONS` at its failing sample.
    failure_index : ndarray of int64, shape (n_designs,)
        The failing travel sample nearest the design position (-1 if none).
    travel_mm, rack_mm : ndarray, shape (n_travel,)
    pose_evaluations : ndarray of int64, shape (n_designs,)
        Pose evaluations of the solver per design.
    residual_mm, travel_residual_mm : ndarray, shape (n_designs,), or None
        Largest rigid-link and travel residuals (with ``residuals=True``).
    """

    responses: dict[str, FloatArray]
    status: npt.NDArray[np.int8]
    failure_index: npt.NDArray[np.int64]
    travel_mm: FloatArray
    rack_mm: FloatArray
    pose_evaluations: npt.NDArray[np.int64]
    residual_mm: FloatArray | None = field(default=None, repr=False)
    travel_residual_mm: FloatArray | None = field(default=None, repr=False)

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """True for a design that assembles at every travel point, shape (n_designs,)."""
        return np.asarray(self.status == OK, dtype=np.bool_)

    def failure(self, design: int) -> str | None:
        """Where and why ``design`` fails (the text of ``Sweep.failure``), or None."""
        i = int(self.failure_index[design])
        if i < 0:
            return None
        return failure_text(float(self.travel_mm[i]), float(self.rack_mm[i]),
                            int(self.status[design]))

    def failures(self) -> tuple[str | None, ...]:
        """:meth:`failure` of every design."""
        return tuple(self.failure(d) for d in range(self.status.shape[0]))


def _tyre_constants(tyre: TyreModel | None) -> FloatArray:
    """(a m, theta, mu Fz N, k_gamma) at the tyre's nominal load, as the tyre model has them."""
    if tyre is None:
        return np.zeros(4)
    return np.array([tyre.nominal_half_length_m, float(tyre.theta()),
                     float(np.asarray(tyre.friction_coefficient)
                           * np.asarray(tyre.nominal_load_n)),
                     float(tyre.camber_slip_ratio_at())])


def _run(corner: Corner, points: npt.ArrayLike, travel: FloatArray, rack_mm: float,
         tyre_c: FloatArray, with_wear: bool, base_scrub: FloatArray, kpi_base: float,
         residuals: bool, curves: bool = False,
         static_deg: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
         ) -> tuple[ResponseBatch, FloatArray, FloatArray]:
    wheel = corner.wheel
    camber, toe = ((wheel.static_camber_deg, wheel.static_toe_deg) if static_deg is None
                   else static_deg)
    inp = check_inputs(points, travel, static_camber_deg=camber, static_toe_deg=toe,
                       rack_mm=rack_mm, side=corner.side)
    n, n_t = inp.points.shape[0], inp.travel_mm.size
    resp = np.empty((n, N_RESPONSES))
    code = np.empty(n, dtype=np.int8)
    where = np.empty(n, dtype=np.int64)
    evals = np.empty(n, dtype=np.int64)
    link_res = np.empty(n)
    travel_res = np.empty(n)
    alpha_max = np.empty(n)
    curve_out = np.empty((n, n_t) if curves else (n, 0))  # (n, 0): no curves
    _responses_batch(inp.points, inp.camber_rad, inp.toe_rad, inp.side_sign, inp.travel_mm,
                     inp.rack_mm, inp.start, inp.travel_mm, float(wheel.loaded_radius_mm),
                     base_scrub, float(kpi_base), tyre_c, with_wear, residuals, resp, code,
                     where, evals, link_res, travel_res, alpha_max, curve_out)
    batch = ResponseBatch(
        responses={name: resp[:, i] for i, name in enumerate(RESPONSES)}, status=code,
        failure_index=where, travel_mm=inp.travel_mm, rack_mm=inp.rack_mm,
        pose_evaluations=evals, residual_mm=link_res if residuals else None,
        travel_residual_mm=travel_res if residuals else None)
    return batch, curve_out, alpha_max


class FusedResponses:
    """The fused kernel prepared for one baseline corner and stroke; call it on hardpoints.

    Parameters
    ----------
    corner : Corner
        Baseline: wheel data and side of every design, the KPI that ``Km`` and the scrub
        curve that ``scrub_change_max_mm`` are measured from, and (by default) the tyre.
    travel_mm : array_like, shape (n_travel,), optional
        Strictly increasing travel, mm (default +/-120 mm in 241 points).
    tyre : TyreModel, optional
        Brush parameters for the wear responses; default ``TyreModel.from_corner(corner)``
        when a wear response is asked for.
    names : sequence of str
        Responses to return (default every one of :data:`hardpoint.names.RESPONSES`).
    rack_mm : float
        Rack travel held through the sweep, mm.

    Raises
    ------
    InputError
        For bad travel, unknown names, tyre data the model rejects, or (when
        ``scrub_change_max_mm`` is asked for) a baseline that cannot assemble through the
        whole stroke.
    """

    def __init__(self, corner: Corner, travel_mm: npt.ArrayLike | None = None, *,
                 tyre: TyreModel | None = None, names: Sequence[str] = RESPONSES,
                 rack_mm: float = 0.0) -> None:
        self.corner = corner
        self.names = check_names(names)
        travel = travel_grid(travel_mm, DEFAULT_TRAVEL_MM, source="responses")
        if not math.isfinite(rack_mm):
            raise InputError("responses", "rack_mm", rack_mm, "must be finite")
        self.travel_mm = travel
        self.rack_mm = float(rack_mm)
        self.with_wear = any(n in WEAR_RESPONSES for n in self.names)
        if tyre is None and self.with_wear:
            from hardpoint.tyre.model import TyreModel  # tyre layer: only when wear is asked

            tyre = TyreModel.from_corner(corner)
        self.tyre = tyre
        self._tyre_c = _tyre_constants(tyre)
        self.kpi_base = float(design_caster_kpi_deg(corner.points, corner.side)[1])
        self.baseline_scrub_mm = np.empty(0)
        if "scrub_change_max_mm" in self.names:
            base, curve, _ = _run(corner, corner.points[None], travel, self.rack_mm,
                                  self._tyre_c, False, np.empty(0), self.kpi_base, False,
                                  curves=True)
            if not base.ok[0]:
                raise InputError(
                    f"corner {corner.name}", "points", "baseline design",
                    f"{base.failure(0)}; scrub_change_max_mm needs the baseline's scrub "
                    "radius over the whole stroke (shorten the travel or leave the response "
                    "out)")
            self.baseline_scrub_mm = curve[0]

    def __call__(self, points: npt.ArrayLike, *, residuals: bool = False,
                 static_deg: tuple[npt.ArrayLike, npt.ArrayLike] | None = None
                 ) -> ResponseBatch:
        """Responses of hardpoints (n_designs, 11, 3) or (11, 3), mm.

        ``residuals=True`` also returns each design's largest rigid-link and travel
        residuals (a few percent slower). ``static_deg`` = (camber, toe), each a float or
        (n_designs,) deg, replaces the corner's static alignment that fixes each design's
        spin axis in its knuckle (e.g. a built corner that was not aligned).
        """
        batch, _, _ = _run(self.corner, points, self.travel_mm, self.rack_mm, self._tyre_c,
                           self.with_wear, self.baseline_scrub_mm, self.kpi_base, residuals,
                           static_deg=static_deg)
        if len(self.names) == len(RESPONSES):
            return batch
        return ResponseBatch(
            responses={k: batch.responses[k] for k in self.names}, status=batch.status,
            failure_index=batch.failure_index, travel_mm=batch.travel_mm,
            rack_mm=batch.rack_mm, pose_evaluations=batch.pose_evaluations,
            residual_mm=batch.residual_mm, travel_residual_mm=batch.travel_residual_mm)


def evaluate_fused(corner: Corner, points: npt.ArrayLike,
                   travel_mm: npt.ArrayLike | None = None, *,
                   names: Sequence[str] = RESPONSES, tyre: TyreModel | None = None,
                   residuals: bool = False) -> ResponseBatch:
    """One call of :class:`FusedResponses` (for repeated batches, build it once)."""
    return FusedResponses(corner, travel_mm, tyre=tyre, names=names)(points, residuals=residuals)


__all__ = ["N_RESPONSES", "FusedResponses", "ResponseBatch", "brush_wear_nmm",
           "evaluate_fused"]
