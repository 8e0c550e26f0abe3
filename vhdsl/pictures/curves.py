"""What `vhc plot` draws, as numbers: one :class:`Panel` per DOF (its samples in the
unit it was declared in, its keys, its limits, which samples lie outside them) or per
joint (world x/y/z, the seed's Fig. 5).

Invariants: every array of a panel is in the panel's ``unit`` (the IR's SI values
converted once, here); ``times`` increase; ``outside`` has one entry per sample. All
sampling is one vectorised call of :meth:`MotionIR.sample` for every DOF and time.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

# Display units: factor from SI (rad or m) to the unit.
ANGLE_UNITS = {"deg": 180.0 / math.pi, "rad": 1.0}
LENGTH_UNITS = {"m": 1.0, "cm": 100.0, "mm": 1000.0}
MAX_SAMPLES = 4000  # per curve: finer than any plot can show, and bounded for long motions


@dataclass(frozen=True)
class Panel:
    """One panel. ``title`` "joint.dof" or the joint's name; ``unit`` the y unit;
    ``times`` (N,) s; ``values`` (N, C) one column per ``labels`` entry; ``key_times``
    (K,) and ``key_values`` (K, C) the motion's keys that set this DOF (empty for a
    frame table, whose rows are the curve itself); ``limits`` (lo, hi) in ``unit`` or
    None (a joint panel, or an unlimited DOF); ``outside`` (N,) bool, samples beyond
    the limits."""

    title: str
    unit: str
    times: np.ndarray
    values: np.ndarray
    labels: tuple[str, ...]
    key_times: np.ndarray
    key_values: np.ndarray
    limits: tuple[float, float] | None = None
    outside: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))


class SelectionError(ValueError):
    """A joint or DOF name the skeleton does not have (the message names them)."""


def declared_unit(dof, sources) -> str:
    """The unit a DOF's limits were written in (``deg``/``rad``, ``m``/``cm``/``mm``),
    read from the limits' source text; deg or m when it cannot be told."""
    text = ""
    span = dof.limits_span
    if span is not None and span.path in (sources or {}):
        source = sources[span.path]
        data = getattr(source, "data", None) or source.text.encode("utf-8")
        text = data[span.start : span.end].decode("utf-8", errors="replace")
    units = ANGLE_UNITS if dof.kind == "rotation" else LENGTH_UNITS
    found = [u for u in re.findall(r"[A-Za-z]+", text) if u in units]
    if found and len(set(found)) == 1:
        return found[0]
    return "deg" if dof.kind == "rotation" else "m"


def animated_dofs(motion) -> list[int]:
    """Indices of the DOFs the motion sets (keys or frame channels), skeleton order."""
    dofs: set[int] = set()
    for track in motion.tracks:
        dofs.update(int(d) for d in track.dofs)
    for joint in motion.slerp_joints:
        dofs.update(int(d) for d in joint.dofs)
    return sorted(dofs)


def resolve_dofs(skeleton, joints=(), dofs=()) -> list[int]:
    """DOF indices for ``--joint`` (all of a joint's DOFs) and ``--dof`` names."""
    out: list[int] = []
    for name in joints:
        if name not in skeleton.joint_names:
            raise SelectionError(_unknown("joint", name, skeleton.joint_names))
        out += list(skeleton.joints[skeleton.joint_index(name)].dofs)
    for name in dofs:
        if name not in skeleton.dof_names:
            raise SelectionError(_unknown("DOF", name, skeleton.dof_names))
        out.append(skeleton.dof_index(name))
    return list(dict.fromkeys(out))


def resolve_joints(skeleton, names) -> list[int | str]:
    """Joint indices for ``--positions --joint``; a site's name stands for the site
    (kept as its name)."""
    out: list[int | str] = []
    for name in names:
        if name in skeleton.joint_names:
            out.append(skeleton.joint_index(name))
        elif name in skeleton.site_names:
            out.append(name)
        else:
            raise SelectionError(_unknown("joint or site", name, skeleton.joint_names + skeleton.site_names))
    return list(dict.fromkeys(out))


def _unknown(what: str, name: str, known: list[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, known, n=3)
    hint = f"; did you mean {', '.join(f'`{c}`' for c in close)}?" if close else f"; {what}s: {', '.join(known[:12])}{' …' if len(known) > 12 else ''}"
    return f"the skeleton has no {what} `{name}`{hint}"


def sample_times(motion, fps: float | None = None) -> np.ndarray:
    """The curve's times: a frame table's own rows, else ``fps`` (default: enough for
    a smooth curve, 200 samples a second), at most :data:`MAX_SAMPLES` over the
    duration, always including the keys so that a key sits on its curve."""
    if motion.duration <= 0:
        return np.zeros(1)
    if fps is None:
        fps = motion.rate if motion.keys is None and motion.rate else 200.0  # a composed motion has neither
    fps = min(fps, (MAX_SAMPLES - 1) / motion.duration)
    t = np.linspace(0.0, motion.duration, int(np.floor(motion.duration * fps + 1e-9)) + 1)
    if motion.keys is not None:
        t = np.union1d(t, motion.key_times())
    return t


def _keys_of(motion, dof_name: str) -> tuple[np.ndarray, np.ndarray]:
    if motion.keys is None:
        return np.zeros(0), np.zeros(0)
    pairs = [(k.time, k.values[dof_name]) for k in motion.keys if dof_name in k.values]
    if not pairs:
        return np.zeros(0), np.zeros(0)
    times, values = zip(*pairs)
    return np.array(times, dtype=float), np.array(values, dtype=float)


def dof_panels(motion, dofs: list[int], sources=None, fps: float | None = None) -> list[Panel]:
    """One panel per DOF index: samples and keys in the DOF's declared unit."""
    skeleton = motion.skeleton
    t = sample_times(motion, fps)
    values = motion.sample(times=t).values  # (N, D) SI, one call for all DOFs
    panels = []
    for d in dofs:
        dof = skeleton.dofs[d]
        unit = declared_unit(dof, sources)
        factor = (ANGLE_UNITS if dof.kind == "rotation" else LENGTH_UNITS)[unit]
        lo, hi = dof.limits
        column = values[:, d]
        outside = (column < lo - 1e-12) | (column > hi + 1e-12)
        limits = None if not (np.isfinite(lo) or np.isfinite(hi)) else (lo * factor, hi * factor)
        key_t, key_v = _keys_of(motion, dof.name)
        panels.append(Panel(dof.name, unit, t, column[:, None] * factor, ("value",), key_t, key_v[:, None] * factor, limits, outside))
    return panels


def position_panels(motion, joints: list[int | str], fps: float | None = None) -> list[Panel]:
    """One panel per joint (index) or site (name): its world x, y, z in metres over
    time, keys marked at the motion's key times."""
    skeleton = motion.skeleton
    t = sample_times(motion, fps)
    result = skeleton.forward(motion.sample(times=t).values, rotations=any(isinstance(j, str) for j in joints))
    key_t = motion.key_times() if motion.keys is not None else np.zeros(0)
    at_keys = np.searchsorted(t, key_t)  # keys are among the sample times
    panels = []
    for j in joints:
        if isinstance(j, str):
            xyz, title = result.site_positions[:, skeleton.site_names.index(j), :], f"site {j}"
        else:
            xyz, title = result.positions[:, j, :], skeleton.joint_names[j]
        panels.append(Panel(title, "m", t, xyz, ("x", "y", "z"), key_t, xyz[at_keys], None, np.zeros(len(t), dtype=bool)))
    return panels


def moving_joints(motion) -> list[int]:
    """Joints that carry a DOF the motion sets (the default for ``--positions``)."""
    skeleton = motion.skeleton
    return sorted({int(skeleton.dof_joint[d]) for d in animated_dofs(motion)})
