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
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

from .jsonio import to_json
from .quantities import PROFILE_UNITS
from .schema import MONITOR_OUTPUTS, OUTPUT_UNITS

if TYPE_CHECKING:   # the results this module writes; not imported to write a statics summary
    from .continuation import SceneBranch
    from .modes import SceneModes, SceneTrace
    from .setup import SceneProblem
    from .statics import SceneSolution


#: Resolution of profiles.png (dots per inch): 11 x 8 in at 100 dpi is 1100 x 800 pixels.
PROFILE_DPI = 100
#: Height of the panel titles of profiles.png (axes fraction; the pad above it is matplotlib's).
#: Given, matplotlib does not place each title itself, which measures every tick label of the
#: panel's y axis for an offset text that might reach the title (a tenth of the drawing's time):
#: the panels have no decoration above their top edge, where the automatic place is this one too.
TITLE_Y = 1.0


def _figure(**kwargs):
    """A new :class:`matplotlib.figure.Figure` (matplotlib is imported here, on the first plot: a run
    that draws nothing does not pay for it)."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def _colormap(name: str):
    import matplotlib

    return matplotlib.colormaps[name]


def write_json(obj: Any, path: Path) -> Path:
    """``obj`` as indented strict JSON (:func:`analysis.jsonio.to_json`) in ``path``; returns the path."""
    path = Path(path)
    path.write_text(to_json(obj, indent=2) + "\n", encoding="utf-8")
    return path


def write_columns(names, columns, path) -> Path:
    """A CSV table: a header of ``names``, then one row per index of the equally long ``columns``
    (10 significant digits, as every CSV output); returns the path."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(list(names))
        for row in np.column_stack(list(columns)):
            writer.writerow([f"{v:.10g}" for v in row])
    return Path(path)


def write_profiles_csv(prof: Mapping[str, np.ndarray], path) -> None:
    """The profiles as CSV: one column per quantity, the unit in the header, e.g. ``T (N)``."""
    names = list(PROFILE_UNITS)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([f"{n} ({PROFILE_UNITS[n]})" for n in names])
        for row in np.column_stack([prof[n] for n in names]):
            writer.writerow([f"{v:.10g}" for v in row])


def shape_panel(shape, sp: SceneProblem, prof: Mapping[str, np.ndarray]):
    """Draw the shape on the axes ``shape``: x-y, and in 3-D z-y on an axis of its own along the top
    (an out-of-plane deflection of metres beside a span of a kilometre would be a flat line on the
    x axis) -- or z-y below and x-y above when the riser spans more along z; the sea surface and the
    seabed.  Returns the top axis (None for a planar scene)."""
    along_z = not sp.shape.planar and float(np.ptp(prof["z"])) > float(np.ptp(prof["x"]))
    main, other = ("z", "x") if along_z else ("x", "z")
    lines = shape.plot(prof[main], prof["y"], label=f"{main}-y")
    side = None
    if not sp.shape.planar:
        side = shape.twiny()
        lines += side.plot(prof[other], prof["y"], "--", color="tab:orange", label=f"{other}-y (top axis)")
        side.set_xlabel(f"{'out-of-plane ' if other == 'z' else ''}position {other} [m]", color="tab:orange")
        side.tick_params(axis="x", colors="tab:orange")
    env = sp.scene.environment
    if env.in_water:
        lines.append(shape.axhline(env.h_w, color="tab:blue", lw=0.8, alpha=0.6, label="sea surface"))
        lines.append(shape.axhline(env.y_seabed, color="tab:brown", lw=0.8, alpha=0.6, label="seabed"))
    shape.set_xlabel(f"horizontal position {main} [m]")
    shape.set_ylabel("elevation y [m]")
    shape.legend(lines, [line.get_label() for line in lines], fontsize="small", loc="upper left")
    return side


def plot_profiles(sp: SceneProblem, prof: Mapping[str, np.ndarray], path) -> None:
    """A PNG of the shape (x-y, and z-y in 3-D), the tensions, curvature and bending moment along s."""
    scene = sp.scene
    fig = _figure(figsize=(11, 8))
    ax = fig.subplots(2, 2)
    shape = ax[0, 0]
    if shape_panel(shape, sp, prof) is None:
        # in 3-D the z axis's label holds that place (a title above it would meet the figure's)
        shape.set_title("shape", y=TITLE_Y)
    tension = ax[0, 1]
    tension.plot(prof["s"], prof["T"] / 1e3, label="effective tension T")
    tension.plot(prof["s"], prof["P"] / 1e3, "--", label="wall tension P (II.91.2)")
    tension.set_xlabel("unstretched arc length s [m]")
    tension.set_ylabel("tension [kN]")
    tension.set_title("tension", y=TITLE_Y)
    tension.legend(fontsize="small", loc="upper left")
    curv = ax[1, 0]
    curv.plot(prof["s"], prof["curvature"])
    curv.set_xlabel("unstretched arc length s [m]")
    curv.set_ylabel("curvature [rad/m]")
    curv.set_title("curvature", y=TITLE_Y)
    moment = ax[1, 1]
    moment.plot(prof["s"], prof["bending_moment"] / 1e3)
    moment.set_xlabel("unstretched arc length s [m]")
    moment.set_ylabel("bending moment [kN m]")
    moment.set_title("bending moment", y=TITLE_Y)
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{scene.name} ({sp.variant})")
    # fixed margins instead of a layout engine: the same look at a fraction of the time
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.07, top=0.91, wspace=0.22, hspace=0.34)
    fig.savefig(path, dpi=PROFILE_DPI)


def write_outputs(solution: SceneSolution, out_dir, plot: bool | None = None,
                  timings: dict | None = None) -> list[Path]:
    """profiles.csv, profiles.png and summary.json in ``out_dir`` (the scene's ``[solver.output]``
    decides which; ``plot`` overrides its ``plot``).

    Parameters
    ----------
    solution : SceneSolution
    out_dir : path
    plot : bool, optional
        Draw profiles.png (None: as the scene says).
    timings : dict, optional
        Filled with the seconds each file took (``csv``, ``plot``, ``json``).

    Returns
    -------
    list of Path
        The files written, in order.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    clock = timings if timings is not None else {}
    opts = solution.setup.scene.solver.output
    plot = opts.plot if plot is None else plot
    if solution.result.success and solution.profiles is not None:
        if opts.csv:
            t0 = time.perf_counter()
            write_profiles_csv(solution.profiles, out / "profiles.csv")
            written.append(out / "profiles.csv")
            clock["csv"] = time.perf_counter() - t0
        if plot:
            t0 = time.perf_counter()
            plot_profiles(solution.setup, solution.profiles, out / "profiles.png")
            written.append(out / "profiles.png")
            clock["plot"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    written.append(write_json(solution.summary, out / "summary.json"))
    clock["json"] = time.perf_counter() - t0
    return written


def stale_files(out_dir, names=("profiles.csv", "profiles.png", "summary.json", "continuation.csv",
                                "continuation.png", "continuation.json", "modes.png", "root_loci.png",
                                "modes.json", "timeseries.nc", "channels.csv", "simulation.png",
                                "simulation.json", "spectra.csv", "spectra.png")) -> list[Path]:
    """The output files of an earlier run already in ``out_dir`` (what a new run there replaces)."""
    out = Path(out_dir)
    return [out / n for n in names if (out / n).is_file()]


#: Profiles kept for the shapes panel of continuation.png.
SHAPES_SHOWN = 12


def write_branch(branch: SceneBranch, out_dir, plot: bool = True) -> list:
    """continuation.csv, continuation.png (``plot``) and continuation.json in ``out_dir``.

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
    if plot and branch.points:
        plot_branch(branch, out / "continuation.png")
        written.append(out / "continuation.png")
    write_json(branch.summary(), out / "continuation.json")
    written.append(out / "continuation.json")
    return written


def plot_branch(branch: SceneBranch, path) -> None:
    """The monitored output against the parameter (folds, bifurcations and unconfirmed sign changes of the
    bifurcation test marked) and the shapes."""
    req = branch.request
    fig = _figure(figsize=(12, 5), layout="constrained")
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
    cmap = _colormap("viridis")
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


#: Mode-shape panels per row of modes.png (one small panel per mode, every listed mode drawn).
PANEL_COLUMNS = 4


#: Size of one mode-shape panel [in].
PANEL_SIZE = (3.6, 3.3)


def modes_document(result: SceneModes, trace: SceneTrace | None = None) -> dict:
    """The JSON document of ``riser modes`` (with ``undamped``: the undamped problem's own table too)."""
    out = {"scene": result.scene.name, "status": result.status, "message": result.message,
           "success": result.success, "verdict": result.verdict, "modes": result.table(),
           "info": {k: v for k, v in result.info.items()}, "static_warnings": result.static_warnings}
    free = result.undamped
    if free is not None:
        out["undamped"] = {"status": free.status, "message": free.message, "success": free.success,
                           "verdict": free.verdict, "modes": free.table(), "info": dict(free.info)}
    if trace is not None:
        out["trace"] = {"key": trace.key, "values": [float(v) for v in trace.values], "verdicts": trace.verdicts,
                        "eigenvalues_re": [[float(z.real) for z in row] for row in trace.eigenvalues],
                        "eigenvalues_im": [[float(z.imag) for z in row] for row in trace.eigenvalues],
                        "thresholds": trace.thresholds, "out_of_plane": trace.out_of_plane, "lifted": trace.lifted,
                        "static_warnings": trace.static_warnings}
    return out


def shape_view(direction: str, r0: np.ndarray) -> tuple[int, int]:
    """The (horizontal, vertical) position rows a mode is drawn in, of r0 (dim, M).

    The elevation x-y, except a mode across the x-y plane (direction "z"): seen from above
    (x-z) when the static shape spreads more horizontally than vertically (a catenary's laid
    part would otherwise collapse onto the seabed line), else from the side (z-y, a riser
    standing up).
    """
    if direction != "z" or r0.shape[0] < 3:
        return 0, 1
    return (0, 2) if float(np.ptp(r0[0])) >= float(np.ptp(r0[1])) else (2, 1)


def _mode_title(m) -> str:
    period = f"T = {m.period:.4g} s" if math.isfinite(m.period) else f"real lambda = {m.eigenvalue.real:.3g} 1/s"
    title = f"mode {m.index} ({m.direction}): {period}, zeta = {m.damping_ratio:.2g}"
    if m.undamped is not None:
        u = m.undamped
        title += "\nundamped " + (f"T = {u.period:.4g} s" if math.isfinite(u.period) else "real lambda")
    return title


def plot_shapes(result, path: Path) -> None:
    """Every listed mode's shape over the static shape as a PNG: one small panel per mode.

    Each panel is the plane of :func:`shape_view` (x-y, or x-z / z-y for a mode across the
    plane); the static shape dashed, the mode's real part drawn with max |dr| at a common
    scale; in elevation the seabed and the sea surface when the scene is in water.
    """
    L = result.scene.length
    s = np.linspace(result.problem.segments[0].s0, result.problem.segments[-1].s1, 401)
    r0 = result.static_positions(s)
    env = result.scene.environment
    scale = 0.08 * max(max(float(np.ptp(r)) for r in r0), 0.1 * L)
    K = len(result.modes)
    cols = min(K, PANEL_COLUMNS)
    rows = math.ceil(K / cols)
    fig = _figure(figsize=(PANEL_SIZE[0] * cols, PANEL_SIZE[1] * rows + 0.9), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    names = "xyz"
    colours = _colormap("tab10")
    for q, m in enumerate(result.modes):
        ax = axes[q // cols][q % cols]
        i, j = shape_view(m.direction, r0)
        d = result.shape(q, s).real
        ax.plot(r0[i], r0[j], color="black", linestyle="--", linewidth=1.0, label="static shape")
        ax.plot(r0[i] + scale * d[i], r0[j] + scale * d[j], color=colours(q % 10), linewidth=1.3,
                label=f"mode {m.index}")
        if j == 1 and env.y_seabed is not None:
            ax.axhline(env.y_seabed, color="tab:brown", linewidth=0.9, alpha=0.8, label="seabed")
        if j == 1 and env.in_water:
            ax.axhline(env.h_w, color="tab:blue", linewidth=0.9, alpha=0.6, label="sea surface")
        ax.set_xlabel(f"{names[i]} [m]", fontsize=8)
        ax.set_ylabel(f"{names[j]} [m]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_title(_mode_title(m), fontsize=8)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
    for q in range(K, rows * cols):
        axes[q // cols][q % cols].set_axis_off()
    handles = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if not lab.startswith("mode "):  # each panel's title names its mode
                handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="outside lower center", ncols=len(handles), fontsize=8)
    dims = "3-D" if r0.shape[0] == 3 else "planar"
    fig.suptitle(f"{result.scene.name}: {K} mode shapes ({dims}; max |dr| drawn as {scale:.3g} m) "
                 "over the static shape", fontsize=10)
    fig.savefig(path, dpi=110)


def plot_loci(trace, path: Path, title: str) -> None:
    """Argand diagram of the eigenvalues along the trace (colour = parameter value)."""
    fig = _figure(figsize=(7, 5.5))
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
