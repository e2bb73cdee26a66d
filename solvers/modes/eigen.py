"""Eigen-solution and stability of :mod:`solvers.modes`.

Input: a :class:`~.discretisation.LinearProblem` (discretised at degree n) or
a :class:`~.discretisation.Discretization`, the number k of eigenvalues and the
shift σ.  Output: a :class:`ModesResult` -- the k eigenvalues (k,) nearest σ
(ARPACK shift-invert, or dense QZ), the modes (size, k), and each mode as a
callable s (M,) -> (N, M) and as displacements (dim, M); :func:`classify`: the
:class:`Stability` verdict on a set of eigenvalues (k,).
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np
import scipy.linalg as la
from scipy.sparse.linalg import LinearOperator, eigs, splu

from .chebyshev import barycentric_weights, chebyshev_lobatto, interpolation_matrix
from .conditions import KINEMATIC_NAMES, variant_dimension
from .discretisation import Discretization, LinearProblem, discretize

#: Finite eigenvalues of the dense QZ solver are those with |β| > this·|α|
#: (λ = α/β): the infinite eigenvalues of the singular M come back with β = 0 (or
#: at round-off); the largest finite ones are the axial modes, e.g. |λ| ≈ 6e8
#: (|β|/|α| ≈ 1.6e-9) for the unit pipe with EA = 1e12.  1e-12 lies between with
#: three orders of magnitude to spare on the finite side.
FINITE_BETA_RTOL = 1e-12

#: An eigenvalue is unstable when Re λ > GROWTH_RTOL·max(|λ|, SCALE_FLOOR·max|λ_j|)
#: + growth_atol.  The collocation eigenvalues of a conservative problem (a string, a
#: beam, a gyroscopic pipe below divergence, Beck's column below flutter) leave the
#: imaginary axis by rounding only: measured ≤ 2e-11 |λ| for n = 12..32 (worst: the
#: clamped–clamped pipe at u = 6, just below divergence); 1e-8 keeps a margin of 500
#: and is far below the growth rates that matter.
GROWTH_RTOL = 1e-8

#: Near λ = 0 (at a divergence) an eigenvalue's rounding is set by the spectrum it is
#: computed with, not by its own small size: the tolerance of each λ is measured on at
#: least 1e-3 of the largest |λ| of the set.  A real divergence growth α ~ √(p − p_c)
#: passes that tolerance within ~1e-18 of p_c.
SCALE_FLOOR = 1e-3

#: |Im λ| <= REAL_RTOL·|λ| counts as a real eigenvalue (divergence rather than
#: flutter).  Real eigenvalues of the real pencil come back with Im λ at round-off
#: (1e-14 |λ|) from either solver; 1e-8 leaves a wide margin and is far below any
#: physical frequency ratio.
REAL_RTOL = 1e-8


@dataclasses.dataclass(frozen=True)
class Stability:
    """The verdict on a set of eigenvalues.

    Attributes
    ----------
    verdict : {"stable", "divergence", "flutter"}
        "divergence": the most unstable eigenvalue is real (through λ = 0);
        "flutter": it is one of a complex pair with Re λ > 0.
    critical : complex
        The eigenvalue of largest Re λ [1/s].
    growth : float
        Its real part [1/s].
    """

    verdict: str
    critical: complex
    growth: float

    @property
    def stable(self) -> bool:
        return self.verdict == "stable"


def classify(eigenvalues: np.ndarray, growth_atol: float = 0.0, growth_rtol: float = GROWTH_RTOL) -> Stability:
    """Stability of the computed eigenvalues (:data:`GROWTH_RTOL`, :data:`SCALE_FLOOR`, :data:`REAL_RTOL`).

    Parameters
    ----------
    eigenvalues : ndarray, shape (k,) complex
    growth_atol : float
        Absolute growth [1/s] below which Re λ counts as zero (default 0).
    growth_rtol : float
        Re λ up to this fraction of |λ| counts as zero (default :data:`GROWTH_RTOL`, the rounding of
        the eigen-solution; a caller whose model is known to less may give its accuracy).
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    i = int(np.argmax(lam.real))
    crit = lam[i]
    scale = np.maximum(np.abs(lam), SCALE_FLOOR * np.abs(lam).max())
    unstable = lam.real > max(growth_rtol, GROWTH_RTOL) * scale + growth_atol
    if not unstable.any():
        return Stability("stable", complex(crit), float(crit.real))
    j = int(np.argmax(np.where(unstable, lam.real, -np.inf)))
    crit = lam[j]
    kind = "divergence" if abs(crit.imag) <= REAL_RTOL * abs(crit) else "flutter"
    return Stability(kind, complex(crit), float(crit.real))


def nodal_function(disc: Discretization, per_seg: list) -> Callable[[np.ndarray], np.ndarray]:
    """The piecewise polynomial through nodal values: s (M,) [m] -> w (N, M) complex.

    ``per_seg``: per segment the (N, n + 1) values at its Lobatto nodes
    (:meth:`Discretization.states_at_nodes`); a point on a join takes the right segment's
    value, a point outside [s0, s1] the nearest end segment's extrapolation.
    """
    mod = disc.problem.module
    xn = chebyshev_lobatto(disc.n)
    bw = barycentric_weights(disc.n)
    bounds = [(seg.s0, seg.s1) for seg in disc.problem.segments]

    def w1(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.zeros((len(mod.STATES), s.size), dtype=complex)
        for k, (a, b) in enumerate(bounds):
            sel = (s >= a) & (s <= b) if k == len(bounds) - 1 else (s >= a) & (s < b)
            if k == 0:
                sel |= s < a
            if k == len(bounds) - 1:
                sel |= s > b
            if sel.any():
                xi = 2.0 * (s[sel] - a) / (b - a) - 1.0
                out[:, sel] = per_seg[k] @ interpolation_matrix(xn, bw, xi).T
        return out

    return w1


@dataclasses.dataclass(frozen=True)
class ModesResult:
    """Eigenvalues and modes of a linear problem nearest a shift.

    Attributes
    ----------
    eigenvalues : ndarray, shape (k,) complex
        λ [1/s], sorted by |λ − σ| (then by −Im λ, so that of a conjugate pair the
        upper one comes first).
    vectors : ndarray, shape (size, k) complex
        Unscaled nodal values (see :meth:`Discretization.states_at_nodes`).
    discretization : Discretization
    sigma : complex
    method : str
        "shift-invert" or "dense".
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    discretization: Discretization
    sigma: complex
    method: str

    @property
    def frequencies(self) -> np.ndarray:
        """ω = Im λ [rad/s], shape (k,)."""
        return self.eigenvalues.imag

    @property
    def periods(self) -> np.ndarray:
        """2π/|Im λ| [s], shape (k,) (inf for a real λ)."""
        w = np.abs(self.eigenvalues.imag)
        with np.errstate(divide="ignore"):
            return np.where(w > REAL_RTOL * np.abs(self.eigenvalues), 2 * np.pi / w, np.inf)

    def natural_frequencies(self) -> np.ndarray:
        """The distinct frequencies ω > 0 (one of each conjugate pair), increasing [rad/s]."""
        lam = self.eigenvalues
        upper = lam[lam.imag > REAL_RTOL * np.abs(lam)]
        return np.sort(upper.imag)

    @property
    def stability(self) -> Stability:
        return classify(self.eigenvalues)

    def mode(self, j: int) -> Callable[[np.ndarray], np.ndarray]:
        """Mode j as a callable s (M,) [m] -> w1 (N, M) complex, in the seed's states.

        Normalised so that the largest displacement |δr| over the nodes is 1 and is
        real positive there (if the mode has no displacement, e.g. a torsional one,
        the largest Euler-angle perturbation instead).
        """
        disc = self.discretization
        mod = disc.problem.module
        x = self.vectors[:, int(j)]
        per_seg = disc.states_at_nodes(x)
        names = KINEMATIC_NAMES[variant_dimension(mod)]
        pos = [mod.STATE_INDEX[s] for s in names["positions"]]
        ang = [mod.STATE_INDEX[s] for s in names["angles"] if s in mod.STATE_INDEX]   # a cable has no psi
        disp = np.concatenate([np.sqrt((np.abs(w[pos]) ** 2).sum(axis=0)) for w in per_seg])
        use = pos if disp.max() > 1e-12 * max(np.abs(x).max(), 1e-300) else ang
        flat = np.concatenate([w[use] for w in per_seg], axis=1)
        mag = np.sqrt((np.abs(flat) ** 2).sum(axis=0))
        kmax = int(np.argmax(mag))
        comp = flat[:, kmax]
        ref = comp[int(np.argmax(np.abs(comp)))]
        scale = mag[kmax] * ref / abs(ref)
        per_seg = [w / scale for w in per_seg]
        return nodal_function(disc, per_seg)

    def displacement(self, j: int, s: np.ndarray) -> np.ndarray:
        """(δx, δy) or (δx, δy, δz) of mode j at s [m], shape (dim, M) complex (linearised positions)."""
        mod = self.discretization.problem.module
        names = KINEMATIC_NAMES[variant_dimension(mod)]
        w1 = self.mode(j)(s)
        return w1[[mod.STATE_INDEX[q] for q in names["positions"]]]


def _sort(lam: np.ndarray, sigma: complex) -> np.ndarray:
    """Order by |λ − σ| (ties, e.g. a conjugate pair about a real σ, to 1e-11 relative), then by −Im λ."""
    d = np.abs(lam - sigma)
    return np.lexsort((-lam.imag, np.round(d / max(d.max(), 1e-300), 11)))


def _arpack(disc: Discretization, k: int, sigma: complex, ncv: int | None) -> tuple[np.ndarray, np.ndarray]:
    cplx = np.iscomplexobj(sigma) and complex(sigma).imag != 0.0
    dtype = complex if cplx else float
    shifted = (disc.K - (sigma if cplx else float(np.real(sigma))) * disc.M).astype(dtype).tocsc()
    try:
        lu = splu(shifted)
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
        raise ValueError(f"K - sigma M is singular at sigma = {sigma}: sigma is an eigenvalue (a motion the end "
                         f"conditions leave free, or a static state at a stability threshold); shift it ({exc})"
                         ) from None
    M = disc.M.astype(dtype)

    def apply(v):
        # (K - sigma M)^-1 M v with one step of iterative refinement: at high degree (n ~ 100,
        # a steel catenary riser) the bare LU solve loses ~4e-7 of the eigenvalues' accuracy
        # (measured against n = 56 and a dense QZ); one correction restores ~1e-10.
        b = np.asarray(M @ v, dtype=np.result_type(dtype, v.dtype))
        x = lu.solve(b)
        return x + lu.solve(b - shifted @ x)

    op = LinearOperator(shifted.shape, matvec=apply, dtype=dtype)
    # A fixed, seeded start vector: ARPACK's default is random and unseeded.
    v0 = np.random.default_rng(20240611).standard_normal(disc.size).astype(dtype)
    ncv = ncv or min(disc.size - 1, max(2 * k + 1, 20))
    theta, vecs = eigs(op, k=k, which="LM", v0=v0, ncv=ncv, tol=0.0)
    lam = sigma + 1.0 / theta
    return lam, vecs


def _dense(disc: Discretization) -> tuple[np.ndarray, np.ndarray]:
    w, vr = la.eig(disc.K.toarray(), disc.M.toarray(), homogeneous_eigvals=True)
    alpha, beta = w
    finite = np.abs(beta) > FINITE_BETA_RTOL * np.abs(alpha)
    return alpha[finite] / beta[finite], vr[:, finite]


def solve_modes(problem: LinearProblem | Discretization, n: int = 32, k: int = 10, sigma: complex = 0.0,
                method: str = "shift-invert", ncv: int | None = None) -> ModesResult:
    """The k eigenvalues of the linear problem nearest σ, with their modes.

    Parameters
    ----------
    problem : LinearProblem or Discretization
        A Discretization is used as is (n is then ignored).
    n : int
        Polynomial degree per segment.
    k : int
        Number of eigenvalues.
    sigma : complex
        Shift [1/s].  Must not be an eigenvalue (K − σM singular).
    method : {"shift-invert", "dense"}
        ARPACK on (K − σM)⁻¹M (sparse LU), or every finite eigenvalue of the dense
        pencil by QZ (``scipy.linalg.eig``), of which the k nearest σ are kept.
    ncv : int, optional
        Arnoldi basis size (default max(2k + 1, 20)).

    Returns
    -------
    ModesResult

    Raises
    ------
    ValueError
        With "shift-invert", when K - sigma M is singular (sigma is an eigenvalue).
    """
    disc = problem if isinstance(problem, Discretization) else discretize(problem, n)
    if method == "shift-invert":
        lam, vecs = _arpack(disc, k, sigma, ncv)
    elif method == "dense":
        lam, vecs = _dense(disc)
    else:
        raise ValueError(f"method {method!r}: expected 'shift-invert' or 'dense'")
    order = _sort(lam, sigma)[:k]
    vecs = vecs[:, order] * disc.col_scale[:, None]
    return ModesResult(eigenvalues=lam[order], vectors=vecs, discretization=disc, sigma=sigma, method=method)
