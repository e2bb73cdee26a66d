"""The generated module of a feature set: a committed preset, or an on-demand variant from the cache.

:func:`variant_module` imports ``generated.<preset>`` when the features equal a
preset; otherwise it imports the on-demand variant that
:func:`derivation.codegen.load_variant` generated earlier into the cache
(:func:`derivation.cache.cache_folder`), found through an index keyed by the
features and the derivation's source fingerprint -- without importing SymPy.
Only a variant that was never generated for the current derivation sources
is derived (with SymPy, seconds to a minute) and recorded in the index.
"""
from __future__ import annotations

import importlib
import importlib.util
import json
import os
import sys
from pathlib import Path
from types import ModuleType

from derivation import source_fingerprint
from derivation.banner import content_hash, split_banner
from derivation.cache import cache_folder, variant_module_name
from derivation.features import PRESETS, Features, variant_name

from .jsonio import to_json


#: Name of the index of on-demand variants, in the variants folder of the cache.
VARIANT_INDEX = "scene-variant-index.json"


def variants_folder() -> Path:
    """Where :func:`derivation.codegen.load_variant` writes on-demand variants (and this index lives)."""
    return cache_folder("variants")


def _index_key(features: Features, fingerprint: str) -> str:
    """The index entry of ``features`` under the derivation sources ``fingerprint``: one per pair, so
    that checkouts with different derivation sources sharing a cache do not evict each other."""
    return f"{features.key()}-{fingerprint[:16]}"


def _read_index(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _cached_variant(features: Features, fingerprint: str) -> ModuleType | None:
    """The module recorded for ``features`` under ``fingerprint``, or None (any doubt: None)."""
    folder = variants_folder()
    entry = _read_index(folder / VARIANT_INDEX).get(_index_key(features, fingerprint))
    if not isinstance(entry, dict) or entry.get("fingerprint") != fingerprint:
        return None
    path = folder / str(entry.get("file", ""))
    if not path.is_file():
        return None
    fields, body = split_banner(path.read_text(encoding="utf-8"))
    if fields is None or fields["content-hash"] != content_hash(body):
        return None
    module_name = variant_module_name(path)
    if module_name in sys.modules:
        return sys.modules[module_name]
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[module_name] = module
    return module


def _record_variant(features: Features, fingerprint: str, module: ModuleType) -> None:
    """Add ``module`` to the index (written to a temporary file and renamed: safe for parallel runs)."""
    path = variants_folder() / VARIANT_INDEX
    index = _read_index(path)
    index[_index_key(features, fingerprint)] = {"fingerprint": fingerprint, "file": Path(module.__file__).name,
                                                "variant": module.NAME}
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(to_json(index, indent=1, sort_keys=True), encoding="utf-8")
    os.replace(tmp, path)


def variant_module(features: Features) -> ModuleType:
    """The generated module of ``features``: a committed preset if equal to one, else on demand.

    On-demand variants come from :func:`derivation.codegen.load_variant`
    (generated once into the cache); each is recorded in an index keyed by the
    features and :func:`derivation.source_fingerprint` (hashing the sources takes
    milliseconds, re-deriving to compare derivation hashes 5-60 s), so that
    later runs import the cached file directly while the derivation's sources
    are unchanged.
    """
    features = features.normalised()
    name = variant_name(features)
    if name in PRESETS:
        return importlib.import_module(f"generated.{name}")
    fingerprint = source_fingerprint()
    module = _cached_variant(features, fingerprint)
    if module is not None:
        return module
    from derivation.codegen import load_variant  # SymPy, only when the variant must be derived

    module = load_variant(features)
    _record_variant(features, fingerprint, module)
    return module
