"""`vhc fk FILE`: forward kinematics of a motion (or the rest pose) at given times.

Writes joint positions (and with ``--velocity`` linear and angular velocities) as JSON
or CSV on standard output, in metres, seconds and radians. Input errors are
diagnostics (exit 1); a bad command line — no ``--times``/``--fps``, an unknown
``--motion`` — is a usage error (exit 2) that names what is available.
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_OK, MAX_SAMPLES, MAX_TIME, UsageError, check_fps, import_arguments, import_options, load_model, param_argument, parse_params

FRAMES = ("world", "body", "local")
TIME_UNITS = {"": 1.0, "s": 1.0, "ms": 0.001}


def register(sub) -> None:
    fk = sub.add_parser(
        "fk",
        help="forward kinematics: joint positions of a motion at given times",
        description="Sample a motion (or the rest pose) and print every joint's position, in metres.",
    )
    fk.add_argument("file", metavar="FILE")
    fk.add_argument("--motion", metavar="M", help="the motion to sample (default: the file's only motion, else the rest pose)")
    fk.add_argument("--skeleton", metavar="S", help="the skeleton for the rest pose (default: the first)")
    fk.add_argument("--times", metavar="T1,T2,...", help="sample times in seconds (a unit s or ms may follow each)")
    fk.add_argument("--fps", metavar="F", type=float, help="sample every 1/F s from 0 to the duration")
    fk.add_argument("--frame", choices=FRAMES, default="world", help="world (default); body: relative to the root, world-parallel axes; local: in the parent joint's frame")
    fk.add_argument("--velocity", action="store_true", help="add linear (m/s) and angular (rad/s) velocities")
    param_argument(fk)
    fk.add_argument("--format", choices=["json", "csv"], default="json", help="output format (default: json)")
    import_arguments(fk)
    fk.set_defaults(handler=run)


def parse_times(text: str) -> list[float]:
    """``0,0.5,1.2s,300ms`` -> seconds."""
    import re

    times = []
    for item in text.split(","):
        item = item.strip()
        match = re.fullmatch(r"([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*(s|ms)?", item)
        if not match:
            raise UsageError(f"--times takes numbers in seconds separated by commas, e.g. 0,0.5,1.2; `{item}` is not one")
        value = float(match.group(1)) * TIME_UNITS[match.group(2) or ""]
        if not abs(value) <= MAX_TIME:  # also refuses inf and nan (1e400)
            raise UsageError(f"--times: `{item}` is not a time vhc can sample; give at most {MAX_TIME:g} s")
        times.append(value)
    if len(times) > MAX_SAMPLES:
        raise UsageError(f"--times gives {len(times)} times, more than {MAX_SAMPLES}")
    return times


def run(args) -> int:
    params = parse_params(args.param)
    if args.times is None and args.fps is None:
        raise UsageError("fk needs the sample times: give --times T1,T2,... or --fps F")
    if args.times is not None and args.fps is not None:
        raise UsageError("give --times or --fps, not both")
    check_fps(args.fps)
    times = parse_times(args.times) if args.times is not None else None

    model, status = load_model(args.file, params, import_options=import_options(args))
    if model is None:
        return status

    import numpy as np

    motion = _choose_motion(model, model.program, args.motion)
    if motion is not None:
        check_fps(args.fps, [motion.duration])
        skeleton = motion.skeleton
        sample = motion.sample(times=times, fps=args.fps, velocities=args.velocity)
        t, q, qdot = sample.times, sample.values, sample.velocities
    else:
        skeleton = _choose_skeleton(model, args.skeleton)
        t = np.asarray(times if times is not None else [0.0], dtype=float)
        q = np.zeros((len(t), len(skeleton.dofs)))
        qdot = np.zeros_like(q) if args.velocity else None
    result = skeleton.forward(q, qdot)
    frame = result.in_frame(args.frame)
    sites = _site_positions(result, skeleton, args.frame)
    if args.format == "json":
        _write_json(skeleton, motion, args.frame, t, frame, sites, args.velocity)
    else:
        _write_csv(skeleton, t, frame, args.velocity)
    return EXIT_OK


def _choose_motion(model, program, name):
    if name is not None:
        if name not in model.motion_names:
            available = ", ".join(model.motion_names) or "none"
            raise UsageError(f"no motion `{name}` in {model.path}; motions: {available}")
        return model.motion(name)
    local = list(program.local_motions)
    if len(local) == 1:
        return model.motion(local[0])
    if len(local) > 1:
        raise UsageError(f"{model.path} declares several motions; name one with --motion: {', '.join(local)}")
    return None


def _choose_skeleton(model, name):
    if not model.skeleton_names:
        raise UsageError(f"{model.path} declares and uses no skeleton")
    if name is not None and name not in model.skeleton_names:
        raise UsageError(f"no skeleton `{name}` in {model.path}; skeletons: {', '.join(model.skeleton_names)}")
    return model.skeleton(name)


def _site_positions(result, skeleton, frame):
    """(N, P, 3) site positions in ``frame``: world; relative to the root (body); in
    the site's joint frame (local, constant)."""
    import numpy as np

    if frame == "world":
        return result.site_positions
    if frame == "body":
        return result.site_positions - result.positions[:, :1]
    return np.broadcast_to(skeleton.site_offsets, (len(result),) + skeleton.site_offsets.shape)


def _write_json(skeleton, motion, frame_name, times, frame, sites, velocity) -> None:
    import json

    names = skeleton.joint_names
    site_names = skeleton.site_names
    positions = frame["positions"].tolist()
    site_values = sites.tolist()
    linear = frame["linear"].tolist() if velocity else None
    angular = frame["angular"].tolist() if velocity else None
    frames = []
    for i, t in enumerate(times.tolist()):
        entry = {"time": t, "positions": dict(zip(names, positions[i]))}
        if site_names:
            entry["sites"] = dict(zip(site_names, site_values[i]))
        if velocity:
            entry["linear_velocities"] = dict(zip(names, linear[i]))
            entry["angular_velocities"] = dict(zip(names, angular[i]))
        frames.append(entry)
    header = {
        "skeleton": skeleton.name,
        "motion": motion.name if motion is not None else None,
        "frame": frame_name,
        "units": {"time": "s", "position": "m", "linear_velocity": "m/s", "angular_velocity": "rad/s"},
        "joints": names,
    }
    # One frame per line: readable, diffable, and still one JSON document.
    # allow_nan=False: stdout is strict JSON; a non-finite number is a vhc bug (VH902).
    head = ",\n ".join(f"{json.dumps(k)}: {json.dumps(v, allow_nan=False)}" for k, v in header.items())
    body = ",\n  ".join(json.dumps(f, allow_nan=False) for f in frames)
    sys.stdout.write("{" + head + ',\n "frames": [' + ("\n  " + body + "\n " if frames else "") + "]}\n")


def _write_csv(skeleton, times, frame, velocity) -> None:
    import numpy as np

    header = ["time"]
    columns = [times[:, None]]
    for j, name in enumerate(skeleton.joint_names):
        header += [f"{name}.x", f"{name}.y", f"{name}.z"]
        columns.append(frame["positions"][:, j])
        if velocity:
            header += [f"{name}.vx", f"{name}.vy", f"{name}.vz", f"{name}.wx", f"{name}.wy", f"{name}.wz"]
            columns += [frame["linear"][:, j], frame["angular"][:, j]]
    table = np.concatenate(columns, axis=1)
    lines = [",".join(header)]
    # repr of a Python float is the shortest text that reads back to the same double.
    lines += [",".join(map(repr, row)) for row in table.tolist()]
    sys.stdout.write("\n".join(lines) + "\n")
