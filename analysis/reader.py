"""Scene files: TOML text -> a validated :class:`~analysis.scene.Scene`, or a one-line SceneError.

Stages: :func:`parse_raw` (TOML syntax) -> :func:`scene_from_raw` (every key
against :mod:`analysis.schema`: unknown and missing keys, types, ranges,
defaults; then the checks that span several keys: section or rigidities,
diameters, buoyancy, contents, the end conditions of :mod:`analysis.ends`).
:func:`load_scene` reads a file.  The format, every key with its unit, default
and meaning, is documented in ``scenes/README.md``.
"""
from __future__ import annotations

import copy
import dataclasses
import math
import numbers
import tomllib
from pathlib import Path
from typing import Any, Mapping, Sequence

from .ends import check_end_conditions
from .keypaths import KeyPath, resolve_key_path
from .messages import SceneError, Where, did_you_mean, is_number, read_scene_data, show
from .plan_turn import turned_scene
from .scene import (Buoyancy, ContinuationSpec, Contents, Current, DynamicsSpec, EndSpec, Environment, Harmonic,
                    Linear, MotionSpec, OutputSpec, Scene, SectionPart, SegmentSpec, SolverSpec, Vessel)
from .raos import read_rao_table, vessel_motion_spec
from .waves import read_waves, wave_components
from .schema import (CONTENTS_KEYS, DIAMETER_LIMIT_M, ENVIRONMENT_KEYS, FREE, MAGNITUDE_LIMITS, MOTION_DOFS,
                     OUTPUT_KEYS, REQUIRED, ROOT_KEYS, SOLVER_KEYS, WATER_DENSITY_RANGE, Key)
from .sections import section_properties


_RULE_TEXT = {
    "positive": "a positive number",
    "nonnegative": "a number >= 0",
    "fraction": "a number in (0, 1]",
    "tolerance": "a number in (0, 1) (an error relative to the states' scales)",
    "poisson": "a number in (-1, 0.5]",
    "theta": "a number strictly between -90 and 90",
    "": "a number",
}


def _rule_ok(rule: str, v: float) -> bool:
    return {
        "positive": v > 0,
        "nonnegative": v >= 0,
        "fraction": 0 < v <= 1,
        "tolerance": 0 < v < 1,
        "poisson": -1 < v <= 0.5,
        "theta": -90 < v < 90,
        "": True,
    }[rule]


def _unit_suffix(unit: str) -> str:
    return f" ({unit})" if unit and unit != "1" else ""


def _within_limit(value: float, unit: str, path: str, where: Where) -> float:
    """``value`` if its magnitude is physical for its unit (:data:`analysis.schema.MAGNITUDE_LIMITS`)."""
    limit = MAGNITUDE_LIMITS.get(unit)
    if limit is not None and abs(value) > limit:
        raise where.error(path, f"expected a magnitude of at most {limit:g} {unit} (beyond any riser: a unit "
                                f"slip?), got {show(value)}")
    return float(value)


def _number(value, key: Key, path: str, where: Where) -> float:
    expected = _RULE_TEXT[key.rule] + _unit_suffix(key.unit)
    if not is_number(value) or not math.isfinite(value):
        raise where.error(path, f"expected {expected}, got {show(value)}")
    if not _rule_ok(key.rule, value):
        raise where.error(path, f"expected {expected}, got {show(value)}")
    if key.name.endswith("diameter") and abs(value) > DIAMETER_LIMIT_M:
        raise where.error(path, f"expected a diameter of at most {DIAMETER_LIMIT_M:g} m (beyond any riser or "
                                f"pipe: a diameter in millimetres?), got {show(value)}")
    return _within_limit(value, key.unit, path, where)


def _integer(value, key: Key, path: str, where: Where) -> int:
    expected = {"positive": "a positive integer", "nonnegative": "an integer >= 0"}.get(key.rule, "an integer")
    if not isinstance(value, int) or isinstance(value, bool) or not _rule_ok(key.rule, value):
        raise where.error(path, f"expected {expected}, got {show(value)}")
    return int(value)


def _vector(value, key: Key, path: str, where: Where, n: int) -> tuple:
    expected = f"a list of {n} numbers{_unit_suffix(key.unit)}"
    if not isinstance(value, list) or len(value) != n:
        raise where.error(path, f"expected {expected}, got {show(value)}")
    for i, v in enumerate(value):
        if not is_number(v) or not math.isfinite(v):
            raise where.error(f"{path}[{i}]", f"expected a number{_unit_suffix(key.unit)}, got {show(v)}")
        _within_limit(v, key.unit, f"{path}[{i}]", where)
    return tuple(float(v) for v in value)


def _taper(value, key: Key, path: str, where: Where) -> Linear:
    if isinstance(value, list):
        if len(value) != 2:
            raise where.error(path, f"expected {_RULE_TEXT[key.rule]}{_unit_suffix(key.unit)} or a pair "
                                    f"[start, end] of them, got {show(value)}")
        start = _number(value[0], key, f"{path}[0]", where)
        end = _number(value[1], key, f"{path}[1]", where)
        return Linear(start, end)
    if not is_number(value):
        raise where.error(path, f"expected {_RULE_TEXT[key.rule]}{_unit_suffix(key.unit)} or a pair "
                                f"[start, end] of them, got {show(value)}")
    return Linear.const(_number(value, key, path, where))


def _pairs(value, key: Key, path: str, where: Where) -> tuple:
    expected = "a non-empty list of [depth (m), speed (m/s)] pairs"
    if not isinstance(value, list) or not value:
        raise where.error(path, f"expected {expected}, got {show(value)}")
    out = []
    for i, pair in enumerate(value):
        if not isinstance(pair, list) or len(pair) != 2 or not all(is_number(v) and math.isfinite(v) for v in pair):
            raise where.error(f"{path}[{i}]", f"expected a pair [depth (m), speed (m/s)] of numbers, got {show(pair)}")
        out.append((_within_limit(pair[0], "m", f"{path}[{i}][0]", where),
                    _within_limit(pair[1], "m/s", f"{path}[{i}][1]", where)))
    return tuple(out)


def _scalar(value, key: Key, path: str, where: Where):
    """Check one non-table value against its key; returns the Python value."""
    if key.kind == "number":
        return _number(value, key, path, where)
    if key.kind == "integer":
        return _integer(value, key, path, where)
    if key.kind == "text":
        if not isinstance(value, str):
            raise where.error(path, f"expected a string, got {show(value)}")
        return value
    if key.kind == "bool":
        if not isinstance(value, bool):
            raise where.error(path, f"expected true or false, got {show(value)}")
        return value
    if key.kind == "choice":
        if not isinstance(value, str) or value not in key.choices:
            options = ", ".join(f'"{c}"' for c in key.choices)
            raise where.error(path, f"expected one of {options}, got {show(value)}{did_you_mean(value, key.choices)}")
        return value
    if key.kind == "position":
        if value == FREE:
            return FREE
        if not is_number(value) or not math.isfinite(value):
            raise where.error(path, f"expected a number (m) or \"free\", got {show(value)}"
                                    f"{did_you_mean(value, (FREE,))}")
        return _within_limit(value, "m", path, where)
    if key.kind == "vector2":
        return _vector(value, key, path, where, 2)
    if key.kind == "vector3":
        return _vector(value, key, path, where, 3)
    if key.kind == "taper":
        return _taper(value, key, path, where)
    if key.kind == "pairs":
        return _pairs(value, key, path, where)
    if key.kind == "numbers":
        if not isinstance(value, list) or not all(is_number(v) and math.isfinite(v) for v in value):
            raise where.error(path, f"expected a list of numbers ({key.unit}), got {show(value)}")
        return tuple(_within_limit(float(v), key.unit, f"{path}[{i}]", where) for i, v in enumerate(value))
    raise AssertionError(f"schema: unknown kind {key.kind!r}")  # a bug in the schema, not in the scene


def _read_table(raw: Any, keys: Sequence[Key], path: str, where: Where) -> dict[str, Any]:
    """Check a TOML table against ``keys``: unknown and missing keys, types, ranges, defaults."""
    if not isinstance(raw, dict):
        raise where.error(path, f"expected a table [{path}], got {show(raw)}")
    by_name = {k.name: k for k in keys}
    for name in raw:
        if name not in by_name:
            sub = f"{path}.{name}" if path else name
            hint = did_you_mean(name, list(by_name))
            if not hint:
                hint = "; expected one of: " + ", ".join(by_name)
            raise where.error(sub, f"unknown key{hint}")
    out: dict[str, Any] = {}
    for key in keys:
        sub = f"{path}.{key.name}" if path else key.name
        if key.name not in raw:
            if key.default is REQUIRED:
                raise where.error(sub, f"missing ({key.doc}{', ' + key.unit if key.unit not in ('', '1') else ''})")
            out[key.name] = key.default
            continue
        value = raw[key.name]
        if key.kind == "table":
            out[key.name] = _read_table(value, key.keys, sub, where)
        elif key.kind == "tables":
            if not isinstance(value, list) or not value or not all(isinstance(v, dict) for v in value):
                raise where.error(sub, f"expected a non-empty array of tables [[{sub}]], got {show(value)}")
            out[key.name] = [_read_table(v, key.keys, f"{sub}[{i}]", where) for i, v in enumerate(value)]
        else:
            out[key.name] = _scalar(value, key, sub, where)
    return out


def _section_part(raw: dict, path: str, poisson: float, where: Where) -> SectionPart:
    shape = raw["shape"]
    needed = ("outer_diameter",) if shape == "annulus" else ("width", "height")
    foreign = ("width", "height") if shape == "annulus" else ("outer_diameter", "inner_diameter")
    for name in needed:
        if raw[name] is None:
            raise where.error(f"{path}.{name}", f"missing (needed for shape \"{shape}\", m)")
    for name in foreign:
        if raw[name] not in (None, 0.0) and not (name == "inner_diameter" and raw[name] == 0.0):
            raise where.error(f"{path}.{name}", f"not used by shape \"{shape}\"; remove it")
    if shape == "annulus" and raw["inner_diameter"] >= raw["outer_diameter"]:
        raise where.error(f"{path}.inner_diameter", f"expected less than outer_diameter = "
                                                    f"{raw['outer_diameter']:g} m, got {raw['inner_diameter']:g}")
    G = raw["G"] if raw["G"] is not None else raw["E"] / (2.0 * (1.0 + poisson))
    return SectionPart(shape=shape, E=raw["E"], G=G, density=raw["density"], center=raw["center"],
                       outer_diameter=raw["outer_diameter"], inner_diameter=raw["inner_diameter"],
                       width=raw["width"], height=raw["height"])


def _bending_rigidities(raw: dict, path: str, section_props, where: Where) -> tuple[Linear, Linear, float]:
    """(EI_xi, EI_eta, principal angle in rad) from EI, or EI_xi + EI_eta, or the section."""
    given = [n for n in ("EI", "EI_xi", "EI_eta") if raw[n] is not None]
    if section_props is not None:
        if given:
            raise where.error(f"{path}.{given[0]}", "give either the rigidities or a section, not both")
        if raw["principal_axis_angle_deg"] is not None:
            raise where.error(f"{path}.principal_axis_angle_deg",
                              "the principal axes follow from the section; remove the angle")
        return (Linear.const(section_props.EI_xi), Linear.const(section_props.EI_eta), section_props.angle)
    if raw["EI"] is not None:
        if raw["EI_xi"] is not None or raw["EI_eta"] is not None:
            raise where.error(f"{path}.EI", "give EI (isotropic) or EI_xi and EI_eta, not both")
        if raw["principal_axis_angle_deg"] not in (None, 0.0):
            raise where.error(f"{path}.principal_axis_angle_deg",
                              "an isotropic section (EI) has no principal axes; remove the angle")
        return raw["EI"], raw["EI"], 0.0
    if raw["EI_xi"] is None or raw["EI_eta"] is None:
        missing = "EI_eta" if raw["EI_xi"] is not None else "EI_xi" if raw["EI_eta"] is not None else "EI"
        raise where.error(f"{path}.{missing}", "missing (bending rigidity, N*m^2: EI for an isotropic section, "
                                               "or EI_xi and EI_eta; EI = 0 for a cable)")
    xi, eta = raw["EI_xi"], raw["EI_eta"]
    if xi.start < eta.start or xi.end < eta.end:
        raise where.error(f"{path}.EI_xi", f"xi is the axis of the maximum rigidity (II.1): expected EI_xi >= "
                                           f"EI_eta = {eta.low:g} N*m^2, got {xi.low:g}; swap them and add 90 to "
                                           f"principal_axis_angle_deg")
    angle = math.radians(raw["principal_axis_angle_deg"] or 0.0)
    return xi, eta, angle


def _segment(raw: dict, index: int, s0: float, env: Environment, where: Where) -> SegmentSpec:
    path = f"segments[{index}]"
    poisson = raw["poisson_ratio"]
    parts = tuple(_section_part(p, f"{path}.section[{i}]", poisson, where)
                  for i, p in enumerate(raw["section"] or ()))
    props = section_properties(parts) if parts else None
    EI_xi, EI_eta, angle = _bending_rigidities(raw, path, props, where)

    # EA, GI_p and the mass given explicitly override the section's values: the
    # section fixes the bending rigidities and principal axes (App. A), while a
    # composite line (flexible pipe, umbilical) has axial, torsional and bending
    # moduli that no single E reproduces.
    EA = raw["EA"] if raw["EA"] is not None else (Linear.const(props.EA) if props else None)
    if EA is None:
        raise where.error(f"{path}.EA", "missing (extensional rigidity, N)")
    # GI_p may override the section's estimate, which is approximate (see section_properties).
    GI_p = raw["GI_p"] if raw["GI_p"] is not None else (Linear.const(props.GI_p) if props else None)
    if GI_p is None:
        # (EI_xi + EI_eta) / (2 (1 + nu)): exact for a circular tube (G J = E I / (1 + nu)).
        GI_p = Linear((EI_xi.start + EI_eta.start) / (2 * (1 + poisson)),
                      (EI_xi.end + EI_eta.end) / (2 * (1 + poisson)))
        if GI_p.low <= 0:
            GI_p = Linear.const(1.0)  # a cable: torsion is not modelled, any positive value will do
    mass = _mass_per_length(raw, path, props, env, where)
    outer = raw["outer_diameter"]
    if raw["inner_diameter"] >= outer.low:
        raise where.error(f"{path}.inner_diameter", f"expected less than outer_diameter = {outer.low:g} m, "
                                                    f"got {raw['inner_diameter']:g}")
    buoyancy = None
    if raw["buoyancy"] is not None:
        b = raw["buoyancy"]
        if b["outer_diameter"] <= outer.low:
            raise where.error(f"{path}.buoyancy.outer_diameter", f"expected more than the segment's outer_diameter "
                                                                 f"= {outer.low:g} m, got {b['outer_diameter']:g}")
        buoyancy = Buoyancy(b["outer_diameter"], b["mass_per_length"], b["coverage"])
    damping = raw["damping"] if raw["damping"] is not None else {"translational": 0.0, "rotational": 0.0}
    D_h = raw["hydrodynamic_diameter"]
    D_m = None
    if D_h is None:
        # Drag scales with the diameter, so modules covering a fraction of the
        # length add that fraction of their extra diameter (smeared).
        extra = 0.0 if buoyancy is None else buoyancy.coverage * buoyancy.outer_diameter
        keep = 1.0 if buoyancy is None else 1.0 - buoyancy.coverage
        D_h = outer.map(lambda d: keep * d + extra)
        if buoyancy is not None:
            # the added mass and the water's inertia scale with the displaced volume, D^2:
            # smeared, the covered fraction's D_b^2 and the rest's D_o^2
            c, D_b = buoyancy.coverage, buoyancy.outer_diameter
            D_m = outer.map(lambda d: math.sqrt((1.0 - c) * d * d + c * D_b * D_b))
    return SegmentSpec(index=index, name=raw["name"] or f"segment {index}", s0=s0, s1=s0 + raw["length"],
                       EA=EA, EI_xi=EI_xi, EI_eta=EI_eta, principal_axis_angle=angle, GI_p=GI_p,
                       outer_diameter=outer, inner_diameter=raw["inner_diameter"], mass_per_length=mass,
                       buoyancy=buoyancy, hydrodynamic_diameter=D_h, C_Dn=raw["C_Dn"], C_Dt=raw["C_Dt"],
                       C_a=raw["C_a"], section=parts,
                       damping_translational=damping["translational"], damping_rotational=damping["rotational"],
                       inertia_diameter=D_m, poisson_ratio=poisson)


def _mass_per_length(raw: dict, path: str, props, env: Environment, where: Where) -> Linear:
    mass, weight = raw["mass_per_length"], raw["weight_per_length"]
    if mass is not None and weight is not None:
        raise where.error(f"{path}.weight_per_length", "give mass_per_length or weight_per_length, not both")
    if weight is not None:
        mass = weight.map(lambda w: w / env.gravity)
    if mass is None and props is not None and props.mass_per_length > 0:
        mass = Linear.const(props.mass_per_length)  # an explicit mass overrides the densities
    if mass is None:
        raise where.error(f"{path}.mass_per_length", "missing (mass per length in air, empty, kg/m; or "
                                                     "weight_per_length in N/m)")
    return mass


def _environment(raw: dict | None, where: Where) -> Environment:
    raw = raw if raw is not None else _read_table({}, ENVIRONMENT_KEYS, "environment", where)
    water = raw["medium"] == "water"
    if water and raw["water_depth"] is None:
        raise where.error("environment.water_depth", "missing (depth of the seabed below the sea surface, m; "
                                                     "or medium = \"air\")")
    if not water:
        for name in ("water_depth", "current", "seabed", "waves"):
            if raw[name] is not None:
                raise where.error(f"environment.{name}", "not used in air (medium = \"air\"); remove it")
    low, high = WATER_DENSITY_RANGE
    if water and not low <= raw["water_density"] <= high:
        raise where.error("environment.water_density", f"expected a density of water in [{low:g}, {high:g}] kg/m^3 "
                                                       f"(sea water 1025; a density in t/m^3?), got "
                                                       f"{show(raw['water_density'])}")
    if water and raw["bottom_height_above_seabed"] >= raw["water_depth"]:
        raise where.error("environment.bottom_height_above_seabed",
                          f"expected less than water_depth = {raw['water_depth']:g} m, "
                          f"got {raw['bottom_height_above_seabed']:g}")
    current = _current(raw["current"], raw["water_depth"], where) if raw["current"] is not None else None
    seabed = raw["seabed"]["stiffness"] if raw["seabed"] is not None else None
    seabed_damping = raw["seabed"]["damping"] if raw["seabed"] is not None else 0.0
    waves = read_waves(raw["waves"], raw["water_depth"], raw["gravity"], where) if raw["waves"] is not None else None
    if waves is not None:
        waves = dataclasses.replace(waves, loads_on_riser=raw["waves"]["loads_on_riser"])
    return Environment(medium=raw["medium"], gravity=raw["gravity"], water_depth=raw["water_depth"],
                       water_density=raw["water_density"] if water else 0.0,
                       bottom_height_above_seabed=raw["bottom_height_above_seabed"] if water else 0.0,
                       current=current, seabed_stiffness=seabed, waves=waves, seabed_damping=seabed_damping)


#: The fastest current a scene may give (m/s): the strongest tidal races reach about 10 m/s
#: (Saltstraumen); twice that is beyond any sea, a unit slip (cm/s for m/s, say).
CURRENT_SPEED_LIMIT = 20.0


def _current(raw: dict, water_depth: float, where: Where) -> Current:
    pairs = raw["profile"]
    depths = [d for d, _ in pairs]
    for i, (depth, speed) in enumerate(pairs):
        if depth < 0 or depth > water_depth:
            raise where.error(f"environment.current.profile[{i}]", f"expected a depth in [0, water_depth = "
                                                                   f"{water_depth:g}] m, got {depth:g}")
        if speed < 0:
            raise where.error(f"environment.current.profile[{i}]", f"expected a speed >= 0 (m/s; the direction "
                                                                   f"is direction_deg), got {speed:g}")
        if speed > CURRENT_SPEED_LIMIT:
            raise where.error(f"environment.current.profile[{i}]", f"expected a speed of at most "
                                                                   f"{CURRENT_SPEED_LIMIT:g} m/s (beyond any sea "
                                                                   f"current: a unit slip?), got {speed:g}")
        if i and depth <= depths[i - 1]:
            raise where.error(f"environment.current.profile[{i}]", f"expected depths increasing downwards, got "
                                                                   f"{depth:g} m after {depths[i - 1]:g} m")
    return Current(direction=math.radians(raw["direction_deg"]), depths=tuple(depths),
                   speeds=tuple(v for _, v in pairs))


#: The atmosphere's pressure (Pa) above which contents.overpressure is counted (App. C: "an internal
#: overpressure, p, above the atmospheric"): the absolute internal pressure is
#: ATMOSPHERIC_PRESSURE + p + p_i', p_i' = rho_i g (h_i - y) below h_i and 0 above (II.7).
ATMOSPHERIC_PRESSURE = 101325.0


def _check_above_vacuum(raw: dict, h_i: float, top_y: float | None, env: Environment, bores: set,
                        where: Where) -> None:
    """Refuse an overpressure whose absolute internal pressure is below vacuum at a fixed end.

    Whatever shape the riser takes it passes through its fixed ends: the bottom (the origin, y = 0)
    and a top with a fixed y.  At the higher of them the absolute internal pressure is
    ATMOSPHERIC_PRESSURE + p + rho_i g max(h_i - y, 0); below zero no fluid holds it (a suction of
    2e5 Pa gave an effective tension of +p A_i, a pipe pulled taut by a pressure no pipe can hold).
    """
    p = raw["overpressure"]
    if p >= -ATMOSPHERIC_PRESSURE or bores == {0.0}:
        return
    y = max(0.0, top_y) if top_y is not None else 0.0
    absolute = ATMOSPHERIC_PRESSURE + p + raw["density"] * env.gravity * max(h_i - y, 0.0)
    if absolute >= 0.0:
        return
    least = p - absolute
    where_ = "the top end" if top_y is not None and top_y > 0.0 else "the bottom end"
    raise where.error("contents.overpressure", f"expected at least {least:.6g} Pa: the absolute internal pressure "
                                               f"{ATMOSPHERIC_PRESSURE:g} + p + rho_i g (h_i - y) at {where_} "
                                               f"(y = {y:g} m) would be {absolute:.6g} Pa, below vacuum; got {p:g}")


def _contents(raw: dict | None, segments: Sequence[SegmentSpec], top_y: float | None, env: Environment,
              where: Where) -> Contents:
    raw = raw if raw is not None else _read_table({}, CONTENTS_KEYS, "contents", where)
    bores = {seg.inner_diameter for seg in segments}
    if raw["density"] > 0 and bores == {0.0}:
        raise where.error("contents.density", "no segment has an inner_diameter: there is nowhere for contents")
    if raw["overpressure"] != 0 and bores == {0.0}:
        # A_i = 0 everywhere: the pressure would act on nothing, ignored without a word (a forgotten bore)
        raise where.error("contents.overpressure", "no segment has an inner_diameter: there is nowhere for an "
                                                   "internal pressure to act")
    if raw["flow_speed"] != 0:
        if raw["density"] == 0:
            raise where.error("contents.flow_speed", "flow needs contents: give contents.density > 0")
        if len(bores) > 1:
            raise where.error("contents.flow_speed", f"internal flow needs the same inner_diameter on every segment "
                                                     f"(A_i constant along s, II.65), got {sorted(bores)} m")
    h_i = raw["free_surface_elevation"]
    if h_i is None:
        # Full to the top when the top elevation is known, else to the sea surface.
        h_i = top_y if top_y is not None else env.h_w
    _check_above_vacuum(raw, h_i, top_y, env, bores, where)
    return Contents(density=raw["density"], flow_speed=raw["flow_speed"], overpressure=raw["overpressure"],
                    free_surface_elevation=h_i)


def _end(raw: dict, which: str, where: Where) -> EndSpec:
    path = f"ends.{which}"
    pos = [raw[c] for c in "xyz"]
    if which == "bottom":
        for c, v in zip("xyz", pos):
            if v != FREE and v != 0.0:
                shift = (f"; for a bottom end {v:g} m above the seabed give environment.bottom_height_above_seabed "
                         f"= {v:g} and subtract {v:g} from ends.top.y" if c == "y" and isinstance(v, (int, float))
                         and v > 0 else f"; put the origin at the bottom end: move ends.top.{c} (and any reference_point) "
                         f"by {-v:+g} m" if isinstance(v, (int, float)) else "")
                raise where.error(f"{path}.{c}", f"the origin is the bottom end (seed II.2): expected 0 or \"free\", "
                                                 f"got {show(v)}{shift}")
    offset = raw.get("vessel_offset", (0.0, 0.0))
    for c, i, d in (("x", 0, offset[0]), ("z", 2, offset[1])):
        if d != 0.0:
            if pos[i] == FREE:
                raise where.error(f"{path}.vessel_offset", f"{c} is free: an offset applies to a fixed position")
            pos[i] = pos[i] + d
    force = raw["force"] or (0.0, 0.0, 0.0)
    moment = raw["moment"] or (0.0, 0.0, 0.0)
    torsion = raw["torsion"]
    psi = raw["psi_deg"]
    if torsion == "fixed" and psi is None:
        psi = 0.0
    return EndSpec(which=which, position=tuple(None if v == FREE else float(v) for v in pos),
                   force=force, force_given=tuple(f != 0.0 for f in force), force_on=raw["force_on"],
                   orientation=raw["orientation"],
                   phi=None if raw["phi_deg"] is None else math.radians(raw["phi_deg"]),
                   theta=None if raw["theta_deg"] is None else math.radians(raw["theta_deg"]),
                   torsion=torsion, psi=None if psi is None else math.radians(psi), moment=moment)


def _solver(raw: dict | None, where: Where) -> SolverSpec:
    raw = raw if raw is not None else _read_table({}, SOLVER_KEYS, "solver", where)
    out = raw["output"] if raw["output"] is not None else _read_table({}, OUTPUT_KEYS, "solver.output", where)
    if raw["order"] % 2 or raw["order"] < 2:
        raise where.error("solver.order", f"expected an even integer >= 2 (Lobatto IIIA: 4, 6, 8), got {raw['order']}")
    if out["points"] < 2:
        raise where.error("solver.output.points", f"expected at least 2 points, got {out['points']}")
    return SolverSpec(tol=raw["tol"], order=raw["order"], max_nodes=raw["max_nodes"],
                      initial_guess=raw["initial_guess"], guess_bow=raw["guess_bow"],
                      output=OutputSpec(points=out["points"], csv=out["csv"], plot=out["plot"]))


def _check_name(name: str, where: Where) -> str:
    if not name.strip():
        raise where.error("riser.name", "expected a non-empty string")
    if any(ch in name for ch in "/\\\0") or name.strip() in (".", ".."):
        raise where.error("riser.name", f"used as a directory name (results/<name>/): no slashes, got {show(name)}")
    return name.strip()


def parse_raw(text: str, label: str = "scene.toml") -> dict:
    """The TOML text as a dict (not yet validated); a syntax error is a one-line :class:`SceneError`."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise Where(label).error("", f"TOML syntax: {' '.join(str(exc).split())}") from None


def parse_scene(text: str, label: str = "scene.toml") -> Scene:
    """A validated :class:`Scene` from TOML text (``label`` names it in messages)."""
    return scene_from_raw(parse_raw(text, label), label)


def scene_from_raw(raw: Mapping[str, Any], label: str = "scene.toml") -> Scene:
    """A validated :class:`Scene` from the parsed TOML dict (what a continuation edits and re-reads)."""
    where = Where(label)
    if "base" in raw and "vary" in raw:
        # a sweep description (scenes/SWEEPS.md) given where a scene is expected: say what it is
        raise where.error("base", "this is a sweep file (base, vary), not a scene: run `riser sweep` on it, "
                                  "or `riser solve` on its base scene")
    root = _read_table(raw, ROOT_KEYS, "", where)
    env = _environment(root["environment"], where)
    segments = []
    s0 = 0.0
    for i, seg_raw in enumerate(root["segments"]):
        seg = _segment(seg_raw, i, s0, env, where)
        segments.append(seg)
        s0 = seg.s1
    _check_bending(segments, where)
    _check_principal_axes(segments, where)
    _check_curvature_points(root["dynamics"], s0, where)
    ends = root["ends"]
    bottom = _end(ends["bottom"], "bottom", where)
    top = _end(ends["top"], "top", where)
    _check_above_seabed(top, env, where)
    _check_ends_apart(bottom, top, s0, where)
    contents = _contents(root["contents"], segments, top.position[1], env, where)
    scene = Scene(path=label, name=_check_name(root["riser"]["name"], where),
                  description=root["riser"]["description"], segments=tuple(segments), contents=contents,
                  environment=env, bottom=bottom, top=top, solver=_solver(root["solver"], where),
                  continuation=_continuation(root["continuation"], raw, where),
                  dynamics=_dynamics(root["dynamics"], label, where, ends["top"].get("vessel_offset", (0.0, 0.0))),
                  raw=copy.deepcopy(dict(raw)))
    if root["vessel"] is not None:
        scene = dataclasses.replace(scene, vessel=_vessel(root["vessel"], scene, ends["top"], where))
    elif env.waves is not None and not env.waves.loads_on_riser:
        raise where.error("environment.waves.loads_on_riser", "false without a [vessel]: the sea would do nothing; "
                                                              "give a [vessel] with its RAOs, or remove the key")
    check_end_conditions(scene, where)
    return scene


def _vessel(raw: dict, scene: Scene, top_raw: dict, where: Where) -> Vessel:
    """The ``[vessel]`` table: its RAO table read, and, with ``[environment.waves]``, the carried end's
    motion in that sea (:mod:`analysis.raos`).  A prescribed motion of the same end is refused: the
    two would need one reference point and one ramp, and which of them the user meant is not ours to
    guess."""
    end = raw["end"]
    if scene.dynamics.motion(end) is not None:
        raise where.error("vessel.end", f"the {end} end is moved by [vessel] and by [dynamics.{end}_motion]; "
                                        f"give one of them (the vessel's motion comes from its RAOs in the waves)")
    if not scene.environment.in_water:
        raise where.error("vessel", "not used in air (medium = \"air\"); remove it")
    source = raw["rao_file"]
    file = Path(source) if Path(source).is_absolute() else Path(scene.path).parent / source
    table = read_rao_table(file, "vessel.rao_file", where)
    dx, dz = top_raw.get("vessel_offset", (0.0, 0.0)) if end == "top" else (0.0, 0.0)
    x, y, z = raw["rao_origin"]
    origin = (x + dx, y, z + dz)
    heading = math.radians(raw["heading_deg"])
    components = wave_components(scene)
    waves = scene.environment.waves
    # the same sea moves the vessel and loads the riser: by default both grow over the waves' ramp
    # (a vessel started at full motion jumps its end's velocity at t = 0)
    ramp = raw["ramp"] if raw["ramp"] is not None else (float(waves.ramp or 0.0) if waves is not None else 0.0)
    motion = None
    if components is not None:
        _check_headings(table, components.direction, heading, where)
        _check_regular_frequency(table, scene, components.omega, where)
        motion = vessel_motion_spec(table, components, origin, heading, ramp)
    return Vessel(rao_file=source, table=table, origin=origin, heading=heading, end=end, ramp=ramp,
                  motion=motion)


def _check_headings(table, directions, heading: float, where: Where) -> None:
    """Every wave component's heading relative to the vessel within the table's headings."""
    spread = len({round(float(b), 12) for b in directions}) > 1
    for b in directions:
        beta = math.degrees(b - heading)
        if table.covers_heading(beta) is None:
            who = (f"a component of the spread sea (travelling towards {math.degrees(b) % 360.0:g} deg) meets the "
                   f"vessel at {beta % 360.0:g} deg (its direction - vessel.heading_deg)" if spread else
                   f"the waves meet the vessel at {beta % 360.0:g} deg (environment.waves.direction_deg - "
                   f"vessel.heading_deg)")
            raise where.error("vessel.heading_deg", f"{who}, outside the headings "
                                                    f"{table.heading_deg[0]:g}..{table.heading_deg[-1]:g} deg of "
                                                    f"{table.source}")


def _check_regular_frequency(table, scene: Scene, omega, where: Where) -> None:
    """A regular wave's frequency within the table's (an irregular sea's components outside it get no
    motion, scenes/README.md): a regular wave outside it is a table that does not fit the scene."""
    if scene.environment.waves.kind != "regular":
        return
    lo, hi = table.omega[0], table.omega[-1]
    if not lo <= float(omega[0]) <= hi:
        raise where.error("environment.waves.period", f"the wave's period {scene.environment.waves.period:g} s is "
                                                      f"outside the periods {2 * math.pi / hi:.4g}..{2 * math.pi / lo:.4g} "
                                                      f"s of the RAO table {table.source}")


def scene_with_value(scene: Scene, path: KeyPath | str, value: float) -> Scene:
    """The scene read again with the value named by ``path`` set to ``value``.

    Parameters
    ----------
    scene : Scene
    path : KeyPath or str
        A key path as ``--continue`` takes it (``segments[0].EI``, ``ends.top.vessel_offset.x``,
        ``contents.flow_speed``, ...; :mod:`analysis.keypaths`), or one resolved by :func:`key_path`.
    value : float
        In the key's SI unit (scenes/README.md).

    Returns
    -------
    Scene
        Turned as ``scene`` is (``plan_turn``, :func:`analysis.plan_turn.turned_scene`).

    Raises
    ------
    SceneError
        A key the scene does not have, or a scene that is invalid with the value (one line naming the key).
    """
    if isinstance(path, str):
        path = key_path(scene, path, origin="scene_with_value")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SceneError(f"{scene.path}: {path.text}: expected a number (the key's unit), got {value!r}")
    changed = scene_from_raw(path.with_value(scene.raw, value), scene.path)
    # a scene an analysis solves turned (analysis.plan_turn) stays turned: one analysis, one set of axes
    return turned_scene(changed, scene.plan_turn) if scene.plan_turn else changed


def key_path(scene: Scene, text: str, origin: str = "--continue") -> KeyPath:
    """The :class:`~analysis.keypaths.KeyPath` of ``text`` in ``scene``; a one-line SceneError naming ``origin``."""
    return resolve_key_path(scene.raw, text, scene.path, origin)


def _continuation(table: dict | None, raw: Mapping[str, Any], where: Where) -> ContinuationSpec | None:
    if table is None:
        return None
    path = resolve_key_path(raw, table["parameter"], label=where.label, origin="continuation.parameter")
    if table["switch_branch"] and table["method"] != "arclength":
        raise where.error("continuation.switch_branch", "branch switching needs method = \"arclength\"")
    return ContinuationSpec(parameter=path.text, to=table["to"], start=table["from"], steps=table["steps"],
                            method=table["method"], monitor=table["monitor"], switch_branch=table["switch_branch"])


_ROTATIONS = ("roll", "yaw", "pitch")


def _motion_series(source: str, label: str, path: str, where: Where) -> tuple[tuple, tuple]:
    """The time series of a motion from its CSV file: (times, ((dof, values), ...)) in s, m and rad."""
    file = Path(source) if Path(source).is_absolute() else Path(label).parent / source
    lines = [line for line in read_scene_data(file, "time series", path, where).splitlines() if line.strip()]
    if len(lines) < 3:
        raise where.error(path, f"{file}: expected a header line and at least two rows, got {len(lines)} lines")
    header = [h.strip() for h in lines[0].split(",")]
    if header[0] != "t" or len(header) < 2:
        raise where.error(path, f"{file}: expected a header t,<dof>,... with dofs from {', '.join(MOTION_DOFS)}, "
                                f"got {show(lines[0])}")
    for name in header[1:]:
        if name not in MOTION_DOFS:
            raise where.error(path, f"{file}: unknown column {show(name)}; expected one of "
                                    f"{', '.join(MOTION_DOFS)}{did_you_mean(name, MOTION_DOFS)}")
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise where.error(path, f"{file} line {k}: expected {len(header)} numbers, got {show(line)}") from None
        if len(values) != len(header) or not all(math.isfinite(v) for v in values):
            raise where.error(path, f"{file} line {k}: expected {len(header)} finite numbers, got {show(line)}")
        for name, value in zip(header[1:], values[1:]):
            # a translation is bounded as the harmonics' amplitudes are (MAGNITUDE_LIMITS)
            if name not in _ROTATIONS and abs(value) > MAGNITUDE_LIMITS["m"]:
                raise where.error(path, f"{file} line {k}: {name} = {value:g} m: expected a magnitude of at most "
                                        f"{MAGNITUDE_LIMITS['m']:g} m (beyond any riser: a unit slip?)")
        rows.append(values)
    times = tuple(r[0] for r in rows)
    if any(b <= a for a, b in zip(times[:-1], times[1:])):
        raise where.error(path, f"{file}: the times t must increase from row to row")
    if len(set(header)) != len(header):
        raise where.error(path, f"{file}: a column appears twice in the header {show(lines[0])}")
    series = []
    for j, name in enumerate(header[1:], start=1):
        scale = math.pi / 180.0 if name in _ROTATIONS else 1.0
        series.append((name, tuple(scale * r[j] for r in rows)))
    return times, tuple(series)


def _motion(raw: dict | None, label: str, path: str, where: Where,
            offset: tuple = (0.0, 0.0)) -> MotionSpec | None:
    """One end's motion table; ``offset`` the end's vessel offset [dx, dz] (m), which moves the
    vessel and so its motion origin, the reference point."""
    if raw is None:
        return None
    harmonics = []
    for i, h in enumerate(raw["harmonics"] or ()):
        scale = math.pi / 180.0 if h["dof"] in _ROTATIONS else 1.0
        if h["dof"] not in _ROTATIONS:
            _within_limit(h["amplitude"], "m", f"{path}.harmonics[{i}].amplitude", where)
        harmonics.append(Harmonic(h["dof"], scale * h["amplitude"], h["period"], math.radians(h["phase_deg"])))
    times, series = ((), ())
    if raw["time_series"] is not None:
        times, series = _motion_series(raw["time_series"], label, f"{path}.time_series", where)
    if not harmonics and not series:
        raise where.error(path, "expected harmonics or a time_series (a motion that moves)")
    reference = raw["reference_point"]
    if reference is not None:
        reference = (reference[0] + offset[0], reference[1], reference[2] + offset[1])
    return MotionSpec(tuple(harmonics), times, series, raw["ramp"], raw["time_series"] or "", reference)


def _dynamics(raw: dict | None, label: str, where: Where, top_offset: tuple = (0.0, 0.0)) -> DynamicsSpec:
    if raw is None:
        return DynamicsSpec()
    if raw["order"] % 2 or raw["order"] < 4:
        raise where.error("dynamics.order", f"expected an even integer >= 4 (Lobatto IIIA: 4, 6, 8), got {raw['order']}")
    if not 0.0 <= raw["rho_inf"] <= 1.0:
        raise where.error("dynamics.rho_inf", f"expected a number in [0, 1], got {show(raw['rho_inf'])}")
    if raw["dt"] is not None and raw["dt_max"] is not None and raw["dt"] > raw["dt_max"]:
        raise where.error("dynamics.dt", f"expected at most dynamics.dt_max = {show(raw['dt_max'])} s (the longest "
                                         f"step), got {show(raw['dt'])}")
    return DynamicsSpec(duration=raw["duration"], tol=raw["tol"], rho_inf=raw["rho_inf"],
                        output_interval=raw["output_interval"], dt=raw["dt"], dt_max=raw["dt_max"], order=raw["order"],
                        max_interval=raw["max_interval"], max_steps=raw["max_steps"],
                        curvature_at=tuple(raw["curvature_at"]), touchdown_band=raw["touchdown_band"],
                        top_motion=_motion(raw["top_motion"], label, "dynamics.top_motion", where, top_offset),
                        bottom_motion=_motion(raw["bottom_motion"], label, "dynamics.bottom_motion", where))


def _check_above_seabed(end: EndSpec, env: Environment, where: Where) -> None:
    """A fixed end cannot lie below the flat seabed (y_seabed = -bottom_height_above_seabed).

    The bottom end is the origin, at or above the seabed by construction; a top
    end below it is a sign slip (the solver would otherwise search for an
    equilibrium inside the soil and fail after hundreds of Newton iterations).
    """
    y = end.position[1]
    if env.in_water and y is not None and y < env.y_seabed:
        raise where.error(f"ends.{end.which}.y", f"expected at or above the seabed (y >= {env.y_seabed + 0.0:g} m: the "
                                                 f"origin is the bottom end, y up), got {y:g}")


def _check_ends_apart(bottom: EndSpec, top: EndSpec, length: float, where: Where) -> None:
    """Two fixed ends at one point (to 1e-9 L) give the riser no chord: the initial shape has no
    direction, the solver a singular Jacobian (a loop through one point is not a scene it solves)."""
    if any(p is None for p in bottom.position + top.position):
        return
    gap = math.dist(bottom.position, top.position)
    if gap <= 1e-9 * length:
        at = ", ".join(f"{v:g}" for v in top.position)
        raise where.error("ends.top", f"expected the top end away from the bottom end, got both at ({at}) m")


def _check_curvature_points(raw: dict | None, length: float, where: Where) -> None:
    """Every ``dynamics.curvature_at`` arc length lies on the riser, 0 <= s <= L (m): a point off it
    would be read at the nearest end, a channel named for a place the riser does not have."""
    for i, s in enumerate((raw or {}).get("curvature_at") or ()):
        if not 0.0 <= s <= length:
            raise where.error(f"dynamics.curvature_at[{i}]", f"expected an arc length in [0, {length:g}] m "
                                                            f"(s from the bottom end along the riser), got {s:g}")


def _check_bending(segments: Sequence[SegmentSpec], where: Where) -> None:
    """EI > 0 everywhere (a rod) or EI = 0 everywhere (a cable): the rod model divides by EI.  A cable
    has no moment equations, so a rotational damping given for it would act on nothing."""
    if all(seg.bending_free for seg in segments):
        for seg in segments:
            if seg.damping_rotational > 0.0:
                raise where.error(f"segments[{seg.index}].damping.rotational",
                                  "a cable (EI = 0) has no moment equations (II.106-II.108) for a rotational "
                                  "damping to act in; leave it out, or give the line EI > 0")
        return
    for seg in segments:
        if min(seg.EI_eta.start, seg.EI_eta.end) <= 0.0:
            raise where.error(f"segments[{seg.index}].{'EI' if seg.isotropic else 'EI_eta'}",
                              "EI = 0 on part of a riser that bends elsewhere: the rod model divides by EI "
                              "(II.107, II.108); give EI > 0 here, or EI = 0 on every segment (a cable)")


def _check_principal_axes(segments: Sequence[SegmentSpec], where: Where) -> None:
    """The model's xi, eta are the principal axes everywhere (II.1, assumption 7): one angle for all."""
    angles = {seg.principal_axis_angle for seg in segments if not seg.isotropic}
    if len(angles) > 1:
        seg = next(s for s in segments[1:] if not s.isotropic and s.principal_axis_angle != min(angles, key=abs))
        raise where.error(f"segments[{seg.index}].principal_axis_angle_deg",
                          f"the principal axes turn between segments ({sorted(math.degrees(a) for a in angles)} deg): "
                          f"psi would jump at the join, which the model does not carry; use one angle")


def read_scene_text(path: str | Path, kind: str = "scene") -> str:
    """The text of a scene file (or of another ``kind`` of TOML file, ``"sweep"``: the word of the
    messages); a missing, unreadable or non-UTF-8 file is a one-line SceneError.  A leading
    byte-order mark (Windows editors write one) is skipped, as in a motion's CSV: TOML does not allow it."""
    label = str(path)
    p = Path(path)
    if p.is_dir():
        raise SceneError(f"{label}: a directory, not a {kind} file (give the .toml file in it)")
    if not p.is_file():
        raise SceneError(f"{label}: no such {kind} file")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise SceneError(f"{label}: cannot read: {exc.strerror}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise SceneError(f"{label}: not UTF-8 text (byte {exc.start})") from None


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file.

    Parameters
    ----------
    path : str or Path
        A TOML file in the format of ``scenes/README.md``.

    Returns
    -------
    Scene
        Frozen, SI units, angles in radians.

    Raises
    ------
    SceneError
        One line: ``<path>: <key path>: <what was expected>, got <value>``.
    """
    return parse_scene(read_scene_text(path), str(path))
