"""Manufactured solutions (MMS) for the static collocation solver, and their convergence studies.

Method (Salari & Knupp, SAND2000-1444; Roache 1998; Oberkampf & Roy 2010, ch. 6):
choose smooth states w*(s) and spatially varying coefficients, derive the source

    q(s) = w*'(s) - f(s, w*(s); p(s))

SYMBOLICALLY from the derived first-order system
(``derivation.first_order.preset(variant).rhs``), so that w* solves
w_s = f + q exactly; solve with boundary conditions taken from w* on uniformly
refined meshes (no adaptation) and measure the observed order of the error at
the mesh points, p = ln(E_h / E_{h/2}) / ln 2, against the scheme's 2K - 2.

Cases
-----
* ``static2d``: planar, every term of II.121-II.130 active (loads, damping
  terms, internal flow, EA(s), EI_eta(s) with EI_eta_s = dEI_eta/ds).
* ``static3d``: torsion, EI_xi != EI_eta, all three Euler angles active, theta
  in [-0.1, 0.7] rad (far from +-pi/2), EI_xi(s), EI_eta(s), GI_p(s), EA(s).
* ``jump2d``, ``jump3d``: two segments; the rigidities jump by a factor at the
  join while the manufactured moments EI*Omega (and GI_p*Omega_zeta) are smooth,
  so Omega jumps exactly as the moment-continuity join condition demands.  The
  source jumps too, so it is given per segment (``Segment.source``).

Boundary-condition sets (each end gets one kind, every kind is tested at each end)
----------------------------------------------------------------------------------
* ``clamped-loaded``: positions, s* and angles at a; forces and moments at b.
* ``pinned-pinned``: positions and moments at both ends (+ s* and, in 3-D, the
  twist angle psi at a), with finite-difference BC Jacobians (jacobian=None).
* ``loaded-clamped``: forces, moments and s* at a; positions and angles at b.

The registered studies (one case per manufactured case and BC set) are in
:mod:`verification.cases.mms`.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable, Sequence

import numpy as np
import sympy as sp

from derivation import symbols as S
from derivation.first_order import preset
from generated import load as load_generated
from solvers.collocation import solve_static
from solvers.problem import BoundaryCondition, Segment, StaticProblem, fix_state

s = S.s
#: Length of the manufactured riser section (m): long enough for realistic
#: tensions/curvatures, the manufactured functions vary O(1) over it.
LENGTH = 100.0
u = s / LENGTH

#: Mesh levels (numbers of uniform intervals) per order.  Chosen from a study on
#: 2..128 intervals: the finest pair is in the asymptotic range (the observed
#: orders of the last two pairs agree to 0.05), and the finest error stays
#: >= ~5e-14 (order 8) to ~1e-9 (order 4), while the round-off floor of the
#: scaled collocation system -- measured by refining further until the error
#: stops falling -- is ~3e-15 to ~3e-13 depending on the BC set (eps times the
#: condition number; positions fixed at both ends are the worst, through EA).
#: At 20x or more above the floor, round-off shifts the fitted order by at most
#: log2(1 + 1/20) = 0.07 (order 8, worst case) and typically by < 0.01.
LEVELS = {4: (8, 16, 32, 64), 6: (4, 8, 16, 32), 8: (2, 4, 8, 16)}

BC_SETS = {
    "clamped-loaded": {"a": ("x", "y", "z", "s_star", "phi", "theta", "psi"),
                       "b": ("T", "Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta")},
    "pinned-pinned": {"a": ("x", "y", "z", "s_star", "psi", "Omega_xi", "Omega_eta"),
                      "b": ("x", "y", "z", "Omega_zeta", "Omega_xi", "Omega_eta")},
    "loaded-clamped": {"a": ("T", "Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta", "s_star"),
                       "b": ("x", "y", "z", "phi", "theta", "psi")},
}
#: The BC set whose conditions are handed over without analytic Jacobians.
FINITE_DIFFERENCE_BC_SET = "pinned-pinned"

RIGIDITY_OF_MOMENT = {"Omega_eta": "EI_eta", "Omega_xi": "EI_xi", "Omega_zeta": "GI_p"}


# --------------------------------------------------------------------------- #
# manufactured states and coefficients                                        #
# --------------------------------------------------------------------------- #
def states_3d() -> dict[str, sp.Expr]:
    """Smooth states with realistic magnitudes for a 100 m riser section (SI)."""
    L = LENGTH
    return {
        "T": 5.0e4 * (1 + 0.3 * sp.sin(1.7 * u + 0.4)),
        "Q_xi": 3.0e3 * sp.cos(2.1 * u + 0.2),
        "Q_eta": 2.0e3 * sp.sin(1.6 * u + 0.9),
        "Omega_zeta": 0.01 * (0.5 + sp.sin(1.4 * u)),
        "Omega_xi": 0.012 * sp.cos(1.8 * u + 0.6),
        "Omega_eta": 0.015 * (0.4 + sp.cos(2.3 * u + 0.1)),
        "phi": 0.8 + 0.5 * sp.sin(2.5 * u + 0.3),
        "theta": 0.3 + 0.4 * sp.sin(2.0 * u + 0.7),
        "psi": -0.4 + 0.6 * sp.cos(1.9 * u + 0.2),
        "x": L * (0.7 * u + 0.05 * sp.sin(3.0 * u)),
        "y": L * (0.6 * u - 0.1 * (sp.cos(2.0 * u) - 1)),
        "z": L * (0.2 * u + 0.05 * sp.sin(2.2 * u)),
        "s_star": L * (u + 1e-3 * (u + 0.5 * sp.sin(2.0 * u))),
    }


def params_3d() -> dict[str, sp.Expr]:
    """Spatially varying coefficients and modest loads (SI); *_s added later."""
    return {
        "EA": 5.0e8 * (1 + 0.2 * u),
        "EI_eta": 8.0e7 * (1 + 0.4 * sp.sin(1.2 * u + 0.3)),
        "EI_xi": 1.04e8 * (1 + 0.3 * sp.cos(1.5 * u)),
        "GI_p": 6.4e7 * (1 + 0.2 * sp.sin(1.1 * u + 0.5)),
        "W": 800.0 * (1 + 0.25 * u),
        "c": 3.0 + 0.5 * sp.sin(u),
        "Ji_eta": 5.0 * (1 + 0.1 * sp.cos(u)),
        "Ji_xi": 5.5 * (1 + 0.1 * sp.sin(u)),
        "Ji_zeta": 10.0 + 0 * u,
        "F_H_xi": 150.0 * sp.cos(1.1 * u),
        "F_H_eta": -40.0 + 20.0 * u,
        "F_H_zeta": 10.0 * sp.sin(u),
        "M_H_eta": 2.0 + u,
        "M_H_xi": -3.0 * sp.cos(u),
        "M_H_zeta": 5.0 + 0 * u,
        "Theta_eta": 0.2 * sp.cos(u),
        "Theta_xi": -0.5 + 0 * u,
        "Theta_zeta": 1.0 * sp.sin(0.5 * u),
        "Delta_xi": 1.0 * sp.sin(0.7 * u),
        "Delta_eta": -1.0 + 0 * u,
        "Delta_zeta": 0.5 + 0 * u,
    }


def with_rigidity_gradients(params: dict[str, sp.Expr], names) -> dict[str, sp.Expr]:
    """Add EI_xi_s = dEI_xi/ds etc., consistently, for the parameters the variant uses."""
    out = {k: v for k, v in params.items() if k in names}
    for rigidity in ("EI_eta", "EI_xi", "GI_p"):
        if rigidity + "_s" in names:
            out[rigidity + "_s"] = sp.diff(params[rigidity], s)
    missing = [n for n in names if n not in out]
    if missing:
        raise KeyError(f"manufactured parameters missing for {missing}")
    return out


# --------------------------------------------------------------------------- #
# the symbolic source and its numeric form                                    #
# --------------------------------------------------------------------------- #
def manufactured_source(variant: str, states: dict[str, sp.Expr], params: dict[str, sp.Expr]) -> list[sp.Expr]:
    """q = w*_s - f(s, w*; p(s)) - A(s; p) w*_t from the derived FirstOrderSystem, one expression per state.

    f is the system's ``rhs`` and A its coefficient of w_t (II.112, the dynamic variants; A is
    None for the static ones, II.118, and there w* does not depend on t).
    """
    system = preset(variant)
    subs = {sym: states[sym.name] for sym in system.states}
    subs.update({sym: params[sym.name] for sym in system.params})
    q = [sp.diff(states[sym.name], s) - row.xreplace(subs) for sym, row in zip(system.states, system.rhs)]
    if system.A is not None:
        rates = sp.Matrix([sp.diff(states[sym.name], S.t) for sym in system.states])
        inertia = system.A.xreplace(subs) * rates
        q = [qi - inertia[i] for i, qi in enumerate(q)]
    return q


def vector_function(exprs: Sequence[sp.Expr], variables: Sequence[sp.Symbol] = (s,)) -> Callable[..., np.ndarray]:
    """Lambdify once: (s (M,), *others) -> (len(exprs), M), constants broadcast; ``variables``
    are s and the scalars after it (t for the dynamic cases)."""
    fn = sp.lambdify(tuple(variables), list(exprs), modules="numpy", cse=True)

    def evaluate(x, *others):
        x = np.asarray(x, dtype=float)
        return np.stack([np.broadcast_to(np.asarray(v, dtype=float), x.shape) for v in fn(x, *others)])
    return evaluate


def param_value(expr: sp.Expr):
    """A Segment parameter: a float for a constant, else a lambdified s (M,) -> (M,)."""
    expr = sp.sympify(expr)
    if not expr.free_symbols:
        return float(expr)
    fn = sp.lambdify(s, expr, modules="numpy")
    return lambda x: np.broadcast_to(np.asarray(fn(np.asarray(x, dtype=float)), dtype=float),
                                     np.shape(x)).copy()


@dataclasses.dataclass(frozen=True)
class Piece:
    """One segment of a manufactured case: its interval, exact states, params, source."""

    s0: float
    s1: float
    exact: Callable[[np.ndarray], np.ndarray]      # s (M,) -> (N, M)
    source: Callable[[np.ndarray], np.ndarray]     # s (M,) -> (N, M)
    params: dict                                   # name -> float or callable


@dataclasses.dataclass(frozen=True)
class ManufacturedCase:
    """A manufactured solution on one or more segments of [a, b]."""

    name: str
    variant: str
    pieces: tuple[Piece, ...]
    state_scale: np.ndarray   # (N,) max |w*| over [a, b]: the yardstick of the relative error

    @property
    def module(self):
        return load_generated(self.variant)

    @property
    def a(self) -> float:
        return self.pieces[0].s0

    @property
    def b(self) -> float:
        return self.pieces[-1].s1

    def exact(self, s_points: np.ndarray, segment: np.ndarray | None = None) -> np.ndarray:
        """w*(s) (N, M); ``segment`` (M,) picks the piece at a join (default: by position)."""
        s_points = np.asarray(s_points, dtype=float)
        if segment is None:
            edges = np.array([p.s0 for p in self.pieces[1:]])
            segment = np.searchsorted(edges, s_points, side="right")
        out = np.empty((len(self.module.STATES), len(s_points)))
        for k, piece in enumerate(self.pieces):
            mask = segment == k
            if mask.any():
                out[:, mask] = piece.exact(s_points[mask])
        return out

    def problem(self, bc_set: str) -> StaticProblem:
        """The StaticProblem with the manufactured sources and BCs of ``bc_set`` from w*."""
        module = self.module
        single = len(self.pieces) == 1
        segments = [Segment(p.s0, p.s1, p.params, name=f"{self.name}[{k}]",
                            source=None if single else p.source) for k, p in enumerate(self.pieces)]
        return StaticProblem(module=module, segments=segments,
                             bcs=boundary_conditions(self, bc_set), moment_continuity=True,
                             source=self.pieces[0].source if single else None)

    def guess(self, s_points: np.ndarray) -> np.ndarray:
        """w* plus a smooth 1 % (of the state scale) perturbation: Newton has work to do."""
        s_points = np.asarray(s_points, dtype=float)
        phase = 3.1 * (s_points - self.a) / (self.b - self.a)
        n = np.arange(len(self.state_scale))[:, None]
        return self.exact(s_points) + 1e-2 * self.state_scale[:, None] * np.sin(phase[None, :] + 0.5 * n)


def boundary_conditions(case: ManufacturedCase, bc_set: str) -> list[BoundaryCondition]:
    """``fix_state`` conditions with the values of w* at the ends; the
    :data:`FINITE_DIFFERENCE_BC_SET` drops the analytic Jacobians."""
    module = case.module
    spec = BC_SETS[bc_set]
    wa = case.exact(np.array([case.a]), np.array([0]))[:, 0]
    wb = case.exact(np.array([case.b]), np.array([len(case.pieces) - 1]))[:, 0]
    out = []
    for end, values in (("a", wa), ("b", wb)):
        for name in spec[end]:
            if name in module.STATES:
                bc = fix_state(module, end, name, float(values[module.STATE_INDEX[name]]))
                if bc_set == FINITE_DIFFERENCE_BC_SET:
                    bc = BoundaryCondition(bc.residual, None, bc.label)
                out.append(bc)
    return out


def _build_case(name: str, variant: str, piece_specs) -> ManufacturedCase:
    """piece_specs: [(s0, s1, states dict, params dict)] -> ManufacturedCase (lambdified once)."""
    system = preset(variant)
    state_names, param_names = system.state_names, system.param_names
    pieces = []
    for s0, s1, states, params in piece_specs:
        states = {k: states[k] for k in state_names}
        params = with_rigidity_gradients(params, param_names)
        q = manufactured_source(variant, states, params)
        pieces.append(Piece(s0, s1, vector_function([states[k] for k in state_names]), vector_function(q),
                            {k: param_value(v) for k, v in params.items()}))
    sample = np.concatenate([np.linspace(p.s0, p.s1, 401) for p in pieces])
    seg = np.repeat(np.arange(len(pieces)), 401)
    values = np.concatenate([p.exact(sample[seg == k]) for k, p in enumerate(pieces)], axis=1)
    return ManufacturedCase(name, variant, tuple(pieces), np.max(np.abs(values), axis=1))


@functools.lru_cache(maxsize=None)
def case(name: str) -> ManufacturedCase:
    """The manufactured case ``static2d``, ``static3d``, ``jump2d`` or ``jump3d`` (cached)."""
    if name in ("static2d", "static3d"):
        return _build_case(name, name, [(0.0, LENGTH, states_3d(), params_3d())])
    if name in ("jump2d", "jump3d"):
        variant = "static2d" if name == "jump2d" else "static3d"
        mid = 0.5 * LENGTH
        factors = ({"EI_eta": 1.0, "EI_xi": 1.0, "GI_p": 1.0},      # left segment
                   {"EI_eta": 2.5, "EI_xi": 0.6, "GI_p": 1.8})      # right: rigidities jump at s = L/2
        base_states, base_params = states_3d(), params_3d()
        # smooth manufactured moments m = EI * Omega (and GI_p * Omega_zeta) across the join
        moments = {om: base_states[om] * base_params[ei] for om, ei in RIGIDITY_OF_MOMENT.items()}
        specs = []
        for (s0, s1), factor in zip(((0.0, mid), (mid, LENGTH)), factors):
            params = dict(base_params)
            for ei in ("EI_eta", "EI_xi", "GI_p"):
                params[ei] = factor[ei] * base_params[ei]
            states = dict(base_states)
            for om, ei in RIGIDITY_OF_MOMENT.items():
                states[om] = moments[om] / params[ei]
            specs.append((s0, s1, states, params))
        return _build_case(name, variant, specs)
    raise KeyError(f"unknown manufactured case {name!r}")


# --------------------------------------------------------------------------- #
# convergence study                                                           #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class ConvergenceStudy:
    """Errors on uniformly refined meshes and the observed orders.

    Attributes
    ----------
    case, bc_set : str
    order : int
        The scheme's order at the mesh points (2K - 2).
    intervals : tuple of int
        Uniform intervals per level.
    errors : tuple of float
        max over states and mesh points of |w - w*| / max|w*| (per state).
    observed : tuple of float
        ln(E_i / E_{i+1}) / ln(n_{i+1} / n_i) between consecutive levels.
    niter : tuple of int
        Newton iterations per level.
    """

    case: str
    bc_set: str
    order: int
    intervals: tuple
    errors: tuple
    observed: tuple
    niter: tuple

    @property
    def finest_order(self) -> float:
        return self.observed[-1]


def observed_orders(intervals: Sequence[int], errors: Sequence[float]) -> tuple[float, ...]:
    """p = ln(E_h / E_{h/r}) / ln r between consecutive levels, r = n_{i+1}/n_i."""
    return tuple(math.log(errors[i] / errors[i + 1]) / math.log(intervals[i + 1] / intervals[i])
                 for i in range(len(errors) - 1))


def order_figure(title: str, sizes, errors, order: int, x_label: str, y_label: str, label: str,
                 command: str) -> dict:
    """The figure spec of a convergence study (verification convention): the errors against
    the step or mesh size, log-log, with C size^order through the finest point."""
    anchor = errors[-1] / sizes[-1] ** order
    return {"title": title, "x_label": x_label, "y_label": y_label,
            "log_x": True, "log_y": True, "kind": "line",
            "series": [{"label": f"{label} (computed)", "x": list(sizes), "y": list(errors), "role": "computed"},
                       {"label": f"slope {order} (expected)", "x": list(sizes),
                        "y": [anchor * v ** order for v in sizes], "role": "reference"}],
            "command": command}


def mesh_error(mms: ManufacturedCase, result) -> float:
    """Largest relative error at the mesh points (both sides of a join)."""
    disc = result.discretization
    idx = disc.mesh_point_indices
    exact = mms.exact(result.s[idx], disc.segment_of_point[idx])
    return float(np.max(np.abs(result.w[:, idx] - exact) / mms.state_scale[:, None]))


def convergence_study(name: str, bc_set: str, order: int, intervals: Sequence[int] | None = None,
                      ) -> ConvergenceStudy:
    """Solve case ``name`` with ``bc_set`` at ``order`` on uniform meshes, no adaptation.

    Raises
    ------
    RuntimeError
        If a solve fails (its message and residual are in the error).
    """
    mms = case(name)
    problem = mms.problem(bc_set)
    intervals = tuple(intervals or LEVELS[order])
    errors, niters = [], []
    for n in intervals:
        mesh = np.linspace(mms.a, mms.b, n + 1)
        if len(mms.pieces) > 1:
            mesh = np.union1d(mesh, [p.s0 for p in mms.pieces[1:]])
        # tol only sets the Newton tolerance here (1e-12 scaled step, see
        # solvers.collocation.NEWTON_TOL_MIN): far below every level's error.
        result = solve_static(problem, mms.guess, tol=1e-12, order=order, initial_mesh=mesh, adapt=False)
        if not result.success:
            raise RuntimeError(f"{name}/{bc_set}/order {order}/{n} intervals: {result.message}; "
                               f"residual {result.residual}")
        errors.append(mesh_error(mms, result))
        niters.append(result.niter)
    return ConvergenceStudy(name, bc_set, order, intervals, tuple(errors), observed_orders(intervals, errors),
                            tuple(niters))
