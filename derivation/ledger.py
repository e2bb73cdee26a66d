"""The equation ledger: every numbered equation of the seed, printed beside derived.

Each derivation module exposes ``ledger_entries() -> list[LedgerEntry]`` for the
equations of its part of the seed.  :func:`all_entries` collects them in the seed's
order; :func:`check_entry` decides, by computation, whether the printed form (our
best reading of the OCR, typed as SymPy) agrees with the derived one, and
:func:`validate_entry` refuses a status that the computation contradicts:

* ``verified``      printed and derived agree;
* ``corrected``     they do not; ``note`` says why (a sign, an index, an OCR slip,
                    an error of the paper) and ``derived`` is what the code uses;
* ``approximation`` printed and derived agree, and the *exact* relation
                    (``exact``) reduces to them when the small quantities named in
                    ``limit`` vanish; ``note`` names the neglected term;
* ``definition``    the equation defines a symbol; printed and derived agree.

Agreement of two relations means: their residuals (lhs - rhs) are proportional by
a constant factor, checked symbolically where a cheap canonicalisation proves it
and otherwise numerically at seeded random points (the method is recorded).
"""
from __future__ import annotations

import dataclasses
import functools
import importlib
import re
from typing import Any, Iterable

import numpy as np
import sympy as sp

from . import symbols as S

STATUSES = ("verified", "corrected", "approximation", "definition")

#: Modules that contribute ledger entries, in the seed's order.
LEDGER_MODULES = (
    "derivation.balance",
    "derivation.rotation",
    "derivation.kinematics",
    "derivation.compatibility",
    "derivation.angular_momentum",
    "derivation.internal_flow",
    "derivation.reduced",
    "derivation.first_order",
    "derivation.appendix_a",
    "derivation.appendix_b",
    "derivation.appendix_c",
)


@dataclasses.dataclass(frozen=True)
class LedgerEntry:
    """One numbered equation of the seed.

    Attributes
    ----------
    eq : str
        The seed's number without parentheses, e.g. ``"II.50b"``, ``"A.14"``.
    section : str
        Where it stands, e.g. ``"II.8"`` or ``"App. A"``.
    title : str
        A few words on what it says.
    status : str
        One of :data:`STATUSES`.
    printed : sympy relation
        The equation as printed (best reading of the OCR).  A relation is a
        ``sympy.Eq``, a ``sympy.Matrix`` equation ``Eq(Matrix, Matrix)``, or a
        tuple of ``Eq``; ``None`` where nothing legible is printed.
    derived : sympy relation
        The same equation as the derivation gives it (same shape as ``printed``).
    note : str
        Why the status holds: the correction, the neglected term, the definition.
    exact : sympy relation or None
        For ``approximation``: the relation before the approximation.
    limit : dict or None
        For ``approximation``: substitutions (small quantity -> 0) under which
        ``exact`` reduces to ``derived``.
    reading : sympy relation or None
        For ``corrected``: the printed equation with the correction the note names made,
        typed apart from the derivation; it must agree with ``derived``.  Without it a
        corrected entry only requires printed and derived to differ, and an edit of the
        derivation that changes such an equation leaves its status standing.
    """

    eq: str
    section: str
    title: str
    status: str
    printed: Any
    derived: Any
    note: str = ""
    exact: Any = None
    limit: dict | None = None
    reading: Any = None

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"ledger entry {self.eq}: status {self.status!r} is not one of {STATUSES}")
        if self.status in ("corrected", "approximation") and not self.note:
            raise ValueError(f"ledger entry {self.eq}: status {self.status} needs a note saying why")
        if self.status == "approximation" and (self.exact is None or not self.limit):
            raise ValueError(f"ledger entry {self.eq}: an approximation needs `exact` and `limit`")
        if self.reading is not None and self.status != "corrected":
            raise ValueError(f"ledger entry {self.eq}: only a corrected entry has a corrected `reading`")


@dataclasses.dataclass(frozen=True)
class CheckResult:
    """Outcome of comparing two relations: ``agree`` and the ``method`` that decided it."""

    agree: bool
    method: str  # "symbolic" or "numeric"
    detail: str = ""
    #: A corrected entry's reading against derived: None without a reading, else whether they agree.
    reading_agrees: bool | None = None
    reading_detail: str = ""


# ----------------------------------------------------------------------------
# comparison of relations
# ----------------------------------------------------------------------------
def _residuals(rel) -> list[sp.Expr]:
    """Flatten a relation into a list of residual expressions lhs - rhs."""
    if rel is None:
        return []
    if isinstance(rel, (tuple, list)):
        out: list[sp.Expr] = []
        for r in rel:
            out.extend(_residuals(r))
        return out
    if isinstance(rel, sp.Equality):
        lhs, rhs = rel.lhs, rel.rhs
        if isinstance(lhs, sp.MatrixBase) or isinstance(rhs, sp.MatrixBase):
            d = sp.Matrix(lhs) - sp.Matrix(rhs)
            return list(d)
        return [lhs - rhs]
    if isinstance(rel, sp.MatrixBase):
        return list(rel)
    if isinstance(rel, sp.Expr):
        return [rel]
    raise TypeError(f"cannot read a relation from {type(rel).__name__}")


def _freeze_functions(exprs: list[sp.Expr]) -> tuple[list[sp.Expr], list[sp.Symbol]]:
    """Replace derivatives and applied functions by plain symbols (for numeric evaluation)."""
    repl: dict[sp.Basic, sp.Symbol] = {}
    derivs = set()
    funcs = set()
    for ex in exprs:
        derivs |= ex.atoms(sp.Derivative)
        funcs |= {f for f in ex.atoms(sp.Function) if isinstance(f.func, sp.core.function.UndefinedFunction)}
    # Longest derivatives first so that a derivative is not broken into its function.
    for i, d in enumerate(sorted(derivs, key=lambda d: (-sp.count_ops(d) - len(d.variables), sp.srepr(d)))):
        repl[d] = sp.Dummy(f"d{i}", real=True)
    out = [ex.subs(repl) for ex in exprs]
    repl2 = {f: sp.Dummy(f"f{i}", real=True) for i, f in enumerate(sorted(funcs, key=sp.srepr))}
    out = [ex.subs(repl2) for ex in out]
    syms = sorted(set().union(*[ex.free_symbols for ex in out]) if out else set(), key=lambda s_: s_.name)
    return out, syms


def _symbolic_zero(expr: sp.Expr) -> bool:
    """Cheap canonicalisation: expand (with trig expansion); True when it proves zero."""
    if expr == 0:
        return True
    try:
        ex = sp.expand(sp.expand_trig(expr))
        if ex == 0:
            return True
        return sp.simplify(ex) == 0 if sp.count_ops(ex) < 200 else False
    except (TypeError, ValueError, NotImplementedError):
        return False


def _numeric_proportional(a_list, b_list, seed: int = 20251213, npts: int = 7) -> tuple[bool, str]:
    """Are the residual vectors a and b proportional by one constant at random points?"""
    exprs, syms = _freeze_functions(list(a_list) + list(b_list))
    n = len(a_list)
    f = sp.lambdify(syms, exprs, modules="numpy")
    rng = np.random.default_rng(seed)
    # Values in [0.2, 1.2]: positive (square roots, logs), away from theta = pi/2.
    vals = rng.uniform(0.2, 1.2, size=(npts, len(syms)))
    A = np.empty((npts, n))
    B = np.empty((npts, n))
    for k in range(npts):
        r = np.array(f(*vals[k]), dtype=float).reshape(-1)
        A[k], B[k] = r[:n], r[n:]
    scale = max(np.max(np.abs(A)), np.max(np.abs(B)), 1e-300)
    tol = 1e-9 * scale
    if np.max(np.abs(B)) <= tol:
        ok = np.max(np.abs(A)) <= tol
        return ok, "both residuals vanish" if ok else "derived vanishes, printed does not"
    i = np.unravel_index(np.argmax(np.abs(B)), B.shape)
    k = A[i] / B[i]
    if k == 0:
        return False, "printed residual vanishes where derived does not"
    err = np.max(np.abs(A - k * B))
    ok = err <= tol * max(1.0, abs(k))
    return ok, f"max |printed - {k:.6g}*derived| = {err:.3e} (scale {scale:.3e})"


def compare(printed, derived) -> CheckResult:
    """Decide whether two relations agree (residuals proportional by one constant)."""
    # doit(): a derivative of a product of known factors, e.g. (GI Omega)_s, is evaluated.
    a = [sp.sympify(r).doit() for r in _residuals(printed)]
    b = [sp.sympify(r).doit() for r in _residuals(derived)]
    if len(a) != len(b):
        return CheckResult(False, "symbolic", f"{len(a)} printed components vs {len(b)} derived")
    if not a:
        return CheckResult(False, "symbolic", "nothing printed to compare")
    if all(_symbolic_zero(x - y) for x, y in zip(a, b)) or all(_symbolic_zero(x + y) for x, y in zip(a, b)):
        return CheckResult(True, "symbolic", "difference expands to zero")
    ok, detail = _numeric_proportional(a, b)
    return CheckResult(bool(ok), "numeric", detail)


@functools.lru_cache(maxsize=None)
def _check_cached(eq: str) -> CheckResult:
    return check_entry(entry(eq))


def check_entry(e: LedgerEntry) -> CheckResult:
    """Compare printed with derived for one entry (and exact with derived for approximations)."""
    if e.printed is None:
        return CheckResult(False, "symbolic", "nothing legible printed")
    res = compare(e.printed, e.derived)
    if e.status == "approximation" and res.agree:
        exact_lim = _subs_relation(e.exact, e.limit)
        res2 = compare(exact_lim, e.derived)
        if not res2.agree:
            return CheckResult(False, res2.method, "exact relation does not reduce to derived: " + res2.detail)
    if e.reading is not None:
        res3 = compare(e.reading, e.derived)
        detail = res3.detail.replace("printed", "reading")  # the comparison names its first relation "printed"
        return dataclasses.replace(res, reading_agrees=res3.agree, reading_detail=f"{res3.method}: {detail}")
    return res


def _subs_relation(rel, subs: dict):
    if isinstance(rel, (tuple, list)):
        return type(rel)(_subs_relation(r, subs) for r in rel)
    return rel.subs(subs).doit()


def validate_entry(e: LedgerEntry) -> CheckResult:
    """Check that the declared status is what the computation says; raise otherwise."""
    res = check_entry(e)
    expect_agree = e.status in ("verified", "approximation", "definition")
    if res.agree != expect_agree:
        raise AssertionError(
            f"ledger entry {e.eq}: status {e.status!r} but printed and derived "
            f"{'agree' if res.agree else 'differ'} ({res.method}: {res.detail})"
        )
    if res.reading_agrees is False:
        raise AssertionError(f"ledger entry {e.eq}: the corrected reading and the derived form differ "
                             f"({res.reading_detail})")
    return res


# ----------------------------------------------------------------------------
# collection and output
# ----------------------------------------------------------------------------
_KEY = re.compile(r"^(II|A|B|C)\.(\d+)(.*)$")
_CHAPTER_ORDER = {"II": 0, "A": 1, "B": 2, "C": 3}


def seed_order(eq: str) -> tuple:
    """Sort key following the seed: II.1 < II.15 < II.15.1 < II.50a < II.50b < A.1 < ..."""
    m_ = _KEY.match(eq)
    if not m_:
        raise ValueError(f"not a seed equation number: {eq!r}")
    chap, num, rest = m_.groups()
    return (_CHAPTER_ORDER[chap], int(num), rest)


@functools.lru_cache(maxsize=1)
def all_entries() -> tuple[LedgerEntry, ...]:
    """Every ledger entry from :data:`LEDGER_MODULES`, in the seed's order."""
    entries: list[LedgerEntry] = []
    for mod in LEDGER_MODULES:
        entries.extend(importlib.import_module(mod).ledger_entries())
    seen: dict[str, str] = {}
    for e_ in entries:
        if e_.eq in seen:
            raise ValueError(f"ledger entry {e_.eq} is defined twice")
        seen[e_.eq] = e_.eq
    return tuple(sorted(entries, key=lambda e_: seed_order(e_.eq)))


def entry(eq: str) -> LedgerEntry:
    """The ledger entry numbered ``eq`` (e.g. ``"II.50b"``)."""
    for e_ in all_entries():
        if e_.eq == eq:
            return e_
    raise KeyError(f"no ledger entry {eq!r}")


# --- display ------------------------------------------------------------------
_SUB_NAMES = {"s": "s", "t": "t"}


def _display_map(exprs: Iterable[sp.Basic]) -> tuple[dict, dict]:
    """Replacement of fields/derivatives by symbols plus a LaTeX name for each symbol."""
    repl: dict[sp.Basic, sp.Symbol] = {}
    names: dict[sp.Symbol, str] = {}
    derivs, funcs = set(), set()
    for ex in exprs:
        if isinstance(ex, sp.Basic):
            derivs |= ex.atoms(sp.Derivative)
            funcs |= {f for f in ex.atoms(sp.Function) if isinstance(f.func, sp.core.function.UndefinedFunction)}
    for i, d in enumerate(sorted(derivs, key=sp.srepr)):
        base = d.expr
        fname = base.func.__name__ if isinstance(base, sp.Function) else str(base)
        tex = S.DISPLAY.get(fname) or sp.latex(sp.Symbol(fname))
        sub = "".join(_SUB_NAMES.get(str(v), str(v)) * int(n) for v, n in d.variable_count)
        sym = sp.Symbol(f"_d{i}")
        repl[d] = sym
        names[sym] = f"{{{tex}}}_{{{sub}}}"
    for i, f in enumerate(sorted(funcs, key=sp.srepr)):
        fname = f.func.__name__
        sym = sp.Symbol(f"_f{i}")
        repl[f] = sym
        names[sym] = S.DISPLAY.get(fname) or sp.latex(sp.Symbol(fname))
    for name, tex in S.DISPLAY.items():
        names[sp.Symbol(name, real=True)] = tex
        names[sp.Symbol(name, positive=True)] = tex
        names[sp.Symbol(name)] = tex
    return repl, names


def to_latex(rel) -> str:
    """LaTeX of a relation in the seed's notation (subscript s, t for derivatives)."""
    if rel is None:
        return ""
    if isinstance(rel, (tuple, list)):
        return r",\quad ".join(to_latex(r) for r in rel)
    atoms = [rel] if not isinstance(rel, sp.Equality) else [rel.lhs, rel.rhs]
    flat = []
    for a in atoms:
        flat.extend(list(a) if isinstance(a, sp.MatrixBase) else [a])
    repl, names = _display_map(flat)

    def one(x):
        x = x.xreplace(repl) if isinstance(x, sp.Basic) else x
        return sp.latex(x, symbol_names=names, mat_delim="[")

    if isinstance(rel, sp.Equality):
        return f"{one(rel.lhs)} = {one(rel.rhs)}"
    return one(rel)


def difference_terms(printed, derived) -> list:
    """What differs between two relations: the residuals (lhs - rhs) printed - derived, component by
    component, expanded (with trigonometric expansion), with the sign of ``derived`` that
    leaves fewer terms (a relation may be written either way round).  Empty when they have
    different shapes; all zero when they are equal (a proportional pair by another factor
    still shows its difference)."""
    a = [sp.sympify(r).doit() for r in _residuals(printed)]
    b = [sp.sympify(r).doit() for r in _residuals(derived)]
    if not a or len(a) != len(b):
        return []
    best = None
    for sign in (1, -1):
        d = [sp.expand(sp.expand_trig(x - sign * y)) for x, y in zip(a, b)]
        ops = sum(sp.count_ops(x) for x in d)
        if best is None or ops < best[0]:
            best = (ops, d)
    return best[1]


def difference_latex(terms: list) -> str:
    """LaTeX of :func:`difference_terms` (one expression, or a column for several components)."""
    if not terms:
        return ""
    return to_latex(terms[0] if len(terms) == 1 else sp.ImmutableMatrix(terms))  # immutable: a Basic, its fields renamed


def contradiction(rec: dict) -> str:
    """The one-line reason a record's status is contradicted by its comparison, or ``""``.

    A ``verified``, ``approximation`` or ``definition`` entry needs printed and derived to
    agree, a ``corrected`` one needs them to differ and its corrected reading, where it has
    one, to agree with derived (:func:`validate_entry` for a record)."""
    expect_agree = rec["status"] in ("verified", "approximation", "definition")
    if bool(rec.get("agree")) == expect_agree:
        if rec.get("reading_agree") is False:
            return (f"ledger entry {rec['eq']} ({rec['section']}): status 'corrected' but its corrected reading "
                    f"and the derived form differ ({rec.get('reading_detail', '')}); reading - derived (lhs - rhs) "
                    f"= {rec.get('reading_difference', '')}")
        return ""
    said = "agree" if rec.get("agree") else "differ"
    what = f"; printed - derived (lhs - rhs) = {rec['difference']}" if rec.get("difference") else ""
    return (f"ledger entry {rec['eq']} ({rec['section']}): status {rec['status']!r} but printed and derived "
            f"{said} ({rec.get('check', '')}: {rec.get('check_detail', '')}){what}")


def to_record(e: LedgerEntry) -> dict:
    """A JSON-ready record of one entry (keys: eq, section, title, status, printed,
    derived, note, agree, check, check_detail, difference, exact, reading, reading_agree,
    reading_detail, reading_difference).  ``difference`` is the LaTeX of printed - derived
    (:func:`difference_terms`) where they disagree, else ``""``; ``reading_agree`` is None
    without a corrected reading, else whether it agrees with derived (``reading_difference``
    says how not)."""
    res = _check_cached(e.eq)
    diff = "" if res.agree or e.printed is None else difference_latex(difference_terms(e.printed, e.derived))
    off = "" if res.reading_agrees is not False else difference_latex(difference_terms(e.reading, e.derived))
    return {
        "eq": e.eq,
        "section": e.section,
        "title": e.title,
        "status": e.status,
        "printed": to_latex(e.printed),
        "derived": to_latex(e.derived),
        "exact": to_latex(e.exact) if e.exact is not None else "",
        "note": e.note,
        "agree": bool(res.agree),
        "check": res.method,
        "check_detail": res.detail,
        "difference": diff,
        "reading": to_latex(e.reading) if e.reading is not None else "",
        "reading_agree": res.reading_agrees,
        "reading_detail": res.reading_detail,
        "reading_difference": off,
    }


def derivation_source_hash() -> str:
    """The inputs of the ledger: the package's sources (:func:`derivation.source_fingerprint`)
    and the ledger's module list."""
    import hashlib
    from . import source_fingerprint
    return hashlib.sha256((source_fingerprint() + repr(LEDGER_MODULES)).encode()).hexdigest()


def _records_cache_path():
    from .cache import cache_folder
    return cache_folder("ledger") / f"records-{derivation_source_hash()[:16]}.json"


def records(use_cache: bool = True) -> list[dict]:
    """Records of all entries, in the seed's order.

    Building and checking every entry takes tens of seconds, so the records are
    kept in a cache keyed by :func:`derivation_source_hash` (any edit of a
    derivation module, or another SymPy, recomputes them).
    """
    import json
    # Only the project's own ledger modules are hashed into the cache key; a ledger
    # assembled from other modules (a test's fake) is never cached.
    use_cache = use_cache and all(m.startswith("derivation.") for m in LEDGER_MODULES)
    path = _records_cache_path()
    if use_cache and path.is_file():
        return json.loads(path.read_text())
    recs = [to_record(e_) for e_ in all_entries()]
    if use_cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(recs, indent=1, sort_keys=True))
        tmp.replace(path)
    return recs


def counts_by_status(recs: list[dict]) -> dict[str, int]:
    """Number of entries per status, in the order of :data:`STATUSES`."""
    return {st: sum(1 for r in recs if r["status"] == st) for st in STATUSES}
