"""Balance laws, pressures, weights and constitutive relations (seed II.2, II.3: II.1-II.13).

Derivation, from first principles:

1. Force balance (II.1, II.3-II.9).  The postulate is Newton's second law for
   the element ds of riser wall with its buoyancy modules (mass m^zeta ds,
   II.9), all loads per unit *unstretched* length.  The forces on it are the
   wall's internal force F_wall = P zeta + Q^xi xi + Q^eta eta at the two end
   sections, gravity -(W_R + W_b - B_b) j, F_H + F_i + Delta, and the static
   pressures of the sea water (outer lateral surface) and of the internal fluid
   (inner lateral surface):

   * sea water: the lateral force is (closed-surface force) - (end caps).  By
     Archimedes the closed surface gives B* j (B* = rho_w g x displaced volume
     per length) and the caps carry -p_o A_o zeta at s + ds and +p_o A_o zeta at
     s, so the lateral force per length is B* j + (p_o A_o zeta)_s;
   * internal fluid: the fluid column is in hydrostatic equilibrium under its
     weight -W_i j, the end-cap pressures -(p_i' A_i zeta)_s and the wall's
     lateral force; so the wall feels -W_i j - (p_i' A_i zeta)_s.

   :func:`wall_element_balance` forms this per unit length from the element
   (difference quotient, limit ds -> 0).  Collecting the s-derivatives gives
   F' = F_wall + (p_o A_o - p_i' A_i) zeta, whose zeta component is
   T' = P + p_o A_o - p_i' A_i (II.5), and the vertical rest gives
   -W j with W = W_R + W_i + W_b - B_b - B* (II.8); the balance is II.1 with
   F' = [T', Q^xi, Q^eta] . U'' (II.3).  The pressures are hydrostatic:
   p_o = rho_w g (h_w - y), p_i' = rho_i g (h_i - y) (II.6, II.7), from
   dp/dy = -rho g and zero gauge pressure at the free surfaces.

2. Moment balance (II.2).  For the same element about C:
   M(s + ds) - M(s) + (R(s + ds) - R(s)) x F'(s + ds) + (M_H + M_i + Theta) ds
   = dH_{R,C}/dt ds, so M_s + R_s x F' + M_H + M_i + Theta = dH_{R,C}/dt, and with
   R_s = (1 + e) zeta (II.24) M_s + (1 + e) zeta x F' + ... (exact).  The seed's
   II.2 has zeta x F': the term e zeta x F' = e (Q^xi eta - Q^eta xi) is dropped
   (small strain, e << 1).  F' may replace F_wall here because they differ by a
   vector along zeta, parallel to R_s.

3. Constitutive relations (II.10-II.13).  Omega is the rotation rate of the
   triad per unit stretched length, Omega = phi_{s*} = phi_s / (1 + e) (chain
   rule with s*_s = 1 + e); the seed uses phi_s (II.10), dropping the factor
   1/(1 + e).  II.11 is the linear moment-curvature law in principal axes.  II.12
   projects the bending part of II.11 on the principal normal n and binormal b
   of the centreline (App. B): with b = cos(alpha) xi + sin(alpha) eta (alpha the
   angle from xi to b about zeta), the bending part of Omega is K b and the rigidities about
   the rotated axes follow from the section's second moments.  II.13 is the
   tension-strain law of App. C (C.20 with nu = 1/2, and the rho_i c^2 A_i term
   of II.91.2 dropped, as in C.19).
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry
from .rotation import J_VEC, OMEGA_FIELDS, body_triad, rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t

# --- symbols of this section that symbols.py does not define ------------------
#: Static pressures due to gravity (II.6, II.7); the seed's p_i' (prime) is p_i_prime here.
p_o = sp.Symbol("p_o", real=True)
p_i_prime = sp.Symbol("p_i_prime", real=True)
#: Total internal static pressure p_i = p + p_i' (App. C, C.11).
p_i_total = S.p + p_i_prime
#: Restoring moment components (II.11) and the n, b projections (II.12).
M_zeta, M_xi, M_eta = sp.symbols("M_zeta M_xi M_eta", real=True)
M_b, M_n = sp.symbols("M_b M_n", real=True)
#: Curvature of the centreline, rigidities about b and the n-b product (II.12).
K_curv = sp.Symbol("K", nonnegative=True)
EI_bb, EI_nb = sp.symbols("EI_bb EI_nb", real=True)
#: Angle alpha from xi to the binormal b, measured about zeta.  Not App. B's f (the
#: angle from n to eta, B.14-B.15): b = -cos(f) xi + sin(f) eta there, so alpha = pi - f.
binormal_angle = sp.Symbol("alpha", real=True)
#: nu defect 1/2 - nu: the tension-strain law II.13 is exact at nu = 1/2 (C.20, C.21).
nu_defect = sp.Symbol("delta_nu", real=True)

# --- fields used only in the element derivation --------------------------------
P_field = sp.Function("P", real=True)(s, t)          # wall tension P(s, t)


def _inertial_vector(name: str, *args) -> sp.Matrix:
    """Inertial components [name_x, name_y, name_z]: symbols, or functions of ``args``."""
    if args:
        return sp.Matrix([sp.Function(f"{name}_{c}", real=True)(*args) for c in "xyz"])
    return sp.Matrix([sp.Symbol(f"{name}_{c}", real=True) for c in "xyz"])


#: Vectors of II.1 and II.2 in inertial components.
F_PRIME = _inertial_vector("Fprime", s, t)   # F'(s, t)
M_VEC = _inertial_vector("M", s, t)          # restoring moment M(s, t)
ZETA_VEC = _inertial_vector("zeta", s, t)    # tangent zeta(s, t), generic
F_H_VEC, F_I_VEC, DELTA_VEC = (_inertial_vector(n) for n in ("F_H", "F_i", "Delta"))
M_H_VEC, M_I_VEC, THETA_VEC = (_inertial_vector(n) for n in ("M_H", "M_i", "Theta"))
A_VEC, DH_DT_VEC = _inertial_vector("a"), _inertial_vector("dH_RC_dt")


def _element_limit(per_element, h: sp.Symbol):
    """lim_{h -> 0} per_element(h) / h for an element quantity that vanishes at h = 0.

    The numerator vanishes at h = 0, so the limit is its h-derivative at 0
    (l'Hopital); this turns the element balance into a balance per unit length.
    """
    at_zero = sp.Matrix([per_element]).subs(h, 0).doit()
    if at_zero != sp.zeros(*at_zero.shape):
        raise ArithmeticError(f"element quantity does not vanish with the element: {at_zero}")
    return per_element.diff(h).subs(h, 0).doit()


# ----------------------------------------------------------------------------
# hydrostatics
# ----------------------------------------------------------------------------
def hydrostatic_pressure(rho, h_surface, elevation=S.y):
    """Gauge pressure at ``elevation`` below a free surface at ``h_surface`` (II.6, II.7).

    Integrates dp/dy = -rho g from the free surface, where p = 0, down to the
    elevation: p = int_y^{h} rho g dy'.
    """
    y_ = sp.Dummy("y", real=True)
    return sp.integrate(rho * S.g, (y_, elevation, h_surface))


def wall_element_balance(F_wall=None) -> sp.Matrix:
    """Newton's second law per unit length for the wall element (module docstring, step 1).

    Parameters
    ----------
    F_wall : sympy.Matrix, shape (3, 1), optional
        Inertial components of the wall force; default P zeta + Q^xi xi + Q^eta eta
        with the triad of C and the wall tension P(s, t).

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        Sum of forces per unit length minus m^zeta a (zero is the balance), with
        the pressures p_o(y), p_i'(y) of II.6, II.7 and the triad from C.
    """
    C = rotation_matrix()
    zeta, xi, eta = body_triad(C)
    if F_wall is None:
        F_wall = P_field * zeta + S.Q_xi * xi + S.Q_eta * eta
    po = hydrostatic_pressure(S.rho_w, S.h_w)
    pi = hydrostatic_pressure(S.rho_i, S.h_i)
    h = sp.Symbol("h", positive=True)
    shift = lambda expr: expr.subs(s, s + h)      # value at s + h
    # forces on the element [s, s + h]
    wall_ends = shift(F_wall) - F_wall
    outer_lateral = S.B_star * J_VEC * h - (-shift(po * S.A_o * zeta) + po * S.A_o * zeta)  # closed - caps
    inner_on_wall = -(S.W_i * J_VEC * h + (shift(pi * S.A_i * zeta) - pi * S.A_i * zeta))
    body_forces = (-(S.W_R + S.W_b - S.B_b) * J_VEC + F_H_VEC + F_I_VEC + DELTA_VEC) * h
    inertia = S.m_zeta * A_VEC * h
    return _element_limit(wall_ends + outer_lateral + inner_on_wall + body_forces - inertia, h)


@functools.lru_cache(maxsize=None)
def _force_identification() -> tuple[sp.Matrix, sp.Expr, sp.Expr]:
    """(F', T', W) identified in the wall-element balance (module docstring, step 1).

    F' is the vector whose s-derivative collects every s-derivative of the
    balance; T' its zeta component; W minus the j component of what is left
    after F'_s, F_H, F_i, Delta and -m^zeta a are removed.
    """
    C = rotation_matrix()
    zeta, xi, eta = body_triad(C)
    po = hydrostatic_pressure(S.rho_w, S.h_w)
    pi = hydrostatic_pressure(S.rho_i, S.h_i)
    F_wall = P_field * zeta + S.Q_xi * xi + S.Q_eta * eta
    F_prime = F_wall + (po * S.A_o - pi * S.A_i) * zeta
    rest = (wall_element_balance(F_wall) - (F_prime.diff(s) + F_H_VEC + F_I_VEC + DELTA_VEC
                                            - S.m_zeta * A_VEC)).applyfunc(sp.expand)
    if rest[0] != 0 or rest[2] != 0:
        raise ArithmeticError(f"the remainder of the force balance is not vertical: {rest.T}")
    W_derived = -rest[1]
    # zeta component of F' at the section (pressures as the section's values p_o, p_i')
    T_derived = trig_reduce(zeta.dot(F_prime).subs({po: p_o, pi: p_i_prime}).subs(P_field, S.P_wall))
    return F_prime, T_derived, W_derived


def restoring_moment() -> sp.Matrix:
    """[M^zeta, M^xi, M^eta] = [GI^p Omega^zeta, EI^xixi Omega^xi, EI^etaeta Omega^eta] (II.11), shape (3, 1)."""
    return sp.diag(S.GI_p, S.EI_xi, S.EI_eta) * OMEGA_FIELDS


@functools.lru_cache(maxsize=None)
def bending_projections() -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
    """(M.b, M.n, EI^bb, EI^nb) for the bending part of II.11 (module docstring, step 3).

    b = cos(alpha) xi + sin(alpha) eta, n = b x zeta; the bending part of Omega is K b
    (zeta_s = Omega x zeta = K n).  The rigidities about the rotated axes are the
    E-weighted second moments of the section: a point (xi, eta) has coordinates
    q_b = (xi, eta) . b, q_n = (xi, eta) . n, and EI^bb = int E q_n^2,
    EI^nb = int E q_n q_b, with int E eta^2 = EI^xixi, int E xi^2 = EI^etaeta and
    int E xi eta = 0 (principal axes).
    """
    ca, sa = sp.cos(binormal_angle), sp.sin(binormal_angle)
    zeta_b, xi_b, eta_b = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))
    b = ca * xi_b + sa * eta_b
    n = b.cross(zeta_b)
    Omega_bending = K_curv * b
    # check the curvature identification: Omega x zeta = K n
    assert (Omega_bending.cross(zeta_b) - K_curv * n).applyfunc(sp.expand) == sp.zeros(3, 1)
    moment = sp.diag(S.GI_p, S.EI_xi, S.EI_eta) * Omega_bending      # II.11 with Omega^zeta = 0
    xi_c, eta_c = sp.symbols("xi_c eta_c", real=True)               # section coordinates
    point = xi_c * xi_b + eta_c * eta_b
    q_b, q_n = point.dot(b), point.dot(n)
    moments = {xi_c ** 2: S.EI_eta, eta_c ** 2: S.EI_xi, xi_c * eta_c: 0}

    def section_integral(poly):
        poly = sp.Poly(sp.expand(poly), xi_c, eta_c)
        return sp.expand(sum(coef * moments[xi_c ** i * eta_c ** j] for (i, j), coef in poly.terms()))

    return (trig_reduce(moment.dot(b)), trig_reduce(moment.dot(n)),
            trig_reduce(section_integral(q_n ** 2)), trig_reduce(section_integral(q_n * q_b)))


def _ratio(numerator, denominator):
    """numerator / denominator with sines and cosines as polynomial generators, cancelled."""
    return sp.cancel(sp.together(numerator / denominator))


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    C = rotation_matrix()
    zeta, xi, eta = body_triad(C)
    e = S.e
    out: list[LedgerEntry] = []
    F_prime, T_derived, W_derived = _force_identification()
    T_sym, W_sym = S.T_prime, S.W

    # II.1 force balance: the wall-element balance rewritten with II.3, II.5, II.8
    po = hydrostatic_pressure(S.rho_w, S.h_w)
    pi = hydrostatic_pressure(S.rho_i, S.h_i)
    F_wall_from_Fprime = F_PRIME - (po * S.A_o - pi * S.A_i) * zeta          # II.3 + II.5 inverted
    W_i_from_W = sp.solve(sp.Eq(W_sym, W_derived), S.W_i)[0]                  # II.8 inverted
    balance = wall_element_balance(F_wall_from_Fprime).subs(S.W_i, W_i_from_W).applyfunc(sp.expand)
    lhs_1 = F_PRIME.diff(s) - W_sym * J_VEC + F_H_VEC + F_I_VEC + DELTA_VEC
    out.append(LedgerEntry(
        "II.1", "II.2", "force balance on the element ds", "verified",
        sp.Eq(lhs_1, S.m_zeta * A_VEC), sp.Eq(balance + S.m_zeta * A_VEC, S.m_zeta * A_VEC),
        "Postulate: Newton's second law for the wall element with buoyancy modules, loads per unit "
        "unstretched length. Derived from it with the hydrostatic lateral forces (Archimedes minus end "
        "caps, hydrostatic inner column): the pressure derivatives cancel against F' = F_wall + "
        "(p_o A_o - p_i' A_i) zeta. OCR prints 'm zeta a' (m\\vec{zeta}a): read as m^zeta a, the mass "
        "of riser material and buoyancy modules (II.9); the internal fluid's inertia enters through F_i "
        "(II.74, II.93 m = m^zeta + rho_i A_i), its weight through W_i in W."))

    # II.2 moment balance: element about C
    h = sp.Symbol("h", positive=True)
    shift = lambda expr: expr.subs(s, s + h)
    per_element = (shift(M_VEC) - M_VEC + (shift(sp.Matrix([S.x, S.y, S.z])) - sp.Matrix([S.x, S.y, S.z]))
                   .cross(shift(F_PRIME)) + (M_H_VEC + M_I_VEC + THETA_VEC - DH_DT_VEC) * h)
    moment = _element_limit(per_element, h)
    R_s_exact = {S.FIELDS[c].diff(s): (1 + e) * ZETA_VEC[k] for k, c in enumerate("xyz")}   # II.24
    exact_lhs = (moment + DH_DT_VEC).subs(R_s_exact)
    exact_2 = sp.Eq(exact_lhs, DH_DT_VEC)
    derived_2 = sp.Eq(exact_lhs.subs(e, 0), DH_DT_VEC)
    printed_2 = sp.Eq(M_VEC.diff(s) + ZETA_VEC.cross(F_PRIME) + M_H_VEC + M_I_VEC + THETA_VEC, DH_DT_VEC)
    out.append(LedgerEntry(
        "II.2", "II.2", "moment balance on the element ds about C", "approximation",
        printed_2, derived_2,
        "Postulate: angular-momentum balance of the element about C. Exactly, the force F' at s + ds acts "
        "at R(s + ds), giving M_s + R_s x F' = M_s + (1 + e) zeta x F'; II.2 drops e zeta x F' = "
        "e (Q^xi eta - Q^eta xi) (small strain, e << 1). OCR prints M'_S: read as M_s, the s-derivative "
        "of the restoring moment (there is no M').",
        exact=exact_2, limit={e: 0}))

    # II.3, II.4
    Fp_sym = sp.Matrix(sp.symbols("Fp_x Fp_y Fp_z", real=True))
    comps = sp.Matrix([T_sym, S.Q_xi, S.Q_eta])
    out.append(LedgerEntry(
        "II.3", "II.2", "internal force F' = [T', Q^xi, Q^eta] . U''", "definition",
        sp.Eq(Fp_sym, T_sym * zeta + S.Q_xi * xi + S.Q_eta * eta), sp.Eq(Fp_sym, C.T * comps),
        "Defines the components of F' on zeta, xi, eta; [c] . U'' = C^T c in inertial components. "
        "F' is the vector whose s-derivative appears in II.1 (step 1 of the module docstring); its "
        "xi and eta components are the wall's shear forces."))
    Upp = sp.Matrix(sp.symbols("Upp_1 Upp_2 Upp_3"))
    triad_syms = sp.Matrix(sp.symbols("zeta_vec xi_vec eta_vec"))
    out.append(LedgerEntry(
        "II.4", "II.2", "U'' = [zeta, xi, eta]^T", "definition",
        sp.Eq(Upp, triad_syms), sp.Eq(Upp, triad_syms),
        "Defines U''; the same order as II.14 (whose OCR reads [xi, zeta, eta]^T) and the nomenclature."))

    # II.5 T'
    out.append(LedgerEntry(
        "II.5", "II.2", "T' = P + p_o A_o - p_i' A_i", "definition",
        sp.Eq(T_sym, S.P_wall + p_o * S.A_o - p_i_prime * S.A_i), sp.Eq(T_sym, T_derived),
        "Defines T'. Derived as the zeta component of F' = F_wall + (p_o A_o - p_i' A_i) zeta, the vector "
        "whose s-derivative collects the wall force and the end-cap pressures. The OCR prints p_i A_i "
        "without the prime; the nomenclature (T' = P + p_o A_o - p_i' A_i) has it. The distinction "
        "matters: p_i without prime is the total p + p_i' of App. C (C.11), see II.91.2."))

    # II.6, II.7 hydrostatic pressures
    out.append(LedgerEntry(
        "II.6", "II.2", "static sea-water pressure p_o = rho_w g (h_w - y)", "verified",
        sp.Eq(p_o, S.rho_w * S.g * (S.h_w - S.y)), sp.Eq(p_o, hydrostatic_pressure(S.rho_w, S.h_w)),
        "dp/dy = -rho_w g integrated from the free surface y = h_w where the gauge pressure is zero."))
    out.append(LedgerEntry(
        "II.7", "II.2", "static internal pressure p_i' = rho_i g (h_i - y)", "verified",
        sp.Eq(p_i_prime, S.rho_i * S.g * (S.h_i - S.y)), sp.Eq(p_i_prime, hydrostatic_pressure(S.rho_i, S.h_i)),
        "dp/dy = -rho_i g from the internal free surface y = h_i. The seed prints p_i^* on the left: a "
        "typesetting (or OCR) slip for p_i', the symbol of II.5, the nomenclature and II.91.2; read as p_i'."))

    # II.8 W, II.9 m^zeta
    out.append(LedgerEntry(
        "II.8", "II.2", "effective weight W = W_R + W_i + W_b - B_b - B*", "definition",
        sp.Eq(W_sym, S.W_R + S.W_i + S.W_b - S.B_b - S.B_star), sp.Eq(W_sym, W_derived),
        "Defines W. Derived as minus the vertical remainder of the wall-element balance once F'_s is "
        "collected: own weights W_R + W_b, module buoyancy -B_b, the internal column's weight W_i "
        "carried by the wall, and the Archimedes force -B* of the sea water on the tubes."))
    mass_of_accelerated_material = sum((w / S.g for w in (S.W_R, S.W_b)), sp.S.Zero)
    out.append(LedgerEntry(
        "II.9", "II.2", "mass per length m^zeta = (W_R + W_b)/g", "definition",
        sp.Eq(S.m_zeta, (S.W_R + S.W_b) / S.g), sp.Eq(S.m_zeta, mass_of_accelerated_material),
        "Defines m^zeta: the mass of the riser material and the buoyancy modules, which move with C; the "
        "internal fluid's mass is not included (its momentum balance is II.67)."))

    # II.10 Omega = phi_s (approximation of phi_{s*})
    sstar_s = S.s_star.diff(s)
    rate_per_unstretched = rate_from_rotation(s)           # body components of "phi_s"
    exact_rate = (rate_per_unstretched / sstar_s).subs(sstar_s, 1 + e)   # d/ds* = (1/s*_s) d/ds
    out.append(LedgerEntry(
        "II.10", "II.3", "Omega = phi_s (differentiation in s instead of s*)", "approximation",
        sp.Eq(OMEGA_FIELDS, rate_per_unstretched), sp.Eq(OMEGA_FIELDS, exact_rate.subs(e, 0)),
        "Omega is the rotation rate per unit stretched length, phi_{s*} = phi_s / (1 + e) by the chain "
        "rule with s*_s = 1 + e (II.23); the seed uses phi_s, neglecting the factor 1/(1 + e), i.e. "
        "the term -e/(1 + e) phi_s (e << 1, assumption 3). phi_s is represented by its body components "
        "(II.18-II.20, from C_s C^T). With II.10 the model's Omega is per unit unstretched length and "
        "the approximation sits in the moment-curvature law II.11.",
        exact=sp.Eq(OMEGA_FIELDS, exact_rate), limit={e: 0}))

    # II.11 constitutive moments
    M_rest = restoring_moment()
    printed_11 = (sp.Eq(M_zeta, S.GI_p * S.Omega_zeta), sp.Eq(M_xi, S.EI_xi * S.Omega_xi),
                  sp.Eq(M_eta, S.EI_eta * S.Omega_eta))
    out.append(LedgerEntry(
        "II.11", "II.3", "restoring moment: M^zeta = GI^p Omega^zeta, M^xi = EI^xixi Omega^xi, "
        "M^eta = EI^etaeta Omega^eta", "definition",
        printed_11, tuple(sp.Eq(lhs, M_rest[k]) for k, lhs in enumerate((M_zeta, M_xi, M_eta))),
        "Constitutive law of the model (linear elastic, principal axes, assumptions 1-5; Love pp. 389-395). "
        "The OCR's 'GI^P_Omega^zeta' is the product GI^p Omega^zeta."))

    # II.12 bending moment on n and b
    Mb, Mn, Ibb, Inb = bending_projections()
    derived_b = EI_bb * K_curv * _ratio(Mb, K_curv * Ibb)
    derived_n = -EI_nb * K_curv * _ratio(Mn, -K_curv * Inb)
    out.append(LedgerEntry(
        "II.12", "II.3", "M^b = EI^bb K, M^n = -EI^nb K", "verified",
        (sp.Eq(M_b, EI_bb * K_curv), sp.Eq(M_n, -EI_nb * K_curv)),
        (sp.Eq(M_b, derived_b), sp.Eq(M_n, derived_n)),
        "Summary of App. B (B.27, B.28). Derived here independently: the bending part of II.11 projected "
        "on b = cos(alpha) xi + sin(alpha) eta and n = b x zeta gives K (EI^xixi cos^2 alpha + "
        "EI^etaeta sin^2 alpha) and K sin(alpha) cos(alpha) (EI^xixi - EI^etaeta), alpha = pi - f of App. B; these are EI^bb K and -EI^nb K with EI^bb = int E q_n^2, "
        "EI^nb = int E q_n q_b of the section (ratios computed, not assumed)."))

    # II.13 T = EA e (App. C)
    P_C18 = S.EA * e + 2 * S.nu * (p_i_total * S.A_i - p_o * S.A_o)             # App. C, C.18
    T_exact = P_C18 + p_o * S.A_o - (p_i_prime + S.p + S.rho_i * S.c ** 2) * S.A_i  # II.91.2
    T_exact = sp.expand(T_exact.subs(S.nu, sp.Rational(1, 2) - nu_defect))
    out.append(LedgerEntry(
        "II.13", "II.3", "tension-strain law T = EA e", "approximation",
        sp.Eq(S.T, S.EA * e), sp.Eq(S.T, T_exact.subs({nu_defect: 0, S.c: 0})),
        "Summary of App. C. Exactly (II.91.2 with P from C.18, nu = 1/2 - delta_nu): T = EA e + "
        "2 delta_nu (p_o A_o - p_i A_i) - rho_i c^2 A_i. II.13 takes nu = 1/2 (C.21) and drops "
        "rho_i c^2 A_i (C.19: rho_i c^2 << p_i). The limit c -> 0 is only the device that removes that "
        "term; the flow speed c is kept elsewhere.",
        exact=sp.Eq(S.T, T_exact), limit={nu_defect: 0, S.c: 0}))
    return tuple(out)


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.1-II.13."""
    return list(_entries())
