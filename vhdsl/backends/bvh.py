"""BVH (Biovision Hierarchy) from the IR: a skeleton and one motion as a HIERARCHY
and a MOTION table, in degrees and centimetres (or the ``unit`` asked for: BVH itself
has none, and `vhc import --unit` reads the same four, so a file imported in metres
and written in metres comes back with its own numbers).

What each joint becomes (docs/backends.md#bvh has the user's version):

* name: its ``original`` name when it has one (an imported file gets its own names
  back byte for byte), else its vhdsl name;
* ``OFFSET``: the joint's rest offset;
* **exact joints** — no rest rotation, every DOF about or along a coordinate axis
  (±x, ±y, ±z: mirrored DOFs are negated axes), and every translation before every
  rotation — get one channel per DOF, in the DOF order: ``rz, rx, ry`` is
  ``Zrotation Xrotation Yrotation``, a value about a negated axis is written negated,
  and a translation is written as offset + value on its axis, because BVH position
  channels replace the OFFSET (the importer's inverse);
* **baked joints** — anything else (``orient``, ``dh``, a general axis, a translation
  after a rotation) — get ``Xposition Yposition Zposition`` when they translate and
  ``Zrotation Yrotation Xrotation`` holding their whole local transform (rest rotation
  included) per frame, so every joint and site lands where vhdsl puts it; the
  channels no longer map one to one onto the DOFs, which VH702 says;
* an ``End Site``: on a joint without child joints, its first site (a leaf with no
  site gets none, as BVH allows).

Frames: a dense motion at its own rate, its rows exactly (not resampled); a keyed one
sampled at ``fps`` (default 30, or the keys' own rate when they are evenly spaced).
Numbers: fixed-point with 10 decimals through :func:`vhdsl.backends.numbers.fixed`
(trailing zeros dropped, so an imported file's numbers come back as written); the few
values that would lose more than 1e-9 of themselves that way (|v| < 0.05 with more
digits) are written with 15 significant digits (``%.15g``).
"""

from __future__ import annotations

import math

import numpy as np

from vhdsl.backends import numbers
from vhdsl.backends.local import local_transforms
from vhdsl.backends.tree import walk
from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.ir.rotations import euler_from_matrix

#: Length units a BVH can be written in, in metres (the importer's --unit choices).
UNITS = {"cm": 0.01, "mm": 0.001, "m": 1.0, "in": 0.0254}
DEFAULT_UNIT = "cm"
DECIMALS = 10
DEFAULT_FPS = 30.0
AXES = ("x", "y", "z")
EULER = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # Zrotation Yrotation Xrotation


def _axis_index(axis: np.ndarray) -> tuple[int, float] | None:
    """(coordinate index, sign) when ``axis`` is ±x, ±y or ±z exactly, else None."""
    nonzero = np.flatnonzero(np.abs(axis) > 0.0)
    if len(nonzero) != 1 or abs(abs(axis[nonzero[0]]) - 1.0) > 1e-12:
        return None
    return int(nonzero[0]), float(np.sign(axis[nonzero[0]]))


class JointPlan:
    """How one joint is written: ``channels`` [(BVH name, column recipe)]; ``exact``
    whether the channels are its DOFs one to one."""

    def __init__(self, skeleton, j: int, scale: float = 1.0 / UNITS[DEFAULT_UNIT]):
        joint = skeleton.joints[j]
        self.index = j
        self.name = joint.original or joint.name
        self.offset = np.asarray(joint.offset) * scale
        kinds = [skeleton.dof_kind[d] for d in joint.dofs]
        axes = [_axis_index(np.asarray(skeleton.dof_axis[d])) for d in joint.dofs]
        ordered = all(not (kinds[i] == "translation" and "rotation" in kinds[:i]) for i in range(len(kinds)))
        rest = np.asarray(joint.rest_rotation)
        self.exact = ordered and all(a is not None for a in axes) and np.array_equal(rest, np.eye(3))
        self.reason = ""
        if not self.exact:
            self.reason = (
                "a rest rotation (orient or dh)"
                if not np.array_equal(rest, np.eye(3))
                else "a DOF about a general axis" if any(a is None for a in axes) else "a translation after a rotation"
            )
        self.channels: list[tuple[str, tuple]] = []
        if self.exact:
            for d, kind, (axis, sign) in zip(joint.dofs, kinds, axes):
                letter = AXES[axis].upper()
                if kind == "rotation":
                    self.channels.append((f"{letter}rotation", ("rot", d, sign)))
                else:
                    self.channels.append((f"{letter}position", ("pos", d, sign, self.offset[axis])))
            # Readers such as Blender take 0 or 3 rotation channels per joint: a joint
            # with one or two gets the missing axes after its own, always 0, which
            # leaves R1·R2 unchanged (R·Rot(a, 0) = R).
            used = {name[0] for name, recipe in self.channels if recipe[0] == "rot"}
            if 0 < len(used) < 3:
                self.channels += [(f"{letter}rotation", ("zero",)) for letter in "XYZ" if letter not in used]
        else:
            if "translation" in kinds:
                self.channels += [(f"{a.upper()}position", ("baked-pos", k)) for k, a in enumerate(AXES)]
            self.channels += [(f"{a}rotation", ("baked-rot", k)) for k, a in enumerate("ZYX")]


def _frame_times(motion, fps: float | None) -> tuple[np.ndarray, float]:
    """(times, rate) of the frames to write."""
    if motion.rate is not None and fps is None:
        rate = float(motion.rate)
    elif fps is not None:
        rate = float(fps)
    else:
        keys = motion.key_times()
        rate = DEFAULT_FPS
        if len(keys) > 2:
            steps = np.diff(keys)
            if np.allclose(steps, steps[0], rtol=1e-9, atol=1e-12) and keys[0] == 0.0:
                rate = 1.0 / float(steps[0])
    count = int(math.floor(motion.duration * rate + 1e-9)) + 1
    return np.arange(count) / rate, rate


def dense_frames(motion) -> np.ndarray | None:
    """The (rows, D) frame table of a dense motion exactly as checked (every DOF a
    table column fills, others 0), or None for a keyed motion. Read from the tracks,
    not resampled: sampling a looping motion at its duration would give frame 0."""
    if motion.rate is None or motion.slerp_joints:
        return None
    rows = None
    for track in motion.tracks:
        rows = len(track.times) if rows is None else rows
    if rows is None:
        return None
    rows = int(round(motion.duration * motion.rate)) + 1
    out = np.zeros((rows, len(motion.skeleton.dofs)))
    for track in motion.tracks:
        values = track.values[:rows]
        if len(values) < rows:  # a loop keeps no row at its duration: it is row 0 again
            values = np.concatenate([values, np.repeat(values[:1], rows - len(values), axis=0)])
        out[:, track.dofs] = values
    return out


def build_columns(skeleton, plans: list[JointPlan], q: np.ndarray, scale: float = 1.0 / UNITS[DEFAULT_UNIT]) -> np.ndarray:
    """The (N, channels) table in BVH units (deg, and lengths times ``scale``: 100
    for centimetres) for poses ``q`` (N, D)."""
    n = q.shape[0]
    total = sum(len(p.channels) for p in plans)
    out = np.empty((n, total))
    baked = [p.index for p in plans if not p.exact]
    local = local_transforms(skeleton, q, baked) if baked else {}
    column = 0
    degrees = 180.0 / math.pi
    for plan in plans:
        euler = None
        if not plan.exact:
            rotations, translations = local[plan.index]
            euler = euler_from_matrix(np.ascontiguousarray(rotations), EULER)
        for _, recipe in plan.channels:
            kind = recipe[0]
            if kind == "rot":
                out[:, column] = q[:, recipe[1]] * (recipe[2] * degrees)
            elif kind == "pos":
                out[:, column] = q[:, recipe[1]] * (recipe[2] * scale) + recipe[3]
            elif kind == "zero":
                out[:, column] = 0.0
            elif kind == "baked-pos":
                out[:, column] = translations[:, recipe[1]] * scale
            else:
                out[:, column] = euler[:, recipe[1]] * degrees
            column += 1
    return out


def format_table(values: np.ndarray) -> str:
    """Rows of space-separated numbers (see the module docstring for the precision)."""
    if values.size == 0:
        return "\n" * values.shape[0]
    flat = np.ascontiguousarray(values).ravel()
    text = numbers.fixed(flat, DECIMALS, group=values.shape[1], sep=" ", group_sep="\n")
    # Rounding to DECIMALS moves a value by at most 0.5e-10, more than 1e-9 of it only
    # when |v| < 0.05: only those few are looked at.
    small = np.flatnonzero(np.abs(flat) < 0.05)
    scale = 10.0**DECIMALS
    tiny = flat[small]
    loose = small[np.abs(np.rint(tiny * scale) / scale - tiny) > 1e-9 * np.abs(tiny)]
    if loose.size:
        cells = text.replace("\n", " ").split(" ")
        for i in loose.tolist():
            cells[i] = f"{float(flat[i]):.15g}"
        columns = values.shape[1]
        text = "\n".join(" ".join(cells[r * columns : (r + 1) * columns]) for r in range(values.shape[0]))
    return text + "\n"


def _number(value: float) -> str:
    text = f"{value:.12g}"
    return "0" if float(text) == 0.0 else text


def emit(skeleton, motions, *, fps: float | None = None, report=None, unit: str = DEFAULT_UNIT) -> str:
    """The BVH text of ``skeleton`` and the first of ``motions`` (its rest pose, one
    frame, when there is none), lengths in ``unit`` (:data:`UNITS`). ``report``
    receives the VH701/VH702 diagnostics."""
    if unit not in UNITS:
        raise ValueError(f"a BVH length unit is one of {', '.join(UNITS)}, not {unit!r}")
    scale = 1.0 / UNITS[unit]
    report = report or (lambda d: None)
    plans = [JointPlan(skeleton, j, scale) for j in range(len(skeleton.joints))]
    children: dict[int, list[int]] = {}
    for j in range(1, len(skeleton.joints)):
        children.setdefault(int(skeleton.parents[j]), []).append(j)
    sites_of: dict[int, list] = {}
    for site in skeleton.sites:
        sites_of.setdefault(site.joint, []).append(site)
    lines = ["HIERARCHY"]

    # The hierarchy in document order without recursion (vhdsl.backends.tree.walk).
    for j, depth, closing in walk(children, [0]):
        pad = "\t" * depth
        if closing:
            if j not in children and sites_of.get(j):
                end = np.asarray(sites_of[j][0].offset) * scale
                lines.extend([f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET {' '.join(_number(v) for v in end)}", f"{pad}\t}}"])
            lines.append(f"{pad}}}")
            continue
        plan = plans[j]
        keyword = "ROOT" if depth == 0 else "JOINT"
        lines.append(f"{pad}{keyword} {plan.name}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}\tOFFSET {' '.join(_number(v) for v in plan.offset)}")
        if plan.channels:
            lines.append(f"{pad}\tCHANNELS {len(plan.channels)} {' '.join(name for name, _ in plan.channels)}")
    motion = motions[0] if motions else None
    if motion is None:
        q = np.zeros((1, len(skeleton.dofs)))
        rate = DEFAULT_FPS
    else:
        q = dense_frames(motion) if fps is None else None
        if q is not None:
            rate = float(motion.rate)
        else:
            times, rate = _frame_times(motion, fps)
            q = motion.sample(times=times).values
    table = build_columns(skeleton, plans, q, scale)
    lines += ["MOTION", f"Frames: {q.shape[0]}", f"Frame Time: {_number(1.0 / rate)}"]
    for plan in plans:
        if not plan.exact:
            report(
                diagnostic(
                    "VH702",
                    f"joint `{skeleton.joints[plan.index].name}` has {plan.reason}: its BVH channels hold its whole local transform, not its DOFs one to one",
                    skeleton.joints[plan.index].span,
                    help="joint positions agree with vhdsl's; the angles in the BVH are ZYX angles of the joint's local rotation",
                )
            )
    report(_lossy(skeleton, motion, children, sites_of))
    return "\n".join(lines) + "\n" + format_table(table)


def _lossy(skeleton, motion, children, sites_of) -> Diagnostic:
    """The one note of what the BVH leaves out, naming only what this model has."""
    lost = []
    limited = sum(1 for d in skeleton.dofs if np.isfinite(d.limits).any())
    if limited:
        lost.append(f"the limits of {limited} DOF(s)")
    # A leaf's segment that carries its End Site is what the importer makes of one:
    # the End Site keeps its end, so only the others (and any mass) are lost.
    carriers = {sites_of[j][0].segment for j in sites_of if j not in children}
    others = [s for s in skeleton.segments if s.name not in carriers]
    if others:
        lost.append(f"{len(others)} segment(s) with their lengths and directions")
    massive = sum(1 for s in skeleton.segments if s.mass > 0)
    if massive:
        lost.append(f"the masses of {massive} segment(s)")
    dropped = sum(len(s) - (1 if j not in children else 0) for j, s in sites_of.items())
    if dropped:
        lost.append(f"{dropped} site(s) that are not a leaf's End Site")
    if motion is not None:
        if motion.rate is None:
            lost.append(f"the `{motion.interpolation}` interpolation between keys (the motion is sampled)")
        if motion.loop:
            lost.append("the loop flag")
    what = ", ".join(lost) if lost else "nothing this file uses"
    return diagnostic(
        "VH701",
        f"BVH keeps the joint tree, offsets, channels and frames; it leaves out {what}",
        skeleton.span,
        help="keep the .vh as the source; see docs/backends.md#bvh",
    )


__all__ = ["DEFAULT_UNIT", "UNITS", "dense_frames", "emit", "format_table"]
