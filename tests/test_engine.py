"""The Dask engine of the sweeps and of ``riser verify --scheduler`` (analysis/engine.py)."""
from __future__ import annotations

import errno
import socket
import warnings

from analysis.engine import dask_map

#: The port distributed's scheduler serves HTTP on when told nothing else.
DEFAULT_HTTP_PORT = 8787


def test_a_local_cluster_beside_another_one_warns_of_nothing():
    """With port 8787 taken (by another sweep's cluster, a dashboard: here by this test, or already by
    someone else), the default LocalCluster starts, runs and closes without a warning: distributed's
    "Port 8787 is already in use" and the unclosed socket of its failed bind reached the terminal
    of `riser sweep` as `riser: warning:` lines."""
    holder = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        try:
            holder.bind(("0.0.0.0", DEFAULT_HTTP_PORT))
            holder.listen()
        except OSError as exc:
            assert exc.errno == errno.EADDRINUSE, exc     # taken already: the situation under test
        results = []
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            dask_map(abs, [-1, -2], ["a", "b"], lambda item, result, error: results.append((item, result, error)),
                     workers=1)
    finally:
        holder.close()
    assert sorted(results) == [(-2, 2, None), (-1, 1, None)]
    assert [str(w.message) for w in caught] == []
