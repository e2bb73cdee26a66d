r"""Area ``dynamics``: the time integrator's energy balance (seed II.112, II.120-II.133, II.2, App. C).

A pinned-pinned tensioned beam in air, drag, damping, current and internal flow absent, started
on its computed modes (``riser modes``) and integrated with fixed steps through the code
``riser simulate`` runs (:mod:`verification.builders.energy`).  Its energy (kinetic, rotary,
strain T^2/2EA, bending, the potential of the weight; :mod:`analysis.energy`, on the solution's
own collocation polynomials) minus the work of the end forces on the ends' motion, plus the work
of the small-strain moment balance P_e (the seed's II.2 drops e zeta x F), is the model's conserved
quantity B.

Cases
-----
``dynamics.energy.conservation``
    rho_inf = 1 (no numerical dissipation), modes 1 and 2 with the same energy, 2 periods of mode 1
    at 50, 100, 200 and 400 steps per period: the largest relative change of B over the run falls
    as dt^2 (observed order at the finest pair, within 0.1 of the design order 2), and what is left
    after the dt^2 term is removed (Richardson) falls as dt^4 -- the balance closes, no term is
    missing; the beam at rest with its top surging: the balance against the work put in by the end
    forces falls as dt^2; beside them, as data, E alone (II.2's P_e not counted) and the top's
    position drift.
``dynamics.energy.dissipation``
    rho_inf = 0.8 and 0.5 on the beam with EA 1000 times larger (P_e 1000 times smaller), mode 1
    (omega dt = 0.1), mode 4 (omega dt = 1) and both with the same energy, 4 periods at 60 steps
    per period: the energy decay rate of each mode against 2 ln|mu_p(i omega dt)|/dt, mu_p the
    principal root of the method's amplification (:mod:`verification.references.dissipation`, from
    the method's defining equations): the loss of the low mode is small and the high mode's is the
    amplification's; the two-mode run loses what its components lose, at every step.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..builders import energy as eb
from ..references import dissipation as ref
from ..registry import Case, Measurement, register, verify_command

#: Steps per period of mode 1 of the conservation runs (each halving the step).
CONSERVATION_STEPS = (50, 100, 200, 400)
CONSERVATION_SEEDS = (0, 1)
CONSERVATION_PERIODS = 2.0
#: The driven runs: the beam at rest, its top surging (amplitude m, period s, ramp s): between the
#: periods of modes 1 (1.16 s) and 2 (0.41 s), 1e-4 L, ramped in over half a period.
SURGE = (1e-3, 0.8, 0.4)
#: The band of the observed order: the dt^4 remainder (below) changes the ratio of two drifts by a
#: fraction (omega_2 dt)^2 ~ 0.03 at the finest pair (omega_2 dt = 2 pi 2.8 / 200), 0.04 in the order;
#: 0.1 is the band asked of every observed order of the time-domain solver.
ORDER_TOL = 0.1
DESIGN_ORDER = 2.0
#: The remainder after the dt^2 term: design order 4 (the scheme and the works' mean-state rules are
#: symmetric: no odd terms); at least 3 -- a dt-independent imbalance (a missing term: P_e left out
#: leaves 2e-3 of the energy) gives 0.
REMAINDER_ORDER = 3.0

#: The dissipation runs: the stiff beam, mode 1 and mode 4 (omega_4 / omega_1 = 9.8), 60 steps per
#: period of mode 1 (omega_1 dt = 0.105, omega_4 dt = 1.02), 4 periods of mode 1.
DISSIPATION_BEAM = "stiff_weightless"
DISSIPATION_RHO = (0.8, 0.5)
LOW, HIGH = 0, 3
DISSIPATION_STEPS = 60
DISSIPATION_PERIODS = 4.0
#: Mode 1's amplitude (m): the stiff beam hardens as (3/32)(EA/T)(k eps)^2 = 2e-6 of its frequency at
#: 1e-4 m (EA/T = 2e5), and mode 4, seeded with the same energy, as much.
DISSIPATION_AMPLITUDE = 1e-4
#: The spurious root's part of the start is waited out to this fraction before a rate is fitted.
TRANSIENT_FRACTION = 1e-6
#: Relative tolerance of a decay rate: the fit's floor is the rate it finds at rho_inf = 1 (zero
#: dissipation; reported beside each record as rate_at_rho_1: 0.7 % of the smallest rate, mode 1 at
#: rho_inf = 0.8, and <= 0.2 % of the others, measured), and the model's own P_e is 1e-6 of the motion
#: on the stiff beam; a rate from a 1 % wrong omega dt (the rate goes as (omega dt)^4 at small omega dt)
#: is off by 4 %, the other root or a damping of the velocity states alone by far more.
RATE_RTOL = 1e-2
#: The two-mode run against the sum of its one-mode runs (same rho_inf and steps, so the energy's
#: O((omega dt)^2) oscillation within a period, up to 4 % of mode 4's at omega dt = 1, is in both).
MIXED_TOL = 1e-4
MIXED_REASON = ("the modes' cross term in E at the start (cross_term_at_start, ~1e-5: the settled start's "
                "second-order parts) and their coupling through the tension at these amplitudes, "
                "(EA/T)(k eps)^2 ~ 1e-5, stay below 1e-4 of B(0); a loss moved from one mode to the other by "
                "1 % of mode 4's (6e-4 of B(0) at rho_inf = 0.8, 5e-3 at 0.5) fails")


# --------------------------------------------------------------------------- #
# conservation                                                                #
# --------------------------------------------------------------------------- #
def _conservation_runs() -> list[eb.EnergyRun]:
    return [eb.energy_run("beam", 1.0, CONSERVATION_SEEDS, n, CONSERVATION_PERIODS) for n in CONSERVATION_STEPS]


def _driven_runs() -> list[eb.EnergyRun]:
    return [eb.energy_run("beam", 1.0, (), n, CONSERVATION_PERIODS, surge=SURGE) for n in CONSERVATION_STEPS]


def driven_drift(run: eb.EnergyRun) -> float:
    """max |B(t) - B(0)| / max |end work| of a run started at rest: the balance against the energy put in."""
    b = run.balanced
    return float(np.max(np.abs(b - b[0])) / np.max(np.abs(run.parts["end_work"])))


def _unbalanced(run: eb.EnergyRun) -> float:
    """max |E(t) - E(0) - end work| / B(0): the change of E when P_e (II.2) is not counted."""
    change = run.oscillation - run.oscillation[0] - run.parts["end_work"]
    return float(np.max(np.abs(change)) / run.balanced[0])


def conservation_case() -> list[Measurement]:
    """The energy balance at rho_inf = 1: its drift against dt (order 2) and its closure."""
    name = "dynamics.energy.conservation"
    cmd = verify_command(name)
    runs = _conservation_runs()
    drifts = [eb.relative_drift(r) for r in runs]
    orders = eb.observed_orders(drifts)
    remainders = [eb.extrapolated_remainder(a, b) for a, b in zip(runs[:-1], runs[1:])]
    remainder_orders = eb.observed_orders(remainders)
    finest = runs[-1]
    driven = _driven_runs()
    driven_drifts = [driven_drift(r) for r in driven]
    driven_orders = eb.observed_orders(driven_drifts)
    common = {"steps_per_period": list(CONSERVATION_STEPS), "dt_s": [r.dt for r in runs], "drifts": drifts,
              "orders": orders, "remainders": remainders, "remainder_orders": remainder_orders,
              "omega_dt": [[w * r.dt for w in r.omegas] for r in runs], "seeded_modes": [k + 1 for k in CONSERVATION_SEEDS],
              "motion_energy_J": float(finest.balanced[0]), "rest_energy_J": finest.rest,
              "run_wall_s": [r.wall_time for r in runs], "beam": eb.BEAM, "gravity_m_s2": eb.GRAVITIES["beam"],
              "order_s": eb.ORDER, "command": cmd}
    figure = {"title": "Energy balance at rho_inf = 1: largest relative change of B over 2 periods against dt",
              "x_label": "dt / T_1 [-]", "y_label": "max |B(t) - B(0)| / B(0) [-]", "log_x": True, "log_y": True,
              "kind": "line", "command": cmd,
              "series": [{"label": "B = E - end work + work of P_e (time-domain runs)",
                          "x": [1.0 / n for n in CONSERVATION_STEPS], "y": drifts, "role": "computed"},
                         {"label": "after the dt^2 term removed (Richardson of successive runs)",
                          "x": [1.0 / n for n in CONSERVATION_STEPS[1:]], "y": remainders, "role": "computed"},
                         {"label": "E - end work (P_e of II.2 not counted)",
                          "x": [1.0 / n for n in CONSERVATION_STEPS], "y": [_unbalanced(r) for r in runs],
                          "role": "computed"},
                         {"label": "top surging from rest: max |B - B(0)| / max |end work|",
                          "x": [1.0 / n for n in CONSERVATION_STEPS], "y": driven_drifts, "role": "computed"},
                         {"label": "slope 2 through the finest drift",
                          "x": [1.0 / n for n in CONSERVATION_STEPS],
                          "y": [drifts[-1] * (CONSERVATION_STEPS[-1] / n) ** 2 for n in CONSERVATION_STEPS],
                          "role": "reference"}]}
    history = {"title": "Energy of the motion at rho_inf = 1, 400 steps per period: its parts",
               "x_label": "t / T_1 [-]", "y_label": "energy / B(0) [-]", "log_x": False, "log_y": False,
               "kind": "line", "command": cmd, "series": []}
    every = max(1, finest.steps // 200)
    for label, values in (("B (conserved)", finest.balanced),
                          ("E - E_rest", finest.oscillation),
                          ("kinetic + rotary", finest.parts["kinetic"] + finest.parts["rotary"]),
                          ("work of P_e (II.2)", finest.parts["defect_work"])):
        history["series"].append({"label": label, "x": (finest.times[::every] / finest.period).tolist(),
                                  "y": (values[::every] / finest.balanced[0]).tolist(), "role": "computed"})
    out = [Measurement(value=orders[-1], reference=DESIGN_ORDER, tolerance=ORDER_TOL, variant="rho_inf=1",
                       metric=f"observed order in dt of the energy drift, {CONSERVATION_STEPS[-2]} -> "
                              f"{CONSERVATION_STEPS[-1]} steps per period",
                       details={**common, "figures": [figure, history],
                                "tolerance_reason": "the dt^4 remainder moves the ratio of the finest pair's "
                                                    "drifts by (omega_2 dt)^2 ~ 3 %, 0.04 in the order; 0.1 is "
                                                    "the band asked of the time solver's observed orders"}),
           Measurement(value=remainder_orders[-1], reference=REMAINDER_ORDER, tolerance=0.0, sense="at_least",
                       variant="rho_inf=1",
                       metric="observed order of the balance's remainder after its dt^2 term (Richardson), "
                              "finest pair",
                       details={**common, "tolerance_reason": "design order 4 (the scheme and the works' "
                                                              "mean-state rules are symmetric: no dt^3 term); a "
                                                              "term missing from the balance leaves a remainder "
                                                              "independent of dt (order 0)"}),
           Measurement(value=driven_orders[-1], reference=DESIGN_ORDER, tolerance=ORDER_TOL,
                       variant="rho_inf=1, top surging",
                       metric=f"observed order in dt of the balance against the end forces' work, top surging "
                              f"{SURGE[0]:g} m at {SURGE[1]:g} s from rest, {CONSERVATION_STEPS[-2]} -> "
                              f"{CONSERVATION_STEPS[-1]} steps per period",
                       details={**common, "driven_drifts": driven_drifts, "driven_orders": driven_orders,
                                "surge_amplitude_period_ramp": list(SURGE),
                                "end_work_max_J": float(np.max(np.abs(driven[-1].parts["end_work"]))),
                                "driven_run_wall_s": [r.wall_time for r in driven],
                                "tolerance_reason": "as for the free oscillation: the order within 0.1 of 2; "
                                                    "the end work, F . dX of the top's position states at the "
                                                    "step's mean state, is the only energy put in"}),
           Measurement(value=drifts[-1], reference=None, sense="info", variant="rho_inf=1",
                       metric=f"max |B(t) - B(0)| / B(0) over {CONSERVATION_PERIODS:g} periods, "
                              f"{CONSERVATION_STEPS[-1]} steps per period", details=common),
           Measurement(value=_unbalanced(finest), reference=None, sense="info", variant="rho_inf=1",
                       metric="max |E(t) - E(0) - end work| / B(0): without the work of the small-strain "
                              "moment balance (II.2)",
                       details={**common, "defect_work_max": float(np.max(np.abs(finest.parts["defect_work"]))
                                                                   / finest.balanced[0]),
                                "why": "the seed's moment balance carries zeta x F where r_s x F = (1 + e) zeta "
                                       "x F; the shear then works (1 + e) Q omega in the force balance and Q omega "
                                       "in the moment balance; the difference, e Q omega per length, is of "
                                       "relative order e (0.0025 .. 0.0075 here) of the bending energy"}),
           Measurement(value=float(finest.top_displacement.max()), reference=None, sense="info", units="m",
                       variant="rho_inf=1",
                       metric="largest displacement of the top's position states (its velocity held at zero)",
                       details={**common, "by_steps": [float(r.top_displacement.max()) for r in runs]})]
    return out


# --------------------------------------------------------------------------- #
# dissipation                                                                 #
# --------------------------------------------------------------------------- #
def _run(rho: float, seeds: tuple) -> eb.EnergyRun:
    return eb.energy_run(DISSIPATION_BEAM, rho, seeds, DISSIPATION_STEPS, DISSIPATION_PERIODS,
                         DISSIPATION_AMPLITUDE)


@functools.lru_cache(maxsize=None)
def _mode_study(rho: float, seed: int) -> dict:
    """The fitted and the predicted energy decay rate of one mode at rho_inf (JSON-ready)."""
    run = _run(rho, (seed,))
    omega = run.omegas[0]
    principal, spurious = ref.roots(rho, 1j * omega * run.dt)
    start = ref.transient_steps(rho, omega, run.dt, TRANSIENT_FRACTION) * run.dt
    omega_h = math.atan2(principal.imag, principal.real) / run.dt
    rate = eb.fitted_decay_rate(run, start, omega_h)
    floor = eb.fitted_decay_rate(_run(1.0, (seed,)), start, omega_h)
    return {"rate": rate, "predicted": ref.energy_decay_rate(rho, omega, run.dt), "rate_at_rho_1": floor,
            "omega_rad_s": omega, "omega_dt": omega * run.dt, "mode": seed + 1, "dt_s": run.dt,
            "fit_start_s": start, "spurious_root": abs(spurious), "principal_root": abs(principal),
            "loss_over_run": float(1.0 - run.balanced[-1] / run.balanced[0]),
            "loss_per_period": float(1.0 - math.exp(ref.energy_decay_rate(rho, omega, run.dt) * 2 * math.pi / omega)),
            "steps": run.steps, "run_wall_s": run.wall_time}


def _mixed_prediction(rho: float) -> tuple[np.ndarray, np.ndarray, dict]:
    """(t (K,), predicted B/B(t0) of the two-mode run (K,), numbers): E_k e^{r_k (t - t0)} summed, E_k
    the one-mode runs' B at t0 (the end of the slower transient)."""
    low, high = _run(rho, (LOW,)), _run(rho, (HIGH,))
    start = max(ref.transient_steps(rho, w, low.dt, TRANSIENT_FRACTION) for w in low.omegas + high.omegas)
    rates = [ref.energy_decay_rate(rho, w, low.dt) for w in (low.omegas[0], high.omegas[0])]
    t = low.times[start:] - low.times[start]
    e_low, e_high = float(low.balanced[start]), float(high.balanced[start])
    predicted = (e_low * np.exp(rates[0] * t) + e_high * np.exp(rates[1] * t)) / (e_low + e_high)
    return low.times[start:], predicted, {"start_step": start, "energy_low_J": e_low, "energy_high_J": e_high,
                                          "rates": rates}


def dissipation_figures(cmd: str) -> list[dict]:
    """B/B(0) of the two-mode run at rho_inf = 1, 0.8, 0.5 against time (with the amplification's prediction),
    and the energy loss per step against omega dt (the amplification's curve, the measured modes)."""
    history = {"title": "Modes 1 and 4 with the same energy: B(t) / B(0) at rho_inf = 1, 0.8, 0.5 "
                        "(omega_1 dt = 0.1, omega_4 dt = 1)",
               "x_label": "t / T_1 [-]", "y_label": "B / B(0) [-]", "log_x": False, "log_y": True, "kind": "line",
               "command": cmd, "series": []}
    for rho in (1.0,) + DISSIPATION_RHO:
        run = _run(rho, (LOW, HIGH))
        history["series"].append({"label": f"rho_inf = {rho:g}, time-domain", "x": (run.times / run.period).tolist(),
                                  "y": (run.balanced / run.balanced[0]).tolist(), "role": "computed"})
        if rho < 1.0:
            t, predicted, _ = _mixed_prediction(rho)
            k = len(run.times) - len(t)
            scale = run.balanced[k] / run.balanced[0]
            history["series"].append({"label": f"rho_inf = {rho:g}, amplification matrix",
                                      "x": (t / run.period).tolist(), "y": (scale * predicted).tolist(),
                                      "role": "reference"})
    z = np.geomspace(0.03, 3.0, 60)
    per_step = {"title": "Energy lost per step by an undamped mode against omega dt",
                "x_label": "omega dt [-]", "y_label": "1 - |mu_p(i omega dt)|^2 [-]", "log_x": True, "log_y": True,
                "kind": "line", "command": cmd, "series": []}
    for rho in DISSIPATION_RHO:
        per_step["series"].append({"label": f"rho_inf = {rho:g}: principal root of the amplification",
                                   "x": z.tolist(), "y": [1.0 - abs(ref.roots(rho, 1j * x)[0]) ** 2 for x in z],
                                   "role": "reference"})
        studies = [_mode_study(rho, k) for k in (LOW, HIGH)]
        per_step["series"].append({"label": f"rho_inf = {rho:g}: modes 1 and 4, time-domain",
                                   "x": [s["omega_dt"] for s in studies],
                                   "y": [1.0 - math.exp(s["rate"] * s["dt_s"]) for s in studies],
                                   "role": "computed"})
    return [history, per_step]


def dissipation_case() -> list[Measurement]:
    """Energy decay rates of a low and a high mode at rho_inf < 1 against the amplification's principal root."""
    name = "dynamics.energy.dissipation"
    cmd = verify_command(name)
    out = []
    rate_reason = ("the fit's floor, the rate it finds at rho_inf = 1 (rate_at_rho_1), is 0.7 % of the smallest "
                   "rate (mode 1 at rho_inf = 0.8) and <= 0.2 % of the others; P_e is 1e-6 of the motion on the "
                   "stiff beam; a 1 % wrong omega dt moves a rate by 4 %, the other root or a damping of the "
                   "velocity states alone by far more")
    for rho in DISSIPATION_RHO:
        v = f"rho_inf={rho:g}"
        for seed, words in ((LOW, "low"), (HIGH, "high")):
            s = _mode_study(rho, seed)
            out.append(Measurement(value=s["rate"], reference=s["predicted"], tolerance=RATE_RTOL, relative=True,
                                   variant=v, units="1/s",
                                   metric=f"energy decay rate of mode {seed + 1} ({words}, omega dt = "
                                          f"{s['omega_dt']:.2f})",
                                   details={**s, "command": cmd, "tolerance_reason": rate_reason}))
        mixed, low_run, high_run = _run(rho, (LOW, HIGH)), _run(rho, (LOW,)), _run(rho, (HIGH,))
        apart = mixed.balanced - low_run.balanced - high_run.balanced
        low, high = _mode_study(rho, LOW), _mode_study(rho, HIGH)
        details = {"cross_term_at_start": float(apart[0] / mixed.balanced[0]), "command": cmd,
                   "loss_over_run": float(1.0 - mixed.balanced[-1] / mixed.balanced[0]),
                   "low_loss_per_period": low["loss_per_period"], "high_loss_per_period": high["loss_per_period"],
                   "tolerance_reason": MIXED_REASON}
        if rho == DISSIPATION_RHO[-1]:
            details["figures"] = dissipation_figures(cmd)
        out.append(Measurement(value=float(np.max(np.abs(apart)) / mixed.balanced[0]), reference=0.0,
                               tolerance=MIXED_TOL, sense="at_most", relative=False, variant=v, units="",
                               metric="modes 1 and 4 together: max |B_1+4 - B_1 - B_4| / B_1+4(0) (each mode loses "
                                      "what it loses alone)",
                               details=details))
        out.append(Measurement(value=low["loss_per_period"] / high["loss_per_period"], reference=None, sense="info",
                               variant=v, units="",
                               metric="energy lost per period: mode 1 over mode 4 (the amplification's)",
                               details={"low": low, "high": high, "command": cmd}))
    return out


def register_cases() -> None:
    """The energy cases (called by :func:`verification.cases.dynamics.register_cases`)."""
    register(Case(
        name="dynamics.energy.conservation", area="dynamics", variant="scene",
        reference="conservation of the model's energy (analysis.energy: kinetic, rotary, strain T^2/2EA, bending, "
                  "weight, minus the end forces' work, plus the work of II.2's small-strain moment balance) by "
                  "the generalised-alpha method at rho_inf = 1, second order in dt",
        metric="observed order of the energy drift", tolerance=ORDER_TOL,
        tolerance_reason="per record: the order within 0.1 of 2; the remainder after the dt^2 term at least "
                         "order 3", compute=conservation_case, quick=False))
    register(Case(
        name="dynamics.energy.dissipation", area="dynamics", variant="scene",
        reference="the energy decay rate 2 ln|mu_p(i omega dt)|/dt of the generalised-alpha method's principal "
                  "root (Jansen, Whiting & Hulbert 2000; verification.references.dissipation)",
        metric="energy decay rate", units="1/s", tolerance=RATE_RTOL, relative=True,
        tolerance_reason="per record: the fit's floor (the rate found at rho_inf = 1) is <= 0.7 % of a rate; "
                         "the two-mode run within 1e-4 of B(0) of its components' sum",
        compute=dissipation_case, quick=False))
