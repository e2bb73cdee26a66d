"""Area ``invariance``, the time-domain solver: tension histories that a change of model or frame must not change.

Registered by :func:`verification.cases.invariance.register_cases`.  The scene is
the steel catenary riser of ``scenes/steel_catenary_riser.toml`` with its top
surging 2 m at 8 s, ramped over 4 s, simulated 4 s by ``riser simulate``'s code
at the default time tolerance 1e-4 (:mod:`verification.builders.time_domain`):

* ``invariance.time.planar_vs_3d``: the planar model (II.120) and the 3-D model
  about the planar statics (II.115, run because of a 1 um sway: second order in
  it on the tension) give the same top tension history;
* ``invariance.time.rotation_about_vertical``: the scene turned by 35 deg about
  the vertical y (top end, surge and a current turned from x towards z; gravity,
  the flat seabed and the water unchanged) gives the top and anchor tension
  histories of the unturned one, both in the 3-D model;
* ``invariance.time.quarter_turn``: the scene laid along z, where the Euler angles
  are singular, which ``riser simulate`` runs turned a quarter turn back
  (:mod:`analysis.plan_turn`), gives the histories of the one laid along x (to
  round-off: the turn is exact).

The tolerance is set by the time tolerance: a run's tension carries the global
error of the generalised-alpha steps the controller chose (the two runs of a
comparison need not choose the same), estimated on the planar run as
``E = max_t |T(tol) - T(tol/10)|``.  The global error of a second-order method
under local error control scales as tol^(2/3), so the tol/10 run is 4.6x closer
and the tol run's error is ~E/(1 - 10^(-2/3)) = 1.27 E; two runs' errors add;
and the other run (3-D or turned), under the same control, is allowed 1.5x
that: ERROR_FACTOR = 1.27 x 2 x 1.5 ~ 4 E, over the top tension's range.
"""
from __future__ import annotations

import numpy as np

from ..builders import time_domain as td
from ..registry import Case, Measurement, register, verify_command

#: Tolerance over the error estimate E (module docstring).
ERROR_FACTOR = 4.0
#: The time tolerance of the runs (the scene default) and of the error estimate's finer run.
TOL, FINER_TOL = 1e-4, 1e-5


def _end_tension(sim, end: int = -1) -> np.ndarray:
    if not sim.success:
        raise RuntimeError(f"{sim.scene.name}: the run stopped: {sim.message}")
    return np.asarray(sim.history["T"])[:, end]


def error_estimate(current: bool, end: int = -1) -> tuple[float, float]:
    """(E, range): max_t |T(tol) - T(tol/10)| of the planar run at one end (-1 top, 0 anchor), and the
    range (max - min) of its tension there (N)."""
    coarse = _end_tension(td.simulate_scr("planar", TOL, current), end)
    fine = _end_tension(td.simulate_scr("planar", FINER_TOL, current), end)
    return float(np.max(np.abs(coarse - fine))), float(np.ptp(coarse))


def _figure(a, b, labels, title: str, command: str, end: int = -1) -> dict:
    t = np.asarray(a.times)
    return {"title": title, "x_label": "t [s]", "y_label": "T [N]", "log_x": False, "log_y": False, "kind": "line",
            "command": command,
            "series": [{"label": labels[0], "x": t.tolist(), "y": _end_tension(a, end).tolist(), "role": "reference"},
                       {"label": labels[1], "x": np.asarray(b.times).tolist(), "y": _end_tension(b, end).tolist(),
                        "role": "computed"}]}


def _compare(a, b, current: bool, end: int, what: str, command: str, extra: dict) -> Measurement:
    e, span = error_estimate(current, end)
    if not np.allclose(a.times, b.times):
        raise RuntimeError("the two runs' output times differ")
    diff = float(np.max(np.abs(_end_tension(a, end) - _end_tension(b, end))))
    steps = {"steps": [a.result.steps, b.result.steps], "rejected": [a.result.rejected, b.result.rejected],
             "variants": [a.info["variant"], b.info["variant"]], "planar": [a.info["planar"], b.info["planar"]],
             "warnings": td.run_warnings(a, b)}
    return Measurement(
        value=diff / span, reference=0.0, tolerance=ERROR_FACTOR * e / span, sense="at_most",
        metric=f"max_t |T_{what} difference| / range of T_{what}",
        details={**steps, **extra, "max_difference_N": diff, "range_N": span, "error_estimate_N": e,
                 "tol": TOL, "finer_tol": FINER_TOL, "command": command,
                 "tolerance_reason": f"{ERROR_FACTOR:g} x the planar run's time error estimate E = max_t |T(tol "
                                     f"{TOL:g}) - T(tol {FINER_TOL:g})| = {e:.3g} N at the {what} (module "
                                     f"docstring: 1.27 E per run, two runs, 1.5 for the unmeasured one)"})


def planar_vs_3d_case() -> list[Measurement]:
    """The SCR's top tension history in the planar and the 3-D model."""
    name = "invariance.time.planar_vs_3d"
    cmd = verify_command(name)
    planar, three_d = td.simulate_scr("planar", TOL), td.simulate_scr("3d", TOL)
    figure = _figure(planar, three_d, ("planar model", "3-D model (1 um sway)"),
                     "SCR surging: top tension, planar and 3-D models", cmd)
    m = _compare(planar, three_d, False, -1, "top", cmd, {"sway_m": td.SWAY_3D, "figures": [figure]})
    same = planar.result.steps == three_d.result.steps and planar.result.rejected == three_d.result.rejected
    return [m, Measurement(value=float(same), reference=None, sense="info",
                           metric="the two runs took the same steps (1) or not (0)",
                           details={"note": "the error test's largest ratio is an in-plane state in both models "
                                            "(the out-of-plane ones stay below the same-unit floor), so the "
                                            "steps coincide and the difference is Newton's", "command": cmd})]


def rotation_case() -> list[Measurement]:
    """The SCR in a current, turned about the vertical: top and anchor tension histories."""
    name = "invariance.time.rotation_about_vertical"
    cmd = verify_command(name)
    plain, turned = td.simulate_scr("3d", TOL, True), td.simulate_scr("rotated", TOL, True)
    extra = {"rotation_deg": td.ROTATION_DEG, "current_profile": [list(p) for p in td.CURRENT_PROFILE]}
    figure = _figure(plain, turned, ("unturned (3-D model, 1 um sway)", f"turned by {td.ROTATION_DEG:g} deg about y"),
                     "SCR surging in a current: top tension, turned and unturned", cmd)
    top = _compare(plain, turned, True, -1, "top", cmd, {**extra, "figures": [figure]})
    anchor = _compare(plain, turned, True, 0, "anchor", cmd, extra)
    static = float(np.max(np.abs(np.asarray(plain.history["T"])[0, [0, -1]]
                                 - np.asarray(turned.history["T"])[0, [0, -1]])))
    return [top, anchor,
            Measurement(value=static / float(np.max(np.asarray(plain.history["T"])[0])), reference=None,
                        sense="info", metric="|T difference| / max T at t = 0 (the statics), top and anchor",
                        details={"command": cmd})]


#: Tolerance of the quarter-turn comparisons (relative): the turn (x, y, z) -> (z, y, -x) of
#: analysis.plan_turn is exact in floating point, so the turned scene's model is the unturned one's to
#: the last bit and its run takes the same steps (measured: 0 N apart); 1e-10 leaves room for a sum's
#: order of operations, while a sign wrong in the turn of the current, an end or the motion moves the
#: tensions by the current's drag or the surge's response, 1e-3 of them or more.
QUARTER_TURN_RTOL = 1e-10
QUARTER_TURN_REASON = ("the quarter turn (x, y, z) -> (z, y, -x) is exact in floating point: the same model to the "
                       "last bit, the same steps (measured 0 N apart); 1e-10 for a sum's order of operations, "
                       "while a wrong sign in the turned current, end or motion moves the tensions 1e-3 or more")


def quarter_turn_runs():
    """The SCR surging in a current along x and the same riser laid along z (:func:`td.quarter_turn_texts`),
    each through ``riser simulate``'s code (the second solved and run turned a quarter turn)."""
    import analysis

    return tuple(analysis.simulate_scene(analysis.parse_scene(text, str(td.SCR_FILE)))
                 for text in td.quarter_turn_texts(TOL))


def quarter_turn_case() -> list[Measurement]:
    """Top and anchor tension histories of the riser along z against the one along x."""
    name = "invariance.time.quarter_turn"
    cmd = verify_command(name)
    along_x, along_z = quarter_turn_runs()
    figure = _figure(along_x, along_z, ("laid along x", "laid along z (solved turned 90 deg)"),
                     "SCR surging in a current: top tension, along x and along z", cmd)
    out = []
    for end, what in ((-1, "top"), (0, "anchor")):
        a, b = _end_tension(along_x, end), _end_tension(along_z, end)
        out.append(Measurement(
            value=float(np.max(np.abs(a - b))) / float(np.ptp(a)), reference=0.0, tolerance=QUARTER_TURN_RTOL,
            sense="at_most", metric=f"max_t |T_{what} difference| / range of T_{what}",
            details={"steps": [along_x.result.steps, along_z.result.steps],
                     "plan_turn_deg": [r.scene.plan_turn for r in (along_x, along_z)],
                     "warnings": td.run_warnings(along_x, along_z), "command": cmd,
                     "tolerance_reason": QUARTER_TURN_REASON, **({"figures": [figure]} if end == -1 else {})}))
    return out


def register_cases() -> None:
    """The time-domain invariance cases (called by :func:`verification.cases.invariance.register_cases`)."""
    reason = (f"{ERROR_FACTOR:g} x E, E = max_t |T(tol) - T(tol/10)| of the planar run: under local error "
              "control the global error scales as tol^(2/3), so a run at tol is ~1.27 E off; the two runs' "
              "errors add, and the other run (3-D or turned) is allowed 1.5x the planar one's: 1.27 x 2 x 1.5 "
              "~ 4; the value of each record's tolerance and its estimate are in the details")
    register(Case(
        name="invariance.time.planar_vs_3d", area="invariance", variant="scene",
        reference="the planar model's top tension history equals the 3-D model's on a planar motion (the 3-D "
                  "equations restricted to the plane are the planar ones, seed II.115, II.120)",
        metric="max_t |T_top difference| / range of T_top", tolerance=0.0, sense="at_most",
        tolerance_reason=reason, compute=planar_vs_3d_case, quick=False))
    register(Case(
        name="invariance.time.rotation_about_vertical", area="invariance", variant="scene",
        reference=f"the SCR, its surge and the current turned by {td.ROTATION_DEG:g} deg about the vertical j "
                  "(gravity -W j, the flat seabed and the water unchanged) have the unturned tension histories",
        metric="max_t |T difference| / range of T, top and anchor", tolerance=0.0, sense="at_most",
        tolerance_reason=reason, compute=rotation_case, quick=False))
    register(Case(
        name="invariance.time.quarter_turn", area="invariance", variant="scene",
        reference="the SCR surging in a current, laid along z (where the seed's Euler angles are singular: "
                  "solved turned a quarter turn about the vertical), has the tension histories of the same "
                  "riser laid along x",
        metric="max_t |T difference| / range of T, top and anchor", tolerance=QUARTER_TURN_RTOL, sense="at_most",
        tolerance_reason=QUARTER_TURN_REASON, compute=quarter_turn_case, quick=False))
