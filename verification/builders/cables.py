r"""The cable and the heavy rod between two points: the static problems of the catenary
limits and of the frame invariances.

* the cable variant (``Features(planar=True, bending=False)``: states T, phi, x, y,
  s*) hanging between two fixed points (:func:`solve_cable_suspended`), and on a
  flat elastic seabed (:func:`solve_cable_touchdown`), for comparison with the
  elastic catenary of Irvine, *Cable Structures* (1981) ch. 1-2
  (:mod:`solvers.catenary`);
* static2d with pinned ends as EI -> 0 (:func:`solve_rod_sequence`), whose end
  boundary layer has width ~ sqrt(EI/T);
* the same heavy rod in static2d and static3d (:func:`solve_planar_pair`), and in
  static3d rotated about the vertical axis j (:func:`solve_rotated_pair`).

The cases are ``limits.catenary.*`` (:mod:`verification.cases.limits`) and
``invariance.planar_vs_3d``, ``invariance.rotation_about_vertical``
(:mod:`verification.cases.invariance`).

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
from generated.rotation import rotation
from solvers import catenary
from solvers.collocation import solve_static
from solvers.problem import Segment, StaticProblem, fix_state

IRVINE = "Irvine, Cable Structures (1981), ch. 1-2 (elastic catenary, solvers.catenary)"

#: The span (SI): L [m], w [N/m], EA [N], dx, dy [m]; cases.benchmark.SUSPENDED_SPANS[0].
L, W, EA, DX, DY = 1000.0, 1.0e3, 1.0e9, 800.0, 300.0
#: Touchdown span (cases.benchmark.TOUCHDOWN_SPANS[0]): hang-off DY_TD above the seabed.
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
# the cable                                                                   #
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


def locate_crossing(result, module, level, s_lo, s_hi):
    """(s, x) where y(s) crosses ``level`` in [s_lo, s_hi] (brentq on the collocation polynomial)."""
    iy, ix = module.STATE_INDEX["y"], module.STATE_INDEX["x"]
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
    iy = mod.STATE_INDEX["y"]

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


# --------------------------------------------------------------------------- #
# the rod as EI -> 0                                                          #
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


def catenary_rod_guess(module, closed):
    """The catenary ``closed`` as rod states of ``module`` (curvature w cos(phi)/T), s (M,) -> (N, M)."""
    def extra(p):
        return {"Omega_eta": W * np.cos(p.phi) / p.T}
    return _profile_guess(module, closed.profile, extra)


def solve_rod_sequence(ratios=EI_RATIOS):
    """[(EI, result)] for decreasing EI, each started from the previous solution."""
    closed = catenary.solve_suspended(L, W, EA, DX, DY)
    T_A = closed.end_tensions()[0]
    guess = catenary_rod_guess(static2d, closed)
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
    i_om = static2d.STATE_INDEX["Omega_eta"]
    prof = closed.profile
    kappa = lambda s: W * np.cos(prof(np.array([s])).phi[0]) / prof(np.array([s])).T[0]
    f = lambda s: 1.0 - float(result.sol(np.array([s]))[i_om, 0]) / kappa(s) - math.exp(-1.0)
    return optimize.brentq(f, 0.0, s_max, xtol=1e-12 * L)


def outer_difference(result, closed):
    """max |(x, y)_rod - (x, y)_cat| / L over 0.2 L <= s <= 0.8 L (away from the end layers)."""
    s = np.linspace(0.2 * L, 0.8 * L, 61)
    w = result.sol(s)
    p = closed.profile(s)
    ix, iy = static2d.STATE_INDEX["x"], static2d.STATE_INDEX["y"]
    return float(max(np.max(np.abs(w[ix] - p.x)), np.max(np.abs(w[iy] - p.y))) / L)


# --------------------------------------------------------------------------- #
# invariances                                                                 #
# --------------------------------------------------------------------------- #
def invariance_EI(closed) -> float:
    """EI (N m^2) of the invariance problems: EI/(T_A L^2) = 1e-4, a 10 m end layer."""
    return 1e-4 * closed.end_tensions()[0] * L ** 2


def embed_planar_rows(w2):
    """static2d states (7, M) placed in the static3d order (theta = psi = z = 0), (13, M)."""
    w3 = np.zeros((len(static3d.STATES), w2.shape[1]))
    for i, name in enumerate(static2d.STATES):
        w3[static3d.STATE_INDEX[name]] = w2[i]
    return w3


def solve_planar_pair():
    """(static2d result, static3d result) of the same planar heavy rod, each from the catenary."""
    closed = catenary.solve_suspended(L, W, EA, DX, DY)
    EI = invariance_EI(closed)
    r2 = _checked(solve_static(rod_problem(EI), catenary_rod_guess(static2d, closed), tol=TOL, order=ORDER),
                  "planar 2d")
    # The 3-D solve starts from the catenary (not from r2), so that it finds its solution itself.
    g2 = catenary_rod_guess(static2d, closed)
    r3 = _checked(solve_static(rod_problem(EI, static3d), lambda s: embed_planar_rows(g2(s)), tol=TOL,
                               order=ORDER), "planar 3d")
    return r2, r3


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max |b| (a, b of the same shape)."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


ROTATION_TOL = 1e-10
#: Rotation about the vertical axis j (rad).
ROTATION = math.radians(35.0)


def rotate_about_j(v, a):
    """R_j(a) v for inertial vectors v (3, ...): x' = cos a x + sin a z, z' = -sin a x + cos a z."""
    c, s_ = math.cos(a), math.sin(a)
    return np.stack([c * v[0] + s_ * v[2], v[1], -s_ * v[0] + c * v[2]])


def rotated_angles(phi0, a):
    """(phi, theta, psi) of the planar body frame (Euler angle phi0, theta = psi = 0) rotated by a about j.

    Tangent zeta = (cos th cos phi, cos th sin phi, -sin th) (rows of C, II.15); psi from
    eta = -sin(psi) xi' + cos(psi) eta', xi', eta' the rows of R_theta R_phi.
    """
    phi0 = np.atleast_1d(np.asarray(phi0, dtype=float))
    zeta = rotate_about_j(np.stack([np.cos(phi0), np.sin(phi0), 0 * phi0]), a)
    eta = rotate_about_j(np.stack([0 * phi0, 0 * phi0, 1 + 0 * phi0]), a)
    theta = -np.arcsin(np.clip(zeta[2], -1.0, 1.0))
    phi = np.unwrap(np.arctan2(zeta[1], zeta[0]))
    psi = np.empty_like(phi)
    for k in range(len(phi)):
        C = rotation(phi[k], theta[k], 0.0)
        psi[k] = math.atan2(-float(eta[:, k] @ C[1]), float(eta[:, k] @ C[2]))
    return phi, theta, psi


def solve_rotated_pair(a=ROTATION):
    """(unrotated static3d result, rotated static3d result)."""
    _, r3 = solve_planar_pair()
    end_b = rotate_about_j(np.array([DX, DY, 0.0]), a)
    phi_a = float(r3.sol(np.array([0.0]))[static3d.STATE_INDEX["phi"], 0])
    psi_a = float(rotated_angles(phi_a, a)[2][0])  # the base's twist orientation, rotated too
    EI = invariance_EI(catenary.solve_suspended(L, W, EA, DX, DY))
    problem = rod_problem(EI, static3d, tuple(end_b), psi_a=psi_a)
    I3 = static3d.STATE_INDEX

    def guess(s):
        w = r3.sol(s).copy()
        phi, theta, psi = rotated_angles(w[I3["phi"]], a)
        w[I3["phi"]], w[I3["theta"]], w[I3["psi"]] = phi, theta, psi
        xyz = rotate_about_j(np.stack([w[I3[n]] for n in ("x", "y", "z")]), a)
        for n, row in zip(("x", "y", "z"), xyz):
            w[I3[n]] = row
        return w
    rr = _checked(solve_static(problem, guess, tol=ROTATION_TOL, order=ORDER, max_nodes=4000), "rotated 3d")
    return r3, rr
