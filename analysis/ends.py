"""End conditions (seed II.15): the scene's ends -> the scalar conditions the model needs, counted and checked.

:func:`end_conditions` lists the conditions of both ends for a model shape
(positions or force balances, tangent angles or bending moments, twist or
torque, s*(0) = 0); :func:`check_end_conditions` refuses a scene that gives
more or fewer than the N unknowns of its model, or leaves a rigid-body motion
free, with a one-line message naming the end.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from .messages import Where
from .scene import EndSpec, Scene
from .shape import model_shape


@dataclasses.dataclass(frozen=True)
class ConditionSpec:
    """One scalar end condition, before it becomes a :class:`~solvers.problem.BoundaryCondition`.

    Attributes
    ----------
    end : EndSpec
    kind : str
        ``position`` (component = x, y, z), ``force`` (x, y, z: force balance),
        ``tangent`` (phi, theta), ``bending`` (xi, eta: M = applied), ``twist``
        (psi), ``torque`` (zeta: M^zeta = applied), ``arc`` (s* = 0),
        or ``conflict`` (a condition the end gives twice; never valid).
    component : str
    label : str
    """

    end: EndSpec | None
    kind: str
    component: str
    label: str


def _position_conditions(end: EndSpec, components: str) -> list[ConditionSpec]:
    out = []
    for c in components:
        i = "xyz".index(c)
        fixed = end.position[i]
        if fixed is not None:
            out.append(ConditionSpec(end, "position", c, f"{c} = {fixed:g}"))
            if end.force_given[i]:
                out.append(ConditionSpec(end, "conflict", c, f"F_{c} = {end.force[i]:g} on the fixed {c}"))
        else:
            wall = " (on the wall)" if end.force_on == "wall" else ""
            out.append(ConditionSpec(end, "force", c, f"F_{c} = {end.force[i]:g}{wall}"))
    return out


def _orientation_conditions(end: EndSpec, planar: bool) -> list[ConditionSpec]:
    out = []
    angles = ("phi",) if planar else ("phi", "theta")
    if end.orientation == "clamped":
        for a in angles:
            value = getattr(end, a)
            if value is not None:
                out.append(ConditionSpec(end, "tangent", a, f"{a} = {math.degrees(value):g} deg"))
        if end.has_moment and _bending_part_of_moment(end) > 0:
            out.append(ConditionSpec(end, "conflict", "moment", "a bending moment at the clamped end"))
    else:
        for a in angles:
            if getattr(end, a) is not None:
                out.append(ConditionSpec(end, "conflict", a, f"{a}_deg given at a pinned end"))
        for b in (("eta",) if planar else ("xi", "eta")):
            out.append(ConditionSpec(end, "bending", b, f"M^{b} = " + (f"M . {b}" if end.has_moment else "0")))
    return out


def _bending_part_of_moment(end: EndSpec) -> float:
    """|moment x tangent| at a clamped end (N*m): the part a clamp would take as a reaction."""
    if end.phi is None or end.theta is None:
        return 0.0
    t = (math.cos(end.theta) * math.cos(end.phi), math.cos(end.theta) * math.sin(end.phi), -math.sin(end.theta))
    m = end.moment
    along = sum(a * b for a, b in zip(m, t))
    return math.sqrt(max(sum(v * v for v in m) - along * along, 0.0))


def _torsion_conditions(end: EndSpec, torsion: bool) -> list[ConditionSpec]:
    """psi at a fixed end; the torque balance at a free end (only when the model keeps Omega^zeta)."""
    if end.torsion == "fixed":
        out = [ConditionSpec(end, "twist", "psi", f"psi = {math.degrees(end.psi):g} deg")]
        if end.orientation == "clamped" and end.has_moment and _bending_part_of_moment(end) == 0.0:
            out.append(ConditionSpec(end, "conflict", "moment", "a torque at the end whose torsion is fixed"))
        return out
    torque = "M . zeta" if end.has_moment else "0"
    out = [ConditionSpec(end, "torque", "zeta", f"M^zeta = {torque}")] if torsion else []
    if end.psi is not None:
        out.append(ConditionSpec(end, "conflict", "psi", "psi_deg given with torsion = \"free\""))
    return out


def end_conditions(scene: Scene, planar: bool, cable: bool, torsion: bool = True) -> list[ConditionSpec]:
    """The scalar end conditions of the scene for a model shape (seed II.15).

    Parameters
    ----------
    scene : Scene
    planar : bool
        The planar model: z, theta and psi are identically zero and drop out.
    cable : bool
        The cable model (no bending states): only positions and forces.
    torsion : bool
        Whether the 3-D model keeps the twist Omega^zeta (then a torsion condition
        per end; without it only the end whose psi is fixed gives one).

    Returns
    -------
    list of ConditionSpec
        Bottom end, top end, then s*(0) = 0.  Valid scenes give exactly N of them.
    """
    out: list[ConditionSpec] = []
    components = "xy" if planar else "xyz"
    for end in scene.ends:
        out.extend(_position_conditions(end, components))
        if cable:
            continue
        out.extend(_orientation_conditions(end, planar))
        if not planar:
            # Without Omega^zeta (isotropic, torque-free) psi is still a state: one end fixes it.
            out.extend(_torsion_conditions(end, torsion))
        elif end.torsion != "fixed" and end.psi is not None:
            # psi drops out of the planar model, but the scene still contradicts itself
            out.append(ConditionSpec(end, "conflict", "psi", "psi_deg given with torsion = \"free\""))
    out.append(ConditionSpec(None, "arc", "s_star", "s*(0) = 0"))
    return out


def describe_conditions(conditions: Sequence[ConditionSpec]) -> str:
    """``bottom: x = 0, ...; top: ...; s*(0) = 0`` on one line."""
    parts = []
    for which in ("bottom", "top"):
        labels = [c.label for c in conditions if c.end is not None and c.end.which == which]
        parts.append(f"{which}: " + ", ".join(labels))
    parts.extend(c.label for c in conditions if c.end is None)
    return "; ".join(parts)


def _check_cable_ends(scene: Scene, planar: bool, where: Where) -> None:
    for end in scene.ends:
        path = f"ends.{end.which}"
        axes = range(2 if planar else 3)
        if (end.force_on == "effective" and all(end.position[i] is None for i in axes)
                and not any(end.force[i] for i in axes)):
            # nothing holds the end: T = 0 there, and the cable's angle equations divide by T (a slack
            # end's direction is undetermined), so no collocation can start
            raise where.error(f"{path}.force", "a cable (EI = 0 on every segment) with an end free in every "
                                               "direction and no force on it is slack there (T = 0), where the "
                                               "cable's equations divide by the tension: expected a force on "
                                               "that end, or a small EI on the segments (the rod model)")
        if end.orientation == "clamped":
            raise where.error(f"{path}.orientation", "a cable (EI = 0 on every segment) cannot be clamped: expected "
                                                     "\"pinned\"")
        if end.has_moment:
            raise where.error(f"{path}.moment", "a cable (EI = 0 on every segment) carries no moment; remove it")


def _check_determinate(scene: Scene, planar: bool, cable: bool, torsion: bool, where: Where) -> None:
    """Rigid-body motions the end conditions leave free would make the problem singular."""
    for i, c in enumerate("xy" if planar else "xyz"):
        if scene.bottom.position[i] is None and scene.top.position[i] is None:
            raise where.error(f"ends.top.{c}", f"{c} is free at both ends: the riser's position along {c} is "
                                               f"undetermined; fix it at one end")
    if not planar and not cable and torsion and all(e.torsion == "free" for e in scene.ends):
        raise where.error("ends.bottom.torsion", "torsion is free at both ends: the twist angle psi is "
                                                 "undetermined; fix it at one end")


def check_end_conditions(scene: Scene, where: Where | None = None) -> None:
    """Raise :class:`SceneError` unless the ends give exactly N conditions (13 in 3-D, 7 planar, ...)."""
    where = where or Where(scene.path)
    shape = model_shape(scene)
    if shape.cable:
        _check_cable_ends(scene, shape.planar, where)
    conditions = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    conflicts = [c for c in conditions if c.kind == "conflict"]
    n = shape.n_states
    if len(conditions) != n or conflicts:
        detail = f"; over-specified: {', '.join(f'{c.end.which} {c.label}' for c in conflicts)}" if conflicts else ""
        missing = _missing_conditions(scene, shape)
        if missing:
            detail += f"; missing: {', '.join(missing)}"
        raise where.error("ends", f"{len(conditions)} conditions for the {n} unknowns of the {shape.label} model "
                                  f"({', '.join(shape.states)}): {describe_conditions(conditions)}{detail}")
    _check_determinate(scene, shape.planar, shape.cable, shape.torsion, where)


def _missing_conditions(scene: Scene, shape) -> list[str]:
    if shape.cable:
        return []
    out = []
    for end in scene.ends:
        if end.orientation == "clamped":
            for a in (("phi",) if shape.planar else ("phi", "theta")):
                if getattr(end, a) is None:
                    out.append(f"ends.{end.which}.{a}_deg (orientation = \"clamped\")")
    return out
