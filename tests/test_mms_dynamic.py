"""Order of accuracy of the time-domain solver by manufactured solutions (II.112).

One test per registered case of :mod:`verification.cases.mms_dynamic` (Dedalus
style: the registry holds the cases, the tests are parametrized over it): the
observed orders in time (2, generalised-alpha) and in space (2K - 2, Lobatto
IIIA at the mesh points), each on the last two of four refinements, with the
measured values in the messages.  See :mod:`verification.builders.mms_dynamic`
for the manufactured solutions, parameters and levels.  The studies are cached
per process, so the registry's own run of these quick cases reuses them.
"""
from __future__ import annotations

import numpy as np
import pytest

from verification import registry
from verification.builders import mms_dynamic as D
from verification.cases.mms_dynamic import ORDER_TOLERANCE

DYNAMIC_CASES = registry.cases("mms.dynamic*")


def test_the_dynamic_studies_are_registered_in_the_mms_area():
    assert {c.name for c in DYNAMIC_CASES} == {f"mms.{name}.{D.STUDY_BC_SET[study]}"
                                                for name, (_, study) in D.CASES.items()}
    assert {c.variant for c in DYNAMIC_CASES} == {"dynamic2d", "dynamic3d"}
    for c in DYNAMIC_CASES:
        assert c.area == "mms" and c.metric == "observed_order" and c.tolerance == ORDER_TOLERANCE and c.quick


def _describe(r) -> str:
    d = r.details
    sizes = d.get("dt") or d.get("h")
    return (f"{r.variant}: {'dt' if 'dt' in d else 'h'} {', '.join(f'{x:.4g}' for x in sizes)}, "
            f"errors {', '.join(f'{e:.3e}' for e in d['error'])}, "
            f"observed orders {', '.join(f'{p:.4f}' for p in d['observed'])} (expected {d['expected_order']})")


@pytest.mark.parametrize("case", DYNAMIC_CASES, ids=lambda c: c.name)
def test_observed_orders_match_the_schemes(case):
    records = case.run()
    orders = [r for r in records if r.metric == "observed_order"]
    assert len(orders) == 2, [r.variant for r in records]
    for r in orders:
        detail = _describe(r)
        print(detail)
        d = r.details
        assert len(d["error"]) == 5, detail                      # four refinements
        assert all(a > b for a, b in zip(d["error"], d["error"][1:])), detail
        last = d["observed"][-2:]
        assert all(abs(p - d["expected_order"]) < ORDER_TOLERANCE for p in last), detail
        assert r.passed and r.value == d["observed"][-1], detail
    others = [r for r in records if r.metric != "observed_order"]
    for r in others:
        print(f"{r.variant} {r.metric} = {r.value:.3e} (at most {r.reference + r.tolerance:g})")
        assert r.passed, f"{r.variant} {r.metric} = {r.value!r}, claimed at most {r.reference + r.tolerance!r}"
    if case.name.endswith("time.clamped-loaded"):
        (bound,) = [r for r in others if r.metric == "dt_omega_max"]
        assert bound.value < 1.0, f"dt omega_max = {bound.value:.3f} at the coarsest step: pre-asymptotic"
    else:
        (linear,) = [r for r in others if r.metric == "linear_motion_error"]
        assert linear.value <= 1e-10, f"a linear motion in the collocation space: error {linear.value:.3e}"


@pytest.mark.parametrize("name", sorted(D.CASES))
def test_the_symbolic_source_closes_the_generated_equations(name):
    """q = w*_s - f(s, w*) - A w*_t, derived from the SymPy system, against the generated
    module's rhs and A with w*_s by central differences: the source and the generated code
    describe the same equations (II.112)."""
    c = D.case(name)
    module = c.module
    s = np.linspace(3.0, D.LENGTH - 3.0, 7)
    time = 0.37
    h = 1e-3
    w = c.exact(s, time)
    w_s = (c.exact(s + h, time) - c.exact(s - h, time)) / (2 * h)
    params = {k: (v(s) if callable(v) else v) for k, v in c.params.items()}
    closure = w_s - module.rhs(s, w, params) - np.einsum("ijk,jk->ik", module.A(s, params), c.rate(s, time))
    scale = np.abs(w_s).max(axis=1) + np.abs(module.rhs(s, w, params)).max(axis=1) + 1e-300
    mismatch = np.abs(closure - c.source(s, time)).max(axis=1) / scale
    # central differences with h = 1e-3 m on functions varying over ~40 m: truncation ~1e-9
    # relative; round-off of the difference ~1e-13 / 1e-3 = 1e-10
    assert mismatch.max() < 1e-7, dict(zip(module.STATES, mismatch))
