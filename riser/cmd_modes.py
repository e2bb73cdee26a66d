"""``riser modes SCENE.toml [--n K] [--undamped] [--out-of-plane] [--json] [--out DIR] [--vary KEY --from A --to B]``.

Natural modes and stability of a scene about its static configuration
(:func:`analysis.scene_modes`): a table of the first K modes (period [s],
frequency [Hz], damping ratio, dominant direction, estimated relative error of
the eigenvalue), the stability verdict, and ``modes.png`` (one panel per mode,
its shape over the static shape) and ``modes.json`` in ``results/<scene name>/``
(or ``--out``).

``--undamped`` adds the natural periods with the hydrodynamic drag switched off
(C_Dn = C_Dt = 0 in the linear problem, added mass kept) beside the damped ones,
each undamped mode paired with the damped mode of the most similar shape (MAC).
``--out-of-plane`` gives a planar scene's modes in 3-D (the 3-D linear problem
about the planar static state): the out-of-plane modes (direction z) with the
in-plane ones.  With ``--vary`` the root loci are those of the damped problem,
in 3-D with ``--out-of-plane``.

With ``--vary KEY --from A --to B`` the statics and the modes are recomputed at
``--steps`` values of the scene value named by the key path KEY (as for
``riser solve --continue``: ``contents.flow_speed``, ``contents.overpressure``,
``environment.current.speed``, ``ends.top.force.y`` ...), the
root loci are drawn as an Argand diagram (``root_loci.png``), and each change of
verdict between steps is located by bisection to ``--xtol`` (default
1e-6 |B - A|): the divergence and flutter thresholds.

Progress goes to stderr; bad input is one line and exit 2 (:func:`riser.cli.run`);
exit 1 when the statics or the eigen-solution fail (status and message printed).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

import analysis

from .cli import output_folder, wrote_line

#: Values of ``--vary``'s key without ``--steps``.
DEFAULT_STEPS = 11


def add_parser(sub) -> None:
    """Register ``riser modes`` on the subparsers ``sub``."""
    from .cli import positive_float, positive_int

    p = sub.add_parser("modes", help="natural modes, stability and root loci of a scene (linear dynamics)")
    p.add_argument("scene", type=Path, metavar="SCENE.toml", help="the scene file")
    p.add_argument("--n", type=positive_int, default=10, metavar="K", help="number of modes (default 10)")
    p.add_argument("--degree", type=positive_int, default=None, metavar="D",
                   help="Chebyshev degree per segment (default: adaptive to --rtol)")
    p.add_argument("--rtol", type=positive_float, default=1e-6, metavar="R",
                   help="relative eigenvalue accuracy of the adaptive degree (default 1e-6)")
    p.add_argument("--undamped", action="store_true",
                   help="also the natural periods with the drag switched off (C_Dn = C_Dt = 0, added mass kept), "
                        "beside the damped ones")
    p.add_argument("--out-of-plane", dest="out_of_plane", action="store_true",
                   help="for a planar scene, the modes of the 3-D model about its planar static state "
                        "(out-of-plane modes, direction z, with the in-plane ones)")
    p.add_argument("--json", action="store_true", help="print the result as JSON only")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="where to write modes.png, modes.json, root_loci.png (default: results/<scene name>/)")
    p.add_argument("--vary", metavar="KEY", default=None,
                   help="key path of the scene value for root loci, e.g. contents.flow_speed, "
                        "contents.overpressure, environment.current.speed, ends.top.force.y")
    p.add_argument("--from", dest="start", type=float, default=None, metavar="A", help="first value of KEY")
    p.add_argument("--to", dest="stop", type=float, default=None, metavar="B", help="last value of KEY")
    p.add_argument("--steps", type=positive_int, default=None, metavar="N",
                   help=f"values of KEY (default {DEFAULT_STEPS})")
    p.add_argument("--xtol", type=positive_float, default=None, metavar="X",
                   help="tolerance of the thresholds in KEY's units (default 1e-6 |B - A|)")
    p.set_defaults(func=cmd_modes)


class _Progress:
    """One line per stage on stderr, with the elapsed time."""

    def __init__(self, err: TextIO):
        import time

        self.err, self.clock = err, time.perf_counter
        self.t0 = self.clock()

    def __call__(self, stage: str, info: dict) -> None:
        if stage == "statics":
            text = f"statics of {info['scene']}"
        elif stage == "linearise":
            text = (f"linearising about the static state (static variant {info['variant']}"
                    + (", in 3-D" if info.get("out_of_plane") else "") + ")")
        elif stage == "eigen":
            text = (f"degree {info['degree']}: eigenvalues change by {info['max_rel_change']:.2e} "
                    f"to degree {info['check_degree']}")
        elif stage == "trace":
            text = f"{info['key']} = {info['value']:.6g}"
        elif stage == "threshold":
            text = f"{info['kind']} threshold at {info['value']:.8g} (+- {info['tolerance']:.2g})"
        else:
            text = stage
        if info.get("undamped"):
            text += " [undamped]"
        self.err.write(f"[{self.clock() - self.t0:7.1f} s] {text}\n")
        self.err.flush()


def _check_vary(args) -> None:
    given = [args.start is not None, args.stop is not None]
    if args.vary is None and any(given):
        raise ValueError("--from/--to: need --vary KEY")
    # --steps and --xtol only shape the root loci: without --vary they would be ignored silently
    alone = [name for name, value in (("--steps", args.steps), ("--xtol", args.xtol)) if value is not None]
    if args.vary is None and alone:
        raise ValueError(f"{'/'.join(alone)}: need --vary KEY (they shape the root loci only)")
    if args.steps is None:
        args.steps = DEFAULT_STEPS
    if args.vary is not None and not all(given):
        raise ValueError(f"--vary {args.vary}: need both --from A and --to B")
    if args.vary is not None and args.start == args.stop:
        raise ValueError(f"--from and --to: expected two different values, got {args.start} twice")
    if args.vary is not None and args.steps < 2:
        raise ValueError(f"--steps: expected an integer >= 2, got {args.steps}")


def cmd_modes(args: argparse.Namespace, out: TextIO) -> int:
    """``riser modes``: exit 0 when solved, 1 when the statics, the linearisation or the eigen-solution fail
    (status and a one-line message), 2 bad input."""
    _check_vary(args)
    scene, sweep = analysis.load_scene_or_sweep_base(args.scene)
    if sweep is not None:
        sys.stderr.write(analysis.sweep_base_note(sweep, "riser modes") + "\n")
    if args.vary is not None:
        analysis.vary_path(scene, args.vary, args.start, args.stop, "modes")  # a bad key or value: one line, no work
    # a file in the folder's place is one line naming --out before any work, not "File exists" after it
    out_dir = output_folder(args.out if args.out is not None else Path("results") / scene.name)
    progress = None if args.json else _Progress(sys.stderr)
    result = analysis.scene_modes(scene, n_modes=args.n, degree=args.degree, rtol=args.rtol, progress=progress,
                                  undamped=args.undamped, out_of_plane=args.out_of_plane)
    trace = None
    if args.vary is not None:
        trace = analysis.trace_scene(scene, args.vary, args.start, args.stop, steps=args.steps,
                                     n_modes=min(args.n, 6), degree=result.info.get("degree") or 48,
                                     xtol=args.xtol, progress=progress, out_of_plane=args.out_of_plane,
                                     rtol=args.rtol)
    if args.out_of_plane and result.static is not None and not result.static.setup.shape.planar:
        # the statics (as solved, turned or not) are 3-D: their modes are the 3-D model's already
        sys.stderr.write("riser: note: --out-of-plane changes nothing here: the scene's statics are 3-D, "
                         "and so are its modes\n")
    replaced = analysis.stale_files(out_dir)
    written = analysis.write_modes(result, out_dir, trace)
    if args.json:
        out.write(analysis.to_json(analysis.modes_document(result, trace), indent=2) + "\n")
    else:
        if result.result is not None:
            out.write(analysis.format_modes(result))
        else:
            out.write(f"scene {scene.name}: {result.message}\n")
            # a failed statics' summary says why it may have had no equilibrium (analysis.validity)
            out.writelines(f"WARNING (static state): {w}\n" for w in result.static_warnings)
        if trace is not None:
            out.write(f"root loci: {trace.key} from {args.start:g} to {args.stop:g} at {len(trace.values)} values; "
                      f"verdicts: {', '.join(f'{v:.4g}: {d}' for v, d in zip(trace.values, trace.verdicts))}\n")
            if trace.lifted:
                out.write("root loci: the statics are planar at some values and 3-D at others: the modes are the "
                          "3-D ones (in-plane and out-of-plane) at every value\n")
            for w in trace.static_warnings:
                out.write(f"WARNING (static state from {trace.key} = {w['value']:.6g}, {w['count']} of "
                          f"{len(trace.values)} values): {w['warning']}\n")
            if not trace.thresholds:
                out.write("no change of stability in the range\n")
            for th in trace.thresholds:
                out.write(f"{th['kind']} threshold ({th['from']} -> {th['to']}): {trace.key} = {th['value']:.10g} "
                          f"+- {th['tolerance']:.2g} (bracket {th['bracket'][0]:.10g} .. {th['bracket'][1]:.10g}); "
                          f"critical lambda = {th['eigenvalue_re']:.4e} + {th['eigenvalue_im']:.6e} i 1/s"
                          + (f"; WARNING: not located to --xtol, {th['stopped']}" if th.get("stopped") else "")
                          + (f"; WARNING: {th['resolution']}" if th.get("resolution") else "") + "\n")
                neutral = th.get("neutral")
                if neutral:
                    out.write(f"  neutral point (the growth Re lambda crosses zero): {trace.key} = "
                              f"{neutral['value']:.10g} +- {neutral['tolerance']:.2g} (bracket {neutral['bracket'][0]:.10g}"
                              f" .. {neutral['bracket'][1]:.10g})"
                              + (f"; WARNING: {neutral['stopped']}" if neutral["stopped"] else "") + "\n")
        out.write(wrote_line(written, replaced))
    return 0 if result.success else 1
