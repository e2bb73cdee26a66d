"""What a generated variant module gives at the points, for stage 3 (:mod:`.discretisation`).

Segment parameters at points s (M,) (:func:`segment_values`: scalars stay
scalars, arrays are (M,)) and joined over several segments
(:func:`concatenate_params`); the mapping type of parameter overrides
(:data:`ParamOverrides`); the structural pattern (N, N) of a module's
d f / d w (:func:`jacobian_pattern`).
"""
from __future__ import annotations

import functools
from typing import Mapping, Sequence

import numpy as np

#: name -> float (that value on every segment) or one entry per segment (float,
#: or None to keep the segment's own values): see :class:`.discretisation.Discretization`.
ParamOverrides = Mapping[str, "float | Sequence[float | None] | np.ndarray"]


@functools.lru_cache(maxsize=64)
def _cached_pattern(module_name: str, derivation_hash: str, module) -> np.ndarray:
    """The read-only pattern (N, N) of a module, computed once per (name, derivation hash, module)."""
    pattern = _generic_jacobian_pattern(module)
    pattern.setflags(write=False)
    return pattern


def jacobian_pattern(module) -> np.ndarray:
    """The structural pattern (N, N) bool of a module's d f / d w, probed once per module (a copy)."""
    return _cached_pattern(module.NAME, getattr(module, "DERIVATION_HASH", ""), module).copy()


def _generic_jacobian_pattern(module) -> np.ndarray:
    """Structural non-zeros of d f / d w, shape (N, N) bool, from two generic points.

    The generated ``jac`` assigns exactly its structurally non-zero entries; at
    generic states and parameters (none zero, no two equal) no such entry
    vanishes by accident.  The diagonal is always included (identity blocks).
    """
    n = module.N
    w = np.stack([0.37 + 0.113 * np.arange(n), 0.61 - 0.071 * np.arange(n)], axis=1)
    p = {name: np.array([1.7 + 0.131 * i, 2.3 + 0.057 * i]) for i, name in enumerate(module.PARAMS)}
    with np.errstate(all="ignore"):
        J = module.jac(np.array([0.29, 0.83]), w, p)
    return (J != 0).any(axis=2) | np.eye(n, dtype=bool)


def segment_values(seg, s: np.ndarray, names: Sequence[str],
                   defaults: Mapping[str, float]) -> dict[str, np.ndarray | float]:
    """Segment parameters at ``s`` (M,): scalars stay scalars, arrays are (M,).

    A parameter the segment does not give takes the module's PARAM_DEFAULTS value.
    """
    raw = seg.evaluate(s)
    out = {}
    for name in names:
        if name not in raw and name not in defaults:
            raise KeyError(f"segment {seg.name!r}: no value for parameter {name!r} (and no default)")
        v = raw[name] if name in raw else defaults[name]
        if np.ndim(v) == 0:
            out[name] = float(v)
        else:
            arr = np.asarray(v, dtype=float)
            if arr.shape != s.shape:
                arr = np.broadcast_to(arr, s.shape)
            out[name] = arr
    return out


def concatenate_params(parts: Sequence[dict], sizes: Sequence[int], names) -> dict:
    """One parameter mapping for points from several segments: scalars when all agree."""
    out = {}
    for name in names:
        values = [p[name] for p in parts]
        if all(np.ndim(v) == 0 for v in values) and len(set(values)) == 1:
            out[name] = values[0]
        else:
            out[name] = np.concatenate([np.broadcast_to(np.asarray(v, dtype=float), (n,))
                                        for v, n in zip(values, sizes)])
    return out
