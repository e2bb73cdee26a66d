r"""The mechanical energy of a dynamic state and its balance (seed II.112-II.116, II.120-II.133, App. C).

Multiplying the dynamic equations by the velocities and integrating along s gives
the energy balance of the model.  In the planar system (II.121-II.130), with
e = T/EA (II.13, C.21), the force balances

    T_s - Omega Q - W sin(phi) = m (v_zeta,t - omega v_xi),
    Q_s + Omega T - W cos(phi) = m (v_xi,t + omega v_zeta),

the moment balance (EI Omega)_s + Q = J omega_t and the compatibility rows
v_zeta,s - Omega v_xi = T_t/EA, v_xi,s + Omega v_zeta = (1 + e) omega, omega_s = Omega_t
(drag, moments and internal flow off: F_H = M_H = 0, c = 0; the damping of
:mod:`derivation.damping` in D) give

    d/dt E = [v . F + omega . M]_a^b - P_e - D,    P_e = integral e (zeta x F) . omega ds,

with D >= 0 the power of the structural and seabed damping (:func:`damping_power`), and
with the energy (J) E = kinetic + rotary + strain + bending + torsion + weight, per unit
unstretched length s:

* kinetic 1/2 m |v|^2 + 1/2 m_a (v_xi^2 + v_eta^2): the mass m (II.93) on the whole velocity,
  the added mass m_a = C_a rho_w pi D_m^2 / 4 of the strip loads on its normal part, as the
  generated A puts them on the accelerations (II.33-II.35);
* rotary 1/2 (J_zeta omega_zeta^2 + J_xi omega_xi^2 + J_eta omega_eta^2) (II.97-II.99);
* strain T^2 / (2 EA): the model's tension-strain law T = EA e (C.21; assumption 3);
* bending 1/2 (EI_xi Omega_xi^2 + EI_eta Omega_eta^2) (M = EI Omega, A.9, A.10) and torsion
  1/2 GI_p Omega_zeta^2 (II.11);
* weight: the potential of the effective weight and buoyancy, W y with the model's W (II.8);
  with the strip loads W = W_dry - rho_w g A_o below the surface y <= h_w, whose potential is
  W_dry y - rho_w g A_o min(y, h_w); and 1/2 k_b (y_b - y)^2 where the riser presses into
  the seabed (its elastic contact force).

F = (T, Q_xi, Q_eta) and M = (GI_p Omega_zeta, EI_xi Omega_xi, EI_eta Omega_eta) are the end
forces and moments in body components, v and omega the end velocities.  Along a run the end
power is taken on the end's motion as its position and angle states make it, F . dX + M . dtheta
per step (:func:`end_work_increment`): where the velocity is prescribed in place of a position
(``riser simulate``'s top) the scheme's positions drift from the velocities' integral, and the
tension works on that drift (see :func:`end_work_increment`).

P_e is the model's own: the moment balance of the seed carries zeta x F where the exact
balance of a stretched rod has r_s x F = (1 + e) zeta x F (the small-strain model drops terms
of relative order e, II.2), so the shear force does work (1 + e) Q omega on the rotation in
the force balance and Q omega in the moment balance; the difference is P_e, of relative
order e of the bending part of the motion.  The added mass on the normal acceleration alone
leaves m_a omega (v_zeta v_xi + ...) in the balance (the Munk moment the strip model omits),
cubic in the motion; the internal-flow terms (c != 0) carry energy in and out with the flow.

:func:`energy` evaluates E on the solution's own collocation polynomials at the Gauss
points of every mesh interval (:meth:`solvers.dynamics.StepDiscretization.gauss_states`),
exact for the quadratic terms; :class:`EnergyBalance` follows E, the work of the end forces
and the work of P_e along a run.  The 3-D terms (torsion, the second bending axis, omega =
E(theta) theta_t at the ends) follow the same derivation; the verification cases
(``dynamics.energy.*``) run the planar system, in air (no added mass, no seabed).

Units SI: J, W (power), s in m, t in s.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from generated.rotation import rotation

from .linearise import _rate_matrix

_ANGLES = ("phi", "theta", "psi")
#: Parts of E, in the order of :class:`EnergyParts`.
PARTS = ("kinetic", "rotary", "strain", "bending", "torsion", "weight", "seabed")


@dataclasses.dataclass(frozen=True)
class EnergyParts:
    """The parts of the mechanical energy of one state (J); see the module docstring."""

    kinetic: float
    rotary: float
    strain: float
    bending: float
    torsion: float
    weight: float
    seabed: float

    @property
    def total(self) -> float:
        return float(sum(getattr(self, name) for name in PARTS))

    def as_dict(self) -> dict[str, float]:
        return {**{name: float(getattr(self, name)) for name in PARTS}, "total": self.total}


def _row(u: np.ndarray, st: dict, name: str) -> np.ndarray:
    return u[st[name]] if name in st else np.zeros(u.shape[1])


def _param(p: dict, name: str, default: float = 0.0):
    return p[name] if name in p else default


def check_model(module) -> None:
    """Refuse a variant whose tension-strain law is not T = EA e (C.21): its strain energy differs.

    Raises
    ------
    ValueError
    """
    law = getattr(module, "FEATURES", {}).get("tension_strain", "C.21")
    if law != "C.21":
        raise ValueError(f"energy of {getattr(module, 'NAME', '?')}: the strain energy is written for T = EA e "
                         f"(C.21), the variant has {law}")


def added_mass(p: dict):
    """m_a = C_a rho_w pi D_m^2 / 4 (kg/m) of the strip loads (0 without them), scalar or (Q,)."""
    if "C_a" not in p:
        return 0.0
    return p["C_a"] * p["rho_w"] * math.pi * p["D_m"] ** 2 / 4.0


def weight_potential(p: dict, y: np.ndarray) -> np.ndarray:
    """Potential per length (J/m) of the effective weight at elevations y (Q,): W y, or with the
    strip loads W_dry y - rho_w g A_o min(y, h_w) (buoyancy below the surface only, II.8)."""
    if "W" in p:
        return p["W"] * y
    if "W_R" in p:
        dry = p["W_R"] + _param(p, "rho_i") * p["g"] * _param(p, "A_i") + _param(p, "W_b") - _param(p, "B_b")
        return dry * y - p["rho_w"] * p["g"] * p["A_o"] * np.minimum(y, p["h_w"])
    return np.zeros_like(y)


def energy_density(module, u: np.ndarray, p: dict) -> dict[str, np.ndarray]:
    """The parts of the energy per unit length (J/m) at states u (N, Q) with parameters p (scalars or (Q,)):
    name -> (Q,), the names of :data:`PARTS`."""
    st = module.STATE_INDEX
    v2 = sum(_row(u, st, n) ** 2 for n in ("v_zeta", "v_xi", "v_eta"))
    vn2 = sum(_row(u, st, n) ** 2 for n in ("v_xi", "v_eta"))
    zero = np.zeros(u.shape[1])
    y = u[st["y"]]
    seabed = zero
    if "k_seabed" in p:
        seabed = 0.5 * p["k_seabed"] * np.maximum(p["y_seabed"] - y, 0.0) ** 2
    return {
        "kinetic": 0.5 * p["m"] * v2 + 0.5 * added_mass(p) * vn2,
        "rotary": 0.5 * sum(_param(p, f"J_{a}") * _row(u, st, f"omega_{a}") ** 2 for a in ("zeta", "xi", "eta")),
        "strain": 0.5 * u[st["T"]] ** 2 / p["EA"],
        "bending": 0.5 * sum(_param(p, f"EI_{a}") * _row(u, st, f"Omega_{a}") ** 2 for a in ("xi", "eta")),
        "torsion": 0.5 * _param(p, "GI_p") * _row(u, st, "Omega_zeta") ** 2 + zero,
        "weight": weight_potential(p, y) + zero,
        "seabed": seabed + zero,
    }


def energy(disc, t: float, w: np.ndarray, v: np.ndarray) -> EnergyParts:
    """E of the states w (N, P) with rates v (N, P) at time t (J): the densities of
    :func:`energy_density` integrated on the solution's collocation polynomials by the Gauss rule of
    every interval (:meth:`~solvers.dynamics.StepDiscretization.gauss_states`, ``disc`` the run's
    StepDiscretization)."""
    check_model(disc.module)
    _, weights, u, p = disc.gauss_states(t, w, v)
    dens = energy_density(disc.module, u, p)
    return EnergyParts(**{name: float(weights @ dens[name]) for name in PARTS})


def _state(module, w_end: np.ndarray, name: str) -> float:
    return float(w_end[module.STATE_INDEX[name]]) if name in module.STATE_INDEX else 0.0


def _at(p: dict, k: int) -> dict:
    return {name: (value if np.ndim(value) == 0 else np.asarray(value)[k]) for name, value in p.items()}


def end_loads(module, w_end: np.ndarray, p_end: dict) -> tuple[np.ndarray, np.ndarray]:
    """(F, M) at one end from its states w_end (N,) and parameters p_end: the internal force
    F = C^T (T, Q_xi, Q_eta) in inertial components (C of II.14, rows zeta, xi, eta; N, shape (3,)) and
    the internal moment M = (GI_p Omega_zeta, EI_xi Omega_xi, EI_eta Omega_eta) in body components
    (N m, shape (3,))."""
    get = functools.partial(_state, module, w_end)
    C = rotation(*[get(a) for a in _ANGLES])
    F = C.T @ np.array([get("T"), get("Q_xi"), get("Q_eta")])
    par = {name: float(np.ravel(value)[0]) for name, value in p_end.items()}
    M = np.array([par.get("GI_p", 0.0) * get("Omega_zeta"), par.get("EI_xi", 0.0) * get("Omega_xi"),
                  par.get("EI_eta", 0.0) * get("Omega_eta")])
    return F, M


def end_work_increment(disc, w0: np.ndarray, w1: np.ndarray) -> float:
    """The work (J) of the end forces and moments on the riser over one step from the states w0 to w1 (N, P):
    sum over the ends of +-(F . dX + M . dTheta), F and M (:func:`end_loads`) at the mean state
    (w0 + w1)/2 -- the state at which the midpoint rule (rho_inf = 1) solves its step -- and dX, dTheta the
    changes of the end's position and angles (E(theta) dtheta in 3-D, dphi in the plane, II.31); + at the
    top (last point), - at the bottom (the end applies minus the internal force there).

    The end's motion is that of its position and angle states, what the riser's shape does there, not
    its velocity states: a scheme whose rates drift from its velocities (rho_inf < 1, the top's
    velocity prescribed in place of its position) moves the end, and the force works on that.  With
    dX the exact change the quadrature is exact for a constant force (a tension on a drifting end),
    second order in dt for a varying one.
    """
    module = disc.module
    mean = 0.5 * (w0 + w1)
    p = disc.params_at(mean)
    total = 0.0
    for k, sign in ((w0.shape[1] - 1, 1.0), (0, -1.0)):
        F, M = end_loads(module, mean[:, k], _at(p, k))
        dX = np.array([_state(module, w1[:, k], c) - _state(module, w0[:, k], c) for c in ("x", "y", "z")])
        dangles = np.array([_state(module, w1[:, k], a) - _state(module, w0[:, k], a) for a in _ANGLES])
        if "z" in module.STATE_INDEX:
            dtheta = _rate_matrix(module, mean[:, k]) @ dangles
        else:
            dtheta = np.array([0.0, 0.0, dangles[0]])
        total += sign * float(F @ dX + M @ dtheta)
    return total


def moment_defect_power(disc, t: float, w: np.ndarray, v: np.ndarray) -> float:
    """P_e = integral (T/EA) (zeta x F) . omega ds (W) of the states w (N, P) with rates v (N, P): the power
    the small-strain moment balance leaves unbalanced (module docstring); zero for the cable (no moment
    balance).  (zeta x F) . omega = Q_xi omega_eta - Q_eta omega_xi."""
    st = disc.module.STATE_INDEX
    if "Q_xi" not in st:
        return 0.0
    _, weights, u, p = disc.gauss_states(t, w, v)
    arm = _row(u, st, "Q_xi") * _row(u, st, "omega_eta") - _row(u, st, "Q_eta") * _row(u, st, "omega_xi")
    return float(weights @ (u[st["T"]] / p["EA"] * arm))


def damping_power(disc, t: float, w: np.ndarray, v: np.ndarray) -> float:
    """D (W), the power the structural and seabed damping of the variant (:mod:`derivation.damping`)
    take from the riser at the states w (N, P): the integral along s of c_Delta |v|^2 + c_Theta |omega|^2
    + c_seabed y_t^2 where y < y_seabed, y_t = (C^T v)_y the vertical velocity (II.29); 0 without damping.
    (-Delta . v - Theta . omega and the seabed's -F . R_t: each force is minus its coefficient times the
    velocity it works on, so D >= 0.)  ``v`` is not used: the velocities are states."""
    st, p_names = disc.module.STATE_INDEX, set(disc.module.PARAMS)
    if not {"c_Delta", "c_Theta", "c_seabed"} & p_names:
        return 0.0
    _, weights, u, p = disc.gauss_states(t, w, v)
    vel = [_row(u, st, n) for n in ("v_zeta", "v_xi", "v_eta")]
    density = np.zeros(u.shape[1])
    if "c_Delta" in p:
        density = density + p["c_Delta"] * sum(x ** 2 for x in vel)
    if "c_Theta" in p:
        density = density + p["c_Theta"] * sum(_row(u, st, f"omega_{a}") ** 2 for a in ("zeta", "xi", "eta"))
    if "c_seabed" in p:
        angles = [_row(u, st, a) for a in _ANGLES]
        y_t = np.array([rotation(*abc)[:, 1] @ np.array(vv) for abc, vv in zip(zip(*angles), zip(*vel))])
        density = density + p["c_seabed"] * np.where(u[st["y"]] < p["y_seabed"], y_t ** 2, 0.0)
    return float(weights @ density)


def damping_work_increment(disc, t0: float, w0: np.ndarray, t1: float, w1: np.ndarray) -> float:
    """The energy (J) the damping takes over one step: (t1 - t0) D at the mean state (as
    :func:`defect_work_increment`)."""
    dt = t1 - t0
    return dt * damping_power(disc, 0.5 * (t0 + t1), 0.5 * (w0 + w1), (w1 - w0) / dt)


def defect_work_increment(disc, t0: float, w0: np.ndarray, t1: float, w1: np.ndarray) -> float:
    """The work (J) of P_e over one step from (t0, w0) to (t1, w1), states (N, P): (t1 - t0) P_e at the mean
    state (w0 + w1)/2 with the mean rate (w1 - w0)/(t1 - t0) (the midpoint rule's state and rate at
    rho_inf = 1; the rate only shapes the polynomial between the points)."""
    dt = t1 - t0
    return dt * moment_defect_power(disc, 0.5 * (t0 + t1), 0.5 * (w0 + w1), (w1 - w0) / dt)


@dataclasses.dataclass
class EnergyBalance:
    """E, the work of the end forces and the work of P_e along a run, step by step.

    Call it as the ``step_observer`` of :func:`solvers.dynamics.integrate` and once with the
    initial state (the ``observer`` at t0).  The works are summed step by step at the step's mean
    state (:func:`end_work_increment`, :func:`defect_work_increment`): symmetric rules, second order
    like the scheme with no odd terms, from the states alone -- at rho_inf = 1 the scheme's rates
    carry its undamped parasitic root (-1 per step), which a quadrature through them (a Hermite
    mid-step state) picks up: measured, the work of P_e under a surging top then grew with t and
    with 1/dt.

    Attributes
    ----------
    disc : StepDiscretization
    times : list of float
        t_k (s).
    parts : list of EnergyParts
        E(t_k).
    end_work, defect_work : list of float
        integral_0^t_k of end_power dt and of P_e dt (J).
    damping_work : list of float
        integral_0^t_k of D dt (J), the energy the structural and seabed damping took
        (:func:`damping_power`; zeros without damping).
    """

    disc: object
    times: list = dataclasses.field(default_factory=list)
    parts: list = dataclasses.field(default_factory=list)
    end_work: list = dataclasses.field(default_factory=list)
    defect_work: list = dataclasses.field(default_factory=list)
    damping_work: list = dataclasses.field(default_factory=list)
    _last: tuple | None = None

    def __call__(self, t: float, w: np.ndarray, v: np.ndarray) -> None:
        t = float(t)
        if self._last is None:
            self.end_work.append(0.0)
            self.defect_work.append(0.0)
            self.damping_work.append(0.0)
        else:
            t0, w0 = self._last
            dt = t - t0
            self.end_work.append(self.end_work[-1] + end_work_increment(self.disc, w0, w))
            self.defect_work.append(self.defect_work[-1] + defect_work_increment(self.disc, t0, w0, t, w))
            self.damping_work.append(self.damping_work[-1] + damping_work_increment(self.disc, t0, w0, t, w))
        self._last = (t, w.copy())
        self.times.append(t)
        self.parts.append(energy(self.disc, t, w, v))

    def arrays(self) -> dict[str, np.ndarray]:
        """t (K,), every part of E, total, end_work and defect_work (K,) each."""
        out = {"t": np.array(self.times)}
        for name in PARTS:
            out[name] = np.array([getattr(x, name) for x in self.parts])
        out["total"] = np.array([x.total for x in self.parts])
        out["end_work"] = np.array(self.end_work)
        out["defect_work"] = np.array(self.defect_work)
        out["damping_work"] = np.array(self.damping_work)
        return out

    def change(self, balanced: bool = False) -> np.ndarray:
        """E(t) - E(0) - end work (K,) (J); with ``balanced`` also + the work of P_e and + the energy the
        damping took (the model's own balance, zero up to the discretisation)."""
        a = self.arrays()
        out = a["total"] - a["total"][0] - a["end_work"]
        return out + a["defect_work"] + a["damping_work"] if balanced else out
