"""Where many independent computations run: a Dask cluster, local or remote; one function for both.

:func:`dask_map` submits ``func(item)`` for every item to a
``dask.distributed`` client -- a LocalCluster of worker processes on this
machine (the default), the scheduler at an address, or a client the caller
made -- and hands each result to a callback as it arrives, in whatever order
the workers finish.  The sweeps (:mod:`analysis.sweep`) and ``riser verify
--scheduler`` (:mod:`verification.runner`) run on it; nothing else differs
between a local and a remote cluster.
"""
from __future__ import annotations

import logging

import os
from typing import Any, Callable, Sequence

#: How long to wait for a scheduler given by its address (seconds) before giving up.
CONNECT_TIMEOUT = 10


def one_line(exc: BaseException) -> str:
    """``Type: message`` on one line."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def connect(address: str):
    """A ``distributed.Client`` of the scheduler at ``address``; a one-line ValueError when there is none."""
    from distributed import Client

    try:
        return Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise ValueError(f"--scheduler: no Dask scheduler answered at {address!r} within {CONNECT_TIMEOUT} s "
                         f"({one_line(exc)})") from None


def local_cluster(workers: int, processes: bool = True):
    """A ``distributed.LocalCluster`` of ``workers`` single-threaded workers, with no dashboard.

    One thread per worker: the computations are NumPy-bound and hold the GIL between calls.  The
    scheduler serves HTTP even without a dashboard, by default on port 8787; here on a free port of
    the loopback interface, so that a second cluster on the machine (another sweep, a dashboard) does
    not make distributed warn that the port is taken.  ``silence_logs`` ERROR: the cluster's own
    shutdown notices (a busy worker killed at close) are not the user's business; a case's failure
    is its row.
    """
    from distributed import LocalCluster

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None,
                        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=logging.ERROR)


def dask_map(func: Callable[[Any], Any], items: Sequence, keys: Sequence[str],
             on_result: Callable[[Any, Any, BaseException | None], None], *, scheduler: str | None = None,
             workers: int | None = None, client=None) -> str:
    """Run ``func(item)`` for every item on Dask; ``on_result(item, result, None)`` as each arrives.

    Parameters
    ----------
    func : callable
        Importable by the workers (a module-level function of the project).
    items : sequence
        Its arguments, picklable.
    keys : sequence of str
        A Dask key per item (unique; the same key means the same computation).
    on_result : callable (item, result, error)
        ``error`` is the exception when the task itself failed on the cluster (a lost
        worker, an unpicklable result); ``result`` is then None.
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``).
    workers : int, optional
        Worker processes of the default LocalCluster (default: the machine's cores).
    client : distributed.Client, optional
        Used as it is (the caller closes it).

    Returns
    -------
    str
        Where they ran: the scheduler's address, or ``LocalCluster (N workers)``.
    """
    from distributed import Client, as_completed

    own_cluster = own_client = None
    if client is None:
        if scheduler is not None:
            client = own_client = connect(scheduler)
        else:
            own_cluster = local_cluster(workers or os.cpu_count() or 1)
            client = own_client = Client(own_cluster)
    workers = len(client.scheduler_info()["workers"])
    where = scheduler or f"LocalCluster ({workers} worker{'' if workers == 1 else 's'})"
    try:
        futures = {client.submit(func, item, key=key, pure=False): item for item, key in zip(items, keys)}
        for future in as_completed(futures):
            item = futures[future]
            if future.status == "finished":
                on_result(item, future.result(), None)
            else:
                on_result(item, None, future.exception())
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    return where
