"""Appendix C: the constitutive relation between effective tension T and strain e (C.1-C.21).

A straight element of a uniform cylindrical tube (radii r_i < r_o), pressurised
inside (p_i) and outside (p_o) and under a uniform axial stress sigma_z, is solved
with the Lame method:

1. radial equilibrium of a wall element (C.6), from the forces on an element
   ``dr x r dtheta`` in the limit of small size;
2. isotropic Hooke's law inverted for sigma_r, sigma_theta at given sigma_z
   (C.7, C.8), with the small-strain kinematics of an axisymmetric displacement
   u(r) (C.9);
3. the Euler ODE (C.10) for u, solved with ``dsolve``; the boundary conditions
   (C.11) give the constants (C.12, C.13);
4. sigma_r + sigma_theta is uniform (C.14), hence the axial strain is uniform and
   equal to the centreline strain e (C.15, C.16); with sigma_z = P/A (C.17) this
   is the wall-tension law (C.18), and the effective tension (C.19 from II.91.2)
   gives C.20 and, for nu = 1/2, C.21.

The cable case (C.1-C.4, Goodman & Breslin) is the same law with A_i = 0.
:func:`strain_from_tension` is the law used by the first-order systems.

Findings: C.5 prints ``e = s*/s - 1`` for ``e = ds*/ds - 1`` (differentials lost;
II.23 is ``e = s*_s - 1``).  C.19-C.21 drop the ``rho_i c^2 A_i`` of II.91.2
(approximations, ``rho_i c^2 << p_i``); C.4 and C.21 take nu = 1/2.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry

SECTION = "App. C"

#: The tension-strain laws :func:`strain_from_tension` knows (as in derivation.features).
TENSION_STRAIN_LAWS = ("C.21", "C.20")

# ----------------------------------------------------------------------------
# appendix-local symbols
# ----------------------------------------------------------------------------
r = sp.Symbol("r", positive=True)
r_i, r_o = sp.symbols("r_i r_o", positive=True)
#: Young's modulus of the (homogeneous, isotropic) tube material.
E_mod = sp.Symbol("E", positive=True)
nu = S.nu
sigma_z = sp.Symbol("sigma_z", real=True)
eps_r, eps_theta, eps_z = sp.symbols("epsilon_r epsilon_theta epsilon_z", real=True)
sig_r, sig_theta = sp.symbols("sigma_r sigma_theta", real=True)
#: Radial and hoop stress and radial displacement as functions of r.
sigma_r_f = sp.Function(r"\sigma_{r}", real=True)
sigma_theta_f = sp.Function(r"\sigma_{\theta}", real=True)
#: The radial stress at the inner and outer face (C.11).
sigma_r_inner = sp.Symbol(r"\sigma_{r}(r_{i})", real=True)
sigma_r_outer = sp.Symbol(r"\sigma_{r}(r_{o})", real=True)
u_f = sp.Function("u", real=True)
#: Lame constants of u = A r + B / r (C.10-C.13).
A_lame, B_lame = sp.symbols("A B", real=True)
#: Total internal and external pressures at the element (C.11).
p_i, p_o = sp.symbols("p_i p_o", real=True)
#: Wall area pi (r_o^2 - r_i^2) (the seed's A in C.17).
A_wall = sp.Symbol("A_wall", positive=True)
#: Stretched and unstretched arc length of the element (C.5 as printed).
s_star_sym = sp.Symbol("s^*", positive=True)
#: Shorthands for the fields: effective tension, strain, elevation.
T_f, e_f, y_f = S.T, S.e, S.y


def _eq(lhs, rhs):
    return sp.Eq(lhs, rhs, evaluate=False)


def pressures(y) -> dict[sp.Symbol, sp.Expr]:
    """External and total internal pressure at elevation ``y`` (II.6, II.7, C.11).

    Parameters
    ----------
    y : sympy.Expr
        Elevation of the element above the origin.

    Returns
    -------
    dict
        ``{p_o: rho_w g (h_w - y), p_i: p + rho_i g (h_i - y)}``: the water head (II.6)
        and the internal overpressure plus the internal gravity head (II.7).
    """
    y = sp.sympify(y)
    return {p_o: S.rho_w * S.g * (S.h_w - y), p_i: S.p + S.rho_i * S.g * (S.h_i - y)}


def _split_linear(expr: sp.Expr, var: sp.Symbol) -> sp.Expr:
    """Write an expression linear in ``var`` as ``var * a + b`` with ``a``, ``b`` factored."""
    expr = sp.expand(sp.cancel(expr))
    coeff = sp.factor(sp.cancel(expr.diff(var)))
    rest = sp.factor(sp.cancel(expr.subs(var, 0)))
    return coeff * var + rest


def _hooke_strains(s_r, s_theta, s_z):
    """Isotropic Hooke's law: strains (r, theta, z) from the principal stresses."""
    return (
        (s_r - nu * (s_theta + s_z)) / E_mod,
        (s_theta - nu * (s_r + s_z)) / E_mod,
        (s_z - nu * (s_r + s_theta)) / E_mod,
    )


@functools.lru_cache(maxsize=1)
def _derivation() -> dict:
    out: dict = {}
    # --- C.6: forces on the element r..r+dr, -dtheta/2..dtheta/2 (no shear, no body force).
    dr, dth = sp.symbols("dr dtheta", positive=True)
    radial_force = (sigma_r_f(r + dr) * (r + dr) * dth - sigma_r_f(r) * r * dth
                    - 2 * sigma_theta_f(r) * dr * sp.sin(dth / 2))  # hoop faces inclined by dtheta/2
    per_volume = sp.expand(radial_force.series(dr, 0, 2).removeO().doit().series(dth, 0, 2).removeO()
                           / (dr * dth * r))
    out["equilibrium"] = sp.expand(per_volume.subs(dr, 0))  # leading order as the element shrinks
    # --- C.7, C.8: invert Hooke's law at given sigma_z.
    e_r, e_th, e_z = _hooke_strains(sig_r, sig_theta, sigma_z)
    inv = sp.solve([sp.Eq(eps_r, e_r), sp.Eq(eps_theta, e_th)], [sig_r, sig_theta], dict=True)[0]
    out["sigma_r_of_eps"] = sp.factor(inv[sig_r])
    out["sigma_theta_of_eps"] = sp.factor(inv[sig_theta])
    # --- C.9: small-strain kinematics of the radial displacement u(r).
    u = u_f(r)
    out["eps_r_of_u"] = sp.diff(r + u, r) - 1                    # stretch of a radial fibre dr
    out["eps_theta_of_u"] = sp.cancel((2 * sp.pi * (r + u) - 2 * sp.pi * r) / (2 * sp.pi * r))  # hoop
    kin = {eps_r: out["eps_r_of_u"], eps_theta: out["eps_theta_of_u"]}
    sr_u = out["sigma_r_of_eps"].subs(kin)
    st_u = out["sigma_theta_of_eps"].subs(kin)
    # --- C.10: C.7-C.9 in C.6 with sigma_z uniform over the wall (assumption 2).
    in_u = out["equilibrium"].subs({sigma_r_f(r): sr_u, sigma_theta_f(r): st_u}).doit()
    out["ode"] = sp.expand(sp.cancel(in_u * r**2 * (1 - nu**2) / E_mod))
    general = sp.dsolve(out["ode"], u).rhs
    consts = sorted(general.free_symbols - {r}, key=lambda c_: c_.name)
    rename = {c_: (A_lame if general.coeff(c_) == r else B_lame) for c_ in consts}
    out["u_general"] = general.subs(rename)
    # --- C.11-C.13: boundary conditions give A, B.
    on_u = {u: out["u_general"]}
    sr_AB = sp.cancel(sr_u.subs(on_u).doit())
    st_AB = sp.cancel(st_u.subs(on_u).doit())
    out["sigma_r_AB"], out["sigma_theta_AB"] = sr_AB, st_AB
    consts_sol = sp.solve([sp.Eq(sr_AB.subs(r, r_i), -p_i), sp.Eq(sr_AB.subs(r, r_o), -p_o)],
                          [A_lame, B_lame], dict=True, simplify=False)[0]
    out["A"] = _split_linear(consts_sol[A_lame], sigma_z)
    out["B"] = sp.factor(consts_sol[B_lame])
    out["u"] = out["u_general"].subs(consts_sol)
    out["sigma_r"] = sp.factor(sp.cancel(sr_AB.subs(consts_sol)))
    out["sigma_theta"] = sp.factor(sp.cancel(st_AB.subs(consts_sol)))
    # --- C.14: the sum is uniform over the wall.
    out["stress_sum"] = sp.factor(sp.cancel(out["sigma_r"] + out["sigma_theta"]))
    # --- C.15, C.16: the axial strain.
    out["eps_z_hooke"] = e_z
    out["eps_z"] = sp.expand(e_z.subs(sig_r + sig_theta, out["stress_sum"]).subs(
        {sig_r: out["sigma_r"], sig_theta: out["sigma_theta"]}))
    out["eps_z"] = _split_linear(out["eps_z"], sigma_z)
    # --- C.17: uniform axial stress over the wall area.
    out["A_wall"] = sp.integrate(2 * sp.pi * r, (r, r_i, r_o))
    out["sigma_z_of_P"] = sp.solve(sp.Eq(S.P_wall, sigma_z * A_wall), sigma_z)[0]
    # --- C.18: e = eps_z (uniform), in EA, A_i, A_o.
    P_sol = sp.solve(sp.Eq(e_f, out["eps_z"].subs(sigma_z, out["sigma_z_of_P"])), S.P_wall)[0]
    areas = {E_mod: S.EA / A_wall}  # EA = E A (A.19 for one material)
    P_sol = P_sol.subs(areas).subs(A_wall, out["A_wall"])
    P_sol = P_sol.subs({r_i: sp.sqrt(S.A_i / sp.pi), r_o: sp.sqrt(S.A_o / sp.pi)})
    out["P"] = sp.expand(sp.cancel(P_sol))
    out["P"] = S.EA * e_f + sp.factor(sp.expand(out["P"] - S.EA * e_f))
    # --- C.19: effective tension, II.91.2 with p_i = p'_i + p (C.11).
    out["T_exact"] = S.P_wall + p_o * S.A_o - (p_i + S.rho_i * S.c**2) * S.A_i
    out["T"] = out["T_exact"].subs(S.c, 0)  # rho_i c^2 << p_i
    # --- C.20: C.18 in C.19.
    T_of_e = sp.expand(out["T"].subs(S.P_wall, out["P"]))
    rest = sp.factor(sp.expand(T_of_e - S.EA * e_f))
    out["T_of_e"] = S.EA * e_f + rest
    # the same with the flow term kept (C.18 in II.91.2), written in the same grouping
    flow = sp.expand(out["T_exact"].subs(S.P_wall, out["P"]) - T_of_e)
    out["T_of_e_exact"] = S.EA * e_f + rest + flow
    # --- C.1-C.4: the cable, A_i = 0.
    out["P_cable"] = out["P"].subs(S.A_i, 0)
    out["T_cable_of_P"] = out["T_exact"].subs(S.A_i, 0)
    out["T_cable"] = out["T_of_e"].subs(S.A_i, 0)
    return out


def lame_solution() -> dict[str, sp.Expr]:
    """The derived Lame solution (C.10-C.16), in the module's symbols.

    Returns
    -------
    dict
        ``u``, ``sigma_r``, ``sigma_theta`` (functions of :data:`r`), ``A``, ``B``
        (C.12, C.13), ``stress_sum`` (C.14), ``eps_z`` (C.16) and ``equilibrium``
        (the left-hand side of C.6 in the functions sigma_r(r), sigma_theta(r)).
    """
    d = _derivation()
    return {k: d[k] for k in ("u", "sigma_r", "sigma_theta", "A", "B", "stress_sum", "eps_z", "equilibrium")}


@functools.lru_cache(maxsize=1)
def _strain_laws() -> dict[str, sp.Expr]:
    d = _derivation()
    T_of_e = d["T_of_e"]
    assert sp.diff(T_of_e, e_f) == S.EA  # linear in e
    offset = T_of_e - S.EA * e_f
    c20 = (T_f - offset) / S.EA
    return {"C.20": c20, "C.21": c20.subs(nu, sp.Rational(1, 2))}


def strain_from_tension(T, y, law: str) -> sp.Expr:
    """Centreline strain e from the effective tension T.

    Parameters
    ----------
    T : sympy.Expr
        Effective tension (II.91).
    y : sympy.Expr
        Elevation of the element above the origin (enters the pressures).
    law : str
        ``"C.21"``: ``e = T/EA`` (nu = 1/2, the seed's choice, II.13);
        ``"C.20"``: ``e = (T - (1 - 2 nu)(p_o A_o - p_i A_i))/EA`` with
        ``p_o = rho_w g (h_w - y)`` (II.6) and ``p_i = p + rho_i g (h_i - y)`` (C.11).

    Returns
    -------
    sympy.Expr

    Raises
    ------
    ValueError
        If ``law`` is not one of :data:`TENSION_STRAIN_LAWS`.
    """
    if law not in TENSION_STRAIN_LAWS:
        raise ValueError(f"unknown tension-strain law {law!r}; known laws: {', '.join(TENSION_STRAIN_LAWS)}")
    expr = _strain_laws()[law]
    subs = pressures(y)
    subs[T_f] = sp.sympify(T)
    return expr.subs(subs, simultaneous=True)


def lame_stresses(r, r_i, r_o, p_i, p_o, sigma_z, E, nu):
    """Radial and hoop stress and radial displacement in a pressurised tube.

    ``u = A r + B/r`` with ``A`` (C.12) and ``B`` (C.13); the stresses from (C.7),
    (C.8) with the strains (C.9).  They satisfy (C.6) and the boundary conditions
    (C.11) ``sigma_r(r_i) = -p_i``, ``sigma_r(r_o) = -p_o``.

    Parameters
    ----------
    r : array_like
        Radius, ``r_i <= r <= r_o`` [m].
    r_i, r_o : array_like
        Inner and outer radius, ``0 <= r_i < r_o`` [m].
    p_i, p_o : array_like
        Total internal and external pressure [Pa].
    sigma_z : array_like
        Uniform axial stress P/A (C.17) [Pa].
    E : array_like
        Young's modulus [Pa].
    nu : array_like
        Poisson's ratio, ``-1 < nu < 1``.

    Returns
    -------
    sigma_r, sigma_theta, u : numpy.ndarray
        Radial stress, hoop stress [Pa] and radial displacement [m].
    """
    r, r_i, r_o, p_i, p_o, sigma_z, E, nu = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (r, r_i, r_o, p_i, p_o, sigma_z, E, nu)))
    wall = r_o**2 - r_i**2
    A_ = (1 - nu) / E * (p_i * r_i**2 - p_o * r_o**2) / wall - nu / E * sigma_z   # (C.12)
    B_ = (1 + nu) / E * r_o**2 * r_i**2 / wall * (p_i - p_o)                      # (C.13)
    u = A_ * r + B_ / r
    e_r = A_ - B_ / r**2        # du/dr (C.9)
    e_theta = A_ + B_ / r**2    # u/r (C.9)
    sigma_r = (E * (e_r + nu * e_theta) + nu * (nu + 1) * sigma_z) / (1 - nu**2)       # (C.7)
    sigma_theta = (E * (e_theta + nu * e_r) + nu * (nu + 1) * sigma_z) / (1 - nu**2)   # (C.8)
    return sigma_r, sigma_theta, u


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _entries() -> tuple[LedgerEntry, ...]:
    d = _derivation()
    EA, A_i, A_o, P = S.EA, S.A_i, S.A_o, S.P_wall
    half = sp.Rational(1, 2)
    E: list[LedgerEntry] = []

    def add(eq, title, status, printed, derived, note="", exact=None, limit=None):
        E.append(LedgerEntry(eq=eq, section=SECTION, title=title, status=status, printed=printed,
                             derived=derived, note=note, exact=exact, limit=limit))

    add("C.1", "cable: wall tension and strain (Goodman & Breslin)", "verified",
        _eq(P, EA * e_f - 2 * nu * A_o * p_o), _eq(P, d["P_cable"]),
        "C.18 with A_i = 0 (solid cable, r_i = 0; the Lame B vanishes). p_o is the water head.")
    add("C.2", "cable: effective tension", "verified",
        _eq(T_f, P + p_o * A_o), _eq(T_f, d["T_cable_of_P"]),
        "II.91.2 with A_i = 0: exact (the rho_i c^2 A_i term goes with A_i).")
    add("C.3", "cable: effective tension and strain", "verified",
        _eq(T_f, EA * e_f + (1 - 2 * nu) * p_o * A_o), _eq(T_f, d["T_cable"]),
        "C.1 in C.2; equals C.20 at A_i = 0.")
    add("C.4", "cable, nu = 1/2", "approximation",
        _eq(T_f, EA * e_f), _eq(T_f, d["T_cable"].subs(nu, half)),
        "C.3 with nu = 1/2 (no volume change), the value of the earlier cable models; "
        "neglected: (1 - 2 nu) p_o A_o.",
        exact=_eq(T_f, d["T_cable"]), limit={nu: half})
    add("C.5", "strain of the centreline", "corrected",
        _eq(e_f, s_star_sym / S.s - 1), _eq(e_f, sp.diff(S.s_star, S.s) - 1),
        "Print lost the differentials: the element ds extends to ds*, e = ds*/ds - 1 = s*_s - 1 "
        "(II.23). s*/s - 1 is the mean strain from s = 0, equal to it only for a uniform stretch.")
    add("C.6", "radial equilibrium", "verified",
        _eq(sigma_r_f(r).diff(r) + (sigma_r_f(r) - sigma_theta_f(r)) / r, 0), _eq(d["equilibrium"], 0),
        "Radial forces on a wall element dr x r dtheta (hoop faces inclined by dtheta/2), per unit "
        "volume, as the element shrinks; no shear (assumption 4), no body force (assumption 5).")
    add("C.7", "radial stress from strains at given sigma_z", "verified",
        _eq(sig_r, (E_mod * (eps_r + nu * eps_theta) + nu * (nu + 1) * sigma_z) / (1 - nu**2)),
        _eq(sig_r, d["sigma_r_of_eps"]),
        "Hooke's law eps_r = (sigma_r - nu(sigma_theta + sigma_z))/E, eps_theta = (sigma_theta - "
        "nu(sigma_r + sigma_z))/E solved for sigma_r: the printed form agrees.")
    add("C.8", "hoop stress from strains at given sigma_z", "verified",
        _eq(sig_theta, (E_mod * (eps_theta + nu * eps_r) + nu * (nu + 1) * sigma_z) / (1 - nu**2)),
        _eq(sig_theta, d["sigma_theta_of_eps"]),
        "As C.7, solved for sigma_theta: the printed form agrees.")
    u = u_f(r)
    add("C.9", "strain-displacement relations", "verified",
        (_eq(eps_r, u.diff(r)), _eq(eps_theta, u / r)),
        (_eq(eps_r, d["eps_r_of_u"]), _eq(eps_theta, d["eps_theta_of_u"])),
        "Stretch of a radial fibre, d(r + u)/dr - 1, and of the circle 2 pi r -> 2 pi (r + u).")
    add("C.10", "Euler equation for u and its general solution", "verified",
        (_eq(r**2 * u.diff(r, 2) + r * u.diff(r) - u, 0), _eq(u, A_lame * r + B_lame / r)),
        (_eq(d["ode"], 0), _eq(u, d["u_general"])),
        "C.7-C.9 in C.6 with sigma_z uniform (assumption 2), times r^2 (1 - nu^2)/E; solved by dsolve "
        "(the unnumbered u = A r + B/r).")
    add("C.11", "boundary conditions and pressures", "definition",
        (_eq(sigma_r_inner, -p_i), _eq(sigma_r_outer, -p_o),
         _eq(p_i, S.p + S.rho_i * S.g * (S.h_i - y_f)), _eq(p_o, S.rho_w * S.g * (S.h_w - y_f))),
        (_eq(sigma_r_inner, -p_i), _eq(sigma_r_outer, -p_o),
         _eq(p_i, pressures(y_f)[p_i]), _eq(p_o, pressures(y_f)[p_o])),
        "Pressure loads on the faces; p_i = p + p'_i (overpressure plus II.7), p_o from II.6.")
    add("C.12", "Lame constant A", "verified",
        _eq(A_lame, (1 - nu) / E_mod * (p_i * r_i**2 - p_o * r_o**2) / (r_o**2 - r_i**2) - nu * sigma_z / E_mod),
        _eq(A_lame, d["A"]),
        "Solving C.11 with sigma_r of u = A r + B/r.")
    add("C.13", "Lame constant B", "verified",
        _eq(B_lame, (1 + nu) / E_mod * r_o**2 * r_i**2 / (r_o**2 - r_i**2) * (p_i - p_o)),
        _eq(B_lame, d["B"]),
        "As C.12.")
    mean_p = (p_i * r_i**2 - p_o * r_o**2) / (r_o**2 - r_i**2)
    add("C.14", "sum of radial and hoop stress", "verified",
        _eq(sig_r + sig_theta, 2 * mean_p), _eq(sig_r + sig_theta, d["stress_sum"]),
        "Independent of r (and of sigma_z, E, nu).")
    add("C.15", "axial strain (Hooke)", "definition",
        _eq(eps_z, (sigma_z - nu * (sig_r + sig_theta)) / E_mod), _eq(eps_z, d["eps_z_hooke"]),
        "Isotropic Hooke's law, the constitutive assumption also inverted in C.7, C.8.")
    add("C.16", "uniform axial strain", "verified",
        _eq(eps_z, sigma_z / E_mod - 2 * nu / E_mod * mean_p), _eq(eps_z, d["eps_z"]),
        "C.14 in C.15; uniform over the wall, so eps_z = e.")
    add("C.17", "axial stress and wall area", "definition",
        (_eq(sigma_z, P / A_wall), _eq(A_wall, sp.pi * (r_o**2 - r_i**2))),
        (_eq(sigma_z, d["sigma_z_of_P"]), _eq(A_wall, d["A_wall"])),
        "sigma_z uniform (assumption 2), P = sigma_z A with A = int 2 pi r dr (the seed's A; "
        "A_wall here to keep it apart from the Lame constant A).")
    add("C.18", "wall tension and strain", "verified",
        _eq(P, EA * e_f + 2 * nu * (p_i * A_i - p_o * A_o)), _eq(P, d["P"]),
        "C.16 with eps_z = e, sigma_z = P/A, EA = E A, A_i = pi r_i^2, A_o = pi r_o^2.")
    add("C.19", "effective tension", "approximation",
        _eq(T_f, P + p_o * A_o - p_i * A_i), _eq(T_f, d["T"]),
        "II.91.2 is T = P + p_o A_o - (p'_i + p + rho_i c^2) A_i = P + p_o A_o - (p_i + rho_i c^2) A_i; "
        "the rho_i c^2 A_i term is dropped because rho_i c^2 << p_i (the OCR prints 'p_i c^2').",
        exact=_eq(T_f, d["T_exact"]), limit={S.c: 0})
    add("C.20", "effective tension and strain", "approximation",
        _eq(T_f, EA * e_f + (1 - 2 * nu) * (p_o * A_o - p_i * A_i)), _eq(T_f, d["T_of_e"]),
        "C.18 in C.19; inherits the neglected -rho_i c^2 A_i of C.19.",
        exact=_eq(T_f, d["T_of_e_exact"]), limit={S.c: 0})
    add("C.21", "T = EA e", "approximation",
        _eq(T_f, EA * e_f), _eq(T_f, d["T_of_e"].subs(nu, half)),
        "C.20 with nu = 1/2 (the seed's choice, II.13): neglects (1 - 2 nu)(p_o A_o - p_i A_i) "
        "and, from C.19, rho_i c^2 A_i.",
        exact=_eq(T_f, d["T_of_e_exact"]), limit={nu: half, S.c: 0})
    return tuple(E)


def ledger_entries() -> list[LedgerEntry]:
    """Ledger entries C.1-C.21, one per numbered equation of App. C."""
    return list(_entries())
