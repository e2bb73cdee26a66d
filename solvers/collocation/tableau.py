"""Stage 1 of :mod:`solvers.collocation`: the Lobatto IIIA tableau.

Input: the order 2K - 2 at the mesh points (even, 2..12).  Output: a
:class:`LobattoTableau` -- the Gauss-Lobatto nodes c (K,), the collocation
matrix A (K, K) and weights b (K,), the dense-output coefficients (K, K + 1),
and the (K + 1)-point Gauss rule of the error estimate (stage 6) with the
arrays it needs.  Everything is built numerically from the nodes, by
integrating their Lagrange polynomials exactly.
"""
from __future__ import annotations

import dataclasses
import functools

import numpy as np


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
