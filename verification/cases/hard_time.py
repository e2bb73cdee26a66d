"""Area ``hard``, time domain: stress cases of ``riser simulate`` (snap loads, a cable going slack).

Each runs a scene through the same code as ``riser simulate`` (:func:`analysis.simulate_scene`)
and records what the user must be told:

* ``hard.time.heave_snap``: the steel catenary riser of the example scenes under 10 m of heave
  at 7 s (a top velocity of 9 m/s): the effective tension swings into compression near the top
  and the touchdown whips (curvature ten times the static); the rod (EI > 0) stays well posed, so
  the run must reach its end, with the top following its prescribed position;
* ``hard.time.slack_cable``: the 1800 m line of the catenary cases (a cable, EI = 0) under 15 m
  of heave at 6 s: its top goes slack within the first half period; a cable's equations divide
  by T, so the right outcome is the run stopping there with the time, the residual and the reason,
  and a warning that the cable went slack and needs bending stiffness;
* ``hard.time.riser_3000m``: ``scenes/steel_catenary_riser_3000m.toml`` (4500 m of steel pipe in
  3000 m of water, 8 m surge and 3 m heave at 12 s, 72 s): it completes, its top tension history
  at the default time tolerance is converged against the run at a tenth of it, and the wall
  time per simulated second of both is recorded;
* ``hard.time.large_surge``: the SCR of the example scenes under 25 m of surge at 25 s (a top
  velocity of 6.3 m/s, 50 s): it completes, and the extremes of the effective tension are
  converged in the time tolerance;
* ``hard.time.three_hours``: the vessel-motion SCR simulated for three hours (10800 s, outputs
  every 1 s streamed to netCDF, ``keep=False``): it completes, the peak resident memory grows by
  less than THREE_HOURS_RSS_GROWTH from the first hour to the third, and the file holds every
  output time.  It took 1079 s of wall time on the shared, loaded 2-core machine (185325
  steps, 0.10 s per simulated second at tol 1e-3; ~0.06 s unloaded), past the runner's default
  900 s per case: run it with ``riser verify -k hard.time.three_hours --timeout 3600``.

* ``hard.time.euler_tipping``: a 10 m taut rod in air, pinned at both ends, its top carried along
  a circle about the bottom from 5 deg to 100 deg from the vertical in the y-z plane (a time
  series), so that its tangent passes the z axis, the direction where the Euler angles of II.14
  are singular (II.48, II.50 divide by cos theta), at t ~ 7.9 s; the 3-D model runs it.  The
  reference is the same motion in the x-y plane, run by the planar model, which has no
  singularity there: the run must warn of the closest approach with its time and place (the
  place and time where the planar twin's tangent is closest to its x axis), and its top tension
  and tangent must be the planar twin's -- or, if the step cannot go on, stop saying so.

Convergence in time (the 3000 m riser and the large surge): at the default tolerance tol = 1e-4 and at tol/10, on the
same mesh in s, the largest difference of the quantity over its run, over the largest |T| of the
run (the scale the tolerance is relative to), must be below tol^(2/3) = 2.2e-3: under local
error control a second-order method's global error is O(tol^(2/3)) of the state's scale, and
the tol/10 run is 10^(2/3) = 4.6x closer, so the difference is ~0.8x the coarse run's own error.
"""
from __future__ import annotations

import resource
import sys
import tempfile
from pathlib import Path

import numpy as np

import analysis
from analysis.reader import parse_scene
from analysis.simulation import output_times, simulate_scene, simulation_settings
from analysis.validity import EULER_COS_WARN
from solvers.dynamics import DynamicStatus
from analysis.simulation_output import simulation_summary

from ..bench.moordyn_peer import catenary_scene_text
from ..records import ROOT
from ..registry import Case, Measurement, register

#: The heave of the snap case: amplitude (m), period (s), ramp (s), simulated time (s).
SNAP_HEAVE = (10.0, 7.0, 7.0, 14.0)
#: The heave of the slack-cable case, the same.
SLACK_HEAVE = (15.0, 6.0, 6.0, 10.0)
#: How far the snap case's top may drift from its prescribed position at order 8 (m).  Why 1 cm:
#: a thousandth of the 10 m amplitude, where the drift (the spatial error of the position) starts
#: to show in the tensions; measured 4.1 cm at order 4, 1.2 cm at order 6, 0.58 cm at order 8 on
#: the statics' mesh (it does not change with the time tolerance: 1e-4 and 1e-5 give the same).
SNAP_DRIFT_TOL = 1e-2
SNAP_DRIFT_REASON = (f"{SNAP_DRIFT_TOL * 100:g} cm, a thousandth of the 10 m heave, where the drift (the spatial "
                     "error of the top's position) starts to show in the tensions; measured when it was set: 4.1 cm at "
                     "order 4, 1.2 cm at order 6, 0.58 cm at order 8 on the statics' mesh, the same at time "
                     "tolerance 1e-4 and 1e-5")


def _motion(dof: str, amplitude: float, period: float, ramp: float, duration: float,
            order: int | None = None) -> str:
    """The [dynamics] table of a ramped harmonic motion of the top in ``dof`` (and the collocation
    order, when given), outputs every 0.1 s."""
    order_line = "" if order is None else f"order = {order}\n"
    return f"""
[dynamics]
duration = {duration!r}
output_interval = 0.1
{order_line}[dynamics.top_motion]
ramp = {ramp!r}
[[dynamics.top_motion.harmonics]]
dof = "{dof}"
amplitude = {amplitude!r}
period = {period!r}
"""


def _heave(amplitude: float, period: float, ramp: float, duration: float, order: int | None = None) -> str:
    """The [dynamics] table of a ramped heave of the top."""
    return _motion("heave", amplitude, period, ramp, duration, order)


def _summary(text: str, label: str) -> dict:
    return simulation_summary(simulate_scene(parse_scene(text, label)))


def heave_snap_case() -> list[Measurement]:
    """The SCR under snap heave at the default order and at order 8: reaches the end (1/0); the
    top's drift from its prescribed position, the spatial error of the position (m): at the
    default order 4 on the statics' mesh it is recorded and must be warned of when large; at
    order 8 it must be below SNAP_DRIFT_TOL (convergence in s)."""
    scr = (ROOT / "scenes" / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    out = []
    for order in (None, 8):
        text = scr + _heave(*SNAP_HEAVE, order=order)
        summary = _summary(text, "scr_heave_snap.toml")
        details = {k: summary.get(k) for k in ("message", "steps", "rejected_steps", "min_T_N", "max_T_N",
                                               "max_curvature_per_m", "wall_time_per_simulated_s", "warnings",
                                               "top_position_drift_m")}
        details["order"] = order or "default (4)"
        out.append(Measurement(value=1.0 if summary["success"] else 0.0, reference=1.0,
                               metric="completed" if order is None else f"completed_order_{order}",
                               details=details))
        if not summary["success"]:
            continue
        drift = summary["top_position_drift_m"]
        if order is None:
            warned = any("drifted" in w for w in summary["warnings"])
            large = drift > SNAP_DRIFT_TOL
            out.append(Measurement(value=1.0 if warned == large else 0.0, reference=1.0,
                                   metric="drift_warned_when_large", details=details))
            out.append(Measurement(value=drift, reference=None, metric="top_position_drift_m", units="m",
                                   sense="info", details=details))
        else:
            out.append(Measurement(value=drift, reference=0.0, metric=f"top_position_drift_order_{order}_m",
                                   tolerance=SNAP_DRIFT_TOL, units="m",
                                   details=dict(details, tolerance_reason=SNAP_DRIFT_REASON)))
    return out


def slack_cable_case() -> list[Measurement]:
    """The catenary line under slackening heave: stopped with a reason and warned (1/0)."""
    summary = _summary(catenary_scene_text() + _heave(*SLACK_HEAVE), "cable_slack.toml")
    warned = any("slack" in w or "compression" in w for w in summary["warnings"])
    told = (not summary["success"] and bool(summary["message"])) and warned
    details = {k: summary.get(k) for k in ("message", "t_reached_s", "steps", "rejected_steps", "min_T_N",
                                           "warnings")}
    return [Measurement(value=1.0 if told else 0.0, reference=1.0, details=details)]

#: The time tolerances of the convergence comparisons: the scene default and a tenth of it.
TOL, FINER_TOL = 1e-4, 1e-5
#: Bound on a converged quantity's difference between TOL and FINER_TOL over the run's largest
#: |T| (module docstring: the global error of a second-order method under local control).
CONVERGED_TOL = TOL ** (2.0 / 3.0)
#: The large surge: amplitude (m), period (s), ramp (s), simulated time (s).
LARGE_SURGE = (25.0, 25.0, 25.0, 50.0)
#: The three-hour run: simulated time (s), output interval (s), time tolerance.  Why tol 1e-3: the
#: case is about memory, not accuracy (the convergence cases above judge that), and at 1e-4 the
#: run takes ~4x the steps (over an hour of wall time); why 1 s: 10801 output times, a 326 MB file.
THREE_HOURS = (10800.0, 1.0, 1e-3)
#: The simulated time after which the memory is read first (s): one hour, by when the run's
#: caches (netCDF's chunk cache of each variable, the allocator's pools) are filled.
FIRST_HOUR = 3600.0
#: Largest growth of the peak resident memory from the first hour to the end (bytes).  Why
#: 32 MiB: a streamed run still keeps 8 B per channel and output time (7200 outputs x 8
#: channels = 0.5 MB, :mod:`analysis.recording`), and allocator and HDF5 jitter of a few MB;
#: a run that kept its states (keep=True) holds ~67 kB more per output time (measured by
#: tracemalloc on this scene, tests/test_hard_time.py): 7200 x 67 kB = 480 MB, 15x the bound.
THREE_HOURS_RSS_GROWTH = 32 * 1024 * 1024


def _with_dynamics(text: str, label: str, **values) -> analysis.Scene:
    """The scene of ``text`` with [dynamics] keys replaced (tol, duration, output_interval, ...)."""
    raw = analysis.parse_raw(text, label)
    raw["dynamics"].update(values)
    return analysis.scene_from_raw(raw, label)


def _surge(amplitude: float, period: float, ramp: float, duration: float) -> str:
    """The [dynamics] table of a ramped surge of the top."""
    return _motion("surge", amplitude, period, ramp, duration)


def _converged_pair(text: str, label: str) -> tuple:
    """The runs at TOL and FINER_TOL (streamed nowhere, nothing kept but the recording)."""
    return tuple(simulate_scene(_with_dynamics(text, label, tol=tol), keep=False) for tol in (TOL, FINER_TOL))


def _run_details(sim) -> dict:
    summary = simulation_summary(sim)
    return {k: summary.get(k) for k in ("message", "t_reached_s", "steps", "rejected_steps", "dt_min_s", "dt_max_s",
                                        "max_T_N", "min_T_N", "max_curvature_per_m", "integration_wall_time_s",
                                        "wall_time_per_simulated_s", "warnings", "top_position_drift_m")}


def _convergence_tolerance_reason() -> str:
    return (f"tol^(2/3) = {CONVERGED_TOL:.2g} of the run's largest |T|: the global error of a second-order "
            f"method under local error control tol; the tol/10 run is 4.6x closer")


def riser_3000m_case() -> list[Measurement]:
    """The 3000 m SCR: completed at both tolerances (1/0); max_t |T_top(tol) - T_top(tol/10)| over
    max |T|; the wall time per simulated second at each tolerance (data, s/s)."""
    path = ROOT / "scenes" / "steel_catenary_riser_3000m.toml"
    coarse, fine = _converged_pair(path.read_text(encoding="utf-8"), str(path))
    details = {"tol": _run_details(coarse), "tol/10": _run_details(fine),
               "command": "riser simulate scenes/steel_catenary_riser_3000m.toml"}
    out = [Measurement(value=1.0 if coarse.success and fine.success else 0.0, reference=1.0, metric="completed",
                       details=details)]
    if not out[0].value:
        return out
    a, b = coarse.record.channels["top_T_N"], fine.record.channels["top_T_N"]
    k = int(np.argmax(np.abs(a - b)))
    scale = max(abs(coarse.record.extremes["max_T"]["value"]), abs(coarse.record.extremes["min_T"]["value"]))
    details = dict(details, largest_difference_N=float(abs(a[k] - b[k])), at_t_s=float(coarse.times[k]),
                   max_abs_T_N=scale, tolerance_reason=_convergence_tolerance_reason())
    out.append(Measurement(value=float(abs(a[k] - b[k])) / scale, reference=0.0,
                           metric="max_t |T_top(tol) - T_top(tol/10)| / max |T|",
                           tolerance=CONVERGED_TOL, sense="at_most", details=details))
    for label, sim in (("tol", coarse), ("tol_over_10", fine)):
        out.append(Measurement(value=sim.result.wall_time / sim.result.t_reached, reference=None,
                               metric=f"wall_time_per_simulated_s_{label}", units="s/s", sense="info",
                               details={"tol": sim.settings.tol, "steps": sim.result.steps,
                                        "timing": "wall time of the integration on a shared machine: noisy"}))
    return out


def large_surge_case() -> list[Measurement]:
    """The SCR under 25 m of surge: completed at both tolerances (1/0); the differences of the
    largest and the least effective tension (over (s, t)) between them, over max |T|."""
    text = (ROOT / "scenes" / "steel_catenary_riser.toml").read_text(encoding="utf-8") + _surge(*LARGE_SURGE)
    coarse, fine = _converged_pair(text, "scr_large_surge.toml")
    details = {"tol": _run_details(coarse), "tol/10": _run_details(fine)}
    out = [Measurement(value=1.0 if coarse.success and fine.success else 0.0, reference=1.0, metric="completed",
                       details=details)]
    if not out[0].value:
        return out
    ea, eb = coarse.record.extremes, fine.record.extremes
    scale = max(abs(ea["max_T"]["value"]), abs(ea["min_T"]["value"]))
    for key in ("max_T", "min_T"):
        out.append(Measurement(value=abs(ea[key]["value"] - eb[key]["value"]) / scale, reference=0.0,
                               metric=f"|{key}(tol) - {key}(tol/10)| / max |T|", tolerance=CONVERGED_TOL,
                               sense="at_most",
                               details=dict(details, tol_extreme=ea[key], finer_extreme=eb[key], max_abs_T_N=scale,
                                            tolerance_reason=_convergence_tolerance_reason())))
    return out


def _peak_rss_bytes() -> int:
    """The process's peak resident memory (bytes): ru_maxrss is in KiB on Linux, bytes on macOS."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak if sys.platform == "darwin" else peak * 1024)


def three_hours_case() -> list[Measurement]:
    """Three hours of the vessel-motion SCR streamed to disk: completed (1/0); the growth of the
    peak resident memory from the first hour to the end (bytes, at most THREE_HOURS_RSS_GROWTH);
    every output time in the file (1/0)."""
    import netCDF4

    path = ROOT / "scenes" / "steel_catenary_riser_vessel_motion.toml"
    duration, interval, tol = THREE_HOURS
    scene = _with_dynamics(path.read_text(encoding="utf-8"), str(path), duration=duration,
                           output_interval=interval, tol=tol)
    marks = {}

    def progress(t, steps, rejected):
        if "first_hour" not in marks and t >= FIRST_HOUR:
            marks["first_hour"] = {"t_s": t, "steps": steps, "peak_rss_bytes": _peak_rss_bytes()}

    with tempfile.TemporaryDirectory() as tmp:
        nc_path = Path(tmp) / "timeseries.nc"
        sim = simulate_scene(scene, progress=progress, keep=False, stream_to=nc_path)
        end_rss = _peak_rss_bytes()
        with netCDF4.Dataset(nc_path) as nc:
            file_times = np.asarray(nc["time"][:])
        file_bytes = nc_path.stat().st_size
    details = _run_details(sim)
    details.update(first_hour=marks.get("first_hour"), end_peak_rss_bytes=end_rss, file_bytes=file_bytes,
                   output_times=int(len(sim.times)), file_times=int(file_times.size),
                   wall_time_s=sim.wall_time, settings={"duration_s": duration, "output_interval_s": interval,
                                                        "tol": tol},
                   command="riser verify -k hard.time.three_hours --force --timeout 3600")
    out = [Measurement(value=1.0 if sim.success else 0.0, reference=1.0, metric="completed", details=details)]
    if "first_hour" in marks:
        growth = end_rss - marks["first_hour"]["peak_rss_bytes"]
        out.append(Measurement(value=float(growth), reference=0.0, metric="peak_rss_growth_after_first_hour",
                               units="B", tolerance=float(THREE_HOURS_RSS_GROWTH), sense="at_most",
                               details=dict(details, tolerance_reason=f"{THREE_HOURS_RSS_GROWTH / 2 ** 20:g} MiB: the channels' "
                                            "8 B per output time, allocator and HDF5 jitter; a kept run grows 15x more")))
    expected = output_times(simulation_settings(scene))[:len(sim.times)]
    whole = file_times.size == len(sim.times) and np.array_equal(file_times, expected)
    out.append(Measurement(value=1.0 if whole else 0.0, reference=1.0, metric="file_holds_every_output_time",
                           details=details))
    return out

#: The tipping rod: length (m), chord (m; the top's circle about the bottom: stretch 1e-4, T ~ 1e4 N),
#: the chord's angle from the vertical at the start and at the end (deg), the ramp between them
#: and the simulated time (s).
#: Why 5 deg at the start: a rod standing up is solved in the scene's axes (its chord's plan, 0.87 m, is
#: below a tenth of its length and no tangent is near z: analysis.plan_turn), so that the motion
#: carries its tangent through the z axis of the model; from 30 deg its plan would run along z and
#: the analyses would solve it turned a quarter turn, where it never comes near the singularity.
TIPPING = (9.999, 10.0, 5.0, 100.0, 10.0, 12.0)
#: The tipping runs' time tolerance.  Why 1e-3: at 1e-2 the top tension of the planar twin swings
#: between 2.5 and 10.7 kN, against 10.02..10.08 kN at 1e-3 (the short, taut rod's ringing after
#: the start is stepped over, not resolved); below 1e-3 the error estimate resolves the rod's
#: transverse modes (7 Hz and up) with steps of ~1e-7 s, limited by Omega_eta (the planar twin:
#: 378 steps at 1e-2, 2746 at 1e-3, 34353 at 1e-4, measured from a 30 deg start), which the 3-D model, ~7x costlier a step,
#: would take an hour over.  The tolerance of the comparison comes from the planar twin at 1e-3
#: and 1e-4 (TIPPING_ERROR_FACTOR).
TIPPING_TOL = 1e-3
#: The 3-D run may differ from its planar twin by this many times E = max_t |T(tol) - T(tol/10)|
#: of the planar run, as ``invariance.time.*`` (verification/cases/invariance_time.py): the global
#: error is ~1.27 E (tol^(2/3) scaling), two runs' errors add, and the other model may have 1.5x.
TIPPING_ERROR_FACTOR = 4.0


def tipping_rod_scene(plane: str, tol: float, directory: Path) -> analysis.Scene:
    """The tipping rod (TIPPING) in the ``plane`` "yz" (3-D: the top sways and heaves) or "xy"
    (planar: it surges and heaves), written with its motion's CSV into ``directory``."""
    length, chord, start, end, ramp, duration = TIPPING
    t = np.linspace(0.0, duration, 1201)
    a0, a1 = np.radians(start), np.radians(end)
    alpha = a0 + (a1 - a0) * (1.0 - np.cos(np.pi * np.minimum(t, ramp) / ramp)) / 2.0
    heave, side = chord * (np.cos(alpha) - np.cos(a0)), chord * (np.sin(alpha) - np.sin(a0))
    dof, across = ("sway", "z") if plane == "yz" else ("surge", "x")
    rows = "\n".join(",".join(f"{v:.15g}" for v in row) for row in zip(t, heave, side))
    (directory / f"tipping_{plane}.csv").write_text(f"t,heave,{dof}\n{rows}\n", encoding="utf-8")
    top = {"x": 0.0, "y": chord * float(np.cos(a0)), "z": 0.0, across: chord * float(np.sin(a0))}
    raw = {"riser": {"name": f"tipping_rod_{plane}"},
           "segments": [{"name": "rod", "length": length, "EA": 1.0e8, "EI": 1.0e3, "outer_diameter": 0.05,
                         "mass_per_length": 0.5}],
           "environment": {"medium": "air"},
           "ends": {"bottom": {"x": 0.0, "y": 0.0, "z": 0.0, "orientation": "pinned", "torsion": "fixed",
                               "psi_deg": 0.0},
                    "top": dict(top, orientation="pinned", torsion="free")},
           "dynamics": {"duration": duration, "output_interval": 0.05, "tol": tol,
                        "top_motion": {"time_series": f"tipping_{plane}.csv"}}}
    return analysis.scene_from_raw(raw, str(directory / f"tipping_{plane}.toml"))


def _zero_crossing(t: np.ndarray, f: np.ndarray) -> float | None:
    """The first time (s) where the samples f (K,) at t (K,) change sign, linearly interpolated; None if none."""
    k = np.flatnonzero(np.sign(f[1:]) != np.sign(f[:-1]))
    if not k.size:
        return None
    i = int(k[0])
    return float(t[i] - f[i] * (t[i + 1] - t[i]) / (f[i + 1] - f[i]))


def euler_tipping_case() -> list[Measurement]:
    """The tipping rod (module docstring): the 3-D run reached its end or stopped at the singularity
    (1/0); warned of the closest approach at the planar twin's time and place (1/0); its top
    tension against the planar twin's (N, at most TIPPING_ERROR_FACTOR E); its |cos theta| against
    the planar twin's |sin phi| (the same direction's z component seen in the x-y plane) at every
    output time and point (1, at most the planar angle's TIPPING_ERROR_FACTOR E)."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        planar = simulate_scene(tipping_rod_scene("xy", TIPPING_TOL, folder))
        finer = simulate_scene(tipping_rod_scene("xy", TIPPING_TOL / 10, folder))
        turned = simulate_scene(tipping_rod_scene("yz", TIPPING_TOL, folder))
    summary = simulation_summary(turned)
    details = {"3-D": _run_details(turned), "planar": _run_details(planar), "planar tol/10": _run_details(finer),
               "command": "riser verify -k hard.time.euler_tipping --force"}
    stopped_at_singularity = turned.result is not None and turned.result.status == DynamicStatus.EULER_SINGULARITY
    out = [Measurement(value=1.0 if turned.success or stopped_at_singularity else 0.0, reference=1.0,
                       metric="completed_or_stopped_at_the_singularity", details=details)]
    if not (planar.success and finer.success) or turned.record is None:
        return out
    n = len(turned.times)                     # the planar twin reached the end: compare what the 3-D run has
    sin_phi = np.abs(np.sin(np.radians(planar.history["phi_deg"][:n])))
    near = turned.record.extremes.get("min_cos_theta")
    warned = [w for w in summary["warnings"] if "Euler-angle singularity" in w]
    # every point's tangent passes the singular direction once; at the warned point, the planar
    # twin's tangent must cross its x axis (cos phi = +-1, sin phi through 0) at the warned time,
    # to within the output interval at which the twin is sampled -- over the twin's whole run: a 3-D
    # run that stops at the singularity (measured: at t = 7.51624 s, the twin crossing at 7.51615 s)
    # has no output after the crossing
    crossing = None
    if near is not None:
        point = int(np.argmin(np.abs(planar.s - near["s_m"])))
        crossing = _zero_crossing(planar.times, np.sin(np.radians(planar.history["phi_deg"][:, point])))
    at_place = (near is not None and near["value"] < EULER_COS_WARN and len(warned) == 1 and crossing is not None
                and abs(near["t_s"] - crossing) <= turned.settings.output_interval)
    # every warning of the 3-D run under "warnings", as the other cases keep them (the report lists
    # them with the model-validity warnings), the singularity's under "warning"
    details = dict(details, warnings=summary["warnings"], warning=warned, closest=near,
                   planar_crossing_t_s=crossing)
    out.append(Measurement(value=1.0 if at_place else 0.0, reference=1.0, metric="warned_with_time_and_place",
                           details=details))
    T2, T3 = planar.record.channels["top_T_N"], turned.record.channels["top_T_N"]
    E = float(np.max(np.abs(T2 - finer.record.channels["top_T_N"])))
    out.append(Measurement(value=float(np.max(np.abs(T3 - T2[:n]))), reference=0.0, metric="top_tension_vs_planar",
                           units="N", tolerance=TIPPING_ERROR_FACTOR * E, sense="at_most",
                           details=dict(details, error_estimate_N=E, tolerance_reason=f"{TIPPING_ERROR_FACTOR:g} x E, "
                                        "E = max_t |T(tol) - T(tol/10)| of the planar twin")))
    phi_E = float(np.max(np.abs(np.radians(planar.history["phi_deg"]) - np.radians(finer.history["phi_deg"]))))
    cos_theta = np.abs(np.cos(np.radians(turned.history["theta_deg"])))
    out.append(Measurement(value=float(np.max(np.abs(cos_theta - sin_phi))), reference=0.0,
                           metric="tangent_vs_planar", tolerance=TIPPING_ERROR_FACTOR * phi_E, sense="at_most",
                           details=dict(details, error_estimate_rad=phi_E, tolerance_reason=f"{TIPPING_ERROR_FACTOR:g} x "
                                        "E_phi (|d|sin phi|| <= |d phi|), E_phi = max |phi(tol) - phi(tol/10)| of "
                                        "the planar twin")))
    return out


#: The three-hour run's wall-time limit (s): measured 1079 s on the shared 2-core machine under load
#: (0.10 s per simulated second), past the runner's default 900 s; a third of the limit to spare.
THREE_HOURS_TIME_LIMIT = 3600.0


def _register(name: str, compute, variant: str, reference: str, metric: str, reason: str,
              time_limit: float | None = None) -> None:
    register(Case(name=f"hard.time.{name}", area="hard", variant=variant, reference=reference, metric=metric,
                  tolerance=0.0, tolerance_reason=reason, compute=compute, quick=False, time_limit=time_limit))


def register_cases() -> None:
    register(Case(name="hard.time.heave_snap", area="hard", variant="dynamic (planar rod, strip + seabed)",
                  reference="the run reaches its end (the rod stays well posed in compression); the top's "
                            "position is the prescribed one",
                  metric="completed", tolerance=0.0,
                  tolerance_reason="completed is 1 or 0: an exact comparison with the right outcome",
                  compute=heave_snap_case, quick=False))
    register(Case(name="hard.time.slack_cable", area="hard", variant="dynamic (planar cable, strip + seabed)",
                  reference="a cable that goes slack cannot be followed (its equations divide by T): the run "
                            "stops with the time, the residual and the reason, and warns",
                  metric="stopped_and_warned", tolerance=0.0,
                  tolerance_reason="1 or 0: an exact comparison with the right outcome",
                  compute=slack_cable_case, quick=False))
    for name, compute, what in (("riser_3000m", riser_3000m_case, "its top tension history"),
                                ("large_surge", large_surge_case, "the tension extremes")):
        _register(name, compute, "dynamic (planar rod, strip + seabed)",
                  f"the run completes; {what} at tol = 1e-4 within tol^(2/3) of max |T| of those at tol = 1e-5",
                  "completed", "completed is 1 or 0; the convergence measurements carry their own tolerance "
                               "(tol^(2/3), the global error of a second-order method under local control)")
    _register("euler_tipping", euler_tipping_case, "dynamic (3-D rod with torsion, air)",
              "the planar model on the same motion turned into the x-y plane (no singularity there); the "
              "closest approach warned with its time and place", "completed_or_stopped_at_the_singularity",
              "1 or 0; the comparisons with the planar twin carry their own tolerance (TIPPING_ERROR_FACTOR x "
              "the planar run's time error)")
    _register("three_hours", three_hours_case, "dynamic (planar rod, strip + seabed)",
              "three hours streamed to disk complete in bounded memory, with every output time in the file",
              "completed",
              "completed and file_holds_every_output_time are 1 or 0; the memory growth has its own bound "
              "(THREE_HOURS_RSS_GROWTH)", time_limit=THREE_HOURS_TIME_LIMIT)

register_cases()
