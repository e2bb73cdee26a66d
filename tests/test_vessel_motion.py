"""Prescribed vessel motions as a rigid-body motion of the hang-off: X = X_ref + u + R (X0 - X_ref)
(analysis.motions), the turned triad of a clamped end, `riser simulate` of a pinned top offset from
the vessel's motion origin under pitch, and the motions an end cannot take refused in one line."""
from __future__ import annotations

import dataclasses
import io
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import analysis
from analysis.messages import SceneError
from analysis.motions import angular_velocity, end_motion, turned_angles, vessel_rotation
from analysis.simulation import motion_refusals, prescribed_end_position, static_end_positions
from generated.rotation import rotation as euler_rotation
from riser.cli import run

from examples import SMALL

TOP = np.array([80.0, 80.0, 0.0])
#: The vessel's motion origin of the pitch runs: 10 m inboard of and 15 m above the hang-off.
REFERENCE = (70.0, 95.0, 0.0)

PITCH = """
[dynamics]
duration = {duration}
output_interval = 0.05
[dynamics.top_motion]
ramp = 2.0
{reference}
[[dynamics.top_motion.harmonics]]
dof = "pitch"
amplitude = 3.0
period = 6.0
"""


def _small(extra: str = "", top_y: str = "80.0", top_extra: str = "") -> str:
    return SMALL.format(top_y=top_y, top_extra=top_extra) + extra


def _motion_scene(harmonics: list[tuple[str, float, float]], reference=None):
    rows = "".join(f'[[dynamics.top_motion.harmonics]]\ndof = "{d}"\namplitude = {a!r}\nperiod = {p!r}\n'
                   for d, a, p in harmonics)
    ref = "" if reference is None else f"reference_point = [{', '.join(repr(float(v)) for v in reference)}]\n"
    return analysis.parse_scene(_small(f"\n[dynamics]\n[dynamics.top_motion]\n{ref}{rows}"), "small.toml")


# --------------------------------------------------------------------------- the rigid-body formula
@pytest.mark.parametrize("dof, axis", [("roll", (1.0, 0.0, 0.0)), ("yaw", (0.0, 1.0, 0.0)),
                                       ("pitch", (0.0, 0.0, 1.0))])
def test_one_rotation_moves_the_end_as_the_rotation_of_its_arm(dof, axis):
    motion = end_motion(_motion_scene([(dof, 7.0, 9.0), ("heave", 1.5, 11.0)], REFERENCE), "top")
    arm = TOP - np.array(REFERENCE)
    for t in (0.8, 3.1, 6.4):
        angle = motion.value(dof, t)
        u = np.array([0.0, motion.value("heave", t), 0.0])
        # independent of analysis.motions: scipy's rotation about the axis by the angle (Rodrigues)
        R = Rotation.from_rotvec(angle * np.array(axis)).as_matrix()
        wanted = np.array(REFERENCE) + u + R @ arm
        # both are a few products of sines and cosines of O(1) numbers times ~20 m: round-off ~1e-14 m
        assert np.abs(motion.position(t, TOP) - wanted).max() < 1e-12
        h = 1e-5
        rate = (motion.position(t + h, TOP) - motion.position(t - h, TOP)) / (2 * h)
        # central difference of an O(1 rad / 9 s) motion: truncation ~ |X'''| h^2 / 6 ~ 1e-11 m/s,
        # round-off ~ 1e-16 * 100 m / 1e-5 s ~ 1e-9 m/s
        assert np.abs(motion.velocity(t, TOP) - rate).max() < 1e-7


def test_the_rotations_compose_as_yaw_pitch_roll_and_agree_with_theta_cross_r_when_small():
    angles = {"roll": 0.3, "yaw": -0.2, "pitch": 0.5}
    # scipy's intrinsic Y-Z-X sequence: about the vertical y, then the once-turned z, then the twice-turned x
    wanted = Rotation.from_euler("YZX", [angles["yaw"], angles["pitch"], angles["roll"]]).as_matrix()
    assert np.abs(vessel_rotation(angles) - wanted).max() < 1e-14  # round-off of 3x3 products
    motion = end_motion(_motion_scene([("roll", 1e-3, 5.0), ("yaw", 1e-3, 7.0), ("pitch", 1e-3, 9.0)],
                                      REFERENCE), "top")
    arm = TOP - np.array(REFERENCE)
    t = 1.3
    theta = np.array([motion.value("roll", t), motion.value("yaw", t), motion.value("pitch", t)])
    rest = np.linalg.norm(motion.position(t, TOP) - TOP - np.cross(theta, arm))
    # the linear RAO displacement theta x r; the rest is the second-order remainder of
    # R - I - [theta]_x, at most (sum |theta_i|)^2 / 2 |r| for the product of three rotations
    # (measured 8.1e-9 m, beside the bound 2.0e-8 m and the linear part 4.9e-4 m)
    bound = 0.5 * np.abs(theta).sum() ** 2 * np.linalg.norm(arm)
    assert 0.01 * bound < rest < bound, f"remainder {rest:.3g} m, bound {bound:.3g} m"


def test_a_turned_triad_solves_C_of_its_angles_equals_C0_R_transposed():
    rng = np.random.default_rng(12)
    for _ in range(20):
        angles0 = tuple(rng.uniform([-3.0, -1.2, -3.0], [3.0, 1.2, 3.0]))
        motion = end_motion(_motion_scene([("roll", 20.0, 5.0), ("yaw", 25.0, 7.0), ("pitch", 15.0, 9.0)]), "top")
        t = float(rng.uniform(0.0, 9.0))
        phi, theta, psi = turned_angles(motion, t, angles0)
        C0 = euler_rotation(*angles0)
        # atan2 of products of the entries: round-off ~1e-15
        assert np.abs(euler_rotation(phi, theta, psi) - C0 @ motion.rotation(t).T).max() < 1e-12
        # the body angular velocity of the turned triad, from C_t C^T (II.37-II.39: omega = [C_t C^T]_(12, 20, 01)),
        # is C Omega, Omega the vessel's inertial angular velocity
        h = 1e-6
        Cp, Cm = (euler_rotation(*turned_angles(motion, t + d, angles0)) for d in (h, -h))
        C = euler_rotation(phi, theta, psi)
        W = (Cp - Cm) / (2 * h) @ C.T
        omega = np.array([W[1, 2], -W[0, 2], W[0, 1]])
        a = {d: motion.value(d, t) for d in ("roll", "yaw", "pitch")}
        r = {d: motion.rate(d, t) for d in ("roll", "yaw", "pitch")}
        # central differences, h = 1e-6 s: truncation ~1e-12, round-off ~1e-16 / 1e-6 ~ 1e-10 rad/s
        assert np.abs(omega - C @ angular_velocity(a, r)).max() < 1e-8


# --------------------------------------------------------------------------- riser simulate
def test_a_pinned_top_off_the_reference_point_follows_the_pitching_vessel(tmp_path):
    path = tmp_path / "pitch.toml"
    reference = f"reference_point = [{', '.join(map(repr, REFERENCE))}]"
    path.write_text(_small(PITCH.format(duration=2.0, reference=reference)), encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    code = run(["simulate", str(path), "--out", str(tmp_path / "out"), "--no-plot", "--json"], out, err)
    assert code == 0, err.getvalue()
    rows = np.loadtxt(tmp_path / "out" / "channels.csv", delimiter=",", skiprows=1)
    header = (tmp_path / "out" / "channels.csv").read_text().splitlines()[0].split(",")
    scene = analysis.load_scene(path)
    x0 = np.array([80.0, 80.0, 0.0])
    wanted = np.array([prescribed_end_position(scene, "top", x0)(t) for t in rows[:, 0]])
    got = np.column_stack([rows[:, header.index(f"top_{c}_m")] for c in "xyz"])
    moved = np.abs(wanted - x0).max()
    # 3 deg (ramped) about a point 18 m away: the hang-off moves up to 0.72 m
    assert moved > 0.5, f"the top moved only {moved:.3g} m"
    # its velocity is prescribed and its position integrated by the scheme: measured 4.6e-6 m
    # at tol 1e-4 over 2 s; 1e-4 m is 1.4e-4 of the motion
    assert np.abs(got - wanted).max() < 1e-4, f"top position off by {np.abs(got - wanted).max():.3g} m"


def test_a_pitch_about_the_end_itself_changes_nothing():
    reference = "reference_point = [80.0, 80.0, 0.0]"
    sim = analysis.simulate_scene(analysis.parse_scene(_small(PITCH.format(duration=1.0, reference=reference)),
                                                       "small.toml"))
    assert sim.success, sim.message
    T = sim.history["T"]
    # a pinned end turned about itself: the flex joint takes the rotation; the riser stays at its
    # static state to Newton's tolerance (1e-10 scaled) and round-off, as with no motion
    assert np.abs(T - T[0]).max() / np.abs(T[0]).max() < 1e-8
    assert np.abs(sim.history["x"] - sim.history["x"][0]).max() < 1e-8


def test_static_end_positions_are_the_solved_ones():
    scene = analysis.parse_scene(_small(), "small.toml")
    x0 = static_end_positions(analysis.solve_scene(scene))
    # the ends' positions are boundary conditions: held to Newton's tolerance
    assert np.abs(x0["top"] - TOP).max() < 1e-8 and np.abs(x0["bottom"]).max() < 1e-8


# --------------------------------------------------------------------------- refusals
FREE_Y_TOP = dict(top_y='"free"', top_extra="force = [0.0, 45000.0, 0.0]")


@pytest.mark.parametrize("text, message", [
    (_small(PITCH.format(duration=1.0, reference="reference_point = [70.0, 95.0, 0.0]"), **FREE_Y_TOP),
     "dynamics.top_motion: pitch cannot move the top end: about dynamics.top_motion.reference_point they move "
     "its y, but ends.top.y is free"),
    (_small('\n[dynamics]\nduration = 1.0\n[dynamics.top_motion]\n[[dynamics.top_motion.harmonics]]\n'
            'dof = "heave"\namplitude = 1.0\nperiod = 5.0\n', **FREE_Y_TOP),
     "dynamics.top_motion: heave cannot move the top end: it needs a fixed y"),
])
def test_motions_an_end_cannot_take_are_one_line_errors(text, message):
    with pytest.raises(SceneError) as err:
        analysis.simulate_scene(analysis.parse_scene(text, "small.toml"))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_free_end_cannot_be_turned():
    # an end free in x, y and z cannot be a scene's only end without a fixed position at the other,
    # but its refusal is read from the motion and the end alone, before any statics
    scene = _motion_scene([("roll", 1.0, 5.0)])
    free_top = dataclasses.replace(scene, top=dataclasses.replace(scene.top, position=(None, None, None)))
    assert motion_refusals(free_top, "top", TOP) == [
        'roll cannot move the top end: it is free (ends.top.orientation = "pinned" and no fixed position): '
        'a rotation needs a clamped end or a fixed position']
    assert motion_refusals(scene, "top", TOP) == []


# --------------------------------------------------------------------------- a clamped end in 3-D

def test_a_clamped_top_under_yaw_gets_the_turned_triad_in_the_3d_model():
    # The 3-D problem is built as `riser simulate` builds it (yaw takes the planar scene to the 3-D
    # model about its planar statics) and its end conditions are checked at the turned triad; this
    # small scene's 3-D integration is not run here (its out-of-plane dynamics need steps far
    # below a millisecond, minutes of wall time).
    text = _small('\n[dynamics]\nduration = 1.0\n[dynamics.top_motion]\nramp = 2.0\n'
                  '[[dynamics.top_motion.harmonics]]\ndof = "yaw"\namplitude = 5.0\nperiod = 8.0\n')
    phi0 = 67.7
    text = text.replace('z = 0.0\norientation = "pinned"\ntorsion = "free"',
                        f'z = 0.0\norientation = "clamped"\nphi_deg = {phi0}\ntheta_deg = 0.0\n'
                        f'torsion = "fixed"\npsi_deg = 0.0')
    scene = analysis.parse_scene(text, "small_clamped.toml")
    statics = analysis.solve_scene(scene)
    setup = analysis.dynamic_setup(scene, statics, analysis.simulation_settings(scene))
    assert not setup.planar and "z" in setup.module.STATE_INDEX
    st = setup.module.STATE_INDEX
    rows = {bc.label.split("(")[0]: bc for bc in setup.problem.bcs if bc.label.endswith("(b) = 0 + motion(t)")
            or bc.label.startswith("phi(b)")}
    assert set(rows) == {"phi", "theta", "psi"}, [bc.label for bc in setup.problem.bcs]
    w = setup.w0(np.array([0.0, scene.length]))
    wa, wb = w[:, 0].copy(), w[:, 1].copy()
    motion = end_motion(scene, "top")
    t0 = np.array([math.cos(math.radians(phi0)), math.sin(math.radians(phi0)), 0.0])
    for t in (0.7, 1.5, 3.0):
        yaw = motion.value("yaw", t)
        assert abs(yaw) > 0.01
        # the tangent turned about the vertical y by scipy's rotation, independent of analysis.motions
        wanted = Rotation.from_rotvec([0.0, yaw, 0.0]).apply(t0)
        turned = turned_angles(motion, t, (math.radians(phi0), 0.0, 0.0))
        wb[[st["phi"], st["theta"], st["psi"]]] = turned
        tangent = euler_rotation(*turned)[0]
        # atan2 and three products of sines and cosines: round-off
        assert np.abs(tangent - wanted).max() < 1e-12
        for name, bc in rows.items():
            # the prescribed-angle rows hold at the turned triad (round-off of the angles ~1e-16 rad)
            assert abs(bc.residual(wa, wb, t)) < 1e-12, f"{name}(b) at t = {t}"
        # and not at the static one: the rows move with the yaw
        assert abs(rows["theta"].residual(wa, w[:, 1], t)) > 0.1 * abs(yaw) * t0[0]


# --------------------------------------------------------------------------- a tensioner-held top
TENSIONER = """
[dynamics]
duration = 2.0
output_interval = 0.05
[dynamics.top_motion]
ramp = 2.0
[[dynamics.top_motion.harmonics]]
dof = "surge"
amplitude = 2.0
period = 6.0
"""


def test_a_tensioner_held_top_follows_the_surging_vessel_and_keeps_its_vertical_force():
    """A top held in x and z by the vessel and in y by a tensioner's force: its velocity along x and z
    takes the place of their positions (analysis.simulation.inertial_velocity_conditions).  Held by
    the positions alone, a 1180 m top-tensioned riser in 3 m surge stopped at t = 0.67 s (the steps
    halved to 3e-9 s), and this one at its first steps."""
    # the small line made a vertical top-tensioned riser: its top right above the anchor
    text = _small(TENSIONER, top_y='"free"', top_extra="force = [0.0, 2.0e5, 0.0]").replace("x = 80.0", "x = 0.0")
    scene = analysis.parse_scene(text, "tensioned.toml")
    sim = analysis.simulate_scene(scene)
    assert sim.success, sim.message
    t = np.asarray(sim.times)
    wanted = np.array([prescribed_end_position(scene, "top", np.zeros(3))(tau)[0] for tau in t])
    got = sim.history["x"][:, -1]
    assert np.abs(wanted).max() > 0.9, "the ramped surge should move the top ~1 m in 2 s"
    # the velocity is held and the position integrated by the scheme: measured 2.0e-4 m over 4 s at
    # the default tol 1e-4; 1e-3 m is 5e-4 of the motion
    assert np.abs(got - wanted).max() < 1e-3, f"top x off by {np.abs(got - wanted).max():.3g} m"
    assert np.abs(sim.history["z"][:, -1]).max() < 1e-6
    angles = [np.radians(sim.history[f"{a}_deg"][:, -1]) for a in ("phi", "theta", "psi")]
    t_y = np.array([euler_rotation(*abc)[0, 1] for abc in zip(*angles)])
    vertical = sim.history["T"][:, -1] * t_y
    # the tensioner's force is the top's vertical effective force; T t_y leaves out the pinned top's
    # shear (EI times the curvature's slope, ~1e-5 of T here): measured within 7e-5 of 2e5 N
    assert np.abs(vertical - 2.0e5).max() < 1e-3 * 2.0e5, f"{vertical.min():.6g} .. {vertical.max():.6g} N"


@pytest.mark.parametrize("heading, dofs", [(0.0, ("surge", "heave")), (0.7, ("surge", "sway", "heave")),
                                           (0.7, ("surge", "pitch"))])
def test_positions_over_an_array_of_times_are_position_at_each(heading, dofs):
    """EndMotion.positions (the vectorised sampling of a run's excursion) gives position(t) at
    every time: bit for bit where only translations move (the same sums, term by term), and with
    rotations, which it composes per time, the same calls."""
    from analysis.motions import EndMotion
    from analysis.scene import Harmonic, MotionSpec

    harmonics = tuple(Harmonic(dof=d, amplitude=1.0 + 0.3 * k, period=7.0 + k, phase=0.4 * k)
                      for k, d in enumerate(dofs)) + (Harmonic(dof=dofs[0], amplitude=0.2, period=3.1, phase=1.0),)
    series_times = (1.0, 4.0, 9.0, 15.0)
    spec = MotionSpec(harmonics=harmonics, series_times=series_times, series=(("heave", (0.0, 0.5, -0.2, 0.1)),),
                      ramp=5.0, reference_point=(70.0, 95.0, 0.0), heading=heading)
    motion = EndMotion(spec)
    times = np.linspace(0.0, 20.0, 401)            # before, across and after the ramp and the series
    expected = np.array([motion.position(float(t), TOP) for t in times])
    assert np.array_equal(motion.positions(times, TOP), expected)


def test_the_unramped_values_kept_per_time_are_the_computed_ones_and_stay_few():
    """EndMotion._unramped keeps the last (dof, t) values (a step reads each several times): what it
    returns, times revisited in any order, is what _unramped_at computes, and it keeps at most
    UNRAMPED_MEMO of them."""
    from analysis.motions import UNRAMPED_MEMO, EndMotion
    from analysis.scene import Harmonic, MotionSpec

    motion = EndMotion(MotionSpec(harmonics=(Harmonic(dof="surge", amplitude=2.0, period=9.0, phase=0.3),
                                             Harmonic(dof="heave", amplitude=1.0, period=6.0, phase=0.0)),
                                  ramp=3.0, heading=0.4))
    times = [0.5, 1.25, 0.5, 7.0, 1.25, 30.0] * 5
    for t in times:
        for dof in ("surge", "heave", "sway"):
            assert motion._unramped(dof, t) == motion._unramped_at(dof, t)
    assert len(motion.__dict__["_unramped_memo"]) <= UNRAMPED_MEMO
