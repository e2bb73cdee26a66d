"""Scenes of the time-domain cases, simulated by the code ``riser simulate`` runs.

Every run is :func:`analysis.simulate_scene` on scene TOML text, as ``riser
simulate SCENE.toml`` does (a scene that reads a time-series CSV is written with
it to a temporary folder and read back by :func:`analysis.load_scene`), except
:func:`bar_fixed_steps`, which integrates the same scene's dynamic problem
(:func:`analysis.dynamic_setup`) with fixed steps to isolate the scheme's
numerical dissipation from the step-size control.  Runs are cached per
process: the cases share them.

The scenes (SI units):

* the **taut bar** (:data:`BAR`): :func:`verification.builders.user_path.string_text`,
  a tube pinned at both ends and stretched to T0 = EA stretch/L in air with
  negligible gravity (1e-6 m/s^2: m g L = 0.01 N beside T0 = 1e4 N).  Its top is
  driven upwards with the ramped velocity step of :data:`STEP`
  (:func:`verification.references.waves.ramped_step_velocity`), given as the
  time series of its heave (``[dynamics.top_motion] time_series``, sampled at
  :data:`SERIES_STEP`; the scene's cubic spline through it reproduces the
  velocity to 2e-6 of v).  On the straight bar the riser equations are the
  wave equation (seed II.1, II.9, II.13, II.40; :mod:`verification.references.waves`);
  the ramp t_r = 0.04 s spreads the front over c t_r = 40 m = 8 intervals of
  the statics' 5 m mesh (20 intervals; 20 of the 2 m intervals ``riser simulate``
  cuts them to by default, L / 50), which the default order-4 collocation
  resolves: its phase error per interval is ~ (k h)^4/720 = 3e-5 at the ramp's
  wavenumber k = pi/(c t_r);
* the **steel catenary riser** of ``scenes/steel_catenary_riser.toml`` with the
  top surging (:data:`SURGE`): in its planar model; in the 3-D model about its
  planar statics, which a planar scene gets when its motion leaves the plane
  (scenes/README.md), here by a sway of :data:`SWAY_3D` (a tiny out-of-plane
  motion: its effect on the tension is second order in it, (1e-6 m / 2 m)^2 ~
  1e-13 relative, and the out-of-plane states it excites stay below the step
  control's same-unit floor, 1e-6 of the in-plane ones, so they do not choose
  the steps); and rotated about the vertical y by :data:`ROTATION_DEG` (the top
  end, the surge and a current, when there is one, turned from x towards z).
"""
from __future__ import annotations

import dataclasses
import functools
import math
import tempfile
from pathlib import Path

import numpy as np

import analysis
from solvers.dynamics import integrate

from ..records import ROOT
from ..references import waves as ref
from .user_path import string_text

# --------------------------------------------------------------------------- #
# the taut bar                                                                #
# --------------------------------------------------------------------------- #
#: The bar (SI): L [m], EA [N], EI [N m^2] (negligible: the bar's axial waves do not bend it),
#: mass [kg/m], stretch [m] (T0 = EA stretch/L = 1e4 N): c = sqrt(EA/m) = 1000 m/s, L/c = 0.1 s.
BAR = dict(L=100.0, EA=1.0e8, EI=1.0, mass=100.0, stretch=0.01)
#: The top's velocity step (SI): v [m/s] and its ramp t_r [s]: the tension step m c v = 1e4 N.
STEP = dict(v=0.1, ramp=0.04)
#: Simulated time (s): the front reaches the bottom at L/c = 0.1 s, comes back to mid-length
#: at 1.5 L/c, to the top at 2 L/c; 0.25 s leaves a plateau of the doubled tension at the bottom.
BAR_DURATION = 0.25
#: Output interval (s): 400 outputs over the ramp; the half-height crossings are interpolated
#: between them at the front's inflection point, where a linear interpolant's error is O(dt^3).
BAR_OUTPUT_INTERVAL = 1e-4
#: Spacing of the rows of the heave time series (s): t_r/40.
SERIES_STEP = STEP["ramp"] / 40.0
#: Fixed step of :func:`bar_fixed_steps` (s): the size of the adaptive run's steps on this
#: scene (up to 1.9 ms at the default tol), so that the highest modes of the mesh have
#: dt omega >> 1 and the scheme's numerical dissipation decides their ringing.
FIXED_STEP = 1e-3


def wave_speed() -> float:
    """c = sqrt(EA/m) of the bar (m/s)."""
    return math.sqrt(BAR["EA"] / BAR["mass"])


def tension_step() -> float:
    """m c v (N): the tension step of the velocity step v."""
    return BAR["mass"] * wave_speed() * STEP["v"]


def bar_series_text() -> str:
    """The heave time series of the top, ``t,heave`` rows (s, m) from 0 to past the end of the run."""
    t = np.arange(0.0, BAR_DURATION + 0.02 + 0.5 * SERIES_STEP, SERIES_STEP)
    x = ref.ramped_step_position(t, STEP["v"], STEP["ramp"])
    return "t,heave\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, x))


def bar_text(rho_inf: float) -> str:
    """The bar's scene with the velocity step (series file ``top_velocity_step.csv``) and rho_inf."""
    b = BAR
    return string_text(b["L"], b["EA"], b["EI"], b["mass"], b["stretch"]) + f"""
[dynamics]
duration = {BAR_DURATION!r}
output_interval = {BAR_OUTPUT_INTERVAL!r}
rho_inf = {float(rho_inf)!r}
[dynamics.top_motion]
time_series = "top_velocity_step.csv"
"""


def _with_bar_files(rho_inf: float, run):
    with tempfile.TemporaryDirectory(prefix="riser-time-domain-") as folder:
        path = Path(folder) / "taut_bar.toml"
        path.write_text(bar_text(rho_inf), encoding="utf-8")
        (Path(folder) / "top_velocity_step.csv").write_text(bar_series_text(), encoding="utf-8")
        return run(analysis.load_scene(path))


@functools.lru_cache(maxsize=None)
def simulate_bar(rho_inf: float):
    """``riser simulate`` of the bar with the velocity step: the :class:`analysis.SceneSimulation`."""
    return _with_bar_files(rho_inf, analysis.simulate_scene)


@dataclasses.dataclass(frozen=True)
class FixedStepRun:
    """The bar integrated with fixed steps: the tension T at the points s (P,) at every step
    (``step_times`` (K,), ``step_T`` (K, P)) with its rate dT/dt as the scheme carries it
    (``step_rate_T``), and at the output times (``times``, ``T``: cubic Hermite between steps, as
    ``riser simulate`` writes them); the integrator's status."""

    rho_inf: float
    dt: float
    s: np.ndarray
    step_times: np.ndarray
    step_T: np.ndarray
    step_rate_T: np.ndarray
    times: np.ndarray
    T: np.ndarray
    success: bool
    message: str


@functools.lru_cache(maxsize=1)
def _bar_setup():
    """The fixed-step study's set-up: on the statics' own mesh (``max_interval`` None), whose long
    intervals carry modes that the fixed step does not resolve -- the ones whose ringing shows
    each rho_inf's dissipation; ``riser simulate``'s runs (:func:`simulate_bar`) take the scene's
    default mesh, its intervals cut to L / 50."""
    def build(scene):
        statics = analysis.solve_scene(scene)
        settings = dataclasses.replace(analysis.simulation_settings(scene), max_interval=None)
        return analysis.dynamic_setup(scene, statics, settings), settings
    return _with_bar_files(0.5, build)


@functools.lru_cache(maxsize=None)
def bar_fixed_steps(rho_inf: float, dt: float = FIXED_STEP, duration: float = 0.15) -> FixedStepRun:
    """The bar's dynamic problem (:func:`analysis.dynamic_setup`, the set-up ``riser simulate`` integrates)
    by :func:`solvers.dynamics.integrate` with the fixed step ``dt`` (s) to ``duration`` (s)."""
    setup, settings = _bar_setup()
    iT = setup.module.STATE_INDEX["T"]
    steps, outputs = [], []
    r = integrate(setup.problem, setup.mesh, setup.w0, duration, order=settings.order, rho_inf=rho_inf, dt=dt,
                  adaptive=False, settle=setup.at_rest, error_floor=setup.error_floor,
                  output_times=np.arange(0.0, duration + 0.5 * BAR_OUTPUT_INTERVAL, BAR_OUTPUT_INTERVAL),
                  observer=lambda t, w, v: outputs.append((t, w[iT].copy())),
                  step_observer=lambda t, w, v: steps.append((t, w[iT].copy(), v[iT].copy())))
    first = outputs[0]
    return FixedStepRun(rho_inf, dt, r.s, np.array([first[0]] + [x[0] for x in steps]),
                        np.array([first[1]] + [x[1] for x in steps]),
                        np.array([np.zeros_like(first[1])] + [x[2] for x in steps]),
                        np.array([x[0] for x in outputs]), np.array([x[1] for x in outputs]), r.success, r.message)


def point_index(s: np.ndarray, where: float) -> int:
    """The output point nearest s = ``where`` (the last of a join's two)."""
    d = np.abs(np.asarray(s) - where)
    return int(np.flatnonzero(d == d.min())[-1])


def crossing_time(t: np.ndarray, y: np.ndarray, level: float, after: float = 0.0) -> float:
    """The first time after ``after`` at which y rises through ``level`` (linear between outputs); nan if never."""
    t, y = np.asarray(t), np.asarray(y)
    above = np.flatnonzero((y >= level) & (t > after))
    if not len(above) or above[0] == 0:
        return math.nan
    i = int(above[0])
    return float(t[i - 1] + (level - y[i - 1]) * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))


# --------------------------------------------------------------------------- #
# the steel catenary riser                                                    #
# --------------------------------------------------------------------------- #
SCR_FILE = ROOT / "scenes" / "steel_catenary_riser.toml"
#: The top's surge (SI): amplitude [m], period [s], ramp [s]; simulated duration and output interval [s].
SURGE = dict(amplitude=2.0, period=8.0, ramp=4.0, duration=4.0, output_interval=0.1)
#: The sway (m) that makes the planar scene run the 3-D model (module docstring).
SWAY_3D = 1e-6
#: The rotation about the vertical (deg, from x towards z): away from 0, and from 90, where a
#: tangent along z is the Euler-angle singularity theta = -90 deg (the touchdown's tangent is
#: horizontal: at 35 deg its theta is -35 deg).
ROTATION_DEG = 35.0
#: The current of the rotated comparison: [[depth (m), speed (m/s)], ...], flowing along the
#: (turned) surge direction.
CURRENT_PROFILE = ((0.0, 0.5), (1000.0, 0.2))
#: The SCR's hang-off (m): the scene's ends.top x (the statics' plane is x-y).
SCR_TOP_X = 1200.0


def scr_text(harmonics, tol: float, current_deg: float | None = None) -> str:
    """The SCR scene with a [dynamics] table: ``harmonics`` ((dof, amplitude m), ...) at the surge's period,
    ramp and duration, the time tolerance ``tol``; with the current of CURRENT_PROFILE towards
    ``current_deg`` (deg from x towards z) when given."""
    text = SCR_FILE.read_text(encoding="utf-8")
    if current_deg is not None:
        profile = ", ".join(f"[{d!r}, {u!r}]" for d, u in CURRENT_PROFILE)
        current = f"[environment.current]\ndirection_deg = {float(current_deg)!r}\nprofile = [{profile}]\n\n"
        if "[environment.seabed]" not in text:
            raise ValueError(f"{SCR_FILE}: expected an [environment.seabed] table to put the current before")
        text = text.replace("[environment.seabed]", current + "[environment.seabed]", 1)
    s = SURGE
    rows = "".join(f'[[dynamics.top_motion.harmonics]]\ndof = "{dof}"\namplitude = {float(a)!r}\n'
                   f'period = {s["period"]!r}\n' for dof, a in harmonics)
    return text + f"""
[dynamics]
duration = {s["duration"]!r}
output_interval = {s["output_interval"]!r}
tol = {float(tol)!r}
[dynamics.top_motion]
ramp = {s["ramp"]!r}
{rows}"""


def scr_scene(kind: str, tol: float, current: bool = False):
    """The SCR scene of one kind: ``"planar"`` (surge), ``"3d"`` (surge and the sway SWAY_3D) or
    ``"rotated"`` (turned by ROTATION_DEG about y: the top at R (x, 0), the surge's components
    along x and z), with or without the current (turned with the rest)."""
    a = SURGE["amplitude"]
    angle = math.radians(ROTATION_DEG)
    if kind == "planar":
        harmonics, deg = [("surge", a)], 0.0
    elif kind == "3d":
        harmonics, deg = [("surge", a), ("sway", SWAY_3D)], 0.0
    elif kind == "rotated":
        harmonics, deg = [("surge", a * math.cos(angle)), ("sway", a * math.sin(angle))], ROTATION_DEG
    else:
        raise ValueError(f"kind: expected 'planar', '3d' or 'rotated', got {kind!r}")
    scene = analysis.parse_scene(scr_text(harmonics, tol, deg if current else None), str(SCR_FILE))
    if kind == "rotated":
        scene = analysis.scene_with_value(scene, "ends.top.x", SCR_TOP_X * math.cos(angle))
        scene = analysis.scene_with_value(scene, "ends.top.z", SCR_TOP_X * math.sin(angle))
    return scene


#: The current's direction (deg from x towards z) of the quarter-turn pair: across the riser's plane,
#: so that both scenes are 3-D.
QUARTER_TURN_CURRENT_DEG = 30.0


def quarter_turn_texts(tol: float) -> tuple[str, str]:
    """The SCR surging in a current at :data:`QUARTER_TURN_CURRENT_DEG`, laid along x, and the same riser
    turned 90 deg about the vertical -- laid along z (its hang-off at z = 1200 m), swaying, the current
    90 deg on -- which the analyses solve turned back a quarter turn (:mod:`analysis.plan_turn`): scene
    texts at the time tolerance ``tol``."""
    along_x = scr_text([("surge", SURGE["amplitude"])], tol, QUARTER_TURN_CURRENT_DEG)
    along_z = scr_text([("sway", SURGE["amplitude"])], tol, QUARTER_TURN_CURRENT_DEG + 90.0)
    hang_off = f"x = {SCR_TOP_X!r}\ny = 980.0\nz = 0.0"
    if hang_off not in along_z:
        raise ValueError(f"{SCR_FILE}: expected the hang-off at x = {SCR_TOP_X:g}, y = 980, z = 0")
    return along_x, along_z.replace(hang_off, f"x = 0.0\ny = 980.0\nz = {SCR_TOP_X!r}", 1)


def run_warnings(*sims) -> list[str]:
    """The warnings ``riser simulate`` prints for the runs ``sims`` (each an
    :class:`analysis.SceneSimulation`), each text once, in order: what a case's record keeps
    (``details["warnings"]``) so that the report shows a run outside the model beside its result."""
    out: list[str] = []
    for sim in sims:
        out.extend(w for w in analysis.simulation_summary(sim)["warnings"] if w not in out)
    return out


@functools.lru_cache(maxsize=None)
def simulate_scr(kind: str, tol: float, current: bool = False):
    """``riser simulate`` of :func:`scr_scene`: the :class:`analysis.SceneSimulation`."""
    return analysis.simulate_scene(scr_scene(kind, tol, current))
