"""A solve needs no SymPy: the generated code is all a solver runs.

``riser solve`` (and ``riser modes``) on every example scene, in a fresh
interpreter, must not import SymPy.  An on-demand variant is derived with
SymPy once, the first time any feature set needs it; the test generates the
examples' variants first (in this process), as a first run on a new machine
would, and then checks the runs a user makes from then on.
"""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

from analysis import choose_features, dynamic_module, load_scene, variant_module
from analysis.variant_choice import choose_damping
from examples import EXAMPLES, ROOT

#: Runs every command line given on the command line through riser's own entry point and
#: says, after each, whether SymPy has been imported in this interpreter.
CHILD = textwrap.dedent("""
    import io, json, sys
    from riser import cli
    report = []
    for argv in json.loads(sys.argv[1]):
        out, err = io.StringIO(), io.StringIO()
        code = cli.run(argv, out, err)
        report.append({"argv": argv, "code": code, "sympy": "sympy" in sys.modules, "err": err.getvalue()[-300:]})
    print(json.dumps(report))
""")


def _run_child(commands: list[list[str]]) -> list[dict]:
    import json

    done = subprocess.run([sys.executable, "-c", CHILD, json.dumps(commands)], cwd=ROOT, capture_output=True,
                          text=True, env=dict(os.environ), check=True)
    return json.loads(done.stdout)


@pytest.mark.slow
def test_riser_solve_and_modes_import_no_sympy(tmp_path):
    for path in EXAMPLES:
        scene = load_scene(path)
        features = choose_features(scene)[0]
        variant_module(features)
        # the variant `riser modes` linearises: the scene's damping, the strip loads in water
        dynamic_module(features, choose_damping(scene)[0], in_water=scene.environment.in_water)
    commands = []
    for path in EXAMPLES:
        commands.append(["solve", str(path), "--json", "--out", str(tmp_path / path.stem)])
        commands.append(["modes", str(path), "--n", "2", "--degree", "16", "--json", "--out", str(tmp_path / path.stem)])
    report = _run_child(commands)
    assert [r["code"] for r in report] == [0] * len(commands), [r for r in report if r["code"]]
    assert not any(r["sympy"] for r in report), [r["argv"][:2] for r in report if r["sympy"]]


def test_the_variant_index_keeps_one_entry_per_derivation_source(tmp_path, monkeypatch):
    """Two checkouts with different derivation sources share a cache: neither evicts the other's entry."""
    import types

    from analysis import variant_modules

    monkeypatch.setattr(variant_modules, "variants_folder", lambda: tmp_path)
    features = choose_features(load_scene(EXAMPLES[0]))[0].normalised()
    for fingerprint, file in (("a" * 64, "variant_one.py"), ("b" * 64, "variant_two.py")):
        variant_modules._record_variant(features, fingerprint,
                                        types.SimpleNamespace(__file__=str(tmp_path / file), NAME=file[:-3]))
    index = variant_modules._read_index(tmp_path / variant_modules.VARIANT_INDEX)
    assert sorted(e["file"] for e in index.values()) == ["variant_one.py", "variant_two.py"]
