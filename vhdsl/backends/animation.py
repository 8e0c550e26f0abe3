"""A motion as VRML/X3D interpolator keys: per joint, exact where possible.

VRML97 and X3D animate a Transform (or HAnimJoint) with a ``PositionInterpolator``
(piecewise linear) and an ``OrientationInterpolator`` (piecewise slerp, shorter arc)
driven by one ``TimeSensor`` whose fraction is t / duration. :func:`animate` turns one
:class:`~vhdsl.ir.MotionIR` into such keys, joint by joint, from the IR's public
sampling and forward kinematics only.

**Exact or sampled.** For a ``linear`` or ``slerp`` motion (and a linear frame table)
each animated joint first gets the *candidate* keys: the times at which any of its
DOFs has a key (or a frame). VRML reproduces the IR between those keys exactly when,
on every interval, the joint's local rotation is a slerp and its local translation a
lerp — e.g. a 1-DOF hinge with linear keys (angle linear in time, so the rotation is
a slerp about a fixed axis), translations that come before the rotations, a joint
whose orientation the IR itself slerps, or a 3-DOF joint in which only one angle
changes between two keys. Rather than trusting that list, :func:`animate` *checks*
it: it evaluates the IR in the middle of every interval (and in the holds before the
first and after the last key) and compares with what the browser will compute from
the candidate keys. Within :data:`ROTATION_TOLERANCE` / :data:`TRANSLATION_TOLERANCE`
the joint is **exact** and keeps its keys as written (plus a key at 0 or at the
duration when a hold or a loop's wrap needs one, and midpoints in an interval that
turns so far that "shorter arc" would go the other way round).
Otherwise — two Euler angles changing at once under ``linear``, a 2-DOF joint whose
slerped orientation the IR projects back onto its two axes, ``step``, ``bspline`` — the
joint is **sampled**: keys every 1/fps s (:data:`DEFAULT_FPS`) plus its own key times,
so the browser agrees with the IR at every one of those times and interpolates
between them.

**What is keyed.** A joint is animated when the motion sets any of its DOFs; it gets an
``OrientationInterpolator`` when one of those is a rotation and a
``PositionInterpolator`` when one is a translation. Values are the joint's *local*
transform, relative to its parent (``ForwardResult.local_rotations`` /
``local_positions``, rest rotation and offset included); the X3D backend re-expresses
them in H-Anim's convention (:func:`hanim_fields`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from vhdsl.backends.local import local_quaternions, local_transforms
from vhdsl.ir import rotations as rot

DEFAULT_FPS = 30.0
SAMPLED_TOLERANCE = 1e-5  # × height: what a sampled joint may add to any point's error
_MAX_REFINE = 6  # halvings of the 1/fps step: at most 64 × fps where a joint needs it
ROTATION_TOLERANCE = 1e-9  # rad
TRANSLATION_TOLERANCE = 1e-9  # × height (m)
_MAX_SPLITS = 4  # rounds of midpoint keys before a joint counts as not exact


@dataclass(frozen=True)
class JointKeys:
    """The keys of one animated joint. ``times`` (K,) s in [0, duration]; ``turns``
    the local rotations at those times or None — (K, 3, 3) matrices, or (K, 4) unit
    quaternions (w, x, y, z) where the pass computed them so (a frame table: no matrix
    per frame), read either way through :attr:`rotations` / :attr:`quaternions`;
    ``translations`` (K, 3) local translations (m) or None; ``exact`` whether the
    browser reproduces the IR between keys too (else only at them); ``candidates``
    how many keys the motion itself had for this joint."""

    joint: int
    name: str
    times: np.ndarray
    turns: np.ndarray | None
    translations: np.ndarray | None
    exact: bool
    candidates: int

    @cached_property
    def rotations(self) -> np.ndarray | None:
        """(K, 3, 3) local rotation matrices, or None."""
        if self.turns is None or self.turns.shape[-1] == 3:
            return self.turns
        return rot.quaternion_to_matrix(self.turns)

    @cached_property
    def quaternions(self) -> np.ndarray | None:
        """(K, 4) local rotations as unit quaternions (w, x, y, z), or None."""
        if self.turns is None or self.turns.shape[-1] == 4:
            return self.turns
        return rot.matrix_to_quaternion(self.turns)


@dataclass(frozen=True)
class MotionKeys:
    """One motion as interpolator keys: ``joints`` in skeleton order (animated ones
    only); ``fps`` the sampling rate used for sampled joints."""

    name: str
    skeleton: object
    duration: float
    loop: bool
    interpolation: str
    span: object
    fps: float
    joints: tuple[JointKeys, ...]

    @property
    def key_count(self) -> int:
        return sum(len(j.times) for j in self.joints)


# ---------------------------------------------------------------------------- helpers


class _Poses:
    """The motion's poses q (N, D) at given times, remembering the last large batch so
    that the keys checked in one step are not sampled again in the next."""

    def __init__(self, motion):
        self.motion = motion
        self.times = np.zeros(0)
        self.values = np.zeros((0, len(motion.skeleton.dofs)))

    def at(self, times: np.ndarray) -> np.ndarray:
        times = np.asarray(times, dtype=float)
        if times is self.times or (len(times) == len(self.times) and np.array_equal(times, self.times)):
            return self.values  # the whole last batch again (every joint of a frame table)
        if len(self.times) and len(times):
            idx = np.clip(np.searchsorted(self.times, times), 0, len(self.times) - 1)
            if np.array_equal(self.times[idx], times):
                return self.values[idx]
        values = self.motion.sample(times=times).values if len(times) else np.zeros((0, self.values.shape[1]))
        if len(times) >= len(self.times) and np.all(np.diff(times) > 0):
            self.times, self.values = times, values
        return values


def _local(skeleton, poses: _Poses, times: np.ndarray, joints) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{joint: (local rotations (N, 3, 3), local positions (N, 3))} at ``times``."""
    return local_transforms(skeleton, poses.at(times), list(joints))


def _animated_dofs(motion) -> dict[int, list[np.ndarray]]:
    """DOF index -> list of its key-time arrays (s), from the IR's tracks."""
    from vhdsl.ir.motion import key_times_by_dof

    return key_times_by_dof(motion)


def _quaternions(matrices: np.ndarray) -> np.ndarray:
    return rot.matrix_to_quaternion(matrices)


def _rotation_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle (rad) between rotation matrices a and b, (…, 3, 3) -> (…,)."""
    rel = np.einsum("...ji,...jk->...ik", a, b)
    cos = np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1.0) * 0.5, -1.0, 1.0)
    # arccos loses precision near 0; the skew part keeps it.
    sin = 0.5 * np.linalg.norm(np.stack([rel[..., 2, 1] - rel[..., 1, 2], rel[..., 0, 2] - rel[..., 2, 0], rel[..., 1, 0] - rel[..., 0, 1]], -1), axis=-1)
    return np.arctan2(sin, cos)


def browser_interpolate(key_times: np.ndarray, key_rotations, key_translations, t: np.ndarray):
    """What a VRML/X3D browser computes at times ``t`` from these keys: slerp (shorter
    arc) of the rotations, lerp of the translations, the first / last key held
    outside [first, last] (the interpolators' rule). Returns (rotations, translations),
    either None when its keys are."""
    t = np.asarray(t, dtype=float)
    k = len(key_times)
    if k == 1:
        i = np.zeros(len(t), dtype=np.int64)
        u = np.zeros(len(t))
        j = i
    else:
        i = np.clip(np.searchsorted(key_times, t, side="right") - 1, 0, k - 2)
        j = i + 1
        width = key_times[j] - key_times[i]
        u = np.clip(np.where(width > 0, (t - key_times[i]) / np.where(width > 0, width, 1.0), 0.0), 0.0, 1.0)
    rotations = translations = None
    if key_rotations is not None:
        q = _quaternions(key_rotations)
        rotations = rot.quaternion_to_matrix(rot.slerp(q[i], q[j], u))
    if key_translations is not None:
        translations = key_translations[i] * (1.0 - u)[:, None] + key_translations[j] * u[:, None]
    return rotations, translations


def _test_times(key_times: np.ndarray, duration: float) -> np.ndarray:
    """Where to compare browser and IR: the middle and the first quarter of every
    interval (two points, so that a deviation symmetric about the middle cannot hide),
    and inside the holds before the first and after the last key."""
    pts = []
    if len(key_times) > 1:
        a, b = key_times[:-1], key_times[1:]
        pts.append(a + 0.5 * (b - a))
        pts.append(a + 0.25 * (b - a))
    if key_times[0] > 0.0:
        pts.append(np.array([0.0, 0.5 * key_times[0]]))
    if key_times[-1] < duration:
        pts.append(np.array([0.5 * (key_times[-1] + duration), duration]))
    return np.concatenate(pts) if pts else np.zeros(0)


# ---------------------------------------------------------------------------- the pass


def animate(motion, fps: float | None = None) -> MotionKeys:
    """Interpolator keys for ``motion`` (a :class:`~vhdsl.ir.MotionIR`), see the module
    docstring. ``fps`` (default :data:`DEFAULT_FPS`) applies to sampled joints only."""
    fps = float(DEFAULT_FPS if fps is None else fps)
    if not fps > 0:
        raise ValueError(f"fps must be positive, not {fps}")
    skeleton = motion.skeleton
    duration = float(motion.duration)
    height = float(skeleton.height) if np.isfinite(skeleton.height) and skeleton.height > 0 else 1.0
    pos_tol = TRANSLATION_TOLERANCE * height
    dof_times = _animated_dofs(motion)
    kinds = skeleton.dof_kind
    poses = _Poses(motion)

    plans = []  # (joint, candidate times, has rotation, has translation)
    for joint in skeleton.joints:
        dofs = [d for d in joint.dofs if d in dof_times]
        if not dofs:
            continue
        times = np.unique(np.concatenate([t for d in dofs for t in dof_times[d]]))
        times = times[(times >= 0.0) & (times <= duration)]
        if len(times) == 0:
            times = np.array([0.0])
        has_rotation = any(kinds[d] == "rotation" for d in dofs)
        has_translation = any(kinds[d] == "translation" for d in dofs)
        plans.append((joint, times, has_rotation, has_translation))

    # A frame table (its channels sampled at `rate`): linear between its frames. A
    # constrained motion has a solving rate too but is not linear between its grid
    # frames (vhdsl.ir.displacement): it is sampled and refined like any other.
    if motion.rate is not None and motion.channels is not None and motion.interpolation != "step" and duration > 0.0 and plans:
        return _dense_keys(motion, skeleton, poses, plans, dof_times, duration, fps, height)

    # A composed motion (vhdsl.ir.compose) is tried too: its candidate keys are its
    # operands' keys carried through, and the check below decides joint by joint.
    can_be_exact = motion.interpolation in ("linear", "slerp", "composed") and duration > 0.0
    exact_times: dict[int, np.ndarray] = {}
    evaluated = (np.zeros(0), {})  # (times, local transforms there) to reuse
    if can_be_exact and plans:
        # The structural shortcut trusts linear tracks; a composed motion's operands may
        # be splines, so its joints always go through the evaluated check.
        if motion.interpolation != "composed":
            exact_times = _exact_by_structure(skeleton, motion, poses, plans, dof_times, duration)
        rest = [p for p in plans if p[0].index not in exact_times]
        if rest:
            checked, evaluated = _exact_keys(skeleton, poses, rest, duration, pos_tol)
            exact_times.update(checked)

    grid = motion.times_at(fps) if duration > 0.0 else np.array([0.0])
    if duration > 0.0 and grid[-1] < duration:
        grid = np.append(grid, duration)

    final: dict[int, np.ndarray] = {}
    for joint, times, _, _ in plans:
        if joint.index in exact_times:
            final[joint.index] = exact_times[joint.index]
        else:
            final[joint.index] = _merge_times(grid, times)
    sampled = {j: t for j, t in final.items() if j not in exact_times}
    if sampled and duration > 0.0:
        flags = {joint.index: (r, t) for joint, _, r, t in plans}
        final.update(_refine(skeleton, poses, sampled, flags, SAMPLED_TOLERANCE * height))

    # Exact joints' keys were evaluated in their last check; evaluate only the rest.
    known_times, known = evaluated
    fresh = {j: t for j, t in final.items() if j not in known}
    union = np.unique(np.concatenate(list(fresh.values()))) if fresh else np.zeros(0)
    local = _local(skeleton, poses, union, fresh.keys()) if fresh else {}
    out = []
    for joint, times, has_rotation, has_translation in plans:
        t = final[joint.index]
        if joint.index in known:
            idx = np.searchsorted(known_times, t)
            rotations, positions = known[joint.index]
        else:
            idx = np.searchsorted(union, t)
            rotations, positions = local[joint.index]
        out.append(
            JointKeys(
                joint.index,
                joint.name,
                t,
                np.ascontiguousarray(rotations[idx]) if has_rotation else None,
                np.ascontiguousarray(positions[idx]) if has_translation else None,
                joint.index in exact_times,
                len(times),
            )
        )
    return MotionKeys(motion.name, skeleton, duration, bool(motion.loop), motion.interpolation, motion.span, fps, tuple(out))


def _dense_keys(motion, skeleton, poses, plans, dof_times, duration: float, fps: float, height: float) -> MotionKeys:
    """Keys of a dense motion (a frame table), linear in its frames.

    A capture's frames are already its samples: every joint is keyed at the frame
    times (the motion's own rate) rather than checked round after round at the union
    of all keys, which at mocap scale (72,000 frames × 17 joints) cost minutes and
    gigabytes. Joints whose structure makes the browser exact between frames
    (:func:`_exact_by_structure`) are marked exact; the others are checked once in
    the middle of every frame interval — one evaluation of the IR there — and an
    interval where the browser's slerp strays from the IR by more than
    :data:`SAMPLED_TOLERANCE` × height (a rotation error counted times the joint's
    :func:`reach`) gets its midpoint as a key, up to :data:`_MAX_REFINE` times, each
    round evaluating only the new midpoints of the intervals just split.

    Rotations stay quaternions from the DOFs to the keys
    (:func:`~vhdsl.backends.local.local_quaternions`): the check needs nothing else
    (the browser's halfway slerp is a normalised sum) and the text back ends write
    axis–angle from them, so no (N, 3, 3) matrix is built per frame.
    """
    exact = _exact_by_structure(skeleton, motion, poses, plans, dof_times, duration)
    frames = motion.key_times()
    frames = frames[frames <= duration]
    rest = [joint.index for joint, _, _, _ in plans if joint.index not in exact]
    flags = {joint.index: (r, t) for joint, _, r, t in plans}
    tolerance = SAMPLED_TOLERANCE * height
    lever = reach(skeleton) if rest else None
    exact_times = {j: t for j, t in exact.items()}
    # Every joint keyed at the frames themselves is evaluated there once, together.
    at_frames = [j for j in rest] + [j for j, t in exact_times.items() if len(t) == len(frames) and np.array_equal(t, frames)]
    local = local_quaternions(skeleton, poses.at(frames), at_frames) if at_frames else {}
    keys: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {j: (frames, *local[j]) for j in at_frames}
    # Intervals still to check, per joint: (left key index) into that joint's keys.
    pending = {j: np.arange(len(frames) - 1) for j in rest}
    for _ in range(_MAX_REFINE):
        pending = {j: i for j, i in pending.items() if len(i)}
        if not pending:
            break
        mids_of = {j: 0.5 * (keys[j][0][i] + keys[j][0][i + 1]) for j, i in pending.items()}
        union = mids_of[next(iter(mids_of))]
        if any(m is not union and not np.array_equal(m, union) for m in mids_of.values()):
            union = np.unique(np.concatenate(list(mids_of.values())))
        at_mids = local_quaternions(skeleton, motion.sample(times=union).values, list(pending))
        following = {}
        for j, left in pending.items():
            t, qk, pk = keys[j]
            has_r, has_t = flags[j]
            m = mids_of[j]
            mi = slice(None) if m is union else np.searchsorted(union, m)
            qm, pm = at_mids[j][0][mi], at_mids[j][1][mi]
            error = np.zeros(len(m))
            if has_r:
                # The browser's slerp halfway along the shorter arc is the normalised
                # sum of the two keys' quaternions (the second's sign matched to the
                # first); the angle to the IR's is 2·acos |<q_browser, q_IR>|.
                q0, q1 = qk[left], qk[left + 1]
                dot = np.einsum("ij,ij->i", q0, q1)
                half = q0 + q1 * np.where(dot < 0.0, -1.0, 1.0)[:, None]
                # |q0 ± q1|² = 2 (1 + |dot|) for unit keys: no second norm pass
                cos = np.abs(np.einsum("ij,ij->i", half, qm)) / np.sqrt(2.0 * (1.0 + np.abs(dot)))
                error += 2.0 * np.arccos(np.minimum(cos, 1.0)) * lever[j]
            if has_t:
                error += np.linalg.norm(0.5 * (pk[left] + pk[left + 1]) - pm, axis=-1)
            bad = np.flatnonzero(error > tolerance)
            if not len(bad):
                continue
            # Insert the bad midpoints after their left keys, then check both halves.
            where = left[bad] + 1
            t = np.insert(t, where, m[bad])
            qk = np.insert(qk, where, qm[bad], axis=0)
            pk = np.insert(pk, where, pm[bad], axis=0)
            keys[j] = (t, qk, pk)
            new = where + np.arange(len(where))  # their indices after insertion
            following[j] = np.sort(np.concatenate([new - 1, new]))
        pending = following
    others = {j: t for j, t in exact_times.items() if j not in keys}
    if others:
        union = np.unique(np.concatenate(list(others.values())))
        local = local_quaternions(skeleton, poses.at(union), list(others))
        for j, t in others.items():
            idx = np.searchsorted(union, t)
            keys[j] = (t, local[j][0][idx], local[j][1][idx])
    out = []
    for joint, times, has_rotation, has_translation in plans:
        t, r, p = keys[joint.index]
        out.append(
            JointKeys(
                joint.index,
                joint.name,
                t,
                np.ascontiguousarray(r) if has_rotation else None,
                np.ascontiguousarray(p) if has_translation else None,
                joint.index in exact,
                len(times),
            )
        )
    rate = float(motion.rate)
    return MotionKeys(motion.name, skeleton, duration, bool(motion.loop), motion.interpolation, motion.span, rate, tuple(out))


def _merge_times(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Sorted union of two time arrays, merging values closer than 1e-9 s (a key that
    falls on a grid step is one key)."""
    t = np.unique(np.concatenate([a, b]))
    if len(t) < 2:
        return t
    keep = np.ones(len(t), dtype=bool)
    keep[1:] = np.diff(t) > 1e-9
    return t[keep]


def _exact_by_structure(skeleton, motion, poses, plans, dof_times, duration: float) -> dict[int, np.ndarray]:
    """Exact keys of the joints whose structure guarantees them, without evaluating
    the IR between keys: at most one animated rotation DOF (the others stay 0), no
    animated translation after it, linear tracks. The rotation is then Rest·Rot(a, q)
    with q linear between keys — a slerp about a fixed axis as long as q turns by less
    than half a turn per interval (a larger turn gets midpoints) — and the
    translation a lerp. Everything else goes to :func:`_exact_keys`'s check.

    The holds: a ``once`` track holds its end values, like the browser; a ``loop``
    track heads for its first key after its last, so a key at 0 / at the duration is
    added unless the value there already equals the nearest key's.
    """
    kinds = skeleton.dof_kind
    slerped = {int(d) for j in motion.slerp_joints for d in np.asarray(j.dofs).tolist()}
    chosen = {}
    for joint, times, _, _ in plans:
        animated = [d for d in joint.dofs if d in dof_times]
        rotations = [d for d in animated if kinds[d] == "rotation"]
        if len(rotations) > 1 or any(d in slerped for d in animated):
            continue
        if rotations and any(kinds[d] == "translation" for d in animated[animated.index(rotations[0]) :]):
            continue
        chosen[joint.index] = (times, animated, rotations[0] if rotations else None)
    if not chosen:
        return {}
    union = np.unique(np.concatenate([t for t, _, _ in chosen.values()] + [np.array([0.0, duration])]))
    q = poses.at(union)
    out = {}
    limit = np.deg2rad(170.0)
    for j, (times, animated, rotation) in chosen.items():
        times = _merge_times(times, np.zeros(0))
        values = q[np.searchsorted(union, times)][:, animated]
        ends = q[[0, -1]][:, animated]
        add = []
        if times[0] > 0.0 and not np.allclose(ends[0], values[0], rtol=0.0, atol=1e-12):
            add.append(0.0)
        if times[-1] < duration and not np.allclose(ends[1], values[-1], rtol=0.0, atol=1e-12):
            add.append(duration)
        if add:
            times = _merge_times(times, np.array(add))
        if rotation is not None and len(times) > 1:
            for _ in range(8):  # a hinge may sweep several turns in one interval
                angle = poses.at(times)[:, rotation]
                big = np.abs(np.diff(angle)) >= limit
                if not big.any():
                    break
                times = _merge_times(times, 0.5 * (times[:-1][big] + times[1:][big]))
            else:
                continue
        out[j] = times
    return out


def _exact_keys(skeleton, poses, plans, duration: float, pos_tol: float):
    """For each planned joint whose candidate keys the browser reproduces, its final
    key times (see the module docstring); joints that fail are left out. Also returns
    (times, {joint: local transforms there}) of the exact joints' last evaluation,
    which holds their final keys, so that they need not be evaluated again.

    Rounds, all joints at once (one IR evaluation per round): compare the browser's
    interpolation with the IR at :func:`_test_times`; a joint that agrees is done; one
    that disagrees only in the holds gets a key at 0 and/or at the duration; one that
    disagrees inside an interval gets that interval's midpoint as a key (a hinge that
    sweeps 300° in one interval needs two more keys before "shorter arc" follows it)
    — and is sampled instead if it still disagrees after :data:`_MAX_SPLITS` rounds.
    """
    work = {joint.index: _merge_times(times, np.zeros(0)) for joint, times, _, _ in plans}
    flags = {joint.index: (has_r, has_t) for joint, _, has_r, has_t in plans}
    out: dict[int, np.ndarray] = {}
    evaluations = []  # (times, local transforms) of each round
    for _ in range(_MAX_SPLITS + 1):
        if not work:
            break
        tests = {j: _test_times(t, duration) for j, t in work.items()}
        union = np.unique(np.concatenate(list(work.values()) + list(tests.values())))
        local = _local(skeleton, poses, union, work.keys())
        evaluations.append((union, local))
        following = {}
        for j, times in work.items():
            has_r, has_t = flags[j]
            rots, pos = local[j]
            ki = np.searchsorted(union, times)
            tt = tests[j]
            ti = np.searchsorted(union, tt)
            br, bt = browser_interpolate(times, rots[ki] if has_r else None, pos[ki] if has_t else None, tt)
            bad = np.zeros(len(tt), dtype=bool)
            if has_r:
                bad |= _rotation_error(br, rots[ti]) > ROTATION_TOLERANCE
            if has_t:
                bad |= np.linalg.norm(bt - pos[ti], axis=-1) > pos_tol
            if not bad.any():
                out[j] = times
                continue
            add = []
            if (bad & (tt < times[0])).any():
                add.append(0.0)
            if (bad & (tt > times[-1])).any():
                add.append(duration)
            inside = bad & (tt > times[0]) & (tt < times[-1])
            if inside.any():
                interval = np.clip(np.searchsorted(times, tt[inside], side="right") - 1, 0, len(times) - 2)
                lo = times[np.unique(interval)]
                hi = times[np.unique(interval) + 1]
                add.extend((0.5 * (lo + hi)).tolist())
            following[j] = _merge_times(times, np.array(add))
        work = following
    # Each exact joint's keys were all evaluated in the round that accepted it.
    known: dict[int, tuple] = {}
    known_times = np.zeros(0)
    if out:
        known_times = np.unique(np.concatenate(list(out.values())))
        rotations = {j: np.empty((len(known_times), 3, 3)) for j in out}
        positions = {j: np.empty((len(known_times), 3)) for j in out}
        for j, times in out.items():
            for union, local in evaluations:
                if j in local and np.isin(times, union).all():
                    idx = np.searchsorted(union, times)
                    where = np.searchsorted(known_times, times)
                    rotations[j][where] = local[j][0][idx]
                    positions[j][where] = local[j][1][idx]
                    break
        known = {j: (rotations[j], positions[j]) for j in out}
    return out, (known_times, known)


def reach(skeleton) -> np.ndarray:
    """(J,) for each joint, the largest rest distance from it to anything it moves:
    its descendants, their segment ends and sites. A rotation error θ at joint j moves
    no point by more than θ · reach[j]."""
    rest = skeleton.rest_pose()
    points = [rest.positions[0]]
    owners = [np.arange(len(skeleton.joints))]
    if skeleton.segments:
        ends = np.stack([s.end for s in skeleton.segments])
        points.append(rest.segment_points(ends, skeleton.segment_joint)[0])
        owners.append(np.asarray(skeleton.segment_joint))
    if skeleton.sites:
        points.append(rest.site_positions[0])
        owners.append(np.asarray(skeleton.site_joint))
    points = np.concatenate(points)
    owners = np.concatenate(owners)
    centres = rest.positions[0]
    out = np.zeros(len(skeleton.joints))
    parents = skeleton.parents
    for p, j in zip(points, owners.tolist()):
        while j >= 0:
            out[j] = max(out[j], float(np.linalg.norm(p - centres[j])))
            j = int(parents[j])
    return out


def _refine(skeleton, poses, times_by_joint: dict, flags: dict, tolerance: float) -> dict:
    """Sampled joints' key times, with the midpoint added to every interval where the
    browser's interpolation strays from the IR by more than ``tolerance`` (m) — a
    rotation error counts times the joint's :func:`reach` — repeated up to
    :data:`_MAX_REFINE` times."""
    lever = reach(skeleton)
    work = dict(times_by_joint)
    for _ in range(_MAX_REFINE):
        mids = {j: 0.5 * (t[:-1] + t[1:]) for j, t in work.items() if len(t) > 1}
        if not mids:
            break
        union_keys = np.unique(np.concatenate(list(work.values())))
        union_mids = np.unique(np.concatenate(list(mids.values())))
        at_keys = _local(skeleton, poses, union_keys, mids.keys())
        at_mids = _local(skeleton, poses, union_mids, mids.keys())
        changed = False
        for j, m in mids.items():
            t = work[j]
            has_r, has_t = flags[j]
            rk, pk = at_keys[j]
            rm, pm = at_mids[j]
            ki = np.searchsorted(union_keys, t)
            mi = np.searchsorted(union_mids, m)
            br, bt = browser_interpolate(t, rk[ki] if has_r else None, pk[ki] if has_t else None, m)
            error = np.zeros(len(m))
            if has_r:
                error += _rotation_error(br, rm[mi]) * lever[j]
            if has_t:
                error += np.linalg.norm(bt - pm[mi], axis=-1)
            bad = error > tolerance
            if bad.any():
                work[j] = _merge_times(t, m[bad])
                changed = True
        if not changed:
            break
    return work


# ---------------------------------------------------------------------------- H-Anim


def rest_frames(skeleton):
    """(Q (J, 3, 3), c (J, 3)): every joint's rest orientation and rest position in
    the world (= HAnimHumanoid) frame, from forward kinematics of q = 0."""
    rest = skeleton.rest_pose()
    return np.ascontiguousarray(rest.rotations[0]), np.ascontiguousarray(rest.positions[0])


def hanim_fields(skeleton, joint: int, rotations=None, translations=None):
    """Local transforms (rotations (K, 3, 3), translations (K, 3)) of ``joint`` as
    HAnimJoint ``rotation`` / ``translation`` values.

    H-Anim puts every joint's ``center`` at its rest position c_j in humanoid
    coordinates and expects identity rotations at rest. With Q_j the rest world
    orientation, the world transform the browser must build is W_j = [R_j Q_jᵀ |
    p_j − R_j Q_jᵀ c_j] (it maps c_j to the FK position p_j and turns by R_j Q_jᵀ),
    and an HAnimJoint contributes T(translation)·T(center)·R(rotation)·T(−center)
    to its parent's W. Solving gives

        rotation    = Q_p · R_local · Q_jᵀ
        translation = Q_p · p_local + c_p − c_j

    (p = parent; Q_p = I, c_p = 0 for the root), both identity / zero at rest. The map
    multiplies R_local by constants on both sides, so a slerp stays a slerp and a
    lerp a lerp: exactness carries over from the local keys unchanged.

    ``rotations`` may also be (K, 4) unit quaternions (:attr:`JointKeys.turns`); the
    result is then quaternions too, q_p ⊗ q ⊗ q_j*.
    """
    Q, c = rest_frames(skeleton)
    parent = int(skeleton.parents[joint])
    Qp = Q[parent] if parent >= 0 else np.eye(3)
    cp = c[parent] if parent >= 0 else np.zeros(3)
    identity = np.eye(3)
    r = rotations
    if r is not None and not (np.array_equal(Qp, identity) and np.array_equal(Q[joint], identity)):
        if r.shape[-1] == 4:
            qj = rot.matrix_to_quaternion(Q[joint]) * np.array([1.0, -1.0, -1.0, -1.0])
            r = rot.quaternion_multiply(rot.quaternion_multiply(rot.matrix_to_quaternion(Qp), r), qj)
        else:
            r = np.matmul(np.matmul(Qp, r), Q[joint].T)
    t = None
    if translations is not None:
        t = translations if np.array_equal(Qp, identity) else translations @ Qp.T
        t = t + (cp - c[joint])
    return r, t


# ---------------------------------------------------------------------------- axis-angle


def axis_angle(matrices: np.ndarray) -> np.ndarray:
    """(K, 3, 3) rotations — or (K, 4) unit quaternions (w, x, y, z) — -> (K, 4) VRML
    SFRotation values (x y z angle), angle in [0, π]; the identity (and anything
    within 1e-12 rad of it) is 0 0 1 0."""
    values = np.asarray(matrices, dtype=float)
    if values.shape[-1] == 4:
        return _axis_angle_of_quaternions(values.reshape(-1, 4))
    m = values.reshape(-1, 3, 3)
    # The trace formula is well conditioned except near half turns (w -> 0); those
    # rows take the IR's branch-free Shepperd conversion.
    trace = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    w = 0.5 * np.sqrt(np.maximum(1.0 + trace, 0.0))
    safe = w > 0.25
    v = np.empty((len(m), 3))
    inv = 0.25 / np.where(safe, w, 1.0)
    v[:, 0] = (m[:, 2, 1] - m[:, 1, 2]) * inv
    v[:, 1] = (m[:, 0, 2] - m[:, 2, 0]) * inv
    v[:, 2] = (m[:, 1, 0] - m[:, 0, 1]) * inv
    if not safe.all():
        q = rot.matrix_to_quaternion(m[~safe])
        w = w.copy()
        w[~safe] = q[:, 0]
        v[~safe] = q[:, 1:]
    s = np.sqrt(np.einsum("ij,ij->i", v, v))
    angle = 2.0 * np.arctan2(s, w)
    small = s < 1e-12
    out = np.empty((len(m), 4))
    out[:, :3] = v / np.where(small, 1.0, s)[:, None]
    out[small, :3] = (0.0, 0.0, 1.0)
    out[:, 3] = np.where(small, 0.0, angle)
    return out


def _axis_angle_of_quaternions(q: np.ndarray) -> np.ndarray:
    """:func:`axis_angle` of (K, 4) unit quaternions: the sign that makes w ≥ 0, then
    axis v/|v| and angle 2·atan2(|v|, w), the matrix branch's own formulas."""
    w = np.abs(q[:, 0])
    v = q[:, 1:] * np.where(q[:, 0] < 0.0, -1.0, 1.0)[:, None]
    s = np.sqrt(np.einsum("ij,ij->i", v, v))
    small = s < 1e-12
    out = np.empty((len(q), 4))
    out[:, :3] = v / np.where(small, 1.0, s)[:, None]
    out[small, :3] = (0.0, 0.0, 1.0)
    out[:, 3] = np.where(small, 0.0, 2.0 * np.arctan2(s, w))
    return out


__all__ = ["DEFAULT_FPS", "JointKeys", "MotionKeys", "animate", "axis_angle", "browser_interpolate", "hanim_fields", "rest_frames"]
