r"""The catenary limits and frame invariances of the static solver.

Cases (registered on import, listed in ``registry.CASE_MODULES``):

``limits.catenary.cable_suspended``
    The cable variant (``Features(planar=True, bending=False)``: states T, phi, x, y,
    s*) hanging between two fixed points, against the elastic catenary of Irvine,
    *Cable Structures* (1981) ch. 1-2 (:func:`solvers.catenary.solve_suspended`):
    end tensions and end angles to 1e-8 relative.
``limits.catenary.cable_touchdown``
    The cable with a flat elastic seabed (``loads=("seabed",)``) against
    :func:`solvers.catenary.solve_touchdown` (rigid seabed).
``limits.catenary.rod_to_cable``
    static2d with pinned ends and EI -> 0: the outer difference from the catenary
    decreases and the end boundary layer has width ~ sqrt(EI/T) (fitted exponent 0.5).
``invariance.planar_vs_3d`` / ``invariance.rotation_about_vertical``
    static2d equals static3d on a planar problem; static3d is unchanged by a rotation
    of the problem about the vertical axis j.

The elastic seabed and the touchdown point (derived)
-----------------------------------------------------
The seabed pushes up with k (y_b - y) per unstretched length where y < y_b.  Near
touchdown the angles are small and T ~ H, so with X the horizontal coordinate and
H' = H (1 + H/EA) (dx = (1 + e) ds)

    H' y_XX = w - k (y_b - y)  (y < y_b),        H' y_XX = w  (y > y_b).

On the grounded part the cable sinks by delta = w/k.  In contact,
y = y_b - delta + delta exp((X - X_c)/lambda) with lambda = sqrt(H'/k), X_c the point
where y crosses y_b; there y_X = delta/lambda and y_XX = w/H' (continuous: the
contact force vanishes at X_c).  The free parabola leaving X_c with that slope is

    y = y_b - delta/2 + (w / 2H') (X - (X_c - lambda))^2,

(because H' delta/(w lambda) = lambda and w lambda^2/(2 H') = delta/2): away from
touchdown the cable is the *rigid-seabed* catenary for a seabed lowered by delta/2,
touching down (virtually) at X_c - lambda.  So

    X_c = X_td(rigid seabed at y_b - delta/2) + lambda + O(lambda^3/R^2),

R = H/w the radius of curvature at touchdown; the remainder is the small-angle
error (angles ~ lambda/R in the contact zone, relative error (lambda/R)^2).  The raw
difference from the rigid closed form is therefore lambda = sqrt(H'/k), an
O(k^{-1/2}) amount, *larger* than the O(w/k) penetration: getting it under 1e-8
relative would need k ~ 1e17 N/m^2 and a mesh resolving a contact layer of microns.
The case instead compares X_c with the corrected closed form (dy -> dy + delta/2,
plus lambda), and records the raw difference next to lambda in the details.  The
anchor is put at y_b - delta (the grounded equilibrium), so that no layer forms there.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from derivation.codegen import load_variant
from derivation.features import Features
from generated import static2d, static3d
from solvers import catenary
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state
from solvers.scene_problem import rotation_and_partials

from .registry import Case, Measurement, register

IRVINE = "Irvine, Cable Structures (1981), ch. 1-2 (elastic catenary, solvers.catenary)"

#: The span (SI): L [m], w [N/m], EA [N], dx, dy [m]; registry.SUSPENDED_SPANS[0].
L, W, EA, DX, DY = 1000.0, 1.0e3, 1.0e9, 800.0, 300.0
#: Touchdown span (registry.TOUCHDOWN_SPANS[0]): hang-off DY_TD above the seabed.
DX_TD, DY_TD = 800.0, 300.0
Y_SEABED = -50.0
#: Contact stiffness (N/m^2): lambda = sqrt(H'/k) ~ 0.1 m, delta = w/k ~ 5e-5 m; the
#: remainder lambda^3/R^2 (R = H/w ~ 100 m) is ~1e-7 m, under the 1e-8 relative
#: tolerance (~5e-6 m on X_td ~ 500 m) by a factor ~50 (module docstring).
K_SEABED = 1.0e7

#: Solver settings.  Order 8 (Lobatto IIIA, error O(h^8) at the mesh points) with the
#: estimated global error driven to 1e-11 of each state's scale: the discretisation
#: error is then ~1e-11, three decades under the 1e-8 tolerances (and Newton stops at
#: a scaled step of 1e-12 (its floor), its error ~step^2 negligible).
ORDER = 8
TOL = 1e-11


def cable_module(seabed: bool = False):
    """The planar cable variant (EI = 0), with or without the flat seabed."""
    loads = ("seabed",) if seabed else ("general",)
    return load_variant(Features(planar=True, bending=False, loads=loads))


def _profile_guess(module, prof_fn, extra=None):
    """A guess callable s -> (N, M) from a catenary profile function s -> CatenaryProfile."""
    def guess(s):
        p = prof_fn(np.asarray(s, dtype=float))
        rows = {"T": p.T, "phi": p.phi, "x": p.x, "y": p.y, "s_star": np.asarray(s, dtype=float) * 1.0}
        if extra is not None:
            rows.update(extra(p))
        return np.stack([rows.get(name, np.zeros_like(p.T)) for name in module.STATES])
    return guess


def _checked(result, what):
    if not result.success:
        raise RuntimeError(f"{what}: solver failed (status {result.status}): {result.message}")
    return result


# --------------------------------------------------------------------------- #
# 1. the cable                                                                #
# --------------------------------------------------------------------------- #
def solve_cable_suspended():
    """(result, closed form) for the cable between (0, 0) and (DX, DY)."""
    mod = cable_module()
    bcs = [fix_state(mod, "a", "x", 0.0), fix_state(mod, "a", "y", 0.0), fix_state(mod, "a", "s_star", 0.0),
           fix_state(mod, "b", "x", DX), fix_state(mod, "b", "y", DY)]
    problem = StaticProblem(mod, [Segment(0.0, L, {"EA": EA, "W": W}, "cable")], bcs)
    closed = catenary.solve_suspended(L, W, EA, DX, DY)
    # A deliberately perturbed guess (80 % of the closed-form tension), so that the
    # solver does the work rather than confirming its start.
    base = _profile_guess(mod, closed.profile)
    guess = lambda s: base(s) * np.where(np.array(mod.STATES) == "T", 0.8, 1.0)[:, None]
    return _checked(solve_static(problem, guess, tol=TOL, order=ORDER), "cable"), closed


def _cable_suspended_case():
    res, closed = solve_cable_suspended()
    mod = cable_module()
    i_T, i_phi = mod.STATES.index("T"), mod.STATES.index("phi")
    w_end = res.sol(np.array([0.0, L]))
    out = []
    for k, end in enumerate(("A", "B")):
        out.append(Measurement(value=w_end[i_T, k], reference=closed.end_tensions()[k], metric=f"T_{end}",
                               units="N", details={"n_nodes": len(res.mesh)}))
        out.append(Measurement(value=w_end[i_phi, k], reference=closed.end_angles()[k], metric=f"phi_{end}",
                               units="rad", details={"n_nodes": len(res.mesh)}))
    return out


def locate_crossing(result, module, level, s_lo, s_hi):
    """(s, x) where y(s) crosses ``level`` in [s_lo, s_hi] (brentq on the collocation polynomial)."""
    iy, ix = module.STATES.index("y"), module.STATES.index("x")
    f = lambda s: float(result.sol(np.array([s]))[iy, 0]) - level
    s_c = optimize.brentq(f, s_lo, s_hi, xtol=1e-13, rtol=4 * np.finfo(float).eps)
    return s_c, float(result.sol(np.array([s_c]))[ix, 0])


def solve_cable_touchdown(k_seabed: float = K_SEABED):
    """(result, module, rigid closed form, contact layer lambda, penetration delta)."""
    mod = cable_module(seabed=True)
    delta = W / k_seabed
    y_anchor = Y_SEABED - delta
    bcs = [fix_state(mod, "a", "x", 0.0), fix_state(mod, "a", "y", y_anchor), fix_state(mod, "a", "s_star", 0.0),
           fix_state(mod, "b", "x", DX_TD), fix_state(mod, "b", "y", Y_SEABED + DY_TD)]
    problem = StaticProblem(mod, [Segment(0.0, L, {"EA": EA, "W": W, "k_seabed": k_seabed,
                                                   "y_seabed": Y_SEABED}, "cable")], bcs)
    rigid = catenary.solve_touchdown(L, W, EA, DX_TD, DY_TD)
    base = _profile_guess(mod, rigid.profile)
    iy = mod.STATES.index("y")

    def guess(s):
        g = base(s)
        g[iy] = g[iy] + y_anchor
        return g
    # The contact layer (width lambda ~ 0.1 m) must be resolved: start on a mesh
    # refined around the closed-form touchdown point and let the solver adapt.
    s_td = rigid.grounded_length
    mesh = np.unique(np.concatenate([np.linspace(0.0, L, 41), s_td + np.linspace(-5.0, 5.0, 101)]))
    res = _checked(solve_static(problem, guess, tol=TOL, order=ORDER, initial_mesh=mesh), "touchdown")
    H_prime = rigid.H * (1.0 + rigid.H / EA)
    return res, mod, rigid, math.sqrt(H_prime / k_seabed), delta


def _cable_touchdown_case():
    res, mod, rigid, lam, delta = solve_cable_touchdown()
    s_td = rigid.grounded_length
    _, x_c = locate_crossing(res, mod, Y_SEABED, s_td - 20.0, s_td + 20.0)
    # rigid seabed lowered by delta/2, hang-off correspondingly higher (module docstring)
    shifted = catenary.solve_touchdown(L, W, EA, DX_TD, DY_TD + 0.5 * delta)
    predicted = shifted.touchdown_x + lam
    return [Measurement(value=x_c, reference=predicted, metric="x_touchdown", units="m",
                        details={"x_rigid_closed_form": rigid.touchdown_x, "raw_difference": x_c - rigid.touchdown_x,
                                 "lambda": lam, "delta": delta, "k_seabed": K_SEABED,
                                 "n_nodes": len(res.mesh)})]


# --------------------------------------------------------------------------- #
# 2. the rod as EI -> 0                                                       #
# --------------------------------------------------------------------------- #
#: EI / (T_A L^2): boundary layers sqrt(ratio) L = 31.6 m ... 0.32 m.
EI_RATIOS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)


def _pinned_bcs(mod, end_b):
    names = [("a", "x", 0.0), ("a", "y", 0.0), ("a", "s_star", 0.0)] + \
            [("b", n, v) for n, v in zip(("x", "y", "z"), end_b)]
    if "z" in mod.STATES:
        names.append(("a", "z", 0.0))
    bcs = [fix_state(mod, e, n, v) for e, n, v in names if n in mod.STATES]
    for end in ("a", "b"):
        bcs += [fix_state(mod, end, n, 0.0) for n in ("Omega_xi", "Omega_eta") if n in mod.STATES]
    return bcs


def rod_problem(EI, module=static2d, end_b=(DX, DY, 0.0), psi_a=0.0):
    """Pinned-pinned heavy rod from the origin to end_b (static2d or static3d)."""
    params = {"EA": EA, "EI_eta": EI, "W": W}
    bcs = _pinned_bcs(module, end_b)
    if module is static3d:
        params.update({"EI_xi": EI, "GI_p": EI})
        # twist: psi fixed at the base, no torque at the top
        bcs += [fix_state(module, "a", "psi", psi_a), fix_state(module, "b", "Omega_zeta", 0.0)]
    return StaticProblem(module, [Segment(0.0, L, params, "rod")], bcs)


def _catenary_rod_guess(module, closed):
    def extra(p):
        return {"Omega_eta": W * np.cos(p.phi) / p.T}
    return _profile_guess(module, closed.profile, extra)


def solve_rod_sequence(ratios=EI_RATIOS):
    """[(EI, result)] for decreasing EI, each started from the previous solution."""
    closed = catenary.solve_suspended(L, W, EA, DX, DY)
    T_A = closed.end_tensions()[0]
    guess = _catenary_rod_guess(static2d, closed)
    out = []
    for r in ratios:
        EI = r * T_A * L ** 2
        # order 8 to 1e-9: the layer widths are measured to ~1e-6 relative or better
        res = _checked(solve_static(rod_problem(EI), guess, tol=1e-9, order=ORDER), f"rod EI={EI:g}")
        out.append((EI, res))
        guess = res
    return out, closed


def boundary_layer_width(result, closed, s_max):
    """The s at which 1 - Omega(s)/kappa_cat(s) first falls to 1/e (from 1 at the pinned end s = 0)."""
    i_om = static2d.STATES.index("Omega_eta")
    prof = closed.profile
    kappa = lambda s: W * np.cos(prof(np.array([s])).phi[0]) / prof(np.array([s])).T[0]
    f = lambda s: 1.0 - float(result.sol(np.array([s]))[i_om, 0]) / kappa(s) - math.exp(-1.0)
    return optimize.brentq(f, 0.0, s_max, xtol=1e-12 * L)


def outer_difference(result, closed):
    """max |(x, y)_rod - (x, y)_cat| / L over 0.2 L <= s <= 0.8 L (away from the end layers)."""
    s = np.linspace(0.2 * L, 0.8 * L, 61)
    w = result.sol(s)
    p = closed.profile(s)
    ix, iy = static2d.STATES.index("x"), static2d.STATES.index("y")
    return float(max(np.max(np.abs(w[ix] - p.x)), np.max(np.abs(w[iy] - p.y))) / L)


def _rod_to_cable_case():
    seq, closed = solve_rod_sequence()
    T_A = closed.end_tensions()[0]
    widths = [boundary_layer_width(res, closed, 6.0 * math.sqrt(EI / T_A)) for EI, res in seq]
    outer = [outer_difference(res, closed) for _, res in seq]
    eis = np.array([EI for EI, _ in seq])
    slope_width = float(np.polyfit(np.log(eis), np.log(widths), 1)[0])
    # the outer difference must fall at every step (value 1 when it does)
    decreasing = float(all(b < a for a, b in zip(outer, outer[1:])))
    details = {"EI": eis.tolist(), "EI/(T L^2)": list(EI_RATIOS), "width": widths,
               "width/sqrt(EI/T_A)": [wd / math.sqrt(e / T_A) for wd, e in zip(widths, eis)],
               "outer_difference": outer, "outer_slope": float(np.polyfit(np.log(eis), np.log(outer), 1)[0])}
    return [Measurement(value=slope_width, reference=0.5, metric="layer_width_exponent", details=details),
            Measurement(value=decreasing, reference=1.0, metric="outer_difference_decreasing",
                        tolerance=0.0, details={**details, "tolerance_reason": "a yes/no outcome"})]


# --------------------------------------------------------------------------- #
# 3. invariances                                                              #
# --------------------------------------------------------------------------- #
#: EI of the invariance problems: EI/(T_A L^2) = 1e-4, a 10 m end layer.
def _invariance_EI(closed):
    return 1e-4 * closed.end_tensions()[0] * L ** 2


def _embed_planar_rows(w2):
    """static2d states (7, M) placed in the static3d order (theta = psi = z = 0), (13, M)."""
    w3 = np.zeros((len(static3d.STATES), w2.shape[1]))
    for i, name in enumerate(static2d.STATES):
        w3[static3d.STATES.index(name)] = w2[i]
    return w3


def solve_planar_pair():
    closed = catenary.solve_suspended(L, W, EA, DX, DY)
    EI = _invariance_EI(closed)
    r2 = _checked(solve_static(rod_problem(EI), _catenary_rod_guess(static2d, closed), tol=TOL, order=ORDER),
                  "planar 2d")
    # The 3-D solve starts from the catenary (not from r2), so that it finds its solution itself.
    g2 = _catenary_rod_guess(static2d, closed)
    r3 = _checked(solve_static(rod_problem(EI, static3d), lambda s: _embed_planar_rows(g2(s)), tol=TOL,
                               order=ORDER), "planar 3d")
    return r2, r3


def _max_rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def _planar_vs_3d_case():
    r2, r3 = solve_planar_pair()
    s = r2.mesh  # mesh points: where the error estimate (<= TOL) holds
    w2, w3 = r2.sol(s), r3.sol(s)
    out = [Measurement(value=_max_rel(w3[static3d.STATES.index(n)], w2[static2d.STATES.index(n)]), reference=0.0,
                       metric=f"max_rel_diff[{n}]") for n in ("T", "Omega_eta", "x", "y")]
    scale = {"Omega_xi": np.max(np.abs(w2[static2d.STATES.index("Omega_eta")])), "z": L, "theta": 1.0, "psi": 1.0}
    out += [Measurement(value=float(np.max(np.abs(w3[static3d.STATES.index(n)]))) / scale[n], reference=0.0,
                        metric=f"max_rel[{n}]") for n in scale]
    return out


ROTATION_TOL = 1e-10
#: Rotation about the vertical axis j (rad).
ROTATION = math.radians(35.0)


def _rotate_about_j(v, a):
    """R_j(a) v for inertial vectors v (3, ...): x' = cos a x + sin a z, z' = -sin a x + cos a z."""
    c, s_ = math.cos(a), math.sin(a)
    return np.stack([c * v[0] + s_ * v[2], v[1], -s_ * v[0] + c * v[2]])


def rotated_angles(phi0, a):
    """(phi, theta, psi) of the planar body frame (Euler angle phi0, theta = psi = 0) rotated by a about j.

    Tangent zeta = (cos th cos phi, cos th sin phi, -sin th) (rows of C, II.15); psi from
    eta = -sin(psi) xi' + cos(psi) eta', xi', eta' the rows of R_theta R_phi.
    """
    phi0 = np.atleast_1d(np.asarray(phi0, dtype=float))
    zeta = _rotate_about_j(np.stack([np.cos(phi0), np.sin(phi0), 0 * phi0]), a)
    eta = _rotate_about_j(np.stack([0 * phi0, 0 * phi0, 1 + 0 * phi0]), a)
    theta = -np.arcsin(np.clip(zeta[2], -1.0, 1.0))
    phi = np.unwrap(np.arctan2(zeta[1], zeta[0]))
    psi = np.empty_like(phi)
    for k in range(len(phi)):
        C = rotation_and_partials(phi[k], theta[k], 0.0)[0]
        psi[k] = math.atan2(-float(eta[:, k] @ C[1]), float(eta[:, k] @ C[2]))
    return phi, theta, psi


def solve_rotated_pair(a=ROTATION):
    """(unrotated static3d result, rotated static3d result)."""
    _, r3 = solve_planar_pair()
    end_b = _rotate_about_j(np.array([DX, DY, 0.0]), a)
    phi_a = float(r3.sol(np.array([0.0]))[static3d.STATES.index("phi"), 0])
    psi_a = float(rotated_angles(phi_a, a)[2][0])  # the base's twist orientation, rotated too
    EI = _invariance_EI(catenary.solve_suspended(L, W, EA, DX, DY))
    problem = rod_problem(EI, static3d, tuple(end_b), psi_a=psi_a)
    S = static3d.STATES

    def guess(s):
        w = r3.sol(s).copy()
        phi, theta, psi = rotated_angles(w[S.index("phi")], a)
        w[S.index("phi")], w[S.index("theta")], w[S.index("psi")] = phi, theta, psi
        xyz = _rotate_about_j(np.stack([w[S.index(n)] for n in ("x", "y", "z")]), a)
        for n, row in zip(("x", "y", "z"), xyz):
            w[S.index(n)] = row
        return w
    rr = _checked(solve_static(problem, guess, tol=ROTATION_TOL, order=ORDER, max_nodes=4000), "rotated 3d")
    return r3, rr


def _rotation_case():
    r3, rr = solve_rotated_pair()
    # the unrotated solution's mesh points, where its error is <= TOL (between them its
    # continuous extension has only the stage order); rr's mesh is finer still
    s = r3.mesh
    w0, w1 = r3.sol(s), rr.sol(s)
    S = static3d.STATES
    kappa = lambda w: np.hypot(w[S.index("Omega_xi")], w[S.index("Omega_eta")])
    return [Measurement(value=_max_rel(w1[S.index("T")], w0[S.index("T")]), reference=0.0, metric="max_rel_diff[T]"),
            Measurement(value=_max_rel(kappa(w1), kappa(w0)), reference=0.0, metric="max_rel_diff[|Omega|]"),
            Measurement(value=_max_rel(np.stack([w1[S.index(n)] for n in ("x", "y", "z")]),
                                       _rotate_about_j(np.stack([w0[S.index(n)] for n in ("x", "y", "z")]), ROTATION)),
                        reference=0.0, metric="max_rel_diff[R r]")]


# --------------------------------------------------------------------------- #
# registration                                                                #
# --------------------------------------------------------------------------- #
register(Case(
    name="limits.catenary.cable_suspended", area="limits", variant="cable2d",
    reference=f"{IRVINE}: solve_suspended(L=1000 m, w=1 kN/m, EA=1e9 N, dx=800 m, dy=300 m) end tensions "
              "and angles",
    metric="end T, phi", tolerance=1e-8, relative=True,
    tolerance_reason="order-8 collocation with the global error estimate driven to 1e-11 of each state's "
                     "scale (measured ~2e-13 at the ends); the closed form is solved by brentq to ~1e-15; "
                     "1e-8 leaves a factor >1000, while a missing stretch term (H s/EA ~ 5e-4 L) or a wrong "
                     "weight moves T by >1e-4",
    compute=_cable_suspended_case))

register(Case(
    name="limits.catenary.cable_touchdown", area="limits", variant="cable2d_seabed",
    reference=f"{IRVINE}: solve_touchdown on a rigid seabed lowered by delta/2 = w/(2k), plus the contact "
              "layer lambda = sqrt(H(1+H/EA)/k) (derived in the module docstring); the raw difference "
              "from the rigid closed form (~lambda = 0.083 m at k = 1e7 N/m^2) is in the details",
    metric="x where y crosses y_seabed", tolerance=1e-8, relative=True, units="m",
    tolerance_reason="the small-angle matching leaves O(lambda^3/R^2) ~ 1e-7 m (R = H/w), the solver "
                     "~1e-11 relative: both under 1e-8 x 640 m = 6e-6 m, while dropping the lambda "
                     "correction misses by 1.3e-4 relative and dropping delta/2 by ~1e-7 relative",
    compute=_cable_touchdown_case))

register(Case(
    name="limits.catenary.rod_to_cable", area="limits", variant="static2d",
    reference=f"{IRVINE}; boundary layer of a taut beam (Irvine ch. 3): Omega = kappa_cat (1 - exp(-s/l)), "
              "l = sqrt(EI/T), at a pinned end; EI/(T_A L^2) = 1e-3 ... 1e-7",
    metric="fitted exponent of the layer width in EI", tolerance=0.02,
    tolerance_reason="the width is sqrt(EI/T_A) (1 - c l/L) with c ~ 2.6 (measured: T and kappa vary by "
                     "O(l/R) across the layer), which biases the fitted slope by ~-0.01 over this range; "
                     "0.02 leaves a factor 2, while a wrong layer law (exponent 1, or 1/4 for a beam on a "
                     "foundation) is off by >= 0.25",
    compute=_rod_to_cable_case))

register(Case(
    name="invariance.planar_vs_3d", area="invariance", variant="static3d",
    reference="static2d vs static3d on the same pinned-pinned heavy rod (theta = psi = z = 0): the 3-D "
              "equations restricted to the plane are the 2-D ones (seed II.14, II.121-II.126)",
    metric="max |difference| / max |value| at the mesh points", tolerance=1e-9,
    tolerance_reason="each is solved to 1e-11 of the state scale; identical discrete equations on the "
                     "planar subspace give agreement to round-off (measured ~1e-16), and 1e-9 also covers "
                     "different adapted meshes (2 x 1e-11 times the estimate's reliability), while a "
                     "wrong sign or factor in a 3-D term is O(1)",
    compute=_planar_vs_3d_case))

register(Case(
    name="invariance.rotation_about_vertical", area="invariance", variant="static3d",
    reference="static3d: the heavy rod with its end points rotated by 35 deg about the vertical j "
              "(gravity -W j unchanged) has the same T and |Omega| = sqrt(Omega_xi^2 + Omega_eta^2), and "
              "positions R r",
    metric="max |difference| / max |value| at the unrotated mesh points", tolerance=1e-9,
    tolerance_reason="the rotated problem is solved to 1e-10 (order 8; its error estimate reaches a "
                     "round-off floor near 1e-10 with theta, psi != 0), the unrotated one to 1e-11; 1e-9 "
                     "leaves a factor 10 for the estimate (measured 3e-11 on |Omega|), while a rotation "
                     "that changed the mechanics (a gravity not along j) changes T by O(1)",
    compute=_rotation_case))
