"""Statics of a scene: build, solve, refresh the shape-dependent loads, and recover from a failed start.

:func:`solve_scene` is the analysis ``riser solve`` runs:

1. :func:`analysis.setup.build_problem` (or a given set-up);
2. :func:`solvers.collocation.solve_static` from the initial guess;
3. when Newton fails from the guess, a factor homotopy
   (:func:`solvers.homotopy.factor_homotopy`) in the bending stiffness
   (:func:`continue_in_stiffness`), then in the seabed stiffness
   (:func:`continue_in_seabed`), then in the distributed loads
   (:func:`continue_in_loads`); a failure keeps what each tried;
4. the current and the sea-surface join re-evaluated at the solution's
   elevations (:func:`analysis.setup.refresh`) and the problem solved again
   from the last solution, until they stop changing -- a fixed-point iteration
   on y that converges fast because drag moves the riser mostly sideways;
5. profiles and the summary (:mod:`analysis.quantities`), in a :class:`SceneSolution`.
"""
from __future__ import annotations

import contextlib
import dataclasses
import time
from pathlib import Path
from typing import Callable

import numpy as np

from solvers.collocation import StaticResult, StaticStatus, solve_static
from solvers.homotopy import MIN_LAMBDA, HomotopyResult, factor_homotopy, scaled_params_problem
from solvers.problem import StaticProblem

from .quantities import extreme, profiles, quantities, summary
from .plan_turn import working_scene
from .reader import load_scene
from .validity import CABLE_COMPRESSION_RTOL, failure_warnings, scene_warnings, solution_warnings
from .scene import Scene, require_scene
from .setup import MAX_REFRESHES, SceneProblem, build_problem, refresh, refresh_change
from .shape import StateRows
from .initial_states import state_guess


@dataclasses.dataclass
class SceneSolution:
    """A solved (or failed) scene.

    Attributes
    ----------
    setup : SceneProblem
        The problem solved last (its segments carry the refreshed loads).
    result : StaticResult
        The collocation solver's result; ``result.sol(s)`` gives the states (N, M) at any s (M,).
    refreshes : int
        Refreshes of the shape-dependent loads.
    profiles : dict
        The output profiles (name -> (P,) array on the output points; what profiles.csv holds).
    summary : dict
        The headline numbers, from the continuous solution (what ``riser solve --json`` prints).
    timings : dict
        Seconds per stage: ``setup``, ``solve`` (Newton, mesh adaptation, refreshes, homotopies),
        ``summary`` (profiles, continuous extremes and touchdown, warnings).
    """

    setup: SceneProblem
    result: StaticResult
    refreshes: int
    profiles: dict | None
    summary: dict
    timings: dict = dataclasses.field(default_factory=dict)

    def at(self, s) -> dict[str, np.ndarray]:
        """The engineering quantities (:func:`analysis.quantities.quantities`: T, P, x, y, z, angles,
        curvature, bending moment, strain, ...) at any points s (m, array_like) of the solution,
        evaluated on its polynomials; at a segment join, the segment after it.

        Raises
        ------
        ValueError
            An s outside 0 <= s <= L (or not finite): the polynomials would extrapolate there.
        """
        s = np.atleast_1d(np.asarray(s, dtype=float))
        length = self.setup.scene.length
        outside = ~((s >= 0.0) & (s <= length))  # NaN is outside too
        if outside.any():
            raise ValueError(f"SceneSolution.at: s = {s[outside][0]:g} m is outside the riser; "
                             f"expected 0 <= s <= {length:g} m (the unstretched arc length from the bottom end)")
        return quantities(self.setup, np.asarray(self.result.sol(s), dtype=float), s)


def solve_scene(scene: Scene, tol: float | None = None, progress: Callable[[str, dict], None] | None = None,
                setup: SceneProblem | None = None, start: "SceneSolution | None" = None) -> SceneSolution:
    """Build and solve a scene (statics), refreshing the shape-dependent parameters from the solution.

    Parameters
    ----------
    scene : Scene
        Solved as :func:`analysis.plan_turn.working_scene` gives it: a 3-D riser pointing along z
        turned a quarter turn about the vertical (its outputs in the scene's axes all the same).
    tol : float, optional
        Collocation tolerance; default ``scene.solver.tol``.
    progress : callable (stage, info), optional
        Passed to :func:`solvers.collocation.solve_static`; also called with
        ``"setup"`` (variant, guess) and ``"refresh"`` (count and changes).
    setup : SceneProblem, optional
        A prebuilt problem (default :func:`build_problem` of the working scene), solved as it is.
    start : SceneSolution, optional
        A solved neighbouring scene (another value of the same scene's keys) to
        start from -- natural continuation between load cases, as the sweeps'
        chains do: its shape sets the shape-dependent loads and is the first
        guess (:func:`neighbour_guess`).  When it cannot be used (another model)
        or Newton fails from it, the solve starts from the scene's own guess, as
        without ``start``.  The solution is the scene's to the tolerance either way.

    Returns
    -------
    SceneSolution
        ``result.success`` tells whether it solved; the summary says how.
    """
    require_scene(scene, "solve_scene")
    started = time.perf_counter()
    report = progress or (lambda stage, info: None)
    if setup is None:
        scene = working_scene(scene)   # turned a quarter turn when the riser points along z
    sp = setup or build_problem(scene)
    set_up = time.perf_counter()
    report("setup", {"variant": sp.variant, "guess": sp.estimate.method, "n_states": len(sp.module.STATES)})
    tol = scene.solver.tol if tol is None else tol
    opts = dict(order=scene.solver.order, max_nodes=scene.solver.max_nodes, progress=progress)
    newton_total = 0

    def counted(result):
        nonlocal newton_total
        newton_total += int(result.niter)
        return result

    result = None
    neighbour = neighbour_guess(sp, start) if start is not None else None
    if neighbour is not None:
        continued, guess, mesh = neighbour
        # no retries on finer meshes: the neighbour's mesh is adapted to a shape like this one, so a
        # Newton failure there is the neighbour's distance, which refining does not cure (from a hang-off
        # 200 m away the steel catenary's retries took 4 s on up to 1153 nodes, the scene's guess 0.07 s)
        result = counted(solve_static(continued.problem, guess, tol=tol, initial_mesh=mesh, newton_retries=0,
                                      **opts))
        report("neighbour", {"status": result.status, "message": result.message})
        if result.success:
            sp = continued
        else:
            result = None
    if result is None:
        result = counted(solve_static(sp.problem, sp.guess_function(), tol=tol, **opts))
    followed_lambdas: dict[str, list[float]] = {}
    recovery: list[str] = []      # the continuations tried that failed too, for a failed solve's summary
    for recovery_step in RECOVERIES:
        if result.status not in CONTINUATION_STATUSES or not recovery_step.applies(sp):
            continue
        report("continuation", {"reason": result.message, "parameter": recovery_step.parameter,
                                "how": recovery_step.how})
        followed = recovery_step.follow(sp, tol, opts, report)
        followed_lambdas[recovery_step.parameter] = followed.lambdas
        newton_total += followed.newton_iterations
        if followed.success:
            result = followed.result
        elif followed.reason:
            recovery.append(f"{recovery_step.how}: {followed.reason}")
    refreshes = 0
    while result.success and refreshes < MAX_REFRESHES:
        new = refresh(sp, result.sol)
        if new is sp:
            break
        settled, info = refresh_change(sp, new)
        report("refresh", {"refresh": refreshes + 1, **info})
        if settled:
            break
        same_joins = [seg.s0 for seg in new.problem.segments] == [seg.s0 for seg in sp.problem.segments]
        # A moved join changes which polynomials belong to which segment: then pass
        # the solution as a plain function of s (and its mesh), not the result.
        guess = result if same_joins else (lambda s, sol=result.sol: sol(s))
        sp = new
        refreshes += 1
        result = counted(solve_static(sp.problem, guess, tol=tol, initial_mesh=result.mesh, **opts))
    unsettled = _unsettled(sp, result) if refreshes == MAX_REFRESHES else None
    solved = time.perf_counter()
    # a failed solve's last iterate may hold non-finite states (a cable's 1/T at T = 0): its
    # profiles are NaN there, which the status already says, so NumPy's warnings would only repeat it
    with np.errstate(all="ignore") if not result.success else contextlib.nullcontext():
        prof = profiles(sp, result.sol, scene.solver.output.points)
        out = summary(sp, result, prof, refreshes)
        out["warnings"] = scene_warnings(scene) + (solution_warnings(sp, result.sol) if result.success
                                                   else failure_warnings(sp, result.sol, result.status))
    if unsettled:
        out["warnings"].append(f"the shape-dependent loads did not settle in {MAX_REFRESHES} refreshes ("
                               + ", ".join(f"{k} {v:.3g}" for k, v in unsettled.items())
                               + "): the solution is that of loads one refresh old")
    for recovery_step in RECOVERIES:
        out[recovery_step.summary_key] = [float(v) for v in followed_lambdas.get(recovery_step.parameter, [])]
    out["recovery_failed"] = [] if result.success else recovery
    # Over every solve (refreshes, continuation steps), not only the last one.
    out["newton_iterations"] = newton_total
    finished = time.perf_counter()
    out["wall_time_s"] = finished - started
    timings = {"setup": set_up - started, "solve": solved - set_up, "summary": finished - solved}
    return SceneSolution(setup=sp, result=result, refreshes=refreshes, profiles=prof, summary=out, timings=timings)


def neighbour_guess(sp: SceneProblem, start: SceneSolution) -> tuple[SceneProblem, Callable, np.ndarray] | None:
    """(problem, first guess, first mesh) of ``sp`` from a neighbouring scene's solution; None when it cannot be.

    The neighbour's states are used as they are, as a function of the fraction
    s / L of the riser's length (so that a changed length still maps end to
    end), on its mesh; the shape-dependent loads (the current at the riser's
    elevations, the sea-surface join) are refreshed from the neighbour's shape,
    which is closer than the scene's estimate.  Only for the same model (the
    same states).

    Returns
    -------
    (SceneProblem, callable s (M,) -> (N, M), mesh (m + 1,)) or None
    """
    if not start.result.success or tuple(start.setup.module.STATES) != tuple(sp.module.STATES) \
            or start.setup.module.__name__ != sp.module.__name__ or start.setup.scene.plan_turn != sp.scene.plan_turn:
        return None   # another model, or the same one in other axes
    ratio = start.setup.scene.length / sp.scene.length
    sol = start.result.sol

    def guess(s, sol=sol, ratio=ratio):
        return np.asarray(sol(np.asarray(s, dtype=float) * ratio), dtype=float)

    # the neighbour's adapted mesh, stretched to this length: measured on the steel-catenary sweep,
    # 15 % fewer Newton iterations than from the default uniform mesh (the adaptation also coarsens)
    mesh = np.asarray(start.result.mesh, dtype=float) / ratio
    return refresh(sp, guess), guess, mesh


def solve_file(path: str | Path, tol: float | None = None,
               progress: Callable[[str, dict], None] | None = None) -> SceneSolution:
    """``riser solve SCENE``: read the scene file and solve its statics (:func:`solve_scene`).

    Raises
    ------
    SceneError
        One line naming the file, the key and what was expected.
    """
    return solve_scene(load_scene(path), tol=tol, progress=progress)


def _unsettled(sp: SceneProblem, result: StaticResult) -> dict | None:
    """What still changes when the last solution's shape-dependent loads are refreshed (None: settled)."""
    if not result.success:
        return None
    new = refresh(sp, result.sol)
    if new is sp:
        return None
    settled, info = refresh_change(sp, new)
    return None if settled else info


#: Solver outcomes after which a continuation in bending stiffness is tried:
#: Newton failed, a singular Jacobian, the Euler-angle singularity.  A mesh
#: limit is a resolution problem that a homotopy would not fix.
CONTINUATION_STATUSES = (StaticStatus.NEWTON_FAILED, StaticStatus.SINGULAR_JACOBIAN, StaticStatus.EULER_SINGULARITY)
#: The homotopy starts where the bending length sqrt(lambda EI / T) is this
#: fraction of L: there the cable-like initial guess is close to the solution
#: except in thin end layers that Newton resolves.
CONTINUATION_BENDING_LENGTH = 0.01
#: A rod whose bending length sqrt(EI / T) is below this fraction of L is slender: when Newton fails
#: from the guess its stiffness is followed down (:func:`continue_down_in_stiffness`).  Measured on
#: the steel catenary: Newton failed from the guess at bending lengths of 1e-5 and 3.1e-5 L (EI = 100,
#: 1000 N m^2) and converged at 5.4e-5 L (EI = 3000, with the seabed continuation); the lazy wave's
#: 1.6e-4 L converges from its guess, and a failing lazy wave (a hog lifted to the surface) gains
#: nothing from another continuation.
SLENDER_BENDING_LENGTH = 1e-4
#: Intermediate steps are solved to this tolerance (the path only needs to be followed).
CONTINUATION_TOL = 1e-4
#: The seabed homotopy starts from this fraction of the contact stiffness.
SEABED_START = 1e-3
#: The distributed loads followed up by :func:`continue_in_loads`: the general loads' W, the strip
#: loads' weights, module buoyancy and g (which scales B*, W_i and the pressures with them).
LOAD_PARAMS = ("W", "W_R", "W_b", "B_b", "g")
#: Where the load continuation starts (a thousandth of the loads: a sag ~1e-3 of the full one).
LOAD_START = 1e-3
#: The bending and torsional rigidities (and their slopes) a stiffness homotopy scales.
RIGIDITY_PARAMS = ("EI_xi", "EI_eta", "GI_p", "EI_xi_s", "EI_eta_s", "GI_p_s")


def _rigidity_names(module) -> tuple[str, ...]:
    return tuple(n for n in RIGIDITY_PARAMS if n in module.PARAMS)


def _bending_factor(sp: SceneProblem) -> float:
    """The factor on EI at which the bending length sqrt(factor EI / |T|) is CONTINUATION_BENDING_LENGTH
    * L (1 when the guess has no tension or the riser no rigidity)."""
    s, w = sp.guess
    T = float(np.max(np.abs(w[StateRows(sp.module)["T"]])))
    EI = max(max(seg.EI_xi.start, seg.EI_xi.end) for seg in sp.scene.segments)
    if T <= 0 or EI <= 0:
        return 1.0
    return float((CONTINUATION_BENDING_LENGTH * sp.scene.length) ** 2 * T / EI)


def _start_lambda(sp: SceneProblem) -> float:
    """lambda at which the bending length sqrt(lambda EI / |T|) is CONTINUATION_BENDING_LENGTH * L."""
    return float(np.clip(_bending_factor(sp), MIN_LAMBDA, 1.0))


def _cable_compressed(sp: SceneProblem, result: StaticResult) -> bool:
    """Whether a cable's solution is in compression somewhere (as :func:`solution_warnings` says it,
    its least T from the continuous solution)."""
    least, largest = extreme(sp, result.sol, "T", largest=False), extreme(sp, result.sol, "T")
    return least["value"] < -CABLE_COMPRESSION_RTOL * max(abs(least["value"]), abs(largest["value"]))


def _stays_on_path(sp: SceneProblem) -> Callable[[StaticResult, StaticResult], bool] | None:
    """For a cable: refuse a homotopy step from a solution in tension to one in compression.

    Why: the straight line squeezed to its chord solves a cable's equations for every seabed
    stiffness and load (it does not touch the seabed), so a long step can land on it and stay:
    measured on a chain-wire-chain mooring leg (1700 m in 300 m, fairlead 1575 m out), the seabed
    stiffness x 0.001 -> 0.004 went from 277 kN at the fairlead to -40 MN, and the solve "converged"
    there; the steps halved (x 2) stay in tension (95.6 kN on the seabed, as from the neighbouring
    1574 m).  A path that starts in compression (a line too long to lie and hang has no other
    solution) is left as it is.
    """
    if not sp.shape.cable:
        return None
    return lambda result, previous: _cable_compressed(sp, previous) or not _cable_compressed(sp, result)


def _follow(sp: SceneProblem, names, lam: float, label: str, tol: float, opts: dict, report,
            step_tol: float = CONTINUATION_TOL) -> HomotopyResult:
    """The factor homotopy in the parameters ``names`` from ``lam``, each step's first guess the
    scene's estimate with Q and Omega of *that* problem (:func:`analysis.initial_states.state_guess`),
    the intermediate steps solved to ``step_tol``; a cable's step into compression is refused
    (:func:`_stays_on_path`)."""
    return factor_homotopy(
        lambda x: scaled_params_problem(sp.problem, names, x),
        lambda problem: state_guess(sp.scene, problem, sp.estimate),
        lam, tol, step_tol, opts,
        lambda x, result: report("continuation", {"lambda": x, "status": result.status, "parameter": label}),
        accept=_stays_on_path(sp))


def continue_in_stiffness(sp: SceneProblem, tol: float, opts: dict, report) -> HomotopyResult:
    """Follow the rigidities from lambda EI (a nearly cable-like riser) up to EI.

    Why: a catenary or straight guess is close to the solution of a riser whose
    bending length is short; a stiff riser clamped at an angle the guess does
    not have sends Newton far off (into the Euler-angle singularity).  It starts
    where the bending length is CONTINUATION_BENDING_LENGTH of the riser's length.
    """
    return _follow(sp, _rigidity_names(sp.module), _start_lambda(sp), "EI", tol, opts, report)


def continue_down_in_stiffness(sp: SceneProblem, tol: float, opts: dict, report) -> HomotopyResult:
    """Follow the rigidities from a stiffer riser, bending length CONTINUATION_BENDING_LENGTH * L, down
    to EI (the factor homotopy in x = 1 / the factor on EI, x rising to 1).

    Why: a slender rod (an umbilical, a wire given a small EI) has bending lengths sqrt(EI / T) far
    below the first mesh's intervals at its pinned ends and its touchdown, and Newton from the cable
    -like guess fails there, while the same riser with those layers a few mesh intervals wide
    converges and each more slender step starts from the last one's mesh.  Measured on the steel
    catenary with EI = 100 and 1000 N m^2 (bending lengths 1.8 and 5.6 cm at 309 kN): Newton failed
    from the guess and after the seabed and load continuations; down from 2.6e5 x EI (18 m) it
    solved in 12 steps, 0.5 s, the top tension within 7e-8 of the cable's (EI = 0).  The lambdas
    reported are the factors on EI."""
    names = _rigidity_names(sp.module)
    followed = factor_homotopy(
        lambda x: scaled_params_problem(sp.problem, names, 1.0 / x),
        lambda problem: state_guess(sp.scene, problem, sp.estimate),
        1.0 / _bending_factor(sp), tol, CONTINUATION_TOL, opts,
        lambda x, result: report("continuation", {"lambda": 1.0 / x, "status": result.status, "parameter": "EI"}))
    return dataclasses.replace(followed, lambdas=[1.0 / x for x in followed.lambdas])


def _has_seabed(problem: StaticProblem) -> bool:
    """Whether some segment has seabed contact (a stiffness that is a function of s counts as contact)."""
    if "k_seabed" not in problem.module.PARAMS:
        return False
    stiffness = [seg.params.get("k_seabed", 0.0) for seg in problem.segments]
    return any(callable(k) or np.any(np.asarray(k) != 0) for k in stiffness)


def _load_names(module) -> tuple[str, ...]:
    return tuple(n for n in LOAD_PARAMS if n in module.PARAMS)


def continue_in_loads(sp: SceneProblem, tol: float, opts: dict, report) -> HomotopyResult:
    """Follow the distributed loads (weights, buoyancy, g: LOAD_PARAMS) from LOAD_START of them up.

    Why: under a small load the shape is the guess's plus a small, nearly linear change, which
    Newton finds; each step then adds load to a shape that already carries most of it.  The case
    it is for: a span pinned at both ends with exactly its length between them -- zero tension in
    the straight guess, a sag set by the stretch it causes (cubic in the sag): Newton from the
    guess did not converge in 30 iterations, the loads followed up from 1e-3 give the sag of the
    tensioned beam (0.045241 m against 0.045240 m from the beam-column with the stretch's N).
    """
    return _follow(sp, _load_names(sp.module), LOAD_START, "loads", tol, opts, report)


@dataclasses.dataclass(frozen=True)
class Recovery:
    """One way to a solution when Newton fails from the guess: a factor homotopy in ``parameter``."""

    parameter: str                  # what is followed (the progress and the summary name it)
    how: str                        # in words, for the progress line and a failure's summary
    summary_key: str                # the summary's list of the lambdas it solved
    applies: Callable[[SceneProblem], bool]
    follow: Callable[..., HomotopyResult]


def continue_in_seabed(sp: SceneProblem, tol: float, opts: dict, report) -> HomotopyResult:
    """Follow the seabed contact stiffness from SEABED_START k up to k.

    Why: the contact force k (y_b - y) switches on at the touchdown; with a stiff
    seabed (measured on the steel catenary: k >= 3e7 N/m^2, a penetration below
    0.1 mm) Newton from the catenary guess jumps the touchdown across the grid
    and the line search fails, while on a soft seabed the contact zone is wide
    and Newton converges; each stiffer step then moves the touchdown a little.

    Every step is solved to the scene's ``tol``, not CONTINUATION_TOL: the contact's boundary layer
    at the touchdown, sqrt(T / k) long (7 cm for 50 kN on 1e7 N/m^2), is resolved by the mesh only at
    the scene's tolerance, and the next, stiffer step starts from that mesh.  Measured on a light
    polyester line (127 N/m submerged) in a sheared current, 50 scenes over k = 1e5 .. 1e7 N/m^2,
    surface current 0.2 .. 1 m/s and two hang-offs: with the steps at 1e-4, 6 failed (the line
    search, at scaled residuals down to 4e-6, the mesh's touchdown a step too coarse); at the
    scene's 1e-6, none (10.5 s against 6.1 s for the 50).
    """
    return _follow(sp, ("k_seabed",), SEABED_START, "k_seabed", tol, opts, report, step_tol=tol)


#: The recoveries, tried in turn while the solve has not converged (each from the scene's guess).
RECOVERIES = (
    Recovery("EI", "following EI up from a cable-like riser", "stiffness_continuation",
             lambda sp: bool(_rigidity_names(sp.module)) and _start_lambda(sp) < 1.0, continue_in_stiffness),
    Recovery("EI", "following EI down from a stiffer riser", "stiffness_continuation",
             lambda sp: bool(_rigidity_names(sp.module))
             and _bending_factor(sp) > (CONTINUATION_BENDING_LENGTH / SLENDER_BENDING_LENGTH) ** 2,
             continue_down_in_stiffness),
    Recovery("k_seabed", "following the seabed stiffness up from a soft seabed", "seabed_continuation",
             lambda sp: _has_seabed(sp.problem), continue_in_seabed),
    Recovery("loads", f"following the distributed loads up from {LOAD_START:g} of them", "load_continuation",
             lambda sp: bool(_load_names(sp.module)), continue_in_loads),
)
