"""The linear response of a riser to a small regular wave: the modes' linear problem driven at the wave's frequency.

:func:`wave_response` is the frequency-domain twin of ``riser simulate`` in a regular sea
(II.112 about the static state, II.14):

1. the statics (:func:`analysis.statics.solve_scene`);
2. the linear problem about it (:func:`analysis.linearise.linear_problem`, as ``riser modes``
   builds it: the same segments, end conditions, added mass and structural damping) of the
   dynamic variant with the wave loads (``waves=True``: the variant ``riser simulate`` integrates
   in a sea), at still water;
3. the load: the Morison inertia load of the wave (Froude-Krylov and added mass,
   rho_w (1 + C_a) (pi D_m^2 / 4) times the normal part of the water's local acceleration,
   :mod:`derivation.wave_loads`) at the static position, linear in the wave height.  Its
   complex amplitude A(s) (A_f(t) = Re[A e^{i omega t}]) comes from the linear Airy kinematics
   (``generated.waves``) at the static positions, unstretched (the load is linear: Wheeler's
   zeta' = h (zeta - eta)/(h + eta) moves the point by O(eta), a second-order change), and enters
   the rows as g = f(s, w0; A_f = A) - f(s, w0; A_f = 0), f the generated right-hand side (exact:
   f is linear in A_f);
4. the steady harmonic response w1(s) of w1_s = J w1 + i omega A w1 + g
   (:func:`solvers.modes.harmonic_response`) at a Chebyshev degree raised until w1 changes by
   less than ``rtol`` (relative to its largest displacement) from n to n + n/2.

What the linearisation leaves out, each second order in the wave height H or zero here:
the drag (1/2 rho C_D D |u| u has no first-order part about still water: the case it serves is
drag-free), the change of the kinematics with the riser's displacement and with the surface's
position (Wheeler), the change of the load's normal with the riser's slope (A_f times phi1),
and the convective acceleration (not in the model, scenes/README.md).  A current would make
the drag first order (its linearisation about the current's relative velocity) and is refused.

Units SI: s in m, omega in rad/s, displacements in m, forces in N.
"""
from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from generated import waves as gw
from solvers import modes as md

from .linearise import linear_problem
from .messages import SceneError
from .scene import Scene
from .setup import build_problem, surface_pieces
from .statics import SceneSolution, solve_scene
from .waves import wave_components

#: Chebyshev degree per segment the adaptive resolution starts from, and the most it goes to
#: (those of ``riser modes``: analysis.modes.START_DEGREE, MAX_DEGREE).
START_DEGREE = 24
MAX_DEGREE = 240
#: Default target of the adaptive degree: the response changes by less than this (relative to its
#: largest displacement) from n to n + n/2.  1e-8 is far below the 1 % the verification asks and
#: above the solve's round-off (~1e-12 of the equilibrated system).
RTOL_DEFAULT = 1e-8
#: Points on which the adaptive degree's change is measured (per riser).
CHECK_POINTS = 401

_ACCELERATIONS = ("A_fx", "A_fy", "A_fz")


def _refusal(scene: Scene, static: SceneSolution) -> str | None:
    """Why the scene has no linear wave response here (one line), or None."""
    waves = scene.environment.waves
    if waves is None:
        return "the linear wave response needs [environment.waves]"
    if waves.kind != "regular":
        return "environment.waves: the linear response is at one frequency: give a regular wave (height, period)"
    if not waves.loads_on_riser:
        return "environment.waves.loads_on_riser = false: no wave loads on the riser to respond to"
    cur = scene.environment.current
    if cur is not None and not cur.is_zero:
        return ("environment.current: the drag on the current plus the wave is linear in the wave only about the "
                "current's relative velocity, which this linearisation (about still water) does not take")
    if any(piece.side == "above" for piece in surface_pieces(scene, static.setup.s_surface)):
        return "part of the riser is above the mean sea surface: the linear wave load is taken under the mean level"
    return None


def _complex_amplitudes(sea, points: np.ndarray) -> np.ndarray:
    """A (3, P) complex with A_f(t) = Re[A e^{i omega t}] at ``points`` (3, P), the unstretched Airy
    acceleration of the single component of ``sea``, its elevation read as zeta' = min(zeta, 0).

    f(t) = Re[F e^{i omega t}] = Re F cos omega t - Im F sin omega t, so F = f(0) - i f(T/4).
    """
    x, y, z = points
    zeta = np.minimum(y - sea.mean_level, 0.0)
    omega = float(sea.omega[0])
    cols = [c[:, None] for c in (sea.amplitude, sea.omega, sea.k, sea.direction, sea.phase)]

    def acceleration(t):
        parts = gw.kinematics(x[None, :], zeta[None, :], z[None, :], t, *cols, sea.depth, sea.gravity)
        return np.array([np.sum(parts[3 + i], axis=0) for i in range(3)])

    return acceleration(0.0) - 1j * acceleration(0.5 * math.pi / omega)


def _forcing(problem: md.LinearProblem, sea):
    """g per segment (callables s (M,) -> (N, M) complex): the rows' response to the wave's A_f."""
    mod = problem.module
    st = mod.STATE_INDEX
    names = [n for n in _ACCELERATIONS if n in mod.PARAMS]

    def for_segment(k):
        def g(s):
            s = np.atleast_1d(np.asarray(s, dtype=float))
            w0 = np.asarray(problem.static[k](s), dtype=float)
            points = np.array([w0[st[c]] if c in st else np.zeros(s.size) for c in "xyz"])
            amp = _complex_amplitudes(sea, points)
            p = problem.params_at(k, s)
            still = {**p, **{n: np.zeros(s.size) for n in names}}
            base = mod.rhs(s, w0, still)
            out = np.zeros((len(mod.STATES), s.size), dtype=complex)
            for part, unit in ((np.real, 1.0), (np.imag, 1j)):
                loaded = {**still, **{n: part(amp["xyz".index(n[-1])]) for n in names}}
                out += unit * (mod.rhs(s, w0, loaded) - base)
            return out
        return g

    return [for_segment(k) for k in range(len(problem.segments))]


@dataclasses.dataclass
class SceneWaveResponse:
    """The steady linear response of a scene to its regular wave.

    Attributes
    ----------
    scene : Scene
    static : SceneSolution
    problem : LinearProblem
        The linear problem (variant with the wave loads, at still water).
    response : HarmonicResponse
        At the final degree; w(s, t) = w0(s) + Re[w1(s) e^{i omega t}].
    omega : float
        The wave's circular frequency [rad/s].
    degree : int
    degree_change : float
        max |x1(n) - x1(n + n/2)| / max |x1| over the riser: the error estimate of the degree.
    info : dict
        Variant, joins, the degrees tried and their changes, the wave, timings.
    """

    scene: Scene
    static: SceneSolution
    problem: md.LinearProblem
    response: md.HarmonicResponse
    omega: float
    degree: int
    degree_change: float
    info: dict

    @property
    def period(self) -> float:
        return 2.0 * math.pi / self.omega

    def states(self, s: np.ndarray) -> np.ndarray:
        """w1 (N, M) complex at s (M,) [m], in the variant's STATES."""
        return self.response.states(s)

    def amplitude(self, name: str, s: np.ndarray) -> np.ndarray:
        """|w1| of the state ``name`` at s (M,) [m]: the steady amplitude (its unit)."""
        return np.abs(self.states(s)[self.problem.module.STATE_INDEX[name]])

    def series(self, name: str, s: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Re[w1_name(s) e^{i omega t}] (K, M): the dynamic part of the state ``name`` at times t (K,)."""
        w1 = self.states(s)[self.problem.module.STATE_INDEX[name]]
        return np.real(w1[None, :] * np.exp(1j * self.omega * np.asarray(t, dtype=float))[:, None])


def _change(a: md.HarmonicResponse, b: md.HarmonicResponse, s: np.ndarray) -> float:
    """max |x1_a - x1_b| / max |x1_b| on s: the relative change of the displacement between two degrees."""
    da, db = a.displacement(s), b.displacement(s)
    return float(np.max(np.abs(da - db)) / max(float(np.max(np.abs(db))), 1e-300))


def wave_response(scene: Scene, static: SceneSolution | None = None, degree: int | None = None,
                  rtol: float = RTOL_DEFAULT) -> SceneWaveResponse:
    """The steady linear response of ``scene`` to its regular wave (module docstring).

    Parameters
    ----------
    scene : Scene
        With a regular ``[environment.waves]``, no current, the riser under the mean level.
    static : SceneSolution, optional
        A solved static state of ``scene`` (default: solved here).
    degree : int, optional
        Chebyshev degree per segment; default adaptive from :data:`START_DEGREE` (times 1.5) until
        the displacement changes by less than ``rtol`` to the next degree, at most :data:`MAX_DEGREE`.
    rtol : float

    Returns
    -------
    SceneWaveResponse

    Raises
    ------
    SceneError
        One line: no regular wave, a current, a riser above the mean level, statics that fail,
        or a wave frequency at an undamped natural frequency.
    """
    started = time.perf_counter()
    # in the scene's own axes (not turned, analysis.plan_turn): the response's displacements are read
    # in them, and the sea's components with them
    static = static or solve_scene(scene, setup=build_problem(scene))
    if not static.result.success:
        raise SceneError(f"{scene.path}: statics did not converge ({static.result.message}): no linear response")
    why = _refusal(scene, static)
    if why is not None:
        raise SceneError(f"{scene.path}: {why}")
    from .simulation import waves_leave_plane
    sea = wave_components(scene)
    problem, info = linear_problem(static, out_of_plane=waves_leave_plane(scene), waves=True)
    forcing = _forcing(problem, sea)
    omega = float(sea.omega[0])
    s_check = np.linspace(0.0, scene.length, CHECK_POINTS)

    def solve(n):
        try:
            return md.harmonic_response(problem, omega, forcing, n=n)
        except ValueError as exc:
            raise SceneError(f"{scene.path}: environment.waves.period: {exc}") from None

    n = degree or START_DEGREE
    current = solve(n)
    history = []
    while True:
        n2 = int(math.ceil(1.5 * n))
        finer = solve(n2)
        change = _change(current, finer, s_check)
        history.append({"degree": n, "check_degree": n2, "max_rel_change": change})
        if degree is not None or change <= rtol or math.ceil(1.5 * n2) > MAX_DEGREE:
            break
        n, current = n2, finer
    info.update(degree=n, resolution=history, rtol=rtol, wave=sea.describe(), omega=omega,
                residual=current.residual, wall_time_s=time.perf_counter() - started)
    return SceneWaveResponse(scene=scene, static=static, problem=problem, response=current, omega=omega,
                             degree=n, degree_change=history[-1]["max_rel_change"], info=info)
