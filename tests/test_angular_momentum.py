"""Tests of derivation/angular_momentum.py (seed II.9, II.57-II.64).

* the ledger entries validate and cover every number II.57-II.64;
* the rule of II.61 (rate of a vector given by body components) agrees with a
  direct differentiation of C^T h, symbolically and numerically (finite
  differences of the inertial components along a concrete smooth rotation);
* dH_R/dt (II.62-II.64) agrees with finite differences of C^T J_R omega.

All randomness is hypothesis with ``derandomize=True``.
"""
from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from derivation import angular_momentum as am
from derivation import symbols as S
from derivation.ledger import validate_entry
from derivation.rotation import rate_from_rotation, rotation_matrix

s, t = S.s, S.t
DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=30, database=None)

# --------------------------------------------------------------------------- #
# finite differences                                                          #
# --------------------------------------------------------------------------- #
#: Step of the 4th-order central first difference (-f(+2h) + 8f(+h) - 8f(-h) + f(-2h))/(12h).
#: Truncation error h^4/30 |f^(5)|: the motions below have rates <= ~5 rad/s and unit-order
#: amplitudes, |f^(5)| <~ 5^5 * 3 ~ 1e4, giving ~3e-10; round-off ~ 1.5 eps |f| / h ~ 1e-12.
FD_STEP = 1e-3
#: Tolerance of a first derivative by FD_STEP: ~300x the truncation estimate above, far
#: below the size (O(0.1-1)) of the terms under test, so a wrong term cannot pass.
FD_TOL = 1e-7


def central_first_difference(f, x: float, h: float = FD_STEP) -> np.ndarray:
    """4th-order central difference of f (array-valued) at x; error O(h^4)."""
    return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h)


# --------------------------------------------------------------------------- #
# a concrete smooth rotation of the body triad                                #
# --------------------------------------------------------------------------- #
AMP = sp.symbols("a_1 a_2 a_3", real=True)
WAVE = sp.symbols("k_1 k_2 k_3", real=True)
FREQ = sp.symbols("w_1 w_2 w_3", real=True)
PARAMS = AMP + WAVE + FREQ


def concrete_angles():
    """Euler angles (phi, theta, psi)(s, t); |theta| <= 0.2 + 0.6 < pi/2 (away from II.48's
    singularity), phi and psi with secular terms so that all three rates are non-zero."""
    a1, a2, a3 = AMP
    k1, k2, k3 = WAVE
    w1, w2, w3 = FREQ
    return (a1 * sp.sin(k1 * s + w1 * t) + sp.Rational(3, 10) * t,
            sp.Rational(1, 5) + a2 * sp.cos(k2 * s - w2 * t),
            a3 * sp.sin(k3 * s + w3 * t) + s / 2)


def angle_map():
    return dict(zip((S.phi, S.theta, S.psi), concrete_angles()))


@functools.lru_cache(maxsize=None)
def rate_field_map() -> dict:
    """omega and Omega fields -> their closed forms on the concrete motion (II.18-II.20, II.37-II.39)."""
    am_ = angle_map()
    w = rate_from_rotation(t).subs(am_).doit()
    W = rate_from_rotation(s).subs(am_).doit()
    out = {am.OMEGA_T_FIELDS[k]: w[k] for k in range(3)}
    out.update({am.OMEGA_S_FIELDS[k]: W[k] for k in range(3)})
    return out


def on_motion(expr, extra_map=None, extra_args=()):
    """Lambdify a field expression on the concrete motion: f(s, t, *PARAMS, *extra_args)."""
    field_map = dict(rate_field_map())
    field_map.update(extra_map or {})
    concrete = sp.Matrix(expr).subs(field_map).subs(angle_map()).doit()
    return sp.lambdify((s, t, *PARAMS, *extra_args), concrete, "numpy", cse=True)


@functools.lru_cache(maxsize=None)
def rotation_numeric():
    return sp.lambdify((s, t, *PARAMS), rotation_matrix().subs(angle_map()), "numpy")


params_strategy = st.tuples(
    *[st.floats(-0.8, 0.8), st.floats(-0.6, 0.6), st.floats(-0.8, 0.8)],
    *[st.floats(0.3, 1.2)] * 6,
)
point_strategy = st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))


# --------------------------------------------------------------------------- #
# ledger                                                                      #
# --------------------------------------------------------------------------- #
def test_ledger_entries_validate_and_cover_ii57_to_ii64():
    entries = am.ledger_entries()
    assert [e.eq for e in entries] == [f"II.{n}" for n in range(57, 65)]
    assert {e.section for e in entries} == {"II.9"}
    for e in entries:
        validate_entry(e)  # raises when the declared status contradicts the computation


def test_ledger_statuses():
    status = {e.eq: e.status for e in am.ledger_entries()}
    assert status["II.57"] == "corrected"  # U' printed for U''
    assert {status[f"II.{n}"] for n in (58, 59, 60)} == {"definition"}
    assert {status[f"II.{n}"] for n in (61, 62, 63, 64)} == {"verified"}


# --------------------------------------------------------------------------- #
# the rule of II.61                                                           #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("var", [t, s])
def test_rate_rule_equals_direct_differentiation_symbolically(var):
    assert am.rate_rule_residual(var) == sp.zeros(3, 1)


@pytest.mark.parametrize("var", [t, s])
def test_rate_rule_with_reversed_frame_rate_is_rejected(var):
    # The symbolic check is sensitive: turning the frame the wrong way leaves a residual.
    h = am.generic_body_vector()
    wrong = am.rate_of_body_vector(h, h.diff(var), -rate_from_rotation(var))
    residual = (wrong - am.direct_rate_of_body_vector(h, var)).applyfunc(sp.expand)
    assert residual != sp.zeros(3, 1)


H_AMP = sp.symbols("h_1 h_2 h_3", real=True)


def concrete_body_vector():
    """Body components of a smooth vector h(s, t) with unit-order rates."""
    h1, h2, h3 = H_AMP
    return sp.Matrix([h1 * sp.sin(t) + s, h2 * sp.cos(2 * t / 3) * s, h3 * t ** 2 / 4 + 1])


@functools.lru_cache(maxsize=None)
def rule_on_motion():
    h = am.generic_body_vector()
    rule = am.rate_of_body_vector(h, h.diff(t), am.OMEGA_T_FIELDS)
    h_map = dict(zip(h, concrete_body_vector()))
    return (on_motion(rule, h_map, H_AMP),
            sp.lambdify((s, t, *H_AMP), concrete_body_vector(), "numpy"))


@DETERMINISTIC
@given(params=params_strategy, point=point_strategy,
       h_amp=st.tuples(*[st.floats(-1.5, 1.5)] * 3))
def test_rate_rule_against_finite_differences(params, point, h_amp):
    s_val, t_val = point
    rule_fn, h_fn = rule_on_motion()
    C = rotation_numeric()

    def inertial(tt):  # C^T h: inertial components of the vector (rows of C are zeta, xi, eta)
        return C(s_val, tt, *params).T @ np.asarray(h_fn(s_val, tt, *h_amp), float).reshape(3)

    direct = C(s_val, t_val, *params) @ central_first_difference(inertial, t_val)
    rule = np.asarray(rule_fn(s_val, t_val, *params, *h_amp), float).reshape(3)
    assert np.max(np.abs(direct - rule)) < FD_TOL


# --------------------------------------------------------------------------- #
# II.62-II.64                                                                 #
# --------------------------------------------------------------------------- #
J_R = am.J_R_PRINCIPAL


@functools.lru_cache(maxsize=None)
def dHR_on_motion():
    H = am.riser_angular_momentum()
    return on_motion(am.dHR_dt(), extra_args=J_R), on_motion(H, extra_args=J_R)


@DETERMINISTIC
@given(params=params_strategy, point=point_strategy,
       inertia=st.tuples(*[st.floats(0.1, 3.0)] * 3))
def test_dHR_dt_against_finite_differences(params, point, inertia):
    s_val, t_val = point
    dH_fn, H_fn = dHR_on_motion()
    C = rotation_numeric()

    def inertial(tt):
        return C(s_val, tt, *params).T @ np.asarray(H_fn(s_val, tt, *params, *inertia), float).reshape(3)

    direct = C(s_val, t_val, *params) @ central_first_difference(inertial, t_val)
    formula = np.asarray(dH_fn(s_val, t_val, *params, *inertia), float).reshape(3)
    # H = J omega has |J| <= 3, so the FD error bound scales by 3: still < FD_TOL * 10.
    assert np.max(np.abs(direct - formula)) < 10 * FD_TOL


def test_dHR_dt_is_not_just_J_omega_t():
    # Negative control: dropping the gyroscopic term omega x H must fail the FD comparison
    # at a generic state (inertias unequal, all rates non-zero).
    params = (0.5, -0.4, 0.6, 0.9, 0.7, 1.1, 0.8, 0.5, 1.0)
    inertia = (2.0, 1.0, 0.5)
    s_val, t_val = 0.3, 0.7
    _, H_fn = dHR_on_motion()
    C = rotation_numeric()

    def inertial(tt):
        return C(s_val, tt, *params).T @ np.asarray(H_fn(s_val, tt, *params, *inertia), float).reshape(3)

    direct = C(s_val, t_val, *params) @ central_first_difference(inertial, t_val)
    no_gyro = on_motion(sp.diag(*J_R) * am.OMEGA_T_FIELDS.diff(t), extra_args=J_R)
    partial = np.asarray(no_gyro(s_val, t_val, *params, *inertia), float).reshape(3)
    assert np.max(np.abs(direct - partial)) > 1e3 * FD_TOL
