"""Angular momentum of the riser material and its rate (seed II.9, II.57-II.64).

Derivation, from first principles:

1. A vector given by body components, h = sum_k h_k e_k with (e_1, e_2, e_3) =
   (zeta, xi, eta) = U'', changes along a variable v (t or s) both through its
   components and through the triad: d h / dv = sum_k (h_k)_v e_k + sum_k h_k (e_k)_v.
   The triad turns with the rate w of the frame along v (omega for v = t, II.71;
   Omega for v = s, II.41): (e_k)_v = w x e_k, so the second sum is w x h.
   :func:`rate_of_body_vector` does exactly this sum; it is the rule of II.30,
   II.42, II.61 and (following the fluid) II.88-II.90.
2. The independent check of the rule: the inertial components of h are C^T h (the
   rows of C are zeta, xi, eta in i, j, k, II.14), so the body components of dh/dv
   are C (C^T h)_v, computed by differentiating the Euler-angle form of C
   (:func:`direct_rate_of_body_vector`).  With w in its Euler-angle form
   (II.18-II.20, II.37-II.39 from :func:`derivation.rotation.rate_from_rotation`)
   both agree identically (:func:`rate_rule_residual` is zero after
   :func:`derivation.rotation.trig_reduce`).
3. In principal axes the angular momentum per length about the centroid is
   H_R = diag(J_R) omega (II.58-II.60); the principal moments are constant in time
   (the axes are fixed in the element), so (H_R^k)_t = J_R^kk omega^k_t and the rule
   gives II.62-II.64.
"""
from __future__ import annotations

import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry
from .rotation import rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t

#: Body components of the triad's own unit vectors zeta, xi, eta (II.14).
BODY_UNIT_VECTORS = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))
#: omega (II.31) and Omega (II.44) as fields, body components [zeta, xi, eta].
OMEGA_T_FIELDS = sp.Matrix([S.omega_zeta, S.omega_xi, S.omega_eta])
OMEGA_S_FIELDS = sp.Matrix([S.Omega_zeta, S.Omega_xi, S.Omega_eta])
#: Principal mass inertias per length of the riser material (II.58-II.60).
J_R_PRINCIPAL = (S.J_R_zeta, S.J_R_xi, S.J_R_eta)

_SECTION = "II.9"


def rate_of_body_vector(components, component_rates, frame_rate) -> sp.Matrix:
    """Body components of the rate of h = sum_k h_k e_k (II.30, II.61).

    The triad turns with ``frame_rate`` (e_k rate = frame_rate x e_k, II.41/II.71),
    so the rate is sum_k (h_k rate) e_k + sum_k h_k (frame_rate x e_k).

    Parameters
    ----------
    components : sequence of 3 expressions
        h_k, the body components [zeta, xi, eta] of the vector.
    component_rates : sequence of 3 expressions
        The rates of the components (partial derivatives, or the material
        derivative when following the internal fluid, II.81).
    frame_rate : Matrix (3, 1)
        Body components of the triad's rotation rate (omega, Omega or omega^f).

    Returns
    -------
    sympy.Matrix, shape (3, 1)
    """
    h = sp.Matrix(components)
    w = sp.Matrix(frame_rate)
    result = sp.Matrix(component_rates)
    for k, e_k in enumerate(BODY_UNIT_VECTORS):
        result += h[k] * w.cross(e_k)  # h_k * (e_k)_v with (e_k)_v = w x e_k
    return result


def body_vector_derivative(h: sp.Matrix, var) -> sp.Matrix:
    """Body components of d/dvar (h . U'') with the fields omega (var = t) or Omega (var = s).

    Parameters
    ----------
    h : Matrix (3, 1)
        Body components, functions of s and t.
    var : sympy.Symbol
        ``s`` or ``t``.
    """
    frame = OMEGA_T_FIELDS if var == t else OMEGA_S_FIELDS
    return rate_of_body_vector(h, sp.Matrix(h).diff(var), frame)


def direct_rate_of_body_vector(h: sp.Matrix, var) -> sp.Matrix:
    """Body components of d/dvar (C^T h), i.e. C (C^T h)_var, with C in Euler angles (II.15).

    The independent check of :func:`rate_of_body_vector` (module docstring, step 2).
    """
    C = rotation_matrix()
    return (C * (C.T * sp.Matrix(h)).diff(var)).applyfunc(trig_reduce)


def generic_body_vector(name: str = "h") -> sp.Matrix:
    """A body vector with generic components h_zeta(s, t), h_xi(s, t), h_eta(s, t)."""
    return sp.Matrix([sp.Function(f"{name}_{k}", real=True)(s, t) for k in ("zeta", "xi", "eta")])


@functools.lru_cache(maxsize=None)
def rate_rule_residual(var) -> sp.Matrix:
    """Rule (with the Euler-angle form of omega or Omega) minus direct differentiation.

    Zero for a generic vector h(s, t) when the rule of II.61 is right; shape (3, 1).
    """
    h = generic_body_vector()
    rule = rate_of_body_vector(h, h.diff(var), rate_from_rotation(var))
    return (rule - direct_rate_of_body_vector(h, var)).applyfunc(trig_reduce)


def riser_angular_momentum() -> sp.Matrix:
    """H_R,C in body components, diag(J_R) omega (II.58-II.60), shape (3, 1)."""
    return sp.diag(*J_R_PRINCIPAL) * OMEGA_T_FIELDS


@functools.lru_cache(maxsize=None)
def dHR_dt() -> sp.Matrix:
    """Body components of dH_R,C/dt (II.62-II.64), shape (3, 1).

    The rule of II.61 applied to H_R = diag(J_R) omega with J_R constant in time:
    J_R^kk omega^k_t + (omega x H_R)_k.
    """
    H = riser_angular_momentum()
    return rate_of_body_vector(H, H.diff(t), OMEGA_T_FIELDS).applyfunc(sp.expand)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def _body_symbols(stem: str) -> sp.Matrix:
    return sp.Matrix([sp.Symbol(f"{stem}_{k}", real=True) for k in ("zeta", "xi", "eta")])


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.57-II.64 (section II.9)."""
    out: list[LedgerEntry] = []
    H_vec = sp.Symbol("H_RC_vec")
    H_comp = _body_symbols("H_RC")
    U_body = sp.Matrix(sp.symbols("zeta_vec xi_vec eta_vec"))  # U'' (II.14)
    U_prime = sp.Matrix(sp.symbols("Uprime_1 Uprime_2 Uprime_3"))  # U' as the OCR prints it
    out.append(LedgerEntry(
        "II.57", _SECTION, "riser angular momentum analysed in the body triad", "corrected",
        sp.Eq(H_vec, (H_comp.T * U_prime)[0, 0]), sp.Eq(H_vec, (H_comp.T * U_body)[0, 0]),
        "OCR slip: printed '. U'' (one prime); the components are along the principal axes "
        "zeta, xi, eta, i.e. the body triad U'' (II.14), as in II.61 and II.84."))

    H = riser_angular_momentum()
    w = OMEGA_T_FIELDS
    names = ("zeta", "xi", "eta")
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{58 + k}", _SECTION, f"H_R,C^{names[k]} in principal axes", "definition",
            sp.Eq(H_comp[k], J_R_PRINCIPAL[k] * w[k]), sp.Eq(H_comp[k], H[k]),
            "Angular momentum per length about the centroid, diag(J_R) omega: zeta, xi, eta are "
            "principal axes of the element's mass inertia (assumption 7)."))

    # II.61 for a generic body vector: the rule (printed) against direct differentiation.
    h = generic_body_vector("H_RC")
    omega_euler = rate_from_rotation(t)
    dH_vec = _body_symbols("dHRC_dt")
    printed61 = (h.diff(t) + omega_euler.cross(h)).applyfunc(trig_reduce)
    out.append(LedgerEntry(
        "II.61", _SECTION, "rate of a vector given by body components", "verified",
        sp.Eq(dH_vec, printed61), sp.Eq(dH_vec, direct_rate_of_body_vector(h, t)),
        "Derived as C (C^T H)_t with C and omega in Euler angles (II.15, II.37-II.39), for a "
        "generic H(s, t); equals [H_t] . U'' + omega x H (rate_of_body_vector)."))

    dH = dHR_dt()
    JRz, JRx, JRe = J_R_PRINCIPAL
    wz, wx, we = w
    printed = [
        JRz * wz.diff(t) + (JRe - JRx) * wx * we,
        JRx * wx.diff(t) + (JRz - JRe) * we * wz,
        JRe * we.diff(t) + (JRx - JRz) * wz * wx,
    ]
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{62 + k}", _SECTION, f"dH_R,C^{names[k]}/dt", "verified",
            sp.Eq(dH_vec[k], printed[k]), sp.Eq(dH_vec[k], dH[k]),
            "II.61 applied to II.58-II.60 with J_R constant in time: "
            "J_R omega_t + omega x (J_R omega)."))
    return out
