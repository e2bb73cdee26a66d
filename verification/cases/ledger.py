"""Area ``ledger``: the derivation chain agrees with itself.

* ``ledger.status_agreement``: every numbered equation's ledger status agrees
  with its printed-vs-derived comparison (:mod:`derivation.ledger`);
* ``ledger.generated_vs_sympy.<preset>``: the generated modules' f, df/dw and A
  against ``sympy.lambdify`` of the derived expressions at seeded random states;
* ``ledger.codegen.regeneration``: two fresh regenerations of every preset are
  byte-identical, and identical to the committed ``generated/``.
"""
from __future__ import annotations

import functools
import importlib
import tempfile
from pathlib import Path

import numpy as np

from derivation.features import PRESETS

from ..bench.codegen import differing_files, regenerate
from ..records import ROOT
from ..registry import Case, Measurement, register


def status_agreement_case() -> list[Measurement]:
    """One measurement per status (its entries vs those whose check is consistent with
    it) and one of the number of inconsistent entries (reference 0)."""
    from derivation import ledger
    recs = ledger.records()
    # "corrected" means printed and derived differ (and a corrected reading agrees with derived);
    # every other status means they agree (derivation.ledger.contradiction).
    inconsistent = [r["eq"] for r in recs if ledger.contradiction(r)]
    out = []
    for status, count in ledger.counts_by_status(recs).items():
        consistent = sum(1 for r in recs if r["status"] == status and r["eq"] not in inconsistent)
        out.append(Measurement(value=count, reference=consistent, metric=f"count[{status}]",
                               details={"status": status}))
    out.append(Measurement(value=len(inconsistent), reference=0, metric="inconsistent_entries",
                           details={"entries": inconsistent, "total": len(recs)}))
    return out


# --- generated modules against lambdified SymPy -------------------------------- #
#: Nodes and seed of the random states at which generated and SymPy are compared.
GENERATED_NODES = 8
GENERATED_SEED = 20251213


@functools.lru_cache(maxsize=None)
def lambdified_system(name: str):
    """(system, f, J, A) with f, J, A lambdified entry by entry (no CSE) from the derivation."""
    import sympy as sp
    from derivation import symbols as S
    from derivation.first_order import build_system
    system = build_system(PRESETS[name], name)
    args = [S.s, *system.states, *system.params]
    # Flat lists of entries: a Matrix would make NumPy stack constant entries with (M,) arrays.
    f = sp.lambdify(args, list(system.rhs), modules="numpy", cse=False)
    J = sp.lambdify(args, list(system.jacobian()), modules="numpy", cse=False)
    A = sp.lambdify(args, list(system.A), modules="numpy", cse=False) if system.A is not None else None
    return system, f, J, A


def stack_entries(entries, shape) -> np.ndarray:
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


def generated_vs_sympy_case(name: str) -> list[Measurement]:
    """Max relative difference of each generated function from the lambdified SymPy one."""
    system, f, J, A = lambdified_system(name)
    module = importlib.import_module(f"generated.{name}")
    s, w, p = seeded_inputs(system)
    n, M = w.shape
    args = [s, *w, *(p[q.name] for q in system.params)]
    parts = {"rhs": (module.rhs(s, w, p), stack_entries(f(*args), (n, M))),
             "jac": (module.jac(s, w, p), stack_entries(J(*args), (n, n, M)))}
    f_both, J_both = module.rhs_jac(s, w, p)
    parts["rhs_jac.f"] = (f_both, parts["rhs"][1])
    parts["rhs_jac.J"] = (J_both, parts["jac"][1])
    if A is not None:
        parts["A"] = (module.A(s, p), stack_entries(A(*args), (n, n, M)))
    return [Measurement(value=max_relative_difference(gen, sym), reference=0.0,
                        metric=f"max_rel_diff[{part}]",
                        details={"nodes": M, "seed": GENERATED_SEED,
                                 "derivation_hash_matches": module.DERIVATION_HASH == system.signature()})
            for part, (gen, sym) in parts.items()]


# --- the regeneration ---------------------------------------------------------- #
def regeneration_case() -> list[Measurement]:
    """Files differing between two fresh regenerations, and from the committed generated/; the time."""
    with tempfile.TemporaryDirectory() as first, tempfile.TemporaryDirectory() as second:
        t1, t2 = regenerate(first), regenerate(second)
        between = differing_files(Path(first), Path(second))
        committed = differing_files(Path(first), ROOT / "generated")
        n_files = len(list(Path(first).glob("*.py")))
    common = {"presets": sorted(PRESETS), "files": n_files}
    return [
        Measurement(value=len(between), reference=0.0, metric="files_differing[run 1 vs run 2]",
                    details={**common, "differing": between}),
        Measurement(value=len(committed), reference=0.0, metric="files_differing[vs committed generated/]",
                    details={**common, "differing": committed}),
        Measurement(value=t1, reference=None, metric="regeneration_time", units="s", sense="info",
                    details={**common, "times_s": [t1, t2],
                             "what": "write_variants of every preset in a fresh interpreter (imports included)"}),
    ]


def register_cases() -> None:
    """The ledger's agreement, generated vs SymPy per preset, and the regeneration."""
    register(Case(
        name="ledger.status_agreement", area="ledger", variant="ledger",
        reference="derivation.ledger.check_entry: printed vs derived relation of every numbered equation "
                  "(Patrikalakis & Chryssostomidis 1985)",
        metric="entries", tolerance=0.0,
        tolerance_reason="counts are exact: every status must agree with its comparison",
        compute=status_agreement_case, units="entries"))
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
            compute=functools.partial(generated_vs_sympy_case, name)))
    register(Case(
        name="ledger.codegen.regeneration", area="ledger", variant="generated",
        reference="byte-identical output of two fresh `write_variants` runs, and of the committed generated/ "
                  "(what `riser derive --check` checks); the regeneration time is data",
        metric="files_differing", tolerance=0.0,
        tolerance_reason="a file count is exact: code generation must be deterministic (sorted symbols, "
                         "no hash-ordered sets, no time stamps), so any difference is a defect",
        compute=regeneration_case, units="files", quick=False))


register_cases()
