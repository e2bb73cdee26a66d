"""The time-domain solver against the linear modes (verification.cases.dynamics_time): the measurements on
known signals, the scheme's error on W' = lambda W, one short run, and the registered cases (slow)."""
from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from verification.builders import oscillations as osc
from verification.cases import dynamics_time as dt
from verification.registry import cases

#: A damped oscillation with an offset, sampled as the cases sample theirs (100 per period).
SIGMA, OMEGA, PHASE, OFFSET = -0.2, 5.0, 0.3, 2e-3


def signal(periods: float = 5.0, offset: float = OFFSET):
    t = np.linspace(0.0, periods * 2 * math.pi / OMEGA, int(100 * periods) + 1)
    return t, offset + np.exp(SIGMA * t) * np.cos(OMEGA * t + PHASE)


def test_period_and_growth_of_a_damped_oscillation_with_an_offset():
    """The alternating terms of the fits absorb most of a constant offset (2e-3 of the first amplitude, 7e-3 of
    the last: measured 1e-5 of the period and 2.4e-4 of the rate, against 9e-5 and 2.3e-3 by straight lines)."""
    t, q = signal()
    period = osc.period_from_crossings(osc.zero_crossings(t, q))
    sigma = osc.growth_rate(*osc.envelope_peaks(t, q))
    assert abs(period * OMEGA / (2 * math.pi) - 1) < 2e-5, f"period off by {period * OMEGA / (2 * math.pi) - 1:.3e}"
    assert abs(sigma / SIGMA - 1) < 5e-4, f"growth rate off by {sigma / SIGMA - 1:.3e}"
    # without the offset they are exact: sampled at the same phase in every half period, the
    # interpolation's error is the same fraction of every peak and of every crossing interval
    t, q = signal(offset=0.0)
    sigma = osc.growth_rate(*osc.envelope_peaks(t, q))
    period = osc.period_from_crossings(osc.zero_crossings(t, q))
    assert abs(sigma / SIGMA - 1) < 1e-12 and abs(period * OMEGA / (2 * math.pi) - 1) < 1e-12


def test_the_measurements_need_enough_cycles():
    t, q = signal(periods=1.0)
    with pytest.raises(ValueError, match="zero crossings"):
        osc.period_from_crossings(osc.zero_crossings(t, q))
    with pytest.raises(ValueError, match="peaks"):
        osc.growth_rate(*osc.envelope_peaks(t, q))


def test_identified_shape_of_one_complex_mode():
    rng = np.random.default_rng(7)
    shape = rng.standard_normal(12) + 1j * rng.standard_normal(12)
    lam = complex(SIGMA, OMEGA)
    t = np.linspace(0.0, 4.0, 400)
    d = np.real(np.exp(lam * t)[:, None] * shape[None, :])
    found, unexplained = osc.identified_shape(t, d, lam)
    assert 1 - osc.mac(found, 2j * shape) < 1e-12 and unexplained < 1e-20
    other = rng.standard_normal(12)
    assert osc.mac(found, other) < 0.9


def test_scheme_error_is_the_midpoint_rule_at_rho_inf_1():
    """At rho_inf = 1 the step is the midpoint rule: mu = (1 + z/2) / (1 - z/2) exactly."""
    lam, steps = complex(-0.3, 4.0), [0.01, 0.02, 0.015]
    exact = sum(cmath.log((1 + lam * h / 2) / (1 - lam * h / 2)) for h in steps) / sum(steps) - lam
    got = osc.scheme_error(1.0, lam, steps)
    assert abs(got - exact) < 1e-12 * abs(lam), f"{got} vs {exact}"
    # second order: the relative frequency error is -(omega h)^2 / 12 (+ (omega h)^4 / 80 = 3e-8 here)
    assert abs(osc.scheme_error(1.0, 4j, [0.01]).imag / 4 + (0.04 ** 2) / 12) < 1e-7


def test_a_mode_state_holds_its_shape():
    """SceneModes.state: every state of the mode, whose positions are SceneModes.shape."""
    import analysis

    scene = dt.beam_scene(**dt.BEAM_DYNAMICS)
    modes = analysis.scene_modes(scene, n_modes=2)
    s = np.linspace(0.0, dt.BEAM["L"], 7)
    w1 = modes.state(1, s)
    assert w1.shape == (len(modes.problem.module.STATES), 7)
    rows = osc.position_rows(modes.problem.module)
    assert np.array_equal(w1[rows], modes.shape(1, s))


def test_a_short_run_of_the_beam_keeps_its_mode():
    """Mode 1 of the tensioned beam over 2.5 periods at tol 1e-6 (a few seconds): the period is the mode's to
    1e-4, and off by what the scheme predicts to 1e-5."""
    run = osc.free_oscillation(dt.beam_scene(tol=1e-6, rho_inf=0.95, order=6), dt.BEAM_AMPLITUDE, 2.5, mode=0)
    m = dt.measured(run)
    deviation = m["period"] / m["period_reference"] - 1
    assert abs(deviation) < dt.PERIOD_RTOL, f"period off by {deviation:.3e}"
    assert abs(deviation - m["scheme_period"]) < dt.RESIDUAL_TOL, \
        f"period off by {deviation:.3e}, the scheme predicts {m['scheme_period']:.3e}"
    assert 1 - m["mac"] < dt.MAC_TOL, f"1 - MAC = {1 - m['mac']:.3e}"
    assert abs(m["sigma"]) / abs(run.eigenvalue) < dt.NO_GROWTH_TOL, f"growth {m['sigma']:.3e} 1/s"


def test_the_time_cases_are_registered_in_the_dynamics_area():
    names = {c.name: c for c in cases(area="dynamics")}
    for name in ("dynamics.time.tensioned_beam", "dynamics.time.drag_decay", "dynamics.time.cantilever_flutter"):
        assert name in names and not names[name].quick
        assert names[name].compute.__module__ == "verification.cases.dynamics_time"


def _run_case(name: str):
    (case,) = cases(name)
    records = case.run()
    failed = [f"{r.metric}: {r.value!r} vs {r.reference!r} (tol {r.tolerance:g})" for r in records if not r.passed]
    assert not failed, "; ".join(failed)
    assert all(r.details["command"] == f"riser verify -k '{name}' --force" for r in records)
    assert any(r.details.get("figures") for r in records)
    return {r.metric: r for r in records}


@pytest.mark.slow
def test_tensioned_beam_case():
    got = _run_case("dynamics.time.tensioned_beam")
    for mode in (1, 2):
        r = got[f"period from zero crossings, mode {mode}"]
        assert abs(r.value / r.reference - 1) < 1e-4, f"mode {mode}: period {r.value!r} vs {r.reference!r}"
        r = got[f"1 - MAC of the identified shape, mode {mode}"]
        assert r.value < 1e-6, f"mode {mode}: 1 - MAC = {r.value!r}"


@pytest.mark.slow
def test_drag_decay_case():
    got = _run_case("dynamics.time.drag_decay")
    r = got["damping ratio from the decay per cycle, mode 1"]
    assert abs(r.value / r.reference - 1) < 1e-3, f"damping ratio {r.value!r} vs {r.reference!r}"
    assert r.details["velocity_over_current"] == pytest.approx(dt.VELOCITY_RATIO)


@pytest.mark.slow
def test_cantilever_flutter_case():
    got = _run_case("dynamics.time.cantilever_flutter")
    below = got["growth rate from the envelope, 0.995 c_cr (below)"]
    above = got["growth rate from the envelope, 1.005 c_cr (above)"]
    assert below.value < 0 < above.value, f"growth rates {below.value!r}, {above.value!r}"
    for r in (below, above):
        assert abs(r.value / r.reference - 1) < 1e-3, f"{r.metric}: {r.value!r} vs {r.reference!r}"
