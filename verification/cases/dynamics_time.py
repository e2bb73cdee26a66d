r"""Area ``dynamics``: the time-domain solver against the linear modes (seed II.112, II.120, II.15, II.16).

A scene started on one of the modes ``riser modes`` computes, W(0) = W_rest + eps Re w1,
dW/dt(0) = eps Re(lambda w1), and integrated by ``riser simulate``'s code
(:func:`analysis.dynamic_setup` and :func:`solvers.dynamics.integrate`, the scene's
``[dynamics]`` settings), must move as eps Re(w1 e^{lambda t}) to O(eps^2): with the
mode's period 2 pi / Im lambda, its growth or decay rate Re lambda and its shape.  The
experiment and the measurements are those of :mod:`verification.builders.oscillations`;
the references are the eigenvalues and shapes of :func:`analysis.scene_modes` (the same
generated dynamic variant, segments and linearised end conditions, II.112 about II.16).

Beside each comparison a second record subtracts what the time scheme alone does to lambda
at the steps taken (:func:`verification.builders.oscillations.scheme_error`, from the
amplification matrix of the generalised-alpha step): what is left is the spatial
discretisation, the amplitude's nonlinearity and the measurement, and it is held to a
tolerance below the scheme's own error, so the scheme's error must be what its
amplification matrix says.

Cases
-----
``dynamics.time.tensioned_beam``
    a pinned-pinned tensioned beam in air, modes 1 and 2: period, shape (MAC), no growth;
``dynamics.time.drag_decay``
    the same beam in water under a uniform current: the decay per cycle of mode 1 against
    the damping ratio of the drag linearised about the current;
``dynamics.time.cantilever_flutter``
    the cantilevered pipe conveying fluid (``scenes/cantilever_pipe_conveying_fluid.toml``)
    0.5 % below and above its flutter threshold: the least stable mode decays / grows at
    Re lambda.

Why rho_inf = 0.95 and not 1
----------------------------
At rho_inf = 1 (the midpoint rule) the parasitic root of the scheme is -1, undamped.  With
the velocity prescribed at both ends (``riser simulate``: the top's velocity in place of
its position) the tension's rate then carries an alternating component which the step
controller reads as time error: the beam in current reaches the smallest step at
t = 0.18 s (measured).  At 0.95 the parasitic root is 0.90 per step, the numerical damping
of the resolved motion 1e-11 of |lambda| at the steps taken, and the lag of the rates
(alpha_m - alpha_f) dt that disturbs the controller at smaller rho_inf is 0.013 dt.
"""
from __future__ import annotations

import functools
import math

import numpy as np

import analysis
from analysis.linearise import dynamic_features
from analysis.variant_choice import choose_damping

from ..builders import oscillations as osc
from ..builders import user_path as up
from ..registry import Case, Measurement, register, verify_command

#: The tensioned beam (SI): L = 10 m, EA = 2e5 N stretched by 0.05 m, so T = EA e = 1 kN with
#: e = 0.005, EI = 5e3 N m^2 (EI k^2/T = 0.49 in mode 1, 1.97 in mode 2: string and beam alike),
#: m = 5 kg/m, D = 0.02 m.  EA/T = 200 bounds the hardening of a finite amplitude: the stretch of
#: the deflected beam raises T by (EA/4)(k eps)^2 cos^2(omega t), which shortens the period by
#: (3/32)(EA/T)(k eps)^2 times the tension's share T k^2/(T k^2 + EI k^4) of the stiffness:
#: 1.2e-6 in mode 1 and 2.5e-6 in mode 2 at eps = 1e-3 m (measured on mode 2: 2.0e-6, and
#: 9.7e-6 at twice the amplitude).
BEAM = dict(L=10.0, EA=2.0e5, EI=5.0e3, mass=5.0, stretch=0.05)
#: The beam's runs: the scene's [dynamics] table.  tol 3e-7 gives omega h ~ 0.014, a phase error
#: (omega h)^2/12 ~ 2e-5 of the period; order 6 is the statics' own, so W_rest is the statics'
#: solution; rho_inf as the module docstring says.
BEAM_DYNAMICS = dict(tol=3e-7, rho_inf=0.95, order=6)
#: Largest displacement of the seeded mode (m): 1e-4 L.
BEAM_AMPLITUDE = 1e-3
#: Periods integrated: 6 zero crossings and 6 extremes of |q| for the fits.
BEAM_PERIODS = 3.0
BEAM_MODES = (0, 1)

#: The beam in water: a uniform current (m/s) along +x and C_Dn = 1; the drag linearised about
#: it, rho_w C_Dn D U per metre (d(|u| u)/du = 2|u|), damps mode 1 by zeta = 0.037.
CURRENT, C_DN = 0.1, 1.0
#: tol of the drag run: the state scales hold the static curvature the current makes, 4x the
#: motion's, so the tolerance on the motion is that much looser than tol.
DRAG_DYNAMICS = dict(tol=1e-7, rho_inf=0.95, order=6)
#: The seeded mode's largest velocity eps |lambda| over the current speed: the drag (U - v)^2 =
#: U^2 - 2 U v + v^2 departs from its linearisation by v/U, whose effect on the decay is of
#: second order, (eps |lambda| / U)^2 = 1e-4.
VELOCITY_RATIO = 0.01
DRAG_PERIODS = 5.0

#: The flutter runs: the flow speed (1 -+ FLUTTER_OFFSET) c_cr, c_cr the scene's threshold found as
#: ``riser modes --vary`` finds it, bisected to FLUTTER_XTOL (m/s) in +-FLUTTER_BRACKET of GUESS.
FLUTTER_OFFSET = 0.005
FLUTTER_BRACKET = 0.02
FLUTTER_XTOL = 1e-3
#: G&P's u_cr at the scene's beta = 0.304 in m/s (dynamics.scene.cantilever_pipe: 356.61); the
#: scene's own threshold is within 1e-3 of it (sag, EI - c^2 J_i, rotary inertia).
FLUTTER_GUESS = 356.61
#: tol 3e-7 at order 6 (the statics' order: the default 4 on the statics' 20 intervals has a
#: spatial error of 2.5e-4 of lambda, i.e. 1 % of Re lambda this close to u_cr, measured).
FLUTTER_DYNAMICS = dict(tol=3e-7, rho_inf=0.95, order=6)
#: Largest displacement of the seeded mode (m): L / 30000, so that the motion, grown by e^{0.6}
#: over the run above u_cr, stays linear to (eps/L)^2 ~ 1e-9.
FLUTTER_AMPLITUDE = 1e-4
FLUTTER_PERIODS = 5.0

#: Tolerances (relative), with the reasons the cases give.
PERIOD_RTOL = 1e-4
RESIDUAL_TOL = 1e-5
DECAY_RTOL = 1e-3
DECAY_RESIDUAL_TOL = 1e-4
MAC_TOL = 1e-6
NO_GROWTH_TOL = 1e-6

PERIOD_REASON = ("the time scheme's phase error (omega h)^2/12 at the steps the tolerance gives (predicted from the "
                 "amplification matrix at the steps taken, in the details: 1e-5 to 5e-5), the collocation's "
                 "spatial error at order 6 on the statics' mesh, the amplitude's nonlinearity and the zero "
                 "crossings' interpolation (each <= 3e-6: the residual record) stay below it; a period "
                 "without the stretched mass (1 + e) = 1.005 of the model is off by 2.5e-3")
RESIDUAL_REASON = ("what is left after the scheme's predicted phase error: the order-6 collocation's spatial "
                   "error on the statics' mesh, the hardening of the amplitude (3/32)(EA/T)(k eps)^2 x the "
                   "tension's share <= 2.5e-6 (the beam; see BEAM) and the crossings' interpolation "
                   "(dt (omega dt)^2 ~ 1e-6 of the period); below the scheme's own 1e-5 to 5e-5, so a scheme "
                   "error half or twice the predicted one fails")
MAC_REASON = ("an admixture r of other shapes gives 1 - MAC ~ r^2; the seed differs from the time solver's own "
              "discrete mode by its spatial error (~1e-6 of the eigenvalue), so 1 - MAC ~ 1e-12 is expected; "
              "1e-6 allows r = 1e-3, while a motion drifting into another mode (MAC ~ 0 between modes) fails")
NO_GROWTH_REASON = ("an undamped mode: the scheme's numerical damping at rho_inf = 0.95 and omega h ~ 0.014 is "
                    "1e-11 of |lambda| (amplification matrix), and the parabola through three samples at a peak "
                    "errs by (omega dt)^4/24 <= 1e-7 of the amplitude at 167 samples per period, the same "
                    "fraction at every peak (the sampling is commensurate with the period); 1e-6 is a damping "
                    "ratio no riser model has in air, and a spurious growth or an energy leak at the ends above "
                    "it fails")


# --------------------------------------------------------------------------- #
# the runs                                                                    #
# --------------------------------------------------------------------------- #
def beam_scene(current: float | None = None, **dynamics):
    """The tensioned beam of :data:`BEAM` (:func:`verification.builders.user_path.string_text`: in air, or in
    water under ``current``) with its [dynamics] table."""
    text = up.string_text(**BEAM, current=current, C_Dn=C_DN)
    return analysis.parse_scene(osc.with_dynamics(text, **dynamics), "tensioned_beam.toml")


@functools.lru_cache(maxsize=None)
def beam_run(mode: int) -> osc.FreeOscillation:
    """The tensioned beam in air started in ``mode`` (0-based)."""
    return osc.free_oscillation(beam_scene(**BEAM_DYNAMICS), BEAM_AMPLITUDE, BEAM_PERIODS, mode=mode)


@functools.lru_cache(maxsize=1)
def drag_run() -> osc.FreeOscillation:
    """The tensioned beam in the current started in mode 1, its largest velocity VELOCITY_RATIO of the current."""
    scene = beam_scene(CURRENT, **DRAG_DYNAMICS)
    statics = analysis.solve_scene(scene)
    lam = analysis.scene_modes(scene, n_modes=4, static=statics).modes[0].eigenvalue
    return osc.free_oscillation(scene, VELOCITY_RATIO * CURRENT / abs(lam), DRAG_PERIODS, mode=0, statics=statics)


@functools.lru_cache(maxsize=1)
def flutter_threshold() -> dict:
    """The scene's flutter threshold of contents.flow_speed (``riser modes --vary``), m/s."""
    scene = osc.scene_file_with_dynamics(osc.CANTILEVER_SCENE, **FLUTTER_DYNAMICS)
    return osc.flutter_threshold(scene, (1 - FLUTTER_BRACKET) * FLUTTER_GUESS, (1 + FLUTTER_BRACKET) * FLUTTER_GUESS,
                                 FLUTTER_XTOL)


@functools.lru_cache(maxsize=None)
def flutter_run(side: int) -> osc.FreeOscillation:
    """The cantilever at (1 + side FLUTTER_OFFSET) c_cr (side -1: below, +1: above) started in its least stable mode."""
    scene = osc.scene_file_with_dynamics(osc.CANTILEVER_SCENE, **FLUTTER_DYNAMICS)
    c = (1.0 + side * FLUTTER_OFFSET) * flutter_threshold()["value"]
    return osc.free_oscillation(osc.with_flow_speed(scene, c), FLUTTER_AMPLITUDE, FLUTTER_PERIODS)


def measured(run: osc.FreeOscillation) -> dict:
    """The period, growth rate, identified shape and the scheme's own error of one run (JSON-ready)."""
    lam = run.eigenvalue
    crossings = osc.zero_crossings(run.times, run.q)
    period = osc.period_from_crossings(crossings)
    peak_t, peaks = osc.envelope_peaks(run.times, run.q)
    sigma = osc.growth_rate(peak_t, peaks)
    omega = 2.0 * math.pi / period
    shape, unexplained = osc.identified_shape(run.times, run.displacement, complex(sigma, omega))
    scheme = osc.scheme_error(run.settings.rho_inf, lam, run.steps)
    info = run.modes.modes[run.mode]
    steps = run.steps
    return {"period": period, "period_reference": info.period, "sigma": sigma, "sigma_reference": lam.real,
            "damping_ratio": -sigma / math.hypot(sigma, omega), "damping_ratio_reference": info.damping_ratio,
            "mac": osc.mac(shape, run.shape), "unexplained": unexplained,
            "scheme_period": -scheme.imag / lam.imag, "scheme_sigma": scheme.real,
            "lambda": [lam.real, lam.imag], "mode": run.mode + 1, "amplitude_m": run.amplitude,
            "crossings": len(crossings), "peaks": len(peaks), "cycle_ratio": math.exp(sigma * period),
            "cycle_ratio_reference": math.exp(lam.real * info.period),
            "steps": int(run.result.steps), "rejected": int(run.result.rejected),
            "omega_h_median": float(abs(lam) * np.median(steps)), "omega_h_max": float(abs(lam) * steps.max()),
            "run_wall_s": float(run.result.wall_time), "duration_s": float(run.settings.duration),
            "dynamics": {"tol": run.settings.tol, "rho_inf": run.settings.rho_inf, "order": run.settings.order},
            "mesh_intervals": int(len(run.setup.mesh) - 1), "modes_message": run.modes.message,
            "features": dynamic_features(run.setup.statics.setup.features, choose_damping(run.scene)[0],
                                         in_water=run.scene.environment.in_water).as_dict()}


def _details(name: str, m: dict, **extra) -> dict:
    keep = ("lambda", "mode", "amplitude_m", "period", "period_reference", "sigma", "sigma_reference", "steps",
            "rejected", "omega_h_median", "omega_h_max", "run_wall_s", "duration_s", "dynamics", "mesh_intervals",
            "crossings", "peaks", "scheme_period", "scheme_sigma", "unexplained", "modes_message", "features")
    return {**{k: m[k] for k in keep}, "command": verify_command(name), **extra}


def envelope_figure(name: str, title: str, runs: list[tuple[str, osc.FreeOscillation]]) -> dict:
    """The extremes of |q|/eps against t/T for each run (computed), with those of the mode's motion (reference).

    The mode's motion eps Re(w1 e^{lambda t}) has q/eps = Re(rho e^{lambda t}), rho = (w1 . r)/(r . r), whose
    extremes of |q| are |rho| e^{Re lambda t} / sqrt(1 + (Re lambda / Im lambda)^2)."""
    series = []
    for label, run in runs:
        peak_t, peaks = osc.envelope_peaks(run.times, run.q)
        series.append({"label": f"{label}: extremes of |q|/eps, time-domain",
                       "x": [float(v) for v in peak_t / run.period],
                       "y": [float(v) for v in peaks / run.amplitude], "role": "computed"})
        lam, r = run.eigenvalue, np.real(run.shape)
        rho = complex(run.shape @ r / (r @ r))
        t = np.linspace(0.0, float(run.times[-1]), 101)
        extremes = abs(rho) * np.exp(lam.real * t) / math.hypot(1.0, lam.real / lam.imag)
        series.append({"label": f"{label}: the mode's e^(Re lambda t), riser modes",
                       "x": [float(v) for v in t / run.period], "y": [float(v) for v in extremes],
                       "role": "reference"})
    return {"title": title, "x_label": "t / T (periods of the mode) [-]", "y_label": "amplitude |q| / eps [-]",
            "log_x": False, "log_y": True, "kind": "line", "series": series, "command": verify_command(name)}


def shape_figure(name: str, title: str, runs: list[tuple[str, osc.FreeOscillation]]) -> dict:
    """The x displacement of the shape identified from each run (computed) against its mode's (reference), along s."""
    series = []
    for label, run in runs:
        lam = complex(osc.growth_rate(*osc.envelope_peaks(run.times, run.q)),
                      2.0 * math.pi / osc.period_from_crossings(osc.zero_crossings(run.times, run.q)))
        found, _ = osc.identified_shape(run.times, run.displacement, lam)
        found = found * np.vdot(found, run.shape) / np.vdot(found, found)   # the mode's scale and phase
        n = len(run.s)
        series.append({"label": f"{label}: identified from the motion", "x": [float(v) for v in run.s],
                       "y": [float(v) for v in found.real[:n]], "role": "computed"})
        series.append({"label": f"{label}: riser modes", "x": [float(v) for v in run.s],
                       "y": [float(v) for v in run.shape.real[:n]], "role": "reference"})
    return {"title": title, "x_label": "s [m]", "y_label": "x displacement of the shape (max |dr| = 1) [m]",
            "log_x": False, "log_y": False, "kind": "line", "series": series, "command": verify_command(name)}


def period_records(name: str, label: str, m: dict, variant: str, extra: dict) -> list[Measurement]:
    """The period against the mode's, and its residual after the scheme's predicted phase error."""
    deviation = (m["period"] - m["period_reference"]) / m["period_reference"]
    return [Measurement(value=m["period"], reference=m["period_reference"], variant=variant,
                        metric=f"period from zero crossings, {label}", units="s", tolerance=PERIOD_RTOL,
                        relative=True, details=_details(name, m, tolerance_reason=PERIOD_REASON, **extra)),
            Measurement(value=deviation - m["scheme_period"], reference=0.0, variant=variant,
                        metric=f"period deviation minus the scheme's predicted, {label}", units="",
                        tolerance=RESIDUAL_TOL, relative=False,
                        details=_details(name, m, deviation=deviation, tolerance_reason=RESIDUAL_REASON))]


def mac_record(name: str, label: str, m: dict, variant: str) -> Measurement:
    """1 - MAC of the shape identified from the motion against the mode's."""
    return Measurement(value=1.0 - m["mac"], reference=0.0, variant=variant,
                       metric=f"1 - MAC of the identified shape, {label}", units="", tolerance=MAC_TOL, sense="at_most",
                       relative=False, details=_details(name, m, mac=m["mac"], tolerance_reason=MAC_REASON))


# --------------------------------------------------------------------------- #
# the cases                                                                   #
# --------------------------------------------------------------------------- #
def tensioned_beam_case() -> list[Measurement]:
    """Modes 1 and 2 of the tensioned beam in air: period, shape and no growth of a free oscillation."""
    name = "dynamics.time.tensioned_beam"
    runs = [beam_run(j) for j in BEAM_MODES]
    fig = shape_figure(name, "Tensioned beam in air started in a mode: the shape of the motion against the mode's",
                       [(f"mode {r.mode + 1}", r) for r in runs])
    out = []
    for i, run in enumerate(runs):
        m = measured(run)
        label = f"mode {m['mode']}"
        variant = run.setup.module.NAME
        out += period_records(name, label, m, variant, {"figures": [fig]} if i == 0 else {})
        out.append(mac_record(name, label, m, variant))
        out.append(Measurement(value=m["sigma"] / abs(run.eigenvalue), reference=0.0, variant=variant,
                               metric=f"envelope growth rate / |lambda|, {label}", units="", tolerance=NO_GROWTH_TOL,
                               relative=False, details=_details(name, m, tolerance_reason=NO_GROWTH_REASON)))
    return out


def drag_decay_case() -> list[Measurement]:
    """Mode 1 of the tensioned beam in a current: the decay per cycle against the linearised drag's damping ratio."""
    name = "dynamics.time.drag_decay"
    run = drag_run()
    m = measured(run)
    variant = run.setup.module.NAME
    fig = envelope_figure(name, f"Tensioned beam in a {CURRENT:g} m/s current started in mode 1: decay by drag",
                          [("mode 1", run)])
    sigma_deviation = (m["sigma"] - m["sigma_reference"]) / abs(m["sigma_reference"])
    scheme = m["scheme_sigma"] / abs(m["sigma_reference"])
    velocity = run.amplitude * abs(run.eigenvalue)
    out = [Measurement(value=m["damping_ratio"], reference=m["damping_ratio_reference"], variant=variant,
                       metric="damping ratio from the decay per cycle, mode 1", units="",
                       details=_details(name, m, figures=[fig], cycle_ratio=m["cycle_ratio"],
                                        cycle_ratio_reference=m["cycle_ratio_reference"],
                                        velocity_amplitude_m_s=velocity, current_m_s=CURRENT,
                                        velocity_over_current=velocity / CURRENT))]
    out.append(Measurement(value=sigma_deviation - scheme, reference=0.0, variant=variant,
                           metric="decay-rate deviation minus the scheme's predicted, mode 1", units="",
                           tolerance=DECAY_RESIDUAL_TOL, relative=False,
                           details=_details(name, m, deviation=sigma_deviation, scheme_relative=scheme,
                                            tolerance_reason="(eps |lambda| / U)^2 = 1e-4: the quadratic drag's "
                                                             "departure from its linearisation at this amplitude "
                                                             "acts on the decay at second order (the v^2 of "
                                                             "(U - v)^2 at 0 and 2 omega); the spatial error of "
                                                             "order 6 and the peaks' interpolation are below 2e-5")))
    out += period_records(name, "mode 1 (damped)", m, variant, {})
    out.append(mac_record(name, "mode 1 (damped)", m, variant))
    return out


def cantilever_flutter_case() -> list[Measurement]:
    """The cantilevered pipe 0.5 % below and above its flutter speed: decay and growth of the least stable mode."""
    name = "dynamics.time.cantilever_flutter"
    th = flutter_threshold()
    runs = [(side, flutter_run(side)) for side in (-1, 1)]
    fig = envelope_figure(name, "Cantilevered pipe conveying fluid 0.5 % below and above u_cr, started in its "
                                "least stable mode",
                          [(("below" if side < 0 else "above") + " u_cr", run) for side, run in runs])
    out = []
    for side, run in runs:
        m = measured(run)
        where = "below" if side < 0 else "above"
        label = f"{1 + side * FLUTTER_OFFSET:g} c_cr ({where})"
        variant = run.setup.module.NAME
        c = (1.0 + side * FLUTTER_OFFSET) * th["value"]
        deviation = (m["sigma"] - m["sigma_reference"]) / abs(m["sigma_reference"])
        scheme = m["scheme_sigma"] / abs(m["sigma_reference"])
        extra = dict(flow_speed_m_s=c, c_cr_m_s=th["value"], c_cr_bracket_m_s=th["bracket"],
                     threshold_command=f"riser modes {osc.CANTILEVER_SCENE} --vary contents.flow_speed "
                                       f"--from {(1 - FLUTTER_BRACKET) * FLUTTER_GUESS:.6g} "
                                       f"--to {(1 + FLUTTER_BRACKET) * FLUTTER_GUESS:.6g} --steps 3 "
                                       f"--xtol {FLUTTER_XTOL:g}",
                     verdict=run.modes.verdict, cycle_ratio=m["cycle_ratio"],
                     cycle_ratio_reference=m["cycle_ratio_reference"])
        out.append(Measurement(value=m["sigma"], reference=m["sigma_reference"], variant=variant,
                               metric=f"growth rate from the envelope, {label}", units="1/s",
                               details=_details(name, m, **extra, **({"figures": [fig]} if side < 0 else {}))))
        out.append(Measurement(value=deviation - scheme, reference=0.0, variant=variant,
                               metric=f"growth-rate deviation minus the scheme's predicted, {label}", units="",
                               tolerance=DECAY_RESIDUAL_TOL, relative=False,
                               details=_details(name, m, deviation=deviation, scheme_relative=scheme,
                                                tolerance_reason="the order-6 collocation's spatial error of "
                                                                 "Re lambda (order 6 and 8 agree to 2e-5, measured), "
                                                                 "the amplitude's nonlinearity (eps/L)^2 ~ 1e-9 and "
                                                                 "the peaks' interpolation (~1e-5 of the rate)")))
        out += period_records(name, label, m, variant, {})
        out.append(mac_record(name, label, m, variant))
    return out


def register_cases() -> None:
    """The time-domain solver against the linear modes (:func:`verification.cases.dynamics.register_cases` calls it)."""
    modes = "analysis.scene_modes (riser modes): the eigenvalue lambda and the shape of the seeded mode"
    register(Case(name="dynamics.time.tensioned_beam", area="dynamics", variant="scene",
                  reference=modes + " of a pinned-pinned beam stretched to 1 kN in air, modes 1 and 2",
                  metric="period", tolerance=PERIOD_RTOL, relative=True, quick=False,
                  tolerance_reason=PERIOD_REASON, compute=tensioned_beam_case))
    register(Case(name="dynamics.time.drag_decay", area="dynamics", variant="scene",
                  reference=modes + " of the beam in water under a uniform 0.1 m/s current: the damping ratio "
                                    "-Re lambda/|lambda| of the Morison drag linearised about the current",
                  metric="damping ratio", tolerance=DECAY_RTOL, relative=True, quick=False,
                  tolerance_reason="the scheme's own error of the decay rate at the steps taken (1.5e-4, predicted "
                                   "from the amplification matrix and reported) and the rest (<= 1e-4: the "
                                   "residual record) hold well inside; a drag linearised as U u instead of 2 U u, "
                                   "the wrong coefficient or no drag damping are off by >= 0.5",
                  compute=drag_decay_case))
    register(Case(name="dynamics.time.cantilever_flutter", area="dynamics", variant="scene",
                  reference=modes + " of scenes/cantilever_pipe_conveying_fluid.toml at 0.995 and 1.005 times its "
                                    "flutter speed: Re lambda of the least stable mode",
                  metric="growth rate", units="1/s", tolerance=DECAY_RTOL, relative=True, quick=False,
                  tolerance_reason="the 1e-3 asked of a growth rate; reached with a margin of 10: the scheme's "
                                   "error of the rate at the steps taken (5e-5 to 9e-5, predicted from the "
                                   "amplification matrix and reported), the spatial error at order 6 (2e-5) "
                                   "and the amplitude's nonlinearity (1e-8); a wrong verdict (sign) is off by 2",
                  compute=cantilever_flutter_case))
