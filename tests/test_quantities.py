"""What a user reads comes from the continuous solution: the touchdown, the extremes, the monitors.

The output grid (401 points by default) decides only what is written to CSV
and drawn; a number read off it would be off by up to a grid spacing (4.5 m on
the 1800 m examples).  These tests compare the printed numbers with the
solution's own polynomials sampled far more densely, and with closed forms.
"""
from __future__ import annotations

import numpy as np
import pytest

from analysis import continuation, quantities
from verification.registry import cases

#: Points per riser at which the dense reference samples the solution: 200 times the
#: output grid, so that a maximum between samples is missed by < 1e-10 relative.
DENSE = 80001


def _dense_extreme(solution, name: str, largest: bool = True) -> float:
    sp, sol = solution.setup, solution.result.sol
    values = []
    for piece in range(sol.n_segments):
        a, b = sol.segment_bounds(piece)
        s = np.linspace(a, b, max(2, int(DENSE * (b - a) / sp.scene.length)))
        values.append(quantities.quantities(sp, np.asarray(sol.on_segment(piece, s)), s, piece)[name])
    values = np.concatenate(values)
    return float(values.max() if largest else values.min())


@pytest.mark.parametrize("scene", ["steel_catenary_riser", "lazy_wave", "euler_column", "chinese_lantern"])
@pytest.mark.parametrize("name, key, largest", [("curvature", "max_curvature", True),
                                                ("bending_moment", "max_bending_moment", True),
                                                ("T", "min_effective_tension", False),
                                                ("T", "max_effective_tension", True)])
def test_printed_extremes_are_those_of_the_continuous_solution(solved_scene, scene, name, key, largest):
    """The summary's extreme is at least as extreme as every one of 80001 samples of the solution
    (to round-off, 1e-12 of the value), and it is the value the solution takes where the summary
    says (so it is attained, not extrapolated)."""
    solution = solved_scene(scene)
    sp, sol = solution.setup, solution.result.sol
    printed, at = solution.summary[key]["value"], solution.summary[key]["s"]
    dense = _dense_extreme(solution, name, largest)
    scale = max(abs(dense), 1e-300)
    sign = 1.0 if largest else -1.0
    assert sign * (printed - dense) >= -1e-12 * scale, (printed, dense)
    attained = []
    for piece in range(sol.n_segments):
        a, b = sol.segment_bounds(piece)
        if a <= at <= b:
            w = np.asarray(sol.on_segment(piece, np.array([at])))
            attained.append(float(quantities.quantities(sp, w, np.array([at]), piece)[name][0]))
    assert any(abs(v - printed) <= 1e-12 * scale for v in attained), (printed, attained)


def test_printed_touchdown_is_the_root_of_the_solution(solved_scene):
    """At the printed touchdown the solution's elevation is the seabed's to round-off, and it is the
    last such crossing (the solution stays above beyond it, up to the hang-off)."""
    solution = solved_scene("steel_catenary_riser")
    sp, sol = solution.setup, solution.result.sol
    td = solution.summary["touchdown"]
    iy = sp.module.STATE_INDEX["y"]
    y_b = sp.scene.environment.y_seabed
    assert abs(float(sol(np.array([td["s"]]))[iy, 0]) - y_b) < 1e-9
    beyond = np.linspace(td["s"] + 1e-6, sp.scene.length, DENSE)
    assert np.all(sol(beyond)[iy] > y_b)


def test_the_cable_touchdown_printed_by_riser_solve_is_the_closed_form():
    """The catenary cable of the issue's user (1800 m, 1000 N/m, EA 1e9 N, k = 1e7 N/m^2): the printed
    touchdown and end tensions against the corrected closed form (case limits.printed.seabed_catenary,
    which reads the JSON riser solve prints)."""
    (case,) = cases("limits.printed.seabed_catenary")
    records = case.run()
    assert all(r.passed for r in records), [(r.metric, r.value, r.reference) for r in records]


def test_continuation_monitors_are_the_summary_numbers(solved_scene):
    """The monitored outputs of a continuation point are the continuous extremes, as the summary's."""
    solution = solved_scene("steel_catenary_riser")
    out, _ = continuation.step_outputs(solution.setup, solution.result.sol, 401)
    s = solution.summary
    assert out["max_curvature_per_m"] == s["max_curvature"]["value"]
    assert out["max_bending_moment_Nm"] == s["max_bending_moment"]["value"]
    assert out["min_T_N"] == s["min_effective_tension"]["value"]
    assert out["touchdown_s_m"] == s["touchdown"]["s"]


@pytest.mark.parametrize("scene", ["steel_catenary_riser", "lazy_wave"])
def test_quantities_from_precomputed_sections_are_the_same(solved_scene, scene):
    """quantities(..., sections=section_properties(sp, s)) -- what a time-domain run passes at every
    step -- gives every quantity exactly as evaluating the sections itself, at points crossing
    the segments' joins."""
    solution = solved_scene(scene)
    sp, sol = solution.setup, solution.result.sol
    s = np.linspace(0.0, sp.scene.length, 301)
    w = np.asarray(sol(s))
    own, given = quantities.quantities(sp, w, s), quantities.quantities(sp, w, s, sections=quantities.section_properties(sp, s))
    assert own.keys() == given.keys()
    assert all(np.array_equal(own[k], given[k]) for k in own)


#: A flexible in 50 m of water hanging from a hang-off 110 m on the -x side of its anchor.
TOWARDS_MINUS_X = {
    "riser": {"name": "towards_minus_x"},
    "segments": [{"length": 150.0, "EA": 4.0e8, "EI": 1.0e4, "outer_diameter": 0.25, "inner_diameter": 0.152,
                  "mass_per_length": 90.0}],
    "environment": {"water_depth": 50.0, "seabed": {"stiffness": 1.0e5}},
    "ends": {"bottom": {"x": 0.0, "y": 0.0, "z": 0.0}, "top": {"x": -110.0, "y": 45.0, "z": 0.0}}}


def test_the_end_angles_are_given_between_minus_and_plus_180_deg():
    """Leaving its anchor towards -x (phi = -180 deg) and rising, the riser's phi winds on along s
    to about -268.5 deg at the hang-off: the summary gives that tangent as +91.5 deg."""
    from analysis import scene_from_raw, solve_scene

    solution = solve_scene(scene_from_raw(TOWARDS_MINUS_X, "towards_minus_x.toml"))
    assert solution.result.success, solution.result.message
    raw = solution.profiles["phi_deg"]
    assert raw[-1] < -180.0          # the continuous angle, as profiles.csv keeps it
    for i, end in ((0, "bottom"), (-1, "top")):
        phi = solution.summary["ends"][end]["phi_deg"]
        assert -180.0 <= phi <= 180.0
        # the same tangent (II.15): equal to rounding (1e-12 of a unit vector's components)
        assert np.cos(np.radians(phi)) == pytest.approx(np.cos(np.radians(raw[i])), abs=1e-12)
        assert np.sin(np.radians(phi)) == pytest.approx(np.sin(np.radians(raw[i])), abs=1e-12)
    # the hang-off points up and back towards -x: 1.5 deg from the vertical
    assert solution.summary["ends"]["top"]["phi_deg"] == pytest.approx(
        90.0 + solution.summary["ends"]["top"]["from_vertical_deg"], abs=1e-9)


@pytest.mark.parametrize("scene", ["steel_catenary_riser", "cable"])
def test_the_curvature_alone_is_that_of_the_quantities(solved_scene, scene):
    """quantities.curvature (what the time series read at their points and the touchdown every
    output) is quantities(...)["curvature"] bit for bit: a rod's |(Omega_xi, Omega_eta)|, a cable's
    from its rhs rows, on each piece, on the riser (piece None) and from given slopes."""
    if scene == "cable":
        from verification.bench import dynamics as bench_dynamics
        solution = bench_dynamics.statics()    # the catenary cable of the dynamics benchmark (EI = 0)
    else:
        solution = solved_scene(scene)
    sp, sol = solution.setup, solution.result.sol
    for piece in [None, *range(sol.n_segments)]:
        a, b = (0.0, sp.scene.length) if piece is None else sol.segment_bounds(piece)
        s = np.linspace(a, b, 57)
        w = np.asarray(sol(s) if piece is None else sol.on_segment(piece, s))
        assert np.array_equal(quantities.curvature(sp, w, s, piece),
                              quantities.quantities(sp, w, s, piece)["curvature"])
        slopes = np.cos(w)            # any slopes: a cable's curvature reads them in place of its rhs
        assert np.array_equal(quantities.curvature(sp, w, s, piece, slopes),
                              quantities.quantities(sp, w, s, piece, slopes=slopes)["curvature"])
