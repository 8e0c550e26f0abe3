"""`vhc compile FILE -o OUT`: write a skeleton and its motion(s) as VRML97, X3D, glTF 2.0 or MJCF."""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, STDIN, UsageError, check_fps, load_model, model_arguments, parse_params, print_diagnostics, read_stdin, stdin_argument


# vhdsl.source and vhdsl.files (dataclasses, tempfile) load when the command runs, not
# for `vhc --help`, which imports every command's module to list it.
def is_folder(path) -> bool:
    from vhdsl.source import is_folder as folder

    return folder(path)


def register(sub) -> None:
    p = sub.add_parser(
        "compile",
        help="compile a file to VRML97 (.wrl), X3D/H-Anim (.x3d, .x3dv), glTF 2.0 (.gltf, .glb), BVH (.bvh) or MuJoCo MJCF (--target mjcf)",
        description=(
            "Compile a .vh file to a VRML97 world, an X3D HAnimHumanoid, a skinned glTF 2.0 asset or a MuJoCo model. The output is "
            "written atomically: on any error nothing is written and an existing OUT is left as it was."
        ),
    )
    p.add_argument("file", metavar="FILE", help="a .vh file, - for standard input, or a folder (every *.vh below it, to -o OUTDIR)")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="output file (- for standard output; a folder when FILE is one); its extension picks the target unless --target is given")
    p.add_argument("--target", choices=["vrml97", "x3d", "x3dv", "gltf", "glb", "mjcf", "bvh"], help="vrml97 (.wrl), x3d (.x3d, XML), x3dv (.x3dv, classic encoding), gltf (.gltf, JSON), glb (.glb, binary glTF), bvh (.bvh) or mjcf (MuJoCo XML; give it for a .xml)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--motion", metavar="NAME", help="the motion to write (default: the file's first motion)")
    which.add_argument("--all-motions", action="store_true", help="every motion of the skeleton (X3D: one TimeSensor each, only the first enabled; glTF: one animation each)")
    p.add_argument("--skeleton", metavar="NAME", help="the skeleton to write (default: the motion's, or the file's first)")
    p.add_argument("--fps", type=float, metavar="F", help="sampling rate for joints whose motion a browser cannot reproduce exactly, and of MJCF keyframes (default: 30)")
    p.add_argument("--x3d-version", choices=["3.3", "4.0"], default=None, help="X3D version: 4.0 (HAnim 2.0, default) or 3.3 (H-Anim component)")
    p.add_argument(
        "--animation",
        choices=["interpolators", "hanim-motion"],
        default="interpolators",
        help="how X3D writes motions: TimeSensor + interpolators (default), or one HAnimMotion node each (X3D 4.0; frames at --fps, or a frame table's own)",
    )
    p.add_argument("--vrml-hanim", action="store_true", help="write the VRML97 target (.wrl) as an H-Anim 1.1 figure (Humanoid/Joint/Segment/Site PROTOs, with limits and masses) that `vhc import` reads back, instead of plain Transforms")
    p.add_argument("--bone", choices=["seed", "box", "none"], default="seed", help="segment shape: the seed paper's template bone (default), a box, or none")
    model_arguments(p)
    stdin_argument(p)
    p.set_defaults(handler=run)


def run(args) -> int:
    from pathlib import Path

    from vhdsl.backends.targets import EXTENSIONS, target_for

    params = parse_params(args.param)
    check_fps(args.fps, wording="a positive number")
    folder = args.file != STDIN and is_folder(args.file)
    if folder:
        # Like `vhc lint FOLDER`: every *.vh below it, each to OUT/<its path><suffix>.
        if args.output == STDIN:
            raise UsageError("a folder compiles to a folder: give -o OUTDIR, not -o -")
        target = args.target
        if target is None:
            raise UsageError(f"compiling the folder `{args.file}`: give --target for the files written to `{args.output}`")
    else:
        target = args.target or (None if args.output == STDIN else target_for(args.output))
        if target is None:
            if args.output == STDIN:
                raise UsageError("-o - writes to standard output: give --target")
            raise UsageError(f"cannot tell the target from `{args.output}`: name it .wrl, .x3d, .x3dv, .gltf, .glb or .bvh, or give --target (mjcf for MuJoCo)")
    if args.x3d_version and target not in ("x3d", "x3dv"):
        raise UsageError("--x3d-version applies to the x3d and x3dv targets only")
    if args.vrml_hanim and target != "vrml97":
        raise UsageError("--vrml-hanim applies to the vrml97 target (.wrl) only: X3D output is an H-Anim figure already")
    if args.file == STDIN:
        return _compile_one(args, STDIN, args.output, target, params, read_stdin(args))
    if not folder:
        return _compile_one(args, args.file, args.output, target, params)

    from vhdsl.cli import find_files

    suffix = {v: k for k, v in EXTENSIONS.items()}.get(target, ".xml")
    root, out = Path(args.file), Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(f"`{args.output}` is a file: compiling a folder needs an output folder")
    status = EXIT_OK
    files = [Path(f) for f in find_files([args.file])[0]]
    for file in files:
        destination = out / file.relative_to(root).with_suffix(suffix)
        status = max(status, _compile_one(args, str(file), str(destination), target, params))
    if args.format == "text":
        sys.stderr.write(f"vhc: compiled {len(files)} file(s) from {args.file} to {args.output}\n")
    return status


def _compile_one(args, path: str, output: str, target: str, params, stdin=None) -> int:
    """Compile one file (``-``: ``stdin``) to ``output`` (``-``: standard output), with
    a progress bar on a terminal when it takes longer than a second (stderr only, so
    never in the output; :mod:`vhdsl.progress`)."""
    from pathlib import Path

    from vhdsl.progress import Progress

    shown = (stdin[0] if stdin else "<stdin>") if path == STDIN else Path(path).name
    with Progress(f"compiling {shown}", stages=3) as progress:
        progress.stage = "checking"
        return _compile_steps(args, path, output, target, params, stdin, progress)


def _compile_steps(args, path: str, output: str, target: str, params, stdin, progress) -> int:
    """:func:`_compile_one`'s work: check, emit, write; whatever it prints, it prints
    with the bar erased (``progress.paused()``)."""
    from pathlib import Path

    from vhdsl.backends.targets import SelectionError, emit_model
    from vhdsl.cli import import_options

    model, status = load_model(path, params, args.format, stdin, import_options(args), progress)
    if model is None:
        return status or EXIT_ERRORS
    check_fps(args.fps or 30.0, [model.motion(name).duration for name in model.motion_names])

    from vhdsl.diagnostics import CompileError, diagnostic

    progress.step(f"writing {target}")
    warnings: list = []
    try:
        text = emit_model(
            model,
            target,
            motion=args.motion,
            all_motions=args.all_motions,
            skeleton=args.skeleton,
            fps=args.fps,
            bone=args.bone,
            x3d_version=args.x3d_version,
            warnings=warnings,
            animation=args.animation,
            **({"vrml_hanim": True} if args.vrml_hanim else {}),
            **({"unit": args.unit} if target == "bvh" else {}),
        )
    except SelectionError as error:
        if is_folder(args.file):  # one file of a folder: report it, go on with the rest
            with progress.paused():
                sys.stderr.write(f"vhc: {path}: {error}\n")
            return EXIT_ERRORS
        raise UsageError(str(error)) from None
    except CompileError as error:
        with progress.paused():
            print_diagnostics(error.diagnostics, {**model.sources, **(error.sources or {})}, args.format)
        return EXIT_ERRORS

    if warnings:
        with progress.paused():
            print_diagnostics(warnings, model.sources, args.format)
    progress.step("saving")
    data = text if isinstance(text, bytes) else text.encode("utf-8")
    from vhdsl.files import write_output

    try:
        if is_folder(args.file):  # a folder compiles into a tree that may not exist yet
            Path(output).parent.mkdir(parents=True, exist_ok=True)
        write_output(output, data, inputs=[path, *model.sources])
    except OSError as error:
        with progress.paused():
            print_diagnostics(
                [diagnostic("VH901", f"cannot write `{output}`: {error.strerror or error}", None, help="choose an output path in a folder you can write")],
                {},
                args.format,
            )
        return EXIT_FAILURE
    progress.step()
    if output == STDIN:
        return EXIT_OK
    if args.format == "text" and not is_folder(args.file):
        with progress.paused():
            sys.stderr.write(f"vhc: wrote {output} ({target})\n")
    return EXIT_OK
