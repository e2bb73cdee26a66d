"""Lobatto IIIA collocation for the static riser boundary-value problem (II.15, II.118).

The static problem is w_s = f(s, w; p) (+ q(s)) on the segments of a
:class:`~solvers.problem.StaticProblem`, with N scalar boundary conditions on
w(start), w(end).  :func:`solve_static` is the one entry point; it is built, in
the style of scipy's ``_bvp.py``, from small functions and a few classes, one
module per stage (N states, P collocation points, n = N P unknowns, m mesh
intervals, K stages):

Stage 1: the tableau (:mod:`.tableau`)
    Input:  the order 2K - 2 at the mesh points (even, 2..12).
    Output: a :class:`LobattoTableau` -- the K-stage Lobatto IIIA method,
            K = order/2 + 1, built numerically from the Gauss-Lobatto nodes
            by integrating their Lagrange polynomials exactly.
Stage 2: scaling (:mod:`.scaling`)
    Input:  states (N, M), their SI units, the riser length.
    Output: per-state scales (N,), the yardstick of every tolerance
            (:func:`state_scales`, :func:`absolute_floors`); a message when
            theta reaches +-pi/2 (:func:`euler_singularity`), else None.
Stage 3: the discretisation (:mod:`.discretisation`, :mod:`.parameters`)
    Input:  the problem, a mesh (m + 1,), the order.
    Output: a :class:`Discretization` -- the nonlinear algebraic system on
            that mesh: residual (n,), analytic sparse Jacobian (n, n)
            (vectorised COO assembly from precomputed index arrays),
            parameter derivatives (n,), and from U (n,) the piecewise
            polynomial :class:`CollocationSolution`.  Public: the
            continuation and bifurcation code (:mod:`solvers.continuation`)
            is built on exactly this API.
Stage 4: the linear algebra (:mod:`.linalg`)
    Input:  a Discretization, its :class:`Linearisation` at U, scales (N,).
    Output: a factorisation (:func:`factorize`) of the scaled,
            row-equilibrated Jacobian -- one banded LAPACK LU of the whole
            system (:class:`BandedLU`) or, for large stage blocks,
            condensation of the interior stages (:class:`CondensedLU`) --
            solving (n,) -> (n,).
Stage 5: Newton (:mod:`.newton`)
    Input:  a Discretization, a first iterate U0 (n,).
    Output: a :class:`NewtonOutcome` (U (n,), :class:`StaticStatus`, the
            last factorisation): damped Newton (Armijo backtracking) in
            scaled variables, reusing the LU for chord steps while they
            contract fast.
Stage 6: error estimates (:mod:`.estimates`)
    Input:  a Discretization, its solution U (n,) (and Newton's
            factorisation).
    Output: the local error of every interval from the linearised defect
            equation (indicators (m,), local errors (N, m)), the global error
            (N, P) they cause, propagated through the collocation equations,
            and the kinks of f(s, u(s)) inside given intervals (I,).
Stage 7: the mesh (:mod:`.mesh`)
    Input:  per-segment meshes (m_k + 1,), local errors (m,), a threshold.
    Output: the new meshes: :func:`adapt_mesh` splits the intervals above the
            threshold, merges pairs far below it; the number of pieces uses
            the local order each interval showed after its last split
            (:func:`observed_orders`: ~2 at a kink of the load, 2K - 1 where
            the solution is smooth), and at a located kink graded points
            resolve it in one cycle.
Stage 8: the driver (:mod:`.driver`)
    Input:  the problem, a guess, tol.
    Output: a :class:`StaticResult`: guess -> Newton -> error estimate ->
            adapt, until the global estimate is below tol (the threshold is
            lowered when the global estimate stalls).

The scheme
----------
On a mesh interval [s_i, s_i + h] with stage nodes s_i + c_j h (c_1 = 0 <
... < c_K = 1, the Gauss-Lobatto points), the collocation polynomial u of degree
K satisfies u(s_i) = Y_1 and u'(s_i + c_j h) = f(s_i + c_j h, u(s_i + c_j h)) for
j = 1..K.  The unknowns are the stage values Y_j = u(s_i + c_j h) (the end values
Y_1, Y_K shared with the neighbouring intervals of the same segment), and the
equations are

    Y_j - Y_1 - h sum_l A_jl f(Y_l) = 0,   j = 2..K,   A_jl = int_0^{c_j} L_l,

with L_l the Lagrange polynomials on the nodes c.  The error at the mesh points
is O(h^(2K-2)) (superconvergence); between mesh points u is accurate to O(h^(K+1))
(the stage order).

Scaling
-------
Tensions are ~1e6 N and curvatures ~1e-3 rad/m in the same vector, so every
tolerance is relative to a per-state scale (:func:`state_scales`): the largest
magnitude of that state on the current solution, but at least 1e-6 times the
largest state of the same SI unit (so that z is measured against x and y, theta
against phi, ...), and a curvature at least 1e-6 rad per riser length
(:func:`absolute_floors`).  Newton solves the system with its columns scaled by
the state scales and its rows equilibrated (every row's scaled entries sum to 1).

Units are SI throughout (s in m).
"""
from .discretisation import MOMENT_RIGIDITY, CollocationSolution, Discretization
from .driver import Residuals, StaticResult, solve_static
from .linalg import BandedLU, CondensedLU, Linearisation, factorize
from .mesh import adapt_mesh, cap_intervals, observed_orders
from .newton import NewtonOutcome, newton
from .parameters import segment_values
from .scaling import EULER_COS_THRESHOLD, absolute_floors, euler_singularity, state_scales
from .status import StaticStatus
from .tableau import LobattoTableau, gauss_lobatto_nodes, lagrange_basis, lagrange_primitive, lobatto_tableau

__all__ = [
    "LobattoTableau", "lobatto_tableau", "gauss_lobatto_nodes", "lagrange_basis", "lagrange_primitive",
    "state_scales", "Discretization", "CollocationSolution", "NewtonOutcome", "newton", "adapt_mesh", "cap_intervals",
    "observed_orders", "absolute_floors",
    "Residuals", "StaticResult", "solve_static", "euler_singularity", "Linearisation", "CondensedLU",
    "EULER_COS_THRESHOLD",
    "StaticStatus", "BandedLU", "factorize", "MOMENT_RIGIDITY", "segment_values",
]
