r"""Area ``dynamics``: linear dynamics and stability of straight pipes and of real risers.

The computations are those of :mod:`verification.builders.pipes` (straight pipes
on the generated ``dynamic2d`` / ``dynamic3d``, linearised by :mod:`solvers.modes`)
and of :func:`analysis.scene_modes` (real risers from the example scenes); the
references are those of :mod:`verification.references.dynamics`.

About the Gregory & Paidoussis comparison (what the reference really is)
-----------------------------------------------------------------------
The per-beta ``u_cr`` records compare the model with the *exact method* of
Gregory & Paidoussis (1966) -- the 4x4 characteristic determinant of the exact
solution of the scalar equation eta'''' + u^2 eta'' + 2 sqrt(beta) u eta_t' +
eta_tt = 0 -- **recomputed here** (:func:`verification.references.dynamics.cantilever_flutter`),
not numbers read off the 1966 paper: the published stability curve is a figure,
and the only published numbers at hand (``/work/shared/REFERENCES.md``) are
u_cr ~ 5.6 at beta = 0.2 (Paidoussis 1998, two digits), Beck's P L^2/EI = 20.05
at beta = 0 and the S-shaped parts "near beta ~ 0.3, 0.69, 0.92".  Those anchors
are separate records with tolerances set by the digits quoted.  The model side is
independent of the reference: a Chebyshev collocation of the generated six-state
first-order system (T, Q, Omega, phi, x, y, v, omega ...), with the flow entering
through the generated Coriolis and effective-tension terms, against a
determinant of exponentials of the scalar fourth-order equation.

Cases
-----
``dynamics.string`` / ``tensioned_beam`` / ``clamped_free`` / ``out_of_plane_3d``
    frequencies against Rayleigh / Euler-Bernoulli closed forms;
``dynamics.euler_zero_frequency``
    the load at which the lowest frequency reaches zero against the static
    solver's bifurcation (:func:`verification.builders.columns.euler_critical_load`), 1e-6;
``dynamics.beck``
    the follower-loaded column flutters at Beck's load;
``dynamics.pipe_divergence``
    u = pi, 2 pi for several beta, and the shift u^2 = P_cr - Pi + Gamma with wall
    tension and pressurisation;
``dynamics.cantilever_flutter``
    one record per beta (u_cr; omega_cr beside), the stability map as a figure;
``dynamics.cantilever_flutter.published``
    the published anchors (u_cr(0.2) ~ 5.6, the S-shape locations);
``dynamics.free_end_bc``
    T(L) = -rho_i c^2 A_i (right) vs T(L) = 0 (wrong): growth rates against u;
``dynamics.ablation.*``
    centrifugal, Coriolis and effective-rigidity terms dropped in turn;
``dynamics.convergence``
    eigenvalue error against the Chebyshev degree (exponential);
``dynamics.moordyn.fairlead_tension`` (:mod:`verification.cases.dynamics_moordyn`, not quick:
    ~17 min, its own time limit)
    the time-domain solver's fairlead tension on the catenary line in surge against MoorDyn's
    at 25 .. 200 segments, with the work-precision records and the speed ratio of the same runs;
``dynamics.scene.*``
    modes of the steel-catenary and lazy-wave scenes: periods (info) and their
    convergence with resolution; the SCR's planar modes against the in-plane
    modes of the 3-D model (invariance);
``dynamics.time.*``
    the time-domain solver started in a mode against that mode: period, shape,
    decay by drag, growth and decay about the cantilever's flutter speed
    (:mod:`verification.cases.dynamics_time`, registered from here).
``dynamics.waves.*``
    the time-domain solver: an axial wave in a taut bar against d'Alembert, and
    its ringing against rho_inf (:mod:`verification.cases.dynamics_waves`).
``dynamics.energy.*``
    the time-domain solver's energy balance: conserved to second order in dt at rho_inf = 1, and
    at rho_inf < 1 each mode losing energy at the rate of the method's amplification
    (:mod:`verification.cases.dynamics_energy`).
"""
from __future__ import annotations

import functools
import math

import numpy as np
from scipy import special

import analysis
from solvers import modes as md

from . import dynamics_energy, dynamics_waves
from ..builders import pipes as mc
from ..builders import user_path as up
from ..builders.columns import euler_critical_load
from ..references import dynamics as ref
from ..registry import Case, Measurement, register, verify_command
from . import dynamics_damping, dynamics_moordyn, dynamics_time

GP = ("Gregory & Paidoussis (1966) exact method (characteristic determinant), recomputed in "
      "verification.references.dynamics.cantilever_flutter")


# --------------------------------------------------------------------------- #
# frequencies                                                                 #
# --------------------------------------------------------------------------- #
def comparisons(name: str, rows, **extra) -> list[Measurement]:
    return [Measurement(value=r.computed, reference=r.reference, variant=extra.get("variant"),
                        details={"mode": r.case, "command": verify_command(name)}) for r in rows]


def string_frequencies_case() -> list[Measurement]:
    """Taut-string frequencies: with the model's bending and stretch factors, and the bare formula."""
    rows = mc.string_case()
    corrected = [r for r in rows if "corrected" in r.case]
    raw = [r for r in rows if "raw" in r.case]
    out = comparisons("dynamics.string", corrected)
    # the bare string formula: the bending stiffness EI k^2/T shifts omega by ~EI k^2/(2T) <= 1.3e-4
    out += [Measurement(value=r.computed, reference=r.reference, tolerance=2e-4, metric="omega (bare string formula)",
                        details={"mode": r.case, "command": verify_command("dynamics.string"),
                                 "tolerance_reason": "the model keeps EI = 1e-2 N m^2: omega^2 = omega_string^2 "
                                                     "(1 + EI k^2/T) differs by EI k^2/(2T) = 1.2e-4 at n = 5"})
            for r in raw]
    return out


def tensioned_beam_case() -> list[Measurement]:
    """Frequencies of the pinned-pinned beam under tension against the closed form."""
    return comparisons("dynamics.tensioned_beam", mc.tensioned_beam_case())


def clamped_free_case() -> list[Measurement]:
    """Frequencies of the cantilever beam against (beta_j L)^2."""
    return comparisons("dynamics.clamped_free", mc.clamped_free_case())


def out_of_plane_case() -> list[Measurement]:
    """In-plane, out-of-plane and torsion frequencies of the dynamic3d pipe."""
    return comparisons("dynamics.out_of_plane_3d", mc.out_of_plane_case())


def euler_zero_frequency_case() -> list[Measurement]:
    """The load at which the lowest frequency reaches zero against the static solver's bifurcation."""
    out = []
    for c in mc.euler_cases():
        support = c.case.split()[-1]
        static = euler_critical_load(support)
        out.append(Measurement(value=c.computed, reference=static.value,
                               details={"support": support, "closed_form": c.reference,
                                        "static_bifurcation_bracket": static.lam_tol,
                                        "command": verify_command("dynamics.euler_zero_frequency")}))
    return out


@functools.lru_cache(maxsize=1)
def beck_model():
    """The follower-loaded column's flutter load (cached: two cases use it)."""
    return mc.beck_case()


def beck_flutter_case() -> list[Measurement]:
    """Beck's follower column: the flutter load against the exact method."""
    c = beck_model()
    return [Measurement(value=c.computed, reference=c.reference,
                        details={"reference_method": "beck_critical_load: coalescence of the two lowest real "
                                                     "zeros of the beta = 0 determinant",
                                 "command": verify_command("dynamics.beck")})]


# --------------------------------------------------------------------------- #
# supported pipes                                                             #
# --------------------------------------------------------------------------- #
#: (support, Gamma, Pi) of the tension/pressure shift cases.
SHIFTS = (("pinned-pinned", 5.0, 0.0), ("pinned-pinned", 0.0, 3.0), ("pinned-pinned", 4.0, 6.0),
          ("clamped-clamped", 10.0, 0.0), ("clamped-clamped", 0.0, 20.0))


def pipe_divergence_case() -> list[Measurement]:
    """Divergence speeds of supported pipes, and their shift with wall tension and pressure."""
    out = comparisons("dynamics.pipe_divergence", mc.pipe_divergence_cases())
    for support, G, P in SHIFTS:
        u_ref = ref.supported_pipe_divergence(support, Gamma=G, Pi=P)
        sup = tuple(support.split("-"))
        th = md.threshold(lambda u: mc.tensioned_pipe_problem(u, 0.2, sup, G, P), 0.9 * u_ref, 1.1 * u_ref,
                          kind="divergence", xtol=1e-10, n=mc.N_CASES, k=8)
        out.append(Measurement(value=th.value, reference=u_ref,
                               details={"mode": f"{support} Gamma={G:g} Pi={P:g} beta=0.2",
                                        "closed_form": "u^2 = P_cr L^2/EI - Pi + Gamma",
                                        "command": verify_command("dynamics.pipe_divergence")}))
    return out


# --------------------------------------------------------------------------- #
# cantilever flutter                                                          #
# --------------------------------------------------------------------------- #
#: The beta of the per-beta records: across (0, 1), including the S-shaped parts, where one
#: beta has three crossings (loss, regain, loss of stability).  The S's of the reference
#: (:func:`verification.references.dynamics.locate_s_shape`, measured): beta in [0.2931, 0.2972],
#: [0.6492, 0.6953], [0.8455, 0.9246]; 0.295, 0.65, 0.68, 0.85 and 0.9 lie inside.
FLUTTER_BETAS = (0.05, 0.1, 0.2, 0.25, 0.295, 0.3, 0.4, 0.5, 0.6, 0.65, 0.68, 0.7, 0.8, 0.85, 0.9, 0.95)

#: The FLUTTER_BETAS inside an S-shaped part.
S_BETAS = (0.295, 0.65, 0.68, 0.85, 0.9)

#: Search range of the reference crossings (above every u_cr of FLUTTER_BETAS: 17.7 at 0.95).
U_SEARCH = 26.0

#: The model is compared at every reference crossing up to u_cr + this (covers the loops of
#: the S-shaped parts: at beta = 0.9 the regain and loss are 1.1 and 2.8 above u_cr), and its
#: verdict checked on a unit grid up to there.
U_BEYOND = 3.0


@functools.lru_cache(maxsize=None)
def _reference_crossings(beta: float) -> tuple:
    return tuple(ref.cantilever_flutter(beta, u_max=U_SEARCH, n_modes=6, du=0.05, h0=0.2))


@functools.lru_cache(maxsize=None)
def flutter_comparison(beta: float) -> dict:
    """Model and reference crossings of the cantilever at beta (JSON-ready)."""
    cr = _reference_crossings(beta)
    first = next(c for c in cr if c.destabilising)
    # a round u_max: the reference's branch tracking runs on the grid linspace(0, u_max, ...), and
    # on some odd grids (beta = 0.95, u_max = 20.6696) it abandons the crossing branch (NaN)
    u_max = math.ceil(2.0 * (first.u + U_BEYOND)) / 2.0
    again = [c for c in mc.reference_crossings(beta, u_max) if c.destabilising]
    if not again or abs(again[0].u - first.u) > 1e-9 * first.u:
        raise RuntimeError(f"beta = {beta}: the reference's first crossing depends on its sampling grid "
                           f"({first.u} on [0, {U_SEARCH}], {again[0].u if again else None} on [0, {u_max}])")
    comps, grid = mc.cantilever_flutter_model(beta, u_max=u_max)
    model_first = next(c for c in comps if c.destabilising)
    return {"beta": beta, "u_cr": model_first.u_model, "u_cr_reference": model_first.u_reference,
            "omega_cr": model_first.omega_model, "omega_cr_reference": model_first.omega_reference,
            "crossings": [{"u": c.u_model, "u_reference": c.u_reference, "omega": c.omega_model,
                           "omega_reference": c.omega_reference, "destabilising": c.destabilising} for c in comps],
            "grid_points": len(grid), "grid_disagreements": [g[0] for g in grid if g[1] != g[2]],
            "u_max": u_max}


@functools.lru_cache(maxsize=1)
def stability_map(step: float = 0.025) -> list[dict]:
    """Reference crossings (u, destabilising) on a beta grid over (0, 1]: the S-shaped curve."""
    rows = []
    for beta in np.round(np.arange(step, 1.0 + 1e-9, step), 6):
        cr = ref.cantilever_flutter(float(beta), u_max=U_SEARCH, n_modes=6, du=0.05, h0=0.2)
        rows.append({"beta": float(beta), "crossings": [(c.u, c.destabilising) for c in cr]})
    return rows


def stability_figure(comps: list[dict]) -> dict:
    ref_x, ref_y = [], []
    for row in stability_map():
        for u, _ in row["crossings"]:
            ref_x.append(row["beta"])
            ref_y.append(u)
    u_beck, _ = ref.beck_critical_load()
    cx = [0.0] + [c["beta"] for c in comps for _ in c["crossings"]]
    cy = [u_beck] + [x["u"] for c in comps for x in c["crossings"]]
    return {"title": "Cantilevered pipe: flutter boundary u_cr(beta) (every crossing of Im omega = 0)",
            "x_label": "mass ratio beta = M/(M+m) [-]", "y_label": "u = U L sqrt(M/EI) [-]",
            "log_x": False, "log_y": False, "kind": "scatter",
            "series": [{"label": "G&P exact method (recomputed), beta step 0.025", "x": ref_x, "y": ref_y,
                        "role": "reference"},
                       {"label": "generated dynamic2d, Chebyshev (beta = 0: Beck follower column)", "x": cx, "y": cy,
                        "role": "computed"}],
            "command": verify_command("dynamics.cantilever_flutter")}


def cantilever_flutter_case() -> list[Measurement]:
    """Every flutter crossing of the cantilevered pipe at FLUTTER_BETAS against G&P; the stability map."""
    comps = [flutter_comparison(b) for b in FLUTTER_BETAS]
    fig = stability_figure(comps)
    out = []
    for i, c in enumerate(comps):
        details = {"beta": c["beta"], "omega_cr": c["omega_cr"], "omega_cr_reference": c["omega_cr_reference"],
                   "source": GP, "crossings": c["crossings"], "grid_disagreements": c["grid_disagreements"],
                   "grid_points": c["grid_points"], "u_max": c["u_max"],
                   "command": verify_command("dynamics.cantilever_flutter")}
        if i == 0:
            details["figures"] = [fig]
        out.append(Measurement(value=c["u_cr"], reference=c["u_cr_reference"], variant="dynamic2d",
                               metric="u_cr", details=details))
        out.append(Measurement(value=c["omega_cr"], reference=c["omega_cr_reference"], metric="omega_cr",
                               details={"beta": c["beta"], "source": GP,
                                        "command": verify_command("dynamics.cantilever_flutter")}))
        for x in c["crossings"]:
            if x["u"] == c["u_cr"]:
                continue
            out.append(Measurement(value=x["u"], reference=x["u_reference"], metric="u of a further crossing",
                                   details={"beta": c["beta"], "destabilising": x["destabilising"],
                                            "omega": x["omega"], "omega_reference": x["omega_reference"],
                                            "s_shaped": c["beta"] in S_BETAS, "source": GP,
                                            "command": verify_command("dynamics.cantilever_flutter")}))
        out.append(Measurement(value=float(len(c["grid_disagreements"])), reference=0.0, metric="grid_disagreements",
                               tolerance=0.0, details={"beta": c["beta"], "tolerance_reason":
                                                       "a count: the model's verdict (flutter or not) must equal "
                                                       "the reference's at every grid point",
                                                       "command": verify_command("dynamics.cantilever_flutter")}))
    return out


def published_anchors_case() -> list[Measurement]:
    """The published numbers: u_cr(0.2), Beck's load and the beta of the S-shaped jumps."""
    out = []
    c = flutter_comparison(0.2)
    out.append(Measurement(value=c["u_cr"], reference=5.6, metric="u_cr(beta=0.2)", tolerance=0.05,
                           details={"source": "Paidoussis (1998) vol. 1 ch. 3 quotes u_cr ~ 5.6 at beta = 0.2",
                                    "tolerance_reason": "half a unit of the last quoted digit",
                                    "command": verify_command("dynamics.cantilever_flutter.published")}))
    u_beck, _ = ref.beck_critical_load()
    out.append(Measurement(value=beck_model().computed, reference=20.05, metric="P_cr L^2/EI (beta = 0, Beck)",
                           tolerance=0.005, details={"source": "Beck (1952); Ziegler (1968) sec. 4.4: 20.05",
                                                     "tolerance_reason": "half a unit of the last quoted digit",
                                                     "command": verify_command("dynamics.cantilever_flutter.published")}))
    # S-shaped parts: where u_cr(beta) jumps up (bisection between a beta below and one above the jump)
    for beta_pub, lo, hi in S_WINDOWS:
        jump = s_jump(lo, hi)
        out.append(Measurement(value=jump["beta"], reference=beta_pub, metric="beta of the S-shaped jump",
                               tolerance=0.015,
                               details={"source": "REFERENCES.md: S-shaped segments near beta ~ 0.3, 0.69, 0.92",
                                        **jump, "reference_method": GP,
                                        "tolerance_reason": "the published locations are quoted to two digits "
                                                            "(+-0.01); the jump is located to 1e-3",
                                        "command": verify_command("dynamics.cantilever_flutter.published")}))
    return out


#: (published beta, a beta below the jump, one above): windows around the grid jumps of
#: ``python -m verification.references.dynamics`` (u_cr 6.76 -> 8.27 between 0.28 and 0.30,
#: 10.75 -> 12.77 between 0.68 and 0.70, 14.64 -> 17.55 between 0.92 and 0.94).
S_WINDOWS = ((0.3, 0.27, 0.31), (0.69, 0.67, 0.71), (0.92, 0.91, 0.95))


def _u_cr_reference(beta: float) -> float:
    return next(x.u for x in _reference_crossings(round(float(beta), 10)) if x.destabilising)


@functools.lru_cache(maxsize=None)
def s_jump(lo: float, hi: float, tol: float = 1e-3) -> dict:
    """The beta where the reference u_cr(beta) jumps up between lo and hi, by bisection to ``tol``."""
    u_lo, u_hi = _u_cr_reference(lo), _u_cr_reference(hi)
    if u_hi - u_lo < 0.5:
        raise RuntimeError(f"no jump of u_cr between beta = {lo} and {hi} ({u_lo:.4g}, {u_hi:.4g})")
    mid_u = 0.5 * (u_lo + u_hi)
    a, b = lo, hi
    while b - a > tol:
        m = 0.5 * (a + b)
        a, b = (m, b) if _u_cr_reference(m) < mid_u else (a, m)
    return {"beta": 0.5 * (a + b), "bracket": [a, b], "u_cr_below": _u_cr_reference(a), "u_cr_above": _u_cr_reference(b)}


# --------------------------------------------------------------------------- #
# the free end and the ablations                                              #
# --------------------------------------------------------------------------- #
FREE_END_U = tuple(np.round(np.arange(0.5, 10.01, 0.5), 6))


@functools.lru_cache(maxsize=1)
def free_end_growth(beta: float = 0.2) -> dict:
    """max Re lambda against u for the right (T(L) = -rho_i c^2 A_i) and the wrong (T(L) = 0) free end."""
    right, wrong = [], []
    for u in FREE_END_U:
        for store, cf in ((right, True), (wrong, False)):
            res = md.solve_modes(mc.pipe_problem(u, beta, ("clamped", "free"), centrifugal=cf),
                                 n=mc.N_FLUTTER, k=mc.K_CASES)
            store.append(float(res.eigenvalues.real.max()))
    return {"u": list(FREE_END_U), "right": right, "wrong": wrong}


def free_end_case() -> list[Measurement]:
    """Growth rates of the cantilever with the right and the wrong free-end tension."""
    g = free_end_growth()
    c = flutter_comparison(0.2)
    fig = {"title": "Cantilever, beta = 0.2: growth rate with the right and the wrong free-end condition",
           "x_label": "u [-]", "y_label": "max Re lambda [sqrt(EI/(m L^4))]", "log_x": False, "log_y": False,
           "kind": "line",
           "series": [{"label": "T(L) = -(p + rho_i c^2) A_i (right: effective tension of a discharging end)",
                       "x": g["u"], "y": g["right"], "role": "computed"},
                      {"label": "T(L) = 0 (wrong: drops the centrifugal term)", "x": g["u"], "y": g["wrong"],
                       "role": "computed"},
                      {"label": "stability boundary Re lambda = 0", "x": [g["u"][0], g["u"][-1]], "y": [0.0, 0.0],
                       "role": "reference"}],
           "command": verify_command("dynamics.free_end_bc")}
    above = [i for i, u in enumerate(g["u"]) if u > c["u_cr"] + 0.2]
    return [Measurement(value=max(g["wrong"]), reference=0.0, metric="max Re lambda, T(L)=0, u <= 10",
                        sense="at_most", tolerance=0.0,
                        details={"theory": "with T0 = 0 only the Coriolis term acts on the cantilever; it removes "
                                           "energy (power -2 c rho_i A_i eta_t(L) ... through the free end): stable",
                                 "figures": [fig], "u": g["u"], "growth_wrong": g["wrong"], "growth_right": g["right"],
                                 "tolerance_reason": "a sign: no growth at all",
                                 "command": verify_command("dynamics.free_end_bc")}),
            Measurement(value=min(g["right"][i] for i in above), reference=0.0,
                        metric="min Re lambda_max, right BC, u_cr + 0.2 < u <= 10", sense="at_least", tolerance=0.0,
                        details={"u_cr": c["u_cr"], "tolerance_reason": "a sign: flutter above u_cr",
                                 "command": verify_command("dynamics.free_end_bc")})]


def coriolis_ablation_case() -> list[Measurement]:
    """The cantilever without the Coriolis term flutters at Beck's load."""
    abl = mc.cantilever_ablations()
    u_nc, u_beck = abl["no Coriolis"]
    return [Measurement(value=u_nc, reference=u_beck, metric="u_cr without Coriolis (beta = 0.2)",
                        details={"theory": "without 2 c rho_i A_i omega the cantilever is Beck's follower column "
                                           "(u^2 = P L^2/EI): flutter at u = sqrt(20.05) for every beta",
                                 "with_coriolis_u_cr": flutter_comparison(0.2)["u_cr"],
                                 "command": verify_command("dynamics.ablation.coriolis")})]


def rigidity_ablation_case() -> list[Measurement]:
    """The effective rigidity EI - c^2 J_i lowers the divergence speed as the closed form says."""
    j = 0.01
    u_ref = ref.pinned_pipe_divergence_with_ji(j)
    th = md.threshold(lambda u: mc.pipe_problem(u, 0.2, ("pinned", "pinned"), ji_ratio=j), 0.9 * u_ref,
                      1.1 * u_ref, kind="divergence", xtol=1e-10, n=mc.N_CASES, k=8)
    th0 = md.threshold(lambda u: mc.pipe_problem(u, 0.2, ("pinned", "pinned"), ji_ratio=0.0), 0.9 * math.pi,
                       1.1 * math.pi, kind="divergence", xtol=1e-10, n=mc.N_CASES, k=8)
    return [Measurement(value=th.value, reference=u_ref, metric="u_div with EI_e = EI - c^2 J_i",
                        details={"j": j, "closed_form": "u^2 = pi^2/(1 + pi^2 j)", "without_Ji": th0.value,
                                 "shift": th.value - th0.value,
                                 "theory": "the effective rigidity lowers the divergence speed",
                                 "command": verify_command("dynamics.ablation.rigidity")}),
            Measurement(value=th.value - th0.value, reference=u_ref - math.pi, metric="shift of u_div by J_i",
                        details={"command": verify_command("dynamics.ablation.rigidity")})]


def centrifugal_ablation_case() -> list[Measurement]:
    """Without the centrifugal term neither the cantilever flutters nor the pinned pipe diverges."""
    g = free_end_growth()
    th = md.threshold(lambda u: mc.pipe_problem(u, 0.2, ("pinned", "pinned")), 0.9 * math.pi, 1.1 * math.pi,
                      kind="divergence", xtol=1e-10, n=mc.N_CASES, k=8)
    res = md.solve_modes(mc.pipe_problem(1.2 * math.pi, 0.2, ("pinned", "pinned"), centrifugal=False),
                         n=mc.N_CASES, k=8)
    w1 = res.natural_frequencies()[0]
    return [Measurement(value=float(max(g["wrong"])), reference=0.0, sense="at_most", tolerance=0.0,
                        metric="cantilever max Re lambda without the centrifugal term",
                        details={"theory": "no flutter without u^2 eta''", "tolerance_reason": "a sign",
                                 "command": verify_command("dynamics.ablation.centrifugal")}),
            Measurement(value=float(res.stability.verdict == "stable"), reference=1.0, tolerance=0.0,
                        metric="pinned-pinned stable at u = 1.2 pi without the centrifugal term",
                        details={"theory": "without u^2 eta'' there is no divergence: at 1.2 pi (beyond u_div = "
                                           f"{th.value:.10g} with it) the gyroscopic pipe stays neutrally stable",
                                 "max_growth": float(res.stability.growth),
                                 "lowest_frequency": float(w1),
                                 "tolerance_reason": "a verdict: an eigenvalue whose real part is above 1e-8 "
                                                     "|lambda| is growth; a conservative spectrum leaves the "
                                                     "imaginary axis by rounding only",
                                 "command": verify_command("dynamics.ablation.centrifugal")})]


# --------------------------------------------------------------------------- #
# convergence                                                                 #
# --------------------------------------------------------------------------- #
def degree_convergence_case() -> list[Measurement]:
    """Exponential convergence of the eigenvalues in the Chebyshev degree, down to the EA floor."""
    study = mc.convergence_study(degrees=(6, 8, 10, 12, 14, 16, 18, 20, 24))
    n = np.array([d for d, _ in study], dtype=float)
    err = np.array([e for _, e in study])          # (levels, 4)
    worst = err.max(axis=1)
    pre = n <= 14                                   # before the EA floor (~1.3e-11)
    rate = -np.polyfit(n[pre], np.log10(worst[pre]), 1)[0]
    fig = {"title": "Clamped-free pipe (u = 5, beta = 0.2): eigenvalue error vs Chebyshev degree",
           "x_label": "degree n per segment [-]", "y_label": "relative error of lambda [-]",
           "log_x": False, "log_y": True, "kind": "line",
           "series": [{"label": f"mode {j + 1}", "x": list(map(float, n)), "y": [float(v) for v in err[:, j]],
                       "role": "computed"} for j in range(err.shape[1])]
           + [{"label": "EA floor 1.3e-11 (e0 = T0/EA of EA = 1e12)", "x": [float(n[0]), float(n[-1])],
               "y": [1.3e-11, 1.3e-11], "role": "reference"}],
           "command": verify_command("dynamics.convergence")}
    return [Measurement(value=float(rate), reference=0.5, metric="log10 error decrease per degree",
                        sense="at_least", tolerance=0.0,
                        details={"h": list(map(float, 1.0 / n)), "degrees": list(map(float, n)),
                                 "error": [float(v) for v in worst], "expected": "exponential", "figures": [fig],
                                 "tolerance_reason": "an algebraic order p would give p/(n ln 10) ~ 0.17 per "
                                                     "degree at n = 10 for p = 4, falling with n; exponential "
                                                     "convergence (analytic coefficients) keeps a constant rate: "
                                                     "0.5 separates the two",
                                 "command": verify_command("dynamics.convergence")}),
            Measurement(value=float(worst[-1]), reference=0.0, metric="error at n = 24", sense="at_most",
                        tolerance=1e-10, details={"tolerance_reason": "the EA floor is 1.3e-11; 1e-10 is its "
                                                                      "order with a margin",
                                                  "command": verify_command("dynamics.convergence")})]


# --------------------------------------------------------------------------- #
# real risers                                                                 #
# --------------------------------------------------------------------------- #
SCENE_MODES = 10


@functools.lru_cache(maxsize=None)
def scene_result(path: str, rtol: float = 1e-8):
    return analysis.scene_modes(analysis.load_scene(path), n_modes=SCENE_MODES, rtol=rtol, static_tol=1e-9)


def scene_modes_case(path: str) -> list[Measurement]:
    """Periods of the scene's lowest modes (data), their resolution study, and the stability verdict."""
    r = scene_result(path)
    cmd = f"riser modes {path} --n {SCENE_MODES} --rtol 1e-8"
    hist = r.info["resolution"]
    s = np.linspace(0.0, r.scene.length, 201)
    r0 = r.static_positions(s)
    shapes = []
    for q in range(min(4, len(r.modes))):
        d = r.shape(q, s).real
        scale = 0.05 * float(np.ptp(r0[0]))
        shapes.append({"label": f"mode {q + 1} (T = {r.modes[q].period:.4g} s)", "x": list(map(float, r0[0] + scale * d[0])),
                       "y": list(map(float, r0[1] + scale * d[1])), "role": "computed"})
    figs = [{"title": f"{r.scene.name}: convergence of the {SCENE_MODES} lowest eigenvalues",
             "x_label": "Chebyshev degree n per segment [-]", "y_label": "max relative change n -> 1.5 n [-]",
             "log_x": False, "log_y": True, "kind": "line",
             "series": [{"label": "max |lambda(n) - lambda(1.5 n)|/|lambda|", "x": [float(h["degree"]) for h in hist],
                         "y": [float(h["max_rel_change"]) for h in hist], "role": "computed"}], "command": cmd},
            {"title": f"{r.scene.name}: mode shapes (x, y) over the static shape", "x_label": "x [m]", "y_label": "y [m]",
             "log_x": False, "log_y": False, "kind": "line", "aspect_equal": True,
             "series": [{"label": "static shape", "x": list(map(float, r0[0])), "y": list(map(float, r0[1])),
                         "role": "reference"}] + shapes, "command": cmd}]
    out = []
    for m in r.modes:
        out.append(Measurement(value=m.period, reference=None, metric=f"period mode {m.index}", units="s",
                               sense="info", variant=r.info["variant"],
                               details={"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio,
                                        "direction": m.direction, "error_estimate": m.error_estimate,
                                        "residual": m.residual, "command": cmd,
                                        **({"figures": figs} if m.index == 1 else {})}))
    out.append(Measurement(value=hist[-1]["max_rel_change"], reference=0.0, metric="max rel. change n -> 1.5 n",
                           sense="at_most", tolerance=1e-8,
                           details={"degree": r.info["degree"], "history": hist, "static_tol": 1e-9,
                                    "tolerance_reason": "the target of the adaptive degree (exponential convergence "
                                                        "makes the change at n the error at n to within a factor "
                                                        "of the next change); fails if not reached by degree 240",
                                    "command": cmd}))
    out.append(Measurement(value=float(r.verdict == "stable"), reference=1.0, metric="stable", tolerance=0.0,
                           sense="two_sided",
                           details={"tolerance_reason": "a riser hanging in still water is stable: every "
                                                        "Re lambda <= 0 (the linearised drag about zero current "
                                                        "only damps)", "command": cmd}))
    return out


#: Out-of-plane modes compared with the taut-string (WKB) estimate: n = 2..8.
WKB_MODES = (2, 8)


def string_transit_time(problem: md.LinearProblem, points: int = 4001) -> float:
    """tau = int_0^L sqrt(m_eff / T) ds [s] of the static state, m_eff = m + C_a rho_w pi D_h^2/4 (added mass)."""
    from scipy.integrate import trapezoid

    row = problem.module.STATE_INDEX
    tau = 0.0
    for k, seg in enumerate(problem.segments):
        s = np.linspace(seg.s0, seg.s1, points)
        p = problem.params_at(k, s)
        m_eff = np.broadcast_to(p["m"] + p.get("C_a", 0.0) * p.get("rho_w", 0.0) * np.pi * p.get("D_h", 0.0) ** 2 / 4,
                                s.shape)
        tau += float(trapezoid(np.sqrt(m_eff / problem.static[k](s)[row["T"]]), s))
    return tau


#: Rotation of the SCR about the vertical for the 3-D comparison (deg): any angle off the x-y
#: plane makes the scene 3-D; 30 deg keeps the Euler angle theta far from its singularity.
ROTATION_DEG = 30.0


def scr_planar_vs_3d_case():
    """The SCR's planar modes among the modes of the same riser rotated about the vertical (3-D model)."""
    import dataclasses as dc

    path = "scenes/steel_catenary_riser.toml"
    scene = analysis.load_scene(path)
    planar = scene_result(path)
    a = math.radians(ROTATION_DEG)
    x_top, y_top, _ = scene.top.position
    top = dc.replace(scene.top, position=(x_top * math.cos(a), y_top, x_top * math.sin(a)))
    rotated = dc.replace(scene, top=top)
    r3 = analysis.scene_modes(rotated, n_modes=3 * SCENE_MODES + 6, rtol=1e-8, static_tol=1e-9)
    s = np.linspace(0.0, scene.length, 201)
    normal = np.array([-math.sin(a), 0.0, math.cos(a)])
    share = []
    for q in range(len(r3.modes)):
        d = np.abs(r3.shape(q, s)) ** 2
        dn = np.abs(np.tensordot(normal, r3.shape(q, s), axes=1)) ** 2
        share.append(float(dn.sum() / d.sum()))
    inplane = [m for m, sh in zip(r3.modes, share) if sh < 0.5]
    lam3 = np.array([m.eigenvalue for m in inplane])
    cmd = verify_command("dynamics.scene.steel_catenary.planar_vs_3d")
    out = []
    for m in planar.modes:
        j = int(np.argmin(np.abs(lam3 - m.eigenvalue)))
        out.append(Measurement(value=float(abs(lam3[j] - m.eigenvalue) / abs(m.eigenvalue)), reference=0.0,
                               metric=f"planar vs 3-D (rotated {ROTATION_DEG:g} deg), mode {m.index}",
                               sense="at_most", tolerance=1e-7, variant=r3.info["variant"],
                               details={"planar_lambda": [m.eigenvalue.real, m.eigenvalue.imag],
                                        "3d_lambda": [float(lam3[j].real), float(lam3[j].imag)],
                                        "3d_degree": r3.info["degree"], "planar_degree": planar.info["degree"],
                                        "tolerance_reason": "both resolved to 1e-8 (adaptive degree) about statics "
                                                            "solved to 1e-9; the in-plane problem decouples exactly "
                                                            "and a rotation about the vertical changes nothing",
                                        "command": cmd}))
    # out-of-plane modes: the seabed is frictionless, so the whole riser moves sideways like a taut
    # string of tension T(s) and mass m + C_a rho_w pi D^2/4: omega_n ~ n pi / tau, tau = int sqrt(m_eff/T) ds
    tau = string_transit_time(planar.problem)
    w_out = [2 * math.pi / m.period for m, sh in zip(r3.modes, share) if sh >= 0.5]
    for n_, w in enumerate(w_out[:WKB_MODES[1]], start=1):
        if n_ < WKB_MODES[0]:
            continue
        out.append(Measurement(value=w, reference=n_ * math.pi / tau, tolerance=0.02 * n_ * math.pi / tau,
                               metric=f"out-of-plane omega_{n_} vs taut string (WKB)", units="rad/s",
                               sense="two_sided", variant=r3.info["variant"],
                               details={"tau_s": tau, "ratio": w * tau / (n_ * math.pi),
                                        "tolerance_reason": "relative 2 %: bending raises omega by ~EI k^2/(2T) "
                                                            "<= 1.4 % at n = 8 where T is lowest (touchdown); the "
                                                            "WKB error of a string with slowly varying T is < 1 % "
                                                            "from n = 2 (n = 1: 7 %, not checked)",
                                        "command": cmd}))
    out.append(Measurement(value=float(len(r3.modes) - len(inplane)), reference=None,
                           metric="out-of-plane modes among the 3-D ones", sense="info",
                           details={"periods_out_of_plane": [m.period for m, sh in zip(r3.modes, share) if sh >= 0.5],
                                    "periods_in_plane": [m.period for m in inplane], "command": cmd}))
    return out


def cantilever_scene_case() -> list[Measurement]:
    """Flutter of the cantilever-pipe scene found with ``riser modes --vary contents.flow_speed``, against G&P
    at its beta."""
    path = "scenes/cantilever_pipe_conveying_fluid.toml"
    scene = analysis.load_scene(path)
    # from c = 0: each static solve starts from the previous one (Newton fails from the straight
    # guess beyond ~150 m/s)
    tr = analysis.trace_scene(scene, "contents.flow_speed", 0.0, 400.0, steps=17, n_modes=4, degree=24, xtol=0.01)
    th = [x for x in tr.thresholds if x["kind"] == "flutter"]
    if not th:
        raise RuntimeError(f"{path}: no flutter between 0 and 400 m/s ({tr.verdicts})")
    seg = scene.segments[0]
    EI, L = float(seg.EI_eta.at(0.0)), seg.length
    M = scene.contents.density * analysis.inner_area(seg)
    m_total = float(seg.mass_per_length.at(0.0)) + M
    beta = M / m_total
    # G&P's u_cr is the neutral point (Re lambda = 0); the verdict's change lies above it by the
    # growth the model's accuracy leaves uncounted (analysis.modes.model_growth_rtol)
    at = th[0]["neutral"] if th[0].get("neutral") else th[0]
    c_cr = at["value"]
    u = c_cr * L * math.sqrt(M / EI)
    gp = next(c for c in ref.cantilever_flutter(beta, u_max=14.0, n_modes=6, du=0.05, h0=0.2) if c.destabilising)
    omega = abs(at["eigenvalue_im"]) * L ** 2 * math.sqrt(m_total / EI)
    cmd = f"riser modes {path} --vary contents.flow_speed --from 0 --to 400 --steps 17 --xtol 0.01"
    return [Measurement(value=u, reference=gp.u, metric="u_cr of the scene", variant="scene",
                        details={"beta": beta, "c_cr_m_s": c_cr, "bracket_m_s": at["bracket"],
                                 "omega_cr": omega, "omega_cr_reference": gp.omega, "source": GP,
                                 "departures": "gravity sag (tip 20 mm, 0.66 % of L), EI_e = EI - c^2 J_i "
                                               "(c^2 J_i / EI = 9e-4 at c_cr), rotary inertia J/(m L^2) ~ 3e-5, "
                                               "EA = 9.2e7 N", "command": cmd}),
            Measurement(value=omega, reference=gp.omega, metric="omega_cr of the scene (data)", sense="info",
                        details={"relative_difference": abs(omega - gp.omega) / gp.omega, "command": cmd})]


# --------------------------------------------------------------------------- #
# registration                                                                #
# --------------------------------------------------------------------------- #
# --------------------------------------------------------------------------- #
# the printed periods                                                         #
# --------------------------------------------------------------------------- #
#: The printed-period scenes (SI): a tube stretched by 1e-5 m over 10 m (T = 1 kN) and a
#: tube hanging from its top; both of outer diameter 0.02 m (user_path.string_text, chain_text).
PRINTED_STRING = dict(L=10.0, EA=1.0e9, EI=1.0e-2, mass=5.0, stretch=1.0e-5)
PRINTED_CHAIN = dict(L=10.0, EA=1.0e9, EI=1.0e-3, mass=2.0)
PRINTED_DIAMETER, PRINTED_MODES = 0.02, 4


def printed_string_case() -> list[Measurement]:
    """The periods ``riser modes --json`` prints for a tube stretched between pinned ends, against the
    Rayleigh beam: omega^2 (m (1 + e0) + J k^2) = EI k^4 + T k^2, J = m D^2/16 (the tube's rotary
    inertia), e0 = T/EA (the unstretched mass spread over the stretched length, as in dynamics.tensioned_beam)."""
    c = PRINTED_STRING
    doc = up.modes_json(up.string_text(c["L"], c["EA"], c["EI"], c["mass"], c["stretch"]), PRINTED_MODES, "string")
    T = c["EA"] * c["stretch"] / c["L"]
    J = c["mass"] * PRINTED_DIAMETER ** 2 / 16.0
    out = []
    for n, mode in enumerate(doc["modes"], start=1):
        k = n * math.pi / c["L"]
        omega = math.sqrt((c["EI"] * k ** 4 + T * k ** 2) / (c["mass"] * (1.0 + T / c["EA"]) + J * k ** 2))
        out.append(Measurement(value=mode["period_s"], reference=2.0 * math.pi / omega, variant=f"mode {n}",
                               details={**c, "T": T, "direction": mode["direction"], "message": doc["message"],
                                        "user_command": "riser modes SCENE --n 4 --json"}))
    return out


def printed_chain_case() -> list[Measurement]:
    """The periods ``riser modes --json`` prints for a heavy tube hanging from its top, against the
    hanging chain: omega_n = (j_0,n / 2) sqrt(g/L), j_0,n the zeros of J_0 (Rayleigh 1894 sec. 174)."""
    c = PRINTED_CHAIN
    doc = up.modes_json(up.chain_text(c["L"], c["EA"], c["EI"], c["mass"]), PRINTED_MODES, "chain")
    zeros = special.jn_zeros(0, len(doc["modes"]))
    return [Measurement(value=mode["period_s"], reference=2.0 * math.pi / (z / 2.0 * math.sqrt(up.G / c["L"])),
                        variant=f"mode {n}", details={**c, "direction": mode["direction"], "message": doc["message"],
                                                      "user_command": "riser modes SCENE --n 4 --json"})
            for n, (mode, z) in enumerate(zip(doc["modes"], zeros), start=1)]


#: The cable-mode scenes (SI; user_path.level_cable_text): 100 m of cable (EI = 0, 10 kg/m) between
#: supports at one level.  Taut: 100.02 m apart under g = 0.01 m/s^2 (T = 2.0e5 N, a sag of 6e-7 of
#: the span), a stretched string.  Sagging: 100 m apart under standard gravity with EA = 4.6e8 N: a
#: sag of 1/100 of the span and Irvine's lambda^2 = 24, where the first symmetric in-plane mode has
#: come within 15 % of the first antisymmetric one (they cross at 4 pi^2).
TAUT_CABLE = dict(L=100.0, span=100.02, EA=1.0e9, mass=10.0, gravity=0.01)
SAGGING_CABLE = dict(L=100.0, span=100.0, EA=4.6e8, mass=10.0, gravity=up.G)


def _by_family(doc: dict) -> list[tuple[str, int, dict]]:
    """The printed modes as (family "in plane" / "out of plane", its n-th of that family, mode)."""
    seen = {"y": 0, "z": 0}
    out = []
    for mode in doc["modes"]:
        direction = "y" if mode["direction"] in ("x", "y") else mode["direction"]
        seen[direction] = seen.get(direction, 0) + 1
        out.append(("in plane" if direction == "y" else "out of plane", seen[direction], mode))
    return out


def printed_taut_cable_case() -> list[Measurement]:
    """The periods ``riser modes --out-of-plane --json`` prints for a taut cable (EI = 0), in and out of
    its plane, against the stretched string omega_n = (n pi/L) sqrt(T/(m (1 + T/EA))), T the level
    elastic catenary's tension (computed here by its own equation)."""
    c = TAUT_CABLE
    doc = up.modes_json(up.level_cable_text(**c), 6, "taut_cable", out_of_plane=True)
    T = ref.level_cable_tension(c["L"], c["span"], c["EA"], c["mass"] * c["gravity"])
    omegas = ref.stretched_string_frequencies(3, c["L"], T, c["mass"], c["EA"])
    return [Measurement(value=mode["period_s"], reference=2.0 * math.pi / omegas[n - 1], variant=f"{family} {n}",
                        details={**c, "T": T, "direction": mode["direction"], "message": doc["message"],
                                 "user_command": "riser modes SCENE --n 6 --out-of-plane --json"})
            for family, n, mode in _by_family(doc)]


def printed_irvine_cable_case() -> list[Measurement]:
    """The periods ``riser modes --out-of-plane --json`` prints for a sagging cable (EI = 0) against
    Irvine's shallow-cable theory: out of plane omega_bar = pi, 2 pi; in plane the first symmetric
    mode (tan(omega_bar/2) = omega_bar/2 - (4/lambda^2)(omega_bar/2)^3) and the first antisymmetric, 2 pi."""
    c = SAGGING_CABLE
    doc = up.modes_json(up.level_cable_text(**c), 4, "sagging_cable", out_of_plane=True)
    cable = ref.irvine_cable(c["L"], c["span"], c["EA"], c["mass"], c["gravity"])
    expected = {("out of plane", 1): math.pi, ("out of plane", 2): 2.0 * math.pi,
                ("in plane", 1): cable.first_symmetric(), ("in plane", 2): 2.0 * math.pi}
    return [Measurement(value=mode["period_s"], reference=2.0 * math.pi / cable.omega(expected[(family, n)]),
                        variant=f"{family} {n}",
                        details={**c, "H": cable.H, "sag_ratio": cable.sag_ratio, "lambda2": cable.lambda2,
                                 "omega_bar": expected[(family, n)], "direction": mode["direction"],
                                 "message": doc["message"],
                                 "user_command": "riser modes SCENE --n 4 --out-of-plane --json"})
            for family, n, mode in _by_family(doc)]


def register_cases() -> None:
    """The straight-pipe and real-riser dynamics cases."""
    cheb = (f"Chebyshev collocation (rectangular, degree {mc.N_CASES}) converges exponentially; measured "
            "<= 6e-11 here (dynamics.convergence)")
    register(Case(name="dynamics.printed.taut_string", area="dynamics", variant="dynamic2d",
                  reference="Rayleigh beam under tension: omega^2 (m (1 + e0) + J k^2) = EI k^4 + T k^2, "
                            "k = n pi/L, J = m D^2/16, e0 = T/EA (Rayleigh 1894 sec. 123, 162)",
                  metric="printed period", units="s", tolerance=1e-7, relative=True,
                  tolerance_reason="riser modes raises the Chebyshev degree until the eigenvalues change by < "
                                   "1e-6 from n to 1.5 n, and the convergence is exponential, so the error at n is "
                                   "orders below (measured 3e-11); the formula is exact for the model; a period "
                                   "without the rotary inertia (2.5e-6 ... 4e-5) or the stretch (5e-7) of the "
                                   "tube, or of another mode, is outside",
                  compute=printed_string_case))
    register(Case(name="dynamics.printed.taut_cable", area="dynamics", variant="dynamic cable (on demand)",
                  reference="stretched string omega_n = (n pi/L) sqrt(T/(m (1 + T/EA))) (Rayleigh 1894 sec. 123), "
                            "T of the level elastic catenary (Irvine 1981, 2.2)",
                  metric="printed period", units="s", tolerance=2e-6, relative=True,
                  tolerance_reason="the formula is exact for the cable model's out-of-plane and antisymmetric "
                                   "in-plane modes (measured 1e-10); the symmetric in-plane ones carry Irvine's "
                                   "elastic-sag stiffening, lambda^2 = 1.3e-5 here (measured 5e-7); the periods "
                                   "without the stretch's 1 + T/EA are 1e-4 off",
                  compute=printed_taut_cable_case))
    register(Case(name="dynamics.printed.irvine_cable", area="dynamics", variant="dynamic cable (on demand)",
                  reference="Irvine & Caughey (1974), Irvine (1981) ch. 3: shallow cable, out of plane n pi, in "
                            "plane antisymmetric 2 n pi, symmetric tan(w/2) = w/2 - (4/lambda^2)(w/2)^3, "
                            "w = omega l/sqrt(H/m)",
                  metric="printed period", units="s", tolerance=8e-4, relative=True,
                  tolerance_reason="the shallow-cable theory drops terms of order (d/l)^2 = 1e-4 here: along the "
                                   "span the slope's square changes the tension and the mass per horizontal length "
                                   "by up to (4 d/l)^2 / 2 = 8 (d/l)^2 = 8e-4 (measured 1.4e-4 .. 3.1e-3 at "
                                   "d/l = 0.028, within 4 (d/l)^2); without the symmetric mode's elastic "
                                   "coupling it is 12 % off",
                  compute=printed_irvine_cable_case))
    register(Case(name="dynamics.printed.hanging_chain", area="dynamics", variant="dynamic2d",
                  reference="hanging chain omega_n = (j_0,n/2) sqrt(g/L) (Rayleigh 1894 sec. 174)",
                  metric="printed period", units="s", tolerance=2e-4, relative=True,
                  tolerance_reason="the tube has what the chain has not: bending (EI k^2/T ~ 2e-5 at the 4th "
                                   "mode) and rotary inertia (D^2 k^2/16 ~ 4e-5), and a bending layer "
                                   "(EI/w)^(1/3) = 0.04 m at its free end; measured 7e-7 (mode 1) to 9e-5 "
                                   "(mode 4); a wrong mode order or the string formula is off by > 1e-1",
                  compute=printed_chain_case))
    register(Case(name="dynamics.string", area="dynamics", variant="dynamic2d",
                  reference="taut string omega_n = n pi sqrt(T/m)/L (Rayleigh 1894 sec. 123) with the model's "
                            "bending and (1 + e0) factors applied exactly", metric="omega", units="rad/s",
                  tolerance=1e-10, relative=True, tolerance_reason=cheb + "; the corrected formula is exact",
                  compute=string_frequencies_case))
    register(Case(name="dynamics.tensioned_beam", area="dynamics", variant="dynamic2d",
                  reference="pinned-pinned beam under tension: omega^2 = (EI k^4 + T k^2)/(m (1 + T/EA))",
                  metric="omega", units="rad/s", tolerance=1e-9, relative=True, tolerance_reason=cheb,
                  compute=tensioned_beam_case))
    register(Case(name="dynamics.clamped_free", area="dynamics", variant="dynamic2d",
                  reference="cantilever omega_j = (beta_j L)^2 sqrt(EI/(m L^4)), cos x cosh x = -1",
                  metric="omega", units="rad/s", tolerance=1e-9, relative=True, tolerance_reason=cheb,
                  compute=clamped_free_case))
    register(Case(name="dynamics.out_of_plane_3d", area="dynamics", variant="dynamic3d",
                  reference="in-plane (EI_eta), out-of-plane (EI_xi) tensioned-beam and torsion n pi sqrt(GI_p/J) "
                            "frequencies", metric="omega", units="rad/s", tolerance=1e-9, relative=True,
                  tolerance_reason=cheb, compute=out_of_plane_case))
    register(Case(name="dynamics.euler_zero_frequency", area="dynamics", variant="dynamic2d",
                  reference="the static solver's bifurcation (verification.builders.columns.euler_critical_load: "
                            "continuation with det J sign test)", metric="P_cr L^2/EI", tolerance=1e-6,
                  relative=True,
                  tolerance_reason="the 1e-6 asked of a critical load; both sides are located to <= 1e-10",
                  compute=euler_zero_frequency_case))
    register(Case(name="dynamics.beck", area="dynamics", variant="dynamic2d",
                  reference="Beck's follower column, references.dynamics.beck_critical_load (exact method)",
                  metric="P_cr L^2/EI", tolerance=1e-6, relative=True, quick=False,
                  tolerance_reason="bisection on the verdict to 1e-9 and an exact reference to 1e-13; 1e-6 "
                                   "allows the coalescence's square-root sensitivity", compute=beck_flutter_case))
    register(Case(name="dynamics.pipe_divergence", area="dynamics", variant="dynamic2d",
                  reference="Paidoussis (1998) sec. 3.3: u^2 + Pi - Gamma = pi^2 (pinned), 4 pi^2 (clamped), "
                            "independent of beta", metric="u_div", tolerance=1e-6, relative=True,
                  tolerance_reason="the 1e-6 asked of a divergence speed; brentq on lambda0^2 to 1e-10, EA floor "
                                   "1e-11",
                  compute=pipe_divergence_case))
    register(Case(name="dynamics.cantilever_flutter", area="dynamics", variant="dynamic2d",
                  reference=GP, metric="u_cr", tolerance=0.005, relative=True, quick=False,
                  tolerance_reason="the 0.5 % asked of a flutter speed; the model matches to ~1e-9 (both exact to "
                                   "the EA floor), the tolerance is what was asked, not what is reached",
                  compute=cantilever_flutter_case))
    register(Case(name="dynamics.cantilever_flutter.published", area="dynamics", variant="dynamic2d",
                  reference="published numbers: Paidoussis (1998) u_cr(0.2) ~ 5.6; Beck 20.05; S-shapes near "
                            "beta 0.3, 0.69, 0.92", metric="see records", tolerance=0.05, quick=False,
                  tolerance_reason="per record: half a unit of the last quoted digit", compute=published_anchors_case))
    register(Case(name="dynamics.free_end_bc", area="dynamics", variant="dynamic2d",
                  reference="theory: T(L) = -(p + rho_i c^2) A_i at a discharging end gives flutter above u_cr; "
                            "T(L) = 0 (wrong) removes the centrifugal term and the flutter",
                  metric="max Re lambda", tolerance=0.0, sense="at_most", quick=False,
                  tolerance_reason="signs of growth rates", compute=free_end_case))
    register(Case(name="dynamics.ablation.coriolis", area="dynamics", variant="dynamic2d",
                  reference="Beck's load (references.dynamics.beck_critical_load)", metric="u_cr", tolerance=1e-6,
                  relative=True, quick=False,
                  tolerance_reason="bisection on the verdict to 1e-9 at a coalescence (square-root sensitivity)",
                  compute=coriolis_ablation_case))
    register(Case(name="dynamics.ablation.rigidity", area="dynamics", variant="dynamic2d",
                  reference="u_div^2 = pi^2/(1 + pi^2 J_i/(rho_i A_i L^2)) (II.109-II.111)", metric="u_div",
                  tolerance=1e-8, relative=True, tolerance_reason=cheb + "; brentq to 1e-10",
                  compute=rigidity_ablation_case))
    register(Case(name="dynamics.ablation.centrifugal", area="dynamics", variant="dynamic2d",
                  reference="theory: without the centrifugal term u^2 eta'' neither divergence nor cantilever "
                            "flutter", metric="growth", tolerance=0.0, sense="at_most", quick=False,
                  tolerance_reason="signs of growth rates", compute=centrifugal_ablation_case))
    register(Case(name="dynamics.convergence", area="dynamics", variant="dynamic2d",
                  reference="exact method eigenvalues (references.dynamics.cantilever_frequency)",
                  metric="convergence rate", tolerance=0.0, sense="at_least",
                  tolerance_reason="see each record", compute=degree_convergence_case))
    for name, path in (("steel_catenary", "scenes/steel_catenary_riser.toml"), ("lazy_wave", "scenes/lazy_wave.toml")):
        register(Case(name=f"dynamics.scene.{name}", area="dynamics", variant="scene",
                      # No case-wide units: the periods carry their seconds, the resolution
                      # study's relative change and the stability verdict are numbers.
                      reference="resolution study (n -> 1.5 n) of the scene's own modes", metric="period",
                      tolerance=1e-8, sense="info", quick=False,
                      tolerance_reason="periods are data; the convergence record says how well resolved",
                      compute=functools.partial(scene_modes_case, path)))
    register(Case(name="dynamics.scene.cantilever_pipe", area="dynamics", variant="scene",
                  reference=GP + ", at the scene's beta = M/(M + m) = 0.304", metric="u_cr", tolerance=2e-3,
                  relative=True, quick=False,
                  tolerance_reason="the scene is not the ideal pipe: EI_e = EI - c^2 J_i lowers EI by 9e-4 "
                                   "(u by up to ~5e-4), plus the sag and the rotary inertia (~1e-4 and less); "
                                   "the threshold is bisected to 0.01 m/s (3e-5)",
                  compute=cantilever_scene_case))
    register(Case(name="dynamics.scene.steel_catenary.planar_vs_3d", area="dynamics", variant="scene",
                  reference="the planar model's modes = the in-plane modes of the 3-D model (invariance)",
                  metric="relative difference", tolerance=1e-7, sense="at_most", quick=False,
                  tolerance_reason="see each record", compute=scr_planar_vs_3d_case))
    dynamics_time.register_cases()
    dynamics_damping.register_cases()
    dynamics_waves.register_cases()
    dynamics_energy.register_cases()
    dynamics_moordyn.register_dynamics_cases()


register_cases()
