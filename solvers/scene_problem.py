"""A scene -> the static boundary-value problem, its initial guess, and the quantities engineers read.

Stages (each a small function of the one before):

1. :func:`segment_params` -- per segment, a value for every name in the module's
   ``PARAMS``: rigidities, weights from masses x g, buoyancy from displaced
   volume x rho_w g, contents rho_i A_i g, internal-fluid inertias, drag
   coefficients, the seabed, and the current at the riser's elevation.
2. :func:`boundary_conditions` -- the scene's end conditions (seed II.15) as
   exactly N :class:`~solvers.problem.BoundaryCondition`: positions, force
   balances F(L) = F_applied and F(0) = -F_applied in inertial components (the
   internal force C^T [T, Q^xi, Q^eta] with the rotation matrix of
   :mod:`derivation.rotation`, lambdified once), tangent angles, bending
   moments EI Omega = applied moment . (xi or eta) (II.11), psi, torque, s*(0) = 0.
3. :func:`centreline_estimate` and :func:`state_guess` -- an initial guess: the
   elastic catenary of :mod:`solvers.catenary` (uniform weight), a piecewise
   catenary (weights that differ between segments, buoyancy sections), or a
   straight line when the riser is taut or an end is free; the angles,
   curvatures, shear forces (from the moment balance rows of the module) and s*
   follow from it.
4. :func:`build_problem` -- the :class:`SceneProblem` (problem, guess, module,
   features and reasons).
5. :func:`solve_scene` -- :func:`solvers.collocation.solve_static`, with the
   current and the sea-surface join refreshed from the solution's elevations
   until they stop changing (below), and a continuation in bending stiffness
   (:func:`continue_in_stiffness`), then in the seabed stiffness
   (:func:`continue_in_seabed`), when Newton fails from the guess.
6. :func:`profiles` and :func:`summary` -- wall tension P = T - p_o A_o +
   (p_i' + p + rho_i c^2) A_i beside the effective tension T (II.91.2),
   curvature, bending moment, touchdown point, extremes and where.
7. :func:`format_summary`, :func:`write_outputs` -- the text ``riser solve``
   prints, profiles.csv, profiles.png (matplotlib, Agg) and summary.json.

The current and the iterate's elevation
---------------------------------------
The strip-theory loads read the current U_c(y) at the node's elevation as the
parameters U_cx, U_cz (and their y-slopes U_cx_y, U_cz_y, which the generated
Jacobian uses for the chain rule).  :func:`solvers.collocation.solve_static`
evaluates segment parameters once per mesh as functions of s, so here U_cx(s)
is the profile at y(s) of a *known* shape (the initial guess first, then each
solution), and the slopes are passed as zero in those frozen solves: the
Jacobian then matches the frozen right-hand side and Newton stays quadratic.
:func:`solve_scene` repeats the solve from the last solution with the current
re-evaluated at its elevations (:func:`refresh`) until the current the
riser sees changes by less than ``CURRENT_RTOL`` of its largest speed -- a
fixed-point iteration on y that converges fast because drag moves the riser
mostly sideways.

The sea surface
---------------
The strip loads switch the displaced weight B* off above y = h_w (II.8) and
the current stops there: a jump in the right-hand side.  When the shape crosses
the surface once, the segment holding the crossing is split there
(:func:`surface_pieces`), with h_w moved far beyond each piece so that nothing
switches inside it; the join is refreshed with the current.

Units SI; angles in radians inside, degrees in the summary where named ``*_deg``.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from derivation.features import Features, variant_name

from .problem import BoundaryCondition, Segment, StaticProblem, fix_state
from .scene import ConditionSpec, Scene, SegmentSpec, end_conditions
from .variant_choice import ModelShape, choose_features, model_shape, variant_module

#: Regularisation speed of |u| in the drag law (m/s), the derivation's default:
#: far below any current of interest, large enough for a finite Jacobian at u = 0.
DRAG_REGULARISATION = 1e-6

#: A chord longer than (1 - TAUT_FRACTION) L is taut: the catenary degenerates
#: (H -> infinity) and a straight line is the better guess.
TAUT_FRACTION = 1e-3

#: Points of the fine grid on which the guess is built (per riser), enough to
#: resolve a touchdown region of a 2 km riser to ~1 m.
GUESS_POINTS = 2001

#: The refresh stops when the current seen by the riser changes by less than
#: this fraction of its largest speed (the drag then changes by ~2x that).
CURRENT_RTOL = 1e-4
#: Refreshes of the shape-dependent parameters before giving up (each costs a
#: few Newton steps from the previous solution).
MAX_REFRESHES = 12

#: A straight riser is beam-like (bending carries the lateral loads) when
#: max|T| L^2 / EI is below this: the tension-dominated length sqrt(EI/T) is then
#: more than ~L/3 and the T*Omega term does not dominate the lateral balance.
BEAM_LIKE = 10.0

#: How far h_w is moved beyond a piece split at the sea surface (m): any value
#: beyond the riser's reach does; only the switch B* (y <= h_w) reads h_w (C.21).
SURFACE_FAR = 1.0e6
#: The sea-surface join is refreshed until it moves by less than this fraction of L.
SURFACE_STOL = 1e-9
#: A crossing this close (fraction of L) to a segment end is left there (no sliver segment).
SURFACE_SNAP = 1e-6

#: Residual of the piecewise catenary's end position accepted, relative to L
#: (a guess only needs to be close; 1e-6 L is far below what Newton corrects).
CATENARY_RTOL = 1e-6


# ----------------------------------------------------------------------------
# section quantities (pure functions of a segment and the fraction along it)
# ----------------------------------------------------------------------------
def outer_area(seg: SegmentSpec, f) -> np.ndarray:
    """A_o = pi D_o^2 / 4 (m^2) at fraction ``f`` of the segment."""
    return math.pi * seg.outer_diameter.at(f) ** 2 / 4.0


def inner_area(seg: SegmentSpec) -> float:
    """A_i = pi D_i^2 / 4 (m^2), constant along a segment."""
    return math.pi * seg.inner_diameter ** 2 / 4.0


def buoyancy_weight_and_lift(scene: Scene, seg: SegmentSpec, f) -> tuple[Any, Any]:
    """(W_b, B_b) in N/m: module weight in air and module buoyancy, smeared over the segment.

    B_b = coverage * rho_w g pi (D_b^2 - D_o^2) / 4: the modules displace the
    annulus between their outer diameter and the pipe's (the pipe's own
    displacement is B* = rho_w g A_o, counted separately in II.8).
    """
    b = seg.buoyancy
    if b is None:
        return 0.0, 0.0
    g, rho_w = scene.environment.gravity, scene.environment.water_density
    W_b = b.coverage * b.mass_per_length * g
    B_b = b.coverage * rho_w * g * math.pi * (b.outer_diameter ** 2 - seg.outer_diameter.at(f) ** 2) / 4.0
    return W_b, B_b


def effective_weight(scene: Scene, seg: SegmentSpec, f, submerged: bool = True):
    """W = W_R + W_i + W_b - B_b - B* (II.8), N/m, at fraction ``f`` (B* only when submerged)."""
    env = scene.environment
    W_R = seg.mass_per_length.at(f) * env.gravity
    W_i = scene.contents.density * env.gravity * inner_area(seg)
    W_b, B_b = buoyancy_weight_and_lift(scene, seg, f)
    B_star = env.water_density * env.gravity * outer_area(seg, f) if (submerged and env.in_water) else 0.0
    return W_R + W_i + W_b - B_b - B_star


def pressure_offset(scene: Scene, seg: SegmentSpec, f, y):
    """T - P = p_o A_o - (p_i' + p + rho_i c^2) A_i (N) at elevation ``y`` (II.91.2).

    p_o = rho_w g (h_w - y) below the sea surface and 0 above it (II.6);
    p_i' = rho_i g (h_i - y) below the contents' free surface, 0 above (II.7).
    """
    env, con = scene.environment, scene.contents
    y = np.asarray(y, dtype=float)
    p_o = env.water_density * env.gravity * np.maximum(env.h_w - y, 0.0) if env.in_water else 0.0 * y
    p_i = con.density * env.gravity * np.maximum(con.free_surface_elevation - y, 0.0)
    return p_o * outer_area(seg, f) - (p_i + con.overpressure + con.density * con.flow_speed ** 2) * inner_area(seg)


def pressure_offset_slope(scene: Scene, seg: SegmentSpec, f, y) -> float:
    """d(T - P)/dy (N/m) of :func:`pressure_offset` (for the analytic end-condition Jacobian)."""
    env, con = scene.environment, scene.contents
    d_po = -env.water_density * env.gravity if (env.in_water and y < env.h_w) else 0.0
    d_pi = -con.density * env.gravity if y < con.free_surface_elevation else 0.0
    return float(d_po * outer_area(seg, f) - d_pi * inner_area(seg))


# ----------------------------------------------------------------------------
# the current profile
# ----------------------------------------------------------------------------
def current_speed(scene: Scene, y) -> tuple[np.ndarray, np.ndarray]:
    """(speed U (m/s), dU/dy (1/s)) of the current at elevations ``y`` (array_like).

    Linear in depth d = h_w - y between the profile points, constant beyond the
    first and last (so dU/dy = 0 there), and zero above the sea surface.
    """
    y = np.atleast_1d(np.asarray(y, dtype=float))
    cur = scene.environment.current
    if cur is None or cur.is_zero:
        return np.zeros_like(y), np.zeros_like(y)
    depth = scene.environment.h_w - y
    d, u = np.asarray(cur.depths), np.asarray(cur.speeds)
    speed = np.where(depth >= 0.0, np.interp(depth, d, u), 0.0)
    slope = np.zeros_like(y)
    if len(d) > 1:
        k = np.clip(np.searchsorted(d, depth, side="right") - 1, 0, len(d) - 2)
        inside = (depth >= d[0]) & (depth < d[-1])
        slope = np.where(inside, -(u[k + 1] - u[k]) / (d[k + 1] - d[k]), 0.0)  # dU/dy = -dU/dd
    return speed, slope


def current_components(scene: Scene, y) -> dict[str, np.ndarray]:
    """U_cx, U_cz (m/s) and their y-slopes (1/s) at elevations ``y`` (direction from x towards z)."""
    speed, slope = current_speed(scene, y)
    cur = scene.environment.current
    beta = cur.direction if cur is not None else 0.0
    c, s = math.cos(beta), math.sin(beta)
    return {"U_cx": c * speed, "U_cz": s * speed, "U_cx_y": c * slope, "U_cz_y": s * slope}


# ----------------------------------------------------------------------------
# 1. parameters
# ----------------------------------------------------------------------------
def _in_plane_rigidity(seg: SegmentSpec, shape: ModelShape):
    """The principal rigidity (Linear) that bends in the plane of a planar model."""
    return seg.EI_xi if shape.planar and shape.planar_axis == "xi" else seg.EI_eta


def _providers(scene: Scene, seg: SegmentSpec, shape: ModelShape) -> dict[str, Callable]:
    """Parameter name -> function of the fraction f along the segment (float or ndarray)."""
    env, con = scene.environment, scene.contents
    g = env.gravity
    L = seg.length
    EI_plane = _in_plane_rigidity(seg, shape)
    EI_other = seg.EI_eta if EI_plane is seg.EI_xi else seg.EI_xi
    A_i = inner_area(seg)
    Ji_bend = con.density * math.pi * seg.inner_diameter ** 4 / 64.0   # rho_i I of the bore (II.86-II.87)
    m_b = seg.buoyancy.coverage * seg.buoyancy.mass_per_length if seg.buoyancy else 0.0

    def m_R(f):
        return seg.mass_per_length.at(f)

    def J_R_bend(f):
        # Riser material about a diameter: m (D_o^2 + D_i^2)/16 (a tube's I/A), modules ignored.
        return m_R(f) * (seg.outer_diameter.at(f) ** 2 + seg.inner_diameter ** 2) / 16.0

    const = lambda v: (lambda f: v)  # noqa: E731
    table = {
        "EA": seg.EA.at,
        "EI_eta": EI_plane.at,
        "EI_xi": (seg.EI_xi if not shape.planar else EI_other).at,
        "EI_eta_s": const(EI_plane.slope(L)),
        "EI_xi_s": const((seg.EI_xi if not shape.planar else EI_other).slope(L)),
        "GI_p": seg.GI_p.at,
        "GI_p_s": const(seg.GI_p.slope(L)),
        "W": lambda f: effective_weight(scene, seg, f, submerged=env.in_water),
        "W_R": lambda f: m_R(f) * g,
        "W_b": lambda f: buoyancy_weight_and_lift(scene, seg, f)[0],
        "B_b": lambda f: buoyancy_weight_and_lift(scene, seg, f)[1],
        "W_i": const(con.density * g * A_i),
        "B_star": lambda f: env.water_density * g * outer_area(seg, f),
        "A_o": lambda f: outer_area(seg, f),
        "A_i": const(A_i),
        "rho_w": const(env.water_density),
        "rho_i": const(con.density),
        "g": const(g),
        "h_w": const(env.h_w),
        "h_i": const(con.free_surface_elevation),
        "c": const(con.flow_speed),
        "p": const(con.overpressure),
        "nu": const(0.5),  # C.21 is the seed's nu = 1/2; only C.20 variants read nu
        "D_h": seg.hydrodynamic_diameter.at,
        "C_Dn": const(seg.C_Dn),
        "C_Dt": const(seg.C_Dt),
        "C_a": const(seg.C_a),
        "u_reg": const(DRAG_REGULARISATION),
        "y_seabed": const(env.y_seabed if env.y_seabed is not None else 0.0),
        "k_seabed": const(env.seabed_stiffness or 0.0),
        "Ji_zeta": const(2.0 * Ji_bend),
        "Ji_xi": const(Ji_bend),
        "Ji_eta": const(Ji_bend),
        "m": lambda f: m_R(f) + m_b + con.density * A_i,
        "m_zeta": lambda f: m_R(f) + m_b,
        "J_R_xi": J_R_bend,
        "J_R_eta": J_R_bend,
        "J_R_zeta": lambda f: 2.0 * J_R_bend(f),
        "J_xi": lambda f: J_R_bend(f) + Ji_bend,
        "J_eta": lambda f: J_R_bend(f) + Ji_bend,
        "J_zeta": lambda f: 2.0 * (J_R_bend(f) + Ji_bend),
    }
    for name in ("F_H", "M_H", "Delta", "Theta"):
        for comp in ("zeta", "xi", "eta"):
            table[f"{name}_{comp}"] = const(0.0)  # no loads beyond the scene's (general loads: F_H = 0)
    return table


CURRENT_PARAMS = ("U_cx", "U_cz", "U_cx_y", "U_cz_y")


def _as_segment_value(fn: Callable, seg: SegmentSpec):
    """A float when the segment is uniform, else a callable s (M,) -> (M,)."""
    if not seg.varies:
        return float(np.asarray(fn(0.0)))
    return lambda s, fn=fn, s0=seg.s0, L=seg.length: np.broadcast_to(
        np.asarray(fn((np.asarray(s, dtype=float) - s0) / L), dtype=float), np.shape(s)).copy()


def segment_params(scene: Scene, seg: SegmentSpec, module, shape: ModelShape,
                   y_of_s: Callable[[np.ndarray], np.ndarray] | None = None,
                   side: str = "both") -> dict[str, Any]:
    """A value for every name of ``module.PARAMS`` on one segment.

    Parameters
    ----------
    scene, seg : the scene and one of its segments
    module : generated variant module
    shape : ModelShape
        Planar models bend about the in-plane principal axis.
    y_of_s : callable s (M,) -> y (M,) (m), optional
        Elevation of a known shape, where the current is evaluated (module
        docstring); None: the current is evaluated at y = 0.
    side : str
        ``"both"``, or for a piece of a segment split at the sea surface
        ``"below"`` / ``"above"`` it (see :func:`surface_pieces`): h_w is moved
        far above / below the piece, so that B* = rho_w g A_o (y <= h_w) does
        not switch inside it, and there is no current above the surface.

    Returns
    -------
    dict
        name -> float or callable s (M,) -> (M,).

    Raises
    ------
    KeyError
        For a parameter the scene has no quantity for (a new model term).
    """
    table = _providers(scene, seg, shape)
    out: dict[str, Any] = {}
    for name in module.PARAMS:
        if name in CURRENT_PARAMS:
            out[name] = _current_param(scene, name, y_of_s, side)
        elif name == "h_w" and side != "both":
            out[name] = scene.environment.h_w + (SURFACE_FAR if side == "below" else -SURFACE_FAR)
        elif name in table:
            out[name] = _as_segment_value(table[name], seg)
        else:
            raise KeyError(f"{module.NAME}: parameter {name!r} has no scene quantity in "
                           f"solvers.scene_problem (a new model term?)")
    return out


def _current_param(scene: Scene, name: str, y_of_s, side: str = "both"):
    """U_cx / U_cz at the known shape's elevation; their slopes 0 in frozen solves (module docstring).

    On a piece above the sea surface (``side == "above"``) there is no water and
    no current; below it (``"below"``) the profile is read at depth >= 0 even
    where the known shape pokes a little above the surface.
    """
    cur = scene.environment.current
    if cur is None or cur.is_zero or name.endswith("_y") or side == "above":
        return 0.0
    if y_of_s is None:
        return float(current_components(scene, 0.0)[name][0])
    h_w = scene.environment.h_w
    clamp = (lambda y: np.minimum(y, h_w)) if side == "below" else (lambda y: y)
    return lambda s: current_components(scene, clamp(y_of_s(np.asarray(s, dtype=float))))[name]


# ----------------------------------------------------------------------------
# 2. boundary conditions
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _rotation_functions():
    """C(phi, theta, psi) and its three partial derivatives, each (3, 3), lambdified once."""
    import sympy as sp

    from derivation.rotation import rotation_matrix

    phi, theta, psi = sp.symbols("phi theta psi", real=True)
    C = rotation_matrix(phi, theta, psi)
    parts = [C, C.diff(phi), C.diff(theta), C.diff(psi)]
    # Nested lists (not Matrix): entries that are constants stay scalars and broadcast.
    return [sp.lambdify((phi, theta, psi), M.tolist(), "numpy") for M in parts]


def rotation_and_partials(phi: float, theta: float, psi: float) -> list[np.ndarray]:
    """[C, dC/dphi, dC/dtheta, dC/dpsi] at the angles (rad); rows of C are zeta, xi, eta in i, j, k (II.14)."""
    return [np.asarray(fn(phi, theta, psi), dtype=float) for fn in _rotation_functions()]


class _Indices:
    """State name -> row of w, or None when the variant does not have the state (it is zero)."""

    def __init__(self, module):
        self.states = tuple(module.STATES)
        self.n = len(self.states)

    def __getitem__(self, name: str) -> int | None:
        return self.states.index(name) if name in self.states else None

    def value(self, w: np.ndarray, name: str) -> float:
        i = self[name]
        return 0.0 if i is None else float(w[i])


def _end_values(scene: Scene, end_which: str) -> tuple[SegmentSpec, float]:
    """(segment at the end, fraction along it) for 'bottom' or 'top'."""
    return (scene.segments[0], 0.0) if end_which == "bottom" else (scene.segments[-1], 1.0)


def _slot(end: str, grad: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    zero = np.zeros(n)
    return (grad, zero) if end == "a" else (zero, grad)


def _force_condition(scene: Scene, module, cond: ConditionSpec) -> BoundaryCondition:
    """F_i(end) = +-F_applied,i: the internal force C^T [T, Q^xi, Q^eta] (II.3) in inertial components.

    At the top F(L) = F_applied; at the bottom F(0) = -F_applied (F(s) is the
    force of the part beyond s on the part before it).  With ``force_on =
    "wall"`` the tangential part uses the wall tension P = T - (T - P) (II.91.2).
    """
    idx = _Indices(module)
    end = cond.end
    i = "xyz".index(cond.component)
    sign = 1.0 if end.end == "b" else -1.0
    applied = sign * end.force[i]
    seg, f = _end_values(scene, end.which)
    wall = end.force_on == "wall"
    names = ("T", "Q_xi", "Q_eta", "phi", "theta", "psi")

    def evaluate(w):
        T, Q1, Q2, phi, theta, psi = (idx.value(w, n) for n in names)
        C, C_phi, C_theta, C_psi = rotation_and_partials(phi, theta, psi)
        body = np.array([T, Q1, Q2])
        offset = 0.0
        grad = np.zeros(idx.n)
        if wall:
            y = idx.value(w, "y")
            offset = float(pressure_offset(scene, seg, f, y))
            body = body - np.array([offset, 0.0, 0.0])
            if idx["y"] is not None:
                grad[idx["y"]] = -pressure_offset_slope(scene, seg, f, y) * C[0, i]
        value = float(C[:, i] @ body)
        for n, row in (("T", 0), ("Q_xi", 1), ("Q_eta", 2)):
            if idx[n] is not None:
                grad[idx[n]] += C[row, i]
        for n, dC in (("phi", C_phi), ("theta", C_theta), ("psi", C_psi)):
            if idx[n] is not None:
                grad[idx[n]] += float(dC[:, i] @ body)
        return value - applied, grad

    w_of = (lambda wa, wb: wa) if end.end == "a" else (lambda wa, wb: wb)
    label = f"F_{cond.component}({end.end}) = {applied:g}" + (" (wall)" if wall else "")
    return BoundaryCondition(lambda wa, wb: evaluate(w_of(wa, wb))[0],
                             lambda wa, wb: _slot(end.end, evaluate(w_of(wa, wb))[1], idx.n), label)


def _moment_condition(scene: Scene, module, shape: ModelShape, cond: ConditionSpec) -> BoundaryCondition:
    """EI^bb Omega^b (or GI_p Omega^zeta) = +-M_applied . e_b at the end (II.11)."""
    idx = _Indices(module)
    end = cond.end
    axis = {"zeta": 0, "xi": 1, "eta": 2}[cond.component]
    seg, f = _end_values(scene, end.which)
    rigidity = {"zeta": seg.GI_p, "xi": seg.EI_xi, "eta": _in_plane_rigidity(seg, shape)}[cond.component]
    EI = float(rigidity.at(f))
    state = f"Omega_{cond.component}"
    sign = 1.0 if end.end == "b" else -1.0
    moment = sign * np.asarray(end.moment)
    name = "M^" + cond.component
    if not moment.any():
        bc = fix_state(module, end.end, state, 0.0)
        return dataclasses.replace(bc, label=f"{name}({end.end}) = 0 ({state} = 0)")
    k = idx[state]

    def evaluate(w):
        phi, theta, psi = (idx.value(w, n) for n in ("phi", "theta", "psi"))
        C, C_phi, C_theta, C_psi = rotation_and_partials(phi, theta, psi)
        grad = np.zeros(idx.n)
        grad[k] = EI
        for n, dC in (("phi", C_phi), ("theta", C_theta), ("psi", C_psi)):
            if idx[n] is not None:
                grad[idx[n]] -= float(dC[axis] @ moment)
        return EI * float(w[k]) - float(C[axis] @ moment), grad

    w_of = (lambda wa, wb: wa) if end.end == "a" else (lambda wa, wb: wb)
    return BoundaryCondition(lambda wa, wb: evaluate(w_of(wa, wb))[0],
                             lambda wa, wb: _slot(end.end, evaluate(w_of(wa, wb))[1], idx.n),
                             f"{name}({end.end}) = applied moment . e_{cond.component}")


def _principal_psi(scene: Scene, psi_ref: float) -> float:
    """State psi of the principal axes for the section reference angle psi_ref (rad)."""
    angles = [seg.principal_axis_angle for seg in scene.segments if not seg.isotropic]
    return psi_ref + (angles[0] if angles else 0.0)


def boundary_conditions(scene: Scene, module, shape: ModelShape) -> list[BoundaryCondition]:
    """The N boundary conditions of the scene for ``module`` (seed II.15).

    Raises
    ------
    ValueError
        When the count differs from N (load_scene has already checked it for the
        model shape, so this means the module does not match that shape).
    """
    specs = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    out = []
    for c in specs:
        if c.kind == "position":
            out.append(fix_state(module, c.end.end, c.component, c.end.position["xyz".index(c.component)]))
        elif c.kind == "force":
            out.append(_force_condition(scene, module, c))
        elif c.kind == "tangent":
            out.append(fix_state(module, c.end.end, c.component, getattr(c.end, c.component)))
        elif c.kind in ("bending", "torque"):
            out.append(_moment_condition(scene, module, shape, c))
        elif c.kind == "twist":
            out.append(fix_state(module, c.end.end, "psi", _principal_psi(scene, c.end.psi)))
        elif c.kind == "arc":
            out.append(fix_state(module, "a", "s_star", 0.0))
        else:
            raise ValueError(f"{scene.path}: ends: {c.label} ({c.kind}) cannot be a boundary condition")
    if len(out) != len(module.STATES):
        raise ValueError(f"{scene.path}: ends: {len(out)} conditions for the {len(module.STATES)} states of "
                         f"{module.NAME} (model shape {shape.label} expects {shape.n_states})")
    return out


# ----------------------------------------------------------------------------
# 3. the initial guess
# ----------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class CentrelineEstimate:
    """A first shape of the centreline, on a fine grid of s (all arrays (G,)).

    Attributes
    ----------
    s, x, y, z, T : ndarray
        Unstretched arc length (m), position (m), effective tension (N).
    method : str
        ``"catenary"``, ``"touchdown catenary"``, ``"piecewise catenary"``,
        ``"straight line"`` (and ``" + bow"``).
    note : str
        Why this method.
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    T: np.ndarray
    method: str
    note: str


def guess_grid(scene: Scene, points: int = GUESS_POINTS) -> np.ndarray:
    """Fine grid of s on [0, L] containing every segment join (m)."""
    L = scene.length
    joins = [seg.s1 for seg in scene.segments[:-1]]
    return np.unique(np.concatenate([np.linspace(0.0, L, points), joins]))


def _segment_index(scene: Scene, s: np.ndarray) -> np.ndarray:
    """Index of the segment of each s (the left one at a join)."""
    ends = np.array([seg.s1 for seg in scene.segments])
    return np.minimum(np.searchsorted(ends, s, side="left"), len(scene.segments) - 1)


def _along(scene: Scene, s: np.ndarray, fn: Callable[[SegmentSpec, np.ndarray], np.ndarray]) -> np.ndarray:
    """fn(segment, fraction) evaluated segment by segment at the points s."""
    out = np.empty_like(s, dtype=float)
    k = _segment_index(scene, s)
    for i, seg in enumerate(scene.segments):
        mask = k == i
        if mask.any():
            out[mask] = fn(seg, (s[mask] - seg.s0) / seg.length)
    return out


def _cumulative(values: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Cumulative trapezoidal integral from s[0], same shape as s."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (values[1:] + values[:-1]) * np.diff(s))])


def _top_point_estimate(scene: Scene) -> tuple[np.ndarray, str]:
    """The top end's position, with free components filled in so that the chord is about L (m)."""
    L = scene.length
    pos = [scene.top.position[i] for i in range(3)]
    free = [i for i in range(3) if pos[i] is None]
    if not free:
        return np.array(pos, dtype=float), "top position fixed"
    if len(free) == 3:
        bottom = scene.bottom
        if bottom.orientation == "clamped" and bottom.phi is not None:
            th = bottom.theta or 0.0
            t = np.array([math.cos(th) * math.cos(bottom.phi), math.cos(th) * math.sin(bottom.phi), -math.sin(th)])
            return L * t, "top free: straight along the clamped bottom tangent"
        return np.array([0.0, L, 0.0]), "top free: straight up"
    fixed_sq = sum(pos[i] ** 2 for i in range(3) if pos[i] is not None)
    remaining = math.sqrt(max(L ** 2 - fixed_sq, 0.0))
    main = 1 if 1 in free else free[0]
    for i in free:
        pos[i] = remaining if i == main else 0.0
    return np.array(pos, dtype=float), f"top {'xyz'[main]} free: the chord takes the length"


def _tension_along_line(scene: Scene, s: np.ndarray, t: np.ndarray, chord: float) -> tuple[np.ndarray, str]:
    """T(s) on a straight line of unit tangent t: dT/ds = W t_y (II.121 without curvature)."""
    W = _along(scene, s, lambda seg, f: effective_weight(scene, seg, f, submerged=scene.environment.in_water))
    climb = _cumulative(W * t[1], s)  # T(s) - T(0)
    top, bottom = scene.top, scene.bottom
    if any(p is None for p in top.position):
        T_top = float(np.dot(top.force, t))
        if top.force_on == "wall":
            seg = scene.segments[-1]
            T_top += float(pressure_offset(scene, seg, 1.0, chord * t[1]))
        return T_top - climb[-1] + climb, "top force"
    if any(p is None for p in bottom.position):
        T_bottom = -float(np.dot(bottom.force, t))
        return T_bottom + climb, "bottom force"
    EA = _along(scene, s, lambda seg, f: seg.EA.at(f))
    mid = np.interp(0.5 * scene.length, s, climb)
    T_mid = float(np.mean(EA)) * max(chord / scene.length - 1.0, 0.0)
    return T_mid + climb - mid, "stretch of the chord"


def _straight(scene: Scene, s: np.ndarray, why: str) -> CentrelineEstimate:
    top, how = _top_point_estimate(scene)
    chord = float(np.linalg.norm(top))
    t = top / chord if chord > 0 else np.array([0.0, 1.0, 0.0])
    r = np.outer(s / scene.length, top)
    T, t_how = _tension_along_line(scene, s, t, chord)
    return CentrelineEstimate(s, r[:, 0], r[:, 1], r[:, 2], T, "straight line",
                              f"{why}; {how}; tension from the {t_how}")


def _piecewise_catenary(scene: Scene, s: np.ndarray, w: np.ndarray, EA: np.ndarray, span: float, rise: float,
                        grounded: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(x, y, T) of a cable with weight w(s) (N/m, any sign) between (0, 0) and (span, rise).

    V(s) = V_A + int_0^s w: the vertical force; T = sqrt(H^2 + V^2); the
    tangent makes atan2(V, H) with the horizontal; positions integrate
    (1 + T/EA) times it.  With ``grounded`` the part before V first reaches 0
    lies on the seabed (y = 0, tension H).  (H, V_A) from scipy least squares;
    None when it does not converge.
    """
    from scipy import optimize

    W = _cumulative(w, s)
    L = s[-1]
    scale = max(float(np.mean(np.abs(w))) * L, 1.0)

    def shape(params):
        H = math.exp(params[0]) * scale
        V = params[1] * scale + W
        if grounded:
            first = np.argmax(V >= 0.0) if (V >= 0.0).any() else len(V) - 1
            V = np.where(np.arange(len(V)) < first, 0.0, V)
        T = np.hypot(H, V)
        stretch = 1.0 + T / EA
        x = _cumulative(stretch * H / T, s)
        y = _cumulative(stretch * V / T, s)
        return x, y, T

    def miss(params):
        x, y, _ = shape(params)
        return [(x[-1] - span) / L, (y[-1] - rise) / L]

    best = None
    for log_h in (0.0, -2.0, 2.0):  # a few starts: H from 0.1 to 10 times the total weight
        # V_A of a uniform cable with this H whose chord has the ends' slope: the
        # vertical force is then symmetric about mid-length (any sign of w).
        v0 = (-0.5 * W[-1] + math.exp(log_h) * scale * rise / span) / scale
        try:
            with np.errstate(all="ignore"):
                sol = optimize.least_squares(miss, [log_h, v0], method="lm", xtol=1e-14, ftol=1e-14)
        except ValueError:  # the residual overflowed at this start (a huge H): try the next one
            continue
        if not np.isfinite(sol.cost):
            continue
        if best is None or sol.cost < best.cost:
            best = sol
        if math.sqrt(2.0 * best.cost) < CATENARY_RTOL:
            break
    if best is None or math.sqrt(2.0 * best.cost) > CATENARY_RTOL:
        return None
    return shape(best.x)


def _catenary(scene: Scene, s: np.ndarray, top: np.ndarray) -> CentrelineEstimate | None:
    """The cable through both (fixed) ends in their vertical plane, or None when there is none."""
    from . import catenary

    span = math.hypot(top[0], top[2])
    rise = float(top[1])
    azimuth = math.atan2(top[2], top[0])
    env = scene.environment
    grounded = env.seabed_stiffness is not None and env.bottom_height_above_seabed == 0.0
    weights = [effective_weight(scene, seg, 0.5, submerged=env.in_water) for seg in scene.segments]
    uniform = all(not seg.varies for seg in scene.segments) and max(weights) == min(weights)
    EA = _along(scene, s, lambda seg, f: seg.EA.at(f))
    x = y = T = None
    method = ""
    if uniform and weights[0] > 0:
        solve = catenary.solve_touchdown if (grounded and rise > 0) else catenary.solve_suspended
        try:
            solution = solve(scene.length, weights[0], float(np.mean(EA)), span, rise)
        except (ValueError, RuntimeError):  # slack, taut or lifting off: the piecewise cable decides
            solution = None
        if solution is not None:
            prof = solution.profile(np.clip(s, 0.0, scene.length))
            x, y, T = prof.x, prof.y, prof.T
            method = "touchdown catenary" if solution.touches_down else "catenary"
    if x is None:
        w = _along(scene, s, lambda seg, f: effective_weight(scene, seg, f, submerged=env.in_water))
        shape = _piecewise_catenary(scene, s, w, EA, span, rise, grounded)
        if shape is None:
            return None
        x, y, T = shape
        method = "piecewise catenary"
    return CentrelineEstimate(s, x * math.cos(azimuth), y, x * math.sin(azimuth), T, method,
                              f"both ends fixed, chord {math.hypot(span, rise):.6g} m < L = {scene.length:g} m")


def _bow(est: CentrelineEstimate, amplitude: float) -> CentrelineEstimate:
    """Add amplitude * sin(pi s / L) along the in-plane normal to the chord (m)."""
    chord = np.array([est.x[-1] - est.x[0], est.y[-1] - est.y[0], est.z[-1] - est.z[0]])
    length = np.linalg.norm(chord)
    t = chord / length if length > 0 else np.array([0.0, 1.0, 0.0])
    horizontal = np.array([t[0], 0.0, t[2]])
    if np.linalg.norm(horizontal) < 1e-12:
        normal = np.array([1.0, 0.0, 0.0])  # a vertical chord bows towards +x
    else:
        up = np.array([0.0, 1.0, 0.0])
        normal = up - np.dot(up, t) * t
        normal /= np.linalg.norm(normal)
    bump = amplitude * np.sin(math.pi * est.s / est.s[-1])
    return dataclasses.replace(est, x=est.x + bump * normal[0], y=est.y + bump * normal[1],
                               z=est.z + bump * normal[2], method=est.method + " + bow",
                               note=est.note + f"; bowed by {amplitude:g} m")


def settle_on_seabed(scene: Scene, est: CentrelineEstimate) -> CentrelineEstimate:
    """Sink the parts of the estimate that rest on the seabed by their static penetration W/k.

    A cable estimate lies exactly at y = y_seabed, where the contact force
    k (y_seabed - y) and its derivative vanish (II.1 with the seabed load): the
    Jacobian would not see the soil and Newton's first step would drop the
    grounded part.  Between y_seabed and y_seabed + W/k the shift blends
    linearly to zero, so the shape stays continuous.
    """
    env = scene.environment
    if env.seabed_stiffness is None:
        return est
    W = _along(scene, est.s, lambda seg, f: effective_weight(scene, seg, f))
    depth = np.maximum(W, 0.0) / env.seabed_stiffness
    height = est.y - env.y_seabed
    blend = np.where(height < depth, env.y_seabed - depth + 2.0 * np.maximum(height, 0.0), est.y)
    y = np.where(height < depth, np.minimum(blend, est.y), est.y)
    y[0], y[-1] = est.y[0], est.y[-1]  # the ends keep their prescribed elevations
    return dataclasses.replace(est, y=y, note=est.note + "; grounded part sunk by W/k")


@functools.lru_cache(maxsize=8)
def centreline_estimate(scene: Scene) -> CentrelineEstimate:
    """A first shape of the riser: catenary when it sags between fixed ends, else a straight line.

    Cached per scene (scenes are frozen): the variant choice and the guess both
    ask for it.  Callers must not modify the arrays.
    """
    s = guess_grid(scene)
    choice = scene.solver.initial_guess
    top, _ = _top_point_estimate(scene)
    both_fixed = all(p is not None for p in scene.top.position) and all(p is not None for p in scene.bottom.position)
    chord = float(np.linalg.norm(top))
    est = None
    if choice == "straight":
        est = _straight(scene, s, "solver.initial_guess = \"straight\"")
    elif choice == "catenary" and not (both_fixed and chord < scene.length):
        raise ValueError(f"{scene.path}: solver.initial_guess: \"catenary\" needs both ends fixed and a chord "
                         f"shorter than L = {scene.length:g} m (chord {chord:.6g} m); use \"auto\" or \"straight\"")
    elif not both_fixed:
        est = _straight(scene, s, "an end position is free")
    elif chord >= (1.0 - TAUT_FRACTION) * scene.length:
        est = _straight(scene, s, f"taut: chord {chord:.6g} m >= (1 - {TAUT_FRACTION:g}) L")
    elif math.hypot(top[0], top[2]) < TAUT_FRACTION * scene.length:
        est = _straight(scene, s, "the ends are above one another (no catenary plane)")
    else:
        est = _catenary(scene, s, top)
        if est is None and choice == "catenary":
            raise ValueError(f"{scene.path}: solver.initial_guess: no catenary through the ends converged; "
                             f"use \"auto\" or \"straight\"")
        if est is None:
            est = _straight(scene, s, "no catenary through the ends converged")
    if scene.solver.guess_bow:
        est = _bow(est, scene.solver.guess_bow)
    return est


def rotation_arrays(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """[C, dC/dphi, dC/dtheta, dC/dpsi] at M angle triples, shape (4, 3, 3, M)."""
    M = len(phi)
    out = np.empty((4, 3, 3, M))
    for k, fn in enumerate(_rotation_functions()):
        rows = fn(phi, theta, psi)
        for i in range(3):
            for j in range(3):
                out[k, i, j] = np.broadcast_to(np.asarray(rows[i][j], dtype=float), (M,))
    return out


def omega_from_angles(phi, theta, psi, phi_s, theta_s, psi_s) -> np.ndarray:
    """Omega = [Omega^zeta, Omega^xi, Omega^eta] (rad/m), shape (3, M), from the angles and their s-rates.

    The definition of :mod:`derivation.rotation` (step 2): with C_s = C_phi phi_s
    + C_theta theta_s + C_psi psi_s, the skew matrix C_s C^T holds Omega^zeta =
    (C_s C^T)_23, Omega^xi = -(C_s C^T)_13, Omega^eta = (C_s C^T)_12 (II.18-II.20).
    """
    C, C_phi, C_theta, C_psi = rotation_arrays(phi, theta, psi)
    C_s = C_phi * phi_s + C_theta * theta_s + C_psi * psi_s
    skew = np.einsum("ikm,jkm->ijm", C_s, C)
    return np.stack([skew[1, 2], -skew[0, 2], skew[0, 1]])


def _angles_from_positions(est: CentrelineEstimate) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi, theta) from the tangent zeta = (cos th cos phi, cos th sin phi, -sin th) (II.15.1-3), and |r_s|."""
    r = np.stack([est.x, est.y, est.z])
    d = np.gradient(r, est.s, axis=1)
    stretch = np.linalg.norm(d, axis=0)
    t = d / stretch
    theta = -np.arcsin(np.clip(t[2], -1.0, 1.0))
    phi = np.unwrap(np.arctan2(t[1], t[0]))
    return phi, theta, stretch


def _psi_guess(scene: Scene, s: np.ndarray) -> np.ndarray:
    """psi: linear between the fixed ends' values, constant from a single fixed end, else 0."""
    fixed = {e.which: _principal_psi(scene, e.psi) for e in scene.ends if e.torsion == "fixed"}
    if len(fixed) == 2:
        return fixed["bottom"] + (fixed["top"] - fixed["bottom"]) * s / s[-1]
    return np.full_like(s, next(iter(fixed.values())) if fixed else 0.0)


def _problem_params(problem: StaticProblem, scene: Scene, s: np.ndarray) -> dict[str, np.ndarray]:
    """Every parameter as an (M,) array at the points s, from the problem's segments (the left one at a join)."""
    ends = np.array([seg.s1 for seg in problem.segments])
    k = np.minimum(np.searchsorted(ends, s, side="left"), len(problem.segments) - 1)
    out: dict[str, np.ndarray] = {name: np.empty_like(s) for name in problem.module.PARAMS}
    for i, seg in enumerate(problem.segments):
        mask = k == i
        if not mask.any():
            continue
        values = seg.evaluate(s[mask])
        for name in problem.module.PARAMS:
            out[name][mask] = values[name]
    return out


def _body_components(w: np.ndarray, idx: "_Indices", vector: Sequence[float], i: int) -> np.ndarray:
    """[zeta, xi, eta] components of an inertial vector at point i of w (rows of C, II.14)."""
    C = rotation_and_partials(*(float(w[idx[n], i]) if idx[n] is not None else 0.0
                                for n in ("phi", "theta", "psi")))[0]
    return C @ np.asarray(vector, dtype=float)


def _integrate_rows(module, s, w, params, rows: Sequence[str], reference: dict[str, tuple[int, float]]) -> None:
    """Set each row's state to the integral of its own right-hand side on the fixed shape w.

    ``reference[row] = (i, value)``: the state's value at point i; the integral
    runs from there.  Used for straight guesses, where curvature is zero and the
    force and moment balances alone give the magnitudes of Q and Omega.
    """
    idx = _Indices(module)
    f = module.rhs(s, w, params)
    for row in rows:
        r = idx[row]
        if r is None:
            continue
        integral = _cumulative(f[r], s)
        i, value = reference.get(row, (len(s) // 2, 0.0))
        w[r] = value + integral - integral[i]


def _is_beam_like(scene: Scene, T: np.ndarray) -> bool:
    """Whether bending, not tension, carries the lateral loads: max|T| L^2 / min EI < BEAM_LIKE.

    For a tension-dominated riser the moment balance integrated along a straight
    line (ignoring the T Omega term that balances the loads) would give
    curvatures far too large; there a straight line with zero curvature is the
    better start.
    """
    EI = min(min(seg.EI_eta.low, seg.EI_xi.low) for seg in scene.segments)
    return float(np.max(np.abs(T))) * scene.length ** 2 < BEAM_LIKE * EI


def _straight_forces_and_moments(scene: Scene, problem: StaticProblem, s, w, params) -> bool:
    """T, Q from the force rows and Omega from the moment rows along a straight guess.

    Reference values: at a free end the applied force (top: F(L) = F_applied;
    bottom: F(0) = -F_applied, in body components) and, at an end whose bending
    moment or torque is prescribed, Omega = applied moment / rigidity; where no
    end gives one, the state is zero at mid-length.  Without this, a straight
    guess of a beam has Q = Omega = 0 and the solver's state scales collapse to
    their floors.  For a tension-dominated riser (:func:`_is_beam_like` false)
    only T and the twist Omega^zeta are integrated; Q and the bending curvature
    stay zero.
    """
    module = problem.module
    idx = _Indices(module)
    last = len(s) - 1
    ref: dict[str, tuple[int, float]] = {}
    force_end = next((e for e in (scene.top, scene.bottom) if any(p is None for p in e.position)), None)
    if force_end is not None:
        i = last if force_end.which == "top" else 0
        body = _body_components(w, idx, force_end.force, i) * (1.0 if force_end.which == "top" else -1.0)
        if force_end.force_on == "wall":
            seg, f = _end_values(scene, force_end.which)
            body[0] += float(pressure_offset(scene, seg, f, w[idx["y"], i]))
        for row, value in zip(("T", "Q_xi", "Q_eta"), body):
            ref[row] = (i, float(value))
    else:
        ref["T"] = (len(s) // 2, float(np.interp(0.5 * s[-1], s, w[idx["T"]])))
    beam = _is_beam_like(scene, w[idx["T"]])
    _integrate_rows(module, s, w, params, ("T", "Q_xi", "Q_eta") if beam else ("T",), ref)
    mref: dict[str, tuple[int, float]] = {}
    for end in (scene.top, scene.bottom):
        i = last if end.which == "top" else 0
        sign = 1.0 if end.which == "top" else -1.0
        seg, f = _end_values(scene, end.which)
        body = sign * _body_components(w, idx, end.moment, i)
        if end.orientation == "pinned":
            for row, k, EI in (("Omega_xi", 1, seg.EI_xi), ("Omega_eta", 2, _in_plane_rigidity(seg, model_shape(scene)))):
                mref.setdefault(row, (i, float(body[k] / EI.at(f))))
        if end.torsion == "free":
            mref.setdefault("Omega_zeta", (i, float(body[0] / seg.GI_p.at(f))))
    rows = ("Omega_zeta", "Omega_xi", "Omega_eta") if beam else ("Omega_zeta",)
    _integrate_rows(module, s, w, params, rows, mref)
    return beam


def _straight_kinematics(scene: Scene, problem: StaticProblem, s, w, params, beam: bool) -> None:
    """Angles from the Euler-rate rows (II.48-II.50) and, with a free top, positions from II.25-II.27.

    Each angle is integrated from an end that prescribes it (a clamped end for
    phi, theta; a torsion-fixed end for psi), so that a torque's twist shows in
    psi; the positions only when the top is entirely free (integrating from
    the bottom would otherwise miss a fixed top).
    """
    last = len(s) - 1
    ref: dict[str, tuple[int, float]] = {}
    idx = _Indices(problem.module)
    for end in (scene.bottom, scene.top):
        i = 0 if end.which == "bottom" else last
        if end.orientation == "clamped" and beam:
            for a in ("phi", "theta"):
                if idx[a] is not None:
                    ref.setdefault(a, (i, float(w[idx[a], i])))
        if end.torsion == "fixed" and idx["psi"] is not None:
            ref.setdefault("psi", (i, float(w[idx["psi"], i])))
    _integrate_rows(problem.module, s, w, params, tuple(ref), ref)
    if beam and all(p is None for p in scene.top.position):
        origin = {c: (0, float(w[idx[c], 0])) for c in "xyz" if idx[c] is not None}
        _integrate_rows(problem.module, s, w, params, tuple(origin), origin)


def _shear_from_moment_rows(module, s: np.ndarray, w: np.ndarray, p: Mapping, target: dict) -> None:
    """Set Q^xi, Q^eta in w so that the moment rows give the guess's dOmega/ds (rows are affine in Q)."""
    idx = _Indices(module)
    q_names = [n for n in ("Q_xi", "Q_eta") if idx[n] is not None]
    rows = [n for n in ("Omega_eta", "Omega_xi") if idx[n] is not None][: len(q_names)]
    if not q_names:
        return
    for n in q_names:
        w[idx[n]] = 0.0
    f0 = module.rhs(s, w, p)
    cols = []
    for n in q_names:
        probe = w.copy()
        probe[idx[n]] = 1.0
        cols.append(module.rhs(s, probe, p) - f0)
    A = np.stack([[c[idx[r]] for c in cols] for r in rows])          # (R, Q, M)
    b = np.stack([target[r] - f0[idx[r]] for r in rows])            # (R, M)
    q = np.linalg.solve(np.moveaxis(A, -1, 0), np.moveaxis(b, -1, 0)[..., None])[..., 0]
    for j, n in enumerate(q_names):
        w[idx[n]] = q[:, j]


def state_guess(scene: Scene, problem: StaticProblem, est: CentrelineEstimate) -> tuple[np.ndarray, np.ndarray]:
    """(s (G,), w (N, G)): every state of the module on the estimate's grid.

    Angles from the tangent, psi between the fixed ends, s* from int (1 + T/EA)
    (II.116).  On a curved estimate Omega comes from the angles' derivatives
    (II.18-II.20) and Q from the module's own moment rows; on a straight line
    (zero curvature) T and Q come from integrating the force rows and Omega the
    moment rows from the ends' applied loads (:func:`_straight_forces_and_moments`).
    """
    module = problem.module
    idx = _Indices(module)
    s = est.s
    phi, theta, stretch = _angles_from_positions(est)
    psi = _psi_guess(scene, s)
    w = np.zeros((idx.n, len(s)))
    EA = _along(scene, s, lambda seg, f: seg.EA.at(f))
    known = {"T": est.T, "phi": phi, "theta": theta, "psi": psi, "x": est.x, "y": est.y, "z": est.z,
             "s_star": _cumulative(1.0 + est.T / EA, s)}
    for name, values in known.items():
        if idx[name] is not None:
            w[idx[name]] = values
    if idx["Omega_eta"] is None:
        return s, w  # the cable: no curvature or shear states
    rates = [np.gradient(a, s) for a in (phi, theta, psi)]
    omega = omega_from_angles(phi, theta, psi, *rates)
    for j, name in enumerate(("Omega_zeta", "Omega_xi", "Omega_eta")):
        if idx[name] is not None:
            w[idx[name]] = omega[j]
    params = _problem_params(problem, scene, s)
    with np.errstate(all="ignore"):
        if est.method == "straight line":
            beam = _straight_forces_and_moments(scene, problem, s, w, params)
            _straight_kinematics(scene, problem, s, w, params, beam)
            if idx["s_star"] is not None:
                w[idx["s_star"]] = _cumulative(1.0 + w[idx["T"]] / EA, s)
        else:
            target = {n: np.gradient(w[idx[n]], s) for n in ("Omega_xi", "Omega_eta") if idx[n] is not None}
            _shear_from_moment_rows(module, s, w, params, target)
    w[~np.isfinite(w)] = 0.0
    return s, w


# ----------------------------------------------------------------------------
# 4. the problem
# ----------------------------------------------------------------------------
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


def _segments(scene: Scene, module, shape: ModelShape, y_of_s, s_surface: float | None) -> list[Segment]:
    out = []
    for piece in surface_pieces(scene, s_surface):
        name = piece.spec.name if piece.side == "both" else f"{piece.spec.name} ({piece.side} the surface)"
        out.append(Segment(piece.s0, piece.s1, segment_params(scene, piece.spec, module, shape, y_of_s, piece.side),
                           name))
    return out


def _y_interpolant(s_nodes: np.ndarray, y_nodes: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """y(s) of a known shape for the shape-dependent loads: a C2 cubic spline through the nodes.

    Why not linear interpolation: the current U(y(s)) then has a kink at every
    node, a load the collocation sees as non-smooth everywhere; its error
    estimates stall and the mesh grows (measured: the lazy wave in a current,
    tol 1e-6, 1706 nodes and 1.6 s with np.interp).
    """
    from scipy.interpolate import CubicSpline
    s_nodes, y_nodes = np.asarray(s_nodes, dtype=float).copy(), np.asarray(y_nodes, dtype=float).copy()
    spline = CubicSpline(s_nodes, y_nodes)
    return lambda s: spline(np.asarray(s, dtype=float))


def _splits_at_surface(scene: Scene, features: Features) -> bool:
    """Whether the sea surface is a discontinuity of this model (strip loads in water, law C.21)."""
    return scene.environment.in_water and "strip" in features.loads and features.tension_strain == "C.21"


def build_problem(scene: Scene, features: Features | None = None, module=None) -> SceneProblem:
    """The StaticProblem of a scene, with its initial guess.

    Parameters
    ----------
    scene : Scene
    features : Features, optional
        Default :func:`~solvers.variant_choice.choose_features`.
    module : module, optional
        Default :func:`~solvers.variant_choice.variant_module` of the features.

    Returns
    -------
    SceneProblem
    """
    reasons: list[str] = []
    if features is None:
        features, reasons = choose_features(scene)
    module = module if module is not None else variant_module(features)
    shape = model_shape(scene)
    est = centreline_estimate(scene)
    if "seabed" in features.loads:
        est = settle_on_seabed(scene, est)
    current = scene.environment.current
    from_shape = "strip" in features.loads and current is not None and not current.is_zero
    split = _splits_at_surface(scene, features)
    bcs = boundary_conditions(scene, module, shape)
    s_surface = surface_crossing(scene, est.s, est.y) if split else None
    y_of_s = _y_interpolant(est.s, est.y) if from_shape else None
    problem = StaticProblem(module=module, segments=_segments(scene, module, shape, y_of_s, s_surface), bcs=bcs)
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
    y = np.asarray(sol(s))[_Indices(sp.module)["y"]]
    y_of_s = _y_interpolant(s, y) if sp.current_from_shape else None
    s_surface = surface_crossing(sp.scene, s, y) if sp.surface_split else None
    if not sp.current_from_shape and s_surface is None and sp.s_surface is None:
        return sp  # stays below (or above) the surface: nothing depends on the shape
    segments = _segments(sp.scene, sp.module, sp.shape, y_of_s, s_surface)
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


# ----------------------------------------------------------------------------
# 5. solving
# ----------------------------------------------------------------------------
@dataclasses.dataclass
class SceneSolution:
    """A solved (or failed) scene: the setup, the solver result, profiles and the summary."""

    setup: SceneProblem
    result: Any
    refreshes: int
    profiles: dict | None
    summary: dict


def solve_scene(scene: Scene, tol: float | None = None, progress: Callable[[str, dict], None] | None = None,
                setup: SceneProblem | None = None) -> SceneSolution:
    """Build and solve a scene (statics), refreshing the shape-dependent parameters from the solution.

    Parameters
    ----------
    scene : Scene
    tol : float, optional
        Collocation tolerance; default ``scene.solver.tol``.
    progress : callable (stage, info), optional
        Passed to :func:`solvers.collocation.solve_static`; also called with
        ``"setup"`` (variant, guess) and ``"refresh"`` (count and changes).
    setup : SceneProblem, optional
        A prebuilt problem (default :func:`build_problem`).

    Returns
    -------
    SceneSolution
        ``result.success`` tells whether it solved; the summary says how.
    """
    from .collocation import solve_static

    import time

    started = time.perf_counter()
    report = progress or (lambda stage, info: None)
    sp = setup or build_problem(scene)
    report("setup", {"variant": sp.variant, "guess": sp.estimate.method, "n_states": len(sp.module.STATES)})
    tol = scene.solver.tol if tol is None else tol
    opts = dict(tol=tol, order=scene.solver.order, max_nodes=scene.solver.max_nodes, progress=progress)
    newton_total = 0

    def counted(result):
        nonlocal newton_total
        newton_total += int(result.niter)
        return result

    result = counted(solve_static(sp.problem, sp.guess_function(), **opts))
    continuation: list[float] = []
    seabed_continuation: list[float] = []
    if result.status in CONTINUATION_STATUSES and _rigidity_names(sp.module):
        report("continuation", {"reason": result.message})
        found, continuation, steps_newton = continue_in_stiffness(sp, opts, report)
        newton_total += steps_newton
        if found is not None:
            result = found
    if result.status in CONTINUATION_STATUSES and _has_seabed(sp.problem):
        report("continuation", {"reason": result.message, "parameter": "k_seabed"})
        found, seabed_continuation, steps_newton = continue_in_seabed(sp, opts, report)
        newton_total += steps_newton
        if found is not None:
            result = found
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
        result = counted(solve_static(sp.problem, guess, initial_mesh=result.mesh, **opts))
    prof = profiles(sp, result.sol, scene.solver.output.points)
    out = summary(sp, result, prof, refreshes)
    out["stiffness_continuation"] = [float(v) for v in continuation]
    out["seabed_continuation"] = [float(v) for v in seabed_continuation]
    # Over every solve (refreshes, continuation steps), not only the last one.
    out["newton_iterations"] = newton_total
    out["wall_time_s"] = time.perf_counter() - started
    return SceneSolution(setup=sp, result=result, refreshes=refreshes, profiles=prof, summary=out)


#: Solver outcomes after which a continuation in bending stiffness is tried:
#: Newton failed (1), a singular Jacobian (3), the Euler-angle singularity (4).
#: A mesh limit (2) is a resolution problem that a homotopy would not fix.
CONTINUATION_STATUSES = (1, 3, 4)
#: The homotopy starts where the bending length sqrt(lambda EI / T) is this
#: fraction of L: there the cable-like initial guess is close to the solution
#: except in thin end layers that Newton resolves.
CONTINUATION_BENDING_LENGTH = 0.01
#: Factor on lambda per step (shrunk by sqrt after a failed step), the smallest
#: factor before giving up, and the smallest lambda tried.
CONTINUATION_FACTOR = 4.0
CONTINUATION_MIN_FACTOR = 1.05
CONTINUATION_MIN_LAMBDA = 1e-10
#: Intermediate steps are solved to this tolerance (the path only needs to be followed).
CONTINUATION_TOL = 1e-4

_RIGIDITY_PARAMS = ("EI_xi", "EI_eta", "GI_p", "EI_xi_s", "EI_eta_s", "GI_p_s")


def _rigidity_names(module) -> tuple[str, ...]:
    return tuple(n for n in _RIGIDITY_PARAMS if n in module.PARAMS)


def _scaled_value(value, factor: float):
    if callable(value):
        return lambda s, v=value: factor * np.asarray(v(s), dtype=float)
    return factor * float(value)


def scaled_params_problem(problem: StaticProblem, names: Sequence[str], lam: float) -> StaticProblem:
    """The problem with the segment parameters ``names`` (present ones) multiplied by ``lam``."""
    segments = [dataclasses.replace(seg, params={**seg.params, **{n: _scaled_value(seg.params[n], lam)
                                                                  for n in names if n in seg.params}})
                for seg in problem.segments]
    return dataclasses.replace(problem, segments=segments)


def scaled_rigidity_problem(problem: StaticProblem, lam: float) -> StaticProblem:
    """The problem with EI_xi, EI_eta, GI_p (and their slopes) multiplied by ``lam``."""
    return scaled_params_problem(problem, _rigidity_names(problem.module), lam)


def _start_lambda(sp: SceneProblem) -> float:
    """lambda at which the bending length sqrt(lambda EI / |T|) is CONTINUATION_BENDING_LENGTH * L."""
    s, w = sp.guess
    T = float(np.max(np.abs(w[_Indices(sp.module)["T"]])))
    EI = max(max(seg.EI_xi.start, seg.EI_xi.end) for seg in sp.scene.segments)
    if T <= 0 or EI <= 0:
        return 1.0
    return float(np.clip((CONTINUATION_BENDING_LENGTH * sp.scene.length) ** 2 * T / EI, CONTINUATION_MIN_LAMBDA, 1.0))


def _homotopy(sp: SceneProblem, opts: dict, report, names: Sequence[str], lam: float,
              label: str) -> tuple[Any, list[float], int]:
    """Natural-parameter continuation in a factor lambda on the parameters ``names``, up to 1.

    Each step starts from the last solution (the first from the scene's estimate
    with Q and Omega of *that* problem) and is solved to CONTINUATION_TOL; a
    failed step is retried with the square root of the factor, a failed first
    step from a lambda CONTINUATION_FACTOR^2 smaller.

    Returns
    -------
    (result or None, lambdas solved, Newton iterations)
        The result at lambda = 1 (None when the path could not be followed).
    """
    from .collocation import solve_static

    if lam >= 1.0:
        return None, [], 0
    done: list[float] = []
    newton = 0
    factor = CONTINUATION_FACTOR
    last = None
    current = None
    while True:
        step_opts = dict(opts, tol=opts["tol"] if lam >= 1.0 else max(opts["tol"], CONTINUATION_TOL))
        problem = scaled_params_problem(sp.problem, names, lam)
        start = current if current is not None else state_guess(sp.scene, problem, sp.estimate)
        result = solve_static(problem, start, **step_opts)
        newton += int(result.niter)
        report("continuation", {"lambda": lam, "status": result.status, "parameter": label})
        if result.success:
            done.append(lam)
            if lam >= 1.0:
                return result, done, newton
            last, current = lam, result
            lam = min(1.0, lam * factor)
            continue
        if last is None:  # not even the first step: start further from the target
            lam /= CONTINUATION_FACTOR ** 2
            if lam < CONTINUATION_MIN_LAMBDA:
                return None, done, newton
            continue
        factor = math.sqrt(factor)
        if factor < CONTINUATION_MIN_FACTOR:
            return None, done, newton
        lam = min(1.0, last * factor)


def continue_in_stiffness(sp: SceneProblem, opts: dict, report) -> tuple[Any, list[float], int]:
    """Follow the rigidities from lambda EI (a nearly cable-like riser) up to EI.

    Why: a catenary or straight guess is close to the solution of a riser whose
    bending length is short; a stiff riser clamped at an angle the guess does
    not have sends Newton far off (into the Euler-angle singularity).  See
    :func:`_homotopy`; it starts where the bending length is
    CONTINUATION_BENDING_LENGTH of the riser's length.
    """
    return _homotopy(sp, opts, report, _rigidity_names(sp.module), _start_lambda(sp), "EI")


#: The seabed homotopy starts from this fraction of the contact stiffness.
SEABED_START = 1e-3


def _has_seabed(problem: StaticProblem) -> bool:
    """Whether some segment has seabed contact (a stiffness that is a function of s counts as contact)."""
    if "k_seabed" not in problem.module.PARAMS:
        return False
    stiffness = [seg.params.get("k_seabed", 0.0) for seg in problem.segments]
    return any(callable(k) or np.any(np.asarray(k) != 0) for k in stiffness)


def continue_in_seabed(sp: SceneProblem, opts: dict, report) -> tuple[Any, list[float], int]:
    """Follow the seabed contact stiffness from SEABED_START k up to k.

    Why: the contact force k (y_b - y) switches on at the touchdown; with a stiff
    seabed (measured on the steel catenary: k >= 3e7 N/m^2, a penetration below
    0.1 mm) Newton from the catenary guess jumps the touchdown across the grid
    and the line search fails, while on a soft seabed the contact zone is wide
    and Newton converges; each stiffer step then moves the touchdown a little.
    """
    return _homotopy(sp, opts, report, ("k_seabed",), SEABED_START, "k_seabed")


# ----------------------------------------------------------------------------
# 6. profiles and summary
# ----------------------------------------------------------------------------
PROFILE_UNITS = {
    "s": "m", "s_star": "m", "x": "m", "y": "m", "z": "m", "T": "N", "P": "N",
    "phi_deg": "deg", "theta_deg": "deg", "psi_deg": "deg", "curvature": "rad/m",
    "bending_moment": "N*m", "torque": "N*m", "shear": "N", "penetration": "m", "current": "m/s",
}


def profile_points(scene: Scene, points: int) -> np.ndarray:
    """Output points: ``points`` equally spaced in s, with the segment joins (m)."""
    return guess_grid(scene, points)


def profiles(sp: SceneProblem, sol, points: int) -> dict[str, np.ndarray]:
    """Engineering profiles along s from a solution callable s (M,) -> (N, M).

    Returns
    -------
    dict
        name -> (M,) array, units in :data:`PROFILE_UNITS`: effective tension T
        and wall tension P (II.91.2), angles (deg), curvature |zeta_s| (rad/m),
        bending moment |M^xi xi + M^eta eta| (N*m), torque GI_p Omega^zeta (N*m),
        shear |Q|, seabed penetration, current speed.
    """
    scene, module = sp.scene, sp.module
    idx = _Indices(module)
    s = profile_points(scene, points)
    w = np.asarray(sol(s), dtype=float)
    get = lambda n: w[idx[n]] if idx[n] is not None else np.zeros_like(s)  # noqa: E731
    y = get("y")
    out = {"s": s, "s_star": get("s_star"), "x": get("x"), "y": y, "z": get("z"), "T": get("T")}
    offset = _along(scene, s, lambda seg, f: pressure_offset(scene, seg, f, np.interp(seg.s0 + f * seg.length, s, y)))
    out["P"] = out["T"] - offset
    for n in ("phi", "theta", "psi"):
        out[f"{n}_deg"] = np.degrees(get(n))
    if idx["Omega_eta"] is not None:
        Ox, Oe = get("Omega_xi"), get("Omega_eta")
        EI_eta = _along(scene, s, lambda seg, f: _in_plane_rigidity(seg, sp.shape).at(f))
        EI_xi = _along(scene, s, lambda seg, f: seg.EI_xi.at(f))
        out["curvature"] = np.hypot(Ox, Oe)
        out["bending_moment"] = np.hypot(EI_xi * Ox, EI_eta * Oe)
        GI = _along(scene, s, lambda seg, f: seg.GI_p.at(f))
        out["torque"] = GI * get("Omega_zeta")
        out["shear"] = np.hypot(get("Q_xi"), get("Q_eta"))
    else:
        # The cable: curvature |zeta_s| = sqrt(theta_s^2 + cos^2(theta) phi_s^2) from the rhs rows.
        params = _problem_params(sp.problem, scene, s)
        f = module.rhs(s, w, params)
        phi_s = f[idx["phi"]]
        theta_s = f[idx["theta"]] if idx["theta"] is not None else 0.0
        out["curvature"] = np.sqrt(theta_s ** 2 + (np.cos(get("theta")) * phi_s) ** 2)
        out["bending_moment"] = np.zeros_like(s)
        out["torque"] = np.zeros_like(s)
        out["shear"] = np.zeros_like(s)
    y_seabed = scene.environment.y_seabed
    out["penetration"] = np.maximum(y_seabed - y, 0.0) if y_seabed is not None else np.zeros_like(s)
    out["current"] = current_speed(scene, y)[0]
    return out


def touchdown(scene: Scene, prof: Mapping[str, np.ndarray]) -> dict | None:
    """The last point (from the bottom) where the riser rests on the seabed, or None.

    Contact is y < y_seabed (the linear seabed pushes back only when penetrated);
    the touchdown point is where y crosses y_seabed upwards after the last contact
    point, interpolated linearly between output points.
    """
    y_b = scene.environment.y_seabed
    if y_b is None or scene.environment.seabed_stiffness is None:
        return None
    s, y = prof["s"], prof["y"]
    contact = np.nonzero(y < y_b)[0]
    if contact.size == 0:
        return None
    i = int(contact[-1])
    if i + 1 < len(s):
        frac = (y_b - y[i]) / (y[i + 1] - y[i]) if y[i + 1] != y[i] else 0.0
        s_td = s[i] + frac * (s[i + 1] - s[i])
    else:
        s_td = s[i]
    at = lambda name: float(np.interp(s_td, s, prof[name]))  # noqa: E731
    return {"s": float(s_td), "x": at("x"), "z": at("z"), "T": at("T"),
            "max_penetration": float(prof["penetration"].max())}


def _extreme(prof, name: str, largest: bool = True) -> dict:
    values = prof[name]
    i = int(np.argmax(values) if largest else np.argmin(values))
    return {"value": float(values[i]), "s": float(prof["s"][i]), "y": float(prof["y"][i])}


def _end_angles(prof, i: int) -> dict:
    phi, theta = math.radians(prof["phi_deg"][i]), math.radians(prof["theta_deg"][i])
    t_y = math.cos(theta) * math.sin(phi)
    return {"phi_deg": float(prof["phi_deg"][i]), "theta_deg": float(prof["theta_deg"][i]),
            "from_vertical_deg": float(math.degrees(math.acos(max(-1.0, min(1.0, t_y)))))}


def summary(sp: SceneProblem, result, prof: Mapping[str, np.ndarray] | None, refreshes: int = 0) -> dict:
    """The headline numbers of a solved scene (JSON-ready: floats, strs, dicts)."""
    residual = max(result.residual) if result.residual is not None else float("nan")
    finite = lambda v: float(v) if math.isfinite(v) else None  # noqa: E731  (JSON has no NaN)
    out = {
        "scene": sp.scene.name,
        "variant": sp.variant,
        "n_states": len(sp.module.STATES),
        "status": int(result.status),
        "message": result.message,
        "success": bool(result.success),
        "residual": finite(residual),
        "error_estimate": finite(result.error_estimate),
        "n_nodes": int(result.n_nodes),
        "newton_iterations": int(result.niter),
        "refreshes": int(refreshes),
        "wall_time_s": float(result.wall_time),
        "initial_guess": sp.estimate.method,
    }
    if prof is None or not result.success:
        return out
    out["ends"] = {
        "bottom": {"T_N": float(prof["T"][0]), "P_N": float(prof["P"][0]), **_end_angles(prof, 0),
                   "position_m": [float(prof[c][0]) for c in "xyz"]},
        "top": {"T_N": float(prof["T"][-1]), "P_N": float(prof["P"][-1]), **_end_angles(prof, -1),
                "position_m": [float(prof[c][-1]) for c in "xyz"]},
    }
    out["touchdown"] = touchdown(sp.scene, prof)
    out["max_curvature"] = _extreme(prof, "curvature")
    out["max_bending_moment"] = _extreme(prof, "bending_moment")
    out["min_effective_tension"] = _extreme(prof, "T", largest=False)
    out["max_effective_tension"] = _extreme(prof, "T")
    return out


# ----------------------------------------------------------------------------
# 7. output: text summary, CSV, plot
# ----------------------------------------------------------------------------
def _num(value, fmt: str) -> str:
    """``value`` formatted, or "n/a" when the solver could not compute it (None)."""
    return "n/a" if value is None else format(value, fmt)


def si(value: float, unit: str) -> str:
    """``value`` with an SI prefix and 4 significant digits: 1288618 N -> "1.289 MN", -97.6 N -> "-97.61 N"."""
    magnitude = abs(value)
    for factor, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if magnitude >= factor:
            return f"{value / factor:.4g} {prefix}{unit}"
    return f"{value:.4g} {unit}"


def format_summary(summary_: Mapping[str, Any], shape_label: str = "") -> str:
    """The summary as the text ``riser solve`` prints (newline-terminated)."""
    d = summary_
    lines = [f"scene {d['scene']}: variant {d['variant']} ({d['n_states']} states"
             + (f", {shape_label}" if shape_label else "") + f"), initial guess: {d['initial_guess']}"]
    stats = (f"mesh {d['n_nodes']} nodes, {d['newton_iterations']} Newton iterations, "
             f"residual {_num(d['residual'], '.2e')}, wall time {d['wall_time_s']:.2f} s")
    if not d["success"]:
        lines.append(f"FAILED (status {d['status']}): {d['message']}")
        lines.append(f"  {stats}")
        return "\n".join(lines) + "\n"
    lines.append(f"solved: {d['message']}")
    extra = f", {d['refreshes']} refresh(es) of the shape-dependent loads" if d["refreshes"] else ""
    if d.get("stiffness_continuation"):
        extra += f", stiffness continuation in {len(d['stiffness_continuation'])} steps"
    if d.get("seabed_continuation"):
        extra += f", seabed-stiffness continuation in {len(d['seabed_continuation'])} steps"
    lines.append(f"  {stats}{extra}")
    lines.append(f"  {'end':<8}{'T':>13}{'P (wall)':>13}{'phi (deg)':>12}{'theta (deg)':>13}"
                 f"{'from vertical (deg)':>21}   position (m)")
    for which in ("bottom", "top"):
        e = d["ends"][which]
        pos = ", ".join(f"{round(v, 3) + 0.0:.3f}" for v in e["position_m"])  # + 0.0: no "-0.000"
        lines.append(f"  {which:<8}{si(e['T_N'], 'N'):>13}{si(e['P_N'], 'N'):>13}{e['phi_deg']:>12.3f}"
                     f"{e['theta_deg'] + 0.0:>13.3f}{e['from_vertical_deg']:>21.3f}   ({pos})")
    td = d.get("touchdown")
    if td:
        lines.append(f"  touchdown at s = {td['s']:.2f} m, x = {td['x']:.2f} m, z = {td['z'] + 0.0:.2f} m "
                     f"(T = {si(td['T'], 'N')}, max penetration {td['max_penetration'] * 1e3:.1f} mm)")
    else:
        lines.append("  touchdown: none")
    c, m, t = d["max_curvature"], d["max_bending_moment"], d["min_effective_tension"]
    lines.append(f"  max curvature {c['value']:.4g} rad/m at s = {c['s']:.2f} m (y = {c['y'] + 0.0:.2f} m)")
    lines.append(f"  max bending moment {si(m['value'], 'N m')} at s = {m['s']:.2f} m (y = {m['y'] + 0.0:.2f} m)")
    lines.append(f"  min effective tension {si(t['value'], 'N')} at s = {t['s']:.2f} m (y = {t['y'] + 0.0:.2f} m)")
    return "\n".join(lines) + "\n"


def write_profiles_csv(prof: Mapping[str, np.ndarray], path) -> None:
    """The profiles as CSV: one column per quantity, the unit in the header, e.g. ``T (N)``."""
    import csv

    names = list(PROFILE_UNITS)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([f"{n} ({PROFILE_UNITS[n]})" for n in names])
        for row in np.column_stack([prof[n] for n in names]):
            writer.writerow([f"{v:.10g}" for v in row])


def plot_profiles(sp: SceneProblem, prof: Mapping[str, np.ndarray], path) -> None:
    """A PNG of the shape (x-y, and z-y in 3-D), the tensions, curvature and bending moment along s."""
    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt

    scene = sp.scene
    fig, ax = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    shape = ax[0, 0]
    shape.plot(prof["x"], prof["y"], label="x-y")
    if not sp.shape.planar:
        shape.plot(prof["z"], prof["y"], "--", label="z-y")
    env = scene.environment
    if env.in_water:
        shape.axhline(env.h_w, color="tab:blue", lw=0.8, alpha=0.6, label="sea surface")
        shape.axhline(env.y_seabed, color="tab:brown", lw=0.8, alpha=0.6, label="seabed")
    shape.set_xlabel("horizontal position x (or z) (m)")
    shape.set_ylabel("elevation y (m)")
    shape.set_title("shape")
    shape.legend(fontsize="small")
    tension = ax[0, 1]
    tension.plot(prof["s"], prof["T"] / 1e3, label="effective tension T")
    tension.plot(prof["s"], prof["P"] / 1e3, "--", label="wall tension P (II.91.2)")
    tension.set_xlabel("unstretched arc length s (m)")
    tension.set_ylabel("tension (kN)")
    tension.set_title("tension")
    tension.legend(fontsize="small")
    curv = ax[1, 0]
    curv.plot(prof["s"], prof["curvature"])
    curv.set_xlabel("unstretched arc length s (m)")
    curv.set_ylabel("curvature (rad/m)")
    curv.set_title("curvature")
    moment = ax[1, 1]
    moment.plot(prof["s"], prof["bending_moment"] / 1e3)
    moment.set_xlabel("unstretched arc length s (m)")
    moment.set_ylabel("bending moment (kN m)")
    moment.set_title("bending moment")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{scene.name} ({sp.variant})")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_outputs(solution: SceneSolution, out_dir) -> list:
    """profiles.csv, profiles.png (as the scene's [solver.output] asks) and summary.json in out_dir."""
    import json
    from pathlib import Path

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    opts = solution.setup.scene.solver.output
    if solution.result.success and solution.profiles is not None:
        if opts.csv:
            write_profiles_csv(solution.profiles, out / "profiles.csv")
            written.append(out / "profiles.csv")
        if opts.plot:
            plot_profiles(solution.setup, solution.profiles, out / "profiles.png")
            written.append(out / "profiles.png")
    (out / "summary.json").write_text(json.dumps(solution.summary, indent=2, allow_nan=True) + "\n",
                                      encoding="utf-8")
    written.append(out / "summary.json")
    return written
