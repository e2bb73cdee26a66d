"""What `riser simulate` reports and writes: the summary, the time series (netCDF), channels (CSV), plots.

* :func:`simulation_summary`: the headline numbers of a :class:`~analysis.simulation.SceneSimulation`
  (extremes of effective tension, curvature and bending moment with where and when, the end
  tensions' ranges, steps, rejected steps, wall time per simulated second, warnings);
* :func:`write_simulation`: ``timeseries.nc`` (every state and quantity at every output point
  and time, with units, and the scene as attributes; netCDF through xarray), ``channels.csv``
  (top and bottom tension, top position, curvature at the scene's ``curvature_at`` points),
  ``simulation.png`` (end tensions against time, envelopes along s, snapshots of the shape)
  and ``simulation.json`` (the summary);
* :func:`format_simulation_summary`: the summary as text.

Extremes are taken over the output times and the collocation points (the solution's own nodes
in s; between output times the steps are sampled by the integrator's cubic Hermite interpolant
at the output interval).  Units SI.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .output import write_json
from .simulation import SceneSimulation

#: Quantities written to the netCDF file besides the states, with their units.
QUANTITY_UNITS = {"T": "N", "P": "N", "curvature": "rad/m", "bending_moment": "N*m", "strain": "1",
                  "x": "m", "y": "m", "z": "m"}
#: Snapshots of the shape drawn in simulation.png.
SNAPSHOTS = 8


def _extreme(sim: SceneSimulation, name: str, largest: bool) -> dict | None:
    values = sim.history.get(name)
    if values is None or not values.size:
        return None
    k = int(np.argmax(values) if largest else np.argmin(values))
    i, j = np.unravel_index(k, values.shape)
    return {"value": float(values[i, j]), "s_m": float(sim.s[j]), "t_s": float(sim.times[i])}


def _range(sim: SceneSimulation, name: str, point: int) -> dict | None:
    values = sim.history.get(name)
    if values is None or not values.size:
        return None
    series = values[:, point]
    i, j = int(np.argmin(series)), int(np.argmax(series))
    return {"min": float(series[i]), "t_min_s": float(sim.times[i]), "max": float(series[j]),
            "t_max_s": float(sim.times[j]), "static": float(series[0])}


def simulation_warnings(sim: SceneSimulation) -> list[str]:
    """Model-validity warnings of a run: compression of a cable, strain beyond small strain."""
    out = []
    T = sim.history.get("T")
    if T is not None and T.size and sim.scene.cable and float(T.min()) < 0.0:
        k = np.unravel_index(int(np.argmin(T)), T.shape)
        out.append(f"the cable is in compression (T = {T[k]:.4g} N at s = {sim.s[k[1]]:.2f} m, "
                   f"t = {sim.times[k[0]]:.3f} s): a cable cannot carry it; the model is outside its validity")
    strain = sim.history.get("strain")
    if strain is not None and strain.size:
        from .validity import STRAIN_LIMIT

        worst = float(np.max(np.abs(strain)))
        if worst > STRAIN_LIMIT:
            out.append(f"strain reaches {worst:.3g} (> {STRAIN_LIMIT:g}, the small-strain model of T = EA e)")
    return out


def simulation_summary(sim: SceneSimulation) -> dict:
    """The headline numbers of a run (what ``riser simulate --json`` prints)."""
    r = sim.result
    out = {"scene": sim.scene.name, "variant": sim.info.get("variant"), "static_variant":
           sim.info.get("static_variant"), "planar": sim.info.get("planar"), "success": sim.success,
           "message": sim.message, "duration_s": sim.settings.duration, "settings": sim.info.get("settings")}
    if r is None:
        out["warnings"] = []
        return out
    steps = [h["dt"] for h in r.step_history]
    out.update({
        "status": int(r.status), "t_reached_s": r.t_reached, "steps": r.steps, "rejected_steps": r.rejected,
        "newton_iterations": r.newton_iterations, "dt_min_s": min(steps) if steps else None,
        "dt_max_s": max(steps) if steps else None, "integration_wall_time_s": r.wall_time,
        "wall_time_s": sim.wall_time,
        "wall_time_per_simulated_s": r.wall_time / r.t_reached if r.t_reached > 0 else None,
        "max_T_N": _extreme(sim, "T", True), "min_T_N": _extreme(sim, "T", False),
        "max_curvature_per_m": _extreme(sim, "curvature", True),
        "max_bending_moment_Nm": _extreme(sim, "bending_moment", True),
        "top_T_N": _range(sim, "T", -1), "bottom_T_N": _range(sim, "T", 0),
        "extremes_sampled": "at the output times and the collocation points",
        "output_points": int(len(sim.s)), "output_times": int(len(sim.times)),
    })
    drift = top_position_drift(sim)
    if drift is not None:
        out["top_position_drift_m"] = drift
    out["warnings"] = simulation_warnings(sim)
    return out


def top_position_drift(sim: SceneSimulation) -> float | None:
    """max over the output times of |r(L, t) - R(t)| (m) for the top's prescribed position R(t)
    (static position plus motion), when the top's velocity took the place of its position
    (:func:`analysis.simulation.dynamic_end_conditions`); None otherwise."""
    if not sim.info.get("top_velocity_prescribed") or not len(sim.times):
        return None
    from .motions import DOF_OF_POSITION, end_motion

    motion = end_motion(sim.scene, "top")
    worst = 0.0
    for c in ("x", "y", "z"):
        given = sim.scene.top.position["xyz".index(c)]
        if given is None or c not in sim.history:
            continue
        moved = np.array([motion.value(DOF_OF_POSITION[c], t) if motion is not None else 0.0 for t in sim.times])
        worst = max(worst, float(np.max(np.abs(sim.history[c][:, -1] - given - moved))))
    return worst


def format_simulation_summary(summary: dict) -> str:
    """The summary as a few aligned lines."""
    lines = [f"scene {summary['scene']}: {summary['message']}"]
    if "steps" not in summary:
        return "\n".join(lines) + "\n"
    lines.append(f"  variant {summary['variant']} ({'planar' if summary['planar'] else '3-D'}), "
                 f"{summary['steps']} steps ({summary['rejected_steps']} rejected), dt {summary['dt_min_s']:.3g}.."
                 f"{summary['dt_max_s']:.3g} s, {summary['wall_time_per_simulated_s']:.3g} s wall per simulated s")
    for key, label, unit in (("max_T_N", "max effective tension", "N"), ("min_T_N", "min effective tension", "N"),
                             ("max_curvature_per_m", "max curvature", "1/m"),
                             ("max_bending_moment_Nm", "max bending moment", "N m")):
        e = summary.get(key)
        if e is not None:
            lines.append(f"  {label:<22} {e['value']:.6g} {unit} at s = {e['s_m']:.2f} m, t = {e['t_s']:.3f} s")
    for key, label in (("top_T_N", "top tension"), ("bottom_T_N", "bottom tension")):
        e = summary.get(key)
        if e is not None:
            lines.append(f"  {label:<22} {e['min']:.6g} .. {e['max']:.6g} N (static {e['static']:.6g} N)")
    for w in summary.get("warnings", []):
        lines.append(f"  warning: {w}")
    return "\n".join(lines) + "\n"


def _dataset(sim: SceneSimulation):
    import xarray as xr  # only the writer pays its import

    module = sim.module
    units = getattr(module, "STATE_UNITS", {})
    docs = getattr(module, "STATE_DOCS", {})
    data = {}
    for i, name in enumerate(module.STATES):
        data[name] = (("time", "point"), sim.states[:, i, :], {"units": units.get(name, ""),
                                                              "long_name": docs.get(name, name)})
    for name, unit in QUANTITY_UNITS.items():
        if name in sim.history and name not in data:
            data[name] = (("time", "point"), sim.history[name], {"units": unit})
    ds = xr.Dataset(data, coords={"time": ("time", sim.times, {"units": "s"}),
                                  "s": ("point", sim.s, {"units": "m", "long_name": "unstretched arc length"})})
    ds.attrs.update({"title": f"riser simulate {sim.scene.name}", "scene": sim.scene.name,
                     "scene_file": str(sim.scene.path), "variant": str(sim.info.get("variant")),
                     "scene_toml": _scene_text(sim), "conventions": "SI units; y up; s from the bottom end",
                     "note": "points are the collocation points of the solution (segment joins twice)"})
    return ds


def _scene_text(sim: SceneSimulation) -> str:
    try:
        return Path(sim.scene.path).read_text(encoding="utf-8")
    except OSError:
        import json

        return json.dumps(sim.scene.raw, default=str)


def _channels(sim: SceneSimulation) -> tuple[list[str], np.ndarray]:
    h = sim.history
    names = ["t_s", "top_T_N", "bottom_T_N", "top_x_m", "top_y_m", "top_z_m"]
    cols = [sim.times, h["T"][:, -1], h["T"][:, 0], h["x"][:, -1], h["y"][:, -1], h["z"][:, -1]]
    for s_k in sim.scene.dynamics.curvature_at:
        j = int(np.argmin(np.abs(sim.s - s_k)))
        names.append(f"curvature_at_{s_k:g}m_per_m")
        cols.append(h["curvature"][:, j])
    return names, np.column_stack(cols)


def write_channels(sim: SceneSimulation, path: Path) -> Path:
    names, table = _channels(sim)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in table:
            writer.writerow([f"{v:.10g}" for v in row])
    return path


def plot_simulation(sim: SceneSimulation, path: Path) -> Path:
    """End tensions against time, envelopes along s, snapshots of the shape (object-oriented matplotlib)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    h = sim.history
    fig = Figure(figsize=(11, 8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2)
    ax = axes[0, 0]
    ax.plot(sim.times, h["T"][:, -1] / 1e3, label="top")
    ax.plot(sim.times, h["T"][:, 0] / 1e3, label="bottom")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("effective tension [kN]")
    ax.set_title("end tensions")
    ax.legend()
    ax = axes[0, 1]
    ax.fill_between(sim.s, h["T"].min(axis=0) / 1e3, h["T"].max(axis=0) / 1e3, alpha=0.4, label="min..max")
    ax.plot(sim.s, h["T"][0] / 1e3, "k--", lw=0.8, label="static")
    ax.set_xlabel("s [m]")
    ax.set_ylabel("effective tension [kN]")
    ax.set_title("tension envelope")
    ax.legend()
    ax = axes[1, 0]
    ax.plot(sim.s, h["curvature"].max(axis=0), label="max curvature")
    ax.plot(sim.s, h["curvature"][0], "k--", lw=0.8, label="static")
    ax.set_xlabel("s [m]")
    ax.set_ylabel("curvature [1/m]")
    ax2 = ax.twinx()
    ax2.plot(sim.s, h["bending_moment"].max(axis=0) / 1e3, color="C3", lw=0.8)
    ax2.set_ylabel("max bending moment [kN m]", color="C3")
    ax.set_title("curvature and bending-moment envelopes")
    ax.legend(loc="upper left")
    ax = axes[1, 1]
    picks = np.unique(np.linspace(0, len(sim.times) - 1, SNAPSHOTS).round().astype(int))
    for k in picks:
        ax.plot(h["x"][k], h["y"][k], lw=0.8, label=f"t = {sim.times[k]:.3g} s")
    env = sim.scene.environment
    if env.y_seabed is not None:
        ax.axhline(env.y_seabed, color="saddlebrown", lw=1.0)
    if env.h_w is not None and math.isfinite(env.h_w):
        ax.axhline(env.h_w, color="tab:blue", lw=0.6, ls=":")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("shape snapshots")
    ax.legend(fontsize=7)
    fig.suptitle(f"{sim.scene.name}: {sim.message}", fontsize=10)
    fig.savefig(path, dpi=110)
    return path


def write_simulation(sim: SceneSimulation, out_dir, plot: bool = True) -> list[Path]:
    """timeseries.nc, channels.csv, simulation.png (``plot``) and simulation.json in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if sim.result is not None and len(sim.times):
        path = out / "timeseries.nc"
        _dataset(sim).to_netcdf(path)
        written.append(path)
        written.append(write_channels(sim, out / "channels.csv"))
        if plot:
            written.append(plot_simulation(sim, out / "simulation.png"))
    written.append(write_json(simulation_summary(sim), out / "simulation.json"))
    return written
