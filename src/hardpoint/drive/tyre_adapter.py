"""The drive's adapter to the brush tyre of :mod:`hardpoint.tyre` (its model at the static
load, the wear work per passage and per metre at an instantaneous load), used by
:mod:`hardpoint.drive.simulation`."""

from __future__ import annotations

import warnings

import numpy as np

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner


def _tyre_model(corner: Corner):  # type: ignore[no-untyped-def]
    """The brush tyre of the corner at its static load (:class:`hardpoint.tyre.model.TyreModel`)."""
    from hardpoint.tyre import model as tyre_model

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tyre_model.LargeDeflectionWarning)
        return tyre_model.TyreModel.from_corner(corner)


def _brush_wear_nmm(model, toe_deg: FloatArray, camber_deg: FloatArray,  # type: ignore[no-untyped-def]
                    load_n: FloatArray | None, mode: str) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray]:
    """Adapter to ``hardpoint.tyre.model``: wear work per passage (toe part, camber part, total)
    in N mm and the contact half-length in m, at ``load_n`` (None = the static load)."""
    from hardpoint.tyre import model as tyre_model

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tyre_model.LargeDeflectionWarning)
        w = model.wear(toe_deg, camber_deg, load_n, camber_mode=mode)
        a = model.half_length_m(load_n)
    return (np.asarray(w.toe_nmm), np.asarray(w.camber_nmm),
            np.broadcast_to(np.asarray(a), np.shape(w.total_nmm)))


def _wear_energy(model, slip: FloatArray, camber_deg: FloatArray,  # type: ignore[no-untyped-def]
                 load_n: FloatArray, mode: str) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Wear work per metre travelled E' = W / (2a) at the instantaneous load, J/m.

    ``slip`` is the side slip sigma (toe plus scrub, -). Returns (total, toe part, camber
    part), each shaped like ``load_n``; zero where the load is zero. Loads past ``k_r R``
    (the tyre bottomed) are clipped just below it for the contact length, which cannot
    exceed the wheel's diameter.

    For the "parts" and "signed" camber modes this is the brush model's closed form
    ``E' = F sigma`` (:func:`hardpoint.tyre.brush.brush_energy_n`, the wear per passage
    ``W = 2 a E'`` of :meth:`~hardpoint.tyre.model.TyreModel.wear` divided by the contact
    length) evaluated once per sample; "spin" goes through ``TyreModel.wear``.
    """
    from hardpoint.tyre import brush as tyre_brush
    from hardpoint.tyre import model as tyre_model

    fz = np.asarray(load_n, dtype=np.float64)
    sig = np.broadcast_to(slip, fz.shape)
    cam = np.broadcast_to(camber_deg, fz.shape)
    out = np.zeros((3, *fz.shape))
    on = fz > 0.0
    if not on.any():
        return out[0], out[1], out[2]
    fz_max = model.radial_stiffness_n_per_m * model.radius_m * (1.0 - 1e-6)
    load = np.minimum(fz[on], fz_max)
    s_on, c_on = sig[on], cam[on]
    if mode != "spin":
        s_on, c_on = s_on.astype(np.float64), c_on.astype(np.float64)
    if mode == "spin":
        toe = np.degrees(np.arctan(s_on))
        w_toe, w_cam, a = _brush_wear_nmm(model, toe, c_on, load, mode)
        scale = 1e-3 / (2.0 * a)  # N mm per passage -> J per metre
        e_toe, e_cam = w_toe * scale, w_cam * scale
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", tyre_model.LargeDeflectionWarning)
            kg = np.asarray(model.camber_slip_ratio_at(load))
            th = np.asarray(model.theta(load))
        mu = model.friction_coefficient
        e_toe = tyre_brush.brush_energy_n(np.abs(s_on), th, mu, load)
        if mode == "parts":
            e_cam = tyre_brush.brush_energy_n(np.tan(np.radians(kg * np.abs(c_on))), th, mu,
                                              load)
        else:  # signed: one equivalent slip angle, toe - k_gamma camber
            alpha = np.arctan(s_on) - np.radians(kg * c_on)
            e_cam = tyre_brush.brush_energy_n(np.tan(alpha), th, mu, load) - e_toe
    out[1][on] = e_toe
    out[2][on] = e_cam
    out[0][on] = out[1][on] + out[2][on]
    return out[0], out[1], out[2]
