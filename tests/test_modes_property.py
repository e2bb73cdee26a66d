"""``analysis.scene_modes`` on random valid scenes: modes, or a status with a one-line reason, never a traceback.

The scenes are the steel catenary (planar, touching down, here in a current along x whose
deepest point is the seabed's depth, so that a profile crossing meets the touchdown) and the
top-tensioned riser in its sheared current (3-D), each varied through its key paths
(:func:`analysis.key_path`, :func:`analysis.scene_with_value`): the current profile's depths
and speed, the water depth and the height of the anchor above the seabed, the contents'
density and the top position.  The values include the edges where joins of the linear problem
coincide (a profile depth at the seabed's depth or at the top end's depth).  A variation the
scene does not accept is a SceneError (one line), which is what the reader is for.

All randomness is hypothesis with ``derandomize=True``; a handful of examples at a fixed small
degree (16 per segment, no error estimate) keeps the test under a minute.
"""
from __future__ import annotations

import functools

from hypothesis import HealthCheck, given, settings, strategies as st

import analysis
from examples import scene_file

DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=6, database=None,
                         suppress_health_check=[HealthCheck.too_slow])

#: A fixed small degree and few modes: the property is about the stages' failures, not accuracy.
DEGREE = 16

N_MODES = 3

#: The steel catenary in a current along x, three profile points, the deepest at the seabed's
#: depth (1000 m): the profile crossing there is the touchdown point.
SCR_CURRENT = """
[environment.current]
profile = [[0.0, 1.0], [500.0, 0.6], [1000.0, 0.2]]
"""


@functools.lru_cache(maxsize=None)
def base_scene(name: str) -> analysis.Scene:
    """The example scene ``name`` (the steel catenary with :data:`SCR_CURRENT` added)."""
    path = scene_file(name)
    text = path.read_text(encoding="utf-8")
    if name == "steel_catenary_riser":
        text = text.replace("[environment.seabed]", SCR_CURRENT.strip() + "\n\n[environment.seabed]")
    return analysis.parse_scene(text, str(path))


def _values(edges, lo, hi):
    """Edge values (where joins meet) or any value in [lo, hi]."""
    return st.one_of(st.sampled_from(edges), st.floats(lo, hi, allow_nan=False))


#: Per scene: key path -> strategy of its value (SI units, as in the scene files).
VARIATIONS = {
    "steel_catenary_riser": {
        "environment.current.profile[1][0]": _values([20.0, 999.0, 1000.0], 1.0, 999.0),
        "environment.current.profile[2][0]": _values([1000.0, 1000.5, 980.0], 600.0, 1200.0),
        "environment.current.speed": _values([0.0, 1e-9], 0.0, 1.5),
        "environment.water_depth": _values([1000.0, 980.0], 1000.0, 1050.0),
        "environment.bottom_height_above_seabed": _values([0.0], 0.0, 2.0),
        "contents.density": _values([0.0, 1025.0], 0.0, 1200.0),
        "ends.top.x": _values([1200.0], 1100.0, 1300.0),
        "ends.top.y": _values([980.0], 950.0, 995.0),
    },
    "top_tensioned_sheared_current": {
        "environment.current.profile[1][0]": _values([1.0, 49.0], 1.0, 199.0),
        "environment.current.profile[4][0]": _values([1200.0, 1199.9], 600.0, 1300.0),
        "environment.current.speed": _values([0.0], 0.0, 2.0),
        "environment.water_depth": _values([1200.0, 1220.0], 1200.0, 1300.0),
        "contents.density": _values([0.0], 0.0, 1200.0),
        "ends.top.vessel_offset.x": _values([0.0], -40.0, 40.0),
    },
}


@st.composite
def varied_scenes(draw):
    """(scene name, [(key, value)], options of scene_modes)."""
    name = draw(st.sampled_from(sorted(VARIATIONS)))
    keys = draw(st.lists(st.sampled_from(sorted(VARIATIONS[name])), min_size=1, max_size=3, unique=True))
    changes = [(k, draw(VARIATIONS[name][k])) for k in keys]
    options = {"undamped": draw(st.booleans()),
               "out_of_plane": name == "steel_catenary_riser" and draw(st.booleans())}
    return name, changes, options


def _apply(name: str, changes) -> analysis.Scene:
    scene = base_scene(name)
    for key, value in changes:
        scene = analysis.scene_with_value(scene, analysis.key_path(scene, key), value)
    return scene


def _check_outcome(result) -> None:
    """Modes, or a status and a one-line message saying why not."""
    assert isinstance(result.message, str) and result.message and "\n" not in result.message
    if result.success:
        assert len(result.modes) == N_MODES
        assert all(m.period > 0.0 for m in result.modes)
    else:
        assert result.status != analysis.ModesStatus.SOLVED


def test_the_base_scenes_give_modes():
    """The two starting points themselves (the catenary's profile meets its touchdown)."""
    for name in VARIATIONS:
        r = analysis.scene_modes(base_scene(name), n_modes=N_MODES, degree=DEGREE, estimate_error=False)
        assert r.success, r.message


@DETERMINISTIC
@given(varied_scenes())
def test_scene_modes_gives_modes_or_a_one_line_reason(case):
    name, changes, options = case
    try:
        scene = _apply(name, changes)
        result = analysis.scene_modes(scene, n_modes=N_MODES, degree=DEGREE, estimate_error=False, **options)
    except analysis.SceneError as exc:  # a variation the scene (or the 3-D model of it) does not accept
        assert "\n" not in str(exc)
        return
    _check_outcome(result)
    if result.undamped is not None:
        _check_outcome(result.undamped)
