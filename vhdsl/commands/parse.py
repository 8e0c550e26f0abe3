"""`vhc parse FILE --emit ast`: the AST as JSON."""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, print_diagnostics, read_source


def register(sub) -> None:
    parse = sub.add_parser("parse", help="parse one file and print its AST", description="Parse a .vh file and print its AST as JSON.")
    parse.add_argument("file", metavar="FILE")
    parse.add_argument("--emit", choices=["ast"], default="ast", help="what to print (default: ast)")
    parse.add_argument("--no-spans", action="store_true", help="leave out the byte spans")
    parse.add_argument("--indent", type=int, default=2, help="JSON indentation (default: 2)")
    parse.set_defaults(handler=run)


def run(args) -> int:
    import json

    from vhdsl.syntax.parser import parse_source

    source, problem = read_source(args.file)
    if source is None:
        print_diagnostics([problem], {}, "text")
        return EXIT_FAILURE
    if problem is not None:
        print_diagnostics([problem], {source.path: source}, "text")
        return EXIT_ERRORS
    module, diagnostics = parse_source(source)
    if module is None:
        print_diagnostics(diagnostics, {source.path: source}, "text")
        return EXIT_ERRORS
    # A number literal too large for a double (`1e400`) is written as the string "inf",
    # so that stdout stays strict JSON (no Infinity).
    json.dump(_finite(module.to_json(spans=not args.no_spans)), sys.stdout, indent=args.indent, ensure_ascii=False, allow_nan=False)
    sys.stdout.write("\n")
    return EXIT_OK


def _finite(tree):
    """``tree`` (JSON-ready dicts and lists) with every non-finite float replaced by
    its name ("inf", "-inf", "nan"); iterative, since the tree's depth is the input's."""
    import math

    stack = [tree]
    while stack:
        node = stack.pop()
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for key, value in list(items):
            if isinstance(value, float) and not math.isfinite(value):
                node[key] = repr(value)
            elif isinstance(value, (dict, list)):
                stack.append(value)
    return tree
