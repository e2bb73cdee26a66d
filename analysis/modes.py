r"""Natural modes and stability of a scene: statics, then the linear dynamics about it (seed II.14, II.112).

One public entry point, :func:`scene_modes` (the engine of ``riser modes``), and
:func:`trace_scene` for root loci against a scene value named by its key path.  Stages, each a small
function of the one before:

1. the statics of the scene (:func:`analysis.statics.solve_scene`);
2. the linear problem about it (:func:`analysis.linearise.linear_problem`): the
   dynamic variant with the same features, its segments (joins at touchdown and
   at the current profile's depth points), the load model's added mass and
   seabed stiffness, and the linearised end conditions;
3. the eigenproblem (:func:`solvers.modes.solve_modes`, shift-invert about
   sigma = 0), solved at degrees n and n + n/2, n raised by 1.5 until the K
   eigenvalues change by less than ``rtol`` (or at a fixed degree with that
   check), so that every mode carries an error estimate, and the residual
   ||K x - lambda M x|| of each computed pair.

Results: :class:`SceneModes` (scipy-style status/message/success) with a table
of modes (period [s], frequency [Hz], damping ratio -Re lambda/|lambda|, the
dominant direction of the displacement), mode shapes as x, y, z displacements
and the stability verdict (:func:`solvers.modes.classify`).  A failure of any
stage is a status and a one-line message, not an exception (a SceneError only
for a request the scene cannot take).

On request (keywords of :func:`scene_modes`):

* ``undamped``: the same stages with the drag coefficients zero in the linear
  problem (:func:`analysis.linearise.undamped_params`; added mass kept), and
  each damped mode paired with the undamped mode of the most similar shape
  (:func:`pair_modes`: the modal assurance criterion
  MAC = |a^H b|^2 / (|a|^2 |b|^2) of the displacements, an optimal assignment),
  whose period, frequency and damping stand beside the damped ones;
* ``out_of_plane``: for a planar scene, the 3-D linear problem about its planar
  static state (:func:`analysis.linearise.out_of_plane_statics`): the in-plane
  modes of the planar problem and the out-of-plane ones (direction "z").

Units SI: s and displacements in m, lambda in 1/s, periods in s.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
import time
from typing import Callable

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse.linalg import ArpackError

from derivation.features import Features
from solvers import modes as md
from solvers.status import MessageStatus

from .continuation import merged_features
from .keypaths import KeyPath, unread_by
from .linearise import POSITIONS, linear_problem
from .messages import SceneError
from .plan_turn import user_vectors, working_scene
from .quantities import extreme
from .reader import key_path, scene_with_value
from .scene import Scene, require_scene
from .setup import build_problem
from .shape import model_shape
from .statics import SceneSolution, solve_scene
from .validity import warnings_by_kind
from .variant_choice import choose_features


#: Adaptive degree (per segment): start, and the largest tried.  Measured on the example
#: scenes: the 10 lowest eigenvalues change by < 1e-6 from n to 1.5 n at n = 24 (cantilever,
#: Euler column, Greenhill), 36-54 (steel catenary), 81 (lazy wave, chinese lantern: long
#: segments).  240 bounds the cost (19 states x 241 nodes x 4 segments ~ 18000 unknowns).
START_DEGREE = 24


MAX_DEGREE = 240
#: Most modes asked of one run: a Chebyshev degree n resolves the modes whose wavelength spans more
#: than ~pi/2 of its nodes' spacing, about n / 2.4 of a segment (a taut string: mode 92 was 18.7 %
#: off at the cap, 60 modes within 3e-5); beyond 100 ARPACK refused (ncv > the pencil's size).
MAX_MODES = 100


#: Default target of the adaptive degree: the printed periods (5 digits) exact.
RTOL_DEFAULT = 1e-6


#: A computed pair (lambda, x) is accepted when ||K x - lambda M x|| <= this
#: (||K|| + |lambda| ||M||) ||x|| (max-norms, equilibrated pencil): shift-invert
#: Arnoldi pairs come back at ~1e-14; 1e-8 leaves room for ill-conditioning.
RESIDUAL_RTOL = 1e-8
#: The stability verdict's zero growth, in units of the static state's largest strain
#: (:func:`model_growth_rtol`): the model's neglected terms are O(e) relative, so a real part below
#: e |λ| is within them.
MODEL_GROWTH_FRACTION = 1.0


#: Points along s on which the mode shapes are sampled for the direction and plots.
SHAPE_POINTS = 201


@dataclasses.dataclass(frozen=True)
class ModeInfo:
    """One mode of a scene.

    Attributes
    ----------
    index : int
        1-based, by increasing |lambda|.
    eigenvalue : complex
        lambda [1/s] (the upper one of a conjugate pair).
    period : float
        2 pi / Im lambda [s] (inf for a real lambda).
    frequency_hz : float
        Im lambda / (2 pi) [Hz].
    damping_ratio : float
        -Re lambda / |lambda| (negative: growing).
    direction : str
        "x", "y" or "z": the inertial component with the largest r.m.s. displacement
        ("rotation" when the mode has no displacement, e.g. torsion).
    direction_share : float
        That component's share of the mean-square displacement (0..1).
    error_estimate : float
        |lambda(n) - lambda(n + n/2)| / |lambda(n + n/2)| (nan if not found at the finer degree).
    residual : float
        ||K x - lambda M x|| / ((||K|| + |lambda| ||M||) ||x||) of the pair.
    undamped : ModeInfo or None
        With ``scene_modes(undamped=True)``: the mode of the undamped problem paired with
        this one (:func:`pair_modes`).
    undamped_match : float
        The MAC (0..1) of that pairing (nan without one).
    """

    index: int
    eigenvalue: complex
    period: float
    frequency_hz: float
    damping_ratio: float
    direction: str
    direction_share: float
    error_estimate: float
    residual: float
    undamped: "ModeInfo | None" = None
    undamped_match: float = math.nan

    def as_dict(self) -> dict:
        out = {"mode": self.index, "lambda_re": float(self.eigenvalue.real), "lambda_im": float(self.eigenvalue.imag),
               "period_s": float(self.period), "frequency_hz": float(self.frequency_hz),
               "damping_ratio": float(self.damping_ratio), "direction": self.direction,
               "direction_share": float(self.direction_share), "error_estimate": float(self.error_estimate),
               "residual": float(self.residual)}
        if self.undamped is not None:
            u = self.undamped
            out.update(undamped_mode=u.index, undamped_period_s=float(u.period),
                       undamped_frequency_hz=float(u.frequency_hz), undamped_damping_ratio=float(u.damping_ratio),
                       undamped_direction=u.direction, undamped_error_estimate=float(u.error_estimate),
                       undamped_match=float(self.undamped_match))
        return out


class ModesStatus(MessageStatus):
    """How :func:`scene_modes` ended (:attr:`SceneModes.status`); ``SceneModes.message`` gives the numbers."""

    SOLVED = 0, "the modes are resolved"
    STATICS_FAILED = 1, "the statics did not converge"
    RESIDUAL_TOO_LARGE = 2, "an eigenpair's residual is above the accepted one"
    TOO_FEW_MODES = 3, "fewer modes than asked were found near the shift"
    NOT_RESOLVED = 4, "the eigenvalues did not settle to the tolerance"
    NO_LINEAR_PROBLEM = 5, "the linear problem about the static state could not be built"
    EIGEN_FAILED = 6, "the eigen-solution failed"


@dataclasses.dataclass
class SceneModes:
    """The modes of a scene (scipy-style result).

    Attributes
    ----------
    status : ModesStatus
        SOLVED (0); STATICS_FAILED (1) the statics failed; RESIDUAL_TOO_LARGE (2)
        an eigenpair's residual above :data:`RESIDUAL_RTOL`; TOO_FEW_MODES (3)
        fewer modes than asked were found; NOT_RESOLVED (4) the eigenvalues did
        not settle to ``rtol`` by :data:`MAX_DEGREE`; NO_LINEAR_PROBLEM (5) the linear
        problem could not be built; EIGEN_FAILED (6) the eigen-solver failed (e.g. the
        shift is an eigenvalue).  With ``undamped``, the undamped problem's failure is
        the status when the damped one succeeded.
    message : str
    success : bool
    scene : Scene
    static : SceneSolution
    problem : LinearProblem or None
    result : ModesResult or None
        At degree ``n``.
    modes : list of ModeInfo
    verdict : str
        "stable", "divergence" or "flutter" (:func:`solvers.modes.classify`).
    info : dict
        Variant, joins, degrees, sizes, timings.
    undamped : SceneModes or None
        With ``scene_modes(undamped=True)``: the modes of the problem without drag.
    static_warnings : list of str
        The static state's validity warnings (property).
    """

    status: ModesStatus
    message: str
    scene: Scene
    static: SceneSolution
    problem: md.LinearProblem | None = None
    result: md.ModesResult | None = None
    modes: list = dataclasses.field(default_factory=list)
    verdict: str = "unknown"
    info: dict = dataclasses.field(default_factory=dict)
    undamped: "SceneModes | None" = None
    _columns: list = dataclasses.field(default_factory=list, repr=False)

    @property
    def success(self) -> bool:
        return self.status == ModesStatus.SOLVED

    @property
    def static_warnings(self) -> list[str]:
        """The validity warnings of the static state the modes are about (its summary's ``warnings``,
        :mod:`analysis.validity`: a strain above 1 %, a rod compressed beyond its Euler load, ...)."""
        summary = self.static.summary if self.static is not None else None
        return list((summary or {}).get("warnings", ()))

    def shape(self, j: int, s: np.ndarray) -> np.ndarray:
        """Displacements (dx, dy[, dz]) of mode j (0-based in ``modes``) at s (M,) [m], shape (dim, M) complex.

        Normalised so that max |dr| over the nodes is 1 m (real and positive there).  In the scene's
        axes (of a scene solved turned, :mod:`analysis.plan_turn`, turned back).
        """
        return self._in_scene_axes(self.result.displacement(self._columns[j], s))

    def _in_scene_axes(self, v: np.ndarray) -> np.ndarray:
        b = self.static.setup.scene.plan_turn if self.static is not None else 0.0
        return user_vectors(v, b) if len(v) == 3 else v

    def state(self, j: int, s: np.ndarray) -> np.ndarray:
        """Every state w1 of mode j (0-based in ``modes``) at s (M,), shape (N, M) complex, in the rows of
        ``problem.module.STATES`` (the dynamic variant's), normalised as :meth:`shape`: the motion
        about the static state is Re(w1(s) e^{lambda t}) (II.112 linearised).  In the model's axes
        (a scene solved turned has its x, z and angles in the turned ones, :mod:`analysis.plan_turn`)."""
        return self.result.mode(self._columns[j])(s)

    @property
    def dimension(self) -> int:
        """3 when the linear problem (else the statics) is 3-D, else 2."""
        module = self.problem.module if self.problem is not None else self.static.setup.module
        return 3 if "z" in module.STATES else 2

    def static_positions(self, s: np.ndarray) -> np.ndarray:
        """(x, y[, z]) of the static shape at s (M,) [m], shape (dim, M) (z = 0 for planar statics in 3-D)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        mod = self.static.setup.module
        w = np.asarray(self.static.result.sol(s))
        return self._in_scene_axes(np.array([w[mod.STATE_INDEX[q]] if q in mod.STATE_INDEX else np.zeros(s.size)
                                             for q in POSITIONS[:self.dimension]]))

    def table(self) -> list[dict]:
        return [m.as_dict() for m in self.modes]


def _distinct(lam: np.ndarray) -> np.ndarray:
    """Columns of one of each conjugate pair (Im >= 0), and the real ones, ordered by |lambda|."""
    keep = [j for j, x in enumerate(lam) if x.imag >= -md.REAL_RTOL * abs(x)]
    return np.array(sorted(keep, key=lambda j: (abs(lam[j]), -lam[j].imag)), dtype=int)


def _residuals(disc: md.Discretization, res: md.ModesResult) -> np.ndarray:
    K, M = disc.K, disc.M
    nK, nM = abs(K).max(), abs(M).max()
    X = res.vectors / disc.col_scale[:, None]  # back to the equilibrated unknowns
    R = K @ X - (M @ X) * res.eigenvalues[None, :]
    return np.abs(R).max(axis=0) / ((nK + np.abs(res.eigenvalues) * nM) * np.abs(X).max(axis=0))


def _direction(res: md.ModesResult, col: int, s: np.ndarray, turn: float = 0.0) -> tuple[str, float]:
    """(the position component the mode moves most, in the scene's axes, and its share of the motion)."""
    d = res.displacement(col, s)
    d = np.abs(user_vectors(d, turn) if len(d) == 3 else d) ** 2
    ms = d.mean(axis=1)
    if ms.sum() <= 1e-24:
        return "rotation", 1.0
    i = int(np.argmax(ms))
    return POSITIONS[i], float(ms[i] / ms.sum())


def _match_error(lam: complex, fine: np.ndarray) -> float:
    if fine.size == 0:
        return math.nan
    d = np.abs(fine - lam)
    j = int(np.argmin(d))
    return float(d[j] / abs(fine[j])) if abs(fine[j]) > 0 else math.nan


def _selected_error(res: md.ModesResult, fine: np.ndarray, n_modes: int) -> float:
    cols = _distinct(res.eigenvalues)[:n_modes]
    errs = [_match_error(complex(res.eigenvalues[c]), fine) for c in cols]
    return float(max(errs)) if errs else math.nan


def _one_line(exc: Exception) -> str:
    """An exception's message on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__


def _resolve(problem: md.LinearProblem, n_modes: int, degree: int | None, rtol: float, sigma: complex,
             estimate_error: bool, start: int, report: Callable[[str, dict], None]):
    """The adaptive degree: (n, disc, res at n, history, eigenvalues at the check degree).

    From ``start`` (or at the fixed ``degree``) the problem is solved at n and n + n/2, n
    raised by 1.5 until the K eigenvalues change by less than ``rtol`` or 1.5 n exceeds
    :data:`MAX_DEGREE`; ``history`` lists each check {"degree", "check_degree", "max_rel_change"}.
    """
    k = 2 * n_modes + 4

    def solve(n):
        disc = md.discretize(problem, n)
        res = md.solve_modes(disc, k=min(k, disc.size - 2), sigma=sigma)
        return disc, res

    n = degree or start
    disc, res = solve(n)
    history = []
    fine = np.array([])
    while degree is None or estimate_error:
        n2 = n + max(n // 2, 2)
        disc2, res2 = solve(n2)
        fine = res2.eigenvalues
        err = _selected_error(res, fine, n_modes)
        history.append({"degree": n, "check_degree": n2, "max_rel_change": err})
        report("eigen", history[-1])
        if degree is not None or err <= rtol or n2 * 1.5 > MAX_DEGREE:
            break
        n, disc, res = n2, disc2, res2
    return n, disc, res, history, fine


def _mode_table(problem: md.LinearProblem, disc: md.Discretization, res: md.ModesResult, fine: np.ndarray,
                n_modes: int, turn: float = 0.0) -> tuple[list, list]:
    """(ModeInfo list, their columns in ``res``): the K lowest distinct modes, by |lambda|."""
    cols = _distinct(res.eigenvalues)[:n_modes]
    resid = _residuals(disc, res)
    s = np.linspace(problem.segments[0].s0, problem.segments[-1].s1, SHAPE_POINTS)
    modes = []
    for i, c in enumerate(cols):
        lam = complex(res.eigenvalues[c])
        w = abs(lam.imag) if abs(lam.imag) > md.REAL_RTOL * abs(lam) else 0.0
        direction, share = _direction(res, c, s, turn)
        modes.append(ModeInfo(index=i + 1, eigenvalue=lam, period=2 * math.pi / w if w > 0 else math.inf,
                              frequency_hz=w / (2 * math.pi), damping_ratio=-lam.real / abs(lam) if lam != 0 else 0.0,
                              direction=direction, direction_share=share,
                              error_estimate=_match_error(lam, fine), residual=float(resid[c])))
    return modes, list(cols)


def _modes_about(scene: Scene, static: SceneSolution, n_modes: int, degree: int | None, rtol: float,
                 sigma: complex, estimate_error: bool, report: Callable[[str, dict], None], start: int = START_DEGREE,
                 out_of_plane: bool = False, undamped: bool = False) -> SceneModes:
    """Stages 2 and 3 of :func:`scene_modes` about a converged static state (timings in ``info``)."""
    t1 = time.perf_counter()
    report("linearise", {"variant": static.setup.variant, "out_of_plane": out_of_plane, "undamped": undamped})
    try:
        problem, info = linear_problem(static, out_of_plane=out_of_plane, undamped=undamped)
    except SceneError:
        raise
    except ValueError as exc:
        return SceneModes(status=ModesStatus.NO_LINEAR_PROBLEM, message=f"no linear problem: {_one_line(exc)}",
                          scene=scene, static=static)
    try:
        n, disc, res, history, fine = _resolve(problem, n_modes, degree, rtol, sigma, estimate_error, start, report)
    except (ValueError, ArpackError) as exc:  # a singular shift, a segment too short, ARPACK not converging
        return SceneModes(status=ModesStatus.EIGEN_FAILED, message=f"eigen-solution failed: {_one_line(exc)}",
                          scene=scene, static=static, problem=problem, info=info)
    t2 = time.perf_counter()
    modes, cols = _mode_table(problem, disc, res, fine, n_modes, static.setup.scene.plan_turn)
    growth_rtol = model_growth_rtol(static)
    verdict = md.classify(res.eigenvalues, growth_rtol=growth_rtol).verdict
    info.update(degree=n, unknowns=disc.size, eigenvalues_computed=len(res.eigenvalues), eigen_s=t2 - t1,
                resolution=history, rtol=rtol, growth_rtol=growth_rtol)
    status, message = ModesStatus.SOLVED, f"{len(modes)} modes at degree {n} per segment; verdict {verdict}"
    worst = max((m.residual for m in modes), default=0.0)
    if worst > RESIDUAL_RTOL:
        status, message = ModesStatus.RESIDUAL_TOO_LARGE, f"an eigenpair's residual {worst:.2e} exceeds {RESIDUAL_RTOL:g}"
    elif len(modes) < n_modes:
        status, message = ModesStatus.TOO_FEW_MODES, f"only {len(modes)} of {n_modes} modes found near sigma = {sigma}"
    elif degree is None and history and not history[-1]["max_rel_change"] <= rtol:
        status, message = ModesStatus.NOT_RESOLVED, (f"eigenvalues not resolved to rtol = {rtol:g}: they change by "
                              f"{history[-1]['max_rel_change']:.2e} from degree {n} to {history[-1]['check_degree']}")
    elif degree is not None and history and not history[-1]["max_rel_change"] <= rtol:
        # The degree the caller fixed: its modes are what was asked for, but not to rtol, and said so.
        message += (f" (at the fixed degree {n} not resolved to rtol = {rtol:g}: the eigenvalues change by "
                    f"{history[-1]['max_rel_change']:.2e} to degree {history[-1]['check_degree']}; "
                    f"raise the degree, or leave it to the adaptive choice)")
    return SceneModes(status=status, message=message, scene=scene, static=static, problem=problem, result=res,
                      modes=modes, verdict=verdict, info=info, _columns=cols)


def mode_match(a: SceneModes, b: SceneModes, points: int = SHAPE_POINTS) -> np.ndarray:
    """MAC_ij = |a_i^H b_j|^2 / (|a_i|^2 |b_j|^2) of the displacements of two mode sets, shape (K_a, K_b).

    Both on the same riser (same s range and dimension); 1 for equal shapes (up to a complex
    factor), 0 for orthogonal ones.
    """
    s = np.linspace(a.problem.segments[0].s0, a.problem.segments[-1].s1, points)
    A = np.array([a.shape(j, s).ravel() for j in range(len(a.modes))])
    B = np.array([b.shape(j, s).ravel() for j in range(len(b.modes))])
    na = (np.abs(A) ** 2).sum(axis=1)
    nb = (np.abs(B) ** 2).sum(axis=1)
    return np.abs(A.conj() @ B.T) ** 2 / np.maximum(na[:, None] * nb[None, :], 1e-300)


def pair_modes(damped: SceneModes, free: SceneModes) -> list[ModeInfo]:
    """The damped modes, each with its undamped partner: the assignment of largest total MAC.

    An optimal assignment (``scipy.optimize.linear_sum_assignment``) rather than the nearest
    eigenvalue: drag shifts the frequencies (and may make a mode overdamped, a real lambda)
    but not the shapes much.  A damped mode left without a partner keeps ``undamped=None``.
    """
    if not damped.modes or not free.modes:
        return list(damped.modes)
    mac = mode_match(damped, free)
    rows, cols = linear_sum_assignment(-mac)
    partner = {int(i): int(j) for i, j in zip(rows, cols)}
    return [dataclasses.replace(m, undamped=free.modes[partner[i]], undamped_match=float(mac[i, partner[i]]))
            if i in partner else m for i, m in enumerate(damped.modes)]


def scene_modes(scene: Scene, n_modes: int = 10, degree: int | None = None, rtol: float = RTOL_DEFAULT,
                sigma: complex = 0.0, static: SceneSolution | None = None, static_tol: float | None = None,
                estimate_error: bool = True, progress: Callable[[str, dict], None] | None = None,
                undamped: bool = False, out_of_plane: bool = False) -> SceneModes:
    """The lowest modes of a scene about its static configuration.

    Parameters
    ----------
    scene : Scene
    n_modes : int
        K: modes reported (one per conjugate pair), by increasing |lambda|.
    degree : int, optional
        Chebyshev degree n per segment (>= 4).  Default: adaptive, from
        :data:`START_DEGREE`, times 1.5 until the K eigenvalues change by less than
        ``rtol`` (relative) from n to n + n/2, at most :data:`MAX_DEGREE`.
    rtol : float
        Target relative accuracy of the eigenvalues for the adaptive degree.
    sigma : complex
        Shift [1/s] of the shift-invert (the modes nearest it are found).
    static : SceneSolution, optional
        A solved scene to reuse (default: solved here).
    static_tol : float, optional
        Tolerance of the statics (default the scene's ``solver.tol``).
    estimate_error : bool
        With a fixed degree, also solve at n + n/2 for each eigenvalue's error estimate.
    progress : callable (stage, info), optional
        Told about the "statics", "linearise" and "eigen" stages (``info["undamped"]``
        True for those of the undamped problem).
    undamped : bool
        Also the modes without drag (C_Dn = C_Dt = 0 in the linear problem, added mass
        kept), each paired with a damped mode (:func:`pair_modes`): ``ModeInfo.undamped``,
        ``SceneModes.undamped``.
    out_of_plane : bool
        For a planar scene, the 3-D linear problem about its planar static state: the
        out-of-plane modes (direction "z") beside the in-plane ones.  No change for a 3-D scene.

    Returns
    -------
    SceneModes
        Modes at the last degree n whose change to n + n/2 is the error estimate.

    Raises
    ------
    ValueError
        ``n_modes`` not a positive integer or ``degree`` outside [4, MAX_DEGREE].
    SceneError
        ``out_of_plane`` for a planar scene the 3-D model cannot take (one line).
    """
    require_scene(scene, "scene_modes")
    if isinstance(n_modes, bool) or not isinstance(n_modes, numbers.Integral) or n_modes < 1:
        raise ValueError(f"n_modes: expected a positive integer, got {n_modes!r}")
    if n_modes > MAX_MODES:
        raise ValueError(f"n_modes: expected at most {MAX_MODES} (the degree cap {MAX_DEGREE} resolves about that "
                         f"many modes of a segment), got {n_modes}")
    if degree is not None and not 4 <= degree <= MAX_DEGREE:
        # beyond it the dense pencil's memory grows as (19 states x degree x segments)^2 (degree
        # 2000 on one segment: 8.3 GB and a MemoryError)
        raise ValueError(f"degree: expected an integer in [4, {MAX_DEGREE}], got {degree}")
    report = progress or (lambda stage, info: None)
    t0 = time.perf_counter()
    if static is None:
        report("statics", {"scene": scene.name})
        static = solve_scene(scene, tol=static_tol)
    if not static.result.success:
        return SceneModes(status=ModesStatus.STATICS_FAILED, message=f"statics did not converge: {static.result.message}",
                          scene=scene, static=static)
    t1 = time.perf_counter()
    common = dict(n_modes=n_modes, degree=degree, rtol=rtol, sigma=sigma, estimate_error=estimate_error,
                  out_of_plane=out_of_plane)
    result = _modes_about(scene, static, report=report, **common)
    result.info.update(statics_s=t1 - t0, static_tol=static_tol if static_tol is not None else scene.solver.tol)
    if undamped and result.problem is not None:
        def tagged(stage, info):
            report(stage, {**info, "undamped": True})

        free = _modes_about(scene, static, report=tagged, undamped=True,
                            start=result.info.get("degree", START_DEGREE), **common)
        result.undamped = free
        if free.modes and result.modes:
            result.modes = pair_modes(result, free)
        if result.success and not free.success:
            result.status, result.message = free.status, f"undamped problem: {free.message}"
    return result


@dataclasses.dataclass
class SceneTrace:
    """Root loci of a scene against one quantity.

    Attributes
    ----------
    key : str
    values : ndarray, shape (P,)
    eigenvalues : ndarray, shape (P, k) complex (nan where the statics failed)
    verdicts : list of str ("failed" where the statics failed)
    thresholds : list of dict
        {"kind", "value", "bracket", "eigenvalue_re", "eigenvalue_im", "tolerance"}.
    unit : str
        The unit of the varied value.
    out_of_plane : bool
        The modes are the 3-D ones (in-plane and out-of-plane) at every value.
    lifted : bool
        The statics are planar at some values and 3-D at others, and the modes 3-D at all.
    static_warnings : list of dict
        The static states' validity warnings along the values, each kind once
        (:func:`analysis.validity.warnings_by_kind`: ``warning``, ``value``, ``count``): a verdict
        about a static state outside the model's validity is said to be so at every value, not
        only at the scene's own.
    """

    key: str
    values: np.ndarray
    eigenvalues: np.ndarray
    verdicts: list
    thresholds: list
    unit: str = ""
    out_of_plane: bool = False
    lifted: bool = False
    static_warnings: list = dataclasses.field(default_factory=list)


def vary_path(scene: Scene, key: str, start: float, stop: float, analysis: str | None = None) -> KeyPath:
    """The key path ``key`` of ``scene`` for ``--vary``, with the scene checked at ``start`` and ``stop``;
    with ``analysis`` (``"modes"``: the root loci) a value that analysis does not read is refused
    (:func:`analysis.keypaths.unread_by`).

    Raises
    ------
    SceneError
        One line: the path is not a numeric value of the scene, or the scene
        does not accept one of the two values.
    """
    path = key_path(scene, key, origin="--vary")
    unread = unread_by(path, analysis) if analysis is not None else None
    if unread is not None:
        raise SceneError(f"{scene.path}: --vary {key}: {unread}")
    for which, value in (("--from", start), ("--to", stop)):
        try:
            scene_with_value(scene, path, value)
        except SceneError as exc:
            detail = str(exc)[len(scene.path) + 2:] if str(exc).startswith(scene.path + ": ") else str(exc)
            raise SceneError(f"{scene.path}: {which} {value:g} for {path.text}: {detail}") from None
    return path


def model_growth_rtol(static: SceneSolution | None) -> float:
    """The growth Re λ / |λ| the stability verdict counts as zero about the static state ``static``:
    the eigen-solution's rounding (:data:`solvers.modes.GROWTH_RTOL`), or the small-strain model's
    accuracy, MODEL_GROWTH_FRACTION x the largest strain |T / EA| of the static state, when larger.

    Why: the seed's model drops terms of relative order e (assumption 3; II.2 drops e zeta x F), so
    its eigenvalues are known to ~e |λ| and a real part that small is not a verdict.  Measured on
    the steel catenary conveying 20 m/s (largest strain 3.8e-4): Re λ ~ 1e-6 |λ| in a conservative
    system (fixed ends), growing with T / EA (x100 smaller with EA x100) -- read as flutter at
    19.08 m/s against 1e-8 |λ|.
    """
    if static is None or not static.result.success:
        return md.GROWTH_RTOL
    sp, sol = static.setup, static.result.sol
    strain = max(abs(extreme(sp, sol, "strain")["value"]), abs(extreme(sp, sol, "strain", largest=False)["value"]))
    return max(md.GROWTH_RTOL, MODEL_GROWTH_FRACTION * strain)


def _eigen_at(scene: Scene, features, path: KeyPath, value: float, degree: int, k: int, sigma: complex,
              previous: SceneSolution | None = None, linearise: dict | None = None, lifted: bool = False,
              variants: set | None = None):
    """(eigenvalues or None when a stage fails, the static solution) with the value at ``path`` set.

    With ``previous`` (a solution at a nearby value) the statics start from it when Newton
    fails from the scene's own guess: natural continuation along the parameter.  ``linearise``:
    keywords of :func:`analysis.linearise.linear_problem` (``out_of_plane``, ``undamped``).
    ``lifted`` (a range over which the statics are planar at some values and 3-D at others,
    :func:`_trace_features`): the statics in the model the value's scene needs, the modes in 3-D
    about them; the linear problem's variant is added to ``variants``.
    """
    sc = scene_with_value(scene, path, value)
    if lifted:
        own = choose_features(sc)[0]
        features = dataclasses.replace(features, planar=own.planar, torsion=own.torsion).normalised()
    setup = build_problem(sc, features=features)
    sol = solve_scene(sc, setup=setup)
    if not sol.result.success and previous is not None and previous.result.success:
        s_grid = setup.guess[0]
        w_prev = np.asarray(previous.result.sol(s_grid), dtype=float)
        sol = solve_scene(sc, setup=dataclasses.replace(setup, guess=(s_grid, w_prev)))
    if not sol.result.success:
        return None, None
    try:
        problem, _ = linear_problem(sol, **(linearise or {}))
        if variants is not None:
            variants.add(problem.module.NAME)
        return md.solve_modes(problem, n=degree, k=k, sigma=sigma).eigenvalues, sol
    except SceneError:
        raise
    except (ValueError, ArpackError):  # no linear problem or no eigen-solution at this value: "failed"
        return None, sol


def _threshold_resolution(sol: SceneSolution | None, crit: complex, degree: int, k: int, sigma: complex,
                          linearise: dict, rtol: float) -> tuple[float, str]:
    """(relative change of the critical eigenvalue ``crit`` from ``degree`` to 1.5 ``degree`` about the
    static state ``sol``, a warning when it exceeds ``rtol`` or cannot be had, else ``""``)."""
    if sol is None:
        return math.nan, ""
    check = degree + max(degree // 2, 2)
    try:
        problem, _ = linear_problem(sol, **linearise)
        fine = md.solve_modes(problem, n=min(check, MAX_DEGREE), k=k, sigma=sigma).eigenvalues
    except (ValueError, ArpackError) as exc:
        return math.nan, f"no eigenvalues at degree {check} to estimate its error ({_one_line(exc)})"
    error = _match_error(complex(crit), np.asarray(fine))
    if not error <= rtol:
        return error, (f"the critical eigenvalue changes by {error:.2e} from degree {degree} to {check}: "
                       f"not resolved to rtol = {rtol:g}")
    return error, ""


def _relative_growth(lam: np.ndarray) -> float:
    """The largest growth Re lambda / |lambda| of the computed eigenvalues (the scale of
    :func:`solvers.modes.classify`); negative when every mode decays."""
    lam = np.asarray(lam, dtype=complex)
    lam = lam[np.isfinite(lam)]
    if lam.size == 0:
        return math.nan
    scale = np.maximum(np.abs(lam), md.SCALE_FLOOR * np.abs(lam).max())
    return float(np.max(lam.real / scale))


def _neutral_point(eigen: Callable[[float], np.ndarray | None], damped: float, growing: float, xtol: float,
                   key: str) -> dict:
    """Where the largest growth crosses zero between a value where every mode decays (``damped``)
    and one that flutters (``growing``), by bisection on its sign to ``xtol``:
    {"value", "bracket", "tolerance", "stopped", "eigenvalue_re", "eigenvalue_im"} (``stopped``: why a value
    without eigenvalues ended it; the eigenvalue of largest growth at the bracket's growing end, NaN when
    the bisection never reached one)."""
    lo, hi = damped, growing
    stopped = ""
    crit = complex(math.nan, math.nan)
    while abs(hi - lo) > xtol:
        mid = 0.5 * (lo + hi)
        lam = eigen(mid)
        if lam is None or not math.isfinite(_relative_growth(lam)):
            stopped = f"bisection stopped at {key} = {mid:.10g}: no eigenvalues there"
            break
        if _relative_growth(lam) > 0.0:
            hi = mid
            lam = np.asarray(lam, dtype=complex)[np.isfinite(lam)]
            crit = complex(lam[int(np.argmax(lam.real / np.abs(lam)))])
        else:
            lo = mid
    return {"value": 0.5 * (lo + hi), "bracket": sorted([lo, hi]),
            "tolerance": xtol if not stopped else 0.5 * abs(hi - lo), "stopped": stopped,
            "eigenvalue_re": crit.real, "eigenvalue_im": crit.imag}


def _trace_features(scene: Scene, path: KeyPath, key: str, start: float, stop: float) -> tuple[Features, bool]:
    """One model for the whole trace: the base scene's features with the terms the scene at ``start`` or
    ``stop`` also needs (:func:`analysis.continuation.merged_features`: e.g. the internal-flow terms, whose
    Coriolis force makes the flutter of a pipe conveying fluid, when the base scene has c = 0), and
    whether the range is *lifted*: planar at some values and 3-D at others (a current turned out of
    the plane from zero speed), when every value's modes are the 3-D ones (about a planar static
    state, :func:`analysis.linearise.out_of_plane_statics`), so that the loci follow one set of unknowns.

    Raises
    ------
    SceneError
        One line when the unknowns change over the range otherwise (rod to cable).
    """
    merged = build_problem(scene).features
    lifted = False
    for value in (start, stop):
        at = choose_features(scene_with_value(scene, path, value))[0]
        both = merged if merged == at else merged_features(merged, at)
        if both is None and merged.bending == at.bending and merged.planar != at.planar:
            lifted = True
            both = merged_features(dataclasses.replace(merged, planar=False, torsion=False),
                                   dataclasses.replace(at, planar=False, torsion=False))
        if both is None:
            shown = model_shape(scene_with_value(scene, path, value)).label
            raise SceneError(f"{scene.path}: --vary {key}: the model changes over the range ({shown} at {value:g}, "
                             f"{model_shape(scene).label} for the scene's own value); expected a range within one "
                             f"model (the root loci follow one set of unknowns)")
        merged = both
    return merged, lifted


def trace_scene(scene: Scene, key: str, start: float, stop: float, steps: int = 11, n_modes: int = 6,
                degree: int = 48, sigma: complex = 0.0, xtol: float | None = None,
                progress: Callable[[str, dict], None] | None = None, out_of_plane: bool = False,
                undamped: bool = False, rtol: float = 1e-6) -> SceneTrace:
    """Eigenvalues along the scene value ``key`` from start to stop, and the thresholds found between the steps.

    ``key`` is a key path of the scene (:mod:`analysis.keypaths`: ``contents.flow_speed``,
    ``ends.top.force.y``, ``environment.current.speed`` ...); at each value the
    scene is read again with it (:func:`analysis.reader.scene_with_value`) and the
    statics are re-solved (the static state follows the parameter: e.g. the
    effective tension follows c, II.91), with one model for the whole range: the base
    scene's features with the terms either end of the range needs (:func:`_trace_features`).  A
    change of verdict between consecutive values brackets a divergence or
    flutter threshold, located by bisection on the verdict to ``xtol`` (default
    1e-6 |stop - start|).  ``out_of_plane`` and ``undamped`` choose the linear problem
    as for :func:`scene_modes`; a value whose linear problem or eigen-solution fails is
    "failed", like one whose statics fail.  Every value is solved at ``degree``; at each
    threshold the critical eigenvalue is solved again at 1.5 ``degree`` (its ``error_estimate``,
    and ``resolution``, a warning when it changes by more than ``rtol``).

    Returns
    -------
    SceneTrace

    Raises
    ------
    SceneError
        A key path the scene does not have, a start or stop value it does not accept, or a range
        over which the model's unknowns change.
    """
    if steps < 2:
        raise ValueError(f"--steps: expected an integer >= 2, got {steps}")
    path = vary_path(scene, key, start, stop, "modes")
    scene = working_scene(scene)         # turned (analysis.plan_turn) when it runs nearer z: every value so
    key = " ".join(str(key).split())     # echoed as the user wrote it: path.text would say vessel_offset[1] for .z
    report = progress or (lambda stage, info: None)
    features, lifted = _trace_features(scene, path, key, start, stop)
    linearise = {"out_of_plane": out_of_plane or lifted, "undamped": undamped}
    variants: set = set()
    at = {"lifted": lifted, "variants": variants}
    xtol = 1e-6 * abs(stop - start) if xtol is None else xtol
    k = 2 * n_modes + 4
    values = np.linspace(start, stop, steps)
    lams, verdicts = [], []
    sols = []
    previous = None
    for v in values:
        report("trace", {"key": key, "value": float(v)})
        lam, sol = _eigen_at(scene, features, path, v, degree, k, sigma, previous, linearise, **at)
        previous = sol if sol is not None else previous
        sols.append(sol)
        lams.append(np.full(k, np.nan + 0j) if lam is None else lam)
        verdicts.append("failed" if lam is None else md.classify(lam, growth_rtol=model_growth_rtol(sol)).verdict)
    if len(variants) > 1:
        raise SceneError(f"{scene.path}: --vary {key}: the modes' model changes over the range (variants "
                         f"{', '.join(sorted(variants))}: the torsion the 3-D scenes need differs); expected a range "
                         f"within one model (the root loci follow one set of unknowns)")
    thresholds = []
    for i in range(steps - 1):
        a, b = verdicts[i], verdicts[i + 1]
        if a == b or "failed" in (a, b):
            continue
        kind = b if b != "stable" else a
        lo, hi = float(values[i]), float(values[i + 1])
        lam_hi, sol_hi = lams[i + 1], sols[i + 1]
        stopped = ""
        while abs(hi - lo) > xtol:
            mid = 0.5 * (lo + hi)
            lam, mid_sol = _eigen_at(scene, features, path, mid, degree, k, sigma, sols[i], linearise, **at)
            if lam is None:
                stopped = (f"bisection stopped at {key} = {mid:.10g}: "
                           + ("the statics failed there" if mid_sol is None else "no eigen-solution there"))
                break
            if md.classify(lam, growth_rtol=model_growth_rtol(mid_sol)).verdict == b:
                hi, lam_hi, sol_hi = mid, lam, mid_sol
            else:
                lo = mid
        crit = md.classify(lam_hi, growth_rtol=model_growth_rtol(sol_hi)).critical
        neutral = None
        if kind == "flutter" and "stable" in (a, b) and not stopped:
            j = i if a == "stable" else i + 1
            # the verdict's change is where the growth exceeds the model's accuracy; from a clearly
            # damped side the growth crosses zero smoothly, at the neutral point, before that
            if _relative_growth(lams[j]) < -model_growth_rtol(sols[j]):
                neutral = _neutral_point(lambda v: _eigen_at(scene, features, path, v, degree, k, sigma, sols[j],
                                                             linearise, **at)[0],
                                         float(values[j]), hi if a == "stable" else lo, xtol, key)
        error, resolution = _threshold_resolution(sol_hi, crit, degree, k, sigma, linearise, rtol)
        # Located to xtol, or, when the bisection stopped short, only to half its bracket.
        thresholds.append({"kind": kind, "from": a, "to": b, "value": 0.5 * (lo + hi), "bracket": [lo, hi],
                           "tolerance": xtol if not stopped else 0.5 * abs(hi - lo), "stopped": stopped,
                           "eigenvalue_re": float(crit.real), "eigenvalue_im": float(crit.imag),
                           "neutral": neutral, "error_estimate": error, "resolution": resolution})
        report("threshold", thresholds[-1])
    along = warnings_by_kind((float(v), list(sol.summary.get("warnings", ())))
                             for v, sol in zip(values, sols) if sol is not None)
    return SceneTrace(key=key, values=values, eigenvalues=np.array(lams), verdicts=verdicts, thresholds=thresholds,
                      unit=path.unit, out_of_plane=bool(linearise["out_of_plane"]), lifted=lifted,
                      static_warnings=along)
