"""MoorDyn as a peer (verification.bench.moordyn_peer): the catenary line's statics against the project's,
and its fairlead tension under harmonic surge (periodic with the forcing, converging with the segments).

The tests that run MoorDyn are skipped when the optional extra ``peers`` (the ``moordyn``
package) is not installed.  No timing is asserted.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

import riser
from verification.bench import moordyn_peer as mp
from verification.builders import user_path as up

SKIP_REASON = "MoorDyn is the optional extra 'peers' (pip install -e '.[peers]'): the moordyn package is not installed"
#: The dynamic runs: the two-period ramp, then four periods; tensions every 0.05 s (200 a period).
DURATION, OUTPUT_INTERVAL = 60.0, 0.05


@pytest.fixture(scope="module")
def moordyn():
    return pytest.importorskip("moordyn", reason=SKIP_REASON)


@pytest.fixture(scope="module")
def spec():
    return mp.catenary_case_spec()


@pytest.fixture(scope="module")
def project_top_tension():
    """The project's static top tension of the line's scene, through the Python API."""
    solution = riser.solve_statics(riser.parse_scene(up.cable_text(1800.0, 1000.0, 1.0e9, 1400.0, 1000.0, 1.0e7, 1e-8)))
    assert solution.result.success, solution.summary["message"]
    return solution.summary["ends"]["top"]["T_N"]


@pytest.fixture(scope="module")
def surge_runs(moordyn, spec):
    """MoorDyn's runs of the line in 5 m surge at 10 s, at 25, 50 and 100 segments (~10 s: the static states)."""
    return {n: mp.run_moordyn(spec, n, mp.stable_dt(spec, n, OUTPUT_INTERVAL), DURATION, OUTPUT_INTERVAL)
            for n in (25, 50, 100)}


# --------------------------------------------------------------------------- #
# the line and its motion (no MoorDyn needed)                                 #
# --------------------------------------------------------------------------- #
def test_the_spec_is_the_line_of_the_catenary_cases(spec):
    assert up.catenary_line_text() == up.cable_text(1800.0, 1000.0, 1.0e9, 1400.0, 1000.0, 1.0e7, 1e-8)
    scene = riser.parse_scene(mp.catenary_scene_text())
    assert (spec.length, spec.EA, spec.diameter) == (1800.0, 1.0e9, up.CABLE_DIAMETER)
    # MoorDyn's net weight from the mass in air and the diameter is the scene's submerged weight
    assert spec.submerged_weight == pytest.approx(up.CATENARY_LINE["w"], rel=1e-14)   # round-off of m g - B
    assert (spec.water_depth, spec.water_density, spec.gravity) == (1100.0, up.RHO_W, up.G)
    assert spec.seabed_stiffness == up.CATENARY_SEABED_STIFFNESS
    assert spec.anchor == (0.0, 0.0, 0.0) and spec.fairlead == (1400.0, 1000.0, 0.0)
    # the drag of the comparison is the project's scene's
    segment = scene.segments[0]
    assert (spec.C_Dn, spec.C_Dt, spec.C_an) == (segment.C_Dn, segment.C_Dt, segment.C_a) == (1.2, 0.008, 1.0)
    assert spec.ramp_time == 2.0 * spec.surge_period == 20.0 and spec.surge_amplitude == 5.0


def test_the_input_file_maps_the_scene_into_moordyn_axes(spec):
    text = mp.moordyn_input(spec, 40)
    assert "1  Fixed  0.0 0.0 -1100.0" in text          # the anchor on the seabed, z up from the surface
    assert "2  Coupled  1400.0 0.0 -100.0" in text      # the fairlead 100 m below the surface
    assert f"{spec.seabed_stiffness / spec.diameter!r}  kBot" in text     # MoorDyn's contact is per d
    assert "0  ICgenDynamic" in text and "1  line  1  2  1800.0  40  -" in text


def test_the_ramped_surge_and_its_acceleration(spec):
    t = np.linspace(0.0, 40.0, 40001)
    x = spec.surge(t)
    assert x[0] == 0.0 and np.max(np.abs(x)) <= spec.surge_amplitude
    after = t >= spec.ramp_time
    assert np.allclose(x[after], spec.surge_amplitude * np.sin(spec.omega * t[after]), rtol=0.0, atol=1e-12)
    h = t[1] - t[0]
    central = (x[2:] - 2.0 * x[1:-1] + x[:-2]) / h ** 2
    # central differences err by h^2/12 x''''; x'''' <= A (omega + 2 pi / T_r)^4 ~ 12 m/s^4 here
    assert np.max(np.abs(central - spec.surge_acceleration(t[1:-1]))) < 1e-5
    # the ramp is C2: no jump of the acceleration at its end
    r, dr, ddr = mp.ramp(np.array([spec.ramp_time - 1e-9, spec.ramp_time]), spec.ramp_time)
    assert np.allclose(r, 1.0) and np.allclose(dr, 0.0, atol=1e-8) and np.allclose(ddr, 0.0, atol=1e-7)


def test_the_rk2_limit_of_a_real_root_is_two_over_its_rate():
    # x'' + 2a x' + a^2 x = 0: the double root -a, stable for a dt <= 2 (on the 2.5/20000 scan of |z|)
    a = 300.0
    assert mp._rk2_limit(2.0 * a, a * a) == pytest.approx(2.0 / a, rel=2e-4)
    assert mp._rk2_limit(0.0, a * a) == math.inf        # undamped: grows at any step, left to the caller


def test_the_step_divides_the_output_interval_and_stays_under_every_limit(spec):
    for n in (25, 50, 100):
        dt = mp.stable_dt(spec, n, OUTPUT_INTERVAL)
        steps = OUTPUT_INTERVAL / dt
        assert steps == pytest.approx(round(steps), rel=1e-12)
        assert dt <= mp.DT_SAFETY * min(mp.explicit_dt_limits(spec, n).values())


# --------------------------------------------------------------------------- #
# MoorDyn                                                                     #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("segments", [20, 40, 80])
def test_static_fairlead_tension_agrees_with_the_project(moordyn, spec, project_top_tension, segments):
    """MoorDyn's static state (its stationary solver) against the project's collocation to tol 1e-8.

    Tolerance 0.02/N (relative): the lumped line resolves the touchdown (s = 25 m, inside
    the first segment up to N = 72) only to a segment, and its error swings with where the
    touchdown falls between nodes, not monotonically in N.  Measured (relative, with the
    stationary solver's residual, <= 5e-5): -2.03e-4 at 20, +2.90e-4 at 40, -5.41e-5 at 80
    segments, |error| N = 0.0041, 0.0116, 0.0043; a scan of N = 20 .. 160 stayed inside
    0.011/N.  0.02/N is 1.7x the largest.
    """
    dt = mp.stable_dt(spec, segments)
    run = mp.run_moordyn(spec, segments, dt, dt, dt)
    assert run.static_tension == run.tension[0]
    assert run.static_tension == pytest.approx(project_top_tension, rel=0.02 / segments)


@pytest.mark.slow
def test_the_tension_is_periodic_with_the_forcing_period_after_the_ramp(surge_runs, spec):
    run = surge_runs[25]
    # The ramp's transient decays by ~3x a period (measured at 25 segments: mismatch 1.6e-2,
    # 3.5e-3, 1.2e-3 one, two, three periods after the ramp; 3e-6 after eight): 5e-3 three
    # periods after it passes a transient 4x slower than that.
    assert run.period_mismatch() < 5e-3
    # ... and its period is the forcing's: the first harmonic of the last period carries the
    # variation (measured: 453 kN, the 3rd 58 kN, the 2nd 14 kN); 4x is half that margin.
    _, tension = run.last_periods(1)
    harmonics = np.abs(np.fft.rfft(tension[:-1]))[1:10]
    assert harmonics[0] > 4.0 * harmonics[1:].max()
    amplitude = run.tension_amplitude(1)
    assert 0.1 * run.static_tension < amplitude < run.static_tension   # a real load cycle, the line never slack


@pytest.mark.slow
def test_the_tension_converges_with_the_segments(surge_runs):
    """The difference between 50 and 100 segments is smaller than between 25 and 50.

    At second order in the segment length the ratio of successive differences is 1/4:
    measured 0.29 for the largest difference of the tension histories over the last two
    periods (40.5 kN for 25 vs 50, 11.7 kN for 50 vs 100) and 0.08 for the amplitudes
    (7.3 kN, 0.59 kN).  Below 1/2 asks for better than first order, which a touchdown
    resolved to a segment would allow.
    """
    runs = surge_runs
    last = runs[25].times >= DURATION - 2.0 * runs[25].spec.surge_period - 1e-9
    for run in runs.values():
        assert np.array_equal(run.times, runs[25].times)
    coarse = np.max(np.abs(runs[25].tension - runs[50].tension)[last])
    fine = np.max(np.abs(runs[50].tension - runs[100].tension)[last])
    assert fine < 0.5 * coarse
    amplitudes = {n: run.tension_amplitude(2) for n, run in runs.items()}
    assert abs(amplitudes[100] - amplitudes[50]) < 0.5 * abs(amplitudes[50] - amplitudes[25])


def test_moordyn_is_quiet_and_leaves_no_file(moordyn, spec, capfd, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = set(Path(tempfile.gettempdir()).glob("riser-moordyn-*"))
    run = mp.run_moordyn(spec, 10, 0.005, 0.5, 0.1)
    assert run.times.shape == run.tension.shape == run.surge.shape == (6,)
    assert run.segments == 10 and run.dt == 0.005 and run.wall_time_per_second == run.wall_time / 0.5
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert list(tmp_path.iterdir()) == []
    assert set(Path(tempfile.gettempdir()).glob("riser-moordyn-*")) == before


def test_an_unstable_step_is_a_moordyn_error_that_names_the_transit_time(moordyn, spec):
    # 0.1 s is 4x the seabed limit and the axial transit time at 25 segments: MoorDyn stops on a NaN
    with pytest.raises(mp.MoorDynError, match="axial transit time of a segment is 0.0239 s"):
        mp.run_moordyn(spec, 25, 0.1, 20.0, 0.1)


def test_bad_arguments_are_refused(spec):
    with pytest.raises(ValueError, match="not a whole number of steps"):
        mp.run_moordyn(spec, 10, 0.003, 1.0, 0.1)
    with pytest.raises(ValueError, match="LineSpec.EA"):
        type(spec)(**{**spec.__dict__, "EA": -1.0})
