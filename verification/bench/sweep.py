"""Cases per second of the example sweeps, serial and on Dask, with and without neighbour continuation.

The steel-catenary sweep (``scenes/sweeps/scr_offset_current.toml``, 231 statics)
is run, each time into an empty scratch folder (nothing from the cache):

* serial: this process, one case after another (after one warm-up case, so
  that loading the model is not counted), without and with neighbour
  continuation (``continuation = false`` / ``true`` in the sweep file: each case
  of a chain along the current speed starting from the previous one's solution);
* LocalCluster with 1 and with 2 worker processes, as ``riser sweep --workers N``
  starts it: the cluster's start-up (the workers import NumPy, SciPy and the
  analysis) is counted, as a user waits for it; 2 workers also with continuation;
* a 2-worker cluster started beforehand, each worker warmed by one case: the
  throughput of a running cluster (``--scheduler``), without its start-up,
  without and with continuation.

Then the lazy-wave sweep (``scenes/sweeps/lazy_wave_density_offset.toml``, 16
statics whose start from the scene's guess needs many Newton iterations)
serially without and with continuation: where continuation pays.

Printed per run: wall time, cases per second, the sum of the cases' own wall
times, and the engine's overhead per case (wall time minus the cases' time,
over the cases; for the clusters, wall time x workers minus the cases' time);
then the scaling of 2 workers against 1 and the gain of continuation.

Prints numbers, asserts nothing about time (the machine is shared: noisy).

Run: ``riser bench sweep``.
"""
from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

#: The example sweeps.
SWEEPS = Path(__file__).resolve().parents[2] / "scenes" / "sweeps"
SWEEP = SWEEPS / "scr_offset_current.toml"
LAZY_WAVE = SWEEPS / "lazy_wave_density_offset.toml"


def _timed(sweep, out_dir: Path, label: str, n_workers: int, **where) -> dict:
    import analysis

    t0 = time.perf_counter()
    run = analysis.run_sweep(sweep, out_dir, **where)
    wall = time.perf_counter() - t0
    busy = sum(r["wall_time_s"] for r in run.rows)
    return {"where": label, "sweep": sweep.name, "cases": len(run.rows), "ok": run.counts()["ok"], "wall_s": wall,
            "cases_per_s": len(run.rows) / wall, "case_time_s": busy, "workers": n_workers}


def _with(sweep, continuation: bool):
    return dataclasses.replace(sweep, continuation=continuation)


def measure() -> list[dict]:
    """The runs (dicts of :func:`_timed`), in the order :func:`main` prints them."""
    import analysis
    from analysis.sweep import run_case, tasks

    scr = analysis.load_sweep(SWEEP)
    lazy = analysis.load_sweep(LAZY_WAVE)
    run_case(tasks(scr)[0])                      # warm-up: the models' modules loaded in this process
    run_case(tasks(lazy)[0])
    rows = []
    with tempfile.TemporaryDirectory(prefix="riser-bench-sweep-") as scratch:
        out = Path(scratch)
        rows.append(_timed(_with(scr, False), out / "s0", "serial", 1, serial=True))
        rows.append(_timed(_with(scr, True), out / "s1", "serial, continuation", 1, serial=True))
        for workers in (1, 2):
            rows.append(_timed(_with(scr, False), out / f"w{workers}", f"LocalCluster ({workers})", workers,
                               workers=workers))
        rows.append(_timed(_with(scr, True), out / "w2c", "LocalCluster (2), continuation", 2, workers=2))
        rows.extend(_warm_cluster(scr, tasks(scr)[0], out, 2))
        rows.append(_timed(_with(lazy, False), out / "l0", "serial", 1, serial=True))
        rows.append(_timed(_with(lazy, True), out / "l1", "serial, continuation", 1, serial=True))
    return rows


def _warm_cluster(sweep, first, out_dir: Path, workers: int) -> list[dict]:
    """Runs without and with continuation on a cluster started beforehand whose workers have each
    solved one case (model loaded)."""
    from distributed import Client

    from analysis.engine import local_cluster
    from analysis.sweep import run_case

    with local_cluster(workers) as cluster, Client(cluster) as client:
        names = list(client.scheduler_info()["workers"])
        client.gather([client.submit(run_case, first, workers=[w], pure=False) for w in names])
        return [_timed(_with(sweep, False), out_dir / "warm0", f"warm cluster ({workers})", workers, client=client),
                _timed(_with(sweep, True), out_dir / "warm1", f"warm cluster ({workers}), continuation", workers,
                       client=client)]


def main() -> int:
    rows = measure()
    print(f"{'sweep':<26} {'where':<32} {'cases':>5} {'wall s':>8} {'cases/s':>8} {'cases s':>8} "
          f"{'overhead/case s':>16}")
    for r in rows:
        overhead = (r["wall_s"] * r["workers"] - r["case_time_s"]) / r["cases"]
        print(f"{r['sweep']:<26} {r['where']:<32} {r['cases']:>5} {r['wall_s']:8.2f} {r['cases_per_s']:8.2f} "
              f"{r['case_time_s']:8.2f} {overhead:16.3f}")
    serial, serial_c, one, two, two_c, warm, warm_c, lazy, lazy_c = rows
    print(f"2 workers vs 1: {two['cases_per_s'] / one['cases_per_s']:.2f}x the cases per second "
          f"(cluster start-up included); warm 2-worker cluster vs serial: "
          f"{warm['cases_per_s'] / serial['cases_per_s']:.2f}x")
    print(f"neighbour continuation: {serial_c['cases_per_s'] / serial['cases_per_s']:.2f}x serial, "
          f"{two_c['cases_per_s'] / two['cases_per_s']:.2f}x on 2 local workers, "
          f"{warm_c['cases_per_s'] / warm['cases_per_s']:.2f}x on the warm cluster ({serial['sweep']}); "
          f"{lazy_c['cases_per_s'] / lazy['cases_per_s']:.2f}x serial ({lazy['sweep']}) "
          f"(timings from a shared machine are noisy)")
    return 0
