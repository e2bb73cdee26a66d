"""The Kirchhoff helix: an exact 3-D equilibrium of the static3d model, every Euler angle active.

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

:class:`Helix` is that closed form for one section and rate; the case that solves
for it is ``limits.helix`` (:mod:`verification.builders.helix` builds the problem).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.linalg import expm

from generated.rotation import rotation

EI = 1.0                   # N m^2, both bending rigidities (isotropic section)
#: Triad at s = 0: every Euler angle non-zero.
ANGLES_0 = (1.2, 0.3, 0.5)
#: Helix axis in space (the vertical).
AXIS = np.array([0.0, 1.0, 0.0])


@dataclasses.dataclass(frozen=True)
class Helix:
    """The closed-form helix for one section and rate w.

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
        return rotation(*ANGLES_0)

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
        return (self.C0.T @ expm(s * cross_matrix(self.rate))).T

    def position(self, s: float) -> np.ndarray:
        """r(s), m, shape (3,)."""
        W, w = cross_matrix(self.rate), self.w
        integral = (s * np.eye(3) + (1.0 - math.cos(w * s)) / w ** 2 * W
                    + (w * s - math.sin(w * s)) / w ** 3 * W @ W)
        return (1.0 + self.strain) * self.C0.T @ integral @ np.array([1.0, 0.0, 0.0])


def cross_matrix(v: np.ndarray) -> np.ndarray:
    """[v]x with [v]x u = v x u, body order (zeta, xi, eta) (right-handed)."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
