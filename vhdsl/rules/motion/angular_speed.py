"""VH421 motion.angular-speed."""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules._common import number
from vhdsl.rules.base import Rule


class AngularSpeed(Rule):
    """A joint turns faster between two keys (or frames) than a human joint can.

    ## What it does
    For each joint, takes its rotation at every key time (each DOF interpolated
    linearly between the keys that set it, held before the first and after the last)
    or at every frame, and divides the rotation between consecutive times by the time
    between them. With `interpolate slerp` that is the angle of the relative rotation
    (the path slerp takes); otherwise it is the larger of that angle and the largest
    change of a single rotational DOF (per-DOF interpolation turns each DOF through
    its whole change). Looping motions also check the wrap from the last key back to
    the first. The fastest speed of each joint above the maximum (default 2500 deg/s)
    is reported at the key that ends the interval.

    ## Why
    Peak joint speeds in fast athletic movement — knee extension in kicking, elbow
    extension in throwing — reach 1500–2500 deg/s; only the internal rotation of a
    pitching shoulder is known to be faster (about 7000 deg/s). Faster than that is
    almost always a key at the wrong time (`0.05 s` for `0.5 s`), an angle in the
    wrong unit, or a 180 deg flip between two frames.

    ## Example
    ```vh
    key 0 s    { l_knee.rx = 0 deg }
    key 0.02 s { l_knee.rx = 120 deg }   // 6000 deg/s
    ```

    ## Fix
    Correct the key time or the value; for motion that really is this fast, raise the
    maximum in `[tool.vhc.tolerances]` (`VH421 = 7500`).
    """

    code = "VH421"
    name = "motion.angular-speed"
    severity = Severity.WARNING
    summary = "a joint rotating faster between keys or frames than a human joint can"
    tolerance = 2500.0
    tolerance_unit = "deg/s"

    def check(self, ctx):
        limit = math.radians(ctx.tolerance(self))
        rotation_columns: dict[int, tuple] = {}  # by skeleton: its motions share them
        for motion in ctx.motions():
            skeleton = motion.skeleton
            dof_names = skeleton.dof_names
            column = {name: i for i, name in enumerate(dof_names)}
            if motion.keys is not None:
                times, q, anchors = _key_samples(motion, column)
            elif motion.frames is not None and motion.rate:
                times = np.arange(len(motion.frames)) / motion.rate
                q = np.zeros((len(times), len(dof_names)))
                for i, name in enumerate(motion.channels or []):
                    if name in column:
                        q[:, column[name]] = motion.frames[:, i]
                anchors = None
            else:
                continue
            if len(times) < 2:
                continue
            dt = np.diff(times)
            keep = dt > 1e-12
            model = ctx.model(skeleton)
            rotations = model.joint_rotations(q)
            from vhdsl.rules.kinematic_model import relative_angles

            angles = relative_angles(rotations)  # (N-1, J)
            if motion.interpolation != "slerp":
                if id(skeleton) not in rotation_columns:
                    rotation_columns[id(skeleton)] = _rotation_columns(skeleton)
                cols, joints, starts = rotation_columns[id(skeleton)]
                if len(cols):
                    # Each joint's largest rotational DOF change: one max over each
                    # joint's run of columns (they are consecutive, joint by joint).
                    per_dof = np.abs(np.diff(q[:, cols], axis=0))
                    largest = np.maximum.reduceat(per_dof, starts, axis=1)
                    angles[:, joints] = np.maximum(angles[:, joints], largest)
            speeds = np.where(keep[:, None], angles / np.where(keep, dt, 1.0)[:, None], 0.0)
            fastest = np.argmax(speeds, axis=0)  # per joint: the first interval at its maximum
            top = speeds[fastest, np.arange(speeds.shape[1])]
            # ``not <=`` rather than ``>``: a NaN speed is reported, as it always was.
            for j in np.flatnonzero(~(top <= limit * (1 + 1e-9))).tolist():
                joint = skeleton.joints[j]
                worst = int(fastest[j])
                speed = float(top[j])
                t0, t1 = float(times[worst]), float(times[worst + 1])
                span, labels = _where(motion, joint, worst + 1, anchors)
                yield self.diagnostic(
                    f"`{joint.name}` turns at {number(math.degrees(speed), 0)} deg/s between {number(t0)} s and "
                    f"{number(t1)} s, faster than the plausible maximum of {number(math.degrees(limit), 0)} deg/s",
                    span,
                    labels=labels,
                    help="check this key's time and values; raise the maximum (VH421 in [tool.vhc.tolerances]) for truly fast motion",
                )


def _rotation_columns(skeleton):
    """(columns of q, joint of each run, start of each run in ``columns``): the
    rotational DOFs' columns (``q``'s layout: each joint's DOFs in order, joint after
    joint), grouped into one run per joint that has any."""
    cols, joints, starts = [], [], []
    offset = 0
    for j, joint in enumerate(skeleton.joints):
        mine = [offset + k for k, d in enumerate(joint.dofs) if d.kind == "rotation"]
        if mine:
            joints.append(j)
            starts.append(len(cols))
            cols.extend(mine)
        offset += len(joint.dofs)
    return np.array(cols, dtype=np.intp), np.array(joints, dtype=np.intp), np.array(starts, dtype=np.intp)


def _key_samples(motion, column):
    """(times (N,), poses (N, D), anchor keys (N,)) at every key time, wrapping once
    for a loop; each DOF interpolated linearly between the keys that set it."""
    keys = motion.keys
    columns = hasattr(keys, "tracks")  # keys checked as columns: arrays, no key built
    if columns:
        times = np.unique(keys.times).tolist()
        tracks = keys.tracks()
    else:
        times = sorted({k.time for k in keys})
        tracks: dict[str, tuple[list[float], list[float]]] = {}
        for key in keys:
            for name, value in key.values.items():
                t, v = tracks.setdefault(name, ([], []))
                t.append(key.time)
                v.append(value)
    grid = list(times)
    if motion.loop and motion.duration > 0 and len(times) > 0 and times[0] + motion.duration > times[-1] + 1e-12:
        grid.append(times[0] + motion.duration)
    grid_a = np.array(grid)
    q = np.zeros((len(grid), len(column)))
    for name, (t, v) in tracks.items():
        if name not in column:
            continue
        values = np.interp(grid_a, t, v)
        if len(grid) > len(times):
            values[-1] = values[0]  # the loop closes on the first key's pose
        q[:, column[name]] = values
    if columns:
        return grid_a, q, _Anchors(keys, len(grid) > len(times))
    by_time: dict[float, list] = {}
    for key in keys:
        by_time.setdefault(key.time, []).append(key)
    anchors = [by_time[t] for t in times]
    if len(grid) > len(times):
        anchors.append(by_time[times[0]])
    return grid_a, q, anchors


class _Anchors:
    """The keys at each key time (in key order), as ``_key_samples`` lists them, for
    keys checked as columns: a group's keys are built only when it is read."""

    def __init__(self, keys, wrapped: bool):
        self.keys = keys
        self.order = np.argsort(keys.times, kind="stable")
        ordered = keys.times[self.order]
        unique = np.unique(ordered)
        self.bounds = np.searchsorted(ordered, np.append(unique, np.inf))
        self.size = len(unique) + (1 if wrapped else 0)

    def __len__(self) -> int:
        return self.size

    def __getitem__(self, index):
        if isinstance(index, slice):
            return (self[i] for i in range(*index.indices(self.size)))
        group = index if index < len(self.bounds) - 1 else 0  # the wrap: the first time's keys
        return [self.keys[int(j)] for j in self.order[self.bounds[group] : self.bounds[group + 1]]]


def _where(motion, joint, index, anchors):
    """The span to point at: the assignment of ``joint``'s DOF in the key that ends
    the interval (or that key's time, or the frame table)."""
    if anchors is None:
        return motion.frames_span or motion.name_span, []
    prefix = joint.name + "."
    for key in anchors[index]:
        for name, span in key.spans.items():
            if name.startswith(prefix):
                return span, [Label(key.time_span, "this key")]
    later = (k for group in anchors[index:] for k in group)  # lazily: the first match ends it
    for key in later:
        for name, span in key.spans.items():
            if name.startswith(prefix):
                return span, []
    return anchors[index][0].time_span, []
