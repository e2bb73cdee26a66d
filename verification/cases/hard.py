"""Area ``hard``: stress cases of the static solver (near-singular, strongly non-linear).

One case per row of the hard-case matrix (:mod:`verification.builders.hard`):
metric ``converged``, value 1/0, reference 1 -- or 0 at theta = +-pi/2 exactly,
where the right outcome is stopping with status 4 -- with the details of the
shared record conventions (group, converged, status, error, time_s, reason,
command).
"""
from __future__ import annotations

import functools
import math

from analysis.jsonio import json_ready

from ..builders.hard import HardCase, HardResult, hard_cases, run_case
from ..registry import Case, Measurement, register

#: The groups' names in the records (details["group"]).
GROUP_NAMES = {"a": "boundary_layer", "b": "long_stiff", "c": "slack_bottom", "d": "euler_singularity",
               "e": "property_jumps", "f": "buckling"}

#: What each group is checked against (the Case's ``reference``).
GROUP_REFERENCES = {
    "a": "elastic catenary (solvers.catenary; Irvine 1981) away from the end layers, error bound sqrt(EI/H)/L",
    "b": "elastic catenary (solvers.catenary; Irvine 1981)",
    "c": "straight riser T = T0 + W s (exact), or the catenary through the lower end",
    "d": "straight rod along the clamped tangent (exact); at theta = +-pi/2 exactly the Euler angles of "
         "II.14 are singular: the solver must stop with status 4 and say so",
    "e": "no closed form: the solver's global error estimate; bending moment continuous across the joins (II.11)",
    "f": "Euler load pi^2 EI/L^2 and the elastica (Timoshenko & Gere 1961, sec. 2.7), "
         "verification.references.statics.elastica_from_load",
}


def record_measurement(case: HardCase, row: HardResult) -> Measurement:
    """The registry Measurement of one run: metric "converged", value 1.0 / 0.0.

    The reference is the right outcome: 1.0 (converged), or 0.0 for theta = +-pi/2
    exactly, where stopping with the singularity detected (status 4) is right; a
    stop of another kind there is recorded as NaN, which never passes.
    """
    value = 1.0 if row.converged else 0.0
    if not case.expect_converged and not row.converged and row.status != 4:
        value = float("nan")
    error = row.value if math.isfinite(row.value) else None
    details = {"group": GROUP_NAMES[case.group], "group_letter": case.group, "case": row.case,
               "converged": bool(row.converged), "status": int(row.status), "error": error,
               "error_metric": row.metric, "time_s": float(row.wall_time), "n_nodes": int(row.n_nodes),
               "reason": " ".join(row.reason.split()), "expected": "converged" if case.expect_converged else
               "stopped: Euler-angle singularity detected (status 4)",
               "command": f"riser verify -k 'hard.{case.slug}' --force  # or: riser bench hard",
               "case_details": json_ready(row.details)}
    return Measurement(value=value, reference=1.0 if case.expect_converged else 0.0, details=details)


def hard_case(slug: str) -> list[Measurement]:
    """Run the matrix row ``hard.<slug>`` under its budget; its one record."""
    (case,) = [c for c in hard_cases() if c.slug == slug]
    return [record_measurement(case, run_case(case.name, case.group, case.fn))]


def register_cases() -> None:
    """One registry case per row of the matrix (area "hard", metric "converged")."""
    for case in hard_cases():
        register(Case(
            name=f"hard.{case.slug}", area="hard", variant=case.variant,
            reference=GROUP_REFERENCES[case.group], metric="converged", tolerance=0.0,
            tolerance_reason="converged is 1 or 0 (solver status 0 or not): an exact comparison with the "
                             "right outcome" + ("" if case.expect_converged else
                                                "; here 0 = stopped with the singularity detected"),
            compute=functools.partial(hard_case, case.slug),
            quick=case.quick))


register_cases()

from . import hard_time  # noqa: E402,F401  (the time-domain stress cases register on import)
