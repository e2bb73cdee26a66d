"""The linear problem of :mod:`solvers.modes` and its rectangular-collocation pencil.

Input: a :class:`LinearProblem` -- a generated dynamic variant (N states), S
contiguous segments with their parameters, the static state w0(s) (M,) ->
(N, M) on each, and N :class:`~.conditions.LinearBC` rows -- and the degree n
per segment.  Output: a :class:`Discretization`: the pencil K x = λ M x with
K, M sparse of size S N (n + 1) (Ruiz-equilibrated: diag(r) K diag(c)), the
column scaling c (S N (n + 1),) and the Lobatto nodes (n + 1,) of every
segment in s.
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sparse

from ..problem import Segment
from .chebyshev import barycentric_weights, chebyshev_gauss, chebyshev_lobatto, differentiation_matrix, \
    interpolation_matrix
from .conditions import LinearBC

#: Ruiz equilibration sweeps: each halves the log-spread of the row and column
#: max-norms, so 8 sweeps reduce a spread of 1e20 (EA ~ 1e10 next to 1/EA) to ~1.
RUIZ_SWEEPS = 8

#: Curvature state -> (rigidity, fluid rotary inertia) whose EI_e = EI - c^2 J_i
#: multiplies it in the moment (II.109-II.111), for moment continuity at joins.
_MOMENT_PARAMS = {"Omega_eta": ("EI_eta", "Ji_eta"), "Omega_xi": ("EI_xi", "Ji_xi"),
                  "Omega_zeta": ("GI_p", "Ji_zeta")}


@dataclasses.dataclass(frozen=True)
class LinearProblem:
    """w1_s = J(s)·w1 + λ A(s)·w1 on the segments, with N linear end conditions.

    Attributes
    ----------
    module : module
        A generated dynamic variant (``DYNAMIC = True``: has ``A``).
    segments : sequence of Segment
        Contiguous, with their parameters (names of PARAM_DEFAULTS may be omitted).
    static : sequence of callable
        One per segment: w0(s) for s of shape (M,) -> (N, M), the static state
        in the variant's STATES (velocities zero).  A single callable is used on
        every segment.
    bcs : sequence of LinearBC
        Exactly N = len(module.STATES) rows.
        Each segment must have s1 > s0 (a ValueError otherwise: a zero-length Chebyshev block
        has no derivative).
    moment_continuity : bool
        At joins keep EI_e·Ω continuous instead of Ω (see the module docstring).
    """

    module: object
    segments: Sequence[Segment]
    static: Sequence[Callable[[np.ndarray], np.ndarray]] | Callable[[np.ndarray], np.ndarray]
    bcs: Sequence[LinearBC]
    moment_continuity: bool = True

    def __post_init__(self):
        if not getattr(self.module, "DYNAMIC", False):
            raise ValueError(f"{getattr(self.module, 'NAME', '?')} is not a dynamic variant (no A matrix)")
        n = len(self.module.STATES)
        if len(self.bcs) != n:
            raise ValueError(f"end conditions: expected {n} for {self.module.NAME}, got {len(self.bcs)}")
        if callable(self.static):
            object.__setattr__(self, "static", tuple(self.static for _ in self.segments))
        if len(self.static) != len(self.segments):
            raise ValueError(f"static: expected one w0 per segment ({len(self.segments)}), got {len(self.static)}")
        for seg in self.segments:
            # the Chebyshev block of a segment maps [-1, 1] onto [s0, s1]: d/ds = (2 / h) d/dx
            if not (np.isfinite(seg.s0) and np.isfinite(seg.s1) and seg.s1 > seg.s0):
                raise ValueError(f"segments: {seg.name or 'a segment'} has length {seg.s1 - seg.s0:g} (s = {seg.s0:g} "
                                 f"to {seg.s1:g}); a Chebyshev segment needs s1 > s0")
        for a, b in zip(self.segments[:-1], self.segments[1:]):
            if not np.isclose(a.s1, b.s0):
                raise ValueError(f"segments: {a.name or 'segment'} ends at s = {a.s1} but the next starts at {b.s0}")
        for seg in self.segments:
            missing = [k for k in self.module.PARAMS if k not in seg.params and k not in self.module.PARAM_DEFAULTS]
            if missing:
                raise KeyError(f"segment {seg.name!r}: missing parameters {missing}")

    def params_at(self, k: int, s: np.ndarray) -> dict:
        """Parameters of segment k at the points s, with the variant's defaults filled in."""
        return {**self.module.PARAM_DEFAULTS, **self.segments[k].evaluate(s)}


@dataclasses.dataclass(frozen=True)
class Discretization:
    """The collocation pencil of a :class:`LinearProblem`.

    Attributes
    ----------
    problem : LinearProblem
    n : int
        Polynomial degree per segment (n + 1 Lobatto nodes).
    K, M : scipy.sparse.csc_matrix, shape (S N (n+1), S N (n+1))
        Equilibrated: K x̃ = λ M x̃ with x = col_scale·x̃.
    col_scale : ndarray, shape (S N (n+1),)
    nodes : list of ndarray, shape (n+1,) each
        The Lobatto nodes of each segment, in s [m].
    row_scale : ndarray, shape (S N (n+1),), or None
        The row scaling r of the equilibration (None: ones), for a right-hand side of the
        unscaled rows (:mod:`.response`): K x = b becomes K̃ x̃ = r b.
    """

    problem: LinearProblem
    n: int
    K: sparse.csc_matrix
    M: sparse.csc_matrix
    col_scale: np.ndarray
    nodes: list
    row_scale: np.ndarray | None = None

    @property
    def size(self) -> int:
        return self.K.shape[0]

    def unknown(self, segment: int, state: int, node: int) -> int:
        """Index of w1_state at a node of a segment in the unknown vector."""
        N = len(self.problem.module.STATES)
        return (segment * N + state) * (self.n + 1) + node

    def collocation_row(self, segment: int, state: int) -> int:
        """Index of the first of the n rows of state ``state``'s equation on ``segment``, imposed at the
        segment's Chebyshev-Gauss points (in their order); the join and end rows follow all of them."""
        N = len(self.problem.module.STATES)
        return (segment * N + state) * self.n

    def states_at_nodes(self, x: np.ndarray) -> list[np.ndarray]:
        """Unscaled unknowns x (size,) -> per segment, the (N, n+1) nodal values."""
        N = len(self.problem.module.STATES)
        return [seg.reshape(N, self.n + 1) for seg in np.split(np.asarray(x), len(self.nodes))]


def _ruiz(K: sparse.csr_matrix, sweeps: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings r, c with diag(r) K diag(c) of unit row and column max-norms.

    Ruiz, "A scaling algorithm to equilibrate both rows and columns norms in
    matrices", RAL-TR-2001-034: each sweep divides by the square roots of the
    current row and column max-norms.
    """
    coo = K.tocoo()
    rows, cols, v = coo.row, coo.col, np.abs(coo.data)
    r = np.ones(K.shape[0])
    c = np.ones(K.shape[1])
    for _ in range(sweeps):
        b = r[rows] * v * c[cols]
        rmax = np.zeros(K.shape[0])
        cmax = np.zeros(K.shape[1])
        np.maximum.at(rmax, rows, b)
        np.maximum.at(cmax, cols, b)
        rmax[rmax == 0] = 1.0
        cmax[cmax == 0] = 1.0
        r /= np.sqrt(rmax)
        c /= np.sqrt(cmax)
    return r, c


def _scaled(A: sparse.csr_matrix, r: np.ndarray, c: np.ndarray) -> sparse.csc_matrix:
    """diag(r) A diag(c), without sparse products."""
    coo = A.tocoo()
    return sparse.csc_matrix((r[coo.row] * coo.data * c[coo.col], (coo.row, coo.col)), shape=A.shape)


def discretize(problem: LinearProblem, n: int = 32, equilibrate: bool = True) -> Discretization:
    """Assemble the rectangular-collocation pencil (K, M) of ``problem`` at degree n per segment.

    Parameters
    ----------
    problem : LinearProblem
    n : int
        Polynomial degree per segment (>= 4).
    equilibrate : bool
        Ruiz-scale the pencil (:data:`RUIZ_SWEEPS`).

    Returns
    -------
    Discretization

    Raises
    ------
    ValueError
        n < 4, or a segment whose nodes coincide in floating point.
    """
    if n < 4:
        raise ValueError("n must be at least 4")
    mod = problem.module
    state_dependent_a = bool(getattr(mod, "A_DEPENDS_ON_STATE", False))
    N = len(mod.STATES)
    S = len(problem.segments)
    size = S * N * (n + 1)
    x = chebyshev_lobatto(n)
    bw = barycentric_weights(n)
    y = chebyshev_gauss(n)
    P = interpolation_matrix(x, bw, y)          # (n, n+1)
    D = differentiation_matrix(x, bw)           # (n+1, n+1) on [-1, 1]
    PD = P @ D
    Kr, Kc, Kv, Mr, Mc, Mv = [], [], [], [], [], []
    rows_n, cols_n = np.meshgrid(np.arange(n), np.arange(n + 1), indexing="ij")
    row = 0
    nodes = []

    def block(store_r, store_c, store_v, r0, c0, mat):
        nz = mat != 0.0
        store_r.append(r0 + rows_n[nz])
        store_c.append(c0 + cols_n[nz])
        store_v.append(mat[nz])

    for k, seg in enumerate(problem.segments):
        h = seg.s1 - seg.s0
        s_nodes = seg.s0 + 0.5 * (x + 1.0) * h
        if not np.all(np.diff(s_nodes) > 0.0):
            # a segment so short next to |s0| that its nodes round together: D would divide by zero
            raise ValueError(f"discretize: {seg.name or f'segment {k}'} (length {h:g} at s = {seg.s0:g}) is too short "
                             f"for degree {n}: its Chebyshev nodes coincide in floating point")
        s_col = seg.s0 + 0.5 * (y + 1.0) * h
        nodes.append(s_nodes)
        p = problem.params_at(k, s_col)
        w0 = np.asarray(problem.static[k](s_col), dtype=float)
        J = mod.jac(s_col, w0, p)               # (N, N, n)
        # a state-dependent A(s, w) (the cable's, II.104-II.105) at the static state: the
        # linearisation of A(w) w_t about w_t = 0 is A(w0) w1_t, its d(A(w) w_t)/dw term vanishes
        Am = mod.A(s_col, w0, p) if state_dependent_a else mod.A(s_col, p)   # (N, N, n)
        for i in range(N):
            r0 = row + i * n
            block(Kr, Kc, Kv, r0, (k * N + i) * (n + 1), PD * (2.0 / h))
            for j in range(N):
                c0 = (k * N + j) * (n + 1)
                if np.any(J[i, j] != 0.0):
                    block(Kr, Kc, Kv, r0, c0, -J[i, j][:, None] * P)
                if np.any(Am[i, j] != 0.0):
                    block(Mr, Mc, Mv, r0, c0, Am[i, j][:, None] * P)
        row += N * n
    # continuity at the joins
    for k in range(S - 1):
        s_join = problem.segments[k].s1
        left = problem.params_at(k, np.array([s_join]))
        right = problem.params_at(k + 1, np.array([s_join]))
        for i, name in enumerate(mod.STATES):
            wl, wr = 1.0, 1.0
            if problem.moment_continuity and name in _MOMENT_PARAMS:
                rig, ji = _MOMENT_PARAMS[name]
                # variants without internal flow have neither c nor J_i: EI_e = EI there
                wl = float(np.ravel(left[rig] - left.get("c", 0.0) ** 2 * left.get(ji, 0.0))[0])
                wr = float(np.ravel(right[rig] - right.get("c", 0.0) ** 2 * right.get(ji, 0.0))[0])
            Kr += [np.array([row, row])]
            Kc += [np.array([(k * N + i) * (n + 1) + n, ((k + 1) * N + i) * (n + 1)])]
            Kv += [np.array([wl, -wr])]
            row += 1
    # end conditions
    first, last = 0, (S - 1) * N * (n + 1)
    for bc in problem.bcs:
        for vec, store in ((bc.k_a, (Kr, Kc, Kv, first)), (bc.k_b, (Kr, Kc, Kv, last + n)),
                           (bc.m_a, (Mr, Mc, Mv, first)), (bc.m_b, (Mr, Mc, Mv, last + n))):
            vec = np.asarray(vec, dtype=float)
            nz = np.nonzero(vec)[0]
            sr, sc, sv, off = store
            sr.append(np.full(nz.size, row))
            sc.append(off + nz * (n + 1))
            sv.append(vec[nz])
        row += 1
    if row != size:  # an internal invariant: one row per unknown
        raise RuntimeError(f"discretize: assembled {row} rows for {size} unknowns")
    K = sparse.csr_matrix((np.concatenate(Kv), (np.concatenate(Kr), np.concatenate(Kc))), shape=(size, size))
    M = sparse.csr_matrix((np.concatenate(Mv) if Mv else np.zeros(0),
                           (np.concatenate(Mr) if Mr else np.zeros(0, int),
                            np.concatenate(Mc) if Mc else np.zeros(0, int))), shape=(size, size))
    if equilibrate:
        r, c = _ruiz(K, RUIZ_SWEEPS)
    else:
        r, c = np.ones(size), np.ones(size)
    return Discretization(problem=problem, n=n, K=_scaled(K, r, c), M=_scaled(M, r, c), col_scale=c, nodes=nodes,
                          row_scale=r)
