"""Draw the figure specs that records carry (``details["figures"]``) with matplotlib.

A spec (the shared record convention) is a JSON dict::

    {"title": str, "x_label": str, "y_label": str, "log_x": bool, "log_y": bool,
     "kind": "line" | "scatter" | "argand", "aspect_equal": bool (optional),
     "series": [{"label": str, "x": [float], "y": [float], "role": "computed" | "reference"}],
     "command": str}

:func:`draw` turns one into a PNG data URI (inline, so the page needs no
network): reference series dashed and black, computed ones as markers (with a
solid line for ``"line"``), log axes as asked (non-positive values are dropped
from a log axis, and the figure says how many), argand plots with equal axes
and the real and imaginary axes drawn.  A spec that cannot be drawn gives a
:class:`Drawn` with ``error`` set instead of an exception, so one bad record
never stops the report.
"""
from __future__ import annotations

import base64
import dataclasses
import io
import json
import math
from typing import Any, Mapping

KINDS = ("line", "scatter", "argand")
ROLES = ("computed", "reference")
#: Largest number of points drawn per series (the convention asks <= ~2000).
MAX_POINTS = 5000
FIGSIZE = (6.4, 4.0)
DPI = 96
#: Font size of a figure's title [pt].
TITLE_FONTSIZE = 10
#: Average width of a character of the title font, in units of its size (DejaVu
#: Sans, matplotlib's default, is about 0.55-0.6 em wide on running text).
TITLE_CHAR_EM = 0.6


def title_width(figsize: tuple[float, float] = FIGSIZE, fontsize: float = TITLE_FONTSIZE) -> int:
    """Characters of title per line that fit across a figure ``figsize`` inches wide.

    The axes' title is centred over the whole figure (constrained layout), and a
    line longer than the figure is cut at its edges: 72 pt per inch over the
    average character width, less a little for the margins.
    """
    return max(20, int(figsize[0] * 72 / (TITLE_CHAR_EM * fontsize)) - 4)


def wrap_title(title: str, width: int | None = None) -> str:
    """``title`` broken into lines of at most ``width`` characters (at spaces; existing
    line breaks kept), so that no line is wider than the figure."""
    import textwrap
    width = width or title_width()
    return "\n".join(textwrap.fill(line, width, break_long_words=False, break_on_hyphens=False) or line
                     for line in title.split("\n"))


class SpecError(ValueError):
    """A figure spec that does not follow the convention (the message names the key)."""


@dataclasses.dataclass(frozen=True)
class Drawn:
    """A drawn figure: ``uri`` (PNG data URI) or ``error`` (why it could not be drawn).

    Attributes
    ----------
    title, command : str
    uri : str or None
    error : str or None
    dropped : int
        Points left out of a log axis (<= 0) or not finite.
    shows : str
        What the figure plots, for its caption (:func:`shows`).
    """

    title: str
    command: str
    uri: str | None
    error: str | None = None
    dropped: int = 0
    shows: str = ""


def shows(spec: Mapping) -> str:
    """What a validated spec plots, in words for a caption: "F [N] against t [s]; dashed black:
    closed form" -- its axes, and which series are drawn as references, so that a caption says
    what is drawn even when the title names only the case."""
    if not (spec["x_label"] or spec["y_label"]):
        return ""
    text = f"{spec['y_label'] or 'y'} against {spec['x_label'] or 'x'}"
    refs = [s["label"] for s in spec["series"] if s["role"] == "reference"]
    if refs:
        style = "black points" if spec["kind"] == "scatter" else "dashed black"
        text += f"; {style}: {'; '.join(refs)}"
    return text


def _floats(values: Any, where: str) -> list[float]:
    if not isinstance(values, (list, tuple)):
        raise SpecError(f"{where}: expected a list of numbers, got {type(values).__name__}")
    out = []
    for v in values:
        if v is None:
            out.append(math.nan)
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append(float(v))
        else:
            raise SpecError(f"{where}: expected numbers, got {v!r}")
    return out


def validate(spec: Mapping) -> dict:
    """The spec with defaults filled in; :class:`SpecError` naming the bad key otherwise."""
    if not isinstance(spec, Mapping):
        raise SpecError(f"figure spec: expected a JSON object, got {type(spec).__name__}")
    kind = spec.get("kind", "line")
    if kind not in KINDS:
        raise SpecError(f"kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    series = spec.get("series")
    if not isinstance(series, (list, tuple)) or not series:
        raise SpecError("series: expected a non-empty list of series")
    clean = []
    for i, s in enumerate(series):
        if not isinstance(s, Mapping):
            raise SpecError(f"series[{i}]: expected an object with label, x, y, role")
        x, y = _floats(s.get("x"), f"series[{i}].x"), _floats(s.get("y"), f"series[{i}].y")
        if len(x) != len(y):
            raise SpecError(f"series[{i}]: x has {len(x)} points, y has {len(y)}")
        role = s.get("role", "computed")
        if role not in ROLES:
            raise SpecError(f"series[{i}].role: expected computed or reference, got {role!r}")
        clean.append({"label": str(s.get("label", f"series {i}")), "x": x[:MAX_POINTS], "y": y[:MAX_POINTS],
                      "role": role})
    return {"title": str(spec.get("title", "")), "x_label": str(spec.get("x_label", "")),
            "y_label": str(spec.get("y_label", "")), "log_x": bool(spec.get("log_x", False)),
            "log_y": bool(spec.get("log_y", False)), "kind": kind,
            "aspect_equal": bool(spec.get("aspect_equal", kind == "argand")),
            "series": clean, "command": str(spec.get("command", ""))}


def _kept(x: list[float], y: list[float], log_x: bool, log_y: bool) -> tuple[list, list, int]:
    """Points that can be drawn: finite, and positive on a log axis."""
    kx, ky = [], []
    for a, b in zip(x, y):
        if math.isfinite(a) and math.isfinite(b) and (a > 0 or not log_x) and (b > 0 or not log_y):
            kx.append(a)
            ky.append(b)
    return kx, ky, len(x) - len(kx)


def figure_png(spec: Mapping) -> tuple[bytes, int]:
    """PNG bytes of a validated spec, and the number of points dropped."""
    fig, dropped = build_figure(spec)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue(), dropped


def build_figure(spec: Mapping):
    """The matplotlib Figure of a spec (validated here), and the number of points dropped."""
    from matplotlib.figure import Figure  # no pyplot: no GUI backend, no global state

    spec = validate(spec)
    fig = Figure(figsize=FIGSIZE, layout="constrained")
    ax = fig.add_subplot()
    dropped = 0
    computed_markers = "osD^v<>ph*"
    n_computed = n_reference = 0
    for s in spec["series"]:
        x, y, lost = _kept(s["x"], s["y"], spec["log_x"], spec["log_y"])
        dropped += lost
        if s["role"] == "reference":
            # Black and dashed; several references (e.g. two peers) differ by their dashes.
            dash = ("--", ":", "-.", (0, (5, 1, 1, 1)))[n_reference % 4]
            n_reference += 1
            if spec["kind"] == "scatter":
                # A scatter's points need not lie on one curve (several crossings per beta):
                # joining them would draw a line that is not there.
                ax.plot(x, y, linestyle="none", marker=".", markersize=3, color="black", label=s["label"],
                        zorder=3)
            else:
                ax.plot(x, y, linestyle=dash, color="black", linewidth=1.2, label=s["label"], zorder=3)
        else:
            marker = computed_markers[n_computed % len(computed_markers)]
            n_computed += 1
            style = "-" if spec["kind"] == "line" else "none"
            ax.plot(x, y, linestyle=style, marker=marker, markersize=4, linewidth=1.2, label=s["label"],
                    zorder=2)
    from matplotlib.ticker import NullLocator
    for log, set_scale, axis in ((spec["log_x"], ax.set_xscale, ax.xaxis), (spec["log_y"], ax.set_yscale, ax.yaxis)):
        if log:
            set_scale("log")
            # Minor ticks on a many-decade log axis cost most of the drawing time and
            # add nothing readable: keep the decades only.
            axis.set_minor_locator(NullLocator())
    if spec["kind"] == "argand":
        ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=1)
        ax.axvline(0.0, color="0.6", linewidth=0.8, zorder=1)
    if spec["aspect_equal"]:
        ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(spec["x_label"])
    ax.set_ylabel(spec["y_label"])
    title = spec["title"] + (f"\n({dropped} point(s) not drawn: non-finite or <= 0 on a log axis)" if dropped else "")
    ax.set_title(wrap_title(title), fontsize=TITLE_FONTSIZE)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8)
    return fig, dropped


#: Drawn figures by the spec's JSON text (filled by :func:`predraw`).
_DRAWN: dict[str, Drawn] = {}


def _key(spec) -> str | None:
    try:
        return json.dumps(spec, sort_keys=True)
    except (TypeError, ValueError):
        return None


def predraw(specs, jobs: int | None = None) -> int:
    """Draw ``specs`` on ``jobs`` processes ahead of :func:`draw`, which then reuses them.

    Returns the number drawn.  Drawing is the bulk of a report's build time and
    each figure is independent, so this only spreads the same work over the cores.
    """
    import concurrent.futures as cf
    import os
    todo = {}
    for spec in specs:
        k = _key(spec)
        if k is not None and k not in _DRAWN:
            todo[k] = spec
    jobs = max(1, int(jobs or os.cpu_count() or 1))
    if jobs == 1 or len(todo) < 4:
        for k, spec in todo.items():
            _DRAWN[k] = _draw(spec)
    else:
        with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
            for k, d in zip(todo, pool.map(_draw, todo.values(), chunksize=2)):
                _DRAWN[k] = d
    return len(todo)


def draw(spec: Mapping) -> Drawn:
    """A spec -> :class:`Drawn` (PNG data URI, or the reason it could not be drawn)."""
    k = _key(spec)
    if k is not None and k in _DRAWN:
        return _DRAWN[k]
    return _draw(spec)


def _draw(spec: Mapping) -> Drawn:
    title = str(spec.get("title", "")) if isinstance(spec, Mapping) else ""
    command = str(spec.get("command", "")) if isinstance(spec, Mapping) else ""
    try:
        what = shows(validate(spec))
        png, dropped = figure_png(spec)
    except SpecError as exc:
        return Drawn(title, command, None, str(exc))
    return Drawn(title, command, "data:image/png;base64," + base64.b64encode(png).decode("ascii"), None, dropped,
                 what)
