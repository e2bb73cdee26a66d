"""The equation ledger as a whole: every numbered equation of the seed, each status earned."""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
import sympy as sp

from derivation import ledger

SEED = Path(__file__).resolve().parents[1].parent / "shared" / "seed" / "000_03348d3e98ef1ae5.txt"
ENTRIES = ledger.all_entries()


def seed_equation_numbers(text: str) -> set[str]:
    """Every equation tag of the OCR text: '(II.50b)', '(\\text{II.15.1})', '\\tag{B.27}'."""
    tags = set(re.findall(r"\((?:\\text\{)?((?:II|A|B|C)\.\d+(?:\.\d+|[a-z])?)\}?\)", text))
    tags |= set(re.findall(r"\\tag\{((?:II|A|B|C)\.\d+)\}", text))
    return tags


@pytest.mark.skipif(not SEED.is_file(), reason=f"seed text not found at {SEED}")
def test_every_numbered_equation_of_the_seed_has_an_entry():
    numbers = seed_equation_numbers(SEED.read_text(encoding="utf-8"))
    assert len(numbers) > 200, "the tag pattern no longer reads the seed"
    missing = sorted(numbers - {e.eq for e in ENTRIES}, key=ledger.seed_order)
    assert not missing, f"equations without a ledger entry: {missing}"


def test_every_range_of_the_issue_is_covered():
    """II.1-II.133, A.1-A.19, B.1-B.28, C.1-C.21 (independent of the seed file's presence)."""
    have = {e.eq.split(".")[0] + "." + re.match(r"\d+", e.eq.split(".")[1]).group() for e in ENTRIES}
    for chapter, last in (("II", 133), ("A", 19), ("B", 28), ("C", 21)):
        missing = [f"{chapter}.{k}" for k in range(1, last + 1) if f"{chapter}.{k}" not in have]
        assert not missing, missing


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.eq for e in ENTRIES])
def test_status_is_what_the_comparison_says(entry):
    ledger.validate_entry(entry)


def test_every_corrected_row_of_the_generated_systems_has_its_reading():
    """A corrected entry without a reading only needs printed and derived to differ, so an edit of
    the derivation that changes it goes unseen (doubling Delta^eta in II.94 left every status as it
    was); the equations the generated systems are made of each carry the corrected reading."""
    from derivation.first_order import SOURCES_2D, SOURCES_3D

    rows = set(SOURCES_3D.values()) | set(SOURCES_2D.values()) | {"II.94", "II.50"}
    missing = [e.eq for e in ENTRIES if e.eq in rows and e.status == "corrected" and e.reading is None]
    assert not missing, missing


def test_a_corrected_reading_that_the_derivation_no_longer_gives_is_refused():
    a, b, c = sp.symbols("a b c", real=True)
    entry = ledger.LedgerEntry("II.2", "II.8", "a sign", "corrected", sp.Eq(a, b - c), sp.Eq(a, b + 2 * c),
                               "Sign of c.", reading=sp.Eq(a, b + c))
    with pytest.raises(AssertionError, match="II.2: the corrected reading and the derived form differ"):
        ledger.validate_entry(entry)
    ledger.validate_entry(dataclasses.replace(entry, derived=sp.Eq(a, b + c)))
    with pytest.raises(ValueError, match="only a corrected entry has a corrected `reading`"):
        dataclasses.replace(entry, status="verified")


def test_known_corrections_are_found():
    """Slips a careful reader finds in the seed; the derivation must flag each one."""
    corrected = {e.eq for e in ENTRIES if e.status == "corrected"}
    for eq in ("II.50b", "II.109", "II.127", "II.128", "A.14", "A.15"):
        assert eq in corrected, eq


@pytest.mark.slow
def test_records_have_the_keys_of_the_json_output(tmp_path, monkeypatch):
    monkeypatch.setenv("RISER_CACHE", str(tmp_path))
    recs = ledger.records()
    assert [r["eq"] for r in recs] == [e.eq for e in ENTRIES]
    for r in recs:
        assert {"eq", "status", "printed", "derived", "note"} <= set(r)
        assert r["status"] in ledger.STATUSES
        assert r["derived"], r["eq"]
    # The second call reads the cache written by the first and gives the same records.
    assert ledger.records() == recs
