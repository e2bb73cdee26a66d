r"""Buckling verification: Euler columns, the heavy column, the elastica, Greenhill's
twisted rod and an anisotropic rod, found by continuation with bifurcation detection.

Every case runs the static collocation discretisation (:class:`solvers.collocation.
Discretization`, Lobatto IIIA) under :mod:`solvers.continuation` and compares with a
closed form of :mod:`verification.references` (sources there and in
``/work/shared/REFERENCES.md``).  Units: EI = 1 N m^2 and L = 1 m, so that a load in
newtons *is* P L^2/EI, a weight in N/m is q L^3/EI and a torque in N m is M L/EI.

The model, and what extensibility does to it
--------------------------------------------
static2d (II.121-II.126): with W = 0 and no loads,

    T_s = Omega Q,   Q_s = -Omega T,   EI Omega_s = -Q,   phi_s = Omega,
    x_s = (1 + T/EA) cos(phi),   y_s = (1 + T/EA) sin(phi),

s the *unstretched* arc length, Omega the rotation rate per unstretched length
(II.10) and the moment balance without the stretch factor: the seed's II.2 drops
e zeta x F' (``derivation/balance.py``), so the moment law reads EI Omega_s = -Q and
not -(1 + e) Q.  Consequences, both derived here and checked by the cases:

* *Critical loads do not depend on EA.*  On the straight column (phi = pi/2,
  T = -P, Q = 0) the perturbation theta = phi - pi/2 obeys
  EI theta''' + P theta' = 0 (Q_s = P theta', EI theta'' = -Q), in which EA does
  not appear; the end conditions on theta and Q do not contain it either (the
  lateral condition x(L) = x(0) is (1 - P/EA) int theta ds = 0).  So P_cr L^2/EI is
  exactly pi^2, pi^2/4, 4 pi^2 for any finite EA, with L the unstretched length.
  (Keeping the stretch factor, EI theta''' + (1 - P/EA) P theta' = 0, would give the
  extensible-elastica result P (1 - P/EA) = pi^2 EI/L^2, about 11 % higher at
  EA = 100 EI/L^2; :func:`euler_critical_load` at EA = 100 tells the two apart.)
* *The post-buckled angle phi(s) is the inextensible elastica's.*  The end force
  is constant, F = (0, -P) (pinned-pinned: the horizontal reaction vanishes by
  moment balance about the lower pin), so T = -P sin(phi), Q = -P cos(phi) and
  EI phi_ss = P cos(phi): the inextensible elastica in s, without EA.  Only the
  positions carry EA: x and y differ from the inextensible ones by
  -(P/EA) int sin(phi) cos(phi) ds and -(P/EA) int sin(phi)^2 ds, at most P L/EA.
  With EA = :data:`EA_STIFF` = 1e12 EI/L^2 and P <= 2.3 pi^2 EI/L^2 this is below
  2.3e-11 L, far under the 1e-7 tolerance, so the inextensible closed forms apply.

End conditions at a loaded end (derived)
----------------------------------------
The body triad is zeta = (cos phi, sin phi) (tangent) and xi = (-sin phi, cos phi)
(from the rows of C, II.14; the balance T_s - Omega Q = W sin phi,
Q_s + Omega T = W cos phi is F_s = (0, W) with F = T zeta + Q xi).  F(s) is the force
that the part beyond s exerts on [0, s], so at the loaded end s = L it is the
applied load.  A dead load of fixed direction -e_y and size P therefore gives

    T(L) = F . zeta = -P sin(phi(L)),   Q_xi(L) = F . xi = -P cos(phi(L)),

(:func:`dead_load_tension`, :func:`dead_load_shear`: a free end under the load),
and a roller end that guides the column along the y axis (x(L) = 0, horizontal
reaction free) prescribes only the vertical component,

    F_y(L) = T sin(phi) + Q_xi cos(phi) = -P          (:func:`vertical_end_force`).

On the straight branch all three reduce to T = -P, Q = 0.  In 3-D (static3d) the
triad is the rows of C = R_psi R_theta R_phi (``derivation/rotation.py``), a body
vector v_b = (v_zeta, v_xi, v_eta) is C^T v_b in space, the force is (T, Q_xi, Q_eta)
and the moment (GI_p Omega_zeta, EI_xi Omega_xi, EI_eta Omega_eta) (II.11).

Supports (s = 0 is the base, the first name)
-------------------------------------------
pinned-pinned   x = y = 0, Omega = 0, s* = 0 at 0; x = 0, Omega = 0, F_y = -P at L
clamped-free    x = y = 0, phi = pi/2, s* = 0 at 0; Omega = 0, T, Q dead load at L
clamped-clamped x = y = 0, phi = pi/2, s* = 0 at 0; x = 0, phi = pi/2, F_y = -P at L
clamped-pinned  x = y = 0, phi = pi/2, s* = 0 at 0; x = 0, Omega = 0, F_y = -P at L
heavy column    clamped at 0; free at L (Omega = T = Q = 0), weight W per length

Resolution and tolerances
-------------------------
Order 8 (5-stage Lobatto IIIA) on 16 uniform intervals.  The error at the mesh
points is O(h^8).  Measured on 16 intervals (max over supports and loads):

    order   critical loads (rel.)   post-buckled alpha, deflection, chord (abs.)
      4            4e-6                          6e-5
      6            1e-9                          8e-8
      8            2e-13 (4e-11 c-c)             3e-10

so order 8 meets the required 1e-6 (loads) and 1e-7 (shapes) with margins of 1e4
and 300, where order 6 would leave almost none on the shapes and order 4 would
fail both.  The tests check the observed orders.  Newton stops at a scaled step of
1e-11 (its error, ~step^2, is negligible) and the bifurcations are located to a
bracket of 1e-12 P_cr (round-off, about eps * cond(J) ~ 1e-13, sets the floor).
"""
from __future__ import annotations

import dataclasses
import functools
import math
import time

import numpy as np
from scipy import optimize, special
from scipy.sparse.linalg import splu

from generated import static2d, static3d
from solvers import continuation as cont
from solvers.collocation import Discretization
from solvers.problem import BoundaryCondition, Segment, StaticProblem, fix_state

from . import references as ref

#: Bending stiffness (N m^2) and length (m): loads in N are then P L^2/EI.
EI = 1.0
LENGTH = 1.0
#: EA (N) for the post-buckled shapes: the stretch changes x, y by at most P L/EA
#: (module docstring), 2.3e-11 m at the largest load, under 1e-7 by 4000.
EA_STIFF = 1.0e12
#: EA (N) of the check that the critical load is EA-independent: P_cr/EA ~ 0.1, where
#: the extensible elastica's P (1 - P/EA) = pi^2 EI/L^2 would be 11 % higher.
EA_SOFT = 100.0
#: Scheme and mesh (module docstring: discretisation error ~2e-13 on P_cr, ~3e-10 on
#: the shapes; the interval count is even so that s = L/2 is a mesh point).
ORDER = 8
INTERVALS = 16
#: Newton's scaled-step tolerance: quadratic convergence leaves the algebraic error
#: at ~tol^2, far below the discretisation error.
NEWTON_TOL = 1e-11
#: Bracket width of a located bifurcation, relative to the load scale: below the
#: discretisation error, above the round-off floor (~1e-13).
LOCATE_TOL = 1e-12
#: Loads P/P_cr at which the post-buckled shapes are compared.
LOAD_RATIOS = (1.01, 1.1, 1.5, 2.0)
#: Thrusts (N) at which Greenhill's critical torque is found: none, and a tension
#: -pi^2 EI/L^2 (M_cr = 2 sqrt(2) pi EI/L).
GREENHILL_THRUSTS = (0.0, -math.pi ** 2)
#: Torsional rigidity (N m^2) of the 3-D rods: any positive value (the straight rod's
#: buckling loads do not depend on it), chosen different from EI so that no
#: accidental symmetry EI = GI_p helps.
GI_P = 0.7

_I2 = {name: i for i, name in enumerate(static2d.STATES)}
_I3 = {name: i for i, name in enumerate(static3d.STATES)}


# =========================================================================== #
# parameters, rotations, boundary conditions                                  #
# =========================================================================== #
def params_2d(EI_eta: float = EI, EA: float = EA_STIFF, W: float = 0.0) -> dict:
    """Every static2d parameter: the rigidities and weight given, all loads zero."""
    p = {name: 0.0 for name in static2d.PARAMS}
    p.update(EI_eta=EI_eta, EA=EA, W=W)
    return p


def params_3d(EI_xi: float = EI, EI_eta: float = EI, GI_p: float = GI_P, EA: float = EA_STIFF) -> dict:
    """Every static3d parameter: the rigidities given, no weight, no loads."""
    p = {name: 0.0 for name in static3d.PARAMS}
    p.update(EI_xi=EI_xi, EI_eta=EI_eta, GI_p=GI_p, EA=EA)
    return p


def rotation(phi: float, theta: float, psi: float) -> tuple[np.ndarray, np.ndarray]:
    """C = R_psi R_theta R_phi (II.14; rows zeta, xi, eta in i, j, k) and its derivatives.

    Returns
    -------
    C : ndarray, shape (3, 3)
    dC : ndarray, shape (3, 3, 3)
        dC[a] = dC/d(phi, theta, psi)[a].
    """
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    r_phi = np.array([[cf, sf, 0.0], [-sf, cf, 0.0], [0.0, 0.0, 1.0]])
    r_theta = np.array([[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]])
    r_psi = np.array([[1.0, 0.0, 0.0], [0.0, cp, sp], [0.0, -sp, cp]])
    d_phi = np.array([[-sf, cf, 0.0], [-cf, -sf, 0.0], [0.0, 0.0, 0.0]])
    d_theta = np.array([[-st, 0.0, -ct], [0.0, 0.0, 0.0], [ct, 0.0, -st]])
    d_psi = np.array([[0.0, 0.0, 0.0], [0.0, -sp, cp], [0.0, -cp, -sp]])
    C = r_psi @ r_theta @ r_phi
    dC = np.stack([r_psi @ r_theta @ d_phi, r_psi @ d_theta @ r_phi, d_psi @ r_theta @ r_phi])
    return C, dC


def _unit(n: int, i: int) -> np.ndarray:
    e = np.zeros(n)
    e[i] = 1.0
    return e


# --- 2-D ------------------------------------------------------------------------ #
def dead_load_tension(cell: cont.ParameterCell) -> BoundaryCondition:
    """T(L) + P sin(phi(L)) = 0: the tangential component of the dead load -P e_y."""
    n, iT, ip = static2d.N, _I2["T"], _I2["phi"]

    def jac(wa, wb):
        return np.zeros(n), _unit(n, iT) + cell.value * math.cos(wb[ip]) * _unit(n, ip)
    return BoundaryCondition(lambda wa, wb: wb[iT] + cell.value * math.sin(wb[ip]), jac, "T(b) = -P sin(phi)")


def dead_load_shear(cell: cont.ParameterCell) -> BoundaryCondition:
    """Q_xi(L) + P cos(phi(L)) = 0: the normal component of the dead load -P e_y."""
    n, iQ, ip = static2d.N, _I2["Q_xi"], _I2["phi"]

    def jac(wa, wb):
        return np.zeros(n), _unit(n, iQ) - cell.value * math.sin(wb[ip]) * _unit(n, ip)
    return BoundaryCondition(lambda wa, wb: wb[iQ] + cell.value * math.cos(wb[ip]), jac, "Q_xi(b) = -P cos(phi)")


def vertical_end_force(cell: cont.ParameterCell) -> BoundaryCondition:
    """F_y(L) = T sin(phi) + Q_xi cos(phi) = -P: the load through a roller on the y axis."""
    n, iT, iQ, ip = static2d.N, _I2["T"], _I2["Q_xi"], _I2["phi"]

    def res(wa, wb):
        return wb[iT] * math.sin(wb[ip]) + wb[iQ] * math.cos(wb[ip]) + cell.value

    def jac(wa, wb):
        g = np.zeros(n)
        g[iT], g[iQ] = math.sin(wb[ip]), math.cos(wb[ip])
        g[ip] = wb[iT] * math.cos(wb[ip]) - wb[iQ] * math.sin(wb[ip])
        return np.zeros(n), g
    return BoundaryCondition(res, jac, "F_y(b) = -P")


SUPPORTS_2D = ("pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned", "heavy")


def column_problem(support: str, cell: cont.ParameterCell, EA: float = EA_STIFF, W: float = 0.0) -> StaticProblem:
    """The static2d column of length LENGTH on ``support`` (module docstring table);
    the end load P is read from ``cell``; "heavy" is clamped-free with no end load."""
    m = static2d
    base = [fix_state(m, "a", "x", 0.0), fix_state(m, "a", "y", 0.0), fix_state(m, "a", "s_star", 0.0)]
    clamp = fix_state(m, "a", "phi", math.pi / 2)
    if support == "pinned-pinned":
        bcs = base + [fix_state(m, "a", "Omega_eta", 0.0), fix_state(m, "b", "x", 0.0),
                      fix_state(m, "b", "Omega_eta", 0.0), vertical_end_force(cell)]
    elif support == "clamped-free":
        bcs = base + [clamp, fix_state(m, "b", "Omega_eta", 0.0), dead_load_tension(cell), dead_load_shear(cell)]
    elif support == "clamped-clamped":
        bcs = base + [clamp, fix_state(m, "b", "x", 0.0), fix_state(m, "b", "phi", math.pi / 2),
                      vertical_end_force(cell)]
    elif support == "clamped-pinned":
        bcs = base + [clamp, fix_state(m, "b", "x", 0.0), fix_state(m, "b", "Omega_eta", 0.0),
                      vertical_end_force(cell)]
    elif support == "heavy":
        bcs = base + [clamp, fix_state(m, "b", "Omega_eta", 0.0), fix_state(m, "b", "T", 0.0),
                      fix_state(m, "b", "Q_xi", 0.0)]
    else:
        raise ValueError(f"support {support!r}: expected one of {SUPPORTS_2D}")
    return StaticProblem(m, [Segment(0.0, LENGTH, params_2d(EA=EA, W=W), "column")], bcs)


def straight_column(disc: Discretization, P: float, EA: float, W: float = 0.0) -> np.ndarray:
    """U (n,) of the straight vertical column under end load P and weight W:
    T = -P - W (L - s), phi = pi/2, y = s* = int (1 + T/EA) ds."""
    s = disc.s
    w = np.zeros((static2d.N, s.size))
    w[_I2["T"]] = -P - W * (LENGTH - s)
    w[_I2["phi"]] = math.pi / 2
    w[_I2["y"]] = s + (-P * s - W * (LENGTH * s - s ** 2 / 2)) / EA
    w[_I2["s_star"]] = w[_I2["y"]]
    return disc.pack(w)


# --- 3-D ------------------------------------------------------------------------ #
def _angles(w: np.ndarray) -> tuple[float, float, float]:
    return w[_I3["phi"]], w[_I3["theta"]], w[_I3["psi"]]


_FORCE = [_I3["T"], _I3["Q_xi"], _I3["Q_eta"]]
_RATE = [_I3["Omega_zeta"], _I3["Omega_xi"], _I3["Omega_eta"]]
_ANGLE = [_I3["phi"], _I3["theta"], _I3["psi"]]


def _stiffness(p: dict) -> np.ndarray:
    """(GI_p, EI_xi, EI_eta): body moment = stiffness * (Omega_zeta, Omega_xi, Omega_eta) (II.11)."""
    return np.array([p["GI_p"], p["EI_xi"], p["EI_eta"]])


def body_moment_is_axial_torque(k: int, cell: cont.ParameterCell, p: dict) -> BoundaryCondition:
    """At s = 0, body component k of the moment equals that of M e_y: m_b[k] = M C[k, 1]."""
    n, stiff = static3d.N, _stiffness(p)

    def res(wa, wb):
        C, _ = rotation(*_angles(wa))
        return stiff[k] * wa[_RATE[k]] - cell.value * C[k, 1]

    def jac(wa, wb):
        _, dC = rotation(*_angles(wa))
        g = stiff[k] * _unit(n, _RATE[k])
        for a in range(3):
            g[_ANGLE[a]] -= cell.value * dC[a, k, 1]
        return g, np.zeros(n)
    return BoundaryCondition(res, jac, f"m_body[{k}](a) = M C[{k}, 1]")


def spatial_force_y(cell: cont.ParameterCell) -> BoundaryCondition:
    """At s = L, F . e_y = sum_k C[k, 1] (T, Q_xi, Q_eta)[k] = -P."""
    n = static3d.N

    def res(wa, wb):
        C, _ = rotation(*_angles(wb))
        return float(C[:, 1] @ wb[_FORCE]) + cell.value

    def jac(wa, wb):
        C, dC = rotation(*_angles(wb))
        g = np.zeros(n)
        g[_FORCE] = C[:, 1]
        for a in range(3):
            g[_ANGLE[a]] = dC[a, :, 1] @ wb[_FORCE]
        return np.zeros(n), g
    return BoundaryCondition(res, jac, "F_y(b) = -P")


def spatial_moment(j: int, p: dict) -> BoundaryCondition:
    """At s = L, component j (0 = x, 2 = z) of the spatial moment C^T m_b is 0: the
    transverse part of M e_y (its y part follows from the balance, see
    :func:`twisted_rod_problem`)."""
    n, stiff = static3d.N, _stiffness(p)

    def res(wa, wb):
        C, _ = rotation(*_angles(wb))
        return float(C[:, j] @ (stiff * wb[_RATE]))

    def jac(wa, wb):
        C, dC = rotation(*_angles(wb))
        g = np.zeros(n)
        g[_RATE] = C[:, j] * stiff
        for a in range(3):
            g[_ANGLE[a]] = dC[a, :, j] @ (stiff * wb[_RATE])
        return np.zeros(n), g
    return BoundaryCondition(res, jac, f"m_{'xyz'[j]}(b) = 0")


def twisted_rod_problem(P_cell: cont.ParameterCell, M_cell: cont.ParameterCell, p: dict) -> StaticProblem:
    """static3d rod on the y axis, ball-jointed at both ends, thrust P and axial torque M.

    Greenhill's end-torque model (:data:`references.GREENHILL_TORQUE_MODEL`, with the
    axis e_y here): each end applies a couple M of fixed direction e_y.  Thirteen
    conditions:

    * s = 0: x = y = z = 0, s* = 0; the body moment is M e_y (three components);
      psi = 0, which removes the rigid rotation about the axis (a symmetry of the
      problem that would leave J singular);
    * s = L: x = z = 0 (on the axis; y free), F_y = -P, and the x and z components of
      the spatial moment are 0.  Its y component is M automatically: the moment
      balance gives m(L) - m(0) = -(r(L) - r(0)) x F, whose y component vanishes
      because r(L) - r(0) is along e_y; imposing it as well would repeat a condition.
    """
    m = static3d
    bcs = [fix_state(m, "a", k, 0.0) for k in ("x", "y", "z", "s_star", "psi")]
    bcs += [body_moment_is_axial_torque(k, M_cell, p) for k in range(3)]
    bcs += [fix_state(m, "b", "x", 0.0), fix_state(m, "b", "z", 0.0), spatial_force_y(P_cell),
            spatial_moment(0, p), spatial_moment(2, p)]
    return StaticProblem(m, [Segment(0.0, LENGTH, p, "rod")], bcs)


def straight_rod(disc: Discretization, P: float, M: float, p: dict) -> np.ndarray:
    """U (n,) of the straight twisted rod: T = -P, Omega_zeta = M/GI_p, psi = Omega_zeta s,
    phi = pi/2 (tangent e_y), y = s* = (1 - P/EA) s."""
    s = disc.s
    w = np.zeros((static3d.N, s.size))
    w[_I3["T"]] = -P
    w[_I3["phi"]] = math.pi / 2
    w[_I3["Omega_zeta"]] = M / p["GI_p"]
    w[_I3["psi"]] = M / p["GI_p"] * s
    w[_I3["y"]] = w[_I3["s_star"]] = (1.0 - P / p["EA"]) * s
    return disc.pack(w)


# =========================================================================== #
# closed forms needed here only                                               #
# =========================================================================== #
@functools.lru_cache(maxsize=None)
def ends_meet_load_ratio() -> float:
    """P/P_cr at which the ends of the pinned-pinned elastica meet (chord 0).

    chord/L = 2E(k)/K(k) - 1 (:func:`references.elastica_from_angle`) vanishes where
    2E = K; P/P_cr = (2K/pi)^2 there (~2.183; alpha ~ 130.7 deg).  With the roller
    at the top the horizontal end reaction has no lever arm when the ends meet, so J
    is singular there and its determinant changes sign: a bifurcation of this
    boundary-value problem that continuation must find on the post-buckled branch.
    brentq on k in (0.5, 0.99): 2E - K goes from +1.35 to -1.6 there.
    """
    k = optimize.brentq(lambda k: 2.0 * special.ellipe(k * k) - special.ellipk(k * k), 0.5, 0.99,
                        xtol=1e-15, rtol=4 * np.finfo(float).eps)
    return (2.0 * special.ellipk(k * k) / math.pi) ** 2


# =========================================================================== #
# the computations (cached: the tests and the registry cases share them)      #
# =========================================================================== #
@dataclasses.dataclass
class Setup:
    """A discretised problem with its continuation system."""

    problem: StaticProblem
    disc: Discretization
    system: cont.System
    scale: np.ndarray          # (n,) typical sizes of the unknowns
    cells: dict                # name -> ParameterCell
    params: dict               # the segment's parameters


@dataclasses.dataclass
class Critical:
    """A critical load found by continuation.

    Attributes
    ----------
    value : float
        Located parameter (P L^2/EI, q L^3/EI or M L/EI).
    reference : float
        The closed form.
    lam_tol : float
        Width of the final bracket (see :class:`solvers.continuation.Event`).
    converged : bool
    events : list of Event
        All bifurcations found up to the stop (the first is ``value``).
    steps : int
        Accepted continuation points.
    wall_time : float
    """

    value: float
    reference: float
    lam_tol: float
    converged: bool
    events: list
    steps: int
    wall_time: float

    @property
    def rel_error(self) -> float:
        return abs(self.value - self.reference) / abs(self.reference)


@functools.lru_cache(maxsize=None)
def column_setup(support: str, EA: float = EA_STIFF, intervals: int = INTERVALS, order: int = ORDER) -> Setup:
    """The column on ``support`` with the end load (or, "heavy", the weight W) as lam."""
    cell = cont.ParameterCell(0.0)
    problem = column_problem(support, cell, EA=EA)
    disc = Discretization(problem, np.linspace(0.0, LENGTH, intervals + 1), order)
    force = 10.0 * EI / LENGTH ** 2        # a typical load of these columns (N)
    scale = np.tile([force, force, 1.0 / LENGTH, 1.0, LENGTH, LENGTH, LENGTH], disc.n_points)
    system = cont.param_system(disc, "W") if support == "heavy" else cont.cell_system(disc, cell)
    return Setup(problem, disc, system, scale, {"P": cell}, dict(problem.segments[0].params))


def _critical_by_continuation(setup: Setup, U0, lam0: float, dlam: float, dlam_max: float, lam_max: float,
                              reference: float, crossings: int = 1, test: str = "det") -> Critical:
    """Natural continuation from lam0 until ``crossings`` bifurcations are located."""
    t0 = time.perf_counter()
    res = cont.continue_natural(setup.system, U0, lam0, dlam, lam_bounds=(lam0, lam_max), dlam_max=dlam_max,
                                scale=setup.scale, tol=NEWTON_TOL, lam_tol=LOCATE_TOL * abs(reference),
                                test=test, max_bifurcations=crossings)
    if not res.success or not res.events:
        raise RuntimeError(f"no bifurcation found below lam = {lam_max}: {res.message}")
    ev = res.events[0]
    return Critical(ev.lam, reference, ev.lam_tol, ev.converged, res.events, len(res.points),
                    time.perf_counter() - t0)


@functools.lru_cache(maxsize=None)
def euler_critical_load(support: str, EA: float = EA_STIFF, intervals: int = INTERVALS,
                        order: int = ORDER) -> Critical:
    """P_cr L^2/EI of the column, by natural continuation in P from 0 with det(J) sign
    detection (steps up to 2 EI/L^2, well below the spacing of the critical loads)."""
    setup = column_setup(support, EA, intervals, order)
    return _critical_by_continuation(setup, straight_column(setup.disc, 0.0, EA), 0.0, 0.5, 2.0, 60.0,
                                     ref.critical_load_factor(support))


@functools.lru_cache(maxsize=None)
def heavy_column_critical_load(intervals: int = INTERVALS, order: int = ORDER) -> Critical:
    """q L^3/EI of the heavy column, by natural continuation in the weight W (a PARAM)."""
    setup = column_setup("heavy", EA_STIFF, intervals, order)
    return _critical_by_continuation(setup, straight_column(setup.disc, 0.0, EA_STIFF), 0.0, 0.5, 2.0, 30.0,
                                     ref.heavy_column_critical_load())


@dataclasses.dataclass
class ElasticaBranch:
    """The first post-buckled branch, at the requested loads.

    Attributes
    ----------
    support : str
    critical : Critical
    points : list of dict
        Per load ratio: ``ratio``, and ``alpha``, ``deflection``, ``chord`` (numerical)
        with ``ref_*`` the closed forms (dimensionless: rad, /L).
    events : list of Event
        Bifurcations detected along the post-buckled branch.
    branch_points : int
    wall_time : float
    """

    support: str
    critical: Critical
    points: list
    events: list
    branch_points: int
    wall_time: float

    def max_error(self, name: str) -> float:
        return max(abs(p[name] - p["ref_" + name]) for p in self.points)


def elastica_observables(disc: Discretization, support: str):
    """(U, lam) -> {alpha, deflection, chord}: end slope at s = 0 and mid-span |x|/L
    (pinned-pinned), or tip rotation and tip |x|/L (clamped-free); y(L)/L."""
    mid = int(np.argmin(np.abs(disc.s - LENGTH / 2)))
    if not math.isclose(disc.s[mid], LENGTH / 2, abs_tol=1e-12 * LENGTH):
        raise ValueError("the mesh needs a point at s = L/2 (an even number of intervals)")
    ix, iy, ip = _I2["x"], _I2["y"], _I2["phi"]

    def observe(U, lam):
        w = disc.unpack(U)
        if support == "pinned-pinned":
            return {"alpha": abs(w[ip, 0] - math.pi / 2), "deflection": abs(w[ix, mid]) / LENGTH,
                    "chord": w[iy, -1] / LENGTH}
        return {"alpha": abs(w[ip, -1] - math.pi / 2), "deflection": abs(w[ix, -1]) / LENGTH,
                "chord": w[iy, -1] / LENGTH}
    return observe


@functools.lru_cache(maxsize=None)
def elastica_branch(support: str, intervals: int = INTERVALS, order: int = ORDER,
                    ratios: tuple = LOAD_RATIOS, max_ratio: float | None = None) -> ElasticaBranch:
    """Critical load, branch switch, pseudo-arclength continuation of the buckled column
    to ``max_ratio`` P_cr (default: past the ends-meet bifurcation for pinned-pinned,
    just past the last ratio for clamped-free), with points at exactly r P_cr."""
    if support not in ref.ELASTICA_SUPPORTS:
        raise ValueError(f"support {support!r}: expected one of {ref.ELASTICA_SUPPORTS}")
    t0 = time.perf_counter()
    crit = euler_critical_load(support, EA_STIFF, intervals, order)
    setup = column_setup(support, EA_STIFF, intervals, order)
    system = dataclasses.replace(setup.system, observables=elastica_observables(setup.disc, support))
    P_cr = ref.critical_load_factor(support) * EI / LENGTH ** 2
    if max_ratio is None:
        max_ratio = 1.05 * ends_meet_load_ratio() if support == "pinned-pinned" else 1.02 * max(ratios)
    ev = crit.events[0]
    # ds = 0.05 in the RMS metric: a first step of ~0.1 rad in phi, well inside the
    # basin of the buckled branch and far from the straight one.
    U, lam, t = cont.switch_branch(system, ev, 0.05, scale=setup.scale, tol=NEWTON_TOL)
    res = cont.continue_arclength(system, U, lam, 0.05, tangent0=t, corrected=True, scale=setup.scale,
                                  lam_bounds=(0.0, max_ratio * P_cr), ds_max=0.5, max_steps=400, tol=NEWTON_TOL,
                                  lam_tol=LOCATE_TOL * P_cr * 10, lam_targets=[r * P_cr for r in ratios],
                                  detect=("bifurcation", "fold"))
    if not res.success:
        raise RuntimeError(f"{support} post-buckled branch: {res.message}")
    points = []
    for target in res.targets:
        ratio = target.lam / P_cr
        exact = ref.elastica_from_load(ratio, support)
        points.append({"ratio": ratio, **target.observables, "ref_alpha": exact.alpha,
                       "ref_deflection": exact.deflection_ratio, "ref_chord": exact.chord_ratio})
    return ElasticaBranch(support, crit, points, res.events, len(res.points), time.perf_counter() - t0)


@functools.lru_cache(maxsize=None)
def rod_setup(EI_xi: float, EI_eta: float, lam: str, fixed: float = 0.0, intervals: int = INTERVALS,
              order: int = ORDER) -> Setup:
    """The static3d rod of :func:`twisted_rod_problem`; ``lam`` is "P" (thrust, with the
    torque M = ``fixed``) or "M" (torque, with the thrust P = ``fixed``)."""
    p = params_3d(EI_xi=EI_xi, EI_eta=EI_eta)
    cells = {"P": cont.ParameterCell(fixed if lam == "M" else 0.0),
             "M": cont.ParameterCell(fixed if lam == "P" else 0.0)}
    problem = twisted_rod_problem(cells["P"], cells["M"], p)
    disc = Discretization(problem, np.linspace(0.0, LENGTH, intervals + 1), order)
    force = 10.0 * EI / LENGTH ** 2
    scale = np.tile([force] * 3 + [1.0 / LENGTH] * 3 + [1.0] * 3 + [LENGTH] * 4, disc.n_points)
    return Setup(problem, disc, cont.cell_system(disc, cells[lam]), scale, cells, p)


@functools.lru_cache(maxsize=None)
def greenhill_thrust(M: float, intervals: int = INTERVALS, order: int = ORDER) -> Critical:
    """Critical thrust P L^2/EI of the isotropic rod under axial torque M, continuation in P.

    The rod is symmetric under rotation about its axis, so the buckling mode comes as
    a pair (u and its rotation) and two eigenvalues of J reach 0 together: det(J)
    does not change sign.  The test is therefore the real part of J's eigenvalue
    nearest 0 (``test="eig"`` of :mod:`solvers.continuation`).
    """
    setup = rod_setup(EI, EI, "P", M, intervals, order)
    reference = ref.greenhill_critical_thrust(M, EI, LENGTH)
    U0 = straight_rod(setup.disc, 0.0, M, setup.params)
    return _critical_by_continuation(setup, U0, 0.0, 0.5, 1.0, 2.0 * math.pi ** 2, reference, test="eig")


@functools.lru_cache(maxsize=None)
def greenhill_torque(P: float = 0.0, intervals: int = INTERVALS, order: int = ORDER) -> Critical:
    """Critical axial torque M L/EI of the isotropic rod under thrust P, continuation in M."""
    setup = rod_setup(EI, EI, "M", P, intervals, order)
    reference = ref.greenhill_critical_torque(P, EI, LENGTH)
    U0 = straight_rod(setup.disc, P, 0.0, setup.params)
    return _critical_by_continuation(setup, U0, 0.0, 0.5, 1.0, 6.0 * math.pi, reference, test="eig")


@dataclasses.dataclass
class AnisotropicBuckling:
    """The first two critical loads of a rod with EI_xi != EI_eta and their mode planes.

    Attributes
    ----------
    weak, strong : Critical
        P L^2/EI_ref at the first (reference pi^2 min EI) and second (pi^2 max EI)
        crossing.
    weak_out_of_plane, strong_out_of_plane : float
        max|z| / max|x| of the weak-axis mode and max|x| / max|z| of the strong-axis
        mode (both 0 for modes in the planes x-y and z-y).
    """

    weak: Critical
    strong: Critical
    weak_out_of_plane: float
    strong_out_of_plane: float


def _mode_components(setup: Setup, ev: cont.Event) -> tuple[float, float]:
    """(max|x|, max|z|) of the null vector of J at the located bifurcation."""
    J = setup.system.jacobian(ev.U, ev.lam)
    v = setup.disc.unpack(cont.null_vector(splu(J.tocsc()), J.shape[0]))
    return float(np.max(np.abs(v[_I3["x"]]))), float(np.max(np.abs(v[_I3["z"]])))


@functools.lru_cache(maxsize=None)
def anisotropic_buckling(EI_xi: float = 2.0, EI_eta: float = 1.0, intervals: int = INTERVALS,
                         order: int = ORDER) -> AnisotropicBuckling:
    """Continuation in P of the rod with bending rigidities EI_xi > EI_eta (no torque).

    Rotation about the axis is no longer a symmetry (psi(0) = 0 fixes the section:
    xi = -e_x, eta = e_z on the straight rod), so the crossings are simple and det(J)
    detects them: bending about eta (curvature Omega_eta, deflection along xi, the x
    direction) at pi^2 EI_eta/L^2, then about xi (deflection along z) at pi^2 EI_xi/L^2.
    """
    if not EI_xi > EI_eta:
        raise ValueError("expected EI_xi > EI_eta (eta the weak axis)")
    setup = rod_setup(EI_xi, EI_eta, "P", 0.0, intervals, order)
    U0 = straight_rod(setup.disc, 0.0, 0.0, setup.params)
    t0 = time.perf_counter()
    ref_weak, ref_strong = math.pi ** 2 * EI_eta / LENGTH ** 2, math.pi ** 2 * EI_xi / LENGTH ** 2
    res = cont.continue_natural(setup.system, U0, 0.0, 0.5, lam_bounds=(0.0, 1.5 * ref_strong), dlam_max=1.0,
                                scale=setup.scale, tol=NEWTON_TOL, lam_tol=LOCATE_TOL * ref_strong,
                                max_bifurcations=2)
    if len(res.events) < 2:
        raise RuntimeError(f"anisotropic rod: expected two bifurcations, found {len(res.events)}: {res.message}")
    wall = time.perf_counter() - t0
    weak, strong = (Critical(e.lam, r, e.lam_tol, e.converged, res.events, len(res.points), wall)
                    for e, r in zip(res.events[:2], (ref_weak, ref_strong)))
    xw, zw = _mode_components(setup, res.events[0])
    xs, zs = _mode_components(setup, res.events[1])
    return AnisotropicBuckling(weak, strong, zw / xw, xs / zs)


# =========================================================================== #
# registry cases                                                              #
# =========================================================================== #
def _measure_critical(c: Critical, variant: str, **details):
    from .registry import Measurement
    return Measurement(value=c.value, reference=c.reference, variant=variant,
                       details={"lam_tol": c.lam_tol, "located": bool(c.converged), "steps": c.steps,
                                "order": ORDER, "intervals": INTERVALS, "continuation_time": c.wall_time,
                                **details})


def _euler_case():
    return [_measure_critical(euler_critical_load(s), s, EA=EA_STIFF) for s in
            ("pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned")]


def _ea_case():
    c = euler_critical_load("pinned-pinned", EA_SOFT)
    reissner = EA_SOFT / 2 * (1 - math.sqrt(1 - 4 * math.pi ** 2 * EI / (EA_SOFT * LENGTH ** 2)))
    return [_measure_critical(c, "pinned-pinned", EA=EA_SOFT, extensible_elastica_value=reissner)]


def _heavy_case():
    return [_measure_critical(heavy_column_critical_load(), "clamped-free, self-weight")]


def _elastica_case(support: str):
    from .registry import Measurement
    branch = elastica_branch(support)
    out = []
    for p in branch.points:
        for name in ("alpha", "deflection", "chord"):
            out.append(Measurement(value=p[name], reference=p["ref_" + name], variant=f"P/P_cr={p['ratio']:g}",
                                   metric=name, units="rad" if name == "alpha" else "",
                                   details={"support": support, "order": ORDER, "intervals": INTERVALS,
                                            "EA": EA_STIFF, "continuation_time": branch.wall_time}))
    return out


def _ends_meet_case():
    from .registry import Measurement
    branch = elastica_branch("pinned-pinned")
    bif = [e for e in branch.events if e.kind == "bifurcation"]
    P_cr = ref.critical_load_factor("pinned-pinned")
    value = bif[0].lam / P_cr if bif else math.nan
    return [Measurement(value=value, reference=ends_meet_load_ratio(),
                        details={"lam_tol": bif[0].lam_tol / P_cr if bif else None,
                                 "bifurcations_found": len(bif), "continuation_time": branch.wall_time})]


def _greenhill_case():
    out = [_measure_critical(greenhill_thrust(math.pi), "thrust at M = pi EI/L", M=math.pi)]
    for P in GREENHILL_THRUSTS:
        out.append(_measure_critical(greenhill_torque(P), f"torque at P = {P:.6g} EI/L^2", P=P))
    return out


def _anisotropic_case():
    from .registry import Measurement
    a = anisotropic_buckling()
    return [_measure_critical(a.weak, "weak axis (EI_eta = 1)"),
            _measure_critical(a.strong, "strong axis (EI_xi = 2)")]


def _anisotropic_modes_case():
    from .registry import Measurement
    a = anisotropic_buckling()
    return [Measurement(value=a.weak_out_of_plane, reference=0.0, variant="weak-axis mode",
                        metric="max|z|/max|x|"),
            Measurement(value=a.strong_out_of_plane, reference=0.0, variant="strong-axis mode",
                        metric="max|x|/max|z|")]


def register_cases() -> None:
    """Register the buckling cases in :mod:`verification.registry` (once)."""
    from .registry import CASES, Case, register
    if any(c.name.startswith("limits.buckling.") for c in CASES):
        return
    scheme = (f"order-{ORDER} Lobatto IIIA on {INTERVALS} intervals: discretisation error measured "
              f"<= 5e-11 on the critical loads (O(h^8))")
    register(Case(
        name="limits.buckling.euler", area="limits", variant="static2d",
        reference="Euler: P_cr L^2/EI = pi^2, pi^2/4, 4 pi^2 (Timoshenko & Gere 1961, sec. 2.1-2.3), "
                  "references.critical_load_factor",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"the required 1e-6; {scheme}, located to a 1e-12 bracket; EA = 1e12 EI/L^2, "
                         "and this model's critical loads do not depend on EA anyway",
        compute=_euler_case))
    register(Case(
        name="limits.buckling.euler_extensible", area="limits", variant="static2d",
        reference="P_cr L^2/EI = pi^2 for any EA in this model (seed II.2 drops e zeta x F'; the "
                  "extensible elastica's P(1 - P/EA) = pi^2 EI/L^2 would give ~11 % more at EA = 100)",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"{scheme}; the alternative (stretch factor kept) differs by 0.11, so 1e-6 "
                         "separates the two models by 5 orders of magnitude",
        compute=_ea_case))
    register(Case(
        name="limits.buckling.self_weight", area="limits", variant="static2d",
        reference="q L^3/EI = (3 j/2)^2, j the first zero of J_{-1/3} (Greenhill 1881), "
                  "references.heavy_column_critical_load",
        metric="q L^3/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"the required 1e-6; {scheme}; continuation in the parameter W",
        compute=_heavy_case))
    for support in ref.ELASTICA_SUPPORTS:
        register(Case(
            name=f"limits.buckling.elastica.{support}", area="limits", variant="static2d",
            reference="elastica in elliptic integrals (Timoshenko & Gere 1961, sec. 2.7; Love ch. XIX), "
                      "references.elastica_from_load",
            metric="alpha, deflection/L, chord/L", tolerance=1e-7,
            tolerance_reason=f"the required 1e-7; order-{ORDER} on {INTERVALS} intervals gives <= 3e-10 "
                             "(h^8; order 6 gives ~1e-8); EA = 1e12 EI/L^2 moves x, y by <= 2.3e-11 L",
            compute=functools.partial(_elastica_case, support)))
    register(Case(
        name="limits.buckling.elastica.ends_meet", area="limits", variant="static2d",
        reference="pinned-pinned elastica: the ends meet (2E(k) = K(k)) at P/P_cr = (2K/pi)^2 ~ 2.183, "
                  "where the roller's horizontal reaction loses its lever arm and det J changes sign",
        metric="P/P_cr", tolerance=1e-7, relative=True,
        tolerance_reason="the post-buckled branch is resolved to ~3e-10; locating a bifurcation on a "
                         "curved branch is limited by round-off over the small singular value (~1e-9)",
        compute=_ends_meet_case))
    register(Case(
        name="limits.buckling.greenhill", area="limits", variant="static3d",
        reference="Greenhill: P/B + M^2/(4 B^2) = pi^2/L^2, axial end couple of fixed direction "
                  "(references.greenhill_critical_thrust / _torque)",
        metric="P L^2/EI or M L/EI", tolerance=1e-5, relative=True,
        tolerance_reason=f"the required 1e-5; {scheme} (measured ~2e-11 with torque); the eigenvalue "
                         "test locates the double zero to a 1e-12 bracket",
        compute=_greenhill_case))
    register(Case(
        name="limits.buckling.anisotropic", area="limits", variant="static3d",
        reference="Euler about each principal axis: pi^2 EI_eta/L^2 (weak), pi^2 EI_xi/L^2 (strong)",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"{scheme}; the two modes are simple crossings of det J",
        compute=_anisotropic_case))
    register(Case(
        name="limits.buckling.anisotropic_modes", area="limits", variant="static3d",
        reference="the weak-axis mode deflects along xi = -e_x only, the strong-axis mode along e_z only "
                  "(the planes decouple on the straight rod)",
        metric="out-of-plane ratio", tolerance=1e-8,
        tolerance_reason="the planes decouple exactly; the null vector from 8 inverse iterations near a "
                         "located zero (bracket 1e-12) carries ~1e-12 of the other plane at most",
        compute=_anisotropic_modes_case))


register_cases()


# =========================================================================== #
# command line                                                                #
# =========================================================================== #
def main() -> int:
    """Print the measured critical loads and post-buckled errors."""
    print(f"scheme: order {ORDER}, {INTERVALS} intervals; EI = {EI} N m^2, L = {LENGTH} m")
    for support in ("pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned"):
        c = euler_critical_load(support)
        print(f"Euler {support:16s} P_cr L^2/EI = {c.value:.15f}  ref {c.reference:.15f}  "
              f"rel err {c.rel_error:.1e}  bracket {c.lam_tol:.1e}")
    c = euler_critical_load("pinned-pinned", EA_SOFT)
    print(f"Euler pinned-pinned EA = {EA_SOFT:g}: P_cr L^2/EI = {c.value:.15f}  rel err {c.rel_error:.1e}")
    c = heavy_column_critical_load()
    print(f"heavy column        q L^3/EI    = {c.value:.15f}  ref {c.reference:.15f}  rel err {c.rel_error:.1e}")
    for M in (math.pi,):
        c = greenhill_thrust(M)
        print(f"Greenhill M = {M:.4f}   P L^2/EI    = {c.value:.15f}  ref {c.reference:.15f}  "
              f"rel err {c.rel_error:.1e}")
    for P in GREENHILL_THRUSTS:
        c = greenhill_torque(P)
        print(f"Greenhill P = {P:<8.4f}  M L/EI      = {c.value:.15f}  ref {c.reference:.15f}  "
              f"rel err {c.rel_error:.1e}")
    a = anisotropic_buckling()
    for name, c in (("weak", a.weak), ("strong", a.strong)):
        print(f"anisotropic {name:6s}     P L^2/EI    = {c.value:.15f}  ref {c.reference:.15f}  "
              f"rel err {c.rel_error:.1e}")
    print(f"anisotropic modes out of plane: weak {a.weak_out_of_plane:.1e}, strong {a.strong_out_of_plane:.1e}")
    for support in ref.ELASTICA_SUPPORTS:
        b = elastica_branch(support)
        for p in b.points:
            print(f"elastica {support:14s} P/P_cr = {p['ratio']:.2f}: "
                  + "  ".join(f"{n} {p[n]:.10f} (err {p[n] - p['ref_' + n]:+.1e})"
                              for n in ("alpha", "deflection", "chord")))
        for e in b.events:
            print(f"  event on the branch: {e.kind} at P/P_cr = {e.lam / ref.critical_load_factor(support):.12f}"
                  f" (bracket {e.lam_tol:.1e})")
    print(f"ends meet (2E = K): P/P_cr = {ends_meet_load_ratio():.12f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
