"""One-line messages about a scene file: the error type, where it points, how values are shown.

Every problem with a scene is a :class:`SceneError` whose message is one line
naming the file, the key path and what was expected, e.g.::

    scene.toml: segments[1].EA: expected a positive number (N), got -3.0

:class:`Where` makes them (the file label is its only state); :func:`show`
renders a TOML value short enough for one line, :func:`did_you_mean` suggests
the closest allowed word, :func:`read_scene_data` reads a data file a scene names.
"""
from __future__ import annotations

import dataclasses
import difflib
from pathlib import Path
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
    elif hasattr(value, "isoformat"):     # a TOML date or time, as the file wrote it
        text = value.isoformat()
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


def read_scene_data(file: str | Path, what: str, key: str, where: Where) -> str:
    """The text of a data file the scene key ``key`` names (``what``: "RAO table", "time series"), as
    UTF-8; a leading byte-order mark is dropped (a spreadsheet's "CSV UTF-8" export starts with one, and
    it would otherwise be the first header's first character, invisible in the message about it).

    Raises
    ------
    SceneError
        One line naming ``key``: the file cannot be read, or is not UTF-8 (the first bad byte and
        its offset, so that a degree sign saved in another encoding is found).
    """
    try:
        return Path(file).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise where.error(key, f"the {what} {show(str(file))} is not UTF-8 text (byte "
                               f"0x{exc.object[exc.start]:02x} at offset {exc.start}); save it as UTF-8") from None
    except OSError as exc:
        raise where.error(key, f"cannot read the {what} {show(str(file))}: {exc.strerror or exc}") from None
