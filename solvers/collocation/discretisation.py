"""Stage 3 of :mod:`solvers.collocation`: the collocation equations on a fixed mesh.

Input: a :class:`~solvers.problem.StaticProblem`, a mesh (m + 1,) and the
order.  Output: a :class:`Discretization` -- the unknowns U (n,) (n = N P: the
N states at the P collocation points), the residual (n,), its analytic sparse
Jacobian (n, n), parameter derivatives (n,) and the Jacobian in block form for
the factorisations of stage 4 (:meth:`Discretization.linearisation`) -- and,
for a U, the piecewise polynomial :class:`CollocationSolution`, (M,) -> (N, M).
The error estimates of a U (stage 6, :mod:`.estimates`) are methods too.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..problem import StaticProblem
from . import estimates
from .linalg import Linearisation
from .mesh import join_meshes, split_mesh
from .parameters import ParamOverrides, concatenate_params, jacobian_pattern, segment_values
from .scaling import SAME_UNIT_FLOOR, absolute_floors
from .tableau import lobatto_tableau

if TYPE_CHECKING:   # the whole sparse Jacobian is for continuation and tests: scipy.sparse on first use
    import scipy.sparse as sparse

#: Relative finite-difference step for boundary-condition Jacobians (central
#: differences: error O(step^2) ~ 1e-12, round-off O(eps/step) ~ 2e-11).
BC_FD_STEP = 6e-6
#: Relative step of d_residual_d_param (central differences, same reasoning).
PARAM_FD_STEP = 1e-6
#: Moment component -> the rigidity that multiplies it in the bending/twisting moment.
MOMENT_RIGIDITY = {"Omega_eta": "EI_eta", "Omega_xi": "EI_xi", "Omega_zeta": "GI_p"}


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
    param_names : tuple of str
        The module's PARAMS.
    lu_structures : dict
        Index arrays of the factorisations of stage 4 (:mod:`.linalg`), cached
        there per layout of the boundary conditions.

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
        self.segment_meshes = split_mesh(mesh, segments)
        self.mesh = join_meshes(self.segment_meshes)
        self.length = problem.length
        floors = getattr(problem, "scale_floors", None) or {}
        self._absolute_floor = np.maximum(absolute_floors(self.units, self.length),
                                          [float(floors.get(name, 0.0)) for name in self.states])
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
        self.param_names = names
        defaults = dict(getattr(self.module, "PARAM_DEFAULTS", {}))
        self._point_params = concatenate_params(
            [segment_values(seg, self.s[sl], names, defaults) for seg, sl in zip(segments, self.point_slices)],
            [sl.stop - sl.start for sl in self.point_slices], names)
        nq = len(self.tableau.quad_nodes)
        self.quad_s = (self.interval_left[:, None] + self.h[:, None] * self.tableau.quad_nodes[None, :]).ravel()
        quad_slices = [slice(sl.start * nq, sl.stop * nq) for sl in self.interval_slices]
        self._quad_slices = quad_slices
        self._quad_params = concatenate_params(
            [segment_values(seg, self.quad_s[sl], names, defaults) for seg, sl in zip(segments, quad_slices)],
            [sl.stop - sl.start for sl in quad_slices], names)
        self._point_source = self._source(segments, self.s, self.point_slices)
        self._quad_source = self._source(segments, self.quad_s, quad_slices)

        # --- moment continuity at joins --------------------------------------
        self._moment_rows = [(i, MOMENT_RIGIDITY[name]) for i, name in enumerate(self.states)
                             if problem.moment_continuity and name in MOMENT_RIGIDITY
                             and MOMENT_RIGIDITY[name] in names]

        self._pattern = jacobian_pattern(self.module)
        self._rows = None            # COO structure of the public Jacobian, built on first use
        #: index arrays of the factorisations of stage 4, per BC layout (filled by .linalg)
        self.lu_structures = {}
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
            import scipy.sparse as sparse

            order = sparse.coo_matrix((np.arange(1, len(self._rows) + 1, dtype=float), (self._rows, self._cols)),
                                      shape=(self.n, self.n)).tocsc()
            order.sort_indices()
            if order.nnz != len(self._rows):
                raise RuntimeError("Jacobian structure has duplicate entries")  # a bug, not a user error
            self._csc = (order.data.astype(np.int64) - 1, order.indices, order.indptr)
        return self._csc

    def csc_from_values(self, values: np.ndarray) -> sparse.csc_matrix:
        """The Jacobian (n, n) as CSC from its COO values (order of the internal structure)."""
        import scipy.sparse as sparse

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

    def rhs_at_points(self, U: np.ndarray, w: np.ndarray, param_overrides: ParamOverrides | None = None
                      ) -> np.ndarray:
        """f(s, w) + q at the points (N, P) for U (n,) and w = unpack(U) (N, P); reuses the last
        residual's or linearisation's evaluation when U is the same (Newton's last iterate)."""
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
                               f"expected one of {self.param_names}")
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

    def bc_jacobian(self, w: np.ndarray) -> np.ndarray:
        """The boundary conditions' Jacobian at the states w (N, P): (N, 2N), row r =
        [d g_r / d w(start), d g_r / d w(end)] (analytic, or central differences)."""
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
        bc = self.bc_jacobian(w).ravel()
        Jp = J[self._pat_rows, self._pat_cols][:, self.interval_points]       # (E, m, K)
        coef = -self.h[:, None, None] * self.tableau.A[1:][None, :, :]        # (m, K-1, K)
        col = coef[..., None] * Jp.transpose(1, 2, 0)[:, None, :, :] + self._identity_values[None]
        if len(self.join_left):
            cl, cr = self._join_coefficients(p)
            joins = np.stack([cl, -cr], axis=2).ravel()
        else:
            joins = np.empty(0)
        return np.concatenate([bc, col.ravel(), joins])

    def linearisation(self, U: np.ndarray, param_overrides: ParamOverrides | None = None,
                      residual: bool = True) -> Linearisation:
        """Residual (n,) and the Jacobian in block form at U (n,) from one rhs_jac pass (Newton's hot
        path): the input of the factorisations of stage 4.  ``residual=False``: R is None (Newton
        has the residual of U already, from its line search)."""
        w = self.unpack(U)
        p = self._resolve(param_overrides)
        f, J = self.module.rhs_jac(self.s, w, p)
        if self._point_source is not None:
            f = f + self._point_source
        if not param_overrides:
            self._last_f = (np.array(U, dtype=float), f)
        cl, cr = self._join_coefficients(p)
        R = self._assemble_residual(w, f, p) if residual else None
        return Linearisation(R, w, J, self.bc_jacobian(w), cl, cr)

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
            raise KeyError(f"{name!r} is not a parameter of {self.module.NAME}; expected one of {self.param_names}")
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
    def quadrature_rhs_jac(self, u: np.ndarray, param_overrides: ParamOverrides | None = None):
        """f + q and d f / d w at the Gauss points of the error estimate (``self.quad_s``, shape (Q,)).

        Parameters
        ----------
        u : ndarray, shape (N, Q)
            States there.
        param_overrides : mapping, optional
            See the class notes.

        Returns
        -------
        (ndarray, shape (N, Q); ndarray, shape (N, N, Q))
        """
        g, J = self.module.rhs_jac(self.quad_s, u, self._resolve(param_overrides, "quad"))
        if self._quad_source is not None:
            g = g + self._quad_source
        return g, J

    def state_scale(self, U: np.ndarray) -> np.ndarray:
        """Per-state scales (N,) of U (n,), see :func:`.scaling.state_scales`."""
        return self._scales(U.reshape(self.n_points, self.n_states).T)

    def _scales(self, w: np.ndarray) -> np.ndarray:
        """state_scales(w, self.units) with the unit groups precomputed."""
        magnitude = np.max(np.abs(w), axis=1)
        magnitude = np.where(np.isfinite(magnitude), magnitude, 0.0)
        group_max = np.zeros(len(self._unit_group_ids))
        np.maximum.at(group_max, self._unit_group, magnitude)
        return np.maximum(np.maximum(magnitude, SAME_UNIT_FLOOR * group_max[self._unit_group]),
                          self._absolute_floor)

    # ------------------------------------------------------ error estimates
    def interval_errors(self, U: np.ndarray, param_overrides: ParamOverrides | None = None):
        """Local error estimate per interval: (indicators (m,), local errors (N, m)).

        See :func:`.estimates.interval_errors`.
        """
        return estimates.interval_errors(self, U, param_overrides)

    def global_error(self, U: np.ndarray, local: np.ndarray, factorization=None,
                     param_overrides: ParamOverrides | None = None) -> np.ndarray:
        """The global error (N, P) at the points, from the local errors (N, m).

        See :func:`.estimates.global_error`.
        """
        return estimates.global_error(self, U, local, factorization, param_overrides)

    def kink_locations(self, U: np.ndarray, intervals: np.ndarray) -> np.ndarray:
        """s* (I,) where f(s, u(s)) has a kink in each of the intervals (I,), nan where none is found.

        See :func:`.estimates.kink_locations`.
        """
        return estimates.kink_locations(self, U, intervals)

    def solution(self, U: np.ndarray, param_overrides: ParamOverrides | None = None) -> "CollocationSolution":
        """The piecewise collocation polynomial u(s) of U."""
        w = self.unpack(U)
        f = self.rhs_at_points(U, w, param_overrides)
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

    def _evaluate(self, s, lo, hi, rows=None):
        s = np.asarray(s, dtype=float)
        scalar = s.ndim == 0
        s = np.atleast_1d(s)
        i = np.clip(np.searchsorted(self.left[lo:hi], s, side="right") - 1, 0, hi - lo - 1) + lo
        tau = (s - self.left[i]) / self.h[i]
        weights = self.tableau.primitive(tau)                                  # (K, M)
        Y1, F = (self.Y1, self.F) if rows is None else (self.Y1[rows], self.F[rows])
        out = Y1[:, i] + self.h[i] * np.einsum("lm,nml->nm", weights, F[:, i, :])
        return out[:, 0] if scalar else out

    def __call__(self, s):
        """u(s): (M,) -> (N, M)."""
        return self._evaluate(s, 0, len(self.h))

    @property
    def n_segments(self) -> int:
        """Number of segments (joins between them: n_segments - 1)."""
        return len(self.interval_slices)

    def segment_bounds(self, k: int) -> tuple[float, float]:
        """(start, end) of segment k (m)."""
        sl = self.interval_slices[k]
        return float(self.left[sl.start]), float(self.left[sl.stop - 1] + self.h[sl.stop - 1])

    def segment_points(self, k: int) -> np.ndarray:
        """The collocation points of segment k, shape (P_k,): every interval's stage points
        s_i + c_j h_i (j = 1..K-1) and the segment's end, increasing -- where the solution is
        as accurate as the mesh makes it, and dense where the mesh was refined."""
        sl = self.interval_slices[k]
        left, h = self.left[sl], self.h[sl]
        stages = (left[:, None] + h[:, None] * self.tableau.c[None, :-1]).ravel()
        return np.append(stages, left[-1] + h[-1])

    def on_segment(self, k: int, s, rows=None):
        """u(s) from the polynomials of segment k only: (M,) -> (N, M), or with ``rows`` (a sequence
        of state indices, R of them) only those states, (R, M): the same values, less work where a
        search reads one state (the touchdown's y)."""
        sl = self.interval_slices[k]
        return self._evaluate(s, sl.start, sl.stop, rows)
