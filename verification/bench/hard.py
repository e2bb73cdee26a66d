"""``riser bench hard``: the hard-case matrix (:mod:`verification.builders.hard`) as a table.

Runs every case under its wall-clock budget, prints an aligned table (case,
group, converged, status, error, time, nodes, reason) and writes
``results/hard_cases.json``.  Nothing asserts on time.
"""
from __future__ import annotations

import dataclasses
import math
import platform
import time
from pathlib import Path

import numpy as np

from analysis.jsonio import to_json

from ..builders.hard import (BOUNDARY_LAYER_FACTOR, BUDGET_STATUS, DEFAULT_BUDGET, MAX_NODES, TOL, HardResult,
                             hard_cases, run_case)

RESULTS = Path("results") / "hard_cases.json"


def run_all(budget: float = DEFAULT_BUDGET) -> list[HardResult]:
    """Every case of the matrix, in table order."""
    return [run_case(c.name, c.group, c.fn, budget) for c in hard_cases()]


def _cell(x) -> str:
    if isinstance(x, float):
        return "nan" if math.isnan(x) else f"{x:.3e}"
    return str(x)


def format_table(rows: list[HardResult], reason_width: int = 70) -> str:
    """The matrix as an aligned text table, newline-terminated."""
    header = ("case", "grp", "conv", "status", "metric", "value", "time [s]", "nodes", "reason")
    body = []
    for r in rows:
        reason = " ".join(r.reason.split())
        reason = reason if len(reason) <= reason_width else reason[: reason_width - 1] + "\u2026"
        body.append((r.case, r.group, "yes" if r.converged else "no", str(r.status), r.metric, _cell(r.value),
                     f"{r.wall_time:.2f}", str(r.n_nodes), reason))
    widths = [max(len(row[i]) for row in [header, *body]) for i in range(len(header))]
    right = {3, 5, 6, 7}

    def line(cells):
        return "  ".join(c.rjust(w) if i in right else c.ljust(w)
                         for i, (c, w) in enumerate(zip(cells, widths))).rstrip()
    return "\n".join([line(header), line(["-" * w for w in widths]), *(line(b) for b in body)]) + "\n"


def main() -> int:
    """Run the matrix, print the table, write results/hard_cases.json; exit code 0."""
    t0 = time.perf_counter()
    rows = run_all()
    total = time.perf_counter() - t0
    print(format_table(rows), end="")
    print(f"\n{sum(r.converged for r in rows)}/{len(rows)} converged; total {total:.1f} s "
          f"(budget {DEFAULT_BUDGET:g} s per case; status {BUDGET_STATUS} = budget exceeded)")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(to_json({
        "cases": [dataclasses.asdict(r) for r in rows],
        "budget_s": DEFAULT_BUDGET, "tol": TOL, "max_nodes": MAX_NODES, "total_time_s": total,
        "boundary_layer_tolerance_factor": BOUNDARY_LAYER_FACTOR,
        "machine": {"python": platform.python_version(), "numpy": np.__version__,
                    "processor": platform.processor() or platform.machine()},
    }, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {RESULTS}")
    return 0
