"""Area ``waves``: a small wave reproduces the linear response (``riser simulate`` against the frequency response).

Registered by :mod:`verification.cases.waves`.  The scene is ``scenes/top_tensioned_small_wave.toml``:
the 10.75 in TTR of ``top_tensioned_sheared_current.toml`` without the current, nearly vertical in
1200 m of water (its top 5 m off the wellhead and 4.6 m under the mean level), drag-free and with
a small structural damping, in a regular wave of height H = 0.1 m (crest to trough: the
amplitude is 0.05 m) and period 10.2 s.

* The reference: :func:`analysis.wave_response`, the steady harmonic response of the linear
  problem ``riser modes`` builds (the same segments, end conditions, added mass and damping, of
  the variant with the wave loads) to the Morison inertia load of the wave at the static
  position (:mod:`analysis.response`), solved by :func:`solvers.modes.harmonic_response`.
* The computed value: :func:`analysis.simulate_scene`, the scene's own run (240 s at
  ``dynamics.tol = 1e-6``), its in-line displacement x(s, t) - x(s, 0) fitted by least squares over
  the last :data:`FIT_PERIODS` wave periods on 1, cos, sin of omega t and of 2 omega t: the steady
  first-harmonic amplitude.

Why this scene (the numbers from ``riser modes scenes/top_tensioned_small_wave.toml --n 14``):

* drag-free (C_Dn = C_Dt = 0): the drag 1/2 rho C_D D |u| u has no linear part about still water,
  so the linear response has no drag, and a run with drag would differ from it at first order in
  the drag's share of the load;
* the structural damping c_t = 21.4 N s/m^2 (``[segments.damping]``) makes every transverse mode
  decay at Re lambda = -0.0499 1/s (the modes' table: -4.9937e-2 for all 14, the mass-proportional
  damping of derivation/damping.py over m + m_a, lowered by 1e-3 by the rotary inertia): the
  transient the ramp (three periods, 30.6 s) leaves has decayed by exp(-0.0499 x 178.8) = 1.3e-4
  at the start of the fit window (t >= 209.4 s);
* the period 10.2 s (omega = 0.616 rad/s) lies midway in frequency between the 3rd and the 4th
  natural frequencies (0.528 and 0.706 rad/s: periods 11.89 s and 8.89 s), 0.088 rad/s = 1.8 decay
  rates from each: the farthest a wave can be from resonance on this riser (its modes are 0.18 rad/s
  apart), so the response is a sum of several modes with none dominant.
* the vertical top-tensioned riser of the brief is tilted by 0.24 deg: exactly vertical (x = 0
  along the riser) ``riser simulate`` stops in its first steps (Newton's line search, or a singular
  Jacobian with waves, at a residual of round-off), which this case does not mend.

What else stands in the difference (measured; the records carry them):

* the time integrator's error: the response (< 0.65 mm) is 5e-5 of the x-scale of the error test
  (a hundredth of the largest elevation, 11.95 m), so the worst relative error along the riser
  falls with the time tolerance: 1.6e-2, 6.5e-3, 8.3e-4 at tol = 1e-4, 1e-5, 1e-6 (noisy on the
  last digit; tol = 1e-7 stops at 9.7 s, Newton's line search failing at a scaled residual of
  1e-16).  The case runs the scene at 1e-6 and, for the record, at 1e-5;
* the wave's nonlinearity at H = 0.1 m, k H = 3.9e-3: its second harmonic and mean in the run's
  displacement (``second_harmonic_ratio``, ``mean_ratio``), and its effect on the first harmonic,
  an order kH smaller again;
* the kinematics at the displaced rather than the static position: k |x1| = 0.039 x 6.5e-4 m = 2.5e-5;
* the frequency response's own discretisation: its degree's change to the next (1e-11).

Measured (``riser verify --area waves --jobs 2 --force``, the run at 1e-6: 4060 steps, 21.7 s of
wall time on a free core): the worst relative error of the amplitude along the riser 9.1e-4 (at
s = 299 m; 5.0e-3 at tol = 1e-5), the points of :data:`POINTS` within 1.8e-5 .. 9.1e-4, the
phases within 8.9e-4 rad; the second harmonic 2.3e-3 of the first, the mean 1.4e-5 of it; the
effective tension's first harmonic 0.117054 N at the top against 0.117023 N (2.7e-4) and
0.062836 against 0.062817 N at the bottom (3.1e-4).
"""
from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

import analysis

from ..builders import time_domain as td
from ..registry import Case, Measurement, register

#: The scene of the case.
SCENE = Path(__file__).resolve().parents[2] / "scenes" / "top_tensioned_small_wave.toml"
#: Wave periods at the end of the run over which the steady amplitude is fitted (the transient has
#: decayed by 1.3e-4 by their start, module docstring; three periods average the integrator's
#: step-to-step error).
FIT_PERIODS = 3
#: Fractions of the riser's length at which the amplitude is compared (the output point nearest
#: each): the lower riser, mid-depth, and the upper 100 m where the wave load acts (k = 0.039 1/m:
#: the acceleration falls by e over 26 m), the top's last 5 m included.
POINTS = (0.25, 0.5, 0.75, 0.92, 0.96, 0.996)
#: Output points whose linear amplitude is at least this fraction of the largest one enter the
#: along-the-riser metric (near the pinned ends the amplitude goes to zero and a relative error
#: there measures nothing).
ALONG_FLOOR = 0.1
#: The time tolerance of the record-only run: the error's fall with the tolerance shows it is the
#: integrator's.
COARSE_TOL = 1e-5


def harmonic_fit(t: np.ndarray, y: np.ndarray, omega: float) -> dict:
    """Least-squares fit of y(t) (K,) or (K, P) on 1, cos, sin of omega t and of 2 omega t.

    Returns
    -------
    dict
        ``first`` (P,) complex Y1 with the first harmonic Re[Y1 e^{i omega t}], ``second`` (P,)
        complex Y2 likewise at 2 omega, ``mean`` (P,), ``rms_residual`` (P,).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float).reshape(t.size, -1)
    basis = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t),
                             np.cos(2 * omega * t), np.sin(2 * omega * t)])
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    residual = y - basis @ c
    # Re[Y e^{i w t}] = Re Y cos - Im Y sin: Y = c_cos - i c_sin
    return {"mean": c[0], "first": c[1] - 1j * c[2], "second": c[3] - 1j * c[4],
            "rms_residual": np.sqrt(np.mean(residual ** 2, axis=0))}


@functools.lru_cache(maxsize=2)
def _scene(tol: float | None = None):
    scene = analysis.load_scene(SCENE)
    if tol is None:
        return scene
    return analysis.scene_with_value(scene, analysis.vary_path(scene, "dynamics.tol", tol, tol), tol)


@functools.lru_cache(maxsize=1)
def linear():
    """The frequency response of the scene (:func:`analysis.wave_response`)."""
    return analysis.wave_response(_scene())


@functools.lru_cache(maxsize=2)
def simulated(tol: float | None = None) -> dict:
    """The scene's run (at its own time tolerance, or ``tol``) fitted over the last periods at every
    output point: {"s", "first" (P,) complex, "second", "mean", "rms", "T_first" (2,) bottom and top,
    "wall_time_s", "steps", "message"}."""
    scene = _scene(tol)
    sim = analysis.simulate_scene(scene, statics=linear().static if tol is None else None)
    if not sim.success:
        raise RuntimeError(f"{scene.name} at dynamics.tol = {tol or scene.dynamics.tol}: {sim.message}")
    omega = linear().omega
    st = sim.module.STATE_INDEX
    t = sim.times
    window = t >= t[-1] - FIT_PERIODS * 2.0 * math.pi / omega - 1e-9
    x = sim.states[:, st["x"], :] - sim.states[0, st["x"], :]
    fit = harmonic_fit(t[window], x[window], omega)
    tension = harmonic_fit(t[window], sim.states[window][:, st["T"], :][:, [0, -1]], omega)
    return {"s": sim.s, "first": fit["first"], "second": fit["second"], "mean": fit["mean"],
            "rms": fit["rms_residual"], "T_first": tension["first"], "wall_time_s": sim.wall_time,
            "steps": int(sim.result.steps), "message": sim.message, "warnings": td.run_warnings(sim),
            "window_s": [float(t[window][0]), float(t[-1])]}


def _along(run: dict, lin) -> tuple[float, float, np.ndarray]:
    """(worst |A_sim / A_lin - 1| over the points above :data:`ALONG_FLOOR`, its s, the mask)."""
    reference = np.abs(lin.states(run["s"])[lin.problem.module.STATE_INDEX["x"]])
    keep = reference >= ALONG_FLOOR * reference.max()
    error = np.abs(np.abs(run["first"]) / np.where(keep, reference, 1.0) - 1.0)
    error = np.where(keep, error, 0.0)
    j = int(np.argmax(error))
    return float(error[j]), float(run["s"][j]), keep


def _figure(run: dict, lin) -> dict:
    s = run["s"]
    dense = np.linspace(0.0, lin.scene.length, 801)
    return {"kind": "line", "title": "steady in-line amplitude along the riser, 0.1 m / 10.2 s wave",
            "x_label": "s [m]", "y_label": "|x1| [m]", "series": [
                {"label": "riser simulate: first harmonic over the last 3 periods", "x": s.tolist(),
                 "y": np.abs(run["first"]).tolist(), "role": "computed"},
                {"label": "frequency response of the linear problem", "x": dense.tolist(),
                 "y": lin.amplitude("x", dense).tolist(), "role": "reference"}]}


def _measurements() -> list[Measurement]:
    lin = linear()
    run = simulated()
    ix = lin.problem.module.STATE_INDEX["x"]
    iT = lin.problem.module.STATE_INDEX["T"]
    s = run["s"]
    common = {"wave_height_m": lin.scene.environment.waves.height, "period_s": lin.period,
              "omega_rad_s": lin.omega, "linear_degree": lin.degree, "linear_degree_change": lin.degree_change,
              "linear_residual": lin.info["residual"], "fit_window_s": run["window_s"],
              "run_wall_time_s": run["wall_time_s"], "run_message": run["message"], "warnings": run["warnings"]}
    out = []
    for fraction in POINTS:
        j = int(np.argmin(np.abs(s - fraction * lin.scene.length)))
        w1 = complex(lin.states(np.array([s[j]]))[ix, 0])
        y1 = complex(run["first"][j])
        out.append(Measurement(abs(y1), abs(w1), metric=f"steady amplitude of x at s = {s[j]:.2f} m "
                                                         f"({fraction:g} L)", units="m", details={
            **common, "s_m": float(s[j]), "phase_difference_rad": float(np.angle(y1 / w1)),
            "relative_error": abs(y1) / abs(w1) - 1.0}))
    worst, where, keep = _along(run, lin)
    coarse = simulated(COARSE_TOL)
    worst_coarse, where_coarse, _ = _along(coarse, lin)
    first = np.abs(run["first"][keep])
    out.append(Measurement(worst, 0.0, metric="max over the output points with |x1| >= 0.1 max |x1| of "
                                              "| |x1_sim| / |x1_lin| - 1 |", units="", relative=False, details={
        **common, "at_s_m": where, "points": int(keep.sum()),
        "second_harmonic_ratio": float(np.max(np.abs(run["second"][keep]) / first)),
        "mean_ratio": float(np.max(np.abs(run["mean"][keep]) / first)),
        "fit_rms_over_amplitude": float(np.max(run["rms"][keep] / first)),
        "max_amplitude_m": float(np.max(first)),
        "coarse_tol": COARSE_TOL, "worst_at_coarse_tol": worst_coarse, "at_s_coarse_m": where_coarse,
        "figures": [_figure(run, lin)]}))
    ends = np.array([0.0, lin.scene.length])
    T_lin = lin.states(ends)[iT]
    for k, which in ((1, "top"), (0, "bottom")):
        out.append(Measurement(float(abs(run["T_first"][k])), float(abs(T_lin[k])), units="N",
                               metric=f"steady amplitude of the {which}'s effective tension", details={
            **common, "phase_difference_rad": float(np.angle(run["T_first"][k] / T_lin[k])),
            "static_tension_N": float(lin.static.result.sol(ends[k:k + 1])[lin.static.setup.module.STATE_INDEX["T"], 0]),
            "why": "the tension's first harmonic is the 0.24 deg tilt's projection of the sway (the constant "
                   "vertical force at the top, the pinned ends): 0.12 N on 1.6 MN, first order in H all the same"}))
    return out


def register_cases() -> None:
    """``waves.linear_response`` (called by :func:`verification.cases.waves.register_cases`)."""
    register(Case(
        name="waves.linear_response", area="waves", variant="riser simulate (wave loads) / linear problem",
        reference="analysis.wave_response: the steady harmonic response of the linear problem of riser modes "
                  "(scenes/top_tensioned_small_wave.toml, the variant with the wave loads at still water) to "
                  "the Morison inertia load of the 0.1 m / 10.2 s wave at the static position "
                  "(solvers.modes.harmonic_response)",
        metric="steady first-harmonic amplitude of the in-line displacement x(s, t) - x(s, 0), fitted over the "
               "last 3 periods of riser simulate's run, against |x1(s)| of the frequency response",
        tolerance=1e-2, relative=True, units="m",
        tolerance_reason="1 %, as the linear-response check asks; what the measured difference holds is the time "
                         "integrator's error, which falls with its tolerance (worst along the riser 1.6e-2, "
                         "6.5e-3, 8.3e-4 at dynamics.tol = 1e-4, 1e-5, 1e-6; the run uses 1e-6), the wave's "
                         "nonlinearity at k H = 3.9e-3 (second harmonic and mean recorded, their effect on the "
                         "first harmonic an order k H smaller), the kinematics at the displaced position "
                         "(k |x1| = 2.5e-5), the transient left in the fit window (1.3e-4 of its size after "
                         "the ramp) and the frequency response's discretisation (1e-11); a missing added-mass "
                         "or Froude-Krylov part of the load, or a damping read differently, moves the amplitude "
                         "by tens of per cent",
        compute=_measurements, quick=False, time_limit=600.0))
