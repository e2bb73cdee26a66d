"""riser simulate on a taut vertical bar heaved 1 mm at its top: the top tension oscillates at the
heave's period with the axial closed form's amplitude, and the top's drift from its prescribed
position (its velocity is prescribed, its position integrated) is warned of against that small
motion, not against a millimetre's floor."""
from __future__ import annotations

import math

import numpy as np
import pytest

import analysis

from examples import top_motion

#: A 100 m bar, EA = 1e8 N (k = EA/L = 1e6 N/m), 10 kg/m, no axial drag, stretched 0.5 m between a
#: pinned wellhead and a pinned top; its top heaves a = 1 mm at 1 s after a 1 s ramp, for 3 s.
BAR = """
riser = { name = "taut_bar" }
segments = [{ length = 100.0, EA = 1.0e8, EI = 1.0e4, outer_diameter = 0.1, mass_per_length = 10.0, C_Dt = 0.0 }]
environment = { water_depth = 120.0 }
[ends]
bottom = { x = 0.0, y = 0.0, z = 0.0, orientation = "pinned", torsion = "fixed", psi_deg = 0.0 }
top = { x = 0.0, y = 100.5, z = 0.0, orientation = "pinned", torsion = "free" }
""" + top_motion(3.0, 0.01, 1.0, ("heave", 1.0e-3, 1.0))
EA, LENGTH, MASS, AMPLITUDE, PERIOD = 1.0e8, 100.0, 10.0, 1.0e-3, 1.0


def _run(tol: float | None):
    text = BAR if tol is None else BAR.replace("[dynamics.top_motion]", f"tol = {tol:g}\n[dynamics.top_motion]")
    scene = analysis.parse_scene(text, "taut_bar.toml")
    sim = analysis.simulate_scene(scene)
    assert sim.success, sim.message
    return sim, analysis.simulation_summary(sim)


def _amplitude(sim) -> float:
    """The top tension's amplitude at the heave's frequency, fitted after the ramp and its transient."""
    t, T = sim.times, sim.record.channels["top_T_N"]
    keep = t >= 1.5
    omega = 2.0 * math.pi / PERIOD
    basis = np.c_[np.ones(keep.sum()), np.sin(omega * t[keep]), np.cos(omega * t[keep])]
    coef, *_ = np.linalg.lstsq(basis, T[keep], rcond=None)
    return float(np.hypot(coef[1], coef[2]))


def test_the_top_tension_oscillates_with_the_axial_closed_form_and_a_tight_run_is_not_warned():
    sim, summary = _run(1e-8)
    # fixed-bottom bar driven at its top: T_top = EA a (omega/c) cot(omega L/c), c = sqrt(EA/m);
    # here omega L/c = 0.199, so 0.987 k a (k a = 1000 N, quasi-static)
    q = 2.0 * math.pi / PERIOD * LENGTH / math.sqrt(EA / MASS)
    expected = EA / LENGTH * AMPLITUDE * q / math.tan(q)
    # measured 6.3e-5 off at tol 1e-8 (2.9e-3 at 1e-6, 6.7e-2 at the default 1e-4): 1e-3 is the
    # time error of this tolerance with a margin, well inside the 1.3 % the bar's inertia makes
    assert _amplitude(sim) == pytest.approx(expected, rel=1e-3)
    # the drift, 9.7e-8 m (1e-4 of the 1 mm motion), is below a thousandth of it: no warning
    assert summary["top_position_drift_m"] < 1e-3 * AMPLITUDE
    assert summary["end_excursion_m"] == pytest.approx(AMPLITUDE, rel=1e-6)
    assert not [w for w in summary["warnings"] if "drifted" in w], summary["warnings"]


@pytest.fixture(scope="module")
def default_run():
    return _run(None)


def test_a_drift_of_a_tenth_of_a_small_heave_is_warned_and_printed(default_run):
    sim, summary = default_run
    drift = summary["top_position_drift_m"]
    # at the default tol 1e-4 the top drifts ~1e-4 m, a tenth of its 1 mm heave (the tension's
    # amplitude is then 6.7 % low): far above the thousandth the warning is given at
    assert drift > 1e-2 * AMPLITUDE
    assert [w for w in summary["warnings"] if "drifted" in w and "of the ends' largest excursion" in w]
    text = analysis.format_simulation_summary(summary)
    assert f"top position drift     {drift:.3g} m" in text


def test_the_snapshots_of_a_vertical_riser_do_not_magnify_round_off(default_run, tmp_path, monkeypatch):
    """The bar's x is round-off (~1e-13 m): the shape panel spans at least a thousandth of the length
    in x, where autoscale made the straight bar swing across the panel."""
    from matplotlib.figure import Figure

    figures = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: figures.append(self))
    analysis.write_simulation(default_run[0], tmp_path, plot=True)
    (shape,) = [ax for fig in figures for ax in fig.axes if ax.get_title() == "shape snapshots"]
    low, high = shape.get_xlim()
    assert high - low >= 1e-3 * LENGTH * (1 - 1e-12)


def test_a_bar_at_rest_prints_no_drift_line():
    """Nothing moves: the top's drift is round-off (~1e-13 m), kept in the JSON, not printed."""
    scene = analysis.parse_scene(BAR.split("[dynamics]")[0] + "[dynamics]\nduration = 0.5\n", "bar_at_rest.toml")
    summary = analysis.simulation_summary(analysis.simulate_scene(scene))
    # round-off of positions ~100 m: far below a micrometre
    assert summary["end_excursion_m"] == 0.0 and summary["top_position_drift_m"] < 1e-6
    assert "top position drift" not in analysis.format_simulation_summary(summary)
