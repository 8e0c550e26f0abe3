"""`vhc lint PATH...`: the full check plus the lint rules, for CI.

Files and folders (every ``*.vh`` below a folder); ``--format`` text, concise, json,
github, sarif or auto (GitHub annotations under GitHub Actions, text otherwise);
``--select`` / ``--ignore``; ``--strict`` (warnings fail too); configuration from
``[tool.vhc]`` in pyproject.toml or a vhc.toml (see docs/lint.md); ``-j N`` worker
processes. Diagnostics go to stdout (or ``--output``), the summary to stderr.

Exit status: 0 clean (warnings allowed unless ``--strict``); 1 findings that fail;
2 usage, configuration, I/O or internal error.
"""

from __future__ import annotations

import os
import sys

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, STDIN, UsageError, import_arguments, read_stdin, stdin_argument

FORMATS = ["auto", "text", "concise", "json", "github", "sarif"]


def register(sub) -> None:
    lint = sub.add_parser(
        "lint",
        help="check files and run the lint rules (anthropometry, kinematics, motion, style)",
        description="Check .vh files and run the lint rules. Folders are searched for *.vh files.",
        epilog="Exit status: 0 clean, 1 findings that fail (errors; warnings too with --strict), "
        "2 usage, configuration, I/O or internal error. Rules: docs/rules.md; configuration: docs/lint.md.",
    )
    lint.add_argument("paths", nargs="+", metavar="PATH", help="a .vh file, a folder, or - for standard input")
    lint.add_argument("--format", choices=FORMATS, default="auto", help="output format (default: auto = github under GitHub Actions, else text)")
    lint.add_argument("--select", action="append", metavar="CODE", help="report only these codes, prefixes (VH2), names or groups; repeat or separate with commas")
    lint.add_argument("--ignore", action="append", metavar="CODE", help="do not report these codes, prefixes, names or groups")
    lint.add_argument("--strict", action="store_true", default=None, help="warnings fail too (exit 1)")
    lint.add_argument("--table", metavar="NAME", help="compare every skeleton with this anthropometric table (seed, winter, de_leva, de_leva_female), whatever it declares")
    lint.add_argument("--config", metavar="FILE", help="read settings from FILE (vhc.toml or pyproject.toml) instead of searching for one")
    lint.add_argument("-j", "--jobs", type=int, metavar="N", help="worker processes (default: one per CPU for large runs; 1 = none)")
    lint.add_argument("-o", "--output", metavar="FILE", help="write the diagnostics to FILE instead of stdout")
    lint.add_argument("--no-progress", action="store_true", help="never draw the progress bar")
    lint.add_argument("-q", "--quiet", action="store_true", help="print no summary line")
    lint.add_argument("--exit-zero", action="store_true", help="exit 0 even when findings fail (usage and I/O errors still exit 2)")
    lint.add_argument("--statistics", action="store_true", help="print how many findings each code has, instead of the findings")
    import_arguments(lint, default_unit=None)
    stdin_argument(lint)
    lint.set_defaults(handler=run)


def _codes(values: list[str] | None) -> list[str] | None:
    if values is None:
        return None
    return [c.strip() for v in values for c in v.split(",") if c.strip()]


def run(args) -> int:
    from pathlib import Path

    from vhdsl.diagnostics.render import RENDERERS, hidden_summary, limit_per_file
    from vhdsl.rules.config import ConfigError, ConfigFinder, check_selector
    from vhdsl.rules.runner import ProgressBar, lint_paths

    try:
        select, ignore = _codes(args.select), _codes(args.ignore)
        for selector in (select or []) + (ignore or []):
            check_selector(selector, "--select/--ignore")
    except ConfigError as error:
        raise UsageError(str(error)) from None
    table = args.table
    if table is not None:
        from vhdsl.anthropometry import TABLES

        if table not in TABLES:
            raise UsageError(f"--table: unknown table `{table}` (known: {', '.join(TABLES)})")
    if args.jobs is not None and args.jobs < 1:
        raise UsageError("-j takes a positive number of processes")

    def adjust(config):
        """The command line wins over every configuration file."""
        if select is not None:
            config.select = select
        if ignore:
            config.ignore = config.ignore + ignore
        if args.strict:
            config.strict = True
        if table is not None:
            config.table_override = table
        if args.unit is not None:
            config.import_unit = args.unit
        if args.lenient:
            config.import_lenient = True
        return config

    fmt = args.format
    if fmt == "auto":
        fmt = "github" if os.environ.get("GITHUB_ACTIONS") else "text"
    progress = ProgressBar() if not args.no_progress and ProgressBar.wanted() else None
    stdin = read_stdin(args) if STDIN in args.paths else None
    try:
        finder = ConfigFinder(Path(args.config) if args.config else None, adjust)
        # Without -j, lint_paths picks the workers from the number of files it found.
        result = lint_paths(args.paths, finder, jobs=args.jobs, progress=progress, stdin=stdin)
    except ConfigError as error:
        raise UsageError(str(error)) from None
    finally:
        if progress is not None:
            progress.close()
    strict_files = {f for f in result.files if finder.for_path(f).strict}

    diagnostics = result.diagnostics
    # People's formats show the first diagnostics of each file and count the rest;
    # JSON and SARIF, for tools, carry every one. The counts below stay complete.
    shown, hidden = (diagnostics, {}) if fmt in ("json", "sarif") or args.statistics else limit_per_file(diagnostics)
    if args.statistics:
        text = statistics(diagnostics, fmt)
    elif fmt == "text" and shown:
        from vhdsl.diagnostics.render import render_text, wants_color

        text = render_text(shown, result.sources, color=not args.output and wants_color(sys.stdout))
    else:
        text = RENDERERS[fmt](shown, result.sources) if (shown or fmt in ("json", "sarif")) else ""
    if hidden:
        sys.stderr.write(hidden_summary(hidden))
    if args.output:
        try:
            Path(args.output).write_text(text, encoding="utf-8")
        except OSError as error:
            raise UsageError(f"cannot write `{args.output}`: {error.strerror or error}") from None
    elif text:
        sys.stdout.write(text)
        sys.stdout.flush()

    errors = sum(1 for d in diagnostics if d.is_error)
    warnings = sum(1 for d in diagnostics if d.severity.value == "warning")
    if not args.quiet and fmt in ("text", "concise"):
        n = len(result.files)
        if diagnostics:
            sys.stderr.write(f"vhc: {errors} error(s), {warnings} warning(s) in {n} file(s)\n")
        else:
            sys.stderr.write(f"vhc: {n} file(s) linted, no problems\n")
    if any(d.code in ("VH901", "VH902") and d.span is None for d in diagnostics):
        return EXIT_FAILURE
    failing_warnings = any(
        d.severity.value == "warning" and ((d.span is not None and d.span.path in strict_files) or args.strict) for d in diagnostics
    )
    if (errors or failing_warnings) and not args.exit_zero:
        return EXIT_ERRORS
    return EXIT_OK


def statistics(diagnostics, fmt: str) -> str:
    """ruff's ``--statistics``: one row per code, most frequent first —
    ``count  code  name  [severity]`` as text, or a JSON list for ``--format json``."""
    from collections import Counter

    from vhdsl.diagnostics.codes import CODES

    counts = Counter(d.code for d in diagnostics)
    severity = {d.code: d.severity.value for d in diagnostics}
    rows = sorted(counts.items(), key=lambda item: (-item[1], item[0]))
    if fmt == "json":
        import json

        entries = [{"code": c, "name": CODES[c].name if c in CODES else c, "severity": severity[c], "count": n} for c, n in rows]
        return json.dumps(entries, indent=2) + "\n"
    width = max((len(str(n)) for _, n in rows), default=1)
    return "".join(f"{str(n).rjust(width)}  {c}  {CODES[c].name if c in CODES else c}  [{severity[c]}]\n" for c, n in rows)
