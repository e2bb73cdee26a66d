"""The time-domain solver against MoorDyn on the catenary line: a speed case and a dynamics case.

Both come from one computation, :func:`verification.bench.dynamics.run_benchmark` (the code of
``riser bench dynamics``), with :data:`CASE_SETTINGS`:

* ``speed.dynamics.moordyn`` (area ``speed``, registered by :mod:`verification.cases.speed` with
  :func:`speed_measurements` from here):
  one ``work_precision`` record (sense ``info``) per solver -- the project's tolerances, MoorDyn's
  segment counts at each step fraction -- with every run as a point and the log-log figure of
  error against wall time per simulated second; and the target record
  ``speedup_vs_moordyn_at_100_segments`` (sense ``at_least``, reference 10, tolerance 0): MoorDyn's
  wall time per simulated second over the project's at the error MoorDyn reaches with 100
  segments.  The project's solver is pure Python and does not meet it today: the record FAILs,
  as a target that is not met does in this area (``passed`` False, listed among the failures).
* ``dynamics.moordyn.fairlead_tension`` (area ``dynamics``, registered here, on the import by
  :mod:`verification.cases.dynamics`): MoorDyn's periodic difference from the project's reference
  at 25, 50, 100, 200 segments (info, one record each, the last with the figure of the two tension
  histories), judged: no increase from one segment count to the next above the reference's
  resolution (at_most 0; the strict count beside it) and the 200-segment difference at most
  :data:`DIFFERENCE_200`.

The run takes longer than ``riser verify``'s default time limit of a case (900 s):
``dynamics.moordyn.fairlead_tension`` carries its own (:data:`CASE_TIME_LIMIT`) and, so that the
runs are paid once, the speed records too; ``speed.dynamics.moordyn`` is defined (its own
computation) but not registered.  Nothing here is a timed assertion; the tests check the records' shapes on fake
data (tests/test_bench_dynamics.py).
"""
from __future__ import annotations

import math

from ..bench import dynamics as bd
from ..registry import Case, Measurement, register

COMMAND = bd.COMMAND
#: What the cases run: what ``riser bench dynamics`` runs, the benchmark's defaults -- the curves
#: (orders 4 and 6) to tol 1e-5, the reference at 3e-6 and order 6, its checks at 1e-5 (orders 6
#: and 8), two processes, all on the 30 m mesh of the benchmark
#: (verification.bench.dynamics.MAX_INTERVAL): the records are the benchmark's printed numbers.
CASE_SETTINGS = bd.Settings()
#: The 200-segment difference allowed (relative to the reference's amplitude): 2e-3, what is known
#: to stand between the two at 200 segments, measured on the project's 30 m mesh over the 40 s
#: (the finding and its commands in verification.bench.dynamics's docstring; MoorDyn by run_peer,
#: the reference by run_project(3e-6, 6) as CASE_SETTINGS run them, not by one run_benchmark):
#: * MoorDyn at 200 segments against the case's reference (order 6, tol 3e-6): 3.4e-4 at the step
#:   0.25 x stable, 3.5e-4 at 0.5 (25 .. 100 segments: 1.85e-2, 3.81e-3, 5.4e-4 at 0.5: shrinking
#:   at every doubling); against order 8 at tol 1e-5, 1.1e-4;
#: * the reference's own resolution: it moves by 4.1e-4 from tol 1e-5 (the case's check), order 8
#:   at tol 1e-5 is 3.0e-4 from order 6 there (the physics the two do not share is below these:
#:   MoorDyn's critical seabed damping moves the project by 8.8e-5, its per-segment BA vanishes
#:   with N);
#: sum 1.05e-3, doubled: at the reference's resolution the differences are not ordered.  A model
#: that differs lies outside: MoorDyn at 100 segments with C_an 10 % low is 2.9e-3 off (against
#: order 6 at tol 1e-5), with C_Dt = 0 4.4e-3, with C_Dn 10 % high 4.5e-2, with the peer's constant
#: BA = EA x 0.01 s 2.8e-3 (a cosine ramp for the scene's quintic does not show: 4.5e-4, the window
#: starts a period after the ramp).  (It was 0.015 while the project ran on the statics' mesh,
#: whose own spatial error at order 6 was 5e-3: MoorDyn then stood 2.1e-2 .. 2.6e-2 from order 4 at
#: every segment count.)
DIFFERENCE_200 = 2e-3
SPEED_TARGET_REASON = "a target: met or not met (at least 10x less wall time per simulated second than MoorDyn)"


def _finite(x) -> float:
    """A float, NaN for None (how the JSON of a result writes NaN and inf) or a non-finite number."""
    x = float("nan") if x is None else float(x)
    return x if math.isfinite(x) else float("nan")


def _orders(data: dict) -> list[int]:
    return sorted({int(r.get("order", bd.ORDER)) for r in data["project"]})


def _fractions(data: dict) -> list[float]:
    return sorted({r["dt_fraction"] for r in data["moordyn"]}, reverse=True)


def resolution(data: dict) -> float:
    """The reference's resolution, below which two differences from it are not ordered: the larger of
    its time and spatial refinements (the benchmark's ``reference``), measured in the same run (NaN
    when neither was: then every increase counts)."""
    ref = data["reference"]
    values = [v for v in (_finite(ref.get("time_refinement")), _finite(ref.get("space_refinement")))
              if math.isfinite(v)]
    return max(values) if values else float("nan")


def work_precision_figure(data: dict) -> dict:
    """Log-log error against wall time per simulated second: the project's curve per order, MoorDyn's per step."""
    series = []
    for order in _orders(data):
        rows = [r for r in data["project"] if int(r.get("order", bd.ORDER)) == order and r["success"]]
        series.append({"label": f"project, order {order}, tol {max(r['tol'] for r in rows):g} .. "
                                f"{min(r['tol'] for r in rows):g}" if rows else f"project, order {order}",
                       "x": [r["time"] for r in rows], "y": [r["error"] for r in rows], "role": "computed"})
    for fraction in _fractions(data):
        rows = sorted((r for r in data["moordyn"] if r["dt_fraction"] == fraction and r["success"]),
                      key=lambda r: r["segments"])
        series.append({"label": f"MoorDyn, 25 .. 200 segments, step {fraction:g} x the peer's stable step",
                       "x": [r["time"] for r in rows], "y": [r["error"] for r in rows], "role": "reference"})
    return {"title": "work-precision, catenary line in 5 m surge at 10 s: fairlead tension error vs wall time",
            "x_label": "wall time per simulated second [s/s]",
            "y_label": "periodic fairlead-tension error / amplitude [-]", "log_x": True, "log_y": True,
            "kind": "line", "series": series, "command": COMMAND}


def history_figure(data: dict) -> dict:
    """The fairlead tension of the project's reference and of MoorDyn at the most segments, against time."""
    h = data["histories"]
    return {"title": f"fairlead tension, catenary line in 5 m surge at 10 s: project (reference) and MoorDyn "
                     f"({h['moordyn_segments']} segments)",
            "x_label": "t [s]", "y_label": "fairlead tension [kN]", "log_x": False, "log_y": False, "kind": "line",
            "series": [{"label": "project, reference run", "x": h["times"], "y": h["project_kN"], "role": "computed"},
                       {"label": f"MoorDyn, {h['moordyn_segments']} segments", "x": h["moordyn_times"],
                        "y": h["moordyn_kN"], "role": "reference"}],
            "command": COMMAND}


def _common(data: dict) -> dict:
    return {"problem": "catenary line (1800 m) in 5 m surge at 10 s", "error_metric": data["error_metric"],
            "reference_solution": data["reference"], "duration_s": data["duration_s"], "ramp_s": data["ramp_s"],
            "settings": data.get("settings", {}), "command": COMMAND}


def speed_measurements(data: dict) -> list[Measurement]:
    """The work-precision (info) records and the speed-ratio target of a :func:`run_benchmark` result."""
    figure = work_precision_figure(data)
    common = _common(data)
    out = []
    for order in _orders(data):
        points = [{"tol": r["tol"], "error": _finite(r["error"]), "time_s": _finite(r["time"]),
                   "cpu_time_s": r.get("cpu_time"), "nodes": r["nodes"], "steps": r["steps"],
                   "success": bool(r["success"]), "message": r["message"], "full_signal": _finite(r["full_signal"])}
                  for r in data["project"] if int(r.get("order", bd.ORDER)) == order]
        ok = [p["error"] for p in points if p["success"] and math.isfinite(p["error"])]
        out.append(Measurement(value=min(ok) if ok else float("nan"), reference=None, variant="dynamic cable",
                               metric="work_precision", sense="info",
                               details={**common, "solver": f"{bd.PROJECT}, order {order}", "order": order,
                                        "points": points, "figures": [figure]}))
    for fraction in _fractions(data):
        rows = [r for r in data["moordyn"] if r["dt_fraction"] == fraction]
        points = [{"tol": _finite(r["dt"]), "error": _finite(r["error"]), "time_s": _finite(r["time"]),
                   "nodes": r["segments"], "segments": r["segments"], "BA": r.get("BA"), "success": bool(r["success"]),
                   "message": r["message"], "full_signal": _finite(r["full_signal"])} for r in rows]
        ok = [p["error"] for p in points if p["success"] and math.isfinite(p["error"])]
        out.append(Measurement(value=min(ok) if ok else float("nan"), reference=None, variant="MoorDyn",
                               metric="work_precision", sense="info",
                               details={**common, "solver": f"{bd.MOORDYN}, step {fraction:g} x the peer's stable step",
                                        "role": "reference", "points": points,
                                        "points_note": "tol is MoorDyn's step dt [s], nodes its segment count",
                                        "figures": [figure]}))
    sp = data["speedup"]
    out.append(Measurement(
        value=_finite(sp["interpolated"]), reference=bd.TARGET_SPEEDUP, variant="dynamic cable",
        metric=f"speedup_vs_moordyn_at_{data['segments']}_segments", sense="at_least", tolerance=0.0,
        details={**common, "solver": f"{bd.PROJECT}, order {data.get('best_order')}",
                 "time_by_order": data.get("time_by_order", {}),
                 "versus": f"{bd.MOORDYN}, {data['segments']} segments, step {data.get('dt_fraction', 1.0):g} x stable",
                 "target_error": data["target_error"], "moordyn_time_per_s": data["moordyn_time"],
                 "project_time_per_s": data["project_time"], "speedup_fastest_run": _finite(sp["fastest_run"]),
                 "how": "the project's wall time per simulated second at MoorDyn's error read off its curve (log "
                        "time interpolated in log error between the tolerances that bracket it), same run",
                 "tolerance_reason": SPEED_TARGET_REASON, "figures": [figure]}))
    return out


def dynamics_measurements(data: dict) -> list[Measurement]:
    """MoorDyn's difference from the project's reference by segment count, and the two judged records."""
    c = data["convergence"]
    common = _common(data)
    figure = history_figure(data)
    out = []
    for i, (n, e) in enumerate(zip(c["segments"], c["errors"])):
        out.append(Measurement(value=_finite(e), reference=None, variant=f"MoorDyn N={n}",
                               metric="periodic fairlead-tension difference / amplitude", sense="info",
                               details={**common, "segments": n, "dt_fraction": c["dt_fraction"],
                                        "step_effect": c["step_effect"].get(str(n)),
                                        **({"figures": [figure]} if i == len(c["segments"]) - 1 else {})}))
    floor = resolution(data)
    increases = sum(1 for a, b in zip(c["errors"], c["errors"][1:]) if not b < a)
    # an increase counts only where both differences stand above the reference's resolution: below
    # it the reference cannot tell which of two MoorDyn runs is closer to the converged line
    resolved = sum(1 for a, b in zip(c["errors"], c["errors"][1:])
                   if not b < a and not (math.isfinite(floor) and min(a, b) <= floor))
    out.append(Measurement(value=float(resolved), reference=0.0, variant="MoorDyn", sense="at_most", tolerance=0.0,
                           metric="segment counts at which the difference grew above the reference's resolution",
                           details={**common, "segments": c["segments"], "errors": c["errors"],
                                    "observed_orders": c["observed_orders"], "resolution": floor,
                                    "strict_increases": increases, "strictly_monotone": c["monotone"],
                                    "tolerance_reason": "MoorDyn converges to the project's line as its segments "
                                                        "grow (its internal damping vanishes with them): the "
                                                        "difference must shrink at every doubling until it is "
                                                        "within the reference's own resolution (the larger of its "
                                                        "time and spatial refinement), where the reference cannot "
                                                        "order two runs; strict_increases says whether it also "
                                                        "shrank below that"}))
    last = c["errors"][-1] if c["errors"] else float("nan")
    out.append(Measurement(value=_finite(last), reference=0.0, variant=f"MoorDyn N={c['segments'][-1]}",
                           sense="at_most", tolerance=DIFFERENCE_200,
                           metric="periodic fairlead-tension difference / amplitude",
                           details={**common, "segments": c["segments"][-1], "physics_checks": data["physics_checks"],
                                    "tolerance_reason": f"{DIFFERENCE_200:g}: MoorDyn's 200-segment difference "
                                                        "(3.4e-4) + the reference's resolution in t and s "
                                                        "(4.1e-4, 3.0e-4), as measured when the bound was set, "
                                                        "doubled: at the resolution differences are not ordered",
                                    "figures": [figure]}))
    return out


#: The case's wall-time limit (s): one run_benchmark at CASE_SETTINGS measured 1047 s on the shared
#: 2-core machine under load on the statics' mesh (and ~28 min with the touchdown ripple of the
#: earlier ramp), past the runner's default 900 s; on the 30 m mesh 222 s on a quiet machine
#: (`riser verify -k dynamics.moordyn.fairlead_tension --force --jobs 1`).  The limit keeps the
#: margin for a loaded machine.
CASE_TIME_LIMIT = 3600.0


def dynamics_case() -> list[Measurement]:
    """One run_benchmark: MoorDyn's differences by segment count and, from the same runs, the
    work-precision records and the speed ratio (so the hour of runs is paid once; the records of
    :func:`speed_measurements` keep their metrics, in this case's area)."""
    data = bd.run_benchmark(settings=CASE_SETTINGS)
    return dynamics_measurements(data) + speed_measurements(data)


def register_dynamics_cases() -> None:
    register(Case(
        name="dynamics.moordyn.fairlead_tension", area="dynamics", variant="dynamic cable",
        reference="MoorDyn v2 at 25, 50, 100, 200 segments against the project's refined run (riser bench dynamics)",
        metric="periodic fairlead-tension difference / amplitude", tolerance=DIFFERENCE_200, sense="at_most",
        quick=False, time_limit=CASE_TIME_LIMIT,
        tolerance_reason="see each record: no increase with the segments above the reference's "
                         "resolution; 2e-3 at 200 segments (DIFFERENCE_200); the speed ratio a target of 10",
        compute=dynamics_case))
