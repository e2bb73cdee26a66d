"""solvers.modes on the generated dynamic variants, against verification.references.dynamics.

The cases are built in verification.builders.pipes (unit pipe L = EI = m = 1; see its
docstring for the effective tension, the extensibility correction (1 + e0) and the
Coriolis parameter trick).

Tolerances (each also next to its assert):

* frequencies of strings and beams: 1e-10 relative.  The rectangular collocation
  is converged to round-off at n = 24 for the modes used (measured: ≤ 6e-12, the
  6th clamped–free mode; ≤ 6e-11 the 6th tensioned-beam mode), and the references
  are closed forms or brentq roots (1e-15).
* thresholds (Euler loads, divergence): located to xtol = 1e-10 by brentq on the
  smooth λ0² (:func:`solvers.modes.growth_function`); asserted to 1e-9 relative.
* flutter: the model against the exact method of Gregory & Paidoussis; the brief's
  bar is 0.5 %; what the numbers justify is much tighter: the model's only
  departure from the Paidoussis equation is the strain e0 = T0/EA ≤ 2e-10, the
  discretisation is converged to ~1e-11, the crossing is located to 1e-9 and the
  exact method to 1e-12 — measured ≤ 3.5e-10 — so 1e-7 is asserted.
* coalescence thresholds (Beck's column) are located by bisection on the verdict,
  whose growth threshold (GROWTH_RTOL |λ| ~ 1e-7) sits at u − u_cr ~ 1e-14: the
  bisection tolerance 1e-9 dominates; 1e-8 relative is asserted.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import optimize

import generated.dynamic2d as d2
import generated.dynamic3d as d3
import generated.static2d as s2
from solvers import modes as md
from solvers.problem import BoundaryCondition, Segment
from verification.builders import pipes as C
from verification.references import dynamics as R


# --------------------------------------------------------------------------- #
# building blocks                                                             #
# --------------------------------------------------------------------------- #
def test_chebyshev_differentiation_and_resampling_are_exact_on_polynomials():
    n = 9
    x = md.chebyshev_lobatto(n)
    w = md.barycentric_weights(n)
    D = md.differentiation_matrix(x, w)
    P = md.interpolation_matrix(x, w, md.chebyshev_gauss(n))
    p = np.polynomial.Polynomial([0.3, -1.0, 0.5, 2.0, 0.0, 0.0, 1.5, 0.0, 0.0, -0.7])  # degree 9
    y = md.chebyshev_gauss(n)
    # exact up to rounding of the O(n^2)-sized entries: 1e-12
    np.testing.assert_allclose(D @ p(x), p.deriv()(x), atol=1e-12)
    np.testing.assert_allclose(P @ p(x), p(y), atol=1e-13)
    np.testing.assert_allclose(md.interpolation_matrix(x, w, x[[0, 4]]), np.eye(n + 1)[[0, 4]])


def test_classify():
    assert md.classify(np.array([-1 + 2j, -1 - 2j, 1e-12 + 5j])).verdict == "stable"
    st = md.classify(np.array([-1 + 2j, 0.3 + 0j, -0.3 + 0j]))
    assert (st.verdict, st.critical) == ("divergence", 0.3)
    st = md.classify(np.array([0.2 + 7j, 0.2 - 7j, 0.1 + 0j]))
    assert st.verdict == "flutter" and st.growth == pytest.approx(0.2)
    assert not st.stable


def test_growth_function_divergence_is_lambda_squared():
    assert md.growth_function(np.array([2j, -2j, 5j]), "divergence") == pytest.approx(-4.0)
    assert md.growth_function(np.array([0.5, -0.5, 5j]), "divergence") == pytest.approx(0.25)
    assert md.growth_function(np.array([-1 + 3j, 0.5 + 9j]), "flutter", near=3j) == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="kind"):
        md.growth_function(np.array([1j]), "buckling")


def test_problem_validation():
    p = C.base_params(d2)
    w0 = C.straight_state(d2, 1.0, p)
    rows = md.support_rows(d2, "a", "pinned", w0(0.0)[:, 0], p, kinematic=True) + md.support_rows(d2, "b", "pinned")
    with pytest.raises(ValueError, match="expected 10"):
        md.LinearProblem(d2, [Segment(0, 1, p)], w0, rows[:-1])
    with pytest.raises(ValueError, match="not a dynamic variant"):
        md.LinearProblem(s2, [Segment(0, 1, p)], w0, rows)
    with pytest.raises(KeyError, match="EA"):
        md.LinearProblem(d2, [Segment(0, 1, {k: v for k, v in p.items() if k != "EA"})], w0, rows)
    with pytest.raises(ValueError, match="kinematic rows need"):
        md.support_rows(d2, "a", "pinned", kinematic=True)
    with pytest.raises(ValueError, match="fixed position"):
        md.support_rows(d2, "b", "free", w0(1.0)[:, 0], p, kinematic=True)
    with pytest.raises(ValueError, match="kind"):
        md.support_rows(d2, "a", "hinged")
    with pytest.raises(ValueError, match="end"):
        md.zero(d2, "c", "x")


def test_a_zero_length_segment_is_refused_not_divided_by():
    """Two joins at one point leave a segment of length 0: a ValueError naming it (no ZeroDivisionError
    from the 2/h of its Chebyshev block); a segment whose nodes round together is refused by discretize."""
    p = C.base_params(d2)
    w0 = C.straight_state(d2, 1.0, p)
    rows = md.support_rows(d2, "a", "pinned", w0(0.0)[:, 0], p, kinematic=True) + md.support_rows(d2, "b", "pinned")
    with pytest.raises(ValueError, match="sliver has length 0 .*needs s1 > s0"):
        md.LinearProblem(d2, [Segment(0.0, 0.5, p), Segment(0.5, 0.5, p, "sliver"), Segment(0.5, 1.0, p)], w0, rows)
    # 1e-15 m at s = 0.5 (~9 ulp): a valid segment whose 17 Lobatto nodes are not distinct doubles
    tiny = md.LinearProblem(d2, [Segment(0.0, 0.5, p), Segment(0.5, 0.5 + 1e-15, p, "sliver"),
                                 Segment(0.5 + 1e-15, 1.0, p)], w0, rows)
    with pytest.raises(ValueError, match="sliver .*too short for degree 16"):
        md.discretize(tiny, 16)


def test_linearise_by_finite_differences_matches_the_analytic_jacobian():
    P = 2.5
    iq, iphi = s2.STATE_INDEX["Q_xi"], s2.STATE_INDEX["phi"]

    def jac(wa, wb):
        gb = np.zeros(len(wa))
        gb[iq], gb[iphi] = 1.0, -P * math.cos(wb[iphi])
        return np.zeros(len(wa)), gb

    bc = BoundaryCondition(lambda wa, wb: wb[iq] - P * math.sin(wb[iphi]), jac, "dead load")
    wa = np.zeros(10)
    wb = np.zeros(10)
    wb[d2.STATE_INDEX["phi"]] = 0.4  # linearise about a tilted end
    fd = md.linearise(dataclasses.replace(bc, jacobian=None), d2, wa, wb, states=s2.STATES)
    an = md.linearise(bc, d2, wa, wb, states=s2.STATES)
    # central differences with h = 6e-6: truncation h^2/6 |f'''| ~ 1e-11, rounding eps/h ~ 4e-11
    np.testing.assert_allclose(fd.k_b, an.k_b, atol=1e-9)
    assert an.k_b[d2.STATE_INDEX["phi"]] == pytest.approx(-P * math.cos(0.4))
    assert not fd.k_a.any() and not fd.m_a.any() and "linearised" in fd.label


def test_static_to_dynamic_maps_states_by_name():
    sol = lambda s: np.vstack([np.full_like(s, 1.0 + k) for k in range(len(s2.STATES))])  # noqa: E731
    w0 = md.static_to_dynamic(s2, d2, sol)(np.array([0.0, 0.5]))
    assert w0.shape == (10, 2)
    for k, name in enumerate(s2.STATES):
        assert np.all(w0[d2.STATE_INDEX[name]] == 1.0 + k)
    for name in ("v_zeta", "v_xi", "omega_eta"):
        assert np.all(w0[d2.STATE_INDEX[name]] == 0.0)


# --------------------------------------------------------------------------- #
# frequencies                                                                 #
# --------------------------------------------------------------------------- #
def test_taut_string():
    rows = C.string_case()
    raw = [r for r in rows if "raw" in r.case]
    corrected = [r for r in rows if "corrected" in r.case]
    # with the bending and (1 + e0) corrections the model is the beam formula to round-off
    # (measured <= 5e-14; 1e-10 is the frequency tolerance of this file)
    assert max(r.rel_error for r in corrected) < 1e-10
    # the bare string formula is off by the bending correction x/2, x = EI k^2/T (n = 1..5:
    # 4.9e-6 .. 1.2e-4); the next term of sqrt(1 + x) is x^2/8, i.e. x/4 <= 6e-5 of it, and
    # the model's e0/2 = T/(2 EA) = 5e-9 is 1.0e-3 of it at n = 1: 2e-3 relative bounds both
    for j, r in enumerate(raw, start=1):
        bend = 1e-2 * (j * math.pi) ** 2 / (2 * 1e4)
        assert r.rel_error == pytest.approx(bend, rel=2e-3)


def test_tensioned_beam_with_the_models_extensibility():
    rows = C.tensioned_beam_case()
    assert max(r.rel_error for r in rows) < 1e-10  # measured 6e-11 for n = 6 at degree 24
    # without the (1 + e0) = 1 + 5e-5 the frequencies would be off by e0/2 = 2.5e-5: the
    # shift is -e0/2 up to 3e0^2/8 (4e-5 of it) and the discretisation (1e-10/2.5e-5 = 4e-6)
    w = np.array([r.computed for r in rows])
    bare = np.sqrt(R.tensioned_beam_frequencies(6, 1.0, 1.0, 50.0, 1.0))
    np.testing.assert_allclose(w / bare - 1, -0.5 * 50.0 / 1e6, rtol=1e-4)


def test_clamped_free_beam():
    assert max(r.rel_error for r in C.clamped_free_case()) < 1e-10  # measured 6e-12 (6th mode)


def test_dynamic3d_in_plane_out_of_plane_and_torsion():
    rows = C.out_of_plane_case()
    fams = {"in-plane", "out-of-plane", "torsion"}
    assert {f for f in fams if any(f in r.case.split(" n=")[0] for r in rows)} == fams
    assert max(r.rel_error for r in rows) < 1e-10


@pytest.mark.parametrize("module,angles", [(d2, {"phi": 0.7}), (d3, {"phi": 0.4, "theta": 0.3, "psi": 0.2})])
def test_inclined_pipe_has_the_frequencies_of_the_horizontal_one(module, angles):
    # frame invariance: every Euler angle active in 3-D, the kinematic rows use E0(theta0)
    p = C.base_params(module, EI_xi=2.0, GI_p=3.0, J_zeta=0.5) if module is d3 else C.base_params(module)
    k = 24 if module is d3 else 12
    flat = md.solve_modes(C.straight_problem(module, ("pinned", "pinned"), 20.0, p), n=20, k=k)
    tilt = md.solve_modes(C.straight_problem(module, ("pinned", "pinned"), 20.0, p, angles=angles), n=20, k=k)
    # the same discretisation in a rotated frame: round-off (measured 2e-13)
    np.testing.assert_allclose(tilt.natural_frequencies(), flat.natural_frequencies(), rtol=1e-10)


def test_mode_shapes_of_the_pinned_beam_are_sines():
    res = md.solve_modes(C.straight_problem(d2, ("pinned", "pinned"), 10.0, C.base_params(d2)), n=24, k=8)
    s = np.linspace(0.0, 1.0, 33)
    w = res.natural_frequencies()
    for j in range(3):
        idx = int(np.argmin(np.abs(res.eigenvalues - 1j * w[j])))
        dx, dy = res.displacement(idx, s)
        exact = np.sin((j + 1) * math.pi * s)
        sign = np.sign(np.sum(dy.real * exact))  # the sign of a mode is arbitrary
        # normalised to max |dr| = 1, real there; interpolated from converged nodal values
        np.testing.assert_allclose(dy * sign, exact, atol=1e-9)
        assert np.abs(dx).max() < 1e-9
        phi = res.mode(idx)(s)[d2.STATE_INDEX["phi"]]
        # phi1 = y1_s/(1 + e0): the slope, e0 = 1e-11; 1e-9 scaled by the slope amplitude j pi
        np.testing.assert_allclose(phi * sign, (j + 1) * math.pi * np.cos((j + 1) * math.pi * s),
                                   atol=1e-9 * (j + 1) * math.pi)
    assert res.periods[0] == pytest.approx(2 * math.pi / abs(res.eigenvalues[0].imag))


def test_shift_invert_and_dense_agree_and_complex_shift():
    prob = C.pipe_problem(5.0, 0.2, ("clamped", "free"))
    disc = md.discretize(prob, 16)
    si = md.solve_modes(disc, k=8)
    de = md.solve_modes(disc, k=8, method="dense")
    # the same pencil: the two solvers agree to round-off of its eigenvalues (measured 1e-13)
    np.testing.assert_allclose(si.eigenvalues, de.eigenvalues, rtol=1e-10)
    near = md.solve_modes(disc, k=2, sigma=50j)
    assert near.eigenvalues[0] == pytest.approx(de.eigenvalues[np.argmin(np.abs(de.eigenvalues - 50j))], rel=1e-10)
    with pytest.raises(ValueError, match="method"):
        md.solve_modes(disc, method="qr")


def test_split_into_segments_changes_nothing():
    p = C.base_params(d2)
    one = md.solve_modes(C.straight_problem(d2, ("clamped", "free"), 0.0, p), n=24, k=8)
    three = md.solve_modes(C.straight_problem(d2, ("clamped", "free"), 0.0, p, n_segments=3), n=16, k=8)
    # both converged to round-off for the 4 modes (n = 24 on one, 16 on each third)
    np.testing.assert_allclose(three.natural_frequencies(), one.natural_frequencies(), rtol=1e-10)


def stepped_beam_determinant(omega: float, a: float, EI1: float, EI2: float) -> float:
    """det of the 8 conditions on a pinned–pinned beam, EI1 on [0, a], EI2 on [a, 1], m = 1.

    η_i = A cos kx + B sin kx + C cosh kx + D sinh kx in local coordinates, k_i⁴ = ω²/EI_i;
    continuity of η, η', EI η'', EI η''' at the step.
    """
    def basis(k, x):  # rows: derivative orders 0..3, columns A, B, C, D
        c, s_, ch, sh = math.cos(k * x), math.sin(k * x), math.cosh(k * x), math.sinh(k * x)
        return np.array([[c, s_, ch, sh], [-k * s_, k * c, k * sh, k * ch],
                         [-k * k * c, -k * k * s_, k * k * ch, k * k * sh],
                         [k ** 3 * s_, -k ** 3 * c, k ** 3 * sh, k ** 3 * ch]])
    k1, k2 = (omega ** 2 / EI1) ** 0.25, (omega ** 2 / EI2) ** 0.25
    rig = np.array([1.0, 1.0, EI1, EI1]), np.array([1.0, 1.0, EI2, EI2])
    Mx = np.zeros((8, 8))
    Mx[0:2, 0:4] = basis(k1, 0.0)[[0, 2]]
    Mx[2:6, 0:4] = rig[0][:, None] * basis(k1, a)
    Mx[2:6, 4:8] = -rig[1][:, None] * basis(k2, 0.0)
    Mx[6:8, 4:8] = basis(k2, 1.0 - a)[[0, 2]]
    return float(np.linalg.det(Mx))


def test_stepped_beam_joins_keep_the_moment_continuous():
    a, EI1, EI2 = 0.4, 1.0, 4.0
    grid = np.linspace(1.0, 300.0, 3000)  # spacing 0.1, far below the gaps (> 40)
    det = [stepped_beam_determinant(w, a, EI1, EI2) for w in grid]
    exact = [optimize.brentq(stepped_beam_determinant, grid[i], grid[i + 1], args=(a, EI1, EI2), xtol=1e-13)
             for i in range(len(grid) - 1) if det[i] * det[i + 1] < 0][:4]
    p1, p2 = C.base_params(d2, EI_eta=EI1), C.base_params(d2, EI_eta=EI2)
    w0 = C.straight_state(d2, 0.0, p1)
    rows = md.support_rows(d2, "a", "pinned", w0(0.0)[:, 0], p1, kinematic=True) + md.support_rows(d2, "b", "pinned")
    segs = [Segment(0.0, a, p1), Segment(a, 1.0, p2)]
    w = md.solve_modes(md.LinearProblem(d2, segs, w0, rows), n=24, k=10).natural_frequencies()[:4]
    np.testing.assert_allclose(w, exact, rtol=1e-10)  # each segment smooth: spectral; measured 1e-13
    wrong = md.solve_modes(md.LinearProblem(d2, segs, w0, rows, moment_continuity=False), n=24, k=10)
    assert np.abs(wrong.natural_frequencies()[:4] / exact - 1).max() > 1e-2  # Omega continuous is wrong


def test_eigenvalues_converge_exponentially():
    study = C.convergence_study(degrees=(8, 10, 12, 14, 16))
    errs = np.array([e for _, e in study])  # (degrees, modes)
    rate = -np.diff(np.log10(errs[:4, 0])) / 2.0  # digits gained per unit of n, lowest eigenvalue
    print("observed decay of the lowest eigenvalue's error, digits per +1 in n:", np.round(rate, 2))
    # exponential: every +2 in n gains at least one digit for each mode until the floor
    # (the model's e0 = u^2/EA = 2.5e-11 and round-off: ~1e-11), i.e. a ratio < 0.1
    for m in range(errs.shape[1]):
        for e0, e1 in zip(errs[:-1, m], errs[1:, m]):
            if e1 > 1e-10:
                assert e1 < 0.1 * e0
    assert errs[-1, :3].max() < 1e-10 and errs[-1, 3] < 1e-7


# --------------------------------------------------------------------------- #
# static instability                                                          #
# --------------------------------------------------------------------------- #
def test_euler_loads_as_zero_frequency():
    for r in C.euler_cases():
        assert r.rel_error < 1e-9, r


def test_follower_load_flutters_at_becks_load():
    r = C.beck_case()
    assert r.rel_error < 1e-8, r
    # ... and the same column under a dead load does not flutter there: it buckled at pi^2/4
    res = md.solve_modes(C.euler_problem(0.9 * r.reference, "clamped-free", load="follower"), n=24, k=8)
    assert res.stability.stable
    res = md.solve_modes(C.euler_problem(1.1 * r.reference, "clamped-free", load="follower"), n=24, k=8)
    assert res.stability.verdict == "flutter"
    res = md.solve_modes(C.euler_problem(1.1 * math.pi ** 2 / 4, "clamped-free"), n=24, k=8)
    assert res.stability.verdict == "divergence"


def test_supported_pipe_divergence():
    rows = C.pipe_divergence_cases()
    # brief: to 1e-6; brentq to 1e-10 on a discretisation converged to ~1e-12 justifies 1e-9
    for r in rows:
        assert r.rel_error < 1e-9, r
    names = " ".join(r.case for r in rows)
    assert "no Coriolis" in names and "J_i" in names


@pytest.mark.parametrize("supports", [("pinned", "pinned"), ("clamped", "clamped")])
def test_without_the_centrifugal_term_supported_pipes_do_not_diverge(supports):
    for u in (2.0, 4.0, 7.0, 9.0):  # beyond 2 pi
        res = md.solve_modes(C.pipe_problem(u, 0.3, supports, centrifugal=False), n=24, k=8)
        # gyroscopic with positive stiffness: neutral, eigenvalues on the imaginary axis to
        # rounding (GROWTH_RTOL = 1e-8, measured <= 2e-11)
        assert res.stability.stable
        assert np.abs(res.eigenvalues.real).max() < md.GROWTH_RTOL * np.abs(res.eigenvalues).max()


def test_trace_and_find_thresholds_for_divergence():
    at = lambda u: C.pipe_problem(u, 0.2, ("pinned", "pinned"))  # noqa: E731
    tr = md.trace(at, np.arange(2.5, 3.6, 0.25), n=20, k=6)
    assert tr.verdicts[:3] == ("stable",) * 3 and tr.verdicts[-1] == "divergence"
    assert tr.eigenvalues.shape == (5, 6)
    found = md.find_thresholds(tr, at, kind="divergence", n=20, k=6)
    # brentq to xtol 1e-10 (default) on a discretisation converged to ~1e-12
    assert len(found) == 1 and found[0].value == pytest.approx(math.pi, rel=1e-9)
    assert found[0].method == "brentq"
    g = tr.growth("divergence")
    assert g[0] < 0 < g[-1]


def test_vary_parameter():
    prob = C.straight_problem(d2, ("pinned", "pinned"), 0.0, C.base_params(d2))
    tr = md.trace(md.vary_parameter(prob, "EI_eta"), [1.0, 4.0], n=16, k=2)
    w = np.abs(tr.eigenvalues[:, 0].imag)
    assert w[1] / w[0] == pytest.approx(2.0, rel=1e-10)  # omega ~ sqrt(EI) exactly (T = 0): round-off


# --------------------------------------------------------------------------- #
# the cantilever conveying fluid                                              #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("beta", list(C.FLUTTER_U_MAX))
def test_cantilever_flutter_against_gregory_paidoussis(beta):
    comps, grid = C.cantilever_flutter_model(beta)
    assert comps, "no crossing"
    for c in comps:
        assert c.rel_error < 0.005       # the brief's bar
        assert c.rel_error < 1e-7, c     # what the numbers justify (module docstring)
        assert c.omega_model == pytest.approx(c.omega_reference, rel=1e-7)
    assert all(model == reference for _, model, reference in grid), grid
    if beta == 0.65:  # an S-shaped part: loss, regain and loss of stability
        assert [c.destabilising for c in comps] == [True, False, True]


def test_s_shape_by_a_trace_of_the_model():
    at = lambda u: C.pipe_problem(u, 0.65, ("clamped", "free"))  # noqa: E731
    tr = md.trace(at, np.arange(10.2, 12.45, 0.1), n=C.N_FLUTTER, k=C.K_CASES)
    found = md.find_thresholds(tr, at, kind="flutter", xtol=1e-9, n=C.N_FLUTTER, k=C.K_CASES)
    ref = [c.u for c in C.reference_crossings(0.65, C.FLUTTER_U_MAX[0.65])]
    # the trace step 0.1 is below the loop width 0.133; the thresholds as in the table (1e-7)
    np.testing.assert_allclose([t.value for t in found], ref, rtol=1e-7)
    assert [t.method for t in found] == ["brentq"] * 3


def test_cantilever_ablations():
    abl = C.cantilever_ablations()
    # T(L) = 0 (no centrifugal term): Coriolis alone damps every mode (least damped:
    # Re lambda = -0.74 at u = 10); -0.1 only says "clearly negative"
    assert all(g < -0.1 for g in abl["T(L)=0"].values())
    # no Coriolis: Beck's follower column, whatever beta (bisection to 1e-9, module docstring)
    u_nc, u_beck = abl["no Coriolis"]
    assert u_nc == pytest.approx(u_beck, rel=1e-8)
    # with every term: u_cr(0.2) = 5.59 > Beck's 4.48 (Coriolis stabilises at beta = 0.2)
    assert C.reference_crossings(0.2, C.FLUTTER_U_MAX[0.2])[0].u > u_beck + 1.0


def test_wrong_free_end_tension_loses_the_flutter():
    # T0 = -rho c^2 A (right) flutters at u = 6; T0 = 0 (T(L) = 0, wrong) does not
    right = md.solve_modes(C.pipe_problem(6.0, 0.2, ("clamped", "free")), n=24, k=16)
    wrong = md.solve_modes(C.pipe_problem(6.0, 0.2, ("clamped", "free"), centrifugal=False), n=24, k=16)
    assert right.stability.verdict == "flutter" and wrong.stability.stable


def test_fluid_rotary_inertia_lowers_the_divergence_speed():
    j = 0.01
    u_ji = md.threshold(lambda u: C.pipe_problem(u, 0.2, ("pinned", "pinned"), ji_ratio=j), 2.7, 3.1,
                        kind="divergence", n=24, k=8).value
    assert u_ji == pytest.approx(R.pinned_pipe_divergence_with_ji(j), rel=1e-9)  # brentq xtol 1e-10
    assert u_ji < math.pi * (1 - 0.04)  # pi/sqrt(1 + pi^2/100): 4.6 % lower
