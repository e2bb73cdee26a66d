"""Cases per second of the example sweep (``scenes/sweeps/scr_offset_current.toml``), serial and on Dask.

Three runs of the same 30 statics, each into an empty scratch folder (nothing
from the cache):

* serial: this process, one case after another (after one warm-up case, so
  that loading the model is not counted);
* LocalCluster with 1 and with 2 worker processes, as ``riser sweep --workers N``
  starts it: the cluster's start-up (the workers import NumPy, SciPy and the
  analysis) is counted, as a user waits for it;
* a 2-worker cluster started beforehand, each worker warmed by one case: the
  throughput of a running cluster (``--scheduler``), without its start-up.

Printed per run: wall time, cases per second, the sum of the cases' own wall
times, and the engine's overhead per case (wall time minus the cases' time,
over the cases; for the clusters, wall time x workers minus the cases' time);
then the scaling of 2 workers against 1.  Neighbour continuation (a case
starting from the solution of the one next to it) is not implemented: every
case is solved from the scene's own guess, so the table does not depend on the
order the workers took the cases in.

Prints numbers, asserts nothing about time (the machine is shared: noisy).

Run: ``riser bench sweep``.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

#: The example sweep.
SWEEP = Path(__file__).resolve().parents[2] / "scenes" / "sweeps" / "scr_offset_current.toml"


def _timed(sweep, out_dir: Path, **where) -> dict:
    import analysis

    t0 = time.perf_counter()
    run = analysis.run_sweep(sweep, out_dir, **where)
    wall = time.perf_counter() - t0
    busy = sum(r["wall_time_s"] for r in run.rows)
    return {"where": run.where, "cases": len(run.rows), "ok": run.counts()["ok"], "wall_s": wall,
            "cases_per_s": len(run.rows) / wall, "case_time_s": busy}


def measure() -> list[dict]:
    """The three runs (dicts of :func:`_timed`, with ``workers``)."""
    import analysis
    from analysis.sweep import run_case, tasks

    sweep = analysis.load_sweep(SWEEP)
    run_case(tasks(sweep)[0])                      # warm-up: the model's module loaded in this process
    rows = []
    with tempfile.TemporaryDirectory(prefix="riser-bench-sweep-") as scratch:
        for workers in (0, 1, 2):
            where = {"serial": True} if workers == 0 else {"workers": workers}
            row = _timed(sweep, Path(scratch) / f"w{workers}", **where)
            row["workers"] = max(workers, 1)
            rows.append(row)
        rows.append(_warm_cluster(sweep, tasks(sweep)[0], Path(scratch) / "warm", 2))
    return rows


def _warm_cluster(sweep, first, out_dir: Path, workers: int) -> dict:
    """A run on a cluster started beforehand whose workers have each solved one case (model loaded)."""
    from distributed import Client, LocalCluster

    from analysis.sweep import run_case

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        names = list(client.scheduler_info()["workers"])
        client.gather([client.submit(run_case, first, workers=[w], pure=False) for w in names])
        row = _timed(sweep, out_dir, client=client)
    row["where"] = f"warm cluster ({workers} workers)"
    row["workers"] = workers
    return row


def main() -> int:
    rows = measure()
    print(f"sweep {SWEEP.name}: {rows[0]['cases']} cases of statics (steel catenary with a current)")
    print(f"{'where':<28} {'wall s':>8} {'cases/s':>8} {'cases s':>8} {'overhead/case s':>16}")
    for r in rows:
        overhead = (r["wall_s"] * r["workers"] - r["case_time_s"]) / r["cases"]
        print(f"{r['where']:<28} {r['wall_s']:8.2f} {r['cases_per_s']:8.2f} {r['case_time_s']:8.2f} "
              f"{overhead:16.3f}")
    serial, one, two, warm = rows
    print(f"2 workers vs 1: {two['cases_per_s'] / one['cases_per_s']:.2f}x the cases per second "
          f"(cluster start-up included); warm 2-worker cluster vs serial: "
          f"{warm['cases_per_s'] / serial['cases_per_s']:.2f}x (timings from a shared machine are noisy)")
    return 0
