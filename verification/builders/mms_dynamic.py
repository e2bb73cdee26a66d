"""Manufactured solutions (MMS) for the time-domain solver (:mod:`solvers.dynamics`), and their observed orders.

The dynamic problem is w_s = f(s, t, w; p) + A(s; p) w_t (II.112) for the 19
unknowns of II.115 (``dynamic3d``) or the 10 of the planar problem II.120
(``dynamic2d``).  As for the statics (:mod:`verification.builders.mms`), smooth
states w*(s, t) and spatially varying coefficients are chosen and the source

    q(s, t) = w*_s - f(s, w*; p(s)) - A(s; p(s)) w*_t

is derived SYMBOLICALLY from the derived first-order system (the ``rhs`` and
``A`` of ``derivation.first_order.preset(variant)``, by
:func:`verification.builders.mms.manufactured_source`) and lambdified once per
case, so that w* solves w_s = f + A w_t + q exactly.  The end conditions take
their values from w*(s, t) (:func:`solvers.dynamics.prescribed_state`, II.15);
the initial rates are w*_t(s, 0) and the initial state is the collocation
solution at t = 0 with those rates (:func:`initial_state`, II.16).

Two studies separate the two discretisations
---------------------------------------------
* ORDER IN TIME (cases ``dynamic2d-time``, ``dynamic3d-time``):
  w* = P(u) + R(u) sin(OMEGA t + phase), u = s/L, with P and R cubic (the cubic
  Taylor polynomials of the static cases' states and of a motion profile).
  Lobatto IIIA with K = 3 stages (order 4) has a collocation polynomial of
  degree K = 3 on every interval (:mod:`solvers.collocation`), so it
  reproduces w* exactly in s, and the error at t_end is the generalised-alpha
  time error alone: fixed steps halved four times, observed order -> 2
  (Jansen, Whiting & Hulbert 2000).
* ORDER IN SPACE (cases ``dynamic2d-space``, ``dynamic3d-space``):
  w* = a(s) + OMEGA t b(s), a the static cases' states, b smooth: not
  polynomial in s, linear in t.  With the exact initial rates the update
  rules reproduce a linear motion exactly (V_n = b, W_n = w*(t_n) at every
  step: :func:`linear_motion_error` checks it on a solution both linear in t
  and in the collocation space), so the error is the collocation error
  alone: uniform meshes halved four times, observed order at the mesh points
  -> 2K - 2 (4 and 6).

Why the initial state is the collocation solution at t = 0
----------------------------------------------------------
The exact values w*(s, 0) at the collocation points are not a state of the
discrete problem: between mesh points the collocation solution differs from
w* by O(h^(K+1)) (the stage order).  Started from them, the differential states
(the columns of A: T, the Omega, the velocities) carry that mismatch into a
transient of the same size, which at order 6 (K = 4: h^5) swamps the h^6 error
at the mesh points (measured on the space studies' 1..16 intervals: observed
orders 5.1, 4.9, 6.4, 5.4 in 2-D, and up to 40x larger errors, against 6.0 and
the errors of the registered records from the collocation solution).
The initial state of II.16 for a run is the discrete static (or, here,
collocated) solution, so the studies start from the collocation solution at
t = 0 with the exact rates: for the time studies it is w* itself (to Newton's
tolerance), w* being in the collocation space.

Boundary conditions (:data:`BC_SETS`)
-------------------------------------
The static BC sets of the same names with the six velocities (the kinematic
conditions of II.15, II.119) at the end where positions and angles are given:
``clamped-loaded`` fixes positions, s*, angles and velocities at a, forces and
moments at b; ``loaded-clamped`` the reverse.  The time studies use the first,
the space studies the second.

Parameters: two regimes, each asymptotic for its study
------------------------------------------------------
Second order in time is an asymptotic statement: it holds once dt omega < 1
for every mode the run excites, up to omega_max, the largest frequency of the
semi-discrete system (:func:`highest_frequency`: the generalised eigenvalues
of its linearisation about w*).  For a steel riser (the static cases' EA ~ 5e8
N, EI ~ 1e8 N m^2, with m = 400 kg/m) omega_max is 340 rad/s on two intervals
and 1400 rad/s on four (measured): four halvings from dt = 1/340 s would take
~1e4 steps, and with larger steps the convergence is pre-asymptotic (dt omega
~ 1: neither resolved nor damped).  The time studies use a soft riser, a hose
(:data:`SOFT_RIGIDITY_SCALE`), whose omega_max on the study's two intervals is
4.8 rad/s: dt omega_max = 0.6 at the coarsest step.

The collocation order in s is asymptotic once h resolves the bending length
sqrt(EI/T): for the hose (EI ~ 1e3 N m^2, T ~ 6e4 N) it is 0.14 m, and on
4..64 intervals of a 100 m section the observed order 4 wanders between -0.04
and 4.2 (measured).  The space studies keep the static cases' rigidities
(sqrt(EI/T) ~ 40 m); as the time integration is exact there, omega_max does not
enter them.

The registered studies are in :mod:`verification.cases.mms_dynamic`.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable, Sequence

import numpy as np
import sympy as sp

from derivation import symbols as S
from derivation.first_order import preset
from generated import load as load_generated
from solvers.collocation import StaticStatus, newton
from solvers.dynamics import DynamicProblem, StepDiscretization, integrate, prescribed_state
from solvers.problem import Segment

from . import mms
from .mms import LENGTH, observed_orders, s, u

t = S.t

#: The velocities of II.115 (the kinematic end conditions of II.15, II.119).
VELOCITIES = ("v_zeta", "v_xi", "v_eta", "omega_zeta", "omega_xi", "omega_eta")
#: The end whose positions and angles the static BC set fixes: there the velocities are given too.
KINEMATIC_END = {"clamped-loaded": "a", "loaded-clamped": "b"}
BC_SETS = {name: {end: mms.BC_SETS[name][end] + (VELOCITIES if end == kinematic else ())
                  for end in ("a", "b")}
           for name, kinematic in KINEMATIC_END.items()}

#: Circular frequency of the manufactured motion (rad/s): a period of ~3 s, in the
#: range of wave-induced riser motions.
OMEGA = 2.0

#: The manufactured cases: name -> (variant, study).
CASES = {f"{variant}-{study}": (variant, study) for variant in ("dynamic2d", "dynamic3d")
         for study in ("time", "space")}
#: The BC set of each study (see the module docstring).
STUDY_BC_SET = {"time": "clamped-loaded", "space": "loaded-clamped"}

# ---- the time studies -------------------------------------------------------
#: Collocation order of the time studies: K = 3, exact for the cubic w* (degree <= K).
TIME_ORDER = 4
#: Uniform intervals of the time studies: two, the fewest with an interior mesh point
#: (w* is reproduced exactly in s on any mesh).  The fastest mode of the semi-discrete
#: system is an axial one whose frequency grows as 1/h^2, not 1/h: the phase of the
#: Lobatto IIIA transfer over an interval, R(i theta) with R the (K-1, K-1) Pade
#: approximant of exp, tends to 2 pi as theta -> infinity, so every mesh carries an
#: axial mode with theta ~ n (n intervals), omega ~ n sqrt(EA/m) / h (measured 4.8, 19,
#: 77 rad/s on 2, 4, 8 intervals of the 2-D hose).  The start excites it at O(dt^2)
#: and, resolved, it rings: at dt = 1/32 s the error on 4 intervals is 11x that on 2
#: (measured), so more intervals would need more and smaller steps to be as clean.
TIME_INTERVALS = 2
#: End time (s): OMEGA t_end = 2 rad, a third of a period of the motion.
TIME_END = 1.0
#: Fixed steps per run, t_end / dt: dt = 1/8 .. 1/128 s.  At the coarsest
#: dt omega_max = 0.6 (< 1: every mode of the semi-discrete system resolved) and
#: OMEGA dt = 0.25, so the O(dt^3) remainder is small from the start (measured:
#: successive orders agree to 0.005 from the second pair on); the finest error,
#: ~1e-4, is six decades above Newton's tolerance (1e-10, solvers.dynamics.driver).
TIME_STEPS = (8, 16, 32, 64, 128)
#: Spectral radii of the time studies: the default 0.5 and the lighter dissipation 0.8.
#: (rho_inf = 0 converges too, but from below: 1.87, 1.93, 1.97, 1.98 on the 2-D hose
#: (measured), still pre-asymptotic over these steps; rho_inf = 1 gives 2.00 on these
#: two intervals, where every mode is resolved, but rings undamped wherever
#: dt omega_max > 1 -- the known weakness of the non-dissipative scheme.)
TIME_RHO = (0.5, 0.8)

# ---- the space studies ------------------------------------------------------
#: Uniform intervals per collocation order: the finest error is ~1e-6 (order 4) and
#: ~2e-9 (order 6), >= 20x above Newton's 1e-10 (a shift of the fitted order by
#: <= log2(1 + 1/20) = 0.07, in practice far less: Newton stops on its predicted
#: error), and the successive orders agree to 0.04 on the finest pairs (measured).
SPACE_LEVELS = {4: (2, 4, 8, 16, 32), 6: (1, 2, 4, 8, 16)}
#: End time (s) and steps of the space studies: exact in time, so a few steps
#: (rho_inf 0.5) carry the spatial error through a fifth of a period.
SPACE_END = 0.5
SPACE_STEPS = 5
SPACE_RHO = 0.5


# --------------------------------------------------------------------------- #
# manufactured states and coefficients                                        #
# --------------------------------------------------------------------------- #
def velocity_states() -> dict[str, sp.Expr]:
    """The velocities of II.115 (m/s, rad/s): smooth, of the size of wave-induced motions."""
    return {
        "v_zeta": 0.3 * (1 + 0.5 * sp.sin(1.3 * u + 0.2)),
        "v_xi": 0.2 * sp.cos(1.7 * u + 0.5),
        "v_eta": -0.15 * (1 + 0.6 * sp.sin(1.1 * u + 0.4)),
        "omega_zeta": 0.01 * sp.sin(1.5 * u + 0.1),
        "omega_xi": 0.012 * (0.3 + sp.cos(1.2 * u + 0.8)),
        "omega_eta": 0.008 * (0.5 + sp.sin(2.1 * u + 0.3)),
    }


def base_states() -> dict[str, sp.Expr]:
    """a(s): the static cases' states (:func:`verification.builders.mms.states_3d`) and the velocities."""
    return {**mms.states_3d(), **velocity_states()}


#: Amplitude of the time-dependent part of each state (its SI unit): ~10 % of the
#: state's size.  In 3-D all three Euler angles move, theta within [0.44, 0.79] rad
#: (measured over both studies), far from +-pi/2; the twist Omega_zeta is 0.005-0.015 rad/m.
AMPLITUDE = {
    "T": 5.0e3, "Q_xi": 300.0, "Q_eta": 200.0,
    "Omega_zeta": 1.0e-3, "Omega_xi": 1.2e-3, "Omega_eta": 1.5e-3,
    "phi": 0.1, "theta": 0.1, "psi": 0.1,
    "x": 5.0, "y": 4.0, "z": 3.0,
    "v_zeta": 0.05, "v_xi": 0.04, "v_eta": 0.03,
    "omega_zeta": 1.0e-3, "omega_xi": 1.2e-3, "omega_eta": 0.8e-3,
    "s_star": 0.05,
}


def motion_profile(name: str) -> sp.Expr:
    """b(u) of a state: smooth, O(1), a different shape per row of II.115."""
    i = S.STATE_NAMES_3D.index(name)
    return sp.cos((1.1 + 0.07 * i) * u + 0.35 * i) + 0.3 * u


def cubic_part(expr: sp.Expr) -> sp.Expr:
    """The cubic Taylor polynomial of expr(s) about s = L/2: in the order-4 collocation space."""
    mid = LENGTH / 2
    terms, derivative = [], expr
    for k in range(4):
        terms.append(derivative.subs(s, mid) / math.factorial(k) * (s - mid) ** k)
        derivative = sp.diff(derivative, s)
    return sp.Add(*terms)


def time_states(variant: str) -> dict[str, sp.Expr]:
    """w* = P(u) + R(u) sin(OMEGA t + phase): cubic in s, periodic in t (the time studies)."""
    base = base_states()
    return {name: cubic_part(base[name]) + AMPLITUDE[name] * cubic_part(motion_profile(name))
            * sp.sin(OMEGA * t + 0.4 * S.STATE_NAMES_3D.index(name) + 0.2)
            for name in preset(variant).state_names}


def space_states(variant: str) -> dict[str, sp.Expr]:
    """w* = a(s) + OMEGA t b(s): non-polynomial in s, linear in t (the space studies)."""
    base = base_states()
    return {name: base[name] + AMPLITUDE[name] * motion_profile(name) * OMEGA * t
            for name in preset(variant).state_names}


def linear_states(variant: str) -> dict[str, sp.Expr]:
    """w* = P(u) + OMEGA t R(u), P, R cubic: exact both in s (order 4) and in time."""
    return {name: cubic_part(expr) for name, expr in space_states(variant).items()}


#: Rigidity scale (EA, EI_xi, EI_eta, GI_p) of the hose of the time studies against the
#: static cases' profiles: EA ~ 1e5 N, EI ~ 1e3 N m^2, GI_p ~ 9e2 N m^2 put omega_max on
#: TIME_INTERVALS intervals at 4.8 rad/s (dt omega_max = 0.6 at the coarsest TIME_STEPS),
#: the effective rigidities EI - c^2 Ji (II.110, II.111) stay >= 0.87 of EI.
SOFT_RIGIDITY_SCALE = {"EA": 2.0e-4, "EI_eta": 1.25e-5, "EI_xi": 1.25e-5, "GI_p": 1.25e-5}


def inertia() -> dict[str, sp.Expr]:
    """What the static variants do not have (SI, per unit length): the mass with added mass
    m (kg/m), the rotary inertias J (kg m), the internal flow's area A_i (m^2) and density
    rho_i (kg/m^3); the flow speed c ~ 3 m/s is the static cases' c(s)."""
    return {"m": 400.0 * (1 + 0.1 * sp.cos(u)), "J_eta": 20.0 * (1 + 0.1 * sp.sin(u)),
            "J_xi": 22.0 * (1 + 0.1 * sp.cos(u)), "J_zeta": 40.0 + 0 * u, "A_i": 0.03 + 0 * u,
            "rho_i": 850.0 + 0 * u}


def dynamic_params(variant: str, rigidity_scale: dict[str, float] | None = None) -> dict[str, sp.Expr]:
    """The static cases' coefficients (:func:`verification.builders.mms.params_3d`: EA(s),
    EI(s), GI_p(s), loads, internal flow), the rigidities times ``rigidity_scale``, the
    :func:`inertia` added, EI_s = dEI/ds consistent."""
    params = mms.params_3d()
    for name, factor in (rigidity_scale or {}).items():
        params[name] = factor * params[name]
    params.update(inertia())
    return mms.with_rigidity_gradients(params, preset(variant).param_names)


# --------------------------------------------------------------------------- #
# a manufactured case                                                         #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class DynamicManufacturedCase:
    """A manufactured solution w*(s, t) of a dynamic variant on [0, L].

    Attributes
    ----------
    name, variant : str
    exact, rate, source : callable (s (M,), t) -> (N, M)
        w*, w*_t and the source q (each lambdified once).
    params : dict
        Segment parameters: name -> float or s (M,) -> (M,).
    end_value : dict
        (end, state) -> callable t -> w*(end, t): the values of the end conditions.
    state_scale : ndarray (N,)
        max |w*| over [0, L] x [0, t_scale]: the yardstick of the relative error.
    """

    name: str
    variant: str
    exact: Callable[[np.ndarray, float], np.ndarray]
    rate: Callable[[np.ndarray, float], np.ndarray]
    source: Callable[[np.ndarray, float], np.ndarray]
    params: dict
    end_value: dict
    state_scale: np.ndarray

    @property
    def module(self):
        return load_generated(self.variant)

    def problem(self, bc_set: str) -> DynamicProblem:
        """The DynamicProblem with the source q and the end conditions of ``bc_set`` from w*."""
        module = self.module
        bcs = [prescribed_state(module, end, name, self.end_value[end, name])
               for end in ("a", "b") for name in BC_SETS[bc_set][end] if name in module.STATES]
        return DynamicProblem(module, [Segment(0.0, LENGTH, self.params, name=self.name)], bcs,
                              source=self.source)

    def error(self, result, points: str = "all") -> float:
        """Largest relative error max |W - w*(t_reached)| / state_scale of a DynamicResult at
        its collocation points (``"all"``) or at the mesh points (``"mesh"``)."""
        idx = result.discretisation.mesh_point_indices if points == "mesh" else slice(None)
        w = result.final[0][:, idx]
        return float(np.max(np.abs(w - self.exact(result.s[idx], result.t_reached)) / self.state_scale[:, None]))


def build_case(name: str, variant: str, states: dict[str, sp.Expr], params: dict[str, sp.Expr],
               t_scale: float) -> DynamicManufacturedCase:
    """The numeric case of w* = ``states`` (in s, t) with ``params`` (in s): the source derived
    symbolically (:func:`verification.builders.mms.manufactured_source`), lambdified once."""
    names = preset(variant).state_names
    exprs = [states[k] for k in names]
    q = mms.manufactured_source(variant, states, params)
    exact = mms.vector_function(exprs, (s, t))
    ends = {(end, k): sp.lambdify(t, expr.subs(s, s_end), modules="math")
            for end, s_end in (("a", 0.0), ("b", LENGTH)) for k, expr in zip(names, exprs)}
    sample = np.linspace(0.0, LENGTH, 101)
    scale = np.max([np.abs(exact(sample, tau)).max(axis=1) for tau in np.linspace(0.0, t_scale, 21)], axis=0)
    return DynamicManufacturedCase(
        name, variant, exact, mms.vector_function([sp.diff(e, t) for e in exprs], (s, t)),
        mms.vector_function(q, (s, t)), {k: mms.param_value(v) for k, v in params.items()}, ends, scale)


@functools.lru_cache(maxsize=None)
def case(name: str) -> DynamicManufacturedCase:
    """The manufactured case ``name`` of :data:`CASES` (cached)."""
    if name not in CASES:
        raise KeyError(f"unknown dynamic manufactured case {name!r}; expected one of {sorted(CASES)}")
    variant, study = CASES[name]
    if study == "time":
        return build_case(name, variant, time_states(variant), dynamic_params(variant, SOFT_RIGIDITY_SCALE),
                          TIME_END)
    return build_case(name, variant, space_states(variant), dynamic_params(variant), SPACE_END)


# --------------------------------------------------------------------------- #
# runs                                                                        #
# --------------------------------------------------------------------------- #
def initial_state(mms_case: DynamicManufacturedCase, problem: DynamicProblem, mesh, order: int) -> np.ndarray:
    """W0 (N, P): the collocation solution at t = 0 with the exact rates w*_t(s, 0) (II.16;
    see the module docstring), from w* by the statics' Newton on the step equations with
    kappa = 0 (the rates fixed).

    Raises
    ------
    RuntimeError
        If Newton does not converge.
    """
    disc = StepDiscretization(problem, mesh, order)
    w_exact = mms_case.exact(disc.s, 0.0)
    disc.set_step(0.0, 0.0, w_exact, mms_case.rate(disc.s, 0.0))
    outcome = newton(disc, disc.pack(w_exact), xtol=1e-12, max_iter=20)
    if outcome.status != StaticStatus.CONVERGED:
        raise RuntimeError(f"{mms_case.name}: the initial collocation solve failed: {outcome.message}")
    return disc.unpack(outcome.U)


def run(mms_case: DynamicManufacturedCase, bc_set: str, mesh, order: int, t_end: float, steps: int,
        rho_inf: float):
    """integrate the case from :func:`initial_state` with ``steps`` fixed steps to t_end.

    Raises
    ------
    RuntimeError
        If the run stops before t_end (its message in the error).
    """
    problem = mms_case.problem(bc_set)
    w0 = initial_state(mms_case, problem, mesh, order)
    result = integrate(problem, mesh, w0, t_end, v0=lambda x: mms_case.rate(x, 0.0), order=order,
                       rho_inf=rho_inf, dt=t_end / steps, adaptive=False)
    if not result.success:
        raise RuntimeError(f"{mms_case.name}/{bc_set}/order {order}/{steps} steps: {result.message}")
    return result


def highest_frequency(mms_case: DynamicManufacturedCase, bc_set: str, mesh, order: int, time: float = 0.0
                      ) -> float:
    """omega_max (rad/s): the largest |lambda| of the semi-discrete system linearised about w*.

    The collocation residual R(W, V) of one step is affine in the rates; its Jacobians
    J_W (kappa = 0) and J_W + J_V (kappa = 1, :meth:`StepDiscretization.set_step`) give
    the modes W ~ exp(lambda t) of J_W dW + J_V dV = 0 as the finite generalised
    eigenvalues of (J_W, -J_V) (the algebraic rows give the infinite ones).  Rows and
    columns are scaled by their sizes and the state scales first.
    """
    import scipy.linalg

    disc = StepDiscretization(mms_case.problem(bc_set), mesh, order)
    w, v = mms_case.exact(disc.s, time), mms_case.rate(disc.s, time)
    U = disc.pack(w)
    disc.set_step(time, 0.0, w, v)
    j_w = disc.jacobian(U).toarray()
    disc.set_step(time, 1.0, w, v)
    j_v = disc.jacobian(U).toarray() - j_w
    columns = np.tile(mms_case.state_scale, disc.n_points)
    j_w, j_v = j_w * columns, j_v * columns
    rows = 1.0 / np.maximum(np.abs(j_w).max(axis=1), np.abs(j_v).max(axis=1))
    alpha, beta = scipy.linalg.eig(rows[:, None] * j_w, -(rows[:, None] * j_v), right=False,
                                   homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-10 * np.abs(alpha)
    return float(np.max(np.abs(alpha[finite] / beta[finite])))


# --------------------------------------------------------------------------- #
# convergence studies                                                         #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class DynamicConvergenceStudy:
    """Errors of refined runs and the observed orders.

    Attributes
    ----------
    case, bc_set : str
    study : str
        ``"time"`` (steps refined, mesh fixed) or ``"space"`` (mesh refined, steps fixed).
    expected : int
        The order the scheme has: 2 in time, 2K - 2 in space.
    order : int
        The collocation order 2K - 2.
    rho_inf : float
    levels : tuple of int
        Steps per run (time) or uniform intervals (space).
    sizes : tuple of float
        dt (s) or h (m) per level.
    errors : tuple of float
        max over states (and all points in time, the mesh points in space) of
        |w - w*| / max|w*| at t_end.
    observed : tuple of float
        ln(E_i / E_{i+1}) / ln(size_i / size_{i+1}) between consecutive levels.
    newton_iterations : tuple of int
    omega_max : float or None
        :func:`highest_frequency` on the mesh of a time study (rad/s).
    """

    case: str
    bc_set: str
    study: str
    expected: int
    order: int
    rho_inf: float
    levels: tuple
    sizes: tuple
    errors: tuple
    observed: tuple
    newton_iterations: tuple
    omega_max: float | None = None

    @property
    def finest_order(self) -> float:
        return self.observed[-1]

    @property
    def dt_omega_max(self) -> float | None:
        """dt omega_max at the coarsest step of a time study (< 1: every mode resolved)."""
        return None if self.omega_max is None else self.sizes[0] * self.omega_max


@functools.lru_cache(maxsize=None)
def time_study(name: str, rho_inf: float, steps: Sequence[int] = TIME_STEPS) -> DynamicConvergenceStudy:
    """Order in time: case ``name`` on TIME_INTERVALS intervals at TIME_ORDER, fixed steps."""
    mms_case = case(name)
    bc_set = STUDY_BC_SET["time"]
    mesh = np.linspace(0.0, LENGTH, TIME_INTERVALS + 1)
    errors, niter = [], []
    for n in steps:
        result = run(mms_case, bc_set, mesh, TIME_ORDER, TIME_END, n, rho_inf)
        errors.append(mms_case.error(result, "all"))
        niter.append(result.newton_iterations)
    return DynamicConvergenceStudy(name, bc_set, "time", 2, TIME_ORDER, float(rho_inf), tuple(steps),
                                   tuple(TIME_END / n for n in steps), tuple(errors),
                                   observed_orders(steps, errors), tuple(niter),
                                   highest_frequency(mms_case, bc_set, mesh, TIME_ORDER))


@functools.lru_cache(maxsize=None)
def space_study(name: str, order: int, intervals: Sequence[int] | None = None) -> DynamicConvergenceStudy:
    """Order in space: case ``name`` at ``order`` on uniform meshes, SPACE_STEPS steps."""
    mms_case = case(name)
    bc_set = STUDY_BC_SET["space"]
    intervals = tuple(intervals or SPACE_LEVELS[order])
    errors, niter = [], []
    for n in intervals:
        result = run(mms_case, bc_set, np.linspace(0.0, LENGTH, n + 1), order, SPACE_END, SPACE_STEPS,
                     SPACE_RHO)
        errors.append(mms_case.error(result, "mesh"))
        niter.append(result.newton_iterations)
    return DynamicConvergenceStudy(name, bc_set, "space", order, order, SPACE_RHO, intervals,
                                   tuple(LENGTH / n for n in intervals), tuple(errors),
                                   observed_orders(intervals, errors), tuple(niter))


@functools.lru_cache(maxsize=None)
def linear_motion_error(variant: str, steps: int = 4) -> float:
    """The error of a solution exact for both discretisations: w* linear in t and cubic in s
    (:func:`linear_states`), order 4 on TIME_INTERVALS intervals, ``steps`` steps over
    SPACE_END at rho_inf SPACE_RHO, as the space studies run: round-off and Newton's
    tolerance only (measured ~1e-13), the check that the update rules integrate a linear
    motion exactly and the space studies measure the collocation error alone."""
    mms_case = build_case(f"{variant}-linear", variant, linear_states(variant), dynamic_params(variant),
                          SPACE_END)
    result = run(mms_case, STUDY_BC_SET["space"], np.linspace(0.0, LENGTH, TIME_INTERVALS + 1), TIME_ORDER,
                 SPACE_END, steps, SPACE_RHO)
    return mms_case.error(result, "all")
