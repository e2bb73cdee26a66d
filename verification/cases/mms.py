"""Area ``mms``: observed orders of the static solver on manufactured solutions.

One case per (manufactured case, boundary-condition set) of
:mod:`verification.builders.mms` (every BC set for the smooth static2d and
static3d cases, the clamped-loaded set for the property jumps), one record per
order 4, 6, 8: the observed order on the finest pair of uniformly refined
meshes against the scheme's 2K - 2, with the error-vs-h curve as its figure.
The time-domain solver's studies (orders in time and space, II.112) are
registered by :mod:`verification.cases.mms_dynamic`, imported at the end.
"""
from __future__ import annotations

import functools

from ..builders.mms import BC_SETS, LENGTH, LEVELS, ConvergenceStudy, convergence_study, order_figure
from ..registry import Case, Measurement, register

#: |observed - expected| allowed on the finest pair of levels (tests/test_mms.py
#: uses the same): the levels are in the asymptotic range and >= 20x above the
#: round-off floor, which shifts the fitted order by <= 0.07 at order 8 (mms.LEVELS).
ORDER_TOLERANCE = 0.1

#: (manufactured case, BC set) pairs registered: every BC set for the smooth
#: cases, the clamped-loaded set for the property jumps.
STUDIES = tuple([(name, bc) for name in ("static2d", "static3d") for bc in BC_SETS]
                + [(name, "clamped-loaded") for name in ("jump2d", "jump3d")])
ORDERS = (4, 6, 8)

#: Meshes of the registered studies: LEVELS with one coarser level in front, so that
#: each study has 5 meshes (4 refinements) while the judged finest pair is LEVELS'
#: own.  The jumps need an even number of intervals (the join at L/2 is a mesh
#: point), so their order-8 study adds 6 intervals between 4 and 8 instead of 1.
REGISTERED_LEVELS = {4: (4,) + LEVELS[4], 6: (2,) + LEVELS[6], 8: (1,) + LEVELS[8]}
JUMP_LEVELS_ORDER_8 = (2, 4, 6, 8, 16)


def registered_levels(name: str, order: int) -> tuple[int, ...]:
    """The meshes (numbers of uniform intervals) of a registered study."""
    if name.startswith("jump") and order == 8:
        return JUMP_LEVELS_ORDER_8
    return REGISTERED_LEVELS[order]


def error_figure(study: ConvergenceStudy, command: str) -> dict:
    """The error-vs-h figure of a static study (:func:`order_figure`)."""
    return order_figure(f"MMS {study.case}, {study.bc_set}, order {study.order}: observed {study.finest_order:.2f}",
                        [LENGTH / n for n in study.intervals], study.errors, study.order, "h [m]",
                        "max relative error at the mesh points [-]", "collocation", command)


def convergence_case(name: str, bc_set: str) -> list[Measurement]:
    """One record per order: the observed order on the finest pair of the registered levels."""
    out = []
    command = f"riser verify -k 'mms.{name}.{bc_set}' --force"
    for order in ORDERS:
        study = convergence_study(name, bc_set, order, registered_levels(name, order))
        out.append(Measurement(
            value=study.finest_order, reference=float(study.order), variant=f"{name}/{bc_set}/order {order}",
            details={"h": [LENGTH / n for n in study.intervals], "intervals": list(study.intervals),
                     "error": list(study.errors), "observed": list(study.observed),
                     "newton_iterations": list(study.niter), "expected_order": study.order,
                     "case": name, "bc_set": bc_set, "order": order,
                     "figures": [error_figure(study, command)]}))
    return out


def register_cases() -> None:
    """One case per (manufactured case, BC set), a record per order."""
    for name, bc_set in STUDIES:
        register(Case(
            name=f"mms.{name}.{bc_set}", area="mms", variant="static2d" if name.endswith("2d") else "static3d",
            reference="the scheme's order 2K - 2 at the mesh points (Lobatto IIIA, K = 3, 4, 5); manufactured "
                      "solution with the source q = w*' - f(s, w*; p) derived symbolically from the "
                      "first-order system (Salari & Knupp, SAND2000-1444)",
            metric="observed_order", tolerance=ORDER_TOLERANCE,
            tolerance_reason="the order asked is within 0.1 over >= 4 refinements (here 5 meshes); the judged "
                             "finest pair of uniform levels is in the asymptotic range (consecutive orders agree "
                             "to 0.05) and >= 20x above the round-off floor, which moves the order by <= 0.07 "
                             "at order 8",
            compute=functools.partial(convergence_case, name, bc_set)))


register_cases()

# The time-domain solver's studies: their own module, registered with this area's cases.
from . import mms_dynamic  # noqa: E402,F401
