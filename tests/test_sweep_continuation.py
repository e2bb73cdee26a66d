"""Neighbour continuation in sweeps: the chains, the same table with and without it, on any cluster.

The sweeps are 2 x 3 statics of the steel catenary with a current added (about
0.1 s a case once the model is loaded), the chains along the current speed.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from analysis import load_sweep, run_sweep, sweep_summary, sweep_table
from analysis.setup import CURRENT_RTOL
from analysis.statics import solve_scene
from analysis.sweep_file import case_scene
from examples import SCENES
from sweep_files import computed, scr_sweep, write

#: The scene's collocation tolerance (steel_catenary_riser.toml, [solver] tol): each solution's
#: estimated global error is below it, relative to each state's largest magnitude.
TOL = 1e-6


def sweep_text(speeds="[0.0, 0.5, 1.0]", extra="") -> str:
    """2 x len(speeds) cases, with the tension and curvature at s = 900 m and at the touchdown."""
    return scr_sweep('["top_T_N", "touchdown_s_m", "max_bending_moment_Nm", "top_from_vertical_deg"]',
                     "[1180.0, 1220.0]", speeds, 'point_outputs = ["T", "curvature"]\n' + extra,
                     '\n[points]\nsag = 900.0\ntouchdown = "touchdown"\n')


def assert_same_to_tolerance(a: pd.DataFrame, b: pd.DataFrame, columns) -> None:
    """Every output within RTOL of the column's largest magnitude.

    RTOL = 10 TOL: two solutions each within TOL of the exact one (the solver's error
    estimate, relative to each state's scale) differ by up to 2 TOL; the margin is for the
    estimate being an estimate at the mesh points (curvature and bending moment are
    derivatives of the states, their extremes lie between mesh points) and for the current
    refreshed from the shape settling only to CURRENT_RTOL of its speed, a lag that each
    start leaves a little differently.  Measured on these cases: at most 2e-6."""
    rtol = 10 * TOL
    assert CURRENT_RTOL <= 1e-4            # the margin above assumes the refresh settles this tightly
    for name in columns:
        x, y = a[name].to_numpy(), b[name].to_numpy()
        scale = np.nanmax(np.abs(x))
        np.testing.assert_array_equal(np.isnan(x), np.isnan(y))
        assert np.nanmax(np.abs(x - y)) <= rtol * scale, (name, np.nanmax(np.abs(x - y)) / scale)


def from_neighbour(tmp_path, scene_name: str, neighbour: float, case: float):
    """The scene ``scene_name`` with the hang-off ``ends.top.x`` at ``case`` (m), solved from its
    solution with the hang-off at ``neighbour`` and from scratch: (continued, scratch, stages), the
    stages the continued solve reported, (stage, info) each."""
    sweep = load_sweep(write(tmp_path, f'''base = "{SCENES / scene_name}"
[[vary]]
key = "ends.top.x"
values = [{neighbour!r}, {case!r}]
'''))
    paths = tuple(v.path for v in sweep.vary)
    before = solve_scene(case_scene(sweep.base.raw, sweep.base.path, paths, (neighbour,)))
    scene = case_scene(sweep.base.raw, sweep.base.path, paths, (case,))
    stages = []
    continued = solve_scene(scene, start=before, progress=lambda stage, info: stages.append((stage, info)))
    return continued, solve_scene(scene), stages


def test_a_neighbour_newton_does_not_solve_from_is_left_on_its_own_mesh(tmp_path):
    """The steel catenary with the hang-off at 1200 m from its neighbour at 1000 m (a coarse sweep):
    Newton fails from there, and the solve goes on from the scene's guess after that one mesh.  It
    retried on meshes refined twice, thrice and four times over (145 to 1153 nodes: 4 s, against
    0.07 s from the guess), as if the neighbour's adapted mesh were a coarse first one."""
    continued, scratch, reported = from_neighbour(tmp_path, "steel_catenary_riser.toml", 1000.0, 1200.0)
    stages = [stage for stage, _ in reported]
    first = stages.index("neighbour")
    assert stages[:first].count("mesh") == 1 and stages[first + 1:].count("neighbour") == 0
    assert continued.result.success and scratch.result.success
    # after the neighbour's failure the solve is the one from the scene's guess: the same, exactly
    np.testing.assert_array_equal(continued.result.mesh, scratch.result.mesh)
    assert continued.summary["ends"] == scratch.summary["ends"]


def test_the_chains_follow_the_fastest_key_and_depend_on_the_file_only(tmp_path):
    grid = load_sweep(write(tmp_path, sweep_text("[0.0, 0.25, 0.5, 0.75, 1.0]", "chain = 3")))
    # runs of 5 along the speed, each cut into ceil(5 / 3) = 2 chains of nearly equal length
    assert grid.chains() == [[0, 1, 2], [3, 4], [5, 6, 7], [8, 9]]
    zipped = load_sweep(write(tmp_path, sweep_text("[0.0, 1.0]", "combine = \"zip\"")))
    assert zipped.chains() == [[0, 1]]
    off = load_sweep(write(tmp_path, sweep_text(extra="continuation = false")))
    assert off.chains() == [[i] for i in range(6)]


def test_a_scene_started_from_its_neighbour_is_the_same_solution_in_fewer_iterations(tmp_path):
    """The lazy wave with the hang-off at 1620 m, from scratch and from its neighbour at 1590 m
    (a step of the example sweep's).

    From the scene's guess Newton needs over a hundred iterations on the adapted meshes
    (measured: 118); from the neighbour about ten."""
    continued, scratch, stages = from_neighbour(tmp_path, "lazy_wave.toml", 1590.0, 1620.0)
    scene = continued.setup.scene
    assert [info["status"] for stage, info in stages if stage == "neighbour"] == [0]   # solved from the neighbour
    assert continued.summary["newton_iterations"] < scratch.summary["newton_iterations"]
    s = np.linspace(0.0, scene.length, 37)
    for name in ("T", "x", "y", "curvature"):
        a, b = continued.at(s)[name], scratch.at(s)[name]
        # 10 TOL of the largest magnitude: see assert_same_to_tolerance (the lazy wave's tol is also 1e-6)
        assert np.max(np.abs(a - b)) <= 10 * TOL * np.max(np.abs(b)), name


def test_continuation_on_and_off_give_the_same_table_to_the_tolerance(tmp_path):
    on = load_sweep(write(tmp_path, sweep_text(), "on.toml"))
    off = load_sweep(write(tmp_path, sweep_text(extra="continuation = false"), "off.toml"))
    assert on.continuation and not off.continuation
    run_on, run_off = run_sweep(on, tmp_path / "on", serial=True), run_sweep(off, tmp_path / "off", serial=True)
    assert [(s["continuation"], s["chains"]) for s in (sweep_summary(run_on, []), sweep_summary(run_off, []))] \
        == [(True, 2), (False, 6)]
    a, b = sweep_table(run_on), sweep_table(run_off)
    assert list(a["status"]) == ["ok"] * 6 and list(b["status"]) == ["ok"] * 6
    assert_same_to_tolerance(a, b, on.columns)


def test_continuation_gives_identical_tables_serial_locally_and_on_a_test_cluster(tmp_path):
    """Exactly the same: the chains, and which case starts from which, are fixed by the file."""
    from distributed import LocalCluster

    sweep = load_sweep(write(tmp_path, sweep_text()))
    serial = computed(sweep_table(run_sweep(sweep, tmp_path / "serial", serial=True)))
    local = run_sweep(sweep, tmp_path / "local", workers=2)
    assert local.where.startswith("LocalCluster") and local.computed == 6
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(sweep, tmp_path / "remote", scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(computed(sweep_table(local)), serial, check_exact=True)
    pd.testing.assert_frame_equal(computed(sweep_table(remote)), serial, check_exact=True)


def test_a_resumed_chain_solves_only_its_missing_cases(tmp_path):
    whole = load_sweep(write(tmp_path, sweep_text()))
    fresh = sweep_table(run_sweep(whole, tmp_path / "fresh", serial=True))
    part = load_sweep(write(tmp_path, sweep_text("[0.0, 0.5]"), "part.toml"))
    assert run_sweep(part, tmp_path / "out", serial=True).computed == 4
    again = run_sweep(whole, tmp_path / "out", serial=True)
    assert (again.computed, again.counts()["ok"]) == (2, 6)
    # each chain's missing case started from the scene's guess, in the fresh run from its neighbour
    assert_same_to_tolerance(sweep_table(again), fresh, whole.columns)


def test_a_failed_case_does_not_stop_its_chain(tmp_path):
    """The chain runs along EA (the last key): its invalid middle case is a row, and the chain goes
    on (the third case starts from the first, the last that solved)."""
    text = scr_sweep('["top_T_N"]', "[1180.0]", "[0.0, 1.0]", vary_extra='''
[[vary]]
key = "segments[0].EA"
values = [3.381e9, -1.0, 3.0e9]
''')
    run = run_sweep(load_sweep(write(tmp_path, text)), tmp_path / "o", serial=True)
    assert [r["status"] for r in run.rows] == ["ok", "invalid", "ok"] * 2
