"""Scenes of the wave cases, read by the code ``riser`` reads them with (:func:`analysis.parse_scene`).

* :func:`cylinder_text` -- a very stiff vertical cylinder (EA = EI = 1e12 N, N m^2: a rigid column) fixed
  at the seabed and at a top above any crest, in a regular wave of ``[environment.waves]``;
  :func:`cylinder_points` are points on it (the straight line between its fixed ends).
* :func:`irregular_text` -- a JONSWAP sea (a riser is there only because a scene needs one).
* :func:`submerged_riser_text` -- a short top-tensioned riser clamped on the seabed with its top 5 m
  under the mean level (rigid, or flexible with a surging top), in a small regular wave or a calm
  sea, with or without a current: the time-domain cases of ``riser simulate``'s wave loads.

All are planar scenes with the bottom on the seabed (h_w = water depth).
"""
from __future__ import annotations

import functools

import numpy as np

import analysis

#: The cylinder and its wave (SI): diameter D, C_D, C_a (C_M = 1 + C_a = 2), water density.
CYLINDER = dict(D=1.0, C_D=1.2, C_a=1.0, rho=1025.0)
#: The regular waves of the Morison cases: depth h (m), height H (m), period T (s), phase (deg).
#: Intermediate depth (k h = 4.0) and shallow (k h = 0.68) water, each well below Miche's limit.
MORISON_WAVES = {"intermediate": dict(h=100.0, H=6.0, T=10.0, phase_deg=30.0),
                 "shallow": dict(h=20.0, H=2.0, T=14.0, phase_deg=-50.0)}
#: The JONSWAP sea of the irregular-sea cases (SI): 1000 components over the default band
#: [0.5, 3] omega_p, so that a Welch bin of 1/256 Hz (2 pi / 256 = 0.0245 rad/s) holds about 16.
SEA = dict(h=200.0, Hs=4.0, Tp=10.0, gamma=3.3, components=1000, seed=20261224)


def fixed_ends_text(top_y: float) -> str:
    """TOML of both ends fixed on the vertical through the origin, the top at elevation ``top_y`` (m)."""
    return f"""[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = 0.0
y = {top_y!r}
z = 0.0
"""


def cylinder_text(h: float, H: float, T: float, phase_deg: float, stretching: str) -> str:
    """Scene TOML of the stiff vertical cylinder in a regular wave (module docstring)."""
    c = CYLINDER
    top = h + 2.0 * H
    return f"""
[riser]
name = "stiff_cylinder_regular_wave"
[[segments]]
length = {top!r}
EA = 1.0e12
EI = 1.0e12
outer_diameter = {c['D']!r}
mass_per_length = 800.0
C_Dn = {c['C_D']!r}
C_a = {c['C_a']!r}
[environment]
water_depth = {h!r}
water_density = {c['rho']!r}
[environment.waves]
height = {H!r}
period = {T!r}
phase_deg = {phase_deg!r}
stretching = "{stretching}"
""" + fixed_ends_text(top)


def cylinder_points(scene, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(points (3, P), unit tangents (3, P)) at elevations ``y`` on the straight line between the
    scene's fixed ends (the rigid cylinder)."""
    bottom = np.array(scene.bottom.position, dtype=float)
    top = np.array(scene.top.position, dtype=float)
    axis = (top - bottom) / np.linalg.norm(top - bottom)
    points = bottom[:, None] + axis[:, None] * ((np.asarray(y) - bottom[1]) / axis[1])[None, :]
    return points, np.repeat(axis[:, None], points.shape[1], axis=1)


def irregular_text(seed: int = SEA["seed"], spreading: float | None = None) -> str:
    """Scene TOML of the JONSWAP sea of :data:`SEA` (a spread sea with ``spreading``)."""
    s = SEA
    spread = "" if spreading is None else f"spreading = {spreading!r}\n"
    return f"""
[riser]
name = "jonswap_sea"
[[segments]]
length = 210.0
EA = 1.0e10
EI = 1.0e8
outer_diameter = 0.5
mass_per_length = 200.0
[environment]
water_depth = {s['h']!r}
[environment.waves]
spectrum = "jonswap"
Hs = {s['Hs']!r}
Tp = {s['Tp']!r}
gamma = {s['gamma']!r}
components = {s['components']!r}
seed = {seed!r}
{spread}""" + fixed_ends_text(210.0)


@functools.lru_cache(maxsize=8)
def sea_components(seed: int = SEA["seed"], spreading: float | None = None):
    """:func:`analysis.wave_components` of :func:`irregular_text`'s scene (cached per process)."""
    return analysis.wave_components(analysis.parse_scene(irregular_text(seed, spreading), "jonswap_sea.toml"))



#: The submerged riser of the time-domain cases (SI): water depth h, the top's depth below the mean
#: level, a small regular wave (H, T, phase), the top tension, the time-error tolerance of the runs
#: (their error in the end forces falls with it: the docstring of verification.cases.waves_time).  The top
#: stays below the deepest trough (5 m > H/2), so the whole riser is always wet and, with vertical
#: stretching, sees the linear kinematics (zeta' = zeta below the mean level) the closed form integrates.
SUBMERGED = dict(h=30.0, top_depth=5.0, H=2.0, T=6.0, phase_deg=20.0, tension=1.0e5, tol=1.0e-5)
#: The rigid column (EA = EI = 1e12: deflection ~1e-7 m under the wave) and a flexible riser of the
#: same geometry for the calm-sea case (EI = 1e7 N m^2, EA = 1e9 N: it sways under its surging top).
RIGID = dict(EA=1.0e12, EI=1.0e12)
FLEXIBLE = dict(EA=1.0e9, EI=1.0e7)


def _column_text(length: float, rigidity: dict, C_D: float, depth: float) -> str:
    """The [[segments]] and [environment] TOML of the time-domain cases' column of :data:`CYLINDER`."""
    c = CYLINDER
    return f"""[[segments]]
length = {length!r}
EA = {rigidity['EA']!r}
EI = {rigidity['EI']!r}
outer_diameter = {c['D']!r}
mass_per_length = 800.0
C_Dn = {C_D!r}
C_a = {c['C_a']!r}

[environment]
water_depth = {depth!r}
water_density = {c['rho']!r}
"""


def submerged_riser_text(H: float | None = SUBMERGED["H"], C_D: float = CYLINDER["C_D"],
                         current: tuple[float, float] | None = None, rigidity: dict = RIGID,
                         surge: float | None = None, tensioned: bool = True, stretching: str = "vertical",
                         top_depth: float = SUBMERGED["top_depth"], name: str = "submerged_riser_regular_wave") -> str:
    """Scene TOML of a short top-tensioned riser from the seabed to :data:`SUBMERGED`'s depth below
    the mean level, clamped (vertical) at both ends.

    Parameters
    ----------
    H : float or None
        Height (m) of the regular wave of :data:`SUBMERGED` (0: a calm sea); None: no waves table.
    C_D : float
        Normal drag coefficient (0: the inertia alone).
    current : (float, float) or None
        A sheared current along x, (speed at the surface, speed at the seabed) in m/s.
    rigidity : dict
        EA (N), EI (N m^2): :data:`RIGID` or :data:`FLEXIBLE`.
    surge : float or None
        Amplitude (m) of a surge of the top at the wave's period, ramped in over one period.
    stretching : str
        ``"vertical"`` (the linear kinematics under the mean level) or ``"wheeler"``.
    tensioned : bool
        The top's y free under the tension (a tensioner); False: fixed at its elevation (a top that
        surges needs that: with its y free under a force the time integrator stops within 0.1 s,
        measured, with or without waves).
    top_depth : float
        The top's depth below the mean level (m; negative: above it, through the surface).
    name : str
        The scene's name.
    """
    c, s = CYLINDER, SUBMERGED
    top = s["h"] - top_depth
    flow = "" if current is None else (f"\n[environment.current]\nprofile = [[0.0, {current[0]!r}], "
                                       f"[{s['h']!r}, {current[1]!r}]]\n")
    sea = "" if H is None else f"""
[environment.waves]
height = {H!r}
period = {s['T']!r}
phase_deg = {s['phase_deg']!r}
stretching = "{stretching}"
"""
    top_y = f'"free"\nforce = [0.0, {s["tension"]!r}, 0.0]' if tensioned else repr(top)
    motion = "" if surge is None else f"""
[dynamics.top_motion]
ramp = {s['T']!r}

[[dynamics.top_motion.harmonics]]
dof = "surge"
amplitude = {surge!r}
period = {s['T']!r}
"""
    return f"""
[riser]
name = "{name}"

{_column_text(top, rigidity, C_D, s['h'])}{flow}{sea}
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
orientation = "clamped"
phi_deg = 90.0

[ends.top]
x = 0.0
y = {top_y}
z = 0.0
orientation = "clamped"
phi_deg = 90.0

[dynamics]
duration = {3.0 * s['T']!r}
output_interval = {s['T'] / 60.0!r}
tol = {s['tol']!r}
{motion}"""


#: The surface-piercing riser of the time-domain cases (SI): the rigid column of :data:`RIGID` from the
#: seabed in h = 30 m to ``top_above`` m above the mean level, through the surface, in a regular wave
#: of height H and period T (k h = 3.4) whose crest (H/2 = 1.5 m) and trough both stay below the top
#: and above the seabed: the splash zone of a top-tensioned riser hanging from a platform.
#: The water, the wave's period and phase, the tension and the time tolerance are :data:`SUBMERGED`'s.
PIERCING = {**SUBMERGED, "top_depth": -4.0, "top_above": 4.0, "H": 3.0}


def piercing_riser_text(C_D: float = CYLINDER["C_D"], stretching: str = "wheeler", H: float = PIERCING["H"]) -> str:
    """Scene TOML of :data:`PIERCING`'s rigid riser through the surface: :func:`submerged_riser_text`'s
    riser (clamped vertical on the seabed, its top clamped vertical with y free under the tension,
    3 wave periods of simulation) with its top ``top_above`` m above the mean level."""
    return submerged_riser_text(H=H, C_D=C_D, stretching=stretching, top_depth=-PIERCING["top_above"],
                                name="surface_piercing_riser_regular_wave")
