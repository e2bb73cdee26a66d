"""Area ``waves``, the time domain: the wave loads ``riser simulate`` applies, through its own code path.

Registered by :mod:`verification.cases.waves`.  Each case runs :func:`analysis.simulate_scene` on a
scene of :func:`verification.builders.sea.submerged_riser_text` (the statics, the dynamic variant
with the wave loads of :mod:`derivation.wave_loads`, the load function
:func:`analysis.simulation.wave_loads`, the time integrator):

* ``waves.time_domain.morison.inertia`` and ``.drag``: a rigid (EA = EI = 1e12), vertical,
  top-tensioned riser clamped at the seabed and 5 m below the mean level in a 2 m / 6 s regular
  wave (k h = 3.4, vertical stretching: the linear kinematics on the always-wet column).  The
  in-line wave force is the jump of the horizontal internal force between the ends,
  F(t) = P_x(0, t) - P_x(L, t), P_x = T cos phi - Q_xi sin phi (the force balance II.103-II.105
  integrated over s, with the riser's own inertia and its velocity in the drag negligible: the
  column deflects ~1e-7 m), after the ramp of one period.  The inertia part is the run with
  C_D = 0, the drag part the run with C_D = 1.2 minus it; each against
  :func:`verification.references.sea.morison_inline_force` integrated to the riser's top.
* ``waves.time_domain.morison.wheeler``: the same riser with Wheeler stretching, its total force
  against :func:`analysis.morison_per_length` integrated over its column (Gauss-Legendre): the
  stretched kinematics evaluated where the riser is, through the time integrator.
* ``waves.time_domain.piercing.wheeler`` and ``.vertical``: the same rigid column reaching 4 m above
  the mean level (a top-tensioned riser through the surface, its top's y free under the tension) in
  a 3 m / 6 s wave: the load acts up to the instantaneous surface, on the piece above the mean level
  under a crest and not on the piece below it in a trough (:mod:`analysis.splash`'s wet fractions).
  F = P_x(0) - P_x(L) against :func:`verification.references.sea.morison_inline_force` integrated
  to eta with the stretching's kinematics (Wheeler: (1 + eta/h) times the linear column's load;
  vertical: the mean level's kinematics held up to a crest, the column cut at a trough),
  inertia + drag.
* ``waves.time_domain.calm_sea``: a flexible riser (EI = 1e7) fixed at both ends, its top surging
  0.5 m, in a sheared current: the run with a wave of zero height (the wave-load variant, U_f = current)
  against the run without ``[environment.waves]`` (the current's variant, U_c), state by state, both
  integrated with the same fixed steps (adaptive runs differ by the step controller's choices:
  1e-3 of omega_eta, measured, each within its time tolerance).

Measured (noisy timings aside): the integrator's error in F falls with the time tolerance --
max |F - F_closed| / max |F_closed| = 3.2e-3, 3.2e-4, 6.1e-5 (inertia) and 1.8e-2, 2.4e-3, 4.8e-4
(drag, the difference of two runs over an amplitude 1/8.8 of the inertia's) at tol = 1e-4, 1e-5,
1e-6 -- so it is the time discretisation's (the loads at the collocation points are the closed
form's integrand exactly), and the cases run at tol = 1e-5 (about 3 s each on a shared core).
"""
from __future__ import annotations

import functools
import math

import numpy as np

import analysis

from ..builders import sea as B
from ..builders import time_domain as td
from ..references import sea as ref
from ..registry import Case, Measurement, register


def _end_force_jump(sim) -> np.ndarray:
    """F(t) = P_x(0, t) - P_x(L, t) (N), shape (K,): the in-line load the riser carries to its ends."""
    st = sim.module.STATE_INDEX
    w = sim.states

    def horizontal(k):
        phi = w[:, st["phi"], k]
        return w[:, st["T"], k] * np.cos(phi) - w[:, st["Q_xi"], k] * np.sin(phi)

    return horizontal(0) - horizontal(-1)


@functools.lru_cache(maxsize=4)
def _simulated(C_D: float, stretching: str = "vertical"):
    """(scene, simulation) of the rigid riser in the wave of :data:`verification.builders.sea.SUBMERGED`."""
    scene = analysis.parse_scene(B.submerged_riser_text(C_D=C_D, stretching=stretching), "submerged_riser.toml")
    sim = analysis.simulate_scene(scene)
    if not sim.success:
        raise RuntimeError(f"submerged riser, C_D = {C_D}, {stretching} stretching: {sim.message}")
    return scene, sim


def _run(C_D: float):
    """(times (K,), F (K,), the closed form's parts, the run's info) of the rigid riser's run."""
    scene, sim = _simulated(C_D)
    s, c = B.SUBMERGED, B.CYLINDER
    sea = analysis.wave_components(scene)
    exact = ref.morison_inline_force(sim.times, H=s["H"], T=s["T"], k=float(sea.k[0]), h=s["h"], D=c["D"],
                                     C_D=C_D, C_M=1.0 + c["C_a"], rho=c["rho"], phase=math.radians(s["phase_deg"]),
                                     stretching="linear", top=-s["top_depth"])
    st = sim.module.STATE_INDEX
    info = {"message": sim.message, "variant": sim.info["variant"], "kh": float(sea.k[0] * s["h"]),
            "max_sway_m": float(np.max(np.abs(sim.states[:, st["x"], :]))), "wall_time_s": sim.wall_time,
            "warnings": td.run_warnings(sim)}
    return sim.times, _end_force_jump(sim), exact, info


def _figure(t, computed, exact, part: str) -> dict:
    return {"kind": "line", "title": f"in-line wave force on the rigid riser: {part}", "x_label": "t [s]",
            "y_label": "F [N]", "series": [
                {"label": "riser simulate: P_x(0) - P_x(L)", "x": t.tolist(), "y": computed.tolist(),
                 "role": "computed"},
                {"label": "closed-form Morison integral", "x": t.tolist(), "y": exact.tolist(), "role": "reference"}]}


def _morison_part(part: str) -> list[Measurement]:
    t, inertia_run, exact0, info0 = _run(0.0)
    if part == "inertia":
        computed, exact, info = inertia_run, exact0["inertia"], info0
    else:
        t, total_run, exact1, info = _run(B.CYLINDER["C_D"])
        computed, exact = total_run - inertia_run, exact1["drag"]
    after = t >= B.SUBMERGED["T"]  # the ramp is over
    amplitude = float(np.max(np.abs(exact[after])))
    error = float(np.max(np.abs(computed[after] - exact[after]))) / amplitude
    return [Measurement(error, 0.0, details={
        "amplitude_N": amplitude, "inertia_amplitude_N": float(np.max(np.abs(exact0["inertia"][after]))),
        "wave": {k: B.SUBMERGED[k] for k in ("h", "top_depth", "H", "T", "phase_deg")}, "time_tol": B.SUBMERGED["tol"],
        **info, "figures": [_figure(t[after], computed[after], exact[after], part)]})]


#: Gauss-Legendre points over the riser's column for the Wheeler case's reference: the integrand is
#: analytic (exponentials in zeta, k h = 3.4) on -h..-5 m, where 48 points integrate it to round-off.
COLUMN_POINTS = 48


def _column_force(sea, t: float) -> float:
    """The in-line force (N) at time t on the rigid riser's column 0 <= y <= h - top_depth at x = 0:
    :func:`analysis.morison_per_length` (the riser at rest) integrated by Gauss-Legendre."""
    s, c = B.SUBMERGED, B.CYLINDER
    nodes, weights = np.polynomial.legendre.leggauss(COLUMN_POINTS)
    top = s["h"] - s["top_depth"]
    y = 0.5 * top * (1.0 + nodes)
    points = np.vstack([np.zeros_like(y), y, np.zeros_like(y)])
    tangent = np.vstack([np.zeros_like(y), np.ones_like(y), np.zeros_like(y)])
    load = analysis.morison_per_length(sea.kinematics(t, points), tangent, np.zeros_like(points), c["D"],
                                       c["C_D"], 0.0, c["C_a"], c["rho"])
    return 0.5 * top * float(load.total[0] @ weights)


def _wheeler() -> list[Measurement]:
    scene, sim = _simulated(B.CYLINDER["C_D"], "wheeler")
    sea = analysis.wave_components(scene)
    t = sim.times
    after = t >= B.SUBMERGED["T"]
    computed = _end_force_jump(sim)[after]
    exact = np.array([_column_force(sea, ti) for ti in t[after]])
    amplitude = float(np.max(np.abs(exact)))
    return [Measurement(float(np.max(np.abs(computed - exact))) / amplitude, 0.0, details={
        "amplitude_N": amplitude, "message": sim.message, "quadrature_points": COLUMN_POINTS,
        "warnings": td.run_warnings(sim),
        "figures": [_figure(t[after], computed, exact, "Wheeler stretching, inertia + drag")]})]


@functools.lru_cache(maxsize=2)
def _piercing(stretching: str) -> list[Measurement]:
    """The surface-piercing rigid riser's in-line force against the closed form integrated to eta."""
    s, c = B.PIERCING, B.CYLINDER
    scene = analysis.parse_scene(B.piercing_riser_text(stretching=stretching), "surface_piercing_riser.toml")
    sim = analysis.simulate_scene(scene)
    if not sim.success:
        raise RuntimeError(f"surface-piercing riser, {stretching} stretching: {sim.message}")
    sea = analysis.wave_components(scene)
    t = sim.times
    after = t >= s["T"]   # the ramp is over
    exact = ref.morison_inline_force(t[after], H=s["H"], T=s["T"], k=float(sea.k[0]), h=s["h"], D=c["D"],
                                     C_D=c["C_D"], C_M=1.0 + c["C_a"], rho=c["rho"],
                                     phase=math.radians(s["phase_deg"]), stretching=stretching)
    total = exact["inertia"] + exact["drag"]
    computed = _end_force_jump(sim)[after]
    amplitude = float(np.max(np.abs(total)))
    st = sim.module.STATE_INDEX
    return [Measurement(float(np.max(np.abs(computed - total))) / amplitude, 0.0, details={
        "amplitude_N": amplitude, "message": sim.message, "variant": sim.info["variant"],
        "segments": sim.info["segments"], "kh": float(sea.k[0] * s["h"]),
        "crest_m": 0.5 * s["H"], "top_above_mean_level_m": s["top_above"], "time_tol": s["tol"],
        "max_sway_m": float(np.max(np.abs(sim.states[:, st["x"], :]))), "wall_time_s": sim.wall_time,
        "warnings": td.run_warnings(sim), "figures": [_figure(t[after], computed, total, f"through the surface, {stretching} stretching")]})]


#: Fixed steps of the calm-sea runs: a sixtieth of the surge's period (both runs then take the same
#: steps, so that what differs is the model and not the step controller's choices).
CALM_STEPS_PER_PERIOD = 60


def _fixed_step_run(text: str):
    """The states (K, N, P) of :func:`analysis.simulation.dynamic_setup`'s problem integrated with fixed
    steps from the settled static state, and the variant's name."""
    from analysis.simulation import dynamic_setup, output_times, simulation_settings
    from solvers.dynamics import integrate
    scene = analysis.parse_scene(text, "calm_sea.toml")
    settings = simulation_settings(scene)
    setup = dynamic_setup(scene, analysis.solve_scene(scene), settings)
    result = integrate(setup.problem, setup.mesh, setup.w0, settings.duration, order=settings.order,
                       rho_inf=settings.rho_inf, adaptive=False, dt=B.SUBMERGED["T"] / CALM_STEPS_PER_PERIOD,
                       output_times=output_times(settings), settle=setup.at_rest)
    if not result.success:
        raise RuntimeError(f"calm-sea run ({setup.module.NAME}): {result.message}")
    return result.states, setup.module


def _calm_sea() -> list[Measurement]:
    runs = {label: _fixed_step_run(B.submerged_riser_text(H=H, current=(0.8, 0.2), rigidity=B.FLEXIBLE,
                                                          surge=0.5, tensioned=False))
            for label, H in (("calm sea", 0.0), ("no waves table", None))}
    (calm, calm_module), (plain, plain_module) = runs["calm sea"], runs["no waves table"]
    worst, which = 0.0, ""
    for name in plain_module.STATES:
        a = calm[:, calm_module.STATE_INDEX[name], :]
        b = plain[:, plain_module.STATE_INDEX[name], :]
        scale = float(np.max(np.abs(b)))
        if scale > 0.0:
            worst, which = max((worst, which), (float(np.max(np.abs(a - b))) / scale, name))
    ix = plain_module.STATE_INDEX["x"]
    return [Measurement(worst, 0.0, details={
        "worst_state": which, "variants": [calm_module.NAME, plain_module.NAME],
        "steps_per_period": CALM_STEPS_PER_PERIOD, "sway_m": float(np.max(np.abs(plain[:, ix, :] - plain[0, ix, :])))})]


def _register(name: str, **fields) -> None:
    """Register ``waves.time_domain.<name>``: every case here runs ``riser simulate``'s wave loads."""
    register(Case(name=f"waves.time_domain.{name}", area="waves", variant="riser simulate (wave loads)", **fields))


def register_cases() -> None:
    """The time-domain wave cases (called by :func:`verification.cases.waves.register_cases`)."""
    for part, tolerance, reason in (
            ("inertia", 2e-3,
             "the time integrator's error at tol = 1e-5: measured 3.2e-4 of the amplitude, falling with the "
             "tolerance (3.2e-3 at 1e-4, 6.1e-5 at 1e-6, as measured when the bound was set); the load model's own errors are far "
             "below (the stretch T/EA ~ 1e-7, the column's inertia and velocity ~1e-9 of the load); 2e-3 is 6x "
             "the measured error, while a missing Froude-Krylov term would be 50 %"),
            ("drag", 1e-2,
             "the difference of two runs, each with the integrator's error (3.2e-4 of the inertia's amplitude "
             "at tol = 1e-5, module docstring), over the drag's amplitude, 1/8.8 of the inertia's: at most "
             "2 x 3.2e-4 x 8.8 = 5.6e-3 (measured 2.4e-3; 4.8e-4 at tol 1e-6); a drag on the absolute instead "
             "of the relative velocity, or a wrong normal/tangential split, is O(1)")):
        _register(
            f"morison.{part}",
            reference=f"closed-form in-line {part} force on a vertical cylinder from the seabed to 5 m below the "
                      f"mean level in a regular linear wave (Sarpkaya & Isaacson 1981 ch. 5; "
                      f"verification.references.sea.morison_inline_force to the column's top)",
            metric="max |F - F_closed| / max |F_closed| after the ramp, F = P_x(0) - P_x(L)",
            tolerance=tolerance, tolerance_reason=reason, compute=functools.partial(_morison_part, part))
    _register(
        "morison.wheeler",
        reference="analysis.morison_per_length on the column (Wheeler-stretched kinematics, the riser at rest) "
                  "integrated over 0 <= y <= h - 5 m by Gauss-Legendre (48 points)",
        metric="max |F - F_column| / max |F_column| after the ramp, F = P_x(0) - P_x(L)", tolerance=2e-3,
        tolerance_reason="as waves.time_domain.morison.inertia: the integrator's error at tol = 1e-5 (3.2e-4 of "
                         "the amplitude measured there); the quadrature's error is at round-off (an analytic "
                         "integrand on 25 m, k h = 3.4); Wheeler's zeta' = h (zeta - eta)/(h + eta) differs from "
                         "the linear zeta by enough to change the load on this column by 4 % of its "
                         "amplitude (measured against vertical stretching), which the case must see",
        compute=_wheeler)
    for stretching, closed in (("wheeler", "(1 + eta/h) x the linear load on -h..0"),
                               ("vertical", "the linear load on -h..min(eta, 0) + the mean level's up to a crest")):
        _register(
            f"piercing.{stretching}",
            reference=f"closed-form in-line force (inertia + drag) on a vertical cylinder from the seabed through "
                      f"the surface in a regular linear wave, integrated to the instantaneous surface with "
                      f"{stretching} stretching: {closed} (verification.references.sea.morison_inline_force)",
            metric="max |F - F_closed| / max |F_closed| after the ramp, F = P_x(0) - P_x(L)", tolerance=2e-3,
            tolerance_reason="as waves.time_domain.morison.inertia: the integrator's error at tol = 1e-5 (3.2e-4 of "
                             "the amplitude there; measured 7.8e-5 with Wheeler and 1.0e-4 with vertical stretching "
                             "here); the cut cell's load is read at its point, an error of the load's change over "
                             "one cell (~0.08 m of the 4.7 m splash band, k = 0.11 /m: ~1e-4 of the force); a load "
                             "cut at the mean level instead of the instantaneous surface is k H/2 ~ 17 % of it",
            compute=functools.partial(_piercing, stretching),
            quick=stretching == "wheeler")   # ~15 s each on a shared core: the default stretching in quick runs
    _register(
        "calm_sea",
        reference="the same scene without [environment.waves] (the current's variant and load function)",
        metric="max over states of max |w_calm - w_plain| / max |w_plain|, both with the same fixed steps",
        tolerance=1e-8,
        tolerance_reason="both runs take the same 180 fixed steps, each step's Newton stopping at a scaled "
                         "step of 1e-10 (solvers.dynamics.driver.NEWTON_TOL), so equal equations give states "
                         "equal to O(1e-10) of their scales (measured 1.1e-10); 1e-8 is 100x that, while a wave "
                         "load that did not vanish or a current read differently changes the response at the "
                         "size of the drag (the surging riser's drag moves it by centimetres)",
        compute=_calm_sea)
