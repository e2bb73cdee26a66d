"""A scene -> the static boundary-value problem of its variant, with its initial guess (set-up only).

:func:`build_problem` chooses the variant (:mod:`analysis.variant_choice`),
loads its module, builds the segments with their parameters
(:mod:`analysis.parameters`), the boundary conditions
(:mod:`analysis.boundary`) and the initial guess (:mod:`analysis.guess`,
:mod:`analysis.initial_states`) into a :class:`SceneProblem`.  :func:`refresh`
rebuilds the shape-dependent parts from a solution.

The sea surface
---------------
The strip loads switch the displaced weight B* off above y = h_w (II.8) and
the current stops there: a jump in the right-hand side.  When the shape crosses
the surface once, the segment holding the crossing is split there
(:func:`surface_pieces`), with h_w moved far beyond each piece so that nothing
switches inside it; the join is refreshed with the current.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np

from derivation.features import Features, variant_name
from solvers.problem import Segment, StaticProblem
from solvers.spline import CubicSpline

from .boundary import boundary_conditions
from .grid import guess_grid
from .guess import CentrelineEstimate, centreline_estimate, settle_on_seabed
from .parameters import segment_params
from .scene import Scene, SegmentSpec
from .shape import ModelShape, StateRows, model_shape
from .initial_states import state_guess
from .variant_choice import choose_features
from .variant_modules import variant_module


#: The refresh stops when the current seen by the riser changes by less than
#: this fraction of its largest speed (the drag then changes by ~2x that).
CURRENT_RTOL = 1e-4


#: Refreshes of the shape-dependent parameters before giving up (each costs a
#: few Newton steps from the previous solution).
MAX_REFRESHES = 12


#: The sea-surface join is refreshed until it moves by less than this fraction of L.
SURFACE_STOL = 1e-9


#: A crossing this close (fraction of L) to a segment end is left there (no sliver segment).
SURFACE_SNAP = 1e-6

#: The strain below which a tension is zero for the model: the effective tension T is measured
#: against at least max EA x this (:func:`scale_floors`).  Far below anything the small-strain model
#: or a riser's gauges resolve (steel's working strains are 1e-4 .. 1e-3); without it a span that
#: carries almost no tension (a pinned jumper under a light load: T ~ EA x 5e-13 from its sag alone)
#: had T measured against its own magnitude, its round-off read as an error no mesh removes (the
#: adaptation refined to the mesh limit) and Newton's steps in T scaled by 1e-12 from a straight guess.
#: That round-off is ~EA x 6e-17 (measured on the steel span): 1e-7 keeps it below tol = 1e-9 (at 1e-9
#: the span still failed at tol = 1e-8), and leaves T resolved to tol x EA x 1e-7, 3e-4 N for steel pipe
#: at tol 1e-6.
STRAIN_RESOLUTION = 1e-7


def scale_floors(scene: Scene, module) -> dict[str, float]:
    """The problem's least state scales (:attr:`solvers.problem.StaticProblem.scale_floors`):
    the tension T at max EA x :data:`STRAIN_RESOLUTION` (N)."""
    if "T" not in module.STATES:
        return {}
    stiffest = max(max(float(seg.EA.at(0.0)), float(seg.EA.at(1.0))) for seg in scene.segments)
    return {"T": stiffest * STRAIN_RESOLUTION}


@dataclasses.dataclass(frozen=True)
class SceneProblem:
    """Everything the solver and the report need about one scene.

    Attributes
    ----------
    scene : Scene
    features : Features
    reasons : list of str
    module : generated module
    shape : ModelShape
    problem : StaticProblem
    guess : tuple (s (G,), w (N, G))
        The initial guess on a fine grid; :meth:`guess_function` is the callable
        s (M,) -> (N, M) handed to the solver.
    estimate : CentrelineEstimate
    current_from_shape : bool
        True when the current depends on y (it must be refreshed from the solution).
    surface_split : bool
        True when the sea surface is a jump of the model (strip loads in water):
        the segment holding the crossing is split there (:func:`surface_pieces`).
    s_surface : float or None
        Where the current split is (m), None when the shape does not cross.
    """

    scene: Scene
    features: Features
    reasons: tuple
    module: Any
    shape: ModelShape
    problem: StaticProblem
    guess: tuple
    estimate: CentrelineEstimate
    current_from_shape: bool
    surface_split: bool = False
    s_surface: float | None = None

    @property
    def variant(self) -> str:
        return variant_name(self.features)

    def guess_function(self) -> Callable[[np.ndarray], np.ndarray]:
        """The initial guess as a callable s (M,) -> (N, M), linear between the guess's grid points."""
        s_nodes, w_nodes = self.guess
        return lambda s: np.array([np.interp(np.asarray(s, dtype=float), s_nodes, row) for row in w_nodes])


def surface_crossing(scene: Scene, s: np.ndarray, y: np.ndarray) -> float | None:
    """The s (m) where a shape crosses the sea surface y = h_w, if it crosses exactly once; else None.

    Interpolated linearly between the points; None in air or when the shape
    stays on one side (or crosses several times: then no split is made and the
    B* switch stays inside the segments).
    """
    env = scene.environment
    if not env.in_water:
        return None
    above = y > env.h_w
    flips = np.nonzero(above[1:] != above[:-1])[0]
    if len(flips) != 1:
        return None
    i = int(flips[0])
    frac = (env.h_w - y[i]) / (y[i + 1] - y[i])
    return float(s[i] + frac * (s[i + 1] - s[i]))


@dataclasses.dataclass(frozen=True)
class Piece:
    """A stretch [s0, s1] of one scene segment, below or above the sea surface or both."""

    spec: SegmentSpec
    s0: float
    s1: float
    side: str  # "both", "below", "above"


def surface_pieces(scene: Scene, s_surface: float | None) -> list[Piece]:
    """The scene's segments, the one holding the sea-surface crossing split there.

    Why: the strip loads switch the displaced weight B* off at y = h_w (II.8) and
    the current stops there, a jump in the right-hand side; inside a collocation
    interval that jump keeps the error estimate from converging, at a segment
    join it is harmless.  The join follows the solution (:func:`refresh`).
    """
    if s_surface is None:
        return [Piece(seg, seg.s0, seg.s1, "both") for seg in scene.segments]
    snap = SURFACE_SNAP * scene.length
    out = []
    for seg in scene.segments:
        if seg.s0 + snap < s_surface < seg.s1 - snap:
            out.append(Piece(seg, seg.s0, s_surface, "below"))
            out.append(Piece(seg, s_surface, seg.s1, "above"))
        else:
            out.append(Piece(seg, seg.s0, seg.s1, "below" if seg.s1 <= s_surface + snap else "above"))
    return out


def problem_segments(scene: Scene, module, shape: ModelShape, y_of_s, s_surface: float | None) -> list[Segment]:
    out = []
    for piece in surface_pieces(scene, s_surface):
        name = piece.spec.name if piece.side == "both" else f"{piece.spec.name} ({piece.side} the surface)"
        out.append(Segment(piece.s0, piece.s1, segment_params(scene, piece.spec, module, shape, y_of_s, piece.side),
                           name))
    return out


def elevation_interpolant(s_nodes: np.ndarray, y_nodes: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """y(s) of a known shape for the shape-dependent loads: a C2 cubic spline through the nodes (n,)
    (not-a-knot, :class:`solvers.spline.CubicSpline`), a callable s (any shape) -> y (that shape).

    Why not linear interpolation: the current U(y(s)) then has a kink at every
    node, a load the collocation sees as non-smooth everywhere; its error
    estimates stall and the mesh grows (measured: the lazy wave in a current,
    tol 1e-6, 1706 nodes and 1.6 s with np.interp).
    """
    return CubicSpline(s_nodes, y_nodes)   # it copies the nodes: a later change of the arrays is not seen


def _splits_at_surface(scene: Scene, features: Features) -> bool:
    """Whether the sea surface is a discontinuity of this model (strip loads in water, law C.21)."""
    return scene.environment.in_water and "strip" in features.loads and features.tension_strain == "C.21"


def build_problem(scene: Scene, features: Features | None = None, module=None,
                  shape: ModelShape | None = None) -> SceneProblem:
    """The StaticProblem of a scene, with its initial guess.

    Parameters
    ----------
    scene : Scene
    features : Features, optional
        Default :func:`~analysis.variant_choice.choose_features`.
    module : module, optional
        Default :func:`~analysis.variant_modules.variant_module` of the features.
    shape : ModelShape, optional
        Default :func:`~analysis.shape.model_shape` of the scene; a planar scene solved by the 3-D
        model passes its :func:`~analysis.shape.lifted_shape` (with the lifted scene).

    Returns
    -------
    SceneProblem
    """
    reasons: list[str] = []
    if features is None:
        features, reasons = choose_features(scene)
    module = module if module is not None else variant_module(features)
    shape = shape if shape is not None else model_shape(scene)
    est = centreline_estimate(scene)
    if "seabed" in features.loads:
        est = settle_on_seabed(scene, est)
    current = scene.environment.current
    from_shape = "strip" in features.loads and current is not None and not current.is_zero
    split = _splits_at_surface(scene, features)
    bcs = boundary_conditions(scene, module, shape)
    s_surface = surface_crossing(scene, est.s, est.y) if split else None
    y_of_s = elevation_interpolant(est.s, est.y) if from_shape else None
    problem = StaticProblem(module=module, segments=problem_segments(scene, module, shape, y_of_s, s_surface), bcs=bcs,
                            scale_floors=scale_floors(scene, module))
    guess = state_guess(scene, problem, est)
    return SceneProblem(scene=scene, features=features, reasons=tuple(reasons), module=module, shape=shape,
                        problem=problem, guess=guess, estimate=est, current_from_shape=from_shape,
                        surface_split=split, s_surface=s_surface)


def refresh(sp: SceneProblem, sol) -> SceneProblem:
    """The same problem with the current and the sea-surface join taken from ``sol`` (s (M,) -> (N, M)).

    Unchanged when neither depends on the shape.
    """
    if not (sp.current_from_shape or sp.surface_split):
        return sp
    s = guess_grid(sp.scene)
    y = np.asarray(sol(s))[StateRows(sp.module)["y"]]
    y_of_s = elevation_interpolant(s, y) if sp.current_from_shape else None
    s_surface = surface_crossing(sp.scene, s, y) if sp.surface_split else None
    if not sp.current_from_shape and s_surface is None and sp.s_surface is None:
        return sp  # stays below (or above) the surface: nothing depends on the shape
    segments = problem_segments(sp.scene, sp.module, sp.shape, y_of_s, s_surface)
    return dataclasses.replace(sp, problem=dataclasses.replace(sp.problem, segments=segments), s_surface=s_surface)


def current_seen(sp: SceneProblem, s: np.ndarray) -> np.ndarray:
    """The current speed the problem's parameters hold at s (m/s), for the refresh test."""
    out = np.zeros_like(s)
    for seg in sp.problem.segments:
        mask = (s >= seg.s0) & (s <= seg.s1)
        if mask.any():
            vals = seg.evaluate(s[mask])
            ux = np.broadcast_to(np.asarray(vals.get("U_cx", 0.0)), s[mask].shape)
            uz = np.broadcast_to(np.asarray(vals.get("U_cz", 0.0)), s[mask].shape)
            out[mask] = np.hypot(ux, uz)
    return out


def refresh_change(before: SceneProblem, after: SceneProblem) -> tuple[bool, dict]:
    """(settled, what changed) between two refreshes of the shape-dependent parameters."""
    grid = guess_grid(before.scene)
    info: dict[str, float] = {}
    settled = True
    if before.current_from_shape:
        u0, u1 = current_seen(before, grid), current_seen(after, grid)
        peak = max(float(np.max(np.abs(u1))), 1e-12)
        info["current_change"] = float(np.max(np.abs(u1 - u0))) / peak
        settled &= info["current_change"] <= CURRENT_RTOL
    if before.surface_split:
        a, b = before.s_surface, after.s_surface
        moved = 0.0 if a == b else (abs(a - b) if a is not None and b is not None else float("inf"))
        info["surface_join_moved_m"] = moved
        settled &= moved <= SURFACE_STOL * before.scene.length
    return bool(settled), info
