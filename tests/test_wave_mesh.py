"""The dynamic mesh of a suspended span in motion (analysis/wave_mesh.py)."""
import dataclasses
import math

import numpy as np
import pytest

import analysis
from analysis.energy import added_mass
from analysis.simulation import shortest_time_scale, simulation_settings
from analysis.wave_mesh import WAVE_INTERVALS, transverse_wavelength
from examples import CHAIN_WIRE_CHAIN, top_motion

#: The chain-wire-chain leg, fairlead 1500 m out, surging 5 m at 12 s after a 12 s ramp: the run that grew
#: a 6.67 Hz tension oscillation at tol 1e-5 on its top chain's 25 m intervals (stopped at t = 35.7 s,
#: the cable in compression at s = 287 m).
SURGED_LEG = CHAIN_WIRE_CHAIN.format(top_x=1500.0) + top_motion(48.0, 48.0 / 500, 12.0, ("surge", 5.0, 12.0)).replace(
    "[dynamics.top_motion]", "tol = 1e-05\nrho_inf = 0.5\n{extra}\n[dynamics.top_motion]")


def test_a_strings_transverse_wavelength_is_its_wave_speed_times_the_period():
    T, mass, period = 2.0e5, 158.4, 12.0
    lam = transverse_wavelength(T, mass, 0.0, 0.0, period)
    assert lam == pytest.approx(period * math.sqrt(T / mass), rel=1e-12)   # round-off of the closed form


def test_a_rods_wavelength_solves_the_beam_string_dispersion_and_is_the_longer():
    T, mass, EI, period = np.array([2.0e5, 0.0, -1.0e4]), 158.4, 5.0e7, 10.0
    lam = transverse_wavelength(T, mass, EI, 0.0, period)
    k = 2.0 * math.pi / lam
    omega = 2.0 * math.pi / period
    # the dispersion relation to round-off of its terms (~1e-12 relative)
    assert np.allclose(T * k ** 2 + EI * k ** 4, mass * omega ** 2, rtol=1e-10, atol=0.0)
    assert lam[0] > transverse_wavelength(T[0], mass, 0.0, 0.0, period)


def test_no_wave_where_the_seabed_holds_the_motion_or_a_cable_is_slack():
    # 1e5 N/m^2 of seabed beside 158 kg/m x (2 pi / 12 s)^2 = 43 N/m^2 of inertia: evanescent
    assert np.isinf(transverse_wavelength(1.9e4, 158.4, 0.0, 1.0e5, 12.0))
    assert np.all(np.isinf(transverse_wavelength(np.array([0.0, -5.0]), 158.4, 0.0, 0.0, 12.0)))


@pytest.fixture(scope="module")
def leg():
    scene = analysis.parse_scene(SURGED_LEG.replace("{extra}", ""), "leg.toml")
    return scene, analysis.solve_scene(scene)


def test_the_default_dynamic_mesh_cuts_the_suspended_span_to_its_wavelength(leg):
    scene, statics = leg
    setup = analysis.dynamic_setup(scene, statics, simulation_settings(scene))
    mesh = np.asarray(setup.mesh)
    top_chain = np.diff(mesh[mesh >= 1600.0])
    # the statics' mesh cut to L / 50 left 4 intervals of 25 m there (11 .. 17 per wavelength)
    assert len(top_chain) >= 8, np.round(top_chain, 2)
    disc = setup.discretisation
    w = setup.w0(disc.s)
    p = disc.params_at(w)
    mass = p["m"] + added_mass(p)
    st = setup.module.STATE_INDEX
    suspended = w[st["y"]] > 0.0
    lam = transverse_wavelength(w[st["T"]], mass, 0.0, 0.0, shortest_time_scale(scene))
    per_interval = np.where(suspended, lam, np.inf)[disc.interval_points].min(axis=1)
    assert np.all(disc.h <= per_interval / WAVE_INTERVALS * (1 + 1e-9))   # round-off of the equal cuts
    # a given max_interval is the whole cap (as documented), and None keeps the statics' mesh there
    given = analysis.parse_scene(SURGED_LEG.replace("{extra}", "max_interval = 34.0"), "leg.toml")
    capped = np.asarray(analysis.dynamic_setup(given, statics, simulation_settings(given)).mesh)
    assert np.allclose(capped[capped >= 1600.0], [1600.0, 1625.0, 1650.0, 1675.0, 1700.0], rtol=1e-12)
    settings = dataclasses.replace(simulation_settings(scene), max_interval=None)
    bare = np.asarray(analysis.dynamic_setup(scene, statics, settings).mesh)
    static_mesh = np.asarray(statics.result.mesh)
    assert np.array_equal(bare[bare >= 1600.0], static_mesh[static_mesh >= 1600.0])


@pytest.mark.slow
def test_the_surged_mooring_leg_runs_at_a_tight_tolerance(leg):
    scene, statics = leg
    sim = analysis.simulate_scene(scene, statics=statics)
    assert sim.success, sim.message
    top = sim.history["T"][:, -1]
    # tol 1e-4 and rho_inf = 0 at tol 1e-5 gave 197.9 .. 210.4 kN; the top tension's history error at
    # tol 1e-5 was measured 397 N (scenes/README.md, tol): 1 kN each side, where the oscillation had
    # passed 193.6 .. 226.0 kN before the run stopped
    assert 197.0e3 < np.min(top) and np.max(top) < 211.5e3
    # the grounded chain held its tension (static 19.0 kN; it fell to -178 N in the failed run)
    assert np.min(sim.history["T"]) > 15.0e3


def test_a_cap_per_interval_cuts_each_interval_by_its_own_and_inf_leaves_it():
    from solvers.collocation import cap_intervals

    mesh = np.array([0.0, 10.0, 30.0, 31.0])
    # 10 m by 4 m: 3 pieces; 20 m uncapped; 1 m by 0.25 m: 4 pieces; every point kept
    out = cap_intervals(mesh, np.array([4.0, np.inf, 0.25]))
    assert np.allclose(np.diff(out), [10 / 3] * 3 + [20.0] + [0.25] * 4, rtol=0, atol=1e-12)
    assert set(mesh) <= set(out)
    with pytest.raises(ValueError, match="one per interval"):
        cap_intervals(mesh, np.array([4.0, 1.0]))
