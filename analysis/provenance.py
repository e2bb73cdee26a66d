"""Provenance hashes: which code and which derivation produced a result.

* :func:`code_hash`: sha256 over the project's source files (``derivation/``,
  ``generated/``, ``solvers/``, ``analysis/``, ``verification/``: every ``*.py``
  and template, path and bytes);
* :func:`derivation_hash`: the ``DERIVATION_HASH`` of a generated module, or
  sha256 over all generated modules' ``name:DERIVATION_HASH`` lines.

The verification records (:mod:`verification.records`) and the sweep cache
(:mod:`analysis.sweep`) are keyed by them; they live here, below both, so that
the two use the same functions.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

#: The project root (the folder holding derivation/, generated/, ...).
ROOT = Path(__file__).resolve().parents[1]

#: Folders whose sources make up the code hash, in data-flow order.
CODE_FOLDERS = ("derivation", "generated", "solvers", "analysis", "verification")

#: File patterns counted as source.
SOURCE_PATTERNS = ("*.py", "*.j2")


def source_files(root: Path = ROOT) -> list[Path]:
    """The source files of :data:`CODE_FOLDERS` under ``root``, sorted by relative path."""
    files: set[Path] = set()
    for folder in CODE_FOLDERS:
        for pattern in SOURCE_PATTERNS:
            files.update(p for p in (root / folder).rglob(pattern)
                         if "__pycache__" not in p.parts and p.is_file())
    return sorted(files, key=lambda p: p.relative_to(root).as_posix())


def code_hash(root: Path = ROOT) -> str:
    """sha256 (hex) over the relative path and bytes of every :func:`source_files` file."""
    h = hashlib.sha256()
    for path in source_files(root):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def derivation_hashes() -> dict[str, str]:
    """Variant name -> DERIVATION_HASH of every generated module (``generated.VARIANTS``)."""
    import generated
    return {name: generated.load(name).DERIVATION_HASH for name in sorted(generated.VARIANTS)}


def derivation_hash(variant: str | None = None) -> str:
    """The DERIVATION_HASH of ``variant``'s generated module; for a variant that is not
    a generated one (or None), sha256 over the sorted ``name:hash`` lines of all of them."""
    hashes = derivation_hashes()
    if variant in hashes:
        return hashes[variant]
    joined = "".join(f"{name}:{value}\n" for name, value in sorted(hashes.items()))
    return hashlib.sha256(joined.encode()).hexdigest()
