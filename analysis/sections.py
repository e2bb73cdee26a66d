"""Section rigidities of App. A: a cross-section of annuli and rectangles -> EA, principal EI, GI_p, mass.

:func:`principal_rigidities` is the numeric form of A.15-A.18 (its maximum
branch derived in :mod:`derivation.appendix_a`, whose symbolic results the
tests compare it with); :func:`section_properties` sums the parts.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from .scene import SectionPart


@dataclasses.dataclass(frozen=True)
class SectionProperties:
    """What App. A gives for a section (SI): EA (A.19), principal EI (A.15-A.18), GI_p, mass."""

    EA: float
    EI_xi: float
    EI_eta: float
    angle: float          # rad, from the section axis X to xi (the maximum)
    GI_p: float
    mass_per_length: float
    centroid: tuple       # (X_C, Y_C), m, E-weighted (A.1, A.2)


def _part_geometry(part: SectionPart) -> tuple[float, float, float, float]:
    """(area, I about the part's own X-parallel axis, I about its Y-parallel axis, torsion constant), SI."""
    if part.shape == "annulus":
        D, d = part.outer_diameter, part.inner_diameter
        area = math.pi * (D ** 2 - d ** 2) / 4.0
        second = math.pi * (D ** 4 - d ** 4) / 64.0
        return area, second, second, 2.0 * second  # polar moment = torsion constant of an annulus
    w, h = part.width, part.height
    a, b = max(w, h), min(w, h)
    # Saint-Venant torsion constant of a solid rectangle (Roark's approximation, within 4 %).
    torsion = a * b ** 3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b ** 4 / (12.0 * a ** 4)))
    return w * h, w * h ** 3 / 12.0, h * w ** 3 / 12.0, torsion


def principal_rigidities(EIxx, EIyy, EIxy):
    """Principal bending rigidities and the angle of the axis of the maximum.

    The angle solves (A.15) ``tan 2phi = 2 EI^xy / (EI^yy - EI^xx)`` with the
    maximum condition derived from the second derivative, ``EI^xy sin 2phi < 0``
    and ``(EI^xx - EI^yy) cos 2phi > 0`` (the seed's ``sin 2phi < 0`` holds only
    for ``EI^xy > 0``); there ``EI^{xi eta} = 0`` (A.16).

    Parameters
    ----------
    EIxx, EIyy, EIxy : array_like
        Centroidal rigidities (A.6-A.8) [N m^2].

    Returns
    -------
    EI_max : numpy.ndarray
        ``EI^{xi xi}`` at the principal angle (A.17).
    EI_min : numpy.ndarray
        ``EI^{eta eta}`` at the principal angle (A.18).
    angle : numpy.ndarray
        Angle from C-x to the principal axis C-xi of the maximum, in (-pi/2, pi/2] [rad].
    """
    EIxx, EIyy, EIxy = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (EIxx, EIyy, EIxy)))
    mean = 0.5 * (EIxx + EIyy)
    half_diff = 0.5 * (EIxx - EIyy)
    radius = np.hypot(half_diff, EIxy)
    # atan2(sin, cos) with sin 2phi ~ -EIxy, cos 2phi ~ (EIxx - EIyy): the maximum branch.
    angle = 0.5 * np.arctan2(-EIxy, half_diff)
    return mean + radius, mean - radius, angle


def section_properties(parts: Sequence[SectionPart]) -> SectionProperties:
    """Rigidities of a section of annuli and axis-aligned rectangles (App. A).

    EA = sum E A (A.19); the E-weighted centroid (A.1, A.2); EI^xx = int E y^2,
    EI^yy = int E x^2, EI^xy = int E x y about it (A.6-A.8, parallel-axis theorem
    per part); principal values and angle by
    :func:`principal_rigidities` (A.15-A.18).  GI_p: an
    annulus centred on the centroid adds G times its polar moment; every other
    part adds only G times its own torsion constant (the parts twist
    independently, a lower bound; App. A leaves GI_p to the stress-function
    method, so give GI_p explicitly when it matters).

    Parameters
    ----------
    parts : sequence of SectionPart
        At least one.

    Returns
    -------
    SectionProperties
    """
    geo = [_part_geometry(p) for p in parts]
    EA = sum(p.E * g[0] for p, g in zip(parts, geo))
    XC = sum(p.E * g[0] * p.center[0] for p, g in zip(parts, geo)) / EA
    YC = sum(p.E * g[0] * p.center[1] for p, g in zip(parts, geo)) / EA
    EIxx = EIyy = EIxy = GJ = mass = 0.0
    for p, (area, Ix, Iy, J) in zip(parts, geo):
        dx, dy = p.center[0] - XC, p.center[1] - YC
        EIxx += p.E * (Ix + area * dy * dy)
        EIyy += p.E * (Iy + area * dx * dx)
        EIxy += p.E * area * dx * dy
        GJ += p.G * J
        mass += p.density * area
    EI_max, EI_min, angle = principal_rigidities(EIxx, EIyy, EIxy)
    return SectionProperties(EA=EA, EI_xi=float(EI_max), EI_eta=float(EI_min), angle=float(angle),
                             GI_p=GJ, mass_per_length=mass, centroid=(XC, YC))
