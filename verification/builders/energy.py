r"""Free oscillations of a tensioned beam followed in energy (seed II.112, II.120-II.133, II.16).

A scene started on a sum of its linear modes (``riser modes``), W(0) = W_rest + eps sum_k Re w_k,
dW/dt(0) = eps sum_k Re(lambda_k w_k), is integrated by the time solver with **fixed steps**
dt = T_1 / steps_per_period (T_1 the period of mode 1), through the code ``riser simulate`` runs
(:func:`analysis.dynamic_setup`: the scene's dynamic variant, segments and end conditions;
:func:`solvers.dynamics.integrate` with the scene's order and rho_inf, the seeded state settled
first, as in :func:`verification.builders.oscillations.free_oscillation`).  At every step the
energy balance of :class:`analysis.energy.EnergyBalance` is taken on the solution's own
collocation polynomials: E (kinetic, rotary, strain, bending, weight), the work of the end
forces and the work of the small-strain moment balance (II.2), P_e.

The scenes are :func:`verification.builders.user_path.string_text`'s vertical tube pinned at both
ends, in air under full gravity (so that the weight's potential is in the balance), with drag,
damping, current and internal flow absent:

* :data:`BEAM`: the tensioned beam of ``dynamics.time.tensioned_beam`` (EA/T = 200, strain
  e ~ 0.005), where P_e, of relative order e of the bending energy, is visible;
* :data:`STIFF_BEAM`: the same beam with EA 1000 times larger and the stretch 1000 times smaller
  (the same tension and modes in bending, e ~ 5e-6): P_e is 1000 times smaller, and E alone is
  the conserved energy to 1e-8 of the motion's.

Units SI: J, s, m.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

import analysis
from analysis.energy import EnergyBalance, energy
from solvers.dynamics import integrate

from .oscillations import rest_state, with_dynamics
from .user_path import string_text

#: The tensioned beam (SI): L [m], EA [N], EI [N m^2], mass [kg/m], stretch [m]: T ~ EA stretch / L = 1 kN.
BEAM = dict(L=10.0, EA=2.0e5, EI=5.0e3, mass=5.0, stretch=0.05)
#: The same tension with e 1000 times smaller (its axial modes, 30 times faster, are not excited by a
#: bending mode to first order).
STIFF_BEAM = dict(L=10.0, EA=2.0e8, EI=5.0e3, mass=5.0, stretch=5.0e-5)
BEAMS = {"beam": BEAM, "stiff": STIFF_BEAM}
#: Gravity (m/s^2) of each scene: full, or negligible (string_text's default: m g L = 5e-5 N).
GRAVITIES = {"beam": 9.81, "stiff": 9.81, "weightless": 1e-6, "stiff_weightless": 1e-6}
BEAMS["weightless"] = BEAM
BEAMS["stiff_weightless"] = STIFF_BEAM
#: Collocation order in s (the statics' own: the rest state is the statics' solution on its mesh).
ORDER = 6
#: Largest displacement of the seeded mode 1 (m): 1e-4 L; mode k gets AMPLITUDE omega_1 / omega_k, the
#: same energy (the kinetic energy of a mode is 1/2 m omega^2 eps^2 times its shape's mean square).
AMPLITUDE = 1e-3
#: Modes asked of ``riser modes`` (the seeds are among them).
N_MODES = 5


def beam_scene(beam: str, rho_inf: float, surge: tuple | None = None):
    """The scene of :data:`BEAMS` [beam] with ``[dynamics] rho_inf`` and order :data:`ORDER`; with ``surge`` =
    (amplitude m, period s, ramp s) the top surges (``[dynamics.top_motion]``, scenes/README.md)."""
    text = with_dynamics(string_text(**BEAMS[beam], gravity=GRAVITIES[beam]), rho_inf=float(rho_inf), order=ORDER)
    if surge is not None:
        amplitude, period, ramp = (float(x) for x in surge)
        text += (f"[dynamics.top_motion]\nramp = {ramp!r}\n[[dynamics.top_motion.harmonics]]\n"
                 f'dof = "surge"\namplitude = {amplitude!r}\nperiod = {period!r}\n')
    return analysis.parse_scene(text, f"{beam}_energy.toml")


@functools.lru_cache(maxsize=None)
def _base(beam: str, surge: tuple | None = None):
    """(statics, modes) of the beam (they do not depend on rho_inf; the scene they hold carries the surge,
    which the dynamic set-up reads from it)."""
    scene = beam_scene(beam, 1.0, surge)
    statics = analysis.solve_scene(scene)
    if not statics.result.success:
        raise RuntimeError(f"{scene.name}: statics did not converge: {statics.result.message}")
    modes = analysis.scene_modes(scene, n_modes=N_MODES, static=statics)
    if not modes.success:
        raise RuntimeError(f"{scene.name}: riser modes failed: {modes.message}")
    return statics, modes


@dataclasses.dataclass(frozen=True)
class EnergyRun:
    """One fixed-step run and its energy balance.

    Attributes
    ----------
    beam : str
    rho_inf : float
    seeds : tuple of int
        0-based modes seeded, each with amplitude :data:`AMPLITUDE`.
    omegas : tuple of float
        Their circular frequencies Im lambda (rad/s).
    period : float
        T_1 (s), the period of mode 1.
    dt : float
        The fixed step (s).
    times : ndarray, shape (K,)
        t_0 = 0 and every step's end (s).
    parts : dict of str -> ndarray (K,)
        :meth:`analysis.energy.EnergyBalance.arrays` (J).
    rest : float
        E of the rest state (J).
    top_displacement : ndarray, shape (K,)
        |X_top(t) - X_top(0)| (m): how far the top's position states move, its velocity being held
        at zero (in place of its position, ``riser simulate``'s end conditions).
    message : str
        The integrator's.
    wall_time : float
        s.
    """

    beam: str
    rho_inf: float
    seeds: tuple
    omegas: tuple
    period: float
    dt: float
    times: np.ndarray
    parts: dict
    rest: float
    top_displacement: np.ndarray
    message: str
    wall_time: float

    @property
    def oscillation(self) -> np.ndarray:
        """E(t) - E_rest (K,) (J): the energy of the motion."""
        return self.parts["total"] - self.rest

    @property
    def balanced(self) -> np.ndarray:
        """E(t) - E_rest - end work + work of P_e (K,) (J): the model's conserved energy of the motion."""
        return self.oscillation - self.parts["end_work"] + self.parts["defect_work"]

    @property
    def steps(self) -> int:
        return len(self.times) - 1


@functools.lru_cache(maxsize=None)
def energy_run(beam: str, rho_inf: float, seeds: tuple = (0, 1), steps_per_period: int = 100,
               periods: float = 2.0, amplitude: float = AMPLITUDE, surge: tuple | None = None) -> EnergyRun:
    """``beam`` started in ``seeds`` and integrated ``periods`` periods of mode 1 with the fixed step
    T_1 / ``steps_per_period`` at the scene's rho_inf; with ``surge`` (:func:`beam_scene`) its top surging.

    Raises
    ------
    RuntimeError
        The statics, the modes or the run failed.
    """
    statics, modes = _base(beam, surge)
    scene = beam_scene(beam, rho_inf, surge)
    period = modes.modes[0].period
    settings = analysis.simulation_settings(scene, periods * period)
    setup = analysis.dynamic_setup(scene, statics, settings)
    rest, s = rest_state(setup, setup.mesh, settings.order)
    w0, v0 = rest.copy(), np.zeros_like(rest)
    omega_1 = modes.modes[0].eigenvalue.imag
    for k in seeds:
        lam, wk = complex(modes.modes[k].eigenvalue), modes.state(k, s)
        eps = amplitude * omega_1 / lam.imag
        w0 = w0 + eps * wk.real
        v0 = v0 + eps * (lam * wk).real
    balance = EnergyBalance(setup.discretisation)
    rows = [setup.module.STATE_INDEX[c] for c in ("x", "y", "z") if c in setup.module.STATE_INDEX]
    top = []

    def observe(t, w, v):
        balance(t, w, v)
        top.append(w[rows, -1].copy())
    steps = int(round(periods * steps_per_period))
    dt = settings.duration / steps
    result = integrate(setup.problem, setup.mesh, w0, settings.duration, v0=v0, order=settings.order,
                       rho_inf=settings.rho_inf, dt=dt, adaptive=False, settle=setup.at_rest,
                       output_times=[0.0], observer=observe, step_observer=observe,
                       max_steps=steps + 1)
    if not result.success:
        raise RuntimeError(f"{scene.name}: the run from modes {[k + 1 for k in seeds]} failed: {result.message}")
    e_rest = energy(setup.discretisation, 0.0, rest, np.zeros_like(rest)).total
    return EnergyRun(beam, float(settings.rho_inf), tuple(seeds),
                     tuple(float(modes.modes[k].eigenvalue.imag) for k in seeds), float(period), float(dt),
                     np.array(balance.times), balance.arrays(), float(e_rest),
                     np.linalg.norm(np.array(top) - top[0], axis=1), result.message, float(result.wall_time))


def relative_drift(run: EnergyRun) -> float:
    """max_t |B(t) - B(0)| / B(0), B the balanced energy of the motion (:attr:`EnergyRun.balanced`)."""
    b = run.balanced
    return float(np.max(np.abs(b - b[0])) / b[0])


def extrapolated_remainder(coarse: EnergyRun, fine: EnergyRun) -> float:
    """max_t |(4 R_fine - R_coarse) / 3| / B(0), R = B(t) - B(0), at the coarse run's times (the fine
    run has half its step): the balance with its dt^2 term removed (Richardson), which a missing or
    wrong term of the balance leaves at a size independent of dt."""
    if fine.steps != 2 * coarse.steps:
        raise ValueError(f"expected the fine run to have twice the steps, got {coarse.steps} and {fine.steps}")
    rc = coarse.balanced - coarse.balanced[0]
    rf = (fine.balanced - fine.balanced[0])[::2]
    return float(np.max(np.abs((4.0 * rf - rc) / 3.0)) / coarse.balanced[0])


def fitted_decay_rate(run: EnergyRun, start: float, omega_h: float, harmonics: int = 2) -> float:
    """The energy decay rate r (1/s) of a one-mode run: the slope of the least-squares fit
    ln B(t) ~ a + r t + sum_h (c_h cos 2 h omega_h t + d_h sin 2 h omega_h t) over t >= start.

    The harmonics of 2 omega_h (omega_h the scheme's frequency of the mode, rad/s) take up the
    energy's oscillation at twice the mode's frequency, the O((omega dt)^2) part of E that the
    scheme exchanges back and forth within a period (it does not decay secularly).
    """
    keep = run.times >= start
    t = run.times[keep]
    columns = [np.ones_like(t), t] + [f(2.0 * h * omega_h * t) for h in range(1, harmonics + 1)
                                      for f in (np.cos, np.sin)]
    coef, *_ = np.linalg.lstsq(np.column_stack(columns), np.log(run.balanced[keep]), rcond=None)
    return float(coef[1])


def observed_orders(drifts) -> list[float]:
    """log2 of the ratios of successive drifts, each for the step halved: (len - 1,)."""
    d = np.asarray(drifts, dtype=float)
    return [float(math.log2(a / b)) for a, b in zip(d[:-1], d[1:])]
