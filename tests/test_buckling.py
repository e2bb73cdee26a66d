"""Buckling by continuation (verification.builders.columns, .rods) against the closed forms.

Tolerances (the why of each number):

* critical loads 1e-6 relative, post-buckled quantities 1e-7 absolute (dimensionless),
  Greenhill 1e-5 relative: the required accuracies.  The order-8 scheme on 16
  intervals meets them with margins of 1e3 or more (measured ~1e-13 and ~3e-10);
  :func:`test_critical_load_converges_at_the_scheme_order` shows that this margin
  comes from the O(h^order) convergence (order 4 on 16 intervals would miss 1e-6).
* The located brackets are requested at 1e-12 of the load (LOCATE_TOL) and checked
  at that value: the Illinois iteration either reaches it or reports failure.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from generated import static2d, static3d
from solvers import continuation as cont
from generated.rotation import rotation, rotation_partials
from verification.builders import columns as B
from verification.builders import rods as R
from verification.references import statics as ref


# ------------------------------------------------------------------ conventions

def test_rotation_matches_the_generated_kinematics():
    """The generated C (generated.rotation) is the model's: the generated x_s, y_s, z_s are
    (1 + e) times its first row (zeta), and its s-derivative, through the generated
    phi_s, theta_s, psi_s, reproduces Omega from C_s C^T (derivation/rotation.py)."""
    rng = np.random.default_rng(3)
    p = R.params_3d(EI_xi=1.3, EI_eta=0.8, GI_p=0.6, EA=50.0)
    for _ in range(5):
        w = rng.uniform(-1.0, 1.0, (static3d.N, 1))
        f = static3d.rhs(np.zeros(1), w, p)[:, 0]
        ang = [w[static3d.STATE_INDEX[k], 0] for k in ("phi", "theta", "psi")]
        C, *dC = rotation_partials(*ang)
        stretch = 1.0 + w[0, 0] / p["EA"]
        pos = [f[static3d.STATE_INDEX[k]] for k in ("x", "y", "z")]
        # products of a few O(1) sines and cosines: round-off ~1e-16, margin 100
        np.testing.assert_allclose(pos, stretch * C[0], rtol=0, atol=1e-14)
        rates = [f[static3d.STATE_INDEX[k]] for k in ("phi", "theta", "psi")]
        S = sum(dC[a] * rates[a] for a in range(3)) @ C.T          # C_s C^T, skew
        omega = [w[static3d.STATE_INDEX[k], 0] for k in ("Omega_zeta", "Omega_xi", "Omega_eta")]
        # sums of ~20 such products divided by cos(theta) >= 0.54: round-off ~1e-15
        np.testing.assert_allclose([S[1, 2], -S[0, 2], S[0, 1]], omega, rtol=0, atol=1e-13)
        np.testing.assert_allclose(S + S.T, 0.0, atol=1e-13)
        # analytic derivatives of C
        h = 1e-6
        for a in range(3):
            e = np.zeros(3)
            e[a] = h
            fd = (rotation(*(np.array(ang) + e)) - rotation(*(np.array(ang) - e))) / (2 * h)
            # central differences, h = 1e-6: truncation ~h^2 = 1e-12, round-off ~eps/h = 2e-10
            np.testing.assert_allclose(dC[a], fd, atol=1e-9)


def test_internal_force_convention_of_static2d():
    """F = T zeta + Q xi with zeta = (cos phi, sin phi), xi = (-sin phi, cos phi)
    satisfies F_s = (0, W) in the generated static2d: F(s) is the force of the part
    beyond s on [0, s], so F(L) is the applied end load (the dead-load conditions)."""
    rng = np.random.default_rng(5)
    p = B.params_2d(EA=30.0, W=0.7)
    w = rng.uniform(-1.0, 1.0, (static2d.N, 4))
    f = static2d.rhs(np.zeros(4), w, p)
    T, Q, Om, ph = w[0], w[1], w[2], w[3]
    Ts, Qs = f[0], f[1]
    zeta = np.array([np.cos(ph), np.sin(ph)])
    xi = np.array([-np.sin(ph), np.cos(ph)])
    Fs = Ts * zeta + T * Om * xi + Qs * xi - Q * Om * zeta        # zeta_s = Om xi, xi_s = -Om zeta
    # a handful of O(1) products: round-off ~1e-16
    np.testing.assert_allclose(Fs[0], 0.0, atol=1e-14)
    np.testing.assert_allclose(Fs[1], 0.7, atol=1e-14)


def test_end_load_conditions_and_their_jacobians():
    cell = cont.ParameterCell(3.0)
    rng = np.random.default_rng(1)
    for bc in (B.dead_load_tension(cell), B.dead_load_shear(cell), B.vertical_end_force(cell)):
        wa, wb = rng.uniform(-1, 1, static2d.N), rng.uniform(-1, 1, static2d.N)
        ga, gb = bc.jacobian(wa, wb)
        h = 1e-6
        fd = [(bc.residual(wa, wb + h * e) - bc.residual(wa, wb - h * e)) / (2 * h) for e in np.eye(static2d.N)]
        np.testing.assert_allclose(gb, fd, atol=1e-9)     # as for dC above (P = 3: x3)
        assert not np.any(ga)
    # on the straight column (phi = pi/2) all three say T = -P, Q = 0
    w = np.zeros(static2d.N)
    w[0], w[3] = -3.0, math.pi / 2
    for bc in (B.dead_load_tension(cell), B.dead_load_shear(cell), B.vertical_end_force(cell)):
        assert abs(bc.residual(w, w)) < 1e-15      # sin(pi/2) = 1 exactly, 3 cos(pi/2) = 1.8e-16
    p = R.params_3d()
    for bc in (R.body_moment_is_axial_torque(1, cell, p), R.spatial_force_y(cell), R.spatial_moment(0, p),
               R.spatial_moment(2, p)):
        wa, wb = rng.uniform(-1, 1, static3d.N), rng.uniform(-1, 1, static3d.N)
        ga, gb = bc.jacobian(wa, wb)
        h = 1e-6
        fda = [(bc.residual(wa + h * e, wb) - bc.residual(wa - h * e, wb)) / (2 * h) for e in np.eye(static3d.N)]
        fdb = [(bc.residual(wa, wb + h * e) - bc.residual(wa, wb - h * e)) / (2 * h) for e in np.eye(static3d.N)]
        np.testing.assert_allclose(ga, fda, atol=1e-9)    # central differences, as above
        np.testing.assert_allclose(gb, fdb, atol=1e-9)


# ------------------------------------------------------------------ critical loads

@pytest.mark.parametrize("support", ["pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned"])
def test_euler_critical_loads(support):
    c = B.euler_critical_load(support)
    assert c.reference == ref.critical_load_factor(support)
    assert c.rel_error <= 1e-6
    assert c.converged and c.lam_tol <= B.LOCATE_TOL * c.reference
    # found from P = 0 upwards: the first crossing is Euler's load, not a higher mode
    assert c.events[0].lam == c.value and len(c.events) == 1


@pytest.mark.parametrize("order,expected", [(4, 4), (6, 6), (8, 8)])
def test_critical_load_converges_at_the_scheme_order(order, expected):
    """Observed order from 4 and 8 intervals within 0.5 of the scheme's (measured 3.97,
    5.97, 7.98): the margins of the 1e-6 test above come from O(h^order)."""
    coarse = B.euler_critical_load("pinned-pinned", B.EA_STIFF, 4, order)
    fine = B.euler_critical_load("pinned-pinned", B.EA_STIFF, 8, order)
    observed = math.log2(abs(coarse.value - coarse.reference) / abs(fine.value - fine.reference))
    assert abs(observed - expected) < 0.5


def test_critical_load_does_not_depend_on_EA():
    """With EA = 100 EI/L^2 the critical load is still pi^2 (this model's moment balance
    has no stretch factor, module docstring), not the extensible elastica's
    P(1 - P/EA) = pi^2 value ~11 % higher; the column did shorten by P/EA."""
    c = B.euler_critical_load("pinned-pinned", B.EA_SOFT)
    assert c.rel_error <= 1e-6
    extensible = B.EA_SOFT / 2 * (1 - math.sqrt(1 - 4 * math.pi ** 2 / B.EA_SOFT))
    assert abs(c.value - extensible) > 0.1 * c.value
    setup = B.column_setup("pinned-pinned", B.EA_SOFT)
    y_top = setup.disc.unpack(c.events[0].U)[static2d.STATE_INDEX["y"], -1]
    assert abs(y_top - (1 - c.value / B.EA_SOFT)) < 1e-12      # straight column, strain P/EA ~ 0.1


def test_heavy_column_under_its_own_weight():
    c = B.heavy_column_critical_load()
    assert c.reference == pytest.approx(7.8373, abs=1e-4)   # the Bessel root, ~7.837 (REFERENCES.md)
    assert c.rel_error <= 1e-6 and c.converged


# ------------------------------------------------------------------ post-buckled shapes

@pytest.mark.parametrize("support", ref.ELASTICA_SUPPORTS)
def test_post_buckled_elastica(support):
    b = B.elastica_branch(support)
    assert [round(p["ratio"], 12) for p in b.points] == list(B.LOAD_RATIOS)
    for name in ("alpha", "deflection", "chord"):
        assert b.max_error(name) <= 1e-7, name
    alphas = [p["alpha"] for p in b.points]
    assert alphas == sorted(alphas) and alphas[0] > 0.2    # really on the buckled branch
    assert not [e for e in b.events if e.kind == "fold"]   # P rises monotonically along it


def test_post_buckled_errors_converge():
    """16 vs 8 intervals: the errors fall by more than 100 (order 8: 256), so at 16
    intervals they are discretisation-limited and far below 1e-7."""
    coarse, fine = B.elastica_branch("pinned-pinned", 8), B.elastica_branch("pinned-pinned")
    for name in ("alpha", "deflection", "chord"):
        assert coarse.max_error(name) > 100 * fine.max_error(name), name


def test_ends_meet_bifurcation_on_the_pinned_branch():
    """Past P/P_cr ~ 2.18 the pinned-pinned ends pass through each other; the roller's
    horizontal reaction has no lever arm there and det J changes sign.  Continuation
    detects it at the closed form 2E(k) = K(k)."""
    b = B.elastica_branch("pinned-pinned")
    bif = [e for e in b.events if e.kind == "bifurcation"]
    assert len(bif) == 1
    ratio = bif[0].lam / ref.critical_load_factor("pinned-pinned")
    assert abs(ratio / ref.ends_meet_load_ratio() - 1) <= 1e-7        # the registry case's tolerance
    # brentq solved 2E = K to 1e-15 in k; d(chord)/dk ~ 3: the closed form's chord is 0 to 1e-12
    assert abs(ref.elastica_from_load(ref.ends_meet_load_ratio()).chord_ratio) < 1e-12
    setup = B.column_setup("pinned-pinned")
    # the ends meet: y(L) is zero to the discretisation error (~1e-10) plus the location's
    # bracket (~2e-11 in P) times dy/dP (~0.04): 1e-8 leaves a margin of 100
    assert abs(setup.disc.unpack(bif[0].U)[static2d.STATE_INDEX["y"], -1]) < 1e-8


# ------------------------------------------------------------------ 3-D rods

def test_greenhill_thrust_and_torque():
    thrust = R.greenhill_thrust(math.pi)
    assert thrust.reference == pytest.approx(0.75 * math.pi ** 2, rel=1e-15)
    assert thrust.rel_error <= 1e-5 and thrust.converged
    for P, expected in ((0.0, 2 * math.pi), (-math.pi ** 2, 2 * math.sqrt(2) * math.pi)):   # M = 2 sqrt(pi^2 - P)
        torque = R.greenhill_torque(P)
        assert torque.reference == pytest.approx(expected, rel=1e-15)
        assert torque.rel_error <= 1e-5 and torque.converged


def test_greenhill_double_zero_is_invisible_to_the_determinant():
    """Why the Greenhill cases use test="eig": two eigenvalues reach 0 together (the
    rod is symmetric about its axis), so det(J) keeps its sign through P_cr."""
    setup = R.rod_setup(B.EI, B.EI, "P", math.pi)
    U0 = R.straight_rod(setup.disc, 0.0, math.pi, setup.params)
    res = cont.continue_natural(setup.system, U0, 0.0, 1.0, lam_bounds=(0.0, 1.2 * 0.75 * math.pi ** 2),
                                scale=setup.scale, tol=B.NEWTON_TOL, test="det")
    assert res.success and res.lam[-1] > 0.75 * math.pi ** 2 and not res.events


def test_anisotropic_rod_buckles_about_its_weak_axis_first():
    a = R.anisotropic_buckling(EI_xi=2.0, EI_eta=1.0)
    assert a.weak.reference == math.pi ** 2 and a.strong.reference == 2 * math.pi ** 2
    assert a.weak.rel_error <= 1e-6 and a.strong.rel_error <= 1e-6
    # weak axis eta: the mode deflects along xi = -e_x only; strong axis xi: along e_z only
    # the planes decouple exactly on the straight rod: the other plane's share of the null
    # vector is round-off over the location's residual singular value, ~1e-12 at most
    assert a.weak_out_of_plane < 1e-8 and a.strong_out_of_plane < 1e-8


# ------------------------------------------------------------------ registry

def test_cases_are_registered_and_pass():
    from verification import registry
    names = [c.name for c in registry.cases("limits.buckling.")]
    assert {"limits.buckling.euler", "limits.buckling.self_weight", "limits.buckling.greenhill",
            "limits.buckling.anisotropic", "limits.buckling.elastica.pinned-pinned",
            "limits.buckling.elastica.clamped-free", "limits.buckling.elastica.ends_meet",
            "limits.buckling.euler_extensible", "limits.buckling.anisotropic_modes"} <= set(names)
    for case in registry.cases("limits.buckling."):
        records = case.run()            # the computations are cached: cheap here
        assert records and all(r.passed for r in records), [(r.variant, r.metric, r.value) for r in records
                                                            if not r.passed]
