"""Stage 7 of :mod:`solvers.collocation`: meshes and their adaptation.

A mesh is handled per segment: one increasing array of m_k + 1 points per
segment, a join being the last point of one and the first of the next
(:func:`split_mesh`, :func:`join_meshes`, :func:`uniform_mesh`,
:func:`split_uniformly`; :func:`cap_intervals` bounds the intervals' length).
Input of the adaptation (:func:`adapt_mesh`): those meshes, the scaled local
error of every interval (sum m_k,) from stage 6, a threshold and the local
order 2K - 1, optionally the observed orders (sum m_k,) (:func:`observed_orders`)
and located kinks (sum m_k,).  Output: the
new meshes, one array (m_k' + 1,) per segment, and on request the predicted
local error of every old interval (sum m_k,).  Around a located kink graded
points (KINK_GRADING, KINK_LEVELS) resolve it in one cycle.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

#: A refined interval aims at threshold / SAFETY, so that it passes next time.
REFINE_SAFETY = 2.0
#: At most this many pieces per interval and cycle: on an under-resolved mesh the
#: error estimate is unreliable, so refinement is spread over several cycles.
MAX_SPLIT = 8
#: Graded points s* +- h KINK_GRADING^k, k = 1..L (L <= KINK_LEVELS), around a
#: located kink s*: the kink then lies in an interval of width 2 h / 8^L, with its
#: error e (2 / 8^L)^p, for about 2 L extra points instead of a uniform split into
#: 8^L; KINK_LEVELS = 3 (h / 512) stays above the location accuracy h / 1024.
KINK_GRADING, KINK_LEVELS = 0.125, 3
#: A graded point closer than this fraction of its old interval to another point is dropped: the
#: kinks are located to h / 1024, so a located kink that close to a mesh point is at that point
#: (kept as a sliver interval it only made the mesh ill-conditioned; one of 6e-14 m was seen).
SLIVER_FRACTION = 1.0 / 1024.0
#: Two neighbours are merged when their predicted merged local error is below
#: this fraction of the threshold (the merged interval then needs no refinement).
COARSEN_FRACTION = 0.1


def split_mesh(mesh: np.ndarray, segments) -> list[np.ndarray]:
    """The mesh (m + 1,) cut at the segment joins: one increasing array (m_k + 1,) per segment.

    Points closer than 1e-12 * length to a join are replaced by the join, so that
    a join is always a mesh point and never has a sliver interval next to it; so is a
    point whose interval to the join would be below SLIVER_FRACTION of the interval
    beyond it (a join that moved to follow the solution, the sea-surface crossing,
    leaves the old join's point beside it: measured 6e-5 m from it, beside 4.99 m
    intervals, on a 100 m rod piercing the surface).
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
        points = np.concatenate(([s0], mesh[(mesh > s0 + tiny) & (mesh < s1 - tiny)], [s1]))
        if points.size > 2 and points[1] - points[0] < SLIVER_FRACTION * (points[2] - points[1]):
            points = np.delete(points, 1)
        if points.size > 2 and points[-1] - points[-2] < SLIVER_FRACTION * (points[-2] - points[-3]):
            points = np.delete(points, -2)
        out.append(points)
    return out


def join_meshes(meshes: Sequence[np.ndarray]) -> np.ndarray:
    """One global mesh (joins once) from per-segment meshes, shape (sum m_k + 1,)."""
    return np.concatenate([meshes[0]] + [m[1:] for m in meshes[1:]])


def uniform_mesh(segments, n_intervals: int) -> np.ndarray:
    """About ``n_intervals`` equal intervals, at least two per segment, joins kept: shape (m + 1,)."""
    length = segments[-1].s1 - segments[0].s0
    parts = [np.linspace(seg.s0, seg.s1, max(2, int(round(n_intervals * (seg.s1 - seg.s0) / length))) + 1)
             for seg in segments]
    return join_meshes(parts)


def split_uniformly(meshes: Sequence[np.ndarray], pieces: int = 2) -> list[np.ndarray]:
    """Every interval cut into ``pieces`` equal ones: (m_k + 1,) -> (pieces m_k + 1,) per segment."""
    out = []
    for x in meshes:
        t = np.arange(pieces) / pieces
        fine = (x[:-1, None] + np.diff(x)[:, None] * t).ravel()
        out.append(np.append(fine, x[-1]))
    return out


def cap_intervals(mesh: np.ndarray, max_interval) -> np.ndarray:
    """The mesh (m + 1,) with every interval longer than ``max_interval`` cut into equal ones: (m' + 1,).

    ``max_interval`` is one length for every interval or one per interval, shape (m,) (inf: that
    interval is not cut).  Every point of ``mesh`` is kept (segment joins, the surface crossing),
    an interval of length h becomes ceil(h / max_interval) intervals; shorter ones are left as
    they are.
    """
    mesh = np.asarray(mesh, dtype=float)
    if mesh.ndim != 1 or mesh.size < 2 or np.any(np.diff(mesh) <= 0):
        raise ValueError(f"mesh: expected a strictly increasing 1-D array of >= 2 points, got {mesh!r}")
    longest = np.asarray(max_interval, dtype=float)
    if longest.ndim not in (0, 1) or (longest.ndim == 1 and longest.shape != (mesh.size - 1,)) \
            or not np.all(longest > 0.0):
        raise ValueError(f"max_interval: expected a positive length, or one per interval, got {max_interval!r}")
    h = np.diff(mesh)
    pieces = np.maximum(1, np.ceil(h / longest * (1.0 - 1e-12)).astype(int))
    parts = [a + (b - a) * np.arange(k) / k for a, b, k in zip(mesh[:-1], mesh[1:], pieces)]
    return np.append(np.concatenate(parts), mesh[-1])


def observed_orders(old_meshes: Sequence[np.ndarray], old_indicators: np.ndarray,
                    meshes: Sequence[np.ndarray], indicators: np.ndarray, local_order: int) -> np.ndarray:
    """The exponent p of h in the local error of every interval, as observed after a split.

    Where the solution is smooth the local error of a Lobatto IIIA interval is
    C h^(2K-1); where it is not (the kink of a contact load at touchdown, a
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
        :func:`.estimates.kink_locations`).  A refined interval with a kink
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
            # a located kink at a mesh point (to its accuracy) adds no sliver interval
            inserted = np.concatenate([inserted, _away_from(graded, np.union1d(x[keep], inserted), x)])
            pred[graded_at] = e[graded_at] * (2.0 * KINK_GRADING ** levels) ** p[graded_at]
        out.append(np.union1d(x[keep], inserted))
        predicted.append(pred)
    if return_prediction:
        return out, (np.concatenate(predicted) if predicted else np.empty(0))
    return out


def _away_from(new: np.ndarray, points: np.ndarray, old: np.ndarray) -> np.ndarray:
    """The ``new`` points (g,) that lie at least SLIVER_FRACTION x their old interval (of ``old`` (m + 1,))
    from every one of ``points`` (q,, sorted)."""
    if not new.size:
        return new
    h_old = np.diff(old)[np.clip(np.searchsorted(old, new, side="right") - 1, 0, old.size - 2)]
    at = np.clip(np.searchsorted(points, new), 1, points.size - 1)
    nearest = np.minimum(np.abs(new - points[at - 1]), np.abs(points[at] - new))
    return new[nearest >= SLIVER_FRACTION * h_old]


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
