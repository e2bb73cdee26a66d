r"""Straight pipes and columns on the generated dynamic variants, linearised by :mod:`solvers.modes`.

Each computation builds a straight reference configuration, linearises the GENERATED
``dynamic2d`` (``dynamic3d`` for the out-of-plane and torsion checks) about it with
:mod:`solvers.modes`, and compares with :mod:`verification.references.dynamics`; the
dynamics cases (:mod:`verification.cases.dynamics`) record the comparisons.

Units and the straight static states
------------------------------------
L = 1 m, EI = 1 N m², m = 1 kg/m, so λ is in units of √(EI/(m L⁴)) = 1 s⁻¹ and
Paidoussis's u, β, ω are read off directly: u = c L √(ρ_i A_i/EI) = c √β with
ρ_i A_i = β (A_i = 1 m², ρ_i = β kg/m³) and m = 1 kg/m the total mass per length
including the contents (II.93), so β = ρ_i A_i/m.  Gravity is off (W = 0) and the
rotary inertia J = 0 (Euler–Bernoulli), unless a case says otherwise.

A straight horizontal pipe without gravity is in equilibrium with T = T0
constant, Q = Ω = φ = 0, x = (1 + T0/EA) s, y = 0, s* = x (:func:`straight_state`).

The effective tension (II.91)
-----------------------------
The model's T is the effective tension T = T' − (p + ρ_i c²) A_i.  For a pipe with
zero wall tension and zero pressure the static state therefore has
T0 = −ρ_i c² A_i = −u² EI/L²: that is the centrifugal term u² η'' of the
Paidoussis equation; the model's own flow terms are the Coriolis force 2cρ_iA_i·ω
(II.122) and the J_i terms (II.123).  The free end of a discharging cantilever has
zero *wall* force, so T(L) = −(p + ρ_i c²) A_i, not 0; its linearisation is
T1 = Q1 = Ω1 = 0 (the jet leaves along the tangent, the effective end force is
a follower force).  Taking T(L) = 0 instead makes T0 ≡ 0 and drops the centrifugal
term: :func:`cantilever_ablations` shows the flutter then disappears.

Extensibility
-------------
Linearising the model about T0 gives, for the transverse motion of the straight
pipe, EI y'''' − T0 y'' + 2cρ_iA_i λ y' + (1 + e0) m λ² y = 0 with e0 = T0/EA (the
(1 + e) of II.126 and II.128): the model's only departure from the Euler–Bernoulli
and Paidoussis equations here.  The beam cases divide the reference ω² by (1 + e0)
exactly; the pipe cases take EA = :data:`EA_STIFF` so that |e0| ≤ 2e-10.

The Coriolis ablation (a parameter trick)
-----------------------------------------
m (total mass) and ρ_i are separate parameters of the generated code, and ρ_i
appears only in the Coriolis coefficient 2cρ_iA_i.  Passing ``rho_i = 0`` to the
generated module while keeping m and the static T0 = −ρ_iA_ic² of the physical
fluid removes the Coriolis term alone (:func:`pipe_problem` with
``coriolis=False``).  Theory: supported pipes still diverge at u = π, 2π (ω = 0
there); the cantilever becomes Beck's follower column, u² = P L²/EI, and flutters
at u = √20.05 = 4.478 for every β (not stable, and not divergent: without the
Coriolis damping the follower load flutters by coalescence).
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Sequence

import numpy as np

import generated.dynamic2d as dynamic2d
import generated.dynamic3d as dynamic3d
import generated.static2d as static2d
from solvers import modes as md
from solvers.problem import BoundaryCondition, Segment

from ..references import dynamics as ref

#: EA [N] of the "inextensible" pipe cases: |e0| = u² EI/(L² EA) ≤ 2e-10 for u ≤ 15, so the
#: (1 + e0) m of the model moves an eigenvalue by < 1e-10 relative (measured: 1.3e-11 at
#: u = 5), far below every tolerance that uses it.
EA_STIFF = 1e12

#: Polynomial degree per segment for the cases.  Measured (``convergence_study``) on the
#: clamped–free pipe at u = 5, β = 0.2: the 4 lowest eigenvalues are within 1e-10 of the
#: exact method at n = 18 and at the EA floor 1.3e-11 from n = 20; n = 24 leaves margin for
#: the higher modes that matter at large β (ω ≈ 45 at β = 0.8).
N_CASES = 24

#: Degree for the flutter searches (many solves each): at n = 20 the 4 lowest eigenvalues
#: of the u = 5 study are at the EA floor (≤ 1.6e-11), the 4th (ω = 111) included, beyond
#: every flutter frequency of the table (ω_cr ≤ 54).
N_FLUTTER = 20

#: Eigenvalues computed per solve: 6 conjugate pairs, beyond the 4th branch, which
#: carries the highest crossing of the table (ω ≈ 53 at β = 0.2, u = 14.8, against the
#: 5th beam frequency 121); the heavily damped low branches (|λ| ≈ 10) are among them.
K_CASES = 12


# --------------------------------------------------------------------------- #
# configurations                                                              #
# --------------------------------------------------------------------------- #
def base_params(module, **overrides) -> dict:
    """Parameters of the unit straight pipe (L = EI = m = 1, W = J = 0, no flow) for a variant."""
    p = dict(A_i=1.0, EA=EA_STIFF, EI_eta=1.0, J_eta=0.0, W=0.0, m=1.0, rho_i=0.0, c=0.0)
    if module is dynamic3d:
        p.update(EI_xi=1.0, J_xi=0.0, GI_p=1.0, J_zeta=1.0)
    p.update(overrides)
    return p


def straight_state(module, T0: float, params: dict, angles: dict | None = None):
    """w0(s) of a straight pipe without gravity under constant effective tension T0 [N].

    The pipe starts at the origin along the tangent ζ of the constant Euler angles
    ``angles`` (default all 0: along x).  r_s = (1 + T0/EA) ζ is read from the
    generated rhs rows of x, y (z) at that state (Ω = 0, so they are exactly it);
    T = T0, s* = (1 + T0/EA) s, the rest 0.

    Returns
    -------
    callable
        s (M,) [m] -> (N, M).
    """
    row = module.STATE_INDEX
    probe = np.zeros((len(row), 1))
    probe[row["T"]] = T0
    for name, value in (angles or {}).items():
        probe[row[name]] = value
    pos = [row[q] for q in ("x", "y", "z") if q in row]
    r_s = module.rhs(0.0, probe, {**module.PARAM_DEFAULTS, **params})[pos, 0]
    e0 = T0 / params["EA"]

    def w0(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.repeat(probe, s.size, axis=1)
        out[pos] = r_s[:, None] * s[None, :]
        out[row["s_star"]] = (1.0 + e0) * s
        return out

    return w0


def straight_problem(module, supports: tuple[str, str], T0: float, params: dict, L: float = 1.0,
                     n_segments: int = 1, end_b_rows: Sequence[md.LinearBC] | None = None,
                     angles: dict | None = None) -> md.LinearProblem:
    """The straight pipe with a support kind at each end (``solvers.modes.SUPPORT_KINDS``).

    The kinematic rows go to end a (which must be pinned or clamped).  ``end_b_rows``
    replaces the rows of end b (e.g. a linearised dead load).  ``angles``: the
    constant Euler angles of an inclined pipe (:func:`straight_state`).
    """
    w0 = straight_state(module, T0, params, angles)
    segs = [Segment(L * k / n_segments, L * (k + 1) / n_segments, params, name=f"segment {k}")
            for k in range(n_segments)]
    rows_a = md.support_rows(module, "a", supports[0], w0(0.0)[:, 0], params, kinematic=True)
    rows_b = (list(end_b_rows) if end_b_rows is not None
              else md.support_rows(module, "b", supports[1], w0(L)[:, 0], params))
    return md.LinearProblem(module, segs, w0, rows_a + rows_b)


def pipe_problem(u: float, beta: float, supports: tuple[str, str], coriolis: bool = True,
                 centrifugal: bool = True, ji_ratio: float = 0.0, module=dynamic2d) -> md.LinearProblem:
    """The unit pipe conveying fluid at flow velocity u and mass ratio β (see the module docstring).

    Parameters
    ----------
    u, beta : float
        Paidoussis's groups; c = u/√β [m/s], ρ_i = β [kg/m³], A_i = 1 m², m = 1 kg/m.
    supports : (str, str)
    coriolis : bool
        False: ρ_i = 0 in the generated code's parameters (Coriolis coefficient zero),
        m and T0 unchanged.
    centrifugal : bool
        False: static T0 = 0 instead of −ρ_i c² A_i (what T(L) = 0 at a free end gives).
    ji_ratio : float
        j = J_i/(ρ_i A_i L²): J_i^ηη = J^ηη = j β (the fluid's rotary inertia, II.87, II.99).
    """
    c = u / math.sqrt(beta)
    T0 = -beta * c * c if centrifugal else 0.0
    ji = ji_ratio * beta
    p = base_params(module, rho_i=beta if coriolis else 0.0, c=c, Ji_eta=ji, J_eta=ji)
    return straight_problem(module, supports, T0, p)


def tensioned_pipe_problem(u: float, beta: float, supports: tuple, Gamma: float = 0.0, Pi: float = 0.0):
    """The unit pipe at flow u with wall tension Gamma and pressurisation Pi (both x EI/L^2).

    The model's T is the effective tension (II.91): T0 = T_wall - p A_i - rho_i c^2 A_i, i.e.
    Gamma - Pi - u^2 in units of EI/L^2.  Gamma is the wall tension of the straight
    state (with axially fixed ends a pressurised pipe's Poisson contraction, the
    2 nu delta Pi of Paidoussis's equation, is part of it).
    """
    c = u / math.sqrt(beta)
    T0 = Gamma - Pi - beta * c * c
    p = base_params(dynamic2d, rho_i=beta, c=c)
    return straight_problem(dynamic2d, supports, T0, p)


def dead_load_condition(P: float) -> BoundaryCondition:
    """Q(b) = P sin φ(b): a compressive dead load P [N] along −x at the free end (static2d states).

    The end force F = (−P, 0) has components T = F·ζ = −P cos φ and Q = F·ξ = P sin φ
    (ζ = (cos φ, sin φ), ξ = (−sin φ, cos φ)).  Its linearisation about φ0 = 0 is
    Q1 = P φ1 (T1 = 0), the free end of Euler's column (EI y''' + P y' = 0).
    """
    iq, iphi = static2d.STATE_INDEX["Q_xi"], static2d.STATE_INDEX["phi"]
    return BoundaryCondition(residual=lambda wa, wb: wb[iq] - P * math.sin(wb[iphi]),
                             label=f"Q(b) = {P:g} sin phi(b)")


def euler_problem(P: float, support: str, load: str = "dead") -> md.LinearProblem:
    """The unit column (no flow) under compressive effective tension T0 = −P.

    ``support`` is "pinned-pinned", "clamped-clamped" or "clamped-free"; for the
    cantilever ``load`` is "dead" (fixed direction, :func:`dead_load_condition`,
    linearised by finite differences) or "follower" (the 'free' rows T1 = Q1 = Ω1 = 0).
    """
    a, b = support.split("-")
    p = base_params(dynamic2d)
    end_b = None
    if b == "free" and load == "dead":
        w0 = straight_state(dynamic2d, -P, p)
        wb = w0(1.0)[:, 0]
        end_b = [md.zero(dynamic2d, "b", "T"), md.zero(dynamic2d, "b", "Omega_eta"),
                 md.linearise(dead_load_condition(P), dynamic2d, w0(0.0)[:, 0], wb, states=static2d.STATES)]
    return straight_problem(dynamic2d, (a, b), -P, p, end_b_rows=end_b)


# --------------------------------------------------------------------------- #
# cases: frequencies                                                          #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class Comparison:
    """One computed number beside its reference."""

    case: str
    computed: float
    reference: float

    @property
    def rel_error(self) -> float:
        return abs(self.computed - self.reference) / abs(self.reference)


def _frequencies(problem, n_modes: int, n: int = N_CASES) -> np.ndarray:
    res = md.solve_modes(problem, n=n, k=2 * n_modes + 2)
    return res.natural_frequencies()[:n_modes]


def string_case(n_modes: int = 5, T: float = 1.0e4, EI: float = 1e-2, n: int = 40) -> list[Comparison]:
    """Taut string ω_n = nπ√(T/m) against the model with EI/(T L²) = 1e-6, corrected and not.

    The model always has bending; the pinned–pinned beam's modes are exactly the
    string's sines, with ω² = ω_string² (1 + EI k²/T)/(1 + e0) (Euler–Bernoulli plus
    the model's (1 + e0)).  The "raw" rows compare with the bare string formula (off by
    ≈ EI k²/(2T) ≤ 1.3e-4 for n ≤ 5); the "corrected" rows apply the factor.
    """
    p = base_params(dynamic2d, EI_eta=EI, EA=1e12)
    e0 = T / p["EA"]
    w = _frequencies(straight_problem(dynamic2d, ("pinned", "pinned"), T, p), n_modes, n)
    w_str = ref.string_frequencies(n_modes, 1.0, T, 1.0)
    k = np.arange(1, n_modes + 1) * math.pi
    corr = np.sqrt((1 + EI * k ** 2 / T) / (1 + e0))
    out = [Comparison(f"string raw n={j + 1}", w[j], w_str[j]) for j in range(n_modes)]
    out += [Comparison(f"string corrected n={j + 1}", w[j], w_str[j] * corr[j]) for j in range(n_modes)]
    return out


def tensioned_beam_case(n_modes: int = 6, T: float = 50.0, EA: float = 1e6) -> list[Comparison]:
    """Pinned–pinned beam under tension T: ω_n² = (EI k⁴ + T k²)/(m (1 + e0)), e0 = T/EA = 5e-5.

    EA is deliberately soft so that the model's (1 + e0) is visible (5e-5) and is
    checked to be exactly what the linearisation gives.
    """
    p = base_params(dynamic2d, EA=EA)
    w = _frequencies(straight_problem(dynamic2d, ("pinned", "pinned"), T, p), n_modes)
    w2 = ref.tensioned_beam_frequencies(n_modes, 1.0, 1.0, T, 1.0) / (1.0 + T / EA)
    return [Comparison(f"tensioned beam n={j + 1}", w[j], math.sqrt(w2[j])) for j in range(n_modes)]


def clamped_free_case(n_modes: int = 6, n: int = N_CASES) -> list[Comparison]:
    """Clamped–free beam (T0 = 0, so e0 = 0): ω_j = (β_j L)²."""
    p = base_params(dynamic2d)
    w = _frequencies(straight_problem(dynamic2d, ("clamped", "free"), 0.0, p), n_modes, n)
    w_ref = ref.clamped_free_frequencies(n_modes, 1.0, 1.0, 1.0)
    return [Comparison(f"clamped-free beam j={j + 1}", w[j], w_ref[j]) for j in range(n_modes)]


def out_of_plane_case(n_modes: int = 4, T: float = 20.0) -> list[Comparison]:
    """dynamic3d, pinned–pinned, EI_xi = 2 ≠ EI_eta = 1, torsion GI_p = 3, J_zeta = 0.5.

    In-plane (y) modes use EI_eta, out-of-plane (z) modes EI_xi, torsion
    ω_n = nπ√(GI_p/J_zeta) (ψ fixed at both ends).  Each mode is assigned to its
    family by its displacement (δy, δz, or none for torsion).
    """
    EA = 1e12
    p = base_params(dynamic3d, EA=EA, EI_eta=1.0, EI_xi=2.0, GI_p=3.0, J_zeta=0.5)
    res = md.solve_modes(straight_problem(dynamic3d, ("pinned", "pinned"), T, p), n=N_CASES, k=40)
    s = np.linspace(0.0, 1.0, 41)
    fam = {"in-plane": [], "out-of-plane": [], "torsion": []}
    for j, lam in enumerate(res.eigenvalues):
        if lam.imag <= 0:
            continue
        d = np.abs(res.displacement(j, s)).max(axis=1)
        key = "in-plane" if d[1] > 0.5 else "out-of-plane" if d[2] > 0.5 else "torsion"
        fam[key].append(lam.imag)
    e0 = T / EA
    refs = {"in-plane": np.sqrt(ref.tensioned_beam_frequencies(n_modes, 1.0, 1.0, T, 1.0) / (1 + e0)),
            "out-of-plane": np.sqrt(ref.tensioned_beam_frequencies(n_modes, 1.0, 2.0, T, 1.0) / (1 + e0)),
            "torsion": np.arange(1, n_modes + 1) * math.pi * math.sqrt(3.0 / 0.5)}
    out = []
    for key, r in refs.items():
        got = np.sort(fam[key])[:n_modes]
        out += [Comparison(f"3-D {key} n={j + 1}", got[j], r[j]) for j in range(min(n_modes, len(got)))]
    return out


# --------------------------------------------------------------------------- #
# cases: static instability                                                   #
# --------------------------------------------------------------------------- #
def euler_cases(xtol: float = 1e-10) -> list[Comparison]:
    """Euler loads as the compression at which the lowest frequency reaches zero (divergence).

    pinned–pinned π², clamped–clamped 4π², clamped–free with a dead load π²/4; the
    bracket is ±20 % around the reference (the search itself only needs a sign change).
    """
    out = []
    for support in ("pinned-pinned", "clamped-clamped", "clamped-free"):
        P_ref = ref.euler_load(support, 1.0, 1.0)
        th = md.threshold(lambda P, sup=support: euler_problem(P, sup), 0.8 * P_ref, 1.2 * P_ref,
                          kind="divergence", xtol=xtol, n=N_CASES, k=8)
        out.append(Comparison(f"Euler {support}", th.value, P_ref))
    return out


def beck_case(xtol: float = 1e-9) -> Comparison:
    """The same cantilever with a follower end load: no divergence, flutter at P = 20.05 (Beck)."""
    u_beck, _ = ref.beck_critical_load()
    P_ref = u_beck ** 2
    th = md.threshold(lambda P: euler_problem(P, "clamped-free", load="follower"), 0.9 * P_ref, 1.1 * P_ref,
                      kind="flutter", xtol=xtol, n=N_CASES, k=8)
    return Comparison("Beck follower column P L^2/EI", th.value, P_ref)


def pipe_divergence_cases(betas: Sequence[float] = (0.2, 0.5), ji_ratio: float = 0.01,
                          xtol: float = 1e-10) -> list[Comparison]:
    """Divergence of supported pipes u = π (pinned–pinned), 2π (clamped–clamped), for several β,
    without the Coriolis term, and with the fluid's rotary inertia J_i (u_div² = π²/(1 + π² j))."""
    out = []
    for support in ("pinned-pinned", "clamped-clamped"):
        u_ref = ref.supported_pipe_divergence(support)
        sup = tuple(support.split("-"))
        for beta in betas:
            th = md.threshold(lambda u, b=beta, s=sup: pipe_problem(u, b, s), 0.9 * u_ref, 1.1 * u_ref,
                              kind="divergence", xtol=xtol, n=N_CASES, k=8)
            out.append(Comparison(f"pipe {support} beta={beta}", th.value, u_ref))
        th = md.threshold(lambda u, s=sup: pipe_problem(u, betas[0], s, coriolis=False), 0.9 * u_ref,
                          1.1 * u_ref, kind="divergence", xtol=xtol, n=N_CASES, k=8)
        out.append(Comparison(f"pipe {support} beta={betas[0]} no Coriolis", th.value, u_ref))
    u_ref = ref.pinned_pipe_divergence_with_ji(ji_ratio)
    th = md.threshold(lambda u: pipe_problem(u, betas[0], ("pinned", "pinned"), ji_ratio=ji_ratio),
                      0.9 * u_ref, 1.1 * u_ref, kind="divergence", xtol=xtol, n=N_CASES, k=8)
    out.append(Comparison(f"pipe pinned-pinned J_i/(rho_i A_i L^2)={ji_ratio}", th.value, u_ref))
    return out


# --------------------------------------------------------------------------- #
# cases: cantilever flutter                                                   #
# --------------------------------------------------------------------------- #
#: The β of the flutter table and the largest u searched for each: above u_cr and the
#: loops of the S-shaped parts (β = 0.65: 12.10–12.23; β = 0.2: the 4th branch's
#: loss, regain and loss at 13.3, 14.4, 14.8), below the next crossing.
FLUTTER_U_MAX = {0.1: 13.0, 0.2: 15.5, 0.3: 10.0, 0.5: 11.0, 0.65: 13.0, 0.8: 15.0}


@functools.lru_cache(maxsize=None)
def reference_crossings(beta: float, u_max: float) -> tuple:
    """Gregory–Paidoussis crossings below u_max (cached; 5 branches, sampled every 0.05)."""
    # du = 0.05 is below half the narrowest loop in these ranges (0.133 at beta = 0.65); below
    # u = 15.5 no 6th branch crosses for these beta (the trace over [0, 1] in steps of 0.01:
    # the lowest 6th-branch crossing is at u = 17.7); the model's grid check would see one
    return tuple(ref.cantilever_flutter(beta, u_max=u_max, n_modes=5, du=0.05, h0=0.2))


def _reference_unstable(u: float, crossings) -> bool:
    """Whether some branch is growing at u, from the crossings (each toggles its branch)."""
    state = {}
    for c in crossings:
        if c.u < u:
            state[c.mode] = c.destabilising
    return any(state.values())


@dataclasses.dataclass(frozen=True)
class FlutterComparison:
    """The model's crossing beside the reference one."""

    beta: float
    u_model: float
    u_reference: float
    omega_model: float
    omega_reference: float
    destabilising: bool

    @property
    def rel_error(self) -> float:
        return abs(self.u_model - self.u_reference) / self.u_reference


def cantilever_flutter_model(beta: float, u_max: float | None = None, bracket: float = 0.005,
                             grid_step: float = 1.0, n: int = N_FLUTTER, k: int = K_CASES,
                             xtol: float = 1e-9) -> tuple[list[FlutterComparison], list[tuple]]:
    """The model's flutter crossings of the clamped–free pipe at β, beside the reference.

    1. For every reference crossing u_r, the model's verdict must change inside
       u_r (1 ± bracket) (0.5 %: the tolerance asked of the comparison);
       :func:`solvers.modes.threshold` then finds the model's crossing there to xtol.
    2. On a grid (step ``grid_step``) the model's verdict (flutter or stable) must
       match the reference's (no crossing missed by the reference, none extra
       in the model between grid points that toggle twice).

    Returns
    -------
    comparisons : list of FlutterComparison
    grid : list of (u, model_unstable, reference_unstable)
    """
    u_max = FLUTTER_U_MAX[beta] if u_max is None else u_max
    crossings = reference_crossings(beta, u_max)

    def at(u):
        return pipe_problem(u, beta, ("clamped", "free"))

    out = []
    for c in crossings:
        # follow the branch through its own crossing (another may be growing already)
        th = md.threshold(at, c.u * (1 - bracket), c.u * (1 + bracket), kind="flutter", xtol=xtol, n=n, k=k,
                          near=1j * c.omega)
        out.append(FlutterComparison(beta, th.value, c.u, th.eigenvalue.imag, c.omega, c.destabilising))
    grid = []
    for u in np.arange(grid_step, u_max + 1e-9, grid_step):
        if any(abs(u - c.u) < 1e-3 for c in crossings):
            continue
        res = md.solve_modes(at(float(u)), n=n, k=k)
        grid.append((float(u), res.stability.verdict == "flutter", _reference_unstable(u, crossings)))
    return out, grid


def cantilever_ablations(beta: float = 0.2, u_values: Sequence[float] = (2.0, 4.0, 6.0, 8.0, 10.0)) -> dict:
    """What each flow term does to the cantilever (theory in the module docstring).

    Returns
    -------
    dict
        ``"T(L)=0"``: max Re λ at each u with T0 = 0 (no centrifugal term) — all < 0;
        ``"no Coriolis"``: the flutter threshold u with ρ_i = 0 in the Coriolis
        coefficient and Beck's u; ``"full"``: the threshold with every term.
    """
    growth = []
    for u in u_values:
        res = md.solve_modes(pipe_problem(u, beta, ("clamped", "free"), centrifugal=False), n=N_FLUTTER, k=K_CASES)
        growth.append(float(res.eigenvalues.real.max()))
    u_beck, _ = ref.beck_critical_load()
    no_cor = md.threshold(lambda u: pipe_problem(u, beta, ("clamped", "free"), coriolis=False),
                          0.9 * u_beck, 1.1 * u_beck, kind="flutter", xtol=1e-9, n=N_FLUTTER, k=K_CASES)
    return {"T(L)=0": dict(zip(map(float, u_values), growth)),
            "no Coriolis": (no_cor.value, u_beck), "method no Coriolis": no_cor.method}


# --------------------------------------------------------------------------- #
# convergence                                                                 #
# --------------------------------------------------------------------------- #
def convergence_study(u: float = 5.0, beta: float = 0.2, degrees: Sequence[int] = (8, 10, 12, 14, 16, 18, 20),
                      n_modes: int = 4) -> list[tuple[int, np.ndarray]]:
    """Relative error of the lowest eigenvalues of the clamped–free pipe against the exact method.

    λ = iω with ω the zeros of F(·; u, β) started from the beam frequencies.

    Returns
    -------
    list of (n, errors (n_modes,))
    """
    exact = [1j * ref.cantilever_frequency(u, beta, complex(r ** 2)) for r in ref.clamped_free_roots(n_modes)]
    out = []
    for n in degrees:
        lam = md.solve_modes(pipe_problem(u, beta, ("clamped", "free")), n=n, k=2 * n_modes + 4).eigenvalues
        out.append((n, np.array([np.min(np.abs(lam - e)) / abs(e) for e in exact])))
    return out
