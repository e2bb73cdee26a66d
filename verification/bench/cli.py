"""Wall time of the whole ``riser solve`` process on the example scenes (targets: < 1 s, < 2 s).

A user waits for the process, not for the solve: the interpreter, the imports,
reading the scene, choosing and loading the variant, the solve, the summary and
the files.  Each example scene of ``scenes/`` is run as a user runs it, in a
fresh interpreter (``python -m riser solve SCENE --json``), once without plots
(``--no-plot``) and once with them, into a scratch results folder; the median
of REPEATS runs is printed beside the target.  The first run of each scene is
a warm-up and is not counted: it may derive and cache an on-demand variant
(a one-off per checkout and model edit, reported by ``riser verify`` as such),
and it fills the operating system's file cache as a user's second run finds it.

Prints numbers, asserts nothing about time.

Run: ``riser bench cli``.
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: Timed runs of each scene and mode after the warm-up; the median resists
#: one run disturbed by another process on a shared machine.
REPEATS = 5
#: The targets of the whole process, s: without plots, and with profiles.png.
TARGET_NO_PLOT_S = 1.0
TARGET_PLOT_S = 2.0
#: The example scenes shipped with the project.
SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"


def example_scenes() -> list[Path]:
    """The example scene files (``scenes/*.toml``; the rejected inputs of ``scenes/invalid`` are not examples)."""
    return sorted(SCENES_DIR.glob("*.toml"))


def _is_continuation(scene: Path) -> bool:
    """Whether ``riser solve`` follows a branch on this scene (its ``[continuation]`` table): many solves."""
    import analysis

    return analysis.load_scene(scene).continuation is not None


def _run(scene: Path, out_dir: Path, plot: bool) -> tuple[float, int, str]:
    """One ``riser solve`` process: (wall time s, exit code, last stderr line)."""
    command = [sys.executable, "-m", "riser", "solve", str(scene), "--json", "--out", str(out_dir)]
    if not plot:
        command.append("--no-plot")
    t0 = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - t0
    tail = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else ""
    return seconds, done.returncode, tail


def measure(scenes: list[Path] | None = None, repeats: int = REPEATS) -> list[dict]:
    """Median wall time of ``riser solve SCENE --json`` with and without plots, per scene.

    Returns
    -------
    list of dict
        One per scene: scene, continuation (the scene follows a branch),
        no_plot_s and plot_s (medians over ``repeats``
        runs after a warm-up, s), exit codes, and the last stderr line of a
        failed run.
    """
    rows = []
    with tempfile.TemporaryDirectory(prefix="riser-bench-cli-") as tmp:
        for scene in scenes if scenes is not None else example_scenes():
            row: dict = {"scene": scene.name, "continuation": _is_continuation(scene)}
            for plot, key in ((False, "no_plot_s"), (True, "plot_s")):
                out_dir = Path(tmp) / f"{scene.stem}-{key}"
                _run(scene, out_dir, plot)  # warm-up: a variant derived and cached once, files cached
                runs = [_run(scene, out_dir, plot) for _ in range(repeats)]
                row[key] = statistics.median(t for t, _, _ in runs)
                row[key.replace("_s", "_exit")] = max(code for _, code, _ in runs)
                failed = [tail for _, code, tail in runs if code != 0]
                if failed:
                    row[key.replace("_s", "_error")] = failed[-1]
            rows.append(row)
    return rows


def format_measurement(rows: list[dict], repeats: int = REPEATS) -> str:
    """The printed table of :func:`measure`, each time beside its target."""
    def cell(row: dict, key: str, target: float) -> str:
        mark = "met" if row[key] < target else "NOT met"
        code = row[key.replace("_s", "_exit")]
        return f"{row[key]:6.2f} s {mark:7s}" + (f" (exit {code})" if code else "")

    lines = [f"riser solve SCENE --json, whole process, median of {repeats} after a warm-up "
             f"(targets: < {TARGET_NO_PLOT_S:g} s with --no-plot, < {TARGET_PLOT_S:g} s with profiles.png)",
             f"  {'scene':42s} {'--no-plot':>18s}   {'with plots':>18s}"]
    for row in rows:
        if row["continuation"]:
            lines.append(f"  {row['scene']:42s} {row['no_plot_s']:6.2f} s {'':7s}   {row['plot_s']:6.2f} s"
                         "   a continuation: many solves, no target")
            continue
        lines.append(f"  {row['scene']:42s} {cell(row, 'no_plot_s', TARGET_NO_PLOT_S):>18s}   "
                     f"{cell(row, 'plot_s', TARGET_PLOT_S):>18s}")
        for key in ("no_plot_error", "plot_error"):
            if key in row:
                lines.append(f"    {key.split('_error')[0]}: {row[key]}")
    single = [r for r in rows if not r["continuation"]]
    met = sum(r["no_plot_s"] < TARGET_NO_PLOT_S and r["plot_s"] < TARGET_PLOT_S for r in single)
    lines.append(f"  both targets met on {met} of {len(single)} single-solve scenes")
    return "\n".join(lines) + "\n"


def main() -> int:
    rows = measure()
    print(format_measurement(rows))
    return 0
