"""A cable's end force carries no mass: a clump weight given as one has no inertia in ``riser modes``.

A 100 m chain (10 kg/m, EI = 0) hangs in air from a fixed top; a 1 t clump pulls its free lower end
down.  As the end force (P = 1 t x g) the modes are those of the chain with a massless end; as a
short heavy segment (0.2 m of 5000 kg/m, the end's own force 1 N) they are those of the chain
with the clump's mass -- twice the period in the first mode.  The reference:
:func:`verification.references.dynamics.hanging_chain_frequencies` (Bessel functions in the
tension, Rayleigh 1894 sec. 174 with an end mass).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import analysis
from verification.builders.user_path import G
from verification.references.dynamics import hanging_chain_frequencies

L, M_CHAIN, CLUMP = 100.0, 10.0, 1000.0   # m, kg/m, kg


def _chain(clump_segment: str, end_force: float, top_y: float) -> str:
    return f"""
[riser]
name = "hanging_chain"
{clump_segment}
[[segments]]
name = "chain"
length = {L!r}
EA = 1.0e9
EI = 0.0
outer_diameter = 0.05
mass_per_length = {M_CHAIN!r}
[environment]
medium = "air"
[ends]
bottom = {{ x = "free", y = "free", z = 0.0, force = [0.0, {-end_force!r}, 0.0] }}
top = {{ x = 0.0, y = {top_y!r}, z = 0.0 }}
"""


def _periods(text: str, n: int) -> np.ndarray:
    result = analysis.scene_modes(analysis.parse_scene(text, "chain.toml"), n_modes=n)
    assert result.success, result.message
    return np.array([m.period for m in result.modes])


def test_a_clump_given_as_the_end_force_has_no_mass():
    periods = _periods(_chain("", CLUMP * G, L), 3)
    massless = 2.0 * math.pi / hanging_chain_frequencies(3, L, M_CHAIN, G, CLUMP * G)
    with_mass = 2.0 * math.pi / hanging_chain_frequencies(3, L, M_CHAIN, G, CLUMP * G, CLUMP)
    # the reference is inextensible; the chain stretches by T/EA <= 2e-5, its periods by as much
    assert periods == pytest.approx(massless, rel=1e-4)
    assert periods[0] < 0.6 * with_mass[0]        # 9.88 s against 18.99 s


def test_a_clump_given_as_a_short_heavy_segment_has_its_mass():
    segment = "[[segments]]\nname = \"clump\"\nlength = 0.2\nEA = 1.0e10\nEI = 0.0\nouter_diameter = 0.3\n" \
              f"mass_per_length = {CLUMP / 0.2!r}"
    periods = _periods(_chain(segment, 1.0, L + 0.2), 1)
    with_mass = 2.0 * math.pi / hanging_chain_frequencies(1, L, M_CHAIN, G, CLUMP * G + 1.0, CLUMP)
    # the segment hangs the clump's centre 0.1 m below the point mass's, a pendulum 1e-3 of L longer,
    # its period about half that longer (measured 4.0e-4)
    assert periods[0] == pytest.approx(with_mass[0], rel=1e-3)
