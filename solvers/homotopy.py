"""Factor homotopy: reach a hard static problem through easier ones, lambda rising to 1.

Input: ``problem_at(lambda)`` -> the :class:`~solvers.problem.StaticProblem`
with some of its parameters multiplied by lambda (:func:`scaled_params_problem`),
a start lambda, and the first guess for the problem there; output: a
:class:`HomotopyResult` with the solution at lambda = 1 (or None), the lambdas
solved on the way and the Newton iterations spent.

Natural-parameter continuation in the factor: each step starts from the last
solution (the first from ``first_guess`` of *that* problem) and is solved to a
looser tolerance (the path only needs to be followed); lambda grows by
``factor`` per step; a failed step (or one the caller's ``accept`` refuses) is
retried with the square root of the factor, and a failed first step from a
lambda factor^2 smaller.  Nothing here
knows what the parameters mean: the caller chooses them (bending stiffness,
contact stiffness, ...) and where to start.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Sequence

import numpy as np

from .collocation import StaticResult, solve_static
from .problem import StaticProblem

#: Factor on lambda per step (shrunk by its square root after a failed step), the
#: smallest factor before giving up, and the smallest lambda tried.
FACTOR = 4.0
MIN_FACTOR = 1.05
MIN_LAMBDA = 1e-10


@dataclasses.dataclass(frozen=True)
class HomotopyResult:
    """The outcome of :func:`factor_homotopy`.

    Attributes
    ----------
    result : StaticResult or None
        The solution at lambda = 1; None when the path could not be followed.
    lambdas : list of float
        The lambdas solved, in order.
    newton_iterations : int
        Over every step, failed ones included.
    reason : str
        Why the path could not be followed ("" when it was, or when there was nothing to follow).
    """

    result: StaticResult | None
    lambdas: list
    newton_iterations: int
    reason: str = ""

    @property
    def success(self) -> bool:
        return self.result is not None


def _scaled_value(value, factor: float):
    if callable(value):
        return lambda s, v=value: factor * np.asarray(v(s), dtype=float)
    return factor * float(value)


def scaled_params_problem(problem: StaticProblem, names: Sequence[str], lam: float) -> StaticProblem:
    """The problem with the segment parameters ``names`` (those present) multiplied by ``lam``."""
    segments = [dataclasses.replace(seg, params={**seg.params, **{n: _scaled_value(seg.params[n], lam)
                                                                  for n in names if n in seg.params}})
                for seg in problem.segments]
    return dataclasses.replace(problem, segments=segments)


def factor_homotopy(problem_at: Callable[[float], StaticProblem], first_guess: Callable[[StaticProblem], Any],
                    lam: float, tol: float, step_tol: float, solve_options: dict | None = None,
                    report: Callable[[float, StaticResult], None] | None = None,
                    accept: Callable[[StaticResult, StaticResult], bool] | None = None) -> HomotopyResult:
    """Follow the problems ``problem_at(lambda)`` from ``lam`` up to lambda = 1.

    Parameters
    ----------
    problem_at : callable float -> StaticProblem
    first_guess : callable StaticProblem -> guess
        The guess (any form :func:`solvers.collocation.solve_static` takes) for
        the first problem solved.
    lam : float
        Start value of lambda; >= 1 means there is nothing to follow (result None).
    tol : float
        Tolerance of the last step, at lambda = 1.
    step_tol : float
        Tolerance of the intermediate steps (at least ``tol``).
    solve_options : dict, optional
        Further keyword arguments of ``solve_static`` (order, max_nodes, progress).
    report : callable (lambda, result), optional
        Called after every step.
    accept : callable (result, previous result) -> bool, optional
        Asked of every converged step after the first: False makes it a failed step (retried
        with a smaller factor), e.g. a step that left the path for another branch.

    Returns
    -------
    HomotopyResult
    """
    options = dict(solve_options or {})
    if lam >= 1.0:
        return HomotopyResult(None, [], 0)
    done: list[float] = []
    newton = 0
    factor = FACTOR
    last = None
    current = None
    while True:
        problem = problem_at(lam)
        start = current if current is not None else first_guess(problem)
        result = solve_static(problem, start, tol=tol if lam >= 1.0 else max(tol, step_tol), **options)
        newton += int(result.niter)
        if report is not None:
            report(lam, result)
        refused = result.success and current is not None and accept is not None and not accept(result, current)
        if result.success and not refused:
            done.append(lam)
            if lam >= 1.0:
                return HomotopyResult(result, done, newton)
            last, current = lam, result
            lam = min(1.0, lam * factor)
            continue
        if last is None:  # not even the first step: start further from the target
            lam /= FACTOR ** 2
            if lam < MIN_LAMBDA:
                return HomotopyResult(None, done, newton, f"no start solved down to lambda = {lam * FACTOR ** 2:.3g} "
                                                          f"({result.message})")
            continue
        factor = math.sqrt(factor)
        if factor < MIN_FACTOR:
            why = "left the path (another branch)" if refused else f"did not solve ({result.message})"
            return HomotopyResult(None, done, newton, f"stuck at lambda = {last:.3g}: the step to {lam:.3g} {why}")
        lam = min(1.0, last * factor)
