"""A motion as one X3D 4.0 ``HAnimMotion`` node (HAnim 2.0, HAnim component level 2):
``--animation hanim-motion``.

An HAnimMotion holds a whole motion as frames, BVH-style: ``joints`` names the joints
it drives (their HAnimJoint ``name``), ``channels`` says, per joint, how many values a
frame holds for it and what they are (``6 Xposition Yposition Zposition Zrotation
Xrotation Yrotation 3 Zrotation Xrotation Yrotation …``), ``values`` is every frame's
values in that order, ``frameDuration`` the time from one frame to the next. A browser
sets each listed joint's ``translation`` / ``rotation`` from the frame (positions in
metres, rotations in degrees, composed in the listed order: ``Zrotation Xrotation
Yrotation`` is R = Rz · Rx · Ry) and interpolates between frames (lerp / slerp).

**Frames.** A frame table (dense motion) keeps its own frames: frame i at i / rate,
``frameDuration`` = 1 / rate. A keyed motion is sampled at ``--fps`` (default 30),
rounded so that a whole number M = round(duration · fps) of steps spans the duration:
M + 1 frames at i · duration / M, ``frameDuration`` = duration / M (the browser's
cycle is (frames − 1) · frameDuration = the duration). The browser then agrees with
vhc at every frame; between frames it slerps the joint rotations, which differs from
the IR's interpolation by the curvature of the motion over one frame.

**Values.** The same HAnimJoint field values the interpolators would carry
(:func:`~vhdsl.backends.animation.hanim_fields`: rest rotations folded into the
centres), for every joint whose DOFs the motion sets: rotation channels when one of
those is a rotation (the composed rotation as Z-X-Y Euler angles, :func:`euler_zxy`;
any composed rotation has such angles, so nothing is lost), position channels when
one is a translation.
"""

from __future__ import annotations

import numpy as np

from vhdsl.backends import numbers
from vhdsl.backends.animation import DEFAULT_FPS, hanim_fields
from vhdsl.backends.local import local_transforms
from vhdsl.hanim.rotations import euler_zxy

ROTATION_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
DEGREE_DECIMALS = 6  # 1e-6 deg = 1.7e-8 rad


def frame_times(motion, fps: float | None) -> tuple[np.ndarray, float]:
    """(times (N,) s, frameDuration s) of ``motion``'s frames (see the module docstring)."""
    if motion.keys is None and motion.rate:
        return motion.key_times(), 1.0 / motion.rate
    if motion.duration <= 0:
        return np.zeros(1), 1.0 / (fps or DEFAULT_FPS)
    steps = max(1, int(round(motion.duration * (fps or DEFAULT_FPS))))
    return np.arange(steps + 1) * (motion.duration / steps), motion.duration / steps


def _animated_joints(motion) -> dict[int, set[str]]:
    """{joint index: {"rotation", "translation"}} for the joints whose DOFs it sets."""
    sk = motion.skeleton
    dofs: set[int] = set()
    for track in motion.tracks:
        dofs.update(np.asarray(track.dofs).tolist())
    for joint in motion.slerp_joints:
        dofs.update(np.asarray(joint.dofs).tolist())
    out: dict[int, set[str]] = {}
    for d in sorted(dofs):
        out.setdefault(int(sk.dof_joint[d]), set()).add(sk.dof_kind[d])
    return dict(sorted(out.items()))


def build(motion, *, fps: float | None, length_decimals: int, joint_name, enabled: bool = True) -> dict:
    """Template data of one HAnimMotion: ``joint_name(index)`` is the HAnimJoint
    ``name`` the output gives a joint (HAnimMotion finds joints by it)."""
    sk = motion.skeleton
    times, frame_duration = frame_times(motion, fps)
    animated = _animated_joints(motion)
    q = motion.sample(times=times).values
    local = local_transforms(sk, q, list(animated))
    names, channels, columns = [], [], []
    for j, kinds in animated.items():
        r, t = hanim_fields(sk, j, local[j][0], local[j][1])
        parts: list[str] = []
        if "translation" in kinds:
            parts += POSITION_CHANNELS
            columns.append(np.asarray(t, dtype=float))
        if "rotation" in kinds:
            parts += ROTATION_CHANNELS
            columns.append(np.degrees(euler_zxy(r)))
        names.append(joint_name(j))
        channels.append(f"{len(parts)} {' '.join(parts)}")
    # One (frames, channels) array, one vectorised formatting call, one frame a line;
    # metres and degrees share the finer of their two precisions.
    table = np.concatenate(columns, axis=1) if columns else np.zeros((len(times), 0))
    decimals = max(length_decimals, DEGREE_DECIMALS)
    rows = numbers.fixed(table, decimals, group=table.shape[1], group_sep="\n") if table.size else ""
    return {
        "name": motion.name,
        "joints": " ".join(names),
        "channels": " ".join(channels),
        "frame_values": rows,
        "frames": len(times),
        "frame_duration": numbers.fixed([frame_duration], 12),
        "loop": motion.loop,
        "enabled": enabled,
        "rate": 1.0 / frame_duration,
        "dense": motion.keys is None,
    }


__all__ = ["POSITION_CHANNELS", "ROTATION_CHANNELS", "build", "frame_times"]
