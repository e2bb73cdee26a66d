"""The strip-theory and seabed loads, generated on demand: their Jacobian, with the
current profile's slope entering through the chain rule (derivation/loads.py)."""
from __future__ import annotations

import numpy as np
import pytest

from derivation.codegen import load_variant
from derivation.features import Features

FEATURES = {
    "planar strip + seabed": Features(planar=True, loads=("strip", "seabed")),
    "3-D cable strip": Features(bending=False, loads=("strip",)),
}


def _params(module, M, rng):
    p = {}
    for name in module.PARAMS:
        p[name] = rng.uniform(0.5, 1.5, M)
    # Realistic orders of magnitude where it matters for conditioning.
    p.update(EA=1e3 * np.ones(M), h_w=0.0 * np.ones(M), y_seabed=-5.0 * np.ones(M), u_reg=1e-3)
    return p


def _states(module, M, rng):
    w = rng.uniform(-0.8, 0.8, (module.N, M))
    w[module.STATES.index("T")] = rng.uniform(5.0, 10.0, M)          # taut: the cable divides by T
    w[module.STATES.index("y")] = rng.uniform(-4.0, -1.0, M)         # submerged, off the seabed kink
    return w


@pytest.fixture(scope="module", params=sorted(FEATURES), ids=sorted(FEATURES))
def module(request, tmp_path_factory):
    return load_variant(FEATURES[request.param], directory=tmp_path_factory.mktemp("variants"))


def test_jac_is_the_derivative_of_rhs_with_a_uniform_current(module):
    """With U_c independent of y, jac equals central differences of rhs.

    Central differences have error O(h^2 |f'''|) + O(eps |f| / h); with h = 1e-6 and
    O(1) derivatives that is ~1e-10, so 1e-7 relative leaves a wide margin while a
    wrong Jacobian entry (an O(1) error) cannot pass.
    """
    rng = np.random.default_rng(7)
    M = 6
    p = _params(module, M, rng)
    p["U_cx_y"] = np.zeros(M)
    if "U_cz_y" in p:
        p["U_cz_y"] = np.zeros(M)
    w = _states(module, M, rng)
    J = module.jac(np.zeros(M), w, p)
    h = 1e-6
    for j in range(module.N):
        dw = np.zeros_like(w)
        dw[j] = h
        fd = (module.rhs(np.zeros(M), w + dw, p) - module.rhs(np.zeros(M), w - dw, p)) / (2 * h)
        scale = np.abs(fd).max() + np.abs(J[:, j]).max() + 1.0
        assert np.abs(J[:, j] - fd).max() <= 1e-7 * scale, module.STATES[j]


def test_current_slope_enters_through_the_chain_rule(module):
    """A linear profile U_cx(y) = U0 + U1 y: d rhs/dy with U_cx refreshed at each y
    equals the jac column for y when U_cx_y = U1 (same tolerance reasoning as above)."""
    rng = np.random.default_rng(11)
    M = 5
    p = _params(module, M, rng)
    U0, U1 = 0.8, 0.3
    if "U_cz_y" in p:
        p["U_cz_y"] = np.zeros(M)  # U_cz uniform here: only U_cx varies with depth
    iy = module.STATES.index("y")
    w = _states(module, M, rng)

    def rhs_at(w_):
        q = dict(p, U_cx=U0 + U1 * w_[iy], U_cx_y=U1 * np.ones(M))
        return module.rhs(np.zeros(M), w_, q)

    J = module.jac(np.zeros(M), w, dict(p, U_cx=U0 + U1 * w[iy], U_cx_y=U1 * np.ones(M)))
    h = 1e-6
    dw = np.zeros_like(w)
    dw[iy] = h
    fd = (rhs_at(w + dw) - rhs_at(w - dw)) / (2 * h)
    assert np.abs(J[:, iy] - fd).max() <= 1e-7 * (np.abs(fd).max() + 1.0)
    # and the slope matters: without it the column is wrong
    J0 = module.jac(np.zeros(M), w, dict(p, U_cx=U0 + U1 * w[iy], U_cx_y=np.zeros(M)))
    assert np.abs(J0[:, iy] - fd).max() > 1e-3 * np.abs(fd).max()


def test_variant_cache_reuses_the_module(tmp_path):
    f = Features(planar=True, bending=False, loads=("seabed",))
    first = load_variant(f, directory=tmp_path)
    files = sorted(tmp_path.glob("*.py"))
    second = load_variant(f, directory=tmp_path)
    assert files and sorted(tmp_path.glob("*.py")) == files
    assert first.DERIVATION_HASH == second.DERIVATION_HASH
