"""``riser bench cli``: the whole ``riser solve`` process, timed as a user runs it (numbers, no timing asserts)."""
from __future__ import annotations

from examples import SCENES
from verification.bench import cli as bench_cli


def test_every_example_scene_is_benchmarked():
    assert bench_cli.example_scenes() == sorted(SCENES.glob("*.toml"))


def test_one_scene_is_run_in_fresh_processes_with_and_without_plots():
    rows = bench_cli.measure([SCENES / "euler_column.toml"], repeats=1)
    (row,) = rows
    assert row["scene"] == "euler_column.toml" and not row["continuation"]
    assert row["no_plot_exit"] == 0 and row["plot_exit"] == 0, row
    assert row["no_plot_s"] > 0 and row["plot_s"] > 0
    text = bench_cli.format_measurement(rows, repeats=1)
    assert "euler_column.toml" in text and "single-solve scenes" in text


def test_a_failed_run_and_a_continuation_are_shown_as_such():
    rows = [{"scene": "a.toml", "continuation": False, "no_plot_s": 0.5, "no_plot_exit": 0,
             "plot_s": 2.5, "plot_exit": 1, "plot_error": "riser: error: boom"},
            {"scene": "b.toml", "continuation": True, "no_plot_s": 9.0, "no_plot_exit": 0,
             "plot_s": 9.5, "plot_exit": 0}]
    text = bench_cli.format_measurement(rows, repeats=3)
    line_a = next(line for line in text.splitlines() if "a.toml" in line)
    assert "0.50 s met" in line_a and "2.50 s NOT met (exit 1)" in line_a
    assert "plot: riser: error: boom" in text
    assert "a continuation: many solves, no target" in text
    assert "both targets met on 0 of 1 single-solve scenes" in text
