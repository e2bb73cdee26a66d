"""Tests of the dynamics benchmark's pieces (verification/bench/dynamics.py) and of the records it
becomes (verification/cases/dynamics_moordyn.py): the error metric, the resampling, the table and the
speed ratio on made-up numbers, short runs of both solvers.  No timing is asserted: the benchmark's
numbers are printed by ``riser bench dynamics``, not judged here."""
from __future__ import annotations

import math

import numpy as np
import pytest

import analysis
from analysis import motions
from riser.cli import BENCHES
from verification.bench import dynamics as bd
from verification.bench import moordyn_peer as mp
from verification.cases import dynamics_moordyn as pd
from verification.registry import Case

P = bd.SURGE_PERIOD
T_END = bd.DURATION
#: A made-up tension: mean, first harmonic and a third harmonic [N].
COEF = np.array([2.0e6, 1.0e5, 4.0e5, 0.0, 0.0, 2.0e4, -1.0e4, 0.0, 0.0, 0.0, 0.0])


def series(t, coef=COEF):
    return bd.fourier_basis(np.asarray(t), (len(coef) - 1) // 2) @ coef


# --------------------------------------------------------------------------- #
# the error metric                                                            #
# --------------------------------------------------------------------------- #
def test_the_window_holds_the_last_periods_ends_included():
    t = np.arange(0.0, T_END + 1e-9, 0.05)
    keep = bd.window(t, T_END)
    assert t[keep][0] == pytest.approx(T_END - bd.WINDOW_PERIODS * P) and t[keep][-1] == pytest.approx(T_END)
    assert keep.sum() == bd.WINDOW_PERIODS * round(P / 0.05) + 1


def test_the_fit_recovers_a_fourier_series_whatever_the_sample_times():
    # the fit needs no interpolation: on two unrelated grids the same coefficients, to round-off
    # (1e-9 of the mean: least squares on ~400 samples of numbers ~1e6)
    for t in (np.arange(0.0, T_END + 1e-9, 0.05), np.sort(np.random.default_rng(7).uniform(15.0, T_END, 333))):
        coef = bd.periodic_part(t, series(t), T_END)
        assert np.max(np.abs(coef - COEF)) < 1e-9 * COEF[0]


def test_the_fit_refuses_a_window_with_too_few_samples():
    t = np.linspace(0.0, T_END, 9)
    with pytest.raises(ValueError, match="too few"):
        bd.periodic_part(t, series(t), T_END)


def test_the_periodic_error_is_the_rms_of_the_difference_over_the_amplitude():
    t = np.arange(0.0, T_END + 1e-9, 0.05)
    amplitude = bd.periodic_amplitude(COEF)
    # the amplitude is half the peak-to-peak of the series, by brute force on a fine grid (1e-6: the
    # 2000-point grid's sampling of the peaks, measured 1e-8)
    fine = np.linspace(0.0, P, 200001)
    assert amplitude == pytest.approx(0.5 * np.ptp(series(fine)), rel=1e-6)
    assert bd.periodic_error(t, series(t), COEF, T_END, amplitude) < 1e-12
    shifted = COEF.copy()
    shifted[1] += 3.0e3                      # a cosine of 3 kN added: RMS 3 kN / sqrt(2)
    err = bd.periodic_error(t, series(t, shifted), COEF, T_END, amplitude)
    assert err == pytest.approx(3.0e3 / math.sqrt(2.0) / amplitude, rel=1e-9)


def test_the_error_ignores_the_touchdown_ripple_but_the_raw_difference_does_not():
    t = np.arange(0.0, T_END + 1e-9, 0.05)
    amplitude = bd.periodic_amplitude(COEF)
    ripple = 2.0e4 * np.sin(2 * np.pi * 3.47 * t)          # 5 % of the amplitude, at 3.47 Hz
    err = bd.periodic_error(t, series(t) + ripple, COEF, T_END, amplitude)
    raw = bd.full_signal_difference(t, series(t) + ripple, t, series(t), T_END, amplitude)
    # the ripple's leakage into 5 harmonics of a 2-period window: < 1e-3 (measured 2e-4)
    assert err < 1e-3
    assert raw == pytest.approx(2.0e4 / math.sqrt(2.0) / amplitude, rel=0.02)   # 800 samples of a sine


def test_the_periodic_rms_difference_is_parseval():
    a, b = COEF, COEF * 0.9
    t = np.linspace(0.0, P, 100000, endpoint=False)
    direct = math.sqrt(np.mean((series(t, a) - series(t, b)) ** 2))
    assert bd.periodic_rms_difference(a, b) == pytest.approx(direct, rel=1e-9)


# --------------------------------------------------------------------------- #
# the resampling onto common times                                            #
# --------------------------------------------------------------------------- #
def test_resampling_a_smooth_tension_is_far_below_the_metric_resolution():
    t = np.arange(0.0, T_END + 1e-9, 0.05)
    grid = np.arange(0.025, T_END, 0.05)                     # halfway between every two samples
    amplitude = bd.periodic_amplitude(COEF)
    error = np.max(np.abs(bd.resample(t, series(t), grid) - series(grid))) / amplitude
    # a not-a-knot cubic spline on 200 samples a period of harmonics up to the 3rd: ~1e-7
    assert error < 1e-5
    # the estimate from the samples alone (the spline through every other sample) bounds it
    estimate = bd.resampling_error(t, series(t)) / amplitude
    assert error < estimate < 1e-4


def test_resampling_refuses_to_extrapolate():
    t = np.linspace(0.0, 10.0, 11)
    with pytest.raises(ValueError, match="leaves"):
        bd.resample(t, t, np.array([10.5]))


# --------------------------------------------------------------------------- #
# the table and the speed ratio (made-up numbers)                             #
# --------------------------------------------------------------------------- #
def fake_rows():
    project = [{"solver": bd.PROJECT, "tol": tol, "order": order, "error": err, "full_signal": 2 * err,
                "time": time * slower, "wall_time_per_second": time * slower, "steps": steps, "success": True,
                "message": "", "nodes": 99, "cpu_time": time * 40}
               for order, slower in ((4, 2.0), (6, 1.0))
               for tol, err, time, steps in ((1e-2, 1e-1, 1.0, 100), (1e-3, 1e-2, 10.0, 1000))]
    peer = [{"solver": bd.MOORDYN, "segments": n, "dt": 0.005 / f, "dt_fraction": f, "error": err, "full_signal": err,
             "time": time / f, "wall_time_per_second": time / f, "success": True, "message": "", "BA": 1.0,
             "coef": (COEF * (1 + err)).tolist()}
            for n, err, time in ((25, 0.1, 0.002), (50, 0.05, 0.005), (100, 10 ** -1.5, 0.01), (200, 0.01, 0.04))
            for f in (0.5, 0.25)]
    return project, peer


def test_the_speed_ratio_reads_the_project_curve_at_moordyns_100_segment_error():
    project, peer = fake_rows()
    sp = bd.speedup(project, peer)
    # 10^-1.5 lies halfway in log between 1e-1 and 1e-2: the time halfway in log between 1 and 10, on the
    # faster curve (order 6; order 4 takes twice as long here)
    assert sp["target_error"] == pytest.approx(10 ** -1.5) and sp["best_order"] == 6
    assert sp["time_by_order"]["4"]["interpolated"] == pytest.approx(2.0 * math.sqrt(10.0))
    assert sp["project_time"]["interpolated"] == pytest.approx(math.sqrt(10.0))
    assert sp["project_time"]["fastest_run"] == 10.0
    assert sp["speedup"]["interpolated"] == pytest.approx(0.02 / math.sqrt(10.0))   # MoorDyn at its larger step
    # a curve that never reaches the error: the project's time is inf, the ratio 0
    assert bd.speedup([project[0]], peer, 200, 0.5)["speedup"]["interpolated"] == 0.0


def test_moordyns_convergence_with_its_segments():
    _, peer = fake_rows()
    c = bd.convergence(peer, 0.25, amplitude=bd.periodic_amplitude(COEF))
    assert c["segments"] == [25, 50, 100, 200] and c["monotone"]
    assert c["observed_orders"][0] == pytest.approx(1.0)
    assert set(c["step_effect"]) == {"25", "50", "100", "200"}
    peer[2]["error"] = peer[3]["error"] = 0.2                 # 50 segments worse than 25 at both steps
    assert not bd.convergence(peer, 0.25)["monotone"]


def test_the_table_rows_say_what_each_run_is():
    project, peer = fake_rows()
    head = bd.HEADER.split()
    assert head[:3] == ["solver", "tol/N", "dt"]
    line = bd.format_row(project[0]).split()
    assert line[:4] == ["project", "o4", "1e-02", "adaptive"] and line[-1] == "ok"
    assert float(line[4]) == 0.1 and float(line[6]) == 2.0
    line = bd.format_row(peer[0]).split()
    assert line[:3] == ["MoorDyn", "25", "10.000"] and float(line[3]) == 0.1


def fake_data():
    project, peer = fake_rows()
    data = {"command": bd.COMMAND, "duration_s": T_END, "ramp_s": bd.RAMP_TIME, "error_metric": bd.ERROR_METRIC,
            "reference": {"tol": 3e-6, "order": 6, "time_refinement": 1e-3, "space_refinement": 2e-3},
            "project": project, "moordyn": peer,
            "physics_checks": [], "convergence": bd.convergence(peer, 0.25), "settings": {},
            "histories": {"times": [0.0, 1.0], "project_kN": [2000.0, 2001.0], "moordyn_times": [0.0, 1.0],
                          "moordyn_kN": [2000.0, 2000.5], "moordyn_segments": 200}}
    data.update(bd.speedup(project, peer))
    return data


def test_the_summary_says_the_target_is_not_met():
    text = bd.format_summary(fake_data())
    assert "target >= 10x: NOT met" in text and "monotone: yes" in text


# --------------------------------------------------------------------------- #
# the records                                                                 #
# --------------------------------------------------------------------------- #
def judged(case_name, area, measurements):
    case = Case(name=case_name, area=area, variant="dynamic cable", reference="-", metric="-", tolerance=0.0,
                tolerance_reason="test", sense="info", compute=lambda: measurements)
    return case.run()


def test_the_speed_records_are_curves_and_a_failing_target():
    records = judged("speed.dynamics.moordyn", "speed", pd.speed_measurements(fake_data()))
    curves = [r for r in records if r.metric == "work_precision"]
    assert [r.details["solver"] for r in curves] == [f"{bd.PROJECT}, order 4", f"{bd.PROJECT}, order 6",
                                                     f"{bd.MOORDYN}, step 0.5 x the peer's stable step",
                                                     f"{bd.MOORDYN}, step 0.25 x the peer's stable step"]
    assert all(r.passed is None for r in curves) and len(curves[0].details["points"]) == 2
    (target,) = [r for r in records if r.metric == "speedup_vs_moordyn_at_100_segments"]
    assert target.details["sense"] == "at_least" and target.reference == 10.0 and target.tolerance == 0.0
    assert target.value == pytest.approx(0.02 / math.sqrt(10.0)) and target.passed is False    # honest FAIL
    fig = curves[0].details["figures"][0]
    assert fig["log_x"] and fig["log_y"]
    assert [s["role"] for s in fig["series"]] == ["computed", "computed", "reference", "reference"]


def test_the_dynamics_records_judge_the_trend_and_the_200_segment_difference():
    records = judged("dynamics.moordyn.fairlead_tension", "dynamics", pd.dynamics_measurements(fake_data()))
    info = [r for r in records if r.details["sense"] == "info"]
    assert [r.details["segments"] for r in info] == [25, 50, 100, 200]
    trend, last = [r for r in records if r.details["sense"] == "at_most"]
    assert trend.value == 0.0 and trend.passed is True and trend.details["resolution"] == 2e-3
    # the made-up 200-segment difference, 1e-2, lies above DIFFERENCE_200 (2e-3): a FAIL; a tenth of it passes
    assert last.value == pytest.approx(0.01) and last.tolerance == pd.DIFFERENCE_200 and last.passed is False
    assert last.details["figures"][0]["series"][0]["label"] == "project, reference run"
    data = fake_data()
    data["convergence"]["errors"][-1] = 1e-3
    last = judged("dynamics.moordyn.fairlead_tension", "dynamics", pd.dynamics_measurements(data))[-1]
    assert last.value == pytest.approx(1e-3) and last.passed is True


def test_an_increase_counts_only_above_the_references_resolution():
    data = fake_data()
    c = data["convergence"]
    c["errors"] = [2e-2, 7e-3, 4.7e-3, 4.8e-3]          # the last doubling within the resolution
    data["reference"]["space_refinement"] = 8e-3
    trend = pd.dynamics_measurements(data)[-2]
    assert trend.value == 0.0 and trend.details["strict_increases"] == 1
    c["errors"] = [2e-2, 7e-3, 9e-3, 4.8e-3]            # 50 -> 100 grows, both above 8e-3? no: 7e-3 is below
    assert pd.dynamics_measurements(data)[-2].value == 0.0
    c["errors"] = [2e-2, 9e-3, 1.2e-2, 4.8e-3]          # 50 -> 100 grows above it
    assert pd.dynamics_measurements(data)[-2].value == 1.0


def test_the_bench_is_registered_and_the_moordyn_runs_are_one_long_case():
    from verification import registry

    # the MoorDyn comparison takes ~17 min at its settings, past the runner's 900 s per case: one
    # case with its own time limit, not quick, carrying the speed records of the same runs
    (case,) = registry.cases("moordyn")
    assert case.name == "dynamics.moordyn.fairlead_tension" and not case.quick
    assert case.time_limit >= 2 * 1047.0
    assert case.compute is pd.dynamics_case
    assert BENCHES["dynamics"] == "verification.bench.dynamics"


# --------------------------------------------------------------------------- #
# the same motion in both                                                     #
# --------------------------------------------------------------------------- #
def test_moordyn_gets_the_scenes_ramp_and_surge():
    scene = analysis.parse_scene(bd.scene_text(1e-3))
    motion = motions.end_motion(scene, "top")
    spec = bd.line_spec()
    t = np.linspace(0.0, T_END, 801)
    x = np.array([motion.value("surge", ti) for ti in t])
    assert np.max(np.abs(spec.surge(t) - x)) < 1e-12        # the same formula, round-off apart
    r, dr, _ = mp.ramp(t, bd.RAMP_TIME)
    assert np.max(np.abs(dr - [motions.ramp_rate(ti, bd.RAMP_TIME) for ti in t])) < 1e-15
    # the acceleration the tension's end-node correction uses: central differences, O(h^2) = 1e-7
    h, tt = 1e-4, np.linspace(0.5, T_END - 0.5, 77)
    fd = (spec.surge(tt + h) - 2 * spec.surge(tt) + spec.surge(tt - h)) / h ** 2
    assert np.max(np.abs(fd - spec.surge_acceleration(tt))) < 1e-5
    with pytest.raises(ValueError, match="ramp_shape"):
        mp.LineSpec(**{**spec.__dict__, "ramp_shape": "linear"})


def test_moordyns_internal_damping_is_a_per_segment_ratio():
    spec = bd.line_spec()
    # BA = zeta l sqrt(EA m): halves when the segments double
    assert bd.segment_damping(spec, 200) == pytest.approx(0.5 * bd.segment_damping(spec, 100), rel=1e-14)
    assert bd.peer_spec(100).internal_damping == pytest.approx(
        bd.SEGMENT_DAMPING_RATIO * 18.0 * math.sqrt(spec.EA * spec.mass_per_length), rel=1e-14)
    assert bd.peer_spec(100, "peer").internal_damping == spec.EA * mp.CATENARY_DAMPING_TIME
    assert bd.peer_spec(100, seabed_fraction=0.01).seabed_damping == pytest.approx(0.01 * spec.seabed_damping)


# --------------------------------------------------------------------------- #
# short runs                                                                  #
# --------------------------------------------------------------------------- #
def test_a_short_project_run_gives_the_fairlead_tension_history():
    run = bd.run_project(1e-2, duration=1.0)
    assert run["success"], run["message"]
    assert run["times"][0] == 0.0 and run["times"][-1] == pytest.approx(1.0)
    assert np.all(np.diff(run["times"]) == pytest.approx(bd.OUTPUT_INTERVAL))
    # at rest at first: the static top tension (2.08 MN) as the order-4 dynamic discretisation settles it
    # on the statics' mesh capped at bd.MAX_INTERVAL (the statics solve at order 8): measured 1.9e-9
    # apart (2.9e-5 on the statics' mesh as it is), 1e-4 allowed
    assert run["tension"][0] == pytest.approx(bd.statics().summary["ends"]["top"]["T_N"], rel=1e-4)
    assert run["wall_time_per_second"] == pytest.approx(run["wall_time"] / 1.0)


def test_short_moordyn_runs_against_each_other():
    pytest.importorskip("moordyn", reason="MoorDyn is the optional extra 'peers'")
    coarse = bd.run_peer(10, duration=2.0)
    fine = bd.run_peer(20, duration=2.0)
    assert coarse["BA"] == pytest.approx(2.0 * fine["BA"], rel=1e-14)
    assert np.array_equal(coarse["times"], fine["times"])
    # the static tension against the project's: within the 2e-3 the lumped line is off at 10 .. 20
    # segments (the peer's docstring: 2e-4 .. 3e-4 at 20 .. 40, first order in L/N)
    top = bd.statics().summary["ends"]["top"]["T_N"]
    assert abs(fine["static_tension"] / top - 1.0) < 2e-3


def test_the_report_draws_the_work_precision_and_the_histories():
    from report import sections

    speed = judged("speed.dynamics.moordyn", "speed", pd.speed_measurements(fake_data()))
    wp = sections.prepare_speed(speed)["work_precision"]
    assert len(wp) == 1 and len(wp[0]["figures"]) == 1 and wp[0]["figures"][0].error is None
    assert len(wp[0]["solvers"]) == 4
    dyn = judged("dynamics.moordyn.fairlead_tension", "dynamics", pd.dynamics_measurements(fake_data()))
    (group,) = sections.prepare_dynamics(dyn)["groups"]
    assert len(group["figures"]) == 1 and group["figures"][0].error is None     # drawn once for the case
