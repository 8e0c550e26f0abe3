"""`vhc import FILE [-o OUT.vh] [--unit cm|mm|m|in] [--lenient]`: a foreign file (BVH;
an H-Anim figure in X3D XML, X3D classic or VRML97, gzipped or not) as a canonical .vh
module (its skeleton and motions), on standard output or in OUT.

The importer's diagnostics (at the foreign file's line and column) go to stderr; on an
error nothing is written and an existing OUT is left untouched. The text is checked
once more as .vh before it is written: a module that does not check is a bug in vhc
(VH902), never handed to the user.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, IMPORT_UNITS, UsageError, exit_for, import_arguments, import_options, print_diagnostics

UNITS = IMPORT_UNITS


def register(sub) -> None:
    command = sub.add_parser(
        "import",
        help="convert a BVH or H-Anim (.x3d, .x3dv, .wrl, .wrl.gz) file to a .vh module",
        description="Read a BVH file or an H-Anim figure (X3D XML .x3d, X3D classic .x3dv, VRML97 .wrl; gzipped .x3dz, .x3dvz, .wrz, .gz) "
        "and write the same skeleton and motions as a canonical .vh module. "
        "Every other command also reads these files directly; this makes the .vh to edit.",
        epilog="Exit status: 0 written, 1 the file has errors (nothing written), 2 usage, I/O or internal error.",
    )
    command.add_argument("file", metavar="FILE", help="a .bvh, .x3d, .x3dv, .wrl or .wrl.gz file (and .x3dz, .x3dvz, .wrz, .x3d.gz, .x3dv.gz)")
    command.add_argument("-o", "--output", metavar="OUT", help="write the .vh here (default: standard output)")
    import_arguments(command)
    command.add_argument("--format", choices=["text", "concise", "json"], default="text", help="diagnostic format (default: text)")
    command.set_defaults(handler=run)


def run(args) -> int:
    from pathlib import Path

    from vhdsl.diagnostics import diagnostic
    from vhdsl.importers import canonical, import_text, is_foreign
    from vhdsl.source import unreadable

    if not is_foreign(args.file):
        raise UsageError(f"`{args.file}` is not a file vhc imports (it reads .bvh, .x3d, .x3dv, .wrl, .wrl.gz)")
    problem = unreadable(args.file)
    if problem is not None:
        from vhdsl.diagnostics.codes import cannot_read

        print_diagnostics([cannot_read(args.file, problem)], {}, args.format)
        return EXIT_FAILURE
    from vhdsl.progress import Progress

    with Progress(f"importing {Path(args.file).name}") as progress:
        text, diagnostics, sources = import_text(args.file, import_options(args))
        progress.step()
        if text is not None and not canonical(args.file):
            from vhdsl.format import format_text

            text = format_text(text, args.file + ".vh")  # `vhc fmt`'s layout
        status = exit_for(diagnostics)
        if text is not None and status == EXIT_OK:
            problem = _self_check(text, args.output or "<stdout>.vh")
            if problem is not None:
                print_diagnostics(diagnostics, sources, args.format)
                sys.stderr.write(f"internal error[VH902]: the imported module does not check: {problem}\n")
                return EXIT_FAILURE
    print_diagnostics(diagnostics, sources, args.format)
    if text is None or status != EXIT_OK:
        return status if status != EXIT_OK else EXIT_ERRORS
    if args.output is None or args.output == "-":  # `-o -` is standard output, as for every command
        sys.stdout.write(text)
        return EXIT_OK
    from vhdsl.files import write_atomic

    try:
        write_atomic(args.output, text.encode("utf-8"))
    except OSError as error:
        print_diagnostics([diagnostic("VH901", f"cannot write `{args.output}`: {error.strerror or error}", None)], {}, args.format)
        return EXIT_FAILURE
    if args.format == "text":
        sys.stderr.write(f"vhc: wrote {args.output}\n")
    return EXIT_OK


def _self_check(text: str, path: str) -> str | None:
    """None when ``text`` checks as .vh without errors, else the first error."""
    from vhdsl.semantic import analyze_text

    _, diagnostics, _ = analyze_text(text, path)
    errors = [d for d in diagnostics if d.is_error]
    return errors[0].message if errors else None
