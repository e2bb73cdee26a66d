"""Scenes of the RAO cases: a vessel carrying a riser's top in a sea, read as ``riser`` reads them.

* :func:`rao_csv` -- a pure RAO table (one dof, the same |RAO| and phase at every tabulated
  frequency and heading: frequencies 0.1 and 5 rad/s, headings 0 and 360 deg, so that any wave
  meets it and the interpolation returns the tabulated values exactly);
* :func:`vessel_text` -- a scene whose top hangs off at :data:`HANG_OFF`, off the RAO origin
  :data:`RAO_ORIGIN` in every axis (so a rotation about any axis moves it), in a regular wave
  (:data:`REGULAR`) or the long-crested JONSWAP sea of :data:`IRREGULAR`;
* :func:`vessel_scene` -- the two written into a directory and the scene parsed from it with
  :func:`analysis.load_scene`, the path `riser simulate SCENE.toml` takes.
"""
from __future__ import annotations

from pathlib import Path

import analysis

#: The hang-off (the top end, m) and the RAO origin (m): the arm X0 - X_o = (18, -22, -9) m.
HANG_OFF = (30.0, 178.0, -4.0)
RAO_ORIGIN = (12.0, 200.0, 5.0)
DEPTH = 200.0
#: The regular wave: 6 m, 10 s, travelling 35 deg from x towards z, phase 40 deg.
REGULAR = dict(height=6.0, period=10.0, direction_deg=35.0, phase_deg=40.0)
#: The irregular sea: JONSWAP H_s 4 m, T_p 10 s, 200 components (the default), long-crested along x.
IRREGULAR = dict(Hs=4.0, Tp=10.0, seed=20261224, direction_deg=0.0)
#: |RAO| (m/m or deg/m) and phase lead (deg) of each pure table: a pitch or roll of 4 deg/m turns the
#: vessel by up to 12 deg in the 6 m wave, so the rotation's nonlinearity (1 - cos 12 deg = 2 %) is
#: well within what the check resolves.
PURE = {"heave": (0.8, 35.0), "pitch": (4.0, -60.0), "roll": (4.0, 110.0)}


def rao_csv(dof: str, amplitude: float, phase_deg: float) -> str:
    """The pure table of ``dof`` (module docstring) as CSV text."""
    unit = "deg" if dof in ("roll", "yaw", "pitch") else "m"
    rows = [f"frequency_rad_s,heading_deg,{dof}_{unit}_per_m,{dof}_phase_deg"]
    rows += [f"{w!r},{h!r},{amplitude!r},{phase_deg!r}" for w in (0.1, 5.0) for h in (0.0, 360.0)]
    return "\n".join(rows) + "\n"


def vessel_text(sea: str) -> str:
    """Scene TOML of the riser hanging from the vessel of ``rao.csv`` in the ``sea`` ("regular" or "irregular")."""
    if sea == "regular":
        waves = "\n".join(f"{k} = {v!r}" for k, v in REGULAR.items())
    else:
        waves = 'spectrum = "jonswap"\n' + "\n".join(f"{k} = {v!r}" for k, v in IRREGULAR.items())
    x, y, z = HANG_OFF
    return f"""
[riser]
name = "riser_on_a_vessel_with_raos"
[[segments]]
length = 185.0
EA = 1.0e10
EI = 1.0e8
outer_diameter = 0.5
mass_per_length = 200.0
[environment]
water_depth = {DEPTH!r}
[environment.waves]
{waves}
[ends]
bottom = {{ x = 0.0, y = 0.0, z = 0.0 }}
top = {{ x = {x!r}, y = {y!r}, z = {z!r} }}
[vessel]
rao_file = "rao.csv"
rao_origin = {list(RAO_ORIGIN)!r}
heading_deg = 0.0
ramp = 0.0
"""


def vessel_scene(directory: Path, dof: str, sea: str):
    """The scene of :func:`vessel_text` with the pure ``dof`` table of :data:`PURE`, written to and loaded
    from ``directory``."""
    directory = Path(directory)
    (directory / "rao.csv").write_text(rao_csv(dof, *PURE[dof]), encoding="utf-8")
    path = directory / "scene.toml"
    path.write_text(vessel_text(sea), encoding="utf-8")
    return analysis.load_scene(path)
