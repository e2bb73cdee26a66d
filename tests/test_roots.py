"""Brent's method of the solve path (solvers.roots.brentq) against scipy.optimize.brentq."""
from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import optimize

from solvers.roots import brentq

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
