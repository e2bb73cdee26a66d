"""riser simulate and the analysis it runs: a scene at rest stays at rest, a moving end is followed,
the outputs are written and readable, bad motions are refused in one line."""
from __future__ import annotations

import dataclasses
import io
import json
import math
import types
from pathlib import Path

import numpy as np
import pytest

import analysis
from analysis.messages import SceneError
from analysis.motions import end_motion, ramp, ramp_rate
from analysis.simulation import simulation_settings
from riser.cli import run
from solvers.collocation import cap_intervals

from examples import SMALL

SCENES = Path(__file__).resolve().parents[1] / "scenes"
SCR = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")

SURGE = """
[dynamics]
duration = {duration}
output_interval = 0.1
[dynamics.top_motion]
ramp = 4.0
[[dynamics.top_motion.harmonics]]
dof = "surge"
amplitude = 2.0
period = 8.0
"""


def _scene(extra: str, label: str = "scr.toml"):
    return analysis.parse_scene(SCR + extra, label)


@pytest.fixture(scope="module")
def surged():
    return analysis.simulate_scene(_scene(SURGE.format(duration=4.0)))


def test_a_scene_without_motion_stays_at_its_static_state():
    sim = analysis.simulate_scene(_scene("[dynamics]\nduration = 2.0\n"))
    assert sim.success, sim.message
    T = sim.history["T"]
    # The settled initial state is a discrete equilibrium of the dynamic equations: only Newton's
    # tolerance (1e-10 scaled) and round-off move it.
    assert np.abs(T - T[0]).max() / np.abs(T[0]).max() < 1e-8
    assert np.abs(sim.history["x"] - sim.history["x"][0]).max() < 1e-8


def test_the_moving_top_follows_its_motion(surged):
    assert surged.success, surged.message
    motion = end_motion(surged.scene, "top")
    x_top = surged.history["x"][:, -1]
    wanted = 1200.0 + np.array([motion.value("surge", t) for t in surged.times])
    # The top's velocity is prescribed (its position follows from it): the drift is the time
    # integration's error of the position, far below a millimetre at tol 1e-4 over 4 s (measured
    # 0.87 mm).
    assert np.abs(x_top - wanted).max() < 1e-3
    summary = analysis.simulation_summary(surged)
    assert summary["top_position_drift_m"] == pytest.approx(np.abs(x_top - wanted).max())
    T_top = surged.history["T"][:, -1]
    assert T_top.max() > T_top[0] * 1.001, "surge must change the top tension"
    # the end tension's extremes are those of every step and output (a peak between outputs counts)
    top = summary["top_T_N"]
    # between two 0.1 s outputs of an 8 s surge the tension moves by ~(omega dt)^2 / 8 = 3e-4 of its
    # swing, far below 1e-3 of its value
    assert T_top.max() <= top["max"] < T_top.max() * (1 + 1e-3) and T_top.min() >= top["min"]
    assert top["max"] == surged.record.extremes["max_top_T"]["value"]
    assert top["std"] == pytest.approx(np.std(T_top)) and top["mean"] == pytest.approx(np.mean(T_top))
    assert summary["steps"] == surged.result.steps and summary["warnings"] == []


def test_outputs_are_written_with_units_and_the_scene(surged, tmp_path):
    import xarray as xr

    written = analysis.write_simulation(surged, tmp_path, plot=False)
    assert [p.name for p in written] == ["timeseries.nc", "channels.csv", "simulation.json"]
    with xr.open_dataset(tmp_path / "timeseries.nc") as ds:
        assert ds["T"].attrs["units"] == "N" and ds["time"].attrs["units"] == "s"
        assert ds.sizes["time"] == len(surged.times)
        assert np.allclose(ds["T"].values, surged.history["T"])
        assert "[dynamics]" in ds.attrs["scene_toml"] or "steel_catenary_riser" in ds.attrs["scene_toml"]
        # every variable a reader opens says what it is and in which unit (the quantities beside
        # the states too: P, curvature, bending moment, strain)
        for name, var in {**ds.data_vars, **ds.coords}.items():
            assert var.attrs.get("units"), name
            assert var.attrs.get("long_name"), name
    header = (tmp_path / "channels.csv").read_text().splitlines()[0]
    assert header.startswith("t_s,top_T_N,bottom_T_N")
    doc = json.loads((tmp_path / "simulation.json").read_text())
    assert doc["success"] is True and doc["max_T_N"]["value"] > 0


def test_the_printed_curvatures_are_in_the_projects_unit(surged):
    """Curvatures are rad/m everywhere (README, Units; `riser solve`, timeseries.nc): so in the run's
    printed summary too."""
    text = analysis.format_simulation_summary(analysis.simulation_summary(surged))
    curvature = [line for line in text.splitlines() if "curvature" in line]
    assert curvature and all("rad/m" in line for line in curvature), curvature
    assert " 1/m" not in text


def test_cli_runs_writes_and_exits_zero(tmp_path):
    path = tmp_path / "scr_surge.toml"
    path.write_text(SCR + SURGE.format(duration=1.0), encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    code = run(["simulate", str(path), "--json", "--out", str(tmp_path / "out"), "--no-plot"], out, err)
    assert code == 0, err.getvalue()
    doc = json.loads(out.getvalue())
    assert doc["success"] and doc["t_reached_s"] == pytest.approx(1.0)
    assert (tmp_path / "out" / "timeseries.nc").is_file() and not (tmp_path / "out" / "simulation.png").exists()


@pytest.mark.parametrize("extra, message", [
    ('[dynamics.top_motion]\nreference_point = [1.0, 2.0]\n[[dynamics.top_motion.harmonics]]\ndof = "roll"\n'
     'amplitude = 1.0\nperiod = 5.0\n', "dynamics.top_motion.reference_point: expected a list of 3 numbers"),
    ('[dynamics.top_motion]\n[[dynamics.top_motion.harmonics]]\ndof = "surge"\namplitude = 1.0\nperiod = -5.0\n',
     "dynamics.top_motion.harmonics[0].period"),
    ('[dynamics.top_motion]\nramp = 3.0\n', "dynamics.top_motion: expected harmonics or a time_series"),
    ('[dynamics.top_motion]\ntime_series = "no_such_file.csv"\n', "cannot read the time series"),
    ('[dynamics]\nrho_inf = 2.0\n', "dynamics.rho_inf: expected a number in [0, 1]"),
    ('[dynamics]\nmax_interval = 0.0\n', "dynamics.max_interval: expected a positive number (m)"),
])
def test_bad_motions_are_one_line_errors(extra, message):
    text = extra if extra.startswith("[dynamics]") else "[dynamics]\nduration = 1.0\n" + extra
    with pytest.raises(SceneError) as err:
        scene = _scene("\n" + text)
        analysis.simulate_scene(scene)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_time_series_motion_is_the_spline_of_its_rows(tmp_path):
    t = np.linspace(0.0, 20.0, 401)
    rows = "\n".join(f"{a:.6f},{3.0 * math.sin(2 * math.pi * a / 10.0):.12f}" for a in t)
    (tmp_path / "surge.csv").write_text("t,surge\n" + rows + "\n", encoding="utf-8")
    scene = _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "surge.csv"\n', str(tmp_path / "s.toml"))
    motion = end_motion(scene, "top")
    for a in (0.37, 5.0, 13.3):
        # a natural cubic spline through 20 rows per period: error ~ (h omega)^4 / 384 * amplitude
        assert motion.value("surge", a) == pytest.approx(3.0 * math.sin(2 * math.pi * a / 10.0), abs=1e-6)
        assert motion.rate("surge", a) == pytest.approx(3.0 * 2 * math.pi / 10 * math.cos(2 * math.pi * a / 10),
                                                         abs=1e-4)
    assert motion.value("surge", 25.0) == pytest.approx(motion.value("surge", 20.0))
    # without a duration the run covers the series, to its last row (not the 60 s default)
    assert simulation_settings(scene).duration == 20.0
    assert simulation_settings(scene, duration=5.0).duration == 5.0


def test_bad_time_series_rows_name_the_file_and_line(tmp_path):
    (tmp_path / "bad.csv").write_text("t,surge\n0,0\n1,x\n", encoding="utf-8")
    with pytest.raises(SceneError, match=r"bad.csv line 3: expected 2 numbers"):
        _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "bad.csv"\n', str(tmp_path / "s.toml"))
    (tmp_path / "cols.csv").write_text("t,surf\n0,0\n1,1\n", encoding="utf-8")
    with pytest.raises(SceneError, match=r'unknown column "surf"'):
        _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "cols.csv"\n', str(tmp_path / "s.toml"))


def test_time_series_from_a_spreadsheet_and_not_utf8(tmp_path):
    # a spreadsheet's "CSV UTF-8" export (U+FEFF first, CR LF line ends) is the same series
    rows = "t,surge\n0,0\n1,0.5\n2,1\n"
    (tmp_path / "plain.csv").write_text(rows, encoding="utf-8")
    (tmp_path / "exported.csv").write_bytes(("\ufeff" + rows.replace("\n", "\r\n")).encode("utf-8"))
    plain = _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "plain.csv"\n', str(tmp_path / "s.toml"))
    exported = _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "exported.csv"\n', str(tmp_path / "s.toml"))
    a, b = exported.dynamics.motion("top"), plain.dynamics.motion("top")
    assert (a.series_times, a.series) == (b.series_times, b.series) and len(a.series_times) == 3
    # a file in another encoding: one line naming the key, not the codec's message alone
    (tmp_path / "latin1.csv").write_bytes("t,surge\n0,0\n1,0.5\n# \u00b0\n".encode("latin-1"))
    with pytest.raises(SceneError) as err:
        _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "latin1.csv"\n', str(tmp_path / "s.toml"))
    assert "dynamics.top_motion.time_series" in str(err.value) and "UTF-8" in str(err.value)


def test_ramp_is_smooth_and_reaches_one():
    assert ramp(0.0, 4.0) == 0.0 and ramp(4.0, 4.0) == 1.0 and ramp(2.0, 4.0) == pytest.approx(0.5)
    h = 1e-6
    assert ramp_rate(1.0, 4.0) == pytest.approx((ramp(1.0 + h, 4.0) - ramp(1.0 - h, 4.0)) / (2 * h), rel=1e-8)
    assert ramp_rate(0.0, 4.0) == 0.0 and ramp_rate(4.0, 4.0) == 0.0


#: The small catenary with its top clamped at the static angle, swaying 0.5 m at 8 s (ramp 2 s), 0.1 s.
CLAMPED_SWAY = SMALL.format(top_y="80.0", top_extra="").replace(
    'orientation = "pinned"\ntorsion = "free"',
    'orientation = "clamped"\nphi_deg = 67.7\ntheta_deg = 0.0\ntorsion = "fixed"\npsi_deg = 0.0') + """
[dynamics]
duration = 0.1
output_interval = 0.01
[dynamics.top_motion]
ramp = 2.0
[[dynamics.top_motion.harmonics]]
dof = "sway"
amplitude = 0.5
period = 8.0
"""
assert 'orientation = "clamped"' in CLAMPED_SWAY


def test_a_small_out_of_plane_component_does_not_set_the_time_step():
    """The clamped catenary set swaying runs the 3-D model about its planar statics, where the
    out-of-plane curvature Omega_xi starts at zero: its time error is measured against its group
    (the largest curvature), so the first 0.1 s of a 2 s ramp take tens of steps, not thousands."""
    sim = analysis.simulate_scene(analysis.parse_scene(CLAMPED_SWAY, "clamped_sway.toml"))
    assert sim.success, sim.message
    assert not sim.info["planar"]
    # measured: 39 steps (9 rejected); 4709 steps with dt down to 1.7e-7 s when Omega_xi was
    # measured against the statics' same-unit floor (1e-6 of the largest curvature)
    assert sim.result.steps < 200, sim.message


def test_a_clamped_top_swaying_passes_the_end_of_its_ramp():
    """The ramp's acceleration is continuous, so its end (t = 1 s here) is not a shock at the clamped
    end: measured 646 steps to t = 4 s; with a (1 - cos) ramp the steps fell to 4e-9 s at t = 1.0025 s
    and the run stopped."""
    text = CLAMPED_SWAY.replace("duration = 0.1", "duration = 1.5").replace("ramp = 2.0", "ramp = 1.0")
    sim = analysis.simulate_scene(analysis.parse_scene(text, "clamped_sway_ramp.toml"))
    assert sim.success, sim.message


def test_the_ramp_starts_and_ends_with_zero_acceleration():
    h = 1e-4
    for t in (0.0, 4.0):
        accel = (ramp_rate(t + h, 4.0) - ramp_rate(t - h, 4.0)) / (2 * h)
        # a smooth start and end: the difference is O(h) = 15 h / T^3 ~ 2e-5; a ramp whose second
        # derivative jumps there (the (1 - cos) one: pi^2 / 2 T^2 = 0.31) gives half the jump, 0.15
        assert abs(accel) < 1e-3, f"ramp'' at t = {t}: {accel:.3g} (a jump in the prescribed acceleration)"


def test_the_summary_of_a_run_stopped_before_its_first_accepted_step_prints(surged):
    """A run whose first step never converges has no step range (dt_min_s, dt_max_s None): its
    summary still prints, with the stop's message, instead of failing on the missing range."""
    from analysis.simulation_output import format_simulation_summary, simulation_summary

    summary = dict(simulation_summary(surged), steps=0, dt_min_s=None, dt_max_s=None,
                   message="Newton did not converge at the smallest allowed time step at t = 0 s")
    text = format_simulation_summary(summary)
    assert "no step accepted" in text and "at t = 0 s" in text


def test_the_piece_above_the_mean_surface_has_no_drag_in_the_dynamics():
    """The top-tensioned riser's 20 m above the water: no drag on its own velocity there (no water),
    the segment's drag below the surface."""
    from analysis.simulation import dynamic_setup, simulation_settings

    scene = analysis.load_scene(SCENES / "top_tensioned_sheared_current.toml")
    setup = dynamic_setup(scene, analysis.solve_scene(scene), simulation_settings(scene))
    drag = {seg.name: (seg.params["C_Dn"], seg.params["C_Dt"]) for seg in setup.problem.segments}
    above = [v for name, v in drag.items() if "above the surface" in name]
    below = [v for name, v in drag.items() if "below the surface" in name]
    assert above and below
    assert all(v == (0.0, 0.0) for v in above)
    assert all(v == (1.1, 0.01) for v in below)


def test_an_output_interval_longer_than_the_run_gives_the_same_end_state(surged):
    """The default first step, a quarter of the output interval, would here be 5 s, longer than the
    4 s run; it has no error estimate, so it is capped at a hundredth of the scene's shortest time
    scale (the 4 s ramp: 0.04 s) and the run ends where the fixture's does (before, a 3-D scene so
    set took a first step of 10 s and its top drifted 16.8 m off its prescribed path)."""
    from analysis.simulation import default_first_step

    assert default_first_step(surged.scene, 20.0) == pytest.approx(0.04)
    assert default_first_step(surged.scene, 0.1) == pytest.approx(0.025)   # a quarter: below the cap
    sim = analysis.simulate_scene(_scene(SURGE.format(duration=4.0).replace("output_interval = 0.1",
                                                                             "output_interval = 20.0")))
    assert sim.success, sim.message
    assert list(sim.times) == [0.0, 4.0]
    T_end, T_fixture = sim.history["T"][-1, -1], surged.history["T"][-1, -1]
    # 1e-4: both runs meet tol 1e-4 from different first steps (measured 6.1e-5 apart)
    assert abs(T_end - T_fixture) < 1e-4 * abs(T_fixture), (T_end, T_fixture)
    assert analysis.simulation_summary(sim)["top_position_drift_m"] < 2e-3


def test_a_motion_that_starts_with_a_jump_is_a_warning(surged):
    """A harmonic surge without a ramp moves the top at A omega = 2 m x 2 pi / 8 s = 1.571 m/s at t = 0,
    the riser at rest: warned, naming the key; the ramped one of the fixture is not."""
    from analysis.simulation_output import simulation_warnings

    sim = analysis.simulate_scene(_scene(SURGE.format(duration=0.02).replace("ramp = 4.0", "ramp = 0.0")))
    jumps = [w for w in simulation_warnings(sim) if "starts with a jump" in w]
    assert len(jumps) == 1 and "1.57 m/s" in jumps[0] and "dynamics.top_motion.ramp" in jumps[0]
    assert not [w for w in simulation_warnings(surged) if "starts with a jump" in w]


def test_the_mesh_cap_cuts_only_the_long_intervals_into_equal_ones():
    mesh = np.array([0.0, 0.5, 1.0, 31.0, 100.0])
    capped = cap_intervals(mesh, 10.0)
    assert np.all(np.isin(mesh, capped))                   # every point kept (joins, the surface)
    assert np.diff(capped).max() <= 10.0 * (1 + 1e-12)
    # 0.5, 0.5 untouched; 30 m in 3 (not 4: an exact multiple); 69 m in 7 equal intervals
    assert len(capped) == len(mesh) + 2 + 6
    assert np.allclose(np.diff(capped)[-7:], 69.0 / 7)
    assert np.array_equal(cap_intervals(mesh, 1e3), mesh)
    with pytest.raises(ValueError, match="max_interval"):
        cap_intervals(mesh, 0.0)


def test_the_default_max_interval_is_the_length_over_50_as_documented():
    from analysis import schema

    scene = _scene("[dynamics]\nduration = 0.5\n")
    assert simulation_settings(scene).max_interval == pytest.approx(scene.length / 50.0, rel=1e-15)  # round-off
    key = next(k for k in next(k for k in schema.ROOT_KEYS if k.name == "dynamics").keys if k.name == "max_interval")
    assert "L / 50" in key.doc
    assert "| `max_interval` | m | L / 50 " in (SCENES / "README.md").read_text(encoding="utf-8")


def test_the_dynamic_mesh_is_the_statics_one_capped_by_max_interval():
    scene = _scene("[dynamics]\nduration = 0.5\nmax_interval = 50.0\n")
    statics = analysis.solve_scene(scene)
    setup = analysis.dynamic_setup(scene, statics, simulation_settings(scene))
    static_mesh = np.asarray(statics.result.mesh)
    assert np.diff(static_mesh).max() > 50.0, "the check needs a statics' mesh with longer intervals"
    assert np.all(np.isin(static_mesh, setup.mesh)) and np.diff(setup.mesh).max() <= 50.0 * (1 + 1e-12)
    plain = analysis.dynamic_setup(scene, statics, dataclasses.replace(simulation_settings(scene), max_interval=None))
    assert np.array_equal(plain.mesh, static_mesh)
    # the static state settles on the finer mesh too: at rest it stays there (Newton's tolerance)
    sim = analysis.simulate_scene(scene, statics=statics)
    assert sim.success, sim.message
    T = sim.history["T"]
    assert np.abs(T - T[0]).max() / np.abs(T[0]).max() < 1e-8


def test_a_time_series_that_ends_before_the_run_while_moving_is_found(tmp_path):
    """Outside its rows a time series is held at its first or last row, so a series that stops
    while it still moves the end makes the prescribed velocity jump to zero there.  Here a 3 m / 10 s
    surge series ends at 10 s at its largest rate, 2 pi x 3 / 10 = 1.885 m/s: found, with the time and
    the jump; a run that ends inside the series is not."""
    from analysis.simulation import series_edge_jumps

    t = np.linspace(0.0, 10.0, 201)
    rows = "\n".join(f"{a:.6f},{3.0 * math.sin(2 * math.pi * a / 10.0):.12f}" for a in t)
    (tmp_path / "surge.csv").write_text("t,surge\n" + rows + "\n", encoding="utf-8")
    scene = _scene('\n[dynamics]\n[dynamics.top_motion]\nramp = 2.0\ntime_series = "surge.csv"\n',
                   str(tmp_path / "s.toml"))
    x0 = {"bottom": np.zeros(3), "top": np.array([1200.0, 980.0, 0.0])}
    (jump,) = series_edge_jumps(scene, x0, 12.0)
    assert (jump["which"], jump["edge"], jump["t"], jump["spin"]) == ("top", "ends", 10.0, 0.0)
    # the spline's slope at its last row against the closed form's 1.885 m/s: the rows' spacing of 0.05 s
    assert jump["speed"] == pytest.approx(2.0 * math.pi * 3.0 / 10.0, rel=1e-3)
    assert series_edge_jumps(scene, x0, 10.0) == [] and series_edge_jumps(scene, x0, 6.0) == []


def test_a_time_series_that_starts_after_the_run_does_is_found(tmp_path):
    """Before its first row the series is held too: a series from t = 1 s that moves the end there at
    3 x 2 pi / 10 = 1.885 m/s makes the velocity jump at 1 s."""
    from analysis.simulation import series_edge_jumps

    t = np.linspace(1.0, 11.0, 201)
    rows = "\n".join(f"{a:.6f},{3.0 * math.sin(2 * math.pi * (a - 1.0) / 10.0):.12f}" for a in t)
    (tmp_path / "late.csv").write_text("t,surge\n" + rows + "\n", encoding="utf-8")
    scene = _scene('\n[dynamics]\n[dynamics.top_motion]\ntime_series = "late.csv"\n', str(tmp_path / "s.toml"))
    x0 = {"bottom": np.zeros(3), "top": np.array([1200.0, 980.0, 0.0])}
    (jump,) = series_edge_jumps(scene, x0, 5.0)
    assert (jump["edge"], jump["t"]) == ("starts", 1.0)
    assert jump["speed"] == pytest.approx(2.0 * math.pi * 3.0 / 10.0, rel=1e-3)   # the 0.05 s rows' spline
    assert series_edge_jumps(scene, x0, 0.5) == []


def _cut_series(tmp_path, at_rest: bool) -> str:
    """The small catenary (tests/examples.py SMALL) surged by a time series of rows every 0.05 s up to
    2 s, ramped in over 1 s, run for 3 s: a 0.5 m / 4 s surge cut at 2 s mid-swing (moving at 0.785 m/s),
    or (``at_rest``) a 0.1 m bump 0.1 sin^4(pi t / 2) that comes to rest at 2 s, its velocity and
    acceleration zero there.  The scene's path."""
    t = np.linspace(0.0, 2.0, 41)
    u = 0.1 * np.sin(np.pi * t / 2.0) ** 4 if at_rest else 0.5 * np.sin(2.0 * np.pi * t / 4.0 - np.pi)
    (tmp_path / "surge.csv").write_text("t,surge\n" + "\n".join(f"{a:.6f},{b:.12f}" for a, b in zip(t, u)) + "\n",
                                        encoding="utf-8")
    path = tmp_path / "cut.toml"
    path.write_text(SMALL.format(top_y="80.0", top_extra="") + '\n[dynamics]\nduration = 3.0\noutput_interval = 0.05\n'
                    '[dynamics.top_motion]\nramp = 1.0\ntime_series = "surge.csv"\n', encoding="utf-8")
    return str(path)


def test_a_run_past_the_end_of_a_moving_time_series_is_refused_before_it_starts(tmp_path, capsys):
    """The series cut at 2 s mid-swing and a run of 3 s: held at its last row, the top's velocity would jump
    by 0.785 m/s at 2 s (measured before this was refused: 99142 steps down to 3e-9 s, 2 min of wall time,
    top tensions of -29 .. 23 MN about a static 34 kN).  `riser simulate` says so in one line naming the key,
    the time, the jump and what to give, exit 2, and integrates nothing; a run of 2 s is the series' own."""
    from riser import cli

    path = _cut_series(tmp_path, at_rest=False)
    with pytest.raises(SceneError) as err:
        analysis.simulate_scene(analysis.load_scene(path))
    message = str(err.value)
    assert "\n" not in message and "dynamics.top_motion.time_series: its rows end at t = 2 s, inside the run " \
                                   "(0 .. 3 s), while they still move the top end (0.785 m/s)" in message
    assert "give rows up to t = 3 s that come to rest at their end, or a duration of at most 2 s" in message
    assert cli.main(["simulate", path, "--out", str(tmp_path / "out"), "--no-plot"]) == 2
    err_lines = capsys.readouterr().err.strip().splitlines()
    assert err_lines == [f"riser: error: {message}"]
    assert not (tmp_path / "out" / "timeseries.nc").exists()
    short = analysis.simulate_scene(analysis.load_scene(path), duration=2.0, keep=False)
    assert short.success, short.message


def test_a_time_series_that_comes_to_rest_is_held_after_it_without_a_shock(tmp_path):
    """The bump that comes to rest at its last row (2 s): its natural spline keeps an end slope of its own
    (4.4e-5 m/s, 1.7e-4 of its 0.25 m/s peak; 370 times the 1e-9 L per second a start is judged by when it
    is not a series), not a jump, and the run of 3 s holds the top at its last row without a shock, in a
    step count of the series' own (measured 263 steps; the cut series' run took 99142)."""
    from analysis.simulation import series_edge_jumps

    scene = analysis.load_scene(_cut_series(tmp_path, at_rest=True))
    assert series_edge_jumps(scene, {"bottom": np.zeros(3), "top": np.array([80.0, 80.0, 0.0])}, 3.0) == []
    sim = analysis.simulate_scene(scene, keep=False)
    assert sim.success, sim.message
    # a shock takes tens of thousands of steps (above); 1000 is four times the measured count
    assert sim.result.steps < 1000, sim.result.steps
    held = sim.record.channels["top_x_m"][sim.times >= 2.0]
    # at its static x plus the last row's 0 m; the top's position is the integral of its prescribed velocity
    # (zero after 2 s): its drift, measured 7e-6 m at the default tol, within the 1e-4 m of the vessel's runs
    assert np.abs(held - 80.0).max() < 1e-4


def test_curvature_channels_beyond_the_riser_are_refused():
    """``curvature_at`` names arc lengths along the riser (0 .. L = 1800 m); a point off it was read at
    the nearest end, a channel named for a place the riser does not have."""
    for bad in ("[2000.0]", "[-5.0]"):
        with pytest.raises(SceneError, match=r"dynamics\.curvature_at\[0\]: expected an arc length in "
                                             r"\[0, 1800\] m") as err:
            _scene(f"\n[dynamics]\ncurvature_at = {bad}\n")
        assert "\n" not in str(err.value)
    assert _scene("\n[dynamics]\ncurvature_at = [0.0, 1800.0]\n").dynamics.curvature_at == (0.0, 1800.0)


@pytest.mark.parametrize("dt, warned", [(5.0, True), (0.3, False), (None, False)])
def test_a_given_first_step_long_against_the_motion_is_warned_of(dt, warned):
    """The SCR surging at 8 s after a 4 s ramp: its shortest time scale is the 4 s ramp, and a given
    first step over a tenth of it (0.4 s) is taken without an error estimate."""
    from analysis.simulation_output import given_step_warnings

    extra = SURGE.format(duration=4.0).replace("output_interval = 0.1", "output_interval = 0.1"
                                               + (f"\ndt = {dt!r}" if dt is not None else ""))
    found = given_step_warnings(_scene(extra))
    assert [("dynamics.dt = 5 s is 1.25 x the scene's shortest time scale (4 s" in w) for w in found] \
        == ([True] if warned else [])


def test_a_curvature_channel_is_read_at_its_point_not_at_the_nearest_one():
    """The SCR's curvature at s = 1000 m at t = 0 is the statics' there, read on the solution's
    polynomials; the nearest collocation point (1001.25 m on this mesh) was 0.4 % off."""
    from analysis.quantities import quantities

    extra = SURGE.format(duration=0.2).replace("output_interval = 0.1", "output_interval = 0.1\ncurvature_at = [1000.0]")
    run = analysis.simulate_scene(_scene(extra))
    assert run.result.success, run.result.message
    channel = run.record.channels["curvature_at_1000m_per_m"][0]
    statics = run.statics
    sol = statics.result.sol
    piece = next(k for k, seg in enumerate(statics.setup.problem.segments) if seg.s0 <= 1000.0 <= seg.s1)
    at = np.array([1000.0])
    expected = quantities(statics.setup, np.asarray(sol.on_segment(piece, at)), at, piece)["curvature"][0]
    # the run starts from the static state settled on its own mesh: the same solution to the
    # statics' tolerance (1e-6 of the curvature scale, 3e-3 1/m), far inside the nearest point's 4e-6
    assert channel == pytest.approx(expected, abs=1e-7)


def test_a_run_with_too_few_outputs_after_the_ramp_says_why_it_has_no_statistics(surged):
    """4 s of the SCR surging after a 4 s ramp: at most the one output at t = 4 s is past the ramp,
    whose std would be 0; the summary has no statistics and says why."""
    from analysis.response_statistics import MIN_STATISTICS_SAMPLES, response_statistics, statistics_note

    assert response_statistics(surged) is None
    note = statistics_note(surged)
    assert note is not None and note.startswith("no statistics: ") and f"fewer than {MIN_STATISTICS_SAMPLES}" in note


@pytest.mark.parametrize("at_rest", [True, False])
def test_a_time_series_starts_with_a_jump_only_when_its_data_do(tmp_path, at_rest):
    """A 2 m surge at 8 s as rows every 0.1 s: started mid-swing it moves the top at 1.57 m/s at t = 0
    (warned); faded in by t^3 from rest its spline still has an end slope of its own (natural end
    conditions), a small fraction of the peak speed, which is not a jump."""
    from analysis.simulation_output import start_jumps

    t = np.linspace(0.0, 20.0, 201)
    fade = np.minimum(t / 8.0, 1.0) ** 3 if at_rest else np.ones_like(t)
    rows = "\n".join(f"{a:.6f},{u:.12f}" for a, u in zip(t, 2.0 * fade * np.sin(2 * np.pi * t / 8.0)))
    (tmp_path / "surge.csv").write_text("t,surge\n" + rows + "\n", encoding="utf-8")
    extra = '\n[dynamics]\nduration = 0.02\n[dynamics.top_motion]\ntime_series = "surge.csv"\n'
    scene = _scene(extra, str(tmp_path / "s.toml"))
    # the warning reads the scene and its statics only (the run of a jump crawls through its shock)
    jumps = start_jumps(types.SimpleNamespace(scene=scene, statics=analysis.solve_scene(scene)))
    assert len(jumps) == (0 if at_rest else 1), jumps


def _phase_surge(amplitude: float) -> str:
    return (f"\n[dynamics]\nduration = 0.2\noutput_interval = 0.05\n[[dynamics.top_motion.harmonics]]\n"
            f"dof = \"surge\"\namplitude = {amplitude!r}\nperiod = 100.0\nphase_deg = 90.0\n")


def test_a_motion_that_has_moved_the_end_at_t0_starts_from_that_equilibrium_and_says_so():
    """A 30 m surge at 100 s with phase 90 deg, unramped: the top is 30 m off at t = 0 and at rest.
    The run settles its initial state there (no shock), and the warning says whose 'static' it is;
    it is said before the run (setup_warnings) as well as after."""
    from analysis.simulation_output import setup_warnings

    scene = _scene(_phase_surge(30.0))
    statics = analysis.solve_scene(scene)
    early = setup_warnings(scene, statics, 0.2)
    assert len(early) == 1 and "has moved it 30 m at t = 0" in early[0] and "not from the scene's statics" in early[0]
    assert not any("starts with a jump" in w for w in early)       # cos(0) x 0: no speed at t = 0


def test_a_start_offset_whose_equilibrium_does_not_solve_names_the_motion():
    """200 m of surge at t = 0: the equilibrium with the top there does not solve from the statics;
    one SceneError naming dynamics.top_motion and the ramp, not the integrator's w0 message alone."""
    with pytest.raises(SceneError, match=r"dynamics\.top_motion: the motion at t = 0 moves the top end 200 m"):
        analysis.simulate_scene(_scene(_phase_surge(200.0)))


def test_riser_simulate_says_what_it_knows_before_the_run(tmp_path, capsys):
    scene = tmp_path / "moved.toml"
    scene.write_text(SCR + _phase_surge(30.0), encoding="utf-8")
    out = io.StringIO()
    assert run(["simulate", str(scene), "--no-plot", "--out", str(tmp_path / "out")], out, io.StringIO()) == 0
    err = capsys.readouterr().err
    assert "warning (before the run): the top end's motion has moved it 30 m at t = 0" in err


def test_a_run_that_would_write_gigabytes_is_warned_of_before_it_starts():
    """Three hours of the SCR written every 0.05 s: 216001 outputs of every state and quantity at its
    460-odd points, ~14 GB; written every 10 s, 1081 outputs, ~70 MB, no warning.  The point count
    the estimate uses is at most the run's own (the file's 'at least')."""
    from analysis.simulation_output import fewest_output_points, output_size_warnings, setup_warnings

    base = "\n[dynamics]\nduration = 10800.0\noutput_interval = {interval}\n"
    scene = _scene(base.format(interval=0.05))
    statics = analysis.solve_scene(scene)
    warned = setup_warnings(scene, statics, 10800.0)
    assert len(warned) == 1 and warned[0].startswith("dynamics.output_interval = 0.05 s over 10800 s writes "
                                                     "216001 outputs") and " GB before compression" in warned[0]
    assert output_size_warnings(_scene(base.format(interval=10.0)), statics, 10800.0) == []
    run = analysis.simulate_scene(scene, duration=0.1, statics=statics)
    assert run.success, run.message
    assert fewest_output_points(scene, statics, run.settings.order) <= len(run.record.s)


def test_the_runs_extremes_are_read_on_the_polynomial_not_at_the_points():
    """The SCR at rest for 0.2 s: its largest curvature and bending moment are the statics' (read on
    the continuous solution); the collocation points' largest under-read them by 8.5e-5 (points
    ~4 m apart at the sag bend)."""
    sim = analysis.simulate_scene(_scene("\n[dynamics]\nduration = 0.2\noutput_interval = 0.1\n"))
    assert sim.success, sim.message
    statics = sim.statics.summary
    for key, name in (("max_curvature", "curvature"), ("max_bending_moment", "bending_moment")):
        run, static = sim.record.extremes[key], statics[key]
        points = float(sim.record.envelope_max[name].max())
        # the run starts from the static state settled on its own mesh: the same solution to the
        # statics' tolerance (1e-6 of the scale; measured 1.3e-6 apart), 1e-5 leaves a margin and is
        # far inside the points' 8.5e-5
        assert run["value"] == pytest.approx(static["value"], rel=1e-5), (key, run, static)
        assert run["s_m"] == pytest.approx(static["s"], abs=1.0), (key, run, static)
        assert (run["value"] - points) / run["value"] > 3e-5, (key, run["value"], points)


CLAMPED_PITCH = """
[riser]
name = "vertical_pitch"
[[segments]]
length = 100.0
EA = 1e8
EI = 1e4
outer_diameter = 0.2
mass_per_length = 50.0
[environment]
water_depth = 100.0
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
orientation = "pinned"
[ends.top]
x = 0.0
y = "free"
z = 0.0
force = [0.0, 2.0e5, 0.0]
orientation = "clamped"
phi_deg = 90.0
[dynamics]
duration = 1.0
[dynamics.top_motion]
ramp = {ramp}
[[dynamics.top_motion.harmonics]]
dof = "pitch"
amplitude = 1.0
period = 4.0
"""


def test_a_clamped_end_turned_without_a_ramp_is_a_warning_before_the_run():
    """A 1 deg, 4 s pitch of a clamped top turns it at 1 deg x 2 pi / 4 s = 1.571 deg/s at t = 0: the
    bending shock from it held a 100 m rod's steps at 1e-10..3e-4 s (0.2 s in 156353 steps, measured),
    so the warning comes before the run; the end does not move (no arm), so no speed is warned of."""
    from analysis.simulation_output import setup_warnings

    scene = analysis.parse_scene(CLAMPED_PITCH.format(ramp=0.0))
    jumps = [w for w in setup_warnings(scene, analysis.solve_scene(scene), 1.0) if "starts with a jump" in w]
    assert len(jumps) == 1 and "1.57 deg/s" in jumps[0] and "dynamics.top_motion.ramp" in jumps[0], jumps
    ramped = analysis.parse_scene(CLAMPED_PITCH.format(ramp=4.0))
    assert not [w for w in setup_warnings(ramped, analysis.solve_scene(ramped), 1.0) if "jump" in w]


def test_the_longest_step_is_a_twentieth_of_the_scenes_shortest_time_scale_by_default():
    """The SCR surging at 8 s after a 4 s ramp, at tol 1e-2: the error estimate alone let the steps
    grow to 0.55 s (measured), over the ramp's onset it cannot see coming; by default they stop at
    4 s / 20 = 0.2 s, and a given dt_max takes their place."""
    from analysis.simulation import MAX_STEP_FRACTION, simulation_settings

    loose = SURGE.format(duration=8.0).replace("output_interval = 0.1", "output_interval = 0.1\ntol = 1e-2")
    scene = _scene(loose)
    assert simulation_settings(scene).dt_max == pytest.approx(MAX_STEP_FRACTION * 4.0, rel=1e-15)
    capped = analysis.simulate_scene(scene)
    assert capped.success, capped.message
    assert capped.result.dt_largest <= 0.2 * (1 + 1e-12)
    free = analysis.simulate_scene(_scene(loose.replace("tol = 1e-2", "tol = 1e-2\ndt_max = 100.0")))
    assert free.success, free.message
    assert free.result.dt_largest > 0.4, "the cap did not bind: this scene no longer tests it"
    # nothing moves: no time scale, no cap
    assert simulation_settings(_scene("[dynamics]\nduration = 2.0\n")).dt_max is None


def test_a_first_step_longer_than_the_longest_is_refused():
    with pytest.raises(analysis.SceneError) as err:
        _scene("\n[dynamics]\ndt = 0.5\ndt_max = 0.1\n")
    assert "dynamics.dt: expected at most dynamics.dt_max = 0.1 s" in str(err.value)
    assert "\n" not in str(err.value)
