"""The time-domain mesh of a suspended span in motion: intervals short beside its transverse wavelength.

The statics' mesh follows the static shape, which is smooth along a suspended span, and
``[dynamics] max_interval`` (L / 50 by default) caps it by the riser's length alone.  A short,
heavy segment in large motion can then be left with a few long intervals: the top chain of a
chain-wire-chain mooring leg (``tests/examples.py`` ``CHAIN_WIRE_CHAIN``, fairlead 1500 m out,
5 m surge at 12 s ramped over 12 s) had 4 intervals of 25 m over its 100 m, an 11th to a 17th
of its transverse wavelength at 12 s (279 m at its foot's static 85.7 kN, 431 m at the
fairlead's 203.8 kN).  The collocation of the moving chain on intervals that coarse fed a
tension oscillation of 6.67 Hz over the whole line (an axial
standing wave, its antinode at the fairlead) that grew after the ramp until the grounded chain
went into compression, although the tension of the converged run never falls below 17 kN (the
model is well posed there).  Measured (order 4, rho_inf 0.5, the default mesh):

* fixed steps of 0.005 s stopped at 35.9 s, of 0.0025 s at 33.1 s; of 0.02 s ran the 36 s:
  the longer step's numerical damping hid the growth, which is why a tighter ``tol`` (shorter
  steps) made it worse and rho_inf = 0 or tol 1e-4 ran through; the step-size control is not
  the cause;
* about the static state the fixed step's amplification matrix has |mu| <= 1 + 1e-13, so the
  linear modes (``riser modes``) show nothing; linearised about the state at 18 s (the top
  surging at 2.6 m/s) one 0.005 s step amplifies a 6.668 Hz mode by 1.0021 (indicative only:
  on the refined mesh below the same frozen linearisation still amplifies a 12.7 Hz mode by
  1.0010, and that run did not grow);
* not the cable's EI = 0 (ill-posed at T <= 0 only): with EI = 1e3 N m^2 in every segment and
  max_interval = 34.0 (L / 50, no cut), at tol 1e-5 the rod ran the 48 s, but in 32576 steps,
  its top tension 197.1 .. 213.5 kN (the cable on the cut mesh below: 4334 steps,
  197.9 .. 210.4 kN);
* the top chain's intervals cut to 12.5 m (8 intervals) made the tol 1e-5 run complete its 48 s
  (5373 steps); the grounded chain's 33 m intervals cut to 15 m changed nothing (the seabed
  contact is not the cause); order 6 on the same mesh, or ``max_interval = 15.0`` everywhere,
  completed too (the latter: top tension 197.9 .. 210.5 kN, as tol 1e-4 gives);
* on this module's mesh (153 intervals in all, 137 before) the tol 1e-5 run completes in 4334
  steps, top tension 197.9 .. 210.4 kN; at tol 1e-7 it still grows, more slowly: it stopped in
  compression at 29.6 s (T = -3.985 N at s = 220.17 m); with 48 intervals per wavelength (176)
  it completed, its steps still shrinking as the oscillation grew (1.3e-3 s at 10 s, 1.9e-4 s
  at 46 s); with ``max_interval = 15.0`` everywhere the steps fell to 5e-8 s by 40.4 s, the top
  tension then in 184 .. 218 kN.  The cut shrinks the growth, it does not remove it: its cause lies in the
  collocation in s of the moving cable (it goes with the intervals, not with the step), a
  known limit.

So the dynamic run's mesh (:func:`analysis.simulation.dynamic_setup`) gets, where the riser is
suspended, intervals of at most 1 / :data:`WAVE_INTERVALS` of the transverse wavelength
lambda = 2 pi / k at the scene's shortest time scale P (:func:`analysis.simulation.
shortest_time_scale`), from the static state:

    (m + m_a) omega^2 - k_s = T k^2 + EI k^4,    omega = 2 pi / P,

m_a the added mass, T the effective tension, EI the bending stiffness, k_s the seabed
stiffness where the static riser presses into the seabed (the seabed holds its normal motion
there: at 12 s, 43 N/m^2 of inertia beside 1e5, no wave).  Where no k > 0 solves it (a cable at
T <= 0, a span held by the seabed) nothing is cut.  The seabed counts in a 3-D run too, although
it holds only the vertical motion there, so that a scene's mesh is the same whether it runs
planar or in 3-D (``invariance.time.planar_vs_3d`` compares the two).  A string's k bounds
a rod's from above (bending lengthens the wave), so the rod's cut is no finer than the cable's.
"""
from __future__ import annotations

import math

import numpy as np

from solvers.collocation import cap_intervals

from .energy import added_mass

#: Intervals per transverse wavelength at the shortest time scale, at least: on the mooring leg
#: above 11 .. 17 per wavelength (25 m on the top chain) grew the oscillation, 22 .. 34 (12.5 m)
#: did not; 24 puts the whole top chain above the passing range's low end.
WAVE_INTERVALS = 24.0


def _bending(p: dict) -> np.ndarray | float:
    """EI (N m^2) at the points: the smaller principal one where the variant has two, 0 for a cable."""
    names = [n for n in ("EI_xi", "EI_eta") if n in p]
    if not names:
        return 0.0
    return np.minimum.reduce([np.asarray(p[n], dtype=float) for n in names]) if len(names) > 1 \
        else np.asarray(p[names[0]], dtype=float)


def transverse_wavelength(T, mass, EI, seabed, period: float) -> np.ndarray:
    """lambda (m) of the transverse wave of period ``period`` (s) at effective tensions T (N), masses
    per length ``mass`` (structure plus added, kg/m), bending stiffnesses EI (N m^2) and seabed
    stiffnesses ``seabed`` (N/m^2; 0 off the seabed), arrays of one shape (scalars broadcast):
    (m + m_a) omega^2 - k_s = T k^2 + EI k^4; inf where no k > 0 solves it."""
    T, mass, EI, seabed = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (T, mass, EI, seabed)))
    drive = mass * (2.0 * math.pi / period) ** 2 - seabed
    rod = EI > 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        k2 = np.where(rod, (-T + np.sqrt(T * T + 4.0 * EI * np.maximum(drive, 0.0))) / (2.0 * np.where(rod, EI, 1.0)),
                      np.where(T > 0.0, drive / np.where(T > 0.0, T, 1.0), 0.0))
    k2 = np.where(drive > 0.0, k2, 0.0)
    with np.errstate(divide="ignore"):
        return np.where(k2 > 0.0, 2.0 * math.pi / np.sqrt(np.maximum(k2, 0.0)), np.inf)


def wave_mesh(disc, w0: np.ndarray, period: float, intervals_per_wavelength: float = WAVE_INTERVALS) -> np.ndarray:
    """The mesh of ``disc`` (a :class:`~solvers.dynamics.StepDiscretization` on the capped mesh) with
    every interval longer than lambda / ``intervals_per_wavelength`` at any of its points cut into
    equal ones (its points kept), lambda from :func:`transverse_wavelength` at the static states
    w0 (N, P) at the points of ``disc`` and ``period`` (s), the seabed's stiffness where the static
    riser presses into it (see the module docstring).  Shape (m' + 1,)."""
    st = disc.module.STATE_INDEX
    p = disc.params_at(w0)
    seabed = 0.0
    if "k_seabed" in p:
        seabed = np.where(w0[st["y"]] < np.asarray(p["y_seabed"], dtype=float), p["k_seabed"], 0.0)
    mass = np.asarray(p["m"], dtype=float) + added_mass(p)
    wavelength = transverse_wavelength(w0[st["T"]], mass, _bending(p), seabed, period)
    longest = np.min(wavelength[disc.interval_points], axis=1) / float(intervals_per_wavelength)   # (m,)
    mesh = np.append(disc.interval_left, disc.interval_left[-1] + disc.h[-1])
    return cap_intervals(mesh, longest)
