"""What `vhc plot`, `vhc render` and `vhc view` share: choosing the motion, writing
a picture atomically, and reporting a missing optional extra (VH940).

Not a command itself (it is not in :data:`vhdsl.commands.COMMANDS`)."""

from __future__ import annotations

from vhdsl.cli import EXIT_FAILURE, UsageError, print_diagnostics

INSTALL_HINT = 'install the pictures extra: pip install "vhdsl[plot]"'


def picture_arguments(parser, output_help: str, motion_help: str) -> None:
    """The options `vhc plot` and `vhc render` open with: FILE, ``-o OUT`` (required)
    and ``--motion M``; each command words what its output and default motion are."""
    parser.add_argument("file", metavar="FILE")
    parser.add_argument("-o", "--output", required=True, metavar="OUT", help=output_help)
    parser.add_argument("--motion", metavar="M", help=motion_help)


def choose_motion(model, name):
    """The motion ``name``, else the file's only (or first own) motion; a file
    without one is a usage error that says so."""
    if name is not None:
        if name not in model.motion_names:
            raise UsageError(f"no motion `{name}` in {model.path}; motions: {', '.join(model.motion_names) or 'none'}")
        return model.motion(name)
    if not model.motion_names:
        raise UsageError(f"{model.path} declares and uses no motion: there is nothing to draw over time")
    return model.motion(model.motion_names[0])


def missing_extra(what: str, fmt: str = "text") -> int:
    """Report VH940 for a missing optional package and return exit status 2."""
    from vhdsl.diagnostics import diagnostic

    help_line = INSTALL_HINT if what in ("matplotlib", "Pillow") else f"install {what}"
    print_diagnostics([diagnostic("VH940", f"this command needs {what}, which is not installed", None, help=help_line)], {}, fmt)
    return EXIT_FAILURE


def write_output(path: str, data: bytes, fmt: str = "text") -> int | None:
    """Write ``data`` atomically; None on success, else the exit status after VH901."""
    from vhdsl.diagnostics import diagnostic
    from vhdsl.files import write_atomic

    try:
        write_atomic(path, data)
    except OSError as error:
        print_diagnostics([diagnostic("VH901", f"cannot write `{path}`: {error.strerror or error}", None)], {}, fmt)
        return EXIT_FAILURE
    return None
