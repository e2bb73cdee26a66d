"""Model variants: a set of features -> the first-order system for exactly that set.

The features (:class:`derivation.features.Features`) name what a model
contains; :func:`build_system` (in :mod:`derivation.first_order`) derives the
system w_s = f(s, w) + A(s) w_t (II.112) for them, with the terms the features
switch off removed symbolically, as a :class:`FirstOrderSystem`.
"""
from __future__ import annotations

import dataclasses
import hashlib

import sympy as sp

from .features import Features


@dataclasses.dataclass(frozen=True)
class FirstOrderSystem:
    """A derived first-order system w_s = f(s, w; p) + A(s; p) w_t (II.112).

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
        The coefficient of w_t (dynamic variants only); depends on parameters only.
    sources : tuple of str, length N
        For each row, the seed equation(s) it comes from, e.g. ``"II.103"``.
    jac_override : sympy.Matrix, shape (N, N), or None
        The Jacobian when it must be taken before parameters replace functions of
        the state (the current profile U_c(y) of the strip-theory loads, whose slope
        enters through the chain rule); ``None``: d rhs / d w.
    """

    name: str
    features: Features
    states: tuple
    params: tuple
    rhs: sp.Matrix
    A: sp.Matrix | None
    sources: tuple
    jac_override: sp.Matrix | None = None

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s_.name for s_ in self.states)

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(p_.name for p_ in self.params)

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
        return h.hexdigest()
