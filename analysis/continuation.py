r"""Continuation of a scene in one of its values: ``riser solve SCENE --continue KEY --to VALUE``.

What it does
------------
A scene value named by its key path (:func:`analysis.keypaths.resolve_key_path`:
``segments[0].EI``, ``ends.top.force.y``, ``ends.top.vessel_offset.x``,
``contents.flow_speed``, ``environment.current.speed`` ...) is the parameter
lambda of F(U, lambda) = 0, the collocation equations (:class:`solvers.collocation.
Discretization`) of the scene's static problem (II.117 in 3-D, II.120 planar) on a
fixed mesh.  For every lambda the scene is rebuilt from its TOML with the value
set and validated by the loader (:func:`analysis.reader.scene_from_raw`), and the
problem's parameters and boundary conditions are rebuilt from it
(:func:`analysis.parameters.segment_params`, :func:`analysis.boundary.
boundary_conditions`); the generated model is chosen once, for the whole range,
and reused (never re-derived).  The branch is followed by
:mod:`solvers.continuation`:

* ``natural``: lambda steps of (to - from)/steps at most, tangent predictor
  U + dlambda dU/dlambda, Newton at fixed lambda (stops at a fold);
* ``arclength`` (default): pseudo-arclength (Keller), tangent predictor, the
  bordered Newton system, passes folds.

Each step starts from the previous point; folds (a sign change of dlambda/ds)
and bifurcations (a sign change of det of the bordered matrix, det J for the
natural method) are located on the segment where they occur, with the bracket
width in lambda reported as their tolerance (``lam_tol``).  A sign change is
reported as a bifurcation only when it is confirmed (located to ``lam_tol``, the
determinant zero there, a null vector and a second branch direction:
:func:`solvers.continuation.confirm_bifurcation`); otherwise as an
``"unconfirmed sign change"`` with the reason -- e.g. where a step lands across
the small gap of a slightly imperfect bifurcation, as on the post-buckled Euler
column where its ends meet (~2.18 P_cr: the weightless elastica bifurcates there,
the loop rotating about the meeting ends, but on a mesh that is not symmetric end
to end the branch folds back just before, and the step lands on the branch
beyond).  With
``switch_branch`` the run follows, from the first confirmed bifurcation, the
branch that bifurcates (:func:`solvers.continuation.switch_branch`).

Names: the parameter is echoed as the user wrote it (``ends.top.vessel_offset.z``,
:func:`given_name`) in messages, the summary and the files; the canonical key path
(``ends.top.vessel_offset[1]``) is ``SceneBranch.path.text`` and the JSON's
``parameter_canonical``.

Between steps
-------------
* The current and the sea-surface join, which depend on the shape (module
  docstring of :mod:`analysis.parameters`), are refreshed from the accepted
  point and the point re-corrected at its lambda until they settle
  (``CURRENT_RTOL``, ``SURFACE_STOL``), so that every recorded point solves the
  scene, not a lagged one.
* The collocation error estimate (the solver's, at the mesh points) is computed
  at every point -- the start and the first point after a branch switch
  included; above the scene's tolerance (:data:`REMESH_FACTOR` = 1) the mesh is
  adapted by :func:`solvers.collocation.solve_static` from that point to
  ``REMESH_MARGIN`` x tol, and the branch goes on on the new mesh.  Every
  recorded point's estimate is therefore <= tol (the summary gives the largest
  and counts the points above).

The metric
----------
The driver measures steps (arclength, the predictor's distance, the tangent's
turn) in the states scaled by :func:`continuation_scales` (the forces' floor raised by
:func:`range_force_scales` where the parameter is a load growing from nothing) and weighted by each
collocation point's share of the riser (:func:`point_scales`): an L2 norm along
s, not a mean over the points.  Why: the adapted mesh crowds its points into
the boundary layers (the touchdown), and with every point weighted alike a
parameter that moves the touchdown (buoyancy coverage of a lazy wave: ~4 km of
touchdown travel per unit coverage) had its steps measured by the few metres
where the touchdown passed; the continuation then crawled (220 steps reached
coverage 0.32 from 0.3 against 0.36 asked).

One step is one call of the continuation driver with ``max_steps=1``; the step
size is adapted here as the driver would (x clip(n_opt / iterations, 1/2, 2)).

A failing step (the corrector did not converge down to the smallest step) stops
the run; :class:`SceneBranch` then says at which step and parameter, the
relative residual of the last corrector iterate (max over rows of |F_i| /
(|J| max(|U|, scale))_i, dimensionless) and the reason, and keeps the points
computed.

Units: SI, the parameter in the unit of its key (degrees for ``*_deg`` keys).
Shapes: U (n,) with n = N x P (N states, P collocation points).
"""
from __future__ import annotations

import collections
import dataclasses
import math
import time
from typing import Any, Callable, Mapping

import numpy as np

from derivation.features import Features, variant_name
from solvers import continuation as cont
from solvers.collocation import Discretization, solve_static
from solvers.problem import StaticProblem
from solvers.status import MessageStatus

from .boundary import boundary_conditions
from .continuation_request import Request, given_name, request_for  # noqa: F401 (request_for: re-exported)
from .grid import guess_grid
from .keypaths import KeyPath, resolve_key_path, unread_by
from .loads import current_speed
from .messages import SceneError
from .quantities import extreme, from_vertical_deg, lateral_deflection, profiles, touchdown
from .reader import scene_from_raw
from .scene import Scene
from .setup import (CURRENT_RTOL, MAX_REFRESHES, SURFACE_STOL, SceneProblem, build_problem, elevation_interpolant,
                    problem_segments, scale_floors, surface_crossing)
from .plan_turn import turn_angle, turned_scene
from .shape import StateRows, model_shape, three_d_ends
from .statics import solve_scene
from .validity import solution_warnings, unreachable_warnings, warnings_by_kind
from .variant_choice import choose_features
from .variant_modules import variant_module


#: Newton's tolerance on the scaled step (scales: :func:`continuation_scales`): the
#: algebraic error left, ~tol^2, is far below the collocation error (>= 1e-10 relative).
NEWTON_TOL = 1e-9


#: Bracket width of a located event, relative to |to - from|: 1e-9 of the range is
#: below the discretisation error of a critical load at the scenes' tolerances
#: (1e-6 ... 1e-8) and above the round-off floor (eps cond(J) ~ 1e-12).
LOCATE_RTOL = 1e-9


#: Target corrector iterations of the step adaptation (the step grows when fewer, shrinks when more).
#: 8, not the 4 of smooth problems: where the touchdown moves along the riser the contact load
#: switches on and off at collocation points during the correction (a semi-smooth Newton), which
#: takes 7-9 iterations at any step size, so a target of 4 halved every step.  Measured on the lazy
#: wave's module coverage 0.3 -> 0.36 (20 steps asked): 102 points and 49 s at 4, 28 and 30 s at 6,
#: 22 and 21 s at 8; the steps of a smooth branch stay bounded by 1/steps and the turn/correction tests.
N_OPT = 8


#: Largest turn of the branch tangent over one step (rad), both methods: 0.3 rad, as
#: solvers.continuation's arclength default, keeps the tangent predictor's error
#: (~ step x angle / 2) inside Newton's basin; for the natural method it also stops
#: a step that would land past a fold on another branch (continue_natural, max_angle).
MAX_ANGLE = 0.3


#: Smallest step, relative to the first: below it a step has failed.
MIN_STEP_FRACTION = 1e-4


#: Steps allowed per requested step before giving up (a branch that winds).
MAX_STEPS_FACTOR = 10


#: The mesh is adapted when a point's error estimate exceeds this multiple of the tolerance.
#: 1: a branch point is the scene solved at that value, so it is held to the bound a single
#: solve guarantees (:func:`analysis.statics.solve_scene`: estimate <= tol), and every
#: recorded point satisfies it.  Slack above 1 would record points up to that multiple of
#: tol; the remeshing margin below already keeps remeshing rare.
REMESH_FACTOR = 1.0


#: ... to this fraction of the tolerance, so that the new mesh holds for several steps
#: (a touchdown point that moves along the seabed takes its refined zone with it).
REMESH_MARGIN = 0.1


#: Discretisations kept per mesh (residual, Jacobian and dF/dlambda at lambda +- h).
DISC_CACHE = 8


def _strip_label(message: str, label: str) -> str:
    return message[len(label) + 2:] if message.startswith(label + ": ") else message


def merged_features(a: Features, b: Features) -> Features | None:
    """One model for both ends of the range, or None when their shapes differ.

    The terms a scene value can switch on (internal flow, varying rigidity, the
    strip loads, seabed contact) are kept when either end needs them: a term whose
    coefficient is zero contributes nothing, so the larger model solves the
    smaller one's problem exactly.  Planar/3-D, torsion and cable/rod change the
    unknowns themselves, which a continuation cannot carry.
    """
    if (a.planar, a.torsion, a.bending) != (b.planar, b.torsion, b.bending):
        return None
    loads = set(a.loads) | set(b.loads)
    if {"strip", "general"} <= loads:
        loads.discard("general")     # the strip loads contain the general weight terms
    ordered = tuple(ld for ld in ("general", "strip", "seabed") if ld in loads)
    return dataclasses.replace(a, internal_flow=a.internal_flow or b.internal_flow,
                               varying_rigidity=a.varying_rigidity or b.varying_rigidity, loads=ordered).normalised()


class SceneFamily:
    """Scenes and static problems along the parameter, with one model.

    Parameters
    ----------
    raw : mapping
        The scene's TOML, parsed.
    label : str
        The file, for messages.
    path : KeyPath
    name : str, optional
        The key path as the user wrote it (``ends.top.vessel_offset.z``), which every
        message and output echoes; default the canonical ``path.text``
        (``ends.top.vessel_offset[1]``), which a reader could take for another axis.
    """

    def __init__(self, raw: Mapping[str, Any], label: str, path: KeyPath, name: str | None = None):
        self.raw, self.label, self.path = raw, label, path
        self.name = name or path.text
        self._scenes: collections.OrderedDict = collections.OrderedDict()
        self.features = self.module = self.shape = None
        self.lifted, self.turn = False, 0.0

    def scene(self, lam: float) -> Scene:
        """The validated scene with the parameter at ``lam`` (cached); SceneError when invalid."""
        lam = float(lam)
        if lam not in self._scenes:
            scene = scene_from_raw(self.path.with_value(self.raw, lam), self.label)
            self._scenes[lam] = turned_scene(scene, self.turn) if self.turn else scene
            if len(self._scenes) > 4 * DISC_CACHE:
                self._scenes.popitem(last=False)
        return self._scenes[lam]

    def checked_scene(self, lam: float, which: str) -> Scene:
        """scene(lam) with an invalid value reported as ``<which> <lam>: <the loader's message>``."""
        try:
            return self.scene(lam)
        except SceneError as exc:
            raise SceneError(f"{self.label}: {which} {lam:g} for {self.name}: "
                             f"{_strip_label(str(exc), self.label)}") from None

    def choose_model(self, start: float, to: float) -> None:
        """The features, module and shape for the whole range (SceneError when the model's unknowns change).

        A range planar at one end and 3-D at the other (a hang-off moved out of the plane from z = 0)
        is *lifted*: the 3-D model at every value (:func:`analysis.shape.lifted_shape`), which solves
        the planar scenes exactly, with the 3-D end's torsion.
        """
        fa, _ = choose_features(self.checked_scene(start, "--from"))
        fb, _ = choose_features(self.checked_scene(to, "--to"))
        merged = fa if fa == fb else merged_features(fa, fb)
        self.lifted = merged is None and fa.bending == fb.bending and fa.planar != fb.planar
        if self.lifted:
            three_d, at = (fb, to) if fa.planar else (fa, start)
            merged = merged_features(dataclasses.replace(fa, planar=False, torsion=three_d.torsion),
                                     dataclasses.replace(fb, planar=False, torsion=three_d.torsion))
        if merged is None:
            sa, sb = model_shape(self.scene(start)), model_shape(self.scene(to))
            raise SceneError(f"{self.label}: --continue {self.name}: the model changes over the range "
                             f"({sa.label} at {start:g}, {sb.label} at {to:g}); expected a range within one "
                             f"model (the unknowns cannot change along a branch)")
        # a riser running nearer z than x at the start is followed turned (analysis.plan_turn)
        self.turn = turn_angle(self.scene(start))
        self._scenes.clear()
        self.features, self.module = merged, variant_module(merged)
        self.shape = model_shape(self.scene(at if self.lifted else start))

    def model_scene(self, lam: float) -> Scene:
        """scene(lam) as the family's model reads it: a planar one's ends lifted in a lifted range."""
        scene = self.scene(lam)
        return three_d_ends(scene) if self.lifted and model_shape(scene).planar else scene

    def problem(self, lam: float, y_of_s, s_surface):
        """The StaticProblem at ``lam`` (the current frozen at ``y_of_s``, the surface join at ``s_surface``)."""
        scene = self.model_scene(lam)
        segments = problem_segments(scene, self.module, self.shape, y_of_s, s_surface)
        return StaticProblem(module=self.module, segments=segments,
                             bcs=boundary_conditions(scene, self.module, self.shape),
                             scale_floors=scale_floors(scene, self.module))


def _fractions(disc) -> list[np.ndarray]:
    """The mesh of every problem segment as fractions of the segment, [0 ... 1]."""
    out = []
    for seg, x in zip(disc.problem.segments, disc.segment_meshes):
        out.append((np.asarray(x, dtype=float) - seg.s0) / (seg.s1 - seg.s0))
    return out


def _mesh(problem, fractions: list[np.ndarray]) -> np.ndarray:
    """The mesh of ``problem`` with each segment's points at the given fractions (lengths may change)."""
    parts = [seg.s0 + f * (seg.s1 - seg.s0) for seg, f in zip(problem.segments, fractions)]
    return np.unique(np.concatenate(parts))


class FrozenSystem:
    """F(U, lambda) on one mesh with the shape-dependent loads frozen: a :class:`solvers.continuation.System`.

    Parameters
    ----------
    family : SceneFamily
    fractions : list of ndarray
        The mesh per problem segment, as fractions (:func:`_fractions`).
    order : int
        Collocation order.
    y_of_s : callable or None
        Elevation the current is read at (None: no shape-dependent current).
    s_surface : float or None
        The sea-surface join.
    """

    def __init__(self, family: SceneFamily, fractions, order: int, y_of_s, s_surface):
        self.family, self.fractions, self.order = family, fractions, order
        self.y_of_s, self.s_surface = y_of_s, s_surface
        self._discs: collections.OrderedDict = collections.OrderedDict()
        self.last_error: str = ""

    def disc(self, lam: float):
        """The Discretization at ``lam`` (cached), or None when the scene is invalid there."""
        lam = float(lam)
        if lam not in self._discs:
            try:
                problem = self.family.problem(lam, self.y_of_s, self.s_surface)
            except SceneError as exc:
                self.last_error = f"the scene is invalid at {self.family.name} = {lam:.10g}: " \
                                  f"{_strip_label(str(exc), self.family.label)}"
                return None
            self._discs[lam] = Discretization(problem, _mesh(problem, self.fractions), self.order)
            if len(self._discs) > DISC_CACHE:
                self._discs.popitem(last=False)
        return self._discs[lam]

    def keep(self, lam: float, disc) -> None:
        """Use ``disc`` (a Discretization on this system's mesh) at ``lam``."""
        self._discs[float(lam)] = disc

    def forget(self) -> None:
        """Drop the cached discretisations (they are rebuilt from the family's problems)."""
        self._discs.clear()

    def residual(self, U: np.ndarray, lam: float) -> np.ndarray:
        d = self.disc(lam)
        return np.full(U.size, np.nan) if d is None else d.residual(U)

    def jacobian(self, U: np.ndarray, lam: float):
        d = self.disc(lam)
        if d is None:
            raise SceneError(self.last_error)
        return d.jacobian(U)

    def d_lambda(self, U: np.ndarray, lam: float) -> np.ndarray:
        """dF/dlambda: central differences (the driver's step, 1e-6 max(1, |lambda|)), one-sided where
        the scene is invalid on one side: a value at the edge of its range (``contents.density`` or a
        damping from 0, whose negative is refused) has the derivative into its range, not NaN."""
        h = 1e-6 * max(1.0, abs(lam))
        up, down = self.residual(U, lam + h), self.residual(U, lam - h)
        if np.all(np.isfinite(up)) and np.all(np.isfinite(down)):
            return (up - down) / (2.0 * h)
        here = self.residual(U, lam)
        return (up - here) / h if np.all(np.isfinite(up)) else (here - down) / h

    def system(self) -> cont.System:
        return cont.System(residual=self.residual, jacobian=self.jacobian, d_lambda=self.d_lambda)


def step_outputs(sp: SceneProblem, sol, points: int) -> tuple[dict, dict]:
    """(outputs, profiles) of one solved point: every name of :data:`analysis.schema.MONITOR_OUTPUTS`.

    The outputs come from the continuous solution (end values, and the extremes
    and the touchdown of :mod:`analysis.quantities`); the profiles on the
    ``points`` output points only draw the shapes.  ``touchdown_s_m`` is NaN
    when the riser does not touch the seabed.
    """
    prof = profiles(sp, sol, points)
    td = touchdown(sp, sol)
    out = {
        "lateral_deflection_m": lateral_deflection(sp, sol),
        "top_T_N": float(prof["T"][-1]), "bottom_T_N": float(prof["T"][0]),
        "top_P_N": float(prof["P"][-1]), "bottom_P_N": float(prof["P"][0]),
        "max_T_N": extreme(sp, sol, "T")["value"], "min_T_N": extreme(sp, sol, "T", largest=False)["value"],
        "top_from_vertical_deg": from_vertical_deg(prof, -1), "bottom_from_vertical_deg": from_vertical_deg(prof, 0),
        "top_x_m": float(prof["x"][-1]), "top_y_m": float(prof["y"][-1]), "top_z_m": float(prof["z"][-1]),
        "max_curvature_per_m": extreme(sp, sol, "curvature")["value"],
        "max_bending_moment_Nm": extreme(sp, sol, "bending_moment")["value"],
        "touchdown_s_m": float(td["s"]) if td else math.nan,
    }
    return out, prof


def continuation_scales(disc, U: np.ndarray, length: float) -> np.ndarray:
    """Per-state scales (N,) of the continuation metric.

    The solver's state scales (the largest magnitude of each state, floored by
    states of the same unit) with physical floors, so that a state that is zero
    on the starting branch (x of a straight column, Omega) is measured on the
    scale of the riser and not on 1e-12: lengths L, angles 1 rad, curvatures
    1/L, forces the largest force state.
    """
    scale = np.array(disc.state_scale(U), dtype=float)
    units = disc.units
    force = max([scale[i] for i, u in enumerate(units) if u == "N"] or [1.0])
    floor = {"m": length, "rad": 1.0, "rad/m": 1.0 / length, "N": force, "N*m": force * length}
    return np.array([max(s, floor.get(u, 0.0)) for s, u in zip(scale, units)])


def range_force_scales(state_scale: np.ndarray, disc, system: cont.System, U: np.ndarray, lam: float,
                       metric: cont.Metric, span: float, length: float) -> np.ndarray:
    """The state scales (N,) with the force floor of :func:`continuation_scales` raised to the change
    of the force states over the range ``span`` that the start's rate dU/dlam predicts.

    The start's forces are the floor's measure unless the parameter is itself a load growing from
    nothing: a weightless pipe whose overpressure goes from 0 to 8 MPa, free to slide at a wall-force
    end (T = -p A_i), starts at T ~ 0.1 N, where an arclength step of 1/steps moved T by a few newtons
    (803 Pa a step, 180 steps reached 0.145 MPa of 8).  Each force state's rate is its L2 mean along
    s (the metric's weights, :func:`point_scales`); the largest, times the range, floors the forces
    (times L the moments).  A start at a fold (dlam/d(arclength) = 0) has no rate: the scales stay.
    """
    tangent = cont.tangent(system, U, lam, metric)
    if not abs(tangent[-1]) > 0.0:
        return state_scale
    rate = (tangent[:-1] / tangent[-1]).reshape(-1, len(state_scale))
    q = _point_shares(disc)
    mean_rate = np.sqrt((q[:, None] * rate ** 2).sum(axis=0) / q.sum())
    forces = [i for i, u in enumerate(disc.units) if u == "N"]
    if not forces:
        return state_scale
    change = span * float(max(mean_rate[i] for i in forces))
    floor = {"N": change, "N*m": change * length}
    return np.array([max(s, floor.get(u, 0.0)) for s, u in zip(state_scale, disc.units)])


def _point_shares(disc) -> np.ndarray:
    """q (P,): the share of the riser (m) that each collocation point's quadrature weight covers."""
    q = np.zeros(disc.n_points)
    np.add.at(q, disc.interval_points, disc.h[:, None] * disc.tableau.b[None, :])
    return q


def point_scales(state_scale: np.ndarray, disc) -> np.ndarray:
    """The scale (n,) of every unknown: its state's scale (N,) over sqrt(q_p / mean q), q_p the share of
    the riser (m) that point p's quadrature weight covers.

    The driver's metric is mean(dU^2 / scale^2), which these scales make
    sum_p q_p |dU_p / state_scale|^2 / sum q: the L2 norm along s of the change
    (module docstring, "The metric").  The Newton test (the largest scaled
    step) is looser by sqrt(mean q / q_p) in the shortest cells, ~10x at the
    touchdown of the example scenes: ~1e-8 there, two decades below the
    default collocation tolerance (1e-6) every point is held to by its error
    estimate.
    """
    q = _point_shares(disc)
    return (np.asarray(state_scale, dtype=float)[None, :] * np.sqrt(q.mean() / q)[:, None]).ravel()


def relative_residual(system: cont.System, U: np.ndarray, lam: float, scale: np.ndarray) -> float:
    """max_i |F_i| / (|J| max(|U|, scale))_i: the residual relative to the size of each row's terms."""
    F = np.asarray(system.residual(U, lam), dtype=float)
    if not np.all(np.isfinite(F)):
        return math.inf
    J = system.jacobian(U, lam)
    size = abs(J) @ np.maximum(np.abs(U), scale)
    return float(np.max(np.abs(F) / np.maximum(size, np.finfo(float).tiny)))


@dataclasses.dataclass
class StepRecord:
    """One point of the branch.

    Attributes
    ----------
    step : int
        0 for the start.
    branch : int
        0 the starting branch, 1 after a branch switch.
    parameter : float
    outputs : dict
        :data:`analysis.schema.MONITOR_OUTPUTS` -> float.
    iterations : int
        Corrector iterations of the step (refreshes and remeshing included).
    status : str
        ``"start"``, ``"ok"``, ``"target"`` (the point at exactly ``to``), ``"switched"``.
    error_estimate : float
        The collocation error estimate at the point.
    n_nodes : int
    warnings : tuple of str
        The point's validity warnings (:func:`analysis.validity.solution_warnings`: strain,
        bending strain, a cable in compression, the Euler-angle singularity ...).
    """

    step: int
    branch: int
    parameter: float
    outputs: dict
    iterations: int
    status: str
    error_estimate: float
    n_nodes: int
    warnings: tuple = ()


@dataclasses.dataclass
class SceneBranch:
    """The result of :func:`run_continuation` (scipy-style: status, message, success).

    Attributes
    ----------
    status : BranchStatus
        REACHED (0) reached ``to``; STEP_FAILED (1) a step failed; TURNED_BACK (2)
        the branch left the range on the side of ``from`` (it turned back at a
        fold); STEP_BUDGET (3) the step budget ran out; START_FAILED (4) the start
        did not solve.
    message : str
    success : bool
        status == 0.
    points : list of StepRecord
        Every point's error estimate is <= ``tol`` (the mesh is adapted above it,
        :data:`REMESH_FACTOR`); the summary counts the points above it all the same.
    events : list of dict
        ``kind`` (bifurcation, fold, or "unconfirmed sign change": the bifurcation
        test changed sign but no bifurcation was confirmed there,
        :func:`solvers.continuation.confirm_bifurcation`), ``parameter``,
        ``lam_tol``, ``converged``, ``step`` (between points step - 1 and step),
        ``branch``, ``outputs``, ``reason`` (why a sign change is unconfirmed, or
        why a location did not converge; None otherwise) and ``checks`` (the
        confirmation's ratios, :class:`solvers.continuation.Event`; None for a fold).
    failure : dict or None
        ``step``, ``parameter``, ``residual`` (relative, :func:`relative_residual`;
        for a start that did not solve, ``residual_measure = "scaled"``: the
        collocation solver's scaled residual, and ``warnings``: its summary's, why it may have had no
        equilibrium), ``reason``.
    tol : float
        The collocation tolerance of the run.
    lifted : bool
        The scene is planar at some values and 3-D at others: the 3-D model at every value.
    """

    scene: Scene
    path: KeyPath
    request: Request
    variant: str
    status: BranchStatus
    message: str
    points: list
    events: list
    failure: dict | None
    wall_time: float
    shapes: list = dataclasses.field(default_factory=list)
    planar: bool = True
    tol: float = math.nan
    lifted: bool = False

    @property
    def success(self) -> bool:
        return self.status == BranchStatus.REACHED

    @property
    def name(self) -> str:
        """The parameter's key path as the user wrote it (``path.text`` is the canonical form)."""
        return given_name(self.request.parameter)

    @property
    def points_above_tol(self) -> int:
        """How many points have an error estimate above ``tol`` (0 unless a point escaped the remeshing)."""
        return sum(1 for p in self.points if not p.error_estimate <= self.tol)

    def validity_warnings(self) -> list[dict]:
        """Each kind of validity warning along the branch once: ``warning`` (its text at the first point
        that has it), ``parameter`` (that point's value), ``points`` (how many points have it).  A kind
        is a warning's text up to its first number (the numbers change from point to point)."""
        return [{"warning": w["warning"], "parameter": w["value"], "points": w["count"]}
                for w in warnings_by_kind((p.parameter, p.warnings) for p in self.points)]

    def summary(self) -> dict:
        """JSON-ready summary of the branch (what ``--json`` prints)."""
        clean = lambda v: None if isinstance(v, float) and not math.isfinite(v) else v  # noqa: E731
        return {
            "scene": self.scene.name, "variant": self.variant, "parameter": self.name,
            "parameter_canonical": self.path.text, "unit": self.path.unit,
            "from": self.points[0].parameter if self.points else self.request.start,
            "to": self.request.to, "method": self.request.method, "monitor": self.request.monitor,
            "switch_branch": self.request.switch_branch, "lifted": self.lifted,
            "plan_turn_deg": self.scene.plan_turn,
            "status": self.status, "success": self.success, "message": self.message,
            "n_points": len(self.points), "wall_time_s": self.wall_time, "tol": clean(self.tol),
            "max_error_estimate": clean(max((p.error_estimate for p in self.points), default=math.nan)),
            "points_above_tol": self.points_above_tol, "warnings": self.validity_warnings(),
            "events": [{k: clean(v) if not isinstance(v, dict) else {a: clean(b) for a, b in v.items()}
                        for k, v in e.items()} for e in self.events],
            "failure": None if self.failure is None else {k: clean(v) for k, v in self.failure.items()},
            "points": [{"step": p.step, "branch": p.branch, "parameter": p.parameter, "status": p.status,
                        "iterations": p.iterations, "error_estimate": clean(p.error_estimate),
                        "n_nodes": p.n_nodes, **{k: clean(v) for k, v in p.outputs.items()},
                        "warnings": list(p.warnings)} for p in self.points],
        }


class BranchStatus(MessageStatus):
    """How a scene continuation ended (:attr:`SceneBranch.status`), with the sentence that says so."""

    REACHED = 0, "reached the end value"
    STEP_FAILED = 1, "a step failed"
    TURNED_BACK = 2, "the branch turned back past the start value"
    STEP_BUDGET = 3, "took the maximum number of steps"
    START_FAILED = 4, "the start did not solve"


class _Runner:
    """The state of a run: the current mesh's system, point, tangent and step size."""

    def __init__(self, family: SceneFamily, request: Request, start: float, tol: float, order: int,
                 max_nodes: int, progress: Callable[[str, dict], None]):
        self.family, self.request, self.start, self.tol = family, request, start, tol
        self.order, self.max_nodes, self.report = order, max_nodes, progress
        self.range = abs(request.to - start)
        self.bounds = (min(start, request.to), max(start, request.to))
        self.direction = math.copysign(1.0, request.to - start)
        self.points: list[StepRecord] = []
        self.events: list[dict] = []
        self.shapes: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []
        self.branch = 0

    # -- set-up ------------------------------------------------------------
    def adopt(self, disc, U, lam, sp: SceneProblem, y_of_s, s_surface):
        """Take ``disc``'s mesh for the following steps."""
        self.sp = sp
        self.system_holder = FrozenSystem(self.family, _fractions(disc), self.order, y_of_s, s_surface)
        self.system_holder.keep(lam, disc)
        self.system = self.system_holder.system()
        if not hasattr(self, "state_scale"):
            self.state_scale = continuation_scales(disc, U, self.family.scene(lam).length)
            self.scale = point_scales(self.state_scale, disc)
            self.metric = cont.Metric.make(disc.n, self.scale, self.range)
            self.state_scale = range_force_scales(self.state_scale, disc, self.system, U, lam, self.metric,
                                                  self.range, self.family.scene(lam).length)
        self.scale = point_scales(self.state_scale, disc)
        self.metric = cont.Metric.make(disc.n, self.scale, self.range)

    # -- one point's bookkeeping --------------------------------------------
    def point_sp(self, lam: float) -> tuple[SceneProblem, Any]:
        disc = self.system_holder.disc(lam)
        scene = self.family.model_scene(lam)
        sp = dataclasses.replace(self.sp, scene=scene, problem=disc.problem)
        return sp, disc

    def error_estimate(self, disc, U) -> float:
        indicators, local = disc.interval_errors(U)
        ge = disc.global_error(U, local)
        scale = disc.state_scale(U)
        est = float(np.max(np.abs(ge[:, disc.mesh_point_indices]) / scale[:, None]))
        return est if math.isfinite(est) else math.inf

    def record(self, U, lam, iterations: int, status: str) -> StepRecord:
        sp, disc = self.point_sp(lam)
        sol = disc.solution(U)
        outputs, prof = step_outputs(sp, sol, sp.scene.solver.output.points)
        rec = StepRecord(len(self.points), self.branch, float(lam), outputs, int(iterations), status,
                         self.error_estimate(disc, U), len(disc.mesh), tuple(solution_warnings(sp, sol)))
        self.points.append(rec)
        self.shapes.append((float(lam), prof["x"], prof["y"], prof["z"]))
        self.report("step", {"record": rec, "monitor": self.request.monitor})
        return rec

    def outputs_at(self, U, lam) -> dict:
        sp, disc = self.point_sp(lam)
        return step_outputs(sp, disc.solution(U), sp.scene.solver.output.points)[0]

    # -- between steps: refresh and remesh ----------------------------------
    def settle(self, U, lam, tangent):
        """Refresh the shape-dependent loads and adapt the mesh at an accepted point.

        Returns (U, tangent, extra corrector iterations); raises _StepFailed.
        """
        extra = 0
        sp, disc = self.point_sp(lam)
        for _ in range(MAX_REFRESHES):
            if not (sp.current_from_shape or sp.surface_split):
                break
            grid = guess_grid(sp.scene)
            y = np.asarray(disc.solution(U)(grid))[StateRows(self.family.module)["y"]]
            y_new = elevation_interpolant(grid, y) if sp.current_from_shape else None
            s_new = surface_crossing(sp.scene, grid, y) if sp.surface_split else None
            old = self.system_holder
            change = _current_change(old.y_of_s, y_new, sp, grid) if sp.current_from_shape else 0.0
            moved = _moved(old.s_surface, s_new)
            if change <= CURRENT_RTOL and moved <= SURFACE_STOL * sp.scene.length:
                break
            holder = FrozenSystem(self.family, old.fractions, self.order, y_new, s_new)
            if moved > 0.0:   # the join moved: a new piece structure, the old mesh interpolated
                problem = self.family.problem(lam, y_new, s_new)
                holder.fractions = _fractions_for(problem, disc.mesh)
            U, its = self._correct_on(holder, disc.solution(U), lam)
            extra += its
            sp, disc = self.point_sp(lam)
        est = self.error_estimate(disc, U)
        if est > REMESH_FACTOR * self.tol:
            result = solve_static(disc.problem, disc.solution(U), tol=REMESH_MARGIN * self.tol, order=self.order,
                                  max_nodes=self.max_nodes, initial_mesh=disc.mesh)
            extra += int(result.niter)
            if not result.success:
                raise _StepFailed(f"remeshing at {self.family.name} = {lam:.10g} failed: {result.message}",
                                  lam, float(max(result.residual)))
            self.report("remesh", {"parameter": lam, "before": len(disc.mesh), "after": result.n_nodes,
                                   "error_estimate": est})
            new = FrozenSystem(self.family, _fractions(result.discretization), self.order,
                               self.system_holder.y_of_s, self.system_holder.s_surface)
            new.keep(lam, result.discretization)
            self._switch_to(new, result.discretization)
            U = result.U
        if tangent is not None and tangent.size != U.size + 1:
            # new unknowns: the tangent afresh, oriented as the old one in lambda
            tangent = cont.tangent(self.system, U, lam, self.metric, direction=math.copysign(1.0, tangent[-1] or 1))
        elif tangent is not None:
            tangent = cont.tangent(self.system, U, lam, self.metric, c=tangent)
        return U, tangent, extra

    def _switch_to(self, holder: FrozenSystem, disc):
        self.system_holder = holder
        self.system = holder.system()
        self.scale = point_scales(self.state_scale, disc)
        self.metric = cont.Metric.make(disc.n, self.scale, self.range)

    def _correct_on(self, holder: FrozenSystem, sol, lam):
        """Newton at fixed lam on ``holder``'s mesh from the solution ``sol``; the holder is adopted."""
        disc = holder.disc(lam)
        w = np.empty((disc.n_states, disc.n_points))
        for k, sl in enumerate(disc.point_slices):
            w[:, sl] = np.asarray(sol(disc.s[sl]))
        U0 = disc.pack(w)
        self._switch_to(holder, disc)
        r = cont.newton_fixed(self.system, U0, lam, self.metric, NEWTON_TOL, max_iter=20)
        if not r.converged:
            raise _StepFailed(f"the refresh of the shape-dependent loads did not converge at "
                              f"{self.family.name} = {lam:.10g}", lam,
                              relative_residual(self.system, r.U, lam, self.scale))
        return r.U, r.iterations


class _StepFailed(Exception):
    def __init__(self, reason: str, lam: float, residual: float):
        super().__init__(reason)
        self.reason, self.lam, self.residual = reason, lam, residual


def _current_change(y_old, y_new, sp: SceneProblem, grid) -> float:
    if y_old is None:
        return math.inf
    u0, u1 = current_speed(sp.scene, y_old(grid))[0], current_speed(sp.scene, y_new(grid))[0]
    return float(np.max(np.abs(u1 - u0)) / max(float(np.max(np.abs(u1))), 1e-12))


def _moved(a, b) -> float:
    if a == b:
        return 0.0
    return abs(a - b) if a is not None and b is not None else math.inf


def _fractions_for(problem, mesh: np.ndarray) -> list[np.ndarray]:
    """Fractions per segment of ``problem`` of an old mesh (the new joins added)."""
    out = []
    for seg in problem.segments:
        inside = mesh[(mesh > seg.s0) & (mesh < seg.s1)]
        out.append((np.concatenate([[seg.s0], inside, [seg.s1]]) - seg.s0) / (seg.s1 - seg.s0))
    return out


def prepare_continuation(scene: Scene, request: Request) -> tuple[SceneFamily, float]:
    """(family, start value) of a request: the key path resolved, the start and end scenes
    validated, the model chosen for the range -- every SceneError before anything is solved.

    :func:`run_continuation` calls it first; the command line calls it before its first
    progress line, so that a bad request is one line on stderr and nothing else.
    """
    raw, label = scene.raw, scene.path
    path = resolve_key_path(raw, request.parameter, label)
    name = given_name(request.parameter)
    unread = unread_by(path, "statics")
    if unread is not None:
        raise SceneError(f"{label}: --continue {name}: {unread}")
    start = request.start if request.start is not None else path.value(raw)
    if start is None:
        raise SceneError(f"{label}: --continue {name}: the scene gives no value to start from; "
                         f"expected --from VALUE (or the key in the scene)")
    if start == request.to:
        raise SceneError(f"{label}: --to: equal to the start value {start:g} of {name}; expected another value")
    family = SceneFamily(raw, label, path, name)
    family.choose_model(start, request.to)
    return family, float(start)


def run_continuation(scene: Scene, request: Request, tol: float | None = None,
        progress: Callable[[str, dict], None] | None = None) -> SceneBranch:
    """Follow the scene's solution as ``request.parameter`` goes to ``request.to``.

    Parameters
    ----------
    scene : Scene
        The scene as read (its ``raw`` TOML is what the parameter changes).
    request : Request
    tol : float, optional
        Collocation tolerance (default the scene's ``solver.tol``).
    progress : callable (stage, info), optional
        ``"solve"`` (the start's solver progress, forwarded), ``"step"``
        (``record``: a StepRecord), ``"event"`` (an event dict), ``"remesh"``,
        ``"failed"`` (the failure dict).

    Returns
    -------
    SceneBranch

    Raises
    ------
    SceneError
        A bad key path, a start or end value the scene does not accept, a model
        that changes over the range (all before anything is solved).
    """
    t0 = time.perf_counter()
    report = progress or (lambda stage, info: None)
    family, start = prepare_continuation(scene, request)
    path = family.path
    scene0 = family.model_scene(start)
    tol = scene0.solver.tol if tol is None else tol
    setup = build_problem(scene0, family.features, family.module, shape=family.shape)
    solution = solve_scene(scene0, tol=tol, progress=lambda st, info: report("solve", {"stage": st, **info}),
                           setup=setup)
    variant = variant_name(family.features)
    runner = _Runner(family, request, start, tol, scene0.solver.order, scene0.solver.max_nodes, report)

    def finish(status: int, message: str, failure: dict | None = None) -> SceneBranch:
        return SceneBranch(scene0, path, request, variant, status, message, runner.points, runner.events, failure,
                           time.perf_counter() - t0, runner.shapes, family.shape.planar, tol, family.lifted)

    res = solution.result
    if not res.success:
        return finish(BranchStatus.START_FAILED, f"{BranchStatus.START_FAILED.message}: {res.message}", {"step": 0, "parameter": start,
                                                         "residual": float(max(res.residual)), "residual_measure": "scaled",
                                                         "reason": res.message,
                                                         # why the start may have no equilibrium (analysis.validity)
                                                         "warnings": list(solution.summary.get("warnings", ()))})
    sp = solution.setup
    grid = guess_grid(scene0)
    y = np.asarray(res.sol(grid))[StateRows(family.module)["y"]]
    y_of_s = elevation_interpolant(grid, y) if sp.current_from_shape else None
    runner.adopt(res.discretization, res.U, start, sp, y_of_s, sp.s_surface)
    # the start on the family's own problem (the current frozen at the solution's elevations)
    runner.system_holder.forget()
    r = cont.newton_fixed(runner.system, res.U, start, runner.metric, NEWTON_TOL, max_iter=20)
    if not r.converged:
        return finish(BranchStatus.START_FAILED, f"{BranchStatus.START_FAILED.message}: Newton on the continuation's problem did not converge at the start",
                      {"step": 0, "parameter": start, "reason": "corrector failed at the start",
                       "residual": relative_residual(runner.system, r.U, start, runner.scale)})
    U, lam = r.U, float(start)
    try:
        # held to tol like every point: the start was solved on the solver's problem, not this one
        U, _, extra = runner.settle(U, lam, None)
    except _StepFailed as exc:
        failure = {"step": 0, "parameter": exc.lam, "residual": exc.residual, "reason": exc.reason}
        runner.report("failed", failure)
        return finish(BranchStatus.STEP_FAILED, f"{BranchStatus.STEP_FAILED.message}: step 0: {exc.reason} "
                      f"(relative residual {exc.residual:.2e})", failure)
    runner.record(U, lam, int(res.niter) + extra, "start")
    return _follow(runner, U, lam, finish)


def _follow(runner: _Runner, U, lam, finish) -> SceneBranch:
    req = runner.request
    method = req.method
    step_max = 1.0 / req.steps if method == "arclength" else runner.range / req.steps
    step = step_max
    tangent = cont.tangent(runner.system, U, lam, runner.metric, direction=runner.direction) \
        if method == "arclength" else None
    lam_tol = LOCATE_RTOL * runner.range
    switched = False
    budget = MAX_STEPS_FACTOR * req.steps + 20
    #: attempts include the halvings of failed steps (at most log2(1/MIN_STEP_FRACTION) ~ 14 per step)
    for _ in range(budget + 15 * budget):
        if len(runner.points) > budget:
            break
        k = len(runner.points)
        if method == "arclength":
            res = cont.continue_arclength(
                runner.system, U, lam, step, tangent0=tangent, corrected=True, max_steps=1,
                lam_bounds=runner.bounds, ds_min=MIN_STEP_FRACTION * step_max, ds_max=step_max, tol=NEWTON_TOL,
                n_opt=N_OPT, scale=runner.scale, lam_scale=runner.range, lam_tol=lam_tol, lam_targets=(req.to,))
        else:
            res = cont.continue_natural(
                runner.system, U, lam, runner.direction * step, max_steps=1, predictor="tangent",
                lam_bounds=runner.bounds, dlam_min=MIN_STEP_FRACTION * step_max, dlam_max=step_max,
                tol=NEWTON_TOL, n_opt=N_OPT, scale=runner.scale, lam_tol=lam_tol, max_angle=MAX_ANGLE, lam_scale=runner.range,
                max_correction=cont.MAX_CORRECTION)
        if len(res.points) < 2 and res.status == cont.ContinuationStatus.MAX_STEPS \
                and step / 2 >= MIN_STEP_FRACTION * step_max:
            step /= 2          # the attempt failed (the driver's one step went on it): a shorter step
            continue
        if len(res.points) < 2:
            failure = _failure(runner, U, lam, tangent, k, res.message)
            runner.report("failed", failure)
            return finish(BranchStatus.STEP_FAILED, f"{BranchStatus.STEP_FAILED.message}: step {k} from {runner.family.name} = {lam:.10g}: "
                             f"{failure['reason']} (relative residual {failure['residual']:.2e})", failure)
        pa, pb = res.points[0], res.points[-1]
        for ev in res.events:
            rec = {"kind": ev.kind, "parameter": float(ev.lam), "lam_tol": float(ev.lam_tol),
                   "converged": bool(ev.converged), "step": k, "branch": runner.branch,
                   "outputs": runner.outputs_at(ev.U, ev.lam), "reason": ev.reason or None,
                   "checks": None if ev.kind == cont.FOLD else
                   {"zero_ratio": ev.zero_ratio, "null_ratio": ev.null_ratio, "second_ratio": ev.second_ratio}}
            runner.events.append(rec)
            runner.report("event", rec)
        target = next((t for t in res.targets if t.lam == req.to), None)
        try:
            if target is not None and method == "arclength":
                U_t, _, extra = runner.settle(target.U, target.lam, None)
                runner.record(U_t, target.lam, target.iterations + extra, "target")
                return finish(BranchStatus.REACHED, f"{BranchStatus.REACHED.message} {req.to:g}")
            U_b, t_b, extra = runner.settle(pb.U, pb.lam, pb.tangent)
        except _StepFailed as exc:
            failure = {"step": k, "parameter": exc.lam, "residual": exc.residual, "reason": exc.reason}
            runner.report("failed", failure)
            return finish(BranchStatus.STEP_FAILED, f"{BranchStatus.STEP_FAILED.message}: step {k}: {exc.reason} (relative residual {exc.residual:.2e})", failure)
        lam_b = float(pb.lam)
        reached = method == "natural" and lam_b == (runner.bounds[1] if runner.direction > 0 else runner.bounds[0])
        runner.record(U_b, lam_b, pb.iterations + extra, "target" if reached else "ok")
        if reached:
            return finish(BranchStatus.REACHED, f"{BranchStatus.REACHED.message} {req.to:g}")
        if not (runner.bounds[0] <= lam_b <= runner.bounds[1]):
            return finish(BranchStatus.TURNED_BACK, f"{BranchStatus.TURNED_BACK.message} ({runner.family.name} = {lam_b:.6g})")
        used = (pb.s - pa.s) if method == "arclength" else abs(lam_b - lam)
        step = float(np.clip(used * np.clip(N_OPT / max(pb.iterations, 1), 0.5, 2.0),
                             MIN_STEP_FRACTION * step_max, step_max))
        U, lam, tangent = U_b, lam_b, t_b
        bif = [e for e in res.events if e.kind == cont.BIFURCATION]      # confirmed ones only
        if req.switch_branch and not switched and bif:
            switched = True
            ev = bif[0]
            try:
                U, lam, tangent = cont.switch_branch(runner.system, ev, step_max, scale=runner.scale,
                                                     lam_scale=runner.range, tol=NEWTON_TOL)
            except (RuntimeError, FloatingPointError) as exc:
                failure = {"step": k + 1, "parameter": float(ev.lam), "residual": math.nan,
                           "reason": f"branch switching at the bifurcation failed: {exc}"}
                return finish(BranchStatus.STEP_FAILED, f"{BranchStatus.STEP_FAILED.message}: {failure['reason']}", failure)
            runner.branch = 1
            try:
                U, tangent, extra = runner.settle(U, lam, tangent)     # refreshed and held to tol as every point
            except _StepFailed as exc:
                failure = {"step": k + 1, "parameter": exc.lam, "residual": exc.residual, "reason": exc.reason}
                runner.report("failed", failure)
                return finish(BranchStatus.STEP_FAILED, f"{BranchStatus.STEP_FAILED.message}: step {k + 1}: "
                              f"{exc.reason} (relative residual {exc.residual:.2e})", failure)
            runner.record(U, lam, extra, "switched")
            step = step_max
    # an end value the riser spans only stretched beyond the small-strain model: say so, it is why
    beyond = unreachable_warnings(runner.family.model_scene(req.to))
    return finish(BranchStatus.STEP_BUDGET, f"{BranchStatus.STEP_BUDGET.message} ({budget}) before {req.to:g}"
                  + _budget_hint(runner, lam) + "".join(f"; at {runner.family.name} = {req.to:g}, {w}" for w in beyond))


def _budget_hint(runner: _Runner, lam: float) -> str:
    """Where a branch out of steps stopped, how far its steps went on average against the requested
    ones, and what raises the budget (MAX_STEPS_FACTOR x steps + 20 points).  The steps shrink where
    the tangent turns fast in the scaled metric (MAX_ANGLE), not where the branch is hard to follow:
    on the steel catenary's hang-off pulled 500 m in towards the anchor, where the state's change,
    the touchdown's boundary layer moving along the riser, outweighs the parameter's, each step
    moved the hang-off ~1.9 m, whatever the steps asked."""
    req, done = runner.request, max(len(runner.points) - 1, 1)
    mean = abs(lam - runner.start) / done
    return (f", at {runner.family.name} = {lam:.6g}: {done} steps of {mean:.4g} on average against "
            f"{runner.range / req.steps:.4g} asked (a step shrinks where the corrector needs many iterations or "
            f"the branch's tangent turns by more than {MAX_ANGLE:g} rad); more steps (--steps or [continuation] "
            f"steps; the budget is {MAX_STEPS_FACTOR} x steps + 20) or a shorter range reach further")


def _failure(runner: _Runner, U, lam, tangent, k: int, message: str) -> dict:
    """Where a step failed, the relative residual of the corrector's last iterate at the smallest step, why."""
    step_min = MIN_STEP_FRACTION * (1.0 / runner.request.steps if tangent is not None
                                    else runner.range / runner.request.steps)
    holder = runner.system_holder
    holder.last_error = ""
    if tangent is not None:
        Xa = np.concatenate([U, [lam]])
        r = cont.newton_arclength(runner.system, Xa, tangent, step_min, Xa + step_min * tangent, runner.metric,
                                  NEWTON_TOL)
    else:
        lam_try = lam + runner.direction * step_min
        r = cont.newton_fixed(runner.system, U, lam_try, runner.metric, NEWTON_TOL)
    residual = relative_residual(runner.system, r.U, r.lam, runner.scale) if holder.disc(r.lam) is not None \
        else math.inf
    if r.converged:
        # the corrector converges, but the step checks rejected every step down to the smallest
        reason = (f"every step down to the smallest ({step_min:.2g}) was rejected: over it the branch tangent turns "
                  f"by more than {MAX_ANGLE:g} rad or the corrector lands far from the predictor")
    else:
        reason = "the corrector did not converge down to the smallest step"
    if "fold" in message:
        reason += " (a fold: the natural method cannot pass it; use --method arclength)"
    if holder.last_error:
        reason = holder.last_error
    return {"step": k, "parameter": float(r.lam), "residual": float(residual), "reason": reason}
