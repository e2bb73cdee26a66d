"""The data-flow contract of pyproject.toml (import-linter) catches a wrong import.

``make test`` runs ``lint-imports`` on the tree itself; here a copy of the
packages gets one import that breaks each contract, and the linter must fail
on it, naming the contract (a contract that no import can break would pass
however the code is wired).
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from examples import ROOT

PACKAGES = ("derivation", "generated", "solvers", "analysis", "verification", "report", "riser")
LINT = Path(sys.executable).with_name("lint-imports")


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    """The project's packages (Python files only) and pyproject.toml in a scratch folder."""
    root = tmp_path_factory.mktemp("tree")
    for package in PACKAGES:
        shutil.copytree(ROOT / package, root / package,
                        ignore=lambda d, names: [n for n in names if not (n.endswith(".py") or
                                                                         (Path(d) / n).is_dir())
                                                 or n == "__pycache__"])
    shutil.copy(ROOT / "pyproject.toml", root / "pyproject.toml")
    return root


def _lint(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT), "pyproject.toml", "--no-cache"], cwd=root, capture_output=True,
                          text=True, env={"PYTHONPATH": str(root), "PATH": ""})


def test_the_tree_keeps_its_contracts(tree):
    done = _lint(tree)
    assert done.returncode == 0, done.stdout[-2000:]


@pytest.mark.parametrize("module, line, contract", [
    ("solvers/problem.py", "import analysis.scene", "data flows one way"),
    ("generated/rotation.py", "import solvers.problem", "data flows one way"),
    ("solvers/catenary.py", "import generated.static2d", "the solvers are generic"),
    ("analysis/scene.py", "import analysis.reader", "no import cycles"),
])
def test_a_wrong_import_breaks_the_contract(tree, tmp_path, module, line, contract):
    broken = tmp_path / "tree"
    shutil.copytree(tree, broken)
    path = broken / module
    path.write_text(path.read_text(encoding="utf-8") + f"\n{line}  # the wrong import\n", encoding="utf-8")
    done = _lint(broken)
    assert done.returncode != 0, done.stdout[-2000:]
    broken_section = done.stdout.split("Broken contracts", 1)[-1]
    assert contract in broken_section and line.split(".")[-1] in broken_section, done.stdout[-2000:]
