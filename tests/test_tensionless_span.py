"""A span that carries almost no tension: the tension is measured against its resolution, not its own size.

A steel tube pinned at both ends 10 m apart in air under its own weight with g = 1e-3 m/s^2: the
beam's sag 4.4e-6 m stretches it by a strain ~5e-13, so T ~ 1.5e-4 N, EA x 5e-13.  Measured against
that magnitude its round-off (1.8e-8 N) read as a relative error 1.2e-4 that no mesh removed: the
adaptation refined 21 -> 8731 nodes and stopped at the mesh limit.  Measured against EA x
STRAIN_RESOLUTION it converges on the first mesh.
"""
from __future__ import annotations

import numpy as np
import pytest

import analysis
from analysis.setup import STRAIN_RESOLUTION

SPAN = """
[riser]
name = "light_span"
[[segments]]
name = "tube"
length = 10.0
EA = 3.089e8
EI = 3.4953e5
outer_diameter = 0.1
inner_diameter = 0.09
mass_per_length = 11.71
[environment]
medium = "air"
gravity = {g}
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 10.0
y = 0.0
z = 0.0
orientation = "pinned"
"""


def test_a_nearly_tensionless_span_converges_to_the_beam_and_its_membrane_tension():
    g, L, EI, EA, w = 1e-3, 10.0, 3.4953e5, 3.089e8, 11.71e-3
    sol = analysis.solve_scene(analysis.parse_scene(SPAN.format(g=g), "span.toml"))
    assert sol.result.success, sol.result.message
    assert len(sol.result.mesh) < 100, len(sol.result.mesh)
    at = sol.at([0.5 * L, 0.0])
    # the Euler-Bernoulli sag 5 w L^4 / (384 EI); the tension's stiffening (k L = sqrt(T/EI) L ~ 2e-4)
    # changes it by ~(kL)^2 / 10 ~ 4e-9, the extension by T/EA ~ 5e-13: 1e-6 is the solver's tolerance
    assert -at["y"][0] == pytest.approx(5 * w * L ** 4 / (384 * EI), rel=1e-6)
    # the membrane tension of that sag: T = EA / (2 L) int y'^2 = EA 17 w^2 L^6 / (2 x 35 x 576 EI^2),
    # resolved to tol x EA x STRAIN_RESOLUTION = 1e-6 x 0.31 N absolute (2e-3 of its 1.46e-4 N)
    membrane = EA * 17 * w ** 2 * L ** 6 / (2 * 35 * 576 * EI ** 2)
    assert at["T"][0] == pytest.approx(membrane, abs=1e-6 * EA * STRAIN_RESOLUTION)
    assert np.isfinite(at["T"]).all()
