"""The scene model: a validated riser configuration as frozen dataclasses (SI units, radians).

A *scene* says what is built and where it is: segments with their sections
and loads, contents, environment, end conditions, solver options.  The reader
(:mod:`analysis.reader`) makes one from a TOML file; nothing downstream edits
one (a changed value is a new scene, see :mod:`analysis.keypaths`).

Conventions (seed II.2): the origin O is the centroid of the bottom end, y
points up; the sea surface is at elevation ``h_w = water_depth -
bottom_height_above_seabed`` and the flat seabed at ``y =
-bottom_height_above_seabed`` (so for a riser anchored on the seabed ``h_w`` is
the water depth and the seabed is ``y = 0``).  Segments are numbered from 0
from the bottom end (s = 0) to the top end (s = L).
"""
from __future__ import annotations

import dataclasses
import os
from typing import Any, Callable, Mapping


@dataclasses.dataclass(frozen=True)
class Linear:
    """A segment property that varies linearly from ``start`` (s = s0) to ``end`` (s = s1)."""

    start: float
    end: float

    @classmethod
    def const(cls, value: float) -> "Linear":
        return cls(float(value), float(value))

    @property
    def uniform(self) -> bool:
        return self.start == self.end

    @property
    def low(self) -> float:
        return min(self.start, self.end)

    def at(self, fraction):
        """Value at ``fraction`` (0 at the segment start, 1 at its end; array_like)."""
        return self.start + (self.end - self.start) * fraction

    def slope(self, length: float) -> float:
        """d(value)/ds over a segment of ``length`` (m): unit per m."""
        return (self.end - self.start) / length

    def map(self, fn: Callable[[float], float]) -> "Linear":
        """``fn`` at both ends (exact for linear fn; the ends of a derived property otherwise)."""
        return Linear(float(fn(self.start)), float(fn(self.end)))


@dataclasses.dataclass(frozen=True)
class SectionPart:
    """One part of a cross-section (App. A): an annulus or an axis-aligned rectangle."""

    shape: str
    E: float          # Pa
    G: float          # Pa
    density: float    # kg/m^3
    center: tuple     # (X, Y), m
    outer_diameter: float | None = None
    inner_diameter: float = 0.0
    width: float | None = None
    height: float | None = None


@dataclasses.dataclass(frozen=True)
class Buoyancy:
    """Buoyancy modules smeared over a segment."""

    outer_diameter: float   # m
    mass_per_length: float  # kg/m of covered riser, in air
    coverage: float         # fraction of the segment covered


@dataclasses.dataclass(frozen=True)
class SegmentSpec:
    """A segment of the riser between unstretched arc lengths s0 and s1 (m)."""

    index: int
    name: str
    s0: float
    s1: float
    EA: Linear                  # N
    EI_xi: Linear               # N*m^2, maximum principal rigidity
    EI_eta: Linear              # N*m^2, minimum principal rigidity
    principal_axis_angle: float  # rad, from the section reference axis X to xi
    GI_p: Linear                # N*m^2
    outer_diameter: Linear      # m
    inner_diameter: float       # m
    mass_per_length: Linear     # kg/m, in air, empty
    buoyancy: Buoyancy | None
    hydrodynamic_diameter: Linear  # m
    C_Dn: float
    C_Dt: float
    C_a: float
    section: tuple = ()
    damping_translational: float = 0.0  # N*s/m^2: Delta = -c v (II.1, derivation.damping)
    damping_rotational: float = 0.0     # N*s: Theta = -c omega (II.2)
    #: The diameter of the added mass and the water's inertia (m); None: the hydrodynamic diameter's.
    inertia_diameter: Linear | None = None
    #: The segment's Poisson ratio (``poisson_ratio``): App. C's C.20 beside the model's C.21 (nu = 1/2).
    poisson_ratio: float = 0.5

    @property
    def added_mass_diameter(self) -> Linear:
        """D_m of the added mass C_a rho_w pi D_m^2 / 4 and the waves' inertia (derivation.loads)."""
        return self.inertia_diameter if self.inertia_diameter is not None else self.hydrodynamic_diameter

    @property
    def structurally_damped(self) -> bool:
        return self.damping_translational > 0.0 or self.damping_rotational > 0.0

    @property
    def length(self) -> float:
        return self.s1 - self.s0

    @property
    def isotropic(self) -> bool:
        return self.EI_xi == self.EI_eta

    @property
    def varies(self) -> tuple[str, ...]:
        """Names of the properties that vary within the segment."""
        props = {"EA": self.EA, "EI_xi": self.EI_xi, "EI_eta": self.EI_eta, "GI_p": self.GI_p,
                 "outer_diameter": self.outer_diameter, "mass_per_length": self.mass_per_length,
                 "hydrodynamic_diameter": self.hydrodynamic_diameter}
        return tuple(k for k, v in props.items() if not v.uniform)

    @property
    def bending_free(self) -> bool:
        """EI = 0 on the whole segment (a cable)."""
        return max(self.EI_xi.start, self.EI_xi.end) == 0.0


@dataclasses.dataclass(frozen=True)
class Contents:
    """Internal fluid: density (kg/m^3), flow speed c (m/s), overpressure p (Pa), h_i (m)."""

    density: float
    flow_speed: float
    overpressure: float
    free_surface_elevation: float


@dataclasses.dataclass(frozen=True)
class Current:
    """A horizontal current: speed (m/s) against depth below the surface (m), one direction (rad)."""

    direction: float
    depths: tuple
    speeds: tuple

    @property
    def is_zero(self) -> bool:
        return not any(self.speeds)

    @property
    def sheared(self) -> bool:
        return len(set(self.speeds)) > 1


@dataclasses.dataclass(frozen=True)
class Waves:
    """A sea state (``[environment.waves]``; SI units, radians): one regular linear wave, or an
    irregular sea from a spectrum as a seeded sum of components (:mod:`analysis.waves`).

    Attributes
    ----------
    kind : str
        ``"regular"`` or ``"irregular"``.
    direction : float
        Direction the waves travel towards, from x towards z (rad); the mean direction of a spread sea.
    stretching : str
        ``"wheeler"`` or ``"vertical"``: how the kinematics reach above the mean level.
    height, period, phase : float or None
        Regular: wave height H (m), period T (s), phase (rad) of eta = (H/2) cos(k.x - omega t + phase).
    spectrum : str or None
        Irregular: ``"jonswap"``.
    Hs, Tp, gamma : float or None
        Irregular: significant wave height (m), peak period (s), peak enhancement factor.
    spreading : float or None
        Irregular: the exponent s of the cos-2s directional spreading; None: long-crested.
    seed : int or None
        Irregular: the random phases', frequencies' and directions' seed.
    components : int or None
        Irregular: the number of components N.
    band : (float, float) or None
        Irregular: the angular-frequency band [omega_lo, omega_hi] (rad/s) the components cover.
    loads_on_riser : bool
        False: the sea moves the ``[vessel]`` only; no wave loads act on the riser.
    ramp : float or None
        Time (s) over which ``riser simulate`` ramps the waves' kinematics in (the motions'
        smoothstep, :func:`analysis.motions.ramp`); None: one period (T, or Tp).
    """

    kind: str
    direction: float
    stretching: str
    height: float | None = None
    period: float | None = None
    phase: float | None = None
    spectrum: str | None = None
    Hs: float | None = None
    Tp: float | None = None
    gamma: float | None = None
    spreading: float | None = None
    seed: int | None = None
    components: int | None = None
    band: tuple | None = None
    loads_on_riser: bool = True
    ramp: float | None = None


@dataclasses.dataclass(frozen=True)
class Environment:
    """Gravity, water and seabed.  ``medium == "air"``: no water, no buoyancy, no drag."""

    medium: str
    gravity: float                     # m/s^2
    water_depth: float | None          # m
    water_density: float               # kg/m^3 (0 in air)
    bottom_height_above_seabed: float  # m
    current: Current | None
    seabed_stiffness: float | None     # N/m^2
    waves: Waves | None = None         # a sea state (parsed and validated; not yet applied by riser simulate)
    seabed_damping: float = 0.0        # N*s/m^2, vertical, where the riser penetrates (derivation.damping)

    @property
    def in_water(self) -> bool:
        return self.medium == "water"

    @property
    def h_w(self) -> float:
        """Sea surface elevation above the origin (m); +inf-like far above in air is not used."""
        if not self.in_water:
            return 0.0
        return self.water_depth - self.bottom_height_above_seabed

    @property
    def y_seabed(self) -> float | None:
        """Elevation of the seabed (m), None in air."""
        return -self.bottom_height_above_seabed if self.in_water else None


@dataclasses.dataclass(frozen=True)
class EndSpec:
    """The conditions at one end.

    Attributes
    ----------
    which : str
        ``"bottom"`` (s = 0) or ``"top"`` (s = L).
    position : tuple of 3 (float or None)
        Fixed x, y, z (m, vessel offset included) or None where free.
    force : tuple of 3 float
        Applied force on the riser at this end, inertial components (N).
    force_given : tuple of 3 bool
        Whether each force component was given non-zero (used to find over-specified ends).
    force_on : str
        ``"effective"`` or ``"wall"``.
    orientation : str
        ``"clamped"`` or ``"pinned"``.
    phi, theta : float or None
        Prescribed Euler angles of the tangent (rad), None where not given.
    torsion : str
        ``"fixed"`` or ``"free"``.
    psi : float or None
        Prescribed Euler angle psi of the section reference axis (rad).
    moment : tuple of 3 float
        Applied moment on the riser at this end, inertial components (N*m).
    """

    which: str
    position: tuple
    force: tuple
    force_given: tuple
    force_on: str
    orientation: str
    phi: float | None
    theta: float | None
    torsion: str
    psi: float | None
    moment: tuple

    @property
    def end(self) -> str:
        """``"a"`` (s start) or ``"b"`` (s end), as in :func:`solvers.problem.fix_state`."""
        return "a" if self.which == "bottom" else "b"

    @property
    def has_moment(self) -> bool:
        return any(self.moment)


@dataclasses.dataclass(frozen=True)
class OutputSpec:
    points: int
    csv: bool
    plot: bool


@dataclasses.dataclass(frozen=True)
class SolverSpec:
    tol: float
    order: int
    max_nodes: int
    initial_guess: str
    guess_bow: float  # m
    output: OutputSpec


@dataclasses.dataclass(frozen=True)
class ContinuationSpec:
    """The ``[continuation]`` table: follow the solution as one scene value goes from ``start`` to ``to``.

    Attributes
    ----------
    parameter : str
        Canonical key path (:func:`resolve_key_path`), e.g. ``ends.top.force[1]``.
    to : float
        End value, in the parameter's unit (degrees for ``*_deg`` keys).
    start : float or None
        Start value; None: the scene's own value.
    steps : int
    method : str
        ``"arclength"`` or ``"natural"``.
    monitor : str
        One of :data:`MONITOR_OUTPUTS`.
    switch_branch : bool
    """

    parameter: str
    to: float
    start: float | None
    steps: int
    method: str
    monitor: str
    switch_branch: bool


@dataclasses.dataclass(frozen=True)
class Harmonic:
    """One harmonic of a prescribed end motion: amplitude * sin(2 pi t / period + phase).

    Attributes
    ----------
    dof : str
        One of :data:`analysis.schema.MOTION_DOFS`.
    amplitude : float
        m (surge, heave, sway) or rad (roll, yaw, pitch).
    period : float
        s.
    phase : float
        rad.
    """

    dof: str
    amplitude: float
    period: float
    phase: float = 0.0


@dataclasses.dataclass(frozen=True)
class MotionSpec:
    """A prescribed motion of one end: harmonics plus a time series, times a ramp (SI, radians).

    Attributes
    ----------
    harmonics : tuple of Harmonic
    series_times : tuple of float
        Times (s) of the time series, increasing; empty when there is none.
    series : tuple of (dof, tuple of float)
        Values at ``series_times`` (m or rad), one pair per column (hashable, as the scene is).
    ramp : float
        Ramp-in time (s); 0: none.
    source : str
        The time-series file as the scene names it ("" when none).
    reference_point : tuple of 3 float or None
        The point (m, inertial x, y, z; a top's vessel offset included) about which the
        rotations act; None: the end's own position (rotations then do not translate it).
    heading : float
        The axes the dofs are given in (rad): turned by ``heading`` about the vertical from x towards
        z, a vessel's axes (surge along its bow (cos h, 0, sin h), heave along y, sway along
        (-sin h, 0, cos h), roll, yaw, pitch about them; :class:`analysis.motions.EndMotion` turns
        them into the scene's exactly); 0: the scene's axes, as a prescribed motion's.
    """

    harmonics: tuple = ()
    series_times: tuple = ()
    series: tuple = ()
    ramp: float = 0.0
    source: str = ""
    reference_point: tuple | None = None
    heading: float = 0.0

    @property
    def dofs(self) -> tuple[str, ...]:
        """The dofs that move (amplitude > 0 or a series column), in the axes of ``heading``."""
        names = {h.dof for h in self.harmonics if h.amplitude > 0.0} | {dof for dof, _ in self.series}
        return tuple(sorted(names))

    def column(self, dof: str) -> tuple | None:
        """The time-series values of ``dof``, or None."""
        return dict(self.series).get(dof)

    @property
    def slowest_period(self) -> float | None:
        periods = [h.period for h in self.harmonics if h.amplitude > 0.0]
        return max(periods) if periods else None


@dataclasses.dataclass(frozen=True)
class DynamicsSpec:
    """The ``[dynamics]`` table: what `riser simulate` integrates and writes (SI units).

    Attributes
    ----------
    duration, output_interval, dt, dt_max : float or None
        s; None: the defaults of :func:`analysis.simulation.simulation_settings` (``dt`` the first
        step, ``dt_max`` the longest).
    tol : float
        Local time-error tolerance (relative to each state's scale).
    rho_inf : float
        Generalised-alpha spectral radius, 0..1.
    order : int
        Collocation order in s.
    max_interval : float or None
        m: the longest interval of the dynamic solve's mesh (the statics' longer ones cut into
        equal ones); None: not given, L / 50 (:func:`analysis.simulation.simulation_settings`).
    max_steps : int
    curvature_at : tuple of float
        Arc lengths (m) of the curvature channels.
    touchdown_band : float or None
        Half-width (m) of the mesh's band about the static touchdown (:mod:`analysis.touchdown_zone`);
        None: the default from the ends' excursion; 0: none.
    top_motion, bottom_motion : MotionSpec or None
    """

    duration: float | None = None
    tol: float = 1e-4
    rho_inf: float = 0.5
    output_interval: float | None = None
    dt: float | None = None
    dt_max: float | None = None
    order: int = 4
    max_interval: float | None = None
    max_steps: int = 1_000_000
    curvature_at: tuple = ()
    touchdown_band: float | None = None
    top_motion: MotionSpec | None = None
    bottom_motion: MotionSpec | None = None

    def motion(self, which: str) -> MotionSpec | None:
        """The motion of the end ``which`` ("bottom" or "top")."""
        return self.top_motion if which == "top" else self.bottom_motion


@dataclasses.dataclass(frozen=True)
class Vessel:
    """The ``[vessel]`` table (SI, radians): the vessel an end hangs from and its RAOs (:mod:`analysis.raos`).

    Attributes
    ----------
    rao_file : str
        The RAO CSV file as the scene names it.
    table : analysis.raos.RaoTable
        Its RAOs.
    origin : tuple of 3 float
        The RAO origin (m, scene axes; a carried top's vessel offset included).
    heading : float
        Direction of the bow from x towards z (rad).
    end : str
        ``"top"`` or ``"bottom"``: the end it carries.
    ramp : float
        Ramp-in time of the motion (s).
    motion : MotionSpec or None
        The end's rigid-body motion in the scene's sea state (:func:`analysis.raos.vessel_motion_spec`);
        None without ``[environment.waves]`` (the vessel then stays still).
    """

    rao_file: str
    table: Any
    origin: tuple
    heading: float
    end: str
    ramp: float
    motion: "MotionSpec | None" = None


@dataclasses.dataclass(frozen=True)
class Scene:
    """A validated scene (SI units, radians).

    ``raw`` is the parsed TOML the scene was read from (not compared, not
    hashed): a scene value named by its key path is changed there and the
    scene read again (:func:`analysis.reader.scene_with_value`), so that every
    changed value passes the validation of the file's own.  ``plan_turn``: the
    turn about the vertical (deg) an analysis solved it in (:mod:`analysis.plan_turn`).
    """

    path: str
    name: str
    description: str
    segments: tuple
    contents: Contents
    environment: Environment
    bottom: EndSpec
    top: EndSpec
    solver: SolverSpec
    continuation: "ContinuationSpec | None" = None
    dynamics: DynamicsSpec = dataclasses.field(default_factory=DynamicsSpec)
    vessel: Vessel | None = None
    raw: Mapping[str, Any] = dataclasses.field(default_factory=dict, compare=False, repr=False)
    #: The turn about the vertical (deg, from x towards z) the analysis applied (:mod:`analysis.plan_turn`):
    #: 0 as read; b so that a riser running nearer z than x runs along x; its outputs are turned back.
    plan_turn: float = 0.0

    @property
    def length(self) -> float:
        """Total unstretched length L (m)."""
        return self.segments[-1].s1

    @property
    def ends(self) -> tuple[EndSpec, EndSpec]:
        return (self.bottom, self.top)

    @property
    def cable(self) -> bool:
        """EI = 0 on every segment."""
        return all(seg.bending_free for seg in self.segments)


def require_scene(value: Any, caller: str) -> None:
    """A one-line TypeError when ``value`` is not a :class:`Scene` (e.g. the path of a scene file given
    where the scene read from it belongs), instead of an AttributeError deep in the analysis."""
    if not isinstance(value, Scene):
        hint = ": read the file first, analysis.load_scene(path)" if isinstance(value, (str, os.PathLike)) else ""
        raise TypeError(f"{caller}: expected a Scene{hint}; got {type(value).__name__} {value!r:.60}")
