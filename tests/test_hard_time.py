"""The time-domain hard cases' machinery: a streamed run's memory does not grow with simulated time,
and its netCDF file holds every output time (verification/cases/hard_time.py runs three hours)."""
import tracemalloc

import numpy as np
import pytest

import analysis
from analysis import simulation
from analysis.simulation import output_times, simulate_scene, simulation_settings
from verification.records import ROOT

from examples import POLYESTER_LINE, top_motion

SCENE = ROOT / "scenes" / "steel_catenary_riser_vessel_motion.toml"
#: Simulated times of the short and the long run (s): 50 and 200 output times at the scene's 0.1 s.
SHORT, LONG = 5.0, 20.0
#: What a streamed run may still keep per output time (bytes): the time and the channels of
#: channels.csv (top and bottom tension, top x, y, z, two curvature points) as packed doubles,
#: 8 x 8 = 64 B, doubled for array.array's over-allocation on growth.
BYTES_PER_OUTPUT = 2 * 8 * 8
#: Allocator slack on the retained memory (bytes): the end conditions' cache of orientations fills
#: to its bound (maxsize entries of C and its three angle partials, 3 x 3 doubles in ~192 B blocks)
#: whatever the run's length -- measured +87 kB between the 5 s and the 20 s run, the short run
#: having met ~140 of its 256 orientations -- and numpy's small-array pools add ~7 kB.
RETAINED_SLACK = simulation._rotation_partials.cache_info().maxsize * 4 * 192 + 32 * 1024
#: Relative slack on the peak: the peak is a Newton step's transient (the banded Jacobian and its
#: LU, ~6 MB here), which step sizes move by ~1 % between runs (measured 0.8 %); a kept run
#: instead grows its peak by ~2.5x from 50 to 200 output times.
PEAK_RTOL = 0.03


def _traced_run(scene, statics, duration, keep, path):
    tracemalloc.start()
    try:
        sim = simulate_scene(scene, duration=duration, statics=statics, keep=keep, stream_to=path)
        retained, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert sim.success, sim.message
    return sim, retained, peak


@pytest.fixture(scope="module")
def scr():
    scene = analysis.load_scene(SCENE)
    statics = analysis.solve_scene(scene)
    assert statics.result.success
    return scene, statics


def test_streamed_run_memory_does_not_grow_with_simulated_time(scr, tmp_path):
    scene, statics = scr
    # warm-up: the variant's import, the caches and netCDF's first open are paid before tracing
    simulate_scene(scene, duration=1.0, statics=statics, keep=False, stream_to=tmp_path / "warm.nc")
    short, retained_short, peak_short = _traced_run(scene, statics, SHORT, False, tmp_path / "short.nc")
    long, retained_long, peak_long = _traced_run(scene, statics, LONG, False, tmp_path / "long.nc")
    more_outputs = len(long.times) - len(short.times)
    assert more_outputs == 150 and long.result.steps > 4 * short.result.steps   # 4x the outputs, >4x the steps
    # nothing per step or per point is kept: the retained memory grows only by the channels' rows
    assert retained_long - retained_short <= more_outputs * BYTES_PER_OUTPUT + RETAINED_SLACK
    assert peak_long <= peak_short * (1.0 + PEAK_RTOL)
    assert long.result.step_history == [] and long.states is None and long.history is None
    # the step range is still reported without the per-step history
    assert 0.0 < long.result.dt_smallest <= long.result.dt_largest


def test_kept_run_memory_grows_so_the_bound_can_fail(scr, tmp_path):
    """The same measurement with keep=True: every state at every output time is held, so the
    bound of the streamed run is exceeded many times over (the test above can fail)."""
    scene, statics = scr
    simulate_scene(scene, duration=1.0, statics=statics, keep=True, stream_to=tmp_path / "warm.nc")
    short, retained_short, _ = _traced_run(scene, statics, SHORT, True, tmp_path / "short.nc")
    long, retained_long, _ = _traced_run(scene, statics, LONG, True, tmp_path / "long.nc")
    more_outputs = len(long.times) - len(short.times)
    assert retained_long - retained_short > 10 * (more_outputs * BYTES_PER_OUTPUT + RETAINED_SLACK)


def test_streamed_file_holds_every_output_time(scr, tmp_path):
    netCDF4 = pytest.importorskip("netCDF4")
    scene, statics = scr
    sim = simulate_scene(scene, duration=SHORT, statics=statics, keep=False, stream_to=tmp_path / "ts.nc")
    assert sim.success, sim.message
    expected = output_times(simulation_settings(scene, SHORT))
    with netCDF4.Dataset(tmp_path / "ts.nc") as nc:
        np.testing.assert_array_equal(np.asarray(nc["time"][:]), expected)
        assert nc["T"].shape == (len(expected), len(sim.s))
        # the file's top and bottom tensions are the recorder's channels at every output time
        np.testing.assert_array_equal(np.asarray(nc["T"][:, -1]), sim.record.channels["top_T_N"])
        np.testing.assert_array_equal(np.asarray(nc["T"][:, 0]), sim.record.channels["bottom_T_N"])
        assert np.all(np.isfinite(np.asarray(nc["x"][:])))


def test_closest_approach_to_the_euler_singularity_is_warned_with_time_and_place():
    """The recorder keeps the least |cos theta| over the outputs and the accepted steps between
    them, and the summary warns of it with its time and place (II.48, II.50 divide by cos theta).
    (End to end: hard.time.euler_tipping, the slow test below.)"""
    from types import SimpleNamespace

    from analysis.recording import Recorder
    from analysis.simulation_output import simulation_warnings
    from analysis.validity import EULER_COS_WARN

    scene = analysis.load_scene(SCENE)
    s = np.linspace(0.0, scene.length, 11)
    closest_t, closest_j = 0.35, 7                     # between two outputs, at an interior point

    def quantities(w, v, t):
        theta = np.full(s.size, 30.0)
        theta[closest_j] = 90.0 - (0.005 if t == closest_t else 1.0)   # within 8.7e-5 of the singularity
        return {"theta_deg": theta, "phi_deg": np.full(s.size, 90.0), "T": np.full(s.size, 1e6),
                "curvature": np.zeros(s.size),
                "bending_moment": np.zeros(s.size), "x": s, "y": np.zeros(s.size), "z": np.zeros(s.size)}

    rec = Recorder(quantities, s, keep=False)
    w = np.zeros((1, s.size))
    for t in (0.0, 0.1, 0.2, 0.3, 0.4):
        rec.output(t, w, w)
    for t in (0.05, 0.15, 0.25, closest_t):
        rec.step(t, w, w)
    near = rec.extremes["min_cos_theta"]
    assert near["t_s"] == closest_t and near["s_m"] == s[closest_j]
    assert near["value"] == pytest.approx(np.cos(np.radians(89.995)), rel=1e-12) and near["value"] < EULER_COS_WARN
    (warning,) = [m for m in simulation_warnings(SimpleNamespace(record=rec.recording(), scene=scene))
                  if "Euler-angle singularity" in m]
    assert f"t = {closest_t:.4g} s" in warning and f"s = {s[closest_j]:.6g} m" in warning
    # one degree away (|cos theta| = 1.7e-2) is not warned of
    far = Recorder(quantities, s, keep=False)
    for t in (0.0, 0.1):
        far.output(t, w, w)
    assert not [m for m in simulation_warnings(SimpleNamespace(record=far.recording(), scene=scene))
                if "Euler-angle singularity" in m]


def test_a_tangent_turning_past_the_z_axis_between_two_steps_is_seen():
    """From 80 to 100 deg from the vertical in the y-z plane in one step: both states are 10 deg
    (|cos theta| = 0.17) from the singular direction, but the way between passes it (phi jumps
    from 90 to -90 deg, theta = -80 deg at both); the recorder finds the passage half-way."""
    from analysis.recording import Recorder

    s = np.array([0.0, 1.0])

    def quantities(w, v, t):
        phi = np.array([90.0, 90.0 if t < 1.0 else -90.0])
        return {"theta_deg": np.array([0.0, -80.0]), "phi_deg": phi, "T": np.ones(2), "x": s, "y": s, "z": s}

    rec = Recorder(quantities, s, keep=False)
    w = np.zeros((1, 2))
    rec.output(0.5, w, w)
    rec.step(1.5, w, w)
    near = rec.extremes["min_cos_theta"]
    assert near["value"] < 1e-15 and near["s_m"] == 1.0
    assert near["t_s"] == pytest.approx(1.0, rel=1e-12)        # half-way along the 20 deg arc


def test_the_passage_bound_keeps_every_point_whose_arc_passes_below_the_value():
    """The recorder tests only the points whose arc may come closer to the z axis than the least
    |cos theta| so far (recording._may_pass_below): the bound must keep every point whose arc does
    (closest_approach_to_z below the value) -- tangents near the axis, steps up to ~30 deg, seeded --
    and, to save anything, drop the points far from it."""
    from analysis.recording import _may_pass_below, closest_approach_to_z, unit_tangent

    rng = np.random.default_rng(20261224)
    P = 400
    phi = rng.uniform(-180.0, 180.0, P)
    theta = np.where(rng.uniform(size=P) < 0.5, rng.uniform(-89.9, 89.9, P),
                     np.sign(rng.uniform(-1, 1, P)) * (90.0 - 10.0 ** rng.uniform(-4, 1, P)))
    a = unit_tangent(phi, theta)
    b = unit_tangent(phi + rng.normal(0.0, 10.0 ** rng.uniform(-3, 1.5, P)),
                     theta + rng.normal(0.0, 10.0 ** rng.uniform(-3, 1.5, P)))
    closest, _ = closest_approach_to_z(a, b)
    for value in np.quantile(closest, [0.01, 0.1, 0.5]):
        kept = _may_pass_below(a, b, value)
        assert set(np.flatnonzero(closest < value)) <= set(kept.tolist())
        assert len(kept) < P


@pytest.mark.slow
def test_tipping_rod_through_the_euler_singularity_is_warned_and_matches_its_planar_twin():
    """The registered case end to end (~2-4 min on the shared machine): the 3-D run of a rod whose
    tangent passes the z axis warns of it with the planar twin's time and place, and its top
    tension and tangent are the planar twin's."""
    from verification import registry

    (case,) = [c for c in registry.cases(area="hard") if c.name == "hard.time.euler_tipping"]
    records = {r.metric: r for r in case.run()}
    assert set(records) == {"completed_or_stopped_at_the_singularity", "warned_with_time_and_place",
                            "top_tension_vs_planar", "tangent_vs_planar"}
    for r in records.values():
        assert r.passed, (r.metric, r.value, r.tolerance)
    (warning,) = records["warned_with_time_and_place"].details["warning"]
    closest = records["warned_with_time_and_place"].details["closest"]
    assert f"t = {closest['t_s']:.4g} s" in warning and closest["value"] < 1e-3


def test_a_vertical_planar_rod_is_a_3d_static_state():
    """A planar scene whose riser is vertical (x = 0 everywhere, up to round-off) runs a sway in 3-D
    about its planar statics: its end condition x(b) = 0 holds to round-off, measured against the
    positions' scale (before, against x's own 1e-16 it read as a relative residual of 1)."""
    from analysis.linearise import out_of_plane_statics

    raw = {"riser": {"name": "vertical_rod"},
           "segments": [{"name": "rod", "length": 9.999, "EA": 1.0e8, "EI": 1.0e3, "outer_diameter": 0.05,
                         "mass_per_length": 0.5}],
           "environment": {"medium": "air"},
           "ends": {"bottom": {"x": 0.0, "y": 0.0, "z": 0.0, "orientation": "pinned", "torsion": "fixed",
                               "psi_deg": 0.0},
                    "top": {"x": 0.0, "y": 10.0, "z": 0.0, "orientation": "pinned", "torsion": "free"}}}
    statics = analysis.solve_scene(analysis.scene_from_raw(raw, "vertical_rod.toml"))
    assert statics.result.success
    state = out_of_plane_statics(statics)
    assert state.from_planar and "z" in state.module.STATE_INDEX


#: A light polyester mooring line (submerged weight 127 N/m), its fairlead surging 3 m at 12 s and
#: heaving 1.5 m at 9 s: the dynamic tension (MoorDyn and the project agree on it under the surge
#: alone, 147 .. 206 kN at the top) takes the line slack within 5 s (measured: the first compressed
#: step at t = 4.95 s, at s = 1178 m, the anchor's static 52 kN then down to 6.4 kN).
SLACKENING_LINE = POLYESTER_LINE.format(k=1.0e6, top_x=1350.0, extra=top_motion(
    7.0, 0.1, 10.0, ("surge", 3.0, 12.0), ("heave", 1.5, 9.0)))


def test_a_cable_run_stops_at_its_first_compressed_step_and_says_where():
    """A cable (EI = 0) that goes slack: the run stops at the first accepted step with T < 0 (its
    equations divide by T), says when and where, and keeps a cable's states (it used to go on to
    1e-8 s steps, the last states' curvatures 2.7e3 .. 4.7e5 1/m, printed as the run's extremes)."""
    sim = simulate_scene(analysis.parse_scene(SLACKENING_LINE, "polyester_line.toml"))
    assert not sim.success and sim.result.status == simulation.DynamicStatus.STOPPED, sim.message
    assert "the cable went into compression" in sim.message and "\n" not in sim.message, sim.message
    # the tension there at rest, and the mesh to check before the model (analysis/wave_mesh.py)
    assert " N at rest)" in sim.message and "dynamics.max_interval" in sim.message, sim.message
    low = sim.record.extremes["min_T"]
    assert low["value"] < 0.0 and f"t = {sim.result.t_reached:.6g} s" in sim.message
    assert low["t_s"] == pytest.approx(sim.result.t_reached)   # the compressed step is the last
    # 1e3 1/m: a cable's curvature is its normal load over T and grows as T -> 0 at the slack
    # point (measured 0.33 1/m here, 9.7 1/m on a line slackening at its anchor); the states past
    # such a stop reached 2.7e3 .. 4.7e5
    assert sim.record.extremes["max_curvature"]["value"] < 1e3


def test_the_compression_stop_records_every_step_and_stops_only_below_zero():
    """Every step is recorded; from the first compressed one on only its tension (a slack cable's
    curvature, its normal load over T, is unbounded there)."""
    seen = []

    class Recorder:
        static = {"T": np.array([6.0, 4.0, 3.5])}

        def quantities_at(self, t, w, v):
            return {"T": np.array([5.0, 1e-9, 3.0]) if t < 2 else np.array([5.0, -2.0, 3.0])}

        def track_step(self, t, q, w, v, only=None):
            seen.append((t, only))

    guard = simulation.CableCompressionStop(Recorder(), np.array([0.0, 10.0, 20.0]))
    assert [guard(t, None, None) for t in (0.0, 1.0, 2.0, 3.0)] == [False, False, True, True]
    assert seen == [(0.0, None), (1.0, None), (2.0, ("T",)), (3.0, ("T",))] and guard.found == (2.0, -2.0, 10.0)
    assert "T = -2 N at s = 10.00 m, 4 N at rest" in guard.message()


def test_every_judged_record_of_the_heave_snap_case_says_why_its_tolerance_is_that_number(monkeypatch):
    """The case's records from stand-in summaries (no run): the order-8 drift, judged against its
    own tolerance, had no reason (the report showed a blank)."""
    from verification import registry
    from verification.cases import hard_time

    summary = {"success": True, "message": "", "steps": 10, "rejected_steps": 0, "min_T_N": 1.0, "max_T_N": 2.0,
               "max_curvature_per_m": 0.01, "wall_time_per_simulated_s": 1.0, "warnings": [],
               "top_position_drift_m": 5e-3}
    monkeypatch.setattr(hard_time, "_summary", lambda text, label: dict(summary))
    (case,) = [c for c in registry.cases(area="hard") if c.name == "hard.time.heave_snap"]
    records = case.run()
    judged = [r for r in records if r.passed is not None]
    assert {r.metric for r in judged} >= {"completed", "top_position_drift_order_8_m"}
    assert [r.metric for r in judged if not r.details.get("tolerance_reason")] == []
    (drift,) = [r for r in judged if r.metric == "top_position_drift_order_8_m"]
    assert drift.details["tolerance_reason"].startswith("1 cm, a thousandth of the 10 m heave")
