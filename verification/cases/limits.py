"""Area ``limits``: solver results in limits with closed forms, and the curves they lie on.

* ``limits.buckling.*``: Euler columns on four supports, the EA-independence of
  the critical load, the heavy column, the post-buckled elastica (with its shapes
  and load-deflection curves as figures), the ends-meet bifurcation, Greenhill's
  twisted rod (with the interaction curve), an anisotropic rod and its mode
  planes -- continuation on static2d/static3d (:mod:`verification.builders.columns`,
  :mod:`verification.builders.rods`) against :mod:`verification.references.statics`;
* ``limits.catenary.*``: the cable variant against Irvine's elastic catenary
  (end values, and the shape and tension at the mesh points as figures), on an
  elastic seabed, and static2d as EI -> 0 (:mod:`verification.builders.cables`);
* ``limits.helix``: the Kirchhoff helix in static3d
  (:mod:`verification.builders.helix`, :mod:`verification.references.helix`);
* ``limits.printed.*``: the numbers ``riser solve --json`` and ``riser solve
  --continue ... --json`` print for scenes a user would write -- the touchdown
  and end tensions of a cable on an elastic seabed, the end tensions of a
  suspended cable, the post-buckled elastica's deflection and chord along the
  branch -- through the command line's own code
  (:mod:`verification.builders.user_path`), against the closed forms.

A case that computes a curve carries it: its records hold the figure specs
(``details["figures"]``, :mod:`report.figures`) and the point-by-point
comparisons beside the judged numbers.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from solvers import catenary

from ..builders import cables as cab
from ..builders import user_path as up
from ..builders.columns import (EA_SOFT, EA_STIFF, EI, I2, INTERVALS, LENGTH, ORDER, Critical, ElasticaBranch,
                                elastica_branch, euler_critical_load, heavy_column_critical_load)
from ..builders.helix import SECTIONS, TURNS, helix_errors, solve_helix
from ..builders.rods import GREENHILL_THRUSTS, anisotropic_buckling, greenhill_thrust, greenhill_torque
from ..references import statics as ref
from ..references.helix import EI as HELIX_EI
from ..registry import Case, Measurement, register, verify_command

#: The scheme of the buckling cases, quoted by their tolerance reasons.
SCHEME = (f"order-{ORDER} Lobatto IIIA on {INTERVALS} intervals: discretisation error measured "
          f"<= 5e-11 on the critical loads (O(h^8))")
#: The same scheme on the post-buckled shapes (builders/columns.py, module docstring).
SHAPE_SCHEME = (f"order-{ORDER} Lobatto IIIA on {INTERVALS} intervals: error O(h^8) at the mesh points, "
                "measured <= 3e-10 on the elastica observables")


# =========================================================================== #
# buckling                                                                    #
# =========================================================================== #
def critical_measurement(c: Critical, variant: str, **details) -> Measurement:
    """The record of a critical load found by continuation, with how it was located."""
    return Measurement(value=c.value, reference=c.reference, variant=variant,
                       details={"lam_tol": c.lam_tol, "located": bool(c.converged), "steps": c.steps,
                                "order": ORDER, "intervals": INTERVALS, "continuation_time": c.wall_time,
                                **details})


def euler_case() -> list[Measurement]:
    """P_cr L^2/EI of the column on each of the four supports."""
    return [critical_measurement(euler_critical_load(s), s, EA=EA_STIFF) for s in
            ("pinned-pinned", "clamped-free", "clamped-clamped", "clamped-pinned")]


def extensible_case() -> list[Measurement]:
    """P_cr L^2/EI at EA = 100 EI/L^2, beside the extensible elastica's value it must not take."""
    c = euler_critical_load("pinned-pinned", EA_SOFT)
    reissner = EA_SOFT / 2 * (1 - math.sqrt(1 - 4 * math.pi ** 2 * EI / (EA_SOFT * LENGTH ** 2)))
    return [critical_measurement(c, "pinned-pinned", EA=EA_SOFT, extensible_elastica_value=reissner)]


def self_weight_case() -> list[Measurement]:
    """q L^3/EI of the heavy column, continuation in the weight."""
    return [critical_measurement(heavy_column_critical_load(), "clamped-free, self-weight")]


#: The metric names of the elastica's observables: the deflection and the chord are over L.
ELASTICA_LABELS = {"alpha": "alpha", "deflection": "deflection/L", "chord": "chord/L"}


def elastica_point_measurements(branch: ElasticaBranch, name: str) -> list[Measurement]:
    """alpha, deflection/L and chord/L at each P/P_cr of LOAD_RATIOS against the elliptic integrals;
    the first record carries each of the three against P/P_cr as a figure."""
    out, figs = [], []
    for metric in ("alpha", "deflection", "chord"):
        units = "rad" if metric == "alpha" else ""
        ratios = [p["ratio"] for p in branch.points]
        figs.append({"title": f"{name}: {ELASTICA_LABELS[metric]} against P/P_cr", "x_label": "P/P_cr [-]",
                     "y_label": f"{ELASTICA_LABELS[metric]} [{units or '-'}]", "log_x": False, "log_y": False,
                     "kind": "line",
                     "series": [{"label": "computed", "x": ratios, "y": [p[metric] for p in branch.points],
                                 "role": "computed"},
                                {"label": "reference", "x": ratios, "y": [p["ref_" + metric] for p in branch.points],
                                 "role": "reference"}],
                     "command": verify_command(name)})
    for p in branch.points:
        for metric in ("alpha", "deflection", "chord"):
            out.append(Measurement(value=p[metric], reference=p["ref_" + metric], variant=f"P/P_cr={p['ratio']:g}",
                                   metric=ELASTICA_LABELS[metric], units="rad" if metric == "alpha" else "",
                                   details={"support": branch.support, "order": ORDER, "intervals": INTERVALS,
                                            "EA": EA_STIFF, "continuation_time": branch.wall_time}))
    out[0] = dataclasses.replace(out[0], details={**out[0].details, "figures": figs})
    return out


def elastica_shape_measurements(branch: ElasticaBranch, command: str) -> list[Measurement]:
    """max |(x, y) - closed-form shape| / L at the mesh points, per P/P_cr; the shapes as a figure.

    The closed form is :func:`verification.references.statics.elastica_shape`; the
    column may buckle to either side, so the lateral deflection takes the computed
    side.  The first record carries the figure of every shape.
    """
    support, disc = branch.support, branch.setup.disc
    idx = disc.mesh_point_indices
    ix, iy = I2["x"], I2["y"]
    series, out = [], []
    dense = np.linspace(0.0, LENGTH, 300)
    for target in branch.result.targets:
        ratio = target.lam / branch.P_cr
        w = disc.unpack(target.U)
        lateral, along = ref.elastica_shape(disc.s[idx], ratio, support)
        sign = 1.0 if w[ix, idx][int(np.argmax(np.abs(w[ix, idx])))] >= 0 else -1.0
        diff = float(max(np.max(np.abs(w[ix, idx] - sign * lateral)), np.max(np.abs(w[iy, idx] - along)))) / LENGTH
        out.append(Measurement(value=diff, reference=0.0, variant=f"P/P_cr={ratio:.6g}", metric="max_diff[x, y]/L",
                               details={"support": support, "mesh_points": int(len(idx)),
                                        "order": ORDER, "intervals": INTERVALS}))
        lat_d, along_d = ref.elastica_shape(dense, ratio, support)
        series.append({"label": f"P/P_cr = {ratio:.3g}, collocation", "x": w[ix, idx].tolist(),
                       "y": w[iy, idx].tolist(), "role": "computed"})
        series.append({"label": f"P/P_cr = {ratio:.3g}, elliptic functions", "x": (sign * lat_d).tolist(),
                       "y": along_d.tolist(), "role": "reference"})
    fig = {"title": f"{support} elastica: post-buckled shapes", "x_label": "lateral deflection x [m] (L = 1 m)",
           "y_label": "along the load y [m]", "log_x": False, "log_y": False, "kind": "line", "aspect_equal": True,
           "series": series, "command": command}
    out[0] = dataclasses.replace(out[0], details={**out[0].details, "figures": [fig]})
    return out


def load_deflection_measurement(branch: ElasticaBranch, command: str) -> Measurement:
    """max |deflection - closed form|, |alpha - closed form| over every point of the branch above
    P_cr, with the deflection and end rotation against P/P_cr as figures."""
    support = branch.support
    pts = [(p.lam / branch.P_cr, p.observables) for p in branch.result.points
           if p.observables and p.lam >= branch.P_cr]
    # The closed form as a function of the load covers the branch up to its largest load.
    top = max(r for r, _ in pts)
    ratios = np.linspace(1.0 + 1e-6, top, 120)
    closed = [ref.elastica_from_load(float(r), support) for r in ratios]
    errors = [max(abs(obs["deflection"] - ref.elastica_from_load(r, support).deflection_ratio),
                  abs(obs["alpha"] - ref.elastica_from_load(r, support).alpha)) for r, obs in pts if r > 1.0 + 1e-9]
    figs = []
    for key, label, attr, units in (("deflection", "deflection / L", "deflection_ratio", "[-]"),
                                    ("alpha", "end rotation alpha" if support == "clamped-free" else "end slope alpha",
                                     "alpha", "[rad]")):
        figs.append({"title": f"{support} elastica: {label} against the load", "x_label": "P/P_cr [-]",
                     "y_label": f"{label} {units}", "log_x": False, "log_y": False, "kind": "scatter",
                     "command": command,
                     "series": [{"label": "continuation (static2d collocation)", "x": [r for r, _ in pts],
                                 "y": [o[key] for _, o in pts], "role": "computed"},
                                {"label": "elliptic integrals", "x": ratios.tolist(),
                                 "y": [getattr(c, attr) for c in closed], "role": "reference"}]})
    return Measurement(value=max(errors), reference=0.0, variant=support, metric="max_diff[deflection/L, alpha]",
                       details={"branch_points": len(pts), "max_load_ratio": top, "figures": figs})


def elastica_case(support: str) -> list[Measurement]:
    """The post-buckled branch on ``support``: the observables at the load ratios, the shapes at
    the mesh points and every branch point's deflection and rotation, against the closed forms."""
    branch = elastica_branch(support)
    name = f"limits.buckling.elastica.{support}"
    command = verify_command(name)
    return (elastica_point_measurements(branch, name) + elastica_shape_measurements(branch, command)
            + [load_deflection_measurement(branch, command)])


def ends_meet_case() -> list[Measurement]:
    """The bifurcation on the pinned-pinned branch where the ends meet, as P/P_cr."""
    branch = elastica_branch("pinned-pinned")
    bif = [e for e in branch.events if e.kind == "bifurcation"]
    P_cr = ref.critical_load_factor("pinned-pinned")
    value = bif[0].lam / P_cr if bif else math.nan
    return [Measurement(value=value, reference=ref.ends_meet_load_ratio(),
                        details={"lam_tol": bif[0].lam_tol / P_cr if bif else None,
                                 "bifurcations_found": len(bif), "continuation_time": branch.wall_time})]


#: Tolerance of the points on Greenhill's interaction curve (the figure's records).
GREENHILL_CURVE_TOL = 1e-6


def greenhill_case() -> list[Measurement]:
    """Critical thrust at M = pi EI/L and critical torques at GREENHILL_THRUSTS; then the same
    points on the interaction curve P/B + M^2/(4 B^2) = pi^2/L^2, drawn as a figure."""
    out = [critical_measurement(greenhill_thrust(math.pi), "thrust at M = pi EI/L", M=math.pi)]
    for P in GREENHILL_THRUSTS:
        out.append(critical_measurement(greenhill_torque(P), f"torque at P = {P:.6g} EI/L^2", P=P))
    reason = (f"{GREENHILL_CURVE_TOL:g} relative: the 1e-6 asked of a critical load; {SHAPE_SCHEME}; located to a "
              "1e-12 bracket")
    curve, xs, ys = [], [], []
    for P in GREENHILL_THRUSTS:
        c = greenhill_torque(P)
        xs.append(c.value)
        ys.append(P)
        curve.append(Measurement(value=c.value, reference=c.reference, variant=f"P L^2/EI={P:.6g}",
                                 metric="M_cr L/EI", tolerance=GREENHILL_CURVE_TOL,
                                 details={"located": bool(c.converged), "tolerance_reason": reason}))
    c = greenhill_thrust(math.pi)
    xs.append(math.pi)
    ys.append(c.value)
    curve.append(Measurement(value=c.value, reference=c.reference, variant="M L/EI=pi", metric="P_cr L^2/EI",
                             tolerance=GREENHILL_CURVE_TOL, details={"tolerance_reason": reason}))
    M = np.linspace(0.0, 2.0 * math.pi * 1.05, 200)
    fig = {"title": "Greenhill: critical thrust and torque of a pinned rod", "x_label": "M L/EI [-]",
           "y_label": "P L^2/EI [-]", "log_x": False, "log_y": False, "kind": "scatter",
           "command": verify_command("limits.buckling.greenhill"),
           "series": [{"label": "continuation (static3d collocation)", "x": xs, "y": ys, "role": "computed"},
                      {"label": "P/B + M^2/(4B^2) = pi^2/L^2", "x": M.tolist(),
                       "y": [ref.greenhill_critical_thrust(float(m), EI, LENGTH) for m in M], "role": "reference"}]}
    curve[0] = dataclasses.replace(curve[0], details={**curve[0].details, "figures": [fig]})
    return out + curve


def anisotropic_case() -> list[Measurement]:
    """The weak- and strong-axis critical loads of the rod with EI_xi = 2 EI_eta."""
    a = anisotropic_buckling()
    return [critical_measurement(a.weak, "weak axis (EI_eta = 1)"),
            critical_measurement(a.strong, "strong axis (EI_xi = 2)")]


def anisotropic_modes_case() -> list[Measurement]:
    """The out-of-plane share of each buckling mode of the anisotropic rod."""
    a = anisotropic_buckling()
    return [Measurement(value=a.weak_out_of_plane, reference=0.0, variant="weak-axis mode",
                        metric="max|z|/max|x|"),
            Measurement(value=a.strong_out_of_plane, reference=0.0, variant="strong-axis mode",
                        metric="max|x|/max|z|")]


# =========================================================================== #
# the catenary                                                                #
# =========================================================================== #
def catenary_shape_measurements(res, closed) -> list[Measurement]:
    """The cable's x, y and T at the mesh points against the closed form, absolute; the shape
    and the tension along the cable as figures (on the first record)."""
    idx = cab.cable_module().STATE_INDEX
    s = np.asarray(res.mesh, dtype=float)
    w = res.sol(s)
    exact = closed.profile(s)
    pos = float(max(np.max(np.abs(w[idx["x"]] - exact.x)), np.max(np.abs(w[idx["y"]] - exact.y)))) / cab.L
    ten = float(np.max(np.abs(w[idx["T"]] - exact.T)) / np.max(exact.T))
    dense = np.linspace(0.0, cab.L, 400)
    ref_dense = closed.profile(dense)
    command = verify_command("limits.catenary.cable_suspended")
    figs = [
        {"title": "Suspended cable: collocation (cable variant) against the elastic catenary",
         "x_label": "x [m]", "y_label": "y [m]", "log_x": False, "log_y": False, "kind": "line",
         "aspect_equal": True, "command": command,
         "series": [{"label": "collocation, mesh points", "x": w[idx["x"]].tolist(), "y": w[idx["y"]].tolist(),
                     "role": "computed"},
                    {"label": "Irvine (1981) closed form", "x": ref_dense.x.tolist(), "y": ref_dense.y.tolist(),
                     "role": "reference"}]},
        {"title": "Suspended cable: tension along the cable", "x_label": "s [m]", "y_label": "T [N]",
         "log_x": False, "log_y": False, "kind": "line", "command": command,
         "series": [{"label": "collocation, mesh points", "x": s.tolist(), "y": w[idx["T"]].tolist(),
                     "role": "computed"},
                    {"label": "Irvine (1981) closed form", "x": dense.tolist(), "y": ref_dense.T.tolist(),
                     "role": "reference"}]}]
    reason = ("absolute, 1e-8: the global error estimate is driven to 1e-11 of each state's scale "
              "(builders.cables.TOL), leaving a factor > 100, while a missing stretch term "
              "(H s/EA ~ 5e-4 L) is far larger")
    common = {"n_nodes": int(len(s)), "L": cab.L, "w": cab.W, "EA": cab.EA, "dx": cab.DX, "dy": cab.DY,
              "tolerance_reason": reason}
    return [Measurement(value=pos, reference=0.0, metric="max_diff[x, y]/L", tolerance=1e-8, relative=False,
                        details={**common, "figures": figs}),
            Measurement(value=ten, reference=0.0, metric="max_diff[T]/max T", tolerance=1e-8, relative=False,
                        details=common)]


def cable_suspended_case() -> list[Measurement]:
    """End tensions and angles of the suspended cable against the closed form (relative), then
    its shape and tension at the mesh points (absolute) with their figures."""
    res, closed = cab.solve_cable_suspended()
    row = cab.cable_module().STATE_INDEX
    w_end = res.sol(np.array([0.0, cab.L]))
    out = []
    for k, end in enumerate(("A", "B")):
        out.append(Measurement(value=w_end[row["T"], k], reference=closed.end_tensions()[k], metric=f"T_{end}",
                               units="N", details={"n_nodes": len(res.mesh)}))
        out.append(Measurement(value=w_end[row["phi"], k], reference=closed.end_angles()[k], metric=f"phi_{end}",
                               units="rad", details={"n_nodes": len(res.mesh)}))
    return out + catenary_shape_measurements(res, closed)


def cable_touchdown_case() -> list[Measurement]:
    """Where the cable on the elastic seabed touches down, against the corrected rigid-seabed closed form."""
    res, mod, rigid, lam, delta = cab.solve_cable_touchdown()
    s_td = rigid.grounded_length
    _, x_c = cab.locate_crossing(res, mod, cab.Y_SEABED, s_td - 20.0, s_td + 20.0)
    # rigid seabed lowered by delta/2, hang-off correspondingly higher (builders.cables, module docstring)
    shifted = catenary.solve_touchdown(cab.L, cab.W, cab.EA, cab.DX_TD, cab.DY_TD + 0.5 * delta)
    predicted = shifted.touchdown_x + lam
    return [Measurement(value=x_c, reference=predicted, metric="x_touchdown", units="m",
                        details={"x_rigid_closed_form": rigid.touchdown_x, "raw_difference": x_c - rigid.touchdown_x,
                                 "lambda": lam, "delta": delta, "k_seabed": cab.K_SEABED,
                                 "n_nodes": len(res.mesh)})]


def rod_to_cable_case() -> list[Measurement]:
    """The fitted exponent of the end layer width in EI, and whether the outer difference falls with EI."""
    seq, closed = cab.solve_rod_sequence()
    T_A = closed.end_tensions()[0]
    widths = [cab.boundary_layer_width(res, closed, 6.0 * math.sqrt(EI / T_A)) for EI, res in seq]
    outer = [cab.outer_difference(res, closed) for _, res in seq]
    eis = np.array([EI for EI, _ in seq])
    slope_width = float(np.polyfit(np.log(eis), np.log(widths), 1)[0])
    # the outer difference must fall at every step (value 1 when it does)
    decreasing = float(all(b < a for a, b in zip(outer, outer[1:])))
    details = {"EI": eis.tolist(), "EI/(T L^2)": list(cab.EI_RATIOS), "width": widths,
               "width/sqrt(EI/T_A)": [wd / math.sqrt(e / T_A) for wd, e in zip(widths, eis)],
               "outer_difference": outer, "outer_slope": float(np.polyfit(np.log(eis), np.log(outer), 1)[0])}
    return [Measurement(value=slope_width, reference=0.5, metric="layer_width_exponent", details=details),
            Measurement(value=decreasing, reference=1.0, metric="outer_difference_decreasing",
                        tolerance=0.0, details={**details, "tolerance_reason": "a yes/no outcome"})]


# =========================================================================== #
# the helix                                                                   #
# =========================================================================== #
def helix_case() -> list[Measurement]:
    """Triad, position, rotation rate and force of each section's helix against the closed form."""
    out = []
    for GI_p, EA in SECTIONS:
        result, h, steps = solve_helix(GI_p, EA)
        errors = helix_errors(result, h)
        details = {"GI_p": GI_p, "EA": EA, "EI": HELIX_EI, "turns": TURNS, "strain": h.strain,
                   "nodes": int(result.n_nodes), "error_estimate": float(result.error_estimate),
                   "continuation_steps": steps, "angle_ranges_rad": errors["angle_ranges"],
                   "theta_max_rad": errors["theta_max"], "command": verify_command("limits.helix")}
        for metric in ("triad", "position/L", "Omega_b/|Omega|", "F_b/|F|"):
            out.append(Measurement(value=errors[metric], reference=0.0, metric=metric,
                                   variant=f"GI_p/EI={GI_p:g}, EA L^2/EI={EA:g}", details=details))
    return out


# =========================================================================== #
# the printed numbers                                                         #
# =========================================================================== #
#: The catenary of the printed cases (SI): the cable of the catenary cases on a stiff
#: seabed (lambda = sqrt(H'/k) = 0.33 m at k = 1e7 N/m^2), and the suspended span.
PRINTED_CABLE = up.CATENARY_LINE
PRINTED_K, PRINTED_TOL = up.CATENARY_SEABED_STIFFNESS, up.CATENARY_TOL
PRINTED_SPAN = dict(L=1000.0, w=1000.0, EA=1.0e9, dx=800.0, dy=300.0)
#: The elastica of the printed continuation: EA = 1e12 N makes the stretch P/EA <= 1.1e-7.
PRINTED_COLUMN = dict(EI=3.4953e5, L=10.0, EA=1.0e12)
#: Loads along the printed branch that are compared: past P/P_cr = 1.02, where the
#: deflection has grown beyond 0.19 L (below it the branch is close to the bifurcation
#: and the loads are located, not compared).
PRINTED_MIN_RATIO = 1.02


def printed_seabed_catenary_case() -> list[Measurement]:
    """The touchdown and end tensions ``riser solve --json`` prints for a cable on an elastic seabed."""
    c, k = PRINTED_CABLE, PRINTED_K
    doc = up.solve_json(up.catenary_line_text(), "seabed_cable")
    delta = c["w"] / k
    # rigid seabed lowered by delta/2 plus the contact layer lambda (builders/cables.py, module docstring)
    shifted = catenary.solve_touchdown(c["L"], c["w"], c["EA"], c["dx"], c["dy"] + 0.5 * delta)
    H = shifted.H
    lam = math.sqrt(H * (1.0 + H / c["EA"]) / k)
    # on the grounded part the cable lies flat with tension H: x = s (1 + H/EA)
    s_td = (shifted.touchdown_x + lam) / (1.0 + H / c["EA"])
    # the anchor sits at y_b while the grounded cable sinks delta: its layer tilts the end by
    # delta/lambda, a vertical force ~ w lambda at the anchor
    bottom = math.hypot(H, c["w"] * lam)
    rigid = catenary.solve_touchdown(c["L"], c["w"], c["EA"], c["dx"], c["dy"])
    common = {**c, "k_seabed": k, "lambda": lam, "delta": delta, "rigid_grounded_length": rigid.grounded_length,
              "message": doc["message"], "warnings": doc["warnings"], "user_command": "riser solve SCENE --json"}
    return [
        Measurement(value=doc["touchdown"]["s"], reference=s_td, metric="touchdown s", units="m",
                    tolerance=2e-5, relative=False,
                    details={**common, "tolerance_reason": "the root of the solution's polynomial, placed to ~1e-8 "
                             "x 1400 m = 1.4e-5 m by the solution's accuracy (tol 1e-8), beside the O(lambda^3/R^2) "
                             "= 3e-8 m of the contact matching; a grid reading misses by up to 4.5 m"}),
        Measurement(value=doc["ends"]["bottom"]["T_N"], reference=bottom, metric="T at the anchor", units="N",
                    details=common),
        Measurement(value=doc["ends"]["top"]["T_N"], reference=shifted.end_tensions()[1], metric="T at the hang-off",
                    units="N", details=common),
    ]


def printed_suspended_catenary_case() -> list[Measurement]:
    """The end tensions ``riser solve --json`` prints for a cable hanging between two points."""
    c = PRINTED_SPAN
    doc = up.solve_json(up.cable_text(c["L"], c["w"], c["EA"], c["dx"], c["dy"], None, PRINTED_TOL),
                        "suspended_cable")
    closed = catenary.solve_suspended(c["L"], c["w"], c["EA"], c["dx"], c["dy"])
    T0, T1 = closed.end_tensions()
    details = {**c, "message": doc["message"], "warnings": doc["warnings"], "user_command": "riser solve SCENE --json"}
    return [Measurement(value=doc["ends"][which]["T_N"], reference=T, metric=f"T at the {which} end", units="N",
                        details=details) for which, T in (("bottom", T0), ("top", T1))]


def printed_elastica_case() -> list[Measurement]:
    """Deflection and chord that ``riser solve --continue ends.top.force.y --switch-branch --json`` prints
    along the buckled branch of the weightless pinned-pinned column, against the elastica."""
    c = PRINTED_COLUMN
    p_cr = math.pi ** 2 * c["EI"] / c["L"] ** 2
    doc = up.continue_json(up.column_text(c["EI"], c["L"], c["EA"], -0.9 * p_cr, 1e-9, 0.0), "ends.top.force.y",
                           -3.0 * p_cr, 20, "lateral_deflection_m", True, "column")
    rows = []
    for point in doc["points"]:
        ratio = -point["parameter"] / p_cr
        if point["branch"] != 1 or ratio < PRINTED_MIN_RATIO:
            continue
        closed = ref.elastica_from_load(ratio, "pinned-pinned")
        rows.append((ratio, abs(point["lateral_deflection_m"]) / c["L"], closed.deflection_ratio,
                     point["top_y_m"] / c["L"], closed.chord_ratio))
    if not rows:
        raise RuntimeError(f"the continuation printed no point of the buckled branch: {doc['message']}")
    rows = np.array(rows)
    details = {**c, "P_cr": p_cr, "points": len(rows), "P/P_cr": rows[:, 0].tolist(), "message": doc["message"],
               "events": [{"kind": e["kind"], "P/P_cr": -e["parameter"] / p_cr} for e in doc["events"]],
               "user_command": "riser solve SCENE --continue ends.top.force.y --to -3Pcr --switch-branch --json"}
    return [Measurement(value=float(np.max(np.abs(rows[:, 1] - rows[:, 2]))), reference=0.0,
                        metric="max |deflection/L - closed form|", details=details),
            Measurement(value=float(np.max(np.abs(rows[:, 3] - rows[:, 4]))), reference=0.0,
                        metric="max |chord/L - closed form|", details=details),
            # the one bifurcation of the branch is P_cr; where the ends meet (2.18 P_cr) the test function
            # changes sign on a near-degenerate rotation of the loop, which is not a confirmed event
            Measurement(value=float(sum(e["kind"] == "bifurcation" for e in doc["events"])), reference=1.0,
                        metric="confirmed bifurcations printed", units="", tolerance=0.0, relative=False,
                        details={**details, "tolerance_reason": "a count"}),
            Measurement(value=next((e["P/P_cr"] for e in details["events"] if e["kind"] == "bifurcation"), math.nan),
                        reference=1.0, metric="printed bifurcation P/P_cr", units="", tolerance=1e-8, relative=True,
                        details={**details, "tolerance_reason": "P_cr = pi^2 EI/L^2 for any EA in this model; the "
                                 "weight (g = 1e-9) moves it by ~1e-10 relative, and the event is located to the "
                                 "continuation's parameter tolerance (~1e-12 relative)"})]


# =========================================================================== #
# outside the model: the printed warnings                                     #
# =========================================================================== #
#: A straight tube pulled to 40 % strain by its end positions (SI), and a vertical
#: cable pushed down at its sliding top by more than its weight.
STRETCHED = dict(L=10.0, EA=1.0e6, EI=1.0e3, strain=0.4)
PUSHED = dict(L=100.0, EA=1.0e8, mass=1.0, load=5000.0)


def _warned(doc: dict, needle: str) -> Measurement:
    """1 when a printed warning contains ``needle`` (a yes/no outcome), with the warnings in the details."""
    hit = any(needle in w for w in doc["warnings"])
    return Measurement(value=float(hit), reference=1.0, metric=f"warning printed: {needle!r}", units="",
                       tolerance=0.0, relative=False,
                       details={"warnings": doc["warnings"], "tolerance_reason": "a yes/no outcome",
                                "user_command": "riser solve SCENE --json"})


def validity_strain_case() -> list[Measurement]:
    """The largest tension ``riser solve --json`` prints for a tube stretched to 40 % strain, and its warning.

    Straight and vertical, the tube carries T(s) = T_b + w s (w = m g) with
    integral (1 + T/EA) ds = (1 + e) L: T_b = e EA - w L/2, and the largest T,
    at the top, is e EA + w L/2 -- exact in the model (T = EA e, II.13), however
    far beyond the strain it is valid for.
    """
    c = STRETCHED
    doc = up.solve_json(up.string_text(c["L"], c["EA"], c["EI"], 1.0, c["strain"] * c["L"], up.G), "stretched")
    w = 1.0 * up.G
    details = {**c, "message": doc["message"], "warnings": doc["warnings"], "user_command": "riser solve SCENE --json"}
    return [Measurement(value=doc["max_effective_tension"]["value"], reference=c["strain"] * c["EA"] + w * c["L"] / 2,
                        metric="printed max T", units="N", details=details),
            _warned(doc, f"the strain T/EA reaches {c['strain'] + w * c['L'] / 2 / c['EA']:.3g}")]


def validity_compression_case() -> list[Measurement]:
    """The least tension ``riser solve --json`` prints for a cable pushed into compression, and its warning.

    The dead load P at the sliding top and the weight below: T(s) = -P - m g (L - s),
    least at the bottom, -P - m g L.
    """
    c = PUSHED
    doc = up.solve_json(up.pushed_cable_text(c["L"], c["EA"], c["mass"], c["load"]), "pushed_cable")
    least = -c["load"] - c["mass"] * up.G * c["L"]
    details = {**c, "message": doc["message"], "warnings": doc["warnings"], "user_command": "riser solve SCENE --json"}
    return [Measurement(value=doc["min_effective_tension"]["value"], reference=least, metric="printed min T",
                        units="N", details=details),
            _warned(doc, "the cable (EI = 0) is in compression")]


# =========================================================================== #
# registration                                                                #
# =========================================================================== #
def register_cases() -> None:
    """The buckling, catenary and helix cases."""
    register(Case(
        name="limits.buckling.euler", area="limits", variant="static2d",
        reference="Euler: P_cr L^2/EI = pi^2, pi^2/4, 4 pi^2 (Timoshenko & Gere 1961, sec. 2.1-2.3), "
                  "references.statics.critical_load_factor",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"the required 1e-6; {SCHEME}, located to a 1e-12 bracket; EA = 1e12 EI/L^2, "
                         "and this model's critical loads do not depend on EA anyway",
        compute=euler_case))
    register(Case(
        name="limits.buckling.euler_extensible", area="limits", variant="static2d",
        reference="P_cr L^2/EI = pi^2 for any EA in this model (seed II.2 drops e zeta x F'; the "
                  "extensible elastica's P(1 - P/EA) = pi^2 EI/L^2 would give ~11 % more at EA = 100)",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"{SCHEME}; the alternative (stretch factor kept) differs by 0.11, so 1e-6 "
                         "separates the two models by 5 orders of magnitude",
        compute=extensible_case))
    register(Case(
        name="limits.buckling.self_weight", area="limits", variant="static2d",
        reference="q L^3/EI = (3 j/2)^2, j the first zero of J_{-1/3} (Greenhill 1881), "
                  "references.statics.heavy_column_critical_load",
        metric="q L^3/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"the required 1e-6; {SCHEME}; continuation in the parameter W",
        compute=self_weight_case))
    for support in ref.ELASTICA_SUPPORTS:
        register(Case(
            name=f"limits.buckling.elastica.{support}", area="limits", variant="static2d",
            reference="elastica in elliptic integrals (Timoshenko & Gere 1961, sec. 2.7; Love ch. XIX), "
                      "references.statics.elastica_from_load at P/P_cr in LOAD_RATIOS and at every continuation "
                      "point; the shape in Jacobi elliptic functions, x = (2k/lam) cn(u), y = [(2E - K) - "
                      "(2E(am u) - u)]/lam, at the mesh points (clamped-free as half of the pinned-pinned column "
                      "of length 2L), references.statics.elastica_shape",
            metric="alpha, deflection/L, chord/L; max_diff of the shape and of the load-deflection curve",
            tolerance=1e-7,
            tolerance_reason=f"the required 1e-7; order-{ORDER} on {INTERVALS} intervals gives <= 3e-10 "
                             "(h^8; order 6 gives ~1e-8) at the mesh points and the load ratios, and <= 1.4e-9 "
                             "at the continuation's branch points (each a corrected, Newton-converged point; "
                             "measured 1.3e-9 on the pinned-pinned branch to 2.32 P_cr, 1.1e-12 clamped-free); "
                             "EA = 1e12 EI/L^2 moves x, y by <= 2.3e-11 L",
            compute=functools.partial(elastica_case, support)))
    register(Case(
        name="limits.buckling.elastica.ends_meet", area="limits", variant="static2d",
        reference="pinned-pinned elastica: the ends meet (2E(k) = K(k)) at P/P_cr = (2K/pi)^2 ~ 2.183, "
                  "where the roller's horizontal reaction loses its lever arm and det J changes sign",
        metric="P/P_cr", tolerance=1e-7, relative=True,
        tolerance_reason="the post-buckled branch is resolved to ~3e-10; locating a bifurcation on a "
                         "curved branch is limited by round-off over the small singular value (~1e-9)",
        compute=ends_meet_case))
    register(Case(
        name="limits.buckling.greenhill", area="limits", variant="static3d",
        reference="Greenhill (1883): P/B + M^2/(4 B^2) = pi^2/L^2, pinned ends, axial end couple of fixed "
                  "direction (references.statics.greenhill_critical_thrust / _torque)",
        metric="P L^2/EI or M L/EI", tolerance=1e-5, relative=True,
        tolerance_reason=f"the required 1e-5 (1e-6 on the interaction curve's records, each saying so); {SCHEME} "
                         "(measured ~2e-11 with torque); the eigenvalue test locates the double zero to a 1e-12 "
                         "bracket",
        compute=greenhill_case))
    register(Case(
        name="limits.buckling.anisotropic", area="limits", variant="static3d",
        reference="Euler about each principal axis: pi^2 EI_eta/L^2 (weak), pi^2 EI_xi/L^2 (strong)",
        metric="P_cr L^2/EI", tolerance=1e-6, relative=True,
        tolerance_reason=f"{SCHEME}; the two modes are simple crossings of det J",
        compute=anisotropic_case))
    register(Case(
        name="limits.buckling.anisotropic_modes", area="limits", variant="static3d",
        reference="the weak-axis mode deflects along xi = -e_x only, the strong-axis mode along e_z only "
                  "(the planes decouple on the straight rod)",
        metric="out-of-plane ratio", tolerance=1e-8,
        tolerance_reason="the planes decouple exactly; the null vector from 8 inverse iterations near a "
                         "located zero (bracket 1e-12) carries ~1e-12 of the other plane at most",
        compute=anisotropic_modes_case))
    register(Case(
        name="limits.catenary.cable_suspended", area="limits", variant="cable2d",
        reference=f"{cab.IRVINE}: solve_suspended(L=1000 m, w=1 kN/m, EA=1e9 N, dx=800 m, dy=300 m) end "
                  "tensions and angles; x(s), y(s), T(s) at the collocation mesh points",
        metric="end T, phi; max_diff of the shape", tolerance=1e-8, relative=True,
        tolerance_reason="order-8 collocation with the global error estimate driven to 1e-11 of each state's "
                         "scale (measured ~2e-13 at the ends); the closed form is solved by brentq to ~1e-15; "
                         "1e-8 leaves a factor >1000, while a missing stretch term (H s/EA ~ 5e-4 L) or a wrong "
                         "weight moves T by >1e-4 (the shape records: absolute, each saying why)",
        compute=cable_suspended_case))
    register(Case(
        name="limits.catenary.cable_touchdown", area="limits", variant="cable2d_seabed",
        reference=f"{cab.IRVINE}: solve_touchdown on a rigid seabed lowered by delta/2 = w/(2k), plus the contact "
                  "layer lambda = sqrt(H(1+H/EA)/k) (derived in builders/cables.py); the raw difference "
                  "from the rigid closed form (~lambda = 0.083 m at k = 1e7 N/m^2) is in the details",
        metric="x where y crosses y_seabed", tolerance=1e-8, relative=True, units="m",
        tolerance_reason="the small-angle matching leaves O(lambda^3/R^2) ~ 1e-7 m (R = H/w), the solver "
                         "~1e-11 relative: both under 1e-8 x 640 m = 6e-6 m, while dropping the lambda "
                         "correction misses by 1.3e-4 relative and dropping delta/2 by ~1e-7 relative",
        compute=cable_touchdown_case))
    register(Case(
        name="limits.catenary.rod_to_cable", area="limits", variant="static2d",
        reference=f"{cab.IRVINE}; boundary layer of a taut beam (Irvine ch. 3): Omega = kappa_cat (1 - exp(-s/l)), "
                  "l = sqrt(EI/T), at a pinned end; EI/(T_A L^2) = 1e-3 ... 1e-7",
        metric="fitted exponent of the layer width in EI", tolerance=0.02,
        tolerance_reason="the width is sqrt(EI/T_A) (1 - c l/L) with c ~ 2.6 (measured: T and kappa vary by "
                         "O(l/R) across the layer), which biases the fitted slope by ~-0.01 over this range; "
                         "0.02 leaves a factor 2, while a wrong layer law (exponent 1, or 1/4 for a beam on a "
                         "foundation) is off by >= 0.25",
        compute=rod_to_cable_case))
    register(Case(
        name="limits.helix", area="limits", variant="static3d",
        reference="Kirchhoff helix with constant Omega_b (Love ch. XIX; derived in verification.references.helix): "
                  "C(s) = (R(0) exp(s [Omega]x))^T, r(s) by Rodrigues, F_b = (GI_p - EI) Omega_zeta Omega_b",
        metric="max_diff at the mesh points", tolerance=1e-8,
        tolerance_reason="order-8 collocation with the global error estimate driven below 1e-10 of each "
                         "state's scale; the rotation matrix amplifies angle errors by <= 1 per entry and the "
                         "estimate is trusted to a factor 10, leaving 1e-8 a margin of 10; a moment balance "
                         "with (1 + e) zeta x F would miss F_b by the strain e (0.035 and 0.042 at EA = 1e3)",
        compute=helix_case))
    _register_printed()


def _register_printed() -> None:
    register(Case(
        name="limits.printed.seabed_catenary", area="limits", variant="cable2d_seabed",
        reference=f"{cab.IRVINE}: solve_touchdown on a rigid seabed lowered by w/(2k), plus the contact layer "
                  "lambda = sqrt(H(1+H/EA)/k), in arc length s = x/(1 + H/EA); at the anchor sqrt(H^2 + (w "
                  "lambda)^2) (its layer); the rigid grounded length is in the details",
        metric="printed touchdown s and end tensions", tolerance=1e-8, relative=True,
        tolerance_reason="the scene is solved to 1e-8 (order 8): the printed tensions carry that relative error; "
                         "the touchdown (own tolerance 2e-5 m) is the root of the solution's polynomial, placed to "
                         "~1e-8 x 1400 m = 1.4e-5 m by the solution's accuracy, beside an O(lambda^3/R^2) = 3e-8 m "
                         "matching error; an output-grid reading misses by up to a grid spacing (4.5 m), the "
                         "rigid-seabed closed form by lambda = 0.33 m",
        compute=printed_seabed_catenary_case))
    register(Case(
        name="limits.printed.suspended_catenary", area="limits", variant="cable2d",
        reference=f"{cab.IRVINE}: solve_suspended end tensions",
        metric="printed end tensions", tolerance=1e-8, relative=True,
        tolerance_reason="the scene is solved to 1e-8 of each state's scale; the closed form is exact",
        compute=printed_suspended_catenary_case))
    register(Case(
        name="limits.printed.elastica", area="limits", variant="static2d",
        reference="Timoshenko & Gere (1961) 2.7: deflection k/K and chord 2E/K - 1 of the pinned-pinned elastica at "
                  "P/P_cr = (2K/pi)^2 (references.statics.elastica_from_load), at every printed point of the "
                  "buckled branch from 1.02 to 3 P_cr",
        metric="max difference / L", tolerance=3e-7,
        tolerance_reason="the closed forms are inextensible, the scene's EA = 1e12 N stretches by P/EA <= 1.1e-7 "
                         "(chord and deflection move by at most that times L); the continuation's points are "
                         "solved to 1e-9 with the deflection maximised on the continuous solution; a deflection "
                         "read off the 401-point output grid misses by up to ~1e-5 L",
        compute=printed_elastica_case, quick=False))
    register(Case(
        name="limits.validity.large_strain", area="limits", variant="static2d",
        reference="a straight tube pulled to (1 + e) L with e = 0.4: largest T = e EA + m g L/2 (T = EA e, II.13), "
                  "and a printed warning that the strain is beyond the small-strain model's limit",
        metric="printed max T; the warning", tolerance=1e-8, relative=True,
        tolerance_reason="the straight tube is solved to 1e-8 of each state's scale (T linear in s: the "
                         "collocation is exact up to Newton's tolerance); the warning is yes/no",
        compute=validity_strain_case))
    register(Case(
        name="limits.validity.cable_compression", area="limits", variant="cable2d",
        reference="a vertical cable under a 5 kN dead load at its sliding top: least T = -P - m g L, and a "
                  "printed warning that a cable is in compression",
        metric="printed min T; the warning", tolerance=1e-8, relative=True,
        tolerance_reason="T is linear in s, solved to 1e-8 of each state's scale; the warning is yes/no",
        compute=validity_compression_case))


register_cases()
