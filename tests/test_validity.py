"""A scene outside the model's validity solves with a warning, in the summary and its JSON.

Each scene here is one a user could write by mistake or on purpose: a line
stretched to 40 % strain, a 1.8 m line between ends 1800 m apart (a unit slip),
a water depth given in km, a cable pushed into compression, a tangent that
runs next to the Euler-angle singularity, a current profile shorter than the
riser's depth.
"""
from __future__ import annotations

import io
import json
import math
import warnings
from pathlib import Path

import pytest

from analysis import parse_scene, solve_scene
from examples import SCENES, SUSPENDED_CABLE
from riser import cli, cmd_solve
from verification.builders import user_path as up

#: 40 % strain; a cable pushed down by 5 kN at its sliding top (the scenes of the verification cases).
STRETCHED = up.string_text(10.0, 1.0e6, 1.0e3, 1.0, 4.0, up.G)
PUSHED_CABLE = up.pushed_cable_text(100.0, 1.0e8, 1.0, 5000.0)

NEAR_Z = """
[riser]
name = "near_z"
[[segments]]
length = 10.0
EA = 1.0e9
EI = 1.0e4
outer_diameter = 0.05
mass_per_length = 1.0
[environment]
medium = "air"
gravity = 1e-6
[ends.bottom]
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 0.002
y = 0.0
z = 10.00001
orientation = "pinned"
"""

#: A 52 m tensioned pipe whose top is free in y (a tensioner's force) in 0.05 m of water: a water depth
#: given in km; the top rests 51.9 m above the sea surface.
FREE_TOP_IN_SHALLOW = """
riser = { name = "free_top" }
[[segments]]
length = 52.0
EA = 3.0e9
EI = 2.0e7
outer_diameter = 0.273
inner_diameter = 0.23
mass_per_length = 120.0
[environment]
water_depth = 0.05
[ends]
bottom = { x = 0.0, y = 0.0, z = 0.0, orientation = "pinned" }
top = { x = 2.0, y = "free", z = 0.0, force = [0.0, 3.0e5, 0.0], orientation = "pinned" }
"""


def _scr(**replace) -> str:
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


def _solve(tmp_path: Path, text: str) -> dict:
    scene = tmp_path / "scene.toml"
    scene.write_text(text, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert cli.run(["solve", str(scene), "--json", "--out", str(tmp_path / "out")], out, err) == 0, err.getvalue()
    assert "warning" not in err.getvalue().lower(), err.getvalue()
    return json.loads(out.getvalue())


@pytest.mark.parametrize("text, needle", [
    (STRETCHED, "the strain T/EA reaches 0.4 at s = 10 m"),
    (_scr(**{"length = 1800.0 ": "length = 1.8 "}), "the strain T/EA reaches 8"),
    (_scr(**{"water_depth = 1000.0 ": "water_depth = 1.5 "}), "the top end is 978.5 m above the sea surface"),
    (PUSHED_CABLE, "the cable (EI = 0) is in compression: T = -5980"),
    (FREE_TOP_IN_SHALLOW, "the top end (free in y) is 51.9161 m above the sea surface (h_w = 0.05 m"),
], ids=["stretched_40_percent", "unit_slip_in_length", "water_depth_in_km", "cable_in_compression",
        "water_depth_in_km_under_a_free_top"])
def test_outside_the_model_is_a_warning_in_the_summary_and_the_json(tmp_path, text, needle):
    summary = _solve(tmp_path, text)
    assert summary["success"]
    assert any(needle in w for w in summary["warnings"]), summary["warnings"]
    printed = io.StringIO()
    scene = tmp_path / "scene.toml"
    assert cli.run(["solve", str(scene), "--out", str(tmp_path / "out")], printed, io.StringIO()) == 0
    assert "WARNING: " in printed.getvalue() and needle in printed.getvalue()


def test_a_free_top_a_few_metres_above_the_surface_is_not_warned_of(tmp_path):
    """The same pipe in 50 m of water: its top 1.97 m above the surface, as a TTR's tensioner is."""
    summary = _solve(tmp_path, FREE_TOP_IN_SHALLOW.replace("water_depth = 0.05", "water_depth = 50.0"))
    assert summary["ends"]["top"]["below_surface_m"] == pytest.approx(-1.966, abs=1e-3) and summary["warnings"] == []


def test_a_rod_along_z_is_solved_turned_and_its_singularity_is_warned_of_when_it_is_not(tmp_path):
    """The 10 m rod 2e-4 rad from z: solved as given (a prebuilt problem is solved as it is) its tangent
    sits at the Euler angles' singularity, which the summary says; ``riser solve`` turns it a quarter
    turn about the vertical (analysis.plan_turn) and says that instead, its numbers in the scene's axes."""
    from analysis import build_problem

    scene = parse_scene(NEAR_Z, "near_z.toml")
    as_given = solve_scene(scene, setup=build_problem(scene))
    assert as_given.result.success and as_given.summary["plan_turn_deg"] == 0.0
    assert any("of the Euler-angle singularity" in w for w in as_given.summary["warnings"]), as_given.summary
    summary = _solve(tmp_path, NEAR_Z)
    assert summary["plan_turn_deg"] == pytest.approx(math.degrees(math.atan2(10.00001, 0.002))), summary
    assert summary["warnings"] == [], summary["warnings"]
    # the top is where the scene puts it (x, z given; y free), in the scene's axes, to round-off
    top = summary["ends"]["top"]["position_m"]
    assert top[0] == pytest.approx(0.002, abs=1e-12) and top[2] == pytest.approx(10.00001, abs=1e-12), top
    printed = io.StringIO()
    assert cli.run(["solve", str(tmp_path / "scene.toml"), "--out", str(tmp_path / "out")], printed, io.StringIO()) == 0
    assert "solved turned 89.9885 deg about the vertical" in printed.getvalue()


def test_a_current_profile_shorter_than_the_riser_is_said_to_be_extrapolated(tmp_path):
    import re

    text = (SCENES / "top_tensioned_sheared_current.toml").read_text(encoding="utf-8")
    shorter, n = re.subn(r"profile = \[.*?\n\]", "profile = [[0.0, 1.0], [300.0, 0.5]]", text, flags=re.S)
    assert n == 1
    summary = _solve(tmp_path, shorter)
    assert any("the current profile ends at a depth of 300 m" in w for w in summary["warnings"]), summary["warnings"]


def test_the_example_scenes_solve_without_warnings(solved_scene):
    for name in ("steel_catenary_riser", "lazy_wave", "top_tensioned_sheared_current"):
        assert solved_scene(name).summary["warnings"] == [], name


def test_a_bending_strain_beyond_the_small_strain_model_is_a_warning(solved_scene):
    """The Euler column's elastica bows 2.15 m: its curvature 0.2267 rad/m at mid-span bends the 0.1 m
    tube's outer fibre by kappa D_o / 2 = 1.13 %, past the small-strain model's 1 % (and far past the
    steel's yield): the one warning of that example."""
    found = solved_scene("euler_column").summary["warnings"]
    assert len(found) == 1 and found[0].startswith("the bending strain kappa D_o/2 of the outer fibre reaches 0.0113"), \
        found


def test_the_summary_says_where_each_end_sits(solved_scene):
    ends = solved_scene("steel_catenary_riser").summary["ends"]
    assert ends["top"]["below_surface_m"] == pytest.approx(20.0) and ends["top"]["above_seabed_m"] == pytest.approx(980.0)
    assert ends["bottom"]["above_seabed_m"] == pytest.approx(0.0, abs=1e-9)


def test_unsettled_shape_dependent_loads_are_a_warning(tmp_path):
    """The SCR in 1.5 m of water crosses the surface almost at once; its sea-surface join still moves
    after the last refresh, and the summary says so instead of presenting a settled solution."""
    summary = _solve(tmp_path, _scr(**{"water_depth = 1000.0 ": "water_depth = 1.5 "}))
    assert any("did not settle in 12 refreshes" in w for w in summary["warnings"]), summary["warnings"]


def test_a_library_warning_is_one_line(monkeypatch, tmp_path):
    def noisy(args, out):
        warnings.warn("overflow encountered in multiply", RuntimeWarning)
        return 0
    monkeypatch.setattr(cmd_solve, "cmd_solve", noisy)
    err = io.StringIO()
    assert cli.run(["solve", str(SCENES / "euler_column.toml")], io.StringIO(), err) == 0
    assert err.getvalue() == "riser: warning: RuntimeWarning: overflow encountered in multiply\n"


def test_the_scene_readme_gives_the_bounds_the_loader_applies():
    from analysis.schema import MAGNITUDE_LIMITS
    from examples import SCENES

    text = (SCENES / "README.md").read_text(encoding="utf-8")
    units_row = next(line for line in text.splitlines() if line.strip().startswith("| unit |"))
    largest_row = next(line for line in text.splitlines() if line.strip().startswith("| largest |"))
    units = [c.strip() for c in units_row.strip().strip("|").split("|")][1:]
    largest = [float(c) for c in largest_row.strip().strip("|").split("|")[1:]]
    assert dict(zip(units, largest)) == MAGNITUDE_LIMITS


def _lazy_wave(coverage: str) -> str:
    text = (SCENES / "lazy_wave.toml").read_text(encoding="utf-8")
    assert "coverage = 0.3 " in text
    return text.replace("coverage = 0.3 ", f"coverage = {coverage} ")


def _solve_failing(tmp_path: Path, text: str) -> tuple[dict, str]:
    scene = tmp_path / "scene.toml"
    scene.write_text(text, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert cli.run(["solve", str(scene), "--json", "--out", str(tmp_path / "out")], out, err) == 1, err.getvalue()
    printed = io.StringIO()
    assert cli.run(["solve", str(scene), "--no-plot", "--out", str(tmp_path / "out")], printed, io.StringIO()) == 1
    return json.loads(out.getvalue()), printed.getvalue()


def test_a_buoyant_section_floating_up_to_the_surface_is_named_when_the_solve_fails(tmp_path):
    """The lazy wave's hog reaches the surface at 38 % module coverage (985 m at 37 %, the sea at 1000 m):
    with the buoyancy switched off sharply at the surface a floating stretch has no equilibrium, and
    the failure says which segment floated up and why, instead of only that Newton failed."""
    summary, printed = _solve_failing(tmp_path, _lazy_wave("0.42"))
    assert not summary["success"]
    needle = "segments[1] ('buoyancy section') is net buoyant"
    assert any(needle in w and "to the sea surface" in w for w in summary["warnings"]), summary["warnings"]
    assert "FAILED" in printed and "WARNING: " + needle in printed
    # the seabed and load continuations were tried too, and the summary says how each ended
    assert [w.split(":")[0] for w in summary["recovery_failed"]] == [
        "following the seabed stiffness up from a soft seabed", "following the distributed loads up from 0.001 of them"]
    assert "also tried, and failed: following the seabed stiffness up" in printed


@pytest.mark.parametrize("name, buoyant", [("lazy_wave", True), ("steel_catenary_riser", False)])
def test_the_floating_warning_is_for_net_buoyant_segments_only(name, buoyant):
    """An iterate lifted 10 m above the sea surface everywhere: the warning names the lazy wave's
    buoyancy section (net buoyant) and nothing of the steel catenary (every segment heavy in water)."""
    import numpy as np

    from analysis import load_scene
    from analysis.setup import build_problem
    from analysis.validity import failure_warnings

    sp = build_problem(load_scene(SCENES / f"{name}.toml"))
    iy, n = sp.module.STATE_INDEX["y"], len(sp.module.STATES)

    def lifted(s):
        w = np.zeros((n, np.size(s)))
        w[iy] = sp.scene.environment.h_w + 10.0
        return w

    found = failure_warnings(sp, lifted)
    assert [("segments[1] ('buoyancy section') is net buoyant" in w) for w in found] == ([True] if buoyant else [])


#: A 1500 m line between ends 1000 m apart and 500 m up, in 2000 m of water with no seabed given:
#: its catenary sags 245 m below the bottom end, through the seabed.
THROUGH_SEABED = SUSPENDED_CABLE.format(name="through_seabed", top_y=500.0)

#: A 210 m steel riser held up by 100 kN at its sliding top: its submerged weight puts the lower
#: half in effective compression (-100 kN at the base), far beyond that stretch's Euler load.
SAGGING_TENSIONER = """
[riser]
name = "low_tension"
[[segments]]
length = 210.0
EA = 3.154e9
EI = 2.556e7
outer_diameter = 0.273
inner_diameter = 0.2349
mass_per_length = 119.6
[contents]
density = 800.0
[environment]
water_depth = 200.0
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = 0.0
y = "free"
z = 0.0
force = [0.0, 1.0e5, 0.0]
"""


@pytest.mark.parametrize("text, needle", [
    (THROUGH_SEABED, "the riser passes 244.9"),
    (SAGGING_TENSIONER, "the riser is in effective compression over about"),
], ids=["through_the_seabed", "straight_and_compressed_beyond_euler"])
def test_a_shape_the_statics_cannot_vouch_for_is_a_warning(tmp_path, text, needle):
    summary = _solve(tmp_path, text)
    assert summary["success"]
    assert any(needle in w for w in summary["warnings"]), summary["warnings"]


def test_a_buckled_column_has_no_compression_warning(solved_scene):
    """The Euler column at 1.07 P_cr solves on its buckled (stable) branch: bowed 2.15 m, not straight."""
    assert not any("compression" in w for w in solved_scene("euler_column").summary["warnings"])


def test_a_line_held_by_a_horizontal_force_starts_from_its_catenary_and_keeps_its_seabed(tmp_path):
    """A 4500 m cable in 3000 m of water, its top's x free and held by H = 650 kN: from the straight
    line the estimate fell back to, the seabed was left out and Newton failed.  Now the estimate is
    the catenary of H (analysis.guess.top_from_horizontal_force); on a frictionless seabed the
    horizontal tension is H all along, so the grounded bottom end carries T = H."""
    text = """
[riser]
name = "held_cable"
[[segments]]
length = 4500.0
EA = 3.381e9
EI = 0.0
outer_diameter = 0.273
inner_diameter = 0.2318
mass_per_length = 128.2
[contents]
density = 800.0
[environment]
water_depth = 3000.0
[environment.seabed]
stiffness = 1.0e7
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = "free"
force = [6.5e5, 0.0, 0.0]
y = 2980.0
z = 0.0
"""
    summary = _solve(tmp_path, text)
    assert summary["success"], summary["message"]
    assert summary["initial_guess"] == "touchdown catenary"
    assert summary["touchdown"] is not None and summary["touchdown"]["s"] > 500.0
    # the solver's tolerance 1e-6 of the force scale (~3.6 MN): a few N on 650 kN
    assert summary["ends"]["bottom"]["T_N"] == pytest.approx(6.5e5, rel=1e-5)


@pytest.mark.parametrize("x, folds", [(600.0, True), (900.0, False)])
def test_a_riser_too_long_to_lie_and_hang_is_said_to_fold(x, folds):
    """The 1800 m SCR with its hang-off 980 m up: at 600 m from the anchor it could lie 600 m on the
    seabed and hang 980 m, 220 m short of its length; at 900 m it hangs as a catenary."""
    from analysis import parse_scene
    from analysis.setup import build_problem
    from analysis.validity import failure_warnings

    sp = build_problem(parse_scene(_scr(**{"x = 1200.0": f"x = {x!r}"}), "scr.toml"))
    found = [w for w in failure_warnings(sp, None) if "to fold on the seabed" in w]
    assert [("has 220 m to fold" in w) for w in found] == ([True] if folds else [])


def test_a_riser_exactly_as_long_as_lying_and_hanging_is_said_to_have_no_equilibrium():
    """The 1800 m SCR with its hang-off 820 m from the anchor and 980 m up: 820 + 980 = 1800, it
    only takes up its length lying and hanging straight, with a corner at the seabed (the solve
    fails: Newton does not converge); the explanation was given only to a riser longer than that."""
    from analysis import parse_scene
    from analysis.setup import build_problem
    from analysis.validity import failure_warnings

    sp = build_problem(parse_scene(_scr(**{"x = 1200.0": "x = 820.0"}), "scr.toml"))
    found = [w for w in failure_warnings(sp, None) if "exactly as long as its ends' horizontal distance" in w]
    assert len(found) == 1 and "a corner at the seabed" in found[0] and "\n" not in found[0]


#: A chain 300 m long between an anchor and a fairlead 150 m away and 90 m up: 60 m too long to lie
#: and hang.  Its straight-line guess is compressed, so the cable's T passes through zero.
FOLDED_CHAIN = """
[riser]
name = "folded_chain"
[[segments]]
length = 300.0
EA = 1.23e9
EI = 0.0
outer_diameter = 0.216
mass_per_length = 286.6
[environment]
water_depth = 100.0
[environment.seabed]
stiffness = 1.0e5
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = 150.0
y = 90.0
z = 0.0
"""


def test_a_cable_too_long_to_lie_and_hang_says_so_and_prints_no_library_warning(tmp_path):
    """The chain's only solutions are compressed ones (a straight line squeezed to its chord, which
    the load continuation reaches): the summary says why, with the fold it would need, and the
    cable's curvature (its rhs divides by T) prints no floating-point warning on the way."""
    scene = tmp_path / "scene.toml"
    scene.write_text(FOLDED_CHAIN, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    cli.run(["solve", str(scene), "--json", "--no-plot", "--out", str(tmp_path / "out")], out, err)
    assert "riser: warning" not in err.getvalue(), err.getvalue()
    summary = json.loads(out.getvalue())
    assert any("has 60 m to fold on the seabed" in w for w in summary["warnings"]), summary["warnings"]
    assert summary["success"]   # the squeezed straight line, solved: the warnings say what it is
    assert any("the cable (EI = 0) is in compression" in w for w in summary["warnings"])
    assert any("the compressed solution found is no equilibrium of a cable" in w for w in summary["warnings"])


def _replaced(text: str, **replace: str) -> str:
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


#: The tensioned riser above, 300 m long in 300 m of water, carrying heavy mud under a 1.2 MN
#: tensioner: unstretched it ends at the mean level; stretched, its top stands above it.
TTR_TO_THE_SURFACE = _replaced(SAGGING_TENSIONER, **{
    '"low_tension"': '"ttr_to_the_surface"', "length = 210.0": "length = 300.0", "density = 800.0": "density = 1800.0",
    "water_depth = 200.0": "water_depth = 300.0", "force = [0.0, 1.0e5, 0.0]": "force = [0.0, 1.2e6, 0.0]"})


def test_a_tensioned_riser_as_long_as_the_water_is_deep_starts_from_its_stretched_line():
    """The straight guess of a free top in water is stretched by its tension, so that it crosses the sea
    surface where the solution does and the switch of B* (II.8) falls on a segment join: Newton converges
    from it, with no continuation in EI or in the loads (unstretched, the guess ended exactly at the
    surface and Newton's first step could not descend: 8 failed EI steps, then 6 load steps)."""
    solution = solve_scene(parse_scene(TTR_TO_THE_SURFACE, "ttr_to_the_surface.toml"))
    summary = solution.summary
    assert solution.result.success, solution.result.message
    assert summary["stiffness_continuation"] == [] and summary["load_continuation"] == []
    g, L, EA, T_top = 9.80665, 300.0, 3.154e9, 1.2e6
    w = g * (119.6 + 1800.0 * math.pi / 4 * 0.2349 ** 2 - 1025.0 * math.pi / 4 * 0.273 ** 2)
    # top y = L + int_0^L T/EA ds with T = T_top - w (L - s); the ~0.1 m above the surface has no
    # buoyancy, 56 N more tension below it: 56 N * L / EA = 5e-6 m, hence 1e-5 m
    assert summary["ends"]["top"]["position_m"][1] == pytest.approx(L + (T_top * L - w * L ** 2 / 2) / EA, abs=1e-5)


@pytest.mark.parametrize("heading, warned, turned", [(30.0, False, False), (45.0, False, True), (80.0, True, True),
                                                    (90.0, True, True), (260.0, True, True)])
def test_a_3d_riser_whose_first_shape_points_along_z_is_solved_turned(heading, warned, turned):
    """The suspended cable turned about the vertical: its catenary's tangents lie in the vertical plane
    of the chord, their plan direction ``heading`` from x; at 80, 90 and 260 deg its flattest tangent is
    within 14 deg of z, where the Euler angles are singular, and at 45 deg its chord runs more than 40
    deg from x: the analyses solve it turned by the chord's heading (in the turned axes it points along
    x: nothing left to warn of); at 30 deg it is solved as it is."""
    from analysis.plan_turn import turn_angle, turned_scene
    from analysis.validity import scene_warnings, z_pointing_warnings

    b = math.radians(heading)
    text = SUSPENDED_CABLE.format(name="turned", top_y=800.0).replace(
        "x = 1000.0\ny = 800.0\nz = 0.0", f"x = {1000.0 * math.cos(b)!r}\ny = 800.0\nz = {1000.0 * math.sin(b)!r}")
    scene = parse_scene(text, "turned.toml")
    assert turn_angle(scene) == (pytest.approx(math.remainder(heading, 360.0)) if turned else 0.0)
    found = z_pointing_warnings(scene)
    assert len(found) == (1 if warned else 0), found
    if warned:
        assert "deg from the z axis" in found[0] and "\n" not in found[0]
        working = turned_scene(scene, turn_angle(scene))
        assert z_pointing_warnings(working) == [] and scene_warnings(working) == scene_warnings(scene)[1:]


def _lazy_wave_turned(heading: float, cross_current: bool = False):
    """scenes/lazy_wave.toml with its top turned about the vertical to ``heading`` deg from x towards z;
    with ``cross_current``, in a sheared current flowing across its plane (90 deg from the chord)."""
    b = math.radians(heading)
    text = (SCENES / "lazy_wave.toml").read_text().replace(
        "x = 1600.0\ny = 980.0\nz = 0.0", f"x = {1600.0 * math.cos(b)!r}\ny = 980.0\nz = {1600.0 * math.sin(b)!r}")
    assert f"{1600.0 * math.cos(b)!r}" in text
    if cross_current:
        current = (f"[environment.current]\ndirection_deg = {heading + 90.0!r}\n"
                   "profile = [[0.0, 0.6], [300.0, 0.4], [1000.0, 0.1]]\n\n[environment.seabed]")
        assert text.count("[environment.seabed]") == 1
        text = text.replace("[environment.seabed]", current)
    return parse_scene(text, "lazy_wave_turned.toml")


def test_a_3d_solve_stopped_at_the_euler_singularity_says_how_far_to_turn_the_scene():
    """The lazy wave's vertical plane turned 60 deg from x, solved as given (a prebuilt problem is solved
    as it is): its solution's tangents stay 30 deg or more from z (theta -60 deg on the seabed), so its
    first shape is not warned of (Z_POINTING_DEG), but Newton's iterates cross theta = -90 deg and the
    solve fails there.  The summary names the chord's heading and the turn that brings x along it."""
    from analysis import build_problem
    from solvers.collocation import StaticStatus

    scene = _lazy_wave_turned(60.0)
    solution = solve_scene(scene, setup=build_problem(scene))
    assert not solution.result.success
    assert solution.result.status == StaticStatus.EULER_SINGULARITY, solution.result.message
    found = [w for w in solution.summary["warnings"] if "crossed the Euler-angle singularity" in w]
    assert len(found) == 1 and "\n" not in found[0], solution.summary["warnings"]
    assert "its chord is 60 deg from x towards z" in found[0] and "b = 60 deg" in found[0]


@pytest.mark.parametrize("heading, cross_current", [(55.0, False), (60.0, False), (90.0, False), (250.0, False),
                                                    (45.0, True)])
def test_a_lazy_wave_whose_plan_runs_far_from_x_is_solved_turned(heading, cross_current):
    """``riser solve``'s path turns the lazy wave by its chord's heading (more than 40 deg from x; unturned
    it failed at the singularity, or in a cross current at 45 deg did not converge) and solves it to the
    heading-0 top tension: to the solver's tolerance 1e-6 (measured 1e-10)."""
    along_x = solve_scene(_lazy_wave_turned(0.0, cross_current)).summary
    turned = solve_scene(_lazy_wave_turned(heading, cross_current)).summary
    assert turned["success"] and turned["plan_turn_deg"] == pytest.approx(math.remainder(heading, 360.0)), turned
    for end in ("top", "bottom"):
        assert turned["ends"][end]["T_N"] == pytest.approx(along_x["ends"][end]["T_N"], rel=1e-6)
    b = math.radians(heading)
    assert turned["ends"]["top"]["position_m"] == pytest.approx([1600.0 * math.cos(b), 980.0, 1600.0 * math.sin(b)],
                                                                abs=1e-9)


def test_a_solve_whose_ends_are_farther_apart_than_the_riser_is_long_says_so():
    """The TTR with its vessel offset typed 1300 m instead of 13 m: the top, free in y under the
    tensioner's 1.6 MN, is held 1300 m from the wellhead, 80 m beyond the riser's 1220 m.  Newton
    fails (singular Jacobians in the continuations); the summary says the ends are out of reach of
    the small-strain model: at least 1300 / 1220 - 1 = 6.6 % of stretch."""
    text = (SCENES / "top_tensioned_sheared_current.toml").read_text()
    assert "vessel_offset = [15.0, 5.0]" in text and "direction_deg = 30.0 " in text
    text = text.replace("vessel_offset = [15.0, 5.0]", "vessel_offset = [1300.0, 0.0]").replace(
        "direction_deg = 30.0 ", "direction_deg = 0.0 ")
    solution = solve_scene(parse_scene(text, "ttr_far.toml"))
    assert not solution.result.success
    found = [w for w in solution.summary["warnings"] if "farther than the riser is long" in w]
    assert len(found) == 1 and "\n" not in found[0], solution.summary["warnings"]
    assert "1300 m apart horizontally" in found[0] and f"at least {1300.0 / 1220.0 - 1.0:.3g}" in found[0]


def test_a_neutrally_buoyant_slack_cable_is_said_to_have_no_tension_to_solve_for():
    """The suspended cable with the mass of the water it displaces (rho_w pi D^2 / 4 = 8.05 kg/m):
    weightless in still water, 1500 m of it between ends 1280.6 m apart, it has T = 0 everywhere and
    the solve fails ("not finite at the initial guess"); the summary says why and what would hold it."""
    neutral = 1025.0 * math.pi / 4 * 0.1 ** 2
    text = SUSPENDED_CABLE.format(name="neutral", top_y=800.0).replace(
        "mass_per_length = 20.0", f"mass_per_length = {neutral!r}")
    solution = solve_scene(parse_scene(text, "neutral.toml"))
    assert not solution.result.success
    found = [w for w in solution.summary["warnings"] if "neutrally buoyant" in w]
    assert len(found) == 1 and "\n" not in found[0], solution.summary["warnings"]
    assert f"between ends {math.hypot(1000.0, 800.0):.6g} m apart" in found[0]


@pytest.mark.parametrize("stiffness, warned", [("1.0e5", False), ("1.0", True)])
def test_a_riser_sunk_deep_into_the_seabed_is_warned_of(stiffness, warned):
    """The steel catenary on a seabed of 1 N/m^2 (a unit slip for 1e5): its 1 kN/m sinks it 86 m into
    the soil, 315 diameters, which a contact spring does not stand for; on 1e5 it sinks 15 mm."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    assert "stiffness = 1.0e5 " in text
    summary = solve_scene(parse_scene(text.replace("stiffness = 1.0e5 ", f"stiffness = {stiffness} "),
                                      "soft.toml")).summary
    assert summary["success"], summary["message"]
    found = [w for w in summary["warnings"] if "into the seabed" in w]
    assert len(found) == (1 if warned else 0), summary["warnings"]
    if warned:
        depth = summary["touchdown"]["max_penetration"]
        assert f"sinks {depth:.4g} m into the seabed" in found[0] and "stiffness = 1 N/m^2" in found[0]


#: A 3 m pinned-pinned pipe in air, weightless, water flowing at 67.4 m/s (half Paidoussis's divergence
#: speed u = pi): the momentum flux rho_i c^2 A_i = 1000 x 67.4^2 x pi 0.044^2 / 4 = 6907 N.
HELD_PIPE = """
[riser]
name = "held_pipe"
[[segments]]
length = 3.0
EA = 1.0e10
EI = 25200.0
outer_diameter = 0.05
inner_diameter = 0.044
mass_per_length = 6.08
[environment]
medium = "air"
gravity = 1e-06
[ends.bottom]
orientation = "pinned"
x = 0.0
y = 0.0
z = 0.0
[ends.top]
orientation = "pinned"
x = {top_x}
y = 0.0
z = 0.0
{force}
[contents]
density = 1000.0
flow_speed = {speed}
free_surface_elevation = 0.0
"""


def test_a_flow_whose_momentum_flux_the_strain_law_drops_is_warned_of_when_both_ends_are_held():
    """Held at both ends, the pipe's T is the stretch's, off by the dropped rho_i c^2 A_i = 6907 N beside
    T = 0: warned.  Free to slide at the top (a force on the wall), T is the force's and the flux only
    moves the stretch (by 7e-7): no warning; nor without flow."""
    held = solve_scene(parse_scene(HELD_PIPE.format(top_x="3.0", force="", speed=67.4)))
    flux = [w for w in held.summary["warnings"] if "momentum flux" in w]
    assert len(flux) == 1 and "6907 N" in flux[0] and "C.19-C.21" in flux[0], held.summary["warnings"]
    sliding = solve_scene(parse_scene(HELD_PIPE.format(top_x='"free"', force='force = [0.0, 0.0, 0.0]\nforce_on = "wall"',
                                                       speed=67.4)))
    assert sliding.result.success and not [w for w in sliding.summary["warnings"] if "momentum flux" in w], sliding.summary["warnings"]
    still = solve_scene(parse_scene(HELD_PIPE.format(top_x="3.0", force="", speed=0.0)))
    assert not [w for w in still.summary["warnings"] if "momentum flux" in w]


#: The same pipe without flow, its water under an overpressure of 5 MPa: C.20's term on a steel pipe
#: (nu = 0.3) is (1 - 2 nu)(0 - p A_i) = -0.4 x 5e6 x pi 0.044^2 / 4 = -3041 N along the whole pipe.
PRESSED_PIPE = HELD_PIPE.replace("flow_speed = {speed}", "overpressure = 5.0e6").replace(
    "mass_per_length = 6.08", "mass_per_length = 6.08\n{poisson}")


def _poisson_warnings_of(**fmt) -> list[str]:
    solved = solve_scene(parse_scene(PRESSED_PIPE.format(**fmt)))
    assert solved.result.success, solved.summary["message"]
    return [w for w in solved.summary["warnings"] if "C.20's pressure term" in w]


def test_a_pressure_whose_poisson_term_the_strain_law_drops_is_warned_of_when_both_ends_are_held():
    """Held at both ends, the straight pipe's T is its stretch's: C.20 would put it in compression by
    0.4 p A_i = 3041 N (its whole term: the stretch's share of the compliance is 1 on a straight pipe),
    which C.21 drops (T = 0 here): warned, with the value to its four digits.  With poisson_ratio = 0.5
    (C.21 exact), or free to slide at the top (T is then the end force's), no warning."""
    found = _poisson_warnings_of(top_x="3.0", force="", poisson="")
    assert len(found) == 1 and "by of the order of -3041 N" in found[0] and "poisson_ratio = 0.3" in found[0], found
    assert not _poisson_warnings_of(top_x="3.0", force="", poisson="poisson_ratio = 0.5")
    assert not _poisson_warnings_of(top_x='"free"', force='force = [0.0, 0.0, 0.0]\nforce_on = "wall"', poisson="")


def test_a_sagging_riser_held_at_both_ends_takes_the_poisson_term_in_its_sag():
    """The steel catenary with its 800 kg/m^3 oil at 20 MPa: C.20's term is -2.6e5 N along s, but a
    change of length goes into the sag (the stretch's share of the compliance is 6e-4: -166 N beside
    1.29 MN): no warning."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    assert "density = 800.0 " in text and "overpressure = 0.0 " in text
    summary = solve_scene(parse_scene(text.replace("overpressure = 0.0 ", "overpressure = 2.0e7 "), "scr.toml")).summary
    assert summary["success"], summary["message"]
    assert not [w for w in summary["warnings"] if "C.20's pressure term" in w], summary["warnings"]


def test_root_loci_say_the_static_states_warnings_along_the_range(tmp_path):
    """`riser modes --vary contents.flow_speed` on the held pipe from c = 0, where its statics are within
    the model: at 50 and 100 m/s the dropped flux (3801 N and 15206 N beside T = 0) leaves the held
    pipe's divergence outside the model, which `riser modes` at those speeds says; along the range the
    verdicts ("stable") came with no word of it.  Now each kind of warning once, from the first value."""
    path = tmp_path / "held_pipe.toml"
    path.write_text(HELD_PIPE.format(top_x="3.0", force="", speed=0.0), encoding="utf-8")
    argv = ["modes", str(path), "--vary", "contents.flow_speed", "--from", "0", "--to", "100", "--steps", "3",
            "--n", "2", "--out", str(tmp_path / "o")]
    out, err = io.StringIO(), io.StringIO()
    assert cli.run(argv + ["--json"], out, err) == 0, err.getvalue()
    along = json.loads(out.getvalue())["trace"]["static_warnings"]
    assert [(w["value"], w["count"]) for w in along] == [(50.0, 2)], along
    assert "momentum flux rho_i c^2 A_i = 3801 N" in along[0]["warning"]
    out = io.StringIO()
    assert cli.run(argv, out, io.StringIO()) == 0
    assert "WARNING (static state from contents.flow_speed = 50, 2 of 3 values): the internal flow's momentum flux" \
        in out.getvalue()
