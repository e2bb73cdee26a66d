"""Appendix C: tension-strain relation of a pressurised tube (C.1-C.21)."""
from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivation import appendix_c as C
from derivation import symbols as S
from derivation.ledger import validate_entry

EXPECTED = {f"C.{k}" for k in range(1, 22)}
DET = settings(derandomize=True, max_examples=60, deadline=None)


@st.composite
def tubes(draw):
    """A tube and its loading: radii, pressures [Pa], axial stress [Pa], E [Pa], nu."""
    r_o = draw(st.floats(0.05, 2.0))
    r_i = r_o * draw(st.floats(0.05, 0.95))
    p_i = draw(st.floats(0.0, 5.0e7))
    p_o = draw(st.floats(0.0, 5.0e7))
    sigma_z = draw(st.floats(-2.0e8, 4.0e8))
    E = draw(st.floats(1.0e9, 3.0e11))
    nu = draw(st.floats(0.05, 0.499))
    return r_i, r_o, p_i, p_o, sigma_z, E, nu


def _load_scale(p_i, p_o, sigma_z):
    return max(abs(p_i), abs(p_o), abs(sigma_z), 1.0)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def test_every_equation_has_one_entry():
    numbers = [e.eq for e in C.ledger_entries()]
    assert sorted(numbers) == sorted(EXPECTED)
    assert all(e.section == "App. C" for e in C.ledger_entries())


@pytest.mark.parametrize("entry", C.ledger_entries(), ids=lambda e: e.eq)
def test_entry_status_is_what_the_computation_says(entry):
    validate_entry(entry)


def test_the_corrections_and_approximations_found():
    status = {e.eq: e.status for e in C.ledger_entries()}
    assert {eq for eq, st_ in status.items() if st_ == "corrected"} == {"C.5"}
    assert {eq for eq, st_ in status.items() if st_ == "approximation"} == {"C.4", "C.19", "C.20", "C.21"}
    # C.7 and C.8 (plane stress with sigma_z, inverted Hooke's law) agree as printed
    assert status["C.7"] == status["C.8"] == "verified"


def test_c19_drops_exactly_the_flow_term():
    c19 = next(e for e in C.ledger_entries() if e.eq == "C.19")
    dropped = sp.expand(c19.exact.rhs - c19.derived.rhs)
    assert dropped == sp.expand(-S.rho_i * S.c**2 * S.A_i)


# ----------------------------------------------------------------------------
# the Lame solution
# ----------------------------------------------------------------------------
ARGS = (C.r, C.r_i, C.r_o, C.p_i, C.p_o, C.sigma_z, C.E_mod, C.nu)


@functools.lru_cache(maxsize=1)
def _derived_numeric():
    sol = C.lame_solution()
    sr, st_ = sol["sigma_r"], sol["sigma_theta"]
    # the left-hand side of C.6 with the derived stresses, evaluated without simplification
    c6 = sol["equilibrium"].subs({C.sigma_r_f(C.r): sr, C.sigma_theta_f(C.r): st_}).doit()
    hooke_z = (C.sigma_z - C.nu * (sr + st_)) / C.E_mod  # C.15 at radius r
    return sp.lambdify(ARGS, [sr, st_, sol["u"], c6, hooke_z], "numpy")


# The stresses are ratios of sums of p r^2 terms; with r_i/r_o >= 0.05 the
# denominators lose at most ~3 digits, so 1e-9 of the load scale covers rounding.
STRESS_TOL = 1e-9


@DET
@given(tubes(), st.floats(0.0, 1.0))
def test_derived_stresses_satisfy_equilibrium_and_boundary_conditions(tube, frac):
    r_i, r_o, p_i, p_o, sigma_z, E, nu = tube
    r = r_i + frac * (r_o - r_i)
    f = _derived_numeric()
    scale = _load_scale(p_i, p_o, sigma_z)
    _, _, _, c6, _ = f(r, *tube)
    assert abs(c6) * r <= STRESS_TOL * scale                     # (C.6), times r for units of stress
    assert f(r_i, *tube)[0] == pytest.approx(-p_i, abs=STRESS_TOL * scale)   # (C.11) inside
    assert f(r_o, *tube)[0] == pytest.approx(-p_o, abs=STRESS_TOL * scale)   # (C.11) outside


@DET
@given(tubes())
def test_axial_strain_is_uniform_over_the_wall(tube):
    r_i, r_o, p_i, p_o, sigma_z, E, nu = tube
    sol = C.lame_solution()
    assert sp.diff(sol["eps_z"], C.r) == 0
    radii = np.linspace(r_i, r_o, 7)
    _, _, _, _, eps_z = _derived_numeric()(radii, *tube)
    # strains ~ load/E; rounding of the stress sum is STRESS_TOL of the load scale
    assert np.ptp(eps_z) <= STRESS_TOL * _load_scale(p_i, p_o, sigma_z) / E
    sr, st_, _ = C.lame_stresses(radii, *tube)
    eps_z_numeric = (sigma_z - nu * (sr + st_)) / E   # (C.15) from the numeric helper
    assert np.ptp(eps_z_numeric) <= STRESS_TOL * _load_scale(p_i, p_o, sigma_z) / E


@DET
@given(tubes(), st.floats(0.0, 1.0))
def test_numeric_helper_is_the_symbolic_solution(tube, frac):
    r_i, r_o = tube[0], tube[1]
    r = r_i + frac * (r_o - r_i)
    sr_d, st_d, u_d, _, _ = _derived_numeric()(r, *tube)
    sr, st_, u = C.lame_stresses(r, *tube)
    scale = _load_scale(*tube[2:5])
    assert sr == pytest.approx(sr_d, abs=STRESS_TOL * scale)
    assert st_ == pytest.approx(st_d, abs=STRESS_TOL * scale)
    # u ~ r * load / E: same relative rounding
    assert u == pytest.approx(u_d, abs=STRESS_TOL * scale * r / tube[5])


@DET
@given(tubes(), st.floats(0.1, 0.9))
def test_numeric_helper_satisfies_equilibrium_by_finite_differences(tube, frac):
    """An independent check of C.6 on lame_stresses, without the symbolic derivation."""
    r_i, r_o, p_i, p_o, sigma_z, E, nu = tube
    r = r_i + frac * (r_o - r_i)
    h = 1e-3 * (r_o - r_i)
    sr_plus, _, _ = C.lame_stresses(r + h, *tube)
    sr_minus, _, _ = C.lame_stresses(r - h, *tube)
    sr, st_, _ = C.lame_stresses(r, *tube)
    residual = (sr_plus - sr_minus) / (2 * h) + (sr - st_) / r
    # central difference error h^2/6 |sigma_r'''|, with sigma_r = a - b/r^2 so
    # |sigma_r'''| = 24 |b| / r^5 <= 24 |b| / (r - h)^5; plus rounding eps * |sigma| / h
    b = abs(p_i - p_o) * r_i**2 * r_o**2 / (r_o**2 - r_i**2)
    truncation = h**2 / 6 * 24 * b / (r - h) ** 5
    rounding = 10 * np.finfo(float).eps * _load_scale(p_i, p_o, sigma_z) / h
    assert abs(residual) <= truncation + rounding


@DET
@given(st.floats(-1e-3, 1e-3), st.floats(-1e-3, 1e-3), st.floats(-2e8, 2e8),
       st.floats(1e9, 3e11), st.floats(0.05, 0.499))
def test_c7_c8_invert_hookes_law(e_r, e_theta, sigma_z, E, nu):
    by_eq = {e.eq: e for e in C.ledger_entries()}
    sr, st_ = by_eq["C.7"].derived.rhs, by_eq["C.8"].derived.rhs
    values = {C.eps_r: e_r, C.eps_theta: e_theta, C.sigma_z: sigma_z, C.E_mod: E, C.nu: nu}
    s_r, s_t = float(sr.subs(values)), float(st_.subs(values))
    back_r = (s_r - nu * (s_t + sigma_z)) / E       # Hooke's law, radial
    back_t = (s_t - nu * (s_r + sigma_z)) / E       # Hooke's law, hoop
    # each term sigma/E is at most ~1 (E eps <= 1e-3 E, |sigma_z|/E <= 0.2), rounded to
    # ~1e-16; 1e-13 leaves a wide margin for the cancellation between the terms
    assert back_r == pytest.approx(e_r, abs=1e-13)
    assert back_t == pytest.approx(e_theta, abs=1e-13)


# ----------------------------------------------------------------------------
# the tension-strain law
# ----------------------------------------------------------------------------
def test_c21_is_t_over_ea():
    assert C.strain_from_tension(S.T, S.y, "C.21") == S.T / S.EA


def test_c20_is_the_stated_law():
    p_o = S.rho_w * S.g * (S.h_w - S.y)                  # (II.6)
    p_i = S.p + S.rho_i * S.g * (S.h_i - S.y)            # (C.11)
    stated = (S.T - (1 - 2 * S.nu) * (p_o * S.A_o - p_i * S.A_i)) / S.EA
    assert sp.expand(C.strain_from_tension(S.T, S.y, "C.20") - stated) == 0


def test_c20_reduces_to_c21_at_nu_one_half():
    c20 = C.strain_from_tension(S.T, S.y, "C.20")
    assert sp.expand(c20.subs(S.nu, sp.Rational(1, 2)) - C.strain_from_tension(S.T, S.y, "C.21")) == 0
    # and it does not for another nu: the test can tell the laws apart
    assert sp.expand(c20.subs(S.nu, sp.Rational(3, 10)) - S.T / S.EA) != 0


def test_c20_reduces_to_the_cable_law_c3_without_inner_area():
    c3 = next(e for e in C.ledger_entries() if e.eq == "C.3").printed
    e_from_c3 = sp.solve(c3.lhs - c3.rhs, S.e)[0].subs(C.pressures(S.y))
    c20 = C.strain_from_tension(S.T, S.y, "C.20").subs(S.A_i, 0)
    assert sp.expand(c20 - e_from_c3) == 0


def test_strain_law_takes_any_expressions():
    T_val, y_val = sp.Symbol("T_0") * 2, sp.Symbol("y_0") + 1
    got = C.strain_from_tension(T_val, y_val, "C.20")
    assert S.T not in got.atoms(sp.Function) and S.y not in got.atoms(sp.Function)
    assert got.has(sp.Symbol("T_0")) and got.has(sp.Symbol("y_0"))


def test_unknown_law_is_refused_by_name():
    with pytest.raises(ValueError, match="C.99"):
        C.strain_from_tension(S.T, S.y, "C.99")


def test_laws_match_the_model_variants():
    from derivation.features import TENSION_STRAIN_LAWS
    assert set(C.TENSION_STRAIN_LAWS) == set(TENSION_STRAIN_LAWS)
