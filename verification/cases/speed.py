"""Area ``speed``: work-precision and timing data against peers measured in the same run.

* ``speed.statics.work_precision`` -- :func:`verification.bench.statics.run_benchmark`
  (the code of ``riser bench statics``): one ``work_precision`` record (sense
  ``info``) per (scene, solver), value = the smallest curvature error reached,
  with every run as a point and a log-log error-vs-time figure per scene; and one
  target record per scene, ``speedup_vs_solve_bvp_at_1e-8`` (sense ``at_least``,
  reference 10, tolerance 0): solve_bvp's time to a relative curvature error of
  1e-8 over the best solve_static order's, both read off their curves in the
  same run (:func:`verification.bench.statics.speedups`).  Each record of a
  scene carries the ``features`` of its variant (the name is their hash).
* ``speed.statics.static3d_vs_static2d`` -- :func:`verification.bench.variants.measure`
  (``riser bench variants``): ``time_ratio_static3d_over_static2d`` (sense
  ``at_most``, reference 3, tolerance 0) on a planar riser at tol 1e-8, orders 8
  and 6.
* ``speed.codegen.generated_vs_hand`` -- :func:`verification.bench.codegen.generated_over_hand`
  (``riser bench codegen``): the generated static3d rhs + jac against a
  hand-written NumPy one (sense ``at_most``, reference 2).
* ``speed.modes.steel_catenary`` -- :func:`verification.bench.modes.measure`
  (``riser bench modes``): the first 10 modes of the steel-catenary scene,
  shift-invert against a dense QZ of the same pencil.
* ``speed.dynamics.moordyn`` -- :func:`verification.bench.dynamics.run_benchmark`
  (``riser bench dynamics``, :mod:`verification.cases.dynamics_moordyn`): work-precision of the
  time-domain solver and of MoorDyn on the catenary line in surge (info), and the target
  ``speedup_vs_moordyn_at_100_segments`` (sense ``at_least``, reference 10, tolerance 0), which
  the pure-Python solver does not meet today: a FAIL record, as every target not met.

The cases are quick=False but for the generated-code timing (a second).  The
numbers are wall times measured in the run that makes the records; nothing
here is a timed assertion in a test (the tests check the record shapes on fake
data, tests/test_bench_statics.py).
"""
from __future__ import annotations

import math
from typing import Sequence

from ..bench import codegen as bc
from ..bench import modes as bm
from ..bench import statics as bs
from ..bench import variants as bv
from ..records import ROOT
from ..registry import Case, Measurement, register
from . import dynamics_moordyn as dm

STATICS_COMMAND = "riser bench statics"
VARIANTS_COMMAND = "riser bench variants"
#: The target of the timing records: met or not met, no slack; each says what it asks.
TARGET_REASON = "a target: met or not met"
STATICS_TARGET_REASON = (f"{TARGET_REASON} (solve_static at least {bs.TARGET_SPEEDUP:g}x faster than {bs.BVP} at "
                         f"the relative curvature error {bs.TARGET_ERROR:g}, the same run)")
VARIANTS_TARGET_REASON = (f"{TARGET_REASON} (the 3-D variant at most {bv.TARGET_RATIO:g}x the planar one's time on "
                          "the same planar problem)")


def work_precision_figure(scene: str, runs: dict) -> dict:
    """The log-log error-vs-time figure spec of one scene (docs: figures.md conventions).

    Every solver is a series of its successful runs; solve_bvp, the peer, is
    drawn as the reference (dashed).
    """
    series = []
    for solver, rows in runs.items():
        ok = [r for r in rows if r["success"] and math.isfinite(r["error"]) and r["error"] > 0]
        series.append({"label": solver, "x": [float(r["time"]) for r in ok], "y": [float(r["error"]) for r in ok],
                       "role": "reference" if solver == bs.BVP else "computed"})
    return {"title": f"work-precision, {scene}: curvature error vs wall time", "x_label": "wall time [s]",
            "y_label": "max |Omega_eta - ref| / max |Omega_eta| [-]", "log_x": True, "log_y": True,
            "kind": "line", "series": series, "command": STATICS_COMMAND}


def work_precision_measurements(data: dict) -> list[Measurement]:
    """Measurements of a :func:`verification.bench.statics.run_benchmark` result.

    Parameters
    ----------
    data : dict
        ``{"scenes": {name: benchmark_scene(...)}, "error_metric": str, ...}``.

    Returns
    -------
    list of Measurement
        Per scene: one ``work_precision`` (info) per solver, then the
        ``speedup_vs_solve_bvp_at_1e-8`` target (at_least 10).
    """
    out = []
    for scene, sc in data["scenes"].items():
        figure = work_precision_figure(scene, sc["runs"])
        # What the variant's hashed name stands for, so that the report can say it in words.
        features = {"features": sc["features"]} if sc.get("features") else {}
        for solver, rows in sc["runs"].items():
            points = [{"tol": float(r["tol"]), "error": float(r["error"]), "time_s": float(r["time"]),
                       "cpu_time_s": float(r.get("cpu_time", math.nan)),
                       "nodes": int(r["nodes"]), "success": bool(r["success"]), "message": str(r["message"])}
                      for r in rows]
            errors = [p["error"] for p in points if p["success"] and math.isfinite(p["error"])]
            out.append(Measurement(
                value=min(errors) if errors else float("nan"), reference=None, variant=sc["variant"],
                metric="work_precision", sense="info",
                details={"problem": scene, "solver": solver, "error_metric": data["error_metric"],
                         "points": points, "reference_solution": sc["reference"], **features,
                         "command": STATICS_COMMAND, "figures": [figure]}))
        speed = sc["speedup"]
        target = sc["target_error"]
        out.append(Measurement(
            value=float(speed["interpolated"]), reference=bs.TARGET_SPEEDUP, variant=sc["variant"],
            metric=f"speedup_vs_solve_bvp_at_{target:g}", sense="at_least", tolerance=0.0,
            details={"problem": scene, "solver": sc["best_order"], "versus": bs.BVP,
                     "speedup_fastest_runs": float(speed["fastest_runs"]),
                     "cpu_speedup": sc.get("cpu_speedup", {}),
                     "time_to_target_s": sc["time_to_target"],
                     "how": "time to the target error read off each work-precision curve (log time "
                            "interpolated in log error between the runs that bracket it), same run",
                     "tolerance_reason": STATICS_TARGET_REASON, **features,
                     "command": STATICS_COMMAND, "figures": [figure]}))
    return out


def scene_features(scene: str, variant: str) -> dict | None:
    """The features of the model the analysis chooses for ``scenes/<scene>.toml``, as a
    dict (:meth:`derivation.features.Features.as_dict`), or None when they are not
    those of ``variant`` (the benchmark's variant name)."""
    import analysis
    from derivation.features import variant_name
    features, _ = analysis.choose_features(analysis.load_scene(ROOT / "scenes" / f"{scene}.toml"))
    return features.as_dict() if variant_name(features) == variant else None


def work_precision_case() -> list[Measurement]:
    """The work-precision benchmark of the static solvers on the scenes, as records."""
    data = bs.run_benchmark()
    for scene, sc in data["scenes"].items():
        sc.setdefault("features", scene_features(scene, sc["variant"]))
    return work_precision_measurements(data)


def variants_measurements(outs: Sequence[dict]) -> list[Measurement]:
    """Target records of :func:`verification.bench.variants.measure` results."""
    return [Measurement(value=float(o["ratio"]), reference=bv.TARGET_RATIO, variant="static3d",
                        metric="time_ratio_static3d_over_static2d", sense="at_most", tolerance=0.0,
                        details={"problem": "planar pinned-pinned heavy riser (verification.builders.cables)",
                                 "tol": o["tol"], "order": o["order"], "planar_s": o["planar_s"],
                                 "three_d_s": o["three_d_s"], "planar_nodes": o["planar_nodes"],
                                 "three_d_nodes": o["three_d_nodes"], "max_rel_diff": o["max_rel_diff"],
                                 "both_converged": o["both_converged"],
                                 "timing": f"best of {o['repeats']} interleaved runs",
                                 "tolerance_reason": VARIANTS_TARGET_REASON,
                                 "command": VARIANTS_COMMAND})
            for o in outs]


def variants_case() -> list[Measurement]:
    """static3d against static2d on a planar riser, at each of bench.variants.SETTINGS."""
    return variants_measurements([bv.measure(tol, order) for tol, order in bv.SETTINGS])


# --------------------------------------------------------------------------- #
# the generated code, the modes                                               #
# --------------------------------------------------------------------------- #
def generated_vs_hand_case() -> list[Measurement]:
    """Time of the generated static3d rhs + jac over the hand-written one's."""
    m = bc.generated_over_hand()
    return [Measurement(value=m["ratio"], reference=bc.GENERATED_OVER_HAND_LIMIT,
                        details={"times_s": m["times_s"], "ratio_joint_rhs_jac": m["ratio_joint"], "M": m["M"],
                                 "hand_vs_generated_max_rel_diff": m["agreement"], "repeats": bc.REPEATS,
                                 "command": "riser bench codegen"})]


def modes_case() -> list[Measurement]:
    """Work-precision of shift-invert and dense QZ on the steel-catenary scene, and the speed-up at 1e-8."""
    r = bm.measure()
    cmd = "riser bench modes"
    problem = f"{r['scene']}: first {bm.N_MODES} modes"
    si_pts = [{"tol": bm.TARGET, "error": p["max_rel_error"], "time_s": p["time_s"], "nodes": p["unknowns"],
               "degree": p["n"], "success": bool(p["max_rel_error"] < bm.TARGET)} for p in r["convergence"]]
    de_pts = [{"tol": bm.TARGET, "error": p["max_rel_error"], "time_s": p["time_s"], "nodes": p["unknowns"],
               "degree": p["n"], "success": bool(p["max_rel_error"] < bm.TARGET)} for p in r["dense_convergence"]]
    fig = {"title": f"{problem}: work-precision (Chebyshev degree raised), both solvers on the same pencils",
           "x_label": "max relative eigenvalue error [-]", "y_label": "time [s]", "log_x": True, "log_y": True,
           "kind": "line",
           "series": [{"label": "sparse LU + shift-invert ARPACK", "x": [p["error"] for p in si_pts],
                       "y": [p["time_s"] for p in si_pts], "role": "computed"},
                      {"label": "dense QZ (scipy.linalg.eig)", "x": [p["error"] for p in de_pts],
                       "y": [p["time_s"] for p in de_pts], "role": "computed"},
                      {"label": "target 1e-8", "x": [bm.TARGET, bm.TARGET],
                       "y": [min(p["time_s"] for p in si_pts), max(p["time_s"] for p in de_pts)], "role": "reference"}],
           "command": cmd}
    common = {"problem": problem, "error_metric": f"max_j |lambda_j - lambda_j(n = {bm.N_REF})|/|lambda_j|",
              "reference_check": r["ref_vs_n_check"], "command": cmd}
    return [Measurement(value=min(p["error"] for p in si_pts), reference=None, metric="work_precision", sense="info",
                        details={**common, "solver": "shift-invert", "points": si_pts, "figures": [fig]}),
            Measurement(value=min(p["error"] for p in de_pts), reference=None, metric="work_precision", sense="info",
                        details={**common, "solver": "dense QZ", "points": de_pts}),
            Measurement(value=r["ratio_dense_over_shift_invert"], reference=1.0, sense="at_least", tolerance=0.0,
                        metric="speedup_vs_dense_eig_at_1e-8",
                        details={**common, "degree": r["chosen_n"], "unknowns": r["unknowns"],
                                 "time_shift_invert_s": r["time_shift_invert_s"], "time_dense_s": r["time_dense_s"],
                                 "error_shift_invert": r["error_shift_invert"], "error_dense": r["error_dense"],
                                 "tolerance_reason": "no number is set: the claim is that shift-invert is "
                                                     "faster than the dense solve of the same discretisation"}),
            Measurement(value=r["error_shift_invert"], reference=0.0, sense="at_most", tolerance=bm.TARGET,
                        metric="error of the timed shift-invert solve",
                        details={**common, "tolerance_reason": "the 1e-8 asked of the modes"})]


def dynamics_vs_moordyn_case() -> list[Measurement]:
    """The time-domain solver against MoorDyn on the catenary line (verification.cases.dynamics_moordyn)."""
    from ..bench import dynamics as bd

    return dm.speed_measurements(bd.run_benchmark(settings=dm.CASE_SETTINGS))


def register_cases() -> None:
    """The speed cases of the statics, the variants, the generated code and the modes."""
    register(Case(
        name="speed.statics.work_precision", area="speed", variant="scene variants",
        reference="scipy.integrate.solve_bvp on the same generated rhs/jac, analytic bc_jac, same guess and "
                  "initial mesh, measured in the same run; errors against an order-10 tol-1e-12 reference",
        metric="work_precision", tolerance=0.0, sense="info", quick=False,
        tolerance_reason=f"work-precision points are data (sense info); the speed-up records are targets "
                         f"(at least {bs.TARGET_SPEEDUP:g}x at a curvature error of {bs.TARGET_ERROR:g}), judged "
                         "with tolerance 0",
        compute=work_precision_case))
    register(Case(
        name="speed.statics.static3d_vs_static2d", area="speed", variant="static3d",
        reference="static2d on the same planar riser, timed in the same run (interleaved)",
        metric="time_ratio_static3d_over_static2d", tolerance=0.0, sense="at_most", quick=False,
        tolerance_reason=f"a target: the 3-D variant at most {bv.TARGET_RATIO:g}x slower than the planar one",
        compute=variants_case))
    register(Case(
        name="speed.codegen.generated_vs_hand", area="speed", variant="static3d",
        reference="a hand-written NumPy static3d rhs + jac (verification.bench.codegen, written from "
                  "II.103-II.118), timed in the same process and interleaved repeats",
        metric="time_ratio[generated/hand]", tolerance=0.0, sense="at_most",
        tolerance_reason=f"the target is generated code at most {bc.GENERATED_OVER_HAND_LIMIT:g}x the "
                         f"hand-written time; the ratio of two timings taken in interleaved best-of-{bc.REPEATS} "
                         "repeats needs no slack of its own",
        compute=generated_vs_hand_case))
    register(Case(name="speed.modes.steel_catenary", area="speed", variant="scene",
                  reference=f"resolution study (n_ref = {bm.N_REF}, checked against {bm.N_CHECK}) and a dense QZ of "
                            "the same pencil",
                  metric="work_precision", tolerance=0.0, sense="info", quick=False,
                  tolerance_reason="see each record (targets at_least/at_most)", compute=modes_case))
    # speed.dynamics.moordyn (dynamics_vs_moordyn_case) is not registered: the same runs (~17 min)
    # give its records in dynamics.moordyn.fairlead_tension, which is, so they are paid once.


register_cases()
