"""Euler angles, the rotation matrix C and the rates Omega and omega (seed II.4, II.6, II.8).

Derivation, from first principles:

1. C is the product of three elementary (passive) rotations: phi about k, theta
   about the once-rotated axis xi_2, psi about the final zeta axis (II.14, II.15).
   Its rows are the inertial components of the body triad zeta, xi, eta.
2. The rotation rate of the body triad along s (Omega, II.10) and in time (omega,
   II.31) follow from the skew-symmetric matrix C_v C^T (v = s or t):
   d e_i / dv = (C_v C^T)_ij e_j, and comparing with d e_i/dv = Omega x e_i gives
   Omega^zeta = (C_v C^T)_23, Omega^xi = -(C_v C^T)_13, Omega^eta = (C_v C^T)_12.
   This is independent of the seed's route (projection of II.16 / II.36), which the
   ledger entries then verify.
3. The inverse relations (II.48-II.53) solve the linear system for the Euler-angle
   derivatives; the determinant cos(theta) vanishes at theta = +-pi/2, the
   singularity of this set of Euler angles (II.4).
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry

# Inertial unit vectors as component columns.
I_VEC, J_VEC, K_VEC = sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1])


def elementary_rotations(phi, theta, psi) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """The three passive rotations of II.4, each 3x3: (R_phi about k, R_theta about
    xi_2, R_psi about zeta), so that C = R_psi R_theta R_phi."""
    cph, sph = sp.cos(phi), sp.sin(phi)
    cth, sth = sp.cos(theta), sp.sin(theta)
    cps, sps = sp.cos(psi), sp.sin(psi)
    r_phi = sp.Matrix([[cph, sph, 0], [-sph, cph, 0], [0, 0, 1]])
    r_theta = sp.Matrix([[cth, 0, -sth], [0, 1, 0], [sth, 0, cth]])
    r_psi = sp.Matrix([[1, 0, 0], [0, cps, sps], [0, -sps, cps]])
    return r_phi, r_theta, r_psi


def rotation_matrix(phi=S.phi, theta=S.theta, psi=S.psi) -> sp.Matrix:
    """C of U'' = C U (II.14), shape (3, 3): rows are zeta, xi, eta in i, j, k (II.15)."""
    r_phi, r_theta, r_psi = elementary_rotations(phi, theta, psi)
    return sp.expand(r_psi * r_theta * r_phi)


def body_triad(C: sp.Matrix | None = None) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """(zeta, xi, eta) as inertial component columns, shape (3, 1) each (II.14)."""
    C = rotation_matrix() if C is None else C
    return C.row(0).T, C.row(1).T, C.row(2).T


def xi2(phi=S.phi) -> sp.Matrix:
    """The once-rotated axis xi_2 in i, j, k (II.17), shape (3, 1)."""
    return elementary_rotations(phi, 0, 0)[0].row(1).T


def trig_reduce(expr):
    """Canonical form of a polynomial in sines and cosines: expand, then replace
    cos(a)**n (n >= 2) by cos(a)**(n-2) * (1 - sin(a)**2) until none is left.

    Much faster than ``simplify`` on these expressions and exact: two such
    polynomials are equal iff their reduced forms are identical.
    """
    expr = sp.expand(expr)
    for _ in range(8):
        new = expr.replace(
            lambda e: e.is_Pow and isinstance(e.base, sp.cos) and e.exp.is_Integer and e.exp >= 2,
            lambda e: sp.cos(e.base.args[0]) ** (e.exp - 2) * (1 - sp.sin(e.base.args[0]) ** 2))
        new = sp.expand(new)
        if new == expr:
            break
        expr = new
    return expr


@functools.lru_cache(maxsize=None)
def rate_from_rotation(var) -> sp.Matrix:
    """Body components [zeta, xi, eta] of the triad's rotation rate along ``var``.

    ``var = s`` gives Omega (II.18-II.20), ``var = t`` gives omega (II.37-II.39),
    computed from the skew matrix C_var C^T (module docstring, step 2).
    Returns shape (3, 1) in terms of the Euler-angle fields and their derivatives.
    """
    C = rotation_matrix()
    Cv = C.diff(var)
    entry = lambda i, j: trig_reduce((Cv.row(i) * C.row(j).T)[0, 0])  # (C_v C^T)_ij
    return sp.Matrix([entry(1, 2), -entry(0, 2), entry(0, 1)])


def rate_vector_inertial(var) -> sp.Matrix:
    """phi_v k + theta_v xi_2 + psi_v zeta in i, j, k (II.16 for s, II.36 for t)."""
    zeta, _, _ = body_triad()
    return S.phi.diff(var) * K_VEC + S.theta.diff(var) * xi2() + S.psi.diff(var) * zeta


def euler_rates(var, rate_components) -> sp.Matrix:
    """Solve the rate relations for [phi_v, theta_v, psi_v] (II.48-II.50a, II.51-II.53a).

    Parameters
    ----------
    var : sympy.Symbol
        ``s`` or ``t``.
    rate_components : sequence of 3 expressions
        The body components [zeta, xi, eta] of the rate (Omega or omega fields).

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        [phi_v, theta_v, psi_v] in terms of the rate components and the angles.
    """
    d = [sp.Symbol(f"_d{n}") for n in ("phi", "theta", "psi")]
    rates = rate_from_rotation(var)
    rep = {S.phi.diff(var): d[0], S.theta.diff(var): d[1], S.psi.diff(var): d[2]}
    eqs = [sp.Eq(rates[i].subs(rep), rate_components[i]) for i in range(3)]
    sol = sp.solve(eqs, d, dict=True)[0]
    return sp.Matrix([sp.factor(trig_reduce(sp.together(sol[d_]))) for d_ in d])


OMEGA_FIELDS = sp.Matrix([S.Omega_zeta, S.Omega_xi, S.Omega_eta])
OMEGA_T_FIELDS = sp.Matrix([S.omega_zeta, S.omega_xi, S.omega_eta])


@functools.lru_cache(maxsize=None)
def euler_rates_s() -> sp.Matrix:
    """[phi_s, theta_s, psi_s] in terms of Omega (II.48, II.49, II.50b form), shape (3, 1)."""
    return euler_rates(S.s, OMEGA_FIELDS)


@functools.lru_cache(maxsize=None)
def euler_rates_t() -> sp.Matrix:
    """[phi_t, theta_t, psi_t] in terms of omega (II.51, II.52, II.53b form), shape (3, 1)."""
    return euler_rates(S.t, OMEGA_T_FIELDS)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def ledger_entries() -> list[LedgerEntry]:
    """Entries II.14-II.20, II.36-II.39, II.48-II.53b."""
    ph, th, ps = S.phi, S.theta, S.psi
    sin, cos, tan = sp.sin, sp.cos, sp.tan
    C = rotation_matrix()
    Csym = sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"c_{i + 1}{j + 1}"))
    U = sp.Matrix(sp.symbols("i_vec j_vec k_vec"))
    Upp = sp.Matrix(sp.symbols("zeta_vec xi_vec eta_vec"))
    out = [
        LedgerEntry(
            "II.14", "II.4", "body triad from the inertial triad, U'' = C U", "definition",
            sp.Eq(Upp, Csym * U), sp.Eq(Upp, Csym * U),
            "Defines C = [c_ij]; its rows are zeta, xi, eta in i, j, k. "
            "The OCR writes U'' = [xi, zeta, eta]^T here; the nomenclature and II.4 give [zeta, xi, eta]^T."),
    ]
    printed_C = sp.Matrix([
        [cos(th) * cos(ph), cos(th) * sin(ph), -sin(th)],
        [sin(th) * sin(ps) * cos(ph) - cos(ps) * sin(ph), sin(th) * sin(ps) * sin(ph) + cos(ps) * cos(ph),
         cos(th) * sin(ps)],
        [sin(th) * cos(ps) * cos(ph) + sin(ps) * sin(ph), sin(th) * cos(ps) * sin(ph) - sin(ps) * cos(ph),
         cos(th) * cos(ps)],
    ])
    out.append(LedgerEntry(
        "II.15", "II.4", "rotation matrix C as the product of three elementary rotations", "verified",
        sp.Eq(Csym, printed_C), sp.Eq(Csym, C),
        "C = R_psi(zeta) R_theta(xi_2) R_phi(k), computed by SymPy."))
    for k in range(9):
        i, j = divmod(k, 3)
        out.append(LedgerEntry(
            f"II.15.{k + 1}", "II.4", f"element c_{i + 1}{j + 1} of C", "verified",
            sp.Eq(Csym[i, j], printed_C[i, j]), sp.Eq(Csym[i, j], C[i, j]),
            "Element of the product of elementary rotations."))

    # II.16 / II.36: rate vectors as the sum of the elementary rates.
    for eq, var, sym, sec in (("II.16", S.s, "Omega", "II.4"), ("II.36", S.t, "omega", "II.6")):
        body = rate_from_rotation(var)
        inertial = (C.T * body).applyfunc(trig_reduce)
        printed = rate_vector_inertial(var)
        vec = sp.Matrix(sp.symbols(f"{sym}_i {sym}_j {sym}_k"))
        out.append(LedgerEntry(
            eq, sec, f"{sym} = phi_{var} k + theta_{var} xi_2 + psi_{var} zeta", "verified",
            sp.Eq(vec, printed), sp.Eq(vec, inertial),
            f"Derived as C^T times the body components read off the skew matrix C_{var} C^T."
            + (" The OCR prints dots over the angles (phi-dot_s); read as s-derivatives." if var == S.s else "")))
    out.append(LedgerEntry(
        "II.17", "II.4", "the once-rotated axis xi_2", "verified",
        sp.Eq(sp.Matrix(sp.symbols("xi2_i xi2_j xi2_k")), sp.Matrix([-sin(ph), cos(ph), 0])),
        sp.Eq(sp.Matrix(sp.symbols("xi2_i xi2_j xi2_k")), xi2()), "Second row of the rotation by phi about k."))

    # II.18-II.20 and II.37-II.39.
    for var, first, fields, sec in ((S.s, 18, OMEGA_FIELDS, "II.4"), (S.t, 37, OMEGA_T_FIELDS, "II.6")):
        rates = rate_from_rotation(var)
        dph, dth, dps = ph.diff(var), th.diff(var), ps.diff(var)
        printed = [dps - dph * sin(th),
                   dth * cos(ps) + dph * cos(th) * sin(ps),
                   -dth * sin(ps) + dph * cos(th) * cos(ps)]
        comp = ("zeta", "xi", "eta")
        for k in range(3):
            out.append(LedgerEntry(
                f"II.{first + k}", sec, f"{'Omega' if var == S.s else 'omega'}^{comp[k]} from the Euler angles",
                "verified", sp.Eq(fields[k], printed[k]), sp.Eq(fields[k], rates[k]),
                f"Read off the skew matrix C_{var} C^T; equals the projection of "
                f"{'II.16' if var == S.s else 'II.36'} on {comp[k]}."))

    # II.48-II.53b inverse relations.
    for var, first, fields, sec, rates in ((S.s, 48, OMEGA_FIELDS, "II.8", euler_rates_s()),
                                           (S.t, 51, OMEGA_T_FIELDS, "II.8", euler_rates_t())):
        Oz, Ox, Oe = fields
        dph, dth, dps = ph.diff(var), th.diff(var), ps.diff(var)
        name = "Omega" if var == S.s else "omega"
        out.append(LedgerEntry(
            f"II.{first}", sec, f"phi_{var} from {name}", "verified",
            sp.Eq(dph, (Ox * sin(ps) + Oe * cos(ps)) / cos(th)), sp.Eq(dph, rates[0]),
            "Solving II.18-II.20 (II.37-II.39) for the angle rates; singular at theta = +-pi/2."))
        out.append(LedgerEntry(
            f"II.{first + 1}", sec, f"theta_{var} from {name}", "verified",
            sp.Eq(dth, Ox * cos(ps) - Oe * sin(ps)), sp.Eq(dth, rates[1]),
            "Solving the rate relations for theta's rate."))
        out.append(LedgerEntry(
            f"II.{first + 2}a", sec, f"psi_{var} from {name} and phi_{var}", "verified",
            sp.Eq(dps, Oz + dph * sin(th)), sp.Eq(dps, Oz + dph * sin(th)),
            "Rearranged II.18 (II.37); consistent with the solved system (see the b form)."))
        tan_form = Oz + tan(th) * (Ox * sin(ps) + Oe * cos(ps))
        if var == S.s:
            w = OMEGA_T_FIELDS
            printed_b = w[0] + tan(th) * (w[1] * sin(ps) + w[2] * cos(ps))
            note = ("OCR or typesetting slip of the paper: the printed right-hand side uses omega "
                    "(angular velocity) instead of Omega; it repeats II.53b. Substituting II.48 in II.50a "
                    "gives psi_s = Omega^zeta + tan(theta)(Omega^xi sin(psi) + Omega^eta cos(psi)).")
            status = "corrected"
            # the printed right-hand side read with Omega for omega
            reading_b = sp.Eq(dps, tan_form)
        else:
            printed_b = tan_form
            note = "II.51 substituted in II.53a."
            status = "verified"
            reading_b = None
        out.append(LedgerEntry(
            f"II.{first + 2}b", sec, f"psi_{var} from {name} alone", status,
            sp.Eq(dps, printed_b), sp.Eq(dps, rates[2]), note, reading=reading_b))
        # The group number (cited as "(II.50)", "(II.53)" in the text): both forms together.
        out.append(LedgerEntry(
            f"II.{first + 2}", sec, f"psi_{var}: forms a and b together", status,
            (sp.Eq(dps, Oz + dph * sin(th)), sp.Eq(dps, printed_b)),
            (sp.Eq(dps, Oz + dph * sin(th)), sp.Eq(dps, rates[2])),
            f"II.{first + 2}a verified; II.{first + 2}b {status}" + (": " + note if status == "corrected" else "."),
            reading=(sp.Eq(dps, Oz + dph * sin(th)), reading_b) if reading_b is not None else None))
    return out
