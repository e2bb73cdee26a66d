"""Reduced governing equations and their body-frame components (seed II.12-II.13).

Derivation:

1. Inserting the internal-flow force II.74 in the force balance II.1 gives
   [F' - (p + rho_i c^2) A_i zeta]_s - W j + F_H + Delta = (m^zeta + rho_i A_i) a
   + 2 c rho_i A_i omega x zeta, which motivates the effective tension
   T = T' - (p + rho_i c^2) A_i (II.91), F = [T, Q^xi, Q^eta] U'' (II.92) and
   m = m^zeta + rho_i A_i (II.93), and yields II.94.
2. Inserting M_i = -dH_i/dt (II.83) in the moment balance II.2 gives II.96.
3. Components in zeta, xi, eta: a vector with body components h has
   d/ds (h . U'') = (h_s + Omega x h) . U'' (II.41), and j = [c_12, c_22, c_32] . U''
   (second column of C).  With M from II.11 and dH_C/dt from II.100-II.102 this
   gives II.103-II.108; moving the c^2 J_i Omega_s terms of dH_C/dt to the left
   produces the effective rigidities II.109-II.111.
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry

s, t = S.s, S.t
OMEGA = sp.Matrix([S.Omega_zeta, S.Omega_xi, S.Omega_eta])
OMEGA_T = sp.Matrix([S.omega_zeta, S.omega_xi, S.omega_eta])
FORCE = sp.Matrix([S.T, S.Q_xi, S.Q_eta])
ZETA_BODY = sp.Matrix([1, 0, 0])

# Rigidities as functions of s while differentiating (EI Omega)_s; replaced by
# the parameter symbols and their s-derivative parameters afterwards.
_GI, _EIX, _EIE = (sp.Function(n, real=True)(s) for n in ("GI_p", "EI_xi", "EI_eta"))
RIGIDITY_FUNCTIONS = {
    _GI: (S.GI_p, S.GI_p_s), _EIX: (S.EI_xi, S.EI_xi_s), _EIE: (S.EI_eta, S.EI_eta_s),
}


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """Cross product of two 3x1 component columns in a right-handed triad."""
    return a.cross(b)


def body_rate(h: sp.Matrix, var, rate: sp.Matrix) -> sp.Matrix:
    """Body components of d/dvar (h . U''): h_var + rate x h (II.30, II.41, II.61)."""
    return h.diff(var) + cross(rate, h)


def gravity_direction_body() -> sp.Matrix:
    """j in body components: [c_12, c_22, c_32] (second column of C, II.14)."""
    from .rotation import rotation_matrix
    return rotation_matrix().col(1)


def replace_rigidity_functions(expr):
    """Replace GI_p(s), EI_xi(s), EI_eta(s) and their s-derivatives by parameter symbols."""
    rep = {}
    for f, (sym, dsym) in RIGIDITY_FUNCTIONS.items():
        rep[f.diff(s)] = dsym
    expr = expr.subs(rep)
    return expr.subs({f: sym for f, (sym, _) in RIGIDITY_FUNCTIONS.items()})


def restoring_moment_s() -> sp.Matrix:
    """Body components of M_s for M of II.11 with rigidities varying along s, shape (3, 1)."""
    M = sp.Matrix([_GI * S.Omega_zeta, _EIX * S.Omega_xi, _EIE * S.Omega_eta])
    return replace_rigidity_functions(body_rate(M, s, OMEGA))


def force_residual(a_body, F_H, Delta, W) -> sp.Matrix:
    """Residual of II.94 in body components (II.103-II.105), shape (3, 1).

    F_s - W j + F_H + Delta - m a - 2 c rho_i A_i omega x zeta = 0.

    Parameters
    ----------
    a_body : Matrix (3, 1)
        Acceleration of C in body components (II.33-II.35).
    F_H, Delta : Matrix (3, 1)
        External force and structural damping per length, body components.
    W : expr
        Effective weight per length (II.8).
    """
    F_s = body_rate(FORCE, s, OMEGA)
    coriolis = 2 * S.c * S.rho_i * S.A_i * cross(OMEGA_T, ZETA_BODY)
    return F_s - W * gravity_direction_body() + F_H + Delta - S.m * a_body - coriolis


def moment_residual(dHC_dt, M_H, Theta) -> sp.Matrix:
    """Residual of II.96 in body components (II.106-II.108), shape (3, 1).

    M_s + zeta x F + M_H + Theta - dH_C/dt = 0, with M from II.11.
    """
    return restoring_moment_s() + cross(ZETA_BODY, FORCE) + M_H + Theta - dHC_dt


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def _general_loads():
    F_H = sp.Matrix([S.F_H_zeta, S.F_H_xi, S.F_H_eta])
    M_H = sp.Matrix([S.M_H_zeta, S.M_H_xi, S.M_H_eta])
    Delta = sp.Matrix([S.Delta_zeta, S.Delta_xi, S.Delta_eta])
    Theta = sp.Matrix([S.Theta_zeta, S.Theta_xi, S.Theta_eta])
    return F_H, M_H, Delta, Theta


@functools.lru_cache(maxsize=None)
def component_equations() -> tuple[sp.Matrix, sp.Matrix]:
    """Derived II.103-II.105 and II.106-II.108 as residual Matrices (3, 1) each,
    with a^k kept as symbols a_zeta, a_xi, a_eta (as printed) and uniform rigidities."""
    from .internal_flow import dHC_dt
    F_H, M_H, Delta, Theta = _general_loads()
    a_sym = sp.Matrix(sp.symbols("a_zeta a_xi a_eta", real=True))
    fr = force_residual(a_sym, F_H, Delta, S.W)
    mr = moment_residual(dHC_dt(), M_H, Theta).subs({S.GI_p_s: 0, S.EI_xi_s: 0, S.EI_eta_s: 0})
    return fr, mr


def effective_rigidities() -> dict[str, sp.Expr]:
    """GI_e^p, EI_e^xixi, EI_e^etaeta (II.109-II.111), derived as the coefficients of
    Omega^k_s in the moment residual (M_s - dH_C/dt), where the c^2 J_i Omega_s terms
    of II.100-II.102 join the rigidity terms."""
    _, mr = component_equations()
    coeff = [sp.expand(mr[k]).coeff(OMEGA[k].diff(s)) for k in range(3)]
    return {"GI_e": sp.factor_terms(coeff[0]), "EI_e_xi": sp.factor_terms(coeff[1]),
            "EI_e_eta": sp.factor_terms(coeff[2])}


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.91.1-II.94, II.96, II.103-II.111."""
    d = lambda f, v=s: sp.Derivative(f, v)  # noqa: E731 - short local notation
    P, To, pi_, po = S.P_wall, S.T_prime, sp.Symbol("p_i_prime", real=True), sp.Symbol("p_o", real=True)
    Tsym = sp.Symbol("T_eff", real=True)
    out: list[LedgerEntry] = []
    out.append(LedgerEntry(
        "II.91.1", "II.12", "effective tension", "definition",
        sp.Eq(Tsym, To - (S.p + S.rho_i * S.c ** 2) * S.A_i), sp.Eq(Tsym, To - (S.p + S.rho_i * S.c ** 2) * S.A_i),
        "Chosen so that the pressure-and-momentum-flux term -A_i[(p + rho_i c^2) zeta]_s of II.74 "
        "joins F'_s: F = F' - (p + rho_i c^2) A_i zeta."))
    T91 = (To - (S.p + S.rho_i * S.c ** 2) * S.A_i).subs(To, P + po * S.A_o - pi_ * S.A_i)
    out.append(LedgerEntry(
        "II.91.2", "II.12", "effective tension from the wall tension", "verified",
        sp.Eq(Tsym, P + po * S.A_o - (pi_ + S.p + S.rho_i * S.c ** 2) * S.A_i), sp.Eq(Tsym, T91),
        "II.5 substituted in II.91.1."))
    out.append(LedgerEntry(
        "II.91", "II.12", "effective tension (both forms)", "definition",
        (out[0].printed, out[1].printed), (out[0].derived, out[1].derived),
        "II.91.1 defines T; II.91.2 is II.91.1 with II.5 (verified)."))
    Fv = sp.Matrix(sp.symbols("F_zeta F_xi F_eta", real=True))
    out.append(LedgerEntry(
        "II.92", "II.12", "effective force vector", "definition",
        sp.Eq(Fv, FORCE), sp.Eq(Fv, FORCE), "F = [T, Q^xi, Q^eta] . U''."))
    msym = sp.Symbol("m_total", real=True)
    out.append(LedgerEntry(
        "II.93", "II.12", "mass per length including contents", "definition",
        sp.Eq(msym, S.m_zeta + S.rho_i * S.A_i), sp.Eq(msym, S.m_zeta + S.rho_i * S.A_i),
        "m = m^zeta + rho_i A_i: the internal fluid's inertia moves to the left of II.94."))

    # II.94 as a vector relation in body components.
    F_H, M_H, Delta, Theta = _general_loads()
    a_sym = sp.Matrix(sp.symbols("a_zeta a_xi a_eta", real=True))
    Wj = sp.Symbol("W_j", real=True)  # the OCR's "W_j" read literally
    derived94 = force_residual(a_sym, F_H, Delta, S.W)
    lhs_printed = body_rate(FORCE, s, OMEGA) - Wj * F_H + Delta
    rhs_printed = S.m * a_sym + 2 * S.c * S.rho_i * S.A_i * cross(OMEGA_T, ZETA_BODY)
    # The printed equation with its '+' restored and W j read as the weight along j.
    lhs_read = body_rate(FORCE, s, OMEGA) - S.W * gravity_direction_body() + F_H + Delta
    out.append(LedgerEntry(
        "II.94", "II.12", "reduced force equation", "corrected",
        sp.Eq(lhs_printed, rhs_printed), sp.Eq(derived94, sp.zeros(3, 1)),
        "OCR slip: printed 'F_s - W_j F_H + Delta'; the derivation (II.1 with II.74 and II.91-II.93) gives "
        "F_s - W j + F_H + Delta = m a + 2 c rho_i A_i omega x zeta (a '+' lost, the unit vector j "
        "set as a subscript).", reading=sp.Eq(lhs_read, rhs_printed)))
    dHsym = sp.Matrix(sp.symbols("dHC_zeta dHC_xi dHC_eta", real=True))
    derived96 = moment_residual(dHsym, M_H, Theta).subs({S.GI_p_s: 0, S.EI_xi_s: 0, S.EI_eta_s: 0})
    Msym = sp.Matrix([S.GI_p * S.Omega_zeta, S.EI_xi * S.Omega_xi, S.EI_eta * S.Omega_eta])
    printed96 = body_rate(Msym, s, OMEGA) + cross(ZETA_BODY, FORCE) + M_H + Theta
    out.append(LedgerEntry(
        "II.96", "II.12", "reduced moment equation", "verified",
        sp.Eq(printed96, dHsym), sp.Eq(derived96, sp.zeros(3, 1)),
        "II.2 with M_i = -dH_i/dt (II.83) and zeta x F' = zeta x F; M from II.11, uniform rigidities."))

    # II.103-II.108.
    fr, mr = component_equations()
    Oz, Ox, Oe = OMEGA
    wz, wx, we = OMEGA_T
    c12, c22, c32 = sp.symbols("c_12 c_22 c_32", real=True)
    Cj = gravity_direction_body()
    sub_c = {c12: Cj[0], c22: Cj[1], c32: Cj[2]}
    cor = 2 * S.c * S.rho_i * S.A_i
    printed_force = [
        # "T_s - Q_s^{xi Omega^n} + Q_s^{eta Omega^xi} - W c_12 + F_H^zeta + Delta^xi = m a^zeta"
        sp.Eq(d(S.T) - d(S.Q_xi) * Oe + d(S.Q_eta) * Ox - S.W * c12 + S.F_H_zeta + S.Delta_xi, S.m * a_sym[0]),
        # "Q_s^xi - Q_s^{eta Omega^zeta} + T_s^eta - W c_22 + F_H^xi + Delta^xi = m a^xi + 2c rho A omega^eta"
        sp.Eq(d(S.Q_xi) - d(S.Q_eta) * Oz + d(S.T) * Oe - S.W * c22 + S.F_H_xi + S.Delta_xi,
              S.m * a_sym[1] + cor * we),
        # "Q_s^eta - T_s^xi + Q_s^{xi Omega^zeta} - W c_32 + F_H^eta + Delta^eta = m a^eta - 2c rho A omega^xi"
        sp.Eq(d(S.Q_eta) - d(S.T) * Ox + d(S.Q_xi) * Oz - S.W * c32 + S.F_H_eta + S.Delta_eta,
              S.m * a_sym[2] - cor * wx),
    ]
    notes_force = [
        "OCR slips: shear terms printed with a stray subscript s (Q_s^xi Omega^eta for Q^xi Omega^eta) and "
        "Delta^xi for Delta^zeta. Derived from II.94 in zeta: T_s - Q^xi Omega^eta + Q^eta Omega^xi - W c_12 "
        "+ F_H^zeta + Delta^zeta = m a^zeta.",
        "OCR slips: Q_s^eta Omega^zeta for Q^eta Omega^zeta and T_s^eta for T Omega^eta. Derived from II.94 "
        "in xi: Q^xi_s + T Omega^eta - Q^eta Omega^zeta - W c_22 + F_H^xi + Delta^xi = m a^xi "
        "+ 2 c rho_i A_i omega^eta.",
        "OCR slips: T_s^xi for T Omega^xi and Q_s^xi Omega^zeta for Q^xi Omega^zeta. Derived from II.94 in "
        "eta: Q^eta_s - T Omega^xi + Q^xi Omega^zeta - W c_32 + F_H^eta + Delta^eta = m a^eta "
        "- 2 c rho_i A_i omega^xi.",
    ]
    # The same with the slips the notes name corrected (shear and tension without the stray s).
    read_force = [
        sp.Eq(d(S.T) - S.Q_xi * Oe + S.Q_eta * Ox - S.W * c12 + S.F_H_zeta + S.Delta_zeta, S.m * a_sym[0]),
        sp.Eq(d(S.Q_xi) - S.Q_eta * Oz + S.T * Oe - S.W * c22 + S.F_H_xi + S.Delta_xi, S.m * a_sym[1] + cor * we),
        sp.Eq(d(S.Q_eta) - S.T * Ox + S.Q_xi * Oz - S.W * c32 + S.F_H_eta + S.Delta_eta, S.m * a_sym[2] - cor * wx),
    ]
    for k in range(3):
        printed = printed_force[k].subs(sub_c)
        out.append(LedgerEntry(
            f"II.{103 + k}", "II.13", f"force equation along {('zeta', 'xi', 'eta')[k]}", "corrected",
            printed, sp.Eq(fr[k], 0), notes_force[k], reading=read_force[k].subs(sub_c)))

    eff = effective_rigidities()
    GIe, EIxe, EIee = eff["GI_e"], eff["EI_e_xi"], eff["EI_e_eta"]
    Ji = (S.Ji_zeta, S.Ji_xi, S.Ji_eta)
    J = (S.J_zeta, S.J_xi, S.J_eta)
    # II.106 as printed (with GI_e, EI_e by II.109-II.111 as derived).
    rhs106 = (J[0] * d(wz, t) + (J[2] - J[1]) * wx * we
              + S.c * (Ji[0] * (2 * d(Oz, t) + Oe * wx - Ox * we) + (Ji[2] - Ji[1]) * (Oe * wx + Ox * we)))
    p106 = sp.Eq(d(GIe * Oz) + (EIee - EIxe) * Oe * Ox + S.M_H_zeta + S.Theta_zeta, rhs106)
    out.append(LedgerEntry(
        "II.106", "II.13", "torsion equation", "verified", p106, sp.Eq(mr[0], 0),
        "II.96 along zeta with II.100; the c^2 terms of dH_C/dt join the rigidities (II.109-II.111, "
        "with GI_e^p as corrected in II.109). Uniform rigidities; the code keeps (GI Omega)_s in general."))
    rhs107 = (J[1] * d(wx, t) + (J[0] - J[2]) * we * wz
              + S.c * (Ji[1] * (2 * d(Ox, t) + Oz * we - Oe * wz) + (Ji[0] - Ji[2]) * (Oz * we + Oe * wz)))
    p107 = sp.Eq(d(EIxe * Ox) + (GIe - EIee) * Oz * Oe - d(S.Q_eta) + S.Theta_xi, rhs107)
    read107 = sp.Eq(d(EIxe * Ox) + (GIe - EIee) * Oz * Oe - S.Q_eta + S.M_H_xi + S.Theta_xi, rhs107)
    out.append(LedgerEntry(
        "II.107", "II.13", "bending equation about xi", "corrected", p107, sp.Eq(mr[1], 0),
        "Printed '-Q_s^eta' is an OCR slip for -Q^eta (from zeta x F), and the printed equation has no "
        "external moment M_H^xi: the paper keeps only the torsional external moment (II.14, item 2). The "
        "derivation from II.96 with a general M_H gives + M_H^xi; the code keeps it as a general load.",
        reading=read107))
    rhs108 = (J[2] * d(we, t) + (J[1] - J[0]) * wz * wx
              + S.c * (Ji[2] * (2 * d(Oe, t) + Ox * wz - Oz * wx) + (Ji[1] - Ji[0]) * (Ox * wz + Oz * wx)))
    p108 = sp.Eq(d(EIee * Oe) - (GIe - EIxe) * Ox * Oz + d(S.Q_xi) + S.Theta_eta, rhs108)
    read108 = sp.Eq(d(EIee * Oe) - (GIe - EIxe) * Ox * Oz + S.Q_xi + S.M_H_eta + S.Theta_eta, rhs108)
    out.append(LedgerEntry(
        "II.108", "II.13", "bending equation about eta", "corrected", p108, sp.Eq(mr[2], 0),
        "Printed '+Q_s^xi' is an OCR slip for +Q^xi, and, as in II.107, the external moment M_H^eta is "
        "absent in the paper; the derivation from II.96 gives + M_H^eta.", reading=read108))
    GIe_s, EIxe_s, EIee_s = sp.symbols("GI_e_p EI_e_xi EI_e_eta", real=True)
    out.append(LedgerEntry(
        "II.109", "II.13", "effective torsional rigidity", "corrected",
        sp.Eq(GIe_s, S.GI_p - S.c ** 2 * S.Ji_xi), sp.Eq(GIe_s, GIe),
        "Index error (OCR or paper): printed J_i^xixi; the torsion term of II.100, c^2 J_i^zetazeta "
        "Omega^zeta_s, joins (GI^p Omega^zeta)_s, so GI_e^p = GI^p - c^2 J_i^zetazeta (the nomenclature's "
        "garbled entry also names J_i^zetazeta).", reading=sp.Eq(GIe_s, S.GI_p - S.c ** 2 * S.Ji_zeta)))
    out.append(LedgerEntry(
        "II.110", "II.13", "effective bending rigidity about xi", "verified",
        sp.Eq(EIxe_s, S.EI_xi - S.c ** 2 * S.Ji_xi), sp.Eq(EIxe_s, EIxe),
        "Coefficient of Omega^xi_s after moving c^2 J_i^xixi Omega^xi_s (II.101) to the left."))
    out.append(LedgerEntry(
        "II.111", "II.13", "effective bending rigidity about eta", "verified",
        sp.Eq(EIee_s, S.EI_eta - S.c ** 2 * S.Ji_eta), sp.Eq(EIee_s, EIee),
        "Coefficient of Omega^eta_s after moving c^2 J_i^etaeta Omega^eta_s (II.102) to the left."))
    return out
