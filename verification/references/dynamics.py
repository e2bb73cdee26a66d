r"""Closed-form and semi-analytic references for the linear dynamics of straight pipes.

Every number is computed here (roots by a root finder, never typed in); the tests
(``tests/test_references_dynamics.py``) reproduce each one a second, independent
way (Galerkin with beam modes, a Chebyshev discretisation of the scalar equation,
shooting), and the dynamics cases (:mod:`verification.cases.dynamics`) compare them
with the generated riser model through :mod:`solvers.modes`.

Contents
--------
* Vibrations (Rayleigh, *Theory of Sound* vol. 1 (1894) ch. VI, VIII; Meirovitch,
  *Fundamentals of Vibrations* (2001) ch. 8):
  taut string ω_n = (nπ/L)·√(T/m); tensioned pinned–pinned Euler–Bernoulli beam
  ω_n² = (EI (nπ/L)⁴ + T (nπ/L)²)/m; clamped–free beam ω_j = (β_j L)²·√(EI/(m L⁴))
  with β_j L the roots of cos x·cosh x = −1.
* Euler loads P_cr L²/EI (Timoshenko & Gere §2.1–2.3), from
  :func:`verification.references.statics.critical_load_factor`.
* Pipe conveying fluid (Paidoussis, *Fluid–Structure Interactions* vol. 1 (1998)
  ch. 3; Gregory & Paidoussis, Proc. R. Soc. A 293 (1966) 512–527).  With M the
  fluid mass per length, m_p the pipe mass per length, U the flow speed,
  T̄ the (wall) tension, p̄ the internal pressure:

      u = U L √(M/EI),  β = M/(M + m_p),  Γ = T̄ L²/EI,  Π = p̄ A L²/EI,
      ξ = s/L,  τ = t √(EI/(M + m_p))/L²,

      η'''' + (u² + Π − Γ) η'' + 2 √β u η̇' + η̈ = 0           (ν δ = 0).

  Supported ends: divergence (a zero frequency, independent of β) at
  u² + Π − Γ = π² (pinned–pinned), 4π² (clamped–clamped).  Cantilever (clamped at
  ξ = 0, free at ξ = 1, η = η' = 0 and η'' = η''' = 0): flutter at u_cr(β) by the
  exact method of Gregory & Paidoussis, :func:`cantilever_flutter`.

Conventions of the exact method
-------------------------------
η = Σ_j C_j exp(i a_j ξ) exp(i ω τ) solves the equation when a_j are the four roots
of a⁴ − u² a² − 2√β u ω a − ω² = 0.  The end conditions give a 4×4 homogeneous
system with rows [1], [a_j], [a_j² e^{i a_j}], [a_j³ e^{i a_j}] (constant factors
i^k dropped).  Its determinant is antisymmetric in the order of the roots that
``numpy.roots`` happens to return; divided by the Vandermonde product
∏_{j<k}(a_k − a_j) it becomes a symmetric, hence single-valued and analytic,
function F(ω; u, β) (:func:`cantilever_function`), whose zeros are the complex
frequencies.  **Im ω < 0 is growth** (e^{iωτ}); in terms of the exponent λ of
e^{λτ}, λ = iω and Re λ = −Im ω.

Units: the pipe functions are non-dimensional (u, β, ω as above); the vibration
functions are SI (rad/s from m, N, kg/m, N m²).
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Sequence

import numpy as np
from scipy import optimize

from .statics import critical_load_factor

__all__ = [
    "string_frequencies", "level_cable_tension", "stretched_string_frequencies", "IrvineCable", "irvine_cable",
    "tensioned_beam_frequencies", "clamped_free_roots", "clamped_free_frequencies",
    "euler_load", "PipeGroups", "pipe_groups", "supported_pipe_divergence", "pinned_pipe_divergence_with_ji",
    "cantilever_roots", "cantilever_function", "cantilever_frequency", "cantilever_branches",
    "FlutterCrossing", "cantilever_flutter", "cantilever_critical_velocity", "beck_critical_load",
    "SShape", "locate_s_shape", "stability_table", "main",
]

_EPS = np.finfo(float).eps

#: Relative step below which the complex secant iteration for ω is converged.
#: F is evaluated through a 4x4 determinant of exponentials of size up to
#: e^{|Im a|} ~ 1e6 for the modes used here (|ω| < 400), so F carries ~1e-10 of
#: relative rounding and the root is resolved to ~1e-12 in ω; 1e-12 asks for that.
_OMEGA_TOL = 1e-12


# =========================================================================== #
# vibrations of strings and beams                                             #
# =========================================================================== #
def string_frequencies(n_modes: int, L: float, T: float, m: float) -> np.ndarray:
    """Natural frequencies ω_n = (nπ/L)·√(T/m), n = 1..n_modes, of a taut string.

    Rayleigh, *Theory of Sound* vol. 1, §123.

    Parameters
    ----------
    n_modes : int
    L : float
        Length [m].
    T : float
        Tension [N], > 0.
    m : float
        Mass per length [kg/m].

    Returns
    -------
    ndarray, shape (n_modes,)
        Circular frequencies [rad/s].
    """
    n = np.arange(1, n_modes + 1)
    return n * math.pi / L * math.sqrt(T / m)


def level_cable_tension(L: float, span: float, EA: float, w: float) -> float:
    """Horizontal tension H (N) of an elastic cable of unstretched length ``L`` (m) between level
    supports ``span`` (m) apart under its weight ``w`` (N/m) (Irvine, *Cable Structures* 1981, 2.2):
    span / 2 = (H / w) asinh(w L / 2H) + H L / (2 EA), solved by Brent's method."""
    def miss(H):
        return 2.0 * (H / w * math.asinh(w * L / (2.0 * H)) + H * L / (2.0 * EA)) - span
    return float(optimize.brentq(miss, 1e-9 * w * L, 1e3 * EA, xtol=1e-12, rtol=1e-14))


def stretched_string_frequencies(n_modes: int, L: float, T: float, m: float, EA: float) -> np.ndarray:
    """omega_n = (n pi / L) sqrt(T / (m (1 + T/EA))), n = 1..n_modes [rad/s], of a string of unstretched
    length L (m), mass m (kg/m) per unstretched length, stretched by T = EA e (N): the transverse
    stiffness T/(1 + e) per unstretched length (Rayleigh 1894 sec. 123 in the unstretched arc length)."""
    n = np.arange(1, n_modes + 1)
    return n * np.pi / L * math.sqrt(T / (m * (1.0 + T / EA)))


def hanging_chain_frequencies(n_modes: int, L: float, m: float, g: float, P: float, M: float = 0.0) -> np.ndarray:
    """Lowest circular frequencies (rad/s) of a chain of length ``L`` (m) and mass ``m`` (kg/m) hanging
    from a fixed point under gravity ``g`` (m/s^2), its lower end pulled down by a force ``P`` (N, > 0)
    carried by a point mass ``M`` (kg; 0: a force without mass).  Inextensible.

    With s up from the lower end, T(s) = P + m g s and (T u')' = -omega^2 m u; in zeta = (2 omega/g)
    sqrt(T/m) the solutions are J0(zeta), Y0(zeta) (Rayleigh 1894 sec. 174 with P = 0); u(L) = 0 and at
    the lower end T u' + M omega^2 u = 0 (the mass's equation of motion M u_tt = T u').  The roots of
    that 2 x 2 determinant in omega, bracketed on a grid of omega and refined by Brent's method.
    """
    from scipy import special

    def det(w):
        z0, zL = 2.0 * w / g * math.sqrt(P / m), 2.0 * w / g * math.sqrt((P + m * g * L) / m)
        dz0 = w * math.sqrt(m / P)          # dzeta/ds at the lower end
        c0 = -P * dz0 * special.j1(z0) + M * w ** 2 * special.j0(z0)
        c1 = -P * dz0 * special.y1(z0) + M * w ** 2 * special.y0(z0)
        return c0 * special.y0(zL) - c1 * special.j0(zL)

    # below the n-th frequency of a string fixed at both ends under the largest tension P + m g L
    # everywhere (less tension, a free lower end and an end mass all lower it): grid up to the (n+1)-th
    w_max = (n_modes + 1) * math.pi / L * math.sqrt((P + m * g * L) / m)
    grid = np.linspace(1e-6 * w_max, w_max, 400 * (n_modes + 1))
    values = [det(w) for w in grid]
    roots = [optimize.brentq(det, a, b, xtol=1e-14, rtol=1e-14)
             for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0.0]
    if len(roots) < n_modes:
        raise ValueError(f"found {len(roots)} of {n_modes} frequencies below {w_max:.6g} rad/s")
    return np.array(roots[:n_modes])


@dataclasses.dataclass(frozen=True)
class IrvineCable:
    """The linear modes of a shallow elastic cable between level supports (Irvine & Caughey, Proc. R.
    Soc. A 341 (1974) 299-315; Irvine, *Cable Structures* 1981, ch. 3), as omega_bar = omega l / sqrt(H/m):
    out of plane n pi; in plane antisymmetric 2 n pi; in plane symmetric the roots of
    tan(omega_bar/2) = omega_bar/2 - (4/lambda^2) (omega_bar/2)^3, with
    lambda^2 = (w l / H)^2 l / (H L_e / EA), L_e = l (1 + 8 (d/l)^2), d = w l^2 / (8 H) the sag.

    Attributes: ``span`` l (m), ``H`` (N), ``m`` (kg/m), ``sag_ratio`` d/l, ``lambda2``, ``speed`` sqrt(H/m) (m/s).
    """

    span: float
    H: float
    m: float
    sag_ratio: float
    lambda2: float
    speed: float

    def omega(self, omega_bar: float) -> float:
        """omega (rad/s) of a non-dimensional omega_bar."""
        return omega_bar * self.speed / self.span

    def first_symmetric(self) -> float:
        """The least omega_bar of the symmetric in-plane modes (in (pi, 3 pi): one root there)."""
        def f(x):
            return math.tan(x / 2.0) - x / 2.0 + 4.0 / self.lambda2 * (x / 2.0) ** 3
        # tan jumps at x = pi (+inf -> -inf), so the bracket starts just above it
        lo, hi = math.pi * (1.0 + 1e-12), 3.0 * math.pi * (1.0 - 1e-12)
        return float(optimize.brentq(f, lo, hi, xtol=1e-14, rtol=1e-14))


def irvine_cable(L: float, span: float, EA: float, m: float, g: float) -> IrvineCable:
    """The :class:`IrvineCable` of a cable of unstretched length L (m), EA (N) and mass m (kg/m)
    between level supports ``span`` (m) apart under gravity g (m/s^2)."""
    w = m * g
    H = level_cable_tension(L, span, EA, w)
    d = w * span ** 2 / (8.0 * H)
    L_e = span * (1.0 + 8.0 * (d / span) ** 2)
    return IrvineCable(span, H, m, d / span, (w * span / H) ** 2 * span / (H * L_e / EA), math.sqrt(H / m))


def tensioned_beam_frequencies(n_modes: int, L: float, EI: float, T: float, m: float) -> np.ndarray:
    """ω_n of a pinned–pinned Euler–Bernoulli beam under axial tension T.

    m η_tt + EI η'''' − T η'' = 0 with η = η'' = 0 at both ends has the modes
    sin(nπs/L) exactly, so ω_n² = (EI k_n⁴ + T k_n²)/m, k_n = nπ/L
    (Meirovitch, *Fundamentals of Vibrations*, §8.13).  T < 0 (compression) is
    allowed; a negative ω_n² is returned as a negative number (divergence).

    Parameters
    ----------
    n_modes : int
    L, EI, T, m : float
        Length [m], bending rigidity [N m²], tension [N], mass per length [kg/m].

    Returns
    -------
    ndarray, shape (n_modes,)
        ω_n² [rad²/s²] (squared, so that the sign tells stability).
    """
    k = np.arange(1, n_modes + 1) * math.pi / L
    return (EI * k ** 4 + T * k ** 2) / m


@functools.lru_cache(maxsize=None)
def _clamped_free_roots(n_modes: int) -> tuple[float, ...]:
    def f(x):
        # (cos x cosh x + 1)/cosh x: the same roots, and bounded (|f| <= 2)
        return math.cos(x) + 1.0 / math.cosh(x)

    # On [(j-1)pi, j pi] cos x runs monotonically between +-1 while 1/cosh x < 0.1
    # (after the first interval) is monotone and small: one sign change each.
    return tuple(optimize.brentq(f, (j - 1) * math.pi, j * math.pi, xtol=1e-15, rtol=4 * _EPS)
                 for j in range(1, n_modes + 1))


def clamped_free_roots(n_modes: int) -> np.ndarray:
    """β_j L, the first n_modes positive roots of cos x·cosh x = −1 (x = 1.875, 4.694, ...).

    Found by brentq on cos x + 1/cosh x on [(j−1)π, jπ].

    Returns
    -------
    ndarray, shape (n_modes,)
        Dimensionless.
    """
    return np.array(_clamped_free_roots(int(n_modes)))


def clamped_free_frequencies(n_modes: int, L: float, EI: float, m: float) -> np.ndarray:
    """ω_j = (β_j L)² √(EI/(m L⁴)) of a clamped–free Euler–Bernoulli beam [rad/s], shape (n_modes,)."""
    return clamped_free_roots(n_modes) ** 2 * math.sqrt(EI / (m * L ** 4))


def euler_load(support: str, EI: float, L: float) -> float:
    """Euler's critical compressive load P_cr [N] = factor·EI/L² (Timoshenko & Gere §2.1–2.3).

    ``support`` is one of ``verification.references.statics.SUPPORTS``: π² (pinned–pinned),
    π²/4 (clamped–free, dead load), 4π² (clamped–clamped).
    """
    return critical_load_factor(support) * EI / L ** 2


# =========================================================================== #
# pipe conveying fluid: groups and supported-pipe divergence                  #
# =========================================================================== #
@dataclasses.dataclass(frozen=True)
class PipeGroups:
    """The non-dimensional groups of Paidoussis (1998) eq. (3.71)."""

    u: float      #: flow velocity U L √(M/EI)
    beta: float   #: mass ratio M/(M + m_p)
    Gamma: float  #: wall tension T̄ L²/EI
    Pi: float     #: pressurisation p̄ A L²/EI


def pipe_groups(EI: float, L: float, M: float, m_pipe: float, U: float,
                T_wall: float = 0.0, pA: float = 0.0) -> PipeGroups:
    """u, β, Γ, Π from dimensional data.

    Parameters
    ----------
    EI : float
        Bending rigidity [N m²].
    L : float
        Length [m].
    M : float
        Fluid mass per length ρ_i A_i [kg/m].
    m_pipe : float
        Pipe mass per length [kg/m] (the model's m is M + m_pipe, II.93).
    U : float
        Flow speed [m/s] (the model's c).
    T_wall, pA : float
        Wall tension T̄ [N] and pressure force p̄A [N].
    """
    return PipeGroups(u=U * L * math.sqrt(M / EI), beta=M / (M + m_pipe),
                      Gamma=T_wall * L ** 2 / EI, Pi=pA * L ** 2 / EI)


def supported_pipe_divergence(support: str, Gamma: float = 0.0, Pi: float = 0.0) -> float:
    """u at divergence of a pipe with supported ends, u² + Π − Γ = P_cr L²/EI (ν δ = 0).

    At divergence ω = 0 and the equation is the Euler column η'''' + (u² + Π − Γ) η'' = 0:
    the flow acts as a compressive load ρ_i A_i U² (Paidoussis §3.3.1).  The
    Coriolis term 2√β u η̇' vanishes at ω = 0, so the result does not depend on β.

    Parameters
    ----------
    support : {"pinned-pinned", "clamped-clamped", "clamped-pinned"}
    Gamma, Pi : float
        Non-dimensional wall tension and pressurisation.

    Returns
    -------
    float
        u_div (nan when the tension alone exceeds the pressurisation by more than P_cr).
    """
    if support == "clamped-free":
        raise ValueError("a cantilever conveying fluid does not diverge: see cantilever_flutter")
    u2 = critical_load_factor(support) - Pi + Gamma
    return math.sqrt(u2) if u2 >= 0.0 else math.nan


def pinned_pipe_divergence_with_ji(ji_ratio: float) -> float:
    """u_div of the pinned–pinned pipe when the fluid's rotary inertia J_i is kept (II.111).

    The seed's bending equation (II.123) carries the effective rigidity
    EI_e = EI − c² J_i.  At divergence (ω = 0) the straight pipe is an Euler column
    of rigidity EI_e under the compressive effective load ρ_i A_i c²:
    ρ_i A_i c² = π² (EI − c² J_i)/L², i.e. with u² = ρ_i A_i c² L²/EI and
    j = J_i/(ρ_i A_i L²),

        u_div² = π² / (1 + π² j).

    For a full circular bore J_i = ρ_i A_i r_i²/4, so j = (r_i/L)²/4 (tiny for a riser).

    Parameters
    ----------
    ji_ratio : float
        j = J_i/(ρ_i A_i L²), dimensionless.
    """
    return math.pi / math.sqrt(1.0 + math.pi ** 2 * ji_ratio)


# =========================================================================== #
# cantilever conveying fluid: the exact method of Gregory & Paidoussis         #
# =========================================================================== #
def cantilever_roots(omega: complex, u: float, beta: float) -> np.ndarray:
    """The four roots a_j of a⁴ − u² a² − 2√β u ω a − ω² = 0 (``numpy.roots``), shape (4,) complex."""
    return np.roots([1.0, 0.0, -u * u, -2.0 * math.sqrt(beta) * u * omega, -omega * omega])


def cantilever_function(omega: complex, u: float, beta: float) -> complex:
    """F(ω; u, β): the end-condition determinant divided by the Vandermonde product.

    Zero exactly at the complex frequencies ω of the clamped–free pipe; analytic in
    ω (symmetric in the roots, so independent of their order).  See the module
    docstring for the rows.
    """
    a = cantilever_roots(omega, u, beta)
    e = np.exp(1j * a)
    rows = np.array([np.ones(4, dtype=complex), a, a ** 2 * e, a ** 3 * e])
    vander = 1.0 + 0.0j
    for j in range(4):
        for k in range(j + 1, 4):
            vander *= a[k] - a[j]
    return complex(np.linalg.det(rows) / vander)


def cantilever_frequency(u: float, beta: float, guess: complex, maxiter: int = 60) -> complex:
    """The zero of F(·; u, β) nearest ``guess`` by the complex secant method.

    Parameters
    ----------
    u, beta : float
        Flow velocity and mass ratio (non-dimensional).
    guess : complex
        Start (non-dimensional ω).
    maxiter : int

    Returns
    -------
    complex
        ω with |Δω| < 1e-12 (1 + |ω|) at the last step.

    Raises
    ------
    RuntimeError
        If the iteration does not converge.
    """
    x0 = complex(guess)
    x1 = x0 * (1.0 + 1e-6) + 1e-6
    f0, f1 = cantilever_function(x0, u, beta), cantilever_function(x1, u, beta)
    for _ in range(maxiter):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if abs(x2 - x1) < _OMEGA_TOL * (1.0 + abs(x2)):
            return x2
        x0, f0 = x1, f1
        x1, f1 = x2, cantilever_function(x2, u, beta)
    if abs(x1 - x0) < 1e3 * _OMEGA_TOL * (1.0 + abs(x1)):
        return x1
    raise RuntimeError(f"cantilever_frequency: no convergence at u = {u}, beta = {beta} from {guess}")


#: Largest relative correction |ω − ω_predicted|/(1 + |ω|) accepted in one continuation
#: step.  Branches of the clamped–free pipe start ≥ 18.5 apart in ω (the beam
#: frequencies (β_j L)²) and mostly stay several units apart; 2e-3 (1 + |ω|) < 1 for
#: |ω| < 400 keeps the corrector on its branch, the step being halved otherwise.
#: Where two branches pass close (they may swap labels between β's), the check in
#: :func:`cantilever_branches` refuses two trackers ending on one root.
_TRACK_JUMP = 2e-3


#: A branch whose continuation fails is abandoned (NaN from there on) only if it is
#: then this far into the stable half-plane, Im ω > _ABANDON_DAMPING: the branches
#: that go there (overdamped, heading for a coalescence on the imaginary axis where
#: F has a double zero) are far from the flutter crossings sought; a failure
#: nearer the real axis raises.
_ABANDON_DAMPING = 5.0


def _track(beta: float, omega0: complex, u_values: np.ndarray, h0: float) -> np.ndarray:
    """ω(u) of one branch from ω(u_values[0]) = omega0, at every point of u_values.

    Entries after an abandoned continuation (see :data:`_ABANDON_DAMPING`) are NaN.
    """
    out = np.full(len(u_values), np.nan + 0j, dtype=complex)
    out[0] = omega0
    u_cur, w_cur = float(u_values[0]), complex(omega0)
    u_old, w_old = None, None
    h = h0
    for i, u_target in enumerate(u_values[1:], start=1):
        while u_cur < u_target - 1e-14:
            step = min(h, u_target - u_cur)
            slope = 0.0 if u_old is None else (w_cur - w_old) / (u_cur - u_old)
            pred = w_cur + slope * step
            try:
                w_new = cantilever_frequency(u_cur + step, beta, pred)
                ok = abs(w_new - pred) <= _TRACK_JUMP * (1.0 + abs(pred))
            except RuntimeError:
                ok = False
            if not ok:
                h = step / 2.0
                if h < 1e-7:
                    if w_cur.imag > _ABANDON_DAMPING:
                        return out
                    raise RuntimeError(f"cantilever branch lost at u = {u_cur}, omega = {w_cur}, beta = {beta}")
                continue
            u_old, w_old = u_cur, w_cur
            u_cur, w_cur = u_cur + step, w_new
            h = min(2.0 * step, h0)
        out[i] = w_cur
    return out


def cantilever_branches(beta: float, u_values: Sequence[float], n_modes: int = 4,
                        h0: float = 0.1) -> np.ndarray:
    """The complex frequencies ω_k(u) of the first n_modes branches of the cantilever.

    Each branch starts at u = u_values[0] (which must be 0) from the clamped–free
    beam frequency (β_k L)², and is followed by natural-parameter continuation
    in u (secant predictor, secant corrector, step halved when the corrector moves
    by more than :data:`_TRACK_JUMP`).

    Parameters
    ----------
    beta : float
        Mass ratio in [0, 1].
    u_values : sequence of float, shape (K,)
        Increasing, u_values[0] = 0.
    n_modes : int
    h0 : float
        Largest continuation step in u.

    Returns
    -------
    ndarray, shape (K, n_modes) complex
        Non-dimensional ω; Im ω < 0 is growth.
    """
    u_values = np.asarray(u_values, dtype=float)
    if u_values[0] != 0.0 or np.any(np.diff(u_values) <= 0):
        raise ValueError("u_values must start at 0 and increase")
    start = clamped_free_roots(n_modes) ** 2
    omega = np.column_stack([_track(beta, complex(w0), u_values, h0) for w0 in start])
    # two branches that ended on the same root would hide one: refuse
    gaps = np.abs(omega[:, :, None] - omega[:, None, :])
    gaps[:, np.arange(n_modes), np.arange(n_modes)] = np.inf
    if np.any(gaps < 1e-6 * (1.0 + np.abs(omega[:, :, None]))):  # NaN compares False
        raise RuntimeError(f"cantilever branches merged at beta = {beta}")
    return omega


@dataclasses.dataclass(frozen=True)
class FlutterCrossing:
    """A point where a branch of the cantilever crosses Im ω = 0."""

    beta: float          #: mass ratio
    u: float             #: flow velocity at the crossing
    omega: float         #: real frequency there (non-dimensional)
    mode: int            #: branch index, 1 = starts at the first beam frequency
    destabilising: bool  #: Im ω goes from > 0 (damped) to < 0 (growing) as u increases


def _refine_crossing(beta: float, u0: float, x0: float) -> tuple[float, float]:
    """(u, ω) real with F(ω; u, β) = 0, by Newton on (Re F, Im F) in (u, ω), from (u0, x0)."""
    z = np.array([u0, x0], dtype=float)
    for _ in range(40):
        g = cantilever_function(complex(z[1]), z[0], beta)
        hu, hx = 1e-6 * (1.0 + abs(z[0])), 1e-6 * (1.0 + abs(z[1]))
        gu = (cantilever_function(complex(z[1]), z[0] + hu, beta)
              - cantilever_function(complex(z[1]), z[0] - hu, beta)) / (2 * hu)
        gx = (cantilever_function(complex(z[1] + hx), z[0], beta)
              - cantilever_function(complex(z[1] - hx), z[0], beta)) / (2 * hx)
        jac = np.array([[gu.real, gx.real], [gu.imag, gx.imag]])
        dz = np.linalg.solve(jac, -np.array([g.real, g.imag]))
        z = z + dz
        if abs(dz[0]) < 1e-13 * (1 + abs(z[0])) and abs(dz[1]) < 1e-13 * (1 + abs(z[1])):
            return float(z[0]), float(z[1])
    if abs(dz[0]) < 1e-10 * (1 + abs(z[0])):
        return float(z[0]), float(z[1])
    raise RuntimeError(f"flutter crossing did not converge near u = {u0}, beta = {beta}")


def cantilever_flutter(beta: float, u_max: float = 16.0, n_modes: int = 5, du: float = 0.02,
                       h0: float = 0.1) -> list[FlutterCrossing]:
    """All crossings of Im ω = 0 by the first n_modes branches for 0 < u ≤ u_max.

    The branches are sampled on a grid of step ``du`` (:func:`cantilever_branches`);
    each sign change of Im ω between grid points is refined by Newton on the two
    real equations Re F = Im F = 0 in the two real unknowns (u, ω) (to 1e-13).  In
    the S-shaped parts of the stability curve (β ≈ 0.3, 0.69, 0.92) one β has
    several crossings (loss, regain and loss of stability): all are returned.
    Two crossings of one branch closer than ``du`` are missed; du = 0.02 is well
    below the ~0.1 width of the narrowest loops of the S-shapes.

    Parameters
    ----------
    beta : float
        Mass ratio, 0 < β ≤ 1 (β = 0 is Beck's column, :func:`beck_critical_load`:
        its branches are real up to a coalescence and Im ω never changes sign).
    u_max, n_modes, du, h0 : float, int, float, float
        Range, number of branches, sampling step, largest continuation step.

    Returns
    -------
    list of FlutterCrossing, sorted by u
    """
    if not 0.0 < beta <= 1.0:
        raise ValueError(f"beta = {beta}: expected 0 < beta <= 1")
    u = np.linspace(0.0, u_max, int(round(u_max / du)) + 1)
    omega = cantilever_branches(beta, u, n_modes, h0=h0)
    crossings = []
    for k in range(n_modes):
        im = omega[1:, k].imag  # skip u = 0, where every branch is neutral; NaN: abandoned
        for i in np.nonzero(np.sign(im[:-1]) * np.sign(im[1:]) < 0)[0]:
            ua, ub = u[i + 1], u[i + 2]
            wa, wb = omega[i + 1, k], omega[i + 2, k]
            t = wa.imag / (wa.imag - wb.imag)
            uc, wc = _refine_crossing(beta, ua + t * (ub - ua), (wa + t * (wb - wa)).real)
            crossings.append(FlutterCrossing(beta=beta, u=uc, omega=wc, mode=k + 1,
                                             destabilising=bool(wa.imag > 0 > wb.imag)))
    return sorted(crossings, key=lambda c: c.u)


def cantilever_critical_velocity(beta: float, **kwargs) -> FlutterCrossing:
    """The lowest destabilising crossing: u_cr(β) (the first loss of stability)."""
    for c in cantilever_flutter(beta, **kwargs):
        if c.destabilising:
            return c
    raise RuntimeError(f"no flutter below u_max for beta = {beta}")


def _real_zeros(u: float, w_max: float, dw: float) -> list[float]:
    """Real zeros of F(·; u, 0) on (0, w_max) (β = 0: F is real on the real axis)."""
    w = np.arange(dw, w_max, dw)
    f = np.array([cantilever_function(complex(x), u, 0.0).real for x in w])
    idx = np.nonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0)[0]
    return [optimize.brentq(lambda x: cantilever_function(complex(x), u, 0.0).real, w[i], w[i + 1],
                            xtol=1e-14) for i in idx]


@functools.lru_cache(maxsize=None)
def beck_critical_load(tol: float = 1e-13) -> tuple[float, float]:
    """β = 0: Beck's follower-loaded column, u² = P L²/EI; the flutter load and frequency.

    Without the Coriolis term F(·; u, 0) is real on the real ω axis, and the two
    lowest real frequencies approach each other as u grows and coalesce at u_cr
    (then a complex pair, one growing).  Between the two zeros F has a stationary
    point ω*(u) (dF/dω = 0); the coalescence is where the stationary value
    m(u) = F(ω*(u); u) passes through zero, a smooth function of u.  A grid in u
    (step 0.5) and bisection on the number of real zeros below the third beam
    frequency bracket u_cr to 1e-3; then brentq on m(u) (ω* by brentq on a central
    difference of F) gives u_cr to ``tol``.

    Returns
    -------
    (u_cr, omega_cr) : (float, float)
        P_cr L²/EI = u_cr² (≈ 20.05, Beck 1952; Ziegler, *Principles of
        Structural Stability* (1968) §4.4) and the frequency of the double root.
    """
    w_max = 0.5 * (clamped_free_roots(2)[1] ** 2 + clamped_free_roots(3)[2] ** 2)  # between modes 2 and 3

    def n_real(u):
        return len(_real_zeros(u, w_max, 0.05))

    grid = np.arange(0.5, 8.0, 0.5)
    counts = [n_real(u) for u in grid]
    i = next(k for k in range(len(grid) - 1) if counts[k] >= 2 and counts[k + 1] == 0)
    a, b = grid[i], grid[i + 1]
    lo, hi = _real_zeros(a, w_max, 0.05)[:2]  # the two zeros at the grid point before: ω* stays between
    while b - a > 1e-3:
        mid = 0.5 * (a + b)
        if n_real(mid) >= 2:
            a = mid
        else:
            b = mid

    def F(x, u):
        return cantilever_function(complex(x), u, 0.0).real

    def stationary(u):
        def dF(x):
            h = 1e-5 * (1.0 + abs(x))  # central difference: truncation ~1e-10 relative
            return (F(x + h, u) - F(x - h, u)) / (2 * h)
        return optimize.brentq(dF, lo, hi, xtol=1e-13)

    u_cr = optimize.brentq(lambda u: F(stationary(u), u), a, b, xtol=tol, rtol=4 * _EPS)
    return u_cr, stationary(u_cr)


@dataclasses.dataclass(frozen=True)
class SShape:
    """A β-interval where u_cr(β) is multivalued (an S-shaped part of the stability curve)."""

    beta_low: float    #: fold where the upper pair of crossings (regain, loss) appears
    beta_high: float   #: fold where the lower pair (loss, regain) disappears
    u_low: float       #: u of the upper pair at beta_low (where it is born)
    u_high: float      #: u of the lower pair at beta_high (where it dies)


def _crossings_below(beta: float, u_cut: float, n_modes: int, du: float) -> list[FlutterCrossing]:
    return cantilever_flutter(beta, u_max=u_cut, n_modes=n_modes, du=du)


def locate_s_shape(beta_a: float, beta_b: float, u_cut: float, n_modes: int = 4, du: float = 0.02,
                   tol: float = 1e-4) -> SShape | None:
    """The S-shaped part between β_a and β_b, where u_cr(β) (below u_cut) jumps upward.

    1. Bisection on "u_cr(β) is on the lower part" (u_cr below the mid-jump value)
       finds β* where the lower part ends; just above β* the curve has one crossing,
       just below three (loss, regain, loss) if the S is wider than ``tol``.
    2. Bisection on "three or more crossings below u_cut" between β* and the first
       β below (above) it without three crossings, stepping outwards from β_a (β_b)
       by β_b − β_a, finds the two folds to ``tol``.  A loop narrower than ``du``
       is not seen, so the folds are located to ``tol`` plus the β over which the
       loop width grows to ``du`` (~ (du/C)², C = d width/d √β: negligible).

    Returns None when no β with three crossings is found (a jump without an S).
    """
    lo_cr = _crossings_below(beta_a, u_cut, n_modes, du)[0].u
    hi_cr = _crossings_below(beta_b, u_cut, n_modes, du)[0].u
    u_mid = 0.5 * (lo_cr + hi_cr)

    def lower(beta):
        return _crossings_below(beta, u_cut, n_modes, du)[0].u < u_mid

    a, b = beta_a, beta_b
    while b - a > tol:
        m = 0.5 * (a + b)
        a, b = (m, b) if lower(m) else (a, m)
    inside = next((x for x in (a, a - tol, a - 2 * tol)
                   if len(_crossings_below(x, u_cut, n_modes, du)) >= 3), None)
    if inside is None:
        return None

    def multivalued(beta):
        return len(_crossings_below(beta, u_cut, n_modes, du)) >= 3

    def fold(x_out, x_in):
        while abs(x_in - x_out) > tol:
            m = 0.5 * (x_out + x_in)
            x_out, x_in = (x_out, m) if multivalued(m) else (m, x_in)
        return x_in

    # the S may extend beyond the grid interval that showed the jump: step outwards
    width = beta_b - beta_a
    out_low, out_high = beta_a, beta_b
    while out_low > width and multivalued(out_low):
        out_low -= width
    while out_high < 1.0 - width and multivalued(out_high):
        out_high += width
    b_low, b_high = fold(out_low, inside), fold(out_high, inside)
    at_low = _crossings_below(b_low, u_cut, n_modes, du)
    at_high = _crossings_below(b_high, u_cut, n_modes, du)
    return SShape(beta_low=b_low, beta_high=b_high, u_low=0.5 * (at_low[1].u + at_low[2].u),
                  u_high=0.5 * (at_high[0].u + at_high[1].u))


def stability_table(betas: Sequence[float], **kwargs) -> list[dict]:
    """Rows {beta, crossings: [(u, omega, mode, destabilising)...], u_cr} for each β."""
    rows = []
    for beta in betas:
        cr = cantilever_flutter(float(beta), **kwargs)
        first = next((c for c in cr if c.destabilising), None)
        rows.append({"beta": float(beta), "u_cr": None if first is None else first.u,
                     "omega_cr": None if first is None else first.omega,
                     "crossings": [(c.u, c.omega, c.mode, c.destabilising) for c in cr]})
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """Print u_cr(β) across [0, 1] with every crossing, and the S-shaped parts
    (``python -m verification.references.dynamics``)."""
    import argparse
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--step", type=float, default=0.02, help="beta step (default 0.02)")
    parser.add_argument("--u-max", type=float, default=24.0)
    parser.add_argument("--no-s-shapes", action="store_true", help="skip locating the S-shaped parts")
    args = parser.parse_args(argv)
    u_beck, w_beck = beck_critical_load()
    print(f"beta = 0 (Beck): u_cr = {u_beck:.6f} (u^2 = {u_beck ** 2:.5f}), omega = {w_beck:.5f}")
    print("crossings: +u destabilising, -u restabilising; (w = omega there, m = branch from beam mode m)")
    betas = np.round(np.arange(args.step, 1.0 + 1e-9, args.step), 10)
    rows = stability_table(betas, u_max=args.u_max, n_modes=6, du=0.05, h0=0.2)
    for row in rows:
        cs = "  ".join(f"{'+' if d else '-'}{u:.5f}(w={w:.3f},m{k})" for u, w, k, d in row["crossings"])
        u_cr = "none" if row["u_cr"] is None else f"{row['u_cr']:.6f}"
        print(f"beta = {row['beta']:.3f}: u_cr = {u_cr}   crossings: {cs}")
    if args.no_s_shapes:
        return 0
    print("S-shaped parts (u_cr jumps by > 0.5 between grid points):")
    for ra, rb in zip(rows[:-1], rows[1:]):
        if ra["u_cr"] is None or rb["u_cr"] is None or rb["u_cr"] - ra["u_cr"] < 0.5:
            continue
        sh = locate_s_shape(ra["beta"], rb["beta"], u_cut=rb["u_cr"] + 0.3)
        if sh is None:
            print(f"  jump {ra['u_cr']:.3f} -> {rb['u_cr']:.3f} between beta = {ra['beta']:.3f} and "
                  f"{rb['beta']:.3f}: no multivalued beta found")
            continue
        print(f"  beta in [{sh.beta_low:.4f}, {sh.beta_high:.4f}]: three crossings; upper pair born at "
              f"u = {sh.u_low:.3f}, lower pair dies at u = {sh.u_high:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
