"""A 3-D riser pointing along z is solved turned a quarter turn about the vertical (analysis.plan_turn):
the turn is exact, its outputs are in the scene's axes, and every analysis gives the numbers of the
same riser laid along x."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import analysis
from analysis import parse_scene, solve_scene
from analysis.motions import EndMotion
from analysis.plan_turn import (QUARTER, TurnedMotion, needs_turn, turn_matrix, turn_vector, user_angles,
                                user_positions, user_vectors)
from analysis.scene import Harmonic, MotionSpec
from examples import SUSPENDED_CABLE
from generated.rotation import rotation


def _cable(heading_deg: float) -> str:
    b = math.radians(heading_deg)
    return SUSPENDED_CABLE.format(name=f"cable_{heading_deg:g}", top_y=800.0).replace(
        "x = 1000.0\ny = 800.0\nz = 0.0", f"x = {1000.0 * math.cos(b)!r}\ny = 800.0\nz = {1000.0 * math.sin(b)!r}")


def test_the_quarter_turn_is_a_rotation_about_y_and_turns_back_exactly():
    assert np.array_equal(QUARTER @ QUARTER.T, np.eye(3)) and np.linalg.det(QUARTER) == 1.0
    assert np.array_equal(QUARTER @ np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))   # z -> x
    assert turn_vector((1.5, 2.0, None), 90.0) == (None, 2.0, -1.5)      # a free z becomes a free x
    assert turn_vector((None, 2.0, None), 30.0) == (None, 2.0, None)
    assert turn_vector((1.5, 2.0, None), 180.0) == (-1.5, 2.0, None)        # a half turn keeps which is free
    with pytest.raises(ValueError, match="both free or both given"):
        turn_vector((1.5, 2.0, None), 30.0)
    R = turn_matrix(30.0)
    assert np.allclose(R @ np.array([math.cos(math.radians(30.0)), 0.0, math.sin(math.radians(30.0))]),
                       [1.0, 0.0, 0.0], rtol=0, atol=1e-15)
    v = np.array([[1.25, -3.0], [2.0, 4.0], [-7.5, 0.5]])
    turned = QUARTER @ v
    assert np.array_equal(user_vectors(turned, 90.0), v)
    x, z = user_positions(turned[0], turned[2], 90.0)
    assert np.array_equal(x, v[0]) and np.array_equal(z, v[2])


@settings(max_examples=200, deadline=None)
@given(phi=st.floats(-3.1, 3.1), theta=st.floats(-1.5, 1.5), psi=st.floats(-3.1, 3.1))
def test_the_turned_models_angles_give_the_scenes_triad(phi, theta, psi):
    """Angles of a triad in the turned axes (C' = C Q^T) read back by user_angles give the triad C."""
    C = rotation(phi, theta, psi)
    Ct = C @ QUARTER.T
    t_phi = math.atan2(Ct[0, 1], Ct[0, 0])
    t_theta = math.atan2(-Ct[0, 2], math.hypot(Ct[0, 0], Ct[0, 1]))
    t_psi = math.atan2(Ct[1, 2], Ct[2, 2])
    # the turned angles must be a regular triple (the turn's purpose); near theta' = +-90 deg skip
    if abs(math.cos(t_theta)) < 1e-3:
        return
    back = user_angles(np.array([t_phi]), np.array([t_theta]), np.array([t_psi]), 90.0)
    C_back = rotation(*(float(a[0]) for a in back))
    # rounding of the atan2s and the products of sines: a few ulps of 1, hence 1e-12
    assert np.max(np.abs(C_back - C)) < 1e-12


@pytest.mark.parametrize("heading", [90.0, 80.0, 270.0])
def test_a_cable_along_z_solves_as_the_same_cable_along_x(heading):
    """The 1500 m suspended cable with its chord at ``heading``: in the turned axes the first two
    are the cable at 0 and -10 deg, which the seed's angles solve; its tensions are the cable's at 0
    deg (to the solver's tolerance 1e-6; the 90 and 270 deg turns are exact: equal to round-off), its
    top where the scene puts it."""
    base = solve_scene(parse_scene(_cable(0.0), "cable.toml")).summary
    scene = parse_scene(_cable(heading), "cable.toml")
    assert needs_turn(scene)
    solved = solve_scene(scene)
    out = solved.summary
    # turned by the chord's heading, in (-180, 180]
    assert solved.result.success and out["plan_turn_deg"] == pytest.approx(math.remainder(heading, 360.0)), out
    assert not any("singular" in w for w in out["warnings"]), out["warnings"]
    # the turned problem is the heading-0 one, its positions rounded (exactly so at 90 and 270 deg)
    rtol = 1e-12
    for end in ("bottom", "top"):
        assert out["ends"][end]["T_N"] == pytest.approx(base["ends"][end]["T_N"], rel=rtol), end
        assert out["ends"][end]["from_vertical_deg"] == pytest.approx(base["ends"][end]["from_vertical_deg"],
                                                                      abs=1e-6), end
    b = math.radians(heading)
    assert out["ends"]["top"]["position_m"] == pytest.approx([1000.0 * math.cos(b), 800.0, 1000.0 * math.sin(b)],
                                                             abs=1e-9)
    # the profiles: in the chord's vertical plane, in the scene's axes; off it by round-off after an
    # exact turn, else by the solver's tolerance 1e-6 of the positions' scale, 1000 m (measured 2.1e-6 m
    # at 80 deg)
    prof = solved.profiles
    across = -prof["x"] * math.sin(b) + prof["z"] * math.cos(b)
    assert np.max(np.abs(across)) < (1e-9 if heading % 90.0 == 0.0 else 1e-3)


#: A 10 m cantilever in air clamped at the origin with its tangent ``theta`` from the x-y plane towards z
#: (theta_deg = -80: 10 deg from z), weighing 10 N/m, EI = 1e4 N m^2.
CANTILEVER = """
[riser]
name = "cantilever"
[[segments]]
length = 10.0
EA = 1.0e9
EI = 1.0e4
outer_diameter = 0.05
mass_per_length = {mass!r}
[environment]
medium = "air"
[ends.bottom]
orientation = "clamped"
phi_deg = 0.0
theta_deg = {theta!r}
torsion = "fixed"
psi_deg = 0.0
[ends.top]
x = "free"
y = "free"
z = "free"
"""


def test_a_clamped_end_pointing_near_z_is_turned_with_its_angles():
    """The cantilever clamped 10 deg from z sags as the one clamped along x: its tip's drop and its
    root moment are the same (to the solver's tolerance), its tip lies in its clamp's vertical plane."""
    mass = 10.0 / 9.80665
    along_x = solve_scene(parse_scene(CANTILEVER.format(mass=mass, theta=0.0), "cantilever.toml"))
    scene = parse_scene(CANTILEVER.format(mass=mass, theta=-80.0), "cantilever.toml")
    assert needs_turn(scene)
    turned = solve_scene(scene)
    assert along_x.result.success and turned.result.success, turned.summary["message"]
    assert turned.summary["plan_turn_deg"] == pytest.approx(80.0, abs=1e-9)
    tip_x, tip_t = along_x.summary["ends"]["top"]["position_m"], turned.summary["ends"]["top"]["position_m"]
    # the drop w L^4 / (8 EI) = 1.25 m would be exact for small deflections; the two agree to the tol
    assert tip_t[1] == pytest.approx(tip_x[1], abs=1e-6), (tip_t, tip_x)
    assert math.hypot(tip_t[0], tip_t[2]) == pytest.approx(tip_x[0], abs=1e-6)
    b = math.radians(80.0)
    assert -tip_t[0] * math.sin(b) + tip_t[2] * math.cos(b) == pytest.approx(0.0, abs=1e-9)
    root_x, root_t = (s.summary["max_bending_moment"]["value"] for s in (along_x, turned))
    assert root_t == pytest.approx(root_x, rel=1e-6)
    # the root's angles read back in the scene's axes are the clamp's
    assert turned.profiles["theta_deg"][0] == pytest.approx(-80.0, abs=1e-9)
    assert turned.profiles["phi_deg"][0] == pytest.approx(0.0, abs=1e-9)


def test_a_motion_given_in_the_scenes_axes_is_read_in_the_turned_ones():
    """X'(t) = Q X(Q^T X0'), R' = Q R Q^T: surge and roll about a reference point off the end."""
    spec = MotionSpec(harmonics=(Harmonic("surge", 2.0, 10.0), Harmonic("roll", 0.05, 12.0, 0.3),
                                 Harmonic("pitch", 0.03, 9.0)), ramp=0.0, reference_point=(5.0, 20.0, -3.0))
    plain, turned = EndMotion(spec), TurnedMotion(EndMotion(spec), 90.0)
    x0 = np.array([1.0, 18.0, 4.0])
    for t in (0.0, 1.3, 7.7):
        assert np.allclose(turned.position(t, QUARTER @ x0), QUARTER @ plain.position(t, x0), rtol=0, atol=1e-14)
        assert np.allclose(turned.velocity(t, QUARTER @ x0), QUARTER @ plain.velocity(t, x0), rtol=0, atol=1e-14)
        assert np.allclose(turned.rotation(t), QUARTER @ plain.rotation(t) @ QUARTER.T, rtol=0, atol=1e-15)
    assert set(turned.moved_components(QUARTER @ x0)) == {"x", "y", "z"}
    only_surge = TurnedMotion(EndMotion(MotionSpec(harmonics=(Harmonic("surge", 1.0, 10.0),))), 90.0)
    assert only_surge.moved_components(QUARTER @ x0) == ("z",)   # the scene's x is the turned -z
    oblique = TurnedMotion(EndMotion(MotionSpec(harmonics=(Harmonic("surge", 1.0, 10.0),))), 30.0)
    assert oblique.moved_components(x0) == ("x", "z")


def test_modes_of_a_cable_along_z_are_those_of_the_cable_along_x():
    """In-plane and out-of-plane periods of the cable at 90 deg are the planar cable's (with its
    out-of-plane modes), the directions named in the scene's axes."""
    along_z = analysis.scene_modes(parse_scene(_cable(90.0), "cable.toml"), n_modes=4, degree=24,
                                   estimate_error=False)
    along_x = analysis.scene_modes(parse_scene(_cable(0.0), "cable.toml"), n_modes=4, degree=24,
                                   estimate_error=False, out_of_plane=True)
    assert along_z.success and along_x.success
    swap = {"x": "z", "z": "x", "y": "y"}
    for mz, mx in zip(along_z.modes, along_x.modes):
        # the same discretised problem with the axes permuted: equal to the eigen-solver's rounding
        assert mz.period == pytest.approx(mx.period, rel=1e-9)
        assert mz.direction == swap[mx.direction], (mz.direction, mx.direction)
    s = np.linspace(0.0, 1500.0, 7)
    assert np.allclose(along_z.static_positions(s)[2], along_x.static_positions(s)[0], rtol=0, atol=1e-9)


def test_a_catenary_riser_surging_along_z_has_the_tensions_of_the_one_along_x():
    """The SCR in a current, turned 90 deg about the vertical with its surge: the top and anchor
    tension histories are the unturned run's (the quarter turn is exact and the 1 um cross motion's
    sign, which differs, acts at second order, 1e-13: the two runs take the same steps and the
    differences are Newton's); the states come back in the scene's axes."""
    from verification.builders import time_domain as td

    plain = analysis.simulate_scene(td.scr_scene("3d", 1e-3, True))
    rotated_text = td.scr_text([("sway", td.SURGE["amplitude"]), ("surge", td.SWAY_3D)], 1e-3, 90.0)
    scene = analysis.parse_scene(rotated_text, str(td.SCR_FILE))
    scene = analysis.scene_with_value(scene, "ends.top.x", 0.0)
    scene = analysis.scene_with_value(scene, "ends.top.z", td.SCR_TOP_X)
    turned = analysis.simulate_scene(scene)
    assert plain.success and turned.success, turned.message
    assert turned.scene.plan_turn == 90.0
    # the same warnings (here the top's drift at tol 1e-3, the same in both), the drift in the scene's axes
    summaries = [analysis.simulation_summary(r) for r in (plain, turned)]
    assert summaries[1]["warnings"] == summaries[0]["warnings"]
    assert summaries[1]["top_position_drift_m"] == pytest.approx(summaries[0]["top_position_drift_m"], rel=1e-6)
    assert turned.result.steps == plain.result.steps
    Tp, Tt = np.asarray(plain.history["T"]), np.asarray(turned.history["T"])
    assert np.max(np.abs(Tp - Tt)) < 1e-9 * np.max(np.abs(Tp))
    st_ = turned.module.STATE_INDEX
    # the turned run's top in the scene's axes: at (0, y, x_plain), its sway the plain run's surge
    assert np.allclose(turned.states[:, st_["z"], -1], plain.states[:, st_["x"], -1], rtol=0, atol=1e-6)
    assert np.allclose(turned.record.channels["top_z_m"], plain.record.channels["top_x_m"], rtol=0, atol=1e-6)


def test_the_quarter_turn_cases_are_registered_and_the_statics_one_holds():
    from verification.cases import invariance
    from verification.registry import cases, within_tolerance

    names = {c.name: c for c in cases()}
    assert names["invariance.quarter_turn"].quick and not names["invariance.time.quarter_turn"].quick
    records = invariance.quarter_turn_case()
    assert len(records) == len(invariance.QUARTER_TURN_NUMBERS)
    for m in records:
        # measured 0 (the turn is exact); the tolerance's reason is in the record
        assert within_tolerance(m.value, 0.0, m.tolerance, relative=False, sense="at_most"), (m.metric, m.value)
        assert m.details["plan_turn_deg"] == 90.0


def _regular_wave_scene(heading_deg: float, folder) -> "analysis.Scene":
    """scenes/steel_catenary_riser_regular_wave.toml (a vessel moved by its RAOs in a regular wave, the
    wave loads on the riser) for 5 s, planar as given (0) or turned 90 deg about the vertical with its
    vessel, its RAO origin and its wave (90)."""
    from examples import SCENES

    text = (SCENES / "steel_catenary_riser_regular_wave.toml").read_text(encoding="utf-8")
    text = text.replace('rao_file = "rao/', f'rao_file = "{SCENES / "rao"}/').replace("duration = 60.0 ", "duration = 5.0 ")
    if heading_deg == 90.0:
        for old, new in (("x = 1200.0\ny = 980.0\nz = 0.0", "x = 0.0\ny = 980.0\nz = 1200.0"),
                         ("rao_origin = [1220.0, 1000.0, 0.0]", "rao_origin = [0.0, 1000.0, 1220.0]"),
                         ("heading_deg = 0.0 ", "heading_deg = 90.0 "),
                         ("direction_deg = 180.0 ", "direction_deg = 270.0 ")):
            assert text.count(old) == 1, old
            text = text.replace(old, new)
    path = folder / f"regular_wave_{heading_deg:g}.toml"
    path.write_text(text, encoding="utf-8")
    return analysis.load_scene(path)


def test_a_vessel_in_a_wave_turned_about_the_vertical_moves_the_riser_as_unturned(tmp_path):
    """The SCR hung from a vessel in head seas, all of it turned 90 deg: the vessel's RAO motion (given
    in the scene's axes, read turned) and the wave loads give the planar run's top tension history; the
    3-D model about the same statics, so to Newton's size (measured 2.1e-14 of the largest tension;
    the hang-off's path 9e-13 m apart)."""
    planar = analysis.simulate_scene(_regular_wave_scene(0.0, tmp_path))
    turned = analysis.simulate_scene(_regular_wave_scene(90.0, tmp_path))
    assert planar.success and turned.success, turned.message
    assert planar.info["planar"] and not turned.info["planar"] and turned.scene.plan_turn == 90.0
    a, b = planar.record.channels["top_T_N"], turned.record.channels["top_T_N"]
    assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(a)), float(np.max(np.abs(a - b)))
    # the hang-off's path in the scene's axes: the planar run's x is the turned run's z
    assert np.allclose(turned.record.channels["top_z_m"], planar.record.channels["top_x_m"], rtol=0, atol=1e-6)
