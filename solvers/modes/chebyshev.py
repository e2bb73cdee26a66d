"""Chebyshev tools of :mod:`solvers.modes`: the nodes and matrices of rectangular collocation.

Input: the degree n (and nodes, weights, points).  Output: the n + 1
Chebyshev-Lobatto nodes and the n Chebyshev-Gauss points on [-1, 1]
(increasing), the barycentric weights (n + 1,) of the nodes, the barycentric
interpolation matrix (len(y), n + 1) from the nodes to points y, and the
differentiation matrix (n + 1, n + 1) on the nodes.
"""
from __future__ import annotations

import numpy as np


def chebyshev_lobatto(n: int) -> np.ndarray:
    """The n + 1 Chebyshev–Lobatto points −cos(jπ/n), j = 0..n, increasing, shape (n+1,)."""
    x = -np.cos(np.pi * np.arange(n + 1) / n)
    x[0], x[-1] = -1.0, 1.0
    if n % 2 == 0:
        x[n // 2] = 0.0
    return x


def chebyshev_gauss(n: int) -> np.ndarray:
    """The n Chebyshev–Gauss points −cos((2j+1)π/(2n)), j = 0..n−1, increasing, shape (n,)."""
    return -np.cos(np.pi * (2 * np.arange(n) + 1) / (2 * n))


def barycentric_weights(n: int) -> np.ndarray:
    """Barycentric weights of the Lobatto points, (−1)^j with the end ones halved, shape (n+1,).

    (Berrut & Trefethen, SIAM Review 46 (2004) 501, eq. (5.4); the sign pattern is
    that of the increasing ordering used here, up to a common factor.)
    """
    w = (-1.0) ** np.arange(n + 1)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def interpolation_matrix(x: np.ndarray, w: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Barycentric interpolation from nodes x (weights w) to points y, shape (len(y), len(x)).

    Rows for a y equal to a node are the unit row of that node.
    """
    y = np.atleast_1d(np.asarray(y, dtype=float))
    diff = y[:, None] - x[None, :]
    exact = diff == 0.0
    diff[exact] = 1.0
    c = w[None, :] / diff
    P = c / c.sum(axis=1, keepdims=True)
    hit = exact.any(axis=1)
    P[hit] = exact[hit].astype(float)
    return P


def differentiation_matrix(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Differentiation matrix on the nodes x with barycentric weights w, shape (n+1, n+1).

    D_ij = (w_j/w_i)/(x_i − x_j) for i ≠ j, D_ii = −Σ_{j≠i} D_ij (the negative-sum
    trick, which makes D exact on constants; Baltensperger & Trummer 2003).
    """
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    D = (w[None, :] / w[:, None]) / diff
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return D
