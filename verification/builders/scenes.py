"""The example scenes solved with their chosen model and with the full 3-D model.

For every example scene (``scenes/*.toml``) :func:`analysis.choose_features`
picks the smallest model the scene needs (planar or 3-D, rod or cable, torsion,
flow terms, loads).  The model-variant cases (``invariance.variants.<scene>``,
:mod:`verification.cases.invariance`) solve the scene with it
(:func:`analysis.solve_scene`) and again with the full 3-D model -- the same
features with ``planar=False`` and, for a rod, torsion on
(:func:`full_features`, :func:`build_full_problem`) -- and compare the two
solutions at the output points (:func:`profile_difference`).
"""
from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

import analysis
from analysis.boundary import boundary_conditions
from analysis.quantities import profiles
from analysis.setup import elevation_interpolant, problem_segments
from analysis.initial_states import state_guess
from solvers.problem import StaticProblem

from ..records import ROOT

SCENES_DIR = ROOT / "scenes"
#: Output points at which the two solutions are compared.
COMPARE_POINTS = 401


def scene_paths(folder: Path = SCENES_DIR) -> list[Path]:
    """The example scenes (``scenes/*.toml``; ``scenes/invalid/`` holds the bad ones)."""
    return sorted(folder.glob("*.toml"))


def full_features(features):
    """The full 3-D model of a scene: ``features`` with planar off and (for a rod) torsion on."""
    return dataclasses.replace(features, planar=False, torsion=bool(features.bending)).normalised()


def build_full_problem(chosen: analysis.SceneProblem, features) -> analysis.SceneProblem:
    """The SceneProblem of ``chosen``'s scene with the full 3-D model ``features``.

    The steps of :func:`analysis.build_problem` with a 3-D :class:`analysis.ModelShape`,
    so that the end conditions and the segment parameters are the 3-D ones.  The
    centreline estimate, the current refresh and the sea-surface split depend only
    on the scene and the loads, which the full model shares with the chosen one, so
    they are taken from ``chosen``.
    """
    scene = chosen.scene
    module = analysis.variant_module(features)
    reduced = analysis.model_shape(scene)
    shape = analysis.ModelShape(planar=False, cable=reduced.cable, torsion=bool(features.torsion),
                                planar_axis=reduced.planar_axis, reasons=("full 3-D model for comparison",))
    est = chosen.estimate
    y_of_s = elevation_interpolant(est.s, est.y) if chosen.current_from_shape else None
    problem = StaticProblem(module=module, segments=problem_segments(scene, module, shape, y_of_s, chosen.s_surface),
                            bcs=boundary_conditions(scene, module, shape))
    return dataclasses.replace(chosen, features=features, reasons=("full 3-D model",), module=module, shape=shape,
                               problem=problem, guess=state_guess(scene, problem, est))


def solve(scene, setup: analysis.SceneProblem, what: str) -> tuple[analysis.SceneSolution, float]:
    """(solution, wall time in s) of the scene on ``setup``; raises when the solver fails."""
    t0 = time.perf_counter()
    solution = analysis.solve_scene(scene, setup=setup)
    wall = time.perf_counter() - t0
    if not solution.result.success:
        res = solution.result
        raise RuntimeError(f"{scene.name}, {what} model: solver failed (status {res.status}): {res.message}; "
                           f"residual {max(res.residual) if res.residual is not None else 'n/a'}")
    return solution, wall


def profile_difference(scene, a: analysis.SceneSolution, b: analysis.SceneSolution) -> dict:
    """Max differences of two solutions' profiles at :data:`COMPARE_POINTS` points.

    Returns
    -------
    dict
        ``position``: max |dx|, |dy|, |dz| / L; ``tension``: max |dT| / max |T|;
        ``profiles``: the two profile dicts (each name -> (COMPARE_POINTS,)).
    """
    pa = profiles(a.setup, a.result.sol, COMPARE_POINTS)
    pb = profiles(b.setup, b.result.sol, COMPARE_POINTS)
    pos = max(float(np.max(np.abs(pa[c] - pb[c]))) for c in "xyz") / scene.length
    ten = float(np.max(np.abs(pa["T"] - pb["T"]))) / max(float(np.max(np.abs(pb["T"]))), 1e-300)
    return {"position": pos, "tension": ten, "profiles": (pa, pb)}
