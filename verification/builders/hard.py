"""A matrix of hard static cases, each under a wall-clock budget.

Every case builds a small static problem, runs :func:`solvers.collocation.solve_static`
(or :func:`analysis.solve_scene`) with a budget, and is recorded as one
:class:`HardResult`: case, converged, solver status, an error against a closed form
(or, without one, the solver's own scaled residual / error estimate), wall time,
mesh nodes and the reason it stopped (the solver's message).

Groups
------
(a) ``boundary_layer``  planar pinned-pinned heavy riser (static2d), L = 1000 m,
    ends (0, 0) and (800, 0) m, W = 1000 N/m, EA = 5e9 N, with EI chosen so that
    EI/(H L^2) = 1e-4, 1e-6, 1e-8, 1e-10 (H the horizontal tension of the elastic
    catenary, the smallest tension along the span).  Error: against the elastic
    catenary (:mod:`solvers.catenary`) on s in [0.1 L, 0.9 L], away from the end
    layers of length sqrt(EI/T); see :func:`catenary_error` and the tolerance note
    in :data:`BOUNDARY_LAYER_FACTOR`.
(b) ``long_stiff``  a 3000 m planar riser, EA = 1e10 N, lower end (0, 0), top
    (1500, 2500) m: a long, extensionally stiff line (s* - s ~ 1e-4 L); error
    against the elastic catenary as in (a).
(c) ``slack_bottom``  a vertical hanging riser, clamped at the top, whose free
    lower end carries a dead load: T0 = 1e-6 W L straight down (exact solution
    straight, T = T0 + W s, from a bowed guess), and T0 = 1e-6 W L or 0 with a
    horizontal pull 1e-4 W L (a catenary whose lowest tension is ~1e-4 W L, error
    against it in tension and angle on [0.1 L, 0.9 L]).  The straight case used
    to stop with status 3 (singular Jacobian): on the exactly straight solution
    Omega_eta and Q_xi vanish, their state scales fell to tiny floors and the
    scaled Jacobian's rows were ~1e7 apart.  ``solvers.collocation`` now floors
    curvatures at 1e-6 rad per riser length and equilibrates rows before the
    factorisation, and the case converges.
(d) ``euler_singularity``  static3d straight rod under tension, clamped at s = 0
    with theta(0) = pi/2 - 1e-6 and exactly pi/2 (tangent along -z, where the
    Euler angles of II.14 are singular), and the same at theta = -pi/2 (tangent
    along +z).  The ones just off are solvable (cos theta = 1e-6 is above the
    solver's threshold) and are compared with the exact straight rod; the exact
    ones must stop with status 4 and say so (never return garbage).
(e) ``property_jumps``  scenes/lazy_wave.toml: three segments, the middle one a
    net-buoyant section (weight jumps from +360 to -1290 N/m), with the seabed;
    and the same with the buoyancy section 10x stiffer (EI jumps as well).  No
    closed form, so the error is the solver's global error estimate; the jumps of
    Omega and of the bending moment EI Omega (continuous, II.11) across the two
    joins are recorded.
(f) ``buckling``  pinned-pinned Euler column (verification.builders.columns set-up: EI = 1,
    L = 1, EA = 1e12) at P = 0.99 and 1.01 P_cr, both from a bowed guess: below
    P_cr it must return to straight (mid-span deflection 0), above it buckles;
    error: mid-span deflection / L against the elastica closed form
    (:func:`verification.references.statics.elastica_from_load`).  And the column of
    scenes/euler_column.toml (weightless) followed by continuation
    (:func:`analysis.run_continuation`) from 0.9 to 1.1 P_cr: straight below, the
    bifurcation at pi^2 EI/L^2, the elastica on the switched branch above.

The registered cases (area ``hard``, one per row) are in :mod:`verification.cases.hard`;
``riser bench hard`` (:mod:`verification.bench.hard`) prints the matrix as a table.

Budget: each case's solver callback checks the clock; a case past its budget is
stopped and recorded with status :data:`BUDGET_STATUS` and the reason.  Nothing
asserts on time here; ``tests/test_hard_cases.py`` checks two quick cases.
"""
from __future__ import annotations

import dataclasses
import math
import time
import types
from typing import Callable

import numpy as np

import analysis
from generated import static2d, static3d
from solvers.catenary import catenary_profile, solve_suspended
from solvers.collocation import StaticResult, solve_static
from solvers.continuation import ParameterCell
from solvers.problem import BoundaryCondition, Segment, StaticProblem, fix_state

from ..records import ROOT
from ..references import statics as ref
from . import columns

#: Status recorded when a case ran out of its wall-clock budget (solver statuses are 0..4).
BUDGET_STATUS = -1
#: Wall-clock budget of one case (s): the matrix has 17 cases and must stay under
#: ~2 minutes on 2 cores even if several hit their budget.
DEFAULT_BUDGET = 15.0
#: Largest mesh: 1e4 nodes of order 6 (~3e5 unknowns for 7 states) solve in a few
#: seconds; a case that needs more is reported as a mesh limit (status 2).
MAX_NODES = 10000
#: Collocation tolerance of the catenary-type cases: the errors measured against
#: the catenary are the O(sqrt(EI/T)/L) bending correction (>= 1e-5 here), so a
#: discretisation error 1e-7 is invisible in them.
TOL = 1e-7

# --- (a), (b): heavy riser between two points --------------------------------- #
BL_LENGTH, BL_SPAN, BL_RISE, BL_WEIGHT, BL_EA = 1000.0, 800.0, 0.0, 1000.0, 5.0e9
#: EI/(H L^2): the boundary-layer length sqrt(EI/H) is 1e-2 ... 1e-5 L.
BL_RATIOS = (1e-4, 1e-6, 1e-8, 1e-10)
#: Interior where the catenary is compared: s in [INTERIOR, 1 - INTERIOR] L.  At
#: 0.1 L the end layers have decayed by exp(-0.1 L / sqrt(EI/T)) <= exp(-10).
INTERIOR = 0.1
#: Tolerance of the boundary-layer error: error <= FACTOR * sqrt(EI/H)/L.  The end
#: layers of length l = sqrt(EI/T) perturb the outer (catenary) solution by at most
#: O(l/L) relative (outer-inner matching), so FACTOR = 1 (an O(1) coefficient) is the
#: bound.  At a pinned end (M = 0) the first-order term vanishes: the layer turns the
#: end angle by ~kappa_c l but no condition holds phi there, so the outer solution
#: only feels the layer's O(kappa_c l^2) position shift and its own O(EI/(T L^2))
#: bending term; measured error = 6.9 (l/L)^2 at EI/(HL^2) = 1e-4 ... 1e-8
#: (results/hard_cases.json), two orders of magnitude inside the bound at 1e-4.
BOUNDARY_LAYER_FACTOR = 1.0
LONG_LENGTH, LONG_SPAN, LONG_RISE, LONG_WEIGHT, LONG_EA, LONG_EI = 3000.0, 1500.0, 2500.0, 1000.0, 1.0e10, 1.0e7

# --- (c) hanging riser -------------------------------------------------------- #
HANG_LENGTH, HANG_WEIGHT, HANG_EA, HANG_EI = 1000.0, 1000.0, 5.0e9, 1.0e5
#: Dead load at the free lower end, (T0, H0) / (W L): almost no tension, straight;
#: and almost none (T0 = 1e-6 W L, H0 = 1e-4 W L) or none (T0 = 0) with a small
#: horizontal pull, so that the riser is a catenary whose lowest tension is ~1e-4 W L.
HANG_BOTTOM_LOADS = ((1e-6, 0.0), (1e-6, 1e-4), (0.0, 1e-4))
#: Amplitude (rad) of the bow in the guess (a 5.7 degree lean at the bottom).
HANG_BOW = 0.1

# --- (d) 3-D rod through theta = pi/2 ----------------------------------------- #
ROD_LENGTH, ROD_TENSION, ROD_EI, ROD_GI, ROD_EA = 100.0, 1.0e4, 1.0e5, 7.0e4, 1.0e9
#: theta(0) - pi/2: cos theta = 1e-6 (above the solver's 1e-8 threshold), and 0.
ROD_THETA_OFFSETS = (1e-6, 0.0)
#: The same at theta = -pi/2 (the tangent along +z): theta(0) = -(pi/2 - offset).
ROD_NEGATIVE_THETA_OFFSETS = (1e-6, 0.0)
#: theta of the guess (rad): away from pi/2, so that Newton has to travel there.
ROD_GUESS_THETA = 1.0

# --- (f) Euler column ---------------------------------------------------------- #
COLUMN_RATIOS = (0.99, 1.01)
#: Bow of the guess: the end slope of the elastica at 1.01 P_cr (~0.28 rad).
COLUMN_BOW_RATIO = 1.01


# =========================================================================== #
# records and the budget                                                      #
# =========================================================================== #
@dataclasses.dataclass
class HardResult:
    """One row of the matrix.

    Attributes
    ----------
    case : str
    group : str
        (a)..(f) of the module docstring.
    converged : bool
        Solver status 0.
    status : int
        Solver status (0..4), or BUDGET_STATUS.
    metric : str
        What ``value`` is ("error vs catenary", "residual", ...).
    value : float
        The error (against a closed form) or the residual; nan when not measured.
    wall_time : float
        Seconds (the whole case, problem set-up included).
    n_nodes : int
        Mesh points of the last mesh (0 when stopped before a result).
    reason : str
        Why it stopped (the solver's message, or the budget).
    details : dict
        JSON-ready extras (boundary-layer length, references, ...).
    """

    case: str
    group: str
    converged: bool
    status: int
    metric: str
    value: float
    wall_time: float
    n_nodes: int
    reason: str
    details: dict = dataclasses.field(default_factory=dict)


class BudgetExceeded(Exception):
    """Raised from the solver's progress callback when a case is past its budget."""


class Budget:
    """A solver progress callback that stops the solve after ``seconds``.

    It also remembers the last mesh size, so that a stopped case can say where it was.
    """

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.t0 = time.perf_counter()
        self.n_nodes = 0

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def __call__(self, stage: str, info: dict) -> None:
        if stage == "mesh":
            self.n_nodes = int(info["n_nodes"])
        if self.elapsed() > self.seconds:
            raise BudgetExceeded(f"wall-clock budget {self.seconds:g} s exceeded ({stage} stage, "
                                 f"mesh of {self.n_nodes} nodes)")


@dataclasses.dataclass
class Outcome:
    """What a case function returns: the solver result and its measurement."""

    result: StaticResult
    metric: str
    value: float
    details: dict = dataclasses.field(default_factory=dict)


def run_case(case: str, group: str, fn: Callable[[Budget], Outcome], budget: float = DEFAULT_BUDGET) -> HardResult:
    """Run ``fn(budget)`` and record it; a budget stop becomes a BUDGET_STATUS row."""
    clock = Budget(budget)
    try:
        out = fn(clock)
    except BudgetExceeded as exc:
        return HardResult(case, group, False, BUDGET_STATUS, "-", float("nan"), clock.elapsed(),
                          clock.n_nodes, str(exc))
    r = out.result
    return HardResult(case, group, r.status == 0, int(r.status), out.metric, float(out.value), clock.elapsed(),
                      int(r.n_nodes), r.message, out.details)


def _params(module, **values) -> dict:
    p = {name: 0.0 for name in module.PARAMS}
    p.update(values)
    return p


# =========================================================================== #
# (a), (b): catenary-like risers                                              #
# =========================================================================== #
I2 = static2d.STATE_INDEX
I3 = static3d.STATE_INDEX


def suspended_problem(L: float, span: float, rise: float, W: float, EA: float, EI: float) -> StaticProblem:
    """static2d riser pinned at (0, 0) and (span, rise): x, y, Omega_eta = 0, s* = 0 at a."""
    m = static2d
    bcs = [fix_state(m, "a", "x", 0.0), fix_state(m, "a", "y", 0.0), fix_state(m, "a", "Omega_eta", 0.0),
           fix_state(m, "a", "s_star", 0.0), fix_state(m, "b", "x", span), fix_state(m, "b", "y", rise),
           fix_state(m, "b", "Omega_eta", 0.0)]
    return StaticProblem(m, [Segment(0.0, L, _params(m, EA=EA, EI_eta=EI, W=W), "riser")], bcs)


def catenary_guess(cable, EA: float):
    """The elastic catenary as static2d states, a callable s (M,) -> (N, M)."""
    def guess(s):
        prof = cable.profile(np.clip(s, 0.0, cable.L))
        return np.array([prof.T, np.zeros_like(s), cable.w * cable.H / prof.T ** 2,  # phi_s = w H / T^2
                         prof.phi, prof.x, prof.y, s * (1.0 + prof.T / EA)])
    return guess


def catenary_error(result: StaticResult, cable) -> dict:
    """Largest relative differences from the catenary on s in [INTERIOR, 1 - INTERIOR] L.

    Tension against max T, positions against L, the angle in radians; "error" is
    the largest of the three.
    """
    L = cable.L
    s = np.linspace(INTERIOR * L, (1.0 - INTERIOR) * L, 801)
    w, prof = result.sol(s), cable.profile(s)
    e_T = float(np.max(np.abs(w[I2["T"]] - prof.T)) / np.max(prof.T))
    e_pos = float(max(np.max(np.abs(w[I2["x"]] - prof.x)), np.max(np.abs(w[I2["y"]] - prof.y))) / L)
    e_phi = float(np.max(np.abs(w[I2["phi"]] - prof.phi)))
    return {"error": max(e_T, e_pos, e_phi), "tension": e_T, "position": e_pos, "angle_rad": e_phi}


def _catenary_case(L, span, rise, W, EA, EI_of_H: Callable[[float], float], budget: Budget) -> Outcome:
    cable = solve_suspended(L, W, EA, span, rise)
    EI = EI_of_H(cable.H)
    problem = suspended_problem(L, span, rise, W, EA, EI)
    result = solve_static(problem, catenary_guess(cable, EA), tol=TOL, max_nodes=MAX_NODES, progress=budget)
    layer = math.sqrt(EI / cable.H)
    details = {"EI_Nm2": EI, "H_N": cable.H, "boundary_layer_m": layer, "boundary_layer_over_L": layer / L,
               "EI_over_HL2": EI / (cable.H * L ** 2), "error_estimate": result.error_estimate}
    if result.status != 0:
        return Outcome(result, "error vs catenary", float("nan"), details)
    err = catenary_error(result, cable)
    details.update({f"error_{k}": v for k, v in err.items() if k != "error"})
    details["error_over_layer"] = err["error"] / (layer / L)
    return Outcome(result, "error vs catenary", err["error"], details)


def boundary_layer(ratio: float, budget: Budget) -> Outcome:
    """(a) EI/(H L^2) = ratio."""
    return _catenary_case(BL_LENGTH, BL_SPAN, BL_RISE, BL_WEIGHT, BL_EA,
                          lambda H: ratio * H * BL_LENGTH ** 2, budget)


def long_stiff(budget: Budget) -> Outcome:
    """(b) 3000 m, EA = 1e10 N."""
    return _catenary_case(LONG_LENGTH, LONG_SPAN, LONG_RISE, LONG_WEIGHT, LONG_EA, lambda H: LONG_EI, budget)


# =========================================================================== #
# (c) slack lower end                                                         #
# =========================================================================== #
def bottom_force(component: str, value: float) -> BoundaryCondition:
    """A dead load at s = 0: F_x(0) = T cos(phi) - Q_xi sin(phi) or F_y(0) = T sin(phi)
    + Q_xi cos(phi) equals ``value`` (F = T zeta + Q_xi xi, zeta = (cos phi, sin phi),
    xi = (-sin phi, cos phi), as in verification.builders.columns)."""
    n, iT, iQ, ip = static2d.N, I2["T"], I2["Q_xi"], I2["phi"]

    def parts(wa):
        c, s = math.cos(wa[ip]), math.sin(wa[ip])
        if component == "x":   # (F_x, dF_x/dT, dF_x/dQ, dF_x/dphi)
            return wa[iT] * c - wa[iQ] * s, c, -s, -wa[iT] * s - wa[iQ] * c
        return wa[iT] * s + wa[iQ] * c, s, c, wa[iT] * c - wa[iQ] * s

    def jac(wa, wb):
        _, dT, dQ, dphi = parts(wa)
        g = np.zeros(n)
        g[iT], g[iQ], g[ip] = dT, dQ, dphi
        return g, np.zeros(n)
    return BoundaryCondition(lambda wa, wb: parts(wa)[0] - value, jac, f"F_{component}(a) = {value:g}")


def hanging_problem(T0: float, H0: float = 0.0) -> StaticProblem:
    """Vertical riser, free lower end under a dead load (F = (H0, T0), M = 0, s* = 0 at
    s = 0), clamped vertical top at the origin (x = y = 0, phi = pi/2 at s = L).

    The end load is a dead load (fixed direction), not a tangential follower load
    T(0) = T0, Q(0) = 0: with a follower load every catenary with H = T0 cos(phi(0))
    is nearly an equilibrium (only the top bending layer resists), and the
    Jacobian is singular to working precision (status 3).
    """
    m = static2d
    bcs = [bottom_force("x", H0), bottom_force("y", T0), fix_state(m, "a", "Omega_eta", 0.0),
           fix_state(m, "a", "s_star", 0.0), fix_state(m, "b", "x", 0.0), fix_state(m, "b", "y", 0.0),
           fix_state(m, "b", "phi", math.pi / 2)]
    params = _params(m, EA=HANG_EA, EI_eta=HANG_EI, W=HANG_WEIGHT)
    return StaticProblem(m, [Segment(0.0, HANG_LENGTH, params, "hanging riser")], bcs)


def hanging_exact(s: np.ndarray, T0: float) -> dict:
    """T = T0 + W s, phi = pi/2, x = 0, y = -int_s^L (1 + T/EA), s* = int_0^s (1 + T/EA)."""
    L, W, EA = HANG_LENGTH, HANG_WEIGHT, HANG_EA
    stretched = s + (T0 * s + 0.5 * W * s ** 2) / EA
    total = L + (T0 * L + 0.5 * W * L ** 2) / EA
    return {"T": T0 + W * s, "y": stretched - total, "s_star": stretched}


def slack_bottom(T_ratio: float, H_ratio: float, budget: Budget) -> Outcome:
    """(c) dead load (H0, T0) = (H_ratio, T_ratio) W L at the free lower end.

    H0 = 0: the exact solution is straight (T = T0 + W s, phi = pi/2, x = 0); the
    guess is bowed.  H0 > 0: the reference is the catenary through the lower end
    with (H, V_A) = (H0, T0) (bending changes it only in the end layers: at the
    bottom over (EI/W)^(1/3) ~ 5 m, where T ~ 0, and at the clamped top over
    sqrt(EI/T) ~ 0.3 m), compared in tension and angle on [0.1 L, 0.9 L]; the
    guess is that catenary.
    """
    L, W = HANG_LENGTH, HANG_WEIGHT
    T0, H0 = T_ratio * W * L, H_ratio * W * L
    details = {"T0_N": T0, "H0_N": H0}
    if H0 == 0.0:
        def guess(s):
            ex = hanging_exact(s, T0)
            bow = HANG_BOW * (1.0 - s / L)           # leans the lower end; vertical at the top
            w = np.zeros((static2d.N, s.size))
            w[I2["T"]], w[I2["y"]], w[I2["s_star"]] = ex["T"], ex["y"], ex["s_star"]
            w[I2["phi"]] = math.pi / 2 + bow
            w[I2["Omega_eta"]] = -HANG_BOW / L
            w[I2["x"]] = -HANG_BOW * (L - s) ** 2 / (2.0 * L)   # int_s^L sin(bow), small-angle
            return w
    else:
        def guess(s):
            prof = catenary_profile(s, H0, T0, W, HANG_EA)
            w = np.zeros((static2d.N, s.size))
            w[I2["T"]], w[I2["phi"]] = prof.T, prof.phi
            w[I2["Omega_eta"]] = W * H0 / prof.T ** 2
            end = catenary_profile(np.array([L]), H0, T0, W, HANG_EA)
            w[I2["x"]], w[I2["y"]] = prof.x - end.x[0], prof.y - end.y[0]
            w[I2["s_star"]] = s + (T0 * s + 0.5 * W * s ** 2) / HANG_EA
            return w

    result = solve_static(hanging_problem(T0, H0), guess, tol=TOL, max_nodes=MAX_NODES, progress=budget)
    details["error_estimate"] = result.error_estimate
    if result.status == 3 and H0 == 0.0:
        # The solver's message suggests under-determined boundary conditions; they are
        # not (the exact straight solution is unique).  What happens (module docstring, (c)):
        details["diagnosis"] = ("the first Newton step lands on the exactly straight solution, where Omega_eta "
                                "is 0 at every point; its state scale falls to the absolute floor 1e-12 of "
                                "solvers.collocation.state_scales and the scaled Jacobian becomes singular")
    metric = "error vs straight" if H0 == 0.0 else "error vs catenary"
    if result.status != 0:
        return Outcome(result, metric, float("nan"), details)
    if H0 == 0.0:
        s = np.linspace(0.0, L, 1001)
        w, ex = result.sol(s), hanging_exact(s, T0)
        e_T = float(np.max(np.abs(w[I2["T"]] - ex["T"])) / (W * L))
        e_x = float(np.max(np.abs(w[I2["x"]])) / L)
        e_phi = float(np.max(np.abs(w[I2["phi"]] - math.pi / 2)))
        details.update(error_x=e_x)
    else:
        s = np.linspace(INTERIOR * L, (1.0 - INTERIOR) * L, 801)
        w, prof = result.sol(s), catenary_profile(s, H0, T0, W, HANG_EA)
        e_T = float(np.max(np.abs(w[I2["T"]] - prof.T)) / (W * L))
        e_phi = float(np.max(np.abs(w[I2["phi"]] - prof.phi)))
    details.update(error_tension=e_T, error_angle_rad=e_phi, min_tension_N=float(np.min(result.w[I2["T"]])))
    return Outcome(result, metric, max(e_T, e_phi, details.get("error_x", 0.0)), details)


# =========================================================================== #
# (d) theta near pi/2                                                         #
# =========================================================================== #
def rod_problem(theta0: float) -> StaticProblem:
    """static3d straight rod: clamped at s = 0 with (phi, theta, psi) = (0, theta0, 0),
    x = y = z = s* = 0; free end at s = L under an axial pull (T = ROD_TENSION,
    Q = 0, Omega = 0)."""
    m = static3d
    bcs = [fix_state(m, "a", k, 0.0) for k in ("x", "y", "z", "s_star", "phi", "psi")]
    bcs.append(fix_state(m, "a", "theta", theta0))
    bcs += [fix_state(m, "b", "T", ROD_TENSION)]
    bcs += [fix_state(m, "b", k, 0.0) for k in ("Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta")]
    params = _params(m, EA=ROD_EA, EI_xi=ROD_EI, EI_eta=ROD_EI, GI_p=ROD_GI)
    return StaticProblem(m, [Segment(0.0, ROD_LENGTH, params, "rod")], bcs)


def rod_exact(s: np.ndarray, theta0: float) -> dict:
    """Straight rod along zeta = (cos theta0, 0, -sin theta0) (row 1 of C, II.14, at phi = psi = 0)."""
    stretch = 1.0 + ROD_TENSION / ROD_EA
    return {"x": stretch * s * math.cos(theta0), "z": -stretch * s * math.sin(theta0)}


def euler_singularity(offset: float, budget: Budget, sign: float = 1.0) -> Outcome:
    """(d) theta(0) = sign (pi/2 - offset); the guess has theta = sign ROD_GUESS_THETA everywhere."""
    theta0 = sign * (math.pi / 2 - offset)

    def guess(s):
        w = np.zeros((static3d.N, s.size))
        w[I3["T"]] = ROD_TENSION
        w[I3["theta"]] = sign * ROD_GUESS_THETA
        ex = rod_exact(s, sign * ROD_GUESS_THETA)
        w[I3["x"]], w[I3["z"]], w[I3["s_star"]] = ex["x"], ex["z"], s
        return w

    result = solve_static(rod_problem(theta0), guess, tol=TOL, max_nodes=MAX_NODES, progress=budget)
    details = {"theta0_rad": theta0, "cos_theta0": math.cos(theta0), "error_estimate": result.error_estimate}
    if result.status != 0:
        return Outcome(result, "error vs straight rod", float("nan"), details)
    s = np.linspace(0.0, ROD_LENGTH, 201)
    w, ex = result.sol(s), rod_exact(s, theta0)
    e_pos = max(float(np.max(np.abs(w[I3["x"]] - ex["x"]))), float(np.max(np.abs(w[I3["z"]] - ex["z"]))),
                float(np.max(np.abs(w[I3["y"]])))) / ROD_LENGTH
    e_ang = max(float(np.max(np.abs(w[I3["theta"]] - theta0))), float(np.max(np.abs(w[I3["phi"]]))),
                float(np.max(np.abs(w[I3["psi"]]))))
    details.update(error_position=e_pos, error_angle_rad=e_ang)
    return Outcome(result, "error vs straight rod", max(e_pos, e_ang), details)


# =========================================================================== #
# (e) property jumps                                                          #
# =========================================================================== #
LAZY_WAVE = ROOT / "scenes" / "lazy_wave.toml"


#: EI of the buoyancy section relative to the pipe's in the second (e) case: a stiff
#: section (clamped modules, or a bend stiffener) makes EI jump by 10x at both joins.
LAZY_WAVE_STIFF_FACTOR = 10.0


def property_jumps(budget: Budget, stiff_factor: float = 1.0) -> Outcome:
    """(e) the lazy-wave scene (the weight jumps from +360 to -1289 N/m and back), and
    with the buoyancy section's EI times ``stiff_factor`` (EI jumps too).

    No closed form: the error is the solver's estimate of its global error; the
    details record the bending moment across the joins (continuous, II.11, while
    Omega jumps with EI).
    """
    raw = analysis.parse_raw(analysis.read_scene_text(LAZY_WAVE), str(LAZY_WAVE))
    raw["segments"][1]["EI"] = raw["segments"][1]["EI"] * stiff_factor
    scene = analysis.scene_from_raw(raw, str(LAZY_WAVE))
    solution = analysis.solve_scene(scene, progress=budget)
    r = solution.result
    details = {"error_estimate": r.error_estimate, "residual_collocation": r.residual.collocation,
               "residual_joins": r.residual.joins, "scaled_residual": float(max(r.residual)),
               "min_effective_tension_N": solution.summary["min_effective_tension"]["value"],
               "weights_N_per_m": [float(w) for w in _segment_weights(scene)],
               "EI_Nm2": [float(seg.EI_eta.start) for seg in scene.segments]}
    if r.status == 0 and "Omega_eta" in r.states:
        # Omega jumps where EI does; the bending moment EI*Omega must not (II.11): both
        # sides of every scene-segment join (a join appears twice in s).
        i = r.states.index("Omega_eta")
        joins = np.flatnonzero(np.diff(r.s) == 0.0)
        EI = _bending_rigidity_at(solution.setup, r.s)
        details["omega_jump_at_joins"] = [float(r.w[i, j + 1] - r.w[i, j]) for j in joins]
        details["moment_jump_at_joins_Nm"] = [float(EI[j + 1] * r.w[i, j + 1] - EI[j] * r.w[i, j]) for j in joins]
        details["max_moment_N_m"] = float(np.max(np.abs(EI * r.w[i])))
    # no closed form: the error is the solver's own estimate of its global error
    return Outcome(r, "collocation error estimate", float(r.error_estimate), details)


def _segment_weights(scene) -> list:
    return [analysis.effective_weight(scene, seg, 0.5) for seg in scene.segments]


def _bending_rigidity_at(setup, s: np.ndarray) -> np.ndarray:
    """EI_eta at the collocation points s (P,), each join point taking its own side's segment."""
    out = np.empty_like(s)
    k = 0
    for i, si in enumerate(s):
        # the points run segment by segment, a join twice: move on when a point repeats
        if i > 0 and si == s[i - 1]:
            k += 1
        while k < len(setup.problem.segments) - 1 and si > setup.problem.segments[k].s1:
            k += 1
        value = setup.problem.segments[k].params["EI_eta"]
        out[i] = float(np.asarray(value(np.array([si])))[0]) if callable(value) else float(value)
    return out


# =========================================================================== #
# (f) buckling                                                                #
# =========================================================================== #
def buckling(ratio: float, budget: Budget) -> Outcome:
    """(f) pinned-pinned column at P = ratio P_cr from a bowed guess (builders.columns set-up)."""
    P_cr = ref.critical_load_factor("pinned-pinned") * columns.EI / columns.LENGTH ** 2
    P = ratio * P_cr
    problem = columns.column_problem("pinned-pinned", ParameterCell(P))
    alpha = ref.elastica_from_load(COLUMN_BOW_RATIO).alpha
    L = columns.LENGTH

    def guess(s):
        # phi = pi/2 + alpha cos(pi s/L): Omega = phi_s = 0 at both pins, x(0) = x(L) = 0
        phi = math.pi / 2 + alpha * np.cos(math.pi * s / L)
        w = np.zeros((static2d.N, s.size))
        w[I2["phi"]] = phi
        w[I2["Omega_eta"]] = -alpha * math.pi / L * np.sin(math.pi * s / L)
        w[I2["x"]] = -alpha * L / math.pi * np.sin(math.pi * s / L)
        w[I2["y"]] = w[I2["s_star"]] = s
        w[I2["T"]], w[I2["Q_xi"]] = -P * np.sin(phi), -P * np.cos(phi)
        return w

    # builders.columns' scheme and mesh (order 8, 16 intervals, s = L/2 a mesh
    # point): shape error ~3e-10 there, so no adaptation is needed.
    result = solve_static(problem, guess, tol=TOL, order=columns.ORDER, max_nodes=MAX_NODES, progress=budget,
                          initial_mesh=np.linspace(0.0, L, columns.INTERVALS + 1), adapt=False)
    reference = ref.elastica_from_load(ratio).deflection_ratio if ratio > 1.0 else 0.0
    details = {"P_over_Pcr": ratio, "guess_end_slope_rad": alpha, "reference_deflection_over_L": reference}
    if result.status != 0:
        return Outcome(result, "|deflection - elastica|/L", float("nan"), details)
    mid = int(np.argmin(np.abs(result.s - L / 2)))
    deflection = abs(float(result.w[I2["x"], mid])) / L
    details["deflection_over_L"] = deflection
    return Outcome(result, "|deflection - elastica|/L", abs(deflection - reference), details)


#: Continuation through the buckling load: the weightless column of
#: scenes/euler_column.toml (g -> 1e-9 m/s^2, so P_cr = pi^2 EI/L^2 exactly) from
#: COLUMN_SWEEP[0] to COLUMN_SWEEP[1] P_cr, switching to the buckled branch.
COLUMN_SWEEP = (0.9, 1.1)
COLUMN_SCENE = ROOT / "scenes" / "euler_column.toml"


def buckling_continuation(budget: Budget) -> Outcome:
    """(f) the pinned column followed through P_cr (analysis.run_continuation, arclength).

    Below P_cr the branch must stay straight (largest lateral deflection ~0), the
    bifurcation must be at pi^2 EI/L^2, and above it the switched branch must be the
    elastica (mid-span deflection, references.statics.elastica_from_load).  Error: the
    largest of |P_bif - P_cr| / P_cr, max |deflection| / L below P_cr and
    |deflection - elastica| / L at the end load.
    """
    raw = analysis.parse_raw(analysis.read_scene_text(COLUMN_SCENE), str(COLUMN_SCENE))
    raw["environment"]["gravity"] = 1e-9            # weightless: w L / 2 = 6e-11 N
    seg = raw["segments"][0]
    L, EI, EA = seg["length"], seg["EI"], seg["EA"]
    P_cr = math.pi ** 2 * EI / L ** 2
    request = analysis.Request("ends.top.force.y", -COLUMN_SWEEP[1] * P_cr, start=-COLUMN_SWEEP[0] * P_cr, steps=10,
                               monitor="lateral_deflection_m", switch_branch=True)
    scene = analysis.scene_from_raw(raw, "euler_column (weightless)")
    branch = analysis.run_continuation(scene, request, progress=budget)
    nodes = branch.points[-1].n_nodes if branch.points else 0
    result = types.SimpleNamespace(status=0 if branch.success else 1, n_nodes=nodes, message=branch.message)
    details = {"P_cr_N": P_cr, "sweep_over_P_cr": list(COLUMN_SWEEP), "n_points": len(branch.points),
               "positions_within_N_over_EA": COLUMN_SWEEP[1] * P_cr * L / EA,
               "events": [{"kind": e["kind"], "parameter": e["parameter"], "lam_tol": e["lam_tol"]}
                          for e in branch.events]}
    bif = [e for e in branch.events if e["kind"] == "bifurcation"]
    if not branch.success or not bif:
        if branch.success:
            result.status, result.message = 1, "no bifurcation detected between 0.9 and 1.1 P_cr"
        return Outcome(result, "max(P_cr rel., deflection/L)", float("nan"), details)
    e_load = abs(-bif[0]["parameter"] - P_cr) / P_cr
    straight = max(abs(p.outputs["lateral_deflection_m"]) for p in branch.points if p.branch == 0) / L
    last = branch.points[-1]
    elastica = ref.elastica_from_load(COLUMN_SWEEP[1]).deflection_ratio
    e_shape = abs(abs(last.outputs["lateral_deflection_m"]) / L - elastica)
    details.update(error_critical_load=e_load, straight_deflection_over_L=straight,
                   deflection_over_L=abs(last.outputs["lateral_deflection_m"]) / L,
                   elastica_deflection_over_L=elastica, error_shape=e_shape)
    return Outcome(result, "max(P_cr rel., deflection/L)", max(e_load, straight, e_shape), details)


# =========================================================================== #
# the matrix                                                                  #
# =========================================================================== #
@dataclasses.dataclass(frozen=True)
class HardCase:
    """One case of the matrix.

    Attributes
    ----------
    name : str
        Row label of the table.
    group : str
        (a)..(f) of the module docstring.
    fn : callable Budget -> Outcome
    slug : str
        Registry name: ``hard.<slug>``.
    expect_converged : bool
        The right outcome: converged (True), or stopped with the Euler-angle
        singularity detected (False, status 4).
    quick : bool
        Runs in under ~3 s on 2 cores (measured with ``riser bench hard``).
    variant : str
        The generated variant it exercises (or the scene's on-demand one).
    """

    name: str
    group: str
    fn: Callable[[Budget], Outcome]
    slug: str
    expect_converged: bool = True
    quick: bool = True
    variant: str = "static2d"


def hard_cases() -> list[HardCase]:
    """Every case, in table order."""
    out = [HardCase(f"boundary layer EI/(HL^2)={r:.0e}", "a", lambda b, r=r: boundary_layer(r, b),
                    f"boundary_layer.EI_over_HL2={r:.0e}") for r in BL_RATIOS]
    out.append(HardCase("3000 m riser, EA=1e10 N", "b", long_stiff, "long_stiff.L=3000m_EA=1e10N"))
    for t, h in HANG_BOTTOM_LOADS:
        out.append(HardCase(f"hanging, T0/(WL)={t:g}, H0/(WL)={h:g}", "c", lambda b, t=t, h=h: slack_bottom(t, h, b),
                            f"slack_bottom.T0={t:g}WL_H0={h:g}WL"))
    for sign, offsets in ((1.0, ROD_THETA_OFFSETS), (-1.0, ROD_NEGATIVE_THETA_OFFSETS)):
        for o in offsets:
            label = ("theta=pi/2" if sign > 0 else "theta=-pi/2") + (
                (f"-{o:g}" if sign > 0 else f"+{o:g}") if o else "_exactly")
            name = (f"3-D theta=pi/2-{o:g}" if o else "3-D theta=pi/2 exactly") if sign > 0 else \
                   (f"3-D theta=-(pi/2-{o:g})" if o else "3-D theta=-pi/2 exactly")
            out.append(HardCase(name, "d", lambda b, o=o, sign=sign: euler_singularity(o, b, sign),
                                f"euler_singularity.{label}", expect_converged=o != 0.0, variant="static3d"))
    out.append(HardCase("lazy wave (weight jumps)", "e", property_jumps, "property_jumps.lazy_wave", quick=False,
                        variant="scene:lazy_wave"))
    out.append(HardCase(f"lazy wave, buoyancy EI x{LAZY_WAVE_STIFF_FACTOR:g} (EI, weight jump)", "e",
                        lambda b: property_jumps(b, LAZY_WAVE_STIFF_FACTOR),
                        f"property_jumps.lazy_wave_EI_x{LAZY_WAVE_STIFF_FACTOR:g}", quick=False,
                        variant="scene:lazy_wave"))
    out += [HardCase(f"pinned column P={r:g} P_cr", "f", lambda b, r=r: buckling(r, b), f"buckling.P={r:g}P_cr")
            for r in COLUMN_RATIOS]
    out.append(HardCase(f"pinned column P={COLUMN_SWEEP[0]:g}->{COLUMN_SWEEP[1]:g} P_cr (continuation)", "f",
                        buckling_continuation, "buckling.continuation_through_P_cr", quick=False,
                        variant="scene:euler_column"))
    return out
