"""`vhc`, the command line.

Each subcommand imports only what it needs, inside its handler, so that
``vhc --version`` and ``vhc --help`` never load numpy, pydantic or lark.

Exit codes: 0 clean; 1 the input has errors; 2 usage, I/O or internal error.
"""

from __future__ import annotations

import argparse
import sys

EXIT_OK, EXIT_ERRORS, EXIT_FAILURE = 0, 1, 2


class UsageError(Exception):
    """A problem with the command line itself (exit 2)."""


def _version() -> str:
    from vhdsl._version import __version__

    return __version__


def print_diagnostics(diagnostics, sources, fmt: str, stream=None) -> None:
    """Render ``diagnostics`` in ``fmt`` to ``stream`` (stderr by default). The human
    formats show at most the per-file limit of :mod:`vhdsl.diagnostics.render` and a
    summary line of the rest; ``json`` and ``sarif`` always carry all of them."""
    from vhdsl.diagnostics.render import RENDERERS, hidden_summary, limit_per_file

    stream = stream or sys.stderr
    hidden = {}
    diagnostics = list(diagnostics)
    if fmt not in ("json", "sarif"):
        diagnostics, hidden = limit_per_file(diagnostics)
    if diagnostics or fmt == "json":
        if fmt == "text":
            from vhdsl.diagnostics.render import render_text, wants_color

            text = render_text(list(diagnostics), sources, color=wants_color(stream))
        else:
            text = RENDERERS[fmt](list(diagnostics), sources)
        stream.write(text if text.endswith("\n") or not text else text + "\n")
    if hidden:
        sys.stderr.write(hidden_summary(hidden))


def exit_for(diagnostics) -> int:
    if any(d.code == "VH901" and d.span is None for d in diagnostics):
        return EXIT_FAILURE
    return EXIT_ERRORS if any(d.is_error for d in diagnostics) else EXIT_OK


def parse_params(items: list[str] | None) -> dict:
    """``--param height=1.8m`` -> {"height": Value(1.8, LENGTH)}: SI with its kind, so
    the skeleton can refuse a value of the wrong kind (``height=80kg``)."""
    params: dict = {}
    if not items:
        return params  # without importing the units (and with them the AST's classes)
    from vhdsl.semantic.units import parse_quantity

    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise UsageError(f"--param takes NAME=VALUE, e.g. height=1.8m, not `{item}`")
        try:
            params[name.strip()] = parse_quantity(value)
        except ValueError as error:
            raise UsageError(f"--param {name.strip()}: {error}") from None
    return params


# ---------------------------------------------------------------------- shared by commands

#: Command-line limits on sampling (docs/cli.md, "Limits"): a rate above MAX_FPS or a
#: request of more than MAX_SAMPLES samples of one motion is refused before anything
#: is allocated (``--fps 1e7`` once asked for 27 GiB).
MAX_FPS = 10_000.0
MAX_SAMPLES = 1_000_000
#: The largest |time| accepted on the command line, in seconds (about 31 years).
MAX_TIME = 1e9


def check_fps(fps: float | None, durations=(), wording: str = "positive") -> None:
    """Refuse an ``--fps`` that is not a positive finite rate up to MAX_FPS, or that
    would sample one of ``durations`` (s) more than MAX_SAMPLES times."""
    import math

    if fps is None:
        return
    if not (math.isfinite(fps) and 0 < fps <= MAX_FPS):
        raise UsageError(f"--fps must be {wording} and at most {MAX_FPS:g}, not {fps:g}")
    for duration in durations:
        if duration * fps + 1 > MAX_SAMPLES:
            raise UsageError(
                f"--fps {fps:g} samples a {duration:g} s motion {duration * fps + 1:.0f} times, more than {MAX_SAMPLES}; lower --fps"
            )


STDIN = "-"


def stdin_argument(parser) -> None:
    """``--stdin-filename NAME``: the name a ``-`` input is shown, resolved and configured by."""
    parser.add_argument(
        "--stdin-filename",
        metavar="NAME",
        help="with `-` (standard input): the file name to report positions under and to resolve `use \"...\"` and the configuration from",
    )


def param_argument(parser) -> None:
    """``--param NAME=VALUE`` (repeatable), read by :func:`parse_params`."""
    parser.add_argument("--param", action="append", metavar="NAME=VALUE", help="override a skeleton parameter, e.g. height=1.8m")


def diagnostic_format_argument(parser) -> None:
    """``--format {text,concise,json}``: how a command that prints only diagnostics
    prints them (:func:`print_diagnostics`)."""
    parser.add_argument("--format", choices=["text", "concise", "json"], default="text", help="diagnostic format (default: text)")


def model_arguments(parser) -> None:
    """What every command that loads one file for the IR takes after its own options:
    ``--param``, the diagnostic ``--format`` and the .bvh reading options."""
    param_argument(parser)
    diagnostic_format_argument(parser)
    import_arguments(parser)


#: Length units of a file format that has none (BVH), for ``--unit``: the importers'
#: :data:`vhdsl.importers.LENGTH_UNITS`, repeated so that ``vhc --help`` imports nothing.
IMPORT_UNITS = ("cm", "mm", "m", "in")


def import_arguments(parser, default_unit: str | None = "cm") -> None:
    """``--unit`` and ``--lenient``: how a command reads a .bvh (the file itself or a
    used one), the same two choices as `vhc import`. ``default_unit`` None leaves
    the choice to the configuration (`vhc lint`: ``import-unit``)."""
    shown = default_unit or "the configuration's import-unit, else cm"
    parser.add_argument("--unit", choices=IMPORT_UNITS, default=default_unit, help=f"the length unit of a .bvh file's numbers; BVH has none (default: {shown})")
    parser.add_argument("--lenient", action="store_true", default=None, help="accept a .bvh whose frame count disagrees with its rows, with a warning")


def import_options(args):
    """The :class:`vhdsl.importers.ImportOptions` that :func:`import_arguments` gave."""
    from vhdsl.importers import ImportOptions

    return ImportOptions(unit=getattr(args, "unit", None) or "cm", lenient=bool(getattr(args, "lenient", False)))


def read_stdin(args) -> tuple[str, str]:
    """(the name standard input goes by, its text), read once."""
    return (getattr(args, "stdin_filename", None) or "<stdin>"), sys.stdin.read()


def find_files(paths: list[str]):
    """:func:`vhdsl.discovery.collect_files` with, when a folder is walked, each folder's
    configuration (its ``exclude`` globs and ``respect-gitignore``), so that `check`,
    `compile` and `fmt` read the files `lint` would. A broken configuration is a
    UsageError (exit 2)."""
    from vhdsl.discovery import collect_files
    from vhdsl.source import is_folder

    if not any(p != STDIN and is_folder(p) for p in paths):
        return collect_files(paths)
    from vhdsl.rules.config import ConfigError, ConfigFinder

    try:
        return ConfigFinder().collect(paths)
    except ConfigError as error:
        raise UsageError(str(error)) from None


def analyze_path(path: str, params, stdin: tuple[str, str] | None = None, import_options=None, probes=None):
    """Check one file: (Program | None, diagnostics, sources); a missing file is VH901.
    ``-`` is standard input, given as ``stdin`` = (name, text). ``import_options``
    (:class:`vhdsl.importers.ImportOptions`) apply to every foreign file read: the
    file itself when it is a .bvh, and any used one. ``probes``
    (:class:`vhdsl.semantic.results.Probes`) records what a file's check asked of
    the file system."""
    from vhdsl.diagnostics.codes import cannot_read
    from vhdsl.semantic import analyze_file
    from vhdsl.source import unreadable

    if path == STDIN:
        from vhdsl.semantic import analyze_text

        name, text = stdin if stdin is not None else ("<stdin>", "")
        return _solved(*analyze_text(text, name, params, import_options))
    problem = unreadable(path)
    if problem is not None:
        return None, [cannot_read(path, problem)], {}
    return _solved(*analyze_file(path, params, import_options, probes))


def _solved(program, diagnostics, sources):
    """Constraints that cannot be met are errors of `check` too (the solver runs when a
    motion is constrained, or a retarget carries constraints over)."""
    # Neither constraints nor a composition (a cheap superset of needs_solving) means
    # nothing to solve, and the IR's kernels are not imported: `vhc check` stays quick.
    if program is not None and any(m.constraints or m.composition is not None for m in program.motions.values()):
        from vhdsl.ir.model import needs_solving, solve_diagnostics

        if needs_solving(program):
            diagnostics = solve_diagnostics(program, diagnostics)
    return program, diagnostics, sources


def load_model(path: str, params, fmt: str = "text", stdin: tuple[str, str] | None = None, import_options=None, progress=None):
    """Check one file and lower it for the IR: ``(Model, EXIT_OK)``, or ``(None, exit
    status)`` when it could not be read or has errors.

    The diagnostics are printed in ``fmt`` on stderr either way, warnings included,
    so a command that goes on to use the model has already reported them (with the
    ``progress`` bar, a :class:`vhdsl.progress.Progress`, erased meanwhile).
    """
    from contextlib import nullcontext

    program, diagnostics, sources = analyze_path(path, params, stdin, import_options)
    status = exit_for(diagnostics)
    quiet = progress.paused() if progress is not None else nullcontext()
    if program is None or status != EXIT_OK:
        with quiet:
            print_diagnostics(diagnostics, sources, fmt)
        return None, status
    if diagnostics:
        with quiet:
            print_diagnostics(diagnostics, sources, fmt)
    from vhdsl.ir.model import solved_model

    return solved_model(program, diagnostics, sources), EXIT_OK


def read_source(path: str):
    """(SourceFile | None, diagnostic | None): VH901 when unreadable, VH005 when not UTF-8."""
    from pathlib import Path

    from vhdsl.diagnostics import diagnostic
    from vhdsl.diagnostics.codes import cannot_read
    from vhdsl.source import SourceFile, Span

    try:
        data = Path(path).read_bytes()
    except OSError as error:
        return None, cannot_read(path, error)
    try:
        return SourceFile(path, data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile(path, data.decode("utf-8", errors="replace"), data)
        return source, diagnostic(
            "VH005", "this file is not valid UTF-8", Span(path, error.start, error.end), label="invalid byte", help="save the file as UTF-8"
        )


# ---------------------------------------------------------------------- parser


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: every subcommand, or with ``command`` (a subcommand's
    name) only that one. A run of ``vhc check ...`` needs only ``check``'s parser, and
    importing the other 13 command modules and building their argparse parsers was
    most of the cost of a check answered from the results cache (argparse looks up a
    gettext translation for every message it registers). Anything else (``--help``,
    ``--version``, an unknown command) gets the whole parser, so help and errors list
    every command."""
    parser = argparse.ArgumentParser(
        prog="vhc",
        description="The vhdsl compiler: check .vh files describing virtual humans and their motion.",
        epilog="Exit status: 0 clean, 1 errors in the input, 2 usage, I/O or internal error.",
    )
    parser.add_argument("--version", action="version", version=f"vhc {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    import importlib

    from vhdsl.commands import COMMANDS, module_of

    module = module_of(command) if command is not None else None
    for name in [module] if module else COMMANDS:
        importlib.import_module(f"vhdsl.commands.{name}").register(sub)

    return parser


def _command_named(argv: list[str]) -> str | None:
    """The subcommand a command line starts with (``check`` of ``check -q a.vh``), or
    None when it starts otherwise (an option, nothing, an unknown word)."""
    from vhdsl.commands import module_of

    return argv[0] if argv and module_of(argv[0]) is not None else None


def main(argv: list[str] | None = None) -> int:
    try:
        parser = build_parser(_command_named(sys.argv[1:] if argv is None else list(argv)))
    except Exception as error:  # noqa: BLE001 - a broken install must not end in a traceback
        sys.stderr.write(
            f"internal error[VH902]: vhc could not start: {type(error).__name__}: {error}\n"
            "  = help: the installation looks incomplete; reinstall vhdsl\n"
        )
        return EXIT_FAILURE
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit:
        return int(exit.code or 0) and EXIT_FAILURE
    if not getattr(args, "handler", None):
        parser.print_help(sys.stderr)
        return EXIT_FAILURE
    import warnings

    # Numbers that overflow are reported as diagnostics by the stages; numpy's own
    # RuntimeWarnings would only repeat them on stderr, unformatted.
    warnings.simplefilter("ignore", RuntimeWarning)
    from contextlib import nullcontext

    from vhdsl.bulk import one_command

    # The servers live on from edit to edit; every other command's objects are not
    # walked by the collector between its stages (vhdsl.bulk).
    try:
        with nullcontext() if args.command in ("lsp", "view") else one_command():
            return args.handler(args)
    except UsageError as error:
        sys.stderr.write(f"vhc: error: {error}\n")
        return EXIT_FAILURE
    except KeyboardInterrupt:
        sys.stderr.write("vhc: interrupted\n")
        return 130
    except BrokenPipeError:
        return EXIT_FAILURE
    except Exception as error:  # noqa: BLE001 - the one place that turns bugs into reports
        import traceback

        sys.stderr.write(
            f"internal error[VH902]: vhc failed while running `{args.command}`: {type(error).__name__}: {error}\n"
            "  = help: this is a bug in vhc, not in your file; please report it with the input that caused it\n"
        )
        if __import__("os").environ.get("VHC_DEBUG"):
            traceback.print_exc()
        _machine_report(args, f"vhc failed while running `{args.command}`: {type(error).__name__}: {error}")
        return EXIT_FAILURE


def _machine_report(args, message: str) -> None:
    """With ``--format json`` or ``sarif``, a tool reads stdout: give it the VH902 as a
    valid document (stdout stays valid JSON even when vhc fails)."""
    fmt = getattr(args, "format", None)
    if fmt not in ("json", "sarif"):
        return
    try:
        from vhdsl.diagnostics import diagnostic
        from vhdsl.diagnostics.render import RENDERERS

        report = diagnostic("VH902", message, None, help="this is a bug in vhc, not in your file; please report it with the input that caused it")
        sys.stdout.write(RENDERERS[fmt]([report], {}))
        sys.stdout.flush()
    except Exception:  # noqa: BLE001 - the text report on stderr has been given already
        pass


if __name__ == "__main__":
    sys.exit(main())
