"""Sparse LU tools of :mod:`solvers.continuation`: determinants, bordered matrices, null vectors.

Input: sparse matrices, J (n, n) or the bordered [[J, F_lam], [c^T]]
(n + 1, n + 1).  Output: SuperLU factorisations (:func:`sparse_lu`, with a
tiny shift where the matrix is exactly singular), the sign and log-modulus of
a determinant from them (:func:`lu_det_sign`), the bordered matrix itself
(:func:`bordered_matrix`), an approximate null vector (n,) by inverse
iteration (:func:`null_vector`), and the eigenvalue of J nearest 0
(:func:`nearest_eigenvalue`).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla


def permutation_parity(perm: np.ndarray) -> int:
    """+1 for an even permutation, -1 for an odd one.

    Parameters
    ----------
    perm : int array, shape (n,)
        A permutation of 0..n-1 (either direction: a permutation and its inverse
        have the same parity).
    """
    perm = np.asarray(perm)
    n = perm.size
    seen = np.zeros(n, dtype=bool)
    transpositions = 0
    for i in range(n):
        if seen[i]:
            continue
        j, length = i, 0
        while not seen[j]:
            seen[j] = True
            j = perm[j]
            length += 1
        transpositions += length - 1
    return -1 if transpositions % 2 else 1


def lu_det_sign(lu) -> tuple[int, float]:
    """(sign, log|det|) of the matrix factorised by ``scipy.sparse.linalg.splu``.

    SuperLU gives Pr A Pc = L U with L unit lower triangular, so
    det A = sign(Pr) sign(Pc) prod(U_ii).
    """
    d = lu.U.diagonal()
    if np.any(d == 0):
        return 0, -math.inf
    sign = permutation_parity(lu.perm_r) * permutation_parity(lu.perm_c) * int(np.prod(np.sign(d)))
    return sign, float(np.sum(np.log(np.abs(d))))


def sparse_lu(A):
    """splu of A (n, n) as csc; an exactly singular factor is retried with a tiny shift
    (1e-14 of the largest entry) so that inverse iteration on it still works."""
    A = sps.csc_matrix(A)
    try:
        return spla.splu(A)
    except RuntimeError:
        shift = 1e-14 * max(abs(A).max(), 1.0)
        return spla.splu((A + shift * sps.identity(A.shape[0], format="csc")).tocsc())


def bordered_matrix(J, b: np.ndarray, c: np.ndarray) -> sps.csc_matrix:
    """[[J, b], [c[:n]^T, c[n]]], shape (n + 1, n + 1), csc.

    Parameters
    ----------
    J : sparse (n, n)
    b : (n,)
        The last column (F_lam).
    c : (n + 1,)
        The last row (a weighted tangent).
    """
    c = np.asarray(c, dtype=float)
    return sps.bmat([[sps.csc_matrix(J), sps.csc_matrix(np.asarray(b, dtype=float).reshape(-1, 1))],
                     [sps.csc_matrix(c[:-1].reshape(1, -1)), sps.csc_matrix([[c[-1]]])]], format="csc")


def null_vector(lu, n: int, iterations: int = 8, seed: int = 0) -> np.ndarray:
    """Unit (2-norm) approximate null vector of the matrix factorised in ``lu`` by
    inverse iteration, shape (n,).  Near a simple zero eigenvalue each iteration
    multiplies the unwanted components by |mu_0 / mu_1|."""
    v = np.random.default_rng(seed).standard_normal(n)
    v /= np.linalg.norm(v)
    for _ in range(iterations):
        v = lu.solve(v)
        if not np.all(np.isfinite(v)):
            raise FloatingPointError("inverse iteration overflowed")
        v /= np.linalg.norm(v)
    return v


def nearest_eigenvalue(J, k: int = 4, seed: int = 0) -> complex:
    """The eigenvalue of J nearest 0 (of a conjugate pair, the one with Im >= 0).

    Dense ``numpy.linalg.eigvals`` for n <= 60, else ARPACK in shift-invert mode
    (``scipy.sparse.linalg.eigs``, sigma = 0, the k eigenvalues nearest 0; k = 4 so
    that a complex pair and its neighbours are resolved).
    """
    n = J.shape[0]
    if n <= 60:
        vals = np.linalg.eigvals(J.toarray() if sps.issparse(J) else np.asarray(J))
    else:
        lu = sparse_lu(J)
        op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
        # A fixed, seeded start vector: ARPACK's default start is random with a state kept
        # between calls, so the eigenvalue's last digits would depend on what ran before.
        v0 = np.random.default_rng(seed).standard_normal(n)
        vals = spla.eigs(sps.csc_matrix(J), k=min(k, n - 2), sigma=0.0, OPinv=op, return_eigenvectors=False,
                         tol=1e-12, v0=v0)
    mu = complex(vals[np.argmin(np.abs(vals))])
    return mu if mu.imag >= 0 else mu.conjugate()   # one member of a conjugate pair, consistently
