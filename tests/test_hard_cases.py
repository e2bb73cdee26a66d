"""Quick checks of the hard-case matrix (verification/hard_cases.py); the full matrix
runs with ``python -m verification.hard_cases`` or ``riser bench hard``."""
import math

import pytest

from riser import cli
from verification import hard_cases as hc

#: Generous per-case budget (s) for the test run: both cases take < 0.1 s on 2 cores;
#: the budget only guards against a hang, it is not a timing assertion.
TEST_BUDGET = 60.0


def test_theta_exactly_half_pi_is_reported_as_euler_singularity():
    row = hc.run_case("theta = pi/2", "d", lambda b: hc.euler_singularity(0.0, b), TEST_BUDGET)
    assert row.status == 4
    assert not row.converged
    assert "Euler-angle singularity" in row.reason
    assert math.isnan(row.value)  # no error is claimed for a solution that was not returned


def test_theta_just_below_half_pi_is_solved_exactly():
    row = hc.run_case("theta = pi/2 - 1e-6", "d", lambda b: hc.euler_singularity(1e-6, b), TEST_BUDGET)
    assert row.status == 0
    # The exact solution (a straight rod, constant angles) lies in the collocation
    # space, so only round-off remains: positions / L and angles to ~1e-15; 1e-10
    # allows the 1/cos(theta) = 1e6 amplification of round-off in phi_s, psi_s.
    assert row.value < 1e-10


def test_boundary_layer_1e4_matches_catenary_away_from_ends():
    ratio = 1e-4
    row = hc.run_case("boundary layer", "a", lambda b: hc.boundary_layer(ratio, b), TEST_BUDGET)
    assert row.status == 0, row.reason
    layer_over_L = math.sqrt(ratio)  # sqrt(EI/H)/L, the boundary-layer length over L
    assert row.details["boundary_layer_over_L"] == pytest.approx(layer_over_L, rel=1e-12)
    # Away from the pinned ends the riser differs from the elastic catenary by the
    # O(sqrt(EI/T)/L) boundary-layer correction: with an O(1) coefficient
    # (hc.BOUNDARY_LAYER_FACTOR = 1) the bound is 1e-2.  (Measured 6.9e-4: at a pinned
    # end the first-order term vanishes, see hc.BOUNDARY_LAYER_FACTOR.)
    assert row.value <= hc.BOUNDARY_LAYER_FACTOR * layer_over_L
    # The discretisation error (tol 1e-7) is far below that, so what is measured is
    # the model's bending correction, not the solver's error.
    assert row.details["error_estimate"] <= hc.TOL


def test_bench_help_exits_zero(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["bench", "--help"])
    assert exc.value.code == 0
    assert "hard" in capsys.readouterr().out


def test_bench_unknown_name_is_a_one_line_error(capsys):
    assert cli.main(["bench", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid choice" in err
