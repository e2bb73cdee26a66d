"""Model only what the scene needs: a scene -> the feature set of its variant, with reasons.

:func:`choose_features` switches each feature of
:class:`derivation.features.Features` on only when the scene needs it:

* **planar**, **bending** (off: the cable model) and **torsion** as
  :func:`analysis.shape.model_shape` decides;
* **internal_flow** only when the flow speed c is not zero;
* **varying_rigidity** only when EI or GI_p vary continuously within a segment;
* **loads**: ``"strip"`` (weights, buoyancy and Morison drag, derivation.loads)
  in water when there is a current or the riser may cross the sea surface,
  else ``"general"`` with the effective weight W computed here and F_H = 0;
  ``"seabed"`` besides when the riser can touch the seabed.

:func:`explain` is the text of ``riser solve --explain``; the generated module
of a feature set is :func:`analysis.variant_modules.variant_module`.
"""
from __future__ import annotations

from typing import Sequence

from derivation.features import PRESETS, Features, variant_name

from .ends import describe_conditions, end_conditions
from .guess import centreline_estimate
from .scene import Scene
from .shape import ModelShape, model_shape


#: Largest strain assumed when bounding how far the riser can reach (T/EA of steel
#: stays below 0.2 %; 1 % leaves room for flexible pipe).
REACH_STRAIN = 0.01


#: An initial shape that comes this close to the seabed (fraction of the water
#: depth, at least MIN_SEABED_MARGIN) away from the ends is taken to touch it.
SEABED_MARGIN = 0.01


MIN_SEABED_MARGIN = 1.0  # m


def elevation_bounds(scene: Scene) -> tuple[float, float]:
    """(lowest, highest) elevation any point of the riser can reach (m).

    Each point is within (stretched) arc length of every end whose y is fixed,
    so with fixed ends at s = 0 and s = L the highest reachable point is
    (y_0 + y_L + L')/2 and the lowest (y_0 + y_L - L')/2, L' = L (1 + REACH_STRAIN).
    With only one fixed y the reach is L' from it.
    """
    reach = scene.length * (1.0 + REACH_STRAIN)
    y0, yL = scene.bottom.position[1], scene.top.position[1]
    if y0 is not None and yL is not None:
        return 0.5 * (y0 + yL - reach), 0.5 * (y0 + yL + reach)
    y = y0 if y0 is not None else yL
    return y - reach, y + reach


def _may_cross_surface(scene: Scene) -> tuple[bool, str]:
    h_w = scene.environment.h_w
    low, high = elevation_bounds(scene)
    if high >= h_w:
        return True, f"the riser can reach the sea surface (h_w = {h_w:g} m; reach up to y = {high:.4g} m)"
    return False, f"the riser stays below the sea surface (reach up to y = {high:.4g} m < h_w = {h_w:g} m)"


def _touches_seabed(scene: Scene) -> tuple[bool, str]:
    env = scene.environment
    if env.seabed_stiffness is None:
        return False, "no seabed contact given ([environment.seabed])"
    low, _ = elevation_bounds(scene)
    if low > env.y_seabed:
        return False, f"the riser cannot reach the seabed (lowest reach y = {low:.4g} m > {env.y_seabed:g} m)"
    est = centreline_estimate(scene)
    free = [end.which for end in scene.ends if any(p is None for p in end.position)]
    if free and est.method == "straight line":
        # a straight line for want of the free end's position knows nothing of the sag
        return True, (f"the riser can reach the seabed (lowest reach y = {low:.4g} m) and the {free[0]} end's "
                      f"position is free, so the initial shape (a straight line) cannot tell whether it touches")
    margin = max(SEABED_MARGIN * env.water_depth, MIN_SEABED_MARGIN)
    interior = (est.s > 0.02 * scene.length) & (est.s < 0.98 * scene.length)
    lowest = float(est.y[interior].min()) if interior.any() else float(est.y.min())
    if lowest <= env.y_seabed + margin:
        return True, (f"the initial shape ({est.method}) comes within {margin:g} m of the seabed "
                      f"(lowest point y = {lowest:.4g} m away from the ends)")
    return False, (f"the initial shape ({est.method}) stays {lowest - env.y_seabed:.4g} m above the seabed away "
                   f"from the ends")


def choose_loads(scene: Scene) -> tuple[tuple[str, ...], list[str]]:
    """The load models and why."""
    env = scene.environment
    reasons = []
    if not env.in_water:
        return ("general",), ["in air: general loads with W = W_R + W_i + W_b and F_H = M_H = 0 "
                              "(no buoyancy, drag or seabed)"]
    current = env.current
    crosses, why_surface = _may_cross_surface(scene)
    if current is not None and not current.is_zero:
        loads = ["strip"]
        reasons.append(f"a current ({'sheared' if current.sheared else 'uniform'}): strip-theory drag "
                       f"(derivation.loads)")
    elif crosses:
        loads = ["strip"]
        reasons.append(f"strip-theory weights and buoyancy: {why_surface}, so B* switches off above it")
    else:
        loads = ["general"]
        reasons.append(f"no current (drag is zero in statics) and {why_surface}: general loads with "
                       f"W = W_R + W_i + W_b - B_b - B* per segment and F_H = 0")
    touches, why_seabed = _touches_seabed(scene)
    if touches:
        loads.append("seabed")
    reasons.append(("seabed contact: " if touches else "no seabed load: ") + why_seabed)
    return tuple(loads), reasons


def choose_damping(scene: Scene) -> tuple[tuple[str, ...], list[str]]:
    """The damping models of the scene's dynamic variant (:mod:`derivation.damping`) and why.

    ``"structural"`` when a segment gives a non-zero ``damping.translational`` or
    ``damping.rotational``; ``"seabed"`` when ``environment.seabed.damping`` is not zero
    (it takes effect with the seabed load only: :meth:`Features.normalised`).  The statics
    have no velocities, so their variant never carries damping.
    """
    damping, reasons = [], []
    damped = [seg.name for seg in scene.segments if seg.structurally_damped]
    if damped:
        damping.append("structural")
        reasons.append(f"structural damping on {', '.join(damped)}: Delta = -c v, Theta = -c omega (II.1, II.2)")
    if scene.environment.seabed_damping > 0.0:
        damping.append("seabed")
        reasons.append(f"seabed contact damping {scene.environment.seabed_damping:g} N s/m^2 where the riser "
                       f"penetrates the seabed")
    return tuple(damping), reasons


def choose_features(scene: Scene) -> tuple[Features, list[str]]:
    """The smallest model of the scene.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    features : Features
        Normalised (equal models compare equal).
    reasons : list of str
        One line per decision.
    """
    shape = model_shape(scene)
    reasons = list(shape.reasons)
    flow = scene.contents.flow_speed != 0.0 and not shape.cable
    if shape.cable:
        pass
    elif flow:
        reasons.append(f"internal flow c = {scene.contents.flow_speed:g} m/s: the c-terms of II.100-II.111")
    else:
        reasons.append("no internal flow (c = 0): flow terms off")
    varying = [f"{seg.name}: {', '.join(v for v in seg.varies if v in ('EI_xi', 'EI_eta', 'GI_p'))}"
               for seg in scene.segments if {"EI_xi", "EI_eta", "GI_p"} & set(seg.varies)]
    if varying and not shape.cable:
        reasons.append("rigidity varies within a segment (" + "; ".join(varying) + "): EI_s, GI_s terms kept")
    elif not shape.cable:
        reasons.append("rigidities uniform within each segment: EI_s, GI_s terms off (joins keep M continuous)")
    loads, load_reasons = choose_loads(scene)
    reasons.extend(load_reasons)
    reasons.append("tension-strain law C.21 (T = EA e, the seed's choice, II.13)")
    features = Features(planar=shape.planar, dynamic=False, torsion=shape.torsion, internal_flow=flow,
                        rotary_inertia=False, varying_rigidity=bool(varying), loads=loads,
                        tension_strain="C.21", bending=not shape.cable)
    return features.normalised(), reasons


def switched_off(features: Features, shape: ModelShape) -> list[str]:
    f = features
    off = []
    if shape.cable:
        off.append("bending and shear (Q, Omega, moments): the cable model")
    if f.planar:
        off.append("out-of-plane unknowns Q_eta, Omega_zeta, Omega_xi, theta, psi, z (II.120)")
    elif not f.torsion and f.bending:
        off.append("torsion (Omega^zeta, II.106)")
    if not f.internal_flow and f.bending:
        off.append("internal-flow terms in c (II.100-II.111)")
    if not f.varying_rigidity and f.bending:
        off.append("rigidity gradients EI_s, GI_s")
    if "strip" not in f.loads:
        off.append("strip-theory drag and added mass")
    if "seabed" not in f.loads:
        off.append("seabed contact")
    off.append("dynamics (velocities, inertia, damping): statics II.118")
    return off


def explain(scene: Scene, features: Features | None = None, reasons: Sequence[str] | None = None,
            module=None) -> str:
    """The text of ``riser solve --explain``: the variant, why, states kept, terms off, end conditions."""
    if features is None or reasons is None:
        features, reasons = choose_features(scene)
    shape = model_shape(scene)
    name = variant_name(features)
    where = "preset in generated/" if name in PRESETS else "generated on demand (derivation.codegen.load_variant)"
    states = tuple(module.STATES) if module is not None else shape.states
    lines = [f"scene {scene.name} ({scene.path}): {len(scene.segments)} segment(s), L = {scene.length:g} m",
             f"variant: {name} ({where})",
             "features: " + ", ".join(f"{k}={v}" for k, v in features.as_dict().items()),
             "why:"]
    lines.extend(f"  - {r}" for r in reasons)
    lines.append(f"states kept ({len(states)}): {', '.join(states)}")
    lines.append("switched off: " + "; ".join(switched_off(features, shape)))
    conds = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    lines.append(f"end conditions ({len(conds)}): {describe_conditions(conds)}")
    return "\n".join(lines) + "\n"
