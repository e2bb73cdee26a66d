"""The HTML report: self-contained, one ledger row per record, MathML, degradation."""
from __future__ import annotations

import base64
import re
import subprocess

import pytest
import sympy as sp

from derivation.ledger import LedgerEntry
from report import build as B

FAKE_MODULE = "_riser_test_fake_ledger_report"

#: A reference to the network in a resource attribute or a CSS url().
NETWORK_REF = re.compile(r"""(?:\b(?:src|href|srcset|action|data)\s*=\s*["']?\s*|url\(\s*["']?\s*)(?:https?:)?//""",
                         re.IGNORECASE)


def _fake_entries() -> list[LedgerEntry]:
    """Three entries, with Greek symbols so that the MathML has something to show."""
    a, b, eps = sp.symbols("a b epsilon", real=True)
    theta, psi = sp.symbols("theta psi", real=True)
    return [
        LedgerEntry("II.50b", "II.8", "psi_s from Omega", "corrected",
                    sp.Eq(psi, a - sp.tan(theta)), sp.Eq(psi, a + sp.tan(theta)),
                    "Printed sign of tan(theta) is an OCR slip."),
        LedgerEntry("II.1", "II.1", "force balance", "verified",
                    sp.Eq(a, sp.cos(theta) * b), sp.Eq(a - sp.cos(theta) * b, 0)),
        LedgerEntry("II.7", "II.2", "small strain", "approximation",
                    sp.Eq(a, b), sp.Eq(a, b), "Neglects epsilon b^2 <small>.",
                    exact=sp.Eq(a, b + eps * b**2), limit={eps: 0}),
    ]


@pytest.fixture
def fake_ledger(install_fake_ledger):
    """The ledger replaced by the fake entries above."""
    install_fake_ledger(_fake_entries, FAKE_MODULE)


def _record(eq: str, status: str = "verified", printed: str = "a = b", derived: str = "a = b") -> dict:
    """A ledger record as the record layer gives it (no SymPy involved)."""
    return {"eq": eq, "section": "II.1", "title": "t", "status": status, "printed": printed,
            "derived": derived, "exact": "", "note": "n", "agree": True, "check": "symbolic",
            "check_detail": "difference expands to zero"}


def _records_section(records: list[dict]) -> B.Section:
    """The ledger section fed with fixed records instead of the real ledger."""
    return B.Section(name="ledger", title="Ledger", template="ledger.html.j2",
                     load=lambda record_set: {"ledger": records, "records": []},
                     prepare=B.SECTIONS["ledger"].prepare, command="riser ledger --json")


# ----------------------------------------------------------------------------
# the page
# ----------------------------------------------------------------------------
@pytest.fixture
def page(fake_ledger, tmp_path) -> str:
    index = B.build_report(tmp_path / "build", records=B.RecordSet([], {}, None, "no records (test)"))
    assert index == tmp_path / "build" / "index.html"
    return index.read_text(encoding="utf-8")


def test_page_has_the_ledger_section_one_row_per_record(page):
    assert '<section id="ledger"' in page
    rows = re.findall(r'<tr id="eq-([^"]+)"', page)
    assert rows == ["II.1", "II.7", "II.50b"]  # every record, in the seed's order
    assert 'href="#eq-II.50b"' in page


def test_page_renders_mathml(page):
    assert page.count("<math") >= 2 * 3  # printed and derived of each row
    assert "&#x003B8;" in page  # theta, as MathML
    assert '<code class="tex">' not in page


def test_page_shows_counts_and_provenance(page):
    assert "3 equations" in page
    for status, n in {"verified": 1, "corrected": 1, "approximation": 1, "definition": 0}.items():
        assert f'status-{status}">{status}</span> {n}' in page
    assert "sympy" in page and "numpy" in page and "scipy" in page
    assert "riser ledger --json" in page  # the command that reproduces the table


def test_page_is_self_contained(page):
    assert NETWORK_REF.search(page) is None
    assert "<script" not in page.lower()
    assert "<link" not in page.lower()  # CSS is inlined
    assert "<style>" in page


def test_note_text_is_escaped(page):
    assert "&lt;small&gt;" in page and "<small>" not in page


def test_network_pattern_catches_references():
    # Guard the guard: the pattern must see what the page must not have.
    for bad in ['<img src="https://x/y.png">', "<a href='//cdn/x'>", "url(http://f/font.woff)"]:
        assert NETWORK_REF.search(bad), bad
    assert NETWORK_REF.search('<math xmlns="http://www.w3.org/1998/Math/MathML">') is None


# ----------------------------------------------------------------------------
# equations
# ----------------------------------------------------------------------------
def test_render_math_gives_mathml():
    m = B.render_math(r"\Omega^{\xi} = \frac{\theta_{s}}{2}")
    assert m.ok and m.html.startswith("<math") and "mfrac" in m.html


@pytest.mark.parametrize("tex", [r"x^", r"\nosuchcommand{<b>}"])
def test_render_math_degrades_to_code(tex):
    m = B.render_math(tex)
    assert not m.ok
    assert m.html.startswith('<code class="tex">') and "<math" not in m.html
    assert "<b>" not in m.html  # the source is escaped, not interpreted


def _pieces(tex: str) -> list[str]:
    return B.mathml_pieces(B._latex_to_mathml(tex))


def test_a_long_formula_is_cut_into_math_pieces_that_wrap():
    tex = r"a = b + c - d,\quad e = - f - \frac{g}{h}"
    pieces = _pieces(tex)
    # after each relation and comma, before each binary plus or minus
    assert len(pieces) == 7
    assert all(p.startswith("<math") and p.endswith("</math>") and p.count("<math") == 1 for p in pieces)
    # nothing lost or added: the pieces' rows are the formula's row, in order
    whole = B._latex_to_mathml(tex)
    rows = "".join(re.fullmatch(r"<math[^>]*><mrow>(.*)</mrow></math>", p).group(1) for p in pieces)
    assert rows.replace(' form="infix"', "") == re.fullmatch(r"<math[^>]*><mrow>(.*)</mrow></math>", whole).group(1)
    # a binary operator starting a piece keeps its spacing; the sign after "=" is a sign
    assert pieces[2].count('form="infix"') == 1 and pieces[3].count('form="infix"') == 1
    assert 'form="infix"' not in pieces[5]
    # the quad after the comma ends its line
    assert pieces[3].endswith('<mspace width="1em" /></mrow></math>')


def test_the_relations_of_a_tuple_wrap_whole_when_they_fit():
    html = B.render_math(r"a = b + c,\quad d = e").html
    relations = re.findall(r'<span class="relation">(.*?)</span>', html)
    assert len(relations) == 2 and html == "<wbr>".join(f'<span class="relation">{r}</span>' for r in relations)
    assert relations[0].count("<math") == 3 and relations[1].count("<math") == 2
    # a single relation has no span: its pieces are the whole formula
    assert B.render_math(r"a = b + c").html.startswith("<math")


def test_brackets_open_only_around_long_sums():
    short = _pieces(r"x = c \left(a - b\right)")
    assert len(short) == 2  # "x =" and "c (a - b)": a short bracket stays whole
    terms = " + ".join(f"a_{{{i}}} b_{{{i}}}" for i in range(8))
    long = _pieces(rf"x = c \left({terms}\right) + d")
    assert len(long) == 1 + 8 + 1
    # matrices, fractions and scripts are never cut
    assert len(_pieces(r"\left[\begin{matrix}a + b\\c - d\end{matrix}\right]")) == 1
    assert len(_pieces(r"\frac{a + b + c}{d - e}")) == 1


def test_render_math_empty_is_empty_and_ok():
    assert B.render_math("") == B.Math("", "", True)


def test_unparsable_latex_degrades_and_is_counted(tmp_path):
    recs = [_record("II.1", printed="x^", derived="x = 1"), _record("II.2")]
    html = B.build_report(tmp_path, sections=[_records_section(recs)]).read_text(encoding="utf-8")
    assert '<code class="tex">x^</code>' in html
    assert "1 formula(s)" in html
    assert len(re.findall(r'<tr id="eq-', html)) == 2


def test_prepare_ledger_is_pure_data():
    recs = [_record("II.1"), _record("II.2", status="corrected"), _record("A.1", status="definition",
                                                                         printed="")]
    data = B.prepare_ledger(recs)
    assert [r["anchor"] for r in data["rows"]] == ["eq-II.1", "eq-II.2", "eq-A.1"]
    assert data["total"] == 3 and data["math_failures"] == 0
    assert [(st, n) for st, n, _ in data["counts"]] == [
        ("verified", 1), ("corrected", 1), ("approximation", 0), ("definition", 1)]
    assert data["rows"][2]["printed"].html == ""  # nothing printed: the template says so


# ----------------------------------------------------------------------------
# sections, figures, provenance
# ----------------------------------------------------------------------------
def test_dashboard_then_ledger_are_registered_first():
    assert list(B.SECTIONS)[:2] == ["dashboard", "ledger"]
    assert (B.TEMPLATES / B.SECTIONS["ledger"].template).is_file()


def test_unknown_section_is_a_key_error(tmp_path):
    with pytest.raises(KeyError, match="no report section"):
        B.build_report(tmp_path, sections=["nonexistent"])


def test_png_data_uri_round_trips():
    png = b"\x89PNG\r\n\x1a\n" + bytes(range(32))
    uri = B.png_data_uri(png)
    assert uri.startswith("data:image/png;base64,")
    assert base64.b64decode(uri.split(",", 1)[1]) == png


def test_figure_data_uri_is_a_png():
    from matplotlib.figure import Figure  # no pyplot: no GUI backend needed

    fig = Figure(figsize=(2, 1))
    fig.add_subplot().plot([0, 1], [1, 0])
    uri = B.figure_data_uri(fig, dpi=50)
    assert base64.b64decode(uri.split(",", 1)[1]).startswith(b"\x89PNG")


def test_git_commit_tolerates_missing_git(monkeypatch):
    def no_git(*args, **kwargs):
        raise FileNotFoundError("git")

    monkeypatch.setattr(subprocess, "run", no_git)
    assert B.git_commit() is None


def test_derivation_hashes_reads_generated_modules(tmp_path, monkeypatch):
    pkg = tmp_path / "_fake_generated_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "static2d.py").write_text('DERIVATION_HASH = "abc123"\n')
    (pkg / "helpers.py").write_text("X = 1\n")  # no hash: skipped
    (pkg / "broken.py").write_text("import _no_such_module_here\n")  # unimportable: skipped
    monkeypatch.syspath_prepend(str(tmp_path))
    assert B.derivation_hashes("_fake_generated_pkg") == [("static2d", "abc123")]
    assert B.derivation_hashes("_no_such_generated_pkg") == []


def test_build_is_reproducible_with_source_date_epoch(fake_ledger, tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    empty = B.RecordSet([], {}, None, "no records (test)")
    first = B.build_report(tmp_path / "a", records=empty).read_bytes()
    second = B.build_report(tmp_path / "b", records=empty).read_bytes()
    assert first == second
    assert b"1970-01-01 00:00:00 UTC" in first
