"""Root loci and stability thresholds of :mod:`solvers.modes`.

Input: a callable value -> :class:`~.discretisation.LinearProblem` (the static
state may follow the parameter) and parameter values (P,) or a bracket [a, b].
Output: a :class:`TraceResult` (eigenvalues (P, k), verdicts (P,)); a located
:class:`Threshold` (brentq on the smooth :func:`growth_function`, or bisection
on the verdict at a coalescence); all thresholds along a trace
(:func:`find_thresholds`).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, Sequence

import numpy as np
from scipy import optimize

from .discretisation import LinearProblem
from .eigen import GROWTH_RTOL, REAL_RTOL, classify, solve_modes


@dataclasses.dataclass(frozen=True)
class TraceResult:
    """Eigenvalues against a parameter.

    Attributes
    ----------
    values : ndarray, shape (P,)
        The parameter values (units of the parameter).
    eigenvalues : ndarray, shape (P, k) complex
        At each value, the k eigenvalues nearest σ (sorted as in ModesResult).
    verdicts : tuple of str, length P
    """

    values: np.ndarray
    eigenvalues: np.ndarray
    verdicts: tuple

    def growth(self, kind: str = "any") -> np.ndarray:
        """:func:`growth_function` at every value, shape (P,)."""
        return np.array([growth_function(lam, kind) for lam in self.eigenvalues])


def vary_parameter(problem: LinearProblem, name: str) -> Callable[[float], LinearProblem]:
    """value -> the problem with parameter ``name`` set to value on every segment (static state unchanged).

    When the static state depends on the parameter (c changes the effective
    tension, II.91), write the callable yourself instead.
    """
    def at(value: float) -> LinearProblem:
        segs = [dataclasses.replace(seg, params={**seg.params, name: value}) for seg in problem.segments]
        return dataclasses.replace(problem, segments=segs)
    return at


def trace(problem_at: Callable[[float], LinearProblem], values: Sequence[float], n: int = 32, k: int = 10,
          sigma: complex = 0.0, method: str = "shift-invert") -> TraceResult:
    """Root loci: the k eigenvalues nearest σ of ``problem_at(v)`` for v in ``values``.

    Parameters
    ----------
    problem_at : callable float -> LinearProblem
        E.g. :func:`vary_parameter`, or a function that also rebuilds the static state.
    values : sequence of float, shape (P,)
    n, k, sigma, method
        As for :func:`solve_modes`.
    """
    values = np.asarray(values, dtype=float)
    lams, verdicts = [], []
    for v in values:
        res = solve_modes(problem_at(float(v)), n=n, k=k, sigma=sigma, method=method)
        lams.append(res.eigenvalues)
        verdicts.append(res.stability.verdict)
    return TraceResult(values=values, eigenvalues=np.array(lams), verdicts=tuple(verdicts))


def growth_function(eigenvalues: np.ndarray, kind: str = "any", near: complex | None = None) -> float:
    """A continuous function of the parameter whose sign change marks the threshold.

    * ``"flutter"``: max Re λ over the complex eigenvalues (|Im λ| > REAL_RTOL |λ|);
      with ``near``, Re λ of the eigenvalue nearest ``near`` instead — the growth of
      one branch, which changes sign where that branch crosses even while another
      branch is already growing (max Re λ would not).
    * ``"divergence"``: −|λ0|² while the eigenvalue nearest 0, λ0, is (nearer)
      imaginary, and +λ_r·|λ_r| when it is real, λ_r the real eigenvalue of
      largest Re λ near 0.  For the ± pairs of a conservative or gyroscopic
      system this is λ0², which is smooth and passes through 0 linearly at
      divergence (−ω² before, +α² after), better for a secant than Re λ ~ √(p − p_c).
    * ``"any"``: max Re λ.

    Returns
    -------
    float
        [1/s] for "flutter" and "any", [1/s²] for "divergence".
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    real = np.abs(lam.imag) <= REAL_RTOL * np.abs(lam)
    if kind == "any":
        return float(lam.real.max())
    if kind == "flutter":
        if near is not None:
            return float(lam[int(np.argmin(np.abs(lam - near)))].real)
        return float(lam.real[~real].max()) if (~real).any() else -math.inf
    if kind == "divergence":
        i = int(np.argmin(np.abs(lam)))
        if abs(lam[i].imag) > abs(lam[i].real):
            return -float(abs(lam[i]) ** 2)
        near_zero = real & (np.abs(lam) <= 2.0 * abs(lam[i]) + 1e-300)
        lr = float(lam.real[near_zero].max())
        return lr * abs(lr)
    raise ValueError(f"kind {kind!r}: expected 'flutter', 'divergence' or 'any'")


@dataclasses.dataclass(frozen=True)
class Threshold:
    """A located stability threshold.

    Attributes
    ----------
    value : float
        The parameter at the threshold.
    bracket : (float, float)
        Final bracket; |value − true threshold of the discretisation| ≤ its width.
    kind : str
    eigenvalue : complex
        The critical eigenvalue at ``value`` (ω = Im λ at flutter onset).
    evaluations : int
        Eigen-solves spent.
    method : str
        "brentq" (on the growth function) or "bisection" (on the verdict).
    """

    value: float
    bracket: tuple
    kind: str
    eigenvalue: complex
    evaluations: int
    method: str


def threshold(problem_at: Callable[[float], LinearProblem], a: float, b: float, kind: str = "flutter",
              xtol: float = 1e-10, n: int = 32, k: int = 10, sigma: complex = 0.0,
              near: complex | None = None) -> Threshold:
    """Locate the stability threshold between parameter values a and b.

    The growth function g (:func:`growth_function`) must change sign on [a, b].
    If it does so by more than the noise of a neutral spectrum (|g| > GROWTH_RTOL
    scale at both ends) Brent's method finds its root to ``xtol``; if one end is
    neutral (a conservative system before a coalescence flutter, where g ≈ 0 and
    then grows like √(p − p_c)), bisection on the verdict (unstable or not) is
    used, also to ``xtol``.

    Parameters
    ----------
    problem_at : callable float -> LinearProblem
    a, b : float
        Bracket (any order).
    kind : {"flutter", "divergence"}
    xtol : float
        Absolute tolerance on the parameter.
    n, k, sigma
        As for :func:`solve_modes`.
    near : complex, optional
        Follow the branch nearest this λ (flutter only, see :func:`growth_function`);
        the branch must stay the nearest over [a, b] (a narrow bracket).

    Returns
    -------
    Threshold
    """
    if kind not in ("flutter", "divergence"):
        raise ValueError(f"kind {kind!r}: expected 'flutter' or 'divergence'")
    count = [0]
    cache = {}

    def eig(v):
        v = float(v)
        if v not in cache:  # brentq's last iterate is usually the root: reuse it
            count[0] += 1
            cache[v] = solve_modes(problem_at(v), n=n, k=k, sigma=sigma).eigenvalues
        return cache[v]

    def g(v):
        return growth_function(eig(v), kind, near)

    la_, lb_ = eig(a), eig(b)
    ga, gb = growth_function(la_, kind, near), growth_function(lb_, kind, near)
    scale_a = GROWTH_RTOL * np.abs(la_).max() * (np.abs(la_).max() if kind == "divergence" else 1.0)
    scale_b = GROWTH_RTOL * np.abs(lb_).max() * (np.abs(lb_).max() if kind == "divergence" else 1.0)
    if ga * gb < 0 and abs(ga) > scale_a and abs(gb) > scale_b:
        root = optimize.brentq(g, a, b, xtol=xtol, rtol=4 * np.finfo(float).eps)
        method = "brentq"
        lo, hi = root - xtol, root + xtol
    else:
        def unstable(lam):
            return classify(lam).verdict == kind
        if near is not None:
            raise ValueError(f"threshold: the branch near {near} does not change the sign of its growth "
                             f"between {a} and {b} ({ga:.3g}, {gb:.3g})")
        ua, ub = unstable(la_), unstable(lb_)
        if ua == ub:
            raise ValueError(f"threshold: no change of stability between {a} and {b} (growth {ga:.3g}, {gb:.3g})")
        lo, hi = (a, b) if not ua else (b, a)
        while abs(hi - lo) > xtol:
            mid = 0.5 * (lo + hi)
            if unstable(eig(mid)):
                hi = mid
            else:
                lo = mid
        root = 0.5 * (lo + hi)
        method = "bisection"
    lam = eig(root)
    if kind == "divergence":
        crit = lam[int(np.argmin(np.abs(lam)))]
    elif near is not None:
        crit = lam[int(np.argmin(np.abs(lam - near)))]
    else:
        cx = np.abs(lam.imag) > REAL_RTOL * np.abs(lam)
        cand = np.where(cx, lam.real, -np.inf)
        crit = lam[int(np.argmax(cand))]
    return Threshold(value=float(root), bracket=(float(min(lo, hi)), float(max(lo, hi))), kind=kind,
                     eigenvalue=complex(crit), evaluations=count[0], method=method)


def find_thresholds(tr: TraceResult, problem_at: Callable[[float], LinearProblem], kind: str = "flutter",
                    xtol: float = 1e-10, n: int = 32, k: int = 10, sigma: complex = 0.0) -> list[Threshold]:
    """Every threshold of ``kind`` between consecutive values of a trace, located by :func:`threshold`.

    A change of verdict to or from ``kind`` between two trace points brackets a
    threshold; several (a loss, a regain and a loss of stability in the S-shaped
    parts of a stability curve) are all returned, sorted by value.  Two thresholds
    between the same pair of points are not seen: the trace must be finer than
    the narrowest stability window sought.
    """
    out = []
    is_kind = [v == kind for v in tr.verdicts]
    for i in range(len(tr.values) - 1):
        if is_kind[i] != is_kind[i + 1]:
            out.append(threshold(problem_at, tr.values[i], tr.values[i + 1], kind=kind, xtol=xtol,
                                 n=n, k=k, sigma=sigma))
    return out
