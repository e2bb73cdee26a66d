"""The not-a-knot cubic spline of the shape-dependent loads (solvers.spline) against scipy.interpolate.CubicSpline."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import interpolate

from solvers.spline import CubicSpline

DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=200, database=None)


@DETERMINISTIC
@given(n=st.integers(2, 60), seed=st.integers(0, 2 ** 32 - 1), spread=st.floats(1e-3, 1e4))
def test_the_spline_is_scipys_to_the_last_bit(n, seed, spread):
    """Same slopes (the same tridiagonal solve), same coefficients, same sum of powers: equal floats,
    inside, at the nodes and extrapolated."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.01, 1.0, n)) * spread
    y = rng.normal(size=n) * spread
    s = np.concatenate([x, rng.uniform(x[0] - 0.2 * (x[-1] - x[0]), x[-1] + 0.2 * (x[-1] - x[0]), 200)])
    ours, theirs = CubicSpline(x, y), interpolate.CubicSpline(x, y)
    np.testing.assert_array_equal(ours.c, theirs.c)
    np.testing.assert_array_equal(ours(s), theirs(s))


def test_the_guess_grid_of_a_riser_gives_scipys_spline():
    """The grid the loads are refreshed on: 2001 points and a join, a shape with a touchdown."""
    s = np.unique(np.concatenate([np.linspace(0.0, 1800.0, 2001), [1234.5]]))
    y = np.where(s < 600.0, 0.0, 1e-3 * (s - 600.0) ** 2)
    points = np.linspace(-1.0, 1801.0, 5001)
    np.testing.assert_array_equal(CubicSpline(s, y)(points), interpolate.CubicSpline(s, y)(points))


def test_it_interpolates_and_keeps_the_shape_of_its_argument():
    x = np.array([0.0, 1.0, 2.5, 4.0, 5.0])
    y = x ** 3 - 2.0 * x          # a cubic: the not-a-knot spline is the cubic itself
    spline = CubicSpline(x, y)
    np.testing.assert_allclose(spline(x), y, rtol=0, atol=1e-12)
    grid = np.linspace(-1.0, 6.0, 12).reshape(3, 4)
    assert spline(grid).shape == (3, 4)
    np.testing.assert_allclose(spline(grid), grid ** 3 - 2.0 * grid, atol=1e-11)
    assert np.ndim(spline(2.0)) == 0 and float(spline(2.0)) == pytest.approx(4.0)


def test_two_nodes_give_the_line_and_three_the_parabola():
    np.testing.assert_allclose(CubicSpline([0.0, 2.0], [1.0, 5.0])([-1.0, 1.0, 3.0]), [-1.0, 3.0, 7.0])
    np.testing.assert_allclose(CubicSpline([0.0, 1.0, 3.0], [0.0, 1.0, 9.0])([2.0, -1.0]), [4.0, 1.0])


@pytest.mark.parametrize("x, y, match", [
    ([0.0], [1.0], "at least 2 nodes"),
    ([0.0, 1.0, 1.0], [1.0, 2.0, 3.0], "strictly increasing"),
    ([0.0, 2.0, 1.0], [1.0, 2.0, 3.0], "strictly increasing"),
    ([0.0, 1.0, np.nan], [1.0, 2.0, 3.0], "strictly increasing"),
    ([0.0, 1.0], [1.0, np.inf], "finite values"),
    ([0.0, 1.0, 2.0], [1.0, 2.0], "one shape"),
])
def test_bad_nodes_are_refused(x, y, match):
    with pytest.raises(ValueError, match=match):
        CubicSpline(x, y)


def test_the_elevation_interpolant_is_this_spline():
    from analysis.setup import elevation_interpolant

    s = np.linspace(0.0, 100.0, 51)
    y = np.sin(s / 10.0)
    y_of_s = elevation_interpolant(s, y)
    y[:] = 0.0                                   # the nodes were copied
    points = np.linspace(0.0, 100.0, 333)
    np.testing.assert_array_equal(y_of_s(points), interpolate.CubicSpline(s, np.sin(s / 10.0))(points))
