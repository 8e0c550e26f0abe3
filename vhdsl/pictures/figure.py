"""What `vhc render` draws, as numbers: the figure's bones as triangles projected for
a view and sorted far to near (the painter's algorithm), the floor, the centre of
mass — for many frames in one vectorised pass.

**Bones.** Each segment is the seed's template bone (:mod:`vhdsl.backends.scene`:
9 points, 14 triangles, apex at the joint, along +x, 26.4 units long) scaled by
length / 26.4 and turned onto the segment's direction, exactly as the VRML and X3D
back ends place it. A joint whose parent carries no segment gets a bone from the
parent to it, so that a skeleton without segment data is still drawn.

**Views** are orthographic. A view is three orthonormal world vectors: screen
``right``, screen ``up`` and ``toward`` the viewer (world y is up; the figure faces
+z). ``front`` looks from +z, ``side`` from +x (the figure's left), ``top`` from +y,
``three-quarter`` from the front-left and a little above.

**Depth sorting.** mplot3d sorts whole collections, not triangles across limbs, so
near limbs can be hidden behind far ones. Here every triangle of every bone gets the
depth of its centroid along ``toward``, and the triangles of one frame are drawn in
increasing depth: each one covers those behind it. (Centroid order is exact for
triangles that do not interpenetrate, which bones of one figure rarely do.)

Invariants of a :class:`Frames`: ``polygons`` (N, T, 3, 2) screen coordinates in
metres, already in drawing order per frame; ``depth`` (N, T) non-decreasing along
each row; ``shade`` (N, T) in [0, 1]; ``bone`` (N, T) index into ``bone_names``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vhdsl.backends.scene import TEMPLATE_FACES, TEMPLATE_LENGTH, TEMPLATE_POINTS, bone_rotation


def _view(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """(3, 3) rows right, up, toward: the front view turned by ``yaw`` about +y (to the
    viewer's right), then tilted down by ``pitch``."""
    yaw, pitch = math.radians(yaw_deg), math.radians(pitch_deg)
    toward = np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
    right = np.array([math.cos(yaw), 0.0, -math.sin(yaw)])
    up = np.cross(toward, right)
    return np.array([right, up, toward])


VIEWS = {
    "front": _view(0.0, 0.0),
    "side": _view(90.0, 0.0),
    "top": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),
    "three-quarter": _view(35.0, 15.0),
}
LIGHT = np.array([0.35, 0.6, 0.72]) / np.linalg.norm([0.35, 0.6, 0.72])
_FACES = np.array(TEMPLATE_FACES, dtype=np.int64)


@dataclass(frozen=True)
class Bones:
    """The drawn bones of a skeleton: ``joint`` (B,) the joint each moves with;
    ``points`` (B, 9, 3) the template's points in that joint's frame; ``names`` the
    segment's name (or "parent-child" for a bone between joints)."""

    joint: np.ndarray
    points: np.ndarray
    names: list[str]


def bones_of(skeleton) -> Bones:
    joints, points, names = [], [], []

    def add(joint: int, vector: np.ndarray, name: str) -> None:
        length = float(np.linalg.norm(vector))
        if length < 1e-9:
            return
        turn = bone_rotation(vector / length)
        joints.append(joint)
        points.append((TEMPLATE_POINTS * (length / TEMPLATE_LENGTH)) @ turn.T)
        names.append(name)

    with_segment = set()
    for segment in skeleton.segments:
        add(segment.joint, segment.end, segment.name)
        with_segment.add(segment.joint)
    for joint in skeleton.joints:
        if joint.parent >= 0 and joint.parent not in with_segment:
            add(joint.parent, joint.offset, f"{skeleton.joint_names[joint.parent]}-{joint.name}")
    return Bones(np.array(joints, dtype=np.int64), np.array(points).reshape(-1, 9, 3), names)


@dataclass(frozen=True)
class Frames:
    """N frames of one view (see the module docstring for the invariants); ``bad``
    (N, B) whether a bone's joint has a DOF outside its limits; ``com`` (N, 2) and
    ``com_floor`` (N, 2) the centre of mass and its foot point on the floor (NaN when
    nothing has mass); ``floor`` (4, 2) the floor's outline; ``bounds`` (xmin, xmax,
    ymin, ymax) over every frame, for one scale across a filmstrip."""

    polygons: np.ndarray
    depth: np.ndarray
    shade: np.ndarray
    bone: np.ndarray
    bone_names: list[str]
    bad: np.ndarray
    com: np.ndarray
    com_floor: np.ndarray
    floor: np.ndarray
    bounds: tuple[float, float, float, float]


def project(points: np.ndarray, view: str) -> np.ndarray:
    """(..., 3) world points -> (..., 3) screen x, screen y, depth (larger is nearer)."""
    return points @ VIEWS[view].T


def outside_limits(skeleton, q: np.ndarray) -> np.ndarray:
    """(N, J) bool: joint j has a DOF outside its limits in frame n."""
    limits = skeleton.dof_limits
    out = (q < limits[:, 0] - 1e-9) | (q > limits[:, 1] + 1e-9)
    per_joint = np.zeros((len(q), len(skeleton.joints)), dtype=bool)
    for d, j in enumerate(skeleton.dof_joint.tolist()):  # a loop over DOFs, not frames
        per_joint[:, j] |= out[:, d]
    return per_joint


def frames(skeleton, q: np.ndarray, view: str = "front") -> Frames:
    """Everything to draw for poses ``q`` (N, D) seen from ``view``."""
    if view not in VIEWS:
        raise ValueError(f"view must be one of {', '.join(VIEWS)}, not {view!r}")
    q = np.atleast_2d(np.asarray(q, dtype=float))
    result = skeleton.forward(q)
    bones = bones_of(skeleton)
    n, b = len(q), len(bones.joint)
    rotations = result.rotations[:, bones.joint]  # (N, B, 3, 3)
    origins = result.positions[:, bones.joint]  # (N, B, 3)
    world = np.einsum("nbij,bpj->nbpi", rotations, bones.points) + origins[:, :, None, :]  # (N, B, 9, 3)
    triangles = world[:, :, _FACES]  # (N, B, 14, 3, 3)
    normals = np.cross(triangles[..., 1, :] - triangles[..., 0, :], triangles[..., 2, :] - triangles[..., 0, :])
    length = np.linalg.norm(normals, axis=-1)
    shade = np.abs(normals @ LIGHT) / np.where(length > 0, length, 1.0)
    screen = project(triangles, view)  # (N, B, 14, 3, 3)
    faces = len(_FACES)
    depth = screen[..., 2].mean(axis=-1).reshape(n, b * faces)
    order = np.argsort(depth, axis=1, kind="stable")  # far (small) first
    flat = screen[..., :2].reshape(n, b * faces, 3, 2)
    take = np.arange(n)[:, None]
    bone = np.repeat(np.arange(b), faces)[order]
    bad = outside_limits(skeleton, q)[:, bones.joint]

    low, _ = skeleton.rest_vertical_extent()
    everything = result.positions.reshape(-1, 3)
    pad = 0.25 * max(skeleton.height, 1e-3)
    x0, x1 = everything[:, 0].min() - pad, everything[:, 0].max() + pad
    z0, z1 = everything[:, 2].min() - pad, everything[:, 2].max() + pad
    floor = project(np.array([[x0, low, z0], [x1, low, z0], [x1, low, z1], [x0, low, z1]]), view)[:, :2]
    com = result.com
    com_floor = com.copy()
    com_floor[:, 1] = low
    points = [flat.reshape(-1, 2), floor]
    if np.isfinite(com).all():
        points.append(project(com, view)[:, :2])
    allxy = np.concatenate(points)
    bounds = (float(allxy[:, 0].min()), float(allxy[:, 0].max()), float(allxy[:, 1].min()), float(allxy[:, 1].max()))
    return Frames(
        flat[take, order],
        depth[take, order],
        0.45 + 0.55 * shade.reshape(n, b * faces)[take, order],
        bone,
        bones.names,
        bad,
        project(com, view)[:, :2],
        project(com_floor, view)[:, :2],
        floor,
        bounds,
    )
