"""A cable nearly as taut as its chord, and one that cannot hang: the straight guess and the failure.

A chord within TAUT_FRACTION of the length is guessed straight (the catenary's H runs away there);
the guess's tension is the shallow elastic parabola's (``analysis.guess.sagged_chord_tension``),
not the chord's stretch alone, which is zero for a chord shorter than the cable: a cable's
equations divide by T, and from T = 0 the solve failed on a non-finite residual, printing NumPy's
warnings.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import analysis
from analysis.guess import TAUT_FRACTION, sagged_chord_tension
from verification.builders.user_path import G, level_cable_text
from verification.references.dynamics import level_cable_tension

W = 10.0 * G   # N/m, the cable's weight in air (standard gravity)


def _cable(span: float, top_y: float = 0.0) -> str:
    """100 m of cable (EI = 0, 10 kg/m, EA = 1e9 N) in air from the origin to (span, top_y)."""
    text = level_cable_text(100.0, span, 1.0e9, 10.0)
    return text.replace(f"[ends.top]\nx = {span!r}\ny = 0.0", f"[ends.top]\nx = {span!r}\ny = {top_y!r}")


def test_a_cable_a_tenth_of_a_percent_longer_than_its_chord_solves_to_the_elastic_catenary():
    span = (1.0 - TAUT_FRACTION) * 100.0     # the edge of the straight guess
    with warnings.catch_warnings():
        warnings.simplefilter("error")       # no NumPy warning on the way either
        sol = analysis.solve_scene(analysis.parse_scene(_cable(span), "taut.toml"))
    assert sol.result.success, sol.result.message
    H = level_cable_tension(100.0, span, 1.0e9, W)
    at = sol.at([0.0, 50.0, 100.0])
    # the solver's tolerance 1e-6 on T's scale; the catenary's root to 1e-14
    assert at["T"][1] == pytest.approx(H, rel=1e-6)
    assert at["T"][0] == pytest.approx(math.hypot(H, W * 50.0), rel=1e-6)
    assert at["T"][2] == pytest.approx(at["T"][0], rel=1e-6)


def test_the_straight_guess_tension_is_the_shallow_parabolas():
    """Its root satisfies the parabola's length relation, grows as the chord shortens, and without a
    load across the chord is the stretch alone (zero for a chord shorter than the cable)."""
    L, EA, w = 100.0, 1.0e9, W
    tensions = []
    for chord in (99.0, 99.9, 99.99, 100.0, 100.01):
        H = sagged_chord_tension(L, chord, EA, w)
        assert L * (1 + H / EA) - chord == pytest.approx(w ** 2 * chord ** 3 / (24 * H ** 2), rel=1e-8)
        tensions.append(H)
    assert np.all(np.diff(tensions) > 0), tensions
    assert sagged_chord_tension(L, 99.0, EA, 0.0) == 0.0
    assert sagged_chord_tension(L, 100.01, EA, 0.0) == pytest.approx(EA * 1e-4, rel=1e-9)


def test_a_slack_cable_between_ends_above_one_another_says_it_folds():
    """90 m apart vertically, 100 m long: the slack doubles back below the lower end where T = 0; the
    failed solve says so in its warnings (and prints no NumPy warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sol = analysis.solve_scene(analysis.parse_scene(_cable(0.0, 90.0), "vertical.toml"))
    assert not sol.result.success
    found = [w for w in sol.summary["warnings"] if "hangs between ends above one another, 90 m apart" in w]
    assert len(found) == 1 and "\n" not in found[0], sol.summary["warnings"]
