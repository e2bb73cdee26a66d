"""The registry of verification cases (in the manner of Dedalus's test registry).

A :class:`Case` names what is checked, against which reference (with its
source), by which metric and within which tolerance (with the reason for that
number).  Its ``compute`` function returns :class:`Measurement` s; ``Case.run()``
times it and turns them into :class:`~verification.records.Record` s, judged
against the tolerance and stamped with the code and derivation hashes.

    from verification.registry import cases
    records = [r for case in cases(area="benchmark") for r in case.run()]

Areas (:data:`AREAS`):

``ledger``      the derivation chain agrees with itself: ledger statuses, the
                generated code against the SymPy expressions;
``mms``         manufactured solutions and observed orders of the solvers;
``limits``      solver results in limits with closed forms (the catenary, Euler);
``invariance``  results that must not change under a change of frame or mesh;
``hard``        stress cases (near-singular, strongly non-linear);
``benchmark``   closed-form references and published benchmarks, including the
                self-checks of :mod:`verification.references`;
``dynamics``    linear dynamics and stability: natural frequencies, divergence
                and flutter thresholds, modes of real risers;
``speed``       work-precision and timing data against peers measured in the
                same run (targets judged ``at_least``/``at_most``; curve points
                are ``sense="info"`` data, never timed assertions).

Run ``python -m verification.registry [-k PATTERN] [--area AREA] [--out FILE]``
to print a summary and write the records as JSON Lines.
"""
from __future__ import annotations

import argparse
import dataclasses
import fnmatch
import functools
import math
import sys
import time
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from . import references as ref
from .records import SENSES, Record, code_hash, derivation_hash, within_tolerance, write_records

AREAS = ("ledger", "mms", "limits", "invariance", "hard", "benchmark", "dynamics", "speed")


@dataclasses.dataclass(frozen=True)
class Measurement:
    """One number a case's ``compute`` returns; None fields take the case's value.

    Attributes
    ----------
    value : float
        The measured number.
    reference : float or None
        What it is compared with.
    variant, metric, units : str or None
        Override the case's for this number.
    tolerance : float or None
        Overrides the case's tolerance (the reason must then be in ``details``).
    sense : str or None
        Overrides the case's sense (:data:`verification.records.SENSES`).
    details : dict
        JSON-ready extra information.
    """

    value: float
    reference: float | None
    variant: str | None = None
    metric: str | None = None
    units: str | None = None
    tolerance: float | None = None
    sense: str | None = None
    details: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Case:
    """A verification case.

    Attributes
    ----------
    name : str
        Unique, dotted (e.g. ``"reference.heavy_column.chebyshev"``).
    area : str
        One of :data:`AREAS`.
    variant : str
        The generated variant it exercises, or what it is about (``"reference"``).
    reference : str
        What the values are compared with, and its source.
    metric : str
        What the values measure.
    tolerance : float
        Allowed |value - reference| (times |reference| when ``relative``).
    tolerance_reason : str
        Why the tolerance is that number.
    compute : callable () -> list of Measurement
        Does the work.
    relative : bool
        The tolerance is relative to |reference|.
    sense : str
        ``"two_sided"`` (default), ``"at_least"``, ``"at_most"`` or ``"info"``
        (:func:`verification.records.within_tolerance`).
    units : str
        SI units of the values ("" dimensionless).
    quick : bool
        Runs in a few seconds (the test suite runs the quick cases).
    """

    name: str
    area: str
    variant: str
    reference: str
    metric: str
    tolerance: float
    tolerance_reason: str
    compute: Callable[[], Sequence[Measurement]]
    relative: bool = False
    sense: str = "two_sided"
    units: str = ""
    quick: bool = True

    def __post_init__(self):
        if self.area not in AREAS:
            raise ValueError(f"case {self.name!r}: area {self.area!r} is not one of {AREAS}")
        if not self.tolerance_reason.strip():
            raise ValueError(f"case {self.name!r}: the tolerance needs a reason")
        if self.sense not in SENSES:
            raise ValueError(f"case {self.name!r}: sense {self.sense!r} is not one of {SENSES}")
        if not self.tolerance >= 0.0:
            raise ValueError(f"case {self.name!r}: tolerance must be >= 0, got {self.tolerance!r}")

    @property
    def command(self) -> str:
        """The shell command that reproduces this case's records."""
        return f"riser verify -k '{self.name}' --force"

    def parameters(self) -> dict:
        """What the case is, as JSON-ready data: every field but ``compute``, and
        ``compute``'s identity (module, qualified name, and the arguments of a
        ``functools.partial``).  With the code and derivation hashes this is the
        key under which :mod:`verification.runner` reuses the case's records."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "compute"}
        return {**fields, "compute": _callable_identity(self.compute)}

    def run(self) -> list[Record]:
        """Compute the measurements and return them as judged, stamped records."""
        start = time.perf_counter()
        measurements = list(self.compute())
        wall_time = time.perf_counter() - start
        source_hash = code_hash()
        return [self._record(m, wall_time, source_hash) for m in measurements]

    def _record(self, m: Measurement, wall_time: float, source_hash: str) -> Record:
        tolerance = self.tolerance if m.tolerance is None else m.tolerance
        variant = self.variant if m.variant is None else m.variant
        value = float(m.value)
        reference = None if m.reference is None else float(m.reference)
        sense = self.sense if m.sense is None else m.sense
        details = {"comparison": "relative" if self.relative else "absolute", "sense": sense,
                   "command": self.command, **m.details}
        return Record(area=self.area, 
            case=self.name, variant=variant, metric=self.metric if m.metric is None else m.metric,
            value=value, reference=reference, tolerance=float(tolerance),
            passed=within_tolerance(value, reference, tolerance, self.relative, sense),
            wall_time=wall_time, units=self.units if m.units is None else m.units,
            details=details, code_hash=source_hash,
            derivation_hash=derivation_hash(variant if variant in _generated_names() else None),
        )


def _callable_identity(fn) -> str:
    """A stable text for a callable: ``module:qualname``, with a partial's arguments
    (``repr`` of numbers, strings and tuples is stable; no memory addresses)."""
    if isinstance(fn, functools.partial):
        args = ", ".join([*map(repr, fn.args), *(f"{k}={v!r}" for k, v in sorted(fn.keywords.items()))])
        return f"partial({_callable_identity(fn.func)}, {args})"
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', type(fn).__name__)}"


@functools.lru_cache(maxsize=1)
def _generated_names() -> frozenset:
    import generated
    return frozenset(generated.VARIANTS)


#: Every registered case, in registration order (complete after
#: :func:`load_case_modules`; :func:`cases` calls it).
CASES: list[Case] = []


def register(case: Case) -> Case:
    """Add ``case`` to :data:`CASES` (names must be unique); returns it."""
    if any(c.name == case.name for c in CASES):
        raise ValueError(f"a case named {case.name!r} is already registered")
    CASES.append(case)
    return case


def cases(pattern: str | None = None, area: str | None = None) -> list[Case]:
    """The registered cases whose name matches ``pattern`` and whose area is ``area``.

    ``pattern`` is a shell glob (``fnmatch``: ``*``, ``?``, ``[...]``) on the name;
    without glob characters it is the exact name of a case if one has it, else
    a substring.  None selects all.
    """
    if area is not None and area not in AREAS:
        raise ValueError(f"area {area!r} is not one of {AREAS}")
    load_case_modules()
    exact = [c for c in CASES if c.name == pattern and (area is None or c.area == area)]
    if exact:
        return exact
    if pattern is not None and not any(ch in pattern for ch in "*?["):
        pattern = f"*{pattern}*"
    return [c for c in CASES
            if (area is None or c.area == area)
            and (pattern is None or fnmatch.fnmatchcase(c.name, pattern))]


def run_cases(selected: Iterable[Case]) -> list[Record]:
    """The records of every case in ``selected``, in order."""
    return [r for case in selected for r in case.run()]


# =========================================================================== #
# area "ledger"                                                               #
# =========================================================================== #
def _ledger_status_agreement() -> list[Measurement]:
    """One measurement per status (its entries vs those whose check is consistent with
    it) and one of the number of inconsistent entries (reference 0)."""
    from derivation import ledger
    recs = ledger.records()
    # "corrected" means printed and derived differ; every other status means they agree.
    inconsistent = [r["eq"] for r in recs if bool(r["agree"]) != (r["status"] != "corrected")]
    out = []
    for status, count in ledger.counts_by_status(recs).items():
        consistent = sum(1 for r in recs if r["status"] == status and r["eq"] not in inconsistent)
        out.append(Measurement(value=count, reference=consistent, metric=f"count[{status}]",
                               details={"status": status}))
    out.append(Measurement(value=len(inconsistent), reference=0, metric="inconsistent_entries",
                           details={"entries": inconsistent, "total": len(recs)}))
    return out


register(Case(
    name="ledger.status_agreement", area="ledger", variant="ledger",
    reference="derivation.ledger.check_entry: printed vs derived relation of every numbered equation "
              "(Patrikalakis & Chryssostomidis 1985)",
    metric="entries", tolerance=0.0,
    tolerance_reason="counts are exact: every status must agree with its comparison",
    compute=_ledger_status_agreement, units="entries"))


# --- generated modules against lambdified SymPy -------------------------------- #
#: Nodes and seed of the random states at which generated and SymPy are compared.
GENERATED_NODES = 8
GENERATED_SEED = 20251213


@functools.lru_cache(maxsize=None)
def _lambdified_system(name: str):
    """(system, f, J, A) with f, J, A lambdified entry by entry (no CSE) from the derivation."""
    import sympy as sp
    from derivation import symbols as S
    from derivation.first_order import build_system
    from derivation.features import PRESETS
    system = build_system(PRESETS[name], name)
    args = [S.s, *system.states, *system.params]
    # Flat lists of entries: a Matrix would make NumPy stack constant entries with (M,) arrays.
    f = sp.lambdify(args, list(system.rhs), modules="numpy", cse=False)
    J = sp.lambdify(args, list(system.jacobian()), modules="numpy", cse=False)
    A = sp.lambdify(args, list(system.A), modules="numpy", cse=False) if system.A is not None else None
    return system, f, J, A


def _stack(entries, shape) -> np.ndarray:
    """Flat list of scalars or (M,) arrays -> float array of ``shape`` (last axis M)."""
    M = shape[-1]
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), (M,)) for v in entries]).reshape(shape)


def max_relative_difference(actual: np.ndarray, desired: np.ndarray) -> float:
    """max |actual - desired| / (|desired| + the largest |desired| of its row).

    Relative to the entry, with the row's scale as the floor, so that an entry
    that cancels to ~0 is not judged by its own meaningless relative error.

    Parameters
    ----------
    actual, desired : numpy.ndarray, same shape (rows first)
    """
    desired = np.asarray(desired, dtype=float)
    scale = np.max(np.abs(desired), axis=tuple(range(1, desired.ndim)), keepdims=True)
    err = np.abs(np.asarray(actual, dtype=float) - desired)
    return float(np.max(err / (np.abs(desired) + scale + np.finfo(float).tiny)))


def seeded_inputs(system, nodes: int = GENERATED_NODES, seed: int = GENERATED_SEED):
    """(s (M,), w (N, M), p dict) drawn from ``numpy.random.default_rng(seed)``.

    States in (-1, 1) (Euler angles far from theta = +-pi/2, where II.48-II.50
    divide by cos theta); positive parameters (rigidities, EA, masses) in [2, 3],
    other real ones in [-0.5, 0.5], so that effective rigidities such as
    EI - c^2 J_i (II.109-II.111) stay away from zero; each parameter varies along
    the nodes by a factor in [0.9, 1.1].
    """
    rng = np.random.default_rng(seed)
    n = len(system.states)
    s = np.linspace(0.0, 10.0, nodes)
    w = rng.uniform(-1.0, 1.0, size=(n, nodes))
    ramp = np.linspace(0.9, 1.1, nodes)
    p = {}
    for q in system.params:
        u = rng.uniform()
        p[q.name] = (2.0 + u if q.is_positive else u - 0.5) * ramp
    return s, w, p


def _generated_vs_sympy(name: str) -> list[Measurement]:
    import importlib
    system, f, J, A = _lambdified_system(name)
    module = importlib.import_module(f"generated.{name}")
    s, w, p = seeded_inputs(system)
    n, M = w.shape
    args = [s, *w, *(p[q.name] for q in system.params)]
    parts = {"rhs": (module.rhs(s, w, p), _stack(f(*args), (n, M))),
             "jac": (module.jac(s, w, p), _stack(J(*args), (n, n, M)))}
    f_both, J_both = module.rhs_jac(s, w, p)
    parts["rhs_jac.f"] = (f_both, parts["rhs"][1])
    parts["rhs_jac.J"] = (J_both, parts["jac"][1])
    if A is not None:
        parts["A"] = (module.A(s, p), _stack(A(*args), (n, n, M)))
    return [Measurement(value=max_relative_difference(gen, sym), reference=0.0,
                        metric=f"max_rel_diff[{part}]",
                        details={"nodes": M, "seed": GENERATED_SEED,
                                 "derivation_hash_matches": module.DERIVATION_HASH == system.signature()})
            for part, (gen, sym) in parts.items()]


def _register_generated_cases() -> None:
    from derivation.features import PRESETS
    for name in sorted(PRESETS):
        register(Case(
            name=f"ledger.generated_vs_sympy.{name}", area="ledger", variant=name,
            reference="sympy.lambdify of the derived f, df/dw and A (no CSE), "
                      "derivation.first_order.build_system",
            metric="max_rel_diff", tolerance=1e-12,
            tolerance_reason="both sides evaluate the same expressions in double precision; they "
                             "differ by round-off of a few ulps (~1e-16) amplified by the association "
                             "order CSE introduces over a few dozen operations, far below 1e-12, while a "
                             "wrong term gives an O(1) relative difference",
            compute=functools.partial(_generated_vs_sympy, name)))


_register_generated_cases()


# =========================================================================== #
# area "benchmark": the references reproduced a second way                    #
# =========================================================================== #
#: Cables (H [N], V_A [N], w [N/m], EA [N], L [m]) for the closed-form-vs-ODE check:
#: slack and taut, leaving upwards and downwards, elastic and inextensible.
CATENARY_CABLES = (
    (2.0e5, 1.0e5, 1.0e3, 1.0e9, 1000.0),
    (5.0e4, -3.0e5, 1.0e3, 1.0e9, 1000.0),
    (1.0e6, 0.0, 2.0e3, 5.0e7, 500.0),
    (3.0e3, 0.0, 1.0e2, 1.0e5, 300.0),   # strain up to ~30 %: the stretch terms dominate
    (1.0e5, 2.0e4, 5.0e2, math.inf, 800.0),
)

#: (L, w, EA, dx, dy) for solve_suspended: slack, nearly taut, stretched taut,
#: hairpin (V_A < 0), descending, inextensible.
SUSPENDED_SPANS = (
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (1000.0, 1.0e3, 1.0e9, 990.0, 50.0),
    (1000.0, 1.0e3, 1.0e7, 1010.0, 50.0),
    (1000.0, 1.0e3, 1.0e9, 10.0, 500.0),
    (600.0, 5.0e2, 1.0e8, 400.0, -200.0),
    (1000.0, 1.0e3, math.inf, 700.0, 400.0),
)

#: (L, w, EA, dx, dy) for solve_touchdown: long grounded part, short one, stretchy,
#: inextensible, and one that lifts off the anchor (fully suspended fallback).
TOUCHDOWN_SPANS = (
    (1000.0, 1.0e3, 1.0e9, 800.0, 300.0),
    (2000.0, 1.5e3, 5.0e9, 1700.0, 1000.0),
    (1500.0, 1.0e3, 1.0e6, 1200.0, 400.0),
    (1000.0, 1.0e3, math.inf, 850.0, 200.0),
    (1000.0, 1.0e3, 1.0e9, 940.0, 300.0),
)


def catenary_closed_form_vs_ode(H, V_A, w, EA, L, points: int = 41) -> dict[str, float]:
    """Max differences between the closed form and :func:`references.integrate_catenary`.

    Returns
    -------
    dict
        ``position``: max |dx|, |dy| over the samples divided by L;
        ``tension``: max |dT| divided by the largest T;
        ``angle``: max |dphi| (rad).
    """
    from solvers import catenary
    s = np.linspace(0.0, L, points)
    closed = catenary.catenary_profile(s, H, V_A, w, EA)
    ode = ref.integrate_catenary(s, math.hypot(H, V_A), math.atan2(V_A, H), w, EA)
    return {"position": float(max(np.max(np.abs(closed.x - ode.x)), np.max(np.abs(closed.y - ode.y))) / L),
            "tension": float(np.max(np.abs(closed.T - ode.T)) / np.max(closed.T)),
            "angle": float(np.max(np.abs(closed.phi - ode.phi)))}


def suspended_end_miss(L, w, EA, dx, dy) -> float:
    """|end point of the ODE started with solve_suspended's (H, V_A) - (dx, dy)| / L."""
    from solvers import catenary
    sol = catenary.solve_suspended(L, w, EA, dx, dy)
    T0, phi0 = sol.end_tensions()[0], sol.end_angles()[0]
    ode = ref.integrate_catenary(np.array([0.0, L]), T0, phi0, w, EA)
    return float(math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) / L)


def touchdown_end_miss(L, w, EA, dx, dy) -> tuple[float, bool]:
    """(|ODE end - (dx, dy)| / L, touches down) for solve_touchdown's solution.

    The ODE starts at the touchdown point (x = L_g (1 + H/EA), y = 0) with T = H,
    phi = 0 and runs over the suspended length; a fully suspended solution starts
    at the anchor with its (H, V_A).
    """
    from solvers import catenary
    sol = catenary.solve_touchdown(L, w, EA, dx, dy)
    T0 = math.hypot(sol.H, sol.V_A)
    ode = ref.integrate_catenary(np.array([0.0, sol.suspended_length]), T0, math.atan2(sol.V_A, sol.H),
                                 w, EA, x0=sol.touchdown_x)
    return float(math.hypot(ode.x[-1] - dx, ode.y[-1] - dy) / L), sol.touches_down


def _catenary_ode_case() -> list[Measurement]:
    out = []
    for i, (H, V_A, w, EA, L) in enumerate(CATENARY_CABLES):
        diffs = catenary_closed_form_vs_ode(H, V_A, w, EA, L)
        for what, value in diffs.items():
            out.append(Measurement(value=value, reference=0.0, variant=f"cable{i}", metric=f"max_diff[{what}]",
                                   details={"H": H, "V_A": V_A, "w": w, "EA": EA, "L": L}))
    return out


def _suspended_case() -> list[Measurement]:
    return [Measurement(value=suspended_end_miss(*span), reference=0.0, variant=f"span{i}",
                        details=dict(zip(("L", "w", "EA", "dx", "dy"), span)))
            for i, span in enumerate(SUSPENDED_SPANS)]


def _touchdown_case() -> list[Measurement]:
    out = []
    for i, span in enumerate(TOUCHDOWN_SPANS):
        miss, touches = touchdown_end_miss(*span)
        out.append(Measurement(value=miss, reference=0.0, variant=f"span{i}",
                               details={**dict(zip(("L", "w", "EA", "dx", "dy"), span)),
                                        "touches_down": touches}))
    return out


_CATENARY_TOL_REASON = ("DOP853 at rtol 1e-12 over a few hundred steps accumulates ~1e-11 relative "
                        "error; 1e-9 leaves a factor 100 while a wrong term of the closed form (a "
                        "missing stretch H s/EA is ~1e-4 L here) is far larger")

register(Case(
    name="reference.catenary.closed_form_vs_ode", area="benchmark", variant="reference",
    reference="Irvine, Cable Structures (1981) ch. 1-2, vs solve_ivp of dT/ds = w sin phi, "
              "T dphi/ds = w cos phi, dx/ds = (1 + T/EA) cos phi, dy/ds = (1 + T/EA) sin phi",
    metric="max_diff", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
    compute=_catenary_ode_case))

register(Case(
    name="reference.catenary.suspended_end", area="benchmark", variant="reference",
    reference="solvers.catenary.solve_suspended (H, V_A) integrated by solve_ivp must reach (dx, dy)",
    metric="end_miss/L", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
    compute=_suspended_case))

register(Case(
    name="reference.catenary.touchdown_end", area="benchmark", variant="reference",
    reference="solvers.catenary.solve_touchdown: the suspended part integrated by solve_ivp from the "
              "touchdown point (T = H, phi = 0) must reach the hang-off point",
    metric="end_miss/L", tolerance=1e-9, tolerance_reason=_CATENARY_TOL_REASON,
    compute=_touchdown_case))


_SHOOTING_TOL_REASON = ("shooting with DOP853 at rtol 1e-12 and brentq at xtol 1e-14 reproduces the "
                        "elliptic-integral values to ~1e-12; 1e-9 leaves a factor 1000 for the "
                        "ill-conditioning near P/P_cr = 1 (alpha ~ sqrt(P/P_cr - 1)), while a wrong "
                        "formula (e.g. E/K for 2E/K - 1) is off by O(0.1)")

register(Case(
    name="reference.euler.critical_loads", area="benchmark", variant="reference",
    reference="Timoshenko & Gere (1961) 2.1-2.3: pi^2, pi^2/4, 4 pi^2 and x1^2 (tan x1 = x1), vs "
              "shooting EI y'''' + P y'' = 0 with the 2x2 end-condition determinant",
    metric="P_cr L^2/EI", tolerance=1e-9, relative=True, tolerance_reason=_SHOOTING_TOL_REASON,
    compute=lambda: [Measurement(value=ref.shoot_critical_load_factor(sup),
                                 reference=ref.critical_load_factor(sup), variant=sup)
                     for sup in ref.SUPPORTS]))

#: Loads P/P_cr at which the elastica is checked: just past buckling to large rotations.
ELASTICA_LOADS = (1.01, 1.1, 1.5, 2.0, 3.0)


def _elastica_case(support: str) -> list[Measurement]:
    out = []
    for ratio in ELASTICA_LOADS:
        closed, shot = ref.elastica_from_load(ratio, support), ref.shoot_elastica(ratio, support)
        for field, units in (("alpha", "rad"), ("chord_ratio", ""), ("deflection_ratio", "")):
            out.append(Measurement(value=getattr(shot, field), reference=getattr(closed, field),
                                   variant=f"P/P_cr={ratio:g}", metric=field, units=units))
    return out


for _support in ref.ELASTICA_SUPPORTS:
    register(Case(
        name=f"reference.elastica.{_support.replace('-', '_')}", area="benchmark", variant="reference",
        reference="Timoshenko & Gere (1961) 2.7; Love, Treatise, ch. XIX: k = sin(alpha/2), "
                  "P/P_cr = (2K/pi)^2, chord 2E/K - 1, deflection k/K (pinned) or 2k/K (cantilever), "
                  "vs shooting theta'' + (P/EI) sin theta = 0",
        metric="elastica", tolerance=1e-9, tolerance_reason=_SHOOTING_TOL_REASON,
        compute=functools.partial(_elastica_case, _support)))

#: Chebyshev resolutions of the heavy-column check; the finest is the one judged,
#: the others show the convergence (in the record's details).
HEAVY_COLUMN_NODES = (8, 12, 16, 24)


def _heavy_column_case() -> list[Measurement]:
    estimates = [ref.heavy_column_chebyshev(n) for n in HEAVY_COLUMN_NODES]
    return [Measurement(value=estimates[-1], reference=ref.heavy_column_critical_load(),
                        variant=f"n={HEAVY_COLUMN_NODES[-1]}",
                        details={"convergence": [[n, v] for n, v in zip(HEAVY_COLUMN_NODES, estimates)],
                                 "bessel_zero": ref.bessel_j_minus_third_first_zero()})]


register(Case(
    name="reference.heavy_column.chebyshev", area="benchmark", variant="reference",
    reference="Greenhill (1881): first zero z1 of J_{-1/3}((2/3) sqrt(q L^3/EI)), q L^3/EI = (3 z1/2)^2, vs "
              "Chebyshev collocation of theta'' + (q L^3/EI)(1 - s/L) theta = 0, theta(0) = theta'(L) = 0",
    metric="q L^3/EI", tolerance=1e-10, relative=True,
    tolerance_reason="the collocation converges spectrally (error ~1e-8 at 12 nodes, at round-off "
                     "~1e-12 from 16); 1e-10 is reached with margin at 24 nodes, while a wrong Bessel "
                     "order or argument moves the root by O(1)",
    compute=_heavy_column_case))

#: (M [N m], B [N m^2], L [m]) for the Greenhill check: no torque, moderate, torque
#: that needs a tension (P < 0).
GREENHILL_RODS = ((0.0, 2.0, 1.5), (3.0, 2.0, 1.5), (10.0, 2.0, 1.5), (2.0e5, 1.0e6, 30.0))

register(Case(
    name="reference.greenhill.chebyshev", area="benchmark", variant="reference",
    reference="Greenhill (1883), pinned ends, axial end torque: P/B + M^2/(4 B^2) = pi^2/L^2, vs the smallest "
              "eigenvalue of (-B D^2 + i M D) u = P u (Chebyshev, 40 nodes)",
    metric="P_cr", tolerance=1e-9, relative=True, units="N",
    tolerance_reason="the Hermitian eigenproblem converges spectrally to ~1e-12 relative at 40 nodes for "
                     "modes with < 2 twists of the deflection; 1e-9 leaves margin, while M^2/B^2 for "
                     "M^2/(4 B^2) changes P_cr by O(1)",
    compute=lambda: [Measurement(value=ref.greenhill_chebyshev(M, B, L),
                                 reference=ref.greenhill_critical_thrust(M, B, L),
                                 variant=f"M={M:g},B={B:g},L={L:g}")
                     for M, B, L in GREENHILL_RODS]))


def long_rod_buckling_lengths(M: float, B: float, tension_factor: float,
                              lengths_over: Sequence[float] = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0),
                              nodes: int = 64) -> list[float]:
    """Lengths (m) at which a rod under T = tension_factor * M^2/(4B) buckles, by Chebyshev.

    For each L = f * 2 pi B / M (f in ``lengths_over``) the smallest critical thrust
    P_1(L) is computed numerically (:func:`references.greenhill_chebyshev`); the rod
    buckles when the applied thrust -T reaches it, i.e. P_1(L) <= -T.
    """
    T = tension_factor * M ** 2 / (4.0 * B)
    unit = 2.0 * math.pi * B / M
    return [f * unit for f in lengths_over if ref.greenhill_chebyshev(M, B, f * unit, nodes) <= -T]


def _long_rod_case() -> list[Measurement]:
    M, B = 4.0, 1.0
    out = []
    for factor in (1.02, 0.98):
        buckled = long_rod_buckling_lengths(M, B, factor)
        straight = ref.twisted_rod_stays_straight(M, B, factor * M ** 2 / (4.0 * B))
        # value: 1 when the numerical rod stays straight at every length, 0 when some buckle.
        out.append(Measurement(value=float(not buckled), reference=float(straight),
                               variant=f"T/(M^2/4B)={factor:g}",
                               details={"buckling_lengths": buckled, "M": M, "B": B}))
    return out


register(Case(
    name="reference.greenhill.long_rod_criterion", area="benchmark", variant="reference",
    reference="Love, Treatise, ch. XIX: a twisted rod under tension T stays straight at every length iff "
              "M^2 < 4 B T, vs Chebyshev critical thrusts at L up to 16 x 2 pi B/M",
    metric="stays_straight", tolerance=0.0,
    tolerance_reason="a yes/no outcome; tensions 2 % either side of M^2/(4B) keep the numerical "
                     "eigenvalue (accurate to ~1e-10) far from the threshold",
    compute=_long_rod_case))


# =========================================================================== #
# command line                                                                #
# =========================================================================== #
def main(argv: Sequence[str] | None = None) -> int:
    """Run the selected cases, print one line per record, optionally write JSON Lines.

    Exit code 0 when every record passed, 1 otherwise.
    """
    parser = argparse.ArgumentParser(prog="python -m verification.registry", description=main.__doc__)
    parser.add_argument("-k", "--pattern", help="glob or substring of case names")
    parser.add_argument("--area", choices=AREAS)
    parser.add_argument("--out", type=Path, help="JSON Lines file for the records")
    args = parser.parse_args(argv)
    records = run_cases(cases(args.pattern, args.area))
    for r in records:
        mark = "data" if r.passed is None else ("ok  " if r.passed else "FAIL")
        shown = "-" if r.reference is None else f"{r.reference:.10g}"
        print(f"{mark} {r.case} [{r.variant}] {r.metric} = {r.value:.10g} (reference {shown}, "
              f"tol {r.tolerance:g}) {r.wall_time:.2f}s")
    if args.out is not None:
        write_records(args.out, records)
    failed = sum(r.passed is False for r in records)
    print(f"{len(records)} records, {failed} failed")
    return 1 if failed else 0


#: Modules whose import registers further cases; imported last because they import
#: this module (Dedalus-style registration on import).  A listed module that
#: cannot be imported is an error: a case silently missing from the report would
#: look like a case that passed.
CASE_MODULES = ("verification.buckling", "verification.catenary_cases", "verification.mms",
                "verification.bench_codegen", "verification.cases_limits", "verification.cases_scenes",
                "verification.cases_speed_statics", "verification.hard_cases", "verification.cases_dynamics",
                "verification.helix")


_case_modules_loaded = False


def load_case_modules() -> None:
    """Import every module of :data:`CASE_MODULES` (once), so that all cases are registered.

    Called by :func:`cases`, not at import of this module: a case module imports
    this one, and loading the others from here while that module is still being
    initialised would hand them a half-built module (a circular import).
    """
    global _case_modules_loaded
    if _case_modules_loaded:
        return
    _case_modules_loaded = True
    import importlib
    for name in CASE_MODULES:
        importlib.import_module(name)

if __name__ == "__main__":
    # Run through the importable module, whose CASES the case modules registered into.
    from verification import registry as _registry
    sys.exit(_registry.main())
