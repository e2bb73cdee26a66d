"""solvers.continuation on small algebraic systems with known branches.

Each system f(z, lam) is embedded in R^4 by a fixed orthogonal change of variables
U = R z, F(U, lam) = R f(R^T U, lam) (``_embed``), so that the Jacobian is
dense, the LU pivots and permutations are non-trivial, and the det sign has to come
from the factors rather than from a diagonal.  The branches are known in closed form.

Tolerances: Newton is run to tol = 1e-12 (max step in scaled variables); the
corrected points are then exact to ~1e-14 (quadratic convergence from a 1e-12
step), so the branch checks use 1e-10, leaving a margin of 100 for the conditioning
of the 4x4 mixing.  Events are requested to lam_tol = 1e-10 and checked against the
exact lam with that tolerance (plus 1e-13 of rounding).
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from solvers import continuation as C

_R = np.linalg.qr(np.random.default_rng(7).standard_normal((4, 4)))[0]
_C = np.array([0.0, 0.8, -0.5, 0.3])   # how the passive unknowns z1..z3 follow lam


def _embed(f, jf, df):
    """System on U = R z from f(z, lam) (4,), jf (4, 4), df (4,) = df/dlam."""
    return C.System(
        residual=lambda U, lam: _R @ f(_R.T @ U, lam),
        jacobian=lambda U, lam: sps.csc_matrix(_R @ jf(_R.T @ U, lam) @ _R.T),
        d_lambda=lambda U, lam: _R @ df(_R.T @ U, lam),
        observables=lambda U, lam: {"z0": (_R.T @ U)[0]},
    )


def _passive(z, lam):
    """z_i + 0.1 z_i^2 - c_i lam for i = 1..3: regular, nonlinear, independent of z0."""
    return z[1:] + 0.1 * z[1:] ** 2 - _C[1:] * lam


def _passive_exact(lam):
    """The root of _passive near 0 (quadratic formula), shape (3,)."""
    return (-1 + np.sqrt(1 + 0.4 * _C[1:] * lam)) / 0.2


def _system(first, d_first_dz0, d_first_dz1, d_first_dlam):
    """f0 = first(z, lam), f1..3 = _passive."""
    def f(z, lam):
        return np.concatenate([[first(z, lam)], _passive(z, lam)])

    def jf(z, lam):
        J = np.zeros((4, 4))
        J[0, 0], J[0, 1] = d_first_dz0(z, lam), d_first_dz1(z, lam)
        J[1:, 1:] = np.diag(1 + 0.2 * z[1:])
        return J

    def df(z, lam):
        return np.concatenate([[d_first_dlam(z, lam)], -_C[1:]])
    return _embed(f, jf, df)


def _z(U):
    return _R.T @ U


def _start(z0, lam):
    return _R @ np.concatenate([[z0], _passive_exact(lam)])


# ------------------------------------------------------------------ linear algebra

@pytest.mark.parametrize("seed", range(6))
def test_lu_det_sign_matches_dense_determinant(seed):
    """sign(det) from splu's U diagonal and the parities of perm_r, perm_c.  The matrices
    are sparse with a zero diagonal pattern, so that SuperLU must pivot."""
    rng = np.random.default_rng(seed)
    n = 30
    A = sps.random(n, n, density=0.15, random_state=rng, format="csc")
    A = A + sps.csc_matrix(np.eye(n)[rng.permutation(n)] * rng.uniform(1, 2, n))  # nonsingular, permuted
    sign, logdet = C.lu_det_sign(spla.splu(A.tocsc()))
    ref_sign, ref_logdet = np.linalg.slogdet(A.toarray())
    assert sign == ref_sign
    assert logdet == pytest.approx(ref_logdet, rel=1e-10, abs=1e-10)   # rounding only


def test_permutation_parity():
    assert C.permutation_parity(np.arange(5)) == 1
    assert C.permutation_parity(np.array([1, 0, 2, 3])) == -1
    assert C.permutation_parity(np.array([1, 2, 0])) == 1       # a 3-cycle is even
    assert C.permutation_parity(np.array([3, 0, 1, 2])) == -1   # a 4-cycle is odd


# ------------------------------------------------------------------ fold

def _fold_system():
    """lam = -(z0^2 + z0^3/2): folds at z0 = 0 (lam = 0, a maximum) and z0 = -4/3
    (lam = -16/27, a minimum)."""
    return _system(lambda z, lam: z[0] ** 2 + 0.5 * z[0] ** 3 + lam,
                   lambda z, lam: 2 * z[0] + 1.5 * z[0] ** 2,
                   lambda z, lam: 0.0,
                   lambda z, lam: 1.0)


def test_pseudo_arclength_passes_two_folds():
    sys_ = _fold_system()
    lam0 = -(1.0 + 0.5)                       # z0 = 1
    res = C.continue_arclength(sys_, _start(1.0, lam0), lam0, 0.05, direction=+1, lam_bounds=(-3.0, 0.5),
                               max_steps=400, tol=1e-12, lam_tol=1e-10)
    assert res.success, res.message
    folds = res.events_of("fold")
    assert [round(e.lam, 6) for e in folds] == [0.0, round(-16 / 27, 6)]
    for e, lam_exact, z0_exact in zip(folds, (0.0, -16 / 27), (0.0, -4 / 3)):
        assert e.converged and e.lam_tol <= 1e-10
        assert abs(e.lam - lam_exact) <= 1e-10 + 1e-13
        # lam is stationary at a fold, so z0 is known only to ~sqrt(lam error / curvature):
        # the bracket in s is < 1e-5 when the lam bracket is < 1e-10 (curvature ~ 1).
        assert abs(_z(e.U)[0] - z0_exact) < 1e-4
    assert not res.events_of("bifurcation")   # det(A) keeps its sign through folds
    # every point is on the branch lam = -(z0^2 + z0^3/2), passive unknowns on their curve
    for p in res.points:
        z = _z(p.U)
        assert abs(p.lam + z[0] ** 2 + 0.5 * z[0] ** 3) < 1e-10
        assert np.allclose(z[1:], _passive_exact(p.lam), atol=1e-10)
    # it went round both folds: z0 ends below -4/3 and lam rose again
    assert _z(res.points[-1].U)[0] < -4 / 3 and res.lam[-1] > -16 / 27


def test_natural_parameter_continuation_stops_at_a_fold():
    """Natural continuation cannot pass the fold at lam = 0: the corrector fails and
    the step shrinks to dlam_min (STEP_TOO_SMALL), with the last point just before lam = 0."""
    sys_ = _fold_system()
    res = C.continue_natural(sys_, _start(1.0, -1.5), -1.5, 0.1, lam_bounds=(-3.0, 0.5), tol=1e-12,
                             dlam_min=1e-6, max_steps=500)
    assert res.status == C.ContinuationStatus.STEP_TOO_SMALL and not res.success
    assert -1e-2 < res.lam[-1] < 0.0


# ------------------------------------------------------------------ pitchfork

def _pitchfork():
    """f0 = (lam + z1) z0 - z0^3: trivial branch z0 = 0, bifurcation where
    lam + z1(lam) = 0, i.e. lam = 0; nontrivial branch z0^2 = lam + z1(lam)."""
    return _system(lambda z, lam: (lam + z[1]) * z[0] - z[0] ** 3,
                   lambda z, lam: lam + z[1] - 3 * z[0] ** 2,
                   lambda z, lam: z[0],
                   lambda z, lam: z[0])


@pytest.mark.parametrize("method", ["arclength", "natural"])
def test_pitchfork_detected_at_zero(method):
    sys_ = _pitchfork()
    lam0 = -1.0
    if method == "arclength":
        res = C.continue_arclength(sys_, _start(0.0, lam0), lam0, 0.07, lam_bounds=(-2, 1), tol=1e-12,
                                   lam_tol=1e-10)
    else:
        res = C.continue_natural(sys_, _start(0.0, lam0), lam0, 0.07, lam_bounds=(-2, 1), tol=1e-12,
                                 lam_tol=1e-10)
    assert res.success, res.message
    bif = res.events_of("bifurcation")
    assert len(bif) == 1 and not res.events_of("fold")
    assert bif[0].converged and abs(bif[0].lam) <= 1e-10 + 1e-13
    assert abs(_z(bif[0].U)[0]) < 1e-12          # on the trivial branch


def test_pitchfork_branch_switching_both_halves():
    sys_ = _pitchfork()
    res = C.continue_arclength(sys_, _start(0.0, -1.0), -1.0, 0.07, lam_bounds=(-2, 1), tol=1e-12, lam_tol=1e-10)
    ev = res.events_of("bifurcation")[0]
    signs = []
    for direction in (+1, -1):
        U, lam, t = C.switch_branch(sys_, ev, 0.05, direction=direction, tol=1e-12)
        new = C.continue_arclength(sys_, U, lam, 0.05, tangent0=t, corrected=True, lam_bounds=(-2, 1.0),
                                   tol=1e-12)
        assert new.success, new.message
        z0, lam_ = new.observable("z0"), new.lam
        assert np.all(np.abs(z0) > 1e-3)                        # off the trivial branch
        assert len(set(np.sign(z0))) == 1                       # one half of the pitchfork
        z1 = np.array([_passive_exact(l)[0] for l in lam_])
        assert np.max(np.abs(z0 ** 2 - (lam_ + z1))) < 1e-10    # the nontrivial branch, exactly
        assert lam_[-1] > 1.0                                   # followed to the bound (supercritical)
        signs.append(np.sign(z0[0]))
    assert signs[0] == -signs[1]                                # the two directions: the two halves


# ------------------------------------------------------------------ transcritical

def _transcritical():
    """f0 = (lam + z1) z0 - z0^2: branches z0 = 0 and z0 = lam + z1(lam), crossing at lam = 0."""
    return _system(lambda z, lam: (lam + z[1]) * z[0] - z[0] ** 2,
                   lambda z, lam: lam + z[1] - 2 * z[0],
                   lambda z, lam: z[0],
                   lambda z, lam: z[0])


def test_transcritical_detected_and_switched():
    sys_ = _transcritical()
    res = C.continue_arclength(sys_, _start(0.0, -1.0), -1.0, 0.07, lam_bounds=(-2, 1), tol=1e-12, lam_tol=1e-10)
    bif = res.events_of("bifurcation")
    assert len(bif) == 1 and abs(bif[0].lam) <= 1e-10 + 1e-13
    for direction in (+1, -1):
        U, lam, t = C.switch_branch(sys_, bif[0], 0.05, direction=direction, tol=1e-12)
        new = C.continue_arclength(sys_, U, lam, 0.05, tangent0=t, corrected=True, lam_bounds=(-1, 1),
                                   tol=1e-12)
        assert new.success
        z0, lam_ = new.observable("z0"), new.lam
        z1 = np.array([_passive_exact(l)[0] for l in lam_])
        assert np.max(np.abs(z0 - (lam_ + z1))) < 1e-10      # on the other branch
        assert np.min(np.abs(z0)) > 1e-3                     # and not back on z0 = 0
        # it moves away from the bifurcation: lam keeps the sign of the first step
        assert np.all(np.sign(lam_[1:]) == np.sign(lam))
        # crossing the other branch's own bifurcation (the same point) is not possible: no events
        assert not new.events


# ------------------------------------------------------------------ confirmation

def _imperfect_pitchfork(eps):
    """f0 = (lam + z1) z0 - z0^3 + eps: for eps > 0 the trivial branch no longer meets the
    nontrivial one.  The branch from lam < 0 turns smoothly onto z0 = +sqrt(lam); the branch
    beyond (z0 ~ -eps/lam) folds back at lam ~ 3 (eps/2)^(2/3) onto z0 = -sqrt(lam)."""
    return _system(lambda z, lam: (lam + z[1]) * z[0] - z[0] ** 3 + eps,
                   lambda z, lam: lam + z[1] - 3 * z[0] ** 2,
                   lambda z, lam: z[0],
                   lambda z, lam: z[0])


def test_a_step_across_an_imperfect_pitchfork_is_an_unconfirmed_sign_change():
    """Steps of 0.2 jump the 2e-4 gap of the imperfect pitchfork (eps = 1e-6): the point after
    lam = 0 is on the other branch (z0 ~ -eps/lam), det(A) has the other sign, but no zero of
    it lies between the two points on either branch.  Reported as an unconfirmed sign change,
    with the reason, never as a bifurcation; the perfect pitchfork (eps = 0), stepped the same
    way, gives a confirmed bifurcation."""
    kwargs = dict(lam_bounds=(-2, 1), tol=1e-12, lam_tol=1e-10, ds_max=0.2)
    jumped = C.continue_arclength(_imperfect_pitchfork(1e-6), _start(0.0, -1.0), -1.0, 0.2, **kwargs)
    assert jumped.success
    assert abs(jumped.observable("z0")[-1]) < 1e-5          # it did land on the branch beyond
    assert not jumped.events_of("bifurcation")
    [ev] = jumped.events_of("unconfirmed sign change")
    assert ev.kind == C.UNCONFIRMED and ev.reason and abs(ev.lam) < 1e-2
    perfect = C.continue_arclength(_imperfect_pitchfork(0.0), _start(0.0, -1.0), -1.0, 0.2, **kwargs)
    [bif] = perfect.events_of(C.BIFURCATION)
    assert not perfect.events_of(C.UNCONFIRMED) and bif.converged and abs(bif.lam) <= 1e-10 + 1e-13
    assert max(bif.zero_ratio, bif.null_ratio, bif.second_ratio) <= C.ZERO_FRACTION and bif.reason == ""


def test_a_singular_bordered_matrix_at_a_fold_is_not_a_bifurcation():
    """At the fold z0 = 0, lam = 0 of lam = -(z0^2 + z0^3/2), bordered by the lam direction (a
    hyperplane lam = const, tangent to the branch there), A is singular -- what a step that
    jumped onto another branch near its fold would show.  The null vector is the branch's own
    tangent; bordered by it, the matrix is regular: no second direction, no bifurcation.  The
    pitchfork's located point passes the same checks."""
    sys_ = _fold_system()
    metric = C.Metric.make(4)
    border = np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    at_fold = C.Event(C.BIFURCATION, 0.0, _start(0.0, 0.0), 0.0, 0.0, 0, border, True, 0, zero_ratio=0.0)
    pa = C.BranchPoint(-0.0105, _start(0.1, -0.0105), tangent=border)
    ev = C.confirm_bifurcation(at_fold, sys_, metric, pa, natural=False)
    assert ev.kind == C.UNCONFIRMED and "no second direction" in ev.reason
    assert ev.null_ratio < 1e-12 < C.ZERO_FRACTION < ev.second_ratio       # singular, but one direction only
    res = C.continue_arclength(_pitchfork(), _start(0.0, -1.0), -1.0, 0.07, lam_bounds=(-2, 1), tol=1e-12,
                               lam_tol=1e-10)
    [bif] = res.events_of(C.BIFURCATION)
    pa = res.points[bif.index]
    again = C.confirm_bifurcation(bif, _pitchfork(), C.Metric.make(4), pa, natural=False)
    assert again.kind == C.BIFURCATION and again.second_ratio <= C.ZERO_FRACTION


# ------------------------------------------------------------------ bookkeeping

def test_targets_callback_and_adaptive_step():
    sys_ = _pitchfork()
    seen = []
    res = C.continue_arclength(sys_, _start(0.0, -1.0), -1.0, 0.01, lam_bounds=(-2, 0.5), tol=1e-12,
                               lam_targets=(-0.25, 0.25), callback=lambda p: seen.append(p.lam))
    assert seen == list(res.lam)
    assert [p.lam for p in res.targets] == [-0.25, 0.25]
    for p in res.targets:
        assert np.allclose(_z(p.U)[1:], _passive_exact(p.lam), atol=1e-10)
    steps = np.diff(res.s)
    assert steps.max() > 4 * steps.min()       # the step grew where Newton converged fast
    stop = C.continue_arclength(sys_, _start(0.0, -1.0), -1.0, 0.01, callback=lambda p: p.lam > -0.9)
    assert stop.status == C.ContinuationStatus.STOPPED_BY_CALLBACK and stop.success and -0.9 < stop.lam[-1] < -0.85


def test_bad_start_reports_start_not_converged():
    """x^2 + lam = 0 has no real solution at lam = 1: Newton fails, START_NOT_CONVERGED."""
    sys_ = C.System(lambda U, lam: np.array([U[0] ** 2 + lam]),
                    lambda U, lam: sps.csc_matrix([[2 * U[0]]]), lambda U, lam: np.array([1.0]))
    res = C.continue_arclength(sys_, np.array([1.0]), 1.0, 0.1, tol=1e-12)
    assert res.status == C.ContinuationStatus.START_NOT_CONVERGED and not res.success and not res.points


# ------------------------------------------------------------------ the eigenvalue test

_NPASSIVE = 98          # n = 100 > 60: nearest_eigenvalue uses ARPACK shift-invert
_CP = np.linspace(-0.5, 0.5, _NPASSIVE)


def _rotating_system(beta):
    """Two active unknowns z = (z0, z1) with f = (lam I + beta(lam, r2) Rot) z - r2 z,
    Rot the quarter turn, r2 = |z|^2; 98 passive unknowns 3 (y + 0.1 y^2) = c lam (their
    eigenvalues ~3 stay farther from 0 than the pair).  On z = 0, J's active
    eigenvalues are lam +- i beta(lam, 0): a pair."""
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])

    def split(U):
        return U[:2], U[2:]

    def residual(U, lam):
        z, y = split(U)
        r2 = z @ z
        return np.concatenate([(lam * np.eye(2) + beta(lam, r2) * rot) @ z - r2 * z,
                               3 * (y + 0.1 * y ** 2) - _CP * lam])

    def jacobian(U, lam):
        z, y = split(U)
        r2 = z @ z
        h = 1e-7   # d beta / d r2 by differences: only used off z = 0
        dbeta = (beta(lam, r2 + h) - beta(lam, r2 - h)) / (2 * h)
        A = lam * np.eye(2) + beta(lam, r2) * rot - r2 * np.eye(2) \
            + np.outer(dbeta * (rot @ z) - z, 2 * z)
        return sps.block_diag([sps.csc_matrix(A), sps.diags(3 * (1 + 0.2 * y))], format="csc")

    def d_lambda(U, lam):
        z, y = split(U)
        h = 1e-7
        dbeta = (beta(lam + h, z @ z) - beta(lam - h, z @ z)) / (2 * h)
        return np.concatenate([z + dbeta * (rot @ z), -_CP])
    return C.System(residual, jacobian, d_lambda)


def _rotating_start(lam):
    return np.concatenate([[0.0, 0.0], (-1 + np.sqrt(1 + 0.4 * _CP * lam / 3)) / 0.2])


def test_eigenvalue_test_finds_a_pair_through_zero_that_det_misses():
    """beta = lam - r2: the pair lam (1 +- i) passes through 0 at lam = 0 (and the
    branch r2 = lam leaves there).  det(J) = 2 lam^2 (passive factor > 0) never changes
    sign; the real part of the nearest eigenvalue does, and the eigenvalue vanishes."""
    sys_ = _rotating_system(lambda lam, r2: lam - r2)
    det_run = C.continue_natural(sys_, _rotating_start(-1.0), -1.0, 0.15, lam_bounds=(-1.0, 1.0), tol=1e-12)
    assert det_run.success and det_run.lam[-1] == 1.0 and not det_run.events
    eig_run = C.continue_natural(sys_, _rotating_start(-1.0), -1.0, 0.15, lam_bounds=(-1.0, 1.0), tol=1e-12,
                                 test="eig", lam_tol=1e-10)
    assert len(eig_run.events) == 1
    ev = eig_run.events[0]
    assert ev.converged and abs(ev.lam) <= 1e-10 + 1e-13
    mu = C.nearest_eigenvalue(sys_.jacobian(ev.U, ev.lam))
    assert abs(mu) < 1e-9                              # |mu| = sqrt(2) |lam|: a genuine zero of J
    stop = C.continue_natural(sys_, _rotating_start(-1.0), -1.0, 0.15, lam_bounds=(-1.0, 1.0), tol=1e-12,
                              test="eig", max_bifurcations=1)
    assert stop.status == C.ContinuationStatus.BIFURCATIONS_LOCATED and stop.success and stop.lam[-1] < 1.0


def test_eigenvalue_test_ignores_a_pair_crossing_the_imaginary_axis():
    """beta = 1: the pair lam +- i crosses the imaginary axis at lam = 0 but J stays
    regular (|mu| >= 1): no bifurcation may be reported."""
    sys_ = _rotating_system(lambda lam, r2: 1.0 + 0.0 * r2)
    res = C.continue_natural(sys_, _rotating_start(-1.0), -1.0, 0.15, lam_bounds=(-1.0, 1.0), tol=1e-12,
                             test="eig")
    assert res.success and res.lam[-1] == 1.0
    signs = np.sign([p.eig_real for p in res.points])
    assert signs[0] < 0 < signs[-1]                  # the real part did change sign
    assert not res.events


def test_nearest_eigenvalue_dense_and_arpack_agree():
    rng = np.random.default_rng(2)
    A = sps.random(80, 80, density=0.1, random_state=rng, format="csc") + sps.diags(rng.uniform(0.5, 2, 80))
    dense = np.linalg.eigvals(A.toarray())
    mu = dense[np.argmin(np.abs(dense))]
    mu = mu if mu.imag >= 0 else mu.conjugate()
    assert abs(C.nearest_eigenvalue(A) - mu) < 1e-10 * abs(mu)   # ARPACK tol 1e-12


# ----------------------------------------------------------------------------- natural steps past a fold

def _s_curve():
    """z0^3 - z0 + lam = 0, an S-curve: the upper branch (z0 > 1/sqrt 3) has a fold at
    lam* = 2/(3 sqrt 3), z0 = 1/sqrt 3; past it only the lower branch (z0 < -1/sqrt 3) exists."""
    def f(z, lam):
        return np.concatenate([[z[0] ** 3 - z[0] + lam], _passive(z, lam)])

    def jf(z, lam):
        return np.diag(np.concatenate([[3 * z[0] ** 2 - 1], 1 + 0.2 * z[1:]]))

    def df(z, lam):
        return np.concatenate([[1.0], -_C[1:]])
    return _embed(f, jf, df)


def _upper_start(lam):
    roots = np.roots([1.0, 0.0, -1.0, lam])
    z0 = roots[np.abs(roots.imag) < 1e-9].real.max()
    return _R @ np.array([z0, *[np.roots([0.1, 1.0, -c * lam]).real.max() for c in _C[1:]]])


@pytest.mark.parametrize("lam0, dlam", [(-0.5, 0.3), (0.3, 0.1), (0.3, 0.2)])
def test_natural_continuation_stops_at_a_fold_instead_of_jumping_branches(lam0, dlam):
    fold = 2.0 / (3.0 * np.sqrt(3.0))
    kwargs = dict(lam_bounds=(-1.0, 1.0), tol=1e-12, predictor="secant", detect=False)
    jumped = C.continue_natural(_s_curve(), _upper_start(lam0), lam0, dlam, **kwargs)
    # without the checks Newton lands on the lower branch past the fold and goes on, silently
    assert jumped.status == C.ContinuationStatus.BOUND_REACHED
    assert jumped.observable("z0")[0] > 0.5 and jumped.observable("z0")[-1] < -1.0
    stopped = C.continue_natural(_s_curve(), _upper_start(lam0), lam0, dlam, max_angle=0.3, lam_scale=1.0,
                                 max_correction=C.MAX_CORRECTION, **kwargs)
    # with them the step shrinks at the fold and the run stops there (STEP_TOO_SMALL), on the upper branch;
    # the last point is within the smallest step's reach of the fold: |dlam| / 1e4 ... a few 1e-5
    assert stopped.status == C.ContinuationStatus.STEP_TOO_SMALL and "fold" in stopped.message
    assert np.all(stopped.observable("z0") > 1.0 / np.sqrt(3.0) - 1e-9)
    assert fold - 1e-4 < stopped.lam[-1] < fold


def test_nearest_eigenvalue_is_reproducible_whatever_ran_before():
    """ARPACK's own start vector is random with a state kept between calls; the seeded start
    makes the eigenvalue the same to the last bit however many eigen-solves ran before."""
    n = 200
    rng = np.random.default_rng(7)
    J = sps.diags([rng.uniform(1.0, 2.0, n), rng.uniform(-0.5, 0.5, n - 1), rng.uniform(-0.5, 0.5, n - 1)],
                  [0, 1, -1], format="csc")
    first = C.nearest_eigenvalue(J)
    other = sps.diags([np.linspace(1.0, 3.0, n)], [0], format="csc")
    for _ in range(3):
        C.nearest_eigenvalue(other)
    assert C.nearest_eigenvalue(J) == first
    dense = np.linalg.eigvals(J.toarray())
    assert abs(first - dense[np.argmin(np.abs(dense))]) <= 1e-10 * abs(first)


# ----------------------------------------------------------------------------- the corrector at round-off

def test_a_predictor_at_round_off_is_returned_as_it_is_however_short_the_step():
    """The predictor solves F exactly and lies on the hyperplane to the rounding of its own
    components (eps |X| ~ 1e-16), a step 3e-7 long: the corrector takes it as it is.  Judged on
    |X - X0| instead, the hyperplane's residual (3e-17) is 2000 times the round-off bound
    (64 eps x 6e-7 = 1e-20) and Newton takes a step; next to a bifurcation, where the bordered
    matrix is nearly singular, such a step from round-off is a jump, and the location of the
    clamped-free column's Euler load failed so (tests/test_scene_continuation.py)."""
    system = C.System(residual=lambda U, lam: np.array([U[0] - (1 + lam), U[1] - (2 - lam)]),
                      jacobian=lambda U, lam: sps.csc_matrix(np.eye(2)),
                      d_lambda=lambda U, lam: np.array([-1.0, 1.0]))
    metric = C.Metric.make(2)
    lam0, lam_p = 0.1, 0.1 + 3e-7
    X0 = np.array([1 + lam0, 2 - lam0, lam0])
    Xp = np.array([1 + lam_p, 2 - lam_p, lam_p])
    t = np.array([1.0, -1.0, 1.0])
    c = metric.unit(t)
    rhs = (lam_p - lam0) * metric.norm(t)
    g = metric.dot(c, Xp - X0) - rhs
    # the case is the one described: a residual of the hyperplane above the bound on X - X0
    assert abs(g) > 64 * np.finfo(float).eps * (abs(rhs) + metric.norm(Xp - X0))
    r = C.newton_arclength(system, X0, c, rhs, Xp, metric, tol=1e-12)
    assert r.converged and r.iterations == 0
    assert np.array_equal(np.concatenate([r.U, [r.lam]]), Xp)
