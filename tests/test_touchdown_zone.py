"""The time-domain mesh's touchdown band (analysis.touchdown_zone): its nodes, its default width from
the ends' excursion, the scene key, and the warning when the touchdown leaves it."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import analysis
from analysis.messages import SceneError
from analysis.simulation import dynamic_mesh, dynamic_setup, simulation_settings, static_end_positions
from analysis.touchdown_zone import (TOUCHDOWN_BAND_INTERVALS, TOUCHDOWN_BAND_PER_EXCURSION, band_half_width,
                                     band_warning, end_excursion, touchdown_mesh)

from examples import SCENES

VESSEL_MOTION = SCENES / "steel_catenary_riser_vessel_motion.toml"


def test_the_band_gets_its_spacing_and_the_mesh_outside_it_stays():
    mesh = np.array([0.0, 100.0, 500.0, 540.0, 545.0, 600.0, 1000.0])
    refined = touchdown_mesh(mesh, 545.0, 32.0)
    spacing = 64.0 / TOUCHDOWN_BAND_INTERVALS
    inside = refined[(refined >= 545.0 - 32.0) & (refined <= 545.0 + 32.0)]
    assert np.all(np.isin(mesh, refined))                           # no node of the statics lost
    # a node within a quarter spacing of a statics' node is left out (no slivers): at most 1.25 spacings
    assert np.diff(inside).max() <= 1.25 * spacing * (1 + 1e-12)
    assert np.array_equal(refined[refined < 500.0], mesh[mesh < 500.0])
    assert np.array_equal(touchdown_mesh(mesh, 545.0, 0.0), mesh)
    # a band reaching past the riser's ends stays inside it
    assert refined.min() == 0.0 and touchdown_mesh(mesh, 990.0, 50.0).max() == 1000.0


def test_the_default_band_is_eight_times_the_vessels_largest_excursion():
    scene = analysis.load_scene(VESSEL_MOTION)
    statics = analysis.solve_scene(scene)
    x0 = static_end_positions(statics)
    settings = simulation_settings(scene)
    # 5 m surge and 2 m heave a quarter period apart, ramped in: the top's largest |X - X0| is the surge's 5 m
    excursion = end_excursion(scene, x0, settings.duration)
    assert excursion == pytest.approx(5.0, rel=1e-4)
    assert band_half_width(scene, x0, settings.duration) == pytest.approx(TOUCHDOWN_BAND_PER_EXCURSION * 5.0, rel=1e-4)
    setup = dynamic_setup(scene, statics, settings)
    lo, hi = setup.touchdown_band
    s_td = statics.summary["touchdown"]["s"]
    assert (lo, hi) == pytest.approx((s_td - 40.0, s_td + 40.0), rel=1e-4)
    band = setup.mesh[(setup.mesh >= lo) & (setup.mesh <= hi)]
    assert np.diff(band).max() <= 1.25 * 80.0 / TOUCHDOWN_BAND_INTERVALS * (1 + 1e-3)


def test_the_key_sets_the_band_and_zero_turns_it_off(tmp_path):
    text = VESSEL_MOTION.read_text(encoding="utf-8").replace("[dynamics]\n", "[dynamics]\ntouchdown_band = {w}\n", 1)
    for width, expected in (("12.5", 12.5), ("0.0", None)):
        scene = analysis.parse_scene(text.format(w=width), str(tmp_path / "s.toml"))
        statics = analysis.solve_scene(scene)
        # without the suspended span's wave cut (analysis.wave_mesh): the band alone adds its nodes
        setup = dynamic_setup(scene, statics, dataclasses.replace(simulation_settings(scene), wave_intervals=None))
        if expected is None:
            capped = dynamic_mesh(statics.result.mesh, simulation_settings(scene).max_interval)
            assert setup.touchdown_band is None and np.array_equal(setup.mesh, capped)
        else:
            lo, hi = setup.touchdown_band
            assert hi - lo == pytest.approx(2 * expected)
    with pytest.raises(SceneError, match="dynamics.touchdown_band"):
        analysis.parse_scene(text.format(w="-1.0"), str(tmp_path / "s.toml"))


def test_a_touchdown_that_leaves_the_band_is_a_warning():
    assert band_warning(np.array([np.nan, 530.0, 560.0]), (520.0, 570.0)) is None
    assert band_warning(np.array([np.nan, np.nan]), (520.0, 570.0)) is None
    assert band_warning(np.array([530.0]), None) is None
    left = band_warning(np.array([530.0, 575.2]), (520.0, 570.0))
    assert left is not None and "530.0 .. 575.2 m" in left and "dynamics.touchdown_band" in left
