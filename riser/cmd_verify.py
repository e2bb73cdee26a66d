"""``riser verify``: run the verification registry (verification.runner) and write its records.

    riser verify                  # every case (the main job), on all cores
    riser verify --quick          # the quick subset CI runs (a few minutes)
    riser verify -k catenary      # cases whose name contains "catenary" (or a glob)
    riser verify --json           # the summary as JSON on stdout (progress on stderr)
    riser verify --scheduler tcp://host:8786   # on the workers of a Dask cluster

Prints a progress bar (on a terminal) and one line per case; writes
``results/records/run-<time>.jsonl`` and ``results/records/latest.jsonl`` (what
``riser report`` reads).  Exit 0 when every judged record passed, 1 when one
failed, 2 for bad arguments.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO


def add_parser(sub) -> None:
    """Register ``verify`` on the ``riser`` subparsers."""
    # No import of verification.registry here: it loads every case module, and
    # building the parser must stay light for the other subcommands.
    from .cli import positive_float, positive_int

    p = sub.add_parser("verify", help="run the verification cases and write their records")
    p.add_argument("--quick", action="store_true", help="only the quick cases (what CI runs)")
    p.add_argument("-k", dest="pattern", metavar="PATTERN", help="glob or substring of case names")
    p.add_argument("--area", metavar="AREA", help="only this area (ledger, mms, limits, invariance, hard, "
                                                  "benchmark, dynamics, speed)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON (progress lines go to stderr)")
    p.add_argument("--jobs", "-j", type=positive_int, default=None, metavar="N",
                   help="worker processes (default: the number of CPUs)")
    p.add_argument("--force", action="store_true", help="recompute even the cases whose inputs are unchanged")
    p.add_argument("--timeout", type=positive_float, default=None, metavar="SECONDS",
                   help="wall-time limit of one case; past it the case is a FAIL record saying so "
                        "(default: verification.runner.CASE_TIME_LIMIT = 900 s)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="folder of the records (default: results/records)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the cases on the workers of a running dask.distributed scheduler (as riser sweep "
                        "--scheduler), e.g. tcp://10.0.0.5:8786; the same records and cache")
    p.add_argument("--list", action="store_true", help="list the selected cases and stop")
    p.set_defaults(func=cmd_verify)


class Progress:
    """A tqdm bar on a terminal's stderr (none elsewhere) and one line per case on ``lines``."""

    def __init__(self, lines: TextIO):
        self.lines = lines
        self.bar = None

    def start(self, todo: int, reused: int) -> None:
        from tqdm import tqdm

        self.lines.write(f"{todo + reused} cases: {reused} reused (inputs unchanged), {todo} to compute\n")
        self.lines.flush()
        # disable=None: no bar when stderr is not a terminal (CI logs stay clean).
        self.bar = tqdm(total=todo + reused, unit="case", file=sys.stderr, disable=None, leave=False)

    def case(self, outcome, done: int, total: int) -> None:
        from verification.runner import format_outcome

        text = format_outcome(outcome, done, total)
        if self.bar is not None and not self.bar.disable:
            self.bar.clear()
        self.lines.write(text + "\n")
        self.lines.flush()
        if self.bar is not None:
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def cmd_verify(args: argparse.Namespace, out: TextIO) -> int:
    """Run the cases; exit 1 when a judged record failed."""
    from analysis.jsonio import to_json
    from verification import registry, runner

    selected = [c for c in registry.cases(args.pattern, args.area) if c.quick or not args.quick]
    if not selected:
        raise ValueError(f"-k {args.pattern!r}{' --quick' if args.quick else ''}: no case matches "
                         f"(riser verify --list shows them)")
    if args.list:
        for c in selected:
            out.write(f"{c.area:10s} {'quick' if c.quick else 'heavy'}  {c.name}\n")
        out.write(f"{len(selected)} cases\n")
        return 0
    lines = sys.stderr if args.json else out
    progress = Progress(lines)
    try:
        result = runner.run(args.pattern, args.area, quick=args.quick, jobs=args.jobs, force=args.force,
                            out_dir=args.out or runner.RECORDS_DIR, on_case=progress.case,
                            on_start=progress.start,
                            time_limit=args.timeout if args.timeout is not None else runner.CASE_TIME_LIMIT,
                            scheduler=args.scheduler)
    finally:
        progress.close()
    if args.json:
        out.write(to_json(result.summary(), indent=1, sort_keys=True) + "\n")
    else:
        for area, c in sorted(runner.counts_by_area(result.records).items()):
            out.write(f"  {area or '?':10s} {c['ok']:4d} ok  {c['fail']:4d} FAIL  {c['data']:4d} data\n")
        out.write(result.message + "\n")
        out.write(f"wrote {result.run_file} and {result.latest_file}\n")
    return result.status
