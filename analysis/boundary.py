"""The scene's end conditions as the N boundary conditions of the static problem (seed II.3, II.11, II.15).

Positions, force balances F(L) = F_applied and F(0) = -F_applied in inertial
components (the internal force C^T [T, Q^xi, Q^eta] with the generated rotation
matrix, :mod:`generated.rotation`), tangent angles, bending moments EI Omega =
applied moment . (xi or eta) (II.11), psi, torque, s*(0) = 0; each with its
analytic Jacobian.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from generated.rotation import rotation_partials
from solvers.problem import BoundaryCondition, fix_state

from .ends import ConditionSpec, end_conditions
from .loads import end_section, wall_end_offset, wall_end_offset_slope
from .scene import Scene
from .shape import ModelShape, StateRows, in_plane_rigidity, principal_psi


def _slot(end: str, grad: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    zero = np.zeros(n)
    return (grad, zero) if end == "a" else (zero, grad)


def _force_condition(scene: Scene, module, cond: ConditionSpec) -> BoundaryCondition:
    """F_i(end) = +-F_applied,i: the internal force C^T [T, Q^xi, Q^eta] (II.3) in inertial components.

    At the top F(L) = F_applied; at the bottom F(0) = -F_applied (F(s) is the
    force of the part beyond s on the part before it).  With ``force_on =
    "wall"`` the tangential part uses the wall tension P = T - (T - P) (II.91.2) with the water's
    pressure on the wall's open end, P + p_o (A_o - A_i) (:func:`analysis.loads.wall_end_offset`).
    """
    idx = StateRows(module)
    end = cond.end
    i = "xyz".index(cond.component)
    sign = 1.0 if end.end == "b" else -1.0
    applied = sign * end.force[i]
    seg, f = end_section(scene, end.which)
    wall = end.force_on == "wall"
    names = ("T", "Q_xi", "Q_eta", "phi", "theta", "psi")

    def evaluate(w):
        T, Q1, Q2, phi, theta, psi = (idx.value(w, n) for n in names)
        C, C_phi, C_theta, C_psi = rotation_partials(phi, theta, psi)
        body = np.array([T, Q1, Q2])
        offset = 0.0
        grad = np.zeros(idx.n)
        if wall:
            y = idx.value(w, "y")
            offset = float(wall_end_offset(scene, seg, f, y))
            body = body - np.array([offset, 0.0, 0.0])
            if idx["y"] is not None:
                grad[idx["y"]] = -wall_end_offset_slope(scene, seg, f, y) * C[0, i]
        value = float(C[:, i] @ body)
        for n, row in (("T", 0), ("Q_xi", 1), ("Q_eta", 2)):
            if idx[n] is not None:
                grad[idx[n]] += C[row, i]
        for n, dC in (("phi", C_phi), ("theta", C_theta), ("psi", C_psi)):
            if idx[n] is not None:
                grad[idx[n]] += float(dC[:, i] @ body)
        return value - applied, grad

    w_of = (lambda wa, wb: wa) if end.end == "a" else (lambda wa, wb: wb)
    label = f"F_{cond.component}({end.end}) = {applied:g}" + (" (wall)" if wall else "")
    return BoundaryCondition(lambda wa, wb: evaluate(w_of(wa, wb))[0],
                             lambda wa, wb: _slot(end.end, evaluate(w_of(wa, wb))[1], idx.n), label)


def _moment_condition(scene: Scene, module, shape: ModelShape, cond: ConditionSpec) -> BoundaryCondition:
    """EI^bb Omega^b (or GI_p Omega^zeta) = +-M_applied . e_b at the end (II.11)."""
    idx = StateRows(module)
    end = cond.end
    axis = {"zeta": 0, "xi": 1, "eta": 2}[cond.component]
    seg, f = end_section(scene, end.which)
    rigidity = {"zeta": seg.GI_p, "xi": seg.EI_xi, "eta": in_plane_rigidity(seg, shape)}[cond.component]
    EI = float(rigidity.at(f))
    state = f"Omega_{cond.component}"
    sign = 1.0 if end.end == "b" else -1.0
    moment = sign * np.asarray(end.moment)
    name = "M^" + cond.component
    if not moment.any():
        bc = fix_state(module, end.end, state, 0.0)
        return dataclasses.replace(bc, label=f"{name}({end.end}) = 0 ({state} = 0)")
    k = idx[state]

    def evaluate(w):
        phi, theta, psi = (idx.value(w, n) for n in ("phi", "theta", "psi"))
        C, C_phi, C_theta, C_psi = rotation_partials(phi, theta, psi)
        grad = np.zeros(idx.n)
        grad[k] = EI
        for n, dC in (("phi", C_phi), ("theta", C_theta), ("psi", C_psi)):
            if idx[n] is not None:
                grad[idx[n]] -= float(dC[axis] @ moment)
        return EI * float(w[k]) - float(C[axis] @ moment), grad

    w_of = (lambda wa, wb: wa) if end.end == "a" else (lambda wa, wb: wb)
    return BoundaryCondition(lambda wa, wb: evaluate(w_of(wa, wb))[0],
                             lambda wa, wb: _slot(end.end, evaluate(w_of(wa, wb))[1], idx.n),
                             f"{name}({end.end}) = applied moment . e_{cond.component}")


def boundary_conditions(scene: Scene, module, shape: ModelShape) -> list[BoundaryCondition]:
    """The N boundary conditions of the scene for ``module`` (seed II.15).

    Raises
    ------
    ValueError
        When the count differs from N (load_scene has already checked it for the
        model shape, so this means the module does not match that shape).
    """
    specs = end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    out = []
    for c in specs:
        if c.kind == "position":
            out.append(fix_state(module, c.end.end, c.component, c.end.position["xyz".index(c.component)]))
        elif c.kind == "force":
            out.append(_force_condition(scene, module, c))
        elif c.kind == "tangent":
            out.append(fix_state(module, c.end.end, c.component, getattr(c.end, c.component)))
        elif c.kind in ("bending", "torque"):
            out.append(_moment_condition(scene, module, shape, c))
        elif c.kind == "twist":
            out.append(fix_state(module, c.end.end, "psi", principal_psi(scene, c.end.psi)))
        elif c.kind == "arc":
            out.append(fix_state(module, "a", "s_star", 0.0))
        else:
            raise ValueError(f"{scene.path}: ends: {c.label} ({c.kind}) cannot be a boundary condition")
    if len(out) != len(module.STATES):
        raise ValueError(f"{scene.path}: ends: {len(out)} conditions for the {len(module.STATES)} states of "
                         f"{module.NAME} (model shape {shape.label} expects {shape.n_states})")
    return out
