"""Area ``dynamics``, the time-domain solver: an axial wave in a taut bar against d'Alembert.

Registered by :func:`verification.cases.dynamics.register_cases`.  The bar and
its velocity step are :mod:`verification.builders.time_domain`'s (L = 100 m,
c = sqrt(EA/m) = 1000 m/s, a ramped step v = 0.1 m/s over t_r = 0.04 s at the
top, the bottom fixed), simulated by ``riser simulate``'s code with the scene
defaults (order 4, tol 1e-4); the reference is d'Alembert's solution of the
wave equation the riser equations reduce to on a straight bar (seed II.1,
II.9, II.13, II.40; :mod:`verification.references.waves`).

* ``dynamics.waves.axial_bar`` (rho_inf = 0.5, the default): the front's half
  height at mid-length at L/(2c) + t_r/2, at the fixed end (the doubled step's
  half height, m c v) at L/c + t_r/2, the wave reflected there back at
  mid-length (1.5 m c v) at 3L/(2c) + t_r/2; the tension step m c v behind the
  front at mid-length and 2 m c v at the fixed end after the reflection (the
  doubling).  A time's tolerance is the phase lag the discretisations allow
  over the distance travelled (:func:`arrival_tolerance`).
* ``dynamics.waves.axial_bar.rho_inf``: the ringing the front leaves behind it
  (max |T - T0 - m c v| at mid-length on the plateau, 4 element transit times
  h/c from the fronts) against rho_inf in {0, 0.5, 0.8, 1}: with fixed steps of
  1 ms (the scheme's dissipation alone, :func:`verification.builders.time_domain.bar_fixed_steps`;
  rho_inf = 1 keeps the modes of the mesh that the step does not resolve and
  rings the most), and through ``riser simulate`` (adaptive steps), whose runs
  must reach the end time.

What the runs show of the time integrator (measured; the records carry the numbers)
-----------------------------------------------------------------------------------
* The conditions on the end states hold at the step's end, on W_{n+1} at
  t_{n+1} (:mod:`solvers.dynamics.step`).  Held at the alpha-point X = W_{n+af}
  instead, a prescribed end velocity at the step's end, W_{n+1} = W_n + (X -
  W_n)/af, carried an alternating error e_{n+1} = -rho_inf e_n + O(dt^2 V'')
  (measured +-7.1e-7 m/s from dt = 5e-4 to 1e-6 s on a harmonic heave of the bar
  at rho_inf = 1), which entered the next step's rate kappa (X - W_n) as ~e/dt:
  ``riser simulate`` then stopped at rho_inf = 0.8 and 1, the fixed-step
  ringing at rho_inf = 1 was 7.9e-3 m c v and the outputs between its steps
  0.40 m c v.  Now: 0.8 completes, the ringing at 1 is 1.25e-3 (1.3e-3 between
  the steps).
* The fixed-step study runs on the statics' own mesh (20 intervals of 5 m:
  modes the 1 ms step does not resolve); ``riser simulate``'s runs on the
  scene's default mesh, its intervals cut to L / 50 = 2 m
  (``dynamics.max_interval``).  There every rho_inf completes; on the statics'
  mesh ``riser simulate`` stopped at rho_inf = 1 (t = 0.073 s, the steps halved
  to dt_min, where the step's Jacobian is singular to working precision): the
  rates V_{n+1} = 2 (W_{n+1} - W_n)/dt - V_n keep any alternation of the modes
  of the mesh the step does not resolve, which the error estimate c dt^3
  |d3W/dt3| (from the rates at three steps) reads as not falling with the step.
"""
from __future__ import annotations

import math

import numpy as np

from solvers.dynamics import GeneralizedAlpha, amplification_matrix

from ..builders import time_domain as td
from ..references import waves as ref
from ..registry import Case, Measurement, register, verify_command

#: rho_inf of the ringing study.
RHO_VALUES = (0.0, 0.5, 0.8, 1.0)
#: The plateaus are read this many element transit times h/c away from the fronts: the
#: collocation's dispersion spreads a front's tail (and, ahead of it, its precursor) over a few
#: intervals (measured: the ringing at mid-length is below 1e-3 of m c v from 4 h/c on).
MARGIN_ELEMENTS = 4
#: Relative tolerance on the plateaus (module docstring of the case): the state behind a front
#: (T, v constant along the bar) is exact for both discretisations (constants in s; states
#: linear in t for generalised-alpha), so what is left there is the level the front left, of
#: the size of a few steps' local errors, each below tol x scale(T) = 1e-4 (T0 + 3 m c v)
#: = 4e-4 m c v.
PLATEAU_RTOL = 1e-3


def time_phase_lag(rho_inf: float, omega_dt: float) -> float:
    """1 - (phase per step)/(omega dt) of the generalised-alpha method's principal root on
    y' = i omega y (:func:`solvers.dynamics.amplification_matrix`): the fraction by which a wave
    of frequency omega travels too slowly (> 0: it lags)."""
    z = 1j * omega_dt
    mu = np.linalg.eigvals(amplification_matrix(GeneralizedAlpha.from_rho(rho_inf), z))
    principal = mu[np.argmin(np.abs(mu - np.exp(z)))]
    return float(1.0 - np.angle(principal) / omega_dt)


def space_phase_error(theta: float) -> float:
    """|1 - theta / arg R(i theta)| of order-4 Lobatto IIIA collocation (K = 3) over one interval,
    theta = k h: its stability function is the (2, 2) Pade approximant of exp,
    R(z) = (1 + z/2 + z^2/12)/(1 - z/2 + z^2/12), of modulus 1 on the imaginary axis; the error
    is ~ theta^4/720."""
    z = 1j * theta
    R = (1 + z / 2 + z * z / 12) / (1 - z / 2 + z * z / 12)
    return float(abs(1.0 - theta / np.angle(R)))


def arrival_tolerance(sim, travel: float) -> tuple[float, str]:
    """(tolerance in s, reason) on the arrival after ``travel`` metres: the time lag of the ramp's
    angular frequency omega = pi/t_r at the largest step the run took, plus the collocation's
    phase error at its wavenumber omega/c on the largest interval, over the travel time."""
    c, t_r = td.wave_speed(), td.STEP["ramp"]
    omega = math.pi / t_r
    dt_max = max(e["dt"] for e in sim.result.step_history)
    h = float(np.max(np.diff(sim.statics.result.mesh)))
    rho = sim.settings.rho_inf
    if sim.settings.order != 4:
        raise ValueError(f"space_phase_error is that of order 4; the bar runs order {sim.settings.order}")
    lag_t, err_s = time_phase_lag(rho, omega * dt_max), space_phase_error(omega * h / c)
    tol = (abs(lag_t) + err_s) * travel / c
    reason = (f"the phase lag over {travel:g} m: generalised-alpha (rho_inf = {rho:g}) at omega dt = "
              f"{omega * dt_max:.3g} (omega = pi/t_r, the largest step {dt_max:.3g} s) lags by "
              f"{lag_t:.3g}, the order-4 collocation at k h = {omega * h / c:.3g} errs by {err_s:.2g}; "
              f"({abs(lag_t):.3g} + {err_s:.2g}) x {travel / c:g} s")
    return tol, reason


def _windows(sim) -> dict:
    """The time windows (s) of the plateaus and of the overshoot (module docstring)."""
    c, t_r, L = td.wave_speed(), td.STEP["ramp"], td.BAR["L"]
    margin = MARGIN_ELEMENTS * float(np.max(np.diff(sim.statics.result.mesh))) / c
    return {"mid_plateau": (L / (2 * c) + t_r + margin, 1.5 * L / c - margin),
            "bottom_plateau": (L / c + t_r + margin, min(3.0 * L / c - margin, td.BAR_DURATION)),
            "overshoot": (L / (2 * c), 1.5 * L / c - margin), "margin": margin}


def _mean(t, y, window) -> float:
    inside = (t >= window[0]) & (t <= window[1])
    return float(np.mean(y[inside])) if inside.any() else math.nan


def overshoot(t: np.ndarray, jump: np.ndarray, window) -> float:
    """max (T - T0)/(m c v) - 1 over the window: the ringing behind the first front (nan if not reached)."""
    inside = (t >= window[0]) & (t <= window[1])
    if not inside.any() or t[-1] < window[1]:
        return math.nan
    return float(np.max(jump[inside]) - 1.0)


def _bar_history(sim):
    """(t (K,), s (P,), (T - T0)/(m c v) (K, P)) of a run."""
    T = np.asarray(sim.history["T"])
    return np.asarray(sim.times), np.asarray(sim.s), (T - T[0]) / td.tension_step()


def _bar_figure(t, s, jump, command: str) -> dict:
    b, st = td.BAR, td.STEP
    series = []
    every = max(1, len(t) // 500)
    for where, label in ((b["L"], "top s = L"), (b["L"] / 2, "mid-length s = L/2"), (0.0, "fixed end s = 0")):
        k = td.point_index(s, where)
        exact = ref.dalembert_tension(s[k], t, b["L"], b["EA"], b["mass"], st["v"], st["ramp"]) / td.tension_step()
        series.append({"label": f"{label}, riser simulate", "x": t[::every].tolist(),
                       "y": jump[::every, k].tolist(), "role": "computed"})
        series.append({"label": f"{label}, d'Alembert", "x": t[::every].tolist(), "y": exact[::every].tolist(),
                       "role": "reference"})
    return {"title": "Taut bar, ramped velocity step at the top: tension against d'Alembert",
            "x_label": "t [s]", "y_label": "(T - T0) / (m c v) [-]", "log_x": False, "log_y": False,
            "kind": "line", "series": series, "command": command}


def axial_bar_case() -> list[Measurement]:
    """Arrivals and tension steps of the axial wave at rho_inf = 0.5 against d'Alembert."""
    name = "dynamics.waves.axial_bar"
    cmd = verify_command(name)
    sim = td.simulate_bar(0.5)
    if not sim.success:
        raise RuntimeError(f"the taut bar's run stopped: {sim.message}")
    b, st = td.BAR, td.STEP
    c, t_r, L, J = td.wave_speed(), st["ramp"], b["L"], td.tension_step()
    t, s, jump = _bar_history(sim)
    mid, top, bottom = td.point_index(s, L / 2), td.point_index(s, L), td.point_index(s, 0.0)
    w = _windows(sim)
    run = {"steps": sim.result.steps, "rejected": sim.result.rejected,
           "largest_step_s": max(e["dt"] for e in sim.result.step_history), "wave_speed_m_s": c,
           "tension_step_N": J, "ramp_s": t_r, "intervals": len(sim.statics.result.mesh) - 1,
           "collocation_order": sim.settings.order, "tol": sim.settings.tol, "rho_inf": sim.settings.rho_inf,
           "warnings": td.run_warnings(sim), "command": cmd}
    out = []
    for metric, k, level, after, travel in (
            ("arrival of the front's half height at s = L/2", mid, 0.5, 0.0, L / 2),
            ("arrival at the fixed end s = 0 (half the doubled step, m c v)", bottom, 1.0, 0.0, L),
            ("arrival back at s = L/2 of the wave reflected at s = 0 (1.5 m c v)", mid, 1.5, L / c, 1.5 * L)):
        tol, reason = arrival_tolerance(sim, travel)
        out.append(Measurement(value=td.crossing_time(t, jump[:, k], level, after), reference=travel / c + t_r / 2,
                               metric=metric, units="s", tolerance=tol, relative=False,
                               details={**run, "s_m": float(s[k]), "level": level, "travel_m": travel,
                                        "tolerance_reason": reason}))
    plateau_reason = ("behind the fronts T and v are constant along the bar, which both discretisations "
                      "represent exactly (constants in s, states linear in t); what is left is the level the "
                      "front left, of the size of a few steps' local errors, each below tol x scale(T) = "
                      "4e-4 m c v; read 4 element transit times h/c from the fronts")
    out.append(Measurement(value=_mean(t, jump[:, mid], w["mid_plateau"]) * J, reference=J,
                           metric="tension step m c v behind the front at s = L/2 (mean over the plateau)",
                           units="N", tolerance=PLATEAU_RTOL, relative=True,
                           details={**run, "window_s": list(w["mid_plateau"]), "tolerance_reason": plateau_reason}))
    out.append(Measurement(value=_mean(t, jump[:, bottom], w["bottom_plateau"]) * J, reference=2 * J,
                           metric="tension at the fixed end after the reflection, 2 m c v (the doubling)",
                           units="N", tolerance=PLATEAU_RTOL, relative=True,
                           details={**run, "window_s": list(w["bottom_plateau"]), "tolerance_reason": plateau_reason,
                                    "figures": [_bar_figure(t, s, jump, cmd)]}))
    exact = ref.dalembert_tension(s[None, :], t[:, None], L, b["EA"], b["mass"], st["v"], t_r) / J
    out.append(Measurement(value=overshoot(t, jump[:, mid], w["overshoot"]), reference=None, sense="info",
                           metric="overshoot of the tension step at s = L/2 (ringing), / m c v",
                           details={**run, "window_s": list(w["overshoot"])}))
    out.append(Measurement(value=float(np.max(np.abs(jump - exact))), reference=None, sense="info",
                           metric="max |T - T_dAlembert| / (m c v), all points and outputs",
                           details={**run, "where": "at the fronts: the phase lag shifts a front of slope "
                                                    "~ m c v pi/(2 t_r)"}))
    out.append(Measurement(value=float(np.max(np.abs(jump[:, top] - exact[:, top]))), reference=None,
                           sense="info", metric="max |T - T_dAlembert| / (m c v) at the driven top", details=run))
    return out


def ringing(t: np.ndarray, jump: np.ndarray, window) -> float:
    """max |(T - T0)/(m c v) - 1| over the plateau window: the ringing the front leaves (nan if not reached)."""
    inside = (t >= window[0]) & (t <= window[1])
    if not inside.any() or t[-1] < window[1]:
        return math.nan
    return float(np.max(np.abs(jump[inside] - 1.0)))


def _fixed_study(rho: float, w: dict) -> dict:
    """The fixed-step run's numbers at mid-length: at the steps, and at the outputs between them."""
    L, c, J = td.BAR["L"], td.wave_speed(), td.tension_step()
    run = td.bar_fixed_steps(rho)
    k = td.point_index(run.s, L / 2)
    at_steps = (run.step_T[:, k] - run.step_T[0, k]) / J
    at_outputs = (run.T[:, k] - run.T[0, k]) / J
    ahead = run.step_times < L / (2 * c) - w["margin"]
    return {"ringing": ringing(run.step_times, at_steps, w["mid_plateau"]),
            "overshoot": overshoot(run.step_times, at_steps, w["overshoot"]),
            "ringing_outputs": ringing(run.times, at_outputs, w["mid_plateau"]),
            "overshoot_outputs": overshoot(run.times, at_outputs, w["overshoot"]),
            "ahead_of_front": float(np.max(np.abs(at_steps[ahead]))),
            "largest_rate_dt": float(np.max(np.abs(run.step_rate_T[:, k]))) * run.dt / J,
            "success": run.success, "message": run.message, "dt_s": run.dt}


def _rho_figures(fixed: dict, adaptive: dict, command: str) -> list[dict]:
    rhos = list(RHO_VALUES)
    finite = [r for r in rhos if math.isfinite(adaptive[r]["ringing"])]
    curve = {"title": "Taut bar: ringing behind the front at mid-length against rho_inf",
             "x_label": "rho_inf [-]", "y_label": "max |T - T0 - m c v| / (m c v) on the plateau [-]",
             "log_x": False, "log_y": True, "kind": "scatter", "command": command,
             "series": [{"label": f"fixed steps dt = {td.FIXED_STEP * 1e3:g} ms, at the steps", "x": rhos,
                         "y": [fixed[r]["ringing"] for r in rhos], "role": "computed"},
                        {"label": f"fixed steps dt = {td.FIXED_STEP * 1e3:g} ms, outputs between the steps",
                         "x": rhos, "y": [fixed[r]["ringing_outputs"] for r in rhos], "role": "computed"},
                        {"label": "riser simulate (adaptive steps; the runs that stopped left out)",
                         "x": finite, "y": [adaptive[r]["ringing"] for r in finite], "role": "computed"}]}
    b, st, J = td.BAR, td.STEP, td.tension_step()

    def at_mid(run, times, T):
        k = td.point_index(run.s, b["L"] / 2)
        exact = ref.dalembert_tension(run.s[k], times, b["L"], b["EA"], b["mass"], st["v"], st["ramp"])
        return (T[:, k] - T[0, k] - exact) / J

    series = []
    for r in rhos:
        run = td.bar_fixed_steps(r)
        series.append({"label": f"rho_inf = {r:g}", "x": run.step_times.tolist(),
                       "y": at_mid(run, run.step_times, run.step_T).tolist(), "role": "computed"})
    history = {"title": f"Taut bar: tension at mid-length minus d'Alembert's, at the steps "
                        f"({td.FIXED_STEP * 1e3:g} ms)",
               "x_label": "t [s]", "y_label": "(T - T_dAlembert) / (m c v) [-]", "log_x": False, "log_y": False,
               "kind": "line", "series": series, "command": command}
    run = td.bar_fixed_steps(1.0)
    outputs = {"title": "Taut bar, rho_inf = 1: the states at the steps and the outputs between them",
               "x_label": "t [s]", "y_label": "(T - T_dAlembert) / (m c v) at s = L/2 [-]", "log_x": False,
               "log_y": False, "kind": "line", "command": command,
               "series": [{"label": "outputs (cubic Hermite between the steps with the scheme's rates)",
                           "x": run.times.tolist(), "y": at_mid(run, run.times, run.T).tolist(), "role": "computed"},
                          {"label": "at the steps", "x": run.step_times.tolist(),
                           "y": at_mid(run, run.step_times, run.step_T).tolist(), "role": "computed"}]}
    return [curve, history, outputs]


def rho_inf_case() -> list[Measurement]:
    """The ringing behind the front against rho_inf, fixed and adaptive steps; the adaptive runs complete."""
    name = "dynamics.waves.axial_bar.rho_inf"
    cmd = verify_command(name)
    L = td.BAR["L"]
    w = _windows(td.simulate_bar(0.5))
    fixed, adaptive = {}, {}
    for r in RHO_VALUES:
        fixed[r] = _fixed_study(r, w)
        sim = td.simulate_bar(r)
        t, s, jump = _bar_history(sim)
        k = td.point_index(s, L / 2)
        adaptive[r] = {"ringing": ringing(t, jump[:, k], w["mid_plateau"]),
                       "overshoot": overshoot(t, jump[:, k], w["overshoot"]), "success": sim.success,
                       "message": sim.message, "t_reached_s": sim.result.t_reached, "steps": sim.result.steps,
                       "rejected": sim.result.rejected}
    windows = {"plateau_window_s": list(w["mid_plateau"]), "overshoot_window_s": list(w["overshoot"])}
    out = []
    for r in RHO_VALUES:
        f, a, v = fixed[r], adaptive[r], f"rho_inf={r:g}"
        for key, metric in (("ringing", "ringing on the plateau at s = L/2, fixed steps, at the steps"),
                            ("overshoot", "overshoot behind the front at s = L/2, fixed steps, at the steps"),
                            ("ringing_outputs", "ringing on the plateau at s = L/2, fixed steps, outputs between "
                                                "the steps"),
                            ("ahead_of_front", "max |T - T0|/(m c v) at s = L/2 ahead of the front, fixed steps "
                                               "(d'Alembert: 0)"),
                            ("largest_rate_dt", "max |dT/dt| dt/(m c v) at s = L/2, the scheme's rate, fixed steps")):
            out.append(Measurement(value=f[key], reference=None, sense="info", variant=v, metric=metric,
                                   details={**f, **windows, "command": cmd}))
        out.append(Measurement(value=a["ringing"], reference=None, sense="info", variant=v,
                               metric="ringing on the plateau at s = L/2, riser simulate (adaptive steps)",
                               details={**a, **windows, "command": cmd}))
        out.append(Measurement(value=1.0 if a["success"] else 0.0, reference=1.0, tolerance=0.0,
                               sense="two_sided", variant=v,
                               metric="riser simulate reached the end time (1) or stopped (0)",
                               details={**a, "command": cmd,
                                        "tolerance_reason": "a claim: every rho_inf in [0, 1] is a valid scene "
                                                            "value, and the scene is smooth (a C1 ramp over 8 "
                                                            "intervals and ~20 steps)"}))
    others = max(fixed[r]["ringing"] for r in RHO_VALUES if r < 1.0)
    out.append(Measurement(value=fixed[1.0]["ringing"] - others, reference=0.0, tolerance=0.0, sense="at_least",
                           variant="rho_inf=1",
                           metric="ringing(rho_inf = 1) - max over rho_inf < 1, fixed steps, at the steps",
                           details={"ringing": {f"{r:g}": fixed[r]["ringing"] for r in RHO_VALUES},
                                    "command": cmd, "figures": _rho_figures(fixed, adaptive, cmd), **windows,
                                    "tolerance_reason": "a claim: with no numerical dissipation (rho_inf = 1) the "
                                                        "modes of the mesh that the step does not resolve "
                                                        "(dt omega >> 1) keep their amplitude behind the front, "
                                                        "so it rings the most"}))
    return out


def register_cases() -> None:
    """The axial-wave cases (called by :func:`verification.cases.dynamics.register_cases`)."""
    register(Case(
        name="dynamics.waves.axial_bar", area="dynamics", variant="scene",
        reference="d'Alembert's solution of the axial wave equation of a straight bar (seed II.1, II.9, II.13, "
                  "II.40: m v_t = T_s, v_s = T_t/EA), fixed at s = 0, a ramped velocity step at s = L; "
                  "verification.references.waves", metric="see each record", tolerance=PLATEAU_RTOL, relative=True,
        tolerance_reason="per record: an arrival within the phase lag that the time step and the mesh allow "
                         "over the distance travelled; a tension step within 1e-3 (a few steps' local errors)",
        compute=axial_bar_case, quick=False))
    register(Case(
        name="dynamics.waves.axial_bar.rho_inf", area="dynamics", variant="scene",
        reference="the same bar and step for rho_inf in {0, 0.5, 0.8, 1}: the ringing behind the front "
                  "(Gobat & Grosenbaugh, Ocean Eng. 28 (2001): rho_inf = 1 does not damp the unresolved "
                  "high frequencies)", metric="see each record", tolerance=0.0, sense="info",
        tolerance_reason="per record: overshoots are data; the claims (the runs complete, rho_inf = 1 rings "
                         "the most) are judged with tolerance 0",
        compute=rho_inf_case, quick=False))
