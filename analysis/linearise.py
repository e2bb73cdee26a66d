"""The linear dynamics about a solved scene: the dynamic variant, its segments and end rows (II.112, II.14).

w = w0(s) + w1(s) e^{lambda t} gives w1_s = J(s) w1 + lambda A(s) w1 with J the
generated Jacobian and A the generated coefficient of the time derivatives.
:func:`linear_problem` builds that :class:`solvers.modes.LinearProblem`:

1. the dynamic variant with the same features (:func:`dynamic_module`): the
   committed ``generated.dynamic2d`` / ``dynamic3d`` when the static variant is a
   preset, else the on-demand variant with ``dynamic=True``, the rotary
   inertia J kept (II.106-II.108) and the scene's damping models
   (:func:`analysis.variant_choice.choose_damping`), never re-typed equations;
2. the segments (:func:`linear_segments`): the static segments (a sea-surface
   split included), further split where the static shape touches down on the
   seabed and where it passes a depth point of the current profile (the contact
   force and the current's slope have kinks there, and a kink inside a
   Chebyshev block would make its convergence algebraic); joins closer than
   :data:`JOIN_MERGE` L to each other or to a segment end are one join
   (:func:`merge_joins`: a current depth point at the seabed's depth passes
   where the shape touches down); the parameters are
   those of :func:`analysis.parameters.segment_params` for the dynamic variant,
   so the added mass C_a rho_w pi D_m^2/4 (in A), the seabed stiffness and the
   structural and seabed damping of the scene (in J, :mod:`derivation.damping`)
   are the load model's; the current's true y-slope replaces the zero slope of
   the frozen static solves; above the sea surface there is no added mass;
3. the end conditions (:func:`end_rows`): the linearisation of every static
   end condition by its analytic Jacobian, plus the kinematic rows
   v1 = lambda C0 r1 and omega1 = lambda E0 theta1 at one end (the end with a
   fixed position when there is one).

Two variants of the same linearisation, on request:

* ``undamped=True``: the drag coefficients C_Dn, C_Dt and the structural and
  seabed damping coefficients of the dynamic problem's segments are zero
  (:func:`undamped_params`), the added mass is kept: the natural periods without
  damping, about the same static state (which keeps its drag);
* ``out_of_plane=True`` for a planar scene: the 3-D dynamic variant about the
  planar static state (:func:`out_of_plane_statics`), whose 3-D form is the
  planar one with z = theta = psi = 0 and zero out-of-plane forces and
  curvatures (Q_eta = Omega_xi = Omega_zeta = 0; II.120 is the restriction of
  II.115 to that plane); the in-plane modes are those of the planar problem and
  the out-of-plane ones (direction z) are added.

Units SI: s in m, lambda in 1/s.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, Sequence

import numpy as np
from scipy import optimize

import generated.dynamic3d as dynamic3d
from generated.rotation import rotation
from solvers import modes as md
from solvers.collocation import state_scales
from solvers.problem import Segment

from .boundary import boundary_conditions
from .loads import current_components
from .messages import SceneError
from .parameters import segment_params
from .scene import Scene
from .setup import surface_pieces
from .shape import ModelShape, lifted_shape
from .statics import SceneSolution
from .variant_choice import choose_damping
from .variant_modules import variant_module


#: Grid on which a touchdown (y - y_seabed changing sign) is looked for, points per
#: riser, and how far from an end (fraction of L) a crossing is ignored (a fixed
#: anchor sits exactly on the seabed: y = y_b there is not a touchdown).
TOUCHDOWN_GRID = 20001


END_SNAP = 1e-6


#: Joins closer than this fraction of L to each other or to a segment end (the riser's ends,
#: a join of the scene's segments, the sea-surface split) are one join (:func:`merge_joins`).
#: Why 1e-6: it is the statics' own rule for the sea-surface split (``setup.SURFACE_SNAP``, no
#: sliver segment) and :data:`END_SNAP`; merging moves a kink of the coefficients by at most
#: 1e-6 L, which changes an eigenvalue by that relative order times the share of the kinked
#: term (seabed stiffness, current slope) in it, below the default rtol 1e-6 of the periods; and
#: a touchdown and a current depth point at the seabed's depth are the same crossing (found by
#: brentq to 1e-9 L), which a zero-length Chebyshev block between them cannot represent.
JOIN_MERGE = 1e-6


#: Drag coefficients of the strip loads, zero in the undamped linear problem (:func:`undamped_params`).
DRAG_PARAMS = ("C_Dn", "C_Dt")


#: Damping coefficients (derivation.damping: structural, seabed), zero in the undamped linear problem too.
DAMPING_PARAMS = ("c_Delta", "c_Theta", "c_seabed")


#: An end condition of the 3-D problem must hold at the planar static state to this relative
#: residual |g| / sum_i |dg/dw_i| max_s |w_i| (:func:`out_of_plane_statics`).  Why: the planar rows
#: hold to Newton's convergence (~1e-12); a row that fails is off by O(1) (a psi fixed away from 0,
#: which the planar model does not carry): 1e-6, the scenes' default static tolerance, separates them.
OUT_OF_PLANE_BC_RTOL = 1e-6


POSITIONS = ("x", "y", "z")


_VELOCITIES = ("v_zeta", "v_xi", "v_eta")


_OMEGAS = ("omega_zeta", "omega_xi", "omega_eta")


_ANGLES = ("phi", "theta", "psi")


def dynamic_features(features, damping: Sequence[str] = (), waves: bool = False, in_water: bool = False):
    """The static features with ``dynamic=True``, the rotary inertia kept and the scene's ``damping``
    models (:func:`analysis.variant_choice.choose_damping`; the statics have none), normalised.

    ``in_water`` (the scene's ``environment.in_water``): the strip loads take the place of
    ``"general"``, which the statics choose for a riser in still water that cannot reach the sea
    surface (no drag at rest): the same weight, W_R + W_i + W_b - B_b - B* under the surface, and
    F_H = 0 at rest, so the static state is theirs too, plus what a moving riser in water has, the
    added mass C_a rho_w pi D_m^2/4 and the Morison drag on its own velocity.  In air "general" stays
    (no water: no added mass, drag or buoyancy).
    ``waves``: the wave loads of :mod:`derivation.wave_loads` too, on the strip loads."""
    loads = tuple(features.loads)
    if (in_water or waves) and "general" in loads:
        loads = tuple("strip" if ld == "general" else ld for ld in loads)
    if waves:
        loads = loads + ("waves",)
    return dataclasses.replace(features, dynamic=True, rotary_inertia=True, damping=tuple(damping),
                               loads=loads).normalised()


def dynamic_module(features, damping: Sequence[str] = (), waves: bool = False, in_water: bool = False):
    """The generated dynamic variant of ``features`` with ``damping`` (the strip loads in water, and the
    wave loads with ``waves``: :func:`dynamic_features`; a preset, or on demand: seconds the first time);
    for the cable model (EI = 0) the dynamic cable, whose A(s, w) depends on the state."""
    return variant_module(dynamic_features(features, damping, waves, in_water))


def touchdown_points(scene: Scene, y_of_s: Callable[[np.ndarray], np.ndarray]) -> list[float]:
    """Arc lengths s (m) where the static shape y(s) crosses the seabed elevation, ends excluded."""
    y_b = scene.environment.y_seabed
    if y_b is None or not scene.environment.seabed_stiffness:
        return []
    return level_crossings(scene, y_of_s, y_b)


def level_crossings(scene: Scene, y_of_s: Callable[[np.ndarray], np.ndarray], level: float) -> list[float]:
    """Arc lengths s (m) where the static shape crosses the elevation ``level`` [m], ends excluded.

    Sign changes of y - level on :data:`TOUCHDOWN_GRID` points, each refined by brentq
    on the static solution to 1e-9 L.
    """
    L = scene.length
    s = np.linspace(0.0, L, TOUCHDOWN_GRID)
    d = np.asarray(y_of_s(s), dtype=float) - level
    out = []
    for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[0]:
        root = optimize.brentq(lambda x: float(np.asarray(y_of_s(np.array([x])))[0]) - level, s[i], s[i + 1],
                               xtol=1e-9 * L)
        if END_SNAP * L < root < (1 - END_SNAP) * L:
            out.append(float(root))
    return out


def current_breaks(scene: Scene, y_of_s: Callable[[np.ndarray], np.ndarray]) -> list[float]:
    """Where the static shape passes a depth point of the current profile (its slope jumps there) [m]."""
    cur = scene.environment.current
    if cur is None or cur.is_zero:
        return []
    h_w = scene.environment.h_w
    return sorted(x for d in cur.depths if d > 0.0 for x in level_crossings(scene, y_of_s, h_w - d))


def merge_joins(points: Sequence[float], boundaries: Sequence[float], length: float,
                tol: float = JOIN_MERGE) -> list[float]:
    """The joins of the linear problem: ``points`` merged where closer than ``tol`` L.

    Parameters
    ----------
    points : sequence of float, shape (P,)
        Candidate joins [m] (touchdown points, current-profile crossings), any order.
    boundaries : sequence of float
        Where the segments already end [m] (0, L, the scene's segment joins, the
        sea-surface split): a candidate within ``tol`` L of one is dropped (that end is the join).
    length : float
        The riser length L [m].
    tol : float
        :data:`JOIN_MERGE`.

    Returns
    -------
    list of float
        Increasing; consecutive candidates no more than ``tol`` L apart form one cluster, which
        becomes its mean; no two results, and no result and boundary, are within ``tol`` L.
    """
    gap = tol * length
    clusters: list[list[float]] = []
    for x in sorted(float(p) for p in points):
        if clusters and x - clusters[-1][-1] <= gap:
            clusters[-1].append(x)
        else:
            clusters.append([x])
    out = []
    for c in clusters:
        mid = sum(c) / len(c)
        if all(abs(mid - b) > gap for b in boundaries) and all(abs(x - b) > gap for x in c for b in boundaries):
            out.append(mid)
    return out


def _true_current_slopes(scene: Scene, y_of_s, side: str) -> dict:
    """U_cx_y, U_cz_y (1/s) at the static shape's elevation (0 above the surface)."""
    cur = scene.environment.current
    if cur is None or cur.is_zero or side == "above":
        return {"U_cx_y": 0.0, "U_cz_y": 0.0}
    return {name: (lambda s, name=name: current_components(scene, y_of_s(np.asarray(s, dtype=float)))[name])
            for name in ("U_cx_y", "U_cz_y")}


def undamped_params(params: dict) -> dict:
    """Segment parameters with the drag coefficients C_Dn, C_Dt and the damping coefficients
    c_Delta, c_Theta, c_seabed zero (added mass C_a kept).

    The linearised Morison drag of the strip-load model (:mod:`derivation.loads`:
    1/2 rho_w C_Dn D_h |u_n| u_n, 1/2 rho_w C_Dt pi D_h |u_zeta| u_zeta) -- its damping (the
    v-derivative) and its change with the riser's inclination and elevation in the current --
    vanishes with them, and so do the structural and seabed damping of :mod:`derivation.damping`;
    the static state keeps its drag.
    """
    return {**params, **{k: 0.0 for k in DRAG_PARAMS + DAMPING_PARAMS if k in params}}


def piece_added_mass(piece) -> float:
    """The added-mass coefficient C_a of the dynamics' mass matrix on a piece of the surface split
    (:func:`analysis.setup.surface_pieces`): the segment's below the mean level, 0 above it (no
    water: no added mass).  The added mass switches at the mean level, not the instantaneous one."""
    return 0.0 if piece.side == "above" else float(piece.spec.C_a)


def linear_segments(scene: Scene, shape, module, y_of_s: Callable[[np.ndarray], np.ndarray],
                    s_surface: float | None, breaks: Sequence[float] = (), undamped: bool = False) -> list[Segment]:
    """The segments of the linear problem, with the dynamic variant's parameters.

    Parameters
    ----------
    scene, shape : the scene and its ModelShape
    module : generated dynamic variant
    y_of_s : callable s (M,) -> y (M,) [m]
        Elevation of the static shape (current and its slope are read there).
    s_surface : float or None
        The sea-surface split of the statics (``SceneProblem.s_surface``).
    breaks : sequence of float
        Further joins (touchdown points, current crossings) [m], as :func:`merge_joins` gives them.
    undamped : bool
        Drag coefficients zero (:func:`undamped_params`).

    Returns
    -------
    list of Segment
    """
    out = []
    for piece in surface_pieces(scene, s_surface):
        p = segment_params(scene, piece.spec, module, shape, y_of_s, piece.side)
        if "U_cx_y" in p:
            p.update(_true_current_slopes(scene, y_of_s, piece.side))
        if "C_a" in p:
            p["C_a"] = piece_added_mass(piece)
        if piece.side == "above":
            # no water above the mean level: no drag on the riser's own velocity there (a wave's
            # crest that wets the piece brings its drag back point by point: the wave loads)
            p = {**p, **{k: 0.0 for k in DRAG_PARAMS if k in p}}
        if undamped:
            p = undamped_params(p)
        cuts = [piece.s0] + sorted(b for b in breaks if piece.s0 < b < piece.s1) + [piece.s1]
        name = piece.spec.name if piece.side == "both" else f"{piece.spec.name} ({piece.side} the surface)"
        for k, (a, b) in enumerate(zip(cuts[:-1], cuts[1:])):
            out.append(Segment(a, b, p, name if len(cuts) == 2 else f"{name} [{k + 1}]"))
    return out


def _rate_matrix(module, w_end: np.ndarray) -> np.ndarray:
    """E0 of omega1 = E0 theta1_t (rows zeta, xi, eta; columns phi, theta, psi), or [[1]] in 2-D.

    The relation theta_s = E(theta)^-1 Omega is kinematics only (II.18-II.20, II.48-II.50), the
    same in every 3-D variant; it is read from the generated ``dynamic3d`` (which has all
    three curvatures, so also serves the variants without torsion) by
    :func:`solvers.modes.rotation_matrix_rates`.
    """
    if "z" not in module.STATES:
        return np.ones((1, 1))
    probe = np.zeros(len(dynamic3d.STATES))
    for a in _ANGLES:
        probe[dynamic3d.STATE_INDEX[a]] = w_end[module.STATE_INDEX[a]]
    # the angle rows depend on the angles only; any finite parameters do (no flow: EI_e = EI)
    params = {**{name: 1.0 for name in dynamic3d.PARAMS}, "c": 0.0}
    return md.rotation_matrix_rates(dynamic3d, probe, params)


def kinematic_end_rows(module, end: str, w_end: np.ndarray) -> list[md.LinearBC]:
    """v1 = lambda C0 r1 and omega1 = lambda E0 theta1 at one end (dim + 1 or 6 rows; the cable
    model, which has no angular velocities, dim rows).

    C0 is the rotation matrix of the static state there (v = C r_t, II.29; rows
    zeta, xi, eta in i, j, k), E0 from :func:`_rate_matrix`.  With the end's position
    fixed (r1 = 0 by the linearised end conditions) the first rows are v1 = 0.
    """
    st = module.STATES
    dim = 3 if "z" in st else 2
    ang = [w_end[module.STATE_INDEX[a]] if a in st else 0.0 for a in _ANGLES]
    C0 = rotation(*ang)[:dim, :dim]
    rows = []
    for i, v in enumerate(_VELOCITIES[:dim]):
        m_terms = {(end, POSITIONS[j]): C0[i, j] for j in range(dim) if C0[i, j] != 0.0}
        rows.append(md.combination(module, {(end, v): 1.0}, m_terms, label=f"{v}({end}) = lambda (C0 r)({end})"))
    if "omega_eta" not in st:
        # the cable (II.104, II.105): its angles' rates follow from the velocities along s, no unknowns
        return rows
    E0 = _rate_matrix(module, w_end)
    omegas = _OMEGAS if dim == 3 else ("omega_eta",)
    angles = _ANGLES if dim == 3 else ("phi",)
    for i, om in enumerate(omegas):
        m_terms = {(end, a): E0[i, j] for j, a in enumerate(angles) if E0[i, j] != 0.0}
        rows.append(md.combination(module, {(end, om): 1.0}, m_terms, label=f"{om}({end}) = lambda (E0 theta)({end})"))
    return rows


def _fixed_position(scene: Scene, which: str, dim: int) -> bool:
    end = scene.bottom if which == "a" else scene.top
    return all(end.position[i] is not None for i in range(dim))


def end_rows(scene: Scene, static_bcs, static_states: Sequence[str], module, w0_a: np.ndarray,
             w0_b: np.ndarray) -> list[md.LinearBC]:
    """The linearised static end conditions of the scene plus the kinematic rows at one end.

    Parameters
    ----------
    scene : Scene
    static_bcs : sequence of BoundaryCondition
        The static end conditions, in the states ``static_states``; each is linearised by
        its analytic Jacobian (:func:`solvers.modes.linearise`).
    static_states : sequence of str
        The static variant's ``STATES``.
    module : generated dynamic variant
    w0_a, w0_b : ndarray, shape (N,)
        The static state at s = 0 and s = L in the dynamic variant's states.

    Returns
    -------
    list of LinearBC, exactly N
    """
    rows = [md.linearise(bc, module, w0_a, w0_b, states=static_states) for bc in static_bcs]
    dim = 3 if "z" in module.STATES else 2
    end = "a" if _fixed_position(scene, "a", dim) or not _fixed_position(scene, "b", dim) else "b"
    rows += kinematic_end_rows(module, end, w0_a if end == "a" else w0_b)
    if len(rows) != len(module.STATES):
        raise ValueError(f"{scene.path}: {len(rows)} linear end conditions for the {len(module.STATES)} "
                         f"states of {module.NAME}")
    return rows


@dataclasses.dataclass(frozen=True)
class StaticState:
    """The static state a linear problem is built about, in the states of a static variant.

    Attributes
    ----------
    scene : Scene
        As the end conditions read it.
    features : Features
        Of the static variant (the dynamic one has the same, ``dynamic=True``).
    module : generated static variant
        Its ``STATES`` order the vectors of ``bcs`` and the rows of ``sol``.
    shape : ModelShape
    bcs : list of BoundaryCondition
        The static end conditions (N0 of them).
    sol : callable s (M,) -> (N0, M)
        The static solution.
    from_planar : bool
        True when a planar solution is seen in 3-D (:func:`out_of_plane_statics`).
    """

    scene: Scene
    features: object
    module: object
    shape: ModelShape
    bcs: list
    sol: Callable[[np.ndarray], np.ndarray]
    from_planar: bool = False


def scene_statics(solution: SceneSolution) -> StaticState:
    """The solved scene as it is: its variant, end conditions and solution."""
    sp = solution.setup
    return StaticState(sp.scene, sp.features, sp.module, sp.shape, list(sp.problem.bcs), solution.result.sol)


def _out_of_plane_rigid_motions(scene: Scene, torsion: bool) -> list[str]:
    """What the ends leave free in 3-D that the planar model did not have (zero eigenvalues)."""
    out = []
    if scene.bottom.position[2] is None and scene.top.position[2] is None:
        out.append("z is free at both ends (a rigid translation across the plane)")
    if torsion and not scene.cable and all(e.torsion == "free" for e in scene.ends):
        out.append("torsion is free at both ends (a rigid twist about the tangent)")
    return out


def _relative_bc_residual(bc, wa: np.ndarray, wb: np.ndarray, size: np.ndarray) -> float:
    """|g(wa, wb)| / sum_i (|dg/dwa_i| + |dg/dwb_i|) size_i, with size (N,) the states' largest |w_i| on the riser.

    Measured on the states' sizes, not their end values: a moment-free end has Omega ~ 1e-15
    there.  A state that is zero everywhere gives no scale: g must then be exactly 0 (else inf).
    """
    g = abs(float(bc.residual(wa, wb)))
    ga, gb = bc.jacobian(wa, wb) if bc.jacobian is not None else (np.ones_like(wa), np.ones_like(wb))
    scale = float(((np.abs(ga) + np.abs(gb)) * size).sum())
    return g / scale if scale > 0.0 else (0.0 if g == 0.0 else math.inf)


def out_of_plane_statics(solution: SceneSolution) -> StaticState:
    """A planar scene's static solution seen by the 3-D model (a 3-D scene's as it is).

    The 3-D static state is the planar one with z = theta = psi = 0 and zero out-of-plane
    forces and curvatures (Q_eta = Omega_xi = Omega_zeta = 0): the states are mapped by name
    (:func:`solvers.modes.static_to_dynamic`, missing ones zero).  The 3-D variant has the
    planar one's features with ``planar=False`` (torsion as a 3-D scene would need it), and the
    3-D end conditions of the scene (a clamped end's theta = 0) must hold at the mapped state
    to :data:`OUT_OF_PLANE_BC_RTOL`: the planar model does not carry a psi fixed away from 0.

    Raises
    ------
    SceneError
        One line: the ends leave a rigid motion free in 3-D, or the planar state is not a
        3-D static state of the scene.
    """
    sp = solution.setup
    if not sp.shape.planar:
        return scene_statics(solution)
    scene, shape = lifted_shape(sp.scene, "3-D about the planar static state (out-of-plane modes)")
    torsion = shape.torsion
    free = _out_of_plane_rigid_motions(scene, torsion)
    if free:
        raise SceneError(f"{scene.path}: out-of-plane modes: {'; '.join(free)}; fix it at one end")
    features = dataclasses.replace(sp.features, planar=False, torsion=torsion).normalised()
    module = variant_module(features)
    bcs = boundary_conditions(scene, module, shape)
    sol = md.static_to_dynamic(sp.module, module, solution.result.sol)
    w = sol(np.linspace(0.0, scene.length, 201))
    # a state that is round-off everywhere (x of a vertical riser) is measured against the largest
    # of its unit (y), as the statics' own tolerances measure it: against itself, x(b) = 1e-16
    # would read as a relative residual of 1
    size = state_scales(w, [module.STATE_UNITS[n] for n in module.STATES], scene.length)
    for bc in bcs:
        r = _relative_bc_residual(bc, w[:, 0], w[:, -1], size)
        if not r <= OUT_OF_PLANE_BC_RTOL:
            raise SceneError(f"{scene.path}: out-of-plane modes: the planar static state does not satisfy the 3-D "
                             f"end condition {bc.label} (relative residual {r:.2g}); the planar model carries "
                             f"psi = 0 only")
    return StaticState(scene, features, module, shape, bcs, sol, from_planar=True)


def linear_problem(solution: SceneSolution, out_of_plane: bool = False,
                   undamped: bool = False, waves: bool = False) -> tuple[md.LinearProblem, dict]:
    """The LinearProblem about a solved scene, and what was done to build it (variant, joins).

    Parameters
    ----------
    solution : SceneSolution
    out_of_plane : bool
        A planar scene's 3-D linear problem about its planar static state
        (:func:`out_of_plane_statics`): in-plane and out-of-plane modes.  No change for a
        3-D scene.
    undamped : bool
        The drag coefficients zero in the dynamic problem (:func:`undamped_params`).
    waves : bool
        The dynamic variant with the wave loads (:func:`dynamic_features`), the one ``riser
        simulate`` integrates in a sea: linearised at still water (its fluid parameters U_f, A_f
        and their slopes are the segments' zeros), where it is the variant without them plus
        parameters that the harmonic response (:mod:`analysis.response`) drives.

    Raises
    ------
    ValueError
        When the statics did not converge (the message says why, with its residual).
    SceneError
        With ``out_of_plane``, a planar state the 3-D model cannot take (one line).
    """
    sp, result = solution.setup, solution.result
    scene = sp.scene
    if not result.success:
        raise ValueError(f"{scene.path}: statics did not converge ({result.message}); no modes about it")
    static = out_of_plane_statics(solution) if out_of_plane else scene_statics(solution)
    module = dynamic_module(static.features, choose_damping(scene)[0], waves=waves,
                            in_water=scene.environment.in_water)
    iy = sp.module.STATE_INDEX["y"]

    def y_of_s(s):
        return np.asarray(result.sol(np.atleast_1d(np.asarray(s, dtype=float))))[iy]

    touchdown = touchdown_points(scene, y_of_s) if "seabed" in static.features.loads else []
    profile = current_breaks(scene, y_of_s) if "strip" in static.features.loads else []
    L = scene.length
    ends = sorted({b for piece in surface_pieces(scene, sp.s_surface) for b in (piece.s0, piece.s1)})
    joins = merge_joins(touchdown + profile, ends, L)
    segments = linear_segments(static.scene, static.shape, module, y_of_s, sp.s_surface, joins, undamped=undamped)
    w0 = md.static_to_dynamic(static.module, module, static.sol)
    rows = end_rows(static.scene, static.bcs, static.module.STATES, module, w0(0.0)[:, 0], w0(L)[:, 0])
    problem = md.LinearProblem(module, segments, w0, rows)
    info = {"variant": module.NAME, "static_variant": sp.variant, "touchdown_s": touchdown, "current_breaks_s": profile,
            "joins": [seg.s1 for seg in segments[:-1]], "segments": [seg.name for seg in segments],
            "merged_joins": len(touchdown) + len(profile) - len(joins), "undamped": undamped, "waves": waves,
            "out_of_plane": static.from_planar}
    return problem, info
