"""Riser Workbench: the ``riser`` command line (:mod:`riser.cli`) and the Python API a script uses.

The API is the scene-analysis layer's (:mod:`analysis`), under the names a
script reads best; each is the analysis function itself, documented where it
is defined::

    from riser import load_scene, scene_with_value, solve_statics

    base = load_scene("scenes/steel_catenary_riser.toml")
    for offset in (0.0, 25.0, 50.0):
        solution = solve_statics(scene_with_value(base, "ends.top.vessel_offset.x", offset))
        print(offset, solution.summary["ends"]["top"]["T_N"], solution.summary["touchdown"]["s"])

=========================  =====================================  ==========================================
name                       is                                     gives
=========================  =====================================  ==========================================
``load_scene(path)``       :func:`analysis.load_scene`            :class:`Scene` (SceneError when invalid)
``parse_scene(text)``      :func:`analysis.parse_scene`           :class:`Scene` from TOML text
``scene_with_value``       :func:`analysis.scene_with_value`      the scene with one key path set
``solve_statics(scene)``   :func:`analysis.solve_scene`           :class:`SceneSolution`
``modes(scene)``           :func:`analysis.scene_modes`           :class:`SceneModes`
``root_loci(scene, ...)``  :func:`analysis.trace_scene`           :class:`SceneTrace`
``continuation``           :func:`analysis.run_continuation`      :class:`SceneBranch`
``simulate(scene)``        :func:`analysis.simulate_scene`        :class:`SceneSimulation` (time domain)
``ContinuationRequest``    :class:`analysis.continuation.Request` what a continuation follows
``load_sweep(path)``       :func:`analysis.load_sweep`            :class:`Sweep` (scenes/SWEEPS.md)
``run_sweep(sweep, out)``  :func:`analysis.run_sweep`             :class:`SweepRun` (every case, on Dask)
``sweep_table(run)``       :func:`analysis.sweep_table`           the rows as a pandas DataFrame
=========================  =====================================  ==========================================

The names are imported on first use (PEP 562): ``import riser`` (and the
command line's start-up) stays light.
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:   # the names as a type checker sees them
    from analysis import (Scene, SceneBranch, SceneError, SceneModes, SceneSolution, SceneTrace, format_summary,
                          key_path, load_scene, parse_scene, scene_with_value, solve_file, write_branch,
                          write_modes, write_outputs)
    from analysis import run_continuation as continuation
    from analysis import scene_modes as modes
    from analysis import simulate_scene as simulate
    from analysis import SceneSimulation, write_simulation
    from analysis import Sweep, SweepRun, load_sweep, run_sweep, sweep_table, write_sweep
    from analysis import solve_scene as solve_statics
    from analysis import trace_scene as root_loci
    from analysis.continuation_request import Request as ContinuationRequest

#: Public name -> (module, name there).
_API = {
    "load_scene": ("analysis", "load_scene"), "parse_scene": ("analysis", "parse_scene"),
    "scene_with_value": ("analysis", "scene_with_value"), "key_path": ("analysis", "key_path"),
    "solve_statics": ("analysis", "solve_scene"), "solve_file": ("analysis", "solve_file"),
    "modes": ("analysis", "scene_modes"), "root_loci": ("analysis", "trace_scene"),
    "continuation": ("analysis", "run_continuation"),
    "ContinuationRequest": ("analysis.continuation_request", "Request"),
    "format_summary": ("analysis", "format_summary"), "write_outputs": ("analysis", "write_outputs"),
    "write_branch": ("analysis", "write_branch"), "write_modes": ("analysis", "write_modes"),
    "Scene": ("analysis", "Scene"), "SceneError": ("analysis", "SceneError"),
    "SceneSolution": ("analysis", "SceneSolution"), "SceneModes": ("analysis", "SceneModes"),
    "SceneBranch": ("analysis", "SceneBranch"), "SceneTrace": ("analysis", "SceneTrace"),
    "simulate": ("analysis", "simulate_scene"), "SceneSimulation": ("analysis", "SceneSimulation"),
    "write_simulation": ("analysis", "write_simulation"),
    "Sweep": ("analysis", "Sweep"), "SweepRun": ("analysis", "SweepRun"), "load_sweep": ("analysis", "load_sweep"),
    "run_sweep": ("analysis", "run_sweep"), "sweep_table": ("analysis", "sweep_table"),
    "write_sweep": ("analysis", "write_sweep"),
}

#: The public names (those of :data:`_API`; a literal, for tools that read it).
__all__ = ['ContinuationRequest', 'Scene', 'SceneBranch', 'SceneError', 'SceneModes', 'SceneSimulation',
           'SceneSolution', 'SceneTrace', 'Sweep', 'SweepRun', 'continuation', 'format_summary', 'key_path',
           'load_scene', 'load_sweep', 'modes', 'parse_scene', 'root_loci', 'run_sweep', 'scene_with_value',
           'simulate', 'solve_file', 'solve_statics', 'sweep_table', 'write_branch', 'write_modes', 'write_outputs',
           'write_simulation', 'write_sweep']


def __getattr__(name: str) -> Any:
    """Import the analysis name behind ``name`` on first use."""
    try:
        module, attr = _API[name]
    except KeyError:
        raise AttributeError(f"module 'riser' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(__all__) | {"cli"})
