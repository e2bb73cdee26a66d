"""Detection and location of bifurcations and folds along a branch of :mod:`solvers.continuation`.

Input: two accepted :class:`~.results.BranchPoint` s pa, pb (U (n,), lam, the
tangent (n + 1,), the determinant sign or the eigenvalue nearest 0) and the
test ("det" or "eig").  Output: whether the bifurcation test changed sign
between them (:func:`bifurcation_crossed`) and whether a located zero is one
(:func:`bifurcation_genuine`); an :class:`~.results.Event` located on the
segment between them by regula falsi on re-corrected points
(:func:`locate_on_segment`); and the points at requested values of lam
between them (:func:`target_points`).
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .correctors import newton_arclength, newton_fixed, tangent
from .linalg import bordered_matrix, lu_det_sign, nearest_eigenvalue, sparse_lu
from .results import BranchPoint, Event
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
    the bracket), so |error| <= the reported width.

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
        if kind == "fold":
            tau = tangent(system, r.U, r.lam, metric, c=ta, lu=r.lu)
            val = tau[n] / metric.dot(ta, tau)
        elif test == "eig":
            val = nearest_eigenvalue(system.jacobian(r.U, r.lam)).real
        else:
            sgn, ld = lu_det_sign(r.lu)
            val = sgn * _ratio(ld, ref)
        X_of[sig], g_of[sig] = np.concatenate([r.U, [r.lam]]), val
        return val, X_of[sig]

    if kind == "fold":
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
        if kind == "fold":
            return fold_estimate(lo, hi)[1] <= lam_tol
        return abs(lam_at(lo) - lam_at(hi)) <= lam_tol

    bracket = [0.0, sigma_b]
    try:
        x, _, lo, hi, its, ok = _illinois(solve_at, 0.0, sigma_b, ga, gb, done, on_bracket=bracket)
    except _LocateFailed:
        # the corrector failed at a trial point: report the last bracket, unconverged
        lo, hi = sorted(bracket)
        its, ok = len(X_of) - 2, False
        x = lo if kind == "fold" else min(bracket, key=lambda e: abs(g_of[e]))
    if kind == "fold":
        lam_ev, width, near = fold_estimate(lo, hi)
        X = X_of[near]
        x = near
    else:
        X, width = X_of[x], abs(lam_at(lo) - lam_at(hi))
        lam_ev = X[n]
    ok = ok and width <= lam_tol    # a bracket collapsed in sigma but not in lam: round-off limited
    return Event(kind, float(lam_ev), X[:n].copy(), float(width), pa.s + abs(x), index,
                 None if ta is None else ta.copy(), ok, its)


#: test="eig": a sign change of Re mu is taken for a zero of mu only if the linear
#: interpolant of mu between the two points passes within EIG_PASS_FRACTION of the
#: larger |mu| from 0.  A pair mu = a +- ib crossing 0 (a, b both ~ lam - lam_c)
#: interpolates to ~0; a pair crossing the imaginary axis at +-i omega (J regular) or
#: a change of which eigenvalue is nearest interpolates to |mu*| ~ |mu|.
EIG_PASS_FRACTION = 0.25
#: ... and, once located, only if |mu| there is below EIG_ZERO_FRACTION of the larger
#: end value (a located simple zero gives |mu| ~ slope * lam_tol, far below).
EIG_ZERO_FRACTION = 1e-4


def bifurcation_crossed(pa: BranchPoint, pb: BranchPoint, test: str) -> bool:
    """The bifurcation test changed sign from pa to pb."""
    if test == "eig":
        if not pa.eig.real * pb.eig.real < 0:
            return False
        t = pa.eig.real / (pa.eig.real - pb.eig.real)
        passing = abs(pa.eig + t * (pb.eig - pa.eig))
        return passing <= EIG_PASS_FRACTION * max(abs(pa.eig), abs(pb.eig))
    return bool(pa.det_sign and pb.det_sign and pa.det_sign != pb.det_sign)


def bifurcation_genuine(event: Event, system: System, pa: BranchPoint, pb: BranchPoint, test: str) -> bool:
    """test="eig": J's eigenvalue nearest 0 is (nearly) 0 at the located point."""
    if test != "eig":
        return True
    mu = nearest_eigenvalue(system.jacobian(event.U, event.lam))
    return abs(mu) <= EIG_ZERO_FRACTION * max(abs(pa.eig), abs(pb.eig))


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
