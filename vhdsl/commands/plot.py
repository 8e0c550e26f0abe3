"""`vhc plot FILE -o OUT`: a motion's DOF curves (or joint positions) as a picture.

One panel per DOF: the curve in the DOF's declared unit, keys as points, limits as a
band, samples outside the limits in red. ``--positions``: one panel per joint with
its world x, y, z (the seed's Fig. 5). PNG, SVG or PDF by the output's extension;
needs matplotlib (``pip install "vhdsl[plot]"``), else VH940 and exit 2.
"""

from __future__ import annotations

import os
import sys

from vhdsl.cli import EXIT_OK, UsageError, import_options, load_model, model_arguments, parse_params
from vhdsl.commands.pictures_common import picture_arguments


def register(sub) -> None:
    p = sub.add_parser(
        "plot",
        help="plot a motion's DOF curves or joint positions over time (.png, .svg, .pdf)",
        description="Plot DOF angles (keys as points, limits as bands) or joint world positions over time.",
    )
    picture_arguments(p, "the picture: .png, .svg or .pdf", "the motion (default: the file's first)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--joint", action="append", default=[], metavar="J", help="every DOF of joint J (repeatable); with --positions, joint or site J")
    which.add_argument("--dof", action="append", default=[], metavar="J.D", help="the DOF J.D (repeatable)")
    p.add_argument("--positions", action="store_true", help="world x/y/z of joints instead of DOF values")
    p.add_argument("--fps", type=float, metavar="F", help="samples per second of the curve (default: 200, or a frame table's rate)")
    model_arguments(p)
    p.set_defaults(handler=run)


def output_format(path: str, allowed: dict) -> str:
    ext = os.path.splitext(path)[1].lower()
    if ext not in allowed:
        raise UsageError(f"cannot tell the picture format from `{path}`: name it {', '.join(sorted(allowed))}")
    return allowed[ext]


def run(args) -> int:
    from vhdsl.commands.pictures_common import choose_motion, missing_extra, write_output
    from vhdsl.pictures import mpl

    fmt = output_format(args.output, mpl.FORMATS)
    if args.fps is not None and not (0 < args.fps < float("inf")):
        raise UsageError(f"--fps must be a positive number, not {args.fps:g}")
    if args.positions and args.dof:
        raise UsageError("--positions plots joints: give --joint, not --dof")
    params = parse_params(args.param)
    model, status = load_model(args.file, params, args.format, import_options=import_options(args))
    if model is None:
        return status

    from vhdsl.pictures import curves

    motion = choose_motion(model, args.motion)
    try:
        if args.positions:
            joints = curves.resolve_joints(motion.skeleton, args.joint) if args.joint else curves.moving_joints(motion)
            panels = curves.position_panels(motion, joints, args.fps)
            what = "joint positions (world)"
        else:
            dofs = curves.resolve_dofs(motion.skeleton, args.joint, args.dof) if (args.joint or args.dof) else curves.animated_dofs(motion)
            panels = curves.dof_panels(motion, dofs, model.sources, args.fps)
            what = "DOF values"
    except curves.SelectionError as error:
        raise UsageError(str(error)) from None
    if not panels:
        raise UsageError(f"motion `{motion.name}` sets no DOF: there is nothing to plot")

    try:
        from vhdsl.pictures import plot

        figure = plot.draw(panels, f"{motion.name} ({motion.skeleton.name}): {what}")
        data = mpl.save(figure, args.output, fmt)
    except mpl.MissingExtra as missing:
        return missing_extra(missing.what, args.format)
    failed = write_output(args.output, data, args.format)
    if failed is not None:
        return failed
    if args.format == "text":
        sys.stderr.write(f"vhc: wrote {args.output} ({len(panels)} panel{'s' if len(panels) != 1 else ''})\n")
    return EXIT_OK
