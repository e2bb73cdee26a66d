"""The time-domain mesh of a moving touchdown: short intervals over the band the touchdown travels.

The statics refine their mesh where the static solution needs it, the touchdown among other
places (the seabed's reaction switches on there: the curvature's slope has a kink).  In motion
the touchdown travels along the riser into intervals sized for a curvature that was smooth
there; a touchdown inside a long interval puts the kink inside one collocation polynomial, and
the curvature read at the touchdown converges at first order in that interval's length.  So
the dynamic run's mesh (:func:`analysis.simulation.dynamic_setup`) gets
:data:`TOUCHDOWN_BAND_INTERVALS` intervals across the band s_td +- W about the static touchdown
s_td, W the scene's ``dynamics.touchdown_band`` or, by default,
:data:`TOUCHDOWN_BAND_PER_EXCURSION` times the largest excursion |X(t) - X0| of the moving ends
over the run; after the run a touchdown that left the band is a warning
(:func:`band_warning`).

Measured on ``scenes/steel_catenary_riser_vessel_motion.toml`` (5 m surge, 2 m heave at 10 s,
ramped over 20 s; 30 s at tol 1e-5; the touchdown travelled 523 .. 569 m about its static 545 m):
against order 8 on the banded mesh, order 4 on the statics' mesh (309 points) is 4.2e-2 off in
the touchdown curvature, 2.8e-3 of the top tension's amplitude, 0.18 m in the touchdown's
position; with the band +-30 m (355 points) 2.4e-3, 4.7e-4 and 0.017 m.  The statics' mesh at
order 8 is itself 6.0e-3 off in that curvature against the banded one.
"""
from __future__ import annotations

import numpy as np

from .motions import end_motion
from .scene import Scene
from .splash import insert_nodes

#: The band's half-width per metre of the ends' largest excursion, by default: the example above
#: travelled +-23 m for a 5 m excursion (4.6 per metre), the 3000 m SCR
#: (``scenes/steel_catenary_riser_3000m.toml``, 8 m) 781.3 .. 879.7 m about its static 829.3 m
#: (6.3 per metre: deeper, the touchdown travels further); 8 leaves a margin over both.
TOUCHDOWN_BAND_PER_EXCURSION = 8.0
#: Intervals across the band (2 W): 43, ~1.9 m on the example, the spacing the statics chose next
#: to its static touchdown (1.4 .. 3.75 m) rather than the 5.6 .. 11 m beyond it.
TOUCHDOWN_BAND_INTERVALS = 43
#: Times at which the ends' motions are sampled for their largest excursion over the run.
EXCURSION_SAMPLES = 2001


def end_excursion(scene: Scene, positions: dict[str, np.ndarray], duration: float) -> float:
    """The largest |X(t) - X0| (m) of the moving ends over [0, duration] (s), sampled at
    :data:`EXCURSION_SAMPLES` times; ``positions`` "bottom"/"top" -> X0 (m, shape (3,)); 0 when no
    end moves."""
    times = np.linspace(0.0, float(duration), EXCURSION_SAMPLES)
    largest = 0.0
    for which in ("bottom", "top"):
        motion = end_motion(scene, which)
        if motion is None:
            continue
        x0 = np.asarray(positions[which], dtype=float)
        moved = motion.positions(times, x0) - x0
        largest = max(largest, float(np.max(np.linalg.norm(moved, axis=1))))
    return largest


def band_half_width(scene: Scene, positions: dict[str, np.ndarray], duration: float) -> float:
    """W (m): ``dynamics.touchdown_band`` when the scene gives it (0: no band), else
    :data:`TOUCHDOWN_BAND_PER_EXCURSION` times :func:`end_excursion`."""
    given = scene.dynamics.touchdown_band
    if given is not None:
        return float(given)
    return TOUCHDOWN_BAND_PER_EXCURSION * end_excursion(scene, positions, duration)


def touchdown_mesh(mesh: np.ndarray, s_touchdown: float, half_width: float) -> np.ndarray:
    """``mesh`` (m + 1,) with nodes every 2 W / :data:`TOUCHDOWN_BAND_INTERVALS` over
    [s_td - W, s_td + W] within the riser (W = ``half_width``, m), but for those within a quarter
    of that spacing of a node of ``mesh`` (:func:`analysis.splash.insert_nodes`): every interval in
    the band at most 1.25 spacings.  Unchanged for W = 0."""
    mesh = np.asarray(mesh, dtype=float)
    if half_width <= 0.0:
        return mesh
    spacing = 2.0 * half_width / TOUCHDOWN_BAND_INTERVALS
    lo, hi = max(s_touchdown - half_width, mesh[0]), min(s_touchdown + half_width, mesh[-1])
    candidates = np.arange(lo, hi + 0.5 * spacing, spacing)
    return insert_nodes(mesh, candidates[(candidates > mesh[0]) & (candidates < mesh[-1])], spacing)


def band_warning(touchdown_s: np.ndarray, band: tuple[float, float] | None) -> str | None:
    """A warning when the touchdown's positions over the run (m, shape (K,), NaN while nothing
    touches down) left the refined ``band`` (lo, hi) in m; None when it stayed in, or there is none."""
    if band is None:
        return None
    s = np.asarray(touchdown_s, dtype=float)
    s = s[np.isfinite(s)]
    if not s.size:
        return None
    lo, hi = float(s.min()), float(s.max())
    if lo >= band[0] and hi <= band[1]:
        return None
    return (f"the touchdown travelled over s = {lo:.1f} .. {hi:.1f} m, beyond the mesh's touchdown band "
            f"{band[0]:.1f} .. {band[1]:.1f} m: there the touchdown curvature carries the coarser mesh's "
            f"error; widen dynamics.touchdown_band (m)")


#: The band a warning suggests for a touchdown that travelled with none, in multiples of its largest
#: distance from the static touchdown: measured on a 260 m SCR in 100 m of water, its ends still, in a
#: 10 m / 11 s wave (the touchdown travelled -1.5 .. +1.5 m), against order 8 with a band of +-5 m, the
#: touchdown curvature was 4.4e-2 of its range off without a band, 3.3e-3 with +-3.4 m (2.2x the
#: travel), 2.1e-3 with +-5 m, and 4.2e-2 with +-27 m (its intervals 1.26 m, no finer than the
#: statics' there): a band a little wider than the travel, not a wide one.  (The 1800 m SCR of
#: ``scenes/steel_catenary_riser.toml`` in 1000 m, still, in a 12 m / 14 s wave: its touchdown travelled
#: -1.5 .. +1.3 m over the statics' 1.4 m intervals, its curvature 0.25 of its range off without a band
#: against order 8 with +-3.1 m, 0.077 at the default order 4 with that band.)
SUGGESTED_BAND_PER_TRAVEL = 2.0
#: A touchdown that moved less than this fraction of the riser's length has not travelled: its
#: position is found to 1e-12 L on a state that a run at rest keeps to round-off, and the statics' own
#: positions are good to their tolerance's share, 1e-6 L by default (validity's seabed margin, 1e-5 L).
TRAVEL_FLOOR_FRACTION = 1e-5


def unbanded_travel_warning(touchdown_s: np.ndarray, mesh: np.ndarray, s_static: float,
                            moved_by: str = "the waves") -> str | None:
    """A warning when a run whose default touchdown band is empty (no end moves: 8 x an excursion of 0)
    saw its touchdown (m, shape (K,), NaN while nothing touches down) travel, moved by the sea, over
    intervals of the run's ``mesh`` (m, (m + 1,)) coarser than those of the band it would need:
    :data:`SUGGESTED_BAND_PER_TRAVEL` times its largest distance from the static touchdown ``s_static``
    (m), cut into :data:`TOUCHDOWN_BAND_INTERVALS` (within the 1.25 spacings :func:`touchdown_mesh`
    allows); ``moved_by`` says what moved it.  None when it stayed within :data:`TRAVEL_FLOOR_FRACTION` of
    the length, or the mesh was fine enough where it went."""
    mesh = np.asarray(mesh, dtype=float)
    s = np.asarray(touchdown_s, dtype=float)
    s = s[np.isfinite(s)]
    if not s.size:
        return None
    travel = float(np.max(np.abs(s - s_static)))
    if travel <= TRAVEL_FLOOR_FRACTION * (mesh[-1] - mesh[0]):
        return None
    half_width = SUGGESTED_BAND_PER_TRAVEL * travel
    spacing = 2.0 * half_width / TOUCHDOWN_BAND_INTERVALS
    over = (mesh[1:] > s.min()) & (mesh[:-1] < s.max())
    coarsest = float(np.max(np.diff(mesh)[over]))
    if coarsest <= 1.25 * spacing:
        return None
    return (f"the touchdown travelled over s = {s.min():.2f} .. {s.max():.2f} m (static {s_static:.2f} m) with no "
            f"touchdown band (the default, {TOUCHDOWN_BAND_PER_EXCURSION:g} x the ends' largest excursion, is 0: "
            f"no end moves; {moved_by} moved it), over mesh intervals up to {coarsest:.3g} m: there the touchdown "
            f"curvature carries the coarser mesh's error; give dynamics.touchdown_band (m), e.g. "
            f"{float(f'{half_width:.2g}'):g}")
