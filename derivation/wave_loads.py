"""Wave loads: Morison loads of a moving fluid at the riser's instantaneous position (II.1, II.14).

A separate, switchable load model of the dynamic variants (``"waves"`` in
``Features.loads``, with ``"strip"``), so that its Jacobian is generated with the
rest.  The fluid's velocity U_f = [U_fx, U_fy, U_fz] and local acceleration
A_f = [A_fx, A_fy, A_fz] (inertial components i, j, k) are functions of the
centroid's position (x, y, z) -- and of time, which the caller supplies -- so that
the strip-theory loads of :mod:`derivation.loads` become, in body components
[zeta, xi, eta]:

* drag on the relative velocity u = C U_f - v (v the riser's velocity, II.29),
  normal 1/2 rho_w C_Dn D_h |u_n| [u^xi, u^eta] and tangential
  1/2 rho_w C_Dt pi D_h |u^zeta| u^zeta, exactly the current's law of
  :func:`derivation.loads.strip_loads` with C U_f in place of C U_c;
* the inertia of the fluid's acceleration, Froude-Krylov and added mass,
  rho_w (1 + C_a) (pi D_m^2 / 4) [0, (C A_f)^xi, (C A_f)^eta] (the normal part; the
  added mass on the riser's own acceleration, -C_a rho_w (pi D_m^2/4) a_n, stays in
  the strip loads and so in A of w_s = f + A w_t, II.112).

The current is part of U_f: the caller supplies U_f = current + wave velocity,
so a variant with waves has no U_cx, U_cz parameters (one drag law on the total
relative velocity; a sum of two drag laws would not be the Morison drag).  Where
the water is, is the caller's too: ``riser simulate`` weights every point's C_Dn,
C_Dt and A_f by the share of its stretch of riser under the instantaneous surface
(:mod:`analysis.splash`), zero above it.  The wave's dynamic pressure enters only
as this normal Froude-Krylov inertia: the external pressure p_e of the effective
tension T = T_w + p_e A_e - p_i A_i (II.91) and the buoyancy B* (II.8) stay the
mean level's hydrostatics (scenes/README.md, ``[environment.waves]``, says what
that neglects: p_d A_e times the curvature).

In the generated code each function's value and its three position slopes at
the node are parameters (``U_fx``, ``U_fx_x``, ``U_fx_y``, ``U_fx_z``, ...): the
Jacobian is taken with the functions in place and the slopes then replace their
derivatives (the chain rule through the position states x, y, z), as the
current's slope ``U_cx_y`` does, so Newton stays quadratic.  The planar variants
have no z (II.120): U_fz = A_fz = 0 and no z-slopes.
"""
from __future__ import annotations

import sympy as sp
from sympy.core.function import AppliedUndef

from . import symbols as S

#: The fluid's fields: velocity (m/s) and local acceleration (m/s^2), inertial components.
VELOCITY_NAMES = ("U_fx", "U_fy", "U_fz")
ACCELERATION_NAMES = ("A_fx", "A_fy", "A_fz")
FLUID_NAMES = VELOCITY_NAMES + ACCELERATION_NAMES
FLUID_FUNCTIONS = {name: sp.Function(name, real=True) for name in FLUID_NAMES}
POSITION_NAMES = ("x", "y", "z")

WAVE_PARAM_DOC = {}
for _name in FLUID_NAMES:
    _axis = _name[-1]
    _unit, _what = ("m/s", "velocity") if _name.startswith("U") else ("m/s^2", "local acceleration")
    WAVE_PARAM_DOC[_name] = (_unit, f"fluid {_what} along {_axis} (current + waves) at the node's position and time")
    for _c in POSITION_NAMES:
        WAVE_PARAM_DOC[f"{_name}_{_c}"] = ("1/s" if _unit == "m/s" else "1/s^2",
                                           f"d{_name}/d{_c} at the node's position and time")
S.PARAM_DOC.update(WAVE_PARAM_DOC)
S.DISPLAY.update({n: f"{n[0]}_{{{n[2:4]}" + (f",{n[5]}" if len(n) > 4 else "") + "}" for n in WAVE_PARAM_DOC})


def fluid_fields(planar: bool) -> tuple[sp.Matrix, sp.Matrix]:
    """(U_f, A_f): the fluid's velocity and acceleration at the centroid (x, y, z)(s, t), each (3, 1).

    Functions of the position fields; the z-components are zero in a planar variant.
    """
    pos = (S.x, S.y, S.z)

    def field(name):
        return 0 if planar and name.endswith("z") else FLUID_FUNCTIONS[name](*pos)

    return (sp.Matrix([field(n) for n in VELOCITY_NAMES]), sp.Matrix([field(n) for n in ACCELERATION_NAMES]))


def fluid_inertia(C: sp.Matrix, acceleration: sp.Matrix) -> sp.Matrix:
    """Froude-Krylov + added-mass force per length in body components, shape (3, 1):
    rho_w (1 + C_a) (pi D_m^2 / 4) times the normal part of C A_f (rows xi, eta; none along zeta)."""
    from .loads import C_a, D_m
    a = C * acceleration
    return S.rho_w * (1 + C_a) * sp.pi * D_m ** 2 / 4 * sp.Matrix([0, a[1], a[2]])


def fluid_function_map(*exprs) -> dict:
    """Replacement of the fluid functions and their first position derivatives by parameters.

    ``Derivative(U_fx(x, y, z), y)`` -> ``U_fx_y``, ``U_fx(x, y, z)`` -> ``U_fx`` (whatever the
    arguments, e.g. z = 0 in a planar variant), for :meth:`sympy.Basic.xreplace` (which replaces
    a derivative before the function inside it).
    """
    funcs = set(FLUID_FUNCTIONS.values())
    rep = {}
    for expr in exprs:
        if expr is None:
            continue
        for d in expr.atoms(sp.Derivative):
            if d.expr.func in funcs:
                (var, order), = d.variable_count
                if order != 1 or var.name not in POSITION_NAMES:
                    raise ValueError(f"wave loads: unexpected derivative {d}")
                rep[d] = sp.Symbol(f"{d.expr.func.__name__}_{var.name}", real=True)
        for f in expr.atoms(AppliedUndef):
            if f.func in funcs:
                rep[f] = sp.Symbol(f.func.__name__, real=True)
    return rep
