"""Where the example scenes are, for the tests that are parametrised over them (one place)."""
from __future__ import annotations

from pathlib import Path

#: The project root and its scenes.
ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
#: The example scenes and the invalid ones (each of these names its expected error on its second line).
EXAMPLES = sorted(SCENES.glob("*.toml"))
INVALID = sorted((SCENES / "invalid").glob("*.toml"))
EXAMPLE_IDS = [p.stem for p in EXAMPLES]


def scene_file(name: str) -> Path:
    """The example scene ``scenes/<name>.toml``."""
    path = SCENES / f"{name}.toml"
    if not path.is_file():
        raise FileNotFoundError(f"no example scene {name!r}; expected one of {EXAMPLE_IDS}")
    return path


#: A small planar catenary (SI): 120 m of pipe between a pinned anchor at the origin and a pinned
#: hang-off at (80, 80, 0), in water, no seabed; its statics solve in ~0.05 s on 25 nodes.
SMALL = """
[riser]
name = "small_catenary"

[[segments]]
name = "line"
length = 120.0
EA = 1.0e9
EI = 1.0e6
outer_diameter = 0.2
inner_diameter = 0.15
mass_per_length = 60.0
C_Dn = 1.0
C_Dt = 0.01
C_a = 1.0

[environment]
water_depth = 200.0
water_density = 1025.0
gravity = 9.80665

[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
orientation = "pinned"
torsion = "fixed"
psi_deg = 0.0

[ends.top]
x = 80.0
y = {top_y}
z = 0.0
orientation = "pinned"
torsion = "free"
{top_extra}
"""


def top_motion(duration: float, output_interval: float, ramp: float, *harmonics: tuple[str, float, float]) -> str:
    """A [dynamics] table (TOML text) moving the top by ``harmonics`` (dof, amplitude, period), ramped."""
    text = (f"\n[dynamics]\nduration = {duration!r}\noutput_interval = {output_interval!r}\n"
            f"[dynamics.top_motion]\nramp = {ramp!r}\n")
    for dof, amplitude, period in harmonics:
        text += (f"[[dynamics.top_motion.harmonics]]\ndof = \"{dof}\"\namplitude = {amplitude!r}\n"
                 f"period = {period!r}\n")
    return text


#: A light polyester mooring line (submerged weight 127 N/m) from an anchor on the seabed to a
#: fairlead 20 m under the surface: the seabed's stiffness ``k`` (N/m^2), the fairlead's ``top_x``
#: (m), and ``extra`` TOML text (an [environment.current], a [dynamics] table).
POLYESTER_LINE = """
[riser]
name = "polyester_line"
[[segments]]
length = 1900.0
EA = 2.0e8
EI = 0.0
outer_diameter = 0.2
mass_per_length = 45.0
C_Dn = 1.2
C_Dt = 0.01
C_a = 1.0
[environment]
water_depth = 1000.0
[environment.seabed]
stiffness = {k!r}
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = {top_x!r}
y = 980.0
z = 0.0
{extra}"""


#: A chain-wire-chain mooring leg (EI = 0): 800 m of 84 mm chain (140 kg/m, volume-equivalent
#: D 0.151 m) on an elastic seabed, 800 m of 96 mm wire (45 kg/m), 100 m of chain to a fairlead
#: 20 m under the surface of 300 m of water, ``top_x`` (m) from the anchor.
CHAIN_WIRE_CHAIN = """
[riser]
name = "chain_wire_chain"
[[segments]]
name = "ground_chain"
length = 800.0
<chain>
[[segments]]
name = "wire"
length = 800.0
EA = 8.0e8
EI = 0.0
outer_diameter = 0.096
mass_per_length = 45.0
C_Dn = 1.2
C_Dt = 0.01
[[segments]]
name = "top_chain"
length = 100.0
<chain>
[environment]
water_depth = 300.0
seabed = {{ stiffness = 1.0e5 }}
[ends]
bottom = {{ x = 0.0, y = 0.0, z = 0.0 }}
top = {{ x = {top_x!r}, y = 280.0, z = 0.0 }}
""".replace("<chain>", """EA = 6.0e8
EI = 0.0
outer_diameter = 0.151
mass_per_length = 140.0
C_Dn = 2.4
C_Dt = 0.4""")


#: A 1500 m cable (EI = 0, 20 kg/m, D = 0.1 m) from the origin to a top ``top_y`` m up and 1000 m
#: across, in 2000 m of water with no seabed given.
SUSPENDED_CABLE = """
[riser]
name = "{name}"
[[segments]]
length = 1500.0
EA = 5.0e8
EI = 0.0
outer_diameter = 0.1
mass_per_length = 20.0
[environment]
water_depth = 2000.0
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = 1000.0
y = {top_y!r}
z = 0.0
"""
