"""Prescribed end motions of a scene (the [dynamics.top_motion] / [dynamics.bottom_motion] tables).

An :class:`EndMotion` is the displacement of one end in each degree of freedom
(:data:`analysis.schema.MOTION_DOFS`: surge x, heave y, sway z in m; roll about
x, yaw about y, pitch about z in rad) as a function of time: the sum of the
harmonics and of the time series (a cubic spline through its rows, held at its
first and last values outside them), times the ramp
r(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r, 1 after (continuous with its
slope, so the end starts from rest without a jump in velocity).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .scene import MotionSpec, Scene

#: The motion dof that moves each position component of an end.
DOF_OF_POSITION = {"x": "surge", "y": "heave", "z": "sway"}
#: Dofs that leave the vertical plane Oxy of a planar scene.
OUT_OF_PLANE_DOFS = ("sway", "roll", "yaw")


def ramp_rate(t: float, duration: float) -> float:
    """d ramp / dt (1/s)."""
    if duration <= 0.0 or t <= 0.0 or t >= duration:
        return 0.0
    return 0.5 * math.pi / duration * math.sin(math.pi * t / duration)


def ramp(t: float, duration: float) -> float:
    """(1 - cos(pi t / duration)) / 2 for 0 <= t < duration, 1 after, 0 before."""
    if duration <= 0.0 or t >= duration:
        return 1.0 if t >= 0.0 or duration <= 0.0 else 0.0
    if t <= 0.0:
        return 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / duration))


@dataclasses.dataclass(frozen=True)
class EndMotion:
    """The motion of one end, evaluated in time (see the module docstring)."""

    spec: MotionSpec

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.spec.dofs

    def _series(self, dof: str):
        spline = self.__dict__.get("_splines", {}).get(dof)
        if spline is None:
            from scipy.interpolate import CubicSpline  # only scenes with a time series pay its import

            times = np.asarray(self.spec.series_times)
            spline = CubicSpline(times, np.asarray(self.spec.column(dof)), bc_type="natural")
            self.__dict__.setdefault("_splines", {})[dof] = spline
        return spline

    def _unramped(self, dof: str, t: float) -> tuple[float, float]:
        """(value, rate) of the harmonics plus the series at t, before the ramp."""
        value = rate = 0.0
        for h in self.spec.harmonics:
            if h.dof == dof:
                omega = 2.0 * math.pi / h.period
                value += h.amplitude * math.sin(omega * t + h.phase)
                rate += h.amplitude * omega * math.cos(omega * t + h.phase)
        if self.spec.column(dof) is not None:
            times = self.spec.series_times
            inside = times[0] <= t <= times[-1]
            spline = self._series(dof)
            tc = min(max(t, times[0]), times[-1])
            value += float(spline(tc))
            rate += float(spline(tc, 1)) if inside else 0.0
        return value, rate

    def value(self, dof: str, t: float) -> float:
        """The displacement in ``dof`` at time t (m or rad)."""
        return ramp(t, self.spec.ramp) * self._unramped(dof, t)[0]

    def rate(self, dof: str, t: float) -> float:
        """d value / dt at time t (m/s or rad/s)."""
        value, rate = self._unramped(dof, t)
        return ramp(t, self.spec.ramp) * rate + ramp_rate(t, self.spec.ramp) * value


def end_motion(scene: Scene, which: str) -> EndMotion | None:
    """The motion of the end ``which`` ("bottom" or "top"), or None when it does not move."""
    spec = scene.dynamics.motion(which)
    return EndMotion(spec) if spec is not None and spec.dofs else None


def moves_out_of_plane(scene: Scene) -> bool:
    """True when an end motion leaves the vertical plane of the scene (sway, roll or yaw)."""
    return any(m is not None and any(d in OUT_OF_PLANE_DOFS for d in m.dofs)
               for m in (end_motion(scene, "bottom"), end_motion(scene, "top")))
