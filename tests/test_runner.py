"""verification.runner and `riser verify`: parallel runs, reuse, failures as records, files."""
from __future__ import annotations

import dataclasses
import functools
import io
import json
import math

import pytest

from riser import cli
from verification import registry, runner
from verification.records import read_records
from verification.registry import Case, Measurement

# All case modules registered before any test swaps CASES for synthetic ones.
registry.load_case_modules()


def _values(values, fail_with=None):
    if fail_with is not None:
        raise fail_with
    return [Measurement(value=v, reference=0.0, variant=f"v{i}") for i, v in enumerate(values)]


def _case(name, values=(0.0,), tolerance=1e-3, quick=True, fail_with=None, area="hard", sense="two_sided"):
    return Case(name=name, area=area, variant="synthetic", reference="zero", metric="difference",
                tolerance=tolerance, tolerance_reason="for the test", quick=quick, sense=sense,
                compute=functools.partial(_values, tuple(values), fail_with))


@pytest.fixture
def synthetic(monkeypatch):
    """The registry replaced by a few synthetic cases (workers fork and see the same list)."""
    cases = [_case("syn.pass", (0.0, 1e-4)), _case("syn.fail", (0.5,)),
             _case("syn.heavy", (0.0,), quick=False),
             _case("syn.raises", fail_with=RuntimeError("singular Jacobian at s = 3 m")),
             _case("syn.info", (2.0,), sense="info", area="speed")]
    monkeypatch.setattr(registry, "CASES", cases)
    return cases


@pytest.mark.parametrize("jobs", [1, 2])
def test_run_writes_judged_records_and_files(synthetic, tmp_path, jobs):
    res = runner.run(jobs=jobs, out_dir=tmp_path)
    assert [o.name for o in res.outcomes] == [c.name for c in synthetic]  # registration order
    by_case = {o.name: o for o in res.outcomes}
    assert [r.passed for r in by_case["syn.pass"].records] == [True, True]
    assert [r.passed for r in by_case["syn.fail"].records] == [False]
    assert by_case["syn.info"].records[0].passed is None
    assert res.status == 1 and not res.success
    assert res.summary()["counts"] == {"ok": 3, "fail": 2, "data": 1}
    # files: one per run, the latest, the meta
    assert res.run_file.parent == tmp_path and res.run_file.name.startswith("run-")
    as_json = lambda rs: [r.to_json() for r in rs]  # noqa: E731  (NaN != NaN: compare the text)
    assert as_json(read_records(res.run_file)) == as_json(res.records)
    assert as_json(read_records(tmp_path / runner.LATEST)) == as_json(res.records)
    meta = json.loads((tmp_path / runner.LATEST_META).read_text())
    assert meta["cases"] == 5 and meta["jobs"] == jobs and meta["counts"]["fail"] == 2
    for r in res.records:
        assert r.area and r.details["command"].startswith("riser verify -k")


def test_a_quick_run_names_every_registered_case_for_the_report_to_say_which_have_no_record(synthetic, tmp_path):
    res = runner.run(jobs=1, out_dir=tmp_path, quick=True)
    meta = json.loads((tmp_path / runner.LATEST_META).read_text())
    assert meta["registered_cases"] == sorted(c.name for c in synthetic)
    assert "syn.heavy" not in {r.case for r in res.records}  # the slow case: registered, not run


def test_a_case_that_raises_is_a_fail_record_and_the_run_goes_on(synthetic, tmp_path):
    res = runner.run(jobs=2, out_dir=tmp_path)
    (rec,) = [o for o in res.outcomes if o.name == "syn.raises"][0].records
    assert rec.passed is False and math.isnan(rec.value)
    assert rec.details["error"] == "RuntimeError: singular Jacobian at s = 3 m"
    assert "Traceback" in rec.details["traceback"]
    assert len(res.outcomes) == len(synthetic)
    line = runner.format_outcome([o for o in res.outcomes if o.name == "syn.raises"][0], 4, 5)
    assert "FAIL" in line and "singular Jacobian" in line


def test_unchanged_cases_are_reused_and_force_recomputes(synthetic, tmp_path):
    first = runner.run(jobs=1, out_dir=tmp_path)
    assert not any(o.reused for o in first.outcomes)
    second = runner.run(jobs=1, out_dir=tmp_path)
    reused = {o.name for o in second.outcomes if o.reused}
    # everything but the case that raised (its FAIL record is never cached)
    assert reused == {"syn.pass", "syn.fail", "syn.heavy", "syn.info"}
    assert "4 reused" in second.message
    assert [r.to_json() for o in second.outcomes if o.reused for r in o.records] == \
           [r.to_json() for o in first.outcomes if o.name in reused for r in o.records]
    forced = runner.run(jobs=1, out_dir=tmp_path, force=True)
    assert not any(o.reused for o in forced.outcomes)


def test_a_changed_case_parameter_is_recomputed(synthetic, tmp_path, monkeypatch):
    runner.run(jobs=1, out_dir=tmp_path)
    changed = [dataclasses.replace(c, tolerance=0.6) if c.name == "syn.fail" else c for c in synthetic]
    monkeypatch.setattr(registry, "CASES", changed)
    res = runner.run(jobs=1, out_dir=tmp_path)
    outcome = {o.name: o for o in res.outcomes}
    assert not outcome["syn.fail"].reused and outcome["syn.fail"].records[0].passed is True
    assert outcome["syn.pass"].reused


def test_the_key_follows_code_and_derivation_hashes():
    case = _case("syn.pass")
    assert runner.case_key(case, "a", "d") == runner.case_key(case, "a", "d")
    assert runner.case_key(case, "a", "d") != runner.case_key(case, "b", "d")
    assert runner.case_key(case, "a", "d") != runner.case_key(case, "a", "e")
    other = _case("syn.pass", values=(1.0,))  # a partial with other arguments
    assert runner.case_key(case, "a", "d") != runner.case_key(other, "a", "d")


def test_quick_selection_and_latest_keeps_other_cases(synthetic, tmp_path):
    full = runner.run(jobs=1, out_dir=tmp_path)
    quick = runner.run(quick=True, jobs=1, out_dir=tmp_path, force=True)
    assert "syn.heavy" not in {o.name for o in quick.outcomes}
    subset = runner.run(pattern="syn.pass", jobs=1, out_dir=tmp_path)
    assert [o.name for o in subset.outcomes] == ["syn.pass"]
    latest = read_records(tmp_path / runner.LATEST)
    assert {r.case for r in latest} == {r.case for r in full.records}  # merged, not replaced


def test_registered_cases_have_stable_parameters():
    for case in registry.CASES:
        text = json.dumps(case.parameters(), sort_keys=True, default=repr)
        assert " at 0x" not in text, case.name  # no memory addresses in a reuse key


# --------------------------------------------------------------------------- #
# the command line                                                            #
# --------------------------------------------------------------------------- #
def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    code = cli.run(argv, out, err)
    return code, out.getvalue(), err.getvalue()


def test_riser_verify_prints_one_line_per_case_and_exits_1_on_failure(synthetic, tmp_path):
    code, out, err = _cli(["verify", "--out", str(tmp_path), "-j", "1"])
    assert code == 1
    assert "5 cases: 0 reused" in out
    for c in synthetic:
        assert c.name in out
    assert "FAIL [v0] difference = 0.5 (reference 0" in out
    assert "wrote" in out


def test_riser_verify_json_and_passing_selection(synthetic, tmp_path, capsys):
    code, out, err = _cli(["verify", "-k", "syn.pass", "--out", str(tmp_path), "--json"])
    assert code == 0
    summary = json.loads(out)
    assert summary["counts"] == {"ok": 2, "fail": 0, "data": 0} and summary["cases"] == 1
    assert "syn.pass" in capsys.readouterr().err  # progress lines go to stderr with --json
    code, out, _ = _cli(["verify", "-k", "syn.pass", "--out", str(tmp_path), "--json"])
    assert json.loads(out)["reused"] == 1


def test_riser_verify_bad_selection_is_one_line(synthetic, tmp_path):
    code, out, err = _cli(["verify", "-k", "no_such_case", "--out", str(tmp_path)])
    assert code == 2 and err.count("\n") == 1 and "no case matches" in err
    code, _, err = _cli(["verify", "--area", "everywhere", "--out", str(tmp_path)])
    assert code == 2 and "area 'everywhere' is not one of" in err
    code, _, err = _cli(["verify", "--jobs", "0"])
    assert code == 2 and "positive integer" in err


def test_riser_verify_list(synthetic):
    code, out, _ = _cli(["verify", "--list", "--quick"])
    assert code == 0 and "syn.heavy" not in out and "4 cases" in out


def _die():
    import os
    os._exit(3)  # the worker process dies without a Python exception


def test_a_case_that_kills_its_worker_fails_alone(monkeypatch, tmp_path):
    cases = [_case("syn.a", (0.0,)), Case(name="syn.dies", area="hard", variant="synthetic", reference="-",
                                          metric="m", tolerance=0.0, tolerance_reason="for the test", compute=_die),
             _case("syn.b", (0.0,)), _case("syn.c", (0.0,))]
    monkeypatch.setattr(registry, "CASES", cases)
    res = runner.run(jobs=2, out_dir=tmp_path)
    outcome = {o.name: o for o in res.outcomes}
    assert outcome["syn.dies"].records[0].passed is False
    assert "worker process" in outcome["syn.dies"].error
    assert all(outcome[n].records[0].passed for n in ("syn.a", "syn.b", "syn.c"))


def test_an_empty_selection_writes_nothing(synthetic, tmp_path):
    res = runner.run(pattern="no_such_case", out_dir=tmp_path)
    assert res.outcomes == [] and res.run_file is None and res.message == "no case matches the selection"
    assert not any(tmp_path.iterdir())


def _hang():
    import time
    while True:             # a case that never returns (a solver loop without an exit)
        time.sleep(0.01)


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_case_past_its_time_limit_is_a_fail_record_saying_so(monkeypatch, tmp_path, jobs):
    cases = [_case("syn.a", (0.0,)), Case(name="syn.hangs", area="hard", variant="synthetic", reference="-",
                                          metric="m", tolerance=0.0, tolerance_reason="for the test", compute=_hang),
             _case("syn.b", (0.0,))]
    monkeypatch.setattr(registry, "CASES", cases)
    res = runner.run(jobs=jobs, out_dir=tmp_path, time_limit=0.5)
    outcome = {o.name: o for o in res.outcomes}
    hung = outcome["syn.hangs"]
    assert hung.records[0].passed is False and "time limit of 0.5 s" in hung.error
    assert 0.5 <= hung.wall_time < 5.0
    assert all(outcome[n].records[0].passed for n in ("syn.a", "syn.b"))


def test_riser_verify_rejects_a_non_positive_timeout(synthetic):
    code, _, err = _cli(["verify", "--timeout", "0"])
    assert code == 2 and "--timeout" in err


def test_riser_verify_on_a_dask_scheduler_gives_the_records_of_the_process_pool(synthetic, tmp_path):
    """The cases on a test-made 2-worker Dask cluster (threads: they see the synthetic registry) through
    the scheduler's address, as ``riser verify --scheduler`` runs them: the same records as in-process,
    and the same cache (an in-process run afterwards computes nothing)."""
    from distributed import LocalCluster

    def judged(res):
        # NaN != NaN: a value that is not a number compares as None
        return [(r.case, r.variant, r.metric, None if math.isnan(r.value) else r.value, r.passed)
                for r in res.records]

    local = runner.run(jobs=1, out_dir=tmp_path / "local")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        on_dask = runner.run(out_dir=tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert judged(on_dask) == judged(local)
    assert f"on the Dask scheduler at {cluster.scheduler_address}" in on_dask.message
    again = runner.run(jobs=1, out_dir=tmp_path / "dask")
    assert all(o.reused for o in again.outcomes if o.error is None)


def _sleep_then_pass():
    import time
    time.sleep(0.8)
    return [Measurement(value=0.0, reference=0.0)]


def test_a_case_with_its_own_longer_time_limit_gets_it(monkeypatch, tmp_path):
    long = Case(name="syn.long", area="hard", variant="synthetic", reference="-", metric="m", tolerance=0.0,
                tolerance_reason="for the test", compute=_sleep_then_pass, time_limit=5.0)
    short = dataclasses.replace(long, name="syn.short", time_limit=None)
    monkeypatch.setattr(registry, "CASES", [long, short])
    res = runner.run(jobs=1, out_dir=tmp_path, time_limit=0.5)
    outcome = {o.name: o for o in res.outcomes}
    assert outcome["syn.long"].records[0].passed, outcome["syn.long"].error
    assert outcome["syn.short"].records[0].passed is False and "time limit of 0.5 s" in outcome["syn.short"].error
