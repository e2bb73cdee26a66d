"""Area ``invariance``: results that must not change under a change of frame or of model.

* ``invariance.planar_vs_3d``: static2d equals static3d on a planar problem (the
  pinned-pinned heavy rod of :mod:`verification.builders.cables`);
* ``invariance.rotation_about_vertical``: static3d is unchanged by a rotation of
  that problem about the vertical axis j;
* ``invariance.quarter_turn``: ``riser solve`` of the SCR in a current laid along z,
  where the seed's Euler angles are singular (solved turned a quarter turn,
  :mod:`analysis.plan_turn`), gives the summary of the same riser laid along x;
* ``invariance.variants.<scene>``: every example scene solved with the model
  :func:`analysis.choose_features` picks for it and with the full 3-D model
  (:mod:`verification.builders.scenes`), compared at the output points:
  positions (x, y, z) over the riser's length L and the effective tension T over
  its largest value.  Both models describe the same physics on the scene (the
  terms the reduced one drops are identically zero there), so the difference
  must be at the solvers' accuracy.

The tolerance of a scene (in each record's details) is 10 x the scene's
collocation tolerance ``solver.tol`` -- each solution carries a relative error
estimate below ``tol`` of each state's scale, so two of them differ by at most
~2 tol, and 10 x leaves room for states whose scale differs from L and max T --
and at least 10 x ``CURRENT_RTOL`` (1e-4) when the current is refreshed from the
shape, since that fixed-point iteration stops once the current the riser sees
changes by less than that fraction.  A scene whose chosen model is already the
full 3-D one gives a ``sense="info"`` record (nothing to compare).  The scene
cases are quick=False: the scenes take seconds to a minute each, and a 3-D cable
or rod variant that is not a preset is generated once on demand (SymPy).

``invariance.time.*`` (:mod:`verification.cases.invariance_time`): the time-domain
solver's tension histories in the planar and the 3-D model, and under a rotation
of a scene about the vertical.
"""
from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

import analysis
from derivation.features import variant_name
from generated import static2d, static3d

from . import invariance_time
from ..builders.cables import ROTATION, L, relative_difference, rotate_about_j, solve_planar_pair, solve_rotated_pair
from ..builders.scenes import build_full_problem, full_features, profile_difference, scene_paths, solve
from ..records import ROOT
from ..registry import Case, Measurement, register

#: Case-name prefix of the model-variant cases (the report's variants section reads it too).
VARIANTS_PREFIX = "invariance.variants."
#: Tolerance factor on the scene's collocation tolerance (module docstring).
TOL_FACTOR = 10.0


# --------------------------------------------------------------------------- #
# frames                                                                      #
# --------------------------------------------------------------------------- #
def planar_vs_3d_case() -> list[Measurement]:
    """static2d vs static3d states of the planar heavy rod at the 2-D mesh points."""
    r2, r3 = solve_planar_pair()
    s = r2.mesh  # mesh points: where the error estimate (<= TOL) holds
    w2, w3 = r2.sol(s), r3.sol(s)
    out = [Measurement(value=relative_difference(w3[static3d.STATE_INDEX[n]], w2[static2d.STATE_INDEX[n]]),
                       reference=0.0, metric=f"max_rel_diff[{n}]") for n in ("T", "Omega_eta", "x", "y")]
    scale = {"Omega_xi": np.max(np.abs(w2[static2d.STATE_INDEX["Omega_eta"]])), "z": L, "theta": 1.0, "psi": 1.0}
    out += [Measurement(value=float(np.max(np.abs(w3[static3d.STATE_INDEX[n]]))) / scale[n], reference=0.0,
                        metric=f"max_rel[{n}]") for n in scale]
    return out


def rotation_case() -> list[Measurement]:
    """The rotated rod's T, |Omega| and positions against the unrotated ones (rotated back)."""
    r3, rr = solve_rotated_pair()
    # the unrotated solution's mesh points, where its error is <= TOL (between them its
    # continuous extension has only the stage order); rr's mesh is finer still
    s = r3.mesh
    w0, w1 = r3.sol(s), rr.sol(s)
    I3 = static3d.STATE_INDEX
    kappa = lambda w: np.hypot(w[I3["Omega_xi"]], w[I3["Omega_eta"]])
    return [Measurement(value=relative_difference(w1[I3["T"]], w0[I3["T"]]), reference=0.0, metric="max_rel_diff[T]"),
            Measurement(value=relative_difference(kappa(w1), kappa(w0)), reference=0.0, metric="max_rel_diff[|Omega|]"),
            Measurement(value=relative_difference(np.stack([w1[I3[n]] for n in ("x", "y", "z")]),
                                                  rotate_about_j(np.stack([w0[I3[n]] for n in ("x", "y", "z")]),
                                                                 ROTATION)),
                        reference=0.0, metric="max_rel_diff[R r]")]


#: What the quarter-turn case compares in ``riser solve --json``'s summary: (label, path into it).
QUARTER_TURN_NUMBERS = (("top T", ("ends", "top", "T_N")), ("anchor T", ("ends", "bottom", "T_N")),
                        ("touchdown s", ("touchdown", "s")), ("max curvature", ("max_curvature", "value")),
                        ("s of the max curvature", ("max_curvature", "s")))


def quarter_turn_case() -> list[Measurement]:
    """``riser solve``'s summary of the SCR in a current laid along z (solved turned a quarter turn)
    against the same riser laid along x: tensions, touchdown, curvature."""
    from ..builders.time_domain import quarter_turn_texts

    along_x, along_z = (analysis.solve_scene(analysis.parse_scene(text, "quarter_turn.toml")).summary
                        for text in quarter_turn_texts(invariance_time.TOL))
    out = []
    for label, keys in QUARTER_TURN_NUMBERS:
        a, b = along_x, along_z
        for k in keys:
            a, b = a[k], b[k]
        out.append(Measurement(value=abs(b - a) / abs(a), reference=0.0, metric=f"|{label} difference| / |{label}|",
                               tolerance=invariance_time.QUARTER_TURN_RTOL, sense="at_most",
                               details={"along_x": a, "along_z": b, "plan_turn_deg": along_z["plan_turn_deg"],
                                        "warnings": along_x["warnings"] + along_z["warnings"],
                                        "user_command": "riser solve SCENE --json",
                                        "tolerance_reason": invariance_time.QUARTER_TURN_REASON}))
    return out


# --------------------------------------------------------------------------- #
# model variants of the example scenes                                        #
# --------------------------------------------------------------------------- #
def variant_figures(scene, pa, pb, chosen: str, full: str, command: str) -> list[dict]:
    """Shape x-y and tension T(s) of the chosen model against the full 3-D one (profile dicts pa, pb)."""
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
    tol = TOL_FACTOR * scene.solver.tol
    reason = (f"{TOL_FACTOR:g} x the scene's collocation tolerance {scene.solver.tol:g}: each solution's error "
              f"estimate is below tol of each state's scale, so the two differ by ~2 tol at most")
    if current_from_shape and TOL_FACTOR * analysis.CURRENT_RTOL > tol:
        tol = TOL_FACTOR * analysis.CURRENT_RTOL
        reason += (f"; raised to {tol:g} = {TOL_FACTOR:g} x CURRENT_RTOL, where the current refresh (a "
                   f"fixed-point iteration on the shape) stops")
    return tol, reason


def compare_scene(path: str | Path) -> list[Measurement]:
    """Solve the scene with its chosen model and with the full 3-D model; the difference."""
    scene = analysis.load_scene(path)
    features, reasons = analysis.choose_features(scene)
    module = analysis.variant_module(features)
    setup = dataclasses.replace(analysis.build_problem(scene, features, module), reasons=tuple(reasons))
    chosen, wall = solve(scene, setup, "chosen")
    name = variant_name(features)
    command = f"riser verify -k '{VARIANTS_PREFIX}{Path(path).stem}' --force"
    details = {"scene": scene.name, "path": str(Path(path).relative_to(ROOT)) if Path(path).is_relative_to(ROOT)
               else str(path), "variant": name, "features": features.as_dict(), "reasons": list(reasons), "states": list(module.STATES),
               "terms_off": analysis.switched_off(features, analysis.model_shape(scene)), "solve_time_s": wall,
               "n_nodes": int(chosen.result.n_nodes), "command": command,
               # what `riser solve` warns of for the scene (outside the model's validity): the report lists it
               "warnings": list(chosen.summary.get("warnings", ())),
               "explain": f"riser solve {Path(path).relative_to(ROOT) if Path(path).is_relative_to(ROOT) else path} --explain"}
    full = full_features(features)
    if full == features.normalised():
        # 1: yes, the chosen model is the full 3-D one (a data record: there is nothing to compare)
        return [Measurement(value=1.0, reference=None, sense="info", metric="chosen_is_full_3d",
                            details={**details, "full_variant": name, "full_features": features.as_dict(),
                                     "full_time_s": wall, "speedup": 1.0,
                                     "note": "the scene needs the full 3-D model: nothing to compare"})]
    full_solution, full_wall = solve(scene, build_full_problem(setup, full), "full 3-D")
    diff = profile_difference(scene, chosen, full_solution)
    pa, pb = diff.pop("profiles")
    tol, reason = tolerance_for(scene, setup.current_from_shape)
    full_name = variant_name(full)
    return [Measurement(value=max(diff["position"], diff["tension"]), reference=0.0, tolerance=tol,
                        details={**details, "full_variant": full_name, "full_features": full.as_dict(),
                                 "full_time_s": full_wall,
                                 "full_states": list(full_solution.setup.module.STATES),
                                 "speedup": full_wall / wall if wall > 0 else None,
                                 "difference": diff, "tolerance_reason": reason,
                                 "figures": variant_figures(scene, pa, pb, name, full_name, command)})]


# --------------------------------------------------------------------------- #
# registration                                                                #
# --------------------------------------------------------------------------- #
def register_cases() -> None:
    """The two frame cases, and one model-variant case per example scene."""
    register(Case(
        name="invariance.planar_vs_3d", area="invariance", variant="static3d",
        reference="static2d vs static3d on the same pinned-pinned heavy rod (theta = psi = z = 0): the 3-D "
                  "equations restricted to the plane are the 2-D ones (seed II.14, II.121-II.126)",
        metric="max |difference| / max |value| at the mesh points", tolerance=1e-9,
        tolerance_reason="each is solved to 1e-11 of the state scale; identical discrete equations on the "
                         "planar subspace give agreement to round-off (measured ~1e-16), and 1e-9 also covers "
                         "different adapted meshes (2 x 1e-11 times the estimate's reliability), while a "
                         "wrong sign or factor in a 3-D term is O(1)",
        compute=planar_vs_3d_case))

    register(Case(
        name="invariance.rotation_about_vertical", area="invariance", variant="static3d",
        reference="static3d: the heavy rod with its end points rotated by 35 deg about the vertical j "
                  "(gravity -W j unchanged) has the same T and |Omega| = sqrt(Omega_xi^2 + Omega_eta^2), and "
                  "positions R r",
        metric="max |difference| / max |value| at the unrotated mesh points", tolerance=1e-9,
        tolerance_reason="the rotated problem is solved to 1e-10 (order 8; its error estimate reaches a "
                         "round-off floor near 1e-10 with theta, psi != 0), the unrotated one to 1e-11; 1e-9 "
                         "leaves a factor 10 for the estimate (measured 3e-11 on |Omega|), while a rotation "
                         "that changed the mechanics (a gravity not along j) changes T by O(1)",
        compute=rotation_case))
    register(Case(
        name="invariance.quarter_turn", area="invariance", variant="scene",
        reference="the SCR in a current laid along z (where the seed's Euler angles are singular: solved turned "
                  "a quarter turn about the vertical) has the summary of the same riser laid along x",
        metric="|difference| / |value| of each number of riser solve's summary",
        tolerance=invariance_time.QUARTER_TURN_RTOL, sense="at_most",
        tolerance_reason=invariance_time.QUARTER_TURN_REASON, compute=quarter_turn_case))
    for path in scene_paths():
        register(Case(
            name=f"{VARIANTS_PREFIX}{path.stem}", area="invariance", variant="scene",
            reference=f"the same scene ({path.name}) solved with the full 3-D model (planar off, torsion on)",
            metric="max_rel_diff[x,y,z / L; T / max T]", tolerance=TOL_FACTOR * 1e-6,
            tolerance_reason="per scene, in the record's details: 10 x the scene's solver.tol (10 x 1e-4 when "
                             "the current is refreshed from the shape); see verification.cases.invariance",
            compute=functools.partial(compare_scene, str(path)), quick=False))
    invariance_time.register_cases()


register_cases()
