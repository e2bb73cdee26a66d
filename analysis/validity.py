"""Where a solved scene lies outside the model's validity, said in words (the summary's ``warnings``).

The seed's model is small-strain (assumption 3: T = EA e, and II.2 drops the
stretch e in the moment balance), its cable equations hold for a cable in
tension, its Euler angles are singular at theta = +-pi/2 (II.48, II.50), and
the scene's data (a current profile) cover only the depths they list.  A
solution that leaves any of these is still reported, with a warning that names
the quantity, its value and where.  Three pure functions: :func:`scene_warnings`
(from the scene alone), :func:`solution_warnings` (from the continuous
solution, through :mod:`analysis.quantities`) and :func:`failure_warnings` (why
a solve that failed may have had no solution to find).
"""
from __future__ import annotations


import math

import numpy as np

from solvers.collocation import CollocationSolution, StaticStatus

from .guess import TAUT_FRACTION, centreline_estimate
from .loads import contents_head, effective_weight, external_pressure, inner_area, outer_area
from .quantities import extreme, lateral_deflection, maximise, quantities
from .plan_turn import Z_POINTING_DEG, chord_heading, closest_to_z
from .scene import Scene
from .setup import SceneProblem
from .shape import StateRows, model_shape

#: Largest strain |T/EA| the small-strain model is trusted to: its neglected terms are
#: O(e) relative (II.2 drops e zeta x F'), so beyond 1 % they exceed 1 % of what they
#: change.  (Steel yields near 0.2 %; the limit is the model's, not the material's.)
STRAIN_LIMIT = 0.01
#: |cos theta| below this is near the Euler-angle singularity: the angle rates of
#: II.48 and II.50 are amplified by more than 1e3 (the solver stops at 1e-8).
EULER_COS_WARN = 1e-3
#: A cable (EI = 0) is in compression when its least tension is below -this x its largest
#: |T|: the solver's default tolerance, under which a sign is round-off.
CABLE_COMPRESSION_RTOL = 1e-6
#: An end this far above the sea surface (the larger of the two) is unusual enough to be
#: a unit slip in the water depth: a riser hangs from a porch below the surface or a
#: tensioner a few tens of metres above it.
ABOVE_SURFACE_WARN_M, ABOVE_SURFACE_WARN_FRACTION = 50.0, 0.1
#: A riser this far below the seabed (fraction of L) where the model has no seabed goes through it:
#: ten times the collocation tolerance's share of a position (1e-6 L by default), so that a
#: bottom end resting on the seabed (y = 0 to round-off) is not taken for it.
SEABED_BREACH_FRACTION = 1e-5
#: The rod's compressed stretch is taken to buckle when its largest compression exceeds this
#: fraction of pi^2 EI / L_c^2 (the Euler load of the stretch pinned at both ends, L_c its
#: length): the warning says "may" -- a clamped stretch holds up to 4x that, a free one 1/4 --
#: so that a column loaded beyond its first critical load is not reported as if the straight
#: shape were the answer (the statics find it, unstable).
EULER_WARN_FRACTION = 1.0
#: Samples of T along the riser that delimit the compressed stretch (its length to L / 2000).
COMPRESSION_SAMPLES = 2001
#: ... and only a (nearly) straight shape is the suspect: one within this fraction of the compressed
#: length of its chord.  A buckled (post-critical) shape bows by ~2 k / sqrt(P / EI), several
#: per cent of the length a few per cent beyond the critical load, and is the stable answer.
STRAIGHT_FRACTION = 1e-2
#: The riser must reach this much deeper than a current profile's last point (m) for the
#: profile to count as extrapolated (its speed is held constant below that point).
CURRENT_DEPTH_MARGIN = 1.0




def scene_warnings(scene: Scene) -> list[str]:
    """Warnings from the scene alone: a fixed end far above the sea surface, a 3-D riser whose first
    shape points along z (:func:`z_pointing_warnings`)."""
    env = scene.environment
    out = z_pointing_warnings(scene)
    if not env.in_water:
        return out
    for end in scene.ends:
        y = end.position[1]
        if y is not None:
            out.extend(_above_surface(scene, end.which, y, ""))
    return out


def _above_surface(scene: Scene, which: str, y: float, how: str) -> list[str]:
    """An end at elevation y (m) more than max(ABOVE_SURFACE_WARN_M, ABOVE_SURFACE_WARN_FRACTION x the
    depth) above the sea surface: a water depth in km?  ``how``: words after "end" (a free end's)."""
    env = scene.environment
    limit = max(ABOVE_SURFACE_WARN_M, ABOVE_SURFACE_WARN_FRACTION * env.water_depth)
    if y - env.h_w <= limit:
        return []
    return [f"the {which} end{how} is {y - env.h_w:.6g} m above the sea surface (h_w = {env.h_w:g} m, "
            f"water_depth = {env.water_depth:g} m): is the water depth in metres?"]


def _free_end_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """An end free in y (a tensioner's top) that the solution holds far above the sea surface, as
    :func:`scene_warnings` says of a fixed one."""
    scene = sp.scene
    if not scene.environment.in_water:
        return []
    iy = StateRows(sp.module)["y"]
    out = []
    for end, s in ((scene.bottom, 0.0), (scene.top, scene.length)):
        if end.position[1] is None:
            y = float(np.asarray(sol(np.array([s])), dtype=float)[iy][0])
            out.extend(_above_surface(scene, end.which, y, " (free in y)"))
    return out


def z_pointing_warnings(scene: Scene) -> list[str]:
    """A 3-D scene whose first shape still has a tangent within :data:`analysis.plan_turn.Z_POINTING_DEG`
    of the z axis in the axes it is solved in: the Euler angles of II.14 are singular along z (II.48,
    II.50 divide by cos theta), so the solve may stop there or converge to a spurious branch.  A scene
    running nearer z than x is solved turned (:func:`analysis.plan_turn.working_scene`); this
    is said of one that points along z even so (of a turned scene: along the scene's x as well), or
    of a scene an analysis does not turn."""
    if model_shape(scene).planar:
        return []
    angle, s_at = closest_to_z(scene)
    if angle >= Z_POINTING_DEG:
        return []
    axis = (f"the z axis of the axes it is solved in (turned {scene.plan_turn:.6g} deg about the vertical)"
            if scene.plan_turn else "the z axis")
    return [f"the riser's first shape ({centreline_estimate(scene).method}) points {angle:.3g} deg from {axis} "
            f"at s = {s_at:.6g} m, where the 3-D Euler angles are singular (II.48, II.50 divide by cos theta): the "
            f"solve may stop there or converge to a spurious branch"]


def _turn_advice(scene: Scene) -> str:
    """How to turn a scene about the vertical so that x runs along its chord's plan direction b."""
    heading = chord_heading(scene)
    return (f"turn the scene about the vertical so that x points along the riser's plan (its chord is "
            f"{heading:.4g} deg from x towards z: x' = x cos b + z sin b, z' = z cos b - x sin b and every "
            f"direction_deg, heading_deg less b, b = {heading:.4g} deg)")


#: A failed 3-D solve stopped at the Euler-angle singularity is told to turn the scene about the
#: vertical when its chord runs more than this far (deg) from the x axis: the singularity lies along z,
#: and the Newton steps from a first shape whose tangents turn far from x (a lazy wave whose plane runs
#: 55 deg from x: theta -55 deg on the seabed) cross it although the solution does not come near it;
#: the same scene with x along its chord solves.  Measured on the lazy wave turned about the vertical:
#: solved at 40, 45 and 50 deg, failed so at 55 and 60; nearer x the iterates that reach theta = 90 deg
#: have diverged for another reason (a slender rod's unresolved layers did so at 30 deg), which a turn
#: does not cure.
TURN_ADVICE_DEG = 45.0


def _singularity_failure_warnings(scene: Scene, status) -> list[str]:
    """A 3-D solve that failed at the Euler-angle singularity, its chord far from the x axis: the
    singularity is the angles' (along z), which the iterates reached, not necessarily the riser's, and a
    turn about the vertical (the physics is invariant) moves it away from the riser's plan."""
    if status != StaticStatus.EULER_SINGULARITY or model_shape(scene).planar or z_pointing_warnings(scene):
        return []   # (a first shape along z has had the advice before the solve)
    heading = chord_heading(scene)
    if abs(math.sin(math.radians(heading))) <= math.sin(math.radians(TURN_ADVICE_DEG)):
        return []
    return [f"the solver's iterates crossed the Euler-angle singularity (theta = +-90 deg, a tangent along "
            f"z: II.48, II.50 divide by cos theta), which belongs to the angles, not to the riser, and lies "
            f"nearer a riser whose plan runs far from x; the same scene turned may solve: "
            + _turn_advice(scene)]


def _bending_strain_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """The outer fibre's bending strain kappa D_o / 2 at the largest curvature beyond STRAIN_LIMIT: the
    rod's small-strain assumption (seed assumption 3) holds for the fibres as for the axis."""
    bent = extreme(sp, sol, "curvature")
    seg = next((g for g in sp.scene.segments if g.s0 <= bent["s"] <= g.s1), sp.scene.segments[-1])
    fibre = bent["value"] * float(seg.outer_diameter.at((bent["s"] - seg.s0) / seg.length)) / 2.0
    if fibre <= STRAIN_LIMIT:
        return []
    return [f"the bending strain kappa D_o/2 of the outer fibre reaches {fibre:.3g} at s = {bent['s']:.6g} m "
            f"(curvature {bent['value']:.4g} rad/m), beyond the small-strain model's {STRAIN_LIMIT:g} (seed "
            f"assumption 3); a steel pipe yields near 0.002"]


def solution_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """Warnings from the continuous solution: strain, a cable in compression, the Euler-angle singularity,
    a current profile read beyond its data."""
    out = []
    stretched, squeezed = extreme(sp, sol, "strain"), extreme(sp, sol, "strain", largest=False)
    strain = stretched if abs(stretched["value"]) >= abs(squeezed["value"]) else squeezed
    if abs(strain["value"]) > STRAIN_LIMIT:
        out.append(f"the strain T/EA reaches {strain['value']:.3g} at s = {strain['s']:.6g} m, beyond the "
                   f"small-strain model's {STRAIN_LIMIT:g} (T = EA e, seed assumption 3)")
    if not sp.shape.cable:
        out.extend(_bending_strain_warnings(sp, sol))
    if sp.shape.cable:
        least, largest = extreme(sp, sol, "T", largest=False), extreme(sp, sol, "T")
        scale = max(abs(least["value"]), abs(largest["value"]))
        if least["value"] < -CABLE_COMPRESSION_RTOL * scale:
            out.append(f"the cable (EI = 0) is in compression: T = {least['value']:.6g} N at s = {least['s']:.6g} m "
                       f"(a cable cannot carry it; give the line a bending stiffness)")
            # a line too long to lie and hang has only such compressed solutions: say why
            out.extend(_folding_warnings(sp.scene, solved=True))
    idx = StateRows(sp.module)
    if idx["theta"] is not None:
        closest, s_at, _ = maximise(sol, lambda k: (lambda s: -np.abs(np.cos(
            np.asarray(sol.on_segment(k, np.atleast_1d(s)), dtype=float)[idx["theta"]]))))
        if -closest < EULER_COS_WARN:
            out.append(f"the tangent comes within |cos theta| = {-closest:.2e} of the Euler-angle singularity at "
                       f"s = {s_at:.6g} m (II.48, II.50 divide by cos theta): turn the x-z axes")
    out.extend(_current_warnings(sp, sol))
    out.extend(_free_end_warnings(sp, sol))
    out.extend(_seabed_warnings(sp, sol))
    if not sp.shape.cable:
        out.extend(_compression_warnings(sp, sol))
    out.extend(_flow_flux_warnings(sp, sol))
    out.extend(_poisson_warnings(sp, sol))
    return out


#: With both ends held in position, the internal flow's momentum flux rho_i c^2 A_i may be at most
#: this fraction of the largest |T|.  The tension-strain law (C.19-C.21) drops it (rho_i c^2 <<
#: p_i): where an end force sets the tension that only moves the stretch, by rho_i c^2 A_i / EA
#: (a cantilever and a pipe free to slide at one end diverge and flutter at Paidoussis's speeds);
#: where the ends hold the stretch it is an error of rho_i c^2 A_i in T itself, a wall tension that
#: cancels the flow's destabilising term (a pinned-pinned pipe held at both ends was found stable
#: at 1.3 x the divergence speed u = pi).  1 %: the small-strain limit's share.
FLOW_FLUX_FRACTION = 0.01


def _both_ends_held(scene: Scene) -> bool:
    """Every position component of both ends is fixed (the riser's length is held between them)."""
    return all(c is not None for end in (scene.top, scene.bottom) for c in end.position)


def _flow_flux_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """The momentum flux rho_i c^2 A_i of a riser held at both ends beyond FLOW_FLUX_FRACTION of the
    largest |T| (App. C's neglect, :data:`FLOW_FLUX_FRACTION`)."""
    scene = sp.scene
    con = scene.contents
    if con.flow_speed == 0.0 or con.density == 0.0 or not _both_ends_held(scene):
        return []
    flux = max(con.density * con.flow_speed ** 2 * inner_area(seg) for seg in scene.segments)
    largest, least = extreme(sp, sol, "T"), extreme(sp, sol, "T", largest=False)
    scale = max(abs(largest["value"]), abs(least["value"]))
    if flux <= FLOW_FLUX_FRACTION * scale:
        return []
    return [f"the internal flow's momentum flux rho_i c^2 A_i = {flux:.4g} N, beside a largest |T| of {scale:.4g} N, "
            f"with both ends held in position: the tension-strain law "
            f"(C.19-C.21) drops it (rho_i c^2 << p_i), here an error in T itself: the tension, and the flow's "
            f"buckling (divergence), are not the model's to give"]


#: With both ends held in position, the tension C.20 would add, (1 - 2 nu)(p_o A_o - p_i A_i) (nu the
#: segments' ``poisson_ratio``; C.21, the model's law, takes nu = 1/2), may change T by at most this
#: fraction of the largest |T|.  1 %: the small-strain limit's share, as for the flow's flux.
POISSON_FRACTION = 0.01
#: Samples along s of the held riser's pressure term and stretch (the term to L / 2000).
POISSON_SAMPLES = 2001


def _poisson_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """A riser held at both ends whose T the pressures' Poisson term of C.20 would change (POISSON_FRACTION).

    C.20 (App. C) is T = EA e + (1 - 2 nu)(p_o A_o - p_i A_i); the model's C.21 drops the second term
    (nu = 1/2, the seed's choice).  Where an end force sets T that only moves the stretch; where both
    ends are held, the stretch is held and T itself changes: on a straight riser by the term's mean
    along s weighted by 1/EA (integral of e = (T - term)/EA fixed by the ends), so that a straight
    pinned-pinned steel pipe (nu = 0.3) held at both ends goes into compression 0.4 p A_i under an
    overpressure p, and buckles at 0.4 p A_i = pi^2 EI / L^2, where the model has T unchanged and the
    pipe stable at any p.  A sagging riser takes a change of length in its sag more than in its
    stretch: the term's share of T is that of the stretch's compliance L/EA in the compliance
    L/EA + 2 Delta/T_mean of a shallow cable (Delta = s*(L) - chord, d Delta / dT = -2 Delta / T of
    the parabola, Irvine ch. 2), nearly nothing on a catenary riser.
    """
    scene = sp.scene
    if not _both_ends_held(scene) or all(seg.poisson_ratio == 0.5 for seg in scene.segments):
        return []
    con = scene.contents
    s = np.linspace(0.0, scene.length, POISSON_SAMPLES)
    q = quantities(sp, np.asarray(sol(s), dtype=float), s)
    y, T = np.asarray(q["y"], dtype=float), np.asarray(q["T"], dtype=float)
    term, compliance = np.empty_like(s), np.empty_like(s)
    for seg in scene.segments:
        on = (s >= seg.s0) & (s <= seg.s1)
        f = (s[on] - seg.s0) / seg.length
        p_o, p_i = external_pressure(scene, y[on]), con.overpressure + contents_head(scene, y[on])
        term[on] = (1.0 - 2.0 * seg.poisson_ratio) * (p_o * outer_area(seg, f) - p_i * inner_area(seg))
        compliance[on] = 1.0 / np.asarray(seg.EA.at(f), dtype=float)
    shift = float(np.trapezoid(term * compliance, s) / np.trapezoid(compliance, s))
    ends = [np.asarray(v, dtype=float) for v in (q["x"][[0, -1]], y[[0, -1]],
                                                   q["z"][[0, -1]] if "z" in q else np.zeros(2))]
    chord = float(np.sqrt(sum((v[1] - v[0]) ** 2 for v in ends)))
    sag = max(float(q["s_star"][-1]) - chord, 0.0)
    stretch = float(np.trapezoid(compliance, s))
    mean_T = float(np.mean(np.abs(T)))
    share = stretch / (stretch + 2.0 * sag / mean_T) if mean_T > 0.0 else (1.0 if sag == 0.0 else 0.0)
    scale = float(np.max(np.abs(T)))
    if abs(shift) * share <= POISSON_FRACTION * scale:
        return []
    nus = sorted({seg.poisson_ratio for seg in scene.segments})
    return [f"both ends are held in position and poisson_ratio = {', '.join(f'{v:g}' for v in nus)}: C.20's pressure term "
            f"(1 - 2 nu)(p_o A_o - p_i A_i), which the model's T = EA e (C.21, nu = 1/2) drops, would change the "
            f"effective tension by of the order of {shift * share:.4g} N (the term's mean along s, {shift:.4g} N, times "
            f"{share:.3g}, the stretch's share of the riser's compliance), beside a largest |T| of {scale:.4g} N: the held riser's tension, "
            f"and its pressure buckling (at (1 - 2 nu) p A_i = pi^2 EI / L^2 for a straight pinned pipe), are not "
            f"the model's to give"]


def warnings_by_kind(along) -> list[dict]:
    """Each kind of warning along a range of values once: ``warning`` (its text at the first value that
    has it), ``value`` (that value), ``count`` (how many values have it).  ``along``: pairs (value, list
    of warnings).  A kind is a warning's text up to its first number (the numbers change from value to
    value)."""
    found: dict[str, dict] = {}
    for value, texts in along:
        for text in texts:
            kind = text[:next((i for i, c in enumerate(text) if c.isdigit()), len(text))]
            if kind in found:
                found[kind]["count"] += 1
            else:
                found[kind] = {"warning": text, "value": value, "count": 1}
    return list(found.values())


def seabed_breach(sp: SceneProblem, sol: CollocationSolution) -> dict | None:
    """Where the solution lies deepest below the seabed (:func:`analysis.quantities.extreme` of y), when
    the model has no seabed load there and the breach exceeds SEABED_BREACH_FRACTION of L; else None."""
    env = sp.scene.environment
    if not env.in_water or "seabed" in sp.features.loads:
        return None
    lowest = extreme(sp, sol, "y", largest=False)
    return lowest if env.y_seabed - lowest["y"] > SEABED_BREACH_FRACTION * sp.scene.length else None


#: A riser sunk into the seabed by more than this many outer diameters is buried far beyond what a
#: surface contact spring stands for (a pipe on soft clay embeds a fraction of its diameter): the
#: stiffness is likely a unit slip (1 N/m^2 for 1e5 let the steel catenary sink 86 m).
BURIED_DIAMETERS = 10.0


def _penetration_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """The seabed contact's penetration beyond BURIED_DIAMETERS outer diameters."""
    env = sp.scene.environment
    if env.seabed_stiffness is None or "seabed" not in sp.features.loads:
        return []
    deepest = extreme(sp, sol, "penetration")
    seg = next((g for g in sp.scene.segments if g.s0 <= deepest["s"] <= g.s1), sp.scene.segments[-1])
    D = float(seg.outer_diameter.at((deepest["s"] - seg.s0) / seg.length))
    if deepest["value"] <= BURIED_DIAMETERS * D:
        return []
    return [f"the riser sinks {deepest['value']:.4g} m into the seabed at s = {deepest['s']:.6g} m, "
            f"{deepest['value'] / D:.3g} outer diameters (D_o = {D:g} m): buried beyond what the seabed's contact "
            f"spring stands for; is environment.seabed.stiffness = {env.seabed_stiffness:g} N/m^2 in N/m^2?"]


def _seabed_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """The riser below the seabed where the model has no seabed load, or sunk deep into it."""
    env = sp.scene.environment
    lowest = seabed_breach(sp, sol)
    if lowest is None:
        return _penetration_warnings(sp, sol)
    depth = env.y_seabed - lowest["y"]
    why = ("the scene gives no seabed contact ([environment.seabed])" if env.seabed_stiffness is None else
           "the seabed contact was left out of the model (its initial shape stayed clear of the seabed)")
    return [f"the riser passes {depth:.6g} m below the seabed (y = {lowest['y']:.6g} m at s = {lowest['s']:.6g} m, "
            f"the seabed at y = {env.y_seabed + 0.0:g} m) and {why}: the shape there is not physical"]


def _compression_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    """A straight rod compressed beyond the Euler load of its compressed stretch (EULER_WARN_FRACTION,
    STRAIGHT_FRACTION)."""
    least = extreme(sp, sol, "T", largest=False)
    if least["value"] >= 0.0:
        return []
    s = np.linspace(0.0, sp.scene.length, COMPRESSION_SAMPLES)
    T = np.asarray(quantities(sp, np.asarray(sol(s), dtype=float), s)["T"], dtype=float)
    compressed = T < 0.0
    # the stretch around the least tension: the run of compressed samples holding it
    k = int(np.argmin(np.abs(s - least["s"])))
    lo, hi = k, k
    while lo > 0 and compressed[lo - 1]:
        lo -= 1
    while hi < s.size - 1 and compressed[hi + 1]:
        hi += 1
    L_c = max(s[hi] - s[lo], sp.scene.length / (COMPRESSION_SAMPLES - 1))
    seg = next(g for g in sp.scene.segments if g.s0 <= least["s"] <= g.s1)
    f = (least["s"] - seg.s0) / max(seg.length, 1e-300)
    EI = min(seg.EI_xi.at(f), seg.EI_eta.at(f))
    euler = np.pi ** 2 * EI / L_c ** 2
    if -least["value"] <= EULER_WARN_FRACTION * euler or abs(lateral_deflection(sp, sol)) > STRAIGHT_FRACTION * L_c:
        return []
    return [f"the riser is in effective compression over about {L_c:.4g} m (least T = {least['value']:.6g} N at "
            f"s = {least['s']:.6g} m), beyond that stretch's Euler load pi^2 EI / L_c^2 = {euler:.4g} N: the "
            f"solved shape, straight, may be unstable (buckling); riser modes finds whether it diverges"]


def _current_warnings(sp: SceneProblem, sol: CollocationSolution) -> list[str]:
    env = sp.scene.environment
    cur = env.current
    if cur is None or cur.is_zero or "strip" not in sp.features.loads:
        return []
    lowest = extreme(sp, sol, "y", largest=False)
    depth = env.h_w - lowest["y"]
    if depth > cur.depths[-1] + CURRENT_DEPTH_MARGIN:
        return [f"the current profile ends at a depth of {cur.depths[-1]:g} m but the riser reaches "
                f"{depth:.6g} m (at s = {lowest['s']:.6g} m): the last speed, {cur.speeds[-1]:g} m/s, is held "
                f"constant below it"]
    return []


def failure_warnings(sp: SceneProblem, sol: CollocationSolution | None, status=None) -> list[str]:
    """Why a failed solve may have had no equilibrium to find, from its last iterate ``sol``.

    A segment that is net buoyant in water (W < 0 in II.8) and that the iterate
    lifts to the sea surface: its buoyancy B* switches off sharply at y = h_w
    (II.8), so a stretch floating at the surface is held by no load of this
    model (dry it sinks, wet it rises) and Newton has nothing to converge to.
    And a riser too long to lie on the seabed and hang from its top without
    folding (:func:`_folding_warnings`).  ``status`` (the solve's :class:`StaticStatus`): a 3-D solve
    stopped at the Euler-angle singularity is told how to turn the scene about the vertical
    (:func:`_singularity_failure_warnings`).
    """
    env = sp.scene.environment
    turned = _singularity_failure_warnings(sp.scene, status)
    if not env.in_water:
        return _slack_vertical_cable(sp.scene) + unreachable_warnings(sp.scene) + turned
    out = _slack_vertical_cable(sp.scene) + _weightless_slack_cable(sp.scene) + _folding_warnings(sp.scene) \
        + unreachable_warnings(sp.scene) + turned
    if sol is None:
        return out
    iy = StateRows(sp.module)["y"]
    for k, seg in enumerate(sp.scene.segments):
        net = effective_weight(sp.scene, seg, 0.5)
        if net >= 0.0:
            continue
        s = np.linspace(seg.s0, seg.s1, 201)
        y = np.asarray(sol(s), dtype=float)[iy]
        if not np.all(np.isfinite(y)) or y.max() < env.h_w:
            continue
        out.append(f"segments[{k}] ('{seg.name}') is net buoyant ({-net:.4g} N/m of lift in water) and the "
                   f"solver's last iterate lifts it to the sea surface (y = {y.max():.6g} m at s = "
                   f"{s[int(np.argmax(y))]:.6g} m, h_w = {env.h_w:g} m): a stretch floating at the surface has "
                   f"no equilibrium in this model, whose buoyancy switches off sharply at y = h_w (II.8); less "
                   f"buoyancy or a lower hang-off keeps it submerged")
    return out


#: A cable segment is taken as weightless in water when its submerged weight is below this fraction of
#: its weight in air: the solver's default tolerance, under which the catenary's sag is round-off.
WEIGHTLESS_FRACTION = 1e-6


def _weightless_slack_cable(scene: Scene) -> list[str]:
    """A cable (EI = 0) neutrally buoyant (W = 0, II.8) on every segment, in still water, between fixed
    ends nearer each other than its length: nothing pulls its slack taut, so it has T = 0 everywhere,
    in any shape, and the cable's equations (which divide by T, II.104-II.105) have no solution."""
    bottom, top, env = scene.bottom, scene.top, scene.environment
    if not scene.cable or any(p is None for p in bottom.position + top.position):
        return []
    if env.current is not None and not env.current.is_zero:
        return []
    weights = [(effective_weight(scene, seg, 0.5), seg.mass_per_length.at(0.5) * env.gravity)
               for seg in scene.segments]
    if any(abs(net) > WEIGHTLESS_FRACTION * dry for net, dry in weights):
        return []
    chord = float(np.linalg.norm(np.subtract(top.position, bottom.position)))
    if chord >= scene.length:
        return []
    return [f"the cable (EI = 0, L = {scene.length:g} m) is neutrally buoyant (submerged weight "
            f"{max(abs(net) for net, _ in weights):.3g} N/m) in still water between ends {chord:.6g} m apart: "
            f"nothing pulls its slack taut, its tension is zero everywhere, and the cable's equations (which "
            f"divide by T) have no solution; give it a weight, a current, a chord as long as it, or a small EI"]


def unreachable_warnings(scene: Scene) -> list[str]:
    """Ends held farther apart than the riser is long (their x and z fixed, and then y too or not: a
    top free in y, under a tensioner's force, is held apart horizontally): the riser spans them only
    stretched by at least D / L - 1, and beyond STRAIN_LIMIT that is no equilibrium of the
    small-strain model (a vessel offset of 1300 instead of 13 m, say)."""
    bottom, top = scene.bottom, scene.top
    if any(e.position[i] is None for e in (bottom, top) for i in (0, 2)):
        return []
    held = [i for i in range(3) if bottom.position[i] is not None and top.position[i] is not None]
    span = math.sqrt(sum((top.position[i] - bottom.position[i]) ** 2 for i in held))
    stretch = span / scene.length - 1.0
    if stretch <= STRAIN_LIMIT:
        return []
    EA = min(seg.EA.low for seg in scene.segments)
    how, keys = ("apart", "x, y, z") if 1 in held else ("apart horizontally", "x, z")
    return [f"the ends are held {span:.6g} m {how} (ends.top {keys} and vessel_offset), farther than "
            f"the riser is long (L = {scene.length:g} m): it spans them only stretched by at least {stretch:.3g} "
            f"(T >= {stretch * EA:.3g} N on EA = {EA:.4g} N), beyond the small-strain model's {STRAIN_LIMIT:g} "
            f"(T = EA e, seed assumption 3); check the top's position and the vessel offset"]


def _slack_vertical_cable(scene: Scene) -> list[str]:
    """A cable (EI = 0) between fixed ends above one another (less than TAUT_FRACTION L apart across)
    and nearer each other than its length: its slack hangs folded below the lower end, doubled back
    where T = 0, and the cable's equations divide by T (II.104-II.105)."""
    bottom, top = scene.bottom, scene.top
    if not scene.cable or any(p is None for p in bottom.position + top.position):
        return []
    d = np.subtract(top.position, bottom.position)
    chord = float(np.linalg.norm(d))
    if math.hypot(d[0], d[2]) >= TAUT_FRACTION * scene.length or chord >= scene.length:
        return []
    return [f"the cable (EI = 0, L = {scene.length:g} m) hangs between ends above one another, {chord:.6g} m "
            f"apart: its slack folds back on itself below the lower end, where the tension is zero and the "
            f"cable's equations (which divide by T) have no solution; give the ends a horizontal offset, a "
            f"longer chord, or the segments a small EI"]


def _folding_warnings(scene: Scene, solved: bool = False) -> list[str]:
    """A riser from the seabed longer than its ends' horizontal distance plus the top's height above
    the seabed: even lying straight on the seabed and then hanging straight down (the longest shape
    in tension, H -> 0) it cannot take up its length; the rest must fold on the seabed, in compression.

    ``solved``: said of a cable's solution in compression (a straight line squeezed to its chord,
    which the load continuation reaches), rather than of a failed solve."""
    env, bottom, top = scene.environment, scene.bottom, scene.top
    if env.seabed_stiffness is None or env.bottom_height_above_seabed != 0.0 \
            or any(p is None for p in bottom.position + top.position):
        return []
    reach = math.hypot(top.position[0] - bottom.position[0], top.position[2] - bottom.position[2]) \
        + (top.position[1] - env.y_seabed)
    if scene.length < reach:
        return []
    verdict = ("so the compressed solution found is no equilibrium of a cable" if solved
               else "which has no equilibrium this solver finds")
    if scene.length == reach:
        # the longest shape in tension, lying straight and hanging straight down, takes it all up,
        # with H = 0 and a right-angle corner at the seabed
        return [f"the riser (L = {scene.length:g} m) is exactly as long as its ends' horizontal distance plus the "
                f"top's height above the seabed: only lying straight on the seabed and hanging straight down, "
                f"with no horizontal tension and a corner at the seabed, does it take up its length, {verdict}; "
                f"move the ends apart or shorten the riser"]
    return [f"the riser (L = {scene.length:g} m) is longer than its ends' horizontal distance plus the top's "
            f"height above the seabed ({reach:.6g} m): lying on the seabed and hanging straight down it still "
            f"has {scene.length - reach:.6g} m to fold on the seabed, in compression, {verdict}; move the ends "
            f"apart or shorten the riser"]
