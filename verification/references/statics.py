"""Closed-form references of the static cases, and a second way to each.

Part 1 holds closed forms, each with its source; every number is computed here
(roots by a root finder, elliptic integrals and Bessel functions from
``scipy.special``), never typed in.  Part 2 reproduces each closed form a second,
independent way (ODE integration, shooting, spectral eigenvalues), so that a wrong
formula shows up as a disagreement; the tests (``tests/test_references.py``) and
the benchmark cases (:mod:`verification.cases.benchmark`) compare the two.

The elastic catenary's closed form lives in :mod:`solvers.catenary` (the solvers
use it for initial guesses); its second way, :func:`integrate_catenary`, is here.

Units are SI.  Loads are written non-dimensionally where the source does:
P L^2/EI, q L^3/EI, P/P_cr.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy import integrate, optimize, special

from solvers.catenary import CatenaryProfile

SUPPORTS = ("pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned")
ELASTICA_SUPPORTS = ("pinned-pinned", "clamped-free")

_EPS = np.finfo(float).eps


# =========================================================================== #
# Part 1. closed forms                                                        #
# =========================================================================== #
# --- Euler columns ----------------------------------------------------------- #
@functools.lru_cache(maxsize=None)
def tan_x_equals_x_root() -> float:
    """The first positive root of tan(x) = x (dimensionless), ~4.4934.

    Found by brentq on sin(x) - x cos(x), which has the same roots and no poles,
    on (pi, 3 pi/2): there it goes from pi > 0 to -1 < 0.
    """
    return optimize.brentq(lambda x: math.sin(x) - x * math.cos(x), math.pi, 1.5 * math.pi,
                           xtol=1e-15, rtol=4 * _EPS)


def critical_load_factor(support: str) -> float:
    """Euler's critical load P_cr L^2/EI (dimensionless) of a uniform column.

    Timoshenko & Gere, *Theory of Elastic Stability* (1961), section 2.1-2.3:
    pi^2 (pinned-pinned), pi^2/4 (clamped-free), 4 pi^2 (clamped-clamped) and
    x1^2 ~ 20.19 (clamped-pinned), x1 the first positive root of tan(x) = x.

    Parameters
    ----------
    support : str
        One of :data:`SUPPORTS` ("base-top": the first end named is s = 0).
    """
    factors = {
        "pinned-pinned": math.pi ** 2,
        "clamped-free": math.pi ** 2 / 4.0,
        "clamped-clamped": 4.0 * math.pi ** 2,
        "clamped-pinned": None,
    }
    if support not in factors:
        raise ValueError(f"support {support!r}: expected one of {SUPPORTS}")
    if support == "clamped-pinned":
        return tan_x_equals_x_root() ** 2
    return factors[support]


# --- the elastica ------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class ElasticaState:
    """The buckled (first-mode) elastica of a column under an end load P along its chord.

    Attributes
    ----------
    support : str
        "pinned-pinned" or "clamped-free".
    alpha : float
        End slope (pinned-pinned) or tip rotation (clamped-free) (rad), in (0, pi).
    k : float
        Elliptic modulus sin(alpha/2).
    load_ratio : float
        P/P_cr (>= 1), P_cr of :func:`critical_load_factor`.
    chord_ratio : float
        Pinned-pinned: chord/L (end-to-end distance); clamped-free: tip height/L
        (projection on the load line).  Negative past the loop configurations.
    deflection_ratio : float
        Pinned-pinned: mid-span deflection/L; clamped-free: tip lateral deflection/L.
    """

    support: str
    alpha: float
    k: float
    load_ratio: float
    chord_ratio: float
    deflection_ratio: float


def _check_elastica_support(support: str) -> None:
    if support not in ELASTICA_SUPPORTS:
        raise ValueError(f"elastica support {support!r}: expected one of {ELASTICA_SUPPORTS}")


def elastica_from_angle(alpha: float, support: str = "pinned-pinned") -> ElasticaState:
    """The elastica with end slope / tip rotation ``alpha`` (rad), in closed form.

    Timoshenko & Gere (1961), section 2.7; Love, *Treatise on the Mathematical
    Theory of Elasticity*, ch. XIX.  With k = sin(alpha/2) and the complete elliptic
    integrals K(k), E(k) (``scipy.special.ellipk``/``ellipe`` take m = k^2; K from
    ``ellipkm1(1 - m)`` to keep its precision as k -> 1):

    * P/P_cr = (2 K/pi)^2 for both supports (pinned-pinned: L = 2K/lambda,
      clamped-free: L = K/lambda, lambda^2 = P/EI);
    * pinned-pinned: chord/L = 2E/K - 1, mid-span deflection/L = k/K;
    * clamped-free: tip height/L = 2E/K - 1, tip lateral deflection/L = 2k/K.

    Parameters
    ----------
    alpha : float
        In (0, pi) (rad).
    support : str
        "pinned-pinned" or "clamped-free".
    """
    _check_elastica_support(support)
    if not 0.0 < alpha < math.pi:
        raise ValueError(f"alpha must lie in (0, pi) rad, got {alpha!r}")
    k = math.sin(alpha / 2.0)
    K = float(special.ellipkm1(math.cos(alpha / 2.0) ** 2))
    E = float(special.ellipe(k * k))
    deflection = k / K if support == "pinned-pinned" else 2.0 * k / K
    return ElasticaState(support=support, alpha=alpha, k=k, load_ratio=(2.0 * K / math.pi) ** 2,
                         chord_ratio=2.0 * E / K - 1.0, deflection_ratio=deflection)


#: Closest approach of alpha to pi in the inversion: K(k) ~ log(4/cos(alpha/2)),
#: so P/P_cr up to ~(2 log(8e12)/pi)^2 ~ 350 is reachable.
_ALPHA_MARGIN = 1e-12


def elastica_from_load(load_ratio: float, support: str = "pinned-pinned") -> ElasticaState:
    """The elastica at P/P_cr = ``load_ratio``: :func:`elastica_from_angle` inverted.

    (2K(k)/pi)^2 increases strictly from 1 (alpha -> 0) to infinity (alpha -> pi),
    so alpha is the unique root in (0, pi), found by brentq.

    Parameters
    ----------
    load_ratio : float
        P/P_cr > 1.
    support : str
        "pinned-pinned" or "clamped-free".
    """
    _check_elastica_support(support)
    top = elastica_from_angle(math.pi - _ALPHA_MARGIN, support).load_ratio
    if not 1.0 < load_ratio < top:
        raise ValueError(f"load_ratio P/P_cr must lie in (1, {top:.4g}), got {load_ratio!r}")
    target = math.sqrt(load_ratio)

    def excess(alpha):
        return math.sqrt(elastica_from_angle(alpha, support).load_ratio) - target

    alpha = optimize.brentq(excess, _ALPHA_MARGIN, math.pi - _ALPHA_MARGIN, xtol=1e-15, rtol=4 * _EPS)
    return elastica_from_angle(alpha, support)


# --- the elastica's shape and the ends meeting ------------------------------ #
@functools.lru_cache(maxsize=None)
def ends_meet_load_ratio() -> float:
    """P/P_cr at which the ends of the pinned-pinned elastica meet (chord 0).

    chord/L = 2E(k)/K(k) - 1 (:func:`elastica_from_angle`) vanishes where
    2E = K; P/P_cr = (2K/pi)^2 there (~2.183; alpha ~ 130.7 deg).  With the roller
    at the top the horizontal end reaction has no lever arm when the ends meet, so J
    is singular there and its determinant changes sign: a bifurcation of this
    boundary-value problem that continuation must find on the post-buckled branch.
    brentq on k in (0.5, 0.99): 2E - K goes from +1.35 to -1.6 there.
    """
    k = optimize.brentq(lambda k: 2.0 * special.ellipe(k * k) - special.ellipk(k * k), 0.5, 0.99,
                        xtol=1e-15, rtol=4 * _EPS)
    return (2.0 * special.ellipk(k * k) / math.pi) ** 2


def elastica_shape_pinned(s: np.ndarray, load_ratio: float, length: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form shape of the pinned-pinned elastica at P/P_cr = ``load_ratio``.

    Returns
    -------
    lateral, along : ndarray (M,)
        Deflection (2k/lam) cn(u) and the coordinate along the load line
        [(2E - K) - (2E(am u) - u)]/lam, u = K - lam s, lam = 2K/L, k = sin(alpha/2).
    """
    state = elastica_from_load(load_ratio, "pinned-pinned")
    m = state.k ** 2
    K, E = special.ellipk(m), special.ellipe(m)
    lam = 2.0 * K / length
    u = K - lam * np.asarray(s, dtype=float)
    _, cn, _, ph = special.ellipj(u, m)
    lateral = 2.0 * state.k / lam * cn
    along = ((2.0 * E - K) - (2.0 * incomplete_e(ph, m) - u)) / lam
    return lateral, along


def incomplete_e(phi: np.ndarray, m: float) -> np.ndarray:
    """E(phi | m) = int_0^phi sqrt(1 - m sin^2 t) dt by adaptive quadrature (to ~1e-13).

    Not ``scipy.special.ellipeinc``: on scipy 1.17.1 it returned -1.1768 for
    E(-0.98404769 | 0.0197283) (the quadrature, and the same call with the
    argument's sign flipped, give -0.98146), which broke this check.
    """
    f = lambda t: math.sqrt(1.0 - m * math.sin(t) ** 2)  # noqa: E731
    return np.array([integrate.quad(f, 0.0, float(p), epsabs=1e-14, epsrel=1e-13)[0]
                     for p in np.atleast_1d(phi)]).reshape(np.shape(phi))


def elastica_shape(s: np.ndarray, load_ratio: float, support: str,
                   length: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form shape of the elastica on ``support``: (lateral deflection, coordinate along the load).

    The clamped-free column of length L is the upper half of the pinned-pinned one
    of length 2L at the same P/P_cr (its P_cr = pi^2 EI/(2L)^2): the clamp is that
    column's mid-span (vertical tangent), the free end its pinned end (no moment).
    Both are measured from the column's base (s = 0); the lateral deflection is >= 0.
    """
    s = np.asarray(s, dtype=float)
    if support == "pinned-pinned":
        lateral, along = elastica_shape_pinned(s, load_ratio, length)
        return np.abs(lateral), along
    if support == "clamped-free":
        lateral, along = elastica_shape_pinned(length + s, load_ratio, 2.0 * length)
        mid_lat, mid_along = elastica_shape_pinned(np.array([length]), load_ratio, 2.0 * length)
        return mid_lat[0] - lateral, along - mid_along[0]
    raise ValueError(f"support {support!r}: expected one of {ELASTICA_SUPPORTS}")


# --- heavy column ------------------------------------------------------------- #
@functools.lru_cache(maxsize=None)
def bessel_j_minus_third_first_zero() -> float:
    """First positive zero of J_{-1/3} (dimensionless), ~1.866.

    J_{-1/3}(z) ~ z^{-1/3} -> +infinity as z -> 0+; the first sign change on a
    grid of step 0.01 (well below the spacing ~pi of the zeros) brackets the root,
    which brentq refines.
    """
    def j(z):
        return float(special.jv(-1.0 / 3.0, z))

    grid = np.arange(0.01, 10.0, 0.01)
    values = special.jv(-1.0 / 3.0, grid)
    first = int(np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))[0])
    return optimize.brentq(j, grid[first], grid[first + 1], xtol=1e-15, rtol=4 * _EPS)


def heavy_column_critical_load() -> float:
    """q L^3/EI (dimensionless) at which a column buckles under its own weight, ~7.837.

    Greenhill, Proc. Cambridge Phil. Soc. 4 (1881); Timoshenko & Gere (1961),
    section 2.10.  The column is clamped at the base and free at the top, with
    weight q per length; the slope theta = y' obeys EI theta'' + q (L - s) theta = 0,
    theta(0) = 0, theta'(L) = 0, solved by sqrt(1 - s/L) J_{-1/3}((2/3) sqrt(q L^3/EI)
    (1 - s/L)^{3/2}), so the first buckling load is the first zero z1 of J_{-1/3}:
    q L^3/EI = (3 z1/2)^2.
    """
    return (1.5 * bessel_j_minus_third_first_zero()) ** 2


# --- Greenhill's twisted rod -------------------------------------------------- #
GREENHILL_TORQUE_MODEL = (
    "ball-jointed ends on the fixed axis e_z; each end applies the thrust P along -e_z "
    "and a couple M of fixed direction e_z (Greenhill's 'axial' end torque); the twisting "
    "moment is M to first order")


def greenhill_critical_thrust(M: float, B: float, L: float) -> float:
    """Critical thrust P (N) of a pinned rod of length L under axial torque M (N m).

    Greenhill, Proc. Inst. Mech. Eng. (1883); Love, *Treatise*, ch. XVIII-XIX;
    Timoshenko & Gere (1961), section 2.19:

        P/B + M^2/(4 B^2) = pi^2/L^2.

    End-torque model: ball-jointed ends on the fixed axis e_z, each applying the
    thrust P along the axis and a couple M of *fixed* direction e_z (Greenhill's
    "axial" torque).  Linearised, with the deflection u = x + i y, the moment
    balance B t x t' + M t = M e_z - (r(L) - r) x P e_z gives
    B u'' - i M u' + P u = 0, u(0) = u(L) = 0, whence the formula.  The bending
    moment at the ends is then not zero but the transverse part -M u' of the axial
    couple; other end-torque models (semi-tangential, quasi-tangential: Ziegler,
    *Principles of Structural Stability*, 1968) give other critical values.

    Parameters
    ----------
    M : float
        Axial torque (N m).
    B : float
        Bending stiffness EI (N m^2), > 0.
    L : float
        Length (m), > 0.

    Returns
    -------
    float
        P (N); negative when the torque alone buckles the rod (a tension -P is
        then needed to keep it straight).
    """
    return B * (math.pi ** 2 / L ** 2 - M ** 2 / (4.0 * B ** 2))


def greenhill_critical_torque(P: float, B: float, L: float) -> float:
    """Critical axial torque M (N m) of a pinned rod under thrust P (N): 2 B sqrt(pi^2/L^2 - P/B).

    :func:`greenhill_critical_thrust` solved for M >= 0 (same end-torque model);
    P may be negative (a tension).  Raises ValueError for P >= pi^2 B/L^2 (Euler's
    load: the rod buckles without torque).
    """
    radicand = math.pi ** 2 / L ** 2 - P / B
    if not radicand > 0.0:
        raise ValueError(f"thrust P = {P:.6g} N is at or above Euler's load pi^2 B/L^2 = "
                         f"{math.pi ** 2 * B / L ** 2:.6g} N: no torque is needed to buckle")
    return 2.0 * B * math.sqrt(radicand)


def long_rod_critical_torque(T: float, B: float) -> float:
    """Torque (N m) above which a long rod under tension T (N) buckles: 2 sqrt(B T).

    Greenhill's formula with P = -T as L -> infinity (Love, *Treatise*, ch. XIX;
    REFERENCES.md): a twisted rod under tension stays straight while M^2 < 4 B T,
    whatever its length.
    """
    if T < 0.0:
        raise ValueError(f"T must be a tension (>= 0 N), got {T!r}")
    return 2.0 * math.sqrt(B * T)


def twisted_rod_stays_straight(M: float, B: float, T: float) -> bool:
    """The long-rod criterion M^2 < 4 B T (M in N m, B in N m^2, T in N)."""
    return M ** 2 < 4.0 * B * T


# =========================================================================== #
# Part 2. the second way                                                      #
# =========================================================================== #
# --- catenary: the extensible cable equations ----------------------------------- #
def cable_equations(s, state, w: float, EA: float):
    """d/ds of (T, phi, x, y) for an extensible cable with no bending stiffness.

    From the balance of a cable element under its weight w per unstretched length,
    d(T cos phi)/ds = 0 and d(T sin phi)/ds = w, whence

        dT/ds = w sin(phi),   dphi/ds = w cos(phi)/T,
        dx/ds = (1 + T/EA) cos(phi),   dy/ds = (1 + T/EA) sin(phi).

    Parameters
    ----------
    s : float
        Unstretched arc length (m).
    state : array_like, shape (4,)
        (T [N], phi [rad], x [m], y [m]).
    """
    T, phi, _, _ = state
    stretch = 1.0 + T / EA
    return [w * math.sin(phi), w * math.cos(phi) / T, stretch * math.cos(phi), stretch * math.sin(phi)]


def integrate_catenary(s, T0: float, phi0: float, w: float, EA: float,
                       x0: float = 0.0, y0: float = 0.0) -> CatenaryProfile:
    """Integrate :func:`cable_equations` from s = 0 with ``solve_ivp`` (DOP853).

    Tolerances rtol = 1e-12 and atol = 1e-12 times the scale of each state (T0 for
    T, 1 rad for phi, the arc length for x, y): near the double-precision limit of
    an 8th-order method over a few hundred steps.

    Parameters
    ----------
    s : array_like, shape (M,)
        Increasing unstretched arc lengths >= 0 (m) at which to report.
    T0, phi0 : float
        Tension (N, > 0) and angle above the horizontal (rad) at s = 0.
    w, EA : float
        Weight per unstretched length (N/m) and extensional rigidity (N).
    x0, y0 : float
        Position at s = 0 (m).

    Returns
    -------
    CatenaryProfile
        Arrays of shape (M,).
    """
    s = np.asarray(s, dtype=float)
    length = float(s[-1])
    scale = np.array([T0, 1.0, max(length, 1.0), max(length, 1.0)])
    sol = integrate.solve_ivp(cable_equations, (0.0, length), [T0, phi0, x0, y0], method="DOP853",
                              t_eval=s, rtol=1e-12, atol=1e-12 * scale, args=(w, EA))
    if not sol.success:
        raise RuntimeError(f"cable integration failed: {sol.message}")
    T, phi, x, y = sol.y
    return CatenaryProfile(s=s, x=x, y=y, T=T, phi=phi)


# --- elastica: shooting the pendulum equation ------------------------------------- #
_SHOOT_RTOL = 1e-12
_SHOOT_ATOL = 1e-13


def _elastica_rhs(s, state, lam2):
    """(theta, theta', x, y)' for theta'' + lambda^2 sin(theta) = 0 and the position."""
    theta, dtheta, _, _ = state
    return [dtheta, -lam2 * math.sin(theta), math.cos(theta), math.sin(theta)]


def _shoot(alpha, lam2, s_eval):
    sol = integrate.solve_ivp(_elastica_rhs, (0.0, s_eval[-1]), [alpha, 0.0, 0.0, 0.0], method="DOP853",
                              t_eval=s_eval, rtol=_SHOOT_RTOL, atol=_SHOOT_ATOL, args=(lam2,))
    if not sol.success:
        raise RuntimeError(f"elastica shooting failed: {sol.message}")
    return sol.y


def shoot_elastica(load_ratio: float, support: str = "pinned-pinned") -> ElasticaState:
    """The elastica at P/P_cr by shooting theta'' + (P/EI) sin(theta) = 0 (no elliptic integrals).

    Non-dimensional: L = 1, EI = 1, so P/EI = lambda^2 = load_ratio * P_cr L^2/EI.
    theta is the tangent angle from the load line, (x, y) the position along and
    across it.

    * pinned-pinned: start at s = 0 with theta = alpha, theta' = 0 (no moment at a
      pin) and find alpha with theta'(1) = 0, i.e. zero moment, equivalently y(1) = 0,
      at the far pin (EI theta' = -P y).  For P/P_cr in (1, 4) theta'(1) > 0 for
      small alpha (theta ~ alpha cos(lambda s), lambda in (pi, 2 pi)) and < 0 as
      alpha -> pi (the half period 2K/lambda grows without bound): one first-mode root.
    * clamped-free: start at the free tip (arc length from the tip) with theta =
      alpha, theta' = 0 and find alpha with theta = 0 at the clamp, 1 away; signs as
      above for P/P_cr in (1, 9).

    brentq on alpha (xtol 1e-14); the chord, deflection and tip height are the
    integrated x, y.

    Parameters
    ----------
    load_ratio : float
        P/P_cr, in (1, 4) for pinned-pinned, (1, 9) for clamped-free.
    support : str
        "pinned-pinned" or "clamped-free".
    """
    _check_elastica_support(support)
    upper = 4.0 if support == "pinned-pinned" else 9.0
    if not 1.0 < load_ratio < upper:
        raise ValueError(f"shooting needs P/P_cr in (1, {upper:g}) for {support}, got {load_ratio!r}")
    lam2 = load_ratio * critical_load_factor(support)
    if support == "pinned-pinned":
        s_eval = np.array([0.5, 1.0])

        def miss(alpha):
            return _shoot(alpha, lam2, s_eval)[1, -1]  # theta'(1)
    else:
        s_eval = np.array([1.0])

        def miss(alpha):
            return _shoot(alpha, lam2, s_eval)[0, -1]  # theta at the clamp

    # The far end of the bracket: alpha within 1e-6 of pi already has a half period
    # of ~2 log(8e6)/lambda > 1 for every admitted load ratio.
    alpha = optimize.brentq(miss, 1e-6, math.pi - 1e-6, xtol=1e-14, rtol=4 * _EPS)
    theta, _, x, y = _shoot(alpha, lam2, s_eval)
    if support == "pinned-pinned":
        chord, deflection = x[-1], y[0]  # y at mid-span, s = 1/2
    else:
        chord, deflection = x[-1], y[-1]  # tip height and lateral deflection
    return ElasticaState(support=support, alpha=float(alpha), k=math.sin(alpha / 2.0),
                         load_ratio=load_ratio, chord_ratio=float(chord),
                         deflection_ratio=float(abs(deflection)))


# --- Euler columns: shooting the fourth-order equation ----------------------------- #
#: Boundary conditions as rows acting on (y, y', y'', y''') at P L^2/EI = lam2:
#: pinned y = y'' = 0; clamped y = y' = 0; free: no moment y'' = 0 and no transverse
#: force EI y''' + P y' = 0 (the load keeps its direction).
def _end_conditions(kind: str, lam2: float) -> np.ndarray:
    rows = {
        "pinned": [[1, 0, 0, 0], [0, 0, 1, 0]],
        "clamped": [[1, 0, 0, 0], [0, 1, 0, 0]],
        "free": [[0, 0, 1, 0], [0, lam2, 0, 1]],
    }
    return np.array(rows[kind], dtype=float)


def _column_rhs(s, state, lam2):
    y, dy, d2y, d3y = state
    return [dy, d2y, d3y, -lam2 * d2y]  # EI y'''' + P y'' = 0


def column_determinant(lam2: float, support: str) -> float:
    """The 2x2 determinant of the far-end conditions of the solutions that satisfy the
    near-end ones, for EI y'''' + P y'' = 0 on [0, 1] with EI = 1, P = lam2.

    It vanishes exactly at the critical loads.  The two solutions come from
    ``solve_ivp`` (rtol 1e-12) started on a basis of the null space of the
    near-end conditions.
    """
    base, top = support.split("-")
    near = _end_conditions(base, lam2)
    basis = np.linalg.svd(near)[2][2:]  # two rows spanning the null space of ``near``
    ends = []
    for start in basis:
        sol = integrate.solve_ivp(_column_rhs, (0.0, 1.0), start, method="DOP853",
                                  rtol=1e-12, atol=1e-14, args=(lam2,))
        ends.append(sol.y[:, -1])
    return float(np.linalg.det(_end_conditions(top, lam2) @ np.array(ends).T))


def shoot_critical_load_factor(support: str) -> float:
    """P_cr L^2/EI by the first sign change of :func:`column_determinant` in lambda L.

    A scan in lambda L (step 0.5, well below the spacing ~pi of the eigenvalues)
    from 0.5 brackets the first root; brentq refines it (xtol 1e-13).
    """
    if support not in SUPPORTS:
        raise ValueError(f"support {support!r}: expected one of {SUPPORTS}")

    def det(lam):
        return column_determinant(lam * lam, support)

    grid = np.arange(0.5, 10.0, 0.5)
    values = [det(lam) for lam in grid]
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if fa * fb < 0.0:
            lam = optimize.brentq(det, a, b, xtol=1e-13, rtol=4 * _EPS)
            return lam * lam
    raise RuntimeError(f"no critical load found for {support} with lambda L < 10")


# --- spectral collocation ---------------------------------------------------------- #
def chebyshev_differentiation(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points x_j = cos(j pi/n), j = 0..n, and the differentiation matrix.

    Trefethen, *Spectral Methods in MATLAB* (2000), program ``cheb``.

    Returns
    -------
    x : numpy.ndarray, shape (n + 1,)
        From 1 down to -1.
    D : numpy.ndarray, shape (n + 1, n + 1)
        (D f)(x_i) = f'(x_i) for polynomials of degree <= n.
    """
    j = np.arange(n + 1)
    x = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    dX = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dX + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))  # negative-sum trick: exact derivative of constants
    return x, D


def heavy_column_chebyshev(n: int) -> float:
    """q L^3/EI of the heavy column from an (n + 1)-point Chebyshev discretisation.

    theta'' + beta (1 - xi) theta = 0 on xi = s/L in [0, 1], theta(0) = 0 (clamped
    base), theta'(1) = 0 (free top), beta = q L^3/EI: the slope form of
    (EI y'')'' + (q (L - s) y')' = 0 integrated once with zero shear at the top.
    The Dirichlet node is dropped, the Neumann row eliminates the top node, and
    beta is the smallest positive eigenvalue of -diag(1 - xi)^{-1} A on the
    interior nodes.  Converges spectrally (no Bessel function involved).
    """
    x, D = chebyshev_differentiation(n)
    xi = (1.0 - x) / 2.0  # xi_0 = 0 (base), xi_n = 1 (top)
    D1 = -2.0 * D  # d/dxi = (dx/dxi) d/dx
    D2 = D1 @ D1
    inner = slice(1, n)
    # theta_n from the Neumann row: D1[n, 1:n] . theta_inner + D1[n, n] theta_n = 0.
    top_from_inner = -D1[n, inner] / D1[n, n]
    A = D2[inner, inner] + np.outer(D2[inner, n], top_from_inner)
    weights = 1.0 - xi[inner]
    eig = np.linalg.eigvals(-A / weights[:, None])
    real = eig[(np.abs(eig.imag) < 1e-8 * np.abs(eig)) & (eig.real > 0.0)].real
    return float(real.min())


def greenhill_chebyshev(M: float, B: float, L: float, n: int = 40) -> float:
    """Critical thrust P (N) of the twisted pinned rod from a Chebyshev eigenproblem.

    The linearised equation of :func:`greenhill_critical_thrust` (same end-torque
    model), B u'' - i M u' + P u = 0 with u = x + i y, u(0) = u(L) = 0, is the
    eigenproblem (-B D^2 + i M D) u = P u on the interior nodes; the operator is
    Hermitian, so the eigenvalues are real, and the smallest is the critical
    thrust.  Uses no closed form.
    """
    x, D = chebyshev_differentiation(n)
    Ds = -(2.0 / L) * D  # s = L (1 - x)/2
    op = -B * (Ds @ Ds) + 1j * M * Ds
    eig = np.linalg.eigvals(op[1:n, 1:n])
    real = eig[np.abs(eig.imag) < 1e-6 * np.abs(eig).max()].real
    return float(real.min())
