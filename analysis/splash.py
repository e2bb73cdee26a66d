"""The splash zone of a riser in waves: how much of each collocation point's stretch of riser is wet.

A riser that pierces the sea surface is wet below the instantaneous surface
y = h_w + eta(x, z, t) and dry above it, and that level moves along the riser with
the wave.  The collocation equations carry a distributed load into the states
through the Lobatto IIIA quadrature of every mesh interval (II.112 integrated over
an interval: w(s_i+1) - w(s_i) = h sum_k b_k w_s(s_i + c_k h)), so a load that
jumps at a level inside an interval would be integrated with an error of the
order of the jump times the interval, and the jump would pass the points one by
one in time (a load discontinuous in t).  Here each collocation point stands for
its *cell*: the stretch of riser its quadrature weight covers (the weights of
the composite Lobatto rule laid end to end along each segment: a mesh node's
cell takes b_K h_{i-1} below it and b_1 h_i above it; every node lies inside its
own cell).  The load at a point is its wet load times the **wet fraction**
chi in [0, 1] of its cell: the cell's elevation is interpolated linearly from the
point to its neighbours (:func:`wet_fraction`), and chi is the share of that
piecewise-linear stretch at or below the instantaneous surface over the point.
The quadrature then integrates the load up to the surface wherever it is, with
an error of the load's change across one cell, and the load varies
continuously in time as the surface moves through a cell.

:func:`splash_mesh` adds mesh nodes where the static riser is within the waves'
reach of the mean level, so that the cells there are short
(:data:`SPLASH_INTERVALS` across the band).  Units SI.
"""
from __future__ import annotations

import dataclasses

import numpy as np

#: Mesh intervals across the splash band 2 x half-width (:func:`splash_mesh`): the cut cell's load is
#: read at its point, an error of the load's change over one cell (4 points per interval at order 6,
#: so a cell is ~1/64 of the band: k eta_max / 50 of the load for a crest of eta_max).
SPLASH_INTERVALS = 16
#: The band's half-width in multiples of the highest crest: the riser's own heave and the stretch
#: move it relative to the mean level, a quarter more covers that for the scenes here.
SPLASH_REACH = 1.25


@dataclasses.dataclass(frozen=True)
class PointCells:
    """The stretch of riser each collocation point stands for, at P points.

    Attributes
    ----------
    s : ndarray, shape (P,)
        The points (m), as the discretisation orders them (segment joins twice).
    lower, upper : ndarray, shape (P,)
        The ends of each point's cell in s (m); lower <= s <= upper, upper - lower the
        point's quadrature weight.
    below, above : ndarray of int, shape (P,)
        The neighbouring point on the same segment towards smaller / larger s (-1: none;
        then the cell ends at the point on that side).
    """

    s: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    below: np.ndarray
    above: np.ndarray


def point_cells(s: np.ndarray, interval_points: np.ndarray, h: np.ndarray, b: np.ndarray,
                segment_of_point: np.ndarray) -> PointCells:
    """The cells of a collocation discretisation's points (module docstring).

    Parameters
    ----------
    s : ndarray, shape (P,)
        Points (m).
    interval_points : ndarray of int, shape (m, K)
        The point indices of every interval.
    h : ndarray, shape (m,)
        Interval lengths (m).
    b : ndarray, shape (K,)
        The Lobatto weights on [0, 1].
    segment_of_point : ndarray of int, shape (P,)
    """
    s = np.asarray(s, dtype=float)
    weights = np.zeros(s.size)
    np.add.at(weights, interval_points, h[:, None] * b[None, :])
    lower, upper = np.empty_like(s), np.empty_like(s)
    below, above = np.full(s.size, -1), np.full(s.size, -1)
    for k in np.unique(segment_of_point):
        idx = np.flatnonzero(segment_of_point == k)
        ends = s[idx[0]] + np.cumsum(weights[idx])
        upper[idx] = ends
        lower[idx] = ends - weights[idx]
        below[idx[1:]] = idx[:-1]
        above[idx[:-1]] = idx[1:]
    return PointCells(s, lower, upper, below, above)


def _share_below(za: np.ndarray, zb: np.ndarray, level: np.ndarray) -> np.ndarray:
    """Share (P,) of the straight stretch from elevation za to zb at or below ``level`` (all (P,))."""
    lo, hi = np.minimum(za, zb), np.maximum(za, zb)
    span = hi - lo
    flat = span <= 1e-12 * (1.0 + np.abs(lo))
    share = np.clip((level - lo) / np.where(flat, 1.0, span), 0.0, 1.0)
    return np.where(flat, (lo <= level).astype(float), share)


def wet_fraction(cells: PointCells, y: np.ndarray, surface: np.ndarray) -> np.ndarray:
    """chi (P,): the share of every point's cell at or below the instantaneous surface.

    Parameters
    ----------
    cells : PointCells
    y : ndarray, shape (P,)
        The points' elevations (m).
    surface : ndarray, shape (P,)
        The instantaneous surface's elevation h_w + eta over each point (m).

    The cell's elevation is linear from the point to each neighbour (the half-cell towards a
    missing neighbour has zero length).
    """
    y = np.asarray(y, dtype=float)
    s = cells.s
    total = np.zeros_like(y)
    parts = np.zeros_like(y)
    for side, end in ((cells.below, cells.lower), (cells.above, cells.upper)):
        has = side >= 0
        other = np.where(has, side, np.arange(y.size))
        gap = np.where(has, s[other] - s, 1.0)
        y_end = y + (y[other] - y) * np.where(has, (end - s) / gap, 0.0)
        half = np.abs(end - s)
        total += half       # the sum of the halves, so that a wholly wet cell has chi = 1 exactly
        parts += half * _share_below(y, y_end, surface)
    return np.where(total > 0.0, parts / np.where(total > 0.0, total, 1.0), (y <= surface).astype(float))


def splash_mesh(mesh: np.ndarray, y_of_s, level: float, half_width: float) -> np.ndarray:
    """``mesh`` (m + 1,) with nodes every 2 half_width / :data:`SPLASH_INTERVALS` where the static
    elevation y(s) is within ``half_width`` (m) of ``level`` (m); nodes closer than a quarter of that
    spacing to an existing one are left out.  Returns the sorted mesh (m' + 1,)."""
    mesh = np.asarray(mesh, dtype=float)
    if half_width <= 0.0:
        return mesh
    spacing = 2.0 * half_width / SPLASH_INTERVALS
    candidates = np.arange(mesh[0] + spacing, mesh[-1], spacing)
    if candidates.size == 0:
        return mesh
    # a node within one spacing (in elevation) of the band: the band's ends get full intervals too
    inside = np.abs(np.asarray(y_of_s(candidates), dtype=float) - level) <= half_width + spacing
    return insert_nodes(mesh, candidates[inside], spacing)


def insert_nodes(mesh: np.ndarray, candidates: np.ndarray, spacing: float) -> np.ndarray:
    """``mesh`` (m + 1,) with the ``candidates`` (n,) added, but for those closer than a quarter of
    ``spacing`` (m) to an existing node (no sliver intervals); sorted, shape (m' + 1,)."""
    mesh, candidates = np.asarray(mesh, dtype=float), np.asarray(candidates, dtype=float)
    if candidates.size == 0:
        return mesh
    nearest = np.min(np.abs(candidates[:, None] - mesh[None, :]), axis=1)
    return np.sort(np.concatenate([mesh, candidates[nearest > 0.25 * spacing]]))


def highest_crest(amplitude: np.ndarray) -> float:
    """The crest (m) the splash band is sized for, from the components' amplitudes a_i (N,):
    min(sum a_i, H_s) with H_s = 4 sqrt(sum a_i^2 / 2) -- a regular wave's a, and for an irregular
    sea H_s, above the most probable largest crest of a thousand linear waves (sqrt(2 m0 ln 1000)
    = 0.93 H_s), where the sum of all the amplitudes would be far too wide."""
    a = np.abs(np.asarray(amplitude, dtype=float))
    return float(min(a.sum(), 4.0 * np.sqrt(0.5 * np.sum(a * a))))
