"""JSON: the one encoder of the project, with one rule for numbers that are not finite.

Everything the project writes as JSON -- ``riser solve --json`` and
``summary.json``, ``riser modes``' ``modes.json``, the continuation's
``continuation.json``, the verification records -- goes through
:func:`to_json`, so that it is strict JSON (RFC 8259) that any reader
accepts:

* NaN, +inf and -inf become ``null`` (a number the computation could not
  give, or an unbounded one such as the period of a real eigenvalue);
* NumPy scalars and arrays become numbers and lists, tuples and sets lists
  (sets sorted), enumerations their values, paths their text.

Reading back, ``null`` stands where a non-finite number was written
(:func:`number` turns it into NaN where a float is expected).
"""
from __future__ import annotations

import enum
import json
import math
from pathlib import PurePath
from typing import Any


def json_ready(obj: Any) -> Any:
    """``obj`` with every value replaced by its strict-JSON form (see the module docstring)."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, enum.Enum):
        return json_ready(obj.value)
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, (set, frozenset)):
        return [json_ready(v) for v in sorted(obj)]
    if isinstance(obj, PurePath):
        return str(obj)
    if hasattr(obj, "tolist"):          # NumPy scalars and arrays
        return json_ready(obj.tolist())
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def to_json(obj: Any, indent: int | None = None, sort_keys: bool = False) -> str:
    """The strict JSON text of ``obj`` (non-finite numbers as null; no trailing newline)."""
    return json.dumps(json_ready(obj), indent=indent, sort_keys=sort_keys, ensure_ascii=False, allow_nan=False)


def number(value: Any) -> float:
    """A float read from JSON: ``null`` (a non-finite number when written) is NaN."""
    return math.nan if value is None else float(value)
