"""Files of the analyses: profiles and branches as CSV, summaries as JSON, figures as PNG.

One place for everything ``riser solve``, ``riser solve --continue`` and
``riser modes`` write:

* statics (:func:`write_outputs`): ``profiles.csv``, ``profiles.png``,
  ``summary.json``;
* continuation (:func:`write_branch`): ``continuation.csv``,
  ``continuation.png``, ``continuation.json``;
* modes (:func:`write_modes`): ``modes.png``, ``root_loci.png`` (with
  ``--vary``), ``modes.json``.

JSON goes through the project's one encoder (:mod:`analysis.jsonio`: strict
JSON, non-finite numbers as null).  Figures are drawn on
:class:`matplotlib.figure.Figure` objects and saved directly (object-oriented
matplotlib, no pyplot): a caller's backend and open figures are never
touched.  The output points decide only what is written and drawn; the
numbers of the summaries come from the analyses.
"""
from __future__ import annotations

import csv
import math
import textwrap
from pathlib import Path
from typing import Any, Mapping

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from .continuation import OUTPUT_UNITS, SceneBranch
from .jsonio import to_json
from .modes import SceneModes, SceneTrace
from .quantities import PROFILE_UNITS
from .schema import MONITOR_OUTPUTS
from .setup import SceneProblem
from .statics import SceneSolution


def write_json(obj: Any, path: Path) -> Path:
    """``obj`` as indented strict JSON (:func:`analysis.jsonio.to_json`) in ``path``; returns the path."""
    path = Path(path)
    path.write_text(to_json(obj, indent=2) + "\n", encoding="utf-8")
    return path


def write_profiles_csv(prof: Mapping[str, np.ndarray], path) -> None:
    """The profiles as CSV: one column per quantity, the unit in the header, e.g. ``T (N)``."""
    names = list(PROFILE_UNITS)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([f"{n} ({PROFILE_UNITS[n]})" for n in names])
        for row in np.column_stack([prof[n] for n in names]):
            writer.writerow([f"{v:.10g}" for v in row])


def plot_profiles(sp: SceneProblem, prof: Mapping[str, np.ndarray], path) -> None:
    """A PNG of the shape (x-y, and z-y in 3-D), the tensions, curvature and bending moment along s."""
    scene = sp.scene
    fig = Figure(figsize=(11, 8), layout="constrained")
    ax = fig.subplots(2, 2)
    shape = ax[0, 0]
    shape.plot(prof["x"], prof["y"], label="x-y")
    if not sp.shape.planar:
        shape.plot(prof["z"], prof["y"], "--", label="z-y")
    env = scene.environment
    if env.in_water:
        shape.axhline(env.h_w, color="tab:blue", lw=0.8, alpha=0.6, label="sea surface")
        shape.axhline(env.y_seabed, color="tab:brown", lw=0.8, alpha=0.6, label="seabed")
    shape.set_xlabel("horizontal position x (or z) (m)")
    shape.set_ylabel("elevation y (m)")
    shape.set_title("shape")
    shape.legend(fontsize="small")
    tension = ax[0, 1]
    tension.plot(prof["s"], prof["T"] / 1e3, label="effective tension T")
    tension.plot(prof["s"], prof["P"] / 1e3, "--", label="wall tension P (II.91.2)")
    tension.set_xlabel("unstretched arc length s (m)")
    tension.set_ylabel("tension (kN)")
    tension.set_title("tension")
    tension.legend(fontsize="small")
    curv = ax[1, 0]
    curv.plot(prof["s"], prof["curvature"])
    curv.set_xlabel("unstretched arc length s (m)")
    curv.set_ylabel("curvature (rad/m)")
    curv.set_title("curvature")
    moment = ax[1, 1]
    moment.plot(prof["s"], prof["bending_moment"] / 1e3)
    moment.set_xlabel("unstretched arc length s (m)")
    moment.set_ylabel("bending moment (kN m)")
    moment.set_title("bending moment")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{scene.name} ({sp.variant})")
    fig.savefig(path, dpi=110)


def write_outputs(solution: SceneSolution, out_dir) -> list:
    """profiles.csv, profiles.png (as the scene's [solver.output] asks) and summary.json in out_dir."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    opts = solution.setup.scene.solver.output
    if solution.result.success and solution.profiles is not None:
        if opts.csv:
            write_profiles_csv(solution.profiles, out / "profiles.csv")
            written.append(out / "profiles.csv")
        if opts.plot:
            plot_profiles(solution.setup, solution.profiles, out / "profiles.png")
            written.append(out / "profiles.png")
    write_json(solution.summary, out / "summary.json")
    written.append(out / "summary.json")
    return written


#: Profiles kept for the shapes panel of continuation.png.
SHAPES_SHOWN = 12


def write_branch(branch: SceneBranch, out_dir) -> list:
    """continuation.csv, continuation.png and continuation.json in ``out_dir``.

    The parameter is named as the user wrote it (``SceneBranch.name``) in the CSV header,
    the plot and the JSON's ``parameter``; the JSON's ``parameter_canonical`` is the
    canonical key path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    names = list(MONITOR_OUTPUTS)
    path_csv = out / "continuation.csv"
    with open(path_csv, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["step", "branch", "status", f"{branch.name} ({branch.path.unit})", "newton_iterations",
                    "error_estimate", "n_nodes"] + [f"{n} ({OUTPUT_UNITS[n]})" for n in names])
        for p in branch.points:
            w.writerow([p.step, p.branch, p.status, f"{p.parameter:.12g}", p.iterations, f"{p.error_estimate:.3e}",
                        p.n_nodes] + [f"{p.outputs[n]:.10g}" for n in names])
    written = [path_csv]
    if branch.points:
        plot_branch(branch, out / "continuation.png")
        written.append(out / "continuation.png")
    write_json(branch.summary(), out / "continuation.json")
    written.append(out / "continuation.json")
    return written


def plot_branch(branch: SceneBranch, path) -> None:
    """The monitored output against the parameter (folds, bifurcations and unconfirmed sign changes of the
    bifurcation test marked) and the shapes."""
    req = branch.request
    fig = Figure(figsize=(12, 5), layout="constrained")
    ax, shapes = fig.subplots(1, 2)
    for b in sorted({p.branch for p in branch.points}):
        pts = [p for p in branch.points if p.branch == b]
        ax.plot([p.parameter for p in pts], [p.outputs[req.monitor] for p in pts], "o-", ms=3,
                label="starting branch" if b == 0 else "branch after the switch")
    for kind, marker, colour in (("bifurcation", "X", "tab:red"), ("fold", "^", "tab:purple"),
                                 ("unconfirmed sign change", "x", "tab:gray")):
        evs = [e for e in branch.events if e["kind"] == kind]
        if evs:
            ax.plot([e["parameter"] for e in evs], [e["outputs"][req.monitor] for e in evs], marker, color=colour,
                    ms=10, ls="none", label=f"{kind} at " + ", ".join(f"{e['parameter']:.6g}" for e in evs))
    if branch.failure:
        ax.axvline(branch.failure["parameter"], color="k", ls=":", label="failed step")
    unit = branch.path.unit
    ax.set_xlabel(f"{branch.name} [{unit}]")
    ax.set_ylabel(f"{req.monitor} [{OUTPUT_UNITS[req.monitor]}]")
    ax.set_title(f"{branch.scene.name}: {req.method} continuation")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    every = max(1, len(branch.shapes) // SHAPES_SHOWN)
    cmap = matplotlib.colormaps["viridis"]
    chosen = branch.shapes[::every]
    if chosen and chosen[-1] is not branch.shapes[-1]:
        chosen.append(branch.shapes[-1])      # the last point always shown
    for i, (lam, x, y, z) in enumerate(chosen):
        shapes.plot(x if branch.planar else np.hypot(x, z), y, color=cmap(i / max(len(chosen) - 1, 1)), lw=1,
                    label=f"{lam:.4g}" if i in (0, len(chosen) - 1) else None)
    shapes.set_xlabel("x [m]" if branch.planar else "horizontal distance sqrt(x^2 + z^2) [m]")
    shapes.set_ylabel("y [m]")
    shapes.set_title(f"shapes along the branch ({branch.name})")
    shapes.grid(True, alpha=0.3)
    shapes.legend(fontsize="small", title=f"{branch.name}")
    fig.savefig(path, dpi=110)


#: Modes drawn in the shape plot (the table shows all K).
PLOT_MODES = 6


def modes_document(result: SceneModes, trace: SceneTrace | None = None) -> dict:
    """The JSON document of ``riser modes``."""
    out = {"scene": result.scene.name, "status": result.status, "message": result.message,
           "success": result.success, "verdict": result.verdict, "modes": result.table(),
           "info": {k: v for k, v in result.info.items()}}
    if trace is not None:
        out["trace"] = {"key": trace.key, "values": [float(v) for v in trace.values], "verdicts": trace.verdicts,
                        "eigenvalues_re": [[float(z.real) for z in row] for row in trace.eigenvalues],
                        "eigenvalues_im": [[float(z.imag) for z in row] for row in trace.eigenvalues],
                        "thresholds": trace.thresholds}
    return out


def plot_shapes(result, path: Path) -> None:
    """Mode shapes over the static shape (x-y plane, and x-z when 3-D) as a PNG."""
    L = result.scene.length
    s = np.linspace(result.problem.segments[0].s0, result.problem.segments[-1].s1, 401)
    r0 = result.static_positions(s)
    dim = r0.shape[0]
    planes = [(0, 1, "x [m]", "y [m]")] + ([(0, 2, "x [m]", "z [m]")] if dim == 3 else [])
    fig = Figure(figsize=(6.5 * len(planes), 5.5))
    axes = fig.subplots(1, len(planes), squeeze=False)
    scale = 0.08 * max(float(np.ptp(r0[0])), float(np.ptp(r0[1])), 0.1 * L)
    for ax, (i, j, xl, yl) in zip(axes[0], planes):
        ax.plot(r0[i], r0[j], color="black", linestyle="--", linewidth=1.5, label="static shape")
        for q, m in enumerate(result.modes[:PLOT_MODES]):
            d = result.shape(q, s).real
            lab = (f"mode {m.index}: T = {m.period:.4g} s" if math.isfinite(m.period)
                   else f"mode {m.index}: real lambda = {m.eigenvalue.real:.3g} 1/s")
            ax.plot(r0[i] + scale * d[i], r0[j] + scale * d[j], linewidth=1.0, label=lab)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{result.scene.name}: mode shapes (max |dr| drawn as {scale:.3g} m) over the static shape",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_loci(trace, path: Path, title: str) -> None:
    """Argand diagram of the eigenvalues along the trace (colour = parameter value)."""
    fig = Figure(figsize=(7, 5.5))
    ax = fig.subplots()
    vals = np.repeat(trace.values[:, None], trace.eigenvalues.shape[1], axis=1)
    lam = trace.eigenvalues
    ok = np.isfinite(lam)
    sc = ax.scatter(lam.real[ok], lam.imag[ok], c=vals[ok], s=10, cmap="viridis")
    fig.colorbar(sc, ax=ax, label=trace.key)
    ax.axvline(0.0, color="black", linewidth=0.8)
    for th in trace.thresholds:
        ax.plot([th["eigenvalue_re"]], [th["eigenvalue_im"]], "rx", markersize=9,
                label=f"{th['kind']} at {trace.key} = {th['value']:.6g}")
    ax.set_xlabel("Re lambda [1/s]")
    ax.set_ylabel("Im lambda [1/s]")
    ax.set_title("\n".join(textwrap.wrap(title, 70)), fontsize=9)
    ax.grid(True, alpha=0.3)
    if trace.thresholds:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)



def write_modes(result: SceneModes, out_dir, trace: SceneTrace | None = None) -> list:
    """modes.png (when there are modes), root_loci.png (with a trace) and modes.json in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if result.problem is not None and result.modes:
        plot_shapes(result, out / "modes.png")
        written.append(out / "modes.png")
    if trace is not None:
        plot_loci(trace, out / "root_loci.png",
                  f"{result.scene.name}: root loci, {trace.key} [{trace.unit}] from {trace.values[0]:g} to "
                  f"{trace.values[-1]:g}")
        written.append(out / "root_loci.png")
    written.append(write_json(modes_document(result, trace), out / "modes.json"))
    return written
