"""Position, velocity and acceleration of the centroid C (seed II.5, II.6: II.21-II.35).

Derivation, from first principles:

1. Position and tangent (II.21-II.27).  R = [x, y, z] . U (II.21).  The body axis
   zeta is the unit tangent of the centreline, zeta = R_{s*} (II.22): the cross
   sections stay normal to the centreline and s* is its arc length.  The
   centreline is labelled by the unstretched arc length s, so by the chain rule
   R_s = R_{s*} s*_s, and with the strain e = s*_s - 1 (II.23)
   zeta = R_s / (1 + e) (II.24).  Since zeta is the first row of C (II.14, II.15),
   R_s = (1 + e) [c_11, c_12, c_13] (II.25-II.27).

2. The rate rule for a vector given by body components (II.30, used again for
   II.42 and II.61).  A vector X = sum_k X^k e_k, with (e_1, e_2, e_3) =
   (zeta, xi, eta), changes along a variable v (= t or s) as
   X_v = sum_k X^k_v e_k + sum_k X^k (e_k)_v.  The triad is rigid, so
   (e_k)_v = rate x e_k with rate = omega (v = t, II.31) or Omega (v = s, II.41);
   then sum_k X^k (rate x e_k) = rate x X and the body components of X_v are
   X^k_v + (rate x X)^k.  :func:`frame_rate_matrix` writes (e_k)_v = sum_j W_kj e_j
   with W_kj = e_j . (rate x e_k); :func:`body_derivative` uses it.  The rule is
   checked against direct differentiation of C^T X with the Euler-angle form of
   the rate (rotation.rate_from_rotation) by :func:`frame_rule_residual` and
   :func:`time_rate_rule_residual`.

3. Acceleration (II.28-II.35).  a = R_tt (II.28); with v = [v^zeta, v^xi, v^eta] . U''
   (II.29) the rule of step 2 with v = t gives a = [v_t] . U'' + omega x v (II.30)
   and its components II.33-II.35.
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry
from .rotation import OMEGA_T_FIELDS, body_triad, rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t

#: Body unit vectors zeta, xi, eta as body-component columns.
BODY_UNITS = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))
#: Velocity of C, body components [v^zeta, v^xi, v^eta] (II.29).
V_FIELDS = sp.Matrix([S.v_zeta, S.v_xi, S.v_eta])
#: Position of C, inertial components [x, y, z] (II.21).
R_FIELDS = sp.Matrix([S.x, S.y, S.z])

_COMPONENTS = ("zeta", "xi", "eta")


def vector_symbols(name: str, components=_COMPONENTS) -> sp.Matrix:
    """A column of plain symbols ``name_zeta, name_xi, name_eta`` standing for a vector's components."""
    return sp.Matrix([sp.Symbol(f"{name}_{c}", real=True) for c in components])


def seed_rate_components(var) -> sp.Matrix:
    """The seed's printed Euler-angle forms of Omega (II.18-II.20, ``var = s``) or
    omega (II.37-II.39, ``var = t``), typed from the seed, shape (3, 1).

    Used where a printed vector relation contains Omega or omega, so that the
    ledger entry checks that relation against direct differentiation of C with
    the paper's own expressions for the rates (both verified in rotation.py).
    """
    ph, th, ps = S.phi.diff(var), S.theta.diff(var), S.psi.diff(var)
    sin, cos = sp.sin, sp.cos
    return sp.Matrix([
        ps - ph * sin(S.theta),
        th * cos(S.psi) + ph * cos(S.theta) * sin(S.psi),
        -th * sin(S.psi) + ph * cos(S.theta) * cos(S.psi),
    ])


# ----------------------------------------------------------------------------
# step 1: position and tangent
# ----------------------------------------------------------------------------
def position_rates(e) -> sp.Matrix:
    """[x_s, y_s, z_s] = (1 + e) zeta with zeta the first row of C (II.25-II.27).

    Parameters
    ----------
    e : sympy expression
        The centreline strain (II.23), e.g. ``S.e`` or ``S.T / S.EA`` (II.13).

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        Inertial components of R_s in terms of the Euler-angle fields and ``e``.
    """
    zeta, _, _ = body_triad(rotation_matrix())
    return (1 + e) * zeta


@functools.lru_cache(maxsize=None)
def tangent_from_chain_rule() -> sp.Matrix:
    """zeta = R_s / (1 + e) (II.24), derived from zeta = R_{s*} (II.22) and e = s*_s - 1 (II.23).

    The centreline is written R(s, t) = X(s*(s, t), t) with X parametrised by the
    stretched arc length; SymPy's chain rule gives R_s = X_{s*} s*_s, solved for
    X_{s*} (= zeta by II.22), and s*_s is eliminated with II.23.

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        zeta in terms of Derivative(x, s), ... and the strain field ``S.e``.
    """
    sstar_s = sp.Symbol("sstar_s", positive=True)   # stands for Derivative(s*, s)
    X_sstar = sp.Symbol("X_sstar", real=True)       # stands for R_{s*} = zeta (II.22)
    out = []
    for coord in ("x", "y", "z"):
        X = sp.Function(f"{coord.upper()}_of_sstar", real=True)
        composite_s = X(S.s_star, t).diff(s)        # SymPy's chain rule
        # The chain rule must have produced exactly X_{s*} * s*_s: check, do not assume.
        factor = sp.simplify(composite_s / S.s_star.diff(s))
        assert factor == sp.Derivative(X(S.s_star, t), S.s_star), factor
        # R_s = X_{s*} s*_s solved for X_{s*} = zeta_k
        R_s = S.FIELDS[coord].diff(s)
        out.append(sp.solve(sp.Eq(R_s, X_sstar * sstar_s), X_sstar)[0])
    e_sol = sp.solve(sp.Eq(S.e, sstar_s - 1), sstar_s)[0]   # II.23 solved for s*_s
    return sp.Matrix(out).subs(sstar_s, e_sol)


# ----------------------------------------------------------------------------
# step 2: the rate rule
# ----------------------------------------------------------------------------
def frame_rate_matrix(rate: sp.Matrix) -> sp.Matrix:
    """W with (e_k)_v = sum_j W_kj e_j when (e_k)_v = rate x e_k (II.30, II.41).

    Parameters
    ----------
    rate : sympy.Matrix, shape (3, 1)
        Body components of omega (v = t) or Omega (v = s).

    Returns
    -------
    sympy.Matrix, shape (3, 3)
        W_kj = e_j . (rate x e_k), skew-symmetric.
    """
    return sp.Matrix(3, 3, lambda k, j: BODY_UNITS[j].dot(rate.cross(BODY_UNITS[k])))


def body_derivative(components: sp.Matrix, var, rate: sp.Matrix) -> sp.Matrix:
    """Body components of X_var for X = sum_k X^k e_k (module docstring, step 2).

    X_var = sum_k X^k_var e_k + sum_k X^k (e_k)_var, and the body components of
    sum_k X^k (e_k)_var are W^T X with W = :func:`frame_rate_matrix`.

    Parameters
    ----------
    components : sympy.Matrix, shape (3, 1)
        [X^zeta, X^xi, X^eta].
    var : sympy.Symbol
        ``t`` (rate = omega) or ``s`` (rate = Omega).
    rate : sympy.Matrix, shape (3, 1)
        Body components of the triad's rotation rate along ``var``.

    Returns
    -------
    sympy.Matrix, shape (3, 1)
    """
    return components.diff(var) + frame_rate_matrix(rate).T * components


@functools.lru_cache(maxsize=None)
def frame_rule_residual(var) -> sp.Matrix:
    """C_var - W(rate) C with the rate from the Euler angles; zero iff (e_k)_var = rate x e_k.

    Row k of C holds the inertial components of e_k, so row k of W C is
    sum_j W_kj e_j.  The rate is rotation.rate_from_rotation(var) (II.18-II.20 for
    s, II.37-II.39 for t).  Returns the trig-reduced 3x3 residual (zero when the
    rule holds).
    """
    C = rotation_matrix()
    W = frame_rate_matrix(rate_from_rotation(var))
    return (C.diff(var) - W * C).applyfunc(trig_reduce)


@functools.lru_cache(maxsize=None)
def time_rate_rule_residual() -> tuple[sp.Matrix, sp.Matrix]:
    """The rate rule II.30 against direct differentiation, in both frames.

    With omega from the Euler angles (rotation.rate_from_rotation(t)):

    * body:     C (C^T v)_t - (v_t + omega x v)
    * inertial: (C^T v)_t - C^T (v_t + omega x v)

    Returns
    -------
    (sympy.Matrix, sympy.Matrix), each shape (3, 1), trig-reduced; zero when the rule holds.
    """
    C = rotation_matrix()
    omega = rate_from_rotation(t)
    direct = (C.T * V_FIELDS).diff(t)
    rule_body = V_FIELDS.diff(t) + omega.cross(V_FIELDS)
    body = (C * direct - rule_body).applyfunc(trig_reduce)
    inertial = (direct - C.T * rule_body).applyfunc(trig_reduce)
    return body, inertial


# ----------------------------------------------------------------------------
# step 3: acceleration
# ----------------------------------------------------------------------------
def body_acceleration() -> sp.Matrix:
    """[a^zeta, a^xi, a^eta] of the centroid (II.33-II.35), shape (3, 1).

    The rate rule (II.30) applied to v = [v^zeta, v^xi, v^eta] . U'' (II.29) with
    the angular velocity omega = [omega^zeta, omega^xi, omega^eta] . U'' (II.31);
    in terms of the fields v_*, omega_* and Derivative(v_*, t).
    """
    return body_derivative(V_FIELDS, t, OMEGA_T_FIELDS)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def _expansion_on(triad, components) -> sp.Matrix:
    """sum_k components[k] * triad[k]: the product [c1, c2, c3] . U'' written out term by term."""
    return sum((components[k] * triad[k] for k in range(3)), sp.zeros(3, 1))


@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    C = rotation_matrix()
    triad = body_triad(C)
    sin, cos = sp.sin, sp.cos
    e = S.e
    out: list[LedgerEntry] = []

    # II.21 position vector
    R_vec = sp.Matrix(sp.symbols("R_x R_y R_z", real=True))
    ijk = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))
    out.append(LedgerEntry(
        "II.21", "II.5", "position vector of the centroid C, R = [x, y, z] . U", "definition",
        sp.Eq(R_vec, _expansion_on(ijk, R_FIELDS)), sp.Eq(R_vec, sp.eye(3).T * R_FIELDS),
        "Defines the inertial coordinates x, y, z of C; [x, y, z] . U is U^T [x, y, z] with U = [i, j, k]^T."))

    # II.22 zeta is the unit tangent
    sigma = sp.Symbol("sigma", real=True)   # stretched arc length as an independent variable
    X_of_sigma = sp.Matrix([sp.Function(f"{c}_of_sstar", real=True)(sigma, t) for c in ("X", "Y", "Z")])
    zeta_sym = vector_symbols("zetavec", ("x", "y", "z"))
    out.append(LedgerEntry(
        "II.22", "II.5", "zeta is the unit tangent, zeta = R_{s*}", "definition",
        sp.Eq(zeta_sym, X_of_sigma.diff(sigma)), sp.Eq(zeta_sym, X_of_sigma.diff(sigma)),
        "Kinematic hypothesis: the body axis zeta (first row of C) is the tangent of the centreline "
        "(cross sections stay normal to it). R_{s*} is a unit vector because s* is arc length "
        "(sigma here), consistent with |zeta| = 1 (tests: C orthogonal)."))

    # II.23 strain
    out.append(LedgerEntry(
        "II.23", "II.5", "centreline strain e = s*_s - 1", "definition",
        sp.Eq(e, S.s_star.diff(s) - 1), sp.Eq(e, S.s_star.diff(s) - 1),
        "Defines e. (Section II.2 prints 'e = s* - 1' without the subscript s; II.23 has it.)"))

    # II.24 tangent from R_s
    R_s = R_FIELDS.diff(s)
    out.append(LedgerEntry(
        "II.24", "II.5", "zeta = R_s / (1 + e)", "verified",
        sp.Eq(zeta_sym, R_s / (1 + e)), sp.Eq(zeta_sym, tangent_from_chain_rule()),
        "Chain rule R_s = R_{s*} s*_s (SymPy, R = X(s*(s,t), t)) with II.22 and II.23."))

    # II.25-II.27 position rates
    pos = position_rates(e)
    printed_pos = [(1 + e) * cos(S.theta) * cos(S.phi), (1 + e) * cos(S.theta) * sin(S.phi),
                   -(1 + e) * sin(S.theta)]
    for k, (coord, eq) in enumerate(zip(("x", "y", "z"), ("II.25", "II.26", "II.27"))):
        out.append(LedgerEntry(
            eq, "II.5", f"{coord}_s from the strain and the Euler angles", "verified",
            sp.Eq(S.FIELDS[coord].diff(s), printed_pos[k]), sp.Eq(S.FIELDS[coord].diff(s), pos[k]),
            f"II.24 solved for R_s = (1 + e) zeta, with zeta the first row of C (II.15.{k + 1})."))

    # II.28 acceleration as R_tt
    a_vec = sp.Matrix(sp.symbols("a_x a_y a_z", real=True))
    out.append(LedgerEntry(
        "II.28", "II.6", "absolute acceleration a = [x_tt, y_tt, z_tt] . U", "definition",
        sp.Eq(a_vec, sp.Matrix([S.x.diff(t, 2), S.y.diff(t, 2), S.z.diff(t, 2)])),
        sp.Eq(a_vec, R_FIELDS.diff(t, 2)),
        "The acceleration of C is the second time derivative of R (II.21) in the inertial frame."))

    # II.29 velocity in body components
    v_vec = R_FIELDS.diff(t)
    out.append(LedgerEntry(
        "II.29", "II.6", "velocity of C in body components, v = [v^zeta, v^xi, v^eta] . U''", "definition",
        sp.Eq(v_vec, _expansion_on(triad, V_FIELDS)), sp.Eq(v_vec, C.T * V_FIELDS),
        "Defines v^zeta, v^xi, v^eta as the components of v = R_t on zeta, xi, eta. The OCR prints "
        "U^{i'} for U'' (also in II.30). The nomenclature's 'v = [v^xi, v^eta, v^zeta] . U' is garbled: "
        "wrong order of the components and U (inertial) instead of U''."))

    # II.30 the rate rule, checked against direct differentiation with II.37-II.39
    a_body_sym = vector_symbols("a")
    omega_seed = seed_rate_components(t)
    out.append(LedgerEntry(
        "II.30", "II.6", "a = [v_t] . U'' + omega x [v] . U''", "verified",
        sp.Eq(a_body_sym, V_FIELDS.diff(t) + omega_seed.cross(V_FIELDS)),
        sp.Eq(a_body_sym, (C * (C.T * V_FIELDS).diff(t)).applyfunc(trig_reduce)),
        "Projected on U'' (C is invertible, so the vector relation holds iff its zeta, xi, eta "
        "components do). Derived by differentiating v = C^T [v^zeta, v^xi, v^eta] in t directly "
        "(Euler angles) and projecting with C; printed side uses omega as printed in II.37-II.39. "
        "OCR: U^{i'} read as U''."))

    # II.31, II.32 body components of omega and a
    omega_vec = sp.Matrix(sp.symbols("omega_x omega_y omega_z", real=True))
    out.append(LedgerEntry(
        "II.31", "II.6", "omega = [omega^zeta, omega^xi, omega^eta] . U''", "definition",
        sp.Eq(omega_vec, _expansion_on(triad, OMEGA_T_FIELDS)), sp.Eq(omega_vec, C.T * OMEGA_T_FIELDS),
        "Defines the body components of the angular velocity; in Euler angles they are II.37-II.39."))
    out.append(LedgerEntry(
        "II.32", "II.6", "a = [a^zeta, a^xi, a^eta] . U''", "definition",
        sp.Eq(a_vec, _expansion_on(triad, a_body_sym)), sp.Eq(a_vec, C.T * a_body_sym),
        "Defines the body components of the acceleration."))

    # II.33-II.35 components
    acc = body_acceleration()
    vz, vx, ve = V_FIELDS
    wz, wx, we = OMEGA_T_FIELDS
    printed_acc = [vz.diff(t) + wx * ve - we * vx,
                   vx.diff(t) + we * vz - wz * ve,
                   ve.diff(t) + wz * vx - wx * vz]
    for k, eq in enumerate(("II.33", "II.34", "II.35")):
        out.append(LedgerEntry(
            eq, "II.6", f"a^{_COMPONENTS[k]} in body components", "verified",
            sp.Eq(a_body_sym[k], printed_acc[k]), sp.Eq(a_body_sym[k], acc[k]),
            "Rate rule (e_k)_t = omega x e_k applied to v (body_derivative: v_t + W^T v)."))
    return tuple(out)


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.21-II.35."""
    return list(_entries())
