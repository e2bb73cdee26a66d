"""What a sweep case can keep beyond the summary: profile quantities at named points, and a simulation.

The point sweeps are a few statics of the steel catenary (about 0.1 s a case once
the model is loaded); the simulate sweeps run 1 s of the SCR moved by its vessel
(riser simulate's scene; the motion is ramped in over 20 s, so the run is short
and smooth: about 0.2 s a case after the first model load, a few seconds in all).
"""
from __future__ import annotations

import math

import pytest

from analysis import SceneError, load_sweep, run_sweep, sweep_table
from analysis.simulation import simulate_scene
from analysis.simulation_output import simulation_summary
from analysis.statics import solve_scene
from analysis.sweep_file import case_scene
from examples import SCENES
from sweep_files import scr_sweep, write

MOTION = SCENES / "steel_catenary_riser_vessel_motion.toml"


def point_sweep(extra: str = "", x_values: str = "[1180.0, 1220.0]", tail: str = "") -> str:
    return scr_sweep('["top_T_N", "touchdown_s_m"]', x_values, "[0.5]",
                     'point_outputs = ["T", "y", "curvature", "theta_deg"]\n' + extra,
                     '\n[points]\nsag = 902.5\ntop = 1800.0\ntd = "touchdown"\n' + tail)


def test_points_are_read_on_the_continuous_solution(tmp_path):
    sweep = load_sweep(write(tmp_path, point_sweep("continuation = false")))
    table = sweep_table(run_sweep(sweep, tmp_path / "out", serial=True))
    assert list(table["status"]) == ["ok", "ok"]
    assert "T_N_at_sag" in table and "theta_deg_at_td" in table and "curvature_per_m_at_top" in table
    paths = tuple(v.path for v in sweep.vary)
    for i, values in enumerate(sweep.cases()):
        direct = solve_scene(case_scene(sweep.base.raw, sweep.base.path, paths, values))
        # s = 902.5 m is not an output point (the scene writes 401 of them, 4.5 m apart): the solution's
        # polynomials there, the same solve from the case's own inputs, so exactly
        at = direct.at([902.5])
        for q, column in (("T", "T_N_at_sag"), ("y", "y_m_at_sag"), ("curvature", "curvature_per_m_at_sag")):
            assert table[column][i] == float(at[q][0])
        # the top end's tension is the summary's top tension (both the solution at s = L)
        assert table["T_N_at_top"][i] == pytest.approx(table["top_T_N"][i], rel=1e-12)  # rounding only
        # at the touchdown the riser is on the seabed (y = 0): the root is found to 1e-12 L, so
        # y there is zero to the root's accuracy times the slope, far below a micrometre
        assert abs(table["y_m_at_td"][i]) < 1e-6


def test_a_point_beyond_a_shorter_case_is_a_failed_row_with_the_other_outputs(tmp_path):
    text = scr_sweep('["top_T_N"]', "[1200.0]", "[0.0]", 'point_outputs = ["T"]',
                     '\n[[vary]]\nkey = "segments[0].length"\nvalues = [1800.0, 1795.0]\n'
                     '\n[points]\nhang_off = 1800.0\n')
    table = sweep_table(run_sweep(load_sweep(write(tmp_path, text)), tmp_path / "out", serial=True))
    assert list(table["status"]) == ["ok", "failed"]
    assert table["reason"][1] == "points.hang_off: s = 1800 m is beyond this case's riser (length 1795 m)"
    assert math.isnan(table["T_N_at_hang_off"][1]) and table["top_T_N"][1] > 0.0


def simulate_sweep(patch: str = "") -> str:
    return f'''base = "{MOTION}"
analysis = "simulate"
duration = 1.0
outputs = ["top_T_N", "sim_max_T_N", "sim_min_T_t_s", "sim_top_T_std_N", "sim_max_bending_moment_Nm",
           "sim_t_reached_s"]
{patch}
[[vary]]
key = "ends.top.x"
values = [1190.0, 1210.0]
'''


def test_a_simulate_sweep_keeps_riser_simulates_numbers(tmp_path):
    sweep = load_sweep(write(tmp_path, simulate_sweep()))
    table = sweep_table(run_sweep(sweep, tmp_path / "out", serial=True))
    assert list(table["status"]) == ["ok", "ok"], table["reason"].tolist()
    assert list(table["sim_t_reached_s"]) == [1.0, 1.0]
    # every case from the scene's own guess (no continuation for simulations): riser simulate's run, exactly
    scene = case_scene(sweep.base.raw, sweep.base.path, tuple(v.path for v in sweep.vary), (1190.0,))
    summary = simulation_summary(simulate_scene(scene, duration=1.0, keep=False))
    assert table["sim_max_T_N"][0] == summary["max_T_N"]["value"]
    assert table["sim_min_T_t_s"][0] == summary["min_T_N"]["t_s"]
    assert table["sim_top_T_std_N"][0] == summary["top_T_N"]["std"]
    assert table["sim_max_bending_moment_Nm"][0] == summary["max_bending_moment_Nm"]["value"]
    # the largest tension over the run is at least the static top tension (the run starts there)
    assert (table["sim_max_T_N"] >= table["top_T_N"] * (1 - 1e-9)).all()   # 1e-9: the dynamic state's rounding


def test_a_simulation_that_stops_is_a_failed_row_with_its_reason(tmp_path):
    sweep = load_sweep(write(tmp_path, simulate_sweep("[patch.dynamics]\nmax_steps = 3\n")))
    table = sweep_table(run_sweep(sweep, tmp_path / "out", serial=True))
    assert list(table["status"]) == ["failed", "failed"]
    assert all(r.startswith("simulate: stopped after 3 steps") and "\n" not in r for r in table["reason"])
    assert table["sim_max_T_N"].isna().all() and (table["top_T_N"] > 0).all()   # the statics are kept


def test_simulate_outputs_need_the_simulate_analysis(tmp_path):
    statics = simulate_sweep().replace('analysis = "simulate"\nduration = 1.0\n', "")
    with pytest.raises(SceneError) as caught:
        load_sweep(write(tmp_path, statics))
    assert "outputs: unknown output \"sim_max_T_N\"" in str(caught.value) and "\n" not in str(caught.value)


def test_a_case_outside_the_models_validity_or_unstable_says_so_in_its_row(tmp_path):
    """The strain warning of a 10 % stretched case and the divergence of a compressed one are in the
    ``warnings`` column and printed, as ``riser solve`` and ``riser modes`` say them; a case within
    the model's validity has none."""
    from analysis import format_sweep, load_sweep, run_sweep, sweep_table

    base = tmp_path / "string.toml"
    base.write_text(STRING_FOR_WARNINGS)
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text('base = "string.toml"\nanalysis = "modes"\nmodes = 2\ncombine = "zip"\n'
                          'outputs = ["top_T_N", "mode1_period_s"]\n'
                          '[[vary]]\nkey = "segments[0].EA"\nvalues = [1.0e10, 1.0e6, 1.0e10]\n'
                          '[[vary]]\nkey = "ends.top.force.y"\nvalues = [1.0e5, 1.0e5, -1.0]\n')
    run = run_sweep(load_sweep(sweep_file), tmp_path / "out", serial=True)
    table = sweep_table(run)
    assert list(table["status"]) == ["ok", "ok", "ok"], table["reason"].tolist()
    fine, stretched, compressed = table["warnings"]
    assert fine == ""
    assert "the strain T/EA reaches 0.1" in stretched and "\n" not in stretched
    assert "modes: verdict divergence" in compressed
    printed = format_sweep(run)
    assert "case 1 WARNING: the strain T/EA reaches 0.1" in printed and "case 0 WARNING" not in printed


#: A vertical tube pulled up by a dead force at its top in air (negligible gravity): a taut string.
STRING_FOR_WARNINGS = """
[riser]
name = "string"
[[segments]]
length = 100.0
EA = 1.0e10
EI = 1.0
outer_diameter = 0.02
mass_per_length = 10.0
[environment]
medium = "air"
gravity = 1e-6
[ends]
bottom = { orientation = "pinned", torsion = "fixed" }
top = { x = 0.0, y = "free", z = 0.0, force = [0.0, 1.0e5, 0.0], orientation = "pinned" }
"""


def test_the_lazy_wave_sweeps_sag_and_hog_points_are_by_its_bends():
    """scenes/sweeps/lazy_wave_density_offset.toml reads the height and tension "by the sag and hog
    bends": its named points must lie by the base scene's bends, the hog the crest of the wave (the
    first local maximum of the height past the touchdown segment) and the sag the trough after it,
    found on the continuous solution."""
    import numpy as np

    sweep = load_sweep(SCENES / "sweeps" / "lazy_wave_density_offset.toml")
    points = dict(sweep.points)
    solution = solve_scene(sweep.base)
    s = np.linspace(sweep.base.segments[0].length, sweep.base.length, 20001)   # the arch and the upper catenary
    y = solution.at(s)["y"]
    rising = np.diff(y) > 0
    hog = int(np.argmax(rising[:-1] & ~rising[1:])) + 1      # the first local maximum of y
    sag = hog + int(np.argmax(~rising[hog:-1] & rising[hog + 1:])) + 1   # the first minimum after it
    # 25 m: the bends move by up to 40 m over the sweep's cases (the sag 1810-1883 m), so a point
    # within 25 m of the base scene's bend stays by the bend in every case
    assert abs(points["hog"] - s[hog]) < 25.0, (points["hog"], s[hog])
    assert abs(points["sag"] - s[sag]) < 25.0, (points["sag"], s[sag])
    assert s[hog] < s[sag] < sweep.base.length


def test_a_failed_case_keeps_what_its_summary_says_of_why(tmp_path):
    """The SCR's hang-off moved to 300 m from the anchor: 1800 m of riser cannot lie and hang in the
    1280 m of reach, the solve fails, and the row's ``warnings`` carry the summary's reason (the
    riser would fold on the seabed), as ``riser solve`` prints it, beside the solver's ``reason``."""
    run = run_sweep(load_sweep(write(tmp_path, scr_sweep('["top_T_N"]', "[1200.0, 300.0]", "[0.0]"))),
                    tmp_path / "out", serial=True)
    table = sweep_table(run)
    assert list(table["status"]) == ["ok", "failed"], table["reason"].tolist()
    assert table["warnings"][0] == ""
    assert "to fold on the seabed" in table["warnings"][1] and "\n" not in table["warnings"][1]


def test_the_summary_counts_in_words_a_user_reads():
    """One case and one chain are singular ("1 case", "1 chain"), and a run whose every case came from
    the cache says it had nothing to run, not that it "ran on nowhere"."""
    from types import SimpleNamespace

    from analysis.sweep_output import _chains, _count

    assert (_count(1, "case"), _count(0, "case"), _count(3, "chain")) == ("1 case", "0 cases", "3 chains")
    one_chain = SimpleNamespace(sweep=SimpleNamespace(continuation=True, chains=lambda: [[0, 1]]))
    assert _chains(one_chain) == "neighbour continuation in 1 chain"
    from analysis.sweep_output import STATUSES, format_sweep

    cached = SimpleNamespace(sweep=SimpleNamespace(name="s", continuation=False, out_of_plane=False),
                             rows=[{"case": 0, "status": "ok"}], where="nowhere (every case from the cache)",
                             computed=0, wall_time_s=0.1, counts=lambda: {k: int(k == "ok") for k in STATUSES})
    first, second = format_sweep(cached).splitlines()
    assert first.startswith("sweep s: 1 case (") and second.startswith("nothing to run (every case from the cache)")


def test_a_simulate_sweeps_rows_carry_the_runs_warnings(tmp_path):
    """A 1 s run of a motion ramped in over 20 s: riser simulate warns that the ramp is longer than
    the run, and so does each row, as ``simulate: <warning>``, beside the static state's (none)."""
    sweep = load_sweep(write(tmp_path, simulate_sweep()))
    table = sweep_table(run_sweep(sweep, tmp_path / "out", serial=True))
    scene = case_scene(sweep.base.raw, sweep.base.path, tuple(v.path for v in sweep.vary), (1190.0,))
    summary = simulation_summary(simulate_scene(scene, duration=1.0, keep=False))
    assert any("longer than the run" in w for w in summary["warnings"]) and summary["static_warnings"] == []
    assert table["warnings"][0] == "; ".join(f"simulate: {w}" for w in summary["warnings"])
