"""Work-precision benchmark of the static solvers on the scenes (run: ``riser bench statics``).

What is benchmarked
-------------------
The static problem of each scene in :data:`SCENES` -- ``scenes/steel_catenary_riser.toml``
(one 1800 m segment, 1000 m water, touchdown on a linear-elastic seabed) and
``scenes/lazy_wave.toml`` (three segments, a net-buoyant middle section, the
seabed) -- exactly as :func:`analysis.solve_scene` first hands it to
the solver: the :class:`~solvers.problem.StaticProblem` of
:func:`analysis.build_problem` (the on-demand planar variant with
seabed contact, the scene's end conditions with their analytic Jacobians) and
its initial guess.  Neither scene has a current or a sea-surface switch, so
``solve_scene`` makes no refreshes and this solve is the whole solve.

Solvers, driven by the same generated ``rhs`` and analytic ``jac``:

* :func:`solvers.collocation.solve_static` at orders 4, 6, 8, 10, 12 (Lobatto IIIA;
  the speed ratio is taken against whichever order is fastest at the target);
* ``scipy.integrate.solve_bvp`` (4th-order collocation) through
  :class:`StackedBVP`: segment k of [s0_k, s1_k] is mapped to t in [0, 1]
  (s = s0_k + t L_k), the S segment states are stacked into one vector of N S
  states, ``dY_k/dt = L_k f(s, Y_k; p_k(s))``, and the continuity (or moment
  continuity, as in :class:`~solvers.collocation.Discretization`) at the S - 1
  joins becomes (S - 1) N extra boundary conditions; seabed contact is the
  generated model's own load.  ``fun_jac`` is the generated ``jac``
  block-diagonally, ``bc_jac`` analytic (the scene's BC Jacobians and the
  linear join rows).  On one t grid for all segments, refining one segment
  refines them all: that is what a multi-point problem costs solve_bvp.
  solve_bvp works in scaled states z = w / scale (the guess's state scales,
  the same yardstick solve_static uses inside), because its tolerance bounds
  residuals relative to 1 + |f|: in SI units tensions of ~1e6 N would need
  residuals of ~tol N, below their round-off on fine meshes, and it stalls
  (measured on the SCR: relative residual stuck at ~1e-4 beyond 6000 nodes).

Both start from the scene's initial guess on the same initial mesh:
:data:`INITIAL_INTERVALS` equal intervals per segment (the same t grid in every
segment, so the two meshes are the same points of s).

Error and reference
-------------------
Error of a run: ``max |Omega_eta - Omega_ref| / max |Omega_ref|`` over the
run's own mesh points (the curvature, where both schemes have their full order).
Reference (:class:`Reference`): ``solve_static`` at order :data:`REFERENCE_ORDER`
with tol :data:`REFERENCE_TOL`, re-solved without adaptation on its own mesh with
every interval split into :data:`REFERENCE_SPLIT`.  Another solver's mesh
points fall between the reference's mesh points, where the order-10 collocation
polynomial is accurate only to its stage order K + 1 = 7: the split makes that
error ~4^7 = 1.6e4 times smaller, and it is measured -- ``dense_accuracy`` is the
largest difference from the re-solve with half the splits at 5 Gauss points of
every interval, which is the coarser one's error and so bounds the reference's.
It is printed: errors near it are not resolved, errors well above it are.

Time: best of :data:`REPEATS` wall-clock runs, in rounds over all runs of a scene
(every solver sees the same machine load; a run over :data:`LONG_RUN` s is timed
once).  Printed: the table, and the speed ratios at a curvature error of
:data:`TARGET_ERROR` -- at equal accuracy (time_to_reach on each
work-precision curve, interpolated, and the fastest runs that reached it).  A
solve_bvp failure (mesh limit :data:`BVP_MAX_NODES`) is a data point, not a
crash.  Written to ``results/bench_statics.json``.  Nothing here asserts on time.
"""
from __future__ import annotations

import platform
import time
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import scipy
from scipy.integrate import solve_bvp

import analysis
from analysis.jsonio import to_json
from solvers.collocation import MOMENT_RIGIDITY, segment_values, solve_static, state_scales

from ..records import ROOT

RESULTS = Path("results") / "bench_statics.json"
SCENES = ("steel_catenary_riser", "lazy_wave")
#: Requested tolerances, 1e-4 ... 1e-10 in half decades (the time to a given
#: accuracy is read off the curve, not off one run).
TOLERANCES = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10)
#: solve_bvp's tolerances: its tol bounds the collocation residual relative to
#: 1 + |f| (in the scaled states), a stricter measure than solve_static's error
#: estimate, so the same curvature errors come at looser tols (measured: tol 1e-4
#: already gives ~1e-7 on the lazy wave).  Its curve stops after a failure or once
#: its error is below BVP_STOP_ERROR (runs there take minutes on the lazy wave and
#: say nothing more about the time to TARGET_ERROR).
BVP_TOLERANCES = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8)
BVP_STOP_ERROR = 1e-9
#: solve_bvp's mesh limit: a run that needs more fails (status 1) after ~10-20 s
#: instead of minutes (the SCR at tol 3e-8 grows past 5000 nodes and keeps
#: doubling); it keeps the whole benchmark under ~4 minutes.
BVP_MAX_NODES = 10000
#: Every order the solver offers from 4 up: which is fastest depends on the scene
#: and, where several are close, on the run (measured in four runs: 4, 6 or 12 on
#: the SCR, 6 or 12 on the lazy wave).
ORDERS = (4, 6, 8, 10, 12)
REPEATS = 3
LONG_RUN = 3.0          # s: a run this long is timed once
TARGET_ERROR = 1e-8     # relative curvature error of the speed ratio
TARGET_SPEEDUP = 10.0   # the target: solve_static at least 10x faster than solve_bvp there
#: Intervals per segment of the common initial mesh: from 8 or 16 per segment
#: solve_bvp stops on the lazy wave with a singular Jacobian (its Newton leaves
#: the physical branch), and solve_static at order 4 fails Newton on its first
#: refined mesh from 8; 32 is the coarsest tried from which every solver starts.
INITIAL_INTERVALS = 32
#: solve_static's mesh limit here: far beyond what any run needs (order 4 at
#: tol 1e-10 on the lazy wave: ~5700 nodes).
COLLOCATION_MAX_NODES = 40000
REFERENCE_ORDER, REFERENCE_TOL = 10, 1e-12
#: Every interval of the reference mesh is split into this many for the dense
#: reference (its between-node error falls by ~REFERENCE_SPLIT^7).
REFERENCE_SPLIT = 4
CURVATURE = "Omega_eta"
BVP = "scipy solve_bvp"


def collocation_name(order: int) -> str:
    return f"solve_static order {order}"


# --------------------------------------------------------------------------- #
# the problems                                                                #
# --------------------------------------------------------------------------- #
def scene_setup(name: str) -> analysis.SceneProblem:
    """The SceneProblem of ``scenes/<name>.toml`` (build_problem: problem and guess)."""
    return analysis.build_problem(analysis.load_scene(ROOT / "scenes" / f"{name}.toml"))


def initial_t(intervals: int = INITIAL_INTERVALS) -> np.ndarray:
    """The common initial grid of t in [0, 1], shape (intervals + 1,)."""
    return np.linspace(0.0, 1.0, intervals + 1)


def segment_mesh(problem, t: np.ndarray) -> np.ndarray:
    """The s mesh (joins once) of the t grid on every segment, shape (S (len(t) - 1) + 1,)."""
    parts = [seg.s0 + t * (seg.s1 - seg.s0) for seg in problem.segments]
    return np.concatenate([parts[0]] + [p[1:] for p in parts[1:]])


class StackedBVP:
    """A multi-segment StaticProblem as one two-point problem on t in [0, 1] for solve_bvp.

    Y = (w_0, ..., w_{S-1}) stacked, shape (N S, M); segment k at s = s0_k + t L_k.

    Parameters
    ----------
    problem : StaticProblem
        Its ``source`` terms are not supported (the scenes have none).
    scale : ndarray, shape (N,), optional
        Work in scaled states z = w / scale (the same diagonal scaling solve_static
        applies inside): solve_bvp's tolerance bounds residuals relative to
        1 + |f|, so in SI units it would ask tensions of ~1e6 N for an absolute
        residual ~tol N, below their round-off eps T / h on fine meshes (with
        no scaling solve_bvp stalls at a relative residual ~1e-4 on the SCR).
        Default: no scaling (ones).
    """

    def __init__(self, problem, scale: np.ndarray | None = None):
        if problem.source is not None or any(getattr(seg, "source", None) is not None
                                             for seg in problem.segments):
            raise ValueError("StackedBVP: problems with source terms are not supported")
        self.problem = problem
        self.module = m = problem.module
        self.N = len(m.STATES)
        self.S = len(problem.segments)
        self.scale = np.ones(self.N) if scale is None else np.asarray(scale, dtype=float)
        if self.scale.shape != (self.N,) or not np.all(self.scale > 0):
            raise ValueError(f"scale: expected {self.N} positive numbers, got {scale!r}")
        self._ratio = self.scale[None, :] / self.scale[:, None]   # D^-1 J D
        self.s0 = np.array([seg.s0 for seg in problem.segments], dtype=float)
        self.lengths = np.array([seg.s1 - seg.s0 for seg in problem.segments], dtype=float)
        self.names = tuple(m.PARAMS)
        self.defaults = dict(getattr(m, "PARAM_DEFAULTS", {}))
        # join rows: c_left w_left - c_right w_right, c = rigidity / mean for moment states
        N, S = self.N, self.S
        self.join_left = np.ones((S - 1, N))
        self.join_right = np.ones((S - 1, N))
        if problem.moment_continuity:
            for i, state in enumerate(m.STATES):
                rigidity = MOMENT_RIGIDITY.get(state)
                if rigidity is None or rigidity not in self.names:
                    continue
                for k in range(S - 1):
                    left = float(np.asarray(self._params(k, np.array([problem.segments[k].s1]))[rigidity]).ravel()[0])
                    right = float(np.asarray(self._params(k + 1, np.array([problem.segments[k + 1].s0]))[rigidity]).ravel()[0])
                    mean = 0.5 * (left + right)
                    self.join_left[k, i], self.join_right[k, i] = left / mean, right / mean

    def _params(self, k: int, s: np.ndarray) -> dict:
        return segment_values(self.problem.segments[k], s, self.names, self.defaults)

    def s_of(self, k: int, t: np.ndarray) -> np.ndarray:
        return self.s0[k] + self.lengths[k] * t

    def fun(self, t: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """dY/dt, shape (N S, M) for t (M,), Y (N S, M)."""
        N, D = self.N, self.scale[:, None]
        out = np.empty_like(Y)
        for k in range(self.S):
            s = self.s_of(k, t)
            out[k * N:(k + 1) * N] = (self.lengths[k] / D) * self.module.rhs(s, D * Y[k * N:(k + 1) * N],
                                                                              self._params(k, s))
        return out

    def fun_jac(self, t: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """d(dY/dt)/dY, shape (N S, N S, M): the generated jac block-diagonally."""
        N, D = self.N, self.scale[:, None]
        out = np.zeros((N * self.S, N * self.S, len(t)))
        for k in range(self.S):
            s = self.s_of(k, t)
            J = self.module.jac(s, D * Y[k * N:(k + 1) * N], self._params(k, s))
            out[k * N:(k + 1) * N, k * N:(k + 1) * N] = (self.lengths[k] * self._ratio)[:, :, None] * J
        return out

    def bc(self, ya: np.ndarray, yb: np.ndarray) -> np.ndarray:
        """The N scene conditions on (w_0(0), w_{S-1}(1)), then N per join; shape (N S,)."""
        N = self.N
        wa, wb = self.scale * ya[:N], self.scale * yb[(self.S - 1) * N:]
        out = [np.array([float(bc.residual(wa, wb)) for bc in self.problem.bcs])]
        for k in range(self.S - 1):
            out.append(self.join_left[k] * yb[k * N:(k + 1) * N] - self.join_right[k] * ya[(k + 1) * N:(k + 2) * N])
        return np.concatenate(out)

    def bc_jac(self, ya: np.ndarray, yb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(d bc / d ya, d bc / d yb), each (N S, N S), analytic."""
        N, S = self.N, self.S
        wa, wb = self.scale * ya[:N], self.scale * yb[(S - 1) * N:]
        dA, dB = np.zeros((N * S, N * S)), np.zeros((N * S, N * S))
        for r, bc in enumerate(self.problem.bcs):
            ga, gb = bc.jacobian(wa, wb)
            dA[r, :N] = np.asarray(ga, dtype=float) * self.scale
            dB[r, (S - 1) * N:] = np.asarray(gb, dtype=float) * self.scale
        for k in range(S - 1):
            rows = N + k * N + np.arange(N)
            dB[rows, k * N + np.arange(N)] = self.join_left[k]
            dA[rows, (k + 1) * N + np.arange(N)] = -self.join_right[k]
        return dA, dB

    def stack(self, w_of_s: Callable[[np.ndarray], np.ndarray], t: np.ndarray) -> np.ndarray:
        """Stacked scaled Y (N S, M) of a function s (M,) -> w (N, M) on the t grid."""
        return np.concatenate([np.asarray(w_of_s(self.s_of(k, t)), dtype=float) / self.scale[:, None]
                               for k in range(self.S)])

    def unstack(self, t: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s (S M,), w (N, S M) unscaled, segment (S M,)) of a stacked solution, segment after segment."""
        N = self.N
        s = np.concatenate([self.s_of(k, t) for k in range(self.S)])
        w = np.concatenate([self.scale[:, None] * Y[k * N:(k + 1) * N] for k in range(self.S)], axis=1)
        seg = np.repeat(np.arange(self.S), len(t))
        return s, w, seg


# --------------------------------------------------------------------------- #
# the runs                                                                    #
# --------------------------------------------------------------------------- #
def run_collocation(setup: analysis.SceneProblem, tol: float, order: int, t0: np.ndarray | None = None) -> dict:
    """solve_static from the scene's guess on the common initial mesh: curvature at its mesh points."""
    t0 = initial_t() if t0 is None else t0
    problem = setup.problem
    result = solve_static(problem, setup.guess_function(), tol=tol, order=order,
                          initial_mesh=segment_mesh(problem, t0), max_nodes=COLLOCATION_MAX_NODES)
    disc = result.discretization
    idx = disc.mesh_point_indices
    i = setup.module.STATE_INDEX[CURVATURE]
    return {"success": bool(result.success), "message": result.message, "nodes": int(result.n_nodes),
            "unknowns": int(disc.n), "s": disc.s[idx], "segment": disc.segment_of_point[idx],
            "omega": result.w[i, idx]}


def guess_scale(setup: analysis.SceneProblem) -> np.ndarray:
    """Per-state scale (N,) of the scene's guess: :func:`solvers.collocation.state_scales`
    (largest magnitude, floored within each SI unit), solve_static's own yardstick."""
    s_nodes, w_nodes = setup.guess
    units = [getattr(setup.module, "STATE_UNITS", {}).get(n, n) for n in setup.module.STATES]
    return state_scales(np.asarray(w_nodes, dtype=float), units)


def run_solve_bvp(setup: analysis.SceneProblem, tol: float, t0: np.ndarray | None = None,
                  max_nodes: int = BVP_MAX_NODES) -> dict:
    """scipy.integrate.solve_bvp on the stacked problem, same guess and initial mesh."""
    t0 = initial_t() if t0 is None else t0
    bvp = StackedBVP(setup.problem, guess_scale(setup))
    sol = solve_bvp(bvp.fun, bvp.bc, t0, bvp.stack(setup.guess_function(), t0), fun_jac=bvp.fun_jac,
                    bc_jac=bvp.bc_jac, tol=tol, max_nodes=max_nodes)
    s, w, seg = bvp.unstack(sol.x, sol.y)
    i = setup.module.STATE_INDEX[CURVATURE]
    return {"success": bool(sol.success), "message": str(sol.message), "nodes": int(len(sol.x)),
            "unknowns": int(sol.y.size), "s": s, "segment": seg, "omega": w[i], "status": int(sol.status)}


def timed(fn, *args, repeats: int = REPEATS):
    """(best wall time, best CPU time of this process, last output) of ``repeats`` runs;
    a run over LONG_RUN s is not repeated.  CPU time (``time.process_time``) is
    printed beside the wall time: on a shared machine it does not count the time
    the process waits for a core, so its ratios are the steadier ones."""
    best, best_cpu, out = np.inf, np.inf, None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn(*args)
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
        if best > LONG_RUN:
            break
    return best, best_cpu, out


# --------------------------------------------------------------------------- #
# the reference                                                               #
# --------------------------------------------------------------------------- #
class Reference:
    """Curvature of a tight order-10 solution at any points (see the module docstring).

    ``result``: solve_static at REFERENCE_ORDER, tol REFERENCE_TOL (adaptive).
    ``fine``: the same scheme re-solved on that mesh with every interval split
    into REFERENCE_SPLIT, without adaptation; its dense output (stage order K + 1
    = 7 between mesh points, 2K - 2 = 10 at them) is what the runs are compared
    with.  ``dense_accuracy`` bounds its error: the largest difference from the
    re-solve with half as many splits, at the Gauss points of every fine
    interval, relative to max |Omega| -- the error of the coarser one, so about
    2^7 times the fine one's own.
    """

    def __init__(self, setup: analysis.SceneProblem):
        self.setup = setup
        self.problem = setup.problem
        self.index = setup.module.STATE_INDEX[CURVATURE]
        self.result = solve_static(self.problem, setup.guess_function(), tol=REFERENCE_TOL,
                                   order=REFERENCE_ORDER, max_nodes=100000)
        if not self.result.success:
            raise RuntimeError(f"reference solve failed: {self.result.message}")
        self.scale = float(np.max(np.abs(self.result.w[self.index])))
        self.nodes = int(self.result.n_nodes)
        self.estimate = float(self.result.error_estimate)
        self.fine = self._split_solve(REFERENCE_SPLIT)
        half = self._split_solve(REFERENCE_SPLIT // 2)
        disc = self.fine.discretization
        gauss = 0.5 * (np.polynomial.legendre.leggauss(5)[0] + 1.0)
        probe = (disc.interval_left[:, None] + disc.h[:, None] * gauss[None, :]).ravel()
        seg = np.repeat(disc.interval_segment, len(gauss))
        self.dense_accuracy = float(np.max(np.abs(self._at(self.fine, probe, seg) - self._at(half, probe, seg)))
                                    / self.scale)
        self.fine_nodes = int(self.fine.n_nodes)

    def _split_solve(self, pieces: int):
        meshes = [np.asarray(m) for m in self.result.discretization.segment_meshes]
        t = np.arange(pieces) / pieces
        parts = [np.append((x[:-1, None] + np.diff(x)[:, None] * t).ravel(), x[-1]) for x in meshes]
        mesh = np.concatenate([parts[0]] + [p[1:] for p in parts[1:]])
        out = solve_static(self.problem, self.result, tol=REFERENCE_TOL, order=REFERENCE_ORDER,
                           initial_mesh=mesh, adapt=False)
        if not out.success:
            raise RuntimeError(f"reference re-solve failed: {out.message}")
        return out

    def _at(self, result, s_points: np.ndarray, segment: np.ndarray) -> np.ndarray:
        out = np.empty(len(s_points))
        for k in np.unique(segment):
            sel = segment == k
            out[sel] = result.sol.on_segment(int(k), s_points[sel])[self.index]
        return out

    def omega_at(self, s_points: np.ndarray, segment: np.ndarray) -> np.ndarray:
        """Omega (rad/m) at points ``s_points`` (M,) of segments ``segment`` (M,)."""
        return self._at(self.fine, s_points, segment)

    def error(self, run: dict) -> float:
        """max |Omega_run - Omega_ref| / max |Omega_ref| at the run's mesh points."""
        return float(np.max(np.abs(run["omega"] - self.omega_at(run["s"], run["segment"]))) / self.scale)


# --------------------------------------------------------------------------- #
# reading the curves                                                          #
# --------------------------------------------------------------------------- #
def time_to_reach(rows: Sequence[dict], target: float) -> tuple[float, float]:
    """Time a solver needs for an error <= target, read off its work-precision curve.

    Parameters
    ----------
    rows : sequence of dict
        Runs with keys ``success``, ``error``, ``time``, in order of decreasing tol.

    Returns
    -------
    (interpolated, measured) : tuple of float
        Between the last successful run with error > target and the next with
        error <= target, log(time) interpolated linearly in log(error);
        measured: the least time of the runs that reached the target.  Both inf
        when no run reached it; interpolated = measured when the first
        successful run already did.
    """
    ok = [r for r in rows if r["success"] and np.isfinite(r["error"]) and r["error"] > 0]
    reached = [r["time"] for r in ok if r["error"] <= target]
    measured = min(reached) if reached else float("inf")
    for a, b in zip(ok[:-1], ok[1:]):
        if a["error"] > target >= b["error"]:
            f = np.log(target / a["error"]) / np.log(b["error"] / a["error"])
            return float(np.exp(np.log(a["time"]) + f * (np.log(b["time"]) - np.log(a["time"])))), measured
    return measured, measured


# --------------------------------------------------------------------------- #
# the benchmark                                                               #
# --------------------------------------------------------------------------- #
def solver_runs(setup: analysis.SceneProblem, orders: Sequence[int] = ORDERS) -> list[tuple[str, Callable]]:
    runs = [(collocation_name(o), lambda tol, o=o: run_collocation(setup, tol, o)) for o in orders]
    return runs + [(BVP, lambda tol: run_solve_bvp(setup, tol))]


def benchmark_scene(name: str, tolerances: Sequence[float] = TOLERANCES, orders: Sequence[int] = ORDERS,
                    repeats: int = REPEATS, echo: Callable[[str], None] = lambda line: None,
                    bvp_tolerances: Sequence[float] = BVP_TOLERANCES) -> dict:
    """Work-precision data of one scene: every solver over ``tolerances``.

    Returns
    -------
    dict
        ``scene``, ``variant``, ``segments``, ``reference`` (order, tol, nodes,
        estimate, max |Omega|), ``runs`` (per solver, per tol: tol, error, time,
        nodes, unknowns, success, message), ``time_to_target`` and ``speedup``
        (see :func:`speedups`).
    """
    setup = scene_setup(name)
    t0 = time.perf_counter()
    ref = Reference(setup)
    echo(f"scene {name}: variant {setup.variant} ({len(setup.module.STATES)} states), "
         f"{len(setup.problem.segments)} segment(s), guess: {setup.estimate.method}")
    echo(f"  reference: order {REFERENCE_ORDER}, tol {REFERENCE_TOL:g}: {ref.nodes} nodes (estimate "
         f"{ref.estimate:.1e}), re-solved with every interval split in {REFERENCE_SPLIT}: {ref.fine_nodes} nodes, "
         f"dense-output accuracy <= {ref.dense_accuracy:.1e}; {time.perf_counter() - t0:.2f} s; "
         f"max |{CURVATURE}| = {ref.scale:.6e} rad/m")
    runs: dict[str, list[dict]] = {}
    timers = []   # (row, run, tol): re-timed in the later rounds
    # round 1: every run once (errors, the solve_bvp stop rule)
    for solver, run in solver_runs(setup, orders):
        rows = runs[solver] = []
        for tol in (bvp_tolerances if solver == BVP else tolerances):
            seconds, cpu, out = timed(run, tol, repeats=1)
            err = ref.error(out) if out["success"] else float("nan")
            rows.append({"tol": tol, "error": err, "time": seconds, "cpu_time": cpu, "nodes": out["nodes"],
                         "unknowns": out["unknowns"], "success": out["success"], "message": out["message"]})
            timers.append((rows[-1], run, tol))
            if solver == BVP and (not out["success"] or err <= BVP_STOP_ERROR):
                break
    # rounds 2..repeats: all runs again, interleaved, so that every solver sees the
    # same machine load; the best time of each is kept
    for _ in range(repeats - 1):
        for row, run, tol in timers:
            if row["time"] <= LONG_RUN:
                seconds, cpu, _ = timed(run, tol, repeats=1)
                row["time"], row["cpu_time"] = min(row["time"], seconds), min(row["cpu_time"], cpu)
    for solver, rows in runs.items():
        for row in rows:
            echo(f"  {solver:22s} {row['tol']:7.0e} {row['error']:13.3e} {row['time']:9.4f} {row['cpu_time']:9.4f} "
                 f"{row['nodes']:7d} "
                 f"{row['unknowns']:9d}  {'ok' if row['success'] else 'FAILED: ' + row['message']}")
    data = {"scene": name, "variant": setup.variant, "n_states": len(setup.module.STATES),
            "segments": [seg.name for seg in setup.problem.segments],
            "initial_intervals_per_segment": INITIAL_INTERVALS,
            "reference": {"order": REFERENCE_ORDER, "tol": REFERENCE_TOL, "nodes": ref.nodes,
                          "error_estimate": ref.estimate, "max_abs_curvature": ref.scale,
                          "split": REFERENCE_SPLIT, "fine_nodes": ref.fine_nodes,
                          "dense_accuracy": ref.dense_accuracy},
            "runs": runs}
    data.update(speedups(runs))
    return data


def speedups(runs: dict[str, list[dict]], target: float = TARGET_ERROR) -> dict:
    """Times to ``target`` and solve_bvp's time over the best solve_static order's.

    Returns
    -------
    dict
        ``time_to_target`` {solver: {interpolated, fastest_run}}, ``best_order``
        (the collocation solver with the least interpolated time), ``speedup``
        {interpolated, fastest_runs}: solve_bvp / best (inf when solve_bvp never
        reached the target, nan when no collocation run did).
    """
    reach = {name: time_to_reach(rows, target) for name, rows in runs.items()}
    ours = [n for n in reach if n != BVP]
    best = min(ours, key=lambda n: reach[n][0])

    def ratio(a, b):
        if not np.isfinite(b):
            return float("nan")
        return a / b

    out = {"target_error": target,
           "time_to_target": {n: {"interpolated": a, "fastest_run": b} for n, (a, b) in reach.items()},
           "best_order": best,
           "speedup": {"interpolated": ratio(reach[BVP][0], reach[best][0]),
                       "fastest_runs": ratio(reach[BVP][1], reach[best][1])}}
    if all("cpu_time" in r for rows in runs.values() for r in rows):
        cpu = {name: time_to_reach([dict(r, time=r["cpu_time"]) for r in rows], target)
               for name, rows in runs.items()}
        best_cpu = min(ours, key=lambda n: cpu[n][0])
        out["cpu_time_to_target"] = {n: {"interpolated": a, "fastest_run": b} for n, (a, b) in cpu.items()}
        out["cpu_speedup"] = {"versus": best_cpu, "interpolated": ratio(cpu[BVP][0], cpu[best_cpu][0]),
                              "fastest_runs": ratio(cpu[BVP][1], cpu[best_cpu][1])}
    return out


def run_benchmark(scenes: Sequence[str] = SCENES, echo: Callable[[str], None] = lambda line: None,
                  **options) -> dict:
    """The whole benchmark: :func:`benchmark_scene` of every scene, and the machine."""
    started = time.perf_counter()
    out = {"scenes": {name: benchmark_scene(name, echo=echo, **options) for name in scenes},
           "error_metric": f"max |{CURVATURE} - ref| at the solver's mesh points / max |{CURVATURE}_ref|",
           "timing": f"best of {options.get('repeats', REPEATS)} interleaved rounds, wall and process CPU time "
                     f"(runs over {LONG_RUN} s once)",
           "bvp_max_nodes": BVP_MAX_NODES, "command": "riser bench statics",
           "machine": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                       "processor": platform.processor() or platform.machine()}}
    out["wall_time_s"] = time.perf_counter() - started
    return out


def format_summary(data: dict) -> str:
    """The speed ratios of every scene, one block per scene."""
    lines = []
    for name, sc in data["scenes"].items():
        target = sc["target_error"]
        lines.append(f"{name}: time to a curvature error <= {target:g} (interpolated on the curve / fastest run):")
        for solver, t in sc["time_to_target"].items():
            lines.append(f"  {solver:22s} {t['interpolated']:9.4f} s / {t['fastest_run']:9.4f} s")
        sp = sc["speedup"]
        lines.append(f"  wall-time ratio solve_bvp / {sc['best_order']} at equal accuracy {target:g}: "
                     f"{sp['interpolated']:.1f}x (interpolated), {sp['fastest_runs']:.1f}x (fastest runs); "
                     f"target >= {TARGET_SPEEDUP:g}x: {'met' if sp['interpolated'] >= TARGET_SPEEDUP else 'NOT met'}")
        if "cpu_speedup" in sc:
            cp = sc["cpu_speedup"]
            lines.append(f"  CPU-time ratio solve_bvp / {cp['versus']}: {cp['interpolated']:.1f}x (interpolated), "
                         f"{cp['fastest_runs']:.1f}x (fastest runs)")
    return "\n".join(lines) + "\n"


def write_results(data: dict, path: Path = RESULTS) -> Path:
    """Write the benchmark's numbers as JSON (the project's encoder); the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(to_json(data, indent=1) + "\n", encoding="utf-8")
    return path


def main() -> int:
    """``riser bench statics``: print the table and the ratios, write results/bench_statics.json."""
    header = (f"  {'solver':22s} {'tol':>7s} {'curvature err':>13s} {'wall [s]':>9s} {'cpu [s]':>9s} {'nodes':>7s} "
              f"{'unknowns':>9s}  status")
    print(header)

    def echo(line):
        print(line, flush=True)

    data = run_benchmark(echo=echo)
    print()
    print(format_summary(data), end="")
    print(f"whole benchmark: {data['wall_time_s']:.1f} s")
    print(f"wrote {write_results(data)}")
    return 0

