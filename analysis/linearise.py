"""The linear dynamics about a solved scene: the dynamic variant, its segments and end rows (II.112, II.14).

w = w0(s) + w1(s) e^{lambda t} gives w1_s = J(s) w1 + lambda A(s) w1 with J the
generated Jacobian and A the generated coefficient of the time derivatives.
:func:`linear_problem` builds that :class:`solvers.modes.LinearProblem`:

1. the dynamic variant with the same features (:func:`dynamic_module`): the
   committed ``generated.dynamic2d`` / ``dynamic3d`` when the static variant is a
   preset, else the on-demand variant with ``dynamic=True`` and the rotary
   inertia J kept (II.106-II.108), never re-typed equations;
2. the segments (:func:`linear_segments`): the static segments (a sea-surface
   split included), further split where the static shape touches down on the
   seabed and where it passes a depth point of the current profile (the contact
   force and the current's slope have kinks there, and a kink inside a
   Chebyshev block would make its convergence algebraic); the parameters are
   those of :func:`analysis.parameters.segment_params` for the dynamic variant,
   so the added mass C_a rho_w pi D_h^2/4 (in A) and the seabed stiffness (in J)
   are the load model's; the current's true y-slope replaces the zero slope of
   the frozen static solves; above the sea surface there is no added mass;
3. the end conditions (:func:`end_rows`): the linearisation of every static
   end condition by its analytic Jacobian, plus the kinematic rows
   v1 = lambda C0 r1 and omega1 = lambda E0 theta1 at one end (the end with a
   fixed position when there is one).

Units SI: s in m, lambda in 1/s.
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import numpy as np
from scipy import optimize

import generated.dynamic3d as dynamic3d
from generated.rotation import rotation
from solvers import modes as md
from solvers.problem import Segment

from .loads import current_components
from .parameters import segment_params
from .scene import Scene
from .setup import surface_pieces
from .statics import SceneSolution
from .variant_modules import variant_module


#: Grid on which a touchdown (y - y_seabed changing sign) is looked for, points per
#: riser, and how far from an end (fraction of L) a crossing is ignored (a fixed
#: anchor sits exactly on the seabed: y = y_b there is not a touchdown).
TOUCHDOWN_GRID = 20001


END_SNAP = 1e-6


POSITIONS = ("x", "y", "z")


_VELOCITIES = ("v_zeta", "v_xi", "v_eta")


_OMEGAS = ("omega_zeta", "omega_xi", "omega_eta")


_ANGLES = ("phi", "theta", "psi")


def dynamic_features(features):
    """The static features with ``dynamic=True`` and the rotary inertia kept (normalised)."""
    return dataclasses.replace(features, dynamic=True, rotary_inertia=True).normalised()


def dynamic_module(features):
    """The generated dynamic variant of ``features`` (a preset, or on demand: seconds the first time)."""
    return variant_module(dynamic_features(features))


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


def _true_current_slopes(scene: Scene, y_of_s, side: str) -> dict:
    """U_cx_y, U_cz_y (1/s) at the static shape's elevation (0 above the surface)."""
    cur = scene.environment.current
    if cur is None or cur.is_zero or side == "above":
        return {"U_cx_y": 0.0, "U_cz_y": 0.0}
    return {name: (lambda s, name=name: current_components(scene, y_of_s(np.asarray(s, dtype=float)))[name])
            for name in ("U_cx_y", "U_cz_y")}


def linear_segments(scene: Scene, shape, module, y_of_s: Callable[[np.ndarray], np.ndarray],
                    s_surface: float | None, breaks: Sequence[float] = ()) -> list[Segment]:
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
        Further joins (touchdown points) [m].

    Returns
    -------
    list of Segment
    """
    out = []
    for piece in surface_pieces(scene, s_surface):
        p = segment_params(scene, piece.spec, module, shape, y_of_s, piece.side)
        if "U_cx_y" in p:
            p.update(_true_current_slopes(scene, y_of_s, piece.side))
        if piece.side == "above" and "C_a" in p:
            p["C_a"] = 0.0  # no water: no added mass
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
    """v1 = lambda C0 r1 and omega1 = lambda E0 theta1 at one end (dim + 1 or 6 rows).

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


def end_rows(scene: Scene, static_problem, module, w0_a: np.ndarray, w0_b: np.ndarray) -> list[md.LinearBC]:
    """The linearised static end conditions of the scene plus the kinematic rows at one end.

    Parameters
    ----------
    scene : Scene
    static_problem : StaticProblem
        Its ``bcs`` (in its module's states) are linearised by their analytic
        Jacobians (:func:`solvers.modes.linearise`).
    module : generated dynamic variant
    w0_a, w0_b : ndarray, shape (N,)
        The static state at s = 0 and s = L in the dynamic variant's states.

    Returns
    -------
    list of LinearBC, exactly N
    """
    states = static_problem.module.STATES
    rows = [md.linearise(bc, module, w0_a, w0_b, states=states) for bc in static_problem.bcs]
    dim = 3 if "z" in module.STATES else 2
    end = "a" if _fixed_position(scene, "a", dim) or not _fixed_position(scene, "b", dim) else "b"
    rows += kinematic_end_rows(module, end, w0_a if end == "a" else w0_b)
    if len(rows) != len(module.STATES):
        raise ValueError(f"{scene.path}: {len(rows)} linear end conditions for the {len(module.STATES)} "
                         f"states of {module.NAME}")
    return rows


def linear_problem(solution: SceneSolution) -> tuple[md.LinearProblem, dict]:
    """The LinearProblem about a solved scene, and what was done to build it (variant, joins).

    Raises
    ------
    ValueError
        When the statics did not converge (the message says why, with its residual).
    """
    sp, result = solution.setup, solution.result
    scene = sp.scene
    if not result.success:
        raise ValueError(f"{scene.path}: statics did not converge ({result.message}); no modes about it")
    module = dynamic_module(sp.features)
    static_mod = sp.module
    iy = static_mod.STATE_INDEX["y"]

    def y_of_s(s):
        return np.asarray(result.sol(np.atleast_1d(np.asarray(s, dtype=float))))[iy]

    touchdown = touchdown_points(scene, y_of_s) if "seabed" in sp.features.loads else []
    profile = current_breaks(scene, y_of_s) if "strip" in sp.features.loads else []
    breaks = sorted(touchdown + profile)
    segments = linear_segments(scene, sp.shape, module, y_of_s, sp.s_surface, breaks)
    w0 = md.static_to_dynamic(static_mod, module, result.sol)
    L = scene.length
    rows = end_rows(scene, sp.problem, module, w0(0.0)[:, 0], w0(L)[:, 0])
    problem = md.LinearProblem(module, segments, w0, rows)
    info = {"variant": module.NAME, "static_variant": sp.variant, "touchdown_s": touchdown, "current_breaks_s": profile,
            "joins": [seg.s1 for seg in segments[:-1]], "segments": [seg.name for seg in segments]}
    return problem, info
