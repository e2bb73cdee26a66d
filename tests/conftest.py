"""Shared fixtures, and where the suite writes.

Every cache the suite fills lives in pytest's own cache folder
(``.pytest_cache/d/``, removed by ``make clean``), never in the user's
``~/.cache``: the project's cache root (``RISER_CACHE``: on-demand generated
variants, the checked ledger) and matplotlib's configuration and font cache
(``MPLCONFIGDIR``).  The variant cache is keyed by the hash of what produced
each file, so a cached file is either current or ignored.
"""
from __future__ import annotations

import os
import sys
import tempfile
import types

import pytest

from examples import scene_file


def pytest_configure(config):
    cache = getattr(config, "cache", None)
    if cache is not None:
        riser_cache, mpl = cache.mkdir("riser-cache"), cache.mkdir("matplotlib")
    else:  # -p no:cacheprovider: a temporary folder for this session
        base = tempfile.mkdtemp(prefix="riser-tests-")
        riser_cache, mpl = os.path.join(base, "riser-cache"), os.path.join(base, "matplotlib")
    os.environ["RISER_CACHE"] = str(riser_cache)
    os.environ["MPLCONFIGDIR"] = str(mpl)


def _clear_ledger_caches() -> None:
    from derivation import ledger

    # Entries and checks are cached per process; a fake ledger must neither leak
    # into nor be shadowed by the real one used by other tests.
    ledger.all_entries.cache_clear()
    ledger._check_cached.cache_clear()


@pytest.fixture
def install_fake_ledger(monkeypatch):
    """A function that replaces the ledger's modules by one fake module whose
    ``ledger_entries`` is the given function; undone after the test."""
    from derivation import ledger

    def install(entries, module_name: str = "tests_fake_ledger_module"):
        mod = types.ModuleType(module_name)
        mod.ledger_entries = entries
        monkeypatch.setitem(sys.modules, module_name, mod)
        monkeypatch.setattr(ledger, "LEDGER_MODULES", (module_name,))
        _clear_ledger_caches()
        return [e.eq for e in entries()]

    yield install
    _clear_ledger_caches()


@pytest.fixture(scope="session")
def solved_scene():
    """A function name -> the :class:`analysis.SceneSolution` of ``scenes/<name>.toml`` as the scene
    gives it (solved once per session; callers must not modify it)."""
    from analysis import load_scene, solve_scene

    solved = {}

    def get(name: str):
        if name not in solved:
            solved[name] = solve_scene(load_scene(scene_file(name)))
        return solved[name]

    return get
