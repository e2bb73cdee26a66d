"""verification.references.dynamics, each reference reproduced a second, independent way.

Second ways used here (written in this file, sharing no code with the references
or with solvers.modes):

* a Chebyshev collocation of the scalar fourth-order equations (Trefethen,
  *Spectral Methods in MATLAB*, ``cheb``, with boundary rows replacing equations)
  for strings, beams, Euler columns and the pipe conveying fluid;
* shooting with ``solve_ivp`` for the clamped–free beam's characteristic equation;
* a Galerkin discretisation in clamped–free beam modes (Paidoussis's classical
  method) for the cantilever's critical flow velocity, converged in the number
  of modes.

Tolerances: the scalar Chebyshev matrices D⁴ have condition ~n⁸: truncation falls and
rounding grows with n.  Measured against the exact method: at n = 22 the lowest four
eigenvalues at u = 5 are within 2e-10 .. 1.2e-8, the beam's within 3e-12 .. 8e-10; the
crossings at u ≈ 12–15 (4th branch, ω ≈ 35–55, where Re λ changes slowly with u) need
n = 28, which puts them within 1.6e-8 (n = 22: 1e-6).  CHEB_RTOL = 1e-7 keeps a margin of
6 over the worst of these.  The exact-method references themselves are converged to
~1e-12 (secant and Newton to 1e-12/1e-13).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, linalg, optimize

from verification.references import dynamics as R

#: Chebyshev degree of the scalar discretisations (see the module docstring).
N_CHEB = 22
#: ... and for the crossings at large u (see the module docstring).
N_CHEB_HIGH = 28
#: What N_CHEB achieves on the eigenvalues (see the module docstring).
CHEB_RTOL = 1e-7


# --------------------------------------------------------------------------- #
# second way 1: scalar Chebyshev collocation on [0, 1]                          #
# --------------------------------------------------------------------------- #
def cheb01(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points on [0, 1] (ξ_0 = 0 ... ξ_n = 1) and the differentiation matrix."""
    j = np.arange(n + 1)
    x = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    X = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (X + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    return (1.0 - x) / 2.0, -2.0 * D


#: Derivative orders imposed at an end: clamped η = η' = 0, pinned η = η'' = 0, free η'' = η''' = 0.
END_ORDERS = {"clamped": (0, 1), "pinned": (0, 2), "free": (2, 3)}


def scalar_pipe_eigenvalues(u: float, beta: float, ends: tuple[str, str], n: int = N_CHEB,
                            load: float = 0.0, rigidity: float = 1.0, dead_load: bool = False) -> np.ndarray:
    """λ of rigidity·η'''' + (u² + load) η'' + 2√β u λ η' + λ² η = 0 on [0, 1].

    Companion form in (η, λη); the four boundary rows replace equations of the second
    block (at the first and last two nodes).  ``dead_load``: the free end carries
    a dead compressive load, η''' + load η' = 0 instead of η''' = 0.
    """
    _, D = cheb01(n)
    I, Z = np.eye(n + 1), np.zeros((n + 1, n + 1))
    ders = [I, D, D @ D, D @ D @ D]
    D4 = ders[2] @ ders[2]
    K = np.block([[Z, I], [-(rigidity * D4 + (u * u + load) * ders[2]), -2.0 * math.sqrt(beta) * u * D]])
    M = np.eye(2 * (n + 1))
    for end, node, rows in ((ends[0], 0, (n + 1, n + 2)), (ends[1], n, (2 * n, 2 * n + 1))):
        for r, order in zip(rows, END_ORDERS[end]):
            K[r] = 0.0
            K[r, : n + 1] = ders[order][node]
            if end == "free" and order == 3 and dead_load:
                K[r, : n + 1] += load * ders[1][node]
            M[r] = 0.0
    lam = linalg.eigvals(K, M)
    return lam[np.isfinite(lam)]


def max_growth(lam: np.ndarray, rtol: float = 1e-6) -> float:
    """max Re λ over the complex eigenvalues below |λ| < 500 (the resolved part of the spectrum)."""
    keep = (np.abs(lam) < 500.0) & (np.abs(lam.imag) > rtol * np.abs(lam))
    return float(lam.real[keep].max())


def growth_near(lam: np.ndarray, target: complex) -> float:
    """Re λ of the eigenvalue nearest ``target``: the growth of one branch near its crossing.

    (max Re λ would not change sign where a second branch crosses while another one grows.)
    """
    return float(lam[np.argmin(np.abs(lam - target))].real)


def coalescence_discriminant(lam: np.ndarray, target: complex) -> float:
    """(λ_a − λ_b)² of the two eigenvalues nearest ``target`` (upper half-plane), real.

    −(ω_a − ω_b)² while both are imaginary, +(2α)² once they have split into α ± iω:
    smooth through the coalescence, unlike max Re λ ~ √(u − u_cr).
    """
    up = lam[lam.imag > 0]
    a, b = up[np.argsort(np.abs(up - target))[:2]]
    return float(((a - b) ** 2).real)


def lowest_squared(lam: np.ndarray) -> float:
    """λ0² for the eigenvalue nearest 0 (−ω² while imaginary, +α² once real): zero at divergence."""
    l0 = lam[np.argmin(np.abs(lam))]
    return -abs(l0) ** 2 if abs(l0.imag) > abs(l0.real) else abs(l0) ** 2


# --------------------------------------------------------------------------- #
# second way 2: shooting; second way 3: Galerkin in beam modes                  #
# --------------------------------------------------------------------------- #
def shooting_determinant(k: float) -> float:
    """det[η''(1), η'''(1)] of the two solutions of η'''' = k⁴ η with η = η' = 0 at 0."""
    ends = []
    for start in ([0, 0, 1, 0], [0, 0, 0, 1]):
        sol = integrate.solve_ivp(lambda s, y: [y[1], y[2], y[3], k ** 4 * y[0]], (0, 1), start,
                                  method="DOP853", rtol=1e-12, atol=1e-14)
        ends.append(sol.y[2:, -1])
    return float(np.linalg.det(np.array(ends)))


def beam_modes(N: int, x: np.ndarray):
    """Clamped–free beam modes φ_j and φ_j', φ_j'' at x, evaluated without cancellation.

    φ = cosh kx − cos kx − σ (sinh kx − sin kx), σ = (cosh k + cos k)/(sinh k + sin k);
    cosh − σ sinh = ((1 − σ) e^{kx} + (1 + σ) e^{−kx})/2 with (1 − σ) e^{kx} written
    through e^{k(x−1)} (1 − σ ~ e^{−k} is tiny for the higher modes).
    """
    k = R.clamped_free_roots(N)
    phi, d1, d2 = (np.zeros((N, x.size)) for _ in range(3))
    for j, kj in enumerate(k):
        sig = (math.cosh(kj) + math.cos(kj)) / (math.sinh(kj) + math.sin(kj))
        num = -math.exp(-kj) + math.sin(kj) - math.cos(kj)
        den = 1.0 - math.exp(-2 * kj) + 2.0 * math.sin(kj) * math.exp(-kj)
        ep = num * 2.0 * np.exp(kj * (x - 1.0)) / den
        em = (1.0 + sig) * np.exp(-kj * x)
        A, A1 = 0.5 * (ep + em), 0.5 * kj * (ep - em)
        B, B1 = -np.cos(kj * x) + sig * np.sin(kj * x), kj * (np.sin(kj * x) + sig * np.cos(kj * x))
        phi[j], d1[j], d2[j] = A + B, A1 + B1, kj ** 2 * (A - B)
    return k, phi, d1, d2


def galerkin_u_cr(beta: float, N: int, bracket: tuple[float, float]) -> float:
    """u_cr of q̈ + 2√β u B q̇ + (Λ + u² C) q = 0, B_ij = ∫φ_iφ_j', C_ij = ∫φ_iφ_j'' (Gauss–Legendre)."""
    xg, wg = np.polynomial.legendre.leggauss(300)
    x, w = 0.5 * (xg + 1.0), 0.5 * wg
    k, phi, d1, d2 = beam_modes(N, x)
    Mm, Bm, Cm = (phi * w) @ phi.T, (phi * w) @ d1.T, (phi * w) @ d2.T
    Minv = np.linalg.inv(Mm)

    def growth(u):
        K = np.diag(k ** 4) + u * u * Cm
        A = np.block([[np.zeros((N, N)), np.eye(N)], [-Minv @ K, -2 * math.sqrt(beta) * u * Minv @ Bm]])
        return np.linalg.eigvals(A).real.max()

    return optimize.brentq(growth, *bracket, xtol=1e-13)


# --------------------------------------------------------------------------- #
# vibrations                                                                  #
# --------------------------------------------------------------------------- #
def test_string_frequencies_by_chebyshev():
    # -T η'' = m ω² η, η(0) = η(1) = 0, T = 4, m = 2: generalized eigenproblem, Dirichlet rows
    _, D = cheb01(N_CHEB)
    A = -4.0 * D @ D
    B = 2.0 * np.eye(N_CHEB + 1)
    for r in (0, N_CHEB):
        A[r] = 0.0
        A[r, r] = 1.0
        B[r] = 0.0
    ev = linalg.eigvals(A, B)
    w2 = np.sort(ev.real[np.isfinite(ev)])
    w2 = w2[w2 > 0]
    # second order only (D^2, condition ~n^4): the sines are resolved to round-off, ~1e-13
    np.testing.assert_allclose(np.sqrt(w2[:5]), R.string_frequencies(5, 1.0, 4.0, 2.0), rtol=1e-10)


def test_tensioned_beam_frequencies_by_chebyshev():
    # the beam is the pipe with u = 0 (β irrelevant) under tension T: load = -T
    T = 30.0
    lam = scalar_pipe_eigenvalues(0.0, 0.5, ("pinned", "pinned"), load=-T)
    w = np.sort(lam.imag[(lam.imag > 0) & (np.abs(lam) < 500)])
    np.testing.assert_allclose(w[:5], np.sqrt(R.tensioned_beam_frequencies(5, 1.0, 1.0, T, 1.0)), rtol=CHEB_RTOL)


def test_tensioned_beam_compressed_below_euler_has_negative_square():
    # T = -2 pi^2 < -P_E: omega_1^2 < 0 (divergence), omega_2^2 > 0
    w2 = R.tensioned_beam_frequencies(2, 1.0, 1.0, -2 * math.pi ** 2, 1.0)
    assert w2[0] < 0 < w2[1]


def test_clamped_free_roots_by_shooting():
    roots = R.clamped_free_roots(5)
    for r in roots:
        shot = optimize.brentq(shooting_determinant, r - 0.3, r + 0.3, xtol=1e-13)
        # shooting's integration tolerance rtol 1e-12 gives the root to ~1e-11
        assert shot == pytest.approx(r, rel=1e-10)
    # the dimensional scaling (beta_j L)^2 sqrt(EI/(m L^4)), to round-off
    np.testing.assert_allclose(R.clamped_free_frequencies(3, 2.0, 8.0, 0.5), roots[:3] ** 2 * math.sqrt(8 / (0.5 * 16)),
                               rtol=1e-14)


def test_clamped_free_frequencies_by_chebyshev():
    lam = scalar_pipe_eigenvalues(0.0, 0.5, ("clamped", "free"))
    w = np.sort(lam.imag[(lam.imag > 0) & (np.abs(lam) < 500)])
    np.testing.assert_allclose(w[:4], R.clamped_free_roots(4) ** 2, rtol=CHEB_RTOL)


# --------------------------------------------------------------------------- #
# Euler loads and supported-pipe divergence                                   #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("support,ends,dead", [("pinned-pinned", ("pinned", "pinned"), False),
                                               ("clamped-clamped", ("clamped", "clamped"), False),
                                               ("clamped-free", ("clamped", "free"), True)])
def test_euler_loads_by_chebyshev(support, ends, dead):
    P_ref = R.euler_load(support, 1.0, 1.0)
    P = optimize.brentq(lambda P: lowest_squared(scalar_pipe_eigenvalues(0.0, 0.5, ends, load=P, dead_load=dead)),
                        0.8 * P_ref, 1.2 * P_ref, xtol=1e-12)
    assert P == pytest.approx(P_ref, rel=CHEB_RTOL)
    assert R.euler_load(support, 3.0, 2.0) == pytest.approx(P_ref * 3.0 / 4.0)


@pytest.mark.parametrize("support,ends", [("pinned-pinned", ("pinned", "pinned")),
                                          ("clamped-clamped", ("clamped", "clamped"))])
@pytest.mark.parametrize("beta", [0.1, 0.7])
def test_supported_pipe_divergence_by_chebyshev_for_any_beta(support, ends, beta):
    # with the Coriolis term, the lowest eigenvalue pair reaches 0 at the same u for any beta
    Gamma, Pi = 3.0, 1.0  # tension 3, pressurisation 1: u^2 = P_cr - Pi + Gamma
    u_ref = R.supported_pipe_divergence(support, Gamma=Gamma, Pi=Pi)
    u = optimize.brentq(lambda u: lowest_squared(scalar_pipe_eigenvalues(u, beta, ends, load=Pi - Gamma)),
                        0.9 * u_ref, 1.1 * u_ref, xtol=1e-12)
    assert u == pytest.approx(u_ref, rel=CHEB_RTOL)


def test_supported_pipe_divergence_refuses_cantilever_and_flags_overtension():
    with pytest.raises(ValueError, match="cantilever"):
        R.supported_pipe_divergence("clamped-free")
    assert math.isnan(R.supported_pipe_divergence("pinned-pinned", Gamma=-20.0))


def test_divergence_with_fluid_rotary_inertia_by_chebyshev():
    # (1 - j u^2) eta'''' + u^2 eta'' = 0 at omega = 0 (EI_e = EI - c^2 J_i, II.111)
    j = 0.02
    u = optimize.brentq(lambda u: lowest_squared(scalar_pipe_eigenvalues(u, 0.3, ("pinned", "pinned"),
                                                                         rigidity=1.0 - j * u * u)),
                        2.0, 3.5, xtol=1e-12)
    assert u == pytest.approx(R.pinned_pipe_divergence_with_ji(j), rel=CHEB_RTOL)
    assert R.pinned_pipe_divergence_with_ji(0.0) == pytest.approx(math.pi, rel=1e-15)


def test_pipe_groups():
    g = R.pipe_groups(EI=2.0, L=3.0, M=0.5, m_pipe=1.5, U=4.0, T_wall=1.0, pA=2.0)
    assert g.beta == pytest.approx(0.25)
    assert g.u == pytest.approx(4.0 * 3.0 * math.sqrt(0.25))
    assert (g.Gamma, g.Pi) == (pytest.approx(4.5), pytest.approx(9.0))


# --------------------------------------------------------------------------- #
# the cantilever: exact method                                                #
# --------------------------------------------------------------------------- #
def test_cantilever_function_vanishes_at_beam_frequencies_and_not_between():
    for r in R.clamped_free_roots(4):
        # |F| at a zero is round-off (~1e-13 of |F| nearby, which is O(1)..O(10))
        assert abs(R.cantilever_function(complex(r * r), 0.0, 0.2)) < 1e-10
        assert abs(R.cantilever_function(complex(r * r * 1.05), 0.0, 0.2)) > 1e-3


def test_cantilever_function_is_independent_of_the_order_of_the_roots(monkeypatch):
    omega, u, beta = 14.0 - 0.7j, 5.3, 0.2
    f = R.cantilever_function(omega, u, beta)
    roots = R.cantilever_roots(omega, u, beta)
    for perm in ([1, 0, 2, 3], [3, 2, 1, 0], [2, 0, 3, 1]):
        monkeypatch.setattr(R, "cantilever_roots", lambda *a, p=perm: roots[p])
        # the same numbers in another order: round-off of a 4x4 determinant, ~1e-15
        assert R.cantilever_function(omega, u, beta) == pytest.approx(f, rel=1e-12)


def test_cantilever_frequencies_by_chebyshev():
    u, beta = 5.0, 0.2
    lam = scalar_pipe_eigenvalues(u, beta, ("clamped", "free"))
    for r in R.clamped_free_roots(4):
        w = R.cantilever_frequency(u, beta, complex(r * r))
        assert np.min(np.abs(lam - 1j * w)) < CHEB_RTOL * abs(w)


def test_book_value_at_beta_0_2():
    # Paidoussis (1998) quotes u_cr ~ 5.6 at beta = 0.2: two significant figures, so +-0.05
    c = R.cantilever_critical_velocity(0.2, u_max=7.0, n_modes=3, du=0.05)
    assert c.destabilising and c.mode == 2
    assert abs(c.u - 5.6) < 0.05


def test_u_cr_by_galerkin_in_beam_modes_converges_to_the_exact_method():
    exact = R.cantilever_critical_velocity(0.2, u_max=7.0, n_modes=3, du=0.05).u
    errs = {N: abs(galerkin_u_cr(0.2, N, (5.0, 6.5)) / exact - 1) for N in (6, 10, 20)}
    # Galerkin in beam modes converges like N^-4 (measured 4.3e-4, 6.0e-5, 3.9e-6): each
    # doubling of N must gain at least a factor 10 and N = 20 be within 1e-5
    assert errs[10] < errs[6] / 5 and errs[20] < errs[10] / 10
    assert errs[20] < 1e-5
    # Richardson with p = 4 on N = 10, 20 removes the leading term: 9e-8 measured
    u10, u20 = (galerkin_u_cr(0.2, N, (5.0, 6.5)) for N in (10, 20))
    assert abs((u20 + (u20 - u10) / 15.0) / exact - 1) < 1e-6


@pytest.mark.parametrize("beta,u_max", [(0.2, 16.0), (0.295, 9.0), (0.65, 13.0)])
def test_all_crossings_by_chebyshev(beta, u_max):
    # beta = 0.2: u_cr, then the 4th branch's loss, regain, loss; 0.295 and 0.65: S-shaped parts
    cross = R.cantilever_flutter(beta, u_max=u_max, n_modes=6, du=0.05, h0=0.2)
    assert len(cross) >= 3
    for c in cross:
        u = optimize.brentq(lambda u: growth_near(scalar_pipe_eigenvalues(u, beta, ("clamped", "free"),
                                                                          n=N_CHEB_HIGH), 1j * c.omega),
                            0.995 * c.u, 1.005 * c.u, xtol=1e-12)
        assert u == pytest.approx(c.u, rel=CHEB_RTOL)
        lam = scalar_pipe_eigenvalues(c.u, beta, ("clamped", "free"), n=N_CHEB_HIGH)
        assert np.min(np.abs(lam - 1j * c.omega)) < CHEB_RTOL * c.omega  # measured <= 1.5e-8
    # alternation per branch: loss, regain, loss ...
    for mode in {c.mode for c in cross}:
        seq = [c.destabilising for c in cross if c.mode == mode]
        assert all(a != b for a, b in zip(seq, seq[1:])) and seq[0]


def test_s_shape_near_beta_0_3_is_multivalued():
    # below the S: one crossing below u = 9; inside it three (loss, regain, loss); above it one again
    counts = [len(R.cantilever_flutter(b, u_max=9.0, n_modes=3, du=0.02)) for b in (0.29, 0.295, 0.30)]
    assert counts == [1, 3, 1]


def test_beck_column_by_chebyshev():
    u_cr, w_cr = R.beck_critical_load()
    u = optimize.brentq(lambda u: coalescence_discriminant(scalar_pipe_eigenvalues(u, 0.0, ("clamped", "free")),
                                                           1j * w_cr), 4.3, 4.6, xtol=1e-12)
    assert u == pytest.approx(u_cr, rel=CHEB_RTOL)
    # P_cr L^2/EI = 20.05 (Beck 1952), quoted to 4 significant figures
    assert u_cr ** 2 == pytest.approx(20.05, abs=0.005)
    # 0.1 % either side: neutral (measured 5e-12; rounding of a near-double eigenvalue can
    # reach sqrt(1e-9) ~ 3e-5, hence 1e-4) and clearly growing (measured 0.44)
    assert max_growth(scalar_pipe_eigenvalues(0.999 * u_cr, 0.0, ("clamped", "free"))) < 1e-4
    assert max_growth(scalar_pipe_eigenvalues(1.001 * u_cr, 0.0, ("clamped", "free"))) > 0.1


def test_destabilisation_paradox_beta_to_zero():
    # u_cr(beta -> 0+) tends to a value below Beck's u_cr(0) (REFERENCES.md); measured 4.19 vs 4.48
    u_beck, _ = R.beck_critical_load()
    small = R.cantilever_critical_velocity(1e-3, u_max=6.0, n_modes=3, du=0.05)
    assert small.u < u_beck - 0.2
    u = optimize.brentq(lambda u: max_growth(scalar_pipe_eigenvalues(u, 1e-3, ("clamped", "free"))),
                        0.99 * small.u, 1.01 * small.u, xtol=1e-12)
    assert u == pytest.approx(small.u, rel=CHEB_RTOL)


def test_flutter_refuses_beta_zero():
    with pytest.raises(ValueError, match="beta"):
        R.cantilever_flutter(0.0)
