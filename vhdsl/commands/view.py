"""`vhc view FILE`: serve a page on 127.0.0.1 that plays the motion in X_ITE, with a
timeline, the keys, a DOF's curve and the file's diagnostics; it follows edits.

The X_ITE files come from the npm-installed copy (``bash vhdsl/viewer/install.sh``,
or ``$VHC_XITE_DIR``); without them VH941 and exit 2. Runs until interrupted.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_FAILURE, EXIT_OK, UsageError, import_arguments, param_argument, parse_params, print_diagnostics


def register(sub) -> None:
    p = sub.add_parser(
        "view",
        help="play a motion in the browser (X_ITE) with its curves and diagnostics; reloads on edits",
        description="Serve a local page on 127.0.0.1 that plays FILE's motion and follows changes to the file.",
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument("--motion", metavar="M", help="the motion to play (default: the file's first)")
    p.add_argument("--port", type=int, default=0, metavar="N", help="the port (default: any free one)")
    p.add_argument("--no-browser", action="store_true", help="do not open the system's web browser")
    param_argument(p)
    import_arguments(p)
    p.set_defaults(handler=run)


def run(args) -> int:
    from pathlib import Path

    from vhdsl.viewer.assets import INSTALL, xite_dir

    if not 0 <= args.port <= 65535:
        raise UsageError(f"--port takes 0 to 65535, not {args.port}")
    params = parse_params(args.param)
    xite = xite_dir()
    if xite is None:
        from vhdsl.diagnostics import diagnostic

        print_diagnostics(
            [diagnostic("VH941", "the viewer's X3D browser (X_ITE) is not installed", None, help=f"run `bash {INSTALL}` once (npm ci of the pinned x_ite), or set VHC_XITE_DIR to an x_ite package's dist folder")],
            {},
            "text",
        )
        return EXIT_FAILURE
    from vhdsl.source import unreadable

    problem = unreadable(args.file)
    if problem is not None:
        from vhdsl.diagnostics.codes import cannot_read

        print_diagnostics([cannot_read(args.file, problem)], {}, "text")
        return EXIT_FAILURE

    from vhdsl.viewer.server import Viewer, serve

    def check(path):
        from vhdsl.cli import analyze_path, exit_for, import_options
        from vhdsl.ir.model import Model

        program, diagnostics, sources = analyze_path(path, params, None, import_options(args))
        if program is None or exit_for(diagnostics) != EXIT_OK:
            return None, diagnostics, sources
        return Model(program, diagnostics, sources), diagnostics, sources

    viewer = Viewer(args.file, check, args.motion)
    first = viewer.current().state
    # A misspelt --motion is the command line's fault, not the file's: say so and stop.
    marker = f"vhc view: no motion `{args.motion}`"
    if args.motion is not None and not first["ok"] and marker in first["diagnostics"]:
        raise UsageError(first["diagnostics"][first["diagnostics"].index(marker) + len("vhc view: ") :].strip())
    try:
        server = serve(viewer, xite, args.port)
    except OSError as error:
        raise UsageError(f"cannot serve on 127.0.0.1:{args.port}: {error.strerror or error}") from None
    url = f"http://127.0.0.1:{server.server_address[1]}/"
    sys.stderr.write(f"vhc view: {url} (Ctrl-C to stop)\n")
    sys.stderr.flush()
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    try:
        server.serve_forever()
    finally:
        server.server_close()
    return EXIT_OK
