"""The time loop of solvers.dynamics: second order in time, statuses, observers, bad input.

The manufactured solution here is planar (generated.dynamic2d, II.120), cubic in s (so that
order-4 collocation on 4 intervals reproduces it exactly and only the time error remains) and
harmonic in t; its source q = w*_s - f(w*) - A w*_t comes from the generated rhs and A (the
registered manufactured-solution cases derive it symbolically, verification/builders).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as poly

import generated.dynamic2d as mod
from solvers.collocation.mesh import uniform_mesh
from solvers.dynamics import (DynamicProblem, DynamicStatus, TimeBoundaryCondition, hermite, integrate,
                              prescribed_state, time_error)
from solvers.problem import Segment

L = 100.0
OMEGA = 2.0
#: Soft enough that the stiffest discrete mode of 4 intervals has dt * omega_max < 1 at the
#: steps used (axial c = sqrt(EA/m) = 82 m/s; bending with J: sqrt(EI/J) = 22 m/s): the
#: asymptotic range of the time convergence.
PARAMS = {"A_i": 0.02, "EA": 1e6, "EI_eta": 1e3, "EI_eta_s": 0.0, "J_eta": 2.0, "Ji_eta": 0.5, "W": 500.0,
          "c": 3.0, "m": 150.0, "rho_i": 800.0, "Delta_xi": 10.0, "Delta_zeta": 5.0, "F_H_xi": 20.0,
          "F_H_zeta": 3.0, "M_H_eta": 1.0, "Theta_eta": 0.5}
BASE = {"T": 2e4, "Q_xi": 300.0, "Omega_eta": 0.01, "phi": 0.6, "x": 0.0, "y": 0.0, "v_zeta": 0.3, "v_xi": 0.2,
        "omega_eta": 0.01, "s_star": 0.0}
_rng = np.random.default_rng(7)
STEADY = {k: _rng.normal(size=4) for k in mod.STATES}
WAVE = {k: _rng.normal(size=4) for k in mod.STATES}
PHASE = {k: _rng.uniform(0.0, 6.0) for k in mod.STATES}


def _size(k):
    return abs(BASE[k]) or 1.0


def exact(s, t, d=0):
    """w*(s, t) (d = 0), w*_s (d = "s") or w*_t (d = "t"), shape (N, M)."""
    u = np.asarray(s, dtype=float) / L
    rows = []
    for k in mod.STATES:
        P, Q = 0.2 * _size(k) * STEADY[k], 0.1 * _size(k) * WAVE[k]
        sn, cs = math.sin(OMEGA * t + PHASE[k]), math.cos(OMEGA * t + PHASE[k])
        if d == 0:
            row = BASE[k] + poly.polyval(u, P) + poly.polyval(u, Q) * sn + (u * L if k in ("x", "s_star") else 0.0)
        elif d == "s":
            row = (poly.polyval(u, poly.polyder(P)) + poly.polyval(u, poly.polyder(Q)) * sn) / L \
                + (1.0 if k in ("x", "s_star") else 0.0)
        else:
            row = poly.polyval(u, Q) * OMEGA * cs
        rows.append(np.broadcast_to(row, u.shape))
    return np.array(rows)


def source(s, t):
    s = np.atleast_1d(s)
    A = np.broadcast_to(np.asarray(mod.A(s, PARAMS)), (mod.N, mod.N, len(s)))
    return exact(s, t, "s") - mod.rhs(s, exact(s, t), PARAMS) - np.einsum("ijk,jk->ik", A, exact(s, t, "t"))


def _bc(end, k):
    i = mod.STATE_INDEX[k]
    at = np.array([0.0 if end == "a" else L])
    return prescribed_state(mod, end, k, lambda t: float(exact(at, t)[i, 0]))


BCS = ([_bc("a", k) for k in ("x", "y", "phi", "s_star", "v_zeta", "v_xi", "omega_eta")]
       + [_bc("b", k) for k in ("T", "Q_xi", "Omega_eta")])
PROBLEM = DynamicProblem(mod, [Segment(0.0, L, PARAMS)], BCS, source=source)
MESH = uniform_mesh(PROBLEM.segments, 4)


def _error(steps: int, rho: float = 0.5, t_end: float = 1.0) -> float:
    r = integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), t_end, v0=lambda s: exact(s, 0.0, "t"), order=4,
                  rho_inf=rho, dt=t_end / steps, adaptive=False)
    assert r.success, r.message
    scale = np.abs(exact(r.s, 0.0)).max(axis=1).clip(1e-3)
    return float((np.abs(r.final[0] - exact(r.s, r.t_reached)).max(axis=1) / scale).max())


@pytest.mark.parametrize("rho", [0.5, 0.8])
def test_generalised_alpha_is_second_order_in_time(rho):
    errors = [_error(n, rho) for n in (40, 80, 160)]
    orders = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:])]
    # 0.1: the design order 2 within the spread of the asymptotic range (measured 1.99-2.01 at
    # rho = 0.5 over dt = 1/40 .. 1/320)
    assert all(abs(p - 2.0) < 0.1 for p in orders), f"observed orders {orders} (errors {errors})"


def test_the_adaptive_step_meets_a_tighter_tolerance_with_a_smaller_error():
    runs = {}
    for tol in (1e-3, 1e-5):
        r = integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 1.0, v0=lambda s: exact(s, 0.0, "t"), order=4,
                      tol=tol, dt=1e-3)
        assert r.success, r.message
        runs[tol] = (r.steps, np.abs(r.final[0] - exact(r.s, 1.0)).max())
    assert runs[1e-5][0] > runs[1e-3][0], runs
    assert runs[1e-5][1] < runs[1e-3][1] / 10, runs


def test_outputs_at_requested_times_and_the_observer_can_stop_the_run():
    times = [0.0, 0.25, 0.5]
    r = integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 0.5, v0=lambda s: exact(s, 0.0, "t"), order=4, dt=0.01,
                  adaptive=False, output_times=times)
    assert np.allclose(r.times, times) and r.states.shape == (3, mod.N, len(r.s))
    seen = []
    stopped = integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 0.5, v0=lambda s: exact(s, 0.0, "t"), order=4,
                        dt=0.01, adaptive=False, observer=lambda t, w, v: seen.append(t) or t >= 0.1)
    assert stopped.status == DynamicStatus.STOPPED and not stopped.success
    assert stopped.states is None and 0.1 <= stopped.t_reached < 0.2
    steps = []
    by_step = integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 0.5, v0=lambda s: exact(s, 0.0, "t"), order=4,
                        dt=0.01, adaptive=False, step_observer=lambda t, w, v: steps.append(t) or len(steps) == 3)
    assert by_step.status == DynamicStatus.STOPPED and by_step.steps == 3
    assert by_step.t_reached == pytest.approx(0.03) and len(steps) == 3


def test_a_step_that_cannot_converge_stops_with_time_residual_and_reason():
    # y(b) prescribed twice over (y(a) given too, and the b-row contradicts the a-row's shape):
    # an end condition that no state satisfies makes every Newton iteration fail.
    bad = list(BCS)
    bad[-1] = TimeBoundaryCondition(lambda wa, wb, t: wb[2] ** 2 + 1.0, None, "Omega(b)^2 = -1")
    problem = DynamicProblem(mod, PROBLEM.segments, bad, source=source)
    r = integrate(problem, MESH, lambda s: exact(s, 0.0), 1.0, v0=lambda s: exact(s, 0.0, "t"), order=4, dt=0.1,
                  dt_min=0.025)
    assert r.status == DynamicStatus.STEP_FAILED and not r.success
    assert "t = 0 s" in r.message and "scaled residual" in r.message, r.message
    assert r.rejected >= 3 and r.steps == 0


def test_bad_input_names_what_was_expected():
    with pytest.raises(ValueError, match="t_end: expected a time after t0"):
        integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 0.0)
    with pytest.raises(ValueError, match=r"w0: expected shape \(10, "):
        integrate(PROBLEM, MESH, np.zeros((3, 3)), 1.0)
    with pytest.raises(ValueError, match="rho_inf: expected a number in"):
        integrate(PROBLEM, MESH, lambda s: exact(s, 0.0), 1.0, rho_inf=1.5)
    with pytest.raises(ValueError, match="boundary conditions: expected 10"):
        DynamicProblem(mod, PROBLEM.segments, BCS[:-1])


def test_hermite_interpolant_reproduces_a_cubic_and_its_rate():
    f = lambda t: 1.0 + 2.0 * t - t ** 2 + 0.5 * t ** 3  # noqa: E731
    df = lambda t: 2.0 - 2.0 * t + 1.5 * t ** 2  # noqa: E731
    t0, t1 = 0.3, 0.8
    for theta in (0.0, 0.25, 0.6, 1.0):
        w, v = hermite(theta, f(t0), df(t0), f(t1), df(t1), t1 - t0)
        t = t0 + theta * (t1 - t0)
        assert w == pytest.approx(f(t), rel=1e-13) and v == pytest.approx(df(t), rel=1e-12)


def test_time_error_estimate_is_c_dt3_times_the_third_derivative():
    # W = t^3 / 6: W''' = 1; the rates are exact (V = t^2 / 2) at three equally spaced times
    dt, c = 0.1, 1.0 / 12.0
    v = [np.array([(k * dt) ** 2 / 2.0]) for k in range(3)]
    est = time_error(v[0], v[1], v[2], dt, dt, c)
    assert est[0] == pytest.approx(c * dt ** 3, rel=1e-12)
    assert time_error(None, v[1], v[2], dt, dt, c) is None


def test_the_settle_accepts_a_newton_stop_only_at_round_off():
    """A failed line search with the scaled residual at round-off is a settled state (the equations
    hold to working precision); above SETTLE_ROUND_OFF, or a singular Jacobian, it is not."""
    import numpy as np

    from solvers.collocation import NewtonOutcome, StaticStatus
    from solvers.dynamics.driver import SETTLE_ROUND_OFF, _at_round_off

    def outcome(status, residual):
        return NewtonOutcome(np.zeros(3), status, "", 5, np.full(3, residual), [], None)

    assert _at_round_off(outcome(StaticStatus.NEWTON_FAILED, 6.6e-17))
    assert not _at_round_off(outcome(StaticStatus.NEWTON_FAILED, 10 * SETTLE_ROUND_OFF))
    assert not _at_round_off(outcome(StaticStatus.SINGULAR_JACOBIAN, 1e-17))


def test_the_time_errors_unit_floor_from_precomputed_groups_is_the_same():
    """group_floor with the unit groups computed once (the time loop's every step) raises each scale
    to a hundredth of its unit's largest, exactly as it does from the units themselves."""
    from solvers.dynamics.driver import group_floor, unit_groups

    units = ["m", "m", "rad", "N", "m", "rad", "N"]
    scale = np.array([3.0, 1e-9, 0.2, 5e4, 7.0, 1e-12, 1.0])
    from_groups = group_floor(scale, None, groups=unit_groups(units))
    assert np.array_equal(from_groups, group_floor(scale, units))
    # each state at least a hundredth of its unit's largest: 0.07 m, 2e-3 rad, 500 N
    assert np.array_equal(from_groups, [3.0, 0.07, 0.2, 5e4, 7.0, 2e-3, 500.0])
