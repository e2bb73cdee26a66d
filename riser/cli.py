"""The ``riser`` command: derive, list the equation ledger, build the report.

Subcommands
-----------
``riser derive [--check] [--out DIR]``
    Regenerate ``generated/`` from the derivation (``--check``: only compare).
``riser ledger [--json] [--status STATUS] [--section S]``
    The equation ledger as an aligned table, or as JSON records.
``riser report [--out DIR] [--open]``
    Build the self-contained HTML verification report.
``riser solve SCENE.toml ...``, ``riser modes SCENE.toml ...``, ``riser sweep SWEEP.toml ...``, ``riser verify ...``
    In their own modules (:mod:`riser.cmd_solve`, :mod:`riser.cmd_modes`,
    :mod:`riser.cmd_sweep`, :mod:`riser.cmd_verify`), each over the analysis API (:mod:`analysis`) or
    the verification runner.
``riser bench statics|codegen|hard|modes``
    Run a benchmark's ``main()`` (``verification.bench.statics``, ``.codegen``,
    ``.hard``, ``.modes``, ``.variants``) and print its output.

Errors (bad arguments, and the ``ValueError``/``KeyError``/``FileNotFoundError``
that the library layers raise with a message) are printed as one line to stderr
and give exit code 2, like argparse; no traceback (set ``RISER_DEBUG=1`` to get one).  Heavy modules (SymPy, the
ledger, the report) are imported inside the subcommands so that ``riser --help``
and argument errors stay instant.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
import warnings
from pathlib import Path
from typing import Callable, Sequence, TextIO

PROG = "riser"

#: When this module was imported: the start of a ``riser`` command as the console script
#: sees it (``riser solve --profile`` counts the start-up from here).
STARTED = time.perf_counter()

#: Exceptions the library layers raise with a message meant for the user; OSError for the file
#: system's refusals too (an --out that is a file, a directory without write permission), which
#: name the path and the reason.
KNOWN_ERRORS = (ValueError, KeyError, OSError)

#: Widest note shown in the text table (the full note is in ``--json``).
NOTE_WIDTH = 60
#: Widest line of a contradicted ledger status on stderr (the difference in full is in ``--json``).
CONTRADICTION_WIDTH = 400


class UsageError(Exception):
    """A bad command line; the message is already formatted ``prog: error: ...``."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors raise :class:`UsageError` instead of exiting.

    argparse would print the usage block and call ``sys.exit(2)``; raising lets
    :func:`main` print exactly one line and *return* 2, which also keeps the
    in-process tests free of ``SystemExit`` handling.
    """

    def error(self, message: str):  # noqa: D102 (argparse API)
        raise UsageError(f"{self.prog}: error: {message} (see '{self.prog} --help')")


# ----------------------------------------------------------------------------
# formatting (pure)
# ----------------------------------------------------------------------------
def one_line(text: str) -> str:
    """Collapse whitespace, newlines included, so a message fits on one line."""
    return " ".join(str(text).split())


def error_message(exc: BaseException) -> str:
    """The user-facing text of a library exception.

    ``str(KeyError("x"))`` is ``"'x'"`` (the repr of the key); the message the
    library passed is ``args[0]``, so use that when there is one.
    """
    if isinstance(exc, KeyError) and exc.args:
        return one_line(exc.args[0])
    if isinstance(exc, OSError) and exc.strerror and exc.filename:
        # "<path>: File exists", not Python's "[Errno 17] File exists: '<path>'"
        return one_line(f"{exc.filename}: {exc.strerror}")
    return one_line(str(exc)) or type(exc).__name__


def shorten(text: str, width: int) -> str:
    """``text`` on one line, cut to ``width`` characters with an ellipsis."""
    flat = one_line(text)
    return flat if len(flat) <= width else flat[: width - 1] + "\u2026"


def filter_records(records: list[dict], status: str | None = None,
                   section: str | None = None) -> list[dict]:
    """The records with the given status and in the given section.

    Parameters
    ----------
    records : list of dict
        Ledger records (:func:`derivation.ledger.records`).
    status : str, optional
        Keep only this status.
    section : str, optional
        Keep records whose section is ``section`` or lies inside it
        (``"II"`` matches ``"II.8"``; ``"II.8"`` does not match ``"II.80"``).

    Returns
    -------
    list of dict
        The kept records, order unchanged.
    """
    out = records
    if status is not None:
        out = [r for r in out if r["status"] == status]
    if section is not None:
        out = [r for r in out if r["section"] == section or r["section"].startswith(section + ".")]
    return out


def format_table(records: list[dict], counts: dict[str, int], contradicted: frozenset = frozenset()) -> str:
    """The ledger as an aligned plain-text table, with the counts by status last.

    Parameters
    ----------
    records : list of dict
        Ledger records to show, one row each.
    counts : dict
        Status -> number of records (shown after the table).
    contradicted : set of str
        Equations whose status the comparison contradicts: ``CONTRADICTED`` after the status.

    Returns
    -------
    str
        The table, newline-terminated.
    """
    header = ("eq", "section", "status", "check", "title", "note")
    rows = [
        (r["eq"], r["section"], r["status"] + (" CONTRADICTED" if r["eq"] in contradicted else ""),
         r.get("check", ""), one_line(r["title"]), shorten(r.get("note", ""), NOTE_WIDTH))
        for r in records
    ]
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]

    def line(cells) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()

    lines = [line(header), line("-" * w for w in widths), *(line(row) for row in rows)]
    total = sum(counts.values())
    lines.append("")
    lines.append(", ".join(f"{st}: {n}" for st, n in counts.items()) + f"; total: {total}")
    return "\n".join(lines) + "\n"


def format_json(records: list[dict]) -> str:
    """The records as an indented JSON list (the project's one encoder, :mod:`analysis.jsonio`), newline-terminated."""
    from analysis.jsonio import to_json

    return to_json(records, indent=2) + "\n"


# ----------------------------------------------------------------------------
# subcommands
# ----------------------------------------------------------------------------
def cmd_derive(args: argparse.Namespace, out: TextIO) -> int:
    """``riser derive``: delegate to :func:`derivation.generated_tree.derive_main`."""
    from derivation.generated_tree import derive_main  # lazy: imports SymPy and the whole model

    return int(derive_main(check=args.check, out_dir=args.out))


def cmd_ledger(args: argparse.Namespace, out: TextIO) -> int:
    """``riser ledger``: print the (filtered) ledger as a table or as JSON."""
    from derivation import ledger  # lazy: imports SymPy and every ledger module

    if args.status is not None and args.status not in ledger.STATUSES:
        raise ValueError(f"--status: {args.status!r} is not one of {', '.join(ledger.STATUSES)}")
    recs = ledger.records()
    shown = filter_records(recs, args.status, args.section)
    if args.section is not None and not filter_records(recs, section=args.section):
        # An empty table would look like "nothing to report"; a typo deserves a message.
        sections = sorted({r["section"] for r in recs})
        raise ValueError(f"--section: no ledger entry in section {args.section!r}; "
                         f"sections are: {', '.join(sections)}")
    # A status the comparison contradicts (an edit of the derivation changed a derived form)
    # is refused: marked in the table, one line per entry on stderr, exit 1.
    refused = {r["eq"]: msg for r in shown if (msg := ledger.contradiction(r))}
    if args.json:
        out.write(format_json(shown))
    else:
        out.write(format_table(shown, ledger.counts_by_status(shown), frozenset(refused)))
    for msg in refused.values():
        sys.stderr.write(f"{PROG}: error: {shorten(msg, CONTRADICTION_WIDTH)}\n")
    return 1 if refused else 0


def cmd_report(args: argparse.Namespace, out: TextIO) -> int:
    """``riser report``: build the HTML report from the records (and optionally a PDF)."""
    import time

    from report.build import build_report, load_records  # lazy: jinja2, matplotlib, latex2mathml, the ledger
    from report.sections import counts

    t0 = time.perf_counter()
    record_set = load_records(args.records)
    index = build_report(args.out, records=record_set)
    c = counts(record_set.records)
    shown = (f"{len(record_set.records)} records: {c['ok']} ok, {c['fail']} FAIL, {c['data']} data"
             if record_set.records else record_set.note)
    out.write(f"wrote {index} ({shown}; built in {time.perf_counter() - t0:.1f} s)\n")
    if args.pdf:
        from report.browser import print_pdf

        pdf = print_pdf(index, index.with_suffix(".pdf"))
        out.write(f"wrote {pdf}\n")
    if args.open:
        import webbrowser

        webbrowser.open(index.resolve().as_uri())
    return 0


#: Subcommands defined in ``riser/cmd_<name>.py`` (see :func:`build_parser`).
PLUGIN_COMMANDS: tuple[str, ...] = ("solve", "modes", "simulate", "sweep", "verify")

#: ``riser bench NAME`` -> the module whose ``main()`` it runs.
BENCHES = {"statics": "verification.bench.statics", "codegen": "verification.bench.codegen",
           "hard": "verification.bench.hard", "modes": "verification.bench.modes",
           "variants": "verification.bench.variants", "cli": "verification.bench.cli",
           "dynamics": "verification.bench.dynamics", "sweep": "verification.bench.sweep"}


def cmd_bench(args: argparse.Namespace, out: TextIO) -> int:
    """``riser bench NAME``: run the benchmark's ``main()``; its exit code (None -> 0)."""
    import contextlib
    import importlib

    module = importlib.import_module(BENCHES[args.name])  # lazy: NumPy, SciPy, maybe SymPy
    with contextlib.redirect_stdout(out):
        code = module.main()
    return int(code or 0)


def output_folder(path: Path) -> Path:
    """``--out`` made ready before any work (``path`` created with its parents): a file in its place or
    a folder that cannot be made is one :class:`UsageError` line naming ``--out``, not the file
    system's "File exists" once a run is done."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise UsageError(f"{PROG}: error: --out {path}: expected a folder, got a file")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{PROG}: error: --out {path}: cannot make the folder ({exc.strerror or exc})") from None
    if not os.access(path, os.W_OK):
        raise UsageError(f"{PROG}: error: --out {path}: the folder is not writable")
    return path


def wrote_line(written: list, before: list) -> str:
    """``wrote a, b, c`` and, when the folder held an earlier run's files (``before``), which of them
    were replaced and which were left as they were (a reader must not take them for this run's)."""
    again = [p.name for p in before if p in written]
    left = [p.name for p in before if p not in written]
    text = "wrote " + ", ".join(str(p) for p in written)
    if again:
        text += f" (replacing those of an earlier run: {', '.join(again)})"
    if left:
        text += f"; left from an earlier run: {', '.join(left)}"
    return text + "\n"


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def tolerance(text: str) -> float:
    """A relative tolerance: a number in (0, 1) (1 would accept an error the size of the states)."""
    value = positive_float(text)
    if not value < 1:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1) (an error relative to the states' "
                                         f"scales), got {text!r}")
    return value


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``riser`` and its subcommands."""
    parser = _Parser(prog=PROG, description="Riser Workbench: derive, check and report the "
                                            "compliant-riser equations (MIT Sea Grant 85-17).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser("derive", help="regenerate generated/ from the derivation")
    p.add_argument("--check", action="store_true",
                   help="do not write; fail if generated/ differs from a fresh derivation")
    p.add_argument("--out", type=Path, default=Path("generated"), metavar="DIR",
                   help="directory of the generated modules (default: generated)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("ledger", help="list the equation ledger (printed vs derived)")
    p.add_argument("--json", action="store_true", help="print the records as a JSON list")
    p.add_argument("--status", metavar="STATUS",
                   help="only this status: verified, corrected, approximation, definition")
    p.add_argument("--section", metavar="S", help="only this section of the seed, e.g. II.8 or II")
    p.set_defaults(func=cmd_ledger)

    p = sub.add_parser("report", help="build the HTML verification report from the records of riser verify")
    p.add_argument("--out", type=Path, default=Path("report/build"), metavar="DIR",
                   help="output directory (default: report/build)")
    p.add_argument("--records", type=Path, default=None, metavar="FILE",
                   help="JSON Lines records to show (default: results/records/latest.jsonl from riser verify)")
    p.add_argument("--pdf", action="store_true",
                   help="also print the report to index.pdf through headless Chromium")
    p.add_argument("--open", action="store_true", help="open the report in a web browser")
    p.set_defaults(func=cmd_report)


    p = sub.add_parser("bench", help="run a benchmark (statics, codegen, hard cases, modes, variants, cli, dynamics against MoorDyn, sweep) and print it")
    p.add_argument("name", choices=tuple(BENCHES), metavar="{" + ",".join(BENCHES) + "}",
                   help="statics: verification.bench.statics; codegen: verification.bench.codegen; "
                        "hard: verification.bench.hard; modes: verification.bench.modes; "
                        "variants: verification.bench.variants (static3d vs static2d on a planar riser); "
                        "cli: verification.bench.cli (the whole riser solve process on the example scenes); "
                        "dynamics: verification.bench.dynamics (the time-domain solver against MoorDyn); "
                        "sweep: verification.bench.sweep (cases per second of riser sweep, serial and on Dask)")
    p.set_defaults(func=cmd_bench)

    # Subcommands that live in their own module (riser/cmd_<name>.py), each with
    # ``add_parser(sub)`` registering its parser and ``func``: one module per
    # command keeps this file from becoming the meeting point of every feature.
    import importlib
    for name in PLUGIN_COMMANDS:
        importlib.import_module(f"riser.cmd_{name}").add_parser(sub)
    return parser


def run(argv: Sequence[str] | None, out: TextIO, err: TextIO) -> int:
    """Parse ``argv`` and run the subcommand; errors become one line on ``err``, code 2.

    A Python or library warning raised on the way (a NumPy overflow, a SciPy
    convergence notice) never reaches the terminal in its multi-line form: each
    distinct one is one line ``riser: warning: <category>: <message>`` after
    the command's own output.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = _run(argv, out, err)
    for text in dict.fromkeys(f"{w.category.__name__}: {one_line(str(w.message))}" for w in caught):
        err.write(f"{PROG}: warning: {text}\n")
    return code


def _run(argv: Sequence[str] | None, out: TextIO, err: TextIO) -> int:
    try:
        args = build_parser().parse_args(argv)
        func: Callable[[argparse.Namespace, TextIO], int] = args.func
        return func(args, out)
    except UsageError as exc:
        err.write(one_line(str(exc)) + "\n")
        return 2
    except BrokenPipeError:
        # The reader of the output went away (`riser ledger | head`): not an error of the command.
        # Later writes (the interpreter's last flush) go nowhere instead of failing again.
        if out is sys.stdout:
            with contextlib.suppress(OSError, ValueError):
                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, as a shell reports a command its pipe closed on
    except KNOWN_ERRORS as exc:
        if os.environ.get("RISER_DEBUG"):
            raise  # a developer chasing a library error wants the traceback
        err.write(f"{PROG}: error: {error_message(exc)}\n")
        return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``riser`` console script (``riser.cli:main``)."""
    return run(argv, sys.stdout, sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
