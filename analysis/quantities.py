"""What engineers read off a solved scene: profiles along s and the summary of headline numbers.

:func:`profiles` evaluates a solution on the output points: effective tension
T and wall tension P = T - p_o A_o + (p_i' + p + rho_i c^2) A_i (II.91.2),
angles, curvature, bending moment, torque, shear, seabed penetration and the
current seen; :func:`summary` gives the end tensions and angles, the
touchdown, the extremes and where they are, and how the solver got there.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from solvers.collocation import StaticResult

from .grid import along, guess_grid
from .loads import current_speed, pressure_offset
from .scene import Scene
from .setup import SceneProblem
from .shape import StateRows, in_plane_rigidity
from .initial_states import problem_params


PROFILE_UNITS = {
    "s": "m", "s_star": "m", "x": "m", "y": "m", "z": "m", "T": "N", "P": "N",
    "phi_deg": "deg", "theta_deg": "deg", "psi_deg": "deg", "curvature": "rad/m",
    "bending_moment": "N*m", "torque": "N*m", "shear": "N", "penetration": "m", "current": "m/s",
}


def profile_points(scene: Scene, points: int) -> np.ndarray:
    """Output points: ``points`` equally spaced in s, with the segment joins (m)."""
    return guess_grid(scene, points)


def profiles(sp: SceneProblem, sol, points: int) -> dict[str, np.ndarray]:
    """Engineering profiles along s from a solution callable s (M,) -> (N, M).

    Returns
    -------
    dict
        name -> (M,) array, units in :data:`PROFILE_UNITS`: effective tension T
        and wall tension P (II.91.2), angles (deg), curvature |zeta_s| (rad/m),
        bending moment |M^xi xi + M^eta eta| (N*m), torque GI_p Omega^zeta (N*m),
        shear |Q|, seabed penetration, current speed.
    """
    scene, module = sp.scene, sp.module
    idx = StateRows(module)
    s = profile_points(scene, points)
    w = np.asarray(sol(s), dtype=float)
    get = lambda n: w[idx[n]] if idx[n] is not None else np.zeros_like(s)  # noqa: E731
    y = get("y")
    out = {"s": s, "s_star": get("s_star"), "x": get("x"), "y": y, "z": get("z"), "T": get("T")}
    offset = along(scene, s, lambda seg, f: pressure_offset(scene, seg, f, np.interp(seg.s0 + f * seg.length, s, y)))
    out["P"] = out["T"] - offset
    for n in ("phi", "theta", "psi"):
        out[f"{n}_deg"] = np.degrees(get(n))
    if idx["Omega_eta"] is not None:
        Ox, Oe = get("Omega_xi"), get("Omega_eta")
        EI_eta = along(scene, s, lambda seg, f: in_plane_rigidity(seg, sp.shape).at(f))
        EI_xi = along(scene, s, lambda seg, f: seg.EI_xi.at(f))
        out["curvature"] = np.hypot(Ox, Oe)
        out["bending_moment"] = np.hypot(EI_xi * Ox, EI_eta * Oe)
        GI = along(scene, s, lambda seg, f: seg.GI_p.at(f))
        out["torque"] = GI * get("Omega_zeta")
        out["shear"] = np.hypot(get("Q_xi"), get("Q_eta"))
    else:
        # The cable: curvature |zeta_s| = sqrt(theta_s^2 + cos^2(theta) phi_s^2) from the rhs rows.
        params = problem_params(sp.problem, scene, s)
        f = module.rhs(s, w, params)
        phi_s = f[idx["phi"]]
        theta_s = f[idx["theta"]] if idx["theta"] is not None else 0.0
        out["curvature"] = np.sqrt(theta_s ** 2 + (np.cos(get("theta")) * phi_s) ** 2)
        out["bending_moment"] = np.zeros_like(s)
        out["torque"] = np.zeros_like(s)
        out["shear"] = np.zeros_like(s)
    y_seabed = scene.environment.y_seabed
    out["penetration"] = np.maximum(y_seabed - y, 0.0) if y_seabed is not None else np.zeros_like(s)
    out["current"] = current_speed(scene, y)[0]
    return out


def touchdown(scene: Scene, prof: Mapping[str, np.ndarray]) -> dict | None:
    """The last point (from the bottom) where the riser rests on the seabed, or None.

    Contact is y < y_seabed (the linear seabed pushes back only when penetrated);
    the touchdown point is where y crosses y_seabed upwards after the last contact
    point, interpolated linearly between output points.
    """
    y_b = scene.environment.y_seabed
    if y_b is None or scene.environment.seabed_stiffness is None:
        return None
    s, y = prof["s"], prof["y"]
    contact = np.nonzero(y < y_b)[0]
    if contact.size == 0:
        return None
    i = int(contact[-1])
    if i + 1 < len(s):
        frac = (y_b - y[i]) / (y[i + 1] - y[i]) if y[i + 1] != y[i] else 0.0
        s_td = s[i] + frac * (s[i + 1] - s[i])
    else:
        s_td = s[i]
    at = lambda name: float(np.interp(s_td, s, prof[name]))  # noqa: E731
    return {"s": float(s_td), "x": at("x"), "z": at("z"), "T": at("T"),
            "max_penetration": float(prof["penetration"].max())}


def _extreme(prof, name: str, largest: bool = True) -> dict:
    values = prof[name]
    i = int(np.argmax(values) if largest else np.argmin(values))
    return {"value": float(values[i]), "s": float(prof["s"][i]), "y": float(prof["y"][i])}


def from_vertical_deg(prof: Mapping[str, np.ndarray], i: int) -> float:
    """Angle (deg) of the tangent at output point i from the vertical: t_y = cos(theta) sin(phi) (II.15)."""
    phi, theta = math.radians(prof["phi_deg"][i]), math.radians(prof["theta_deg"][i])
    t_y = math.cos(theta) * math.sin(phi)
    return float(math.degrees(math.acos(max(-1.0, min(1.0, t_y)))))


def end_angles(prof: Mapping[str, np.ndarray], i: int) -> dict:
    """phi, theta and the angle from the vertical (deg) at output point i (0 or -1: an end)."""
    return {"phi_deg": float(prof["phi_deg"][i]), "theta_deg": float(prof["theta_deg"][i]),
            "from_vertical_deg": from_vertical_deg(prof, i)}


def summary(sp: SceneProblem, result: StaticResult, prof: Mapping[str, np.ndarray] | None,
            refreshes: int = 0) -> dict:
    """The headline numbers of a solved scene (floats, strs, dicts: what ``riser solve --json`` prints).

    A number the solver could not compute is NaN; JSON writes it as null
    (:mod:`analysis.jsonio`).
    """
    residual = max(result.residual) if result.residual is not None else float("nan")
    out = {
        "scene": sp.scene.name,
        "variant": sp.variant,
        "n_states": len(sp.module.STATES),
        "status": int(result.status),
        "message": result.message,
        "success": bool(result.success),
        "residual": float(residual),
        "error_estimate": float(result.error_estimate),
        "n_nodes": int(result.n_nodes),
        "newton_iterations": int(result.niter),
        "refreshes": int(refreshes),
        "wall_time_s": float(result.wall_time),
        "initial_guess": sp.estimate.method,
    }
    if prof is None or not result.success:
        return out
    out["ends"] = {
        "bottom": {"T_N": float(prof["T"][0]), "P_N": float(prof["P"][0]), **end_angles(prof, 0),
                   "position_m": [float(prof[c][0]) for c in "xyz"]},
        "top": {"T_N": float(prof["T"][-1]), "P_N": float(prof["P"][-1]), **end_angles(prof, -1),
                "position_m": [float(prof[c][-1]) for c in "xyz"]},
    }
    out["touchdown"] = touchdown(sp.scene, prof)
    out["max_curvature"] = _extreme(prof, "curvature")
    out["max_bending_moment"] = _extreme(prof, "bending_moment")
    out["min_effective_tension"] = _extreme(prof, "T", largest=False)
    out["max_effective_tension"] = _extreme(prof, "T")
    return out
