"""The sweep engine: every case of a :class:`~analysis.sweep_file.Sweep` on Dask, cached by its hash.

Each case is the base scene with the varied values set (:func:`analysis.sweep_file.case_scene`,
so every value passes the scene's validation), solved by the same
:func:`analysis.statics.solve_scene` as ``riser solve``, its outputs the
continuation's monitored outputs (:func:`analysis.continuation.step_outputs`,
from the continuous solution).  A case is solved from the scene's own initial
guess, never from a neighbour's solution, so that its row does not depend on
which worker took it or in which order.

A row is kept in ``<out>/cases/<key>.json`` as soon as it arrives, ``key`` the
sha256 of (base scene TOML, analysis, outputs, the case's values, code hash,
derivation hash) -- the hashes of the verification records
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
from .sweep_file import Sweep, case_scene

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


def run_case(task: CaseTask) -> dict:
    """Solve one case; always returns its row (a failure or an exception is a status and a reason).

    Returns
    -------
    dict
        ``case``, ``key``, the output names (NaN when not solved), ``status``
        (one of :data:`STATUSES`), ``reason`` ("" when ok), ``wall_time_s``, ``worker``.
    """
    started = time.perf_counter()
    outputs = {name: float("nan") for name in task.outputs}
    status, reason = "ok", ""
    try:
        scene = case_scene(task.base_raw, task.label, task.paths, task.values)
        values, failure = _analyse(scene, task.analysis, task.n_modes)
        # a number that is not finite (the period of a mode that does not oscillate) is NaN, as in the cache
        outputs.update({name: _finite(values[name]) for name in task.outputs if name in values})
        if failure:
            status, reason = "failed", " ".join(failure.split())
    except SceneError as exc:
        status, reason = "invalid", " ".join(str(exc).split())
    except Exception as exc:  # noqa: BLE001 -- a case that raises is a row, never the end of the sweep
        status, reason = "error", one_line(exc)
    return {"case": task.index, "key": task.key, **outputs, "status": status, "reason": reason,
            "wall_time_s": time.perf_counter() - started, "worker": _worker_name()}


def _analyse(scene, analysis: str, n_modes: int) -> tuple[dict, str]:
    """(outputs computed, the reason it failed or "") of one case's scene: the statics
    (:func:`analysis.statics.solve_scene`, the continuation's monitored outputs), and for
    ``"modes"`` the lowest ``n_modes`` modes about it (:func:`analysis.modes.scene_modes`)."""
    from .continuation import step_outputs
    from .modes import scene_modes
    from .statics import solve_scene

    solution = solve_scene(scene)
    if not solution.result.success:
        return {}, str(solution.result.message)
    values, _ = step_outputs(solution.setup, solution.result.sol, scene.solver.output.points)
    if analysis != "modes":
        return values, ""
    modes = scene_modes(scene, n_modes=n_modes, static=solution)
    for k, mode in enumerate(modes.modes[:n_modes], start=1):
        values.update({f"mode{k}_period_s": mode.period, f"mode{k}_frequency_hz": mode.frequency_hz,
                       f"mode{k}_damping_ratio": mode.damping_ratio})
    return values, "" if modes.success else f"modes: {modes.message}"


def case_key(sweep: Sweep, values: tuple, source_hash: str, derivation: str) -> str:
    """sha256 (hex) of (base scene TOML, analysis, outputs, the case's values, code hash, derivation hash)."""
    payload = to_json({"base": sweep.base.raw, "analysis": sweep.analysis, "n_modes": sweep.n_modes,
                       "outputs": list(sweep.outputs),
                       "values": {v.path.text: x for v, x in zip(sweep.vary, values)},
                       "code_hash": source_hash, "derivation_hash": derivation}, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()


def tasks(sweep: Sweep) -> list[CaseTask]:
    """One :class:`CaseTask` per case, in case order."""
    source, derivation = code_hash(), derivation_hash(None)
    paths = tuple(v.path for v in sweep.vary)
    return [CaseTask(i, case_key(sweep, values, source, derivation), sweep.base.raw, sweep.base.path, paths, values,
                     sweep.outputs, sweep.analysis, sweep.n_modes) for i, values in enumerate(sweep.cases())]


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
    """The row of a case whose worker raised outside :func:`run_case` (a lost worker): not cached."""
    return {"case": task.index, "key": task.key, **{n: float("nan") for n in task.outputs}, "status": "error",
            "reason": one_line(exc), "wall_time_s": float("nan"), "worker": ""}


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

    def finish(task: CaseTask, row: dict, keep: bool) -> None:
        if keep:
            keep_row(out, row)
        rows[task.index] = _with_inputs(sweep, task, row)
        report(rows[task.index], len(todo) - len(rows))

    if not missing:
        where = "nowhere (every case from the cache)"
    elif serial:
        where = "serial"
        for task in missing:
            finish(task, run_case(task), True)
    else:
        def arrived(task: CaseTask, row: dict | None, error: BaseException | None) -> None:
            finish(task, row if error is None else _lost_row(task, error), error is None)

        where = dask_map(run_case, missing, [f"riser-case-{task.key}" for task in missing], arrived,
                         scheduler=scheduler, workers=workers, client=client)
    ordered = [rows[i] for i in range(len(todo))]
    return SweepRun(sweep, ordered, len(missing), where, time.perf_counter() - started)
