"""The sweep engine: every case of a :class:`~analysis.sweep_file.Sweep` on Dask, cached by its hash.

Each case is the base scene with the varied values set (:func:`analysis.sweep_file.case_scene`,
so every value passes the scene's validation), solved by the same
:func:`analysis.statics.solve_scene` as ``riser solve``, its outputs the
continuation's monitored outputs (:func:`analysis.continuation.step_outputs`,
from the continuous solution), the profile quantities at the named points (read
on the solution's polynomials, :meth:`analysis.statics.SceneSolution.at`), and
for ``"modes"`` / ``"simulate"`` what ``riser modes`` / ``riser simulate`` compute
about that static state.

Neighbour continuation: the cases are partitioned into chains of neighbours by
the sweep file alone (:meth:`analysis.sweep_file.Sweep.chains`, along the
fastest key); a chain is one task, solved in its order, each case's statics
starting from the previous solved case's solution (``solve_scene(start=...)``).
Which case starts from which is therefore fixed before anything runs: the table
does not depend on the number of workers or the order they took the chains in.
A resumed sweep solves only the missing cases, a chain's missing stretch starting
from the scene's own guess.

A row is kept in ``<out>/cases/<key>.json`` as soon as it arrives, ``key`` the
sha256 of (base scene TOML, analysis and its settings, outputs and points,
whether with continuation, the case's values, code hash, derivation hash:
:func:`case_key`) -- the hashes of the verification records
(:mod:`analysis.provenance`) -- so that a sweep that was stopped starts again
where it was, and a case whose inputs and code have not changed is not
computed again.

Where the cases run (:func:`analysis.engine.dask_map`): a
``dask.distributed.LocalCluster`` of worker processes on this machine
(default), an existing scheduler (``scheduler=ADDRESS``), a client the caller
made (``client=``), or this process one case after another (``serial=True``).
Nothing else differs between them.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from pathlib import Path
from typing import Any, Callable, Mapping

from .engine import dask_map, one_line
from .jsonio import to_json
from .messages import SceneError
from .provenance import code_hash, derivation_hash
from .sweep_file import Sweep, case_scene, point_column

#: Folder of the per-case rows inside the output folder.
CASES = "cases"

#: Status of a row: solved; the solver did not converge; the scene rejected the values; the case raised.
STATUSES = ("ok", "failed", "invalid", "error")


@dataclasses.dataclass(frozen=True)
class CaseTask:
    """What a worker needs for one case (small, picklable: the raw TOML, not the Scene)."""

    index: int
    key: str
    base_raw: Mapping[str, Any]
    label: str
    paths: tuple
    values: tuple
    outputs: tuple
    analysis: str = "statics"
    n_modes: int = 0
    points: tuple = ()
    point_outputs: tuple = ()
    duration: float | None = None
    out_of_plane: bool = False


def _worker_name() -> str:
    """The dask worker's name, or ``local`` outside a worker."""
    try:
        from distributed import get_worker
        return str(get_worker().name)
    except (ImportError, ValueError):
        return "local"


def _finite(value) -> float:
    value = float(value)
    return value if math.isfinite(value) else math.nan


def columns(task: CaseTask) -> tuple[str, ...]:
    """The output columns of the task's row: its outputs, then each point output at each point."""
    return task.outputs + tuple(point_column(q, name) for name, _ in task.points for q in task.point_outputs)


def run_case(task: CaseTask) -> dict:
    """Solve one case from the scene's own guess; always returns its row (:func:`solve_case`)."""
    return solve_case(task, None)[0]


def solve_case(task: CaseTask, start=None) -> tuple[dict, Any]:
    """Solve one case, its statics from ``start`` (a neighbour's SceneSolution) or the scene's guess.

    Returns
    -------
    (dict, SceneSolution or None)
        The row -- ``case``, ``key``, the output columns (NaN when not computed),
        ``status`` (one of :data:`STATUSES`), ``reason`` ("" when ok), ``warnings`` (the
        solved static state's validity warnings, :mod:`analysis.validity`, with ``"modes"`` an
        unstable verdict, with ``"simulate"`` the run's warnings; of a failed solve, what its summary says of why; joined by "; "; "" without), ``wall_time_s``, ``worker`` -- and the case's static solution when it solved
        (the next case of a chain starts from it), else None.  A failure or an
        exception is a status and a reason, never raised.
    """
    started = time.perf_counter()
    outputs = {name: float("nan") for name in columns(task)}
    status, reason, warnings, solved = "ok", "", "", None
    try:
        scene = case_scene(task.base_raw, task.label, task.paths, task.values)
        values, failure, solved, warnings = _analyse(scene, task, start)
        # a number that is not finite (the period of a mode that does not oscillate) is NaN, as in the cache
        outputs.update({name: _finite(values[name]) for name in outputs if name in values})
        if failure:
            status, reason = "failed", " ".join(failure.split())
    except SceneError as exc:
        status, reason = "invalid", " ".join(str(exc).split())
    except Exception as exc:  # noqa: BLE001 -- a case that raises is a row, never the end of the sweep
        status, reason = "error", one_line(exc)
    row = {"case": task.index, "key": task.key, **outputs, "status": status, "reason": reason, "warnings": warnings,
           "wall_time_s": time.perf_counter() - started, "worker": _worker_name()}
    return row, solved


def run_chain(chain: tuple) -> list[dict]:
    """Solve a chain of neighbouring cases (CaseTasks) in its order; their rows, in that order.

    Each case's statics start from the solution of the last case before it in the
    chain that solved (the first from the scene's own guess), so which case starts
    from which depends on the chain alone.
    """
    rows, start = [], None
    for task in chain:
        row, solved = solve_case(task, start)
        rows.append(row)
        start = solved if solved is not None else start
    return rows


def _analyse(scene, task: CaseTask, start) -> tuple[dict, str, Any, str]:
    """(outputs computed, the reason it failed or "", the static solution or None, its warnings or "")
    of one case's scene:
    the statics (:func:`analysis.statics.solve_scene`, the continuation's monitored outputs, the
    point outputs), then for ``"modes"`` the lowest modes about it (:func:`analysis.modes.scene_modes`),
    for ``"simulate"`` the run from it (:func:`analysis.simulation.simulate_scene`)."""
    from .continuation import step_outputs
    from .statics import solve_scene

    solution = solve_scene(scene, start=start)
    warnings = _join(*solution.summary.get("warnings", ()))
    if not solution.result.success:   # its warnings say why it may have had no equilibrium to find
        return {}, str(solution.result.message), None, warnings
    values, _ = step_outputs(solution.setup, solution.result.sol, scene.solver.output.points)
    points, failure = point_values(solution, task.points, task.point_outputs, values.get("touchdown_s_m"))
    values.update(points)
    if task.analysis == "modes":
        modes_failure, verdict = _modes(scene, task.n_modes, solution, values, task.out_of_plane)
        failure, warnings = _join(failure, modes_failure), _join(warnings, verdict)
    elif task.analysis == "simulate":
        run_failure, run_warnings = _simulate(scene, task.duration, solution, values)
        failure, warnings = _join(failure, run_failure), _join(warnings, run_warnings)
    return values, failure, solution, warnings


def _join(*reasons: str) -> str:
    return "; ".join(r for r in reasons if r)


def _modes(scene, n_modes: int, solution, values: dict, out_of_plane: bool) -> tuple[str, str]:
    """The lowest ``n_modes`` modes about the static solution into ``values`` (a planar case's from the 3-D
    linear problem with ``out_of_plane``); (the reason they failed or "",
    "modes: verdict divergence" or "... flutter" when they show the static state unstable, else "")."""
    from .modes import scene_modes

    modes = scene_modes(scene, n_modes=n_modes, static=solution, out_of_plane=out_of_plane)
    for k, mode in enumerate(modes.modes[:n_modes], start=1):
        values.update({f"mode{k}_period_s": mode.period, f"mode{k}_frequency_hz": mode.frequency_hz,
                       f"mode{k}_damping_ratio": mode.damping_ratio})
    if not modes.success:
        return f"modes: {modes.message}", ""
    return "", ("" if modes.verdict == "stable" else f"modes: verdict {modes.verdict} (the static state is unstable)")


def _simulate(scene, duration: float | None, solution, values: dict) -> tuple[str, str]:
    """The time-domain run from the static solution (as ``riser simulate``) into ``values``
    (:data:`analysis.sweep_file.SIMULATE_OUTPUTS`, from its summary); (the reason it failed or "",
    the run's warnings as ``riser simulate`` gives them, each "simulate: ...", joined by "; ", or "").

    A run that stops early keeps nothing of its extremes (they would be those of a shorter
    run); its row is failed with the integrator's message."""
    from .simulation import simulate_scene
    from .simulation_output import simulation_summary

    sim = simulate_scene(scene, duration=duration, statics=solution, keep=False)
    summary = simulation_summary(sim)
    warnings = _join(*(f"simulate: {w}" for w in summary.get("warnings", ())))
    if not sim.success:
        return f"simulate: {sim.message}", warnings
    for name in ("max_T", "min_T"):
        extreme = summary[f"{name}_N"]
        values.update({f"sim_{name}_N": extreme["value"], f"sim_{name}_s_m": extreme["s_m"],
                       f"sim_{name}_t_s": extreme["t_s"]})
    values["sim_max_curvature_per_m"] = summary["max_curvature_per_m"]["value"]
    moment = summary["max_bending_moment_Nm"]
    values["sim_max_bending_moment_Nm"] = math.nan if moment is None else moment["value"]
    for end in ("top", "bottom"):
        series = summary[f"{end}_T_N"] or {}
        values.update({f"sim_{end}_T_{stat}_N": series.get(stat, math.nan) for stat in ("max", "min", "mean", "std")})
    values["sim_t_reached_s"], values["sim_steps"] = summary["t_reached_s"], summary["steps"]
    return "", warnings


def point_values(solution, points: tuple, quantities: tuple, touchdown_s: float | None) -> tuple[dict, str]:
    """The quantities at the named points, on the solution's polynomials (never an output grid).

    Parameters
    ----------
    solution : SceneSolution
    points : tuple of (name, s (m) or "touchdown")
    quantities : tuple of str
        Names of :data:`analysis.sweep_file.POINT_QUANTITIES`.
    touchdown_s : float or None
        The case's touchdown s (m; NaN without touchdown), where ``"touchdown"`` points are.

    Returns
    -------
    (dict, str)
        column -> value (NaN at a point the case does not have: no touchdown, or an s beyond
        this case's length), and "" or the reason a point was outside the riser.
    """
    out, problems = {}, []
    length = solution.setup.scene.length
    for name, where in points:
        s = touchdown_s if where == "touchdown" else where
        inside = s is not None and math.isfinite(s) and 0.0 <= s <= length
        if not inside and where != "touchdown":
            problems.append(f"points.{name}: s = {s:g} m is beyond this case's riser (length {length:g} m)")
        at = solution.at([s]) if inside else {}
        out.update({point_column(q, name): float(at[q][0]) if inside else math.nan for q in quantities})
    return out, "; ".join(problems)


def case_key(sweep: Sweep, values: tuple, source_hash: str, derivation: str) -> str:
    """sha256 (hex) of (base scene TOML, analysis and its settings (modes: how many, whether out of the
    plane), outputs and points, whether with
    neighbour continuation, the case's values, code hash, derivation hash).

    The chain a case was solved in is not part of it: a continued case's solution is
    the scene's to the solver's tolerance, whichever neighbour it started from."""
    payload = to_json({"base": sweep.base.raw, "analysis": sweep.analysis, "n_modes": sweep.n_modes,
                       "out_of_plane": sweep.out_of_plane,
                       "outputs": list(sweep.outputs), "duration": sweep.duration,
                       "points": [[name, s] for name, s in sweep.points], "point_outputs": list(sweep.point_outputs),
                       "continuation": sweep.continuation,
                       "values": {v.path.text: x for v, x in zip(sweep.vary, values)},
                       "code_hash": source_hash, "derivation_hash": derivation}, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()


def tasks(sweep: Sweep) -> list[CaseTask]:
    """One :class:`CaseTask` per case, in case order."""
    source, derivation = code_hash(), derivation_hash(None)
    paths = tuple(v.path for v in sweep.vary)
    return [CaseTask(i, case_key(sweep, values, source, derivation), sweep.base.raw, sweep.base.path, paths, values,
                     sweep.outputs, sweep.analysis, sweep.n_modes, sweep.points, sweep.point_outputs, sweep.duration,
                     sweep.out_of_plane)
            for i, values in enumerate(sweep.cases())]


def missing_chains(sweep: Sweep, missing: set) -> list[tuple]:
    """The chains to solve: every stretch of consecutive missing cases of each chain of
    :meth:`Sweep.chains`, as a tuple of indices (a stretch after a cached case starts afresh)."""
    out = []
    for chain in sweep.chains():
        stretch: list[int] = []
        for i in chain + [None]:
            if i is not None and i in missing:
                stretch.append(i)
            elif stretch:
                out.append(tuple(stretch))
                stretch = []
    return out


def chain_key(chain: tuple) -> str:
    """The Dask key of a chain of CaseTasks (the same cases in the same order: the same key)."""
    return "riser-chain-" + hashlib.sha256(" ".join(task.key for task in chain).encode()).hexdigest()


def _cache_file(out_dir: Path, key: str) -> Path:
    return out_dir / CASES / f"{key}.json"


def cached_row(out_dir: Path, key: str) -> dict | None:
    """The kept row of ``key``, or None (none, or unreadable: then it is computed again)."""
    path = _cache_file(out_dir, key)
    if not path.is_file():
        return None
    try:
        row = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, OSError):
        return None
    if not isinstance(row, dict) or row.get("key") != key:
        return None
    # strict JSON wrote NaN as null; no text column is ever null
    return {name: (math.nan if value is None else value) for name, value in row.items()}


def keep_row(out_dir: Path, row: dict) -> None:
    """Write ``row`` to its cache file (atomically: a stopped sweep never leaves half a row)."""
    path = _cache_file(out_dir, row["key"])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(to_json(row, sort_keys=True), encoding="utf-8")
    tmp.replace(path)


@dataclasses.dataclass
class SweepRun:
    """The outcome of :func:`run_sweep`.

    Attributes
    ----------
    sweep : Sweep
    rows : list of dict
        One per case, in case order, with the varied values under their key names.
    computed : int
        Cases computed in this run (the rest were read from the cache).
    where : str
        Where the cases ran (``serial``, ``LocalCluster (N workers)``, the scheduler's address).
    wall_time_s : float
    """

    sweep: Sweep
    rows: list
    computed: int
    where: str
    wall_time_s: float

    def counts(self) -> dict[str, int]:
        return {s: sum(r["status"] == s for r in self.rows) for s in STATUSES}


def _with_inputs(sweep: Sweep, task: CaseTask, row: dict) -> dict:
    """The row with the varied values first, under the names the sweep file gives them."""
    return {"case": task.index, **dict(zip(sweep.keys, task.values)),
            **{k: v for k, v in row.items() if k != "case"}}


def _lost_row(task: CaseTask, exc: BaseException) -> dict:
    """The row of a case whose worker raised outside :func:`run_chain` (a lost worker): not cached."""
    return {"case": task.index, "key": task.key, **{n: float("nan") for n in columns(task)}, "status": "error",
            "reason": one_line(exc), "warnings": "", "wall_time_s": float("nan"), "worker": ""}


def run_sweep(sweep: Sweep, out_dir: str | Path, *, scheduler: str | None = None, workers: int | None = None,
              client=None, serial: bool = False,
              progress: Callable[[dict, int], None] | None = None) -> SweepRun:
    """Run every case of ``sweep`` not already in ``out_dir``'s cache; the rows of all of them.

    Parameters
    ----------
    sweep : Sweep
    out_dir : path
        The cache ``<out_dir>/cases/`` is read and written.
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler (``tcp://host:8786``).
    workers : int, optional
        Worker processes of the default LocalCluster (default: the machine's cores).
    client : distributed.Client, optional
        A client to use as it is (the caller closes it).
    serial : bool
        Run the cases in this process, one after another (no Dask).
    progress : callable (row, remaining), optional
        Called once per finished case (cached ones first).

    Returns
    -------
    SweepRun
        Rows in case order, whatever order the workers finished them in.
    """
    started = time.perf_counter()
    out = Path(out_dir)
    report = progress or (lambda row, remaining: None)
    todo = tasks(sweep)
    rows: dict[int, dict] = {}
    missing = []
    for task in todo:
        row = cached_row(out, task.key)
        if row is None:
            missing.append(task)
        else:
            rows[task.index] = _with_inputs(sweep, task, row)
            report(rows[task.index], len(todo) - len(rows))
    chains = [tuple(todo[i] for i in chain) for chain in missing_chains(sweep, {t.index for t in missing})]

    def finish(task: CaseTask, row: dict, keep: bool) -> None:
        if keep:
            keep_row(out, row)
        rows[task.index] = _with_inputs(sweep, task, row)
        report(rows[task.index], len(todo) - len(rows))

    if not missing:
        where = "nowhere (every case from the cache)"
    elif serial:
        where = "serial"
        for chain in chains:
            for task, row in zip(chain, run_chain(chain)):
                finish(task, row, True)
    else:
        def arrived(chain: tuple, chain_rows: list | None, error: BaseException | None) -> None:
            for k, task in enumerate(chain):
                finish(task, chain_rows[k] if error is None else _lost_row(task, error), error is None)

        where = dask_map(run_chain, chains, [chain_key(chain) for chain in chains], arrived,
                         scheduler=scheduler, workers=workers, client=client)
    ordered = [rows[i] for i in range(len(todo))]
    return SweepRun(sweep, ordered, len(missing), where, time.perf_counter() - started)
