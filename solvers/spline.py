"""A C2 cubic spline through points, not-a-knot at both ends: ``scipy.interpolate.CubicSpline``'s default.

The solve path needs one interpolant, y(s) of a known shape for the loads that
depend on it (the current at the riser's elevation).  ``CubicSpline`` is not
imported for it because ``scipy.interpolate`` imports ``scipy.optimize``,
``scipy.special`` and ``scipy.fft`` (0.2-0.3 s of a ``riser solve`` process
otherwise done in well under a second); the spline is the same: the slopes at
the nodes from the same tridiagonal system (continuity of the second
derivative at the interior nodes, continuity of the third at the second and
the last but one: de Boor, *A Practical Guide to Splines* (1978), ch. IV),
solved by LAPACK's ``gtsv`` through ``scipy.linalg.solve_banded`` as scipy
does; then the cubic Hermite form on each interval.  The tests compare it
with scipy's.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import solve_banded


class CubicSpline:
    """The not-a-knot cubic spline through (x_i, y_i); extrapolated by the end intervals' cubics.

    Parameters
    ----------
    x : array_like, shape (n,)
        Nodes, strictly increasing, n >= 2 (two nodes: the straight line; three:
        the parabola through them).
    y : array_like, shape (n,)
        Values at the nodes.

    Attributes
    ----------
    x : ndarray, shape (n,)
    c : ndarray, shape (4, n - 1)
        Coefficients on interval i, highest power first: the spline there is
        ``c[0, i] t^3 + c[1, i] t^2 + c[2, i] t + c[3, i]`` with t = s - x[i]
        (``scipy.interpolate.PPoly``'s layout).
    """

    def __init__(self, x, y):
        x = np.array(x, dtype=float)
        y = np.array(y, dtype=float)
        if x.ndim != 1 or y.shape != x.shape:
            raise ValueError(f"x and y: expected two arrays of one shape (n,), got {x.shape} and {y.shape}")
        n = len(x)
        if n < 2:
            raise ValueError(f"x: expected at least 2 nodes, got {n}")
        dx = np.diff(x)
        if not np.all(dx > 0):
            raise ValueError("x: expected strictly increasing, finite nodes")
        if not np.all(np.isfinite(y)):
            raise ValueError("y: expected finite values")
        slope = np.diff(y) / dx
        self.x = x
        self.c = _hermite_coefficients(dx, y, slope, _node_slopes(x, dx, slope))

    def __call__(self, s) -> np.ndarray:
        """The spline at s (array_like of any shape; the result has that shape)."""
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.x, s, side="right") - 1, 0, len(self.x) - 2)
        t = s - self.x[i]
        c = self.c
        # the sum of c t^k in rising powers, as scipy's PPoly sums it (not Horner's
        # nesting): the same floating-point result, so the same loads and solutions
        power = t * t
        return c[3, i] + c[2, i] * t + c[1, i] * power + c[0, i] * (power * t)


def _node_slopes(x: np.ndarray, dx: np.ndarray, slope: np.ndarray) -> np.ndarray:
    """The spline's first derivative at the nodes (n,), from the chords' lengths dx and slopes (n - 1,)."""
    n = len(x)
    if n == 2:          # both end conditions are the chord: the straight line
        return np.array([slope[0], slope[0]])
    if n == 3:          # not-a-knot at both ends of one pair of intervals: the parabola
        A = np.array([[1.0, 1.0, 0.0],
                      [dx[1], 2.0 * (dx[0] + dx[1]), dx[0]],
                      [0.0, 1.0, 1.0]])
        b = np.array([2.0 * slope[0], 3.0 * (dx[0] * slope[1] + dx[1] * slope[0]), 2.0 * slope[1]])
        return np.linalg.solve(A, b)
    # rows 1..n-2: continuity of the second derivative; rows 0 and n-1: of the third
    # at x[1] and x[n-2] (not-a-knot).  Band storage: upper, main, lower diagonal.
    A = np.zeros((3, n))
    A[1, 1:-1] = 2.0 * (dx[:-1] + dx[1:])
    A[0, 2:] = dx[:-1]
    A[-1, :-2] = dx[1:]
    b = np.empty(n)
    b[1:-1] = 3.0 * (dx[1:] * slope[:-1] + dx[:-1] * slope[1:])
    d = x[2] - x[0]
    A[1, 0], A[0, 1] = dx[1], d
    b[0] = ((dx[0] + 2.0 * d) * dx[1] * slope[0] + dx[0] ** 2 * slope[1]) / d
    d = x[-1] - x[-3]
    A[1, -1], A[-1, -2] = dx[-2], d
    b[-1] = (dx[-1] ** 2 * slope[-2] + (2.0 * d + dx[-1]) * dx[-2] * slope[-1]) / d
    return solve_banded((1, 1), A, b, overwrite_ab=True, overwrite_b=True, check_finite=False)


def _hermite_coefficients(dx: np.ndarray, y: np.ndarray, slope: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Coefficients (4, n - 1) of the cubic on each interval with values y (n,) and slopes m (n,) at its ends."""
    t = (m[:-1] + m[1:] - 2.0 * slope) / dx
    return np.array([t / dx, (slope - m[:-1]) / dx - t, m[:-1], y[:-1]])
