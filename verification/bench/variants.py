"""Cost of the 3-D variant against the planar one on a planar problem (target: <= 3x).

The same pinned-pinned heavy riser (verification.builders.cables: L, W, EA, span,
EI = 1e-4 T_A L^2) is solved by ``static2d`` (7 states) and ``static3d`` (13 states,
theta = psi = z = 0 imposed) from the same catenary guess, at the same tolerance
and order; the best of several interleaved wall times of each is printed with
their ratio and the agreement of the two solutions.  Prints numbers, asserts nothing about time.

Run: ``riser bench variants``.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from generated import static2d, static3d
from solvers import catenary
from analysis.jsonio import to_json
from solvers.collocation import solve_static

from ..builders import cables as cc

#: Timed runs of each variant, interleaved (2-D, 3-D, 2-D, ...): on a shared
#: machine the load changes over seconds, and interleaving exposes both variants
#: to the same load; the best of each is the least disturbed run.
REPEATS = 10
#: The target: the 3-D variant at most 3x slower than the planar one.
TARGET_RATIO = 3.0


def _best_times(solves) -> tuple[list[float], list[object]]:
    """Best wall time of every solve over REPEATS interleaved rounds, and its last result."""
    best, results = [np.inf] * len(solves), [None] * len(solves)
    for _ in range(REPEATS):
        for i, solve in enumerate(solves):
            t0 = time.perf_counter()
            results[i] = solve()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best, results


def measure(tol: float = 1e-8, order: int = 8) -> dict:
    """Time both variants (interleaved, best of REPEATS) on the planar riser.

    Returns
    -------
    dict
        tol, order, planar_s and three_d_s (best wall times, s), ratio, EI_Nm2,
        node counts, messages, max_rel_diff (largest state difference / scale at
        the planar mesh points), both_converged.
    """
    closed = catenary.solve_suspended(cc.L, cc.W, cc.EA, cc.DX, cc.DY)
    EI = cc.invariance_EI(closed)
    guess2 = cc.catenary_rod_guess(static2d, closed)
    problem2, problem3 = cc.rod_problem(EI), cc.rod_problem(EI, static3d)
    (t2, t3), (r2, r3) = _best_times([
        lambda: solve_static(problem2, guess2, tol=tol, order=order),
        lambda: solve_static(problem3, lambda s: cc.embed_planar_rows(guess2(s)), tol=tol, order=order)])
    s = r2.mesh
    w2, w3 = r2.sol(s), r3.sol(s)
    diff = max(np.max(np.abs(w3[static3d.STATE_INDEX[n]] - w2[i])) / max(np.max(np.abs(w2[i])), 1e-300)
               for i, n in enumerate(static2d.STATES))
    return {"tol": tol, "order": order, "planar_s": t2, "three_d_s": t3, "ratio": t3 / t2, "EI_Nm2": EI,
            "planar_nodes": int(r2.n_nodes), "three_d_nodes": int(r3.n_nodes), "max_rel_diff": float(diff),
            "planar_message": r2.message, "three_d_message": r3.message,
            "both_converged": bool(r2.success and r3.success), "repeats": REPEATS,
            "command": "riser bench variants"}


def format_measurement(out: dict) -> str:
    """The printed block of one :func:`measure` result."""
    return (f"planar riser, L = {cc.L:g} m, EI = {out['EI_Nm2']:.4g} N m^2, tol {out['tol']:g}, "
            f"order {out['order']} (best of {out['repeats']}, interleaved)\n"
            f"  static2d  {out['planar_s'] * 1e3:8.2f} ms  {out['planar_nodes']:5d} nodes  {out['planar_message']}\n"
            f"  static3d  {out['three_d_s'] * 1e3:8.2f} ms  {out['three_d_nodes']:5d} nodes  {out['three_d_message']}\n"
            f"  ratio static3d / static2d = {out['ratio']:.2f} (target <= {TARGET_RATIO:g}: "
            f"{'met' if out['ratio'] <= TARGET_RATIO else 'NOT met'})   max rel. difference of the states = "
            f"{out['max_rel_diff']:.2e}\n")


#: (tol, order) of the measurements: order 8 is the headline (the statics benchmark's
#: best order), order 6 the scenes' default.
SETTINGS = ((1e-8, 8), (1e-8, 6))


def main() -> int:
    """Entry point of ``riser bench variants``: print both settings, write
    results/bench_variants.json; exit code 0 (timings assert nothing)."""
    outs = []
    for tol, order in SETTINGS:
        outs.append(measure(tol, order))
        print(format_measurement(outs[-1]), end="", flush=True)
    Path("results").mkdir(exist_ok=True)
    Path("results/bench_variants.json").write_text(to_json(outs, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print("wrote results/bench_variants.json")
    return 0

