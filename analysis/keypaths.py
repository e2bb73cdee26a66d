"""Key paths: the one way to name a numeric value of a scene (``ends.top.force.y``, ``segments[0].EI``).

``riser solve --continue``, ``riser modes --vary`` and the continuation table
of a scene name the value they change by its key path; :func:`resolve_key_path`
checks a path against the format (:mod:`analysis.schema`) and the scene's own
tables and gives a :class:`KeyPath`, which reads the value from the parsed TOML
and writes a changed copy of it (the scene is then read again, so every value
passes the same validation as the file's own).
"""
from __future__ import annotations

import copy
import dataclasses
from typing import Any, Callable, Mapping, Sequence

from .messages import SceneError, Where, did_you_mean, is_number, show
from .schema import FREE, ROOT_KEYS, Key


#: Component names of the vector keys, by key name (the rest: x, y, z).
VECTOR_COMPONENTS = {"vessel_offset": ("x", "z"), "center": ("x", "y"), "force": ("x", "y", "z"),
                     "moment": ("x", "y", "z")}


#: Names of the two ends of a taper, and of the two members of a current-profile pair.
TAPER_ENDS = ("start", "end")


PAIR_MEMBERS = ("depth", "speed")


#: The one derived key: the largest speed of the current profile (the profile is scaled).
CURRENT_SPEED = "speed"


KEY_PATH_EXAMPLES = ("segments[0].EI", "ends.top.force.y", "ends.top.vessel_offset.x", "contents.flow_speed",
                     "environment.current.speed")


@dataclasses.dataclass(frozen=True)
class KeyPath:
    """One numeric value of a scene, named by its key path.

    Attributes
    ----------
    text : str
        Canonical form, as the loader's messages write it: ``segments[0].EI``,
        ``ends.top.force[1]``, ``environment.current.profile[2][1]``,
        ``environment.current.speed`` (the derived key).
    steps : tuple
        Dict keys (str) and list indices (int) from the root of the raw TOML to
        the value; for ``environment.current.speed`` the path of the profile.
    unit : str
        SI unit of the value (``deg`` for angles).
    kind : str
        ``"value"`` (a number), ``"element"`` (a list element: a taper end, a
        vector component, a profile entry), ``"scaled_profile"`` (the derived speed).
    default : float or None
        The value when the scene does not give the key.
    fill : tuple or None
        For an element: the whole list when the scene does not give it (a
        vector's default, zeros).
    """

    text: str
    steps: tuple
    unit: str
    kind: str
    default: float | None = None
    fill: tuple | None = None

    def value(self, raw: Mapping[str, Any]) -> float | None:
        """The value in ``raw`` (the default when the key is absent; None when there is none)."""
        node: Any = raw
        for step in self.steps:
            try:
                node = node[step]
            except (KeyError, IndexError, TypeError):
                node = None
                break
        if self.kind == "scaled_profile":
            return max((float(p[1]) for p in node), default=0.0) if isinstance(node, list) else None
        if node is None:
            return self.default
        return float(node) if is_number(node) else None

    def with_value(self, raw: Mapping[str, Any], value: float) -> dict:
        """A deep copy of ``raw`` with the value set (missing tables and vectors are created)."""
        out = copy.deepcopy(dict(raw))
        node: Any = out
        for i, step in enumerate(self.steps[:-1]):
            nxt = self.steps[i + 1]
            if isinstance(step, str) and step not in node:
                node[step] = list(self.fill or ()) if isinstance(nxt, int) else {}   # an absent vector
            if isinstance(node, dict) and is_number(node[step]) and isinstance(nxt, int):
                node[step] = [node[step], node[step]]         # a uniform taper becomes [v, v]
            node = node[step]
        last = self.steps[-1]
        if self.kind == "scaled_profile":
            pairs = node[last]
            peak = max(float(p[1]) for p in pairs)
            node[last] = [[p[0], (float(p[1]) * value / peak) if peak > 0 else value] for p in pairs]
        else:
            node[last] = float(value)
        return out



#: Values that only a time-domain run reads, by the first steps of their key path, and why: the statics
#: and the modes are about the still, mean-level sea (scenes/README.md, ``[environment.waves]``).
_RUN_ONLY = ((("environment", "waves"), "the sea state: the statics and modes use the mean water level"),
             (("vessel",), "the vessel's RAO motions"),
             (("dynamics",), "the time-domain run's settings and end motions"))
#: ... and the dynamic properties, which the modes read and the statics do not.
_DYNAMIC_ONLY = ((("segments", None, "C_a"), "the added mass"),
                 (("segments", None, "damping"), "the structural damping"),
                 (("environment", "seabed", "damping"), "the seabed's damping"))


def unread_by(path: KeyPath, analysis: str) -> str | None:
    """Why ``analysis`` (``"statics"`` -- a solve, a continuation -- or ``"modes"``) does not read the value
    at ``path``, or None when it does: following such a value changes nothing (every point the same),
    so ``riser solve --continue``, ``riser modes --vary`` and a sweep of that analysis refuse it."""
    def starts(prefix: tuple) -> bool:
        return len(path.steps) >= len(prefix) and all(p is None or p == s for p, s in zip(prefix, path.steps))

    tables = [(_RUN_ONLY, "riser simulate")] + ([(_DYNAMIC_ONLY, "riser simulate and riser modes")]
                                                if analysis == "statics" else [])
    for table, readers in tables:
        for prefix, what in table:
            if starts(prefix):
                return (f"{what}, read only by {readers}, not by the {analysis}: every point would be the same")
    return None


def _path_tokens(text: str, fail: Callable[[str], SceneError]) -> list[tuple[str, list[str]]]:
    """``a.b[0][1].c`` -> [("a", []), ("b", ["0", "1"]), ("c", [])]; brackets may hold names."""
    tokens: list[tuple[str, list[str]]] = []
    i, n = 0, len(text)
    while i < n:
        j = i
        while j < n and text[j] not in ".[":
            j += 1
        name, brackets = text[i:j].strip(), []
        while j < n and text[j] == "[":
            k = text.find("]", j)
            if k < 0:
                raise fail("an unclosed '['")
            brackets.append(text[j + 1:k].strip().strip('"'))
            j = k + 1
        if not name and not brackets:
            raise fail("an empty part")
        tokens.append((name, brackets))
        if j < n:
            if text[j] != ".":
                raise fail(f"unexpected {text[j]!r} after ']'")
            j += 1
            if j == n:
                raise fail("a trailing '.'")
        i = j
    if not tokens:
        raise fail("nothing")
    return tokens


def resolve_key_path(raw: Mapping[str, Any], text: str, label: str = "scene.toml",
                     origin: str = "--continue") -> KeyPath:
    """The :class:`KeyPath` of ``text`` in the scene ``raw`` (the parsed TOML), or a one-line SceneError.

    The key paths are those of the loader's messages and of ``scenes/README.md``:
    tables by their keys (``ends.top.force``), arrays of tables by index or by the
    segment's ``name`` (``segments[0]``, ``segments[riser]``, ``segments.riser``;
    with one segment ``segments.EI`` will do), list elements by index or by name
    (``force[1]`` = ``force.y``; ``vessel_offset.x``, ``.z``; a taper's
    ``EA[0]`` = ``EA.start``; ``profile[2][1]`` = ``profile[2].speed``), and the
    derived ``environment.current.speed`` (the profile's largest speed; setting it
    scales every speed of the profile).

    Parameters
    ----------
    raw : mapping
        The scene's TOML as parsed (:func:`parse_raw`).
    text : str
        The key path.
    label : str
        The file, for messages.
    origin : str
        Where the path came from (``--continue`` or ``continuation.parameter``).

    Raises
    ------
    SceneError
        ``<label>: <origin>: key path <text>: <what is wrong>; expected <what>``.
    """
    where = Where(label)
    shown = " ".join(str(text).split())

    def fail(problem: str, expected: str = "") -> SceneError:
        expected = expected or ("a numeric key of the scene format (scenes/README.md), e.g. "
                                + ", ".join(KEY_PATH_EXAMPLES))
        return where.error(origin, f"key path {shown!r}: {problem}; expected {expected}")

    if not isinstance(text, str) or not text.strip():
        raise fail("empty")
    tokens = _path_tokens(text.strip(), lambda problem: fail(problem))
    keys: Sequence[Key] = ROOT_KEYS
    node: Any = raw
    steps: list = []
    canon: list[str] = []
    queue = list(tokens)
    while queue:
        name, brackets = queue.pop(0)
        by_name = {k.name: k for k in keys}
        here = ".".join(canon) or "the scene"
        if name == CURRENT_SPEED and canon[-2:] == ["environment", "current"] and not brackets and not queue:
            profile = node.get("profile") if isinstance(node, dict) else None
            if not isinstance(profile, list) or not profile:
                raise fail("the scene has no current profile to scale", "a scene with [environment.current]")
            return KeyPath(".".join(canon + [CURRENT_SPEED]), tuple(steps + ["profile"]), "m/s", "scaled_profile")
        if name not in by_name:
            hint = did_you_mean(name, list(by_name))
            raise fail(f"unknown key {name!r} in {here}{hint}", "one of: " + ", ".join(by_name))
        key = by_name[name]
        canon.append(name)
        steps.append(name)
        node = node.get(name) if isinstance(node, dict) else None
        if key.kind == "table":
            if brackets:
                raise fail(f"{name} is a table, not a list")
            keys = key.keys
            continue
        if key.kind == "tables":
            items = node if isinstance(node, list) else []
            if not brackets and queue and queue[0][0] not in {k.name for k in key.keys}:
                brackets = [queue.pop(0)[0]]         # segments.riser: the segment named riser
            if not brackets:
                if len(items) != 1:
                    raise fail(f"{name} has {len(items)} tables; name one", f"{name}[i] (i from 0) or "
                               f"{name}[<name>]")
                brackets = ["0"]
            sel = brackets.pop(0)
            index = _select_table(items, sel, name)
            if index is None:
                names = [str(it.get("name", f"segment {i}")) for i, it in enumerate(items) if isinstance(it, dict)]
                raise fail(f"no {name} table {sel!r}", f"an index 0..{len(items) - 1} or a name: "
                           + ", ".join(repr(n) for n in names))
            canon[-1] = f"{name}[{index}]"
            steps.append(index)
            node = items[index]
            if brackets:
                raise fail(f"{name}[{index}] is a table, not a list")
            keys = key.keys
            continue
        # a leaf: the rest of the path (brackets, then at most one more token) picks an element
        rest = list(brackets) + [t[0] for t in queue]
        if any(t[1] for t in queue) or len(queue) > 1:
            raise fail(f"{'.'.join(canon)} is a value, not a table")
        queue.clear()
        return _leaf_path(key, node, rest, canon, steps, fail)
    raise fail(f"{'.'.join(canon)} is a table, not a value")


def _select_table(items: list, sel: str, name: str) -> int | None:
    """Index of the array-of-tables item ``sel`` (an integer or an item's ``name``)."""
    if sel.lstrip("-").isdigit():
        i = int(sel)
        return i if 0 <= i < len(items) else None
    for i, item in enumerate(items):
        if isinstance(item, dict) and (item.get("name") == sel or (name == "segments" and sel == f"segment {i}")):
            return i
    return None


def _leaf_path(key: Key, node: Any, rest: list[str], canon: list[str], steps: list, fail) -> KeyPath:
    """The KeyPath of a non-table key, ``rest`` the element selectors after it."""
    text = ".".join(canon)
    if key.kind in ("text", "choice", "bool", "integer"):
        kind = {"text": "a string", "choice": "a choice", "bool": "a flag", "integer": "an integer"}[key.kind]
        raise fail(f"{text} is {kind}, not a continuous number")
    if key.kind in ("number", "position"):
        if rest:
            raise fail(f"{text} is a number, not a list")
        if node == FREE:
            raise fail(f"{text} is \"free\"", "a fixed (numeric) position")
        default = key.default if is_number(key.default) else None
        return KeyPath(text, tuple(steps), key.unit, "value", default)
    if key.kind == "taper":
        if not rest:
            if isinstance(node, list):
                raise fail(f"{text} tapers from {show(node)}", f"{text}[0] (start) or {text}[1] (end)")
            return KeyPath(text, tuple(steps), key.unit, "value")
        if len(rest) != 1:
            raise fail(f"{text} has one level of elements")
        i = _member(rest[0], TAPER_ENDS, 2)
        if i is None:
            raise fail(f"no element {rest[0]!r} of the taper {text}", f"{text}[0], {text}[1], .start or .end")
        start = float(node) if is_number(node) else None
        return KeyPath(f"{text}[{i}]", tuple(steps + [i]), key.unit, "element", start)
    if key.kind in ("vector2", "vector3"):
        names = VECTOR_COMPONENTS.get(key.name, ("x", "y", "z")[: 2 if key.kind == "vector2" else 3])
        if len(rest) != 1:
            raise fail(f"{text} is a vector", "one component: " + ", ".join(f"{text}.{c}" for c in names))
        i = _member(rest[0], names, len(names))
        if i is None:
            raise fail(f"no component {rest[0]!r} of {text}", ", ".join(f"{text}.{c}" for c in names))
        fill = tuple(float(v) for v in key.default) if isinstance(key.default, tuple) else (0.0,) * len(names)
        return KeyPath(f"{text}[{i}]", tuple(steps + [i]), key.unit, "element", fill[i], fill)
    if key.kind == "pairs":
        n_pairs = len(node) if isinstance(node, list) else 0
        if len(rest) != 2:
            raise fail(f"{text} is a list of [depth, speed] pairs", f"{text}[i][0] (depth, m) or {text}[i][1] "
                                                                      f"(speed, m/s), or {text}[i].speed")
        i = _member(rest[0], (), n_pairs)
        j = _member(rest[1], PAIR_MEMBERS, 2)
        if i is None or j is None:
            raise fail(f"no entry {rest[0]!r}, {rest[1]!r} of {text} ({n_pairs} pairs)",
                       f"{text}[i][j] with i in 0..{n_pairs - 1}, j in 0, 1")
        return KeyPath(f"{text}[{i}][{j}]", tuple(steps + [i, j]), "m" if j == 0 else "m/s", "element")
    raise fail(f"{text} is not a number")  # pragma: no cover (every kind is handled above)


def _member(sel: str, names: Sequence[str], size: int) -> int | None:
    if sel in names:
        return list(names).index(sel)
    if sel.isdigit() and int(sel) < size:
        return int(sel)
    return None
