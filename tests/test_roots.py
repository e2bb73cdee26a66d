"""The roots of the solve path against scipy's: Brent's method (solvers.roots.brentq) against
scipy.optimize.brentq, Newton's method for small systems (solvers.roots.newton_system) against
scipy.optimize.least_squares, and the piecewise-catenary guess it fits."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import optimize

from examples import scene_file
from solvers.roots import brentq, newton_system

DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=300, database=None)

#: Functions with one sign change in their bracket, from smooth to hard for interpolation:
#: a steep exponential, a cubic with a flat root, a step-like tanh, a function that is zero
#: only at its root's float, and the catenary's own log sinh(xi)/xi form.
FUNCTIONS = {
    "exp": (lambda x: math.exp(x) - 2.0, -5.0, 5.0),
    "flat cubic": (lambda x: (x - 0.3) ** 3, -1.0, 2.0),
    "tanh step": (lambda x: math.tanh(50.0 * (x - 0.123)), -3.0, 4.0),
    "kink": (lambda x: -1.0 if x < 1.0 / 3.0 else 1.0, 0.0, 1.0),
    "sinhc": (lambda x: math.log(math.sinh(x) / x) - 2.5, 1e-3, 50.0),
}


@pytest.mark.parametrize("name", FUNCTIONS)
def test_the_root_is_scipys_to_the_tolerance(name):
    f, a, b = FUNCTIONS[name]
    ours = brentq(f, a, b, xtol=1e-14)
    theirs = optimize.brentq(f, a, b, xtol=1e-14, maxiter=500)
    # both stop once the bracket is within xtol + 4 eps |x|; they may stop at either side
    assert ours == pytest.approx(theirs, abs=2e-14 + 8 * 2.2e-16 * abs(theirs))


@DETERMINISTIC
@given(root=st.floats(-1e3, 1e3), scale=st.floats(1e-3, 1e3), power=st.sampled_from([1, 3, 5]),
       left=st.floats(1e-6, 1e3), right=st.floats(1e-6, 1e3))
def test_random_odd_powers_are_solved_as_scipy_solves_them(root, scale, power, left, right):
    f = lambda x: scale * (x - root) ** power  # noqa: E731
    a, b = root - left, root + right
    tol = 1e-12 * max(1.0, abs(root))
    ours = brentq(f, a, b, xtol=tol)
    assert abs(ours - root) <= 2 * tol + 1e-15 * abs(root) + (abs(a) + abs(b)) * 4e-16
    assert ours == pytest.approx(optimize.brentq(f, a, b, xtol=tol, maxiter=500), abs=4 * tol)


def test_no_sign_change_is_refused():
    with pytest.raises(ValueError, match="different signs"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)


def test_an_end_at_the_root_is_returned():
    assert brentq(lambda x: x - 2.0, 2.0, 5.0) == 2.0
    assert brentq(lambda x: x - 5.0, 2.0, 5.0) == 5.0


def test_a_too_small_rtol_is_refused():
    with pytest.raises(ValueError, match="rtol too small"):
        brentq(lambda x: x, -1.0, 1.0, rtol=1e-17)


def test_no_convergence_says_so():
    with pytest.raises(RuntimeError, match="no convergence in 3 iterations"):
        brentq(lambda x: math.tanh(50.0 * (x - 0.123)), -3.0, 4.0, xtol=1e-15, maxiter=3)


def _helical_valley(x):
    return [10.0 * (x[2] - 10.0 * math.atan2(x[1], x[0]) / (2.0 * math.pi)), 10.0 * (math.hypot(x[0], x[1]) - 1.0),
            x[2]]


#: Square systems with a regular root, from More, Garbow & Hillstrom, "Testing unconstrained
#: optimization software" (1981): (f, start).  Powell's badly scaled function has unknowns 1e-5
#: and 9 at its root; Broyden's tridiagonal system has five unknowns.
SYSTEMS = {
    "rosenbrock": (lambda x: [10.0 * (x[1] - x[0] ** 2), 1.0 - x[0]], [-1.2, 1.0]),
    "powell badly scaled": (lambda x: [1e4 * x[0] * x[1] - 1.0, math.exp(-x[0]) + math.exp(-x[1]) - 1.0001],
                            [0.0, 1.0]),
    "broyden tridiagonal": (lambda x: [(3.0 - 2.0 * x[i]) * x[i] - (x[i - 1] if i > 0 else 0.0)
                                       - 2.0 * (x[i + 1] if i < len(x) - 1 else 0.0) + 1.0 for i in range(len(x))],
                            [-1.0] * 5),
    "helical valley": (_helical_valley, [-1.0, 0.0, 0.0]),
}


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_root_of_a_system_is_the_one_least_squares_finds(name):
    f, x0 = SYSTEMS[name]
    ours = newton_system(f, x0)
    theirs = optimize.least_squares(f, x0, method="lm", xtol=1e-14, ftol=1e-14)
    assert ours.converged and ours.residual < 1e-12, ours
    np.testing.assert_allclose(ours.x, theirs.x, rtol=1e-10, atol=1e-14)


@DETERMINISTIC
@given(n=st.integers(1, 4), seed=st.integers(0, 2 ** 32 - 1), cubic=st.floats(0.0, 2.0),
       distance=st.floats(0.0, 1.0))
def test_random_mildly_nonlinear_systems_are_solved_as_least_squares_solves_them(n, seed, cubic, distance):
    rng = np.random.default_rng(seed)
    root = rng.uniform(-10.0, 10.0, n)
    A = np.eye(n) + 0.3 * rng.uniform(-1.0, 1.0, (n, n))      # diagonally dominant: regular
    f = lambda x: A @ (x - root) + cubic * (x - root) ** 3    # noqa: E731
    x0 = root + distance * rng.uniform(-1.0, 1.0, n)
    ours = newton_system(f, x0)
    assert ours.converged and ours.residual <= 1e-12 * max(1.0, float(np.abs(A @ root).max())), ours
    theirs = optimize.least_squares(f, x0, method="lm", xtol=1e-14, ftol=1e-14)
    np.testing.assert_allclose(ours.x, theirs.x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ours.x, root, rtol=1e-12, atol=1e-12)


def test_a_system_without_a_root_is_not_converged():
    f = lambda x: [math.sin(x[0]) + x[1] ** 2 - 0.5, x[0] - math.cos(x[1])]   # noqa: E731  (|f| >= 0.29)
    found = newton_system(f, [0.0, 0.0])
    assert not found.converged and found.residual > 0.2


def test_a_start_where_f_is_not_finite_fails_at_once():
    found = newton_system(lambda x: [math.nan, x[1]], [1.0, 2.0])
    assert not found.converged and found.residual == math.inf
    assert (found.iterations, found.evaluations) == (0, 1)


def test_a_singular_jacobian_is_not_converged():
    found = newton_system(lambda x: [x[0] + x[1] - 1.0, 2.0 * x[0] + 2.0 * x[1] - 3.0], [0.0, 0.0])
    assert not found.converged and found.residual > 0.1


def test_an_exact_root_at_the_start_takes_no_step():
    found = newton_system(lambda x: [x[0] - 1.0, x[1] + 2.0], [1.0, -2.0])
    assert found.converged and found.iterations == 0 and found.x.tolist() == [1.0, -2.0]


def test_a_system_that_is_not_square_is_refused():
    with pytest.raises(ValueError, match="square system"):
        newton_system(lambda x: [x[0], x[1], x[0] * x[1]], [1.0, 2.0])


@pytest.mark.parametrize("name", ["lazy_wave", "chinese_lantern"])
def test_the_piecewise_catenary_guess_is_the_fit_least_squares_finds(name, monkeypatch):
    """The lazy wave's and the lantern's first shapes: (H, V_A) as scipy's Levenberg-Marquardt fits them."""
    import analysis
    from analysis import guess

    fits = []

    def recorded(f, x0, **kwargs):
        found = newton_system(f, x0, **kwargs)
        fits.append((f, x0, found))
        return found

    monkeypatch.setattr(guess.roots, "newton_system", recorded)
    est = guess.centreline_estimate.__wrapped__(analysis.load_scene(scene_file(name)))   # not the cached one
    assert est.method == "piecewise catenary" and fits
    f, x0, found = fits[-1]
    assert found.residual < guess.CATENARY_RTOL
    with np.errstate(all="ignore"):
        theirs = optimize.least_squares(f, x0, method="lm", xtol=1e-14, ftol=1e-14)
    np.testing.assert_allclose(found.x, theirs.x, rtol=1e-12)


def test_a_piecewise_catenary_start_that_runs_away_fails_without_an_overflow():
    """A slack line lying on the seabed with no horizontal tension (L = span + rise: no catenary
    has it): Newton's starts of the piecewise cable run to H = e^(>709), which must be a failed start
    (inf), not an OverflowError out of the guess; the guess then falls back to the straight line."""
    import analysis
    from analysis import guess

    from examples import SMALL

    text = SMALL.format(top_y="40.0", top_extra="").replace(
        "gravity = 9.80665", "gravity = 9.80665\n[environment.seabed]\nstiffness = 1.0e5")
    est = guess.centreline_estimate.__wrapped__(analysis.parse_scene(text, "slack.toml"))
    assert est.method == "straight line"
