"""Run the verification registry: in parallel, with reuse of unchanged records.

:func:`run` is the one public entry point (``riser verify`` calls it):

* selects cases (:func:`verification.registry.cases`; ``quick`` keeps the
  ``Case.quick`` ones, the subset CI runs);
* reuses the records of a case whose inputs are unchanged: the key
  (:func:`case_key`) is sha256 over the case's parameters
  (:meth:`~verification.registry.Case.parameters`), the code hash and the
  derivation hash, and the cache holds one JSON Lines file per key under
  ``<out>/cache/`` (``force=True`` recomputes);
* runs the others on ``jobs`` worker processes (:class:`concurrent.futures.
  ProcessPoolExecutor`; ``jobs=1`` runs in this process), longest first by the
  wall times of the last run;
* turns a case that raises, or whose worker dies, into one FAIL record with the
  exception's message (the run goes on);
* writes one file per run, ``<out>/run-<UTC time>.jsonl``, and updates
  ``<out>/latest.jsonl`` -- the records of every case from its most recent run,
  which the report reads -- with ``<out>/latest.meta.json`` (when, where, which
  commit, versions, how many reused).

Records carry ``details["recorded_at"]`` (UTC, when they were computed; a
reused record keeps the time it was made).
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import dataclasses
import datetime as _dt
import functools
import hashlib
import importlib.metadata
import math
import os
import platform
import signal
import subprocess
import threading
import time
import traceback
from pathlib import Path
from typing import Callable, Iterable

from analysis.engine import dask_map, one_line
from analysis.jsonio import to_json

from .records import ROOT, Record, code_hash, derivation_hash, read_records, write_records

#: Default folder of the run files, the latest records and the reuse cache.
RECORDS_DIR = ROOT / "results" / "records"
LATEST = "latest.jsonl"
LATEST_META = "latest.meta.json"
CACHE = "cache"

#: Packages whose versions a run records.
VERSIONED = ("numpy", "scipy", "sympy", "matplotlib", "jinja2")


@dataclasses.dataclass(frozen=True)
class CaseOutcome:
    """What running (or reusing) one case gave.

    Attributes
    ----------
    name : str
    records : list of Record
    wall_time : float
        Seconds this run spent on it (0 when reused).
    reused : bool
    error : str or None
        The exception's message when the case raised.
    """

    name: str
    records: list
    wall_time: float
    reused: bool
    error: str | None = None

    @property
    def counts(self) -> dict:
        return count_records(self.records)


@dataclasses.dataclass(frozen=True)
class RunResult:
    """Result of :func:`run` (scipy style: ``status``, ``message``, ``success``).

    Attributes
    ----------
    records : list of Record
        Every record of the selected cases, in registration order.
    outcomes : list of CaseOutcome
    run_file, latest_file, meta_file : pathlib.Path or None
        Where the records were written (None when nothing was selected).
    meta : dict
        Provenance of the run (also in ``latest.meta.json``).
    status : int
        0 every judged record passed; 1 some failed.
    message : str
    """

    records: list
    outcomes: list
    run_file: Path | None
    latest_file: Path | None
    meta_file: Path | None
    meta: dict
    status: int
    message: str

    @property
    def success(self) -> bool:
        return self.status == 0

    def summary(self) -> dict:
        """Summary (for :func:`analysis.jsonio.to_json`): counts overall and per area, the failures, the files."""
        failures = [{"case": r.case, "variant": r.variant, "metric": r.metric, "value": r.value,
                     "reference": r.reference, "tolerance": r.tolerance, "units": r.units,
                     "error": r.details.get("error")}
                    for r in self.records if r.passed is False]
        return {"status": self.status, "message": self.message, "success": self.success,
                "counts": count_records(self.records), "areas": counts_by_area(self.records),
                "cases": len(self.outcomes), "reused": sum(o.reused for o in self.outcomes),
                "failures": failures, "run_file": _str(self.run_file), "latest_file": _str(self.latest_file),
                "meta": self.meta}


def _str(p: Path | None) -> str | None:
    return None if p is None else str(p)


# --------------------------------------------------------------------------- #
# counting                                                                    #
# --------------------------------------------------------------------------- #
def count_records(records: Iterable[Record]) -> dict:
    """``{"ok": n, "fail": n, "data": n}`` (``passed`` True, False, None)."""
    out = {"ok": 0, "fail": 0, "data": 0}
    for r in records:
        out["data" if r.passed is None else ("ok" if r.passed else "fail")] += 1
    return out


def counts_by_area(records: Iterable[Record]) -> dict:
    """Area -> :func:`count_records` of its records (area "" for records without one)."""
    grouped: dict[str, list] = {}
    for r in records:
        grouped.setdefault(r.area, []).append(r)
    return {area: count_records(rs) for area, rs in grouped.items()}


# --------------------------------------------------------------------------- #
# keys and the reuse cache                                                    #
# --------------------------------------------------------------------------- #
def case_key(case, source_hash: str, derivation: str) -> str:
    """sha256 (hex) of (case parameters, code hash, derivation hash of the case's variant)."""
    payload = to_json({"case": case.parameters(), "code_hash": source_hash, "derivation_hash": derivation},
                      sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()


def _cache_path(out_dir: Path, key: str) -> Path:
    return out_dir / CACHE / f"{key}.jsonl"


def cached_records(out_dir: Path, key: str) -> list[Record] | None:
    """The cached records under ``key``, or None (none, or unreadable: then recomputed)."""
    path = _cache_path(out_dir, key)
    if not path.is_file():
        return None
    try:
        return read_records(path)
    except (ValueError, TypeError, OSError):
        return None


# --------------------------------------------------------------------------- #
# running one case                                                            #
# --------------------------------------------------------------------------- #
def failure_record(case, message: str, wall_time: float, source_hash: str, derivation: str,
                   trace: str = "") -> Record:
    """The FAIL record of a case that raised (value NaN, no reference)."""
    return Record(case=case.name, variant=case.variant, metric=case.metric, value=math.nan, reference=None,
                  tolerance=float(case.tolerance), passed=False, wall_time=wall_time, units=case.units,
                  details={"error": message, "traceback": trace[-4000:], "command": case.command,
                           "sense": case.sense},
                  code_hash=source_hash, derivation_hash=derivation, area=case.area)


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


#: Default wall-time limit of one case (s): ~8 times the longest case of a full
#: run on this 2-core machine (speed.statics.work_precision, ~115 s beside the others).
CASE_TIME_LIMIT = 900.0


class CaseTimeout(Exception):
    """Raised inside a case that ran past its time limit."""


@contextlib.contextmanager
def _time_limit(seconds: float | None):
    """Raise CaseTimeout in this (main) thread after ``seconds`` of wall time (SIGALRM; a no-op
    without it, e.g. on Windows, or for None).  A case stuck inside one long C call is
    interrupted when that call returns to Python."""
    if not seconds or not hasattr(signal, "setitimer") or threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(signum, frame):
        raise CaseTimeout(f"the case ran past its time limit of {seconds:g} s (riser verify --timeout)")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def run_one(name: str, time_limit: float | None = CASE_TIME_LIMIT) -> tuple[list[Record], float, str | None]:
    """Run the registered case ``name`` (in a worker): (records, wall time, error or None).

    An exception, or running past ``time_limit`` seconds (or the case's own, longer
    :attr:`~verification.registry.Case.time_limit`), becomes one FAIL record carrying its
    message; nothing escapes.
    """
    from . import registry
    (case,) = [c for c in registry.cases() if c.name == name]
    if time_limit is not None and case.time_limit is not None:
        time_limit = max(time_limit, case.time_limit)
    start = time.perf_counter()
    try:
        with _time_limit(time_limit):
            records = case.run()
    except Exception as exc:  # noqa: BLE001 -- a failing case is a FAIL record, never the end of the run
        wall = time.perf_counter() - start
        message = f"{type(exc).__name__}: {exc}"
        return ([failure_record(case, message, wall, code_hash(), derivation_hash(None),
                                traceback.format_exc())], wall, message)
    wall = time.perf_counter() - start
    stamp = _now()
    return [dataclasses.replace(r, details={**r.details, "recorded_at": stamp}) for r in records], wall, None


# --------------------------------------------------------------------------- #
# provenance                                                                  #
# --------------------------------------------------------------------------- #
def git_commit(root: Path = ROOT) -> str | None:
    """Short HEAD commit (``-dirty`` if tracked files changed), None without git."""
    def git(*args):
        try:
            res = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, timeout=10)
        except (FileNotFoundError, subprocess.TimeoutExpired):
            return None
        return res.stdout.strip() if res.returncode == 0 else None
    head = git("rev-parse", "--short", "HEAD")
    if head is None:
        return None
    return head + ("-dirty" if git("status", "--porcelain", "--untracked-files=no") else "")


def versions() -> dict:
    out = {"python": platform.python_version()}
    for name in VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def machine() -> dict:
    return {"platform": platform.platform(), "machine": platform.machine(), "processor": platform.processor(),
            "cpus": os.cpu_count(), "node": platform.node()}


# --------------------------------------------------------------------------- #
# the run                                                                     #
# --------------------------------------------------------------------------- #
def _previous_times(out_dir: Path) -> dict[str, float]:
    """Case -> wall time in ``latest.jsonl`` (to start the longest cases first)."""
    path = out_dir / LATEST
    try:
        return {r.case: r.wall_time for r in read_records(path)}
    except (OSError, ValueError, TypeError):
        return {}


def _merge_latest(out_dir: Path, records: list[Record], registered: set[str]) -> list[Record]:
    """The previous latest records of cases not run now (and still registered), then this run's."""
    ran = {r.case for r in records}
    try:
        old = [r for r in read_records(out_dir / LATEST) if r.case not in ran and r.case in registered]
    except (OSError, ValueError, TypeError):
        old = []
    return old + records


def _run_pool(todo: list, jobs: int, finish, time_limit: float | None = CASE_TIME_LIMIT) -> list:
    """Run ``todo`` on a process pool, calling ``finish`` per case; the cases left
    unfinished when the pool broke (a worker died), in order."""
    done = set()
    with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(run_one, c.name, time_limit): c for c in todo}
        for fut in cf.as_completed(futures):
            c = futures[fut]
            try:
                result = fut.result()
            except cf.process.BrokenProcessPool:
                continue
            done.add(c.name)
            finish(c, *result)
    return [c for c in todo if c.name not in done]


def run(pattern: str | None = None, area: str | None = None, quick: bool = False, jobs: int | None = None,
        force: bool = False, out_dir: str | Path = RECORDS_DIR,
        on_case: Callable[[CaseOutcome, int, int], None] | None = None,
        on_start: Callable[[int, int], None] | None = None,
        time_limit: float | None = CASE_TIME_LIMIT, scheduler: str | None = None) -> RunResult:
    """Run the selected cases and write their records.

    Parameters
    ----------
    pattern : str, optional
        Glob or substring of case names (:func:`verification.registry.cases`).
    area : str, optional
        Only this area.
    quick : bool
        Only ``Case.quick`` cases.
    jobs : int, optional
        Worker processes (default ``os.cpu_count()``); 1 runs in this process.
    force : bool
        Recompute even when the inputs are unchanged.
    out_dir : path
        Folder of the run files, ``latest.jsonl`` and the cache.
    on_case : callable (outcome, done, total), optional
        Called as each case finishes (the progress line).
    on_start : callable (to_compute, reused), optional
        Called once the reusable cases are known.
    time_limit : float or None
        Wall-time limit per case (s); a case past it is a FAIL record saying so.
        None: no limit.  Not applied on a Dask worker (the limit is an alarm
        signal, which only a process's main thread receives).
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler: the cases run on its
        workers (:func:`analysis.engine.dask_map`, the engine of ``riser sweep``)
        instead of a local process pool, through the same :func:`run_one`, with
        the same records and cache.

    Returns
    -------
    RunResult
    """
    from . import registry
    out_dir = Path(out_dir)
    jobs = max(1, int(jobs or os.cpu_count() or 1))
    selected = [c for c in registry.cases(pattern, area) if c.quick or not quick]
    if not selected:
        return RunResult([], [], None, None, None, {}, 0, "no case matches the selection")
    started = _now()
    t0 = time.perf_counter()
    source_hash = code_hash()
    keys = {c.name: case_key(c, source_hash, derivation_hash(c.variant)) for c in selected}
    outcomes: dict[str, CaseOutcome] = {}
    todo = []
    for c in selected:
        cached = None if force else cached_records(out_dir, keys[c.name])
        if cached is not None:
            outcomes[c.name] = CaseOutcome(c.name, cached, 0.0, True)
        else:
            todo.append(c)
    if on_start is not None:
        on_start(len(todo), len(outcomes))
    done = 0
    for o in list(outcomes.values()):
        done += 1
        if on_case is not None:
            on_case(o, done, len(selected))
    previous = _previous_times(out_dir)
    todo.sort(key=lambda c: -previous.get(c.name, 0.0 if c.quick else 60.0))

    def finish(c, records, wall, error):
        nonlocal done
        done += 1
        outcomes[c.name] = o = CaseOutcome(c.name, records, wall, False, error)
        if error is None:
            write_records(_cache_path(out_dir, keys[c.name]), records)
        if on_case is not None:
            on_case(o, done, len(selected))

    where = None
    if scheduler is not None and todo:
        by_name = {c.name: c for c in todo}

        def arrived(name: str, result, error: BaseException | None) -> None:
            if error is None:
                finish(by_name[name], *result)
            else:                     # the task failed on the cluster (a lost worker): not cached
                message = f"the Dask task of this case failed: {one_line(error)}"
                finish(by_name[name], [failure_record(by_name[name], message, 0.0, source_hash,
                                                      derivation_hash(None))], 0.0, message)

        where = dask_map(functools.partial(run_one, time_limit=time_limit), [c.name for c in todo],
                         [f"riser-verify-{keys[c.name]}" for c in todo], arrived, scheduler=scheduler)
    elif jobs == 1 or len(todo) <= 1:
        for c in todo:
            finish(c, *run_one(c.name, time_limit))
    else:
        unfinished = _run_pool(todo, min(jobs, len(todo)), finish, time_limit)
        # A worker that died (os._exit, a segfault, the OOM killer) breaks the whole
        # pool: rerun each case it left unfinished in a pool of its own, so that only
        # the case that kills its process gets the FAIL record.
        for c in unfinished:
            if _run_pool([c], 1, finish, time_limit):
                error = "the worker process running this case died (BrokenProcessPool)"
                finish(c, [failure_record(c, error, 0.0, source_hash, derivation_hash(None))], 0.0, error)

    ordered = [outcomes[c.name] for c in selected]
    records = [r for o in ordered for r in o.records]
    counts = count_records(records)
    status = 1 if counts["fail"] else 0
    reused = sum(o.reused for o in ordered)
    wall = time.perf_counter() - t0
    message = (f"{len(ordered)} cases ({reused} reused, {len(ordered) - reused} computed), {len(records)} records: "
               f"{counts['ok']} ok, {counts['fail']} FAIL, {counts['data']} data; {wall:.1f} s on "
               + (f"the Dask scheduler at {where}" if where else f"{jobs} jobs"))
    run_id = started.replace(":", "").replace("-", "")
    meta = {"run_id": run_id, "started": started, "finished": _now(), "wall_time_s": wall, "jobs": jobs,
            "scheduler": scheduler,
            "selection": {"pattern": pattern, "area": area, "quick": quick, "force": force},
            "cases": len(ordered), "reused": reused, "computed": len(ordered) - reused,
            "counts": counts, "git_commit": git_commit(), "code_hash": source_hash,
            "derivation_hash": derivation_hash(None), "versions": versions(), "machine": machine(),
            "command": "riser verify" + (" --quick" if quick else "") + (f" -k '{pattern}'" if pattern else "")
                       + (f" --area {area}" if area else "")}
    run_file = write_records(out_dir / f"run-{run_id}.jsonl", records)
    registered = {c.name for c in registry.cases()}
    latest = write_records(out_dir / LATEST, _merge_latest(out_dir, records, registered))
    meta_file = out_dir / LATEST_META
    # every registered case, so that a report of these records can say which have none (a quick run's)
    meta["registered_cases"] = sorted(registered)
    meta_file.write_text(to_json({**meta, "run_file": run_file.name}, indent=1, sort_keys=True) + "\n",
                         encoding="utf-8")
    return RunResult(records, ordered, run_file, latest, meta_file, meta, status, message)


def format_outcome(outcome: CaseOutcome, done: int, total: int) -> str:
    """One line per case: marks, counts, wall time, name (and the error)."""
    c = outcome.counts
    mark = "FAIL" if c["fail"] else ("data" if not c["ok"] and c["data"] else "ok  ")
    parts = [f"{c['ok']} ok"]
    if c["fail"]:
        parts.append(f"{c['fail']} FAIL")
    if c["data"]:
        parts.append(f"{c['data']} data")
    when = "reused" if outcome.reused else f"{outcome.wall_time:7.2f} s"
    width = len(str(total))
    line = f"[{done:{width}d}/{total}] {mark} {outcome.name}  ({', '.join(parts)}; {when})"
    if outcome.error:
        line += f"\n        error: {outcome.error.splitlines()[0][:300]}"
    else:
        for r in outcome.records:
            if r.passed is False:
                ref = "-" if r.reference is None else f"{r.reference:.6g}"
                line += (f"\n        FAIL [{r.variant}] {r.metric} = {r.value:.6g} (reference {ref}, "
                         f"tol {r.tolerance:g}, {r.details.get('sense', 'two_sided')})")
    return line


__all__ = ["CaseOutcome", "RunResult", "run", "run_one", "case_key", "count_records", "counts_by_area",
           "format_outcome", "RECORDS_DIR", "LATEST", "LATEST_META"]
