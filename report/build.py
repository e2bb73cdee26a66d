"""Build the self-contained HTML verification report (``report/build/index.html``).

The report only *reads* result records -- those ``riser verify`` writes
(``results/records/latest.jsonl``, :class:`RecordSet`) and the ledger's -- and
never reruns a case.  Each section is registered here as data (a
:class:`Section`: name, title, a loader that fetches its records from the
record set, a pure ``prepare`` that turns records into the template's data dict
(:mod:`report.sections`), a Jinja2 template under ``report/templates/``, and
the command that reproduces it).  Sections, in page order: dashboard (failures
first), ledger, manufactured solutions, limits, dynamics, speed, hard cases,
model variants, other.  The page template loops over the sections; the section
templates loop over their data and compute nothing.

The page works offline: the CSS is inlined, equations are converted from LaTeX
to MathML here (``latex2mathml``; browsers render MathML Core natively, so no
JavaScript or web fonts are needed), and figures are embedded as base64 data
URIs (:func:`png_data_uri`, :func:`figure_data_uri`).

Adding a section
----------------
Write ``report/templates/<name>.html.j2`` reading ``data``, then::

    register_section(Section(name="...", title="...", template="<name>.html.j2",
                             load=<RecordSet -> its records>,
                             prepare=<records -> dict>, command="riser ..."))
"""
from __future__ import annotations

import base64
import collections
import dataclasses
import datetime as _dt
import html
import importlib
import importlib.metadata
import io
import os
import pkgutil
import platform
import re
import subprocess
from pathlib import Path
from typing import Any, Callable, Iterable

import jinja2
from latex2mathml.converter import convert as _latex_to_mathml
from markupsafe import Markup

PROJECT = "Riser Workbench"
SUBTITLE = ("Patrikalakis & Chryssostomidis, \u201cA Mathematical Model for Compliant Risers\u201d, "
            "MIT Sea Grant 85-17, 1985")
ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = Path(__file__).resolve().parent / "templates"
PAGE_TEMPLATE = "page.html.j2"
STYLESHEET = "report.css"

#: Packages whose versions the header shows (distribution names).
VERSIONED = ("sympy", "numpy", "scipy", "matplotlib", "jinja2", "latex2mathml")

#: The records ``riser verify`` writes and ``riser report`` reads by default.
DEFAULT_RECORDS = ROOT / "results" / "records" / "latest.jsonl"

#: What each ledger status means, shown as the legend of the ledger section.
STATUS_MEANING = {
    "verified": "printed and derived agree",
    "corrected": "they differ; the note says why, and the code uses the derived form",
    "approximation": "printed and derived agree, and the exact relation reduces to them "
                     "when the quantities the note names vanish",
    "definition": "the equation defines a symbol; printed and derived agree",
}


# ----------------------------------------------------------------------------
# sections
# ----------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Section:
    """One section of the report.

    Attributes
    ----------
    name : str
        Registry key and HTML anchor (``id``) of the section.
    title : str
        Heading.
    template : str
        File name under ``report/templates/``; rendered with ``data`` and ``section``.
    load : callable
        ``load(record_set) -> records``: fetches the section's records from the
        :class:`RecordSet` (or, for the ledger, from the derivation's record layer).
    prepare : callable
        ``prepare(records) -> dict``: pure; everything the template shows.  A key
        ``math_failures`` (int), if present, is added to the page's count of
        formulas shown as LaTeX source.
    command : str
        The command that reproduces the section's table or figure.
    """

    name: str
    title: str
    template: str
    load: Callable[[], Any]
    prepare: Callable[[Any], dict]
    command: str


#: The registered sections, in page order.
SECTIONS: "collections.OrderedDict[str, Section]" = collections.OrderedDict()


def register_section(section: Section) -> Section:
    """Add ``section`` to :data:`SECTIONS` (replacing one of the same name)."""
    SECTIONS[section.name] = section
    return section


def select_sections(sections: Iterable[str | Section] | None) -> list[Section]:
    """The sections to build: all registered ones, or the given names/objects.

    Raises
    ------
    KeyError
        For a name that is not registered.
    """
    if sections is None:
        return list(SECTIONS.values())
    out = []
    for s in sections:
        if isinstance(s, Section):
            out.append(s)
        elif s in SECTIONS:
            out.append(SECTIONS[s])
        else:
            raise KeyError(f"no report section {s!r}; sections are: {', '.join(SECTIONS)}")
    return out


# ----------------------------------------------------------------------------
# the records
# ----------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class RecordSet:
    """The verification records a report shows, and where they came from.

    Attributes
    ----------
    records : list of verification.records.Record
    meta : dict
        The run's ``latest.meta.json`` (when, where, commit, versions), {} if none.
    path : pathlib.Path or None
        The JSON Lines file read.
    note : str
        Empty, or why there are no records (the dashboard shows it).
    """

    records: list
    meta: dict
    path: Path | None
    note: str = ""

    def for_section(self, name: str) -> list:
        from .sections import section_of
        return [r for r in self.records if section_of(r) == name]


def load_records(path: str | Path | None = None) -> RecordSet:
    """Read the records (default :data:`DEFAULT_RECORDS`) and the run's meta file beside them.

    A missing default file gives an empty set with a note (the report says to run
    ``riser verify``); a missing file named explicitly is a FileNotFoundError.
    """
    from verification.records import read_records  # the record layer: no case module is imported

    explicit = path is not None
    path = Path(path) if explicit else DEFAULT_RECORDS
    if not path.is_file():
        if explicit:
            raise FileNotFoundError(f"--records: no such file {path}")
        return RecordSet([], {}, None, f"no records at {path}: run `riser verify` (or `riser verify --quick`) first")
    records = read_records(path)
    meta_path = path.with_name(path.name.replace(".jsonl", ".meta.json"))
    meta = {}
    if meta_path.is_file():
        import json
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    return RecordSet(records, meta, path)


# ----------------------------------------------------------------------------
# equations
# ----------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Math:
    """A formula ready for the page.

    Attributes
    ----------
    tex : str
        The LaTeX source.
    html : markupsafe.Markup
        Inline MathML, or the escaped source in ``<code class="tex">`` when the
        conversion failed; empty when ``tex`` is empty.
    ok : bool
        False when the conversion failed.
    """

    tex: str
    html: Markup
    ok: bool


MATHML_NS = "http://www.w3.org/1998/Math/MathML"

#: Operators of the outermost row after which a formula may wrap (relations, the
#: comma between the relations of a tuple) and before which it may wrap (binary
#: plus and minus), as in displayed TeX.
BREAK_AFTER = frozenset("=,")
BREAK_BEFORE = frozenset("+\u2212")


_TAG = re.compile(r"<(/?)([A-Za-z][\\w:.-]*)[^>]*?(/?)>")


def _top_level_children(row: str) -> list[str]:
    """The child elements of a MathML row's content, as source slices (kept verbatim)."""
    children, depth, begin = [], 0, None
    for m in _TAG.finditer(row):
        closing, _, empty = m.group(1), m.group(2), m.group(3)
        if not closing and depth == 0:
            begin = m.start()
        if closing:
            depth -= 1
        elif not empty:
            depth += 1
        if depth == 0 and begin is not None:
            children.append(row[begin:m.end()])
            begin = None
    return children


def _operator(child: str) -> str | None:
    """The text of an ``<mo>`` element (entities decoded), None for any other element."""
    m = re.fullmatch(r"<mo\b[^>]*>(.*)</mo>", child, re.DOTALL)
    return html.unescape(m.group(1)).strip() if m else None


_FENCE = re.compile(r'<mo\b[^>]*\bfence="true"[^>]*\bform="(prefix|postfix)"')


def _is_fence(child: str, form: str) -> bool:
    m = _FENCE.match(child)
    return bool(m) and m.group(1) == form


def _ends_operand(child: str | None) -> bool:
    """Whether ``child`` closes an operand, so that a plus or minus after it is binary."""
    return child is not None and (_operator(child) is None or _is_fence(child, "postfix"))


def _has_break(children: list[str]) -> bool:
    """Whether a binary plus or minus stands among ``children`` (at their level)."""
    return any(_operator(c) in BREAK_BEFORE and _ends_operand(p) for p, c in zip(children, children[1:]))


#: A bracketed group of more tokens (identifiers, numbers, operators) than this is
#: opened so that it may wrap inside; a shorter one, e.g. ``(J^xx - J^yy)``, stays on
#: one line, since a break inside it reads worse than one before or after it.
OPEN_GROUP_TOKENS = 16

_TOKEN = re.compile(r"<m[ino]\b")


def _open_fences(children: list[str]) -> list[str]:
    """Children with every long bracketed group that holds a sum opened into its parts.

    ``c (a + b + ...)`` is one row ``c``, ``<mrow>( a + b + ... )</mrow>``; opened,
    its pluses are breaks like those outside the brackets (the brackets are
    stretchy operators, so each still fits what its piece holds).  Groups without
    a sum, or shorter than :data:`OPEN_GROUP_TOKENS`, stay whole.
    """
    out: list[str] = []
    for child in children:
        inner = re.fullmatch(r"<mrow>(.*)</mrow>", child, re.DOTALL)
        parts = _top_level_children(inner.group(1)) if inner else []
        if (len(parts) >= 2 and _is_fence(parts[0], "prefix") and _is_fence(parts[-1], "postfix")
                and "".join(parts) == inner.group(1) and len(_TOKEN.findall(child)) > OPEN_GROUP_TOKENS):
            body = _open_fences(parts[1:-1])
            if _has_break(body):
                out.extend([parts[0], *body, parts[-1]])
                continue
        out.append(child)
    return out


def mathml_relations(mathml: str) -> list[list[str]]:
    """Split one MathML formula into relations, each a list of ``<math>`` pieces
    between which a line may wrap.

    Browsers do not break MathML across lines, so a long formula would be wider
    than its table cell or page.  The outermost row is cut at a tuple's commas
    into relations, and within a relation after its relation sign and before a
    binary plus or minus; every piece is a complete ``<math>`` element, and the
    page puts them side by side, wrapping where the width ends.  A binary
    operator that starts a piece is marked ``form="infix"`` so it keeps its
    spacing (the first child of a row would be read as a sign).  Brackets around
    a long sum are opened (:func:`_open_fences`) so that the sum can wrap too;
    fractions, scripts and matrices are never cut, and the elements are copied
    verbatim.

    Parameters
    ----------
    mathml : str
        One ``<math>`` element whose content is one ``<mrow>``, as latex2mathml
        writes it.

    Returns
    -------
    list of list of str
        The relations' pieces; ``[[mathml]]`` when there is nothing to cut or
        another shape.
    """
    m = re.fullmatch(r"(<math\b[^>]*>)<mrow>(.*)</mrow></math>", mathml.strip(), re.DOTALL)
    if not m:
        return [[mathml]]
    head, children = m.group(1), _top_level_children(m.group(2))
    if "".join(children) != m.group(2):  # text outside elements: not a plain row
        return [[mathml]]
    children = _open_fences(children)
    relations: list[list[list[str]]] = [[[]]]
    previous: str | None = None
    for child in children:
        op = _operator(child)
        pieces = relations[-1]
        if op in BREAK_BEFORE and _ends_operand(previous) and pieces[-1]:
            child = child.replace("<mo", '<mo form="infix"', 1) if "form=" not in child else child
            pieces.append([])
        if child.startswith("<mspace") and not pieces[-1] and (len(pieces) > 1 or len(relations) > 1):
            # the quad after a comma ends its relation, it does not start the next
            (pieces[-2] if len(pieces) > 1 else relations[-2][-1]).append(child)
        else:
            pieces[-1].append(child)
        if op == ",":
            relations.append([[]])
        elif op in BREAK_AFTER:
            pieces.append([])
        previous = child
    relations = [[p for p in rel if p] for rel in relations]
    relations = [rel for rel in relations if rel]
    if sum(len(rel) for rel in relations) <= 1:
        return [[mathml]]
    return [[f"{head}<mrow>{''.join(p)}</mrow></math>" for p in rel] for rel in relations]


def mathml_pieces(mathml: str) -> list[str]:
    """The ``<math>`` pieces of :func:`mathml_relations`, in order, relations run together."""
    return [piece for rel in mathml_relations(mathml) for piece in rel]


def wrapping_mathml(mathml: str) -> str:
    """MathML that wraps: the pieces joined by ``<wbr>``, each relation of a tuple
    in a ``<span class="relation">`` (an inline block: a relation that fits on the
    rest of a line moves to the next one whole, rather than break after its sign)."""
    relations = mathml_relations(mathml)
    if len(relations) == 1:
        return "<wbr>".join(relations[0])
    return "<wbr>".join('<span class="relation">' + "<wbr>".join(rel) + "</span>" for rel in relations)


def render_math(tex: str) -> Math:
    """Convert LaTeX to MathML that wraps; degrade to the LaTeX source in ``<code>``.

    The MathML is cut into pieces that wrap (:func:`wrapping_mathml`), so that a
    long formula wraps inside its cell instead of running past it.  A
    conversion fails when latex2mathml raises, or when a backslash survives in
    its output (it passes unknown commands such as ``\\foo`` through as text).

    Parameters
    ----------
    tex : str
        LaTeX of one formula (no ``$`` delimiters).

    Returns
    -------
    Math
    """
    if not tex.strip():
        return Math(tex, Markup(""), True)
    try:
        mathml = _latex_to_mathml(tex)
    except Exception:  # noqa: BLE001 -- a third-party parser on arbitrary input; the
        # report must show every other equation, so any failure here degrades to source.
        mathml = None
    if mathml is None or "\\" in mathml:
        return Math(tex, Markup('<code class="tex">{}</code>').format(tex), False)
    return Math(tex, Markup(wrapping_mathml(mathml)), True)


# ----------------------------------------------------------------------------
# the ledger section
# ----------------------------------------------------------------------------
def load_ledger() -> list[dict]:
    """The ledger records from the record layer (:func:`derivation.ledger.records`)."""
    from derivation import ledger  # lazy: imports SymPy and every ledger module

    return ledger.records()


def ledger_row(rec: dict) -> dict:
    """The template data of one ledger record (formulas rendered)."""
    return {
        "eq": rec["eq"],
        "anchor": f"eq-{rec['eq']}",
        "section": rec["section"],
        "title": rec["title"],
        "status": rec["status"],
        "printed": render_math(rec.get("printed", "")),
        "derived": render_math(rec.get("derived", "")),
        "exact": render_math(rec.get("exact", "")),
        "difference": render_math(rec.get("difference", "")),
        "reading": render_math(rec.get("reading", "")),
        "note": rec.get("note", ""),
        "agree": bool(rec.get("agree")),
        "check": rec.get("check", ""),
        "check_detail": rec.get("check_detail", ""),
    }


def prepare_ledger(records: list[dict]) -> dict:
    """Template data of the ledger section.

    Parameters
    ----------
    records : list of dict
        Ledger records (keys eq, section, title, status, printed, derived, exact,
        note, agree, check, check_detail, difference, reading).

    Returns
    -------
    dict
        ``rows`` (one per record), ``counts`` (list of (status, n, meaning)),
        ``total``, ``math_failures``.
    """
    from derivation.ledger import counts_by_status  # pure function on the records

    rows = [ledger_row(r) for r in records]
    counts = counts_by_status(records)
    failures = sum(not row[k].ok for row in rows for k in ("printed", "derived", "exact", "difference", "reading"))
    return {
        "rows": rows,
        "counts": [(st, n, STATUS_MEANING.get(st, "")) for st, n in counts.items()],
        "total": len(rows),
        "math_failures": failures,
    }


register_section(Section(
    name="ledger",
    title="Equation ledger: printed beside derived",
    template="ledger.html.j2",
    load=lambda rs: {"ledger": load_ledger(), "records": rs.for_section("ledger")},
    prepare=lambda data: {**prepare_ledger(data["ledger"]), "cases": _sections().prepare_generic(data["records"])},
    command="riser ledger --json; riser verify --area ledger",
))


# ----------------------------------------------------------------------------
# figures (for the sections that follow)
# ----------------------------------------------------------------------------
def png_data_uri(png: bytes) -> str:
    """A ``data:image/png;base64,...`` URI for ``<img src=...>`` (keeps the page one file)."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def figure_data_uri(fig, dpi: int = 110) -> str:
    """A matplotlib figure as a PNG data URI (metadata stripped so builds are reproducible)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return png_data_uri(buf.getvalue())


# ----------------------------------------------------------------------------
# header: provenance
# ----------------------------------------------------------------------------
def _git(*args: str) -> str | None:
    """Output of ``git args`` in the repository, or None without git or a repository."""
    try:
        res = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                             timeout=10, check=False)
    except (FileNotFoundError, subprocess.TimeoutExpired):
        return None
    return res.stdout.strip() if res.returncode == 0 else None


def git_commit() -> str | None:
    """Short commit of HEAD, with ``-dirty`` when tracked files differ from it; None without git."""
    head = _git("rev-parse", "--short", "HEAD")
    if head is None:
        return None
    dirty = _git("status", "--porcelain", "--untracked-files=no")
    return head + ("-dirty" if dirty else "")


def derivation_hashes(package: str = "generated") -> list[tuple[str, str]]:
    """``(module, DERIVATION_HASH)`` of each generated module that has one.

    Missing package, unimportable modules and modules without the attribute are
    skipped: a report of the ledger alone is still worth building.
    """
    try:
        pkg = importlib.import_module(package)
    except ImportError:
        return []
    out = []
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        try:
            mod = importlib.import_module(f"{package}.{info.name}")
        except ImportError:
            continue
        h = getattr(mod, "DERIVATION_HASH", None)
        if h:
            out.append((info.name, str(h)))
    return out


def package_versions(names: Iterable[str] = VERSIONED) -> list[tuple[str, str]]:
    """``(name, version)`` from the installed metadata (no import of the package)."""
    out = []
    for n in names:
        try:
            out.append((n, importlib.metadata.version(n)))
        except importlib.metadata.PackageNotFoundError:
            out.append((n, "not installed"))
    return out


def build_time() -> str:
    """UTC build time; ``SOURCE_DATE_EPOCH`` fixes it for reproducible builds."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = (_dt.datetime.fromtimestamp(int(epoch), _dt.timezone.utc) if epoch
            else _dt.datetime.now(_dt.timezone.utc))
    return when.strftime("%Y-%m-%d %H:%M:%S UTC")


def header_data(record_set: "RecordSet | None" = None) -> dict:
    """Everything the page header shows (the machine of the run when the records say it)."""
    meta = record_set.meta if record_set is not None else {}
    run_machine = meta.get("machine") or {}
    return {
        "records": str(record_set.path) if record_set is not None and record_set.path else None,
        "run_machine": (f"{run_machine.get('platform', '')} ({run_machine.get('machine', '')}, "
                        f"{run_machine.get('cpus', '?')} CPUs)") if run_machine else None,
        "project": PROJECT,
        "subtitle": SUBTITLE,
        "commit": git_commit(),
        "hashes": derivation_hashes(),
        "versions": [("python", platform.python_version()), *package_versions()],
        "machine": f"{platform.platform()} ({platform.machine()})",
        "built": build_time(),
    }


# ----------------------------------------------------------------------------
# building
# ----------------------------------------------------------------------------
def environment() -> jinja2.Environment:
    """The Jinja2 environment of ``report/templates`` (autoescaping, strict undefined)."""
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=True,  # every value is text unless it is Markup (our MathML)
        undefined=jinja2.StrictUndefined,  # a misspelt key fails the build, not the page
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )


def render_section(env: jinja2.Environment, section: Section, record_set: "RecordSet | None" = None) -> dict:
    """Load, prepare and render one section; the page template's entry for it."""
    data = section.prepare(section.load(record_set if record_set is not None else RecordSet([], {}, None)))
    html = env.get_template(section.template).render(data=data, section=section)
    return {
        "name": section.name,
        "title": section.title,
        "command": section.command,
        "html": Markup(html),
        "math_failures": int(data.get("math_failures", 0)),
        "hidden": bool(data.get("hidden", False)),
    }


def render_page(sections: Iterable[str | Section] | None = None,
                record_set: "RecordSet | None" = None) -> str:
    """The whole report as one HTML string."""
    env = environment()
    record_set = record_set if record_set is not None else RecordSet([], {}, None, "no records given")
    rendered = [render_section(env, s, record_set) for s in select_sections(sections)]
    css = (TEMPLATES / STYLESHEET).read_text(encoding="utf-8")
    return env.get_template(PAGE_TEMPLATE).render(
        header=header_data(record_set),
        css=Markup(css),
        sections=rendered,
        math_failures=sum(s["math_failures"] for s in rendered),
    )


def build_report(out_dir: str | Path | None = None,
                 sections: Iterable[str | Section] | None = None,
                 records: "str | Path | RecordSet | None" = None) -> Path:
    """Write the report to ``out_dir/index.html``.

    Parameters
    ----------
    out_dir : path
        Output directory (created).
    sections : iterable of str or Section, optional
        Names of registered sections, or Section objects; default all registered.
    records : path or RecordSet, optional
        The records to show (default :data:`DEFAULT_RECORDS`, :func:`load_records`).

    Returns
    -------
    pathlib.Path
        The written ``index.html``.
    """
    out = Path(out_dir) if out_dir is not None else ROOT / "report" / "build"
    out.mkdir(parents=True, exist_ok=True)
    record_set = records if isinstance(records, RecordSet) else load_records(records)
    from .figures import predraw
    from .sections import record_figure_specs
    predraw(record_figure_specs(record_set.records))
    html = render_page(sections, record_set)
    index = out / "index.html"
    tmp = index.with_suffix(".html.tmp")
    # Write then rename, so a reader never sees half a page.
    tmp.write_text(html, encoding="utf-8")
    tmp.replace(index)
    return index


def _sections():
    from . import sections
    return sections


def _records_of(name: str) -> Callable[[RecordSet], list]:
    return lambda rs: rs.for_section(name)


def _dashboard_load(rs: RecordSet) -> dict:
    from verification.records import code_hash  # provenance: which code the records were made with
    return {"records": rs.records, "meta": rs.meta, "code_hash": code_hash(),
            "source": str(rs.path) if rs.path else rs.note}


#: The record sections after the ledger: (name, title, template, prepare name, command).
RECORD_SECTIONS = (
    ("mms", "Manufactured solutions: observed orders", "mms.html.j2", "prepare_mms", "riser verify --area mms"),
    ("limits", "Limits, invariances and references against closed forms", "limits.html.j2", "prepare_limits",
     "riser verify --area limits; riser verify --area benchmark; riser verify --area invariance"),
    ("dynamics", "Dynamics and stability", "dynamics.html.j2", "prepare_dynamics", "riser verify --area dynamics"),
    ("waves", "Waves: dispersion, kinematics, irregular seas, Morison loads", "limits.html.j2", "prepare_generic",
     "riser verify --area waves"),
    ("speed", "Speed against error", "speed.html.j2", "prepare_speed", "riser verify --area speed"),
    ("hard", "Hard cases", "hard.html.j2", "prepare_hard", "riser verify --area hard"),
    ("variants", "Model variants of the example scenes", "variants.html.j2", "prepare_variants",
     "riser verify -k variants."),
    ("other", "Other records", "limits.html.j2", "prepare_generic", "riser verify"),
)


def _register_record_sections() -> None:
    register_section(Section(
        name="dashboard", title="Dashboard", template="dashboard.html.j2", load=_dashboard_load,
        prepare=lambda d: _sections().prepare_dashboard(d["records"], d["meta"], d["code_hash"], d["source"]),
        command="riser verify --json"))
    SECTIONS.move_to_end("dashboard", last=False)
    for name, title, template, prepare, command in RECORD_SECTIONS:
        register_section(Section(name=name, title=title, template=template, load=_records_of(name),
                                 prepare=lambda recs, fn=prepare, hide=(name == "other"):
                                 {**getattr(_sections(), fn)(recs), "hidden": hide and not recs},
                                 command=command))


_register_record_sections()


def _dynamics_load(rs: RecordSet) -> dict:
    sections = _sections()
    return {"records": rs.for_section("dynamics"), "orders": sections.dynamic_orders(rs.for_section("mms")),
            # the work-precision studies of the dynamics area (against MoorDyn), shown in the speed section
            "studies": [wp for wp in sections.work_precision(rs.for_section("speed")) if wp["area"] == "dynamics"]}


# The dynamics section also names what the time-domain solver's verification shows in the mms and
# speed sections (its observed orders, its work-precision against a peer), linking there.
register_section(dataclasses.replace(
    SECTIONS["dynamics"], load=_dynamics_load,
    prepare=lambda d: _sections().prepare_dynamics(d["records"], d["orders"], d["studies"])))


__all__ = [
    "Math", "RecordSet", "Section", "SECTIONS", "build_report", "load_records", "figure_data_uri",
    "png_data_uri", "prepare_ledger", "register_section", "render_math",
]
