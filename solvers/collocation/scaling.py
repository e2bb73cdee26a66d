"""Stage 2 of :mod:`solvers.collocation`: the yardsticks of every tolerance.

Input: states w (N, M) at M points, their SI units (N,) and the riser length.
Output: per-state scales (N,) (:func:`state_scales`, floored by
:func:`absolute_floors`), against which residuals, Newton steps and error
estimates are measured; and :func:`euler_singularity`: for states (N, M) at
points s (M,), a message when theta reaches +-pi/2 (where the 3-D Euler angles
are singular), else None.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

#: |cos theta| below this is treated as the Euler-angle singularity of II.48 and
#: II.50 (1/cos theta): at 1e-8 the rates phi_s, psi_s are amplified by 1e8 and a
#: double-precision solution carries no correct digit of them.
EULER_COS_THRESHOLD = 1e-8

#: A state is measured against at least this fraction of the largest state with
#: the same SI unit (z against x and y, theta against phi): a state that is zero
#: by symmetry then does not demand accuracy relative to its own round-off.
SAME_UNIT_FLOOR = 1e-6
#: Last-resort floor of a state scale (SI units) when a whole unit group is zero.
ABSOLUTE_SCALE_FLOOR = 1e-12


def state_scales(w: np.ndarray, units: Sequence[str] | None = None, length: float | None = None) -> np.ndarray:
    """Typical magnitude of each state, the yardstick of every relative tolerance.

    Parameters
    ----------
    w : ndarray, shape (N, M)
        States at the points.
    units : sequence of str, length N, optional
        SI unit of each state (``module.STATE_UNITS``); states with the same unit
        floor each other at :data:`SAME_UNIT_FLOOR` times the largest.
    length : float, optional
        Riser length (m); with ``units``, the last-resort floors of
        :func:`absolute_floors` (else ABSOLUTE_SCALE_FLOOR for every state).

    Returns
    -------
    ndarray, shape (N,)
        max_s |w_n|, floored; every entry > 0.
    """
    magnitude = np.max(np.abs(w), axis=1) if w.shape[1] else np.zeros(w.shape[0])
    magnitude = np.where(np.isfinite(magnitude), magnitude, 0.0)
    scale = magnitude.copy()
    if units is not None:
        units = list(units)
        unit_array = np.asarray(units, dtype=object)
        for unit in set(units):
            group = unit_array == unit
            scale[group] = np.maximum(scale[group], SAME_UNIT_FLOOR * magnitude[group].max())
        if length is not None:
            return np.maximum(scale, absolute_floors(units, length))
    return np.maximum(scale, ABSOLUTE_SCALE_FLOOR)


def absolute_floors(units: Sequence[str], length: float) -> np.ndarray:
    """Last-resort scale of every state (N,), for a whole unit group that is zero.

    Curvatures (``rad/m``) are floored at SAME_UNIT_FLOOR rad per riser length:
    on an exactly straight riser (a hanging riser, a rod under tension) every
    curvature is zero and, measured against ABSOLUTE_SCALE_FLOOR = 1e-12 rad/m,
    its round-off (~1e-19 rad/m) reads as a relative error ~1e-7 that no mesh
    removes (the adaptation then refines until the mesh limit).  A curvature of
    1e-6 rad over the whole length is below anything a riser's statics can
    resolve, and far below the 1/L at which the Euler-angle detection (EULER_SINGULARITY)
    changed behaviour.  Angles (``rad``) are floored at SAME_UNIT_FLOOR rad for the
    same reason: on an exactly horizontal straight guess (a pinned span) every angle
    is zero, and a phi column scaled by 1e-12 made the scaled Jacobian singular at the
    first Newton iteration; 1e-6 rad is far below any angle the statics resolve, and
    a group with any angle above it keeps its own magnitude.  Other units keep
    ABSOLUTE_SCALE_FLOOR.

    Parameters
    ----------
    units : sequence of str, length N
    length : float
        Riser length (m).

    Returns
    -------
    ndarray, shape (N,)
    """
    floor = {"rad/m": SAME_UNIT_FLOOR / length, "rad": SAME_UNIT_FLOOR}
    return np.array([floor.get(unit, ABSOLUTE_SCALE_FLOOR) for unit in units])


# --------------------------------------------------------------------------- #
# Euler-angle singularity                                                     #
# --------------------------------------------------------------------------- #
#: What a user can do about either message of :func:`euler_singularity`: the
#: singularity is one of the angles, not of the riser, so turning the axes moves it.
EULER_HINT = "turn the inertial x-z axes so that no part of the riser points along z"


def euler_singularity(states: Sequence[str], s: np.ndarray, w: np.ndarray,
                      segment_of_point: np.ndarray | None = None) -> str | None:
    """A message if theta reaches +-pi/2 (II.48, II.50 divide by cos theta), else None.

    Parameters
    ----------
    states : sequence of str, length N
        State names; nothing to check without ``"theta"`` (planar variants).
    s : ndarray, shape (M,)
        Points, increasing within each segment.
    w : ndarray, shape (N, M)
        States at the points.
    segment_of_point : ndarray of int, shape (M,), optional
        Segment index of every point; a sign change of cos theta between two
        consecutive points of a segment means theta crossed +-pi/2 between them.

    Returns
    -------
    str or None
    """
    if "theta" not in states:
        return None
    theta = w[list(states).index("theta")]
    cos = np.cos(theta)
    if not np.all(np.isfinite(cos)):
        return None  # a non-finite iterate is a Newton failure, reported as such
    k = int(np.argmin(np.abs(cos)))
    if abs(cos[k]) < EULER_COS_THRESHOLD:
        return (f"Euler-angle singularity: |cos theta| = {abs(cos[k]):.2e} < {EULER_COS_THRESHOLD:g} at "
                f"s = {s[k]:.6g} m (theta = {theta[k]:.12g} rad): the riser tangent is along the z axis "
                f"(z_s = -(1+e) sin theta, II.27), where the angles (phi, theta, psi) of II.14 are singular "
                f"(1/cos theta in II.48, II.50); {EULER_HINT}")
    same = np.ones(len(s) - 1, dtype=bool) if segment_of_point is None else \
        segment_of_point[1:] == segment_of_point[:-1]
    crossing = np.flatnonzero(same & (np.sign(cos[1:]) != np.sign(cos[:-1])))
    if crossing.size:
        i = int(crossing[0])
        return (f"Euler-angle singularity: theta crosses +-pi/2 between s = {s[i]:.6g} m and "
                f"s = {s[i + 1]:.6g} m (theta = {theta[i]:.6g}, {theta[i + 1]:.6g} rad); the angles of "
                f"II.14 are singular there (II.48, II.50); {EULER_HINT}")
    return None
