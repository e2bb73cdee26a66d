"""The linear dispersion relation of water waves: the wavenumber k from omega^2 = g k tanh(k h).

In the dimensionless depth x = k h and y = omega^2 h / g (the "deep-water
depth") the relation is

    F(x) = x tanh(x) - y = 0,

whose root is unique and positive for y > 0 (x tanh x increases from 0 to
infinity).  :func:`wavenumber` starts Newton's method from Fenton & McKee's
approximation (Coastal Engineering 14 (1990) 499-513, eq. 1)

    x0 = y (tanh(y^(3/4)))^(-2/3),

which errs by less than 1.7 % over all depths (measured on y in [1e-8, 1e3]), and iterates x <- x - F/F',
F' = tanh x + x (1 - tanh^2 x), until the step falls to a few ulps of x
(quadratic convergence: at most 4 steps from that start, measured).  In the limits:

* deep water (y large): tanh x = 1 to round-off from x ~ 19, so x = y, k = omega^2/g;
* shallow water (y small): x^2 = y (1 + y/3 + 4 y^2/45 + O(y^3)), k -> omega / sqrt(g h).

Vectorised over NumPy arrays (every element iterates until all have converged).
"""
from __future__ import annotations

import numpy as np

#: Newton stops when every step is below this many ulps of x (the residual is then at round-off).
STEP_ULPS = 4.0
#: More than enough: from Fenton & McKee's start the measured count is at most 4 (tests).
MAX_ITERATIONS = 30


def fenton_guess(y: np.ndarray) -> np.ndarray:
    """Fenton & McKee's x = k h from y = omega^2 h / g (array_like, > 0), within 1.7 %."""
    y = np.asarray(y, dtype=float)
    return y / np.tanh(y ** 0.75) ** (2.0 / 3.0)


def dimensionless_root(y, return_iterations: bool = False):
    """x = k h solving x tanh x = y for each y > 0 (array_like); optionally the Newton iterations taken.

    Raises
    ------
    ValueError
        If some y is not a finite positive number, or Newton did not converge (it does, from
        Fenton's start, for every positive float y: the function is convex beyond its root).
    """
    y = np.asarray(y, dtype=float)
    if not np.all(np.isfinite(y)) or np.any(y <= 0):
        raise ValueError(f"omega^2 h / g must be finite and positive, got {y}")
    x = fenton_guess(y)
    for iteration in range(1, MAX_ITERATIONS + 1):
        tx = np.tanh(x)
        step = (x * tx - y) / (tx + x * (1.0 - tx * tx))
        x = x - step
        if np.all(np.abs(step) <= STEP_ULPS * np.spacing(x)):
            return (x, iteration) if return_iterations else x
    raise ValueError(f"dispersion relation: Newton did not converge in {MAX_ITERATIONS} steps")


def wavenumber(omega, depth, gravity) -> np.ndarray:
    """k (rad/m) with omega^2 = g k tanh(k h), for angular frequencies ``omega`` (rad/s, > 0),
    a depth h (m, > 0) and gravity g (m/s^2); arrays broadcast, shape that of omega and depth."""
    omega = np.asarray(omega, dtype=float)
    depth = np.asarray(depth, dtype=float)
    return dimensionless_root(omega * omega * depth / gravity) / depth


def deep_water_wavenumber(omega, gravity) -> np.ndarray:
    """The deep-water limit k = omega^2 / g (rad/m)."""
    omega = np.asarray(omega, dtype=float)
    return omega * omega / gravity


def shallow_water_wavenumber(omega, depth, gravity) -> np.ndarray:
    """The shallow-water limit k = omega / sqrt(g h) (rad/m)."""
    return np.asarray(omega, dtype=float) / np.sqrt(gravity * np.asarray(depth, dtype=float))
