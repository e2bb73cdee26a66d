"""The registry of verification cases (in the manner of Dedalus's test registry).

A :class:`Case` names what is checked, against which reference (with its
source), by which metric and within which tolerance (with the reason for that
number).  Its ``compute`` function returns :class:`Measurement` s; ``Case.run()``
times it and turns them into :class:`~verification.records.Record` s, judged
against the tolerance and stamped with the code and derivation hashes.

    from verification.registry import cases
    records = [r for case in cases(area="benchmark") for r in case.run()]

The cases live in :mod:`verification.cases`, one module per area, named as the
area (an area's module may import a module of its own, ``<area>_<topic>``, e.g.
``mms_dynamic``); every case's name starts with ``<area>.``.  Areas (:data:`AREAS`):

``ledger``      the derivation chain agrees with itself: ledger statuses, the
                generated code against the SymPy expressions, its regeneration;
``mms``         manufactured solutions and observed orders of the solvers;
``limits``      solver results in limits with closed forms (the catenary, Euler,
                the elastica, Greenhill, the helix), with their curves;
``invariance``  results that must not change under a change of frame, mesh or model;
``hard``        stress cases (near-singular, strongly non-linear);
``benchmark``   the closed-form references of :mod:`verification.references`,
                each reproduced a second way;
``dynamics``    linear dynamics and stability: natural frequencies, divergence
                and flutter thresholds, modes of real risers; the time-domain
                solver against them;
``waves``       the linear-wave model: dispersion, kinematics (symbolic and generated),
                irregular seas (H_s, Welch spectrum, seeds), Morison loads on a rigid cylinder;
``speed``       work-precision and timing data against peers measured in the
                same run (targets judged ``at_least``/``at_most``; curve points
                are ``sense="info"`` data, never timed assertions).

``riser verify [-k PATTERN] [--area AREA]`` runs them (:mod:`verification.runner`).
"""
from __future__ import annotations

import dataclasses
import fnmatch
import functools
import importlib
import time
from typing import Callable, Sequence

from .records import SENSES, Record, code_hash, derivation_hash, within_tolerance

AREAS = ("ledger", "mms", "limits", "invariance", "hard", "benchmark", "dynamics", "waves", "speed")

#: The case modules, one per area (``verification.cases.<area>``), each registering its
#: cases on import (Dedalus-style).  A listed module that cannot be imported is an
#: error: a case silently missing from the report would look like a case that passed.
CASE_MODULES = tuple(f"verification.cases.{area}" for area in AREAS)


def verify_command(name: str) -> str:
    """The shell command that reproduces the records of the case ``name``."""
    return f"riser verify -k '{name}' --force"


@dataclasses.dataclass(frozen=True)
class Measurement:
    """One number a case's ``compute`` returns; None fields take the case's value.

    Attributes
    ----------
    value : float
        The measured number.
    reference : float or None
        What it is compared with.
    variant, metric, units : str or None
        Override the case's for this number.
    tolerance : float or None
        Overrides the case's tolerance (the reason must then be in ``details``).
    sense : str or None
        Overrides the case's sense (:data:`verification.records.SENSES`).
    relative : bool or None
        Overrides whether the tolerance is relative to |reference|.
    details : dict
        JSON-ready extra information.
    """

    value: float
    reference: float | None
    variant: str | None = None
    metric: str | None = None
    units: str | None = None
    tolerance: float | None = None
    sense: str | None = None
    relative: bool | None = None
    details: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Case:
    """A verification case.

    Attributes
    ----------
    name : str
        Unique, dotted, starting with the area (e.g. ``"benchmark.heavy_column.chebyshev"``).
    area : str
        One of :data:`AREAS`.
    variant : str
        The generated variant it exercises, or what it is about (``"reference"``).
    reference : str
        What the values are compared with, and its source.
    metric : str
        What the values measure.
    tolerance : float
        Allowed |value - reference| (times |reference| when ``relative``).
    tolerance_reason : str
        Why the tolerance is that number.
    compute : callable () -> list of Measurement
        Does the work.
    relative : bool
        The tolerance is relative to |reference|.
    sense : str
        ``"two_sided"`` (default), ``"at_least"``, ``"at_most"`` or ``"info"``
        (:func:`verification.records.within_tolerance`).
    units : str
        SI units of the values ("" dimensionless).
    quick : bool
        Runs in a few seconds (the test suite runs the quick cases).
    time_limit : float or None
        Wall-time limit (s) of a case known to run longer than the runner's default
        (:data:`verification.runner.CASE_TIME_LIMIT`): the larger of the two applies.
    """

    name: str
    area: str
    variant: str
    reference: str
    metric: str
    tolerance: float
    tolerance_reason: str
    compute: Callable[[], Sequence[Measurement]]
    relative: bool = False
    sense: str = "two_sided"
    units: str = ""
    quick: bool = True
    time_limit: float | None = None

    def __post_init__(self):
        if self.area not in AREAS:
            raise ValueError(f"case {self.name!r}: area {self.area!r} is not one of {AREAS}")
        if not self.tolerance_reason.strip():
            raise ValueError(f"case {self.name!r}: the tolerance needs a reason")
        if self.sense not in SENSES:
            raise ValueError(f"case {self.name!r}: sense {self.sense!r} is not one of {SENSES}")
        if not self.tolerance >= 0.0:
            raise ValueError(f"case {self.name!r}: tolerance must be >= 0, got {self.tolerance!r}")

    @property
    def command(self) -> str:
        """The shell command that reproduces this case's records."""
        return verify_command(self.name)

    def parameters(self) -> dict:
        """What the case is, as JSON-ready data: every field but ``compute``, and
        ``compute``'s identity (module, qualified name, and the arguments of a
        ``functools.partial``).  With the code and derivation hashes this is the
        key under which :mod:`verification.runner` reuses the case's records."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "compute"}
        return {**fields, "compute": _callable_identity(self.compute)}

    def run(self) -> list[Record]:
        """Compute the measurements and return them as judged, stamped records."""
        start = time.perf_counter()
        measurements = list(self.compute())
        wall_time = time.perf_counter() - start
        source_hash = code_hash()
        return [self._record(m, wall_time, source_hash) for m in measurements]

    def _record(self, m: Measurement, wall_time: float, source_hash: str) -> Record:
        tolerance = self.tolerance if m.tolerance is None else m.tolerance
        variant = self.variant if m.variant is None else m.variant
        value = float(m.value)
        reference = None if m.reference is None else float(m.reference)
        sense = self.sense if m.sense is None else m.sense
        relative = self.relative if m.relative is None else m.relative
        # What the case compares with, and why its tolerance is that number, go with every record
        # (the report shows them); a measurement's own tolerance brings its own reason.
        own = {"case_reference": self.reference}
        if m.tolerance is None:
            own["tolerance_reason"] = self.tolerance_reason
        details = {"comparison": "relative" if relative else "absolute", "sense": sense,
                   "command": self.command, **own, **m.details}
        return Record(
            area=self.area, case=self.name, variant=variant, metric=self.metric if m.metric is None else m.metric,
            value=value, reference=reference, tolerance=float(tolerance),
            passed=within_tolerance(value, reference, tolerance, relative, sense),
            wall_time=wall_time, units=self.units if m.units is None else m.units,
            details=details, code_hash=source_hash,
            derivation_hash=derivation_hash(variant if variant in _generated_names() else None),
        )


def _callable_identity(fn) -> str:
    """A stable text for a callable: ``module:qualname``, with a partial's arguments
    (``repr`` of numbers, strings and tuples is stable; no memory addresses)."""
    if isinstance(fn, functools.partial):
        args = ", ".join([*map(repr, fn.args), *(f"{k}={v!r}" for k, v in sorted(fn.keywords.items()))])
        return f"partial({_callable_identity(fn.func)}, {args})"
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', type(fn).__name__)}"


@functools.lru_cache(maxsize=1)
def _generated_names() -> frozenset:
    import generated
    return frozenset(generated.VARIANTS)


#: Every registered case, in registration order (complete after
#: :func:`load_case_modules`; :func:`cases` calls it).
CASES: list[Case] = []


def register(case: Case) -> Case:
    """Add ``case`` to :data:`CASES` (names must be unique); returns it."""
    if any(c.name == case.name for c in CASES):
        raise ValueError(f"a case named {case.name!r} is already registered")
    CASES.append(case)
    return case


def cases(pattern: str | None = None, area: str | None = None) -> list[Case]:
    """The registered cases whose name matches ``pattern`` and whose area is ``area``.

    ``pattern`` is a shell glob (``fnmatch``: ``*``, ``?``, ``[...]``) on the name;
    without glob characters it is the exact name of a case if one has it, else
    a substring.  None selects all.
    """
    if area is not None and area not in AREAS:
        raise ValueError(f"area {area!r} is not one of {AREAS}")
    load_case_modules()
    exact = [c for c in CASES if c.name == pattern and (area is None or c.area == area)]
    if exact:
        return exact
    if pattern is not None and not any(ch in pattern for ch in "*?["):
        pattern = f"*{pattern}*"
    return [c for c in CASES
            if (area is None or c.area == area)
            and (pattern is None or fnmatch.fnmatchcase(c.name, pattern))]


_case_modules_loaded = False


def load_case_modules() -> None:
    """Import every module of :data:`CASE_MODULES` (once), so that all cases are registered.

    Called by :func:`cases`, not at import of this module: a case module imports
    this one, and loading the others from here while that module is still being
    initialised would hand them a half-built module (a circular import).
    """
    global _case_modules_loaded
    if _case_modules_loaded:
        return
    _case_modules_loaded = True
    for name in CASE_MODULES:
        importlib.import_module(name)
