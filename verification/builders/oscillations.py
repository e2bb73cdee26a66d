r"""A scene started in one of its linear modes and integrated in time (seed II.112, II.120, II.15, II.16).

``riser modes`` linearises the dynamic variant about the static state w0(s):
w = w0 + w1(s) e^{lambda t} with w1_s = J w1 + lambda A w1 (II.112 about II.16; the
planar system II.120).  A small motion of the nonlinear system started on that
mode,

    W(s, 0) = W_rest(s) + eps Re w1(s),        dW/dt(s, 0) = eps Re(lambda w1(s)),

stays eps Re(w1 e^{lambda t}) up to O(eps^2): the time-domain solver
(:func:`solvers.dynamics.integrate`, generalised-alpha in t on the statics'
Lobatto collocation in s) must then oscillate with the mode's period 2 pi / Im lambda,
grow or decay at its rate Re lambda, and keep its shape.  :func:`free_oscillation`
runs that experiment through the code ``riser simulate`` runs: the scene's statics
(:func:`analysis.solve_scene`), its modes (:func:`analysis.scene_modes`, the same
generated dynamic variant, segments and linearised end conditions), the dynamic problem
of the scene (:func:`analysis.dynamic_setup`) and :func:`solvers.dynamics.integrate` with
the scene's ``[dynamics]`` settings (order, tol, rho_inf, output interval, error floors).

Two details of the start (II.16):

* W_rest is the static state settled on the time solver's mesh and order
  (:func:`rest_state`): the statics' solution interpolated is an equilibrium of the
  statics' own discretisation, and on another order it is off by that
  discretisation's error, which would read as a constant offset of the motion;
* the seeded state is settled again with its rates held (``settle`` of
  :func:`~solvers.dynamics.integrate`, with the end conditions of the riser held at
  rest, ``DynamicSetup.at_rest``): the mode, a Chebyshev polynomial of ``riser modes``,
  becomes an exact solution of the step equations at t = 0, so the run does not start
  with a transient of the collocation's own (unresolved) modes.

Measurements on the modal coordinate q(t) = d(t) . r / (r . r), with d(t) the
displacements (x, y[, z]) from W_rest at the collocation points and r = Re of the mode's
(:func:`modal_coordinate`): for a motion eps Re(c w1 e^{lambda t}) it is
exactly Re(C e^{lambda t}), whose zeros are spaced by pi / Im lambda
(:func:`zero_crossings`, :func:`period_from_crossings`) and whose extremes of |q| by the
same, in the ratio e^{Re lambda pi / Im lambda} (:func:`envelope_peaks`, :func:`growth_rate`).
The shape is identified from the whole run by least squares, d(t) ~ Re(D e^{lambda t})
(:func:`identified_shape`), and compared with the mode by the modal assurance criterion
(:func:`mac`).  :func:`scheme_error` is what the time scheme alone does to lambda at the
steps taken: the principal root mu of its amplification matrix on W' = lambda W
(:func:`solvers.dynamics.amplification_matrix`), sum log mu(lambda h_k) / sum h_k.

Units SI: s in m, t in s, lambda in 1/s, displacements in m.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

import analysis
from analysis.linearise import POSITIONS
from analysis.simulation import output_times
from solvers.dynamics import DynamicResult, DynamicStatus, GeneralizedAlpha, amplification_matrix, integrate


# --------------------------------------------------------------------------- #
# scenes                                                                      #
# --------------------------------------------------------------------------- #
def with_dynamics(text: str, **keys) -> str:
    """The scene text with a ``[dynamics]`` table of ``keys`` (scenes/README.md: tol, rho_inf, order ...)."""
    rows = "".join(f"{k} = {v!r}\n" for k, v in keys.items())
    return f"{text}\n[dynamics]\n{rows}"


# --------------------------------------------------------------------------- #
# the experiment                                                              #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass
class FreeOscillation:
    """A free oscillation started in one mode (see the module docstring).

    Attributes
    ----------
    scene : Scene
    modes : SceneModes
        ``riser modes`` of the scene.
    mode : int
        0-based index in ``modes.modes`` of the seeded mode.
    eigenvalue : complex
        Its lambda [1/s].
    amplitude : float
        eps [m]: the mode is normalised to max |dr| = 1 m, so eps is its largest displacement.
    setup : DynamicSetup
    settings : SimulationSettings
    result : DynamicResult
    times : ndarray, shape (K,)
        Output times [s].
    s : ndarray, shape (P,)
        The collocation points [m] (segment joins twice).
    displacement : ndarray, shape (K, D)
        d(t): x, y[, z] minus W_rest's at the collocation points, flattened (D = dim P).
    shape : ndarray, shape (D,) complex
        The mode's displacements at the same points, flattened like ``displacement``.
    q : ndarray, shape (K,)
        The modal coordinate (:func:`modal_coordinate`) [m].
    """

    scene: object
    modes: object
    mode: int
    eigenvalue: complex
    amplitude: float
    setup: object
    settings: object
    result: DynamicResult
    times: np.ndarray
    s: np.ndarray
    displacement: np.ndarray
    shape: np.ndarray
    q: np.ndarray

    @property
    def period(self) -> float:
        """The mode's period 2 pi / Im lambda [s], as ``riser modes`` prints it."""
        return self.modes.modes[self.mode].period

    @property
    def steps(self) -> np.ndarray:
        """The accepted time steps h_k [s], shape (steps,)."""
        return np.array([h["dt"] for h in self.result.step_history])


def least_stable(modes) -> int:
    """Index in ``modes.modes`` of the eigenvalue of largest Re lambda."""
    return int(np.argmax([m.eigenvalue.real for m in modes.modes]))


def rest_state(setup, mesh, order: int) -> tuple[np.ndarray, np.ndarray]:
    """The static state settled on ``mesh`` at collocation ``order`` (II.16 with the rates zero), shape (N, P),
    and the collocation points s (P,) [m] (segment joins twice).

    The settle of :func:`solvers.dynamics.integrate` alone (no step is taken), with the end
    conditions of the riser held at rest (``setup.at_rest``).
    """
    run = integrate(setup.problem, mesh, setup.w0, 1.0, order=order, settle=setup.at_rest, max_steps=0)
    if run.status != DynamicStatus.MAX_STEPS or run.states is None or not len(run.states):
        raise RuntimeError(f"the static state does not settle on the time solver's mesh: {run.message}")
    return run.states[0], run.s


def position_rows(module) -> list[int]:
    """Rows of x, y[, z] in the dynamic variant's states (the order of the modes' displacements)."""
    return [module.STATE_INDEX[q] for q in POSITIONS if q in module.STATE_INDEX]


def free_oscillation(scene, amplitude: float, periods: float, mode: int | None = None, n_modes: int = 4,
                     statics=None) -> FreeOscillation:
    """Start ``scene`` in one of its modes, largest displacement ``amplitude`` [m], and integrate ``periods`` periods.

    Parameters
    ----------
    scene : Scene
        Its ``[dynamics]`` table sets the run (order, tol, rho_inf; the output interval
        defaults to duration / 500).
    amplitude : float
        eps [m].
    periods : float
        Duration in periods of the mode.
    mode : int, optional
        0-based index among the ``n_modes`` lowest modes; default the least stable one
        (:func:`least_stable`).
    n_modes : int
        Modes asked of ``riser modes``.
    statics : SceneSolution, optional
        The solved scene (default: solved here).

    Raises
    ------
    RuntimeError
        The statics, the modes or the run failed.
    """
    statics = statics or analysis.solve_scene(scene)
    if not statics.result.success:
        raise RuntimeError(f"{scene.name}: statics did not converge: {statics.result.message}")
    modes = analysis.scene_modes(scene, n_modes=n_modes, static=statics)
    if not modes.success:
        raise RuntimeError(f"{scene.name}: riser modes failed: {modes.message}")
    j = least_stable(modes) if mode is None else int(mode)
    lam = complex(modes.modes[j].eigenvalue)
    settings = analysis.simulation_settings(scene, periods * modes.modes[j].period)
    setup = analysis.dynamic_setup(scene, statics, settings)
    if setup.module.STATES != modes.problem.module.STATES:
        raise RuntimeError(f"{scene.name}: the modes' variant {modes.problem.module.NAME} is not the time "
                           f"solver's {setup.module.NAME}")
    rest, s = rest_state(setup, setup.mesh, settings.order)
    w1 = modes.state(j, s)
    rows = position_rows(setup.module)
    times, states = [], []

    def keep(t, w, v):
        times.append(t)
        states.append(w[rows] - rest[rows])

    result = integrate(setup.problem, setup.mesh, rest + amplitude * w1.real, settings.duration,
                       v0=amplitude * (lam * w1).real, order=settings.order, rho_inf=settings.rho_inf,
                       tol=settings.tol, dt=settings.dt, output_times=output_times(settings), observer=keep,
                       max_steps=settings.max_steps, settle=setup.at_rest, error_floor=setup.error_floor)
    if not result.success:
        raise RuntimeError(f"{scene.name}: the run from mode {j + 1} failed: {result.message}")
    d = np.array([x.ravel() for x in states])
    shape = w1[rows].ravel()
    return FreeOscillation(scene, modes, j, lam, amplitude, setup, settings, result, np.array(times), s, d, shape,
                           modal_coordinate(d, shape))


# --------------------------------------------------------------------------- #
# measurements                                                                #
# --------------------------------------------------------------------------- #
def modal_coordinate(d: np.ndarray, shape: np.ndarray) -> np.ndarray:
    """q(t) = d(t) . r / (r . r), r = Re ``shape``: (K,) from d (K, D)."""
    r = np.real(shape)
    return d @ r / float(r @ r)


def zero_crossings(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Times where q changes sign, by linear interpolation between the samples (M,).

    Near a zero q is straight to O((omega dt)^2) of its slope, so the error of a crossing
    is O(dt (omega dt)^2) with dt the output interval: ~1e-6 of the period at 100 samples
    per period.
    """
    i = np.flatnonzero(np.sign(q[:-1]) * np.sign(q[1:]) < 0)
    return t[i] - q[i] * (t[i + 1] - t[i]) / (q[i + 1] - q[i])


def _alternating_fit(x: np.ndarray, y: np.ndarray) -> float:
    """The slope b of the least-squares fit y_k ~ a + b x_k + c (-1)^k."""
    k = np.arange(len(x))
    basis = np.column_stack([np.ones(len(x)), x, (-1.0) ** k])
    return float(np.linalg.lstsq(basis, y, rcond=None)[0][1])


def period_from_crossings(crossings: np.ndarray) -> float:
    """2 x the slope of the crossing times against their index [s]: the least-squares fit
    t_k ~ a + (T/2) k + c (-1)^k, whose alternating term absorbs a constant offset of q (it
    moves the rising and the falling crossings opposite ways)."""
    if len(crossings) < 4:
        raise ValueError(f"period: expected at least 4 zero crossings, got {len(crossings)}")
    return 2.0 * _alternating_fit(np.arange(len(crossings), dtype=float), crossings)


def envelope_peaks(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(times, values) of the extremes of |q| (M,), each by the parabola through the three samples about it.

    The parabola's error is the quartic term of the signal, (omega dt)^4 / 24 of the
    amplitude: 7e-7 at 100 samples per period.
    """
    a = np.abs(q)
    k = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])) + 1
    y0, y1, y2 = a[k - 1], a[k], a[k + 1]
    off = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    return t[k] + off * (t[k + 1] - t[k]), y1 - 0.25 * (y0 - y2) * off


def growth_rate(peak_times: np.ndarray, peaks: np.ndarray) -> float:
    """Re lambda from the envelope [1/s]: the slope of the least-squares fit log |q_k| ~ a + sigma t_k +
    c (-1)^k at the peaks, whose alternating term absorbs a constant offset of q (it raises the
    maxima and lowers the minima of q by the same amount)."""
    if len(peaks) < 4:
        raise ValueError(f"growth rate: expected at least 4 peaks, got {len(peaks)}")
    return _alternating_fit(np.asarray(peak_times, dtype=float), np.log(peaks))


def identified_shape(t: np.ndarray, d: np.ndarray, lam: complex) -> tuple[np.ndarray, float]:
    """The shape D (D,) complex of the least-squares fit d(t) ~ Re(D e^{lam t}), and the share of
    sum |d|^2 the fit leaves unexplained (0: the motion is that one mode)."""
    e = np.exp(lam * t)
    basis = np.column_stack([e.real, -e.imag])          # Re(D e) = Re D Re e - Im D Im e
    coef, *_ = np.linalg.lstsq(basis, d, rcond=None)
    fit = basis @ coef
    unexplained = float(np.sum((d - fit) ** 2) / np.sum(d ** 2))
    return coef[0] + 1j * coef[1], unexplained


def mac(a: np.ndarray, b: np.ndarray) -> float:
    """The modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) of two complex shapes (1: the same up to a factor)."""
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def scheme_error(rho_inf: float, lam: complex, steps: Sequence[float]) -> complex:
    """What the generalised-alpha scheme alone makes of lambda over the steps h_k: (lam_h - lam), 1/s.

    lam_h = sum_k log mu(lam h_k) / sum_k h_k, mu the principal root (the one nearest
    e^{lam h}) of the amplification matrix on W' = lam W.  Its real part over Re lam is the
    scheme's relative error of a growth rate, its imaginary part over Im lam that of the
    frequency (minus that of the period).
    """
    scheme = GeneralizedAlpha.from_rho(rho_inf)
    h = np.asarray(steps, dtype=float)
    total = 0.0 + 0.0j
    for hk in h:
        mu = np.linalg.eigvals(amplification_matrix(scheme, lam * hk))
        total += np.log(mu[np.argmin(np.abs(mu - np.exp(lam * hk)))])
    return total / float(h.sum()) - lam


def relative(value: float, reference: float) -> float:
    """(value - reference) / |reference|."""
    return (value - reference) / abs(reference) if reference else math.inf


# --------------------------------------------------------------------------- #
# the cantilevered pipe conveying fluid                                       #
# --------------------------------------------------------------------------- #
#: The example scene of the flutter cases (verification.cases.dynamics: dynamics.scene.cantilever_pipe).
CANTILEVER_SCENE = "scenes/cantilever_pipe_conveying_fluid.toml"


def scene_file_with_dynamics(path: str, **keys):
    """The scene file ``path`` (relative to the project root) with a ``[dynamics]`` table of ``keys``."""
    from ..records import ROOT

    return analysis.parse_scene(with_dynamics(analysis.read_scene_text(ROOT / path), **keys), path)


def with_flow_speed(scene, c: float):
    """``scene`` with contents.flow_speed = c [m/s] (the key path ``riser modes --vary`` uses)."""
    return analysis.scene_with_value(scene, "contents.flow_speed", c)


def flutter_threshold(scene, lo: float, hi: float, xtol: float) -> dict:
    """The flutter threshold of contents.flow_speed in [lo, hi] [m/s], as ``riser modes --vary contents.flow_speed
    --from lo --to hi --steps 3 --xtol xtol`` finds it (:func:`analysis.trace_scene`: bisection on the verdict)."""
    trace = analysis.trace_scene(scene, "contents.flow_speed", lo, hi, steps=3, n_modes=4, degree=24, xtol=xtol)
    found = [x for x in trace.thresholds if x["kind"] == "flutter"]
    if not found:
        raise RuntimeError(f"{scene.path}: no flutter threshold of contents.flow_speed in [{lo}, {hi}] m/s "
                           f"({trace.verdicts})")
    return found[0]
