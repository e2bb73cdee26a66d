"""Shared fixtures."""
from __future__ import annotations

import sys
import types

import pytest

from derivation import ledger


def _clear_ledger_caches() -> None:
    # Entries and checks are cached per process; a fake ledger must neither leak
    # into nor be shadowed by the real one used by other tests.
    ledger.all_entries.cache_clear()
    ledger._check_cached.cache_clear()


@pytest.fixture
def install_fake_ledger(monkeypatch):
    """A function that replaces the ledger's modules by one fake module whose
    ``ledger_entries`` is the given function; undone after the test."""

    def install(entries, module_name: str = "tests_fake_ledger_module"):
        mod = types.ModuleType(module_name)
        mod.ledger_entries = entries
        monkeypatch.setitem(sys.modules, module_name, mod)
        monkeypatch.setattr(ledger, "LEDGER_MODULES", (module_name,))
        _clear_ledger_caches()
        return [e.eq for e in entries()]

    yield install
    _clear_ledger_caches()
