"""Tests of derivation.compatibility (II.40-II.47, II.54-II.56)."""
from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivation import compatibility as comp
from derivation import symbols as S
from derivation.kinematics import V_FIELDS, frame_rate_matrix, frame_rule_residual
from derivation.ledger import validate_entry
from derivation.rotation import OMEGA_FIELDS, OMEGA_T_FIELDS, rate_from_rotation, rotation_matrix, trig_reduce

NUMBERS = [f"II.{k}" for k in range(40, 48)] + [f"II.{k}" for k in range(54, 57)]


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def test_every_number_present_once():
    assert sorted(e.eq for e in comp.ledger_entries()) == sorted(NUMBERS)


@pytest.mark.parametrize("entry", comp.ledger_entries(), ids=lambda e: e.eq)
def test_entry_validates(entry):
    validate_entry(entry)


def test_statuses_and_sections():
    entries = {e.eq: e for e in comp.ledger_entries()}
    assert {e.section for k, e in entries.items() if k in NUMBERS[:8]} == {"II.7"}
    assert {e.section for k, e in entries.items() if k in NUMBERS[8:]} == {"II.8"}
    assert entries["II.44"].status == "definition"
    assert all(e.status == "verified" for k, e in entries.items() if k != "II.44")


def test_a_wrong_II46_is_refused():
    """validate_entry must fail if the (1 + e) factor of II.46 is dropped."""
    e = next(x for x in comp.ledger_entries() if x.eq == "II.46")
    wrong = sp.Eq(e.printed.lhs, S.omega_eta)
    with pytest.raises(AssertionError):
        validate_entry(type(e)(e.eq, e.section, e.title, e.status, wrong, e.derived, e.note))


# ----------------------------------------------------------------------------
# frame rates (II.41, II.43)
# ----------------------------------------------------------------------------
def test_II41_rows_of_C():
    """d/ds of the rows of C equals Omega x row, Omega from II.18-II.20 (Euler angles)."""
    assert frame_rule_residual(S.s) == sp.zeros(3, 3)
    C = rotation_matrix()
    Omega_inertial = C.T * rate_from_rotation(S.s)
    for k in range(3):
        row = C.row(k).T
        assert (row.diff(S.s) - Omega_inertial.cross(row)).applyfunc(trig_reduce) == sp.zeros(3, 1)


def test_infinitesimal_rotation_is_cross_product_for_any_vector():
    dphi = sp.Matrix(sp.symbols("d1 d2 d3", real=True))
    w = sp.Matrix(sp.symbols("w1 w2 w3", real=True))
    got = comp.infinitesimal_rotation_change(dphi, w)
    assert (got - dphi.cross(w)).applyfunc(sp.expand) == sp.zeros(3, 1)


# ----------------------------------------------------------------------------
# velocity compatibility (II.45-II.47)
# ----------------------------------------------------------------------------
def test_velocity_s_solves_II45_to_II47():
    e = S.T / S.EA
    vs = comp.velocity_s(e)
    Oz, Ox, Oe = OMEGA_FIELDS
    wz, wx, we = OMEGA_T_FIELDS
    vz, vx, ve = V_FIELDS
    expected = sp.Matrix([e.diff(S.t) - Ox * ve + Oe * vx,
                          (1 + e) * we - Oe * vz + Oz * ve,
                          -(1 + e) * wx - Oz * vx + Ox * vz])
    assert (vs - expected).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert sp.Derivative(S.T, S.t) in vs[0].atoms(sp.Derivative)


# A concrete smooth motion: Euler angles and strain as functions of (s, t), the
# bottom end moving, R(s, t) = R0(t) + int_0^s (1 + e) zeta ds' by Gauss-Legendre.
def _motion(amp_phi, amp_theta, amp_psi, strain):
    s, t = S.s, S.t
    return {
        S.phi: 0.3 + 0.8 * s + amp_phi * sp.sin(1.1 * s + 0.9 * t),
        S.theta: amp_theta * sp.sin(0.7 * s - 1.3 * t + 0.3),
        S.psi: 0.2 * s + amp_psi * sp.cos(1.4 * s + 0.6 * t),
        S.e: strain * (1 + sp.sin(0.8 * s - 1.5 * t)),
    }


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(40)


@functools.lru_cache(maxsize=None)
def _numeric_motion(params):
    """Numeric functions of the motion: R(s, t), C(s, t), Omega, omega, e_t (all from closed forms)."""
    motion = _motion(*params)
    C = rotation_matrix().subs(motion)
    integrand = ((1 + motion[S.e]) * C.row(0).T)
    integrand_f = sp.lambdify((S.s, S.t), list(integrand), "numpy")
    bottom = sp.lambdify(S.t, [0.2 * sp.sin(0.5 * S.t), 0.05 * sp.cos(S.t), 0.1 * S.t], "numpy")

    def R(s0, t0):
        # 40-point Gauss-Legendre on [0, s0] for an entire integrand: error far below 1e-14.
        sig = 0.5 * s0 * (_GL_NODES + 1)
        vals = np.array([np.broadcast_to(np.asarray(v, float), sig.shape)
                         for v in integrand_f(sig, np.full_like(sig, t0))])
        return np.array(bottom(t0), float) + 0.5 * s0 * vals @ _GL_WEIGHTS

    C_f = sp.lambdify((S.s, S.t), C, "numpy")
    Om_f = sp.lambdify((S.s, S.t), rate_from_rotation(S.s).subs(motion).doit(), "numpy")
    om_f = sp.lambdify((S.s, S.t), rate_from_rotation(S.t).subs(motion).doit(), "numpy")
    e_f = sp.lambdify((S.s, S.t), motion[S.e], "numpy")
    e_t_f = sp.lambdify((S.s, S.t), motion[S.e].diff(S.t), "numpy")
    return R, C_f, Om_f, om_f, e_f, e_t_f


def _d4(f, x, h):
    """Fourth-order central difference f'(x) (truncation h^4 |f^(5)| / 30)."""
    return (f(x - 2 * h) - 8 * f(x - h) + 8 * f(x + h) - f(x + 2 * h)) / (12 * h)


@functools.lru_cache(maxsize=None)
def _velocity_s_numeric():
    """velocity_s(e) as a numeric function of the field values (no finite differences)."""
    vs = comp.velocity_s(S.e)
    e_t = sp.Symbol("e_t_value")
    fields = list(V_FIELDS) + list(OMEGA_FIELDS) + list(OMEGA_T_FIELDS) + [S.e]
    values = sp.symbols(f"f0:{len(fields)}")
    expr = vs.xreplace({S.e.diff(S.t): e_t}).xreplace(dict(zip(fields, values)))
    return sp.lambdify(list(values) + [e_t], expr, "numpy")


def _body_velocity(R, C_f, s0, t0, h):
    v = _d4(lambda tt: R(s0, tt), t0, h)            # v = R_t (inertial)
    return np.array(C_f(s0, t0), float) @ v          # body components (II.29)


MOTION = st.tuples(st.floats(0.1, 0.6), st.floats(0.05, 0.4), st.floats(0.1, 0.5), st.floats(0.01, 0.1))
POINT = st.tuples(st.floats(0.5, 2.0), st.floats(-1.0, 1.0))

# Step sizes and tolerance.  The motion has frequencies <= 1.5 and O(1)
# amplitudes, so fifth derivatives are O(10): with h = 1e-2 each fourth-order
# difference errs by ~h^4 * 10 / 30 ~ 3e-9 (the nested t-difference's error is
# smooth in s and is not amplified by the s-difference); rounding is
# ~1e-16 / h^2 ~ 1e-12.  TOL = 1e-6 is ~300x these, and the terms of II.45-II.47
# are O(0.1-1), so a wrong term (e.g. a missing factor 1 + e, strain >= 0.01)
# exceeds it by orders of magnitude (see the negative control).
H = 1e-2
TOL = 1e-6


def _compatibility_gap(params, s0, t0, perturb=None):
    R, C_f, Om_f, om_f, e_f, e_t_f = _numeric_motion(params)
    v_body = _body_velocity(R, C_f, s0, t0, H)
    v_s_fd = _d4(lambda ss: _body_velocity(R, C_f, ss, t0, H), s0, H)
    Om = np.array(Om_f(s0, t0), float).ravel()
    om = np.array(om_f(s0, t0), float).ravel()
    e0, e_t = float(e_f(s0, t0)), float(e_t_f(s0, t0))
    if perturb == "drop_1_plus_e":
        e0 = 0.0     # as if II.46-II.47 had omega instead of (1 + e) omega
    predicted = np.array(_velocity_s_numeric()(*v_body, *Om, *om, e0, e_t), float).ravel()
    return np.max(np.abs(v_s_fd - predicted))


@settings(derandomize=True, deadline=None, max_examples=12)
@given(MOTION, POINT)
def test_II45_to_II47_by_finite_differences(params, point):
    assert _compatibility_gap(params, *point) < TOL


def test_finite_difference_check_detects_a_missing_one_plus_e():
    """Negative control: with e set to zero in II.46-II.47 the gap is far above TOL."""
    params, point = (0.4, 0.3, 0.3, 0.08), (1.2, 0.3)
    assert _compatibility_gap(params, *point) < TOL
    assert _compatibility_gap(params, *point, perturb="drop_1_plus_e") > 1e3 * TOL


# ----------------------------------------------------------------------------
# Omega-omega compatibility (II.54-II.56)
# ----------------------------------------------------------------------------
def test_mixed_partials_vector_route():
    """(a) Omega_t - omega_s = Omega x omega from (e_k)_st = (e_k)_ts with the rate rules."""
    assert comp.jacobi_residual() == sp.zeros(3, 1)
    expected = OMEGA_FIELDS.diff(S.t) - OMEGA_FIELDS.cross(OMEGA_T_FIELDS)
    assert (comp.omega_s() - expected).applyfunc(sp.expand) == sp.zeros(3, 1)
    expected_t = OMEGA_T_FIELDS.diff(S.s) + OMEGA_FIELDS.cross(OMEGA_T_FIELDS)
    assert (comp.Omega_t() - expected_t).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_mixed_partials_euler_route():
    """(b) differentiate II.18-II.20 in t and II.37-II.39 in s: difference is Omega x omega."""
    assert comp.mixed_partial_residual_euler() == sp.zeros(3, 1)


def test_mixed_partials_euler_route_rejects_the_wrong_sign():
    """Negative control: Omega_t - omega_s = omega x Omega is false."""
    Om, om = rate_from_rotation(S.s), rate_from_rotation(S.t)
    wrong = (Om.diff(S.t) - om.diff(S.s) - om.cross(Om)).applyfunc(trig_reduce)
    assert wrong != sp.zeros(3, 1)


def test_mixed_partials_matrix_form():
    """C_s = W_s C and C_t = W_t C (W from the Euler-angle rates) with C_st = C_ts give
    (W_s)_t - (W_t)_s = W_t W_s - W_s W_t: the matrix form of route (a)."""
    W_s = frame_rate_matrix(rate_from_rotation(S.s))
    W_t = frame_rate_matrix(rate_from_rotation(S.t))
    residual = (W_s.diff(S.t) - W_t.diff(S.s) - (W_t * W_s - W_s * W_t)).applyfunc(trig_reduce)
    assert residual == sp.zeros(3, 3)


@settings(derandomize=True, deadline=None, max_examples=8)
@given(MOTION, POINT)
def test_II54_to_II56_by_finite_differences(params, point):
    """omega_s by a finite difference of II.37-II.39 along s against omega_s() with Omega_t by a difference in t."""
    _, _, Om_f, om_f, _, _ = _numeric_motion(params)
    s0, t0 = point
    Om = np.array(Om_f(s0, t0), float).ravel()
    om = np.array(om_f(s0, t0), float).ravel()
    om_s = _d4(lambda ss: np.array(om_f(ss, t0), float).ravel(), s0, H)
    Om_t = _d4(lambda tt: np.array(Om_f(s0, tt), float).ravel(), t0, H)
    # Same truncation estimate as for II.45-II.47 (one fourth-order difference each).
    np.testing.assert_allclose(om_s, Om_t - np.cross(Om, om), atol=TOL, rtol=0)
