"""What a continuation follows: the scene's ``[continuation]`` table and the command line's values.

:func:`request_for` merges them into a :class:`Request` (or says that no
continuation is asked for); :mod:`analysis.continuation` follows it.  A module
of its own so that ``riser solve`` on a scene without a continuation decides
that without importing the continuation machinery (:mod:`solvers.continuation`).
"""
from __future__ import annotations

import dataclasses
from typing import Mapping

from .keypaths import resolve_key_path
from .messages import SceneError
from .scene import Scene
from .schema import MONITOR_OUTPUTS


@dataclasses.dataclass(frozen=True)
class Request:
    """What to follow: ``parameter`` (a key path) from ``start`` (None: the scene's value) to ``to``.

    ``parameter`` is kept as written (``ends.top.force.y``, not the canonical
    ``ends.top.force[1]``): the outputs echo it (:func:`given_name`).
    """

    parameter: str
    to: float
    start: float | None = None
    steps: int = 20
    method: str = "arclength"
    monitor: str = "top_T_N"
    switch_branch: bool = False


def request_for(scene: Scene, parameter: str | None = None, to: float | None = None, start: float | None = None,
                steps: int | None = None, method: str | None = None, monitor: str | None = None,
                switch_branch: bool | None = None) -> Request | None:
    """The scene's ``[continuation]`` table with the command line's values on top (None: not given).

    Returns None when neither asks for a continuation.

    Raises
    ------
    SceneError
        ``--to`` missing, a monitor that is not an output, switching with the natural method.
    """
    spec = scene.continuation
    if parameter is None and spec is None:
        given = [f for f, v in (("--to", to), ("--from", start), ("--steps", steps), ("--method", method),
                                ("--monitor", monitor)) if v is not None]
        if switch_branch:
            given.append("--switch-branch")
        if given:
            raise SceneError(f"{scene.path}: {given[0]}: only with --continue KEY (or a [continuation] table); "
                             f"expected --continue KEY --to VALUE")
        return None
    table_key = _table_parameter(scene) if spec is not None else None
    base = Request(parameter or table_key, spec.to, spec.start, spec.steps, spec.method, spec.monitor,
                   spec.switch_branch) \
        if spec is not None and (parameter is None or _same_key(scene, parameter, table_key)) else None
    if base is None:
        if to is None:
            raise SceneError(f"{scene.path}: --to: missing; expected --continue {parameter} --to VALUE")
        base = Request(parameter, to)
    out = dataclasses.replace(base, **{k: v for k, v in (("to", to), ("start", start), ("steps", steps),
                                                         ("method", method), ("monitor", monitor),
                                                         ("switch_branch", switch_branch)) if v is not None})
    if out.monitor not in MONITOR_OUTPUTS:
        raise SceneError(f"{scene.path}: --monitor: {out.monitor!r}; expected one of {', '.join(MONITOR_OUTPUTS)}")
    if out.method not in ("arclength", "natural"):
        raise SceneError(f"{scene.path}: --method: {out.method!r}; expected arclength or natural")
    if out.switch_branch and out.method != "arclength":
        raise SceneError(f"{scene.path}: --switch-branch: needs --method arclength")
    if not (isinstance(out.steps, int) and out.steps > 0):
        raise SceneError(f"{scene.path}: --steps: expected a positive integer, got {out.steps!r}")
    return out


def given_name(text: str) -> str:
    """A key path as the user wrote it, blanks collapsed (as the key-path messages show it).

    Outputs echo this spelling, not the canonical :attr:`KeyPath.text`: a user who wrote
    ``ends.top.vessel_offset.z`` reads ``ends.top.vessel_offset[1]`` as the y offset.
    """
    return " ".join(str(text).split())


def _table_parameter(scene: Scene) -> str:
    """The ``[continuation]`` table's parameter as written in the file (the reader keeps the canonical form)."""
    table = scene.raw.get("continuation") if isinstance(scene.raw, Mapping) else None
    written = table.get("parameter") if isinstance(table, Mapping) else None
    return written if isinstance(written, str) else scene.continuation.parameter


def _same_key(scene: Scene, a: str, b: str) -> bool:
    """``a`` and ``b`` name the same value of the scene (``force.y`` and ``force[1]`` do)."""
    if given_name(a) == given_name(b):
        return True
    try:
        return resolve_key_path(scene.raw, a, scene.path).text == resolve_key_path(scene.raw, b, scene.path).text
    except SceneError:
        return False        # a bad key: prepare_continuation reports it, in the usual words
