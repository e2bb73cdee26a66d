"""Appendix A: rigidities of a cross-section (A.1-A.19)."""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from analysis.sections import principal_rigidities
from derivation import appendix_a as A
from derivation.ledger import validate_entry

EXPECTED = {f"A.{k}" for k in range(1, 20)} | {"A.3a", "A.4a"}

rigidity = st.floats(min_value=0.1, max_value=100.0)
product = st.floats(min_value=-60.0, max_value=60.0)
angle = st.floats(min_value=-4.0, max_value=4.0)
DET = settings(derandomize=True, max_examples=60, deadline=None)


def _scale(*values):
    return max(1.0, *(abs(float(v)) for v in values))


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def test_every_equation_has_one_entry():
    numbers = [e.eq for e in A.ledger_entries()]
    assert sorted(numbers) == sorted(EXPECTED)
    assert all(e.section == "App. A" for e in A.ledger_entries())


@pytest.mark.parametrize("entry", A.ledger_entries(), ids=lambda e: e.eq)
def test_entry_status_is_what_the_computation_says(entry):
    validate_entry(entry)


def test_the_corrections_found():
    status = {e.eq: e.status for e in A.ledger_entries()}
    assert {eq for eq, st_ in status.items() if st_ == "corrected"} == {"A.5", "A.14", "A.15"}


def test_a15_compares_the_side_condition_on_a_section_where_it_fails():
    """The printed sin 2phi < 0 and the derived EI^xy sin 2phi < 0 pick different roots
    of the same tan 2phi when EI^xy < 0; the ledger compares the picked roots there."""
    a15 = next(e for e in A.ledger_entries() if e.eq == "A.15")
    tan_printed, branch_printed = a15.printed
    tan_derived, branch_derived = a15.derived
    # the equation itself holds ...
    assert validate_entry(dataclasses.replace(a15, printed=tan_printed, derived=tan_derived,
                                              status="verified")).agree
    # ... its side condition does not, on a section with EI^xy < 0
    assert branch_printed.lhs == branch_derived.lhs == sp.sin(2 * A.varphi)
    (product_,) = branch_derived.rhs.atoms(sp.Symbol) - {A.EI_xx, A.EI_yy}
    assert product_.is_negative
    assert sp.simplify(branch_printed.rhs.doit() + branch_derived.rhs) == 0


def test_a14_left_hand_side_is_the_product_and_its_sign_holds():
    a14 = next(e for e in A.ledger_entries() if e.eq == "A.14")
    assert a14.derived.lhs == A.EI_xieta
    # the printed right-hand side is the derived one: only the index was wrong
    assert sp.simplify(a14.printed.rhs - a14.derived.rhs) == 0


def test_first_moments_about_the_centroid_vanish_symbolically():
    a5 = next(e for e in A.ledger_entries() if e.eq == "A.5")
    assert list(a5.derived.rhs) == [0, 0]


def test_section_integral_refuses_higher_moments():
    with pytest.raises(ValueError, match="degree 3"):
        A.section_integral(A.x_c**3)


# ----------------------------------------------------------------------------
# invariants of the rotation (A.12-A.14) and the principal axes (A.15-A.18)
# ----------------------------------------------------------------------------
@DET
@given(rigidity, rigidity, product, angle)
def test_trace_is_invariant(EIxx, EIyy, EIxy, phi):
    a, b, _ = A.rotate_rigidities(EIxx, EIyy, EIxy, phi)
    # a handful of float operations on values <= ~200: rounding ~1e-13 of the scale
    assert a + b == pytest.approx(EIxx + EIyy, rel=1e-12, abs=1e-12 * _scale(EIxx, EIyy, EIxy))


@DET
@given(rigidity, rigidity, product, angle)
def test_determinant_is_invariant(EIxx, EIyy, EIxy, phi):
    a, b, c = A.rotate_rigidities(EIxx, EIyy, EIxy, phi)
    # products of values ~1e2 lose ~1e-16 * 1e4 each; 1e-10 of the squared scale is ample
    assert a * b - c**2 == pytest.approx(EIxx * EIyy - EIxy**2, abs=1e-10 * _scale(EIxx, EIyy, EIxy) ** 2)


@DET
@given(rigidity, rigidity, product)
def test_principal_values_are_the_extremes_over_angles(EIxx, EIyy, EIxy):
    EI_max, EI_min, phi_p = principal_rigidities(EIxx, EIyy, EIxy)
    n = 2001
    grid = np.linspace(-np.pi / 2, np.pi / 2, n)
    a, b, _ = A.rotate_rigidities(EIxx, EIyy, EIxy, grid)
    radius = 0.5 * (EI_max - EI_min)
    rounding = 1e-12 * _scale(EIxx, EIyy, EIxy)  # float rounding of the rotation formulas
    assert a.max() <= EI_max + rounding and b.min() >= EI_min - rounding
    # EI(phi) = mean + R cos 2(phi - phi_p): the nearest grid point is within half a step,
    # so the grid maximum misses the true one by at most R (1 - cos(step)) <= R step^2 / 2.
    step = np.pi / (n - 1)
    miss = radius * step**2 / 2 + rounding
    assert EI_max - a.max() <= miss and b.min() - EI_min <= miss


@DET
@given(rigidity, rigidity, product)
def test_product_vanishes_at_the_principal_angle(EIxx, EIyy, EIxy):
    EI_max, EI_min, phi_p = principal_rigidities(EIxx, EIyy, EIxy)
    a, b, c = A.rotate_rigidities(EIxx, EIyy, EIxy, phi_p)
    tol = 1e-12 * _scale(EIxx, EIyy, EIxy)  # rounding of sin/cos of 2 phi times the scale
    assert abs(c) <= tol                      # (A.16)
    assert a == pytest.approx(EI_max, abs=tol)  # (A.17)
    assert b == pytest.approx(EI_min, abs=tol)  # (A.18)


@functools.lru_cache(maxsize=1)
def _second_derivative():
    return sp.lambdify((A.EI_xx, A.EI_yy, A.EI_xy, A.varphi), A.second_derivative(), "numpy")


@DET
@given(rigidity, rigidity, product.filter(lambda v: abs(v) > 1e-3))  # EI^xy = 0: sin 2phi = 0, no rule
def test_maximum_condition_is_EIxy_sin2phi_negative(EIxx, EIyy, EIxy):
    """The derived branch is a maximum for both signs of EI^xy; the printed sin 2phi < 0 is not."""
    _, EI_min, phi_p = principal_rigidities(EIxx, EIyy, EIxy)
    d2 = _second_derivative()(EIxx, EIyy, EIxy, phi_p)
    assert d2 < 0
    assert EIxy * math.sin(2 * phi_p) < 0
    # the other root of tan 2phi (phi_p + pi/2) has the opposite sign of sin 2phi ...
    other = phi_p + np.pi / 2
    printed_choice = phi_p if math.sin(2 * phi_p) < 0 else other
    a, _, _ = A.rotate_rigidities(EIxx, EIyy, EIxy, printed_choice)
    # ... so the seed's rule picks the minimum exactly when EI^xy < 0
    tol = 1e-12 * _scale(EIxx, EIyy, EIxy)  # rounding of the rotation formulas
    if EIxy < 0:
        assert a == pytest.approx(EI_min, abs=tol)
    else:
        assert _second_derivative()(EIxx, EIyy, EIxy, printed_choice) < 0


@functools.lru_cache(maxsize=1)
def _derived_rotation():
    rot = A.rotation_formulas()
    args = (A.EI_xx, A.EI_yy, A.EI_xy, A.varphi)
    return sp.lambdify(args, [rot["EI_xixi"], rot["EI_etaeta"], rot["EI_xieta"]], "numpy")


@DET
@given(rigidity, rigidity, product, angle)
def test_numeric_helper_is_the_symbolic_derivation(EIxx, EIyy, EIxy, phi):
    expected = _derived_rotation()(EIxx, EIyy, EIxy, phi)
    got = A.rotate_rigidities(EIxx, EIyy, EIxy, phi)
    tol = 1e-12 * _scale(EIxx, EIyy, EIxy)  # two float evaluations of the same formula
    for g, e in zip(got, expected):
        assert g == pytest.approx(e, abs=tol)


def test_helpers_broadcast():
    a, b, c = A.rotate_rigidities([1.0, 2.0], 3.0, 0.5, np.zeros((3, 1)))
    assert a.shape == b.shape == c.shape == (3, 2)
    EI_max, EI_min, phi = principal_rigidities(np.array([1.0, 4.0]), 2.0, [0.0, -1.0])
    assert EI_max.shape == (2,)
    assert np.all(EI_max >= EI_min)


# ----------------------------------------------------------------------------
# a real section by quadrature: an offset annulus with an embedded rod
# ----------------------------------------------------------------------------
#: (weight E, centre X, centre Y, radius): outer disk, minus the offset hole,
#: plus a stiffer rod replacing wall material (weight E_rod - E_wall).
E_WALL, E_ROD = 2.0e11, 2.1e12
DISKS = (
    (E_WALL, 0.0, 0.0, 1.0),
    (-E_WALL, 0.3, 0.2, 0.4),
    (E_ROD - E_WALL, -0.6, 0.3, 0.1),
)


def _integral(g, disks=DISKS):
    """int_S E g(X, Y) dS, disk by disk in polar coordinates about each centre."""
    total = 0.0
    for weight, cx, cy, radius in disks:
        val, _ = integrate.dblquad(
            lambda th, rho: g(cx + rho * np.cos(th), cy + rho * np.sin(th)) * rho,
            0.0, radius, 0.0, 2 * np.pi, epsabs=1e-13, epsrel=1e-11)
        total += weight * val
    return total


@functools.lru_cache(maxsize=1)
def _section():
    EA = _integral(lambda X, Y: 1.0)
    XC = _integral(lambda X, Y: X) / EA   # (A.1)
    YC = _integral(lambda X, Y: Y) / EA   # (A.2)
    EIxx = _integral(lambda X, Y: (Y - YC) ** 2)          # (A.6)
    EIyy = _integral(lambda X, Y: (X - XC) ** 2)          # (A.7)
    EIxy = _integral(lambda X, Y: (X - XC) * (Y - YC))    # (A.8)
    return XC, YC, EIxx, EIyy, EIxy


# Gauss-Kronrod on polynomials of degree <= 2 in (cos, sin, rho) is exact up to rounding;
# requested epsrel 1e-11 (tighter triggers quadpack's roundoff warning; epsabs 1e-13 for
# the integrals that vanish), and the cancellation between the disks (weights of both
# signs) costs at most one more digit: 1e-9 relative leaves a margin of ten.
QUAD_REL = 1e-9


def test_quadrature_matches_closed_form_for_disks():
    """Guard the quadrature itself: parallel-axis values of the three disks."""
    XC, YC, EIxx, EIyy, EIxy = _section()
    closed = {"xx": 0.0, "yy": 0.0, "xy": 0.0}
    for weight, cx, cy, radius in DISKS:
        area = np.pi * radius**2
        own = np.pi * radius**4 / 4
        closed["xx"] += weight * (own + area * (cy - YC) ** 2)
        closed["yy"] += weight * (own + area * (cx - XC) ** 2)
        closed["xy"] += weight * (area * (cx - XC) * (cy - YC))
    assert EIxx == pytest.approx(closed["xx"], rel=QUAD_REL)
    assert EIyy == pytest.approx(closed["yy"], rel=QUAD_REL)
    assert EIxy == pytest.approx(closed["xy"], rel=QUAD_REL)
    assert abs(EIxy) > 1e-3 * EIxx  # the section is really unsymmetric


def test_first_moments_vanish_about_the_weighted_centroid():
    XC, YC, EIxx, _, _ = _section()
    phi = 0.7
    first_xi = _integral(lambda X, Y: (X - XC) * np.cos(phi) + (Y - YC) * np.sin(phi))   # (A.3a)
    first_eta = _integral(lambda X, Y: -(X - XC) * np.sin(phi) + (Y - YC) * np.cos(phi))  # (A.4a)
    EA_length = math.sqrt(EIxx * _integral(lambda X, Y: 1.0))  # natural scale of a first moment
    assert abs(first_xi) < QUAD_REL * EA_length and abs(first_eta) < QUAD_REL * EA_length  # (A.5)


@pytest.mark.parametrize("phi", [-1.2, 0.0, 0.4, 2.5])
def test_rotation_formulas_match_direct_quadrature(phi):
    XC, YC, EIxx, EIyy, EIxy = _section()

    def xi(X, Y):
        return (X - XC) * np.cos(phi) + (Y - YC) * np.sin(phi)

    def eta(X, Y):
        return -(X - XC) * np.sin(phi) + (Y - YC) * np.cos(phi)

    direct = (
        _integral(lambda X, Y: eta(X, Y) ** 2),         # (A.9)
        _integral(lambda X, Y: xi(X, Y) ** 2),          # (A.10)
        _integral(lambda X, Y: xi(X, Y) * eta(X, Y)),   # (A.11)
    )
    rotated = A.rotate_rigidities(EIxx, EIyy, EIxy, phi)
    for r_, d_ in zip(rotated, direct):
        assert float(r_) == pytest.approx(d_, rel=QUAD_REL, abs=QUAD_REL * EIxx)


def test_principal_values_match_brute_force_over_quadratures():
    XC, YC, EIxx, EIyy, EIxy = _section()
    EI_max, EI_min, phi_p = principal_rigidities(EIxx, EIyy, EIxy)

    def about_xi(phi):  # int E eta^2 dS by quadrature (A.9)
        return _integral(lambda X, Y: (-(X - XC) * np.sin(phi) + (Y - YC) * np.cos(phi)) ** 2)

    assert about_xi(float(phi_p)) == pytest.approx(EI_max, rel=QUAD_REL)
    assert about_xi(float(phi_p) + np.pi / 2) == pytest.approx(EI_min, rel=QUAD_REL)
    # neighbours on either side are smaller: a maximum, not a minimum (A.15)
    for delta in (-0.05, 0.05):
        assert about_xi(float(phi_p) + delta) < EI_max


def test_symmetric_offset_annulus_has_principal_axis_along_the_offset():
    """An annulus with the hole offset along beta is symmetric about that line."""
    beta = 0.6
    disks = ((1.0, 0.0, 0.0, 1.0), (-1.0, 0.35 * np.cos(beta), 0.35 * np.sin(beta), 0.5))
    EA = _integral(lambda X, Y: 1.0, disks)
    XC = _integral(lambda X, Y: X, disks) / EA
    YC = _integral(lambda X, Y: Y, disks) / EA
    EIxx = _integral(lambda X, Y: (Y - YC) ** 2, disks)
    EIyy = _integral(lambda X, Y: (X - XC) ** 2, disks)
    EIxy = _integral(lambda X, Y: (X - XC) * (Y - YC), disks)
    _, _, phi_p = principal_rigidities(EIxx, EIyy, EIxy)
    # principal axes are the symmetry line and its normal: phi_p = beta (mod pi/2)
    residue = (float(phi_p) - beta) % (np.pi / 2)
    # an angle error d makes EIxy ~ 2 R d; with quadrature at ~1e-10 relative, 1e-8 rad is loose
    assert min(residue, np.pi / 2 - residue) < 1e-8
