"""Tests of derivation.balance (II.1-II.13) and derivation.kinematics (II.21-II.35)."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivation import balance, kinematics
from derivation import symbols as S
from derivation.ledger import compare, validate_entry
from derivation.rotation import OMEGA_T_FIELDS, rate_from_rotation, rotation_matrix, trig_reduce

BALANCE_NUMBERS = [f"II.{k}" for k in range(1, 14)]
KINEMATICS_NUMBERS = [f"II.{k}" for k in range(21, 36)]

ANGLE = st.floats(min_value=-np.pi, max_value=np.pi, allow_nan=False, allow_infinity=False)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("module, numbers", [(balance, BALANCE_NUMBERS), (kinematics, KINEMATICS_NUMBERS)])
def test_every_number_present_once(module, numbers):
    eqs = [e.eq for e in module.ledger_entries()]
    assert sorted(eqs) == sorted(numbers)


@pytest.mark.parametrize("entry", balance.ledger_entries() + kinematics.ledger_entries(), ids=lambda e: e.eq)
def test_entry_validates(entry):
    validate_entry(entry)


def test_sections_follow_the_seed():
    sections = {e.eq: e.section for e in balance.ledger_entries() + kinematics.ledger_entries()}
    assert {sections[f"II.{k}"] for k in range(1, 10)} == {"II.2"}
    assert {sections[f"II.{k}"] for k in range(10, 14)} == {"II.3"}
    assert {sections[f"II.{k}"] for k in range(21, 28)} == {"II.5"}
    assert {sections[f"II.{k}"] for k in range(28, 36)} == {"II.6"}


def test_approximations_neglect_something_real():
    """Without the limit, the exact relation must differ from the derived one (else it is no approximation)."""
    approx = [e for e in balance.ledger_entries() + kinematics.ledger_entries() if e.status == "approximation"]
    assert {e.eq for e in approx} == {"II.2", "II.10", "II.13"}
    for e in approx:
        assert not compare(e.exact, e.derived).agree, e.eq


def test_a_wrong_printed_form_is_refused():
    """validate_entry must fail when a printed relation is altered (sign of one term in II.34)."""
    e = next(x for x in kinematics.ledger_entries() if x.eq == "II.34")
    a_xi = e.printed.lhs
    wrong = sp.Eq(a_xi, S.v_xi.diff(S.t) - S.omega_eta * S.v_zeta - S.omega_zeta * S.v_eta)
    with pytest.raises(AssertionError):
        validate_entry(type(e)(e.eq, e.section, e.title, e.status, wrong, e.derived, e.note))


# ----------------------------------------------------------------------------
# rotation matrix: orthogonal, determinant 1
# ----------------------------------------------------------------------------
def test_C_orthogonal_det_one_symbolic():
    C = rotation_matrix()
    assert (C * C.T - sp.eye(3)).applyfunc(trig_reduce) == sp.zeros(3, 3)
    assert trig_reduce(C.det(method="berkowitz")) == 1


_a, _b, _c = sp.symbols("a b c", real=True)
_C_NUMERIC = sp.lambdify((_a, _b, _c), rotation_matrix(_a, _b, _c), "numpy")


@settings(derandomize=True, deadline=None, max_examples=200)
@given(ANGLE, ANGLE, ANGLE)
def test_C_orthogonal_det_one_numeric(phi, theta, psi):
    C = np.array(_C_NUMERIC(phi, theta, psi), dtype=float)
    # Entries are sums of at most four products of sines and cosines (|.| <= 1):
    # rounding is a few 1e-16 per entry; 1e-13 leaves a wide margin yet any real
    # defect of C (wrong sign or factor) is O(1).
    np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-13, rtol=0)
    assert abs(np.linalg.det(C) - 1.0) < 1e-13


# ----------------------------------------------------------------------------
# position (II.24-II.27)
# ----------------------------------------------------------------------------
def test_position_rates_have_length_one_plus_e():
    Rs = kinematics.position_rates(S.e)
    assert sp.factor(trig_reduce((Rs.T * Rs)[0, 0])) == (1 + S.e) ** 2


def test_position_rates_take_any_strain_expression():
    Rs = kinematics.position_rates(S.T / S.EA)
    assert sp.expand(Rs[2] + (1 + S.T / S.EA) * sp.sin(S.theta)) == 0


def test_tangent_from_chain_rule_is_R_s_over_one_plus_e():
    zeta = kinematics.tangent_from_chain_rule()
    expected = sp.Matrix([S.x.diff(S.s), S.y.diff(S.s), S.z.diff(S.s)]) / (1 + S.e)
    assert (zeta - expected).applyfunc(sp.simplify) == sp.zeros(3, 1)


# ----------------------------------------------------------------------------
# the rate rule (II.30)
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("var", [S.s, S.t], ids=["s", "t"])
def test_frame_rule_against_C(var):
    """(e_k)_var = rate x e_k with the Euler-angle form of the rate (rows of C)."""
    assert kinematics.frame_rule_residual(var) == sp.zeros(3, 3)


def test_time_rate_rule_against_direct_differentiation():
    body, inertial = kinematics.time_rate_rule_residual()
    assert body == sp.zeros(3, 1)
    assert inertial == sp.zeros(3, 1)


def test_time_rate_rule_with_the_wrong_sign_fails():
    """Negative control: v_t - omega x v is not the body form of (C^T v)_t."""
    C = rotation_matrix()
    V = kinematics.V_FIELDS
    omega = rate_from_rotation(S.t)
    wrong = (C * (C.T * V).diff(S.t) - (V.diff(S.t) - omega.cross(V))).applyfunc(trig_reduce)
    assert wrong != sp.zeros(3, 1)


def test_body_derivative_is_rate_plus_cross_product():
    c = sp.Matrix([sp.Function(f"c{k}", real=True)(S.s, S.t) for k in range(3)])
    rate = sp.Matrix(sp.symbols("r1 r2 r3", real=True))
    got = kinematics.body_derivative(c, S.t, rate)
    assert (got - c.diff(S.t) - rate.cross(c)).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_body_acceleration_is_v_t_plus_omega_cross_v():
    V = kinematics.V_FIELDS
    expected = V.diff(S.t) + OMEGA_T_FIELDS.cross(V)
    assert (kinematics.body_acceleration() - expected).applyfunc(sp.expand) == sp.zeros(3, 1)


def _motion():
    """Euler angles and body velocity as explicit functions of t (s fixed), for a numeric check."""
    t = S.t
    angles = {S.phi: 0.4 + 0.7 * sp.sin(1.3 * t), S.theta: 0.3 * sp.cos(0.9 * t + 0.2),
              S.psi: 0.5 * sp.sin(1.7 * t - 0.4)}
    v_body = sp.Matrix([sp.cos(t), 0.5 * sp.sin(2 * t), 0.3 + 0.2 * t])
    return angles, v_body


def test_time_rate_rule_numerically_by_finite_differences():
    """(C^T v)_t by a central difference against C^T (v_t + omega x v) with II.37-II.39."""
    angles, v_body = _motion()
    C = rotation_matrix().subs(angles)
    v_inertial = sp.lambdify(S.t, C.T * v_body, "numpy")
    omega = rate_from_rotation(S.t).subs(angles).doit()
    rule = sp.lambdify(S.t, C.T * (v_body.diff(S.t) + omega.cross(v_body)), "numpy")
    h = 1e-3
    for t0 in (0.0, 0.7, 2.1):
        fd = (np.array(v_inertial(t0 + h), float) - np.array(v_inertial(t0 - h), float)) / (2 * h)
        # Central difference: error h^2 |f'''| / 6 with |f'''| <= ~10 for these
        # frequencies (<= 2) and amplitudes (O(1)): <= 2e-6; rounding 1e-16/h ~ 1e-13.
        np.testing.assert_allclose(fd, np.array(rule(t0), float), atol=1e-5, rtol=0)


# ----------------------------------------------------------------------------
# balance (II.1-II.13)
# ----------------------------------------------------------------------------
def test_restoring_moment():
    M = balance.restoring_moment()
    assert M.shape == (3, 1)
    assert M == sp.Matrix([S.GI_p * S.Omega_zeta, S.EI_xi * S.Omega_xi, S.EI_eta * S.Omega_eta])


def test_force_identification():
    _, T_prime, W = balance._force_identification()
    assert sp.expand(T_prime - (S.P_wall + balance.p_o * S.A_o - balance.p_i_prime * S.A_i)) == 0
    assert sp.expand(W - (S.W_R + S.W_i + S.W_b - S.B_b - S.B_star)) == 0


def test_force_balance_with_a_wrong_T_prime_is_not_II1():
    """Negative control: with the sign of the internal pressure term flipped in F',
    the remainder of the wall-element balance is no longer a vertical force, so
    II.1 with II.8 would not follow; the identification of T' is not arbitrary."""
    zeta, xi, eta = (rotation_matrix().row(k).T for k in range(3))
    po = balance.hydrostatic_pressure(S.rho_w, S.h_w)
    pi = balance.hydrostatic_pressure(S.rho_i, S.h_i)
    F_wall = balance.P_field * zeta + S.Q_xi * xi + S.Q_eta * eta
    wrong_F_prime = F_wall + (po * S.A_o + pi * S.A_i) * zeta
    rest = (balance.wall_element_balance(F_wall)
            - (wrong_F_prime.diff(S.s) + balance.F_H_VEC + balance.F_I_VEC + balance.DELTA_VEC
               - S.m_zeta * balance.A_VEC)).applyfunc(trig_reduce)
    assert rest[0] != 0 or rest[2] != 0


def test_hydrostatic_pressures():
    assert sp.expand(balance.hydrostatic_pressure(S.rho_w, S.h_w) - S.rho_w * S.g * (S.h_w - S.y)) == 0
    # the pressure vanishes at the free surface and grows downwards
    p = balance.hydrostatic_pressure(S.rho_i, S.h_i)
    assert p.subs(S.y, S.h_i) == 0
    assert sp.expand(p.diff(S.y)) == -S.rho_i * S.g


@pytest.mark.parametrize("f, expected_b, expected_n", [
    (0, S.EI_xi * balance.K_curv, 0),
    (sp.pi / 2, S.EI_eta * balance.K_curv, 0),
])
def test_bending_projections_on_principal_axes(f, expected_b, expected_n):
    Mb, Mn, Ibb, Inb = (x.subs(balance.binormal_angle, f) for x in balance.bending_projections())
    assert sp.expand(Mb - expected_b) == 0 and sp.expand(Mn - expected_n) == 0
    assert Inb == 0


def test_bending_rigidity_product_changes_sign_with_orientation():
    """EI^nb = sin f cos f (EI^etaeta - EI^xixi): zero for a round section, odd in f."""
    Inb = balance.bending_projections()[3]
    assert sp.expand(Inb.subs(S.EI_eta, S.EI_xi)) == 0
    assert sp.expand(Inb.subs(balance.binormal_angle, -balance.binormal_angle) + Inb) == 0


def test_bending_projections_agree_with_appendix_b():
    """Cross-check with App. B's independent numeric projection (B.16-B.21), if present."""
    appendix_b = pytest.importorskip("derivation.appendix_b")
    if not hasattr(appendix_b, "bending_moment_tnb"):
        pytest.skip("derivation.appendix_b has no bending_moment_tnb")
    EI_xi, EI_eta, Om_xi, Om_eta = 3.0e7, 1.2e7, 0.02, -0.035
    K = np.hypot(Om_xi, Om_eta)
    alpha = np.arctan2(Om_eta, Om_xi)        # b = Omega_bending / K = cos(alpha) xi + sin(alpha) eta
    Mb, Mn, _, _ = balance.bending_projections()
    values = {S.EI_xi: EI_xi, S.EI_eta: EI_eta, balance.K_curv: K, balance.binormal_angle: alpha}
    M_b_B, M_n_B, _, _ = appendix_b.bending_moment_tnb(EI_xi, EI_eta, Om_xi, Om_eta)
    # Same closed forms evaluated in double precision: relative rounding ~1e-15.
    np.testing.assert_allclose([float(Mb.subs(values)), float(Mn.subs(values))],
                               [float(M_b_B), float(M_n_B)], rtol=1e-12)


def test_stretched_rate_differs_by_one_plus_e():
    e = next(x for x in balance.ledger_entries() if x.eq == "II.10")
    ratio = (e.derived.rhs[0] / e.exact.rhs[0]).simplify()
    assert sp.simplify(ratio - (1 + S.e)) == 0
