"""riser simulate says where its run leaves the model's validity: the static state it starts from
(the warnings of riser solve) as well as the run itself."""
from __future__ import annotations

import io
import json

import numpy as np
import pytest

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


#: A 260 m steel catenary in 100 m of water, its ends still, in a 10 m / 11 s wave ramped in over
#: 3 s: the wave alone moves its touchdown (134.7 .. 136.6 m about the static 136.0 m in 8 s).
SHALLOW_SCR_IN_WAVES = """
riser = { name = "shallow_scr" }
contents = { density = 800.0 }
[[segments]]
length = 260.0
EA = 3.381e9
EI = 2.710e7
outer_diameter = 0.273
inner_diameter = 0.2318
mass_per_length = 128.2
[environment]
water_depth = 100.0
seabed = { stiffness = 1.0e5 }
waves = { height = 10.0, period = 11.0, direction_deg = 180.0, ramp = 3.0 }
[ends]
bottom = { x = 0.0, y = 0.0, z = 0.0, orientation = "pinned" }
top = { x = 200.0, y = 90.0, z = 0.0, orientation = "pinned" }
[dynamics]
duration = 8.0
output_interval = 0.1
"""


def test_a_touchdown_the_waves_move_with_no_band_is_a_warning_and_a_band_that_holds_it_is_not():
    """No end moves, so the default band (8 x the ends' excursion) is empty; the waves move the
    touchdown over the mesh's 1.6 m intervals: a warning naming dynamics.touchdown_band with a band
    twice the travel; the run given that band (+-2.5 m) has the travel within it and says nothing."""
    scene = analysis.parse_scene(SHALLOW_SCR_IN_WAVES, "shallow_scr.toml")
    summary = analysis.simulation_summary(analysis.simulate_scene(scene, keep=False))
    (warned,) = [w for w in summary["warnings"] if "touchdown" in w]
    assert warned.startswith("the touchdown travelled over s = 134.7") and "with no touchdown band" in warned
    assert warned.endswith("give dynamics.touchdown_band (m), e.g. 2.5")
    banded = SHALLOW_SCR_IN_WAVES.replace("output_interval = 0.1", "output_interval = 0.1\ntouchdown_band = 2.5")
    summary = analysis.simulation_summary(analysis.simulate_scene(analysis.parse_scene(banded, "b.toml"), keep=False))
    assert not any("touchdown" in w for w in summary["warnings"])
    # the band the run used is in its JSON: s_td +- 2.5 m about the static touchdown (135.99 m); its width
    # to round-off of s_td +- 2.5 (1e-12), its start to the 0.01 m the static touchdown is quoted to here
    lo, hi = summary["touchdown_band_m"]
    assert hi - lo == pytest.approx(5.0, rel=1e-12) and lo == pytest.approx(133.49, abs=0.01)


def test_a_touchdown_that_stays_or_crosses_only_fine_intervals_is_not_warned_of():
    from analysis.touchdown_zone import unbanded_travel_warning

    mesh = np.linspace(0.0, 200.0, 201)   # 1 m intervals
    # at rest (round-off: 1e-10 m) nothing is said; a travel of +-1 m over 1 m intervals is
    assert unbanded_travel_warning(np.array([100.5, 100.5 + 1e-10]), mesh, 100.5) is None
    assert "give dynamics.touchdown_band (m), e.g. 2" in unbanded_travel_warning(np.array([99.5, 101.5]), mesh, 100.5)
    # over intervals no longer than the band's would be (2 x 2 x 10 m / 43 = 0.93 m, times 1.25) it is not
    fine = np.linspace(0.0, 200.0, 2001)   # 0.1 m intervals
    assert unbanded_travel_warning(np.array([90.5, 110.5]), fine, 100.5) is None
    # while nothing touches down there is nothing to say
    assert unbanded_travel_warning(np.array([np.nan, np.nan]), mesh, 100.5) is None
