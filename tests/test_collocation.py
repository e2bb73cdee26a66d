"""Tests of the static collocation solver, the package solvers/collocation/.

Problems used:

* the manufactured cases of :mod:`verification.builders.mms` (exact solutions known,
  3-D with torsion, two segments with a rigidity jump);
* a heavy steel catenary (:class:`PinnedPipe`: 1000 m, EA = 5e9 N,
  EI = 1e7 N m^2, W = 1000 N/m, pinned at (0, 0) and (800 m, 0)), the old
  single-segment problem of the statics benchmark.

All randomness is hypothesis with ``derandomize=True`` or seeded NumPy generators.
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from hypothesis import given, settings, strategies as st

import solvers.collocation as C
from solvers.collocation import StaticStatus
from solvers.collocation.estimates import KINK_SAMPLES, KINK_ZOOMS
from solvers.collocation.mesh import KINK_GRADING, KINK_LEVELS, MAX_SPLIT, REFINE_SAFETY, SLIVER_FRACTION
from solvers.collocation.scaling import ABSOLUTE_SCALE_FLOOR, SAME_UNIT_FLOOR
from solvers.catenary import solve_suspended
from solvers.problem import BoundaryCondition, StaticProblem, fix_state
from generated import static2d
from solvers.problem import Segment
from verification.builders import mms

class PinnedPipe:
    """A heavy steel pipe hanging between two pinned ends in static2d (SI units)."""

    LENGTH, SPAN, WEIGHT, EA, EI = 1000.0, 800.0, 1000.0, 5.0e9, 1.0e7
    MODULE = static2d
    #: (end, state, value): x, y and s* at a; x, y at b; pinned: Omega_eta = 0 at both ends.
    CONDITIONS = (("a", "x", 0.0), ("a", "y", 0.0), ("a", "Omega_eta", 0.0), ("a", "s_star", 0.0),
                  ("b", "x", SPAN), ("b", "y", 0.0), ("b", "Omega_eta", 0.0))

    def make_problem(self) -> StaticProblem:
        params = {name: 0.0 for name in self.MODULE.PARAMS}
        params.update(EA=self.EA, EI_eta=self.EI, W=self.WEIGHT)
        bcs = [fix_state(self.MODULE, end, state, value) for end, state, value in self.CONDITIONS]
        return StaticProblem(self.MODULE, [Segment(0.0, self.LENGTH, params, name="steel pipe")], bcs)

    def catenary_guess(self):
        """The elastic catenary (no bending stiffness) as a callable s (M,) -> (N, M)."""
        cable = solve_suspended(self.LENGTH, self.WEIGHT, self.EA, self.SPAN, 0.0)

        def guess(s):
            prof = cable.profile(np.clip(s, 0.0, self.LENGTH))
            T = prof.T
            return np.array([T, np.zeros_like(s), self.WEIGHT * cable.H / T ** 2,   # catenary: phi_s = w H / T^2
                             prof.phi, prof.x, prof.y, s * (1.0 + T / self.EA)])
        return guess


bench = PinnedPipe()

DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=25, database=None)


def _perturbed(disc, U, amplitude, seed=0):
    """U times (1 + amplitude * smooth seeded noise): a nearby non-solution."""
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0, 2 * np.pi, disc.n_states)
    w = disc.unpack(U)
    wave = np.sin(2.7 * (disc.s[None, :] - disc.s[0]) / (disc.s[-1] - disc.s[0]) * np.pi + phase[:, None])
    return disc.pack(w * (1.0 + amplitude * wave))


@pytest.fixture(scope="module")
def jump3d():
    """A converged two-segment 3-D manufactured solution on a fixed 12-interval mesh (order 6)."""
    case = mms.case("jump3d")
    problem = case.problem("pinned-pinned")   # finite-difference BC Jacobians
    result = C.solve_static(problem, case.guess, tol=1e-12, order=6,
                            initial_mesh=np.linspace(case.a, case.b, 13), adapt=False)
    assert result.success, result.message
    return case, problem, result


@pytest.fixture(scope="module")
def catenary():
    problem, guess = bench.make_problem(), bench.catenary_guess()
    return problem, guess


# --------------------------------------------------------------------------- #
# the tableau                                                                 #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("order", [2, 4, 6, 8, 10, 12])
def test_lobatto_tableau_order_conditions(order):
    tab = C.lobatto_tableau(order)
    k = tab.stages
    assert tab.order == order == 2 * k - 2
    assert tab.c[0] == 0.0 and tab.c[-1] == 1.0
    assert np.allclose(tab.c + tab.c[::-1], 1.0, atol=0, rtol=0)  # exactly symmetric
    # B(2K-2): the Lobatto rule integrates polynomials of degree 2K-3 exactly;
    # C(K): stage order K.  Round-off of the construction is ~1e-15.
    for q in range(2 * k - 2):
        assert tab.b @ tab.c ** q == pytest.approx(1.0 / (q + 1), abs=1e-14)
    for q in range(k):
        assert np.allclose(tab.A @ tab.c ** q, tab.c ** (q + 1) / (q + 1), atol=1e-14)
    assert np.array_equal(tab.A[0], np.zeros(k)) and np.allclose(tab.A[-1], tab.b, atol=0)
    # the dense-output weights reproduce A at the nodes (same polynomials, other form)
    assert np.allclose(tab.primitive(tab.c).T, tab.A, atol=1e-14)


def test_lobatto_tableau_known_values():
    # Lobatto IIIA with 3 stages (Simpson): Hairer-Wanner II, Table IV.5.7
    tab = C.lobatto_tableau(4)
    assert np.allclose(tab.c, [0, 0.5, 1], atol=1e-16)
    assert np.allclose(tab.A, np.array([[0, 0, 0], [5, 8, -1], [4, 16, 4]]) / 24, atol=1e-16)


@pytest.mark.parametrize("order", [0, 3, 14, 4.5])
def test_unsupported_order_is_refused(order):
    with pytest.raises(ValueError, match="order"):
        C.lobatto_tableau(order)


# --------------------------------------------------------------------------- #
# Discretization: residual, Jacobian, parameters                              #
# --------------------------------------------------------------------------- #
def test_pack_unpack_roundtrip(jump3d):
    _, _, result = jump3d
    disc = result.discretization
    w = disc.unpack(result.U)
    assert w.shape == (disc.n_states, disc.n_points)
    assert np.array_equal(disc.pack(w), result.U)
    assert np.array_equal(w, result.w)


def test_residual_vanishes_at_the_converged_solution(jump3d):
    _, _, result = jump3d
    disc = result.discretization
    scaled = disc.residual(result.U) / np.tile(disc.state_scale(result.U), disc.n_points)
    # Newton stopped at a scaled tolerance of 1e-12; BC rows are in their own
    # units (positions, moments ~ state scales) so the same bound holds there
    assert np.max(np.abs(scaled)) < 1e-10
    assert result.residual.collocation < 1e-12 and result.residual.joins < 1e-12


def test_analytic_jacobian_matches_finite_differences(jump3d):
    _, _, result = jump3d
    disc = result.discretization
    U = _perturbed(disc, result.U, 0.05)
    J = disc.jacobian(U).toarray()
    scale = np.tile(disc.state_scale(U), disc.n_points)
    step = 1e-6 * scale   # central differences: truncation ~1e-12, round-off ~1e-10 (relative)
    fd = np.empty_like(J)
    for k in range(disc.n):
        e = np.zeros(disc.n)
        e[k] = step[k]
        fd[:, k] = (disc.residual(U + e) - disc.residual(U - e)) / (2 * step[k])
    # compare column-scaled entries (J * scale) relative to the row size
    Js, fds = J * scale, fd * scale
    row = np.max(np.abs(Js), axis=1, keepdims=True)
    assert np.max(np.abs(Js - fds) / row) < 1e-6


def test_linear_solvers_agree_with_sparse_lu(jump3d):
    _, _, result = jump3d
    disc = result.discretization
    U = _perturbed(disc, result.U, 0.01)
    lin = disc.linearisation(U)
    scale = disc.state_scale(U)
    b = np.random.default_rng(3).normal(size=disc.n)
    J = disc.jacobian(U)
    column_scale = np.tile(scale, disc.n_points)
    solutions = {"spsolve": spla.spsolve(J, b)}
    for cls in (C.BandedLU, C.CondensedLU):
        lu = cls(disc, lin, scale)
        assert lu.singular is None
        solutions[cls.__name__] = lu.solve_unscaled(b)
    backward = {name: np.max(np.abs(J @ x - b) / (abs(J) @ np.abs(x) + np.abs(b))) for name, x in solutions.items()}
    print("componentwise backward errors:", backward)
    # |Jx - b| / (|J||x| + |b|): the equilibrated solves are stable to ~1e2..1e3 eps
    # (pivot growth of partial pivoting within the band); SuperLU on the unscaled
    # matrix (units from 1e-2 to 1e7) is the reference only to its own ~1e-10
    assert backward["BandedLU"] < 1e-12 and backward["CondensedLU"] < 1e-12, backward
    assert backward["spsolve"] < 1e-8, backward
    # forward: the two solvers of solve_static agree to round-off times the
    # condition number of the equilibrated system (~1e3), relative to the solution size
    size = np.max(np.abs(solutions["BandedLU"]) / column_scale)
    assert np.max(np.abs(solutions["BandedLU"] - solutions["CondensedLU"]) / column_scale) < 1e-11 * size


def test_d_residual_d_param_matches_overrides(catenary):
    problem, guess = catenary
    result = C.solve_static(problem, guess, tol=1e-6, order=6)
    disc, U = result.discretization, result.U
    # W enters linearly: the central difference is exact up to round-off
    dR = disc.d_residual_d_param(U, "W")
    manual = (disc.residual(U, {"W": bench.WEIGHT + 1.0}) - disc.residual(U, {"W": bench.WEIGHT - 1.0})) / 2.0
    assert np.allclose(dR, manual, rtol=1e-6, atol=1e-9 * np.max(np.abs(manual)))
    assert np.max(np.abs(dR)) > 0
    with pytest.raises(KeyError, match="not a parameter"):
        disc.d_residual_d_param(U, "no_such_parameter")


def test_d_residual_d_param_per_segment_touches_only_that_segment(jump3d):
    _, _, result = jump3d
    disc = result.discretization
    dR = disc.d_residual_d_param(result.U, "W", segment=0)
    K, N = disc.tableau.stages, disc.n_states
    rows_seg1 = (disc.collocation_rows.start
                 + np.arange(N * (K - 1) * disc.interval_slices[1].start, N * (K - 1) * disc.n_intervals))
    rows_seg0 = np.arange(disc.collocation_rows.start, rows_seg1[0])
    assert np.all(dR[rows_seg1] == 0) and np.any(dR[rows_seg0] != 0)
    # per-segment overrides: a sequence with one entry per segment (None keeps the segment's values)
    R_both = disc.residual(result.U, {"W": [900.0, 900.0]})
    assert np.array_equal(R_both, disc.residual(result.U, {"W": 900.0}))
    R_first = disc.residual(result.U, {"W": [900.0, None]})
    assert np.array_equal(R_first[rows_seg1], disc.residual(result.U)[rows_seg1])
    with pytest.raises(ValueError, match="per-segment"):
        disc.residual(result.U, {"W": [1.0, 2.0, 3.0]})


def test_finite_difference_bc_jacobian_matches_analytic(jump3d):
    case, problem, result = jump3d
    analytic = StaticProblem(problem.module, problem.segments, mms.boundary_conditions(case, "clamped-loaded"))
    fd = StaticProblem(problem.module, problem.segments,
                       [BoundaryCondition(bc.residual, None, bc.label) for bc in analytic.bcs])
    w = result.w
    ga = C.Discretization(analytic, result.mesh, 6).bc_jacobian(w)
    gf = C.Discretization(fd, result.mesh, 6).bc_jacobian(w)
    # linear conditions: central differences exact up to round-off (step 6e-6 x scale)
    assert np.allclose(ga, gf, atol=1e-9)


# --------------------------------------------------------------------------- #
# the piecewise polynomial                                                    #
# --------------------------------------------------------------------------- #
def test_sol_interpolates_the_collocation_values_and_is_vectorised(jump3d):
    case, _, result = jump3d
    disc = result.discretization
    # at the collocation points of segment 0 (and the interior ones of segment 1)
    for k, sl in enumerate(disc.point_slices):
        values = result.sol.on_segment(k, result.s[sl])
        # u(c_j) = Y_j holds to the Newton tolerance of the collocation equations (1e-12 scaled)
        assert np.max(np.abs(values - result.w[:, sl]) / case.state_scale[:, None]) < 1e-10
    assert result.sol(np.array([1.0, 2.0, 3.0])).shape == (disc.n_states, 3)
    assert result.sol(1.0).shape == (disc.n_states,)
    # between the mesh points the polynomial is accurate to the stage order K + 1 = 5:
    # with h = 8.3 m on the O(1)-smooth w*, ~1e-6 relative
    s = np.linspace(case.a, case.b, 301)[1:-1]
    s = s[np.abs(s - case.pieces[1].s0) > 1e-9]
    error = np.max(np.abs(result.sol(s) - case.exact(s)) / case.state_scale[:, None])
    assert error < 1e-5


def test_sol_at_a_join_takes_the_right_segment(jump3d):
    case, _, result = jump3d
    s_join = np.array([case.pieces[1].s0])
    i = case.module.STATES.index("Omega_eta")
    left = result.sol.on_segment(0, s_join)[i, 0]
    right = result.sol(s_join)[i, 0]
    assert right == pytest.approx(result.sol.on_segment(1, s_join)[i, 0], rel=1e-14)
    assert left / right == pytest.approx(2.5, rel=1e-6)   # EI_eta jumps by 2.5 at the join


# --------------------------------------------------------------------------- #
# Newton                                                                      #
# --------------------------------------------------------------------------- #
def test_newton_converges_quadratically_near_the_solution():
    case = mms.case("static3d")
    problem = case.problem("clamped-loaded")
    result = C.solve_static(problem, case.guess, tol=1e-12, order=6,
                            initial_mesh=np.linspace(case.a, case.b, 17), adapt=False)
    disc = result.discretization
    U0 = _perturbed(disc, result.U, 1e-3, seed=1)
    out = C.newton(disc, U0, xtol=1e-13, max_iter=6, predict=False, reuse_jacobian=False)
    steps = [h["step"] for h in out.history]
    ratios = [steps[k + 1] / steps[k] ** 2 for k in range(2)]
    print("scaled Newton steps:", ", ".join(f"{x:.3e}" for x in steps),
          "; step_{k+1}/step_k^2:", ", ".join(f"{x:.3g}" for x in ratios))
    assert out.status == StaticStatus.CONVERGED, out.message
    # quadratic convergence: step_{k+1} <= kappa step_k^2 with a bounded kappa
    # (the first steps 1e-3 -> ~5e-5 -> ~1e-11 give kappa ~ 50 and ~0.005);
    # a linearly converging (wrong-Jacobian) iteration would give ratios ~ 1/step
    assert max(ratios) < 1e3, ratios
    assert steps[2] < 1e-9, steps


def test_chord_steps_reach_the_same_solution():
    case = mms.case("static2d")
    problem = case.problem("loaded-clamped")
    mesh = np.linspace(case.a, case.b, 17)
    full = C.solve_static(problem, case.guess, tol=1e-12, order=6, initial_mesh=mesh, adapt=False)
    disc = full.discretization
    out = C.newton(disc, _perturbed(disc, full.U, 1e-3), xtol=1e-12, reuse_jacobian=True)
    assert out.status == StaticStatus.CONVERGED and any(not h["fresh_jacobian"] for h in out.history)
    scale = np.tile(disc.state_scale(full.U), disc.n_points)
    # both converged to 1e-12 (scaled) on the same discrete equations
    assert np.max(np.abs(out.U - full.U) / scale) < 1e-10


# --------------------------------------------------------------------------- #
# solve_static: adaptation, statuses                                          #
# --------------------------------------------------------------------------- #
def test_adaptive_solve_meets_the_tolerance_on_the_catenary(catenary):
    problem, guess = catenary
    stages = []
    result = C.solve_static(problem, guess, tol=1e-7, order=6, progress=lambda stage, info: stages.append(stage))
    assert result.success, result.message
    assert result.error_estimate <= 1e-7
    assert {"mesh", "newton", "error", "done"} <= set(stages) and stages[-1] == "done"
    reference = C.solve_static(problem, result, tol=1e-11, order=8)
    i = problem.module.STATES.index("Omega_eta")
    idx = result.discretization.mesh_point_indices
    # reference values at this result's mesh points: re-solve the order-8 scheme on the union mesh
    fine = C.solve_static(problem, reference, tol=1e-11, order=8, adapt=False,
                          initial_mesh=np.union1d(reference.mesh, result.mesh))
    scale = np.max(np.abs(fine.w[i]))
    error = np.max(np.abs(result.w[i, idx] - fine.sol(result.s[idx])[i])) / scale
    # the estimate bounds the true curvature error (the global estimate is ~2-4x pessimistic here)
    assert error <= 1e-7, error


def test_catenary_matches_the_elastic_catenary_away_from_the_ends(catenary):
    problem, guess = catenary
    result = C.solve_static(problem, guess, tol=1e-8, order=8)
    assert result.success, result.message
    cable = solve_suspended(bench.LENGTH, bench.WEIGHT, bench.EA, bench.SPAN, 0.0)
    s = np.linspace(100.0, 900.0, 9)
    prof = cable.profile(s)
    w = result.sol(s)
    T = w[problem.module.STATES.index("T")]
    y = w[problem.module.STATES.index("y")]
    # bending stiffness changes the cable solution by ~ sqrt(EI/T)/L ~ 4e-3 relative
    # (the boundary-layer length over the span), so agree to 1 %
    assert T == pytest.approx(prof.T, rel=1e-2)
    assert y == pytest.approx(prof.y, rel=1e-2, abs=1e-2 * np.max(np.abs(prof.y)))


def test_warm_start_from_a_result_needs_few_newton_steps(catenary):
    problem, guess = catenary
    first = C.solve_static(problem, guess, tol=1e-6, order=6)
    again = C.solve_static(problem, first, tol=1e-6, order=6)
    assert again.success and again.niter <= 2
    # other guess forms: samples (s, w) and one constant state
    s = np.linspace(0, bench.LENGTH, 50)
    from_samples = C.solve_static(problem, (s, guess(s)), tol=1e-6, order=6)
    assert from_samples.success, from_samples.message
    with pytest.raises(ValueError, match="guess"):
        C.solve_static(problem, np.zeros(3), tol=1e-6)


def test_mesh_limit_is_reported_with_the_estimate(catenary):
    problem, guess = catenary
    result = C.solve_static(problem, guess, tol=1e-10, order=4, max_nodes=60)
    assert result.status == StaticStatus.MESH_LIMIT and not result.success
    assert "max_nodes = 60" in result.message and np.isfinite(result.error_estimate)
    assert result.error_estimate > 1e-10


def test_impossible_problem_fails_with_message_and_residual(catenary):
    problem, guess = catenary
    module = problem.module
    iy = module.STATES.index("y")
    impossible = BoundaryCondition(lambda wa, wb: (wa[iy] - 1.0) ** 2 + 1.0,
                                   lambda wa, wb: (2.0 * (wa[iy] - 1.0) * np.eye(module.N)[iy], np.zeros(module.N)),
                                   "(y(a) - 1 m)^2 = -1 m^2")
    bcs = list(problem.bcs)
    bcs[1] = impossible   # replaces y(a) = 0: no real solution
    result = C.solve_static(StaticProblem(module, problem.segments, bcs), guess, tol=1e-6)
    assert not result.success and result.status in (StaticStatus.NEWTON_FAILED, StaticStatus.SINGULAR_JACOBIAN)
    assert "Newton" in result.message or "singular" in result.message
    # the reported BC residual shows the failure: (y-1)^2 + 1 >= 1, scaled by |g'| scale_y
    assert result.residual.boundary > 1e-6


def test_singular_boundary_conditions_give_status_3(catenary):
    problem, guess = catenary
    bcs = list(problem.bcs)
    bcs[1] = fix_state(problem.module, "a", "x", 0.0)   # x(a) twice, y(a) never
    result = C.solve_static(StaticProblem(problem.module, problem.segments, bcs), guess, tol=1e-6)
    assert result.status == StaticStatus.SINGULAR_JACOBIAN and "singular" in result.message


def test_euler_angle_singularity_in_the_guess():
    case = mms.case("static3d")
    problem = case.problem("clamped-loaded")
    itheta = case.module.STATES.index("theta")

    def guess(s):
        w = case.guess(s)
        w[itheta] = np.pi / 2
        return w
    result = C.solve_static(problem, guess, tol=1e-6, order=6)
    assert result.status == StaticStatus.EULER_SINGULARITY and "Euler-angle singularity" in result.message and "theta" in result.message


def test_euler_angle_singularity_when_the_bcs_demand_it():
    case = mms.case("static3d")
    problem = case.problem("clamped-loaded")
    bcs = [fix_state(problem.module, "a", "theta", np.pi / 2) if bc.label.startswith("theta(a)") else bc
           for bc in problem.bcs]
    result = C.solve_static(StaticProblem(problem.module, problem.segments, bcs, source=problem.source),
                            case.guess, tol=1e-6, order=6, initial_mesh=np.linspace(case.a, case.b, 17))
    assert result.status == StaticStatus.EULER_SINGULARITY, result.message
    assert "Euler-angle singularity" in result.message and not result.success


def test_euler_singularity_detects_a_crossing_between_points():
    states = ("theta",)
    s = np.array([0.0, 1.0, 2.0])
    assert C.euler_singularity(states, s, np.array([[1.0, 1.5, 1.55]])) is None
    crossing = C.euler_singularity(states, s, np.array([[1.0, 1.5, 1.7]]))
    assert crossing is not None and "crosses" in crossing
    assert crossing.endswith("turn the inertial x-z axes so that no part of the riser points along z")
    assert C.euler_singularity(("phi",), s, np.array([[1.0, np.pi / 2, 1.7]])) is None  # planar: nothing to check


def test_adaptive_two_segment_solve_keeps_joins_in_the_mesh():
    case = mms.case("jump2d")
    result = C.solve_static(case.problem("clamped-loaded"), case.guess, tol=1e-8, order=8)
    assert result.success, result.message
    assert np.any(result.mesh == case.pieces[1].s0)
    disc = result.discretization
    idx = disc.mesh_point_indices
    error = np.max(np.abs(result.w[:, idx] - case.exact(result.s[idx], disc.segment_of_point[idx]))
                   / case.state_scale[:, None])
    # the global estimate (<= tol) bounds the true error within a small factor
    assert error <= 3e-8, error


# --------------------------------------------------------------------------- #
# helpers                                                                     #
# --------------------------------------------------------------------------- #
def test_state_scales_floor_zero_states_by_their_unit_group():
    w = np.array([[1000.0, -2000.0], [0.0, 0.0], [0.0, 0.0]])
    scale = C.state_scales(w, ["m", "m", "rad"])
    assert scale[0] == 2000.0
    assert scale[1] == pytest.approx(SAME_UNIT_FLOOR * 2000.0)
    assert scale[2] == ABSOLUTE_SCALE_FLOOR


@DETERMINISTIC
@given(errors=st.lists(st.floats(0.0, 1e3, allow_nan=False), min_size=6, max_size=6),
       threshold=st.floats(1e-3, 1e2))
def test_adapt_mesh_splits_merges_and_keeps_joins(errors, threshold):
    meshes = [np.array([0.0, 1.0, 2.0, 3.0]), np.array([3.0, 4.0, 6.0, 7.0])]
    errors = np.array(errors)
    new = C.adapt_mesh(meshes, errors, threshold, local_order=7)
    for old, x, e in zip(meshes, new, (errors[:3], errors[3:])):
        assert x[0] == old[0] and x[-1] == old[-1]          # ends and joins stay
        assert np.all(np.diff(x) > 0)
        for i in range(3):                                   # every interval above threshold is split
            inside = np.sum((x > old[i]) & (x < old[i + 1]))
            assert (inside >= 1) == (e[i] > threshold)


# --------------------------------------------------------------------------- #
# observed orders, the stall rule, the Schur condensation, scale floors       #
# --------------------------------------------------------------------------- #
@given(p=st.floats(1.0, 7.0), pieces=st.integers(2, 8), c=st.floats(1e-6, 1e2))
@DETERMINISTIC
def test_observed_orders_recover_the_exponent_of_a_split_interval(p, pieces, c):
    old = [np.array([0.0, 1.0, 3.0])]
    e_old = np.array([c * 1.0 ** p, c * 2.0 ** p])
    new = [np.concatenate([np.linspace(0.0, 1.0, pieces + 1), [3.0]])]     # first interval split
    h = np.diff(new[0])
    e_new = c * h ** p
    orders = C.observed_orders(old, e_old, new, e_new, local_order=7)
    assert np.allclose(orders[:pieces], p, rtol=1e-9)      # e = c h^p: the split shows p exactly
    assert orders[-1] == 7.0                                # unchanged interval: nominal


def test_observed_orders_are_clipped_and_nominal_without_information():
    old = [np.array([0.0, 1.0])]
    new = [np.array([0.0, 0.5, 1.0])]
    # error grew after the split (an unresolved estimate): at least order 1
    assert np.all(C.observed_orders(old, np.array([1e-3]), new, np.array([2e-3, 1e-3]), 7) == 1.0)
    # a zero error says nothing: nominal
    assert np.all(C.observed_orders(old, np.array([0.0]), new, np.array([1e-3, 1e-3]), 7) == 7.0)


def test_adapt_mesh_uses_the_observed_order_for_the_number_of_pieces():
    meshes = [np.array([0.0, 1.0])]
    e, thr = np.array([100.0]), 1.0
    smooth = C.adapt_mesh(meshes, e, thr, local_order=7)
    kinked = C.adapt_mesh(meshes, e, thr, local_order=7, orders=np.array([2.0]))
    # (SAFETY e / thr)^(1/p): 200^(1/7) -> 3 pieces; 200^(1/2) -> capped at MAX_SPLIT
    assert len(smooth[0]) - 1 == 3
    assert len(kinked[0]) - 1 == MAX_SPLIT


def test_lazy_wave_meets_1e8_without_stalling():
    """The scene whose global error stalled at 1.33e-8 for 60 cycles (order 6, tol 1e-8):
    the largest local errors sat in damped modes, not where the global error came from."""
    from verification.bench import statics as bs
    setup = bs.scene_setup("lazy_wave")
    result = C.solve_static(setup.problem, setup.guess_function(), tol=1e-8, order=6,
                            initial_mesh=bs.segment_mesh(setup.problem, np.linspace(0.0, 1.0, 9)))
    assert result.success, result.message
    assert result.error_estimate <= 1e-8


def test_schur_condensation_solves_like_the_qr_condensation(jump3d, monkeypatch):
    case, problem, result = jump3d
    disc, U = result.discretization, result.U
    U1 = _perturbed(disc, U, 1e-3)
    lin, scale = disc.linearisation(U1), disc.state_scale(U1)
    schur = C.CondensedLU(disc, lin, scale)
    assert schur.QpT[:, :, -disc.n_states:].tolist() == [np.eye(disc.n_states).tolist()] * disc.n_intervals
    monkeypatch.setattr(C.linalg, "SCHUR_MAX_RESIDUAL", -1.0)   # forces the QR fallback
    qr = C.CondensedLU(disc, lin, scale)
    b = np.random.default_rng(3).standard_normal(disc.n)
    x_schur, x_qr = schur.solve_unscaled(b), qr.solve_unscaled(b)
    J = disc.jacobian(U1)
    for x in (x_schur, x_qr):
        # backward error of a stable solve of the equilibrated system: ~1e-13 relative
        assert np.linalg.norm(J @ x - b) <= 1e-9 * np.linalg.norm(b) + 1e-9 * np.abs(J) @ np.abs(x) @ np.ones(disc.n)
    assert np.allclose(x_schur, x_qr, rtol=1e-7, atol=1e-9 * np.max(np.abs(x_qr)))


def test_curvature_floor_is_one_micro_radian_per_riser_length():
    floors = C.absolute_floors(["N", "rad/m", "rad", "m"], 1000.0)
    # angles floor at one micro-radian too: an all-zero phi (a horizontal straight guess)
    # scaled by 1e-12 made the scaled Jacobian singular
    assert floors.tolist() == [ABSOLUTE_SCALE_FLOOR, SAME_UNIT_FLOOR / 1000.0,
                               SAME_UNIT_FLOOR, ABSOLUTE_SCALE_FLOOR]
    w = np.zeros((2, 5))
    assert C.state_scales(w, ["N", "rad/m"], length=1000.0)[1] == pytest.approx(1e-9)


def test_straight_hanging_riser_with_near_zero_tension_converges():
    """Hard case (c): T0 = 1e-6 W L at the free lower end, bowed guess.  It used to stop
    with status 3: its zero curvature was measured against 1e-12 rad/m and the rows of
    the scaled Jacobian were ~1e7 apart."""
    from verification.builders import hard as hc
    row = hc.run_case("hanging", "c", lambda b: hc.slack_bottom(1e-6, 0.0, b), 60.0)
    assert row.status == 0, row.reason
    # the exact solution (straight, T = T0 + W s) is in the collocation space: round-off only
    assert row.value < 1e-12


# --------------------------------------------------------------------------- #
# kinks: located from f(s, u(s)), graded points around them                   #
# --------------------------------------------------------------------------- #
def _touchdown(setup, result) -> float:
    """s (m) where y of the solution's polynomial crosses the seabed upwards (linearly interpolated)."""
    iy = setup.module.STATES.index("y")
    fine = np.linspace(result.s[0], result.s[-1], 400001)
    yf = result.sol(fine)[iy] - setup.scene.environment.y_seabed
    up = np.flatnonzero((yf[:-1] < 0.0) & (yf[1:] >= 0.0))
    assert len(up) == 1
    i = up[0]
    return float(fine[i] - yf[i] * (fine[i + 1] - fine[i]) / (yf[i + 1] - yf[i]))


@pytest.fixture(scope="module")
def scr():
    """The steel-catenary scene: (setup, solution at order 6 on the coarse 65-node mesh, its touchdown s)."""
    from verification.bench import statics as bs
    setup = bs.scene_setup("steel_catenary_riser")
    fine = C.solve_static(setup.problem, setup.guess_function(), tol=1e-7, order=6,
                          initial_mesh=bs.segment_mesh(setup.problem, bs.initial_t()))
    assert fine.success, fine.message
    coarse = C.solve_static(setup.problem, fine, tol=1e-7, order=6, adapt=False,
                            initial_mesh=bs.segment_mesh(setup.problem, bs.initial_t(64)))
    assert coarse.success, coarse.message
    return setup, coarse, _touchdown(setup, coarse)


def test_kink_locations_find_the_touchdown_and_nothing_in_smooth_intervals(scr):
    """The seabed load switches on where y crosses the seabed: f(s, u(s)) has its kink
    exactly at the touchdown of the same polynomial u."""
    setup, result, s_td = scr
    disc = result.discretization
    holder = int(np.searchsorted(disc.interval_left, s_td, side="right") - 1)
    top = int(np.argmin(np.abs(disc.interval_left - 0.5 * s_td)))     # in the water column
    found = disc.kink_locations(result.U, np.array([holder, top]))
    h = disc.h[holder]
    # located to the accuracy of the zooms, h (2 / KINK_SAMPLES)^KINK_ZOOMS = h / 1024
    assert abs(found[0] - s_td) <= h * (2.0 / KINK_SAMPLES) ** KINK_ZOOMS
    assert np.isnan(found[1])


def test_adapt_mesh_grades_points_around_a_located_kink():
    meshes = [np.array([0.0, 1.0, 2.0])]
    e, thr, orders = np.array([1e4, 1e4]), 1.0, np.array([2.0, 2.0])
    plain = C.adapt_mesh(meshes, e, thr, 7, orders)
    graded = C.adapt_mesh(meshes, e, thr, 7, orders, kinks=np.array([0.3, np.nan]))
    # no kink located: the uniform split only (the second interval is the same in both)
    assert np.array_equal(graded[0][graded[0] >= 1.0], plain[0][plain[0] >= 1.0])
    # half-width needed (thr / (SAFETY e))^(1/p) / 2 = 3.5e-3 of h: 3 levels of 1/8 (1/512 = 2.0e-3)
    # and the kink itself, so that it sits at an interval end
    expected = np.r_[0.3, 0.3 + np.outer([-1.0, 1.0], KINK_GRADING ** np.arange(1, 4)).ravel()]
    assert np.all(np.isin(expected, graded[0]))
    assert set(graded[0]) - set(plain[0]) == set(expected)
    # the levels are capped, and points outside the interval are dropped
    near_end = C.adapt_mesh(meshes, np.array([1e12, 1e4]), thr, 7, orders, kinks=np.array([0.999, np.nan]))
    extra = set(near_end[0]) - set(plain[0])
    assert extra == set(np.r_[0.999, 0.999 - KINK_GRADING ** np.arange(1, KINK_LEVELS + 1)])


def test_adapt_mesh_predicts_the_local_errors_of_the_planned_mesh():
    """Split n-fold: e n^-p; merged pair: 2^p max(e) for both; untouched: e; graded kink: e (2 g^L)^p."""
    meshes = [np.linspace(0.0, 6.0, 7)]
    e = np.array([1e3, 5.0, 1e-9, 2e-9, 0.5, 1e2])
    orders = np.array([7.0, 7.0, 7.0, 7.0, 7.0, 2.0])
    kinks = np.array([np.nan] * 5 + [5.5])
    new, predicted = C.adapt_mesh(meshes, e, 1.0, 7, orders, kinks, return_prediction=True)
    pieces = np.ceil((REFINE_SAFETY * e[:2]) ** (1 / 7))
    assert np.allclose(predicted[:2], e[:2] * pieces ** -7.0)
    assert np.allclose(predicted[2:4], 2.0 ** 7 * 2e-9)            # merged: one interval of twice the width
    assert predicted[4] == 0.5
    width = 0.5 * (1.0 / (REFINE_SAFETY * 1e2)) ** 0.5
    levels = np.clip(np.ceil(np.log(width) / np.log(KINK_GRADING)), 1, KINK_LEVELS)
    assert np.isclose(predicted[5], 1e2 * (2 * KINK_GRADING ** levels) ** 2.0)
    assert np.array_equal(new[0], C.adapt_mesh(meshes, e, 1.0, 7, orders, kinks)[0])


def test_predicted_global_error_saves_an_adaptation_cycle(monkeypatch):
    """The lazy wave at order 8, tol 1e-8 (measured): 5 cycles when the threshold
    follows the largest local error only -- the unrefined buoyancy section then
    leaves 2e-8 -- and 4 when the planned mesh's global error is predicted."""
    from verification.bench import statics as bs
    setup = bs.scene_setup("lazy_wave")
    predicted = _adaptation_cycles(setup, tol=1e-8, order=8)
    monkeypatch.setattr(C.driver, "PREDICT_ATTEMPTS", 0)
    monkeypatch.setattr(C.driver, "PREDICT_BELOW", 0.0)
    plain = _adaptation_cycles(setup, tol=1e-8, order=8)
    assert predicted < plain, (predicted, plain)


def _adaptation_cycles(setup, tol: float, order: int) -> int:
    """Meshes solve_static needs on a scene from the benchmark's initial mesh (asserting it converged)."""
    from verification.bench import statics as bs
    seen = []
    out = C.solve_static(setup.problem, setup.guess_function(), tol=tol, order=order,
                         initial_mesh=bs.segment_mesh(setup.problem, bs.initial_t()),
                         progress=lambda stage, info: seen.append(stage))
    assert out.success and out.error_estimate <= tol, out.message
    return seen.count("mesh")


def test_kink_grading_saves_refinement_cycles_at_touchdown(scr, monkeypatch):
    """The SCR at order 6, tol 1e-7: the touchdown interval was split 8-fold in three
    cycles (h 7 m -> 0.88 -> 0.11); graded points around the located kink resolve it in one."""
    setup = scr[0]
    graded = _adaptation_cycles(setup, tol=1e-7, order=6)
    monkeypatch.setattr(C.driver, "KINK_ORDER_GAP", np.inf)    # no interval counts as kinked
    uniform = _adaptation_cycles(setup, tol=1e-7, order=6)
    assert graded < uniform


@DETERMINISTIC
@given(errors=st.lists(st.floats(0.0, 1e12, allow_nan=False), min_size=6, max_size=6),
       where=st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6),
       found=st.lists(st.booleans(), min_size=6, max_size=6), p=st.floats(1.0, 7.0))
def test_adapt_mesh_with_kinks_keeps_joins_and_adds_points_only_inside_refined_intervals(errors, where, found, p):
    meshes = [np.array([0.0, 1.0, 2.0, 3.0]), np.array([3.0, 4.0, 6.0, 7.0])]
    x_all = np.concatenate([m[:-1] for m in meshes])
    h_all = np.concatenate([np.diff(m) for m in meshes])
    kinks = np.where(found, x_all + np.array(where) * h_all, np.nan)
    errors, orders = np.array(errors), np.full(6, p)
    plain = C.adapt_mesh(meshes, errors, 1.0, 7, orders)
    graded = C.adapt_mesh(meshes, errors, 1.0, 7, orders, kinks)
    for old, x, y in zip(meshes, graded, plain):
        assert x[0] == old[0] and x[-1] == old[-1] and np.all(np.diff(x) > 0)
        assert set(y) <= set(x)                                  # the uniform split is kept
    extra = np.array(sorted(set(np.concatenate(graded)) - set(np.concatenate(plain))))
    for s in extra:                                              # graded points: in refined kinked intervals
        i = int(np.searchsorted(x_all, s, side="right") - 1)
        assert found[i] and errors[i] > 1.0 and x_all[i] < s < x_all[i] + h_all[i]
        distances = np.r_[0.0, h_all[i] * KINK_GRADING ** np.arange(1, KINK_LEVELS + 1)]   # s* itself too
        assert np.isclose(abs(s - kinks[i]), distances).any()


@pytest.mark.parametrize("offset", [6e-14, -6e-14, 1e-4])
def test_a_kink_located_at_a_mesh_point_adds_no_sliver_interval(offset):
    """A kink located (to h / 1024) at an existing mesh point is at that point: its graded points
    still come, but not s* itself as a second point 6e-14 m away (a moving touchdown put one
    there, and the continuation's meshes then disagreed in their point counts)."""
    meshes = [np.array([0.0, 1.0, 2.0, 3.0])]
    errors = np.array([0.0, 50.0, 0.0])
    kinks = np.array([np.nan, 1.0 + offset, np.nan])
    (x,) = C.adapt_mesh(meshes, errors, 1.0, 7, kinks=kinks)
    assert np.min(np.diff(x)) >= SLIVER_FRACTION * 1.0, np.diff(x)
    assert np.any((x > 1.0) & (x < 1.0 + 0.2))          # the grading towards the kink is there


@pytest.mark.parametrize("join", [99.80916906, 99.80904898])
def test_a_moved_join_leaves_no_sliver_beside_it(join):
    """The sea-surface join moved by 6e-5 m (a 100 m rod's crossing, re-solved): the old join's point,
    beside 4.99 m intervals, would make a 6e-5 m interval (its bending waves stiff beyond any time
    step); it is dropped, on either side of the join, and the other points stay."""
    from solvers.collocation.mesh import split_mesh

    mesh = np.r_[np.linspace(0.0, 99.80910902, 21), 99.90455451, 100.0]
    segments = [Segment(0.0, join, {}), Segment(join, 100.0, {})]
    below, above = split_mesh(mesh, segments)
    for part in (below, above):
        h = np.diff(part)
        assert np.all(h[:-1] >= SLIVER_FRACTION * h[1:]) and np.all(h[1:] >= SLIVER_FRACTION * h[:-1]), h
    assert len(below) + len(above) == len(mesh) + 1     # the join in both, the old join's point in neither
    assert below[-1] == above[0] == join


def test_a_failed_adaptation_whose_estimate_does_not_fall_is_said_to_be_at_round_off():
    """The heavy column's estimates (measured: 6.6e-8 on 21 nodes ... 1.63e-7 on 4242) are round-off; a
    discretisation error falling with the mesh, or a mesh grown less than tenfold, is not."""
    from solvers.collocation.driver import round_off_note

    note = round_off_note([(21, 6.6e-8), (40, 9.7e-8), (440, 1.31e-7), (4242, 1.63e-7)])
    assert "round-off" in note and "6.60e-08 on 21 nodes" in note and "tol = 1e-06" in note, note
    assert round_off_note([(21, 1e-3), (200, 1e-6), (4000, 2e-8)]) == ""       # falling: not round-off
    assert round_off_note([(21, 1e-7), (100, 1e-7)]) == ""                      # the mesh grew < 10x
    assert round_off_note([(21, 6.6e-8)]) == ""


HEAVY_COLUMN = """
[riser]
name = "heavy_column"
[[segments]]
length = 10.0
EA = 1.0e12
EI = 1.0e5
outer_diameter = 0.1
mass_per_length = 79.9
[environment]
medium = "air"
[ends.bottom]
phi_deg = 90.0
orientation = "clamped"
x = 0.0
y = 0.0
z = 0.0
[ends.top]
orientation = "pinned"
x = "free"
y = "free"
z = 0.0
[solver]
tol = {tol}
"""


def test_a_column_near_its_critical_weight_fails_a_tight_tol_saying_it_is_round_off():
    """At 0.9998 of Greenhill's critical weight (q L^3 / EI = 7.837) round-off is amplified ~1 / (1 - 0.9998):
    tol 1e-8 fails at the mesh limit, saying so and what tol the mesh reaches; tol 1e-6 solves."""
    import analysis

    failed = analysis.solve_scene(analysis.parse_scene(HEAVY_COLUMN.format(tol=1e-8)))
    assert failed.result.status == StaticStatus.MESH_LIMIT and "round-off" in failed.result.message, \
        failed.result.message
    solved = analysis.solve_scene(analysis.parse_scene(HEAVY_COLUMN.format(tol=1e-6)))
    assert solved.result.success, solved.result.message
