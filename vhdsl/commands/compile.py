"""`vhc compile FILE -o OUT`: write a skeleton and its motion(s) as VRML97, X3D, glTF 2.0 or MJCF."""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_ERRORS, EXIT_FAILURE, EXIT_OK, UsageError, check_fps, load_model, parse_params, print_diagnostics


def register(sub) -> None:
    p = sub.add_parser(
        "compile",
        help="compile a file to VRML97 (.wrl), X3D/H-Anim (.x3d, .x3dv), glTF 2.0 (.gltf, .glb), BVH (.bvh) or MuJoCo MJCF (--target mjcf)",
        description=(
            "Compile a .vh file to a VRML97 world, an X3D HAnimHumanoid, a skinned glTF 2.0 asset or a MuJoCo model. The output is "
            "written atomically: on any error nothing is written and an existing OUT is left as it was."
        ),
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="output file (- for standard output); its extension picks the target unless --target is given")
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
    p.add_argument("--bone", choices=["seed", "box", "none"], default="seed", help="segment shape: the seed paper's template bone (default), a box, or none")
    p.add_argument("--param", action="append", metavar="NAME=VALUE", help="override a skeleton parameter, e.g. height=1.8m")
    p.add_argument("--format", choices=["text", "concise", "json"], default="text", help="diagnostic format (default: text)")
    p.set_defaults(handler=run)


def run(args) -> int:
    params = parse_params(args.param)
    check_fps(args.fps, wording="a positive number")
    from vhdsl.backends.targets import SelectionError, emit_model, target_for

    target = args.target or target_for(args.output)
    if target is None and args.output == "-":
        raise UsageError("with `-o -` (standard output) give the target: --target vrml97, x3d, x3dv, gltf, glb or mjcf")
    if target is None:
        raise UsageError(f"cannot tell the target from `{args.output}`: name it .wrl, .x3d, .x3dv, .gltf, .glb or .bvh, or give --target (mjcf for MuJoCo)")
    if args.x3d_version and target not in ("x3d", "x3dv"):
        raise UsageError("--x3d-version applies to the x3d and x3dv targets only")

    model, status = load_model(args.file, params, args.format)
    if model is None:
        return status or EXIT_ERRORS

    check_fps(args.fps or 30.0, [model.motion(name).duration for name in model.motion_names])
    from vhdsl.diagnostics import CompileError, diagnostic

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
        )
    except SelectionError as error:
        raise UsageError(str(error)) from None
    except CompileError as error:
        print_diagnostics(error.diagnostics, {**model.sources, **(error.sources or {})}, args.format)
        return EXIT_ERRORS

    if warnings:
        print_diagnostics(warnings, model.sources, args.format)
    from vhdsl.files import write_output

    try:
        write_output(args.output, text if isinstance(text, bytes) else text.encode("utf-8"), inputs=[args.file, *model.sources])
    except OSError as error:
        print_diagnostics(
            [diagnostic("VH901", f"cannot write `{args.output}`: {error.strerror or error}", None, help="choose an output path in a folder you can write")],
            {},
            args.format,
        )
        return EXIT_FAILURE
    if args.format == "text" and args.output != "-":
        sys.stderr.write(f"vhc: wrote {args.output} ({target})\n")
    return EXIT_OK
