"""Area ``waves``: vessel motions from RAOs -- the hang-off of a riser moved by its vessel in a sea.

``waves.rao.rigid_body.<dof>.<sea>``: a scene with a ``[vessel]`` whose RAO table is pure heave, pure pitch
or pure roll (:func:`verification.builders.vessel.rao_csv`), in a regular wave and in a JONSWAP sea, is
loaded from its file (:func:`analysis.load_scene`, as `riser simulate` reads it) and its top's motion
built (:func:`analysis.end_motion`, what the time integration is driven by); the hang-off's position
EndMotion.position(t, X0) at 601 times over 300 s is compared with the rigid-body formula written out
afresh (:mod:`verification.references.rigid_body`): X0 + (0, xi, 0) for heave, X_o + R_n(xi) (X0 - X_o)
by Rodrigues' formula about z (pitch) or x (roll) for the rotations, xi the dof's history by the RAO
phase convention of scenes/README.md from the sea's components (the regular wave's from its closed form
and the dispersion solver; the irregular sea's from analysis.wave_components, verified by the
``waves.irregular`` cases).
"""
from __future__ import annotations

import functools
import math
import tempfile

import numpy as np

import analysis
from solvers.dispersion import wavenumber

from ..builders import vessel as B
from ..references import rigid_body as ref
from ..registry import Case, Measurement, register

#: Times of the comparison (s): 601 over 300 s, thirty periods of the regular wave.
TIMES = np.linspace(0.0, 300.0, 601)
#: The span the figure draws (s): four periods of the regular wave, so that the two curves can be read
#: (the comparison covers all of TIMES).
FIGURE_SPAN = 40.0
#: The dofs' axes of rotation (scene axes; the vessel's heading is 0, so its axes are the scene's).
AXES = {"pitch": (0.0, 0.0, 1.0), "roll": (1.0, 0.0, 0.0)}
#: Tolerance on max |X - X_ref| / max |X_ref - X0|: round-off.  The arguments omega t reach 190 rad and
#: carry about 190 eps = 4e-14 rad each; summed over the components that is sum_i a_i / max|xi| times
#: as much (at most about 5 for the 200-component sea: 2e-13), plus the coordinates' rounding, 200 m x eps
#: = 4e-14 m over a motion of metres (1e-14).  1e-11 is 50 times the sum, and far below any error of the
#: convention (a wrong sign of the phase, a wrong axis or arm is O(1)).
TOLERANCE = 1e-11


def _sea_arrays(scene, sea: str) -> tuple:
    """(a, omega, k, b, phase) of the scene's sea: the regular wave's written out from its keys, the irregular
    sea's the components of :func:`analysis.wave_components`."""
    if sea == "regular":
        w = B.REGULAR
        omega = 2.0 * math.pi / w["period"]
        k = float(wavenumber(omega, B.DEPTH, scene.environment.gravity))
        return ([0.5 * w["height"]], [omega], [k], [math.radians(w["direction_deg"])], [math.radians(w["phase_deg"])])
    c = analysis.wave_components(scene)
    return c.amplitude, c.omega, c.k, c.direction, c.phase


def _rigid_body(dof: str, sea: str) -> list[Measurement]:
    with tempfile.TemporaryDirectory() as directory:
        scene = B.vessel_scene(directory, dof, sea)
    motion = analysis.end_motion(scene, "top")
    x0 = np.array(scene.top.position, dtype=float)
    rao, lead_deg = B.PURE[dof]
    scale = math.radians(1.0) if dof in AXES else 1.0
    components = _sea_arrays(scene, sea)
    xi = ref.dof_history(TIMES, scale * rao, math.radians(lead_deg), B.RAO_ORIGIN, *components)
    if dof in AXES:
        expected = np.array([ref.hang_off(x0, B.RAO_ORIGIN, axis=AXES[dof], angle=v) for v in xi])
    else:
        expected = np.array([ref.hang_off(x0, B.RAO_ORIGIN, translation=(0.0, v, 0.0)) for v in xi])
    computed = np.array([motion.position(t, x0) for t in TIMES])
    displacement = float(np.max(np.linalg.norm(expected - x0, axis=1)))
    error = float(np.max(np.linalg.norm(computed - expected, axis=1)))
    shown = TIMES <= FIGURE_SPAN
    figure = {"kind": "line", "title": f"hang-off, pure {dof} RAO, {sea} sea (the first {FIGURE_SPAN:g} s of "
                                       f"{TIMES[-1]:g} s compared)", "x_label": "t [s]",
              "y_label": "|X - X0| [m]", "series": [
                  {"label": "project (the vessel RAO moving the hang-off)", "x": TIMES[shown].tolist(),
                   "y": np.linalg.norm(computed - x0, axis=1)[shown].tolist(), "role": "computed"},
                  {"label": "rigid-body formula", "x": TIMES[shown].tolist(),
                   "y": np.linalg.norm(expected - x0, axis=1)[shown].tolist(), "role": "reference"}]}
    return [Measurement(error / displacement, 0.0, details={
        "max_error_m": error, "max_displacement_m": displacement, "rao": rao, "phase_lead_deg": lead_deg,
        "hang_off_m": list(B.HANG_OFF), "rao_origin_m": list(B.RAO_ORIGIN), "components": int(np.size(components[0])),
        "harmonics": len(scene.vessel.motion.harmonics),
        "figures": [figure]})]


def register_cases() -> None:
    for dof in B.PURE:
        for sea in ("regular", "irregular"):
            kind = "translation u = (0, xi, 0)" if dof == "heave" else \
                f"rotation X_o + R (X0 - X_o), R by Rodrigues about {'z' if dof == 'pitch' else 'x'}"
            register(Case(
                name=f"waves.rao.rigid_body.{dof}.{sea}", area="waves", variant="analysis.raos",
                reference=f"rigid-body formula, {kind}, xi = |RAO| a cos(omega t - theta + phi) summed over the "
                          f"components (scenes/README.md [vessel]; verification.references.rigid_body)",
                metric="max |X - X_ref| / max |X_ref - X0| over 300 s", tolerance=TOLERANCE,
                tolerance_reason="round-off of the phases omega t (190 rad) summed over the components and of "
                                 "the coordinates (TOLERANCE's comment in verification/cases/waves_rao.py)",
                compute=functools.partial(_rigid_body, dof, sea)))
