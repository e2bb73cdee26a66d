"""The harmonic response of a linear problem (solvers.modes.harmonic_response) and the linear wave response
of a scene (analysis.wave_response), with the record shape of the case waves.linear_response.

Tolerances (each also beside its assert):

* the pinned tensioned beam against its sine series: 1e-9 relative.  The collocation is converged
  to round-off at degree 24 for this smooth load; what is left is the model's extensibility,
  e0 = T0/EA = 2e-11 (measured 2e-11 at omega = 0 and 5, 9e-12 at 30); the series is summed to
  j = 4000 (its tail ~ j^-4: 1e-15).
* omega = 0 against the nonlinear statics under the same load: 1e-5.  The statics keep the
  stretching of the deflected beam, Delta T ~ EA y'^2 / 2 = 1e-4 N on T0 = 20 N, a relative change
  of the deflection of ~5e-6 (measured 1.6e-6), solved to 1e-10.
* linearity in the wave height and the two variants' eigenvalues: round-off (1e-10).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import analysis
import generated.dynamic2d as d2
import generated.static2d as s2
from analysis.linearise import linear_problem
from examples import SCENES
from solvers import modes as md
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state
from verification.builders import pipes as C


def _beam(T0: float = 20.0, q: float = 1e-3, **overrides):
    """(problem, forcing g, parameters) of the unit pinned-pinned beam under a uniform load q along xi."""
    p = C.base_params(d2, **overrides)
    problem = C.straight_problem(d2, ("pinned", "pinned"), T0, p)
    w0 = problem.static[0]
    base = {**d2.PARAM_DEFAULTS, **p}

    def g(s):
        return d2.rhs(s, w0(s), {**base, "F_H_xi": q}) - d2.rhs(s, w0(s), base)

    return problem, g, p


def sine_series(s: np.ndarray, omega: float, T0: float, q: float, terms: int = 4000) -> np.ndarray:
    """y(s) of EI y'''' - T0 y'' - m omega^2 y = q on 0 <= s <= 1, pinned (EI = m = 1): the sum over
    odd j of 4 q / (j pi) sin(j pi s) / (T0 k^2 + k^4 - omega^2), k = j pi."""
    j = np.arange(1, terms, 2)
    k = j * math.pi
    coefficient = 4.0 * q / (j * math.pi) / (T0 * k ** 2 + k ** 4 - omega ** 2)
    return coefficient @ np.sin(np.outer(k, s))


@pytest.mark.parametrize("omega", [0.0, 5.0, 30.0])
def test_pinned_tensioned_beam_against_its_sine_series(omega):
    # omega = 30 lies between the 2nd (~ 23.4) and 3rd (~ 49) natural frequencies: the response changes sign
    problem, g, _ = _beam()
    r = md.harmonic_response(problem, omega, [g], n=24)
    s = np.linspace(0.0, 1.0, 41)
    dx, dy = r.displacement(s)
    exact = sine_series(s, omega, 20.0, 1e-3)
    assert r.residual < 1e-12
    assert np.max(np.abs(dx)) < 1e-15                       # no axial response to a transverse load
    assert np.max(np.abs(dy.imag)) < 1e-12 * np.max(np.abs(exact))   # undamped: in phase with the load
    # the model's extensibility e0 = 2e-11 is what is left (module docstring)
    assert np.max(np.abs(dy - exact)) < 1e-9 * np.max(np.abs(exact))


def test_zero_frequency_is_the_static_deflection_under_the_same_load():
    q, T0 = 1e-3, 20.0
    problem, g, p = _beam(T0, q, EA=1e6)
    lin = md.harmonic_response(problem, 0.0, [g], n=24)
    ps = {k: v for k, v in {**p, "F_H_xi": q}.items() if k in s2.PARAMS}
    guess = C.straight_state(s2, T0, ps)
    x_end = float(guess(1.0)[s2.STATE_INDEX["x"], 0])
    bcs = [fix_state(s2, "a", "x", 0.0), fix_state(s2, "a", "y", 0.0), fix_state(s2, "a", "Omega_eta", 0.0),
           fix_state(s2, "a", "s_star", 0.0), fix_state(s2, "b", "x", x_end), fix_state(s2, "b", "y", 0.0),
           fix_state(s2, "b", "Omega_eta", 0.0)]
    static = solve_static(StaticProblem(s2, [Segment(0.0, 1.0, ps)], bcs), guess, tol=1e-10)
    assert static.success
    s = np.linspace(0.0, 1.0, 21)
    y_static = static.sol(s)[s2.STATE_INDEX["y"]]
    y_linear = lin.displacement(s)[1]
    # the statics' stretching of the deflected beam: ~5e-6 relative (module docstring)
    assert np.max(np.abs(y_static - y_linear)) < 1e-5 * np.max(np.abs(y_linear))


def test_forcing_of_the_wrong_shape_is_refused():
    problem, g, _ = _beam()
    disc = md.discretize(problem, 12)
    with pytest.raises(ValueError, match="one callable per segment"):
        md.forcing_vector(disc, [g, g])
    with pytest.raises(ValueError, match="expected shape"):
        md.forcing_vector(disc, [lambda s: np.zeros((3, s.size))])
    b = md.forcing_vector(disc, [g])
    # the load enters the Q_xi rows only, at the collocation points
    row = disc.collocation_row(0, d2.STATE_INDEX["Q_xi"])
    assert np.count_nonzero(b) == disc.n and np.allclose(b[row:row + disc.n], -1e-3)


# --------------------------------------------------------------------------- the scene
SCENE = SCENES / "top_tensioned_small_wave.toml"


@pytest.fixture(scope="module")
def scene_response():
    return analysis.wave_response(analysis.load_scene(SCENE))


def test_scene_response_is_resolved_and_linear_in_the_wave_height(scene_response):
    r = scene_response
    assert r.degree_change < 1e-8 and r.info["residual"] < 1e-12
    assert r.period == pytest.approx(10.2)
    scene = r.scene
    double = analysis.scene_with_value(scene, analysis.vary_path(scene, "environment.waves.height", 0.2, 0.2), 0.2)
    r2 = analysis.wave_response(double, static=r.static, degree=r.degree)
    s = np.linspace(0.0, scene.length, 101)
    # the load is linear in H and the problem the same: twice the response to round-off
    w1, w2 = r.states(s), r2.states(s)
    scale = np.abs(w1).max(axis=1)                                # per state
    assert np.all(np.abs(w2 - 2.0 * w1).max(axis=1) <= 1e-10 * scale + 1e-300)
    # the pinned ends do not move in x; the response peaks in the upper riser, under the wave
    x = r.amplitude("x", s)
    assert x[0] < 1e-12 and x[-1] < 1e-12 and s[np.argmax(x)] > 0.5 * scene.length


def test_the_wave_variant_at_still_water_has_the_modes_of_riser_modes(scene_response):
    static = scene_response.static
    plain, _ = linear_problem(static)
    waves, info = linear_problem(static, waves=True)
    assert info["waves"] and waves.module.NAME != plain.module.NAME
    a = md.solve_modes(plain, n=36, k=8).eigenvalues
    b = md.solve_modes(waves, n=36, k=8).eigenvalues
    # the same operator (strip loads without the fluid's motion): the same eigenvalues to round-off
    np.testing.assert_allclose(b, a, rtol=1e-10)


@pytest.mark.parametrize("name,match", [
    ("lazy_wave_jonswap", "regular wave"),
    ("top_tensioned_sheared_current", "needs \\[environment.waves\\]"),
])
def test_scenes_without_a_linear_wave_response_are_refused_in_one_line(name, match):
    scene = analysis.load_scene(SCENES / f"{name}.toml")
    with pytest.raises(analysis.SceneError, match=match) as err:
        analysis.wave_response(scene)
    assert "\n" not in str(err.value)


def test_a_current_is_refused():
    scene = analysis.load_scene(SCENE)
    raw = {**scene.raw, "environment": {**scene.raw["environment"], "current": {"profile": [[0.0, 0.5], [1200.0, 0.1]]}}}
    with pytest.raises(analysis.SceneError, match="environment.current"):
        analysis.wave_response(analysis.scene_from_raw(raw, str(SCENE)))


# --------------------------------------------------------------------------- the case
def test_harmonic_fit_recovers_a_harmonic_its_second_and_mean():
    from verification.cases.waves_linear import harmonic_fit
    omega = 0.7
    t = np.arange(0.0, 3 * 2 * math.pi / omega, 0.25)
    y = 0.3 + 2.0 * np.cos(omega * t + 0.4) + 0.05 * np.sin(2 * omega * t)
    fit = harmonic_fit(t, y, omega)
    assert abs(fit["first"][0] - 2.0 * np.exp(0.4j)) < 1e-12
    # 0.05 sin(2 omega t) = Re[-0.05 i e^{2 i omega t}]
    assert abs(fit["second"][0] + 0.05j) < 1e-12 and abs(fit["mean"][0] - 0.3) < 1e-12
    assert fit["rms_residual"][0] < 1e-12


def test_the_case_is_registered_as_a_slow_waves_case():
    from verification.registry import cases
    (case,) = cases("waves.linear_response")
    assert case.area == "waves" and not case.quick and case.tolerance == 1e-2 and case.relative


@pytest.mark.slow
def test_the_case_records():
    from verification.registry import cases
    (case,) = cases("waves.linear_response")
    records = case.run()
    # six points, the along-the-riser metric, the top and bottom tensions
    assert len(records) == 9 and all(r.passed for r in records)
    along = [r for r in records if r.metric.startswith("max over")]
    assert len(along) == 1 and along[0].value < 1e-2
    assert along[0].details["worst_at_coarse_tol"] > along[0].value   # the error is the integrator's
    # amplitudes in m, tensions in N; the along-the-riser metric is a relative difference
    assert along[0].units == "" and all(r.units in ("m", "N") for r in records if r is not along[0])
