r"""Linear dynamics about a static state: modes, stability and root loci (seed II.112, II.14).

The seed closes II.14 with the programme this module carries out: "the linear
dynamic equation of compliant risers can be obtained by subtracting the nonlinear
static equations from the nonlinear dynamic equations ... and linearizing for
small dynamic motions ... around the static configuration".

The linear problem
------------------
A generated dynamic variant (``generated.dynamic2d``, ``generated.dynamic3d``)
gives w_s = f(s, w; p) + A(s; p)·w_t (II.112).  With w = w0(s) + w1(s) e^{λt} and
f(s, w0) = w0_s (the static state, velocities zero),

    w1_s = J(s)·w1 + λ A(s)·w1,       J = ∂f/∂w at (s, w0(s)),

where J is the generated ``jac`` and A the generated ``A`` (neither is re-typed
here).  N linear homogeneous end conditions close it (:class:`LinearBC`), each

    k_a·w1(a) + k_b·w1(b) = λ (m_a·w1(a) + m_b·w1(b)),

a λ-dependent row being needed where a kinematic relation ties a rate to a
displacement, e.g. ω1 = λ φ1 at a pinned end (II.133).  Helpers build the usual
rows: :func:`zero` (w1_i = 0), :func:`kinematic_rows` (velocities and angular
velocities of an end whose position is fixed), :func:`support_rows`
(pinned / clamped / free / sliding ends) and :func:`linearise` (the linearisation
of a nonlinear static :class:`~solvers.problem.BoundaryCondition` by its
analytic Jacobian or by central finite differences, e.g. a dead end load).

Why these end conditions (2-D; 3-D the same with three of each)
---------------------------------------------------------------
The states x, y, s* and the velocities v are tied by the model only through
their s-derivatives (II.125–II.128 are the s-derivative of v = C·r_t, II.119),
and ω only through ω_s = Ω_t (II.129).  So each relation holds everywhere if it
holds at one end: there one imposes v1 = λ C0·r1 (here r1 = 0, v1 = 0: a fixed
end) and ω1 = λ E0·θ1 (θ the Euler angles, E0 the matrix of ω = E(θ)·θ_t, which is
the inverse of the generated d θ_s/d Ω).  At the other end the positions are
prescribed, not the velocities: v1(b) = λ C0 r1(b) then follows, and at λ = 0 the
pencil reduces to the linearised static problem, so that divergence is exactly a
zero eigenvalue (with v1(b) = 0 instead, λ = 0 would be a spurious eigenvalue).

Discretisation: rectangular Chebyshev collocation
-------------------------------------------------
On each segment every state is represented by its values at the n + 1
Chebyshev–Lobatto points (degree-n polynomial); the ODE is imposed at the n
Chebyshev–Gauss points of the same segment, through the barycentric resampling
matrix P (n × (n+1)) — Driscoll & Hale, "Rectangular spectral collocation",
IMA J. Numer. Anal. 36 (2016) 108–132.  Per segment and state this leaves one
row; the N(S−1) continuity conditions at the S − 1 joins and the N end
conditions fill them exactly.  At a join where the rigidity jumps the bending
moment EI_e·Ω (EI_e = EI − c² J_i, II.109–II.111) is continuous rather than Ω
(``moment_continuity``).  For the smooth coefficients of a segment the
eigenvalues converge exponentially in n.

The pencil K x = λ M x is real; M is singular (the static rows of A vanish, and
the continuity and most end rows have no λ), so it has infinite eigenvalues.
They are harmless: shift-invert Arnoldi works with θ = 1/(λ − σ) on the operator
(K − σM)⁻¹ M, for which they are θ = 0, and the dense QZ solver
(``scipy.linalg.eig``) returns them with β = 0, and they are dropped.  The
pencil is equilibrated (Ruiz scaling of K) before either solver; that is a
diagonal equivalence and changes no eigenvalue.

Results, stability, root loci
-----------------------------
:func:`solve_modes` returns the k eigenvalues nearest a shift σ (ARPACK
shift-invert, or every one by dense QZ) with their modes as callables in the
seed's states and as displacements (δx, δy[, δz]) — the linearised position
states.  :func:`classify` gives the verdict: *stable*; *divergence* (the most
unstable eigenvalue is real: it came through λ = 0); *flutter* (a complex pair
with Re λ > 0).  :func:`trace` computes root loci against a parameter (any
callable value -> LinearProblem, so the static state may follow the parameter,
as the effective tension follows c), :func:`threshold` locates a divergence or
flutter onset to a stated tolerance (brentq on a smooth growth function, or
bisection on the verdict at a coalescence), :func:`find_thresholds` all of
them along a trace.

The static state is an input: one callable w0(s) -> (N, M) per segment.  For a
straight configuration it is known in closed form; a curved riser's comes from
the static solver (``solvers.collocation.solve_static(...).sol``), mapped to the
dynamic states by :func:`static_to_dynamic`.

Units: SI (s in m, λ in 1/s).  Frequencies ω = Im λ [rad/s], growth Re λ [1/s].

Modules
-------
N states, S segments, degree n per segment: the unknowns are S N (n + 1).

:mod:`.chebyshev` -- Chebyshev tools
    Input:  the degree n.  Output: Lobatto nodes (n + 1,), Gauss points (n,),
            barycentric weights (n + 1,), the resampling (n, n + 1) and
            differentiation (n + 1, n + 1) matrices.
:mod:`.conditions` -- linear end conditions and linearisation
    Input:  a generated dynamic variant, an end, the static state there.
    Output: :class:`LinearBC` rows (k_a, k_b, m_a, m_b of shape (N,) each);
            a static solution mapped to the dynamic states, s (M,) -> (N, M).
:mod:`.discretisation` -- the linear problem and its pencil
    Input:  a :class:`LinearProblem` (variant, segments, w0(s), N rows), n.
    Output: a :class:`Discretization`: the equilibrated pencil K, M
            (S N (n + 1) square, sparse) and its column scaling.
:mod:`.eigen` -- eigen-solution and stability
    Input:  a LinearProblem or Discretization, k, the shift σ.
    Output: a :class:`ModesResult` (eigenvalues (k,), modes as callables
            s (M,) -> (N, M)); :func:`classify`: a :class:`Stability` verdict.
:mod:`.loci` -- root loci and thresholds
    Input:  value -> LinearProblem, parameter values (P,) or a bracket.
    Output: a :class:`TraceResult` (eigenvalues (P, k), verdicts (P,)); a
            located :class:`Threshold`.
:mod:`.response` -- steady harmonic response
    Input:  a LinearProblem or Discretization, omega, a forcing g(s) per segment
            (s (M,) -> (N, M)).
    Output: a :class:`HarmonicResponse` (w1(s) of w1_s = J w1 + i omega A w1 + g).
"""
from .chebyshev import barycentric_weights, chebyshev_gauss, chebyshev_lobatto, differentiation_matrix, \
    interpolation_matrix
from .conditions import (SUPPORT_KINDS, LinearBC, combination, kinematic_rows, linearise, rotation_matrix_rates,
                         static_to_dynamic, support_rows, zero)
from .discretisation import Discretization, LinearProblem, discretize
from .eigen import GROWTH_RTOL, REAL_RTOL, SCALE_FLOOR, ModesResult, Stability, classify, solve_modes
from .loci import Threshold, TraceResult, find_thresholds, growth_function, threshold, trace, vary_parameter
from .response import HarmonicResponse, collocation_points, forcing_vector, harmonic_response

__all__ = [
    "chebyshev_lobatto", "chebyshev_gauss", "barycentric_weights", "interpolation_matrix",
    "differentiation_matrix", "GROWTH_RTOL", "SCALE_FLOOR", "REAL_RTOL", "LinearBC", "zero", "combination",
    "rotation_matrix_rates", "kinematic_rows", "support_rows", "SUPPORT_KINDS", "linearise", "static_to_dynamic",
    "LinearProblem", "Discretization", "discretize", "Stability", "classify", "ModesResult", "solve_modes",
    "TraceResult", "trace", "vary_parameter", "Threshold", "growth_function", "threshold", "find_thresholds",
    "HarmonicResponse", "collocation_points", "forcing_vector", "harmonic_response",
]
