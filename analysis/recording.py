"""What a run keeps while it runs: channels, envelopes, extremes, snapshots, and optionally everything.

A :class:`Recorder` receives the states of every output time (and of every accepted step, for the
extremes between outputs) and keeps what the summary, the plots and the CSV need (a
:class:`Recording`): the envelopes and extremes in place (arrays of shape (P,), updated, never
appended: nothing per step), and the channels as packed doubles, 8 bytes per channel per output
time (with the 5 fixed channels and the time, 48 bytes: 5 MB for three hours at 0.1 s); the full states go
to a :class:`~analysis.timeseries_file.TimeSeriesFile` as they come (a three-hour run does not
hold them) and, on request, to memory (the Python API's ``SceneSimulation.states``/``history``).
Units SI.
"""
from __future__ import annotations

import array
import dataclasses
from typing import Callable, Sequence

import numpy as np

#: Quantities whose envelopes along s and extremes over (s, t) are kept.
TRACKED = ("T", "curvature", "bending_moment")
#: Shapes kept for the snapshots panel.
SNAPSHOTS = 8


@dataclasses.dataclass
class Recording:
    """The kept results of a run.

    Attributes
    ----------
    s : ndarray, shape (P,)
        The points (the collocation points, joins twice), m.
    times : ndarray, shape (K,)
        Output times, s.
    channels : dict name -> ndarray (K,)
        ``top_T_N``, ``bottom_T_N``, ``top_x_m``, ``top_y_m``, ``top_z_m`` and
        ``curvature_at_<s>m_per_m`` for each requested point.
    static : dict name -> ndarray (P,)
        The tracked quantities and x, y, z at t = 0 (the static state).
    envelope_min, envelope_max : dict name -> ndarray (P,)
        Over all recorded times (outputs and steps).
    extremes : dict
        ``max_<q>`` (and ``min_T``) -> {"value", "s_m", "t_s"} over all recorded times.
    snapshots : list of (t, x (P,), y (P,), z (P,))
    """

    s: np.ndarray
    times: np.ndarray
    channels: dict
    static: dict
    envelope_min: dict
    envelope_max: dict
    extremes: dict
    snapshots: list


class Recorder:
    """The observer of a run (see the module docstring).

    Parameters
    ----------
    quantities : callable (w (N, P), v (N, P), t) -> dict of (P,)
        The engineering quantities of a state with its rates at the points ``s``
        (:meth:`analysis.simulation.DynamicSetup.quantities`).
    s : ndarray, shape (P,)
    curvature_at : sequence of float
        Arc lengths of the curvature channels (m); the nearest point is read.
    snapshot_times : sequence of float
        Output times near which shapes are kept.
    keep : bool
        Also keep every state and quantity at every output time in memory.
    sink : callable (t, w, quantities), optional
        Receives every output (the netCDF writer).
    """

    def __init__(self, quantities: Callable, s: np.ndarray, curvature_at: Sequence[float] = (),
                 snapshot_times: Sequence[float] = (), keep: bool = True, sink: Callable | None = None):
        self._quantities, self.s = quantities, np.asarray(s, dtype=float)
        self._curvature_points = [(float(x), int(np.argmin(np.abs(self.s - x)))) for x in curvature_at]
        self._snapshot_times = sorted(float(x) for x in snapshot_times)
        self.keep, self.sink = keep, sink
        # packed doubles (array.array), not lists of floats: 8 bytes a value instead of ~32
        self.times = array.array("d")
        self.channels: dict[str, array.array] = {}
        self.states: list[np.ndarray] = []
        self.history: dict[str, list[np.ndarray]] = {}
        self.static: dict[str, np.ndarray] = {}
        self.env_min: dict[str, np.ndarray] = {}
        self.env_max: dict[str, np.ndarray] = {}
        self.extremes: dict[str, dict] = {}
        self.snapshots: list = []

    # --------------------------------------------------------------- feeding
    def _track(self, t: float, q: dict) -> None:
        if "theta_deg" in q:
            # closeness to the Euler-angle singularity (II.48, II.50 divide by cos theta)
            self._extreme("min_cos_theta", t, np.abs(np.cos(np.radians(q["theta_deg"]))), largest=False)
        for name in TRACKED:
            if name not in q:
                continue
            values = np.asarray(q[name], dtype=float)
            if name not in self.env_min:
                self.env_min[name], self.env_max[name] = values.copy(), values.copy()
            else:
                np.minimum(self.env_min[name], values, out=self.env_min[name])
                np.maximum(self.env_max[name], values, out=self.env_max[name])
            self._extreme(f"max_{name}", t, values, largest=True)
            if name == "T":
                self._extreme("min_T", t, values, largest=False)

    def _extreme(self, key: str, t: float, values: np.ndarray, largest: bool) -> None:
        j = int(np.argmax(values) if largest else np.argmin(values))
        old = self.extremes.get(key)
        if old is None or (values[j] > old["value"] if largest else values[j] < old["value"]):
            self.extremes[key] = {"value": float(values[j]), "s_m": float(self.s[j]), "t_s": float(t)}

    def output(self, t: float, w: np.ndarray, v: np.ndarray) -> None:
        """One output time: channels, envelopes, snapshots, the sink and (``keep``) memory."""
        q = self._quantities(w, v, t)
        if not self.times:
            self.static = {k: np.array(q[k], dtype=float) for k in (*TRACKED, "x", "y", "z") if k in q}
        self.times.append(float(t))
        T, x, y, z = q["T"], q["x"], q["y"], q["z"]
        row = {"top_T_N": T[-1], "bottom_T_N": T[0], "top_x_m": x[-1], "top_y_m": y[-1], "top_z_m": z[-1]}
        for at, j in self._curvature_points:
            row[f"curvature_at_{at:g}m_per_m"] = q["curvature"][j]
        for k, value in row.items():
            self.channels.setdefault(k, array.array("d")).append(float(value))
        self._track(t, q)
        if self._snapshot_times and t >= self._snapshot_times[0] - 1e-12:
            self._snapshot_times.pop(0)
            self.snapshots.append((float(t), np.array(x), np.array(y), np.array(z)))
        if self.sink is not None:
            self.sink(t, w, q)
        if self.keep:
            self.states.append(np.array(w))
            for k, value in q.items():
                if k != "s":
                    self.history.setdefault(k, []).append(np.array(value, dtype=float))

    def step(self, t: float, w: np.ndarray, v: np.ndarray) -> None:
        """One accepted step: only the envelopes and extremes (the peaks between outputs)."""
        self._track(t, self._quantities(w, v, t))

    # ---------------------------------------------------------------- result
    def recording(self) -> Recording:
        return Recording(self.s, np.array(self.times, dtype=float),
                         {k: np.array(v, dtype=float) for k, v in self.channels.items()},
                         self.static, self.env_min, self.env_max, dict(self.extremes), list(self.snapshots))

    def kept(self, n_states: int) -> tuple[np.ndarray | None, dict | None]:
        """(states (K, N, P), history {name: (K, P)}) when kept, else (None, None)."""
        if not self.keep:
            return None, None
        states = np.array(self.states) if self.states else np.empty((0, n_states, len(self.s)))
        return states, {k: np.array(v) for k, v in self.history.items()}
