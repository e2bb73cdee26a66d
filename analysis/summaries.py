"""The text the command line prints: the statics summary, continuation steps and branches, the modes table.

Pure functions of the analyses' results (:class:`~analysis.statics.SceneSolution`'s
summary, :class:`~analysis.continuation.SceneBranch`,
:class:`~analysis.modes.SceneModes`) to text; numbers with SI prefixes
(:func:`si`) where a reader compares magnitudes.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Mapping

if TYPE_CHECKING:   # the results formatted here: a statics summary does not import the continuation or modes
    from .continuation import SceneBranch, StepRecord
    from .modes import SceneModes


def _num(value, fmt: str) -> str:
    """``value`` formatted, or "n/a" when the solver could not compute it (None or NaN)."""
    return "n/a" if value is None or not math.isfinite(value) else format(value, fmt)


def si(value: float, unit: str) -> str:
    """``value`` with an SI prefix and 4 significant digits: 1288618 N -> "1.289 MN", -97.6 N -> "-97.61 N"."""
    magnitude = abs(value)
    for factor, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if magnitude >= factor:
            return f"{value / factor:.4g} {prefix}{unit}"
    return f"{value:.4g} {unit}"


def turn_note(b_deg: float) -> str:
    """What the summary of a scene solved turned by ``b_deg`` (:mod:`analysis.plan_turn`) says of it."""
    return (f"  solved turned {b_deg:.6g} deg about the vertical (the riser runs nearer z than x, and the Euler "
            f"angles are singular along z: II.48, II.50); every number below is in the scene's axes")


def format_summary(summary_: Mapping[str, Any], shape_label: str = "") -> str:
    """The summary as the text ``riser solve`` prints (newline-terminated)."""
    d = summary_
    lines = [f"scene {d['scene']}: variant {d['variant']} ({d['n_states']} states"
             + (f", {shape_label}" if shape_label else "") + f"), initial guess: {d['initial_guess']}"]
    stats = (f"mesh {d['n_nodes']} nodes, {d['newton_iterations']} Newton iterations, "
             f"residual {_num(d['residual'], '.2e')}, wall time {d['wall_time_s']:.2f} s")
    if not d["success"]:
        lines.append(f"FAILED (status {d['status']}): {d['message']}")
        lines.append(f"  {stats}")
        lines += [f"  also tried, and failed: {how}" for how in d.get("recovery_failed", ())]
        return "\n".join(lines + _warning_lines(d)) + "\n"
    lines.append(f"solved: {d['message']}")
    extra = f", {d['refreshes']} refresh(es) of the shape-dependent loads" if d["refreshes"] else ""
    if d.get("stiffness_continuation"):
        extra += f", stiffness continuation in {len(d['stiffness_continuation'])} steps"
    if d.get("seabed_continuation"):
        extra += f", seabed-stiffness continuation in {len(d['seabed_continuation'])} steps"
    if d.get("load_continuation"):
        extra += f", load continuation in {len(d['load_continuation'])} steps"
    lines.append(f"  {stats}{extra}")
    if d.get("plan_turn_deg"):
        lines.append(turn_note(d["plan_turn_deg"]))
    lines.append(f"  {'end':<8}{'T (eff.)':>13}{'P (wall)':>13}{'phi (deg)':>12}{'theta (deg)':>13}"
                 f"{'from vertical (deg)':>21}   position (m)")
    for which in ("bottom", "top"):
        e = d["ends"][which]
        pos = ", ".join(f"{round(v, 3) + 0.0:.3f}" for v in e["position_m"])  # + 0.0: no "-0.000"
        lines.append(f"  {which:<8}{si(e['T_N'], 'N'):>13}{si(e['P_N'], 'N'):>13}{e['phi_deg']:>12.3f}"
                     f"{e['theta_deg'] + 0.0:>13.3f}{e['from_vertical_deg']:>21.3f}   ({pos}){_heights(e)}")
    td = d.get("touchdown")
    if td:
        lines.append(f"  touchdown at s = {td['s']:.2f} m, x = {td['x']:.2f} m, z = {td['z'] + 0.0:.2f} m "
                     f"(T = {si(td['T'], 'N')}, max penetration {td['max_penetration'] * 1e3:.1f} mm)")
    else:
        lines.append("  touchdown: none")
    c, m = d["max_curvature"], d["max_bending_moment"]
    lines.append(f"  max curvature {c['value']:.4g} rad/m at s = {c['s']:.2f} m (y = {c['y'] + 0.0:.2f} m)")
    if not d.get("cable"):    # a cable's model has no bending moment (EI = 0): nothing to report
        lines.append(f"  max bending moment {si(m['value'], 'N m')} at s = {m['s']:.2f} m (y = {m['y'] + 0.0:.2f} m)")
    for label, t in (("max", d.get("max_effective_tension")), ("min", d["min_effective_tension"])):
        if t is not None:   # the largest need not be at the top: a lazy wave's is at its buoyancy section's foot
            lines.append(f"  {label} effective tension {si(t['value'], 'N')} at s = {t['s']:.2f} m "
                         f"(y = {t['y'] + 0.0:.2f} m)")
    return "\n".join(lines + _warning_lines(d)) + "\n"


def _heights(end: Mapping[str, Any]) -> str:
    """``, 20.00 m below the surface, 980.00 m above the seabed`` for an end in water, else ``""``."""
    below, above = end.get("below_surface_m"), end.get("above_seabed_m")
    if below is None or above is None or not (math.isfinite(below) and math.isfinite(above)):
        return ""
    below, above = round(below, 2) + 0.0, round(above, 2) + 0.0          # + 0.0: no "-0.00"
    where = f"{below:.2f} m below the surface" if below >= 0 else f"{-below:.2f} m above the surface"
    return f", {where}, {above:.2f} m above the seabed"


def _warning_lines(d: Mapping[str, Any]) -> list[str]:
    """``WARNING: ...`` lines, one per warning of the summary (none: no lines)."""
    return [f"  WARNING: {w}" for w in d.get("warnings", ())]


def format_step(rec: StepRecord, parameter: str, monitor: str) -> str:
    """One progress line: step, parameter, monitored output, Newton iterations, status."""
    value = rec.outputs[monitor]
    return (f"step {rec.step:3d}{' (branch 1)' if rec.branch else ''}: {parameter} = {rec.parameter:.8g}, "
            f"{monitor} = {value:.6g}, {rec.iterations} Newton iterations, error estimate "
            f"{rec.error_estimate:.1e}, {rec.status}")


def format_event(ev: dict, parameter: str, reason: bool = True) -> str:
    """One event: kind, where (with its bracket) and between which steps; for an unconfirmed
    sign change of the bifurcation test also why it is not a bifurcation (unless ``reason`` is
    False: :func:`format_branch` puts it on a line of its own)."""
    text = (f"{ev['kind']} at {parameter} = {ev['parameter']:.10g} (+- {ev['lam_tol']:.1e}"
            f"{'' if ev['converged'] else ', not converged'}) between steps {ev['step'] - 1} and {ev['step']}")
    if reason and ev.get("reason"):
        text += f": {_unconfirmed_why(ev)}"
    return text


def _unconfirmed_why(ev: dict) -> str:
    """Why a sign change is not reported as a bifurcation, or why a location did not converge (``reason``)."""
    return f"not confirmed as a bifurcation: {ev['reason']}" if ev["kind"] != "bifurcation" else ev["reason"]


def format_branch(branch: SceneBranch) -> str:
    """The branch summary ``riser solve --continue`` prints (newline-terminated)."""
    b, req = branch, branch.request
    name = b.name
    unit = f" {b.path.unit}" if b.path.unit not in ("", "1") else ""
    start = b.points[0].parameter if b.points else req.start if req.start is not None else \
        (b.failure or {}).get("parameter")
    start_text = "its scene value" if start is None else f"{start:g}"
    lines = [f"scene {b.scene.name}: continuation in {name}{unit} from {start_text} to {req.to:g} "
             f"({req.method}, variant {b.variant})"]
    lines.append(("done: " if b.success else "STOPPED: ") + b.message)
    if b.lifted:
        lines.append("  the scene is planar at some values and 3-D at others: the 3-D model at every value")
    if b.scene.plan_turn:
        lines.append(turn_note(b.scene.plan_turn))
    lines.append(f"  {len(b.points)} points, wall time {b.wall_time:.2f} s")
    if b.points and math.isfinite(b.tol):
        worst = max(p.error_estimate for p in b.points)
        lines.append(f"  error estimate at most {worst:.1e} (tol {b.tol:g}; {b.points_above_tol} points above tol)")
    if b.failure:
        f = b.failure
        lines.append(f"  failed at step {f['step']}: {name} = {f['parameter']:.10g}, "
                     f"{f.get('residual_measure', 'relative')} residual {f['residual']:.2e}: {f['reason']}")
        lines.extend(f"  WARNING (the start): {w}" for w in f.get("warnings", ()))
    for ev in b.events:
        lines.append(f"  {format_event(ev, name, reason=False)}; {req.monitor} = {ev['outputs'][req.monitor]:.6g}")
        if ev.get("reason"):
            lines.append(f"    {_unconfirmed_why(ev)}")
    if not b.events:
        lines.append("  no folds or bifurcations detected")
    if b.points:
        first, last = b.points[0], b.points[-1]
        lines.append(f"  {req.monitor}: {first.outputs[req.monitor]:.6g} at {first.parameter:g} -> "
                     f"{last.outputs[req.monitor]:.6g} at {last.parameter:g}")
    for w in b.validity_warnings():
        lines.append(f"  WARNING (from {name} = {w['parameter']:.6g}, {w['points']} of {len(b.points)} points): "
                     f"{w['warning']}")
    return "\n".join(lines) + "\n"


def _period(value: float) -> str:
    return "inf (real)" if not math.isfinite(value) else f"{value:.6g}"


def format_modes(result: SceneModes) -> str:
    """The text table of ``riser modes`` (pure: a SceneModes -> str).

    With the undamped modes (``scene_modes(undamped=True)``) three more columns: the
    paired undamped mode's period and damping ratio, and the MAC of the pairing.
    """
    info = result.info
    about = f"static {info.get('static_variant')}" + (" seen in 3-D (out-of-plane modes)" if info.get("out_of_plane")
                                                      else "")
    free = result.undamped
    paired = any(m.undamped is not None for m in result.modes)
    lines = [f"scene {result.scene.name}: {result.message}",
             f"dynamic variant {info.get('variant')} about {about}; "
             f"{len(result.problem.segments)} Chebyshev segment(s) ("
             + ("joins at " + ", ".join(f"{s:.6g}" for s in info["joins"]) + " m"
                if info.get("joins") else "no joins")
             + f"), degree {info.get('degree')}, {info.get('unknowns')} unknowns",
             f"{'mode':>4s} {'period [s]':>12s} {'freq [Hz]':>12s} {'damping':>10s} {'direction':>12s} "
             f"{'rel. error':>10s} {'Re lambda [1/s]':>16s} {'Im lambda [1/s]':>16s}"
             + (f" {'undamped T [s]':>14s} {'undamped damping':>16s} {'MAC':>6s}" if paired else "")]
    for m in result.modes:
        row = (f"{m.index:4d} {_period(m.period):>12s} {m.frequency_hz:12.6g} {m.damping_ratio:10.3e} "
               f"{m.direction + f' ({m.direction_share:.0%})':>12s} {m.error_estimate:10.1e} "
               f"{m.eigenvalue.real:16.8e} {m.eigenvalue.imag:16.8e}")
        if paired:
            u = m.undamped
            row += (f" {_period(u.period):>14s} {u.damping_ratio:16.3e} {m.undamped_match:6.3f}" if u is not None
                    else f" {'-':>14s} {'-':>16s} {'-':>6s}")
        lines.append(row)
    if free is not None:
        lines.append(f"undamped (drag coefficients C_Dn = C_Dt = 0, no structural or seabed damping, added mass kept): {free.message}")
    lines.extend(f"WARNING (static state): {w}" for w in result.static_warnings)
    lines.append(f"stability: {result.verdict}")
    return "\n".join(lines) + "\n"
