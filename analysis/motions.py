"""Prescribed end motions of a scene (the [dynamics.top_motion] / [dynamics.bottom_motion] tables).

An :class:`EndMotion` is the displacement of one end in each degree of freedom
(:data:`analysis.schema.MOTION_DOFS`: surge x, heave y, sway z in m; roll about
x, yaw about y, pitch about z in rad) as a function of time: the sum of the
harmonics and of the time series (a cubic spline through its rows, held at its
first and last values outside them), times the ramp
r(t) = 10 u^3 - 15 u^4 + 6 u^5, u = t / T_r, for t < T_r, 1 after: r, r' and r''
are continuous, so the end starts from rest and the prescribed acceleration
never jumps.  (A (1 - cos(pi t / T_r)) / 2 ramp, continuous with its slope only,
jumps the acceleration at T_r; measured on a 120 m clamped catenary set swaying
0.5 m at 8 s: with T_r = 1 or 2 s the steps then fell to 4e-9 s at t = T_r and
the run stopped, the jump's flexural response at the clamped end not resolved.)

The six dofs are a rigid-body motion of the vessel about its motion origin
X_ref (``reference_point``; default the end itself): the end, at X0 in the
static state, is prescribed at

    X(t) = X_ref + u(t) + R(t) (X0 - X_ref),   dX/dt = u'(t) + R'(t) (X0 - X_ref),

u = (surge, heave, sway), and a clamped end's triad turns with the vessel: its
rotation matrix (II.14, II.15; rows the body triad in i, j, k) is
C(t) = C0 R(t)^T, since each body vector e(t) = R(t) e0 and a row of C is e^T.
R is composed of active right-handed rotations about the inertial axes (x
surge, y up, z the third axis of the right-handed triad),

    R = R_y(yaw) R_z(pitch) R_x(roll),

the marine yaw-pitch-roll sequence (about the vertical, then about the yawed
transverse axis, then about the twice-turned longitudinal axis, which is the
same product read about the fixed axes in the opposite order): the convention
of the vessel-motion time series a user brings.  For small angles
R = I + [theta]_x + O(theta^2) with theta = (roll, yaw, pitch) along (x, y, z),
so X - X0 = u + theta x (X0 - X_ref) to first order, whatever the order: the
linear RAO convention.  Positive pitch turns +x towards +y, positive roll +y
towards +z, positive yaw +z towards +x.

A vessel's motion (:mod:`analysis.raos`) is given in its own axes, turned by its heading h about
the vertical (``MotionSpec.heading``): the bow e1 = H x = (cos h, 0, sin h), e2 = y, e3 = H z =
(-sin h, 0, cos h), H = R_y(-h).  Its translation is H u and its rotation the same product about
the vessel's axes,

    R = H R_y(yaw) R_z(pitch) R_x(roll) H^T = R_e2(yaw) R_e3(pitch) R_e1(roll),

applied to the arm in the order roll (about the bow e1), then pitch (about e3), then yaw (about
the vertical): the exact finite rotation of the hull, whatever the heading and the angles.  (A
rotation vector (roll, pitch) turned by h into scene-axes angles would compose R_y R_z R_x of
those: a different rotation, apart at second order in the angles.)  The Euler angles of the
vessel's body are only composed, never turned as a vector.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from generated.rotation import rotation as euler_rotation

from .plan_turn import TurnedMotion, triad_angles
from .scene import MotionSpec, Scene

#: The motion dof that moves each position component of an end.
DOF_OF_POSITION = {"x": "surge", "y": "heave", "z": "sway"}
#: Dofs that leave the vertical plane Oxy of a planar scene.
OUT_OF_PLANE_DOFS = ("sway", "roll", "yaw")
#: The translations, in the order of u = (x, y, z).
TRANSLATION_DOFS = ("surge", "heave", "sway")
#: The rotations and the inertial axis (0 x, 1 y, 2 z) each turns about.
ROTATION_AXIS = {"roll": 0, "yaw": 1, "pitch": 2}
#: R = R(first) R(second) R(third) (module docstring): yaw, then pitch, then roll, as a vessel's.
ROTATION_ORDER = ("yaw", "pitch", "roll")
#: The dofs along or about each axis (0, 1, 2) of the motion's axes.
DOFS_OF_AXIS = {"translation": TRANSLATION_DOFS, "rotation": ("roll", "yaw", "pitch")}
#: (dof, time) pairs of an end motion's unramped values kept (:meth:`EndMotion._unramped`): the six
#: dofs at the two times a step's end conditions read (t_n+af for the rates, t_n+1 for the positions).
UNRAMPED_MEMO = 12
#: |cos|, |sin| of a heading within this of 0 or 1 are taken as exactly that: the rounding of pi/2,
#: pi, ... in radians (sin(pi) = 1.2e-16), which would otherwise give a vessel heading along x a
#: sway of 1e-16 times its surge and turn a planar scene 3-D.
AXIS_SNAP = 4.0 * np.finfo(float).eps


def _snapped(v: float) -> float:
    for exact in (0.0, 1.0, -1.0):
        if abs(v - exact) <= AXIS_SNAP:
            return exact
    return v


def heading_axes(heading: float) -> np.ndarray:
    """H = R_y(-heading) (3, 3), its columns the axes e1, e2, e3 of a motion given at ``heading`` (rad, from x
    towards z; module docstring): e1 = (cos h, 0, sin h), e2 = y, e3 = (-sin h, 0, cos h); cos and sin
    within :data:`AXIS_SNAP` of 0 or +-1 taken as exactly that."""
    c, s = _snapped(math.cos(heading)), _snapped(math.sin(heading))
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def axis_rotation(axis: int, angle: float) -> np.ndarray:
    """The active right-handed rotation by ``angle`` (rad) about inertial axis ``axis`` (0 x, 1 y,
    2 z), shape (3, 3): it turns axis + 1 towards axis + 2 (cyclically)."""
    c, s = math.cos(angle), math.sin(angle)
    j, k = (axis + 1) % 3, (axis + 2) % 3
    out = np.eye(3)
    out[j, j] = out[k, k] = c
    out[k, j], out[j, k] = s, -s
    return out


def axis_rotation_derivative(axis: int, angle: float) -> np.ndarray:
    """d :func:`axis_rotation` / d angle, shape (3, 3)."""
    c, s = math.cos(angle), math.sin(angle)
    j, k = (axis + 1) % 3, (axis + 2) % 3
    out = np.zeros((3, 3))
    out[j, j] = out[k, k] = -s
    out[k, j], out[j, k] = c, -c
    return out


def vessel_rotation(angles: dict[str, float]) -> np.ndarray:
    """R = R_y(yaw) R_z(pitch) R_x(roll) (module docstring) of ``angles`` {dof: rad}, shape (3, 3)."""
    out = np.eye(3)
    for dof in ROTATION_ORDER:
        out = out @ axis_rotation(ROTATION_AXIS[dof], angles.get(dof, 0.0))
    return out


def vessel_rotation_rate(angles: dict[str, float], rates: dict[str, float]) -> np.ndarray:
    """dR/dt of :func:`vessel_rotation` (product rule over its three factors), shape (3, 3)."""
    factors = [axis_rotation(ROTATION_AXIS[d], angles.get(d, 0.0)) for d in ROTATION_ORDER]
    out = np.zeros((3, 3))
    for i, dof in enumerate(ROTATION_ORDER):
        rate = rates.get(dof, 0.0)
        if rate == 0.0:
            continue
        term = np.eye(3)
        for j, f in enumerate(factors):
            term = term @ (axis_rotation_derivative(ROTATION_AXIS[dof], angles.get(dof, 0.0)) if j == i else f)
        out += rate * term
    return out


def angular_velocity(angles: dict[str, float], rates: dict[str, float]) -> np.ndarray:
    """The vessel's angular velocity Omega in inertial components (rad/s, shape (3,)), [Omega]_x = R' R^T:
    yaw' e_y + pitch' R_y e_z + roll' R_y R_z e_x (each rate about its axis as the factors before it
    have turned it)."""
    out = np.zeros(3)
    turned = np.eye(3)
    for dof in ROTATION_ORDER:
        axis = ROTATION_AXIS[dof]
        out += rates.get(dof, 0.0) * turned[:, axis]
        turned = turned @ axis_rotation(axis, angles.get(dof, 0.0))
    return out


def ramp_rate(t: float, duration: float) -> float:
    """d ramp / dt (1/s): 30 u^2 (1 - u)^2 / duration."""
    if duration <= 0.0 or t <= 0.0 or t >= duration:
        return 0.0
    u = t / duration
    return 30.0 * u * u * (1.0 - u) ** 2 / duration


def ramp(t: float, duration: float) -> float:
    """10 u^3 - 15 u^4 + 6 u^5 (u = t / duration) for 0 <= t < duration, 1 after, 0 before: the
    smoothstep whose first two derivatives vanish at both ends."""
    if duration <= 0.0 or t >= duration:
        return 1.0 if t >= 0.0 or duration <= 0.0 else 0.0
    if t <= 0.0:
        return 0.0
    u = t / duration
    return u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)


@dataclasses.dataclass(frozen=True)
class EndMotion:
    """The motion of one end, evaluated in time (see the module docstring)."""

    spec: MotionSpec

    @property
    def _axes(self) -> np.ndarray | None:
        """H (:func:`heading_axes`) of a motion given in a vessel's axes; None in the scene's."""
        if not self.spec.heading:
            return None
        axes = self.__dict__.get("_heading_axes")
        if axes is None:
            axes = self.__dict__["_heading_axes"] = heading_axes(self.spec.heading)
        return axes

    @property
    def dofs(self) -> tuple[str, ...]:
        """The dofs that move, in the scene's axes: of a vessel's dof along (or about) e_a, each scene
        axis e_a has a part along."""
        H = self._axes
        if H is None:
            return self.spec.dofs
        moved = set()
        for dof in self.spec.dofs:
            names = DOFS_OF_AXIS["rotation" if dof in ROTATION_AXIS else "translation"]
            a = names.index(dof)
            moved |= {names[i] for i in range(3) if H[i, a] != 0.0}
        return tuple(sorted(moved))

    def _series(self, dof: str):
        spline = self.__dict__.get("_splines", {}).get(dof)
        if spline is None:
            from scipy.interpolate import CubicSpline  # only scenes with a time series pay its import

            times = np.asarray(self.spec.series_times)
            spline = CubicSpline(times, np.asarray(self.spec.column(dof)), bc_type="natural")
            self.__dict__.setdefault("_splines", {})[dof] = spline
        return spline

    def _harmonics(self, dof: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(amplitudes, omega = 2 pi / period, phases) of the harmonics of ``dof``, each shape (n,), cached:
        a vessel in an irregular sea has one harmonic per wave component and dof (analysis.raos), and
        the time integration evaluates them at every step."""
        arrays = self.__dict__.get("_harmonic_arrays", {}).get(dof)
        if arrays is None:
            rows = [(h.amplitude, 2.0 * math.pi / h.period, h.phase) for h in self.spec.harmonics if h.dof == dof]
            arrays = tuple(np.array(column, dtype=float) for column in zip(*rows)) if rows else (np.zeros(0),) * 3
            self.__dict__.setdefault("_harmonic_arrays", {})[dof] = arrays
        return arrays

    def _unramped(self, dof: str, t: float) -> tuple[float, float]:
        """(value, rate) of the harmonics plus the series at t, before the ramp; kept for the last
        few times: a vessel's dof in its own axes enters each scene axis it has a part along
        (:meth:`_in_scene_axes`), and a step's end condition reads its position and velocity there."""
        memo = self.__dict__.setdefault("_unramped_memo", {})
        key = (dof, t)
        out = memo.get(key)
        if out is None:
            if len(memo) >= UNRAMPED_MEMO:
                memo.clear()
            out = memo[key] = self._unramped_at(dof, t)
        return out

    def _unramped_at(self, dof: str, t: float) -> tuple[float, float]:
        """:meth:`_unramped`, computed."""
        amplitude, omega, phase = self._harmonics(dof)
        argument = omega * t + phase
        value = float(np.sum(amplitude * np.sin(argument)))
        rate = float(np.sum(amplitude * omega * np.cos(argument)))
        if self.spec.column(dof) is not None:
            times = self.spec.series_times
            inside = times[0] <= t <= times[-1]
            spline = self._series(dof)
            tc = min(max(t, times[0]), times[-1])
            value += float(spline(tc))
            rate += float(spline(tc, 1)) if inside else 0.0
        return value, rate

    def _unramped_values(self, dof: str, times: np.ndarray) -> np.ndarray:
        """:meth:`_unramped`'s value at each of ``times`` (shape (n,)), in one vectorised evaluation
        (the same sums, term by term, as the scalar one)."""
        amplitude, omega, phase = self._harmonics(dof)
        value = np.sum(amplitude * np.sin(omega[None, :] * times[:, None] + phase), axis=1)
        if self.spec.column(dof) is not None:
            series_times = self.spec.series_times
            value = value + self._series(dof)(np.clip(times, series_times[0], series_times[-1]))
        return value

    def _own(self, dof: str, t: float) -> float:
        """The displacement in ``dof`` of the motion's own axes (``spec.heading``) at time t (m or rad)."""
        return ramp(t, self.spec.ramp) * self._unramped(dof, t)[0]

    def _own_rate(self, dof: str, t: float) -> float:
        """d :meth:`_own` / dt (m/s or rad/s)."""
        value, rate = self._unramped(dof, t)
        return ramp(t, self.spec.ramp) * rate + ramp_rate(t, self.spec.ramp) * value

    def _in_scene_axes(self, dof: str, t: float, part) -> float:
        """Component ``dof`` in the scene's axes of the vector of the motion's own dofs of its kind
        (``part`` :meth:`_own` or :meth:`_own_rate`) turned by H."""
        H = self._axes
        if H is None:
            return part(dof, t)
        names = DOFS_OF_AXIS["rotation" if dof in ROTATION_AXIS else "translation"]
        i = names.index(dof)
        return float(sum(H[i, a] * part(own, t) for a, own in enumerate(names) if H[i, a] != 0.0))

    def value(self, dof: str, t: float) -> float:
        """The displacement in ``dof`` (scene axes) at time t (m or rad).  A rotation's is its rotation
        vector's component: exact for a rotation about one scene axis (the pitch of a planar scene),
        first order otherwise; :meth:`rotation` composes the rotations exactly."""
        return self._in_scene_axes(dof, t, self._own)

    def rate(self, dof: str, t: float) -> float:
        """d value / dt at time t (m/s or rad/s)."""
        return self._in_scene_axes(dof, t, self._own_rate)

    @property
    def rotations(self) -> tuple[str, ...]:
        """The rotation dofs that move."""
        return tuple(d for d in self.dofs if d in ROTATION_AXIS)

    def arm(self, x0: np.ndarray) -> np.ndarray:
        """X0 - X_ref (m, shape (3,)) of an end statically at ``x0``: zero without a reference point."""
        if self.spec.reference_point is None:
            return np.zeros(3)
        return np.asarray(x0, dtype=float) - np.asarray(self.spec.reference_point, dtype=float)

    def _angles(self, t: float) -> tuple[dict[str, float], dict[str, float]]:
        """({dof: angle}, {dof: rate}) of the rotations in the motion's own axes (rad, rad/s)."""
        own = [d for d in self.spec.dofs if d in ROTATION_AXIS]
        return ({d: self._own(d, t) for d in own}, {d: self._own_rate(d, t) for d in own})

    def _to_scene(self, M: np.ndarray) -> np.ndarray:
        """H M H^T of a matrix M in the motion's own axes (module docstring): M in the scene's."""
        H = self._axes
        return M if H is None else H @ M @ H.T

    def rotation(self, t: float) -> np.ndarray:
        """R(t) in the scene's axes (:func:`vessel_rotation` of the own axes' angles, turned by H: exact),
        shape (3, 3)."""
        return self._to_scene(vessel_rotation(self._angles(t)[0]))

    def angular_velocity(self, t: float) -> np.ndarray:
        """Omega(t) in inertial components (rad/s, shape (3,); :func:`angular_velocity`)."""
        omega = angular_velocity(*self._angles(t))
        return omega if self._axes is None else self._axes @ omega

    def position(self, t: float, x0: np.ndarray) -> np.ndarray:
        """X(t) = X_ref + u + R (X0 - X_ref) = X0 + u + (R - I)(X0 - X_ref) (m, shape (3,))."""
        u = np.array([self.value(d, t) for d in TRANSLATION_DOFS])
        if not self.rotations:     # R = I: (R - I)(X0 - X_ref) is zero
            return np.asarray(x0, dtype=float) + u
        arm = self.arm(x0)
        return np.asarray(x0, dtype=float) + u + (self.rotation(t) - np.eye(3)) @ arm

    def positions(self, times: np.ndarray, x0: np.ndarray) -> np.ndarray:
        """:meth:`position` at each of ``times`` (s, shape (n,)): shape (n, 3).  The translations are
        evaluated for all times at once (what sampling a run's motion costs: a Python call per time
        and dof otherwise); the rotations, composed per time, at :meth:`position`'s own cost."""
        times = np.asarray(times, dtype=float)
        if self.rotations:
            return np.array([self.position(float(t), x0) for t in times])
        ramps = np.array([ramp(float(t), self.spec.ramp) for t in times])
        own = {d: ramps * self._unramped_values(d, times) for d in TRANSLATION_DOFS}
        H = self._axes
        columns = []
        for i, dof in enumerate(TRANSLATION_DOFS):
            if H is None:
                columns.append(own[dof])
            else:      # :meth:`_in_scene_axes`, the same sum in the same order
                columns.append(sum((H[i, a] * own[d] for a, d in enumerate(TRANSLATION_DOFS) if H[i, a] != 0.0),
                                   np.zeros(len(times))))
        return np.asarray(x0, dtype=float)[None, :] + np.column_stack(columns)

    def velocity(self, t: float, x0: np.ndarray) -> np.ndarray:
        """dX/dt = u' + R' (X0 - X_ref) (m/s, shape (3,))."""
        u_t = np.array([self.rate(d, t) for d in TRANSLATION_DOFS])
        if not self.rotations:
            return u_t
        return u_t + self._to_scene(vessel_rotation_rate(*self._angles(t))) @ self.arm(x0)

    def moved_components(self, x0: np.ndarray) -> tuple[str, ...]:
        """The position components ("x", "y", "z") of an end statically at ``x0`` that the motion moves.

        A translation moves its own; one rotation about axis a moves the components other than a
        when the arm X0 - X_ref has a part across a; rotations about two or more axes (their
        product couples them) move every component when the arm is not zero."""
        moved = {"xyz"[i] for i, d in enumerate(TRANSLATION_DOFS) if d in self.dofs}
        arm = self.arm(x0)
        axes = {ROTATION_AXIS[d] for d in self.rotations}
        if len(axes) == 1:
            (a,) = axes
            if np.hypot(*np.delete(arm, a)) > 0.0:
                moved |= {"xyz"[i] for i in range(3) if i != a}
        elif len(axes) > 1 and np.any(arm != 0.0):
            moved |= set("xyz")
        return tuple(c for c in "xyz" if c in moved)


def _near(angle: float, centre: float) -> float:
    """angle + 2 pi k closest to centre (rad)."""
    return centre + math.remainder(angle - centre, 2.0 * math.pi)


def euler_angles(C: np.ndarray, near: tuple[float, float, float]) -> tuple[float, float, float]:
    """(phi, theta, psi) (rad) of a rotation matrix C (3, 3) of the seed's convention (II.15:
    C[0] = (cos th cos ph, cos th sin ph, -sin th), C[1, 2] = sin ps cos th, C[2, 2] = cos ps cos th),
    each within pi of ``near`` (a continuous history from the static angles).  Defined away
    from theta = +-pi/2 (II.48, II.50), where phi and psi are not."""
    phi, theta, psi = (float(a) for a in triad_angles(C))
    return _near(phi, near[0]), _near(theta, near[1]), _near(psi, near[2])


def turned_angles(motion: EndMotion, t: float, angles0: tuple[float, float, float]) -> tuple[float, float, float]:
    """The Euler angles (rad) at time t of an end whose triad turns with the vessel from the static
    angles ``angles0`` (phi0, theta0, psi0): the solution of C(angles) = C(angles0) R(t)^T
    (module docstring), continuous from angles0."""
    return euler_angles(euler_rotation(*angles0) @ motion.rotation(t).T, angles0)


def motion_spec(scene: Scene, which: str) -> MotionSpec | None:
    """The motion table of the end ``which`` ("bottom" or "top"): the prescribed
    ``[dynamics.<which>_motion]``, or the ``[vessel]``'s motion from its RAOs in the scene's waves
    (:mod:`analysis.raos`) when the vessel carries that end (the reader refuses both at once); None
    when neither."""
    spec = scene.dynamics.motion(which)
    vessel = scene.vessel
    if spec is None and vessel is not None and vessel.end == which:
        spec = vessel.motion
    return spec


def end_motion(scene: Scene, which: str) -> EndMotion | None:
    """The motion of the end ``which`` (:func:`motion_spec`), or None when it does not move; of a scene
    solved turned (``scene.plan_turn``), read in its turned axes (:class:`analysis.plan_turn.TurnedMotion`:
    the motion is given in the scene's)."""
    spec = motion_spec(scene, which)
    if spec is None or not spec.dofs:
        return None
    return TurnedMotion(EndMotion(spec), scene.plan_turn) if scene.plan_turn else EndMotion(spec)


def moves_out_of_plane(scene: Scene) -> bool:
    """True when an end motion leaves the vertical plane of the scene (sway, roll or yaw)."""
    return any(m is not None and any(d in OUT_OF_PLANE_DOFS for d in m.dofs)
               for m in (end_motion(scene, "bottom"), end_motion(scene, "top")))
