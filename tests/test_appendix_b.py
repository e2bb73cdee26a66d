"""Appendix B: Frenet frame and constitutive relations in C-t-n-b (B.1-B.28)."""
from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivation import appendix_a as A
from derivation import appendix_b as B
from derivation import symbols as S
from derivation.ledger import validate_entry

EXPECTED = {f"B.{k}" for k in range(1, 29)}
DET = settings(derandomize=True, max_examples=40, deadline=None)
u = sp.Symbol("u", real=True)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def test_every_equation_has_one_entry():
    numbers = [e.eq for e in B.ledger_entries()]
    assert sorted(numbers) == sorted(EXPECTED)
    assert all(e.section == "App. B" for e in B.ledger_entries())


@pytest.mark.parametrize("entry", B.ledger_entries(), ids=lambda e: e.eq)
def test_entry_status_is_what_the_computation_says(entry):
    validate_entry(entry)


def test_the_corrections_and_approximations_found():
    status = {e.eq: e.status for e in B.ledger_entries()}
    assert {eq for eq, st_ in status.items() if st_ == "corrected"} == {"B.6", "B.13", "B.21", "B.23"}
    assert {eq for eq, st_ in status.items() if st_ == "approximation"} == {"B.3"}


def test_b21_b23_mean_the_normal_component():
    by_eq = {e.eq: e for e in B.ledger_entries()}
    for eq in ("B.21", "B.23"):
        assert by_eq[eq].derived.lhs == B.M_n
        # only the left-hand side was misprinted
        assert sp.simplify(by_eq[eq].printed.rhs - by_eq[eq].derived.rhs) == 0


def test_frame_rate_matrix_is_the_cross_product():
    hat = B.frame_rate_matrix()
    v = sp.Matrix(sp.symbols("v1:4"))
    assert sp.simplify(hat * v - B.Omega_body.cross(v)) == sp.zeros(3, 1)


# ----------------------------------------------------------------------------
# Frenet relations on curves, numerically (B.3-B.10)
# ----------------------------------------------------------------------------
def _frenet_residuals(R, params):
    """Lambdified residuals of B.7-B.9 and the B.10-vs-B.9 torsion, plus K and tau."""
    fr = B.frenet_frame(R, u)
    t_, n_, b_, K_, tau_ = fr["t"], fr["n"], fr["b"], fr["K"], fr["tau"]
    d_ds = fr["d_ds"]
    res = [
        d_ds(t_) - K_ * n_,                 # (B.7)
        d_ds(n_) - (tau_ * b_ - K_ * t_),   # (B.8)
        d_ds(b_) + tau_ * n_,               # (B.9)
    ]
    tau_from_b9 = -d_ds(b_).dot(n_)         # b_s = -tau n  =>  tau = -b_s . n
    return sp.lambdify((u, *params), [*res, tau_ - tau_from_b9, K_, tau_], "numpy", cse=True)


@functools.lru_cache(maxsize=1)
def _helix():
    a, h = sp.symbols("a h", positive=True)
    R = sp.Matrix([a * sp.cos(u), a * sp.sin(u), h * u])  # right-handed for h > 0
    return _frenet_residuals(R, (a, h))


@functools.lru_cache(maxsize=1)
def _generic_curve():
    """A space curve with varying curvature and torsion, not unit speed."""
    c1, c2 = sp.symbols("c1 c2", real=True)
    R = sp.Matrix([sp.cos(u) + c1 * u**2, sp.sin(2 * u), u**3 / 5 + c2 * u])
    return _frenet_residuals(R, (c1, c2))


# The residuals are differences of O(1) closed forms evaluated in double precision
# (~1e-14 each). n = t_s/K and tau ~ 1/K^2, so rounding grows like 1/K^2: the tests
# use FRENET_TOL / K^2, and 1e-10 leaves four digits of margin over the ~1e-14.
FRENET_TOL = 1e-10


@DET
@given(st.floats(0.0, 6.0), st.floats(0.2, 3.0), st.floats(0.05, 3.0))
def test_frenet_relations_on_a_helix(uu, a, h):
    res_t, res_n, res_b, res_tau, K_, tau_ = _helix()(uu, a, h)
    for r_ in (res_t, res_n, res_b):
        assert np.max(np.abs(np.asarray(r_, dtype=float))) < FRENET_TOL / K_**2
    assert abs(res_tau) < FRENET_TOL / K_**2
    # closed forms of the helix; tau > 0 for the right-handed helix (sign of B.9, Hildebrand)
    assert K_ == pytest.approx(a / (a**2 + h**2), rel=1e-12)   # rounding of a closed form only
    assert tau_ == pytest.approx(h / (a**2 + h**2), rel=1e-12)
    assert tau_ > 0


def test_left_handed_helix_has_negative_torsion():
    a, h = sp.symbols("a h", positive=True)
    fr = B.frenet_frame(sp.Matrix([a * sp.cos(u), -a * sp.sin(u), h * u]), u)
    assert sp.simplify(fr["tau"] + h / (a**2 + h**2)) == 0


@DET
@given(st.floats(-1.5, 1.5), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0))
def test_frenet_relations_on_a_generic_curve(uu, c1, c2):
    res_t, res_n, res_b, res_tau, K_, tau_ = _generic_curve()(uu, c1, c2)
    if K_ < 1e-2:  # the normal is undefined at an inflection; stay away from it
        return
    for r_ in (res_t, res_n, res_b):
        assert np.max(np.abs(np.asarray(r_, dtype=float))) < FRENET_TOL / K_**2
    assert abs(res_tau) < FRENET_TOL / K_**2


def test_generic_curve_has_varying_curvature_and_torsion():
    """The generic-curve test above is not a helix in disguise."""
    f_ = _generic_curve()
    K0, tau0 = f_(0.1, 0.3, 0.2)[4:]
    K1, tau1 = f_(0.9, 0.3, 0.2)[4:]
    # 1e-2: changes far above rounding, so the curve is not a (general) helix
    assert abs(K1 - K0) > 1e-2 and abs(tau1 - tau0) > 1e-2 and abs(tau0 / K0 - tau1 / K1) > 1e-2


def test_plane_curve_has_zero_torsion():
    fr = B.frenet_frame(sp.Matrix([sp.cos(u) + u**2, u**3, 0]), u)
    assert sp.simplify(fr["tau"]) == 0


def test_b10_determinant_is_the_triple_product():
    b10 = next(e for e in B.ledger_entries() if e.eq == "B.10")
    assert sp.expand(b10.derived[0].rhs - b10.derived[1].rhs) == 0


# ----------------------------------------------------------------------------
# body frame relative to the Frenet frame (B.11-B.19), numerically
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _body_frame_rates():
    """Omega of a body frame turned by f(u) from (n, b) on the generic curve.

    zeta = t and, by Fig. B.1, n = sin f xi + cos f eta, b = -cos f xi + sin f eta, so
    xi = sin f n - cos f b and eta = cos f n + sin f b.  Omega comes from the skew
    matrix G^T G_s of the body frame G = [zeta xi eta] (II.10), independently of B.11-B.19.
    """
    c1, c2, f0, f1 = sp.symbols("c1 c2 f0 f1", real=True)
    R = sp.Matrix([sp.cos(u) + c1 * u**2, sp.sin(2 * u), u**3 / 5 + c2 * u])
    fr = B.frenet_frame(R, u)
    ang = f0 + f1 * u + u**2 / 3
    xi_ = sp.sin(ang) * fr["n"] - sp.cos(ang) * fr["b"]
    eta_ = sp.cos(ang) * fr["n"] + sp.sin(ang) * fr["b"]
    G = sp.Matrix.hstack(fr["t"], xi_, eta_)
    W = G.T * fr["d_ds"](G)
    Omega = [W[2, 1], W[0, 2], W[1, 0]]  # (zeta, xi, eta) from the hat matrix
    f_s = fr["d_ds"](ang)
    return sp.lambdify((u, c1, c2, f0, f1), [*Omega, fr["K"], fr["tau"], ang, f_s], "numpy", cse=True)


@DET
@given(st.floats(-1.5, 1.5), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(-3.0, 3.0), st.floats(-2.0, 2.0))
def test_body_frame_rates_obey_b14_b15_b19(uu, c1, c2, f0, f1):
    Om_zeta, Om_xi, Om_eta, K_, tau_, f_, f_s = _body_frame_rates()(uu, c1, c2, f0, f1)
    if K_ < 1e-2:  # Frenet frame undefined near an inflection
        return
    tol = FRENET_TOL / K_**2  # as for the Frenet residuals
    assert Om_xi == pytest.approx(-K_ * np.cos(f_), abs=tol)    # (B.14)
    assert Om_eta == pytest.approx(K_ * np.sin(f_), abs=tol)    # (B.15)
    assert Om_xi**2 + Om_eta**2 == pytest.approx(K_**2, abs=tol)  # (B.16)
    assert Om_zeta == pytest.approx(f_s + tau_, abs=tol)        # (B.19)


# ----------------------------------------------------------------------------
# B.20-B.28 at random curvatures
# ----------------------------------------------------------------------------
rigidity = st.floats(min_value=1.0, max_value=1.0e3)
curvature = st.floats(min_value=-2.0, max_value=2.0)


@DET
@given(rigidity, rigidity, curvature, curvature)
def test_b27_b28_at_random_curvature(EI1, EI2, Om_xi, Om_eta):
    if np.hypot(Om_xi, Om_eta) < 1e-3:  # f undefined for a straight rod
        return
    EI_xi, EI_eta = max(EI1, EI2), min(EI1, EI2)
    M_b, M_n, K_, f_ = B.bending_moment_tnb(EI_xi, EI_eta, Om_xi, Om_eta)
    # rigidities about n, b by App. A: the axis n is turned by pi/2 - f from xi
    EI_nn, EI_bb, EI_nb = A.rotate_rigidities(EI_xi, EI_eta, 0.0, np.pi / 2 - f_)
    tol = 1e-12 * EI_xi * max(K_, 1.0)  # rounding of a few products of the inputs
    assert M_b == pytest.approx(EI_bb * K_, abs=tol)    # (B.27)
    assert M_n == pytest.approx(-EI_nb * K_, abs=tol)   # (B.28)
    # and back: B.24, B.25 with phi = f - pi/2 recover the principal rigidities
    back = A.rotate_rigidities(EI_nn, EI_bb, EI_nb, f_ - np.pi / 2)
    assert back[0] == pytest.approx(EI_xi, abs=1e-12 * EI_xi)   # same rounding argument
    assert back[1] == pytest.approx(EI_eta, abs=1e-12 * EI_xi)
    assert abs(back[2]) < 1e-12 * EI_xi


@functools.lru_cache(maxsize=1)
def _derived_b22_b23():
    by_eq = {e.eq: e for e in B.ledger_entries()}
    Kf, ff = sp.symbols("K_ f_", real=True)
    exprs = [by_eq[k].derived.rhs.subs({B.K: Kf, B.f: ff}) for k in ("B.22", "B.23")]
    return sp.lambdify((S.EI_xi, S.EI_eta, Kf, ff), exprs, "numpy", cse=True)


@DET
@given(rigidity, rigidity, curvature, curvature)
def test_numeric_projection_matches_derived_b22_b23(EI1, EI2, Om_xi, Om_eta):
    if np.hypot(Om_xi, Om_eta) < 1e-3:  # f undefined for a straight rod
        return
    M_b, M_n, K_, f_ = B.bending_moment_tnb(EI1, EI2, Om_xi, Om_eta)
    M_b_d, M_n_d = _derived_b22_b23()(EI1, EI2, K_, f_)
    tol = 1e-12 * max(EI1, EI2) * max(K_, 1.0)  # rounding of a few products of the inputs
    assert M_b == pytest.approx(M_b_d, abs=tol)
    assert M_n == pytest.approx(M_n_d, abs=tol)


def test_rotationally_uniform_rod_has_no_normal_moment():
    M_b, M_n, K_, _ = B.bending_moment_tnb(5.0, 5.0, 0.3, -0.4)
    assert abs(M_n) < 1e-14 * 5.0       # rounding only (EI^nb = 0 exactly)
    assert M_b == pytest.approx(5.0 * K_, rel=1e-14)
