"""Time integration of the generated dynamic systems (seed II.112-II.116, II.15, II.16).

The dynamic problem is w_s = f(s, w; p) + A w_t on the segments of a generated
dynamic variant, with time-dependent end conditions (II.15) and the static
state as initial condition (II.16).  :func:`integrate` is the one entry point;
it is built from one module per stage:

Stage 1: the scheme (:mod:`.schemes`)
    Input:  the spectral radius rho_inf in [0, 1].
    Output: a :class:`GeneralizedAlpha` -- the coefficients am, af, gamma of
            the generalised-alpha method for first-order systems (Jansen,
            Whiting & Hulbert 2000), second order, with numerical dissipation
            of the high frequencies set by rho_inf (Gobat & Grosenbaugh 2001),
            and its local error constant (:func:`error_constant`).
Stage 2: the step (:mod:`.step`)
    Input:  a :class:`DynamicProblem`, a mesh in s, the collocation order.
    Output: a :class:`StepDiscretization` -- the Lobatto IIIA collocation of
            the statics (:mod:`solvers.collocation`), whose equations are
            those of one generalised-alpha step once its time, step and
            history are set: a static-like solve of a modified right-hand
            side, by the statics' Newton and banded/condensed LU.
Stage 3: the time loop (:mod:`.driver`)
    Input:  the problem, the mesh, the initial state and rates, t_end, tol.
    Output: a :class:`DynamicResult` -- the states at the output times (or
            streamed to an observer), steps, rejected steps, Newton
            iterations, wall time, status and message.  The step size
            follows a local time-error estimate c dt^3 |W'''|; a failed
            Newton halves the step.

Units are SI (s in m, t in s).
"""
from .driver import DynamicResult, DynamicStatus, SettleError, hermite, integrate, time_error
from .problem import DynamicProblem, LoadFunction, TimeBoundaryCondition, prescribed_state
from .schemes import DEFAULT_RHO_INF, SCHEMES, GeneralizedAlpha, amplification_matrix, error_constant
from .step import StepDiscretization

__all__ = [
    "integrate", "DynamicResult", "DynamicStatus", "SettleError", "hermite", "time_error",
    "DynamicProblem", "TimeBoundaryCondition", "prescribed_state", "LoadFunction",
    "GeneralizedAlpha", "DEFAULT_RHO_INF", "SCHEMES", "amplification_matrix", "error_constant",
    "StepDiscretization",
]
