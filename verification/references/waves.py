r"""Axial waves in a taut bar: d'Alembert's solution, and the bar's modes as a second way.

A straight bar of unstretched length L, extensional rigidity EA and mass m per
unstretched length, at rest under a uniform tension T0, fixed at s = 0 and driven
at s = L with the axial velocity V(t) (V = 0 for t <= 0).  On a straight bar the
riser equations reduce to the linear wave equation in the unstretched
coordinate s: the force balance (seed II.1 with the inertia of II.9) gives
m v_t = T_s, the velocity compatibility (II.40) with the tension-strain law
(II.13, T = EA e) gives v_s = e_t = T_t / EA, so

    T_tt = c^2 T_ss,   c = sqrt(EA/m),   v(0, t) = 0,   v(L, t) = V(t),

exactly (no small-strain or small-motion approximation enters an axial motion
of a straight bar).  Two ways to its tension:

* :func:`dalembert_tension` -- d'Alembert's travelling waves with one image per
  reflection (Graff, *Wave Motion in Elastic Solids* (1975) sec. 2.1-2.2): a
  velocity step v at s = L sends down the bar the tension step m c v (the
  bar's impedance m c times the velocity); a fixed end reflects it with the
  same sign (the tension doubles there), and so does the driven end (its
  velocity is prescribed, so the reflected wave leaves it unchanged):

      T - T0 = m c sum_{k >= 0} [V(t - ((2k+1) L - s)/c) + V(t - ((2k+1) L + s)/c)];

* :func:`modal_tension` -- the same problem as a quasi-static part plus the
  bar's fixed-fixed modes: the displacement u = s X(t)/L + sum_n q_n(t)
  sin(n pi s/L), with X the end's displacement, q_n'' + omega_n^2 q_n =
  -b_n X''(t), b_n = 2 (-1)^(n+1)/(n pi), omega_n = n pi c/L, from rest
  (Duhamel's integral), and T - T0 = EA u_s.  The series converges as the
  modes' 1/n^3 for the ramped step below; the tests compare the two.

The end's velocity is a ramped step (:func:`ramped_step_velocity`): V(t) = v
(1 - cos(pi t/t_r))/2 for 0 <= t < t_r, v after, continuous with its slope
(the cases give it as the top's time series).  Its half
value is reached at t_r/2, so the front's half height arrives at s at
(L - s)/c + t_r/2.

Units SI: s, L in m, t in s, forces in N, velocities in m/s.
"""
from __future__ import annotations

import math

import numpy as np


def ramped_step_velocity(t, v: float, t_r: float) -> np.ndarray:
    """V(t) (m/s) of the ramped velocity step: 0 before 0, v (1 - cos(pi t/t_r))/2 to t_r, v after."""
    t = np.asarray(t, dtype=float)
    rising = 0.5 * v * (1.0 - np.cos(math.pi * np.clip(t, 0.0, t_r) / t_r))
    return np.where(t <= 0.0, 0.0, np.where(t < t_r, rising, v))


def ramped_step_position(t, v: float, t_r: float) -> np.ndarray:
    """X(t) (m), the integral of :func:`ramped_step_velocity` from 0: v (t/2 - t_r sin(pi t/t_r)/(2 pi))
    to t_r, v (t - t_r/2) after."""
    t = np.asarray(t, dtype=float)
    tc = np.clip(t, 0.0, t_r)
    rising = v * (0.5 * tc - t_r / (2.0 * math.pi) * np.sin(math.pi * tc / t_r))
    return np.where(t <= 0.0, 0.0, np.where(t < t_r, rising, v * (t - 0.5 * t_r)))


def dalembert_tension(s, t, L: float, EA: float, m: float, v: float, t_r: float) -> np.ndarray:
    """T - T0 (N) at (s, t) (broadcast) by d'Alembert's images (module docstring)."""
    s, t = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(t, dtype=float))
    c = math.sqrt(EA / m)
    out = np.zeros(s.shape)
    k = 0
    while (2 * k + 1) * L - float(np.max(s)) < c * float(np.max(t)):
        out += ramped_step_velocity(t - ((2 * k + 1) * L - s) / c, v, t_r)
        out += ramped_step_velocity(t - ((2 * k + 1) * L + s) / c, v, t_r)
        k += 1
    return m * c * out


def _duhamel_ramp(omega: np.ndarray, t: float, v: float, t_r: float) -> np.ndarray:
    """int_0^t sin(omega (t - tau)) X''(tau) dtau for X'' = v pi/(2 t_r) sin(pi tau/t_r) on (0, t_r), 0 after."""
    a = math.pi / t_r
    amp = v * a / 2.0
    upper = min(t, t_r)
    # sin(w (t - tau)) sin(a tau) = [cos(w t - (w + a) tau) - cos(w t - (w - a) tau)] / 2
    def prim(tau, k):
        return -np.sin(omega * t - k * tau) / k

    out = np.zeros_like(omega)
    for sign, k in ((1.0, omega + a), (-1.0, omega - a)):
        near = np.abs(k) < 1e-9 * a
        k_safe = np.where(near, 1.0, k)
        term = prim(upper, k_safe) - prim(0.0, k_safe)
        out += sign * 0.5 * np.where(near, np.cos(omega * t) * upper, term)
    return amp * out


def modal_tension(s, t: float, L: float, EA: float, m: float, v: float, t_r: float, modes: int = 4000) -> np.ndarray:
    """T - T0 (N) at the points s and one time t from the quasi-static part and ``modes`` fixed-fixed
    modes (module docstring)."""
    s = np.asarray(s, dtype=float)
    c = math.sqrt(EA / m)
    n = np.arange(1, modes + 1)
    k = n * math.pi / L
    omega = k * c
    b = 2.0 * (-1.0) ** (n + 1) / (n * math.pi)
    q = -(b / omega) * _duhamel_ramp(omega, t, v, t_r)
    X = float(ramped_step_position(t, v, t_r))
    return EA * (X / L + np.cos(np.outer(s, k)) @ (q * k))
