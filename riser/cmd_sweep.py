"""``riser sweep SWEEP.toml [--scheduler ADDRESS] [--workers N | --jobs N] [--out DIR] [--json] [--no-plot]``.

Every case of a sweep file (``scenes/SWEEPS.md``) run on Dask (:func:`analysis.run_sweep`):
a LocalCluster of ``--workers`` processes on this machine by default, or the
cluster behind ``--scheduler``; nothing else changes between the two.  A
progress bar on a terminal's stderr counts done, failed and remaining cases
with an estimate of the time left.  The cases already in ``<out>/cases/``
with the same inputs and code are not computed again.  Written to
``results/<sweep name>/`` (or ``--out``): ``sweep.parquet``, ``sweep.csv``,
``sweep_<output>.png``, ``sweep.html``.

Exit 0 when every case solved, 1 when some did not (each is a row with its
status and reason), 2 on a bad sweep file (one line naming the key).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

import analysis

from .cli import output_folder, wrote_line


def add_parser(sub) -> None:
    """Register ``riser sweep`` on the ``riser`` subparsers."""
    from .cli import positive_int

    p = sub.add_parser("sweep", help="run every case of a sweep file (scenes/SWEEPS.md) on Dask")
    p.add_argument("sweep", type=Path, metavar="SWEEP.toml", help="the sweep file")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a running dask.distributed scheduler, e.g. tcp://10.0.0.5:8786 "
                        "(default: a local cluster on this machine)")
    # --jobs / -j as riser verify names its worker processes
    p.add_argument("--workers", "--jobs", "-j", dest="workers", type=positive_int, default=None, metavar="N",
                   help="worker processes of the local cluster (default: the machine's cores; --jobs and -j as "
                        "in riser verify)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="where to write the table, plots and page, and keep the case cache "
                        "(default: results/<sweep name>/)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON only")
    p.add_argument("--no-plot", action="store_true", help="do not draw the plots")
    p.set_defaults(func=cmd_sweep)


class _Bar:
    """A tqdm bar of cases on a terminal's stderr (nothing elsewhere): done, failed, remaining, time left."""

    def __init__(self, total: int, err: TextIO):
        from tqdm import tqdm

        self.bar = tqdm(total=total, unit="case", file=err, disable=None, leave=False,
                        bar_format="{l_bar}{bar}| {n}/{total} cases [{elapsed}<{remaining}] {postfix}")
        self.failed = 0

    def __call__(self, row: dict, remaining: int) -> None:
        self.failed += row["status"] != "ok"
        self.bar.set_postfix_str(f"{self.bar.n + 1 - self.failed} done, {self.failed} failed, {remaining} remaining",
                                 refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def cmd_sweep(args: argparse.Namespace, out: TextIO) -> int:
    """``riser sweep``: exit 0 when every case solved, 1 when some did not, 2 bad input."""
    if args.scheduler is not None and args.workers is not None:
        raise ValueError("--workers: the workers of a --scheduler are the cluster's; give one or the other")
    sweep = analysis.load_sweep(args.sweep)
    out_dir = output_folder(args.out if args.out is not None else Path("results") / sweep.name)
    replaced = sorted(p for p in Path(out_dir).glob("sweep*.*") if p.is_file())   # an earlier run's files
    bar = None if args.json else _Bar(len(sweep.cases()), sys.stderr)
    try:
        run = analysis.run_sweep(sweep, out_dir, scheduler=args.scheduler, workers=args.workers, progress=bar)
    finally:
        if bar is not None:
            bar.close()
    written = analysis.write_sweep(run, out_dir, plot=not args.no_plot)
    if args.json:
        out.write(analysis.to_json(analysis.sweep_summary(run, written), indent=2) + "\n")
    else:
        out.write(analysis.format_sweep(run))
        out.write(wrote_line(written, replaced))
    return 0 if run.counts()["ok"] == len(run.rows) else 1
