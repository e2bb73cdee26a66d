"""The system F(U, lam) = 0 followed by :mod:`solvers.continuation`, and the metric of its steps.

Input: callables F(U (n,), lam) -> (n,) and dF/dU (U, lam) -> sparse (n, n)
(:class:`System`), or a collocation ``Discretization`` with a parameter name
(:func:`param_system`) or a :class:`ParameterCell` read by its boundary
conditions (:func:`cell_system`).  Output: the System; and a :class:`Metric`,
diagonal weights (n + 1,) on X = (U, lam) made from the scales (n,) of U and
the size of lam, in which steps, tangents and Newton steps are measured.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, Mapping

import numpy as np
import scipy.sparse as sps


@dataclasses.dataclass
class System:
    """F(U, lam) with its derivatives.

    Attributes
    ----------
    residual : callable (U (n,), lam) -> (n,)
    jacobian : callable (U (n,), lam) -> sparse (n, n)
        dF/dU.
    d_lambda : callable (U (n,), lam) -> (n,), optional
        dF/dlam; central differences in lam when None (exact up to rounding when F
        is linear in lam, as for a boundary-condition value).
    observables : callable (U (n,), lam) -> mapping str -> float, optional
        A few scalars recorded at every point of the branch.
    """

    residual: Callable[[np.ndarray, float], np.ndarray]
    jacobian: Callable[[np.ndarray, float], sps.spmatrix]
    d_lambda: Callable[[np.ndarray, float], np.ndarray] | None = None
    observables: Callable[[np.ndarray, float], Mapping[str, float]] | None = None

    def f_lambda(self, U: np.ndarray, lam: float) -> np.ndarray:
        """dF/dlam, shape (n,)."""
        if self.d_lambda is not None:
            return np.asarray(self.d_lambda(U, lam), dtype=float)
        h = 1e-6 * max(1.0, abs(lam))
        return (np.asarray(self.residual(U, lam + h)) - np.asarray(self.residual(U, lam - h))) / (2 * h)

    def observe(self, U: np.ndarray, lam: float) -> dict[str, float]:
        return {} if self.observables is None else {k: float(v) for k, v in self.observables(U, lam).items()}


class ParameterCell:
    """A mutable scalar that boundary conditions can read: the continuation
    parameter when it is a boundary-condition value (an end load, say).

    Build the condition's residual as ``lambda wa, wb: wb[i] - cell.value`` and pass
    the cell to :func:`cell_system`, which sets ``cell.value = lam`` before every
    evaluation.
    """

    def __init__(self, value: float = 0.0):
        self.value = float(value)

    def __repr__(self):
        return f"ParameterCell({self.value!r})"


def param_system(disc, name: str, observables=None, fixed: Mapping[str, float] | None = None) -> System:
    """Continuation in the variant parameter ``name`` of a collocation ``Discretization``.

    Parameters
    ----------
    disc : solvers.collocation.Discretization
        Exposes ``residual(U, param_overrides)``, ``jacobian(U, param_overrides)``,
        ``d_residual_d_param(U, name, param_overrides)``.
    name : str
        One of the variant's PARAMS; its value on every segment is replaced by lam.
    observables : callable (U, lam) -> mapping, optional
    fixed : mapping, optional
        Further overrides held fixed during the run.
    """
    fixed = dict(fixed or {})

    def over(lam):
        return {**fixed, name: float(lam)}

    def d_lam(U, lam):
        return np.asarray(disc.d_residual_d_param(U, name, param_overrides=over(lam)), dtype=float)

    return System(residual=lambda U, lam: disc.residual(U, param_overrides=over(lam)),
                  jacobian=lambda U, lam: disc.jacobian(U, param_overrides=over(lam)),
                  d_lambda=d_lam, observables=observables)


def cell_system(disc, cell: ParameterCell, observables=None,
                param_overrides: Mapping[str, float] | None = None) -> System:
    """Continuation in a boundary-condition value held by ``cell`` (see :class:`ParameterCell`).

    dF/dlam is by central differences (only the boundary rows depend on lam).  The
    cell is set before every evaluation, so after a run it holds the last value
    evaluated, not necessarily the last point's lam.
    """
    po = dict(param_overrides) if param_overrides else None

    def res(U, lam):
        cell.value = float(lam)
        return disc.residual(U, param_overrides=po)

    def jac(U, lam):
        cell.value = float(lam)
        return disc.jacobian(U, param_overrides=po)

    return System(residual=res, jacobian=jac, observables=observables)


@dataclasses.dataclass(frozen=True)
class Metric:
    """<a, b>_W = mean(a_U b_U / scale^2) + a_lam b_lam / lam_scale^2 on X = (U, lam).

    Attributes
    ----------
    w : ndarray, shape (n + 1,)
        The diagonal weights.
    """

    w: np.ndarray

    @classmethod
    def make(cls, n: int, scale=None, lam_scale: float = 1.0) -> "Metric":
        scale = np.ones(n) if scale is None else np.broadcast_to(np.asarray(scale, dtype=float), (n,))
        return cls(np.concatenate([1.0 / (n * scale ** 2), [1.0 / lam_scale ** 2]]))

    def dot(self, a: np.ndarray, b: np.ndarray) -> float:
        return float(np.sum(self.w * a * b))

    def norm(self, a: np.ndarray) -> float:
        return math.sqrt(self.dot(a, a))

    def unit(self, a: np.ndarray) -> np.ndarray:
        return a / self.norm(a)

    def max_step(self, a: np.ndarray) -> float:
        """max_i |a_i| in scaled variables (the Newton convergence measure)."""
        n = a.size - 1
        return float(np.max(np.abs(a) * np.sqrt(self.w * np.concatenate([np.full(n, n), [1.0]]))))
