"""`vhc fmt [--check] [--diff] PATH...`: rewrite .vh files in the canonical layout.

A folder stands for every ``*.vh`` file under it (hidden folders skipped); ``-`` reads
standard input and writes the result to standard output. Without flags, files that
change are rewritten atomically (a temporary file in the same folder, then
``os.replace``). ``--check`` and ``--diff`` write nothing: ``--check`` lists the files
that would change, ``--diff`` prints a unified diff; both exit 1 if any would.

A file with a syntax error is reported and left untouched (exit 1). Before anything is
written, the result is parsed again and compared with the original (same AST, same
comments; key table rows printed from columns are compared with their source's
tokens instead, see :mod:`vhdsl.format.key_check`); a difference is a bug in vhc,
reported as VH902 (exit 2), and the file is left untouched.
"""

from __future__ import annotations

import sys
from pathlib import Path

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, print_diagnostics, read_source


# vhdsl.source and vhdsl.files (dataclasses, tempfile) load when the command runs, not
# for `vhc --help`, which imports every command's module to list it.
def is_folder(path) -> bool:
    from vhdsl.source import is_folder as folder

    return folder(path)


def write_atomic(path, data: bytes) -> None:
    from vhdsl.files import write_atomic as write

    write(path, data)


def register(sub) -> None:
    fmt = sub.add_parser(
        "fmt",
        help="format files in the canonical layout",
        description="Rewrite .vh files in the one canonical layout (comments and meaning are kept).",
        epilog="Exit status: 0 done (or nothing to change), 1 a file would change (--check/--diff) or "
        "has a syntax error, 2 I/O or internal error.",
    )
    fmt.add_argument("paths", nargs="+", metavar="PATH", help="files or folders (every *.vh under them); - for standard input")
    fmt.add_argument("--check", action="store_true", help="write nothing; list the files that would change, exit 1 if any")
    fmt.add_argument("--diff", action="store_true", help="write nothing; print a unified diff of the changes, exit 1 if any")
    fmt.add_argument("-q", "--quiet", action="store_true", help="print no summary")
    fmt.set_defaults(handler=run)


def run(args) -> int:
    from vhdsl.bulk import paused_gc
    from vhdsl.format import check_equivalent, format_source
    from vhdsl.syntax.parser import parse_source

    status = EXIT_OK
    changed = unchanged = 0
    dry = args.check or args.diff
    for path in expand(args.paths):
        if path == "-":
            source, problem = read_stdin()
        else:
            source, problem = read_source(path)
        if problem is not None:
            print_diagnostics([problem], {source.path: source} if source else {}, "text")
            status = max(status, EXIT_FAILURE if problem.code == "VH901" else EXIT_ERRORS)
            continue
        with paused_gc():  # a big file's AST, built without full collections (vhdsl.bulk)
            parsed = parse_source(source)  # once: for the layout and for the meaning check
        tables: list = []  # the key rows printed from columns, for the meaning check
        formatted, diagnostics = format_source(source, parsed, tables)
        if formatted is None:
            print_diagnostics(diagnostics, {source.path: source}, "text")
            status = max(status, EXIT_ERRORS)
            continue
        if formatted != source.text:
            why = check_equivalent(source, formatted, before=parsed[0], tables=tables)
            if why is not None:
                sys.stderr.write(
                    f"internal error[VH902]: vhc fmt would change the meaning of `{source.path}` ({why}); "
                    "the file is left as it is\n  = help: this is a bug in vhc, not in your file; please report it with the file\n"
                )
                status = EXIT_FAILURE
                continue
        if path == "-":
            if args.diff:
                sys.stdout.write(unified_diff(source.text, formatted, "<stdin>"))
            elif not args.check:
                sys.stdout.write(formatted)
            if formatted != source.text:
                changed += 1
                if dry:
                    status = max(status, EXIT_ERRORS)
            continue
        if formatted == source.text:
            unchanged += 1
            continue
        changed += 1
        if args.check:
            sys.stdout.write(f"would reformat {path}\n")
        if args.diff:
            sys.stdout.write(unified_diff(source.text, formatted, path))
        if dry:
            status = max(status, EXIT_ERRORS)
            continue
        try:
            write_atomic(path, formatted.encode("utf-8"))
        except OSError as error:
            sys.stderr.write(f"error[VH901]: cannot write `{path}`: {error.strerror or error}\n  = help: the file is left as it was\n")
            status = EXIT_FAILURE
    if not args.quiet and args.paths != ["-"]:
        verb = "would be reformatted" if dry else "reformatted"
        sys.stderr.write(f"vhc: {changed} file(s) {verb}, {unchanged} already formatted\n")
    return status


def read_stdin():
    """(SourceFile, problem) for standard input, read as bytes: VH005 when not UTF-8,
    as for a file."""
    from vhdsl.diagnostics import diagnostic
    from vhdsl.source import SourceFile, Span

    data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read().encode("utf-8", "surrogateescape")
    try:
        return SourceFile("<stdin>", data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile("<stdin>", data.decode("utf-8", errors="replace"), data)
        return source, diagnostic(
            "VH005", "standard input is not valid UTF-8", Span("<stdin>", error.start, error.end), label="invalid byte", help="give the text as UTF-8"
        )


def expand(paths: list[str]) -> list[str]:
    """Files as given, and for each folder its ``*.vh`` files in sorted order (the walk
    every command shares: :func:`vhdsl.cli.find_files`). A missing path stays in the
    list, for the loop to report."""
    from vhdsl.cli import find_files

    out: list[str] = []
    for path in paths:
        if path != "-" and is_folder(path):
            out.extend(find_files([path])[0])
        else:
            out.append(path)
    return out


def unified_diff(before: str, after: str, path: str) -> str:
    import difflib

    lines = difflib.unified_diff(before.splitlines(True), after.splitlines(True), f"a/{path}", f"b/{path}")
    return "".join(line if line.endswith("\n") else line + "\n\\ No newline at end of file\n" for line in lines)

