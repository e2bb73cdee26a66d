"""Time-domain simulation of a scene: statics, then the dynamic variant integrated in time (II.112, II.15, II.16).

:func:`simulate_scene` is the analysis ``riser simulate`` runs:

1. the statics (:func:`analysis.statics.solve_scene`): the initial state (II.16),
   at rest;
2. the dynamic variant with the statics' features and the scene's damping
   (:func:`analysis.linearise.dynamic_module`, :func:`analysis.variant_choice.choose_damping`):
   the planar system for a planar scene whose end motions and waves stay in its plane, else
   the 3-D system about the planar state (:func:`analysis.linearise.out_of_plane_statics`);
3. the segments with the dynamic variant's parameters (added mass, drag,
   :func:`analysis.linearise.linear_segments`), the current evaluated at every
   node's instantaneous elevation by the load function (:func:`current_loads`),
   or with ``[environment.waves]`` the sea and the current at every node's
   instantaneous position and time, up to the instantaneous surface, through it on a
   riser that pierces it (:func:`wave_loads`, the variant's wave loads; the wet
   fractions and the splash zone's mesh of :mod:`analysis.splash`; buoyancy, the
   external pressure p_e (II.91) and the structural added mass stay the mean level's);
4. the end conditions (:func:`dynamic_end_conditions`): the static ones, with the
   prescribed positions and angles of a moving end following its motion
   (:mod:`analysis.motions`), plus the kinematic conditions v = C r_t and
   omega = E theta_t at one end;
5. :func:`solvers.dynamics.integrate` on the statics' mesh, the static state
   settled on it first;
6. the histories, envelopes and extremes (:class:`SceneSimulation`).

Units SI: s in m, t in s, forces N, angles rad (degrees in outputs named ``_deg``).
"""
from __future__ import annotations

import dataclasses
import functools
import math
import time
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from generated.rotation import rotation, rotation_partials
from solvers import modes as md
from solvers.collocation import cap_intervals
from solvers.dynamics import (DynamicProblem, DynamicResult, DynamicStatus, SettleError, StepDiscretization,
                              TimeBoundaryCondition, integrate)

from .boundary import boundary_conditions
from .ends import end_conditions
from .linearise import _fixed_position, _rate_matrix, dynamic_module, linear_segments, out_of_plane_statics, \
    piece_added_mass, scene_statics
from .loads import current_components, current_speed
from .messages import SceneError
from .plan_turn import turned_scene, user_states
from .motions import TRANSLATION_DOFS, end_motion, motion_spec, moves_out_of_plane, turned_angles
from .jsonio import to_json
from .quantities import quantities, section_properties
from .recording import SNAPSHOTS, Recorder, Recording, beside_variables
from .scene import Scene, require_scene
from .sea_surface import surface_elevation
from .setup import Piece, surface_pieces
from .splash import SPLASH_REACH, PointCells, highest_crest, point_cells, splash_mesh, wet_fraction
from .shape import principal_psi
from .statics import SceneSolution, solve_scene
from .variant_choice import choose_damping
from .timeseries_file import TimeSeriesFile
from .touchdown_zone import band_half_width, touchdown_mesh
from .wave_mesh import WAVE_INTERVALS, wave_mesh
from .touchdown_series import extreme_reader, point_curvature_reader, polynomial_at, touchdown_reader

#: Default number of written states over the run when [dynamics] gives no output_interval.
DEFAULT_OUTPUTS = 500
#: The most output times a run may have: the channels (t, end tensions, top position, curvature and
#: touchdown channels) are held in memory at 8 bytes each per output, ~0.1 GB at 1e7 outputs (116
#: days at 1 s, 11.6 days at 0.1 s); beyond it the output times alone would not be allocated (an
#: output every 0.01 s over 1e9 s: 745 GiB), so a longer run is refused before any work.
MAX_OUTPUTS = 10_000_000
#: The dynamic mesh's longest interval when the scene gives no ``max_interval``, over the length: the
#: statics' mesh follows the static shape, smooth along a suspended span (intervals of 360 m on the
#: 1800 m line of ``riser bench dynamics``), where the dynamics carries waves.  On that line at the
#: default order 4 and tol 1e-4 the fairlead tension's periodic part is 2.1e-2 of its amplitude off
#: on the statics' mesh; with intervals of 60 m it is 5.5e-4 from the run with 30 m
#: (verification.bench.dynamics); L / 50 = 36 m lies between, the resolution of a lumped-mass line
#: of 50 segments.
DEFAULT_MAX_INTERVAL_FRACTION = 1.0 / 50.0
#: The default first step is at most this fraction of the scene's shortest time scale: at
#: omega dt = 2 pi / 100 the scheme's local error c (omega dt)^3 (c = 0.08 .. 0.33 for rho_inf
#: 1 .. 0, schemes.error_constant) is 2e-5 .. 8e-5 of the motion's amplitude, below the default
#: tol 1e-4.
FIRST_STEP_FRACTION = 1.0 / 100.0
#: The default longest step is this fraction of the scene's shortest time scale.  The error
#: estimate reads the rates of the steps behind it, so it cannot see a motion about to begin: a
#: step that grew while the ramp was still flat jumps the ramp's onset, and its error is found
#: after the riser has been struck.  Measured on the 1800 m line of ``riser bench dynamics`` (5 m
#: surge at 10 s ramped over 10 s, 20 s simulated, order 4), the top tension's RMS difference from
#: a tol 1e-5 run over 10 .. 20 s, over its amplitude: at tol 1e-2 the steps grew to 1.17 s at
#: t ~ 3 s, the axial modes then rang and held the steps at 6 ms (578 steps, 6.7e-2); capped at a
#: tenth of the 10 s the same (468 steps, 5.8e-2); at a twentieth 80 steps, 8.7e-3; at a fortieth
#: 106 steps, 5.2e-3.  At tol 1e-3 and 1e-4 the run never took a step that long: unchanged.
MAX_STEP_FRACTION = 1.0 / 20.0
#: A time series' start is a jump when its speed at t = 0 exceeds this fraction of its peak speed at
#: its rows: the natural spline's end slope is its own, not the data's (measured 4e-5 m/s at the start
#: of a series at rest whose peak is 0.063 m/s: 6e-4 of it), while a series started mid-motion
#: moves at its full speed there.
SERIES_START_FRACTION = 1e-2
#: Default simulated time when neither the scene nor the command line gives one and no end moves (s).
DEFAULT_DURATION = 60.0
#: Periods of the slowest motion simulated by default.
DEFAULT_PERIODS = 10

#: Where the top's velocity is prescribed in place of its position, its position may be relaxed onto
#: the prescribed one in this fraction of the motion's time scale (period / 2 pi); None: not relaxed.
#: Measured: at 0.05 the drift under 10 m heave at 7 s falls from 0.30 m to 0.041 m, but the taut bar's
#: axial wave (a time-series motion, tau ~ 2 ms beside 1 ms steps) then stops at t = 1 ms with a
#: singular step, so it is off until tau is chosen from the step and the axial transit time too.
POSITION_RELAXATION = None

#: Step (rad) of the central differences of E(theta) in the spin conditions: error O(h^2) ~ 1e-12
#: relative, round-off O(eps / h) ~ 2e-10 of E's O(1) entries.
SPIN_FD_STEP = 1e-6

_VELOCITIES = ("v_zeta", "v_xi", "v_eta")
_OMEGAS = ("omega_zeta", "omega_xi", "omega_eta")
_ANGLES = ("phi", "theta", "psi")
_POSITIONS = ("x", "y", "z")


@dataclasses.dataclass(frozen=True)
class SimulationSettings:
    """What the integrator is given (SI): from the scene's [dynamics] table and the command line."""

    duration: float
    output_interval: float
    dt: float
    tol: float
    rho_inf: float
    order: int
    max_steps: int
    #: The longest time step (s; None: no limit, nothing moves; :func:`default_max_step`).
    dt_max: float | None = None
    #: The longest interval of the dynamic mesh (m; None: the statics' mesh as it is; the scene's
    #: default DEFAULT_MAX_INTERVAL_FRACTION of its length).
    max_interval: float | None = None
    #: Intervals per transverse wavelength at the shortest time scale, at least, in the suspended
    #: span (:mod:`analysis.wave_mesh`): WAVE_INTERVALS when the scene gives no max_interval, None
    #: (no such cut) when it gives one or when max_interval is None.
    wave_intervals: float | None = None


def simulation_settings(scene: Scene, duration: float | None = None) -> SimulationSettings:
    """The settings of a run: ``duration`` (s) overrides the scene's; defaults as in scenes/README.md."""
    spec = scene.dynamics
    if duration is None:
        duration = spec.duration
    if duration is None:
        specs = [m for m in (motion_spec(scene, "top"), motion_spec(scene, "bottom")) if m is not None]
        # a time series is the motion's record: the run covers it (beyond its last row it is held,
        # and a run past a series that still moves there is refused: check_series_cover_run)
        ends = [m.series_times[-1] for m in specs if m.series_times and m.series_times[-1] > 0.0]
        periods = [m.slowest_period for m in specs if m.slowest_period is not None]
        duration = (max(ends) if ends else DEFAULT_PERIODS * max(periods) if periods else DEFAULT_DURATION)
    if not (math.isfinite(duration) and duration > 0.0):
        raise SceneError(f"{scene.path}: --duration: expected a positive number of seconds, got {duration!r}")
    interval = spec.output_interval or duration / DEFAULT_OUTPUTS
    outputs = math.floor(duration / interval + 1e-9) + 1
    if outputs > MAX_OUTPUTS:
        raise SceneError(f"{scene.path}: dynamics.output_interval: {interval:g} s over {duration:g} s are {outputs} "
                         f"output times, more than {MAX_OUTPUTS:g} (their channels are kept in memory): give a "
                         f"longer output_interval or a shorter duration")
    dt = spec.dt or default_first_step(scene, interval)
    longest = spec.max_interval if spec.max_interval is not None else DEFAULT_MAX_INTERVAL_FRACTION * scene.length
    dt_max = spec.dt_max if spec.dt_max is not None else default_max_step(scene)
    return SimulationSettings(float(duration), float(interval), float(dt), spec.tol, spec.rho_inf, spec.order,
                              spec.max_steps, None if dt_max is None else float(dt_max), float(longest),
                              WAVE_INTERVALS if spec.max_interval is None else None)


def shortest_time_scale(scene: Scene) -> float | None:
    """The scene's shortest time scale (s): its end motions' shortest harmonic period and their
    ramps, the regular wave's T or the sea's T_p and the waves' ramp; None when nothing moves."""
    scales = []
    for which in ("top", "bottom"):
        spec = motion_spec(scene, which)
        if spec is not None:
            scales += [h.period for h in spec.harmonics if h.amplitude > 0.0]
            scales += [spec.ramp] if spec.ramp else []
    waves = scene.environment.waves
    if waves is not None:
        scales.append(waves.period if waves.kind == "regular" else waves.Tp)
        scales += [waves.ramp] if waves.ramp else []
    return min(scales) if scales else None


def default_first_step(scene: Scene, output_interval: float) -> float:
    """The first time step when the scene gives no ``dt`` (s): a quarter of the output interval, at
    most FIRST_STEP_FRACTION of the scene's shortest time scale (:func:`shortest_time_scale`).

    The first step has no error estimate (the integrator's reads the rate before the step's), so
    it is taken as given: a long output interval made it long (an output every 100 s of a 20 s
    run: a first step of 10 s on a riser surging at 12 s, whose top then drifted 16.8 m).
    """
    dt = output_interval / 4.0
    scale = shortest_time_scale(scene)
    return dt if scale is None else min(dt, FIRST_STEP_FRACTION * scale)


def default_max_step(scene: Scene) -> float | None:
    """The longest time step when the scene gives no ``dt_max`` (s): :data:`MAX_STEP_FRACTION` of the
    scene's shortest time scale (:func:`shortest_time_scale`); None (no limit) when nothing moves."""
    scale = shortest_time_scale(scene)
    return None if scale is None else MAX_STEP_FRACTION * scale


# --------------------------------------------------------------------------- loads
def current_loads(scene: Scene, module, sides: list[str]) -> Callable | None:
    """The load function of the current at the nodes' instantaneous elevations, or None (no current).

    U_cx, U_cz and their y-slopes at y(s, t) (:func:`analysis.loads.current_components`); the
    generated Jacobian carries the slopes (chain rule through y), so Newton keeps its rate.  On a
    piece above the sea surface there is no current; below it the profile is read at depth >= 0.
    """
    cur = scene.environment.current
    if cur is None or cur.is_zero or "U_cx" not in module.PARAMS:
        return None
    iy = module.STATE_INDEX["y"]
    h_w = scene.environment.h_w
    above = np.array([side == "above" for side in sides])
    below = np.array([side == "below" for side in sides])

    def loads(t, s, w, segment):
        y = w[iy]
        y = np.where(below[segment], np.minimum(y, h_w), y)
        values = current_components(scene, y)
        return {name: np.where(above[segment], 0.0, v) for name, v in values.items()}

    return loads


#: The fluid fields of the wave loads and their position slopes (:mod:`derivation.wave_loads`).
_FLUID_AXES = "xyz"


#: |sin beta| below which a wave travels in the scene's x-y plane: sin(pi) = 1.2e-16 is round-off, and
#: a z-velocity 1e-12 of the wave's would be far below anything the run resolves.
IN_PLANE_SIN = 1e-12


def waves_leave_plane(scene: Scene) -> bool:
    """True when the scene's sea has a component travelling out of the x-y plane (a direction off
    +-x, or a spread sea): its z-velocity loads the riser out of plane, so the run is 3-D."""
    from .waves import wave_components
    sea = wave_components(scene)
    return sea is not None and bool(np.any((np.abs(np.sin(sea.direction)) > IN_PLANE_SIN) & (sea.amplitude > 0.0)))


def wave_reach(scene: Scene) -> float:
    """Half-width (m) of the band about the mean level where the sea's surface moves: the highest
    crest of the components (:func:`analysis.splash.highest_crest`) times
    :data:`analysis.splash.SPLASH_REACH`; 0 without waves."""
    from .waves import wave_components
    sea = wave_components(scene)
    return 0.0 if sea is None else SPLASH_REACH * highest_crest(sea.amplitude)


def wave_loads(scene: Scene, module, pieces: list[Piece], cells: PointCells | None = None) -> Callable | None:
    """The load function of the sea (and the current) at the nodes' instantaneous positions and time,
    or None without ``[environment.waves]`` or wave loads in the variant.

    Every Newton iteration: the fluid's velocity U_f = current + u_wave and local acceleration
    A_f = a_wave at the nodes' (x, y, z) (the Wheeler- or vertically stretched Airy kinematics,
    :meth:`analysis.waves.WaveComponents.fluid_at`), with their x-, y-, z-slopes (analytic:
    the generated slopes and the chain rule through the stretching; the current's y-slope from its profile), into
    the parameters of :mod:`derivation.wave_loads`; the generated Jacobian carries the slopes.  The
    sea is ramped in: every amplitude times the smoothstep r(t) over ``environment.waves.ramp``
    (:func:`analysis.motions.ramp`), so the surface rises with it, and A_f = r a + r' u (the growing
    amplitude's rate).  A planar variant reads z = 0 and has no z-components.

    Where the water is: the loads act on the part of the riser under the **instantaneous**
    surface y = h_w + eta, on every piece of the surface split (a crest wets the piece above the
    mean level, a trough uncovers the piece below it).  With ``cells`` each point's loads are
    weighted by the wet fraction chi of its cell (:func:`analysis.splash.wet_fraction`): the drag
    coefficients C_Dn, C_Dt (drag on the relative velocity, the current's and the waves') and the
    fluid inertia (A_f) times chi, the kinematics of a point above the surface whose cell is partly
    wet held at the surface's; without ``cells`` chi is 1 at or below the surface over the point
    and 0 above it (a sharp switch).  The current in a crest is the surface's (its profile starts
    at depth 0).  The Froude-Krylov + added-mass inertia is rho (1 + C_a) A a_n with the segment's
    C_a wherever the water is, also on the piece above the mean level, whose mass matrix has no
    added mass (:func:`analysis.linearise.piece_added_mass`): A_f is scaled there by
    (1 + C_a) / (1 + C_a of the piece's model), so the generated rho_w (1 + C_a) term gives it.
    The slopes carry chi but not chi's own derivative in the position (Newton's rate is then that of
    a chord method in the few cut cells).

    Parameters
    ----------
    scene : Scene
    module : generated dynamic variant with the wave loads
    pieces : list of Piece
        The surface split's pieces (:func:`analysis.setup.surface_pieces`), one per segment of
        the problem, in order.
    cells : PointCells, optional
        The cells of the discretisation's points (:func:`analysis.splash.point_cells`); the load
        function then takes only those points.

    Returns
    -------
    callable (t, s (P,), w (N, P), segment (P,)) -> {name: (P,)}
    """
    from .motions import ramp, ramp_rate
    from .waves import wave_components
    sea = wave_components(scene)
    if sea is None or "U_fx" not in module.PARAMS:
        return None
    st = module.STATE_INDEX
    planar = "z" not in st
    axes = 2 if planar else 3
    duration = float(scene.environment.waves.ramp or 0.0)
    h_w = scene.environment.h_w
    has_current = scene.environment.current is not None and not scene.environment.current.is_zero
    beta = scene.environment.current.direction if has_current else 0.0
    # per piece: the drag coefficients, and the factor that makes the generated (1 + C_a) the water's
    drag_n = np.array([float(p.spec.C_Dn) for p in pieces])
    drag_t = np.array([float(p.spec.C_Dt) for p in pieces])
    inertia = np.array([(1.0 + float(p.spec.C_a)) / (1.0 + piece_added_mass(p)) for p in pieces])

    def wetness(s, y, fluid):
        if cells is None:
            return fluid.wet.astype(float)
        if s.shape != cells.s.shape or not np.array_equal(s, cells.s):
            raise ValueError("wave loads: called at points other than the discretisation's cells")
        return wet_fraction(cells, y, h_w + fluid.eta)

    def loads(t, s, w, segment):
        x, y = w[st["x"]], w[st["y"]]
        z = np.zeros_like(x) if planar else w[st["z"]]
        r = ramp(t, duration)
        # the ramped sea: every amplitude times r(t) (eta, the wet test and the stretching with them);
        # its local acceleration is r a + r' u, the r' u from the amplitude's growth
        fluid = dataclasses.replace(sea, amplitude=r * sea.amplitude).fluid_at(
            t, np.vstack([x, y, z]), axes, extended=cells is not None)
        chi = wetness(np.asarray(s), y, fluid)
        growth = ramp_rate(t, duration) / r if r > 0.0 else 0.0
        u, du = fluid.velocity, fluid.velocity_slopes
        a = fluid.acceleration + growth * u
        da = fluid.acceleration_slopes + growth * du
        if has_current:
            # the current where the water is (a crest: the surface's), its slope zero above h_w
            speed, slope = current_speed(scene, np.minimum(y, h_w))
            slope = np.where(y > h_w, 0.0, slope)
            u = u + np.array([math.cos(beta) * speed, 0.0 * speed, math.sin(beta) * speed])
            du = du.copy()
            du[0, 1] += math.cos(beta) * slope
            du[2, 1] += math.sin(beta) * slope
        wet = chi > 0.0
        scale = chi * inertia[segment]
        out = {"C_Dn": chi * drag_n[segment], "C_Dt": chi * drag_t[segment]}
        for i in range(axes):
            c = _FLUID_AXES[i]
            out[f"U_f{c}"] = np.where(wet, u[i], 0.0)
            out[f"A_f{c}"] = scale * a[i]
            for j in range(axes):
                out[f"U_f{c}_{_FLUID_AXES[j]}"] = np.where(wet, du[i, j], 0.0)
                out[f"A_f{c}_{_FLUID_AXES[j]}"] = scale * da[i, j]
        return {name: value for name, value in out.items() if name in module.PARAMS}

    return loads


# --------------------------------------------------------------------------- ends
def _moving(bc, value_of_t: Callable[[float], float]) -> TimeBoundaryCondition:
    """The static condition g(w) = 0 as g(w) = value(t) - value(0): a prescribed state that moves."""
    return TimeBoundaryCondition(lambda wa, wb, t: bc.residual(wa, wb) - value_of_t(t),
                                 None if bc.jacobian is None else (lambda wa, wb, t: bc.jacobian(wa, wb)),
                                 bc.label + " + motion(t)")


@functools.lru_cache(maxsize=256)
def _rotation_partials(phi: float, theta: float, psi: float):
    """:func:`generated.rotation.rotation_partials` of one orientation, cached: an end condition's
    residual and Jacobian read the same end angles several times per Newton iteration."""
    return rotation_partials(phi, theta, psi)


@functools.lru_cache(maxsize=256)
def _rotation(phi: float, theta: float, psi: float):
    """:func:`generated.rotation.rotation`, C alone, cached: what an end condition's residual reads
    (every Newton and chord iterate, a new end orientation each time) without the three partials
    its Jacobian needs (a quarter of the work); the same values as ``rotation_partials(...)[0]``."""
    return rotation(phi, theta, psi)


def _per_end_state(evaluate: Callable[[np.ndarray, float], list]) -> Callable[[np.ndarray, float], list]:
    """``evaluate`` (end state w (N,), t -> one entry per row of an end's conditions) kept for the
    last (w, t) it saw: the rows of one end read the same state and time, every Newton and chord
    iterate, so the orientation and the prescribed motion there are evaluated once for all of
    them, not once per row."""
    last: list = [None, None]

    def at(w: np.ndarray, t: float) -> list:
        key = (np.asarray(w, dtype=float).tobytes(), t)
        if last[0] != key:
            last[0], last[1] = key, evaluate(w, t)
        return last[1]

    return at


def _end_rows(end: str, n: int, residuals: Callable, gradients: Callable, labels: Sequence[str]
              ) -> list[TimeBoundaryCondition]:
    """One TimeBoundaryCondition per label on the state of one end ('a' or 'b'): row j reads entry j
    of ``residuals(w, t)`` and ``gradients(w, t)`` (:func:`_per_end_state`, shared by the rows)."""
    pick = (lambda wa, wb: wa) if end == "a" else (lambda wa, wb: wb)
    rows = []
    for j, label in enumerate(labels):
        def residual(wa, wb, t, j=j):
            return residuals(pick(wa, wb), t)[j]

        def jacobian(wa, wb, t, j=j):
            return _slots(end, n, gradients(pick(wa, wb), t)[j].copy())

        rows.append(TimeBoundaryCondition(residual, jacobian, label))
    return rows


def _slots(end: str, n: int, grad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    zero = np.zeros(n)
    return (grad, zero) if end == "a" else (zero, grad)


def velocity_conditions(module, end: str, velocity: Callable[[float], np.ndarray],
                        position: Callable[[float], np.ndarray] | None = None,
                        relaxation: float | None = None) -> list[TimeBoundaryCondition]:
    """v = C(theta) X_t(t) at one end (II.29): the end's velocity in body components from its
    prescribed inertial velocity X_t (m/s, shape (3,)); C and its angle derivatives from
    :func:`generated.rotation.rotation_partials` (rows zeta, xi, eta), analytic Jacobians.

    With ``position`` X(t) (m, shape (3,)) and a ``relaxation`` time tau (s), the velocity is
    X_t + (X - r)/tau, r the end's position: where the velocity takes the place of a prescribed
    position, the position's discretisation error, which the velocity alone lets accumulate,
    decays in tau instead (Baumgarte's stabilisation of a constraint given through its rate).
    """
    st = module.STATE_INDEX
    n = len(module.STATES)
    dim = 3 if "z" in st else 2
    rows_r = [st[p] for p in _POSITIONS[:dim]]
    rate = 0.0 if position is None else 1.0 / float(relaxation)

    def target(w, t):
        xt = velocity(t)[:dim]
        if position is None:
            return xt
        return xt + rate * (position(t)[:dim] - w[rows_r])

    velocities = _VELOCITIES[:dim]

    @_per_end_state
    def residuals(w, t):
        C = _rotation(*_angles(w, st))
        u = target(w, t)
        return [float(w[st[vname]] - C[i, :dim] @ u) for i, vname in enumerate(velocities)]

    @_per_end_state
    def gradients(w, t):
        C, *partials = _rotation_partials(*_angles(w, st))
        u = target(w, t)
        out = []
        for i, vname in enumerate(velocities):
            grad = np.zeros(n)
            grad[st[vname]] = 1.0
            for a, dC in zip(_ANGLES, partials):
                if a in st:
                    grad[st[a]] = -float(dC[i, :dim] @ u)
            if position is not None:
                grad[rows_r] += rate * C[i, :dim]
            out.append(grad)
        return out

    labels = [f"{vname}({end}) = (C X_t)({end})" if position is None else
              f"{vname}({end}) = (C (X_t + (X - r) / {relaxation:.3g} s))({end})" for vname in velocities]
    return _end_rows(end, n, residuals, gradients, labels)


def inertial_velocity_conditions(module, end: str, components: Sequence[str],
                                 velocity: Callable[[float], np.ndarray]) -> list[TimeBoundaryCondition]:
    """(C^T v)_k = X_t,k(t) at one end for the inertial components k in ``components`` (a subset of
    x, y, z): the end's inertial velocity (II.29 read backwards, C orthogonal) along the
    components whose position is prescribed, from the prescribed X_t (m/s, shape (3,)).

    What an end with some position components prescribed and the others free (a tensioner's
    vertical force at a top held in x and z) takes in place of those positions: the local
    condition its stiff layer needs (the end's position is only an integral of the shape;
    see :func:`dynamic_end_conditions`), one row per component, analytic Jacobians.
    """
    st = module.STATE_INDEX
    n = len(module.STATES)
    dim = 3 if "z" in st else 2
    rows_v = [st[v] for v in _VELOCITIES[:dim]]

    ks = [_POSITIONS.index(c) for c in components]

    @_per_end_state
    def residuals(w, t):
        C = _rotation(*_angles(w, st))
        return [float(C[:dim, k] @ w[rows_v] - velocity(t)[k]) for k in ks]

    @_per_end_state
    def gradients(w, t):
        C, *partials = _rotation_partials(*_angles(w, st))
        out = []
        for k in ks:
            grad = np.zeros(n)
            grad[rows_v] = C[:dim, k]
            for a, dC in zip(_ANGLES, partials):
                if a in st:
                    grad[st[a]] = float(dC[:dim, k] @ w[rows_v])
            out.append(grad)
        return out

    return _end_rows(end, n, residuals, gradients, [f"{c}_t({end}) = (C^T v)_{c}({end})" for c in components])


def spin_conditions(module, end: str) -> list[TimeBoundaryCondition]:
    """omega = E(theta) theta_t at one end (II.31): 1 row (planar, omega_eta = phi_t) or 3.

    The angles' rates are the integrator's (generalised-alpha) rates of those states; E from the
    generated angle rows (:func:`analysis.linearise._rate_matrix`), its angle derivatives by
    central differences (E is smooth away from theta = +-pi/2)."""
    st = module.STATE_INDEX
    n = len(module.STATES)
    dim = 3 if "z" in st else 2
    pick = (lambda wa, wb, va, vb: (wa, va)) if end == "a" else (lambda wa, wb, va, vb: (wb, vb))
    omegas = _OMEGAS if dim == 3 else ("omega_eta",)
    names = _ANGLES if dim == 3 else ("phi",)
    rows = []
    for i, oname in enumerate(omegas):
        def evaluate(w, v, i=i, oname=oname):
            E = _rate_matrix(module, w)
            rates = np.array([v[st[a]] for a in names])
            g_w, g_v = np.zeros(n), np.zeros(n)
            g_w[st[oname]] = 1.0
            for j, a in enumerate(names):
                g_v[st[a]] = -E[i, j]
            if dim == 3:
                for a in names:
                    h = SPIN_FD_STEP
                    up, down = w.copy(), w.copy()
                    up[st[a]] += h
                    down[st[a]] -= h
                    g_w[st[a]] -= float((_rate_matrix(module, up)[i] - _rate_matrix(module, down)[i]) @ rates) / (2 * h)
            return float(w[st[oname]] - E[i] @ rates), g_w, g_v

        def jacobian(wa, wb, t, va, vb, ev=evaluate):
            w, v = pick(wa, wb, va, vb)
            _, g_w, g_v = ev(w, v)
            return (*_slots(end, n, g_w), *_slots(end, n, g_v))

        rows.append(TimeBoundaryCondition(lambda wa, wb, t, va, vb, ev=evaluate: ev(*pick(wa, wb, va, vb))[0],
                                          jacobian, f"{oname}({end}) = (E theta_t)({end})", uses_rates=True))
    return rows


def _angles(w, st) -> list[float]:
    return [float(w[st[a]]) if a in st else 0.0 for a in _ANGLES]


def _in_states(bc, static_module, module):
    """A static condition on the static variant's states, read on the dynamic variant's (by name)."""
    idx = np.array([module.STATE_INDEX[n] for n in static_module.STATES])
    n = len(module.STATES)

    def scatter(g):
        out = np.zeros(n)
        out[idx] = g
        return out

    def jac(wa, wb):
        ga, gb = bc.jacobian(wa[idx], wb[idx])
        return scatter(ga), scatter(gb)

    return dataclasses.replace(bc, residual=lambda wa, wb: bc.residual(wa[idx], wb[idx]),
                               jacobian=None if bc.jacobian is None else jac)


def dynamic_end_conditions(scene: Scene, static_module, module, shape, planar: bool, at_rest: bool = False,
                           relaxation: float | None = None,
                           end_positions: dict[str, np.ndarray] | None = None) -> list[TimeBoundaryCondition]:
    """The N end conditions of the dynamic problem (II.15).

    The static conditions of the scene (:func:`analysis.boundary.boundary_conditions` for the static
    variant ``static_module``, in the order of :func:`analysis.ends.end_conditions`) read on the
    dynamic variant's states; at a moving end a prescribed position component follows the
    rigid-body motion X(t) = X_ref + u + R (X0 - X_ref) where it moves
    (:meth:`analysis.motions.EndMotion.moved_components`), and a clamped end's prescribed angles
    follow its turned triad: phi0 + pitch(t) in the plane, the solution of
    C(phi, theta, psi) = C0 R(t)^T in 3-D (:func:`analysis.motions.turned_angles`; psi only where
    the torsion is fixed, a pinned end's psi stays the static one).  Then the kinematic
    conditions at the ends with a fixed position: v = C X_t at each (the top's in place of its
    position when both are fixed: a stiff bending or axial layer at each end needs a local
    condition there, and a position is only an integral of the shape) and omega = E theta_t at the
    first, with the integrator's rates of the angle states, so that they hold for prescribed
    angles as for free ones; with ``relaxation`` (s) the top's velocity then relaxes its position
    onto the prescribed one in that time (:func:`velocity_conditions`).  ``at_rest``: the
    conditions of the static state held at rest (all positions, v = 0 and omega = E theta_t at
    one end), for the settle of the initial state.

    Parameters
    ----------
    end_positions : dict, optional
        "bottom", "top" -> the ends' static positions X0 (m, shape (3,)), from the statics
        (:func:`static_end_positions`); default the scene's positions, 0 where free.

    Raises
    ------
    SceneError
        A motion the end cannot take (:func:`motion_refusals`), one line naming the key.
    """
    x0 = end_positions or {w: _scene_position(scene, w) for w in ("bottom", "top")}
    check_end_motions(scene, x0)
    static = [_in_states(bc, static_module, module) for bc in boundary_conditions(scene, static_module, shape)]
    specs = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    out = []
    for spec, bc in zip(specs, static):
        end = spec.end
        motion = end_motion(scene, end.which) if end is not None else None
        if motion is None:
            out.append(TimeBoundaryCondition.steady(bc))
        elif spec.kind == "position" and spec.component in motion.moved_components(x0[end.which]):
            i = "xyz".index(spec.component)
            position = prescribed_end_position(scene, end.which, x0[end.which])
            out.append(_moving(bc, lambda t, X=position, i=i, a=x0[end.which][i]: X(t)[i] - a))
        elif spec.kind in ("tangent", "twist") and end.orientation == "clamped" and motion.rotations:
            if planar:
                # the plane's only rotation is pitch about z: phi turns by it (C0 R_z^T = C(phi0 + pitch))
                out.append(_moving(bc, lambda t, m=motion: m.value("pitch", t)))
            else:
                k = _ANGLES.index(spec.component)
                angles0 = _scene_angles(scene, end)
                turned = _turned(motion, angles0)
                out.append(_moving(bc, lambda t, f=turned, k=k, a=angles0[k]: f(t)[k] - a))
        else:
            out.append(TimeBoundaryCondition.steady(bc))
    fixed = fixed_ends(scene, module)
    # a cable has no angular-velocity unknowns (they follow from the Euler-angle rates): no spin rows
    spin = spin_conditions if "omega_eta" in module.STATE_INDEX else (lambda module, end: [])
    if at_rest:
        return out + velocity_conditions(module, fixed[0], lambda t: np.zeros(3)) + spin(module, fixed[0])
    if len(fixed) == 2:
        # Both ends' positions prescribed: at the top the velocity takes the place of the position
        # (the position follows from it), so that each end has the local conditions of its stiff
        # layers (see the module docstring).
        out = [bc for spec, bc in zip(specs, out) if not (spec.kind == "position" and spec.end.end == "b")]
    held = partly_held_top(scene, module) if fixed == ["a"] else []
    if held:
        # The top held in some components and free in the others: its velocity along the held ones
        # takes the place of their positions, as at a fully held top (the position is an integral of
        # the shape; its stiff layer needs a local condition).
        out = [bc for spec, bc in zip(specs, out)
               if not (spec.kind == "position" and spec.end.end == "b" and spec.component in held)]
        out += inertial_velocity_conditions(module, "b", held, _end_velocity(scene, "top", x0["top"]))
    for e in fixed:
        which = "bottom" if e == "a" else "top"
        velocity = _end_velocity(scene, which, x0[which])
        if len(fixed) == 2 and e == "b" and relaxation is not None:
            out += velocity_conditions(module, e, velocity, prescribed_end_position(scene, which, x0[which]), relaxation)
        else:
            out += velocity_conditions(module, e, velocity)
    out += spin(module, fixed[0])
    if len(out) != len(module.STATES):
        raise ValueError(f"{scene.path}: {len(out)} dynamic end conditions for the {len(module.STATES)} states "
                         f"of {module.NAME}")
    return out


def check_end_motions(scene: Scene, x0: dict) -> None:
    """A SceneError, one line naming the motion's key, when an end cannot take its motion
    (:func:`motion_refusals`); ``x0`` "bottom"/"top" -> the ends' static positions (m, shape (3,))."""
    for which in ("bottom", "top"):
        reasons = motion_refusals(scene, which, x0[which])
        if reasons:
            raise SceneError(f"{scene.path}: dynamics.{which}_motion: " + "; ".join(reasons))


def motion_refusals(scene: Scene, which: str, x0: np.ndarray) -> list[str]:
    """Why the end ``which`` (statically at ``x0``, m, shape (3,)) cannot take its motion: empty when it can.

    A component the motion moves (a translation, or a rotation about a reference point off the
    end) must be a fixed position of the end; a rotation needs a clamped end (its triad turns) or
    a fixed position (a pinned end turning about a point: a flex joint takes the rotation)."""
    motion = end_motion(scene, which)
    if motion is None:
        return []
    end = scene.top if which == "top" else scene.bottom
    reasons = []
    rotations = ", ".join(motion.rotations)
    for c in motion.moved_components(x0):
        i = "xyz".index(c)
        if end.position[i] is not None:
            continue
        if TRANSLATION_DOFS[i] in motion.dofs:
            reasons.append(f"{TRANSLATION_DOFS[i]} cannot move the {which} end: it needs a fixed {c} "
                           f"(ends.{which}.{c} is free, a force is given there)")
        else:
            reasons.append(f"{rotations} cannot move the {which} end: about dynamics.{which}_motion.reference_point "
                           f"they move its {c}, but ends.{which}.{c} is free (a force is given there)")
    if motion.rotations and end.orientation != "clamped" and all(p is None for p in end.position):
        reasons.append(f"{rotations} cannot move the {which} end: it is free (ends.{which}.orientation = "
                       f"\"pinned\" and no fixed position): a rotation needs a clamped end or a fixed position")
    return reasons


def _scene_position(scene: Scene, which: str) -> np.ndarray:
    end = scene.top if which == "top" else scene.bottom
    return np.array([0.0 if p is None else float(p) for p in end.position])


def _scene_angles(scene: Scene, end) -> tuple[float, float, float]:
    """The static Euler angles (rad) of a clamped end, as its conditions prescribe them (psi the
    principal axes' angle where the torsion is fixed, else 0: only read where it is fixed)."""
    psi = 0.0 if end.psi is None else principal_psi(scene, end.psi)
    return float(end.phi), float(end.theta or 0.0), float(psi)


def _turned(motion, angles0: tuple[float, float, float]) -> Callable[[float], tuple[float, float, float]]:
    """t -> :func:`analysis.motions.turned_angles`, cached: each angle row reads it at the same times."""

    @functools.lru_cache(maxsize=8)
    def at(t: float) -> tuple[float, float, float]:
        return turned_angles(motion, t, angles0)

    return at


def static_end_positions(solution: SceneSolution) -> dict[str, np.ndarray]:
    """"bottom", "top" -> the ends' positions X0 (m, shape (3,)) in a static solution (z = 0 in a
    planar one): the fixed ones as given, the free ones as solved."""
    sp = solution.setup
    st = sp.module.STATE_INDEX
    w = np.asarray(solution.result.sol(np.array([0.0, sp.scene.length])))
    return {which: np.array([float(w[st[c], k]) if c in st else 0.0 for c in _POSITIONS])
            for which, k in (("bottom", 0), ("top", 1))}


def partly_held_top(scene: Scene, module) -> list[str]:
    """The position components ("x", "y", "z") prescribed at a top that is free in others (a
    tensioner's force along y, the vessel holding x and z); [] when the top is held in every
    component of the variant's plane or space, or in none."""
    dim = 3 if "z" in module.STATE_INDEX else 2
    held = [c for i, c in enumerate(_POSITIONS[:dim]) if scene.top.position[i] is not None]
    return held if 0 < len(held) < dim else []


def fixed_ends(scene: Scene, module) -> list[str]:
    """The ends ('a' bottom, 'b' top) whose position is prescribed in every component of the
    variant's plane or space; ['a'] when none is (the kinematic conditions go there)."""
    dim = 3 if "z" in module.STATE_INDEX else 2
    return [e for e in ("a", "b") if _fixed_position(scene, e, dim)] or ["a"]


def _per_time(evaluate: Callable[[float], np.ndarray]) -> Callable[[float], np.ndarray]:
    """``evaluate`` (t -> read-only (3,)) cached per time: every end-condition row and its Jacobian
    read it at the same step time, so it is computed once per time."""
    @functools.lru_cache(maxsize=8)
    def at(t: float) -> np.ndarray:
        out = evaluate(t)
        out.setflags(write=False)
        return out

    return at


def prescribed_end_position(scene: Scene, which: str, x0: np.ndarray) -> Callable[[float], np.ndarray]:
    """t -> the prescribed inertial position X(t) (m, shape (3,)) of an end statically at ``x0``
    (:meth:`analysis.motions.EndMotion.position`)."""
    motion = end_motion(scene, which)
    base = np.array(x0, dtype=float)
    base.setflags(write=False)
    if motion is None:
        return lambda t: base
    return _per_time(lambda t: motion.position(t, base))


def _end_velocity(scene: Scene, which: str, x0: np.ndarray) -> Callable[[float], np.ndarray]:
    """The prescribed inertial velocity dX/dt (m/s, shape (3,)) of an end statically at ``x0``: zero,
    or u' + R' (X0 - X_ref) (:meth:`analysis.motions.EndMotion.velocity`)."""
    motion = end_motion(scene, which)
    if motion is None:
        return lambda t: np.zeros(3)
    base = np.array(x0, dtype=float)
    return _per_time(lambda t: motion.velocity(t, base))


# --------------------------------------------------------------------------- result
@dataclasses.dataclass
class SceneSimulation:
    """A simulated scene.

    Attributes
    ----------
    scene : Scene
    statics : SceneSolution
        The initial state.
    result : DynamicResult or None
        The integrator's result (None when the statics failed).
    module : generated dynamic variant
    settings : SimulationSettings
    record : Recording or None
        Channels, envelopes, extremes and snapshots (:mod:`analysis.recording`).
    states : ndarray, shape (K, N, P), or None
        Every state at every output point and time (None when not kept: a streamed run).
    history : dict or None
        Quantities at the output times and points: name -> (K, P) (T, curvature,
        bending_moment, x, y, z, ...), from :func:`analysis.quantities.quantities`; None when not kept.
    info : dict
        Variant, planar, end conditions, segments, settings, the streamed file.
    wall_time : float
        Seconds for the whole simulation (statics included).
    """

    scene: Scene
    statics: SceneSolution
    result: DynamicResult | None
    module: object
    settings: SimulationSettings
    record: Recording | None
    states: np.ndarray | None
    history: dict | None
    info: dict
    wall_time: float

    @property
    def success(self) -> bool:
        return self.result is not None and self.result.success

    @property
    def message(self) -> str:
        if self.result is None:
            return f"statics did not converge: {self.statics.result.message}"
        return self.result.message

    @property
    def times(self) -> np.ndarray:
        """Output times (K,), s."""
        return self.record.times if self.record is not None else np.empty(0)

    @property
    def s(self) -> np.ndarray:
        """Output points (P,): the collocation points (m), segment joins twice."""
        return self.record.s if self.record is not None else np.empty(0)


def motion_time_scale(scene: Scene, settings: SimulationSettings) -> float:
    """The time over which the scene's motions change by O(1) (s): the shortest motion period
    over 2 pi, else the duration over 2 pi."""
    periods = [h.period for m in (motion_spec(scene, "top"), motion_spec(scene, "bottom")) if m is not None
               for h in m.harmonics if h.amplitude > 0.0]
    return (min(periods) if periods else settings.duration) / (2.0 * math.pi)


def error_floors(module, w0: Callable[[np.ndarray], np.ndarray], length: float, time_scale: float) -> np.ndarray:
    """Smallest scale (N,) of each dynamic state in the time-error test (SI units).

    A riser at rest has v = omega = 0, so their own size gives no yardstick: a rate state (unit
    u/s) is measured against the largest initial state of unit u (positions for velocities,
    angles for angular velocities) over ``time_scale``: the rate at which the motion moves it.
    The other states get no floor here (0: the statics' scales apply).  (A floor from the
    motion's amplitude instead measured: 15x the steps on the vessel-motion scene at tol 1e-3,
    with the tension history 7x closer to the reference; the choice is the tolerance's meaning.)

    Parameters
    ----------
    module : generated dynamic variant
    w0 : callable s (M,) -> (N, M)
        The initial state in the variant's states.
    length : float
        Riser length (m).
    time_scale : float
        s (:func:`motion_time_scale`).
    """
    w = np.asarray(w0(np.linspace(0.0, length, 201)), dtype=float)
    units = [getattr(module, "STATE_UNITS", {}).get(n, "") for n in module.STATES]
    size: dict[str, float] = {}
    for unit, row in zip(units, w):
        size[unit] = max(size.get(unit, 0.0), float(np.max(np.abs(row))))
    return np.array([size[u[:-2]] / time_scale if u.endswith("/s") and size.get(u[:-2], 0.0) > 0.0 else 0.0
                     for u in units])


def _dynamic_statics(solution: SceneSolution, planar_motion: bool):
    return scene_statics(solution) if planar_motion else out_of_plane_statics(solution)


@dataclasses.dataclass
class DynamicSetup:
    """The dynamic problem of a solved scene, ready to integrate (stages 2-4 of the module docstring).

    Attributes
    ----------
    scene : Scene
        As the end conditions read it (3-D ends for a planar scene run in 3-D).
    statics : SceneSolution
    problem : DynamicProblem
    module : generated dynamic variant
    mesh : ndarray, shape (m + 1,)
        The statics' mesh cut to ``max_interval`` and, by default, the suspended span's intervals to
        1 / WAVE_INTERVALS of the transverse wavelength at the shortest time scale
        (:func:`analysis.wave_mesh.wave_mesh`), with the touchdown band's nodes
        (:func:`analysis.touchdown_zone.touchdown_mesh`) and, with wave loads, the splash zone's
        (:func:`analysis.splash.splash_mesh`).
    w0 : callable s (M,) -> (N, M)
        The static state in the dynamic variant's states (velocities zero).
    at_rest : list of TimeBoundaryCondition
        The end conditions of the static state held at rest (the settle of II.16).
    error_floor : ndarray, shape (N,)
        :func:`error_floors` of the run.
    planar : bool
    quantities_setup : SceneProblem
        The statics' set-up with the dynamic variant, for :func:`analysis.quantities.quantities`.
    discretisation : StepDiscretization
        The run's discretisation (its points ``s`` are the output points).
    touchdown_band : (float, float) or None
        (lo, hi) of s (m) over which the mesh has the touchdown's short intervals
        (:mod:`analysis.touchdown_zone`); None without a touchdown or a band.
    unbanded : bool
        A static touchdown without a band by default (no end moves), which the sea may move over the
        mesh (:func:`analysis.touchdown_zone.unbanded_travel_warning`).
    """

    scene: Scene
    statics: SceneSolution
    problem: DynamicProblem
    module: object
    mesh: np.ndarray
    w0: Callable[[np.ndarray], np.ndarray]
    at_rest: list
    error_floor: np.ndarray
    planar: bool
    quantities_setup: object
    discretisation: StepDiscretization
    touchdown_band: tuple | None = None
    unbanded: bool = False

    def quantities(self, w: np.ndarray, v: np.ndarray | None = None, t: float = 0.0) -> dict[str, np.ndarray]:
        """Engineering quantities (:func:`analysis.quantities.quantities`) of the states w (N, P) with
        rates v (N, P) at time t, at the discretisation's points; a cable's curvature from its slopes
        (which carry the accelerations)."""
        s = self.discretisation.s
        slopes = None
        if "Q_xi" not in self.module.STATE_INDEX:
            slopes = self.discretisation.slopes_at(t, w, np.zeros_like(w) if v is None else v)
        return quantities(self.quantities_setup, w, s, slopes=slopes, sections=self.sections)

    @functools.cached_property
    def sections(self) -> dict[str, np.ndarray]:
        """The section properties at the discretisation's points, once per run
        (:func:`analysis.quantities.section_properties`)."""
        return section_properties(self.quantities_setup, self.discretisation.s)


def dynamic_mesh(static_mesh: np.ndarray, max_interval: float | None) -> np.ndarray:
    """The mesh (m' + 1,) of the dynamic solve: the statics' mesh (m + 1,), its intervals longer than
    ``max_interval`` (m) cut into equal ones (``[dynamics] max_interval``; None: as it is).

    The statics' mesh follows the static solution, whose suspended span is smooth: on the
    catenary line of the MoorDyn comparison (verification.bench.dynamics) it has intervals of
    360 m, a third of the transverse wavelength at the 10 s surge, and at the default order 4
    the fairlead tension's periodic part is 2.1e-2 of its amplitude off on it, 5.5e-4 with 30 m.
    """
    mesh = np.asarray(static_mesh, dtype=float)
    return mesh if max_interval is None else cap_intervals(mesh, max_interval)


def dynamic_setup(scene: Scene, statics: SceneSolution, settings: SimulationSettings) -> DynamicSetup:
    """The dynamic problem about a converged static solution of ``scene``.

    Raises
    ------
    ValueError
        When the statics did not converge.
    SceneError
        A motion the scene's ends cannot take (one line naming the key).
    """
    sp = statics.setup
    if not statics.result.success:
        raise ValueError(f"{scene.path}: statics did not converge ({statics.result.message}); no dynamics from it")
    if sp.scene.plan_turn and not scene.plan_turn:
        scene = turned_scene(scene, sp.scene.plan_turn)   # in the statics' axes (analysis.plan_turn)
    planar = sp.shape.planar and not moves_out_of_plane(scene) and not (
        scene.environment.waves is not None and scene.environment.waves.loads_on_riser and waves_leave_plane(scene))
    static = _dynamic_statics(statics, planar)
    pieces = surface_pieces(static.scene, sp.s_surface)  # one segment per piece
    sides = [piece.side for piece in pieces]
    # loads_on_riser = false: the sea moves the [vessel] only (its end motion), no wave loads
    waves = scene.environment.waves is not None and scene.environment.waves.loads_on_riser
    module = dynamic_module(static.features, choose_damping(scene)[0], waves=waves,
                            in_water=scene.environment.in_water)
    iy = static.module.STATE_INDEX["y"]

    def y_of_s(s):
        return np.asarray(static.sol(np.atleast_1d(np.asarray(s, dtype=float))))[iy]

    segments = linear_segments(static.scene, static.shape, module, y_of_s, sp.s_surface)
    relaxation = None if POSITION_RELAXATION is None else POSITION_RELAXATION * motion_time_scale(scene, settings)
    x0 = static_end_positions(statics)
    bcs = dynamic_end_conditions(static.scene, static.module, module, static.shape, planar, relaxation=relaxation,
                                 end_positions=x0)
    # the statics' mesh, cut to dynamics.max_interval (dynamic_mesh)
    mesh = dynamic_mesh(statics.result.mesh, settings.max_interval)
    w0 = md.static_to_dynamic(static.module, module, static.sol)
    period = shortest_time_scale(scene)
    if settings.max_interval is not None and settings.wave_intervals and period is not None:
        # the suspended span's intervals short beside its transverse wavelength (analysis.wave_mesh)
        capped = StepDiscretization(DynamicProblem(module, segments, bcs), mesh, settings.order)
        mesh = wave_mesh(capped, w0(capped.s), period, settings.wave_intervals)
    # short intervals over the band the touchdown travels (analysis.touchdown_zone)
    band = None
    touchdown = (statics.summary or {}).get("touchdown")
    if touchdown is not None and touchdown.get("s") is not None:
        half_width = band_half_width(scene, x0, settings.duration)
        if half_width > 0.0:
            mesh = touchdown_mesh(mesh, float(touchdown["s"]), half_width)
            band = (max(float(touchdown["s"]) - half_width, 0.0), min(float(touchdown["s"]) + half_width, scene.length))
    if waves:
        # short cells where the surface moves along the riser (analysis.splash)
        mesh = splash_mesh(mesh, y_of_s, scene.environment.h_w, wave_reach(scene))
        bare = StepDiscretization(DynamicProblem(module, segments, bcs), mesh, settings.order)
        cells = point_cells(bare.s, bare.interval_points, bare.h, bare.tableau.b, bare.segment_of_point)
        load_function = wave_loads(scene, module, pieces, cells)
    else:
        load_function = current_loads(scene, module, sides)
    problem = DynamicProblem(module, segments, bcs, loads=load_function)
    floor = error_floors(module, w0, scene.length, motion_time_scale(scene, settings))
    at_rest = dynamic_end_conditions(static.scene, static.module, module, static.shape, planar, at_rest=True,
                                     end_positions=x0)
    unbanded = (band is None and scene.dynamics.touchdown_band is None and touchdown is not None
                and touchdown.get("s") is not None)
    return DynamicSetup(static.scene, statics, problem, module, mesh, w0, at_rest, floor, planar,
                        dataclasses.replace(sp, module=module, shape=static.shape),
                        StepDiscretization(problem, mesh, settings.order), band, unbanded)


def output_times(settings: SimulationSettings) -> np.ndarray:
    """0, output_interval, ..., duration (the last one included), shape (K,)."""
    outputs = np.arange(0.0, settings.duration * (1 + 1e-12), settings.output_interval)
    if outputs[-1] < settings.duration * (1 - 1e-9):
        outputs = np.append(outputs, settings.duration)
    return outputs


def start_offsets(scene, statics) -> list[dict]:
    """The ends whose unramped motion does not start from rest, with ``statics`` (a solved
    SceneSolution): {"which", "moved" (m), "speed" (m/s), "spin" (rad/s), "key"} each.  "spin" is
    the angular velocity at t = 0 of a clamped end's triad (whose angles the motion prescribes: a
    pinned end's rotation acts through its arm, in "speed").  Judged against 1e-9 of the riser's
    length (m) and of the length per second (m/s), and 1e-9 rad/s, round-off of a motion that
    starts at 0; a time series' speed and spin against SERIES_START_FRACTION of their peaks (its
    spline's own end slope)."""
    out = []
    x0 = static_end_positions(statics)
    small = 1e-9 * scene.length
    for which in ("bottom", "top"):
        motion, spec = end_motion(scene, which), motion_spec(scene, which)
        if motion is None or spec.ramp > 0.0:
            continue
        clamped = (scene.top if which == "top" else scene.bottom).orientation == "clamped" and bool(motion.rotations)
        moved = float(np.linalg.norm(motion.position(0.0, x0[which]) - x0[which]))
        speed = float(np.linalg.norm(motion.velocity(0.0, x0[which])))
        spin = float(np.linalg.norm(motion.angular_velocity(0.0))) if clamped else 0.0
        rows = spec.series_times if scene.dynamics.motion(which) is not None else ()
        slow = max(small, SERIES_START_FRACTION * max((float(np.linalg.norm(motion.velocity(r, x0[which])))
                                                       for r in rows), default=0.0))
        slow_spin = max(1e-9, SERIES_START_FRACTION * max((float(np.linalg.norm(motion.angular_velocity(r)))
                                                           for r in rows), default=0.0)) if clamped else 0.0
        if moved > small or speed > slow or (clamped and spin > slow_spin):
            key = "vessel.ramp" if scene.dynamics.motion(which) is None else f"dynamics.{which}_motion.ramp"
            out.append({"which": which, "moved": moved if moved > small else 0.0,
                        "speed": speed if speed > slow else 0.0,
                        "spin": spin if clamped and spin > slow_spin else 0.0, "key": key})
    return out


def series_edge_jumps(scene: Scene, x0: dict, t_end: float) -> list[dict]:
    """Where a time-series motion does not cover the run from 0 to ``t_end`` (s) and still moves its end
    there: {"which", "edge" ("ends" or "starts"), "t" (s, the row's time), "speed" (m/s), "spin" (rad/s)} each.

    Outside its rows a series is held at its first or last row (:mod:`analysis.motions`), so where the
    run passes its last row (or starts before its first) while the series still moves the end, the
    prescribed velocity v = C X_t (II.29), and a clamped end's angular velocity, jump to (from) zero
    there.  The jump is the difference of the one-sided rates at the row's time (the held side one ulp
    outside it), judged as :func:`start_offsets` judges a series' start: against
    SERIES_START_FRACTION of the series' peak rates at its rows (a series that comes to rest keeps
    its natural spline's own end slope), at least 1e-9 of the riser's length per second and 1e-9
    rad/s.  ``x0`` maps "bottom"/"top" to the end's static position (3,), m."""
    out = []
    small = 1e-9 * scene.length
    for which in ("bottom", "top"):
        spec = scene.dynamics.motion(which)
        if spec is None or not spec.series_times:
            continue
        motion = end_motion(scene, which)
        clamped = (scene.top if which == "top" else scene.bottom).orientation == "clamped" and bool(motion.rotations)
        rows = spec.series_times
        speed = lambda t, m=motion, x=x0[which]: float(np.linalg.norm(m.velocity(t, x)))  # noqa: E731
        slow = max(small, SERIES_START_FRACTION * max(speed(r) for r in rows))
        slow_spin = max(1e-9, SERIES_START_FRACTION * max(float(np.linalg.norm(motion.angular_velocity(r)))
                                                           for r in rows))
        first, last = rows[0], rows[-1]
        for t, held, edge in ((last, math.nextafter(last, math.inf), "ends"),
                              (first, math.nextafter(first, -math.inf), "starts")):
            if (edge == "ends" and not last < t_end) or (edge == "starts" and not 0.0 < first < t_end):
                continue
            jump = float(np.linalg.norm(motion.velocity(t, x0[which]) - motion.velocity(held, x0[which])))
            spin = float(np.linalg.norm(motion.angular_velocity(t) - motion.angular_velocity(held))) if clamped else 0.0
            if jump > slow or spin > slow_spin:
                out.append({"which": which, "edge": edge, "t": float(t), "speed": jump if jump > slow else 0.0,
                            "spin": spin if spin > slow_spin else 0.0})
    return out


def check_series_cover_run(scene: Scene, statics: SceneSolution, t_end: float) -> None:
    """A SceneError, one line naming the motion's ``time_series``, when a series ends inside the run of
    ``t_end`` seconds (or starts after its start) while it still moves its end (:func:`series_edge_jumps`),
    with ``statics`` the scene's solved static state.  Held at its row from there, the end's velocity
    would jump: a shock that the time steps follow only at nanoseconds, its tension peaks set by the
    step, not by the riser (measured on a 120 m catenary whose 0.5 m surge series ended at 2 s at
    0.785 m/s, run for 3 s: 99142 steps down to 3e-9 s, 2 min of wall time for the last second,
    top tensions of -29 .. 23 MN about a static 34 kN).  The run is refused before it starts."""
    if statics.setup.scene.plan_turn and not scene.plan_turn:
        scene = turned_scene(scene, statics.setup.scene.plan_turn)   # the axes the static positions are in
    for j in series_edge_jumps(scene, static_end_positions(statics), t_end):
        which, t = j["which"], j["t"]
        rates = " and ".join(([f"{j['speed']:.3g} m/s"] if j["speed"] else [])
                             + ([f"{math.degrees(j['spin']):.3g} deg/s"] if j["spin"] else []))
        if j["edge"] == "ends":
            where, held, give = (f"end at t = {t:g} s, inside the run (0 .. {t_end:g} s)", "its last row after it",
                                 f"rows up to t = {t_end:g} s that come to rest at their end, or a duration of at "
                                 f"most {t:g} s (dynamics.duration, --duration)")
        else:
            where, held, give = (f"start at t = {t:g} s, after the run does (0 s)", "its first row before it",
                                 "rows from t = 0")
        raise SceneError(f"{scene.path}: dynamics.{which}_motion.time_series: its rows {where}, while they still "
                         f"move the {which} end ({rates}): held at {held}, the end's velocity would jump there by "
                         f"that, a shock the time steps follow only at nanoseconds (tension peaks set by the step, "
                         f"not by the riser); give {give}")


def simulate_scene(scene: Scene, duration: float | None = None, statics: SceneSolution | None = None,
                   progress: Callable[[float, int, int], None] | None = None, keep: bool = True,
                   stream_to: str | Path | None = None) -> SceneSimulation:
    """Simulate a scene in time from its static state (the stages in the module docstring).

    Parameters
    ----------
    scene : Scene
    duration : float, optional
        Simulated time (s); default the scene's [dynamics] duration (see :func:`simulation_settings`).
    statics : SceneSolution, optional
        A solved static state of ``scene`` (default: solved here).
    progress : callable (t, steps, rejected), optional
        After every accepted step.
    keep : bool
        Keep every state at every output time in memory (``states``, ``history``) and the
        integrator's per-step history (``result.step_history``); False for long runs that stream
        the states to a file: memory then grows only by the channels' 8 bytes per channel per
        output time (:mod:`analysis.recording`), not with the steps or the points.
    stream_to : path, optional
        Write the time series to this netCDF file as the run goes (:class:`TimeSeriesFile`).

    Returns
    -------
    SceneSimulation
        ``success`` tells whether the run reached the end; ``message`` says why not.
    """
    require_scene(scene, "simulate_scene")
    started = time.perf_counter()
    settings = simulation_settings(scene, duration)
    statics = statics or solve_scene(scene)
    user = scene
    if statics.setup.scene.plan_turn and not scene.plan_turn:
        # the statics were solved turned: so is the run (analysis.plan_turn)
        scene = turned_scene(scene, statics.setup.scene.plan_turn)
    if not statics.result.success:
        return SceneSimulation(scene, statics, None, None, settings, None, None, None, {"variant": None},
                               time.perf_counter() - started)
    check_series_cover_run(scene, statics, settings.duration)
    setup = dynamic_setup(scene, statics, settings)
    module = setup.module
    info = {"variant": module.NAME, "static_variant": statics.setup.variant, "planar": setup.planar,
            "end_conditions": [bc.label for bc in setup.problem.bcs],
            "segments": [seg.name for seg in setup.problem.segments],
            "top_velocity_prescribed": fixed_ends(setup.scene, module) == ["a", "b"],
            "settings": dataclasses.asdict(settings), "mesh_intervals": int(len(setup.mesh) - 1),
            "touchdown_band_m": None if setup.touchdown_band is None else list(setup.touchdown_band),
            # the mesh a touchdown moved by the sea alone travels over (analysis.touchdown_zone)
            "unbanded_mesh_m": [float(x) for x in setup.mesh] if setup.unbanded else None}
    disc_s = setup.discretisation.s
    polynomial = polynomial_at(setup.discretisation)      # one per output, for both readers
    # the sea surface over the points' positions in the scene's axes, as the recorder has them
    sea, touchdown = surface_elevation(user), touchdown_reader(setup, polynomial)   # beside the response
    sink = None
    if stream_to is not None:
        sink = TimeSeriesFile(Path(stream_to), module, disc_s, _file_attributes(scene, info),
                              beside_variables(scene, touchdown is not None))
        info["timeseries_file"] = str(stream_to)
    recorder = Recorder(setup.quantities, disc_s, scene.dynamics.curvature_at,
                        np.linspace(0.0, settings.duration, SNAPSHOTS), keep=keep, sink=sink, sea=sea,
                        touchdown=touchdown,
                        curvature_reader=point_curvature_reader(setup, scene.dynamics.curvature_at, polynomial),
                        extreme_reader=extreme_reader(setup, polynomial),
                        user_states=(lambda w: user_states(module, w, scene.plan_turn)) if scene.plan_turn else None)
    guard = CableCompressionStop(recorder, disc_s) if scene.cable else None
    try:
        result = integrate(setup.problem, setup.mesh, setup.w0, settings.duration, order=settings.order,
                           rho_inf=settings.rho_inf, tol=settings.tol, dt=settings.dt, dt_max=settings.dt_max,
                           output_times=output_times(settings), observer=recorder.output,
                           step_observer=guard or recorder.step, max_steps=settings.max_steps, progress=progress,
                           settle=setup.at_rest, error_floor=setup.error_floor, keep_history=keep)
    except SettleError as exc:
        moved = [f for f in start_offsets(scene, statics) if f["moved"]]
        if not moved:
            raise
        f = moved[0]
        raise SceneError(f"{scene.path}: {f['key'].replace('.ramp', '')}: the motion at t = 0 moves the {f['which']} "
                         f"end {f['moved']:.4g} m from its static position, and the equilibrium there did not solve "
                         f"({exc}); give {f['key']} (s) to start from the statics") from None
    finally:
        if sink is not None:
            sink.close()
    if guard is not None and guard.found is not None and result.status == DynamicStatus.STOPPED:
        result = dataclasses.replace(result, message=guard.message())
    states, history = recorder.kept(len(module.STATES))
    return SceneSimulation(scene, statics, result, module, settings, recorder.recording(), states, history, info,
                           time.perf_counter() - started)


class CableCompressionStop:
    """The step observer of a cable's run (EI = 0): records the step on ``recorder`` (a
    :class:`~analysis.recording.Recorder`) and stops the run at the first accepted step with a
    tension below zero anywhere.  That step's tension is recorded (the run's least tension shows the
    compression), its curvature and moment are not: a cable's curvature is its normal load over T,
    unbounded as T -> 0 (measured: 5175 rad/m printed as the extreme of a 50 m chain going slack).

    A cable carries no compression and its equations divide by T (II.104, II.105 with Q = 0):
    past T = 0 the states are no longer a cable's (measured on a light polyester line going
    slack under heave: the steps then fell to 1e-8 s before Newton gave up, and the last
    accepted states carried curvatures of 2.7e3 .. 4.7e5 1/m, printed as the run's extremes).
    Stopped at the first compressed step, the run keeps what is a cable's and says where and
    when it went slack, with the tension there at rest and the mesh to check before the model: on
    a chain-wire-chain leg a top chain on too few intervals fed an oscillation that took the
    grounded chain, at 19 kN at rest, into compression (:mod:`analysis.wave_mesh`).
    """

    def __init__(self, recorder, s: np.ndarray):
        self._recorder, self._s = recorder, np.asarray(s, dtype=float)
        #: (t (s), T (N), s (m)) of the first compressed step, or None.
        self.found: tuple[float, float, float] | None = None
        #: The static tension (N) at that point, or None (no static state recorded).
        self.at_rest: float | None = None

    def __call__(self, t: float, w: np.ndarray, v: np.ndarray) -> bool:
        q = self._recorder.quantities_at(t, w, v)
        T = np.asarray(q["T"], dtype=float)
        j = int(np.argmin(T))
        if T[j] < 0.0 and self.found is None:
            self.found = (float(t), float(T[j]), float(self._s[j]))
            static = self._recorder.static.get("T")
            self.at_rest = None if static is None else float(np.asarray(static)[j])
        self._recorder.track_step(t, q, w, v, only=("T",) if self.found is not None else None)
        return self.found is not None

    def message(self) -> str:
        """Why the run stopped (one line)."""
        t, T, s = self.found
        rest = "" if self.at_rest is None else f", {self.at_rest:.4g} N at rest"
        return (f"stopped at t = {t:.6g} s: the cable went into compression (T = {T:.4g} N at s = {s:.2f} m{rest}); "
                f"a cable carries no compression and its equations divide by T (II.104, II.105 with Q = 0): give it "
                f"bending stiffness (EI > 0) to follow it through, once a finer mesh in s (dynamics.max_interval, "
                f"dynamics.order) stops there too (a motion the mesh under-resolves can feed a tension oscillation "
                f"that shorter steps damp less: analysis/wave_mesh.py)")


def _file_attributes(scene: Scene, info: dict) -> dict:
    """Global attributes of timeseries.nc: the scene (its file's text), the variant, the conventions."""
    try:
        text = Path(scene.path).read_text(encoding="utf-8")
    except OSError:
        text = to_json(scene.raw)
    return {"title": f"riser simulate {scene.name}", "scene": scene.name, "scene_file": str(scene.path),
            "scene_toml": text, "variant": info["variant"], "planar": str(info["planar"]),
            "conventions": "SI units; y up; s from the bottom end; points are the collocation points"}
