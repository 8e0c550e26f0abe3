"""`vhc check PATH...`: parse and check; print diagnostics.

A folder means every ``*.vh`` below it (as for `vhc lint`); ``-`` is standard input,
named by ``--stdin-filename``.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_FAILURE, EXIT_OK, STDIN, analyze_path, diagnostic_format_argument, exit_for, import_arguments, import_options, param_argument, parse_params, print_diagnostics, read_stdin, stdin_argument


def register(sub) -> None:
    check = sub.add_parser("check", help="parse and check files; print diagnostics", description="Parse and check .vh files.")
    check.add_argument("files", nargs="+", metavar="PATH", help="a .vh file, a folder (every *.vh below it) or - for standard input")
    diagnostic_format_argument(check)
    param_argument(check)
    check.add_argument("-q", "--quiet", action="store_true", help="print nothing when there are no problems")
    import_arguments(check)
    stdin_argument(check)
    check.set_defaults(handler=run)


def run(args) -> int:
    from vhdsl.cli import find_files

    params = parse_params(args.param)
    files, problems = find_files(args.files)
    stdin = read_stdin(args) if STDIN in files else None
    status = EXIT_FAILURE if problems else EXIT_OK
    all_diagnostics, all_sources = list(problems), {}
    options = import_options(args)
    for path in files:
        diagnostics, sources = _check(path, params, stdin, options)
        all_diagnostics.extend(diagnostics)
        all_sources.update(sources)
        status = max(status, exit_for(diagnostics))
    shown = _dedupe(all_diagnostics)
    # JSON is for tools, so it goes to stdout; text and concise are for people (stderr).
    print_diagnostics(shown, all_sources, args.format, sys.stdout if args.format == "json" else None)
    if args.format == "text":
        errors = sum(1 for d in shown if d.is_error)
        warnings = len(shown) - errors
        n = len(files) + len(problems)
        if errors or warnings:
            sys.stderr.write(f"vhc: {errors} error(s), {warnings} warning(s) in {n} file(s)\n")
        elif not args.quiet:
            sys.stderr.write(f"vhc: {n} file(s) checked, no problems\n")
    return status


def _check(path, params, stdin, options):
    """(diagnostics, sources) of one file: from the check results cache when nothing
    the file's check read has changed (:mod:`vhdsl.semantic.results`: no numpy, no
    pydantic, no semantic stage imported), else checked and stored."""
    from vhdsl.semantic import results

    if path == STDIN:
        _, diagnostics, sources = analyze_path(path, params, stdin, options)
        return diagnostics, sources
    if results.folder() is None:  # the cache is off: nothing to look up, nothing to record
        _, diagnostics, sources = analyze_path(path, params, stdin, options)
        return diagnostics, sources
    hit = results.lookup(path, params, options)
    if hit is not None:
        return hit
    probes = results.Probes()
    _, diagnostics, sources = analyze_path(path, params, stdin, options, probes)
    results.store(path, params, options, probes, diagnostics, sources)
    return diagnostics, sources


def _dedupe(diagnostics):
    """A module used by several checked files reports its problems once."""
    seen, out = set(), []
    for d in diagnostics:
        key = (d.code, d.message, d.span)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out
