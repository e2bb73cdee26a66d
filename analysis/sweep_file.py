"""Sweep files: TOML text -> a validated :class:`Sweep` (the base scene, the varied keys, the cases).

A sweep names a base scene, optionally changes it (``[patch]``, merged into
its TOML), and varies one or more scene values by their key paths
(:mod:`analysis.keypaths`, the ones ``riser solve --continue`` takes), each
over a list of values or a linear or logarithmic range; the keys are combined
as a grid (every combination) or zipped (the i-th value of every key).  The
format is documented key by key in ``scenes/SWEEPS.md``; every problem is a
one-line :class:`~analysis.messages.SceneError` naming the key, as for scenes.
"""
from __future__ import annotations

import copy
import dataclasses
import itertools
import math
import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .keypaths import KeyPath, resolve_key_path, unread_by
from .messages import SceneError, Where, did_you_mean, show
from .reader import _read_table, parse_raw, read_scene_text, scene_from_raw
from .scene import Scene
from .quantities import PROFILE_UNITS
from .schema import MONITOR_OUTPUTS, OUTPUT_UNITS, REQUIRED, _k

#: The analyses a sweep can run per case.
ANALYSES = ("statics", "modes", "simulate")

#: Outputs of each mode k (1, 2, ...) with ``analysis = "modes"``: name pattern -> unit.
MODE_OUTPUTS = {"mode{k}_period_s": "s", "mode{k}_frequency_hz": "Hz", "mode{k}_damping_ratio": "1"}


#: Outputs of ``analysis = "simulate"`` (from ``riser simulate``'s summary,
#: :func:`analysis.simulation_output.simulation_summary`) -> unit.  The extremes are over every
#: accepted step and output time, each record's place and value read on that state's collocation
#: polynomial; the end tensions' mean and standard deviation over the output times.
SIMULATE_OUTPUTS = {
    "sim_max_T_N": "N", "sim_max_T_s_m": "m", "sim_max_T_t_s": "s",
    "sim_min_T_N": "N", "sim_min_T_s_m": "m", "sim_min_T_t_s": "s",
    "sim_max_curvature_per_m": "rad/m", "sim_max_bending_moment_Nm": "N*m",
    "sim_top_T_max_N": "N", "sim_top_T_min_N": "N", "sim_top_T_mean_N": "N", "sim_top_T_std_N": "N",
    "sim_bottom_T_max_N": "N", "sim_bottom_T_min_N": "N", "sim_bottom_T_mean_N": "N", "sim_bottom_T_std_N": "N",
    "sim_t_reached_s": "s", "sim_steps": "1",
}


def output_names(analysis: str, n_modes: int) -> dict[str, str]:
    """Every output a case of ``analysis`` can keep -> its unit: the statics' (the continuation's
    monitored outputs), for modes those of modes 1 .. ``n_modes`` (:data:`MODE_OUTPUTS`), for
    simulate those of the run (:data:`SIMULATE_OUTPUTS`)."""
    names = {name: OUTPUT_UNITS[name] for name in MONITOR_OUTPUTS}
    if analysis == "modes":
        names.update({pattern.format(k=k): unit for k in range(1, n_modes + 1)
                      for pattern, unit in MODE_OUTPUTS.items()})
    if analysis == "simulate":
        names.update(SIMULATE_OUTPUTS)
    return names


#: The profile quantities a point output can read (:func:`analysis.quantities.quantities`) -> unit.
POINT_QUANTITIES = {name: unit for name, unit in PROFILE_UNITS.items() if name != "s"}

#: Named points that are not a number: where the summary finds them on each case's solution.
NAMED_POINTS = ("touchdown",)

#: How a unit reads in a column name (the outputs' convention: top_T_N, max_curvature_per_m).
_UNIT_SUFFIX = {"N": "_N", "m": "_m", "deg": "", "rad/m": "_per_m", "N*m": "_Nm", "m/s": "_m_per_s", "1": ""}


def point_column(quantity: str, point: str) -> str:
    """The table's column of ``quantity`` at the named point, e.g. ``T_N_at_sag_bend``."""
    return f"{quantity}{_UNIT_SUFFIX[POINT_QUANTITIES[quantity]]}_at_{point}"

#: Modes per case when the sweep file does not say.
DEFAULT_MODES = 3

#: The most cases in one chain of neighbour continuation when the sweep file does not say: long
#: enough that most cases start from a neighbour, short enough that a sweep along one key still
#: has a chain per worker.
DEFAULT_CHAIN = 10

#: How the varied keys are combined.
COMBINE = ("grid", "zip")

RANGE_KEYS = (
    _k("start", "number", default=REQUIRED, doc="first value (unit of the key)"),
    _k("stop", "number", default=REQUIRED, doc="last value, included (unit of the key)"),
    _k("num", "integer", "1", REQUIRED, "positive", "number of values"),
    _k("spacing", "choice", default="linear", choices=("linear", "log"),
       doc="equal steps (linear) or equal ratios (log) from start to stop"),
)

VARY_KEYS = (
    _k("key", "text", default=REQUIRED, doc="key path of the scene value varied, e.g. ends.top.x"),
    _k("values", "numbers", default=None, doc="the values (unit of the key)"),
    _k("range", "table", keys=RANGE_KEYS, doc="a range of values instead of a list"),
)

SWEEP_KEYS = (
    _k("base", "text", default=REQUIRED, doc="the base scene file, relative to the sweep file"),
    _k("analysis", "choice", default="statics", choices=ANALYSES, doc="the analysis run per case"),
    _k("modes", "integer", "1", None, "positive", "modes computed per case (analysis = \"modes\"; default 3)"),
    _k("out_of_plane", "bool", default=None,
       doc="modes of planar cases from the 3-D linear problem, as riser modes --out-of-plane (analysis = "
           "\"modes\"; default true when some cases are planar and some 3-D, so that every case numbers "
           "its modes alike, else false)"),
    _k("duration", "number", "s", None, "positive",
       "simulated time per case (analysis = \"simulate\"; default the scene's [dynamics] duration)"),
    _k("continuation", "bool", default=None,
       doc="start each case from its neighbour's solution, in fixed chains along the fastest key "
           "(default true, false with analysis = \"simulate\")"),
    _k("chain", "integer", "1", DEFAULT_CHAIN, "positive", "the most cases in one chain of continuation"),
    _k("combine", "choice", default="grid", choices=COMBINE,
       doc="every combination of the values (grid) or the i-th value of every key (zip)"),
    _k("outputs", "outputs", default=("top_T_N",), doc="the outputs kept per case"),
    _k("points", "points", default=None, doc="named arc lengths s (m) where point_outputs are read"),
    _k("point_outputs", "quantities", default=None, doc="profile quantities read at every named point"),
    _k("patch", "patch", default=None, doc="TOML merged into the base scene before the cases are made"),
    _k("vary", "tables", default=REQUIRED, keys=VARY_KEYS, doc="the varied keys, [[vary]] tables"),
)

#: Keys of the sweep file that the generic table reader does not know (checked here).
_OWN_KINDS = ("outputs", "patch", "points", "quantities")


@dataclasses.dataclass(frozen=True)
class Vary:
    """One varied key.

    Attributes
    ----------
    name : str
        The key path as the sweep file writes it (the table's column name).
    path : KeyPath
        The resolved key path.
    values : tuple of float
        Its values, in the key's SI unit.
    spacing : str
        ``"linear"`` or ``"log"`` (how the plots scale the axis).
    """

    name: str
    path: KeyPath
    values: tuple
    spacing: str = "linear"


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A validated sweep file.

    Attributes
    ----------
    label : str
        The sweep file's path, for messages.
    name : str
        The file's stem (the default results folder, ``results/<name>/``).
    base : Scene
        The base scene, patched.
    analysis : str
    combine : str
    outputs : tuple of str
        Names from :func:`output_names`.
    vary : tuple of Vary
    n_modes : int
        Modes per case (``analysis = "modes"``; 0 otherwise).
    continuation : bool
        Neighbour continuation: each case of a chain starts from the previous one's solution.
    chain : int
        The most cases in one chain (:meth:`chains`).
    duration : float or None
        Simulated time per case (``analysis = "simulate"``; None: the scene's).
    points : tuple of (str, float or str)
        Named points: (name, s in m from the bottom end) or (name, one of :data:`NAMED_POINTS`).
    point_outputs : tuple of str
        Quantities of :data:`POINT_QUANTITIES` read at every point.
    out_of_plane : bool
        ``analysis = "modes"``: the planar cases' modes from the 3-D linear problem
        (:func:`analysis.modes.scene_modes` ``out_of_plane``), given or :func:`_mixed_planarity`.
    """

    label: str
    name: str
    base: Scene
    analysis: str
    combine: str
    outputs: tuple
    vary: tuple
    n_modes: int = 0
    continuation: bool = True
    chain: int = DEFAULT_CHAIN
    duration: float | None = None
    points: tuple = ()
    point_outputs: tuple = ()
    out_of_plane: bool = False

    @property
    def columns(self) -> tuple[str, ...]:
        """Every output column of a row: the outputs, then each point output at each point."""
        return self.outputs + tuple(point_column(q, name) for name, _ in self.points for q in self.point_outputs)

    def units(self) -> dict[str, str]:
        """Output column -> unit, for the kept outputs and point outputs."""
        names = output_names(self.analysis, self.n_modes)
        units = {name: names[name] for name in self.outputs}
        units.update({point_column(q, name): POINT_QUANTITIES[q] for name, _ in self.points
                      for q in self.point_outputs})
        return units

    def chains(self) -> list[list[int]]:
        """The case indices partitioned into chains of neighbours, each in the order it is solved.

        A run is the cases along the fastest key with every other key fixed (a grid's
        consecutive cases sharing all but the last key; a zip's or a single key's whole
        list); each run is cut into ceil(n / chain) chains of nearly equal length.  The
        partition depends on the sweep file only (never on the workers), so that every
        case starts from the same neighbour however the chains are scheduled.  Without
        continuation, every case is its own chain.
        """
        n = len(self.cases())
        if not self.continuation:
            return [[i] for i in range(n)]
        run = len(self.vary[-1].values) if self.combine == "grid" and len(self.vary) > 1 else n
        out: list[list[int]] = []
        for first in range(0, n, run):
            indices = list(range(first, min(first + run, n)))
            pieces = -(-len(indices) // self.chain)
            out.extend(part.tolist() for part in np.array_split(np.array(indices), pieces))
        return out

    def cases(self) -> list[tuple[float, ...]]:
        """The value of every varied key per case, in case order (C, K): a grid varies the last key fastest."""
        lists = [v.values for v in self.vary]
        if self.combine == "zip":
            return [tuple(vals) for vals in zip(*lists)]
        return [tuple(vals) for vals in itertools.product(*lists)]

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.vary)


def case_scene(base_raw: Mapping[str, Any], label: str, paths: tuple, values: tuple) -> Scene:
    """The base scene's TOML with each key path set to its value, read again (every value validated).

    Raises
    ------
    SceneError
        The scene is invalid with these values (one line naming the key).
    """
    raw = dict(base_raw)
    for path, value in zip(paths, values):
        raw = path.with_value(raw, value)
    return scene_from_raw(raw, label)


def _outputs(value: Any, allowed: dict, where: Where) -> tuple:
    if value is None:
        return ("top_T_N",)
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise where.error("outputs", f"expected a non-empty list of output names, got {show(value)}")
    for name in value:
        if name not in allowed:
            raise where.error("outputs", f"unknown output {show(name)}{did_you_mean(name, list(allowed))}; "
                                         f"expected names from: {', '.join(allowed)}")
    if len(set(value)) != len(value):
        raise where.error("outputs", f"an output is named twice in {show(value)}")
    return tuple(value)


def _points(value: Any, length: float, where: Where) -> tuple:
    """The named points: name -> s (m, inside [0, L] of the base scene) or a name of :data:`NAMED_POINTS`."""
    if value is None:
        return ()
    if not isinstance(value, dict) or not value:
        raise where.error("points", f"expected a table of name = s (m) or name = \"touchdown\", got {show(value)}")
    out = []
    for name, s in value.items():
        # the name goes into a column and a plot's file name: plain characters only
        if not all(c.isascii() and (c.isalnum() or c in "_-") for c in name):
            raise where.error(f"points.{name}", "expected a name of letters, digits, _ and - (it names the "
                                                f"columns, e.g. T_N_at_sag_bend), got {show(name)}")
        if isinstance(s, str):
            if s not in NAMED_POINTS:
                raise where.error(f"points.{name}", f"unknown point {show(s)}; expected an arc length s (m) "
                                                    f"or one of: {', '.join(NAMED_POINTS)}")
        elif isinstance(s, bool) or not isinstance(s, (int, float)) or not math.isfinite(s):
            raise where.error(f"points.{name}", f"expected an arc length s (m) or \"touchdown\", got {show(s)}")
        elif not 0.0 <= s <= length:
            raise where.error(f"points.{name}", f"s = {s:g} m is outside the riser; expected 0 <= s <= {length:g} m "
                                                f"(the base scene's length, from the bottom end)")
        else:
            s = float(s)
        out.append((name, s))
    return tuple(out)


def _quantities(value: Any, points: tuple, where: Where) -> tuple:
    if value is None:
        if points:
            raise where.error("point_outputs", "expected a list of profile quantities to read at the points, "
                                               f"from: {', '.join(POINT_QUANTITIES)}")
        return ()
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise where.error("point_outputs", f"expected a non-empty list of quantity names, got {show(value)}")
    for name in value:
        if name not in POINT_QUANTITIES:
            raise where.error("point_outputs", f"unknown quantity {show(name)}"
                                               f"{did_you_mean(name, list(POINT_QUANTITIES))}; "
                                               f"expected names from: {', '.join(POINT_QUANTITIES)}")
    if len(set(value)) != len(value):
        raise where.error("point_outputs", f"a quantity is named twice in {show(value)}")
    if not points:
        raise where.error("point_outputs", "needs [points], the named arc lengths to read them at")
    return tuple(value)


def _merged(raw: dict, patch: Mapping[str, Any]) -> dict:
    """``raw`` with the tables of ``patch`` merged in (a patch value replaces the value it names)."""
    out = copy.deepcopy(raw)
    for key, value in patch.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _base_scene(base: str, patch: Any, label: str, where: Where) -> Scene:
    """The base scene (relative to the sweep file), with the patch merged into its TOML."""
    path = Path(base) if Path(base).is_absolute() else Path(os.path.normpath(Path(label).parent / base))
    try:
        text = read_scene_text(path)
    except SceneError as exc:
        raise where.error("base", str(exc)) from None
    raw = parse_raw(text, str(path))
    if patch is None:
        return scene_from_raw(raw, str(path))
    if not isinstance(patch, dict):
        raise where.error("patch", f"expected a table [patch] of scene keys, got {show(patch)}")
    try:
        return scene_from_raw(_merged(raw, patch), str(path))
    except SceneError as exc:
        raise where.error("patch", str(exc)) from None


def _values(table: Mapping[str, Any], path: str, where: Where) -> tuple[tuple, str]:
    """(values, spacing) of one [[vary]] table: its list, or its range."""
    values, rng = table["values"], table["range"]
    if (values is None) == (rng is None):
        raise where.error(path, "expected exactly one of values = [...] or range = {start, stop, num}")
    if values is not None:
        if not values:
            raise where.error(f"{path}.values", "expected a non-empty list of numbers, got []")
        return tuple(values), "linear"
    start, stop, num, spacing = rng["start"], rng["stop"], rng["num"], rng["spacing"]
    if num == 1 and start != stop:
        raise where.error(f"{path}.range.num", f"expected at least 2 for a range from {start:g} to {stop:g} (one "
                                               f"value would be the start alone); give values = [{start:g}] for one")
    if spacing == "log":
        if not (start > 0 and stop > 0):
            raise where.error(f"{path}.range", f"spacing = \"log\" needs start and stop > 0, got {start:g}, {stop:g}")
        return tuple(float(v) for v in np.geomspace(start, stop, num)), spacing
    return tuple(float(v) for v in np.linspace(start, stop, num)), spacing


def _continuation(root: Mapping[str, Any]) -> bool:
    """The sweep file's ``continuation``, or its default: on, but for simulations.

    Measured (``riser bench sweep``, scenes/SWEEPS.md): continuation makes the lazy wave's
    statics 2.5-3.6x faster.  A simulation case is mostly its run (13-20 s against 0.1-0.6 s
    of statics for 30 s of scr_motion_offset.toml), and its adaptive time steps carry a
    difference of the static state at the statics' tolerance to one at the integrator's
    (measured: 2e-4 of the largest tension, [dynamics] tol 1e-4): without continuation each
    row is exactly ``riser simulate``'s run of that case."""
    if root["continuation"] is not None:
        return bool(root["continuation"])
    return root["analysis"] != "simulate"


def sweep_from_raw(raw: Mapping[str, Any], label: str = "sweep.toml") -> Sweep:
    """A validated :class:`Sweep` from the parsed TOML of a sweep file (``label`` its path)."""
    where = Where(label)
    own = {k.name: raw.get(k.name) for k in SWEEP_KEYS if k.kind in _OWN_KINDS}
    generic = tuple(k for k in SWEEP_KEYS if k.kind not in _OWN_KINDS)
    root = _read_table({k: v for k, v in raw.items() if k not in own}, generic, "", where)
    if root["modes"] is not None and root["analysis"] != "modes":
        raise where.error("modes", f"only with analysis = \"modes\", got analysis = {show(root['analysis'])}")
    if root["out_of_plane"] is not None and root["analysis"] != "modes":
        raise where.error("out_of_plane", f"only with analysis = \"modes\", got analysis = {show(root['analysis'])}")
    if root["duration"] is not None and root["analysis"] != "simulate":
        raise where.error("duration", f"only with analysis = \"simulate\", got analysis = {show(root['analysis'])}")
    n_modes = (root["modes"] or DEFAULT_MODES) if root["analysis"] == "modes" else 0
    outputs = _outputs(own["outputs"], output_names(root["analysis"], n_modes), where)
    base = _base_scene(root["base"], own["patch"], label, where)
    points = _points(own["points"], base.length, where)
    point_outputs = _quantities(own["point_outputs"], points, where)
    vary: list[Vary] = []
    for i, table in enumerate(root["vary"]):
        at = f"vary[{i}]"
        path = resolve_key_path(base.raw, table["key"], label, f"{at}.key")
        if any(v.path.text == path.text for v in vary):
            raise where.error(f"{at}.key", f"{show(table['key'])} is varied twice")
        values, spacing = _values(table, at, where)
        _check_new_table(base, path, values[0], f"{at}.key", where)
        unread = unread_by(path, root["analysis"]) if root["analysis"] != "simulate" else None
        if unread is not None:
            raise where.error(f"{at}.key", f"{show(table['key'])}: {unread} (analysis = \"simulate\" reads it)")
        vary.append(Vary(table["key"], path, values, spacing))
    if root["combine"] == "zip":
        sizes = {len(v.values) for v in vary}
        if len(sizes) > 1:
            raise where.error("combine", "\"zip\" needs the same number of values for every key, got "
                              + ", ".join(f"{v.name}: {len(v.values)}" for v in vary))
    stem = Path(label).stem
    sweep = Sweep(label=label, name=stem, base=base, analysis=root["analysis"], combine=root["combine"],
                  outputs=outputs, vary=tuple(vary), n_modes=n_modes, continuation=_continuation(root),
                  chain=root["chain"], duration=root["duration"], points=points, point_outputs=point_outputs)
    if root["analysis"] != "modes":
        return sweep
    given = root["out_of_plane"]
    return dataclasses.replace(sweep, out_of_plane=_mixed_planarity(sweep) if given is None else bool(given))


def _check_new_table(base: Scene, path: KeyPath, value: float, at: str, where: Where) -> None:
    """A varied key in a table the base scene does not have (``environment.waves.direction_deg`` of a
    scene without waves) makes that table with the key alone: when that is no scene for a reason
    other than the varied value (the table's required keys are missing), every case would be the
    same invalid row, so the sweep file is refused, naming the key.  A value the scene rejects
    stays a row of its own (scenes/SWEEPS.md)."""
    node: Any = base.raw
    made = []
    for step in path.steps[:-1]:
        made.append(f"[{step}]" if isinstance(step, int) else f".{step}" if made else str(step))
        try:
            node = node[step]
        except (KeyError, IndexError, TypeError):
            break
    else:
        return
    try:
        case_scene(base.raw, base.path, (path,), (value,))
    except SceneError as exc:
        reason = str(exc).removeprefix(f"{base.path}: ")
        if not reason.startswith(path.text):
            table = "".join(made)
            raise where.error(at, f"key path {path.text!r}: the base scene has no {table}, and {table} with "
                              f"{path.text.removeprefix(table + '.')} alone is not valid ({reason}); expected a base "
                              f"scene, or a patch, that has {table}") from None


def _mixed_planarity(sweep: Sweep) -> bool:
    """Whether some of the sweep's cases are planar and some 3-D (:func:`analysis.shape.model_shape`).

    A planar case's modes are those of the planar linear problem (in-plane only), a 3-D
    case's both families: mode k of the table would then mean different modes in different
    rows.  Cases the scene rejects are left out (their rows say why)."""
    from .shape import model_shape

    paths = tuple(v.path for v in sweep.vary)
    planar = set()
    for values in sweep.cases():
        try:
            planar.add(model_shape(case_scene(sweep.base.raw, sweep.label, paths, values)).planar)
        except SceneError:
            continue
        if len(planar) == 2:
            return True
    return False


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file (``scenes/SWEEPS.md``); a problem is a one-line SceneError."""
    text = read_scene_text(path, "sweep")
    raw = parse_raw(text, str(path))
    if "base" not in raw and "segments" in raw:
        raise SceneError(f"{path}: a scene file, not a sweep file (a sweep names its scene in `base` and what "
                         f"it varies in [[vary]], scenes/SWEEPS.md); `riser solve {path}` runs the scene")
    return sweep_from_raw(raw, str(path))


def load_scene_or_sweep_base(path: str | Path) -> tuple[Scene, Sweep | None]:
    """(scene, None) for a scene file; (the sweep's base scene with its patch, the sweep) for a sweep
    file (a table with ``base`` and ``vary``): what ``riser solve``, ``modes`` and ``simulate`` run
    when given a sweep, saying so (:func:`sweep_base_note`).  A problem is a one-line SceneError."""
    text = read_scene_text(path)
    raw = parse_raw(text, str(path))
    if "base" in raw and "vary" in raw:
        sweep = sweep_from_raw(raw, str(path))
        return sweep.base, sweep
    return scene_from_raw(raw, str(path)), None


def sweep_base_note(sweep: Sweep, command: str) -> str:
    """The line a command prints when it was given a sweep file and runs its base scene."""
    return (f"{sweep.label}: a sweep file ({len(sweep.cases())} cases): `{command}` runs its base scene "
            f"{sweep.base.path} with the sweep's patch; `riser sweep {sweep.label}` runs the cases")

