"""Pure functions: verification records -> the data each report section shows.

Nothing here runs a case or judges a number: ``passed`` and every value come
from the records (:class:`verification.records.Record`).  What is done here is
arrangement -- grouping, sorting, formatting numbers as text -- and drawing the
records' own figure specs (:mod:`report.figures`; a spec several records carry
is drawn once), plus a few figures assembled from several records' values (a
stability map u_cr(beta), a work-precision diagram per problem whose records
draw none, a curve over a case's parameter), every point of which is a record's
value or reference.  Model variants named by a hash of their features are also
said in words (:func:`variant_words`).
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
import math
import re
from typing import Any, Iterable, Mapping, Sequence

from derivation.features import feature_words as variant_words

from . import figures as F

#: Areas in dashboard order (verification.registry.AREAS, repeated so that the
#: report does not import the registry and every case module).
AREAS = ("ledger", "mms", "limits", "invariance", "hard", "benchmark", "dynamics", "waves", "speed")

#: The section that shows each area's records.
SECTION_OF_AREA = {"ledger": "ledger", "mms": "mms", "limits": "limits", "invariance": "limits",
                   "benchmark": "limits", "dynamics": "dynamics", "waves": "waves", "speed": "speed",
                   "hard": "hard"}
#: Case-name prefix of the model-variant cases (verification.cases.invariance).
VARIANTS_PREFIX = "invariance.variants."

#: Solvers drawn as the reference (dashed) in a work-precision diagram.
PEER_SOLVERS = ("scipy.integrate.solve_bvp", "solve_bvp")


#: Metrics of timing records, which the speed section shows whatever the case's area: a case
#: that measures accuracy and speed in one computation (dynamics.moordyn.fairlead_tension)
#: records both, and its speed target, met or not, belongs with the other targets.
SPEED_METRIC = "work_precision"
SPEED_METRIC_PREFIXES = ("speedup_", "time_ratio")


def is_speed_record(record) -> bool:
    """Whether a record is a work-precision curve or a speed target (by its metric)."""
    return record.metric == SPEED_METRIC or record.metric.startswith(SPEED_METRIC_PREFIXES)


def section_of(record) -> str:
    """The section a record belongs to."""
    if record.case.startswith(VARIANTS_PREFIX):
        return "variants"
    if is_speed_record(record):
        return "speed"
    return SECTION_OF_AREA.get(record.area, "other")


# --------------------------------------------------------------------------- #
# formatting                                                                  #
# --------------------------------------------------------------------------- #
def fmt(value: Any, digits: int = 6) -> str:
    """A number as short text (``-`` for None)."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        v = float(value)
        if math.isnan(v):
            return "NaN"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.{digits}g}"
    return str(value)


def mark(passed: bool | None) -> str:
    """``ok``, ``FAIL`` or ``data`` (a record that is not a claim)."""
    return "data" if passed is None else ("ok" if passed else "FAIL")


def anchor(record) -> str:
    """A stable HTML id for a record, unique on the page.

    Records of one case may share variant and metric (a stability map's u_cr at
    each beta, a speed target per problem), so the id ends in a digest of what the
    record says (value, reference, tolerance, details but for when it was made and
    its figures): the same record keeps its id from run to run while its numbers
    stay, and two records that differ in anything shown get two ids.
    """
    raw = f"rec-{record.case}-{record.variant}-{record.metric}"
    said = {k: v for k, v in record.details.items() if k not in ("recorded_at", "figures")}
    text = json.dumps([record.value, record.reference, record.tolerance, record.passed, said],
                      sort_keys=True, default=str)
    digest = hashlib.sha1(text.encode("utf-8")).hexdigest()[:8]
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", raw) + "-" + digest


def claim(record) -> str:
    """What the record claims, as text: ``|v - ref| <= tol``, ``v >= ref - tol``, ..."""
    sense = record.details.get("sense", "two_sided")
    rel = record.details.get("comparison") == "relative"
    tol = f"{fmt(record.tolerance, 3)}{' x |ref|' if rel else ''}"
    if sense == "info":
        return "data (not judged)"
    if sense == "at_least":
        return f">= ref - {tol}" if record.tolerance else ">= ref"
    if sense == "at_most":
        return f"<= ref + {tol}" if record.tolerance else "<= ref"
    return f"|v - ref| <= {tol}"


# --------------------------------------------------------------------------- #
# model variants in words                                                     #
# --------------------------------------------------------------------------- #
#: Prefix of the variants named by the hash of their features (derivation.features.variant_name).
HASHED_PREFIX = "variant_"


def _feature_domains() -> dict[str, list]:
    """Every value each field of derivation.features.Features can take."""
    from derivation import features as DF  # SymPy-free: names and hashes of feature sets only
    domains: dict[str, list] = {}
    for field in dataclasses.fields(DF.Features):
        if field.name == "loads":
            domains[field.name] = [c for k in range(len(DF.LOAD_MODELS) + 1)
                                   for c in itertools.combinations(DF.LOAD_MODELS, k)]
        elif field.name == "tension_strain":
            domains[field.name] = list(DF.TENSION_STRAIN_LAWS)
        elif isinstance(field.default, bool):
            domains[field.name] = [False, True]
        else:  # a field of another kind: only its default is known here
            domains[field.name] = [field.default]
    return domains


@functools.lru_cache(maxsize=1)
def _features_by_name() -> dict[str, dict]:
    """Variant name -> features, for every feature set (a few thousand, hashed once).

    A hashed name (``variant_<key>``) cannot be read back; records made before
    the cases stored their features still name their variants, so the report
    names them by finding the feature set whose name it is.
    """
    from derivation import features as DF
    domains = _feature_domains()
    out: dict[str, dict] = {}
    for values in itertools.product(*domains.values()):
        try:
            feats = DF.Features(**dict(zip(domains, values)))
        except ValueError:  # a combination Features refuses (wave loads without the strip loads)
            continue
        out.setdefault(DF.variant_name(feats), feats.as_dict())
    return out


def known_features(name: str) -> dict | None:
    """The features of the variant called ``name`` (a preset or ``variant_<key>``), or None."""
    try:
        return _features_by_name().get(name)
    except ImportError:  # the report of records alone, without the derivation package
        return None


def named_variant(name: str, features: Mapping | None = None) -> str:
    """Words for the variant ``name``: from ``features`` when given, else from its name."""
    return variant_words(features if isinstance(features, Mapping) and features else known_features(name))


def record_variant_words(record) -> str:
    """Words for a record's variant when it is named by a hash ("" for any other variant).

    The record's own ``details["features"]`` are used when they describe its
    variant (a model-variant record's ``features`` are those of
    ``details["variant"]``, not of its ``variant`` field).
    """
    name = record.variant
    if not name.startswith(HASHED_PREFIX):
        return ""
    d = record.details
    own = d.get("features") if d.get("variant", name) == name else None
    return named_variant(name, own)


def difference(record) -> str:
    """The judged difference as text, as the claim reads it: ``v - ref = ...`` (or
    ``(v - ref)/|ref| = ...`` for a relative comparison); "" for a data record, a
    missing reference, or a value that is not a finite number.  Beside a value and a
    reference that agree to the digits shown, it says how far apart they are."""
    v, ref = record.value, record.reference
    if record.passed is None or ref is None or not all(isinstance(x, (int, float)) for x in (v, ref)) \
            or not (math.isfinite(v) and math.isfinite(ref)):
        return ""
    if record.details.get("comparison") == "relative" and ref != 0.0:
        return f"(v - ref)/|ref| = {fmt((v - ref) / abs(ref), 2)}"
    return f"v - ref = {fmt(v - ref, 2)}"


#: What a table's units cell says for a dimensionless number (a record's units "").
DIMENSIONLESS = "-"


def pace(record) -> str:
    """A speed-up in words, than what: "5.53x slower than MoorDyn ..." for one below 1 (said the
    way round a reader weighs it), "17.4x faster than ..." above; "" for any other record."""
    v = record.value
    if not (record.metric.startswith("speedup_") and isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
        return ""
    peer = str(record.details.get("versus") or "the peer")
    return f"{fmt(1.0 / v, 3)}x slower than {peer}" if v < 1.0 else f"{fmt(v, 3)}x faster than {peer}"


def target_text(record) -> str:
    """A one-sided claim with its reference's number in it: "at least 10", "at most 3 + 0.5"."""
    sense = record.details.get("sense")
    words = {"at_least": ("at least", "-"), "at_most": ("at most", "+")}.get(sense)
    if words is None or record.reference is None:
        return claim(record)
    if record.reference == 0.0 and record.tolerance:  # "at most 1e-08", not "at most 0 + 1e-08"
        return f"{words[0]} {'-' if words[1] == '-' else ''}{fmt(record.tolerance, 3)}"
    tol = f" {words[1]} {fmt(record.tolerance, 3)}" if record.tolerance else ""
    return f"{words[0]} {fmt(record.reference)}{tol}"


def record_row(record) -> dict:
    """The row of one record in a table."""
    d = record.details
    judged = record.passed is not None
    why = str(d.get("tolerance_reason") or "") if judged else ""
    return {"case": record.case, "variant": record.variant, "variant_words": record_variant_words(record),
            "metric": record.metric,
            "value": fmt(record.value), "reference": fmt(record.reference), "tolerance": fmt(record.tolerance, 3),
            "difference": difference(record), "pace": pace(record), "target": target_text(record),
            "claim": claim(record), "units": record.units, "units_shown": record.units or DIMENSIONLESS,
            "mark": mark(record.passed),
            "wall_time": fmt(record.wall_time, 3), "command": str(d.get("command", "")),
            # An exception's message (the runner's FAIL records); "error" is also a number or
            # a list in other conventions (hard cases, convergence studies), not shown here.
            "error": d["error"] if isinstance(d.get("error"), str) else "", "anchor": anchor(record),
            "area": record.area, "recorded_at": str(d.get("recorded_at", "")),
            # why the tolerance is that number, for a judged record (a data record claims nothing);
            # a judged record that does not say why is marked so, not left blank
            "why": why, "why_missing": judged and not why}


def _with_command(spec, record):
    if isinstance(spec, Mapping) and not spec.get("command"):
        return {**spec, "command": record.details.get("command", "")}
    return spec


def record_figure_specs(records: Iterable) -> list:
    """Every figure spec the records carry, as :func:`draw_figures` draws them (for predrawing)."""
    return [_with_command(spec, r) for r in records
            if isinstance(r.details.get("figures"), list) for spec in r.details["figures"]]


def draw_figures(record) -> list[F.Drawn]:
    """The record's own figure specs, drawn (a bad spec becomes a Drawn with its error)."""
    specs = record.details.get("figures") or []
    if not isinstance(specs, list):
        return [F.Drawn("", "", None, "details.figures: expected a list of figure specs")]
    return [F.draw(_with_command(spec, record)) for spec in specs]


def distinct_figures(records: Iterable) -> list[F.Drawn]:
    """The records' own figures, each distinct spec drawn once (first-seen order).

    A case that measures several things about one computation gives each record
    the same figure (every solver of a work-precision study carries the study's
    diagram, so that a record read alone still has it); drawn per record, the
    page would show that figure once per record.
    """
    seen: set[str] = set()
    out: list[F.Drawn] = []
    for r in records:
        specs = r.details.get("figures") or []
        if not isinstance(specs, list):
            out.extend(draw_figures(r))  # the error figure says what is wrong
            continue
        for spec in specs:
            spec = _with_command(spec, r)
            key = json.dumps(spec, sort_keys=True, default=str)
            if key not in seen:
                seen.add(key)
                out.append(F.draw(spec))
    return out


def counts(records: Iterable) -> dict:
    out = {"ok": 0, "fail": 0, "data": 0}
    for r in records:
        out["data" if r.passed is None else ("ok" if r.passed else "fail")] += 1
    return out


def words_once(rows: list[dict]) -> list[dict]:
    """``rows`` with a variant's words kept on the first of each run of rows of that
    variant only: a table of ten modes of one model says what the model is once."""
    out, previous = [], None
    for row in rows:
        out.append(row if row["variant"] != previous else {**row, "variant_words": ""})
        previous = row["variant"]
    return out


def shared_reason(rows: list[dict]) -> tuple[str, list[dict]]:
    """A tolerance reason every judged row shares, said once above the rows rather than on
    each, and the rows without it; ("", rows) when the judged rows give different reasons."""
    reasons = {row["why"] for row in rows if row["mark"] != "data"}
    why = reasons.pop() if len(reasons) == 1 else ""
    return why, ([{**row, "why": ""} for row in rows] if why else rows)


def group_by_case(records: Sequence) -> list[dict]:
    """Records grouped by case (first-seen order): name, rows, figures, counts, command."""
    groups: dict[str, list] = {}
    for r in records:
        groups.setdefault(r.case, []).append(r)
    out = []
    for name, rs in groups.items():
        figs = distinct_figures(rs)
        figs.extend(parameter_curves(rs))
        rows = words_once([record_row(r) for r in rs])
        why, rows = shared_reason(rows)
        # the validity warnings its solutions printed, beside the case as on the dashboard
        warnings = list(dict.fromkeys(t for r in rs for t in record_warnings(r.details)))
        out.append({"case": name, "rows": rows, "figures": figs, "why": why, "warnings": warnings,
                    "reference": str(rs[0].details.get("case_reference") or ""),
                    "counts": counts(rs),
                    "command": str(rs[0].details.get("command", "")), "area": rs[0].area,
                    "anchor": re.sub(r"[^A-Za-z0-9_.-]+", "_", f"case-{name}")})
    return out


# --------------------------------------------------------------------------- #
# curves assembled from records                                               #
# --------------------------------------------------------------------------- #
_PARAM = re.compile(r"^\s*([^=,]+?)\s*=\s*([-+0-9.eE]+)\s*$")


def variant_parameter(variant: str) -> tuple[str, float] | None:
    """``"P/P_cr=1.5"`` -> ("P/P_cr", 1.5); None when the variant is not ``name=number``."""
    m = _PARAM.match(variant)
    if not m:
        return None
    try:
        return m.group(1), float(m.group(2))
    except ValueError:
        return None


def parameter_curves(records: Sequence, min_points: int = 3) -> list[F.Drawn]:
    """One figure per (metric, parameter name) with >= ``min_points`` records whose variants
    are ``name=number``: the values (computed) and references (dashed) against the parameter
    -- e.g. an elastica's load-deflection curve from its records."""
    if any(r.details.get("figures") for r in records):
        return []  # the case draws its own curves
    groups: dict[tuple[str, str], list] = {}
    for r in records:
        p = variant_parameter(r.variant)
        if p is not None and r.reference is not None:
            groups.setdefault((r.metric, p[0]), []).append((p[1], r))
    out = []
    for (metric, pname), pts in groups.items():
        if len(pts) < min_points or all(r.reference == 0.0 for _, r in pts):
            continue  # too few points, or differences against zero (their table says it all)
        pts.sort(key=lambda t: t[0])
        units = f" [{pts[0][1].units}]" if pts[0][1].units else " [-]"
        case = pts[0][1].case
        spec = {"title": f"{case}: {metric} against {pname}", "x_label": f"{pname} [-]",
                "y_label": f"{metric}{units}", "log_x": False, "log_y": False, "kind": "line",
                "series": [{"label": "computed", "x": [p for p, _ in pts], "y": [r.value for _, r in pts],
                            "role": "computed"},
                           {"label": "reference", "x": [p for p, _ in pts], "y": [r.reference for _, r in pts],
                            "role": "reference"}],
                "command": str(pts[0][1].details.get("command", ""))}
        out.append(F.draw(spec))
    return out


# --------------------------------------------------------------------------- #
# dashboard                                                                   #
# --------------------------------------------------------------------------- #
def record_warnings(details: Mapping) -> list[str]:
    """The warnings a record's details carry: its ``warnings``, then those of each run it
    keeps under a key of its own (``details["tol/10"]["warnings"]``: a case that compares two
    runs keeps each run's summary), each text once."""
    out: list[str] = []
    runs = [details, *(v for v in details.values() if isinstance(v, Mapping))]
    for run in runs:
        texts = run.get("warnings") or []
        out.extend(t for t in (texts if isinstance(texts, list) else [texts]) if isinstance(t, str) and t not in out)
    return out


def validity_warnings(records: Iterable) -> list[dict]:
    """The model-validity warnings the records' solutions printed (``details["warnings"]``), once per case.

    Returns
    -------
    list of dict
        ``case``, ``anchor`` (of its first record) and ``warnings`` (the distinct texts, in order),
        cases in record order.
    """
    by_case: dict[str, dict] = {}
    for r in records:
        texts = record_warnings(r.details)
        if not texts:
            continue
        entry = by_case.setdefault(r.case, {"case": r.case, "anchor": anchor(r), "warnings": []})
        entry["warnings"].extend(t for t in texts if t not in entry["warnings"])
    return list(by_case.values())


def prepare_dashboard(records: Sequence, meta: Mapping, current_code_hash: str | None = None,
                      source: str = "") -> dict:
    """Failures first (with their numbers), counts per area, targets, the model-validity warnings the
    cases' solutions printed, provenance of the records."""
    by_area: dict[str, list] = {}
    for r in records:
        by_area.setdefault(r.area or "?", []).append(r)
    areas = []
    for area in [*AREAS, *sorted(set(by_area) - set(AREAS))]:
        rs = by_area.get(area, [])
        c = counts(rs)
        section = SECTION_OF_AREA.get(area, "other")
        # the area's section, then any other that shows some of its records (a speed target of a dynamics
        # case, the model variants of the invariance area)
        shown = [section, *sorted({section_of(r) for r in rs} - {section})]
        areas.append({"area": area, **c, "cases": len({r.case for r in rs}), "section": section, "sections": shown,
                      "time": fmt(sum({r.case: r.wall_time for r in rs}.values()), 3)})
    failures = [record_row(r) for r in records if r.passed is False]
    targets = [record_row(r) for r in records if r.details.get("sense") in ("at_least", "at_most")]
    stale = sorted({r.case for r in records if current_code_hash and r.code_hash and r.code_hash != current_code_hash})
    made = sorted(str(r.details["recorded_at"]) for r in records if r.details.get("recorded_at"))
    # registered cases with no record here (the slow ones after `riser verify --quick`)
    recorded = {r.case for r in records}
    missing = [c for c in meta.get("registered_cases") or [] if c not in recorded]
    return {"failures": failures, "validity_warnings": validity_warnings(records), "areas": areas, "totals": counts(records), "n_records": len(records),
            "n_cases": len({r.case for r in records}), "targets": targets, "stale_cases": stale,
            "meta": dict(meta), "source": source, "made_from": made[0] if made else None,
            "missing_cases": missing, "n_registered": len(meta.get("registered_cases") or []),
            "made_to": made[-1] if made else None}


# --------------------------------------------------------------------------- #
# the area sections                                                           #
# --------------------------------------------------------------------------- #
def prepare_generic(records: Sequence) -> dict:
    """Records grouped by case with their tables and figures."""
    return {"groups": group_by_case(records), "counts": counts(records), "n": len(records)}


#: Order of the areas in the limits section: the limits first, then invariances, then references.
LIMITS_ORDER = ("limits", "invariance", "benchmark")
#: Case-name prefixes of the limit cases that carry the computed curves (they lead the section).
LIMITS_FIGURE_PREFIXES = ("limits.catenary.cable_suspended", "limits.buckling.elastica.pinned-pinned",
                          "limits.buckling.elastica.clamped-free", "limits.buckling.greenhill")


def prepare_limits(records: Sequence) -> dict:
    """Like :func:`prepare_generic`, the limits first (their figure cases leading), then the
    invariances, then the closed-form references' self-checks."""
    def rank(r):
        area = LIMITS_ORDER.index(r.area) if r.area in LIMITS_ORDER else len(LIMITS_ORDER)
        return (area, 0 if r.case.startswith(LIMITS_FIGURE_PREFIXES) else 1)
    return prepare_generic(sorted(records, key=rank))  # sorted() is stable: case order is kept


def _fallback_order_figure(record) -> list[F.Drawn]:
    d = record.details
    if d.get("figures") or not (d.get("h") and d.get("error")):
        return []
    series = [{"label": "computed", "x": d["h"], "y": d["error"], "role": "computed"}]
    p = d.get("expected_order", record.reference)
    h, e = d["h"], d["error"]
    if isinstance(p, (int, float)) and h and isinstance(h[-1], (int, float)) and isinstance(e[-1], (int, float)) \
            and h[-1] > 0:
        # C h^p through the finest point: the expected slope beside the measured one.
        series.append({"label": f"slope {fmt(p, 3)} (expected)", "x": h,
                       "y": [e[-1] * (v / h[-1]) ** p for v in h], "role": "reference"})
    return [F.draw({"title": f"{record.case} [{record.variant}]", "x_label": "h [m]", "y_label": "error [-]",
                    "log_x": True, "log_y": True, "kind": "line", "series": series,
                    "command": d.get("command", "")})]


def prepare_mms(records: Sequence) -> dict:
    """Observed-order table (expected beside observed) and every error-vs-h (or, for the
    time-domain solver's order in time, error-vs-dt) figure."""
    orders = [r for r in records if r.metric == "observed_order"]
    rows = [{**record_row(r), "expected": fmt(r.details.get("expected_order", r.reference)),
             "levels": len(r.details.get("h") or r.details.get("dt") or []),
             "figures": draw_figures(r) + _fallback_order_figure(r)}
            for r in orders]
    others = [r for r in records if r.metric != "observed_order"]
    return {"orders": rows, "basis": order_basis(orders), "others": group_by_case(others), "counts": counts(records),
            "n": len(records)}


def order_basis(records: Sequence) -> list[dict]:
    """What the observed orders are compared with and why the tolerance is that number, once per
    distinct (reference, reason), with the cases it applies to (first-seen order)."""
    out: dict[tuple[str, str], list[str]] = {}
    for r in records:
        key = (str(r.details.get("case_reference") or ""), str(r.details.get("tolerance_reason") or ""))
        if any(key):
            cases = out.setdefault(key, [])
            if r.case not in cases:
                cases.append(r.case)
    return [{"reference": ref, "why": why, "cases": cases} for (ref, why), cases in out.items()]


def stability_map(records: Sequence) -> dict:
    """u_cr(beta) records (dynamics convention) -> table rows and one figure against the reference."""
    pts = sorted((r for r in records if r.metric == "u_cr" and isinstance(r.details.get("beta"), (int, float))),
                 key=lambda r: r.details["beta"])
    rows = [{**record_row(r), "beta": fmt(r.details.get("beta")), "omega_cr": fmt(r.details.get("omega_cr")),
             "omega_cr_reference": fmt(r.details.get("omega_cr_reference")),
             "source": str(r.details.get("source", ""))} for r in pts]
    why, rows = shared_reason(rows)
    figure = None
    if pts:
        ref = [r for r in pts if r.reference is not None]
        series = [{"label": "u_cr computed", "x": [r.details["beta"] for r in pts], "y": [r.value for r in pts],
                   "role": "computed"}]
        if ref:
            # The records name their reference (e.g. G&P's exact method recomputed); say that, not more.
            source = str(ref[0].details.get("source", "reference")).split(",")[0]
            series.append({"label": source, "x": [r.details["beta"] for r in ref],
                           "y": [r.reference for r in ref], "role": "reference"})
        figure = F.draw({"title": "Stability map of the cantilevered pipe conveying fluid",
                         "x_label": "mass ratio beta [-]", "y_label": "critical flow speed u_cr [-]",
                         "log_x": False, "log_y": False, "kind": "line", "series": series,
                         "command": str(pts[0].details.get("command", "riser verify --area dynamics"))})
    # The records' own figures (e.g. every crossing, the S-shaped parts) come after the map.
    own = distinct_figures(pts)
    return {"rows": rows, "why": why, "figure": figure, "figures": own}


#: Case-name prefix of the manufactured solutions of the time-domain solver (in time and in s).
DYNAMIC_MMS_PREFIX = "mms.dynamic"


def dynamic_orders(records: Iterable) -> list:
    """The observed orders of the time-domain solver's manufactured solutions (the mms area's
    records the dynamics section also names)."""
    return [r for r in records if r.metric == "observed_order" and r.case.startswith(DYNAMIC_MMS_PREFIX)]


def prepare_dynamics(records: Sequence, orders: Sequence = (), studies: Sequence = ()) -> dict:
    """The stability map, then the cases; beside them what the time-domain solver's verification
    shows elsewhere: its manufactured-solution ``orders`` (rows of the mms section, linked) and
    the work-precision ``studies`` of the speed section against a peer (names, linked)."""
    smap = stability_map(records)
    rest = [r for r in records if r.metric != "u_cr"]
    order_rows = [{**record_row(r), "expected": fmt(r.details.get("expected_order", r.reference))} for r in orders]
    return {"stability": smap, "groups": group_by_case(rest), "counts": counts(records), "n": len(records),
            "orders": order_rows, "studies": list(studies)}


def _solver_role(solver: str, details: Mapping) -> str:
    if details.get("role") in F.ROLES:
        return details["role"]
    return "reference" if any(p in solver for p in PEER_SOLVERS) else "computed"


def _column_labels(record) -> tuple[str, str]:
    """The heads of a work-precision table's error and time columns, from the axes of the
    record's own diagram (drawn from the same points): the time axis's label (a time-domain
    study's is wall time per simulated second) and the error axis's unit; without a diagram,
    "error" and wall time in seconds."""
    for spec in record.details.get("figures") or []:
        if not isinstance(spec, Mapping):
            continue
        labels = [str(spec.get("x_label") or ""), str(spec.get("y_label") or "")]
        timed = [lab for lab in labels if "time" in lab]
        if len(timed) == 1:
            (other,) = [lab for lab in labels if lab is not timed[0]]
            unit = re.search(r"(\[[^\]]*\])\s*$", other)
            return (f"error {unit.group(1)}" if unit else "error"), timed[0]
    return "error", "wall time [s]"


def work_precision(records: Sequence) -> list[dict]:
    """One diagram per problem: the records' own figures when they carry some (each
    distinct spec once), else time against error assembled from the points, a
    series per (solver) record."""
    problems: dict[str, list] = {}
    for r in records:
        if r.metric == "work_precision" and isinstance(r.details.get("points"), list):
            problems.setdefault(str(r.details.get("problem", r.case)), []).append(r)
    out = []
    for problem, rs in problems.items():
        series, tables = [], []
        for r in rs:
            solver = str(r.details.get("solver", r.variant))
            pts = [p for p in r.details["points"] if isinstance(p, Mapping)]
            good = [p for p in pts if p.get("success", True)]
            series.append({"label": solver, "x": [p.get("error") for p in good], "y": [p.get("time_s") for p in good],
                           "role": _solver_role(solver, r.details)})
            tables.append({"solver": solver, "error_metric": str(r.details.get("error_metric", "")),
                           "command": str(r.details.get("command", "")),
                           # what the columns hold when they are not a tolerance and a node count
                           # (a peer's step and segment count)
                           "note": str(r.details.get("points_note") or ""),
                           "error_label": _column_labels(r)[0], "time_label": _column_labels(r)[1],
                           "points": [{"tol": fmt(p.get("tol"), 3), "error": fmt(p.get("error"), 3),
                                       "time_s": fmt(p.get("time_s"), 3), "nodes": fmt(p.get("nodes")),
                                       "success": fmt(bool(p.get("success", True)))} for p in pts]})
        figures = distinct_figures(rs)
        if not figures:
            # Nothing drawn by the case: the same points, assembled here.
            metric = str(rs[0].details.get("error_metric", "error"))
            figures = [F.draw({"title": f"Work-precision: {problem}", "x_label": f"{metric} [-]",
                               "y_label": "wall time [s]", "log_x": True, "log_y": True, "kind": "line",
                               "series": series, "command": str(rs[0].details.get("command", ""))})]
        # The model the study solves (a hashed variant, in words), said once for the problem.
        models = dict.fromkeys((r.variant, record_variant_words(r)) for r in rs)
        out.append({"problem": problem, "figures": figures, "solvers": tables,
                    "anchor": re.sub(r"[^A-Za-z0-9_.-]+", "_", f"wp-{problem}"),
                    "area": rs[0].area,
                    "models": [{"variant": v, "words": w} for v, w in models if w]})
    return out


def target_about(details: Mapping) -> str:
    """What a speed target is measured on, from its details: the problem, the peer it is
    timed against, the tolerance and order of a setting (two records of one case differ there)."""
    parts = [str(details["problem"])] if details.get("problem") else []
    if details.get("versus"):
        parts.append(f"against {details['versus']}")
    if isinstance(details.get("tol"), (int, float)):
        parts.append(f"tol {details['tol']:g}")
    if isinstance(details.get("order"), int):
        parts.append(f"order {details['order']}")
    return "; ".join(parts)


def target_row(record) -> dict:
    """The row of a judged one-sided speed record: :func:`record_row` with what it is measured
    on (``about``) and how (``how``: the record's ``how``, else its tolerance's reason)."""
    d = record.details
    return {**record_row(record), "about": target_about(d),
            "how": str(d.get("how") or d.get("tolerance_reason") or "")}


def prepare_speed(records: Sequence) -> dict:
    """Work-precision diagrams per problem, and the targets: every judged one-sided record,
    those not met listed by name above the table (a target not met is a FAIL record)."""
    wp = work_precision(records)
    targets = [target_row(r) for r in records if r.details.get("sense") in ("at_least", "at_most")]
    judged = [r for r in records if r.details.get("sense") in ("at_least", "at_most")]
    for study in wp:
        # the speed ratios read off this diagram, said under it
        study["targets"] = [row for r, row in zip(judged, targets)
                            if r.details.get("problem") is not None and str(r.details["problem"]) == study["problem"]]
    rest = [r for r in records if r.metric != "work_precision" and r.details.get("sense") not in ("at_least", "at_most")]
    return {"work_precision": wp, "targets": targets, "targets_met": sum(t["mark"] == "ok" for t in targets),
            "targets_not_met": [t for t in targets if t["mark"] == "FAIL"],
            "groups": group_by_case(rest), "counts": counts(records), "n": len(records)}


def prepare_hard(records: Sequence) -> dict:
    """The hard-case matrix of the static solves (records with a ``group``, or of metric
    ``converged``): group, case, converged, status, error, time, reason; every other hard
    record (the time-domain runs, judged by their own metrics) grouped by case as elsewhere,
    not counted as a solve that did not converge."""
    matrix = [r for r in records if r.details.get("group") is not None or r.metric == "converged"]
    others = [r for r in records if not (r.details.get("group") is not None or r.metric == "converged")]
    rows = []
    for r in matrix:
        d = r.details
        conv = d.get("converged", None if r.metric != "converged" else bool(r.value))
        rows.append({**record_row(r), "group": str(d.get("group", "")), "converged": conv,
                     "status": fmt(d.get("status")), "err": fmt(d.get("error") if not isinstance(d.get("error"), str)
                                                                else None, 3),
                     "time_s": fmt(d.get("time_s", r.wall_time), 3), "reason": str(d.get("reason", d.get("error", ""))),
                     # what the error is measured against (the catenary, the straight rod, the estimate)
                     "err_metric": str(d.get("error_metric") or ""),
                     "reference": str(d.get("case_reference") or "")})
    rows.sort(key=lambda row: (row["group"], row["case"]))
    why, rows = shared_reason(rows)
    groups: dict[str, dict] = {}
    for row in rows:
        g = groups.setdefault(row["group"], {"group": row["group"], "converged": 0, "total": 0})
        g["total"] += 1
        g["converged"] += bool(row["converged"])
    return {"rows": rows, "why": why, "groups": list(groups.values()), "others": group_by_case(others),
            "counts": counts(records), "n": len(records)}


def _as_list(v) -> list[str]:
    if isinstance(v, (list, tuple)):
        return [str(x) for x in v]
    return [str(v)] if v else []


def prepare_variants(records: Sequence) -> dict:
    """One row per scene: the variant chosen and why, states, terms off, time, difference from 3-D."""
    rows = []
    for r in records:
        d = r.details
        feats = d.get("features") if isinstance(d.get("features"), Mapping) else {}
        chosen, full = str(d.get("variant", "")), str(d.get("full_variant", ""))
        rows.append({**record_row(r), "scene": str(d.get("scene", r.variant)), "chosen": chosen,
                     "chosen_words": named_variant(chosen, feats),
                     "full_words": named_variant(full, d.get("full_features")),
                     "features": ", ".join(f"{k}={v}" for k, v in feats.items()) or "-",
                     "reasons": _as_list(d.get("reasons")), "states": _as_list(d.get("states")),
                     "terms_off": _as_list(d.get("terms_off")), "solve_time": fmt(d.get("solve_time_s"), 3),
                     "full_variant": str(d.get("full_variant", "")), "full_time": fmt(d.get("full_time_s"), 3),
                     "speedup": fmt(d.get("speedup"), 3), "warnings": _as_list(d.get("warnings")),
                     "note": str(d.get("note") or ""),  # e.g. why there is nothing to compare
                     "figures": draw_figures(r)})
    return {"rows": rows, "counts": counts(records), "n": len(records)}
