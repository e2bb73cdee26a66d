"""Loads of the strip theory on a segment (II.6-II.8, II.91): weights, buoyancy, pressures, the current.

Pure functions of a scene, a segment and the fraction ``f`` along it (0 at its
start, 1 at its end; floats or arrays): the effective weight W of II.8, the
pressure offset T - P between effective and wall tension (II.91.2) and its
slope, and the current profile U_c(y) with its slope.  Units SI.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .scene import Scene, SegmentSpec


def outer_area(seg: SegmentSpec, f) -> np.ndarray:
    """A_o = pi D_o^2 / 4 (m^2) at fraction ``f`` of the segment."""
    return math.pi * seg.outer_diameter.at(f) ** 2 / 4.0


def inner_area(seg: SegmentSpec) -> float:
    """A_i = pi D_i^2 / 4 (m^2), constant along a segment."""
    return math.pi * seg.inner_diameter ** 2 / 4.0


def buoyancy_weight_and_lift(scene: Scene, seg: SegmentSpec, f) -> tuple[Any, Any]:
    """(W_b, B_b) in N/m: module weight in air and module buoyancy, smeared over the segment.

    B_b = coverage * rho_w g pi (D_b^2 - D_o^2) / 4: the modules displace the
    annulus between their outer diameter and the pipe's (the pipe's own
    displacement is B* = rho_w g A_o, counted separately in II.8).
    """
    b = seg.buoyancy
    if b is None:
        return 0.0, 0.0
    g, rho_w = scene.environment.gravity, scene.environment.water_density
    W_b = b.coverage * b.mass_per_length * g
    B_b = b.coverage * rho_w * g * math.pi * (b.outer_diameter ** 2 - seg.outer_diameter.at(f) ** 2) / 4.0
    return W_b, B_b


def effective_weight(scene: Scene, seg: SegmentSpec, f, submerged: bool = True):
    """W = W_R + W_i + W_b - B_b - B* (II.8), N/m, at fraction ``f`` (B* only when submerged)."""
    env = scene.environment
    W_R = seg.mass_per_length.at(f) * env.gravity
    W_i = scene.contents.density * env.gravity * inner_area(seg)
    W_b, B_b = buoyancy_weight_and_lift(scene, seg, f)
    B_star = env.water_density * env.gravity * outer_area(seg, f) if (submerged and env.in_water) else 0.0
    return W_R + W_i + W_b - B_b - B_star


def external_pressure(scene: Scene, y) -> np.ndarray:
    """p_o = rho_w g (h_w - y) (Pa) below the sea surface, 0 above it and out of water (II.6), at elevations y."""
    env = scene.environment
    y = np.asarray(y, dtype=float)
    return env.water_density * env.gravity * np.maximum(env.h_w - y, 0.0) if env.in_water else 0.0 * y


def contents_head(scene: Scene, y) -> np.ndarray:
    """p_i' = rho_i g (h_i - y) (Pa) below the contents' free surface, 0 above it (II.7), at elevations y."""
    con = scene.contents
    return con.density * scene.environment.gravity * np.maximum(con.free_surface_elevation - np.asarray(y, dtype=float), 0.0)


def pressure_offset(scene: Scene, seg: SegmentSpec, f, y):
    """T - P = p_o A_o - (p_i' + p + rho_i c^2) A_i (N) at elevation ``y`` (II.91.2).

    p_o = rho_w g (h_w - y) below the sea surface and 0 above it (II.6);
    p_i' = rho_i g (h_i - y) below the contents' free surface, 0 above (II.7).
    """
    con = scene.contents
    y = np.asarray(y, dtype=float)
    p_o, p_i = external_pressure(scene, y), contents_head(scene, y)
    return p_o * outer_area(seg, f) - (p_i + con.overpressure + con.density * con.flow_speed ** 2) * inner_area(seg)


def pressure_offset_slope(scene: Scene, seg: SegmentSpec, f, y) -> float:
    """d(T - P)/dy (N/m) of :func:`pressure_offset` (for the analytic end-condition Jacobian)."""
    env, con = scene.environment, scene.contents
    d_po = -env.water_density * env.gravity if (env.in_water and y < env.h_w) else 0.0
    d_pi = -con.density * env.gravity if y < con.free_surface_elevation else 0.0
    return float(d_po * outer_area(seg, f) - d_pi * inner_area(seg))


def wall_end_offset(scene: Scene, seg: SegmentSpec, f, y):
    """T - (P + p_o (A_o - A_i)) (N) at a ``force_on = "wall"`` end at elevation ``y``.

    The end of the wall is an annulus A_o - A_i open to the water around it, which presses it with
    p_o: the wall tension there is the applied force's less p_o (A_o - A_i), so that T = F_t +
    :func:`pressure_offset` - p_o (A_o - A_i) = F_t + (p_o - p_i' - p - rho_i c^2) A_i.  An open end
    under water, its contents at the sea's pressure (flooded, or discharging into it) and no force:
    T = -rho_i c^2 A_i, as in air.  (Without the annulus's pressure a flooded pipe standing in 1000 m
    of water, its open top free, had T = p_o (A_o - A_i) = +14.8 kN there instead of 0.)
    """
    y = np.asarray(y, dtype=float)
    return pressure_offset(scene, seg, f, y) - external_pressure(scene, y) * (outer_area(seg, f) - inner_area(seg))


def wall_end_offset_slope(scene: Scene, seg: SegmentSpec, f, y) -> float:
    """d/dy (N/m) of :func:`wall_end_offset` (for the analytic end-condition Jacobian)."""
    env = scene.environment
    d_po = -env.water_density * env.gravity if (env.in_water and y < env.h_w) else 0.0
    return pressure_offset_slope(scene, seg, f, y) - float(d_po * (outer_area(seg, f) - inner_area(seg)))


def end_section(scene: Scene, end_which: str) -> tuple[SegmentSpec, float]:
    """(segment at the end, fraction along it) for 'bottom' or 'top'."""
    return (scene.segments[0], 0.0) if end_which == "bottom" else (scene.segments[-1], 1.0)


def current_speed(scene: Scene, y) -> tuple[np.ndarray, np.ndarray]:
    """(speed U (m/s), dU/dy (1/s)) of the current at elevations ``y`` (array_like).

    Linear in depth d = h_w - y between the profile points, constant beyond the
    first and last (so dU/dy = 0 there), and zero above the sea surface.
    """
    y = np.atleast_1d(np.asarray(y, dtype=float))
    cur = scene.environment.current
    if cur is None or cur.is_zero:
        return np.zeros_like(y), np.zeros_like(y)
    depth = scene.environment.h_w - y
    d, u = np.asarray(cur.depths), np.asarray(cur.speeds)
    speed = np.where(depth >= 0.0, np.interp(depth, d, u), 0.0)
    slope = np.zeros_like(y)
    if len(d) > 1:
        k = np.clip(np.searchsorted(d, depth, side="right") - 1, 0, len(d) - 2)
        inside = (depth >= d[0]) & (depth < d[-1])
        slope = np.where(inside, -(u[k + 1] - u[k]) / (d[k + 1] - d[k]), 0.0)  # dU/dy = -dU/dd
    return speed, slope


def current_components(scene: Scene, y) -> dict[str, np.ndarray]:
    """U_cx, U_cz (m/s) and their y-slopes (1/s) at elevations ``y`` (direction from x towards z)."""
    speed, slope = current_speed(scene, y)
    cur = scene.environment.current
    beta = cur.direction if cur is not None else 0.0
    c, s = math.cos(beta), math.sin(beta)
    return {"U_cx": c * speed, "U_cz": s * speed, "U_cx_y": c * slope, "U_cz_y": s * slope}
