"""Brush tyre model: slip -> side force -> frictional wear work (``docs/method.md``).

The closed forms are in :mod:`hardpoint.tyre.brush`, the numerical march in
:mod:`hardpoint.tyre.march`; this module holds the model of one tyre,
:class:`TyreModel`, and the routes from the corner's tyre data to its parameters.

Standard single-row brush theory (Pacejka, *Tyre and Vehicle Dynamics*, ch. 3): a rigid
carcass carries elastic bristles of stiffness ``c_py`` (N/m^2, per unit length per unit
deflection) over a contact patch of length ``2a`` with the parabolic pressure

    q_z(u) = 3 Fz / (4 a^3) * u (2a - u),      u in [0, 2a] from the leading edge.

A bristle tip sticks to the ground until its shear reaches the friction limit
``mu q_z``; from the slide-start point ``u_c`` on it slides, and the work done against
friction is the wear work.

Units
-----
SI inside (N, m, rad); angles come in as degrees at the public boundary (``toe_deg``,
``camber_deg``). The wear work per metre travelled, ``E'`` (J/m = N), is reported as
``energy_n``; the wear work per contact passage ``W = 2a E'`` is reported in N·mm
(``wear_nmm``).

Signs
-----
Everything is written in a *lateral frame pointing inboard*, the same for a left and a
right corner:

* toe is a slip angle, ``sigma = tan(toe)``. Toe-in (toe > 0) turns the front of the wheel
  towards the centreline; rolling straight ahead, the ground then pushes the tyre
  **inboard**: positive ``sigma`` gives a positive (inboard) side force ``Fy``;
* positive camber (top of the wheel outboard) gives camber thrust towards the lean, i.e.
  **outboard**, so it acts *against* toe-in. In the equivalent-slip route this is the
  slip angle ``-k_gamma * camber``; in the spin route the tread-base path curvature in the
  inboard frame is ``-phi`` with ``phi = sin(camber) / R``.

Camber modes (:data:`CAMBER_MODES`)
-----------------------------------
``"parts"`` (default)
    ``W = W(tan|toe|) + W(tan(k_gamma |camber|))``: a toe part and a camber part, each
    rising monotonically with its angle.
``"signed"``
    ``W = W(tan(alpha_eq))`` with ``alpha_eq = toe - k_gamma * camber`` (toe-in inboard,
    positive camber outboard, so they partly cancel).
``"spin"``
    exact brush with camber spin: adhesion deflection ``v(u) = u [sigma + (phi_b/2)(2a - u)]``
    with ``phi_b = -sin(camber)/R``; pure camber gives no sliding and no wear.

Assumptions: steady straight running on firm ground, single-row brush on a rigid carcass,
parabolic pressure, isotropic tread (``c_px = c_py``), small quasi-static angles, wear work
independent of speed. The tread stiffness is computed once, at the nominal (static) load;
the contact half-length follows the load.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.defaults import CAMBER_MODES, CamberMode
from hardpoint.errors import InputError
from hardpoint.tyre.brush import (
    ARGUMENT,
    MARCH_STEPS,
    BrushState,
    _angle_deg,
    _check_mode,
    _finite,
    _index_key,
    _out,
    _positive,
    brush_energy_n,
    brush_force_n,
    chord_half_length_m,
    slide_start_m,
)
from hardpoint.tyre.march import march, spin_brush
from hardpoint.values import by_value

if TYPE_CHECKING:
    from hardpoint.corner import Corner

ArrayLike = npt.ArrayLike

DEFLECTION_WARNING_RATIO = 0.2
"""Above this radial deflection / radius the chord contact length is crude (a warning)."""


class LargeDeflectionWarning(UserWarning):
    """The radial deflection exceeds 0.2 R: the chord contact half-length is crude."""


# --------------------------------------------------------------------------- stiffness routes


@dataclass(frozen=True)
class StiffnessRoute:
    """One way from the corner's tyre data to the tread stiffness c_py.

    Attributes
    ----------
    name : str
        The route, :attr:`TyreModel.stiffness_route`.
    given : str or None
        The parameter of :meth:`TyreModel.from_parameters` it takes (None: the default
        route, used when no stiffness is given).
    tread_stiffness : callable
        ``(value, a, k_r) -> c_py``: the given value, the contact half-length (m) and the
        radial stiffness (N/m) to the tread stiffness, N/m^2.
    sentence : str
        The assumption it writes down, formatted with ``value`` and ``c``.
    """

    name: str
    given: str | None
    tread_stiffness: Callable[[float | None, float, float], float]
    sentence: str


def _given(value: float | None, a: float, kr: float) -> float:
    assert value is not None
    return value


def _from_cornering(value: float | None, a: float, kr: float) -> float:
    assert value is not None
    return value / (2.0 * a**2)


def _from_lateral(value: float | None, a: float, kr: float) -> float:
    assert value is not None
    return value / (2.0 * a)


def _isotropic(value: float | None, a: float, kr: float) -> float:
    return kr / (2.0 * a)


STIFFNESS_ROUTES: tuple[StiffnessRoute, ...] = (
    StiffnessRoute("tread stiffness", "tread_stiffness_n_per_m2", _given,
                   "tread stiffness c_py = {c:.6g} N/m^2 (given)"),
    StiffnessRoute("cornering stiffness", "cornering_stiffness_n_per_rad", _from_cornering,
                   "tread stiffness c_py = C_Falpha/(2a^2) (C_Falpha = {value:.6g} N/rad "
                   "given) = {c:.6g} N/m^2"),
    StiffnessRoute("lateral stiffness", "lateral_stiffness_n_per_m", _from_lateral,
                   "tread stiffness c_py = k_y/(2a) (k_y = {value:.6g} N/m given) = "
                   "{c:.6g} N/m^2"),
    StiffnessRoute("isotropic mesh", None, _isotropic,
                   "tread stiffness c_py = k_r/(2a) (isotropic mesh, k_y = k_r) = "
                   "{c:.6g} N/m^2"),
)
"""The tread-stiffness routes, in order of precedence; the last is the default."""


# --------------------------------------------------------------------------- the model


@by_value
@dataclass(frozen=True)
class SlipResult:
    """Pure-slip brush response from :meth:`TyreModel.lateral` / :meth:`~TyreModel.longitudinal`.

    Attributes
    ----------
    sigma : ndarray or float
        Theoretical slip used (``tan(alpha)`` or ``-kappa/(1+kappa)``), -.
    slide_start_m : ndarray or float
        Slide-start point u_c, m.
    force_n : ndarray or float
        Fy (positive inboard) or Fx, N.
    energy_n : ndarray or float
        Wear work per metre travelled (rolled) E' = F sigma, J/m (= N).
    wear_nmm : ndarray or float
        Wear work per contact passage W = 2a E', N·mm.
    half_length_m, theta : ndarray or float
        Contact half-length a (m) and brush parameter theta (-) at the load used.
    """

    sigma: FloatArray | float
    slide_start_m: FloatArray | float
    force_n: FloatArray | float
    energy_n: FloatArray | float
    wear_nmm: FloatArray | float
    half_length_m: FloatArray | float
    theta: FloatArray | float


@by_value
@dataclass(frozen=True)
class WearWork:
    """Wear work per contact passage from toe and camber, N·mm (:meth:`TyreModel.wear`).

    Attributes
    ----------
    toe_nmm : ndarray or float
        Toe part: the wear with the camber set to zero, ``W(toe, 0)``.
    camber_nmm : ndarray or float
        Camber part: ``total - toe part``. In ``"parts"`` mode this is ``W(k_gamma camber)``
        (>= 0); in ``"signed"`` and ``"spin"`` mode it is the change camber makes and is
        negative where camber cancels toe.
    total_nmm : ndarray or float
        Wear work per contact passage W, N·mm.
    mode : str
        Camber mode used, one of :data:`CAMBER_MODES`.
    energy_n : ndarray or float
        Total wear work per metre travelled ``E' = W / (2a)``, J/m (= N).
    half_length_m : ndarray or float
        Contact half-length a at the load used, m.
    """

    toe_nmm: FloatArray | float
    camber_nmm: FloatArray | float
    total_nmm: FloatArray | float
    mode: str
    energy_n: FloatArray | float = 0.0
    half_length_m: FloatArray | float = 0.0


@dataclass(frozen=True)
class TyreModel:
    """Brush-model parameters of one tyre, resolved from the corner data and the defaults
    of ``docs/method.md``.

    Build it with :meth:`from_corner` or :meth:`from_parameters`, which choose the tread
    stiffness route and write down every assumption in :attr:`assumptions`.

    Attributes
    ----------
    radius_m : float
        Unloaded wheel radius R, m.
    radial_stiffness_n_per_m : float
        Radial stiffness k_r, N/m.
    friction_coefficient : float
        mu, -.
    nominal_load_n : float
        Static wheel load at which c_py was computed, N (default for every method).
    nominal_half_length_m : float
        Contact half-length a at the nominal load, m.
    tread_stiffness_n_per_m2 : float
        c_py = c_px, N/m^2, fixed for every load.
    half_length_given : bool
        True if a was given (measured footprint) rather than the chord of the wheel.
    camber_slip_ratio : float or None
        k_gamma if given; ``None`` = the brush ratio ``a/(3R)`` at the load used.
    stiffness_route : str
        ``"isotropic mesh"`` (default, k_y = k_r), ``"tread stiffness"``,
        ``"cornering stiffness"`` or ``"lateral stiffness"``.
    assumptions : tuple of str
        Human-readable statements of every default and assumption used.
    """

    radius_m: float
    radial_stiffness_n_per_m: float
    friction_coefficient: float
    nominal_load_n: float
    nominal_half_length_m: float
    tread_stiffness_n_per_m2: float
    half_length_given: bool = False
    camber_slip_ratio: float | None = None
    stiffness_route: str = "isotropic mesh"
    assumptions: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        for name in ("radius_m", "radial_stiffness_n_per_m", "friction_coefficient",
                     "nominal_load_n", "nominal_half_length_m", "tread_stiffness_n_per_m2"):
            object.__setattr__(self, name, float(_positive(getattr(self, name), name)))
        if self.camber_slip_ratio is not None:
            object.__setattr__(self, "camber_slip_ratio",
                               float(_finite(self.camber_slip_ratio, "camber_slip_ratio")))
        if self.nominal_half_length_m > self.radius_m:
            raise InputError(ARGUMENT, "nominal_half_length_m", self.nominal_half_length_m,
                             "contact length beyond the wheel diameter")

    # ---------------------------------------------------------------- constructors

    @classmethod
    def from_parameters(
        cls, *, radius_m: float, radial_stiffness_n_per_m: float, friction_coefficient: float,
        load_n: float, contact_half_length_m: float | None = None,
        tread_stiffness_n_per_m2: float | None = None,
        cornering_stiffness_n_per_rad: float | None = None,
        lateral_stiffness_n_per_m: float | None = None,
        camber_slip_ratio: float | None = None, source: str = ARGUMENT,
        keys: Mapping[str, str] | None = None,
    ) -> TyreModel:
        """Resolve the brush parameters (spec routes and defaults) and record assumptions.

        Parameters
        ----------
        radius_m : float
            Unloaded wheel radius R, m.
        radial_stiffness_n_per_m : float
            Radial stiffness k_r, N/m.
        friction_coefficient : float
            mu, -.
        load_n : float
            Nominal (static) wheel load Fz, N.
        contact_half_length_m : float, optional
            Measured contact half-length at ``load_n``, m; default the chord
            ``sqrt(2 R delta - delta^2)``, ``delta = Fz/k_r``.
        tread_stiffness_n_per_m2, cornering_stiffness_n_per_rad, lateral_stiffness_n_per_m
            At most one: c_py directly; ``c_py = C_Falpha / (2 a^2)``; ``c_py = k_y / (2a)``.
            None of them: isotropic mesh, ``k_y = k_r``, ``c_py = k_r / (2a)``.
        camber_slip_ratio : float, optional
            k_gamma; default ``a / (3R)`` at the load used.
        source : str
            Named in errors (a file, a preset); default ``"argument"``.
        keys : mapping of str to str, optional
            Key to name in errors for a parameter (e.g. ``{"load_n":
            "vehicle.corner_load_n"}``); default the parameter's own name.

        Raises
        ------
        InputError
            For a zero, negative or non-finite value, more than one stiffness, or a contact
            length beyond the wheel diameter.

        Warns
        -----
        LargeDeflectionWarning
            When the chord is used and ``Fz / k_r > 0.2 R``.
        """
        def key(name: str) -> str:
            return (keys or {}).get(name, name)

        r = float(_positive(radius_m, key("radius_m"), source))
        kr = float(_positive(radial_stiffness_n_per_m, key("radial_stiffness_n_per_m"), source))
        mu = float(_positive(friction_coefficient, key("friction_coefficient"), source))
        fz = float(_positive(load_n, key("load_n"), source))
        given = {name: value for name, value in (
            ("tread_stiffness_n_per_m2", tread_stiffness_n_per_m2),
            ("cornering_stiffness_n_per_rad", cornering_stiffness_n_per_rad),
            ("lateral_stiffness_n_per_m", lateral_stiffness_n_per_m)) if value is not None}
        # the order of STIFFNESS_ROUTES: one given value at most, checked here
        if len(given) > 1:
            name = list(given)[1]
            raise InputError(source, key(name), given[name],
                             f"give only one of {', '.join(key(n) for n in given)}")
        assumptions = [
            "steady straight running on firm ground, single-row brush on a rigid carcass, "
            "parabolic pressure, isotropic tread (c_px = c_py), small quasi-static angles, "
            "wear work independent of speed",
            f"wheel load Fz = {fz:.6g} N (nominal; c_py is computed once at this load)",
        ]
        delta = fz / kr
        if contact_half_length_m is None:
            if delta >= r:
                raise InputError(
                    source, key("load_n"), fz,
                    f"deflects the wheel by delta = Fz/k_r = {1e3 * delta:.1f} mm, at least "
                    f"its radius {1e3 * r:.1f} mm: the contact length would reach the wheel "
                    "diameter")
            a = math.sqrt(2.0 * r * delta - delta**2)
            if delta / r > DEFLECTION_WARNING_RATIO:
                warnings.warn(
                    f"radial deflection Fz/k_r = {1e3 * delta:.1f} mm is {delta / r:.2f} R "
                    f"(> {DEFLECTION_WARNING_RATIO} R): the chord contact half-length "
                    f"{1e3 * a:.1f} mm is crude; give {key('contact_half_length_mm')}",
                    LargeDeflectionWarning, stacklevel=2)
            assumptions.append(
                f"contact half-length a = sqrt(2 R delta - delta^2) (chord of the undeformed "
                f"wheel, delta = Fz/k_r = {1e3 * delta:.6g} mm) = {1e3 * a:.6g} mm")
            half_given = False
        else:
            a = float(_positive(contact_half_length_m, key("contact_half_length_m"), source))
            if a > r:
                raise InputError(
                    source, key("contact_half_length_m"), a,
                    f"contact length 2a = {2e3 * a:.1f} mm is beyond the wheel diameter "
                    f"{2e3 * r:.1f} mm")
            assumptions.append(
                f"contact half-length a = {1e3 * a:.6g} mm (given) at the nominal load; at "
                "other loads it scales with the chord sqrt(2 R delta - delta^2)")
            half_given = True
        route = next(r for r in STIFFNESS_ROUTES if r.given is None or r.given in given)
        value = None
        if route.given is not None:
            value = float(_positive(given[route.given], key(route.given), source))
        c = route.tread_stiffness(value, a, kr)
        assumptions.append(route.sentence.format(value=value, c=c))
        route_name = route.name
        if camber_slip_ratio is None:
            assumptions.append(
                f"camber slip ratio k_gamma = a/(3R) (brush ratio of camber to cornering "
                f"stiffness) = {a / (3.0 * r):.6g} at the nominal load; follows a with the load")
        else:
            kg = float(_finite(camber_slip_ratio, key("camber_slip_ratio"), source))
            camber_slip_ratio = kg
            assumptions.append(f"camber slip ratio k_gamma = {kg:.6g} (given)")
        assumptions.append("toe acts as a slip angle, sigma = tan(toe)")
        return cls(radius_m=r, radial_stiffness_n_per_m=kr, friction_coefficient=mu,
                   nominal_load_n=fz, nominal_half_length_m=a, tread_stiffness_n_per_m2=c,
                   half_length_given=half_given, camber_slip_ratio=camber_slip_ratio,
                   stiffness_route=route_name, assumptions=tuple(assumptions))

    @classmethod
    def from_corner(cls, corner: Corner, *, load_n: float | None = None,
                    source: str | None = None) -> TyreModel:
        """Build the model from a corner's ``tyre``, ``wheel.unloaded_radius_mm`` and load.

        Parameters
        ----------
        corner : Corner
            Its ``tyre`` section (``None`` fields take the defaults), the unloaded
            radius and ``vehicle.corner_load_n`` as the nominal load.
        load_n : float, optional
            Nominal load instead of ``corner.vehicle.corner_load_n``, N.
        source : str, optional
            Named in errors; default ``"corner <name>"``.
        """
        tyre = corner.tyre
        src = source if source is not None else f"corner {corner.name}"
        radius_mm = float(_positive(corner.wheel.unloaded_radius_mm, "wheel.unloaded_radius_mm",
                                    src))
        half_mm = tyre.contact_half_length_mm
        if half_mm is not None:
            half_mm = float(_positive(half_mm, "tyre.contact_half_length_mm", src))
            if half_mm > radius_mm:
                raise InputError(
                    src, "tyre.contact_half_length_mm", half_mm,
                    f"contact length 2a = {2 * half_mm:.1f} mm is beyond the wheel diameter "
                    f"2 wheel.unloaded_radius_mm = {2 * radius_mm:.1f} mm")
        keys = {name: f"tyre.{name}" for name in (
            "radial_stiffness_n_per_m", "friction_coefficient", "tread_stiffness_n_per_m2",
            "cornering_stiffness_n_per_rad", "lateral_stiffness_n_per_m", "camber_slip_ratio")}
        keys.update(radius_m="wheel.unloaded_radius_mm",
                    contact_half_length_m="tyre.contact_half_length_mm",
                    load_n="load_n" if load_n is not None else "vehicle.corner_load_n")
        return cls.from_parameters(
            radius_m=1e-3 * radius_mm,
            radial_stiffness_n_per_m=tyre.radial_stiffness_n_per_m,
            friction_coefficient=tyre.friction_coefficient,
            load_n=corner.vehicle.corner_load_n if load_n is None else load_n,
            contact_half_length_m=None if half_mm is None else 1e-3 * half_mm,
            tread_stiffness_n_per_m2=tyre.tread_stiffness_n_per_m2,
            cornering_stiffness_n_per_rad=tyre.cornering_stiffness_n_per_rad,
            lateral_stiffness_n_per_m=tyre.lateral_stiffness_n_per_m,
            camber_slip_ratio=tyre.camber_slip_ratio, source=src, keys=keys,
        )

    # ---------------------------------------------------------------- load-dependent values

    def _load(self, load_n: ArrayLike | None) -> FloatArray:
        if load_n is None:
            return np.asarray(self.nominal_load_n)
        return _positive(load_n, "load_n")

    def half_length_m(self, load_n: ArrayLike | None = None) -> FloatArray | float:
        """Contact half-length a at ``load_n`` (default the nominal load), m.

        The chord ``sqrt(2 R delta - delta^2)``; a given half-length scales with the chord.

        Warns
        -----
        LargeDeflectionWarning
            For a chord at ``Fz/k_r > 0.2 R`` (not for the nominal load, warned at build).
        """
        if load_n is None:
            return self.nominal_half_length_m
        fz = self._load(load_n)
        delta = fz / self.radial_stiffness_n_per_m
        chord = chord_half_length_m(fz, self.radius_m, self.radial_stiffness_n_per_m)
        if self.half_length_given:
            ref = chord_half_length_m(self.nominal_load_n, self.radius_m,
                                      self.radial_stiffness_n_per_m)
            a = self.nominal_half_length_m * chord / ref
            bad = a > self.radius_m
            if bad.any():
                i = int(np.flatnonzero(bad.ravel())[0])
                raise InputError(ARGUMENT, _index_key("load_n", fz, i), float(fz.ravel()[i]),
                                 "the scaled contact length is beyond the wheel diameter")
            return _out(a)
        if (delta / self.radius_m > DEFLECTION_WARNING_RATIO).any():
            warnings.warn(
                f"radial deflection up to {1e3 * float(np.max(delta)):.1f} mm exceeds "
                f"{DEFLECTION_WARNING_RATIO} R: the chord contact half-length is crude",
                LargeDeflectionWarning, stacklevel=2)
        return _out(chord)

    def theta(self, load_n: ArrayLike | None = None) -> FloatArray | float:
        """Brush parameter ``theta = 2 c_py a^2 / (3 mu Fz)`` at ``load_n``, -."""
        fz = self._load(load_n)
        a = np.asarray(self.half_length_m(load_n))
        return _out(2.0 * self.tread_stiffness_n_per_m2 * a**2
                    / (3.0 * self.friction_coefficient * fz))

    def cornering_stiffness_n_per_rad(self, load_n: ArrayLike | None = None
                                      ) -> FloatArray | float:
        """Cornering stiffness ``C_Falpha = 2 c_py a^2`` at ``load_n``, N/rad."""
        a = np.asarray(self.half_length_m(load_n))
        return _out(2.0 * self.tread_stiffness_n_per_m2 * a**2)

    def camber_slip_ratio_at(self, load_n: ArrayLike | None = None) -> FloatArray | float:
        """k_gamma at ``load_n``: the given value or ``a / (3R)``, -."""
        if self.camber_slip_ratio is not None:
            fz = self._load(load_n)
            return _out(np.full(np.shape(fz), self.camber_slip_ratio))
        return _out(np.asarray(self.half_length_m(load_n)) / (3.0 * self.radius_m))

    # ---------------------------------------------------------------- pure slip

    def lateral(self, sigma: ArrayLike, load_n: ArrayLike | None = None) -> SlipResult:
        """Pure side slip ``sigma = tan(alpha)`` (closed form).

        Parameters
        ----------
        sigma : array_like
            Side slip, -, positive inboard (toe-in).
        load_n : array_like, optional
            Wheel load, N; default the nominal load. Broadcast with ``sigma``.
        """
        s = _finite(sigma, "sigma")
        return self._slip(s, load_n)

    def longitudinal(self, slip_ratio: ArrayLike, load_n: ArrayLike | None = None
                     ) -> SlipResult:
        """Pure longitudinal slip ratio kappa: ``sigma_x = -kappa / (1 + kappa)``.

        Parameters
        ----------
        slip_ratio : array_like
            kappa, -, > -1.
        load_n : array_like, optional
            Wheel load, N; default the nominal load.

        Returns
        -------
        SlipResult
            ``force_n`` is Fx (sign of ``sigma_x``), ``energy_n = Fx sigma_x`` per metre rolled.
        """
        kappa = _finite(slip_ratio, "slip_ratio")
        bad = ~(kappa > -1.0)
        if bad.any():
            i = int(np.flatnonzero(bad.ravel())[0])
            raise InputError(ARGUMENT, _index_key("slip_ratio", kappa, i),
                             float(kappa.ravel()[i]), "must be > -1")
        return self._slip(-kappa / (1.0 + kappa), load_n)

    def _slip(self, s: FloatArray, load_n: ArrayLike | None) -> SlipResult:
        fz = self._load(load_n)
        a = np.asarray(self.half_length_m(load_n))
        th = np.asarray(self.theta(load_n))
        s, fz, a, th = np.broadcast_arrays(s, fz, a, th)
        mu = self.friction_coefficient
        energy = brush_energy_n(s, th, mu, fz)
        return SlipResult(
            sigma=_out(s), slide_start_m=_out(slide_start_m(s, th, a)),
            force_n=_out(brush_force_n(s, th, mu, fz)), energy_n=_out(energy),
            wear_nmm=_out(2.0 * a * energy * 1e3), half_length_m=_out(a), theta=_out(th))

    # ---------------------------------------------------------------- toe and camber

    def spin(self, toe_deg: ArrayLike, camber_deg: ArrayLike,
             load_n: ArrayLike | None = None) -> BrushState:
        """Exact brush with toe slip and camber spin (``"spin"`` mode).

        ``sigma = tan(toe)`` and, in the inboard frame, ``phi_b = -sin(camber) / R``:
        positive camber leans the top outboard and pushes the tyre outboard, against
        toe-in. Pure camber gives ``Fy = (2/3) c_py a^3 phi_b`` and no wear.

        Parameters
        ----------
        toe_deg, camber_deg : array_like
            Toe (+ = toe-in) and camber (+ = top outboard), deg, within (-90, 90).
        load_n : array_like, optional
            Wheel load, N; default the nominal load.
        """
        toe = _angle_deg(toe_deg, "toe_deg")
        camber = _angle_deg(camber_deg, "camber_deg")
        fz = self._load(load_n)
        a = np.asarray(self.half_length_m(load_n))
        return spin_brush(np.tan(np.radians(toe)), self.spin_per_m(camber),
                          half_length_m=a, tread_stiffness_n_per_m2=self.tread_stiffness_n_per_m2,
                          friction_coefficient=self.friction_coefficient, load_n=fz)

    def spin_per_m(self, camber_deg: ArrayLike) -> FloatArray:
        """Tread-base spin in the inboard frame ``phi_b = -sin(camber) / R``, 1/m.

        The camber spin itself is ``phi = sin(camber) / R``; the minus sign turns positive
        (top outboard) camber into an outboard push, see the module docstring.
        """
        camber = _angle_deg(camber_deg, "camber_deg")
        return -np.sin(np.radians(camber)) / self.radius_m

    def equivalent_slip_deg(self, toe_deg: ArrayLike, camber_deg: ArrayLike,
                            load_n: ArrayLike | None = None) -> FloatArray | float:
        """Signed equivalent slip angle ``alpha_eq = toe - k_gamma camber``, deg.

        Toe-in (toe > 0) turns the wheel towards the centreline, so the ground pushes the
        tyre inboard (positive slip). Positive camber (top outboard) gives camber thrust
        outboard, i.e. the slip ``-k_gamma camber``: toe-in and positive camber partly
        cancel, toe-in and negative camber add.
        """
        toe = _angle_deg(toe_deg, "toe_deg")
        camber = _angle_deg(camber_deg, "camber_deg")
        return _out(toe - np.asarray(self.camber_slip_ratio_at(load_n)) * camber)

    def wear(self, toe_deg: ArrayLike, camber_deg: ArrayLike = 0.0,
             load_n: ArrayLike | None = None, camber_mode: CamberMode = "parts"
             ) -> WearWork:
        """Wear work per contact passage from toe and camber, N·mm.

        Parameters
        ----------
        toe_deg : array_like
            Toe, deg (+ = toe-in), treated as a slip angle, ``sigma = tan(toe)``.
        camber_deg : array_like
            Camber, deg (+ = top of the wheel outboard).
        load_n : array_like, optional
            Wheel load, N; default the nominal load. All three broadcast together.
        camber_mode : {"parts", "signed", "spin"}
            ``"parts"``: ``W(tan|toe|) + W(tan(k_gamma |camber|))``.
            ``"signed"``: ``W(tan(toe - k_gamma camber))`` (see :meth:`equivalent_slip_deg`
            for the sign convention: toe-in pushes the tyre inboard, positive camber
            outboard). ``"spin"``: exact spin brush, :meth:`spin`.

        Returns
        -------
        WearWork
            Toe part ``W(toe, 0)``, camber part ``total - toe part`` and total, N·mm, and
            the total per metre travelled ``E'``, J/m.

        Raises
        ------
        InputError
            For NaN or infinite angles, angles outside (-90, 90) deg, a bad camber_mode or a
            non-positive load. Angles beyond full sliding are valid.
        """
        _check_mode(camber_mode)
        toe = _angle_deg(toe_deg, "toe_deg")
        camber = _angle_deg(camber_deg, "camber_deg")
        fz = self._load(load_n)
        toe, camber, fz = np.broadcast_arrays(toe, camber, fz)
        lf = None if load_n is None else fz
        toe_part = np.asarray(self.lateral(np.tan(np.radians(np.abs(toe))), lf).wear_nmm)
        kg = np.asarray(self.camber_slip_ratio_at(lf))
        if camber_mode == "parts":
            alpha = np.radians(kg * np.abs(camber))
            self._check_slip_angle(alpha, "camber_deg", camber)
            camber_part = np.asarray(self.lateral(np.tan(alpha), lf).wear_nmm)
            total = toe_part + camber_part
        else:
            if camber_mode == "signed":
                alpha = np.radians(toe - kg * camber)
                self._check_slip_angle(alpha, "camber_deg", camber)
                total = np.asarray(self.lateral(np.tan(alpha), lf).wear_nmm)
            else:
                total = np.asarray(self.spin(toe, camber, lf).wear_nmm)
            camber_part = total - toe_part
        a = np.asarray(self.half_length_m(lf))
        toe_part, camber_part, total, a = np.broadcast_arrays(toe_part, camber_part, total, a)
        return WearWork(toe_nmm=_out(toe_part), camber_nmm=_out(camber_part),
                        total_nmm=_out(total), mode=camber_mode, energy_n=_out(total / (2e3 * a)),
                        half_length_m=_out(a))

    @staticmethod
    def _check_slip_angle(alpha_rad: FloatArray, key: str, value: FloatArray) -> None:
        bad = ~(np.abs(alpha_rad) < math.pi / 2.0)
        if bad.any():
            i = int(np.flatnonzero(bad.ravel())[0])
            raise InputError(ARGUMENT, _index_key(key, value, i), float(value.ravel()[i]),
                             "makes an equivalent slip angle of 90 deg or more")

    def march(self, toe_deg: ArrayLike = 0.0, camber_deg: ArrayLike = 0.0,
              slip_ratio: ArrayLike = 0.0, load_n: ArrayLike | None = None, *,
              camber: Literal["spin", "equivalent"] = "spin",
              n_steps: int = MARCH_STEPS) -> BrushState:
        """Numerical march (:func:`march`) for toe, camber and longitudinal slip together.

        Parameters
        ----------
        toe_deg, camber_deg : array_like
            Toe (+ in) and camber (+ top outboard), deg.
        slip_ratio : array_like
            Longitudinal slip kappa, -, > -1.
        load_n : array_like, optional
            Wheel load, N; default the nominal load.
        camber : {"spin", "equivalent"}
            Camber as tread-base spin ``phi_b = -sin(camber)/R`` or as the signed
            equivalent slip ``alpha_eq = toe - k_gamma camber``.
        n_steps : int
            Steps of the march, >= 20 000.
        """
        toe = _angle_deg(toe_deg, "toe_deg")
        cam = _angle_deg(camber_deg, "camber_deg")
        kappa = _finite(slip_ratio, "slip_ratio")
        if (kappa <= -1.0).any():
            raise InputError(ARGUMENT, "slip_ratio", kappa.tolist(), "must be > -1")
        fz = self._load(load_n)
        a = np.asarray(self.half_length_m(load_n))
        if camber == "spin":
            sigma = np.tan(np.radians(toe))
            phi = self.spin_per_m(cam)
        elif camber == "equivalent":
            alpha = np.radians(toe - np.asarray(self.camber_slip_ratio_at(load_n)) * cam)
            self._check_slip_angle(alpha, "camber_deg", cam)
            sigma = np.tan(alpha)
            phi = np.zeros_like(sigma)
        else:
            raise InputError(ARGUMENT, "camber", camber, "expected 'spin' or 'equivalent'")
        return march(fz, sigma, sigma_x=-kappa / (1.0 + kappa), spin_per_m=phi,
                     half_length_m=a, tread_stiffness_n_per_m2=self.tread_stiffness_n_per_m2,
                     friction_coefficient=self.friction_coefficient, n_steps=n_steps)

    # ---------------------------------------------------------------- reporting

    def to_dict(self) -> dict[str, object]:
        """Parameters used, derived values at the nominal load and the assumptions (JSON-ready)."""
        out: dict[str, object] = asdict(self)
        out["assumptions"] = list(self.assumptions)
        a = self.nominal_half_length_m
        out.update(
            unloaded_radius_mm=1e3 * self.radius_m,
            radial_deflection_mm=1e3 * self.nominal_load_n / self.radial_stiffness_n_per_m,
            contact_half_length_mm=1e3 * a,
            cornering_stiffness_n_per_rad=float(self.cornering_stiffness_n_per_rad()),
            brush_parameter_theta=float(self.theta()),
            camber_slip_ratio_used=float(self.camber_slip_ratio_at()),
            full_sliding_slip_angle_deg=math.degrees(math.atan(1.0 / float(self.theta()))),
        )
        return out


__all__ = [
    "CAMBER_MODES",
    "DEFLECTION_WARNING_RATIO",
    "STIFFNESS_ROUTES",
    "LargeDeflectionWarning",
    "SlipResult",
    "StiffnessRoute",
    "TyreModel",
    "WearWork",
]
