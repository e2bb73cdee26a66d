"""Work-precision benchmark of the static solvers (run: ``python -m verification.bench_statics``).

Problem: a heavy steel pipe hanging between two fixed points (a catenary with a
bending boundary layer of length sqrt(EI/T) ~ 3-4 m at each pinned end) --

    L = 1000 m unstretched, ends at (0, 0) and (800 m, 0), pinned (M = 0),
    EA = 5e9 N, EI = 1e7 N*m^2, W = 1000 N/m, no current, no flow,

in the planar variant ``generated.static2d``.  Solvers, all driven by the same
generated ``rhs`` and analytic ``jac`` (and analytic BC Jacobians):

* :func:`solvers.collocation.solve_static` at orders 4, 6, 8 (Lobatto IIIA);
* ``scipy.integrate.solve_bvp`` (4th-order collocation, dense-ish Newton),

each over the tolerances 1e-4 ... 1e-10, from the same initial guess (the
elastic catenary of :mod:`solvers.catenary`) on the same 21-point initial mesh.

Error: the largest error in the curvature Omega_eta at the solver's own mesh
points, relative to max |Omega_eta|.  Reference: ``solve_static`` at order 10
and tol 1e-13; its values at another solver's mesh points come from re-solving
the order-10 scheme on the union of the two meshes (a refinement of the
reference mesh, so at least as accurate), because the reference's dense output
is only of stage order between its own mesh points.

Time: best of REPEATS wall-clock runs (runs longer than LONG_RUN are not
repeated).  Printed: the table, and the speed ratios at 1e-8 -- at equal
accuracy (the time solve_bvp needs for a curvature error of 1e-8 over the time
the best solve_static order needs, read off each work-precision curve), and at
the equal requested tol = 1e-8 (solve_bvp's tol bounds a residual relative to
1 + |f|, not the curvature error, so the two are different questions).  Written
to ``results/bench_statics.json``.  Nothing here asserts on time.
"""
from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_bvp

from generated import static2d
from solvers.catenary import solve_suspended
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state

RESULTS = Path("results") / "bench_statics.json"
#: Requested tolerances, 1e-4 ... 1e-10 in half decades (finer than decades, so
#: that the time to a given accuracy is read off the curve, not off one run).
TOLERANCES = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10)
#: solve_bvp's mesh limit: beyond ~2e4 nodes a run takes minutes (at tol 1e-10 it
#: grows past 3e5 nodes and fails after ~7 minutes); the limit makes it fail fast.
BVP_MAX_NODES = 20000
ORDERS = (4, 6, 8)
REPEATS = 3
LONG_RUN = 5.0          # s: a run this long is timed once
TARGET_ERROR = 1e-8     # relative curvature error of the speed ratio
INITIAL_NODES = 21

LENGTH, SPAN, WEIGHT, EA, EI = 1000.0, 800.0, 1000.0, 5.0e9, 1.0e7
REFERENCE_ORDER, REFERENCE_TOL = 10, 1e-13

MODULE = static2d
IDX = {name: i for i, name in enumerate(MODULE.STATES)}
#: (end, state, value): x, y and s* at a; x, y at b; pinned: Omega_eta = 0 at both ends.
CONDITIONS = (("a", "x", 0.0), ("a", "y", 0.0), ("a", "Omega_eta", 0.0), ("a", "s_star", 0.0),
              ("b", "x", SPAN), ("b", "y", 0.0), ("b", "Omega_eta", 0.0))


def make_problem() -> StaticProblem:
    params = {name: 0.0 for name in MODULE.PARAMS}
    params.update(EA=EA, EI_eta=EI, W=WEIGHT)
    bcs = [fix_state(MODULE, end, state, value) for end, state, value in CONDITIONS]
    return StaticProblem(MODULE, [Segment(0.0, LENGTH, params, name="steel pipe")], bcs)


def catenary_guess():
    """The elastic catenary (no bending stiffness) as a callable s (M,) -> (N, M)."""
    cable = solve_suspended(LENGTH, WEIGHT, EA, SPAN, 0.0)

    def guess(s):
        prof = cable.profile(np.clip(s, 0.0, LENGTH))
        T = prof.T
        return np.array([T, np.zeros_like(s), WEIGHT * cable.H / T ** 2,   # catenary: phi_s = w H / T^2
                         prof.phi, prof.x, prof.y, s * (1.0 + T / EA)])
    return guess


# --------------------------------------------------------------------------- #
# the solvers                                                                 #
# --------------------------------------------------------------------------- #
def run_collocation(problem, guess, tol, order):
    result = solve_static(problem, guess, tol=tol, order=order,
                          initial_mesh=np.linspace(0.0, LENGTH, INITIAL_NODES))
    mesh_idx = result.discretization.mesh_point_indices
    return {"success": result.success, "message": result.message, "nodes": result.n_nodes,
            "unknowns": int(result.discretization.n), "s": result.s[mesh_idx],
            "omega": result.w[IDX["Omega_eta"], mesh_idx]}


def run_solve_bvp(problem, guess, tol):
    params = {name: float(v) for name, v in problem.segments[0].params.items()}
    n = len(MODULE.STATES)
    dA, dB = np.zeros((n, n)), np.zeros((n, n))
    for r, (end, state, _) in enumerate(CONDITIONS):
        (dA if end == "a" else dB)[r, IDX[state]] = 1.0
    value = np.array([v for _, _, v in CONDITIONS])
    at_a = np.array([end == "a" for end, _, _ in CONDITIONS])
    cols = np.array([IDX[state] for _, state, _ in CONDITIONS])

    def bc(ya, yb):
        return np.where(at_a, ya[cols], yb[cols]) - value

    x0 = np.linspace(0.0, LENGTH, INITIAL_NODES)
    sol = solve_bvp(lambda x, y: MODULE.rhs(x, y, params), bc, x0, guess(x0),
                    fun_jac=lambda x, y: MODULE.jac(x, y, params), bc_jac=lambda ya, yb: (dA, dB),
                    tol=tol, max_nodes=BVP_MAX_NODES)
    return {"success": bool(sol.success), "message": sol.message, "nodes": len(sol.x),
            "unknowns": int(sol.y.size), "s": sol.x, "omega": sol.y[IDX["Omega_eta"]]}


def timed(fn, *args):
    """(best wall time of REPEATS runs, last output)."""
    best, out = np.inf, None
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t0)
        if best > LONG_RUN:
            break
    return best, out


# --------------------------------------------------------------------------- #
# the reference                                                               #
# --------------------------------------------------------------------------- #
class Reference:
    """Curvature of the order-10, tol-1e-13 solution at any set of mesh points."""

    def __init__(self, problem, guess):
        self.problem = problem
        self.result = solve_static(problem, guess, tol=REFERENCE_TOL, order=REFERENCE_ORDER)
        if not self.result.success:
            raise RuntimeError(f"reference solve failed: {self.result.message}")
        self.scale = float(np.max(np.abs(self.result.sol(np.linspace(0, LENGTH, 20001))[IDX["Omega_eta"]])))

    def omega_at(self, s_points):
        """Omega_eta at mesh points ``s_points``: order 10 on the union mesh, no adaptation."""
        mesh = np.union1d(self.result.mesh, s_points)
        fine = solve_static(self.problem, self.result, tol=REFERENCE_TOL, order=REFERENCE_ORDER,
                            initial_mesh=mesh, adapt=False)
        if not fine.success:
            raise RuntimeError(f"reference re-solve failed: {fine.message}")
        return fine.sol(s_points)[IDX["Omega_eta"]]

    def error(self, run) -> float:
        return float(np.max(np.abs(run["omega"] - self.omega_at(run["s"]))) / self.scale)


def time_to_reach(rows, target):
    """Time a solver needs for an error <= target, read off its work-precision curve.

    Runs in order of decreasing tol; between the last run with error > target
    and the first with error <= target, log(time) is interpolated linearly in
    log(error).  Returns (interpolated, measured): measured is the least time of
    the runs that reached the target (inf if none did).
    """
    ok = [r for r in rows if r["success"] and np.isfinite(r["error"]) and r["error"] > 0]
    reached = [r["time"] for r in ok if r["error"] <= target]
    measured = min(reached) if reached else float("inf")
    for a, b in zip(ok[:-1], ok[1:]):
        if a["error"] > target >= b["error"]:
            f = np.log(target / a["error"]) / np.log(b["error"] / a["error"])
            return float(np.exp(np.log(a["time"]) + f * (np.log(b["time"]) - np.log(a["time"])))), measured
    return measured, measured


def main() -> None:
    problem, guess = make_problem(), catenary_guess()
    t0 = time.perf_counter()
    ref = Reference(problem, guess)
    print(f"reference: order {REFERENCE_ORDER}, tol {REFERENCE_TOL:g}: {ref.result.n_nodes} nodes, "
          f"{time.perf_counter() - t0:.2f} s; max |Omega_eta| = {ref.scale:.6e} rad/m")
    print(f"problem: L = {LENGTH:g} m, span {SPAN:g} m, EA = {EA:.1e} N, EI = {EI:.1e} N*m^2, "
          f"W = {WEIGHT:g} N/m, pinned ends\n")
    solvers = [(f"solve_static order {o}", lambda tol, o=o: run_collocation(problem, guess, tol, o))
               for o in ORDERS] + [("scipy solve_bvp", lambda tol: run_solve_bvp(problem, guess, tol))]
    rows = []
    header = f"{'solver':22s} {'tol':>7s} {'curvature err':>13s} {'time [s]':>9s} {'nodes':>7s} {'unknowns':>9s}  status"
    print(header)
    print("-" * len(header))
    for name, run in solvers:
        for tol in TOLERANCES:
            seconds, out = timed(run, tol)
            err = ref.error(out) if out["success"] else float("nan")
            row = {"solver": name, "tol": tol, "error": err, "time": seconds, "nodes": out["nodes"],
                   "unknowns": out["unknowns"], "success": out["success"], "message": out["message"]}
            rows.append(row)
            print(f"{name:22s} {tol:7.0e} {err:13.3e} {seconds:9.4f} {out['nodes']:7d} {out['unknowns']:9d}  "
                  f"{'ok' if out['success'] else 'FAILED: ' + out['message']}")
        print()

    by_solver = {name: [r for r in rows if r["solver"] == name] for name, _ in solvers}
    bvp = "scipy solve_bvp"
    reach = {name: time_to_reach(r, TARGET_ERROR) for name, r in by_solver.items()}
    best = min((n for n in reach if n != bvp), key=lambda n: reach[n][0])
    ratio_interp = reach[bvp][0] / reach[best][0]
    ratio_measured = reach[bvp][1] / reach[best][1]
    at_tol = {name: next(r["time"] for r in rs if r["tol"] == TARGET_ERROR) for name, rs in by_solver.items()}
    ratio_tol = {name: at_tol[bvp] / at_tol[name] for name in by_solver if name != bvp}
    print(f"time to a curvature error <= {TARGET_ERROR:g} (interpolated on the curve / fastest run that got there):")
    for name, (interp, measured) in reach.items():
        print(f"  {name:22s} {interp:9.4f} s / {measured:9.4f} s")
    print(f"speed ratio at equal accuracy {TARGET_ERROR:g}: solve_bvp / {best} = {ratio_interp:.1f}x "
          f"(interpolated), {ratio_measured:.1f}x (fastest runs)")
    print(f"speed ratio at requested tol = {TARGET_ERROR:g}: " +
          ", ".join(f"solve_bvp / order {n.split()[-1]} = {r:.1f}x" for n, r in ratio_tol.items()))

    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps({
        "problem": {"variant": MODULE.NAME, "length_m": LENGTH, "span_m": SPAN, "EA_N": EA, "EI_Nm2": EI,
                    "W_N_per_m": WEIGHT, "ends": "pinned", "initial_nodes": INITIAL_NODES},
        "reference": {"order": REFERENCE_ORDER, "tol": REFERENCE_TOL, "nodes": ref.result.n_nodes,
                      "max_abs_omega_eta": ref.scale},
        "error_metric": "max |Omega_eta - ref| at the solver's mesh points / max |Omega_eta_ref|",
        "timing": f"best of {REPEATS} (runs over {LONG_RUN} s once)",
        "runs": rows,
        "target_error": TARGET_ERROR,
        "time_to_target_s": {n: {"interpolated": a, "fastest_run": b} for n, (a, b) in reach.items()},
        "speed_ratio_equal_accuracy": {"versus": best, "interpolated": ratio_interp, "fastest_runs": ratio_measured},
        "speed_ratio_at_requested_tol": ratio_tol,
        "machine": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                    "processor": platform.processor() or platform.machine()},
    }, indent=2, default=float) + "\n")
    print(f"\nwrote {RESULTS}")


if __name__ == "__main__":
    main()
