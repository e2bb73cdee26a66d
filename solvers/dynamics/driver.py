"""Stage 3 of :mod:`solvers.dynamics`: the time loop, :func:`integrate`.

Input: a :class:`~.problem.DynamicProblem`, a mesh, the initial state (II.16)
and the scheme's settings.  Output: a :class:`DynamicResult` (status, message,
success, the states at the output times or what the observer was given, steps,
rejected steps, wall time).  Every step is one Newton solve of a
:class:`~.step.StepDiscretization`; the step size follows a local estimate of
the time error (:func:`time_error`), and a step whose Newton iteration fails is
retried with half the step.  A run that cannot go on stops with the time, the
residual and the reason, and keeps what it computed.
"""
from __future__ import annotations

import dataclasses
import math
import time
from typing import Callable, Sequence

import numpy as np

from ..collocation import NewtonOutcome, StaticStatus, newton
from ..status import MessageStatus
from .problem import DynamicProblem, TimeBoundaryCondition
from .schemes import DEFAULT_RHO_INF, GeneralizedAlpha, error_constant
from .step import StepDiscretization

#: The controller's safety factor and its limits on the step ratio per step: the usual
#: values of embedded Runge-Kutta codes (Hairer, Noersett & Wanner I, II.4): 0.9 keeps the
#: next step's estimate below the tolerance most of the time, 0.2 and 2 keep it from
#: over-reacting to one estimate.
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 2.0
#: Newton's tolerance on the scaled step and residual of every time step, the floor: the
#: fixed-step runs (manufactured solutions to 1e-9) use it, and no adaptive run goes below it.
NEWTON_TOL = 1e-10
#: An adaptive run solves each step to this fraction of its time-error tolerance: the
#: algebraic error is then a thousandth of the time error the step may make, invisible in
#: the answer, and the chord iterations stop one or two iterations earlier than at 1e-10.
NEWTON_TOL_FRACTION = 1e-3
#: The settle of the initial state (II.16) accepts a Newton solve that stops with its scaled residual
#: below this, a thousand times the double precision's epsilon times a few: the equations then hold
#: to working precision whatever the last step's size.
SETTLE_ROUND_OFF = 1e-12
#: Newton iterations per step before the step is retried smaller: a step from a good
#: predictor converges in 2-5; more means the step is too long for the nonlinearity.
NEWTON_MAX_ITER = 12
#: A step the controller would change by a factor in [KEEP_LOW, KEEP_HIGH] keeps its size: the
#: same step keeps kappa, so the last Newton solve's LU serves the next steps' chord
#: iterations (a factorisation is most of a Newton iteration's cost).  0.9 = SAFETY: an
#: accepted step never shrinks by less; 1.5: growing by less would buy under a third of the
#: steps back, and the LU's reuse is worth more.
KEEP_LOW, KEEP_HIGH = 0.9, 1.5
#: Chord iterations with an earlier step's LU: at most this many, each contracting the step by
#: at least CHORD_CONTRACTION, else a fresh Newton solve (the state moved too far from the LU's).
CHORD_MAX_ITER, CHORD_CONTRACTION = 6, 0.3
#: In the time-error test a state is measured against at least this fraction of the largest scale
#: of the states with its unit (a curvature against the largest curvature, a position against the
#: largest position).  The statics' same-unit floor (1e-6) keeps Newton exact on a state that is
#: zero at rest, but as a time-error yardstick it asks for 1e-6 tol of the group: measured on a
#: 120 m clamped catenary set swaying, Omega_xi (zero in the plane, scale 1.7e-8 1/m beside
#: Omega_eta's 1.7e-2) took the steps from 2.5e-3 s to 1.7e-7 s, 4709 steps for 0.1 s; a hundredth
#: of the group leaves the small component's error below 1e-6 of its group's scale at tol 1e-4.
TIME_ERROR_GROUP_FLOOR = 1e-2


def unit_groups(units: Sequence[str]) -> list[np.ndarray]:
    """The rows (indices into ``units``) of each unit's states, one array per distinct unit."""
    units = np.asarray(units, dtype=object)
    return [np.flatnonzero(units == u) for u in sorted(set(units.tolist()))]


def group_floor(scale: np.ndarray, units: Sequence[str] | None, fraction: float = TIME_ERROR_GROUP_FLOOR,
                groups: Sequence[np.ndarray] | None = None) -> np.ndarray:
    """``scale`` (N,) raised to ``fraction`` of the largest scale among the states of the same unit;
    ``groups``: :func:`unit_groups` of ``units``, when the caller has them (the time loop, every step)."""
    out = np.array(scale, dtype=float)
    for rows in (unit_groups(units) if groups is None else groups):
        out[rows] = np.maximum(out[rows], fraction * float(np.max(scale[rows])))
    return out


class SettleError(ValueError):
    """The initial state (II.16) did not solve with the rates held (``integrate``'s ``settle``)."""


class DynamicStatus(MessageStatus):
    """Why :func:`integrate` stopped."""

    COMPLETED = 0, "reached the end time"
    STEP_FAILED = 1, "Newton did not converge at the smallest allowed time step"
    EULER_SINGULARITY = 2, "the motion reached the Euler-angle singularity (theta = +-pi/2)"
    MAX_STEPS = 3, "stopped at the step limit before the end time"
    STOPPED = 4, "stopped by the observer"


@dataclasses.dataclass
class DynamicResult:
    """What :func:`integrate` returns.

    Attributes
    ----------
    status : DynamicStatus
    message : str
    t_reached : float
        The last accepted time (s).
    times : ndarray, shape (K,)
        Output times reached (s).
    states : ndarray, shape (K, N, P) or None
        States at the collocation points at the output times (None when an
        observer took them).
    s : ndarray, shape (P,)
        The collocation points (m), segment joins twice.
    steps, rejected, newton_iterations : int
        Accepted steps, rejected steps (error too large or Newton failed), Newton
        iterations in all.
    wall_time : float
        Seconds spent in :func:`integrate`.
    final : (ndarray (N, P), ndarray (N, P))
        W and V = dW/dt at t_reached.
    step_history : list of dict
        Per accepted step: t, dt, error (the scaled estimate / tol), newton iterations and
        ``limited_by`` (the state and s where the error estimate is largest).
    discretisation : StepDiscretization
    chord_steps : int
        Accepted steps solved by chord iterations with an earlier step's LU (no factorisation).
    dt_smallest, dt_largest : float or None
        The shortest and the longest accepted step (s); None before the first.  Kept whether or
        not ``step_history`` is (a long run without the history still reports its step range).
    """

    status: DynamicStatus
    message: str
    t_reached: float
    times: np.ndarray
    states: np.ndarray | None
    s: np.ndarray
    steps: int
    rejected: int
    newton_iterations: int
    wall_time: float
    final: tuple
    step_history: list
    discretisation: StepDiscretization
    chord_steps: int = 0
    dt_smallest: float | None = None
    dt_largest: float | None = None

    @property
    def success(self) -> bool:
        return self.status == DynamicStatus.COMPLETED


def time_error(v_prev: np.ndarray | None, v_n: np.ndarray, v_next: np.ndarray, dt_prev: float, dt: float,
               constant: float) -> np.ndarray | None:
    """Estimate of the local time error, shape like v_n: c dt^3 |W'''|.

    W''' from the rates at three times, 2 [(V_{n+1} - V_n)/dt - (V_n - V_{n-1})/dt_prev] /
    (dt + dt_prev); None on the first step (no V_{n-1}).
    """
    if v_prev is None:
        return None
    third = 2.0 * ((v_next - v_n) / dt - (v_n - v_prev) / dt_prev) / (dt + dt_prev)
    return constant * dt ** 3 * np.abs(third)


def hermite(theta: float, w0, v0, w1, v1, dt: float):
    """The cubic Hermite interpolant between two steps at fraction theta in [0, 1], and its rate:
    (w(theta), dw/dt(theta)), arrays like w0."""
    t2, t3 = theta * theta, theta * theta * theta
    w = ((2 * t3 - 3 * t2 + 1) * w0 + (t3 - 2 * t2 + theta) * dt * v0
         + (-2 * t3 + 3 * t2) * w1 + (t3 - t2) * dt * v1)
    v = ((6 * t2 - 6 * theta) * (w0 - w1) / dt + (3 * t2 - 4 * theta + 1) * v0 + (3 * t2 - 2 * theta) * v1)
    return w, v


def _chord(disc: StepDiscretization, lu, U0: np.ndarray, xtol: float):
    """The step's equations solved by chord iterations with ``lu`` (an earlier step's, same kappa):
    a converged NewtonOutcome, or None when they do not contract fast enough.

    Converged when theta / (1 - theta) * step <= xtol (the error left after a contraction
    theta, as Newton's own chord steps judge it), or the first step is already below it.
    """
    U, previous = np.array(U0, dtype=float), None
    for k in range(1, CHORD_MAX_ITER + 1):
        R = disc.residual(U)
        if not np.all(np.isfinite(R)):
            return None
        dz = -lu.solve(lu.row_scale * R)
        step = float(np.max(np.abs(dz)))
        if not np.isfinite(step):
            return None
        U = U + lu.col_scale * dz
        if previous is None:
            done = step <= xtol
        else:
            theta = step / previous if previous > 0 else 0.0
            if theta > CHORD_CONTRACTION:
                return None
            done = theta / (1.0 - theta) * step <= xtol
        if done:
            return NewtonOutcome(U, StaticStatus.CONVERGED, f"chord iterations converged in {k}", k,
                                 lu.norm_row_scale * R, [], lu)
        previous = step
    return None


def _solve_step(disc: StepDiscretization, scheme: GeneralizedAlpha, t: float, h: float, w_n: np.ndarray,
                v_n: np.ndarray, v_prev: np.ndarray | None, dt_prev: float | None, factorization, xtol: float):
    """One generalised-alpha step of ``h`` from (W_n, V_n) at t: the step's equations set on ``disc``
    and solved, by chord iterations with ``factorization`` (kappa, LU) when its kappa is this step's
    and they contract, else by Newton from the predictor (W_n + h V_n, with the rate's change over
    the previous step ``dt_prev`` when there is one).

    Returns
    -------
    outcome : NewtonOutcome
    advanced : (ndarray (N, P), ndarray (N, P)) or None
        (W_{n+1}, V_{n+1}) when converged.
    factorization : (float, LU) or None
        The latest Newton solve's (kappa, LU), for the next steps' chord iterations.
    by_chord : int
        1 when the chord iterations solved the step.
    """
    kappa, beta = scheme.rate_map(h)
    disc.set_step(t + scheme.alpha_f * h, kappa, w_n, beta * v_n, (t + h, *scheme.end_map(w_n)))
    predicted = w_n + h * v_n
    if v_prev is not None:
        predicted = predicted + 0.5 * h * h * (v_n - v_prev) / dt_prev
    guess = disc.pack(w_n + scheme.alpha_f * (predicted - w_n))
    chord = _chord(disc, factorization[1], guess, xtol) if factorization is not None and factorization[0] == kappa \
        else None
    if chord is not None:
        outcome, by_chord = chord, 1
    else:
        outcome, by_chord = newton(disc, guess, xtol=xtol, max_iter=NEWTON_MAX_ITER), 0
        if outcome.factorization is not None:
            factorization = (kappa, outcome.factorization)
    if outcome.status != StaticStatus.CONVERGED:
        return outcome, None, factorization, by_chord
    return outcome, scheme.advance(w_n, v_n, disc.unpack(outcome.U), h), factorization, by_chord


def _at_round_off(outcome: NewtonOutcome) -> bool:
    """True when Newton stopped (a failed line search) with the scaled residual at round-off,
    below SETTLE_ROUND_OFF: the equations hold to working precision although the step could not
    fall below the tolerance (a stiff, finely meshed riser: measured a rigid column on intervals
    of 0.5 m, residual 6.6e-17 with the scaled step stuck at 7.2e-9)."""
    r = outcome.scaled_residual
    return outcome.status == StaticStatus.NEWTON_FAILED and len(r) > 0 and float(np.max(np.abs(r))) <= SETTLE_ROUND_OFF


def _initial(value, disc: StepDiscretization, what: str) -> np.ndarray:
    shape = (disc.n_states, disc.n_points)
    arr = np.asarray(value(disc.s) if callable(value) else value, dtype=float)
    if arr.shape != shape:
        raise ValueError(f"{what}: expected shape {shape} (states x collocation points), got {arr.shape}")
    return arr.copy()


def integrate(problem: DynamicProblem, mesh, w0, t_end: float, v0=None, t0: float = 0.0, order: int = 4,
              rho_inf: float = DEFAULT_RHO_INF, tol: float = 1e-4, dt: float | None = None,
              adaptive: bool = True, dt_min: float | None = None, dt_max: float | None = None,
              output_times: Sequence[float] | None = None,
              observer: Callable[[float, np.ndarray, np.ndarray], bool | None] | None = None,
              step_observer: Callable[[float, np.ndarray, np.ndarray], bool | None] | None = None,
              settle: bool | Sequence[TimeBoundaryCondition] = False, error_floor: np.ndarray | None = None,
              newton_tol: float | None = None, keep_history: bool = True,
              max_steps: int = 1_000_000, progress: Callable[[float, int, int], None] | None = None
              ) -> DynamicResult:
    """Integrate w_s = f + A w_t from the initial state (II.16) to ``t_end``.

    Parameters
    ----------
    problem : DynamicProblem
    mesh : array_like, shape (m + 1,)
        The mesh in s (the static solution's, typically); fixed during the run.
    w0 : ndarray (N, P) or callable s (P,) -> (N, P)
        The states at t0 at the collocation points (:attr:`DynamicResult.s`).
    t_end : float
        End time (s), > t0.
    v0 : ndarray (N, P) or callable, optional
        dW/dt at t0; zero (a riser at rest) by default.
    order : int
        Collocation order in s at the mesh points (4, 6, ...).
    rho_inf : float
        Spectral radius of the generalised-alpha method at infinite step, [0, 1].
    tol : float
        Local time-error tolerance, relative to each state's scale: the largest
        magnitude of that state along the riser so far in the run, with the
        statics' floors and at least ``error_floor``.
    dt : float, optional
        First (or, with ``adaptive=False``, every) step; default (t_end - t0) / 1000.  The first
        step has no error estimate (the estimate reads the rate before V_n): it is taken as given,
        so it must be short beside the motion's time scale.
    adaptive : bool
        Follow the error estimate (False: fixed steps; a failed Newton still halves).
    dt_min, dt_max : float, optional
        Limits of the step; default 1e-9 (t_end - t0) and t_end - t0.
    output_times : sequence of float, optional
        Times (s) at which the states are reported (cubic Hermite between steps);
        default every accepted step.
    observer : callable (t, w (N, P), v (N, P)) -> bool or None, optional
        Receives every output (states and rates) instead of the result storing it; returning
        True stops the run.
    step_observer : callable (t, w (N, P), v (N, P)) -> bool or None, optional
        Receives every accepted step (for extremes between output times); returning True stops
        the run after that step (a state the model cannot follow: a cable in compression).
    settle : bool or sequence of TimeBoundaryCondition
        First solve the equations at t0 for w with the rates held at v0 (II.16 on this
        mesh): the static state interpolated from another discretisation becomes an exact
        discrete equilibrium, so the run does not start with a spurious transient.  A
        sequence: the end conditions of that solve (when the run's own, e.g. a velocity in
        place of a position, leave it undetermined with the rates held).
    error_floor : ndarray, shape (N,), optional
        Smallest scale of each state in the error test (its SI unit): what "small" means for a
        state that starts at zero (the velocities of a riser at rest).
    newton_tol : float, optional
        Scaled tolerance of each step's Newton or chord iterations; default NEWTON_TOL_FRACTION *
        tol for an adaptive run (at least NEWTON_TOL), NEWTON_TOL with fixed steps.
    keep_history : bool
        Keep :attr:`DynamicResult.step_history` (one dict per accepted step, ~0.5 kB each); False
        for long runs, whose memory must not grow with the number of steps (the step range and
        the counts are kept either way).
    max_steps : int
    progress : callable (t, steps, rejected), optional
        Called after every accepted step.

    Returns
    -------
    DynamicResult
    """
    start = time.perf_counter()
    t0, t_end = float(t0), float(t_end)
    if not t_end > t0:
        raise ValueError(f"t_end: expected a time after t0 = {t0}, got {t_end}")
    span = t_end - t0
    scheme = GeneralizedAlpha.from_rho(rho_inf)
    xtol = float(newton_tol) if newton_tol is not None else (
        max(NEWTON_TOL, NEWTON_TOL_FRACTION * tol) if adaptive else NEWTON_TOL)
    constant = error_constant(scheme)
    disc = StepDiscretization(problem, mesh, order)
    w_n = _initial(w0, disc, "w0")
    v_n = np.zeros_like(w_n) if v0 is None else _initial(v0, disc, "v0")
    dt = float(dt) if dt is not None else span / 1000.0
    dt_min = float(dt_min) if dt_min is not None else 1e-9 * span
    dt_max = float(dt_max) if dt_max is not None else span
    if not (dt > 0 and dt_min > 0 and dt_max >= dt_min):
        raise ValueError(f"time steps: expected 0 < dt_min <= dt_max and dt > 0, got dt = {dt}, "
                         f"dt_min = {dt_min}, dt_max = {dt_max}")
    dt = min(max(dt, dt_min), dt_max)
    outputs = None if output_times is None else np.asarray(sorted(float(x) for x in output_times))
    next_out = 0
    times, states = [], []
    stop_requested = False

    def emit(t, w, v):
        nonlocal stop_requested
        if observer is not None:
            stop_requested = bool(observer(t, w, v)) or stop_requested
        else:
            times.append(t)
            states.append(w.copy())

    if settle is not False:
        rest = disc if settle is True else StepDiscretization(dataclasses.replace(problem, bcs=tuple(settle)),
                                                              mesh, order)
        rest.set_step(t0, 0.0, w_n, v_n)
        outcome = newton(rest, rest.pack(w_n), xtol=NEWTON_TOL, max_iter=30)
        if outcome.status != StaticStatus.CONVERGED and not _at_round_off(outcome):
            raise SettleError(f"w0: the initial state does not settle on this mesh: {outcome.message}")
        w_n = rest.unpack(outcome.U)
    if outputs is None or (len(outputs) and outputs[0] <= t0):
        emit(t0, w_n, v_n)
        if outputs is not None:
            next_out = int(np.searchsorted(outputs, t0, side="right"))

    running_scale = disc.state_scale(disc.pack(w_n))
    if error_floor is not None:
        running_scale = np.maximum(running_scale, np.asarray(error_floor, dtype=float))
    groups = unit_groups(disc.units)
    t, steps, rejected, iterations, chord_steps = t0, 0, 0, 0, 0
    factorization = None      # (kappa, LU) of the last Newton solve: the chord iterations' matrix
    v_prev, dt_prev = None, None
    history = []
    dt_smallest = dt_largest = None
    status, message = DynamicStatus.COMPLETED, ""
    while t < t_end - 1e-12 * span:
        if stop_requested:
            status, message = DynamicStatus.STOPPED, f"stopped by the observer at t = {t:.6g} s"
            break
        if steps >= max_steps:
            status = DynamicStatus.MAX_STEPS
            message = f"stopped after {steps} steps at t = {t:.6g} s (max_steps)"
            break
        h = min(dt, t_end - t)
        outcome, advanced, factorization, by_chord = _solve_step(disc, scheme, t, h, w_n, v_n, v_prev, dt_prev,
                                                                factorization, xtol)
        chord_steps += by_chord
        iterations += outcome.niter
        if outcome.status != StaticStatus.CONVERGED:
            rejected += 1
            if h <= dt_min * (1 + 1e-12):
                residual = float(np.max(np.abs(outcome.scaled_residual))) if len(outcome.scaled_residual) else math.nan
                status = (DynamicStatus.EULER_SINGULARITY if outcome.status == StaticStatus.EULER_SINGULARITY
                          else DynamicStatus.STEP_FAILED)
                message = (f"{status.message} at t = {t:.6g} s (step {h:.3g} s, scaled residual "
                           f"{residual:.3e}): {outcome.message}")
                break
            dt = max(0.5 * h, dt_min)
            continue
        w_next, v_next = advanced
        error = None
        scale_next = disc.state_scale(disc.pack(w_next))
        if adaptive:
            est = time_error(v_prev, v_n, v_next, dt_prev or h, h, constant)
            if est is not None:
                scale = group_floor(np.maximum(running_scale, scale_next), None, groups=groups)
                ratio = np.where(disc.differential[:, None], est / scale[:, None], 0.0)
                worst = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
                error = float(ratio[worst]) / tol
                if error > 1.0 and h > dt_min * (1 + 1e-12):
                    rejected += 1
                    dt = max(h * max(MIN_FACTOR, SAFETY * error ** (-1.0 / 3.0)), dt_min)
                    continue
        # accepted
        running_scale = np.maximum(running_scale, scale_next)
        if outputs is not None:
            while next_out < len(outputs) and outputs[next_out] <= t + h * (1 + 1e-12):
                tau = outputs[next_out]
                emit(tau, *hermite(min(max((tau - t) / h, 0.0), 1.0), w_n, v_n, w_next, v_next, h))
                next_out += 1
        v_prev, dt_prev = v_n, h
        w_n, v_n = w_next, v_next
        t = t + h
        steps += 1
        dt_smallest = h if dt_smallest is None else min(dt_smallest, h)
        dt_largest = h if dt_largest is None else max(dt_largest, h)
        if keep_history:
            entry = {"t": t, "dt": h, "error": error, "newton": outcome.niter}
            if error is not None:
                entry["limited_by"] = (disc.states[worst[0]], float(disc.s[worst[1]]))
            history.append(entry)
        if outputs is None:
            emit(t, w_n, v_n)
        if step_observer is not None:
            stop_requested = bool(step_observer(t, w_n, v_n)) or stop_requested
        if progress is not None:
            progress(t, steps, rejected)
        if adaptive and error is not None:
            factor = MAX_FACTOR if error == 0.0 else min(MAX_FACTOR, max(MIN_FACTOR, SAFETY * error ** (-1.0 / 3.0)))
            if KEEP_LOW <= factor <= KEEP_HIGH and h == dt:
                factor = 1.0   # keep the step, and with it kappa and the LU of the chord iterations
            dt = min(max(h * factor, dt_min), dt_max)
        elif adaptive:
            dt = h          # first step: no estimate yet
        else:
            dt = min(dt, dt_max)
    if status == DynamicStatus.COMPLETED:
        message = f"reached t = {t:.6g} s in {steps} steps ({rejected} rejected)"
    return DynamicResult(status, message, t, np.array(times), np.array(states) if observer is None else None,
                         disc.s.copy(), steps, rejected, iterations, time.perf_counter() - start,
                         (w_n, v_n), history, disc, chord_steps, dt_smallest, dt_largest)
