"""Result records of the verification cases, and their JSON Lines files.

A :class:`Record` is one measured number of one case: tidy data, one row per
(case, variant, metric).  The report only reads records; it never reruns a case.

Each record carries two provenance hashes:

* ``code_hash``: sha256 over the project's source files (``derivation/``,
  ``generated/``, ``solvers/``, ``analysis/``, ``verification/``: every ``*.py``
  and template, path and bytes), so a record can be matched to the code that
  produced it;
* ``derivation_hash``: the ``DERIVATION_HASH`` of the generated module of the
  record's variant; for a record not tied to one variant, sha256 over all
  generated modules' ``name:DERIVATION_HASH`` lines (:func:`derivation_hash`).
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Iterable

from analysis.jsonio import number, to_json
# The hashes live in the analysis layer, so that a sweep's cache (analysis.sweep) is keyed as the records are.
from analysis.provenance import (CODE_FOLDERS, ROOT, SOURCE_PATTERNS, code_hash, derivation_hash,  # noqa: F401
                                 derivation_hashes, source_files)


@dataclasses.dataclass(frozen=True)
class Record:
    """One measured number of a verification case.

    Attributes
    ----------
    case : str
        Name of the case (``verification.registry.Case.name``).
    variant : str
        Generated variant (e.g. ``"static2d"``) or what the number is about
        (e.g. ``"reference"``, ``"ledger"``, ``"P/P_cr=1.5"``).
    metric : str
        What ``value`` measures, e.g. ``"max_rel_diff[rhs]"``.
    value : float
        The measured number, in ``units``.
    reference : float or None
        What it is compared with (None when there is nothing to compare).
    tolerance : float
        Allowed distance |value - reference| (absolute, or relative to
        |reference|: see ``details["comparison"]``).
    passed : bool or None
        Whether the value is within tolerance; None for a record that is data,
        not a claim (``sense="info"``: a point of a work-precision curve, a
        mode shape's period), which the dashboard does not count.
    wall_time : float
        Seconds the case took to compute (shared by the records of one run).
    units : str
        SI units of value and reference ("" for dimensionless).
    details : dict
        JSON-ready extra information (lists, not tuples or arrays).
    code_hash : str
        sha256 of the source files (:func:`code_hash`).
    derivation_hash : str
        DERIVATION_HASH of the variant's generated module (:func:`derivation_hash`).
    area : str
        The case's area (``verification.registry.AREAS``), so that the report
        can group records without importing the registry ("" when unknown).
    """

    case: str
    variant: str
    metric: str
    value: float
    reference: float | None
    tolerance: float
    passed: bool | None
    wall_time: float = 0.0
    units: str = ""
    details: dict = dataclasses.field(default_factory=dict)
    code_hash: str = ""
    derivation_hash: str = ""
    area: str = ""

    def to_json(self) -> str:
        """One line of strict JSON (keys sorted; NumPy converted; NaN and inf as null), by the
        project's encoder :func:`analysis.jsonio.to_json`."""
        return to_json(dataclasses.asdict(self), sort_keys=True)

    @classmethod
    def from_json(cls, line: str) -> "Record":
        """The record written by :meth:`to_json`; unknown keys are an error.

        A null ``value`` (a number that could not be computed, written as null) is
        read back as NaN; a null ``reference`` stays None (nothing to compare with).
        """
        data = json.loads(line)
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"record has unknown keys {unknown}")
        if "value" in data:
            data["value"] = number(data["value"])
        return cls(**data)


def write_records(path: str | Path, records: Iterable[Record]) -> Path:
    """Write ``records`` to ``path`` as JSON Lines (one record per line), replacing it.

    Returns the path.  Non-finite numbers are written as null (strict JSON); a
    null value reads back as NaN (:meth:`Record.from_json`).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [r.to_json() for r in records]
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text("".join(line + "\n" for line in lines), encoding="utf-8")
    tmp.replace(path)
    return path


def read_records(path: str | Path) -> list[Record]:
    """The records of a JSON Lines file written by :func:`write_records` (blank lines skipped)."""
    text = Path(path).read_text(encoding="utf-8")
    return [Record.from_json(line) for line in text.splitlines() if line.strip()]


#: How a value is judged against its reference (:func:`within_tolerance`).
SENSES = ("two_sided", "at_least", "at_most", "info")


def within_tolerance(value: float, reference: float | None, tolerance: float,
                     relative: bool = False, sense: str = "two_sided") -> bool | None:
    """Judge ``value`` against ``reference`` within ``tolerance``.

    ``sense``:

    * ``"two_sided"``: |value - reference| <= bound;
    * ``"at_least"``: value >= reference - bound (e.g. a speed-up of at least 10x);
    * ``"at_most"``: value <= reference + bound (e.g. a slow-down of at most 3x);
    * ``"info"``: not judged, returns None (the record is data, not a claim).

    The bound is ``tolerance``, times |reference| when ``relative``.  A NaN
    value, or a reference of None, never passes a judged comparison.
    """
    if sense not in SENSES:
        raise ValueError(f"sense must be one of {SENSES}, got {sense!r}")
    if sense == "info":
        return None
    if reference is None or math.isnan(value) or math.isnan(reference):
        return False
    bound = tolerance * abs(reference) if relative else tolerance
    if sense == "at_least":
        return value >= reference - bound
    if sense == "at_most":
        return value <= reference + bound
    return abs(value - reference) <= bound
