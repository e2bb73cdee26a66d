"""A first shape of the centreline: the elastic catenary, a piecewise catenary, or a straight line.

:func:`centreline_estimate` picks, from the scene alone: the elastic catenary
of :mod:`solvers.catenary` (uniform weight, with its touchdown on a seabed), a
piecewise catenary (weights that differ between segments, buoyancy sections),
or a straight line when the riser is taut or an end is free; optionally bowed,
and settled into the seabed by its static penetration.  The states of the
model follow from it in :mod:`analysis.initial_states`.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from solvers import catenary, roots

from .grid import along, cumulative, guess_grid
from .loads import effective_weight, wall_end_offset
from .scene import Scene


#: A chord longer than (1 - TAUT_FRACTION) L is taut: the catenary degenerates
#: (H -> infinity) and a straight line is the better guess.
TAUT_FRACTION = 1e-3


#: Smallest 1 + e of a straight guess stretched by its tension (a guess compressed
#: to nothing would fold the line onto a point; Newton corrects a guess, not a fold).
STRETCH_FLOOR = 0.5


#: Residual of the piecewise catenary's end position accepted, relative to L
#: (a guess only needs to be close; 1e-6 L is far below what Newton corrects).
CATENARY_RTOL = 1e-6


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


def _top_point_estimate(scene: Scene, length: float | None = None) -> tuple[np.ndarray, str]:
    """The top end's position, with free components filled in so that the chord is ``length`` (m; default L)."""
    L = scene.length if length is None else length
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
    W = along(scene, s, lambda seg, f: effective_weight(scene, seg, f, submerged=scene.environment.in_water))
    climb = cumulative(W * t[1], s)  # T(s) - T(0)
    top, bottom = scene.top, scene.bottom
    if any(p is None for p in top.position):
        T_top = float(np.dot(top.force, t))
        if top.force_on == "wall":
            seg = scene.segments[-1]
            T_top += float(wall_end_offset(scene, seg, 1.0, chord * t[1]))
        return T_top - climb[-1] + climb, "top force"
    if any(p is None for p in bottom.position):
        T_bottom = -float(np.dot(bottom.force, t))
        return T_bottom + climb, "bottom force"
    EA = along(scene, s, lambda seg, f: seg.EA.at(f))
    mid = np.interp(0.5 * scene.length, s, climb)
    w_normal = abs(float(np.mean(W))) * math.hypot(t[0], t[2])
    T_mid = sagged_chord_tension(scene.length, chord, float(np.mean(EA)), w_normal)
    return T_mid + climb - mid, "stretch and sag of the chord"


def sagged_chord_tension(length: float, chord: float, EA: float, w_normal: float) -> float:
    """The tension H (N) of a shallow elastic cable of ``length`` (m) between points ``chord`` (m)
    apart under the load ``w_normal`` (N/m) across the chord: the parabola's extra length (Irvine,
    *Cable Structures*, 1981, 2.1) L (1 + H/EA) - S = w_n^2 S^3 / (24 H^2), whose left side grows
    with H and right side falls, so it has one root.  Without a load across the chord it is the
    stretch alone, EA max(S/L - 1, 0).  Why not the stretch alone: a taut chord a little shorter
    than the riser has no stretch, and a straight guess with T = 0 leaves a cable's equations (1/T)
    undefined; the sag's tension is the one that holds it."""
    if not (w_normal > 0.0 and chord > 0.0):
        return EA * max(chord / length - 1.0, 0.0)

    def excess(H):
        return length * (1.0 + H / EA) - chord - w_normal ** 2 * chord ** 3 / (24.0 * H ** 2)

    low = high = w_normal * chord
    while excess(low) > 0.0:
        low *= 0.1
    while excess(high) < 0.0:
        high *= 10.0
    return roots.brentq(excess, low, high, rtol=1e-10)


def _straight(scene: Scene, s: np.ndarray, why: str) -> CentrelineEstimate:
    """A straight line to the top; in water with a free top component, stretched by its tension (T = EA e, C.21).

    Why the stretch: a free top goes where the stretched riser reaches, and in
    water the shape-dependent loads are read from the guess -- a tensioned
    riser whose length equals the water depth pokes its top through the sea
    surface only once stretched, and a guess ending exactly at the surface
    leaves the switch of B* (II.8) inside the last interval, where Newton's
    first step cannot descend.  In air nothing depends on the shape, and a
    compressed column's guess stays the unshortened line its continuations
    start from.
    """
    top, how = _top_point_estimate(scene)
    chord = float(np.linalg.norm(top))
    t = top / chord if chord > 0 else np.array([0.0, 1.0, 0.0])
    T, t_how = _tension_along_line(scene, s, t, chord)
    fraction = s / scene.length
    if scene.environment.in_water and any(p is None for p in scene.top.position):
        EA = along(scene, s, lambda seg, f: seg.EA.at(f))
        # 1 + e kept positive: a guess compressed beyond EA is no shape (Newton corrects the rest)
        stretched = cumulative(np.maximum(1.0 + T / EA, STRETCH_FLOOR), s)
        top, how = _top_point_estimate(scene, float(stretched[-1]))
        fraction = stretched / stretched[-1]
        how += ", stretched by T/EA"
    r = np.outer(fraction, top)
    return CentrelineEstimate(s, r[:, 0], r[:, 1], r[:, 2], T, "straight line",
                              f"{why}; {how}; tension from the {t_how}")


def _piecewise_catenary(scene: Scene, s: np.ndarray, w: np.ndarray, EA: np.ndarray, span: float, rise: float,
                        grounded: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(x, y, T) of a cable with weight w(s) (N/m, any sign) between (0, 0) and (span, rise).

    V(s) = V_A + int_0^s w: the vertical force; T = sqrt(H^2 + V^2); the
    tangent makes atan2(V, H) with the horizontal; positions integrate
    (1 + T/EA) times it.  With ``grounded`` the part before V first reaches 0
    lies on the seabed (y = 0, tension H).  (H, V_A) by Newton's method on the
    end position (:func:`solvers.roots.newton_system`) from a few starts; None
    when none converges.
    """
    W = cumulative(w, s)
    L = s[-1]
    scale = max(float(np.mean(np.abs(w))) * L, 1.0)

    def shape(params):
        H = float(np.exp(params[0])) * scale   # inf (not an OverflowError) at a runaway start: that start fails
        V = params[1] * scale + W
        if grounded:
            first = np.argmax(V >= 0.0) if (V >= 0.0).any() else len(V) - 1
            V = np.where(np.arange(len(V)) < first, 0.0, V)
        T = np.hypot(H, V)
        stretch = 1.0 + T / EA
        x = cumulative(stretch * H / T, s)
        y = cumulative(stretch * V / T, s)
        return x, y, T

    def miss(params):
        x, y, _ = shape(params)
        return [(x[-1] - span) / L, (y[-1] - rise) / L]

    best = None
    for log_h in (0.0, -2.0, 2.0):  # a few starts: H from 0.1 to 10 times the total weight
        # V_A of a uniform cable with this H whose chord has the ends' slope: the
        # vertical force is then symmetric about mid-length (any sign of w).
        v0 = (-0.5 * W[-1] + math.exp(log_h) * scale * rise / span) / scale
        with np.errstate(all="ignore"):   # a huge H at a start overflows: that start fails
            found = roots.newton_system(miss, [log_h, v0])
        if not math.isfinite(found.residual):
            continue
        if best is None or found.residual < best.residual:
            best = found
        if best.residual < CATENARY_RTOL:
            break
    if best is None or best.residual > CATENARY_RTOL:
        return None
    return shape(best.x)


def _catenary(scene: Scene, s: np.ndarray, top: np.ndarray) -> CentrelineEstimate | None:
    """The cable through both (fixed) ends in their vertical plane, or None when there is none."""
    span = math.hypot(top[0], top[2])
    rise = float(top[1])
    azimuth = math.atan2(top[2], top[0])
    env = scene.environment
    grounded = env.seabed_stiffness is not None and env.bottom_height_above_seabed == 0.0
    weights = [effective_weight(scene, seg, 0.5, submerged=env.in_water) for seg in scene.segments]
    uniform = all(not seg.varies for seg in scene.segments) and max(weights) == min(weights)
    EA = along(scene, s, lambda seg, f: seg.EA.at(f))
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
        w = along(scene, s, lambda seg, f: effective_weight(scene, seg, f, submerged=env.in_water))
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
    W = along(scene, est.s, lambda seg, f: effective_weight(scene, seg, f))
    depth = np.maximum(W, 0.0) / env.seabed_stiffness
    height = est.y - env.y_seabed
    blend = np.where(height < depth, env.y_seabed - depth + 2.0 * np.maximum(height, 0.0), est.y)
    y = np.where(height < depth, np.minimum(blend, est.y), est.y)
    y[0], y[-1] = est.y[0], est.y[-1]  # the ends keep their prescribed elevations
    return dataclasses.replace(est, y=y, note=est.note + "; grounded part sunk by W/k")


def _force_text(scene: Scene) -> str:
    return f"{max(abs(f) for f in (scene.top.force[0], scene.top.force[2])):.6g} N"


def top_from_horizontal_force(scene: Scene) -> np.ndarray | None:
    """Where a top end held by a horizontal force H (its one free horizontal coordinate) sits on the
    inextensible catenary of the riser's mean weight w, or None when that is not the scene.

    a = H / w.  With the bottom end on a seabed and the suspended length
    sqrt(h^2 + 2 a h) (h the top's height above the bottom) at most L, the rest
    lies on the seabed and the span is L - sqrt(h^2 + 2 a h) + a acosh(1 + h / a);
    otherwise the catenary through both ends has the span X of
    2 a sinh(X / 2a) = sqrt(L^2 - h^2).  Why: for such a scene the straight line
    the estimate falls back to knows nothing of the sag, and Newton from it did
    not converge (a steel catenary held by 300 kN; a 4500 m mooring cable by 650 kN).
    """
    top, bottom = scene.top, scene.bottom
    free = [i for i in range(3) if top.position[i] is None]
    if len(free) != 1 or free[0] == 1 or any(p is None for p in bottom.position):
        return None
    i = free[0]
    H, L, env = float(top.force[i]), scene.length, scene.environment
    w = float(np.mean(along(scene, guess_grid(scene), lambda seg, f: effective_weight(
        scene, seg, f, submerged=env.in_water))))
    h = float(top.position[1]) - float(bottom.position[1])
    other = 2 - i if i != 1 else 0
    if H <= 0.0 or w <= 0.0 or abs(h) >= L or abs(float(top.position[other]) - float(bottom.position[other])) > 0.0:
        return None
    a = H / w
    grounded = env.seabed_stiffness is not None and env.bottom_height_above_seabed == 0.0 and h > 0.0
    hanging = math.sqrt(h * h + 2.0 * a * h) if h > 0.0 else math.inf
    if grounded and hanging <= L:
        span = L - hanging + a * math.acosh(1.0 + h / a)
    else:
        span = 2.0 * a * math.asinh(math.sqrt(L * L - h * h) / (2.0 * a))
    pos = np.array([float(p) if p is not None else 0.0 for p in top.position])
    pos[i] = float(bottom.position[i]) + span
    return pos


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
        held = top_from_horizontal_force(scene)
        est = _catenary(scene, s, held) if held is not None else None
        if est is not None:
            est = dataclasses.replace(est, note=f"the top's free coordinate where its horizontal force "
                                                f"{_force_text(scene)} holds the catenary")
        else:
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
