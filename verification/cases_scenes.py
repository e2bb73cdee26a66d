"""Model variants of the example scenes: the reduced model against the full 3-D one.

For every example scene (``scenes/*.toml``) :func:`solvers.variant_choice.
choose_features` picks the smallest model the scene needs (planar or 3-D, rod
or cable, torsion, flow terms, loads).  The case solves the scene with it
(:func:`solvers.scene_problem.solve_scene`) and again with the full 3-D model
-- the same features with ``planar=False`` and, for a rod, torsion on -- on the
same scene, and compares the two solutions at the output points: positions
(x, y, z) over the riser's length L and the effective tension T over its
largest value.  Both models describe the same physics on the scene (the terms
the reduced one drops are identically zero there), so the difference must be
at the solvers' accuracy.

The tolerance (per scene, in each record's details) is 10 x the scene's
collocation tolerance ``solver.tol`` -- each solution carries a relative
error estimate below ``tol`` of each state's scale, so two of them differ by at
most ~2 tol, and 10 x leaves room for states whose scale differs from L and
max T -- and at least 10 x ``CURRENT_RTOL`` (1e-4) when the current is refreshed
from the shape, since that fixed-point iteration stops once the current the
riser sees changes by less than that fraction.

A scene whose chosen model is already the full 3-D one gives a ``sense="info"``
record (nothing to compare).  Registered as quick=False: the scenes take
seconds to a minute each, and a 3-D cable or rod variant that is not a preset is
generated once on demand (SymPy).
"""
from __future__ import annotations

import dataclasses
import functools
import time
from pathlib import Path

import numpy as np

from .records import ROOT
from .registry import Case, Measurement, register

SCENES_DIR = ROOT / "scenes"
#: Output points at which the two solutions are compared.
COMPARE_POINTS = 401
#: Tolerance factor on the scene's collocation tolerance (module docstring).
TOL_FACTOR = 10.0


def scene_paths(folder: Path = SCENES_DIR) -> list[Path]:
    """The example scenes (``scenes/*.toml``; ``scenes/invalid/`` holds the bad ones)."""
    return sorted(folder.glob("*.toml"))


def full_features(features):
    """The full 3-D model of a scene: ``features`` with planar off and (for a rod) torsion on."""
    return dataclasses.replace(features, planar=False, torsion=bool(features.bending)).normalised()


def build_full_problem(scene, features):
    """The scene's SceneProblem with the full 3-D model (the steps of scene_problem.build_problem,
    with a 3-D :class:`~solvers.variant_choice.ModelShape` so that the end conditions are the 3-D ones)."""
    from solvers import scene_problem as sp
    from solvers.problem import StaticProblem
    from solvers.variant_choice import ModelShape, model_shape, variant_module

    module = variant_module(features)
    reduced = model_shape(scene)
    shape = ModelShape(planar=False, cable=reduced.cable, torsion=bool(features.torsion),
                       planar_axis=reduced.planar_axis, reasons=("full 3-D model for comparison",))
    est = sp.centreline_estimate(scene)
    if "seabed" in features.loads:
        est = sp.settle_on_seabed(scene, est)
    current = scene.environment.current
    from_shape = "strip" in features.loads and current is not None and not current.is_zero
    split = sp._splits_at_surface(scene, features)
    bcs = sp.boundary_conditions(scene, module, shape)
    s_surface = sp.surface_crossing(scene, est.s, est.y) if split else None
    y_of_s = sp._y_interpolant(est.s, est.y) if from_shape else None
    problem = StaticProblem(module=module, segments=sp._segments(scene, module, shape, y_of_s, s_surface), bcs=bcs)
    guess = sp.state_guess(scene, problem, est)
    return sp.SceneProblem(scene=scene, features=features, reasons=("full 3-D model",), module=module, shape=shape,
                           problem=problem, guess=guess, estimate=est, current_from_shape=from_shape,
                           surface_split=split, s_surface=s_surface)


def _solve(scene, setup, what: str):
    from solvers.scene_problem import solve_scene
    t0 = time.perf_counter()
    solution = solve_scene(scene, setup=setup)
    wall = time.perf_counter() - t0
    if not solution.result.success:
        res = solution.result
        raise RuntimeError(f"{scene.name}, {what} model: solver failed (status {res.status}): {res.message}; "
                           f"residual {max(res.residual) if res.residual is not None else 'n/a'}")
    return solution, wall


def profile_difference(scene, a, b) -> dict:
    """Max differences of two solutions' profiles at :data:`COMPARE_POINTS` points.

    Returns
    -------
    dict
        ``position``: max |dx|, |dy|, |dz| / L; ``tension``: max |dT| / max |T|.
    """
    from solvers.scene_problem import profiles
    pa = profiles(a.setup, a.result.sol, COMPARE_POINTS)
    pb = profiles(b.setup, b.result.sol, COMPARE_POINTS)
    pos = max(float(np.max(np.abs(pa[c] - pb[c]))) for c in "xyz") / scene.length
    ten = float(np.max(np.abs(pa["T"] - pb["T"]))) / max(float(np.max(np.abs(pb["T"]))), 1e-300)
    return {"position": pos, "tension": ten, "profiles": (pa, pb)}


def _figures(scene, pa, pb, chosen: str, full: str, command: str) -> list[dict]:
    step = max(1, len(pa["s"]) // 200)
    shape = {"title": f"{scene.name}: shape, {chosen} against the full 3-D {full}",
             "x_label": "x [m]", "y_label": "y [m]", "log_x": False, "log_y": False, "kind": "line",
             "aspect_equal": True, "command": command,
             "series": [{"label": f"{chosen} (chosen)", "x": pa["x"][::step].tolist(), "y": pa["y"][::step].tolist(),
                         "role": "computed"},
                        {"label": f"{full} (full 3-D)", "x": pb["x"].tolist(), "y": pb["y"].tolist(),
                         "role": "reference"}]}
    tension = {"title": f"{scene.name}: effective tension", "x_label": "s [m]", "y_label": "T [N]",
               "log_x": False, "log_y": False, "kind": "line", "command": command,
               "series": [{"label": f"{chosen} (chosen)", "x": pa["s"][::step].tolist(), "y": pa["T"][::step].tolist(),
                           "role": "computed"},
                          {"label": f"{full} (full 3-D)", "x": pb["s"].tolist(), "y": pb["T"].tolist(),
                           "role": "reference"}]}
    return [shape, tension]


def tolerance_for(scene, current_from_shape: bool) -> tuple[float, str]:
    """(tolerance, reason) of a scene's comparison (module docstring)."""
    from solvers.scene_problem import CURRENT_RTOL
    tol = TOL_FACTOR * scene.solver.tol
    reason = (f"{TOL_FACTOR:g} x the scene's collocation tolerance {scene.solver.tol:g}: each solution's error "
              f"estimate is below tol of each state's scale, so the two differ by ~2 tol at most")
    if current_from_shape and TOL_FACTOR * CURRENT_RTOL > tol:
        tol = TOL_FACTOR * CURRENT_RTOL
        reason += (f"; raised to {tol:g} = {TOL_FACTOR:g} x CURRENT_RTOL, where the current refresh (a fixed-point "
                   f"iteration on the shape) stops")
    return tol, reason


def compare_scene(path: str | Path) -> list[Measurement]:
    """Solve the scene with its chosen model and with the full 3-D model; the difference."""
    from derivation.features import variant_name
    from solvers.scene import load_scene
    from solvers.scene_problem import build_problem
    from solvers.variant_choice import _switched_off, choose_features, model_shape, variant_module

    scene = load_scene(path)
    features, reasons = choose_features(scene)
    module = variant_module(features)
    setup = dataclasses.replace(build_problem(scene, features, module), reasons=tuple(reasons))
    chosen, wall = _solve(scene, setup, "chosen")
    name = variant_name(features)
    command = f"riser verify -k 'variants.scene.{Path(path).stem}' --force"
    details = {"scene": scene.name, "path": str(Path(path).relative_to(ROOT)) if Path(path).is_relative_to(ROOT)
               else str(path), "variant": name, "features": features.as_dict(), "reasons": list(reasons), "states": list(module.STATES),
               "terms_off": _switched_off(features, model_shape(scene)), "solve_time_s": wall,
               "n_nodes": int(chosen.result.n_nodes), "command": command,
               "explain": f"riser solve {Path(path).relative_to(ROOT) if Path(path).is_relative_to(ROOT) else path} --explain"}
    full = full_features(features)
    if full == features.normalised():
        return [Measurement(value=0.0, reference=None, sense="info", metric="chosen_is_full_3d",
                            details={**details, "full_variant": name, "full_time_s": wall, "speedup": 1.0,
                                     "note": "the scene needs the full 3-D model: nothing to compare"})]
    full_setup = build_full_problem(scene, full)
    full_solution, full_wall = _solve(scene, full_setup, "full 3-D")
    diff = profile_difference(scene, chosen, full_solution)
    pa, pb = diff.pop("profiles")
    tol, reason = tolerance_for(scene, setup.current_from_shape)
    full_name = variant_name(full)
    return [Measurement(value=max(diff["position"], diff["tension"]), reference=0.0, tolerance=tol,
                        details={**details, "full_variant": full_name, "full_time_s": full_wall,
                                 "full_states": list(full_solution.setup.module.STATES),
                                 "speedup": full_wall / wall if wall > 0 else None,
                                 "difference": diff, "tolerance_reason": reason,
                                 "figures": _figures(scene, pa, pb, name, full_name, command)})]


def register_cases() -> None:
    """One case per example scene (once)."""
    from .registry import CASES
    for path in scene_paths():
        name = f"variants.scene.{path.stem}"
        if any(c.name == name for c in CASES):
            continue
        register(Case(
            name=name, area="invariance", variant="scene",
            reference=f"the same scene ({path.name}) solved with the full 3-D model (planar off, torsion on)",
            metric="max_rel_diff[x,y,z / L; T / max T]", tolerance=TOL_FACTOR * 1e-6,
            tolerance_reason="per scene, in the record's details: 10 x the scene's solver.tol (10 x 1e-4 when "
                             "the current is refreshed from the shape); see verification.cases_scenes",
            compute=functools.partial(compare_scene, str(path)), quick=False))


register_cases()
