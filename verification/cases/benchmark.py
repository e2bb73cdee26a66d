"""Area ``benchmark``: the closed-form references, each reproduced a second, independent way.

The references of :mod:`verification.references.statics` against their second
ways (ODE integration, shooting, Chebyshev eigenvalues): a wrong formula on
either side shows up as a disagreement.

* ``benchmark.catenary.*``: the elastic catenary of :mod:`solvers.catenary`
  (closed form, suspended span, touchdown) against ``solve_ivp`` of the cable
  equations;
* ``benchmark.euler.critical_loads``, ``benchmark.elastica.*``: Euler loads and
  the elastica in elliptic integrals against shooting;
* ``benchmark.heavy_column.chebyshev``, ``benchmark.greenhill.*``: Bessel-function
  and Greenhill closed forms against Chebyshev collocation.
"""
from __future__ import annotations

import functools
import math
from typing import Sequence

import numpy as np

from solvers import catenary

from ..references import statics as ref
from ..registry import Case, Measurement, register

#: Cables (H [N], V_A [N], w [N/m], EA [N], L [m]) for the closed-form-vs-ODE check:
#: slack and taut, leaving upwards and downwards, elastic and inextensible.
CATENARY_CABLES = (
    (2.0e5, 1.0e5, 1.0e3, 1.0e9, 1000.0),
    (5.0e4, -3.0e5, 1.0e3, 1.0e9, 1000.0),
    (1.0e6, 0.0, 2.0e3, 5.0e7, 500.0),
    (3.0e3, 0.0, 1.0e2, 1.0e5, 300.0),   # strain up to ~30 %: the stretch terms dominate
    (1.0e5, 2.0e4, 5.0e2, math.inf, 800.0),
)

#: (L, w, EA, dx, dy) for solve_suspended: slack, nearly taut, stretched taut,
#: hairpin (V_A < 0), descending, inextensible.
SUSPENDED_SPANS = (
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (1000.0, 1.0e3, 1.0e9, 990.0, 50.0),
    (1000.0, 1.0e3, 1.0e7, 1010.0, 50.0),
    (1000.0, 1.0e3, 1.0e9, 10.0, 500.0),
    (600.0, 5.0e2, 1.0e8, 400.0, -200.0),
    (1000.0, 1.0e3, math.inf, 700.0, 400.0),
)

#: (L, w, EA, dx, dy) for solve_touchdown: long grounded part, short one, stretchy,
#: inextensible, and one that lifts off the anchor (fully suspended fallback).
TOUCHDOWN_SPANS = (
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (2000.0, 1.5e3, 5.0e9, 1700.0, 1000.0),
    (1500.0, 1.0e3, 1.0e6, 1200.0, 400.0),
    (1000.0, 1.0e3, math.inf, 850.0, 200.0),
    (1000.0, 1.0e3, 1.0e9, 940.0, 300.0),
)


def catenary_closed_form_vs_ode(H, V_A, w, EA, L, points: int = 41) -> dict[str, float]:
    """Max differences between the closed form and :func:`verification.references.statics.integrate_catenary`.

    Returns
    -------
    dict
        ``position``: max |dx|, |dy| over the samples divided by L;
        ``tension``: max |dT| divided by the largest T;
        ``angle``: max |dphi| (rad).
    """
    s = np.linspace(0.0, L, points)
    closed = catenary.catenary_profile(s, H, V_A, w, EA)
    ode = ref.integrate_catenary(s, math.hypot(H, V_A), math.atan2(V_A, H), w, EA)
    return {"position": float(max(np.max(np.abs(closed.x - ode.x)), np.max(np.abs(closed.y - ode.y))) / L),
            "tension": float(np.max(np.abs(closed.T - ode.T)) / np.max(closed.T)),
            "angle": float(np.max(np.abs(closed.phi - ode.phi)))}


def suspended_end_miss(L, w, EA, dx, dy) -> float:
    """|end point of the ODE started with solve_suspended's (H, V_A) - (dx, dy)| / L."""
    sol = catenary.solve_suspended(L, w, EA, dx, dy)
    T0, phi0 = sol.end_tensions()[0], sol.end_angles()[0]
    ode = ref.integrate_catenary(np.array([0.0, L]), T0, phi0, w, EA)
    return float(math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) / L)


def touchdown_end_miss(L, w, EA, dx, dy) -> tuple[float, bool]:
    """(|ODE end - (dx, dy)| / L, touches down) for solve_touchdown's solution.

    The ODE starts at the touchdown point (x = L_g (1 + H/EA), y = 0) with T = H,
    phi = 0 and runs over the suspended length; a fully suspended solution starts
    at the anchor with its (H, V_A).
    """
    sol = catenary.solve_touchdown(L, w, EA, dx, dy)
    T0 = math.hypot(sol.H, sol.V_A)
    ode = ref.integrate_catenary(np.array([0.0, sol.suspended_length]), T0, math.atan2(sol.V_A, sol.H),
                                 w, EA, x0=sol.touchdown_x)
    return float(math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) / L), sol.touches_down


#: The metric and units of each difference of :func:`catenary_closed_form_vs_ode`: positions over
#: L and tensions over the largest T are dimensionless, the angle is in radians.
CATENARY_DIFFERENCES = {"position": ("max_diff[x, y]/L", ""), "tension": ("max_diff[T]/max T", ""),
                        "angle": ("max_diff[phi]", "rad")}


def catenary_ode_case() -> list[Measurement]:
    out = []
    for i, (H, V_A, w, EA, L) in enumerate(CATENARY_CABLES):
        diffs = catenary_closed_form_vs_ode(H, V_A, w, EA, L)
        for what, value in diffs.items():
            metric, units = CATENARY_DIFFERENCES[what]
            out.append(Measurement(value=value, reference=0.0, variant=f"cable{i}", metric=metric, units=units,
                                   details={"H": H, "V_A": V_A, "w": w, "EA": EA, "L": L}))
    return out


def suspended_case() -> list[Measurement]:
    return [Measurement(value=suspended_end_miss(*span), reference=0.0, variant=f"span{i}",
                        details=dict(zip(("L", "w", "EA", "dx", "dy"), span)))
            for i, span in enumerate(SUSPENDED_SPANS)]


def touchdown_case() -> list[Measurement]:
    out = []
    for i, span in enumerate(TOUCHDOWN_SPANS):
        miss, touches = touchdown_end_miss(*span)
        out.append(Measurement(value=miss, reference=0.0, variant=f"span{i}",
                               details={**dict(zip(("L", "w", "EA", "dx", "dy"), span)),
                                        "touches_down": touches}))
    return out


_CATENARY_TOL_REASON = ("DOP853 at rtol 1e-12 over a few hundred steps accumulates ~1e-11 relative "
                        "error; 1e-9 leaves a factor 100 while a wrong term of the closed form (a "
                        "missing stretch H s/EA is ~1e-4 L here) is far larger")


_SHOOTING_TOL_REASON = ("shooting with DOP853 at rtol 1e-12 and brentq at xtol 1e-14 reproduces the "
                        "elliptic-integral values to ~1e-12; 1e-9 leaves a factor 1000 for the "
                        "ill-conditioning near P/P_cr = 1 (alpha ~ sqrt(P/P_cr - 1)), while a wrong "
                        "formula (e.g. E/K for 2E/K - 1) is off by O(0.1)")


#: Loads P/P_cr at which the elastica is checked: just past buckling to large rotations.
ELASTICA_LOADS = (1.01, 1.1, 1.5, 2.0, 3.0)


def elastica_case(support: str) -> list[Measurement]:
    out = []
    for ratio in ELASTICA_LOADS:
        closed, shot = ref.elastica_from_load(ratio, support), ref.shoot_elastica(ratio, support)
        for field, units in (("alpha", "rad"), ("chord_ratio", ""), ("deflection_ratio", "")):
            out.append(Measurement(value=getattr(shot, field), reference=getattr(closed, field),
                                   variant=f"P/P_cr={ratio:g}", metric=field, units=units))
    return out


#: Chebyshev resolutions of the heavy-column check; the finest is the one judged,
#: the others show the convergence (in the record's details).
HEAVY_COLUMN_NODES = (8, 12, 16, 24)


def heavy_column_case() -> list[Measurement]:
    estimates = [ref.heavy_column_chebyshev(n) for n in HEAVY_COLUMN_NODES]
    return [Measurement(value=estimates[-1], reference=ref.heavy_column_critical_load(),
                        variant=f"n={HEAVY_COLUMN_NODES[-1]}",
                        details={"convergence": [[n, v] for n, v in zip(HEAVY_COLUMN_NODES, estimates)],
                                 "bessel_zero": ref.bessel_j_minus_third_first_zero()})]


#: (M [N m], B [N m^2], L [m]) for the Greenhill check: no torque, moderate, torque
#: that needs a tension (P < 0).
GREENHILL_RODS = ((0.0, 2.0, 1.5), (3.0, 2.0, 1.5), (10.0, 2.0, 1.5), (2.0e5, 1.0e6, 30.0))


def euler_case() -> list[Measurement]:
    """Shooting's critical load factor against the closed form on each support."""
    return [Measurement(value=ref.shoot_critical_load_factor(sup), reference=ref.critical_load_factor(sup),
                        variant=sup) for sup in ref.SUPPORTS]


def greenhill_case() -> list[Measurement]:
    """The Chebyshev critical thrust of each rod of GREENHILL_RODS against Greenhill's formula."""
    return [Measurement(value=ref.greenhill_chebyshev(M, B, L), reference=ref.greenhill_critical_thrust(M, B, L),
                        variant=f"M={M:g},B={B:g},L={L:g}") for M, B, L in GREENHILL_RODS]


def long_rod_buckling_lengths(M: float, B: float, tension_factor: float,
                              lengths_over: Sequence[float] = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0),
                              nodes: int = 64) -> list[float]:
    """Lengths (m) at which a rod under T = tension_factor * M^2/(4B) buckles, by Chebyshev.

    For each L = f * 2 pi B / M (f in ``lengths_over``) the smallest critical thrust
    P_1(L) is computed numerically (:func:`verification.references.statics.greenhill_chebyshev`); the rod
    buckles when the applied thrust -T reaches it, i.e. P_1(L) <= -T.
    """
    T = tension_factor * M ** 2 / (4.0 * B)
    unit = 2.0 * math.pi * B / M
    return [f * unit for f in lengths_over if ref.greenhill_chebyshev(M, B, f * unit, nodes) <= -T]


def long_rod_case() -> list[Measurement]:
    M, B = 4.0, 1.0
    out = []
    for factor in (1.02, 0.98):
        buckled = long_rod_buckling_lengths(M, B, factor)
        straight = ref.twisted_rod_stays_straight(M, B, factor * M ** 2 / (4.0 * B))
        # value: 1 when the numerical rod stays straight at every length, 0 when some buckle.
        out.append(Measurement(value=float(not buckled), reference=float(straight),
                               variant=f"T/(M^2/4B)={factor:g}",
                               details={"buckling_lengths": buckled, "M": M, "B": B}))
    return out


def register_cases() -> None:
    """The catenary, Euler, elastica, heavy-column and Greenhill reference cases."""
    register(Case(
        name="benchmark.catenary.closed_form_vs_ode", area="benchmark", variant="reference",
        reference="Irvine, Cable Structures (1981) ch. 1-2, vs solve_ivp of dT/ds = w sin phi, "
                  "T dphi/ds = w cos phi, dx/ds = (1 + T/EA) cos phi, dy/ds = (1 + T/EA) sin phi",
        metric="max_diff", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
        compute=catenary_ode_case))
    register(Case(
        name="benchmark.catenary.suspended_end", area="benchmark", variant="reference",
        reference="solvers.catenary.solve_suspended (H, V_A) integrated by solve_ivp must reach (dx, dy)",
        metric="end_miss/L", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
        compute=suspended_case))
    register(Case(
        name="benchmark.catenary.touchdown_end", area="benchmark", variant="reference",
        reference="solvers.catenary.solve_touchdown: the suspended part integrated by solve_ivp from the "
                  "touchdown point (T = H, phi = 0) must reach the hang-off point",
        metric="end_miss/L", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
        compute=touchdown_case))
    register(Case(
        name="benchmark.euler.critical_loads", area="benchmark", variant="reference",
        reference="Timoshenko & Gere (1961) 2.1-2.3: pi^2, pi^2/4, 4 pi^2 and x1^2 (tan x1 = x1), vs "
                  "shooting EI y'''' + P y'' = 0 with the 2x2 end-condition determinant",
        metric="P_cr L^2/EI", tolerance=1e-9, relative=True, tolerance_reason=_SHOOTING_TOL_REASON,
        compute=euler_case))
    for support in ref.ELASTICA_SUPPORTS:
        register(Case(
            name=f"benchmark.elastica.{support.replace('-', '_')}", area="benchmark", variant="reference",
            reference="Timoshenko & Gere (1961) 2.7; Love, Treatise, ch. XIX: k = sin(alpha/2), "
                      "P/P_cr = (2K/pi)^2, chord 2E/K - 1, deflection k/K (pinned) or 2k/K (cantilever), "
                      "vs shooting theta'' + (P/EI) sin theta = 0",
            metric="elastica", tolerance=1e-9, tolerance_reason=_SHOOTING_TOL_REASON,
            compute=functools.partial(elastica_case, support)))
    register(Case(
        name="benchmark.heavy_column.chebyshev", area="benchmark", variant="reference",
        reference="Greenhill (1881): first zero z1 of J_{-1/3}((2/3) sqrt(q L^3/EI)), q L^3/EI = (3 z1/2)^2, vs "
                  "Chebyshev collocation of theta'' + (q L^3/EI)(1 - s/L) theta = 0, theta(0) = theta'(L) = 0",
        metric="q L^3/EI", tolerance=1e-10, relative=True,
        tolerance_reason="the collocation converges spectrally (error ~1e-8 at 12 nodes, at round-off "
                         "~1e-12 from 16); 1e-10 is reached with margin at 24 nodes, while a wrong Bessel "
                         "order or argument moves the root by O(1)",
        compute=heavy_column_case))
    register(Case(
        name="benchmark.greenhill.chebyshev", area="benchmark", variant="reference",
        reference="Greenhill (1883), pinned ends, axial end torque: P/B + M^2/(4 B^2) = pi^2/L^2, vs the smallest "
                  "eigenvalue of (-B D^2 + i M D) u = P u (Chebyshev, 40 nodes)",
        metric="P_cr", tolerance=1e-9, relative=True, units="N",
        tolerance_reason="the Hermitian eigenproblem converges spectrally to ~1e-12 relative at 40 nodes for "
                         "modes with < 2 twists of the deflection; 1e-9 leaves margin, while M^2/B^2 for "
                         "M^2/(4 B^2) changes P_cr by O(1)",
        compute=greenhill_case))
    register(Case(
        name="benchmark.greenhill.long_rod_criterion", area="benchmark", variant="reference",
        reference="Love, Treatise, ch. XIX: a twisted rod under tension T stays straight at every length iff "
                  "M^2 < 4 B T, vs Chebyshev critical thrusts at L up to 16 x 2 pi B/M",
        metric="stays_straight", tolerance=0.0,
        tolerance_reason="a yes/no outcome; tensions 2 % either side of M^2/(4B) keep the numerical "
                         "eigenvalue (accurate to ~1e-10) far from the threshold",
        compute=long_rod_case))


register_cases()
