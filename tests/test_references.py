"""Each closed-form reference reproduced a second, independent way.

* elastic catenary (solvers/catenary.py): the extensible cable ODEs integrated by
  solve_ivp; the solved spans and touchdowns integrated from their lower end /
  touchdown point must land on the prescribed points;
* Euler columns and the elastica: shooting the fourth-order column equation and
  the pendulum equation theta'' + (P/EI) sin(theta) = 0;
* heavy column: a Chebyshev eigenvalue discretisation converging to the Bessel root;
* Greenhill: a Chebyshev eigenproblem of the linearised twisted rod, and the
  limits that tie the formulas together.

Every tolerance says why it is that number.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import special

from solvers import catenary
from verification.references import statics as ref


# Most comparisons below are closed form vs ODE integration with DOP853 at
# rtol = 1e-12: a few hundred steps give ~1e-11 relative error.  ODE_TOL = 1e-9
# leaves a factor ~100 for that, while every wrong formula we guard against (a
# dropped stretch term H s/EA ~ 1e-4 L, a sign, E/K for 2E/K - 1) is off by
# >= 1e-5, mostly O(0.1).
ODE_TOL = 1e-9


# =========================================================================== #
# elastic catenary                                                            #
# =========================================================================== #
#: (H [N], V_A [N], w [N/m], EA [N], L [m]): leaving A upwards and downwards,
#: very taut, very stretchy (strain ~30 %), inextensible.
CABLES = [
    (2.0e5, 1.0e5, 1.0e3, 1.0e9, 1000.0),
    (5.0e4, -3.0e5, 1.0e3, 1.0e9, 1000.0),
    (1.0e6, 0.0, 2.0e3, 5.0e7, 500.0),
    (3.0e3, 0.0, 1.0e2, 1.0e5, 300.0),
    (1.0e5, 2.0e4, 5.0e2, math.inf, 800.0),
]


@pytest.mark.parametrize("H, V_A, w, EA, L", CABLES)
def test_closed_form_catenary_equals_integrated_cable_equations(H, V_A, w, EA, L):
    s = np.linspace(0.0, L, 51)
    closed = catenary.catenary_profile(s, H, V_A, w, EA)
    ode = ref.integrate_catenary(s, math.hypot(H, V_A), math.atan2(V_A, H), w, EA)
    # Positions relative to L, tensions relative to the largest tension: ODE_TOL.
    np.testing.assert_allclose(closed.x, ode.x, rtol=0, atol=ODE_TOL * L)
    np.testing.assert_allclose(closed.y, ode.y, rtol=0, atol=ODE_TOL * L)
    np.testing.assert_allclose(closed.T, ode.T, rtol=0, atol=ODE_TOL * closed.T.max())
    np.testing.assert_allclose(closed.phi, ode.phi, rtol=0, atol=ODE_TOL)


def test_asinh_increment_is_exact_where_the_plain_difference_cancels():
    # Arguments where asinh(a + d) - asinh(a) loses ~log10(a/d) digits; the
    # reference is mpmath-free: the identity asinh(b) - asinh(a) = log((b + sqrt(1+b^2))
    # / (a + sqrt(1+a^2))) in long double would still cancel, so compare with the
    # first two terms of the Taylor series d/sqrt(1+a^2) - a d^2/(2 (1+a^2)^(3/2)),
    # whose truncation error ~d^3 is < 1e-30 here.  rtol 1e-14: a few ulps.
    a = np.array([1e3, 1e6, -1e6 - 1e-6, 5.0])
    d = np.array([1e-9, 1e-6, 1e-6, 1e-10])
    series = d / np.sqrt(1 + a ** 2) - a * d ** 2 / (2 * (1 + a ** 2) ** 1.5)
    np.testing.assert_allclose(catenary.asinh_increment(a, d), series, rtol=1e-14)


def classic_symmetric_catenary_H(L, w, dx):
    """H of the inextensible level span from L = 2 (H/w) sinh(w dx/(2H)) (bisection;
    no scipy, no code shared with solvers.catenary)."""
    lo, hi = 1e-6 * w * L, 1e6 * w * L
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if 2 * (mid / w) * math.sinh(w * dx / (2 * mid)) > L:
            lo = mid  # too much length for the span: more tension
        else:
            hi = mid
    return math.sqrt(lo * hi)


def test_inextensible_level_span_matches_the_classic_catenary():
    L, w, dx = 1000.0, 800.0, 700.0
    sol = catenary.solve_suspended(L, w, math.inf, dx, 0.0)
    H = classic_symmetric_catenary_H(L, w, dx)
    # Bisection in log H for 200 steps: exact to round-off; rtol 1e-12 for the
    # brentq of solve_suspended (rtol 4 eps on H, amplified by the conditioning
    # of L(H) ~ 10).
    assert sol.H == pytest.approx(H, rel=1e-12)
    # Symmetry: each end carries half the weight.
    assert sol.V_A == pytest.approx(-0.5 * w * L, rel=1e-12)
    # Sag at mid-span, a (cosh(dx/(2a)) - 1) with a = H/w.
    a = H / w
    mid = sol.profile(np.array([0.5 * L]))
    assert -mid.y[0] == pytest.approx(a * (math.cosh(dx / (2 * a)) - 1), rel=1e-10)
    assert mid.x[0] == pytest.approx(0.5 * dx, rel=1e-12)


#: (L, w, EA, dx, dy): slack, nearly taut, stretched beyond the chord, hairpin
#: (V_A < 0 with a tiny span), descending, inextensible.
SPANS = [
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (1000.0, 1.0e3, 1.0e9, 990.0, 50.0),
    (1000.0, 1.0e3, 1.0e7, 1010.0, 50.0),
    (1000.0, 1.0e3, 1.0e9, 10.0, 500.0),
    (600.0, 5.0e2, 1.0e8, 400.0, -200.0),
    (1000.0, 1.0e3, math.inf, 700.0, 400.0),
]


@pytest.mark.parametrize("L, w, EA, dx, dy", SPANS)
def test_suspended_solution_integrates_to_the_upper_end(L, w, EA, dx, dy):
    sol = catenary.solve_suspended(L, w, EA, dx, dy)
    (T_A, T_B), (phi_A, phi_B) = sol.end_tensions(), sol.end_angles()
    s = np.linspace(0.0, L, 21)
    ode = ref.integrate_catenary(s, T_A, phi_A, w, EA)
    # End point within ODE_TOL of (dx, dy) relative to L; the end tension and angle
    # reported by the solution agree with the integrated ones to the same tolerance.
    assert math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) <= ODE_TOL * L
    assert ode.T[-1] == pytest.approx(T_B, rel=ODE_TOL)
    assert ode.phi[-1] == pytest.approx(phi_B, abs=ODE_TOL)
    prof = sol.profile(s)
    np.testing.assert_allclose(prof.T, ode.T, rtol=ODE_TOL)
    # Vertical equilibrium: the end forces carry the whole weight.
    assert T_B * math.sin(phi_B) - T_A * math.sin(phi_A) == pytest.approx(w * L, rel=1e-12)


def test_stiff_cable_approaches_the_inextensible_one():
    # Stretch terms are O(T/EA): at EA = 1e12 N with T ~ 1e6 N the two solutions
    # differ by ~1e-6 relative; rtol 1e-5 leaves a factor 10, and the difference
    # must shrink tenfold with EA (it is linear in 1/EA).
    L, w, dx, dy = 1000.0, 1.0e3, 800.0, 300.0
    rigid = catenary.solve_suspended(L, w, math.inf, dx, dy)
    diffs = []
    for EA in (1e11, 1e12):
        sol = catenary.solve_suspended(L, w, EA, dx, dy)
        diffs.append(abs(sol.H - rigid.H) / rigid.H)
    assert diffs[1] < 1e-5
    assert diffs[1] == pytest.approx(diffs[0] / 10, rel=0.05)  # O(1/EA): 5 % for the O(1/EA^2) rest


def test_taut_cable_is_refused_with_the_quantities_named():
    with pytest.raises(ValueError, match=r"taut cable.*chord.*1201.*L\*\(1 \+ max_strain\) = 1100"):
        catenary.solve_suspended(1000.0, 1.0e3, 1.0e7, 1200.0, 50.0)
    with pytest.raises(ValueError, match=r"taut cable.*inextensible"):
        catenary.solve_suspended(1000.0, 1.0e3, math.inf, 1000.0, 50.0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(L=0.0), "L"), (dict(w=-1.0), "w"), (dict(EA=0.0), "EA"), (dict(dx=0.0), "dx")])
def test_invalid_inputs_are_named(kwargs, match):
    args = dict(L=1000.0, w=1.0e3, EA=1.0e9, dx=800.0, dy=300.0) | kwargs
    with pytest.raises(ValueError, match=match):
        catenary.solve_suspended(**args)


#: (L, w, EA, dx, dy) with touchdown: long grounded part, stretchy, inextensible,
#: short grounded part (close to lift-off).
TOUCHDOWNS = [
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (1500.0, 1.0e3, 1.0e6, 1200.0, 400.0),
    (1000.0, 1.0e3, math.inf, 850.0, 200.0),
    (1000.0, 1.0e3, 1.0e9, 940.0, 300.0),
]


@pytest.mark.parametrize("L, w, EA, dx, dy", TOUCHDOWNS)
def test_touchdown_suspended_part_integrates_from_the_touchdown_point(L, w, EA, dx, dy):
    sol = catenary.solve_touchdown(L, w, EA, dx, dy)
    assert sol.touches_down and sol.V_A == 0.0
    L_g = sol.grounded_length
    # The grounded part is stretched by the constant tension H.
    assert sol.touchdown_x == pytest.approx(L_g * (1 + sol.H / EA), rel=1e-15)
    s_hang = np.linspace(0.0, sol.suspended_length, 21)
    ode = ref.integrate_catenary(s_hang, sol.H, 0.0, w, EA, x0=sol.touchdown_x)
    assert math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) <= ODE_TOL * L
    prof = sol.profile(L_g + s_hang)
    np.testing.assert_allclose(prof.x, ode.x, rtol=0, atol=ODE_TOL * L)
    np.testing.assert_allclose(prof.y, ode.y, rtol=0, atol=ODE_TOL * L)
    np.testing.assert_allclose(prof.T, ode.T, rtol=ODE_TOL)
    ground = sol.profile(np.linspace(0.0, L_g, 5))
    assert np.all(ground.y == 0.0) and np.all(ground.T == sol.H) and np.all(ground.phi == 0.0)
    assert sol.end_tensions()[0] == sol.H and sol.end_angles()[0] == 0.0


def test_touchdown_lifts_off_into_the_suspended_solution():
    # dx = 960 m: even touching down at the anchor reaches less than dx, so the
    # anchor lifts off; the fallback is solve_suspended and pulls upwards (V_A > 0).
    args = (1000.0, 1.0e3, 1.0e9, 960.0, 300.0)
    sol = catenary.solve_touchdown(*args)
    assert not sol.touches_down and sol.V_A > 0.0
    assert sol == catenary.solve_suspended(*args)


def test_touchdown_tension_grows_continuously_through_lift_off():
    # Pulling the hang-off point away: the grounded length shrinks to 0, then the
    # anchor's uplift grows from 0; H increases throughout.  Near lift-off the
    # grounded length and the uplift are both small: continuity of the two branches.
    sols = [catenary.solve_touchdown(1000.0, 1.0e3, 1.0e9, dx, 300.0) for dx in np.linspace(930.0, 960.0, 31)]
    H = np.array([s.H for s in sols])
    assert np.all(np.diff(H) > 0)
    switch = next(i for i, s in enumerate(sols) if not s.touches_down)
    # One 1-m step apart on either side of lift-off: grounded length < 10 m of 1000 m,
    # uplift < 1 % of the weight w L: neither branch jumps.
    assert sols[switch - 1].grounded_length < 10.0
    assert 0.0 < sols[switch].V_A < 0.01 * 1.0e3 * 1000.0


def test_slack_touchdown_is_refused():
    with pytest.raises(ValueError, match=r"slack cable.*L - L_hang = 800.*dx = 750"):
        catenary.solve_touchdown(1000.0, 1.0e3, math.inf, 750.0, 200.0)


# =========================================================================== #
# Euler columns and the elastica                                              #
# =========================================================================== #
def test_tan_x_equals_x_root():
    x1 = ref.tan_x_equals_x_root()
    # rtol 1e-12: brentq to 4 eps; tan is steep near the root (derivative ~x1^2 ~ 20).
    assert math.pi < x1 < 1.5 * math.pi
    assert math.tan(x1) == pytest.approx(x1, rel=1e-12)


@pytest.mark.parametrize("support", ref.SUPPORTS)
def test_critical_loads_by_shooting_the_column_equation(support):
    # Shooting EI y'''' + P y'' = 0 (rtol 1e-12) and brentq on lambda (xtol 1e-13):
    # ~1e-12 relative; 1e-9 leaves margin, while a wrong factor (pi^2/2, 2.046 pi^2 vs
    # x1^2) is off by > 1e-3.
    assert ref.shoot_critical_load_factor(support) == pytest.approx(ref.critical_load_factor(support), rel=1e-9)


ELASTICA_LOADS = [1.01, 1.1, 1.5, 2.0, 3.0]


@pytest.mark.parametrize("support", ref.ELASTICA_SUPPORTS)
@pytest.mark.parametrize("load_ratio", ELASTICA_LOADS)
def test_elastica_by_shooting_the_pendulum_equation(support, load_ratio):
    closed = ref.elastica_from_load(load_ratio, support)
    shot = ref.shoot_elastica(load_ratio, support)
    # ODE_TOL (see top).  Near P/P_cr = 1, alpha ~ sqrt(8 (P/P_cr - 1)) is sensitive to
    # the shooting error, but at 1.01 the observed difference is still ~3e-12.
    assert shot.alpha == pytest.approx(closed.alpha, abs=ODE_TOL)
    assert shot.chord_ratio == pytest.approx(closed.chord_ratio, abs=ODE_TOL)
    assert shot.deflection_ratio == pytest.approx(closed.deflection_ratio, abs=ODE_TOL)


def test_elastica_inversion_and_small_amplitude_limit():
    for support in ref.ELASTICA_SUPPORTS:
        for ratio in ELASTICA_LOADS:
            alpha = ref.elastica_from_load(ratio, support).alpha
            # brentq to 4 eps in alpha; P/P_cr is smooth in alpha: rtol 1e-13.
            assert ref.elastica_from_angle(alpha, support).load_ratio == pytest.approx(ratio, rel=1e-13)
    # Series of K: P/P_cr = 1 + alpha^2/8 + O(alpha^4); at alpha = 1e-3 the rest is
    # ~1e-13 relative.
    assert ref.elastica_from_angle(1e-3).load_ratio == pytest.approx(1 + 1e-6 / 8, rel=1e-12)
    # The pinned-pinned column of length L is two cantilevers of length L/2 back to
    # back: same alpha, same chord/L, and the cantilever's tip deflection is twice the
    # mid-span one (per its own length).
    pp, cf = ref.elastica_from_angle(1.0, "pinned-pinned"), ref.elastica_from_angle(1.0, "clamped-free")
    assert cf.deflection_ratio == pytest.approx(2 * pp.deflection_ratio, rel=1e-15)


def test_elastica_rejects_loads_below_buckling():
    with pytest.raises(ValueError, match="load_ratio"):
        ref.elastica_from_load(0.9)
    with pytest.raises(ValueError, match="support"):
        ref.elastica_from_load(1.5, "clamped-clamped")


# =========================================================================== #
# heavy column                                                                #
# =========================================================================== #
def test_heavy_column_bessel_root():
    z1 = ref.bessel_j_minus_third_first_zero()
    # The first zero: J_{-1/3} is positive on (0, z1) and vanishes at z1 (to a few ulps
    # of its O(1) slope).
    assert special.jv(-1 / 3, z1) == pytest.approx(0.0, abs=1e-14)
    assert np.all(special.jv(-1 / 3, np.linspace(1e-3, z1 * (1 - 1e-9), 1000)) > 0)
    assert ref.heavy_column_critical_load() == (1.5 * z1) ** 2


def test_heavy_column_chebyshev_converges_to_the_bessel_root():
    exact = ref.heavy_column_critical_load()
    errors = [abs(ref.heavy_column_chebyshev(n) / exact - 1) for n in (6, 8, 10, 12, 16)]
    # Spectral convergence: each refinement gains > 1 digit until round-off.
    assert all(e_next < e / 10 for e, e_next in zip(errors[:3], errors[1:4]))
    # At 16 nodes the truncation error is below round-off (~1e-12, the conditioning
    # n^4 eps of the second-derivative matrix); 1e-10 leaves a factor 100.
    assert errors[-1] < 1e-10
    assert ref.heavy_column_chebyshev(24) == pytest.approx(exact, rel=1e-10)


# =========================================================================== #
# Greenhill's twisted rod                                                     #
# =========================================================================== #
@pytest.mark.parametrize("M, B, L", [(0.0, 2.0, 1.5), (3.0, 2.0, 1.5), (10.0, 2.0, 1.5), (2.0e5, 1.0e6, 30.0)])
def test_greenhill_by_a_chebyshev_eigenproblem(M, B, L):
    # The Hermitian eigenproblem converges spectrally: ~1e-13 relative at 40 nodes
    # for these modes (< 2 twists); 1e-9 leaves margin, while M^2/B^2 in place of
    # M^2/(4 B^2) changes P_cr by > 1 %.
    assert ref.greenhill_chebyshev(M, B, L) == pytest.approx(ref.greenhill_critical_thrust(M, B, L), rel=1e-9)


def test_greenhill_limits():
    B, L = 2.0, 1.5
    # No torque: Euler's pinned-pinned load (exact: the same expression).
    assert ref.greenhill_critical_thrust(0.0, B, L) == pytest.approx(ref.critical_load_factor("pinned-pinned") * B / L ** 2,
                                                                   rel=1e-15)
    # No thrust: Greenhill's torque 2 pi B / L.
    assert ref.greenhill_critical_torque(0.0, B, L) == pytest.approx(2 * math.pi * B / L, rel=1e-15)
    # Torque and thrust formulas are inverse to each other (to round-off).
    for P in (-5.0, 0.0, 3.0):
        M = ref.greenhill_critical_torque(P, B, L)
        assert ref.greenhill_critical_thrust(M, B, L) == pytest.approx(P, abs=1e-13 * B / L ** 2)
    with pytest.raises(ValueError, match="Euler"):
        ref.greenhill_critical_torque(1.01 * math.pi ** 2 * B / L ** 2, B, L)


def test_long_rod_limit_of_greenhill():
    # Under tension T (P = -T) the critical torque 2 B sqrt(pi^2/L^2 + T/B) falls to
    # 2 sqrt(B T) as L -> infinity, from above, with the excess ~ B pi^2/(L^2 sqrt(BT)).
    B, T = 3.0, 7.0
    limit = ref.long_rod_critical_torque(T, B)
    torques = [ref.greenhill_critical_torque(-T, B, L) for L in (1.0, 10.0, 100.0, 1000.0)]
    assert all(a > b > limit for a, b in zip(torques, torques[1:]))
    assert torques[-1] == pytest.approx(limit, rel=1e-5)  # excess ~ pi^2 B/(2 T L^2) ~ 2e-6
    assert ref.twisted_rod_stays_straight(0.99 * limit, B, T)
    assert not ref.twisted_rod_stays_straight(1.01 * limit, B, T)


def test_long_rod_criterion_by_chebyshev_eigenvalues():
    from verification.cases.benchmark import long_rod_buckling_lengths
    M, B = 4.0, 1.0
    # 2 % above the threshold tension M^2/(4B): straight at every length up to
    # 16 x 2 pi B/M; 2 % below: buckles once L^2 > (2 pi B/M)^2/0.02, i.e. L > 7.1 units.
    assert long_rod_buckling_lengths(M, B, 1.02) == []
    unit = 2 * math.pi * B / M
    assert [round(L / unit) for L in long_rod_buckling_lengths(M, B, 0.98)] == [8, 16]
    # The eigenvalues at the longest rod (8 twists of the mode) are still accurate:
    # 64 nodes give ~1e-10 relative; 1e-8 leaves margin.
    assert ref.greenhill_chebyshev(M, B, 16 * unit, 64) == pytest.approx(
        ref.greenhill_critical_thrust(M, B, 16 * unit), rel=1e-8)
