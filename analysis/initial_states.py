"""Every state of a variant on the initial shape: angles, curvatures, forces, s* (the Newton start).

:func:`state_guess` turns a :class:`~analysis.guess.CentrelineEstimate` into w
(N, G) on its grid: angles from the tangent (II.15.1-3), psi between the fixed
ends, s* from int (1 + T/EA) (II.116); on a curved estimate Omega from the
angles' derivatives (II.18-II.20) and Q from the module's own moment rows; on
a straight line T and Q from the force rows and Omega from the moment rows,
integrated from the ends' applied loads.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from generated.rotation import rotation, rotation_partials
from solvers.problem import StaticProblem

from .grid import along, cumulative
from .guess import CentrelineEstimate
from .loads import end_section, wall_end_offset
from .scene import Scene
from .shape import StateRows, in_plane_rigidity, model_shape, principal_psi


#: A straight riser is beam-like (bending carries the lateral loads) when
#: max|T| L^2 / EI is below this: the tension-dominated length sqrt(EI/T) is then
#: more than ~L/3 and the T*Omega term does not dominate the lateral balance.
BEAM_LIKE = 10.0


def omega_from_angles(phi, theta, psi, phi_s, theta_s, psi_s) -> np.ndarray:
    """Omega = [Omega^zeta, Omega^xi, Omega^eta] (rad/m), shape (3, M), from the angles and their s-rates.

    The definition of :mod:`derivation.rotation` (step 2): with C_s = C_phi phi_s
    + C_theta theta_s + C_psi psi_s, the skew matrix C_s C^T holds Omega^zeta =
    (C_s C^T)_23, Omega^xi = -(C_s C^T)_13, Omega^eta = (C_s C^T)_12 (II.18-II.20).
    """
    C, C_phi, C_theta, C_psi = rotation_partials(phi, theta, psi)
    C_s = C_phi * phi_s + C_theta * theta_s + C_psi * psi_s
    skew = np.einsum("ikm,jkm->ijm", C_s, C)
    return np.stack([skew[1, 2], -skew[0, 2], skew[0, 1]])


def _angles_from_positions(est: CentrelineEstimate) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi, theta) from the tangent zeta = (cos th cos phi, cos th sin phi, -sin th) (II.15.1-3), and |r_s|."""
    r = np.stack([est.x, est.y, est.z])
    d = np.gradient(r, est.s, axis=1)
    stretch = np.linalg.norm(d, axis=0)
    t = d / stretch
    theta = -np.arcsin(np.clip(t[2], -1.0, 1.0))
    phi = np.unwrap(np.arctan2(t[1], t[0]))
    return phi, theta, stretch


def _psi_guess(scene: Scene, s: np.ndarray) -> np.ndarray:
    """psi: linear between the fixed ends' values, constant from a single fixed end, else 0."""
    fixed = {e.which: principal_psi(scene, e.psi) for e in scene.ends if e.torsion == "fixed"}
    if len(fixed) == 2:
        return fixed["bottom"] + (fixed["top"] - fixed["bottom"]) * s / s[-1]
    return np.full_like(s, next(iter(fixed.values())) if fixed else 0.0)


def problem_params(problem: StaticProblem, scene: Scene, s: np.ndarray) -> dict[str, np.ndarray]:
    """Every parameter as an (M,) array at the points s, from the problem's segments (the left one at a join)."""
    ends = np.array([seg.s1 for seg in problem.segments])
    k = np.minimum(np.searchsorted(ends, s, side="left"), len(problem.segments) - 1)
    out: dict[str, np.ndarray] = {name: np.empty_like(s) for name in problem.module.PARAMS}
    for i, seg in enumerate(problem.segments):
        mask = k == i
        if not mask.any():
            continue
        values = seg.evaluate(s[mask])
        for name in problem.module.PARAMS:
            out[name][mask] = values[name]
    return out


def _body_components(w: np.ndarray, idx: "StateRows", vector: Sequence[float], i: int) -> np.ndarray:
    """[zeta, xi, eta] components of an inertial vector at point i of w (rows of C, II.14)."""
    C = rotation(*(float(w[idx[n], i]) if idx[n] is not None else 0.0 for n in ("phi", "theta", "psi")))
    return C @ np.asarray(vector, dtype=float)


def _integrate_rows(module, s, w, params, rows: Sequence[str], reference: dict[str, tuple[int, float]]) -> None:
    """Set each row's state to the integral of its own right-hand side on the fixed shape w.

    ``reference[row] = (i, value)``: the state's value at point i; the integral
    runs from there.  Used for straight guesses, where curvature is zero and the
    force and moment balances alone give the magnitudes of Q and Omega.
    """
    idx = StateRows(module)
    f = module.rhs(s, w, params)
    for row in rows:
        r = idx[row]
        if r is None:
            continue
        integral = cumulative(f[r], s)
        i, value = reference.get(row, (len(s) // 2, 0.0))
        w[r] = value + integral - integral[i]


def _is_beam_like(scene: Scene, T: np.ndarray) -> bool:
    """Whether bending, not tension, carries the lateral loads: max|T| L^2 / min EI < BEAM_LIKE.

    For a tension-dominated riser the moment balance integrated along a straight
    line (ignoring the T Omega term that balances the loads) would give
    curvatures far too large; there a straight line with zero curvature is the
    better start.
    """
    EI = min(min(seg.EI_eta.low, seg.EI_xi.low) for seg in scene.segments)
    return float(np.max(np.abs(T))) * scene.length ** 2 < BEAM_LIKE * EI


def _straight_forces_and_moments(scene: Scene, problem: StaticProblem, s, w, params) -> bool:
    """T, Q from the force rows and Omega from the moment rows along a straight guess.

    Reference values: at a free end the applied force (top: F(L) = F_applied;
    bottom: F(0) = -F_applied, in body components) and, at an end whose bending
    moment or torque is prescribed, Omega = applied moment / rigidity; where no
    end gives one, the state is zero at mid-length.  Without this, a straight
    guess of a beam has Q = Omega = 0 and the solver's state scales collapse to
    their floors.  For a tension-dominated riser (:func:`_is_beam_like` false)
    only T and the twist Omega^zeta are integrated; Q and the bending curvature
    stay zero.
    """
    module = problem.module
    idx = StateRows(module)
    last = len(s) - 1
    ref: dict[str, tuple[int, float]] = {}
    force_end = next((e for e in (scene.top, scene.bottom) if any(p is None for p in e.position)), None)
    if force_end is not None:
        i = last if force_end.which == "top" else 0
        body = _body_components(w, idx, force_end.force, i) * (1.0 if force_end.which == "top" else -1.0)
        if force_end.force_on == "wall":
            seg, f = end_section(scene, force_end.which)
            body[0] += float(wall_end_offset(scene, seg, f, w[idx["y"], i]))
        for row, value in zip(("T", "Q_xi", "Q_eta"), body):
            ref[row] = (i, float(value))
    else:
        ref["T"] = (len(s) // 2, float(np.interp(0.5 * s[-1], s, w[idx["T"]])))
    beam = _is_beam_like(scene, w[idx["T"]])
    _integrate_rows(module, s, w, params, ("T", "Q_xi", "Q_eta") if beam else ("T",), ref)
    mref: dict[str, tuple[int, float]] = {}
    for end in (scene.top, scene.bottom):
        i = last if end.which == "top" else 0
        sign = 1.0 if end.which == "top" else -1.0
        seg, f = end_section(scene, end.which)
        body = sign * _body_components(w, idx, end.moment, i)
        if end.orientation == "pinned":
            for row, k, EI in (("Omega_xi", 1, seg.EI_xi), ("Omega_eta", 2, in_plane_rigidity(seg, model_shape(scene)))):
                mref.setdefault(row, (i, float(body[k] / EI.at(f))))
        if end.torsion == "free":
            mref.setdefault("Omega_zeta", (i, float(body[0] / seg.GI_p.at(f))))
    rows = ("Omega_zeta", "Omega_xi", "Omega_eta") if beam else ("Omega_zeta",)
    _integrate_rows(module, s, w, params, rows, mref)
    return beam


def _straight_kinematics(scene: Scene, problem: StaticProblem, s, w, params, beam: bool) -> None:
    """Angles from the Euler-rate rows (II.48-II.50) and, with a free top, positions from II.25-II.27.

    Each angle is integrated from an end that prescribes it (a clamped end for
    phi, theta; a torsion-fixed end for psi), so that a torque's twist shows in
    psi; the positions only when the top is entirely free (integrating from
    the bottom would otherwise miss a fixed top).
    """
    last = len(s) - 1
    ref: dict[str, tuple[int, float]] = {}
    idx = StateRows(problem.module)
    for end in (scene.bottom, scene.top):
        i = 0 if end.which == "bottom" else last
        if end.orientation == "clamped" and beam:
            for a in ("phi", "theta"):
                if idx[a] is not None:
                    ref.setdefault(a, (i, float(w[idx[a], i])))
        if end.torsion == "fixed" and idx["psi"] is not None:
            ref.setdefault("psi", (i, float(w[idx["psi"], i])))
    _integrate_rows(problem.module, s, w, params, tuple(ref), ref)
    if beam and all(p is None for p in scene.top.position):
        origin = {c: (0, float(w[idx[c], 0])) for c in "xyz" if idx[c] is not None}
        _integrate_rows(problem.module, s, w, params, tuple(origin), origin)


def _shear_from_moment_rows(module, s: np.ndarray, w: np.ndarray, p: Mapping, target: dict) -> None:
    """Set Q^xi, Q^eta in w so that the moment rows give the guess's dOmega/ds (rows are affine in Q)."""
    idx = StateRows(module)
    q_names = [n for n in ("Q_xi", "Q_eta") if idx[n] is not None]
    rows = [n for n in ("Omega_eta", "Omega_xi") if idx[n] is not None][: len(q_names)]
    if not q_names:
        return
    for n in q_names:
        w[idx[n]] = 0.0
    f0 = module.rhs(s, w, p)
    cols = []
    for n in q_names:
        probe = w.copy()
        probe[idx[n]] = 1.0
        cols.append(module.rhs(s, probe, p) - f0)
    A = np.stack([[c[idx[r]] for c in cols] for r in rows])          # (R, Q, M)
    b = np.stack([target[r] - f0[idx[r]] for r in rows])            # (R, M)
    q = np.linalg.solve(np.moveaxis(A, -1, 0), np.moveaxis(b, -1, 0)[..., None])[..., 0]
    for j, n in enumerate(q_names):
        w[idx[n]] = q[:, j]


def state_guess(scene: Scene, problem: StaticProblem, est: CentrelineEstimate) -> tuple[np.ndarray, np.ndarray]:
    """(s (G,), w (N, G)): every state of the module on the estimate's grid.

    Angles from the tangent, psi between the fixed ends, s* from int (1 + T/EA)
    (II.116).  On a curved estimate Omega comes from the angles' derivatives
    (II.18-II.20) and Q from the module's own moment rows; on a straight line
    (zero curvature) T and Q come from integrating the force rows and Omega the
    moment rows from the ends' applied loads (:func:`_straight_forces_and_moments`).
    """
    module = problem.module
    idx = StateRows(module)
    s = est.s
    phi, theta, stretch = _angles_from_positions(est)
    psi = _psi_guess(scene, s)
    w = np.zeros((idx.n, len(s)))
    EA = along(scene, s, lambda seg, f: seg.EA.at(f))
    known = {"T": est.T, "phi": phi, "theta": theta, "psi": psi, "x": est.x, "y": est.y, "z": est.z,
             "s_star": cumulative(1.0 + est.T / EA, s)}
    for name, values in known.items():
        if idx[name] is not None:
            w[idx[name]] = values
    if idx["Omega_eta"] is None:
        return s, w  # the cable: no curvature or shear states
    rates = [np.gradient(a, s) for a in (phi, theta, psi)]
    omega = omega_from_angles(phi, theta, psi, *rates)
    for j, name in enumerate(("Omega_zeta", "Omega_xi", "Omega_eta")):
        if idx[name] is not None:
            w[idx[name]] = omega[j]
    params = problem_params(problem, scene, s)
    with np.errstate(all="ignore"):
        if est.method == "straight line":
            beam = _straight_forces_and_moments(scene, problem, s, w, params)
            _straight_kinematics(scene, problem, s, w, params, beam)
            if idx["s_star"] is not None:
                w[idx["s_star"]] = cumulative(1.0 + w[idx["T"]] / EA, s)
        else:
            target = {n: np.gradient(w[idx[n]], s) for n in ("Omega_xi", "Omega_eta") if idx[n] is not None}
            _shear_from_moment_rows(module, s, w, params, target)
    w[~np.isfinite(w)] = 0.0
    return s, w
