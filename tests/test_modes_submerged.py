"""Added mass and drag of a riser deep under the sea surface in still water (modes and simulate).

A riser that cannot reach the surface, in water without a current, has the statics' general
loads (no drag at rest); its dynamics still need the strip loads' added mass C_a rho_w pi D^2/4
and Morison drag, whatever the height of the sea surface above it.
"""
from __future__ import annotations

import math

import pytest

from analysis import dynamic_setup, parse_scene, simulation_settings, solve_scene
from analysis import modes as sm

#: A neutrally buoyant tube (m = rho_w pi D^2/4, so its submerged weight is zero and the tension
#: is the top's dead pull all along) standing in water with its top free to move vertically under
#: a pull of 1e5 N; the sea surface is ``{depth} - 100`` m above its top.
STRING_IN_WATER = """
[riser]
name = "string_in_water"
[[segments]]
length = 100.0
EA = 1.0e10
EI = 1.0
outer_diameter = 0.2
mass_per_length = {mass!r}
C_a = 1.0
C_Dn = 1.0
[environment]
water_depth = {depth!r}
water_density = 1025.0
[ends]
bottom = {{ orientation = "pinned", torsion = "fixed" }}
top = {{ x = 0.0, y = "free", z = 0.0, force = [0.0, 1.0e5, 0.0], orientation = "pinned" }}
[dynamics]
duration = 1.0
"""

RHO_W, D, L, T, EA = 1025.0, 0.2, 100.0, 1.0e5, 1.0e10
AREA = math.pi * D ** 2 / 4.0
MASS = RHO_W * AREA  # kg/m: neutrally buoyant


def scene(depth: float):
    return parse_scene(STRING_IN_WATER.format(mass=MASS, depth=depth), "string_in_water.toml")


def string_omega(n: int) -> float:
    """omega_n = n pi / L* sqrt(T / m*) (rad/s) of the taut string with the added mass C_a rho_w pi D^2/4
    (C_a = 1), on the stretched length L* = L (1 + T/EA) and the mass per stretched length."""
    stretch = 1.0 + T / EA
    return n * math.pi / (L * stretch) * math.sqrt(T * stretch / (MASS + 1.0 * RHO_W * AREA))


@pytest.mark.parametrize("depth", [300.0, 100.7])
def test_modes_of_a_submerged_string_have_its_added_mass(depth):
    """The first three periods of the taut string with added mass, the surface far above the riser
    (300 m: general statics loads) or just above its reach (100.7 m: 100.5 m reach, strip loads).

    Tolerance 1e-5: the rotary inertia J = m D^2/16 lowers omega_n by J k_n^2/(2 m*) <= 5.6e-6
    (n = 3, k_n = n pi / L), EI k^2/T = 1e-8; the eigenvalues are resolved to 1e-9.  Without the
    added mass omega would be sqrt(2) higher.
    """
    r = sm.scene_modes(scene(depth), n_modes=3, rtol=1e-9)
    assert r.success, r.message
    for n, mode in enumerate(r.modes, start=1):
        assert mode.eigenvalue.imag == pytest.approx(string_omega(n), rel=1e-5), (n, mode.eigenvalue, string_omega(n))


def test_simulation_of_a_submerged_riser_has_added_mass_and_drag():
    """The time-domain model of the same riser far under the surface carries C_a and C_Dn."""
    sc = scene(300.0)
    statics = solve_scene(sc)
    assert statics.result.success, statics.result.message
    setup = dynamic_setup(sc, statics, simulation_settings(sc))
    assert {"C_a", "C_Dn"} <= set(setup.module.PARAMS)


def test_smeared_buoyancy_modules_add_the_added_mass_of_their_volume():
    """The same string half covered by neutrally buoyant modules of D_b = 0.4 m: the water's inertia
    acts on the displaced volume, pi/4 ((1 - c) D^2 + c D_b^2) per metre (the drag on the projected
    width (1 - c) D + c D_b): omega_1 = pi / L* sqrt(T / (m + c m_b + C_a rho_w that)).  The drag
    diameter's square instead gave 10 % less added mass here (D_h^2 = 0.09 against 0.10 m^2, x pi/4).
    Tolerance 1e-5 as above (the rotary inertia, now of the modules too, stays below it at n = 1)."""
    c, D_b = 0.5, 0.4
    m_b = RHO_W * math.pi * (D_b ** 2 - D ** 2) / 4.0        # per covered metre: neutrally buoyant
    text = STRING_IN_WATER.format(mass=MASS, depth=300.0).replace(
        "C_Dn = 1.0\n", f"C_Dn = 1.0\n[segments.buoyancy]\nouter_diameter = {D_b!r}\nmass_per_length = {m_b!r}\n"
                        f"coverage = {c!r}\n")
    r = sm.scene_modes(parse_scene(text, "covered.toml"), n_modes=1, rtol=1e-9)
    assert r.success, r.message
    stretch = 1.0 + T / EA
    added = 1.0 * RHO_W * math.pi / 4.0 * ((1.0 - c) * D ** 2 + c * D_b ** 2)
    omega = math.pi / (L * stretch) * math.sqrt(T * stretch / (MASS + c * m_b + added))
    assert r.modes[0].eigenvalue.imag == pytest.approx(omega, rel=1e-5), (r.modes[0].eigenvalue, omega)
