"""The ``riser`` command line, run in-process (``main([...])`` with capsys)."""
from __future__ import annotations

import importlib.util
import io
import json
import subprocess
import sys
import types
from pathlib import Path

import pytest
import sympy as sp

from derivation import ledger
from derivation.ledger import LedgerEntry
from riser import cli

REQUIRED_KEYS = {"eq", "status", "printed", "derived", "note"}
FAKE_MODULE = "_riser_test_fake_ledger_cli"


def _fake_entries() -> list[LedgerEntry]:
    """A small ledger with one entry of each status (in shuffled seed order)."""
    a, b, c, eps = sp.symbols("a b c epsilon", real=True)
    theta = sp.Symbol("theta", real=True)
    return [
        LedgerEntry("A.1", "App. A", "a definition", "definition",
                    sp.Eq(sp.Symbol("C"), a * b), sp.Eq(sp.Symbol("C"), a * b), "Defines C."),
        LedgerEntry("II.2", "II.8", "a corrected sign", "corrected",
                    sp.Eq(a, b - c), sp.Eq(a, b + c), "Sign of c: an OCR slip."),
        LedgerEntry("II.1", "II.8", "a verified balance", "verified",
                    sp.Eq(a, b + sp.sin(theta)), sp.Eq(a - b, sp.sin(theta))),
        LedgerEntry("II.50b", "II.10", "an approximation", "approximation",
                    sp.Eq(a, b), sp.Eq(a, b), "Neglects epsilon b^2.",
                    exact=sp.Eq(a, b + eps * b**2), limit={eps: 0}),
    ]


@pytest.fixture
def fake_ledger(install_fake_ledger):
    """The ledger replaced by the fake entries above."""
    return install_fake_ledger(_fake_entries, FAKE_MODULE)


def _one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("riser: error:") or lines[0].startswith("riser ")
    assert "Traceback" not in err
    return lines[0]


# ----------------------------------------------------------------------------
# riser ledger
# ----------------------------------------------------------------------------
def test_ledger_json_is_a_list_of_records(fake_ledger, capsys):
    assert cli.main(["ledger", "--json"]) == 0
    out, err = capsys.readouterr()
    recs = json.loads(out)  # stdout holds the JSON and nothing else
    assert err == ""
    assert isinstance(recs, list)
    assert [r["eq"] for r in recs] == ["II.1", "II.2", "II.50b", "A.1"]  # seed order
    for r in recs:
        assert REQUIRED_KEYS <= r.keys()
    by_eq = {r["eq"]: r for r in recs}
    assert by_eq["II.2"]["agree"] is False and by_eq["II.1"]["agree"] is True
    assert "\\sin" in by_eq["II.1"]["derived"]


def test_ledger_json_status_filter(fake_ledger, capsys):
    assert cli.main(["ledger", "--json", "--status", "corrected"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert [r["eq"] for r in recs] == ["II.2"]


def test_ledger_table_has_every_eq_and_the_counts(fake_ledger, capsys):
    assert cli.main(["ledger"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    for eq in fake_ledger:
        assert any(line.split()[0] == eq for line in lines if line.strip()), eq
    assert lines[-1] == "verified: 1, corrected: 1, approximation: 1, definition: 1; total: 4"


def test_ledger_table_is_aligned(fake_ledger, capsys):
    cli.main(["ledger"])
    lines = capsys.readouterr().out.splitlines()
    col = lines[0].index("status")
    rows = [ln for ln in lines[2:] if ln.strip() and ":" not in ln.split()[0]]
    assert rows
    statuses = set(ledger.STATUSES)
    for ln in rows:
        assert ln[col:].split()[0] in statuses, ln


def test_ledger_section_filter_includes_subsections(fake_ledger, capsys):
    assert cli.main(["ledger", "--json", "--section", "II"]) == 0
    assert [r["eq"] for r in json.loads(capsys.readouterr().out)] == ["II.1", "II.2", "II.50b"]
    assert cli.main(["ledger", "--json", "--section", "App. A"]) == 0
    assert [r["eq"] for r in json.loads(capsys.readouterr().out)] == ["A.1"]


def test_ledger_unknown_section_is_an_error(fake_ledger, capsys):
    assert cli.main(["ledger", "--section", "II.99"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert "II.99" in _one_error_line(err)


def test_ledger_record_says_what_a_correction_changes(fake_ledger, capsys):
    # II.2 printed a = b - c, derived a = b + c.
    assert cli.main(["ledger", "--json"]) == 0
    by_eq = {r["eq"]: r for r in json.loads(capsys.readouterr().out)}
    assert by_eq["II.2"]["difference"] == "2 c"  # residuals lhs - rhs: (a - b + c) - (a - b - c)
    assert by_eq["II.1"]["difference"] == ""  # they agree: nothing differs


def _edited_entries() -> list[LedgerEntry]:
    """The fake ledger after an edit of the derivation: II.1 still says verified, but its derived
    form lost a term; II.2, corrected, now agrees with the printed form; II.3's derived form is no
    longer its corrected reading."""
    a, b, c = sp.symbols("a b c", real=True)
    theta = sp.Symbol("theta", real=True)
    return [
        LedgerEntry("II.1", "II.8", "a verified balance", "verified",
                    sp.Eq(a, b + sp.sin(theta) + 2 * c), sp.Eq(a - b, sp.sin(theta) + 3 * c)),
        LedgerEntry("II.2", "II.8", "a corrected sign", "corrected",
                    sp.Eq(a, b - c), sp.Eq(a, b - c), "Sign of c: an OCR slip."),
        # still differs from the printed form, but no longer from it by the correction the note names
        LedgerEntry("II.3", "II.8", "a corrected sign, edited", "corrected",
                    sp.Eq(a, b - c), sp.Eq(a, b + 2 * c), "Sign of c: an OCR slip.", reading=sp.Eq(a, b + c)),
    ]


def test_ledger_refuses_a_status_the_comparison_contradicts(install_fake_ledger, capsys):
    install_fake_ledger(_edited_entries, FAKE_MODULE + "_edited")
    assert cli.main(["ledger"]) == 1
    out, err = capsys.readouterr()
    rows = {ln.split()[0]: ln for ln in out.splitlines()[2:] if ln.strip() and ":" not in ln.split()[0]}
    assert "verified CONTRADICTED" in rows["II.1"] and "corrected CONTRADICTED" in rows["II.2"]
    assert "corrected CONTRADICTED" in rows["II.3"]
    lines = err.splitlines()
    assert len(lines) == 3 and "Traceback" not in err
    assert lines[0].startswith("riser: error: ledger entry II.1 (II.8): status 'verified' but printed and derived "
                               "differ (numeric:")
    assert lines[0].endswith("; printed - derived (lhs - rhs) = c")  # the term the edit changed
    assert lines[1].startswith("riser: error: ledger entry II.2 (II.8): status 'corrected' but printed and derived "
                               "agree")
    assert lines[2].startswith("riser: error: ledger entry II.3 (II.8): status 'corrected' but its corrected "
                               "reading and the derived form differ")
    assert lines[2].endswith("reading - derived (lhs - rhs) = c")
    assert cli.main(["ledger", "--json", "--status", "verified"]) == 1
    out, err = capsys.readouterr()
    assert [r["eq"] for r in json.loads(out)] == ["II.1"] and len(err.splitlines()) == 1


class _ClosedPipe(io.StringIO):
    """An output whose reader went away (``riser ledger | head``)."""

    def write(self, text):
        raise BrokenPipeError(32, "Broken pipe")


def test_a_closed_output_pipe_is_not_an_error(fake_ledger):
    # it printed "riser: error: [Errno 32] Broken pipe" and exited 2
    err = io.StringIO()
    assert cli.run(["ledger"], _ClosedPipe(), err) == 141
    assert err.getvalue() == ""


def test_ledger_bad_status_is_an_error(capsys):
    assert cli.main(["ledger", "--status", "approved"]) == 2
    assert "approved" in _one_error_line(capsys.readouterr().err)


# ----------------------------------------------------------------------------
# errors
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("argv", [
    ["frobnicate"],
    ["ledger", "--bogus"],
    ["report", "--out"],
    [],
])
def test_bad_arguments_exit_2_with_one_line(argv, capsys):
    assert cli.main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _one_error_line(err)


@pytest.mark.parametrize("exc, shown", [
    (FileNotFoundError("no such scene: scenes/x.toml"), "no such scene: scenes/x.toml"),
    (KeyError("no ledger entry 'II.999'"), "no ledger entry 'II.999'"),
    (ValueError("bad value\non two lines"), "bad value on two lines"),
])
def test_known_library_errors_are_one_line(monkeypatch, capsys, exc, shown):
    def boom():
        raise exc

    monkeypatch.setattr(ledger, "records", boom)
    assert cli.main(["ledger"]) == 2
    assert _one_error_line(capsys.readouterr().err) == f"riser: error: {shown}"


def test_help_exits_0(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["--help"])
    assert info.value.code == 0
    assert "ledger" in capsys.readouterr().out


def test_python_dash_m_riser_runs():
    res = subprocess.run([sys.executable, "-m", "riser", "nope"], capture_output=True, text=True,
                         timeout=60, check=False)
    assert res.returncode == 2
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr


# ----------------------------------------------------------------------------
# riser derive, riser report
# ----------------------------------------------------------------------------
def test_derive_delegates_to_the_generated_tree(monkeypatch, tmp_path):
    calls = []
    fake = types.ModuleType("derivation.generated_tree")
    fake.derive_main = lambda check, out_dir: calls.append((check, out_dir)) or 7
    monkeypatch.setitem(sys.modules, "derivation.generated_tree", fake)
    assert cli.main(["derive", "--check", "--out", str(tmp_path)]) == 7
    assert calls == [(True, tmp_path)]
    cli.main(["derive"])
    assert calls[-1][0] is False and calls[-1][1].name == "generated"


def test_report_writes_index(fake_ledger, tmp_path, capsys):
    assert cli.main(["report", "--out", str(tmp_path / "site")]) == 0
    index = tmp_path / "site" / "index.html"
    assert index.is_file()
    assert str(index) in capsys.readouterr().out


# ----------------------------------------------------------------------------
# the real ledger, once all its modules exist
# ----------------------------------------------------------------------------
def _missing_ledger_modules() -> list[str]:
    return [m for m in ledger.LEDGER_MODULES if importlib.util.find_spec(m) is None]


@pytest.mark.skipif(bool(_missing_ledger_modules()),
                    reason=f"ledger modules not written yet: {_missing_ledger_modules()}")
@pytest.mark.slow
def test_real_ledger_json(capsys):
    assert cli.main(["ledger", "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert recs and all(REQUIRED_KEYS <= r.keys() for r in recs)
    assert len({r["eq"] for r in recs}) == len(recs)


def test_an_out_directory_that_is_a_file_is_one_line(tmp_path, capsys):
    """--out naming an existing file: one line naming --out and the path, exit 2, before any work
    (it was a FileExistsError traceback from the netCDF writer's mkdir, then "<path>: File exists")."""
    scene = Path(__file__).resolve().parents[1] / "scenes" / "steel_catenary_riser.toml"
    taken = tmp_path / "taken"
    taken.write_text("", encoding="utf-8")
    assert cli.main(["simulate", str(scene), "--duration", "0.01", "--out", str(taken), "--no-plot"]) == 2
    assert _one_error_line(capsys.readouterr().err) == f"riser: error: --out {taken}: expected a folder, got a file"


@pytest.mark.parametrize("argv", [
    ["solve", "scenes/euler_column.toml"],
    ["solve", "scenes/euler_column.toml", "--continue", "ends.top.force.y", "--to", "-1"],
    ["modes", "scenes/euler_column.toml", "--n", "1"],
    ["sweep", "scenes/sweeps/lazy_wave_density_offset.toml"],
])
def test_an_out_that_is_a_file_is_one_line_naming_out_before_any_work(argv, capsys, tmp_path):
    """A file where the --out folder should be: exit 2 and one line naming --out, as `riser simulate`
    gives it (solve printed the file system's "File exists" after solving, sweep "cases: Not a
    directory")."""
    from examples import SCENES

    taken = tmp_path / "afile"
    taken.write_text("x", encoding="utf-8")
    argv = [str(SCENES.parent / a) if a.startswith("scenes/") else a for a in argv]
    code = cli.main(argv + ["--out", str(taken)])
    captured = capsys.readouterr()
    assert code == 2 and captured.err.strip() == f"riser: error: --out {taken}: expected a folder, got a file", \
        captured.err
    assert captured.out == ""
