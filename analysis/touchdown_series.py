"""The touchdown of a time-domain run at every output time: where it is and the curvature there
(and the curvature at the scene's fixed ``curvature_at`` points, read the same way).

The touchdown moves with the riser.  At each output time the state's collocation polynomial
u(s) (:meth:`solvers.dynamics.step.StepDiscretization.solution_at`: the states at the points
and their slopes w_s = f + A w_t, so the polynomial of the step itself) is searched for the
touchdown as the statics search theirs (:func:`analysis.quantities.touchdown_location`: the
root of y(s) - y_seabed beyond the last contact, on the polynomials, to 1e-12 of the length),
and the curvature is read there from the polynomial, not from the nearest output point:
|(Omega_xi, Omega_eta)| of u(s_td) for a riser with bending stiffness, |zeta_s| from the
polynomial's slope u'(s_td) for a cable (II.104, II.105).  Units SI.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from solvers.collocation.tableau import lagrange_basis

from .quantities import curvature, maximise, quantities, touchdown_location

#: The recording's channels of the touchdown (channels.csv): its arc length and its curvature.
TOUCHDOWN_S, TOUCHDOWN_CURVATURE = "touchdown_s_m", "touchdown_curvature_per_m"
#: Their netCDF variables (time series in timeseries.nc), by channel.
TOUCHDOWN_VARIABLES = {TOUCHDOWN_S: "touchdown_s", TOUCHDOWN_CURVATURE: "touchdown_curvature"}


def polynomial_slope(sol, piece: int, s: np.ndarray) -> np.ndarray:
    """u'(s) (N, M) of the collocation polynomial ``sol`` (a
    :class:`solvers.collocation.CollocationSolution`) on its segment ``piece`` at ``s`` (M,):
    sum_l L_l(tau) F_l on the interval holding s (the derivative of Y_1 + h sum_l int L_l F_l)."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    sl = sol.interval_slices[piece]
    i = np.clip(np.searchsorted(sol.left[sl], s, side="right") - 1, 0, sl.stop - sl.start - 1) + sl.start
    tau = (s - sol.left[i]) / sol.h[i]
    basis = lagrange_basis(sol.tableau.c, tau)                                   # (K, M)
    return np.einsum("lm,nml->nm", basis, sol.F[:, i, :])


def polynomial_at(disc) -> Callable[[float, np.ndarray, np.ndarray], object]:
    """(t, w, v) -> ``disc.solution_at(t, w, v)``, computed once per output: the touchdown and the
    curvature points read the same state's polynomial (its slopes cost a right-hand side)."""
    last: list = [None, None, None, None]      # t, w, v (held, so that `is` cannot meet a new array), sol

    def at(t: float, w: np.ndarray, v: np.ndarray):
        if not (last[0] == t and last[1] is w and last[2] is v):
            last[:] = [t, w, v, disc.solution_at(t, w, v)]
        return last[3]

    return at


def _curvature_on(sp, sol, piece: int, at: np.ndarray, cable: bool) -> np.ndarray:
    """The curvature (M,) of the collocation polynomial ``sol`` at ``at`` (M,) on its segment ``piece``:
    |(Omega_xi, Omega_eta)| of u(s) for a rod, |zeta_s| from the slope u'(s) for a cable."""
    u = np.asarray(sol.on_segment(piece, at), dtype=float)
    slopes = polynomial_slope(sol, piece, at) if cable else None
    return np.asarray(curvature(sp, u, at, piece, slopes=slopes), dtype=float)


def extreme_reader(setup, polynomial=None) -> Callable[[str, float, np.ndarray, np.ndarray, bool],
                                                      tuple[float, float]]:
    """(name, t, w (N, P), v (N, P), largest) -> (value, s (m)): the largest (``largest``) or least
    value of the quantity ``name`` (:func:`analysis.quantities.quantities`: ``T``, ``curvature``,
    ``bending_moment``) along the riser on the state's collocation polynomial, maximised as the
    statics' extremes are (:func:`analysis.quantities.maximise`), not at the points: a peak between
    two points (5.6 m apart on a 3-D catenary) was read 2.4e-4 low.  ``polynomial``: a shared
    :func:`polynomial_at`."""
    sp = setup.quantities_setup
    polynomial = polynomial or polynomial_at(setup.discretisation)
    cable = "Q_xi" not in setup.module.STATE_INDEX

    def read(name: str, t: float, w: np.ndarray, v: np.ndarray, largest: bool) -> tuple[float, float]:
        sol = polynomial(t, w, v)
        sign = 1.0 if largest else -1.0

        def on(piece: int):
            def signed(s):
                s = np.atleast_1d(np.asarray(s, dtype=float))
                u = np.asarray(sol.on_segment(piece, s), dtype=float)
                slopes = polynomial_slope(sol, piece, s) if cable else None
                return sign * np.asarray(quantities(sp, u, s, piece, slopes=slopes)[name], dtype=float)
            return signed

        value, s_at, _ = maximise(sol, on)
        return sign * value, s_at

    return read


def point_curvature_reader(setup, points, polynomial=None) -> Callable[[float, np.ndarray, np.ndarray],
                                                                         np.ndarray] | None:
    """(t, w (N, P), v (N, P)) -> the curvature (rad/m) at each of ``points`` (Q,) (m, on the riser),
    read on the state's collocation polynomial (as the touchdown's), not at the nearest point: the
    scene's ``dynamics.curvature_at`` channels.  None without points.

    A point at a segment join is read on the segment below it (the curvature is continuous there).
    ``polynomial``: a shared :func:`polynomial_at` (default one of its own).
    """
    points = np.asarray(points, dtype=float)
    if not points.size:
        return None
    sp = setup.quantities_setup
    polynomial = polynomial or polynomial_at(setup.discretisation)
    cable = "Q_xi" not in setup.module.STATE_INDEX
    segments = setup.problem.segments
    pieces = [next(k for k, seg in enumerate(segments) if s <= seg.s1 or k == len(segments) - 1) for s in points]

    def read(t: float, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        sol = polynomial(t, w, v)
        return np.array([_curvature_on(sp, sol, k, np.array([s]), cable)[0] for k, s in zip(pieces, points)])

    return read


def touchdown_reader(setup, polynomial=None) -> Callable[[float, np.ndarray, np.ndarray],
                                                        tuple[float, float] | None] | None:
    """(t, w (N, P), v (N, P)) -> (s_td (m), curvature there (rad/m)) or None when nothing touches
    down, for a :class:`analysis.simulation.DynamicSetup`; None when the scene has no elastic seabed.
    ``polynomial``: a shared :func:`polynomial_at` (default one of its own)."""
    sp = setup.quantities_setup
    env = sp.scene.environment
    if env.y_seabed is None or env.seabed_stiffness is None:
        return None
    polynomial = polynomial or polynomial_at(setup.discretisation)
    cable = "Q_xi" not in setup.module.STATE_INDEX

    def read(t: float, w: np.ndarray, v: np.ndarray) -> tuple[float, float] | None:
        sol = polynomial(t, w, v)
        where = touchdown_location(sp, sol)
        if where is None:
            return None
        piece, s_td = where
        return s_td, float(_curvature_on(sp, sol, piece, np.array([s_td]), cable)[0])

    return read


def touchdown_variables() -> dict[str, dict]:
    """The netCDF variables of the touchdown's time series (for
    :class:`analysis.timeseries_file.TimeSeriesFile`'s ``extra``)."""
    how = ("on the state's collocation polynomial at each output time (the root of y - y_seabed beyond the last "
           "contact), not at an output point; NaN while nothing touches down")
    return {TOUCHDOWN_VARIABLES[TOUCHDOWN_S]: {"dims": ("time",), "units": "m", "method": how,
                                               "long_name": "unstretched arc length of the touchdown"},
            TOUCHDOWN_VARIABLES[TOUCHDOWN_CURVATURE]: {"dims": ("time",), "units": "rad/m", "method": how,
                                                       "long_name": "curvature at the touchdown"}}
