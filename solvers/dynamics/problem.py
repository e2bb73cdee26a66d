"""The dynamic problem handed to the time integrator (seed II.112, II.15, II.16).

A :class:`DynamicProblem` is w_s = f(s, w; p) + A(s[, w]; p) w_t (+ q(s, t)) on
the segments of a generated dynamic variant, with N boundary conditions that
may depend on time (II.15).  The loads that depend on the riser's instantaneous
position or on time (the current at the node's elevation, waves) enter through
``loads``: a callable that returns parameter values at the points; the
integrator never knows what they are.

Units are SI: s in m, t in s.
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Mapping, Sequence

import numpy as np

from ..problem import BoundaryCondition, Segment

#: loads(t, s (P,), w (N, P), segment (P,) int) -> {parameter name: value (P,) or scalar} overriding
#: the segments' values; ``segment[k]`` is the index of the segment point k lies on (a join twice).
LoadFunction = Callable[[float, np.ndarray, np.ndarray, np.ndarray], Mapping[str, "np.ndarray | float"]]


@dataclasses.dataclass(frozen=True)
class TimeBoundaryCondition:
    """One scalar condition g(w_a, w_b, t) = 0 on the end states at time t (II.15).

    A kinematic end condition (v = C r_t, omega = E theta_t at an end) also reads
    the rates: with ``uses_rates`` the residual is g(w_a, w_b, t, v_a, v_b) with
    v = dw/dt at the ends, and the Jacobian returns four gradients.

    Attributes
    ----------
    residual : callable (w_a (N,), w_b (N,), t[, v_a (N,), v_b (N,)]) -> float
    jacobian : callable, optional
        (w_a, w_b, t) -> (dg/dw_a (N,), dg/dw_b (N,)), or with ``uses_rates``
        (w_a, w_b, t, v_a, v_b) -> (dg/dw_a, dg/dw_b, dg/dv_a, dg/dv_b);
        central differences when None.
    label : str
    uses_rates : bool
    """

    residual: Callable[..., float]
    jacobian: Callable[..., tuple] | None = None
    label: str = ""
    uses_rates: bool = False

    @classmethod
    def steady(cls, bc: BoundaryCondition) -> "TimeBoundaryCondition":
        """A condition that does not depend on time."""
        jac = None if bc.jacobian is None else (lambda wa, wb, t: bc.jacobian(wa, wb))
        return cls(lambda wa, wb, t: bc.residual(wa, wb), jac, bc.label)


def prescribed_state(module, end: str, state: str, value: Callable[[float], float],
                     label: str | None = None) -> TimeBoundaryCondition:
    """The condition ``state(end, t) = value(t)`` (end 'a' = s start, 'b' = s end)."""
    if end not in ("a", "b"):
        raise ValueError(f"end: expected 'a' or 'b', got {end!r}")
    if state not in module.STATES:
        raise KeyError(f"state {state!r} is not one of {module.STATES}")
    i = module.STATE_INDEX[state]
    unit = np.zeros(len(module.STATES))
    unit[i] = 1.0
    zero = np.zeros_like(unit)
    text = label or f"{state}({end}) = g(t)"
    if end == "a":
        return TimeBoundaryCondition(lambda wa, wb, t: wa[i] - value(t), lambda wa, wb, t: (unit, zero), text)
    return TimeBoundaryCondition(lambda wa, wb, t: wb[i] - value(t), lambda wa, wb, t: (zero, unit), text)


@dataclasses.dataclass(frozen=True)
class DynamicProblem:
    """w_s = f(s, w; p) + A w_t (+ q) on the segments, with N time-dependent end conditions.

    Attributes
    ----------
    module : module
        A generated dynamic variant: ``STATES``, ``PARAMS``, ``rhs``, ``jac``,
        ``rhs_jac`` and ``A(s, p)`` (II.112), or, when ``A_DEPENDS_ON_STATE`` is
        true (the cable), ``A(s, w, p)`` and ``A_jac(s, w, u, p)`` = d(A(w) u)/dw,
        shape (N, N, M).
    segments : sequence of Segment
        Contiguous, as for the statics.
    bcs : sequence of TimeBoundaryCondition
        Exactly N conditions.
    moment_continuity : bool
        As :attr:`solvers.problem.StaticProblem.moment_continuity`.
    source : callable (s (M,), t) -> (N, M), optional
        An extra term q(s, t) (manufactured solutions).
    loads : LoadFunction, optional
        Parameter values at the points that depend on time or on the state
        (position-dependent current, waves): they override the segments' values.
        Their dependence on w must be carried by the generated Jacobian (e.g. the
        current's slope parameters), or Newton loses its quadratic rate.
    """

    module: object
    segments: Sequence[Segment]
    bcs: Sequence[TimeBoundaryCondition]
    moment_continuity: bool = True
    source: Callable[[np.ndarray, float], np.ndarray] | None = None
    loads: LoadFunction | None = None

    def __post_init__(self):
        n = len(self.module.STATES)
        if len(self.bcs) != n:
            raise ValueError(f"boundary conditions: expected {n} for the dynamic variant "
                             f"{getattr(self.module, 'NAME', '?')}, got {len(self.bcs)}")
        if not getattr(self.module, "DYNAMIC", False):
            raise ValueError(f"module {getattr(self.module, 'NAME', '?')}: expected a dynamic variant "
                             "(DYNAMIC = True, with A)")

    @property
    def state_dependent_a(self) -> bool:
        return bool(getattr(self.module, "A_DEPENDS_ON_STATE", False))

    @property
    def length(self) -> float:
        return float(self.segments[-1].s1 - self.segments[0].s0)
