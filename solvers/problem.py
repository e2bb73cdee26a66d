"""The static boundary-value problem handed to the solvers (seed II.15, II.118).

A :class:`StaticProblem` is what the static solvers are given: a generated
variant module (``STATES``, ``STATE_INDEX``, ``PARAMS``, ``rhs``, ``jac``), the
riser cut into segments of unstretched arc length with their parameters, and
the boundary conditions at the two ends.  The solvers
(:mod:`solvers.collocation`) only read it.

Units are SI: s in m, forces in N, moments in N*m, angles in rad.
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Mapping, Sequence, Union

import numpy as np

#: A parameter value on a segment: a constant, or a function of s (m) -> array.
ParamValue = Union[float, Callable[[np.ndarray], np.ndarray]]


@dataclasses.dataclass(frozen=True)
class Segment:
    """A stretch [s0, s1] of unstretched arc length with its parameters.

    Attributes
    ----------
    s0, s1 : float
        Ends of the segment (m), s1 > s0.
    params : mapping str -> ParamValue
        A value for every name of the variant's ``PARAMS``; callables are
        evaluated at the mesh points of the segment (shape (M,) -> (M,)).
    name : str
        For messages and reports (e.g. "buoyancy section").
    source : callable s (M,) -> (N, M), optional
        An extra term added to the right-hand side on this segment only (on top
        of :attr:`StaticProblem.source`).  A source that jumps at a segment join
        (a manufactured solution whose curvature jumps where EI does) needs it:
        at the join point itself a single q(s) cannot tell the two sides apart.
    """

    s0: float
    s1: float
    params: Mapping[str, ParamValue]
    name: str = ""
    source: Callable[[np.ndarray], np.ndarray] | None = None

    def evaluate(self, s: np.ndarray) -> dict[str, np.ndarray | float]:
        """Parameter values at the points ``s`` (shape (M,))."""
        return {k: (v(s) if callable(v) else v) for k, v in self.params.items()}


@dataclasses.dataclass(frozen=True)
class BoundaryCondition:
    """One scalar condition g(w_a, w_b) = 0 on the end states.

    Attributes
    ----------
    residual : callable (w_a (N,), w_b (N,)) -> float
        The condition; w_a = w(s_start), w_b = w(s_end).
    jacobian : callable (w_a, w_b) -> (dg/dw_a (N,), dg/dw_b (N,)), optional
        Analytic derivatives; finite differences when None.
    label : str
        What it says, for messages ("x(0) = 0", "M^eta(L) = 0").
    """

    residual: Callable[[np.ndarray, np.ndarray], float]
    jacobian: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None
    label: str = ""


def fix_state(module, end: str, state: str, value: float) -> BoundaryCondition:
    """The linear condition ``state(end) = value`` (end 'a' = s start, 'b' = s end)."""
    if end not in ("a", "b"):
        raise ValueError(f"end: expected 'a' or 'b', got {end!r}")
    if state not in module.STATES:
        raise KeyError(f"state {state!r} is not one of {module.STATES}")
    i = module.STATE_INDEX[state]
    n = len(module.STATES)
    unit = np.zeros(n)
    unit[i] = 1.0
    zero = np.zeros(n)

    if end == "a":
        return BoundaryCondition(lambda wa, wb: wa[i] - value, lambda wa, wb: (unit, zero),
                                 f"{state}(a) = {value:g}")
    return BoundaryCondition(lambda wa, wb: wb[i] - value, lambda wa, wb: (zero, unit),
                             f"{state}(b) = {value:g}")


@dataclasses.dataclass(frozen=True)
class StaticProblem:
    """w_s = rhs(s, w; p) on the segments, with len(states) boundary conditions.

    Attributes
    ----------
    module : module
        A generated static variant (``generated.static2d``, ... or an on-demand one).
    segments : sequence of Segment
        Contiguous: segments[k].s1 == segments[k+1].s0.
    bcs : sequence of BoundaryCondition
        Exactly N = len(module.STATES) conditions.
    moment_continuity : bool
        At a segment join where EI jumps, keep the bending moment EI*Omega (and
        GI_p*Omega^zeta) continuous rather than Omega itself (II.11).
    source : callable s (M,) -> (N, M), optional
        An extra term q(s) added to the right-hand side, w_s = rhs + q: the
        manufactured-solution source of the verification cases (zero otherwise).
    scale_floors : mapping state name -> float, optional
        The least scale (the state's SI unit) each named state is measured against,
        besides the unit floors of :func:`solvers.collocation.scaling.absolute_floors`:
        what the problem knows of a state's resolution (a tension is resolved to its
        axial rigidity times a strain far below any the model carries).
    """

    module: object
    segments: Sequence[Segment]
    bcs: Sequence[BoundaryCondition]
    moment_continuity: bool = True
    source: Callable[[np.ndarray], np.ndarray] | None = None
    scale_floors: Mapping[str, float] | None = None

    def __post_init__(self):
        n = len(self.module.STATES)
        if len(self.bcs) != n:
            raise ValueError(f"boundary conditions: expected {n} for the {len(self.module.STATES)}-state variant "
                             f"{getattr(self.module, 'NAME', '?')}, got {len(self.bcs)}")
        for a, b in zip(self.segments[:-1], self.segments[1:]):
            if not np.isclose(a.s1, b.s0):
                raise ValueError(f"segments: {a.name or 'segment'} ends at s = {a.s1} but the next starts at {b.s0}")
        for seg in self.segments:
            if not seg.s1 > seg.s0:
                raise ValueError(f"segment {seg.name!r}: s1 = {seg.s1} must exceed s0 = {seg.s0}")
            defaults = getattr(self.module, "PARAM_DEFAULTS", {})
            missing = [k for k in self.module.PARAMS if k not in seg.params and k not in defaults]
            if missing:
                raise KeyError(f"segment {seg.name!r}: missing parameters {missing}")

    @property
    def length(self) -> float:
        return float(self.segments[-1].s1 - self.segments[0].s0)
