r"""Rods that buckle in 3-D: Greenhill's twisted rod and an anisotropic rod (static3d).

The static3d counterparts of :mod:`verification.builders.columns` (model, units,
scheme and tolerances are described there): the rod lies on the y axis, EI = 1 N m^2,
L = 1 m.  The triad is the rows of C = R_psi R_theta R_phi (II.14, the generated
:func:`generated.rotation.rotation`), a body vector v_b = (v_zeta, v_xi, v_eta) is
C^T v_b in space, the force is (T, Q_xi, Q_eta) and the moment
(GI_p Omega_zeta, EI_xi Omega_xi, EI_eta Omega_eta) (II.11).
"""
from __future__ import annotations

import dataclasses
import functools
import math
import time

import numpy as np
from scipy.sparse.linalg import splu

from generated import static3d
from generated.rotation import rotation, rotation_partials
from solvers import continuation as cont
from solvers.collocation import Discretization
from solvers.problem import BoundaryCondition, Segment, StaticProblem, fix_state

from ..references import statics as ref
from .columns import (EA_STIFF, EI, INTERVALS, LENGTH, LOCATE_TOL, NEWTON_TOL, ORDER, Critical, Setup,
                      critical_by_continuation, unit_vector)

#: Thrusts (N) at which Greenhill's critical torque is found: none, and a tension
#: -pi^2 EI/L^2 (M_cr = 2 sqrt(2) pi EI/L).
GREENHILL_THRUSTS = (0.0, -math.pi ** 2)
#: Torsional rigidity (N m^2) of the 3-D rods: any positive value (the straight rod's
#: buckling loads do not depend on it), chosen different from EI so that no
#: accidental symmetry EI = GI_p helps.
GI_P = 0.7

#: State name -> row of w in static3d.
I3 = static3d.STATE_INDEX


def params_3d(EI_xi: float = EI, EI_eta: float = EI, GI_p: float = GI_P, EA: float = EA_STIFF) -> dict:
    """Every static3d parameter: the rigidities given, no weight, no loads."""
    p = {name: 0.0 for name in static3d.PARAMS}
    p.update(EI_xi=EI_xi, EI_eta=EI_eta, GI_p=GI_p, EA=EA)
    return p


# --- boundary conditions ----------------------------------------------------------- #
def _angles(w: np.ndarray) -> tuple[float, float, float]:
    return w[I3["phi"]], w[I3["theta"]], w[I3["psi"]]


_FORCE = [I3["T"], I3["Q_xi"], I3["Q_eta"]]
_RATE = [I3["Omega_zeta"], I3["Omega_xi"], I3["Omega_eta"]]
_ANGLE = [I3["phi"], I3["theta"], I3["psi"]]


def _stiffness(p: dict) -> np.ndarray:
    """(GI_p, EI_xi, EI_eta): body moment = stiffness * (Omega_zeta, Omega_xi, Omega_eta) (II.11)."""
    return np.array([p["GI_p"], p["EI_xi"], p["EI_eta"]])


def body_moment_is_axial_torque(k: int, cell: cont.ParameterCell, p: dict) -> BoundaryCondition:
    """At s = 0, body component k of the moment equals that of M e_y: m_b[k] = M C[k, 1]."""
    n, stiff = static3d.N, _stiffness(p)

    def res(wa, wb):
        C = rotation(*_angles(wa))
        return stiff[k] * wa[_RATE[k]] - cell.value * C[k, 1]

    def jac(wa, wb):
        dC = rotation_partials(*_angles(wa))[1:]
        g = stiff[k] * unit_vector(n, _RATE[k])
        for a in range(3):
            g[_ANGLE[a]] -= cell.value * dC[a, k, 1]
        return g, np.zeros(n)
    return BoundaryCondition(res, jac, f"m_body[{k}](a) = M C[{k}, 1]")


def spatial_force_y(cell: cont.ParameterCell) -> BoundaryCondition:
    """At s = L, F . e_y = sum_k C[k, 1] (T, Q_xi, Q_eta)[k] = -P."""
    n = static3d.N

    def res(wa, wb):
        C = rotation(*_angles(wb))
        return float(C[:, 1] @ wb[_FORCE]) + cell.value

    def jac(wa, wb):
        partials = rotation_partials(*_angles(wb))
        C, dC = partials[0], partials[1:]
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
        C = rotation(*_angles(wb))
        return float(C[:, j] @ (stiff * wb[_RATE]))

    def jac(wa, wb):
        partials = rotation_partials(*_angles(wb))
        C, dC = partials[0], partials[1:]
        g = np.zeros(n)
        g[_RATE] = C[:, j] * stiff
        for a in range(3):
            g[_ANGLE[a]] = dC[a, :, j] @ (stiff * wb[_RATE])
        return np.zeros(n), g
    return BoundaryCondition(res, jac, f"m_{'xyz'[j]}(b) = 0")


def twisted_rod_problem(P_cell: cont.ParameterCell, M_cell: cont.ParameterCell, p: dict) -> StaticProblem:
    """static3d rod on the y axis, ball-jointed at both ends, thrust P and axial torque M.

    Greenhill's end-torque model (:data:`verification.references.statics.GREENHILL_TORQUE_MODEL`, with the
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
    w[I3["T"]] = -P
    w[I3["phi"]] = math.pi / 2
    w[I3["Omega_zeta"]] = M / p["GI_p"]
    w[I3["psi"]] = M / p["GI_p"] * s
    w[I3["y"]] = w[I3["s_star"]] = (1.0 - P / p["EA"]) * s
    return disc.pack(w)


# =========================================================================== #
# the computations (cached: the cases and the tests share them)               #
# =========================================================================== #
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
    return critical_by_continuation(setup, U0, 0.0, 0.5, 1.0, 2.0 * math.pi ** 2, reference, test="eig")


@functools.lru_cache(maxsize=None)
def greenhill_torque(P: float = 0.0, intervals: int = INTERVALS, order: int = ORDER) -> Critical:
    """Critical axial torque M L/EI of the isotropic rod under thrust P, continuation in M."""
    setup = rod_setup(EI, EI, "M", P, intervals, order)
    reference = ref.greenhill_critical_torque(P, EI, LENGTH)
    U0 = straight_rod(setup.disc, P, 0.0, setup.params)
    return critical_by_continuation(setup, U0, 0.0, 0.5, 1.0, 6.0 * math.pi, reference, test="eig")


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
    return float(np.max(np.abs(v[I3["x"]]))), float(np.max(np.abs(v[I3["z"]])))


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
