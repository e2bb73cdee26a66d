"""Stage 6 of :mod:`solvers.collocation`: error estimates of a collocation solution.

Input: a :class:`~.discretisation.Discretization` and its solution U (n,).
Output: :func:`interval_errors` -- the scaled local error of every interval
(m,) (the refinement indicator) and the local errors (N, m) in state units;
:func:`global_error` -- the global error (N, P) at the collocation points that
they cause, propagated through the linearised collocation equations (one solve
with Newton's factorisation); :func:`kink_locations` -- where f(s, u(s)) has a
kink inside given intervals, (I,) -> (I,), for the graded refinement of
stage 7.  The Discretization's methods of the same names call these.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .linalg import factorize
from .parameters import ParamOverrides, concatenate_params, segment_values

if TYPE_CHECKING:
    from .discretisation import Discretization

#: Samples of f(s, u(s)) across an interval of low observed order (KINK_ORDER_GAP in
#: :mod:`.driver`), and zoom levels, to locate its kink (:func:`kink_locations`): its
#: place is known to h (2 / KINK_SAMPLES)^KINK_ZOOMS = h / 1024 after two zooms of 64
#: samples.
KINK_SAMPLES, KINK_ZOOMS = 64, 2
#: A kink is taken as found when the largest second difference of f along the
#: interval exceeds the smaller of those three samples away by this factor: a jump of f' between
#: samples delta apart gives ~ delta [f'], smooth parts ~ delta^2 f'' (a smooth
#: but fast-varying f, a boundary layer of length lambda, gives a ratio
#: ~ exp(3 delta / lambda), ~ 1.5 at delta = h / 64 ~ 1 m); below it the
#: interval is split uniformly only.
KINK_PEAK_RATIO = 20.0


def interval_errors(disc: "Discretization", U: np.ndarray, param_overrides: ParamOverrides | None = None):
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
    disc : Discretization
    U : ndarray, shape (n,)
    param_overrides : mapping, optional
        See :class:`~.discretisation.Discretization`.

    Returns
    -------
    indicators : ndarray, shape (m,)
        max over states of |le_n| / scale_n (the refinement indicator).
    local : ndarray, shape (N, m)
        The local error estimates le in state units (input of
        :func:`global_error`).
    """
    w = disc.unpack(U)
    tab = disc.tableau
    N, m = disc.n_states, disc.n_intervals
    nq = len(tab.quad_nodes)
    f = disc.rhs_at_points(U, w, param_overrides)
    F = f[:, disc.interval_points]                                         # (N, m, K)
    Y1 = w[:, disc.interval_points[:, 0]]                                  # (N, m)
    uq = Y1[:, :, None] + disc.h[None, :, None] * (F @ tab.quad_primitive.T)   # (N, m, nq)
    gq, Jq = disc.quadrature_rhs_jac(uq.reshape(N, -1), param_overrides)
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
    lhs = (np.eye(N)[None, None] - disc.h[:, None, None, None]
           * tab.quad_eigenvalues[keep][None, :, None, None] * Jbar[:, None, :, :])  # (m, nk, N, N)
    finite = np.all(np.isfinite(lhs), axis=(1, 2, 3)) & np.all(np.isfinite(rt), axis=(1, 2))
    Zt = np.full(rt.shape, np.inf, dtype=complex)
    if finite.any():
        Zt[finite] = np.linalg.solve(lhs[finite], rt[finite][..., None])[..., 0]
    local = (disc.h[None, :] * np.einsum("q,mqn->nm", weight * tab.quad_end_weights[keep], Zt)).real
    scale = disc.state_scale(U)
    indicators = np.max(np.abs(local) / scale[:, None], axis=0)
    indicators = np.where(np.isfinite(indicators), indicators, np.inf)
    return indicators, local


def global_error(disc: "Discretization", U: np.ndarray, local: np.ndarray, factorization=None,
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
    disc : Discretization
    U : ndarray, shape (n,)
    local : ndarray, shape (N, m)
        From :func:`interval_errors`.
    factorization : optional
        The last Newton factorisation (``NewtonOutcome.factorization``); a new
        one is made when None.

    Returns
    -------
    ndarray, shape (N, P)
        Estimated error of the states at the points (state units).
    """
    N, K = disc.n_states, disc.tableau.stages
    b = np.zeros(disc.n)
    last_stage_rows = (disc.collocation_rows.start
                       + ((np.arange(disc.n_intervals) * (K - 1) + K - 2) * N)[:, None] + np.arange(N))
    b[last_stage_rows.ravel()] = local.T.ravel()
    if not np.all(np.isfinite(b)):
        return np.full((N, disc.n_points), np.inf)
    if factorization is None:
        factorization = factorize(disc, disc.linearisation(U, param_overrides), disc.state_scale(U))
    if factorization.singular is not None:
        return np.full((N, disc.n_points), np.inf)
    return disc.unpack(factorization.solve_unscaled(b))


def kink_locations(disc: "Discretization", U: np.ndarray, intervals: np.ndarray) -> np.ndarray:
    """Where f(s, u(s)) has a kink inside each of the given intervals (nan: none found).

    The collocation polynomial u is smooth on an interval, so a jump of the
    derivative of g(s) = f(s, u(s)) comes from the model (a contact load
    switching on at touchdown).  g is sampled at KINK_SAMPLES + 1 points; a
    kink makes one or two second differences stand out from those three
    samples away (for a smooth g they differ by a factor 1 + O(delta g^(3) /
    g^(2)); the smaller of the two sides is used, since a contact load
    changes g'' across the kink too), and the state where that ratio is
    largest marks the kink between
    two samples; the search zooms into that span KINK_ZOOMS times.  Sources
    q(s) are smooth by assumption and left out.

    Parameters
    ----------
    disc : Discretization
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
    w = disc.unpack(U)
    f = disc.rhs_at_points(U, w)
    # all intervals at once, segment after segment (one rhs call per zoom level)
    intervals_sorted = np.argsort(disc.interval_segment[intervals], kind="stable")
    idx = intervals[intervals_sorted]
    F = f[:, disc.interval_points[idx]]                              # (N, I, K)
    Y1 = w[:, disc.interval_points[idx, 0]]                          # (N, I)
    left, h = disc.interval_left[idx], disc.h[idx]
    seg_of = disc.interval_segment[idx]
    names = disc.param_names
    defaults = dict(getattr(disc.module, "PARAM_DEFAULTS", {}))
    scale = disc.state_scale(U)[:, None, None]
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
        P = disc.tableau.primitive(tau.ravel()).reshape(-1, len(sel), M)              # (K, I', M)
        u = Y1[:, sel, None] + h[sel][None, :, None] * np.einsum("nik,kim->nim", F[:, sel, :], P)
        segs = seg_of[sel]
        parts, sizes = [], []
        for k in np.unique(segs):
            mine = segs == k
            parts.append(segment_values(disc.problem.segments[int(k)], s[mine].ravel(), names, defaults))
            sizes.append(int(mine.sum()) * M)
        params = concatenate_params(parts, sizes, names)
        g = np.asarray(disc.module.rhs(s.ravel(), u.reshape(len(w), -1), params), dtype=float)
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
