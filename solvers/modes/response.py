"""Steady harmonic response of a linear problem of :mod:`solvers.modes` (II.112 driven at one frequency).

Input: a :class:`~.discretisation.LinearProblem` (or its :class:`~.discretisation.Discretization`),
a circular frequency omega [rad/s] and a distributed forcing g(s), one callable per segment,
s (M,) -> (N, M) complex.  Output: a :class:`HarmonicResponse`: the complex amplitude w1(s) of
the steady state w = w0(s) + Re[w1(s) e^{i omega t}] of

    w1_s = J(s) w1 + i omega A(s) w1 + g(s),

with the problem's N homogeneous end conditions at lambda = i omega, i.e. the pencil of the
modes at lambda = i omega with a right-hand side: (K - i omega M) x = b, where b holds g at
each segment's Chebyshev-Gauss points in the rows of the collocated ODE and zero in the join
and end rows (:meth:`~.discretisation.Discretization.collocation_row`).  The same
discretisation and end conditions as the modes, so the response is the modal sum
sum_j phi_j (psi_j^H b) / (i omega - lambda_j) of those eigenpairs (psi the left eigenvectors)
wherever i omega is not an eigenvalue.

A load per unit length enters g through the force-balance rows of the generated variant, e.g.
g = f(s, w0; p + dp) - f(s, w0; p) for a load parameter dp on which f is linear
(the caller's choice; this module only solves).
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import numpy as np
from scipy.sparse.linalg import splu

from .chebyshev import chebyshev_gauss
from .conditions import KINEMATIC_NAMES, variant_dimension
from .discretisation import Discretization, LinearProblem, discretize
from .eigen import nodal_function


def collocation_points(disc: Discretization, segment: int) -> np.ndarray:
    """The n Chebyshev-Gauss points of ``segment`` in s [m], shape (n,), in the order of its rows."""
    seg = disc.problem.segments[segment]
    return seg.s0 + 0.5 * (chebyshev_gauss(disc.n) + 1.0) * (seg.s1 - seg.s0)


def forcing_vector(disc: Discretization, forcing: Sequence[Callable[[np.ndarray], np.ndarray]]) -> np.ndarray:
    """b (size,) complex: g_k(s) of each segment k at its collocation points in its ODE rows, 0 elsewhere.

    ``forcing``: one callable per segment, s (n,) -> (N, n) (the inhomogeneous term of w1_s).
    """
    N = len(disc.problem.module.STATES)
    if len(forcing) != len(disc.problem.segments):
        raise ValueError(f"forcing: expected one callable per segment ({len(disc.problem.segments)}), "
                         f"got {len(forcing)}")
    b = np.zeros(disc.size, dtype=complex)
    for k, g in enumerate(forcing):
        s = collocation_points(disc, k)
        values = np.asarray(g(s), dtype=complex)
        if values.shape != (N, disc.n):
            raise ValueError(f"forcing of segment {k}: expected shape {(N, disc.n)}, got {values.shape}")
        for i in range(N):
            r0 = disc.collocation_row(k, i)
            b[r0:r0 + disc.n] = values[i]
    return b


@dataclasses.dataclass(frozen=True)
class HarmonicResponse:
    """The steady response amplitude w1 of a linear problem driven at omega.

    Attributes
    ----------
    omega : float
        Circular frequency [rad/s]; the response is Re[w1(s) e^{i omega t}].
    vector : ndarray, shape (size,) complex
        Unscaled nodal values (:meth:`Discretization.states_at_nodes`).
    discretization : Discretization
    residual : float
        max |(K - i omega M) x - b| / max |b| of the equilibrated system after the solve.
    """

    omega: float
    vector: np.ndarray
    discretization: Discretization
    residual: float

    def states(self, s: np.ndarray) -> np.ndarray:
        """w1 at s [m] (M,), shape (N, M) complex, in the variant's STATES."""
        disc = self.discretization
        return nodal_function(disc, disc.states_at_nodes(self.vector))(s)

    def displacement(self, s: np.ndarray) -> np.ndarray:
        """(x1, y1) or (x1, y1, z1) at s [m] (M,), shape (dim, M) complex [m]."""
        mod = self.discretization.problem.module
        names = KINEMATIC_NAMES[variant_dimension(mod)]
        return self.states(s)[[mod.STATE_INDEX[q] for q in names["positions"]]]


def harmonic_response(problem: LinearProblem | Discretization, omega: float,
                      forcing: Sequence[Callable[[np.ndarray], np.ndarray]], n: int = 32) -> HarmonicResponse:
    """Solve (K - i omega M) x = b for the forcing g (module docstring).

    Parameters
    ----------
    problem : LinearProblem or Discretization
        A Discretization is used as is (n is then ignored).
    omega : float
        Circular frequency [rad/s] (0: the linearised static deflection under g).
    forcing : sequence of callable
        One per segment: s (M,) [m] -> g (N, M), real or complex.
    n : int
        Polynomial degree per segment.

    Returns
    -------
    HarmonicResponse

    Raises
    ------
    ValueError
        When K - i omega M is singular (i omega is an eigenvalue: an undamped resonance, or a
        motion the end conditions leave free at omega = 0).
    """
    disc = problem if isinstance(problem, Discretization) else discretize(problem, n)
    r = disc.row_scale if disc.row_scale is not None else np.ones(disc.size)
    rhs = r * forcing_vector(disc, forcing)
    shifted = (disc.K - 1j * float(omega) * disc.M).astype(complex).tocsc()
    try:
        lu = splu(shifted)
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
        raise ValueError(f"K - i omega M is singular at omega = {omega:g} rad/s: i omega is an eigenvalue "
                         f"(an undamped resonance, or a motion the end conditions leave free); ({exc})") from None
    x = lu.solve(rhs)
    # one step of iterative refinement, as for the shift-invert of the modes (eigen._arpack)
    x = x + lu.solve(rhs - shifted @ x)
    scale = max(float(np.max(np.abs(rhs))), 1e-300)
    residual = float(np.max(np.abs(shifted @ x - rhs))) / scale
    return HarmonicResponse(omega=float(omega), vector=x * disc.col_scale, discretization=disc, residual=residual)
