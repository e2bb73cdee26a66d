"""The Python API of ``riser``: the names a script imports, and the README's example run as written."""
from __future__ import annotations

import importlib
import subprocess
import sys

import numpy as np
import pytest

import riser
from examples import ROOT, SCENES


@pytest.mark.parametrize("name", riser.__all__)
def test_every_riser_name_is_the_documented_analysis_object(name):
    module, attr = riser._API[name]
    target = getattr(importlib.import_module(module), attr)
    assert getattr(riser, name) is target
    assert target.__doc__, f"{module}.{attr} has no docstring"


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'solve_statix'"):
        riser.solve_statix  # noqa: B018


def test_import_riser_is_light():
    """The console script imports riser first: NumPy and the analysis come only with a name that needs them."""
    code = "import sys, riser; print('numpy' in sys.modules, 'analysis' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["False", "False"]


def test_a_loop_over_a_scene_value_gives_what_the_command_line_gives():
    base = riser.load_scene(SCENES / "steel_catenary_riser.toml")
    tops = []
    for offset in (0.0, 50.0):
        solution = riser.solve_statics(riser.scene_with_value(base, "ends.top.vessel_offset.x", offset))
        assert solution.result.success, solution.summary["message"]
        assert solution.summary["ends"]["top"]["position_m"][0] == pytest.approx(1200.0 + offset, abs=1e-6)
        tops.append(solution.summary["ends"]["top"]["T_N"])
        # the interpolant at any s: at the touchdown the penetration vanishes (the printed touchdown is its root)
        td = solution.summary["touchdown"]["s"]
        assert float(solution.at(td)["penetration"][0]) == pytest.approx(0.0, abs=1e-9)
        assert isinstance(solution.profiles["s"], np.ndarray)
    assert tops[1] > tops[0]                 # pulled away from the anchor: a tauter riser


def test_a_bad_key_is_one_scene_error_naming_it():
    base = riser.load_scene(SCENES / "steel_catenary_riser.toml")
    with pytest.raises(riser.SceneError, match=r"scene_with_value: key path 'ends\.top\.vessel_ofset\.x'"):
        riser.scene_with_value(base, "ends.top.vessel_ofset.x", 1.0)


def test_the_readme_example_runs_as_written(tmp_path):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("### The Python API"):]
    example = section.split("```python\n", 1)[1].split("```", 1)[0]
    script = tmp_path / "example.py"
    script.write_text(example, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert sum(line.startswith("offset") for line in lines) == 3, done.stdout
    assert lines[-2].startswith("periods (s):"), done.stdout
    assert lines[-1].startswith("reached t = 12 s") and "top tension" in lines[-1], done.stdout


def _run_block(path, after: str, tmp_path, check: str) -> str:
    """Run the first ```python block after the heading ``after`` of ``path`` as written, from a
    folder that holds the project's scenes (so that what it writes lands in tmp_path), then the
    lines ``check`` that read its names; returns stdout."""
    text = path.read_text(encoding="utf-8")
    block = text[text.index(after):].split("```python\n", 1)[1].split("```", 1)[0]
    (tmp_path / "scenes").symlink_to(SCENES)
    script = tmp_path / "block.py"
    script.write_text(block + "\n" + check, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_the_readmes_analysis_example_runs_as_written(tmp_path):
    """The README's `import analysis` block: solve, write, continue, trace, each what its comment says."""
    out = _run_block(ROOT / "README.md", "The whole analysis API is", tmp_path,
                     "print('branch', branch.success, branch.points[-1].parameter)\n"
                     "print('trace', type(trace).__name__)\n")
    assert {p.name for p in (tmp_path / "results" / "scr").iterdir()} == {"profiles.csv", "profiles.png",
                                                                         "summary.json"}
    assert "branch True 100.0" in out and "trace SceneTrace" in out, out


def test_the_scene_readmes_example_runs_as_written(tmp_path):
    """scenes/README.md's block: the moved scene has its top 50 m further, and its modes are solved."""
    out = _run_block(SCENES / "README.md", "Scenes are read and analysed", tmp_path,
                     "print('offset', list(moved.raw['ends']['top']['vessel_offset']))\n"
                     "print('modes', modes.success, len(modes.modes))\n")
    assert "offset [50.0, 0.0]" in out and "modes True 5" in out, out


def test_the_readmes_modes_example_is_what_riser_modes_prints():
    """The README quotes `riser modes scenes/steel_catenary_riser.toml --n 5`: its header lines are the
    printed ones, and mode 1's period, frequency, damping and direction too (the error estimate and
    lambda's last digits are left out: they move with the BLAS's rounding)."""
    import analysis

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    quoted = text.split("$ .venv/bin/riser modes scenes/steel_catenary_riser.toml --n 5\n", 1)[1].splitlines()[:4]
    printed = analysis.format_modes(analysis.scene_modes(riser.load_scene(SCENES / "steel_catenary_riser.toml"),
                                                         n_modes=5)).splitlines()
    assert quoted[:3] == printed[:3]
    assert quoted[3].split()[:6] == printed[3].split()[:6]


@pytest.mark.slow
def test_the_readmes_simulate_example_is_what_riser_simulate_prints():
    """The README quotes `riser simulate scenes/steel_catenary_riser_vessel_motion.toml`: its extremes,
    end tensions and statistics lines are the printed ones (the step counts and the wall time are
    left out: the first moves with the BLAS's rounding through the step controller, the second with
    the machine)."""
    import analysis

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    quoted = text.split("$ .venv/bin/riser simulate scenes/steel_catenary_riser_vessel_motion.toml --out /tmp/vm\n",
                        1)[1].split("```", 1)[0].splitlines()
    sim = analysis.simulate_scene(riser.load_scene(SCENES / "steel_catenary_riser_vessel_motion.toml"), keep=False)
    printed = analysis.format_simulation_summary(analysis.simulation_summary(sim)).splitlines()
    wanted = [line for line in printed if line.lstrip().startswith(("max ", "min ", "top ", "bottom ", "from t"))]
    assert wanted and all(line in quoted for line in wanted), (wanted, quoted)


def test_all_lists_exactly_the_forwarded_names():
    assert sorted(riser.__all__) == sorted(riser._API)
