"""A bracketed scalar root: Brent's method, for the solve path's closed-form guesses.

``scipy.optimize.brentq`` is the same algorithm; it is not used here because
importing ``scipy.optimize`` (its linear programming, global optimisers and
their imports of ``scipy.fft`` and ``scipy.special``) costs 0.2-0.3 s, a
fifth to a quarter of the whole ``riser solve`` process, for a catenary guess
that needs one scalar root.  The tests compare :func:`brentq` with scipy's.

Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4; the
form of Forsythe, Malcolm & Moler, *Computer Methods for Mathematical
Computations* (1977), ``zeroin``: inverse quadratic interpolation or the
secant step when it stays well inside the bracket and shrinks fast enough,
bisection otherwise, so that the bracket always holds a sign change and the
step count is at most about the square of bisection's.
"""
from __future__ import annotations

import math
from typing import Callable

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
