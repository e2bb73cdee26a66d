"""Area ``hard``, time domain: stress cases of ``riser simulate`` (snap loads, a cable going slack).

Each runs a scene through the same code as ``riser simulate`` (:func:`analysis.simulate_scene`)
and records what the user must be told:

* ``hard.time.heave_snap``: the steel catenary riser of the example scenes under 10 m of heave
  at 7 s (a top velocity of 9 m/s): the effective tension swings into compression near the top
  and the touchdown whips (curvature ten times the static); the rod (EI > 0) stays well posed, so
  the run must reach its end, with the top following its prescribed position;
* ``hard.time.slack_cable``: the 1800 m line of the catenary cases (a cable, EI = 0) under 15 m
  of heave at 6 s: its top goes slack within the first half period; a cable's equations divide
  by T, so the right outcome is the run stopping there with the time, the residual and the reason,
  and a warning that the cable went slack and needs bending stiffness.
"""
from __future__ import annotations

from analysis.reader import parse_scene
from analysis.simulation import simulate_scene
from analysis.simulation_output import simulation_summary

from ..bench.moordyn_peer import catenary_scene_text
from ..records import ROOT
from ..registry import Case, Measurement, register

#: The heave of the snap case: amplitude (m), period (s), ramp (s), simulated time (s).
SNAP_HEAVE = (10.0, 7.0, 7.0, 14.0)
#: The heave of the slack-cable case, the same.
SLACK_HEAVE = (15.0, 6.0, 6.0, 10.0)
#: How far the snap case's top may drift from its prescribed position at order 8 (m).  Why 1 cm:
#: a thousandth of the 10 m amplitude, where the drift (the spatial error of the position) starts
#: to show in the tensions; measured 4.1 cm at order 4, 1.2 cm at order 6, 0.58 cm at order 8 on
#: the statics' mesh (it does not change with the time tolerance: 1e-4 and 1e-5 give the same).
SNAP_DRIFT_TOL = 1e-2


def _heave(amplitude: float, period: float, ramp: float, duration: float, order: int | None = None) -> str:
    """The [dynamics] table of a ramped heave of the top (and the collocation order, when given)."""
    order_line = "" if order is None else f"order = {order}\n"
    return f"""
[dynamics]
duration = {duration!r}
output_interval = 0.1
{order_line}[dynamics.top_motion]
ramp = {ramp!r}
[[dynamics.top_motion.harmonics]]
dof = "heave"
amplitude = {amplitude!r}
period = {period!r}
"""


def _summary(text: str, label: str) -> dict:
    return simulation_summary(simulate_scene(parse_scene(text, label)))


def heave_snap_case() -> list[Measurement]:
    """The SCR under snap heave at the default order and at order 8: reaches the end (1/0); the
    top's drift from its prescribed position, the spatial error of the position (m): at the
    default order 4 on the statics' mesh it is recorded and must be warned of when large; at
    order 8 it must be below SNAP_DRIFT_TOL (convergence in s)."""
    scr = (ROOT / "scenes" / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    out = []
    for order in (None, 8):
        text = scr + _heave(*SNAP_HEAVE, order=order)
        summary = _summary(text, "scr_heave_snap.toml")
        details = {k: summary.get(k) for k in ("message", "steps", "rejected_steps", "min_T_N", "max_T_N",
                                               "max_curvature_per_m", "wall_time_per_simulated_s", "warnings",
                                               "top_position_drift_m")}
        details["order"] = order or "default (4)"
        out.append(Measurement(value=1.0 if summary["success"] else 0.0, reference=1.0,
                               metric="completed" if order is None else f"completed_order_{order}",
                               details=details))
        if not summary["success"]:
            continue
        drift = summary["top_position_drift_m"]
        if order is None:
            warned = any("drifted" in w for w in summary["warnings"])
            large = drift > SNAP_DRIFT_TOL
            out.append(Measurement(value=1.0 if warned == large else 0.0, reference=1.0,
                                   metric="drift_warned_when_large", details=details))
            out.append(Measurement(value=drift, reference=None, metric="top_position_drift_m", units="m",
                                   sense="info", details=details))
        else:
            out.append(Measurement(value=drift, reference=0.0, metric=f"top_position_drift_order_{order}_m",
                                   tolerance=SNAP_DRIFT_TOL, units="m", details=details))
    return out


def slack_cable_case() -> list[Measurement]:
    """The catenary line under slackening heave: stopped with a reason and warned (1/0)."""
    summary = _summary(catenary_scene_text() + _heave(*SLACK_HEAVE), "cable_slack.toml")
    warned = any("slack" in w or "compression" in w for w in summary["warnings"])
    told = (not summary["success"] and bool(summary["message"])) and warned
    details = {k: summary.get(k) for k in ("message", "t_reached_s", "steps", "rejected_steps", "min_T_N",
                                           "warnings")}
    return [Measurement(value=1.0 if told else 0.0, reference=1.0, details=details)]


def register_cases() -> None:
    register(Case(name="hard.time.heave_snap", area="hard", variant="dynamic (planar rod, strip + seabed)",
                  reference="the run reaches its end (the rod stays well posed in compression); the top's "
                            "position is the prescribed one",
                  metric="completed", tolerance=0.0,
                  tolerance_reason="completed is 1 or 0: an exact comparison with the right outcome",
                  compute=heave_snap_case, quick=False))
    register(Case(name="hard.time.slack_cable", area="hard", variant="dynamic (planar cable, strip + seabed)",
                  reference="a cable that goes slack cannot be followed (its equations divide by T): the run "
                            "stops with the time, the residual and the reason, and warns",
                  metric="stopped_and_warned", tolerance=0.0,
                  tolerance_reason="1 or 0: an exact comparison with the right outcome",
                  compute=slack_cable_case, quick=False))


register_cases()
