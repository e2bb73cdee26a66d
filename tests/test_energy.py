"""The energy of a dynamic state (analysis.energy), the generalised-alpha method's dissipation from its
defining equations (verification.references.dissipation) and the energy cases
(verification.cases.dynamics_energy, runs in verification.builders.energy)."""
from __future__ import annotations

import math
import types

import numpy as np
import pytest

import analysis
from analysis import energy as en
from solvers.dynamics import GeneralizedAlpha, amplification_matrix, integrate
from verification.builders import energy as eb
from verification.builders.oscillations import rest_state
from verification.cases import dynamics_energy as de
from verification.references import dissipation as ref
from verification.registry import cases, within_tolerance


def _judged(m, case_tolerance, relative=False):
    tol = m.tolerance if m.tolerance is not None else case_tolerance
    rel = m.relative if m.relative is not None else relative
    return within_tolerance(m.value, m.reference, tol, relative=rel, sense=m.sense or "two_sided")


@pytest.fixture(scope="module")
def beam_setup():
    """The gravity beam's dynamic set-up and its rest state settled on the time solver's mesh."""
    statics, _ = eb._base("beam")
    scene = eb.beam_scene("beam", 1.0)
    settings = analysis.simulation_settings(scene, 1.0)
    setup = analysis.dynamic_setup(scene, statics, settings)
    rest, s = rest_state(setup, setup.mesh, settings.order)
    return setup, rest, s


def _dense(disc, w, v, name, points=40001):
    """The integral of one energy density along the polynomial, by the trapezoidal rule on a fine grid
    (a second way to the Gauss rule of analysis.energy.energy)."""
    sol = disc.solution_at(0.0, w, v)
    s = np.linspace(disc.s[0], disc.s[-1], points)
    u = sol(s)
    p = {k: val for k, val in disc.params_at(w).items() if np.ndim(val) == 0}
    dens = en.energy_density(disc.module, u, p)[name]
    return float(np.sum(0.5 * (dens[1:] + dens[:-1]) * np.diff(s)))


def test_energy_parts_of_a_state_against_a_dense_quadrature(beam_setup):
    setup, rest, s = beam_setup
    disc = setup.discretisation
    _, modes = eb._base("beam")
    lam, w1 = complex(modes.modes[1].eigenvalue), modes.state(1, s)
    # mode 2 settled with its rates held (a solution of the step's equations: its polynomial is continuous)
    run = integrate(setup.problem, setup.mesh, rest + 1e-2 * w1.real, 1.0, v0=1e-2 * (lam * w1).real,
                    order=disc.order, settle=setup.at_rest, max_steps=0)
    w, v = run.states[0], 1e-2 * (lam * w1).real
    parts = en.energy(disc, 0.0, w, v)
    assert parts.kinetic > 0 and parts.bending > 0
    for name in ("kinetic", "strain", "bending", "weight"):
        dense = _dense(disc, w, v, name)
        # trapezoid on 40001 points of a continuous piecewise polynomial: relative error
        # ~ (L/40000)^2 |g''|/(12 |g|) ~ 1e-9 for mode 2 (k = 2 pi/L)
        assert getattr(parts, name) == pytest.approx(dense, rel=1e-8), name


def test_energy_of_the_rest_state_is_its_closed_form(beam_setup):
    setup, rest, s = beam_setup
    p = setup.problem.segments[0].params
    parts = en.energy(setup.discretisation, 0.0, rest, np.zeros_like(rest))
    # straight and vertical: y = integral (1 + T/EA) ds, T = T_b + W s; its potential and strain energy in closed form
    T = rest[setup.module.STATE_INDEX["T"]]
    T_b, W, EA, L = float(T[0]), p["W"], p["EA"], float(s[-1])
    weight = W * (L ** 2 / 2 + (T_b * L ** 2 / 2 + W * L ** 3 / 6) / EA)
    strain = ((T_b + W * L) ** 3 - T_b ** 3) / (6 * EA * W)
    assert parts.weight == pytest.approx(weight, rel=1e-12)
    assert parts.strain == pytest.approx(strain, rel=1e-12)
    # at rest and straight: no motion, and a curvature at round-off (1e-62 J)
    assert parts.kinetic == parts.rotary == 0.0 and parts.bending < 1e-30
    # and nothing works
    assert abs(en.moment_defect_power(setup.discretisation, 0.0, rest, np.zeros_like(rest))) < 1e-30
    assert en.end_work_increment(setup.discretisation, rest, rest) == 0.0


def test_gauss_states_are_the_collocation_polynomial(beam_setup):
    setup, rest, s = beam_setup
    disc = setup.discretisation
    w = rest.copy()
    w[setup.module.STATE_INDEX["v_xi"]] = np.sin(math.pi * s / s[-1])
    v = np.zeros_like(w)
    s_q, weights, u_q, _ = disc.gauss_states(0.0, w, v)
    assert np.allclose(u_q, disc.solution_at(0.0, w, v)(s_q), rtol=1e-13, atol=1e-13)
    assert weights.sum() == pytest.approx(s[-1], rel=1e-14)


def test_a_tension_strain_law_other_than_c21_is_refused():
    module = types.SimpleNamespace(NAME="variant_x", FEATURES={"tension_strain": "C.20"})
    with pytest.raises(ValueError, match="C.21"):
        en.check_model(module)


@pytest.mark.parametrize("rho", [1.0, 0.8, 0.5, 0.0])
@pytest.mark.parametrize("z", [0.1j, 1.0j, 2.5j, 0.3 + 0.2j])
def test_the_roots_from_the_defining_equations_are_the_solvers_amplification(rho, z):
    principal, spurious = ref.roots(rho, z)
    mu = np.linalg.eigvals(amplification_matrix(GeneralizedAlpha.from_rho(rho), z))
    assert min(abs(mu - principal)) < 1e-12 and min(abs(mu - spurious)) < 1e-12


@pytest.mark.parametrize("rho", [0.8, 0.5])
def test_an_undamped_mode_loses_energy_as_omega_dt_to_the_fourth(rho):
    # second order with dissipation: 1 - |mu_p|^2 = c (omega dt)^4 + O((omega dt)^6)
    loss = [1.0 - abs(ref.roots(rho, 1j * z)[0]) ** 2 for z in (0.02, 0.01)]
    assert loss[0] / loss[1] == pytest.approx(16.0, rel=1e-3)
    assert ref.energy_decay_rate(1.0, 50.0, 0.02) == pytest.approx(0.0, abs=1e-12)


def test_the_transient_lasts_until_the_spurious_root_has_shrunk():
    n = ref.transient_steps(0.5, 5.0, 0.02, 1e-6)
    size = abs(ref.roots(0.5, 0.1j)[1])
    assert size ** n <= 1e-6 < size ** (n - 1)
    assert ref.transient_steps(1.0, 5.0, 0.02) == 0


def test_the_energy_cases_are_registered():
    names = {c.name: c for c in cases()}
    # not quick: its data records (sense "info") are not judged, and the quick cases are all judged
    assert names["dynamics.energy.conservation"].area == "dynamics" and not names["dynamics.energy.conservation"].quick
    assert names["dynamics.energy.dissipation"].area == "dynamics" and not names["dynamics.energy.dissipation"].quick


def test_conservation_case_passes():
    out = de.conservation_case()
    judged = [m for m in out if (m.sense or "two_sided") != "info"]
    assert len(judged) == 3   # the drift's order, the remainder's order, the driven run's order
    for m in judged:
        assert _judged(m, de.ORDER_TOL), (m.metric, m.value)


def test_a_high_mode_loses_energy_at_the_amplifications_rate():
    # mode 4 alone at rho_inf = 0.5, omega dt = 1, one period of mode 1 (10 of mode 4): the fast
    # version of dynamics.energy.dissipation's record
    run = eb.energy_run(de.DISSIPATION_BEAM, 0.5, (de.HIGH,), de.DISSIPATION_STEPS, 1.0, de.DISSIPATION_AMPLITUDE)
    omega = run.omegas[0]
    principal, _ = ref.roots(0.5, 1j * omega * run.dt)
    start = ref.transient_steps(0.5, omega, run.dt) * run.dt
    rate = eb.fitted_decay_rate(run, start, math.atan2(principal.imag, principal.real) / run.dt)
    assert rate == pytest.approx(ref.energy_decay_rate(0.5, omega, run.dt), rel=de.RATE_RTOL)


@pytest.mark.slow
def test_dissipation_case_passes():
    for m in de.dissipation_case():
        if (m.sense or "two_sided") != "info":
            assert _judged(m, de.RATE_RTOL, relative=True), (m.variant, m.metric, m.value, m.reference)
