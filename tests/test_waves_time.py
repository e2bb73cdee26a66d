"""The time-domain wave and invariance cases: d'Alembert's axial wave in a taut bar, the ringing
against rho_inf, the planar and 3-D models, a rotation about the vertical (verification.cases.
dynamics_waves, invariance_time; the scenes in verification.builders.time_domain)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from verification.builders import time_domain as td
from verification.cases import dynamics_waves as dw
from verification.cases import invariance_time as it
from verification.references import waves as ref
from verification.registry import cases, within_tolerance


def _judged(m, case_tolerance=None, relative=False):
    tol = m.tolerance if m.tolerance is not None else case_tolerance
    rel = m.relative if m.relative is not None else relative
    return within_tolerance(m.value, m.reference, tol, relative=rel, sense=m.sense or "two_sided")


def test_the_cases_are_registered_in_their_areas():
    names = {c.name: c for c in cases()}
    for name, area in (("dynamics.waves.axial_bar", "dynamics"), ("dynamics.waves.axial_bar.rho_inf", "dynamics"),
                       ("invariance.time.planar_vs_3d", "invariance"),
                       ("invariance.time.rotation_about_vertical", "invariance")):
        assert names[name].area == area and not names[name].quick, name


@pytest.mark.parametrize("t", [0.03, 0.07, 0.12, 0.17, 0.25, 0.33])
def test_dalembert_images_agree_with_the_modal_series(t):
    b, st = td.BAR, td.STEP
    s = np.linspace(0.0, b["L"], 11)
    images = ref.dalembert_tension(s, t, b["L"], b["EA"], b["mass"], st["v"], st["ramp"])
    modes = ref.modal_tension(s, t, b["L"], b["EA"], b["mass"], st["v"], st["ramp"])
    # 4000 modes: the series' tail at a front still rising at the driven end (t < t_r) is ~1e-4 of
    # m c v (measured 1.4e-4 at t = 0.03 s), ~1e-10 elsewhere
    err = float(np.max(np.abs(images - modes))) / td.tension_step()
    assert err < (1e-3 if t < st["ramp"] else 1e-8), f"images vs modes at t = {t}: {err:.3g} of m c v"


def test_the_time_series_gives_the_ramped_velocity():
    from analysis.motions import end_motion
    sim = td.simulate_bar(0.5)
    motion = end_motion(sim.scene, "top")
    t = np.linspace(0.0, td.BAR_DURATION, 2001)
    rate = np.array([motion.rate("heave", x) for x in t])
    err = float(np.max(np.abs(rate - ref.ramped_step_velocity(t, td.STEP["v"], td.STEP["ramp"])))) / td.STEP["v"]
    # the cubic spline through rows t_r/40 apart: measured 1.9e-6 of v
    assert err < 1e-5, f"spline velocity error {err:.3g} of v"


@pytest.fixture(scope="module")
def axial():
    return dw.axial_bar_case()


def test_the_front_arrives_and_reflects_as_dalembert_says(axial):
    arrivals = [m for m in axial if m.metric.startswith("arrival")]
    assert len(arrivals) == 3
    for m in arrivals:
        # measured: 5.9e-5, 9.8e-5, 1.7e-4 s late (tolerances 1.2e-4, 2.4e-4, 3.6e-4 s)
        assert _judged(m), (f"{m.metric}: {m.value:.6f} s against {m.reference:.6f} s, tolerance {m.tolerance:.3g} s "
                            f"({m.details['tolerance_reason']})")
        assert m.value > m.reference, f"{m.metric}: {m.value:.6f} s: the scheme's phase error lags, never leads"


def test_the_tension_steps_by_m_c_v_and_doubles_at_the_fixed_end(axial):
    steps = [m for m in axial if m.units == "N"]
    assert [m.reference for m in steps] == [td.tension_step(), 2 * td.tension_step()]
    for m in steps:
        # measured: 9999.7 N and 19999.9 N
        assert _judged(m), f"{m.metric}: {m.value:.2f} N against {m.reference:.0f} N (rtol {m.tolerance:g})"
    ringing = next(m for m in axial if m.metric.startswith("overshoot"))
    assert 0.0 < ringing.value < 0.01, f"overshoot {ringing.value:.3g} of m c v (measured 2.6e-3)"


def test_the_phase_lag_bounds():
    # the trapezoid's relative period error (omega dt)^2/12 for rho_inf = 1; more for rho_inf < 1
    assert dw.time_phase_lag(1.0, 0.1) == pytest.approx(0.1 ** 2 / 12, rel=2e-2)
    assert dw.time_phase_lag(0.0, 0.1) > dw.time_phase_lag(0.5, 0.1) > dw.time_phase_lag(1.0, 0.1) > 0
    assert dw.space_phase_error(0.4) == pytest.approx(0.4 ** 4 / 720, rel=5e-2)


@pytest.fixture(scope="module")
def rho_records():
    return dw.rho_inf_case()


def _by(records, metric_start, rho):
    return next(m for m in records if m.metric.startswith(metric_start) and m.variant == f"rho_inf={rho:g}")


def test_rho_inf_1_rings_the_most_with_fixed_steps(rho_records):
    ring = {r: _by(rho_records, "ringing on the plateau at s = L/2, fixed steps, at the steps", r).value
            for r in dw.RHO_VALUES}
    # measured: 3.7e-5, 9.2e-4, 1.18e-3, 1.25e-3 (less dissipation, more ringing); 7.9e-3 at 1 when the
    # end conditions held at the alpha-level, whose alternating miss rang on top of the scheme's
    assert ring[0.0] < ring[0.5] < ring[0.8] < ring[1.0], f"fixed-step ringing {ring}"
    claim = next(m for m in rho_records if m.sense == "at_least")
    assert _judged(claim), f"ringing(1) - max(others) = {claim.value:.3g}"


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8])
def test_riser_simulate_runs_the_bar_at_rho_inf(rho, rho_records):
    done = _by(rho_records, "riser simulate reached", rho)
    assert _judged(done), f"rho_inf = {rho}: {done.details['message']}"
    ring = _by(rho_records, "ringing on the plateau at s = L/2, riser simulate", rho).value
    # measured 3.2e-4 at 0, 9.1e-4 at 0.5, 1.3e-3 at 0.8: the scheme's own ringing (fixed steps)
    assert 0.0 < ring < 2e-3, f"rho_inf = {rho}: ringing {ring:.3g}"


def test_riser_simulate_runs_the_bar_at_rho_inf_1(rho_records):
    done = _by(rho_records, "riser simulate reached", 1.0)
    assert _judged(done), f"rho_inf = 1: {done.details['message']}"


def test_the_outputs_between_the_steps_ring_no_more_than_the_steps_at_rho_inf_1(rho_records):
    steps = _by(rho_records, "ringing on the plateau at s = L/2, fixed steps, at the steps", 1.0).value
    outputs = _by(rho_records, "ringing on the plateau at s = L/2, fixed steps, outputs", 1.0).value
    # measured 1.25e-3 at the steps, 1.3e-3 at the outputs (7.9e-3 and 0.40 when the end conditions
    # held at the alpha-level)
    assert outputs < 2 * steps, f"outputs {outputs:.3g}, steps {steps:.3g}"


@pytest.mark.slow
def test_planar_and_3d_models_give_the_same_top_tension():
    diff, same = it.planar_vs_3d_case()
    # measured 9.9e-9 of the range (the same steps: Newton's tolerance); tolerance 2.9e-2
    assert _judged(diff), f"{diff.value:.3g} of the top tension range, tolerance {diff.tolerance:.3g}"
    assert diff.value < 1e-6 and same.value == 1.0, f"{diff.value:.3g}, same steps: {same.details}"


@pytest.mark.slow
def test_a_rotation_about_the_vertical_leaves_the_tensions():
    top, anchor, static = it.rotation_case()
    for m in (top, anchor):
        # measured 1.2e-3 (top) and 2.7e-3 (anchor) of the range; tolerances 3.0e-2 and 8.5e-2
        assert _judged(m), f"{m.metric}: {m.value:.3g}, tolerance {m.tolerance:.3g} ({m.details['tolerance_reason']})"
    assert static.value < 1e-6, f"statics differ by {static.value:.3g} of max T (measured 1.3e-8)"
    assert math.isclose(top.details["rotation_deg"], td.ROTATION_DEG)


def test_a_case_keeps_each_warning_riser_simulate_prints_once():
    """The SCR with a given first step of 5 s (over its 4 s ramp, warned before the run) simulated for
    0.2 s: the warnings a case records are the summary's, each text once over the runs it compares."""
    import analysis

    scene = td.scr_scene("planar", 1e-3)
    for key, value in (("dynamics.dt", 5.0), ("dynamics.duration", 0.2)):
        scene = analysis.scene_with_value(scene, key, value)
    sim = analysis.simulate_scene(scene)
    printed = analysis.simulation_summary(sim)["warnings"]
    assert any(w.startswith("dynamics.dt = 5 s") for w in printed), printed
    assert td.run_warnings(sim, sim) == printed
