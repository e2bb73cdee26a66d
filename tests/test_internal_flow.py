"""Tests of derivation/internal_flow.py (seed II.10-II.12: II.65-II.90, II.95, II.97-II.102).

* the ledger entries validate, cover every number, and carry the expected statuses;
* II.73/II.74: a fluid particle riding a concrete moving helix (inextensible, so
  e = 0 exactly) is followed along s0 + c(t - t0); its acceleration by finite
  differences in t is compared with a + 2c omega x zeta + c^2 zeta_s from the closed
  forms, and the wall force with II.74; a stretched helix checks the exact form
  (terms in e, e_s, e_t) and shows that II.73 is only its limit;
* II.79-II.82: the fluid element's Euler angles phi(s0 + c(t - t0), t), ... are
  differentiated by finite differences and inserted in II.37-II.39, against
  omega + c Omega and its rate;
* II.88-II.90, II.100-II.102: finite differences of the inertial angular momenta.

All randomness is hypothesis with ``derandomize=True``.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp
from hypothesis import given, settings, strategies as st

from derivation import internal_flow as flow
from derivation import symbols as S
from derivation.angular_momentum import J_R_PRINCIPAL, OMEGA_S_FIELDS, OMEGA_T_FIELDS, riser_angular_momentum
from derivation.ledger import validate_entry
from derivation.rotation import rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t
DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=25, database=None)
# The fluid particle's label time t0 is fixed at 0; s0 and t are drawn.
T0 = 0.0

# --------------------------------------------------------------------------- #
# finite differences                                                          #
# --------------------------------------------------------------------------- #
#: Step of the 4th-order central differences below.
FD_STEP = 1e-3
#: First derivative, (-f(+2h) + 8f(+h) - 8f(-h) + f(-2h))/(12h): truncation h^4/30 |f^(5)|.
#: Along the fluid path the motions below oscillate at <= |c| k + w <~ 2*1.5 + 1.5 ~ 5 rad/s
#: with unit-order amplitudes, |f^(5)| <~ 3e3 * 3 ~ 1e4 -> ~3e-10; round-off ~ 1.5 eps|f|/h
#: ~ 1e-12.  FD1_TOL is ~300x that estimate and far below the O(0.1-1) terms under test.
FD1_TOL = 1e-7
#: Second derivative, (-f(+2h) + 16f(+h) - 30f(0) + 16f(-h) - f(-2h))/(12h^2): truncation
#: h^4/90 |f^(6)| ~ 1e-12/90 * 5e4 * 5 ~ 3e-11, round-off ~ (64/12) eps |f| / h^2 with
#: |f| <~ 10 (positions) -> ~1e-8.  FD2_TOL is 100x the round-off bound.
FD2_TOL = 1e-6


def d1(f, x: float, h: float = FD_STEP) -> np.ndarray:
    """4th-order central first difference of an array-valued f at x."""
    return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h)


def d2(f, x: float, h: float = FD_STEP) -> np.ndarray:
    """4th-order central second difference of an array-valued f at x."""
    return (-f(x + 2 * h) + 16 * f(x + h) - 30 * f(x) + 16 * f(x - h) - f(x - 2 * h)) / (12 * h * h)


def as_vec(x) -> np.ndarray:
    return np.asarray(x, dtype=float).reshape(-1)


# --------------------------------------------------------------------------- #
# ledger                                                                      #
# --------------------------------------------------------------------------- #
EXPECTED_NUMBERS = (
    [f"II.{n}" for n in range(65, 80)]
    + [f"II.{n}{suffix}" for n in (80, 81, 82) for suffix in ("", ".1", ".2", ".3")]
    + [f"II.{n}" for n in range(83, 91)]
    + ["II.95", "II.97", "II.98", "II.99", "II.100", "II.101", "II.102"]
)


def section_of(eq: str) -> str:
    n = int(eq.split(".")[1])
    return "II.10" if n <= 74 else "II.11" if n <= 90 else "II.12"


def test_ledger_entries_validate_and_cover_every_number():
    entries = flow.ledger_entries()
    assert [e.eq for e in entries] == EXPECTED_NUMBERS
    for e in entries:
        assert e.section == section_of(e.eq), e.eq
        validate_entry(e)  # raises when the declared status contradicts the computation


def test_ledger_statuses():
    status = {e.eq: e.status for e in flow.ledger_entries()}
    assert [eq for eq, st_ in status.items() if st_ == "corrected"] == ["II.67"]  # z-vec for zeta
    assert [eq for eq, st_ in status.items() if st_ == "approximation"] == ["II.65", "II.70", "II.73", "II.74"]
    for eq in ("II.79", "II.82", "II.88", "II.100", "II.101", "II.102"):
        assert status[eq] == "verified"


def _rhs_matrix(rel) -> sp.Matrix:
    rhs = rel.rhs
    return sp.Matrix(rhs) if isinstance(rhs, sp.MatrixBase) else sp.Matrix([rhs])


def test_approximations_reduce_only_in_the_limit():
    # The exact relations really contain the neglected strain terms: at e != 0 they
    # differ from the approximate ones (otherwise "approximation" would be vacuous).
    for e in flow.ledger_entries():
        if e.status == "approximation":
            assert _rhs_matrix(e.exact).doit() != _rhs_matrix(e.derived), e.eq


def test_chain_rule_coefficients():
    assert flow.chain_rule_coefficients() == (1, 2 * S.c, S.c ** 2)


def test_fluid_angular_velocity_is_omega_plus_c_Omega_in_euler_angles():
    # II.79 identically in the Euler angles, before any use of the rate fields.
    expected = rate_from_rotation(t) + S.c * rate_from_rotation(s)
    assert (flow.fluid_angular_velocity_euler() - expected).applyfunc(trig_reduce) == sp.zeros(3, 1)


def test_omega_s_elimination_is_omega_cross():
    # The content of II.54-II.56: Omega_t = omega_s + Omega x omega.
    W, w = OMEGA_S_FIELDS, OMEGA_T_FIELDS
    rel = flow.omega_s_elimination()
    for k in range(3):
        assert sp.expand(rel[w[k].diff(s)] - (W[k].diff(t) - W.cross(w)[k])) == 0


def test_internal_flow_force_pressure_gradient_term():
    a = sp.Matrix(sp.symbols("a_zeta a_xi a_eta", real=True))
    p_s = sp.Symbol("p_s", real=True)
    diff = flow.internal_flow_force(a, p_s=p_s) - flow.internal_flow_force(a)
    assert diff.applyfunc(sp.expand) == sp.Matrix([-S.A_i * p_s, 0, 0])


# --------------------------------------------------------------------------- #
# a moving helix                                                              #
# --------------------------------------------------------------------------- #
HELIX = sp.symbols("r_0 eps_r nu_r h_0 alpha_1 nu_a b_1 nu_b beta psi_1", real=True)


@functools.lru_cache(maxsize=None)
def helix():
    """Concrete riser motion R(s, t) in i, j, k, its strain e and Euler angles.

    A unit-speed helix of radius r(t) = r0 (1 + eps_r sin(nu_r t)) and pitch h0
    (k r = sqrt(1 - h0^2), so |H_sigma| = 1), reparametrised by
    g(s, t) = s + beta sin(s) sin(t), rotated by alpha(t) about i and translated:
    R = Q(alpha) H(g) + b.  Then |R_s| = g_s, e = beta cos(s) sin(t) exactly
    (beta = 0: inextensible).  phi, theta follow from zeta = R_s / (1 + e) (II.15.1-3),
    psi is a free smooth twist.
    """
    r0, eps_r, nu_r, h0, alpha1, nu_a, b1, nu_b, beta, psi1 = HELIX
    sig = sp.Symbol("sigma", real=True)
    r = r0 * (1 + eps_r * sp.sin(nu_r * t))
    k = sp.sqrt(1 - h0 ** 2) / r
    H = sp.Matrix([r * sp.cos(k * sig), r * sp.sin(k * sig), h0 * sig])
    alpha = alpha1 * sp.sin(nu_a * t)
    Q = sp.Matrix([[1, 0, 0], [0, sp.cos(alpha), -sp.sin(alpha)], [0, sp.sin(alpha), sp.cos(alpha)]])
    b = sp.Matrix([b1 * sp.sin(nu_b * t), b1 * sp.cos(nu_b * t), 0])
    g = s + beta * sp.sin(s) * sp.sin(t)
    R = Q * H.subs(sig, g) + b
    e = beta * sp.cos(s) * sp.sin(t)
    zeta = Q * H.diff(sig).subs(sig, g)  # = R_s / (1 + e)
    phi = sp.atan2(zeta[1], zeta[0])
    theta = -sp.asin(zeta[2])
    psi = psi1 * sp.sin(s - t / 2)
    return R, e, (phi, theta, psi)


def helix_field_map():
    R, e, angles = helix()
    amap = dict(zip((S.phi, S.theta, S.psi), angles))
    w = rate_from_rotation(t).subs(amap).doit()
    W = rate_from_rotation(s).subs(amap).doit()
    out = {OMEGA_T_FIELDS[k]: w[k] for k in range(3)}
    out.update({OMEGA_S_FIELDS[k]: W[k] for k in range(3)})
    out[S.e] = e
    return out, amap


A_SYM = sp.Matrix(sp.symbols("a_zeta a_xi a_eta", real=True))
P0, P1 = sp.symbols("p_0 p_1", real=True)


@functools.lru_cache(maxsize=None)
def helix_numeric():
    """Lambdified closed forms on the helix, each f(s, t, *HELIX, rho_i, A_i, c, p0, p1).

    Returns R, R_s, C, the body acceleration a = C R_tt, e, and the module's
    II.73 (approximate and exact) and II.74 with p = p0 + p1 s, p_s = p1.
    """
    R, e, angles = helix()
    fmap, amap = helix_field_map()
    C = rotation_matrix().subs(amap)
    a_body = C * R.diff(t, 2)
    args = (s, t, *HELIX, S.rho_i, S.A_i, S.c, P0, P1)
    a_map = dict(zip(A_SYM, a_body))

    def concrete(expr):
        return sp.Matrix(expr).subs(fmap).subs(a_map).subs(S.p, P0 + P1 * s).doit()

    lam = lambda ex: sp.lambdify(args, ex, "numpy", cse=True)  # noqa: E731
    return {
        "R": lam(R), "R_s": lam(R.diff(s)), "C": lam(C), "a": lam(a_body),
        "ii73": lam(concrete(flow.fluid_acceleration(A_SYM))),
        "ii73_exact": lam(concrete(flow.fluid_acceleration_exact(A_SYM))),
        "ii74": lam(concrete(flow.internal_flow_force(A_SYM, p_s=P1))),
    }


def helix_params(draw_beta):
    return st.tuples(
        st.floats(1.0, 2.0),  # r0
        st.floats(0.0, 0.3),  # eps_r
        st.floats(0.3, 1.2),  # nu_r
        st.floats(0.2, 0.5),  # h0: |zeta_k| <= 0.3 + 0.5 < 1, theta away from +-pi/2
        st.floats(-0.3, 0.3),  # alpha_1
        st.floats(0.3, 1.2),  # nu_a
        st.floats(-1.0, 1.0),  # b_1
        st.floats(0.3, 1.2),  # nu_b
        draw_beta,  # beta
        st.floats(-0.8, 0.8),  # psi_1
    )


#: c drawn away from 0 (both signs) so the Coriolis and centripetal terms are present.
flow_speed = st.one_of(st.floats(0.5, 1.5), st.floats(-1.5, -0.5))
fluid_props = st.tuples(st.floats(500.0, 1500.0), st.floats(0.01, 0.2))  # rho_i, A_i
label_time = st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))  # s0, t


def particle_acceleration_fd(num, hp, c, s0, t_val, consts):
    """Acceleration of the fluid particle s0 by finite differences of R(s0 + c(t - t0), t)."""
    return d2(lambda tt: as_vec(num["R"](s0 + c * (tt - T0), tt, *hp, *consts)), t_val)


@DETERMINISTIC
@given(hp=helix_params(st.just(0.0)), c=flow_speed, st_=label_time)
def test_ii73_fluid_acceleration_against_finite_differences(hp, c, st_):
    num = helix_numeric()
    s0, t_val = st_
    consts = (1000.0, 0.1, c, 0.0, 0.0)
    s_val = s0 + c * (t_val - T0)
    fd = particle_acceleration_fd(num, hp, c, s0, t_val, consts)
    C = np.asarray(num["C"](s_val, t_val, *hp, *consts), float)
    closed = C.T @ as_vec(num["ii73"](s_val, t_val, *hp, *consts))
    assert np.max(np.abs(fd - closed)) < FD2_TOL


@DETERMINISTIC
@given(hp=helix_params(st.just(0.0)), c=flow_speed, st_=label_time, props=fluid_props,
       pressure=st.tuples(st.floats(-1e5, 1e5), st.floats(-1e3, 1e3)))
def test_ii74_internal_flow_force_against_finite_differences(hp, c, st_, props, pressure):
    num = helix_numeric()
    s0, t_val = st_
    rho, area = props
    p0, p1 = pressure
    consts = (rho, area, c, p0, p1)
    s_val = s0 + c * (t_val - T0)

    def p_zeta(ss):  # p zeta in i, j, k at time t_val, zeta = R_s (e = 0)
        return (p0 + p1 * ss) * as_vec(num["R_s"](ss, t_val, *hp, *consts))

    # II.67 solved for F_i: -rho_i A_i R_i,tt - A_i (p zeta)_s, both by finite differences.
    fd = -rho * area * particle_acceleration_fd(num, hp, c, s0, t_val, consts) - area * d1(p_zeta, s_val)
    C = np.asarray(num["C"](s_val, t_val, *hp, *consts), float)
    closed = C.T @ as_vec(num["ii74"](s_val, t_val, *hp, *consts))
    # Scale: rho A <= 300 multiplies the acceleration error (FD2_TOL); A |p| <= 2e4 multiplies the
    # first-difference error of (p zeta)_s, relative size FD1_TOL.  Tolerance = sum of the two.
    tol = rho * area * FD2_TOL + area * (abs(p0) + 3 * abs(p1)) * FD1_TOL
    assert np.max(np.abs(fd - closed)) < tol


@DETERMINISTIC
@given(hp=helix_params(st.floats(0.05, 0.2)), c=flow_speed, st_=label_time)
def test_exact_fluid_acceleration_with_strain_against_finite_differences(hp, c, st_):
    # A stretched helix (e = beta cos(s) sin(t)): the exact form (terms in e, e_s, e_t)
    # matches the finite differences.
    num = helix_numeric()
    s0, t_val = st_
    consts = (1000.0, 0.1, c, 0.0, 0.0)
    s_val = s0 + c * (t_val - T0)
    fd = particle_acceleration_fd(num, hp, c, s0, t_val, consts)
    C = np.asarray(num["C"](s_val, t_val, *hp, *consts), float)
    exact = C.T @ as_vec(num["ii73_exact"](s_val, t_val, *hp, *consts))
    assert np.max(np.abs(fd - exact)) < FD2_TOL


def test_ii73_is_only_the_limit_of_the_exact_form():
    # Negative control at a stretched state: II.73 misses the strain terms by far more
    # than the FD tolerance, so the tests above can tell the two forms apart.
    num = helix_numeric()
    hp = (1.5, 0.2, 0.8, 0.3, 0.2, 0.7, 0.5, 0.9, 0.2, 0.4)
    c, s0, t_val = 1.2, 0.3, 0.9
    consts = (1000.0, 0.1, c, 0.0, 0.0)
    s_val = s0 + c * (t_val - T0)
    fd = particle_acceleration_fd(num, hp, c, s0, t_val, consts)
    C = np.asarray(num["C"](s_val, t_val, *hp, *consts), float)
    approx = C.T @ as_vec(num["ii73"](s_val, t_val, *hp, *consts))
    assert np.max(np.abs(fd - approx)) > 1e3 * FD2_TOL


def test_ii73_without_coriolis_fails():
    # Negative control on the inextensible helix: dropping 2c omega x zeta is detected.
    num = helix_numeric()
    hp = (1.5, 0.2, 0.8, 0.3, 0.2, 0.7, 0.5, 0.9, 0.0, 0.4)
    c, s0, t_val = 1.2, 0.3, 0.9
    consts = (1000.0, 0.1, c, 0.0, 0.0)
    s_val = s0 + c * (t_val - T0)
    fd = particle_acceleration_fd(num, hp, c, s0, t_val, consts)
    C = np.asarray(num["C"](s_val, t_val, *hp, *consts), float)
    a_only = C.T @ as_vec(num["a"](s_val, t_val, *hp, *consts))
    full = C.T @ as_vec(num["ii73"](s_val, t_val, *hp, *consts))
    assert np.max(np.abs(fd - full)) < FD2_TOL  # the full form passes at this state
    assert np.max(np.abs(fd - a_only)) > 1e3 * FD2_TOL  # a alone (no 2c omega x zeta + c^2 zeta_s) fails


# --------------------------------------------------------------------------- #
# fluid element rotation (II.79-II.90)                                         #
# --------------------------------------------------------------------------- #
AMP = sp.symbols("a_1 a_2 a_3", real=True)
WAVE = sp.symbols("k_1 k_2 k_3", real=True)
FREQ = sp.symbols("w_1 w_2 w_3", real=True)
ANGLE_PARAMS = AMP + WAVE + FREQ
INERTIA = J_R_PRINCIPAL + flow.JI_PRINCIPAL


def concrete_angles():
    """Euler angle fields (phi, theta, psi)(s, t); |theta| <= 0.8 < pi/2."""
    a1, a2, a3 = AMP
    k1, k2, k3 = WAVE
    w1, w2, w3 = FREQ
    return (a1 * sp.sin(k1 * s + w1 * t) + sp.Rational(3, 10) * t,
            sp.Rational(1, 5) + a2 * sp.cos(k2 * s - w2 * t),
            a3 * sp.sin(k3 * s + w3 * t) + s / 2)


@functools.lru_cache(maxsize=None)
def rotation_numeric():
    """Lambdified closed forms on the angle fields, each f(s, t, *ANGLE_PARAMS, c, *INERTIA)."""
    amap = dict(zip((S.phi, S.theta, S.psi), concrete_angles()))
    w = rate_from_rotation(t).subs(amap).doit()
    W = rate_from_rotation(s).subs(amap).doit()
    fmap = {OMEGA_T_FIELDS[k]: w[k] for k in range(3)}
    fmap.update({OMEGA_S_FIELDS[k]: W[k] for k in range(3)})
    args = (s, t, *ANGLE_PARAMS, S.c, *INERTIA)
    lam = lambda ex: sp.lambdify(args, sp.Matrix(ex).subs(fmap).doit(), "numpy", cse=True)  # noqa: E731
    # J_R = J - J_i inside dHC_dt: evaluate it with J = J_R + J_i (II.97-II.99).
    total = {S.J_zeta: S.J_R_zeta + S.Ji_zeta, S.J_xi: S.J_R_xi + S.Ji_xi, S.J_eta: S.J_R_eta + S.Ji_eta}
    return {
        "angles": sp.lambdify(args, sp.Matrix(concrete_angles()), "numpy"),
        "C": sp.lambdify(args, rotation_matrix().subs(amap), "numpy"),
        "omega": lam(w), "H_R": lam(riser_angular_momentum()),
        "ii80": lam(flow.fluid_angular_velocity()),
        "ii81": lam(flow.fluid_angular_acceleration_unreduced()),
        "ii82": lam(flow.fluid_angular_acceleration()),
        "dHi": lam(flow.dHi_dt()),
        "dHC": lam(flow.dHC_dt().subs(total)),
    }


def rates_ii37_to_ii39(angles, rates) -> np.ndarray:
    """omega from the Euler angles and their time rates, II.37-II.39 as printed."""
    phi, theta, psi = angles
    phi_t, theta_t, psi_t = rates
    return np.array([
        psi_t - phi_t * np.sin(theta),
        theta_t * np.cos(psi) + phi_t * np.cos(theta) * np.sin(psi),
        -theta_t * np.sin(psi) + phi_t * np.cos(theta) * np.cos(psi),
    ])


def fluid_angles(num, args_tail, c, s0):
    """phi^f, theta^f, psi^f (s0, t) = angle fields at (s0 + c(t - t0), t) (II.76-II.78)."""
    return lambda tt: as_vec(num["angles"](s0 + c * (tt - T0), tt, *args_tail))


def fluid_omega_fd(num, args_tail, c, s0, tt):
    """omega^f by II.37-II.39 with the fluid angles' rates from finite differences."""
    ang = fluid_angles(num, args_tail, c, s0)
    return rates_ii37_to_ii39(ang(tt), d1(ang, tt))


angle_params = st.tuples(st.floats(-0.8, 0.8), st.floats(-0.6, 0.6), st.floats(-0.8, 0.8),
                         *[st.floats(0.3, 1.2)] * 6)
inertias = st.tuples(*[st.floats(0.1, 3.0)] * 6)


@DETERMINISTIC
@given(ap=angle_params, c=flow_speed, st_=label_time)
def test_ii79_fluid_angular_velocity_against_finite_differences(ap, c, st_):
    num = rotation_numeric()
    s0, t_val = st_
    tail = (*ap, c, *(1.0,) * 6)
    s_val = s0 + c * (t_val - T0)
    fd = fluid_omega_fd(num, tail, c, s0, t_val)
    closed = as_vec(num["ii80"](s_val, t_val, *tail))
    assert np.max(np.abs(fd - closed)) < FD1_TOL
    # II.79 is not omega alone: c Omega is present at these states (|c| >= 0.5, twist s/2).
    assert np.max(np.abs(fd - as_vec(num["omega"](s_val, t_val, *tail)))) > 1e3 * FD1_TOL


#: Nested differences (omega^f by d1 at t +- 2h, then d1 again): the inner error ~3e-10
#: is differenced over 12h (~2.5e-7 worst case if it did not vary smoothly; it does, so
#: it contributes O(h^4) again) and the round-off grows to ~ eps/h^2 ~ 2e-10.  The outer
#: truncation is as FD1_TOL.  A tenfold margin over FD1_TOL covers the worst case.
NESTED_TOL = 10 * FD1_TOL


@DETERMINISTIC
@given(ap=angle_params, c=flow_speed, st_=label_time)
def test_ii81_ii82_fluid_angular_acceleration_against_finite_differences(ap, c, st_):
    num = rotation_numeric()
    s0, t_val = st_
    tail = (*ap, c, *(1.0,) * 6)
    s_val = s0 + c * (t_val - T0)
    fd = d1(lambda tt: fluid_omega_fd(num, tail, c, s0, tt), t_val)
    ii81 = as_vec(num["ii81"](s_val, t_val, *tail))
    ii82 = as_vec(num["ii82"](s_val, t_val, *tail))
    assert np.max(np.abs(fd - ii81)) < NESTED_TOL
    assert np.max(np.abs(fd - ii82)) < NESTED_TOL


def inertial_fluid_momentum(num, tail, c, s0, Ji):
    """H_i in i, j, k along the particle: C^f(t)^T diag(J_i) omega^f(t) (II.84-II.87)."""
    def H(tt):
        s_here = s0 + c * (tt - T0)
        Cf = np.asarray(num["C"](s_here, tt, *tail), float)  # C at the particle = C^f (II.76-78)
        return Cf.T @ (np.asarray(Ji) * fluid_omega_fd(num, tail, c, s0, tt))
    return H


@DETERMINISTIC
@given(ap=angle_params, c=flow_speed, st_=label_time, J=inertias)
def test_dHi_dt_against_finite_differences(ap, c, st_, J):
    num = rotation_numeric()
    s0, t_val = st_
    tail = (*ap, c, *J)
    s_val = s0 + c * (t_val - T0)
    Ji = J[3:]
    C = np.asarray(num["C"](s_val, t_val, *tail), float)
    fd = C @ d1(inertial_fluid_momentum(num, tail, c, s0, Ji), t_val)
    closed = as_vec(num["dHi"](s_val, t_val, *tail))
    # J_i <= 3 scales the nested-difference error.
    assert np.max(np.abs(fd - closed)) < 3 * NESTED_TOL


@DETERMINISTIC
@given(ap=angle_params, c=flow_speed, st_=label_time, J=inertias)
def test_dHC_dt_against_finite_differences(ap, c, st_, J):
    # H_C = H_R + H_i (II.95): the riser part moves with the section at fixed s, the fluid
    # part with the particle; each is differentiated where it belongs, then added.
    num = rotation_numeric()
    s0, t_val = st_
    tail = (*ap, c, *J)
    s_val = s0 + c * (t_val - T0)
    C = np.asarray(num["C"](s_val, t_val, *tail), float)

    def riser(tt):
        return np.asarray(num["C"](s_val, tt, *tail), float).T @ as_vec(num["H_R"](s_val, tt, *tail))

    fd = C @ (d1(riser, t_val) + d1(inertial_fluid_momentum(num, tail, c, s0, J[3:]), t_val))
    closed = as_vec(num["dHC"](s_val, t_val, *tail))
    assert np.max(np.abs(fd - closed)) < 6 * NESTED_TOL  # two parts, inertias <= 3 each
