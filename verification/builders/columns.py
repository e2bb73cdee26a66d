r"""Columns that buckle: the static2d problems, their continuation set-ups, and the
critical loads and post-buckled branches found on them.

Every computation runs the static collocation discretisation (:class:`solvers.collocation.
Discretization`, Lobatto IIIA) under :mod:`solvers.continuation`; the cases of
:mod:`verification.cases.limits` compare the results with the closed forms of
:mod:`verification.references.statics` (sources there and in
``/work/shared/REFERENCES.md``).  The twisted and anisotropic rods (static3d) are
in :mod:`verification.builders.rods`.  Units: EI = 1 N m^2 and L = 1 m, so that a
load in newtons *is* P L^2/EI, a weight in N/m is q L^3/EI and a torque in N m is
M L/EI.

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

from generated import static2d
from solvers import continuation as cont
from solvers.collocation import Discretization
from solvers.problem import BoundaryCondition, Segment, StaticProblem, fix_state

from ..references import statics as ref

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

#: State name -> row of w in static2d.
I2 = static2d.STATE_INDEX


# =========================================================================== #
# parameters and boundary conditions                                          #
# =========================================================================== #
def params_2d(EI_eta: float = EI, EA: float = EA_STIFF, W: float = 0.0) -> dict:
    """Every static2d parameter: the rigidities and weight given, all loads zero."""
    p = {name: 0.0 for name in static2d.PARAMS}
    p.update(EI_eta=EI_eta, EA=EA, W=W)
    return p


def unit_vector(n: int, i: int) -> np.ndarray:
    """The i-th unit vector of R^n, shape (n,): the gradient of a condition on one state."""
    e = np.zeros(n)
    e[i] = 1.0
    return e


# --- 2-D columns ---------------------------------------------------------------- #
def dead_load_tension(cell: cont.ParameterCell) -> BoundaryCondition:
    """T(L) + P sin(phi(L)) = 0: the tangential component of the dead load -P e_y."""
    n, iT, ip = static2d.N, I2["T"], I2["phi"]

    def jac(wa, wb):
        return np.zeros(n), unit_vector(n, iT) + cell.value * math.cos(wb[ip]) * unit_vector(n, ip)
    return BoundaryCondition(lambda wa, wb: wb[iT] + cell.value * math.sin(wb[ip]), jac, "T(b) = -P sin(phi)")


def dead_load_shear(cell: cont.ParameterCell) -> BoundaryCondition:
    """Q_xi(L) + P cos(phi(L)) = 0: the normal component of the dead load -P e_y."""
    n, iQ, ip = static2d.N, I2["Q_xi"], I2["phi"]

    def jac(wa, wb):
        return np.zeros(n), unit_vector(n, iQ) - cell.value * math.sin(wb[ip]) * unit_vector(n, ip)
    return BoundaryCondition(lambda wa, wb: wb[iQ] + cell.value * math.cos(wb[ip]), jac, "Q_xi(b) = -P cos(phi)")


def vertical_end_force(cell: cont.ParameterCell) -> BoundaryCondition:
    """F_y(L) = T sin(phi) + Q_xi cos(phi) = -P: the load through a roller on the y axis."""
    n, iT, iQ, ip = static2d.N, I2["T"], I2["Q_xi"], I2["phi"]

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
    w[I2["T"]] = -P - W * (LENGTH - s)
    w[I2["phi"]] = math.pi / 2
    w[I2["y"]] = s + (-P * s - W * (LENGTH * s - s ** 2 / 2)) / EA
    w[I2["s_star"]] = w[I2["y"]]
    return disc.pack(w)


# =========================================================================== #
# the computations (cached: the cases and the tests share them)               #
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


def critical_by_continuation(setup: Setup, U0, lam0: float, dlam: float, dlam_max: float, lam_max: float,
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
    return critical_by_continuation(setup, straight_column(setup.disc, 0.0, EA), 0.0, 0.5, 2.0, 60.0,
                                     ref.critical_load_factor(support))


@functools.lru_cache(maxsize=None)
def heavy_column_critical_load(intervals: int = INTERVALS, order: int = ORDER) -> Critical:
    """q L^3/EI of the heavy column, by natural continuation in the weight W (a PARAM)."""
    setup = column_setup("heavy", EA_STIFF, intervals, order)
    return critical_by_continuation(setup, straight_column(setup.disc, 0.0, EA_STIFF), 0.0, 0.5, 2.0, 30.0,
                                     ref.heavy_column_critical_load())


@dataclasses.dataclass
class ElasticaBranch:
    """The first post-buckled branch, at the requested loads, with every point's states.

    Attributes
    ----------
    support : str
    critical : Critical
    points : list of dict
        Per load ratio: ``ratio``, and ``alpha``, ``deflection``, ``chord`` (numerical)
        with ``ref_*`` the closed forms (dimensionless: rad, /L).
    setup : Setup
        The column's discretised problem (``setup.disc.unpack`` gives a point's states).
    result : solvers.continuation.ContinuationResult
        The continuation itself: ``result.points`` every corrected point,
        ``result.targets`` those at exactly r P_cr, each with its unknowns ``U`` and
        ``observables``; the figures of the elastica cases are drawn from them.
    P_cr : float
        The closed-form critical load the ratios refer to (N).
    wall_time : float
    """

    support: str
    critical: Critical
    points: list
    setup: Setup
    result: cont.ContinuationResult
    P_cr: float
    wall_time: float

    @property
    def events(self) -> list:
        """Bifurcations and folds detected along the post-buckled branch."""
        return self.result.events

    def max_error(self, name: str) -> float:
        return max(abs(p[name] - p["ref_" + name]) for p in self.points)


def elastica_observables(disc: Discretization, support: str):
    """(U, lam) -> {alpha, deflection, chord}: end slope at s = 0 and mid-span |x|/L
    (pinned-pinned), or tip rotation and tip |x|/L (clamped-free); y(L)/L."""
    mid = int(np.argmin(np.abs(disc.s - LENGTH / 2)))
    if not math.isclose(disc.s[mid], LENGTH / 2, abs_tol=1e-12 * LENGTH):
        raise ValueError("the mesh needs a point at s = L/2 (an even number of intervals)")
    ix, iy, ip = I2["x"], I2["y"], I2["phi"]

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
        max_ratio = 1.05 * ref.ends_meet_load_ratio() if support == "pinned-pinned" else 1.02 * max(ratios)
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
    return ElasticaBranch(support, crit, points, setup, res, P_cr, time.perf_counter() - t0)
