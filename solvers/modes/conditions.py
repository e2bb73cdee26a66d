"""End conditions of :mod:`solvers.modes`: linear rows, standard supports, linearised static conditions.

Input: a generated dynamic variant (its STATES, STATE_INDEX, ``jac``), an end
("a": s start, "b": s end), and where needed the static state at that end
(N,) and the parameters there.  Output: :class:`LinearBC` rows
k_a·w1(a) + k_b·w1(b) = λ (m_a·w1(a) + m_b·w1(b)), each coefficient of shape
(N,): single states (:func:`zero`), combinations (:func:`combination`), the
kinematic rows of a fixed end (:func:`kinematic_rows`), standard supports
(:func:`support_rows`), linearised nonlinear static conditions
(:func:`linearise`).  :func:`static_to_dynamic` maps a static solution
s (M,) -> (N0, M) to the dynamic variant's states, s (M,) -> (N, M).
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Mapping, Sequence

import numpy as np

from ..problem import BoundaryCondition

#: Relative finite-difference step for :func:`linearise` (central differences,
#: error ~ h² f''' and rounding ~ eps/h: h = eps^(1/3) ~ 6e-6 balances them,
#: giving ~1e-11 relative accuracy of the linearised row).
FD_STEP = 6e-6

#: The seed's triples for the kinematic rows, by variant dimension: Euler angles,
#: curvatures Omega, angular velocities omega, velocities v, positions r.
KINEMATIC_NAMES = {
    2: dict(angles=("phi",), curvatures=("Omega_eta",), omegas=("omega_eta",),
            velocities=("v_zeta", "v_xi"), positions=("x", "y")),
    3: dict(angles=("phi", "theta", "psi"), curvatures=("Omega_zeta", "Omega_xi", "Omega_eta"),
            omegas=("omega_zeta", "omega_xi", "omega_eta"), velocities=("v_zeta", "v_xi", "v_eta"),
            positions=("x", "y", "z")),
}


def variant_dimension(module) -> int:
    """3 for a 3-D variant (it has the state z), else 2."""
    return 3 if "z" in module.STATES else 2


def _scalar_params(module, params: Mapping) -> dict:
    """The variant's PARAM_DEFAULTS overridden by ``params`` (scalars at one end)."""
    return {**module.PARAM_DEFAULTS, **params}


@dataclasses.dataclass(frozen=True)
class LinearBC:
    """One linear homogeneous end condition k_a·w1(a) + k_b·w1(b) = λ (m_a·w1(a) + m_b·w1(b)).

    Attributes
    ----------
    k_a, k_b, m_a, m_b : ndarray, shape (N,)
        Coefficients on the end states w1(a) (s start) and w1(b) (s end), in the
        order of the variant's ``STATES``; units make each term of one row alike.
    label : str
        For messages ("x(a) = 0", "omega_eta(a) = lambda phi(a)").
    """

    k_a: np.ndarray
    k_b: np.ndarray
    m_a: np.ndarray
    m_b: np.ndarray
    label: str = ""


def _check_end(end: str) -> None:
    if end not in ("a", "b"):
        raise ValueError(f"end: expected 'a' or 'b', got {end!r}")


def combination(module, k_terms: Mapping[tuple[str, str], float],
                m_terms: Mapping[tuple[str, str], float] | None = None, label: str = "") -> LinearBC:
    """A row from {(end, state): coefficient} terms for its K part and its λ part.

    Example: ``combination(m, {("a", "omega_eta"): 1.0}, {("a", "phi"): 1.0})`` is
    ω1(a) = λ φ1(a).
    """
    n = len(module.STATES)
    vec = {key: np.zeros(n) for key in ("ka", "kb", "ma", "mb")}
    for part, terms in (("k", k_terms), ("m", m_terms or {})):
        for (end, state), value in terms.items():
            _check_end(end)
            if state not in module.STATES:
                raise KeyError(f"state {state!r} is not one of {module.STATES}")
            vec[part + end][module.STATE_INDEX[state]] += float(value)
    return LinearBC(vec["ka"], vec["kb"], vec["ma"], vec["mb"], label)


def zero(module, end: str, state: str) -> LinearBC:
    """The row w1_state(end) = 0."""
    return combination(module, {(end, state): 1.0}, label=f"{state}({end}) = 0")


def _at(w0_end, module) -> np.ndarray:
    w = np.asarray(w0_end, dtype=float).reshape(len(module.STATES), -1)[:, :1]
    return w


def rotation_matrix_rates(module, w0_end: np.ndarray, params: Mapping) -> np.ndarray:
    """E0: the body components of a small rotation, δϑ = E0·θ1, from Euler-angle perturbations θ1.

    ω = E(θ)·θ_t and Ω = E(θ)·θ_s share the matrix E (II.37–II.39, II.18–II.20);
    the generated rows II.48–II.50 are θ_s = E(θ)⁻¹·Ω, so E0 is the inverse of the
    generated ∂θ_s/∂Ω at the static state.  Rows in the order (ζ, ξ, η) of the
    curvatures; shape (1, 1) in 2-D (E0 = 1, II.133), (3, 3) in 3-D.
    """
    names = KINEMATIC_NAMES[variant_dimension(module)]
    row = module.STATE_INDEX
    jac = module.jac(0.0, _at(w0_end, module), _scalar_params(module, params))[..., 0]
    G = jac[np.ix_([row[a] for a in names["angles"]], [row[c] for c in names["curvatures"]])]
    return np.linalg.inv(G)


def kinematic_rows(module, end: str, w0_end: np.ndarray, params: Mapping) -> list[LinearBC]:
    """The kinematic rows of an end whose position is fixed: v1 = 0 and ω1 = λ E0·θ1.

    E0 from :func:`rotation_matrix_rates`; in 2-D ω1 = λ φ1 (II.133).

    Parameters
    ----------
    module : generated dynamic variant
    end : {"a", "b"}
    w0_end : array_like, shape (N,) or (N, 1)
        The static state at that end.
    params : mapping
        The variant's parameters there (scalars).

    Returns
    -------
    list of LinearBC
        dim + (1 or 3) rows: the velocities, then the angular velocities.
    """
    _check_end(end)
    names = KINEMATIC_NAMES[variant_dimension(module)]
    E0 = rotation_matrix_rates(module, w0_end, params)
    rows = [zero(module, end, v) for v in names["velocities"]]
    for i, om in enumerate(names["omegas"]):
        m_terms = {(end, a): E0[i, j] for j, a in enumerate(names["angles"]) if E0[i, j] != 0.0}
        rows.append(combination(module, {(end, om): 1.0}, m_terms,
                                label=f"{om}({end}) = lambda (E0 theta)({end})"))
    return rows


#: End kinds of :func:`support_rows` and what each prescribes (linearised).
SUPPORT_KINDS = {
    "pinned": "positions fixed, bending moments zero (Omega_xi, Omega_eta); 3-D: rotation about the "
              "tangent fixed ((E0 theta1)_zeta = 0 given w0_end, else psi1 = 0, the same at theta0 = 0)",
    "clamped": "positions and Euler angles fixed",
    "free": "effective tension, shear forces and moments zero: the end force follows the tangent "
            "(the exit of a discharging pipe, II.91)",
    "sliding": "transverse position x (and z) fixed, effective tension constant (a tensioner), "
               "bending moments zero, rotation about the tangent fixed (3-D): a vertical riser top",
}


def support_rows(module, end: str, kind: str, w0_end: np.ndarray | None = None,
                 params: Mapping | None = None, kinematic: bool = False) -> list[LinearBC]:
    """Rows for a standard end (:data:`SUPPORT_KINDS`), plus the kinematic rows if asked.

    With ``kinematic=True`` (for one end with fixed position, usually s = a) the
    rows of :func:`kinematic_rows` and s*1 = 0 are added; they need w0_end and params.

    Returns
    -------
    list of LinearBC
        N_end rows: 3 (2-D) or 6 (3-D), plus 4 (2-D) or 7 (3-D) kinematic ones.
    """
    dim = variant_dimension(module)
    names = KINEMATIC_NAMES[dim]
    bending = ("Omega_xi", "Omega_eta") if dim == 3 else ("Omega_eta",)
    twist = []
    if dim == 3 and kind in ("pinned", "sliding"):
        if w0_end is not None and params is not None:
            E0 = rotation_matrix_rates(module, w0_end, params)
            twist = [combination(module, {(end, a): E0[0, j] for j, a in enumerate(names["angles"])
                                          if E0[0, j] != 0.0}, label=f"(E0 theta)_zeta({end}) = 0")]
        else:
            twist = [zero(module, end, "psi")]
    if kind == "pinned":
        states = names["positions"] + bending
    elif kind == "clamped":
        states = names["positions"] + names["angles"]
    elif kind == "free":
        states = ("T", "Q_xi") + (("Q_eta", "Omega_zeta") if dim == 3 else ()) + bending
    elif kind == "sliding":
        states = ("x", "T") + (("z",) if dim == 3 else ()) + bending
    else:
        raise ValueError(f"kind {kind!r}: expected one of {tuple(SUPPORT_KINDS)}")
    rows = [zero(module, end, s) for s in states] + twist
    if kinematic:
        if kind not in ("pinned", "clamped"):
            raise ValueError("kinematic rows belong to an end with fixed position (pinned or clamped)")
        if w0_end is None or params is None:
            raise ValueError("kinematic rows need the static state w0_end and the params at the end")
        rows += kinematic_rows(module, end, w0_end, params) + [zero(module, end, "s_star")]
    return rows


def linearise(bc: BoundaryCondition, module, w0_a: np.ndarray, w0_b: np.ndarray,
              states: Sequence[str] | None = None, label: str | None = None) -> LinearBC:
    """The linearisation of a nonlinear static condition g(w_a, w_b) = 0 about (w0_a, w0_b).

    The condition holds at every instant, so its perturbation
    ∂g/∂w_a·w1(a) + ∂g/∂w_b·w1(b) = 0 is a row of the linear problem.  ``bc.jacobian``
    is used when given, else central finite differences (relative step
    :data:`FD_STEP`, on the scale max(|w0_i|, 1)).

    Parameters
    ----------
    bc : BoundaryCondition
        Its residual takes vectors in the order of ``states``.
    module : generated dynamic variant
    w0_a, w0_b : array_like, shape (N,)
        The static state (dynamic variant's order) at the two ends.
    states : sequence of str, optional
        The state names of bc's vectors (e.g. a static variant's ``STATES``);
        default ``module.STATES``.  Dynamic states not among them get coefficient 0.
    label : str, optional
        Default: bc.label + " (linearised)".
    """
    states = tuple(module.STATES if states is None else states)
    missing = [s for s in states if s not in module.STATES]
    if missing:
        raise KeyError(f"states {missing} of the condition are not states of {module.NAME}")
    idx = [module.STATE_INDEX[s] for s in states]
    wa = np.asarray(w0_a, dtype=float).ravel()[idx]
    wb = np.asarray(w0_b, dtype=float).ravel()[idx]
    if bc.jacobian is not None:
        ga, gb = (np.asarray(g, dtype=float) for g in bc.jacobian(wa, wb))
    else:
        ga, gb = np.zeros(len(idx)), np.zeros(len(idx))
        for i in range(len(idx)):
            for vec, grad in ((wa, ga), (wb, gb)):
                h = FD_STEP * max(abs(vec[i]), 1.0)
                up, dn = vec.copy(), vec.copy()
                up[i] += h
                dn[i] -= h
                if vec is wa:
                    grad[i] = (bc.residual(up, wb) - bc.residual(dn, wb)) / (2 * h)
                else:
                    grad[i] = (bc.residual(wa, up) - bc.residual(wa, dn)) / (2 * h)
    n = len(module.STATES)
    k_a, k_b = np.zeros(n), np.zeros(n)
    k_a[idx], k_b[idx] = ga, gb
    return LinearBC(k_a, k_b, np.zeros(n), np.zeros(n), label or f"{bc.label} (linearised)")


def static_to_dynamic(static_module, module, sol: Callable[[np.ndarray], np.ndarray]
                      ) -> Callable[[np.ndarray], np.ndarray]:
    """w0(s) in the dynamic variant's states from a static solution ``sol(s) -> (N0, M)``.

    The states are matched by name; the dynamic-only states (velocities, angular
    velocities) are zero, as in a static state (II.117).
    """
    missing = [name for name in static_module.STATES if name not in module.STATES]
    if missing:
        raise KeyError(f"static states {missing} are not states of {module.NAME}")
    idx = [(module.STATE_INDEX[name], i) for i, name in enumerate(static_module.STATES)]

    def w0(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        ws = np.asarray(sol(s), dtype=float)
        out = np.zeros((len(module.STATES), s.size))
        for j, i in idx:
            out[j] = ws[i]
        return out

    return w0
