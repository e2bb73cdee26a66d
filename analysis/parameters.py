"""Model parameters of a segment: a value for every name in a generated variant's ``PARAMS``.

:func:`segment_params` maps the scene's quantities -- rigidities, weights from
masses x g, buoyancy from displaced volume x rho_w g, contents rho_i A_i g,
internal-fluid inertias, drag and added-mass coefficients, the seabed (its
stiffness and damping), the structural damping, and the current at the riser's elevation -- onto the symbols of the derivation, as
floats on a uniform segment and functions of s where the segment tapers.

The current and the iterate's elevation
---------------------------------------
The strip-theory loads read the current U_c(y) at the node's elevation as the
parameters U_cx, U_cz (and their y-slopes U_cx_y, U_cz_y, which the generated
Jacobian uses for the chain rule).  The collocation solver evaluates segment
parameters once per mesh as functions of s, so U_cx(s) is the profile at y(s)
of a *known* shape (the initial guess first, then each solution), and the
slopes are passed as zero in those frozen solves: the Jacobian then matches
the frozen right-hand side and Newton stays quadratic (the statics refresh
the shape until the current settles, :mod:`analysis.statics`).
"""
from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from .loads import buoyancy_weight_and_lift, current_components, effective_weight, inner_area, outer_area
from .scene import Scene, SegmentSpec
from .shape import ModelShape, in_plane_rigidity


#: Regularisation speed of |u| in the drag law (m/s), the derivation's default:
#: far below any current of interest, large enough for a finite Jacobian at u = 0.
DRAG_REGULARISATION = 1e-6


#: How far h_w is moved beyond a piece split at the sea surface (m): any value
#: beyond the riser's reach does; only the switch B* (y <= h_w) reads h_w (C.21).
SURFACE_FAR = 1.0e6


def _providers(scene: Scene, seg: SegmentSpec, shape: ModelShape) -> dict[str, Callable]:
    """Parameter name -> function of the fraction f along the segment (float or ndarray)."""
    env, con = scene.environment, scene.contents
    g = env.gravity
    L = seg.length
    EI_plane = in_plane_rigidity(seg, shape)
    EI_other = seg.EI_eta if EI_plane is seg.EI_xi else seg.EI_xi
    A_i = inner_area(seg)
    Ji_bend = con.density * math.pi * seg.inner_diameter ** 4 / 64.0   # rho_i I of the bore (II.86-II.87)
    m_b = seg.buoyancy.coverage * seg.buoyancy.mass_per_length if seg.buoyancy else 0.0

    def m_R(f):
        return seg.mass_per_length.at(f)

    def J_R_bend(f):
        # Riser material about a diameter: m (D_o^2 + D_i^2)/16 (a tube's I/A), modules ignored.
        return m_R(f) * (seg.outer_diameter.at(f) ** 2 + seg.inner_diameter ** 2) / 16.0

    const = lambda v: (lambda f: v)  # noqa: E731
    table = {
        "EA": seg.EA.at,
        "EI_eta": EI_plane.at,
        "EI_xi": (seg.EI_xi if not shape.planar else EI_other).at,
        "EI_eta_s": const(EI_plane.slope(L)),
        "EI_xi_s": const((seg.EI_xi if not shape.planar else EI_other).slope(L)),
        "GI_p": seg.GI_p.at,
        "GI_p_s": const(seg.GI_p.slope(L)),
        "W": lambda f: effective_weight(scene, seg, f, submerged=env.in_water),
        "W_R": lambda f: m_R(f) * g,
        "W_b": lambda f: buoyancy_weight_and_lift(scene, seg, f)[0],
        "B_b": lambda f: buoyancy_weight_and_lift(scene, seg, f)[1],
        "W_i": const(con.density * g * A_i),
        "B_star": lambda f: env.water_density * g * outer_area(seg, f),
        "A_o": lambda f: outer_area(seg, f),
        "A_i": const(A_i),
        "rho_w": const(env.water_density),
        "rho_i": const(con.density),
        "g": const(g),
        "h_w": const(env.h_w),
        "h_i": const(con.free_surface_elevation),
        "c": const(con.flow_speed),
        "p": const(con.overpressure),
        "nu": const(0.5),  # C.21 is the seed's nu = 1/2; only C.20 variants read nu
        "D_h": seg.hydrodynamic_diameter.at,
        "D_m": seg.added_mass_diameter.at,
        "C_Dn": const(seg.C_Dn),
        "C_Dt": const(seg.C_Dt),
        "C_a": const(seg.C_a),
        "u_reg": const(DRAG_REGULARISATION),
        "y_seabed": const(env.y_seabed if env.y_seabed is not None else 0.0),
        "k_seabed": const(env.seabed_stiffness or 0.0),
        "c_seabed": const(env.seabed_damping),
        "c_Delta": const(seg.damping_translational),
        "c_Theta": const(seg.damping_rotational),
        "Ji_zeta": const(2.0 * Ji_bend),
        "Ji_xi": const(Ji_bend),
        "Ji_eta": const(Ji_bend),
        "m": lambda f: m_R(f) + m_b + con.density * A_i,
        "m_zeta": lambda f: m_R(f) + m_b,
        "J_R_xi": J_R_bend,
        "J_R_eta": J_R_bend,
        "J_R_zeta": lambda f: 2.0 * J_R_bend(f),
        "J_xi": lambda f: J_R_bend(f) + Ji_bend,
        "J_eta": lambda f: J_R_bend(f) + Ji_bend,
        "J_zeta": lambda f: 2.0 * (J_R_bend(f) + Ji_bend),
    }
    for name in ("F_H", "M_H", "Delta", "Theta"):
        for comp in ("zeta", "xi", "eta"):
            table[f"{name}_{comp}"] = const(0.0)  # no loads beyond the scene's (general loads: F_H = 0)
    return table


CURRENT_PARAMS = ("U_cx", "U_cz", "U_cx_y", "U_cz_y")
#: The wave loads' fluid velocity and acceleration and their position slopes (derivation.wave_loads):
#: supplied at every node, position and time by the load function of ``riser simulate``
#: (:func:`analysis.simulation.wave_loads`), which overrides these segment values (0) always.
FLUID_PARAMS = tuple(f"{q}_f{c}{slope}" for q in ("U", "A") for c in "xyz" for slope in ("", "_x", "_y", "_z"))


def _as_segment_value(fn: Callable, seg: SegmentSpec):
    """A float when the segment is uniform, else a callable s (M,) -> (M,)."""
    if not seg.varies:
        return float(np.asarray(fn(0.0)))
    return lambda s, fn=fn, s0=seg.s0, L=seg.length: np.broadcast_to(
        np.asarray(fn((np.asarray(s, dtype=float) - s0) / L), dtype=float), np.shape(s)).copy()


def segment_params(scene: Scene, seg: SegmentSpec, module, shape: ModelShape,
                   y_of_s: Callable[[np.ndarray], np.ndarray] | None = None,
                   side: str = "both") -> dict[str, Any]:
    """A value for every name of ``module.PARAMS`` on one segment.

    Parameters
    ----------
    scene, seg : the scene and one of its segments
    module : generated variant module
    shape : ModelShape
        Planar models bend about the in-plane principal axis.
    y_of_s : callable s (M,) -> y (M,) (m), optional
        Elevation of a known shape, where the current is evaluated (module
        docstring); None: the current is evaluated at y = 0.
    side : str
        ``"both"``, or for a piece of a segment split at the sea surface
        ``"below"`` / ``"above"`` it (see :func:`surface_pieces`): h_w is moved
        far above / below the piece, so that B* = rho_w g A_o (y <= h_w) does
        not switch inside it, and there is no current above the surface.

    Returns
    -------
    dict
        name -> float or callable s (M,) -> (M,).

    Raises
    ------
    KeyError
        For a parameter the scene has no quantity for (a new model term).
    """
    table = _providers(scene, seg, shape)
    out: dict[str, Any] = {}
    for name in module.PARAMS:
        if name in CURRENT_PARAMS:
            out[name] = _current_param(scene, name, y_of_s, side)
        elif name in FLUID_PARAMS:
            out[name] = 0.0
        elif name == "h_w" and side != "both":
            out[name] = scene.environment.h_w + (SURFACE_FAR if side == "below" else -SURFACE_FAR)
        elif name in table:
            out[name] = _as_segment_value(table[name], seg)
        else:
            raise KeyError(f"{module.NAME}: parameter {name!r} has no scene quantity in "
                           f"analysis.parameters (a new model term?)")
    return out


def _current_param(scene: Scene, name: str, y_of_s, side: str = "both"):
    """U_cx / U_cz at the known shape's elevation; their slopes 0 in frozen solves (module docstring).

    On a piece above the sea surface (``side == "above"``) there is no water and
    no current; below it (``"below"``) the profile is read at depth >= 0 even
    where the known shape pokes a little above the surface.
    """
    cur = scene.environment.current
    if cur is None or cur.is_zero or name.endswith("_y") or side == "above":
        return 0.0
    if y_of_s is None:
        return float(current_components(scene, 0.0)[name][0])
    h_w = scene.environment.h_w
    clamp = (lambda y: np.minimum(y, h_w)) if side == "below" else (lambda y: y)
    return lambda s: current_components(scene, clamp(y_of_s(np.asarray(s, dtype=float))))[name]
