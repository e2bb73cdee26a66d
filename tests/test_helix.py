"""The Kirchhoff helix (verification.references.helix, builders.helix): an exact equilibrium of static3d,
reproduced by the solver."""
import numpy as np
import pytest

from generated import static3d
from verification.builders import helix as H
from verification.builders.rods import params_3d
from verification.references.helix import EI, Helix
from verification.registry import cases


def _state(h: Helix, s: np.ndarray) -> np.ndarray:
    """The closed-form helix as static3d states, shape (13, M) (angles from C(s))."""
    w = np.zeros((static3d.N, len(s)))
    for k, sk in enumerate(s):
        C = h.triad(sk)
        theta = -np.arcsin(C[0, 2])
        phi, psi = np.arctan2(C[0, 1], C[0, 0]), np.arctan2(C[1, 2], C[2, 2])
        values = dict(zip(H.FORCE + H.RATE, np.r_[h.force, h.rate]))
        values.update(phi=phi, theta=theta, psi=psi, s_star=(1 + h.strain) * sk)
        values.update(zip("xyz", h.position(sk)))
        for name, v in values.items():
            w[H.I[name], k] = v
    return w


@pytest.mark.parametrize("GI_p,EA", H.SECTIONS)
def test_closed_form_is_an_equilibrium_of_the_generated_rhs(GI_p, EA):
    h = Helix(GI_p, EA, 2 * np.pi * H.TURNS / H.LENGTH)
    s = np.linspace(0.0, H.LENGTH, 9)
    w = _state(h, s)
    p = {k: np.full(s.size, v) for k, v in params_3d(EI_xi=EI, EI_eta=EI, GI_p=GI_p, EA=EA).items()}
    f = static3d.rhs(s, w, p)
    for name in H.FORCE + H.RATE:               # constant force and rotation rate
        assert np.max(np.abs(f[H.I[name]])) <= 1e-12 * max(1.0, np.max(np.abs(h.force))), name
    tangent = np.array([(1 + h.strain) * h.triad(sk)[0] for sk in s]).T   # r_s = (1 + e) R e_zeta
    assert np.allclose([f[H.I[n]] for n in "xyz"], tangent, rtol=0, atol=1e-12)


def test_a_moment_balance_with_the_stretch_factor_is_not_this_model():
    """F_b reduced by 1/(1 + e) (the exact-strain form of II.2) leaves a curvature rate of
    order e |Omega|^2 in the generated rhs: the closed form tests the balance, not only the kinematics."""
    h = Helix(1.5, 1e3, 2 * np.pi * H.TURNS / H.LENGTH)
    s = np.array([0.3])
    w = _state(h, s)
    for name in H.FORCE:
        w[H.I[name]] /= 1 + h.strain
    p = {k: np.full(1, v) for k, v in params_3d(EI_xi=EI, EI_eta=EI, GI_p=1.5, EA=1e3).items()}
    f = static3d.rhs(s, w, p)
    assert np.max(np.abs([f[H.I[n]] for n in H.RATE])) > 0.1 * h.strain * h.w ** 2


def test_the_registered_case_reproduces_the_helix():
    (c,) = [c for c in cases("limits.helix") if c.name == "limits.helix"]
    out = c.compute()
    assert len(out) == 4 * len(H.SECTIONS)
    for m in out:
        assert m.value <= c.tolerance, (m.variant, m.metric, m.value)
        assert m.details["theta_max_rad"] < 0.5                 # clear of the Euler-angle singularity
        assert min(m.details["angle_ranges_rad"].values()) > 0.5  # every angle active


def test_newton_rescales_when_the_guess_has_zero_forces():
    """A nearly straight helix from a force-free straight guess: the force scales of the guess
    are floors, and without rescaling Newton stopped with 'the line search failed' at a scaled
    residual 2.6e-12 > xtol (the round-off of rows weighted by those floors)."""
    from solvers.collocation import solve_static
    h = Helix(0.7, 1e12, 0.01 * 2 * np.pi * H.TURNS / H.LENGTH)
    straight = H.straight_guess(h)

    def force_free(s):
        w = straight(s)
        for name in H.FORCE + H.RATE:
            w[H.I[name]] = 0.0
        return w
    result = solve_static(H.helix_problem(h), force_free, tol=1e-10, order=H.ORDER)
    assert result.success, result.message
    assert H.helix_errors(result, h)["position/L"] <= 1e-8
