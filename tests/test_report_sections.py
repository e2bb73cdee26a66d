"""The record sections of the report, fed with synthetic records of every convention."""
from __future__ import annotations

import base64
import json
import math
import re

import pytest

from report import build as B
from report import figures as F
from report import sections as S
from verification.records import write_records

from report_fixtures import WP_FEATURES, WP_VARIANT, line_spec, rec, records, work_precision_spec


def _write_record_file(tmp_path):
    path = write_records(tmp_path / "records" / "latest.jsonl", records())
    (path.parent / "latest.meta.json").write_text(json.dumps({
        "command": "riser verify", "started": "2026-12-13T10:00:00Z", "finished": "2026-12-13T10:05:00Z",
        "wall_time_s": 300.0, "jobs": 2, "reused": 3, "cases": 20, "git_commit": "abc1234",
        "code_hash": "c" * 64, "derivation_hash": "d" * 64, "versions": {"python": "3.11", "numpy": "2"},
        "machine": {"platform": "Linux-test", "machine": "x86_64", "cpus": 2}}))
    return path


def _fake_entries():
    import sympy as sp
    from derivation.ledger import LedgerEntry
    a, b = sp.symbols("a b", real=True)
    return [LedgerEntry("II.1", "II.1", "balance", "verified", sp.Eq(a, b), sp.Eq(a, b))]


@pytest.fixture
def fake_ledger_small(install_fake_ledger):
    install_fake_ledger(_fake_entries, "_riser_test_fake_ledger_sections")


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> str:
    """The report of :func:`records` with a one-entry fake ledger, built once for the module."""
    import sys
    import types

    from derivation import ledger
    tmp = tmp_path_factory.mktemp("report")
    mod = types.ModuleType("_riser_test_fake_ledger_sections_page")
    mod.ledger_entries = _fake_entries
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(sys.modules, mod.__name__, mod)
        mp.setattr(ledger, "LEDGER_MODULES", (mod.__name__,))
        ledger.all_entries.cache_clear()
        ledger._check_cached.cache_clear()
        try:
            return B.build_report(tmp / "build", records=_write_record_file(tmp)).read_text(encoding="utf-8")
        finally:
            ledger.all_entries.cache_clear()
            ledger._check_cached.cache_clear()


def _section(page: str, name: str) -> str:
    m = re.search(rf'<section id="{name}".*?</section>', page, re.S)
    assert m, f"section {name} missing"
    return m.group(0)


# --------------------------------------------------------------------------- #
# the page                                                                    #
# --------------------------------------------------------------------------- #
def test_every_section_is_on_the_page_in_order(page):
    ids = re.findall(r'<section id="([^"]+)"', page)
    assert ids == ["dashboard", "ledger", "mms", "limits", "dynamics", "waves", "speed", "hard", "variants", "other"]


def test_failing_records_are_on_top_of_the_dashboard_with_their_numbers(page):
    dash = _section(page, "dashboard")
    fails = dash[dash.index('class="failures"'):dash.index('class="totals"')]
    for case in ("mms.static3d.pinned-pinned", "invariance.planar_vs_3d", "speed.statics.target",
                 "hard.euler_singularity", "limits.catenary.cable_touchdown"):
        assert case in fails
    assert "7.5" in fails and "0.002" in fails  # the values beside their references
    assert "Newton did not converge; residual 3.2e-3" in fails  # the exception's message
    assert dash.index('class="failures"') < dash.index("Where the records come from")


def test_dashboard_counts_per_area_and_provenance(page):
    dash = _section(page, "dashboard")
    data = S.prepare_dashboard(records(), {})
    mms = [a for a in data["areas"] if a["area"] == "mms"][0]
    assert (mms["ok"], mms["fail"], mms["data"], mms["cases"]) == (1, 1, 0, 2)
    assert data["totals"] == {"ok": 14, "fail": 5, "data": 6}
    for text in ("abc1234", "riser verify", "Linux-test", "2026-12-13T10:00:00Z", "c" * 64):
        assert text in dash
    # the record's code hash differs from the checkout's: the dashboard says so
    assert "recorded with other code" in dash


def test_every_record_is_shown_somewhere(page):
    for r in records():
        assert S.anchor(r) in page or r.case in page, r.case


def test_mms_section_has_a_figure_per_variant_with_expected_and_observed(page):
    mms = _section(page, "mms")
    assert mms.count("<img") == 2  # the record's own spec, and one drawn from h and error
    assert "static2d/clamped-loaded/order 4" in mms and "4.004" in mms


def test_mms_levels_of_a_study_in_time_count_its_steps():
    r = rec("mms.dynamic2d-time.clamped-loaded", "mms", 2.0003, 2.0, True,
            variant="dynamic2d-time/clamped-loaded/rho_inf 0.5", metric="observed_order", tolerance=0.1,
            dt=[0.125, 0.0625, 0.03125], error=[4e-2, 1e-2, 2.5e-3], expected_order=2,
            figures=[line_spec("MMS dynamic2d-time", x_label="dt [s]")])
    (row,) = S.prepare_mms([r])["orders"]
    assert row["levels"] == 3 and row["expected"] == "2" and len(row["figures"]) == 1


def test_limits_curve_from_a_cases_records(page):
    limits = _section(page, "limits")
    assert "deflection/L against P/P_cr" in limits  # assembled from three records
    assert "catenary shape" in limits


def test_dynamics_stability_map_and_root_locus(page):
    dyn = _section(page, "dynamics")
    assert "Stability map" in dyn and "Gregory &amp; Paidoussis (1966), table 1" in dyn
    data = S.stability_map(records())
    assert [r["beta"] for r in data["rows"]] == ["0.1", "0.3", "0.5"]
    assert data["figure"].uri and "root locus beta = 0.3" in dyn


def test_speed_work_precision_and_targets(page):
    speed = _section(page, "speed")
    assert "Work-precision: catenary riser" in speed
    assert "speedup_vs_solve_bvp_at_1e-8" in speed and "&gt;= ref" in speed
    (wp,) = S.work_precision(records())
    assert [s["solver"] for s in wp["solvers"]] == ["riser collocation", "scipy.integrate.solve_bvp"]
    assert len(wp["solvers"][1]["points"]) == 4  # the failed point is listed in the table ...


def test_each_figure_is_embedded_once(page):
    # every record of the work-precision study (and of the convergence study) carries
    # the same figure: it is drawn once
    uris = re.findall(r'<img src="(data:image/png;base64,[^"]+)"', page)
    assert len(uris) == len(set(uris))
    speed = _section(page, "speed")
    assert speed.count("<img") == 1 and "work-precision, catenary riser: curvature error vs wall time" in speed
    assert _section(page, "dynamics").count('alt="catenary riser: convergence of the lowest eigenvalues"') == 1


def test_work_precision_is_assembled_only_when_the_records_draw_nothing():
    own = [r for r in records() if r.metric == "work_precision"]
    (wp,) = S.work_precision(own)
    assert [f.title for f in wp["figures"]] == [work_precision_spec()["title"]]
    bare = [rec(r.case, r.area, r.value, r.reference, r.passed, variant=r.variant, metric=r.metric,
                **{k: v for k, v in r.details.items() if k != "figures"}) for r in own]
    (wp,) = S.work_precision(bare)
    assert [f.title for f in wp["figures"]] == ["Work-precision: catenary riser"]


def test_hashed_variants_are_named_by_their_features(page):
    words = "planar static rod, seabed, strip loads (Morison)"
    assert S.variant_words(WP_FEATURES) == words
    # from the record's features, and from the name alone (records made without them)
    (row,) = [S.record_row(r) for r in records() if r.case == "speed.statics.target"]
    assert row["variant"] == WP_VARIANT and row["variant_words"] == words
    assert S.named_variant(WP_VARIANT) == words
    speed = _section(page, "speed")
    assert f"Model: <code>{WP_VARIANT}</code> ({words})" in speed  # the work-precision study's model
    assert f'{WP_VARIANT}<div class="variant-words">{words}</div>' in speed  # the target's row
    # a case's table names its model once, on the first of its rows
    dyn = _section(page, "dynamics")
    assert dyn.count(f'{WP_VARIANT}<div class="variant-words">{words}</div>') == 1
    assert dyn.count(f"<td>{WP_VARIANT}</td>") == 2
    # presets and other variants are named as they are
    assert S.record_row(rec("c", "limits", 1.0, 1.0, True, variant="static2d"))["variant_words"] == ""
    assert S.named_variant("static2d").startswith("planar static rod")
    assert S.named_variant("variant_000000000000") == ""


def test_variant_words_say_what_the_model_keeps():
    full = {"planar": False, "dynamic": True, "torsion": True, "internal_flow": True, "rotary_inertia": True,
            "varying_rigidity": True, "loads": ["general"], "tension_strain": "C.20", "bending": True}
    assert S.variant_words(full) == ("3-D dynamic rod, torsion, internal flow, rotary inertia, varying rigidity, "
                                     "general loads, tension-strain law C.20")
    cable = {**WP_FEATURES, "bending": False, "loads": ["strip"]}
    assert S.variant_words(cable) == "planar static cable, strip loads (Morison)"
    assert S.variant_words(None) == "" and S.variant_words({}) == ""


def test_the_model_variants_section_names_the_chosen_and_the_full_model():
    r = rec("invariance.variants.x", "invariance", 0.0, 0.0, True, variant="scene", scene="x",
            features=WP_FEATURES, full_variant="static3d")
    r.details["variant"] = WP_VARIANT  # the chosen variant (rec's own `variant` is the record's)
    (row,) = S.prepare_variants([r])["rows"]
    assert row["chosen"] == WP_VARIANT and row["chosen_words"] == "planar static rod, seabed, strip loads (Morison)"
    assert row["full_words"].startswith("3-D static rod, torsion")  # a preset: named from its name
    assert row["variant_words"] == ""  # the record's own variant is "scene"


def test_speed_records_carry_the_features_of_their_variant():
    from test_bench_statics import _fake_benchmark
    from verification.cases import speed as cs
    data = _fake_benchmark()
    for sc in data["scenes"].values():
        sc["features"] = WP_FEATURES
    ms = cs.work_precision_measurements(data)
    assert ms and all(m.details["features"] == WP_FEATURES for m in ms)


def test_dimensionless_records_of_the_scene_modes_have_no_time_unit():
    from verification import registry
    from verification.registry import Measurement
    registry.load_case_modules()
    for case in registry.cases("dynamics.scene.*"):
        if case.name.count(".") != 2 or case.name.endswith("cantilever_pipe"):
            continue  # the two scene-mode cases: dynamics.scene.steel_catenary, .lazy_wave
        change = case._record(Measurement(value=1e-9, reference=0.0, metric="max rel. change n -> 1.5 n"), 0.0, "h")
        period = case._record(Measurement(value=12.0, reference=None, metric="period mode 1", units="s"), 0.0, "h")
        assert (change.units, period.units) == ("", "s"), case.name


def test_hard_case_matrix(page):
    hard = _section(page, "hard")
    data = S.prepare_hard([r for r in records() if r.area == "hard"])
    assert [(r["group"], r["converged"], r["status"]) for r in data["rows"]] == [
        ("boundary layer", True, "0"), ("singularity", False, "4")]
    assert "theta reached pi/2 at s = 3 m" in hard and "3e-09" in hard
    assert {g["group"]: (g["converged"], g["total"]) for g in data["groups"]} == {
        "boundary layer": (1, 1), "singularity": (0, 1)}


def test_model_variants_section(page):
    var = _section(page, "variants")
    for text in ("steel_catenary_riser", "seabed contact", "Omega_eta", "torsion", "0.27", "variant_3d", "1.8e-16",
                 "full over chosen 2.5; one solve each"):
        assert text in var
    assert var.count("<img") == 1


def test_other_section_is_hidden_when_empty(tmp_path, fake_ledger_small):
    path = write_records(tmp_path / "r.jsonl", [r for r in records() if r.area])
    page = B.build_report(tmp_path / "b", records=path).read_text()
    assert '<section id="other"' not in page and '<section id="hard"' in page


def test_every_figure_and_table_has_its_command(page):
    for fig in re.findall(r"<figure.*?</figure>", page, re.S):
        assert "Reproduce: <code>riser" in fig
    for name in ("dashboard", "mms", "limits", "dynamics", "speed", "hard", "variants"):
        assert 'class="reproduce">Reproduce: <code>riser' in _section(page, name)


def test_page_without_records_says_how_to_make_them(tmp_path, fake_ledger_small, monkeypatch):
    monkeypatch.setattr(B, "DEFAULT_RECORDS", tmp_path / "none" / "latest.jsonl")
    page = B.build_report(tmp_path / "b").read_text()
    assert "run `riser verify`" in page
    with pytest.raises(FileNotFoundError, match="--records"):
        B.build_report(tmp_path / "c", records=tmp_path / "missing.jsonl")


def test_templates_compute_nothing():
    # Templates only read data: no arithmetic filters, no calls into Python beyond macros.
    for path in B.TEMPLATES.glob("*.j2"):
        text = path.read_text()
        for forbidden in ("| sum", "|sum", "import verification", "passed and", "within_tolerance"):
            assert forbidden not in text, (path.name, forbidden)


# --------------------------------------------------------------------------- #
# figures                                                                     #
# --------------------------------------------------------------------------- #
def test_draw_gives_a_png_with_log_axes():
    d = F.draw(line_spec("t"))
    assert d.error is None and d.uri.startswith("data:image/png;base64,")
    assert base64.b64decode(d.uri.split(",", 1)[1]).startswith(b"\x89PNG")


def test_non_positive_points_on_a_log_axis_are_dropped_and_counted():
    spec = line_spec("t")
    spec["series"][0]["y"][1] = 0.0
    spec["series"][0]["y"][2] = None
    assert F.draw(spec).dropped == 2


@pytest.mark.parametrize("bad, message", [
    ({"series": []}, "series: expected a non-empty list"),
    ({"kind": "pie", "series": [{"x": [1], "y": [1]}]}, "kind: expected one of"),
    ({"series": [{"x": [1, 2], "y": [1]}]}, r"series\[0\]: x has 2 points, y has 1"),
    ({"series": [{"x": ["a"], "y": [1]}]}, r"series\[0\].x: expected numbers"),
    ({"series": [{"x": [1], "y": [1], "role": "guess"}]}, r"series\[0\].role"),
    ("not a dict", "expected a JSON object"),
])
def test_a_bad_spec_is_reported_not_raised(bad, message):
    d = F.draw(bad)
    assert d.uri is None and re.search(message, d.error)


def test_a_bad_spec_in_a_record_shows_its_error_on_the_page(tmp_path, fake_ledger_small):
    bad = rec("limits.bad_figure", "limits", 0.0, 0.0, True, figures=[{"series": "nope"}])
    page = B.build_report(tmp_path / "b", records=write_records(tmp_path / "r.jsonl", [bad])).read_text()
    assert "figure could not be drawn: series: expected a non-empty list" in page


def _title_box(spec):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig, _ = F.build_figure(spec)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return fig.axes[0].title.get_window_extent(canvas.get_renderer()), fig.bbox


@pytest.mark.parametrize("title", [
    "steel_catenary_riser: first 10 modes: work-precision (Chebyshev degree raised), both solvers on the same pencils",
    "invariance.variants.top_tensioned_sheared_current: chosen variant_4b1d4c561b7d against the full 3-D model "
    "variant_69782d409baf, positions and tensions along the riser",
])
def test_long_figure_titles_are_wrapped_inside_the_figure(title):
    box, figure = _title_box(line_spec(title))
    assert figure.x0 <= box.x0 and box.x1 <= figure.x1, (box, figure)


def test_wrap_title_breaks_at_spaces_and_keeps_line_breaks():
    wrapped = F.wrap_title("a " * 60 + "\n(3 point(s) not drawn)", width=30)
    assert all(len(line) <= 30 for line in wrapped.split("\n"))
    assert wrapped.endswith("\n(3 point(s) not drawn)")
    assert F.wrap_title("short") == "short"


def test_argand_is_drawn_with_equal_axes():
    spec = {"kind": "argand", "series": [{"x": [1.0, 2.0], "y": [0.5, -0.5], "role": "computed", "label": "m"}]}
    assert F.validate(spec)["aspect_equal"] is True
    assert F.draw(spec).uri


def test_parameter_parsing_of_variants():
    assert S.variant_parameter("P/P_cr=1.5") == ("P/P_cr", 1.5)
    assert S.variant_parameter("beta = 0.3") == ("beta", 0.3)
    assert S.variant_parameter("static2d") is None
    assert S.variant_parameter("M=3,B=2") is None


def test_error_lists_and_numbers_are_not_shown_as_exception_messages():
    rows = {r.case: S.record_row(r) for r in records()}
    assert rows["mms.static3d.pinned-pinned"]["error"] == ""       # a list of errors (convergence study)
    assert rows["hard.boundary_layer.1e-6"]["error"] == ""         # a number (hard case)
    assert "Newton did not converge" in rows["limits.catenary.cable_touchdown"]["error"]


def test_fallback_convergence_figure_has_the_expected_slope():
    (r,) = [r for r in records() if r.case == "mms.static3d.pinned-pinned"]
    (fig,) = S._fallback_order_figure(r)
    assert fig.uri and fig.error is None


def test_the_page_with_figures_stays_offline(page):
    from test_report import NETWORK_REF
    assert NETWORK_REF.search(page) is None
    assert "<script" not in page.lower() and "<link" not in page.lower()
    assert page.count('src="data:image/png;base64,') == page.count("<img ")


def test_no_parameter_curve_for_differences_or_cases_with_their_own_figures():
    diffs = [rec("c", "limits", 1e-12, 0.0, True, variant=f"P/P_cr={r}") for r in (1.1, 1.5, 2.0)]
    assert S.parameter_curves(diffs) == []
    values = [rec("c", "limits", r, r, True, variant=f"P/P_cr={r}") for r in (1.1, 1.5, 2.0)]
    assert len(S.parameter_curves(values)) == 1
    own = [rec("c", "limits", 1.1, 1.1, True, variant="P/P_cr=1.1", figures=[line_spec("own")]), *values[1:]]
    assert S.parameter_curves(own) == []


def test_the_dashboard_lists_each_cases_validity_warnings_once(page):
    from report_fixtures import STRAIN_WARNING

    data = S.prepare_dashboard(records(), {})
    (entry,) = data["validity_warnings"]
    assert entry["case"] == "limits.buckling.elastica.pinned-pinned"
    assert entry["warnings"] == [STRAIN_WARNING, "the cable (EI = 0) is in compression"]
    dash = _section(page, "dashboard")
    assert "Outside the model&#39;s validity" in dash or "Outside the model's validity" in dash
    assert dash.count("the strain T/EA reaches 0.4") == 1
    assert f'href="#{entry["anchor"]}"' in dash


def _render(name: str, recs) -> str:
    """One section of the page, rendered from ``recs`` alone."""
    return str(B.render_section(B.environment(), B.SECTIONS[name], B.RecordSet(list(recs), {}, None))["html"])


def test_a_speed_target_of_another_area_is_in_the_speed_section_and_said_not_met():
    # dynamics.moordyn.fairlead_tension records its speed target and curves beside its accuracy
    recs = [rec("dynamics.moordyn.fairlead_tension", "dynamics", 0.0268, 10.0, False, variant="dynamic cable",
                metric="speedup_vs_moordyn_at_100_segments", sense="at_least", problem="catenary line in surge",
                versus="MoorDyn, 100 segments", how="time read off each curve at MoorDyn's error, same run"),
            rec("dynamics.moordyn.fairlead_tension", "dynamics", 3e-4, 0.0, True, variant="MoorDyn N=200",
                metric="periodic fairlead-tension difference / amplitude", sense="at_most", tolerance=2e-3),
            rec("speed.statics.static3d_vs_static2d", "speed", 1.9, 3.0, True, variant="static3d",
                metric="time_ratio_static3d_over_static2d", sense="at_most", problem="planar riser", tol=1e-8,
                order=8)]
    assert [S.section_of(r) for r in recs] == ["speed", "dynamics", "speed"]
    (dyn,) = [a for a in S.prepare_dashboard(recs, {})["areas"] if a["area"] == "dynamics"]
    assert dyn["sections"] == ["dynamics", "speed"]  # the dashboard links both
    (inv,) = [a for a in S.prepare_dashboard(records(), {})["areas"] if a["area"] == "invariance"]
    assert inv["sections"] == ["limits", "variants"]
    speed = _render("speed", [r for r in recs if S.section_of(r) == "speed"])
    assert "1 of 2 targets met; not met:" in speed
    # the shortfall said plainly: the value, the target with its number, how much slower, than what
    assert ("speedup_vs_moordyn_at_100_segments</a> = 0.0268, where the target is at least 10 "
            "(37.3x slower than MoorDyn, 100 segments)") in speed
    assert "catenary line in surge; against MoorDyn, 100 segments" in speed  # what each target is measured on
    assert "planar riser; tol 1e-08; order 8" in speed
    assert "time read off each curve at MoorDyn&#39;s error, same run" in speed


def test_hard_runs_judged_by_their_own_metrics_are_not_counted_as_unconverged_solves():
    static = rec("hard.boundary_layer.1e-6", "hard", 1.0, 1.0, True, metric="converged", group="boundary layer",
                 converged=True, status=0, error=3e-9, time_s=1.2, reason="converged", error_metric="error vs catenary",
                 case_reference="elastic catenary away from the end layers")
    run = rec("hard.time.large_surge", "hard", 8.7e-6, 0.0, True, metric="|max_T(tol) - max_T(tol/10)| / max |T|",
              sense="at_most", tolerance=2.15e-3)
    data = S.prepare_hard([static, run])
    assert [r["case"] for r in data["rows"]] == ["hard.boundary_layer.1e-6"]
    assert {g["group"]: (g["converged"], g["total"]) for g in data["groups"]} == {"boundary layer": (1, 1)}
    assert [g["case"] for g in data["others"]] == ["hard.time.large_surge"]
    hard = _render("hard", [static, run])
    assert "(no group)" not in hard and "|max_T(tol) - max_T(tol/10)| / max |T|" in hard
    # the matrix says what its error is measured against, and each case's reference
    assert "3e-09<div class=\"how\">error vs catenary</div>" in hard
    assert "reference: elastic catenary away from the end layers" in hard


def test_a_case_group_says_its_reference_and_why_its_tolerance_is_that_number():
    reason = "ten round-offs of the closed form"
    recs = [rec("limits.x", "limits", 1.0, 1.0, True, variant=f"P={p}", metric="q", tolerance=1e-9,
                case_reference="the closed form of X (source Y)", tolerance_reason=reason) for p in (1, 2)]
    odd = rec("limits.y", "limits", 1.0, 1.0, True, metric="q", case_reference="Z",
              tolerance_reason="the case's reason")
    own = rec("limits.y", "limits", 2.0, 2.0, True, metric="r", tolerance_reason="a reason of its own")
    (x, y) = S.group_by_case([*recs, odd, own])
    assert (x["reference"], x["why"]) == ("the closed form of X (source Y)", reason)
    assert [row["why"] for row in x["rows"]] == ["", ""]  # said once, for the case
    assert y["why"] == "" and [row["why"] for row in y["rows"]] == ["the case's reason", "a reason of its own"]
    limits = _render("limits", [*recs, odd, own])
    assert "<strong>Reference:</strong> the closed form of X (source Y)" in limits
    assert f"<strong>Tolerance:</strong> {reason}" in limits and "tolerance: a reason of its own" in limits


def test_a_judged_row_says_how_far_its_value_is_from_its_reference():
    # 4.4449 against 4.4449 at six digits: the difference says by how much they differ
    close = rec("dynamics.x", "dynamics", 4.444896313241657, 4.444896313458795, True, tolerance=0.005)
    close.details["comparison"] = "relative"
    assert S.record_row(close)["difference"] == "(v - ref)/|ref| = -4.9e-11"
    absolute = rec("limits.x", "limits", 1.5e-12, 0.0, True, tolerance=1e-8)
    assert S.record_row(absolute)["difference"] == "v - ref = 1.5e-12"
    for quiet in (rec("d", "dynamics", 1.0, None, None, sense="info"), rec("d", "dynamics", math.nan, 1.0, False)):
        assert S.record_row(quiet)["difference"] == ""
    assert "(v - ref)/|ref| = -4.9e-11" in _render("dynamics", [close])


def test_a_scenes_validity_warnings_are_shown_with_its_model_variant_and_on_the_dashboard():
    warning = "the bending strain kappa D_o/2 of the outer fibre reaches 0.0363 at s = 253.565 m"
    r = rec("invariance.variants.chinese_lantern", "invariance", 0.0, None, None, variant="scene", sense="info",
            metric="chosen_is_full_3d", scene="chinese_lantern", warnings=[warning])
    (row,) = S.prepare_variants([r])["rows"]
    assert row["warnings"] == [warning]
    assert f'<li class="warning-text">{warning}</li>' in _render("variants", [r])
    judged = rec("invariance.variants.x", "invariance", 1e-9, 0.0, True, variant="scene", tolerance=1e-5, scene="x",
                 tolerance_reason="10 x the scene's collocation tolerance 1e-06")
    assert "tolerance 1e-05: 10 x the scene&#39;s collocation tolerance 1e-06)" in _render("variants", [judged])
    assert [w["case"] for w in S.validity_warnings([r])] == ["invariance.variants.chinese_lantern"]


def test_the_warnings_of_the_runs_a_case_keeps_are_on_the_dashboard():
    band = "the touchdown travelled over s = 781.3 .. 879.7 m, beyond the mesh's touchdown band"
    r = rec("hard.time.riser_3000m", "hard", 1.0, 1.0, True, metric="completed",
            **{"tol": {"warnings": [band], "steps": 10}, "tol/10": {"warnings": [band]}})
    assert S.record_warnings(r.details) == [band]
    assert S.validity_warnings([r]) == [{"case": "hard.time.riser_3000m", "anchor": S.anchor(r), "warnings": [band]}]


def test_the_observed_orders_say_their_reference_and_tolerance_once_per_kind():
    static = [rec(f"mms.static2d.{bc}", "mms", 4.0, 4.0, True, variant=f"static2d/{bc}/order 4",
                  metric="observed_order", tolerance=0.1, case_reference="the scheme's order 2K - 2",
                  tolerance_reason="within 0.1 over >= 4 refinements") for bc in ("clamped-loaded", "pinned-pinned")]
    timed = rec("mms.dynamic2d-time.clamped-loaded", "mms", 2.0, 2.0, True, metric="observed_order", tolerance=0.1,
                case_reference="the generalised-alpha method's order 2", tolerance_reason="within 0.1 over 4 dt")
    basis = S.prepare_mms([*static, timed])["basis"]
    assert [(b["cases"], b["reference"]) for b in basis] == [
        (["mms.static2d.clamped-loaded", "mms.static2d.pinned-pinned"], "the scheme's order 2K - 2"),
        (["mms.dynamic2d-time.clamped-loaded"], "the generalised-alpha method's order 2")]
    assert "<strong>Tolerance:</strong> within 0.1 over 4 dt." in _render("mms", [*static, timed])


def test_the_dashboard_names_the_registered_cases_without_a_record():
    recs = [rec("limits.x", "limits", 0.0, 0.0, True)]
    meta = {"command": "riser verify --quick", "started": "2026-12-13T10:00:00Z", "finished": "2026-12-13T10:01:00Z",
            "wall_time_s": 60.0, "jobs": 2, "reused": 0, "cases": 1, "git_commit": "abc1234", "code_hash": "c" * 64,
            "derivation_hash": "d" * 64, "versions": {"python": "3.11"},
            "machine": {"platform": "Linux-test", "machine": "x86_64", "cpus": 2},
            "registered_cases": ["limits.x", "speed.statics.work_precision"]}
    dash = S.prepare_dashboard(recs, meta)
    assert dash["missing_cases"] == ["speed.statics.work_precision"] and dash["n_registered"] == 2
    html = str(B.render_section(B.environment(), B.SECTIONS["dashboard"], B.RecordSet(recs, meta, None))["html"])
    assert "1 of the 2 registered cases have no record here" in html and "speed.statics.work_precision" in html
    assert "Every judged record passed (of the cases that were run)." in html


# --------------------------------------------------------------------------- #
# read as the report's reader reads it                                        #
# --------------------------------------------------------------------------- #
def test_no_html_id_is_on_the_page_twice_and_the_dashboard_links_to_the_rows(page):
    ids = re.findall(r' id="([^"]*)"', page)
    assert [i for i in set(ids) if ids.count(i) > 1] == []
    # the dashboard's failures are copies of rows of their sections: they link there
    dash = _section(page, "dashboard")
    failing = [r for r in records() if r.passed is False]
    for r in failing:
        assert f'<a href="#{S.anchor(r)}">{r.case}</a>' in dash
        assert f'id="{S.anchor(r)}"' not in dash and ids.count(S.anchor(r)) == 1


def test_records_sharing_case_variant_and_metric_have_their_own_anchors():
    # a stability map's u_cr at each beta (one variant), a speed target per problem
    a, b = (rec("dynamics.cantilever_flutter", "dynamics", u, u, True, variant="dynamic2d", metric="u_cr", beta=beta)
            for u, beta in ((5.6, 0.1), (7.0, 0.3)))
    assert S.anchor(a) != S.anchor(b)
    again = rec("dynamics.cantilever_flutter", "dynamics", 5.6, 5.6, True, variant="dynamic2d", metric="u_cr",
                beta=0.1, recorded_at="2026-12-14T09:00:00Z")
    assert S.anchor(again) == S.anchor(a)  # made again later, the same record keeps its id


def test_a_dimensionless_number_says_so_in_the_units_column():
    ratio = rec("limits.x", "limits", 1e-9, 0.0, True, metric="max_rel_diff", tolerance=1e-8)
    force = rec("limits.x", "limits", 3.0, 3.0, True, metric="end T", tolerance=1e-3, units="N")
    assert [S.record_row(r)["units_shown"] for r in (ratio, force)] == ["-", "N"]
    html = _render("limits", [ratio, force])
    assert "<td>-</td><td><span class=\"mark mark-ok\">ok</span>" in html
    assert "<td>N</td><td><span class=\"mark mark-ok\">ok</span>" in html


def test_a_judged_record_without_a_tolerance_reason_is_marked_and_a_data_record_is_not():
    reasoned = rec("hard.time.x", "hard", 1e-4, 0.0, True, metric="drift", tolerance=1e-3, sense="at_most",
                   tolerance_reason="tol^(2/3) of the run's largest |T|")
    silent = rec("hard.time.x", "hard", 2e-4, 0.0, True, metric="drift order 8", tolerance=1e-3, sense="at_most")
    data = rec("hard.time.x", "hard", 3.0, None, None, metric="steps", sense="info")
    rows = [S.record_row(r) for r in (reasoned, silent, data)]
    assert [row["why_missing"] for row in rows] == [False, True, False]
    html = _render("hard", [reasoned, silent, data])
    assert html.count("tolerance: the record gives no reason for it") == 1
    assert "tolerance: tol^(2/3) of the run&#39;s largest |T|" in html


def test_the_hard_matrix_says_why_its_tolerance_is_that_number():
    reason = "converged is 1 or 0 (solver status 0 or not): an exact comparison with the right outcome"
    solves = [rec(f"hard.boundary_layer.{k}", "hard", 1.0, 1.0, True, metric="converged", group="boundary layer",
                  converged=True, status=0, error=3e-9, time_s=1.2, reason="converged", tolerance_reason=reason)
              for k in ("1e-4", "1e-6")]
    data = S.prepare_hard(solves)
    assert data["why"] == reason and [row["why"] for row in data["rows"]] == ["", ""]  # said once
    assert _render("hard", solves).count("<strong>Tolerance:</strong> converged is 1 or 0") == 1


def _moordyn_study():
    """A time-domain work-precision study against a peer, and its speed target not met (as
    dynamics.moordyn.fairlead_tension records them)."""
    spec = {"title": "work-precision, catenary line", "x_label": "wall time per simulated second [s/s]",
            "y_label": "fairlead-tension error / amplitude [-]", "log_x": True, "log_y": True, "kind": "line",
            "series": [{"label": "project", "x": [0.1, 0.5], "y": [1e-2, 1e-4], "role": "computed"},
                       {"label": "MoorDyn v2", "x": [0.003, 0.06], "y": [2e-2, 1e-4], "role": "reference"}],
            "command": "riser bench dynamics"}
    common = dict(problem="catenary line in surge", figures=[spec], command="riser bench dynamics")
    return [
        rec("dynamics.moordyn.fairlead_tension", "dynamics", 1e-4, None, None, variant="dynamic cable",
            metric="work_precision", sense="info", solver="riser simulate", error_metric="RMS / amplitude",
            points=[{"tol": 1e-2, "error": 1e-2, "time_s": 0.1, "nodes": 249, "success": True}], **common),
        rec("dynamics.moordyn.fairlead_tension", "dynamics", 1e-4, None, None, variant="MoorDyn",
            metric="work_precision", sense="info", solver="MoorDyn v2", role="reference", error_metric="RMS / amplitude",
            points_note="tol is MoorDyn's step dt [s], nodes its segment count",
            points=[{"tol": 2.5e-3, "error": 2e-2, "time_s": 0.003, "nodes": 25, "success": True}], **common),
        rec("dynamics.moordyn.fairlead_tension", "dynamics", 0.0414, 10.0, False, variant="dynamic cable",
            metric="speedup_vs_moordyn_at_100_segments", sense="at_least", versus="MoorDyn v2, 100 segments",
            tolerance_reason="a target", **common),
    ]


def test_the_work_precision_diagram_states_its_speed_ratio_and_its_tables_their_units():
    recs = _moordyn_study()
    speed = _render("speed", recs)
    # under the diagram: the ratio, how much slower than which peer, the target, not met
    assert ("speedup_vs_moordyn_at_100_segments</a> = 0.0414: 24.2x slower than MoorDyn v2, 100 segments. "
            "Target: at least 10; not met.") in speed
    # the points' columns say what they hold: the study's time axis, the error's unit, the peer's tol
    assert "<th>error [-]</th><th>wall time per simulated second [s/s]</th>" in speed
    assert "tol is MoorDyn&#39;s step dt [s], nodes its segment count" in speed
    # and the dashboard's failure row says the slow-down too
    dash = str(B.render_section(B.environment(), B.SECTIONS["dashboard"], B.RecordSet(recs, {}, None))["html"])
    assert "24.2x slower than MoorDyn v2, 100 segments" in dash


def test_a_figure_caption_says_what_is_plotted_and_which_lines_are_references():
    spec = line_spec("inertia, intermediate depth, wheeler", "t [s]", "F [N]", log=False)
    drawn = F.draw(spec)
    assert drawn.shows == "F [N] against t [s]; dashed black: slope 4"
    html = _render("waves", [rec("waves.morison.x", "waves", 1e-6, 0.0, True, tolerance=1e-3, figures=[spec])])
    assert '<div class="shows">F [N] against t [s]; dashed black: slope 4</div>' in html


def test_a_speed_up_is_said_in_words_and_a_bound_about_zero_without_its_zero():
    fast = rec("speed.statics.x", "speed", 17.3963, 10.0, True, metric="speedup_vs_solve_bvp_at_1e-08",
               sense="at_least", versus="scipy solve_bvp")
    slow = rec("speed.statics.x", "speed", 0.25, 10.0, False, metric="speedup_vs_solve_bvp_at_1e-08",
               sense="at_least")
    bound = rec("speed.modes.x", "speed", 5e-10, 0.0, True, metric="error", sense="at_most", tolerance=1e-8)
    assert [S.pace(r) for r in (fast, slow, bound)] == ["17.4x faster than scipy solve_bvp",
                                                          "4x slower than the peer", ""]
    assert [S.target_text(r) for r in (fast, bound)] == ["at least 10", "at most 1e-08"]


def test_a_scene_that_needs_the_full_model_says_so_and_claims_no_tolerance():
    r = rec("invariance.variants.chinese_lantern", "invariance", 1.0, None, None, variant="scene", sense="info",
            metric="chosen_is_full_3d", tolerance=1e-5, scene="chinese_lantern",
            full_variant="variant_x", note="the scene needs the full 3-D model: nothing to compare")
    html = _render("variants", [r])
    assert "1 (data (not judged)): the scene needs the full 3-D model: nothing to compare" in html
    assert "tolerance 1e-05" not in html  # a data record claims nothing


def test_the_variants_case_says_yes_when_the_chosen_model_is_the_full_one():
    from verification.cases import invariance
    (m,) = invariance.compare_scene(invariance.ROOT / "scenes" / "greenhill_twisted_rod.toml")
    assert (m.metric, m.value, m.reference) == ("chosen_is_full_3d", 1.0, None)


def test_the_stability_map_says_why_its_tolerance_is_that_number():
    reason = "0.5 % of u_cr: the rounding of the published table"
    pts = [rec("dynamics.cantilever_flutter", "dynamics", u, u, True, variant="dynamic2d", metric="u_cr",
               tolerance=0.005, beta=b, tolerance_reason=reason) for b, u in ((0.1, 4.75), (0.2, 5.59))]
    silent = rec("dynamics.cantilever_flutter", "dynamics", 6.2, 6.2, True, variant="dynamic2d", metric="u_cr",
                 tolerance=0.005, beta=0.25)
    assert S.stability_map(pts)["why"] == reason
    assert _render("dynamics", pts).count(f"<strong>Tolerance:</strong> {reason}") == 1
    mixed = _render("dynamics", [*pts, silent])  # not shared: each row says its own, or that it gives none
    assert mixed.count(f"tolerance: {reason}") == 2 and "the record gives no reason for it" in mixed


def test_the_dynamics_section_names_the_time_domain_solvers_orders_and_its_work_precision():
    order = rec("mms.dynamic2d-time.clamped-loaded", "mms", 2.0013, 2.0, True, metric="observed_order",
                variant="dynamic2d-time/clamped-loaded/rho_inf 0.5", tolerance=0.1, expected_order=2,
                dt=[0.1, 0.05, 0.025, 0.0125, 0.00625])
    static = rec("mms.static2d.clamped-loaded", "mms", 4.004, 4.0, True, metric="observed_order", tolerance=0.1)
    recs = [order, static, *_moordyn_study()]
    rs = B.RecordSet(recs, {}, None)
    dyn = str(B.render_section(B.environment(), B.SECTIONS["dynamics"], rs)["html"])
    # the orders in time and space, linked to their rows in the mms section (no id repeated)
    assert f'<a href="#{S.anchor(order)}">mms.dynamic2d-time.clamped-loaded</a>' in dyn
    assert "2.0013" in dyn and "mms.static2d" not in dyn and f'id="{S.anchor(order)}"' not in dyn
    # the work-precision against the peer, linked to its diagram in the speed section
    speed = str(B.render_section(B.environment(), B.SECTIONS["speed"], rs)["html"])
    (anchor,) = re.findall(r'<div class="case-group" id="(wp-[^"]*)"', speed)
    assert f'<a href="#{anchor}">catenary line in surge</a>' in dyn


def test_a_cases_validity_warnings_are_shown_beside_the_case_too():
    band = "the touchdown travelled over s = 781.3 .. 879.7 m, beyond the mesh's touchdown band"
    recs = [rec("hard.time.riser_3000m", "hard", 2.8e-4, 0.0, True, metric="drift", sense="at_most", tolerance=2e-3,
                tolerance_reason="tol^(2/3)", warnings=[band]),
            rec("hard.time.riser_3000m", "hard", 1.0, 1.0, True, metric="completed", tolerance_reason="1 or 0",
                warnings=[band])]
    (group,) = S.group_by_case(recs)
    assert group["warnings"] == [band]  # once for the case
    html = _render("hard", recs)
    assert html.count(band.replace("'", "&#39;")) == 1 and "Outside the model's validity:" in html
