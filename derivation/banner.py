"""The banner of a generated file: what produced it, from which derivation, and its content hash.

Every file :mod:`derivation.codegen` writes starts with::

    # generator: derivation.codegen <version>
    # sympy: <version>
    # derivation-hash: <sha256 of the symbolic inputs>
    # content-hash: <sha256 of the text below the banner>
    # DO NOT EDIT: regenerate with `riser derive`

The content hash tells a file edited by hand from a generated one; the
derivation hash tells a stale file from a current one.  Reading a banner needs
no SymPy (the scene analysis checks cached on-demand variants with it); writing
one is :func:`derivation.codegen.add_banner`.
"""
from __future__ import annotations

import hashlib

#: The banner's fields, in order.
BANNER_KEYS = ("generator", "sympy", "derivation-hash", "content-hash")
BANNER_DO_NOT_EDIT = "# DO NOT EDIT: regenerate with `riser derive`"
BANNER_LINES = len(BANNER_KEYS) + 1


def content_hash(body: str) -> str:
    """sha256 of the text below the banner (UTF-8)."""
    return hashlib.sha256(body.encode("utf-8")).hexdigest()


def banner_text(values: dict[str, str]) -> str:
    """The banner lines for ``values`` (one per :data:`BANNER_KEYS`), newline-terminated."""
    lines = [f"# {key}: {values[key]}" for key in BANNER_KEYS] + [BANNER_DO_NOT_EDIT]
    return "\n".join(lines) + "\n"


def split_banner(text: str) -> tuple[dict[str, str] | None, str]:
    """(banner fields, body) of a generated file; fields None if the banner is malformed.

    Reads only the fixed leading comment lines with plain string operations.
    """
    lines = text.split("\n", BANNER_LINES)
    if len(lines) <= BANNER_LINES:
        return None, text
    fields: dict[str, str] = {}
    for key, line in zip(BANNER_KEYS, lines):
        prefix = f"# {key}: "
        if not line.startswith(prefix):
            return None, text
        fields[key] = line[len(prefix):]
    if lines[len(BANNER_KEYS)] != BANNER_DO_NOT_EDIT:
        return None, text
    return fields, lines[BANNER_LINES]
