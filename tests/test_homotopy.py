"""The factor homotopy (solvers.homotopy): a parameter followed up to its value, and why it stopped.

The steel-catenary example's rigidities followed from 1e-3 of their value: every step a
converged solve on the way up, the last at lambda = 1 the scene's own solution.  A problem
that cannot solve at any lambda (a mesh limit of 8 nodes) returns no result and a reason.
"""
from __future__ import annotations

import pytest

from analysis import load_scene
from analysis.setup import build_problem
from analysis.statics import RIGIDITY_PARAMS, solve_scene
from analysis.initial_states import state_guess
from examples import SCENES
from solvers.homotopy import HomotopyResult, factor_homotopy, scaled_params_problem


@pytest.fixture(scope="module")
def scr():
    scene = load_scene(SCENES / "steel_catenary_riser.toml")
    return scene, build_problem(scene)


def _follow(scene, sp, accept=None, **options) -> HomotopyResult:
    names = tuple(n for n in RIGIDITY_PARAMS if n in sp.module.PARAMS)
    return factor_homotopy(lambda lam: scaled_params_problem(sp.problem, names, lam),
                           lambda problem: state_guess(scene, problem, sp.estimate),
                           1e-3, scene.solver.tol, 1e-4, dict(order=scene.solver.order, **options), accept=accept)


def test_the_rigidities_followed_up_end_at_the_scenes_solution(scr):
    scene, sp = scr
    followed = _follow(scene, sp)
    assert followed.success and followed.reason == ""
    assert followed.lambdas[0] == pytest.approx(1e-3) and followed.lambdas[-1] == 1.0
    assert all(a < b for a, b in zip(followed.lambdas, followed.lambdas[1:]))
    direct = solve_scene(scene)
    s = [0.0, 900.0, 1800.0]
    # both solve the same problem to the scene's tolerance 1e-6 of the state scales (T ~ 1.6 MN)
    assert followed.result.sol(s) == pytest.approx(direct.result.sol(s), rel=1e-5, abs=1e-2)


def test_a_path_that_cannot_start_says_so(scr):
    scene, sp = scr
    followed = _follow(scene, sp, max_nodes=8)
    assert not followed.success
    assert followed.reason.startswith("no start solved down to lambda = "), followed.reason
    assert "mesh" in followed.reason


def test_a_refused_step_is_retried_shorter_and_a_path_refused_throughout_stops(scr):
    """``accept`` makes a converged step a failed one: with steps beyond x 2 refused the path goes up by
    x 2 (the square root of the factor 4) and still ends at lambda = 1; with every step refused it stops
    after the first, saying so."""
    scene, sp = scr
    names = tuple(n for n in RIGIDITY_PARAMS if n in sp.module.PARAMS)
    tried, accepted = [], [1e-3]

    def problem_at(lam):
        tried.append(lam)
        return scaled_params_problem(sp.problem, names, lam)

    def at_most_double(result, previous):
        if tried[-1] > 2.0 * accepted[-1] * (1.0 + 1e-12):
            return False
        accepted.append(tried[-1])
        return True

    guarded = factor_homotopy(problem_at, lambda problem: state_guess(scene, problem, sp.estimate), 1e-3,
                              scene.solver.tol, 1e-4, dict(order=scene.solver.order), accept=at_most_double)
    assert guarded.success and guarded.lambdas == pytest.approx(accepted) and guarded.lambdas[-1] == 1.0
    assert tried[1] == pytest.approx(4e-3) and guarded.lambdas[1] == pytest.approx(2e-3)
    stuck = _follow(scene, sp, accept=lambda result, previous: False)
    assert not stuck.success and stuck.lambdas == [pytest.approx(1e-3)]
    assert stuck.reason.endswith("left the path (another branch)"), stuck.reason
