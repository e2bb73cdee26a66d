"""``riser solve SCENE.toml [--explain] [--json] [--out DIR] [--tol T]`` and its continuation form.

Statics of a scene (``scenes/README.md``): the model variant the scene needs
(``--explain`` says which and why), a summary, profiles CSV and a plot in
``results/<scene name>/``; exit 1 when the solver fails.  With ``--continue
KEY --to VALUE [--from V] [--steps N] [--method natural|arclength] [--monitor
OUTPUT] [--switch-branch]`` (or the scene's ``[continuation]`` table): one
progress line per step, folds and bifurcations located, the branch in
``results/<scene name>/continuation.{csv,png,json}``; exit 1 when a step fails
(step, residual, reason printed; what was computed is kept).  Everything is
done by the analysis API (:mod:`analysis`); this module only parses the
command line and prints.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import TextIO

import analysis

from .cli import STARTED, output_folder, wrote_line


def add_parser(sub) -> None:
    """Register ``riser solve`` on the ``riser`` subparsers."""
    from .cli import positive_int, tolerance

    p = sub.add_parser("solve", help="solve the statics of a scene file (scenes/README.md)")
    p.add_argument("scene", type=Path, metavar="SCENE.toml", help="the scene file")
    p.add_argument("--explain", action="store_true",
                   help="print which model variant the scene needs and why, then stop")
    p.add_argument("--json", action="store_true", help="print the summary as JSON only")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="where to write profiles.csv, profiles.png, summary.json (default: results/<scene name>/)")
    p.add_argument("--tol", type=tolerance, default=None, metavar="T",
                   help="collocation tolerance (default: the scene's solver.tol)")
    p.add_argument("--no-plot", action="store_true",
                   help="do not draw profiles.png (the fastest run; the scene's [solver.output] plot otherwise), "
                        "nor continuation.png with --continue")
    p.add_argument("--profile", action="store_true", help="print the wall time of every stage on stderr")
    c = p.add_argument_group("continuation in a scene value (scenes/README.md, [continuation])")
    c.add_argument("--continue", dest="continue_key", default=None, metavar="KEY",
                   help="key path of the value followed, e.g. segments[0].EI, ends.top.force.y, "
                        "ends.top.vessel_offset.x, contents.flow_speed, environment.current.speed")
    c.add_argument("--to", type=float, default=None, metavar="VALUE", help="end value (unit of the key)")
    c.add_argument("--from", dest="start", type=float, default=None, metavar="VALUE",
                   help="start value (default: the scene's)")
    c.add_argument("--steps", type=positive_int, default=None, metavar="N",
                   help="steps over the range (default 20; arclength: steps of at most 1/N of the scaled arclength, "
                        "adapted: N or more)")
    c.add_argument("--method", choices=("arclength", "natural"), default=None,
                   help="pseudo-arclength (default; passes folds) or natural-parameter continuation")
    c.add_argument("--monitor", default=None, metavar="OUTPUT",
                   help="output shown per step and plotted (default top_T_N), e.g. lateral_deflection_m")
    c.add_argument("--switch-branch", action="store_true",
                   help="at the first bifurcation, follow the branch that bifurcates (arclength)")
    p.set_defaults(func=cmd_solve)


class SolveProgress:
    """Plain progress lines on stderr from the solver's callback (stage, info).

    One line per mesh (with the Newton iterations it took), per refresh of the
    shape-dependent loads and at the end; nothing per Newton step, so a long
    solve shows it is moving without flooding the terminal.
    """

    def __init__(self, err: TextIO):
        self.err = err
        self.clock = time.perf_counter
        self.t0 = self.clock()
        self.newton = 0
        self.mesh = ""

    def line(self, text: str) -> None:
        self.err.write(f"[{self.clock() - self.t0:7.1f} s] {text}\n")
        self.err.flush()

    def __call__(self, stage: str, info: dict) -> None:
        if stage == "setup":
            self.line(f"variant {info['variant']} ({info['n_states']} states), initial guess: {info['guess']}")
        elif stage == "mesh":
            self.newton = 0
            self.mesh = f"mesh {info['cycle']}: {info['n_nodes']} nodes ({info['n_unknowns']} unknowns)"
        elif stage == "newton":
            self.newton = info.get("iteration", self.newton + 1)
        elif stage == "error":
            self.line(f"{self.mesh}, {self.newton} Newton iterations, error estimate {info['error_estimate']:.2e}")
        elif stage == "continuation":
            what = info.get("parameter", "EI")
            if "lambda" in info:
                name = {"EI": "stiffness", "k_seabed": "seabed-stiffness", "loads": "load"}.get(what, what)
                self.line(f"{name} continuation: {what} x {info['lambda']:.3g}, solver status {info['status']}")
            else:
                self.line(f"Newton failed from the initial guess: {info.get('how', 'following ' + what + ' up')}")
        elif stage == "refresh":
            changes = ", ".join(f"{k} {v:.2e}" for k, v in info.items() if k != "refresh")
            self.line(f"refresh {info['refresh']} of the shape-dependent loads: {changes}")
        elif stage == "done":
            self.line(f"solver: {info['message']}")
        elif stage == "solve":                       # the start of a continuation: the solver's own stages
            self(info["stage"], {k: v for k, v in info.items() if k != "stage"})
        elif stage == "step":
            self.line(analysis.format_step(info["record"], self.parameter, info["monitor"]))
        elif stage == "event":
            self.line("found " + analysis.format_event(info, self.parameter))
        elif stage == "remesh":
            self.line(f"remeshed at {self.parameter} = {info['parameter']:.8g}: error estimate "
                      f"{info['error_estimate']:.1e}, {info['before']} -> {info['after']} nodes")
        elif stage == "failed":
            self.line(f"step {info['step']} failed at {self.parameter} = {info['parameter']:.10g}: {info['reason']}, "
                      f"relative residual {info['residual']:.2e}")

    parameter = "parameter"


#: The variables by which a user chooses OpenBLAS's number of threads (in the order it reads them).
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def one_blas_thread(environ=os.environ, modules=sys.modules) -> bool:
    """Ask for one BLAS thread in this process, unless the user chose a number or NumPy is already loaded.

    Why: a statics solve factorises banded matrices whose half-bandwidths are
    tens (``dgbtrf``) and batches of dense blocks of tens of rows; OpenBLAS's
    threads cost more to hand such products to than they save, and while they
    wait for work they spin on the other core, which a second process (or the
    plot's drawing) would use (measured on the lazy wave, the solve alone, 2
    cores shared with other work: 0.29 s of CPU with the default threads,
    0.16 s with one).  OpenBLAS reads the variable once, when NumPy loads it:
    a process that has NumPy already (the tests, a caller of the API) keeps
    what it has.  Returns whether the variable was set.
    """
    if "numpy" in modules or any(name in environ for name in BLAS_THREAD_VARIABLES):
        return False
    environ["OPENBLAS_NUM_THREADS"] = "1"
    return True


def cmd_solve(args: argparse.Namespace, out: TextIO) -> int:
    """``riser solve``: load a scene, choose its model, solve the statics, report and write files.

    Exit 0 when solved, 1 when the solver fails (its status, message and
    residual are printed), 2 for a bad scene (one line, via :func:`riser.cli.run`).
    """
    one_blas_thread()
    # the analysis is imported on first use: import what a solve needs now, so that --profile
    # counts it as start-up and not as the first stage that touches it
    import analysis.output  # noqa: F401
    import analysis.statics  # noqa: F401
    if not args.json:     # the printed summary (--json prints the summary's JSON only)
        import analysis.summaries  # noqa: F401
    clock = Stages(time.perf_counter())
    scene, sweep = analysis.load_scene_or_sweep_base(args.scene)
    if sweep is not None:
        sys.stderr.write(analysis.sweep_base_note(sweep, "riser solve") + "\n")
    clock.lap("read the scene")
    features, reasons = analysis.choose_features(scene)
    if args.explain:
        out.write(analysis.explain(scene, features, reasons))
        return 0
    request = analysis.request_for(scene, args.continue_key, args.to, args.start, args.steps, args.method,
                                   args.monitor, True if args.switch_branch else None)
    if request is not None:
        return _solve_continuation(args, out, scene, request)
    # a file in the folder's place is one line naming --out before any work, not "File exists" after it
    out_dir = output_folder(args.out if args.out is not None else Path("results") / scene.name)
    progress = None if args.json else SolveProgress(sys.stderr)
    if progress is not None:
        progress.line(f"scene {scene.name}: building the model (an on-demand variant is derived once, then cached)")
    solution = analysis.solve_scene(scene, tol=args.tol, progress=progress)
    clock.add("model choice and set-up", solution.timings["setup"])
    clock.add("solve", solution.timings["solve"])
    clock.add("summary (continuous extremes, warnings)", solution.timings["summary"])
    clock.lap(None)
    setup = solution.setup
    replaced = analysis.stale_files(out_dir)
    files: dict = {}
    written = analysis.write_outputs(solution, out_dir, plot=False if args.no_plot else None, timings=files)
    for name, seconds in files.items():
        clock.add(f"write {name}", seconds)
    clock.lap(None)
    if args.json:
        out.write(analysis.to_json(solution.summary, indent=2) + "\n")
    else:
        out.write(analysis.format_summary(solution.summary, setup.shape.label))
        out.write(wrote_line(written, replaced))
    if args.profile:
        clock.lap("print")
        clock.report(sys.stderr)
    return 0 if solution.result.success else 1


class Stages:
    """Wall time per stage of a command, for ``--profile`` (seconds, in the order they ran).

    The first line is the time before the command started: the interpreter,
    NumPy, SciPy and the project's modules, measured from the import of
    :mod:`riser.cli` (the console script's first import).
    """

    def __init__(self, started: float):
        self.rows = [("start-up: interpreter, NumPy, SciPy, the analysis (since riser.cli was imported)",
                      started - STARTED)]
        self.last = started

    def add(self, name: str, seconds: float) -> None:
        self.rows.append((name, seconds))
        self.last += seconds

    def lap(self, name: str | None) -> None:
        """Close a stage at the present time (None: whatever the added stages did not cover goes to "other")."""
        now = time.perf_counter()
        gap = now - self.last
        if name is not None:
            self.rows.append((name, gap))
        elif gap > 0:
            self.rows.append(("other", gap))
        self.last = now

    def report(self, err: TextIO) -> None:
        total = sum(s for _, s in self.rows)
        for name, seconds in self.rows:
            err.write(f"profile: {seconds:8.3f} s  {name}\n")
        err.write(f"profile: {total:8.3f} s  total\n")


def _solve_continuation(args: argparse.Namespace, out: TextIO, scene, request) -> int:
    """``riser solve --continue``: follow the branch, print its summary, write continuation.csv/png/json.

    Exit 0 when the end value was reached, 1 when a step failed or the branch
    stopped short (what was computed is written), 2 for a bad key path or value.
    """
    analysis.prepare_continuation(scene, request)   # a bad key path or value: one line, before any progress
    out_dir = output_folder(args.out if args.out is not None else Path("results") / scene.name)
    progress = None if args.json else SolveProgress(sys.stderr)
    if progress is not None:
        progress.parameter = request.parameter      # echoed as the user wrote it, not canonical
        progress.line(f"scene {scene.name}: continuation in {request.parameter} to {request.to:g} "
                      f"({request.method}); building the model")
    branch = analysis.run_continuation(scene, request, tol=args.tol, progress=progress)
    replaced = analysis.stale_files(out_dir)
    written = analysis.write_branch(branch, out_dir, plot=not args.no_plot)
    if args.json:
        out.write(analysis.to_json(branch.summary(), indent=2) + "\n")
    else:
        out.write(analysis.format_branch(branch))
        out.write(wrote_line(written, replaced))
    return 0 if branch.success else 1
