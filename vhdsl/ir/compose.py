"""The motion algebra: operations on lowered motions that yield motions.

Every operation takes :class:`~vhdsl.ir.motion.MotionIR` operands (plain or composed)
and returns a :class:`ComposedMotionIR`, which *is* a ``MotionIR``: it samples,
differentiates, runs through FK and every back end like any other motion. Its poses are
evaluated **exactly** from the operands at any times (``values_at``: the operands are
sampled at the mapped times and combined, vectorised over frames), and it is lowered
to ``tracks`` like a keyed motion: for every animated DOF the times at which its value
is a key — the operands' own key times carried through the operation (time warps,
mirror, mask, carry-over keep them), plus a :data:`GRID_RATE` grid where the operation
is not exact on keys (a crossfade, a blend, a layer) — with the exact values there.
The back ends use those times as candidate keys and check between them whether the
browser reproduces the IR (exact) or needs samples (see ``backends/animation.py``).
:meth:`ComposedMotionIR.sources_at` traces each sample back to the spans of the
operands' keys (and of the expression) it comes from.

Operations (the language's names; docs/language.md gives the meaning, docs/ir.md the
lowering):

* :func:`sequence` — ``a then b``: b after a, an optional crossfade of ``crossfade``
  seconds (smoothstep weights, the blend below), and b's root carried over so that it
  starts where a is at the start of the seam (``carry`` "all" = horizontal position and
  heading, "position", "none");
* :func:`repeat` — ``count`` cycles, each carried over from the end of the one before
  (root advancing the same way every cycle), plus an optional horizontal ``stride``
  spread linearly over each cycle (for an in-place loop);
* :func:`blend` — weighted mix (weights constant or piecewise-linear keys, normalised per
  frame); joints with two or three orthogonal rotation DOFs mix their orientations on
  the quaternion sphere (the normalised weighted quaternion sum, slerp for two
  motions... exact for weights (1, 0)), other DOFs linearly;
* :func:`layer` — base ⊕ weight·(additive ⊖ reference), reference the additive's first
  pose or the rest pose; orientations R_base·(R_refᵀ R_add)^w, other DOFs added;
* :func:`mask` — a subtree takes another motion's DOFs;
* :func:`speed`, :func:`reverse`, :func:`trim`, :func:`offset` — time warps;
* :func:`mirror` — left ↔ right through the skeleton's ``mirror`` pairs (values swapped:
  equal values on a pair are mirror images) and, for the joints on the midline, the sign
  rule of the reflection x → −x (rotations about the lateral axis keep their sign, about
  the other two flip; a lateral translation flips).

Root carry-over works on the root joint's world transform: horizontal (x, z) position
and heading (rotation about +Y, the forward direction being +Z) — the stdlib
humanoid's convention. The semantic stage checks that the root can express it (its
translation DOFs come before its rotation DOFs and span x and z; its rotations are
three orthogonal axes or one vertical axis) before anything is lowered.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from vhdsl.ir import rotations as rot
from vhdsl.ir import sampling
from vhdsl.ir.motion import KeyIRs, MotionIR, Track
from vhdsl.source import Span

GRID_RATE = 30.0  # Hz: keys where an operation is not exact on keys (the back ends' default rate)
CARRY_MODES = ("all", "position", "none")
UP = np.array([0.0, 1.0, 0.0])
FORWARD = np.array([0.0, 0.0, 1.0])


class CompositionError(ValueError):
    """Operands that do not fit together (different skeletons, a root that cannot be
    carried over, ...). The semantic stage reports all of these as diagnostics first;
    this is the IR's own guard for callers of the Python API."""


@dataclass(frozen=True, eq=False)
class ComposedMotionIR(MotionIR):
    """A motion made by an operation of the algebra. Beyond :class:`MotionIR`:
    ``operation`` its name ("sequence", "repeat", "blend", "layer", "mask", "speed",
    "reverse", "trim", "offset", "mirror"); ``operands`` the motions it combines;
    ``options`` its parameters (SI: crossfade, carry, count, stride, weights, weight,
    reference, joints, factor, start, end, shift); ``expression`` the span of the
    expression that made it (``span`` is the motion's, for a named motion);
    ``evaluate`` t (N,) in [0, duration] → (N, D) poses; ``trace`` t (N,) → list of
    (leaf MotionIR, leaf times (N,), active (N,) bool). ``interpolation`` is
    "composed"; ``tracks`` hold exact values at the key times (module docstring)."""

    operation: str = ""
    operands: tuple = ()
    evaluate: object = None
    trace: object = None
    options: dict = field(default_factory=dict)
    expression: Span | None = None

    def values_at(self, t: np.ndarray) -> np.ndarray:
        t = sampling.motion_time(np.asarray(t, dtype=float).ravel(), self.duration, self.loop)
        return self.evaluate(t)

    def key_times(self) -> np.ndarray:
        times = [track.times for track in self.tracks]
        return np.unique(np.concatenate(times)) if times else np.array([0.0])

    def leaves(self) -> list[MotionIR]:
        """The plain (written) motions this one is made of, in expression order."""
        out: list[MotionIR] = []
        for operand in self.operands:
            for leaf in operand.leaves() if isinstance(operand, ComposedMotionIR) else [operand]:
                if all(leaf is not o for o in out):
                    out.append(leaf)
        return out

    def sources_at(self, times) -> list[tuple[Span, ...]]:
        """For each time, the spans it comes from: this expression's span, then the key
        (or frame table) of every written motion that contributes there, at or before
        the time it is sampled at."""
        t = sampling.motion_time(np.atleast_1d(np.asarray(times, dtype=float)), self.duration, self.loop)
        per_time: list[list[Span]] = [[self.span] for _ in range(len(t))]
        for leaf, leaf_t, active in self.trace(t):
            spans = _leaf_spans(leaf, leaf_t)
            for i in np.flatnonzero(active).tolist():  # diagnostics only, not a hot path
                if spans[i] not in per_time[i]:
                    per_time[i].append(spans[i])
        return [tuple(s) for s in per_time]


def _leaf_spans(leaf: MotionIR, t: np.ndarray) -> list[Span]:
    """The span of the key at or before each time of a written motion."""
    t = sampling.motion_time(t, leaf.duration, leaf.loop)
    if leaf.keys is None or not leaf.keys:
        return [leaf.frames_span or leaf.span] * len(t)
    keys = leaf.keys
    columns = isinstance(keys, KeyIRs)  # keys as arrays: no KeyIR built for a time or span
    times = keys.times if columns else np.array([k.time for k in keys])
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1)
    return [keys.span(k) if columns else keys[k].span for k in i.tolist()]


def _trace(motion: MotionIR, t: np.ndarray):
    t = sampling.motion_time(t, motion.duration, motion.loop)
    if isinstance(motion, ComposedMotionIR):
        return motion.trace(t)
    return [(motion, t, np.ones(len(t), dtype=bool))]


# ---------------------------------------------------------------------- key times


def dof_times(motion: MotionIR) -> dict[int, np.ndarray]:
    """DOF index → the sorted times (s, in [0, duration]) at which it has a key."""
    from vhdsl.ir.motion import key_times_by_dof

    return {d: np.unique(np.concatenate(v)) for d, v in key_times_by_dof(motion).items()}


def _grid(lo: float, hi: float) -> np.ndarray:
    """The :data:`GRID_RATE` steps inside [lo, hi], and both ends."""
    if hi <= lo:
        return np.array([lo])
    k = np.arange(np.ceil(lo * GRID_RATE - 1e-9), np.floor(hi * GRID_RATE + 1e-9) + 1)
    return np.unique(np.concatenate([[lo], k / GRID_RATE, [hi]]))


def _periodic_copies(times: np.ndarray, period: float, lo: float, hi: float) -> np.ndarray:
    """Key times of a loop, repeated every period, that fall in [lo, hi]."""
    if period <= 0:
        return times
    first, last = int(np.floor(lo / period)) - 1, int(np.ceil(hi / period)) + 1
    if last - first > 100_000:  # a trim over a huge number of cycles: the grid will do
        return _grid(lo, hi)
    out = (times[None, :] + period * np.arange(first, last + 1)[:, None]).ravel()
    return out[(out >= lo) & (out <= hi)]


def _tracks(evaluate, times_by_dof: dict[int, np.ndarray], duration: float) -> tuple[Track, ...]:
    """Tracks of a composed motion: DOFs grouped by identical key times (clipped to
    [0, duration], merged within 1e-9 s), with the exact values there."""
    groups: dict[bytes, list[int]] = {}
    cleaned: dict[int, np.ndarray] = {}
    for d in sorted(times_by_dof):
        t = np.unique(np.clip(np.asarray(times_by_dof[d], dtype=float), 0.0, duration))
        if len(t) > 1:
            t = t[np.concatenate([[True], np.diff(t) > 1e-9])]
        cleaned[d] = t
        groups.setdefault(t.tobytes(), []).append(d)
    if not groups:
        return ()
    union = np.unique(np.concatenate(list(cleaned.values())))
    values = evaluate(union)
    out = []
    for members in groups.values():
        t = cleaned[members[0]]
        rows = np.searchsorted(union, t)
        out.append(Track(np.array(members), t, values[np.ix_(rows, members)]))
    return tuple(out)


def _composed(name, operation, operands, skeleton, duration, loop, span, evaluate, trace, times_by_dof, options=None) -> ComposedMotionIR:
    duration = float(duration)
    loop = bool(loop) and duration > 0.0

    def mapped(t):
        return evaluate(sampling.motion_time(np.asarray(t, dtype=float), duration, loop))

    return ComposedMotionIR(
        name,
        skeleton,
        duration,
        loop,
        "composed",
        span,
        _tracks(mapped, times_by_dof, duration),
        (),
        operation=operation,
        operands=tuple(operands),
        evaluate=evaluate,
        trace=trace,
        options=dict(options or {}),
        expression=span,
    )


def _same_skeleton(motions) -> None:
    first = motions[0].skeleton
    for m in motions[1:]:
        if m.skeleton is not first and m.skeleton.name != first.name:
            raise CompositionError(f"motion `{m.name}` drives skeleton `{m.skeleton.name}`, not `{first.name}` like `{motions[0].name}`")


# ---------------------------------------------------------------------- per-joint rotations


@dataclass(frozen=True)
class _Group:
    """DOFs mixed on the rotation sphere: one joint's 2–3 orthogonal rotation DOFs."""

    dofs: np.ndarray
    axes: np.ndarray
    limits: np.ndarray


@lru_cache(maxsize=64)
def _groups(skeleton) -> tuple[tuple[_Group, ...], np.ndarray]:
    """(spherical groups, linear DOF indices) of a skeleton: every joint with two or
    three mutually orthogonal rotation DOFs is a group; all other DOFs mix linearly
    (a single rotation axis: the angle *is* the geodesic coordinate)."""
    groups = []
    spherical: set[int] = set()
    for joint in skeleton.joints:
        dofs = [d for d in joint.dofs if skeleton.dofs[d].kind == "rotation"]
        if len(dofs) < 2:
            continue
        axes = np.array(skeleton.dof_axis[dofs])
        if not np.allclose(axes @ axes.T, np.eye(len(dofs)), atol=1e-12):
            continue
        groups.append(_Group(np.array(dofs), axes, np.array(skeleton.dof_limits[dofs])))
        spherical.update(dofs)
    linear = np.array([d for d in range(len(skeleton.dofs)) if d not in spherical], dtype=np.int64)
    return tuple(groups), linear


def _decompose(group: _Group, matrices: np.ndarray, reference: np.ndarray) -> np.ndarray:
    if len(group.dofs) == 3:
        return rot.euler_from_matrix(matrices, group.axes, group.limits, reference)
    return rot.two_axis_from_matrix(matrices, group.axes, group.limits, reference)


def _quaternions(group: _Group, angles: np.ndarray) -> np.ndarray:
    return rot.matrix_to_quaternion(rot.dof_rotation(group.axes, angles))


def _differs(rows: list[np.ndarray]) -> np.ndarray:
    """(N,) True where any of the (N, k) arrays differs from the first."""
    first = rows[0]
    out = np.zeros(len(first), dtype=bool)
    for other in rows[1:]:
        out |= np.any(other != first, axis=1)
    return out


def blend_poses(skeleton, poses: list[np.ndarray], weights: np.ndarray) -> np.ndarray:
    """Mix M poses ((N, D) each) with weights (N, M) summing to 1 per row."""
    weights = np.asarray(weights, dtype=float)
    out = np.zeros_like(poses[0])
    for k, pose in enumerate(poses):
        out += weights[:, k : k + 1] * pose  # the linear mix: final for linear DOFs, a reference for the rest
    groups, _ = _groups(skeleton)
    for group in groups:
        # Only the frames where the operands' orientations differ need the sphere (the
        # rest mix equal values: the linear mix is exact there).
        rows = _differs([pose[:, group.dofs] for pose in poses])
        if not rows.any():
            continue
        w = weights[rows]
        quats = [_quaternions(group, pose[rows][:, group.dofs]) for pose in poses]
        if len(poses) == 2:
            # Two motions: the slerp by the second weight, on the geodesic.
            total = rot.slerp(quats[0], quats[1], w[:, 1])
        else:
            total = np.zeros_like(quats[0])
            for k, q in enumerate(quats):
                # q and −q are one rotation: take each on the first one's hemisphere,
                # so that the normalised weighted sum mixes the short way round.
                sign = np.where(np.sum(q * quats[0], axis=-1, keepdims=True) < 0.0, -1.0, 1.0)
                total += w[:, k : k + 1] * sign * q
            norm = np.linalg.norm(total, axis=-1, keepdims=True)
            total = np.where(norm > 1e-12, total / np.where(norm > 1e-12, norm, 1.0), quats[0])
        block = out[rows][:, group.dofs]
        out[np.ix_(rows, group.dofs)] = _decompose(group, rot.quaternion_to_matrix(total), block)
    return out


def layer_poses(skeleton, base: np.ndarray, additive: np.ndarray, reference: np.ndarray, weight: float) -> np.ndarray:
    """base ⊕ weight·(additive ⊖ reference), (N, D) each (reference may be (D,))."""
    reference = np.broadcast_to(reference, additive.shape)
    out = base + weight * (additive - reference)
    groups, _ = _groups(skeleton)
    for group in groups:
        # Where the additive is at its reference the delta is the identity: base as is.
        rows = _differs([reference[:, group.dofs], additive[:, group.dofs]])
        out[np.ix_(~rows, group.dofs)] = base[np.ix_(~rows, group.dofs)]
        if not rows.any():
            continue
        qb = _quaternions(group, base[rows][:, group.dofs])
        qa = _quaternions(group, additive[rows][:, group.dofs])
        qr = _quaternions(group, reference[rows][:, group.dofs])
        delta = rot.quaternion_multiply(qr * np.array([1.0, -1.0, -1.0, -1.0]), qa)  # R_refᵀ R_add
        identity = np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), delta.shape)
        scaled = rot.slerp(identity, delta, np.full(len(delta), float(weight)))
        total = rot.quaternion_multiply(qb, scaled)
        out[np.ix_(rows, group.dofs)] = _decompose(group, rot.quaternion_to_matrix(total), out[rows][:, group.dofs])
    return out


# ---------------------------------------------------------------------- the root


def _rot_y(angle) -> np.ndarray:
    angle = np.asarray(angle, dtype=float)
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 2], out[..., 1, 1], out[..., 2, 0], out[..., 2, 2] = c, s, 1.0, -s, c
    return out


@dataclass(frozen=True)
class RootFrame:
    """The root joint as carry-over sees it: ``translations`` / ``rotations`` its DOF
    indices (translations all before rotations), their ``t_axes`` / ``r_axes`` in the
    joint frame, ``rest`` its rest rotation, ``offset`` its rest offset. World pose:
    p = offset + rest·Σ a_k t_k, R = rest·Π Rot(a_k, q_k)."""

    translations: np.ndarray
    rotations: np.ndarray
    t_axes: np.ndarray
    r_axes: np.ndarray
    rest: np.ndarray
    offset: np.ndarray
    limits: np.ndarray


def root_problem(skeleton, carry: str) -> str | None:
    """Why ``skeleton``'s root cannot be carried over in mode ``carry``, or None.
    (The semantic stage asks the same of the checked model, to report it.)"""
    if carry == "none":
        return None
    root = skeleton.joints[0]
    kinds = [skeleton.dofs[d].kind for d in root.dofs]
    if "rotation" in kinds and "translation" in kinds[kinds.index("rotation") :]:
        return "its translation DOFs do not all come before its rotation DOFs"
    t_axes = np.array([root.rest_rotation @ skeleton.dof_axis[d] for d in root.dofs if skeleton.dofs[d].kind == "translation"]).reshape(-1, 3)
    for direction, name in ((np.array([1.0, 0, 0]), "x"), (FORWARD, "z")):
        if len(t_axes) == 0 or np.linalg.norm(direction - t_axes.T @ np.linalg.lstsq(t_axes.T, direction, rcond=None)[0]) > 1e-9:
            return f"its translation DOFs cannot move it along world {name}"
    if carry == "all":
        r = [d for d in root.dofs if skeleton.dofs[d].kind == "rotation"]
        axes = np.array(skeleton.dof_axis[r]).reshape(-1, 3)
        if len(r) == 3 and np.allclose(axes @ axes.T, np.eye(3), atol=1e-12):
            return None
        if len(r) == 1 and abs(abs(float((root.rest_rotation @ axes[0]) @ UP)) - 1.0) < 1e-9:
            return None
        return "its rotation DOFs cannot turn it about the vertical (three orthogonal axes, or one vertical axis, can)"
    return None


def root_frame(skeleton) -> RootFrame:
    root = skeleton.joints[0]
    t = [d for d in root.dofs if skeleton.dofs[d].kind == "translation"]
    r = [d for d in root.dofs if skeleton.dofs[d].kind == "rotation"]
    return RootFrame(
        np.array(t, dtype=np.int64),
        np.array(r, dtype=np.int64),
        np.array(skeleton.dof_axis[t]).reshape(-1, 3),
        np.array(skeleton.dof_axis[r]).reshape(-1, 3),
        np.array(root.rest_rotation),
        np.array(root.offset),
        np.array(skeleton.dof_limits[r]).reshape(-1, 2),
    )


def root_pose(frame: RootFrame, values: np.ndarray, rotations: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
    """(positions (N, 3), rotations (N, 3, 3) or None) of the root in the world."""
    p = frame.offset + (values[:, frame.translations] @ frame.t_axes) @ frame.rest.T
    if not rotations:
        return p, None
    if not len(frame.rotations):
        return p, np.broadcast_to(frame.rest, (len(values), 3, 3))
    return p, np.einsum("ij,njk->nik", frame.rest, rot.dof_rotation(frame.r_axes, values[:, frame.rotations]))


def heading(rotations: np.ndarray) -> np.ndarray:
    """(N,) yaw of the forward direction (+Z) about +Y, radians."""
    f = rotations @ FORWARD
    return np.arctan2(f[..., 0], f[..., 2])


def carry_root(frame: RootFrame, values: np.ndarray, turn, shift, *, inplace: bool = False) -> np.ndarray:
    """``values`` with the root's world transform premultiplied by [RotY(turn) | shift]
    (turn (N,) or scalar rad, shift (N, 3) or (3,) m, horizontal). ``inplace`` reuses
    ``values`` (the caller's own fresh array)."""
    n = len(values)
    turn = np.asarray(turn, dtype=float)
    turning = bool(np.any(turn != 0.0))
    out = values if inplace else values.copy()
    p, _ = root_pose(frame, values, rotations=False)
    if turning:
        yaw = _rot_y(np.broadcast_to(turn, (n,)))
        moved = np.einsum("nij,nj->ni", yaw, p) + shift
    else:
        moved = p + shift
    local = (moved - frame.offset) @ frame.rest  # restᵀ (p' − offset), row-wise
    # Least squares on the translation axes, solved once for all frames (exact when
    # they span what the carry moves: x and z).
    solve = np.linalg.pinv(frame.t_axes.T)  # (n_t, 3)
    out[:, frame.translations] = local @ solve.T
    if turning and len(frame.rotations):
        angles = values[:, frame.rotations]
        if len(frame.rotations) == 1:
            sign = float(np.sign((frame.rest @ frame.r_axes[0]) @ UP))
            out[:, frame.rotations[0]] = angles[:, 0] + sign * np.broadcast_to(turn, (n,))
        else:
            turned = np.einsum("ji,njk,kl->nil", frame.rest, yaw, frame.rest) @ rot.dof_rotation(frame.r_axes, angles)
            out[:, frame.rotations] = rot.euler_from_matrix(turned, frame.r_axes, frame.limits, angles)
    return out


def carry_between(frame: RootFrame, start: np.ndarray, end: np.ndarray, carry: str) -> tuple[float, np.ndarray]:
    """(turn, shift): the transform that takes pose ``start``'s root (one (D,) pose) to
    pose ``end``'s, horizontally and (``carry`` "all") in heading."""
    if carry == "none":
        return 0.0, np.zeros(3)
    (p0,), (r0,) = root_pose(frame, start[None])
    (p1,), (r1,) = root_pose(frame, end[None])
    turn = float(heading(r1[None])[0] - heading(r0[None])[0]) if carry == "all" else 0.0
    shift = p1 - _rot_y(turn) @ p0
    shift[1] = 0.0
    return turn, shift


# ---------------------------------------------------------------------- operations


def sequence(a: MotionIR, b: MotionIR, *, crossfade: float = 0.0, carry: str = "all", name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a then b``: b starts at a.duration − crossfade; over the crossfade the two are
    blended with smoothstep weights; b's root is carried to where a's is at that
    moment (``carry``). A ``once`` motion of a.duration + b.duration − crossfade."""
    _same_skeleton([a, b])
    crossfade = float(crossfade)
    if not 0.0 <= crossfade <= min(a.duration, b.duration):
        raise CompositionError(f"a crossfade of {crossfade:g} s does not fit motions of {a.duration:g} s and {b.duration:g} s")
    if carry not in CARRY_MODES:
        raise CompositionError(f"carry must be one of {', '.join(CARRY_MODES)}, not {carry!r}")
    problem = root_problem(a.skeleton, carry)
    if problem:
        raise CompositionError(f"the root of `{a.skeleton.name}` cannot be carried over: {problem}")
    skeleton = a.skeleton
    seam = a.duration - crossfade
    frame = root_frame(skeleton)
    turn, shift = carry_between(frame, b.values_at(np.array([0.0]))[0], a.values_at(np.array([seam]))[0], carry)

    def carried_b(t):
        values = b.values_at(t)
        return carry_root(frame, values, turn, shift) if carry != "none" else values

    def evaluate(t):
        out = np.empty((len(t), len(skeleton.dofs)))
        first = t < seam if crossfade > 0.0 else t < a.duration
        second = t > a.duration if crossfade > 0.0 else ~first
        fade = ~(first | second)
        if first.any():
            out[first] = a.values_at(t[first])
        if second.any():
            out[second] = carried_b(t[second] - seam)
        if fade.any():
            tf = t[fade]
            u = np.clip((tf - seam) / crossfade, 0.0, 1.0)
            w = u * u * (3.0 - 2.0 * u)  # smoothstep: the weight's rate is 0 at both ends
            out[fade] = blend_poses(skeleton, [a.values_at(tf), carried_b(tf - seam)], np.stack([1.0 - w, w], axis=-1))
        return out

    def trace(t):
        in_a = t <= a.duration if crossfade > 0.0 else t < a.duration
        in_b = t >= seam if crossfade > 0.0 else ~in_a
        from_a = [(m, tt, act & in_a) for m, tt, act in _trace(a, t)]
        return from_a + [(m, tt, act & in_b) for m, tt, act in _trace(b, np.clip(t - seam, 0.0, b.duration))]

    times: dict[int, list] = {}
    for d, ta in dof_times(a).items():
        times.setdefault(d, []).append(ta[ta <= seam])
    for d, tb in dof_times(b).items():
        times.setdefault(d, []).append(tb[tb >= crossfade] + seam)
    if carry != "none":
        for d in np.concatenate([frame.translations, frame.rotations if carry == "all" else []]).astype(int).tolist():
            times.setdefault(d, [])
    for d in times:
        times[d].append(np.array([0.0, seam, a.duration, seam + b.duration]))
        if crossfade > 0.0:
            times[d].append(_grid(seam, a.duration))
    by_dof = {d: np.concatenate(v) for d, v in times.items()}
    return _composed(name or f"{a.name}_then_{b.name}", "sequence", (a, b), skeleton, seam + b.duration, False, span or a.span, evaluate, trace, by_dof, {"crossfade": crossfade, "carry": carry})


def repeat(a: MotionIR, count: int, *, stride=None, carry: str = "all", name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``count`` cycles of ``a``; cycle k is cycle k − 1's transform composed with the
    one that takes a's start to its end (root position and heading, ``carry``), so the
    root advances the same way every cycle; ``stride`` (3,) m, horizontal, adds that
    much per cycle, linearly in time (an in-place loop walks)."""
    count = int(count)
    if count < 1:
        raise CompositionError(f"repeat needs at least one cycle, not {count}")
    problem = root_problem(a.skeleton, "position" if carry == "none" and stride is not None else carry)
    if problem:
        raise CompositionError(f"the root of `{a.skeleton.name}` cannot be carried over: {problem}")
    skeleton = a.skeleton
    frame = root_frame(skeleton)
    d = float(a.duration)
    stride = np.zeros(3) if stride is None else np.asarray(stride, dtype=float)

    def cycle(tau):
        values = a.values_at(tau)
        if np.any(stride != 0.0):
            values = carry_root(frame, values, 0.0, stride[None, :] * (tau / d if d > 0 else 0.0)[:, None], inplace=True)
        return values

    start, end = cycle(np.array([0.0]))[0], cycle(np.array([d]))[0]
    turn, shift = carry_between(frame, start, end, carry)
    if carry == "none":
        shift = stride.copy()
    turns = np.arange(count) * turn
    shifts = np.zeros((count, 3))
    for k in range(1, count):  # one step per cycle: H_k = H_{k-1} ∘ C
        shifts[k] = _rot_y(turns[k - 1]) @ shift + shifts[k - 1]
    moves = turn != 0.0 or np.any(shifts != 0.0) or np.any(stride != 0.0)

    def evaluate(t):
        k = np.clip(np.floor(t / d).astype(np.int64), 0, count - 1) if d > 0 else np.zeros(len(t), dtype=np.int64)
        tau = t - k * d
        values = a.values_at(tau)
        if not moves:
            return values
        # Cycle k: [RotY(k δ) | s_k] applied to the cycle with its stride, in one step:
        # RotY(k δ)(p + stride τ/d) + s_k.
        within = stride[None, :] * (tau / d if d > 0 else np.zeros_like(tau))[:, None]
        if turn != 0.0:
            within = np.einsum("nij,nj->ni", _rot_y(turns[k]), within)
        return carry_root(frame, values, turns[k], shifts[k] + within, inplace=True)

    def trace(t):
        k = np.clip(np.floor(t / d).astype(np.int64), 0, count - 1) if d > 0 else np.zeros(len(t), dtype=np.int64)
        return _trace(a, t - k * d)

    by_dof = {}
    for dof, ta in dof_times(a).items():
        by_dof[dof] = np.concatenate([ta + k * d for k in range(count)] + [np.arange(count + 1) * d])
    for dof in np.concatenate([frame.translations, frame.rotations if carry == "all" else []]).astype(int).tolist():
        by_dof.setdefault(dof, np.arange(count + 1) * d)
    return _composed(name or f"{a.name}_x{count}", "repeat", (a,), skeleton, count * d, False, span or a.span, evaluate, trace, by_dof, {"count": count, "stride": stride, "carry": carry})


def _weight_values(weights, t: np.ndarray) -> np.ndarray:
    """(N, M) weights at t: each entry a constant or (times (K,), values (K,)) keys,
    linear between keys and held outside; normalised per row."""
    cols = []
    for w in weights:
        if isinstance(w, tuple):
            times, values = (np.asarray(x, dtype=float) for x in w)
            cols.append(np.interp(t, times, values))
        else:
            cols.append(np.full(len(t), float(w)))
    out = np.stack(cols, axis=-1)
    total = out.sum(axis=-1, keepdims=True)
    if np.any(total <= 0.0):
        raise CompositionError("blend weights must sum to more than 0 at every time")
    return out / total


def blend(motions: list[MotionIR], weights=None, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """A weighted mix of ``motions`` (one skeleton). ``weights`` one per motion, each a
    number or (times, values) keys; equal weights when None. Each motion is sampled
    at the same absolute time; the mix lasts as long as the longest and loops when
    every operand loops with one duration (and no weight is keyed: then it lasts until
    the last weight key too)."""
    motions = list(motions)
    if len(motions) < 2:
        raise CompositionError("a blend mixes two motions or more")
    _same_skeleton(motions)
    weights = [1.0] * len(motions) if weights is None else list(weights)
    if len(weights) != len(motions):
        raise CompositionError(f"{len(weights)} weights for {len(motions)} motions")
    skeleton = motions[0].skeleton
    keyed = [float(np.max(w[0])) for w in weights if isinstance(w, tuple)]
    # Keyed weights are a timeline of their own: the mix lasts until their last key too
    # and does not loop.
    duration = max([m.duration for m in motions] + keyed)
    loop = all(m.loop for m in motions) and len({m.duration for m in motions}) == 1 and not keyed

    def evaluate(t):
        return blend_poses(skeleton, [m.values_at(t) for m in motions], _weight_values(weights, t))

    def trace(t):
        w = _weight_values(weights, t)
        return [(leaf, tt, act & (w[:, k] > 0.0)) for k, m in enumerate(motions) for leaf, tt, act in _trace(m, t)]

    by_dof: dict[int, list] = {}
    for m in motions:
        for dof, tm in dof_times(m).items():
            by_dof.setdefault(dof, []).append(tm)
    grid = _grid(0.0, duration)
    return _composed(name or "blend", "blend", motions, skeleton, duration, loop, span or motions[0].span, evaluate, trace, {d: np.concatenate(v + [grid]) for d, v in by_dof.items()}, {"weights": weights})


def layer(base: MotionIR, additive: MotionIR, *, weight: float = 1.0, reference: str = "first", name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``base`` plus ``weight`` times the difference of ``additive`` from its first pose
    (``reference`` "first") or from the rest pose ("rest"), ⊕ on orientations."""
    _same_skeleton([base, additive])
    if reference not in ("first", "rest"):
        raise CompositionError(f"a layer is relative to `first` or `rest`, not {reference!r}")
    skeleton = base.skeleton
    ref = additive.values_at(np.array([0.0]))[0] if reference == "first" else np.zeros(len(skeleton.dofs))
    weight = float(weight)

    def evaluate(t):
        return layer_poses(skeleton, base.values_at(t), additive.values_at(t), ref, weight)

    def trace(t):
        return _trace(base, t) + _trace(additive, t)

    by_dof: dict[int, list] = {}
    for m in (base, additive):
        for dof, tm in dof_times(m).items():
            by_dof.setdefault(dof, []).append(tm)
    grid = _grid(0.0, base.duration)
    return _composed(name or f"{base.name}_layered", "layer", (base, additive), skeleton, base.duration, base.loop, span or base.span, evaluate, trace, {d: np.concatenate(v + [grid]) for d, v in by_dof.items()}, {"weight": weight, "reference": reference})


def subtree_dofs(skeleton, joint: str) -> np.ndarray:
    """The DOF indices of ``joint`` and every joint below it."""
    top = skeleton.joint_index(joint)
    inside = np.zeros(len(skeleton.joints), dtype=bool)
    inside[top] = True
    for j in skeleton.joints[top + 1 :]:  # parents first, so one pass suffices
        inside[j.index] = inside[j.parent] if j.parent >= 0 else False
    return np.array([d for j in skeleton.joints if inside[j.index] for d in j.dofs], dtype=np.int64)


def mask(base: MotionIR, parts: list[tuple[MotionIR, str]], *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``base`` with the subtree of each ``(motion, joint)`` taken from that motion
    (later parts win where subtrees nest)."""
    motions = [base] + [m for m, _ in parts]
    _same_skeleton(motions)
    skeleton = base.skeleton
    owner = np.zeros(len(skeleton.dofs), dtype=np.int64)
    for k, (_, joint) in enumerate(parts, start=1):
        owner[subtree_dofs(skeleton, joint)] = k
    duration = max(m.duration for m in motions)
    loop = all(m.loop for m in motions) and len({m.duration for m in motions}) == 1
    used = [k for k in range(len(motions)) if np.any(owner == k)]

    def evaluate(t):
        out = np.empty((len(t), len(skeleton.dofs)))
        for k in used:
            cols = owner == k
            out[:, cols] = motions[k].values_at(t)[:, cols]
        return out

    def trace(t):
        return [entry for k in used for entry in _trace(motions[k], t)]

    by_dof = {}
    for k in used:
        for dof, tm in dof_times(motions[k]).items():
            if owner[dof] == k:
                by_dof[dof] = tm
    return _composed(name or f"{base.name}_masked", "mask", motions, skeleton, duration, loop, span or base.span, evaluate, trace, by_dof, {"joints": [j for _, j in parts]})


def _warp(a: MotionIR, operation: str, duration: float, loop: bool, to_source, times_by_dof, name: str, span, options=None) -> ComposedMotionIR:
    """A time warp: the result at t is ``a`` at to_source(t)."""

    def evaluate(t):
        return a.values_at(to_source(t))

    def trace(t):
        return _trace(a, to_source(t))

    return _composed(name or f"{a.name}_{operation}", operation, (a,), a.skeleton, duration, loop, span or a.span, evaluate, trace, times_by_dof, options)


def speed(a: MotionIR, factor: float, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a`` played ``factor`` times as fast (duration / factor)."""
    factor = float(factor)
    if not factor > 0.0:
        raise CompositionError(f"a speed factor must be positive, not {factor:g}")
    by_dof = {d: t / factor for d, t in dof_times(a).items()}
    return _warp(a, "speed", a.duration / factor, a.loop, lambda t: t * factor, by_dof, name, span, {"factor": factor})


def reverse(a: MotionIR, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a`` backwards: the result at t is a at duration − t."""
    d = a.duration
    by_dof = {dof: np.concatenate([d - t, [0.0, d]]) for dof, t in dof_times(a).items()}
    return _warp(a, "reverse", d, a.loop, lambda t: d - t, by_dof, name, span)


def trim(a: MotionIR, start: float, end: float, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """The part of ``a`` from ``start`` to ``end`` s (a ``once`` motion); a loop may be
    trimmed across several of its cycles."""
    start, end = float(start), float(end)
    if not (0.0 <= start <= end) or (not a.loop and end > a.duration + 1e-12):
        raise CompositionError(f"cannot trim {start:g} s to {end:g} s out of a {a.duration:g} s motion")
    by_dof = {}
    for dof, t in dof_times(a).items():
        inside = _periodic_copies(t, a.duration, start, end) if a.loop else t[(t >= start) & (t <= end)]
        by_dof[dof] = np.concatenate([inside - start, [0.0, end - start]])
    return _warp(a, "trim", end - start, False, lambda t: t + start, by_dof, name, span, {"start": start, "end": end})


def offset(a: MotionIR, shift: float, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a`` shifted ``shift`` s later: the result at t is a at t − shift. A loop keeps
    its duration (a phase shift); a ``once`` motion holds its first pose for ``shift``
    seconds first (shift ≥ 0)."""
    shift = float(shift)
    d = a.duration
    if a.loop:
        by_dof = {dof: np.concatenate([sampling.fold_times(t + shift, d), [0.0, d]]) for dof, t in dof_times(a).items()}
        return _warp(a, "offset", d, True, lambda t: t - shift, by_dof, name, span, {"shift": shift})
    if shift < 0.0:
        raise CompositionError(f"a motion that does not loop can only be offset later, not by {shift:g} s (trim it instead)")
    by_dof = {dof: np.concatenate([t + shift, [0.0]]) for dof, t in dof_times(a).items()}
    return _warp(a, "offset", d + shift, False, lambda t: t - shift, by_dof, name, span, {"shift": shift})


def mirror_map(skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(source (D,), sign (D,)): the mirrored pose is sign · q[source]. A pair made by
    ``mirror`` swaps values (equal values are mirror images by construction); a joint
    on the midline keeps its DOF with the sign of the reflection x → −x on its world
    rest axis. Raises :class:`CompositionError` for a DOF that has no mirror image."""
    names = skeleton.joint_names
    partner = {j: j for j in range(len(names))}
    for joint in skeleton.joints:
        if joint.mirror_of is not None and joint.mirror_of in names:
            other = skeleton.joint_index(joint.mirror_of)
            partner[joint.index], partner[other] = other, joint.index
    rest = skeleton.rest_pose().rotations[0]
    source = np.arange(len(skeleton.dofs))
    sign = np.ones(len(skeleton.dofs))
    reflect = np.array([-1.0, 1.0, 1.0])
    for joint in skeleton.joints:
        other = partner[joint.index]
        if other != joint.index:
            mate = skeleton.joints[other]
            for k, d in enumerate(joint.dofs):
                source[d] = mate.dofs[k]
            continue
        for d in joint.dofs:
            w = rest[joint.index] @ skeleton.dof_axis[d]
            image = reflect * w * (-1.0 if skeleton.dofs[d].kind == "rotation" else 1.0)
            s = float(image @ w)
            if abs(abs(s) - 1.0) > 1e-9:
                raise CompositionError(f"`{skeleton.dof_names[d]}` has no mirror image: its axis is neither along nor across the mirror plane")
            sign[d] = np.sign(s)
    return source, sign


def mirror(a: MotionIR, *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a`` reflected left ↔ right (see :func:`mirror_map`)."""
    source, sign = mirror_map(a.skeleton)

    def evaluate(t):
        return a.values_at(t)[:, source] * sign

    def trace(t):
        return _trace(a, t)

    inverse = np.empty_like(source)
    inverse[source] = np.arange(len(source))
    by_dof = {int(inverse[d]): t for d, t in dof_times(a).items()}
    return _composed(name or f"{a.name}_mirrored", "mirror", (a,), a.skeleton, a.duration, a.loop, span or a.span, evaluate, trace, by_dof)


# ---------------------------------------------------------------------- retargeting


def _root_height(skeleton) -> float:
    """The root's height at rest (m): what the root's translation is scaled by."""
    return float(skeleton.forward(np.zeros((1, len(skeleton.dofs))), rotations=False).positions[0, 0, 1])


def retarget(a: MotionIR, skeleton, joints: dict[str, str], *, name: str = "", span: Span | None = None) -> ComposedMotionIR:
    """``a`` moved onto ``skeleton`` by ``joints`` (target joint → source joint).

    Each mapped joint takes its source's rotation, as a rotation: copied where both
    have the same rotation axes in the same order, decomposed into the target's DOFs
    where the target's are three orthogonal axes (another Euler order), and otherwise
    axis by axis (the source angle about the same axis; none: 0). The joints' rest frames
    are taken to agree (H-Anim: all parallel to the world at rest). Translations follow
    the DOF of the same axis, scaled by the ratio of the roots' rest heights (so a
    shorter figure's pelvis moves proportionally less). Unmapped DOFs stay at rest."""
    source = a.skeleton
    scale = _root_height(skeleton) / _root_height(source) if _root_height(source) > 0 else 1.0
    plans = []  # (mode, target dofs, source dofs, target axes, source axes, factor)
    by_dof: dict[int, np.ndarray] = {}
    times = dof_times(a)
    for target_name, source_name in joints.items():  # a loop over joints, not frames
        tj, sj = skeleton.joint_index(target_name), source.joint_index(source_name)
        for kind in ("rotation", "translation"):
            t_dofs = [d for d in skeleton.joints[tj].dofs if skeleton.dof_kind[d] == kind]
            s_dofs = [d for d in source.joints[sj].dofs if source.dof_kind[d] == kind]
            if not t_dofs or not s_dofs:
                continue
            t_axes, s_axes = np.array(skeleton.dof_axis[t_dofs]), np.array(source.dof_axis[s_dofs])
            union = np.unique(np.concatenate([times.get(d, np.zeros(0)) for d in s_dofs] + [np.zeros(0)]))
            for d in t_dofs:
                by_dof[d] = union
            same = t_axes.shape == s_axes.shape and np.allclose(t_axes, s_axes)
            ball = len(t_dofs) == 3 and np.allclose(t_axes @ t_axes.T, np.eye(3), atol=1e-12)
            if kind == "rotation" and not same and ball:
                plans.append(("euler", np.array(t_dofs), np.array(s_dofs), t_axes, s_axes, 1.0))
                continue
            factor = 1.0 if kind == "rotation" else scale
            pairs = [(t, s) for t, ta in zip(t_dofs, t_axes) for s, sa in zip(s_dofs, s_axes) if np.allclose(ta, sa)]
            if pairs:
                plans.append(("copy", np.array([t for t, _ in pairs]), np.array([s for _, s in pairs]), None, None, factor))
    limits = np.array(skeleton.dof_limits)

    def evaluate(t):
        q = a.values_at(t)
        out = np.zeros((len(q), len(skeleton.dofs)))
        for mode, t_dofs, s_dofs, t_axes, s_axes, factor in plans:
            if mode == "copy":
                out[:, t_dofs] = q[:, s_dofs] * factor
            else:
                turned = rot.dof_rotation(s_axes, q[:, s_dofs])
                out[:, t_dofs] = rot.euler_from_matrix(turned, t_axes, limits[t_dofs], np.zeros((len(q), 3)))
        return out

    def trace(t):
        return _trace(a, t)

    options = {"joints": dict(joints), "scale": scale}
    return _composed(name or f"{a.name}_retargeted", "retarget", (a,), skeleton, a.duration, a.loop, span or a.span, evaluate, trace, by_dof, options)


# ---------------------------------------------------------------------- lowering


def lower_composition(motion, lower, skeleton=None, solve=None) -> ComposedMotionIR:
    """Lower a checked composed motion (``motion.composition``, see
    :class:`vhdsl.semantic.model.Composition`) with ``lower``, which turns a checked
    operand :class:`~vhdsl.semantic.model.Motion` into its ``MotionIR`` (so that each
    operand is lowered once). The result carries the motion's name and span.
    ``skeleton(name)`` gives a lowered skeleton (a retarget's target) and
    ``solve(motion, constraints, span)`` solves the constraints a retarget carries over
    (:func:`vhdsl.ir.displacement.solve`, its diagnostics kept by the caller)."""

    def build(node, top: bool):
        if node.operation == "motion":
            return lower(node.motion)
        operands = [build(o, False) for o in node.operands]
        name = motion.name if top else ""
        span = motion.span if top else node.span
        o = node.options
        kind = node.operation
        if kind == "sequence":
            return sequence(operands[0], operands[1], crossfade=o["crossfade"], carry=o["carry"], name=name, span=span)
        if kind == "repeat":
            return repeat(operands[0], o["count"], stride=o["stride"], carry=o["carry"], name=name, span=span)
        if kind == "blend":
            return blend(operands, o["weights"], name=name, span=span)
        if kind == "layer":
            return layer(operands[0], operands[1], weight=o["weight"], reference=o["relative"], name=name, span=span)
        if kind == "mask":
            return mask(operands[0], list(zip(operands[1:], o["joints"])), name=name, span=span)
        if kind == "speed":
            return speed(operands[0], o["factor"], name=name, span=span)
        if kind == "reverse":
            return reverse(operands[0], name=name, span=span)
        if kind == "trim":
            return trim(operands[0], o["start"], o["end"], name=name, span=span)
        if kind == "offset":
            return offset(operands[0], o["shift"], name=name, span=span)
        if kind == "mirror":
            return mirror(operands[0], name=name, span=span)
        if kind == "retarget":
            moved = retarget(operands[0], skeleton(motion.skeleton.name), o["joints"], name=name, span=span)
            if o["constraints"] and solve is not None:
                return solve(moved, o["constraints"], node.span)
            return moved
        raise CompositionError(f"unknown operation {kind!r}")

    result = build(motion.composition, True)
    if not isinstance(result, ComposedMotionIR):  # `from walk`: the same motion under a new name
        result = speed(result, 1.0, name=motion.name, span=motion.span)
    # The motion keeps its declaration's span (as a written motion does); the
    # expression's own span is what diagnostics about the operation point at.
    return dataclasses.replace(result, expression=motion.composition.span)
