"""riser simulate says where its run leaves the model's validity: the static state it starts from
(the warnings of riser solve) as well as the run itself."""
from __future__ import annotations

import io
import json

import analysis
from riser.cli import run

from examples import SCENES, SMALL

#: The small catenary in a current whose profile stops at 20 m, where the riser reaches 200 m: the
#: statics warn that the profile's last speed is held below it; 0.5 s of the run at rest.
SHALLOW_PROFILE = (SMALL.format(top_y=80.0, top_extra="")
                   + "\n[environment.current]\nprofile = [[0.0, 0.5], [20.0, 0.4]]\n[dynamics]\nduration = 0.5\n")


def test_the_static_states_warnings_are_in_the_runs_summary_json_and_printout(tmp_path):
    scene = analysis.parse_scene(SHALLOW_PROFILE, "small.toml")
    statics = analysis.solve_scene(scene)
    (told,) = statics.summary["warnings"]
    assert told.startswith("the current profile ends at a depth of 20 m but the riser reaches 200 m")
    summary = analysis.simulation_summary(analysis.simulate_scene(scene, statics=statics, keep=False))
    assert summary["static_warnings"] == [told]
    assert f"  warning (static state): {told}\n" in analysis.format_simulation_summary(summary)
    path = tmp_path / "small.toml"
    path.write_text(SHALLOW_PROFILE, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert run(["simulate", str(path), "--out", str(tmp_path / "out"), "--no-plot", "--json"], out, err) == 0
    assert json.loads(out.getvalue())["static_warnings"] == [told]


def test_a_run_from_a_valid_static_state_has_no_static_warnings():
    scene = analysis.parse_scene(SMALL.format(top_y=80.0, top_extra="") + "\n[dynamics]\nduration = 0.5\n",
                                 "small.toml")
    summary = analysis.simulation_summary(analysis.simulate_scene(scene, keep=False))
    assert summary["static_warnings"] == [] and "static state" not in analysis.format_simulation_summary(summary)


def euler_column_run(outer: float, inner: float) -> dict:
    """The summary of 0.05 s of scenes/euler_column.toml (the elastica at 1.05 Euler loads, at rest: its
    largest curvature 0.2267 rad/m at mid-length) with the tube's diameters changed (m)."""
    text = (SCENES / "euler_column.toml").read_text(encoding="utf-8")
    text = text.replace("outer_diameter = 0.1", f"outer_diameter = {outer}")
    text = text.replace("inner_diameter = 0.09", f"inner_diameter = {inner}") + "\n[dynamics]\nduration = 0.05\n"
    return analysis.simulation_summary(analysis.simulate_scene(analysis.parse_scene(text, "column.toml"), keep=False))


def test_the_runs_bending_strain_beyond_small_strain_is_a_warning():
    """kappa D_o / 2 = 0.2267 x 0.1 / 2 = 0.0113 > 0.01: the run warns as the statics do; with
    D_o = 0.085 m (0.0096) neither does."""
    summary = euler_column_run(0.1, 0.09)
    (run_says,) = [w for w in summary["warnings"] if "bending strain" in w]
    assert run_says.startswith("the bending strain kappa D_o/2 of the outer fibre reaches 0.0113 at s = 4.97")
    assert any("bending strain kappa D_o/2 of the outer fibre reaches 0.0113" in w for w in summary["static_warnings"])
    thinner = euler_column_run(0.085, 0.08)
    assert not any("bending strain" in w for w in thinner["warnings"] + thinner["static_warnings"])
