"""The linear-wave model: derivation and generated code, dispersion, spectra, scene keys, kinematics,
Morison loads, and the references of the waves cases (a second way to each)."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st
from scipy import signal
from scipy.integrate import quad

import analysis
from analysis import waves as aw
from derivation import wave_codegen, waves as dw
from derivation.generated_tree import check_waves
from generated import waves as gw
from solvers import dispersion as disp
from verification.builders import sea as B
from verification.references import sea as ref

ROOT = Path(__file__).resolve().parents[1]
G = 9.80665
EPS = np.finfo(float).eps


# --------------------------------------------------------------------------- derivation and generated code
def test_every_wave_condition_is_decided_as_expected():
    checks = dw.wave_checks()
    assert {c.name for c in checks} >= {"laplace", "seabed", "kinematic_surface", "dynamic_surface",
                                        "free_surface", "free_surface_needs_dispersion", "depth_factor"}
    assert all(c.agrees for c in checks), [c.name for c in checks if not c.agrees]
    # the control must be a residual that does not vanish: the check can fail
    assert not next(c for c in checks if c.name == "free_surface_needs_dispersion").vanishes


def test_a_wrong_potential_fails_the_free_surface_check():
    """A potential with sinh in place of cosh (the wrong depth dependence) breaks the seabed condition."""
    wrong = dw.g * dw.a / dw.omega * sp.sinh(dw.k * (dw.zeta + dw.h)) / sp.cosh(dw.k * dw.h) * sp.sin(dw.wave_phase())
    assert not dw._vanishes(sp.diff(wrong, dw.zeta).subs(dw.zeta, -dw.h), False)


def test_generated_waves_module_is_fresh_and_byte_reproducible():
    assert check_waves(ROOT / "generated") == []
    assert wave_codegen.generate_waves_source() == wave_codegen.generate_waves_source()


def test_wave_generation_does_not_depend_on_the_hash_seed():
    code = "from derivation.wave_codegen import generate_waves_source as g; import sys; sys.stdout.write(g())"
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT,
                           env={"PYTHONHASHSEED": seed, "PYTHONPATH": str(ROOT), "PATH": ""}).stdout
            for seed in ("0", "12345")}
    assert len(outs) == 1


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_generated_kinematics_equal_the_derived_expressions(seed):
    rng = np.random.default_rng(seed)
    h = rng.uniform(5.0, 500.0)
    omega = rng.uniform(0.3, 3.0)
    args = dict(x=rng.uniform(-100, 100), zeta=-h * rng.uniform(), z=rng.uniform(-100, 100), t=rng.uniform(0, 30),
                a=rng.uniform(0.1, 5), omega=omega, k=float(disp.wavenumber(omega, h, G)),
                beta=rng.uniform(-3, 3), phase=rng.uniform(0, 6), h=h, g=G)
    fields = dw.wave_fields()
    symbols = [getattr(dw, name) for name in args]
    exprs = [*fields.velocity, *fields.acceleration, fields.pressure_over_rho]
    expected = sp.lambdify(symbols, exprs, "numpy")(*args.values())
    got = gw.kinematics(*args.values())
    scale = args["a"] * max(omega ** 2, omega, G)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-13 * scale)


def test_every_slope_written_in_the_fields_is_the_derivative():
    checks = dw.slope_checks()
    assert len(checks) == 18 and all(c.expect_zero and c.vanishes for c in checks), \
        [c.name for c in checks if not c.vanishes]


def test_a_wrong_slope_fails_its_check():
    """The control: d u_x/dz written as d u_x/dx's multiple (cos beta for sin beta) does not vanish."""
    fields = dw.wave_fields()
    values = dict(zip(dw.FIELD_SYMBOLS, (*fields.velocity, *fields.acceleration)))
    wrong = dw.slopes_in_fields().velocity[0][0].xreplace(values)
    assert not dw._vanishes(wrong - dw.wave_slopes(fields).velocity[0][2], False)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_generated_slopes_equal_the_derived_derivatives_and_the_values_those_of_the_kinematics(seed):
    rng = np.random.default_rng(seed)
    h = rng.uniform(5.0, 500.0)
    n = 5
    omega = rng.uniform(0.3, 3.0, n)
    args = dict(x=rng.uniform(-100, 100, n), zeta=-h * rng.uniform(size=n), z=rng.uniform(-100, 100, n),
                t=rng.uniform(0, 30), a=rng.uniform(0.1, 5, n), omega=omega, k=disp.wavenumber(omega, h, G),
                beta=rng.uniform(-3, 3, n), phase=rng.uniform(0, 6, n), h=h, g=G)
    symbols = [getattr(dw, name) for name in args]
    slopes = dw.wave_slopes()
    exprs = [e for row in (*slopes.velocity, *slopes.acceleration) for e in row]
    expected = sp.lambdify(symbols, exprs, "numpy")(*args.values())
    surface = [args[name] for name in ("x", "z", "t", "a", "omega", "k", "beta", "phase")]
    phase = gw.phase_terms(*surface)
    at_phase = (*phase, args["zeta"], args["a"], omega, args["k"], args["beta"], h, G)
    got = gw.kinematics_slopes_at_phase(*at_phase)
    # |slope| <= g a k^2 / omega (velocity) and g a k^2 (acceleration): the fields' coefficients times k
    # (cosh and sinh ratios <= 1 in the water); the two forms round differently (the derived one has
    # (1 + E) - 2 E), a few 1e-16 of that scale: 1e-13 of it and 1e-12 relative is round-off with a margin
    scale = np.max(G * args["a"] * args["k"] ** 2 * np.maximum(1.0 / omega, 1.0))
    np.testing.assert_allclose(got[6:], expected, rtol=1e-12, atol=1e-13 * scale)
    values = gw.kinematics_at_phase(*at_phase)
    assert all(np.array_equal(a, b) for a, b in zip(got[:6], values[:6]))   # bit for bit: the same code
    # the phase form against the generated kinematics of (x, zeta, z, t): the same fields printed two ways
    field_scale = np.max(args["a"] * np.maximum(omega ** 2, omega) * max(1.0, G))
    np.testing.assert_allclose(values, gw.kinematics(*args.values()), rtol=1e-12, atol=1e-13 * field_scale)
    eta = gw.elevation_at_phase(*phase, args["a"], args["k"], args["beta"])
    # |eta| <= a, |eta_x|, |eta_z| <= a k: the same expressions printed two ways, round-off of that scale
    np.testing.assert_allclose(eta[0], gw.elevation(*surface), rtol=1e-12, atol=1e-13 * np.max(args["a"]))
    np.testing.assert_allclose(eta[1:], sp.lambdify([dw.x, dw.z, dw.t, dw.a, dw.omega, dw.k, dw.beta, dw.phase],
                                                    list(slopes.elevation), "numpy")(*surface),
                               rtol=1e-12, atol=1e-13 * np.max(args["a"] * args["k"]))


def test_the_phase_form_refuses_what_depends_on_the_point_otherwise():
    assert dw.phase_form(dw.elevation()) == dw.a * dw.COS_THETA
    with pytest.raises(ValueError, match="remain"):
        dw.phase_form(dw.elevation() + dw.x)


def test_deep_water_kinematics_do_not_overflow():
    """k h = 3000 (a 2 s wave in 3000 m): cosh(k h) overflows a float, the generated form does not."""
    omega = 2 * math.pi / 2.0
    k = float(disp.wavenumber(omega, 3000.0, G))
    assert k * 3000.0 > 2000
    values = gw.kinematics(0.0, np.array([0.0, -1.0, -3000.0]), 0.0, 0.3, 1.0, omega, k, 0.0, 0.0, 3000.0, G)
    assert all(np.all(np.isfinite(v)) for v in values)
    # at the surface of a deep-water wave |u| = a omega
    assert math.isclose(math.hypot(values[0][0], values[1][0]), omega, rel_tol=1e-12)


# --------------------------------------------------------------------------- dispersion
@settings(max_examples=200, deadline=None)
@given(y=st.floats(1e-12, 1e8))
def test_dispersion_root_to_round_off(y):
    x, iterations = disp.dimensionless_root(np.array([y]), return_iterations=True)
    assert abs(x[0] * math.tanh(x[0]) - y) <= 8 * EPS * y
    assert iterations <= 4


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_dispersion_refuses_what_has_no_root(bad):
    with pytest.raises(ValueError, match="finite and positive"):
        disp.dimensionless_root(bad)


def test_dispersion_limits():
    omega = np.array([0.5, 1.0, 2.0])
    assert np.allclose(disp.wavenumber(omega, 1e5, G), disp.deep_water_wavenumber(omega, G), rtol=4 * EPS)
    ratio = disp.wavenumber(omega, 1e-3, G) / disp.shallow_water_wavenumber(omega, 1e-3, G)
    assert np.all(np.abs(ratio - 1) < (omega ** 2 * 1e-3 / G) / 6 * 1.01)   # x = sqrt(y) (1 + y/6 + ...)


def test_shallow_series_coefficients_are_those_of_the_inverted_series():
    x, y, u = sp.symbols("x y u", positive=True)
    tanh_series = sp.expand(sp.series(x * sp.tanh(x), x, 0, 12).removeO().subs(x, sp.sqrt(u)))
    c = sp.symbols("c1:4")
    trial = y * (1 + c[0] * y + c[1] * y ** 2 + c[2] * y ** 3)
    residual = sp.expand(tanh_series.subs(u, trial) - y)
    solution = sp.solve([residual.coeff(y, n) for n in range(2, 5)], c, dict=True)[0]
    assert [float(solution[ci]) for ci in c] == pytest.approx(ref.SHALLOW_COEFFICIENTS[1:], rel=1e-15)


def test_fenton_guess_is_within_its_stated_error():
    y = np.geomspace(1e-8, 1e3, 500)
    assert np.max(np.abs(disp.fenton_guess(y) / disp.dimensionless_root(y) - 1)) < 0.017


# --------------------------------------------------------------------------- spectra and spreading
@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_m0_is_hs_squared_over_16_to_its_normalisation(gamma):
    """DNV's A_gamma = 1 - 0.287 ln gamma keeps m0 within a few per cent of Hs^2/16 over gamma in [1, 7]."""
    m0 = quad(aw.jonswap, 0.05, 50.0, args=(4.0, 10.0, gamma), limit=400)[0]
    assert m0 == pytest.approx(1.0, rel=0.03)
    assert aw.jonswap(2 * math.pi / 10.0, 4.0, 10.0, gamma) > aw.jonswap(2 * math.pi / 10.0 * 1.05, 4.0, 10.0, gamma)


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    w = np.linspace(0.3, 3.0, 50)
    wp = 2 * math.pi / 8.0
    pm = 5 / 16 * 9.0 * wp ** 4 * w ** -5 * np.exp(-1.25 * (w / wp) ** -4)
    np.testing.assert_allclose(aw.jonswap(w, 3.0, 8.0, 1.0), pm, rtol=1e-14)


def test_band_moments_integrate_the_spectrum():
    edges = np.linspace(0.3, 2.0, 41)
    moments = aw.band_moments(edges, 4.0, 10.0, 3.3)
    expected = [quad(aw.jonswap, lo, hi, args=(4.0, 10.0, 3.3), epsabs=0, epsrel=1e-13)[0]
                for lo, hi in zip(edges[:-1], edges[1:])]
    np.testing.assert_allclose(moments, expected, rtol=1e-9)


@pytest.mark.parametrize("s", [1.0, 4.0, 15.0])
def test_cos2s_spreading_is_normalised_and_sampled_with_its_mean_cosine(s):
    assert quad(lambda th: float(aw.spreading_density(th, s)), -math.pi, math.pi)[0] == pytest.approx(1.0, rel=1e-10)
    angles = aw.spreading_angles(np.random.default_rng(7).uniform(size=20000), s)
    mean_cos = s / (s + 1.0)   # E[cos theta] of cos-2s: integral of cos theta D(theta)
    assert quad(lambda th: math.cos(th) * float(aw.spreading_density(th, s)), -math.pi, math.pi)[0] == \
        pytest.approx(mean_cos, rel=1e-10)
    # sampling error of a mean of 20000 cosines: std(cos theta)/sqrt(n) <= 1/sqrt(n) = 0.007
    assert abs(np.mean(np.cos(angles)) - mean_cos) < 5 / math.sqrt(20000)


# --------------------------------------------------------------------------- scene keys
def _scene(waves: str, depth: float = 100.0, medium: str = "") -> str:
    env = f'medium = "air"' if medium else f"water_depth = {depth}"
    return f"""
[riser]
name = "w"
[[segments]]
length = 120.0
EA = 1e9
EI = 1e7
outer_diameter = 0.5
mass_per_length = 100.0
[environment]
{env}
[environment.waves]
{waves}
""" + B.fixed_ends_text(110.0)


def test_regular_and_irregular_seas_are_read():
    regular = analysis.parse_scene(_scene("height = 6.0\nperiod = 10.0\nphase_deg = 90.0\ndirection_deg = 30.0"))
    w = regular.environment.waves
    assert (w.kind, w.height, w.period, w.phase, w.direction) == ("regular", 6.0, 10.0, math.pi / 2, math.radians(30))
    irregular = analysis.parse_scene(_scene('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 3'))
    w = irregular.environment.waves
    wp = 2 * math.pi / 10.0
    assert (w.kind, w.gamma, w.components, w.band, w.spreading) == ("irregular", 3.3, 200, (0.5 * wp, 3 * wp), None)


@pytest.mark.parametrize("waves, key, words", [
    ("period = 10.0", "environment.waves.height", "missing"),
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0', "environment.waves.seed", "missing"),
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 1\nheight = 2.0', "environment.waves.height", "not used"),
    ("height = 2.0\nperiod = 8.0\nseed = 1", "environment.waves.seed", "not used by a regular wave"),
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 1\ngamma = 9.0', "environment.waves.gamma", "[1, 7]"),
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 1\nband = [1.0, 2.0]', "environment.waves.band", "omega_p"),
    ('spectrum = "pm"\nHs = 4.0\nTp = 10.0\nseed = 1', "environment.waves.spectrum", "jonswap"),
    ("height = 25.0\nperiod = 10.0", "environment.waves.height", "Miche"),

    ('spectrum = "jonswap"\nHs = 12.0\nTp = 6.0\nseed = 1', "environment.waves.Hs", "Miche"),
    ("height = 2.0\nperiod = -8.0", "environment.waves.period", "positive"),
    ('height = 2.0\nperiod = 8.0\nstretching = "wheel"', "environment.waves.stretching", "wheeler"),
    # NumPy's default_rng refuses a negative seed, in words naming no key
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = -1', "environment.waves.seed", "an integer >= 0, got -1"),
    # a typo's hundred million components would not fit in memory with their kinematics
    ('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 1\ncomponents = 100000000', "environment.waves.components",
     "at most 100000"),
])
def test_bad_waves_are_one_line_errors_naming_the_key(waves, key, words):
    with pytest.raises(analysis.SceneError) as err:
        analysis.parse_scene(_scene(waves), "w.toml")
    message = str(err.value)
    assert "\n" not in message and f"w.toml: {key}:" in message and words in message


def test_a_wave_higher_than_the_water_is_deep_asks_after_the_depths_unit():
    """In 1.5 m of water (a depth in km) a 6 m wave breaks; a 25 m wave in 100 m does too, the depth
    above suspicion."""
    with pytest.raises(analysis.SceneError) as err:
        analysis.parse_scene(_scene("height = 6.0\nperiod = 10.0", depth=1.5), "w.toml")
    assert str(err.value).endswith("; the wave is higher than the water is deep: is environment.water_depth = 1.5 "
                                   "in metres?") and "w.toml: environment.waves.height: the wave breaks" in str(err.value)
    with pytest.raises(analysis.SceneError) as err:
        analysis.parse_scene(_scene("height = 25.0\nperiod = 10.0"), "w.toml")
    assert "Miche" in str(err.value) and "in metres" not in str(err.value)


def test_waves_are_refused_in_air():
    with pytest.raises(analysis.SceneError, match="environment.waves: not used in air"):
        analysis.parse_scene(_scene("height = 1.0\nperiod = 8.0", medium="air"))


def test_miche_limit_is_the_breaking_height():
    limit, k, wavelength = aw.miche_height(10.0, 100.0, G)
    assert limit == pytest.approx(0.142 * math.tanh(k * 100.0) * wavelength, rel=1e-15)
    analysis.parse_scene(_scene(f"height = {0.999 * limit}\nperiod = 10.0"))
    with pytest.raises(analysis.SceneError, match="Miche"):
        analysis.parse_scene(_scene(f"height = {1.001 * limit}\nperiod = 10.0"))


# --------------------------------------------------------------------------- components and kinematics
def test_the_same_seed_gives_the_same_components_and_the_components_their_band():
    text = _scene('spectrum = "jonswap"\nHs = 4.0\nTp = 10.0\nseed = 11\nspreading = 6.0\ncomponents = 64')
    first = analysis.wave_components(analysis.parse_scene(text))
    again = analysis.wave_components(analysis.parse_scene(text))
    other = analysis.wave_components(analysis.parse_scene(text.replace("seed = 11", "seed = 12")))
    for name in ("amplitude", "omega", "k", "direction", "phase"):
        assert np.array_equal(getattr(first, name), getattr(again, name))
    assert not np.array_equal(first.phase, other.phase)
    lo, hi = first.info["band_rad_s"]
    edges = np.linspace(lo, hi, 65)
    assert np.all((first.omega >= edges[:-1]) & (first.omega < edges[1:]))   # one per bin
    assert first.describe()["components"] == 64
    assert 4 * math.sqrt(np.sum(first.amplitude ** 2) / 2) == pytest.approx(first.info["Hs_components_m"])


@settings(max_examples=40, deadline=None)
@given(t=st.floats(0.0, 100.0), stretching=st.sampled_from(["wheeler", "vertical"]))
def test_stretched_kinematics_at_the_surface_and_above_it(t, stretching):
    scene = analysis.parse_scene(B.cylinder_text(50.0, 4.0, 9.0, 0.0, stretching))
    sea = analysis.wave_components(scene)
    h_w = scene.environment.h_w
    eta = float(sea.elevation(t, [0.0], [0.0])[0])
    points = np.array([[0.0] * 4, [h_w + eta, h_w + eta + 0.01, h_w - 50.0, h_w + min(eta, 0.0) - 1.0], [0.0] * 4])
    kin = sea.kinematics(t, points)
    assert list(kin.wet) == [True, False, True, True]
    assert np.all(kin.velocity[:, 1] == 0) and kin.pressure_over_rho[1] == 0
    at_mean = gw.kinematics(0.0, 0.0, 0.0, t, sea.amplitude[0], sea.omega[0], sea.k[0], 0.0, 0.0, 50.0, G)
    if stretching == "wheeler" or eta >= 0:
        # Wheeler: the surface takes the mean level's kinematics; vertical: held from the mean level up
        np.testing.assert_allclose(kin.velocity[:, 0], [at_mean[0], at_mean[1], at_mean[2]], atol=1e-12)
    assert abs(kin.velocity[1, 2]) < 1e-12   # the seabed: no vertical flow


# --------------------------------------------------------------------------- Morison loads
@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_morison_load_parts(seed):
    rng = np.random.default_rng(seed)
    n = 6
    tangent = rng.normal(size=(3, n))
    tangent /= np.linalg.norm(tangent, axis=0)
    sea = aw.WaveKinematics(velocity=rng.normal(size=(3, n)), acceleration=rng.normal(size=(3, n)),
                            pressure_over_rho=rng.normal(size=n), eta=np.zeros(n), wet=rng.uniform(size=n) < 0.7)
    riser = rng.normal(size=(3, n))
    load = aw.morison_per_length(sea, tangent, riser, 0.8, 1.1, 0.02, 1.0, 1025.0)
    dry = ~sea.wet
    assert np.all(load.total[:, dry] == 0)
    # drag and inertia are normal to the axis, tangential drag along it
    assert np.allclose(np.sum(load.drag * tangent, axis=0), 0, atol=1e-9)
    assert np.allclose(np.sum(load.inertia * tangent, axis=0), 0, atol=1e-9)
    assert np.allclose(np.linalg.norm(np.cross(load.tangential.T, tangent.T), axis=1), 0, atol=1e-9)
    # drag opposes the relative velocity's normal part, with the quadratic law's magnitude
    rel = sea.velocity - riser
    rel_n = rel - np.sum(rel * tangent, axis=0) * tangent
    wet = sea.wet
    np.testing.assert_allclose(np.linalg.norm(load.drag[:, wet], axis=0),
                               0.5 * 1025.0 * 1.1 * 0.8 * np.linalg.norm(rel_n[:, wet], axis=0) ** 2, rtol=1e-12)


# --------------------------------------------------------------------------- references of the cases
def test_vertical_and_wheeler_closed_forms_agree_at_a_zero_crossing():
    """eta = 0: both stretchings integrate the linear column -h..0 (theta = pi/2: cos theta = 0)."""
    k = float(disp.wavenumber(2 * math.pi / 10.0, 100.0, G))
    omega = 2 * math.pi / 10.0
    t = math.pi / 2 / omega  # theta = -pi/2
    kw = dict(H=6.0, T=10.0, k=k, h=100.0, D=1.0, C_D=1.2, C_M=2.0, rho=1025.0)
    forms = [ref.morison_inline_force(t, stretching=s, **kw)["inertia"] for s in ("wheeler", "vertical", "linear")]
    assert forms[0] == pytest.approx(forms[1], rel=1e-13) and forms[1] == pytest.approx(forms[2], rel=1e-13)
    # classical amplitude rho C_M A (2 pi^2 H / T^2) / k at theta = -pi/2
    assert abs(forms[2]) == pytest.approx(1025.0 * 2.0 * math.pi / 4 * 2 * math.pi ** 2 * 6.0 / 100.0 / k, rel=1e-12)


def test_sample_variance_std_matches_monte_carlo_over_the_phases():
    rng = np.random.default_rng(5)
    a, w = rng.uniform(0.2, 1.0, 12), np.sort(rng.uniform(0.4, 1.2, 12))
    dt, m = 0.5, 400
    t = np.arange(m) * dt
    variances = [np.mean(np.sum(a[:, None] * np.cos(w[:, None] * t + rng.uniform(0, 2 * math.pi, (12, 1))), 0) ** 2)
                 for _ in range(3000)]
    # 3000 draws: the sample standard deviation is within ~3 x 1/sqrt(2 x 3000) = 4 % of the true one
    assert np.std(variances) == pytest.approx(ref.sample_variance_std(a, w, dt, m), rel=0.05)
    assert np.mean(variances) == pytest.approx(np.sum(a ** 2) / 2, rel=0.02)


def test_hann_transform_and_welch_expectation_against_direct_sums():
    fs, L = 2.0, 128
    nu = np.array([0.0, 0.013, 0.1, 0.25])
    direct = [np.sum(ref.hann(L) * np.exp(-2j * math.pi * v * np.arange(L) / fs)) for v in nu]
    np.testing.assert_allclose(ref.hann_transform(nu, fs, L), direct, atol=1e-11)
    # the expectation over phases against the mean of Welch estimates over random phases
    rng = np.random.default_rng(9)
    a, w = np.array([1.0, 0.6]), np.array([0.7, 1.9])
    t = np.arange(L * 8) / fs
    f = np.fft.rfftfreq(L, 1 / fs)
    mean = np.mean([signal.welch(np.sum(a[:, None] * np.cos(w[:, None] * t + rng.uniform(0, 6.3, (2, 1))), 0),
                                 fs=fs, nperseg=L, detrend=False)[1] for _ in range(400)], axis=0)
    expected = ref.welch_expectation(f, a, w, fs, L)
    big = expected > 1e-3 * expected.max()
    np.testing.assert_allclose(mean[big], expected[big], rtol=0.1)   # 400 draws: ~5 % scatter where it matters


def test_welch_dof_against_white_noise():
    rng = np.random.default_rng(2)
    L, segments = 128, 40
    ratios = []
    for _ in range(150):
        x = rng.standard_normal(L // 2 * (segments + 1))
        ratios.append(signal.welch(x, fs=1.0, nperseg=L, detrend=False)[1][5:60] / 2.0)
    # 150 x 55 correlated estimates: their variance within 10 % of 2/nu
    assert np.var(np.array(ratios)) == pytest.approx(2.0 / ref.welch_dof(L, segments), rel=0.1)
