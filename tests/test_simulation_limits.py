"""riser simulate refuses, before any work and in one line, what it cannot do: more output times than
memory holds, a time series that moves an end further than any riser goes, an --out that is a file;
and it warns of a ramp longer than the run."""
from __future__ import annotations

import io
from pathlib import Path

import pytest

import analysis
from analysis.messages import SceneError
from analysis.simulation import MAX_OUTPUTS, simulation_settings
from analysis.simulation_output import ramp_warnings, unused_band_warnings
from riser.cli import run

from examples import SMALL

SCENES = Path(__file__).resolve().parents[1] / "scenes"
SCR = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")


def test_more_output_times_than_memory_holds_is_one_line_naming_the_interval():
    scene = analysis.parse_scene(SCR + "\n[dynamics]\noutput_interval = 0.01\n", "scr.toml")
    # 1e9 s at 0.01 s: 1e11 output times (their array alone 745 GiB): refused, not a MemoryError
    with pytest.raises(SceneError) as err:
        simulation_settings(scene, duration=1e9)
    assert "dynamics.output_interval" in str(err.value) and "\n" not in str(err.value)
    # the limit itself is a run (1e5 s at 0.01 s, 1e7 + 1 outputs, is one more)
    assert simulation_settings(scene, duration=(MAX_OUTPUTS - 1) * 0.01).duration > 0.0
    with pytest.raises(SceneError):
        simulation_settings(scene, duration=MAX_OUTPUTS * 0.01)


def test_a_time_series_beyond_any_riser_names_the_file_and_line(tmp_path):
    (tmp_path / "heave.csv").write_text("t,heave\n0,0\n1,1e9\n", encoding="utf-8")
    text = SCR + '\n[dynamics]\n[dynamics.top_motion]\ntime_series = "heave.csv"\n'
    with pytest.raises(SceneError) as err:
        analysis.parse_scene(text, str(tmp_path / "s.toml"))
    message = str(err.value)
    assert "dynamics.top_motion.time_series" in message and "heave.csv line 3: heave = 1e+09 m" in message
    # angles are not lengths: a roll of 1e9 deg is periodic, not a unit slip of a length
    (tmp_path / "roll.csv").write_text("t,roll\n0,0\n1,1e9\n", encoding="utf-8")
    analysis.parse_scene(SCR + '\n[dynamics]\n[dynamics.top_motion]\ntime_series = "roll.csv"\n',
                         str(tmp_path / "r.toml"))


def test_an_out_that_is_a_file_is_one_line_before_any_work(tmp_path):
    scene = tmp_path / "scr.toml"
    scene.write_text(SCR + "\n[dynamics]\nduration = 1.0\n", encoding="utf-8")
    (tmp_path / "taken").write_text("", encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    code = run(["simulate", str(scene), "--out", str(tmp_path / "taken"), "--no-plot"], out, err)
    assert code == 2 and err.getvalue() == f"riser: error: --out {tmp_path / 'taken'}: expected a folder, got a file\n"
    code = run(["simulate", str(scene), "--out", str(tmp_path / "taken" / "sub"), "--no-plot"], out, err)
    assert code == 2 and "--out" in err.getvalue().splitlines()[-1] and out.getvalue() == ""


def test_a_ramp_longer_than_the_run_is_warned_of():
    motion = ('\n[dynamics]\nduration = 2.0\n[dynamics.top_motion]\nramp = {ramp}\n'
              '[[dynamics.top_motion.harmonics]]\ndof = "surge"\namplitude = 1.0\nperiod = 10.0\n')
    long = analysis.parse_scene(SCR + motion.format(ramp=10.0), "scr.toml")
    warned = ramp_warnings(long, 2.0)
    # the smoothstep at u = 0.2: 10 u^3 - 15 u^4 + 6 u^5 = 0.05792
    assert len(warned) == 1 and warned[0].startswith("dynamics.top_motion.ramp = 10 s is longer than the run (2 s)")
    assert "only 0.0579 of full size" in warned[0]
    assert ramp_warnings(long, 20.0) == []
    assert ramp_warnings(analysis.parse_scene(SCR + motion.format(ramp=1.0), "scr.toml"), 2.0) == []


def test_a_motion_an_end_cannot_take_is_the_only_line(tmp_path, capsys):
    """A tensioner's free y heaved: the refusal is the one line on stderr, with no before-the-run
    warning (here the waves' 30.6 s ramp against a 2 s run) printed ahead of it."""
    text = (SCENES / "top_tensioned_small_wave.toml").read_text(encoding="utf-8").split("[dynamics]")[0]
    scene = tmp_path / "ttr.toml"
    scene.write_text(text + '[dynamics]\nduration = 2.0\n[dynamics.top_motion]\nramp = 1.0\n'
                            '[[dynamics.top_motion.harmonics]]\ndof = "heave"\namplitude = 1.0\nperiod = 10.0\n',
                     encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    code = run(["simulate", str(scene), "--out", str(tmp_path / "out"), "--no-plot"], out, err)
    # the before-the-run warnings go to the process's stderr, the error line to run()'s
    lines = capsys.readouterr().err.splitlines() + err.getvalue().splitlines()
    assert code == 2 and len(lines) == 1 and lines[0].startswith("riser: error: "), lines
    assert "dynamics.top_motion: heave cannot move the top end" in lines[0]


def test_a_run_whose_statics_fail_says_why_as_riser_solve_does():
    """2500 m of the SCR between ends 2180 m apart (horizontal distance plus the top's height): no
    equilibrium without folding on the seabed.  The run's summary carries the statics' warning
    saying so and what they also tried, not only Newton's last line."""
    text = SCR.replace("length = 1800.0", "length = 2500.0", 1) + "\n[dynamics]\nduration = 1.0\n"
    sim = analysis.simulate_scene(analysis.parse_scene(text, "scr_long.toml"))
    summary = analysis.simulation_summary(sim)
    assert not summary["success"] and summary["message"].startswith("statics did not converge")
    assert any("is longer than its ends' horizontal distance" in w for w in summary["warnings"])
    assert summary["statics_also_tried"]
    text = analysis.format_simulation_summary(summary)
    assert "warning: the riser (L = 2500 m) is longer" in text and "statics also tried, and failed: " in text


def test_a_touchdown_band_with_no_touchdown_is_warned_of():
    """The band refines about the static touchdown: on a catenary without a seabed the key does
    nothing, and says so; on the SCR, which touches down, it is used and nothing is said."""
    band = "\n[dynamics]\nduration = 1.0\ntouchdown_band = 10.0\n"
    small = analysis.parse_scene(SMALL.format(top_y=80.0, top_extra="") + band, "small.toml")
    (warned,) = unused_band_warnings(small, analysis.solve_scene(small))
    assert warned.startswith("dynamics.touchdown_band = 10 m is given, but the scene has no seabed")
    scr = analysis.parse_scene(SCR + band, "scr.toml")
    assert unused_band_warnings(scr, analysis.solve_scene(scr)) == []
