r"""A vessel's rigid-body motion in linear waves, written out afresh for the RAO cases.

* :func:`rodrigues` -- the rotation by an angle about a unit axis, Rodrigues' formula
  R = I + sin a [n]_x + (1 - cos a) [n]_x^2 (Goldstein, *Classical Mechanics*, 3rd ed. (2002)
  eq. 4.62), independent of the axis-by-axis matrices of :mod:`analysis.motions`;
* :func:`dof_history` -- one vessel dof in a sea of linear components, by the RAO convention of
  scenes/README.md ([vessel]): xi(t) = sum_i |RAO| a_i cos(omega_i t - theta_i + phi),
  theta_i = k_i (x_o cos b_i + z_o sin b_i) + phase_i (the component's phase at the RAO origin),
  phi the phase lead;
* :func:`hang_off` -- the point X0 carried by the vessel: a translation u moves it by u, a rotation
  by the angle xi about the unit axis n through the RAO origin X_o takes it to X_o + R (X0 - X_o).
"""
from __future__ import annotations

import math

import numpy as np


def rodrigues(axis, angle: float) -> np.ndarray:
    """R (3, 3) of the rotation by ``angle`` (rad) about the unit vector ``axis`` (3,)."""
    n = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def dof_history(times, rao: float, lead: float, origin, amplitude, omega, k, direction, phase) -> np.ndarray:
    """xi (shape (M,)) at ``times`` (M,) of a dof with |RAO| ``rao`` and phase lead ``lead`` (rad) in the sea of
    components (each (N,): a_i m, omega_i rad/s, k_i rad/m, b_i rad, phase_i rad) about ``origin`` (3,)."""
    x_o, _, z_o = origin
    theta = np.asarray(k) * (x_o * np.cos(direction) + z_o * np.sin(direction)) + np.asarray(phase)
    t = np.asarray(times, dtype=float)[:, None]
    return np.sum(rao * np.asarray(amplitude) * np.cos(np.asarray(omega) * t - theta + lead), axis=1)


def hang_off(x0, origin, translation=None, axis=None, angle: float = 0.0) -> np.ndarray:
    """X (3,) of the point ``x0`` after the translation (3,) of the vessel, or its rotation by ``angle`` about
    the unit ``axis`` through ``origin``."""
    x0, origin = np.asarray(x0, dtype=float), np.asarray(origin, dtype=float)
    if axis is not None:
        return origin + rodrigues(axis, angle) @ (x0 - origin)
    return x0 + np.asarray(translation, dtype=float)
