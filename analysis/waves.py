"""Sea states: ``[environment.waves]`` read and validated, its components, their kinematics, Morison loads.

Stages, each a small pure function:

1. :func:`read_waves`: the validated ``[environment.waves]`` table -> :class:`analysis.scene.Waves`
   (a regular wave, or an irregular sea), with one-line errors naming the key; a wave
   beyond the Miche breaking limit H/L > 0.142 tanh(k h) is an error.
2. :func:`wave_components`: a scene -> :class:`WaveComponents`, the linear waves whose sum
   is the sea: one for a regular wave; for an irregular sea N components over the band
   [omega_lo, omega_hi] (:func:`irregular_components`): bins of width d omega, each
   component's frequency drawn uniformly within its bin, its amplitude a_i = sqrt(2 m0_i)
   from the spectrum's moment m0_i over that bin (so sum a_i^2/2 is the band's m0 to
   quadrature accuracy), its phase uniform in [0, 2 pi), its direction from the cos-2s
   spreading (or the mean direction); all drawn from ``numpy.random.default_rng(seed)``
   in that order, so the same seed gives the same sea.  k from the dispersion relation
   (:func:`solvers.dispersion.wavenumber`).
3. :meth:`WaveComponents.kinematics`: velocity, acceleration (local), dynamic pressure and
   the surface elevation at points (x, y, z) and a time t: the sum of the generated linear
   kinematics (``generated/waves.py``, derived in :mod:`derivation.waves`) with the points'
   elevation above the mean water level y = h_w handled by the stretching (below).
4. :func:`morison_per_length`: the Morison loads per unit length on a riser at its
   instantaneous position (REFERENCES.md, "Waves and hydrodynamic loads"): drag on the
   relative normal velocity, Froude-Krylov and added-mass inertia on the normal fluid
   acceleration, tangential drag on the wetted perimeter.

Above the mean water level (stretching)
---------------------------------------
Linear theory defines the kinematics in -h <= zeta <= 0 (zeta = y - h_w).  A point above
the instantaneous surface zeta > eta(x, z, t) is dry: no velocity, acceleration or dynamic
pressure.  A wet point is evaluated at a modified elevation zeta':

* ``wheeler`` (default; Wheeler, J. Petroleum Technology 22 (1970) 359-367): the water
  column -h <= zeta <= eta is mapped linearly onto -h <= zeta' <= 0,
  zeta' = h (zeta - eta) / (h + eta): the seabed stays, the instantaneous surface takes the
  mean level's kinematics, a trough's column is stretched up to it.  (A load integrated over
  the wet column is then (1 + eta/h) times the linear load integrated over -h..0.)
* ``vertical``: zeta' = min(zeta, 0): linear theory up to the mean level, its kinematics
  held constant from there to a crest, the column cut at a trough.

``riser simulate`` applies the sea through :func:`analysis.simulation.wave_loads`: the fluid's
velocity and acceleration with their position slopes (:meth:`WaveComponents.fluid_at`) at every
node's instantaneous position each Newton iteration, into the dynamic variant's wave loads
(:mod:`derivation.wave_loads`), weighted by the share of each point's stretch of riser under the
instantaneous surface (:mod:`analysis.splash`: a riser through the surface is loaded up to it).
The dynamic pressure (:attr:`WaveKinematics.pressure_over_rho`) is not in the model's external
pressure p_e (II.91): its force on the pipe is the Morison Froude-Krylov inertia; what that
leaves out (p_d A_e times the curvature; p_d A_e in the reported effective tension) is stated in
scenes/README.md, ``[environment.waves]``.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from generated import waves as gw
from solvers.dispersion import wavenumber

from .messages import Where
from .scene import Scene, Waves

#: JONSWAP's spectral width parameters (DNV-RP-C205, 3.5.5.1): below and above the peak frequency.
SIGMA_BELOW, SIGMA_ABOVE = 0.07, 0.09
#: Peak enhancement factor when none is given (DNV-RP-C205's mean JONSWAP), and its range there.
DEFAULT_GAMMA = 3.3
GAMMA_RANGE = (1.0, 7.0)
#: Components of an irregular sea when none are given.
DEFAULT_COMPONENTS = 200
#: The default band in multiples of the peak frequency: below 0.5 omega_p JONSWAP holds
#: exp(-1.25 * 16) ~ 2e-9 of its peak's factor; above 3 omega_p lies (5/4)(1/3)^4 = 1.5 % of m0
#: at gamma = 1 (the omega^-5 tail; 1.0 % at the default gamma = 3.3, 0.7 % at 7), which :meth:`WaveComponents.describe` states as the band's share.
DEFAULT_BAND = (0.5, 3.0)
#: Miche's breaking limit H/L <= MICHE tanh(k h).
MICHE = 0.142
#: The most components an irregular sea may have: each is a term at every node each Newton iteration
#: of ``riser simulate``, and each of its arrays 8 bytes a component.  A sea of 1e5 components is
#: already 30 times what a 3-hour record needs not to repeat (d omega < 2 pi / 3 h: ~3400 components
#: over the default band at T_p = 8 s); 1e8 (a typo's) would not fit in memory beside its kinematics.
MAX_COMPONENTS = 100_000
#: Gauss-Legendre points per bin (on each side of omega_p) for a component's m0_i: JONSWAP is
#: smooth there (200 bins over the band: d omega / (sigma omega_p) < 0.2), where 8 points integrate
#: to 1e-9 of the bin's moment or better (tests, against adaptive quadrature on 40 coarser bins).
QUADRATURE_POINTS = 8
#: A point this many ulps of max(h_w, h) above the instantaneous surface still counts as wet (and
#: takes the surface's kinematics): the rounding of y - h_w, not water.
SURFACE_ULPS = 8.0
#: Angles of the tabulated cos-2s distribution function (its inverse is interpolated on it).
SPREADING_GRID = 4001
#: Terms (components x points) per block of the kinematics' evaluation: the generated functions'
#: temporaries of one block (100 kB) are reused by the allocator, where (N, P) ones of a whole riser
#: (1.3 MB at 200 components x 793 points) are fresh pages on every call: the generated values and
#: slopes there, with their sums over the components, took 38 ms in one block and 16 ms in blocks of
#: 64 points (measured on a shared machine, noisy; 16 to 128 points did about as well).
BLOCK_TERMS = 12_800

_IRREGULAR_ONLY = ("Hs", "Tp", "gamma", "spreading", "seed", "components", "band")
_REGULAR_ONLY = ("height", "period", "phase_deg")


# --------------------------------------------------------------------------- spectra
def jonswap(omega, Hs: float, Tp: float, gamma: float) -> np.ndarray:
    """JONSWAP S(omega) (m^2 s/rad) at angular frequencies ``omega`` (rad/s, > 0), DNV-RP-C205 3.5.5:
    S = A_gamma S_PM gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
    S_PM = (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4) (omega/omega_p)^-4), A_gamma = 1 - 0.287 ln gamma."""
    omega = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / Tp
    pm = 5.0 / 16.0 * Hs ** 2 * wp ** 4 * omega ** -5.0 * np.exp(-1.25 * (omega / wp) ** -4.0)
    sigma = np.where(omega <= wp, SIGMA_BELOW, SIGMA_ABOVE)
    return (1.0 - 0.287 * math.log(gamma)) * pm * gamma ** np.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)


def _gauss_legendre(lo: np.ndarray, hi: np.ndarray, Hs: float, Tp: float, gamma: float) -> np.ndarray:
    """int_lo^hi S d omega for each pair (shape (N,)) by Gauss-Legendre with :data:`QUADRATURE_POINTS`."""
    nodes, weights = np.polynomial.legendre.leggauss(QUADRATURE_POINTS)
    omega = 0.5 * (lo + hi)[:, None] + 0.5 * (hi - lo)[:, None] * nodes[None, :]
    return 0.5 * (hi - lo) * (jonswap(omega, Hs, Tp, gamma) @ weights)


def band_moments(edges: np.ndarray, Hs: float, Tp: float, gamma: float) -> np.ndarray:
    """m0 of each bin [edges[i], edges[i+1]] of the JONSWAP spectrum (m^2), shape (N,): Gauss-Legendre
    with :data:`QUADRATURE_POINTS` on each side of omega_p, where sigma jumps from 0.07 to 0.09 and
    the spectrum's second derivative with it (one rule across it errs by 2e-5 on a bin of
    0.07 omega_p, measured)."""
    edges = np.asarray(edges, dtype=float)
    lo, hi = edges[:-1], edges[1:]
    peak = np.clip(2.0 * math.pi / Tp, lo, hi)
    return _gauss_legendre(lo, peak, Hs, Tp, gamma) + _gauss_legendre(peak, hi, Hs, Tp, gamma)


def spreading_density(theta, s: float) -> np.ndarray:
    """cos-2s directional spreading D(theta) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)) cos^(2s)(theta/2)
    (1/rad) of the angle from the mean direction, theta in [-pi, pi]; integrates to 1."""
    norm = math.exp(math.lgamma(s + 1.0) - math.lgamma(s + 0.5)) / (2.0 * math.sqrt(math.pi))
    return norm * np.abs(np.cos(0.5 * np.asarray(theta, dtype=float))) ** (2.0 * s)


def spreading_angles(u: np.ndarray, s: float) -> np.ndarray:
    """Angles from the mean direction (rad) with the cos-2s distribution, from uniform numbers u in
    [0, 1) (the inverse of the distribution function, tabulated by the trapezoidal rule)."""
    theta = np.linspace(-math.pi, math.pi, SPREADING_GRID)
    density = spreading_density(theta, s)
    cdf = np.concatenate(([0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(theta))))
    return np.interp(u, cdf / cdf[-1], theta)


# --------------------------------------------------------------------------- reading
def miche_height(period: float, depth: float, gravity: float) -> tuple[float, float, float]:
    """(H_max = 0.142 tanh(k h) L (m), k (rad/m), L (m)) of a wave of ``period`` in ``depth``."""
    k = float(wavenumber(2.0 * math.pi / period, depth, gravity))
    wavelength = 2.0 * math.pi / k
    return MICHE * math.tanh(k * depth) * wavelength, k, wavelength


def _check_breaking(height: float, period: float, depth: float, gravity: float, key: str, what: str,
                    where: Where) -> None:
    limit, k, wavelength = miche_height(period, depth, gravity)
    if height > limit:
        # a wave higher than the water is deep: more likely a depth in km than a height in error
        slip = (f"; the wave is higher than the water is deep: is environment.water_depth = {depth:g} in metres?"
                if height > depth else "")
        raise where.error(key, f"the wave breaks: {what} H/L = {height / wavelength:.4g} is above the Miche "
                               f"limit 0.142 tanh(k h) = {limit / wavelength:.4g} (L = {wavelength:.4g} m at "
                               f"T = {period:g} s in {depth:g} m: H at most {limit:.4g} m){slip}")


def _refuse(raw: dict, names, why: str, where: Where) -> None:
    for name in names:
        if raw[name] is not None:
            raise where.error(f"environment.waves.{name}", f"not used by {why}; remove it")


def read_waves(raw: dict, depth: float, gravity: float, where: Where) -> Waves:
    """The sea state of a validated ``[environment.waves]`` table (keys of :data:`analysis.schema.WAVES_KEYS`).

    Raises
    ------
    SceneError
        One line naming the key: neither a regular wave nor a spectrum, keys of the other kind,
        a missing height/period/Hs/Tp/seed, gamma outside [1, 7], a band that is not increasing,
        positive and around the peak, a wave beyond the Miche breaking limit.
    """
    direction = math.radians(raw["direction_deg"])
    if raw["spectrum"] is None:
        _refuse(raw, _IRREGULAR_ONLY, "a regular wave (no spectrum)", where)
        for name, doc in (("height", "wave height H, m"), ("period", "wave period T, s")):
            if raw[name] is None:
                raise where.error(f"environment.waves.{name}", f"missing ({doc}; or spectrum = \"jonswap\" "
                                                               f"for an irregular sea)")
        _check_breaking(raw["height"], raw["period"], depth, gravity, "environment.waves.height",
                        "the regular wave's", where)
        return Waves(kind="regular", direction=direction, stretching=raw["stretching"], height=raw["height"],
                     period=raw["period"], phase=math.radians(raw["phase_deg"] or 0.0),
                     ramp=raw["period"] if raw["ramp"] is None else raw["ramp"])
    _refuse(raw, _REGULAR_ONLY, f"an irregular sea (spectrum = \"{raw['spectrum']}\")", where)
    for name, doc in (("Hs", "significant wave height, m"), ("Tp", "peak period, s"),
                      ("seed", "an integer: the same seed gives the same sea")):
        if raw[name] is None:
            raise where.error(f"environment.waves.{name}", f"missing ({doc})")
    if raw["components"] is not None and raw["components"] > MAX_COMPONENTS:
        raise where.error("environment.waves.components", f"expected at most {MAX_COMPONENTS} components (each is "
                                                          f"a term at every node each Newton iteration), got "
                                                          f"{raw['components']}")
    gamma = DEFAULT_GAMMA if raw["gamma"] is None else raw["gamma"]
    if not GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]:
        raise where.error("environment.waves.gamma", f"expected a number in [1, 7] (JONSWAP's range, "
                                                     f"DNV-RP-C205), got {gamma:g}")
    wp = 2.0 * math.pi / raw["Tp"]
    band = tuple(raw["band"]) if raw["band"] is not None else (DEFAULT_BAND[0] * wp, DEFAULT_BAND[1] * wp)
    if not 0.0 < band[0] < wp < band[1]:
        raise where.error("environment.waves.band", f"expected [omega_lo, omega_hi] (rad/s) with 0 < omega_lo < "
                                                    f"omega_p = 2 pi / Tp = {wp:.4g} < omega_hi, got "
                                                    f"[{band[0]:g}, {band[1]:g}]")
    _check_breaking(raw["Hs"], raw["Tp"], depth, gravity, "environment.waves.Hs", "the significant wave at Tp,",
                    where)
    return Waves(kind="irregular", direction=direction, stretching=raw["stretching"], spectrum=raw["spectrum"],
                 Hs=raw["Hs"], Tp=raw["Tp"], gamma=gamma, spreading=raw["spreading"], seed=raw["seed"],
                 components=raw["components"] or DEFAULT_COMPONENTS, band=band,
                 ramp=raw["Tp"] if raw["ramp"] is None else raw["ramp"])


# --------------------------------------------------------------------------- components
@dataclasses.dataclass(frozen=True)
class WaveKinematics:
    """The sea at P points and one time.

    Attributes
    ----------
    velocity, acceleration : ndarray, shape (3, P)
        Water particle velocity (m/s) and local acceleration (m/s^2), (x, y, z); 0 where dry.
    pressure_over_rho : ndarray, shape (P,)
        Dynamic pressure p_d / rho (m^2/s^2); 0 where dry.
    eta : ndarray, shape (P,)
        Surface elevation above the mean water level over each point's (x, z) (m).
    wet : ndarray of bool, shape (P,)
        The point is at or below the instantaneous surface.
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    pressure_over_rho: np.ndarray
    eta: np.ndarray
    wet: np.ndarray


@dataclasses.dataclass(frozen=True)
class FluidAtPoints:
    """The water's velocity and local acceleration at P points and one time, with their position slopes.

    Attributes
    ----------
    velocity, acceleration : ndarray, shape (3, P)
        (x, y, z) components, m/s and m/s^2; 0 where dry.
    velocity_slopes, acceleration_slopes : ndarray, shape (3, 3, P)
        [i, j, p] = d(component i) / d(coordinate j) at point p (1/s, 1/s^2).
    wet : ndarray of bool, shape (P,)
    eta : ndarray, shape (P,)
        The surface elevation above the mean level over each point (m).
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    velocity_slopes: np.ndarray
    acceleration_slopes: np.ndarray
    wet: np.ndarray
    eta: np.ndarray


@dataclasses.dataclass(frozen=True)
class WaveComponents:
    """The linear waves whose sum is the sea (each of shape (N,)), and where the water is.

    Attributes
    ----------
    amplitude : a_i (m); omega : rad/s; k : rad/m (dispersion relation); direction : rad (from x
    towards z); phase : rad, of eta_i = a_i cos(k_i (x cos b_i + z sin b_i) - omega_i t + phase_i).
    depth : h (m); gravity : g (m/s^2); mean_level : y of the mean water level h_w (m).
    stretching : ``"wheeler"`` or ``"vertical"`` (module docstring).
    info : dict, JSON-ready: what the sea is (kind, N, band, spacing, seed, H_s of the components).
    """

    amplitude: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    direction: np.ndarray
    phase: np.ndarray
    depth: float
    gravity: float
    mean_level: float
    stretching: str
    info: dict

    def _columns(self):
        return (self.amplitude[:, None], self.omega[:, None], self.k[:, None], self.direction[:, None],
                self.phase[:, None])

    def elevation(self, t: float, x, z) -> np.ndarray:
        """eta (m) above the mean level at horizontal positions x, z (shape (P,)) and time t (s)."""
        x, z = np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(z, dtype=float))
        a, w, k, b, ph = self._columns()
        return np.sum(gw.elevation(x[None, :], z[None, :], t, a, w, k, b, ph), axis=0)

    def elevation_series(self, times, x: float = 0.0, z: float = 0.0, chunk: int = 2_000_000) -> np.ndarray:
        """eta (m) at one horizontal position (x, z) at ``times`` (s, shape (M,)) -> shape (M,),
        summed over the components in blocks of about ``chunk`` terms (memory, not speed)."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        a, w, k, b, ph = self._columns()
        step = max(1, chunk // max(1, self.amplitude.size))
        return np.concatenate([np.sum(gw.elevation(x, z, times[None, i:i + step], a, w, k, b, ph), axis=0)
                               for i in range(0, times.size, step)])

    def stretched(self, zeta: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """zeta' at which the linear kinematics are read for points at zeta under the surface eta."""
        if self.stretching == "wheeler":
            return self.depth * (zeta - eta) / (self.depth + eta)
        return np.minimum(zeta, 0.0)

    def point_blocks(self, n: int) -> list[slice]:
        """Slices of n points, :data:`BLOCK_TERMS` terms each over the components, none of a single
        point when n > 1 (NumPy sums an (N, 1) array over its components in another order than an
        (N, B >= 2) one: with these blocks :meth:`kinematics` and :meth:`fluid_at` agree bit for bit)."""
        size = max(2, BLOCK_TERMS // max(1, self.amplitude.size))
        starts = list(range(0, n, size)) or [0]
        if len(starts) > 1 and n - starts[-1] == 1:
            starts.pop()
        return [slice(a, b) for a, b in zip(starts, starts[1:] + [n])]

    def _wet(self, zeta: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """At or below the instantaneous surface (P,): y - h_w rounds, so a point given at the surface,
        y = h_w + eta, may land a few ulps of h_w above it and still counts."""
        return zeta <= eta + SURFACE_ULPS * np.spacing(max(abs(self.mean_level), self.depth))

    def _surface_block(self, t: float, x, z) -> tuple:
        """((cos theta, sin theta) of every component at B points (N, B) each, eta, eta_x, eta_z (B,)):
        the phases evaluated once for the elevation and the kinematics (``generated.waves.phase_terms``)."""
        a, w, k, b, ph = self._columns()
        phase = gw.phase_terms(x[None, :], z[None, :], t, a, w, k, b, ph)
        return phase, *(np.sum(part, axis=0) for part in gw.elevation_at_phase(*phase, a, k, b))

    def _kinematics_block(self, t: float, x, y, z) -> tuple:
        """(the seven sums of ``generated.waves.kinematics_at_phase`` (7, B), eta (B,), wet (B,)) at B points."""
        a, w, k, b, _ = self._columns()
        phase, eta, _, _ = self._surface_block(t, x, z)
        zeta = y - self.mean_level
        wet = self._wet(zeta, eta)
        zs = np.where(wet, np.minimum(self.stretched(zeta, eta), 0.0), 0.0)
        parts = gw.kinematics_at_phase(*phase, zs[None, :], a, w, k, b, self.depth, self.gravity)
        return np.where(wet, np.array([np.sum(part, axis=0) for part in parts]), 0.0), eta, wet

    def kinematics(self, t: float, points: np.ndarray) -> WaveKinematics:
        """The sea at ``points`` (shape (3, P): x, y, z in the scene's axes, m) at time t (s)."""
        points = np.asarray(points, dtype=float).reshape(3, -1)
        blocks = [self._kinematics_block(t, *points[:, s]) for s in self.point_blocks(points.shape[1])]
        sums, eta, wet = (np.concatenate(part, axis=-1) for part in zip(*blocks))
        return WaveKinematics(velocity=sums[0:3], acceleration=sums[3:6], pressure_over_rho=sums[6], eta=eta,
                              wet=wet)

    def stretch_slopes(self, zeta: np.ndarray, eta: np.ndarray, eta_x: np.ndarray,
                       eta_z: np.ndarray) -> np.ndarray:
        """d zeta' / d(x, y, z) of :meth:`stretched` (shape (3, P)) for points at zeta (P,) under the
        surface eta with slopes eta_x, eta_z (P,), where zeta' < 0 (the caller zeroes the rest).

        * wheeler, zeta' = h (zeta - eta) / (h + eta): d zeta'/dy = h / (h + eta),
          d zeta'/d eta = -h (h + zeta) / (h + eta)^2, times eta_x and eta_z for x and z;
        * vertical, zeta' = zeta below the mean level: d zeta'/dy = 1, no x- or z-slope.
        """
        if self.stretching == "wheeler":
            h = self.depth
            column = h + eta
            along = -h * (h + zeta) / column ** 2
            return np.array([along * eta_x, h / column, along * eta_z])
        one = np.ones_like(zeta)
        return np.array([0.0 * one, one, 0.0 * one])

    def fluid_at(self, t: float, points: np.ndarray, axes: int = 3, extended: bool = False) -> "FluidAtPoints":
        """Velocity and local acceleration at ``points`` (3, P; m) and time t (s), with their
        derivatives with respect to the points' x, y, z (:class:`FluidAtPoints`); with ``axes`` = 2
        only those with respect to x, y (a planar model's: the z-slopes are left zero).  With
        ``extended`` the fields are not zeroed above the instantaneous surface but held at the
        surface's (zeta' = 0) values there: what a point whose cell is partly wet reads
        (:mod:`analysis.splash`).

        The values are those of :meth:`kinematics` (bit for bit); the slopes are analytic, one pass
        over the (components x points) arrays in blocks of points (:meth:`point_blocks`): the phases'
        cosines and sines once (``generated/waves.py`` ``phase_terms``), the elevation and its x- and
        z-slopes from them (``elevation_at_phase``), the generated values and slopes at the linear
        coordinates (x, zeta', z) (``kinematics_slopes_at_phase``, derived in
        :func:`derivation.waves.slopes_in_fields`) summed over the components, then the chain rule
        through the stretching zeta'(x, y, z, t) (:meth:`stretch_slopes`):

            dF/dx = F_x + F_zeta' d zeta'/dx,  dF/dy = F_zeta' d zeta'/dy,  dF/dz = F_z + F_zeta' d zeta'/dz.

        Where zeta' is clamped to 0 (with vertical stretching above the mean level; above the surface
        with ``extended``) d zeta' = 0: the kinematics held there have x- and z-slopes but no y-slope.
        Zero where dry; the wet/dry switch itself is a jump (taken branch by branch, as the seabed's
        kink).
        """
        points = np.asarray(points, dtype=float).reshape(3, -1)
        blocks = [self._fluid_block(t, *points[:, s], axes, extended) for s in self.point_blocks(points.shape[1])]
        values, slopes, wet, eta = (np.concatenate(part, axis=-1) for part in zip(*blocks))
        return FluidAtPoints(values[0], values[1], slopes[0], slopes[1], wet, eta)

    def _fluid_block(self, t: float, x, y, z, axes: int, extended: bool) -> tuple:
        """(values (2, 3, B), slopes (2, 3, 3, B), wet (B,), eta (B,)) of :meth:`fluid_at` at B points:
        [field (u, du), component i, (coordinate j,) point]."""
        a, w, k, b, _ = self._columns()
        phase, eta, eta_x, eta_z = self._surface_block(t, x, z)
        zeta = y - self.mean_level
        wet = self._wet(zeta, eta)
        keep = np.ones_like(wet) if extended else wet
        zs = self.stretched(zeta, eta)
        stretched = keep & (zs < 0.0)
        zs = np.where(stretched, zs, 0.0)
        parts = gw.kinematics_slopes_at_phase(*phase, zs[None, :], a, w, k, b, self.depth, self.gravity)
        n = x.size
        values = np.where(keep, np.array([np.sum(part, axis=0) for part in parts[:6]]), 0.0).reshape(2, 3, n)
        # the slopes at the linear coordinates (x, zeta', z); the z-slopes only in 3-D
        linear = np.zeros((2, 3, 3, n))
        for m, part in enumerate(parts[6:]):
            f, i, j = m // 9, (m // 3) % 3, m % 3
            if j < axes:
                linear[f, i, j] = np.where(keep, np.sum(part, axis=0), 0.0)
        dzs = np.where(stretched, self.stretch_slopes(zeta, eta, eta_x, eta_z), 0.0)   # (3, B)
        direct = np.array([1.0, 0.0, 1.0])[:axes, None]   # F_x, no y but through zeta', F_z
        slopes = np.zeros_like(linear)
        slopes[:, :, :axes] = linear[:, :, :axes] * direct + linear[:, :, 1:2] * dzs[None, None, :axes]
        return values, slopes, wet, eta

    def describe(self) -> dict:
        """What the sea is, for outputs: :attr:`info` and the components' count."""
        return {**self.info, "components": int(self.amplitude.size)}


def _water(scene: Scene) -> tuple[float, float, float]:
    env = scene.environment
    return env.water_depth, env.gravity, env.h_w


def regular_components(waves: Waves, depth: float, gravity: float, mean_level: float) -> WaveComponents:
    """The one component of a regular wave: a = H/2, omega = 2 pi / T."""
    omega = 2.0 * math.pi / waves.period
    k = float(wavenumber(omega, depth, gravity))
    info = {"kind": "regular", "height_m": waves.height, "period_s": waves.period,
            "wavelength_m": 2.0 * math.pi / k, "direction_deg": math.degrees(waves.direction),
            "stretching": waves.stretching}
    return WaveComponents(np.array([0.5 * waves.height]), np.array([omega]), np.array([k]),
                          np.array([waves.direction]), np.array([waves.phase]), depth, gravity, mean_level,
                          waves.stretching, info)


def irregular_components(waves: Waves, depth: float, gravity: float, mean_level: float) -> WaveComponents:
    """The N seeded components of an irregular sea over its band (module docstring, stage 2)."""
    n = waves.components
    lo, hi = waves.band
    edges = np.linspace(lo, hi, n + 1)
    d_omega = (hi - lo) / n
    rng = np.random.default_rng(waves.seed)
    omega = edges[:-1] + d_omega * rng.uniform(0.0, 1.0, n)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    if waves.spreading is None:
        direction = np.full(n, waves.direction)
    else:
        direction = waves.direction + spreading_angles(rng.uniform(0.0, 1.0, n), waves.spreading)
    m0 = band_moments(edges, waves.Hs, waves.Tp, waves.gamma)
    info = {"kind": "irregular", "spectrum": waves.spectrum, "Hs_m": waves.Hs, "Tp_s": waves.Tp,
            "gamma": waves.gamma, "spreading_s": waves.spreading, "seed": waves.seed,
            "band_rad_s": [lo, hi], "spacing_rad_s": d_omega, "Hs_components_m": 4.0 * math.sqrt(m0.sum()),
            "direction_deg": math.degrees(waves.direction), "stretching": waves.stretching}
    return WaveComponents(np.sqrt(2.0 * m0), omega, wavenumber(omega, depth, gravity), direction, phase,
                          depth, gravity, mean_level, waves.stretching, info)


def wave_components(scene: Scene) -> WaveComponents | None:
    """The components of the scene's sea state, or None without ``[environment.waves]``."""
    waves = scene.environment.waves
    if waves is None:
        return None
    build = regular_components if waves.kind == "regular" else irregular_components
    return build(waves, *_water(scene))


# --------------------------------------------------------------------------- Morison loads
@dataclasses.dataclass(frozen=True)
class MorisonLoad:
    """Morison loads per unit length at P points (N/m, each shape (3, P), x, y, z).

    ``drag`` on the relative normal velocity, ``inertia`` rho (1 + C_a) A du_n/dt (Froude-Krylov
    and the water's added mass on its own acceleration), ``tangential`` drag; the added mass of the
    riser's own acceleration, -rho C_a A (d2r/dt2)_n, belongs to the dynamics' mass matrix and is
    not here.
    """

    drag: np.ndarray
    inertia: np.ndarray
    tangential: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.drag + self.inertia + self.tangential


def _split(vector: np.ndarray, tangent: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(normal part, tangential part) of vectors (3, P) against unit tangents (3, P)."""
    along = np.sum(vector * tangent, axis=0)
    return vector - along * tangent, along * tangent


def morison_per_length(sea: WaveKinematics, tangent: np.ndarray, riser_velocity: np.ndarray, diameter,
                       C_Dn, C_Dt, C_a, rho: float) -> MorisonLoad:
    """Morison loads per unit length on a riser at the points of ``sea`` (REFERENCES.md):
    1/2 rho C_Dn D |u_n - v_n| (u_n - v_n) + rho (1 + C_a) (pi D^2 / 4) du_n/dt
    + 1/2 rho C_Dt pi D |u_t - v_t| (u_t - v_t).

    Parameters
    ----------
    sea : WaveKinematics at P points
    tangent : ndarray, shape (3, P), unit tangents of the riser
    riser_velocity : ndarray, shape (3, P), the riser's velocity (m/s)
    diameter, C_Dn, C_Dt, C_a : float or ndarray (P,): hydrodynamic diameter (m) and coefficients
    rho : water density (kg/m^3)
    """
    relative = sea.velocity - riser_velocity
    rel_n, rel_t = _split(relative, tangent)
    acc_n, _ = _split(sea.acceleration, tangent)
    speed_n = np.sqrt(np.sum(rel_n * rel_n, axis=0))
    speed_t = np.sqrt(np.sum(rel_t * rel_t, axis=0))
    area = 0.25 * math.pi * np.asarray(diameter) ** 2
    wet = sea.wet
    return MorisonLoad(drag=np.where(wet, 0.5 * rho * C_Dn * diameter * speed_n * rel_n, 0.0),
                       inertia=np.where(wet, rho * (1.0 + np.asarray(C_a)) * area * acc_n, 0.0),
                       tangential=np.where(wet, 0.5 * rho * C_Dt * math.pi * diameter * speed_t * rel_t, 0.0))
