"""Which unknowns a scene needs: planar or 3-D, rod or cable, with or without torsion (pure predicates).

:func:`model_shape` decides from the scene alone, before any load is chosen:
planar when the ends, the loads and the current lie in the vertical x-y plane
and nothing twists; the cable model when EI = 0 on every segment; torsion in
3-D unless the sections are isotropic and the twist is zero by II.106.
:class:`StateRows` reads the states of a generated variant by name.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .scene import Scene, SegmentSpec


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


def principal_psi(scene: Scene, psi_ref: float) -> float:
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
            psi = principal_psi(scene, end.psi)
            if not _near_multiple(psi, math.pi / 2):
                out.append(f"at the {end.which} end the principal axes are at {math.degrees(psi):g} deg to the plane "
                           f"(neither along nor across it)")
    return out


def _planar_axis(scene: Scene) -> str:
    fixed = [e for e in scene.ends if e.torsion == "fixed"]
    if not fixed or all(seg.isotropic for seg in scene.segments):
        return "eta"
    return "eta" if _near_multiple(principal_psi(scene, fixed[0].psi), math.pi) else "xi"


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


def three_d_ends(scene: Scene) -> Scene:
    """The planar scene's ends as the 3-D model reads them: a clamped end's theta, implicit 0 in the plane, given."""
    ends = {e.which: (dataclasses.replace(e, theta=0.0) if e.orientation == "clamped" and e.theta is None else e)
            for e in scene.ends}
    return dataclasses.replace(scene, bottom=ends["bottom"], top=ends["top"])


def lifted_shape(scene: Scene, why: str, torsion: bool | None = None) -> tuple[Scene, ModelShape]:
    """A planar scene as the 3-D model reads it: (its ends by :func:`three_d_ends`, the 3-D ModelShape).

    The 3-D model solves a planar problem exactly (z = theta = psi = 0 and the out-of-plane forces and
    curvatures zero): what the out-of-plane modes about a planar static state and a continuation that
    leaves the plane from it need.  ``torsion`` as a 3-D scene would need it (:func:`_torsion_needed`
    of the lifted ends) unless given; ``why`` is added to the shape's reasons.
    """
    lifted = three_d_ends(scene)
    shape = model_shape(scene)
    if torsion is None:
        torsion = False if shape.cable else _torsion_needed(lifted)[0]
    return lifted, ModelShape(planar=False, cable=shape.cable, torsion=bool(torsion) and not shape.cable,
                              planar_axis="eta", reasons=shape.reasons + (why,))


def in_plane_rigidity(seg: SegmentSpec, shape: ModelShape):
    """The principal rigidity (Linear) that bends in the plane of a planar model."""
    return seg.EI_xi if shape.planar and shape.planar_axis == "xi" else seg.EI_eta


class StateRows:
    """State name -> row of w (the generated ``STATE_INDEX``), or None when the variant does not
    have the state (it is zero there: z of a planar variant, Q of a cable)."""

    def __init__(self, module):
        self.states = tuple(module.STATES)
        self.index = dict(module.STATE_INDEX)
        self.n = len(self.states)

    def __getitem__(self, name: str) -> int | None:
        return self.index.get(name)

    def value(self, w: np.ndarray, name: str) -> float:
        """The state ``name`` of one point's states w (N,), 0 where the variant does not have it."""
        i = self.index.get(name)
        return 0.0 if i is None else float(w[i])
