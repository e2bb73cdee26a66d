"""Stage 2 of :mod:`solvers.dynamics`: one time step as a boundary-value problem in s.

Input: a :class:`~.problem.DynamicProblem`, a mesh (m + 1,), the collocation
order.  Output: a :class:`StepDiscretization`, the static solver's
:class:`~solvers.collocation.Discretization` of the same segments and mesh
whose equations, once :meth:`StepDiscretization.set_step` has fixed the step,
are those of the generalised-alpha step: with X = W_{n+af} the unknowns (the
states at the collocation points at t_n + af dt) and V_{n+am} = kappa (X - W_n)
+ beta V_n (:meth:`~.schemes.GeneralizedAlpha.rate_map`),

    X_s = f(s, X; p(t, X)) + A (kappa (X - W_n) + beta V_n) + q(s, t_n + af dt),
    g(W_{n+1}(start), W_{n+1}(end), t_{n+1}) = 0,   W_{n+1} = W_n + (X - W_n) / af,

(a condition on the rates, omega = E theta_t, at the alpha-level with V_{n+am}: :class:`_Clock`)

collocated by Lobatto IIIA exactly as the statics (the same joins, moment
continuity, banded or condensed LU): a step is a static solve of a modified
right-hand side, whose Jacobian is d f / d w + kappa A (+ d(A(w) V) / d w for a
state-dependent A).  Newton (:func:`solvers.collocation.newton`) runs on it
unchanged.
"""
from __future__ import annotations

import numpy as np

from ..collocation import CollocationSolution, Discretization, Linearisation
from ..collocation.scaling import SAME_UNIT_FLOOR
from ..problem import BoundaryCondition, StaticProblem
from .problem import DynamicProblem


class _Clock:
    """What the step's end conditions read.

    A condition on the end states (positions, angles, forces, velocities) holds at the step's
    end: on W_{n+1} = scale X + offset at t_end (:meth:`~.schemes.GeneralizedAlpha.end_map`);
    a condition on the rates (omega = E theta_t) holds where the step's equations have their
    rates: on X at t (the alpha-level time) with V_{n+am} = kappa X + rate_offset.  (Held on X at
    the alpha-level, a condition on the states leaves W_{n+1} off it by -rho_inf times the
    previous step's miss, an alternation that the time-error estimate reads as a third
    derivative: measured, the taut bar's axial wave then stopped at rho_inf = 0.8 and the
    clamped catenary's sway crawled; the rate conditions held at the step's end made a beam's
    high mode gain energy at rho_inf = 0.5.)
    """

    def __init__(self, n: int):
        self.t = 0.0            # t_n + af dt: the loads' and the rate conditions' time
        self.t_end = 0.0        # t_{n+1}: the state conditions' time
        self.scale = 1.0
        self.offset_a = np.zeros(n)
        self.offset_b = np.zeros(n)
        self.kappa = 0.0
        self.rate_offset_a = np.zeros(n)
        self.rate_offset_b = np.zeros(n)

    def states(self, wa, wb):
        """W_{n+1} at the ends from the unknowns X there."""
        return self.scale * wa + self.offset_a, self.scale * wb + self.offset_b

    def rates(self, wa, wb):
        """V_{n+am} at the ends from the unknowns X there."""
        return self.kappa * wa + self.rate_offset_a, self.kappa * wb + self.rate_offset_b


def _frozen(bc, clock: _Clock) -> BoundaryCondition:
    """A time-dependent condition as a static one read at ``clock`` (see :class:`_Clock`): the end
    states and rates are affine in the step's unknowns, so d g / d X = scale dg/dw, or
    dg/dw + kappa dg/dv for a condition on the rates."""
    if not bc.uses_rates:
        def residual(wa, wb):
            return bc.residual(*clock.states(wa, wb), clock.t_end)

        def jacobian(wa, wb):
            ga, gb = bc.jacobian(*clock.states(wa, wb), clock.t_end)
            return clock.scale * ga, clock.scale * gb
    else:
        def residual(wa, wb):
            return bc.residual(wa, wb, clock.t, *clock.rates(wa, wb))

        def jacobian(wa, wb):
            ga, gb, gva, gvb = bc.jacobian(wa, wb, clock.t, *clock.rates(wa, wb))
            return ga + clock.kappa * gva, gb + clock.kappa * gvb

    return BoundaryCondition(residual, None if bc.jacobian is None else jacobian, bc.label)


class StepDiscretization(Discretization):
    """The collocation equations of one generalised-alpha step (see the module docstring).

    Parameters
    ----------
    problem : DynamicProblem
    mesh : array_like, shape (m + 1,)
    order : int
        Collocation order at the mesh points (2K - 2).

    Attributes (besides the Discretization's)
    -----------------------------------------
    dynamic : DynamicProblem
    differential : ndarray of bool, shape (N,)
        States whose time derivative enters the equations (a non-zero column of A):
        the ones the time-error estimate measures.
    """

    def __init__(self, problem: DynamicProblem, mesh, order: int = 4):
        self.dynamic = problem
        self._clock = _Clock(len(problem.module.STATES))
        static = StaticProblem(problem.module, problem.segments, [_frozen(bc, self._clock) for bc in problem.bcs],
                               problem.moment_continuity)
        super().__init__(static, mesh, order)
        self._state_a = problem.state_dependent_a
        self._kappa = 0.0
        self._offset = None     # beta V_n - kappa W_n at the points, (N, P)
        self._source_now = None
        if self._state_a:
            probe = self.module.A(self.s, np.ones((self.n_states, self.n_points)), self._point_params)
            self._A = None
        else:
            probe = self._A = np.asarray(self.module.A(self.s, self._point_params), dtype=float)
        units = np.array(self.units, dtype=object)
        self._rate_groups = [(np.flatnonzero(units == u[:-2]), np.flatnonzero(units == u))
                             for u in sorted(set(self.units)) if u.endswith("/s") and u[:-2] in set(self.units)]
        a_pattern = (probe != 0).any(axis=2)
        self.differential = a_pattern.any(axis=0)
        self._pattern = self._pattern | a_pattern
        self._rows = None   # rebuild the Jacobian structure with A's entries

    # ------------------------------------------------------------- the step
    def set_step(self, t_alpha: float, kappa: float, w_n: np.ndarray, beta_v_n: np.ndarray,
                 ends: tuple | None = None) -> None:
        """Fix the step: V_{n+am} = kappa (X - w_n) + beta_v_n at the points, time t_alpha.

        Parameters
        ----------
        t_alpha : float
            t_n + af dt (s).
        kappa : float
            am / (af gamma dt) (1/s).
        w_n, beta_v_n : ndarray, shape (N, P)
            W_n and beta V_n at the points.
        ends : (t_end, scale, offset (N, P)), optional
            Where the conditions on the end states hold: at t_end on scale X + offset
            (:meth:`~.schemes.GeneralizedAlpha.end_map`: W_{n+1} at t_{n+1}).  Default: on X at
            t_alpha (scale 1, offset 0: the initial settle, and a step of a static kind).
        """
        self._clock.t = float(t_alpha)
        self._kappa = float(kappa)
        self._offset = beta_v_n - kappa * w_n
        c = self._clock
        c.kappa = float(kappa)
        c.rate_offset_a, c.rate_offset_b = self._offset[:, 0].copy(), self._offset[:, -1].copy()
        if ends is None:
            c.t_end, c.scale = float(t_alpha), 1.0
            c.offset_a, c.offset_b = np.zeros(self.n_states), np.zeros(self.n_states)
        else:
            t_end, scale, offset = ends
            c.t_end, c.scale = float(t_end), float(scale)
            c.offset_a, c.offset_b = offset[:, 0].copy(), offset[:, -1].copy()
        self._last_f = None
        q = self.dynamic.source
        self._source_now = None if q is None else np.asarray(q(self.s, self._clock.t), dtype=float)

    @property
    def t(self) -> float:
        return self._clock.t

    # ------------------------------------------------- the end conditions
    def _bc_residual(self, w: np.ndarray) -> np.ndarray:
        """The N end-condition rows (N,) at the step's states w (N, P), all from one evaluation of
        the end states W_{n+1} and rates V_{n+am} (:class:`_Clock`), not one per row: the rows are
        what the frozen conditions (:func:`_frozen`) return, evaluated on the same arrays."""
        c = self._clock
        wa, wb = w[:, 0], w[:, -1]
        sa, sb = c.states(wa, wb)
        ra = rb = None
        out = np.empty(len(self.dynamic.bcs))
        for r, bc in enumerate(self.dynamic.bcs):
            if bc.uses_rates:
                if ra is None:
                    ra, rb = c.rates(wa, wb)
                out[r] = bc.residual(wa, wb, c.t, ra, rb)
            else:
                out[r] = bc.residual(sa, sb, c.t_end)
        return out

    def bc_jacobian(self, w: np.ndarray) -> np.ndarray:
        """The end conditions' Jacobian (N, 2N) in the step's unknowns X at w (N, P), the analytic
        rows from one evaluation of the end states and rates (as :meth:`_bc_residual`), the rows
        without a Jacobian by the statics' central differences of the frozen conditions."""
        if any(bc.jacobian is None for bc in self.dynamic.bcs):
            return super().bc_jacobian(w)
        c = self._clock
        N = self.n_states
        wa, wb = w[:, 0].copy(), w[:, -1].copy()
        sa, sb = c.states(wa, wb)
        ra, rb = c.rates(wa, wb)
        out = np.empty((N, 2 * N))
        for r, bc in enumerate(self.dynamic.bcs):
            if bc.uses_rates:
                ga, gb, gva, gvb = bc.jacobian(wa, wb, c.t, ra, rb)
                out[r, :N], out[r, N:] = ga + c.kappa * gva, gb + c.kappa * gvb
            else:
                ga, gb = bc.jacobian(sa, sb, c.t_end)
                out[r, :N], out[r, N:] = c.scale * ga, c.scale * gb
        return out

    def _scales(self, w: np.ndarray) -> np.ndarray:
        """The statics' state scales, with the rates (units ``u/s``) floored at
        SAME_UNIT_FLOOR * kappa * (the largest scale of unit u): a riser at rest has v = omega = 0,
        whose last-resort floor (1e-12) would make their columns vanish beside kappa * positions in
        the kinematic end conditions; a rate is measured against what the step can produce from a
        change of SAME_UNIT_FLOOR in the matching displacement.  kappa = 0 (the initial settle): 1/s."""
        scale = super()._scales(w)
        rate = self._kappa if self._kappa > 0.0 else 1.0
        for base, rows in self._rate_groups:
            floor = SAME_UNIT_FLOOR * rate * float(np.max(scale[base]))
            scale[rows] = np.maximum(scale[rows], floor)
        return scale

    def rates(self, w: np.ndarray) -> np.ndarray:
        """V_{n+am} (N, P) at the step's states w = X (N, P)."""
        return self._kappa * w + self._offset

    def params_at(self, w: np.ndarray) -> dict:
        """The parameters at the points for the states w (N, P): the segments' with the loads applied."""
        loads = self.dynamic.loads
        if loads is None:
            return self._point_params
        p = dict(self._point_params)
        p.update(loads(self._clock.t, self.s, w, self.segment_of_point))
        return p

    def a_matrix(self, w: np.ndarray, p: dict) -> np.ndarray:
        """A (N, N, P) at the points."""
        return self.module.A(self.s, w, p) if self._state_a else self._A

    def _dynamic_rhs(self, w, p, f, a=None):
        """f + A V (+ q) (N, P); ``a``: A (N, N, P) at (w, p) when the caller has it already."""
        v = self.rates(w)
        f = f + np.einsum("ijk,jk->ik", self.a_matrix(w, p) if a is None else a, v)
        return f if self._source_now is None else f + self._source_now

    # ------------------------------------------------ Newton's two entries
    def residual(self, U: np.ndarray, param_overrides=None) -> np.ndarray:
        """The step's collocation residual (n,) at U = pack(X)."""
        w = self.unpack(U)
        p = self.params_at(w)
        f = self._dynamic_rhs(w, p, self.module.rhs(self.s, w, p))
        return self._assemble_residual(w, f, p)

    def _step_rhs_jac(self, w, p, rhs: bool = True):
        """The step's right-hand side f + A V (+ q) (N, P) (None unless ``rhs``) and its derivative
        in X, d f / d w + kappa A (+ d(A(w) V) / d w) (N, N, P)."""
        f, J = self.module.rhs_jac(self.s, w, p)
        a = self.a_matrix(w, p)     # once: a state-dependent A costs as much as the rhs
        J = J + self._kappa * a
        if self._state_a:
            J = J + self.module.A_jac(self.s, w, self.rates(w), p)
        return (self._dynamic_rhs(w, p, f, a) if rhs else None), J

    def linearisation(self, U: np.ndarray, param_overrides=None, residual: bool = True) -> Linearisation:
        """Residual and block Jacobian at U: d f / d w + kappa A (+ d(A(w) V) / d w); R is None
        with ``residual=False`` (as :meth:`Discretization.linearisation`)."""
        w = self.unpack(U)
        p = self.params_at(w)
        f, J = self._step_rhs_jac(w, p, residual)
        cl, cr = self._join_coefficients(p)
        R = self._assemble_residual(w, f, p) if residual else None
        return Linearisation(R, w, J, self.bc_jacobian(w), cl, cr)

    def slopes_at(self, t: float, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """w_s (N, P) at the points for the states w (N, P) with rates v (N, P) at time t:
        f(s, w; p(t, w)) + A v (+ q(s, t)), the slopes of the collocation polynomial.  The last
        one is kept: an output's quantities and its touchdown read the same state."""
        w, v = np.asarray(w, dtype=float), np.asarray(v, dtype=float)
        key = (float(t), w.tobytes(), v.tobytes())
        last = getattr(self, "_last_slopes", None)
        if last is None or last[0] != key:
            last = self._last_slopes = (key, self._slopes(float(t), w, v))
        return last[1].copy()

    def _slopes(self, t: float, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """:meth:`slopes_at`, computed: the step's clock set to (t, rates v) and restored."""
        saved = (self._clock.t, self._kappa, self._offset, self._source_now)
        self._clock.t, self._kappa, self._offset = float(t), 0.0, v
        q = self.dynamic.source
        self._source_now = None if q is None else np.asarray(q(self.s, float(t)), dtype=float)
        try:
            p = self.params_at(w)
            return self._dynamic_rhs(w, p, self.module.rhs(self.s, w, p))
        finally:
            self._clock.t, self._kappa, self._offset, self._source_now = saved

    def solution_at(self, t: float, w: np.ndarray, v: np.ndarray) -> CollocationSolution:
        """The collocation polynomial u(s) of the states w (N, P) with rates v (N, P) at time t
        (slopes :meth:`slopes_at`); evaluate it anywhere in s."""
        f = self.slopes_at(t, w, v)
        return CollocationSolution(self.tableau, self.interval_left, self.h, w[:, self.interval_points[:, 0]],
                                   f[:, self.interval_points], self.interval_slices, self.states)

    def gauss_states(self, t: float, w: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
        """The collocation polynomial of the states w (N, P) with rates v (N, P) at time t, at the
        Gauss-Legendre points of every interval (K + 1 per interval, exact to degree 2K + 1: an
        integral of a quadratic in the states of the degree-K polynomial is exact).

        Returns
        -------
        s_q : ndarray, shape (m (K + 1),)
            The Gauss points (m), interval after interval.
        weights : ndarray, shape (m (K + 1),)
            Their quadrature weights h_i b_q (m): sum weights * g(s_q) = integral of g over the riser.
        u_q : ndarray, shape (N, m (K + 1))
            The states there.
        params_q : dict
            The segments' parameters there (scalars or (m (K + 1),) arrays), without the
            state-dependent loads.
        """
        f = self.slopes_at(t, w, v)
        tab = self.tableau
        Y1 = w[:, self.interval_points[:, 0]]                                   # (N, m)
        F = f[:, self.interval_points]                                          # (N, m, K)
        u_q = Y1[:, :, None] + self.h[None, :, None] * (F @ tab.quad_primitive.T)   # (N, m, K + 1)
        weights = (self.h[:, None] * tab.quad_weights[None, :]).ravel()
        return self.quad_s.copy(), weights, u_q.reshape(self.n_states, -1), self._resolve(None, "quad")

    def _residual_and_values(self, U, param_overrides=None):
        """(residual (n,), Jacobian values (nnz,)) of the step, from one ``rhs_jac`` pass: what the
        inherited public ``jacobian`` and ``residual_and_jacobian`` return, so that they differentiate
        :meth:`residual` (the step's equations, not the static ones)."""
        w = self.unpack(U)
        p = self.params_at(w)
        f, J = self._step_rhs_jac(w, p)
        self._ensure_structure()
        if np.any(J[self._outside_pattern]):
            # a structural non-zero the probes missed (as in the statics): widen the pattern
            self._pattern = self._pattern | (J != 0).any(axis=2)
            self._build_structure()
        return self._assemble_residual(w, f, p), self._jacobian_values(w, J, p)

    def rhs_at_points(self, U: np.ndarray, w: np.ndarray, param_overrides=None) -> np.ndarray:
        """w_s (N, P) at the step's states w = unpack(U): f + A V (+ q), the slopes of the
        collocation polynomial (:meth:`solution` reads them)."""
        p = self.params_at(w)
        return self._dynamic_rhs(w, p, self.module.rhs(self.s, w, p))
