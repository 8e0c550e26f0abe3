"""The MuJoCo back end: a skeleton (and its motions) as MJCF XML.

Mapping (docs/backends.md, "MJCF"):

* joint j -> ``<body name="j">`` nested as the tree, ``pos`` = its offset and
  ``quat`` = its rest rotation (w, x, y, z) in the parent body's frame;
* each DOF -> a ``<joint>`` of that body, named like the DOF (``l_knee.rx``), in
  written order: ``hinge`` for a rotation, ``slide`` for a translation, ``axis`` in
  the body frame, ``range`` when both limits are finite (``autolimits`` makes it
  limited). MuJoCo applies a body's joints in order, each in the frame the ones
  before left (xquat ← xquat·qloc), and every DOF acts at the joint's origin: the IR's
  Eq. 1, so qpos = the IR's q and q = 0 (``qpos0``) is the rest pose;
* the segments of a joint -> one ``<inertial>`` (their total mass, combined centre of
  mass, and inertia about it by the parallel-axis theorem, ``fullinertia``) and a
  capsule ``<geom>`` per segment from the joint along the segment, for the eye
  (``contype``/``conaffinity`` 0, no mass: the inertial is explicit). A body without
  mass gets :data:`MIN_MASS` (MuJoCo rejects massless moving bodies);
* sites -> ``<site>`` in their joint's body;
* the world: +Y up as in the IR, so ``<option gravity="0 -9.81 0"/>``;
* ``<keyframe>``: ``rest`` (q = 0), then every motion sampled every 1/``fps`` s
  (default 30) from 0 to its duration, ``<key name="<motion>-<k>" time= qpos=>``.

**Principal moments.** MuJoCo needs every principal moment of inertia positive and
the three to satisfy A + B ≥ C. Where the data gives less (a segment whose radius of
gyration is smaller than its centre-of-mass offset makes a zero or negative moment),
each moment is raised to at least :data:`INERTIA_FLOOR` × the body's mass (kg·m²: a
radius of gyration of 1 mm) and the smallest until A + B ≥ C, keeping the principal
axes; warning VH720 says which body and by how much. Nothing else is changed.

Numbers are written with Python's ``repr`` (the shortest text that reads back as the
same double), so MuJoCo's FK agrees with the IR's to rounding.
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from vhdsl.backends.tree import walk
from vhdsl.ir.rotations import matrix_to_quaternion

MIN_MASS = 1e-12  # kg: massless moving bodies are rejected; small enough not to show in the COM
INERTIA_FLOOR = 1e-6  # × mass, kg·m²: the smallest principal moment written
GRAVITY = 9.81
CAPSULE_RADIUS = 0.04  # × segment length, for the geoms drawn


def _numbers(values) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def body_inertial(skeleton, joint: int, members=None) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com (3,), inertia (3, 3) about that com) of all segments of ``joint``,
    in the joint's frame (parallel-axis theorem to combine them), as the data gives
    it (see :func:`valid_inertia` for what MuJoCo accepts). ``members``: the joint's
    segments when the caller has them by joint (else they are looked up)."""
    if members is None:
        members = [s for s in skeleton.segments if s.joint == joint]
    mass = sum(s.mass for s in members)
    if mass <= 0.0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    com = sum(s.mass * s.com for s in members) / mass
    inertia = np.zeros((3, 3))
    for s in members:
        d = s.com - com
        inertia += s.inertia + s.mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return mass, com, inertia


def valid_inertia(mass: float, inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(inertia MuJoCo accepts, the principal moments before when they had to change,
    else None): each principal moment ≥ INERTIA_FLOOR × mass, the smallest raised
    until A + B ≥ C; the principal axes kept."""
    floor = max(INERTIA_FLOOR * mass, MIN_MASS)
    symmetric = 0.5 * (inertia + inertia.T)
    moments, axes = np.linalg.eigh(symmetric)  # ascending
    fixed = np.maximum(moments, floor)
    if fixed[0] + fixed[1] < fixed[2]:
        fixed[0] = fixed[2] - fixed[1]
    if np.array_equal(fixed, moments):
        return symmetric, None
    return (axes * fixed) @ axes.T, moments


def to_mjcf(skeleton, motions=(), *, fps: float | None = None, where=None, warnings: list | None = None) -> str:
    """MJCF text of ``skeleton`` and ``motions`` (their keyframes sampled every 1/fps s):
    bodies named like the joints, joints like the DOFs, so ``model.body(name)`` /
    ``model.joint(dof_name)`` find them. ``warnings`` (a list) receives a VH720
    diagnostic for every body whose inertia had to be made valid; ``where`` (a
    :class:`~vhdsl.backends.scene.Locator`) adds source comments."""
    children: dict[int, list[int]] = {}
    for joint in skeleton.joints:
        children.setdefault(joint.parent, []).append(joint.index)
    lines = [
        "<mujoco model=" + quoteattr(skeleton.name) + ">",
        '  <compiler angle="radian" autolimits="true"/>',
        f'  <option gravity="0 {-GRAVITY!r} 0"/>',
        "  <worldbody>",
    ]

    def comment(span) -> str:
        text = where.where(span) if where is not None else ""
        return f"  <!-- {_comment_text(text)} -->" if text else ""

    segments_of: dict[int, list] = {}
    for s in skeleton.segments:
        segments_of.setdefault(s.joint, []).append(s)
    sites_of: dict[int, list] = {}
    for site in skeleton.sites:
        sites_of.setdefault(site.joint, []).append(site)

    def body(j: int, depth: int) -> None:
        """The opening of joint j's body, its inertial, joints, geoms and sites."""
        joint = skeleton.joints[j]
        pad = "  " * depth
        quat = matrix_to_quaternion(joint.rest_rotation)
        lines.append(f"{pad}<body name={quoteattr(joint.name)} pos=\"{_numbers(joint.offset)}\" quat=\"{_numbers(quat)}\">{comment(joint.span)}")
        mass, com, inertia = body_inertial(skeleton, j, segments_of.get(j, []))
        if mass <= 0.0:
            mass, inertia = MIN_MASS, np.eye(3) * MIN_MASS
        else:
            inertia, before = valid_inertia(mass, inertia)
            if before is not None and warnings is not None:
                warnings.append(_inertia_warning(skeleton, joint, before, np.linalg.eigvalsh(inertia)))
        full = _numbers([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]])
        lines.append(f'{pad}  <inertial pos="{_numbers(com)}" mass="{mass!r}" fullinertia="{full}"/>')
        for d in joint.dofs:
            dof = skeleton.dofs[d]
            kind = "hinge" if dof.kind == "rotation" else "slide"
            lo, hi = dof.limits
            limits = f' range="{_numbers([lo, hi])}"' if np.isfinite(lo) and np.isfinite(hi) else ""
            lines.append(f'{pad}  <joint name={quoteattr(dof.name)} type="{kind}" axis="{_numbers(dof.axis)}"{limits}/>')
        for s in segments_of.get(j, ()):
            if s.length > 0:
                lines.append(
                    f'{pad}  <geom name={quoteattr(s.name)} type="capsule" fromto="0.0 0.0 0.0 {_numbers(s.end)}" size="{CAPSULE_RADIUS * s.length!r}" contype="0" conaffinity="0" mass="0"/>'
                )
        for site in sites_of.get(j, ()):
            lines.append(f'{pad}  <site name={quoteattr(site.name)} pos="{_numbers(site.offset)}"/>')

    # Bodies nested as the tree, in document order without recursion (tree.walk);
    # segments and sites by joint, so a body costs its own parts, not the whole list.
    for j, depth, closing in walk(children, children.get(-1, [])):
        if closing:
            lines.append("  " * (depth + 2) + "</body>")
        else:
            body(j, depth + 2)
    lines.append("  </worldbody>")
    lines += _keyframes(skeleton, motions, fps)
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"


def _keyframes(skeleton, motions, fps) -> list[str]:
    """``<keyframe>``: the rest pose, then each motion every 1/fps s (one vectorised
    sample per motion; the text is formatted a row at a time)."""
    from vhdsl.backends.animation import DEFAULT_FPS

    rate = float(DEFAULT_FPS if fps is None else fps)
    out = ["  <keyframe>", f'    <key name="rest" time="0.0" qpos="{_numbers(np.zeros(len(skeleton.dofs)))}"/>']
    for motion in motions:
        times = motion.times_at(rate) if motion.duration > 0 else np.zeros(1)
        if motion.duration > 0 and times[-1] < motion.duration - 1e-9:
            times = np.append(times, motion.duration)
        q = motion.sample(times=times).values
        rows = [" ".join(map(repr, row)) for row in q.tolist()]
        name = motion.name
        out += [f'    <key name="{name}-{k}" time="{t!r}" qpos="{row}"/>' for k, (t, row) in enumerate(zip(times.tolist(), rows))]
    out.append("  </keyframe>")
    return out


def _inertia_warning(skeleton, joint, before, after):
    from vhdsl.diagnostics import diagnostic

    segments = [s for s in skeleton.segments if s.joint == joint.index]
    span = segments[0].span if segments else joint.span
    names = ", ".join(f"`{s.name}`" for s in segments)
    return diagnostic(
        "VH720",
        f"principal moments of inertia of body `{joint.name}` ({names}) are {_moments(before)} kg·m²; MJCF gets {_moments(after)}",
        span,
        label="MuJoCo needs positive moments with A + B ≥ C",
        help="give the segment a radius of gyration (`gyration`) at least its centre-of-mass offset, or accept the raised moments",
    )


def _comment_text(text: str) -> str:
    """Text safe inside an XML comment (no ``--``, no trailing ``-``)."""
    while "--" in text:
        text = text.replace("--", "- -")
    return text + " " if text.endswith("-") else text


def _moments(values) -> str:
    return "(" + ", ".join(f"{v:.3g}" for v in values) + ")"


def emit(skeleton, motion_irs, *, source: str, title: str, sources=None, options=None, warnings: list | None = None) -> str:
    """MJCF text for ``skeleton`` and ``motion_irs`` (keyframes at ``options.fps``)."""
    from vhdsl.backends.scene import Locator

    fps = options.fps if options is not None else None
    text = to_mjcf(skeleton, motion_irs, fps=fps, where=Locator(sources), warnings=warnings)
    header = f"<!-- {_comment_text(f'{title}: generated by vhc (vhdsl) from {source}')} -->\n"
    return header + text


__all__ = ["INERTIA_FLOOR", "MIN_MASS", "body_inertial", "emit", "to_mjcf", "valid_inertia"]
