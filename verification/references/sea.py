r"""Sea waves: closed forms of the linear-wave references, each from its source and independent of
the derivation's form (:mod:`derivation.waves`) and of the solvers under test.

* :func:`shallow_root` -- the shallow-water series of x tanh x = y (x = k h, y = omega^2 h/g):
  with tanh x = x - x^3/3 + 2x^5/15 - 17x^7/315 + ..., inverting term by term gives
  x^2 = y (1 + y/3 + 4y^2/45 + 16y^3/945 + 326 y^4/14175 + ...) (the coefficients re-derived by
  SymPy in the tests); truncated after y^3, its relative error in x is (163/14175) y^4 + ...
* :func:`morison_inline_force` -- the in-line Morison force on a rigid vertical cylinder standing
  on the seabed through the surface of a regular linear wave along x, integrated over the wet
  column (Sarpkaya & Isaacson, *Mechanics of Wave Forces on Offshore Structures* (1981) ch. 5;
  Chakrabarti, *Hydrodynamics of Offshore Structures* (1987) sec. 7.3), with the horizontal
  velocity of REFERENCES.md in the form the textbooks print it,
  u = (pi H / T) cosh(k (zeta + h)) / sinh(k h) cos theta, du/dt = (2 pi^2 H / T^2) cosh/sinh sin theta
  (theta = k x - omega t + phase, zeta up from the still water level), so that

      F_I = rho C_M (pi D^2/4) (2 pi^2 H / T^2) sin theta  J1(zeta_1) / sinh(k h),
      F_D = 1/2 rho C_D D (pi H / T)^2 |cos theta| cos theta  J2(zeta_1) / sinh^2(k h),
      J1 = int_{-h}^{zeta_1} cosh(k (zeta + h)) d zeta = sinh(k (zeta_1 + h)) / k,
      J2 = int_{-h}^{zeta_1} cosh^2(k (zeta + h)) d zeta = (zeta_1 + h)/2 + sinh(2 k (zeta_1 + h)) / (4 k),

  to the mean level zeta_1 = 0 (the classical result, F_I = rho C_M A (2 pi^2 H / T^2) sin theta / k),
  or, for a submerged column without stretching, to its top zeta_1 < 0;
  with Wheeler's stretching the wet column -h..eta maps linearly onto -h..0, so both parts are
  (1 + eta/h) times their zeta_1 = 0 values; with vertical stretching they are the integral to
  zeta_1 = min(eta, 0), plus, under a crest, eta times the integrand at zeta = 0.
* :func:`sample_variance_std` -- the standard deviation, over the random phases, of the sample
  variance of a sum of cosines a_i cos(omega_i t + phi_i) with independent uniform phases,
  sampled at M times n dt: the time mean of cos(Omega n dt + phi) over M samples has amplitude
  |sin(M Omega dt/2) / (M sin(Omega dt/2))| and variance half its square, and the products
  cos theta_i cos theta_j (i < j) give the frequencies omega_i -/+ omega_j, uncorrelated with each
  other; so var = sum_i (a_i^4/8) r(2 omega_i)^2 + sum_{i<j} (a_i^2 a_j^2/2) (r(omega_i - omega_j)^2
  + r(omega_i + omega_j)^2), r the amplitude above.
* :func:`welch_expectation` and :func:`welch_dof` (and :func:`welch_jitter_moments`, the mean and
  spread of that expectation over frequencies drawn uniformly in equal bins) -- what scipy.signal.welch (Hann window of L
  samples, 50 % overlap, no detrending, one-sided density) returns on average for such a sum:
  sum_i (a_i^2/2) (|W(f - f_i)|^2 + |W(f + f_i)|^2) / (fs sum w^2), W the window's transform (the
  cross terms vanish on average over the phases); and the equivalent degrees of freedom of
  K overlapping segments, nu = 2K / (1 + 2 (1 - 1/K) rho_1^2), rho_1 = sum w_n w_{n+L/2} / sum w_n^2
  (Welch, IEEE Trans. Audio Electroacoust. 15 (1967) 70-73; Percival & Walden, *Spectral Analysis
  for Physical Applications* (1993) eq. 292b), with which the estimate over its expectation is
  distributed as chi^2_nu / nu.
"""
from __future__ import annotations

import math

import numpy as np

#: The shallow-water series' coefficients of x^2 / y in powers of y (module docstring).
SHALLOW_COEFFICIENTS = (1.0, 1.0 / 3.0, 4.0 / 45.0, 16.0 / 945.0)


def shallow_root(y) -> np.ndarray:
    """x = k h from the shallow-water series through y^3 (y = omega^2 h / g small)."""
    y = np.asarray(y, dtype=float)
    series = sum(c * y ** n for n, c in enumerate(SHALLOW_COEFFICIENTS))
    return np.sqrt(y * series)


def _column_integrals(k: float, h: float, zeta_1) -> tuple[np.ndarray, np.ndarray]:
    """(J1, J2) of the module docstring to the upper limit zeta_1 (m)."""
    d = np.asarray(zeta_1, dtype=float) + h
    return np.sinh(k * d) / k, 0.5 * d + np.sinh(2.0 * k * d) / (4.0 * k)


def morison_inline_force(t, *, H: float, T: float, k: float, h: float, D: float, C_D: float, C_M: float,
                         rho: float, phase: float = 0.0, stretching: str = "wheeler", top: float = 0.0) -> dict:
    """The in-line force (N) on the vertical cylinder at x = 0 at times ``t`` (s): ``inertia`` and
    ``drag`` (each the shape of t) and ``eta`` (m), for ``stretching`` "wheeler", "vertical" or
    "linear" (no stretching: the column -h..``top``, top <= 0 m above the mean level, always wet,
    J1 and J2 to zeta_1 = top)."""
    t = np.asarray(t, dtype=float)
    omega = 2.0 * math.pi / T
    theta = phase - omega * t
    eta = 0.5 * H * np.cos(theta)
    area = 0.25 * math.pi * D ** 2
    inertia_density = rho * C_M * area * (2.0 * math.pi ** 2 * H / T ** 2) * np.sin(theta) / math.sinh(k * h)
    drag_density = (0.5 * rho * C_D * D * (math.pi * H / T) ** 2 * np.abs(np.cos(theta)) * np.cos(theta)
                    / math.sinh(k * h) ** 2)
    if stretching == "linear" and top != 0.0:
        J1, J2 = _column_integrals(k, h, top)
        return {"inertia": inertia_density * J1, "drag": drag_density * J2, "eta": eta}
    if stretching in ("wheeler", "linear"):
        J1, J2 = _column_integrals(k, h, 0.0)
        factor = 1.0 + eta / h if stretching == "wheeler" else 1.0
        return {"inertia": factor * inertia_density * J1, "drag": factor * drag_density * J2, "eta": eta}
    J1, J2 = _column_integrals(k, h, np.minimum(eta, 0.0))
    crest = np.maximum(eta, 0.0)
    # under a crest the integrands are held at their zeta = 0 values: cosh(k h), cosh^2(k h) x the densities
    return {"inertia": inertia_density * (J1 + crest * math.cosh(k * h)),
            "drag": drag_density * (J2 + crest * math.cosh(k * h) ** 2), "eta": eta}


def _mean_amplitude(frequency: np.ndarray, dt: float, samples: int) -> np.ndarray:
    """|sin(M W dt/2) / (M sin(W dt/2))| (1 at W = 0): the amplitude of the mean of cos(W n dt + phi)."""
    half = 0.5 * np.asarray(frequency, dtype=float) * dt
    small = np.abs(np.sin(half)) < 1e-300
    ratio = np.sin(samples * half) / (samples * np.where(small, 1.0, np.sin(half)))
    return np.abs(np.where(small, 1.0, ratio))


def sample_variance_std(amplitude: np.ndarray, omega: np.ndarray, dt: float, samples: int) -> float:
    """Standard deviation (m^2) of the sample variance (mean of eta^2 over ``samples`` times at
    spacing dt) of sum a_i cos(omega_i t + phi_i) over independent uniform phases (module docstring)."""
    a2 = np.asarray(amplitude, dtype=float) ** 2
    w = np.asarray(omega, dtype=float)
    var = np.sum(a2 * a2 / 8.0 * _mean_amplitude(2.0 * w, dt, samples) ** 2)
    i, j = np.triu_indices(w.size, k=1)
    r_minus = _mean_amplitude(w[i] - w[j], dt, samples)
    r_plus = _mean_amplitude(w[i] + w[j], dt, samples)
    var += np.sum(a2[i] * a2[j] / 2.0 * (r_minus ** 2 + r_plus ** 2))
    return float(math.sqrt(var))


def hann(L: int) -> np.ndarray:
    """The periodic Hann window w_n = 1/2 - 1/2 cos(2 pi n / L), n = 0 .. L-1 (scipy's default)."""
    return 0.5 - 0.5 * np.cos(2.0 * math.pi * np.arange(L) / L)


def _dirichlet(nu: np.ndarray, fs: float, L: int) -> np.ndarray:
    """sum_{n<L} exp(-2 pi i nu n / fs) in closed form (L at nu = 0 mod fs)."""
    x = math.pi * nu / fs
    s = np.sin(x)
    small = np.abs(s) < 1e-12
    value = np.exp(-1j * x * (L - 1)) * np.sin(L * x) / np.where(small, 1.0, s)
    return np.where(small, np.exp(-1j * x * (L - 1)) * L * np.cos(L * x) / np.cos(x), value)


def hann_transform(nu: np.ndarray, fs: float, L: int) -> np.ndarray:
    """W(nu) = sum_n w_n exp(-2 pi i nu n / fs) of :func:`hann`, by its three Dirichlet kernels."""
    nu = np.asarray(nu, dtype=float)
    step = fs / L
    return 0.5 * _dirichlet(nu, fs, L) - 0.25 * _dirichlet(nu - step, fs, L) - 0.25 * _dirichlet(nu + step, fs, L)


def welch_kernel(frequency: np.ndarray, line: np.ndarray, fs: float, L: int) -> np.ndarray:
    """K(f - f_i) + K(f + f_i) (1/Hz), K = |W|^2 / (fs sum w^2) (unit area over a period fs): what
    a line of unit variance at f_i contributes, on average over its phase, to Welch's density at f
    (``frequency`` (F, 1) against ``line`` (1, N) or any broadcasting shapes, Hz)."""
    norm = fs * np.sum(hann(L) ** 2)
    return (np.abs(hann_transform(frequency - line, fs, L)) ** 2
            + np.abs(hann_transform(frequency + line, fs, L)) ** 2) / norm


def welch_expectation(frequency: np.ndarray, amplitude: np.ndarray, omega: np.ndarray, fs: float,
                      L: int) -> np.ndarray:
    """E[welch] (m^2/Hz) at ``frequency`` (Hz, shape (F,)) of sum a_i cos(omega_i t + phi_i), over the phases."""
    f = np.asarray(frequency, dtype=float)[:, None]
    fi = np.asarray(omega, dtype=float)[None, :] / (2.0 * math.pi)
    a2 = np.asarray(amplitude, dtype=float)[None, :] ** 2
    return np.sum(0.5 * a2 * welch_kernel(f, fi, fs, L), axis=1)


#: Gauss-Legendre points across a component's bin for the average over its drawn frequency.
JITTER_POINTS = 16


def welch_jitter_moments(frequency: np.ndarray, edges: np.ndarray, m0: np.ndarray, fs: float,
                         L: int) -> tuple[np.ndarray, np.ndarray]:
    """(mean, standard deviation) of :func:`welch_expectation` (m^2/Hz, shape (F,)) over the components'
    frequencies drawn uniformly in their bins (angular ``edges`` (N+1,), rad/s) with fixed moments
    ``m0`` (N,) = a_i^2/2: sum_i m0_i <K>_i and sqrt(sum_i m0_i^2 (<K^2>_i - <K>_i^2)), the bin
    averages <.>_i by Gauss-Legendre (the kernel's main lobe, 4 fs/L, spans many bins)."""
    nodes, weights = np.polynomial.legendre.leggauss(JITTER_POINTS)
    lo, hi = edges[:-1] / (2.0 * math.pi), edges[1:] / (2.0 * math.pi)
    lines = 0.5 * (lo + hi)[:, None] + 0.5 * (hi - lo)[:, None] * nodes[None, :]          # (N, Q)
    kernel = welch_kernel(np.asarray(frequency, dtype=float)[:, None, None], lines[None], fs, L)  # (F, N, Q)
    mean_k = 0.5 * kernel @ weights
    mean_k2 = 0.5 * (kernel * kernel) @ weights
    return mean_k @ m0, np.sqrt(np.maximum(mean_k2 - mean_k ** 2, 0.0) @ (m0 * m0))


def welch_dof(L: int, segments: int) -> float:
    """Equivalent degrees of freedom nu of Welch's estimate with K = ``segments`` Hann segments at 50 %
    overlap (module docstring)."""
    w = hann(L)
    rho_1 = float(np.sum(w[: L - L // 2] * w[L // 2:]) / np.sum(w * w))
    return 2.0 * segments / (1.0 + 2.0 * (1.0 - 1.0 / segments) * rho_1 ** 2)
