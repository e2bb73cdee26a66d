"""The catenary limits and frame invariances (verification.builders.cables, cases.limits, cases.invariance).

Every tolerance is the registered case's (its reason is in the case); the extra checks
here have their own comments.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from generated.rotation import rotation
from verification import registry
from verification.builders import cables as cc
from verification.cases import limits

CASE_NAMES = ("limits.catenary.cable_suspended", "limits.catenary.cable_touchdown",
              "limits.catenary.rod_to_cable", "invariance.planar_vs_3d",
              "invariance.rotation_about_vertical")


def test_cases_are_registered_with_areas_and_reasons():
    by_name = {c.name: c for c in registry.cases()}
    for name in CASE_NAMES:
        case = by_name[name]
        assert case.area == name.split(".")[0]
        assert "Irvine" in case.reference or case.area == "invariance"
        assert case.tolerance_reason.strip()


@pytest.mark.parametrize("name", CASE_NAMES)
def test_case_passes(name):
    (case,) = [c for c in registry.cases() if c.name == name]
    records = case.run()
    assert records
    failed = [(r.metric, r.value, r.reference, r.tolerance) for r in records if not r.passed]
    assert not failed


def test_touchdown_raw_difference_is_the_contact_layer():
    """Without the correction the crossing point sits ~lambda = sqrt(H'/k) past the
    rigid-seabed touchdown (builders/cables.py, module docstring); the remaining O(delta) part is
    ~(dX_td/d dy) delta/2 ~ 1e-4 m, so 1 % of lambda (8e-4 m) bounds it."""
    (m,) = limits.cable_touchdown_case()
    d = m.details
    assert d["raw_difference"] == pytest.approx(d["lambda"], rel=1e-2)


def test_touchdown_crossing_follows_k_to_the_minus_half():
    """Four times the stiffness halves lambda: the raw difference scales as k^(-1/2).
    The O(delta) ~ 1/k part is under 1 % of lambda at both stiffnesses, hence rel=2e-2."""
    raw = []
    for k in (cc.K_SEABED, 4.0 * cc.K_SEABED):
        res, mod, rigid, lam, delta = cc.solve_cable_touchdown(k)
        s_td = rigid.grounded_length
        _, x_c = cc.locate_crossing(res, mod, cc.Y_SEABED, s_td - 20.0, s_td + 20.0)
        raw.append(x_c - rigid.touchdown_x)
    assert raw[0] / raw[1] == pytest.approx(2.0, rel=2e-2)


def test_rotated_angles_reproduce_the_rotated_frame():
    """The Euler angles of rotated_angles give C whose rows are the rotated planar triad
    (to round-off: 1e-14 covers a few ulps of the trigonometric functions)."""
    phi0 = np.linspace(-1.0, 1.2, 7)
    a = cc.ROTATION
    phi, theta, psi = cc.rotated_angles(phi0, a)
    for k in range(len(phi0)):
        C = rotation(phi[k], theta[k], psi[k])
        planar = rotation(phi0[k], 0.0, 0.0)
        rotated = cc.rotate_about_j(planar.T, a).T  # rows rotated
        assert np.max(np.abs(C - rotated)) < 1e-14


def test_layer_width_tends_to_sqrt_EI_over_T():
    """width / sqrt(EI/T_A) -> 1 as EI -> 0: within 1 % at EI/(T L^2) = 1e-6 and below
    (the O(l/L) correction is ~2.6 sqrt(EI/(T L^2)) = 2.6e-3 there)."""
    (m, _) = limits.rod_to_cable_case()
    ratios = m.details["width/sqrt(EI/T_A)"]
    assert all(abs(r - 1.0) < 1e-2 for r, q in zip(ratios, cc.EI_RATIOS) if q <= 1e-6)
    assert math.isclose(m.details["outer_slope"], 1.0, abs_tol=0.05)  # outer error O(EI): measured 0.993
