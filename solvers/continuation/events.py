"""Detection, location and confirmation of bifurcations and folds along a branch of :mod:`solvers.continuation`.

Input: two accepted :class:`~.results.BranchPoint` s pa, pb (U (n,), lam, the
tangent (n + 1,), the determinant sign or the eigenvalue nearest 0) and the
test ("det" or "eig").  Output: whether the bifurcation test changed sign
between them (:func:`bifurcation_crossed`); an :class:`~.results.Event` located
on the segment between them by regula falsi on re-corrected points
(:func:`locate_on_segment`); the same event confirmed as a bifurcation or
relabelled an unconfirmed sign change, with the reason (:func:`confirm_bifurcation`);
and the points at requested values of lam between them (:func:`target_points`).

Why a sign change needs confirming: the test's sign is compared at two accepted
points, which are assumed to lie on one branch.  A step can land on another,
nearby branch instead -- across the small gap of a slightly imperfect
bifurcation, where the branch folds back just before the crossing (a pitchfork
whose symmetry the mesh breaks) -- and the sign then differs with no zero of the
test in between on either branch.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from .correctors import newton_arclength, newton_fixed, tangent
from .linalg import bordered_matrix, lu_det_sign, nearest_eigenvalue, sparse_lu
from .results import BIFURCATION, FOLD, UNCONFIRMED, BranchPoint, Event
from .systems import System


def _illinois(g, a: float, b: float, ga: float, gb: float, done: Callable[[float, float], bool],
              max_iter: int = 60, on_bracket: list | None = None):
    """Root of g on [a, b] (ga * gb < 0) by the Illinois variant of regula falsi.

    ``g(x)`` returns (value, payload); returns (x, payload, lo, hi, iterations, converged),
    [lo, hi] the final bracket.  ``on_bracket``, a list of two, is kept equal to the
    current bracket (so that a caller can recover it if g raises).
    """
    payload, side = None, 0
    x = a
    for it in range(1, max_iter + 1):
        x = (a * gb - b * ga) / (gb - ga)
        if not (min(a, b) < x < max(a, b)):
            x = 0.5 * (a + b)
        gx, payload = g(x)
        if gx == 0.0:
            return x, payload, x, x, it, True
        if gx * gb < 0:
            a, ga = b, gb
            b, gb = x, gx
            side = 0
        else:
            b, gb = x, gx
            ga *= 0.5 if side == 1 else 1.0   # Illinois: halve the stale end
            side = 1
        if on_bracket is not None:
            on_bracket[:] = [a, b]
        if done(a, b):
            return x, payload, min(a, b), max(a, b), it, True
    return x, payload, min(a, b), max(a, b), max_iter, False


class _LocateFailed(RuntimeError):
    """The corrector did not converge at a trial point of the location."""


def _ratio(logdet: float, ref: float) -> float:
    """|det| / |det_ref| from log-determinants, clipped to avoid overflow."""
    return math.exp(min(logdet - ref, 700.0))


def locate_on_segment(system, metric, pa: BranchPoint, pb: BranchPoint, kind: str, index: int,
                      sigma_b: float, tol: float, lam_tol: float, natural: bool, test: str = "det") -> Event:
    """Locate a bifurcation (det sign) or a fold (dlam/ds sign) between pa and pb.

    sigma is the step from pa along pa's tangent (arclength method) or in lam
    (natural method); sigma_b is the step that led to pb.  Every trial point is a
    corrected point of the branch; the Illinois iteration keeps a bracket.

    Bifurcation: g = det / det_a (smooth, from the LU log-determinants; with
    test="eig", g = Re of J's eigenvalue nearest 0), stop when the bracket is
    narrower than lam_tol in lam; the event's lam is the last trial point (inside
    the bracket), so |error| <= the reported width.  The event carries
    ``zero_ratio``, |g| there over the larger |g| of the segment's ends (|mu| for
    test="eig"), for :func:`confirm_bifurcation`; when the corrector fails at a
    trial point or the bracket does not narrow in lam, ``reason`` says so.

    Fold: g = dlam/dsigma = tau_lam / <tau_a, tau>_W.  Near the fold
    lam(sigma) = lam* - kappa (sigma - sigma*)^2 / 2, so an end e of the bracket lies
    |g_e (sigma_e - sigma*)| / 2 below (or above) lam*, with sigma* the root of the
    linear interpolant of g.  Stop when both ends are within lam_tol of lam* by this
    estimate; report lam* = lam_e + g_e (sigma* - sigma_e) / 2 from the nearer end and,
    as the tolerance, the larger of the two end distances (the error of lam* itself
    is of higher order).
    """
    n = pa.U.size
    Xa = np.concatenate([pa.U, [pa.lam]])
    Xb = np.concatenate([pb.U, [pb.lam]])
    ta = pa.tangent
    X_of, g_of = {0.0: Xa, sigma_b: Xb}, {}
    size_of = {}            # |test| at each point: |g|, or |mu| for test="eig" (the zero check)
    ref = pa.logdet

    def solve_at(sig):
        """Corrected point at parameter sig of the segment and its test value g."""
        t = sig / sigma_b
        if natural:
            r = newton_fixed(system, (1 - t) * pa.U + t * pb.U, pa.lam + sig, metric, tol)
        else:
            r = newton_arclength(system, Xa, ta, sig, (1 - t) * Xa + t * Xb, metric, tol)
        if not r.converged:
            raise _LocateFailed(sig)
        if kind == FOLD:
            tau = tangent(system, r.U, r.lam, metric, c=ta, lu=r.lu)
            val = tau[n] / metric.dot(ta, tau)
        elif test == "eig":
            mu = nearest_eigenvalue(system.jacobian(r.U, r.lam))
            val, size_of[sig] = mu.real, abs(mu)
        else:
            sgn, ld = lu_det_sign(r.lu)
            val = sgn * _ratio(ld, ref)
        X_of[sig], g_of[sig] = np.concatenate([r.U, [r.lam]]), val
        size_of.setdefault(sig, abs(val))
        return val, X_of[sig]

    if kind == FOLD:
        ga, gb = ta[n], pb.tangent[n] / metric.dot(ta, pb.tangent)
    elif test == "eig":
        ga, gb = pa.eig_real, pb.eig_real
    elif natural:
        ga, gb = float(pa.det_sign), pb.det_sign * _ratio(pb.logdet, ref)
    else:
        # det of the bordered matrix with the segment's own border row W tau_a at both ends,
        # so that g is one smooth function of sigma on [0, sigma_b].
        sa, ref = lu_det_sign(sparse_lu(bordered_matrix(system.jacobian(pa.U, pa.lam),
                                                        system.f_lambda(pa.U, pa.lam), metric.w * ta)))
        ga, gb = float(sa), pb.det_sign * _ratio(pb.logdet, ref)
    g_of[0.0], g_of[sigma_b] = ga, gb
    size_of[0.0], size_of[sigma_b] = (abs(pa.eig), abs(pb.eig)) if test == "eig" else (abs(ga), abs(gb))
    lam_at = lambda sig: X_of[sig][n]

    def fold_estimate(lo, hi):
        """(lam*, distance of the farther end from lam*, the nearer end)."""
        g_lo, g_hi = g_of[lo], g_of[hi]
        star = lo + g_lo * (hi - lo) / (g_lo - g_hi) if g_lo != g_hi else 0.5 * (lo + hi)
        drops = [abs(g_of[e] * (e - star)) / 2 for e in (lo, hi)]
        near = lo if abs(lo - star) <= abs(hi - star) else hi
        return lam_at(near) + g_of[near] * (star - near) / 2, max(drops), near

    def done(lo, hi):
        if abs(hi - lo) <= 1e-15 * max(abs(sigma_b), 1.0):
            return True
        if kind == FOLD:
            return fold_estimate(lo, hi)[1] <= lam_tol
        return abs(lam_at(lo) - lam_at(hi)) <= lam_tol

    bracket = [0.0, sigma_b]
    reason = ""
    try:
        x, _, lo, hi, its, ok = _illinois(solve_at, 0.0, sigma_b, ga, gb, done, on_bracket=bracket)
    except _LocateFailed as failed:
        # the corrector failed at a trial point: report the last bracket, unconverged
        lo, hi = sorted(bracket)
        its, ok = len(X_of) - 2, False
        x = lo if kind == FOLD else min(bracket, key=lambda e: abs(g_of[e]))
        trial = float(failed.args[0])
        guess = pa.lam + trial if natural else pa.lam + (pb.lam - pa.lam) * trial / sigma_b
        reason = f"the corrector did not converge at a trial point (lam ~ {guess:.10g})"
    if kind == FOLD:
        lam_ev, width, near = fold_estimate(lo, hi)
        X = X_of[near]
        x = near
    else:
        X, width = X_of[x], abs(lam_at(lo) - lam_at(hi))
        lam_ev = X[n]
    if ok and width > lam_tol:      # a bracket collapsed in sigma but not in lam: round-off limited
        ok, reason = False, f"the bracket collapsed in sigma but is {width:.2g} wide in lam"
    zero_ratio = size_of[x] / max(size_of[0.0], size_of[sigma_b]) if kind == BIFURCATION else math.nan
    return Event(kind, float(lam_ev), X[:n].copy(), float(width), pa.s + abs(x), index,
                 None if ta is None else ta.copy(), ok, its, reason=reason, zero_ratio=float(zero_ratio))


#: test="eig": a sign change of Re mu is taken for a zero of mu only if the linear
#: interpolant of mu between the two points passes within EIG_PASS_FRACTION of the
#: larger |mu| from 0.  A pair mu = a +- ib crossing 0 (a, b both ~ lam - lam_c)
#: interpolates to ~0; a pair crossing the imaginary axis at +-i omega (J regular) or
#: a change of which eigenvalue is nearest interpolates to |mu*| ~ |mu|.
EIG_PASS_FRACTION = 0.25
#: A located zero of the bifurcation test is confirmed only if, at the located point,
#: the test (|det(A)/det(A_a)|, or |mu| for test="eig") and the smallest singular values
#: of the two matrices of :func:`confirm_bifurcation` (by inverse iteration) are below
#: ZERO_FRACTION of their values at the segment's ends (at its start, for the singular
#: values).  A simple zero located to lam_tol vanishes linearly: the ratios are ~ lam_tol
#: / (the segment's span in lam), <= 1e-6 when lam_tol is 1e-6 of the span or less (1e-9
#: of the range against steps of ~1/20 of it in the scene layer), so 1e-4 leaves a margin
#: of 100.  A sign change without a zero (two points on different branches) leaves them O(1).
ZERO_FRACTION = 1e-4


def bifurcation_crossed(pa: BranchPoint, pb: BranchPoint, test: str) -> bool:
    """The bifurcation test changed sign from pa to pb."""
    if test == "eig":
        if not pa.eig.real * pb.eig.real < 0:
            return False
        t = pa.eig.real / (pa.eig.real - pb.eig.real)
        passing = abs(pa.eig + t * (pb.eig - pa.eig))
        return passing <= EIG_PASS_FRACTION * max(abs(pa.eig), abs(pb.eig))
    return bool(pa.det_sign and pb.det_sign and pa.det_sign != pb.det_sign)


#: Inverse iterations of :func:`smallest_singular`: each multiplies the unwanted
#: components by (sigma_min / sigma_2)^2, so 8 resolve a singular value 10 times below
#: the next one to 1e-16, and one at a located zero (1e-4 below or less) at once.
SINGULAR_ITERATIONS = 8


def smallest_singular(M, iterations: int = SINGULAR_ITERATIONS, seed: int = 0) -> tuple[float, np.ndarray]:
    """(||M v||_2, v): v (unit 2-norm) M's right singular vector of the smallest singular
    value, by inverse iteration on M^T M through M's LU (v <- M^-1 M^-T v), and its residual,
    that singular value.  Not inverse iteration on M itself: where M's zero eigenvalue is
    defective (its left and right null vectors orthogonal, as for the bordered matrix of
    :func:`confirm_bifurcation`'s second check) that alternates instead of converging.
    A matrix singular to working precision (the iterate overflows) gives (0.0, the last
    finite iterate)."""
    lu = sparse_lu(M)
    v = np.random.default_rng(seed).standard_normal(M.shape[0])
    v /= np.linalg.norm(v)
    for _ in range(iterations):
        w = lu.solve(lu.solve(v, trans="T"))
        if not np.all(np.isfinite(w)) or not np.linalg.norm(w) > 0:
            return 0.0, v
        v = w / np.linalg.norm(w)
    return float(np.linalg.norm(M @ v)), v


def _test_matrices(system: System, metric, U: np.ndarray, lam: float, border: np.ndarray | None):
    """(J, F_lam, the matrix of the test): the bordered [[J, F_lam], [W border]], or J (border None)."""
    J, Fl = system.jacobian(U, lam), system.f_lambda(U, lam)
    return J, Fl, (J if border is None else bordered_matrix(J, Fl, metric.w * border))


def confirm_bifurcation(event: Event, system: System, metric, pa: BranchPoint, natural: bool) -> Event:
    """The located ``event`` as a bifurcation if it is one, else relabelled an unconfirmed sign change.

    A bifurcation is confirmed when all of these hold (ratios: :data:`ZERO_FRACTION`):

    1. located: the bracket narrowed to lam_tol with every trial point corrected;
    2. a true zero: the test function there is ``zero_ratio`` <= ZERO_FRACTION of
       its larger end value (:func:`locate_on_segment`);
    3. a null vector: the test's matrix M there -- the bordered matrix
       [[J, F_lam], [W tau_a]] (arclength) or J (natural) -- has a singular vector d
       with ||M d|| <= ZERO_FRACTION of the smallest at pa (``null_ratio``);
    4. a second direction: with d (natural: (d, 0)) as the border instead,
       [[J, F_lam], [W d]] is singular too (``second_ratio``, the same reference).
       Then ker [J, F_lam] is two-dimensional: d and a direction across it, two
       branches.  At a fold of another branch seen through the segment's border
       (a step that jumped branches) M is singular only because tau_a is orthogonal
       to that branch's tangent, which is d itself: the second matrix is regular.

    Otherwise the event keeps its lam, bracket and ratios, with kind
    :data:`~.results.UNCONFIRMED` and ``reason`` saying which check failed and by
    how much.  Costs three LU factorisations and inverse iterations.
    """
    checks = {"zero_ratio": event.zero_ratio}
    border_a = None if natural else pa.tangent
    ref, _ = smallest_singular(_test_matrices(system, metric, pa.U, pa.lam, border_a)[2])
    J, Fl, M = _test_matrices(system, metric, event.U, event.lam, None if natural else event.tangent)
    null_res, d = smallest_singular(M)
    if natural:
        d = np.concatenate([d, [0.0]])
    second_res, _ = smallest_singular(bordered_matrix(J, Fl, metric.w * d / metric.norm(d)))
    tiny = np.finfo(float).tiny
    checks["null_ratio"] = null_res / max(ref, tiny)
    checks["second_ratio"] = second_res / max(ref, tiny)
    failed = []
    if not event.converged:
        failed.append("not located" + (f": {event.reason}" if event.reason else ""))
    if not checks["zero_ratio"] <= ZERO_FRACTION:
        failed.append(f"the test function is not zero there ({checks['zero_ratio']:.1e} of its value at the "
                      f"segment's ends)")
    if not checks["null_ratio"] <= ZERO_FRACTION:
        failed.append(f"the {'Jacobian' if natural else 'bordered matrix'} has no null vector there (smallest "
                      f"singular value {checks['null_ratio']:.1e} of that at the segment's start)")
    elif not checks["second_ratio"] <= ZERO_FRACTION:
        failed.append(f"no second direction of the branch there (the matrix bordered by its null vector has "
                      f"smallest singular value {checks['second_ratio']:.1e} of the reference)")
    kind, reason = (BIFURCATION, "") if not failed else (UNCONFIRMED, "; ".join(failed))
    return dataclasses.replace(event, kind=kind, reason=reason, **checks)


def target_points(system, metric, pa, pb, targets, tol, natural):
    """BranchPoints at exactly lam = t for the targets t between pa.lam and pb.lam (Newton at
    fixed t from the segment's linear interpolant)."""
    out = []
    lo, hi = sorted((pa.lam, pb.lam))
    for t in targets:
        if lo < t <= hi:
            frac = (t - pa.lam) / (pb.lam - pa.lam)
            U0 = (1 - frac) * pa.U + frac * pb.U
            r = newton_fixed(system, U0, t, metric, tol)
            if r.converged:
                out.append(BranchPoint(t, r.U, pa.s + frac * (pb.s - pa.s), iterations=r.iterations,
                                       observables=system.observe(r.U, t)))
    return out
