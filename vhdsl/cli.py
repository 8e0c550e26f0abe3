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
    from vhdsl.diagnostics.render import RENDERERS

    stream = stream or sys.stderr
    if diagnostics or fmt == "json":
        text = RENDERERS[fmt](list(diagnostics), sources)
        stream.write(text if text.endswith("\n") or not text else text + "\n")


def exit_for(diagnostics) -> int:
    if any(d.code == "VH901" and d.span is None for d in diagnostics):
        return EXIT_FAILURE
    return EXIT_ERRORS if any(d.is_error for d in diagnostics) else EXIT_OK


def parse_params(items: list[str] | None) -> dict:
    """``--param height=1.8m`` -> {"height": Value(1.8, LENGTH)}: SI with its kind, so
    the skeleton can refuse a value of the wrong kind (``height=80kg``)."""
    import re

    from vhdsl.semantic.units import NONE, RELATIVE_UNITS, UNITS, Value

    params: dict = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise UsageError(f"--param takes NAME=VALUE, e.g. height=1.8m, not `{item}`")
        match = re.fullmatch(r"\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z%]*)\s*", value)
        if not match:
            raise UsageError(f"--param {name}: `{value}` is not a number with a unit, e.g. 1.8m or 70kg")
        number, unit = float(match.group(1)), match.group(2)
        if unit in RELATIVE_UNITS:
            raise UsageError(f"--param {name}: `{unit}` is relative to a parameter; give an absolute unit")
        if unit and unit not in UNITS:
            raise UsageError(f"--param {name}: unknown unit `{unit}`")
        factor, dim = UNITS[unit] if unit else (1.0, NONE)
        params[name.strip()] = Value(number * factor, dim)
    return params


# ---------------------------------------------------------------------- shared by commands


def analyze_path(path: str, params):
    """Check one file: (Program | None, diagnostics, sources); a missing file is VH901."""
    from pathlib import Path

    from vhdsl.diagnostics import diagnostic
    from vhdsl.semantic import analyze_file

    if not Path(path).is_file():
        why = "is a folder" if Path(path).is_dir() else "does not exist"
        return None, [diagnostic("VH901", f"cannot read `{path}`: it {why}", None)], {}
    program, diagnostics, sources = analyze_file(path, params)
    if program is not None and any(m.source is not None or m.constraints for m in program.motions.values()):
        from vhdsl.ir.model import solve_diagnostics

        diagnostics = solve_diagnostics(program, diagnostics)
    return program, diagnostics, sources


def load_model(path: str, params, fmt: str = "text"):
    """Check one file and lower it for the IR: ``(Model, EXIT_OK)``, or ``(None, exit
    status)`` when it could not be read or has errors.

    The diagnostics are printed in ``fmt`` on stderr either way, warnings included,
    so a command that goes on to use the model has already reported them.
    """
    program, diagnostics, sources = analyze_path(path, params)
    status = exit_for(diagnostics)
    if program is None or status != EXIT_OK:
        print_diagnostics(diagnostics, sources, fmt)
        return None, status
    if diagnostics:
        print_diagnostics(diagnostics, sources, fmt)
    from vhdsl.ir.model import solved_model

    return solved_model(program, diagnostics, sources), EXIT_OK


def read_source(path: str):
    """(SourceFile | None, diagnostic | None): VH901 when unreadable, VH005 when not UTF-8."""
    from pathlib import Path

    from vhdsl.diagnostics import diagnostic
    from vhdsl.source import SourceFile, Span

    try:
        data = Path(path).read_bytes()
    except OSError as error:
        return None, diagnostic("VH901", f"cannot read `{path}`: {error.strerror or error}", None)
    try:
        return SourceFile(path, data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile(path, data.decode("utf-8", errors="replace"), data)
        return source, diagnostic(
            "VH005", "this file is not valid UTF-8", Span(path, error.start, error.end), label="invalid byte", help="save the file as UTF-8"
        )


# ---------------------------------------------------------------------- parser


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vhc",
        description="The vhdsl compiler: check .vh files describing virtual humans and their motion.",
        epilog="Exit status: 0 clean, 1 errors in the input, 2 usage, I/O or internal error.",
    )
    parser.add_argument("--version", action="version", version=f"vhc {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    import importlib

    from vhdsl.commands import COMMANDS

    for name in COMMANDS:
        importlib.import_module(f"vhdsl.commands.{name}").register(sub)

    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        parser = build_parser()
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
    try:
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
        return EXIT_FAILURE


if __name__ == "__main__":
    sys.exit(main())
