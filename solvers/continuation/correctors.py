"""Newton correctors and the branch tangent of :mod:`solvers.continuation`.

Input: a :class:`~.systems.System`, a predictor U (n,) at fixed lam
(:func:`newton_fixed`) or X = (U, lam) (n + 1,) with the hyperplane it must
stay on (:func:`newton_arclength`), and the :class:`~.systems.Metric`.
Output: a :class:`Correction` -- the corrected U (n,) and lam, the iterations,
whether it converged, and the LU at the converged point (of J, or of the
bordered matrix) for the determinant test and the tangent.  :func:`tangent`:
the unit tangent (n + 1,) of the branch at a point.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .linalg import bordered_matrix, sparse_lu
from .systems import Metric, System


@dataclasses.dataclass
class Correction:
    """What a corrector returns.

    Attributes
    ----------
    U : ndarray, shape (n,)
    lam : float
    iterations : int
    converged : bool
    lu : SuperLU or None
        At a converged point: the LU of J (:func:`newton_fixed`) or of the
        bordered matrix (:func:`newton_arclength`) there.
    """

    U: np.ndarray
    lam: float
    iterations: int
    converged: bool
    lu: object = None


#: Newton also stops, converged, when the step has stopped contracting (it is no more than
#: halved by an iteration) while below STALL_FACTOR * tol: near a singular point the
#: step is then round-off, eps * cond(J), along the near-null vector, and cannot reach
#: tol; away from singular points quadratic convergence passes tol first.
STALL_FACTOR = 1e4


def _converged(step: float, previous: float, tol: float) -> bool:
    """Newton's stopping rule: step <= tol, or stalled below STALL_FACTOR * tol."""
    return step <= tol or (step <= STALL_FACTOR * tol and step > 0.5 * previous)


#: A residual with every row below ROUNDOFF_FACTOR * eps * (|J| max(|U|, scale))_row
#: is at round-off: Newton stops there without taking the step.  Near a singular J
#: that step would be round-off divided by the small singular value, a jump along the
#: near-null vector (onto the other branch near a bifurcation) rather than a
#: correction.  64 eps covers the few roundings of a residual row; row by row, with
#: the unknowns' typical sizes as a floor, so that each row is judged on the size of
#: its own terms (curvature rows beside tension rows; states that are zero).
ROUNDOFF_FACTOR = 64.0


def _at_roundoff(F: np.ndarray, J, U: np.ndarray, scale: np.ndarray) -> bool:
    """|F_i| <= ROUNDOFF_FACTOR * eps * (|J| @ max(|U|, scale))_i for every row i."""
    size = abs(J) @ np.maximum(np.abs(U), scale)
    return bool(np.all(np.abs(F) <= ROUNDOFF_FACTOR * np.finfo(float).eps * size))


def _border_at_roundoff(g: float, wc: np.ndarray, X: np.ndarray, rhs: float, scale: np.ndarray,
                        lam_scale: float) -> bool:
    """|g| <= ROUNDOFF_FACTOR * eps * (sum_i |W c|_i max(|X_i|, scale_i) + |rhs|): the hyperplane's
    residual g = <c, X - X0>_W - rhs at round-off.  Judged, like a row of F, on the size of X
    itself, not of X - X0: X carries its rounding, eps |X_i| per component (a predictor
    interpolated between two points, or a Newton update), and that enters g whole however
    short the step; near a bifurcation a step from such a point would be that round-off over
    the bordered matrix's small singular value, a jump rather than a correction."""
    size = float(np.abs(wc) @ np.maximum(np.abs(X), np.concatenate([scale, [lam_scale]]))) + abs(rhs)
    return abs(g) <= ROUNDOFF_FACTOR * np.finfo(float).eps * size


def newton_fixed(system: System, U0: np.ndarray, lam: float, metric: Metric, tol: float = 1e-10,
                 max_iter: int = 12) -> Correction:
    """Newton at fixed lam: J dU = -F until max|dU|/scale <= tol (see :func:`_converged`).

    Returns the LU of J at the converged point (for the det-sign test).
    """
    U = np.array(U0, dtype=float)
    n = U.size
    inv_scale = np.sqrt(metric.w[:n] * n)
    scale = 1.0 / inv_scale
    previous = math.inf
    for it in range(1, max_iter + 1):
        F = np.asarray(system.residual(U, lam), dtype=float)
        if not np.all(np.isfinite(F)):
            return Correction(U, lam, it, False)
        J = system.jacobian(U, lam)
        lu = sparse_lu(J)
        if _at_roundoff(F, J, U, scale):
            return Correction(U, lam, it - 1, True, lu)
        dU = lu.solve(-F)
        if not np.all(np.isfinite(dU)):
            return Correction(U, lam, it, False)
        U = U + dU
        step = float(np.max(np.abs(dU) * inv_scale))
        if _converged(step, previous, tol):
            return Correction(U, lam, it, True, sparse_lu(system.jacobian(U, lam)))
        previous = step
    return Correction(U, lam, max_iter, False)


def newton_arclength(system: System, X0: np.ndarray, c: np.ndarray, rhs: float, Xp: np.ndarray, metric: Metric,
                     tol: float = 1e-10, max_iter: int = 12) -> Correction:
    """Solve F(U, lam) = 0, <c, X - X0>_W = rhs from the predictor Xp.

    Parameters
    ----------
    X0 : (n + 1,)
        Anchor of the hyperplane.
    c : (n + 1,)
        Its normal (a unit tangent, in the metric).
    rhs : float
        The step along c.
    Xp : (n + 1,)
        Predictor.

    Returns the LU of the bordered matrix [[J, F_lam], [W c]] at the converged point.
    """
    X = np.array(Xp, dtype=float)
    n = X.size - 1
    wc = metric.w * c
    scale = 1.0 / np.sqrt(metric.w[:n] * n)
    lam_scale = 1.0 / math.sqrt(metric.w[n])
    previous = math.inf
    for it in range(1, max_iter + 1):
        U, lam = X[:n], X[n]
        F = np.asarray(system.residual(U, lam), dtype=float)
        if not np.all(np.isfinite(F)):
            return Correction(U, lam, it, False)
        g = metric.dot(c, X - X0) - rhs
        J, Fl = system.jacobian(U, lam), system.f_lambda(U, lam)
        lu = sparse_lu(bordered_matrix(J, Fl, wc))
        if _at_roundoff(F, J, U, scale) and _border_at_roundoff(g, wc, X, rhs, scale, lam_scale):
            return Correction(U, lam, it - 1, True, lu)
        dX = lu.solve(-np.concatenate([F, [g]]))
        if not np.all(np.isfinite(dX)):
            return Correction(U, lam, it, False)
        X = X + dX
        step = metric.max_step(dX)
        if _converged(step, previous, tol):
            U, lam = X[:n], X[n]
            lu = sparse_lu(bordered_matrix(system.jacobian(U, lam), system.f_lambda(U, lam), wc))
            return Correction(U, lam, it, True, lu)
        previous = step
    return Correction(X[:n], X[n], max_iter, False)


def tangent(system: System, U: np.ndarray, lam: float, metric: Metric, c: np.ndarray | None = None,
            lu=None, direction: float = 1.0) -> np.ndarray:
    """Unit tangent (n + 1,) of the branch through (U, lam).

    With ``c`` (the previous tangent): solves [[J, F_lam], [W c]] tau = e_{n+1}, so
    <c, tau>_W > 0 (orientation kept).  Without: tau = (-J^{-1} F_lam, 1), signed
    by ``direction`` (+1: lam increasing).  ``lu`` may be the factorisation of the
    bordered matrix already built by the corrector.
    """
    n = U.size
    if c is None:
        luJ = sparse_lu(system.jacobian(U, lam))
        t = np.concatenate([luJ.solve(-system.f_lambda(U, lam)), [1.0]]) * np.sign(direction or 1.0)
    else:
        if lu is None:
            lu = sparse_lu(bordered_matrix(system.jacobian(U, lam), system.f_lambda(U, lam), metric.w * c))
        e = np.zeros(n + 1)
        e[n] = 1.0
        t = lu.solve(e)
    return metric.unit(t)
