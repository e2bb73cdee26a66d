"""Values along the riser: the fine grid of s, the segment of each point, segment functions along s, integrals.

Small pure functions of a scene and points s (m, arrays (M,)) shared by the
initial guess, the profiles and the refresh of shape-dependent loads.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .scene import Scene, SegmentSpec


#: Points of the fine grid on which the guess is built (per riser), enough to
#: resolve a touchdown region of a 2 km riser to ~1 m.
GUESS_POINTS = 2001


def guess_grid(scene: Scene, points: int = GUESS_POINTS) -> np.ndarray:
    """Fine grid of s on [0, L] containing every segment join (m)."""
    L = scene.length
    joins = [seg.s1 for seg in scene.segments[:-1]]
    return np.unique(np.concatenate([np.linspace(0.0, L, points), joins]))


def segment_index(scene: Scene, s: np.ndarray) -> np.ndarray:
    """Index of the segment of each s (the left one at a join)."""
    ends = np.array([seg.s1 for seg in scene.segments])
    return np.minimum(np.searchsorted(ends, s, side="left"), len(scene.segments) - 1)


def along(scene: Scene, s: np.ndarray, fn: Callable[[SegmentSpec, np.ndarray], np.ndarray]) -> np.ndarray:
    """fn(segment, fraction) evaluated segment by segment at the points s."""
    out = np.empty_like(s, dtype=float)
    k = segment_index(scene, s)
    for i, seg in enumerate(scene.segments):
        mask = k == i
        if mask.any():
            out[mask] = fn(seg, (s[mask] - seg.s0) / seg.length)
    return out


def cumulative(values: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Cumulative trapezoidal integral from s[0], same shape as s."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (values[1:] + values[:-1]) * np.diff(s))])
