"""Strip-theory load model: a separate, switchable part of the model (II.1, II.8, II.14).

The seed keeps the external loads F_H, M_H general (II.1, II.2) and names strip
theory as the practical estimate (end of II.14).  This module supplies one, in
body components [zeta, xi, eta], so that its Jacobian is generated with the rest:

* effective weight (II.8): W = W_R + W_i + W_b - B_b - B*, W_i = rho_i g A_i and
  B* = rho_w g A_o below the sea surface (y <= h_w), zero above it;
* Morison drag of the current relative to the riser: with the relative velocity
  u = C U_c - v (U_c the current, v the riser velocity),
  normal   F^xi, F^eta = 1/2 rho_w C_Dn D_h |u_n| u^xi, u^eta,
  tangential F^zeta  = 1/2 rho_w C_Dt pi D_h |u^zeta| u^zeta (skin friction on the
  wetted perimeter pi D_h),
  where |.| is regularised as sqrt(. ^2 + u_reg^2) so that the Jacobian exists at
  zero relative velocity (u_reg is a small speed, default 1e-6 m/s);
* added mass on the normal acceleration: -C_a rho_w (pi D_m^2 / 4) [0, a^xi, a^eta]
  (steady current: no fluid acceleration term), D_m the diameter of the displaced
  volume the water's inertia acts on (D_h, the drag's, unless buoyancy modules are
  smeared over the segment: the drag follows their projected width, the inertia
  their volume).

The current is horizontal, U_c = [U_cx(y), 0, U_cz(y)] in i, j, k, a profile of
depth.  In the generated code the profile's value and slope at the node's
elevation are parameters (U_cx, U_cx_y, U_cz, U_cz_y) supplied by the caller;
the Jacobian uses the slope (chain rule through y), so Newton stays quadratic.
"""
from __future__ import annotations

import dataclasses

import sympy as sp

from . import symbols as S

D_h = sp.Symbol("D_h", positive=True)
D_m = sp.Symbol("D_m", positive=True)
C_Dn = sp.Symbol("C_Dn", real=True)
C_Dt = sp.Symbol("C_Dt", real=True)
C_a = sp.Symbol("C_a", real=True)
u_reg = sp.Symbol("u_reg", positive=True)
U_cx_fn = sp.Function("U_cx", real=True)
U_cz_fn = sp.Function("U_cz", real=True)
U_cx, U_cz = sp.symbols("U_cx U_cz", real=True)
U_cx_y, U_cz_y = sp.symbols("U_cx_y U_cz_y", real=True)

y_seabed = sp.Symbol("y_seabed", real=True)
k_seabed = sp.Symbol("k_seabed", real=True)

LOAD_PARAM_DOC = {
    "y_seabed": ("m", "elevation of the flat seabed (contact where y < y_seabed)"),
    "k_seabed": ("N/m^2", "seabed contact stiffness: vertical force per unit length per metre of penetration"),
    "D_h": ("m", "hydrodynamic diameter for drag"),
    "D_m": ("m", "diameter of the added mass and the water's inertia (of the displaced volume)"),
    "C_Dn": ("1", "normal drag coefficient"),
    "C_Dt": ("1", "tangential (skin-friction) drag coefficient on the wetted perimeter pi*D_h"),
    "C_a": ("1", "normal added-mass coefficient"),
    "u_reg": ("m/s", "regularisation speed of |u| in the drag law (default 1e-6)"),
    "U_cx": ("m/s", "current velocity along i at the node's elevation"),
    "U_cz": ("m/s", "current velocity along k at the node's elevation"),
    "U_cx_y": ("1/s", "dU_cx/dy of the current profile at the node's elevation"),
    "U_cz_y": ("1/s", "dU_cz/dy of the current profile at the node's elevation"),
}
S.PARAM_DOC.update(LOAD_PARAM_DOC)
S.DISPLAY.update({"y_seabed": r"y_{b}", "k_seabed": r"k_{b}", "D_h": r"D_{h}", "D_m": r"D_{m}", "C_Dn": r"C_{Dn}", "C_Dt": r"C_{Dt}", "C_a": r"C_{a}",
                  "u_reg": r"u_{reg}", "U_cx": r"U_{cx}", "U_cz": r"U_{cz}",
                  "U_cx_y": r"U_{cx,y}", "U_cz_y": r"U_{cz,y}"})


@dataclasses.dataclass(frozen=True)
class StripLoads:
    """Strip-theory loads in body components, each a Matrix (3, 1), and the weight."""

    drag: sp.Matrix
    added_mass: sp.Matrix
    weight: sp.Expr


def _smooth_abs(u):
    return sp.sqrt(u ** 2 + u_reg ** 2)


def strip_loads(C: sp.Matrix, y, v_body: sp.Matrix, a_body: sp.Matrix, fluid: sp.Matrix | None = None) -> StripLoads:
    """Strip-theory loads for a riser with rotation matrix C at elevation y.

    Parameters
    ----------
    C : Matrix (3, 3)
        Rotation matrix (II.14), rows zeta, xi, eta in i, j, k.
    y : expr
        Elevation of the centroid (field or symbol).
    v_body, a_body : Matrix (3, 1)
        Velocity (II.29) and acceleration (II.33-II.35) in body components.
    fluid : Matrix (3, 1), optional
        The fluid's velocity in i, j, k (the waves' U_f of :mod:`derivation.wave_loads`, current
        included) in place of the current profile [U_cx(y), 0, U_cz(y)].
    """
    current = sp.Matrix([U_cx_fn(y), 0, U_cz_fn(y)]) if fluid is None else fluid
    u = C * current - v_body
    un = sp.sqrt(u[1] ** 2 + u[2] ** 2 + u_reg ** 2)  # regularised |u_n|
    half_rho = sp.Rational(1, 2) * S.rho_w
    drag = sp.Matrix([
        half_rho * C_Dt * sp.pi * D_h * _smooth_abs(u[0]) * u[0],
        half_rho * C_Dn * D_h * un * u[1],
        half_rho * C_Dn * D_h * un * u[2],
    ])
    m_added = C_a * S.rho_w * sp.pi * D_m ** 2 / 4
    added = -m_added * sp.Matrix([0, a_body[1], a_body[2]])
    displaced = sp.Piecewise((S.rho_w * S.g * S.A_o, y <= S.h_w), (0, True))
    weight = S.W_R + S.rho_i * S.g * S.A_i + S.W_b - S.B_b - displaced
    return StripLoads(drag=drag, added_mass=added, weight=weight)


def seabed_force(C: sp.Matrix, y) -> sp.Matrix:
    """Body components of the seabed reaction on a riser at elevation y, shape (3, 1).

    A flat, frictionless, linear-elastic seabed: k_seabed * (y_seabed - y) j per unit
    length where the riser penetrates it (y < y_seabed), zero elsewhere; j in body
    components is the second column of C (II.14).  The kink at y = y_seabed makes the
    load non-smooth there (the Jacobian is taken branch by branch).
    """
    penetration = sp.Piecewise((y_seabed - y, y < y_seabed), (0, True))
    return k_seabed * penetration * C.col(1)


def profile_function_map(y_symbol) -> dict:
    """Replacement of the current-profile functions (and slopes) by parameters, for codegen."""
    return {
        sp.Derivative(U_cx_fn(y_symbol), y_symbol): U_cx_y,
        sp.Derivative(U_cz_fn(y_symbol), y_symbol): U_cz_y,
        U_cx_fn(y_symbol): U_cx,
        U_cz_fn(y_symbol): U_cz,
    }
