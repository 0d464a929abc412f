"""Seeded 1-D terrain profiles: ISO 8608 roughness, craters, rocks, and the wheel's envelope.

The profile is the ground height along the wheel's path, in metres, on a uniform grid of
spacing ``spacing_m``. It is built from three parts, added together:

Background roughness (ISO 8608 form)
    A stationary Gaussian process with the one-sided displacement PSD
    ``G(n) = G(n0) * (n / n0) ** -w`` (m^3, i.e. m^2 per cycle/m), ``n0 = 0.1`` cycle/m,
    ``w = 2``, band-limited to ``band_cycles_per_m``. The road classes A to H have the
    geometric-mean ``G(n0)`` 16e-6, 64e-6, ..., 262144e-6 m^3 (a factor 4 per class); the
    class boundaries lie a factor 2 either side. It is synthesised in the frequency domain
    with independent Gaussian cosine and sine amplitudes of variance ``G(n_k) dn`` per
    harmonic, so the expected periodogram equals ``G``.

Craters
    Circular bowls with a cumulative areal size law ``N(>D) = c * D ** -b`` per m^2 for
    ``D`` in ``[min_diameter_m, max_diameter_m]``. A straight path crosses a crater whose
    centre lies within ``D / 2`` of it, so the crossings form a Poisson process along the
    path with the rate ``lambda = int_Dmin^Dmax c b D^-b dD`` per metre; the crossed
    diameters have the density ``~ D^-b`` and the lateral offset of the centre is uniform
    in ``[-D/2, D/2]``. Each crater is a smooth bowl of depth ``H = (d/D) D``,
    ``z(rho) = -H (1 - (2 rho / D)^2)^2`` for ``rho < D/2``: level with the ground and
    tangent to it at the rim (no rim wall, no slope break), steepest
    (``16 H / (3 sqrt 3 D)``: 3.08 d/D rad) at ``rho = D / (2 sqrt 3)``. The ratio ``d/D`` of
    each crater is drawn from a degraded population (a few fresh bowls, most worn; see
    :class:`CraterSpec`). Defaults: the VIPER environment specification's small-crater law.

Rocks
    Half-ellipsoids (circular plan of diameter ``D``, height ``ratio * D``) with
    ``N(>D) = A * D ** B`` per m^2 (``B < 0``) for ``D`` in ``[min_diameter_m,
    max_diameter_m]``, crossed as a Poisson process the same way (defaults: the VIPER
    specification's populations, :data:`ROCK_POPULATIONS`).

With a wheel width ``w > 0`` (default 0.25 m) a feature is met by the whole tread: a rock
is crossed when its centre lies within ``(D + w) / 2`` of the path and is felt at its highest
section under the tread; a crater is felt at the shallowest section under the tread (the
wheel bridges it).

Wheel envelope
    A rigid wheel of radius ``R`` rolling over the ground touches it at the highest point of
    its footprint circle; the wheel centre height minus ``R`` is the envelope
    ``e(x) = max_{|xi| <= R} [ z(x + xi) + sqrt(R^2 - xi^2) ] - R``. This is the profile the
    quarter-car tyre spring sees.

All lengths are in metres inside this module (the terrain is a field of metres, not of
hardpoints); plots and the command line convert to mm where they show travel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.errors import InputError
from hardpoint.values import by_value

N0_CYCLES_PER_M = 0.1
"""Reference spatial frequency of ISO 8608, cycle/m."""

CLASSES = "ABCDEFGH"
"""ISO 8608 road classes, smoothest first."""

CLASS_G0_M3: dict[str, float] = {c: 16e-6 * 4.0**i for i, c in enumerate(CLASSES)}
"""Geometric-mean displacement PSD ``G(n0)`` of each class, m^3."""

ISO_BAND_CYCLES_PER_M = (0.011, 2.83)
"""The frequency band of the ISO 8608 classification, cycle/m."""

SOURCE = "terrain"


@dataclass(frozen=True)
class CraterSpec:
    """Crater population: ``N(>D) = c * D**-b`` craters per m^2, bowls of depth ``(d/D) * D``.

    The defaults are the small-crater law of the VIPER environment specification (29174
    ``D**-1.92`` craters per km^2 for ``D`` up to 80 m) with a degraded depth/diameter
    population: a share ``fresh_fraction`` of fresh bowls with ``d/D`` uniform in
    ``fresh_depth_to_diameter``, the rest worn, uniform in ``degraded_depth_to_diameter``
    (see docs/drive.md).

    Attributes
    ----------
    density_coefficient : float
        ``c``, craters per m^2 larger than 1 m (default 29174e-6).
    exponent : float
        ``b`` > 0 of the cumulative law (default 1.92).
    min_diameter_m, max_diameter_m : float
        Diameter range, m (default 1 to 80).
    depth_to_diameter : float or None
        One ``d/D`` for every crater instead of the distribution below (None: distribution).
    fresh_fraction : float
        Share of fresh craters, - (default 0.1).
    fresh_depth_to_diameter, degraded_depth_to_diameter : tuple of float
        Uniform ``d/D`` ranges of the fresh and the degraded craters, - (default
        (0.1, 0.2) and (0.02, 0.05)).
    """

    density_coefficient: float = 29174e-6
    exponent: float = 1.92
    min_diameter_m: float = 1.0
    max_diameter_m: float = 80.0
    depth_to_diameter: float | None = None
    fresh_fraction: float = 0.1
    fresh_depth_to_diameter: tuple[float, float] = (0.1, 0.2)
    degraded_depth_to_diameter: tuple[float, float] = (0.02, 0.05)

    @property
    def mean_depth_to_diameter(self) -> float:
        """Expected ``d/D`` of a crater, -."""
        if self.depth_to_diameter is not None:
            return float(self.depth_to_diameter)
        f = self.fresh_fraction
        return (f * 0.5 * sum(self.fresh_depth_to_diameter)
                + (1.0 - f) * 0.5 * sum(self.degraded_depth_to_diameter))


@dataclass(frozen=True)
class RockSpec:
    """Rock population: ``N(>D) = A * D**B`` rocks per m^2, half-ellipsoids of height ``ratio*D``.

    The default is the VIPER environment specification's nominal "intercrater" population;
    :data:`ROCK_POPULATIONS` holds it with the worst cases "intercrater2" and "haworth".

    Attributes
    ----------
    density_coefficient : float
        ``A``, rocks per m^2 larger than 1 m (default 1e-4).
    exponent : float
        ``B`` < 0 of the cumulative law (default -1.75457).
    min_diameter_m, max_diameter_m : float
        Diameter range, m (default 0.05 to 0.5; smaller stones are part of the background
        roughness, larger boulders, taller than the wheel radius, are driven around).
    height_to_diameter : float
        Rock height over diameter, - (default 0.5: a half-sphere).
    name : str
        Label of the population.
    """

    density_coefficient: float = 1e-4
    exponent: float = -1.75457
    min_diameter_m: float = 0.05
    max_diameter_m: float = 0.5
    height_to_diameter: float = 0.5
    name: str = "intercrater"


ROCK_POPULATIONS: dict[str, RockSpec] = {
    "intercrater": RockSpec(),
    "intercrater2": RockSpec(density_coefficient=3e-4, exponent=-2.482, name="intercrater2"),
    "haworth": RockSpec(density_coefficient=2e-3, exponent=-2.6607, name="haworth"),
}
"""The rock size-frequency laws of the VIPER environment specification: "intercrater"
(nominal, low blockiness), "intercrater2" (worst-case intercrater) and "haworth" (high
blockiness)."""

DEFAULT_WHEEL_WIDTH_M = 0.25
"""Tread width when the corner gives none, m."""


@dataclass(frozen=True)
class TerrainSpec:
    """What to generate.

    Attributes
    ----------
    terrain_class : str
        ISO 8608 class "A" to "H" of the background roughness.
    g0_m3 : float or None
        ``G(n0)`` in m^3 instead of the class's geometric mean (None = from the class).
    waviness : float
        PSD exponent ``w`` (2 in ISO 8608).
    band_cycles_per_m : tuple of float
        Band of the background, cycle/m; the upper limit is cut at the grid's Nyquist
        frequency ``1 / (2 spacing_m)``. Default (0.011, inf).
    spacing_m : float
        Grid spacing, m (default 0.01).
    craters, rocks : CraterSpec or None, RockSpec or None
        Feature populations; None leaves them out.
    wheel_width_m : float
        Tread width used to decide which features the wheel meets, m (default 0.25).
    name : str
        Label of the terrain (a preset's name, or "custom").
    """

    terrain_class: str = "C"
    g0_m3: float | None = None
    waviness: float = 2.0
    band_cycles_per_m: tuple[float, float] = (ISO_BAND_CYCLES_PER_M[0], math.inf)
    spacing_m: float = 0.01
    craters: CraterSpec | None = field(default_factory=CraterSpec)
    rocks: RockSpec | None = field(default_factory=RockSpec)
    wheel_width_m: float = DEFAULT_WHEEL_WIDTH_M
    name: str = "custom"

    @property
    def background_g0_m3(self) -> float:
        """``G(n0)`` of the background roughness, m^3."""
        return CLASS_G0_M3[self.terrain_class] if self.g0_m3 is None else float(self.g0_m3)


@by_value
@dataclass(frozen=True)
class Features:
    """Craters or rocks crossed by the path.

    Attributes
    ----------
    position_m : ndarray, shape (n,)
        Path coordinate of the feature centre's foot point, m.
    diameter_m : ndarray, shape (n,)
        Diameter, m.
    offset_m : ndarray, shape (n,)
        Lateral offset of the centre from the path, m (signed).
    height_m : ndarray, shape (n,)
        Depth (craters, positive) or height (rocks), m.
    """

    position_m: FloatArray
    diameter_m: FloatArray
    offset_m: FloatArray
    height_m: FloatArray

    @property
    def count(self) -> int:
        """Number of features."""
        return int(self.position_m.size)


@by_value
@dataclass(frozen=True)
class Profile:
    """A generated terrain profile.

    Attributes
    ----------
    x_m : ndarray, shape (n,)
        Path coordinate, m, uniform from 0.
    ground_m : ndarray, shape (n,)
        Ground height (background + craters + rocks), m.
    background_m : ndarray, shape (n,)
        The ISO 8608 background alone, m.
    envelope_m : ndarray, shape (n,)
        The ground seen by a rigid wheel of ``wheel_radius_m`` (equals ``ground_m`` when the
        radius is 0), m.
    craters, rocks : Features
    spec : TerrainSpec
    seed : int or None
    wheel_radius_m : float
    """

    x_m: FloatArray
    ground_m: FloatArray
    background_m: FloatArray
    envelope_m: FloatArray
    craters: Features
    rocks: Features
    spec: TerrainSpec
    seed: int | None
    wheel_radius_m: float

    @property
    def spacing_m(self) -> float:
        """Grid spacing, m."""
        return self.spec.spacing_m

    @property
    def length_m(self) -> float:
        """Profile length, m."""
        return float(self.x_m[-1] - self.x_m[0])


def _positive(key: str, value: float, *, allow_zero: bool = False) -> float:
    ok = math.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        raise InputError(SOURCE, key, value, "must be a finite number " +
                         (">= 0" if allow_zero else "> 0"))
    return float(value)


def class_g0_m3(terrain_class: str) -> float:
    """Return the geometric-mean ``G(n0)`` of an ISO 8608 class ("A".."H"), m^3."""
    key = str(terrain_class).upper()
    if key not in CLASS_G0_M3:
        raise InputError(SOURCE, "terrain_class", terrain_class,
                         f"must be one of {', '.join(CLASSES)}")
    return CLASS_G0_M3[key]


def classify(g0_m3: float) -> str:
    """Return the ISO 8608 class whose band contains ``G(n0) = g0_m3`` (m^3).

    Class k spans ``[16e-6 * 4**k / 2, 16e-6 * 4**k * 2)``; values below A are "A", above H "H".
    """
    _positive("g0_m3", g0_m3)
    k = math.floor(math.log(g0_m3 / 16e-6, 4.0) + 0.5)
    return CLASSES[min(max(k, 0), len(CLASSES) - 1)]


def check_spec(spec: TerrainSpec) -> TerrainSpec:
    """Validate a :class:`TerrainSpec`; return it, or raise :class:`InputError`."""
    if spec.g0_m3 is None:
        class_g0_m3(spec.terrain_class)
    else:
        _positive("g0_m3", spec.g0_m3)
    _positive("spacing_m", spec.spacing_m)
    _positive("waviness", spec.waviness)
    _positive("wheel_width_m", spec.wheel_width_m, allow_zero=True)
    lo, hi = spec.band_cycles_per_m
    if not (lo >= 0.0 and hi > lo):
        raise InputError(SOURCE, "band_cycles_per_m", spec.band_cycles_per_m,
                         "need 0 <= low < high")
    for name, pop in (("craters", spec.craters), ("rocks", spec.rocks)):
        if pop is None:
            continue
        _positive(f"{name}.density_coefficient", pop.density_coefficient, allow_zero=True)
        _positive(f"{name}.min_diameter_m", pop.min_diameter_m)
        if not pop.max_diameter_m > pop.min_diameter_m:
            raise InputError(SOURCE, f"{name}.max_diameter_m", pop.max_diameter_m,
                             f"must exceed min_diameter_m = {pop.min_diameter_m}")
    if spec.craters is not None:
        c = spec.craters
        _positive("craters.exponent", c.exponent)
        if c.depth_to_diameter is not None:
            _positive("craters.depth_to_diameter", c.depth_to_diameter, allow_zero=True)
        if not (math.isfinite(c.fresh_fraction) and 0.0 <= c.fresh_fraction <= 1.0):
            raise InputError(SOURCE, "craters.fresh_fraction", c.fresh_fraction,
                             "must lie in [0, 1]")
        for key in ("fresh_depth_to_diameter", "degraded_depth_to_diameter"):
            lo, hi = getattr(c, key)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo <= hi):
                raise InputError(SOURCE, f"craters.{key}", getattr(c, key),
                                 "need 0 <= low <= high")
    if spec.rocks is not None:
        if not (math.isfinite(spec.rocks.exponent) and spec.rocks.exponent < 0.0):
            raise InputError(SOURCE, "rocks.exponent", spec.rocks.exponent, "must be < 0")
        _positive("rocks.height_to_diameter", spec.rocks.height_to_diameter, allow_zero=True)
    return spec


def iso_psd_m3(n_cycles_per_m: npt.ArrayLike, g0_m3: float, waviness: float = 2.0) -> FloatArray:
    """ISO 8608 displacement PSD ``G(n) = g0 (n / n0)^-w``, m^3 (one-sided).

    Parameters
    ----------
    n_cycles_per_m : array_like
        Spatial frequency, cycle/m (> 0).
    g0_m3 : float
        ``G(n0)``, m^3.
    waviness : float
        Exponent ``w``.
    """
    n = np.asarray(n_cycles_per_m, dtype=np.float64)
    return g0_m3 * (n / N0_CYCLES_PER_M) ** (-waviness)


def background(
    n_points: int,
    spacing_m: float,
    g0_m3: float,
    *,
    waviness: float = 2.0,
    band_cycles_per_m: tuple[float, float] = (ISO_BAND_CYCLES_PER_M[0], math.inf),
    seed: int | np.random.Generator | None = None,
) -> FloatArray:
    """Gaussian ISO 8608 roughness on ``n_points`` samples of spacing ``spacing_m``.

    The sequence is periodic with period ``n_points * spacing_m``; its expected periodogram
    is ``G(n)`` at every harmonic ``n_k = k / (n_points spacing_m)`` inside the band (zero
    outside it and at the mean and Nyquist frequency).

    Returns
    -------
    ndarray, shape (n_points,)
        Height, m (zero mean over the period).
    """
    if n_points < 2:
        raise InputError(SOURCE, "n_points", n_points, "need at least 2 samples")
    rng = np.random.default_rng(seed)
    length = n_points * spacing_m
    k = np.arange(n_points // 2 + 1)
    n = k / length
    lo, hi = band_cycles_per_m
    keep = (k > 0) & (n >= lo) & (n <= hi) & (2 * k != n_points)
    var = np.zeros(k.size)
    var[keep] = iso_psd_m3(n[keep], g0_m3, waviness) / length  # G(n_k) * dn
    sd = np.sqrt(var)
    a = rng.standard_normal(k.size) * sd
    b = rng.standard_normal(k.size) * sd
    spectrum = 0.5 * n_points * (a - 1j * b)
    return np.fft.irfft(spectrum, n=n_points)


def _crossed_diameters(
    rng: np.random.Generator, count: int, lo: float, hi: float, q: float
) -> FloatArray:
    """Draw ``count`` diameters with density ~ D**-q on [lo, hi] (inverse CDF)."""
    u = rng.random(count)
    if abs(q - 1.0) < 1e-12:
        return np.asarray(lo * (hi / lo) ** u, dtype=np.float64)
    p = 1.0 - q
    return np.asarray((lo**p + u * (hi**p - lo**p)) ** (1.0 / p), dtype=np.float64)


def crossing_rate_per_m(density_coefficient: float, exponent: float, lo: float, hi: float,
                        width_m: float = 0.0) -> float:
    """Features crossed per metre of path for ``N(>D) = C D**e`` per m^2 on ``[lo, hi]``.

    A feature of diameter D is met when its centre lies within ``(D + width_m) / 2`` of the
    path: ``lambda = int_lo^hi C |e| D**(e-1) (D + width_m) dD``.
    """
    c, e = density_coefficient, exponent

    def moment(power: float) -> float:  # int_lo^hi D**power dD
        if abs(power + 1.0) < 1e-12:
            return math.log(hi / lo)
        return float((hi ** (power + 1.0) - lo ** (power + 1.0)) / (power + 1.0))

    return c * abs(e) * (moment(e) + width_m * moment(e - 1.0))


def _draw_features(
    rng: np.random.Generator,
    length_m: float,
    density_coefficient: float,
    exponent: float,
    lo: float,
    hi: float,
    width_m: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Poisson crossings: positions, diameters and lateral offsets (m)."""
    span = length_m + hi  # centres from -hi/2 to length + hi/2 can reach the path
    # crossing-weighted diameter density ~ |e| D**(e-1) (D + w): a mixture of the line part
    # ~ D**e and the width part ~ D**(e-1), in the ratio of their crossing rates
    rate_line = crossing_rate_per_m(density_coefficient, exponent, lo, hi, 0.0)
    rate = crossing_rate_per_m(density_coefficient, exponent, lo, hi, width_m)
    count = int(rng.poisson(rate * span))
    position = rng.uniform(-0.5 * hi, length_m + 0.5 * hi, count)
    from_line = rng.random(count) < (rate_line / rate if rate > 0 else 1.0)
    diameter = np.where(from_line,
                        _crossed_diameters(rng, count, lo, hi, -exponent),
                        _crossed_diameters(rng, count, lo, hi, 1.0 - exponent))
    offset = rng.uniform(-0.5, 0.5, count) * (diameter + width_m)
    return position, diameter, offset


def _add_features(x: FloatArray, z: FloatArray, feats: Features, *, crater: bool,
                  width_m: float) -> None:
    """Add craters (bowls, negative) or rocks (half-ellipsoids) to ``z`` in place."""
    dx = x[1] - x[0]
    for p, d, y, h in zip(feats.position_m, feats.diameter_m, feats.offset_m, feats.height_m,
                          strict=True):
        r = 0.5 * d
        # lateral offset of the section the tread feels (crater: farthest, rock: nearest)
        yy = min(abs(y) + 0.5 * width_m, r) if crater else max(abs(y) - 0.5 * width_m, 0.0)
        half_chord2 = r * r - yy * yy
        if half_chord2 <= 0.0:
            continue
        i0 = max(math.floor((p - r) / dx), 0)
        i1 = min(math.ceil((p + r) / dx) + 1, x.size)
        if i1 <= i0:
            continue
        s = x[i0:i1] - p
        rho2 = (s * s + yy * yy) / (r * r)
        inside = rho2 < 1.0
        if crater:
            z[i0:i1] -= np.where(inside, h * (1.0 - rho2) ** 2, 0.0)
        else:
            z[i0:i1] += np.where(inside, h * np.sqrt(np.clip(1.0 - rho2, 0.0, None)), 0.0)


def craters(length_m: float, spec: CraterSpec, *, width_m: float = 0.0,
            seed: int | np.random.Generator | None = None) -> Features:
    """Craters crossed by a path of ``length_m`` metres (a Poisson process, seeded)."""
    rng = np.random.default_rng(seed)
    pos, dia, off = _draw_features(rng, length_m, spec.density_coefficient, -spec.exponent,
                                   spec.min_diameter_m, spec.max_diameter_m, width_m)
    return Features(pos, dia, off, depth_to_diameter(spec, dia.size, rng) * dia)


def depth_to_diameter(spec: CraterSpec, count: int,
                      seed: int | np.random.Generator | None = None) -> FloatArray:
    """Draw ``count`` crater depth/diameter ratios from ``spec`` (seeded), -.

    A share ``fresh_fraction`` (on average) is fresh, uniform in ``fresh_depth_to_diameter``;
    the others are degraded, uniform in ``degraded_depth_to_diameter``. A fixed
    ``depth_to_diameter`` gives that value for all.
    """
    if spec.depth_to_diameter is not None:
        return np.full(count, float(spec.depth_to_diameter))
    rng = np.random.default_rng(seed)
    fresh = rng.random(count) < spec.fresh_fraction
    u = rng.random(count)
    (f_lo, f_hi), (d_lo, d_hi) = spec.fresh_depth_to_diameter, spec.degraded_depth_to_diameter
    return np.where(fresh, f_lo + (f_hi - f_lo) * u, d_lo + (d_hi - d_lo) * u)


def rocks(length_m: float, spec: RockSpec, *, width_m: float = 0.0,
          seed: int | np.random.Generator | None = None) -> Features:
    """Rocks crossed by a path of ``length_m`` metres (a Poisson process, seeded)."""
    rng = np.random.default_rng(seed)
    pos, dia, off = _draw_features(rng, length_m, spec.density_coefficient, spec.exponent,
                                   spec.min_diameter_m, spec.max_diameter_m, width_m)
    return Features(pos, dia, off, spec.height_to_diameter * dia)


def envelope(height_m: npt.ArrayLike, spacing_m: float, radius_m: float) -> FloatArray:
    """The ground seen by a rigid wheel of radius ``radius_m``: ``max_xi [z(x+xi) + sqrt(R^2 -
    xi^2)] - R`` over the footprint ``|xi| <= R``.

    Parameters
    ----------
    height_m : array_like, shape (..., n)
        Ground height on a uniform grid, m (last axis).
    spacing_m : float
        Grid spacing, m.
    radius_m : float
        Wheel radius, m (0 returns the ground).

    Returns
    -------
    ndarray, shape (..., n)
        Envelope height, m; never below the ground. Near the ends the footprint is cut at
        the grid.
    """
    z = np.asarray(height_m, dtype=np.float64)
    _positive("radius_m", radius_m, allow_zero=True)
    m = math.floor(radius_m / spacing_m)
    out = z.copy()
    for j in range(1, m + 1):
        lift = math.sqrt(max(radius_m * radius_m - (j * spacing_m) ** 2, 0.0)) - radius_m
        np.maximum(out[..., :-j], z[..., j:] + lift, out=out[..., :-j])
        np.maximum(out[..., j:], z[..., :-j] + lift, out=out[..., j:])
    return out


def generate(
    length_m: float,
    spec: TerrainSpec | None = None,
    *,
    wheel_radius_m: float = 0.0,
    seed: int | None = 1,
) -> Profile:
    """Generate a seeded terrain profile of ``length_m`` metres.

    Parameters
    ----------
    length_m : float
        Profile length, m.
    spec : TerrainSpec, optional
        What to generate (default: class C with the default craters and rocks).
    wheel_radius_m : float
        Radius of the wheel whose envelope is returned in ``envelope_m``, m.
    seed : int or None
        Seed of ``np.random.default_rng``; the background, craters and rocks use independent
        child streams, so turning one population off leaves the others unchanged.

    Returns
    -------
    Profile
    """
    spec = check_spec(spec or TerrainSpec())
    _positive("length_m", length_m)
    _positive("wheel_radius_m", wheel_radius_m, allow_zero=True)
    dx = spec.spacing_m
    n = math.ceil(length_m / dx) + 1
    x = np.arange(n, dtype=np.float64) * dx
    ss = np.random.SeedSequence(seed)
    s_bg, s_cr, s_rk = ss.spawn(3)
    bg = np.asarray(background(n, dx, spec.background_g0_m3, waviness=spec.waviness,
                               band_cycles_per_m=spec.band_cycles_per_m,
                               seed=np.random.default_rng(s_bg)), dtype=np.float64)
    ground = bg.copy()
    empty = Features(*(np.zeros(0) for _ in range(4)))
    crs, rks = empty, empty
    if spec.craters is not None:
        crs = craters(x[-1], spec.craters, width_m=spec.wheel_width_m,
                      seed=np.random.default_rng(s_cr))
        _add_features(x, ground, crs, crater=True, width_m=spec.wheel_width_m)
    if spec.rocks is not None:
        rks = rocks(x[-1], spec.rocks, width_m=spec.wheel_width_m,
                    seed=np.random.default_rng(s_rk))
        _add_features(x, ground, rks, crater=False, width_m=spec.wheel_width_m)
    env = envelope(ground, dx, wheel_radius_m)
    for arr in (x, ground, bg, env):
        arr.setflags(write=False)
    return Profile(x, ground, bg, env, crs, rks, spec, seed, float(wheel_radius_m))


@by_value
@dataclass(frozen=True)
class PSDEstimate:
    """Welch estimate of a profile's one-sided displacement PSD.

    Attributes
    ----------
    n_cycles_per_m : ndarray, shape (k,)
        Spatial frequency, cycle/m (the zero frequency is dropped).
    psd_m3 : ndarray, shape (k,)
        PSD, m^3.
    segments : int
        Number of (50 % overlapping) Hann segments averaged.
    g0_m3 : float
        Fitted ``G(n0)`` of the ISO form with the given waviness over the fit band, m^3.
    terrain_class : str
        The class of ``g0_m3``.
    """

    n_cycles_per_m: FloatArray
    psd_m3: FloatArray
    segments: int
    g0_m3: float
    terrain_class: str


def psd(
    height_m: npt.ArrayLike,
    spacing_m: float,
    *,
    segment_m: float = 100.0,
    waviness: float = 2.0,
    fit_band_cycles_per_m: tuple[float, float] = ISO_BAND_CYCLES_PER_M,
) -> PSDEstimate:
    """Estimate the displacement PSD (Welch, Hann, 50 % overlap, linear detrend per segment).

    ``G(n0)`` is fitted as the mean of ``psd * (n / n0)**w`` over the fit band (the least-
    squares estimate of a spectrum known up to its level, weighting each frequency equally).

    Parameters
    ----------
    height_m : array_like, shape (n,)
        Profile height, m.
    spacing_m : float
        Grid spacing, m.
    segment_m : float
        Welch segment length, m (cut to the profile length).
    waviness : float
        Exponent used for the class fit.
    fit_band_cycles_per_m : tuple of float
        Band of the fit, cycle/m (default the ISO band 0.011 to 2.83).
    """
    z = np.asarray(height_m, dtype=np.float64)
    _positive("spacing_m", spacing_m)
    _positive("segment_m", segment_m)
    if z.ndim != 1 or z.size < 16:
        raise InputError(SOURCE, "height_m", f"shape {z.shape}", "need a 1-D profile of >= 16")
    from scipy import signal  # imported here: scipy.signal takes about 0.8 s to import

    nperseg = min(round(segment_m / spacing_m), z.size)
    # scipy-stubs lists no plain "hann" window name, which scipy accepts
    n, g = signal.welch(z, fs=1.0 / spacing_m, window="hann",  # type: ignore[call-overload]
                        nperseg=nperseg, noverlap=nperseg // 2, detrend="linear",
                        scaling="density")
    n, g = n[1:], g[1:]
    segments = 1 + (z.size - nperseg) // (nperseg - nperseg // 2)
    lo, hi = fit_band_cycles_per_m
    band = (n >= lo) & (n <= hi)
    if not band.any():
        raise InputError(SOURCE, "fit_band_cycles_per_m", fit_band_cycles_per_m,
                         f"no PSD frequency inside (resolution {n[0]:.4g} cycle/m)")
    g0 = float(np.mean(g[band] * (n[band] / N0_CYCLES_PER_M) ** waviness))
    return PSDEstimate(n, g, segments, g0, classify(g0))


# ------------------------------------------------------------------------- presets

TERRAIN_PRESETS: dict[str, str] = {
    "mare": "ISO class C background, VIPER small-crater law with degraded depths, "
            "intercrater rocks (nominal)",
    "highland": "ISO class D background, VIPER small-crater law with degraded depths, "
                "intercrater rocks",
    "worst-case": "ISO class D background, VIPER small-crater law with degraded depths, "
                  "haworth rocks (high blockiness)",
    **{c: f"ISO 8608 class {c} roughness only (no craters, no rocks)" for c in CLASSES},
}
"""Named terrains (see :func:`preset`), with a one-line description."""


def preset(name: str, *, wheel_width_m: float = DEFAULT_WHEEL_WIDTH_M) -> TerrainSpec:
    """The :class:`TerrainSpec` of a named terrain (:data:`TERRAIN_PRESETS`).

    Parameters
    ----------
    name : str
        "mare", "highland", "worst-case", or an ISO 8608 class "A".."H" (roughness only).
    wheel_width_m : float
        Tread width, m.
    """
    key = str(name)
    if key.upper() in CLASSES and len(key) == 1:
        return TerrainSpec(terrain_class=key.upper(), craters=None, rocks=None,
                           wheel_width_m=wheel_width_m, name=key.upper())
    if key == "mare":
        return TerrainSpec(terrain_class="C", wheel_width_m=wheel_width_m, name=key)
    if key == "highland":
        return TerrainSpec(terrain_class="D", wheel_width_m=wheel_width_m, name=key)
    if key == "worst-case":
        return TerrainSpec(terrain_class="D", rocks=ROCK_POPULATIONS["haworth"],
                           wheel_width_m=wheel_width_m, name=key)
    raise InputError(SOURCE, "terrain_preset", name,
                     f"expected one of {', '.join(TERRAIN_PRESETS)}")


__all__ = [
    "CLASSES",
    "CLASS_G0_M3",
    "DEFAULT_WHEEL_WIDTH_M",
    "ISO_BAND_CYCLES_PER_M",
    "N0_CYCLES_PER_M",
    "ROCK_POPULATIONS",
    "TERRAIN_PRESETS",
    "CraterSpec",
    "Features",
    "PSDEstimate",
    "Profile",
    "RockSpec",
    "TerrainSpec",
    "background",
    "class_g0_m3",
    "classify",
    "craters",
    "crossing_rate_per_m",
    "depth_to_diameter",
    "envelope",
    "generate",
    "iso_psd_m3",
    "preset",
    "psd",
    "rocks",
]
