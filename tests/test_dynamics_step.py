"""One generalised-alpha step as a collocation problem (:mod:`solvers.dynamics.step`).

The step's equations are X_s = f(s, X) + A (kappa (X - W_n) + beta V_n) + q (II.112);
its public Jacobian must differentiate exactly those, not the static ones it inherits.
"""
from __future__ import annotations

import numpy as np

import generated.dynamic2d as mod
from solvers.dynamics import DynamicProblem, StepDiscretization, prescribed_state
from solvers.problem import Segment

PARAMS = {"A_i": 0.02, "EA": 1e6, "EI_eta": 1e3, "J_eta": 2.0, "Ji_eta": 0.5, "W": 500.0, "c": 3.0, "m": 150.0,
          "rho_i": 800.0, "F_H_xi": 20.0, "Theta_eta": 0.5}


def _step():
    bcs = ([prescribed_state(mod, "a", k, lambda t: 0.1 * (1 + t)) for k in
            ("x", "y", "phi", "s_star", "v_zeta", "v_xi", "omega_eta")]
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
