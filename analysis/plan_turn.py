"""A quarter turn about the vertical for a 3-D scene whose riser points along z.

The seed's Euler angles (II.14) are singular where the tangent points along +-z: the angle rates of
II.48 and II.50 divide by cos theta, and a Newton iterate or a time step that reaches theta = +-pi/2
stops there or lands on a spurious branch (measured on a suspended cable turned 90 deg about the
vertical: "converged" to T = -73 MN).  The singularity is the angles', not the riser's: the
problem is invariant under a rotation about the vertical y (gravity along -y, a flat seabed, the
current and the waves turned with the riser).  So a 3-D scene whose first shape
(:func:`analysis.guess.centreline_estimate`) comes within :data:`Z_POINTING_DEG` of z, or whose
chord's plan runs more than :data:`CHORD_TURN_DEG` from the x axis, is solved *turned*: every
inertial vector of the scene is mapped by

    X' = Q X,   Q = R_y(90 deg):  (x, y, z) -> (z, y, -x),

every direction measured from x towards z is 90 deg less, and the riser then points along x.  A
quarter turn is exact in floating point (a permutation with one sign): the turned scene's numbers
are the scene's, moved.  What is prescribed in time stays in the scene's axes (a vessel's motion,
the ``[dynamics.*_motion]`` tables: :class:`TurnedMotion` conjugates them by Q), and what a user
reads is turned back: positions, the Euler angles (C = C' Q, as :func:`user_angles`), the states of
the time series (:func:`user_states`).  The body components (tensions, shear, curvatures, moments,
velocities along the triad) do not change under the turn.

Stages (pure functions): :func:`needs_turn` (scene -> bool), :func:`turned_scene` (scene -> the
turned scene, ``plan_turn = 1``), :func:`working_scene` (the one an analysis solves),
:func:`user_positions`, :func:`user_vectors`, :func:`user_angles`, :func:`user_states` (the turned model's numbers in the
scene's axes).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from generated.rotation import rotation as euler_rotation

from .guess import centreline_estimate
from .scene import EndSpec, Scene
from .shape import model_shape

#: A tangent within this angle (deg) of the z axis in the first shape makes the analysis turn the
#: scene.  Measured on a chain-wire-chain mooring leg turned about the vertical (3-D in a current):
#: at 30 .. 75 deg from x it solved to the planar leg's tension, at 80 and 85 deg Newton's iterates
#: crossed theta = -90 deg on the first mesh and the loads' continuation ended on a compressed
#: branch (-80 MN), at 89 and 90 deg it stopped at the singularity; 14 deg covers 80 deg with margin.
Z_POINTING_DEG = 14.0
#: A 3-D scene whose chord's plan runs more than this (deg) from the x axis is turned too: Newton's
#: iterates from a first shape whose tangents turn far from x cross the singularity though the
#: solution does not come near it.  Measured on scenes/lazy_wave.toml turned about the vertical (no
#: current): solved at 40, 45 and 50 deg, failed at the singularity at 55, 60 and 90 deg; turned a
#: quarter turn, a chord more than 45 deg from x is less than 45 deg from it.
CHORD_TURN_DEG = 45.0
#: Below this fraction of the length the chord's plan projection gives no heading (a riser standing up).
PLAN_CHORD_FRACTION = 0.1
#: Q = R_y(90 deg): turned = Q @ scene axes.
QUARTER = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
#: The turn's angle about the vertical (rad): directions from x towards z are this much less.
TURN = 0.5 * math.pi


def closest_to_z(scene: Scene) -> tuple[float, float]:
    """(angle from the z axis in deg, s in m) of the first shape's tangent closest to z."""
    est = centreline_estimate(scene)
    r = np.vstack([est.x, est.y, est.z])
    d = np.gradient(r, est.s, axis=1)
    t_z = np.abs(d[2]) / np.maximum(np.linalg.norm(d, axis=0), 1e-300)
    k = int(np.argmax(t_z))
    return float(math.degrees(math.acos(min(1.0, float(t_z[k]))))), float(est.s[k])


def chord_heading(scene: Scene) -> float:
    """The plan direction of the riser's chord, bottom to top, in degrees from x towards z (of the first
    shape's ends where an end's position is free)."""
    if all(p is not None for p in scene.top.position + scene.bottom.position):
        chord = np.subtract(scene.top.position, scene.bottom.position)
    else:
        est = centreline_estimate(scene)
        chord = np.array([est.x[-1] - est.x[0], 0.0, est.z[-1] - est.z[0]])
    return math.degrees(math.atan2(chord[2], chord[0]))


def _plan_chord(scene: Scene) -> float:
    """The length (m) of the chord's plan projection."""
    if all(p is not None for p in scene.top.position + scene.bottom.position):
        chord = np.subtract(scene.top.position, scene.bottom.position)
        return float(math.hypot(chord[0], chord[2]))
    est = centreline_estimate(scene)
    return float(math.hypot(est.x[-1] - est.x[0], est.z[-1] - est.z[0]))


def needs_turn(scene: Scene) -> bool:
    """A 3-D scene (not yet turned) whose first shape has a tangent within :data:`Z_POINTING_DEG` of z, or
    whose chord's plan runs more than :data:`CHORD_TURN_DEG` from the x axis (either way along it)."""
    if scene.plan_turn or model_shape(scene).planar:
        return False
    if closest_to_z(scene)[0] < Z_POINTING_DEG:
        return True
    if _plan_chord(scene) < PLAN_CHORD_FRACTION * scene.length:
        return False   # a riser standing up: its chord's heading says nothing of its tangents
    return abs(math.sin(math.radians(chord_heading(scene)))) > math.sin(math.radians(CHORD_TURN_DEG))


def turn_vector(v):
    """Q v of a 3-vector whose entries may be None (a free component stays free): (z, y, -x)."""
    x, y, z = v
    return (z, y, None if x is None else -x)


def _turn_flags(flags):
    x, y, z = flags
    return (z, y, x)


def triad_angles(C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi, theta, psi) (rad) of rotation matrices C (3, 3) or (3, 3, M) of the seed's convention (II.15:
    C[0] = (cos th cos ph, cos th sin ph, -sin th), C[1, 2] = sin ps cos th, C[2, 2] = cos ps cos th),
    phi and psi in (-pi, pi].  Defined away from theta = +-pi/2 (II.48, II.50), where phi and psi are
    not defined apart."""
    theta = np.arctan2(-C[0, 2], np.hypot(C[0, 0], C[0, 1]))
    return np.arctan2(C[0, 1], C[0, 0]), theta, np.arctan2(C[1, 2], C[2, 2])


def _turn_end(end: EndSpec) -> EndSpec:
    """The end's conditions in the turned axes: positions, force and moment by Q, its prescribed angles
    from C' = C Q^T (psi turned only where it is prescribed with the tangent: at a clamped end)."""
    phi, theta, psi = end.phi, end.theta, end.psi
    if phi is not None or theta is not None:
        turned = triad_angles(euler_rotation(phi or 0.0, theta or 0.0, psi or 0.0) @ QUARTER.T)
        phi, theta = float(turned[0]), float(turned[1])
        psi = float(turned[2]) if psi is not None else None
    force = tuple(float(c) for c in turn_vector(end.force))
    moment = tuple(float(c) for c in turn_vector(end.moment))
    return dataclasses.replace(end, position=turn_vector(end.position), force=force,
                               force_given=_turn_flags(end.force_given), moment=moment,
                               phi=phi, theta=theta, psi=psi)


def turned_scene(scene: Scene) -> Scene:
    """The scene turned a quarter turn about the vertical (module docstring), ``plan_turn = 1``.

    The ends (positions, forces, moments, prescribed angles), the current's and the waves' directions
    are turned; the vessel and the prescribed end motions stay in the scene's axes (their motion is
    conjugated by :class:`TurnedMotion` where it is evaluated)."""
    env = scene.environment
    current = env.current
    if current is not None:
        current = dataclasses.replace(current, direction=current.direction - TURN)
    waves = env.waves
    if waves is not None:
        waves = dataclasses.replace(waves, direction=waves.direction - TURN)
    environment = dataclasses.replace(env, current=current, waves=waves)
    return dataclasses.replace(scene, environment=environment, bottom=_turn_end(scene.bottom),
                               top=_turn_end(scene.top), plan_turn=1)


def working_scene(scene: Scene) -> Scene:
    """The scene an analysis solves: :func:`turned_scene` when :func:`needs_turn`, else the scene."""
    return turned_scene(scene) if needs_turn(scene) else scene


def user_positions(x: np.ndarray, z: np.ndarray, turns: int) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) in the scene's axes of the turned model's (x', z'): X = Q^T X', x = -z', z = x'."""
    if not turns:
        return x, z
    return -np.asarray(z), np.asarray(x)


def user_vectors(v: np.ndarray, turns: int) -> np.ndarray:
    """Q^T v of the turned model's vectors v (3, ...) (displacements, positions): the scene's axes."""
    if not turns:
        return v
    v = np.asarray(v)
    return np.stack([-v[2], v[1], v[0]])


def user_angles(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray, turns: int):
    """(phi, theta, psi) (rad, each (M,)) in the scene's axes of the turned model's angles: from C = C' Q
    (rows the body triad; Q^T maps the turned axes back).  Each is continuous along the arrays where
    the scene's tangent stays away from +-z; where it points along z (why the scene was turned) phi
    and psi are not defined separately (II.48, II.50) and take the values atan2 gives."""
    if not turns:
        return phi, theta, psi
    phi, theta, psi = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (phi, theta, psi))
    C = np.einsum("ijm,jk->ikm", euler_rotation(phi, theta, psi).reshape(3, 3, -1), QUARTER)
    phi_u, theta_u, psi_u = triad_angles(C)
    return np.unwrap(phi_u), theta_u, np.unwrap(psi_u)


def user_states(module, w: np.ndarray, turns: int) -> np.ndarray:
    """The states ``w`` (N, ...) of ``module`` with x, z and the Euler angles in the scene's axes
    (the other states are body components, unchanged by the turn)."""
    if not turns:
        return w
    idx = module.STATE_INDEX
    out = np.array(w, dtype=float, copy=True)
    if "z" in idx:
        out[idx["x"]], out[idx["z"]] = user_positions(w[idx["x"]], w[idx["z"]], turns)
    if "theta" in idx:
        flat = lambda n: np.asarray(w[idx[n]], dtype=float).reshape(-1) if n in idx else None  # noqa: E731
        phi, theta = flat("phi"), flat("theta")
        psi = flat("psi") if "psi" in idx else np.zeros_like(phi)
        pu, tu, su = user_angles(phi, theta, psi, turns)
        shape = np.shape(w[idx["phi"]])
        out[idx["phi"]], out[idx["theta"]] = pu.reshape(shape), tu.reshape(shape)
        if "psi" in idx:
            out[idx["psi"]] = su.reshape(shape)
    return out


class TurnedMotion:
    """An end motion given in the scene's axes (:class:`analysis.motions.EndMotion`), read in the turned
    axes: X'(t) = Q X(Q^T X0'), R'(t) = Q R(t) Q^T, Omega' = Q Omega."""

    def __init__(self, motion):
        self.motion = motion
        self.spec = motion.spec

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.motion.dofs

    @property
    def rotations(self) -> tuple[str, ...]:
        return self.motion.rotations

    def value(self, dof: str, t: float) -> float:
        return self.motion.value(dof, t)

    def rate(self, dof: str, t: float) -> float:
        return self.motion.rate(dof, t)

    def rotation(self, t: float) -> np.ndarray:
        return QUARTER @ self.motion.rotation(t) @ QUARTER.T

    def angular_velocity(self, t: float) -> np.ndarray:
        return QUARTER @ self.motion.angular_velocity(t)

    def position(self, t: float, x0: np.ndarray) -> np.ndarray:
        return QUARTER @ self.motion.position(t, QUARTER.T @ np.asarray(x0, dtype=float))

    def velocity(self, t: float, x0: np.ndarray) -> np.ndarray:
        return QUARTER @ self.motion.velocity(t, QUARTER.T @ np.asarray(x0, dtype=float))

    def moved_components(self, x0: np.ndarray) -> tuple[str, ...]:
        moved = self.motion.moved_components(QUARTER.T @ np.asarray(x0, dtype=float))
        turned = {"x": "z", "y": "y", "z": "x"}
        return tuple(c for c in "xyz" if c in {turned[m] for m in moved})
