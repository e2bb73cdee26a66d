"""The built report in a real browser (headless Chromium): images load, sections are there,
no formula is clipped (on screen or on paper), no errors.

Runs wherever Chromium is installed (``make browser`` installs Debian's
``chromium``).  Outside CI a machine without it skips these tests; under
``CI=true`` a missing browser is a failure, so the check cannot silently vanish.
"""
from __future__ import annotations

import io
import os
import re

import pytest

from report import browser
from report import build as B
from riser import cli
from verification.records import write_records

from report_fixtures import long_ledger_records, records

SECTIONS = ["dashboard", "ledger", "mms", "limits", "dynamics", "waves", "speed", "hard", "variants", "other"]


@pytest.fixture(scope="module")
def chromium():
    path = browser.find_chromium()
    if path is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true but chromium is missing: `make browser` (apt-get install -y chromium) must run first")
        pytest.skip("chromium not installed (make browser installs it)")
    return path


@pytest.fixture
def built(install_fake_ledger, tmp_path):
    """index.html of the synthetic records (every convention, with figures) and a small fake ledger."""
    import sympy as sp
    from derivation.ledger import LedgerEntry
    a, theta = sp.symbols("a theta", real=True)
    install_fake_ledger(lambda: [LedgerEntry("II.1", "II.1", "balance", "verified", sp.Eq(a, sp.cos(theta)),
                                             sp.Eq(a, sp.cos(theta)))], "_riser_test_fake_ledger_browser")
    path = write_records(tmp_path / "records" / "latest.jsonl", records())
    return B.build_report(tmp_path / "build", records=path), path


def test_report_loads_in_chromium_without_errors(chromium, built):
    index, _ = built
    html = index.read_text(encoding="utf-8")
    check = browser.inspect_page(index)
    assert check.title.startswith("Riser Workbench")
    assert check.sections == SECTIONS
    assert len(check.images) == html.count("<img ") >= 8
    assert check.broken_images == []
    assert all(i["natural_width"] > 100 for i in check.images)
    assert check.errors == []


@pytest.fixture
def long_formulas(tmp_path):
    """index.html of a ledger whose formulas are as long as the seed's longest."""
    recs = long_ledger_records()
    section = B.Section(name="ledger", title="Ledger", template="ledger.html.j2",
                        load=lambda record_set: {"ledger": recs, "records": []},
                        prepare=B.SECTIONS["ledger"].prepare, command="riser ledger --json")
    return B.build_report(tmp_path / "long", sections=[section], records=B.RecordSet([], {}, None, "test")), recs


@pytest.mark.parametrize("media, width", [("screen", 1280), ("screen", 900), ("print", None)])
def test_no_formula_is_clipped(chromium, long_formulas, media, width):
    """Long sums wrap, wide matrices scroll on screen, and on paper everything fits the page."""
    index, recs = long_formulas
    check = browser.inspect_page(index, media=media, width=width)
    assert check.media == media
    # printed and derived of each row, and the one exact form
    assert len(check.formulas) == 2 * len(recs) + 1
    assert {f["eq"] for f in check.formulas} == {r["eq"] for r in recs}
    assert check.clipped_formulas == [], [f["reason"] for f in check.formulas if f["clipped"]]
    assert check.errors == []


def test_the_check_sees_clipped_formulas(chromium, tmp_path):
    # Guard the guard: content hidden by its own box, by a container, or running
    # past its cell is clipped; a box that scrolls is not, except on paper.
    wide = '<span style="display:inline-block;width:900px">x</span>'
    page = tmp_path / "clipped.html"
    page.write_text(
        '<!DOCTYPE html><html><head><title>clipped</title></head><body><table style="table-layout:fixed;width:600px">'
        f'<tr id="eq-II.1"><td data-label="derived"><div class="formula" style="overflow:hidden">{wide}</div></td></tr>'
        f'<tr id="eq-II.2"><td data-label="derived"><div style="overflow:hidden"><div class="formula">{wide}</div>'
        '</div></td></tr>'
        f'<tr id="eq-II.3"><td data-label="derived"><div class="formula">{wide}</div></td></tr>'
        f'<tr id="eq-II.4"><td data-label="derived"><div class="formula" style="overflow-x:auto">{wide}</div></td></tr>'
        '<tr id="eq-II.5"><td data-label="derived"><div class="formula">short</div></td></tr>'
        '</table></body></html>')
    screen = browser.inspect_page(page, width=1200)
    assert screen.clipped_formulas == ["II.1 derived", "II.2 derived", "II.3 derived"]
    assert "overflow-x hidden" in screen.formulas[0]["reason"]
    on_paper = browser.inspect_page(page, media="print")
    assert on_paper.clipped_formulas == ["II.1 derived", "II.2 derived", "II.3 derived", "II.4 derived"]
    with pytest.raises(ValueError, match="media"):
        browser.inspect_page(page, media="tv")


def test_the_check_sees_broken_images_and_console_errors(chromium, tmp_path):
    # Guard the guard: a page with a broken image and a script error must be caught.
    page = tmp_path / "bad.html"
    page.write_text('<!DOCTYPE html><html><head><title>bad</title></head><body>'
                    '<section id="a"><img src="data:image/png;base64,AAAA" alt="broken"></section>'
                    '<script>console.error("boom from the page"); undefinedFunction();</script></body></html>')
    check = browser.inspect_page(page)
    assert [i["alt"] for i in check.broken_images] == ["broken"]
    assert any("boom from the page" in e for e in check.errors)
    assert any("undefinedFunction" in e for e in check.errors)
    assert check.sections == ["a"]


def test_riser_report_pdf(chromium, built, tmp_path):
    _, records_path = built
    out, err = io.StringIO(), io.StringIO()
    code = cli.run(["report", "--records", str(records_path), "--out", str(tmp_path / "pdf"), "--pdf"], out, err)
    assert code == 0, err.getvalue()
    pdf = tmp_path / "pdf" / "index.pdf"
    assert pdf.read_bytes().startswith(b"%PDF") and pdf.stat().st_size > 50_000
    assert f"wrote {pdf}" in out.getvalue()
    # one page or more per section at least: the PDF is the whole report, not a blank page
    assert len(re.findall(rb"/Type\s*/Page\b", pdf.read_bytes())) >= 5


def test_missing_chromium_is_one_line(monkeypatch, tmp_path):
    monkeypatch.setattr(browser, "find_chromium", lambda: None)
    with pytest.raises(browser.BrowserError, match="make browser"):
        browser.print_pdf(tmp_path / "x.html", tmp_path / "x.pdf")
