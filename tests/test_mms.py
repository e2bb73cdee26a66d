"""Order of accuracy of the static collocation solver by manufactured solutions.

See :mod:`verification.builders.mms` for the cases (states, coefficients, symbolic
sources) and the mesh levels.  Every study solves on 4 uniformly refined meshes
without adaptation and fits p = ln(E_h / E_{h/2}) / ln 2 on the finest pair.
"""
from __future__ import annotations

import numpy as np
import pytest

from verification.builders import mms

ORDERS = (4, 6, 8)

#: |p - p_theory| allowed on the finest pair: the levels are in the asymptotic
#: range (successive observed orders agree to ~0.05) and 20x or more above the
#: round-off floor (shift <= 0.07 at order 8, see mms.LEVELS).
ORDER_TOLERANCE = 0.1


def _assert_order(study: mms.ConvergenceStudy):
    p = study.finest_order
    detail = (f"{study.case}/{study.bc_set}, order {study.order}: intervals {study.intervals}, "
              f"errors {', '.join(f'{e:.3e}' for e in study.errors)}, "
              f"observed orders {', '.join(f'{q:.3f}' for q in study.observed)}")
    print(detail)
    assert abs(p - study.order) < ORDER_TOLERANCE, detail


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("bc_set", list(mms.BC_SETS))
@pytest.mark.parametrize("name", ["static2d", "static3d"])
def test_observed_order_matches_scheme(name, bc_set, order):
    _assert_order(mms.convergence_study(name, bc_set, order))


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("name", ["jump2d", "jump3d"])
def test_rigidity_jump_converges_at_scheme_order(name, order):
    _assert_order(mms.convergence_study(name, "clamped-loaded", order))


@pytest.mark.parametrize("name", ["jump2d", "jump3d"])
def test_rigidity_jump_keeps_moment_continuous_and_curvature_jumping(name):
    from solvers.collocation import solve_static

    case = mms.case(name)
    problem = case.problem("clamped-loaded")
    mesh = np.linspace(case.a, case.b, 17)
    result = solve_static(problem, case.guess, tol=1e-12, order=6, initial_mesh=mesh, adapt=False)
    assert result.success, result.message
    disc = result.discretization
    left, right = disc.join_left[0], disc.join_right[0]
    module = case.module
    s_join = disc.s[left]
    assert disc.s[right] == s_join
    for omega, rigidity in mms.RIGIDITY_OF_MOMENT.items():
        if omega not in module.STATES:
            continue
        i = module.STATE_INDEX[omega]
        ei_left = case.pieces[0].params[rigidity](np.array([s_join]))[0]
        ei_right = case.pieces[1].params[rigidity](np.array([s_join]))[0]
        m_left, m_right = ei_left * result.w[i, left], ei_right * result.w[i, right]
        # the join row holds (EI_L Om_L - EI_R Om_R)/EI_mean = 0 to Newton's tolerance
        # (1e-12 scaled): far below the jump itself
        assert abs(m_left - m_right) <= 1e-11 * abs(m_left), (omega, m_left, m_right)
        # Omega itself jumps by the rigidity ratio (2.5, 0.6, 1.8): not continuous
        assert result.w[i, left] / result.w[i, right] == pytest.approx(ei_right / ei_left, rel=1e-10)
        # and both sides match the manufactured solution to the scheme's accuracy
        # on 16 intervals at order 6 (errors ~1e-8 relative, see the order study)
        exact = case.exact(np.array([s_join, s_join]), np.array([0, 1]))[i]
        assert result.w[i, [left, right]] == pytest.approx(exact, rel=1e-6)
