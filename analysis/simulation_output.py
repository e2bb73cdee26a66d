"""What `riser simulate` reports and writes: the summary, the time series (netCDF), channels (CSV), plots.

* :func:`simulation_summary`: the headline numbers of a :class:`~analysis.simulation.SceneSimulation`
  (extremes of effective tension, curvature and bending moment with where and when, the end
  tensions' ranges, steps, rejected steps, wall time per simulated second, warnings; the post-ramp
  statistics and the spectra's settings of :mod:`analysis.response_statistics`);
* :func:`write_simulation`: ``timeseries.nc`` (every state and quantity at every output point
  and time, with units, and the scene as attributes: :mod:`analysis.timeseries_file`), ``channels.csv``
  (top and bottom tension, top position, curvature at the scene's ``curvature_at`` points, the
  hang-off's wave elevation, the touchdown and its curvature), ``spectra.csv`` (Welch spectra of
  the top tension and the hang-off elevation with the sea's target), ``simulation.png`` (end
  tensions against time, envelopes along s, snapshots of the shape), ``spectra.png`` and
  ``simulation.json`` (the summary);
* :func:`format_simulation_summary`: the summary as text.

Extremes and envelopes are taken at the collocation points (the solution's own nodes in s) at
every accepted step and output time (:mod:`analysis.recording`).  Units SI.
"""
from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from derivation.features import feature_words

from .plan_turn import turn_matrix, user_vectors
from .summaries import turn_note
from .motions import end_motion, motion_spec, ramp
from .output import write_columns, write_json
from .response_statistics import plot_spectra, response_spectra, response_statistics, spectra_summary, \
    statistics_note, write_spectra
from .touchdown_zone import band_warning, end_excursion, unbanded_travel_warning
from .validity import EULER_COS_WARN, STRAIN_LIMIT
from .simulation import FIRST_STEP_FRACTION, SceneSimulation, check_end_motions, check_series_cover_run, \
    shortest_time_scale, start_offsets, static_end_positions

#: A cable whose least tension falls below this fraction of its largest is slack: the curvature
#: of its equations is a force over T, amplified a thousandfold there, and the step size the
#: integrator needs collapses (measured: a 1800 m line stopped at T = 286 N of 2.8 MN).
CABLE_SLACK_FRACTION = 1e-3
#: A given first step (dynamics.dt) longer than this fraction of the scene's shortest time scale is
#: warned of: it is taken without an error estimate, and at a tenth of a period (omega dt = 0.63) the
#: second-order step's local error is ~(omega dt)^3 / 12 = 2 % of the motion -- ten times the default
#: first step's bound (FIRST_STEP_FRACTION).  Measured: dt = 5 s on a 2 s surge, a 2 s run in one step,
#: top tension 20 % high against the adaptive run.
GIVEN_STEP_WARN_FRACTION = 10.0 * FIRST_STEP_FRACTION

#: A run whose time series file would pass this many bytes is warned of before it starts: beyond a
#: few GB the file outgrows the disk of a CI runner and the memory xarray opens it into on a laptop
#: (a 3-hour run of a 355-point riser written every 0.1 s is ~10 GB).
LARGE_OUTPUT_BYTES = 2e9


def fewest_output_points(scene, statics, order: int) -> int:
    """The collocation points a run of ``order`` has at least (the statics' mesh, which the run's
    refines: order / 2 new Lobatto points an interval, a segment join twice)."""
    return (len(statics.result.mesh) - 1) * (order // 2) + len(scene.segments)


def output_size_warnings(scene, statics, duration: float) -> list[str]:
    """A time series file (timeseries.nc) larger than :data:`LARGE_OUTPUT_BYTES`, estimated from the
    output times (``dynamics.output_interval`` over ``duration``, s), the collocation points of the
    statics' mesh at the run's order (Lobatto: order / 2 new points an interval; the run's mesh is
    refined from it, so at least that) and a float64 per point, output and variable (the states and
    the engineering quantities)."""
    from .simulation import simulation_settings
    from .timeseries_file import QUANTITY_UNITS

    settings = simulation_settings(scene, duration)
    outputs = math.floor(settings.duration / settings.output_interval + 1e-9) + 1
    points = fewest_output_points(scene, statics, settings.order)
    variables = len(statics.setup.module.STATES) + len(QUANTITY_UNITS)
    size = 8.0 * outputs * points * variables
    if size <= LARGE_OUTPUT_BYTES:
        return []
    return [f"dynamics.output_interval = {settings.output_interval:g} s over {settings.duration:g} s writes "
            f"{outputs} outputs of {variables} variables at {points} or more points: timeseries.nc will take at "
            f"least {size / 1e9:.3g} GB before compression; give a longer output_interval"]


def _range(sim: SceneSimulation, channel: str) -> dict | None:
    """min and max (with when) of an end tension, at every accepted step and output time (the
    recorder's extremes), its static value, and the mean and standard deviation of its output
    series (equally spaced in time: the statistics a riser engineer reads)."""
    series = sim.record.channels.get(channel)
    if series is None or not series.size:
        return None
    end = channel.split("_")[0]
    low, high = sim.record.extremes.get(f"min_{end}_T"), sim.record.extremes.get(f"max_{end}_T")
    if low is None or high is None:
        i, j = int(np.argmin(series)), int(np.argmax(series))
        low = {"value": float(series[i]), "t_s": float(sim.times[i])}
        high = {"value": float(series[j]), "t_s": float(sim.times[j])}
    return {"min": low["value"], "t_min_s": low["t_s"], "max": high["value"], "t_max_s": high["t_s"],
            "static": float(series[0]), "mean": float(np.mean(series)), "std": float(np.std(series))}


def simulation_warnings(sim: SceneSimulation) -> list[str]:
    """Model-validity warnings of a run: compression of a cable, strain (axial, and the outer fibre's
    bending strain) beyond small strain."""
    out = []
    rec = sim.record
    low = rec.extremes.get("min_T") if rec is not None else None
    high = rec.extremes.get("max_T") if rec is not None else None
    if low is not None and sim.scene.cable and low["value"] < CABLE_SLACK_FRACTION * abs(high["value"]):
        state = "in compression" if low["value"] < 0.0 else "slack"
        out.append(f"the cable goes {state} (T = {low['value']:.4g} N at s = {low['s_m']:.2f} m, "
                   f"t = {low['t_s']:.3f} s): a cable carries no compression and its equations divide by T "
                   f"(II.104, II.105 with Q = 0); give it bending stiffness (EI > 0) to follow it through")
    near = rec.extremes.get("min_cos_theta") if rec is not None else None
    if near is not None and near["value"] < EULER_COS_WARN:
        out.append(f"the tangent comes within |cos theta| = {near['value']:.2e} of the Euler-angle singularity at "
                   f"s = {near['s_m']:.6g} m, t = {near['t_s']:.4g} s (II.48, II.50 divide by cos theta): turn "
                   f"the x-z axes")
    out += start_jumps(sim)
    out += given_step_warnings(sim.scene)
    if getattr(sim, "settings", None) is not None:
        out += ramp_warnings(sim.scene, sim.settings.duration)
    out += unused_band_warnings(sim.scene, getattr(sim, "statics", None))
    if rec is not None and "touchdown_s_m" in rec.channels and sim.info.get("touchdown_band_m") is not None:
        left = band_warning(rec.channels["touchdown_s_m"], tuple(sim.info["touchdown_band_m"]))
        if left is not None:
            out.append(left)
    if rec is not None and "touchdown_s_m" in rec.channels and sim.info.get("unbanded_mesh_m") is not None:
        left = unbanded_travel_warning(rec.channels["touchdown_s_m"], np.array(sim.info["unbanded_mesh_m"]),
                                       float(sim.statics.summary["touchdown"]["s"]),
                                       "the waves" if sim.scene.environment.waves is not None else "the run")
        if left is not None:
            out.append(left)
    if rec is not None and "T" in rec.envelope_max:

        EA = np.array([_axial_rigidity(sim, s) for s in rec.s])
        worst = float(np.max(np.maximum(np.abs(rec.envelope_max["T"]), np.abs(rec.envelope_min["T"])) / EA))
        if worst > STRAIN_LIMIT:
            out.append(f"strain reaches {worst:.3g} (> {STRAIN_LIMIT:g}, the small-strain model of T = EA e)")
    out += _bending_strain_warnings(sim)
    return out


def _bending_strain_warnings(sim: SceneSimulation) -> list[str]:
    """The outer fibre's bending strain kappa D_o / 2 beyond STRAIN_LIMIT anywhere in the run, as the
    statics warn of it (:func:`analysis.validity.solution_warnings`: seed assumption 3 holds for the
    fibres as for the axis): at the run's largest curvature (read on the collocation polynomial) and
    along the curvature's envelope at the output points (a thicker segment may bend less and strain
    more).  None for a cable, which has no bending strain."""
    rec = sim.record
    bent = rec.extremes.get("max_curvature") if rec is not None else None
    if sim.scene.cable or bent is None:
        return []
    candidates = [(bent["value"] * _outer_diameter(sim, bent["s_m"]) / 2.0, bent["s_m"], bent["value"],
                   f"t = {bent['t_s']:.4g} s")]
    if "curvature" in rec.envelope_max:
        fibre = rec.envelope_max["curvature"] * np.array([_outer_diameter(sim, s) for s in rec.s]) / 2.0
        i = int(np.argmax(fibre))
        candidates.append((float(fibre[i]), float(rec.s[i]), float(rec.envelope_max["curvature"][i]),
                           "its largest over the run"))
    worst, s_at, kappa, when = max(candidates, key=lambda c: c[0])
    if worst <= STRAIN_LIMIT:
        return []
    return [f"the bending strain kappa D_o/2 of the outer fibre reaches {worst:.3g} at s = {s_at:.6g} m "
            f"({when}; curvature {kappa:.4g} rad/m), beyond the small-strain model's {STRAIN_LIMIT:g} (seed "
            f"assumption 3); a steel pipe yields near 0.002"]


def given_step_warnings(scene) -> list[str]:
    """A given first step (``dynamics.dt``) long against the scene's shortest time scale
    (:data:`GIVEN_STEP_WARN_FRACTION`)."""
    dt, scale = scene.dynamics.dt, shortest_time_scale(scene)
    if dt is None or scale is None or dt <= GIVEN_STEP_WARN_FRACTION * scale:
        return []
    return [f"dynamics.dt = {dt:g} s is {dt / scale:.3g} x the scene's shortest time scale ({scale:g} s, of its "
            f"motions, ramps and waves): the first step is taken as given, without an error estimate, and one "
            f"that long does not follow the motion; leave dt out (the default is {FIRST_STEP_FRACTION:g} of it)"]


def ramp_warnings(scene, duration: float) -> list[str]:
    """A ramp longer than the run (``duration``, s): the ends' motions or the waves never reach their
    full size (the smoothstep at t = duration is said), and no output follows the ramp for the
    statistics and spectra, which leave it out."""
    ramps = []
    for which in ("top", "bottom"):
        spec = motion_spec(scene, which)
        if spec is not None and spec.ramp:
            own = scene.dynamics.motion(which) is not None
            ramps.append((f"dynamics.{which}_motion.ramp" if own else "vessel.ramp", spec.ramp,
                          f"the {which} end's motion reaches"))
    waves = scene.environment.waves
    if waves is not None and waves.ramp:
        ramps.append(("environment.waves.ramp", waves.ramp, "the waves reach"))
    return [f"{key} = {length:g} s is longer than the run ({duration:g} s): {what} only "
            f"{ramp(duration, length):.3g} of full size by its end, and no output follows the ramp for the "
            f"statistics; give a shorter ramp or a longer duration" for key, length, what in ramps if length > duration]


def unused_band_warnings(scene, statics) -> list[str]:
    """A ``dynamics.touchdown_band`` given for a riser whose statics have no touchdown (no seabed,
    or one it does not reach): the band is made about the static touchdown, so there is none."""
    given = scene.dynamics.touchdown_band
    touchdown = (getattr(statics, "summary", None) or {}).get("touchdown")
    if not given or (touchdown is not None and touchdown.get("s") is not None):
        return []
    where = ("the scene has no seabed" if scene.environment.seabed_stiffness is None
             else "the static riser does not touch the seabed")
    return [f"dynamics.touchdown_band = {given:g} m is given, but {where}: there is no touchdown to refine about, "
            f"and the key does nothing"]


def start_jumps(sim: SceneSimulation) -> list[str]:
    """Warnings for an end whose motion does not start from rest (:func:`start_offsets`), by what it does.

    An end the motion has already moved at t = 0 (a time series not starting at 0, a phase): the
    run settles its initial state (II.16) with the end there, so it starts from that equilibrium,
    not from the scene's statics (whose numbers ``riser solve`` prints).  An end the motion moves
    at t = 0 (a harmonic's A omega): the riser at rest is asked to jump, and a shock travels
    along it (steps of microseconds, spurious peaks of tension)."""
    if getattr(sim, "statics", None) is None:
        return []
    out = []
    for found in start_offsets(sim.scene, sim.statics):
        which, key = found["which"], found["key"]
        if found["moved"]:
            out.append(f"the {which} end's motion has moved it {found['moved']:.3g} m at t = 0, without a ramp: "
                       f"the run starts from the equilibrium with the end there, not from the scene's statics (the "
                       f"'static' values here are that state's); give {key} (s) to start from the statics")
        if found["speed"]:
            out.append(f"the {which} end's motion starts with a jump (at t = 0 it moves the end at "
                       f"{found['speed']:.3g} m/s, the riser at rest): a shock sets off along the riser (short "
                       f"steps, spurious peaks of tension); give {key} (s) to start it smoothly")
        if found["spin"]:
            out.append(f"the {which} end's motion starts with a jump (at t = 0 it turns the clamped end at "
                       f"{math.degrees(found['spin']):.3g} deg/s, the riser at rest): a bending shock sets off from "
                       f"it (steps down to nanoseconds); give {key} (s) to start it smoothly")
    return out


def setup_warnings(scene, statics, duration: float) -> list[str]:
    """The warnings known before a run (the start, a given first step, a ramp longer than the run, a
    time series file of gigabytes), for a front end to show before integrating: a shock's run can
    take minutes.  A motion an end cannot take, and a time series that stops inside the run while it
    still moves its end, are the run's SceneError, raised here first
    (:func:`analysis.simulation.check_end_motions`, :func:`analysis.simulation.check_series_cover_run`),
    so that no warning precedes them."""
    # a motion the run refuses is its one error line, not the last of these warnings
    check_end_motions(scene, static_end_positions(statics))
    check_series_cover_run(scene, statics, duration)
    sim = SimpleNamespace(scene=scene, statics=statics)
    return (start_jumps(sim) + given_step_warnings(scene) + ramp_warnings(scene, duration)
            + unused_band_warnings(scene, statics) + output_size_warnings(scene, statics, duration))


def _segment_value(sim: SceneSimulation, s: float, name: str) -> float:
    """The taper ``name`` (``EA``, ``outer_diameter``) of the segment at arc length s (m)."""
    for seg in sim.scene.segments:
        if seg.s0 <= s <= seg.s1:
            return float(getattr(seg, name).at((s - seg.s0) / seg.length))
    return float(getattr(sim.scene.segments[-1], name).at(1.0))


def _axial_rigidity(sim: SceneSimulation, s: float) -> float:
    return _segment_value(sim, s, "EA")


def _outer_diameter(sim: SceneSimulation, s: float) -> float:
    return _segment_value(sim, s, "outer_diameter")


def simulation_summary(sim: SceneSimulation) -> dict:
    """The headline numbers of a run (what ``riser simulate --json`` prints)."""
    r = sim.result
    features = getattr(sim.module, "FEATURES", None)
    out = {"scene": sim.scene.name, "variant": sim.info.get("variant"), "model": feature_words(features),
           "static_variant":
           sim.info.get("static_variant"), "planar": sim.info.get("planar"), "success": sim.success,
           "message": sim.message, "duration_s": sim.settings.duration, "settings": sim.info.get("settings"),
           "plan_turn_deg": sim.scene.plan_turn}
    if r is None:
        # the statics failed: say why as `riser solve` does (what it also tried, and the scene's
        # warnings, e.g. a riser too long to hang without folding on the seabed)
        statics = getattr(sim, "statics", None)
        told = statics.summary if statics is not None else {}
        out["statics_also_tried"] = list(told.get("recovery_failed") or ())
        out["warnings"] = list(told.get("warnings") or ())
        return out
    ext = sim.record.extremes
    out.update({
        "status": int(r.status), "t_reached_s": r.t_reached, "steps": r.steps, "rejected_steps": r.rejected,
        "newton_iterations": r.newton_iterations, "dt_min_s": r.dt_smallest, "dt_max_s": r.dt_largest, "integration_wall_time_s": r.wall_time,
        "wall_time_s": sim.wall_time,
        "wall_time_per_simulated_s": r.wall_time / r.t_reached if r.t_reached > 0 else None,
        "max_T_N": ext.get("max_T"), "min_T_N": ext.get("min_T"),
        "max_curvature_per_m": ext.get("max_curvature"),
        "max_bending_moment_Nm": None if sim.scene.cable else ext.get("max_bending_moment"),
        "top_T_N": _range(sim, "top_T_N"), "bottom_T_N": _range(sim, "bottom_T_N"),
        "extremes_sampled": ("in time at every accepted step and output time; in s on the collocation polynomial "
                             "of the extreme's time (T, curvature, bending moment), between the points"),
        "output_points": int(len(sim.s)), "output_times": int(len(sim.times)),
        # the s (m) over which the mesh has the moving touchdown's short intervals, or None
        "touchdown_band_m": sim.info.get("touchdown_band_m"),
        "timeseries_file": sim.info.get("timeseries_file"),
        "statistics": response_statistics(sim), "statistics_note": statistics_note(sim),
        "spectra": spectra_summary(response_spectra(sim)),
    })
    drift = top_position_drift(sim)
    # the run starts from the static state: where that leaves the model's validity, so does the run
    out["static_warnings"] = list(sim.statics.summary.get("warnings") or ())
    out["warnings"] = simulation_warnings(sim)
    waves = sim.scene.environment.waves
    if waves is not None and not waves.loads_on_riser:
        out["warnings"].append("the waves move the vessel only (environment.waves.loads_on_riser = false): no wave "
                               "loads act on the riser")
    if drift is not None:
        out["top_position_drift_m"] = drift
        excursion = end_excursion(sim.scene, static_end_positions(sim.statics), r.t_reached)
        out["end_excursion_m"] = excursion
        if drift > (DRIFT_WARN_FRACTION * excursion if excursion > 0.0 else DRIFT_WARN_FLOOR):
            share = f" ({drift / excursion:.2g} of the ends' largest excursion, {excursion:.3g} m)" if excursion else ""
            out["warnings"].append(
                f"the top drifted {drift:.3g} m from its prescribed position{share} (its velocity is prescribed "
                f"and its position follows from the integration, in time and along the riser): lower [dynamics] "
                f"tol ({sim.settings.tol:g} -> {sim.settings.tol / 10:g}) for the time error, raise [dynamics] "
                f"order ({sim.settings.order} -> {sim.settings.order + 2}) for the error in s")
    return out


#: The top's drift from its prescribed position is reported as a warning beyond this fraction of
#: the ends' largest excursion over the run (:func:`analysis.touchdown_zone.end_excursion`; the
#: motion the drift is an error of, whichever end moves), or beyond DRIFT_WARN_FLOOR m when no end
#: moves: the drift is the integration error of the position, in s and in time, and a thousandth
#: of the motion is where it starts to show in the tensions (measured on 10 m heave at 7 s: 4 cm of
#: drift at order 4 with the least tension 5 % off the order-8 value; on the regular-wave SCR's
#: 1.34 m surge the drift is the time error's: 2.0e-3 m at [dynamics] tol 1e-4, 1.4e-4 m at 1e-5,
#: same mesh and order; on a taut 100 m bar, EA/L = 1e6 N/m, heaved 1 mm at 1 s: 9.7e-5 m of drift
#: at tol 1e-4 with the top tension's amplitude 6.7 % under the closed form's, 3.9e-6 m and 0.29 %
#: at 1e-6, 9.7e-8 m and 6e-5 at 1e-8, tests/test_simulation_taut_bar.py).  No floor beside the
#: fraction while an end moves: a millimetre's floor hid that small heave's 10 %.
DRIFT_WARN_FRACTION, DRIFT_WARN_FLOOR = 1e-3, 1e-3


def top_position_drift(sim: SceneSimulation) -> float | None:
    """max over the output times of |r(L, t) - X(t)| (m) for the top's prescribed position X(t)
    (:func:`analysis.simulation.prescribed_end_position`: the static position moved rigidly with
    the vessel), when the top's velocity took the place of its position
    (:func:`analysis.simulation.dynamic_end_conditions`); None otherwise."""
    if not sim.info.get("top_velocity_prescribed") or not len(sim.times):
        return None
    x0 = static_end_positions(sim.statics)["top"]
    motion = end_motion(sim.scene, "top")       # X(t) as prescribed_end_position has it, at all times at once
    times = np.asarray(sim.times, dtype=float)
    base = np.array(x0, dtype=float)
    wanted = np.tile(base, (len(times), 1)) if motion is None else motion.positions(times, base)
    # the channels are in the scene's axes; the model's positions and conditions in its own (plan_turn)
    b = sim.scene.plan_turn
    wanted = user_vectors(wanted.T, b).T
    # a turn keeps an end's x and z both held or both free, or (a quarter turn) swaps them
    x, y, z = (p is not None for p in sim.scene.top.position)
    held = (z, y, x) if b and turn_matrix(b)[0, 0] == 0.0 else (x, y, z)
    worst = 0.0
    for i, c in enumerate("xyz"):
        if not held[i]:
            continue
        worst = max(worst, float(np.max(np.abs(sim.record.channels[f"top_{c}_m"] - wanted[:, i]))))
    return worst


def format_simulation_summary(summary: dict) -> str:
    """The summary as a few aligned lines."""
    lines = [f"scene {summary['scene']}: {summary['message']}"]
    if "steps" not in summary:
        lines += [f"  statics also tried, and failed: {how}" for how in summary.get("statics_also_tried", ())]
        lines += [f"  warning: {w}" for w in summary.get("warnings", ())]
        return "\n".join(lines) + "\n"
    lines.append(f"  model {summary['model']} ({summary['variant']})")
    if summary.get("plan_turn_deg"):
        lines.append(turn_note(summary["plan_turn_deg"]))
    # a run that stopped before its first accepted step has no step range
    steps = (f"dt {summary['dt_min_s']:.3g}..{summary['dt_max_s']:.3g} s" if summary.get("dt_min_s") is not None
             else "no step accepted")
    lines.append(f"  {summary['steps']} steps ({summary['rejected_steps']} rejected), {steps}, "
                 f"{summary['wall_time_per_simulated_s']:.3g} s wall per simulated s")
    for key, label, unit in (("max_T_N", "max effective tension", "N"), ("min_T_N", "min effective tension", "N"),
                             ("max_curvature_per_m", "max curvature", "rad/m"),
                             ("max_bending_moment_Nm", "max bending moment", "N m")):
        e = summary.get(key)
        if e is not None:
            lines.append(f"  {label:<22} {e['value']:.6g} {unit} at s = {e['s_m']:.2f} m, t = {e['t_s']:.3f} s")
    for key, label in (("top_T_N", "top tension"), ("bottom_T_N", "bottom tension")):
        e = summary.get(key)
        if e is not None:
            lines.append(f"  {label:<22} {e['min']:.6g} .. {e['max']:.6g} N (static {e['static']:.6g} N)")
    drift, excursion = summary.get("top_position_drift_m"), summary.get("end_excursion_m")
    # without a motion the drift is round-off (1e-13 m at rest), not a line of its own
    if drift is not None and (excursion or drift > DRIFT_WARN_FLOOR):
        lines.append(f"  {'top position drift':<22} {drift:.3g} m off the prescribed motion at the "
                     f"{summary['output_times']} outputs (ends' largest excursion {excursion:.3g} m; the top's "
                     f"velocity is prescribed)")
    lines.extend(_statistics_lines(summary.get("statistics"), summary.get("spectra")))
    if summary.get("statistics_note"):
        lines.append(f"  {summary['statistics_note']}")
    lines.extend(f"  warning (static state): {w}" for w in summary.get("static_warnings", ()))
    for w in summary.get("warnings", []):
        lines.append(f"  warning: {w}")
    return "\n".join(lines) + "\n"


#: The statistics printed: summary key, label, unit, scale of the printed value.
_STATISTICS_LINES = (("top_T_N", "top tension", "kN", 1e-3),
                     ("touchdown_curvature_per_m", "touchdown curvature", "rad/m", 1.0),
                     ("hangoff_eta_m", "hang-off elevation", "m", 1.0))


def _statistics_lines(stats: dict | None, spectra: dict | None) -> list[str]:
    """The post-ramp statistics and the spectra's settings as lines of the printed summary."""
    if not stats:
        return []
    left_out = "the ramp left out" if stats["start_s"] > 0.0 else "nothing ramps in"
    lines = [f"  from t = {stats['start_s']:.4g} s to {stats['end_s']:.4g} s ({stats['samples']} outputs; {left_out}):",
             f"    {'':<28}" + "".join(f"{k:>12}" for k in ("mean", "std", "min", "max"))]
    for key, label, unit, scale in _STATISTICS_LINES:
        e = stats.get(key)
        if e is None:
            continue
        missing = f" ({e['missing']} outputs without a touchdown)" if e["missing"] else ""
        lines.append(f"    {label + ' [' + unit + ']':<28}" + "".join(f"{e[k] * scale:>12.6g}" for k in
                                                                       ("mean", "std", "min", "max")) + missing)
    if spectra:
        lines.append(f"  spectra ({spectra['file']}): Welch, Hann segments of {spectra['segment_s']:.4g} s, "
                     f"{spectra['overlap_fraction']:.0%} overlap, {spectra['segments']} "
                     f"segment{'s' if spectra['segments'] != 1 else ''}, resolution "
                     f"{spectra['resolution_Hz']:.3g} Hz")
        top = spectra.get("top_T")
        if top is not None:
            lines.append(f"    top tension: m0 = {top['m0_N2']:.4g} N^2, peak at {top['peak_Hz']:.4g} Hz")
        eta, target = spectra.get("hangoff_eta"), spectra.get("target")
        if eta is not None and target is not None:
            lines.append(f"    hang-off elevation: m0 = {eta['m0_m2']:.4g} m^2 (the {target['kind']} sea's "
                         f"{target['m0_m2']:.4g} m^2), peak at {eta['peak_Hz']:.4g} Hz")
        if spectra.get("note"):
            lines.append(f"    {spectra['note']}")
    return lines


def write_channels(sim: SceneSimulation, path: Path) -> Path:
    """channels.csv: t and every channel of the recording, one row per output time."""
    return write_columns(["t_s", *sim.record.channels], [sim.times, *sim.record.channels.values()], path)


def plot_simulation(sim: SceneSimulation, path: Path) -> Path:
    """End tensions against time, envelopes along s, snapshots of the shape (object-oriented matplotlib)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rec = sim.record
    fig = Figure(figsize=(11, 8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2)
    ax = axes[0, 0]
    ax.plot(sim.times, rec.channels["top_T_N"] / 1e3, label="top")
    ax.plot(sim.times, rec.channels["bottom_T_N"] / 1e3, label="bottom")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("effective tension [kN]")
    ax.set_title("end tensions")
    ax.legend()
    ax = axes[0, 1]
    ax.fill_between(sim.s, rec.envelope_min["T"] / 1e3, rec.envelope_max["T"] / 1e3, alpha=0.4, label="min..max")
    ax.plot(sim.s, rec.static["T"] / 1e3, "k--", lw=0.8, label="static")
    ax.set_xlabel("s [m]")
    ax.set_ylabel("effective tension [kN]")
    ax.set_title("tension envelope")
    ax.legend()
    ax = axes[1, 0]
    ax.plot(sim.s, rec.envelope_max["curvature"], label="max curvature")
    ax.plot(sim.s, rec.static["curvature"], "k--", lw=0.8, label="static")
    ax.set_xlabel("s [m]")
    ax.set_ylabel("curvature [rad/m]")
    ax2 = ax.twinx()
    # dashed: with a uniform EI the moment's curve lies on the curvature's, which must stay visible
    moment, = ax2.plot(sim.s, rec.envelope_max["bending_moment"] / 1e3, color="C3", lw=0.8, ls="--",
                       label="max bending moment")
    ax2.set_ylabel("max bending moment [kN m]", color="C3")
    ax.set_title("curvature and bending-moment envelopes")
    handles, labels = ax.get_legend_handles_labels()
    ax.legend([*handles, moment], [*labels, moment.get_label()], loc="upper left")
    ax = axes[1, 1]
    # the horizontal axis along which the riser spans most below, the other on an axis of its own
    # above (a 3-D run's out-of-plane motion, metres beside a kilometre, would be a flat line)
    spans = [max(float(np.ptp(snap[i])) for snap in rec.snapshots) if rec.snapshots else 0.0 for i in (1, 3)]
    main, other = (("x", 1), ("z", 3)) if spans[0] >= spans[1] else (("z", 3), ("x", 1))
    for snap in rec.snapshots:
        ax.plot(snap[main[1]], snap[2], lw=0.8, label=f"t = {snap[0]:.3g} s")
    if any(np.any(snap[other[1]] != 0.0) for snap in rec.snapshots):
        side = ax.twiny()
        for k, snap in enumerate(rec.snapshots):
            side.plot(snap[other[1]], snap[2], lw=0.8, ls="--", color=f"C{k % 10}")
        side.set_xlabel(f"position {other[0]} [m] (dashed, top axis)")
    _at_least_wide(ax, SNAPSHOT_MIN_WIDTH * sim.scene.length)
    env = sim.scene.environment
    if env.y_seabed is not None:
        ax.axhline(env.y_seabed, color="saddlebrown", lw=1.0)
    if env.h_w is not None and math.isfinite(env.h_w):
        ax.axhline(env.h_w, color="tab:blue", lw=0.6, ls=":")
    ax.set_xlabel(f"{main[0]} [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("shape snapshots")
    ax.legend(fontsize=7)
    fig.suptitle(f"{sim.scene.name}: {sim.message}", fontsize=10)
    fig.savefig(path, dpi=110)
    return path


#: The snapshots' x axis spans at least this fraction of the riser's length: a vertical riser's x
#: is round-off (1e-13 m), which matplotlib's autoscale drew as a riser swinging across the panel.
SNAPSHOT_MIN_WIDTH = 1e-3


def _at_least_wide(ax, width: float) -> None:
    """Widen ``ax``'s x limits about their middle to ``width`` where they are narrower."""
    low, high = ax.get_xlim()
    if high - low < width:
        middle = 0.5 * (low + high)
        ax.set_xlim(middle - 0.5 * width, middle + 0.5 * width)


def write_simulation(sim: SceneSimulation, out_dir, plot: bool = True) -> list[Path]:
    """timeseries.nc (unless the run streamed it), channels.csv, spectra.csv (when the post-ramp
    window holds enough outputs), simulation.png and spectra.png (``plot``) and simulation.json in
    ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if sim.record is not None and len(sim.times):
        streamed = sim.info.get("timeseries_file")
        if streamed is not None:
            written.append(Path(streamed))
        elif sim.states is not None:
            written.append(write_timeseries(sim, out / "timeseries.nc"))
        written.append(write_channels(sim, out / "channels.csv"))
        spectra = response_spectra(sim)
        if spectra is not None:
            written.append(write_spectra(spectra, out / "spectra.csv"))
        if plot:
            written.append(plot_simulation(sim, out / "simulation.png"))
            if spectra is not None:
                written.append(plot_spectra(sim, spectra, out / "spectra.png"))
    written.append(write_json(simulation_summary(sim), out / "simulation.json"))
    return written


def write_timeseries(sim: SceneSimulation, path: Path) -> Path:
    """timeseries.nc of a run kept in memory (the same file a streamed run writes as it goes)."""
    from .recording import beside_variables
    from .simulation import _file_attributes
    from .timeseries_file import TimeSeriesFile

    extra = beside_variables(sim.scene, "touchdown_s" in sim.history)
    sink = TimeSeriesFile(path, sim.module, sim.s, _file_attributes(sim.scene, sim.info), extra)
    for k, t in enumerate(sim.times):
        sink(t, sim.states[k], {name: values[k] for name, values in sim.history.items()})
    return sink.close()
