"""Model only what the scene needs: a scene -> the feature set of its variant, with reasons.

:func:`choose_features` looks at a validated :class:`~solvers.scene.Scene` and
switches each feature of :class:`derivation.features.Features` on only when the
scene needs it:

* **planar** when the ends, the loads and the current all lie in the vertical
  x-y plane and nothing twists (no end moment out of the plane, no twist between
  the ends, isotropic sections or principal axes along and across the plane);
* **bending** off (the cable model) when EI = 0 on every segment;
* **torsion** (3-D) unless the sections are isotropic and the twist is zero by
  II.106 (no torque, at most one end with its twist fixed);
* **internal_flow** only when the flow speed c is not zero;
* **varying_rigidity** only when EI or GI_p vary continuously within a segment;
* **loads**: ``"strip"`` (weights, buoyancy and Morison drag, derivation.loads)
  in water when there is a current or the riser may cross the sea surface,
  else ``"general"`` with the effective weight W computed here and F_H = 0;
  ``"seabed"`` besides when the riser can touch the seabed.

:func:`variant_module` then gives the generated module: a preset of
``generated/`` when the features equal one, else an on-demand variant from
:func:`derivation.codegen.load_variant`.  :func:`explain` is the text of
``riser solve --explain``.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from derivation.features import PRESETS, Features, variant_name

from .scene import Scene, describe_conditions, end_conditions

#: Largest strain assumed when bounding how far the riser can reach (T/EA of steel
#: stays below 0.2 %; 1 % leaves room for flexible pipe).
REACH_STRAIN = 0.01

#: An initial shape that comes this close to the seabed (fraction of the water
#: depth, at least MIN_SEABED_MARGIN) away from the ends is taken to touch it.
SEABED_MARGIN = 0.01
MIN_SEABED_MARGIN = 1.0  # m

#: Angles within this of a multiple of 90 deg count as aligned (rad; TOML degrees
#: converted to radians round to ~1e-16).
ANGLE_TOL = 1e-9

STATES_3D = ("T", "Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta", "phi", "theta", "psi",
             "x", "y", "z", "s_star")
PLANAR_STATES = ("T", "Q_xi", "Omega_eta", "phi", "x", "y", "s_star")
CABLE_3D_STATES = ("T", "phi", "theta", "x", "y", "z", "s_star")
CABLE_PLANAR_STATES = ("T", "phi", "x", "y", "s_star")


@dataclasses.dataclass(frozen=True)
class ModelShape:
    """Which unknowns the scene needs, before the loads are chosen.

    Attributes
    ----------
    planar, cable, torsion : bool
    planar_axis : str
        In the planar model, which principal rigidity bends in the plane: ``"eta"``
        (principal axis xi in the plane, psi = 0 mod 180 deg) or ``"xi"``
        (psi = 90 mod 180 deg).
    reasons : tuple of str
    """

    planar: bool
    cable: bool
    torsion: bool
    planar_axis: str
    reasons: tuple

    @property
    def states(self) -> tuple[str, ...]:
        if self.cable:
            return CABLE_PLANAR_STATES if self.planar else CABLE_3D_STATES
        if self.planar:
            return PLANAR_STATES
        return STATES_3D if self.torsion else tuple(n for n in STATES_3D if n != "Omega_zeta")

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def label(self) -> str:
        kind = "cable" if self.cable else "rod"
        return f"{'planar' if self.planar else '3-D'} static {kind}"


# ----------------------------------------------------------------------------
# planarity and twist (pure predicates on the scene)
# ----------------------------------------------------------------------------
def _psi_model(scene: Scene, psi_ref: float) -> float:
    """Euler angle psi of the principal axes for a section reference angle (rad)."""
    angles = [seg.principal_axis_angle for seg in scene.segments if not seg.isotropic]
    return psi_ref + (angles[0] if angles else 0.0)


def _near_multiple(angle: float, step: float) -> bool:
    k = round(angle / step)
    return abs(angle - k * step) < ANGLE_TOL


def out_of_plane_reasons(scene: Scene) -> list[str]:
    """Everything that takes the scene out of the vertical x-y plane (empty: planar)."""
    out = []
    for end in scene.ends:
        z = end.position[2]
        if z is not None and z != 0.0:
            out.append(f"ends.{end.which}.z = {z:g} m (off the x-y plane)")
        if z is None and end.force[2] != 0.0:
            out.append(f"ends.{end.which}.force has F_z = {end.force[2]:g} N")
        if end.moment[0] != 0.0 or end.moment[1] != 0.0:
            out.append(f"ends.{end.which}.moment has M_x or M_y (bending out of the plane or torque)")
        if end.theta not in (None, 0.0):
            out.append(f"ends.{end.which}.theta_deg = {math.degrees(end.theta):g} (tangent off the plane)")
    current = scene.environment.current
    if current is not None and not current.is_zero and not _near_multiple(current.direction, math.pi):
        out.append(f"the current flows at {math.degrees(current.direction):g} deg from x (a z component)")
    if not scene.cable:
        out.extend(_twist_reasons(scene))
    return out


def _twist_reasons(scene: Scene) -> list[str]:
    """Reasons the rod twists or has principal axes across the plane (empty: none)."""
    out = []
    fixed = [e for e in scene.ends if e.torsion == "fixed"]
    anisotropic = any(not seg.isotropic for seg in scene.segments)
    if len(fixed) == 2 and not _near_multiple(fixed[1].psi - fixed[0].psi, 2 * math.pi if not anisotropic else math.pi):
        out.append(f"psi differs between the ends ({math.degrees(fixed[0].psi):g} vs "
                   f"{math.degrees(fixed[1].psi):g} deg): the rod is twisted")
    if anisotropic:
        for end in fixed:
            psi = _psi_model(scene, end.psi)
            if not _near_multiple(psi, math.pi / 2):
                out.append(f"at the {end.which} end the principal axes are at {math.degrees(psi):g} deg to the plane "
                           f"(neither along nor across it)")
    return out


def _planar_axis(scene: Scene) -> str:
    fixed = [e for e in scene.ends if e.torsion == "fixed"]
    if not fixed or all(seg.isotropic for seg in scene.segments):
        return "eta"
    return "eta" if _near_multiple(_psi_model(scene, fixed[0].psi), math.pi) else "xi"


def _torsion_needed(scene: Scene) -> tuple[bool, str]:
    """(keep torsion, why) for a 3-D rod."""
    if any(not seg.isotropic for seg in scene.segments):
        return True, "anisotropic sections (EI_xi != EI_eta): bending couples into twist (II.106)"
    if any(not seg.GI_p.uniform for seg in scene.segments):
        return True, "GI_p varies within a segment"
    fixed = [e for e in scene.ends if e.torsion == "fixed"]
    if not fixed:
        return True, "psi is free at both ends"
    if len(fixed) == 2:
        return True, "psi is fixed at both ends: the geometry can force a twist"
    free = [e for e in scene.ends if e.torsion == "free"]
    if any(e.has_moment for e in free):
        return True, "an end moment can carry a torque"
    return False, ("isotropic sections with no torque and psi fixed at one end only: Omega^zeta = 0 "
                   "everywhere (II.106), torsion dropped")


def model_shape(scene: Scene) -> ModelShape:
    """Planar or 3-D, rod or cable, with or without torsion, and why."""
    reasons = []
    cable = scene.cable
    if cable:
        reasons.append("EI = 0 on every segment: the cable model (no shear, no moments)")
    off_plane = out_of_plane_reasons(scene)
    planar = not off_plane
    if planar:
        reasons.append("planar: ends, forces, moments and current lie in the x-y plane and nothing twists")
    else:
        reasons.append("3-D: " + "; ".join(off_plane))
    torsion = False
    if not planar and not cable:
        torsion, why = _torsion_needed(scene)
        reasons.append(why)
    axis = _planar_axis(scene) if planar and not cable else "eta"
    if planar and not cable and axis == "xi":
        reasons.append("the maximum rigidity axis xi is normal to the plane: in-plane bending uses EI_xi")
    return ModelShape(planar=planar, cable=cable, torsion=torsion, planar_axis=axis, reasons=tuple(reasons))


# ----------------------------------------------------------------------------
# loads
# ----------------------------------------------------------------------------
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
    from .scene_problem import centreline_estimate  # lazy: scene_problem imports this module

    est = centreline_estimate(scene)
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


# ----------------------------------------------------------------------------
# the feature set and the module
# ----------------------------------------------------------------------------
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


#: Name of the index of on-demand variants, next to derivation.codegen's cache.
VARIANT_INDEX = "scene-variant-index.json"


def derivation_fingerprint() -> str:
    """:func:`derivation.source_fingerprint`: an unchanged value means a cached module is
    still what :func:`derivation.codegen.load_variant` would write (re-deriving to
    compare derivation hashes takes 5-60 s)."""
    from derivation import source_fingerprint
    return source_fingerprint()


def _read_index(path) -> dict:
    import json

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _cached_variant(features: Features, fingerprint: str):
    """The module recorded for ``features`` under ``fingerprint``, or None (any doubt: None)."""
    import importlib.util
    import sys

    from derivation import codegen

    entry = _read_index(codegen.cache_dir() / VARIANT_INDEX).get(features.key())
    if not isinstance(entry, dict) or entry.get("fingerprint") != fingerprint:
        return None
    path = codegen.cache_dir() / str(entry.get("file", ""))
    if not path.is_file():
        return None
    fields, body = codegen.split_banner(path.read_text(encoding="utf-8"))
    if fields is None or fields["content-hash"] != codegen.content_hash(body):
        return None
    module_name = f"riser_variant_{fields['derivation-hash'][:16]}"
    if module_name in sys.modules:
        return sys.modules[module_name]
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[module_name] = module
    return module


def _record_variant(features: Features, fingerprint: str, module) -> None:
    """Add ``module`` to the index (written to a temporary file and renamed: safe for parallel runs)."""
    import json
    import os
    from pathlib import Path

    from derivation import codegen

    path = codegen.cache_dir() / VARIANT_INDEX
    index = _read_index(path)
    index[features.key()] = {"fingerprint": fingerprint, "file": Path(module.__file__).name,
                             "variant": module.NAME}
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(index, indent=1, sort_keys=True), encoding="utf-8")
    os.replace(tmp, path)


def variant_module(features: Features):
    """The generated module of ``features``: a committed preset if equal to one, else on demand.

    On-demand variants come from :func:`derivation.codegen.load_variant`
    (generated once into its cache); this records each in an index keyed by the
    features and :func:`derivation_fingerprint`, so that later runs import the
    cached file directly while the derivation's sources are unchanged.
    """
    import importlib

    features = features.normalised()
    name = variant_name(features)
    if name in PRESETS:
        return importlib.import_module(f"generated.{name}")
    fingerprint = derivation_fingerprint()
    module = _cached_variant(features, fingerprint)
    if module is not None:
        return module
    from derivation.codegen import load_variant  # derives with SymPy: seconds to a minute

    module = load_variant(features)
    _record_variant(features, fingerprint, module)
    return module


def _switched_off(features: Features, shape: ModelShape) -> list[str]:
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
    lines.append("switched off: " + "; ".join(_switched_off(features, shape)))
    conds = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    lines.append(f"end conditions ({len(conds)}): {describe_conditions(conds)}")
    return "\n".join(lines) + "\n"
