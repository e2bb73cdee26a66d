"""Scenes a user would write for the closed-form limits, analysed through the command line's own code.

``riser solve SCENE --json`` is :func:`analysis.solve_file` and the JSON of
its summary (:func:`analysis.to_json`); ``riser solve --continue ...`` is
:func:`analysis.run_continuation` and ``branch.summary()``; ``riser modes
SCENE --json`` is :func:`analysis.scene_modes` and
:func:`analysis.modes_document`.  The functions here write a scene file,
run it through exactly that code and return the parsed JSON document -- the
numbers as printed -- so that a case comparing them with a closed form fails
when any printed number regresses (the touchdown read off an output grid, an
extreme taken at a sample, a period of the wrong mode).

The scenes (SI units):

* :func:`cable_text`: a cable (EI = 0) of submerged weight w in water, its anchor
  on the seabed at the origin, the hang-off at (dx, dy); with a seabed of
  contact stiffness k, or none (suspended).  The weight per length in air is
  w + rho_w g A_o, so that the effective weight II.8 is exactly w.
  :func:`catenary_line_text` is the line of the catenary cases on its seabed
  (:data:`CATENARY_LINE`), which the printed cases and the MoorDyn peer
  (:mod:`verification.bench.moordyn_peer`) share.
* :func:`column_text`: a weightless pinned-pinned column (g = 1e-9 m/s^2) with a
  vertical dead load at its free-to-slide top, for the elastica.
* :func:`string_text`: a tube pinned at both ends and stretched vertically to a
  tension T in air with negligible gravity: a taut string with a small EI (with
  gravity and stretched far beyond the small-strain model: the strain warning's scene;
  with a larger EI and in a current: the tensioned beam of the time-domain cases,
  :mod:`verification.cases.dynamics_time`).
* :func:`chain_text`: a heavy tube hanging from a pinned top, its bottom free:
  the hanging chain.
* :func:`pushed_cable_text`: a vertical cable in air, its top free to slide down
  under a dead load larger than the cable's weight: a cable in compression.
"""
from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import analysis

#: Water of the cable scenes (the scene format's defaults).
RHO_W, G = 1025.0, 9.80665
#: Outer diameter of the cable scenes' line (m): only sets the displaced weight, which
#: the weight in air compensates exactly.
CABLE_DIAMETER = 0.1


def displaced_weight(diameter: float = CABLE_DIAMETER) -> float:
    """rho_w g pi D^2/4 (N/m): the buoyancy B* of II.8 for the line's outer diameter."""
    return RHO_W * G * math.pi * diameter ** 2 / 4.0


#: The line of the catenary cases (SI): L [m], submerged weight w [N/m], EA [N], hang-off (dx, dy) [m]
#: from the anchor, on a seabed of stiffness CATENARY_SEABED_STIFFNESS [N/m^2] (lambda = sqrt(H'/k)
#: = 0.33 m), solved to CATENARY_TOL.
CATENARY_LINE = dict(L=1800.0, w=1000.0, EA=1.0e9, dx=1400.0, dy=1000.0)
CATENARY_SEABED_STIFFNESS, CATENARY_TOL = 1.0e7, 1e-8


def cable_text(L: float, w: float, EA: float, dx: float, dy: float, k: float | None, tol: float,
               depth: float | None = None, C_Dn: float = 0.0, C_Dt: float = 0.0) -> str:
    """A cable scene: submerged weight ``w`` (N/m), seabed of stiffness ``k`` (N/m^2) or none.

    The water depth is ``dy`` + 100 m unless given; the drag coefficients ``C_Dn``, ``C_Dt``
    (1) do not enter the statics of these still-water scenes (0 by default).
    """
    depth = depth if depth is not None else dy + 100.0
    seabed = f"\n[environment.seabed]\nstiffness = {k!r}\n" if k is not None else ""
    return f"""
[riser]
name = "cable"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = 0.0
outer_diameter = {CABLE_DIAMETER!r}
weight_per_length = {w + displaced_weight()!r}
C_Dn = {C_Dn!r}
C_Dt = {C_Dt!r}
[environment]
water_depth = {depth!r}
water_density = {RHO_W!r}
gravity = {G!r}
{seabed}
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = {dx!r}
y = {dy!r}
z = 0.0
[solver]
tol = {tol!r}
order = 8
"""


def catenary_line_text(C_Dn: float = 0.0, C_Dt: float = 0.0) -> str:
    """The scene of :data:`CATENARY_LINE` on its seabed (drag coefficients ``C_Dn``, ``C_Dt``: 1)."""
    c = CATENARY_LINE
    return cable_text(c["L"], c["w"], c["EA"], c["dx"], c["dy"], CATENARY_SEABED_STIFFNESS, CATENARY_TOL,
                      C_Dn=C_Dn, C_Dt=C_Dt)


def column_text(EI: float, L: float, EA: float, load: float, tol: float, bow: float) -> str:
    """A weightless pinned-pinned column under the vertical dead load ``load`` (N, negative: compression)."""
    return f"""
[riser]
name = "column"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = 0.1
mass_per_length = 1.0
[environment]
medium = "air"
gravity = 1e-9
[ends.bottom]
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 0.0
y = "free"
z = 0.0
force = [0.0, {load!r}, 0.0]
orientation = "pinned"
[solver]
tol = {tol!r}
order = 8
guess_bow = {bow!r}
"""


def string_text(L: float, EA: float, EI: float, mass: float, stretch: float, gravity: float = 1e-6,
                current: float | None = None, C_Dn: float = 1.0) -> str:
    """A vertical tube pinned at both ends, stretched by ``stretch`` (m) in air (gravity: m/s^2, negligible
    by default: the taut string; at ``G`` the stretched tube of the strain warning).

    Straight, it carries T(s) = T_b + m g s with integral (1 + T/EA) ds = L + stretch (T = EA e, II.13).
    With ``current`` (m/s) the tube stands in water of depth 2 L (its bottom on the seabed) under a
    uniform current of that speed along +x, with the normal drag coefficient ``C_Dn`` (1) and no
    tangential drag: the current bends it by its drag.
    """
    drag, environment = "", f'medium = "air"\ngravity = {gravity!r}'
    if current is not None:
        drag = f"\nC_Dn = {C_Dn!r}\nC_Dt = 0.0"
        environment = (f"water_depth = {2.0 * L!r}\ngravity = {gravity!r}\n[environment.current]\n"
                       f"profile = [[0.0, {current!r}], [{2.0 * L!r}, {current!r}]]")
    return f"""
[riser]
name = "string"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = 0.02
mass_per_length = {mass!r}{drag}
[environment]
{environment}
[ends.bottom]
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 0.0
y = {L + stretch!r}
z = 0.0
orientation = "pinned"
"""


def level_cable_text(L: float, span: float, EA: float, mass: float, gravity: float = G) -> str:
    """A cable (EI = 0) of unstretched length ``L`` (m) between supports ``span`` (m) apart at one
    level, in air under ``gravity`` (m/s^2): the suspended cable of Irvine's theory, or with little
    gravity a taut string."""
    return f"""
[riser]
name = "level_cable"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = 0.0
outer_diameter = 0.05
mass_per_length = {mass!r}
[environment]
medium = "air"
gravity = {gravity!r}
[ends.bottom]
x = 0.0
y = 0.0
z = 0.0
[ends.top]
x = {span!r}
y = 0.0
z = 0.0
"""


def chain_text(L: float, EA: float, EI: float, mass: float) -> str:
    """A tube hanging from a pinned top at (0, L, 0), its bottom end free, in air."""
    return f"""
[riser]
name = "chain"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = 0.02
mass_per_length = {mass!r}
[environment]
medium = "air"
[ends.bottom]
x = "free"
y = "free"
z = "free"
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = 0.0
y = {L!r}
z = 0.0
orientation = "pinned"
"""


def pushed_cable_text(L: float, EA: float, mass: float, load: float) -> str:
    """A vertical cable (EI = 0) of mass ``mass`` (kg/m) in air, its bottom fixed, its top free to move
    vertically under the downward dead load ``load`` (N): T(s) = -load - m g (L - s)."""
    return f"""
[riser]
name = "pushed_cable"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = 0.0
outer_diameter = 0.05
mass_per_length = {mass!r}
[environment]
medium = "air"
gravity = {G!r}
[ends.bottom]
[ends.top]
x = 0.0
y = "free"
z = 0.0
force = [0.0, {-load!r}, 0.0]
"""


def _scene_file(text: str, folder: Path, name: str) -> Path:
    path = folder / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def solve_json(text: str, name: str = "scene") -> dict:
    """``riser solve SCENE --json``: the summary as printed, parsed back."""
    with tempfile.TemporaryDirectory(prefix="riser-user-path-") as folder:
        solution = analysis.solve_file(_scene_file(text, Path(folder), name))
        return json.loads(analysis.to_json(solution.summary))


def continue_json(text: str, key: str, to: float, steps: int, monitor: str, switch_branch: bool,
                  name: str = "scene") -> dict:
    """``riser solve SCENE --continue KEY --to TO --steps N --monitor M [--switch-branch] --json``."""
    with tempfile.TemporaryDirectory(prefix="riser-user-path-") as folder:
        scene = analysis.load_scene(_scene_file(text, Path(folder), name))
        request = analysis.request_for(scene, key, to=to, steps=steps, monitor=monitor,
                                       switch_branch=switch_branch or None)
        branch = analysis.run_continuation(scene, request)
        return json.loads(analysis.to_json(branch.summary()))


def modes_json(text: str, n_modes: int, name: str = "scene", out_of_plane: bool = False) -> dict:
    """``riser modes SCENE --n K --json`` (``--out-of-plane``): the modes document as printed, parsed back."""
    with tempfile.TemporaryDirectory(prefix="riser-user-path-") as folder:
        scene = analysis.load_scene(_scene_file(text, Path(folder), name))
        result = analysis.scene_modes(scene, n_modes=n_modes, out_of_plane=out_of_plane)
        return json.loads(analysis.to_json(analysis.modes_document(result)))
