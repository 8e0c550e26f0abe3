"""Rotation conventions H-Anim content uses: SFRotation axis–angle values and the
Z-X-Y Euler angles of HAnimMotion / BVH channels (``Zrotation Xrotation Yrotation``:
R = Rz · Rx · Ry). numpy only; the X3D back end writes with them and the H-Anim
importer reads with them, so both sides use one convention."""

from __future__ import annotations

import numpy as np


def axis_angle_matrices(values: np.ndarray) -> np.ndarray:
    """(N, 4) SFRotation values (x y z angle; the axis need not be unit) -> (N, 3, 3).
    A zero axis is the identity."""
    v = np.asarray(values, dtype=float).reshape(-1, 4)
    axis = v[:, :3]
    norm = np.linalg.norm(axis, axis=1)
    safe = norm > 0
    k = np.where(safe[:, None], axis / np.where(safe, norm, 1.0)[:, None], 0.0)
    angle = np.where(safe, v[:, 3], 0.0)
    s, c = np.sin(angle), np.cos(angle)
    x, y, z = k.T
    C = 1.0 - c
    return np.stack(
        [
            np.stack([c + x * x * C, x * y * C - z * s, x * z * C + y * s], -1),
            np.stack([y * x * C + z * s, c + y * y * C, y * z * C - x * s], -1),
            np.stack([z * x * C - y * s, z * y * C + x * s, c + z * z * C], -1),
        ],
        1,
    )


def euler(matrices: np.ndarray, order: tuple[int, int, int]) -> np.ndarray:
    """(N, 3, 3) rotations -> (N, 3) Tait-Bryan angles (a, b, c) in radians with
    R = R_i(a) · R_j(b) · R_k(c) for ``order`` (i, j, k), a permutation of the axes
    0 = x, 1 = y, 2 = z; b in [−π/2, π/2]. At b = ±π/2 (gimbal lock) c is 0 and a takes
    the whole turn, so the composed rotation is still exact."""
    m = np.asarray(matrices, dtype=float).reshape(-1, 3, 3)
    i, j, k = order
    sign = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    cb = np.hypot(m[:, i, i], m[:, i, j])
    b = np.arctan2(sign * m[:, i, k], cb)
    free = cb > 1e-9
    a = np.where(free, np.arctan2(-sign * m[:, j, k], m[:, k, k]), np.arctan2(sign * m[:, k, j], m[:, j, j]))
    c = np.where(free, np.arctan2(-sign * m[:, i, j], m[:, i, i]), 0.0)
    return np.stack([a, b, c], axis=1)


def about_axes(matrices: np.ndarray, axes: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3, 3) rotations written as R = R_i(a) [· R_j(b)] about one or two coordinate
    axes ``axes``: ((N, len(axes)) angles, (N,) residual), the residual being the largest
    entry of R minus the rotation those angles make (0 when R is such a rotation). Unlike
    a three-angle decomposition with a zero third angle, this stays well conditioned
    when the second axis is near a quarter turn."""
    m = np.asarray(matrices, dtype=float).reshape(-1, 3, 3)
    i = axes[0]
    if len(axes) == 1:
        p, r = (i + 1) % 3, (i + 2) % 3
        a = np.arctan2(m[:, r, p], m[:, p, p])
        angles = a[:, None]
    else:
        j = axes[1]
        k = 3 - i - j
        sign = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
        v = m[:, :, j]  # R e_j = R_i(a) e_j
        a = np.arctan2(sign * v[:, k], v[:, j])
        first = _about(i, a)
        rest = np.einsum("nji,njk->nik", first, m)  # R_i(a)^T R = R_j(b)
        p, r = (j + 1) % 3, (j + 2) % 3
        b = np.arctan2(rest[:, r, p], rest[:, p, p])
        angles = np.stack([a, b], axis=1)
    made = _about(axes[0], angles[:, 0])
    for n, axis in enumerate(axes[1:], start=1):
        made = made @ _about(axis, angles[:, n])
    return angles, np.abs(made - m).reshape(len(m), -1).max(axis=1) if len(m) else np.zeros(0)


def axis_turns(axis: int, angles: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations by ``angles`` (rad) about coordinate axis ``axis`` (0, 1, 2),
    built from cos and sin directly (the importers' Euler compositions)."""
    c, s = np.cos(angles), np.sin(angles)
    out = np.zeros((len(angles), 3, 3))
    i, k = (axis + 1) % 3, (axis + 2) % 3
    out[:, axis, axis] = 1.0
    out[:, i, i], out[:, i, k], out[:, k, i], out[:, k, k] = c, -s, s, c
    return out


def _about(axis: int, angles: np.ndarray) -> np.ndarray:
    v = np.zeros((len(angles), 4))
    v[:, axis] = 1.0
    v[:, 3] = angles
    return axis_angle_matrices(v)


def euler_zxy(matrices: np.ndarray) -> np.ndarray:
    """:func:`euler` for HAnimMotion's ``Zrotation Xrotation Yrotation``: (z, x, y)
    with R = Rz · Rx · Ry."""
    return euler(matrices, (2, 0, 1))


def quaternion(m: np.ndarray) -> np.ndarray:
    """One 3 × 3 rotation -> its unit quaternion (w, x, y, z), w ≥ 0 (Shepperd's method:
    well conditioned at every angle, half turns included)."""
    m = np.asarray(m, dtype=float)
    t = np.trace(m)
    d = np.array([t, m[0, 0], m[1, 1], m[2, 2]])
    k = int(np.argmax(d))
    if k == 0:
        w = 0.5 * np.sqrt(1.0 + t)
        q = np.array([w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)])
    else:
        i, j, l = k - 1, k % 3, (k + 1) % 3
        r = 0.5 * np.sqrt(max(1.0 + m[i, i] - m[j, j] - m[l, l], 0.0))
        q = np.zeros(4)
        q[1 + i] = r
        q[0] = (m[l, j] - m[j, l]) / (4 * r)
        q[1 + j] = (m[j, i] + m[i, j]) / (4 * r)
        q[1 + l] = (m[l, i] + m[i, l]) / (4 * r)
    return q if q[0] >= 0 else -q


__all__ = ["about_axes", "axis_angle_matrices", "euler", "euler_zxy", "quaternion"]
