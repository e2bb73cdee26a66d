"""Appendix A: bending, extensional and torsional rigidity of a cross-section (A.1-A.19).

The section integrals of the seed, ``int_S E(P) g dS``, are represented by a
*symbolic density model*: the integral is a linear functional on polynomials
``g``, and each monomial maps to a moment symbol.  Two sets of moments are used:

* moments about the origin ``O`` of ``OXY`` (``int_S E X^a Y^b dS``), from which
  the E-weighted centroid (A.1, A.2) and the vanishing of the first moments about
  it (A.5) are *computed*;
* second moments about the centroid ``C`` (``int_S E x^2 dS`` ...), which A.6-A.8
  name ``EI^yy``, ``EI^xx``, ``EI^xy``.

The rotated rigidities (A.12-A.14) are then obtained by substituting the rotation
of axes (A.3a, A.4a) into the integrands ``eta^2``, ``xi^2``, ``xi*eta`` and
expanding; the principal axes (A.15-A.18) follow by differentiating with respect
to the rotation angle.  Everything symbolic is built lazily inside
:func:`ledger_entries` (cached), so that importing the module is cheap.

Findings (recorded in the ledger notes):

* A.5 prints ``int E xi dS = int E eta dS``; the derivation gives both *equal to
  zero* (first moments about the centroid vanish).
* A.14 prints ``EI^{xi xi}`` on the left where it must be ``EI^{xi eta}`` (OCR
  slip); its right-hand side, sign included, is confirmed.
* A.15: the side condition ``sin 2phi < 0`` selects the *maximum* of ``EI^{xi xi}``
  only when ``EI^{xy} > 0``; the second derivative gives the general condition
  ``EI^{xy} sin 2phi < 0`` (equivalently ``(EI^{xx} - EI^{yy}) cos 2phi > 0``),
  which the numeric section rigidities (:func:`analysis.sections.principal_rigidities`) use.
  The ledger compares the root each condition picks on a section with ``EI^{xy} < 0``
  (:data:`EI_xy_negative`), where they differ: A.15 as printed is corrected.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR8

from . import symbols as S
from .ledger import LedgerEntry

SECTION = "App. A"

# ----------------------------------------------------------------------------
# appendix-local symbols
# ----------------------------------------------------------------------------
#: Coordinates of a material point in the reference system OXY (Fig. A-1).
X, Y = sp.symbols("X Y", real=True)
#: Coordinates of the E-weighted centroid C in OXY (A.1, A.2).
X_C, Y_C = sp.symbols("X_C Y_C", real=True)
#: Centroidal coordinates x = X - X_C, y = Y - Y_C.  Dummies: the letters x, y are
#: the inertial position of the centreline in derivation.symbols, a different thing.
x_c = sp.Dummy("x", real=True)
y_c = sp.Dummy("y", real=True)
#: Coordinates along the rotated axes C-xi, C-eta.
xi, eta = sp.symbols("xi eta", real=True)
#: Angle from C-x to C-xi (A.3).  Not the Euler angle phi of the riser.
varphi = sp.Symbol("varphi", real=True)

#: Rigidities about the centroidal x, y axes (A.6-A.8).
EI_xx = sp.Symbol("EI^xx", positive=True)
EI_yy = sp.Symbol("EI^yy", positive=True)
EI_xy = sp.Symbol("EI^xy", real=True)
#: EI^xy of a section whose product of rigidity is negative: the case where the
#: side condition of (A.15) as printed and as derived pick different roots.
EI_xy_negative = sp.Symbol("EI^xy", negative=True)
#: Rigidities about the rotated axes: EI^{xi xi}, EI^{eta eta} are the shared
#: symbols S.EI_xi, S.EI_eta (their principal values are what II.11 uses);
#: the product of inertia about xi, eta is local.
EI_xixi = S.EI_xi
EI_etaeta = S.EI_eta
EI_xieta = sp.Symbol(r"EI^{\xi\eta}", real=True)

#: The E-weighted area of the surface S' resisting extension (A.19).
INT_E_SPRIME = sp.Symbol(r"\int_{S'} E\, dS", positive=True)


def _monomial_tex(names: tuple[str, str], powers: tuple[int, int]) -> str:
    parts = []
    for name, k in zip(names, powers):
        if k == 1:
            parts.append(name)
        elif k > 1:
            parts.append(f"{name}^{{{k}}}")
    return " ".join(parts)


@functools.lru_cache(maxsize=None)
def _moment(frame: str, a: int, b: int) -> sp.Symbol:
    """The moment symbol ``int_S E u^a v^b dS``.

    ``frame`` names the coordinates (u, v): ``"O"`` for X, Y (about the origin),
    ``"C"`` for the centroidal x, y, ``"R"`` for the rotated xi, eta.  The zeroth
    moment is one symbol in all frames (it does not depend on the axes); moments
    of even powers are positive (E > 0).
    """
    names = {"O": ("X", "Y"), "C": ("x", "y"), "R": (r"\xi", r"\eta")}[frame]
    mono = _monomial_tex(names, (a, b))
    body = rf"E\, {mono}" if mono else "E"
    name = rf"\int_{{S}} {body}\, dS"
    if a % 2 == 0 and b % 2 == 0:
        return sp.Symbol(name, positive=True)
    return sp.Symbol(name, real=True)


def _weighted_integral(integrand: sp.Expr, coords: tuple, frame: str) -> sp.Expr:
    """Apply the linear functional ``g -> int_S E g dS`` to a polynomial ``g`` in ``coords``."""
    poly = sp.Poly(sp.expand(integrand), *coords)
    return sp.Add(*[coeff * _moment(frame, *powers) for powers, coeff in poly.terms()])


@functools.lru_cache(maxsize=1)
def centroid() -> tuple[sp.Expr, sp.Expr]:
    """The E-weighted centroid (X_C, Y_C) in moments about O (A.1, A.2).

    Returns
    -------
    tuple of sympy.Expr
        ``X_C = int E X dS / int E dS`` and ``Y_C = int E Y dS / int E dS``, obtained
        as the point about which the E-weighted first moments vanish.
    """
    xc = sp.solve(_weighted_integral(X - X_C, (X, Y), "O"), X_C, simplify=False)[0]
    yc = sp.solve(_weighted_integral(Y - Y_C, (X, Y), "O"), Y_C, simplify=False)[0]
    return xc, yc


@functools.lru_cache(maxsize=1)
def _centroidal_first_moments() -> tuple[sp.Expr, sp.Expr]:
    """``int E x dS`` and ``int E y dS`` about C, computed from the O-moments with A.1, A.2."""
    xc, yc = centroid()
    at_centroid = {X_C: xc, Y_C: yc}
    fx = _weighted_integral(X - X_C, (X, Y), "O").subs(at_centroid)
    fy = _weighted_integral(Y - Y_C, (X, Y), "O").subs(at_centroid)
    return sp.cancel(fx), sp.cancel(fy)


def section_integral(integrand: sp.Expr) -> sp.Expr:
    """``int_S E(P) g dS`` for a polynomial ``g`` of degree <= 2 in the centroidal x, y.

    Degree-0 and degree-2 monomials map to the moment symbols about C; degree-1
    monomials are computed from the moments about O (they vanish: A.5).

    Parameters
    ----------
    integrand : sympy.Expr
        Polynomial in :data:`x_c`, :data:`y_c` (coefficients may contain the angle).

    Returns
    -------
    sympy.Expr
    """
    poly = sp.Poly(sp.expand(integrand), x_c, y_c)
    first = _centroidal_first_moments()
    total = sp.S.Zero
    for (a, b), coeff in poly.terms():
        if a + b > 2:
            raise ValueError(f"section_integral: degree {a + b} > 2 is outside the model of App. A")
        if a + b == 1:
            total += coeff * (first[0] if a == 1 else first[1])
        else:
            total += coeff * _moment("C", a, b)
    return total


# ----------------------------------------------------------------------------
# the derivation
# ----------------------------------------------------------------------------
def _eq(lhs, rhs):
    return sp.Eq(lhs, rhs, evaluate=False)


def _double_angle(expr: sp.Expr) -> sp.Expr:
    """Rewrite powers/products of sin, cos of the angle in double-angle form, collected."""
    return sp.collect(sp.expand(TR8(sp.expand(expr))), [sp.cos(2 * varphi), sp.sin(2 * varphi)])


@functools.lru_cache(maxsize=1)
def _derivation() -> dict:
    out: dict = {}
    # --- A.3, A.4: the xi axis at angle varphi from x; eta completes a right-handed pair.
    e_xi = sp.Matrix([sp.cos(varphi), sp.sin(varphi)])
    e_eta = sp.Matrix([-sp.sin(varphi), sp.cos(varphi)])
    position = xi * e_xi + eta * e_eta          # the same point, in components along x, y
    out["x_of_xieta"], out["y_of_xieta"] = position[0], position[1]
    # --- A.3a, A.4a: invert the linear map A.3, A.4.
    inv = sp.solve([sp.Eq(x_c, position[0]), sp.Eq(y_c, position[1])], [xi, eta], dict=True)[0]
    out["xi_of_xy"] = sp.trigsimp(inv[xi])
    out["eta_of_xy"] = sp.trigsimp(inv[eta])
    # --- A.5: first moments about C of the rotated coordinates.
    out["first_xi"] = sp.cancel(section_integral(out["xi_of_xy"]))
    out["first_eta"] = sp.cancel(section_integral(out["eta_of_xy"]))
    # --- A.6-A.8 name the centroidal second moments.
    definitions = {
        EI_xx: section_integral(y_c**2),
        EI_yy: section_integral(x_c**2),
        EI_xy: section_integral(x_c * y_c),
    }
    out["definitions"] = definitions
    to_rigidities = {v: k for k, v in definitions.items()}
    # --- A.12-A.14: substitute the rotation into the integrands of A.9-A.11.
    def rotated(integrand):
        return _double_angle(section_integral(integrand).subs(to_rigidities))

    out["EI_xixi"] = rotated(out["eta_of_xy"] ** 2)           # A.9 -> A.12
    out["EI_etaeta"] = rotated(out["xi_of_xy"] ** 2)          # A.10 -> A.13
    out["EI_xieta"] = rotated(out["xi_of_xy"] * out["eta_of_xy"])  # A.11 -> A.14
    # --- A.15: stationarity of EI^{xi xi}(varphi).
    d1 = sp.diff(out["EI_xixi"], varphi)
    d2 = sp.diff(out["EI_xixi"], varphi, 2)
    out["dEI_dphi"], out["d2EI_dphi2"] = d1, d2
    tan2 = sp.Symbol("tan2varphi")
    # d1 = 0 divided by cos 2phi, with sin 2phi = tan 2phi * cos 2phi
    d1_tan = sp.cancel(d1.subs(sp.sin(2 * varphi), tan2 * sp.cos(2 * varphi)) / sp.cos(2 * varphi))
    out["tan2phi"] = sp.solve(d1_tan, tan2, simplify=False)[0]
    # Of the two roots 2phi (differing by pi), keep the one where d2 < 0 (a maximum).
    diff_xy = EI_xx - EI_yy
    radius = sp.sqrt(diff_xy**2 + 4 * EI_xy**2)
    chosen = None
    for sign in (1, -1):
        at_root = {sp.cos(2 * varphi): sign * diff_xy / radius, sp.sin(2 * varphi): -sign * 2 * EI_xy / radius}
        # check that this (cos, sin) pair is a root of d1 and has the stated tangent
        assert sp.simplify(d1.subs(at_root)) == 0
        curvature = sp.simplify(d2.subs(at_root) / radius)
        if curvature.is_number and curvature < 0:
            chosen = at_root
    out["principal_trig"] = chosen
    # The sign of d2 at a stationary point, with cos 2phi eliminated (EI^xy != 0):
    # d2 = sin 2phi ((EIxx - EIyy)^2 + 4 EIxy^2) / EIxy, so a maximum needs EIxy sin 2phi < 0.
    cos_at_stationary = sp.solve(d1, sp.cos(2 * varphi))[0]
    out["d2_at_stationary"] = sp.factor(d2.subs(sp.cos(2 * varphi), cos_at_stationary))
    # --- A.16-A.18 at the principal angle.
    out["EI_xieta_principal"] = sp.cancel(out["EI_xieta"].subs(chosen))
    out["EI_max"] = _in_radius(out["EI_xixi"].subs(chosen), radius)
    out["EI_min"] = _in_radius(out["EI_etaeta"].subs(chosen), radius)
    return out


def _in_radius(expr: sp.Expr, radius: sp.Expr) -> sp.Expr:
    """Simplify ``expr`` using radius**2 = (EIxx - EIyy)**2 + 4 EIxy**2 (so R^2/R -> R)."""
    R = sp.Dummy("R", positive=True)
    with_R = sp.expand(sp.together(expr.subs(radius, R)))
    with_R = sp.cancel(with_R.subs(EI_xy**2, (R**2 - (EI_xx - EI_yy) ** 2) / 4))
    return sp.expand(with_R).subs(R, radius)


def rotation_formulas() -> dict[str, sp.Expr]:
    """The derived rigidities about axes rotated by :data:`varphi` (A.12-A.14).

    Returns
    -------
    dict
        ``"EI_xixi"``, ``"EI_etaeta"``, ``"EI_xieta"``: expressions in
        :data:`EI_xx`, :data:`EI_yy`, :data:`EI_xy` and :data:`varphi`.  Substitute
        other axes (App. B uses n, b and varphi = f - pi/2, B.24-B.26).
    """
    d = _derivation()
    return {k: d[k] for k in ("EI_xixi", "EI_etaeta", "EI_xieta")}


def second_derivative() -> sp.Expr:
    """``d^2 EI^{xi xi} / dphi^2`` from the derived A.12: the side condition of (A.15).

    Returns
    -------
    sympy.Expr
        ``-2 (EI^xx - EI^yy) cos 2phi + 4 EI^xy sin 2phi``; negative at the maximum.
    """
    return _derivation()["d2EI_dphi2"]


# ----------------------------------------------------------------------------
# numeric helpers
# ----------------------------------------------------------------------------
def rotate_rigidities(EIxx, EIyy, EIxy, angle):
    """Bending rigidities about axes rotated by ``angle`` from the centroidal x, y axes.

    Implements (A.12), (A.13) and (A.14) as derived here (A.14 with ``EI^{xi eta}``
    on the left; the seed's print has ``EI^{xi xi}``, an OCR slip).

    Parameters
    ----------
    EIxx, EIyy, EIxy : array_like
        Rigidities about the centroidal x and y axes and their product,
        ``int E y^2 dS``, ``int E x^2 dS``, ``int E x y dS`` (A.6-A.8) [N m^2].
    angle : array_like
        Angle phi from C-x to C-xi, positive from x towards y [rad] (A.3).

    Returns
    -------
    EI_xixi, EI_etaeta, EI_xieta : numpy.ndarray
        ``int E eta^2 dS``, ``int E xi^2 dS``, ``int E xi eta dS`` (A.9-A.11),
        broadcast over the inputs.
    """
    EIxx, EIyy, EIxy, angle = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (EIxx, EIyy, EIxy, angle)))
    mean = 0.5 * (EIxx + EIyy)
    half_diff = 0.5 * (EIxx - EIyy)
    c2, s2 = np.cos(2.0 * angle), np.sin(2.0 * angle)
    EI_xixi_ = mean + half_diff * c2 - EIxy * s2      # (A.12)
    EI_etaeta_ = mean - half_diff * c2 + EIxy * s2    # (A.13)
    EI_xieta_ = half_diff * s2 + EIxy * c2            # (A.14), corrected left-hand side
    return EI_xixi_, EI_etaeta_, EI_xieta_


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    d = _derivation()
    xc, yc = centroid()
    M00 = _moment("O", 0, 0)
    E: list[LedgerEntry] = []

    def add(eq, title, status, printed, derived, note=""):
        E.append(LedgerEntry(eq=eq, section=SECTION, title=title, status=status,
                             printed=printed, derived=derived, note=note))

    add("A.1", "E-weighted centroid, X coordinate", "definition",
        _eq(X_C, _moment("O", 1, 0) / M00), _eq(X_C, xc),
        "Definition of C with weighting E(P) (Crandall et al.); derived as the X about which "
        "int E (X - X_C) dS vanishes.")
    add("A.2", "E-weighted centroid, Y coordinate", "definition",
        _eq(Y_C, _moment("O", 0, 1) / M00), _eq(Y_C, yc),
        "As A.1 for Y.")
    add("A.3", "rotation of axes: x in terms of xi, eta", "verified",
        _eq(x_c, xi * sp.cos(varphi) - eta * sp.sin(varphi)), _eq(x_c, d["x_of_xieta"]),
        "x component of xi*e_xi + eta*e_eta with e_xi = (cos phi, sin phi), e_eta = (-sin phi, cos phi).")
    add("A.3a", "inverse rotation: xi in terms of x, y", "verified",
        _eq(xi, x_c * sp.cos(varphi) + y_c * sp.sin(varphi)), _eq(xi, d["xi_of_xy"]),
        "Solving A.3, A.4 for xi.")
    add("A.4", "rotation of axes: y in terms of xi, eta", "verified",
        _eq(y_c, xi * sp.sin(varphi) + eta * sp.cos(varphi)), _eq(y_c, d["y_of_xieta"]),
        "y component of xi*e_xi + eta*e_eta.")
    add("A.4a", "inverse rotation: eta in terms of x, y", "verified",
        _eq(eta, -x_c * sp.sin(varphi) + y_c * sp.cos(varphi)), _eq(eta, d["eta_of_xy"]),
        "Solving A.3, A.4 for eta.")
    first_xi, first_eta = _moment("R", 1, 0), _moment("R", 0, 1)
    add("A.5", "first moments about the centroid vanish", "corrected",
        _eq(first_xi, first_eta),
        _eq(sp.Matrix([first_xi, first_eta]), sp.Matrix([d["first_xi"], d["first_eta"]])),
        "Printed 'int E xi dS = int E eta dS' (one equation); substituting A.3a, A.4a and "
        "x = X - X_C, y = Y - Y_C with A.1, A.2 gives both integrals = 0, which is what II.11 "
        "and the text after A.16 use. OCR/print lost the '= 0'.")
    add("A.6", "bending rigidity about x", "definition",
        _eq(EI_xx, _moment("C", 0, 2)), _eq(EI_xx, section_integral(y_c**2)),
        "EI^xx = int E y^2 dS about the centroid.")
    add("A.7", "bending rigidity about y", "definition",
        _eq(EI_yy, _moment("C", 2, 0)), _eq(EI_yy, section_integral(x_c**2)),
        "EI^yy = int E x^2 dS about the centroid.")
    add("A.8", "product of bending rigidity about x, y", "definition",
        _eq(EI_xy, _moment("C", 1, 1)), _eq(EI_xy, section_integral(x_c * y_c)),
        "EI^xy = int E x y dS about the centroid.")
    add("A.9", "bending rigidity about xi", "definition",
        _eq(EI_xixi, _moment("R", 0, 2)), _eq(EI_xixi, _moment("R", 0, 2)),
        "EI^{xi xi} = int E eta^2 dS; evaluated in A.12 by substituting A.4a.")
    add("A.10", "bending rigidity about eta", "definition",
        _eq(EI_etaeta, _moment("R", 2, 0)), _eq(EI_etaeta, _moment("R", 2, 0)),
        "EI^{eta eta} = int E xi^2 dS; evaluated in A.13 by substituting A.3a.")
    add("A.11", "product of bending rigidity about xi, eta", "definition",
        _eq(EI_xieta, _moment("R", 1, 1)), _eq(EI_xieta, _moment("R", 1, 1)),
        "EI^{xi eta} = int E xi eta dS; evaluated in A.14.")
    mean, half = (EI_xx + EI_yy) / 2, (EI_xx - EI_yy) / 2
    c2, s2 = sp.cos(2 * varphi), sp.sin(2 * varphi)
    add("A.12", "EI^{xi xi} in terms of EI^xx, EI^yy, EI^xy", "verified",
        _eq(EI_xixi, mean + half * c2 - EI_xy * s2), _eq(EI_xixi, d["EI_xixi"]),
        "int E eta^2 dS with eta = -x sin phi + y cos phi (A.4a), expanded and integrated "
        "term by term (Timoshenko and Young).")
    add("A.13", "EI^{eta eta} in terms of EI^xx, EI^yy, EI^xy", "verified",
        _eq(EI_etaeta, mean - half * c2 + EI_xy * s2), _eq(EI_etaeta, d["EI_etaeta"]),
        "int E xi^2 dS with xi = x cos phi + y sin phi (A.3a). The print's subscript EI_xy is "
        "the same EI^xy.")
    add("A.14", "EI^{xi eta} in terms of EI^xx, EI^yy, EI^xy", "corrected",
        _eq(EI_xixi, half * s2 + EI_xy * c2), _eq(EI_xieta, d["EI_xieta"]),
        "OCR slip: the left-hand side is printed EI^{xi xi}; int E xi eta dS (A.11) gives "
        "EI^{xi eta}. The right-hand side, signs included, is confirmed.")
    # A.15 with its side condition, as the pair (tan 2phi, sin 2phi of the root picked).
    # With tan 2phi given, the print's 'sin 2phi < 0' picks sin 2phi = -2|EI^xy|/R; the
    # maximum (second derivative < 0) is sin 2phi = -2 EI^xy/R.  They coincide for
    # EI^xy > 0, so the pair is compared on a section with EI^xy < 0, where they differ.
    on_negative = {EI_xy: EI_xy_negative}
    radius_n = sp.sqrt((EI_xx - EI_yy) ** 2 + 4 * EI_xy_negative**2)
    # evaluate=False keeps |EI^xy| in the display; the comparison (doit) evaluates it.
    picked_by_print = -2 * sp.Abs(EI_xy_negative, evaluate=False) / radius_n
    add("A.15", "principal angle: dEI^{xi xi}/dphi = 0 and its side condition", "corrected",
        (_eq(sp.tan(2 * varphi), 2 * EI_xy_negative / (EI_yy - EI_xx)),
         _eq(sp.sin(2 * varphi), picked_by_print)),
        (_eq(sp.tan(2 * varphi), d["tan2phi"].subs(on_negative)),
         _eq(sp.sin(2 * varphi), d["principal_trig"][sp.sin(2 * varphi)].subs(on_negative))),
        "The equation tan 2phi = 2EI^xy/(EI^yy - EI^xx) is confirmed from dEI^{xi xi}/dphi = 0; "
        "its side condition is not. The print's 'sin 2phi < 0' for a maximum picks the root "
        "sin 2phi = -2|EI^xy|/R, right only when EI^xy > 0. At a stationary point the second "
        "derivative is d2EI^{xi xi}/dphi2 = sin 2phi ((EI^xx - EI^yy)^2 + 4 (EI^xy)^2) / EI^xy, so "
        "the maximum needs EI^xy sin 2phi < 0 (equivalently (EI^xx - EI^yy) cos 2phi > 0), the "
        "root sin 2phi = -2EI^xy/R; with EI^xy < 0 the printed condition picks the minimum. "
        "Printed and derived are shown for a section with EI^xy < 0, where they differ. The "
        "section rigidities of the scene analysis (analysis.sections.principal_rigidities) use "
        "the derived condition.")
    add("A.16", "principal axes: no product of rigidity", "verified",
        _eq(EI_xieta, 0), _eq(EI_xieta, d["EI_xieta_principal"]),
        "A.14 (corrected) at the angle of A.15 vanishes.")
    root = sp.sqrt(((EI_xx - EI_yy) / 2) ** 2 + EI_xy**2)
    add("A.17", "maximum principal bending rigidity", "verified",
        _eq(EI_xixi, mean + root), _eq(EI_xixi, d["EI_max"]),
        "A.12 at the maximum branch of A.15 (cos 2phi = (EI^xx - EI^yy)/R, sin 2phi = -2EI^xy/R).")
    add("A.18", "minimum principal bending rigidity", "verified",
        _eq(EI_etaeta, mean - root), _eq(EI_etaeta, d["EI_min"]),
        "A.13 at the same angle; EI^{eta eta} = EI^xx + EI^yy - EI^{xi xi} is then minimum.")
    add("A.19", "extensional rigidity", "definition",
        _eq(S.EA, INT_E_SPRIME), _eq(S.EA, INT_E_SPRIME),
        "EA = int_{S'} E dS over the material resisting extension S' (may differ from S).")
    return tuple(E)


def ledger_entries() -> list[LedgerEntry]:
    """Ledger entries A.1-A.19 (with A.3a, A.4a), one per numbered equation of App. A."""
    return list(_entries())
