"""Continuation in a scene value: key paths, ``riser solve --continue`` and the ``[continuation]`` table.

The Euler column runs take a few seconds each (a 156-node mesh, ~25 steps); the
steel-catenary example (touchdown remeshing, ~10 s) is left to the README.
"""
from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from analysis import SceneError, format_branch, parse_raw, parse_scene, resolve_key_path, scene_from_raw, \
    load_scene, request_for, scene_with_value, solve_scene, write_branch
from analysis import continuation as sc
from analysis import modes as sm
from examples import SCENES
from riser import cli
from verification.references import statics as ref

COLUMN = SCENES / "euler_column.toml"

#: The column of scenes/euler_column.toml: EI (N m^2), L (m), EA (N).
EI, L, EA = 3.4953e5, 10.0, 3.089e8
P_CR = math.pi ** 2 * EI / L ** 2


def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    code = cli.run([str(a) for a in argv], out, err)
    return code, out.getvalue(), err.getvalue()


def _cli_progress(argv, capsys):
    """Run the CLI; (code, stdout, stderr with the progress lines, which go to sys.stderr)."""
    capsys.readouterr()
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _one_line(text: str) -> None:
    assert text.endswith("\n") and text.count("\n") == 1 and "Traceback" not in text, text


def _raw(path=COLUMN):
    return parse_raw(path.read_text(encoding="utf-8"), str(path))


@pytest.fixture(scope="module")
def weightless(tmp_path_factory) -> Path:
    """The Euler column with g = 1e-9 m/s^2: its own weight shifts the critical load by
    w L / 2 = 6e-11 N (1.7e-15 P_cr), so P_cr = pi^2 EI / L^2 is the reference."""
    text = COLUMN.read_text(encoding="utf-8").replace('medium = "air"', 'medium = "air"\ngravity = 1e-9')
    path = tmp_path_factory.mktemp("scene") / "weightless_column.toml"
    path.write_text(text, encoding="utf-8")
    return path


# ----------------------------------------------------------------------------
# key paths
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("text, canonical, value", [
    ("segments[0].EI", "segments[0].EI", 3.4953e5),
    ("segments.tube.EI", "segments[0].EI", 3.4953e5),
    ("segments[tube].EA", "segments[0].EA", 3.089e8),
    ("segments.EI", "segments[0].EI", 3.4953e5),               # one segment: no index needed
    ("ends.top.force.y", "ends.top.force[1]", -36223.0),
    ("ends.top.force[1]", "ends.top.force[1]", -36223.0),
    ("ends.top.vessel_offset.x", "ends.top.vessel_offset[0]", 0.0),   # absent: the default
    ("ends.bottom.moment.z", "ends.bottom.moment[2]", 0.0),
    ("contents.flow_speed", "contents.flow_speed", 0.0),       # absent table: the default
    ("segments[0].EA.start", "segments[0].EA[0]", 3.089e8),    # a uniform value as a taper end
    ("environment.gravity", "environment.gravity", 9.80665),
])
def test_key_paths_resolve_to_the_loaders_names_and_values(text, canonical, value):
    raw = _raw()
    path = resolve_key_path(raw, text, "col.toml")
    assert path.text == canonical
    assert path.value(raw) == pytest.approx(value)


def test_setting_a_value_goes_through_the_loaders_validation():
    raw = _raw()
    offset = resolve_key_path(_raw(SCENES / "steel_catenary_riser.toml"), "ends.top.vessel_offset.x")
    scene = scene_from_raw(offset.with_value(_raw(SCENES / "steel_catenary_riser.toml"), 25.0))
    assert scene.top.position[0] == 1225.0                      # x = 1200 m + the offset
    taper = resolve_key_path(raw, "segments[0].EA[1]")
    assert scene_from_raw(taper.with_value(raw, 2e8)).segments[0].EA.end == 2e8
    ea = resolve_key_path(raw, "segments[0].EA")
    with pytest.raises(SceneError, match=r"segments\[0\]\.EA: expected a positive number \(N\), got -1\.0"):
        scene_from_raw(ea.with_value(raw, -1.0), "col.toml")
    assert raw["segments"][0]["EA"] == 3.089e8                  # with_value copies
    # the API's scene_with_value names the key when given something that is not a number
    with pytest.raises(SceneError, match=r"segments\[0\]\.EA: expected a number \(the key's unit\), got 'big'"):
        scene_with_value(scene_from_raw(raw, str(COLUMN)), "segments[0].EA", "big")


def test_current_speed_scales_the_profile():
    raw = _raw(SCENES / "top_tensioned_sheared_current.toml")
    path = resolve_key_path(raw, "environment.current.speed")
    profile = raw["environment"]["current"]["profile"]
    peak = max(p[1] for p in profile)
    assert path.value(raw) == peak
    scaled = path.with_value(raw, 2 * peak)["environment"]["current"]["profile"]
    assert [p[1] for p in scaled] == pytest.approx([2 * p[1] for p in profile])
    assert [p[0] for p in scaled] == [p[0] for p in profile]


@pytest.mark.parametrize("text, fragment", [
    ("segments[0].EI_zi", "unknown key 'EI_zi' in segments[0]; did you mean \"EI_xi\""),
    ("segments[0].EJ", "unknown key 'EJ' in segments[0]; expected one of: name, length, EA, EI,"),
    ("ends.top.y", "ends.top.y is \"free\"; expected a fixed (numeric) position"),
    ("ends.top.force", "is a vector; expected one component"),
    ("solver.order", "is an integer, not a continuous number"),
    ("segments[3].EI", "no segments table '3'"),
    ("environment.current.speed", "no current profile"),
    ("ends.top.force.q", "no component 'q'"),
    ("ends..x", "an empty part"),
    ("riser.name", "is a string"),
])
def test_bad_key_paths_are_one_line_errors_naming_the_path(text, fragment):
    with pytest.raises(SceneError) as info:
        resolve_key_path(_raw(), text, "col.toml")
    message = str(info.value)
    assert "\n" not in message and message.startswith("col.toml: --continue: key path ")
    assert fragment in message and "expected" in message


# ----------------------------------------------------------------------------
# riser modes --vary takes the same keys
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("scene, key, to", [
    ("euler_column", "segments[0].EI", 3.6e5), ("euler_column", "segments.tube.EI", 3.6e5),
    ("euler_column", "segments[tube].EA", 3.0e8), ("euler_column", "segments[0].EA.start", 3.0e8),
    ("euler_column", "ends.top.force.y", -30000.0), ("euler_column", "ends.top.force[1]", -30000.0),
    ("euler_column", "ends.top.vessel_offset.x", 0.1), ("euler_column", "ends.bottom.moment.z", 1.0),
    ("euler_column", "environment.gravity", 9.0),
    ("cantilever_pipe_conveying_fluid", "contents.flow_speed", 3.0),
    ("top_tensioned_sheared_current", "environment.current.speed", 1.3),
    ("steel_catenary_riser", "ends.top.vessel_offset.x", 10.0),
])
def test_vary_accepts_every_key_continue_accepts(scene, key, to):
    loaded = parse_scene((SCENES / f"{scene}.toml").read_text(), f"{scene}.toml")
    family, start = sc.prepare_continuation(loaded, sc.Request(key, to))     # --continue accepts it
    assert sm.vary_path(loaded, key, start, to).text == family.path.text     # and --vary names the same value


def test_vary_echoes_the_key_as_written():
    """trace_scene's key (the modes table, modes.json and the root-loci plot) as the user wrote it:
    vessel_offset.x, not the canonical vessel_offset[0]."""
    column = parse_scene(COLUMN.read_text(), str(COLUMN))
    trace = sm.trace_scene(column, "ends.top.vessel_offset.x", 0.0, 0.1, steps=2, n_modes=2, degree=16)
    assert trace.key == "ends.top.vessel_offset.x" and trace.unit == "m"


# ----------------------------------------------------------------------------
# the command line
# ----------------------------------------------------------------------------
def test_cli_bad_key_path_exits_2_with_one_line(tmp_path, capsys):
    # through cli.main: the progress lines would go to sys.stderr, so capture that
    code, out, err = _cli_progress(["solve", COLUMN, "--continue", "segments[0].EJ", "--to", "1", "--out",
                                    tmp_path], capsys)
    assert code == 2 and out == ""
    _one_line(err)
    assert err.startswith(f"riser: error: {COLUMN}: --continue: key path 'segments[0].EJ': unknown key")


@pytest.mark.parametrize("argv, fragment", [
    (["--continue", "segments[0].EA", "--to", "-5"], "--to -5 for segments[0].EA: segments[0].EA: expected a positive"),
    (["--continue", "ends.top.force.y"], "--to: missing"),
    (["--to", "3"], "--to: only with --continue KEY"),
    (["--continue", "ends.top.force.y", "--to", "1", "--monitor", "nope"], "--monitor: 'nope'; expected one of"),
    (["--continue", "ends.top.force.y", "--to", "1", "--method", "natural", "--switch-branch"],
     "--switch-branch: needs --method arclength"),
    (["--continue", "ends.top.force.y", "--to", "-36223"], "equal to the start value"),
])
def test_cli_bad_continuation_requests_exit_2_with_one_line(tmp_path, argv, fragment, capsys):
    code, out, err = _cli_progress(["solve", COLUMN, *argv, "--out", tmp_path], capsys)
    assert code == 2 and out == ""
    _one_line(err)
    assert fragment in err


def test_a_model_change_over_the_range_is_refused(tmp_path, capsys):
    # EI -> 0 makes the rod a cable (other unknowns): one line, exit 2
    code, out, err = _cli_progress(["solve", COLUMN, "--continue", "segments[0].EI", "--to", "0", "--out", tmp_path],
                                   capsys)
    assert code == 2
    _one_line(err)
    assert "the model changes over the range" in err


@pytest.fixture(scope="module")
def through_buckling(weightless, tmp_path_factory):
    """The weightless column from 0.58 to 1.3 P_cr, arclength, switching to the buckled branch."""
    out_dir = tmp_path_factory.mktemp("through")
    code, out, err = _cli(["solve", weightless, "--continue", "ends.top.force.y", "--from", "-20000", "--to",
                           "-45000", "--monitor", "lateral_deflection_m", "--switch-branch", "--json",
                           "--out", out_dir])
    return code, json.loads(out), err, out_dir


def test_continuation_finds_the_euler_load_as_a_bifurcation(through_buckling):
    code, summary, err, _ = through_buckling
    assert code == 0, err
    assert summary["success"] and summary["status"] == 0
    bifurcations = [e for e in summary["events"] if e["kind"] == "bifurcation"]
    assert len(bifurcations) == 1
    ev = bifurcations[0]
    assert ev["converged"]
    # Tolerance: the reported bracket width (the detection's own tolerance, here
    # LOCATE_RTOL x 25 kN = 2.5e-5 N at most) plus the discretisation error of the
    # critical load, O((pi h / L)^6) ~ 6e-11 relative for order 6 on h = L/155, bounded
    # by 1e-9 P_cr (measured: 2.6e-12 relative).  Critical loads do not depend on EA in
    # this model (verification/builders/columns.py), so pi^2 EI / L^2 is exact.
    assert abs(-ev["parameter"] - P_CR) <= ev["lam_tol"] + 1e-9 * P_CR
    assert ev["lam_tol"] <= sc.LOCATE_RTOL * 25000.0


def test_the_buckled_branch_is_the_elastica(through_buckling):
    _, summary, _, _ = through_buckling
    last = summary["points"][-1]
    assert last["status"] == "target" and last["parameter"] == -45000.0 and last["branch"] == 1
    # The largest distance from the chord is the mid-span deflection of the symmetric
    # elastica; the model's positions differ from the inextensible elastica's by at
    # most P L / EA (verification/builders/columns.py, module docstring): 1.5e-3 m here.
    expected = ref.elastica_from_load(45000.0 / P_CR).deflection_ratio * L
    assert abs(last["lateral_deflection_m"]) == pytest.approx(expected, abs=45000.0 * L / EA)
    straight = [p for p in summary["points"] if p["branch"] == 0]
    assert max(abs(p["lateral_deflection_m"]) for p in straight) < 1e-9 * L   # straight up to the switch


def test_the_branch_says_where_it_leaves_the_models_validity(through_buckling):
    """Past the switch the elastica bends its 0.1 m tube harder and harder: every point whose outer
    fibre strain kappa D_o/2 passes 1 % carries that warning, and the branch names each kind once,
    at the first such point, in the JSON (and as a WARNING line of the printed summary)."""
    _, summary, _, _ = through_buckling
    bent = [p for p in summary["points"] if any(w.startswith("the bending strain") for w in p["warnings"])]
    assert bent and all(p["branch"] == 1 for p in bent), [p["parameter"] for p in bent]
    [kind] = [w for w in summary["warnings"] if w["warning"].startswith("the bending strain")]
    assert kind["points"] == len(bent) and kind["parameter"] == bent[0]["parameter"]
    # the straight branch below P_cr is within the model: no warning there
    assert all(not p["warnings"] for p in summary["points"] if -p["parameter"] < 0.99 * P_CR)


@pytest.fixture(scope="module")
def past_the_ends_meeting(weightless):
    """The weightless column from 0.58 to 2.5 P_cr, switching at P_cr onto the buckled branch,
    on which the ends meet at ~2.18 P_cr; 8 steps over the range (~30 points, a few seconds)."""
    scene = parse_scene(weightless.read_text(encoding="utf-8"), str(weightless))
    request = sc.Request("ends.top.force.y", -2.5 * P_CR, start=-20000.0, steps=8, monitor="lateral_deflection_m",
                         switch_branch=True)
    return sc.run_continuation(scene, request)


def test_where_the_ends_meet_the_sign_change_is_not_reported_as_a_bifurcation(past_the_ends_meeting, tmp_path):
    """One bifurcation, at P_cr.  Where the ends meet the weightless elastica bifurcates (the
    loop may rotate about the meeting ends), but the mesh is not symmetric end to end, so on
    it the bifurcation is slightly imperfect: the branch folds back just before it, and an
    ordinary step lands across the gap on the branch beyond, with the other sign of det(A) and
    no zero of it on either branch.  That is an unconfirmed sign change, printed and written
    as such, with its reason."""
    branch = past_the_ends_meeting
    assert branch.success, branch.message
    write_branch(branch, tmp_path)
    events = json.loads((tmp_path / "continuation.json").read_text())["events"]
    assert {e["kind"] for e in events} <= {"bifurcation", "unconfirmed sign change"}
    [bif] = [e for e in events if e["kind"] == "bifurcation"]
    assert bif["converged"] and bif["branch"] == 0 and bif["reason"] is None
    assert abs(-bif["parameter"] - P_CR) <= bif["lam_tol"] + 1e-9 * P_CR      # as in the run through buckling
    assert max(bif["checks"].values()) <= 1e-4                               # solvers.continuation.ZERO_FRACTION
    [sign] = [e for e in events if e["kind"] == "unconfirmed sign change"]
    assert sign["branch"] == 1 and sign["reason"] and not sign["converged"]
    # where the inextensible ends meet, to the stretch P L / EA (2.4e-4 relative) and the bracket
    assert -sign["parameter"] / P_CR == pytest.approx(ref.ends_meet_load_ratio(), rel=1e-3)
    text = format_branch(branch)
    assert text.count("bifurcation at ends.top.force.y") == 1
    assert "unconfirmed sign change at ends.top.force.y" in text and "not confirmed as a bifurcation: " in text


def test_every_point_of_the_branch_meets_the_tolerance(past_the_ends_meeting):
    """The mesh is adapted where a point's estimate exceeds tol itself (not a multiple), so every
    recorded point -- the start and the point after the branch switch included -- is within it."""
    branch = past_the_ends_meeting
    tol = 1e-8                                                               # the scene's solver.tol
    assert len({p.n_nodes for p in branch.points}) > 1                       # the run did remesh
    assert [p.status for p in branch.points].count("switched") == 1
    assert max(p.error_estimate for p in branch.points) <= tol
    assert branch.tol == tol and branch.points_above_tol == 0
    summary = branch.summary()
    assert summary["tol"] == tol and summary["points_above_tol"] == 0 and summary["max_error_estimate"] <= tol
    assert f"(tol {tol:g}; 0 points above tol)" in format_branch(branch)


@pytest.mark.parametrize("key", ["ends.top.force.y", "ends.top.force[1]"])
def test_continuation_writes_csv_png_json_and_prints_progress(weightless, tmp_path, capsys, monkeypatch, key):
    """The key is echoed as written -- progress, summary, CSV header, JSON, plot labels -- with
    the canonical form beside it in the JSON: force.y stays .y, force[1] stays [1]."""
    from matplotlib.figure import Figure

    labels, save = [], Figure.savefig

    def keep_labels(fig, *args, **kwargs):
        """The axes' labels and titles of every figure saved, then the figure saved."""
        labels.append([t for ax in fig.axes for t in (ax.get_xlabel(), ax.get_title())])
        return save(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep_labels)
    code, out, err = _cli_progress(["solve", weightless, "--continue", key, "--from", "-30000", "--to",
                                    "-32000", "--steps", "4", "--out", tmp_path], capsys)
    assert code == 0, err
    assert "done: reached the end value -32000" in out and "no folds or bifurcations detected" in out
    assert f"continuation in {key} N from -30000 to -32000" in out
    steps = [line for line in err.splitlines() if "] step " in line]
    assert len(steps) >= 5                                  # the start and >= 4 steps
    assert f"{key} = -30000" in steps[0] and "Newton iterations" in steps[0] and "top_T_N" in steps[0]
    rows = (tmp_path / "continuation.csv").read_text().splitlines()
    assert rows[0].startswith(f"step,branch,status,{key} (N),newton_iterations")
    assert len(rows) == len(steps) + 1
    assert (tmp_path / "continuation.png").stat().st_size > 1000
    assert f"{key} [N]" in labels[-1] and f"shapes along the branch ({key})" in labels[-1]
    data = json.loads((tmp_path / "continuation.json").read_text())
    assert data["parameter"] == key and data["parameter_canonical"] == "ends.top.force[1]"
    # the straight column: T = F_y at both ends (no weight), to Newton's tolerance
    assert data["points"][-1]["top_T_N"] == pytest.approx(-32000.0, rel=1e-9)


def test_a_key_named_by_its_components_name_is_echoed_so(tmp_path, capsys):
    """vessel_offset's components are (x, z): canonically .z is [1], which reads as y.  The
    messages keep .z (here: a range over which the planar column turns 3-D, lifted)."""
    code, out, err = _cli_progress(["solve", COLUMN, "--continue", "ends.top.vessel_offset.z", "--to", "0.5",
                                    "--out", tmp_path], capsys)
    assert "continuation in ends.top.vessel_offset.z m from 0 to 0.5" in out
    assert "the 3-D model at every value" in out
    assert "[1]" not in out and "[1]" not in err


def test_a_continuation_out_of_the_plane_lifts_the_planar_start_to_3d(tmp_path):
    """The SCR's hang-off moved from z = 0 (planar) to 30 m (3-D): one branch in the 3-D model, whose
    end tensions at both values are the direct solves' (the planar model's at z = 0)."""
    scene = load_scene(SCENES / "steel_catenary_riser.toml")
    branch = sc.run_continuation(scene, request_for(scene, "ends.top.z", 30.0))
    assert branch.success and branch.lifted and not branch.planar, branch.message
    assert branch.summary()["lifted"] is True
    for point in (branch.points[0], branch.points[-1]):
        direct = solve_scene(scene_with_value(scene, "ends.top.z", point.parameter))
        # both at the scene's tol 1e-6 on their own meshes: equal to the collocation's accuracy
        assert point.outputs["top_T_N"] == pytest.approx(direct.summary["ends"]["top"]["T_N"], rel=1e-6), \
            (point.parameter, direct.setup.variant)
    assert branch.points[-1].parameter == 30.0
    assert branch.points[-1].outputs["top_z_m"] == pytest.approx(30.0, abs=1e-9)


def test_a_failing_step_exits_1_with_the_step_residual_and_reason(tmp_path, capsys):
    # From the buckled column (1.05 P_cr) down in load with the natural method: the
    # branch ends at the bifurcation (a fold in the load), which the natural method
    # cannot pass; the run stops there and keeps what it computed.
    code, out, err = _cli_progress(["solve", COLUMN, "--continue", "ends.top.force.y", "--to", "-20000",
                                    "--method", "natural", "--monitor", "lateral_deflection_m", "--out", tmp_path],
                                   capsys)
    assert code == 1
    assert "STOPPED: a step failed: step " in out and "relative residual" in out
    assert "a fold: the natural method cannot pass it" in out
    failed = [line for line in err.splitlines() if "failed at ends.top.force.y" in line]
    assert len(failed) == 1 and "relative residual" in failed[0]
    data = json.loads((tmp_path / "continuation.json").read_text())
    assert data["failure"]["step"] >= 2 and math.isfinite(data["failure"]["residual"])
    # it stopped at the fold: within 0.1 % of the (weight-shifted) critical end load
    assert abs(data["failure"]["parameter"] + (P_CR - 0.5 * 11.71 * 9.80665 * L)) < 1e-3 * P_CR
    assert len((tmp_path / "continuation.csv").read_text().splitlines()) == data["n_points"] + 1 >= 3


def test_the_scene_table_runs_the_continuation(tmp_path):
    scene = parse_scene((SCENES / "euler_column_buckling.toml").read_text(), "b.toml")
    request = sc.request_for(scene)
    # the key as the table writes it (the outputs echo it), not the canonical ends.top.force[1]
    assert request == sc.Request("ends.top.force.y", -45000.0, None, 20, "arclength", "lateral_deflection_m", True)
    # the command line overrides the table
    assert sc.request_for(scene, steps=3, method="natural", switch_branch=False).method == "natural"
    # the same key spelled otherwise on the command line is the table's key: its settings, the user's spelling
    other = sc.request_for(scene, "ends.top.force[1]")
    assert other == dataclasses.replace(request, parameter="ends.top.force[1]")


def test_a_bad_parameter_in_the_scene_table_names_the_table_key():
    text = (SCENES / "euler_column_buckling.toml").read_text().replace('"ends.top.force.y"', '"ends.top.forse.y"')
    with pytest.raises(SceneError) as info:
        parse_scene(text, "b.toml")
    assert str(info.value).startswith("b.toml: continuation.parameter: key path 'ends.top.forse.y': unknown key")


def test_merged_features_keep_the_terms_either_end_needs():
    from derivation.features import Features

    a = Features(planar=True, internal_flow=False, rotary_inertia=False, varying_rigidity=False, loads=("general",))
    b = Features(planar=True, internal_flow=True, rotary_inertia=False, varying_rigidity=False,
                 loads=("strip", "seabed"))
    m = sc.merged_features(a.normalised(), b.normalised())
    assert m.internal_flow and set(m.loads) == {"strip", "seabed"}
    assert sc.merged_features(a.normalised(), Features(planar=False).normalised()) is None


# ----------------------------------------------------------------------------
# a branch point is the scene solved at that value
# ----------------------------------------------------------------------------
def _direct(raw, label, path_text, value):
    path = resolve_key_path(raw, path_text, label)
    solution = solve_scene(scene_from_raw(path.with_value(raw, value), label))
    assert solution.result.success, solution.summary["message"]
    return sc.step_outputs(solution.setup, solution.result.sol, 401)[0]


def test_the_end_of_the_buckled_branch_is_the_scene_solved_there():
    raw = _raw()
    branch = sc.run_continuation(scene_from_raw(raw, str(COLUMN)),
                                 sc.Request("ends.top.force.y", -40000.0, steps=4, monitor="lateral_deflection_m"))
    assert branch.success, branch.message
    end = branch.points[-1].outputs
    # the direct solve needs a guess near the buckled shape (~3.1 m): from the scene's
    # 2 m bow Newton falls onto the straight, unstable solution at this load
    raw_bowed = {**raw, "solver": {**raw["solver"], "guess_bow": 3.0}}
    direct = _direct(raw_bowed, str(COLUMN), "ends.top.force.y", -40000.0)
    # both solve the same collocation problem to tol 1e-8 (scene): outputs agree to ~1e-8 of their scale
    assert end["lateral_deflection_m"] == pytest.approx(direct["lateral_deflection_m"], rel=1e-6)
    assert end["max_bending_moment_Nm"] == pytest.approx(direct["max_bending_moment_Nm"], rel=1e-6)


def test_continuation_in_the_current_refreshes_the_shape_dependent_loads():
    path = SCENES / "top_tensioned_sheared_current.toml"
    raw = _raw(path)
    branch = sc.run_continuation(scene_from_raw(raw, str(path)),
                                 sc.Request("environment.current.speed", 1.3, steps=2, monitor="lateral_deflection_m"))
    assert branch.success, branch.message
    end = branch.points[-1].outputs
    direct = _direct(raw, str(path), "environment.current.speed", 1.3)
    # The current is read at the shape's elevations and refreshed until it changes by
    # less than CURRENT_RTOL = 1e-4 of its peak (analysis.setup), in the direct
    # solve and at every branch point: the drag, quadratic in the speed, may then
    # differ by ~2e-4, and so may the deflection; 1e-3 bounds it with margin.
    assert end["lateral_deflection_m"] == pytest.approx(direct["lateral_deflection_m"], rel=1e-3)
    assert end["top_T_N"] == pytest.approx(direct["top_T_N"], rel=1e-3)
    assert end["lateral_deflection_m"] > 1.2 * branch.points[0].outputs["lateral_deflection_m"]


def test_a_start_that_does_not_solve_exits_1_and_says_so(tmp_path):
    text = (SCENES / "steel_catenary_riser.toml").read_text().replace("order = 6", "order = 6\nmax_nodes = 25")
    scene_file = tmp_path / "limited.toml"
    scene_file.write_text(text)
    code, out, err = _cli(["solve", scene_file, "--continue", "ends.top.vessel_offset.x", "--to", "10",
                           "--out", tmp_path / "out"])
    assert code == 1
    assert "STOPPED: the start did not solve: mesh limit" in out and "scaled residual" in out
    assert json.loads((tmp_path / "out" / "continuation.json").read_text())["n_points"] == 0


@pytest.mark.parametrize("method", ["arclength", "natural"])
def test_a_continuation_that_moves_the_touchdown_takes_the_steps_asked(method):
    """The lazy wave's module coverage 0.3 -> 0.31 moves its touchdown ~40 m (0.4 m per 1e-4 of
    coverage) through the graded mesh of its contact boundary layer.  Measured in a mean over the
    points (most of them in that layer) the branch crawled: ~110 points for the 20 steps asked
    (arclength; 220 steps reached 0.32 of 0.36).  Weighted by each point's share of the riser it
    takes about the steps asked; 2x that bounds the step halvings a remesh may cost."""
    path = SCENES / "lazy_wave.toml"
    raw = _raw(path)
    steps = 20
    branch = sc.run_continuation(scene_from_raw(raw, str(path)),
                                 sc.Request("segments[1].buoyancy.coverage", 0.31, steps=steps, method=method,
                                            monitor="touchdown_s_m"))
    assert branch.success, branch.message
    assert len(branch.points) <= 2 * steps + 1, len(branch.points)
    end, start = branch.points[-1].outputs, branch.points[0].outputs
    direct = _direct(raw, str(path), "segments[1].buoyancy.coverage", 0.31)
    assert start["touchdown_s_m"] - end["touchdown_s_m"] > 20.0       # the touchdown did move
    # both are the same scene solved to the collocation tolerance 1e-6 of the state scales
    assert end["touchdown_s_m"] == pytest.approx(direct["touchdown_s_m"], rel=1e-5)
    assert end["top_T_N"] == pytest.approx(direct["top_T_N"], rel=1e-5)


def test_the_continuation_metric_weights_each_point_by_its_share_of_the_riser():
    from solvers.collocation import Discretization

    solution = solve_scene(scene_from_raw(_raw(), str(COLUMN)))
    disc = Discretization(solution.setup.problem, [0.0, 1.0, 4.0, 10.0], order=6)
    state_scale = np.arange(1.0, disc.n_states + 1.0)
    scale = sc.point_scales(state_scale, disc).reshape(disc.n_points, disc.n_states)
    weights = (state_scale[None, :] / scale) ** 2                           # q_p / mean q, every state alike
    assert np.allclose(weights, weights[:, :1])
    q = weights[:, 0] * (10.0 / disc.n_points)                                # back to metres
    assert q.sum() == pytest.approx(10.0)                                     # the cells cover the riser once
    assert q[0] == pytest.approx(1.0 / 12.0)                                  # Lobatto end weight 1/12 x h = 1 m
    assert q[1] == pytest.approx(5.0 / 12.0)
    assert q[3] == pytest.approx(1.0 / 12.0 + 3.0 / 12.0)                    # a node: both intervals' ends


def test_cli_no_plot_leaves_out_the_continuation_plot(tmp_path, capsys):
    """``--no-plot`` with ``--continue`` writes the branch's CSV and JSON but no continuation.png (two
    natural steps of the Euler column below its critical load)."""
    code, out, err = _cli_progress(["solve", COLUMN, "--continue", "ends.top.force.y", "--from", "-20000", "--to",
                                    "-21000", "--steps", "2", "--method", "natural", "--no-plot", "--out", tmp_path],
                                   capsys)
    assert code == 0, err
    assert (tmp_path / "continuation.csv").is_file() and (tmp_path / "continuation.json").is_file()
    assert not (tmp_path / "continuation.png").exists()
    assert "continuation.png" not in out


def test_a_branch_out_of_steps_says_where_it_stopped_and_what_reaches_further():
    """The steel catenary's hang-off pulled 500 m towards the anchor in one requested step: the
    budget is 10 x 1 + 20 = 30 steps, and each moves the hang-off ~1.9 m (the tangent's turn, the
    touchdown's boundary layer moving along the riser), so the run stops short of 700 m.  The
    message says where, how long the steps were against the 500 m asked, and how to go further."""
    scene = parse_scene((SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8"), "scr.toml")
    branch = sc.run_continuation(scene, sc.Request("ends.top.x", 700.0, steps=1))
    assert branch.status == sc.BranchStatus.STEP_BUDGET, branch.message
    last = branch.points[-1].parameter
    assert 700.0 < last < 1200.0
    assert f"at ends.top.x = {last:.6g}: {len(branch.points) - 1} steps of " in branch.message
    assert "on average against 500 asked" in branch.message and "--steps" in branch.message and "\n" not in branch.message
    assert "farther than the riser is long" not in branch.message       # 700 m is within reach


def test_a_branch_out_of_steps_towards_ends_out_of_reach_says_so():
    """The hang-off pushed out to x = 1700 m, 980 m up: its ends would be 1962 m apart, beside the 1800 m
    riser (9 % of stretch, beyond the small-strain model): the out-of-steps message says so."""
    scene = parse_scene((SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8"), "scr.toml")
    branch = sc.run_continuation(scene, sc.Request("ends.top.x", 1700.0, steps=1))
    assert branch.status == sc.BranchStatus.STEP_BUDGET, branch.message
    assert "at ends.top.x = 1700, the ends are held 1962.24 m apart" in branch.message, branch.message


def test_a_start_that_does_not_solve_says_why_it_may_have_no_equilibrium():
    """The TTR with its vessel offset typed 1300 m, followed in its tensioner force: the start fails,
    and the branch's failure carries the start's warnings (the ends out of reach), printed and in the
    JSON, as ``riser solve`` gives them for the single solve."""
    text = (SCENES / "top_tensioned_sheared_current.toml").read_text(encoding="utf-8")
    assert "vessel_offset = [15.0, 5.0]" in text
    scene = parse_scene(text.replace("vessel_offset = [15.0, 5.0]", "vessel_offset = [1300.0, 5.0]"), "far.toml")
    branch = sc.run_continuation(scene, sc.Request("ends.top.force.y", 2.0e6, steps=2))
    assert branch.status == sc.BranchStatus.START_FAILED
    [why] = [w for w in branch.failure["warnings"] if "apart horizontally" in w]
    assert f"  WARNING (the start): {why}" in format_branch(branch).splitlines()
    assert branch.summary()["failure"]["warnings"] == branch.failure["warnings"]


CANTILEVER_COLUMN = """\
riser = { name = "cantilever_column" }
segments = [{ length = 10.0, EA = 1.0e12, EI = 1.0e5, outer_diameter = 0.1, mass_per_length = 1.0e-6 }]
environment = { medium = "air", gravity = 1e-9 }
solver = { tol = 1e-8 }

[ends]
bottom = { x = 0.0, y = 0.0, z = 0.0, orientation = "clamped", phi_deg = 90.0 }
top = { x = "free", y = "free", z = 0.0, orientation = "pinned", force = [0.0, -1233.7005501361698, 0.0] }
"""


def test_the_clamped_free_columns_euler_load_is_located_and_confirmed(tmp_path):
    """A column clamped at its base and free at the top, from P_cr / 2 to 1.6 P_cr,
    P_cr = pi^2 EI / (4 L^2) (Timoshenko & Gere, 2.7).  One trial point of the location lay
    within 1e-9 P_cr of the bifurcation, where the predictor was already a solution to
    round-off; the corrector judged the hyperplane's residual against the step's length, not
    the point's size, took a Newton step from round-off through the nearly singular bordered
    matrix and wandered: the event was an unconfirmed sign change ("the corrector did not
    converge at a trial point").  The end value is the one that gave that trial point."""
    path = tmp_path / "cantilever_column.toml"
    path.write_text(CANTILEVER_COLUMN, encoding="utf-8")
    code, out, err = _cli(["solve", path, "--continue", "ends.top.force.y", "--to", "-3947.8417604357437",
                           "--steps", "20", "--json", "--no-plot", "--out", tmp_path / "out"])
    assert code == 0, err
    events = json.loads(out)["events"]
    assert [e["kind"] for e in events] == ["bifurcation"], events
    p_cr = math.pi ** 2 * 1.0e5 / (4 * 10.0 ** 2)
    # Tolerance: the bracket plus 1e-9 P_cr for the discretisation, as for the pinned column
    # above (measured: 5.4e-12 relative); the weight (g = 1e-9) moves the load by 3e-15 N.
    assert abs(-events[0]["parameter"] - p_cr) <= events[0]["lam_tol"] + 1e-9 * p_cr


@pytest.mark.parametrize("method", ["arclength", "natural"])
def test_a_value_continued_from_the_edge_of_its_range_has_its_derivative_into_the_range(method):
    """contents.density from 0 (an empty riser filled): the scene at -1e-6 kg/m^3 is invalid, so the
    central difference of F in the density was NaN and the bordered matrix singular (a traceback).  The
    branch reaches 800 kg/m^3 with the bottom tension of the scene solved there."""
    from examples import SMALL

    text = SMALL.format(top_y=80.0, top_extra="")
    scene = parse_scene(text, "small.toml")
    branch = sc.run_continuation(scene, sc.Request("contents.density", 800.0, start=0.0, steps=2, method=method))
    assert branch.success, branch.message
    direct = solve_scene(parse_scene(text + "\n[contents]\ndensity = 800.0\n", "full.toml"))
    # both at the solver's tolerance 1e-6 of the tension's scale
    assert branch.points[-1].outputs["bottom_T_N"] == pytest.approx(direct.summary["ends"]["bottom"]["T_N"], rel=1e-6)


def test_an_overpressure_growing_from_nothing_takes_the_steps_asked_and_buckles_the_sliding_pipe(weightless):
    """The weightless column free to slide at its top on a wall-force end (force_on = "wall", no
    force): T = -p A_i, so the pipe buckles when p A_i reaches P_cr (internal pressure acts as a
    compression of the effective tension), p_cr = P_cr / (pi 0.09^2 / 4) = 5.4226 MPa.  From p = 0
    the start's forces (T ~ 0) measured the steps: 803 Pa each, 180 steps reached 0.145 MPa of the
    8 MPa asked.  Floored by the change the start's rate predicts over the range, the 16 steps asked
    take about 16 (2x bounds the halvings around the bifurcation)."""
    text = weightless.read_text(encoding="utf-8")
    old = 'force = [0.0, -36223.0, 0.0]'
    assert old in text and "[contents]" not in text
    scene = parse_scene(text.replace(old, 'force_on = "wall"').replace("[environment]", "[contents]\noverpressure = 0.0\n\n[environment]"),
                        "sliding_pipe.toml")
    steps = 16
    branch = sc.run_continuation(scene, sc.Request("contents.overpressure", 8.0e6, steps=steps,
                                                   monitor="lateral_deflection_m"))
    assert branch.success, branch.message
    assert len(branch.points) <= 2 * steps + 1, len(branch.points)
    bifurcations = [e for e in branch.events if e["kind"] == "bifurcation"]
    assert len(bifurcations) == 1, branch.events
    p_cr = P_CR / (math.pi * 0.09 ** 2 / 4.0)
    # Tolerance: the located bracket plus the critical load's discretisation error, bounded by 1e-9
    # relative as for the column in ends.top.force.y (the same mesh and order; g = 1e-9 adds 2e-15)
    assert abs(bifurcations[0]["parameter"] - p_cr) <= bifurcations[0]["lam_tol"] + 1e-9 * p_cr
