"""`vhc render FILE -o OUT`: the figure in its poses, drawn from the IR.

One time gives one picture, several (``--time`` repeated, or ``--frames N``) a
filmstrip at one scale; ``.gif`` (or ``.mp4`` when ffmpeg is installed) an animation
at ``--fps``. The bones are the seed's template bone, depth-sorted per triangle; a
joint with a DOF outside its limits draws its bones red. Needs matplotlib
(``pip install "vhdsl[plot]"``), else VH940 and exit 2.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_OK, UsageError, import_options, load_model, model_arguments, parse_params
from vhdsl.commands.pictures_common import picture_arguments

STILL = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
MOVING = {".gif": "gif", ".mp4": "mp4"}


def register(sub) -> None:
    p = sub.add_parser(
        "render",
        help="draw the figure in its poses: a picture, a filmstrip or an animation (.png, .svg, .pdf, .gif)",
        description="Render the skeleton's bones at chosen times of a motion (or its rest pose), depth-sorted, with the floor and the centre of mass.",
    )
    picture_arguments(p, ".png, .svg, .pdf (still or filmstrip), .gif or .mp4 (animation)", "the motion (default: the file's first; none: the rest pose)")
    p.add_argument("--skeleton", metavar="S", help="the skeleton for the rest pose (default: the first)")
    when = p.add_mutually_exclusive_group()
    when.add_argument("--time", action="append", type=float, metavar="T", help="a time in seconds (repeatable: a filmstrip)")
    when.add_argument("--frames", type=int, metavar="N", help="N times spread evenly over the motion (a filmstrip)")
    p.add_argument("--view", choices=["front", "side", "top", "three-quarter"], default="three-quarter", help="where the camera looks from (default: three-quarter)")
    p.add_argument("--fps", type=float, default=15.0, metavar="F", help="frames per second of a .gif/.mp4 (default: 15)")
    model_arguments(p)
    p.set_defaults(handler=run)


def _times(args, motion, animated: bool):
    import numpy as np

    duration = motion.duration if motion is not None else 0.0
    if animated:
        if args.time or args.frames is not None:
            raise UsageError("an animation plays the whole motion at --fps: leave out --time and --frames")
        if motion is None:
            raise UsageError("an animation needs a motion; this file has none")
        n = int(np.floor(duration * args.fps + 1e-9)) + (0 if motion.loop else 1)
        from vhdsl.pictures.render import MAX_ANIMATION_FRAMES

        if n > MAX_ANIMATION_FRAMES:
            raise UsageError(f"{n} frames at {args.fps:g} fps is more than {MAX_ANIMATION_FRAMES}; lower --fps or render a filmstrip")
        return np.arange(max(n, 1)) / args.fps
    if args.time:
        return np.array(args.time, dtype=float)
    if args.frames is not None:
        if not 1 <= args.frames <= 64:
            raise UsageError(f"--frames takes 1 to 64 panels, not {args.frames}")
        # A loop's end is its start: spread over [0, duration) then; a once motion
        # shows both ends.
        end = duration * (1 - 1 / args.frames) if (motion is not None and motion.loop) else duration
        return np.linspace(0.0, end, args.frames)
    return np.zeros(1)


def run(args) -> int:
    import os

    from vhdsl.commands.pictures_common import missing_extra, write_output

    ext = os.path.splitext(args.output)[1].lower()
    if ext not in STILL and ext not in MOVING:
        raise UsageError(f"cannot tell the picture format from `{args.output}`: name it .png, .svg, .pdf, .gif or .mp4")
    if not (0 < args.fps <= 120):
        raise UsageError(f"--fps must be in (0, 120], not {args.fps:g}")
    params = parse_params(args.param)
    model, status = load_model(args.file, params, args.format, import_options=import_options(args))
    if model is None:
        return status

    import numpy as np

    motion = None
    if args.motion is not None or (model.motion_names and args.skeleton is None):
        from vhdsl.commands.pictures_common import choose_motion

        motion = choose_motion(model, args.motion)
        skeleton = motion.skeleton
    else:
        if args.skeleton is not None and args.skeleton not in model.skeleton_names:
            raise UsageError(f"no skeleton `{args.skeleton}` in {model.path}; skeletons: {', '.join(model.skeleton_names) or 'none'}")
        if not model.skeleton_names:
            raise UsageError(f"{model.path} declares and uses no skeleton: there is nothing to draw")
        skeleton = model.skeleton(args.skeleton)
    times = _times(args, motion, ext in MOVING)
    q = motion.sample(times=times).values if motion is not None else np.zeros((len(times), len(skeleton.dofs)))

    from vhdsl.pictures import figure, mpl

    frames = figure.frames(skeleton, q, args.view)
    name = motion.name if motion is not None else f"{skeleton.name} (rest)"
    titles = [f"{name}  t = {t:.2f} s" if motion is not None else name for t in times]
    try:
        from vhdsl.pictures import render

        if ext == ".gif":
            data = render.gif_bytes(frames, titles, args.fps)
        elif ext == ".mp4":
            try:
                data = render.mp4_bytes(frames, titles, args.fps, args.output)
            except LookupError:
                from vhdsl.cli import EXIT_FAILURE, print_diagnostics
                from vhdsl.diagnostics import diagnostic

                print_diagnostics([diagnostic("VH942", "no MP4 writer: matplotlib finds no ffmpeg", None, help="write a .gif instead (needs only Pillow), or install ffmpeg")], {}, args.format)
                return EXIT_FAILURE
        else:
            data = mpl.save(render.filmstrip(frames, titles), args.output, STILL[ext])
    except mpl.MissingExtra as missing:
        return missing_extra(missing.what, args.format)
    failed = write_output(args.output, data, args.format)
    if failed is not None:
        return failed
    if args.format == "text":
        sys.stderr.write(f"vhc: wrote {args.output} ({len(times)} frame{'s' if len(times) != 1 else ''}, {args.view} view)\n")
    return EXIT_OK
