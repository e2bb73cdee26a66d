"""The Kirchhoff helix as a static3d boundary-value problem, solved by continuation in the rate.

The closed form and its derivation are in :mod:`verification.references.helix`.
The case prescribes the triad and position at s = 0 and the body components of
force and rotation rate at s = L, continues in w from w/8 to the target (each
solve from the last), and compares the solution at the mesh points with the
closed form: the rotation matrix (so no angle is unwrapped), the position, Omega_b
and F_b.  The helix axis is the vertical j and the tangent makes 27 deg with it,
so theta stays within +-0.48 rad, clear of the Euler-angle singularity.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from generated import static3d
from generated.rotation import rotation
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state

from ..references.helix import ANGLES_0, EI, Helix
from .rods import params_3d

LENGTH = 1.0               # m
#: Turns over the length.
TURNS = 1.5
#: (GI_p, EA): torsion softer and stiffer than bending (axial force compressive and
#: tensile); EA = 1e3 EI/L^2 gives strains e = +0.035 and -0.042, so the stretch
#: in r(s) is tested; 1e12 is the inextensible limit.
SECTIONS = ((0.7, 1e12), (1.5, 1e3), (0.4, 1e3))
TOL, ORDER = 1e-10, 8
#: Continuation steps in w (geometric from w/8): from a straight rod Newton
#: reaches 1.5 turns only through intermediate helices.
STEPS, FIRST_FRACTION = 8, 0.125
#: State name -> row of w in static3d.
I = static3d.STATE_INDEX
#: The body components of the force and of the rotation rate, in II.11's order.
FORCE = ("T", "Q_xi", "Q_eta")
RATE = ("Omega_zeta", "Omega_xi", "Omega_eta")


def helix_problem(h: Helix) -> StaticProblem:
    """static3d on [0, L]: position, angles and s* at 0; F_b and Omega_b of ``h`` at L (13 conditions)."""
    m = static3d
    start = dict(x=0.0, y=0.0, z=0.0, phi=ANGLES_0[0], theta=ANGLES_0[1], psi=ANGLES_0[2], s_star=0.0)
    end = dict(zip(FORCE + RATE, np.r_[h.force, h.rate]))
    bcs = [fix_state(m, "a", k, v) for k, v in start.items()] + [fix_state(m, "b", k, float(v)) for k, v in end.items()]
    p = params_3d(EI_xi=EI, EI_eta=EI, GI_p=h.GI_p, EA=h.EA)
    return StaticProblem(m, [Segment(0.0, LENGTH, p, "rod")], bcs)


def straight_guess(h: Helix):
    """s (M,) -> w (13, M): the straight rod along the initial tangent, carrying h's end wrench."""
    base = np.zeros(static3d.N)
    for name, value in zip(FORCE + RATE + ("phi", "theta", "psi"), np.r_[h.force, h.rate, ANGLES_0]):
        base[I[name]] = value
    tangent = h.C0[0]

    def guess(s):
        out = np.repeat(base[:, None], len(s), axis=1)
        for k, name in enumerate("xyz"):
            out[I[name]] = tangent[k] * s
        out[I["s_star"]] = s
        return out
    return guess


@functools.lru_cache(maxsize=None)
def solve_helix(GI_p: float, EA: float):
    """(result, Helix, steps) at TURNS turns, by continuation in w; raises if a step fails."""
    w_end = 2.0 * math.pi * TURNS / LENGTH
    rates = np.geomspace(FIRST_FRACTION * w_end, w_end, STEPS)
    guess = straight_guess(Helix(GI_p, EA, float(rates[0])))
    for w in rates:
        h = Helix(GI_p, EA, float(w))
        result = solve_static(helix_problem(h), guess, tol=TOL, order=ORDER)
        if not result.success:
            raise RuntimeError(f"helix GI_p = {GI_p:g}, EA = {EA:g}: step w = {w:.4g} rad/m failed: {result.message}")
        guess = result
    return result, h, len(rates)


def helix_errors(result, h: Helix) -> dict[str, float]:
    """Largest differences from the closed form at the mesh points (dimensionless)."""
    disc = result.discretization
    idx = disc.mesh_point_indices
    s, w = disc.s[idx], result.w[:, idx]
    triad = position = 0.0
    for k, sk in enumerate(s):
        C = rotation(w[I["phi"], k], w[I["theta"], k], w[I["psi"], k])
        triad = max(triad, float(np.max(np.abs(C - h.triad(sk)))))
        r = np.array([w[I[n], k] for n in "xyz"])
        position = max(position, float(np.max(np.abs(r - h.position(sk)))) / LENGTH)
    rate = float(np.max(np.abs(np.array([w[I[n]] for n in RATE]) - h.rate[:, None]))) / h.w
    force = float(np.max(np.abs(np.array([w[I[n]] for n in FORCE]) - h.force[:, None]))) / np.max(np.abs(h.force))
    ranges = {n: float(np.ptp(w[I[n]])) for n in ("phi", "theta", "psi")}
    return {"triad": triad, "position/L": position, "Omega_b/|Omega|": rate, "F_b/|F|": force,
            "angle_ranges": ranges, "theta_max": float(np.max(np.abs(w[I["theta"]])))}
