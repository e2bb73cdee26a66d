"""One-line messages about a scene file: the error type, where it points, how values are shown.

Every problem with a scene is a :class:`SceneError` whose message is one line
naming the file, the key path and what was expected, e.g.::

    scene.toml: segments[1].EA: expected a positive number (N), got -3.0

:class:`Where` makes them (the file label is its only state); :func:`show`
renders a TOML value short enough for one line, :func:`did_you_mean` suggests
the closest allowed word.
"""
from __future__ import annotations

import dataclasses
import difflib
from typing import Any, Sequence


#: Widest value shown in a message (the rest is cut, so the message stays one line).
SHOW_WIDTH = 40


class SceneError(ValueError):
    """A scene file that cannot be used; the message is one line (file: key: what is wrong)."""


@dataclasses.dataclass(frozen=True)
class Where:
    """The file label used in every message."""

    label: str

    def error(self, path: str, text: str) -> SceneError:
        return SceneError(f"{self.label}: {path}: {text}" if path else f"{self.label}: {text}")


def show(value: Any) -> str:
    """A short one-line rendering of a TOML value for messages."""
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, str):
        text = '"' + value.replace("\n", "\\n") + '"'
    elif isinstance(value, bool):
        text = "true" if value else "false"
    else:
        text = " ".join(repr(value).split())
    return text if len(text) <= SHOW_WIDTH else text[: SHOW_WIDTH - 1] + "\u2026"


def is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def did_you_mean(word: Any, options: Sequence[str]) -> str:
    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f'; did you mean "{close[0]}"?' if close else ""
