"""The registered dynamics cases: the quick ones run and pass, and follow the record conventions."""
from __future__ import annotations

import json

import pytest

from verification.builders import pipes
from verification.cases import dynamics as cd
from verification.registry import cases

FIGURE_KEYS = {"title", "x_label", "y_label", "log_x", "log_y", "kind", "series", "command"}


def test_dynamics_cases_are_registered():
    names = {c.name for c in cases(area="dynamics")}
    for name in ("dynamics.string", "dynamics.euler_zero_frequency", "dynamics.pipe_divergence",
                 "dynamics.cantilever_flutter", "dynamics.free_end_bc", "dynamics.ablation.coriolis",
                 "dynamics.ablation.rigidity", "dynamics.ablation.centrifugal", "dynamics.convergence",
                 "dynamics.scene.steel_catenary", "dynamics.scene.lazy_wave"):
        assert name in names
    assert "speed.modes.steel_catenary" in {c.name for c in cases(area="speed")}


@pytest.fixture(scope="module")
def quick_records():
    return [r for c in cases(area="dynamics") if c.quick for r in c.run()]


def test_quick_dynamics_cases_pass(quick_records):
    failed = [(r.case, r.metric, r.value, r.reference) for r in quick_records if r.passed is False]
    assert not failed
    assert len(quick_records) > 40


def test_records_carry_a_command_and_are_json_ready(quick_records):
    for r in quick_records:
        assert r.details.get("command", "").startswith("riser verify -k 'dynamics.")
        json.dumps(r.details)


def test_convergence_record_has_a_log_figure(quick_records):
    rec = next(r for r in quick_records if r.case == "dynamics.convergence" and "figures" in r.details)
    fig = rec.details["figures"][0]
    assert FIGURE_KEYS <= set(fig) and fig["log_y"] is True
    assert {s["role"] for s in fig["series"]} == {"computed", "reference"}
    assert rec.value > 0.5  # digits per degree: exponential convergence


def test_tension_and_pressure_shift_the_divergence_as_theory_says():
    """u^2 = pi^2 - Pi + Gamma: tension raises, pressurisation lowers the divergence speed."""
    import math

    from solvers import modes as md

    base = md.threshold(lambda u: pipes.tensioned_pipe_problem(u, 0.2, ("pinned", "pinned")), 2.8, 3.5,
                        kind="divergence", xtol=1e-9, n=20, k=8).value
    tens = md.threshold(lambda u: pipes.tensioned_pipe_problem(u, 0.2, ("pinned", "pinned"), Gamma=5.0), 3.5, 4.2,
                        kind="divergence", xtol=1e-9, n=20, k=8).value
    pres = md.threshold(lambda u: pipes.tensioned_pipe_problem(u, 0.2, ("pinned", "pinned"), Pi=3.0), 2.3, 2.9,
                        kind="divergence", xtol=1e-9, n=20, k=8).value
    assert pres < base < tens
    assert tens == pytest.approx(math.sqrt(math.pi ** 2 + 5.0), rel=1e-7)
    assert pres == pytest.approx(math.sqrt(math.pi ** 2 - 3.0), rel=1e-7)


@pytest.mark.slow
def test_s_jump_bisection_brackets_the_jump():
    jump = cd.s_jump(0.27, 0.31)
    lo, hi = jump["bracket"]
    assert 0.27 < lo < hi < 0.31 and hi - lo <= 1e-3
    assert jump["u_cr_above"] - jump["u_cr_below"] > 0.5
