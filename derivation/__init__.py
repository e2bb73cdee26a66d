"""derivation: the SymPy derivation of the seed's model (derivation -> generated -> solvers ...)."""
from __future__ import annotations

import hashlib
from importlib import metadata
from pathlib import Path


def source_fingerprint() -> str:
    """sha256 of every source file of this package (``*.py`` and the ``*.j2`` templates)
    and the SymPy version: everything a derived result (ledger records, a generated
    variant) depends on.  Hashing takes milliseconds; re-deriving takes seconds."""
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256(metadata.version("sympy").encode())
    for path in sorted(p for p in root.rglob("*") if p.suffix in (".py", ".j2")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()
