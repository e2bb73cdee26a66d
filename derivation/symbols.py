"""The seed's symbols, defined once.

Every other derivation module takes its symbols from here, so that a symbol means
one thing in the whole project (Patrikalakis & Chryssostomidis, MIT Sea Grant 85-17,
1985, Nomenclature).  Units are SI throughout.

Two kinds of object are defined:

* **fields**: SymPy functions of the unstretched arc length ``s`` and time ``t``
  (``FIELDS["phi"]`` is ``phi(s, t)``), used while deriving, so that ``diff`` knows
  what depends on what;
* **state symbols**: plain symbols with the same names (``STATE_SYMBOLS["phi"]``),
  used in the first-order systems (II.112) and in the generated code, where the
  s- and t-derivatives have been eliminated.

Parameters are plain symbols.  Their *code names* (the keys of the generated
modules' ``PARAMS``) are the symbol names; ``DISPLAY`` maps a code name to the
seed's typography for LaTeX/MathML output.
"""
from __future__ import annotations

import sympy as sp

s, t = sp.symbols("s t", real=True)

#: The 19 unknowns of the dynamic 3-D system in the seed's order (II.115).
STATE_NAMES_3D = (
    "T", "Q_xi", "Q_eta",
    "Omega_zeta", "Omega_xi", "Omega_eta",
    "phi", "theta", "psi",
    "x", "y", "z",
    "v_zeta", "v_xi", "v_eta",
    "omega_zeta", "omega_xi", "omega_eta",
    "s_star",
)

#: Units and meaning of each state, for docstrings and reports.
STATE_DOC = {
    "T": ("N", "effective tension (II.91)"),
    "Q_xi": ("N", "shear force along xi"),
    "Q_eta": ("N", "shear force along eta"),
    "Omega_zeta": ("rad/m", "twist rate, zeta component of Omega (II.18)"),
    "Omega_xi": ("rad/m", "curvature about xi (II.19)"),
    "Omega_eta": ("rad/m", "curvature about eta (II.20)"),
    "phi": ("rad", "Euler angle about k (II.14)"),
    "theta": ("rad", "Euler angle about xi_2 (II.14)"),
    "psi": ("rad", "Euler angle about zeta (II.14)"),
    "x": ("m", "inertial x of the centroid (II.21)"),
    "y": ("m", "inertial y (vertical, up) of the centroid (II.21)"),
    "z": ("m", "inertial z of the centroid (II.21)"),
    "v_zeta": ("m/s", "velocity along zeta (II.29)"),
    "v_xi": ("m/s", "velocity along xi (II.29)"),
    "v_eta": ("m/s", "velocity along eta (II.29)"),
    "omega_zeta": ("rad/s", "angular velocity about zeta (II.31)"),
    "omega_xi": ("rad/s", "angular velocity about xi (II.31)"),
    "omega_eta": ("rad/s", "angular velocity about eta (II.31)"),
    "s_star": ("m", "stretched arc length (II.23)"),
}

FIELDS = {name: sp.Function(name, real=True)(s, t) for name in STATE_NAMES_3D}
STATE_SYMBOLS = {name: sp.Symbol(name, real=True) for name in STATE_NAMES_3D}

# Convenient module-level names for the fields used in derivations.
T, Q_xi, Q_eta = (FIELDS[n] for n in ("T", "Q_xi", "Q_eta"))
Omega_zeta, Omega_xi, Omega_eta = (FIELDS[n] for n in ("Omega_zeta", "Omega_xi", "Omega_eta"))
phi, theta, psi = (FIELDS[n] for n in ("phi", "theta", "psi"))
x, y, z = (FIELDS[n] for n in ("x", "y", "z"))
v_zeta, v_xi, v_eta = (FIELDS[n] for n in ("v_zeta", "v_xi", "v_eta"))
omega_zeta, omega_xi, omega_eta = (FIELDS[n] for n in ("omega_zeta", "omega_xi", "omega_eta"))
s_star = FIELDS["s_star"]

#: Strain of the centreline e = s*_s - 1 (II.23), as a field.
e = sp.Function("e", real=True)(s, t)


def _p(name: str, unit: str, doc: str, positive: bool = False) -> sp.Symbol:
    sym = sp.Symbol(name, positive=True) if positive else sp.Symbol(name, real=True)
    PARAM_DOC[name] = (unit, doc)
    return sym


#: name -> (unit, meaning) for every parameter symbol defined here.
PARAM_DOC: dict[str, tuple[str, str]] = {}

# --- section properties (App. A, II.11, II.13) --------------------------------
EA = _p("EA", "N", "extensional rigidity (A.19); T = EA*e (II.13, C.21)", positive=True)
EI_xi = _p("EI_xi", "N*m^2", "bending rigidity about xi, EI^xixi (A.9, A.17)", positive=True)
EI_eta = _p("EI_eta", "N*m^2", "bending rigidity about eta, EI^etaeta (A.10, A.18)", positive=True)
GI_p = _p("GI_p", "N*m^2", "torsional rigidity GI^p (II.11)", positive=True)
# s-derivatives of the rigidities: zero on uniform segments; they enter through
# (EI*Omega)_s in II.106-II.108 when properties vary along s.
EI_xi_s = _p("EI_xi_s", "N*m", "d(EI_xi)/ds along the riser (zero on a uniform segment)")
EI_eta_s = _p("EI_eta_s", "N*m", "d(EI_eta)/ds along the riser (zero on a uniform segment)")
GI_p_s = _p("GI_p_s", "N*m", "d(GI_p)/ds along the riser (zero on a uniform segment)")

# --- weight, mass and inertia (II.8, II.9, II.93, II.97-II.99) ----------------
W = _p("W", "N/m", "effective weight per unit length W = W_R + W_i + W_b - B_b - B* (II.8)")
m = _p("m", "kg/m", "mass per unit length including contents, m = m^zeta + rho_i*A_i (II.93)", positive=True)
J_zeta = _p("J_zeta", "kg*m", "polar mass inertia per length, J^zetazeta = J_R + J_i (II.97)")
J_xi = _p("J_xi", "kg*m", "mass inertia per length about xi, J^xixi = J_R + J_i (II.98)")
J_eta = _p("J_eta", "kg*m", "mass inertia per length about eta, J^etaeta = J_R + J_i (II.99)")
Ji_zeta = _p("Ji_zeta", "kg*m", "internal fluid polar mass inertia per length J_i^zetazeta (II.85)")
Ji_xi = _p("Ji_xi", "kg*m", "internal fluid mass inertia per length about xi J_i^xixi (II.86)")
Ji_eta = _p("Ji_eta", "kg*m", "internal fluid mass inertia per length about eta J_i^etaeta (II.87)")
J_R_zeta = _p("J_R_zeta", "kg*m", "riser material polar mass inertia per length J_R^zetazeta (II.58)")
J_R_xi = _p("J_R_xi", "kg*m", "riser material mass inertia per length about xi J_R^xixi (II.59)")
J_R_eta = _p("J_R_eta", "kg*m", "riser material mass inertia per length about eta J_R^etaeta (II.60)")
m_zeta = _p("m_zeta", "kg/m", "mass per length of riser material and buoyancy modules (W_R+W_b)/g (II.9)")

# --- internal flow (II.65-II.90) ----------------------------------------------
rho_i = _p("rho_i", "kg/m^3", "internal fluid density")
A_i = _p("A_i", "m^2", "total inner cross-sectional area (constant along s)")
c = _p("c", "m/s", "mean internal flow speed c = V_i/A_i (II.65)")
p = _p("p", "Pa", "internal overpressure above the gravity head (II.67)")

# --- pressures and weights (II.5-II.9, App. C) --------------------------------
A_o = _p("A_o", "m^2", "total outer cross-sectional area of the riser tubes")
rho_w = _p("rho_w", "kg/m^3", "sea water density")
g = _p("g", "m/s^2", "acceleration of gravity", positive=True)
h_w = _p("h_w", "m", "sea water surface elevation above the origin")
h_i = _p("h_i", "m", "internal fluid free-surface elevation above the origin")
P_wall = _p("P", "N", "tension in the riser material (wall tension)")
T_prime = _p("T_prime", "N", "T' = P + p_o*A_o - p_i'*A_i (II.5)")
W_R = _p("W_R", "N/m", "riser material weight per unit length (in air)")
W_i = _p("W_i", "N/m", "internal fluid weight per unit length")
W_b = _p("W_b", "N/m", "buoyancy module material weight per unit length (in air)")
B_b = _p("B_b", "N/m", "buoyancy per unit length of the buoyancy modules")
B_star = _p("B_star", "N/m", "weight per unit length of sea water displaced by the riser tubes")
nu = _p("nu", "1", "Poisson's ratio (App. C)")

# --- general loads (II.1, II.2): kept symbolic --------------------------------
F_H_zeta = _p("F_H_zeta", "N/m", "external hydrodynamic force per length, zeta component")
F_H_xi = _p("F_H_xi", "N/m", "external hydrodynamic force per length, xi component")
F_H_eta = _p("F_H_eta", "N/m", "external hydrodynamic force per length, eta component")
M_H_zeta = _p("M_H_zeta", "N*m/m", "external moment per length, zeta component")
M_H_xi = _p("M_H_xi", "N*m/m", "external moment per length, xi component")
M_H_eta = _p("M_H_eta", "N*m/m", "external moment per length, eta component")
Delta_zeta = _p("Delta_zeta", "N/m", "structural damping force per length, zeta component")
Delta_xi = _p("Delta_xi", "N/m", "structural damping force per length, xi component")
Delta_eta = _p("Delta_eta", "N/m", "structural damping force per length, eta component")
Theta_zeta = _p("Theta_zeta", "N*m/m", "structural damping moment per length, zeta component")
Theta_xi = _p("Theta_xi", "N*m/m", "structural damping moment per length, xi component")
Theta_eta = _p("Theta_eta", "N*m/m", "structural damping moment per length, eta component")

#: Parameters that may be omitted from the mapping ``p`` of a generated module, with
#: the value they then take: the general loads and damping (II.1, II.2), the
#: s-derivatives of the rigidities (uniform segments), the internal flow speed and
#: inertia (no flow), and the drag-law regularisation speed.
PARAM_DEFAULTS: dict[str, float] = {
    **{f"{kind}_{comp}": 0.0 for kind in ("F_H", "M_H", "Delta", "Theta") for comp in ("zeta", "xi", "eta")},
    "EI_xi_s": 0.0, "EI_eta_s": 0.0, "GI_p_s": 0.0,
    "c": 0.0, "Ji_zeta": 0.0, "Ji_xi": 0.0, "Ji_eta": 0.0,
    "u_reg": 1.0e-6, "U_cx": 0.0, "U_cz": 0.0, "U_cx_y": 0.0, "U_cz_y": 0.0,
}

#: Seed typography for reports: code name -> LaTeX.
DISPLAY = {
    "T": "T", "Q_xi": r"Q^{\xi}", "Q_eta": r"Q^{\eta}",
    "Omega_zeta": r"\Omega^{\zeta}", "Omega_xi": r"\Omega^{\xi}", "Omega_eta": r"\Omega^{\eta}",
    "phi": r"\phi", "theta": r"\theta", "psi": r"\psi",
    "x": "x", "y": "y", "z": "z",
    "v_zeta": r"v^{\zeta}", "v_xi": r"v^{\xi}", "v_eta": r"v^{\eta}",
    "omega_zeta": r"\omega^{\zeta}", "omega_xi": r"\omega^{\xi}", "omega_eta": r"\omega^{\eta}",
    "s_star": r"s^{*}", "e": "e",
    "EA": "EA", "EI_xi": r"EI^{\xi\xi}", "EI_eta": r"EI^{\eta\eta}", "GI_p": r"GI^{p}",
    "EI_xi_s": r"EI^{\xi\xi}_{s}", "EI_eta_s": r"EI^{\eta\eta}_{s}", "GI_p_s": r"GI^{p}_{s}",
    "J_zeta": r"J^{\zeta\zeta}", "J_xi": r"J^{\xi\xi}", "J_eta": r"J^{\eta\eta}",
    "Ji_zeta": r"J_{i}^{\zeta\zeta}", "Ji_xi": r"J_{i}^{\xi\xi}", "Ji_eta": r"J_{i}^{\eta\eta}",
    "J_R_zeta": r"J_{R}^{\zeta\zeta}", "J_R_xi": r"J_{R}^{\xi\xi}", "J_R_eta": r"J_{R}^{\eta\eta}",
    "m_zeta": r"m^{\zeta}", "rho_i": r"\rho_{i}", "rho_w": r"\rho_{w}",
    "A_i": r"A_{i}", "A_o": r"A_{o}", "h_w": r"h_{w}", "h_i": r"h_{i}",
    "T_prime": r"T'", "W_R": r"W_{R}", "W_i": r"W_{i}", "W_b": r"W_{b}", "B_b": r"B_{b}",
    "B_star": r"B^{*}", "nu": r"\nu",
    "F_H_zeta": r"F_{H}^{\zeta}", "F_H_xi": r"F_{H}^{\xi}", "F_H_eta": r"F_{H}^{\eta}",
    "M_H_zeta": r"M_{H}^{\zeta}", "M_H_xi": r"M_{H}^{\xi}", "M_H_eta": r"M_{H}^{\eta}",
    "Delta_zeta": r"\Delta^{\zeta}", "Delta_xi": r"\Delta^{\xi}", "Delta_eta": r"\Delta^{\eta}",
    "Theta_zeta": r"\Theta^{\zeta}", "Theta_xi": r"\Theta^{\xi}", "Theta_eta": r"\Theta^{\eta}",
    "zeta_vec": r"\vec{\zeta}", "xi_vec": r"\vec{\xi}", "eta_vec": r"\vec{\eta}",
    "i_vec": r"\vec{i}", "j_vec": r"\vec{j}", "k_vec": r"\vec{k}",
    # ledger-only names of the seed's primed quantities (II.3-II.7)
    "Upp_1": r"U''_{1}", "Upp_2": r"U''_{2}", "Upp_3": r"U''_{3}",
    "Fp_x": r"F'_{x}", "Fp_y": r"F'_{y}", "Fp_z": r"F'_{z}", "p_i_prime": r"p_{i}'",
}


def fields_to_symbols(expr):
    """Replace every field ``f(s, t)`` by the plain symbol ``f`` (derivatives must be gone)."""
    return expr.subs({FIELDS[n]: STATE_SYMBOLS[n] for n in STATE_NAMES_3D})
