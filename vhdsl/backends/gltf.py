"""The glTF 2.0 back end: a skinned skeleton and its motions, as ``.gltf`` (JSON with
the binary buffer embedded as a ``data:`` URI) or ``.glb`` (the binary container).

Mapping (docs/backends.md, "glTF 2.0"):

* joint j -> node j (same index, named like the joint), TRS: ``translation`` = the
  rest offset in the parent's frame, ``rotation`` = the rest rotation (x, y, z, w), so
  the node's local matrix is the IR's [rest_rotation | offset] and glTF's world matrix
  of node j is the IR's world(j) at q = 0. The root joint's node is a scene root;
* a ``skin`` whose ``joints`` are those nodes in skeleton order, ``skeleton`` = the
  root, and ``inverseBindMatrices`` = the inverse of every joint's rest world matrix
  (MAT4 float, column-major, as glTF stores matrices);
* one ``mesh`` (unless ``--bone none``): every segment's bone shape (the seed's
  template bone, or a box) placed at rest in world coordinates, each vertex weighted
  1 to its segment's joint (``JOINTS_0``/``WEIGHTS_0``), drawn by a second scene root
  node that carries the skin and no transform (glTF ignores a skinned node's own
  transform, and the validator asks that it be a root);
* one ``animation`` per motion, named like it. Channels target the joint nodes'
  ``rotation`` (when the motion moves one of the joint's rotation DOFs) and
  ``translation`` (one of its translation DOFs; the root's tx/ty/tz), with the
  joint's *local* transform as values — the same keys the X3D back end writes
  (:func:`~vhdsl.backends.animation.animate`): glTF's LINEAR rotation is a slerp and
  its LINEAR translation a lerp, exactly what VRML's interpolators do, so the same
  check decides which joints are exact. A ``step`` motion is written with ``STEP``
  samplers at the union of each joint's key times (exact: every DOF is piecewise
  constant with its breaks there). Every channel runs from 0 to the duration (a first
  or last key is repeated as a hold, which changes nothing in between) so that a
  looping clip has the motion's period. Quaternions of consecutive keys are put on
  one hemisphere, and an interval that still turns by a half turn or more — or so
  far that a player which interpolates quaternions component-wise (nlerp, as
  Blender does) would stray from the slerp by more than :data:`NLERP_TOLERANCE` ×
  height at the joint's reach — gets the IR's midpoint as a key (still exact).
* ``extras`` keep what glTF has no field for: on each joint node its DOFs (name, kind,
  axis, limits, source), segments (mass, centre of mass, inertia, length, source) and
  sites; on each animation its duration, loop, interpolation, fps and which joints
  are exact; on the scene the skeleton's name, height, mass and profile. Limits that
  are absent are ``null``.

The output is deterministic: the JSON keys are written in a fixed order with fixed
separators, numbers by Python's shortest round-trip ``repr``, floats in the buffer as
little-endian float32.
"""

from __future__ import annotations

import base64
import json
import math
import struct

import numpy as np

from vhdsl.backends import animation
from vhdsl.backends.local import local_transforms
from vhdsl.backends.scene import Locator, Options, bone_rotation, bone_scale, bone_shape
from vhdsl.ir import rotations as rot

ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
_HALF_TURN_DOT = 1e-9  # |q_a · q_b| below this: the keys are (at least) a half turn apart
_MAX_SPLITS = 12
NLERP_TOLERANCE = 1e-5  # × height: what nlerp instead of slerp may move any point


class _Buffer:
    """The one binary buffer: each added array becomes a 4-byte-aligned bufferView and
    an accessor over it; identical animation inputs share one accessor."""

    def __init__(self):
        self.chunks: list[bytes] = []
        self.length = 0
        self.views: list[dict] = []
        self.accessors: list[dict] = []
        self._shared: dict[bytes, int] = {}

    def add(self, array: np.ndarray, kind: str, component: int, *, target: int | None = None, bounds: bool = False, share: bool = False) -> int:
        dtype = {FLOAT: "<f4", UNSIGNED_BYTE: "u1", UNSIGNED_SHORT: "<u2", UNSIGNED_INT: "<u4"}[component]
        data = np.ascontiguousarray(array, dtype=dtype)
        raw = data.tobytes()
        if share and raw in self._shared:
            return self._shared[raw]
        view = {"buffer": 0, "byteOffset": self.length, "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        self.views.append(view)
        self.chunks.append(raw + b"\0" * (-len(raw) % 4))
        self.length += len(raw) + (-len(raw) % 4)
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[kind]
        flat = data.reshape(-1, width)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "count": len(flat), "type": kind}
        if bounds:
            accessor["min"] = [_number(v) for v in flat.min(axis=0)]
            accessor["max"] = [_number(v) for v in flat.max(axis=0)]
        self.accessors.append(accessor)
        index = len(self.accessors) - 1
        if share:
            self._shared[raw] = index
        return index

    def data(self) -> bytes:
        return b"".join(self.chunks)


def _number(value) -> float | int:
    """A JSON number: integral values as ints (shorter, same value), others as the
    shortest repr of the double (for float32 data, the float32 value exactly)."""
    value = float(value)
    return int(value) if value.is_integer() and abs(value) < 2**53 else value


def _numbers(values) -> list:
    return [_number(v) for v in np.ravel(values)]


def _limit(value: float):
    return None if not math.isfinite(value) else _number(value)


def _xyzw(matrices: np.ndarray) -> np.ndarray:
    """(K, 3, 3) -> (K, 4) glTF quaternions (x, y, z, w), consecutive ones on one
    hemisphere (q and −q are the same rotation; glTF slerps the numbers as given)."""
    q = rot.matrix_to_quaternion(np.asarray(matrices).reshape(-1, 3, 3))[:, [1, 2, 3, 0]]
    if len(q) > 1:
        flips = np.einsum("ij,ij->i", q[1:], q[:-1]) < 0.0
        sign = np.cumprod(np.where(flips, -1.0, 1.0))
        q[1:] *= sign[:, None]
    return q


# ---------------------------------------------------------------------------- keys


def _channel_keys(motion, keys: animation.MotionKeys) -> list[dict]:
    """Per animated joint: times, local rotations / translations, interpolation and
    exactness, from :func:`animation.animate` (or, for ``step``, the IR's key times)."""
    skeleton = motion.skeleton
    duration = float(motion.duration)
    out = []
    if motion.interpolation == "step":
        times_of: dict[int, list[np.ndarray]] = {}
        for track in motion.tracks:
            for d in np.asarray(track.dofs).tolist():
                times_of.setdefault(int(skeleton.dof_joint[d]), []).append(np.asarray(track.times, dtype=float))
        joints = sorted(times_of)
        union = {j: np.unique(np.concatenate(times_of[j] + [np.array([0.0, duration])])) for j in joints}
        every = np.unique(np.concatenate(list(union.values()))) if union else np.zeros(0)
        local = local_transforms(skeleton, motion.sample(times=every).values, joints) if joints else {}
        animated = {int(d) for track in motion.tracks for d in np.asarray(track.dofs).tolist()}
        for j in joints:
            t = union[j]
            idx = np.searchsorted(every, t)
            r, p = local[j]
            kinds = {skeleton.dof_kind[d] for d in skeleton.joints[j].dofs if d in animated}
            out.append(
                {
                    "joint": j,
                    "times": t,
                    "rotations": np.ascontiguousarray(r[idx]) if "rotation" in kinds else None,
                    "translations": np.ascontiguousarray(p[idx]) if "translation" in kinds else None,
                    "interpolation": "STEP",
                    "exact": True,
                }
            )
        return out
    height = float(skeleton.height) if np.isfinite(skeleton.height) and skeleton.height > 0 else 1.0
    lever = animation.reach(skeleton)
    for jk in keys.joints:
        t, r, p = jk.times, jk.rotations, jk.translations
        if len(t) and t[0] > 0.0:  # hold the first key from 0 (glTF clamps too)
            t, r, p = np.concatenate([[0.0], t]), _repeat(r, 0, first=True), _repeat(p, 0, first=True)
        if len(t) and t[-1] < duration:
            t, r, p = np.concatenate([t, [duration]]), _repeat(r, -1), _repeat(p, -1)
        if r is not None and len(t) > 1:
            tolerance = NLERP_TOLERANCE * height / max(float(lever[jk.joint]), 1e-12)
            t, r, p = _split_wide(motion, jk.joint, t, r, p, tolerance)
        out.append({"joint": jk.joint, "times": t, "rotations": r, "translations": p, "interpolation": "LINEAR", "exact": jk.exact})
    return out


def _repeat(values, at: int, first: bool = False):
    if values is None:
        return None
    row = values[at : at + 1] if at >= 0 else values[at:]
    return np.concatenate([row, values]) if first else np.concatenate([values, row])


def nlerp_error(half_angles: np.ndarray) -> np.ndarray:
    """The largest rotation (rad) between slerp and normalised lerp (nlerp) of two unit
    quaternions ``half_angles`` (rad, the angle between them as 4-vectors: half the
    rotation between the keys) apart, over the interval. Both turn about the same
    axis; nlerp's angle at u is atan2(u sin a, 1 − u + u cos a) against slerp's u·a."""
    u = np.linspace(0.0, 1.0, 33)[None, :]
    a = np.asarray(half_angles, dtype=float)[:, None]
    beta = np.arctan2(u * np.sin(a), 1.0 - u + u * np.cos(a))
    return 2.0 * np.abs(beta - u * a).max(axis=1)


def _split_wide(motion, joint: int, t, r, p, tolerance: float):
    """Add the IR's pose at the middle of every interval whose keys are a half turn or
    more apart (slerp would be ambiguous or take the other way round), or so far apart
    that a player interpolating the quaternions component-wise (nlerp: Blender's
    F-curves, many game engines) would stray from the slerp by more than
    ``tolerance`` rad. The IR's poses lie on the slerp of an exact joint, so it stays
    exact; the file only gains keys."""
    for _ in range(_MAX_SPLITS):
        q = rot.matrix_to_quaternion(r)
        dots = np.abs(np.einsum("ij,ij->i", q[1:], q[:-1]))
        wide = (dots < _HALF_TURN_DOT) | (nlerp_error(np.arccos(np.clip(dots, 0.0, 1.0))) > tolerance)
        if not wide.any():
            break
        mids = 0.5 * (t[:-1][wide] + t[1:][wide])
        mr, mp = local_transforms(motion.skeleton, motion.sample(times=mids).values, [joint])[joint]
        order = np.argsort(np.concatenate([t, mids]), kind="stable")
        t = np.concatenate([t, mids])[order]
        r = np.concatenate([r, mr])[order]
        p = None if p is None else np.concatenate([p, mp])[order]
    return t, r, p


def _float32_increasing(times: np.ndarray) -> np.ndarray:
    """Indices of the keys to keep so that the float32 times strictly increase (two keys
    closer than float32 can tell apart would make an invalid input accessor)."""
    t32 = times.astype(np.float32)
    keep = np.ones(len(t32), dtype=bool)
    keep[1:] = t32[1:] > t32[:-1]
    return np.flatnonzero(keep)


# ---------------------------------------------------------------------------- document


def build(skeleton, motion_irs, *, source: str, title: str, sources=None, options: Options = Options()) -> tuple[dict, bytes]:
    """(the glTF JSON document without its buffer URI, the binary buffer)."""
    where = Locator(sources)
    buffer = _Buffer()
    rest = skeleton.rest_pose()
    Q, c = rest.rotations[0], rest.positions[0]
    children: dict[int, list[int]] = {}
    for j in skeleton.joints:
        children.setdefault(j.parent, []).append(j.index)

    nodes = []
    for j in skeleton.joints:
        node: dict = {"name": j.name}
        if children.get(j.index):
            node["children"] = children[j.index]
        if not np.array_equal(j.rest_rotation, np.eye(3)):
            node["rotation"] = _numbers(_xyzw(j.rest_rotation)[0])
        if np.any(j.offset != 0.0):
            node["translation"] = _numbers(j.offset)
        node["extras"] = _joint_extras(skeleton, j, where)
        nodes.append(node)
    roots = children.get(-1, [])

    meshes, skins = [], []
    shape = bone_shape(options.bone)
    segments = [s for s in skeleton.segments if s.length > 0] if shape is not None else []
    if segments:
        points, faces = shape
        triangles = np.array([tri for f in faces for tri in ((f[0], f[k], f[k + 1]) for k in range(1, len(f) - 1))], dtype=np.int64)
        positions, joints, indices = [], [], []
        for s in segments:
            local = (points * bone_scale(s.length, options.bone)) @ bone_rotation(s.direction).T
            positions.append(local @ Q[s.joint].T + c[s.joint])
            joints.append(np.full(len(points), s.joint))
            indices.append(triangles + len(points) * len(indices))
        positions = np.concatenate(positions)
        vertex_joints = np.zeros((len(positions), 4), dtype=np.int64)
        vertex_joints[:, 0] = np.concatenate(joints)
        weights = np.zeros((len(positions), 4))
        weights[:, 0] = 1.0
        indices = np.concatenate(indices).ravel()
        joint_type = UNSIGNED_BYTE if len(skeleton.joints) <= 256 else UNSIGNED_SHORT
        index_type = UNSIGNED_SHORT if len(positions) <= 65535 else UNSIGNED_INT
        attributes = {
            "POSITION": buffer.add(positions, "VEC3", FLOAT, target=ARRAY_BUFFER, bounds=True),
            "JOINTS_0": buffer.add(vertex_joints, "VEC4", joint_type, target=ARRAY_BUFFER),
            "WEIGHTS_0": buffer.add(weights, "VEC4", FLOAT, target=ARRAY_BUFFER),
        }
        index_accessor = buffer.add(indices, "SCALAR", index_type, target=ELEMENT_ARRAY_BUFFER)
        bind = np.zeros((len(skeleton.joints), 4, 4))
        bind[:, :3, :3] = np.swapaxes(Q, 1, 2)
        bind[:, :3, 3] = -np.einsum("jki,jk->ji", Q, c)
        bind[:, 3, 3] = 1.0
        ibm = buffer.add(np.swapaxes(bind, 1, 2).reshape(-1), "MAT4", FLOAT)  # column-major
        meshes.append(
            {
                "name": f"{skeleton.name}-bones",
                "primitives": [{"attributes": attributes, "indices": index_accessor, "mode": 4}],
                "extras": {"bone": options.bone, "segments": [s.name for s in segments]},
            }
        )
        skins.append({"name": skeleton.name, "inverseBindMatrices": ibm, "joints": list(range(len(skeleton.joints))), "skeleton": roots[0]})
        nodes.append({"name": f"{skeleton.name}-mesh", "mesh": 0, "skin": 0})
        roots = roots + [len(nodes) - 1]

    animations = [_animation(m, k, buffer, where) for m, k in zip(motion_irs, (animation.animate(m, options.fps) for m in motion_irs))]

    height = float(skeleton.height)
    document: dict = {
        "asset": {"version": "2.0", "generator": "vhc (vhdsl)", "extras": {"title": title, "source": source}},
        "scene": 0,
        "scenes": [
            {
                "name": skeleton.name,
                "nodes": roots,
                "extras": {
                    "skeleton": skeleton.name,
                    "source": where.where(skeleton.span),
                    "height": _number(height) if math.isfinite(height) else None,
                    "mass": _number(skeleton.total_mass),
                    "profile": skeleton.profile,
                    "units": {"length": "m", "angle": "rad", "mass": "kg", "time": "s"},
                },
            }
        ],
        "nodes": nodes,
    }
    if meshes:
        document["meshes"] = meshes
        document["skins"] = skins
    if animations:
        document["animations"] = animations
    if buffer.accessors:
        document["accessors"] = buffer.accessors
        document["bufferViews"] = buffer.views
        document["buffers"] = [{"byteLength": buffer.length}]
    return document, buffer.data()


def _joint_extras(skeleton, joint, where: Locator) -> dict:
    dofs = []
    for d in joint.dofs:
        dof = skeleton.dofs[d]
        dofs.append(
            {
                "name": dof.name,
                "kind": dof.kind,
                "axis": _numbers(dof.axis),
                "limits": [_limit(dof.limits[0]), _limit(dof.limits[1])],
                "source": where.where(dof.span),
            }
        )
    segments = []
    for s in skeleton.segments:
        if s.joint != joint.index:
            continue
        segments.append(
            {
                "name": s.name,
                "length": _number(s.length),
                "direction": _numbers(s.direction),
                "mass": _number(s.mass),
                "centerOfMass": _numbers(s.com),
                "inertia": _numbers(s.inertia),
                "source": where.where(s.span),
            }
        )
    sites = [{"name": p.name, "segment": p.segment, "offset": _numbers(p.offset), "source": where.where(p.span)} for p in skeleton.sites if p.joint == joint.index]
    out = {"source": where.where(joint.span), "placement": joint.placement, "dofs": dofs}
    if joint.mirror_of:
        out["mirrorOf"] = joint.mirror_of
    if segments:
        out["segments"] = segments
    if sites:
        out["sites"] = sites
    return out


def _animation(motion, keys, buffer: _Buffer, where: Locator) -> dict:
    samplers, channels = [], []
    exact, sampled = [], []
    for ch in _channel_keys(motion, keys):
        keep = _float32_increasing(ch["times"])
        times = ch["times"][keep]
        name = motion.skeleton.joints[ch["joint"]].name
        (exact if ch["exact"] else sampled).append(name)
        source = buffer.add(times, "SCALAR", FLOAT, bounds=True, share=True)
        for path, values in (("translation", ch["translations"]), ("rotation", ch["rotations"])):
            if values is None:
                continue
            data = _xyzw(values[keep]) if path == "rotation" else values[keep]
            output = buffer.add(data, "VEC4" if path == "rotation" else "VEC3", FLOAT)
            samplers.append({"input": source, "interpolation": ch["interpolation"], "output": output})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": ch["joint"], "path": path}})
    return {
        "name": motion.name,
        "channels": channels,
        "samplers": samplers,
        "extras": {
            "duration": _number(motion.duration),
            "loop": bool(motion.loop),
            "interpolation": motion.interpolation,
            "fps": _number(keys.fps),
            "source": where.where(motion.span),
            "exactJoints": exact,
            "sampledJoints": sampled,
        },
    }


def _json(document: dict) -> bytes:
    return json.dumps(document, ensure_ascii=True, separators=(",", ":"), allow_nan=False).encode("ascii")


def emit(skeleton, motion_irs, **kw) -> bytes:
    """``.gltf`` bytes: the JSON document, the buffer embedded as a base64 data URI."""
    document, data = build(skeleton, motion_irs, **kw)
    if data:
        document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii")
    return _json(document) + b"\n"


def emit_binary(skeleton, motion_irs, **kw) -> bytes:
    """``.glb`` bytes: header, the JSON chunk (space-padded), the BIN chunk (zero-padded)."""
    document, data = build(skeleton, motion_irs, **kw)
    text = _json(document)
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if data:
        chunks += struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


__all__ = ["build", "emit", "emit_binary"]
