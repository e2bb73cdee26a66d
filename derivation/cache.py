"""The one cache root of the project, and its folders.

``RISER_CACHE`` names the root when set; otherwise it is
``$XDG_CACHE_HOME/riser-workbench`` (``~/.cache/riser-workbench`` without
``XDG_CACHE_HOME``).  Below it, one folder per kind of cached result:

* ``variants/``: on-demand generated variants (:func:`derivation.codegen.load_variant`)
  and the scene layer's index of them;
* ``ledger/``: the checked equation-ledger records (:func:`derivation.ledger.records`).

Everything cached is keyed by the hash of its inputs, so a stale entry is never
used; deleting the root only costs the time to recompute.  No SymPy here: the
scene analysis finds cached variants through this module without the derivation.
"""
from __future__ import annotations

import os
from pathlib import Path

#: Environment variable that names the cache root.
CACHE_ENV = "RISER_CACHE"
#: The root's folder name below ``$XDG_CACHE_HOME`` (or ``~/.cache``).
CACHE_NAME = "riser-workbench"


def cache_root() -> Path:
    """The cache root: ``$RISER_CACHE``, else ``$XDG_CACHE_HOME/riser-workbench``, else
    ``~/.cache/riser-workbench`` (not created here)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / CACHE_NAME


def cache_folder(kind: str) -> Path:
    """``cache_root() / kind`` (``"variants"``, ``"ledger"``), not created here."""
    return cache_root() / kind


def variant_module_name(path: Path) -> str:
    """The module name an on-demand variant's file ``path`` is imported as (``riser_<file stem>``):
    one name per file, so that a regenerated file is never served by the module of an older one."""
    return f"riser_{Path(path).stem}"
