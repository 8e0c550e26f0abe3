"""Per-joint local transforms per frame, straight from the IR's public arrays.

The IR's forward kinematics computes every joint's world transform and derives local
ones from pairs of world matrices (``ForwardResult.local_rotations``), which costs a
full FK pass over all joints and a (J, 3, 3, N) product. A backend only needs the local
transform of the joints a motion animates, and each of those depends on nothing but
the joint's own DOFs (the seed's Eq. 1, as :mod:`vhdsl.ir.skeleton` states it):

    local(j) = [rest_rotations[j] | offsets[j]] · Π_k X_k(q_k)

with X_k = Rot(dof_axis[k], q_k) for a rotation and Trans(dof_axis[k] · q_k) for a
translation, in written order. :func:`local_transforms` evaluates exactly that,
vectorised over frames (the loop is over a joint's DOFs, never over frames). A test
checks it against ``ForwardResult.local_rotations`` / ``local_positions``.
"""

from __future__ import annotations

import numpy as np

from vhdsl.ir.rotations import axis_angle_matrix, half_angle_sincos, matrix_to_quaternion


def local_transforms(skeleton, q: np.ndarray, joints) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{joint: (rotations (N, 3, 3), translations (N, 3))} relative to the parent, for
    poses ``q`` (N, D), for each of ``joints``."""
    n, per_joint = _joint_dofs(skeleton, q, joints)
    out = {}
    for j, r, t, dofs in per_joint:  # r None: still the identity
        for kind, axis, angle in dofs:
            if kind == "rotation":
                k = _coordinate_axis(axis)
                if k is not None:
                    # About ±x, ±y or ±z (every BVH channel, every stdlib DOF): R·Rot
                    # mixes two columns of R, a third of a general product's work.
                    if r is None or r.ndim == 2:
                        r = np.array(np.broadcast_to(np.eye(3) if r is None else r, (n, 3, 3)))
                    _turn_columns(r, k, angle * np.sign(axis[k]))
                    continue
                turn = axis_angle_matrix(axis, angle)
                r = turn if r is None else (np.matmul(r, turn) if r.ndim == 2 else _compose(r, turn))
            else:
                direction = axis if r is None else r @ axis  # (3,) or (N, 3)
                t = t + direction * angle[:, None]
        if r is None:
            r = np.eye(3)
        out[j] = (np.broadcast_to(r, (n, 3, 3)), np.broadcast_to(t, (n, 3)))
    return out


def _joint_dofs(skeleton, q: np.ndarray, joints):
    """What both functions start from: (N, one entry per joint of ``joints``), an entry
    being (joint index, rest rotation (3, 3) or None for the identity, offset (3,),
    [(kind, axis (3,), values (N,))] for the joint's DOFs in written order, leaving out
    a DOF at 0 in every frame (the identity)). ``q`` is (N, D) or one pose (D,)."""
    q = np.asarray(q, dtype=float)
    if q.ndim == 1:
        q = q[None, :]
    entries = []
    for j in joints:
        rest = np.asarray(skeleton.rest_rotations[j], dtype=float)
        dofs = [(skeleton.dof_kind[d], np.asarray(skeleton.dof_axis[d], dtype=float), q[:, d]) for d in skeleton.joints[j].dofs if q[:, d].any()]
        entries.append((j, None if np.array_equal(rest, np.eye(3)) else rest, np.asarray(skeleton.offsets[j], dtype=float), dofs))
    return q.shape[0], entries


def _coordinate_axis(axis: np.ndarray) -> int | None:
    """k when ``axis`` is ±e_k exactly, else None."""
    nonzero = np.flatnonzero(axis)
    if len(nonzero) == 1 and abs(axis[nonzero[0]]) == 1.0:
        return int(nonzero[0])
    return None


def _turn_columns(r: np.ndarray, k: int, angle: np.ndarray) -> None:
    """r ← r · Rot(e_k, angle) in place, for a stack r (N, 3, 3): with (a, b) the two
    axes after k in cyclic order, Rot(e_k, θ) sends e_a to cos θ e_a + sin θ e_b, so the
    new columns are a' = c·a + s·b and b' = c·b − s·a."""
    a, b = (k + 1) % 3, (k + 2) % 3
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    col_a, col_b = r[:, :, a].copy(), r[:, :, b]
    r[:, :, a] = c * col_a + s * col_b
    r[:, :, b] = c * col_b - s * col_a


def _compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for stacks of 3 × 3 matrices, written out (numpy's batched matmul is
    slow for tiny matrices)."""
    out = np.empty_like(a)
    for i in range(3):
        for k in range(3):
            out[:, i, k] = a[:, i, 0] * b[:, 0, k] + a[:, i, 1] * b[:, 1, k] + a[:, i, 2] * b[:, 2, k]
    return out


def local_quaternions(skeleton, q: np.ndarray, joints) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{joint: (rotations as unit quaternions (N, 4) (w, x, y, z), translations (N, 3))}
    relative to the parent, for poses ``q`` (N, D): :func:`local_transforms` without
    a 3 × 3 matrix per frame.

    The same product in written order, on quaternions: the rest rotation's quaternion
    times (cos q/2, sin q/2 · axis) per rotation DOF — about a coordinate axis that
    product touches four numbers per frame (a dozen multiply-adds, against the 18 of a
    column turn plus a matrix-to-quaternion conversion at the end); a translation
    after a rotation moves along the axis turned by the rotation so far. The sign of a
    quaternion is whatever the product gives (q and −q are one rotation). A back end
    that wants axis–angle text or a slerp check needs nothing else; a test holds it to
    :func:`local_transforms`.
    """
    n, per_joint = _joint_dofs(skeleton, q, joints)
    out = {}
    for j, rest, t, dofs in per_joint:
        start = np.array([1.0, 0.0, 0.0, 0.0]) if rest is None else matrix_to_quaternion(rest)
        w = x = y = z = None  # None: still the rest rotation (constants)
        for kind, axis, angle in dofs:
            if kind == "rotation":
                if w is None:
                    w, x, y, z = (np.full(n, c) for c in start)
                s, c = half_angle_sincos(0.5 * angle)
                k = _coordinate_axis(axis)
                if k is not None:
                    # (w, v) ⊗ (c, s·e_k): w' = c·w − s·v_k, v' = c·v + s·w·e_k + s·(v × e_k)
                    s = s * np.sign(axis[k])
                    if k == 0:
                        w, x, y, z = c * w - s * x, c * x + s * w, c * y + s * z, c * z - s * y
                    elif k == 1:
                        w, x, y, z = c * w - s * y, c * x - s * z, c * y + s * w, c * z + s * x
                    else:
                        w, x, y, z = c * w - s * z, c * x + s * y, c * y - s * x, c * z + s * w
                else:
                    bx, by, bz = s * axis[0], s * axis[1], s * axis[2]
                    w, x, y, z = (
                        w * c - x * bx - y * by - z * bz,
                        w * bx + x * c + y * bz - z * by,
                        w * by - x * bz + y * c + z * bx,
                        w * bz + x * by - y * bx + z * c,
                    )
            else:
                if w is None:
                    direction = axis if start[0] == 1.0 else _turn(start[0], start[1], start[2], start[3], axis)
                else:
                    direction = _turn(w, x, y, z, axis)
                t = t + np.asarray(direction) * angle[:, None]
        quats = np.empty((n, 4))
        if w is None:
            quats[:] = start
        else:
            quats[:, 0], quats[:, 1], quats[:, 2], quats[:, 3] = w, x, y, z
        out[j] = (quats, np.broadcast_to(t, (n, 3)))
    return out


def _turn(w, x, y, z, v: np.ndarray) -> np.ndarray:
    """The vector ``v`` (3,) turned by the unit quaternion(s) (w, x, y, z): (3,) or
    (N, 3). v' = v + 2w (u × v) + 2 u × (u × v), u = (x, y, z)."""
    u = np.stack(np.broadcast_arrays(x, y, z), axis=-1)
    uv = np.cross(u, v)
    return v + 2.0 * (np.asarray(w)[..., None] * uv + np.cross(u, uv))


__all__ = ["local_quaternions", "local_transforms"]
