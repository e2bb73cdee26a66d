"""Lobatto IIIA collocation for the static riser boundary-value problem (II.15, II.118).

The static problem is w_s = f(s, w; p) (+ q(s)) on the segments of a
:class:`~solvers.problem.StaticProblem`, with N scalar boundary conditions on
w(start), w(end).  :func:`solve_static` is the one entry point; it is built, in
the style of scipy's ``_bvp.py``, from small functions and a few classes:

1. :func:`lobatto_tableau` (order -> :class:`LobattoTableau`): the K-stage
   Lobatto IIIA collocation method, K = order/2 + 1, built numerically from the
   Gauss-Lobatto nodes by integrating their Lagrange polynomials exactly.
2. :class:`Discretization` (problem, mesh, order): the nonlinear algebraic
   system on a fixed mesh -- residual, analytic sparse Jacobian (vectorised COO
   assembly from precomputed index arrays), parameter derivatives, the local
   and global error estimates and the piecewise-polynomial solution.  Public:
   the continuation and bifurcation code (:mod:`solvers.continuation`) is built
   on exactly this API.
3. :func:`newton` (discretization, U0 -> :class:`NewtonOutcome`): damped Newton
   (Armijo backtracking) in scaled variables, with the LU of :func:`factorize`
   -- one banded LAPACK LU of the whole system (:class:`BandedLU`) or, for large
   stage blocks, condensation of the interior stages (:class:`CondensedLU`) --
   reused for chord steps while they contract fast.
4. :meth:`Discretization.interval_errors` and :meth:`Discretization.global_error`:
   the local error of every interval from the linearised defect equation, and
   the global error they cause, propagated through the collocation equations.
5. :func:`adapt_mesh` (meshes, local errors, threshold -> new mesh): splits the
   intervals above the threshold, merges pairs far below it; the number of
   pieces uses the local order each interval showed after its last split
   (:func:`observed_orders`: ~2 at the seabed's kink at touchdown, 2K - 1 where
   the solution is smooth), and the threshold is lowered when the global
   estimate stalls (STALL_RATIO).  In an interval of low observed order the kink
   is located from f(s, u(s)) (:meth:`Discretization.kink_locations`) and graded
   points around it resolve it in one cycle (KINK_GRADING).
6. :func:`solve_static`: guess -> Newton -> error estimate -> adapt, until the
   global estimate is below tol; returns a :class:`StaticResult`.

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
from __future__ import annotations

import dataclasses
import functools
import math
import time
from typing import Callable, Mapping, NamedTuple, Sequence

import numpy as np
import scipy.sparse as sparse
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from .problem import StaticProblem

__all__ = [
    "LobattoTableau", "lobatto_tableau", "gauss_lobatto_nodes", "lagrange_basis", "lagrange_primitive",
    "state_scales", "Discretization", "CollocationSolution", "NewtonOutcome", "newton", "adapt_mesh",
    "observed_orders", "absolute_floors",
    "Residuals", "StaticResult", "solve_static", "euler_singularity", "Linearisation", "CondensedLU",
    "EULER_COS_THRESHOLD",
]

# --------------------------------------------------------------------------- #
# constants (each says why it is that number)                                 #
# --------------------------------------------------------------------------- #
#: |cos theta| below this is treated as the Euler-angle singularity of II.48 and
#: II.50 (1/cos theta): at 1e-8 the rates phi_s, psi_s are amplified by 1e8 and a
#: double-precision solution carries no correct digit of them.
EULER_COS_THRESHOLD = 1e-8

#: A state is measured against at least this fraction of the largest state with
#: the same SI unit (z against x and y, theta against phi): a state that is zero
#: by symmetry then does not demand accuracy relative to its own round-off.
SAME_UNIT_FLOOR = 1e-6
#: Last-resort floor of a state scale (SI units) when a whole unit group is zero.
ABSOLUTE_SCALE_FLOOR = 1e-12

#: Armijo constant of the line search: accept a step that reduces the scaled
#: residual norm by at least this fraction of what the linear model predicts.
ARMIJO = 1e-4
#: Smallest damping factor tried before the line search gives up (10 halvings).
MIN_DAMPING = 2.0 ** -10
#: Newton step tolerance (scaled) as a fraction of the discretisation tolerance:
#: the algebraic error is then negligible beside the discretisation error.
NEWTON_TOL_FRACTION = 1e-2
#: Bounds on that Newton tolerance: below 1e-12 the scaled step is at round-off
#: (cond ~ 1e3..1e4 times eps), above 1e-6 quadratic convergence has barely begun.
NEWTON_TOL_MIN, NEWTON_TOL_MAX = 1e-12, 1e-6
#: A pivot of the equilibrated LU below this fraction of the largest one: the
#: Jacobian is singular to working precision (scaled entries are O(1)).
SINGULAR_PIVOT_RATIO = 1e-14

#: Relative finite-difference step for boundary-condition Jacobians (central
#: differences: error O(step^2) ~ 1e-12, round-off O(eps/step) ~ 2e-11).
BC_FD_STEP = 6e-6
#: Relative step of d_residual_d_param (central differences, same reasoning).
PARAM_FD_STEP = 1e-6

#: The adaptation aims the global error at this fraction of tol: intervals a
#: little below the proportional share are refined too, which saves the cycles
#: that would otherwise each refine a handful of intervals just above it.
TARGET_FRACTION = 0.5
#: A refined interval aims at threshold / SAFETY, so that it passes next time.
REFINE_SAFETY = 2.0
#: A cycle whose global estimate is not below STALL_RATIO times the last one has
#: stalled: the threshold (aimed through the largest local error) is then lowered
#: by STALL_RELAX for this and later cycles.  Why: the global error can be
#: dominated by intervals of modest local error whose error propagates (a pinned
#: end's layer), while the largest local errors sit in strongly damped modes; the
#: split-merge cycle would then keep the estimate constant (measured: lazy-wave
#: scene at tol 1e-8, order 6, stuck at 1.33e-8 for 50 cycles).
STALL_RATIO = 0.5
STALL_RELAX = 0.1
#: ... counted only once both estimates are within this factor of tol: on coarse
#: meshes the estimate itself is unreliable and may grow from one cycle to the next.
STALL_NEAR = 100.0
#: At most this many pieces per interval and cycle: on an under-resolved mesh the
#: error estimate is unreliable, so refinement is spread over several cycles.
MAX_SPLIT = 8
#: An interval whose observed local order (:func:`observed_orders`) falls short of
#: the nominal 2K - 1 by more than this holds a point where the solution is not
#: smooth (the seabed's kink at touchdown shows p ~ 2 against 7 at order 6): its
#: error is dominated by that point, and a uniform split into MAX_SPLIT pieces
#: cuts it only by MAX_SPLIT^p ~ 64 per cycle.
KINK_ORDER_GAP = 2.0
#: Samples of f(s, u(s)) across such an interval, and zoom levels, to locate the
#: kink (:meth:`Discretization.kink_locations`): its place is known to
#: h (2 / KINK_SAMPLES)^KINK_ZOOMS = h / 1024 after two zooms of 64 samples.
KINK_SAMPLES, KINK_ZOOMS = 64, 2
#: A kink is taken as found when the largest second difference of f along the
#: interval exceeds the smaller of those three samples away by this factor: a jump of f' between
#: samples delta apart gives ~ delta [f'], smooth parts ~ delta^2 f'' (a smooth
#: but fast-varying f, a boundary layer of length lambda, gives a ratio
#: ~ exp(3 delta / lambda), ~ 1.5 at delta = h / 64 ~ 1 m); below it the
#: interval is split uniformly only.
KINK_PEAK_RATIO = 20.0
#: Graded points s* +- h KINK_GRADING^k, k = 1..L (L <= KINK_LEVELS), around a
#: located kink s*: the kink then lies in an interval of width 2 h / 8^L, with its
#: error e (2 / 8^L)^p, for about 2 L extra points instead of a uniform split into
#: 8^L; KINK_LEVELS = 3 (h / 512) stays above the location accuracy h / 1024.
KINK_GRADING, KINK_LEVELS = 0.125, 3
#: Two neighbours are merged when their predicted merged local error is below
#: this fraction of the threshold (the merged interval then needs no refinement).
COARSEN_FRACTION = 0.1
#: Adaptation cycles before giving up (each cycle refines at least one interval).
MAX_ADAPT_CYCLES = 60
#: Uniform refinements tried when Newton fails on a (too coarse) mesh.
MAX_NEWTON_RETRIES = 3
#: Default number of intervals of the initial mesh, distributed over the segments.
DEFAULT_INITIAL_INTERVALS = 20


# --------------------------------------------------------------------------- #
# 1. the collocation tableau                                                  #
# --------------------------------------------------------------------------- #
def gauss_lobatto_nodes(stages: int) -> np.ndarray:
    """Gauss-Lobatto nodes on [0, 1].

    Parameters
    ----------
    stages : int
        K >= 2, the number of nodes.

    Returns
    -------
    ndarray, shape (K,)
        0 = c_1 < ... < c_K = 1: the end points and the roots of P'_{K-1} (Legendre).
    """
    if stages < 2:
        raise ValueError(f"stages: expected >= 2, got {stages}")
    legendre = np.polynomial.legendre.Legendre.basis(stages - 1)
    dp, d2p = legendre.deriv(1), legendre.deriv(2)
    interior = np.sort(dp.roots().real)
    for _ in range(3):  # Newton polish of the companion-matrix roots to full precision
        interior = interior - dp(interior) / d2p(interior)
    x = np.concatenate(([-1.0], interior, [1.0]))
    c = 0.5 * (x + 1.0)
    return 0.5 * (c + (1.0 - c[::-1]))  # exact symmetry c_j + c_{K+1-j} = 1


def lagrange_basis(nodes: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Lagrange polynomials on ``nodes`` evaluated at ``t`` (product form).

    Parameters
    ----------
    nodes : ndarray, shape (K,)
    t : array_like, any shape S

    Returns
    -------
    ndarray, shape (K,) + S
        ``out[l]`` = L_l(t), with L_l(nodes[m]) = delta_lm.
    """
    t = np.asarray(t, dtype=float)
    out = np.ones((len(nodes),) + t.shape)
    for l, cl in enumerate(nodes):
        for m, cm in enumerate(nodes):
            if m != l:
                out[l] *= (t - cm) / (cl - cm)
    return out


def lagrange_primitive(nodes: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """int_0^tau L_l(sigma) d sigma, exactly (Gauss-Legendre with K points).

    Parameters
    ----------
    nodes : ndarray, shape (K,)
    tau : array_like, any shape S

    Returns
    -------
    ndarray, shape (K,) + S
    """
    tau = np.asarray(tau, dtype=float)
    k = len(nodes)
    # K Gauss points integrate degree 2K-1 exactly; L_l has degree K-1.
    xg, wg = np.polynomial.legendre.leggauss(k)
    xg, wg = 0.5 * (xg + 1.0), 0.5 * wg
    values = lagrange_basis(nodes, tau[..., None] * xg)  # (K,) + S + (K,)
    return tau * (values @ wg)


def lagrange_primitive_coefficients(nodes: np.ndarray) -> np.ndarray:
    """Coefficients of int_0^tau L_l in powers of (tau - 1/2), from the roots of L_l.

    Centred powers keep the coefficients small (|tau - 1/2| <= 1/2), so the
    dense output keeps ~1e-15 accuracy up to K = 7.

    Parameters
    ----------
    nodes : ndarray, shape (K,)

    Returns
    -------
    ndarray, shape (K, K + 1)
        ``out[l, d]`` = coefficient of (tau - 1/2)^d.
    """
    P = np.polynomial.polynomial
    k = len(nodes)
    out = np.zeros((k, k + 1))
    for l in range(k):
        others = np.delete(nodes, l)
        coeffs = P.polyfromroots(others - 0.5) / np.prod(nodes[l] - others)
        out[l] = P.polyint(coeffs, lbnd=-0.5)
    return out


@dataclasses.dataclass(frozen=True)
class LobattoTableau:
    """The K-stage Lobatto IIIA method (a collocation method), order 2K - 2.

    Attributes
    ----------
    stages : int
        K.
    order : int
        2K - 2, the order at the mesh points.
    c : ndarray, shape (K,)
        Gauss-Lobatto nodes on [0, 1].
    A : ndarray, shape (K, K)
        A[j, l] = int_0^{c_j} L_l (first row zero, last row = b).
    b : ndarray, shape (K,)
        Lobatto quadrature weights.
    primitive_coefficients : ndarray, shape (K, K + 1)
        Coefficients of int_0^tau L_l in powers of (tau - 1/2) (the dense output).
    quad_nodes, quad_weights : ndarray, shape (K + 1,)
        Gauss-Legendre rule on [0, 1] for the error estimate (exact to degree
        2K + 1, beyond the degree 2K - 2 that the Lobatto rule misses).
    quad_primitive : ndarray, shape (K + 1, K)
        int_0^{quad_nodes[q]} L_l: the collocation polynomial at the Gauss nodes.
    quad_basis : ndarray, shape (K + 1, K)
        L_l(quad_nodes[q]): its derivative there.
    quad_A : ndarray, shape (K + 1, K + 1)
        Gauss collocation matrix int_0^{quad_nodes[q]} l_p (l_p: Lagrange on the
        Gauss nodes), for the local linearised error problem.
    quad_eigenvalues : ndarray, complex, shape (K + 1,)
        Eigenvalues mu of quad_A (distinct: quad_A is diagonalisable).
    quad_eigenvectors_inv : ndarray, complex, shape (K + 1, K + 1)
        V^-1 with quad_A = V diag(mu) V^-1.
    quad_end_weights : ndarray, complex, shape (K + 1,)
        quad_weights @ V: the end value in the eigenbasis.
    quad_eigen_keep : ndarray of int
        The eigenvalues to solve for: the real ones and one of each conjugate pair.
    quad_eigen_weight : ndarray, shape like quad_eigen_keep
        2 for a pair (its conjugate contributes the conjugate), 1 for a real one.
    """

    stages: int
    order: int
    c: np.ndarray
    A: np.ndarray
    b: np.ndarray
    primitive_coefficients: np.ndarray
    quad_nodes: np.ndarray
    quad_weights: np.ndarray
    quad_primitive: np.ndarray
    quad_basis: np.ndarray
    quad_A: np.ndarray
    quad_eigenvalues: np.ndarray
    quad_eigenvectors_inv: np.ndarray
    quad_end_weights: np.ndarray
    quad_eigen_keep: np.ndarray
    quad_eigen_weight: np.ndarray

    def primitive(self, tau: np.ndarray) -> np.ndarray:
        """int_0^tau L_l, shape (K, M) for tau of shape (M,) (the dense-output weights)."""
        tau = np.asarray(tau, dtype=float)
        powers = (tau[None, :] - 0.5) ** np.arange(self.stages + 1)[:, None]   # (K+1, M)
        return self.primitive_coefficients @ powers


#: Largest stage count (order 12): more stages buy nothing in double precision.
MAX_STAGES = 7


@functools.lru_cache(maxsize=None)
def lobatto_tableau(order: int) -> LobattoTableau:
    """The Lobatto IIIA tableau of the given (even) order.

    Parameters
    ----------
    order : int
        2, 4, ..., 12 (K = order/2 + 1 stages); 4, 6 and 8 are the useful ones.

    Returns
    -------
    LobattoTableau
    """
    if int(order) != order or order < 2 or order % 2 or order // 2 + 1 > MAX_STAGES:
        raise ValueError(f"order: expected an even integer in 2..{2 * MAX_STAGES - 2} "
                         f"(Lobatto IIIA order 2K-2), got {order!r}")
    k = int(order) // 2 + 1
    c = gauss_lobatto_nodes(k)
    A = lagrange_primitive(c, c).T  # A[j, l] = int_0^{c_j} L_l
    xq, wq = np.polynomial.legendre.leggauss(k + 1)
    xq, wq = 0.5 * (xq + 1.0), 0.5 * wq
    arrays = dict(c=c, A=A, b=A[-1].copy(), primitive_coefficients=lagrange_primitive_coefficients(c),
                  quad_nodes=xq, quad_weights=wq, quad_primitive=lagrange_primitive(c, xq).T,
                  quad_basis=lagrange_basis(c, xq).T, quad_A=lagrange_primitive(xq, xq).T)
    mu, V = np.linalg.eig(arrays["quad_A"])
    # one eigenvalue of each conjugate pair (imaginary part > 0) and the real ones
    keep = np.flatnonzero(mu.imag >= -1e-12 * np.abs(mu))
    weight = np.where(np.abs(mu[keep].imag) > 1e-12 * np.abs(mu[keep]), 2.0, 1.0)
    arrays.update(quad_eigenvalues=mu, quad_eigenvectors_inv=np.linalg.inv(V), quad_end_weights=wq @ V,
                  quad_eigen_keep=keep, quad_eigen_weight=weight)
    for arr in arrays.values():
        arr.setflags(write=False)
    return LobattoTableau(stages=k, order=2 * k - 2, **arrays)


# --------------------------------------------------------------------------- #
# scales                                                                      #
# --------------------------------------------------------------------------- #
def state_scales(w: np.ndarray, units: Sequence[str] | None = None, length: float | None = None) -> np.ndarray:
    """Typical magnitude of each state, the yardstick of every relative tolerance.

    Parameters
    ----------
    w : ndarray, shape (N, M)
        States at the points.
    units : sequence of str, length N, optional
        SI unit of each state (``module.STATE_UNITS``); states with the same unit
        floor each other at :data:`SAME_UNIT_FLOOR` times the largest.
    length : float, optional
        Riser length (m); with ``units``, the last-resort floors of
        :func:`absolute_floors` (else ABSOLUTE_SCALE_FLOOR for every state).

    Returns
    -------
    ndarray, shape (N,)
        max_s |w_n|, floored; every entry > 0.
    """
    magnitude = np.max(np.abs(w), axis=1) if w.shape[1] else np.zeros(w.shape[0])
    magnitude = np.where(np.isfinite(magnitude), magnitude, 0.0)
    scale = magnitude.copy()
    if units is not None:
        units = list(units)
        unit_array = np.asarray(units, dtype=object)
        for unit in set(units):
            group = unit_array == unit
            scale[group] = np.maximum(scale[group], SAME_UNIT_FLOOR * magnitude[group].max())
        if length is not None:
            return np.maximum(scale, absolute_floors(units, length))
    return np.maximum(scale, ABSOLUTE_SCALE_FLOOR)


def absolute_floors(units: Sequence[str], length: float) -> np.ndarray:
    """Last-resort scale of every state (N,), for a whole unit group that is zero.

    Curvatures (``rad/m``) are floored at SAME_UNIT_FLOOR rad per riser length:
    on an exactly straight riser (a hanging riser, a rod under tension) every
    curvature is zero and, measured against ABSOLUTE_SCALE_FLOOR = 1e-12 rad/m,
    its round-off (~1e-19 rad/m) reads as a relative error ~1e-7 that no mesh
    removes (the adaptation then refines until the mesh limit).  A curvature of
    1e-6 rad over the whole length is below anything a riser's statics can
    resolve, and far below the 1/L at which the Euler-angle detection (status 4)
    changed behaviour.  Other units keep ABSOLUTE_SCALE_FLOOR.

    Parameters
    ----------
    units : sequence of str, length N
    length : float
        Riser length (m).

    Returns
    -------
    ndarray, shape (N,)
    """
    return np.array([SAME_UNIT_FLOOR / length if unit == "rad/m" else ABSOLUTE_SCALE_FLOOR for unit in units])


# --------------------------------------------------------------------------- #
# Euler-angle singularity                                                     #
# --------------------------------------------------------------------------- #
def euler_singularity(states: Sequence[str], s: np.ndarray, w: np.ndarray,
                      segment_of_point: np.ndarray | None = None) -> str | None:
    """A message if theta reaches +-pi/2 (II.48, II.50 divide by cos theta), else None.

    Parameters
    ----------
    states : sequence of str, length N
        State names; nothing to check without ``"theta"`` (planar variants).
    s : ndarray, shape (M,)
        Points, increasing within each segment.
    w : ndarray, shape (N, M)
        States at the points.
    segment_of_point : ndarray of int, shape (M,), optional
        Segment index of every point; a sign change of cos theta between two
        consecutive points of a segment means theta crossed +-pi/2 between them.

    Returns
    -------
    str or None
    """
    if "theta" not in states:
        return None
    theta = w[list(states).index("theta")]
    cos = np.cos(theta)
    if not np.all(np.isfinite(cos)):
        return None  # a non-finite iterate is a Newton failure, reported as such
    k = int(np.argmin(np.abs(cos)))
    if abs(cos[k]) < EULER_COS_THRESHOLD:
        return (f"Euler-angle singularity: |cos theta| = {abs(cos[k]):.2e} < {EULER_COS_THRESHOLD:g} at "
                f"s = {s[k]:.6g} m (theta = {theta[k]:.12g} rad): the riser tangent is along the z axis "
                f"(z_s = -(1+e) sin theta, II.27), where the angles (phi, theta, psi) of II.14 are singular "
                f"(1/cos theta in II.48, II.50); turn the inertial x-z axes so that no part of the riser "
                f"points along z")
    same = np.ones(len(s) - 1, dtype=bool) if segment_of_point is None else \
        segment_of_point[1:] == segment_of_point[:-1]
    crossing = np.flatnonzero(same & (np.sign(cos[1:]) != np.sign(cos[:-1])))
    if crossing.size:
        i = int(crossing[0])
        return (f"Euler-angle singularity: theta crosses +-pi/2 between s = {s[i]:.6g} m and "
                f"s = {s[i + 1]:.6g} m (theta = {theta[i]:.6g}, {theta[i + 1]:.6g} rad); the angles of "
                f"II.14 are singular there (II.48, II.50)")
    return None


# --------------------------------------------------------------------------- #
# mesh helpers                                                                #
# --------------------------------------------------------------------------- #
def _split_mesh(mesh: np.ndarray, segments) -> list[np.ndarray]:
    """The mesh cut at the segment joins: one increasing array (m_k + 1,) per segment.

    Points closer than 1e-12 * length to a join are replaced by the join, so that
    a join is always a mesh point and never has a sliver interval next to it.
    """
    mesh = np.asarray(mesh, dtype=float)
    if mesh.ndim != 1 or mesh.size < 2:
        raise ValueError(f"mesh: expected a 1-D array of >= 2 points, got shape {mesh.shape}")
    if np.any(np.diff(mesh) <= 0):
        raise ValueError("mesh: points must be strictly increasing")
    a, b = float(segments[0].s0), float(segments[-1].s1)
    tiny = 1e-12 * (b - a)
    if abs(mesh[0] - a) > tiny or abs(mesh[-1] - b) > tiny:
        raise ValueError(f"mesh: must run from s = {a:g} to {b:g}, got [{mesh[0]:g}, {mesh[-1]:g}]")
    out = []
    for seg in segments:
        s0, s1 = float(seg.s0), float(seg.s1)
        inside = mesh[(mesh > s0 + tiny) & (mesh < s1 - tiny)]
        out.append(np.concatenate(([s0], inside, [s1])))
    return out


def _join_meshes(meshes: Sequence[np.ndarray]) -> np.ndarray:
    """One global mesh (joins once) from per-segment meshes, shape (sum m_k + 1,)."""
    return np.concatenate([meshes[0]] + [m[1:] for m in meshes[1:]])


def _uniform_mesh(segments, n_intervals: int) -> np.ndarray:
    """About ``n_intervals`` equal intervals, at least two per segment, joins kept."""
    length = segments[-1].s1 - segments[0].s0
    parts = [np.linspace(seg.s0, seg.s1, max(2, int(round(n_intervals * (seg.s1 - seg.s0) / length))) + 1)
             for seg in segments]
    return _join_meshes(parts)


def _split_uniformly(meshes: Sequence[np.ndarray], pieces: int = 2) -> list[np.ndarray]:
    """Every interval cut into ``pieces`` equal ones."""
    out = []
    for x in meshes:
        t = np.arange(pieces) / pieces
        fine = (x[:-1, None] + np.diff(x)[:, None] * t).ravel()
        out.append(np.append(fine, x[-1]))
    return out


def observed_orders(old_meshes: Sequence[np.ndarray], old_indicators: np.ndarray,
                    meshes: Sequence[np.ndarray], indicators: np.ndarray, local_order: int) -> np.ndarray:
    """The exponent p of h in the local error of every interval, as observed after a split.

    Where the solution is smooth the local error of a Lobatto IIIA interval is
    C h^(2K-1); where it is not (the kink of the seabed load at touchdown, a
    jump of a parameter inside an interval) it shrinks more slowly, and a split
    aimed with 2K - 1 falls short, one refinement cycle after another.  An
    interval that lies inside an interval of the previous mesh split by the
    ratio r = h / h_old < 1 shows p = log(e / e_old) / log(r); elsewhere (new,
    merged or unchanged intervals) p is the nominal ``local_order``.

    Parameters
    ----------
    old_meshes, meshes : sequence of ndarray, shape (m_k + 1,) each
        The previous and the current mesh of every segment (same segments).
    old_indicators, indicators : ndarray, shapes (sum m_k_old,), (sum m_k,)
        Scaled local errors on them.
    local_order : int
        The nominal exponent 2K - 1.

    Returns
    -------
    ndarray, shape (sum m_k,)
        p in [1, local_order] (1: at least the first-order decay of any
        interval with a bounded defect).
    """
    out, start, old_start = [], 0, 0
    for xo, x in zip(old_meshes, meshes):
        mo, m = len(xo) - 1, len(x) - 1
        eo, e = old_indicators[old_start:old_start + mo], indicators[start:start + m]
        old_start += mo
        start += m
        mid = 0.5 * (x[:-1] + x[1:])
        parent = np.clip(np.searchsorted(xo, mid) - 1, 0, mo - 1)
        ratio = np.diff(x) / np.diff(xo)[parent]
        p = np.full(m, float(local_order))
        split = (ratio < 0.9) & (e > 0) & (eo[parent] > 0) & np.isfinite(e) & np.isfinite(eo[parent])
        with np.errstate(divide="ignore", invalid="ignore"):
            seen = np.log(e[split] / eo[parent][split]) / np.log(ratio[split])
        p[split] = np.clip(np.nan_to_num(seen, nan=local_order), 1.0, local_order)
        out.append(p)
    return np.concatenate(out) if out else np.empty(0)


def adapt_mesh(meshes: Sequence[np.ndarray], indicators: np.ndarray, threshold: float,
               local_order: int, orders: np.ndarray | None = None,
               kinks: np.ndarray | None = None, return_prediction: bool = False):
    """Split intervals whose local error is above ``threshold``, merge pairs far below it.

    The local error of an interval scales like h^p (p = local_order = 2K - 1
    where the solution is smooth), so an interval with indicator e > threshold
    is cut into n = ceil((SAFETY e / threshold)^(1/p)) pieces (2 <= n <=
    MAX_SPLIT), and two neighbours (2j, 2j+1) of a segment are merged when
    2^local_order * max(e_2j, e_2j+1) < COARSEN_FRACTION * threshold (only
    where both have the nominal order).  Segment joins stay.

    Parameters
    ----------
    meshes : sequence of ndarray, shape (m_k + 1,) each
        The current mesh of every segment.
    indicators : ndarray, shape (sum m_k,)
        Scaled local error of every interval, segment by segment.
    threshold : float
        The local error every interval should get below.
    local_order : int
        Exponent of h in the local error where the solution is smooth.
    orders : ndarray, shape (sum m_k,), optional
        Observed exponents per interval (:func:`observed_orders`); default
        ``local_order`` everywhere.
    kinks : ndarray, shape (sum m_k,), optional
        A located kink s* per interval (nan: none; see
        :meth:`Discretization.kink_locations`).  A refined interval with a kink
        also gets the graded points s* +- h KINK_GRADING^k, k = 1..L, with L the
        least level (<= KINK_LEVELS) at which e (2 KINK_GRADING^L)^p <=
        threshold / REFINE_SAFETY.

    return_prediction : bool
        Also return the predicted local error of every old interval after the
        change: e n^-p for an interval cut into n, e (2 KINK_GRADING^L)^p where
        L levels of graded points surround a kink, 2^local_order max(e_2j,
        e_2j+1) for both intervals of a merged pair, e elsewhere.

    Returns
    -------
    list of ndarray, shape (m_k' + 1,) each
        And, with ``return_prediction``, the predicted errors, shape (sum m_k,).
    """
    out, predicted, start = [], [], 0
    for x in meshes:
        m = len(x) - 1
        e = indicators[start:start + m]
        p = np.full(m, float(local_order)) if orders is None else np.asarray(orders[start:start + m], dtype=float)
        kink = None if kinks is None else np.asarray(kinks[start:start + m], dtype=float)
        start += m
        pieces = np.ones(m, dtype=int)
        refine = e > threshold
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            wanted = np.ceil((REFINE_SAFETY * e[refine] / threshold) ** (1.0 / p[refine]))
        pieces[refine] = np.clip(np.nan_to_num(wanted, nan=MAX_SPLIT, posinf=MAX_SPLIT), 2, MAX_SPLIT)
        keep = np.ones(m + 1, dtype=bool)  # which old mesh points survive
        n_pairs = m // 2
        if n_pairs:
            pair = e[:2 * n_pairs].reshape(n_pairs, 2)
            merge = ((2.0 ** local_order) * pair.max(axis=1) < COARSEN_FRACTION * threshold) \
                & (p[:2 * n_pairs].reshape(n_pairs, 2).min(axis=1) >= local_order)
            keep[1:2 * n_pairs:2] = ~merge
        with np.errstate(over="ignore", invalid="ignore"):
            pred = np.where(refine, e * pieces.astype(float) ** -p, e)
        if n_pairs:
            merged = np.repeat(merge, 2)
            pred[:2 * n_pairs][merged] = np.repeat((2.0 ** local_order) * pair.max(axis=1), 2)[merged]
        # new points inside interval i: x_i + h_i * (1..n_i-1)/n_i
        counts = pieces - 1
        owner = np.repeat(np.arange(m), counts)
        rank = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts) + 1
        h = np.diff(x)
        inserted = x[owner] + h[owner] * rank / pieces[owner]
        if kink is not None:
            graded, graded_at, levels = _graded_points(x, e, p, kink, refine, threshold)
            inserted = np.concatenate([inserted, graded])
            pred[graded_at] = e[graded_at] * (2.0 * KINK_GRADING ** levels) ** p[graded_at]
        out.append(np.union1d(x[keep], inserted))
        predicted.append(pred)
    if return_prediction:
        return out, (np.concatenate(predicted) if predicted else np.empty(0))
    return out


def _graded_points(x: np.ndarray, e: np.ndarray, p: np.ndarray, kink: np.ndarray, refine: np.ndarray,
                   threshold: float) -> np.ndarray:
    """Points s* and s* +- h KINK_GRADING^k (k = 1..L) around the kinks of the refined intervals of one mesh x
    (s* itself, so that the kink sits at an interval end, where the piecewise
    polynomial can follow the jump of its derivative):
    (points, the intervals that have them, their L)."""
    sel = np.flatnonzero(refine & np.isfinite(kink))
    if not sel.size:
        return np.empty(0), sel, np.empty(0, dtype=int)
    with np.errstate(divide="ignore", invalid="ignore"):
        width = 0.5 * (threshold / (REFINE_SAFETY * e[sel])) ** (1.0 / p[sel])   # half-width / h needed
        levels = np.ceil(np.log(width) / np.log(KINK_GRADING))
    levels = np.clip(np.nan_to_num(levels, nan=KINK_LEVELS, posinf=KINK_LEVELS), 1, KINK_LEVELS).astype(int)
    h = np.diff(x)[sel]
    pts = []
    for i, s_star, hh, L in zip(sel, kink[sel], h, levels):
        d = hh * KINK_GRADING ** np.arange(1, L + 1)
        cand = np.concatenate([s_star - d, [s_star], s_star + d])
        pts.append(cand[(cand > x[i]) & (cand < x[i + 1])])
    return np.concatenate(pts), sel, levels


# --------------------------------------------------------------------------- #
# 2. the discretisation                                                       #
# --------------------------------------------------------------------------- #
#: Moment component -> the rigidity that multiplies it in the bending/twisting moment.
MOMENT_RIGIDITY = {"Omega_eta": "EI_eta", "Omega_xi": "EI_xi", "Omega_zeta": "GI_p"}

ParamOverrides = Mapping[str, "float | Sequence[float | None] | np.ndarray"]


@functools.lru_cache(maxsize=64)
def _cached_pattern(module_name: str, derivation_hash: str, module) -> np.ndarray:
    pattern = _generic_jacobian_pattern(module)
    pattern.setflags(write=False)
    return pattern


def _jacobian_pattern(module) -> np.ndarray:
    """The structural pattern of a module's Jacobian, probed once per module (a copy)."""
    return _cached_pattern(module.NAME, getattr(module, "DERIVATION_HASH", ""), module).copy()


def _generic_jacobian_pattern(module) -> np.ndarray:
    """Structural non-zeros of d f / d w, shape (N, N) bool, from two generic points.

    The generated ``jac`` assigns exactly its structurally non-zero entries; at
    generic states and parameters (none zero, no two equal) no such entry
    vanishes by accident.  The diagonal is always included (identity blocks).
    """
    n = module.N
    w = np.stack([0.37 + 0.113 * np.arange(n), 0.61 - 0.071 * np.arange(n)], axis=1)
    p = {name: np.array([1.7 + 0.131 * i, 2.3 + 0.057 * i]) for i, name in enumerate(module.PARAMS)}
    with np.errstate(all="ignore"):
        J = module.jac(np.array([0.29, 0.83]), w, p)
    return (J != 0).any(axis=2) | np.eye(n, dtype=bool)


def _segment_values(seg, s: np.ndarray, names: Sequence[str],
                    defaults: Mapping[str, float]) -> dict[str, np.ndarray | float]:
    """Segment parameters at ``s`` (M,): scalars stay scalars, arrays are (M,).

    A parameter the segment does not give takes the module's PARAM_DEFAULTS value.
    """
    raw = seg.evaluate(s)
    out = {}
    for name in names:
        if name not in raw and name not in defaults:
            raise KeyError(f"segment {seg.name!r}: no value for parameter {name!r} (and no default)")
        v = raw[name] if name in raw else defaults[name]
        if np.ndim(v) == 0:
            out[name] = float(v)
        else:
            arr = np.asarray(v, dtype=float)
            if arr.shape != s.shape:
                arr = np.broadcast_to(arr, s.shape)
            out[name] = arr
    return out


def _concatenate_params(parts: Sequence[dict], sizes: Sequence[int], names) -> dict:
    """One parameter mapping for points from several segments: scalars when all agree."""
    out = {}
    for name in names:
        values = [p[name] for p in parts]
        if all(np.ndim(v) == 0 for v in values) and len(set(values)) == 1:
            out[name] = values[0]
        else:
            out[name] = np.concatenate([np.broadcast_to(np.asarray(v, dtype=float), (n,))
                                        for v, n in zip(values, sizes)])
    return out


class Discretization:
    """The collocation equations of a :class:`StaticProblem` on a fixed mesh.

    Unknowns
    --------
    ``U`` (n,) holds the states at every collocation point, point after point:
    ``U[g*N + i]`` = state i at point g.  The points (``self.s``, shape (P,)) run
    segment by segment; inside a segment an interval [s_i, s_i + h] contributes
    the points s_i + c_j h, j = 1..K-1, and the segment's last mesh point closes
    it, so neighbouring intervals share their end points.  A segment join appears
    twice, once as the end of the left segment and once as the start of the right
    one (Omega may jump there).  n = N * P.

    Equations (rows of the residual, in this order)
    -----------------------------------------------
    * ``N`` boundary conditions g_r(w(start), w(end)) (``self.bc_rows``);
    * ``N (K-1)`` collocation equations per interval (``self.collocation_rows``),
      interval by interval, stage j = 2..K, state by state:
      Y_j - Y_1 - h sum_l A_jl (f(Y_l) + q);
    * ``N`` continuity equations per join (``self.join_rows``): w_left - w_right,
      or with ``problem.moment_continuity`` (EI_L Omega_L - EI_R Omega_R) / EI_mean
      for the moment components (EI_eta, EI_xi, GI_p of each side).

    Parameters
    ----------
    problem : StaticProblem
    mesh : array_like, shape (m + 1,)
        Increasing mesh points from the start to the end of the riser; the
        segment joins are added if missing.
    order : int
        Order at the mesh points, 2K - 2 (4, 6, 8, ...).

    Attributes
    ----------
    s : ndarray, shape (P,)
        The collocation points (joins twice).
    mesh : ndarray, shape (m + 1,)
        Mesh points, joins once; ``segment_meshes`` the same per segment.
    h, interval_left : ndarray, shape (m,)
        Interval lengths and left ends, segment after segment.
    interval_points : ndarray of int, shape (m, K)
        Point indices of the K stages of every interval.
    interval_segment, segment_of_point : ndarray of int, shapes (m,), (P,)
    point_slices, interval_slices : list of slice
        The points and intervals of each segment.
    mesh_point_indices : ndarray of int
        The points that are mesh points (interval ends; joins twice).
    join_left, join_right : ndarray of int, shape (S - 1,)
        The two points of every join.
    bc_rows, collocation_rows, join_rows : slice
        Row blocks of the residual.
    n, n_points, n_intervals, n_states, n_segments : int

    Notes
    -----
    Segment parameters (and the sources) are evaluated once here, at the
    collocation points and at the Gauss points of the error estimate; the
    residual and Jacobian only read them.  ``param_overrides`` (all methods)
    replaces parameters without re-evaluating the others: a mapping name ->
    float (that value on every segment) or a sequence with one entry per segment
    (float, or None to keep the segment's own values).
    """

    def __init__(self, problem: StaticProblem, mesh, order: int = 6):
        self.problem = problem
        self.module = problem.module
        self.tableau = lobatto_tableau(order)
        self.order = self.tableau.order
        self.states = tuple(self.module.STATES)
        self.n_states = N = len(self.states)
        self.units = [getattr(self.module, "STATE_UNITS", {}).get(name, name) for name in self.states]
        self._unit_group_ids, self._unit_group = np.unique(np.array(self.units, dtype=str), return_inverse=True)
        segments = list(problem.segments)
        self.n_segments = len(segments)
        self.segment_meshes = _split_mesh(mesh, segments)
        self.mesh = _join_meshes(self.segment_meshes)
        self.length = problem.length
        self._absolute_floor = absolute_floors(self.units, self.length)
        K, c = self.tableau.stages, self.tableau.c

        # --- points and intervals -------------------------------------------
        pts, h_all, left_all, ipts, seg_of_int, seg_of_pt = [], [], [], [], [], []
        self.point_slices, self.interval_slices = [], []
        offset = interval_offset = 0
        for k, x in enumerate(self.segment_meshes):
            h = np.diff(x)
            m = len(h)
            s_k = np.append((x[:-1, None] + h[:, None] * c[None, :-1]).ravel(), x[-1])
            pts.append(s_k)
            h_all.append(h)
            left_all.append(x[:-1])
            ipts.append(offset + np.arange(m)[:, None] * (K - 1) + np.arange(K)[None, :])
            seg_of_int.append(np.full(m, k))
            seg_of_pt.append(np.full(len(s_k), k))
            self.point_slices.append(slice(offset, offset + len(s_k)))
            self.interval_slices.append(slice(interval_offset, interval_offset + m))
            offset += len(s_k)
            interval_offset += m
        self.s = np.concatenate(pts)
        self.h = np.concatenate(h_all)
        self.interval_left = np.concatenate(left_all)
        self.interval_points = np.concatenate(ipts)          # (m, K) global point indices
        self.interval_segment = np.concatenate(seg_of_int)   # (m,)
        self.segment_of_point = np.concatenate(seg_of_pt)    # (P,)
        self.n_points = P = len(self.s)
        self.n_intervals = len(self.h)
        self.n = N * P
        #: indices of the points that are mesh points (segment joins twice), shape (m + S,)
        self.mesh_point_indices = np.unique(np.concatenate(
            [self.interval_points[:, 0], self.interval_points[:, -1]]))
        self.join_left = np.array([sl.stop - 1 for sl in self.point_slices[:-1]], dtype=int)
        self.join_right = np.array([sl.start for sl in self.point_slices[1:]], dtype=int)

        n_col = N * self.n_intervals * (K - 1)
        self.bc_rows = slice(0, N)
        self.collocation_rows = slice(N, N + n_col)
        self.join_rows = slice(N + n_col, self.n)

        # --- parameters and sources, once per mesh ---------------------------
        names = tuple(self.module.PARAMS)
        self._param_names = names
        defaults = dict(getattr(self.module, "PARAM_DEFAULTS", {}))
        self._point_params = _concatenate_params(
            [_segment_values(seg, self.s[sl], names, defaults) for seg, sl in zip(segments, self.point_slices)],
            [sl.stop - sl.start for sl in self.point_slices], names)
        nq = len(self.tableau.quad_nodes)
        self.quad_s = (self.interval_left[:, None] + self.h[:, None] * self.tableau.quad_nodes[None, :]).ravel()
        quad_slices = [slice(sl.start * nq, sl.stop * nq) for sl in self.interval_slices]
        self._quad_slices = quad_slices
        self._quad_params = _concatenate_params(
            [_segment_values(seg, self.quad_s[sl], names, defaults) for seg, sl in zip(segments, quad_slices)],
            [sl.stop - sl.start for sl in quad_slices], names)
        self._point_source = self._source(segments, self.s, self.point_slices)
        self._quad_source = self._source(segments, self.quad_s, quad_slices)

        # --- moment continuity at joins --------------------------------------
        self._moment_rows = [(i, MOMENT_RIGIDITY[name]) for i, name in enumerate(self.states)
                             if problem.moment_continuity and name in MOMENT_RIGIDITY
                             and MOMENT_RIGIDITY[name] in names]

        self._pattern = _jacobian_pattern(self.module)
        self._rows = None            # COO structure of the public Jacobian, built on first use
        self._lu_structures = {}     # index arrays of the factorisations, per BC layout
        # rows in the order of s (collocation of segment k, then join k): banded with the BCs around
        pieces = []
        for k, sl in enumerate(self.interval_slices):
            start = self.collocation_rows.start + N * (K - 1) * sl.start
            pieces.append(np.arange(start, start + N * (K - 1) * (sl.stop - sl.start)))
            if k < len(self.join_left):
                pieces.append(self.join_rows.start + k * N + np.arange(N))
        self.rows_in_s_order = np.concatenate(pieces)

    # ------------------------------------------------------------------ setup
    def _source(self, segments, s, slices) -> np.ndarray | None:
        """q at the points ``s``: problem.source plus each segment's own, shape (N, M) or None."""
        if self.problem.source is None and all(getattr(seg, "source", None) is None for seg in segments):
            return None
        q = np.zeros((self.n_states, len(s)))
        if self.problem.source is not None:
            q += np.asarray(self.problem.source(s), dtype=float).reshape(self.n_states, len(s))
        for seg, sl in zip(segments, slices):
            if getattr(seg, "source", None) is not None:
                q[:, sl] += np.asarray(seg.source(s[sl]), dtype=float).reshape(self.n_states, sl.stop - sl.start)
        return q

    def _build_structure(self):
        """Row/column indices of every Jacobian entry and their CSC permutation."""
        N, K = self.n_states, self.tableau.stages
        m = self.n_intervals
        self._pat_rows, self._pat_cols = np.nonzero(self._pattern)
        self._outside_pattern = ~self._pattern
        E = len(self._pat_rows)
        is_diag = (self._pat_rows == self._pat_cols).astype(float)
        # identity part of d(Y_j - Y_1)/d Y_l for j = 2..K: +1 at l = j, -1 at l = 1
        ident = np.eye(K)[1:] - np.eye(K)[0][None, :]
        self._identity_values = ident[:, :, None] * is_diag[None, None, :]           # (K-1, K, E)
        # boundary conditions: N rows x (N at the first point, N at the last point)
        last = self.n_points - 1
        bc_r = np.repeat(np.arange(N), 2 * N)
        bc_c = np.tile(np.concatenate([np.arange(N), last * N + np.arange(N)]), N)
        # collocation: (interval i, stage j, stage l, pattern entry e)
        j = np.arange(K - 1)
        col_r = (N + ((np.arange(m)[:, None] * (K - 1) + j[None, :]) * N)[:, :, None, None]
                 + self._pat_rows[None, None, None, :])
        col_r = np.broadcast_to(col_r, (m, K - 1, K, E))
        col_c = (self.interval_points[:, None, :, None] * N + self._pat_cols[None, None, None, :])
        col_c = np.broadcast_to(col_c, (m, K - 1, K, E))
        # joins: (join, state, side)
        nj = len(self.join_left)
        join_r = self.join_rows.start + (np.arange(nj)[:, None, None] * N + np.arange(N)[None, :, None])
        join_r = np.broadcast_to(join_r, (nj, N, 2))
        join_c = np.stack([self.join_left[:, None] * N + np.arange(N)[None, :],
                           self.join_right[:, None] * N + np.arange(N)[None, :]], axis=2)
        #: COO structure of the Jacobian: values come in this order from _residual_and_values
        self._rows = np.concatenate([bc_r, col_r.ravel(), join_r.ravel()])
        self._cols = np.concatenate([bc_c, col_c.ravel(), join_c.ravel()])
        self._n_bc_entries = len(bc_r)
        self._csc = None  # (perm, indices, indptr), built on the first public jacobian() call

    def _ensure_structure(self):
        if self._rows is None:
            self._build_structure()

    def _csc_structure(self):
        self._ensure_structure()
        if self._csc is None:
            order = sparse.coo_matrix((np.arange(1, len(self._rows) + 1, dtype=float), (self._rows, self._cols)),
                                      shape=(self.n, self.n)).tocsc()
            order.sort_indices()
            if order.nnz != len(self._rows):
                raise RuntimeError("Jacobian structure has duplicate entries")  # a bug, not a user error
            self._csc = (order.data.astype(np.int64) - 1, order.indices, order.indptr)
        return self._csc

    def csc_from_values(self, values: np.ndarray) -> sparse.csc_matrix:
        """The Jacobian (n, n) as CSC from its COO values (order of the internal structure)."""
        perm, indices, indptr = self._csc_structure()
        return sparse.csc_matrix((values[perm], indices.copy(), indptr.copy()), shape=(self.n, self.n))

    # --------------------------------------------------------------- packing
    def pack(self, w_at_points: np.ndarray) -> np.ndarray:
        """States at the points (N, P) -> unknown vector U (n,) (point after point)."""
        w = np.asarray(w_at_points, dtype=float)
        if w.shape != (self.n_states, self.n_points):
            raise ValueError(f"pack: expected shape ({self.n_states}, {self.n_points}), got {w.shape}")
        return np.ascontiguousarray(w.T).ravel()

    def unpack(self, U: np.ndarray) -> np.ndarray:
        """Unknown vector U (n,) -> states at the points (N, P) (a copy)."""
        U = np.asarray(U, dtype=float)
        if U.shape != (self.n,):
            raise ValueError(f"unpack: expected shape ({self.n},), got {U.shape}")
        return U.reshape(self.n_points, self.n_states).T.copy()

    def _f_at(self, U, w, param_overrides=None) -> np.ndarray:
        """f(s, w) + q at the points (N, P); reuses the last residual's or
        linearisation's evaluation when U is the same (Newton's last iterate)."""
        cached = getattr(self, "_last_f", None)
        if not param_overrides and cached is not None and np.array_equal(cached[0], U):
            return cached[1]
        return self._rhs(self.s, w, self._resolve(param_overrides), self._point_source)

    # ------------------------------------------------------------ parameters
    def _resolve(self, overrides: ParamOverrides | None, where: str = "points") -> dict:
        """Parameter mapping at the points (or quadrature points) with overrides applied."""
        base = self._point_params if where == "points" else self._quad_params
        if not overrides:
            return base
        slices = self.point_slices if where == "points" else self._quad_slices
        size = self.n_points if where == "points" else len(self.quad_s)
        p = dict(base)
        for name, value in overrides.items():
            if name not in base:
                raise KeyError(f"param_overrides: {name!r} is not a parameter of {self.module.NAME}; "
                               f"expected one of {self._param_names}")
            if np.ndim(value) == 0:
                p[name] = float(value)
                continue
            value = list(value)
            if len(value) != self.n_segments:
                raise ValueError(f"param_overrides[{name!r}]: expected a scalar or {self.n_segments} "
                                 f"per-segment values, got {len(value)}")
            arr = np.array(np.broadcast_to(base[name], (size,)), dtype=float)
            for v, sl in zip(value, slices):
                if v is not None:
                    arr[sl] = float(v)
            p[name] = arr
        return p

    # ----------------------------------------------------- residual / Jacobian
    def _rhs(self, s, w, p, q):
        f = self.module.rhs(s, w, p)
        return f if q is None else f + q

    def _rhs_jac(self, w, p):
        f, J = self.module.rhs_jac(self.s, w, p)
        if self._point_source is not None:
            f = f + self._point_source
        self._ensure_structure()
        if np.any(J[self._outside_pattern]):
            # a structural non-zero the generic probe missed: widen the pattern
            self._pattern = self._pattern | (J != 0).any(axis=2)
            self._build_structure()
        return f, J

    def _bc_residual(self, w):
        wa, wb = w[:, 0], w[:, -1]
        return np.array([float(bc.residual(wa, wb)) for bc in self.problem.bcs])

    def _bc_jacobian(self, w) -> np.ndarray:
        """(N, 2N): row r = [d g_r / d w_a, d g_r / d w_b]."""
        N = self.n_states
        wa, wb = w[:, 0].copy(), w[:, -1].copy()
        out = np.empty((N, 2 * N))
        fd_rows = []
        for r, bc in enumerate(self.problem.bcs):
            if bc.jacobian is not None:
                ga, gb = bc.jacobian(wa, wb)
                out[r, :N], out[r, N:] = ga, gb
            else:
                fd_rows.append(r)
        if fd_rows:
            step = BC_FD_STEP * np.maximum(np.abs(np.concatenate([wa, wb])), np.tile(self._scales(w), 2))
            for col in range(2 * N):
                plus_a, plus_b, minus_a, minus_b = wa.copy(), wb.copy(), wa.copy(), wb.copy()
                if col < N:
                    plus_a[col] += step[col]
                    minus_a[col] -= step[col]
                else:
                    plus_b[col - N] += step[col]
                    minus_b[col - N] -= step[col]
                for r in fd_rows:
                    g = self.problem.bcs[r].residual
                    out[r, col] = (g(plus_a, plus_b) - g(minus_a, minus_b)) / (2 * step[col])
        return out

    def _join_coefficients(self, p):
        """(nj, N) coefficients of w_left and of w_right in the join rows."""
        nj = len(self.join_left)
        cl = np.ones((nj, self.n_states))
        cr = np.ones((nj, self.n_states))
        for i, rigidity in self._moment_rows:
            value = np.broadcast_to(p[rigidity], (self.n_points,))
            left, right = value[self.join_left], value[self.join_right]
            mean = 0.5 * (left + right)
            cl[:, i], cr[:, i] = left / mean, right / mean
        return cl, cr

    def _assemble_residual(self, w, f, p):
        R = np.empty(self.n)
        R[self.bc_rows] = self._bc_residual(w)
        Y = w[:, self.interval_points]                      # (N, m, K)
        F = f[:, self.interval_points]                      # (N, m, K)
        col = Y[:, :, 1:] - Y[:, :, :1] - self.h[None, :, None] * (F @ self.tableau.A[1:].T)
        R[self.collocation_rows] = col.transpose(1, 2, 0).ravel()
        if len(self.join_left):
            cl, cr = self._join_coefficients(p)
            R[self.join_rows] = (cl * w[:, self.join_left].T - cr * w[:, self.join_right].T).ravel()
        return R

    def _jacobian_values(self, w, J, p) -> np.ndarray:
        """Jacobian entries in the order of (self._rows, self._cols), shape (nnz,)."""
        bc = self._bc_jacobian(w).ravel()
        Jp = J[self._pat_rows, self._pat_cols][:, self.interval_points]       # (E, m, K)
        coef = -self.h[:, None, None] * self.tableau.A[1:][None, :, :]        # (m, K-1, K)
        col = coef[..., None] * Jp.transpose(1, 2, 0)[:, None, :, :] + self._identity_values[None]
        if len(self.join_left):
            cl, cr = self._join_coefficients(p)
            joins = np.stack([cl, -cr], axis=2).ravel()
        else:
            joins = np.empty(0)
        return np.concatenate([bc, col.ravel(), joins])

    def _linearisation(self, U, param_overrides=None) -> "Linearisation":
        """Residual and the Jacobian in block form from one rhs_jac pass (Newton's hot path)."""
        w = self.unpack(U)
        p = self._resolve(param_overrides)
        f, J = self.module.rhs_jac(self.s, w, p)
        if self._point_source is not None:
            f = f + self._point_source
        if not param_overrides:
            self._last_f = (np.array(U, dtype=float), f)
        cl, cr = self._join_coefficients(p)
        return Linearisation(self._assemble_residual(w, f, p), w, J, self._bc_jacobian(w), cl, cr)

    def _residual_and_values(self, U, param_overrides=None):
        """(residual (n,), Jacobian values (nnz,)) from one rhs_jac pass (Newton's hot path)."""
        w = self.unpack(U)
        p = self._resolve(param_overrides)
        f, J = self._rhs_jac(w, p)
        return self._assemble_residual(w, f, p), self._jacobian_values(w, J, p)

    def residual(self, U: np.ndarray, param_overrides: ParamOverrides | None = None) -> np.ndarray:
        """The collocation residual.

        Parameters
        ----------
        U : ndarray, shape (n,)
        param_overrides : mapping, optional
            See the class notes.

        Returns
        -------
        ndarray, shape (n,)
            Rows as in the class docstring, in the units of the states (BC rows:
            the units of the conditions).
        """
        w = self.unpack(U)
        p = self._resolve(param_overrides)
        f = self._rhs(self.s, w, p, self._point_source)
        if not param_overrides:
            self._last_f = (np.array(U, dtype=float), f)
        return self._assemble_residual(w, f, p)

    def jacobian(self, U: np.ndarray, param_overrides: ParamOverrides | None = None) -> sparse.csc_matrix:
        """d residual / d U, analytic (generated ``rhs_jac``; BCs analytic or finite differences).

        Returns
        -------
        scipy.sparse.csc_matrix, shape (n, n)
        """
        return self.residual_and_jacobian(U, param_overrides)[1]

    def residual_and_jacobian(self, U: np.ndarray, param_overrides: ParamOverrides | None = None):
        """(residual (n,), jacobian csc (n, n)) from one ``rhs_jac`` pass."""
        R, values = self._residual_and_values(U, param_overrides)
        return R, self.csc_from_values(values)

    def d_residual_d_param(self, U: np.ndarray, name: str, segment: int | None = None,
                           param_overrides: ParamOverrides | None = None,
                           step: float | None = None) -> np.ndarray:
        """d residual / d p for one parameter, by central differences.

        The perturbation is additive, p(s) + delta, on every segment
        (``segment=None``) or on one segment only; it acts on the current values
        (the overrides' if given, so it works for parameters that vary with s).

        Parameters
        ----------
        U : ndarray, shape (n,)
        name : str
            A name of the module's PARAMS.
        segment : int, optional
            Index into problem.segments; None = all segments.
        param_overrides : mapping, optional
            The parameter values at which to differentiate.
        step : float, optional
            delta; default PARAM_FD_STEP * max(max |p|, 1) (1 in the parameter's
            SI unit when the parameter is zero).

        Returns
        -------
        ndarray, shape (n,)
        """
        p = self._resolve(param_overrides)
        if name not in p:
            raise KeyError(f"{name!r} is not a parameter of {self.module.NAME}; expected one of {self._param_names}")
        base = np.array(np.broadcast_to(p[name], (self.n_points,)), dtype=float)
        mask = np.zeros(self.n_points, dtype=bool)
        if segment is None:
            mask[:] = True
        else:
            mask[self.point_slices[segment]] = True
        delta = step if step is not None else PARAM_FD_STEP * max(float(np.max(np.abs(base[mask]))), 1.0)
        w = self.unpack(U)

        def at(value):
            pp = dict(p)
            pp[name] = value
            return self._assemble_residual(w, self._rhs(self.s, w, pp, self._point_source), pp)

        return (at(base + delta * mask) - at(base - delta * mask)) / (2.0 * delta)

    # -------------------------------------------------------------- analysis
    def state_scale(self, U: np.ndarray) -> np.ndarray:
        """Per-state scales (N,) of U, see :func:`state_scales`."""
        return self._scales(U.reshape(self.n_points, self.n_states).T)

    def _scales(self, w: np.ndarray) -> np.ndarray:
        """state_scales(w, self.units) with the unit groups precomputed."""
        magnitude = np.max(np.abs(w), axis=1)
        magnitude = np.where(np.isfinite(magnitude), magnitude, 0.0)
        group_max = np.zeros(len(self._unit_group_ids))
        np.maximum.at(group_max, self._unit_group, magnitude)
        return np.maximum(np.maximum(magnitude, SAME_UNIT_FLOOR * group_max[self._unit_group]),
                          self._absolute_floor)

    def interval_errors(self, U: np.ndarray, param_overrides: ParamOverrides | None = None):
        """Local error estimate per interval.

        On an interval, the collocation polynomial u has the defect
        r = u' - f(u) - q (zero at the K collocation points).  Its local error
        le = u(s_i + h) - y(s_i + h), y the exact solution through u(s_i), solves
        the linearised local problem e' = J(s) e + r, e(s_i) = 0, at s_i + h
        (Alekseev-Groebner; J = df/dw along u).  That problem is solved by Gauss
        collocation on the K + 1 Gauss points (end value exact to O(h^(2K+3)),
        beyond le = O(h^(2K-1))), for all intervals at once.  Unlike the plain defect integral int r ds it
        keeps the propagation across the interval, which dominates where the
        interval is not short beside the bending length sqrt(EI/T).

        Parameters
        ----------
        U : ndarray, shape (n,)

        Returns
        -------
        indicators : ndarray, shape (m,)
            max over states of |le_n| / scale_n (the refinement indicator).
        local : ndarray, shape (N, m)
            The local error estimates le in state units (input of
            :meth:`global_error`).
        """
        w = self.unpack(U)
        tab = self.tableau
        N, m = self.n_states, self.n_intervals
        nq = len(tab.quad_nodes)
        f = self._f_at(U, w, param_overrides)
        F = f[:, self.interval_points]                                         # (N, m, K)
        Y1 = w[:, self.interval_points[:, 0]]                                  # (N, m)
        uq = Y1[:, :, None] + self.h[None, :, None] * (F @ tab.quad_primitive.T)   # (N, m, nq)
        pq = self._resolve(param_overrides, "quad")
        gq, Jq = self.module.rhs_jac(self.quad_s, uq.reshape(N, -1), pq)
        if self._quad_source is not None:
            gq = gq + self._quad_source
        defect = (F @ tab.quad_basis.T) - gq.reshape(N, m, nq)                 # r at the Gauss points
        # Gauss collocation of e' = J e + r: (I - h Abar (x) J) Z = r for the derivatives
        # Z of e at the Gauss points, e(h) = h sum_q w_q Z_q.  J is frozen at its
        # Gauss-weighted mean over the interval (an O(h J') relative change of an
        # estimate), so that Abar = V diag(mu) V^-1 decouples the K + 1 stages:
        # (I - h mu_q J) Zt_q = (V^-1 r)_q, solves of size N instead of (K+1) N.
        # The eigenvalues come in conjugate pairs and r is real, so only one of each
        # pair is solved (its contribution counted twice, real part).
        keep, weight = tab.quad_eigen_keep, tab.quad_eigen_weight
        Jbar = np.einsum("q,abmq->mab", tab.quad_weights, Jq.reshape(N, N, m, nq))     # (m, N, N)
        rt = np.einsum("pq,nmq->mpn", tab.quad_eigenvectors_inv[keep], defect)          # (m, nk, N)
        lhs = (np.eye(N)[None, None] - self.h[:, None, None, None]
               * tab.quad_eigenvalues[keep][None, :, None, None] * Jbar[:, None, :, :])  # (m, nk, N, N)
        finite = np.all(np.isfinite(lhs), axis=(1, 2, 3)) & np.all(np.isfinite(rt), axis=(1, 2))
        Zt = np.full(rt.shape, np.inf, dtype=complex)
        if finite.any():
            Zt[finite] = np.linalg.solve(lhs[finite], rt[finite][..., None])[..., 0]
        local = (self.h[None, :] * np.einsum("q,mqn->nm", weight * tab.quad_end_weights[keep], Zt)).real
        scale = self._scales(w)
        indicators = np.max(np.abs(local) / scale[:, None], axis=0)
        indicators = np.where(np.isfinite(indicators), indicators, np.inf)
        return indicators, local

    def global_error(self, U: np.ndarray, local: np.ndarray, factorization=None,
                     param_overrides: ParamOverrides | None = None) -> np.ndarray:
        """The global error at the collocation points, propagated from the local errors.

        The error e = u - y at the mesh points obeys e_{i+1} = Phi_i e_i + le_i
        with the boundary conditions (and joins) homogeneous: to first order it
        is the response of the linearised collocation equations to the local
        errors put in the rows of the last stage of every interval,
        J e = (0, ..., le_i, ...).  One solve with the Newton factorisation.
        This accounts for the conditioning of the boundary-value problem --
        boundary-layer errors decay over sqrt(EI/T), errors in a smooth part add
        up -- which a per-interval criterion cannot.

        Parameters
        ----------
        U : ndarray, shape (n,)
        local : ndarray, shape (N, m)
            From :meth:`interval_errors`.
        factorization : optional
            The last Newton factorisation (``NewtonOutcome.factorization``); a new
            one is made when None.

        Returns
        -------
        ndarray, shape (N, P)
            Estimated error of the states at the points (state units).
        """
        N, K = self.n_states, self.tableau.stages
        b = np.zeros(self.n)
        last_stage_rows = (self.collocation_rows.start
                           + ((np.arange(self.n_intervals) * (K - 1) + K - 2) * N)[:, None] + np.arange(N))
        b[last_stage_rows.ravel()] = local.T.ravel()
        if not np.all(np.isfinite(b)):
            return np.full((N, self.n_points), np.inf)
        if factorization is None:
            factorization = factorize(self, self._linearisation(U, param_overrides), self.state_scale(U))
        if factorization.singular is not None:
            return np.full((N, self.n_points), np.inf)
        return self.unpack(factorization.solve_unscaled(b))

    def kink_locations(self, U: np.ndarray, intervals: np.ndarray) -> np.ndarray:
        """Where f(s, u(s)) has a kink inside each of the given intervals (nan: none found).

        The collocation polynomial u is smooth on an interval, so a jump of the
        derivative of g(s) = f(s, u(s)) comes from the model (the seabed load
        switching on at touchdown).  g is sampled at KINK_SAMPLES + 1 points; a
        kink makes one or two second differences stand out from those three
        samples away (for a smooth g they differ by a factor 1 + O(delta g^(3) /
        g^(2)); the smaller of the two sides is used, since the seabed load
        changes g'' across the kink too), and the state where that ratio is
        largest marks the kink between
        two samples; the search zooms into that span KINK_ZOOMS times.  Sources
        q(s) are smooth by assumption and left out.

        Parameters
        ----------
        U : ndarray, shape (n,)
        intervals : ndarray of int, shape (I,)
            Interval indices (0 .. m - 1).

        Returns
        -------
        ndarray, shape (I,)
            s* in each interval (m), or nan where no second difference stands
            out by KINK_PEAK_RATIO.
        """
        intervals = np.asarray(intervals, dtype=int)
        out = np.full(len(intervals), np.nan)
        if not intervals.size:
            return out
        w = self.unpack(U)
        f = self._f_at(U, w)
        # all intervals at once, segment after segment (one rhs call per zoom level)
        intervals_sorted = np.argsort(self.interval_segment[intervals], kind="stable")
        idx = intervals[intervals_sorted]
        F = f[:, self.interval_points[idx]]                              # (N, I, K)
        Y1 = w[:, self.interval_points[idx, 0]]                          # (N, I)
        left, h = self.interval_left[idx], self.h[idx]
        seg_of = self.interval_segment[idx]
        names = self._param_names
        defaults = dict(getattr(self.module, "PARAM_DEFAULTS", {}))
        scale = self._scales(w)[:, None, None]
        t = np.linspace(0.0, 1.0, KINK_SAMPLES + 1)
        lo, hi = np.zeros(len(idx)), np.ones(len(idx))
        live = np.ones(len(idx), dtype=bool)                             # still zooming
        M = len(t)
        for _ in range(KINK_ZOOMS):
            sel = np.flatnonzero(live)
            if not sel.size:
                break
            tau = lo[sel, None] + (hi[sel] - lo[sel])[:, None] * t[None, :]              # (I', M)
            s = left[sel, None] + h[sel, None] * tau
            P = self.tableau.primitive(tau.ravel()).reshape(-1, len(sel), M)              # (K, I', M)
            u = Y1[:, sel, None] + h[sel][None, :, None] * np.einsum("nik,kim->nim", F[:, sel, :], P)
            segs = seg_of[sel]
            parts, sizes = [], []
            for k in np.unique(segs):
                mine = segs == k
                parts.append(_segment_values(self.problem.segments[int(k)], s[mine].ravel(), names, defaults))
                sizes.append(int(mine.sum()) * M)
            params = _concatenate_params(parts, sizes, names)
            g = np.asarray(self.module.rhs(s.ravel(), u.reshape(len(w), -1), params), dtype=float)
            g = g.reshape(len(w), len(sel), M)
            d2 = np.abs(g[:, :, 2:] - 2.0 * g[:, :, 1:-1] + g[:, :, :-2]) / scale         # (N, I', M - 1)
            finite = np.all(np.isfinite(d2), axis=(0, 2))
            j = np.argmax(d2, axis=2)                                                     # (N, I')
            last = d2.shape[2] - 1
            take = lambda jj: np.take_along_axis(d2, jj[:, :, None], axis=2)[:, :, 0]   # noqa: E731
            left_side = np.where(j >= 3, take(np.maximum(j - 3, 0)), np.inf)
            right_side = np.where(j + 3 <= last, take(np.minimum(j + 3, last)), np.inf)
            side = np.minimum(left_side, right_side)     # the smooth level on the quieter side
            peak = take(j)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(peak > 0, peak / np.maximum(side, 1e-300), 0.0)
            n = np.argmax(ratio, axis=0)                                                  # (I',)
            cols = np.arange(len(sel))
            found = finite & (ratio[n, cols] >= KINK_PEAK_RATIO)
            jn = j[n, cols]
            tau_lo = tau[cols, np.minimum(jn, M - 1)]
            tau_hi = tau[cols, np.minimum(jn + 2, M - 1)]
            lo[sel] = np.where(found, tau_lo, lo[sel])                                   # kink in (tau_j, tau_j+2)
            hi[sel] = np.where(found, tau_hi, hi[sel])
            live[sel] = found
        located = np.empty(len(idx))
        located[:] = np.where(live, left + h * 0.5 * (lo + hi), np.nan)
        out[intervals_sorted] = located
        return out

    def solution(self, U: np.ndarray, param_overrides: ParamOverrides | None = None) -> "CollocationSolution":
        """The piecewise collocation polynomial u(s) of U."""
        w = self.unpack(U)
        f = self._f_at(U, w, param_overrides)
        return CollocationSolution(self.tableau, self.interval_left, self.h, w[:, self.interval_points[:, 0]],
                                   f[:, self.interval_points], self.interval_slices, self.states)


# --------------------------------------------------------------------------- #
# the piecewise polynomial                                                    #
# --------------------------------------------------------------------------- #
class CollocationSolution:
    """u(s) = Y_1 + h sum_l (int_0^tau L_l) F_l on every interval (degree K).

    ``sol(s)`` with s of shape (M,) returns (N, M) (a scalar s gives (N,)).  At a
    segment join the value of the segment to the right is returned (the left one
    with :meth:`on_segment`); outside [start, end] the end polynomials extrapolate.

    Parameters
    ----------
    tableau : LobattoTableau
    left, h : ndarray, shape (m,)
        Left ends and lengths of the intervals, segment after segment.
    Y1 : ndarray, shape (N, m)
        u at the left end of every interval.
    F : ndarray, shape (N, m, K)
        f(u) + q at the K stages (u' there).
    interval_slices : list of slice
        The intervals of each segment.
    states : tuple of str
    """

    def __init__(self, tableau, left, h, Y1, F, interval_slices, states):
        self.tableau = tableau
        self.left, self.h, self.Y1, self.F = left, h, Y1, F   # (m,), (m,), (N, m), (N, m, K)
        self.interval_slices = interval_slices
        self.states = states

    def _evaluate(self, s, lo, hi):
        s = np.asarray(s, dtype=float)
        scalar = s.ndim == 0
        s = np.atleast_1d(s)
        i = np.clip(np.searchsorted(self.left[lo:hi], s, side="right") - 1, 0, hi - lo - 1) + lo
        tau = (s - self.left[i]) / self.h[i]
        weights = self.tableau.primitive(tau)                                  # (K, M)
        out = self.Y1[:, i] + self.h[i] * np.einsum("lm,nml->nm", weights, self.F[:, i, :])
        return out[:, 0] if scalar else out

    def __call__(self, s):
        """u(s): (M,) -> (N, M)."""
        return self._evaluate(s, 0, len(self.h))

    def on_segment(self, k: int, s):
        """u(s) from the polynomials of segment k only: (M,) -> (N, M)."""
        sl = self.interval_slices[k]
        return self._evaluate(s, sl.start, sl.stop)


# --------------------------------------------------------------------------- #
# 3. Newton                                                                   #
# --------------------------------------------------------------------------- #
class NewtonOutcome(NamedTuple):
    """What :func:`newton` returns.

    Attributes
    ----------
    U : ndarray, shape (n,)
        Last iterate (the solution when status == 0).
    status : int
        0 converged, 1 not converged, 3 singular Jacobian, 4 Euler-angle singularity.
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
        :meth:`Discretization.global_error`.
    kappa : float or None
        Observed quadratic-convergence constant (for the next solve).
    """

    U: np.ndarray
    status: int
    message: str
    niter: int
    scaled_residual: np.ndarray
    history: list
    factorization: object = None
    kappa: float | None = None


class Linearisation(NamedTuple):
    """The residual and the Jacobian of a Discretization at U, in block form.

    Attributes
    ----------
    R : ndarray, shape (n,)
        Residual.
    w : ndarray, shape (N, P)
        States at the points.
    J : ndarray, shape (N, N, P)
        d f / d w at the points.
    bc_jac : ndarray, shape (N, 2N)
        [d g / d w(start), d g / d w(end)] of the boundary conditions.
    join_left, join_right : ndarray, shape (n_joins, N)
        Coefficients of w_left and w_right in the join rows.
    """

    R: np.ndarray
    w: np.ndarray
    J: np.ndarray
    bc_jac: np.ndarray
    join_left: np.ndarray
    join_right: np.ndarray


def _bc_layout(bcs: np.ndarray) -> tuple[tuple, tuple]:
    """(top, mixed) rows of the BC Jacobian (N, 2N): conditions on w(start) only,
    and conditions on both ends; all other rows (w(end) only) go to the bottom."""
    N = bcs.shape[0]
    on_a, on_b = (bcs[:, :N] != 0).any(axis=1), (bcs[:, N:] != 0).any(axis=1)
    return tuple(np.flatnonzero(on_a & ~on_b)), tuple(np.flatnonzero(on_a & on_b))


class _BandStructure:
    """Fixed positions (rows, cols) of an n x n matrix and where they go in LAPACK band storage."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, n: int):
        self.rows, self.cols, self.n = rows, cols, n
        self.kl, self.ku = int(np.max(rows - cols)), int(np.max(cols - rows))
        # a band this wide is no cheaper than sparse LU (conditions coupling both ends)
        self.banded = (self.kl + self.ku + 1) * 4 <= n
        if self.banded:
            self.ldab = 2 * self.kl + self.ku + 1
            self.flat = cols * self.ldab + (self.kl + self.ku + rows - cols)

    def factor(self, values: np.ndarray) -> "_BandLU":
        return _BandLU(self, values)


class _BandLU:
    """LU of the matrix with the given values: ``dgbtrf`` if banded, else SuperLU."""

    def __init__(self, structure: _BandStructure, values: np.ndarray | None, ab: np.ndarray | None = None):
        self.structure = st = structure
        self.singular = None
        if st.banded:
            if ab is None:  # else: the band storage, filled by the caller
                ab = np.zeros(st.ldab * st.n)
                ab[st.flat] = values
            self.lub, self.piv, info = lapack.dgbtrf(ab.reshape((st.ldab, st.n), order="F"), st.kl, st.ku,
                                                     overwrite_ab=1)
            if info > 0:
                self.singular = f"exactly zero pivot in the LU factorisation (column {info - 1})"
                return
            pivots = np.abs(self.lub[st.kl + st.ku])
        else:
            try:
                self.lu = splu(sparse.csc_matrix((values, (st.rows, st.cols)), shape=(st.n, st.n)))
            except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
                self.singular = str(exc)
                return
            pivots = np.abs(self.lu.U.diagonal())
        if not np.all(np.isfinite(pivots)) or not pivots.min() > SINGULAR_PIVOT_RATIO * pivots.max():
            self.singular = (f"smallest pivot {pivots.min():.2e} x largest {pivots.max():.2e} (scaled); "
                             f"the boundary conditions may not determine the solution")

    def solve(self, b: np.ndarray) -> np.ndarray:
        st = self.structure
        if st.banded:
            return lapack.dgbtrs(self.lub, st.kl, st.ku, b, self.piv)[0]
        return self.lu.solve(b)


def _bc_entries(bcs, top, mixed, row_of, col_a, col_b):
    """Positions and values of the BC rows: top rows on w(start) columns, the
    others on w(end) columns, mixed rows on both.  row_of: new row of each BC."""
    N = bcs.shape[0]
    others = [r for r in range(N) if r not in top]
    rows = [np.repeat(row_of[list(top)], N), np.repeat(row_of[others], N), np.repeat(row_of[list(mixed)], N)]
    cols = [np.tile(col_a, len(top)), np.tile(col_b, len(others)), np.tile(col_a, len(mixed))]
    take = lambda rr, part: bcs[list(rr), part].ravel()  # noqa: E731
    vals = [take(top, slice(0, N)), take(others, slice(N, 2 * N)), take(mixed, slice(0, N))]
    return rows, cols, vals


def _stage_blocks(disc: "Discretization", J: np.ndarray, scale: np.ndarray,
                  out: Sequence[tuple[slice, np.ndarray]] | None = None):
    """The collocation rows of every interval, scaled and row-equilibrated.

    Row (j, a) of interval i (stage j + 1 = 1..K-1, state a) of the Jacobian of
    V_j+1 - x_i - h sum_l A_j+1,l f(V_l), in scaled variables z = U / scale and
    rows divided by 1 / scale_a, is

        B[i, j, a, l, b] = delta_l,j+1 delta_ab - delta_l,0 delta_ab - h A_j+1,l Js_ab(l)

    with Js = D^-1 J D at the interval's stage points.  Each row is then divided
    by its sum of absolute values (so every row's entries sum to 1): the state
    scales alone leave rows of size T h Omega / Q_scale ~ 1e7 where a state is
    zero on the iterate (Q_xi of a straight hanging riser, floored to 1e-6 T),
    and the pivot test would read that row imbalance as a singular matrix.  The
    row sums are computed from |h A| and the row sums of |Js| (corrected at the
    two identity entries) before the blocks are formed, so the blocks are
    written once: into a new array, or straight into the given views (the
    band storage of :class:`BandedLU`).

    Parameters
    ----------
    disc : Discretization
    J : ndarray, shape (N, N, P)
        d f / d w at the points.
    scale : ndarray, shape (N,)
    out : sequence of (slice, ndarray), optional
        (intervals, writable view of shape (len, K-1, N, K, N)) covering all
        intervals: the blocks are written there and ``B`` is returned as None.

    Returns
    -------
    B : ndarray, shape (m, (K-1) N, K N), or None with ``out``
        Row-equilibrated blocks; columns (stage l, state b) of x_i, V_i, x_i+1.
    row_sums : ndarray, shape (m, (K-1) N)
        sum_c |B_rc| of the blocks before equilibration (1 where that is 0).
    """
    N, K, m = disc.n_states, disc.tableau.stages, disc.n_intervals
    Js = J * (scale[None, :, None] / scale[:, None, None])
    JT = np.ascontiguousarray(Js[:, :, disc.interval_points].transpose(2, 0, 3, 1))   # (m, N, K, N): [i, a, l, b]
    coef = disc.h[:, None, None] * disc.tableau.A[1:][None, :, :]              # (m, K-1, K)
    absJ = np.abs(JT).sum(axis=3)                                             # (m, N, K)
    diag = np.diagonal(JT, axis1=1, axis2=3)                                  # (m, K, N): Js_aa(l)
    stage = np.arange(1, K)
    own = coef[:, np.arange(K - 1), stage][:, :, None] * diag[:, stage, :]   # (m, K-1, N): h A_j+1,j+1 Js_aa
    start = coef[:, :, 0][:, :, None] * diag[:, :1, :]                       # h A_j+1,0 Js_aa(0)
    rows = np.einsum("mjl,mal->mja", np.abs(coef), absJ)
    rows += np.abs(1.0 - own) - np.abs(own) + np.abs(1.0 + start) - np.abs(start)
    rows = np.where(rows > 0, rows, 1.0)
    inv_rows = 1.0 / rows                                                     # (m, K-1, N)
    factor = (-coef[:, :, None, :, None]) * inv_rows[:, :, :, None, None]    # (m, K-1, N, K, 1)
    B = None
    if out is None:
        B = np.empty((m, K - 1, N, K, N))
        out = ((slice(0, m), B),)
    a = np.arange(N)
    for intervals, view in out:
        np.multiply(factor[intervals], JT[intervals, None], out=view)
        for j in range(K - 1):
            view[:, j, a, j + 1, a] += inv_rows[intervals, j, :]
            view[:, j, a, 0, a] -= inv_rows[intervals, j, :]
    if B is not None:
        B = B.reshape(m, (K - 1) * N, K * N)
    return B, rows.reshape(m, (K - 1) * N)


class CondensedLU:
    """LU of the collocation Jacobian by condensation of the interior stages.

    Works in scaled variables z = U / scale (state scales, per point) and
    scaled rows (collocation rows divided by the sum of their scaled entries,
    join rows by the scale of their state, BC rows by sum_c |dg/dw_c| scale_c),
    where every entry is O(1).  For each
    interval the (K-1) N stage equations are linear in (x_i, V_i, x_{i+1}) --
    end values and the (K-2) N interior stage values V_i.  The interior stages
    are eliminated with the inverse of the square block of stages 2..K-1
    (:meth:`_schur`, a batched inverse) or, where that block is ill-conditioned,
    a QR factorisation
    of the V_i block (batched over the intervals; no pivoting needed, so no
    breakdown where the interior block alone is singular); either splits them into
    (K-2) N equations that give V_i from the end values and N condensed
    equations C1_i x_i + C2_i x_{i+1} = c_i (COLNEW's condensation).  The
    condensed system in the mesh-point values alone, with the boundary
    conditions on w(start) above and those on w(end) below, is block
    bidiagonal: banded LAPACK LU (``dgbtrf``) with half-bandwidths < 2N.
    Conditions that couple both ends fall back to SuperLU on the condensed
    system.

    Parameters
    ----------
    disc : Discretization
    lin : Linearisation
        At the current iterate.
    scale : ndarray, shape (N,)
        State scales.
    """

    def __init__(self, disc: "Discretization", lin: Linearisation, scale: np.ndarray):
        self.disc = disc
        N, K, m = disc.n_states, disc.tableau.stages, disc.n_intervals
        nv = (K - 2) * N
        self.nv = nv
        self.col_scale = np.tile(scale, disc.n_points)
        # --- row scales of the full system
        bc_norm = np.abs(lin.bc_jac) @ np.concatenate([scale, scale])
        self.bc_row_scale = 1.0 / np.where(bc_norm > 0, bc_norm, 1.0)
        row_scale = np.tile(1.0 / scale, disc.n_points)       # collocation and joins: 1 / scale of the state
        row_scale[disc.bc_rows] = self.bc_row_scale
        self.row_scale = row_scale
        # --- interval blocks, scaled and row-equilibrated: (m, (K-1) N, K N)
        B, row_sums = _stage_blocks(disc, lin.J, scale, self._block_views(lin, scale))
        # residual norms use fully equilibrated rows (row r / sum_c |J_rc| scale_c): a
        # row whose terms cancel (shear: h*Omega*T against h*W*cos(phi)) then has its
        # round-off at ~eps, not at eps times the size of the cancelling terms
        norm_rows = self.row_scale.copy()
        norm_rows[disc.collocation_rows] /= row_sums.ravel()
        if len(disc.join_left):
            norm_rows[disc.join_rows] /= (np.abs(lin.join_left) + np.abs(lin.join_right)).ravel()
        self.norm_row_scale = norm_rows
        self.row_scale = self.row_scale.copy()
        self.row_scale[disc.collocation_rows] = norm_rows[disc.collocation_rows]
        self.singular = None
        self._lin, self._scale = lin, scale
        self._factor(lin, scale, B)

    def _block_views(self, lin, scale):
        """Where :func:`_stage_blocks` writes the blocks: None (a new array)."""
        return None

    def _factor(self, lin, scale, B):
        disc = self.disc
        N, nv = disc.n_states, self.nv
        M1, MV, MK = B[:, :, :N], B[:, :, N:N + nv], B[:, :, N + nv:]
        if nv and self._schur(M1, MV, MK):
            if self.singular is None:
                return
            # a large inverse can cancel the condensed pivots away: whether the
            # Jacobian is singular is decided by the orthogonal condensation below
            self.singular = None
        if nv:
            Q, Rq = np.linalg.qr(MV, mode="complete")
            R11 = Rq[:, :nv, :]
            diag = np.abs(np.diagonal(R11, axis1=1, axis2=2))
            if not np.all(np.isfinite(diag)) or not diag.min() > SINGULAR_PIVOT_RATIO * max(diag.max(), 1e-300):
                self.singular = "the interior-stage block of an interval is rank deficient"
                return
            Wt = np.linalg.solve(R11, Q[:, :, :nv].transpose(0, 2, 1))              # (m, nv, (K-1)N)
            self.Wt, self.W1, self.WK = Wt, Wt @ M1, Wt @ MK
            self.QpT = Q[:, :, nv:].transpose(0, 2, 1)                                # (m, N, (K-1)N)
            C1, C2 = self.QpT @ M1, self.QpT @ MK
        else:  # K = 2 (trapezoidal rule): no interior stages
            self.QpT = None
            C1, C2 = M1, MK
        self._assemble_condensed(lin, scale, C1, C2)

    def _schur(self, M1, MV, MK) -> bool:
        """Condense with the inverse of the interior-stage rows' block; False if it is ill-conditioned.

        Rows of stages 2..K-1 (the first (K-2) N) against the interior columns form
        the square block M_VV = I - h A_VV (x) J (scaled, row-equilibrated): V =
        M_VV^-1 (b_V - M_V1 x_i - M_VK x_i+1), and the stage-K rows give the
        condensed equations.  One batched inverse of (K-2) N blocks and a few
        products: about a quarter of the flops of the complete QR below, and no
        wider band.  M_VV is singular only where h mu lambda(J) = 1 for an
        eigenvalue mu of A_VV; an inverse whose residual max |M_VV inv - I|
        exceeds SCHUR_MAX_RESIDUAL falls back to the QR condensation, which
        needs no such block.  (The residual, not the size of the inverse: the
        columns of states that are zero -- the out-of-plane ones on a planar
        riser -- carry scales 1e-6 of their unit group, which makes the inverse
        large without making the elimination inaccurate.)  A condensed system
        that then looks singular is refactorised by QR before that is reported
        (an inverse of size ~1e6, as at theta = pi/2 - 1e-6, can cancel pivots).
        """
        N, nv = self.disc.n_states, self.nv
        m = M1.shape[0]
        MVV = MV[:, :nv, :]
        try:
            inv = np.linalg.inv(MVV)
        except np.linalg.LinAlgError:
            return False
        if not np.all(np.isfinite(inv)):
            return False
        residual = MVV @ inv
        residual[:, np.arange(nv), np.arange(nv)] -= 1.0
        if not np.max(np.abs(residual)) <= SCHUR_MAX_RESIDUAL:
            return False
        W1, WK = inv @ M1[:, :nv], inv @ MK[:, :nv]
        MKV = MV[:, nv:, :]                                                          # (m, N, nv)
        self.Wt = np.zeros((m, nv, nv + N))
        self.Wt[:, :, :nv] = inv
        self.W1, self.WK = W1, WK
        self.QpT = np.zeros((m, N, nv + N))
        self.QpT[:, :, :nv] = -(MKV @ inv)
        self.QpT[:, :, nv:] = np.eye(N)
        self._assemble_condensed_from(M1[:, nv:] - MKV @ W1, MK[:, nv:] - MKV @ WK)
        return True

    def _assemble_condensed_from(self, C1, C2):
        self._assemble_condensed(self._lin, self._scale, C1, C2)

    def _bc_scaled(self, lin, scale):
        return lin.bc_jac * self.bc_row_scale[:, None] * np.concatenate([scale, scale])[None, :]

    def _condensed_structure(self, top, mixed):
        """Positions in the condensed system (mesh-point values only), cached per BC layout."""
        disc = self.disc
        key = ("condensed", top, mixed)
        if key in disc._lu_structures:
            return disc._lu_structures[key]
        N, m, n_seg = disc.n_states, disc.n_intervals, disc.n_segments
        nr = N * (m + n_seg)
        n_a = len(top)
        others = [r for r in range(N) if r not in top]
        row_of = np.empty(N, dtype=np.int64)
        row_of[list(top)] = np.arange(n_a)
        row_of[others] = nr - len(others) + np.arange(len(others))
        rho_left = np.arange(m) + disc.interval_segment                       # condensed point of x_i
        base = n_a + N * rho_left                                              # first row of interval i
        r_int = np.broadcast_to((base[:, None] + np.arange(N))[:, :, None], (m, N, N)).ravel()
        c_int = np.broadcast_to((N * rho_left[:, None] + np.arange(N))[:, None, :], (m, N, N)).ravel()
        rows, cols = [r_int, r_int], [c_int, c_int + N]
        rho_end = np.array([sl.stop for sl in disc.interval_slices[:-1]], dtype=int) + np.arange(n_seg - 1)
        jr = (n_a + N * rho_end[:, None] + np.arange(N)).ravel()
        jc = (N * rho_end[:, None] + np.arange(N)).ravel()
        rows += [jr, jr]
        cols += [jc, jc + N]
        br, bc, _ = _bc_entries(np.zeros((N, 2 * N)), top, mixed, row_of, np.arange(N), nr - N + np.arange(N))
        structure = {"band": _BandStructure(np.concatenate(rows + br), np.concatenate(cols + bc), nr),
                     "nr": nr, "rho_left": rho_left, "interval_rows": (base[:, None] + np.arange(N)).ravel(),
                     "join_rows": jr, "bc_rows_top": row_of[list(top)], "bc_rows_other": row_of[others],
                     "others": np.array(others, dtype=int), "row_of": row_of}
        disc._lu_structures[key] = structure
        return structure

    def _assemble_condensed(self, lin, scale, C1, C2):
        bcs = self._bc_scaled(lin, scale)
        self.top, mixed = _bc_layout(bcs)
        self.cs = cs = self._condensed_structure(self.top, mixed)
        N = self.disc.n_states
        _, _, bv = _bc_entries(bcs, self.top, mixed, cs["row_of"], np.arange(N), np.arange(N))
        values = np.concatenate([C1.ravel(), C2.ravel(), lin.join_left.ravel(), -lin.join_right.ravel()] + bv)
        self.lu = cs["band"].factor(values)
        self.singular = self.lu.singular

    def solve(self, b: np.ndarray) -> np.ndarray:
        """z with (scaled J) z = b, both in the row/column order of the Discretization, shape (n,)."""
        disc, cs = self.disc, self.cs
        N, K, m = disc.n_states, disc.tableau.stages, disc.n_intervals
        bcol = b[disc.collocation_rows].reshape(m, (K - 1) * N)
        b_bc = b[disc.bc_rows]
        rhs = np.empty(cs["nr"])
        rhs[cs["bc_rows_top"]] = b_bc[list(self.top)]
        rhs[cs["bc_rows_other"]] = b_bc[cs["others"]]
        c = bcol if self.QpT is None else np.einsum("mnr,mr->mn", self.QpT, bcol)
        rhs[cs["interval_rows"]] = c.ravel()
        rhs[cs["join_rows"]] = b[disc.join_rows]
        x = self.lu.solve(rhs).reshape(-1, N)                                   # (m + S, N)
        rho_left = cs["rho_left"]
        z = np.empty((disc.n_points, N))
        z[disc.interval_points[:, 0]] = x[rho_left]
        z[disc.interval_points[:, -1]] = x[rho_left + 1]
        if self.nv:
            V = (np.einsum("mvr,mr->mv", self.Wt, bcol) - np.einsum("mvn,mn->mv", self.W1, x[rho_left])
                 - np.einsum("mvn,mn->mv", self.WK, x[rho_left + 1]))
            z[disc.interval_points[:, 1:-1]] = V.reshape(m, K - 2, N)
        return z.ravel()

    def solve_unscaled(self, b: np.ndarray) -> np.ndarray:
        """x with J x = b (unscaled), shape (n,)."""
        return self.col_scale * self.solve(self.row_scale * b)


class BandedLU(CondensedLU):
    """The same scaled system, factorised whole: banded LAPACK LU of all stage unknowns.

    Rows in the order of s (BCs on w(start) first, on w(end) last), unknowns
    point after point: half-bandwidths ~ (K-1) N and K N.  One ``dgbtrf`` call
    instead of a batched QR per interval: faster for small N K, where numpy's
    per-matrix overhead of batched dense algebra dominates.
    """

    def _full_structure(self, top, mixed):
        """Band positions of all entries, rows in the order of s, cached per BC layout.

        Interval i's block sits at rows n_a + i (K-1) N + N seg(i) and columns
        N (i (K-1) + seg(i)) (each segment adds one point and N join rows), so
        row - column is the same for every interval: the band positions of all
        blocks are one (K-1) N x K N template shifted by a column offset.
        """
        disc = self.disc
        key = ("full", top, mixed)
        if key in disc._lu_structures:
            return disc._lu_structures[key]
        N, K, m, n = disc.n_states, disc.tableau.stages, disc.n_intervals, disc.n
        n_a = len(top)
        others = [r for r in range(N) if r not in top]
        order = np.concatenate([np.array(top, dtype=int), disc.rows_in_s_order, np.array(others, dtype=int)])
        new_row = np.empty(n, dtype=np.int64)
        new_row[order] = np.arange(n)                                    # order: new row -> old row
        # the small entries: joins and boundary conditions, with explicit positions
        jr = new_row[disc.join_rows.start + np.arange(len(disc.join_left) * N)]
        rows = [jr, jr]
        cols = [(disc.join_left[:, None] * N + np.arange(N)).ravel(),
                (disc.join_right[:, None] * N + np.arange(N)).ravel()]
        br, bc, _ = _bc_entries(np.zeros((N, 2 * N)), top, mixed, new_row[:N], np.arange(N),
                                (disc.n_points - 1) * N + np.arange(N))
        small_r, small_c = np.concatenate(rows + br), np.concatenate(cols + bc)
        r_loc, c_loc = np.arange((K - 1) * N)[:, None], np.arange(K * N)[None, :]
        offsets = n_a + r_loc - c_loc                                     # row - column in every block
        kl = int(max(offsets.max(), np.max(small_r - small_c)))
        ku = int(max(-offsets.min(), np.max(small_c - small_r)))
        band = _BandStructure.__new__(_BandStructure)
        band.n, band.kl, band.ku = n, kl, ku
        band.banded = (kl + ku + 1) * 4 <= n
        if band.banded:
            band.ldab = ldab = 2 * kl + ku + 1
            # In Fortran band storage entry (R, C) sits at C ldab + kl + ku + R - C;
            # for entry (r, c) of interval i's block that is base_i + r + c (ldab - 1),
            # base_i = first_col_i ldab + kl + ku + n_a, and base_i steps by
            # (K-1) N ldab from interval to interval inside a segment: each
            # segment's blocks are one strided view of the band array.
            first_col = N * (np.arange(m) * (K - 1) + disc.interval_segment)          # (m,)
            base = first_col * ldab + kl + ku + n_a
            band.block_views = tuple((sl.start, sl.stop, int(base[sl.start]))
                                     for sl in disc.interval_slices if sl.stop > sl.start)
            band.block_step = (K - 1) * N * ldab          # between intervals of a segment
            band.flat = small_c * ldab + (kl + ku + small_r - small_c)
        else:  # SuperLU needs the explicit positions
            r_blk = (n_a + (np.arange(m) * (K - 1) * N + N * disc.interval_segment)[:, None, None]
                     + r_loc[None] + 0 * c_loc[None])
            c_blk = (N * (np.arange(m) * (K - 1) + disc.interval_segment))[:, None, None] + c_loc[None] + 0 * r_loc[None]
            band.rows = np.concatenate([r_blk.ravel(), small_r])
            band.cols = np.concatenate([c_blk.ravel(), small_c])
        structure = {"band": band, "order": order}
        disc._lu_structures[key] = structure
        return structure

    def _block_views(self, lin, scale):
        """Views of the band storage where the interval blocks go (banded case), else None."""
        bcs = self._bc_scaled(lin, scale)
        top, mixed = _bc_layout(bcs)
        self._bcs, self._top, self._mixed = bcs, top, mixed
        self.fs = fs = self._full_structure(top, mixed)
        band = fs["band"]
        self._ab = None
        if not band.banded:
            return None
        disc = self.disc
        N, K = disc.n_states, disc.tableau.stages
        self._ab = ab = np.zeros(band.ldab * band.n)
        # entry (r, c) = (j N + a, l N + b) of interval i sits at base_i + r + c (ldab - 1)
        item = ab.itemsize
        step, ldab = band.block_step, band.ldab
        strides = (step * item, N * item, item, N * (ldab - 1) * item, (ldab - 1) * item)
        return [(slice(start, stop), np.lib.stride_tricks.as_strided(
                    ab[base:], shape=(stop - start, K - 1, N, K, N), strides=strides))
                for start, stop, base in band.block_views]

    def _factor(self, lin, scale, B):
        bcs, top, mixed, fs = self._bcs, self._top, self._mixed, self.fs
        N = self.disc.n_states
        _, _, bv = _bc_entries(bcs, top, mixed, np.zeros(N, dtype=int), np.arange(N), np.arange(N))
        small = np.concatenate([lin.join_left.ravel(), -lin.join_right.ravel()] + bv)
        band = fs["band"]
        if self._ab is not None:   # the blocks are in the band storage already
            self._ab[band.flat] = small
            self.lu = _BandLU(band, None, ab=self._ab)
            self._ab = None
        else:
            self.lu = band.factor(np.concatenate([B.ravel(), small]))
        self.singular = self.lu.singular

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self.lu.solve(b[self.fs["order"]])


#: Largest residual max |M_VV inv - I| of the inverse interior-stage block
#: accepted by the Schur condensation (CondensedLU._schur): the row-equilibrated
#: block has O(1) rows, so this is ~ eps times its (column-scaling-free) condition
#: number, i.e. cond <= ~1e8; an error 1e-8 in the eliminated stages perturbs the
#: Newton step relatively by as much, which only slows Newton (xtol >= 1e-12)
#: from quadratic to a contraction 1e-8 per step.
SCHUR_MAX_RESIDUAL = 1e-8
#: Condensation pays off when the interior-stage blocks are large: batched dense
#: algebra per interval beats one wide banded LU from (K-1) N >= 36 (3-D at
#: orders >= 6), measured on the static2d/static3d MMS and catenary cases.
CONDENSE_FROM = 36


def factorize(disc: Discretization, lin: Linearisation, scale: np.ndarray) -> CondensedLU:
    """The LU Newton uses: :class:`CondensedLU` for large stage blocks, else :class:`BandedLU`."""
    cls = CondensedLU if (disc.tableau.stages - 1) * disc.n_states >= CONDENSE_FROM else BandedLU
    return cls(disc, lin, scale)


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


def _quiet_floating_point(fn):
    """Run ``fn`` with floating-point warnings off: the solver checks for non-finite
    values itself (trial steps onto theta = pi/2, line-search overshoots) and
    reports them as statuses."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)
    return wrapper


@_quiet_floating_point
def newton(disc: Discretization, U0: np.ndarray, xtol: float = 1e-10, max_iter: int = 30,
           progress: Callable[[str, dict], None] | None = None,
           param_overrides: ParamOverrides | None = None, kappa: float | None = None,
           predict: bool = True, reuse_jacobian: bool = True) -> NewtonOutcome:
    """Damped Newton on ``disc.residual(U) = 0`` with the analytic Jacobian.

    In scaled variables (see :class:`CondensedLU`) each step solves the linear
    system and is damped by backtracking until the 2-norm of the scaled
    residual falls by the Armijo fraction.  After a small full step the LU is
    reused (chord steps) while they contract by REUSE_MAX_CONTRACTION or better.
    Converged when, after a full step, the scaled residual is <= xtol and the
    scaled step is <= xtol or (``predict``) the error left after it is below
    xtol / PREDICTION_SAFETY: kappa * step^2 after a Newton step, with kappa the
    largest step_k / step_{k-1}^2 seen (here or, through ``kappa``, on earlier
    meshes), and theta / (1 - theta) * step after a chord step contracting by theta.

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
    lin = disc._linearisation(U, param_overrides)
    R = lin.R
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(lin.J)) and np.all(np.isfinite(lin.bc_jac))):
        return NewtonOutcome(U, 1, "the residual or Jacobian is not finite at the initial guess", 0, R, [])
    history, previous = [], None   # previous: (step, damping, fresh)
    row_scale, lu, fresh = None, None, True
    singular_full_step = None      # the last full Newton step that landed on theta = +-pi/2

    def failure(message):
        """Status 1, or 4 when the full steps were landing on the Euler-angle singularity."""
        if singular_full_step is not None:
            return NewtonOutcome(U, 4, f"{message}; its full steps land on the Euler-angle singularity: "
                                 f"{singular_full_step}", iteration, r, history)
        return NewtonOutcome(U, 1, message, iteration, r, history)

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
                return NewtonOutcome(U, 3, f"singular Jacobian at Newton iteration {iteration}: {lu.singular}",
                                     iteration, row_scale * R, history)
        r = row_scale * R
        dz = -lu.solve(lu.row_scale * R)
        if not np.all(np.isfinite(dz)):
            return NewtonOutcome(U, 3, f"singular Jacobian at Newton iteration {iteration}: non-finite step",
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
                return failure(f"Newton did not converge: the line search failed at iteration {iteration} "
                               f"(scaled residual {np.max(np.abs(r)):.3e}, scaled step {step:.3e})")
        if not fresh and not (finite and damping == 1.0):
            fresh = True  # rejected chord step: same iterate, new Jacobian
            lin = disc._linearisation(U, param_overrides)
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
            return NewtonOutcome(U, 4, singular, iteration, r, history)
        if damping == 1.0 and res <= xtol and (step <= xtol or PREDICTION_SAFETY * predicted <= xtol):
            return NewtonOutcome(U, 0, f"Newton converged in {iteration} iterations", iteration, r, history,
                                 lu, kappa)
        fresh = not (reuse_jacobian and damping == 1.0 and step <= REUSE_MAX_STEP
                     and (theta is None or theta <= REUSE_MAX_CONTRACTION))
        if fresh:
            lin = disc._linearisation(U, param_overrides)
            if not (np.all(np.isfinite(lin.J)) and np.all(np.isfinite(lin.bc_jac))):
                return NewtonOutcome(U, 1, f"the Jacobian is not finite at Newton iteration {iteration}",
                                     iteration, r, history)
    return failure(f"Newton did not converge in {max_iter} iterations (scaled residual "
                   f"{np.max(np.abs(r)):.3e}, last scaled step {history[-1]['step']:.3e})")


# --------------------------------------------------------------------------- #
# 4. the result                                                               #
# --------------------------------------------------------------------------- #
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


STATUS_MESSAGES = {
    0: "converged",
    1: "Newton did not converge",
    2: "mesh limit reached before the error estimate met the tolerance",
    3: "singular Jacobian",
    4: "Euler-angle singularity (theta = +-pi/2)",
}


@dataclasses.dataclass(repr=False)
class StaticResult:
    """The outcome of :func:`solve_static` (scipy-style).

    Attributes
    ----------
    status : int
        0 converged; 1 Newton did not converge; 2 mesh limit reached (max_nodes
        or adaptation cycles); 3 singular Jacobian; 4 Euler-angle singularity.
    message : str
    success : bool
        status == 0.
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

    status: int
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
        return self.status == 0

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


def _make_result(disc, U, status, message, niter, scaled_residual, t0, errors=None,
                 estimate=float("nan")) -> StaticResult:
    errors = np.empty(0) if errors is None else errors
    return StaticResult(status=status, message=message, residual=_residual_parts(disc, scaled_residual),
                        mesh=disc.mesh.copy(), sol=disc.solution(U), s=disc.s.copy(), w=disc.unpack(U),
                        niter=niter, n_nodes=len(disc.mesh), wall_time=time.perf_counter() - t0,
                        error_estimate=estimate, states=disc.states, order=disc.order,
                        interval_errors=errors, discretization=disc, U=U)


# --------------------------------------------------------------------------- #
# 5. the driver                                                               #
# --------------------------------------------------------------------------- #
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
#: lazy-wave scenes at orders 6 and 8, tol 1e-6 ... 1e-8 (measured: the lazy wave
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


@_quiet_floating_point
def solve_static(problem: StaticProblem, guess, tol: float = 1e-8, order: int = 6, max_nodes: int = 20000,
                 max_newton: int = 30, progress: Callable[[str, dict], None] | None = None,
                 initial_mesh=None, adapt: bool = True) -> StaticResult:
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
        :func:`state_scales`), is driven below tol.
    order : int
        Order at the mesh points: 4, 6, 8 (Lobatto IIIA with 3, 4, 5 stages), or
        any even order from 2 to 12.
    max_nodes : int
        Largest number of mesh points; status 2 when the adaptation needs more.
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
            _uniform_mesh(segments, DEFAULT_INITIAL_INTERVALS)
    meshes = _split_mesh(np.asarray(initial_mesh, dtype=float), segments)
    guess_fn = _guess_function(guess, N)
    xtol = float(np.clip(NEWTON_TOL_FRACTION * tol, NEWTON_TOL_MIN, NEWTON_TOL_MAX))
    total_newton, retries, kappa = 0, 0, None
    previous = None   # (meshes, indicators) of the last mesh: observed local orders
    previous_estimate, relax = None, 1.0

    def finish(result: StaticResult) -> StaticResult:
        result.wall_time = time.perf_counter() - t0
        report("done", {"status": result.status, "message": result.message, "wall_time": result.wall_time})
        return result

    for cycle in range(MAX_ADAPT_CYCLES):
        disc = Discretization(problem, _join_meshes(meshes), order)
        report("mesh", {"cycle": cycle, "n_nodes": len(disc.mesh), "n_unknowns": disc.n})
        U0 = disc.pack(_guess_values(guess_fn, disc))
        singular = euler_singularity(disc.states, disc.s, disc.unpack(U0), disc.segment_of_point)
        if singular is not None:
            return finish(_make_result(disc, U0, 4, f"{singular} (in the initial guess)", total_newton,
                                       np.full(disc.n, np.nan), t0))
        outcome = newton(disc, U0, xtol, max_newton, report, kappa=kappa)
        total_newton += outcome.niter
        kappa = outcome.kappa if outcome.kappa is not None else kappa
        if outcome.status == 1 and cycle == retries and retries < MAX_NEWTON_RETRIES \
                and 2 * len(disc.mesh) <= max_nodes:
            # Newton failed on the first mesh tried: it may be too coarse for the
            # guess (unresolved boundary layers); retry from the guess on a finer one.
            retries += 1
            meshes = _split_uniformly(meshes, 2)
            continue
        if outcome.status != 0:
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
            return finish(_make_result(disc, outcome.U, 0, message, total_newton, outcome.scaled_residual,
                                       t0, indicators, estimate))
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
            new_meshes = _split_uniformly(meshes, 2)
        n_new = sum(len(x) for x in new_meshes) - len(new_meshes) + 1
        report("error", {"cycle": cycle, "error_estimate": estimate,
                         "n_refined": int(np.sum(indicators > threshold)), "n_nodes_next": n_new})
        if n_new > max_nodes:
            return finish(_make_result(
                disc, outcome.U, 2, f"mesh limit: the next mesh needs {n_new} > max_nodes = {max_nodes} nodes; "
                f"error estimate {estimate:.2e} > tol {tol:g} on {len(disc.mesh)} nodes", total_newton,
                outcome.scaled_residual, t0, indicators, estimate))
        guess_fn = _guess_function(disc.solution(outcome.U), N)
        previous = (meshes, indicators)
        meshes = new_meshes
    return finish(_make_result(disc, outcome.U, 2, f"mesh adaptation did not meet tol {tol:g} in "
                               f"{MAX_ADAPT_CYCLES} cycles; error estimate {estimate:.2e}", total_newton,
                               outcome.scaled_residual, t0, indicators, estimate))
