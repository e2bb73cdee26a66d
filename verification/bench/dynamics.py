r"""Work-precision of the time-domain solver against MoorDyn on the catenary line (run: ``riser bench dynamics``).

What is benchmarked
-------------------
The 1800 m line of the catenary cases (:func:`verification.bench.moordyn_peer.catenary_scene_text`:
EA = 1e9 N, w = 1079 N/m in air, 1000 m of water above the anchor, a linear-elastic seabed,
C_Dn = 1.2, C_Dt = 0.008, C_a = 1) with its fairlead in prescribed surge,
``5 m sin(2 pi t / 10 s)`` ramped in over one period by the scene's ramp 10 u^3 - 15 u^4 + 6 u^5 (u = t / T_r),
then :data:`PERIODS_AFTER_RAMP` periods: :data:`DURATION` = 40 s simulated.  One period of ramp
(the peer's own demonstration takes two) because the project's runs at tight tolerances cost
minutes per period (measured below); three periods after it because the window of the error
(the last two) then starts one period after the ramp, when the ramp's transient has
been damped by the drag for a period.

* the project: ``analysis.simulate_scene`` (what ``riser simulate`` runs: the dynamic cable
  variant on the statics' mesh with its intervals capped at :data:`MAX_INTERVAL` = 30 m by the
  scene's ``[dynamics] max_interval`` (why: "The finding" below), generalised-alpha with the
  scene's default rho_inf = 0.5) at
  tol :data:`TOLERANCES`, at the default collocation order 4 and at 6 (:data:`ORDERS`); its
  wall time per simulated second is that of the time loop (``result.wall_time``, the
  recorder's work included; the statics, solved once, excluded);
* MoorDyn v2 (:mod:`verification.bench.moordyn_peer`) at :data:`MOORDYN_SEGMENTS` segments, each
  at fractions (:data:`MOORDYN_DT_FRACTIONS`) of the peer's explicit step
  :func:`~verification.bench.moordyn_peer.stable_dt`; its wall time per simulated second is that
  of its stepping loop (the Python calls to ``moordyn.Step`` included, its static state
  excluded).

Both write the fairlead tension every :data:`OUTPUT_INTERVAL` at the same times: MoorDyn at its
step ends, the project by its dense output (cubic Hermite between steps, part of its error).

The same physics
----------------
The project's cable has no axial strain-rate damping and its seabed no damping; MoorDyn's
explicit Runge-Kutta needs some of each to stay stable (a run with BA = 0 stopped on a NaN at
t = 0.51 s, 100 segments).  MoorDyn is therefore given:

* **internal damping as a per-segment damping ratio** zeta = :data:`SEGMENT_DAMPING_RATIO`
  (what MoorDyn's negative ``BA/-zeta`` input stands for): BA = zeta l sqrt(EA m_a) with
  l = L / N, so that it damps the segments' own axial mode and vanishes as N grows -- MoorDyn
  then converges to the undamped line of the project (a constant BA would converge to another
  line).  Its effect is measured in every run: :func:`run_benchmark` also runs 100 segments with
  the peer's BA = EA x 0.01 s (``physics_checks``);
* **seabed damping**: the peer's critical damping of the contact spring (it rings at 290 rad/s);
  its effect is measured at 100 segments with a hundredth of it (``physics_checks``).  The
  line's tension then carries a high-frequency ripple from the touchdown that the project's
  undamped contact has too (``full_signal`` differences in the table).

The finding: the statics' mesh, not the physics
-----------------------------------------------
MoorDyn's difference from the project at order 4 on the statics' mesh (tol 1e-4) stayed at 2.6e-2,
2.2e-2, 2.1e-2, 2.1e-2 at 25, 50, 100, 200 segments, its mean 6.5 kN (1.4e-2) above, its 2nd
harmonic 1.20x and its 4th 0.72x the project's (at 100 segments).  The candidates in the models are
not it: the static tensions agree to 5e-5; the project with MoorDyn's critical seabed damping moves
8.8e-5 (on the 30 m mesh below); in MoorDyn v2.7's source (Line.cpp, Point.cpp, MoorDyn2.cpp) drag,
added mass and buoyancy are per unstretched length on d (the tangential drag on pi d, C_at = 0
given), as the project's, a coupled point moves linearly over a step (the peer's secant velocity
makes it exact at the step ends) and its force is returned without the end node's inertia (the peer
takes M a off once); the peer's ramp is the scene's (a cosine ramp instead: 4.50e-4 against 4.41e-4
at 100 segments below, the window starting a period after the ramp).  Without drag in both the line
rings undamped and the project's run stops at t = 24.3 s (Newton at the smallest step); over 0 ..
20 s the two part as the ringing grows (RMS difference 5 kN over the first 5 s, 340 kN over 15 ..
20 s, 100 segments): that comparison says nothing.  What differs is the project's spatial
resolution: the statics' mesh of this line (50 intervals) is dense over the 25 m on the seabed but
360 m long on the suspended span, a third of the transverse wavelength at the 10 s surge, where the
dynamics carries waves the static shape has not.  On it the project's own refinements move by as
much as MoorDyn's difference, with the same signature: order 6 against order 4 2.1e-2, mean +5.9
kN, 2nd harmonic 1.21x; and its fairlead drifts from the prescribed surge (the top's position
follows from its prescribed velocity through the shape) by -0.30 m at 40 s (-0.39 m at tol 1e-3; x
6.65 kN/m, the static stiffness, -2 kN of the mean).  With the intervals capped (``[dynamics]
max_interval``, :func:`analysis.simulation.dynamic_mesh`):

* order 6 on the statics' mesh against order 6 at 60 m: 5.1e-3;
* order 6 at 60 m against 30 m: 5.5e-4;
* at 30 m, orders 4 and 8 against 6: 3.5e-4 and 3.0e-4 (all at tol 1e-4); order 6 at tol 1e-4
  against 1e-5: 4.4e-4 (steps over the 40 s at tol 1e-4: 1747 at order 4, against 5388 on the
  statics' mesh)

(the fairlead's drift at 40 s: -8.8 mm at tol 1e-4, -0.1 mm at 1e-5) and MoorDyn (dt 0.5 x
stable, BA per segment) against the project at order 6, 30 m, tol 1e-5 converges:

========  ========  ==============  ==========================
segments  periodic  mean [N]        2nd / 4th harmonic (ratio)
========  ========  ==============  ==========================
25        1.86e-2   -1071           0.743 / 1.48
50        3.92e-3   -131            1.002 / 0.790
100       4.41e-4   0               0.999 / 1.014
200       2.68e-4   -10             0.998 / 0.988
========  ========  ==============  ==========================

observed orders 2.2, 3.2, then 0.7 at 200, where the difference is within the reference's own
resolution (4.4e-4 from tol 1e-4 to 1e-5, 3.0e-4 from order 6 to 8 at tol 1e-5). Against the
project at order 8, 30 m, tol 1e-5 (7280 steps, against 13414 at order 6): 1.86e-2, 3.74e-3,
6.0e-4, 1.08e-4 (orders 2.3, 2.6, 2.5; the means 1061, 120, 11, 0 N apart): MoorDyn converges to
the project's line. Against order 4, 30 m, tol 1e-4: 1.85e-2, 3.95e-3, 6.3e-4, 6.9e-4. Against the
reference the case runs (order 6, 30 m, tol 3e-6: 46540 steps; it moves 4.1e-4 from tol 1e-5, order
8 at tol 1e-5 is 3.8e-4 from it): 1.85e-2, 3.81e-3, 5.4e-4, 3.5e-4 (at a quarter of the stable
step, 100 and 200 segments: 6.4e-4, 3.4e-4); order 4 on the statics' mesh at tol 1e-4 is 2.1e-2
from it, order 4 at 30 m 8.2e-4. At 100 segments half the step moves MoorDyn by 1.5e-4, the peer's
BA = EA x 0.01 s in place of the per-segment BA by 2.7e-3 (now resolved), and a model error stands
out: MoorDyn at 100 with C_an 10 % low is 2.9e-3 off, with C_Dt = 0 4.4e-3, with C_Dn 10 % high
4.5e-2.
The speed on the 30 m mesh, one run each on the shared machine under load (noisy): order 4 at
tol 1e-3, 1e-4, 1e-5 is 4.6e-3, 8.2e-4, 8.3e-4 from the case's reference (the last two at order
4's spatial floor there) at 0.91, 0.53, 1.9 s of wall time per simulated second (2047, 1747,
12693 steps); MoorDyn at 100 segments 5.4e-4 at 0.031 s: order 4 does not reach MoorDyn's
100-segment error at 30 m (the speed ratio's rule then gives 0), and at tol 1e-4 it is 17x
slower for 1.5x its error.
Commands (each project run 0.5 .. 4 min here, MoorDyn's 3 .. 90 s; the timings are noisy)::

    from verification.bench import dynamics as bd
    ref = bd.make_reference(bd.run_project(1e-5, 6), bd.run_project(1e-4, 6))  # 30 m mesh
    ref.time_refinement                                  # 4.4e-4
    [ref.error(bd.run_peer(n, 0.5)) for n in (25, 50, 100, 200)]
    ref.error(bd.run_project(1e-4, 4, max_interval=None))   # the statics' mesh: 2.1e-2
    ref.error(bd.run_project(1e-4, 8))                   # 6.3e-4 (and order 4: 5.5e-4)
    ref8 = bd.make_reference(bd.run_project(1e-5, 8), bd.run_project(1e-5, 6))
    ref8.time_refinement                                 # here order 6 against 8: 3.0e-4
    [ref8.error(bd.run_peer(n, 0.5)) for n in (25, 50, 100, 200)]
    ref3 = bd.make_reference(bd.run_project(3e-6, 6), bd.run_project(1e-5, 6))   # ~5 min
    [ref3.error(bd.run_peer(n, f)) for n in (25, 50, 100, 200) for f in (0.5, 0.25)]
    [(ref3.error(r), r["wall_time_per_second"]) for r in (bd.run_project(t, 4) for t in (1e-3, 1e-4, 1e-5))]

The error metric
----------------
Each run's fairlead tension over the last :data:`WINDOW_PERIODS` periods is fitted by least
squares with a Fourier series of the surge period, a constant and :data:`HARMONICS` harmonics
(:func:`periodic_part`); the error (:func:`periodic_error`) is the RMS over one period of the
difference of the run's and the reference's fits, over the reference's dynamic amplitude
(half its fit's peak-to-peak).  Why this and not the raw difference: the tension of a line on
an undamped stiff seabed carries a ripple at ~3.5 Hz (35 harmonics of the surge) set off at
every lift-off from the seabed, which grows from t ~ 15 s on, which tighter time tolerances
resolve more of (measured on the project's runs: larger at tol 1e-5 than 1e-4) and which MoorDyn
damps with its seabed damping -- it is not a converged quantity of either model.  The
response at the surge frequency and its first harmonics is what both models converge to and
what a mooring design reads.  The fit needs no interpolation (it is evaluated on each run's own
output times); the RMS of the raw difference on the common output times (:func:`full_signal_difference`,
the reference resampled by a cubic spline, :func:`resample`) is printed beside it, with the
spline's own error (:func:`resampling_error`), so the ripple is visible.

The reference
-------------
The project's solver refined in t and in s: tol :data:`REFERENCE_TOL` at collocation order
:data:`REFERENCE_ORDER` on the same mesh (intervals at most :data:`MAX_INTERVAL`). Its convergence
by its own refinement is measured (``reference``): the periodic difference of the check run (tol
:data:`CHECK_TOL`, the same order) bounds the reference's time error (it is the coarser run's,
larger); at CHECK_TOL, order :data:`SPACE_CHECK_ORDER` against the reference's order bounds its
spatial error the same way, and order 4 against it is the spatial error of the default order.
Errors near those are not resolved; errors well above them are.

The speed ratio
---------------
At the error MoorDyn reaches with :data:`TARGET_SEGMENTS` segments at its stable step, the
project's wall time per simulated second is read off its curve (log time interpolated in log
error between the tolerances that bracket it, :func:`verification.bench.statics.time_to_reach`);
the ratio is MoorDyn's time over the project's.  The target is a ratio of at least
:data:`TARGET_SPEEDUP` (10x less wall time per simulated second than MoorDyn); the project's
solver is pure Python and does not meet it today: printed as ``NOT met``, recorded as a failing
target (:mod:`verification.cases.speed`).

Everything is one run, written to ``results/bench_dynamics.json``; nothing here asserts on time.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import platform
import time
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from analysis.jsonio import to_json

from . import moordyn_peer as mp
from .statics import time_to_reach

RESULTS = Path("results") / "bench_dynamics.json"
COMMAND = "riser bench dynamics"
#: The fairlead's surge [m] and its period [s] (the peer's catenary_case_spec).
SURGE_AMPLITUDE, SURGE_PERIOD = 5.0, 10.0
#: The ramp in periods, and the periods simulated after it (the module docstring says why).
RAMP_PERIODS, PERIODS_AFTER_RAMP = 1, 3
RAMP_TIME = RAMP_PERIODS * SURGE_PERIOD
DURATION = (RAMP_PERIODS + PERIODS_AFTER_RAMP) * SURGE_PERIOD
#: Periods at the end of the run over which the error is taken.
WINDOW_PERIODS = 2
#: Harmonics of the surge period in the fit: the 6th to 10th carry 1.7e-2 of the reference's
#: amplitude (measured, printed as ``harmonic_content``), the first five the rest of its periodic
#: part; the touchdown ripple sits at ~35 (3.5 Hz), far above.
HARMONICS = 5
#: Output interval [s]: 200 a period, so the 5th harmonic has 40 samples a cycle; a divisor of
#: every MoorDyn step used (stable_dt rounds its step to one).
OUTPUT_INTERVAL = 0.05
#: The project's tolerances, the curve (1e-2 .. 1e-5, a decade apart; :data:`TIGHT` adds 1e-6).
TOLERANCES = (1e-2, 1e-3, 1e-4, 1e-5)
#: The scene's defaults, what ``riser simulate`` runs: rho_inf 0.5 and order 4.
ORDER, RHO_INF = 4, 0.5
#: The longest interval of the project's dynamic mesh [m] (``[dynamics] max_interval``): the statics'
#: mesh of this line has 50 intervals, dense over the 25 m on the seabed and up to 360 m along the
#: suspended span, a third of the transverse wavelength at the 10 s surge (sqrt(T / m_n) P ~ 1.1 km);
#: on it the default order 4 is 2.1e-2 off in the error metric (module docstring, "The finding").
#: Capped at 30 m (103 points), measured at tol 1e-4 (the module docstring's commands): order 4
#: against order 6 3.5e-4, order 6 against order 6 at 60 m 5.5e-4 -- and a third of the steps of
#: the statics' mesh (1747 against 5388 at order 4).
MAX_INTERVAL = 30.0
#: The curve's collocation orders: the default 4, and 6, which needed a quarter of order 4's
#: steps at tol 1e-5 on the statics' mesh (before MAX_INTERVAL; measured: 28137 against 113174 over
#: the 40 s): at order 4 the statics' mesh carries more of the touchdown ripple, which the step
#: follows.
ORDERS = (4, 6)
#: The reference's spatial refinement is checked against order 8 at CHECK_TOL.
SPACE_CHECK_ORDER = 8
#: The reference: a third of the tightest tolerance of the curve, at order 6 (the next the
#: collocation offers) on the same mesh: on the 30 m mesh order 6 took 12973 and 36127 steps over
#: the 40 s at tol 1e-5 and 3e-6 (the latter 103 s of wall time), the whole benchmark 222 s on two
#: processes (quiet machine; ``riser verify -k dynamics.moordyn.fairlead_tension --force``).  The steps follow the
#: touchdown ripple (module docstring): a tenth, 1e-6 for the curve and 1e-7 for the reference
#: (:data:`TIGHT`), took hours on the statics' mesh (order 4: 1401, 6124 and 113174 steps at tol
#: 1e-3, 1e-4, 1e-5, the last 785 s of wall time; order 6 at 3e-6, 92993 steps, 909 s).
REFERENCE_TOL, REFERENCE_ORDER = 3e-6, 6
#: The check run: the reference's order at the curve's tightest tolerance.  Against the
#: reference it measures the time refinement; against the curve's run at the same tolerance
#: (order 4) the spatial one.
CHECK_TOL = 1e-5
MOORDYN_SEGMENTS = (25, 50, 100, 200)
#: MoorDyn's steps as fractions of the peer's stable step (0.8 of the smallest explicit limit
#: of :func:`~verification.bench.moordyn_peer.explicit_dt_limits`): with the light per-segment
#: damping that step is not enough -- 50 segments at dt = 5 ms (0.8 of the axial-mode limit
#: 6.3 ms) stopped on a NaN at t = 11.75 s -- so half of it and a quarter; the step's error is
#: the difference between the two.
MOORDYN_DT_FRACTIONS = (0.5, 0.25)
#: zeta of MoorDyn's internal damping BA = zeta l sqrt(EA m_a): a tenth of critical damps the
#: segments' own axial mode (the one the lumped line has and the continuous line has not)
#: while adding omega BA / EA = 4e-4 at 100 segments to the elastic force at the surge
#: frequency (the peer's BA = EA x 0.01 s adds 6e-3).  Measured both ways at 100 segments
#: (``riser bench dynamics``, CASE_SETTINGS, on the statics' mesh before MAX_INTERVAL): the periodic
#: difference from that reference was 4.67e-3 with zeta = 0.1 (BA = 6.0e5 N s) and 4.68e-3 with the
#: peer's BA = 1e7 N s, the reference's own spatial error hiding the choice; against the reference
#: on the 30 m mesh (tol 1e-5, module docstring) it shows: 4.4e-4 with zeta = 0.1, 2.8e-3 with the
#: peer's BA -- the per-segment ratio is what lets MoorDyn converge to the project's undamped line.
SEGMENT_DAMPING_RATIO = 0.1
#: The seabed damping of the check of its effect, as a fraction of the peer's critical damping;
#: MoorDyn's explicit step must then be shortened to STABLE_DT_LIGHT_SEABED (its RK2 limit for
#: a lightly damped spring at 290 rad/s: 1.5 ms; a 1 ms step ran).
#: Measured at 100 segments: 4.49e-3 against 4.67e-3 with the critical damping (against the reference
#: on the statics' mesh, before MAX_INTERVAL).
LIGHT_SEABED_FRACTION = 0.01
LIGHT_SEABED_DT = 1.0e-3
TARGET_SEGMENTS = 100
#: The target: at least 10x less wall time per simulated second than MoorDyn at equal accuracy.
TARGET_SPEEDUP = 10.0
PROJECT = "riser simulate (generalised-alpha, Lobatto collocation)"
MOORDYN = "MoorDyn v2"


# --------------------------------------------------------------------------- #
# the error metric                                                            #
# --------------------------------------------------------------------------- #
def window(times: np.ndarray, t_end: float, periods: int = WINDOW_PERIODS, period: float = SURGE_PERIOD
           ) -> np.ndarray:
    """Mask (K,) of the times in the last ``periods`` periods before ``t_end`` (both ends included)."""
    times = np.asarray(times, dtype=float)
    start = t_end - periods * period
    return (times >= start - 1e-9 * period) & (times <= t_end + 1e-9 * period)


def fourier_basis(times: np.ndarray, harmonics: int = HARMONICS, period: float = SURGE_PERIOD) -> np.ndarray:
    """(K, 2 H + 1): 1, cos(k w t), sin(k w t) for k = 1..H, w = 2 pi / period."""
    t = np.asarray(times, dtype=float)
    w = 2.0 * math.pi / period
    cols = [np.ones_like(t)]
    for k in range(1, harmonics + 1):
        cols += [np.cos(k * w * t), np.sin(k * w * t)]
    return np.stack(cols, axis=1)


def periodic_part(times: np.ndarray, values: np.ndarray, t_end: float, harmonics: int = HARMONICS,
                  periods: int = WINDOW_PERIODS, period: float = SURGE_PERIOD) -> np.ndarray:
    """Least-squares Fourier coefficients (2 H + 1,) of ``values`` over the last ``periods`` periods.

    (a_0, a_1, b_1, ..., a_H, b_H) of a_0 + sum a_k cos(k w t) + b_k sin(k w t): the part of the
    signal at the surge frequency and its harmonics, whatever the sample times (no
    interpolation: each run is fitted on its own output times).
    """
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    keep = window(times, t_end, periods, period)
    if keep.sum() < 2 * harmonics + 1 + 1:
        raise ValueError(f"{int(keep.sum())} samples in the window: too few for {harmonics} harmonics")
    coef, *_ = np.linalg.lstsq(fourier_basis(times[keep], harmonics, period), values[keep], rcond=None)
    return coef


def periodic_amplitude(coef: np.ndarray, period: float = SURGE_PERIOD, samples: int = 2000) -> float:
    """Half the peak-to-peak of the Fourier series ``coef`` over one period."""
    t = np.linspace(0.0, period, samples, endpoint=False)
    harmonics = (len(coef) - 1) // 2
    y = fourier_basis(t, harmonics, period) @ np.asarray(coef, dtype=float)
    return 0.5 * float(y.max() - y.min())


def periodic_rms_difference(coef: np.ndarray, coef_ref: np.ndarray) -> float:
    """RMS over one period of the difference of two Fourier series (Parseval) [their unit]."""
    d = np.asarray(coef, dtype=float) - np.asarray(coef_ref, dtype=float)
    return float(math.sqrt(d[0] ** 2 + 0.5 * float(np.sum(d[1:] ** 2))))


def periodic_error(times: np.ndarray, values: np.ndarray, coef_ref: np.ndarray, t_end: float,
                   amplitude_ref: float) -> float:
    """The benchmark's error: RMS of (fit of the run - fit of the reference) over the reference's amplitude [1]."""
    coef = periodic_part(times, values, t_end, (len(coef_ref) - 1) // 2)
    return periodic_rms_difference(coef, coef_ref) / amplitude_ref


def resample(times: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """``values`` (K,) at ``times`` (K,) interpolated onto ``grid`` (J,) by a not-a-knot cubic spline.

    The grid must lie within [times[0], times[-1]] (ValueError otherwise: no extrapolation).
    """
    from scipy.interpolate import CubicSpline

    times, values, grid = (np.asarray(a, dtype=float) for a in (times, values, grid))
    span = times[-1] - times[0]
    if grid.min() < times[0] - 1e-9 * span or grid.max() > times[-1] + 1e-9 * span:
        raise ValueError(f"grid [{grid.min()}, {grid.max()}] leaves the samples' span [{times[0]}, {times[-1]}]")
    return CubicSpline(times, values)(grid)


def resampling_error(times: np.ndarray, values: np.ndarray, mask: np.ndarray | None = None) -> float:
    """The spline's error on these samples: the largest difference at the odd samples between
    the samples and the spline through the even ones (twice the spacing: about 16x the error at
    the full spacing for a smooth signal), within ``mask`` [the values' unit]."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    even = slice(0, len(times) - (1 - len(times) % 2), 2)     # the even samples, the last one among them
    odd = np.arange(1, len(times) - 1, 2)
    guess = resample(times[even], values[even], times[odd])
    keep = np.ones(len(odd), bool) if mask is None else np.asarray(mask)[odd]
    return float(np.max(np.abs(guess - values[odd])[keep]))


def full_signal_difference(times: np.ndarray, values: np.ndarray, ref_times: np.ndarray, ref_values: np.ndarray,
                           t_end: float, amplitude_ref: float) -> float:
    """RMS of the raw difference over the window on the run's times (the reference resampled), / amplitude [1]."""
    keep = window(times, t_end)
    ref = resample(ref_times, ref_values, np.asarray(times, dtype=float)[keep])
    return float(np.sqrt(np.mean((np.asarray(values, dtype=float)[keep] - ref) ** 2))) / amplitude_ref


# --------------------------------------------------------------------------- #
# the two solvers                                                             #
# --------------------------------------------------------------------------- #
def scene_text(tol: float, order: int = ORDER, rho_inf: float = RHO_INF, duration: float = DURATION,
               max_interval: float | None = MAX_INTERVAL) -> str:
    """The project's scene of the line (the peer's catenary_scene_text) with the surge as [dynamics]
    (``max_interval`` None: the dynamics on the statics' mesh as it is)."""
    mesh = "" if max_interval is None else f"max_interval = {max_interval!r}\n"
    return mp.catenary_scene_text() + f"""
[dynamics]
duration = {duration!r}
tol = {tol!r}
rho_inf = {rho_inf!r}
order = {order!r}
output_interval = {OUTPUT_INTERVAL!r}
{mesh}
[dynamics.top_motion]
ramp = {RAMP_TIME!r}

[[dynamics.top_motion.harmonics]]
dof = "surge"
amplitude = {SURGE_AMPLITUDE!r}
period = {SURGE_PERIOD!r}
"""


@functools.lru_cache(maxsize=1)
def statics():
    """The line's static state (the same for every tolerance: [dynamics] does not enter it)."""
    import analysis

    solution = analysis.solve_scene(analysis.parse_scene(scene_text(1e-3)))
    if not solution.result.success:
        raise RuntimeError(f"the catenary line's statics failed: {solution.result.message}")
    return solution


def run_project(tol: float, order: int = ORDER, rho_inf: float = RHO_INF, duration: float = DURATION,
                max_interval: float | None = MAX_INTERVAL) -> dict:
    """One ``simulate_scene`` run: output times, fairlead tension, wall and CPU time of the time loop."""
    import analysis

    scene = analysis.parse_scene(scene_text(tol, order, rho_inf, duration, max_interval))
    c0 = time.process_time()
    sim = analysis.simulate_scene(scene, statics=statics(), keep=False)
    cpu = time.process_time() - c0
    result = sim.result
    return {"solver": PROJECT, "tol": float(tol), "order": int(order), "rho_inf": float(rho_inf),
            "success": bool(sim.success), "message": sim.message, "times": np.asarray(sim.times),
            "tension": np.asarray(sim.record.channels["top_T_N"]), "steps": int(result.steps),
            "rejected": int(result.rejected), "nodes": int(len(sim.s)), "wall_time": float(result.wall_time),
            "cpu_time": float(cpu), "wall_time_per_second": float(result.wall_time) / duration}


def line_spec() -> mp.LineSpec:
    """The peer's catenary line with the project's ramp over RAMP_TIME (BA set per run, :func:`peer_spec`)."""
    return dataclasses.replace(mp.catenary_case_spec(SURGE_AMPLITUDE, SURGE_PERIOD), ramp_time=RAMP_TIME,
                               ramp_shape="quintic")


def segment_damping(spec: mp.LineSpec, segments: int, zeta: float = SEGMENT_DAMPING_RATIO) -> float:
    """BA = zeta l sqrt(EA m_a) [N s] (l = L / N, m_a = m + C_at rho_w A): zeta of the segment's axial mode."""
    axial_mass = spec.mass_per_length + spec.C_at * spec.water_density * spec.area
    return zeta * spec.length / segments * math.sqrt(spec.EA * axial_mass)


def peer_spec(segments: int, damping: str = "segment", seabed_fraction: float = 1.0) -> mp.LineSpec:
    """The line as MoorDyn runs it: BA per segment (``"segment"``) or the peer's EA x 0.01 s (``"peer"``)."""
    spec = line_spec()
    if damping == "segment":
        ba = segment_damping(spec, segments)
    elif damping == "peer":
        ba = spec.EA * mp.CATENARY_DAMPING_TIME
    else:
        raise ValueError(f"damping: expected 'segment' or 'peer', got {damping!r}")
    return dataclasses.replace(spec, internal_damping=ba, seabed_damping=seabed_fraction * spec.seabed_damping)


def run_peer(segments: int, dt_fraction: float = 1.0, damping: str = "segment", seabed_fraction: float = 1.0,
             dt: float | None = None, duration: float = DURATION) -> dict:
    """One MoorDyn run: output times, fairlead tension, wall time of its stepping loop."""
    spec = peer_spec(segments, damping, seabed_fraction)
    if dt is None:
        dt = mp.stable_dt(spec, segments, OUTPUT_INTERVAL, safety=mp.DT_SAFETY * dt_fraction)
    run = mp.run_moordyn(spec, segments, dt, duration, OUTPUT_INTERVAL)
    return {"solver": MOORDYN, "segments": int(segments), "dt": float(dt), "dt_fraction": float(dt_fraction),
            "damping": damping, "BA": float(spec.internal_damping), "seabed_fraction": float(seabed_fraction),
            "success": True, "message": "", "times": run.times, "tension": run.tension,
            "static_tension": run.static_tension, "init_wall_time": run.init_wall_time,
            "wall_time": run.wall_time, "wall_time_per_second": run.wall_time_per_second}


# --------------------------------------------------------------------------- #
# the reference                                                               #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass
class Reference:
    """The project's refined run, its fit and how far it is converged (module docstring)."""

    run: dict
    check: dict
    coef: np.ndarray
    amplitude: float
    time_refinement: float        # periodic difference of the check (CHECK_TOL) run / amplitude
    harmonic_content: float       # amplitude of harmonics HARMONICS+1 .. 2 HARMONICS / amplitude
    resampling_error: float       # the spline's error on the reference's samples in the window / amplitude
    transient: float              # RMS of the reference minus its fit in the window / amplitude

    @property
    def times(self) -> np.ndarray:
        return self.run["times"]

    @property
    def tension(self) -> np.ndarray:
        return self.run["tension"]

    def error(self, run: dict) -> float:
        """:func:`periodic_error` of a run against this reference (NaN for a run that stopped early)."""
        if not run["success"]:
            return float("nan")
        return periodic_error(run["times"], run["tension"], self.coef, DURATION, self.amplitude)

    def full_signal(self, run: dict) -> float:
        if not run["success"]:
            return float("nan")
        return full_signal_difference(run["times"], run["tension"], self.times, self.tension, DURATION,
                                      self.amplitude)

    def summary(self) -> dict:
        """What the reference is (its run's own tol, order and rho_inf, and its check's tol) and how converged."""
        return {"tol": self.run["tol"], "order": self.run["order"], "rho_inf": self.run["rho_inf"],
                "steps": self.run["steps"], "wall_time_s": self.run["wall_time"],
                "check_tol": self.check["tol"], "check_order": self.check["order"], "check_steps": self.check["steps"],
                "amplitude_N": self.amplitude, "mean_N": float(self.coef[0]),
                "time_refinement": self.time_refinement, "harmonic_content": self.harmonic_content,
                "resampling_error": self.resampling_error, "transient": self.transient}


def make_reference(run: dict, check: dict) -> Reference:
    """The :class:`Reference` of a reference run and its time-refinement check run."""
    if not run["success"]:
        raise RuntimeError(f"the reference run (tol {run['tol']:g}, order {run['order']}) failed: {run['message']}")
    times, tension = run["times"], run["tension"]
    coef = periodic_part(times, tension, DURATION)
    amplitude = periodic_amplitude(coef)
    wide = periodic_part(times, tension, DURATION, 2 * HARMONICS)
    content = periodic_amplitude(np.concatenate([[0.0], np.zeros(2 * HARMONICS), wide[2 * HARMONICS + 1:]]))
    keep = window(times, DURATION)
    fitted = fourier_basis(times[keep]) @ coef
    refinement = (periodic_error(check["times"], check["tension"], coef, DURATION, amplitude) if check["success"]
                  else float("nan"))
    return Reference(run=run, check=check, coef=coef, amplitude=amplitude, time_refinement=refinement,
                     harmonic_content=content / amplitude,
                     resampling_error=resampling_error(times, tension, window(times, DURATION)) / amplitude,
                     transient=float(np.sqrt(np.mean((tension[keep] - fitted) ** 2))) / amplitude)


@dataclasses.dataclass(frozen=True)
class Settings:
    """What one benchmark run runs (the defaults are the module's constants).

    ``jobs`` > 1 runs the project's runs in that many processes (each run's time is measured in
    its own process; on a machine with fewer free cores than jobs they slow each other, and
    the wall times say so -- ``cpu_time`` beside them does not count the waiting).
    """

    tolerances: tuple = TOLERANCES
    orders: tuple = ORDERS
    reference_tol: float = REFERENCE_TOL
    reference_order: int = REFERENCE_ORDER
    check_tol: float = CHECK_TOL
    space_check_order: int = SPACE_CHECK_ORDER
    segments: tuple = MOORDYN_SEGMENTS
    dt_fractions: tuple = MOORDYN_DT_FRACTIONS
    #: Two processes: the machine's two cores (``riser bench dynamics`` runs these defaults).
    jobs: int = 2
    #: A folder where every project run is kept (``project_tol<tol>_order<k>.npz``) and read back
    #: by a later run of the same settings instead of being recomputed: a crash late in a run of
    #: hours loses nothing.  Whoever sets it answers for the code being the same.
    runs_dir: str | None = None

    def project_runs(self) -> list[tuple[float, int]]:
        """(tol, order) of every project run, once each: the reference, the checks, the curves (tightest first)."""
        todo = [(self.reference_tol, self.reference_order), (self.check_tol, self.reference_order),
                (self.check_tol, self.space_check_order)]
        todo += [(tol, order) for tol in sorted(self.tolerances) for order in self.orders]
        return list(dict.fromkeys(todo))


#: A decade tighter: the curve to tol 1e-6, the reference at 1e-7, its checks at 1e-6 (hours on this
#: machine: the REFERENCE_TOL comment); ``main(TIGHT)`` from Python.
TIGHT = Settings(tolerances=TOLERANCES + (1e-6,), reference_tol=1e-7, check_tol=1e-6)


def _project_job(args: tuple[float, int, str | None]) -> dict:
    tol, order, folder = args
    path = None if folder is None else Path(folder) / f"project_tol{tol:g}_order{order}.npz"
    if path is not None and path.exists():
        with np.load(path, allow_pickle=False) as z:
            run = {k: (z[k] if z[k].ndim else z[k].item()) for k in z.files}
        return {k: (str(v) if isinstance(v, np.str_) else v) for k, v in run.items()}
    run = run_project(tol, order)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, **run)
    return run


def project_runs(settings: Settings, echo: Callable[[str], None] = lambda s: None) -> dict[tuple[float, int], dict]:
    """Every project run of ``settings``, by (tol, order)."""
    todo = settings.project_runs()
    jobs = [(tol, order, settings.runs_dir) for tol, order in todo]
    out = {}
    if settings.jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=settings.jobs) as pool:
            for key, run in zip(todo, pool.map(_project_job, jobs)):
                out[key] = run
    else:
        for key, job in zip(todo, jobs):
            out[key] = _project_job(job)
    for (tol, order), run in out.items():
        echo(f"  project tol {tol:g} order {order}: {run['steps']} steps ({run['rejected']} rejected), "
             f"{run['wall_time']:.1f} s wall, {run['cpu_time']:.1f} s CPU: {run['message']}")
    return out


# --------------------------------------------------------------------------- #
# the benchmark                                                               #
# --------------------------------------------------------------------------- #
def _row(run: dict, ref: Reference) -> dict:
    """A table row: what the run is, its errors and times (no arrays; a failed run's errors are NaN)."""
    keys = ("solver", "tol", "order", "segments", "dt", "dt_fraction", "damping", "BA", "seabed_fraction", "steps",
            "rejected", "nodes", "success", "message", "wall_time", "cpu_time", "wall_time_per_second",
            "init_wall_time", "static_tension")
    row = {k: run[k] for k in keys if k in run}
    row["error"] = ref.error(run) if run["success"] else float("nan")
    row["coef"] = periodic_part(run["times"], run["tension"], DURATION).tolist() if run["success"] else []
    row["full_signal"] = ref.full_signal(run) if run["success"] else float("nan")
    row["time"] = run["wall_time_per_second"] if run["success"] else float("nan")
    return row


@functools.lru_cache(maxsize=None)
def peer_run(segments: int, dt_fraction: float = 1.0, damping: str = "segment", seabed_fraction: float = 1.0,
             dt: float | None = None) -> dict:
    """:func:`run_peer`, once per process per setting; a run MoorDyn stops on a NaN is a failed row."""
    try:
        return run_peer(segments, dt_fraction, damping, seabed_fraction, dt)
    except mp.MoorDynError as exc:
        return {"solver": MOORDYN, "segments": int(segments), "dt": float("nan") if dt is None else float(dt),
                "dt_fraction": float(dt_fraction), "damping": damping, "seabed_fraction": float(seabed_fraction),
                "success": False, "message": str(exc).splitlines()[0], "wall_time_per_second": float("nan")}


def moordyn_rows(ref: Reference, segments: Sequence[int] = MOORDYN_SEGMENTS,
                 fractions: Sequence[float] = MOORDYN_DT_FRACTIONS, echo: Callable[[str], None] = lambda s: None
                 ) -> list[dict]:
    rows = []
    for n in segments:
        for f in fractions:
            rows.append(_row(peer_run(n, f), ref))
            echo(format_row(rows[-1]))
    return rows


def physics_checks(ref: Reference, echo: Callable[[str], None] = lambda s: None) -> list[dict]:
    """MoorDyn at TARGET_SEGMENTS with the peer's BA, and with a lightly damped seabed (module docstring)."""
    out = []
    for what, kwargs in (("peer BA = EA x 0.01 s", {"damping": "peer"}),
                         (f"seabed damping x {LIGHT_SEABED_FRACTION:g}",
                          {"seabed_fraction": LIGHT_SEABED_FRACTION, "dt": LIGHT_SEABED_DT})):
        row = _row(peer_run(TARGET_SEGMENTS, **kwargs), ref)
        row["check"] = what
        out.append(row)
        echo(format_row(row) + f"  ({what})")
    return out


def speedup(project: Sequence[dict], peer: Sequence[dict], segments: int = TARGET_SEGMENTS,
            fraction: float = max(MOORDYN_DT_FRACTIONS)) -> dict:
    """The project's time at the error of MoorDyn with ``segments`` at its larger step, and the ratio.

    Each of the project's orders is a curve (its rows, tol decreasing); the fastest at the error counts.

    Returns
    -------
    dict
        ``target_error``, ``moordyn_time`` (s per simulated s), ``project_time`` {interpolated,
        fastest_run} (inf when no run reached the error), ``best_order``, ``time_by_order``,
        ``speedup`` {interpolated, fastest_run}: MoorDyn's time over the project's (0 when the
        project never reached the error).
    """
    found = [r for r in peer if r["segments"] == segments and r["dt_fraction"] == fraction and r["success"]]
    nan = float("nan")
    if not found:
        return {"segments": segments, "target_error": nan, "moordyn_time": nan, "best_order": None,
                "time_by_order": {}, "project_time": {"interpolated": nan, "fastest_run": nan},
                "speedup": {"interpolated": nan, "fastest_run": nan}, "target_speedup": TARGET_SPEEDUP}
    md = found[0]
    target = md["error"]
    by_order = {}
    for order in sorted({r.get("order", ORDER) for r in project}):
        rows = sorted((r for r in project if r.get("order", ORDER) == order), key=lambda r: -r["tol"])
        by_order[str(order)] = dict(zip(("interpolated", "fastest_run"), time_to_reach(rows, target)))
    best = min(by_order, key=lambda k: by_order[k]["interpolated"]) if by_order else None
    times = by_order[best] if best else {"interpolated": math.inf, "fastest_run": math.inf}
    return {"segments": segments, "dt_fraction": fraction, "target_error": target, "moordyn_time": md["time"],
            "best_order": None if best is None else int(best), "time_by_order": by_order, "project_time": times,
            "speedup": {"interpolated": md["time"] / times["interpolated"],
                        "fastest_run": md["time"] / times["fastest_run"]},
            "target_speedup": TARGET_SPEEDUP}


def convergence(peer: Sequence[dict], fraction: float = min(MOORDYN_DT_FRACTIONS), amplitude: float = 1.0) -> dict:
    """MoorDyn's periodic difference from the reference against its segment count (at its finest step).

    ``step_effect``: per segment count, the periodic difference between its runs at the two
    steps over ``amplitude`` (the time error of the coarser step).
    """
    rows = sorted((r for r in peer if r["dt_fraction"] == fraction), key=lambda r: r["segments"])
    errors = [r["error"] for r in rows]
    segs = [r["segments"] for r in rows]
    steps = {}
    for r in rows:
        coarse = [q for q in peer if q["segments"] == r["segments"] and q["dt_fraction"] != fraction]
        if coarse and r.get("coef") and coarse[0].get("coef"):
            steps[str(r["segments"])] = periodic_rms_difference(r["coef"], coarse[0]["coef"]) / amplitude
    orders = [math.log(a / b) / math.log(nb / na) if a > 0 and b > 0 else float("nan")
              for na, nb, a, b in zip(segs, segs[1:], errors, errors[1:])]
    return {"segments": segs, "errors": errors, "dt_fraction": fraction,
            "monotone": bool(all(b < a for a, b in zip(errors, errors[1:]))), "observed_orders": orders,
            "step_effect": steps}


def run_benchmark(echo: Callable[[str], None] = lambda line: None, settings: Settings = Settings()) -> dict:
    """The whole benchmark (module docstring): a dict ready for JSON."""
    started = time.perf_counter()
    runs = project_runs(settings, echo)
    ref = make_reference(runs[(settings.reference_tol, settings.reference_order)],
                         runs[(settings.check_tol, settings.reference_order)])
    summary = ref.summary()
    summary.update(tol=settings.reference_tol, order=settings.reference_order, check_tol=settings.check_tol)
    check_fit = periodic_part(ref.check["times"], ref.check["tension"], DURATION)

    def against_check(run):
        if run is None or not run["success"]:
            return None
        return periodic_error(run["times"], run["tension"], check_fit, DURATION, ref.amplitude)

    # the spatial refinement at CHECK_TOL: the next order up against the reference's, and the curve's default
    summary["space_check_order"] = settings.space_check_order
    summary["space_refinement"] = against_check(runs.get((settings.check_tol, settings.space_check_order)))
    summary["order4_vs_reference_order"] = against_check(runs.get((settings.check_tol, ORDER)))
    echo(f"reference: tol {settings.reference_tol:g}, order {settings.reference_order}: {ref.run['steps']} steps, "
         f"{ref.run['wall_time']:.1f} s; amplitude {ref.amplitude:.1f} N about {ref.coef[0]:.1f} N")
    echo(f"  its refinement: in t (tol {settings.check_tol:g}) {ref.time_refinement:.2e}; in s (order "
         f"{settings.space_check_order} against {settings.reference_order} at tol {settings.check_tol:g}) "
         f"{summary['space_refinement']}; order {ORDER} against {settings.reference_order} there "
         f"{summary['order4_vs_reference_order']}")
    echo(f"  harmonics {HARMONICS + 1}..{2 * HARMONICS}: {ref.harmonic_content:.1e}; spline on its samples "
         f"{ref.resampling_error:.1e}; non-periodic part in the window {ref.transient:.2e} (all / amplitude)")
    echo(HEADER)
    project = []
    for order in settings.orders:
        for tol in sorted(settings.tolerances, reverse=True):
            project.append(_row(runs[(tol, order)], ref))
            echo(format_row(project[-1]))
    peer = moordyn_rows(ref, settings.segments, settings.dt_fractions, echo=echo)
    checks = physics_checks(ref, echo)
    data = {"command": COMMAND, "settings": dataclasses.asdict(settings),
            "duration_s": DURATION, "ramp_s": RAMP_TIME, "window_periods": WINDOW_PERIODS,
            "harmonics": HARMONICS, "output_interval_s": OUTPUT_INTERVAL,
            "segment_damping_ratio": SEGMENT_DAMPING_RATIO,
            "error_metric": ERROR_METRIC,
            "timing": "wall time of the time loop per simulated second (project: result.wall_time; MoorDyn: its "
                      "stepping loop), one run each",
            "reference": summary, "project": project, "moordyn": peer, "physics_checks": checks,
            "convergence": convergence(peer, min(settings.dt_fractions), ref.amplitude),
            "machine": {"python": platform.python_version(), "numpy": np.__version__,
                        "processor": platform.processor() or platform.machine()}}
    data.update(speedup(project, peer, fraction=max(settings.dt_fractions)))
    data["histories"] = histories(ref, max(settings.segments), min(settings.dt_fractions))
    data["wall_time_s"] = time.perf_counter() - started
    return data


ERROR_METRIC = (f"RMS over a period of the difference of the {HARMONICS}-harmonic least-squares fits of the "
                f"fairlead tension over the last {WINDOW_PERIODS} periods, / the reference's amplitude")


def histories(ref: Reference, segments: int = max(MOORDYN_SEGMENTS), fraction: float = min(MOORDYN_DT_FRACTIONS)
              ) -> dict:
    """The reference's and MoorDyn's fairlead tension over the whole run (for the dynamics figure), kN."""
    md = peer_run(segments, fraction)
    return {"times": ref.times.tolist(), "project_kN": (ref.tension / 1e3).tolist(),
            "moordyn_times": md["times"].tolist(), "moordyn_kN": (md["tension"] / 1e3).tolist(),
            "moordyn_segments": segments}


HEADER = (f"  {'solver':10s} {'tol/N':>7s} {'dt [ms]':>8s} {'error':>9s} {'raw diff':>9s} {'wall/sim s':>10s} "
          f"{'steps':>7s}  status")


def format_row(row: dict) -> str:
    if row["solver"] == PROJECT:
        what, dt, steps = f"{row['tol']:7.0e}", "adaptive", f"{row['steps']:7d}"
        name = f"project o{row.get('order', ORDER)}"
    else:
        what, dt, steps = f"{row['segments']:7d}", f"{1e3 * row['dt']:8.3f}", f"{'':7s}"
        name = "MoorDyn"
    return (f"  {name:10s} {what} {dt:>8s} {row['error']:9.2e} {row['full_signal']:9.2e} {row['time']:10.4f} "
            f"{steps}  {'ok' if row['success'] else 'FAILED: ' + row['message']}")


def format_summary(data: dict) -> str:
    sp = data["speedup"]
    met = sp["interpolated"] >= TARGET_SPEEDUP
    c = data["convergence"]
    lines = [f"MoorDyn at {data['segments']} segments (step {data.get('dt_fraction', 1.0):g} x the peer's stable "
             f"step): error {data['target_error']:.2e}, {data['moordyn_time']:.4f} s per simulated s",
             "project at that error, by order: " + ", ".join(
                 f"{k}: {v['interpolated']:.4f} (interpolated) / {v['fastest_run']:.4f} (fastest run) s per simulated s"
                 for k, v in data.get("time_by_order", {}).items()),
             f"speed ratio MoorDyn / project: {sp['interpolated']:.3g}x (interpolated), {sp['fastest_run']:.3g}x "
             f"(fastest run); target >= {TARGET_SPEEDUP:g}x: {'met' if met else 'NOT met'}",
             "MoorDyn against the reference by segments (finest step): "
             + ", ".join(f"{n}: {e:.2e}" for n, e in zip(c["segments"], c["errors"]))
             + f"; monotone: {'yes' if c['monotone'] else 'NO'}; observed orders "
             + ", ".join(f"{p:.2f}" for p in c["observed_orders"])]
    return "\n".join(lines) + "\n"


def write_results(data: dict, path: Path = RESULTS) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(to_json(data, indent=1) + "\n", encoding="utf-8")
    return path


def main(settings: Settings = Settings(), path: Path = RESULTS) -> int:
    """``riser bench dynamics``: print the table and the speed ratio, write results/bench_dynamics.json."""
    def echo(line):
        print(line, flush=True)

    print(f"catenary line, 5 m surge at 10 s after a {RAMP_TIME:g} s ramp, {DURATION:g} s simulated; error over the "
          f"last {WINDOW_PERIODS} periods ({HARMONICS}-harmonic fits)", flush=True)
    data = run_benchmark(echo=echo, settings=settings)
    print()
    print(format_summary(data), end="")
    print(f"whole benchmark: {data['wall_time_s']:.1f} s")
    print(f"wrote {write_results(data, path)}")
    return 0
