"""Stage 4 of :mod:`solvers.collocation`: the linear algebra of Newton's steps.

Input: a :class:`~.discretisation.Discretization`, its :class:`Linearisation`
at U (residual (n,), d f / d w (N, N, P), BC Jacobian (N, 2N), join
coefficients (n_joins, N)) and the state scales (N,).  Output: a factorisation
of the scaled, row-equilibrated Jacobian (:func:`factorize`):
:class:`CondensedLU` (condensation of the interior stages, then a banded LU of
the mesh-point system) or :class:`BandedLU` (one banded LU of the whole
system).  Its ``solve`` maps a scaled right-hand side (n,) to a scaled
solution (n,), ``solve_unscaled`` an unscaled one to an unscaled one, and
``singular`` says why the matrix is singular to working precision, or is None.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple, Sequence

import numpy as np
from scipy.linalg import lapack

if TYPE_CHECKING:
    from .discretisation import Discretization

#: A pivot of the equilibrated LU below this fraction of the largest one: the
#: Jacobian is singular to working precision (scaled entries are O(1)).
SINGULAR_PIVOT_RATIO = 1e-14


class Linearisation(NamedTuple):
    """The residual and the Jacobian of a Discretization at U, in block form.

    Attributes
    ----------
    R : ndarray, shape (n,), or None
        Residual (None when the caller asked for the Jacobian alone).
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
            # conditions coupling both ends: SuperLU, imported here (a banded solve needs no scipy.sparse)
            import scipy.sparse as sparse
            from scipy.sparse.linalg import splu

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


def _stage_coefficients(disc: "Discretization") -> dict:
    """What :func:`_stage_blocks` reads of the mesh and the tableau, once per Discretization (in
    ``disc.lu_structures``): the coefficients h A_j+1,l (m, K-1, K) as the products need them, and
    the index arrays of the identity entries."""
    c = disc.lu_structures.get("stage_coefficients")
    if c is None:
        N, K = disc.n_states, disc.tableau.stages
        coef = disc.h[:, None, None] * disc.tableau.A[1:][None, :, :]              # (m, K-1, K)
        stage = np.arange(1, K)
        j = np.arange(K - 1)[:, None]
        c = {"stage": stage, "abs": np.abs(coef), "minus": -coef[:, :, None, :, None],
             "own": coef[:, np.arange(K - 1), stage][:, :, None], "start": coef[:, :, 0][:, :, None],
             "diagonal": (j, np.arange(N)[None, :], j + 1)}
        disc.lu_structures["stage_coefficients"] = c
    return c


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
    c = _stage_coefficients(disc)
    Js = J * (scale[None, :, None] / scale[:, None, None])
    JT = np.ascontiguousarray(Js[:, :, disc.interval_points].transpose(2, 0, 3, 1))   # (m, N, K, N): [i, a, l, b]
    absJ = np.abs(JT).sum(axis=3)                                             # (m, N, K)
    diag = np.diagonal(JT, axis1=1, axis2=3)                                  # (m, K, N): Js_aa(l)
    own = c["own"] * diag[:, c["stage"], :]                                   # (m, K-1, N): h A_j+1,j+1 Js_aa
    start = c["start"] * diag[:, :1, :]                                       # h A_j+1,0 Js_aa(0)
    rows = np.einsum("mjl,mal->mja", c["abs"], absJ)
    rows += np.abs(1.0 - own) - np.abs(own) + np.abs(1.0 + start) - np.abs(start)
    rows = np.where(rows > 0, rows, 1.0)
    inv_rows = 1.0 / rows                                                     # (m, K-1, N)
    factor = c["minus"] * inv_rows[:, :, :, None, None]                       # (m, K-1, N, K, 1)
    B = None
    if out is None:
        B = np.empty((m, K - 1, N, K, N))
        out = ((slice(0, m), B),)
    j, a, plus = c["diagonal"]
    for intervals, view in out:
        np.multiply(factor[intervals], JT[intervals, None], out=view)
        # the identity entries, +1 at stage j + 1 and -1 at stage 0 of row (j, a): distinct
        # entries, so one indexed update each for all rows
        view[:, j, a, plus, a] += inv_rows[intervals]
        view[:, j, a, 0, a] -= inv_rows[intervals]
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
        N, K = disc.n_states, disc.tableau.stages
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
        if key in disc.lu_structures:
            return disc.lu_structures[key]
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
        disc.lu_structures[key] = structure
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
        if key in disc.lu_structures:
            return disc.lu_structures[key]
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
        disc.lu_structures[key] = structure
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
