"""Geometric compatibility (seed II.7, II.8: II.40-II.47, II.54-II.56).

Derivation, from first principles:

1. Frame rates along s (II.41, II.43).  The triad at s + ds is the triad at s
   turned through the small rotation d phi: by Rodrigues' formula the rotated
   vector is e + sin|d phi| n x e + (1 - cos|d phi|) n x (n x e), whose first-order
   part is d e = d phi x e (II.43, :func:`infinitesimal_rotation_change`).
   Dividing by ds with Omega = phi_s (II.10) gives (e_k)_s = Omega x e_k (II.41),
   checked here against d/ds of the rows of C with II.18-II.20.

2. Velocity compatibility (II.40, II.42, II.45-II.47).  R_s = (1 + e) zeta (II.24);
   differentiating in t, with R_t = v and R_st = R_ts,
   v_s = e_t zeta + (1 + e) zeta_t = e_t zeta + (1 + e) omega x zeta (II.40).
   The rate rule (kinematics, step 2) along s gives
   v_s = [v_s^k] . U'' + Omega x v (II.42).  Equating the body components of both
   gives II.45-II.47; :func:`velocity_s` solves them for [v^k_s].

3. Omega-omega compatibility (II.54-II.56) from the equality of the frame's mixed
   partials, (e_k)_st = (e_k)_ts:

   (a) vector route (:func:`mixed_partial_equations`): (e_k)_s = Omega x e_k and
       (e_k)_t = omega x e_k give
       (e_k)_st = Omega_t x e_k + Omega x (omega x e_k),
       (e_k)_ts = omega_s x e_k + omega x (Omega x e_k),
       where Omega_t, omega_s are inertial derivatives.  By the Jacobi identity
       Omega x (omega x e) - omega x (Omega x e) = (Omega x omega) x e, so
       (Omega_t - omega_s + Omega x omega) x e_k = 0 for every k, i.e.
       Omega_t - omega_s = omega x Omega (inertial derivatives).  Body components
       (rate rule): Omega_t -> [Omega^k_t] + omega x Omega and
       omega_s -> [omega^k_s] + Omega x omega, hence
       [Omega^k_t] - [omega^k_s] = Omega x omega (II.54-II.56).  The code does this
       mechanically: it applies body_derivative twice to each e_k in both orders
       and solves the nine equations.
   (b) Euler-angle route (:func:`mixed_partial_residual_euler`): differentiate
       II.18-II.20 in t and II.37-II.39 in s and check that the difference equals
       Omega x omega identically in the angles (the strong check).
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .kinematics import BODY_UNITS, V_FIELDS, vector_symbols, body_derivative, seed_rate_components
from .ledger import LedgerEntry
from .rotation import OMEGA_FIELDS, OMEGA_T_FIELDS, body_triad, rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t
_COMPONENTS = ("zeta", "xi", "eta")


# ----------------------------------------------------------------------------
# step 1: frame rates along s
# ----------------------------------------------------------------------------
def _skew(vec: sp.Matrix) -> sp.Matrix:
    """[vec]_x, the matrix with [vec]_x w = vec x w."""
    a, b, c = vec
    return sp.Matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])


def infinitesimal_rotation_change(dphi: sp.Matrix, vec: sp.Matrix) -> sp.Matrix:
    """First-order change of ``vec`` under the rotation vector ``dphi`` (II.43).

    Rodrigues: Rot(w) = I + A(|w|) [w]_x + B(|w|) [w]_x^2 with A(x) = sin(x)/x and
    B(x) = (1 - cos(x))/x^2.  With w = eps * dphi the change Rot(w) vec - vec is
    expanded to first order in eps (d/d eps at eps = 0), then eps is set to 1
    (dphi is the infinitesimal angle).  A and B are kept as functions of
    x = eps |dphi| so that only their values at x = 0 (limits) are needed.

    Returns
    -------
    sympy.Matrix, shape (3, 1)
    """
    eps, x_ = sp.symbols("eps x", positive=True)
    A_fn, B_fn = sp.Function("A_rod"), sp.Function("B_rod")
    K = _skew(dphi)
    norm = sp.sqrt(sum(c_ ** 2 for c_ in dphi))
    rot = sp.eye(3) + A_fn(eps * norm) * eps * K + B_fn(eps * norm) * eps ** 2 * K * K
    first_order = (rot * vec - vec).diff(eps).subs(eps, 0).doit()
    values_at_zero = {A_fn(0): sp.limit(sp.sin(x_) / x_, x_, 0),
                      B_fn(0): sp.limit((1 - sp.cos(x_)) / x_ ** 2, x_, 0)}
    return first_order.subs(values_at_zero).applyfunc(sp.expand)


@functools.lru_cache(maxsize=None)
def triad_s_derivatives() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Body components of (zeta_s, xi_s, eta_s): C times d/ds of each row of C, trig-reduced.

    In Euler-angle fields and their s-derivatives; compared with Omega x e_k in II.41.
    """
    C = rotation_matrix()
    rows = body_triad(C)
    return tuple((C * r.diff(s)).applyfunc(trig_reduce) for r in rows)


# ----------------------------------------------------------------------------
# step 2: velocity compatibility
# ----------------------------------------------------------------------------
def strain_rate_side(e) -> sp.Matrix:
    """Body components of v_s = ((1 + e) zeta)_t by the rate rule in t (II.40), shape (3, 1)."""
    return body_derivative(sp.Matrix([1 + e, 0, 0]), t, OMEGA_T_FIELDS)


def velocity_side() -> sp.Matrix:
    """Body components of v_s by the rate rule in s (II.42), shape (3, 1)."""
    return body_derivative(V_FIELDS, s, OMEGA_FIELDS)


def compatibility_equations(e) -> list[sp.Equality]:
    """II.45-II.47: the body components of II.42 equated to those of II.40.

    Parameters
    ----------
    e : sympy expression
        The centreline strain (II.23), e.g. ``S.e`` or ``S.T / S.EA``.
    """
    lhs, rhs = velocity_side(), strain_rate_side(e)
    return [sp.Eq(lhs[k], rhs[k]) for k in range(3)]


def velocity_s(e) -> sp.Matrix:
    """[v^zeta_s, v^xi_s, v^eta_s] solved from II.45-II.47, shape (3, 1).

    Parameters
    ----------
    e : sympy expression
        The centreline strain; its time derivative enters as ``Derivative(e, t)``
        (e.g. ``Derivative(T, t)/EA`` for ``e = T/EA``).

    Returns
    -------
    sympy.Matrix
        In terms of e, e_t, the Omega, omega and v fields.
    """
    unknowns = list(V_FIELDS.diff(s))
    placeholders = [sp.Dummy(f"v{c}_s") for c in _COMPONENTS]
    eqs = [eq.subs(dict(zip(unknowns, placeholders))) for eq in compatibility_equations(e)]
    sol = sp.solve(eqs, placeholders, dict=True)[0]
    return sp.Matrix([sp.expand(sol[p_]) for p_ in placeholders])


# ----------------------------------------------------------------------------
# step 3: Omega-omega compatibility
# ----------------------------------------------------------------------------
def jacobi_residual() -> sp.Matrix:
    """a x (b x c) - b x (a x c) - (a x b) x c for generic vectors; zero (step 3a)."""
    a, b, c = (vector_symbols(n) for n in ("jac_a", "jac_b", "jac_c"))
    return (a.cross(b.cross(c)) - b.cross(a.cross(c)) - a.cross(b).cross(c)).applyfunc(sp.expand)


@functools.lru_cache(maxsize=None)
def mixed_partial_equations() -> tuple[sp.Expr, ...]:
    """(e_k)_st - (e_k)_ts in body components for k = 1, 2, 3 (step 3a): nine expressions.

    Each e_k has constant body components; the rate rule is applied along s then
    t, and along t then s, with the Omega and omega fields.
    """
    out = []
    for unit in BODY_UNITS:
        st = body_derivative(body_derivative(unit, s, OMEGA_FIELDS), t, OMEGA_T_FIELDS)
        ts = body_derivative(body_derivative(unit, t, OMEGA_T_FIELDS), s, OMEGA_FIELDS)
        out.extend(sp.expand(x_) for x_ in (st - ts))
    return tuple(out)


def _solve_mixed_partials(unknowns) -> sp.Matrix:
    """Solve the nine mixed-partial equations for the three derivatives ``unknowns``."""
    placeholders = [sp.Dummy(f"u{k}") for k in range(3)]
    rep = dict(zip(unknowns, placeholders))
    eqs = [eq.subs(rep) for eq in mixed_partial_equations()]
    sol = sp.solve(eqs, placeholders, dict=True)
    if len(sol) != 1:
        raise ArithmeticError(f"mixed-partial equations: {len(sol)} solutions")
    # The system is overdetermined (nine equations, three unknowns): every equation must hold.
    assert all(sp.expand(eq.subs(sol[0])) == 0 for eq in eqs)
    return sp.Matrix([sp.expand(sol[0][p_]) for p_ in placeholders])


@functools.lru_cache(maxsize=None)
def omega_s() -> sp.Matrix:
    """[omega^zeta_s, omega^xi_s, omega^eta_s] = Omega_t - Omega x omega (II.54-II.56), shape (3, 1).

    Solved from the equality of the frame's mixed partials (module docstring, 3a);
    in terms of Derivative(Omega_*, t) and the Omega, omega fields.
    """
    return _solve_mixed_partials(list(OMEGA_T_FIELDS.diff(s)))


@functools.lru_cache(maxsize=None)
def Omega_t() -> sp.Matrix:
    """[Omega^zeta_t, Omega^xi_t, Omega^eta_t] from the mixed partials (the form printed in II.54-II.56)."""
    return _solve_mixed_partials(list(OMEGA_FIELDS.diff(t)))


@functools.lru_cache(maxsize=None)
def mixed_partial_residual_euler() -> sp.Matrix:
    """Omega_t - omega_s - Omega x omega with the Euler-angle forms (step 3b), trig-reduced.

    Omega from II.18-II.20 (differentiated in t), omega from II.37-II.39
    (differentiated in s), as computed by rotation.rate_from_rotation.  Zero
    identically when II.54-II.56 hold.
    """
    Om, om = rate_from_rotation(s), rate_from_rotation(t)
    return (Om.diff(t) - om.diff(s) - Om.cross(om)).applyfunc(trig_reduce)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    C = rotation_matrix()
    triad = body_triad(C)
    e = S.e
    e_t = e.diff(t)
    zeta_body = BODY_UNITS[0]
    Omega_seed, omega_seed = seed_rate_components(s), seed_rate_components(t)
    v_s_vec = vector_symbols("vs")   # body components of the vector v_s
    out: list[LedgerEntry] = []

    # II.40 by direct differentiation of (1 + e) zeta with the Euler angles
    direct_40 = (C * ((1 + e) * triad[0]).diff(t)).applyfunc(trig_reduce)
    out.append(LedgerEntry(
        "II.40", "II.7", "v_s = e_t zeta + (1 + e) omega x zeta", "verified",
        sp.Eq(v_s_vec, e_t * zeta_body + (1 + e) * omega_seed.cross(zeta_body)),
        sp.Eq(v_s_vec, direct_40),
        "Projected on U''. Derived as v_s = R_ts = R_st = ((1 + e) zeta)_t, differentiating the first "
        "row of C directly; printed side with omega as printed in II.37-II.39."))

    # II.41 frame rates along s
    d_triad = triad_s_derivatives()
    names = ("zetas", "xis", "etas")
    printed_41 = tuple(sp.Eq(vector_symbols(names[k]), Omega_seed.cross(BODY_UNITS[k])) for k in range(3))
    derived_41 = tuple(sp.Eq(vector_symbols(names[k]), d_triad[k]) for k in range(3))
    out.append(LedgerEntry(
        "II.41", "II.7", "zeta_s = Omega x zeta, xi_s = Omega x xi, eta_s = Omega x eta", "verified",
        printed_41, derived_41,
        "Projected on U''. Derived as C times d/ds of each row of C (Euler angles); printed side with "
        "Omega as printed in II.18-II.20."))

    # II.42 v_s by the rate rule along s, against direct differentiation
    direct_42 = (C * (C.T * V_FIELDS).diff(s)).applyfunc(trig_reduce)
    out.append(LedgerEntry(
        "II.42", "II.7", "v_s = [v_s] . U'' + Omega x [v] . U''", "verified",
        sp.Eq(v_s_vec, V_FIELDS.diff(s) + Omega_seed.cross(V_FIELDS)), sp.Eq(v_s_vec, direct_42),
        "Projected on U''. Derived by differentiating v = C^T [v^zeta, v^xi, v^eta] in s directly "
        "(Euler angles); printed side with Omega as printed in II.18-II.20."))

    # II.43 infinitesimal rotation
    dphi = vector_symbols("dphi")
    d_names = ("dzeta", "dxi", "deta")
    printed_43 = tuple(sp.Eq(vector_symbols(d_names[k]), dphi.cross(BODY_UNITS[k])) for k in range(3))
    derived_43 = tuple(sp.Eq(vector_symbols(d_names[k]), infinitesimal_rotation_change(dphi, BODY_UNITS[k]))
                       for k in range(3))
    out.append(LedgerEntry(
        "II.43", "II.7", "d zeta = d phi x zeta, d xi = d phi x xi, d eta = d phi x eta", "verified",
        printed_43, derived_43,
        "First-order part of Rodrigues' rotation by the vector d phi, in body components."))

    # II.44 body components of Omega
    Omega_vec = sp.Matrix(sp.symbols("Omega_x Omega_y Omega_z", real=True))
    out.append(LedgerEntry(
        "II.44", "II.7", "Omega = [Omega^zeta, Omega^xi, Omega^eta] . U''", "definition",
        sp.Eq(Omega_vec, sum((OMEGA_FIELDS[k] * triad[k] for k in range(3)), sp.zeros(3, 1))),
        sp.Eq(Omega_vec, C.T * OMEGA_FIELDS),
        "Defines the body components of Omega; in Euler angles they are II.18-II.20."))

    # II.45-II.47
    vz, vx, ve = V_FIELDS
    Oz, Ox, Oe = OMEGA_FIELDS
    wz, wx, we = OMEGA_T_FIELDS
    printed_45 = [
        sp.Eq(vz.diff(s) + Ox * ve - Oe * vx, e_t),
        sp.Eq(vx.diff(s) + Oe * vz - Oz * ve, (1 + e) * we),
        sp.Eq(ve.diff(s) + Oz * vx - Ox * vz, -(1 + e) * wx),
    ]
    derived_45 = compatibility_equations(e)
    for k, eq in enumerate(("II.45", "II.46", "II.47")):
        out.append(LedgerEntry(
            eq, "II.7", f"velocity compatibility, {_COMPONENTS[k]} component", "verified",
            printed_45[k], derived_45[k],
            f"{_COMPONENTS[k]} components of II.42 and II.40 (rate rules in s and t) equated."))

    # II.54-II.56
    Om_t = Omega_t()
    printed_54 = [
        sp.Eq(Oz.diff(t), wz.diff(s) + Ox * we - Oe * wx),
        sp.Eq(Ox.diff(t), wx.diff(s) + Oe * wz - Oz * we),
        sp.Eq(Oe.diff(t), we.diff(s) + Oz * wx - Ox * wz),
    ]
    for k, eq in enumerate(("II.54", "II.55", "II.56")):
        out.append(LedgerEntry(
            eq, "II.8", f"Omega_t - omega_s = Omega x omega, {_COMPONENTS[k]} component", "verified",
            printed_54[k], sp.Eq(OMEGA_FIELDS[k].diff(t), Om_t[k]),
            "From the equality of the frame's mixed partials (e_k)_st = (e_k)_ts with the rate rules "
            "(Jacobi identity); also checked with the Euler-angle forms, "
            "mixed_partial_residual_euler() = 0."))
    return tuple(out)


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.40-II.47 and II.54-II.56."""
    return list(_entries())
