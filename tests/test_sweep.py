"""Load-case sweeps: the sweep file, the engine on Dask and serially, the cache, failed cases, ``riser sweep``.

The sweeps are 2 x 2 statics of the steel catenary with a current added
(about 0.15 s a case once the model is loaded); the runs on a Dask cluster
start two worker processes (a few seconds each, to import the analysis).
"""
from __future__ import annotations

import io
import re

import pandas as pd
import pytest

from analysis import SceneError, format_sweep, load_sweep, run_sweep, sweep_table, write_sweep
from analysis import continuation, statics
from analysis.modes import vary_path
from analysis.reader import load_scene
from examples import SCENES
from sweep_files import computed, scr_sweep, write
from riser import cli

SCR = SCENES / "steel_catenary_riser.toml"


def sweep_text(x_values="[1180.0, 1220.0]", speed_values="[0.0, 1.0]", extra="", vary_extra="") -> str:
    return scr_sweep('["top_T_N", "touchdown_s_m"]', x_values, speed_values, extra, vary_extra)


def test_cases_of_a_grid_and_a_zip(tmp_path):
    grid = load_sweep(write(tmp_path, sweep_text("[1180.0, 1200.0, 1220.0]")))
    assert grid.cases() == [(x, v) for x in (1180.0, 1200.0, 1220.0) for v in (0.0, 1.0)]
    zipped = load_sweep(write(tmp_path, sweep_text(extra='combine = "zip"')))
    assert zipped.cases() == [(1180.0, 0.0), (1220.0, 1.0)]
    ranged = load_sweep(write(tmp_path, sweep_text("{ start = 1.0, stop = 100.0, num = 3, spacing = \"log\" }")
                              .replace("values = {", "range = {", 1)))
    assert [c[0] for c in ranged.cases()[::2]] == pytest.approx([1.0, 10.0, 100.0], rel=1e-12)  # geomspace rounding


def test_serial_and_dask_clusters_give_the_same_table(tmp_path):
    """Serial, the default LocalCluster (worker processes) and a test-made 2-worker cluster: one table.

    Compared exactly: each case is solved from its own inputs by the same code, so any
    difference would mean that a row depends on where or in which order it ran."""
    from distributed import Client, LocalCluster

    sweep = load_sweep(write(tmp_path, sweep_text()))
    serial = run_sweep(sweep, tmp_path / "serial", serial=True)
    assert serial.counts()["ok"] == 4 and serial.computed == 4
    local = run_sweep(sweep, tmp_path / "local", workers=2)
    assert local.where.startswith("LocalCluster") and local.computed == 4
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(sweep, tmp_path / "client", scheduler=cluster.scheduler_address)   # as --scheduler does
        assert remote.where == cluster.scheduler_address
        with Client(cluster) as client:        # a client of the caller's: used as it is, every case now cached
            assert run_sweep(sweep, tmp_path / "client", client=client).computed == 0
    reference = computed(sweep_table(serial))
    pd.testing.assert_frame_equal(computed(sweep_table(local)), reference, check_exact=True)
    pd.testing.assert_frame_equal(computed(sweep_table(remote)), reference, check_exact=True)
    assert set(sweep_table(remote)["worker"]) <= {"0", "1"}


def test_a_stopped_sweep_computes_only_the_remaining_cases(tmp_path):
    out = tmp_path / "out"
    first = run_sweep(load_sweep(write(tmp_path, sweep_text("[1180.0]"))), out, serial=True)
    assert first.computed == 2
    whole = load_sweep(write(tmp_path, sweep_text("[1180.0, 1220.0]")))
    again = run_sweep(whole, out, serial=True)
    assert again.computed == 2 and len(again.rows) == 4
    fresh = run_sweep(whole, tmp_path / "fresh", serial=True)
    pd.testing.assert_frame_equal(computed(sweep_table(again)), computed(sweep_table(fresh)), check_exact=True)
    assert run_sweep(whole, out, serial=True).computed == 0


def test_a_changed_base_scene_is_computed_again(tmp_path):
    out = tmp_path / "out"
    run_sweep(load_sweep(write(tmp_path, sweep_text("[1180.0]"))), out, serial=True)
    other = sweep_text("[1180.0]").replace("[[0.0, 1.0], [1000.0, 0.2]]", "[[0.0, 1.0], [1000.0, 0.5]]")
    assert run_sweep(load_sweep(write(tmp_path, other)), out, serial=True).computed == 2


def test_failing_cases_are_rows_and_the_sweep_completes(tmp_path, monkeypatch):
    text = sweep_text("[1180.0]", "[0.0]", vary_extra='\n[[vary]]\nkey = "segments[0].EA"\nvalues = [3.381e9, -1.0]\n')
    sweep = load_sweep(write(tmp_path, text))
    run = run_sweep(sweep, tmp_path / "out", serial=True)
    table = sweep_table(run)
    assert list(table["status"]) == ["ok", "invalid"]
    assert "segments[0].EA" in table["reason"][1] and "\n" not in table["reason"][1]
    assert pd.isna(table["top_T_N"][1])
    again = run_sweep(sweep, tmp_path / "out", serial=True)      # the failed row comes from the cache as it was
    assert again.computed == 0
    pd.testing.assert_frame_equal(computed(sweep_table(again)), computed(table), check_exact=True)

    def raises(*args, **kwargs):
        raise RuntimeError("a solver that raises")

    monkeypatch.setattr(statics, "solve_scene", raises)
    broken = run_sweep(sweep, tmp_path / "broken", serial=True)
    assert [r["status"] for r in broken.rows] == ["error", "invalid"]
    assert broken.rows[0]["reason"] == "RuntimeError: a solver that raises"


def test_the_files_load_with_pandas(tmp_path):
    run = run_sweep(load_sweep(write(tmp_path, sweep_text())), tmp_path / "out", serial=True)
    written = write_sweep(run, tmp_path / "out")
    names = {p.name for p in written}
    assert {"sweep.parquet", "sweep.csv", "sweep.html", "sweep_top_T_N.png", "sweep_touchdown_s_m.png"} <= names
    parquet = pd.read_parquet(tmp_path / "out" / "sweep.parquet")
    csv = pd.read_csv(tmp_path / "out" / "sweep.csv")
    assert list(parquet.columns[:5]) == ["case", "ends.top.x", "environment.current.speed", "top_T_N",
                                         "touchdown_s_m"]
    numbers = list(parquet.columns[:5])
    # the CSV holds each float's shortest round-trip repr: the same numbers, exactly
    pd.testing.assert_frame_equal(csv[numbers], parquet[numbers], check_exact=True)
    assert "<table" in (tmp_path / "out" / "sweep.html").read_text(encoding="utf-8")


@pytest.mark.parametrize("change, fragment", [
    (lambda t: t.replace("values = [1180.0, 1220.0]", "valeus = [1180.0, 1220.0]"), "vary[0].valeus: unknown key"),
    (lambda t: t.replace('"ends.top.x"', '"ends.top.xx"'), "vary[0].key: key path 'ends.top.xx'"),
    (lambda t: t.replace('"touchdown_s_m"', '"touchdown"'), "outputs: unknown output"),
    (lambda t: t.replace("values = [1180.0, 1220.0]", "range = { start = 1.0, stop = 2.0, num = 0 }"),
     "vary[0].range.num: expected a positive integer"),
    (lambda t: t.replace("values = [1180.0, 1220.0]", "range = { start = 1.0, stop = 2.0, num = 1 }"),
     "vary[0].range.num: expected at least 2 for a range from 1 to 2"),
    (lambda t: t.replace("values = [1180.0, 1220.0]", "range = { start = -1.0, stop = 2.0, num = 3, "
                                                      "spacing = \"log\" }"), "vary[0].range: spacing = \"log\""),
    (lambda t: t.replace("values = [1180.0, 1220.0]", "values = [1180.0, 1220.0]\nrange = { start = 1.0, "
                                                      "stop = 2.0, num = 2 }"), "vary[0]: expected exactly one"),
    (lambda t: "combine = \"zip\"\n" + t.replace("values = [0.0, 1.0]", "values = [0.0]"), "combine: \"zip\" needs"),
    (lambda t: t.replace(f'base = "{SCR}"', 'base = "nowhere.toml"'), "base: "),
    (lambda t: t.replace("[[0.0, 1.0], [1000.0, 0.2]]", "[[0.0, -1.0]]"), "patch: "),
    (lambda t: t.replace("ends.top.x", "riser.name"), "vary[0].key: key path 'riser.name': riser.name is a string"),
    (lambda t: "analysis = \"fatigue\"\n" + t, "analysis: expected one of \"statics\""),
    (lambda t: "duration = 5.0\n" + t, "duration: only with analysis = \"simulate\""),
    (lambda t: "continuation = 1\n" + t, "continuation: "),
    (lambda t: "chain = 0\n" + t, "chain: expected a positive integer"),
    (lambda t: "point_outputs = [\"T\"]\n" + t, "point_outputs: needs [points]"),
    (lambda t: "point_outputs = [\"tension\"]\n" + t + "\n[points]\nsag = 100.0\n",
     "point_outputs: unknown quantity \"tension\""),
    (lambda t: "point_outputs = [\"T\"]\n" + t + "\n[points]\nbeyond = 5000.0\n",
     "points.beyond: s = 5000 m is outside the riser; expected 0 <= s <= 1800 m"),
    (lambda t: "point_outputs = [\"T\"]\n" + t + "\n[points]\nsag = \"sag_bend\"\n",
     "points.sag: unknown point \"sag_bend\""),
    (lambda t: t + "\n[points]\nsag = 100.0\n", "point_outputs: expected a list of profile quantities"),
    (lambda t: "point_outputs = [\"T\"]\n" + t + "\n[points]\n\"sag bend\" = 100.0\n",
     "points.sag bend: expected a name of letters, digits, _ and -"),
    (lambda t: "modes = 2\n" + t, "modes: only with analysis = \"modes\""),
    (lambda t: "analysis = \"modes\"\nmodes = 2\n" + t.replace('"touchdown_s_m"', '"mode3_period_s"'),
     "outputs: unknown output \"mode3_period_s\""),
    # a key in a table the base scene lacks, which that key alone does not make: every case would be
    # the same invalid row
    (lambda t: t.replace("ends.top.x", "environment.waves.direction_deg"),
     "vary[0].key: key path 'environment.waves.direction_deg': the base scene has no environment.waves, and "
     "environment.waves with direction_deg alone is not valid (environment.waves.height: missing"),
    (lambda t: t.replace("ends.top.x", "segments[0].buoyancy.coverage"),
     "vary[0].key: key path 'segments[0].buoyancy.coverage': the base scene has no segments[0].buoyancy"),
])
def test_a_bad_sweep_file_is_one_line_naming_the_key(tmp_path, change, fragment):
    path = write(tmp_path, change(sweep_text()))
    with pytest.raises(SceneError) as caught:
        load_sweep(path)
    message = str(caught.value)
    assert "\n" not in message and message.startswith(str(path)) and fragment in message, message


def test_a_key_whose_table_the_base_scene_lacks_is_varied_when_it_alone_makes_one(tmp_path):
    """A [dynamics] table is made by any one of its keys; a value the scene rejects there (a tol
    beyond 1, the first value: the one tried) stays that case's row, the sweep file is not refused
    (a simulate sweep's: the statics read no [dynamics] key)."""
    assert "[dynamics]" not in SCR.read_text(encoding="utf-8")
    sweep = load_sweep(write(tmp_path, sweep_text(extra='analysis = "simulate"').replace("ends.top.x", "dynamics.tol")
                             .replace("[1180.0, 1220.0]", "[2.0, 1e-4]")))
    assert sweep.keys == ("dynamics.tol", "environment.current.speed")


@pytest.mark.parametrize("key, analysis, words", [
    ("environment.waves.height", "statics", "the sea state: the statics and modes use the mean water level, read only "
                                            "by riser simulate, not by the statics: every point would be the same"),
    ("environment.waves.period", "modes", "read only by riser simulate, not by the modes"),
    ("segments[0].C_a", "statics", "the added mass, read only by riser simulate and riser modes, not by the statics"),
    ("dynamics.tol", "modes", "the time-domain run's settings and end motions, read only by riser simulate"),
])
def test_a_key_the_analysis_does_not_read_is_refused_in_a_sweep_a_continuation_and_a_vary(tmp_path, key, analysis,
                                                                                         words):
    """Waves (the statics and modes are about the mean level), the added mass (the statics'), the run's
    settings: every case, point or root locus would be the same one; a simulate sweep reads them all."""
    waves = "[environment.waves]\nheight = 2.0\nperiod = 10.0\n"
    base = tmp_path / "scr.toml"
    base.write_text(SCR.read_text(encoding="utf-8") + waves + "[dynamics]\nduration = 1.0\n", encoding="utf-8")
    modes = 'analysis = "modes"\n' if analysis == "modes" else ""
    text = (f'base = "scr.toml"\n{modes}outputs = ["top_T_N"]\n[[vary]]\nkey = "{key}"\nvalues = [0.5, 1.0]\n')
    with pytest.raises(SceneError) as caught:
        load_sweep(write(tmp_path, text))
    assert str(caught.value).startswith(f"{tmp_path / 'sweep.toml'}: vary[0].key: \"{key}\": ") and words in str(caught.value)
    assert load_sweep(write(tmp_path, 'analysis = "simulate"\n' + text.replace(modes, ""))).keys == (key,)
    scene = load_scene(base)
    with pytest.raises(SceneError, match=f"--(continue|vary) {re.escape(key)}: .*{re.escape(words)}"):
        if analysis == "statics":
            continuation.prepare_continuation(scene, continuation.Request(key, 1.0, start=0.5))
        else:
            vary_path(scene, key, 0.5, 1.0, "modes")


def test_riser_sweep_bad_file_exit_2_one_line(tmp_path):
    path = write(tmp_path, sweep_text().replace('"touchdown_s_m"', '"touchdown"'))
    out, err = io.StringIO(), io.StringIO()
    assert cli.run(["sweep", str(path)], out, err) == 2
    assert err.getvalue().count("\n") == 1 and "outputs: unknown output" in err.getvalue()


def test_the_example_sweeps_are_valid():
    sweep = load_sweep(SCENES / "sweeps" / "scr_offset_current.toml")
    assert len(sweep.cases()) == 231 and sweep.keys == ("ends.top.x", "environment.current.speed")
    assert sweep.base.environment.current is not None         # the patch added the current
    lazy = load_sweep(SCENES / "sweeps" / "lazy_wave_density_offset.toml")
    assert len(lazy.cases()) == 16 and "y_m_at_hog" in lazy.columns
    motion = load_sweep(SCENES / "sweeps" / "scr_motion_offset.toml")
    assert (motion.analysis, motion.duration, len(motion.cases())) == ("simulate", 30.0, 3)


def test_riser_sweep_takes_the_worker_count_as_riser_verify_does():
    """--jobs and -j, riser verify's names, are --workers: `riser sweep S --jobs 2` was an
    "unrecognized arguments" error."""
    parser = cli.build_parser()
    for flag in ("--workers", "--jobs", "-j"):
        assert parser.parse_args(["sweep", "s.toml", flag, "2"]).workers == 2, flag
    with pytest.raises(cli.UsageError, match="--workers/--jobs/-j: expected a positive integer"):
        parser.parse_args(["sweep", "s.toml", "--jobs", "0"])


def test_riser_sweep_without_a_scheduler_is_one_line(tmp_path, monkeypatch):
    from analysis import engine

    monkeypatch.setattr(engine, "CONNECT_TIMEOUT", 1)      # nothing listens on port 1: no need to wait longer
    out, err = io.StringIO(), io.StringIO()
    path = write(tmp_path, sweep_text("[1180.0]", "[0.0]"))
    assert cli.run(["sweep", str(path), "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path / "o")],
                   out, err) == 2
    assert err.getvalue().count("\n") == 1 and "--scheduler: no Dask scheduler answered" in err.getvalue()


def test_a_modes_sweep_keeps_the_periods_and_resumes_exactly(tmp_path):
    text = "analysis = \"modes\"\nmodes = 2\n" + sweep_text("[1200.0]", "[0.0, 1.0]").replace(
        '"touchdown_s_m"', '"mode2_period_s", "mode2_damping_ratio"')
    sweep = load_sweep(write(tmp_path, text))
    run = run_sweep(sweep, tmp_path / "out", serial=True)
    table = sweep_table(run)
    assert list(table["status"]) == ["ok", "ok"], table["reason"].tolist()
    # the second mode of the SCR is a damped sway of about 24 s (riser modes on the base scene): the
    # bounds check that the column holds that mode's period, not its value (tests/test_modes_scene.py does)
    assert table["mode2_period_s"].between(10.0, 100.0).all() and table["mode2_damping_ratio"].between(0.0, 1.0).all()
    again = run_sweep(sweep, tmp_path / "out", serial=True)
    assert again.computed == 0
    pd.testing.assert_frame_equal(computed(sweep_table(again)), computed(table), check_exact=True)


def test_a_modes_sweep_over_planar_and_3d_cases_numbers_their_modes_alike(tmp_path):
    """A current turned from the riser's plane (planar case) to across it (3-D case): the planar
    case's modes come from the 3-D linear problem too, so that mode 1 is the same family in both
    rows (the SCR's first in-plane mode is a 29 s surge, its first out-of-plane one a 71 s sway:
    the in-plane-only numbering would put different modes in one column)."""
    from analysis import scene_modes
    from analysis.sweep_file import case_scene

    text = (f'base = "{SCR}"\nanalysis = "modes"\nmodes = 1\noutputs = ["mode1_period_s"]\n'
            '[patch.environment.current]\nprofile = [[0.0, 0.3], [1000.0, 0.3]]\ndirection_deg = 0.0\n'
            '[[vary]]\nkey = "environment.current.direction_deg"\nvalues = [0.0, 90.0]\n')
    sweep = load_sweep(write(tmp_path, text))
    assert sweep.out_of_plane
    assert not load_sweep(write(tmp_path, text.replace("[0.0, 90.0]", "[0.0, 180.0]"), "planar.toml")).out_of_plane
    assert not load_sweep(write(tmp_path, text.replace("modes = 1", "modes = 1\nout_of_plane = false"),
                                "given.toml")).out_of_plane
    run = run_sweep(sweep, tmp_path / "out", serial=True)
    table = sweep_table(run)
    assert list(table["status"]) == ["ok", "ok"], table["reason"].tolist()
    planar = case_scene(sweep.base.raw, sweep.label, (sweep.vary[0].path,), (0.0,))
    both = scene_modes(planar, n_modes=1, out_of_plane=True).modes[0].period
    in_plane = scene_modes(planar, n_modes=1).modes[0].period
    # the row is that same computation (same code, same inputs), up to the statics' start
    # (continuation or not) at the solver's tolerance: 1e-6 of the period
    assert table["mode1_period_s"][0] == pytest.approx(both, rel=1e-6)
    assert abs(in_plane - both) > 0.5 * in_plane, (in_plane, both)
    assert "modes: planar cases' from the 3-D linear problem" in format_sweep(run)


def test_one_key_gets_a_line_plot_with_the_unsolved_case_marked(tmp_path):
    text = f'''base = "{SCR}"
[[vary]]
key = "segments[0].EA"
values = [3.381e9, 3.0e9, -1.0]
'''
    run = run_sweep(load_sweep(write(tmp_path, text)), tmp_path / "out", serial=True)
    assert [r["status"] for r in run.rows] == ["ok", "ok", "invalid"]
    written = write_sweep(run, tmp_path / "out")
    assert [p.name for p in written] == ["sweep.parquet", "sweep.csv", "sweep_top_T_N.png", "sweep.html"]
    assert (tmp_path / "out" / "sweep_top_T_N.png").stat().st_size > 0


def test_a_scene_file_given_as_a_sweep_and_a_directory_given_as_a_scene_say_what_they_are(tmp_path):
    from analysis import SceneError, load_scene, load_sweep

    with pytest.raises(SceneError, match="a scene file, not a sweep file"):
        load_sweep(SCENES / "steel_catenary_riser.toml")
    with pytest.raises(SceneError, match="a directory, not a scene file"):
        load_scene(tmp_path)
    with pytest.raises(SceneError, match="no such sweep file"):
        load_sweep(tmp_path / "nowhere.toml")
    with pytest.raises(SceneError, match="a directory, not a sweep file"):
        load_sweep(tmp_path)


def test_the_sweep_format_documents_every_key():
    """Each key of the sweep file has its row in the key table of scenes/SWEEPS.md."""
    from analysis.sweep_file import RANGE_KEYS, SWEEP_KEYS, VARY_KEYS

    doc = (SCENES / "SWEEPS.md").read_text(encoding="utf-8")
    rows = [line for line in doc.splitlines() if line.startswith("| `")]
    heads = {row.split("`")[1].strip("[]") for row in rows}
    missing = [k.name for k in SWEEP_KEYS + VARY_KEYS if k.name not in heads]
    range_row = next(row for row in rows if row.startswith("| `range` |"))
    missing += [f"range.{k.name}" for k in RANGE_KEYS if k.name not in range_row]
    assert not missing, missing
