"""Load-weighted wear work ``W_load``: the brush model evaluated at the tyre load the spring
gives at each travel point, instead of the static corner load at every point (``W``).

Tyre load along the stroke (quasi-static: the body at its static height, the wheel held at
travel x by the ground; damper and unsprung inertia forces left out)::

    F_z(x) = MR(x) k max(0, L_free - L(x)) + m_u g

with the motion ratio ``MR = -dL/dx`` and the spring length ``L`` of the sweep (``sweep.csv``),
the spring rate ``k`` and free length ``L_free`` of the corner (the free length assumed, per
design, to make the design position static when the file gives none, as in
:mod:`hardpoint.analyses.rates`), and the unsprung weight ``m_u g``. At the design position
``F_z(0) = (m_s + m_u) g``, the static corner load of ``W``. Where the spring is unseated
(beyond its free length) the tyre carries only the unsprung weight. Where the load would
deflect the wheel past its bottoming deflection
(:func:`hardpoint.tyre.radial.bottoming_deflection_mm`) the inner frame takes the excess:
the brush patch is evaluated at the bottoming load ``k_r delta_max`` and the points are
counted.

``W_load`` is the trapezoid stroke mean of the brush-model wear work at ``F_z(x)`` (camber
mode ``"parts"``, as ``W``), N·mm per contact passage.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hardpoint.analyses.rates import static_preload_n
from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.corner import Corner
from hardpoint.kinematics.sweep import Sweep, sweep_batch
from hardpoint.tyre.model import LargeDeflectionWarning, TyreModel
from hardpoint.tyre.radial import bottoming_deflection_mm
from hardpoint.tyre.wear import SweepWear, wear_of_curves
from hardpoint.values import by_value


@by_value
@dataclass(frozen=True)
class TyreLoad:
    """Tyre load along the stroke of a batch of designs (arrays (n_designs, n_travel)).

    Attributes
    ----------
    travel_mm : ndarray, shape (n_travel,)
    load_n : ndarray
        Quasi-static tyre load F_z, N (clipped at ``bottoming_load_n``); NaN for a design
        that does not assemble.
    unseated, bottomed : ndarray of bool
        Points where the spring is beyond its free length, or the wheel at its bottoming
        deflection.
    spring_rate_n_per_mm : float
    free_length_mm : ndarray, shape (n_designs,)
    bottoming_load_n : float
    static_load_n : float
        ``(m_s + m_u) g``, the load of ``W`` at every point, N.
    """

    travel_mm: FloatArray
    load_n: FloatArray
    unseated: BoolArray
    bottomed: BoolArray
    spring_rate_n_per_mm: float
    free_length_mm: FloatArray
    bottoming_load_n: float
    static_load_n: float


def tyre_load(corner: Corner, curves: Sweep) -> TyreLoad:
    """The tyre load of every design of a batch sweep (see the module docstring)."""
    v = corner.vehicle
    k = v.spring_stiffness_n_per_mm
    travel = curves.travel_mm
    length = np.atleast_2d(curves.spring_length_mm)
    mr = np.atleast_2d(curves.motion_ratio)
    if v.spring_free_length_mm is not None:
        free = np.full(length.shape[0], float(v.spring_free_length_mm))
    else:
        mr0 = np.array([np.interp(0.0, travel, row) for row in mr])
        l0 = np.array([np.interp(0.0, travel, row) for row in length])
        # as rates.spring_model: a spring whose motion ratio at the design position is not
        # positive cannot carry the corner, and such a design has no tyre load (NaN)
        free = np.where(mr0 > 0.0, l0 + static_preload_n(v, mr0) / k, np.nan)
    compression = free[:, None] - length
    unseated = compression < 0.0
    load = mr * k * np.maximum(compression, 0.0) + v.unsprung_mass_kg * v.gravity_m_s2
    delta_max_mm, _ = bottoming_deflection_mm(corner)
    bottoming = corner.tyre.radial_stiffness_n_per_m * delta_max_mm * 1e-3
    bottomed = load > bottoming
    return TyreLoad(travel, np.minimum(load, bottoming), unseated, bottomed, float(k), free,
                    float(bottoming), float(v.corner_load_n))


@by_value
@dataclass(frozen=True)
class LoadedWear:
    """``W_load`` of a batch and how it was reached.

    Attributes
    ----------
    w_load_nmm : ndarray, shape (n_designs,)
        Stroke mean of the wear work at the tyre load, N·mm; NaN for a design that does not
        assemble or whose load leaves the brush model.
    load : TyreLoad
    wear : SweepWear or None
        The wear of the designs that assemble (rows in the order of ``ok``), None if none do.
    ok : ndarray of bool, shape (n_designs,)
    notes : tuple of str
    """

    w_load_nmm: FloatArray
    load: TyreLoad
    wear: SweepWear | None
    ok: BoolArray
    notes: tuple[str, ...]


def loaded_wear(corner: Corner, curves: Sweep, tyre: TyreModel | None = None) -> LoadedWear:
    """``W_load`` of every design of a batch sweep (``curves`` with derivatives)."""
    tyre = TyreModel.from_corner(corner) if tyre is None else tyre
    load = tyre_load(corner, curves)
    camber = np.atleast_2d(curves.camber_deg)
    toe = np.atleast_2d(curves.toe_deg)
    ok = (np.all(np.isfinite(camber), axis=1) & np.all(np.isfinite(toe), axis=1)
          & np.all(np.isfinite(load.load_n), axis=1))
    out = np.full(camber.shape[0], np.nan)
    notes: list[str] = []
    wear = None
    if ok.any():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", LargeDeflectionWarning)
            wear = wear_of_curves(load.travel_mm, camber[ok], toe[ok], tyre,
                                  load_n=load.load_n[ok], name=corner.name)
        if caught:
            notes.append("above 0.2 R of radial deflection the chord contact length is crude")
        out[ok] = np.atleast_1d(wear.summary.comprehensive_nmm)
    if load.unseated[ok].any():
        notes.append("where the spring is unseated the tyre carries only the unsprung weight "
                     f"{corner.vehicle.unsprung_mass_kg * corner.vehicle.gravity_m_s2:.1f} N")
    if load.bottomed[ok].any():
        notes.append(f"where the wheel would deflect past its bottoming the inner frame takes "
                     f"the load above {load.bottoming_load_n:.0f} N")
    return LoadedWear(out, load, wear, ok, tuple(notes))


def w_load_of_points(corner: Corner, points: npt.ArrayLike,
                     travel_mm: npt.ArrayLike | None = None) -> LoadedWear:
    """``W_load`` of hardpoints (n_designs, 11, 3) mm of ``corner`` (its spring, masses,
    wheel and tyre) through the stroke (default +/-120 mm, 241 points)."""
    return loaded_wear(corner, sweep_batch(corner, points, travel_mm, derivatives=True))


__all__ = ["LoadedWear", "TyreLoad", "loaded_wear", "tyre_load", "w_load_of_points"]
