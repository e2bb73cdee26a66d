"""Damping: the structural damping Delta, Theta (II.1, II.2) and the seabed's contact damping.

A separate, switchable part of the dynamic model (``Features.damping``), so that
its Jacobian is generated with the rest (the time integrator's Newton and the
linearisation of ``riser modes`` then see every dependence on the state):

* ``"structural"``: linear viscous damping force and moment per unit length,
  isotropic, in body components,

      Delta = -c_Delta [v^zeta, v^xi, v^eta],   Theta = -c_Theta [omega^zeta, omega^xi, omega^eta].

  The seed takes Delta as a function of s, t and the velocity components and
  Theta of s, t and the angular-velocity components (II.14, items 1 and 2 of
  the equations of II.112-II.116); the linear, isotropic form is the simplest
  one that obeys that.  Isotropic coefficients make Delta = -c_Delta R_t and
  Theta = -c_Theta omega frame-independent vectors (the same in any body frame).
  This is the mass-proportional part of Rayleigh damping: with c_Delta = 2 zeta0
  omega0 m a mode of circular frequency omega0 whose inertia is m alone has the
  damping ratio zeta0 omega0 / omega (the decay rate c_Delta / (2 m) of every
  such mode; added mass or rotary inertia lower it in proportion).  A
  Kelvin-Voigt material term on the strain rate (T_t / EA, or the curvature
  rates) is not a function of the velocity components but of their
  s-derivatives, outside the seed's Delta and Theta, and is not modelled.
  The dynamic cable has no moment rows (II.106-II.108 drop with Q = 0): Theta
  does not enter it.

* ``"seabed"``: the seabed's vertical contact damping where the riser penetrates
  it, -c_seabed y_t j per unit length for y < y_seabed (zero elsewhere, the same
  switch as the contact stiffness of :func:`derivation.loads.seabed_force`),
  with the vertical velocity y_t = j . R_t = (C^T v)_y = C[:, 1] . v (II.29)
  read from the state.  The force jumps at y = y_seabed when y_t is not zero
  there (a riser leaving or touching the soil); the Jacobian is taken branch by
  branch, like the stiffness's kink.

Units: c_Delta N s/m^2 (force per metre per m/s), c_Theta N s (moment per metre
per rad/s), c_seabed N s/m^2 (force per metre of riser per m/s).
"""
from __future__ import annotations

import sympy as sp

from . import symbols as S

c_Delta = sp.Symbol("c_Delta", real=True)
c_Theta = sp.Symbol("c_Theta", real=True)
c_seabed = sp.Symbol("c_seabed", real=True)

DAMPING_PARAM_DOC = {
    "c_Delta": ("N*s/m^2", "structural damping coefficient: Delta = -c_Delta v (force per length per m/s)"),
    "c_Theta": ("N*s", "structural damping coefficient: Theta = -c_Theta omega (moment per length per rad/s)"),
    "c_seabed": ("N*s/m^2", "seabed contact damping: vertical force -c_seabed y_t per length where y < y_seabed"),
}
S.PARAM_DOC.update(DAMPING_PARAM_DOC)
S.DISPLAY.update({"c_Delta": r"c_{\Delta}", "c_Theta": r"c_{\Theta}", "c_seabed": r"c_{b}"})


def structural_damping(v_body: sp.Matrix, omega_body: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
    """(Delta, Theta) of II.1, II.2 in body components, each a Matrix (3, 1).

    Parameters
    ----------
    v_body : Matrix (3, 1)
        Velocity of the centroid [v^zeta, v^xi, v^eta] (II.29).
    omega_body : Matrix (3, 1)
        Angular velocity [omega^zeta, omega^xi, omega^eta] (II.31).
    """
    return -c_Delta * v_body, -c_Theta * omega_body


def vertical_velocity(C: sp.Matrix, v_body: sp.Matrix):
    """y_t = j . C^T v = C[:, 1] . v (II.29: R_t = C^T v, rows of C are zeta, xi, eta in i, j, k)."""
    return (C.col(1).T * v_body)[0, 0]


def seabed_damping_force(C: sp.Matrix, y, v_body: sp.Matrix) -> sp.Matrix:
    """Body components of the seabed's contact damping on a riser at elevation y, shape (3, 1).

    -c_seabed y_t j per unit length where y < y_seabed, zero elsewhere (module
    docstring); j in body components is C[:, 1] (II.14).
    """
    from .loads import y_seabed
    rate = sp.Piecewise((vertical_velocity(C, v_body), y < y_seabed), (0, True))
    return -c_seabed * rate * C.col(1)

