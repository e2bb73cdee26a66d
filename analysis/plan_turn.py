"""A turn about the vertical for a 3-D scene whose riser runs nearer z than x.

The seed's Euler angles (II.14) are singular where the tangent points along +-z: the angle rates of
II.48 and II.50 divide by cos theta, and a Newton iterate or a time step that reaches theta = +-pi/2
stops there or lands on a spurious branch (measured on a suspended cable turned 90 deg about the
vertical: "converged" to T = -73 MN).  The singularity is the angles', not the riser's: the
problem is invariant under a rotation about the vertical y (gravity along -y, a flat seabed, the
current and the waves turned with the riser).  So a 3-D scene whose first shape
(:func:`analysis.guess.centreline_estimate`) comes within :data:`Z_POINTING_DEG` of z, or whose
chord's plan runs more than :data:`CHORD_TURN_DEG` from the x axis, is solved *turned* by the
chord's heading b (:func:`turn_angle`): every inertial vector of the scene is mapped by

    X' = R X,   R = R_y(b):  x' = x cos b + z sin b,  z' = z cos b - x sin b,

every direction measured from x towards z is b less, and the riser's chord then runs along x.  A
turn by a multiple of 90 deg (the heading is snapped to one within :data:`SNAP_DEG`, and an end free
in x but not in z is turned so) is exact in floating point: a permutation with signs.  What is
prescribed in time stays in the scene's axes (a vessel's motion, the ``[dynamics.*_motion]``
tables: :class:`TurnedMotion` conjugates them by R), and what a user reads is turned back:
positions, the Euler angles (C = C' R, :func:`user_angles`), the states of the time series
(:func:`user_states`), mode shapes (:func:`user_vectors`).  The body components (tensions, shear,
curvatures, moments, velocities along the triad) do not change under the turn.

Stages (pure functions): :func:`turn_angle` (scene -> b in deg, 0 for none), :func:`turned_scene`
(scene, b -> the turned scene, ``plan_turn = b``), :func:`working_scene` (the one an analysis
solves), :func:`user_positions`, :func:`user_vectors`, :func:`user_angles`, :func:`user_states`
(the turned model's numbers in the scene's axes).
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
#: solution does not come near it.  Measured on scenes/lazy_wave.toml turned about the vertical: with
#: no current solved at 40, 45 and 50 deg, failed at the singularity at 55, 60 and 90 deg; in a current
#: across its plane solved at 0, 10, 30, 170 and 200 deg, failed at 45 deg (Newton not converging).
#: Turned by the chord's heading, every one of them solves to the heading-0 top tension (1e-10).
CHORD_TURN_DEG = 40.0
#: Below this fraction of the length the chord's plan projection gives no heading (a riser standing up).
PLAN_CHORD_FRACTION = 0.1
#: A heading within this (deg) of a multiple of 90 deg is turned by that multiple, exactly.
SNAP_DEG = 1e-6


def turn_matrix(b_deg: float) -> np.ndarray:
    """R = R_y(b) (3, 3): turned = R @ scene axes, x' = x cos b + z sin b, z' = z cos b - x sin b; exact
    (entries 0, +-1) at multiples of 90 deg."""
    quarter = b_deg / 90.0
    if quarter == round(quarter):
        c, s = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(round(quarter)) % 4]
    else:
        c, s = math.cos(math.radians(b_deg)), math.sin(math.radians(b_deg))
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


#: R_y(90 deg), the quarter turn: (x, y, z) -> (z, y, -x).
QUARTER = turn_matrix(90.0)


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


def _mixed_ends(scene: Scene) -> bool:
    """An end fixed in one of x, z and free in the other: only a quarter turn keeps that (it swaps them)."""
    return any((e.position[0] is None) != (e.position[2] is None) for e in scene.ends)


def turn_angle(scene: Scene) -> float:
    """The turn b (deg) an analysis solves the scene in (0: none): the chord's heading when
    :func:`needs_turn` (90 deg when the chord's plan is too short to give one), snapped to a multiple of
    90 deg within :data:`SNAP_DEG`, and to the nearest quarter turn for an end with a mixed x, z."""
    if not needs_turn(scene):
        return 0.0
    b = chord_heading(scene) if _plan_chord(scene) >= PLAN_CHORD_FRACTION * scene.length else 90.0
    if _mixed_ends(scene) or abs(b - 90.0 * round(b / 90.0)) <= SNAP_DEG:
        b = 90.0 * round(b / 90.0)
    # a chord along x with a tangent near z (a clamp pointing along it): the quarter turn moves that to x
    return float(b) if b % 360.0 else 90.0


def turn_vector(v, b_deg: float):
    """R v of a 3-vector whose x, z entries may both be None (free: they stay free); at a quarter or a
    half turn one of them may be (it moves to the other, or stays)."""
    x, y, z = v
    if x is None or z is None:
        R = turn_matrix(b_deg)
        if R[0, 0] == 0.0:          # a quarter turn: x' = +-z, z' = -+x
            return (None if z is None else R[0, 2] * z, y, None if x is None else R[2, 0] * x)
        if R[0, 2] == 0.0:          # a half turn: x' = -x, z' = -z
            return (None if x is None else R[0, 0] * x, y, None if z is None else R[2, 2] * z)
        if x is None and z is None:
            return (None, y, None)
        raise ValueError(f"turn_vector: x and z of {v} must be both free or both given for a turn of {b_deg:g} deg")
    turned = turn_matrix(b_deg) @ np.array([x, y, z], dtype=float)
    return (float(turned[0]), y, float(turned[2]))


def _turn_flags(flags, b_deg: float):
    """Which force components are given, in the turned axes: swapped by a quarter turn, mixed otherwise."""
    x, y, z = flags
    R = turn_matrix(b_deg)
    if R[0, 0] == 0.0:
        return (z, y, x)
    if R[0, 2] == 0.0:
        return (x, y, z)
    return (x or z, y, x or z)


def triad_angles(C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi, theta, psi) (rad) of rotation matrices C (3, 3) or (3, 3, M) of the seed's convention (II.15:
    C[0] = (cos th cos ph, cos th sin ph, -sin th), C[1, 2] = sin ps cos th, C[2, 2] = cos ps cos th),
    phi and psi in (-pi, pi].  Defined away from theta = +-pi/2 (II.48, II.50), where phi and psi are
    not defined apart."""
    theta = np.arctan2(-C[0, 2], np.hypot(C[0, 0], C[0, 1]))
    return np.arctan2(C[0, 1], C[0, 0]), theta, np.arctan2(C[1, 2], C[2, 2])


def _turn_end(end: EndSpec, b_deg: float) -> EndSpec:
    """The end's conditions in the turned axes: positions, force and moment by R, its prescribed angles
    from C' = C R^T (psi turned only where it is prescribed with the tangent: at a clamped end)."""
    phi, theta, psi = end.phi, end.theta, end.psi
    if phi is not None or theta is not None:
        turned = triad_angles(euler_rotation(phi or 0.0, theta or 0.0, psi or 0.0) @ turn_matrix(b_deg).T)
        phi, theta = float(turned[0]), float(turned[1])
        psi = float(turned[2]) if psi is not None else None
    force = tuple(float(c) for c in turn_vector(end.force, b_deg))
    moment = tuple(float(c) for c in turn_vector(end.moment, b_deg))
    return dataclasses.replace(end, position=turn_vector(end.position, b_deg), force=force,
                               force_given=_turn_flags(end.force_given, b_deg), moment=moment,
                               phi=phi, theta=theta, psi=psi)


def turned_scene(scene: Scene, b_deg: float) -> Scene:
    """The scene turned by ``b_deg`` about the vertical (module docstring), ``plan_turn = b_deg``.

    The ends (positions, forces, moments, prescribed angles), the current's and the waves' directions
    are turned; the vessel and the prescribed end motions stay in the scene's axes (their motion is
    conjugated by :class:`TurnedMotion` where it is evaluated)."""
    b = math.radians(b_deg)
    env = scene.environment
    current = env.current
    if current is not None:
        current = dataclasses.replace(current, direction=current.direction - b)
    waves = env.waves
    if waves is not None:
        waves = dataclasses.replace(waves, direction=waves.direction - b)
    environment = dataclasses.replace(env, current=current, waves=waves)
    return dataclasses.replace(scene, environment=environment, bottom=_turn_end(scene.bottom, b_deg),
                               top=_turn_end(scene.top, b_deg), plan_turn=float(b_deg))


def working_scene(scene: Scene) -> Scene:
    """The scene an analysis solves: :func:`turned_scene` by :func:`turn_angle`, or the scene."""
    b = turn_angle(scene)
    return turned_scene(scene, b) if b else scene


def user_positions(x: np.ndarray, z: np.ndarray, b_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) in the scene's axes of the turned model's (x', z'): X = R^T X'."""
    if not b_deg:
        return x, z
    R = turn_matrix(b_deg)
    x, z = np.asarray(x), np.asarray(z)
    return R[0, 0] * x + R[2, 0] * z, R[0, 2] * x + R[2, 2] * z


def user_vectors(v: np.ndarray, b_deg: float) -> np.ndarray:
    """R^T v of the turned model's vectors v (3, ...) (displacements, positions, flags): the scene's axes."""
    if not b_deg:
        return v
    v = np.asarray(v)
    x, z = user_positions(v[0], v[2], b_deg)
    return np.stack([x, v[1], z])


def user_angles(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray, b_deg: float):
    """(phi, theta, psi) (rad, each (M,)) in the scene's axes of the turned model's angles: from C = C' R
    (rows the body triad; R^T maps the turned axes back).  Each is continuous along the arrays where
    the scene's tangent stays away from +-z; where it points along z (why the scene may be turned) phi
    and psi are not defined separately (II.48, II.50) and take the values atan2 gives."""
    if not b_deg:
        return phi, theta, psi
    phi, theta, psi = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (phi, theta, psi))
    C = np.einsum("ijm,jk->ikm", euler_rotation(phi, theta, psi).reshape(3, 3, -1), turn_matrix(b_deg))
    phi_u, theta_u, psi_u = triad_angles(C)
    return np.unwrap(phi_u), theta_u, np.unwrap(psi_u)


def user_states(module, w: np.ndarray, b_deg: float) -> np.ndarray:
    """The states ``w`` (N, ...) of ``module`` with x, z and the Euler angles in the scene's axes
    (the other states are body components, unchanged by the turn)."""
    if not b_deg:
        return w
    idx = module.STATE_INDEX
    out = np.array(w, dtype=float, copy=True)
    if "z" in idx:
        out[idx["x"]], out[idx["z"]] = user_positions(w[idx["x"]], w[idx["z"]], b_deg)
    if "theta" in idx:
        flat = lambda n: np.asarray(w[idx[n]], dtype=float).reshape(-1) if n in idx else None  # noqa: E731
        phi, theta = flat("phi"), flat("theta")
        psi = flat("psi") if "psi" in idx else np.zeros_like(phi)
        pu, tu, su = user_angles(phi, theta, psi, b_deg)
        shape = np.shape(w[idx["phi"]])
        out[idx["phi"]], out[idx["theta"]] = pu.reshape(shape), tu.reshape(shape)
        if "psi" in idx:
            out[idx["psi"]] = su.reshape(shape)
    return out


class TurnedMotion:
    """An end motion given in the scene's axes (:class:`analysis.motions.EndMotion`), read in the axes
    turned by ``b_deg``: X'(t) = R X(R^T X0'), R'(t) = R R(t) R^T, Omega' = R Omega."""

    def __init__(self, motion, b_deg: float):
        self.motion, self.spec = motion, motion.spec
        self._R = turn_matrix(b_deg)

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
        return self._R @ self.motion.rotation(t) @ self._R.T

    def angular_velocity(self, t: float) -> np.ndarray:
        return self._R @ self.motion.angular_velocity(t)

    def position(self, t: float, x0: np.ndarray) -> np.ndarray:
        return self._R @ self.motion.position(t, self._R.T @ np.asarray(x0, dtype=float))

    def positions(self, times: np.ndarray, x0: np.ndarray) -> np.ndarray:
        return np.array([self.position(float(t), x0) for t in np.asarray(times, dtype=float)])

    def velocity(self, t: float, x0: np.ndarray) -> np.ndarray:
        return self._R @ self.motion.velocity(t, self._R.T @ np.asarray(x0, dtype=float))

    def moved_components(self, x0: np.ndarray) -> tuple[str, ...]:
        """The turned axes' components the motion moves: the images of those it moves in the scene's."""
        moved = self.motion.moved_components(self._R.T @ np.asarray(x0, dtype=float))
        picks = np.zeros(3)
        picks[["xyz".index(c) for c in moved]] = 1.0
        images = np.abs(self._R) @ picks
        return tuple(c for c, v in zip("xyz", images) if v > 0.0)
