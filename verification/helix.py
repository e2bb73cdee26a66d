"""Kirchhoff helices: exact 3-D equilibria of the static3d model, every Euler angle active.

Reference (REFERENCES.md; Love, *Treatise*, ch. XIX; Antman, *Nonlinear Problems
of Elasticity*, ch. 8): a rod whose body components of the rotation rate
Omega_b = (Omega_zeta, Omega_xi, Omega_eta) are constant is a circular helix, and
with no distributed loads it is in equilibrium under an end wrench along its axis.
Derived here, in the model's own terms (no number taken from elsewhere):

* kinematics (II.10, II.18-II.20): the triad R = C^T (columns zeta, xi, eta in
  i, j, k; C of II.14) obeys R_s = R [Omega_b]x, so R(s) = R(0) exp(s W),
  W = [Omega_b]x, and the centreline r_s = (1 + e) R e_zeta (II.24-II.26) gives
  r(s) = (1 + e) R(0) (s I + (1 - cos w s)/w^2 W + (w s - sin w s)/w^3 W^2) e_zeta,
  w = |Omega_b| (Rodrigues' formula integrated);
* balance in body components with the moment (GI_p Omega_zeta, EI Omega_xi,
  EI Omega_eta) (II.11) constant and no loads: F_s + Omega x F = 0 makes the body
  force parallel to Omega, F = f Omega_b, and the moment balance of II.2,
  M_s + Omega x M + zeta x F = 0 (the seed's small-strain form, which drops
  e zeta x F -- the ledger's entry for II.2), gives for an isotropic section
  (EI_xi = EI_eta = EI)  f = (GI_p - EI) Omega_zeta;
* the strain e = T/EA with T = f Omega_zeta (II.13, no pressure).

The case prescribes the triad and position at s = 0 and the body components of
force and rotation rate at s = L, continues in w from w/8 to the target (each
solve from the last), and compares the solution at the mesh points with the
closed form: the rotation matrix (so no angle is unwrapped), the position, Omega_b
and F_b.  The helix axis is the vertical j and the tangent makes 27 deg with it,
so theta stays within +-0.48 rad, clear of the Euler-angle singularity.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.linalg import expm

from generated import static3d
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state

from .buckling import params_3d, rotation
from .registry import Case, Measurement, register

EI = 1.0                   # N m^2, both bending rigidities (isotropic section)
LENGTH = 1.0               # m
#: Triad at s = 0: every Euler angle non-zero.
ANGLES_0 = (1.2, 0.3, 0.5)
#: Helix axis in space (the vertical) and turns over the length.
AXIS = np.array([0.0, 1.0, 0.0])
TURNS = 1.5
#: (GI_p, EA): torsion softer and stiffer than bending (axial force compressive and
#: tensile); EA = 1e3 EI/L^2 gives strains e = +0.035 and -0.042, so the stretch
#: in r(s) is tested; 1e12 is the inextensible limit.
SECTIONS = ((0.7, 1e12), (1.5, 1e3), (0.4, 1e3))
TOL, ORDER = 1e-10, 8
#: Continuation steps in w (geometric from w/8): from a straight rod Newton
#: reaches 1.5 turns only through intermediate helices.
STEPS, FIRST_FRACTION = 8, 0.125
I = {name: k for k, name in enumerate(static3d.STATES)}
_FORCE = ("T", "Q_xi", "Q_eta")
_RATE = ("Omega_zeta", "Omega_xi", "Omega_eta")


@dataclasses.dataclass(frozen=True)
class Helix:
    """The closed-form helix of :mod:`verification.helix` for one section and rate w.

    Attributes
    ----------
    GI_p, EA, w : float
        Torsional rigidity (N m^2), axial stiffness (N), |Omega_b| (rad/m).
    """

    GI_p: float
    EA: float
    w: float

    @property
    def C0(self) -> np.ndarray:
        return rotation(*ANGLES_0)[0]

    @property
    def rate(self) -> np.ndarray:
        """Omega_b (zeta, xi, eta), rad/m: w times the axis in body components."""
        return self.w * (self.C0 @ AXIS)

    @property
    def force(self) -> np.ndarray:
        """F_b = f Omega_b with f = (GI_p - EI) Omega_zeta, N."""
        return (self.GI_p - EI) * self.rate[0] * self.rate

    @property
    def strain(self) -> float:
        return float(self.force[0] / self.EA)

    def triad(self, s: float) -> np.ndarray:
        """C(s) = (R(0) exp(s W))^T, shape (3, 3)."""
        return (self.C0.T @ expm(s * _cross_matrix(self.rate))).T

    def position(self, s: float) -> np.ndarray:
        """r(s), m, shape (3,)."""
        W, w = _cross_matrix(self.rate), self.w
        integral = (s * np.eye(3) + (1.0 - math.cos(w * s)) / w ** 2 * W
                    + (w * s - math.sin(w * s)) / w ** 3 * W @ W)
        return (1.0 + self.strain) * self.C0.T @ integral @ np.array([1.0, 0.0, 0.0])


def _cross_matrix(v: np.ndarray) -> np.ndarray:
    """[v]x with [v]x u = v x u, body order (zeta, xi, eta) (right-handed)."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def helix_problem(h: Helix) -> StaticProblem:
    """static3d on [0, L]: position, angles and s* at 0; F_b and Omega_b of ``h`` at L (13 conditions)."""
    m = static3d
    start = dict(x=0.0, y=0.0, z=0.0, phi=ANGLES_0[0], theta=ANGLES_0[1], psi=ANGLES_0[2], s_star=0.0)
    end = dict(zip(_FORCE + _RATE, np.r_[h.force, h.rate]))
    bcs = [fix_state(m, "a", k, v) for k, v in start.items()] + [fix_state(m, "b", k, float(v)) for k, v in end.items()]
    p = params_3d(EI_xi=EI, EI_eta=EI, GI_p=h.GI_p, EA=h.EA)
    return StaticProblem(m, [Segment(0.0, LENGTH, p, "rod")], bcs)


def straight_guess(h: Helix):
    """s (M,) -> w (13, M): the straight rod along the initial tangent, carrying h's end wrench."""
    base = np.zeros(static3d.N)
    for name, value in zip(_FORCE + _RATE + ("phi", "theta", "psi"), np.r_[h.force, h.rate, ANGLES_0]):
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
        C = rotation(w[I["phi"], k], w[I["theta"], k], w[I["psi"], k])[0]
        triad = max(triad, float(np.max(np.abs(C - h.triad(sk)))))
        r = np.array([w[I[n], k] for n in "xyz"])
        position = max(position, float(np.max(np.abs(r - h.position(sk)))) / LENGTH)
    rate = float(np.max(np.abs(np.array([w[I[n]] for n in _RATE]) - h.rate[:, None]))) / h.w
    force = float(np.max(np.abs(np.array([w[I[n]] for n in _FORCE]) - h.force[:, None]))) / np.max(np.abs(h.force))
    ranges = {n: float(np.ptp(w[I[n]])) for n in ("phi", "theta", "psi")}
    return {"triad": triad, "position/L": position, "Omega_b/|Omega|": rate, "F_b/|F|": force,
            "angle_ranges": ranges, "theta_max": float(np.max(np.abs(w[I["theta"]])))}


def _helix_case() -> list[Measurement]:
    out = []
    for GI_p, EA in SECTIONS:
        result, h, steps = solve_helix(GI_p, EA)
        errors = helix_errors(result, h)
        details = {"GI_p": GI_p, "EA": EA, "EI": EI, "turns": TURNS, "strain": h.strain,
                   "nodes": int(result.n_nodes), "error_estimate": float(result.error_estimate),
                   "continuation_steps": steps, "angle_ranges_rad": errors["angle_ranges"],
                   "theta_max_rad": errors["theta_max"], "command": "riser verify -k limits.helix --force"}
        for metric in ("triad", "position/L", "Omega_b/|Omega|", "F_b/|F|"):
            out.append(Measurement(value=errors[metric], reference=0.0, metric=metric,
                                   variant=f"GI_p/EI={GI_p:g}, EA L^2/EI={EA:g}", details=details))
    return out


def register_cases() -> None:
    """Register ``limits.helix`` (once)."""
    from .registry import CASES
    if any(c.name == "limits.helix" for c in CASES):
        return
    register(Case(
        name="limits.helix", area="limits", variant="static3d",
        reference="Kirchhoff helix with constant Omega_b (Love ch. XIX; derived in verification.helix): "
                  "C(s) = (R(0) exp(s [Omega]x))^T, r(s) by Rodrigues, F_b = (GI_p - EI) Omega_zeta Omega_b",
        metric="max_diff at the mesh points", tolerance=1e-8,
        tolerance_reason="order-8 collocation with the global error estimate driven below 1e-10 of each "
                         "state's scale; the rotation matrix amplifies angle errors by <= 1 per entry and the "
                         "estimate is trusted to a factor 10, leaving 1e-8 a margin of 10; a moment balance "
                         "with (1 + e) zeta x F would miss F_b by the strain e (0.035 and 0.042 at EA = 1e3)",
        compute=_helix_case))


register_cases()
