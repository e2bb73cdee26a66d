"""One generalised-alpha step as a collocation problem (:mod:`solvers.dynamics.step`).

The step's equations are X_s = f(s, X) + A (kappa (X - W_n) + beta V_n) + q (II.112);
its public Jacobian must differentiate exactly those, not the static ones it inherits.
"""
from __future__ import annotations

import numpy as np

import generated.dynamic2d as mod
from solvers.collocation import Discretization
from solvers.dynamics import DynamicProblem, StepDiscretization, TimeBoundaryCondition, prescribed_state
from solvers.problem import Segment

PARAMS = {"A_i": 0.02, "EA": 1e6, "EI_eta": 1e3, "J_eta": 2.0, "Ji_eta": 0.5, "W": 500.0, "c": 3.0, "m": 150.0,
          "rho_i": 800.0, "F_H_xi": 20.0, "Theta_eta": 0.5}


def _spin(i_omega: int, i_phi: int) -> TimeBoundaryCondition:
    """omega_eta(a) = phi_t(a): a condition on the rates (V_{n+am} at the step's alpha-level)."""
    n = mod.N
    ga, gv = np.zeros(n), np.zeros(n)
    ga[i_omega], gv[i_phi] = 1.0, -1.0
    return TimeBoundaryCondition(lambda wa, wb, t, va, vb: wa[i_omega] - va[i_phi],
                                 lambda wa, wb, t, va, vb: (ga, np.zeros(n), gv, np.zeros(n)),
                                 "omega_eta(a) = phi_t(a)", uses_rates=True)


def _step(spin: bool = False):
    a_rows = ("x", "y", "phi", "s_star", "v_zeta", "v_xi") + (() if spin else ("omega_eta",))
    bcs = ([prescribed_state(mod, "a", k, lambda t: 0.1 * (1 + t)) for k in a_rows]
           + ([_spin(mod.STATE_INDEX["omega_eta"], mod.STATE_INDEX["phi"])] if spin else [])
           + [prescribed_state(mod, "b", k, lambda t: 0.2) for k in ("T", "Q_xi", "Omega_eta")])
    problem = DynamicProblem(mod, [Segment(0.0, 100.0, PARAMS)], bcs,
                             source=lambda s, t: np.outer(np.arange(1.0, 11.0), np.sin(s / 30.0 + t)))
    disc = StepDiscretization(problem, np.linspace(0.0, 100.0, 3), 4)
    rng = np.random.default_rng(20261224)
    w = 1.0 + 0.1 * rng.standard_normal((mod.N, disc.n_points))
    w[0] *= 2e4                      # a tension of ~2e4 N beside O(1) angles and velocities
    disc.set_step(0.1, 40.0, 0.99 * w, 0.3 * w)
    return disc, w


def test_step_jacobian_differentiates_the_step_residual():
    disc, w = _step()
    U = disc.pack(w)
    R, J = disc.residual_and_jacobian(U)
    assert np.array_equal(R, disc.residual(U))   # the step's residual, with A V and q
    J = J.toarray()
    fd = np.empty_like(J)
    for j in range(len(U)):
        e = 1e-6 * max(1.0, abs(U[j]))
        up, down = U.copy(), U.copy()
        up[j] += e
        down[j] -= e
        fd[:, j] = (disc.residual(up) - disc.residual(down)) / (2 * e)
    # central differences of relative step 1e-6: truncation and round-off ~1e-9 relative to the
    # largest entry (~7e5, the tension rows); the static Jacobian misses kappa A (~2e5) entirely
    assert np.max(np.abs(J - fd)) <= 1e-8 * np.max(np.abs(J)), np.max(np.abs(J - fd))
    assert np.array_equal(disc.jacobian(U).toarray(), J)


def test_end_rows_evaluated_together_are_the_frozen_conditions_row_by_row():
    """The step evaluates its end conditions from one W_{n+1} (states) and V_{n+am} (rates) per
    residual and Jacobian; every row must be what its frozen condition gives alone (the statics'
    row-by-row path), conditions on the states and on the rates, at a step whose end map is not
    the identity."""
    disc, w = _step(spin=True)
    disc.set_step(0.1, 40.0, 0.99 * w, 0.3 * w, (0.15, 1.5, -0.5 * w))
    assert np.array_equal(disc._bc_residual(w), Discretization._bc_residual(disc, w))
    assert np.array_equal(disc.bc_jacobian(w), Discretization.bc_jacobian(disc, w))


def test_jacobian_alone_and_kept_slopes_are_the_computed_ones():
    """linearisation(residual=False) is the same Jacobian without R; slopes_at keeps its last
    evaluation, returns a copy of it, and a new rate gives new slopes."""
    disc, w = _step()
    U = disc.pack(w)
    full, alone = disc.linearisation(U), disc.linearisation(U, residual=False)
    assert alone.R is None and np.array_equal(full.R, disc.residual(U))
    assert np.array_equal(alone.J, full.J) and np.array_equal(alone.bc_jac, full.bc_jac)
    v = 0.2 * w
    first = disc.slopes_at(0.3, w, v)
    first[:] = 0.0
    assert np.array_equal(disc.slopes_at(0.3, w, v), disc._slopes(0.3, w, v))
    assert not np.array_equal(disc.slopes_at(0.3, w, 2.0 * v), disc._slopes(0.3, w, v))
    sol = disc.solution_at(0.3, w, v)
    s = np.linspace(0.0, 100.0, 17)
    assert np.array_equal(sol.on_segment(0, s, [1, 3]), sol.on_segment(0, s)[[1, 3]])
