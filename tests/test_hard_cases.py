"""Quick checks of the hard-case matrix (verification/builders/hard.py, cases/hard.py); the
full matrix runs with ``riser bench hard``."""
import json
import math

import pytest

from riser import cli
from verification.builders import hard as hc
from verification.cases import hard as hard_cases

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


# ----------------------------------------------------------------------------
# the registry records (area "hard")
# ----------------------------------------------------------------------------
from verification import registry  # noqa: E402  (after the module's own imports above)

HARD = {c.name: c for c in registry.cases(area="hard")}
REQUIRED_DETAILS = {"group", "converged", "status", "error", "time_s", "reason", "command"}


def test_every_hard_case_of_the_matrix_is_registered():
    specs = hc.hard_cases()
    # the static matrix, and beside it the time-domain stress cases (verification.cases.hard_time)
    assert {f"hard.{c.slug}" for c in specs} == {n for n in HARD if not n.startswith("hard.time.")}
    assert {n for n in HARD if n.startswith("hard.time.")} == {
        "hard.time.heave_snap", "hard.time.slack_cable", "hard.time.riser_3000m", "hard.time.large_surge",
        "hard.time.three_hours", "hard.time.euler_tipping"}
    groups = {c.group for c in specs}
    assert groups == set("abcdef")
    assert min(hc.BL_RATIOS) == 1e-10                      # EI/(T L^2) down to 1e-10
    assert (hc.LONG_LENGTH, hc.LONG_EA) == (3000.0, 1e10)  # a 3000 m riser with EA = 1e10 N
    assert min(t for t, _ in hc.HANG_BOTTOM_LOADS) == 0.0  # a region of (near) zero effective tension
    d = [c for c in specs if c.group == "d"]
    assert {c.expect_converged for c in d} == {True, False} and len(d) == 4   # +-pi/2, just off and exactly
    assert min(hc.COLUMN_RATIOS) < 1.0 < max(hc.COLUMN_RATIOS)               # just below and above P_cr
    assert any("continuation" in c.slug for c in specs if c.group == "f")
    assert len([c for c in specs if c.group == "e"]) == 2                   # weight jumps; EI and weight jumps
    for c in HARD.values():
        assert c.tolerance == 0.0 and c.area == "hard"
        assert c.metric == ("converged" if not c.name.startswith("hard.time.") else
                            {"hard.time.heave_snap": "completed", "hard.time.slack_cable": "stopped_and_warned",
                             "hard.time.riser_3000m": "completed", "hard.time.large_surge": "completed",
                             "hard.time.three_hours": "completed",
                             "hard.time.euler_tipping": "completed_or_stopped_at_the_singularity"}[c.name])
    assert all(not c.quick for n, c in HARD.items() if n.startswith("hard.time."))   # minutes each


@pytest.mark.parametrize("name", ["hard.euler_singularity.theta=pi/2_exactly",
                                  "hard.euler_singularity.theta=-pi/2_exactly",
                                  "hard.buckling.P=0.99P_cr"])
def test_hard_case_records_follow_the_shared_conventions(name):
    (record,) = HARD[name].run()
    assert REQUIRED_DETAILS <= set(record.details)
    json.dumps(record.details, allow_nan=False)            # JSON-ready, no NaN
    d = record.details
    assert d["converged"] == (record.value == 1.0) and isinstance(d["status"], int)
    assert d["reason"] and "\n" not in d["reason"]
    assert record.passed, d["reason"]
    if "exactly" in name:
        # the right outcome: stopped with the singularity detected and said, no error claimed
        assert d["status"] == 4 and record.value == 0.0 and d["error"] is None
        assert "Euler-angle singularity" in d["reason"] and "turn the inertial x-z axes" in d["reason"]


def test_a_singular_case_that_stops_for_another_reason_does_not_pass():
    spec = next(c for c in hc.hard_cases() if c.slug == "euler_singularity.theta=pi/2_exactly")
    row = hc.HardResult("x", "d", False, 1, "error vs straight rod", float("nan"), 0.1, 21, "Newton did not converge")
    m = hard_cases.record_measurement(spec, row)
    assert math.isnan(m.value) and m.reference == 0.0     # NaN never passes a comparison


def test_below_the_buckling_load_straight_above_the_elastica():
    below = hc.run_case("below", "f", lambda b: hc.buckling(0.99, b), TEST_BUDGET)
    above = hc.run_case("above", "f", lambda b: hc.buckling(1.01, b), TEST_BUDGET)
    assert below.status == 0 and above.status == 0
    # below: back to straight from the bowed guess (mid-span deflection to round-off)
    assert below.details["deflection_over_L"] < 1e-10 and below.details["reference_deflection_over_L"] == 0.0
    # above: the elastica's deflection (~0.06 L at 1.01 P_cr); order 8 on 16 intervals
    # gives <= 3e-10 on the shapes (verification/builders/columns.py), so 1e-8 is the bound
    assert above.details["reference_deflection_over_L"] > 0.05 and above.value < 1e-8


def test_continuation_through_the_buckling_load():
    row = hc.run_case("continuation", "f", hc.buckling_continuation, TEST_BUDGET)
    assert row.status == 0, row.reason
    d = row.details
    assert [e["kind"] for e in d["events"]] == ["bifurcation"]
    # P_cr located within its bracket (~2e-8 N) plus the O(h^6) discretisation error (1e-9 P_cr)
    assert d["error_critical_load"] < 1e-9
    assert d["straight_deflection_over_L"] < 1e-12
    # the buckled shape: the inextensible elastica's, to the stretch P L/EA (1.2e-4 L) at most
    assert d["error_shape"] <= d["positions_within_N_over_EA"] / 10.0      # / L = 10 m


def test_lazy_wave_with_an_EI_jump_keeps_the_moment_continuous():
    row = hc.run_case("lazy wave EI x10", "e", lambda b: hc.property_jumps(b, hc.LAZY_WAVE_STIFF_FACTOR), TEST_BUDGET)
    assert row.status == 0, row.reason
    d = row.details
    assert d["EI_Nm2"][1] == hc.LAZY_WAVE_STIFF_FACTOR * d["EI_Nm2"][0]
    assert d["weights_N_per_m"][0] > 0 > d["weights_N_per_m"][1]           # the buoyancy section floats
    # Omega jumps with EI at both joins; EI Omega does not (the join rows, II.11): to round-off
    assert all(abs(j) > 1e-6 for j in d["omega_jump_at_joins"])
    assert all(abs(j) <= 1e-12 * d["max_moment_N_m"] for j in d["moment_jump_at_joins_Nm"])
    assert row.value <= 1e-6                                               # the scene's tol


@pytest.mark.parametrize("EI", [100.0, 1000.0])
def test_a_slender_rod_is_reached_down_from_a_stiffer_one(EI):
    """The steel catenary with the bending rigidity of an umbilical or a wire (bending lengths
    sqrt(EI / T) of 1.8 and 5.6 cm at the touchdown's 309 kN): Newton failed from the catenary guess
    and after the seabed and load continuations; the stiffness is now followed down from the riser
    whose bending length is 1 % of L, and the solution is the cable's (EI = 0) to its bending terms."""
    from analysis import parse_scene, solve_scene
    from examples import SCENES

    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    assert text.count("\nEI = 2.710e7 ") == 1     # the segment's line, not the header's comment
    rod = solve_scene(parse_scene(text.replace("\nEI = 2.710e7 ", f"\nEI = {EI!r} "), "slender.toml"))
    assert rod.result.success, rod.summary["message"]
    factors = rod.summary["stiffness_continuation"]
    assert factors[-1] == 1.0 and all(a > b for a, b in zip(factors, factors[1:]))
    cable = solve_scene(parse_scene(text.replace("\nEI = 2.710e7 ", "\nEI = 0.0 "), "cable.toml")).summary
    # measured 6.0e-8 and 6.6e-8 of the top tension apart (EI = 100, 1000): 1e-6 leaves the bending
    # terms room and fails a solution that is not the cable's (the SCR's own EI moves it by 1.6e-4);
    # the touchdowns 2e-5 m and 0.8 mm apart: 5 mm is a tenth of the 5.6 cm bending length at 1000
    assert rod.summary["ends"]["top"]["T_N"] == pytest.approx(cable["ends"]["top"]["T_N"], rel=1e-6)
    assert rod.summary["touchdown"]["s"] == pytest.approx(cable["touchdown"]["s"], abs=5e-3)
