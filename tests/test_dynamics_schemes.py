"""The generalised-alpha coefficients of :mod:`solvers.dynamics.schemes` (Jansen, Whiting & Hulbert 2000).

The scheme advances the first-order system w_s = f + A w_t (II.112) in time; these
are the properties every step relies on: the coefficients of one spectral radius,
the spectral radius itself at infinite step, the trapezoid's error constant, and
the rejection of a spectral radius outside [0, 1].
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.dynamics.schemes import GeneralizedAlpha, amplification_matrix, error_constant

#: (rho_inf, alpha_m, alpha_f, gamma) from am = (3 - rho)/(2 (1 + rho)), af = 1/(1 + rho),
#: gamma = 1/2 + am - af, worked by hand: rho_inf = 1 is the midpoint/trapezoid rule.
COEFFICIENTS = [(0.0, 1.5, 1.0, 1.0), (0.5, 5.0 / 6.0, 2.0 / 3.0, 2.0 / 3.0), (1.0, 0.5, 0.5, 0.5)]


@pytest.mark.parametrize("rho, am, af, gamma", COEFFICIENTS)
def test_coefficients_of_a_spectral_radius(rho, am, af, gamma):
    scheme = GeneralizedAlpha.from_rho(rho)
    # the formulas are a few flops: agreement to a few ulps
    assert (scheme.rho_inf, scheme.alpha_m, scheme.alpha_f, scheme.gamma) == pytest.approx((rho, am, af, gamma),
                                                                                          rel=1e-15, abs=1e-15)
    # second order for first-order systems needs gamma = 1/2 + am - af (Jansen, Whiting & Hulbert 2000)
    assert scheme.gamma == pytest.approx(0.5 + scheme.alpha_m - scheme.alpha_f, rel=1e-15)


@pytest.mark.parametrize("rho", [0.0, 0.5, 1.0])
def test_spectral_radius_at_infinite_step_is_rho_inf(rho):
    scheme = GeneralizedAlpha.from_rho(rho)
    radius = max(abs(np.linalg.eigvals(amplification_matrix(scheme, -1e12))))
    # at z -> -infinity the matrix is a Jordan block with the double eigenvalue -rho_inf
    # (gamma = af there), so at finite z the eigenvalues split by O(|z|^-1/2) = 1e-6
    assert radius == pytest.approx(rho, abs=1e-5), f"rho_inf {rho}: spectral radius {radius:.3e}"


@pytest.mark.parametrize("rho", [0.0, 0.5, 1.0])
def test_stable_on_the_imaginary_axis_and_in_the_left_half_plane(rho):
    scheme = GeneralizedAlpha.from_rho(rho)
    for z in [1j * w for w in np.geomspace(1e-3, 1e4, 29)] + [-x + 1j * x for x in np.geomspace(1e-3, 1e4, 29)]:
        radius = max(abs(np.linalg.eigvals(amplification_matrix(scheme, z))))
        # unconditional stability: no growth beyond round-off (the eigenvalues are O(1))
        assert radius <= 1.0 + 1e-12, f"rho_inf {rho}, z = {z}: spectral radius {radius!r}"


def test_error_constant_of_the_trapezoid_rule():
    c = error_constant(GeneralizedAlpha.from_rho(1.0))
    # trapezoid: (1 + z/2)/(1 - z/2) - e^z = z^3/12 + O(z^4); error_constant measures it at
    # z = 1e-2, where the O(z) remainder is 1e-2 relative: 2 % covers it
    assert c == pytest.approx(1.0 / 12.0, rel=0.02), f"error constant {c!r} vs 1/12"


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8, 1.0])
def test_rate_map_and_advance_are_the_update_rules(rho):
    scheme = GeneralizedAlpha.from_rho(rho)
    dt, w_n, v_n, w_next = 0.3, 1.7, -0.4, 2.2
    x = w_n + scheme.alpha_f * (w_next - w_n)
    w1, v1 = scheme.advance(w_n, v_n, x, dt)
    assert w1 == pytest.approx(w_next, rel=1e-14)
    # W_{n+1} = W_n + dt [(1 - gamma) V_n + gamma V_{n+1}], and V_{n+am} from rate_map
    assert w1 == pytest.approx(w_n + dt * ((1 - scheme.gamma) * v_n + scheme.gamma * v1), rel=1e-14)
    kappa, beta = scheme.rate_map(dt)
    assert kappa * (x - w_n) + beta * v_n == pytest.approx(v_n + scheme.alpha_m * (v1 - v_n), rel=1e-13)


@pytest.mark.parametrize("rho", [1.5, -0.1, math.nan, math.inf])
def test_a_spectral_radius_outside_zero_one_is_rejected_by_name(rho):
    with pytest.raises(ValueError, match="rho_inf"):
        GeneralizedAlpha.from_rho(rho)
