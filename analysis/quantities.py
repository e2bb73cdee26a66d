"""What engineers read off a solved scene: profiles along s and the summary of headline numbers.

:func:`profiles` evaluates a solution on the output points: effective tension
T and wall tension P = T - p_o A_o + (p_i' + p + rho_i c^2) A_i (II.91.2),
angles, curvature, bending moment, torque, shear, seabed penetration and the
current seen; :func:`summary` gives the end tensions and angles, the
touchdown, the extremes and where they are, and how the solver got there.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from solvers.collocation import CollocationSolution, StaticResult, segment_values

from .grid import along, guess_grid, segment_index
from .loads import current_speed, pressure_offset
from .plan_turn import user_angles, user_positions
from .scene import Scene, SegmentSpec
from .setup import SceneProblem
from .shape import StateRows, in_plane_rigidity
from .initial_states import problem_params


#: Samples looked at closely when a maximum is looked for: the largest few (over the
#: whole riser), so that a second peak within round-off of the first is not missed.
EXTREME_CANDIDATES = 3
#: Points of one look of :func:`zoom_maximum` and :func:`zoom_root` (each look narrows
#: the bracket to 2/(EXTREME_LOOK - 1) of itself, or 1/(EXTREME_LOOK - 1) for a root).
EXTREME_LOOK = 33
#: Looks at most: from a whole riser to 1e-12 of it takes 10 looks; the bound only
#: guards against a tolerance below the spacing of floating-point numbers.
ZOOM_MAX_LOOKS = 40
#: Location tolerances (fraction of the riser length): far below what the solution's
#: accuracy (the solver's tolerance, >= 1e-10 relative) can tell apart.
EXTREME_XTOL = 1e-10
TOUCHDOWN_XTOL = 1e-12

PROFILE_UNITS = {
    "s": "m", "s_star": "m", "x": "m", "y": "m", "z": "m", "T": "N", "P": "N",
    "phi_deg": "deg", "theta_deg": "deg", "psi_deg": "deg", "curvature": "rad/m",
    "bending_moment": "N*m", "torque": "N*m", "shear": "N", "penetration": "m", "current": "m/s", "strain": "1",
}


def profile_points(scene: Scene, points: int) -> np.ndarray:
    """Output points: ``points`` equally spaced in s, with the segment joins (m)."""
    return guess_grid(scene, points)


#: The section properties of :func:`quantities` that depend on s alone: name -> fn(segment, fraction).
SECTION_PROPERTIES = {
    "EA": lambda sp, seg, f: seg.EA.at(f),
    "EI_eta": lambda sp, seg, f: in_plane_rigidity(seg, sp.shape).at(f),
    "EI_xi": lambda sp, seg, f: seg.EI_xi.at(f),
    "GI_p": lambda sp, seg, f: seg.GI_p.at(f),
}


def section_properties(sp: SceneProblem, s: np.ndarray) -> dict[str, np.ndarray]:
    """The section properties :func:`quantities` reads at the points ``s`` (M,) with ``piece``
    None (EA, and EI_eta, EI_xi, GI_p for a variant with bending, each (M,)): what a caller
    evaluating many states at the same points (a time-domain run, every step) computes once and
    passes as ``sections``."""
    s = np.asarray(s, dtype=float)
    names = SECTION_PROPERTIES if StateRows(sp.module)["Omega_eta"] is not None else ("EA",)
    return {name: along(sp.scene, s, lambda seg, f, fn=SECTION_PROPERTIES[name]: fn(sp, seg, f)) for name in names}


def quantities(sp: SceneProblem, w: np.ndarray, s: np.ndarray, piece: int | None = None,
               slopes: np.ndarray | None = None,
               sections: Mapping[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """The engineering quantities of the states ``w`` (N, M) at the points ``s`` (M,).

    Parameters
    ----------
    sp : SceneProblem
    w : ndarray, shape (N, M)
        States of the variant at ``s``.
    s : ndarray, shape (M,)
    piece : int, optional
        The problem segment the points lie on (``sp.problem.segments[piece]``,
        a scene segment or the part of one on one side of the sea surface): its
        section and parameters are used at every point, ends included, so that
        a quantity that jumps at a join (the bending moment where EI changes) is
        the one-sided value of that piece.  None: the segment of each point, the
        left one at a join (the output profiles).
    slopes : ndarray, shape (N, M), optional
        w_s at ``s`` when it is not the variant's rhs alone: the dynamic cable's curvature
        carries the accelerations (its A(s, w) w_t), so a time-domain run gives its slopes.
    sections : mapping, optional
        :func:`section_properties` of ``sp`` at these ``s`` (with ``piece`` None), computed once by
        a caller that evaluates many states at the same points.

    Returns
    -------
    dict
        name -> (M,) array, units in :data:`PROFILE_UNITS`: effective tension T
        and wall tension P (II.91.2), angles (deg), curvature |zeta_s| (rad/m),
        bending moment |M^xi xi + M^eta eta| (N*m), torque GI_p Omega^zeta (N*m),
        shear |Q|, seabed penetration, current speed.
    """
    scene, module = sp.scene, sp.module
    idx = StateRows(module)
    s = np.asarray(s, dtype=float)
    get = lambda n: w[idx[n]] if idx[n] is not None else np.zeros_like(s)  # noqa: E731
    if piece is None:
        prop = lambda fn: along(scene, s, fn)  # noqa: E731
    else:
        spec = scene_segment_of(sp, piece)
        prop = lambda fn: np.broadcast_to(np.asarray(fn(spec, (s - spec.s0) / spec.length), dtype=float),  # noqa: E731
                                          s.shape)

    def section(name):
        if sections is not None and piece is None:
            return sections[name]
        return prop(lambda seg, f: SECTION_PROPERTIES[name](sp, seg, f))
    y = get("y")
    out = {"s": s, "s_star": get("s_star"), "x": get("x"), "y": y, "z": get("z"), "T": get("T")}
    offset = prop(lambda seg, f: pressure_offset(scene, seg, f, np.interp(seg.s0 + f * seg.length, s, y)))
    out["P"] = out["T"] - offset
    out["strain"] = out["T"] / section("EA")        # e = T/EA (II.13, C.21)
    for n in ("phi", "theta", "psi"):
        out[f"{n}_deg"] = np.degrees(get(n))
    if idx["Omega_eta"] is not None:
        Ox, Oe = get("Omega_xi"), get("Omega_eta")
        EI_eta, EI_xi = section("EI_eta"), section("EI_xi")
        out["curvature"] = np.hypot(Ox, Oe)
        out["bending_moment"] = np.hypot(EI_xi * Ox, EI_eta * Oe)
        GI = section("GI_p")
        out["torque"] = GI * get("Omega_zeta")
        out["shear"] = np.hypot(get("Q_xi"), get("Q_eta"))
    else:
        out["curvature"] = _cable_curvature(sp, w, s, piece, slopes, idx)
        out["bending_moment"] = np.zeros_like(s)
        out["torque"] = np.zeros_like(s)
        out["shear"] = np.zeros_like(s)
    y_seabed = scene.environment.y_seabed
    out["penetration"] = np.maximum(y_seabed - y, 0.0) if y_seabed is not None else np.zeros_like(s)
    out["current"] = current_speed(scene, y)[0]
    if scene.plan_turn:
        _in_scene_axes(out, get, scene.plan_turn, idx["psi"] is not None)
    return out


def _cable_curvature(sp: SceneProblem, w: np.ndarray, s: np.ndarray, piece: int | None,
                     slopes: np.ndarray | None, idx: StateRows) -> np.ndarray:
    """A cable's curvature |zeta_s| = sqrt(theta_s^2 + cos^2(theta) phi_s^2) (M,) from the rhs rows
    (or the given ``slopes``), as :func:`quantities` has it."""
    module = sp.module
    if slopes is not None:
        f = np.asarray(slopes, dtype=float)
    elif piece is None:
        f = module.rhs(s, w, problem_params(sp.problem, sp.scene, s))
    else:
        f = module.rhs(s, w, segment_values(sp.problem.segments[piece], s, module.PARAMS,
                                            getattr(module, "PARAM_DEFAULTS", {})))
    phi_s = f[idx["phi"]]
    theta_s = f[idx["theta"]] if idx["theta"] is not None else 0.0
    theta = w[idx["theta"]] if idx["theta"] is not None else np.zeros_like(s)
    return np.sqrt(theta_s ** 2 + (np.cos(theta) * phi_s) ** 2)


def curvature(sp: SceneProblem, w: np.ndarray, s: np.ndarray, piece: int | None = None,
              slopes: np.ndarray | None = None) -> np.ndarray:
    """``quantities(sp, w, s, piece, slopes)["curvature"]`` (rad/m, (M,)) alone, the same values: what
    a time series reads at its points and touchdown every output, without the other quantities."""
    idx = StateRows(sp.module)
    if idx["Omega_eta"] is not None:
        return np.hypot(w[idx["Omega_xi"]] if idx["Omega_xi"] is not None else np.zeros_like(s), w[idx["Omega_eta"]])
    return _cable_curvature(sp, w, np.asarray(s, dtype=float), piece, slopes, idx)


def _in_scene_axes(out: dict, get, turn: float, has_psi: bool) -> None:
    """Positions and angles of a turned scene's model (:mod:`analysis.plan_turn`) in the scene's axes, in
    place; the model's own phi and theta are kept as ``model_phi_deg``, ``model_theta_deg`` (how near its
    angles' singularity it is).
    A cable has no psi (no section axes): its psi_deg stays 0."""
    out["x"], out["z"] = user_positions(out["x"], out["z"], turn)
    out["model_phi_deg"], out["model_theta_deg"] = out["phi_deg"], out["theta_deg"]
    phi, theta, psi = user_angles(get("phi"), get("theta"), get("psi"), turn)
    out["phi_deg"], out["theta_deg"] = np.degrees(phi), np.degrees(theta)
    if has_psi:
        out["psi_deg"] = np.degrees(psi)


def scene_segment_of(sp: SceneProblem, piece: int) -> SegmentSpec:
    """The scene segment that problem segment ``piece`` is (or is the part of)."""
    seg = sp.problem.segments[piece]
    mid = 0.5 * (seg.s0 + seg.s1)
    return sp.scene.segments[int(segment_index(sp.scene, np.array([mid]))[0])]


def profiles(sp: SceneProblem, sol, points: int) -> dict[str, np.ndarray]:
    """The quantities of :func:`quantities` on the output points (``points`` in s, plus the joins).

    The output grid decides only what is written and drawn; the numbers the
    summary reports come from the continuous solution (:func:`touchdown`,
    :func:`extreme`).

    Parameters
    ----------
    sp : SceneProblem
    sol : callable s (M,) -> (N, M)
        The solution (a :class:`~solvers.collocation.CollocationSolution`).
    points : int
    """
    s = profile_points(sp.scene, points)
    return quantities(sp, np.asarray(sol(s), dtype=float), s)


def _piece_quantity(sp: SceneProblem, sol: CollocationSolution, piece: int, name: str):
    """s (M,) -> the quantity ``name`` (M,) on problem segment ``piece``, from its own polynomials."""
    return lambda s: quantities(sp, np.asarray(sol.on_segment(piece, np.atleast_1d(s)), dtype=float),
                                np.atleast_1d(np.asarray(s, dtype=float)), piece)[name]


def zoom_maximum(fn, lo: float, hi: float, xtol: float) -> tuple[float, float]:
    """(where, value) of the largest value of ``fn`` (s (M,) -> (M,)) on [lo, hi], to ``xtol`` in s.

    Repeated looks: ``fn`` at :data:`EXTREME_LOOK` points, then the same between
    the best point's neighbours (16x narrower), until the bracket is below
    ``xtol``.  One vectorised call per look on the solution's own polynomials:
    fewer evaluations than a scalar Brent iteration, no assumption that the
    function is unimodal beyond one look's spacing, and no import of
    ``scipy.optimize`` on the command line's path (a fifth of its start-up).
    """
    best_s, best_v = lo, -math.inf
    for _ in range(ZOOM_MAX_LOOKS):
        x = np.linspace(lo, hi, EXTREME_LOOK)
        y = np.asarray(fn(x), dtype=float)
        i = int(np.argmax(y))
        if y[i] > best_v:
            best_s, best_v = float(x[i]), float(y[i])
        if hi - lo <= xtol:
            break
        lo, hi = float(x[max(i - 1, 0)]), float(x[min(i + 1, EXTREME_LOOK - 1)])
    return best_s, best_v


def zoom_root(fn, lo: float, hi: float, xtol: float) -> float:
    """The root of ``fn`` (s (M,) -> (M,)) between ``lo`` and ``hi``, where its sign differs, to ``xtol`` in s.

    Repeated looks as in :func:`zoom_maximum`: the first sign change among
    :data:`EXTREME_LOOK` points narrows the bracket 32x per vectorised call;
    the last bracket is closed by linear interpolation.
    """
    f_lo = float(np.asarray(fn(np.array([lo])), dtype=float)[0])
    f_hi = float(np.asarray(fn(np.array([hi])), dtype=float)[0])
    for _ in range(ZOOM_MAX_LOOKS):
        if hi - lo <= xtol or f_lo == 0.0 or f_hi == 0.0:
            break
        x = np.linspace(lo, hi, EXTREME_LOOK)
        y = np.asarray(fn(x), dtype=float)
        y[0], y[-1] = f_lo, f_hi
        k = int(np.argmax(np.sign(y[1:]) != np.sign(f_lo))) + 1      # first point past the sign change
        lo, hi, f_lo, f_hi = float(x[k - 1]), float(x[k]), float(y[k - 1]), float(y[k])
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    return lo - f_lo * (hi - lo) / (f_hi - f_lo)


def maximise(sol: CollocationSolution, quantity_on) -> tuple[float, float, int]:
    """(largest value, where, on which problem segment) of a function of the solution along the riser.

    ``quantity_on(piece)`` gives the function s (M,) -> (M,) on problem segment
    ``piece``, from that segment's own polynomials.  Three stages, each on the
    continuous solution:

    1. every segment is sampled at its collocation points (accurate to the
       solver's tolerance, and dense where the mesh adaptation found the
       solution varying; a segment's ends are samples too, so a quantity that
       jumps at a join, the moment where EI changes, has its one-sided extreme
       there);
    2. between the neighbours of each of the best :data:`EXTREME_CANDIDATES`
       samples (over all segments) it is evaluated at :data:`EXTREME_LOOK`
       points in one vectorised call, which decides which peak is highest
       when two are close;
    3. around the best of those it is maximised by :func:`zoom_maximum` to
       EXTREME_XTOL of the segment's length.
    """
    fns, samples = {}, []
    for piece in range(sol.n_segments):
        fn = fns[piece] = quantity_on(piece)
        pts = sol.segment_points(piece)
        vals = np.asarray(fn(pts), dtype=float)
        for j in np.argsort(vals)[::-1][:EXTREME_CANDIDATES]:
            samples.append((float(vals[j]), piece, float(pts[max(j - 1, 0)]), float(pts[min(j + 1, len(pts) - 1)]),
                            float(pts[j])))
    samples.sort(key=lambda c: -c[0])
    best_value, best_s, best_piece, lo, hi = -math.inf, math.nan, 0, 0.0, 0.0
    for value, piece, a, b, s_j in samples[:EXTREME_CANDIDATES]:
        if value > best_value:
            best_value, best_s, best_piece, lo, hi = value, s_j, piece, s_j, s_j
        if b > a:
            x = np.linspace(a, b, EXTREME_LOOK)
            y = np.asarray(fns[piece](x), dtype=float)
            i = int(np.argmax(y))
            if y[i] > best_value:
                best_value, best_s, best_piece = float(y[i]), float(x[i]), piece
                lo, hi = float(x[max(i - 1, 0)]), float(x[min(i + 1, EXTREME_LOOK - 1)])
    if hi > lo:
        a, b = sol.segment_bounds(best_piece)
        s_zoom, v_zoom = zoom_maximum(fns[best_piece], lo, hi, EXTREME_XTOL * max(b - a, np.finfo(float).tiny))
        if v_zoom > best_value:
            best_value, best_s = v_zoom, s_zoom
    return best_value, best_s, best_piece


def extreme(sp: SceneProblem, sol: CollocationSolution, name: str, largest: bool = True) -> dict:
    """The largest (or least) value of the quantity ``name`` (:func:`quantities`) along the riser, and where,
    from the continuous solution (:func:`maximise`).

    Returns
    -------
    dict
        ``value`` (the quantity's unit), ``s`` (m), ``y`` (m) and ``x``, ``z`` (m).
    """
    sign = 1.0 if largest else -1.0
    value, s_at, piece = maximise(sol, lambda k: (lambda s: sign * _piece_quantity(sp, sol, k, name)(s)))
    w = np.asarray(sol.on_segment(piece, np.array([s_at])), dtype=float)
    q = quantities(sp, w, np.array([s_at]), piece)
    return {"value": sign * value, "s": s_at, "y": float(q["y"][0]), "x": float(q["x"][0]), "z": float(q["z"][0])}


def lateral_deflection(sp: SceneProblem, sol: CollocationSolution) -> float:
    """The largest distance (m) of the centreline from the chord joining its ends, from the continuous solution.

    Planar: signed (positive to the left of the chord from the bottom end to the
    top end, in the x-y plane), so that the two halves of a pitchfork are told
    apart; 3-D: the distance, >= 0.  Maximised as :func:`maximise` does.
    """
    idx = StateRows(sp.module)
    L = sp.scene.length

    def position(piece, s):
        w = np.asarray(sol.on_segment(piece, np.atleast_1d(s)), dtype=float)
        return np.stack([w[idx[c]] if idx[c] is not None else np.zeros(w.shape[1]) for c in "xyz"])

    r0, r1 = position(0, 0.0)[:, 0], position(sol.n_segments - 1, L)[:, 0]
    chord = r1 - r0
    length = float(np.linalg.norm(chord))
    t = chord / length if length > 0.0 else None

    def distance(piece, s):
        rel = position(piece, s) - r0[:, None]
        if t is None:
            return np.linalg.norm(rel, axis=0)
        if sp.shape.planar:
            return t[0] * rel[1] - t[1] * rel[0]               # z-component of t x rel
        return np.linalg.norm(rel - t[:, None] * (t @ rel)[None, :], axis=0)

    value, s_at, piece = maximise(sol, lambda k: (lambda s: np.abs(distance(k, s))))
    return float(distance(piece, np.array([s_at]))[0]) if (t is not None and sp.shape.planar) else float(value)


def touchdown_location(sp: SceneProblem, sol: CollocationSolution) -> tuple[int, float] | None:
    """(piece, s) of the touchdown: where the penetration of the seabed vanishes beyond the last
    contact; None without a seabed or without contact.

    Contact is y < y_seabed (the linear seabed pushes back only when
    penetrated).  The last collocation point in contact (from the bottom) and
    the next one bracket the root of y(s) - y_seabed on the solution's own
    polynomials, found by :func:`zoom_root` to TOUCHDOWN_XTOL of the riser length
    (far below the solution's accuracy, which the solver's tolerance sets).
    """
    scene = sp.scene
    y_b = scene.environment.y_seabed
    if y_b is None or scene.environment.seabed_stiffness is None:
        return None
    iy = StateRows(sp.module)["y"]
    last = None
    for piece in range(sol.n_segments):
        pts = sol.segment_points(piece)
        depth = np.asarray(sol.on_segment(piece, pts, [iy]), dtype=float)[0] - y_b
        inside = np.nonzero(depth < 0.0)[0]
        if inside.size:
            last = (piece, pts, depth, int(inside[-1]))
    if last is None:
        return None
    piece, pts, depth, i = last
    if i + 1 < len(pts):
        height = lambda x: np.asarray(sol.on_segment(piece, x, [iy]), dtype=float)[0] - y_b  # noqa: E731
        s_td = zoom_root(height, float(pts[i]), float(pts[i + 1]), TOUCHDOWN_XTOL * scene.length) \
            if depth[i + 1] > 0.0 else float(pts[i + 1])
    else:
        s_td = float(pts[i])
    return piece, float(s_td)


def touchdown(sp: SceneProblem, sol: CollocationSolution) -> dict | None:
    """The touchdown (:func:`touchdown_location`), or None.

    Returns
    -------
    dict or None
        ``s``, ``x``, ``z`` (m), ``T`` (N) at the touchdown and
        ``max_penetration`` (m, the deepest point, :func:`extreme`).
    """
    where = touchdown_location(sp, sol)
    if where is None:
        return None
    piece, s_td = where
    w = np.asarray(sol.on_segment(piece, np.array([s_td])), dtype=float)
    q = quantities(sp, w, np.array([s_td]), piece)
    deepest = extreme(sp, sol, "penetration")
    return {"s": float(s_td), "x": float(q["x"][0]), "z": float(q["z"][0]), "T": float(q["T"][0]),
            "max_penetration": float(deepest["value"])}


def from_vertical_deg(prof: Mapping[str, np.ndarray], i: int) -> float:
    """Angle (deg) of the tangent at output point i from the vertical: t_y = cos(theta) sin(phi) (II.15)."""
    phi, theta = math.radians(prof["phi_deg"][i]), math.radians(prof["theta_deg"][i])
    t_y = math.cos(theta) * math.sin(phi)
    return float(math.degrees(math.acos(max(-1.0, min(1.0, t_y)))))


def end_angles(prof: Mapping[str, np.ndarray], i: int) -> dict:
    """phi, theta and the angle from the vertical (deg) at output point i (0 or -1: an end).

    phi and theta are given in [-180, 180]: along s the solution's angles are continuous and
    may wind past +-180 deg (a riser leaving its anchor towards -x starts at phi = -180 deg and,
    rising, ends near -270 deg), which is the same tangent (II.15) as the angle 360 deg on.
    """
    return {"phi_deg": math.remainder(float(prof["phi_deg"][i]), 360.0),
            "theta_deg": math.remainder(float(prof["theta_deg"][i]), 360.0),
            "from_vertical_deg": from_vertical_deg(prof, i)}


def end_heights(scene: Scene, y: float) -> dict:
    """Where an end at elevation ``y`` (m) sits: ``above_seabed_m`` and ``below_surface_m`` (NaN in air)."""
    env = scene.environment
    if not env.in_water:
        return {"above_seabed_m": math.nan, "below_surface_m": math.nan}
    return {"above_seabed_m": float(y - env.y_seabed), "below_surface_m": float(env.h_w - y)}


def _where(found: dict) -> dict:
    """value, s, y of an extreme (what the summary prints)."""
    return {"value": found["value"], "s": found["s"], "y": found["y"]}


def summary(sp: SceneProblem, result: StaticResult, prof: Mapping[str, np.ndarray] | None,
            refreshes: int = 0) -> dict:
    """The headline numbers of a solved scene (floats, strs, dicts: what ``riser solve --json`` prints).

    A number the solver could not compute is NaN; JSON writes it as null
    (:mod:`analysis.jsonio`).
    """
    residual = max(result.residual) if result.residual is not None else float("nan")
    out = {
        "scene": sp.scene.name,
        "variant": sp.variant,
        "n_states": len(sp.module.STATES),
        "status": int(result.status),
        "message": result.message,
        "success": bool(result.success),
        "residual": float(residual),
        "error_estimate": float(result.error_estimate),
        "n_nodes": int(result.n_nodes),
        "newton_iterations": int(result.niter),
        "refreshes": int(refreshes),
        "wall_time_s": float(result.wall_time),
        "initial_guess": sp.estimate.method,
        "cable": bool(sp.shape.cable),
        "plan_turn_deg": sp.scene.plan_turn,
    }
    if prof is None or not result.success:
        return out
    out["ends"] = {
        "bottom": {"T_N": float(prof["T"][0]), "P_N": float(prof["P"][0]), **end_angles(prof, 0),
                   "position_m": [float(prof[c][0]) for c in "xyz"], **end_heights(sp.scene, float(prof["y"][0]))},
        "top": {"T_N": float(prof["T"][-1]), "P_N": float(prof["P"][-1]), **end_angles(prof, -1),
                "position_m": [float(prof[c][-1]) for c in "xyz"], **end_heights(sp.scene, float(prof["y"][-1]))},
    }
    sol = result.sol
    out["touchdown"] = touchdown(sp, sol)
    out["max_curvature"] = _where(extreme(sp, sol, "curvature"))
    out["max_bending_moment"] = _where(extreme(sp, sol, "bending_moment"))
    out["min_effective_tension"] = _where(extreme(sp, sol, "T", largest=False))
    out["max_effective_tension"] = _where(extreme(sp, sol, "T"))
    return out
