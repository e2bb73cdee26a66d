"""Scene analysis: riser scenes -> the analyses a user runs -> typed results and their files.

The layer between the generic solvers (:mod:`solvers`) and the command line
(:mod:`riser`) and the verification cases (:mod:`verification`), which call
the names listed in :data:`__all__`.  Stages of an analysis, each a module:

1. read: TOML text -> :class:`Scene` (:mod:`analysis.reader`, against the format
   of :mod:`analysis.schema`; sections of App. A in :mod:`analysis.sections`,
   end conditions II.15 in :mod:`analysis.ends`, key paths in
   :mod:`analysis.keypaths`);
2. choose: Scene -> the smallest model variant that represents it exactly, and
   its generated module (:mod:`analysis.shape`, :mod:`analysis.variant_choice`,
   :mod:`analysis.variant_modules`);
3. set up: Scene + variant -> :class:`SceneProblem`, the static boundary-value
   problem with its parameters, boundary conditions and initial guess
   (:mod:`analysis.loads`, :mod:`analysis.parameters`, :mod:`analysis.boundary`,
   :mod:`analysis.guess`, :mod:`analysis.initial_states`, :mod:`analysis.setup`);
4. analyse: statics (:func:`solve_scene` -> :class:`SceneSolution`),
   continuation in a scene value (:func:`run_continuation` ->
   :class:`SceneBranch`), natural modes and stability (:func:`scene_modes` ->
   :class:`SceneModes`, :func:`trace_scene` -> :class:`SceneTrace`), the linear response
   to a regular wave (:func:`wave_response` -> :class:`SceneWaveResponse`);
5. report: profiles and summaries (:mod:`analysis.quantities`), printed text
   (:mod:`analysis.summaries`), files (:mod:`analysis.output`; JSON through
   :mod:`analysis.jsonio`);
6. sweep: a sweep file (:mod:`analysis.sweep_file`) -> every case on Dask
   (:mod:`analysis.sweep`, cached by the provenance hashes of
   :mod:`analysis.provenance`) -> a table, plots and a page (:mod:`analysis.sweep_output`).

Nothing here imports SymPy: a variant that was never generated is derived on
demand (:func:`derivation.codegen.load_variant`) and cached, and every later
analysis loads it without the derivation.  The names are imported on first
use, so that ``import analysis`` stays light.  Units SI throughout (angles in
degrees only in scene files and printed summaries).
"""
from __future__ import annotations

import importlib
from typing import Any

#: Public name -> the module that defines it.
_API = {
    # the scene and reading it
    "Scene": "scene", "SegmentSpec": "scene", "EndSpec": "scene", "Environment": "scene", "Linear": "scene",
    "SceneError": "messages",
    "load_scene": "reader", "parse_scene": "reader", "parse_raw": "reader", "read_scene_text": "reader",
    "scene_from_raw": "reader", "scene_with_value": "reader", "key_path": "reader",
    "KeyPath": "keypaths", "resolve_key_path": "keypaths",
    "schema_paths": "schema", "ROOT_KEYS": "schema", "MONITOR_OUTPUTS": "schema",
    "SectionProperties": "sections", "section_properties": "sections", "principal_rigidities": "sections",
    "ConditionSpec": "ends", "end_conditions": "ends", "describe_conditions": "ends",
    # the model the scene needs
    "ModelShape": "shape", "model_shape": "shape", "StateRows": "shape",
    "choose_features": "variant_choice", "explain": "variant_choice", "switched_off": "variant_choice",
    "variant_module": "variant_modules",
    # loads and set-up
    "effective_weight": "loads", "inner_area": "loads", "outer_area": "loads", "pressure_offset": "loads",
    "current_speed": "loads", "current_components": "loads",
    "Waves": "scene", "wave_components": "waves", "WaveComponents": "waves", "WaveKinematics": "waves",
    "morison_per_length": "waves", "MorisonLoad": "waves", "jonswap": "waves", "miche_height": "waves",
    "segment_params": "parameters",
    "CentrelineEstimate": "guess", "centreline_estimate": "guess",
    "state_guess": "initial_states",
    "SceneProblem": "setup", "build_problem": "setup", "refresh": "setup", "CURRENT_RTOL": "setup",
    "problem_segments": "setup", "elevation_interpolant": "setup", "boundary_conditions": "boundary",
    # the analyses and their results
    "SceneSolution": "statics", "solve_scene": "statics", "solve_file": "statics",
    "profiles": "quantities", "summary": "quantities", "touchdown": "quantities", "PROFILE_UNITS": "quantities",
    "Request": "continuation_request", "request_for": "continuation_request", "prepare_continuation": "continuation",
    "run_continuation": "continuation", "SceneBranch": "continuation", "StepRecord": "continuation",
    "BranchStatus": "continuation",
    "linear_problem": "linearise", "dynamic_module": "linearise",
    "scene_modes": "modes", "SceneModes": "modes", "ModeInfo": "modes", "ModesStatus": "modes",
    "trace_scene": "modes", "SceneTrace": "modes", "vary_path": "modes",
    "wave_response": "response", "SceneWaveResponse": "response",
    "simulate_scene": "simulation", "SceneSimulation": "simulation", "simulation_settings": "simulation",
    "SimulationSettings": "simulation", "dynamic_setup": "simulation", "DynamicSetup": "simulation",
    "end_motion": "motions", "EndMotion": "motions", "motion_spec": "motions",
    "Vessel": "scene", "RaoTable": "raos", "read_rao_table": "raos", "vessel_motion_spec": "raos",
    "simulation_summary": "simulation_output", "write_simulation": "simulation_output",
    "format_simulation_summary": "simulation_output", "setup_warnings": "simulation_output",
    # text and files
    "format_summary": "summaries", "format_step": "summaries", "format_event": "summaries",
    "format_branch": "summaries", "format_modes": "summaries", "si": "summaries",
    "write_outputs": "output", "write_branch": "output", "write_modes": "output", "write_json": "output",
    "modes_document": "output", "stale_files": "output",
    "to_json": "jsonio", "json_ready": "jsonio",
    # sweeps of scene values (scenes/SWEEPS.md)
    "Sweep": "sweep_file", "Vary": "sweep_file", "load_sweep": "sweep_file", "load_scene_or_sweep_base": "sweep_file", "sweep_base_note": "sweep_file", "sweep_from_raw": "sweep_file",
    "case_scene": "sweep_file", "run_sweep": "sweep", "run_case": "sweep", "run_chain": "sweep", "SweepRun": "sweep",
    "sweep_table": "sweep_output", "write_sweep": "sweep_output", "format_sweep": "sweep_output",
    "sweep_summary": "sweep_output",
    "code_hash": "provenance", "derivation_hash": "provenance",
}

__all__ = sorted(_API)


def __getattr__(name: str) -> Any:
    """Import the module that defines ``name`` on first use (PEP 562)."""
    try:
        module = _API[name]
    except KeyError:
        raise AttributeError(f"module 'analysis' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
