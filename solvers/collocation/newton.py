"""Stage 5 of :mod:`solvers.collocation`: damped Newton on the collocation equations.

Input: a :class:`~.discretisation.Discretization` and a first iterate U0 (n,).
Output: a :class:`NewtonOutcome` -- the last iterate U (n,), its
:class:`~.status.StaticStatus` (CONVERGED, NEWTON_FAILED, SINGULAR_JACOBIAN or
EULER_SINGULARITY), the scaled residual (n,), the history of the iterations,
the last factorisation (stage 4, for the global error estimate of stage 6) and
the observed quadratic-convergence constant (for the next mesh).
"""
from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING, Callable, NamedTuple

import numpy as np

from .linalg import factorize
from .parameters import ParamOverrides
from .scaling import euler_singularity
from .status import StaticStatus

if TYPE_CHECKING:
    from .discretisation import Discretization

#: Armijo constant of the line search: accept a step that reduces the scaled
#: residual norm by at least this fraction of what the linear model predicts.
ARMIJO = 1e-4
#: Smallest damping factor tried before the line search gives up (10 halvings).
MIN_DAMPING = 2.0 ** -10
#: Newton rescales (state and row scales) at a fresh Jacobian once some state's
#: scale has changed by more than this factor since the last scaling.
RESCALE_FACTOR = 10.0
#: Newton stops once the predicted error of the iterate is this factor below xtol.
PREDICTION_SAFETY = 10.0
#: Steps below this are at round-off and say nothing about the convergence rate.
KAPPA_MIN_STEP = 1e-8
#: The LU is kept for the next step (a chord step) after a full step no larger
#: than this (scaled): the Jacobian then changes by a fraction of that size and
#: the chord iteration contracts by about as much.
REUSE_MAX_STEP = 0.5
#: A chord step that contracts worse than this gets a fresh Jacobian next.
REUSE_MAX_CONTRACTION = 0.25
#: A scaled residual (each row over sum_c |J_rc| scale_c) at or below this is round-off (~45 ulps of
#: the rows' terms): an iterate there whose line search cannot descend is converged -- no step can
#: improve it.  Its Newton step can still be large in a state whose scale is at its floor (measured:
#: a straight vertical rod's curvature at the 1e-8 rad/m floor, its clamped top pitched: residual
#: 8e-17, scaled step 8e-6, i.e. 8e-14 rad/m), which the line search took for a failure.
ROUNDOFF_RESIDUAL = 1e-14


class NewtonOutcome(NamedTuple):
    """What :func:`newton` returns.

    Attributes
    ----------
    U : ndarray, shape (n,)
        Last iterate (the solution when the status is CONVERGED).
    status : StaticStatus
        CONVERGED, NEWTON_FAILED, SINGULAR_JACOBIAN or EULER_SINGULARITY.
    message : str
    niter : int
        Iterations (Newton and chord steps).
    scaled_residual : ndarray, shape (n,)
        Residual of U, each row divided by sum_c |J_rc| scale_c at U0.
    history : list of dict
        Per iteration: ``iteration``, ``step`` (scaled inf-norm of the full
        step), ``damping``, ``residual`` (scaled inf-norm after it),
        ``fresh_jacobian`` (False for a chord step), ``predicted_error``.
    factorization : CondensedLU or None
        The last LU factorisation (converged runs), for
        :func:`.estimates.global_error`.
    kappa : float or None
        Observed quadratic-convergence constant (for the next solve).
    """

    U: np.ndarray
    status: StaticStatus
    message: str
    niter: int
    scaled_residual: np.ndarray
    history: list
    factorization: object = None
    kappa: float | None = None


def quiet_floating_point(fn):
    """Run ``fn`` with floating-point warnings off: the solver checks for non-finite
    values itself (trial steps onto theta = pi/2, line-search overshoots) and
    reports them as statuses."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)
    return wrapper


@quiet_floating_point
def newton(disc: Discretization, U0: np.ndarray, xtol: float = 1e-10, max_iter: int = 30,
           progress: Callable[[str, dict], None] | None = None,
           param_overrides: ParamOverrides | None = None, kappa: float | None = None,
           predict: bool = True, reuse_jacobian: bool = True) -> NewtonOutcome:
    """Damped Newton on ``disc.residual(U) = 0`` with the analytic Jacobian.

    In scaled variables (see :class:`.linalg.CondensedLU`) each step solves the linear
    system and is damped by backtracking until the 2-norm of the scaled
    residual falls by the Armijo fraction.  After a small full step the LU is
    reused (chord steps) while they contract by REUSE_MAX_CONTRACTION or better.
    Converged when, after a full step, the scaled residual is <= xtol and the
    scaled step is <= xtol or (``predict``) the error left after it is below
    xtol / PREDICTION_SAFETY: kappa * step^2 after a Newton step, with kappa the
    largest step_k / step_{k-1}^2 seen (here or, through ``kappa``, on earlier
    meshes), and theta / (1 - theta) * step after a chord step contracting by theta;
    or when the scaled residual is at round-off (:data:`ROUNDOFF_RESIDUAL`) and the
    line search cannot descend from it.

    Parameters
    ----------
    disc : Discretization
    U0 : ndarray, shape (n,)
    xtol : float
        Scaled step and residual tolerance.
    max_iter : int
    progress : callable (stage, info), optional
        Called with stage ``"newton"`` after every iteration.
    param_overrides : mapping, optional
        Passed to the residual and Jacobian.
    kappa : float, optional
        Quadratic-convergence constant from earlier solves.
    predict : bool
        Allow the predicted-error stop (False: run until the step itself is <= xtol).
    reuse_jacobian : bool
        Allow chord steps (False: a fresh Jacobian every iteration, pure Newton).

    Returns
    -------
    NewtonOutcome
    """
    report = progress or (lambda stage, info: None)
    U = np.array(U0, dtype=float)
    scale = disc.state_scale(U)
    lin = disc.linearisation(U, param_overrides)
    R = lin.R
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(lin.J)) and np.all(np.isfinite(lin.bc_jac))):
        return NewtonOutcome(U, StaticStatus.NEWTON_FAILED,
                             "the residual or Jacobian is not finite at the initial guess", 0, R, [])
    history, previous = [], None   # previous: (step, damping, fresh)
    row_scale, lu, fresh = None, None, True
    singular_full_step = None      # the last full Newton step that landed on theta = +-pi/2

    def failure(message):
        """NEWTON_FAILED, or EULER_SINGULARITY when the full steps were landing on it."""
        if singular_full_step is not None:
            return NewtonOutcome(U, StaticStatus.EULER_SINGULARITY,
                                 f"{message}; its full steps land on the Euler-angle singularity: "
                                 f"{singular_full_step}", iteration, r, history)
        return NewtonOutcome(U, StaticStatus.NEWTON_FAILED, message, iteration, r, history)

    for iteration in range(1, max_iter + 1):
        if fresh:
            if iteration > 1:
                # a guess with a state at zero (the forces of a weightless rod) floors its
                # scale; once the iterate has moved the scales by more than RESCALE_FACTOR,
                # rescale, or the residual norm keeps rows weighted by the guess's floors and
                # its round-off floor stays above xtol (measured: 2.6e-12 > 1e-12)
                new_scale = disc.state_scale(U)
                if np.max(np.abs(np.log(new_scale / scale))) > math.log(RESCALE_FACTOR):
                    scale, row_scale = new_scale, None
            lu = factorize(disc, lin, scale)
            if row_scale is None:
                row_scale = lu.norm_row_scale  # fixed for the line search: comparable norms
            if lu.singular is not None:
                return NewtonOutcome(U, StaticStatus.SINGULAR_JACOBIAN,
                                     f"singular Jacobian at Newton iteration {iteration}: {lu.singular}",
                                     iteration, row_scale * R, history)
        r = row_scale * R
        dz = -lu.solve(lu.row_scale * R)
        if not np.all(np.isfinite(dz)):
            return NewtonOutcome(U, StaticStatus.SINGULAR_JACOBIAN,
                                 f"singular Jacobian at Newton iteration {iteration}: non-finite step",
                                 iteration, r, history)
        step = float(np.max(np.abs(dz)))
        rnorm = float(np.linalg.norm(r))
        damping, full_step_singular = 1.0, None
        while True:
            U_try = U + damping * lu.col_scale * dz
            R_try = disc.residual(U_try, param_overrides)
            if damping == 1.0:
                full_step_singular = euler_singularity(disc.states, disc.s, disc.unpack(U_try),
                                                       disc.segment_of_point)
                singular_full_step = full_step_singular or singular_full_step
            r_try = row_scale * R_try
            finite = bool(np.all(np.isfinite(r_try)))
            if finite and (step <= xtol or np.linalg.norm(r_try) <= (1.0 - ARMIJO * damping) * rnorm):
                break
            damping *= 0.5
            if damping < MIN_DAMPING or not fresh:
                if not fresh:  # a chord step that does not descend: retry with a fresh Jacobian
                    break
                if np.max(np.abs(r)) <= ROUNDOFF_RESIDUAL:
                    return NewtonOutcome(U, StaticStatus.CONVERGED,
                                         f"Newton converged to round-off in {iteration - 1} iterations (scaled "
                                         f"residual {np.max(np.abs(r)):.3e}; the next step, {step:.3e} scaled, is "
                                         f"below what round-off resolves)", iteration - 1, r, history, lu, kappa)
                return failure(f"Newton did not converge: the line search failed at iteration {iteration} "
                               f"(scaled residual {np.max(np.abs(r)):.3e}, scaled step {step:.3e})")
        if not fresh and not (finite and damping == 1.0):
            fresh = True  # rejected chord step: same iterate, new Jacobian (R is U's already)
            lin = disc.linearisation(U, param_overrides, residual=False)
            continue
        U, R, r = U_try, R_try, r_try
        res = float(np.max(np.abs(r)))
        theta = None
        if fresh:
            if damping == 1.0 and previous is not None and previous[1] == 1.0 and previous[2] \
                    and step >= KAPPA_MIN_STEP:
                kappa = max(kappa or 0.0, step / previous[0] ** 2)
            predicted = kappa * step ** 2 if (predict and kappa is not None) else np.inf
        else:
            theta = step / previous[0] if previous is not None and previous[0] > 0 else np.inf
            predicted = theta / (1.0 - theta) * step if (predict and theta < 1.0) else np.inf
        info = {"iteration": iteration, "step": step, "damping": damping, "residual": res,
                "fresh_jacobian": fresh, "predicted_error": predicted}
        history.append(info)
        report("newton", dict(info))
        previous = (step, damping, fresh)
        singular = full_step_singular if damping == 1.0 else \
            euler_singularity(disc.states, disc.s, disc.unpack(U), disc.segment_of_point)
        if singular is not None:
            return NewtonOutcome(U, StaticStatus.EULER_SINGULARITY, singular, iteration, r, history)
        if damping == 1.0 and res <= xtol and (step <= xtol or PREDICTION_SAFETY * predicted <= xtol):
            return NewtonOutcome(U, StaticStatus.CONVERGED, f"Newton converged in {iteration} iterations", iteration, r,
                                 history, lu, kappa)
        fresh = not (reuse_jacobian and damping == 1.0 and step <= REUSE_MAX_STEP
                     and (theta is None or theta <= REUSE_MAX_CONTRACTION))
        if fresh:
            lin = disc.linearisation(U, param_overrides, residual=False)   # R: the line search's
            if not (np.all(np.isfinite(lin.J)) and np.all(np.isfinite(lin.bc_jac))):
                return NewtonOutcome(U, StaticStatus.NEWTON_FAILED,
                                     f"the Jacobian is not finite at Newton iteration {iteration}",
                                     iteration, r, history)
    return failure(f"Newton did not converge in {max_iter} iterations (scaled residual "
                   f"{np.max(np.abs(r)):.3e}, last scaled step {history[-1]['step']:.3e})")
