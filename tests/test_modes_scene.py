"""Modes of scenes (analysis.modes) and the ``riser modes`` command."""
from __future__ import annotations

import dataclasses
import io
import json
import math

import numpy as np
import pytest

import analysis
from analysis import SceneError, key_path, load_scene, parse_scene, scene_with_value, solve_scene
from analysis import linearise as lin
from analysis import modes as sm
from examples import POLYESTER_LINE, SCENES, SUSPENDED_CABLE
from riser import cli
from solvers.collocation import StaticStatus

#: A vertical tube pinned at both ends and stretched to T = EA (y_top/L - 1) = 1e3 N, in air
#: with negligible gravity (1e-6 m/s^2: T varies by 5e-5 N along it).  (Vertical: the same tube
#: laid horizontally makes the static solver report a singular Jacobian, a statics matter.)
TAUT_TUBE = """
[riser]
name = "taut_tube"
[[segments]]
name = "tube"
length = 10.0
EA = 1.0e9
EI = 1.0e3
outer_diameter = 0.02
mass_per_length = 5.0
[environment]
medium = "air"
gravity = 1e-6
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 0.0
y = 10.00001
z = 0.0
orientation = "pinned"
"""


@pytest.fixture(scope="module")
def taut_tube():
    return sm.scene_modes(parse_scene(TAUT_TUBE, "taut_tube.toml"), n_modes=4, rtol=1e-9)


def test_taut_tube_scene_matches_the_tensioned_beam(taut_tube):
    """End to end (scene -> statics -> linear problem -> modes): omega_n^2 = (EI k^4 + T k^2)/m.

    Tolerance 5e-5: the rotary inertia J = m D^2/16 shifts omega^2 by J k^2/m <= 2.2e-5 (n = 3),
    e0 = T/EA = 1e-6; the discretisation is resolved to 1e-9.
    """
    r = taut_tube
    assert r.success, r.message
    assert r.verdict == "stable"
    L, EI, T, m = 10.0, 1.0e3, 1.0e3, 5.0
    k = np.arange(1, 4) * math.pi / L
    expected = np.sqrt((EI * k ** 4 + T * k ** 2) / m)
    got = np.array([mo.eigenvalue.imag for mo in r.modes[:3]])
    np.testing.assert_allclose(got, expected, rtol=5e-5)
    assert all(mo.direction == "x" for mo in r.modes[:3])  # transverse to the vertical tube


def test_taut_tube_shapes_are_sines(taut_tube):
    s = np.linspace(0.0, 10.0, 41)
    d = taut_tube.shape(0, s)
    assert d.shape == (2, s.size)
    dx = d[0].real
    np.testing.assert_allclose(np.abs(dx) / np.abs(dx).max(), np.sin(np.pi * s / 10.0), atol=1e-6)


def test_result_table_is_json_ready(taut_tube):
    text = json.dumps(taut_tube.table())
    row = json.loads(text)[0]
    assert {"mode", "period_s", "frequency_hz", "damping_ratio", "direction", "error_estimate"} <= set(row)


@pytest.fixture(scope="module")
def greenhill():
    return load_scene(SCENES / "greenhill_twisted_rod.toml")


def test_greenhill_without_torque_is_stable_and_with_it_grows_continuously(greenhill):
    """3-D with torsion (19 states).  With no end torque the compressed cantilever (5 N < pi^2 EI/(4 L^2)
    = 15.7 N) is stable; the dead end torque is a circulatory load and the growth rate must vanish
    with it (continuity)."""
    top = greenhill.top
    growth = []
    for torque in (0.0, 0.1, 1.0):
        sc = dataclasses.replace(greenhill, top=dataclasses.replace(top, moment=(0.0, torque, 0.0)))
        r = sm.scene_modes(sc, n_modes=4, degree=24, estimate_error=False)
        assert r.success, r.message
        growth.append(max(mo.eigenvalue.real for mo in r.modes))
        if torque == 0.0:
            assert r.verdict == "stable"
    assert abs(growth[0]) < 1e-6
    assert growth[0] < growth[1] < growth[2]


def test_end_rows_count_for_each_kind_of_variant(solved_scene):
    for name in ("euler_column", "greenhill_twisted_rod", "top_tensioned_sheared_current"):
        sol = solved_scene(name)
        prob, info = sm.linear_problem(sol)
        assert len(prob.bcs) == len(prob.module.STATES)
        assert prob.module.DYNAMIC


def test_joins_at_touchdown_and_current_profile(solved_scene):
    sol = solved_scene("steel_catenary_riser")
    prob, info = sm.linear_problem(sol)
    assert len(info["touchdown_s"]) == 1 and 400.0 < info["touchdown_s"][0] < 700.0
    iy = sol.setup.module.STATE_INDEX["y"]
    y_td = sol.result.sol(np.array(info["touchdown_s"]))[iy]
    assert abs(y_td[0] - sol.setup.scene.environment.y_seabed) < 1e-6
    sol = solved_scene("top_tensioned_sheared_current")
    prob, info = sm.linear_problem(sol)
    # the profile points 50, 200, 500 m below the surface (1200 m is the wellhead, an end)
    assert len(info["current_breaks_s"]) == 3


def test_current_damps_the_ttr_modes():
    """Linearised drag about a current (1 m/s at the top) damps; without it only u_reg remains."""
    r = sm.scene_modes(load_scene(SCENES / "top_tensioned_sheared_current.toml"), n_modes=3, degree=24,
                       estimate_error=False)
    assert r.success
    assert min(mo.damping_ratio for mo in r.modes) > 0.05


def test_failed_statics_is_reported_not_raised(solved_scene):
    sol = solved_scene("cantilever_pipe_conveying_fluid")
    sc = sol.setup.scene
    broken = dataclasses.replace(sol, result=dataclasses.replace(sol.result, status=StaticStatus.NEWTON_FAILED,
                                                                 message="forced failure"))
    r = sm.scene_modes(sc, static=broken)
    assert r.status == sm.ModesStatus.STATICS_FAILED and not r.success and "forced failure" in r.message


def test_bad_arguments():
    sc = load_scene(SCENES / "euler_column.toml")
    with pytest.raises(ValueError, match="n_modes"):
        sm.scene_modes(sc, n_modes=0)
    # a non-integer count is refused in one line, not passed on to ARPACK (which failed on 2.5
    # with a SystemError) or compared with 1 (a TypeError on "3")
    for count in (2.5, "3", True):
        with pytest.raises(ValueError, match="n_modes: expected a positive integer"):
            sm.scene_modes(sc, n_modes=count)
    with pytest.raises(ValueError, match="degree"):
        sm.scene_modes(sc, degree=2)
    # beyond the caps: refused before any work (degree 2000 took 8.3 GB and ended in a MemoryError;
    # 300 modes in an ARPACK "ncv must be k+1<ncv<=n")
    with pytest.raises(ValueError, match=rf"degree: expected an integer in \[4, {sm.MAX_DEGREE}\], got 2000"):
        sm.scene_modes(sc, degree=2000)
    with pytest.raises(ValueError, match=f"n_modes: expected at most {sm.MAX_MODES}"):
        sm.scene_modes(sc, n_modes=300)
    with pytest.raises(SceneError, match="unknown key 'bogus'"):
        sm.vary_path(sc, "bogus", 0.0, 1.0)


def test_vary_names_the_scene_value_by_its_key_path():
    sc = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")
    path = sm.vary_path(sc, "contents.flow_speed", 0.0, 3.0)
    assert scene_with_value(sc, path, 3.0).contents.flow_speed == 3.0
    force = key_path(sc, "ends.top.force.y", origin="--vary")
    assert scene_with_value(sc, force, -2.0).top.force[1] == -2.0
    # a value the scene does not accept is refused before any work, naming the end of the range
    with pytest.raises(SceneError, match="--to -1 for contents.density"):
        sm.vary_path(sc, "contents.density", 1000.0, -1.0)
    with pytest.raises(SceneError, match="the scene has no current profile"):
        sm.vary_path(sc, "environment.current.speed", 0.0, 2.0)


def test_trace_finds_the_loss_of_stability_of_the_euler_column_top_load():
    """The pinned-pinned column of the scene, straight (no bow) and loaded below and above Euler's load:
    the trace of the vertical top force must find a divergence near -P_cr (weight shifts it)."""
    sc = load_scene(SCENES / "euler_column.toml")
    straight = scene_with_value(sc, key_path(sc, "solver.guess_bow"), 0.0)
    P_cr = math.pi ** 2 * 3.4953e5 / 100.0
    tr = sm.trace_scene(straight, "ends.top.force.y", -0.5 * P_cr, -1.2 * P_cr, steps=3, n_modes=3, degree=24,
                        xtol=1.0)
    assert tr.verdicts[0] == "stable"
    assert [t["kind"] for t in tr.thresholds] == ["divergence"]
    # the column's own weight (1.15 kN over 10 m) adds about half of itself to the top load
    assert -P_cr < tr.thresholds[0]["value"] < -P_cr + 1150.0


# --------------------------------------------------------------------------- #
# the command                                                                 #
# --------------------------------------------------------------------------- #
def test_cli_modes_table_png_and_json(tmp_path, capsys):
    code = cli.main(["modes", str(SCENES / "euler_column.toml"), "--n", "3", "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "period [s]" in out.out and "stability: stable" in out.out
    assert (tmp_path / "modes.png").stat().st_size > 1000
    doc = json.loads((tmp_path / "modes.json").read_text())
    assert len(doc["modes"]) == 3 and doc["verdict"] == "stable"
    assert "degree" in out.err  # progress on stderr


def test_cli_modes_json_only(tmp_path, capsys):
    code = cli.main(["modes", str(SCENES / "euler_column.toml"), "--n", "2", "--json", "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert code == 0
    assert json.loads(out.out)["success"] is True
    assert out.err == ""


def test_cli_root_loci_line_counts_the_values_it_lists(tmp_path, capsys):
    """--steps N is the number of values of KEY (its help): the printed line says N values, as many
    as its verdicts list (it said "in N steps", N - 1 of them)."""
    code = cli.main(["modes", str(SCENES / "euler_column.toml"), "--n", "2", "--vary", "ends.top.force.y",
                     "--from", "-20000", "--to", "-30000", "--steps", "3", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0
    [line] = [x for x in out.splitlines() if x.startswith("root loci:")]
    assert "at 3 values" in line and line.split("verdicts: ")[1].count(": ") == 3, line


@pytest.mark.parametrize("argv, needle", [
    (["--vary", "contents.flow_speed"], "need both --from A and --to B"),
    (["--from", "1"], "need --vary"),
    (["--vary", "bogus", "--from", "0", "--to", "1"], "--vary: key path 'bogus': unknown key 'bogus'"),
    (["--vary", "flow_speed", "--from", "0", "--to", "1"], "unknown key 'flow_speed'"),
    (["--n", "0"], "expected a positive integer"),
    # root-loci options without --vary were ignored without a word
    (["--steps", "5"], "--steps: need --vary KEY"),
    (["--xtol", "0.1"], "--xtol: need --vary KEY"),
])
def test_cli_modes_bad_input_is_one_line(argv, needle, capsys, tmp_path):
    code = cli.main(["modes", str(SCENES / "euler_column.toml"), "--out", str(tmp_path)] + argv)
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err and err.count("\n") == 1


def test_cli_modes_out_of_plane_on_3d_statics_says_it_changes_nothing(capsys, tmp_path):
    """--out-of-plane adds the out-of-plane modes of planar statics; on 3-D statics (the SCR in a
    current across its plane) it changes nothing, and says so, where it said nothing."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8").replace(
        "[environment.seabed]", "[environment.current]\ndirection_deg = 90.0\nprofile = [[0.0, 0.5], [1000.0, 0.1]]\n\n"
        "[environment.seabed]", 1)
    path = tmp_path / "scr_cross.toml"
    path.write_text(text, encoding="utf-8")
    code = cli.main(["modes", str(path), "--n", "1", "--out-of-plane", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 0 and "--out-of-plane changes nothing here: the scene's statics are 3-D" in err, err
    code = cli.main(["modes", str(SCENES / "steel_catenary_riser.toml"), "--n", "1", "--out-of-plane", "--out",
                     str(tmp_path / "planar")])
    assert code == 0 and "changes nothing" not in capsys.readouterr().err


def test_modes_at_a_fixed_degree_that_does_not_resolve_them_say_so(taut_tube):
    """At a degree the caller fixes, the modes are those of that degree; when they change by more
    than rtol to the check degree the message says they are not resolved (it said "4 modes at
    degree 4 per segment", the first period of the steel catenary 20.78 s against 28.95 s)."""
    sc = parse_scene(TAUT_TUBE, "taut_tube.toml")
    coarse = sm.scene_modes(sc, n_modes=4, degree=4, static=taut_tube.static)
    assert coarse.status == sm.ModesStatus.SOLVED
    assert "at the fixed degree 4 not resolved to rtol = 1e-06: the eigenvalues change by" in coarse.message
    fine = sm.scene_modes(sc, n_modes=4, degree=40, static=taut_tube.static)
    assert "not resolved" not in fine.message, fine.message


def test_a_threshold_whose_bisection_stops_short_says_so(monkeypatch):
    """A value inside the bracket without eigenvalues (its statics failed) ends the bisection: the
    threshold is then known to half the bracket, not to xtol, and the record says why."""
    sc = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")
    stable, flutter = np.array([-1.0 + 5.0j, -1.0 - 5.0j]), np.array([1.0 + 5.0j, 1.0 - 5.0j])

    def eigen_at(scene, features, path, value, *args, **kwargs):
        if value in (0.0, 100.0):
            return (stable if value == 0.0 else flutter), None
        return None, None  # the statics fail inside the bracket

    monkeypatch.setattr(sm, "_eigen_at", eigen_at)
    tr = sm.trace_scene(sc, "contents.flow_speed", 0.0, 100.0, steps=2, n_modes=1, degree=8, xtol=0.01)
    (th,) = tr.thresholds
    assert th["kind"] == "flutter" and th["bracket"] == [0.0, 100.0]
    assert th["tolerance"] == 50.0 and th["stopped"] == ("bisection stopped at contents.flow_speed = 50: "
                                                          "the statics failed there")


def test_a_flutter_threshold_from_a_damped_side_gives_its_neutral_point(monkeypatch):
    """The verdict changes where the growth exceeds the model's accuracy (model_growth_rtol); from a
    clearly damped side the growth crosses zero first, at the neutral point, which the threshold also
    gives (the cantilever pipe's flutter was located at 356.857 m/s, 0.21 m/s above Re lambda = 0)."""
    sc = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")

    def eigen_at(scene, features, path, value, *args, **kwargs):
        lam = (value - 50.0) * 1e-3 + 5.0j  # growth Re/|lambda| = (v - 50) 2e-4: zero at 50
        return np.array([lam, lam.conjugate()]), None

    monkeypatch.setattr(sm, "_eigen_at", eigen_at)
    monkeypatch.setattr(sm, "model_growth_rtol", lambda static: 5e-3)  # growth counted from v = 75
    tr = sm.trace_scene(sc, "contents.flow_speed", 0.0, 200.0, steps=2, n_modes=1, degree=8, xtol=0.01)
    (th,) = tr.thresholds
    # xtol: both bisections stop within 0.01 of their crossing
    assert th["kind"] == "flutter" and abs(th["value"] - 75.0) < 0.01
    assert abs(th["neutral"]["value"] - 50.0) < 0.01 and th["neutral"]["stopped"] == ""
    assert th["neutral"]["bracket"][0] <= 50.0 <= th["neutral"]["bracket"][1]


def test_a_threshold_at_a_degree_that_does_not_resolve_it_says_so():
    """The root loci are solved at one degree; a threshold's critical eigenvalue solved again at 1.5 x
    that degree gives its error (the cantilever's flutter at degree 8: 356.93 m/s, a 2.9e-3 change,
    reported as located to +- 0.01 without a word)."""
    sc = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")
    coarse = sm.trace_scene(sc, "contents.flow_speed", 350.0, 375.0, steps=2, n_modes=4, degree=8, xtol=0.1)
    (th,) = coarse.thresholds
    assert th["error_estimate"] > 1e-4 and th["resolution"].startswith("the critical eigenvalue changes by")
    assert "from degree 8 to 12: not resolved to rtol = 1e-06" in th["resolution"]
    fine = sm.trace_scene(sc, "contents.flow_speed", 350.0, 375.0, steps=2, n_modes=4, degree=24, xtol=0.1)
    (th,) = fine.thresholds
    # 1e-6: the default rtol of riser modes; degree 24 resolves this single smooth segment to ~5e-7
    assert th["error_estimate"] <= 1e-6 and th["resolution"] == ""


def test_cli_modes_missing_scene(capsys):
    assert cli.main(["modes", "no/such/scene.toml"]) == 2
    assert "no such scene file" in capsys.readouterr().err


def test_trace_continues_the_statics_from_the_previous_value():
    """The horizontal cantilever pipe: Newton fails from the straight guess beyond ~150 m/s; the trace
    restarts from the previous step's solution, so every step up to 200 m/s is solved (and stable:
    u = 4.7 < u_cr = 8.31 at its beta = 0.304)."""
    sc = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")
    tr = sm.trace_scene(sc, "contents.flow_speed", 0.0, 200.0, steps=5, n_modes=3, degree=20)
    assert tr.verdicts == ["stable"] * 5
    assert not tr.thresholds


#: A pinned-pinned pipe conveying water in air (negligible gravity), its top free to slide axially
#: under a pull of F = 100 N on its wall: it diverges at rho_i A_i c^2 = F + EI pi^2 / L^2 and, its
#: Coriolis force coupling the first two modes, flutters beyond; ``{c}`` is the scene's flow speed.
PINNED_PIPE = """
[riser]
name = "pinned_pipe"
[[segments]]
length = 100.0
EA = 1.0e10
EI = 1.0e4
outer_diameter = 0.3
inner_diameter = 0.25
mass_per_length = 10.0
[contents]
density = 1000.0
flow_speed = {c!r}
[environment]
medium = "air"
gravity = 1e-6
[ends]
bottom = {{ orientation = "pinned", torsion = "fixed" }}
top = {{ x = 0.0, y = "free", z = 0.0, force = [0.0, 100.0, 0.0], force_on = "wall", orientation = "pinned" }}
"""


def test_root_loci_keep_the_terms_the_range_needs_whatever_the_scenes_own_value():
    """Root loci in c from a scene at c = 0 (whose own model has no internal-flow terms) are those from the
    same scene at c = 0.5: the divergence at the closed form and the flutter after it (without the flow
    terms' Coriolis force the trace found no flutter).

    Tolerances: the divergence 2e-5 of the closed form (the contents' gravity head at g = 1e-6 m/s^2
    lowers T by ~2.5e-3 N of 110 N, c_cr by ~1.1e-5); the two traces' thresholds within the bisection's
    2 xtol (xtol = 2.5e-6 m/s).
    """
    traces = [sm.trace_scene(parse_scene(PINNED_PIPE.format(c=c), "pinned_pipe.toml"), "contents.flow_speed",
                             0.0, 2.5, steps=6, n_modes=3, degree=24) for c in (0.0, 0.5)]
    for tr in traces:
        assert tr.verdicts[-1] == "flutter", tr.verdicts
        assert [th["kind"] for th in tr.thresholds] == ["divergence", "flutter"]
    inner = 1000.0 * math.pi * 0.25 ** 2 / 4.0
    c_div = math.sqrt((100.0 + 1.0e4 * math.pi ** 2 / 100.0 ** 2) / inner)
    assert traces[0].thresholds[0]["value"] == pytest.approx(c_div, rel=2e-5)
    for a, b in zip(*(tr.thresholds for tr in traces)):
        assert a["value"] == pytest.approx(b["value"], abs=2 * 2.5e-6)


def test_root_loci_over_a_change_of_unknowns_are_refused_in_one_line():
    """EI -> 0 makes the rod a cable (no moments, other unknowns): one model cannot follow it."""
    sc = load_scene(SCENES / "steel_catenary_riser.toml")
    EI = sc.segments[0].EI_eta.start
    with pytest.raises(SceneError, match=r"--vary segments\[0\].EI: the model changes over the range \(planar "
                                         r"static cable at 0, planar static rod"):
        sm.trace_scene(sc, "segments[0].EI", EI, 0.0, steps=3)


def test_root_loci_from_a_planar_to_a_3d_statics_follow_the_3d_modes():
    """A hang-off moved out of the plane makes the planar catenary 3-D: the loci then follow the 3-D
    modes at every value, and at z = 0 (planar statics) they are those of ``riser modes --out-of-plane``."""
    sc = load_scene(SCENES / "steel_catenary_riser.toml")
    tr = sm.trace_scene(sc, "ends.top.z", 0.0, 20.0, steps=2, n_modes=3, degree=24)
    assert tr.lifted and tr.out_of_plane and tr.verdicts == ["stable", "stable"]
    modes = sm.scene_modes(sc, n_modes=5, degree=24, out_of_plane=True, estimate_error=False)
    reference = modes.result.eigenvalues
    gaps = [float(np.min(np.abs(reference - lam))) / abs(lam) for lam in tr.eigenvalues[0] if abs(lam.imag) > 0.0]
    # the same discretised problem about the same statics: equal to the eigen-solver's rounding
    assert gaps and max(gaps) < 1e-8, f"the trace's eigenvalues at z = 0 against riser modes --out-of-plane: {gaps}"
    # the out-of-plane hang-off moves the loci: they are not the planar ones repeated
    assert np.max(np.abs(tr.eigenvalues[1] - tr.eigenvalues[0])) > 1e-6 * np.max(np.abs(tr.eigenvalues[0]))


# --------------------------------------------------------------------------- #
# joins that coincide                                                         #
# --------------------------------------------------------------------------- #
def scr_with_current(profile: str = "[[0.0, 1.0], [1000.0, 0.2]]") -> str:
    """The steel catenary's text with a current along x; its last point at the seabed's depth (1000 m)."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    return text.replace("[environment.seabed]", f"[environment.current]\nprofile = {profile}\n\n[environment.seabed]")


def test_merge_joins_makes_one_join_of_coinciding_ones_and_none_at_an_end():
    L = 1000.0
    gap = lin.JOIN_MERGE * L
    assert lin.merge_joins([], [0.0, L], L) == []
    # a touchdown and a profile crossing at one point; another 0.4 gap away joins the cluster (its mean)
    assert lin.merge_joins([500.0, 500.0, 500.0 + 0.4 * gap, 700.0], [0.0, L], L) == \
        [pytest.approx(500.0 + 0.4 * gap / 3), 700.0]
    # within a gap of an end (or of a segment join / the sea-surface split) the end is the join
    assert lin.merge_joins([0.5 * gap, 300.0, L - 0.5 * gap, 600.0 + 0.9 * gap], [0.0, 600.0, L], L) == [300.0]
    # two gaps apart they stay two joins
    assert lin.merge_joins([400.0, 400.0 + 2 * gap], [0.0, L], L) == [400.0, 400.0 + 2 * gap]


def test_current_point_at_the_seabed_depth_meets_the_touchdown(tmp_path, capsys):
    """The profile's last point is the seabed's depth: its crossing is the touchdown point.  ``riser modes``
    used to divide by the zero length of the segment between the two; now they are one join."""
    path = tmp_path / "scr_current.toml"
    path.write_text(scr_with_current(), encoding="utf-8")
    code = cli.main(["modes", str(path), "--n", "3", "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "stability: stable" in out.out and "Traceback" not in out.err
    doc = json.loads((tmp_path / "modes.json").read_text())
    info = doc["info"]
    assert info["touchdown_s"] == pytest.approx(info["current_breaks_s"], abs=1e-9 * 1800.0)  # brentq's xtol
    assert len(info["joins"]) == 1 and info["merged_joins"] == 1
    assert len(doc["modes"]) == 3


def test_a_profile_point_at_the_top_ends_depth_is_no_join():
    """The hang-off is 20 m below the surface: the shape reaches that depth at its end, which is not a join."""
    sc = parse_scene(scr_with_current("[[0.0, 1.0], [20.0, 0.8], [1000.0, 0.2]]"), "scr_current.toml")
    prob, info = sm.linear_problem(solve_scene(sc))
    assert len(info["joins"]) == 1
    assert all(0.0 < s < sc.length * (1 - lin.END_SNAP) for s in info["current_breaks_s"])


# --------------------------------------------------------------------------- #
# undamped modes, out-of-plane modes, the shape plot                          #
# --------------------------------------------------------------------------- #
def test_undamped_periods_equal_the_damped_ones_in_still_water(solved_scene):
    """Without current the only damping is the regularisation u_reg of |u| (zeta ~ 1e-6): the periods
    agree to 1e-6 (zeta^2/2 ~ 1e-12 and the eigen-solution's ~1e-10; measured <= 1e-9)."""
    sol = solved_scene("steel_catenary_riser")
    r = sm.scene_modes(sol.setup.scene, n_modes=4, static=sol, undamped=True)
    assert r.success, r.message
    assert r.undamped is not None and r.undamped.info["undamped"] and not r.info["undamped"]
    for m in r.modes:
        assert m.undamped is not None and m.undamped_match > 0.999  # the same shapes
        assert m.undamped.period == pytest.approx(m.period, rel=1e-6)
        assert 0.0 < m.damping_ratio < 1e-5
        # no drag at all: only rounding leaves the imaginary axis (GROWTH_RTOL measured <= 2e-11)
        assert abs(m.undamped.damping_ratio) < 1e-9


def test_undamped_modes_of_the_ttr_in_its_current_have_no_damping():
    """The linearised drag about the current damps (zeta > 0.05); with C_Dn = C_Dt = 0 in the linear
    problem nothing does: zeta at rounding level (< 1e-9, as in still water)."""
    sc = load_scene(SCENES / "top_tensioned_sheared_current.toml")
    r = sm.scene_modes(sc, n_modes=3, degree=24, estimate_error=False, undamped=True)
    assert r.success, r.message
    assert min(m.damping_ratio for m in r.modes) > 0.05
    assert max(abs(m.damping_ratio) for m in r.undamped.modes) < 1e-9
    assert all(math.isfinite(m.period) for m in r.undamped.modes)
    assert all(m.undamped is not None for m in r.modes)


def test_undamped_drag_coefficients_are_zero_and_added_mass_kept(solved_scene):
    sol = solved_scene("top_tensioned_sheared_current")
    prob, info = sm.linear_problem(sol, undamped=True)
    for seg in prob.segments:
        assert seg.params["C_Dn"] == 0.0 and seg.params["C_Dt"] == 0.0
    damped, _ = sm.linear_problem(sol)
    assert [s.params["C_a"] for s in prob.segments] == [s.params["C_a"] for s in damped.segments]
    assert damped.segments[0].params["C_Dn"] == 1.1


@pytest.fixture(scope="module")
def scr_out_of_plane(solved_scene):
    sol = solved_scene("steel_catenary_riser")
    planar = sm.scene_modes(sol.setup.scene, n_modes=4, static=sol)
    spatial = sm.scene_modes(sol.setup.scene, n_modes=14, static=sol, out_of_plane=True)
    return planar, spatial


def test_out_of_plane_modes_of_the_planar_catenary(scr_out_of_plane):
    """The 3-D problem about the planar state: its in-plane modes are the planar ones (to the rtol both are
    resolved to), and the out-of-plane ones are purely z (the planes decouple exactly), near the taut-string
    (WKB) estimate n pi / tau of verification case dynamics.scene.steel_catenary.planar_vs_3d."""
    from verification.cases.dynamics import string_transit_time

    planar, spatial = scr_out_of_plane
    assert planar.success and spatial.success, spatial.message
    assert spatial.info["out_of_plane"] and "z" in spatial.problem.module.STATES
    s = np.linspace(0.0, planar.scene.length, 201)
    share = []
    for q in range(len(spatial.modes)):
        d = np.abs(spatial.shape(q, s)) ** 2
        share.append(float(d[2].sum() / d.sum()))  # the normal of the plane is z
    inplane = [m for m, sh in zip(spatial.modes, share) if sh < 0.5]
    outplane = [m for m, sh in zip(spatial.modes, share) if sh >= 0.5]
    assert [m.direction for m in outplane] == ["z"] * len(outplane) and len(outplane) >= 6
    assert all(sh < 1e-12 or sh > 1 - 1e-12 for sh in share)  # exact decoupling, up to rounding
    for m in planar.modes:
        got = min(inplane, key=lambda x: abs(x.eigenvalue - m.eigenvalue))
        assert abs(got.eigenvalue - m.eigenvalue) <= sm.RTOL_DEFAULT * abs(m.eigenvalue)
    tau = string_transit_time(planar.problem)
    for n, m in enumerate(outplane[:4], start=1):
        if n >= 2:  # the case's tolerance: 2 % from n = 2 (bending and the WKB error)
            assert 2 * math.pi / m.period == pytest.approx(n * math.pi / tau, rel=0.02)


def test_out_of_plane_of_a_planar_state_the_3d_model_cannot_take_is_one_line(solved_scene):
    """psi = 90 deg at the anchor is planar (isotropic pipe), but the mapped 3-D state has psi = 0."""
    sc = load_scene(SCENES / "steel_catenary_riser.toml")
    turned = scene_with_value(sc, key_path(sc, "ends.bottom.psi_deg"), 90.0)
    with pytest.raises(SceneError, match="out-of-plane modes: the planar static state does not satisfy") as exc:
        sm.scene_modes(turned, n_modes=2, degree=16, estimate_error=False, out_of_plane=True)
    assert "\n" not in str(exc.value)


def test_shape_plot_draws_every_mode_with_the_seabed_and_the_surface(solved_scene, tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from analysis import output

    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: saved.append(self))
    sol = solved_scene("steel_catenary_riser")
    r = sm.scene_modes(sol.setup.scene, n_modes=8, static=sol, degree=24, estimate_error=False)
    output.plot_shapes(r, tmp_path / "modes.png")
    lines = [ln for ax in saved[0].axes for ln in ax.get_lines()]
    drawn = {ln.get_label().split(":")[0] for ln in lines if ln.get_label().startswith("mode ")}
    assert drawn == {f"mode {m.index}" for m in r.modes}
    env = r.scene.environment
    assert any(ln.get_label() == "seabed" and np.allclose(ln.get_ydata(), env.y_seabed) for ln in lines)
    assert any(ln.get_label() == "sea surface" and np.allclose(ln.get_ydata(), env.h_w) for ln in lines)


def test_cli_modes_undamped_and_out_of_plane(tmp_path, capsys):
    code = cli.main(["modes", str(SCENES / "steel_catenary_riser.toml"), "--n", "6", "--degree", "24",
                     "--undamped", "--out-of-plane", "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "undamped T [s]" in out.out and "z (100%)" in out.out and "seen in 3-D" in out.out
    doc = json.loads((tmp_path / "modes.json").read_text())
    assert {"undamped_period_s", "undamped_damping_ratio", "undamped_match"} <= set(doc["modes"][0])
    assert doc["info"]["out_of_plane"] and len(doc["undamped"]["modes"]) == 6


def test_a_second_modes_run_and_a_continuation_into_a_solve_folder_say_what_they_replaced(tmp_path):
    import io

    def run(argv):
        out, err = io.StringIO(), io.StringIO()
        code = cli.run(argv, out, err)
        assert code == 0, err.getvalue()
        return next(line for line in out.getvalue().splitlines() if line.startswith("wrote "))

    scene = str(SCENES / "euler_column.toml")
    first = run(["modes", scene, "--n", "2", "--degree", "16", "--out", str(tmp_path)])
    assert "earlier run" not in first
    again = run(["modes", scene, "--n", "2", "--degree", "16", "--out", str(tmp_path)])
    assert "(replacing those of an earlier run: modes.png, modes.json)" in again
    branch = run(["solve", scene, "--continue", "ends.top.force.y", "--to", "-37000", "--steps", "2",
                  "--out", str(tmp_path)])
    assert branch.endswith("left from an earlier run: modes.png, modes.json")


def test_the_static_states_warnings_are_printed_with_its_modes(taut_tube):
    """Modes about a state outside the model's validity say so, as ``riser solve`` does: the taut tube
    stretched by 2 % (EA = 1e5 N) has its strain warning in the table and in modes.json."""
    from analysis import format_modes, modes_document

    stretched = parse_scene(TAUT_TUBE.replace("EA = 1.0e9", "EA = 1.0e5").replace("y = 10.00001", "y = 10.2"),
                            "stretched_tube.toml")
    r = sm.scene_modes(stretched, n_modes=2)
    assert r.success, r.message
    assert r.static_warnings == r.static.summary["warnings"] and any("strain" in w for w in r.static_warnings)
    assert "WARNING (static state): the strain T/EA reaches" in format_modes(r)
    assert modes_document(r)["static_warnings"] == r.static_warnings
    # within the model's validity: no warning lines
    assert taut_tube.static_warnings == [] and "WARNING" not in format_modes(taut_tube)


def test_the_steel_catenary_conveying_fluid_is_not_called_flutter():
    """Both ends fixed: the pipe conveying fluid is a conservative (gyroscopic) system, whose
    eigenvalues sit on the imaginary axis.  The extensible model's O(e) terms leave Re lambda ~ 1e-8
    .. 1e-6 |lambda| at 20 m/s (growing with T / EA), which the verdict read as flutter at 19.08 m/s;
    the verdict now counts growth below the largest strain (3.8e-4 here) x |lambda| as zero."""
    scene = load_scene(SCENES / "steel_catenary_riser.toml")
    trace = sm.trace_scene(scene, "contents.flow_speed", 0.0, 20.0, steps=3, n_modes=4)
    assert trace.verdicts == ["stable", "stable", "stable"], trace.verdicts
    assert trace.thresholds == []
    strain = 1.288e6 / 3.381e9                      # the top tension over EA: the largest strain
    assert sm.model_growth_rtol(solve_scene(scene)) == pytest.approx(strain, rel=2e-3)
    # a genuine real part well above that bound is still a verdict (the classification itself)
    from solvers.modes import classify
    assert classify(np.array([1e-2 + 1j, -1e-3 + 2j]), growth_rtol=strain).verdict == "flutter"


def test_riser_modes_of_a_cable_prints_its_modes(tmp_path):
    """A suspended cable (EI = 0): the dynamic cable's A(s, w) at the static state (its closed forms:
    the cases dynamics.printed.taut_cable and irvine_cable)."""
    path = tmp_path / "cable.toml"
    path.write_text(SUSPENDED_CABLE.format(name="cable", top_y=800.0), encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert cli.run(["modes", str(path), "--n", "3", "--json", "--out", str(tmp_path / "o")], out, err) == 0, \
        err.getvalue()
    doc = json.loads(out.getvalue())
    assert doc["success"] and doc["verdict"] == "stable", doc["message"]
    periods = [m["period_s"] for m in doc["modes"]]
    assert len(periods) == 3 and all(np.isfinite(periods)) and periods == sorted(periods, reverse=True), periods


@pytest.mark.slow
def test_a_mooring_lines_cable_modes_are_those_of_the_rod_with_a_little_bending_stiffness():
    """The polyester line on its seabed: the cable's periods and those of the same line with EI = 1e3 N m^2
    (its bending length sqrt(EI/T) ~ 0.1 m, 5e-5 of the line) agree; measured 2.5e-6."""
    cable = analysis.parse_scene(POLYESTER_LINE.format(k=1e6, top_x=1500.0, extra=""), "cable.toml")
    rod = analysis.parse_scene(POLYESTER_LINE.format(k=1e6, top_x=1500.0, extra="").replace("EI = 0.0", "EI = 1.0e3"),
                               "rod.toml")
    a, b = (sm.scene_modes(scene, n_modes=4) for scene in (cable, rod))
    assert a.success and b.success, (a.message, b.message)
    # the rod's bending adds ~sqrt(EI/T)/L = 5e-5 at its end layers: 2e-4 is four times that
    np.testing.assert_allclose([m.period for m in a.modes], [m.period for m in b.modes], rtol=2e-4)


def test_cli_modes_on_failed_statics_prints_why_they_may_have_no_equilibrium(tmp_path, capsys):
    """The TTR with its vessel offset typed 1300 m: the statics fail, and ``riser modes`` prints,
    after the one-line reason, the statics' own account of why (as ``riser solve`` does), then exits 1."""
    text = (SCENES / "top_tensioned_sheared_current.toml").read_text(encoding="utf-8")
    assert "vessel_offset = [15.0, 5.0]" in text
    path = tmp_path / "far.toml"
    path.write_text(text.replace("vessel_offset = [15.0, 5.0]", "vessel_offset = [1300.0, 5.0]"), encoding="utf-8")
    code = cli.main(["modes", str(path), "--n", "2", "--out", str(tmp_path / "out")])
    out, err = capsys.readouterr()
    assert code == 1, err
    lines = out.splitlines()
    assert "statics did not converge" in lines[0]
    assert lines[1].startswith("WARNING (static state): the ends are held 1300.01 m apart horizontally")
