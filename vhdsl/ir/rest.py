"""The rest pose (q = 0) of a skeleton without a kinematics plan.

Every back end asks for the rest pose (joint centres, rest frames, the height, the
views), and most files a compile writes have no motion, so the rest pose is often the
only forward kinematics a compile needs. :class:`~vhdsl.ir.kinematics.KinematicPlan`
costs about 60 µs of set-up per joint (numpy calls on 3-vectors) and its one-frame
pass a dozen numpy calls per joint: 7.5 s of CPU for 100,000 joints. Here the joints
at one depth whose operations are the same go through them together, as (n, 3)
arrays (:func:`rest_frames`): 10,000 siblings in 0.05 s.

**Exactness.** :func:`rest_pose` returns the very doubles ``KinematicPlan.forward`` of
zeros returns, signed zeros included: it performs the kernel's operations for q = 0
(sin 0 = 0, cos 0 = 1) in the kernel's order, elementwise (IEEE double arithmetic,
no fused operations, so a joint's doubles do not depend on its group): the offset terms summed in axis
order and then the parent's position added; a rest rotation's columns as
Σ_l R0[l, m] · (parent column l), skipping zero coefficients after the first; the
root's constant rows (``_combine_rows``: a zero coefficient costs nothing, a unit one a
copy or a negation); a rotation about ±e_k mixing the two columns it turns (the sine
products taken before the cosine ones overwrite them); a translation adding R e_k · 0.
A skeleton with a DOF about an axis that is not ±x, ±y or ±z (the language does not
make one; IR built by hand may) returns None: its caller then uses the plan. A test
holds the result to the plan's, bit for bit, on every fixture and random skeletons.
"""

from __future__ import annotations

import numpy as np

# Rotating about axis k mixes columns i = k+1 and j = k+2 (mod 3): (k, its two columns
# in storage order, i, j, where sin·(the other column) sits for i and for j).
_TURNS = {0: ((1, 2), 1, 2, 1, 0), 1: ((0, 2), 2, 0, 0, 1), 2: ((0, 1), 0, 1, 1, 0)}
_EYE_COLUMNS = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _coordinate_axis(axis) -> tuple[int, float] | None:
    """(k, sign) when ``axis`` is ±e_k to 1e-15 (the kernel's test), else None."""
    nonzero = [i for i in range(3) if abs(axis[i]) > 1e-15]
    if len(nonzero) == 1 and abs(abs(axis[nonzero[0]]) - 1.0) < 1e-15:
        k = nonzero[0]
        return k, (1.0 if axis[k] > 0 else -1.0)
    return None


def _add_scaled(row: float, k: float, x: float) -> float:
    """``row + k·x`` as the kernel's ``_add_scaled`` computes it."""
    if k == 1.0:
        return row + x
    if k == -1.0:
        return row - x
    if k != 0.0:
        return row + x * k
    return row


def _combine(a, x: float, b, y: float) -> list[float]:
    """``a[m]·x + b[m]·y`` per row as the kernel's ``_combine_rows`` computes it."""
    out = []
    for am, bm in zip(a, b):
        if am == 0.0 and bm == 0.0:
            out.append(0.0)
            continue
        u, v = x, y
        if am == 0.0:
            am, bm, u, v = bm, 0.0, y, 0.0
        row = u if am == 1.0 else (-u if am == -1.0 else u * am)
        out.append(_add_scaled(row, bm, v))
    return out


def _root(rest, offset, dofs) -> tuple[list[float], list[list[float]]]:
    """(position, columns) of a root: its rest transform, then its DOFs at 0, the
    first ones on the kernel's constant rows."""
    identity = rest == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]  # == as np.array_equal: -0.0 is 0
    R = [list(col) for col in _EYE_COLUMNS] if identity else [[rest[0][m], rest[1][m], rest[2][m]] for m in range(3)]
    constant = [list(col) for col in R]
    p = [0.0, 0.0, 0.0]
    for m, o in enumerate(offset):
        if o != 0.0:
            p[m] = o
    dofs = list(dofs)
    while dofs:
        kind, k, sign = dofs.pop(0)
        if kind != "rotation":  # p += R0 e_k · (±0)
            scaled = [sign * a for a in constant[k]]
            p = [_add_scaled(p[m], scaled[m], 0.0) for m in range(3)]
            continue
        _, first, second, _, _ = _TURNS[k]
        R[first] = _combine(constant[first], 1.0, [sign * a for a in constant[second]], 0.0)
        R[second] = _combine(constant[second], 1.0, [-sign * a for a in constant[first]], 0.0)
        break
    P = np.array([p], dtype=float)
    C = np.array([R], dtype=float)
    _dofs(P, C, C, dofs)
    return P[0], C[0]


def _dofs(p: np.ndarray, R: np.ndarray | None, source: np.ndarray, dofs) -> np.ndarray:
    """Apply ``dofs`` at q = 0 to joints in a group: ``p`` (n, 3) in place, ``R``
    (n, 3 columns, 3 rows) the joints' own columns or None while they read
    ``source`` (the parents'); returns the joints' columns."""
    for kind, k, sign in dofs:
        if kind == "rotation":
            pair, first, second, other_first, other_second = _TURNS[k]
            sin_pair = source[:, pair, :] * 0.0  # sin 0
            if source is not R:
                R = np.empty_like(source)
                R[:, k, :] = source[:, k, :]
            R[:, pair, :] = source[:, pair, :] * 1.0  # cos 0
            source = R
            gain, lose = (np.add, np.subtract) if sign > 0 else (np.subtract, np.add)
            R[:, first, :] = gain(R[:, first, :], sin_pair[:, other_first, :])
            R[:, second, :] = lose(R[:, second, :], sin_pair[:, other_second, :])
        else:
            if source is not R:
                R = source.copy()
                source = R
            step = R[:, k, :] * 0.0
            if sign < 0:
                step = -step
            p += step
    return source if R is None else R


def rest_frames(skeleton) -> tuple[np.ndarray, np.ndarray] | None:
    """(positions (J, 3), rotations (J, 3 columns, 3 rows)) of the rest pose, or None
    when a DOF's axis is not a coordinate axis (see the module docstring).

    The roots one at a time; every other joint in a group of joints at the same depth
    whose operations are the same (which offset components and rest-rotation entries
    are non-zero, which DOFs), each operation once per group on (n, 3) arrays:
    elementwise, so each joint's doubles are those of its own scalar operations."""
    axes = []
    for axis in skeleton.dof_axis.tolist():
        coord = _coordinate_axis(axis)
        if coord is None:
            return None
        axes.append(coord)
    J = len(skeleton.joints)
    offsets = np.asarray(skeleton.offsets, dtype=float).reshape(J, 3)
    rests = np.asarray(skeleton.rest_rotations, dtype=float).reshape(J, 3, 3)
    parents = skeleton.parents.tolist()
    kinds = skeleton.dof_kind
    P = np.empty((J, 3))
    C = np.empty((J, 3, 3))  # (joint, column, row)
    identity = np.all(rests == np.eye(3), axis=(1, 2)).tolist()
    offset_bits = ((offsets != 0.0) @ np.array([1, 2, 4])).tolist()
    rest_bits = ((rests[:, 1:, :] != 0.0).reshape(J, 6) @ (1 << np.arange(6))).tolist()
    depth = [0] * J
    groups: dict[tuple, list[int]] = {}
    for j, joint in enumerate(skeleton.joints):
        dofs = tuple((kinds[d], *axes[d]) for d in joint.dofs)
        parent = parents[j]
        if parent < 0:
            P[j], C[j] = _root(rests[j].tolist(), offsets[j].tolist(), dofs)
            continue
        depth[j] = depth[parent] + 1
        key = (depth[j], offset_bits[j], identity[j] or rest_bits[j] + 64, dofs)
        groups.setdefault(key, []).append(j)
    for (_, bits, rest_key, dofs), members in sorted(groups.items(), key=lambda item: item[0][0]):
        idx = np.array(members, dtype=np.int64)
        par = np.array([parents[j] for j in members], dtype=np.int64)
        Rp, pp = C[par], P[par]
        o = offsets[idx]
        terms = [m for m in range(3) if bits >> m & 1]
        if terms:
            p = Rp[:, terms[0], :] * o[:, terms[0], None]  # p = R_parent · o, axis by axis
            for m in terms[1:]:
                p = p + Rp[:, m, :] * o[:, m, None]
            p = p + pp
        else:
            p = pp.copy()
        R = None
        if rest_key is not True:
            rest = rests[idx]
            R = np.empty_like(Rp)
            for m in range(3):  # column m = Σ_l R0[l, m] · (parent column l), zero terms after the first skipped
                col = Rp[:, 0, :] * rest[:, 0, m, None]
                for l in (1, 2):
                    if (rest_key - 64) >> (3 * (l - 1) + m) & 1:
                        col = col + Rp[:, l, :] * rest[:, l, m, None]
                R[:, m, :] = col
        C[idx] = _dofs(p, R, Rp if R is None else R, dofs)
        P[idx] = p
    return P, C


def rest_pose(skeleton):
    """The rest pose as a one-frame :class:`~vhdsl.ir.kinematics.ForwardResult` with
    the plan's own doubles, or None (see :func:`rest_frames`)."""
    frames = rest_frames(skeleton)
    if frames is None:
        return None
    from vhdsl.ir.kinematics import ForwardResult

    positions, columns = frames
    # ForwardResult reads the kernel's storage: (J, 3, N) and (J, column, row, N).
    return ForwardResult(skeleton, positions[:, :, None], columns[:, :, :, None])


__all__ = ["rest_frames", "rest_pose"]
