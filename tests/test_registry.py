"""The verification registry and its records (Dedalus style: one test per registered case)."""
from __future__ import annotations

import dataclasses
import json
import math
import re

import numpy as np
import pytest

import generated
from verification import records as rec
from verification import registry
from verification.records import Record, read_records, write_records
from verification.registry import AREAS, CASES, Case, Measurement

registry.load_case_modules()  # every case module registered before CASES is read
QUICK_CASES = [case for case in CASES if case.quick]
HEX64 = re.compile(r"^[0-9a-f]{64}$")


@pytest.mark.parametrize("case", QUICK_CASES, ids=lambda c: c.name)
def test_case(case):
    records = case.run()
    assert records, f"{case.name} produced no records"
    failed = [f"{r.variant} {r.metric} = {r.value!r} vs {r.reference!r} (tol {r.tolerance:g})"
              for r in records if r.passed is False]  # None: a data record (sense "info"), not a claim
    assert not failed, f"{case.name}: " + "; ".join(failed)
    for r in records:
        assert r.case == case.name
        assert HEX64.match(r.code_hash) and HEX64.match(r.derivation_hash)
        assert r.wall_time >= 0.0
        if r.variant in generated.VARIANTS:
            assert r.derivation_hash == generated.load(r.variant).DERIVATION_HASH
        json.dumps(r.details)  # details must be plain JSON


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_case_is_described_and_lives_in_its_area(case):
    assert case.reference and case.metric and case.tolerance_reason
    assert case.area in AREAS and case.name.startswith(f"{case.area}.")
    fn = getattr(case.compute, "func", case.compute)  # functools.partial -> its function
    # the area's module, or a module of its own that the area's module imports (mms_dynamic)
    module = f"verification.cases.{case.area}"
    assert fn.__module__ == module or fn.__module__.startswith(module + "_")


def test_every_area_has_its_case_module_and_names_are_unique():
    names = [c.name for c in CASES]
    assert len(names) == len(set(names))
    assert registry.CASE_MODULES == tuple(f"verification.cases.{area}" for area in AREAS)
    assert {c.area for c in CASES} == set(AREAS)
    assert {f"ledger.generated_vs_sympy.{name}" for name in generated.VARIANTS} <= set(names)


def make_case(value, reference, tolerance, relative=False, name="test.synthetic"):
    return Case(name=name, area="hard", variant="synthetic", reference="a made-up number",
                metric="difference", tolerance=tolerance, tolerance_reason="for the test",
                relative=relative, compute=lambda: [Measurement(value=value, reference=reference)])


@pytest.mark.parametrize("value, reference, tolerance, relative, passed", [
    (2e-12, 0.0, 1e-12, False, False),   # exceeds its tolerance
    (5e-13, 0.0, 1e-12, False, True),
    (-2e-12, 0.0, 1e-12, False, False),  # the distance counts, not the sign
    (10.5, 10.0, 0.01, True, False),     # relative: 5 % > 1 %
    (10.05, 10.0, 0.01, True, True),
    (math.nan, 0.0, 1.0, False, False),  # NaN never passes
    (0.0, None, 1.0, False, False),      # nothing to compare with
])
def test_passed_follows_the_tolerance(value, reference, tolerance, relative, passed):
    (record,) = make_case(value, reference, tolerance, relative).run()
    assert record.passed is passed
    assert record.tolerance == tolerance
    assert record.details["comparison"] == ("relative" if relative else "absolute")


@pytest.mark.parametrize("value, reference, tolerance, relative, sense, passed", [
    (12.0, 10.0, 0.0, False, "at_least", True),     # a speed-up above its target
    (9.9, 10.0, 0.0, False, "at_least", False),     # ... and below it
    (9.9, 10.0, 0.02, True, "at_least", True),      # within a relative slack of 2 %
    (3.2, 3.0, 0.0, False, "at_most", False),       # a slow-down above its limit
    (2.5, 3.0, 0.0, False, "at_most", True),
    (math.nan, 10.0, 0.0, False, "at_least", False),
    (1e-3, None, 0.0, False, "info", None),         # data, not judged
])
def test_one_sided_and_informational_senses(value, reference, tolerance, relative, sense, passed):
    case = dataclasses.replace(make_case(value, reference, tolerance, relative), sense=sense)
    (record,) = case.run()
    assert record.passed is passed
    assert record.details["sense"] == sense


def test_unknown_sense_is_refused():
    with pytest.raises(ValueError, match="sense 'sideways' is not one of"):
        dataclasses.replace(make_case(0.0, 0.0, 0.0), sense="sideways")


def test_measurement_overrides_the_case_fields():
    case = dataclasses.replace(make_case(0.0, 0.0, 1e-12), compute=lambda: [
        Measurement(value=0.5, reference=0.0, tolerance=1.0, variant="v", metric="m", units="N")])
    (r,) = case.run()
    assert (r.variant, r.metric, r.units, r.tolerance, r.passed) == ("v", "m", "N", 1.0, True)


def test_measurement_overrides_whether_the_tolerance_is_relative():
    # 10.5 vs 10 within 0.1: passes relative (bound 1.0), fails absolute (bound 0.1)
    relative = dataclasses.replace(make_case(0.0, 0.0, 0.1, relative=True), compute=lambda: [
        Measurement(value=10.5, reference=10.0), Measurement(value=10.5, reference=10.0, relative=False)])
    kept, absolute = relative.run()
    assert kept.passed and kept.details["comparison"] == "relative"
    assert not absolute.passed and absolute.details["comparison"] == "absolute"


def test_records_carry_the_cases_reference_and_the_reason_of_their_tolerance():
    case = dataclasses.replace(make_case(0.0, 0.0, 1e-12), reference="the closed form of X (source Y)",
                               tolerance_reason="ten round-offs of the closed form", compute=lambda: [
        Measurement(value=0.0, reference=0.0),
        Measurement(value=0.5, reference=0.0, tolerance=1.0),  # its own tolerance: not the case's reason
        Measurement(value=0.5, reference=0.0, tolerance=1.0, details={"tolerance_reason": "its own"})])
    same, bare, own = case.run()
    assert [r.details.get("case_reference") for r in (same, bare, own)] == ["the closed form of X (source Y)"] * 3
    assert same.details["tolerance_reason"] == "ten round-offs of the closed form"
    assert "tolerance_reason" not in bare.details and own.details["tolerance_reason"] == "its own"


def test_a_model_variant_record_carries_the_warnings_riser_solve_prints_for_its_scene():
    # the Chinese lantern bends its outer fibre to 3.6 % (riser solve warns of it), the model's limit is 1 %
    (case,) = registry.cases("invariance.variants.chinese_lantern")
    (r,) = case.run()
    assert any("bending strain" in w for w in r.details["warnings"]), r.details["warnings"]


def test_the_catenary_differences_say_what_they_are_over_and_the_angle_is_in_radians():
    (case,) = registry.cases("benchmark.catenary.closed_form_vs_ode")
    units = {r.metric: r.units for r in case.run()}
    assert units == {"max_diff[x, y]/L": "", "max_diff[T]/max T": "", "max_diff[phi]": "rad"}


def test_the_rao_figure_draws_a_readable_span_of_the_compared_history():
    from verification.cases import waves_rao
    (case,) = registry.cases("waves.rao.rigid_body.heave.regular")
    (r,) = case.run()
    (figure,) = r.details["figures"]
    assert all(max(s["x"]) <= waves_rao.FIGURE_SPAN < waves_rao.TIMES[-1] for s in figure["series"])
    assert f"the first {waves_rao.FIGURE_SPAN:g} s of 300 s compared" in figure["title"]


def test_a_share_of_the_spectrum_is_dimensionless_beside_the_wave_heights():
    (case,) = registry.cases("waves.irregular.hs")
    units = {r.metric: r.units for r in case.run()}
    assert units == {"Hs_synthesised_m": "m", "Hs_components_m": "m", "band_share_of_m0": ""}


def test_a_damping_ratio_is_dimensionless_beside_the_decay_rates():
    (case,) = registry.cases("dynamics.time.structural_damping")
    units = {r.metric: r.units for r in case.run()}
    assert units["damping ratio from the decay per cycle, mode 1"] == ""
    assert {u for m, u in units.items() if m.startswith("Re lambda")} == {"1/s"}, units


def test_records_round_trip_through_json_lines(tmp_path):
    (heavy,) = registry.cases("heavy_column")
    records = heavy.run() + make_case(2e-12, 0.0, 1e-12).run() + [
        Record(case="c", variant="v", metric="m", value=math.nan, reference=None, tolerance=0.0,
               passed=False, details={"nested": {"list": [1, 2.5, "x"]}})]
    path = write_records(tmp_path / "sub" / "records.jsonl", records)
    assert len(path.read_text().splitlines()) == len(records)
    assert read_records(path) == records


def test_non_finite_numbers_are_written_as_null_and_read_back_as_nan(tmp_path):
    r = Record(case="c", variant="v", metric="m", value=math.inf, reference=None, tolerance=0.0, passed=False,
               details={"error": math.nan})
    path = write_records(tmp_path / "r.jsonl", [r])
    data = json.loads(path.read_text())  # strict JSON: the standard parser needs no extension
    assert data["value"] is None and data["reference"] is None and data["details"]["error"] is None
    (back,) = read_records(path)
    assert math.isnan(back.value) and back.reference is None


def test_numpy_details_are_written_as_plain_json(tmp_path):
    r = Record(case="c", variant="v", metric="m", value=1.0, reference=1.0, tolerance=0.0, passed=True,
               details={"array": np.arange(3.0), "scalar": np.float64(0.25), "count": np.int64(4)})
    (back,) = read_records(write_records(tmp_path / "r.jsonl", [r]))
    assert back.details == {"array": [0.0, 1.0, 2.0], "scalar": 0.25, "count": 4}


def test_unknown_record_keys_are_refused():
    line = json.dumps({**dataclasses.asdict(make_case(0.0, 0.0, 1.0).run()[0]), "colour": "red"})
    with pytest.raises(ValueError, match="colour"):
        Record.from_json(line)


def test_register_refuses_duplicates_and_bad_areas(monkeypatch):
    monkeypatch.setattr(registry, "CASES", [])
    case = make_case(0.0, 0.0, 1.0)
    assert registry.register(case) is case
    with pytest.raises(ValueError, match="already registered"):
        registry.register(make_case(1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="area"):
        dataclasses.replace(case, area="somewhere")
    with pytest.raises(ValueError, match="reason"):
        dataclasses.replace(case, tolerance_reason=" ")


def test_case_selection():
    assert [c.name for c in registry.cases("heavy_column")] == ["benchmark.heavy_column.chebyshev"]
    assert {c.name for c in registry.cases("benchmark.elastica.*")} == {
        "benchmark.elastica.pinned_pinned", "benchmark.elastica.clamped_free"}
    assert all(c.area == "ledger" for c in registry.cases(area="ledger"))
    assert registry.cases("generated_vs_sympy", area="benchmark") == []
    assert registry.cases() == CASES
    with pytest.raises(ValueError, match="area"):
        registry.cases(area="everything")


def test_code_hash_follows_the_source_files(tmp_path):
    for folder in rec.CODE_FOLDERS:
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "a.py").write_text("x = 1\n")
    (tmp_path / "report").mkdir()
    (tmp_path / "report" / "b.py").write_text("y = 2\n")
    first = rec.code_hash(tmp_path)
    (tmp_path / "report" / "b.py").write_text("y = 3\n")  # outside the hashed folders
    (tmp_path / "solvers" / "__pycache__").mkdir()
    (tmp_path / "solvers" / "__pycache__" / "a.py").write_text("cached")
    assert rec.code_hash(tmp_path) == first
    (tmp_path / "solvers" / "a.py").write_text("x = 2\n")
    assert rec.code_hash(tmp_path) != first
    assert HEX64.match(rec.code_hash())


def test_derivation_hash_of_a_variant_and_of_all():
    hashes = rec.derivation_hashes()
    assert set(hashes) == set(generated.VARIANTS)
    assert rec.derivation_hash("static2d") == generated.load("static2d").DERIVATION_HASH
    combined = rec.derivation_hash(None)
    assert HEX64.match(combined) and combined not in hashes.values()
    assert rec.derivation_hash("reference") == combined


# --------------------------------------------------------------------------- #
# the registered case modules                                                 #
# --------------------------------------------------------------------------- #
def test_mms_studies_are_registered_for_every_variant_and_order():
    from verification.builders import mms
    from verification.cases import mms as studies
    static = [c for c in registry.cases(area="mms") if c.compute.func.__module__ == studies.__name__]
    names = {c.name for c in static}
    assert names == {f"mms.{case}.{bc}" for case, bc in studies.STUDIES}
    assert {bc for _, bc in studies.STUDIES} == set(mms.BC_SETS)
    # the rest of the area: the time-domain solver's studies (tests/test_mms_dynamic.py)
    assert {c.name for c in registry.cases(area="mms")} - names == {c.name for c in registry.cases("mms.dynamic*")}
    for c in registry.cases(area="mms"):
        assert c.metric == "observed_order" and c.tolerance == 0.1 and c.quick
    for name, _ in studies.STUDIES:
        for order in studies.ORDERS:
            levels = studies.registered_levels(name, order)
            assert len(levels) >= 5 and levels[-2:] == mms.LEVELS[order][-2:]  # the judged pair is LEVELS'
            if name.startswith("jump"):
                assert all(n % 2 == 0 for n in levels)  # the join at L/2 is a mesh point


def test_an_mms_record_carries_its_convergence_curve():
    (case,) = registry.cases("mms.static2d.loaded-clamped")
    records = case.run()
    assert [r.reference for r in records] == [4.0, 6.0, 8.0]
    for r in records:
        assert r.passed and len(r.details["h"]) == len(r.details["error"]) >= 5  # >= 4 refinements
        (fig,) = r.details["figures"]
        assert fig["log_x"] and fig["log_y"] and {s["role"] for s in fig["series"]} == {"computed", "reference"}
        assert fig["series"][0]["y"] == r.details["error"]
        # the errors fall with h: the slope is measured, not copied
        assert all(a > b for a, b in zip(r.details["error"], r.details["error"][1:]))


def test_heavy_cases_are_not_quick():
    heavy = {c.name for c in registry.CASES if not c.quick}
    assert "ledger.codegen.regeneration" in heavy
    assert {c.name for c in registry.CASES if c.name.startswith("invariance.variants.")} <= heavy
    assert registry.cases("speed.codegen.generated_vs_hand")[0].sense == "at_most"


def test_a_model_variant_case_per_example_scene():
    from verification.builders import scenes
    stems = {p.stem for p in scenes.scene_paths()}
    assert stems and {c.name for c in registry.CASES if c.name.startswith("invariance.variants.")} == \
        {f"invariance.variants.{s}" for s in stems}
    assert not any("invalid" in c.name for c in registry.CASES)


def test_scene_tolerance_follows_the_solver_tolerance():
    from types import SimpleNamespace
    from verification.cases import invariance
    scene = SimpleNamespace(solver=SimpleNamespace(tol=1e-8))
    assert invariance.tolerance_for(scene, False)[0] == pytest.approx(1e-7)
    tol, reason = invariance.tolerance_for(scene, True)
    assert tol == pytest.approx(1e-3) and "CURRENT_RTOL" in reason


def test_full_features_are_3d_with_torsion_for_a_rod():
    from derivation.features import Features
    from verification.builders import scenes
    planar = Features(planar=True, dynamic=False, torsion=False, bending=True).normalised()
    full = scenes.full_features(planar)
    assert full.planar is False and full.torsion is True
    cable = Features(planar=True, dynamic=False, torsion=False, bending=False).normalised()
    assert scenes.full_features(cable).planar is False


def test_codegen_differing_files(tmp_path):
    from verification.bench import codegen as bench_codegen
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "x.py").write_text("1")
    (b / "x.py").write_text("1")
    assert bench_codegen.differing_files(a, b) == []
    (b / "x.py").write_text("2")
    (a / "y.py").write_text("only here")
    assert bench_codegen.differing_files(a, b) == ["x.py", "y.py"]


def test_elastica_closed_form_shape_matches_the_elliptic_integrals():
    from verification.references import statics as ref
    for ratio in (1.01, 1.5, 2.0):
        state = ref.elastica_from_load(ratio, "pinned-pinned")
        lateral, along = ref.elastica_shape_pinned(np.array([0.0, 0.5, 1.0]), ratio)
        assert lateral[1] == pytest.approx(state.deflection_ratio, abs=1e-12)   # mid-span deflection k/K
        assert along[2] == pytest.approx(state.chord_ratio, abs=1e-12)          # chord 2E/K - 1
        assert abs(lateral[0]) < 1e-12 and abs(along[0]) < 1e-12


def test_clamped_free_elastica_shape_is_half_the_pinned_column_of_twice_the_length():
    from verification.references import statics as ref
    for ratio in (1.01, 1.5, 2.0):
        state = ref.elastica_from_load(ratio, "clamped-free")
        lateral, along = ref.elastica_shape(np.array([0.0, 1.0]), ratio, "clamped-free")
        assert lateral[0] == pytest.approx(0.0, abs=1e-12) and along[0] == pytest.approx(0.0, abs=1e-12)
        assert lateral[1] == pytest.approx(state.deflection_ratio, abs=1e-12)  # tip deflection 2k/K
        assert along[1] == pytest.approx(state.chord_ratio, abs=1e-12)         # tip height 2E/K - 1
    with pytest.raises(ValueError, match="support 'fixed-fixed'"):
        ref.elastica_shape(np.array([0.0]), 1.5, "fixed-fixed")


def _reason_texts():
    """(file, line, text) of every tolerance_reason written in the case modules: a keyword
    argument or a dict entry, plain or f-string (the literal parts) or a concatenation."""
    import ast
    from pathlib import Path

    def texts(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.value
        elif isinstance(node, ast.JoinedStr):
            yield "".join(v.value if isinstance(v, ast.Constant) else "{}" for v in node.values)
        elif isinstance(node, ast.BinOp):
            yield from texts(node.left)
            yield from texts(node.right)

    for path in sorted((Path(rec.ROOT) / "verification" / "cases").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            values = ([node.value] if isinstance(node, ast.keyword) and node.arg == "tolerance_reason" else
                      [v for k, v in zip(node.keys, node.values) if isinstance(k, ast.Constant)
                       and k.value == "tolerance_reason"] if isinstance(node, ast.Dict) else [])
            for v in values:
                for t in texts(v):
                    yield path.name, v.lineno, t


def test_a_tolerance_reason_starts_with_its_number_not_the_name_of_a_constant():
    # the report shows the reason beside the number: "TIPPING_ERROR_FACTOR x E" or
    # "verification.cases.dynamics_moordyn.DIFFERENCE_200: ..." names code the reader cannot see
    found = list(_reason_texts())
    assert len(found) > 50  # the scan reads the cases' reasons (106 of them when this was written)
    named = [(f, line, t[:60]) for f, line, t in found if re.match(r"\s*[\w.]*\b[A-Z][A-Z0-9]*_[A-Z0-9_]+\b", t)]
    assert named == []
