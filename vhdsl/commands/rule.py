"""`vhc rule CODE`: print one rule's documentation (as ruff's `ruff rule`).

The text is the same as the code's section of docs/rules.md (both come from
:func:`vhdsl.rules.docs.entry`): name, default severity, tolerance, summary, and What it
does / Why / Example / Fix. CODE may be a code (``VH203``, any case) or a dotted name
(``anthropometry.range-of-motion``); ``--all`` prints every code, ``--format json``
the same as data.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_OK, UsageError


def register(sub) -> None:
    rule = sub.add_parser(
        "rule",
        help="print a rule's documentation (what, why, example, fix)",
        description="Print the documentation of a diagnostic code or lint rule, as in docs/rules.md.",
    )
    rule.add_argument("code", nargs="?", metavar="CODE", help="a code (VH203) or a dotted name (anthropometry.range-of-motion)")
    rule.add_argument("--all", action="store_true", help="every code, in order")
    rule.add_argument("--format", choices=["text", "json"], default="text", help="Markdown text (default) or JSON")
    rule.set_defaults(handler=run)


def resolve(code: str) -> str:
    """The code ``code`` names (a code in any case, or a dotted name); UsageError with
    a did-you-mean when it names none."""
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.diagnostics.suggest import did_you_mean
    from vhdsl.rules.base import all_rules

    all_rules()
    if code.upper() in CODES:
        return code.upper()
    by_name = {row.name: row.code for row in CODES.values()}
    if code in by_name:
        return by_name[code]
    hint = did_you_mean(code, [*CODES, *by_name])
    raise UsageError(f"no rule `{code}`" + (f"; {hint}" if hint else "; `vhc rule --all` lists every code"))


def run(args) -> int:
    from vhdsl.diagnostics.codes import CODES, documentation
    from vhdsl.rules.docs import entry

    if args.all == bool(args.code):
        raise UsageError("give one CODE, or --all")
    codes = sorted(CODES) if args.all else [resolve(args.code)]
    if args.format == "json":
        import json

        rows = [
            {
                "code": c,
                "name": CODES[c].name,
                "severity": CODES[c].severity.value,
                "summary": CODES[c].summary,
                "documentation": documentation(c),
                "url": help_uri(c),
            }
            for c in codes
        ]
        sys.stdout.write(json.dumps(rows if args.all else rows[0], indent=2, ensure_ascii=False) + "\n")
        return EXIT_OK
    parts = [f"# {c}\n\n{entry(c).rstrip()}\n\nDocs: {help_uri(c)}\n" for c in codes]
    sys.stdout.write("\n".join(parts))
    return EXIT_OK


def help_uri(code: str) -> str:
    from vhdsl.diagnostics.render_sarif import help_uri as uri

    return uri(code)
