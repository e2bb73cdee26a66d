r"""MoorDyn v2 (the ``moordyn`` package, MoorDyn-C's Python wrapper) as a peer of the project's dynamics.

One line from an anchor to a fairlead, the fairlead in prescribed harmonic surge: the
same line, described once (:class:`LineSpec`), is run by MoorDyn here
(:func:`run_moordyn` -> :class:`MoorDynRun`) and by the project's solvers from its
scene, so that benchmarks and tests can set the two side by side.  The line of the
project's catenary cases is :func:`catenary_case_spec`.  ``moordyn`` is the optional
extra ``peers`` (``pip install -e '.[peers]'``); nothing else of the project imports it.

What MoorDyn is given (its v2 input file, written to a temporary folder)
-------------------------------------------------------------------------
* **Line type**: diameter d, mass per length in air m, EA, internal damping BA, EI = 0,
  normal drag C_Dn on d, normal added mass C_an, tangential drag C_Dt on pi d,
  tangential added mass C_at.  MoorDyn computes the buoyancy itself from d, so it is
  given the mass in air and the diameter, not the submerged weight: its net weight per
  length is (m - rho_w pi d^2/4) g = w (:attr:`LineSpec.submerged_weight`), with
  rho_w and g set in its options to the scene's.  The scene's weight in air W_R is
  m g (``weight_per_length``), its buoyancy rho_w g pi D_o^2/4 (II.8): the same w
  when d = D_o.  MoorDyn has one diameter for buoyancy and drag: a scene whose
  hydrodynamic diameter differs from its outer diameter is refused.
* **Internal damping** BA [N s]: the axial damping force BA de/dt (e the strain), a
  material constant (a positive BA: MoorDyn's alternative, a negative BA as a
  fraction of critical damping per segment, would change the line with the segment
  count).
* **Seabed**: MoorDyn's contact force per length is kBot d (penetration) + cBot d
  (downward speed), so kBot = k / d and cBot = c / d for the scene's stiffness k
  [N/m^2] (force per length of line per metre of penetration) and a damping c
  [N s/m^2] defined the same way.  Friction is off (the scene's seabed is
  frictionless).
* **Axes**: MoorDyn's z is up from the sea surface; the scene's y is up from the
  seabed (seed II.2; the anchor on the seabed, so the sea surface is at y = h_w,
  the water depth).  MoorDyn (X, Y, Z) = (x, -z, y - h_w): right-handed both.
* **Points**: the anchor ``Fixed``, the fairlead ``Coupled`` (moved by the caller).

How it is run
-------------
1. ``moordyn.Create`` reads the file; ``moordyn.Init`` with the fairlead at rest finds
   the static state: first MoorDyn's catenary solve of the line, then its
   *stationary solver* (``ICgenDynamic 0``: a pseudo-time march in which the nodal
   velocities are zeroed at every step, the limit of dynamic relaxation with an
   infinite drag scale), for :data:`IC_PSEUDO_TIME` pseudo-seconds (``TmaxIC``;
   ``threshIC`` :data:`IC_THRESHOLD` is small enough that it does not stop it
   earlier).  Chosen over the legacy dynamic relaxation (``ICgenDynamic 1``, drag
   scaled by ``CdScaleIC``) because that one stops when the fairlead tension is
   steady over its checking windows, which on this stiff line (EA / w L = 560)
   happens while it still drifts: measured on the catenary line at 80 segments
   (``threshIC`` 1e-6), it stopped after 47 s with the tension 8.9e-4 above the
   project's, where the stationary solver ends 5.4e-5 below it, 7e-6 from where it is
   after 5000 pseudo-seconds (at 20 and 40 segments: 3e-7 and 4.5e-5).
2. The static fairlead tension is read with a zero step (``moordyn.Step`` with dt = 0
   returns the forces without stepping).
3. The fairlead is then stepped, one ``moordyn.Step`` of dt per MoorDyn time step
   (``dtM`` = dt, MoorDyn's default explicit 2nd-order Runge-Kutta): MoorDyn moves a
   coupled point linearly over a step from the given position with the given
   velocity, so it is given the prescribed position at the step's start and the
   secant velocity to the next one (the motion is then exact at every step's end).
   The wall time of this loop alone is measured.

The fairlead tension
--------------------
The magnitude of the force the line applies to the fairlead: the coupled point's
force returned by ``moordyn.Step`` (the top segment's tension, plus the weight, drag
and fluid inertia of the half segment lumped in the end node) minus the end node's
inertia, M a with M the point's mass matrix (``moordyn.GetPointM``: the half
segment's mass and added mass) and a the prescribed acceleration.  That is the
lumped model's value of the tension at s = L, the project's top ``T_N`` (an effective
tension: MoorDyn's buoyancy is a net weight, as in II.8).  MoorDyn's own
``GetLineFairTen`` is the top segment's tension, half a segment lower (an error of
first order in L/N): on the catenary line it is 1.9 %, 0.89 % and 0.47 % below the
project's top tension at 20, 40 and 80 segments, where the point force is -2.0e-4,
+2.9e-4 and -5.4e-5 off.

The explicit integrator's time step
-----------------------------------
The axial wave crosses a segment in t_a = sqrt((m + C_at rho_w A) / EA) L / N
(:func:`axial_transit_time`; 24 ms at 25 segments on the catenary line); MoorDyn's
explicit step must stay below it, and below what the seabed spring and the internal
damping allow: on the catenary line those bind first (:func:`explicit_dt_limits`:
the grounded nodes' heave on the contact spring, 6.9 ms, at 25 and 50 segments; the
overdamped highest axial mode, 2.0 ms, at 100).  :func:`stable_dt` is
:data:`DT_SAFETY` of the smallest limit.
"""
from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Iterator

import numpy as np

#: The file MoorDyn reads (its log and output files take its stem: ``line.log``, ``line.out``).
INPUT_NAME = "line.txt"
#: MoorDyn's stationary solver runs this many pseudo-seconds (``TmaxIC``), with its step
#: capped at IC_DT_FRACTION of the axial transit time of a segment (``dtM`` while it runs).
#: Measured on the catenary line (fairlead tension relative to the project's): +2.90e-4
#: at 40 segments where the same solver reaches +2.44e-4 after 3000 pseudo-seconds at a
#: quarter of the step (and the legacy relaxation +2.37e-4 after 1000 s), -5.41e-5 at 80
#: (-4.74e-5 after 5000 s): a residual of at most 5e-5, a fifth of the 2e-4 .. 3e-4 by
#: which 20 to 40 segments differ from the continuous line.  Wall time 0.4, 1.0, 2.6 s at
#: 20, 40, 80 segments (half the pseudo-time: 2x less, 8e-5 off at 40).
IC_PSEUDO_TIME = 2000.0
#: The stationary solver's step cap as a fraction of the axial transit time: with 1 it ends
#: as close to the equilibrium in IC_PSEUDO_TIME as with 0.5 (within 2e-5 at 40 and 80
#: segments) for half the wall time; 2 and 4 end farther (+3.5e-4 and -3.9e-4 at 40 after
#: 1000 s).  A pseudo-time march zeroes the velocities every step: no stability limit of
#: the dynamics applies to it.  The dynamics then run at the caller's dt (``SetDt``).
IC_DT_FRACTION = 1.0
#: ``threshIC``: the stationary solver stops when its residual falls below this fraction
#: of the first one or changes by less than it between checks; 1e-9 is below what it
#: reaches in IC_PSEUDO_TIME here, so that the pseudo-time, not the threshold, decides.
IC_THRESHOLD = 1e-9
#: ``dtIC``: pseudo-seconds between the stationary solver's convergence checks.
IC_CHECK_INTERVAL = 1.0
#: The explicit step as a fraction of the smallest stability limit (stable_dt): 0.8 keeps
#: a fifth below where MoorDyn was seen to stop (explicit_dt_limits); at 25 .. 100 segments
#: halving the step moved the tension amplitude by < 5e-5, so no more margin is needed
#: for accuracy.
DT_SAFETY = 0.8
#: Lines of MoorDyn's log quoted when it fails.
LOG_TAIL = 20


# =========================================================================== #
# the line                                                                    #
# =========================================================================== #
@dataclasses.dataclass(frozen=True)
class LineSpec:
    """One line from an anchor to a fairlead, its fairlead in prescribed harmonic surge (SI units).

    Positions are the scene's (seed II.2): y up, the seabed at y = 0, the sea surface
    at y = ``water_depth``.  The surge moves the fairlead along x by
    ``surge_amplitude * ramp(t) * sin(2 pi t / surge_period)`` (:meth:`surge`).

    Attributes
    ----------
    length : float
        Unstretched length L [m].
    mass_per_length : float
        Mass per length in air m [kg/m] (the scene's ``weight_per_length`` / g).
    diameter : float
        Volume-equivalent diameter d [m]: buoyancy rho_w g pi d^2/4, drag and added mass.
    EA : float
        Axial stiffness [N].
    C_Dn, C_Dt : float
        Normal drag coefficient (on d) and tangential drag coefficient (on pi d) [1].
    C_an, C_at : float
        Normal and tangential added-mass coefficients [1].
    internal_damping : float
        BA [N s]: the axial damping force per unit strain rate.
    water_depth, water_density, gravity : float
        h_w [m], rho_w [kg/m^3], g [m/s^2].
    seabed_stiffness : float
        k [N/m^2]: upward force per length of line per metre of penetration.
    seabed_damping : float
        c [N s/m^2]: upward force per length of line per m/s of downward speed.
    anchor, fairlead : tuple of 3 floats
        Anchor and (mean) fairlead positions (x, y, z) [m].
    surge_amplitude : float
        A [m].
    surge_period : float
        P [s].
    ramp_time : float
        T_r [s]: the amplitude grows smoothly from 0 to A over [0, T_r] (:func:`ramp`).
    ramp_shape : str
        ``"quintic"`` (:func:`ramp`: C2, no jump of the acceleration; the project's scene ramp,
        so that MoorDyn's fairlead moves exactly as a scene's ``[dynamics.top_motion]`` with
        ``ramp``) or ``"cosine"`` (:func:`cosine_ramp`, (1 - cos(pi t / T_r)) / 2: its
        acceleration jumps at 0 and T_r; a model that differs from the scene's).
    """

    length: float
    mass_per_length: float
    diameter: float
    EA: float
    C_Dn: float
    C_Dt: float
    C_an: float
    C_at: float
    internal_damping: float
    water_depth: float
    water_density: float
    gravity: float
    seabed_stiffness: float
    seabed_damping: float
    anchor: tuple[float, float, float]
    fairlead: tuple[float, float, float]
    surge_amplitude: float
    surge_period: float
    ramp_time: float
    ramp_shape: str = "quintic"

    def __post_init__(self) -> None:
        positive = ("length", "mass_per_length", "diameter", "EA", "water_depth", "water_density", "gravity",
                    "surge_period")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ValueError(f"LineSpec.{name}: expected a positive number, got {getattr(self, name)!r}")
        for name in ("C_Dn", "C_Dt", "C_an", "C_at", "internal_damping", "seabed_stiffness", "seabed_damping",
                     "surge_amplitude", "ramp_time"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"LineSpec.{name}: expected a number >= 0, got {getattr(self, name)!r}")
        if self.ramp_shape not in RAMPS:
            raise ValueError(f"LineSpec.ramp_shape: expected one of {tuple(RAMPS)}, got {self.ramp_shape!r}")
        for name in ("anchor", "fairlead"):
            point = getattr(self, name)
            if len(point) != 3:
                raise ValueError(f"LineSpec.{name}: expected (x, y, z), got {point!r}")
            if not 0.0 <= point[1] <= self.water_depth:
                raise ValueError(f"LineSpec.{name}: y = {point[1]!r} m is not between the seabed (0) and the "
                                 f"sea surface ({self.water_depth!r} m)")

    @property
    def area(self) -> float:
        """Displaced area pi d^2/4 [m^2]."""
        return math.pi * self.diameter ** 2 / 4.0

    @property
    def submerged_weight(self) -> float:
        """w = (m - rho_w pi d^2/4) g [N/m]: the net weight per length MoorDyn applies."""
        return (self.mass_per_length - self.water_density * self.area) * self.gravity

    @property
    def omega(self) -> float:
        """Surge circular frequency 2 pi / P [rad/s]."""
        return 2.0 * math.pi / self.surge_period

    def surge(self, t: np.ndarray) -> np.ndarray:
        """Prescribed surge displacement of the fairlead along x [m] at the times ``t`` (K,) [s]: (K,)."""
        t = np.asarray(t, dtype=float)
        return self.surge_amplitude * RAMPS[self.ramp_shape](t, self.ramp_time)[0] * np.sin(self.omega * t)

    def surge_acceleration(self, t: np.ndarray) -> np.ndarray:
        """Second time derivative of :meth:`surge` [m/s^2] at the times ``t`` (K,) [s]: (K,)."""
        t = np.asarray(t, dtype=float)
        r, dr, ddr = RAMPS[self.ramp_shape](t, self.ramp_time)
        w = self.omega
        s, c = np.sin(w * t), np.cos(w * t)
        return self.surge_amplitude * (ddr * s + 2.0 * dr * w * c - r * w * w * s)


def ramp(t: np.ndarray, ramp_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ramp-in factor rho(t) and its first two derivatives at the times ``t`` (K,) [s]: three (K,).

    rho = 10 u^3 - 15 u^4 + 6 u^5 with u = t / T_r on [0, T_r], 1 after (1 throughout for T_r = 0):
    rho, rho' and rho'' are continuous, so the prescribed acceleration has no jump.
    """
    t = np.asarray(t, dtype=float)
    if ramp_time <= 0.0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    u = np.clip(t / ramp_time, 0.0, 1.0)
    inside = (t < ramp_time).astype(float)
    r = u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)
    dr = inside * 30.0 * u * u * (1.0 - u) ** 2 / ramp_time
    ddr = inside * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / ramp_time ** 2
    return r, dr, ddr


def cosine_ramp(t: np.ndarray, ramp_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A cosine ramp and its first two derivatives at the times ``t`` (K,) [s] (not the scenes' ramp).

    rho = (1 - cos(pi t / T_r)) / 2 on [0, T_r], 1 after (1 throughout for T_r = 0): rho and
    rho' are continuous, rho'' jumps at 0 and T_r (the prescribed acceleration with it).
    """
    t = np.asarray(t, dtype=float)
    if ramp_time <= 0.0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    inside = ((t >= 0.0) & (t < ramp_time)).astype(float)
    a = math.pi / ramp_time
    u = np.clip(t, 0.0, ramp_time)
    r = np.where(t >= ramp_time, 1.0, 0.5 * (1.0 - np.cos(a * u)))
    return r, inside * 0.5 * a * np.sin(a * u), inside * 0.5 * a * a * np.cos(a * u)


#: The ramps a LineSpec can take, by ``ramp_shape``.
RAMPS = {"quintic": ramp, "cosine": cosine_ramp}


def axial_transit_time(spec: LineSpec, segments: int) -> float:
    """Time [s] the axial wave takes to cross one of ``segments`` segments: sqrt(m_a / EA) L / N.

    m_a = m + C_at rho_w pi d^2/4 is the axial inertia per length (MoorDyn's tangential
    added mass included).
    """
    axial_mass = spec.mass_per_length + spec.C_at * spec.water_density * spec.area
    return math.sqrt(axial_mass / spec.EA) * spec.length / segments


def _rk2_limit(damping: float, stiffness: float) -> float:
    """Largest step [s] for which 2nd-order Runge-Kutta keeps x'' + damping x' + stiffness x = 0 from growing.

    The roots lambda of lambda^2 + damping lambda + stiffness = 0 [1/s] must keep
    |1 + z + z^2/2| <= 1 for z = lambda dt (every two-stage 2nd-order Runge-Kutta scheme
    has this amplification).  An undamped root (damping 0) grows at any step: infinity
    is returned, the bound is then the caller's.
    """
    if damping <= 0.0:
        return math.inf
    roots = np.roots([1.0, damping, stiffness])
    limit = math.inf
    for lam in roots:
        r = np.linspace(0.0, 2.5, 25001)[1:] / abs(lam)        # the stable region lies within |z| <= 2
        z = lam * r
        grows = np.abs(1.0 + z + 0.5 * z * z) > 1.0 + 1e-12
        if grows.any():
            limit = min(limit, float(r[np.argmax(grows)]))
    return limit


def explicit_dt_limits(spec: LineSpec, segments: int) -> dict[str, float]:
    """The steps [s] beyond which MoorDyn's explicit 2nd-order Runge-Kutta grows, per mechanism.

    * ``axial_transit``: the axial wave's transit time of a segment (:func:`axial_transit_time`);
    * ``axial_mode``: the highest axial mode of the lumped line, a node of mass m_a l between
      springs EA/l and dampers BA/l swinging against its neighbours
      (x'' + 4 BA/(m_a l^2) x' + 4 EA/(m_a l^2) x = 0, l = L/N): internal damping that
      overdamps it (BA > l sqrt(EA m_a)) makes a fast real root;
    * ``seabed``: a grounded node heaving on the contact spring,
      x'' + c/m_v x' + k/m_v x = 0 with m_v = m + C_an rho_w pi d^2/4: binding only while a
      node touches the seabed.

    Measured on the catenary line (40 s of 5 m surge at 10 s): at 25 segments dt = 5.9 ms
    ran and 7.1 ms stopped on a NaN when the first node touched down (seabed limit 6.9 ms);
    at 50: 5.9 ms ran, 7.1 ms stopped (seabed, 6.9 ms); at 100: 1.79 ms ran, 2.38 ms stopped
    (axial mode, 1.97 ms; transit time 6.0 ms).
    """
    l = spec.length / segments
    axial_mass = spec.mass_per_length + spec.C_at * spec.water_density * spec.area
    heave_mass = spec.mass_per_length + spec.C_an * spec.water_density * spec.area
    limits = {
        "axial_transit": axial_transit_time(spec, segments),
        "axial_mode": _rk2_limit(4.0 * spec.internal_damping / (axial_mass * l * l), 4.0 * spec.EA / (axial_mass * l * l)),
    }
    if spec.seabed_stiffness > 0.0:
        limits["seabed"] = _rk2_limit(spec.seabed_damping / heave_mass, spec.seabed_stiffness / heave_mass)
    return limits


def stable_dt(spec: LineSpec, segments: int, output_interval: float | None = None,
              safety: float = DT_SAFETY) -> float:
    """MoorDyn's explicit step for ``segments`` segments [s]: ``safety`` x the smallest of :func:`explicit_dt_limits`.

    With ``output_interval`` [s], the largest step below that which divides it a whole
    number of times (what :func:`run_moordyn` needs).
    """
    dt = safety * min(explicit_dt_limits(spec, segments).values())
    if output_interval is not None:
        dt = output_interval / math.ceil(output_interval / dt * (1.0 - 1e-12))
    return dt


# =========================================================================== #
# the run                                                                     #
# =========================================================================== #
class MoorDynError(RuntimeError):
    """MoorDyn failed (its input, its initial state or a step); the message quotes its log."""


@dataclasses.dataclass(frozen=True)
class MoorDynRun:
    """What :func:`run_moordyn` measured.

    Attributes
    ----------
    spec : LineSpec
        The line and its motion.
    segments : int
        N, MoorDyn's segment count.
    dt : float
        MoorDyn's time step [s] (one coupling step each).
    times : ndarray, shape (K,)
        Output times [s], 0 (the static state) to the duration, every output interval.
    surge : ndarray, shape (K,)
        Prescribed fairlead surge at those times [m].
    tension : ndarray, shape (K,)
        Fairlead tension magnitude [N] (module docstring: the force of the line on the
        fairlead, the end node's inertia taken out).
    static_tension : float
        Fairlead tension of MoorDyn's static state [N] (= ``tension[0]``).
    init_wall_time : float
        Wall time of ``moordyn.Create`` and ``moordyn.Init`` (the static state) [s].
    wall_time : float
        Wall time of the stepping loop [s]: MoorDyn's steps and the Python calls around them.
    wall_time_per_second : float
        ``wall_time`` per simulated second [s/s].
    """

    spec: LineSpec
    segments: int
    dt: float
    times: np.ndarray
    surge: np.ndarray
    tension: np.ndarray
    static_tension: float
    init_wall_time: float
    wall_time: float
    wall_time_per_second: float

    def last_periods(self, periods: int) -> tuple[np.ndarray, np.ndarray]:
        """Times (J,) [s] and tensions (J,) [N] of the last ``periods`` whole surge periods, ends included."""
        span = periods * self.spec.surge_period
        start = self.times[-1] - span
        if start < self.spec.ramp_time - 1e-9 * span:
            raise ValueError(f"the run has no {periods} whole periods after the ramp (duration {self.times[-1]} s, "
                             f"ramp {self.spec.ramp_time} s, period {self.spec.surge_period} s)")
        keep = self.times >= start - 1e-9 * span
        return self.times[keep], self.tension[keep]

    def tension_amplitude(self, periods: int = 2) -> float:
        """Half the peak-to-peak fairlead tension over the last ``periods`` surge periods [N]."""
        _, tension = self.last_periods(periods)
        return 0.5 * float(tension.max() - tension.min())

    def period_mismatch(self) -> float:
        """max |T(t) - T(t - P)| over the last period, over the tension amplitude there [1].

        Zero for a tension periodic with the surge period P; the output interval must
        divide P (else :class:`ValueError`).
        """
        shift = self.spec.surge_period / (self.times[1] - self.times[0])
        if abs(shift - round(shift)) > 1e-6:
            raise ValueError(f"the output interval {self.times[1] - self.times[0]} s does not divide the period "
                             f"{self.spec.surge_period} s")
        _, tension = self.last_periods(2)
        n = int(round(shift))
        return float(np.max(np.abs(tension[n:] - tension[:-n]))) / self.tension_amplitude(1)


def moordyn_input(spec: LineSpec, segments: int) -> str:
    """The MoorDyn v2 input file of ``spec`` with ``segments`` segments (text).

    Its time step ``dtM`` is the stationary solver's (IC_DT_FRACTION of the axial transit
    time); :func:`run_moordyn` sets the dynamics' own after the initial state.
    """
    h = spec.water_depth
    dt = IC_DT_FRACTION * axial_transit_time(spec, segments)

    def md(point: tuple[float, float, float]) -> str:   # scene (x, y, z) -> MoorDyn (x, -z, y - h_w)
        x, y, z = (float(c) for c in point)
        return f"{x!r} {(-z if z else 0.0)!r} {y - h!r}"

    d = spec.diameter
    return f"""--------------------- MoorDyn Input File ------------------------------------
Riser Workbench: one line, anchor to a coupled fairlead (verification.bench.moordyn_peer)
---------------------- LINE TYPES ----------------------------------------------------------------------
TypeName  Diam  Mass/m  EA  BA/-zeta  EI  Cd  Ca  CdAx  CaAx
(name)  (m)  (kg/m)  (N)  (N-s/-)  (N-m^2)  (-)  (-)  (-)  (-)
line  {d!r}  {spec.mass_per_length!r}  {spec.EA!r}  {spec.internal_damping!r}  0.0  {spec.C_Dn!r}  {spec.C_an!r}  {spec.C_Dt!r}  {spec.C_at!r}
---------------------- POINTS ---------------------------------------
ID  Attachment  X  Y  Z  Mass  Volume  CdA  Ca
(#)  (word/ID)  (m)  (m)  (m)  (kg)  (m^3)  (m^2)  (-)
1  Fixed  {md(spec.anchor)}  0.0  0.0  0.0  0.0
2  Coupled  {md(spec.fairlead)}  0.0  0.0  0.0  0.0
---------------------- LINES ----------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)  (name)  (ID)  (ID)  (m)  (-)  (-)
1  line  1  2  {spec.length!r}  {int(segments)}  -
---------------------- OPTIONS -----------------------------------------
1  writeLog  - the log file, in the temporary folder
{dt!r}  dtM  - time step of the initial state's solver (s)
{spec.gravity!r}  g  - gravity (m/s^2)
{spec.water_density!r}  rho  - water density (kg/m^3)
{h!r}  WtrDpth  - water depth (m)
{spec.seabed_stiffness / d!r}  kBot  - seabed stiffness k/d (Pa/m)
{spec.seabed_damping / d!r}  cBot  - seabed damping c/d (Pa-s/m)
0.0  FrictionCoefficient  - frictionless seabed
0  ICgenDynamic  - the stationary solver
{IC_PSEUDO_TIME!r}  TmaxIC  - its pseudo-time (s)
{IC_THRESHOLD!r}  threshIC  - its threshold
{IC_CHECK_INTERVAL!r}  dtIC  - its checking interval (s)
1  disableOutput  - no output files, no time on the console
1  disableOutTime  - no time on the console
--------------------- END ------------------------------------------------
"""


@contextlib.contextmanager
def _console_to(path: Path) -> Iterator[None]:
    """Send this process's stdout and stderr (file descriptors 1 and 2) to ``path`` while inside.

    MoorDyn's C++ code writes its banner and messages to the process's console, which
    Python's ``sys.stdout`` does not see.
    """
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(path, "ab") as sink:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                os.dup2(saved[0], 1)
                os.dup2(saved[1], 2)
    finally:
        for fd in saved:
            os.close(fd)


def _tail(folder: Path) -> str:
    """The last lines of MoorDyn's log and console in ``folder``, for an error message."""
    lines: list[str] = []
    for name in (Path(INPUT_NAME).stem + ".log", "console.txt"):
        path = folder / name
        if path.exists():
            lines += path.read_text(encoding="utf-8", errors="replace").splitlines()
    return "\n".join(line.rstrip() for line in lines[-LOG_TAIL:] if line.strip())


def run_moordyn(spec: LineSpec, segments: int, dt: float, duration: float, output_interval: float) -> MoorDynRun:
    """Run MoorDyn on ``spec`` and return the fairlead tension history.

    Parameters
    ----------
    spec : LineSpec
        The line and its fairlead motion.
    segments : int
        MoorDyn's segment count N.
    dt : float
        MoorDyn's time step [s] (``dtM``, one coupling step each); :func:`stable_dt` gives one.
    duration : float
        Simulated time [s].
    output_interval : float
        Time between recorded tensions [s]: a whole number of steps.

    Returns
    -------
    MoorDynRun
        times (K,) with K = duration / output_interval + 1, tension (K,) [N], the static
        tension, the wall times.

    Raises
    ------
    ModuleNotFoundError
        ``moordyn`` is not installed (the extra ``peers``).
    MoorDynError
        MoorDyn refused the input or failed to step (e.g. dt too large: it stops on a NaN).
    """
    if segments < 1:
        raise ValueError(f"segments: expected a positive count, got {segments!r}")
    if not (dt > 0.0 and duration > 0.0 and output_interval > 0.0):
        raise ValueError(f"dt, duration and output_interval must be positive, got {dt!r}, {duration!r}, "
                         f"{output_interval!r}")
    every = output_interval / dt
    if abs(every - round(every)) > 1e-6 * every:
        raise ValueError(f"output_interval {output_interval!r} s is not a whole number of steps dt = {dt!r} s")
    every = int(round(every))
    outputs = int(math.floor(duration / output_interval + 1e-9))
    steps = outputs * every
    step_times = np.arange(steps + 1) * dt                  # (steps + 1,): each step's start, then the end
    x0, y0, z0 = (float(c) for c in spec.fairlead)
    surge = spec.surge(step_times)
    x_md = (x0 + surge).tolist()
    v_md = (np.diff(surge) / dt).tolist()                   # the secant velocity of each step
    Y, Z = (-z0 if z0 else 0.0), y0 - spec.water_depth
    times = np.arange(outputs + 1) * output_interval        # (K,), the same for every dt
    acceleration = spec.surge_acceleration(times)
    tension = np.empty(outputs + 1)

    import moordyn

    with tempfile.TemporaryDirectory(prefix="riser-moordyn-") as tmp:
        folder = Path(tmp)
        path = folder / INPUT_NAME
        path.write_text(moordyn_input(spec, segments), encoding="utf-8")
        try:
            with _console_to(folder / "console.txt"):
                t0 = time.perf_counter()
                system = moordyn.Create(str(path))
        except RuntimeError as exc:
            raise MoorDynError(f"MoorDyn could not read its input ({exc}):\n{_tail(folder)}") from None
        try:
            with _console_to(folder / "console.txt"):
                moordyn.SetVerbosity(system, moordyn.LEVEL_ERR)
                fairlead = moordyn.GetPoint(system, 2)
                err = moordyn.Init(system, [x0, Y, Z], [0.0, 0.0, 0.0])
                init_wall = time.perf_counter() - t0
                if err != moordyn.ERRCODE_SUCCESS:
                    raise MoorDynError(f"MoorDyn's initial state failed (error {err}):\n{_tail(folder)}")
                moordyn.SetDt(system, dt)

                def failed(at: float, why: str) -> MoorDynError:
                    return MoorDynError(f"MoorDyn failed at t = {at:.6g} s with N = {segments}, dt = {dt:g} s (the "
                                        f"axial transit time of a segment is {axial_transit_time(spec, segments):.3g} "
                                        f"s, explicit_dt_limits gives the others): {why}\n{_tail(folder)}")

                def line_force(force, a: float) -> float:
                    """|F - M a|: the point's force less the end node's inertia (module docstring)."""
                    force = np.asarray(force, dtype=float)
                    if not np.all(np.isfinite(force)) or np.max(np.abs(force)) > 1e100:
                        raise failed(i * dt + dt, f"the fairlead force is {force.tolist()}")
                    mass = np.asarray(moordyn.GetPointM(fairlead), dtype=float)
                    return float(np.linalg.norm(force - mass[:, 0] * a))

                i = -1
                tension[0] = line_force(moordyn.Step(system, [x0, Y, Z], [0.0, 0.0, 0.0], 0.0, 0.0), 0.0)
                step = moordyn.Step
                t1 = time.perf_counter()
                try:
                    for k in range(outputs):
                        for i in range(k * every, (k + 1) * every):
                            force = step(system, [x_md[i], Y, Z], [v_md[i], 0.0, 0.0], i * dt, dt)
                        tension[k + 1] = line_force(force, acceleration[k + 1])
                except RuntimeError as exc:      # moordyn's own: a NaN stops MoorDyn
                    if isinstance(exc, MoorDynError):
                        raise
                    raise failed(i * dt, str(exc)) from None
                wall = time.perf_counter() - t1
        finally:
            with _console_to(folder / "console.txt"):
                moordyn.Close(system)
    return MoorDynRun(spec=spec, segments=int(segments), dt=float(dt), times=times, surge=spec.surge(times),
                      tension=tension, static_tension=float(tension[0]), init_wall_time=init_wall,
                      wall_time=wall, wall_time_per_second=wall / (steps * dt))


# =========================================================================== #
# the line of the catenary cases                                              #
# =========================================================================== #
#: Drag and added mass of the catenary line in the dynamic comparison (its statics has
#: C_Dn = 0: still water, no drag).  The line is a smooth cylinder of d = 0.1 m (a rope, not
#: a chain, whose drag would be on its nominal bar diameter).  C_Dn = 1.2 on d: a circular
#: cylinder at subcritical Reynolds number, the usual value for wire and fibre rope; here
#: Re = U d / nu <= 2.6e5 (the fairlead's A omega = 3.1 m/s, nu = 1.2e-6 m^2/s) and less
#: down the line.  C_Dt = 0.008 on pi d: skin friction along a smooth rope, the value of the
#: cable in MoorDyn's documentation.  C_an = 1 (potential flow about a circular cylinder:
#: the scene format's default C_a) and C_at = 0 (the scene has no tangential added mass).
CATENARY_C_DN, CATENARY_C_DT, CATENARY_C_AT = 1.2, 0.008, 0.0
#: Internal damping as a time constant tau = BA / EA [s]: the axial damping force BA de/dt
#: with BA = EA tau.  0.01 s damps the segments' own axial modes at 25 .. 100 segments by
#: 0.42 .. 1.7 of critical (MoorDyn's per-segment ratio BA / (l sqrt(EA m)) = tau / t_a with
#: t_a the transit time; its documented examples use about 1), the line's lowest axial mode
#: (pi/L sqrt(EA/m) = 5.3 rad/s with both ends held) by omega tau / 2 = 2.6 %, and at the
#: 10 s surge it adds omega tau = 0.6 % to the elastic axial force: the project's dynamic
#: scene of this line carries the same BA.
CATENARY_DAMPING_TIME = 0.01


def catenary_scene_text() -> str:
    """The project's scene of the catenary line with the drag of the dynamic comparison (TOML text)."""
    from ..builders import user_path as up

    return up.catenary_line_text(C_Dn=CATENARY_C_DN, C_Dt=CATENARY_C_DT)


def spec_from_scene(scene, internal_damping: float, seabed_damping: float, surge_amplitude: float,
                    period: float, ramp_time: float, C_at: float = 0.0) -> LineSpec:
    """The :class:`LineSpec` of a one-segment cable scene (an :class:`analysis.Scene`) and the given motion.

    Length, EA, mass per length, diameter, C_Dn, C_Dt, C_a (as C_an), water, gravity,
    seabed stiffness and the end positions are the scene's; a scene with more than one
    segment, tapers, bending stiffness, a current, a seabed damping of its own or
    differing outer and hydrodynamic diameters is refused (ValueError).
    """
    if len(scene.segments) != 1:
        raise ValueError(f"one segment expected, the scene has {len(scene.segments)}")
    seg, env = scene.segments[0], scene.environment
    values = {}
    for name in ("EA", "mass_per_length", "outer_diameter", "hydrodynamic_diameter", "EI_xi", "EI_eta"):
        taper = getattr(seg, name)
        if taper.start != taper.end:
            raise ValueError(f"segments[0].{name} is a taper ({taper.start} .. {taper.end}): MoorDyn's line is uniform")
        values[name] = taper.start
    if values["EI_xi"] or values["EI_eta"]:
        raise ValueError("the scene's line has bending stiffness: the peer is a cable (EI = 0)")
    if values["hydrodynamic_diameter"] != values["outer_diameter"]:
        raise ValueError(f"hydrodynamic diameter {values['hydrodynamic_diameter']} m differs from the outer "
                         f"diameter {values['outer_diameter']} m: MoorDyn has one diameter")
    if env.medium != "water" or env.current is not None or env.bottom_height_above_seabed != 0.0:
        raise ValueError("the peer's line is anchored on the seabed in still water")
    if seg.inner_diameter or scene.contents.density:
        raise ValueError("the peer's line has no contents")
    return LineSpec(
        length=seg.s1 - seg.s0, mass_per_length=values["mass_per_length"], diameter=values["outer_diameter"],
        EA=values["EA"], C_Dn=seg.C_Dn, C_Dt=seg.C_Dt, C_an=seg.C_a, C_at=C_at, internal_damping=internal_damping,
        water_depth=env.water_depth, water_density=env.water_density, gravity=env.gravity,
        seabed_stiffness=env.seabed_stiffness or 0.0, seabed_damping=seabed_damping,
        anchor=tuple(float(c) for c in scene.bottom.position), fairlead=tuple(float(c) for c in scene.top.position),
        surge_amplitude=surge_amplitude, surge_period=period, ramp_time=ramp_time)


def critical_seabed_damping(spec: LineSpec) -> float:
    """c = 2 sqrt(k (m + C_an rho_w pi d^2/4)) [N s/m^2]: critical damping of a grounded line's heave on the seabed.

    The contact spring of the catenary line rings at sqrt(k / m) ~ 290 rad/s (0.02 s), far
    above anything of the comparison; damped critically it neither rings nor asks the
    explicit step to resolve it.
    """
    heave_mass = spec.mass_per_length + spec.C_an * spec.water_density * spec.area
    return 2.0 * math.sqrt(spec.seabed_stiffness * heave_mass)


def catenary_case_spec(surge_amplitude: float = 5.0, period: float = 10.0) -> LineSpec:
    """The line of the project's catenary cases (:func:`catenary_scene_text`) in harmonic surge.

    Everything of the line and its water is read from the project's scene; the drag is
    :data:`CATENARY_C_DN`, :data:`CATENARY_C_DT` (the scene's, set for the dynamic
    comparison), the internal damping BA = EA :data:`CATENARY_DAMPING_TIME`, the seabed
    damping critical (:func:`critical_seabed_damping`); the ramp lasts two periods.
    """
    import analysis

    scene = analysis.parse_scene(catenary_scene_text())
    spec = spec_from_scene(scene, internal_damping=0.0, seabed_damping=0.0, surge_amplitude=surge_amplitude,
                           period=period, ramp_time=2.0 * period, C_at=CATENARY_C_AT)
    return dataclasses.replace(spec, internal_damping=spec.EA * CATENARY_DAMPING_TIME,
                               seabed_damping=critical_seabed_damping(spec))


# =========================================================================== #
# the demonstration                                                           #
# =========================================================================== #
#: The demonstration's segment counts, simulated time (the two-period ramp, then four
#: periods) [s] and output interval [s] (a divisor of the period).
DEMO_SEGMENTS = (25, 50, 100)
DEMO_DURATION, DEMO_OUTPUT_INTERVAL = 60.0, 0.05


def main(argv: list[str] | None = None) -> int:
    """``python -m verification.bench.moordyn_peer [N ...]``: the catenary line in 5 m surge at 10 s, per N.

    Prints, per segment count: the step used and its stability limits, MoorDyn's static
    fairlead tension against the project's, the tension amplitude over the last two
    periods, the period mismatch and the wall times.  Asserts nothing about time.
    """
    import analysis

    segments = [int(a) for a in (sys.argv[1:] if argv is None else argv)] or list(DEMO_SEGMENTS)
    spec = catenary_case_spec()
    project = analysis.solve_scene(analysis.parse_scene(catenary_scene_text()))
    top = project.summary["ends"]["top"]["T_N"]
    print(f"catenary line: L = {spec.length:g} m, w = {spec.submerged_weight:.6g} N/m, EA = {spec.EA:.3g} N, "
          f"C_Dn = {spec.C_Dn:g}, C_Dt = {spec.C_Dt:g}, BA = {spec.internal_damping:.3g} N s; surge "
          f"{spec.surge_amplitude:g} m at {spec.surge_period:g} s after a {spec.ramp_time:g} s ramp, "
          f"{DEMO_DURATION:g} s simulated")
    print(f"project's static top tension: {top:.1f} N")
    print(f"{'N':>4} {'dt [ms]':>8} {'limits axial/mode/seabed [ms]':>30} {'static T [N]':>13} {'vs project':>10} "
          f"{'amplitude [N]':>13} {'mismatch':>9} {'init [s]':>8} {'wall/sim s':>10}")
    for n in segments:
        dt = stable_dt(spec, n, DEMO_OUTPUT_INTERVAL)
        limits = explicit_dt_limits(spec, n)
        run = run_moordyn(spec, n, dt, DEMO_DURATION, DEMO_OUTPUT_INTERVAL)
        limit_text = "/".join(f"{1e3 * limits.get(k, math.inf):.2f}" for k in ("axial_transit", "axial_mode", "seabed"))
        print(f"{n:4d} {1e3 * dt:8.3f} {limit_text:>30} {run.static_tension:13.1f} "
              f"{(run.static_tension - top) / top:+10.2e} {run.tension_amplitude(2):13.1f} "
              f"{run.period_mismatch():9.1e} {run.init_wall_time:8.2f} {run.wall_time_per_second:10.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
