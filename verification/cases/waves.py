"""Area ``waves``: the linear-wave model -- dispersion, kinematics, irregular seas, Morison loads.

Every case runs the code a scene's sea runs through: the dispersion solver
(:func:`solvers.dispersion.wavenumber`), the generated kinematics
(``generated/waves.py``, derived in :mod:`derivation.waves`), and the scene's
sea state read from TOML and built by :func:`analysis.wave_components`, its
kinematics and :func:`analysis.morison_per_length`.  References:
:mod:`verification.references.sea`.

* ``waves.dispersion.residual``: omega^2 = g k tanh(k h) at the solved k, over periods 1-30 s
  and depths 1-5000 m, to round-off; ``waves.dispersion.deep`` and ``.shallow``: the limits
  k = omega^2/g (k h >= 20) and the shallow-water series (omega^2 h/g <= 1e-3).
* ``waves.kinematics.symbolic``: each condition of :func:`derivation.waves.wave_checks`
  (Laplace, seabed, kinematic, dynamic and combined free-surface conditions; the combined one
  shown to fail without the dispersion relation), and each slope as written in the fields
  (:func:`derivation.waves.slope_checks`) the derivative.
* ``waves.kinematics.generated``: the generated functions at seeded random points and waves:
  divergence-free, no flow through the seabed, the combined free-surface condition, u = grad Phi
  and du/dt its time derivative, the generated slopes (``kinematics_slopes_at_phase``,
  ``elevation_at_phase``, of the phase's cosine and sine) the x-, zeta- and z-derivatives of the
  generated fields and their values those of ``kinematics`` and ``elevation`` -- every derivative
  by the complex step (exact to round-off, no difference quotient's truncation).
* ``waves.irregular.hs``, ``.welch``, ``.seed``: the synthesised JONSWAP sea's H_s = 4 sqrt(m0)
  against its components' within the sampling error over the random phases, its Welch spectrum
  against the expected one within the chi-square bounds and the expected one against JONSWAP,
  the same seed giving the same sea.
* ``waves.morison.<depth>.<stretching>.<part>``: the in-line force on a very stiff vertical
  cylinder (a rigid column fixed on the seabed) in a regular wave, the Morison load per length
  integrated over the wet column by Gauss-Legendre, against its closed form (inertia and drag
  separately; Wheeler and vertical stretching; intermediate and shallow water).
* ``waves.rao.rigid_body.<dof>.<sea>`` (:mod:`.waves_rao`): pure heave, pitch and roll RAO tables move
  the hang-off as the rigid-body formula says, in a regular wave and a JONSWAP sea.
* ``waves.time_domain.*`` (:mod:`.waves_time`): the wave loads of ``riser simulate`` -- the in-line
  force a rigid submerged riser carries to its ends against the closed form, and a calm sea giving
  the current-only run.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from scipy import signal, stats
from scipy.integrate import quad

import analysis
from analysis.waves import jonswap
from generated import waves as gw
from solvers.dispersion import dimensionless_root, wavenumber

from ..builders import sea as B
from ..references import sea as ref
from ..registry import Case, Measurement, register
from . import waves_rao

G = 9.80665
EPS = float(np.finfo(float).eps)

# --------------------------------------------------------------------------- dispersion
#: Periods (s) and depths (m) of the residual check: every sea a riser meets, from harbour chop
#: to long swell, from 1 m of water to the deepest fields.
PERIODS = np.linspace(1.0, 30.0, 59)
DEPTHS = np.geomspace(1.0, 5000.0, 41)
#: Tolerance on |omega^2 - g k tanh(k h)| / omega^2: the residual's own evaluation rounds g k
#: (1 ulp), tanh (NumPy's, within 1-2 ulps), their product (1 ulp) and omega^2 (1 ulp), about
#: 5 half-ulps = 2.5 eps; Newton stops within 4 ulps of the root, whose effect on the residual
#: is 4 eps times (1 + x (1 - tanh^2 x)/tanh x) <= 2 -> 8 eps; 16 eps covers both.
RESIDUAL_TOL = 16.0 * EPS


def _dispersion_residual() -> list[Measurement]:
    omega = 2.0 * math.pi / PERIODS[:, None]
    k = wavenumber(omega, DEPTHS[None, :], G)
    residual = np.abs(omega ** 2 - G * k * np.tanh(k * DEPTHS[None, :])) / omega ** 2
    i, j = np.unravel_index(np.argmax(residual), residual.shape)
    return [Measurement(float(residual.max()), 0.0, details={
        "worst_period_s": float(PERIODS[i]), "worst_depth_m": float(DEPTHS[j]),
        "kh_range": [float((k * DEPTHS).min()), float((k * DEPTHS).max())],
        "points": int(residual.size), "residual_in_eps": float(residual.max() / EPS)})]


def _dispersion_deep() -> list[Measurement]:
    y = np.geomspace(20.0, 1e6, 200)   # omega^2 h / g: tanh(y) rounds to 1 from y = 19.1 on
    x = dimensionless_root(y)
    deviation = np.abs(x / y - 1.0)
    return [Measurement(float(deviation.max()), 0.0, details={"y_range": [20.0, 1e6]})]


def _dispersion_shallow() -> list[Measurement]:
    y = np.geomspace(1e-12, 1e-3, 200)
    deviation = np.abs(dimensionless_root(y) / ref.shallow_root(y) - 1.0)
    leading = np.abs(dimensionless_root(y) / np.sqrt(y) - 1.0)
    return [Measurement(float(deviation.max()), 0.0, details={
        "y_range": [1e-12, 1e-3], "leading_order_deviation_max": float(leading.max()),
        "note": "against k = omega / sqrt(g h) alone the deviation is y/6 (the series' first term)"})]


# --------------------------------------------------------------------------- kinematics
def _symbolic_checks() -> list[Measurement]:
    from derivation.waves import slope_checks, wave_checks  # SymPy: imported only when the case runs
    return [Measurement(1.0 if c.vanishes else 0.0, 1.0 if c.expect_zero else 0.0, metric=f"{c.name}_vanishes",
                        details={"title": c.title, "with_dispersion": c.with_dispersion,
                                 "residual": c.as_record()["residual"]})
            for c in wave_checks() + slope_checks()]


#: Seeded random waves and points of the numeric kinematics check.
KINEMATICS_SEED = 20261224
KINEMATICS_POINTS = 400
#: Complex step (m, s): Im f(x + i h)/h = f'(x) + O(h^2 f'''), with h^2 k^2 ~ 1e-40 below round-off.
COMPLEX_STEP = 1e-20


def _random_waves(rng, n: int) -> dict:
    """n waves and points: depth 5-3000 m, period 2-25 s, any direction and phase, points in the
    water column -h <= zeta <= 0 within a wavelength, times within a period."""
    h = np.exp(rng.uniform(math.log(5.0), math.log(3000.0), n))
    T = rng.uniform(2.0, 25.0, n)
    omega = 2.0 * math.pi / T
    k = wavenumber(omega, h, G)
    wavelength = 2.0 * math.pi / k
    return {"a": rng.uniform(0.1, 5.0, n), "omega": omega, "k": k, "beta": rng.uniform(-math.pi, math.pi, n),
            "phase": rng.uniform(0, 2 * math.pi, n), "h": h, "x": rng.uniform(-1, 1, n) * wavelength,
            "z": rng.uniform(-1, 1, n) * wavelength, "zeta": -h * rng.uniform(0, 1, n) ** 2,
            "t": rng.uniform(0, 1, n) * T}


def _call(fn, p: dict, **shift):
    """A generated function at the points of ``p``, with complex shifts of some coordinates."""
    q = {name: p[name] + shift.get(name, 0.0) for name in ("x", "zeta", "z", "t")}
    if fn is gw.elevation:
        return fn(q["x"], q["z"], q["t"], p["a"], p["omega"], p["k"], p["beta"], p["phase"])
    return fn(q["x"], q["zeta"], q["z"], q["t"], p["a"], p["omega"], p["k"], p["beta"], p["phase"], p["h"], G)


def _d(fn, p: dict, coordinate: str, output: int | None = None) -> np.ndarray:
    """d fn / d coordinate by the complex step (one output of a tuple-valued fn)."""
    value = _call(fn, p, **{coordinate: 1j * COMPLEX_STEP})
    value = value[output] if output is not None else value
    return np.imag(value) / COMPLEX_STEP


def _kinematics_generated() -> list[Measurement]:
    p = _random_waves(np.random.default_rng(KINEMATICS_SEED), KINEMATICS_POINTS)
    kin = _call(gw.kinematics, p)
    speed_scale = p["a"] * p["omega"]               # |u| at the surface of a deep-water wave
    gradient_scale = speed_scale * p["k"]           # |du/dx| there
    divergence = sum(_d(gw.kinematics, p, c, i) for i, c in enumerate(("x", "zeta", "z")))
    grad_phi = [_d(gw.potential, p, c) for c in ("x", "zeta", "z")]
    rate = [_d(gw.kinematics, p, "t", i) for i in range(3)]
    surface = dict(p, zeta=np.zeros_like(p["zeta"]))
    bottom = dict(p, zeta=-p["h"])
    # Phi_tt + g Phi_zeta at zeta = 0, with Phi_t = -p_d/rho (the generated pressure)
    free_surface = -_d(gw.kinematics, surface, "t", 6) + G * _call(gw.kinematics, surface)[1]
    u_bottom = _call(gw.kinematics, bottom)[1]

    def worst(values, scale):
        return float(np.max(np.abs(values) / scale))

    out = [("divergence", worst(divergence, gradient_scale), "|div u| / (a omega k)"),
           ("seabed_flow", worst(u_bottom, speed_scale), "|u_y(zeta = -h)| / (a omega)"),
           ("free_surface", worst(free_surface, G * speed_scale * np.tanh(p["k"] * p["h"])),
            "|Phi_tt + g Phi_zeta| / (g a omega tanh kh) at zeta = 0"),
           ("velocity_is_grad_phi", max(worst(u - gp, speed_scale) for u, gp in zip(kin[:3], grad_phi)),
            "max |u - grad Phi| / (a omega)"),
           ("acceleration_is_du_dt", max(worst(du - r, speed_scale * p["omega"]) for du, r in zip(kin[3:6], rate)),
            "max |du/dt - d/dt u| / (a omega^2)"),
           *_slopes_generated(p, gradient_scale)]
    return [Measurement(value, 0.0, metric=name, details={"normalised_by": what, "points": KINEMATICS_POINTS,
                                                          "seed": KINEMATICS_SEED})
            for name, value, what in out]


def _slopes_generated(p: dict, gradient_scale: np.ndarray) -> list[tuple]:
    """(metric, value, normalisation) of the generated functions of the phase (``phase_terms``, then
    ``kinematics_slopes_at_phase`` and ``elevation_at_phase``) against the generated fields of the
    point: the 18 slopes against complex steps of ``kinematics`` (velocity's by a omega k,
    acceleration's by a omega^2 k), the values against ``kinematics``' (by a omega and a omega^2),
    eta_x, eta_z against complex steps of ``elevation`` (by a k)."""
    phase = gw.phase_terms(p["x"], p["z"], p["t"], p["a"], p["omega"], p["k"], p["beta"], p["phase"])
    slopes = gw.kinematics_slopes_at_phase(*phase, p["zeta"], p["a"], p["omega"], p["k"], p["beta"], p["h"], G)
    kin = _call(gw.kinematics, p)
    steps = [[_d(gw.kinematics, p, c, i) for c in ("x", "zeta", "z")] for i in range(6)]
    scales = [gradient_scale] * 3 + [gradient_scale * p["omega"]] * 3
    velocity = max(float(np.max(np.abs(slopes[6 + 3 * i + j] - steps[i][j]) / scales[i]))
                   for i in range(3) for j in range(3))
    acceleration = max(float(np.max(np.abs(slopes[6 + 3 * i + j] - steps[i][j]) / scales[i]))
                       for i in range(3, 6) for j in range(3))
    values = max(float(np.max(np.abs(slopes[i] - kin[i]) / (scales[i] / p["k"]))) for i in range(6))
    eta = gw.elevation_at_phase(*phase, p["a"], p["k"], p["beta"])
    eta_steps = [_d(gw.elevation, p, c) for c in ("x", "z")]
    elevation = max(float(np.max(np.abs(e - d) / (p["a"] * p["k"]))) for e, d in zip(eta[1:], eta_steps))
    eta_value = float(np.max(np.abs(eta[0] - _call(gw.elevation, p)) / p["a"]))
    return [("velocity_slopes_are_derivatives", velocity,
             "max |d u_i/d x_j (kinematics_slopes_at_phase) - complex step of kinematics| / (a omega k)"),
            ("acceleration_slopes_are_derivatives", acceleration,
             "max |d du_i/d x_j (kinematics_slopes_at_phase) - complex step of kinematics| / (a omega^2 k)"),
            ("phase_form_values_are_kinematics", values,
             "max |kinematics_slopes_at_phase's values - kinematics'| / (a omega, a omega^2)"),
            ("elevation_slopes_are_derivatives", elevation,
             "max |eta_x, eta_z (elevation_at_phase) - complex step of elevation| / (a k)"),
            ("phase_form_elevation_is_elevation", eta_value, "max |eta (elevation_at_phase) - elevation| / a")]


# --------------------------------------------------------------------------- irregular sea
#: The time series of the synthesised elevation at (0, 0): sampling rate (Hz; the band's top,
#: 3 omega_p = 0.3 Hz, is well below Nyquist's 1 Hz), length (s: 140 segments of 256 s at 50 %
#: overlap; ten times the 1/(d omega / 2 pi) = 4000 s after which the components decorrelate),
#: Welch's segment (samples: 1/256 Hz resolution, against the peak's width sigma omega_p/(2 pi)
#: = 0.007 Hz).
SAMPLE_RATE = 2.0
RECORD_SECONDS = 36_000.0
SEGMENT = 512
#: Probability that a correct synthesis leaves any compared Welch bin outside its bounds
#: (two-sided, Bonferroni over the bins): the chi-square quantiles are taken at this / (2 M).
WELCH_FALSE_ALARM = 0.01
#: Bins compared: where JONSWAP holds at least this share of its peak (the energetic range;
#: the tails' Welch estimates are dominated by the window's leakage from the peak).
WELCH_LEVEL = 0.1
#: The drawn frequencies' effect on the expected Welch spectrum: within this many standard deviations
#: (Gaussian tail 6e-5 per bin).
WELCH_JITTER_SIGMAS = 4.0
#: H_s: the synthesised variance's deviation from the components' m0 is within this many
#: standard deviations over the random phases (Gaussian tail 6e-5).
HS_SIGMAS = 4.0


@functools.lru_cache(maxsize=2)
def _synthesised(seed: int = B.SEA["seed"]):
    sea = B.sea_components(seed)
    t = np.arange(0.0, RECORD_SECONDS, 1.0 / SAMPLE_RATE)
    return sea, t, sea.elevation_series(t)


def _irregular_hs() -> list[Measurement]:
    sea, t, eta = _synthesised()
    m0 = float(np.sum(sea.amplitude ** 2) / 2.0)
    variance = float(np.mean(eta ** 2))
    std = ref.sample_variance_std(sea.amplitude, sea.omega, 1.0 / SAMPLE_RATE, t.size)
    hs, hs_ref = 4.0 * math.sqrt(variance), 4.0 * math.sqrt(m0)
    # Hs = 4 sqrt(var): a relative error e in the variance is e/2 in H_s
    hs_tol = HS_SIGMAS * 0.5 * std / m0 * hs_ref
    lo, hi = sea.info["band_rad_s"]
    s = B.SEA
    band_m0 = quad(jonswap, lo, hi, args=(s["Hs"], s["Tp"], s["gamma"]), limit=200, epsabs=0, epsrel=1e-13)[0]
    full_m0 = quad(jonswap, 1e-3, 200.0, args=(s["Hs"], s["Tp"], s["gamma"]), limit=400, epsabs=0,
                   epsrel=1e-13)[0]
    return [
        Measurement(hs, hs_ref, metric="Hs_synthesised_m", units="m", tolerance=hs_tol, details={
            "sampling_std_of_variance_m2": std, "record_s": RECORD_SECONDS, "sample_rate_Hz": SAMPLE_RATE,
            "tolerance_reason": f"{HS_SIGMAS:g} standard deviations of 4 sqrt(mean eta^2) over the random "
                                f"phases (verification.references.sea.sample_variance_std)", **sea.describe()}),
        Measurement(hs_ref, 4.0 * math.sqrt(band_m0), metric="Hs_components_m", units="m", relative=True,
                    tolerance=1e-10, details={
                        "tolerance_reason": "the components' m0 is the sum of Gauss-Legendre (8 points) bin "
                                            "integrals of JONSWAP, the reference its adaptive integral over the "
                                            "band (quad, epsrel 1e-13): 1e-10 of H_s is far above both errors"}),
        Measurement(band_m0 / full_m0, None, metric="band_share_of_m0", units="", sense="info", details={
            "m0_band_m2": band_m0, "m0_spectrum_m2": full_m0, "Hs_sq_over_16_m2": s["Hs"] ** 2 / 16.0,
            "note": "the default band [0.5, 3] omega_p leaves out the tail above 3 omega_p; JONSWAP's "
                    "A_gamma normalisation makes its m0 Hs^2/16 only approximately"}),
    ]


def _irregular_welch() -> list[Measurement]:
    sea, t, eta = _synthesised()
    f, estimate = signal.welch(eta, fs=SAMPLE_RATE, window="hann", nperseg=SEGMENT, noverlap=SEGMENT // 2,
                               detrend=False, scaling="density")
    s = B.SEA
    target = jonswap(2.0 * math.pi * np.maximum(f, 1e-9), s["Hs"], s["Tp"], s["gamma"]) * 2.0 * math.pi
    compared = target >= WELCH_LEVEL * target.max()
    fc = f[compared]
    expected = ref.welch_expectation(fc, sea.amplitude, sea.omega, SAMPLE_RATE, SEGMENT)
    lo, hi = sea.info["band_rad_s"]
    edges = np.linspace(lo, hi, sea.amplitude.size + 1)
    smoothed, jitter_std = ref.welch_jitter_moments(fc, edges, 0.5 * sea.amplitude ** 2, SAMPLE_RATE, SEGMENT)
    segments = (t.size - SEGMENT) // (SEGMENT // 2) + 1
    nu = ref.welch_dof(SEGMENT, segments)
    bins = int(compared.sum())
    tail = WELCH_FALSE_ALARM / (2.0 * bins)
    lower, upper = stats.chi2.ppf(tail, nu) / nu, stats.chi2.ppf(1.0 - tail, nu) / nu
    ratio = estimate[compared] / expected
    why = (f"chi-square bounds of Welch's estimate over its expectation: nu = {nu:.1f} equivalent degrees "
           f"of freedom ({segments} Hann segments, 50 % overlap), quantiles at {tail:.2g} and 1 - {tail:.2g} "
           f"(probability {WELCH_FALSE_ALARM:g} that any of the {bins} bins leaves them); the components' "
           f"fixed amplitudes make the estimate less variable than noise's, so the bounds are conservative")
    omega_c = 2 * math.pi * fc
    figure = {"kind": "line", "title": "Welch spectrum of the JONSWAP sea", "x_label": "omega [rad/s]",
              "y_label": "S (m^2 s/rad)", "series": [
                  {"label": "Welch estimate", "x": omega_c.tolist(), "y": (estimate[compared] / (2 * math.pi)).tolist(),
                   "role": "computed"},
                  {"label": "expected (components through the window)", "x": omega_c.tolist(),
                   "y": (expected / (2 * math.pi)).tolist(), "role": "reference"},
                  {"label": "JONSWAP", "x": omega_c.tolist(), "y": (target[compared] / (2 * math.pi)).tolist(),
                   "role": "reference"}]}
    common = {"bins": bins, "nu": nu, "segments": segments, "lower": lower, "upper": upper,
              "omega_range_rad_s": [float(omega_c.min()), float(omega_c.max())], "tolerance_reason": why,
              **sea.describe()}
    z = np.abs(expected - smoothed) / jitter_std
    return [
        Measurement(float(ratio.min()), lower, metric="welch_over_expected_min", sense="at_least", tolerance=0.0,
                    details={**common, "figures": [figure]}),
        Measurement(float(ratio.max()), upper, metric="welch_over_expected_max", sense="at_most", tolerance=0.0,
                    details=common),
        Measurement(float(z.max()), WELCH_JITTER_SIGMAS, metric="expected_jitter_deviation_in_std", sense="at_most",
                    tolerance=0.0, details={
                        "tolerance_reason": f"the expectation of the drawn lines against its mean over the "
                                            f"draws (JONSWAP's bin moments through the window), in standard "
                                            f"deviations of the draw (verification.references.sea."
                                            f"welch_jitter_moments): within {WELCH_JITTER_SIGMAS:g} in all "
                                            f"{bins} bins but with probability ~{bins * 6e-5:.0e} (Gaussian)",
                        "relative_deviation_max": float(np.max(np.abs(expected / smoothed - 1.0)))}),
        Measurement(float(np.max(np.abs(smoothed / target[compared] - 1.0))), None,
                    metric="window_smoothing_of_jonswap", sense="info", details={
                        "note": "JONSWAP's bin moments seen through the Hann window of 256 s, against JONSWAP: "
                                "the window's smoothing of the peak (deterministic, not a sampling error); "
                                "longer segments shrink it as their resolution squared",
                        "by_bin": (smoothed / target[compared] - 1.0).tolist()}),
        Measurement(float(np.max(np.abs(estimate[compared] / target[compared] - 1.0))), None,
                    metric="welch_over_jonswap_minus_1_max", sense="info",
                    details={"note": "the three factors above together: sampling over the phases, the draw of "
                                     "the frequencies, the window's smoothing"}),
    ]


def _irregular_seed() -> list[Measurement]:
    t = np.arange(0.0, 600.0, 0.5)
    first = B.sea_components.__wrapped__(B.SEA["seed"]).elevation_series(t)
    again = B.sea_components.__wrapped__(B.SEA["seed"]).elevation_series(t)
    other = B.sea_components.__wrapped__(B.SEA["seed"] + 1).elevation_series(t)
    return [Measurement(float(np.max(np.abs(first - again))), 0.0, metric="same_seed_max_difference_m", units="m"),
            Measurement(float(np.max(np.abs(first - other))), 0.5 * B.SEA["Hs"], metric="other_seed_max_difference_m",
                        units="m", sense="at_least", tolerance=0.0,
                        details={"tolerance_reason": "two independent seas of H_s = 4 m differ by more than "
                                                     "H_s/2 somewhere in 600 s (their difference has a standard "
                                                     "deviation of sqrt(2) H_s/4 = 1.4 m)"})]


# --------------------------------------------------------------------------- Morison
#: Gauss-Legendre points on each smooth piece of the wet column.
MORISON_POINTS = 48
#: Times (s) within one period at which the force is compared.
MORISON_TIMES = 24


def _column_force(sea, scene, t: float, stretching: str, points: int) -> dict:
    """The in-line (x) force (N) on the cylinder at time t: Morison per length integrated over the
    wet column by Gauss-Legendre on each piece where the integrand is smooth."""
    h, h_w = scene.environment.water_depth, scene.environment.h_w
    eta = float(sea.elevation(t, [0.0], [0.0])[0])
    pieces = [(-h, eta)] if stretching == "wheeler" or eta <= 0 else [(-h, 0.0), (0.0, eta)]
    nodes, weights = np.polynomial.legendre.leggauss(points)
    c = B.CYLINDER
    total = {"inertia": 0.0, "drag": 0.0}
    for lo, hi in pieces:
        zeta = 0.5 * (lo + hi) + 0.5 * (hi - lo) * nodes
        # a node a few ulps above the crest would count as dry; the column is wet up to eta
        zeta = np.minimum(zeta, eta)
        pts, tangent = B.cylinder_points(scene, h_w + zeta)
        load = analysis.morison_per_length(sea.kinematics(t, pts), tangent, np.zeros_like(pts), c["D"], c["C_D"],
                                           0.0, c["C_a"], c["rho"])
        total["inertia"] += 0.5 * (hi - lo) * float(load.inertia[0] @ weights)
        total["drag"] += 0.5 * (hi - lo) * float(load.drag[0] @ weights)
    return total


def _morison(depth: str, stretching: str, part: str) -> list[Measurement]:
    w = B.MORISON_WAVES[depth]
    scene = analysis.parse_scene(B.cylinder_text(w["h"], w["H"], w["T"], w["phase_deg"], stretching),
                                 "stiff_cylinder.toml")
    sea = analysis.wave_components(scene)
    times = np.linspace(0.0, w["T"], MORISON_TIMES, endpoint=False)
    c = B.CYLINDER
    exact = ref.morison_inline_force(times, H=w["H"], T=w["T"], k=float(sea.k[0]), h=w["h"], D=c["D"], C_D=c["C_D"],
                                     C_M=1.0 + c["C_a"], rho=c["rho"], phase=math.radians(w["phase_deg"]),
                                     stretching=stretching)[part]
    computed = np.array([_column_force(sea, scene, t, stretching, MORISON_POINTS)[part] for t in times])
    finer = np.array([_column_force(sea, scene, t, stretching, 2 * MORISON_POINTS)[part] for t in times])
    amplitude = float(np.max(np.abs(exact)))
    figure = {"kind": "line", "title": f"{part}, {depth} depth, {stretching}",
              "x_label": "t [s]", "y_label": "F [N]", "series": [
                  {"label": "integrated Morison load", "x": times.tolist(), "y": computed.tolist(), "role": "computed"},
                  {"label": "closed form", "x": times.tolist(), "y": exact.tolist(), "role": "reference"}]}
    return [Measurement(float(np.max(np.abs(computed - exact))) / amplitude, 0.0, details={
        "amplitude_N": amplitude, "kh": float(sea.k[0] * w["h"]), "wave": w, "times": MORISON_TIMES,
        "quadrature_points": MORISON_POINTS,
        "difference_to_twice_the_points": float(np.max(np.abs(computed - finer))) / amplitude,
        "figures": [figure], **sea.describe()})]


# --------------------------------------------------------------------------- registration
#: The cases other than Morison's: (name, variant, reference, metric, tolerance, tolerance reason, compute,
#: units).
SIMPLE_CASES = (
    ("dispersion.residual", "solvers.dispersion",
     "omega^2 = g k tanh(k h) (linear dispersion relation; REFERENCES.md)",
     "max |omega^2 - g k tanh(k h)| / omega^2", RESIDUAL_TOL,
     "round-off: the residual's own evaluation and Newton's stopping rule (RESIDUAL_TOL's comment: 16 eps)",
     _dispersion_residual, ""),
    ("dispersion.deep", "solvers.dispersion",
     "deep-water limit k = omega^2 / g (tanh(k h) = 1 to round-off for k h > 19.1)",
     "max |k h / (omega^2 h / g) - 1| for omega^2 h / g in [20, 1e6]", 4 * EPS,
     "x tanh x = y with tanh x = 1 in double precision: x = y up to Newton's stopping rule (a few ulps)",
     _dispersion_deep, ""),
    ("dispersion.shallow", "solvers.dispersion",
     "shallow-water series x^2 = y (1 + y/3 + 4y^2/45 + 16y^3/945) (verification.references.sea.shallow_root)",
     "max |k / k_series - 1| for omega^2 h / g in [1e-12, 1e-3]", 3e-14,
     "the series' first omitted term, (163/14175) y^4 = 1.2e-14 at y = 1e-3, plus round-off of the root and "
     "the series (a few eps)", _dispersion_shallow, ""),
    ("kinematics.symbolic", "derivation.waves",
     "linear wave theory: Laplace, seabed, kinematic and dynamic free-surface conditions (each must vanish; "
     "the combined one must not without the dispersion relation); each slope written in the fields minus "
     "the derivative (must vanish)",
     "residual vanishes (1) or not (0)", 0.0, "a symbolic identity holds or it does not", _symbolic_checks, ""),
    ("kinematics.generated", "generated.waves",
     "0: div u, the seabed's u_y, Phi_tt + g Phi_zeta at the surface, u - grad Phi, du/dt - d/dt u, the "
     "generated slopes of u, du/dt and eta minus the derivatives of the generated fields "
     "(complex-step derivatives of the generated functions)",
     "max over 400 seeded points of the normalised residual", 1e-12,
     "each residual is a sum of a few terms of size 1 (normalised) evaluated in double precision with k from "
     "the dispersion solver (round-off ~1e-15); 1e-12 is round-off with a margin, and far below any error of "
     "the form (a missing term is O(1))", _kinematics_generated, ""),
    ("irregular.hs", "analysis.waves",
     "H_s = 4 sqrt(m0) of the components (synthesised), the band's m0 of JONSWAP (components)",
     "H_s", 0.0, "per measurement (details.tolerance_reason)", _irregular_hs, "m"),
    ("irregular.welch", "analysis.waves",
     "the expected Welch spectrum of the components (verification.references.sea) and JONSWAP "
     "(DNV-RP-C205 3.5.5)", "Welch estimate / expected", 0.0, "chi-square bounds (details.tolerance_reason)",
     _irregular_welch, ""),
    ("irregular.seed", "analysis.waves", "the same seed gives the same sea; another seed another sea",
     "max |eta_1 - eta_2| over 600 s", 0.0, "the same seed must give the same bytes", _irregular_seed, "m"),
)


def register_cases() -> None:
    for name, variant, reference, metric, tolerance, reason, compute, units in SIMPLE_CASES:
        register(Case(name=f"waves.{name}", area="waves", variant=variant, reference=reference, metric=metric,
                      tolerance=tolerance, tolerance_reason=reason, compute=compute, units=units))
    for depth in B.MORISON_WAVES:
        for stretching in ("wheeler", "vertical"):
            for part in ("inertia", "drag"):
                register(Case(
                    name=f"waves.morison.{depth}.{stretching}.{part}", area="waves", variant="analysis.waves",
                    reference=f"closed-form in-line {part} force on a rigid vertical cylinder in a regular wave "
                              f"(Sarpkaya & Isaacson 1981 ch. 5), {stretching} stretching "
                              f"(verification.references.sea.morison_inline_force)",
                    metric="max |F - F_closed| / max |F_closed| over a period", tolerance=1e-10,
                    tolerance_reason="Gauss-Legendre (48 points) on integrands analytic on each piece of the "
                                     "column (exponentials in zeta, k h <= 4): the quadrature error is below "
                                     "1e-13 (details: the difference to 96 points); 1e-10 leaves room for the "
                                     "round-off of summing 48 loads",
                    compute=functools.partial(_morison, depth, stretching, part)))
    waves_rao.register_cases()
    from . import waves_time
    waves_time.register_cases()
    from . import waves_linear
    waves_linear.register_cases()


register_cases()
