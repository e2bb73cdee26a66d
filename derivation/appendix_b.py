"""Appendix B: the Frenet frame and the constitutive relations in C-t-n-b (B.1-B.28).

Three small pieces of calculus carry the whole appendix:

* the **Frenet frame** ``F = [t n b]`` (columns, inertial components): ``F`` is
  orthogonal, so ``W = F^T F_s`` is skew-symmetric; ``t_s = K n`` (B.3-B.5) fixes
  its first column, the torsion is its remaining entry, and ``F_s = F W`` gives the
  Frenet relations B.7-B.9.  Vectors written in the Frenet basis are then
  differentiated by ``c -> c_s + W c``, which gives B.10;
* the **body frame** ``C zeta xi eta``: the infinitesimal rotation ``dphi = Omega ds``
  (II.10) of the frame, written as a product of elementary rotations about the
  body axes, has the rate matrix ``Omega^`` (``Omega^ c = Omega x c``); body
  components are differentiated by ``c -> c_s + Omega^ c`` (B.11, B.18);
* the **angle f** from n to eta (Fig. B.1, not reproduced in the OCR):
  ``n = sin f xi + cos f eta``, i.e. the right-handed rotation by f about
  ``t = zeta`` carries n into eta.  This is the orientation for which the printed
  signs of B.14, B.15, B.17, B.19 and the ``phi = f - pi/2`` of B.24 all hold.

The rigidities about n, b (B.24-B.26) reuse the rotation formulas derived in
:mod:`derivation.appendix_a`.

Findings (recorded in the ledger notes): B.6 prints the component formula of the
binormal with the index ``gamma^j`` where the cross product gives ``gamma^i``;
B.13 lost its subscripts ``s`` (it reads ``tau^2 = l_1^2 + l_2^2 + l_3^2``, which is
``tau^2 = 1``; the derivation gives ``tau^2 = |b_s|^2``); B.21 and B.23 print ``M^eta``
where they mean ``M^n``.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR8

from . import appendix_a as A
from . import symbols as S
from .ledger import LedgerEntry

SECTION = "App. B"

s, t = S.s, S.t


def _field(name: str) -> sp.Expr:
    """A real quantity along the centreline at fixed time: ``name(s, t)``."""
    return sp.Function(name, real=True)(s, t)


# ----------------------------------------------------------------------------
# appendix-local symbols (names are the seed's typography; ledger.to_latex shows them)
# ----------------------------------------------------------------------------
#: Inertial components x^i of the position R of C (B.2).
x_vec = sp.Matrix([_field(f"x^{{{i}}}") for i in (1, 2, 3)])
#: Components alpha^i, beta^i, gamma^i of t, n, b in OXYZ (B.3, B.4, B.6).
alpha = sp.Matrix([_field(rf"\alpha^{{{i}}}") for i in (1, 2, 3)])
beta = sp.Matrix([_field(rf"\beta^{{{i}}}") for i in (1, 2, 3)])
gamma = sp.Matrix([_field(rf"\gamma^{{{i}}}") for i in (1, 2, 3)])
#: Curvature K (B.5), geometric torsion tau (B.10), angle f from n to eta (Fig. B.1).
K = _field("K")
tau = _field(r"\tau")
f = _field("f")
#: Direction cosines l_1, l_2, l_3 of b in C zeta xi eta (B.13-B.15).
l_vec = sp.Matrix([_field(f"l_{{{i}}}") for i in (1, 2, 3)])
#: Components along zeta, xi, eta of the total derivative b_s (the seed's l_{is}, B.13, B.18).
b_s_components = sp.Matrix(sp.symbols(r"l_{1s} l_{2s} l_{3s}", real=True))
#: Components along zeta, xi, eta of the total derivative t_s (B.11).
t_s_components = sp.Matrix(sp.symbols(r"(t_{s})^{\zeta} (t_{s})^{\xi} (t_{s})^{\eta}", real=True))
#: The column triad U of B.1 and the unit vectors i, j, k (same names as derivation.rotation).
U_triad = sp.Matrix(sp.symbols("U_{1} U_{2} U_{3}"))
unit_ijk = sp.Matrix(sp.symbols("i_vec j_vec k_vec"))
R_vec = sp.Symbol(r"\vec{R}")
#: Body components of Omega (II.10): the shared fields.
Omega_body = sp.Matrix([S.Omega_zeta, S.Omega_xi, S.Omega_eta])
#: Restoring moment components along zeta, xi, eta and along b, n.
M_zeta, M_xi, M_eta = sp.symbols("M^zeta M^xi M^eta", real=True)
M_b, M_n = sp.symbols("M^b M^n", real=True)
#: Rigidities about n, b and their product (B.24-B.28).
EI_nn = sp.Symbol("EI^nn", positive=True)
EI_bb = sp.Symbol("EI^bb", positive=True)
EI_nb = sp.Symbol("EI^nb", real=True)

_E1 = sp.Matrix([1, 0, 0])  # t = zeta in body components; R_s = t in Frenet components


def _eq(lhs, rhs):
    return sp.Eq(lhs, rhs, evaluate=False)


def frame_rate_matrix() -> sp.Matrix:
    """Rate matrix Omega^ of the body frame along s (II.10), from elementary rotations.

    The frame at s + ds is the frame at s turned by the small angles
    ``Omega^zeta ds, Omega^xi ds, Omega^eta ds`` about its own axes; to first order
    the order of the three turns does not matter.  Returns d/ds of the product at
    ds = 0, which acts on body components as ``Omega x``.
    """
    eps = sp.Symbol("epsilon", real=True)

    def turn(axis: int, angle: sp.Expr) -> sp.Matrix:
        c, s_ = sp.cos(angle), sp.sin(angle)
        j, k = [(1, 2), (2, 0), (0, 1)][axis]  # right-handed (axis, j, k)
        R = sp.eye(3)
        R[j, j], R[j, k], R[k, j], R[k, k] = c, -s_, s_, c
        return R

    step = turn(0, eps * S.Omega_zeta) * turn(1, eps * S.Omega_xi) * turn(2, eps * S.Omega_eta)
    return step.diff(eps).subs(eps, 0)


@functools.lru_cache(maxsize=1)
def _derivation() -> dict:
    out: dict = {}
    R_s, R_ss, R_sss = x_vec.diff(s), x_vec.diff(s, 2), x_vec.diff(s, 3)
    out["R_derivatives"] = (R_s, R_ss, R_sss)
    # --- B.3: t = R_s/|R_s| with |R_s| = 1 + e (unnumbered line after B.3).
    speed = sp.Symbol("speed", positive=True)
    speed_of_e = sp.solve(sp.Eq(S.e, speed - 1), speed)[0]
    out["t_exact"] = R_s / speed_of_e
    out["t"] = out["t_exact"].subs(S.e, 0)  # e << 1: differentiate in s for s*
    # --- B.4, B.5: t_s = R_ss; its length is K, its direction n.
    t_s = out["t"].diff(s)
    out["K_of_x"] = sp.sqrt(t_s.dot(t_s))
    out["n_of_x"] = t_s / K
    # --- B.6: b = t x n, in alpha/beta and in x derivatives.
    out["b_of_tn"] = alpha.cross(beta)
    out["b_of_x"] = out["t"].cross(out["n_of_x"])
    # --- B.7-B.9: F^T F = I  =>  W = F^T F_s is skew; t_s = K n fixes column 1.
    w = sp.Matrix(3, 3, sp.symbols("w0:9"))
    skew = sp.solve(list(w + w.T), [w[0, 0], w[1, 1], w[2, 2], w[0, 1], w[0, 2], w[1, 2]], dict=True,
                    simplify=False)[0]
    # n . t_s = K n . n = K;  b . t_s = K b . n = 0;  tau := b . n_s (sign convention of B.9)
    W = w.subs(skew).subs({w[1, 0]: K, w[2, 0]: 0, w[2, 1]: tau})
    out["W"] = W
    F = sp.Matrix.hstack(alpha, beta, gamma)
    out["F_s"] = F * W  # columns: t_s, n_s, b_s

    # --- B.10: R_s, R_ss, R_sss in Frenet components, c -> c_s + W c.
    def frenet_d(c):
        return c.diff(s) + W * c

    Rs_c = _E1
    Rss_c = frenet_d(Rs_c)
    Rsss_c = frenet_d(Rss_c)
    triple_in_frame = sp.Matrix.vstack(Rs_c.T, Rss_c.T, Rsss_c.T).det()  # right-handed orthonormal basis
    triple = sp.Symbol("triple")
    tau_of_triple = sp.solve(sp.Eq(triple, sp.expand(triple_in_frame)), tau, simplify=False)[0]
    out["triple_in_frame"] = sp.expand(triple_in_frame)
    out["tau_triple"] = tau_of_triple.subs(triple, R_s.dot(R_ss.cross(R_sss)))
    out["tau_det"] = tau_of_triple.subs(triple, sp.Matrix.vstack(R_s.T, R_ss.T, R_sss.T).det())

    # --- body frame: B.11, B.12.
    Omega_hat = frame_rate_matrix()
    out["Omega_hat"] = Omega_hat

    def body_d(c):
        return c.diff(s) + Omega_hat * c

    out["t_s_body"] = body_d(_E1)                       # t = zeta is fixed in the body
    K_b = _E1.cross(out["t_s_body"])                     # t x t_s = K t x n = K b (B.6, B.7)
    out["Omega_minus_Kb"] = sp.expand(Omega_body - K_b)  # what is left of Omega: along t
    out["Omega_B12"] = K * l_vec + out["Omega_minus_Kb"]
    # --- B.14, B.15: direction cosines of b from B.12.
    l_sol = sp.solve(list(Omega_body - out["Omega_B12"]), list(l_vec), dict=True, simplify=False)[0]
    out["l_of_Omega"] = l_sol
    # Fig. B.1: n = sin f xi + cos f eta; b = t x n.
    n_f = sp.Matrix([0, sp.sin(f), sp.cos(f)])
    b_f = _E1.cross(n_f)
    out["n_f"], out["b_f"] = n_f, b_f
    # --- B.13: b_s = -tau n (B.9), so |b_s|^2 = tau^2 |n|^2.
    b_s_B9 = -tau * n_f
    out["tau2_from_B9"] = sp.trigsimp(b_s_B9.dot(b_s_B9))
    # --- B.16: |b| = 1 with B.14, B.15.
    K2 = sp.Symbol("K2", positive=True)
    unit = (sum(l_sol[li] ** 2 for li in l_vec) - 1).subs(K**2, K2)
    out["K2"] = sp.solve(unit, K2)[0]
    # --- B.17: tan f = sin f / cos f = l_3 / (-l_2).
    assert sp.cancel(b_f[2] / (-b_f[1]) - sp.sin(f) / sp.cos(f)) == 0
    out["tan_f"] = sp.cancel(l_sol[l_vec[2]] / (-l_sol[l_vec[1]]))
    # Omega^xi, Omega^eta in terms of K and f (B.14 and B.15, both equalities).
    Omega_f = {
        S.Omega_xi: sp.solve(sp.Eq(l_sol[l_vec[1]], b_f[1]), S.Omega_xi, simplify=False)[0],
        S.Omega_eta: sp.solve(sp.Eq(l_sol[l_vec[2]], b_f[2]), S.Omega_eta, simplify=False)[0],
    }
    out["Omega_f"] = Omega_f
    # --- B.18: transport of b's body components; explicitly with b = b_f.
    out["b_s_transport"] = body_d(l_vec)
    b_s_f = body_d(b_f).subs(Omega_f).applyfunc(lambda c_: sp.factor(sp.expand(c_)))
    assert b_s_f[0] == 0  # consistent with b_s = -tau n having no zeta component
    out["b_s_f"] = b_s_f
    # --- B.19: n . b_s = -tau (B.9).
    out["Omega_zeta"] = sp.solve(sp.Eq(sp.trigsimp(b_s_f.dot(n_f)), -tau), S.Omega_zeta)[0]
    # --- B.20-B.23: moment projections and II.11.
    M_body = sp.Matrix([M_zeta, M_xi, M_eta])
    out["M_b"] = M_body.dot(b_f)
    out["M_n"] = M_body.dot(n_f)
    II11 = {M_xi: S.EI_xi * S.Omega_xi, M_eta: S.EI_eta * S.Omega_eta}
    out["M_b_K"] = sp.factor(sp.expand(out["M_b"].subs(II11).subs(Omega_f)), K)
    out["M_n_K"] = sp.factor(TR8(sp.expand(out["M_n"].subs(II11).subs(Omega_f))), K)
    # --- B.24-B.26: App. A with x, y -> n, b and phi = f - pi/2.
    rot = A.rotation_formulas()
    to_nb = {A.EI_xx: EI_nn, A.EI_yy: EI_bb, A.EI_xy: EI_nb, A.varphi: f - sp.pi / 2}
    out["EI_xi_nb"] = rot["EI_xixi"].subs(to_nb)
    out["EI_eta_nb"] = rot["EI_etaeta"].subs(to_nb)
    out["EI_xieta_nb"] = rot["EI_xieta"].subs(to_nb)
    out["EI_nb_principal"] = sp.solve(out["EI_xieta_nb"], EI_nb)[0]  # A.16: EI^{xi eta} = 0
    # --- B.27, B.28: B.22, B.23 with B.24, B.25 and B.26 (eliminate EI^nn).
    EI_nn_of_nb = sp.solve(sp.Eq(EI_nb, out["EI_nb_principal"]), EI_nn)[0]
    in_nb = {S.EI_xi: out["EI_xi_nb"], S.EI_eta: out["EI_eta_nb"]}
    out["M_b_nb"] = _simplify_in_f(out["M_b_K"].subs(in_nb).subs(EI_nn, EI_nn_of_nb))
    out["M_n_nb"] = _simplify_in_f(out["M_n_K"].subs(in_nb).subs(EI_nn, EI_nn_of_nb))
    return out


def _simplify_in_f(expr: sp.Expr) -> sp.Expr:
    """Simplify a rational function of the trigonometric functions of f.

    Cheaper than a general ``simplify``: write everything in cos f, sin f as symbols,
    reduce numerator and denominator modulo cos^2 + sin^2 - 1 and cancel.
    """
    cos_f, sin_f = sp.symbols("c_f s_f", real=True)
    in_cs = sp.expand_trig(expr.replace(sp.tan, lambda a: sp.sin(a) / sp.cos(a)))
    rational = sp.together(in_cs.subs({sp.cos(f): cos_f, sp.sin(f): sin_f}))
    num, den = sp.fraction(rational)
    circle = sin_f**2 + cos_f**2 - 1
    num = sp.rem(sp.expand(num), circle, sin_f)
    den = sp.rem(sp.expand(den), circle, sin_f)
    return sp.factor(sp.cancel(num / den)).subs({cos_f: sp.cos(f), sin_f: sp.sin(f)})


# ----------------------------------------------------------------------------
# helpers for numeric checks
# ----------------------------------------------------------------------------
def frenet_frame(R: sp.Matrix, u: sp.Symbol) -> dict[str, sp.Expr]:
    """Frenet quantities of a regular curve ``R(u)`` with any parameter ``u``.

    Derivatives with respect to arc length are taken by the chain rule,
    ``d/ds = |R_u|^{-1} d/du``, so ``u`` need not be the arc length.

    Parameters
    ----------
    R : sympy.Matrix, shape (3, 1)
        Inertial components of the position (B.2).
    u : sympy.Symbol
        Curve parameter.

    Returns
    -------
    dict
        ``t`` (B.3), ``n`` (B.4), ``b`` (B.6), ``K`` (B.5), ``tau`` (B.10, triple
        product form), ``speed`` = ``|R_u|`` and ``d_ds``, a function applying the
        arc-length derivative to an expression or matrix.
    """
    speed = sp.sqrt(R.diff(u).dot(R.diff(u)))

    def d_ds(v):
        return v.diff(u) / speed

    t_ = d_ds(R)
    t_s = d_ds(t_)
    K_ = sp.sqrt(t_s.dot(t_s))
    n_ = t_s / K_
    b_ = t_.cross(n_)
    R_ss, R_sss = t_s, d_ds(t_s)
    tau_ = t_.dot(R_ss.cross(R_sss)) / K_**2
    return {"t": t_, "n": n_, "b": b_, "K": K_, "tau": tau_, "speed": speed, "d_ds": d_ds}


def bending_moment_tnb(EI_xi, EI_eta, Omega_xi, Omega_eta):
    """Bending moment along b and n of a non-rotationally-uniform rod.

    Uses II.11 (``M^xi = EI^{xi xi} Omega^xi``, ``M^eta = EI^{eta eta} Omega^eta``), the
    curvature (B.16), the angle f from n to eta (B.14, B.15: ``cos f = -Omega^xi/K``,
    ``sin f = Omega^eta/K``) and the projections (B.20, B.21 with ``M^n`` on the left).

    Parameters
    ----------
    EI_xi, EI_eta : array_like
        Principal bending rigidities [N m^2].
    Omega_xi, Omega_eta : array_like
        Curvature components about xi and eta [1/m]; not both zero.

    Returns
    -------
    M_b, M_n : numpy.ndarray
        Moment components along b and n [N m].
    K : numpy.ndarray
        Curvature of the centreline [1/m] (B.16).
    f : numpy.ndarray
        Angle from n to eta [rad] (B.17).
    """
    EI_xi, EI_eta, Omega_xi, Omega_eta = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (EI_xi, EI_eta, Omega_xi, Omega_eta)))
    K_ = np.hypot(Omega_xi, Omega_eta)                      # (B.16)
    f_ = np.arctan2(Omega_eta, -Omega_xi)                   # (B.14), (B.15)
    M_xi_, M_eta_ = EI_xi * Omega_xi, EI_eta * Omega_eta    # (II.11)
    M_b_ = -M_xi_ * np.cos(f_) + M_eta_ * np.sin(f_)        # (B.20)
    M_n_ = M_xi_ * np.sin(f_) + M_eta_ * np.cos(f_)         # (B.21), M^n on the left
    return M_b_, M_n_, K_, f_


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    d = _derivation()
    R_s, R_ss, R_sss = d["R_derivatives"]
    E: list[LedgerEntry] = []

    def add(eq, title, status, printed, derived, note="", exact=None, limit=None):
        E.append(LedgerEntry(eq=eq, section=SECTION, title=title, status=status, printed=printed,
                             derived=derived, note=note, exact=exact, limit=limit))

    add("B.1", "column triad of the inertial unit vectors", "definition",
        _eq(U_triad, unit_ijk), _eq(U_triad, unit_ijk),
        "U = [i j k]^T along OX, OY (vertical, up), OZ.")
    add("B.2", "position of the centroid C", "definition",
        _eq(R_vec, sum(xi_ * ui for xi_, ui in zip(x_vec, unit_ijk))),
        _eq(R_vec, (x_vec.T * unit_ijk)[0]),
        "R = (x^1, x^2, x^3) . U.")
    add("B.3", "unit tangent", "approximation",
        _eq(alpha, R_s), _eq(alpha, d["t"]),
        "t = R_s/|R_s| exactly, and |R_s| = 1 + e (the unnumbered line after B.3, "
        "e = (R_s . R_s)^{1/2} - 1); the seed's final '= R_s' drops the strain, e << 1 "
        "(s used for s*). B.4-B.10 inherit this replacement of s* by s.",
        exact=_eq(alpha, d["t_exact"]), limit={S.e: 0})
    add("B.4", "principal normal", "definition",
        _eq(beta, R_ss / K), _eq(beta, d["n_of_x"]),
        "n = t_s/|t_s| with t = R_s (B.3), so beta^i = K^{-1} x^i_ss.")
    add("B.5", "curvature", "definition",
        _eq(K, sp.sqrt(sum(c**2 for c in R_ss))), _eq(K, d["K_of_x"]),
        "K = |t_s| = |R_ss|.")
    cyclic = [(0, 1, 2), (1, 2, 0), (2, 0, 1)]
    gamma_as_printed = [None, None, None]
    for i, j, k in cyclic:  # printed: gamma^j = K^{-1}(x^j_s x^k_ss - x^k_s x^j_ss)
        gamma_as_printed[j] = (R_s[j] * R_ss[k] - R_s[k] * R_ss[j]) / K
    add("B.6", "binormal", "corrected",
        (_eq(gamma, alpha.cross(beta)), _eq(gamma, sp.Matrix(gamma_as_printed))),
        (_eq(gamma, d["b_of_tn"]), _eq(gamma, d["b_of_x"])),
        "b = t x n is right; the component formula has an index slip: the cross product gives "
        "gamma^i = K^{-1}(x^j_s x^k_ss - x^k_s x^j_ss) for (i, j, k) cyclic, the print has "
        "gamma^j on the left (a component j cannot contain x^j).")
    add("B.7", "Frenet: t_s", "verified",
        _eq(alpha.diff(s), K * beta), _eq(alpha.diff(s), d["F_s"][:, 0]),
        "First column of F_s = F W; W = F^T F_s skew (F orthogonal), n . t_s = K, b . t_s = 0.")
    add("B.8", "Frenet: n_s", "verified",
        _eq(beta.diff(s), tau * gamma - K * alpha), _eq(beta.diff(s), d["F_s"][:, 1]),
        "Second column of F W: -K from skew symmetry, tau := b . n_s.")
    add("B.9", "Frenet: b_s", "verified",
        _eq(gamma.diff(s), -tau * beta), _eq(gamma.diff(s), d["F_s"][:, 2]),
        "Third column of F W by skew symmetry. The sign makes tau > 0 for a right-handed "
        "helix (checked in the tests, Hildebrand).")
    triple = R_s.dot(R_ss.cross(R_sss))
    det = sp.Matrix.vstack(R_s.T, R_ss.T, R_sss.T).det()
    add("B.10", "torsion from the derivatives of R", "verified",
        (_eq(tau, triple / K**2), _eq(tau, det / K**2)),
        (_eq(tau, d["tau_triple"]), _eq(tau, d["tau_det"])),
        "In Frenet components R_s = t, R_ss = K n, R_sss = K_s n + K(tau b - K t), so "
        "R_s . (R_ss x R_sss) = K^2 tau. Also the unnumbered triple-product form. tau = 0 "
        "for a plane curve.")
    add("B.11", "t_s from the rate of rotation Omega", "verified",
        _eq(t_s_components, Omega_body.cross(_E1)), _eq(t_s_components, d["t_s_body"]),
        "t = zeta is fixed in the body frame, whose rate matrix along s (II.10) is Omega x. "
        "Body components.")
    add("B.12", "Omega in terms of curvature and twist", "verified",
        _eq(Omega_body, K * l_vec + S.Omega_zeta * _E1), _eq(Omega_body, d["Omega_B12"]),
        "t x t_s = t x (Omega x t) = Omega - (t . Omega) t and t x t_s = K t x n = K b; "
        "b = (l_1, l_2, l_3) in body components.")
    add("B.13", "torsion from the derivative of b", "corrected",
        _eq(tau**2, sum(li**2 for li in l_vec)),
        _eq(d["tau2_from_B9"], sum(c**2 for c in b_s_components)),
        "Garbled: 'tau^2 = l_1^2 + l_2^2 + l_3^2' is tau^2 = 1 (direction cosines of a unit "
        "vector). From B.9, b_s = -tau n, so tau^2 = |b_s|^2 = l_{1s}^2 + l_{2s}^2 + l_{3s}^2 with "
        "l_{is} the components along zeta, xi, eta of the total derivative b_s (B.18) - the "
        "subscripts s were lost, as the sentence after it ('subscript s denotes...') shows. "
        "Also 'l_1 = 0 because b . xi = 0' must read b . zeta = 0.")
    l1, l2, l3 = l_vec
    lo = d["l_of_Omega"]
    add("B.14", "direction cosine of b on xi", "verified",
        (_eq(l2, S.Omega_xi / K), _eq(l2, -sp.cos(f))),
        (_eq(l2, lo[l2]), _eq(l2, d["b_f"][1])),
        "From B.12 (l_1 = 0, l_2 = Omega^xi/K) and b = t x n with n = sin f xi + cos f eta.")
    add("B.15", "direction cosine of b on eta", "verified",
        (_eq(l3, S.Omega_eta / K), _eq(l3, sp.sin(f))),
        (_eq(l3, lo[l3]), _eq(l3, d["b_f"][2])),
        "As B.14; the sign of sin f fixes the orientation of Fig. B.1: the right-handed turn "
        "by f about t carries n into eta.")
    add("B.16", "curvature from Omega^xi, Omega^eta", "verified",
        _eq(K**2, S.Omega_xi**2 + S.Omega_eta**2), _eq(K**2, d["K2"]),
        "OCR garbles it as 'K^2 = Omega^2 xi^2 + Omega^2 eta^2' (superscripts xi, eta read as "
        "2 and as factors); |b| = 1 with B.14, B.15.")
    add("B.17", "angle f", "verified",
        _eq(sp.tan(f), -S.Omega_eta / S.Omega_xi), _eq(sp.tan(f), d["tan_f"]),
        "tan f = l_3/(-l_2); OCR 'Omega^2 xi' is Omega^xi.")
    f_s = f.diff(s)
    add("B.18", "derivative of b in the moving frame", "verified",
        (_eq(b_s_components, l_vec.diff(s) + Omega_body.cross(l_vec)),
         _eq(b_s_components[1], sp.sin(f) * f_s - S.Omega_zeta * sp.sin(f)),
         _eq(b_s_components[2], sp.cos(f) * f_s - S.Omega_zeta * sp.cos(f))),
        (_eq(b_s_components, d["b_s_transport"]),
         _eq(b_s_components[1], d["b_s_f"][1]),
         _eq(b_s_components[2], d["b_s_f"][2])),
        "Transport theorem with the rate matrix of II.10; the explicit l_{2s}, l_{3s} (OCR "
        "'sin f_s - Omega^2 sin f' = f_s sin f - Omega^zeta sin f) follow with B.14, B.15.")
    add("B.19", "twist: Omega^zeta = f_s + tau", "verified",
        _eq(S.Omega_zeta, f_s + tau), _eq(S.Omega_zeta, d["Omega_zeta"]),
        "n . b_s = -tau (B.9) with the explicit b_s of B.18; OCR 'Omega^2' is Omega^zeta. "
        "The sign follows from zeta-xi-eta and t-n-b both right-handed.")
    add("B.20", "moment along b", "verified",
        _eq(M_b, -M_xi * sp.cos(f) + M_eta * sp.sin(f)), _eq(M_b, d["M_b"]),
        "M . b with b = -cos f xi + sin f eta.")
    add("B.21", "moment along n", "corrected",
        _eq(M_eta, M_xi * sp.sin(f) + M_eta * sp.cos(f)), _eq(M_n, d["M_n"]),
        "OCR slip: the left-hand side is printed M^eta; it is M . n = M^n. The right-hand side "
        "is confirmed.")
    add("B.22", "M^b from II.11", "verified",
        _eq(M_b, K * (S.EI_xi * sp.cos(f) ** 2 + S.EI_eta * sp.sin(f) ** 2)), _eq(M_b, d["M_b_K"]),
        "B.20 with M^xi = EI^{xi xi} Omega^xi, M^eta = EI^{eta eta} Omega^eta and B.14, B.15.")
    add("B.23", "M^n from II.11", "corrected",
        _eq(M_eta, K * (S.EI_eta - S.EI_xi) * sp.sin(2 * f) / 2), _eq(M_n, d["M_n_K"]),
        "Same OCR slip as B.21: printed M^eta on the left, it is M^n. Right-hand side confirmed.")
    sum_nb, diff_nb = (EI_nn + EI_bb) / 2, (EI_nn - EI_bb) / 2
    add("B.24", "EI^{xi xi} from the rigidities about n, b", "verified",
        _eq(S.EI_xi, sum_nb - diff_nb * sp.cos(2 * f) + EI_nb * sp.sin(2 * f)), _eq(S.EI_xi, d["EI_xi_nb"]),
        "A.12 with x, y -> n, b and phi = f - pi/2 (the angle from n to xi).")
    add("B.25", "EI^{eta eta} from the rigidities about n, b", "verified",
        _eq(S.EI_eta, sum_nb + diff_nb * sp.cos(2 * f) - EI_nb * sp.sin(2 * f)), _eq(S.EI_eta, d["EI_eta_nb"]),
        "A.13 with the same substitution.")
    add("B.26", "EI^nb from principal axes", "verified",
        _eq(EI_nb, (EI_bb - EI_nn) * sp.tan(2 * f) / 2), _eq(EI_nb, d["EI_nb_principal"]),
        "A.14 (corrected) = 0 (A.16) with the same substitution; undefined where cos 2f = 0.")
    add("B.27", "M^b = EI^bb K", "verified",
        _eq(M_b, EI_bb * K), _eq(M_b, d["M_b_nb"]),
        "B.22 with B.24, B.25 and EI^nn eliminated by B.26.")
    add("B.28", "M^n = -EI^nb K", "verified",
        _eq(M_n, -EI_nb * K), _eq(M_n, d["M_n_nb"]),
        "B.23 (with M^n) with B.24-B.26. Rotationally uniform rods: EI^nb = 0, M^n = 0 (II.12).")
    return tuple(E)


def ledger_entries() -> list[LedgerEntry]:
    """Ledger entries B.1-B.28, one per numbered equation of App. B."""
    return list(_entries())
