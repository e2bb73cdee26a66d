"""Wave loads in the time domain: the derivation's waves feature, the fluid's position slopes, the load
function of ``riser simulate`` and its refusals (derivation.wave_loads, analysis.simulation.wave_loads)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import analysis
from analysis import waves as aw
from analysis.parameters import FLUID_PARAMS
from analysis.setup import surface_pieces
from analysis.simulation import wave_loads, waves_leave_plane
from analysis.variant_modules import variant_module
from derivation.features import PRESETS, Features
from generated import waves as gw
from verification.builders import sea as B
from verification.cases import waves_time

PLANAR_WAVES = Features(planar=True, dynamic=True, internal_flow=False, varying_rigidity=False,
                        loads=("strip", "waves"))


def test_waves_need_strip_loads_and_vanish_in_statics():
    with pytest.raises(ValueError, match="needs"):
        Features(dynamic=True, loads=("general", "waves"))
    static = Features(planar=True, loads=("strip", "waves")).normalised()
    assert static.loads == ("strip",)
    # the committed variants are untouched by the feature (same dictionaries, same hashes)
    assert all("waves" not in f.normalised().loads for f in PRESETS.values())


def test_the_waves_variant_has_the_fluid_and_its_slopes_in_place_of_the_current():
    module = variant_module(PLANAR_WAVES)
    params = set(module.PARAMS)
    assert not params & {"U_cx", "U_cz", "U_cx_y", "U_cz_y"}
    planar = {n for n in FLUID_PARAMS if "z" not in n[3:]}
    assert planar <= params and not (set(FLUID_PARAMS) - planar) & params


SPATIAL_WAVES = Features(planar=False, dynamic=True, torsion=False, internal_flow=False, varying_rigidity=False,
                         loads=("strip", "waves"))


def _params_at(module, w, s):
    """Segment values of a riser and a fluid field linear in position: U_f = u0 + G r, A_f = a0 + H r
    (so the exact slopes are G, H), r = (x, y[, z])."""
    axes = "xyz" if "z" in module.STATE_INDEX else "xy"
    n = len(axes)
    G = np.array([[0.3, -0.2, 0.15], [0.1, 0.4, -0.3], [-0.25, 0.05, 0.2]])[:n, :n]
    H = np.array([[-0.5, 0.2, 0.1], [0.3, 0.1, -0.2], [0.05, -0.4, 0.3]])[:n, :n]
    u0, a0 = np.array([0.7, -0.2, 0.3])[:n], np.array([0.4, 0.6, -0.1])[:n]
    r = np.vstack([w[module.STATE_INDEX[c]] for c in axes])
    base = {name: 1.0 for name in module.PARAMS}
    base.update({k: v for k, v in dict(EA=1e6, EI_eta=1e4, EI_xi=1e4, m=100.0, rho_w=1025.0, g=9.81, D_h=0.5,
                                       C_Dn=1.2, C_Dt=0.01, C_a=1.0, u_reg=1e-6, h_w=1e3, A_o=0.2, A_i=0.1,
                                       rho_i=800.0).items() if k in base})
    for i, c in enumerate(axes):
        base[f"U_f{c}"] = u0[i] + G[i] @ r
        base[f"A_f{c}"] = a0[i] + H[i] @ r
        for j, d in enumerate(axes):
            base[f"U_f{c}_{d}"] = np.full(s.shape, G[i, j])
            base[f"A_f{c}_{d}"] = np.full(s.shape, H[i, j])
    return base


@pytest.mark.parametrize("features", [PLANAR_WAVES, SPATIAL_WAVES], ids=["planar", "3-D"])
def test_the_generated_jacobian_carries_the_chain_rule_through_the_position(features):
    module = variant_module(features)
    rng = np.random.default_rng(7)
    s = np.linspace(0.0, 10.0, 5)
    w = rng.uniform(-1.0, 1.0, (len(module.STATES), s.size))
    w[module.STATE_INDEX["T"]] += 5e3
    jac = np.asarray(module.jac(s, w, _params_at(module, w, s)))
    h = 1e-6
    for name in [n for n in ("x", "y", "z", "v_xi", "v_eta", "phi", "theta") if n in module.STATE_INDEX]:
        k = module.STATE_INDEX[name]
        up, down = w.copy(), w.copy()
        up[k] += h
        down[k] -= h
        fd = (np.asarray(module.rhs(s, up, _params_at(module, up, s)))
              - np.asarray(module.rhs(s, down, _params_at(module, down, s)))) / (2 * h)
        scale = np.max(np.abs(fd)) + 1.0
        # central differences: truncation O(h^2) of O(1) derivatives, round-off ~1e-16 |rhs| / h
        assert np.max(np.abs(jac[:, k] - fd)) / scale < 1e-6, name


def test_the_fluid_slopes_are_the_derivatives_of_the_stretched_kinematics():
    for stretching in ("wheeler", "vertical"):
        sea = analysis.wave_components(analysis.parse_scene(
            B.submerged_riser_text().replace('"vertical"', f'"{stretching}"'), "s.toml"))
        rng = np.random.default_rng(3)
        points = np.vstack([rng.uniform(-20, 20, 8), rng.uniform(2.0, 30.8, 8), rng.uniform(-5, 5, 8)])
        fluid = sea.fluid_at(1.7, points)
        plain = sea.kinematics(1.7, points)
        in_plane = sea.fluid_at(1.7, points, axes=2)   # a planar model's: no z-slopes
        assert np.array_equal(in_plane.velocity_slopes[:, :2], fluid.velocity_slopes[:, :2])
        assert np.all(in_plane.acceleration_slopes[:, 2] == 0.0)
        assert np.array_equal(fluid.velocity, plain.velocity) and np.array_equal(fluid.wet, plain.wet)
        h = 1e-5
        for j in range(3):
            up, down = points.copy(), points.copy()
            up[j] += h
            down[j] -= h
            fd = (sea.kinematics(1.7, up).acceleration - sea.kinematics(1.7, down).acceleration) / (2 * h)
            # central differences of O(1) fields over lengths of ~10 m: truncation ~1e-12, round-off ~1e-11
            assert np.max(np.abs(fd - fluid.acceleration_slopes[:, j])) < 1e-9


#: Imaginary step (m) of the complex-step reference slopes: far below any length of the sea (k h ~
#: 1e-20 rad: the O(h^2) error is below round-off), far above underflow.
COMPLEX_STEP = 1e-20


def _complex_sea(sea, t: float, x, y, z, extended: bool) -> np.ndarray:
    """The stretched linear sea of :meth:`analysis.waves.WaveComponents.kinematics` (velocity and
    acceleration, shape (6, P)) in complex arithmetic: the wet test and the clamp at zeta' = 0 read the
    real parts, everything else passes the imaginary step through (the generated functions are
    analytic).  A reference for the analytic slopes of ``fluid_at``, not its code path."""
    a, w, k, b, ph = sea._columns()
    eta = np.sum(gw.elevation(x[None, :], z[None, :], t, a, w, k, b, ph), axis=0)
    zeta = y - sea.mean_level
    wet = zeta.real <= eta.real + aw.SURFACE_ULPS * np.spacing(max(abs(sea.mean_level), sea.depth))
    keep = np.ones_like(wet) if extended else wet
    if sea.stretching == "wheeler":
        zs = sea.depth * (zeta - eta) / (sea.depth + eta)
    else:
        zs = np.where(zeta.real < 0.0, zeta, 0.0)
    zs = np.where(keep & (zs.real < 0.0), zs, 0.0)
    parts = gw.kinematics(x[None, :], zs[None, :], z[None, :], t, a, w, k, b, ph, sea.depth, sea.gravity)
    return np.array([np.where(keep, np.sum(part, axis=0), 0.0) for part in parts[:6]])


def _complex_step_slopes(sea, t: float, points: np.ndarray, extended: bool) -> np.ndarray:
    """[field (u_x .. du_z), coordinate (x, y, z), point] by the complex step, shape (6, 3, P)."""
    out = np.zeros((6, 3, points.shape[1]))
    for j in range(3):
        shifted = points.astype(complex)
        shifted[j] += 1j * COMPLEX_STEP
        out[:, j] = _complex_sea(sea, t, *shifted, extended).imag / COMPLEX_STEP
    return out


def _column_points(sea, t: float, rng) -> np.ndarray:
    """Points (3, P) over the spread sea's (x, z) at t: deep, near the mean level, in the crests between
    it and the surface, a little above the surface (dry), and above the mean level in the troughs."""
    n = 60
    x, z = rng.uniform(-80.0, 80.0, n), rng.uniform(-80.0, 80.0, n)
    eta = sea.elevation(t, x, z)
    h_w = sea.mean_level
    y = np.concatenate([h_w - sea.depth * rng.uniform(0.0, 1.0, n) ** 2,   # the column, denser near the top
                        h_w - rng.uniform(0.0, 0.5, n),                    # just below the mean level
                        h_w + np.maximum(eta, 0.0) * rng.uniform(0.0, 1.0, n),   # crests (and the mean level)
                        h_w + eta + rng.uniform(0.01, 1.0, n)])            # above the surface
    return np.vstack([np.tile(x, 4), y, np.tile(z, 4)])


@pytest.mark.parametrize("extended", [False, True], ids=["sharp", "extended"])
@pytest.mark.parametrize("stretching", ["wheeler", "vertical"])
def test_the_analytic_fluid_slopes_are_the_complex_step_ones(stretching, extended):
    """A spread JONSWAP sea (1000 components, 200 m): fluid_at's slopes against complex steps of the
    stretched sum, below and above the mean level, wet and dry (or held at the surface's)."""
    sea = dataclasses.replace(B.sea_components(spreading=5.0), stretching=stretching)
    t = 7.3
    points = _column_points(sea, t, np.random.default_rng(11))
    fluid = sea.fluid_at(t, points, extended=extended)
    assert np.any(fluid.eta > 0.5) and np.any(fluid.wet) and not np.all(fluid.wet)
    reference = _complex_step_slopes(sea, t, points, extended)
    analytic = np.concatenate([fluid.velocity_slopes, fluid.acceleration_slopes])
    for field in range(6):
        scale = np.max(np.abs(reference[field]))
        # each slope is a sum of 1000 components of size <= scale, rounded to ~1e-16 of each: a few
        # 1e-14 of the scale at worst; 1e-12 is round-off with a margin, an error of the chain rule is O(1)
        assert np.max(np.abs(analytic[field] - reference[field])) < 1e-12 * scale, field
    above = points[1] > sea.mean_level
    if stretching == "vertical":   # the kinematics held from the mean level up: no y-slope there
        assert np.all(analytic[:, 1, above] == 0.0)
    else:                          # Wheeler's zeta' moves with y up to the surface
        assert np.any(analytic[:, 1, above & fluid.wet] != 0.0)
    if not extended:
        assert np.all(analytic[:, :, ~fluid.wet] == 0.0)
        plain = sea.kinematics(t, points)
        assert np.array_equal(fluid.velocity, plain.velocity)
        assert np.array_equal(fluid.acceleration, plain.acceleration)


def test_the_point_blocks_change_no_bit(monkeypatch):
    """fluid_at and kinematics evaluate the sea in blocks of points (analysis.waves.BLOCK_TERMS): the
    same bits as one block, and fluid_at's values those of kinematics, also with a remainder of one
    point (merged into the block before it)."""
    sea = B.sea_components(spreading=5.0)
    size = sea.point_blocks(100)[0].stop
    points = _column_points(sea, 2.9, np.random.default_rng(4))[:, :2 * size + 1]
    blocked, plain = sea.fluid_at(2.9, points), sea.kinematics(2.9, points)
    assert len(sea.point_blocks(points.shape[1])) == 2
    assert np.array_equal(blocked.velocity, plain.velocity) and np.array_equal(blocked.eta, plain.eta)
    monkeypatch.setattr(aw, "BLOCK_TERMS", 10 ** 9)
    whole = sea.fluid_at(2.9, points)
    assert len(sea.point_blocks(points.shape[1])) == 1
    for name in ("velocity", "acceleration", "velocity_slopes", "acceleration_slopes", "wet", "eta"):
        assert np.array_equal(getattr(blocked, name), getattr(whole, name)), name
    assert np.array_equal(sea.kinematics(2.9, points).acceleration, plain.acceleration)


def _submerged(**kw):
    return analysis.parse_scene(B.submerged_riser_text(**kw), "s.toml")


def _load_function(scene):
    module = variant_module(PLANAR_WAVES)
    return wave_loads(scene, module, surface_pieces(scene, None)), module


def test_the_load_function_adds_the_current_ramps_the_sea_and_is_zero_above_the_surface():
    scene = _submerged(current=(0.8, 0.2))
    loads, module = _load_function(scene)
    s = np.zeros(3)
    w = np.zeros((len(module.STATES), 3))
    w[module.STATE_INDEX["y"]] = [15.0, 27.0, 40.0]   # in the water, under the deepest trough, above a crest
    segment = np.zeros(3, dtype=int)
    current = 0.2 + 0.6 * np.array([15.0, 27.0]) / 30.0
    at_rest = loads(0.0, s, w, segment)     # the ramp starts at zero: the current alone
    assert np.allclose(at_rest["U_fx"][:2], current, rtol=1e-14) and at_rest["U_fx"][2] == 0.0
    # above the surface no drag either: the drag coefficients are the segment's times the wet fraction
    assert np.array_equal(at_rest["C_Dn"], [B.CYLINDER["C_D"], B.CYLINDER["C_D"], 0.0])
    assert np.all(at_rest["A_fx"] == 0.0) and np.allclose(at_rest["U_fx_y"][:2], 0.6 / 30.0, rtol=1e-12)
    later = loads(10.0, s, w, segment)
    sea = analysis.wave_components(scene).kinematics(10.0, np.vstack([w[module.STATE_INDEX["x"]],
                                                                      w[module.STATE_INDEX["y"]], np.zeros(3)]))
    assert np.allclose(later["U_fx"][:2], current + sea.velocity[0, :2], rtol=1e-14)
    assert np.array_equal(later["A_fy"], sea.acceleration[1]) and later["U_fx"][2] == 0.0


def test_a_calm_sea_is_read_and_gives_no_wave_load():
    scene = _submerged(H=0.0)
    assert scene.environment.waves.height == 0.0
    loads, module = _load_function(scene)
    w = np.zeros((len(module.STATES), 2))
    w[module.STATE_INDEX["y"]] = [5.0, 20.0]
    out = loads(9.0, np.zeros(2), w, np.zeros(2, dtype=int))
    assert all(np.all(v == 0.0) for name, v in out.items() if name in FLUID_PARAMS)
    assert np.all(out["C_Dn"] == B.CYLINDER["C_D"])    # the still water's drag on the riser's own motion


def test_the_wave_ramp_defaults_to_one_period():
    assert _submerged().environment.waves.ramp == B.SUBMERGED["T"]
    text = B.submerged_riser_text().replace('stretching = "vertical"', 'stretching = "vertical"\nramp = 2.5')
    assert analysis.parse_scene(text, "s.toml").environment.waves.ramp == 2.5


def test_the_calm_sea_run_is_the_current_only_run():
    (m,) = waves_time._calm_sea()
    # both runs take the same fixed steps; their Newton stops at 1e-10 (the case's tolerance reason)
    assert m.value < 1e-8 and m.details["sway_m"] > 0.4
    assert m.details["variants"][0] != m.details["variants"][1]


def test_the_rigid_riser_carries_the_closed_form_inertia_force():
    (m,) = waves_time._morison_part("inertia")
    # the case's tolerance (the integrator's error at tol 1e-5, measured 3.2e-4)
    assert m.value < 2e-3 and m.details["max_sway_m"] < 1e-6
    assert m.details["amplitude_N"] == pytest.approx(
        1025.0 * 2.0 * math.pi / 4 * (2 * math.pi ** 2 * 2.0 / 36.0) * math.sinh(
            m.details["kh"] * 25.0 / 30.0) / math.sinh(m.details["kh"]) / (m.details["kh"] / 30.0), rel=1e-2)


@pytest.mark.parametrize("extra, leaves", [
    ("", False),                                     # along +x
    ("direction_deg = 180.0", False),                # along -x: sin(pi) is round-off
    ("direction_deg = 30.0", True),
])
def test_a_wave_off_the_plane_makes_the_run_three_dimensional(extra, leaves):
    text = B.submerged_riser_text().replace('stretching = "vertical"', f'stretching = "vertical"\n{extra}')
    assert waves_leave_plane(analysis.parse_scene(text, "s.toml")) is leaves
    assert waves_leave_plane(_submerged(H=None)) is False


# --------------------------------------------------------------------------- through the surface
@pytest.fixture(scope="module")
def piercing_setup():
    """The dynamic set-up of the rigid riser through the surface (verification.builders.sea.PIERCING)."""
    from analysis.simulation import dynamic_setup, simulation_settings
    scene = analysis.parse_scene(B.piercing_riser_text(), "piercing.toml")
    return scene, dynamic_setup(scene, analysis.solve_scene(scene), simulation_settings(scene))


def _load_per_length(setup, t):
    """(points' y (P,), wet fraction's proxy C_Dn / C_D (P,), the in-line load per length the generated
    equations receive (P,): the change of Q_xi_s between the loads and no loads, the riser at rest)."""
    disc, module = setup.discretisation, setup.module
    s, seg = disc.s, disc.segment_of_point
    w = np.asarray(setup.w0(s), dtype=float)
    loads = setup.problem.loads(t, s, w, seg)
    params = {name: np.array([setup.problem.segments[k].params[name] for k in seg], dtype=float)
              for name in module.PARAMS}
    dry = {name: np.zeros_like(v) if name in FLUID_PARAMS or name in ("C_Dn", "C_Dt") else v
           for name, v in params.items()}
    iq = module.STATE_INDEX["Q_xi"]
    change = np.asarray(module.rhs(s, w, {**params, **loads}))[iq] - np.asarray(module.rhs(s, w, dry))[iq]
    return w[module.STATE_INDEX["y"]], loads["C_Dn"] / B.CYLINDER["C_D"], change


def test_the_splash_zone_gets_short_cells(piercing_setup):
    scene, setup = piercing_setup
    mesh, h_w = setup.mesh, scene.environment.h_w
    crest = 0.5 * B.PIERCING["H"]
    near = mesh[np.abs(mesh - h_w) < crest]
    # splash_mesh: 16 intervals over the band of 1.25 x the crest either side of the mean level, but for
    # a node within a quarter spacing of one already there (analysis.splash.insert_nodes): at most 1.25 spacings
    assert near.size >= 12 and np.max(np.diff(near)) <= 1.25 * 2.5 * crest / 16 * (1 + 1e-9)
    assert len(setup.problem.segments) == 2   # below and above the mean level


@pytest.mark.parametrize("when", ["crest", "trough"])
def test_the_load_is_zero_above_the_instantaneous_surface_and_morison_below(piercing_setup, when):
    scene, setup = piercing_setup
    p, c = B.PIERCING, B.CYLINDER
    omega = 2 * math.pi / p["T"]
    t = p["T"] + math.radians(p["phase_deg"]) / omega + (0.5 * p["T"] if when == "trough" else 0.0)
    sea = analysis.wave_components(scene)
    eta = float(sea.elevation(t, 0.0, 0.0)[0])
    assert eta == pytest.approx(0.5 * p["H"] * (1 if when == "crest" else -1), rel=1e-12)
    y, chi, load = _load_per_length(setup, t)
    surface = scene.environment.h_w + eta
    cell = 0.1    # m: longer than any cell in the splash zone (16 intervals of 0.23 m, 4 points each)
    dry, wet = y > surface + cell, y < surface - cell
    assert np.all(load[dry] == 0.0) and np.all(chi[dry] == 0.0) and np.any(dry)
    assert np.all(chi[wet] == 1.0)
    # below the surface: the Morison load per length on the riser at rest, the same kinematics
    points = np.vstack([np.zeros_like(y[wet]), y[wet], np.zeros_like(y[wet])])
    tangent = np.vstack([np.zeros_like(y[wet]), np.ones_like(y[wet]), np.zeros_like(y[wet])])
    expected = analysis.morison_per_length(sea.kinematics(t, points), tangent, np.zeros_like(points), c["D"],
                                           c["C_D"], 0.0, c["C_a"], c["rho"]).total[0]
    # round-off of loads of ~1e3 N/m beside the rhs' tension terms (T ~ 1e5 N)
    assert np.allclose(np.abs(load[wet]), np.abs(expected), rtol=1e-9, atol=1e-6)
    assert np.all(np.abs(load[wet]) > 0.0)
    h_w = scene.environment.h_w
    if when == "crest":
        # the crest wets the piece above the mean level, with the water's (1 + C_a), not the dry piece's 1
        splash = wet & (y > h_w + cell)
    else:
        # the trough uncovers the piece below it: no load there, whose model is the wet piece's
        splash = dry & (y < h_w - cell)
    assert np.any(splash)


def test_the_wet_fraction_of_a_cell_is_its_share_under_the_surface():
    from analysis.splash import point_cells, wet_fraction
    # one segment, two intervals of 1 m with the 3-point Lobatto rule (weights 1/6, 2/3, 1/6)
    s = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    cells = point_cells(s, np.array([[0, 1, 2], [2, 3, 4]]), np.array([1.0, 1.0]),
                        np.array([1 / 6, 2 / 3, 1 / 6]), np.zeros(5, dtype=int))
    assert np.allclose(cells.upper - cells.lower, [1 / 6, 2 / 3, 1 / 3, 2 / 3, 1 / 6], rtol=1e-14)
    y = 10.0 + 2.0 * s                     # rising: dy/ds = 2
    # the surface at y = 11.2 (s = 0.6): the middle point's cell [1/6, 5/6] is wet up to s = 0.6
    chi = wet_fraction(cells, y, np.full(5, 11.2))
    assert np.allclose(chi, [1.0, (0.6 - 1 / 6) / (2 / 3), 0.0, 0.0, 0.0], rtol=1e-12)
    # the sum of the weighted fractions is the wet length: 0.6 m, wherever the surface cuts a cell
    for level in (10.3, 11.2, 12.1, 13.9):
        wet_length = float(np.sum((cells.upper - cells.lower) * wet_fraction(cells, y, np.full(5, level))))
        assert wet_length == pytest.approx((level - 10.0) / 2.0, rel=1e-12)


@pytest.mark.slow
def test_the_riser_through_the_surface_carries_the_closed_form_force():
    (m,) = waves_time._piercing("wheeler")
    # the case's tolerance (the integrator's error at tol 1e-5; measured 7.8e-5)
    assert m.value < 2e-3 and m.details["max_sway_m"] < 1e-5


def test_the_top_tensioned_riser_through_the_surface_simulates():
    from examples import SCENES
    scene = analysis.load_scene(SCENES / "top_tensioned_regular_wave.toml")
    sim = analysis.simulate_scene(scene, duration=12.0)      # past the ramp of one period (10 s)
    assert sim.success, sim.message
    assert any("above the surface" in name for name in sim.info["segments"])
    # the wave moves the riser where it loads it: the sway at the mean level from 2 s on (the ramp rising)
    k = int(np.argmin(np.abs(sim.s - scene.environment.h_w)))
    sway = sim.history["x"][sim.times >= 2.0, k]
    assert float(np.ptp(sway)) > 1e-3
