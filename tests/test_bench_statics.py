"""Tests of the statics benchmark's pieces (verification/bench/statics.py) and of the
records it becomes (verification/cases/speed.py).  No timing is asserted:
the benchmark's numbers are printed by ``riser bench statics``, not judged here."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from generated import static2d
from solvers.catenary import solve_suspended
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state
from verification.bench import statics as bs
from verification.cases import speed as cs

IDX = static2d.STATE_INDEX
L1, L2, SPAN = 400.0, 600.0, 800.0
W1, W2, EA, EI1, EI2 = 1000.0, 600.0, 5.0e9, 1.0e7, 3.0e7


def two_segment_problem() -> StaticProblem:
    """A heavy pipe pinned at (0, 0) and (800 m, 0): two segments whose weight and EI jump."""
    def params(W, EI):
        p = {name: 0.0 for name in static2d.PARAMS}
        p.update(EA=EA, EI_eta=EI, W=W)
        return p
    bcs = [fix_state(static2d, "a", "x", 0.0), fix_state(static2d, "a", "y", 0.0),
           fix_state(static2d, "a", "Omega_eta", 0.0), fix_state(static2d, "a", "s_star", 0.0),
           fix_state(static2d, "b", "x", SPAN), fix_state(static2d, "b", "y", 0.0),
           fix_state(static2d, "b", "Omega_eta", 0.0)]
    return StaticProblem(static2d, [Segment(0.0, L1, params(W1, EI1), "heavy"),
                                    Segment(L1, L1 + L2, params(W2, EI2), "light")], bcs)


def sagging_guess(s):
    """The elastic catenary of the mean weight (no bending): close enough for Newton."""
    L = L1 + L2
    W = (W1 * L1 + W2 * L2) / L
    cable = solve_suspended(L, W, EA, SPAN, 0.0)
    s = np.asarray(s, dtype=float)
    prof = cable.profile(np.clip(s, 0.0, L))
    return np.array([prof.T, np.zeros_like(s), W * cable.H / prof.T ** 2, prof.phi, prof.x, prof.y,
                     s * (1.0 + prof.T / EA)])


@pytest.fixture(scope="module")
def problem():
    return two_segment_problem()


def test_stacked_bvp_jacobians_match_finite_differences(problem):
    bvp = bs.StackedBVP(problem, scale=np.array([1e6, 1e3, 1e-3, 1.0, 1e3, 1e3, 1e3]))
    t = np.linspace(0.0, 1.0, 5)
    Y = bvp.stack(sagging_guess, t)
    J = bvp.fun_jac(t, Y)
    eps = 1e-6
    for col in range(Y.shape[0]):
        dY = np.zeros_like(Y)
        dY[col] = eps * max(1.0, float(np.max(np.abs(Y[col]))))
        fd = (bvp.fun(t, Y + dY) - bvp.fun(t, Y - dY)) / (2 * dY[col])
        # central differences: truncation O(eps^2) ~ 1e-12, round-off ~ 1e-16 / 1e-6 relative
        assert np.allclose(J[:, col], fd, rtol=1e-6, atol=1e-6 * np.max(np.abs(J)))
    ya, yb = Y[:, 0] * 1.01, Y[:, -1] * 0.99
    dA, dB = bvp.bc_jac(ya, yb)
    for col in range(Y.shape[0]):
        e = np.zeros(Y.shape[0])
        e[col] = 1e-3
        # the conditions are linear in the states here: differences are exact to round-off
        assert np.allclose((bvp.bc(ya + e, yb) - bvp.bc(ya - e, yb)) / 2e-3, dA[:, col], atol=1e-9)
        assert np.allclose((bvp.bc(ya, yb + e) - bvp.bc(ya, yb - e)) / 2e-3, dB[:, col], atol=1e-9)


def test_stacked_bvp_join_rows_keep_the_bending_moment_continuous(problem):
    bvp = bs.StackedBVP(problem)
    i = IDX["Omega_eta"]
    mean = 0.5 * (EI1 + EI2)
    assert bvp.join_left[0, i] == pytest.approx(EI1 / mean, rel=1e-15)
    assert bvp.join_right[0, i] == pytest.approx(EI2 / mean, rel=1e-15)
    others = [k for k in range(static2d.N) if k != i]
    assert np.all(bvp.join_left[0, others] == 1.0) and np.all(bvp.join_right[0, others] == 1.0)


def test_stacked_solve_bvp_reproduces_solve_static_on_two_segments(problem):
    ref = solve_static(problem, sagging_guess, tol=1e-11, order=8)
    assert ref.success, ref.message
    scale = bs.state_scales(sagging_guess(np.linspace(0, L1 + L2, 101)),
                            [static2d.STATE_UNITS[n] for n in static2d.STATES])
    bvp = bs.StackedBVP(problem, scale)
    t0 = np.linspace(0.0, 1.0, 33)
    sol = solve_bvp(bvp.fun, bvp.bc, t0, bvp.stack(sagging_guess, t0), fun_jac=bvp.fun_jac,
                    bc_jac=bvp.bc_jac, tol=1e-7, max_nodes=20000)
    assert sol.success, sol.message
    s, w, seg = bvp.unstack(sol.x, sol.y)
    assert np.array_equal(np.unique(seg), [0, 1])
    for k in (0, 1):
        sel = seg == k
        exact = ref.sol.on_segment(k, s[sel])
        for name in ("T", "Omega_eta", "phi", "x", "y"):
            i = IDX[name]
            err = np.max(np.abs(w[i, sel] - exact[i])) / np.max(np.abs(ref.w[i]))
            # solve_bvp at tol 1e-7 (a residual bound relative to 1 + |f| in scaled
            # states): its 4th-order solution is ~1e-8..1e-7 relative; a wrong join
            # (Omega continuous instead of EI Omega) or a missed L_k factor is >1e-2
            assert err < 1e-5, (k, name, err)
    # the bending moment is continuous at the join, the curvature jumps by EI1/EI2
    om_left = w[IDX["Omega_eta"], seg == 0][-1]
    om_right = w[IDX["Omega_eta"], seg == 1][0]
    assert EI1 * om_left == pytest.approx(EI2 * om_right, rel=1e-9)
    assert not om_left == pytest.approx(om_right, rel=1e-3)


def test_stacked_bvp_rejects_sources_and_bad_scales(problem):
    import dataclasses
    with_source = dataclasses.replace(problem, source=lambda s: np.zeros((static2d.N, len(s))))
    with pytest.raises(ValueError, match="source"):
        bs.StackedBVP(with_source)
    with pytest.raises(ValueError, match="scale"):
        bs.StackedBVP(problem, scale=np.ones(3))


def test_segment_mesh_is_the_common_t_grid_on_every_segment(problem):
    mesh = bs.segment_mesh(problem, np.linspace(0.0, 1.0, 5))
    assert np.allclose(mesh, np.concatenate([np.linspace(0, L1, 5), np.linspace(L1, L1 + L2, 5)[1:]]))


# --------------------------------------------------------------------------- #
# reading the work-precision curves                                          #
# --------------------------------------------------------------------------- #
def _rows(errors, times, success=None):
    success = success or [True] * len(errors)
    return [{"error": e, "time": t, "success": ok} for e, t, ok in zip(errors, times, success)]


def test_time_to_reach_interpolates_log_time_in_log_error():
    rows = _rows([1e-6, 1e-10], [0.1, 10.0])
    interp, measured = bs.time_to_reach(rows, 1e-8)
    # halfway in log error -> halfway in log time: sqrt(0.1 * 10) = 1
    assert interp == pytest.approx(1.0, rel=1e-12)
    assert measured == 10.0


def test_time_to_reach_uses_the_first_crossing_and_skips_failures():
    rows = _rows([1e-5, float("nan"), 1e-7, 1e-9, 1e-7], [1.0, 5.0, 2.0, 4.0, 3.0],
                 success=[True, False, True, True, True])
    interp, measured = bs.time_to_reach(rows, 1e-8)
    assert interp == pytest.approx(2.0 * 2.0 ** 0.5, rel=1e-12)   # between (1e-7, 2 s) and (1e-9, 4 s)
    assert measured == 4.0


def test_time_to_reach_without_a_crossing():
    assert bs.time_to_reach(_rows([1e-5, 1e-6], [1.0, 2.0]), 1e-8) == (math.inf, math.inf)
    assert bs.time_to_reach(_rows([1e-9, 1e-10], [3.0, 2.0]), 1e-8) == (2.0, 2.0)


def test_speedups_take_the_best_order_and_report_a_missing_peer_as_inf():
    runs = {"solve_static order 6": _rows([1e-6, 1e-10], [0.01, 1.0]),
            "solve_static order 8": _rows([1e-6, 1e-10], [0.04, 1.0]),
            bs.BVP: _rows([1e-6, 1e-10], [1.0, 100.0])}
    out = bs.speedups(runs)
    assert out["best_order"] == "solve_static order 6"      # 0.1 s at 1e-8; order 8 needs 0.2 s
    assert out["speedup"]["interpolated"] == pytest.approx(10.0 / 0.1, rel=1e-12)
    runs[bs.BVP] = _rows([1e-6], [1.0])
    assert math.isinf(bs.speedups(runs)["speedup"]["interpolated"])


# --------------------------------------------------------------------------- #
# records                                                                     #
# --------------------------------------------------------------------------- #
def _fake_benchmark():
    runs = {"solve_static order 8": [{"tol": 1e-6, "error": 1e-6, "time": 0.01, "nodes": 50, "unknowns": 999,
                                      "success": True, "message": "ok"},
                                     {"tol": 1e-10, "error": 1e-10, "time": 1.0, "nodes": 90, "unknowns": 1999,
                                      "success": True, "message": "ok"}],
            bs.BVP: [{"tol": 1e-4, "error": 1e-6, "time": 1.0, "nodes": 500, "unknowns": 3500, "success": True,
                      "message": "ok"},
                     {"tol": 1e-6, "error": float("nan"), "time": 9.0, "nodes": 9000, "unknowns": 63000,
                      "success": False, "message": "The maximum number of mesh nodes is exceeded."}]}
    sc = {"scene": "fake", "variant": "static2d", "reference": {"order": 10}, "runs": runs}
    sc.update(bs.speedups(runs))
    return {"scenes": {"fake": sc}, "error_metric": "max |Omega - ref| / max |Omega|"}


def test_work_precision_records_follow_the_shared_conventions():
    ms = cs.work_precision_measurements(_fake_benchmark())
    wp = [m for m in ms if m.metric == "work_precision"]
    assert [m.details["solver"] for m in wp] == ["solve_static order 8", bs.BVP]
    for m in wp:
        assert m.sense == "info" and m.reference is None
        assert set(m.details) >= {"problem", "solver", "error_metric", "points", "command", "figures"}
        assert all(set(p) >= {"tol", "error", "time_s", "nodes", "success"} for p in m.details["points"])
        fig = m.details["figures"][0]
        assert fig["log_x"] and fig["log_y"] and fig["kind"] == "line"
        assert {s["role"] for s in fig["series"]} == {"computed", "reference"}
    assert wp[0].value == 1e-10
    assert wp[1].value == 1e-6 and math.isnan(wp[1].details["points"][1]["error"])  # a failure is a data point
    (target,) = [m for m in ms if m.metric.startswith("speedup_vs_solve_bvp_at_")]
    assert target.sense == "at_least" and target.reference == 10.0 and target.tolerance == 0.0
    assert math.isinf(target.value)  # solve_bvp never reached 1e-8 in the fake data


def test_variants_records_are_at_most_targets():
    out = {"tol": 1e-8, "order": 8, "planar_s": 0.01, "three_d_s": 0.025, "ratio": 2.5, "planar_nodes": 50,
           "three_d_nodes": 50, "max_rel_diff": 1e-16, "both_converged": True, "repeats": 10}
    (m,) = cs.variants_measurements([out])
    assert m.metric == "time_ratio_static3d_over_static2d" and m.sense == "at_most"
    assert m.value == 2.5 and m.reference == 3.0 and m.tolerance == 0.0
    assert m.details["command"] == "riser bench variants"


def test_speed_cases_are_registered_and_not_quick():
    from verification.registry import cases
    names = {c.name: c for c in cases(area="speed")}
    assert {"speed.statics.work_precision", "speed.statics.static3d_vs_static2d"} <= set(names)
    assert not names["speed.statics.work_precision"].quick
    assert not names["speed.statics.static3d_vs_static2d"].quick


def test_a_speed_target_says_what_it_asks_in_its_reason():
    # "a target: met or not met" alone did not say against what, at which error, by how much
    ms = cs.work_precision_measurements(_fake_benchmark())
    (target,) = [m for m in ms if m.metric.startswith("speedup_vs_solve_bvp_at_")]
    assert target.details["tolerance_reason"] == ("a target: met or not met (solve_static at least 10x faster "
                                                  "than scipy solve_bvp at the relative curvature error 1e-08, "
                                                  "the same run)")
    out = {"tol": 1e-8, "order": 8, "planar_s": 0.01, "three_d_s": 0.025, "ratio": 2.5, "planar_nodes": 50,
           "three_d_nodes": 50, "max_rel_diff": 1e-16, "both_converged": True, "repeats": 10}
    (m,) = cs.variants_measurements([out])
    assert "the 3-D variant at most 3x the planar one's time" in m.details["tolerance_reason"]
