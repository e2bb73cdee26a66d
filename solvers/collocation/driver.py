"""Stage 8 of :mod:`solvers.collocation`: the static solve, from a guess to a result.

Input: a :class:`~solvers.problem.StaticProblem`, a guess (a previous
:class:`StaticResult`, a callable s (M,) -> (N, M), samples (s (M,), w (N, M))
or one state (N,)) and a relative tolerance.  Output: a :class:`StaticResult`
(states (N, P) at the points, the piecewise polynomial, its
:class:`~.status.StaticStatus`).  Each cycle runs Newton (stage 5) on the
current mesh, estimates the errors (stage 6) and plans the next mesh (stage 7)
so that the predicted global error meets the aim, until the global estimate at
the mesh points is below tol.
"""
from __future__ import annotations

import dataclasses
import math
import time
from typing import Callable, NamedTuple, Sequence

import numpy as np

from ..problem import StaticProblem
from .discretisation import CollocationSolution, Discretization
from .mesh import adapt_mesh, join_meshes, observed_orders, split_mesh, split_uniformly, uniform_mesh
from .newton import newton, quiet_floating_point
from .scaling import euler_singularity
from .status import StaticStatus
from .tableau import lobatto_tableau

#: Newton step tolerance (scaled) as a fraction of the discretisation tolerance:
#: the algebraic error is then negligible beside the discretisation error.
NEWTON_TOL_FRACTION = 1e-2
#: Bounds on that Newton tolerance: below 1e-12 the scaled step is at round-off
#: (cond ~ 1e3..1e4 times eps), above 1e-6 quadratic convergence has barely begun.
NEWTON_TOL_MIN, NEWTON_TOL_MAX = 1e-12, 1e-6
#: The adaptation aims the global error at this fraction of tol: intervals a
#: little below the proportional share are refined too, which saves the cycles
#: that would otherwise each refine a handful of intervals just above it.
TARGET_FRACTION = 0.5
#: A cycle whose global estimate is not below STALL_RATIO times the last one has
#: stalled: the threshold (aimed through the largest local error) is then lowered
#: by STALL_RELAX for this and later cycles.  Why: the global error can be
#: dominated by intervals of modest local error whose error propagates (a pinned
#: end's layer), while the largest local errors sit in strongly damped modes; the
#: split-merge cycle would then keep the estimate constant (measured: lazy-wave
#: riser at tol 1e-8, order 6, stuck at 1.33e-8 for 50 cycles).
STALL_RATIO = 0.5
STALL_RELAX = 0.1
#: ... counted only once both estimates are within this factor of tol: on coarse
#: meshes the estimate itself is unreliable and may grow from one cycle to the next.
STALL_NEAR = 100.0
#: An interval whose observed local order (:func:`observed_orders`) falls short of
#: the nominal 2K - 1 by more than this holds a point where the solution is not
#: smooth (the kink of a contact load at touchdown shows p ~ 2 against 7 at order 6): its
#: error is dominated by that point, and a uniform split into MAX_SPLIT pieces
#: cuts it only by MAX_SPLIT^p ~ 64 per cycle.
KINK_ORDER_GAP = 2.0
#: Adaptation cycles before giving up (each cycle refines at least one interval).
MAX_ADAPT_CYCLES = 60
#: An adaptation that gives up is said to have met round-off when its error estimate on the last
#: mesh is at least ROUND_OFF_KEPT x the smallest one seen on a mesh ROUND_OFF_GROWTH x smaller:
#: a discretisation error falls by ~2^p per halving, so an estimate that stays (or grows, as
#: n eps) while the mesh grows tenfold is round-off, amplified by an ill-conditioned problem
#: (measured: a heavy column at 0.9998 of its critical weight, 6.6e-8 on 21 nodes, 1.6e-7 on 4242).
ROUND_OFF_KEPT, ROUND_OFF_GROWTH = 0.5, 10.0


def round_off_note(history: Sequence[tuple[int, float]]) -> str:
    """A sentence for a failed adaptation whose estimate did not fall with the mesh, else "".

    ``history``: (mesh points, error estimate) of every cycle, in order.  The suggested tol is the
    power of ten above twice the smallest estimate: the mesh that gave it then meets it."""
    if len(history) < 2:
        return ""
    n_last, last = history[-1]
    earlier = [(n, e) for n, e in history[:-1] if ROUND_OFF_GROWTH * n <= n_last and np.isfinite(e) and e > 0]
    if not earlier or not np.isfinite(last):
        return ""
    n_best, best = min(earlier, key=lambda item: item[1])
    if last < ROUND_OFF_KEPT * best:
        return ""
    suggested = 10.0 ** math.ceil(math.log10(2.0 * best))
    return (f"; the estimate did not fall as the mesh grew ({best:.2e} on {n_best} nodes, {last:.2e} on {n_last}): "
            f"it is round-off, amplified by an ill-conditioned problem (a load near a critical one, EA far above "
            f"|T|), not a discretisation error; tol = {suggested:g} is within reach")
#: Uniform refinements tried when Newton fails on a (too coarse) mesh.
MAX_NEWTON_RETRIES = 3
#: Default number of intervals of the initial mesh, distributed over the segments.
DEFAULT_INITIAL_INTERVALS = 20


class Residuals(NamedTuple):
    """Largest scaled residuals of a result (dimensionless: each row divided by
    sum_c |J_rc| scale_c, i.e. relative to the state scales).

    Attributes
    ----------
    collocation : float
        Collocation equations.
    boundary : float
        Boundary conditions.
    joins : float
        Continuity at segment joins (0 with one segment).
    """

    collocation: float
    boundary: float
    joins: float


@dataclasses.dataclass(repr=False)
class StaticResult:
    """The outcome of :func:`solve_static` (scipy-style).

    Attributes
    ----------
    status : StaticStatus
        CONVERGED (0); NEWTON_FAILED (1); MESH_LIMIT (2: max_nodes or adaptation
        cycles); SINGULAR_JACOBIAN (3); EULER_SINGULARITY (4).
    message : str
    success : bool
        The status is CONVERGED.
    residual : Residuals
        Largest scaled collocation, boundary-condition and join residuals.
    mesh : ndarray, shape (m + 1,)
        Mesh points (joins included once).
    sol : CollocationSolution
        sol(s): (M,) -> (N, M), the collocation polynomials (accurate to order
        2K - 2 at the mesh points, K + 1 between them).
    s : ndarray, shape (P,)
        Collocation points (a join appears twice, left then right segment).
    w : ndarray, shape (N, P)
        States at the collocation points.
    niter : int
        Newton iterations over all meshes.
    n_nodes : int
        Mesh points, len(mesh).
    wall_time : float
        Seconds.
    error_estimate : float
        Estimated global error at the mesh points, max over states of
        |e_n| / scale_n (see Discretization.global_error); nan when Newton
        failed before it could be estimated.
    states : tuple of str
        State names (rows of w).
    order : int
        Order of the scheme at the mesh points.
    interval_errors : ndarray, shape (m,)
        Scaled local error per interval, the refinement indicator (empty when
        not estimated).
    discretization : Discretization
        The last mesh's discretisation (for continuation from this result).
    U : ndarray, shape (n,)
        The unknown vector of that discretisation.
    """

    status: StaticStatus
    message: str
    residual: Residuals
    mesh: np.ndarray
    sol: CollocationSolution
    s: np.ndarray
    w: np.ndarray
    niter: int
    n_nodes: int
    wall_time: float
    error_estimate: float
    states: tuple
    order: int
    interval_errors: np.ndarray
    discretization: Discretization
    U: np.ndarray

    @property
    def success(self) -> bool:
        return self.status == StaticStatus.CONVERGED

    def __repr__(self):
        return (f"StaticResult(status={self.status}, success={self.success}, message={self.message!r}, "
                f"order={self.order}, n_nodes={self.n_nodes}, niter={self.niter}, "
                f"error_estimate={self.error_estimate:.3e}, residual={tuple(round(x, 16) for x in self.residual)}, "
                f"wall_time={self.wall_time:.3f})")


def _residual_parts(disc: Discretization, scaled: np.ndarray) -> Residuals:
    def biggest(sl):
        part = scaled[sl]
        return float(np.max(np.abs(part))) if part.size else 0.0
    return Residuals(biggest(disc.collocation_rows), biggest(disc.bc_rows), biggest(disc.join_rows))


def _make_result(disc, U, status: StaticStatus, message, niter, scaled_residual, t0, errors=None,
                 estimate=float("nan")) -> StaticResult:
    errors = np.empty(0) if errors is None else errors
    return StaticResult(status=status, message=message, residual=_residual_parts(disc, scaled_residual),
                        mesh=disc.mesh.copy(), sol=disc.solution(U), s=disc.s.copy(), w=disc.unpack(U),
                        niter=niter, n_nodes=len(disc.mesh), wall_time=time.perf_counter() - t0,
                        error_estimate=estimate, states=disc.states, order=disc.order,
                        interval_errors=errors, discretization=disc, U=U)


def _guess_function(guess, n_states: int):
    """Any supported guess -> callable (segment index k, s (M,)) -> (N, M)."""
    if isinstance(guess, StaticResult):
        guess = guess.sol
    if isinstance(guess, CollocationSolution):
        n_seg = len(guess.interval_slices)
        return lambda k, s: guess.on_segment(k, s) if k < n_seg else guess(s)
    if callable(guess):
        return lambda k, s: np.asarray(guess(s), dtype=float)
    if isinstance(guess, tuple) and len(guess) == 2:
        s_nodes, w_nodes = (np.asarray(a, dtype=float) for a in guess)
        if w_nodes.shape != (n_states, len(s_nodes)):
            raise ValueError(f"guess: w must have shape ({n_states}, {len(s_nodes)}), got {w_nodes.shape}")
        return lambda k, s: np.array([np.interp(s, s_nodes, row) for row in w_nodes])
    const = np.asarray(guess, dtype=float)
    if const.shape != (n_states,):
        raise ValueError(f"guess: expected a StaticResult, a callable s (M,) -> (N, M), a tuple (s (M,), "
                         f"w (N, M)) or a constant state (N,) with N = {n_states}, got {type(guess).__name__}")
    return lambda k, s: np.repeat(const[:, None], len(s), axis=1)


def _guess_values(guess_fn, disc: Discretization) -> np.ndarray:
    w = np.empty((disc.n_states, disc.n_points))
    for k, sl in enumerate(disc.point_slices):
        values = guess_fn(k, disc.s[sl])
        if values.shape != (disc.n_states, sl.stop - sl.start):
            raise ValueError(f"guess: expected shape ({disc.n_states}, {sl.stop - sl.start}) at the points of "
                             f"segment {k}, got {values.shape}")
        w[:, sl] = values
    return w


#: The next mesh's global error is predicted (:func:`_plan_mesh`) once the
#: estimate is below this many tol: on coarser meshes the local estimates are
#: not yet asymptotic (observed orders far from 2K - 1, the touchdown not yet
#: located) and the prediction would only over-refine.
PREDICT_BELOW = 1e4
#: While the prediction exceeds TARGET_FRACTION tol the threshold is multiplied
#: by PREDICT_STEP, at most PREDICT_ATTEMPTS times (a factor 0.027 in all): the
#: values that needed the fewest adaptation cycles on the steel-catenary and
#: lazy-wave risers at orders 6 and 8, tol 1e-6 ... 1e-8 (measured: the lazy wave
#: at order 6 from 4-7 to 4 cycles, at order 8 from 5 to 4-5).
PREDICT_STEP, PREDICT_ATTEMPTS = 0.3, 3


def _plan_mesh(disc, outcome, meshes, indicators, local, threshold, orders, estimate, tol, scale):
    """The next mesh, with the threshold lowered until the predicted global error meets the aim.

    The first threshold assumes the global error scales with the largest local
    error.  It need not: a boundary layer's local errors are damped within a
    bending length, while many modest ones in a smooth part add up (measured on
    the lazy wave at tol 1e-8: after the touchdown and join layers were refined,
    the unrefined buoyancy section alone left 2e-8).  Since the global error is
    linear in the local ones, the local errors predicted for the planned mesh
    (:func:`adapt_mesh`) are propagated with the current factorisation (one
    solve, :meth:`Discretization.global_error`); while that exceeds
    TARGET_FRACTION tol, the threshold is lowered by PREDICT_STEP.  Kinked
    intervals are credited with their graded points' reduction, which holds
    only as far as the kink stays where it was located (it moves with the
    solution): a miss there costs one more cycle, never a wrong answer, since
    every mesh's own estimate decides convergence.

    Returns
    -------
    (list of ndarray, float)
        The meshes and the threshold used.
    """
    local_order = disc.tableau.order + 1
    kinks = None if orders is None else np.full(len(indicators), np.nan)
    searched = np.zeros(len(indicators), dtype=bool)
    for attempt in range(PREDICT_ATTEMPTS + 1):
        if orders is not None:
            kinked = np.flatnonzero((indicators > threshold) & (orders < local_order - KINK_ORDER_GAP) & ~searched)
            if kinked.size:
                kinks[kinked] = disc.kink_locations(outcome.U, kinked)
                searched[kinked] = True
        new_meshes, predicted = adapt_mesh(meshes, indicators, threshold, local_order, orders, kinks,
                                           return_prediction=True)
        if estimate > PREDICT_BELOW * tol or outcome.factorization is None:
            return new_meshes, threshold
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(indicators > 0, predicted / indicators, 1.0)
        g = disc.global_error(outcome.U, local * ratio[None, :], outcome.factorization)
        expected = float(np.max(np.abs(g[:, disc.mesh_point_indices]) / scale[:, None]))
        if not np.isfinite(expected):
            return new_meshes, threshold
        if expected <= TARGET_FRACTION * tol or attempt == PREDICT_ATTEMPTS:
            break
        threshold *= PREDICT_STEP
    return new_meshes, threshold


@quiet_floating_point
def solve_static(problem: StaticProblem, guess, tol: float = 1e-8, order: int = 6, max_nodes: int = 20000,
                 max_newton: int = 30, progress: Callable[[str, dict], None] | None = None,
                 initial_mesh=None, adapt: bool = True, newton_retries: int = MAX_NEWTON_RETRIES) -> StaticResult:
    """Solve the static boundary-value problem to a relative tolerance.

    Parameters
    ----------
    problem : StaticProblem
    guess : StaticResult, callable, tuple or ndarray
        A previous result (its polynomials, and its mesh unless ``initial_mesh``
        is given); a callable s (M,) -> (N, M); a tuple (s (M,), w (N, M))
        interpolated linearly; or one state (N,) used everywhere.
    tol : float
        Relative tolerance: the estimated global error of every state at the
        mesh points, divided by that state's scale (its largest magnitude, see
        :func:`.scaling.state_scales`), is driven below tol.
    order : int
        Order at the mesh points: 4, 6, 8 (Lobatto IIIA with 3, 4, 5 stages), or
        any even order from 2 to 12.
    max_nodes : int
        Largest number of mesh points; MESH_LIMIT when the adaptation needs more.
    max_newton : int
        Newton iterations per mesh.
    progress : callable (stage: str, info: dict), optional
        Called with ``"mesh"`` (cycle, n_nodes, n_unknowns) for every new mesh,
        ``"newton"`` (iteration, step, damping, residual, fresh_jacobian,
        predicted_error) for every Newton or chord step, ``"error"`` (cycle,
        error_estimate, n_refined, and n_nodes_next when refining) after every
        estimate, and ``"done"`` (status, message, wall_time) at the end.
    initial_mesh : array_like, shape (m + 1,), optional
        First mesh (segment joins added); default the guess's mesh or about
        DEFAULT_INITIAL_INTERVALS uniform intervals.
    adapt : bool
        False: solve on ``initial_mesh`` only (verification by refinement
        studies); the error estimate is still computed and reported.
    newton_retries : int
        When Newton fails on the first mesh, at most this many retries from the
        guess on a mesh refined uniformly twice (a coarse first mesh may not
        resolve the guess's boundary layers); 0: fail at once (a guess from a
        solution on its own adapted mesh, whose failure a finer mesh does not cure).

    Returns
    -------
    StaticResult
    """
    t0 = time.perf_counter()
    report = progress or (lambda stage, info: None)
    tableau = lobatto_tableau(order)
    if not tol > 0:
        raise ValueError(f"tol: expected > 0, got {tol}")
    segments = list(problem.segments)
    N = len(problem.module.STATES)
    if initial_mesh is None:
        initial_mesh = guess.mesh if isinstance(guess, StaticResult) else \
            uniform_mesh(segments, DEFAULT_INITIAL_INTERVALS)
    meshes = split_mesh(np.asarray(initial_mesh, dtype=float), segments)
    guess_fn = _guess_function(guess, N)
    xtol = float(np.clip(NEWTON_TOL_FRACTION * tol, NEWTON_TOL_MIN, NEWTON_TOL_MAX))
    total_newton, retries, kappa = 0, 0, None
    previous = None   # (meshes, indicators) of the last mesh: observed local orders
    previous_estimate, relax = None, 1.0
    history: list[tuple[int, float]] = []     # (mesh points, error estimate) per cycle: round_off_note

    def finish(result: StaticResult) -> StaticResult:
        result.wall_time = time.perf_counter() - t0
        report("done", {"status": result.status, "message": result.message, "wall_time": result.wall_time})
        return result

    for cycle in range(MAX_ADAPT_CYCLES):
        disc = Discretization(problem, join_meshes(meshes), order)
        report("mesh", {"cycle": cycle, "n_nodes": len(disc.mesh), "n_unknowns": disc.n})
        U0 = disc.pack(_guess_values(guess_fn, disc))
        singular = euler_singularity(disc.states, disc.s, disc.unpack(U0), disc.segment_of_point)
        if singular is not None:
            return finish(_make_result(disc, U0, StaticStatus.EULER_SINGULARITY, f"{singular} (in the initial guess)",
                                       total_newton, np.full(disc.n, np.nan), t0))
        outcome = newton(disc, U0, xtol, max_newton, report, kappa=kappa)
        total_newton += outcome.niter
        kappa = outcome.kappa if outcome.kappa is not None else kappa
        if outcome.status == StaticStatus.NEWTON_FAILED and cycle == retries and retries < newton_retries \
                and 2 * len(disc.mesh) <= max_nodes:
            # Newton failed on the first mesh tried: it may be too coarse for the
            # guess (unresolved boundary layers); retry from the guess on a finer one.
            retries += 1
            meshes = split_uniformly(meshes, 2)
            continue
        if outcome.status != StaticStatus.CONVERGED:
            return finish(_make_result(disc, outcome.U, outcome.status, outcome.message, total_newton,
                                       outcome.scaled_residual, t0))
        indicators, local = disc.interval_errors(outcome.U)
        scale = disc.state_scale(outcome.U)
        global_error = disc.global_error(outcome.U, local, outcome.factorization)
        # at the mesh points, where the scheme has its order 2K - 2 (the interior
        # stages carry lower-order errors of their own, which this does not see)
        estimate = float(np.max(np.abs(global_error[:, disc.mesh_point_indices]) / scale[:, None]))
        if not np.isfinite(estimate):
            estimate = float("inf")
        if not adapt or estimate <= tol:
            message = (f"converged: error estimate {estimate:.2e} <= tol {tol:g} on {len(disc.mesh)} nodes"
                       if estimate <= tol else
                       f"solved on the given mesh ({len(disc.mesh)} nodes, no adaptation); error estimate "
                       f"{estimate:.2e}")
            report("error", {"cycle": cycle, "error_estimate": estimate, "n_refined": 0})
            return finish(_make_result(disc, outcome.U, StaticStatus.CONVERGED, message, total_newton,
                                       outcome.scaled_residual, t0, indicators, estimate))
        # The global error is linear in the local ones: aim every interval at the
        # share of the largest local error that would bring the global one to tol.
        finite = indicators[np.isfinite(indicators)]
        largest = float(np.max(finite)) if finite.size else 0.0
        if previous_estimate is not None and estimate > STALL_RATIO * previous_estimate \
                and max(estimate, previous_estimate) <= STALL_NEAR * tol:
            relax *= STALL_RELAX   # the largest local errors are not what dominates the global one
        previous_estimate = estimate
        threshold = largest * TARGET_FRACTION * tol / estimate * relax \
            if np.isfinite(estimate) and largest > 0 else 0.0
        if threshold > 0:
            orders = None if previous is None else observed_orders(*previous, meshes, indicators, tableau.order + 1)
            new_meshes, threshold = _plan_mesh(disc, outcome, meshes, indicators, local, threshold, orders,
                                               estimate, tol, scale)
        else:  # no usable estimate (non-finite somewhere): refine everywhere
            new_meshes = split_uniformly(meshes, 2)
        n_new = sum(len(x) for x in new_meshes) - len(new_meshes) + 1
        report("error", {"cycle": cycle, "error_estimate": estimate,
                         "n_refined": int(np.sum(indicators > threshold)), "n_nodes_next": n_new})
        history.append((len(disc.mesh), estimate))
        if n_new > max_nodes:
            return finish(_make_result(
                disc, outcome.U, StaticStatus.MESH_LIMIT,
                f"mesh limit: the next mesh needs {n_new} > max_nodes = {max_nodes} nodes; "
                f"error estimate {estimate:.2e} > tol {tol:g} on {len(disc.mesh)} nodes" + round_off_note(history),
                total_newton, outcome.scaled_residual, t0, indicators, estimate))
        guess_fn = _guess_function(disc.solution(outcome.U), N)
        previous = (meshes, indicators)
        meshes = new_meshes
    return finish(_make_result(disc, outcome.U, StaticStatus.MESH_LIMIT, f"mesh adaptation did not meet tol {tol:g} in "
                               f"{MAX_ADAPT_CYCLES} cycles; error estimate {estimate:.2e}" + round_off_note(history),
                               total_newton, outcome.scaled_residual, t0, indicators, estimate))
