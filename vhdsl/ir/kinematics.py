"""Forward kinematics and velocities, vectorised over frames.

:class:`KinematicPlan` turns a :class:`~vhdsl.ir.skeleton.SkeletonIR` into a list of
per-joint steps once; :meth:`KinematicPlan.forward` then runs those steps over the
frames in cache-sized chunks. There is no Python loop per frame: the loops are over
chunks, joints and DOFs, and every operation inside acts on all frames of a chunk.

How it stays fast (100,000 frames of the 37-DOF humanoid in 0.12–0.15 s of CPU, 3.4–5x a
MuJoCo per-frame loop in the same run on a loaded 2-core VM; benchmarks/fk.py, figures in
docs/cli.md):

* A rotation is held as per-frame column arrays, written in place in the output rows
  of the chunk, and a DOF about a coordinate axis updates only the two columns it
  mixes (as one (2, 3, n) view) — 12 multiplications per frame instead of a
  (N, 3, 3) or (N, 4, 4) matmul.
* A joint without a rest rotation reads its parent's rows until its first DOF writes
  its own, so nothing is copied first.
* A root's rotation is a constant until its first rotation DOF: its translations and
  that DOF are sums of constants times one row (:func:`_combine_rows`), and the zero
  and unit entries cost no pass.
* The numpy calls name their ``out=`` arrays: ``R[pair] *= c`` would index R again to
  store the result, and at ~300 calls per chunk the Python side is a tenth of the time.
* sin and cos of every rotation DOF come from one table-and-polynomial pass
  (:class:`~vhdsl.ir.rotations.TableSinCos`), a few rows at a time so that its
  scratch stays in cache; numpy's float64 sin, cos and tan are scalar libm calls on
  AVX2 machines, about twice the cost.
* One workspace serves every chunk: on this kind of machine a fresh temporary per
  operation costs more in page faults than the arithmetic itself.
* Results are stored frames-last, (J, 3, N) and (J, 3 columns, 3 rows, N), so that
  each chunk writes contiguous rows; :class:`ForwardResult` exposes them as (N, J, 3)
  and (N, J, 3, 3) views. ``layout="C"`` computes each chunk in scratch blocks laid
  out as the transpose of the C-ordered chunk and copies them there in one
  ``np.copyto`` per array (:meth:`KinematicPlan._forward_c`): cheaper than
  ``np.ascontiguousarray`` of the views afterwards.

Velocities are the seed's Eq. 5, V^i = Ŝ^i_{i−1} V^{i−1} + n^i φ̇^i, applied DOF by DOF
in the world frame: a rotation DOF adds (R a) q̇ to ω; a translation DOF by d = (R a) q
adds ω × d + (R a) q̇ to v; the rest offset o adds ω × (R o). In joint i's own frame
(:attr:`ForwardResult.local_linear_velocities`) these are exactly the seed's V^i. A
segment's COM moves with v_c = v + ω × P (the seed's [[E, −P̃], [0, E]]).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from vhdsl.ir.mass import centre_of_mass
from vhdsl.ir.rotations import table_sincos

# Frames per chunk, measured on the humanoid (benchmarks/fk.py): at 4,096 the ~300
# numpy calls per chunk were a tenth of the time, and 8,192 is ~3 % faster although a
# joint's rows and its parent's (2 × 12 × 64 KiB) then spill L2 to L3. layout="C"
# computes each chunk in scratch blocks (see _forward_c): 8,192 to 16,384 frames are
# within noise of each other there (12,288: 1.12x forward(q)'s CPU median against
# 1.14-1.17x, 15 runs interleaved at load 11) and 4,096 is ~5 % slower (more calls;
# its transposing copy reads from L3 at any of these sizes).
DEFAULT_CHUNK = 8192
C_CHUNK = 12288
LAYOUTS = ("frames-last", "C")  # how ForwardResult's arrays are stored (see forward)
TRIG_BLOCK = 32768  # angles per sin/cos call: its 7 arrays (1.8 MiB) stay near L2
# Frames per copy when q's chunk is transposed to (DOFs, frames): q is (N, D), so the
# copy reads each frame's row once per DOF; 512 frames of the humanoid's 37 (150 KiB)
# stay in L2 for those re-reads, where a whole chunk of 8,192 frames (2.4 MB) is read
# from L3 (measured: 5.9 ms per 100,000 frames against 9.4; 256 and 2,048 were slower).
Q_BLOCK = 512

_ROTATION, _TRANSLATION, _ROTATION_GENERAL, _TRANSLATION_GENERAL = range(4)


def _coordinate_axis(axis: np.ndarray):
    """(k, sign) when ``axis`` is ±e_k exactly, else None."""
    nonzero = np.flatnonzero(np.abs(axis) > 1e-15)
    if len(nonzero) == 1 and abs(abs(axis[nonzero[0]]) - 1.0) < 1e-15:
        k = int(nonzero[0])
        return k, float(np.sign(axis[k]))
    return None


class KinematicPlan:
    """Per-joint steps precomputed from a skeleton (see the module docstring).

    ``steps[j]`` = (parent, offset terms [(axis m, o_m)] for o_m ≠ 0, rest rotation or
    None for the identity, DOF steps [(kind, DOF index, row in the chunk's sin/cos
    block, axis, sign)] in written order). ``axis`` is the coordinate axis k of a
    translation, the axis vector of an oblique DOF, and for a rotation about ±e_k the
    tuple (k, the view of the two columns it mixes, those columns i and j, where
    sin·c_j and sin·c_i sit in that view, and the ufuncs that add ±sin·c_j to c_i and
    subtract it from c_j).
    """

    def __init__(self, skeleton):
        self.skeleton = skeleton
        self.n_joints = len(skeleton.joints)
        self.n_dofs = len(skeleton.dofs)
        self.steps = []
        rotation_dofs = [i for i, d in enumerate(skeleton.dofs) if d.kind == "rotation"]
        # The rotation DOFs' rows of q, as a slice when they are contiguous (the usual
        # case: only the root's translations come first), which saves a gather.
        self.rotation_dofs = np.array(rotation_dofs, dtype=np.int64)
        contiguous = bool(rotation_dofs) and rotation_dofs == list(range(rotation_dofs[0], rotation_dofs[-1] + 1))
        self.rotation_rows = slice(rotation_dofs[0], rotation_dofs[-1] + 1) if contiguous else self.rotation_dofs
        trig_row = {d: r for r, d in enumerate(rotation_dofs)}
        for joint in skeleton.joints:
            offset = [(m, float(joint.offset[m])) for m in range(3) if joint.offset[m] != 0.0]
            rest = None if np.array_equal(joint.rest_rotation, np.eye(3)) else np.array(joint.rest_rotation, dtype=float)
            dofs = []
            for d in joint.dofs:
                dof = skeleton.dofs[d]
                coord = _coordinate_axis(dof.axis)
                if dof.kind == "rotation":
                    if coord:
                        # What the chunk loop needs for R·Rot(±e_k, q), looked up once here
                        # (see _PAIRS): k, the pair's view, its two columns, where each
                        # reads sin·(the other) in sin_pair, and the ufuncs for ± sin.
                        k, sign = coord
                        first, second = _PAIR_ORDER[k]
                        gain, lose = (np.add, np.subtract) if sign > 0 else (np.subtract, np.add)
                        step = (k, _PAIRS[k], first, second, 1 - _POS[k], _POS[k], gain, lose)
                        dofs.append((_ROTATION, d, trig_row[d], step, sign))
                    else:
                        dofs.append((_ROTATION_GENERAL, d, trig_row[d], np.array(dof.axis), 0.0))
                else:
                    if coord:
                        dofs.append((_TRANSLATION, d, -1, coord[0], coord[1]))
                    else:
                        dofs.append((_TRANSLATION_GENERAL, d, -1, np.array(dof.axis), 0.0))
            self.steps.append((joint.parent, offset, rest, dofs))

    # ------------------------------------------------------------------ driver
    def forward(
        self, q=None, qdot=None, *, chunk: int | None = None, rotations: bool = True, layout: str = "frames-last"
    ) -> "ForwardResult":
        if layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {', '.join(map(repr, LAYOUTS))}, not {layout!r}")
        q = self._frames(q, "q")
        n = q.shape[0]
        with_velocity = qdot is not None
        if with_velocity:
            qdot = self._frames(qdot, "qdot")
            if qdot.shape != q.shape:
                raise ValueError(f"qdot must have the shape of q {q.shape}, not {qdot.shape}")
        J = self.n_joints
        size = max(1, min(n, int(chunk or (C_CHUNK if layout == "C" else DEFAULT_CHUNK))))
        # One workspace for all chunks: a fresh temporary per operation would cost a
        # page fault per 4 KiB on every call, more than the arithmetic itself.
        work = _Workspace(size, self.n_dofs, len(self.rotation_dofs), with_velocity)
        if layout == "C":
            return self._forward_c(q, qdot, size, rotations, work)
        positions = np.empty((J, 3, n))
        # (J, column, row, N): a column is 3 contiguous rows. Without ``rotations`` the
        # kernel keeps them for one chunk only, in a scratch block that stays in cache.
        stored = np.empty((J, 3, 3, n)) if rotations else None
        scratch = None if rotations else np.empty((J, 3, 3, size))
        linear = np.empty((J, 3, n)) if with_velocity else None
        angular = np.empty((J, 3, n)) if with_velocity else None
        for start in range(0, n, size):
            stop = min(n, start + size)
            rot = stored[..., start:stop] if rotations else scratch[..., : stop - start]
            ang = angular[..., start:stop] if with_velocity else None
            lin = linear[..., start:stop] if with_velocity else None
            self._chunk(q, qdot, start, stop, positions[..., start:stop], rot, lin, ang, work)
        recompute = None if rotations else (lambda: self.forward(q, qdot, chunk=chunk)._rotations)
        return ForwardResult(self.skeleton, positions, stored, linear, angular, recompute=recompute)

    def _forward_c(self, q, qdot, size, rotations, work) -> "ForwardResult":
        """``layout="C"``: each chunk is computed frames-last in scratch blocks, then
        copied into C-ordered (N, J, …) results with one transposing ``np.copyto`` per
        array and chunk.

        The scratch blocks are (entries, frames) arrays — rotations row-major
        (J, row, column), which the kernel sees through a (J, column, row) view — so that
        the chunk of the C-ordered result, (frames, entries), is exactly their transpose
        and numpy copies it with its inner loop over a frame's contiguous entries. Their
        rows are padded to an odd number of cache lines (:func:`_scratch_rows`): that
        copy reads all the rows at once, and at a power-of-two stride they would share a
        few cache sets. Nothing strides across the whole output, as
        ``np.ascontiguousarray`` of the frames-last views would."""
        n, J = q.shape[0], self.n_joints
        with_velocity = qdot is not None
        positions = np.empty((n, J, 3))
        stored = np.empty((n, J, 3, 3)) if rotations else None
        linear = np.empty((n, J, 3)) if with_velocity else None
        angular = np.empty((n, J, 3)) if with_velocity else None
        row = _scratch_rows(size)
        rot_b = np.empty((9 * J, row))  # (J · row · column, frames)
        rot_s = rot_b.reshape(J, 3, 3, row).transpose(0, 2, 1, 3)  # the kernel's (J, column, row, frames)
        blocks = [(positions, np.empty((3 * J, row)))]
        if rotations:
            blocks.append((stored, rot_b))
        if with_velocity:
            blocks += [(linear, np.empty((3 * J, row))), (angular, np.empty((3 * J, row)))]
        flat = [(out.reshape(n, scratch.shape[0]), scratch) for out, scratch in blocks]
        pos_s = blocks[0][1].reshape(J, 3, row)
        lin_s = blocks[-2][1].reshape(J, 3, row) if with_velocity else None
        ang_s = blocks[-1][1].reshape(J, 3, row) if with_velocity else None
        for start in range(0, n, size):
            stop = min(n, start + size)
            m = stop - start
            lin = lin_s[..., :m] if with_velocity else None
            ang = ang_s[..., :m] if with_velocity else None
            self._chunk(q, qdot, start, stop, pos_s[..., :m], rot_s[..., :m], lin, ang, work)
            for out, scratch in flat:
                np.copyto(out[start:stop], scratch[:, :m].T)
        # ForwardResult works on (J, …, N) arrays: hand it views of the C-ordered
        # results; its public (N, …) properties then return those results themselves.
        frames_last = (lambda a: None if a is None else a.transpose(1, 2, 0))
        rot_view = None if stored is None else stored.transpose(1, 3, 2, 0)  # (J, column, row, N)
        recompute = None if rotations else (lambda: self.forward(q, qdot, chunk=size, layout="C")._rotations)
        return ForwardResult(
            self.skeleton, frames_last(positions), rot_view, frames_last(linear), frames_last(angular), recompute=recompute
        )

    def _frames(self, q, what: str) -> np.ndarray:
        if q is None:
            return np.zeros((1, self.n_dofs))
        q = np.asarray(q, dtype=np.float64)
        if q.ndim == 1:
            q = q[None, :]
        if q.ndim != 2 or q.shape[1] != self.n_dofs:
            raise ValueError(f"{what} must have shape (N, {self.n_dofs}) (one column per DOF), not {q.shape}")
        return q

    # ------------------------------------------------------------------ one chunk
    def _chunk(self, q, qdot, start, stop, pos, rot, lin, ang, work) -> None:
        """Frames [start, stop): every joint's state is computed in place in the output
        rows of this chunk (``pos`` (J, 3, n), ``rot`` (J, 3 columns, 3 rows, n), and
        ``lin`` / ``ang`` (J, 3, n) or None), so nothing is copied out afterwards."""
        n = stop - start
        # The angles, transposed to (D, n) in the same pass: each DOF's row contiguous.
        angles = work.angles[:, :n]
        _transpose_frames(q[start:stop], angles)
        qdt = None
        if qdot is not None:
            qdt = work.qdot[:, :n]
            _transpose_frames(qdot[start:stop], qdt)
        if len(self.rotation_dofs):
            # sin/cos of every rotation DOF at once (rotations.TableSinCos).
            sines, cosines = work.sines[:, :n], work.cosines[:, :n]
            if isinstance(self.rotation_rows, slice):
                x = angles[self.rotation_rows]
            else:
                x = work.gathered[:, :n]
                np.take(angles, self.rotation_rows, axis=0, out=x)
            # A few rows at a time: the polynomial's scratch then stays in L2.
            rows = work.trig_rows
            for r in range(0, len(x), rows):
                _SINCOS.into(x[r : r + rows], sines[r : r + rows], cosines[r : r + rows], work.trig)
        buf, sin_pair = work.buf[:, :n], work.pair[:, :, :n]
        for j, (parent, offset, rest, dofs) in enumerate(self.steps):
            R, p = rot[j], pos[j]
            w = ang[j] if ang is not None else None
            v = lin[j] if lin is not None else None
            # ``source`` is the rotation the next DOF starts from: the parent's, until the
            # first DOF (or the rest rotation) writes this joint's own rows.
            if parent < 0:
                # The root's frame is its rest transform in the world: columns of R0.
                R[...] = _EYE_COLUMNS if rest is None else rest.T[:, :, None]
                source = R
                # While R is still that constant (the root's translations, then its
                # first rotation), a DOF's rows are sums of constants times one row of
                # q or sin/cos: zero and unit entries are skipped (_combine_rows).
                # Without q̇ only: the velocity terms keep the general path.
                constant = (_EYE if rest is None else rest.T) if w is None else None
                p[...] = 0.0
                for m, value in offset:
                    p[m] = value
                if w is not None:
                    w[...] = 0.0
                    v[...] = 0.0
            else:
                constant = None
                Rp = rot[parent]
                source = Rp
                if offset:
                    (m, value), rest_terms = offset[0], offset[1:]
                    np.multiply(Rp[m], value, out=p)  # p = p_parent + R_parent · o
                    for m, value in rest_terms:
                        np.multiply(Rp[m], value, out=buf)
                        p += buf
                    if w is not None:
                        d = p.copy()  # R_parent · o, for ω × (R_parent o)
                    p += pos[parent]
                else:
                    np.copyto(p, pos[parent])
                if w is not None:
                    np.copyto(w, ang[parent])
                    np.copyto(v, lin[parent])
                    if offset:
                        v += np.cross(w, d, axis=0)
                if rest is not None:
                    # R = R_parent · R0: column m is Σ_l R0[l, m] · (parent column l).
                    for m in range(3):
                        np.multiply(Rp[0], rest[0, m], out=R[m])
                        for l in (1, 2):
                            if rest[l, m] != 0.0:
                                np.multiply(Rp[l], rest[l, m], out=buf)
                                R[m] += buf
                    source = R
            for kind, d_index, trig, axis, sign in dofs:
                if constant is not None:
                    if kind == _TRANSLATION:  # p += R0 e_axis · (±q)
                        _combine_rows(p, sign * constant[axis], angles[d_index], None, None, buf[0], add=True)
                        continue
                    if kind == _ROTATION:  # R0·Rot(±e_k, q): the two columns it mixes
                        s, c = sines[trig], cosines[trig]
                        first, second = axis[2], axis[3]
                        _combine_rows(R[first], constant[first], c, sign * constant[second], s, buf[0])
                        _combine_rows(R[second], constant[second], c, -sign * constant[first], s, buf[0])
                        constant = None
                        continue
                    constant = None
                if kind == _ROTATION:
                    s, c = sines[trig], cosines[trig]
                    k, pair, first, second, other_first, other_second, gain, lose = axis
                    if w is not None:
                        # ω += (R a) q̇; R a is the same before and after rotating about a.
                        np.multiply(source[k], qdt[d_index], out=buf)
                        gain(w, buf, out=w)
                    # R·Rot(±e_k, q) mixes only the other two columns i, j:
                    # c_i' = cos·c_i ± sin·c_j, c_j' = cos·c_j ∓ sin·c_i. The two
                    # columns are one (2, 3, n) view, so each product is one call.
                    # Reading from ``source`` and writing to R saves copying the
                    # parent's rows first. Explicit ``out=`` rather than ``R[pair] *= c``,
                    # which would index R a second time to store the result.
                    columns = source[pair]
                    np.multiply(columns, s, out=sin_pair)
                    if source is R:
                        np.multiply(columns, c, out=columns)
                    else:
                        np.copyto(R[k], source[k])
                        np.multiply(columns, c, out=R[pair])
                        source = R
                    # sin_pair holds sin·(the pair in storage order): ``first`` gains
                    # ±sin·(the other column), ``second`` loses it.
                    column = R[first]
                    gain(column, sin_pair[other_first], out=column)
                    column = R[second]
                    lose(column, sin_pair[other_second], out=column)
                else:
                    if source is not R:
                        np.copyto(R, source)
                        source = R
                    if kind == _TRANSLATION:
                        np.multiply(R[axis], angles[d_index], out=buf)
                        if sign < 0:
                            np.negative(buf, out=buf)
                        p += buf
                        if w is not None:
                            v += np.cross(w, buf, axis=0)
                            rate = qdt[d_index] if sign > 0 else -qdt[d_index]
                            v += R[axis] * rate
                    elif kind == _ROTATION_GENERAL:
                        # An axis that is not ±x/±y/±z (not produced by the language
                        # today, kept exact for IR built by hand): R ← R·Rot(a, q).
                        s, c = sines[trig], cosines[trig]
                        u = np.tensordot(axis, R, axes=(0, 0))  # R a, (3, n)
                        if w is not None:
                            w += u * qdt[d_index]
                        local = _rodrigues_entries(axis, s, c)
                        old = R.copy()
                        for m in range(3):
                            R[m] = old[0] * local[0][m] + old[1] * local[1][m] + old[2] * local[2][m]
                    else:
                        u = np.tensordot(axis, R, axes=(0, 0))
                        step = u * angles[d_index]
                        p += step
                        if w is not None:
                            v += np.cross(w, step, axis=0) + u * qdt[d_index]
            if source is not R:
                np.copyto(R, source)


_EYE = np.eye(3)
_EYE_COLUMNS = _EYE[:, :, None]


def _combine_rows(out, a, x, b, y, scratch, add: bool = False) -> None:
    """``out[m] = a[m]·x + b[m]·y`` (or ``+=`` with ``add``) for the rows m of a (3, n)
    array, ``a``/``b`` three constants each (``b``/``y`` may be None), so that a zero
    coefficient costs no pass and a unit one only a copy. The products and the sum are
    the ones the general path computes, in the same order, so the result is the same."""
    for m in range(3):
        am = a[m]
        bm = 0.0 if b is None else b[m]
        row = out[m]
        if add:
            _add_scaled(row, am, x, scratch)
            continue
        if am == 0.0 and bm == 0.0:
            row[...] = 0.0
            continue
        u, v = x, y
        if am == 0.0:
            am, bm, u, v = bm, 0.0, y, None
        if am == 1.0:
            np.copyto(row, u)
        elif am == -1.0:
            np.negative(u, out=row)
        else:
            np.multiply(u, am, out=row)
        _add_scaled(row, bm, v, scratch)
def _add_scaled(row, k: float, x, scratch) -> None:
    """``row += k·x`` in place: nothing for k = 0, an add or subtract for ±1, else the
    product through ``scratch`` (the same operations as the general path)."""
    if k == 1.0:
        np.add(row, x, out=row)
    elif k == -1.0:
        np.subtract(row, x, out=row)
    elif k != 0.0:
        np.multiply(x, k, out=scratch)
        np.add(row, scratch, out=row)


_SINCOS = table_sincos()
# Rotating about axis k mixes columns i = k+1 and j = k+2 (mod 3): c_i' = cos·c_i +
# sin·c_j, c_j' = cos·c_j − sin·c_i. _PAIRS[k] views both columns at once in storage
# order; _PAIR_ORDER[k] = (i, j); _POS[k] = where i sits in that view.
_PAIRS = {0: slice(1, 3), 1: slice(0, 3, 2), 2: slice(0, 2)}
_PAIR_ORDER = {0: (1, 2), 1: (2, 0), 2: (0, 1)}
_POS = {0: 0, 1: 1, 2: 0}


def _transpose_frames(src: np.ndarray, dst: np.ndarray) -> None:
    """``dst`` (D, n) = ``src`` (n, D).T, Q_BLOCK frames per copy (see Q_BLOCK)."""
    for start in range(0, src.shape[0], Q_BLOCK):
        np.copyto(dst[:, start : start + Q_BLOCK], src[start : start + Q_BLOCK].T)


def _scratch_rows(frames: int) -> int:
    """Row length, in frames, of a scratch block of layout="C": at least ``frames``, a
    whole number of 64-byte cache lines, and an odd one. Rows that far apart fall into
    every cache set in turn, so the transposing copy, which reads one value from each
    of ~200 rows per output frame, keeps all of them cached; at 8,192 frames (64 KiB)
    they would all map to the same few sets (measured: the copy took twice as long)."""
    lines = -(-frames // 8)
    return 8 * (lines + 1 - lines % 2)


class _Workspace:
    """Scratch arrays for one :meth:`KinematicPlan.forward` call, sized for a chunk."""

    def __init__(self, size: int, dofs: int, rotations: int, with_velocity: bool):
        self.angles = np.empty((dofs, size))
        self.sines = np.empty((rotations, size))
        self.cosines = np.empty((rotations, size))
        self.gathered = np.empty((rotations, size))
        self.trig_rows = max(1, TRIG_BLOCK // size)
        self.trig = _SINCOS.workspace(self.trig_rows * size)
        self.buf = np.empty((3, size))
        self.pair = np.empty((2, 3, size))
        self.qdot = np.empty((dofs, size)) if with_velocity else None


def _rodrigues_entries(axis, s, c):
    """Rot(axis, q) as nested lists local[l][m] (row l, column m) of per-frame arrays."""
    x, y, z = (float(a) for a in axis)
    t = 1.0 - c
    return [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]


class ForwardResult:
    """Forward kinematics of N frames of a skeleton with J joints, S segments, P sites.

    World frame (metres, the frame the root is placed in):

    * ``positions`` (N, J, 3): each joint's origin after all its DOFs;
    * ``rotations`` (N, J, 3, 3): each joint's frame (columns = its axes in world);
    * ``linear_velocities`` / ``angular_velocities`` (N, J, 3), m/s and rad/s, when
      q̇ was given (None otherwise); the linear one is the velocity of the joint's
      origin.

    The seed's other frames: ``body_*`` — Σo, origin at the root (pelvis), axes
    parallel to the world; ``local_*`` — each joint in its parent's frame
    (positions/rotations), and velocities expressed in the joint's own frame, which
    is the seed's V^i of Eq. 5. Derived quantities: ``site_positions`` and
    ``site_velocities`` (N, P, 3), ``segment_com_positions`` and
    ``segment_com_velocities`` (N, S, 3), ``segment_angular_velocities`` (N, S, 3),
    ``com`` (N, 3) and ``com_velocity`` (N, 3) of the whole body (NaN if massless).
    All are computed on first access and cached.
    """

    def __init__(self, skeleton, positions, rotations, linear=None, angular=None, *, recompute=None):
        self.skeleton = skeleton
        self._positions = positions  # (J, 3, N)
        self._linear = linear
        self._angular = angular
        if rotations is not None:
            # Stored (J, column, row, N) by the kernel; viewed here as (J, row, column, N).
            self.__dict__["_rotations"] = rotations.transpose(0, 2, 1, 3)
        self._recompute = recompute

    @cached_property
    def _rotations(self) -> np.ndarray:
        """(J, row, column, N); after ``forward(q, rotations=False)``, from a second pass."""
        return self._recompute()

    def __len__(self) -> int:
        return self._positions.shape[-1]

    @property
    def has_velocities(self) -> bool:
        return self._linear is not None

    # ------------------------------------------------------------------ world
    @property
    def positions(self) -> np.ndarray:
        return self._positions.transpose(2, 0, 1)

    @property
    def rotations(self) -> np.ndarray:
        return self._rotations.transpose(3, 0, 1, 2)

    @property
    def linear_velocities(self) -> np.ndarray | None:
        return None if self._linear is None else self._linear.transpose(2, 0, 1)

    @property
    def angular_velocities(self) -> np.ndarray | None:
        return None if self._angular is None else self._angular.transpose(2, 0, 1)

    # ------------------------------------------------------------------ body (Σo)
    @cached_property
    def body_positions(self) -> np.ndarray:
        """(N, J, 3): positions relative to the root, axes parallel to the world."""
        return (self._positions - self._positions[:1]).transpose(2, 0, 1)

    @property
    def body_rotations(self) -> np.ndarray:
        """(N, J, 3, 3): Σo's axes are the world's, so these equal ``rotations``."""
        return self.rotations

    @cached_property
    def body_linear_velocities(self) -> np.ndarray | None:
        """(N, J, 3): velocities relative to the (translating, non-rotating) Σo."""
        if self._linear is None:
            return None
        return (self._linear - self._linear[:1]).transpose(2, 0, 1)

    @property
    def body_angular_velocities(self) -> np.ndarray | None:
        return self.angular_velocities

    # ------------------------------------------------------------------ local
    @cached_property
    def local_positions(self) -> np.ndarray:
        """(N, J, 3): each joint's origin in its parent's frame (the root's: world)."""
        parents = self.skeleton.parents
        out = self._positions.copy()
        child = parents >= 0
        if child.any():
            p = parents[child]
            delta = self._positions[child] - self._positions[p]
            out[child] = np.einsum("jrmn,jrn->jmn", self._rotations[p], delta)
        return out.transpose(2, 0, 1)

    @cached_property
    def local_rotations(self) -> np.ndarray:
        """(N, J, 3, 3): each joint's frame relative to its parent's, R_parentᵀ R_j."""
        parents = self.skeleton.parents
        out = self._rotations.copy()
        child = parents >= 0
        if child.any():
            p = parents[child]
            out[child] = np.einsum("jrmn,jrkn->jmkn", self._rotations[p], self._rotations[child])
        return out.transpose(3, 0, 1, 2)

    @cached_property
    def local_linear_velocities(self) -> np.ndarray | None:
        """(N, J, 3): v of each joint expressed in its own frame, R_jᵀ v (Eq. 5's v^i)."""
        if self._linear is None:
            return None
        return np.einsum("jrmn,jrn->jmn", self._rotations, self._linear).transpose(2, 0, 1)

    @cached_property
    def local_angular_velocities(self) -> np.ndarray | None:
        """(N, J, 3): ω of each joint in its own frame, R_jᵀ ω (Eq. 5's ω^i)."""
        if self._angular is None:
            return None
        return np.einsum("jrmn,jrn->jmn", self._rotations, self._angular).transpose(2, 0, 1)

    # ------------------------------------------------------------------ points
    def _points(self, offsets: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """(K, 3, N): points given by (K, 3) offsets in the frames of ``joints``."""
        if len(joints) == 0:
            return np.zeros((0, 3, len(self)))
        return self._positions[joints] + np.einsum("krmn,km->krn", self._rotations[joints], np.asarray(offsets, dtype=float))

    def segment_points(self, offsets: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """(N, K, 3): world positions of points fixed in the frames of ``joints`` (K,)."""
        return self._points(offsets, np.asarray(joints, dtype=np.int64)).transpose(2, 0, 1)

    @cached_property
    def site_positions(self) -> np.ndarray:
        sk = self.skeleton
        return self._points(sk.site_offsets, sk.site_joint).transpose(2, 0, 1)

    @cached_property
    def _segment_coms(self) -> np.ndarray:
        sk = self.skeleton
        return self._points(sk.segment_coms, sk.segment_joint)  # (S, 3, N)

    @property
    def segment_com_positions(self) -> np.ndarray:
        return self._segment_coms.transpose(2, 0, 1)

    @cached_property
    def com(self) -> np.ndarray:
        """(N, 3): whole-body centre of mass, Σ m_s c_s / Σ m_s."""
        return centre_of_mass(self.segment_com_positions, self.skeleton.segment_masses)

    # ------------------------------------------------------------------ COM velocities
    @cached_property
    def _segment_com_velocities(self) -> np.ndarray | None:
        if self._linear is None:
            return None
        sk = self.skeleton
        joints = sk.segment_joint
        if len(joints) == 0:
            return np.zeros((0, 3, len(self)))
        arm = self._segment_coms - self._positions[joints]  # R_j P, world (S, 3, N)
        w = self._angular[joints]
        cross = np.stack(
            [w[:, 1] * arm[:, 2] - w[:, 2] * arm[:, 1], w[:, 2] * arm[:, 0] - w[:, 0] * arm[:, 2], w[:, 0] * arm[:, 1] - w[:, 1] * arm[:, 0]],
            axis=1,
        )
        return self._linear[joints] + cross

    def point_velocities(self, offsets: np.ndarray, joints: np.ndarray) -> np.ndarray | None:
        """(N, K, 3): velocities of points fixed in the frames of ``joints`` (K,),
        v + ω × (R x) (the seed's COM formula for any point); None without q̇."""
        if self._linear is None:
            return None
        joints = np.asarray(joints, dtype=np.int64)
        if len(joints) == 0:
            return np.zeros((len(self), 0, 3))
        arm = self._points(offsets, joints) - self._positions[joints]
        w = self._angular[joints]
        cross = np.stack(
            [w[:, 1] * arm[:, 2] - w[:, 2] * arm[:, 1], w[:, 2] * arm[:, 0] - w[:, 0] * arm[:, 2], w[:, 0] * arm[:, 1] - w[:, 1] * arm[:, 0]],
            axis=1,
        )
        return (self._linear[joints] + cross).transpose(2, 0, 1)

    @cached_property
    def site_velocities(self) -> np.ndarray | None:
        """(N, P, 3): linear velocity of every site; None without q̇."""
        sk = self.skeleton
        return self.point_velocities(sk.site_offsets, sk.site_joint)

    @property
    def segment_com_velocities(self) -> np.ndarray | None:
        """(N, S, 3): linear velocity of each segment's COM, v + ω × (R P)."""
        v = self._segment_com_velocities
        return None if v is None else v.transpose(2, 0, 1)

    @property
    def segment_angular_velocities(self) -> np.ndarray | None:
        """(N, S, 3): a segment turns with its joint."""
        if self._angular is None:
            return None
        return self._angular[self.skeleton.segment_joint].transpose(2, 0, 1)

    @cached_property
    def com_velocity(self) -> np.ndarray | None:
        """(N, 3): velocity of the whole-body COM, Σ m_s v_c,s / Σ m_s."""
        v = self.segment_com_velocities
        return None if v is None else centre_of_mass(v, self.skeleton.segment_masses)

    # ------------------------------------------------------------------ frames by name
    def in_frame(self, frame: str) -> dict[str, np.ndarray | None]:
        """Positions, rotations and velocities in ``frame`` ("world" | "body" | "local"):
        a dict with keys positions, rotations, linear, angular (the last two None
        without q̇)."""
        if frame == "world":
            return {"positions": self.positions, "rotations": self.rotations, "linear": self.linear_velocities, "angular": self.angular_velocities}
        if frame == "body":
            return {"positions": self.body_positions, "rotations": self.body_rotations, "linear": self.body_linear_velocities, "angular": self.body_angular_velocities}
        if frame == "local":
            return {"positions": self.local_positions, "rotations": self.local_rotations, "linear": self.local_linear_velocities, "angular": self.local_angular_velocities}
        raise ValueError(f"frame must be world, body or local, not {frame!r}")


__all__ = ["ForwardResult", "KinematicPlan"]
