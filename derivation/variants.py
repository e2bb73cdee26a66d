"""Model variants: a set of features -> the first-order system for exactly that set.

The features (:class:`derivation.features.Features`) name what a model
contains; :func:`build_system` (in :mod:`derivation.first_order`) derives the
system w_s = f(s, w) + A(s) w_t (II.112) for them (A(s, w) for the dynamic
cable), with the terms the features switch off removed symbolically, as a
:class:`FirstOrderSystem`.
"""
from __future__ import annotations

import dataclasses
import hashlib

import sympy as sp

from .features import Features


def rate_symbol(state: sp.Symbol) -> sp.Symbol:
    """The plain symbol ``<state>_t`` standing for the time derivative of a state.

    It is the entry of u in ``A_jac(s, w, u, p)`` of the generated modules (u = w_t).
    """
    return sp.Symbol(f"{state.name}_t", real=True)


@dataclasses.dataclass(frozen=True)
class FirstOrderSystem:
    """A derived first-order system w_s = f(s, w; p) + A(s; p) w_t (II.112).

    For the dynamic cable A depends on the state too, A(s, w; p), and
    ``A_jac`` holds d(A(w) u)/dw.

    Attributes
    ----------
    name : str
        Variant name (a preset name or ``"variant_<key>"``).
    features : Features
        The (normalised) feature set it was derived for.
    states : tuple of sympy.Symbol, length N
        The unknowns in the seed's order (II.115, II.117, II.120).
    params : tuple of sympy.Symbol
        Every parameter symbol the system uses, sorted by name.
    rhs : sympy.Matrix, shape (N, 1)
        f(s, w; p): the s-derivative of each state when w_t = 0.
    A : sympy.Matrix, shape (N, N), or None
        The coefficient of w_t (dynamic variants only); depends on parameters only
        for the rod, on the state too for the cable (:attr:`a_depends_on_state`).
    sources : tuple of str, length N
        For each row, the seed equation(s) it comes from, e.g. ``"II.103"``.
    jac_override : sympy.Matrix, shape (N, N), or None
        The Jacobian when it must be taken before parameters replace functions of
        the state (the current profile U_c(y) of the strip-theory loads, whose slope
        enters through the chain rule); ``None``: d rhs / d w.
    A_jac : sympy.Matrix, shape (N, N), or None
        Where A depends on the state: entry (i, j) is d(sum_l A_il(w) u_l)/d w_j,
        with u_l the :func:`rate_symbol` of state l (taken, like ``jac_override``,
        before parameters replace functions of the state); ``None`` otherwise.
    """

    name: str
    features: Features
    states: tuple
    params: tuple
    rhs: sp.Matrix
    A: sp.Matrix | None
    sources: tuple
    jac_override: sp.Matrix | None = None
    A_jac: sp.Matrix | None = None

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s_.name for s_ in self.states)

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(p_.name for p_ in self.params)

    @property
    def rates(self) -> tuple:
        """The symbols u = w_t of ``A_jac``, one per state (:func:`rate_symbol`)."""
        return tuple(rate_symbol(x) for x in self.states)

    @property
    def a_depends_on_state(self) -> bool:
        """Whether A depends on the state (the dynamic cable), not on s and p only (II.112)."""
        return self.A is not None and bool(self.A.free_symbols & set(self.states))

    def jacobian(self) -> sp.Matrix:
        """d f / d w, shape (N, N)."""
        if self.jac_override is not None:
            return self.jac_override
        return self.rhs.jacobian(sp.Matrix(self.states))

    def signature(self) -> str:
        """Hash of the symbolic system: changes exactly when states, params, f or A change."""
        h = hashlib.sha256()
        h.update(repr(self.state_names).encode())
        h.update(repr(self.param_names).encode())
        h.update(sp.srepr(self.rhs).encode())
        h.update(sp.srepr(self.A).encode() if self.A is not None else b"None")
        if self.jac_override is not None:
            h.update(sp.srepr(self.jac_override).encode())
        if self.A_jac is not None:
            h.update(b"A_jac")
            h.update(sp.srepr(self.A_jac).encode())
        return h.hexdigest()
