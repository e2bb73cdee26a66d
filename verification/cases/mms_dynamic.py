"""Area ``mms``, the time-domain solver: observed orders on manufactured solutions (II.112).

One case per manufactured case of :mod:`verification.builders.mms_dynamic`
(planar ``dynamic2d``, II.120, and ``dynamic3d``, II.115), registered with the
static studies of :mod:`verification.cases.mms` (which imports this module):

* ``mms.dynamic2d-time.clamped-loaded``, ``mms.dynamic3d-time.clamped-loaded``:
  the order in time of the generalised-alpha method, one record per
  rho_inf of TIME_RHO (observed order on the finest pair of five step sizes
  against 2, with the error-vs-dt figure), and one record of dt omega_max at
  the coarsest step (< 1: the runs are in the asymptotic range);
* ``mms.dynamic2d-space.loaded-clamped``, ``mms.dynamic3d-space.loaded-clamped``:
  the order in space of the Lobatto IIIA collocation, one record per order 4,
  6 (observed order at the mesh points on the finest pair of five meshes
  against 2K - 2, with the error-vs-h figure), and one record of the error of
  a motion linear in t and cubic in s (the time integration exact).
"""
from __future__ import annotations

import functools

from ..builders.mms import order_figure
from ..builders.mms_dynamic import (CASES, SPACE_END, SPACE_LEVELS, SPACE_STEPS, STUDY_BC_SET, TIME_END,
                                    TIME_INTERVALS, TIME_ORDER, TIME_RHO, DynamicConvergenceStudy,
                                    linear_motion_error, space_study, time_study)
from ..registry import Case, Measurement, register, verify_command

#: |observed - expected| allowed on the finest pair of the five levels (tests/test_mms_dynamic.py
#: asserts it on the last two pairs).  In time: every step resolves every mode of the
#: semi-discrete system (dt omega_max = 0.6 at the coarsest step) and OMEGA dt <= 0.25, so the
#: O(dt^3) remainder moves the fitted order by < 0.01 (measured: successive orders agree to
#: 0.005 from the second pair on), and the finest error (~1e-4) is six decades above Newton's
#: tolerance, the only other error (w* is exact in s).  In space: the meshes resolve the
#: bending length sqrt(EI/T) ~ 40 m, successive orders agree to 0.04 on the finest pairs, and
#: the finest errors (~1e-6, ~2e-9) are >= 20x above Newton's 1e-10 (a shift <= 0.07).
ORDER_TOLERANCE = 0.1
#: The error of a motion exact for both discretisations may be Newton's tolerance on the
#: scaled step (1e-10, solvers.dynamics.driver.NEWTON_TOL) at most; round-off of the scaled
#: collocation system is ~1e-13 (measured).
LINEAR_MOTION_TOLERANCE = 1e-10


def order_measurement(study: DynamicConvergenceStudy) -> Measurement:
    """The record of one study: the observed order on its finest pair against the expected one,
    with the error-vs-dt (time) or error-vs-h (space) figure."""
    command = verify_command(f"mms.{study.case}.{study.bc_set}")
    if study.study == "time":
        level, x_label, label = f"rho_inf {study.rho_inf:g}", "dt [s]", "generalised-alpha"
        y_label = f"max relative error at t = {TIME_END:g} s [-]"
        details = {"dt": list(study.sizes), "steps": list(study.levels), "t_end": TIME_END,
                   "intervals": TIME_INTERVALS, "omega_max": study.omega_max, "dt_omega_max": study.dt_omega_max}
    else:
        level, x_label, label = f"order {study.order}", "h [m]", "collocation"
        y_label = f"max relative error at the mesh points at t = {SPACE_END:g} s [-]"
        details = {"h": list(study.sizes), "intervals": list(study.levels), "order": study.order,
                   "t_end": SPACE_END, "steps": SPACE_STEPS}
    figure = order_figure(f"MMS {study.case}, {study.bc_set}, {level}: observed order in {study.study} "
                          f"{study.finest_order:.2f}", study.sizes, study.errors, study.expected, x_label, y_label,
                          label, command)
    return Measurement(
        value=study.finest_order, reference=float(study.expected), variant=f"{study.case}/{study.bc_set}/{level}",
        details={"error": list(study.errors), "observed": list(study.observed),
                 "newton_iterations": list(study.newton_iterations), "expected_order": study.expected,
                 "case": study.case, "bc_set": study.bc_set, "study": study.study, "rho_inf": study.rho_inf,
                 "collocation_order": study.order, **details, "figures": [figure]})


def time_case(name: str) -> list[Measurement]:
    """One record per rho_inf: the observed order in time on the finest pair; one of dt omega_max."""
    out = [order_measurement(time_study(name, rho)) for rho in TIME_RHO]
    study = time_study(name, TIME_RHO[0])
    out.append(Measurement(
        value=study.dt_omega_max, reference=1.0, variant=f"{name}/{study.bc_set}", metric="dt_omega_max",
        sense="at_most", tolerance=0.0,
        details={"omega_max": study.omega_max, "dt": study.sizes[0], "intervals": TIME_INTERVALS,
                 "collocation_order": TIME_ORDER, "case": name,
                 "tolerance_reason": "a claim, not a measurement error: the coarsest step resolves the "
                                     "fastest mode of the semi-discrete system (dt omega_max < 1), the "
                                     "condition for the observed order to be the asymptotic one"}))
    return out


def space_case(name: str) -> list[Measurement]:
    """One record per collocation order: the observed order at the mesh points on the finest
    pair; one of the error of a motion exact for both discretisations."""
    out = [order_measurement(space_study(name, order)) for order in SPACE_LEVELS]
    bc_set = STUDY_BC_SET["space"]
    variant = CASES[name][0]
    out.append(Measurement(
        value=linear_motion_error(variant), reference=0.0, variant=f"{variant}-linear/{bc_set}",
        metric="linear_motion_error", sense="at_most", tolerance=LINEAR_MOTION_TOLERANCE,
        details={"case": f"{variant}-linear", "t_end": SPACE_END, "collocation_order": TIME_ORDER,
                 "intervals": TIME_INTERVALS,
                 "tolerance_reason": "Newton's tolerance on the scaled step (1e-10) bounds it; round-off "
                                     "of the scaled collocation system is ~1e-13"}))
    return out


def register_cases() -> None:
    """One case per dynamic manufactured case, named mms.<case>.<BC set>."""
    for name, (variant, study) in CASES.items():
        bc_set = STUDY_BC_SET[study]
        if study == "time":
            reference = ("the generalised-alpha method's order 2 in time (Jansen, Whiting & Hulbert, CMAME 190 "
                         "(2000)); manufactured solution cubic in s (exact for Lobatto IIIA, K = 3), "
                         "trigonometric in t, source q = w*_s - f(s, w*; p) - A w*_t derived symbolically "
                         "from the first-order system (II.112)")
            reason = ("the order asked is within 0.1 over 4 refinements of dt (5 step sizes); every step "
                      "resolves every mode (dt omega_max <= 0.6), the O(dt^3) remainder moves the fitted order "
                      "by < 0.01, and the finest error (~1e-4) is 1e6 above Newton's tolerance, the only "
                      "other error (the solution is exact in s)")
            compute = functools.partial(time_case, name)
        else:
            reference = ("the scheme's order 2K - 2 at the mesh points (Lobatto IIIA, K = 3, 4); manufactured "
                         "solution linear in t (integrated exactly by generalised-alpha from the exact rates), "
                         "non-polynomial in s, source q = w*_s - f(s, w*; p) - A w*_t derived symbolically "
                         "from the first-order system (II.112)")
            reason = ("the order asked is within 0.1 over 4 refinements of h (5 meshes); the meshes resolve "
                      "the bending length sqrt(EI/T) ~ 40 m, successive orders agree to 0.04 on the finest "
                      "pairs, and the finest errors are >= 20x above Newton's tolerance 1e-10 (a shift of "
                      "the order by <= 0.07)")
            compute = functools.partial(space_case, name)
        register(Case(name=f"mms.{name}.{bc_set}", area="mms", variant=variant, reference=reference,
                      metric="observed_order", tolerance=ORDER_TOLERANCE, tolerance_reason=reason,
                      compute=compute))


register_cases()
