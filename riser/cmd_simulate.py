"""``riser simulate SCENE.toml [--duration T] [--json] [--out DIR] [--no-plot]``.

Time-domain simulation of a scene from its static state (:func:`analysis.simulate_scene`):
the scene's ``[dynamics]`` table (scenes/README.md) gives the end motions, the
duration, the tolerance, the scheme's spectral radius and the output interval.
A progress bar on a terminal's stderr shows the simulated time and the steps;
the summary (extremes of tension, curvature and bending moment with where and
when, steps, rejected steps, wall time per simulated second, warnings) is
printed, and ``timeseries.nc`` (netCDF: every state at every output point and
time, with units and the scene), ``channels.csv``, ``simulation.png`` and
``simulation.json`` are written to ``results/<scene name>/`` (or ``--out``).

Exit 0 when the run reached the end, 1 when the statics or the integration
stopped (time, residual and reason printed; what was computed is written), 2 on
bad input (one line).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

import analysis

from .cli import output_folder, wrote_line


def add_parser(sub) -> None:
    """Register ``riser simulate`` on the ``riser`` subparsers."""
    from .cli import positive_float

    p = sub.add_parser("simulate", help="time-domain simulation of a scene from its statics (scenes/README.md)")
    p.add_argument("scene", type=Path, metavar="SCENE.toml", help="the scene file")
    p.add_argument("--duration", type=positive_float, default=None, metavar="T",
                   help="simulated time in s (default: the scene's dynamics.duration)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON only")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="where to write timeseries.nc, channels.csv, simulation.png, simulation.json "
                        "(default: results/<scene name>/)")
    p.add_argument("--no-plot", action="store_true", help="do not draw simulation.png")
    p.set_defaults(func=cmd_simulate)


class _Bar:
    """A tqdm bar of simulated time on a terminal's stderr (nothing elsewhere)."""

    def __init__(self, duration: float, err: TextIO):
        from tqdm import tqdm

        self.bar = tqdm(total=duration, unit="s", file=err, disable=None, leave=False,
                        bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s simulated [{elapsed}<{remaining}] {postfix}")
        self.done = 0.0

    def __call__(self, t: float, steps: int, rejected: int) -> None:
        self.bar.update(t - self.done)
        self.done = t
        if steps % 20 == 0:
            self.bar.set_postfix_str(f"{steps} steps, {rejected} rejected", refresh=False)

    def close(self) -> None:
        self.bar.close()


def cmd_simulate(args: argparse.Namespace, out: TextIO) -> int:
    """``riser simulate``: exit 0 when the run reached its end, 1 when it stopped, 2 bad input."""
    scene, sweep = analysis.load_scene_or_sweep_base(args.scene)
    if sweep is not None:
        sys.stderr.write(analysis.sweep_base_note(sweep, "riser simulate") + "\n")
    settings = analysis.simulation_settings(scene, args.duration)   # a bad duration: one line, no work
    out_dir = output_folder(args.out if args.out is not None else Path("results") / scene.name)
    replaced = analysis.stale_files(out_dir)
    statics = analysis.solve_scene(scene)
    if statics.result.success:
        # what is known before the run is said before it: a shock's run can take minutes
        for warning in analysis.setup_warnings(scene, statics, settings.duration):
            sys.stderr.write(f"warning (before the run): {warning}\n")
    bar = None if args.json else _Bar(settings.duration, sys.stderr)
    try:
        # the time series go to disk as they come: memory stays bounded however long the run
        sim = analysis.simulate_scene(scene, duration=args.duration, statics=statics, progress=bar, keep=False,
                                      stream_to=Path(out_dir) / "timeseries.nc")
    finally:
        if bar is not None:
            bar.close()
    written = analysis.write_simulation(sim, out_dir, plot=not args.no_plot)
    summary = analysis.simulation_summary(sim)
    if args.json:
        out.write(analysis.to_json(summary, indent=2) + "\n")
    else:
        out.write(analysis.format_simulation_summary(summary))
        out.write(wrote_line(written, replaced))
    return 0 if sim.success else 1
