"""Roots for the solve path's closed-form guesses: Brent's method, and Newton's for small systems.

``scipy.optimize.brentq`` is the same algorithm as :func:`brentq`, and
``scipy.optimize.least_squares`` (Levenberg-Marquardt) finds the roots that
:func:`newton_system` finds; neither is used here because importing
``scipy.optimize`` (its linear programming, global optimisers and their
imports of ``scipy.fft`` and ``scipy.special``) costs 0.2-0.3 s, a fifth to a
quarter of the whole ``riser solve`` process, for a catenary guess that needs
one scalar root or a two-unknown fit.  The tests compare both with scipy's.

Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4; the
form of Forsythe, Malcolm & Moler, *Computer Methods for Mathematical
Computations* (1977), ``zeroin``: inverse quadratic interpolation or the
secant step when it stays well inside the bracket and shrinks fast enough,
bisection otherwise, so that the bracket always holds a sign change and the
step count is at most about the square of bisection's.

Newton's method for systems: Dennis & Schnabel, *Numerical Methods for
Unconstrained Optimization and Nonlinear Equations* (1983), ch. 5-6 (the
forward-difference Jacobian, Alg. A5.4.1; backtracking on the residual norm
with the Armijo condition, Alg. A6.3.1).
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

#: Machine epsilon of float64.
EPS = 2.220446049250313e-16
#: Iterations before giving up: bisection alone halves a bracket of any float
#: width to one ulp in ~2100 steps; Brent's method needs far fewer.
MAX_ITER = 500


def brentq(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12, rtol: float = 4 * EPS,
           maxiter: int = MAX_ITER) -> float:
    """A root of ``f`` in [a, b], where f(a) and f(b) differ in sign (as ``scipy.optimize.brentq``).

    Parameters
    ----------
    f : callable float -> float
    a, b : float
        The bracket.
    xtol, rtol : float
        The root is returned when the bracket around it is within
        ``xtol + rtol |x|`` (rtol at least 4 eps, as scipy requires).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        f(a) and f(b) of the same sign, or a tolerance below what float64 resolves.
    RuntimeError
        No convergence in ``maxiter`` iterations.
    """
    if rtol < 4 * EPS:
        raise ValueError(f"rtol too small ({rtol:g} < {4 * EPS:g})")
    if not xtol > 0:
        raise ValueError(f"xtol must be positive, got {xtol!r}")
    fa, fb = float(f(a)), float(f(b))
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if math.copysign(1.0, fa) == math.copysign(1.0, fb):
        raise ValueError("f(a) and f(b) must have different signs")
    c, fc = a, fa
    d = e = b - a
    for _ in range(maxiter):
        if math.copysign(1.0, fb) == math.copysign(1.0, fc):
            c, fc = a, fa                         # the sign change is between a and b again
            d = e = b - a
        if abs(fc) < abs(fb):                     # b is the best estimate, c the other side
            a, fa = b, fb
            b, fb = c, fc
            c, fc = a, fa
        tol = 0.5 * (xtol + rtol * abs(b))
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:                            # secant
                p, q = 2.0 * m * s, 1.0 - s
            else:                                 # inverse quadratic interpolation
                q, r = fa / fc, fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            p = abs(p)
            if 2.0 * p < 3.0 * m * q - abs(tol * q) and p < abs(0.5 * e * q):
                e, d = d, p / q                   # the interpolation step is accepted
            else:
                d = e = m                         # bisection
        else:
            d = e = m                             # bisection
        a, fa = b, fb
        b += d if abs(d) > tol else math.copysign(tol, m)
        fb = float(f(b))
    raise RuntimeError(f"brentq: no convergence in {maxiter} iterations (bracket [{b:.17g}, {c:.17g}])")


#: Armijo constant of :func:`newton_system`'s line search: a step is accepted when the residual's
#: 2-norm falls by at least this fraction of the step length times the norm (Dennis & Schnabel A6.3.1).
ARMIJO = 1e-4
#: Halvings of a Newton step before the line search gives up.
MAX_HALVINGS = 40


class SystemRoot(NamedTuple):
    """What :func:`newton_system` returns.

    Attributes
    ----------
    x : ndarray, shape (n,)
        The last iterate (the root when ``converged``).
    residual : float
        2-norm of f(x) (inf when f is not finite at the start).
    converged : bool
        The last step was below ``xtol`` (relative) or f(x) fell to ``ftol``.
    iterations : int
        Newton steps taken.
    evaluations : int
        Calls of f (the difference Jacobian's included).
    """

    x: np.ndarray
    residual: float
    converged: bool
    iterations: int
    evaluations: int


def newton_system(f: Callable[[np.ndarray], "np.ndarray | list[float]"], x0, xtol: float = 1e-14,
                  ftol: float = 0.0, maxiter: int = 100) -> SystemRoot:
    """A root of a small square system f(x) = 0 by Newton's method with a line search.

    The Jacobian (n, n) is formed by forward differences (step sqrt(eps)
    max(|x_j|, 1) in unknown j, n more calls of f per iteration); each Newton
    step is halved until the 2-norm of f falls by the Armijo fraction.  For a
    square system whose root is regular this converges to the root that
    ``scipy.optimize.least_squares`` (Levenberg-Marquardt) finds from the same
    start, quadratically once near it.

    Parameters
    ----------
    f : callable (n,) -> (n,)
        The residual; non-finite values are treated as a step too far.
    x0 : array_like, shape (n,)
        The start.
    xtol : float
        Converged once a Newton step dx satisfies ``|dx| <= xtol (xtol + |x|)``
        (2-norms, as ``least_squares``); that last step is taken when it does
        not increase the residual.
    ftol : float
        Converged once ``|f(x)| <= ftol`` (2-norm; 0: only an exact root).
    maxiter : int
        Newton steps before giving up.

    Returns
    -------
    SystemRoot
        Not converged when f is not finite at x0, the Jacobian is singular or
        not finite, the line search fails (at the round-off floor of f, or far
        from a root) or ``maxiter`` is reached; ``residual`` tells how close.
    """
    x = np.array(x0, dtype=float)
    n = x.size
    fx = np.asarray(f(x), dtype=float)
    evaluations = 1
    norm = float(np.linalg.norm(fx)) if np.all(np.isfinite(fx)) else math.inf

    def result(converged: bool, iterations: int) -> SystemRoot:
        return SystemRoot(x, norm, converged, iterations, evaluations)

    if not math.isfinite(norm):
        return result(False, 0)
    if fx.shape != (n,):
        raise ValueError(f"f: expected a residual of shape ({n},) (a square system), got {fx.shape}")
    for iteration in range(1, maxiter + 1):
        if norm <= ftol:
            return result(True, iteration - 1)
        jac = np.empty((n, n))
        for j in range(n):
            h = math.sqrt(EPS) * max(abs(x[j]), 1.0)
            xh = x.copy()
            xh[j] += h
            jac[:, j] = (np.asarray(f(xh), dtype=float) - fx) / (xh[j] - x[j])
        evaluations += n
        if not np.all(np.isfinite(jac)):
            return result(False, iteration - 1)
        try:
            dx = np.linalg.solve(jac, -fx)
        except np.linalg.LinAlgError:
            return result(False, iteration - 1)
        if not np.all(np.isfinite(dx)):
            return result(False, iteration - 1)
        small = float(np.linalg.norm(dx)) <= xtol * (xtol + float(np.linalg.norm(x)))
        t = 1.0
        for _ in range(MAX_HALVINGS + 1):
            x_try = x + t * dx
            f_try = np.asarray(f(x_try), dtype=float)
            evaluations += 1
            norm_try = float(np.linalg.norm(f_try)) if np.all(np.isfinite(f_try)) else math.inf
            if norm_try <= (1.0 - ARMIJO * t) * norm or (small and norm_try <= norm):
                break
            if small:       # a step at round-off that does not help: x is the root to xtol
                return result(True, iteration - 1)
            t *= 0.5
        else:
            return result(False, iteration - 1)   # no descent along the Newton step
        x, fx, norm = x_try, f_try, norm_try
        if small:
            return result(True, iteration)
    return result(norm <= ftol, maxiter)
