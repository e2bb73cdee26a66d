"""The drivers of :mod:`solvers.continuation`: natural-parameter and pseudo-arclength continuation, branch switching.

Input: a :class:`~.systems.System`, a start U0 (n,) at lam0, a first step and
the options (bounds, tolerances, the bifurcation test, targets).  Output: a
:class:`~.results.ContinuationResult` (:func:`continue_natural`,
:func:`continue_arclength`); :func:`switch_branch`: a point U (n,), lam and a
unit tangent (n + 1,) on the other branch through a located bifurcation.
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from .correctors import Correction, newton_arclength, newton_fixed, tangent
from .events import bifurcation_crossed, confirm_bifurcation, locate_on_segment, target_points
from .linalg import bordered_matrix, lu_det_sign, nearest_eigenvalue, null_vector, sparse_lu
from .results import BIFURCATION, FOLD, BranchPoint, ContinuationResult, ContinuationStatus, Event
from .systems import Metric, System


def _finish(points, events, targets, status: ContinuationStatus, extra: str = "") -> ContinuationResult:
    """The result of a run that stopped with ``status``: its message, then ``extra``."""
    message = status.message + (f": {extra}" if extra else "")
    return ContinuationResult(points, events, targets, status, message, status.success)


#: A step is rejected (and halved) when the corrector moved the point by more than
#: MAX_CORRECTION times the step from the predictor: the corrector then converged to
#: something far from the tangent line (across a fold, onto another branch).
MAX_CORRECTION = 0.5


def _acceptable(metric: Metric, ta: np.ndarray, tb: np.ndarray, Xp: np.ndarray, r, step: float,
                max_angle: float) -> bool:
    """The corrected point is near the predictor and the tangent turned by <= max_angle."""
    X = np.concatenate([r.U, [r.lam]])
    return (metric.norm(X - Xp) <= MAX_CORRECTION * step
            and metric.dot(ta, tb) >= math.cos(max_angle))


def _adapt(ds: float, iterations: int, n_opt: int, ds_min: float, ds_max: float) -> float:
    """Next step from the corrector's iteration count: ds * clip(n_opt / it, 1/2, 2)."""
    return float(np.clip(ds * np.clip(n_opt / max(iterations, 1), 0.5, 2.0), ds_min, ds_max))


def _check_test(test: str) -> None:
    """ValueError unless the bifurcation test is "det" or "eig"."""
    if test not in ("det", "eig"):
        raise ValueError(f"test: expected 'det' or 'eig', got {test!r}")


def _point(system: System, r: Correction, lu, s: float, tangent_: np.ndarray | None, test: str) -> BranchPoint:
    """A BranchPoint from a converged corrector result, with its test values."""
    sgn, ld = lu_det_sign(lu)
    eig = nearest_eigenvalue(system.jacobian(r.U, r.lam)) if test == "eig" else complex(math.nan)
    return BranchPoint(float(r.lam), r.U, s, tangent_, sgn, ld, eig, r.iterations, system.observe(r.U, r.lam))


def _bifurcations(events) -> int:
    """How many of the events are confirmed bifurcations (not unconfirmed sign changes)."""
    return sum(e.kind == BIFURCATION for e in events)


def _in_bounds(lam, bounds):
    """lo <= lam <= hi for bounds (lo, hi)."""
    return bounds[0] <= lam <= bounds[1]


def continue_natural(system: System, U0: np.ndarray, lam0: float, dlam: float, *, lam_bounds=(-np.inf, np.inf),
                     max_steps: int = 100, dlam_min: float | None = None, dlam_max: float | None = None,
                     predictor: str = "secant", tol: float = 1e-10, n_opt: int = 4, scale=None,
                     lam_tol: float | None = None, detect: bool = True, lam_targets: Sequence[float] = (),
                     test: str = "det", max_bifurcations: int | None = None,
                     max_angle: float | None = None, lam_scale: float = 1.0, max_correction: float | None = None,
                     callback: Callable[[BranchPoint], bool | None] | None = None) -> ContinuationResult:
    """Natural-parameter continuation: lam_{k+1} = lam_k + dlam_k, Newton at fixed lam.

    Parameters
    ----------
    system : System
    U0 : (n,)
        Guess at lam0 (corrected first).
    lam0, dlam : float
        Start and first step (its sign is the direction).
    lam_bounds : (float, float)
        Stop on leaving [lo, hi] (the last point is placed on the bound).
    max_steps : int
    dlam_min, dlam_max : float
        |step| limits (defaults |dlam|/1e4 and 10 |dlam|).
    predictor : {"secant", "tangent"}
        Secant through the last two points, or U + dlam * dU/dlam with
        J dU/dlam = -F_lam.
    tol : float
        Newton convergence: max |dU| / scale <= tol.
    n_opt : int
        Target iteration count of the step adaptation.
    scale : (n,) or float, optional
        Typical sizes of the unknowns.
    lam_tol : float, optional
        Tolerance on lam of located bifurcations (default 1e-9 * max(1, |lam0|, |dlam|)).
    detect : bool
        Detect and locate bifurcations.
    lam_targets : sequence of float
        Points at exactly these lam, returned in ``result.targets``.
    test : {"det", "eig"}
        Bifurcation test: a sign change of det(J), or of the real part of J's
        eigenvalue nearest 0 (:func:`nearest_eigenvalue`).  Use "eig" when a
        symmetry makes two eigenvalues cross together (a double zero, or a complex
        pair through 0: det(J) then keeps its sign, e.g. a rod symmetric under
        rotation about its axis).
    max_bifurcations : int, optional
        Stop (BIFURCATIONS_LOCATED) once this many bifurcations have been located.
    max_angle : float, optional
        Reject (and halve) a step over which the unit tangent (dU/dlam, 1) turns
        by more than ``max_angle`` rad, measured in the metric with ``lam_scale``
        as the size of lam.  On a branch the turn is O(curvature x step); near a
        fold the tangent turns towards pure U, and a corrector that lands on
        another branch (past a fold, where the branch ends) has a tangent of
        another direction: the step shrinks until the run stops at the fold
        (STEP_TOO_SMALL) instead.  None (default): no check (one LU per step less).
    lam_scale : float
        Typical size of lam, for ``max_angle`` only.
    max_correction : float, optional
        Also reject (and halve) a step whose corrector moved U from the predictor
        by more than ``max_correction`` times the predicted change |U_p - U_k|
        (metric norm, plus 100 tol): it catches a landing on another branch whose
        tangent happens to be parallel (which ``max_angle`` cannot see).  None
        (default): no check.
    callback : callable BranchPoint -> bool, optional
        Called at every accepted point; a true return stops the run (STOPPED_BY_CALLBACK).

    Returns
    -------
    ContinuationResult
    """
    metric = Metric.make(np.asarray(U0).size, scale, 1.0)
    dlam_min = abs(dlam) / 1e4 if dlam_min is None else dlam_min
    dlam_max = 10 * abs(dlam) if dlam_max is None else dlam_max
    lam_tol = 1e-9 * max(1.0, abs(lam0), abs(dlam)) if lam_tol is None else lam_tol
    direction = math.copysign(1.0, dlam)
    step = abs(dlam)

    _check_test(test)
    r = newton_fixed(system, U0, lam0, metric, tol)
    if not r.converged:
        return _finish([], [], [], ContinuationStatus.START_NOT_CONVERGED)
    pts = [_point(system, r, r.lu, 0.0, None, test)]
    events, targets = [], []
    if callback and callback(pts[-1]):
        return _finish(pts, events, targets, ContinuationStatus.STOPPED_BY_CALLBACK)
    for _ in range(max_steps):
        pa = pts[-1]
        lam = pa.lam + direction * step
        hit_bound = not _in_bounds(lam, lam_bounds)
        if hit_bound:
            lam = float(np.clip(lam, *lam_bounds))
        if predictor == "tangent" or len(pts) < 2:
            Jlu = sparse_lu(system.jacobian(pa.U, pa.lam))
            Up = pa.U + (lam - pa.lam) * Jlu.solve(-system.f_lambda(pa.U, pa.lam))
        else:
            pp = pts[-2]
            Up = pa.U + (lam - pa.lam) / (pa.lam - pp.lam) * (pa.U - pp.U)
        r = newton_fixed(system, Up, lam, metric, tol)
        turned = r.converged and (
            (max_correction is not None and _u_norm(metric, r.U - Up) > max_correction * _u_norm(metric, Up - pa.U)
             + 100 * tol)
            or (max_angle is not None and _natural_turn(system, pa, r, metric, lam_scale) > max_angle))
        if not r.converged or turned:
            step *= 0.5
            if step < dlam_min:
                return _finish(pts, events, targets, ContinuationStatus.STEP_TOO_SMALL,
                               f"at lam = {pa.lam:.10g} (a fold?)")
            continue
        pb = _point(system, r, r.lu, pa.s + abs(lam - pa.lam), None, test)
        if detect and bifurcation_crossed(pa, pb, test):
            ev = locate_on_segment(system, metric, pa, pb, BIFURCATION, len(pts) - 1, lam - pa.lam,
                                   tol, lam_tol, natural=True, test=test)
            ev.tangent = tangent(system, pa.U, pa.lam, metric, direction=direction)
            events.append(confirm_bifurcation(ev, system, metric, pa, natural=True))
        targets += target_points(system, metric, pa, pb, lam_targets, tol, True)
        pts.append(pb)
        if callback and callback(pb):
            return _finish(pts, events, targets, ContinuationStatus.STOPPED_BY_CALLBACK)
        if max_bifurcations is not None and _bifurcations(events) >= max_bifurcations:
            return _finish(pts, events, targets, ContinuationStatus.BIFURCATIONS_LOCATED)
        if hit_bound:
            return _finish(pts, events, targets, ContinuationStatus.BOUND_REACHED)
        step = _adapt(step, r.iterations, n_opt, dlam_min, dlam_max)
    return _finish(pts, events, targets, ContinuationStatus.MAX_STEPS)


def _u_norm(metric: Metric, dU: np.ndarray) -> float:
    """The metric norm of a change of U alone."""
    return metric.norm(np.concatenate([dU, [0.0]]))


def _natural_turn(system: System, pa: BranchPoint, r: Correction, metric: Metric, lam_scale: float) -> float:
    """Angle (rad) between the unit tangents (dU/dlam, 1) at pa and at the corrected point r."""
    wide = Metric(np.concatenate([metric.w[:-1], [1.0 / lam_scale ** 2]]))

    def unit_tangent(U, lam, lu=None):
        lu = lu if lu is not None else sparse_lu(system.jacobian(U, lam))
        return wide.unit(np.concatenate([lu.solve(-system.f_lambda(U, lam)), [1.0]]))

    ta, tb = unit_tangent(pa.U, pa.lam), unit_tangent(r.U, r.lam, r.lu)
    return math.acos(max(-1.0, min(1.0, wide.dot(ta, tb))))


def continue_arclength(system: System, U0: np.ndarray, lam0: float, ds: float, *, direction: float = 1.0,
                       tangent0: np.ndarray | None = None, lam_bounds=(-np.inf, np.inf), s_max: float = np.inf,
                       max_steps: int = 200, ds_min: float | None = None, ds_max: float | None = None,
                       tol: float = 1e-10, n_opt: int = 4, scale=None, lam_scale: float = 1.0,
                       lam_tol: float | None = None, detect=("bifurcation", "fold"),
                       lam_targets: Sequence[float] = (), corrected: bool = False, max_angle: float = 0.3,
                       test: str = "det", max_bifurcations: int | None = None,
                       callback: Callable[[BranchPoint], bool | None] | None = None) -> ContinuationResult:
    """Pseudo-arclength continuation (Keller) of F(U, lam) = 0.

    Parameters
    ----------
    system : System
    U0 : (n,)
        Guess at lam0, corrected at fixed lam0 unless ``corrected``.
    lam0 : float
    ds : float > 0
        First step, in the metric of :class:`Metric`.
    direction : float
        +1 to start towards increasing lam (ignored when ``tangent0`` is given).
    tangent0 : (n + 1,), optional
        Starting tangent (e.g. from :func:`switch_branch`).
    lam_bounds : (float, float)
        Stop when lam leaves [lo, hi].
    s_max : float
        Stop after this much arclength.
    max_steps : int
    ds_min, ds_max : float
        Step limits (defaults ds/1e4 and 10 ds).
    tol : float
        Newton convergence: max |dX| in scaled variables <= tol.
    n_opt : int
        Target corrector iterations for the step adaptation.
    scale : (n,) or float, optional
        Typical sizes of the unknowns U.
    lam_scale : float
        Typical size of lam.
    lam_tol : float, optional
        Tolerance in lam of the located events (default 1e-9 * max(1, |lam0|)).
    detect : iterable of {"bifurcation", "fold"}
    lam_targets : sequence of float
        Points at exactly these lam (Newton at fixed lam from the interpolated
        segment), returned in ``result.targets``.
    corrected : bool
        U0 already solves F(U0, lam0) = 0.
    max_angle : float
        Largest turn of the tangent over one step (rad); a step that turns more, or
        whose corrector lands farther than MAX_CORRECTION * ds from the predictor, is
        halved (0.3 rad keeps the tangent predictor's error, ~ ds * angle / 2, well
        inside the corrector's basin and resolves folds by several points).
    test : {"det", "eig"}
        Bifurcation test: a sign change of det of the bordered matrix, or of the
        real part of J's eigenvalue nearest 0 (see :func:`continue_natural`; J is
        also singular at a fold, so with "eig" a segment that contains a fold
        reports the fold only).
    max_bifurcations : int, optional
        Stop (BIFURCATIONS_LOCATED) once this many bifurcations have been located.
    callback : callable BranchPoint -> bool, optional
        Called at every accepted point; a true return stops the run (STOPPED_BY_CALLBACK).

    Returns
    -------
    ContinuationResult
    """
    U0 = np.asarray(U0, dtype=float)
    n = U0.size
    metric = Metric.make(n, scale, lam_scale)
    ds_min = ds / 1e4 if ds_min is None else ds_min
    ds_max = 10 * ds if ds_max is None else ds_max
    lam_tol = 1e-9 * max(1.0, abs(lam0)) if lam_tol is None else lam_tol
    detect = set(detect or ())
    _check_test(test)

    if corrected:
        U = U0
    else:
        r = newton_fixed(system, U0, lam0, metric, tol)
        if not r.converged:
            return _finish([], [], [], ContinuationStatus.START_NOT_CONVERGED)
        U = r.U
    t0 = tangent0 if tangent0 is not None else tangent(system, U, lam0, metric, direction=direction)
    t0 = metric.unit(np.asarray(t0, dtype=float))
    lu0 = sparse_lu(bordered_matrix(system.jacobian(U, lam0), system.f_lambda(U, lam0), metric.w * t0))
    t0 = tangent(system, U, lam0, metric, c=t0, lu=lu0)   # consistent with the bordered system
    pts = [_point(system, Correction(U, lam0, 0, True), lu0, 0.0, t0, test)]
    events, targets = [], []
    if callback and callback(pts[-1]):
        return _finish(pts, events, targets, ContinuationStatus.STOPPED_BY_CALLBACK)
    step = ds
    for _ in range(max_steps):
        pa = pts[-1]
        Xa = np.concatenate([pa.U, [pa.lam]])
        Xp = Xa + step * pa.tangent
        r = newton_arclength(system, Xa, pa.tangent, step, Xp, metric, tol)
        tb = tangent(system, r.U, r.lam, metric, c=pa.tangent, lu=r.lu) if r.converged else None
        if not r.converged or not _acceptable(metric, pa.tangent, tb, Xp, r, step, max_angle):
            step *= 0.5
            if step < ds_min:
                return _finish(pts, events, targets, ContinuationStatus.STEP_TOO_SMALL, f"at lam = {pa.lam:.10g}")
            continue
        pb = _point(system, r, r.lu, pa.s + step, tb, test)
        idx = len(pts) - 1
        fold = pa.tangent[n] * tb[n] < 0
        if "bifurcation" in detect and bifurcation_crossed(pa, pb, test) and not (test == "eig" and fold):
            ev = locate_on_segment(system, metric, pa, pb, BIFURCATION, idx, step, tol, lam_tol, False, test)
            events.append(confirm_bifurcation(ev, system, metric, pa, natural=False))
        if "fold" in detect and fold:
            events.append(locate_on_segment(system, metric, pa, pb, FOLD, idx, step, tol, lam_tol, False))
        targets += target_points(system, metric, pa, pb, lam_targets, tol, False)
        pts.append(pb)
        if callback and callback(pb):
            return _finish(pts, events, targets, ContinuationStatus.STOPPED_BY_CALLBACK)
        if max_bifurcations is not None and _bifurcations(events) >= max_bifurcations:
            return _finish(pts, events, targets, ContinuationStatus.BIFURCATIONS_LOCATED)
        if not _in_bounds(pb.lam, lam_bounds) or pb.s >= s_max:
            return _finish(pts, events, targets, ContinuationStatus.BOUND_REACHED)
        step = min(_adapt(step, r.iterations, n_opt, ds_min, ds_max), max(s_max - pb.s, ds_min))
    return _finish(pts, events, targets, ContinuationStatus.MAX_STEPS)


def switch_branch(system: System, event: Event, ds: float, *, direction: float = 1.0, scale=None,
                  lam_scale: float = 1.0, tol: float = 1e-10) -> tuple[np.ndarray, float, np.ndarray]:
    """First point on the other branch through a simple bifurcation.

    The kernel of [J, F_lam] at the bifurcation is two-dimensional; the null vector
    d of the bordered matrix [[J, F_lam], [W tau]] (tau the known branch's tangent)
    is the kernel direction orthogonal to the known branch.  Predictor
    X* + direction * ds * d, corrector on <d, X - X*>_W = direction * ds.

    Parameters
    ----------
    system : System
    event : Event
        A located bifurcation (``kind == "bifurcation"``).
    ds : float
        Distance from the bifurcation along d, in the metric; large enough that
        the corrector is not drawn back to the known branch (the two branches are
        at distance ~ ds there), small enough for the predictor to be good.
    direction : float
        +1 or -1: which half of the new branch (the sign of d is that of its
        largest-magnitude U component, so the choice is reproducible).
    scale, lam_scale : as for :func:`continue_arclength` (use the same).
    tol : float
        Newton tolerance.

    Returns
    -------
    U : (n,), lam : float, tangent : (n + 1,)
        A point of the new branch and its unit tangent pointing away from the
        bifurcation; pass them to :func:`continue_arclength` with ``corrected=True``
        and ``tangent0``.
    """
    if event.kind != BIFURCATION:
        raise ValueError(f"switch_branch: expected a bifurcation event, got {event.kind!r}")
    n = event.U.size
    metric = Metric.make(n, scale, lam_scale)
    tau = metric.unit(event.tangent)
    X0 = np.concatenate([event.U, [event.lam]])
    A = bordered_matrix(system.jacobian(event.U, event.lam), system.f_lambda(event.U, event.lam), metric.w * tau)
    d = null_vector(sparse_lu(A), n + 1)
    d = d - metric.dot(d, tau) * tau          # exactly orthogonal to the known branch
    d = metric.unit(d)
    d *= np.sign(d[np.argmax(np.abs(d[:n]))]) * math.copysign(1.0, direction)
    r = newton_arclength(system, X0, d, ds, X0 + ds * d, metric, tol)
    if not r.converged:
        raise RuntimeError(f"switch_branch: the corrector did not converge at ds = {ds:g}")
    t = tangent(system, r.U, r.lam, metric, c=d, lu=r.lu)
    return r.U, float(r.lam), t
