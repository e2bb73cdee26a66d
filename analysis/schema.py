"""The scene format: every key of a scene file, its kind, SI unit, default and range rule.

The tables below are the single description of the format: the reader
(:mod:`analysis.reader`) validates against them, key paths
(:mod:`analysis.keypaths`) walk them, and ``scenes/README.md`` documents them
key by key.  Angles are given in degrees (keys ending in ``_deg``); everything
else is SI.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Sequence


#: Marks a key that must be given.
REQUIRED = object()


#: The value that leaves a position component free.
FREE = "free"


#: Default Poisson ratio for GI_p = (EI_xi + EI_eta) / (2 (1 + nu)) (steel, 0.3).
DEFAULT_POISSON = 0.3


STANDARD_GRAVITY = 9.80665  # m/s^2


SEAWATER_DENSITY = 1025.0  # kg/m^3


#: The largest magnitude a value of each SI unit may have: beyond these no riser,
#: mooring or pipe is built (a length of 100 km, a 1000 GN force, a rigidity of a
#: 10 m-diameter steel tube ~1e14 N m^2, ten times the densest metal, a flow at
#: the speed of sound in steel), so a larger value is a unit slip or a typo; the
#: reader refuses it naming the key instead of letting the solver overflow.
MAGNITUDE_LIMITS = {
    "m": 1.0e5, "N": 1.0e12, "N*m": 1.0e12, "N*m^2": 1.0e15, "N/m": 1.0e7, "N/m^2": 1.0e12, "Pa": 1.0e13,
    "kg/m": 1.0e6, "kg/m^3": 2.5e5, "m/s": 6.0e3, "m/s^2": 1.0e3,
    # damping per length: critical damping 2 m omega of the heaviest line (1e6 kg/m) at 1000 rad/s
    # is 2e9 N s/m^2; a rotational coefficient that of a 10 m pipe's rotary inertia (~1e7 kg m) likewise
    "N*s/m^2": 1.0e10, "N*s": 1.0e10,
    # an angle of a thousand turns: an end twisted that far is beyond any riser's torsion
    "deg": 3.6e5,
}
#: The largest diameter (m) a key ending in ``diameter`` may have: beyond any riser, pipe or buoyancy
#: module (the largest offshore tubulars, monopiles, reach about 11 m), so that a diameter given in
#: millimetres (273 for a 10.75 in pipe) is refused naming the key; the length limit of
#: MAGNITUDE_LIMITS lets it through, and a 273 m "pipe" only shows as a strain far beyond the model's.
DIAMETER_LIMIT_M = 20.0
#: The range of ``environment.water_density`` (kg/m^3): fresh water 1000, sea water 1020-1030, the
#: densest brines (the Dead Sea, seabed brine pools) about 1300; a density in t/m^3 or g/cm^3 (1.025)
#: is refused naming the key rather than leaving a riser that weighs as in air.
WATER_DENSITY_RANGE = (900.0, 1300.0)


@dataclasses.dataclass(frozen=True)
class Key:
    """One key of the scene format.

    Attributes
    ----------
    name : str
        The TOML key.
    kind : str
        ``number``, ``integer``, ``text``, ``choice``, ``bool``, ``position``
        (a number or ``"free"``), ``vector2``/``vector3`` (lists of numbers),
        ``taper`` (a number, or ``[start, end]`` for a linear variation along the
        segment), ``pairs`` (a list of ``[a, b]`` number pairs), ``table``,
        ``tables`` (an array of tables), ``numbers`` (a list of numbers).
    unit : str
        SI unit (``deg`` for angles), for messages and the README.
    default : object
        :data:`REQUIRED`, or the value when absent (``None``: absent stays None).
    rule : str
        Range rule: ``positive``, ``nonnegative``, ``fraction`` (0 < v <= 1),
        ``poisson`` (-1 < v <= 0.5), ``theta`` (|v| < 90 deg), or ``""``.
    choices : tuple of str
        The allowed strings of a ``choice``.
    keys : tuple of Key
        The keys of a ``table`` or of each table of ``tables``.
    doc : str
        What it means (shown in "missing" messages).
    """

    name: str
    kind: str
    unit: str = "1"
    default: Any = None
    rule: str = ""
    choices: tuple = ()
    keys: tuple = ()
    doc: str = ""


def _k(name, kind, unit="1", default=None, rule="", doc="", choices=(), keys=()):
    return Key(name, kind, unit, default, rule, tuple(choices), tuple(keys), doc)


SECTION_PART_KEYS = (
    _k("shape", "choice", default=REQUIRED, choices=("annulus", "rectangle"), doc="shape of the part"),
    _k("E", "number", "Pa", REQUIRED, "positive", "Young's modulus of the part"),
    _k("G", "number", "Pa", None, "positive", "shear modulus (default E / (2 (1 + poisson_ratio)))"),
    _k("density", "number", "kg/m^3", 0.0, "nonnegative", "density of the part (for the mass per length)"),
    _k("center", "vector2", "m", (0.0, 0.0), doc="[X, Y] of the part's centre in the section axes"),
    _k("outer_diameter", "number", "m", None, "positive", "annulus outer diameter"),
    _k("inner_diameter", "number", "m", 0.0, "nonnegative", "annulus inner diameter"),
    _k("width", "number", "m", None, "positive", "rectangle width along X"),
    _k("height", "number", "m", None, "positive", "rectangle height along Y"),
)


BUOYANCY_KEYS = (
    _k("outer_diameter", "number", "m", REQUIRED, "positive", "outer diameter of the buoyancy modules"),
    _k("mass_per_length", "number", "kg/m", REQUIRED, "nonnegative",
       "mass of module material per metre of covered riser, in air"),
    _k("coverage", "number", "1", 1.0, "fraction", "fraction of the segment length covered by modules"),
)


DAMPING_KEYS = (
    _k("translational", "number", "N*s/m^2", 0.0, "nonnegative",
       "structural damping force per length per unit velocity: Delta = -c v (II.1)"),
    _k("rotational", "number", "N*s", 0.0, "nonnegative",
       "structural damping moment per length per unit angular velocity: Theta = -c omega (II.2)"),
)


SEGMENT_KEYS = (
    _k("name", "text", doc="label for messages and plots"),
    _k("length", "number", "m", REQUIRED, "positive", "unstretched length of the segment"),
    _k("EA", "taper", "N", None, "positive", "extensional rigidity"),
    _k("EI", "taper", "N*m^2", None, "nonnegative", "bending rigidity of an isotropic section"),
    _k("EI_xi", "taper", "N*m^2", None, "nonnegative", "maximum principal bending rigidity"),
    _k("EI_eta", "taper", "N*m^2", None, "nonnegative", "minimum principal bending rigidity"),
    _k("principal_axis_angle_deg", "number", "deg", None, "",
       "angle from the section reference axis X to the principal axis xi"),
    _k("GI_p", "taper", "N*m^2", None, "positive", "torsional rigidity"),
    _k("poisson_ratio", "number", "1", DEFAULT_POISSON, "poisson", "for the default GI_p and G"),
    _k("outer_diameter", "taper", "m", REQUIRED, "positive", "outer diameter of the riser tube(s)"),
    _k("inner_diameter", "number", "m", 0.0, "nonnegative", "bore diameter (0: solid)"),
    _k("mass_per_length", "taper", "kg/m", None, "positive", "mass per length in air, empty"),
    _k("weight_per_length", "taper", "N/m", None, "positive", "weight per length in air, empty"),
    _k("section", "tables", keys=SECTION_PART_KEYS, doc="parts of the cross-section (App. A)"),
    _k("buoyancy", "table", keys=BUOYANCY_KEYS, doc="buoyancy modules on this segment"),
    _k("hydrodynamic_diameter", "taper", "m", None, "positive", "diameter for drag (and added mass when given)"),
    _k("C_Dn", "number", "1", 1.0, "nonnegative", "normal drag coefficient"),
    _k("C_Dt", "number", "1", 0.0, "nonnegative", "tangential drag coefficient"),
    _k("C_a", "number", "1", 1.0, "nonnegative", "normal added-mass coefficient"),
    _k("damping", "table", keys=DAMPING_KEYS, doc="structural damping of this segment (dynamics)"),
)


CURRENT_KEYS = (
    _k("direction_deg", "number", "deg", 0.0, doc="direction the current flows to, from x towards z"),
    _k("profile", "pairs", "m, m/s", REQUIRED, doc="[depth, speed] pairs, depth below the surface"),
)


SEABED_KEYS = (
    _k("stiffness", "number", "N/m^2", REQUIRED, "positive",
       "contact stiffness: upward force per metre of riser per metre of penetration"),
    _k("damping", "number", "N*s/m^2", 0.0, "nonnegative",
       "contact damping: vertical force per metre of penetrating riser per m/s of its vertical velocity"),
)


#: The wave spectra of an irregular sea (analysis.waves).
WAVE_SPECTRA = ("jonswap",)


WAVES_KEYS = (
    _k("height", "number", "m", None, "nonnegative", "regular wave: height H, crest to trough (0: a calm sea)"),
    _k("period", "number", "s", None, "positive", "regular wave: period T"),
    _k("phase_deg", "number", "deg", None, doc="regular wave: phase of eta = (H/2) cos(k.x - omega t + phase)"),
    _k("direction_deg", "number", "deg", 0.0, doc="direction the waves travel towards, from x towards z"),
    _k("spectrum", "choice", default=None, choices=WAVE_SPECTRA, doc="irregular sea: its spectrum"),
    _k("Hs", "number", "m", None, "positive", "irregular sea: significant wave height H_s = 4 sqrt(m0)"),
    _k("Tp", "number", "s", None, "positive", "irregular sea: peak period"),
    _k("gamma", "number", "1", None, "", "irregular sea: JONSWAP peak enhancement factor, in [1, 7]"),
    _k("spreading", "number", "1", None, "positive", "irregular sea: exponent s of the cos-2s spreading"),
    # NumPy's default_rng takes seeds >= 0 only
    _k("seed", "integer", "1", None, "nonnegative", "irregular sea: seed of the random phases, frequencies, directions"),
    _k("components", "integer", "1", None, "positive", "irregular sea: number of components"),
    _k("band", "vector2", "rad/s", None, doc="irregular sea: [omega_lo, omega_hi] the components cover"),
    _k("stretching", "choice", default="wheeler", choices=("wheeler", "vertical"),
       doc="how the kinematics reach above the mean water level"),
    _k("loads_on_riser", "bool", default=True,
       doc="false: the sea moves the [vessel] only, no wave loads on the riser"),
    _k("ramp", "number", "s", None, "nonnegative",
       "riser simulate: the waves' velocity and acceleration are multiplied by 10 u^3 - 15 u^4 + 6 u^5 "
       "(u = t / ramp) over the first ramp seconds; default one period (T, or Tp)"),
)


ENVIRONMENT_KEYS = (
    _k("medium", "choice", default="water", choices=("water", "air"), doc="what surrounds the riser"),
    _k("gravity", "number", "m/s^2", STANDARD_GRAVITY, "positive", "acceleration of gravity"),
    _k("water_depth", "number", "m", None, "positive", "depth of the flat seabed below the sea surface"),
    _k("water_density", "number", "kg/m^3", SEAWATER_DENSITY, "positive", "sea water density"),
    _k("bottom_height_above_seabed", "number", "m", 0.0, "nonnegative",
       "height of the bottom end (the origin) above the seabed"),
    _k("current", "table", keys=CURRENT_KEYS, doc="steady current profile"),
    _k("seabed", "table", keys=SEABED_KEYS, doc="seabed contact"),
    _k("waves", "table", keys=WAVES_KEYS, doc="sea state: a regular wave or an irregular sea"),
)


CONTENTS_KEYS = (
    _k("density", "number", "kg/m^3", 0.0, "nonnegative", "density of the internal fluid"),
    _k("flow_speed", "number", "m/s", 0.0, doc="mean internal flow speed c, positive towards the top end"),
    _k("overpressure", "number", "Pa", 0.0, doc="internal pressure above the gravity head, p"),
    _k("free_surface_elevation", "number", "m", None, doc="h_i of p_i' = rho_i g (h_i - y)"),
)


def _end_keys(which: str) -> tuple:
    """Keys of ``[ends.bottom]`` / ``[ends.top]`` (the bottom defaults to the origin)."""
    position_default = 0.0 if which == "bottom" else REQUIRED
    keys = [
        _k("x", "position", "m", position_default, doc="x of the end, or \"free\""),
        _k("y", "position", "m", position_default, doc="y of the end, or \"free\""),
        _k("z", "position", "m", position_default, doc="z of the end, or \"free\""),
        _k("force", "vector3", "N", None, doc="applied force [F_x, F_y, F_z] on the riser at this end"),
        _k("force_on", "choice", default="effective", choices=("effective", "wall"),
           doc="whether the applied force is on the effective section or on the pipe wall only"),
        _k("orientation", "choice", default="pinned", choices=("clamped", "pinned"),
           doc="clamped: tangent prescribed by phi_deg, theta_deg; pinned: bending moment prescribed"),
        _k("phi_deg", "number", "deg", None, doc="Euler angle phi of the end (clamped)"),
        _k("theta_deg", "number", "deg", None, "theta", doc="Euler angle theta of the end (clamped)"),
        _k("torsion", "choice", default="fixed" if which == "bottom" else "free", choices=("fixed", "free"),
           doc="fixed: psi prescribed; free: torque prescribed"),
        _k("psi_deg", "number", "deg", None, doc="Euler angle psi of the section reference axis (torsion fixed)"),
        _k("moment", "vector3", "N*m", None, doc="applied moment [M_x, M_y, M_z] on the riser at this end"),
    ]
    if which == "top":
        keys.append(_k("vessel_offset", "vector2", "m", (0.0, 0.0),
                       doc="[dx, dz] horizontal offset of the vessel added to the fixed x, z"))
    return tuple(keys)


ENDS_KEYS = (
    _k("bottom", "table", default=REQUIRED, keys=_end_keys("bottom"), doc="the end at s = 0 (the origin)"),
    _k("top", "table", default=REQUIRED, keys=_end_keys("top"), doc="the end at s = L"),
)


OUTPUT_KEYS = (
    _k("points", "integer", "1", 401, "positive", "number of points of the profiles CSV"),
    _k("csv", "bool", default=True, doc="write profiles.csv"),
    _k("plot", "bool", default=True, doc="write profiles.png"),
)


SOLVER_KEYS = (
    _k("tol", "number", "1", 1e-6, "tolerance", "collocation tolerance"),
    _k("order", "integer", "1", 6, "positive", "collocation order (even: 4, 6, 8)"),
    _k("max_nodes", "integer", "1", 20000, "positive", "largest mesh the solver may use"),
    _k("initial_guess", "choice", default="auto", choices=("auto", "straight", "catenary"),
       doc="where Newton starts"),
    _k("guess_bow", "number", "m", 0.0, doc="amplitude of a half-sine bow added to the initial guess"),
    _k("output", "table", keys=OUTPUT_KEYS, doc="what `riser solve` writes"),
)


#: Monitored outputs of a continuation step (:func:`analysis.continuation.step_outputs`).
MONITOR_OUTPUTS = (
    "lateral_deflection_m", "top_T_N", "bottom_T_N", "top_P_N", "bottom_P_N", "max_T_N", "min_T_N",
    "top_from_vertical_deg", "bottom_from_vertical_deg", "top_x_m", "top_y_m", "top_z_m",
    "max_curvature_per_m", "max_bending_moment_Nm", "touchdown_s_m",
)


#: Units of the monitored outputs (:data:`MONITOR_OUTPUTS`).
OUTPUT_UNITS = {
    "lateral_deflection_m": "m", "top_T_N": "N", "bottom_T_N": "N", "top_P_N": "N", "bottom_P_N": "N",
    "max_T_N": "N", "min_T_N": "N", "top_from_vertical_deg": "deg", "bottom_from_vertical_deg": "deg",
    "top_x_m": "m", "top_y_m": "m", "top_z_m": "m", "max_curvature_per_m": "rad/m",
    "max_bending_moment_Nm": "N*m", "touchdown_s_m": "m",
}


CONTINUATION_KEYS = (
    _k("parameter", "text", default=REQUIRED, doc="key path of the scene value followed, e.g. ends.top.force.y"),
    _k("to", "number", default=REQUIRED, doc="the value the continuation goes to (unit of the parameter)"),
    _k("from", "number", default=None, doc="start value (default: the scene's own value)"),
    _k("steps", "integer", "1", 20, "positive", "number of steps over the range (arclength: about)"),
    _k("method", "choice", default="arclength", choices=("arclength", "natural"),
       doc="pseudo-arclength (passes folds) or natural-parameter continuation"),
    _k("monitor", "choice", default="top_T_N", choices=MONITOR_OUTPUTS,
       doc="the output plotted against the parameter and shown in the progress lines"),
    _k("switch_branch", "bool", default=False,
       doc="at the first bifurcation, follow the branch that bifurcates (arclength only)"),
)


#: Degrees of freedom of a prescribed end motion: translations along x (surge), y (heave, up) and
#: z (sway), rotations about x (roll), y (yaw) and z (pitch), in the inertial axes of the scene.
MOTION_DOFS = ("surge", "heave", "sway", "roll", "yaw", "pitch")


HARMONIC_KEYS = (
    _k("dof", "choice", default=REQUIRED, choices=MOTION_DOFS, doc="which motion"),
    _k("amplitude", "number", "m or deg", REQUIRED, "nonnegative",
       "amplitude: m for surge, heave, sway; deg for roll, yaw, pitch"),
    _k("period", "number", "s", REQUIRED, "positive", "period"),
    _k("phase_deg", "number", "deg", 0.0, doc="phase: the motion is amplitude * sin(2 pi t / period + phase)"),
)


MOTION_KEYS = (
    _k("harmonics", "tables", keys=HARMONIC_KEYS, doc="harmonic motions, summed: [[dynamics.top_motion.harmonics]]"),
    _k("time_series", "text", doc="CSV file (relative to the scene file): a column t (s) and columns named by "
                                   "the dofs (m, deg), interpolated by a cubic spline"),
    _k("ramp", "number", "s", 0.0, "nonnegative",
       "the motion is multiplied by 10 u^3 - 15 u^4 + 6 u^5 (u = t / ramp) over the first ramp seconds"),
    _k("reference_point", "vector3", "m", None,
       doc="[x, y, z] of the point the rotations act about (the vessel's motion origin; the top's "
           "vessel_offset is added to it); default the end itself"),
)


DYNAMICS_KEYS = (
    _k("duration", "number", "s", None, "positive", "simulated time (default: `riser simulate --duration`, "
                                                    "else the last row of a motion's time series, "
                                                    "else 10 periods of the slowest motion, else 60 s)"),
    _k("tol", "number", "1", 1e-4, "tolerance",
       "local time-error tolerance per step, relative to each state's scale along the riser"),
    _k("rho_inf", "number", "1", 0.5, "", "spectral radius of the generalised-alpha scheme at infinite step, "
                                           "0 (most dissipative) .. 1 (none)"),
    _k("output_interval", "number", "s", None, "positive",
       "time between written states (default: duration / 500)"),
    _k("dt", "number", "s", None, "positive", "first time step (default: output_interval / 4)"),
    _k("dt_max", "number", "s", None, "positive",
       "longest time step (default: a twentieth of the scene's shortest time scale; none when nothing moves)"),
    _k("order", "integer", "1", 4, "positive", "collocation order in s of the dynamic solve (even: 4, 6, 8)"),
    _k("max_interval", "number", "m", None, "positive",
       "longest mesh interval of the dynamic solve: the statics' longer intervals are cut into equal ones "
       "(default: L / 50, the riser's length over 50, and in the suspended span 1/24 of the transverse "
       "wavelength at the shortest time scale)"),
    _k("max_steps", "integer", "1", 1_000_000, "positive", "largest number of time steps"),
    _k("curvature_at", "numbers", "m", (), doc="arc lengths s at which curvature histories are written"),
    _k("touchdown_band", "number", "m", None, "nonnegative",
       "half-width of the band of short intervals about the static touchdown (default: 8 x the ends' "
       "largest excursion; 0: none)"),
    _k("top_motion", "table", keys=MOTION_KEYS, doc="prescribed motion of the top end"),
    _k("bottom_motion", "table", keys=MOTION_KEYS, doc="prescribed motion of the bottom end"),
)


VESSEL_KEYS = (
    _k("rao_file", "text", default=REQUIRED,
       doc="CSV file of the vessel's RAOs (relative to the scene file; layout in scenes/README.md)"),
    _k("rao_origin", "vector3", "m", REQUIRED,
       doc="[x, y, z] of the RAO origin, the point the RAO translations move and the rotations act "
           "about (the top's vessel_offset is added to it when the vessel carries the top)"),
    _k("heading_deg", "number", "deg", 0.0, doc="direction of the vessel's bow, from x towards z"),
    _k("end", "choice", default="top", choices=("top", "bottom"), doc="the end the vessel carries"),
    _k("ramp", "number", "s", None, "nonnegative",
       "the motion is multiplied by 10 u^3 - 15 u^4 + 6 u^5 (u = t / ramp) over the first ramp seconds "
       "(default: the waves' ramp, so the vessel and the wave loads grow together)"),
)


RISER_KEYS = (
    _k("name", "text", default=REQUIRED, doc="scene name (results/<name>/)"),
    _k("description", "text", default="", doc="free text"),
)


ROOT_KEYS = (
    _k("riser", "table", default=REQUIRED, keys=RISER_KEYS, doc="name of the scene"),
    _k("segments", "tables", default=REQUIRED, keys=SEGMENT_KEYS, doc="the riser, bottom to top"),
    _k("contents", "table", keys=CONTENTS_KEYS, doc="internal fluid"),
    _k("environment", "table", keys=ENVIRONMENT_KEYS, doc="water, current, seabed"),
    _k("ends", "table", default=REQUIRED, keys=ENDS_KEYS, doc="end conditions"),
    _k("solver", "table", keys=SOLVER_KEYS, doc="solver options"),
    _k("continuation", "table", keys=CONTINUATION_KEYS, doc="continuation in one scene parameter"),
    _k("dynamics", "table", keys=DYNAMICS_KEYS, doc="time-domain simulation (`riser simulate`)"),
    _k("vessel", "table", keys=VESSEL_KEYS, doc="the vessel an end hangs from, moving with its RAOs in the waves"),
)


def schema_paths(keys: Sequence[Key] = ROOT_KEYS, prefix: str = "") -> list[str]:
    """Every key path of the format (``segments.EA``, ``ends.top.x`` ...), for docs and tests."""
    out = []
    for key in keys:
        path = f"{prefix}{key.name}"
        out.append(path)
        if key.kind in ("table", "tables"):
            out.extend(schema_paths(key.keys, path + "."))
    return out
