"""The files of a sweep: one tidy table (Parquet and CSV), plots chosen from its shape, an HTML page.

* ``sweep.parquet`` and ``sweep.csv``: one row per case (``case``, the varied
  values under their key paths, the outputs, ``status``, ``reason``, ``warnings``,
  ``wall_time_s``, ``worker``, ``key``), loadable with ``pandas.read_parquet``
  / ``read_csv``;
* ``sweep_<output>.png`` per output: a line against the one varied key, or a
  heat map over a grid of two keys (an unsolved case is a blank cell marked x);
  other shapes (a zip of several keys, three or more keys) get no plot;
* ``sweep.html``: the counts, the plots (embedded) and the table, one page that
  a report can include.

Matplotlib is used through its object-oriented API on an Agg canvas: the
global backend is never changed.
"""
from __future__ import annotations

import base64
import html
from pathlib import Path

import numpy as np

from .sweep import STATUSES, SweepRun

#: Columns of the table after the varied values and the outputs.
TRAILING = ("status", "reason", "warnings", "wall_time_s", "worker", "key")


def sweep_table(run: SweepRun):
    """The rows as a pandas DataFrame (columns in the order of the module docstring), case order."""
    import pandas as pd

    sweep = run.sweep
    columns = ["case", *sweep.keys, *sweep.columns, *TRAILING]
    return pd.DataFrame([{c: row.get(c) for c in columns} for row in run.rows], columns=columns)


def plot_kind(run: SweepRun) -> str | None:
    """``"line"`` (one key), ``"map"`` (a grid of two keys), or None (no plot for this shape)."""
    sweep = run.sweep
    if len(sweep.vary) == 1:
        return "line"
    if len(sweep.vary) == 2 and sweep.combine == "grid":
        return "map"
    return None


def _figure():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.4), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _label(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit and unit != "1" else name


def plot_output(run: SweepRun, table, output: str, path: Path) -> Path:
    """Draw ``output`` against the varied key(s) (:func:`plot_kind`) to ``path``."""
    sweep = run.sweep
    fig = _figure()
    ax = fig.add_subplot()
    unit = sweep.units()[output]
    ok = (table["status"] == "ok").to_numpy()
    values = table[output].to_numpy(dtype=float)
    first = sweep.vary[0]
    if plot_kind(run) == "line":
        x = table[first.name].to_numpy(dtype=float)
        order = np.argsort(x[ok], kind="stable")              # the values may be listed in any order
        ax.plot(x[ok][order], values[ok][order], "o-", label="solved")
        if (~ok).any():
            ax.plot(x[~ok], np.zeros(int((~ok).sum())), "x", color="C3", transform=ax.get_xaxis_transform(),
                    label="not solved", clip_on=False)
            ax.legend()
        ax.set_xlabel(_label(first.name, first.path.unit))
        ax.set_ylabel(_label(output, unit))
        if first.spacing == "log":
            ax.set_xscale("log")
    else:
        second = sweep.vary[1]
        shape = (len(first.values), len(second.values))
        grid = np.where(ok, values, np.nan).reshape(shape)      # a grid varies the last key fastest
        mesh = ax.pcolormesh(np.asarray(second.values), np.asarray(first.values), grid, shading="nearest")
        fig.colorbar(mesh, ax=ax, label=_label(output, unit))
        if np.isfinite(grid).all() and min(shape) > 1:
            lines = ax.contour(np.asarray(second.values), np.asarray(first.values), grid, colors="k",
                               linewidths=0.6)
            ax.clabel(lines, fontsize=7)
        bad = ~ok.reshape(shape)
        if bad.any():
            i, j = np.nonzero(bad)
            ax.plot(np.asarray(second.values)[j], np.asarray(first.values)[i], "x", color="C3", label="not solved")
            ax.legend()
        ax.set_xlabel(_label(second.name, second.path.unit))
        ax.set_ylabel(_label(first.name, first.path.unit))
        if second.spacing == "log":
            ax.set_xscale("log")
        if first.spacing == "log":
            ax.set_yscale("log")
    ax.set_title(f"{sweep.name}: {output}")
    fig.savefig(path, dpi=110)
    return path


def _page(run: SweepRun, table, plots: list[Path]) -> str:
    sweep = run.sweep
    counts = ", ".join(f"{n} {s}" for s, n in run.counts().items() if n)
    images = "".join(f'<figure><img alt="{html.escape(p.stem)}" src="data:image/png;base64,'
                     f'{base64.b64encode(p.read_bytes()).decode()}"></figure>\n' for p in plots)
    if not plots:
        images = "<p>No plot for this shape of sweep (a line needs one key, a map a grid of two).</p>\n"
    keys = "; ".join(f"{html.escape(v.name)} ({len(v.values)} values)" for v in sweep.vary)
    return ("<!doctype html>\n<html><head><meta charset=\"utf-8\">"
            f"<title>sweep {html.escape(sweep.name)}</title>"
            "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse;font-size:12px}"
            "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}img{max-width:100%}</style>"
            f"</head><body>\n<h1>Sweep {html.escape(sweep.name)}</h1>\n"
            f"<p>Base scene {html.escape(str(sweep.base.path))}, {html.escape(sweep.analysis)}; "
            f"{html.escape(sweep.combine)} of {keys}: {len(run.rows)} cases ({html.escape(counts)}).</p>\n"
            f"{images}{table.to_html(index=False, na_rep='', float_format=lambda v: f'{v:.8g}')}\n"
            "</body></html>\n")


def write_sweep(run: SweepRun, out_dir: str | Path, plot: bool = True) -> list[Path]:
    """Write sweep.parquet, sweep.csv, the plots and sweep.html into ``out_dir``; the paths written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = sweep_table(run)
    written = [out / "sweep.parquet", out / "sweep.csv"]
    table.to_parquet(written[0], index=False)
    table.to_csv(written[1], index=False)
    plots = []
    if plot and plot_kind(run) is not None:
        plots = [plot_output(run, table, name, out / f"sweep_{name}.png") for name in run.sweep.columns]
    page = out / "sweep.html"
    page.write_text(_page(run, table, plots), encoding="utf-8")
    return written + plots + [page]


def _count(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural unless n is 1: "1 case", "3 cases"."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def format_sweep(run: SweepRun) -> str:
    """The printed summary: cases, counts by status, where they ran, computed vs cached, wall time."""
    counts = run.counts()
    ran = "nothing to run (every case from the cache)" if run.where.startswith("nowhere") else f"ran on {run.where}"
    lines = [f"sweep {run.sweep.name}: {_count(len(run.rows), 'case')} "
             f"({', '.join(f'{counts[s]} {s}' for s in STATUSES)})",
             f"{ran}: {run.computed} computed, {len(run.rows) - run.computed} from the cache, "
             f"{run.wall_time_s:.1f} s ({_chains(run)})"]
    if run.sweep.out_of_plane:
        lines.append("modes: planar cases' from the 3-D linear problem (in-plane and out-of-plane modes, "
                     "numbered as the 3-D cases')")
    for row in run.rows:
        if row["status"] != "ok":
            lines.append(f"  case {row['case']} {row['status']}: {row['reason']}")
        if row.get("warnings"):
            lines.append(f"  case {row['case']} WARNING: {row['warnings']}")
    return "\n".join(lines) + "\n"


def sweep_summary(run: SweepRun, written: list[Path]) -> dict:
    """What ``riser sweep --json`` prints."""
    return {"sweep": run.sweep.name, "cases": len(run.rows), "counts": run.counts(), "where": run.where,
            "computed": run.computed, "cached": len(run.rows) - run.computed, "wall_time_s": run.wall_time_s,
            "continuation": run.sweep.continuation, "chains": len(run.sweep.chains()),
            **({"out_of_plane": run.sweep.out_of_plane} if run.sweep.analysis == "modes" else {}),
            "files": [str(p) for p in written]}


def _chains(run: SweepRun) -> str:
    """How the cases were grouped: the chains of neighbour continuation, or one task each."""
    if not run.sweep.continuation:
        return "no neighbour continuation: one task a case"
    return f"neighbour continuation in {_count(len(run.sweep.chains()), 'chain')}"
