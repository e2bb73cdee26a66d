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

from .sea_surface import ELEVATION, HANGOFF_CHANNEL, HANGOFF_ELEVATION
from .touchdown_series import TOUCHDOWN_CURVATURE, TOUCHDOWN_S, TOUCHDOWN_VARIABLES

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
        ``curvature_at_<s>m_per_m`` for each requested point; with waves ``hangoff_eta_m`` (the
        ramped wave elevation over the top end's plan position, :mod:`analysis.sea_surface`); with an
        elastic seabed ``touchdown_s_m`` and ``touchdown_curvature_per_m`` (the touchdown on the
        state's polynomial and the curvature there, NaN while nothing touches down:
        :mod:`analysis.touchdown_series`).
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


def unit_tangent(phi_deg: np.ndarray, theta_deg: np.ndarray) -> np.ndarray:
    """The unit tangent zeta in inertial components, shape (P, 3): the first row of C (II.14),
    (cos theta cos phi, cos theta sin phi, -sin theta)."""
    phi, theta = np.radians(np.asarray(phi_deg, dtype=float)), np.radians(np.asarray(theta_deg, dtype=float))
    return np.column_stack([np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), -np.sin(theta)])


def closest_approach_to_z(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For unit vectors a, b (P, 3): the least |cos theta| = sqrt(1 - t_z^2) (the sine of the angle
    to the z axis) on the shorter great-circle arc from a to b, and where on it (fraction of the
    arc's angle, in [0, 1]), each shape (P,).

    On the great circle with unit normal n the closest points to +-z are +-(z - (z.n) n)
    normalised, at distance asin|z.n|; the arc's minimum is there when that point lies on the arc,
    else at an end."""
    ends_a, ends_b = np.hypot(a[:, 0], a[:, 1]), np.hypot(b[:, 0], b[:, 1])   # not sqrt(1 - t_z^2): exact near z
    best = np.minimum(ends_a, ends_b)
    fraction = np.where(ends_b < ends_a, 1.0, 0.0)
    if not (a[:, 2].any() or b[:, 2].any()):
        # both in the x-y plane (a planar run: theta = 0 exactly): the arcs' normals are +-z, whose
        # feet below vanish, so no foot is on an arc and the ends are the answer
        return best, fraction
    normal = np.cross(a, b)
    size = np.linalg.norm(normal, axis=1)
    arc = np.arctan2(size, np.einsum("ij,ij->i", a, b))
    ok = size > 1e-15
    n = np.where(ok[:, None], normal / np.where(ok, size, 1.0)[:, None], 0.0)
    foot = np.array([0.0, 0.0, 1.0]) - n[:, 2:3] * n
    foot_size = np.linalg.norm(foot, axis=1)
    for sign in (1.0, -1.0):
        p = sign * foot / np.where(foot_size > 0, foot_size, 1.0)[:, None]
        to_p = np.arctan2(np.linalg.norm(np.cross(a, p), axis=1), np.einsum("ij,ij->i", a, p))
        from_p = np.arctan2(np.linalg.norm(np.cross(p, b), axis=1), np.einsum("ij,ij->i", p, b))
        on_arc = ok & (foot_size > 0) & (np.abs(to_p + from_p - arc) <= 1e-9 * np.maximum(arc, 1.0))
        inside = np.abs(n[:, 2])
        better = on_arc & (inside < best)
        best = np.where(better, inside, best)
        fraction = np.where(better, to_p / np.where(arc > 0, arc, 1.0), fraction)
    return best, fraction


#: Margin of :func:`_may_pass_below` on |cos theta| (a sine, at most 1): far above the round-off of
#: both sides (~1e-16) and above what closest_approach_to_z's test of a foot on the arc, to 1e-9 rad
#: of the arc's ends, can move its answer below the arc's true least value.
PASSAGE_MARGIN = 1e-6


def _may_pass_below(a: np.ndarray, b: np.ndarray, value: float) -> np.ndarray:
    """The points (indices, increasing) whose arc from the tangent a to b (P, 3) may come closer to
    the z axis than ``value`` (a |cos theta|): all others provably do not, so
    :func:`closest_approach_to_z` on these alone finds the same least value where it is below.

    The angular distance delta(p) = asin |(p_x, p_y)| from p to the nearer of +-z is 1-Lipschitz on
    the sphere, so on the arc it is at least max(delta(a), delta(b)) - arc, the arc's angle
    2 asin(|b - a| / 2); a point is kept unless the sine of that bound exceeds ``value`` by
    PASSAGE_MARGIN."""
    delta = np.arcsin(np.minimum(np.maximum(np.hypot(a[:, 0], a[:, 1]), np.hypot(b[:, 0], b[:, 1])), 1.0))
    arc = 2.0 * np.arcsin(np.minimum(0.5 * np.linalg.norm(b - a, axis=1), 1.0))
    bound = np.sin(np.clip(delta - arc, 0.0, 0.5 * np.pi))
    return np.flatnonzero(bound <= value + PASSAGE_MARGIN)


class Recorder:
    """The observer of a run (see the module docstring).

    Parameters
    ----------
    quantities : callable (w (N, P), v (N, P), t) -> dict of (P,)
        The engineering quantities of a state with its rates at the points ``s``
        (:meth:`analysis.simulation.DynamicSetup.quantities`).
    s : ndarray, shape (P,)
    curvature_at : sequence of float
        Arc lengths of the curvature channels (m), read by ``curvature_reader``.
    snapshot_times : sequence of float
        Output times near which shapes are kept.
    keep : bool
        Also keep every state and quantity at every output time in memory.
    sink : callable (t, w, quantities), optional
        Receives every output (the netCDF writer).
    sea : callable (t, x (P,), z (P,)) -> eta (P,), optional
        The sea surface (:func:`analysis.sea_surface.surface_elevation`): its elevation over the
        points' instantaneous plan positions joins the quantities (``eta``, and ``eta_hangoff``
        over the last point, the top end) and the channels.
    touchdown : callable (t, w, v) -> (s, curvature) or None, optional
        The touchdown reader (:func:`analysis.touchdown_series.touchdown_reader`).
    curvature_reader : callable (t, w, v) -> (Q,), optional
        The curvature at the ``curvature_at`` points on the state's collocation polynomial
        (:func:`analysis.touchdown_series.point_curvature_reader`); without it the nearest point's.
    extreme_reader : callable (name, t, w, v, largest) -> (value, s), optional
        The extreme of a tracked quantity along the riser on a state's collocation polynomial
        (:func:`analysis.touchdown_series.extreme_reader`).  With it, the state of each extreme's
        record time is kept (a copy, replaced at each new record) and :meth:`recording` reads the
        extreme there on the polynomial: the place and value between the points, at the time
        the points found (the time's own accuracy is the integrator's); without it the points'.
    user_states : callable w (N, P) -> (N, P), optional
        The states as the sink writes them and ``keep`` keeps them: a scene solved turned
        (:func:`analysis.plan_turn.user_states`) has them in the scene's axes; default as they are.
    """

    def __init__(self, quantities: Callable, s: np.ndarray, curvature_at: Sequence[float] = (),
                 snapshot_times: Sequence[float] = (), keep: bool = True, sink: Callable | None = None,
                 sea: Callable | None = None, touchdown: Callable | None = None,
                 curvature_reader: Callable | None = None, extreme_reader: Callable | None = None,
                 user_states: Callable | None = None):
        self._quantities, self.s = quantities, np.asarray(s, dtype=float)
        # the states as written and kept: in the scene's axes (analysis.plan_turn.user_states)
        self._user_states = user_states or (lambda w: w)
        self._sea, self._touchdown, self._curvature_reader = sea, touchdown, curvature_reader
        self._extreme_reader = extreme_reader
        self._record_states: dict[str, tuple] = {}     # key -> (name, largest, t, w, v) of its record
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
        self._previous_t, self._previous_tangent = 0.0, None

    # --------------------------------------------------------------- feeding
    def _track(self, t: float, q: dict, w: np.ndarray | None = None, v: np.ndarray | None = None,
               only: Sequence[str] | None = None) -> None:
        """Envelopes and extremes of the quantities ``q`` at t (of :data:`TRACKED`, or of ``only``)."""
        if "theta_deg" in q and only is None:
            # closeness to the Euler-angle singularity (II.48, II.50 divide by cos theta), at the
            # recorded states and on the way between them: of the model's angles (a scene solved
            # turned, analysis.plan_turn, reports its angles in the scene's axes)
            phi, theta = q.get("model_phi_deg", q["phi_deg"]), q.get("model_theta_deg", q["theta_deg"])
            self._extreme("min_cos_theta", t, np.abs(np.cos(np.radians(theta))), largest=False)
            tangent = unit_tangent(phi, theta)
            if self._previous_tangent is not None and t > self._previous_t:
                self._passage(self._previous_t, t, self._previous_tangent, tangent)
            self._previous_t, self._previous_tangent = float(t), tangent
        for name in TRACKED:
            if name not in q or (only is not None and name not in only):
                continue
            values = np.asarray(q[name], dtype=float)
            if name not in self.env_min:
                self.env_min[name], self.env_max[name] = values.copy(), values.copy()
            else:
                np.minimum(self.env_min[name], values, out=self.env_min[name])
                np.maximum(self.env_max[name], values, out=self.env_max[name])
            if self._extreme(f"max_{name}", t, values, largest=True):
                self._keep_record(f"max_{name}", name, True, t, w, v)
            if name == "T":
                if self._extreme("min_T", t, values, largest=False):
                    self._keep_record("min_T", name, False, t, w, v)
                # the end tensions' extremes at every step too (a peak between two outputs counts)
                for end, j in (("top", -1), ("bottom", 0)):
                    one = values[j:j + 1] if j >= 0 else values[j:]
                    self._extreme(f"max_{end}_T", t, one, largest=True, at=j)
                    self._extreme(f"min_{end}_T", t, one, largest=False, at=j)

    def _passage(self, t0: float, t1: float, a: np.ndarray, b: np.ndarray) -> None:
        """The least |cos theta| on the way from the tangents a to b (P, 3) between two recorded
        times, the way taken as the shorter great-circle arc: a tangent that turns past the z axis
        between two steps, where neither end state is near it, is still seen (its Euler angles then
        jump by pi).  The time is interpolated along the arc."""
        old = self.extremes.get("min_cos_theta")
        planar = not (a[:, 2].any() or b[:, 2].any())   # closest_approach_to_z reads the ends alone
        points = np.arange(len(a)) if old is None or planar else _may_pass_below(a, b, old["value"])
        closest, fraction = closest_approach_to_z(a[points], b[points])
        if closest.size:
            k = int(np.argmin(closest))
            j = int(points[k])
            if old is None or closest[k] < old["value"]:
                self.extremes["min_cos_theta"] = {"value": float(closest[k]), "s_m": float(self.s[j]),
                                                  "t_s": float(t0 + fraction[k] * (t1 - t0))}

    def _extreme(self, key: str, t: float, values: np.ndarray, largest: bool, at: int | None = None) -> bool:
        """Keep the largest (smallest) of ``values`` (P,) -- or of the one value at point ``at`` -- with
        its place and time; whether it is a new record."""
        j = int(np.argmax(values) if largest else np.argmin(values))
        point = j if at is None else at
        old = self.extremes.get(key)
        if old is None or (values[j] > old["value"] if largest else values[j] < old["value"]):
            self.extremes[key] = {"value": float(values[j]), "s_m": float(self.s[point]), "t_s": float(t)}
            return True
        return False

    def _keep_record(self, key: str, name: str, largest: bool, t: float, w, v) -> None:
        """The state of ``key``'s new record time, for :meth:`_refined_extremes`."""
        if self._extreme_reader is not None and w is not None:
            self._record_states[key] = (name, largest, float(t), np.array(w), np.array(v))

    def _refined_extremes(self) -> dict:
        """The extremes, each tracked one read on its record state's collocation polynomial (the
        points' value is one of the polynomial's, so the refined one is at least as extreme)."""
        out = dict(self.extremes)
        for key, (name, largest, t, w, v) in self._record_states.items():
            value, s_at = self._extreme_reader(name, t, w, v, largest)
            old = out[key]
            if np.isfinite(value) and (value >= old["value"] if largest else value <= old["value"]):
                out[key] = {**old, "value": float(value), "s_m": float(s_at)}
        return out

    def output(self, t: float, w: np.ndarray, v: np.ndarray) -> None:
        """One output time: channels, envelopes, snapshots, the sink and (``keep``) memory."""
        q = self._quantities(w, v, t)
        if not self.times:
            self.static = {k: np.array(q[k], dtype=float) for k in (*TRACKED, "x", "y", "z") if k in q}
        self.times.append(float(t))
        T, x, y, z = q["T"], q["x"], q["y"], q["z"]
        row = {"top_T_N": T[-1], "bottom_T_N": T[0], "top_x_m": x[-1], "top_y_m": y[-1], "top_z_m": z[-1]}
        read = self._curvature_reader(t, w, v) if self._curvature_reader is not None and self._curvature_points \
            else [q["curvature"][j] for _, j in self._curvature_points]
        for (at, _), value in zip(self._curvature_points, read):
            row[f"curvature_at_{at:g}m_per_m"] = value
        q = {**q, **self._beside(t, w, v, q, row)}
        for k, value in row.items():
            self.channels.setdefault(k, array.array("d")).append(float(value))
        self._track(t, q, w, v)
        if self._snapshot_times and t >= self._snapshot_times[0] - 1e-12:
            self._snapshot_times.pop(0)
            self.snapshots.append((float(t), np.array(x), np.array(y), np.array(z)))
        if self.sink is not None or self.keep:
            w = self._user_states(w)
        if self.sink is not None:
            self.sink(t, w, q)
        if self.keep:
            self.states.append(np.array(w))
            for k, value in q.items():
                if k != "s":
                    self.history.setdefault(k, []).append(np.array(value, dtype=float))

    def _beside(self, t: float, w: np.ndarray, v: np.ndarray, q: dict, row: dict) -> dict:
        """The wave elevation and the touchdown at an output time: their channels into ``row``,
        their netCDF quantities returned."""
        extra = {}
        if self._sea is not None:
            eta = np.asarray(self._sea(t, q["x"], q["z"]), dtype=float)
            extra[ELEVATION], extra[HANGOFF_ELEVATION] = eta, float(eta[-1])
            row[HANGOFF_CHANNEL] = eta[-1]
        if self._touchdown is not None:
            found = self._touchdown(t, w, v)
            values = found if found is not None else (float("nan"), float("nan"))
            for channel, value in zip((TOUCHDOWN_S, TOUCHDOWN_CURVATURE), values):
                row[channel] = value
                extra[TOUCHDOWN_VARIABLES[channel]] = float(value)
        return extra

    def step(self, t: float, w: np.ndarray, v: np.ndarray) -> None:
        """One accepted step: only the envelopes and extremes (the peaks between outputs)."""
        self.step_quantities(t, w, v)

    def step_quantities(self, t: float, w: np.ndarray, v: np.ndarray) -> dict:
        """:meth:`step`, returning the step's quantities (for a guard that reads them)."""
        q = self._quantities(w, v, t)
        self._track(t, q, w, v)
        return q

    def quantities_at(self, t: float, w: np.ndarray, v: np.ndarray) -> dict:
        """The engineering quantities of a step's state, not recorded (:meth:`track_step` records them)."""
        return self._quantities(w, v, t)

    def track_step(self, t: float, q: dict, w: np.ndarray, v: np.ndarray, only: Sequence[str] | None = None) -> None:
        """Record a step's quantities ``q`` (:meth:`quantities_at`): the envelopes and extremes of
        every tracked quantity, or of those in ``only``."""
        self._track(t, q, w, v, only)

    # ---------------------------------------------------------------- result
    def recording(self) -> Recording:
        return Recording(self.s, np.array(self.times, dtype=float),
                         {k: np.array(v, dtype=float) for k, v in self.channels.items()},
                         self.static, self.env_min, self.env_max, self._refined_extremes(), list(self.snapshots))

    def kept(self, n_states: int) -> tuple[np.ndarray | None, dict | None]:
        """(states (K, N, P), history {name: (K, P)}) when kept, else (None, None)."""
        if not self.keep:
            return None, None
        states = np.array(self.states) if self.states else np.empty((0, n_states, len(self.s)))
        return states, {k: np.array(v) for k, v in self.history.items()}


def beside_variables(scene, touchdown: bool) -> dict[str, dict]:
    """The netCDF variables recorded beside the states and quantities
    (:class:`analysis.timeseries_file.TimeSeriesFile`'s ``extra``): the wave elevation when the
    scene has waves, the touchdown's series when ``touchdown`` (a touchdown reader runs)."""
    from .sea_surface import elevation_variables
    from .touchdown_series import touchdown_variables

    out = dict(elevation_variables(scene) or {})
    if touchdown:
        out.update(touchdown_variables())
    return out
