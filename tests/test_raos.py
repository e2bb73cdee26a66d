"""Vessel motions from RAOs (analysis/raos.py): the CSV reader, the interpolation, the rigid-body motion of the
hang-off in a regular wave and an irregular sea, and the [vessel] table's errors."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import analysis
from analysis.messages import SceneError, Where
from analysis.motions import ramp
from analysis.raos import read_rao_table
from solvers.dispersion import wavenumber

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "scenes" / "rao" / "semi_sub_example.csv"
SCR = (ROOT / "scenes" / "steel_catenary_riser.toml").read_text(encoding="utf-8")
WHERE = Where("scene.toml")
G = 9.80665


def table_text(columns: dict[str, tuple[float, float]], omegas=(0.2, 3.0), headings=(0.0, 360.0)) -> str:
    """A frequency_rad_s table with every (omega, heading) row carrying the same (amplitude, phase_deg) per dof."""
    names = [n for dof in columns for n in (f"{dof}_{'deg' if dof in ('roll', 'yaw', 'pitch') else 'm'}_per_m",
                                              f"{dof}_phase_deg")]
    rows = [",".join(["frequency_rad_s", "heading_deg", *names])]
    for w in omegas:
        for h in headings:
            rows.append(",".join(f"{v!r}" for v in (w, h, *(x for pair in columns.values() for x in pair))))
    return "\n".join(rows) + "\n"


def scene_with(tmp_path: Path, rao: str, waves: str, vessel: str = "", extra: str = "", ramp: float | None = 0.0):
    """The SCR with the RAO table ``rao``, the sea ``waves`` and a [vessel] (``ramp``: the vessel's, 0 so
    that the rigid-body checks compare the unramped motion; None: the key left out)."""
    (tmp_path / "rao.csv").write_text(rao, encoding="utf-8")
    file = "" if "rao_file" in vessel else 'rao_file = "rao.csv"\n'
    vessel = vessel if ramp is None else vessel + f"\nramp = {ramp!r}"
    text = (SCR + f"\n[environment.waves]\n{waves}\n[vessel]\n{file}"
            f"rao_origin = [1180.0, 1000.0, 15.0]\n{vessel}\n{extra}")
    return analysis.parse_scene(text, str(tmp_path / "scene.toml"))


REGULAR = "height = 6.0\nperiod = 10.0\ndirection_deg = 30.0\nphase_deg = 40.0"
TIMES = (3.0, 7.7, 12.5, 21.0, 33.3)


def eta_at(x: float, z: float, t: float, H=6.0, T=10.0, direction=30.0, phase=40.0, depth=1000.0) -> float:
    """The regular wave's elevation (scenes/README.md, [environment.waves]) written out afresh."""
    w = 2.0 * math.pi / T
    k = float(wavenumber(w, depth, G))
    b = math.radians(direction)
    return 0.5 * H * math.cos(k * (x * math.cos(b) + z * math.sin(b)) - w * t + math.radians(phase))


def rodrigues(axis, angle: float) -> np.ndarray:
    """The rotation by ``angle`` about the unit vector ``axis``, (3, 3), by Rodrigues' formula."""
    n = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


# --------------------------------------------------------------------------- the reader
def test_example_table_reads():
    table = read_rao_table(EXAMPLE, "vessel.rao_file", WHERE)
    assert len(table.omega) == 8 and table.heading_deg == (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0, 360.0)
    assert table.dofs == ("surge", "heave", "sway", "roll", "yaw", "pitch")
    assert np.all(np.diff(table.omega) > 0.0)
    # the 10 s, 180 deg row: pitch 0.0227979... deg/m is read in rad/m
    amp = dict(table.amplitude)["pitch"]
    i = int(np.argmin(np.abs(np.asarray(table.omega) - 2.0 * math.pi / 10.0)))
    row = next(line for line in EXAMPLE.read_text().splitlines() if line.startswith("10,180,"))
    assert amp[i][4] == pytest.approx(math.radians(float(row.split(",")[12])), rel=1e-12)


@pytest.mark.parametrize("text, where", [
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,0,x,0\n", "line 3, column 3 (heave_m_per_m)"),
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,0,-1,0\n", "line 3, column 3"),
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,400,1,0\n", "line 3, column 2"),
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,0,1\n", "line 3: expected 4 columns"),
    ("period_s,heading_deg,heav_m_per_m,heave_phase_deg\n10,0,1,0\n", "line 1, column 3: unknown column"),
    ("period,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n", "line 1, column 1"),
    ("period_s,heading_deg,heave_m_per_m\n10,0,1\n", "heave_m_per_m without heave_phase_deg"),
    ("# a comment\nperiod_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n10,0,1,0\n",
     "line 4: period_s = 10, heading_deg = 0 already given on line 3"),
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n10,90,1,0\n12,0,1,0\n",
     "no row for period_s = 12, heading_deg = 90"),
    ("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n", "at least two frequencies"),
])
def test_bad_tables_one_line(tmp_path, text, where):
    file = tmp_path / "bad.csv"
    file.write_text(text, encoding="utf-8")
    with pytest.raises(SceneError) as err:
        read_rao_table(file, "vessel.rao_file", WHERE)
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"scene.toml: vessel.rao_file: {file}") and where in message


def test_a_spreadsheets_byte_order_mark_and_line_ends_are_read(tmp_path):
    # a spreadsheet's "CSV UTF-8" export starts with U+FEFF and ends its lines with CR LF: the same table
    text = "period_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,0,2,0\n"
    plain, exported = tmp_path / "plain.csv", tmp_path / "exported.csv"
    plain.write_text(text, encoding="utf-8")
    exported.write_bytes(("\ufeff" + text.replace("\n", "\r\n")).encode("utf-8"))
    a, b = (read_rao_table(f, "vessel.rao_file", WHERE) for f in (exported, plain))
    assert (a.omega, a.heading_deg, a.amplitude, a.phase) == (b.omega, b.heading_deg, b.amplitude, b.phase)


def test_a_table_that_is_not_utf8_is_one_line(tmp_path):
    file = tmp_path / "latin1.csv"
    file.write_bytes("# heading in \u00b0\nperiod_s,heading_deg,heave_m_per_m,heave_phase_deg\n10,0,1,0\n12,0,1,0\n"
                     .encode("latin-1"))
    with pytest.raises(SceneError) as err:
        read_rao_table(file, "vessel.rao_file", WHERE)
    assert "\n" not in str(err.value) and "vessel.rao_file" in str(err.value) and "UTF-8" in str(err.value)


# --------------------------------------------------------------------------- interpolation
def test_interpolation_linear_in_frequency_and_heading(tmp_path):
    file = tmp_path / "t.csv"
    file.write_text("frequency_rad_s,heading_deg,heave_m_per_m,heave_phase_deg\n"
                    "0.5,0,1.0,170\n0.5,90,3.0,10\n1.0,0,2.0,-170\n1.0,90,5.0,30\n", encoding="utf-8")
    table = read_rao_table(file, "vessel.rao_file", WHERE)
    amp, phase = table.interpolate([0.5, 0.75, 0.75, 1.0, 0.6, 0.4, 1.2], [0.0, 0.0, 45.0, 90.0, 90.0, 0.0, 0.0])["heave"]
    assert amp[:5] == pytest.approx([1.0, 1.5, 0.5 * (1.5 + 4.0), 5.0, 3.4], rel=1e-14)
    # 170 -> -170 deg unwraps to 170 -> 190: the midpoint is 180, not 0
    assert math.degrees(phase[1]) == pytest.approx(180.0, abs=1e-12)
    # at 0.75 rad/s: 180 deg at heading 0 and 20 deg at 90; halfway the short way round, 100 deg
    assert math.degrees(phase[2]) % 360.0 == pytest.approx(100.0, abs=1e-12)
    assert math.degrees(phase[4]) == pytest.approx(14.0, abs=1e-12)
    assert amp[5] == 0.0 and amp[6] == 0.0   # outside the table's frequencies: no motion
    assert table.covers_heading(45.0) == 45.0 and table.covers_heading(-300.0) == pytest.approx(60.0)
    assert table.covers_heading(120.0) is None


def test_a_zero_amplitudes_phase_does_not_steer_the_interpolation(tmp_path):
    # Sway in head seas is zero, and the table's phase there is any number (the example's -90 deg);
    # between 180 deg (zero) and 225 deg (0.2 m/m at +90 deg) the sway grows from zero with the
    # 225 deg phase, as the complex RAO interpolated linearly gives.  Interpolated on amplitude and
    # phase the meaningless -90 deg turned it through -180 deg at 202.5 deg instead.  Likewise in
    # frequency, between a row of zero amplitude and one of 0.4 m/m at 30 deg.
    file = tmp_path / "t.csv"
    file.write_text("frequency_rad_s,heading_deg,sway_m_per_m,sway_phase_deg\n"
                    "0.5,180,0.0,-90\n0.5,225,0.2,90\n1.0,180,0.0,-90\n1.0,225,0.4,30\n", encoding="utf-8")
    table = read_rao_table(file, "vessel.rao_file", WHERE)
    amp, phase = table.interpolate([0.5, 0.5, 1.0], [202.5, 190.0, 200.0])["sway"]
    complex_rao = [0.5 * 0.2 * np.exp(0.5j * math.pi), (10.0 / 45.0) * 0.2 * np.exp(0.5j * math.pi),
                   (20.0 / 45.0) * 0.4 * np.exp(1j * math.radians(30.0))]
    assert amp * np.exp(1j * phase) == pytest.approx(complex_rao, rel=1e-13, abs=1e-15)
    file.write_text("frequency_rad_s,heading_deg,heave_m_per_m,heave_phase_deg\n"
                    "0.5,0,0.0,-120\n1.0,0,0.4,30\n", encoding="utf-8")
    amp, phase = read_rao_table(file, "vessel.rao_file", WHERE).interpolate([0.75], [0.0])["heave"]
    assert amp[0] * np.exp(1j * phase[0]) == pytest.approx(0.2 * np.exp(1j * math.radians(30.0)), rel=1e-13)


# --------------------------------------------------------------------------- rigid-body motion
@pytest.mark.parametrize("lead", [0.0, 90.0, -35.0])
def test_pure_heave_is_the_elevation_at_the_origin(tmp_path, lead):
    scene = scene_with(tmp_path, table_text({"heave": (0.8, lead)}), REGULAR, ramp=20.0)
    motion = analysis.end_motion(scene, "top")
    x0 = np.array(scene.top.position, dtype=float)
    w = 2.0 * math.pi / 10.0
    for t in TIMES:
        # phase lead phi: the heave now is 0.8 times the elevation at the RAO origin phi / omega later
        expected = x0 + np.array([0.0, 0.8 * ramp(t, 20.0) * eta_at(1180.0, 15.0, t + math.radians(lead) / w), 0.0])
        assert np.max(np.abs(motion.position(t, x0) - expected)) < 1e-12 * 1200.0


@pytest.mark.parametrize("dof, axis", [("pitch", (0.0, 0.0, 1.0)), ("roll", (1.0, 0.0, 0.0)), ("yaw", (0.0, 1.0, 0.0))])
def test_pure_rotation_turns_the_hang_off_about_the_origin(tmp_path, dof, axis):
    """X = X_o + R (X0 - X_o), R by Rodrigues about the dof's axis by the RAO angle (4 deg/m: +-12 deg)."""
    scene = scene_with(tmp_path, table_text({dof: (4.0, 25.0)}), REGULAR)
    motion = analysis.end_motion(scene, "top")
    x0 = np.array(scene.top.position, dtype=float)
    origin = np.array([1180.0, 1000.0, 15.0])
    w = 2.0 * math.pi / 10.0
    for t in TIMES:
        angle = math.radians(4.0) * eta_at(1180.0, 15.0, t + math.radians(25.0) / w)
        expected = origin + rodrigues(axis, angle) @ (x0 - origin)
        assert np.max(np.abs(motion.position(t, x0) - expected)) < 1e-12 * 1200.0


def test_heading_turns_the_vessel_axes(tmp_path):
    """At heading 60 deg a surge along the bow moves along (cos 60, 0, sin 60) exactly, and a pitch turns
    the hang-off about the bow-x-up axis e3 exactly (Rodrigues about e3), not by the linear RAO motion."""
    psi = math.radians(60.0)
    bow, e3 = np.array([math.cos(psi), 0.0, math.sin(psi)]), np.array([-math.sin(psi), 0.0, math.cos(psi)])
    waves = "height = 6.0\nperiod = 10.0\ndirection_deg = 30.0\nphase_deg = 40.0"
    surge = scene_with(tmp_path, table_text({"surge": (0.5, 0.0)}), waves, "heading_deg = 60.0")
    pitch = scene_with(tmp_path, table_text({"pitch": (2.0, 0.0)}), waves, "heading_deg = 60.0")
    x0 = np.array(surge.top.position, dtype=float)
    origin = np.array([1180.0, 1000.0, 15.0])
    for t in TIMES:
        eta = eta_at(1180.0, 15.0, t)
        moved = analysis.end_motion(surge, "top").position(t, x0)
        assert np.max(np.abs(moved - (x0 + 0.5 * eta * bow))) < 1e-12 * 1200.0
        angle = math.radians(2.0) * eta
        exact = origin + rodrigues(e3, angle) @ (x0 - origin)
        moved = analysis.end_motion(pitch, "top").position(t, x0)
        # round-off of the 3x3 products on a 1200 m position
        assert np.max(np.abs(moved - exact)) < 1e-12 * 1200.0


def _rolling_and_pitching(rao: str, heading_deg: float, folder: Path, tol: float = 1e-5) -> "analysis.Scene":
    """The small catenary (tests/examples.py SMALL) hung from a vessel whose RAO table is ``rao``, 10 m inboard
    of and 15 m below the RAO origin, in a 2 m / 6 s regular wave 45 deg off its bow (ramped over 2 s), 3 s
    of dynamics at ``tol``; all of it turned ``heading_deg`` about the vertical (the hang-off, the RAO
    origin, the vessel's heading and the waves' direction), from x towards z."""
    from examples import SMALL

    b = math.radians(heading_deg)
    turn = lambda x, z: (x * math.cos(b) - z * math.sin(b), x * math.sin(b) + z * math.cos(b))  # noqa: E731
    (hx, hz), (ox, oz) = turn(80.0, 0.0), turn(90.0, 0.0)
    (folder / "rao.csv").write_text(rao, encoding="utf-8")
    text = SMALL.format(top_y="80.0", top_extra="").replace("x = 80.0\ny = 80.0\nz = 0.0", f"x = {hx!r}\ny = 80.0\nz = {hz!r}")
    text += (f"\n[environment.waves]\nheight = 2.0\nperiod = 6.0\nramp = 2.0\ndirection_deg = {45.0 + heading_deg!r}\n"
             f"[vessel]\nrao_file = \"rao.csv\"\nrao_origin = [{ox!r}, 95.0, {oz!r}]\nheading_deg = {heading_deg!r}\n"
             f"[dynamics]\nduration = 3.0\noutput_interval = 0.05\ntol = {tol!r}\n")
    return analysis.parse_scene(text, str(folder / f"vessel_{heading_deg:g}.toml"))


#: Surge, heave, roll and pitch (m/m, deg/m; lead in deg): the roll and the pitch 5 deg in the 2 m wave, a
#: quarter period apart, so that both turn the hull at once.
ROLL_AND_PITCH = table_text({"surge": (0.3, 90.0), "heave": (0.2, 0.0), "roll": (5.0, 30.0), "pitch": (5.0, 100.0)})


def _plan_turn(b_deg: float) -> np.ndarray:
    """The rotation (3, 3) that turns a scene b_deg about the vertical, from x towards z: R_y(-b)."""
    b = math.radians(b_deg)
    return np.array([[math.cos(b), 0.0, -math.sin(b)], [0.0, 1.0, 0.0], [math.sin(b), 0.0, math.cos(b)]])


def test_a_vessel_turned_about_the_vertical_moves_its_hang_off_as_unturned(tmp_path):
    """The vessel rolling and pitching 5 deg in waves 45 deg off its bow, and the same scene turned 30 deg about
    the vertical: the hang-off's prescribed position, velocity, and the hull's rotation and angular velocity
    are the unturned ones turned, to round-off (the vessel's rotation composed exactly in its own axes;
    its rotation vector turned into scene-axes angles was 22 mm off at this 18 m arm)."""
    plain = _rolling_and_pitching(ROLL_AND_PITCH, 0.0, tmp_path)
    turned = _rolling_and_pitching(ROLL_AND_PITCH, 30.0, tmp_path)
    Q = _plan_turn(30.0)
    mp, mt = analysis.end_motion(plain, "top"), analysis.end_motion(turned, "top")
    xp, xt = np.array(plain.top.position, dtype=float), np.array(turned.top.position, dtype=float)
    assert np.abs(Q @ xp - xt).max() < 1e-13 * 80.0
    for t in np.linspace(0.0, 12.0, 49):
        # round-off of the harmonics' sums and of the 3x3 products on an 80 m position, 2 m/s speeds, unit R
        assert np.abs(Q @ mp.position(t, xp) - mt.position(t, xt)).max() < 1e-12 * 80.0
        assert np.abs(Q @ mp.velocity(t, xp) - mt.velocity(t, xt)).max() < 1e-12 * 2.0
        assert np.abs(Q @ mp.rotation(t) @ Q.T - mt.rotation(t)).max() < 1e-14
        assert np.abs(Q @ mp.angular_velocity(t) - mt.angular_velocity(t)).max() < 1e-14


def test_large_vessel_rotations_turn_the_hang_off_by_the_exact_rotation_of_its_arm(tmp_path):
    """A vessel heading 30 deg rolling and pitching 10 deg at once (and yawing 4 deg) in a 2 m wave: the hang-off
    is at X_o + R_e2(yaw) R_e3(pitch) R_e1(roll) (X0 - X_o), by Rodrigues about the vessel's own axes, roll
    applied first (scenes/README.md, [vessel]); the linearised X0 + theta x (X0 - X_o) is decimetres off
    there.  Its velocity is the derivative of that position."""
    heading = 30.0
    leads = {"roll": 30.0, "pitch": 75.0, "yaw": -20.0}
    sizes = {"roll": 5.0, "pitch": 5.0, "yaw": 2.0}   # deg/m in the 2 m wave: 10, 10 and 4 deg
    scene = _rolling_and_pitching(table_text({d: (sizes[d], leads[d]) for d in leads}), heading, tmp_path)
    motion = analysis.end_motion(scene, "top")
    x0 = np.array(scene.top.position, dtype=float)
    origin = np.array(scene.vessel.origin, dtype=float)
    arm = x0 - origin
    e1, e2, e3 = _plan_turn(heading).T
    w = 2.0 * math.pi / 6.0
    largest = 0.0
    for t in np.linspace(2.0, 8.0, 25):   # after the 2 s ramp
        angle = {d: math.radians(sizes[d]) * eta_at(origin[0], origin[2], t + math.radians(leads[d]) / w, H=2.0,
                                                      T=6.0, direction=45.0 + heading, phase=0.0, depth=200.0)
                 for d in leads}
        exact = origin + rodrigues(e2, angle["yaw"]) @ rodrigues(e3, angle["pitch"]) @ rodrigues(e1, angle["roll"]) @ arm
        moved = motion.position(t, x0)
        # round-off of the 3x3 products on an 80 m position
        assert np.abs(moved - exact).max() < 1e-12 * 80.0, (t, moved - exact)
        linear = x0 + np.cross(angle["roll"] * e1 + angle["yaw"] * e2 + angle["pitch"] * e3, arm)
        largest = max(largest, float(np.abs(linear - exact).max()))
        # a central difference: its truncation h^2 |X_ttt| / 6 ~ 1e-9 m/s, its round-off 1e-13 m / h ~ 1e-9 m/s
        h = 1e-4
        difference = (motion.position(t + h, x0) - motion.position(t - h, x0)) / (2.0 * h)
        assert np.abs(motion.velocity(t, x0) - difference).max() < 1e-7
    # the linearised motion is 0.098 m off at its worst (10 deg twice on an 18 m arm, a^2 |arm| / 2 = 0.27 m
    # in one rotation): the exact check above tells the two apart by eight orders
    assert largest > 0.05, largest


@pytest.mark.slow
def test_a_vessel_turned_about_the_vertical_gives_the_unturned_runs_tensions(tmp_path):
    """`riser simulate` of the rolling and pitching vessel and of the same scene turned 30 deg about the vertical
    (both 3-D, with the wave loads): the end tensions and the hang-off's path agree to the solver's accuracy."""
    plain = analysis.simulate_scene(_rolling_and_pitching(ROLL_AND_PITCH, 0.0, tmp_path), keep=False)
    turned = analysis.simulate_scene(_rolling_and_pitching(ROLL_AND_PITCH, 30.0, tmp_path), keep=False)
    assert plain.success and turned.success, (plain.message, turned.message)
    a, b = plain.record.channels, turned.record.channels
    # The runs' own time error at tol 1e-5: each is 53 N (unturned) and 55 N (turned) off its tol 1e-6 twin in
    # the top tension (its range 19.3 kN), the turned run taking other steps (851 against 983); the turn may not
    # add more than that.  Measured 3.5 N apart in the top tension, 4.1 N in the bottom one (0.6 N at tol 1e-6);
    # with the vessel's rotation vector turned into scene-axes angles, 135 N and 87 N.
    assert np.abs(a["top_T_N"] - b["top_T_N"]).max() < 55.0
    assert np.abs(a["bottom_T_N"] - b["bottom_T_N"]).max() < 55.0
    # The top's velocity is prescribed and its position integrated: 1.2e-5 m apart measured at tol 1e-5 (22 mm
    # before); 1e-4 m is the bound of test_simulate_moves_the_top_with_the_vessel_in_the_waves's drift.
    back = _plan_turn(30.0).T @ np.vstack([b[f"top_{c}_m"] for c in "xyz"])
    assert np.abs(np.vstack([a[f"top_{c}_m"] for c in "xyz"]) - back).max() < 1e-4


IRREGULAR = "spectrum = \"jonswap\"\nHs = 4.0\nTp = 10.0\nseed = {seed}\ncomponents = 40\ndirection_deg = 20.0"


def test_irregular_sea_heave_is_the_sum_over_components(tmp_path):
    scene = scene_with(tmp_path, table_text({"heave": (0.7, 0.0)}, omegas=(0.1, 5.0)), IRREGULAR.format(seed=7))
    motion = analysis.end_motion(scene, "top")
    sea = analysis.wave_components(scene)
    x0 = np.array(scene.top.position, dtype=float)
    assert len(scene.vessel.motion.harmonics) == 40
    for t in TIMES:
        expected = 0.7 * float(sea.elevation(t, [1180.0], [15.0])[0])
        assert motion.position(t, x0)[1] - x0[1] == pytest.approx(expected, abs=1e-12 * 4.0 * 40)


def test_same_seed_same_vessel_motion(tmp_path):
    rao = EXAMPLE.read_text(encoding="utf-8")
    a, b, c = (scene_with(tmp_path, rao, IRREGULAR.format(seed=s)) for s in (3, 3, 4))
    x0 = np.array(a.top.position, dtype=float)
    assert a.vessel.motion == b.vessel.motion
    positions = [[analysis.end_motion(s, "top").position(t, x0) for t in TIMES] for s in (a, b, c)]
    assert np.array_equal(positions[0], positions[1])
    assert np.max(np.abs(np.subtract(positions[0], positions[2]))) > 1e-3


# --------------------------------------------------------------------------- the [vessel] table
def test_vessel_without_waves_stays_still(tmp_path):
    (tmp_path / "rao.csv").write_text(table_text({"heave": (1.0, 0.0)}), encoding="utf-8")
    text = SCR + '\n[vessel]\nrao_file = "rao.csv"\nrao_origin = [1180.0, 1000.0, 0.0]\n'
    scene = analysis.parse_scene(text, str(tmp_path / "scene.toml"))
    assert scene.vessel.motion is None and analysis.end_motion(scene, "top") is None


@pytest.mark.parametrize("rao, waves, vessel, extra, where", [
    (table_text({"heave": (1.0, 0.0)}), REGULAR, "", "[dynamics.top_motion]\n[[dynamics.top_motion.harmonics]]\n"
     "dof = \"surge\"\namplitude = 1.0\nperiod = 10.0\n", "vessel.end: the top end is moved by [vessel] and by"),
    (table_text({"heave": (1.0, 0.0)}, headings=(0.0, 20.0)), REGULAR, "", "", "vessel.heading_deg: the waves meet"),
    (table_text({"heave": (1.0, 0.0)}, omegas=(1.0, 2.0)), REGULAR, "", "", "environment.waves.period: the wave's"),
    (table_text({"heave": (1.0, 0.0)}), REGULAR, "end = \"middle\"", "", "vessel.end"),
    (table_text({"heave": (1.0, 0.0)}), REGULAR, "rao_file = \"none.csv\"", "", "vessel.rao_file"),
])
def test_vessel_errors_one_line(tmp_path, rao, waves, vessel, extra, where):
    with pytest.raises(SceneError) as err:
        scene_with(tmp_path, rao, waves, vessel, extra)
    assert "\n" not in str(err.value) and where in str(err.value)


# --------------------------------------------------------------------------- a run with the vessel's motion only
def test_loads_on_riser_false_needs_a_vessel():
    from examples import SMALL
    text = SMALL.format(top_y="80.0", top_extra="") + "\n[environment.waves]\nheight = 2.0\nperiod = 6.0\nloads_on_riser = false\n"
    with pytest.raises(SceneError, match=r"environment.waves.loads_on_riser: false without a \[vessel\]"):
        analysis.parse_scene(text, "small.toml")


def test_simulate_moves_the_top_with_the_vessel_in_the_waves(tmp_path):
    """loads_on_riser = false: `riser simulate`'s integration follows the RAO motion at the top (pitch about an
    origin 10 m inboard of and 15 m above the hang-off)."""
    from examples import SMALL
    (tmp_path / "rao.csv").write_text(table_text({"pitch": (2.0, 30.0)}), encoding="utf-8")
    text = SMALL.format(top_y="80.0", top_extra="") + """
[environment.waves]
height = 2.0
period = 6.0
loads_on_riser = false
[vessel]
rao_file = "rao.csv"
rao_origin = [70.0, 95.0, 0.0]
ramp = 1.0
[dynamics]
duration = 2.0
output_interval = 0.05
"""
    scene = analysis.parse_scene(text, str(tmp_path / "small.toml"))
    sim = analysis.simulate_scene(scene)
    assert sim.success, sim.message
    summary = analysis.simulation_summary(sim)
    assert any("loads_on_riser = false" in w for w in summary["warnings"]) and summary["planar"]
    x0 = np.array([80.0, 80.0, 0.0])
    motion = analysis.end_motion(scene, "top")
    wanted = np.array([motion.position(float(t), x0) for t in sim.times])
    got = np.column_stack([sim.record.channels[f"top_{c}_m"] for c in "xyz"])
    assert np.abs(wanted - x0).max() > 0.2
    # the top's velocity is prescribed and its position integrated (as for a prescribed pitch,
    # tests/test_vessel_motion.py): 6.2e-6 m measured at tol 1e-4 over 2 s; 1e-4 m is 2e-4 of the 0.52 m motion
    assert np.abs(got - wanted).max() < 1e-4


def test_head_seas_on_a_vessel_along_x_stay_planar(tmp_path):
    """Heading 180 deg (bow towards -x) in waves along +x: head seas, surge, heave and pitch only; cos and sin
    of pi are snapped (sin(pi) = 1.2e-16 would otherwise give a sway and a 3-D run)."""
    scene = scene_with(tmp_path, EXAMPLE.read_text(encoding="utf-8"), "height = 6.0\nperiod = 10.0",
                       "heading_deg = 180.0")
    assert set(scene.vessel.motion.dofs) == {"surge", "heave", "pitch"}
    assert not analysis.motions.moves_out_of_plane(scene)
    # the 10 s head-sea row: surge 0.447027 m/m leading by 90 deg along the bow, which points to -x
    surge = next(h for h in scene.vessel.motion.harmonics if h.dof == "surge")
    assert surge.amplitude == pytest.approx(0.447027 * 3.0, rel=1e-12)


def test_key_paths_reach_the_vessel_and_the_offset_moves_its_origin(tmp_path):
    scene = scene_with(tmp_path, EXAMPLE.read_text(encoding="utf-8"), REGULAR)
    turned = analysis.scene_with_value(scene, "vessel.heading_deg", 90.0)
    assert turned.vessel.heading == pytest.approx(math.pi / 2) and turned.vessel.motion != scene.vessel.motion
    moved = analysis.scene_with_value(scene, "ends.top.vessel_offset.x", 25.0)
    assert moved.vessel.origin == (1205.0, 1000.0, 15.0)


def test_a_one_heading_table_serves_that_heading_only(tmp_path):
    file = tmp_path / "t.csv"
    file.write_text("period_s,heading_deg,pitch_deg_per_m,pitch_phase_deg\n8,180,1.0,10\n12,180,3.0,50\n",
                    encoding="utf-8")
    table = read_rao_table(file, "vessel.rao_file", WHERE)
    assert table.covers_heading(-180.0) == 180.0 and table.covers_heading(170.0) is None
    w = 2.0 * math.pi / 10.0   # between the rows' 2 pi / 12 and 2 pi / 8, linearly in omega
    amp, phase = table.interpolate([w], [180.0])["pitch"]
    u = (w - 2.0 * math.pi / 12.0) / (2.0 * math.pi / 8.0 - 2.0 * math.pi / 12.0)
    assert amp[0] == pytest.approx(math.radians(3.0 + u * (1.0 - 3.0)), rel=1e-13)
    assert phase[0] == pytest.approx(math.radians(50.0 + u * (10.0 - 50.0)), rel=1e-13)


def test_the_vessel_grows_with_the_waves_by_default(tmp_path):
    """Without its own ramp the vessel takes the waves' (one period by default): a vessel started at full
    motion would jump its end's velocity at t = 0 (measured on the SCR in a 6 m / 10 s head sea: 19887
    steps for 20 s, the anchor tension going negative, against 812 steps with the ramp)."""
    rao = table_text({"heave": (1.0, 0.0)})
    default = scene_with(tmp_path, rao, REGULAR, ramp=None)
    assert default.vessel.ramp == pytest.approx(10.0)      # the regular wave's period
    own = scene_with(tmp_path, rao, REGULAR + "\nramp = 4.0", ramp=None)
    assert own.vessel.ramp == pytest.approx(4.0)
    assert scene_with(tmp_path, rao, REGULAR, ramp=0.0).vessel.ramp == 0.0
    assert analysis.end_motion(default, "top").value("heave", 0.0) == 0.0


def test_the_rao_cases_figure_names_its_series_in_words():
    # the legend said "EndMotion.position", the name of a method, to a reader of the report
    from verification.cases import waves_rao
    (m,) = waves_rao._rigid_body("heave", "regular")
    labels = [s["label"] for s in m.details["figures"][0]["series"]]
    assert labels == ["project (the vessel RAO moving the hang-off)", "rigid-body formula"]
