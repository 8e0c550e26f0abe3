"""The motion IR: a checked :class:`~vhdsl.semantic.model.Motion` lowered to per-DOF
key tracks that sample to (N, D) pose arrays at any times.

Semantics (decided by the language):

* Each key sets some DOFs. A DOF's *track* is the keys that set it; between and
  around them it is interpolated from those keys alone. A DOF no key sets stays 0
  (the rest pose).
* ``once``: t is clamped to [0, duration]. ``loop``: t maps to t mod duration, the
  track is periodic (the value at the duration is the value at 0), and after a
  track's last key it interpolates towards its first key one period later.
* A frame table (``rate``, ``channels``, ``frames``) is a track of every channel with a
  key per row at k / rate; it resamples to any times with the motion's interpolation.
* ``step`` / ``linear`` / ``bspline`` act per DOF (see :mod:`vhdsl.ir.sampling`; the
  B-spline **interpolates** the keys).
* ``slerp`` acts per joint. A joint with 2–3 rotation DOFs interpolates its composed
  orientation Π Rot(a_k, q_k): its key times are the union of its rotation DOFs' key
  times, a DOF missing at one of them is filled from its own (linear) track, the
  orientations at those times are slerped (shorter arc), and each sample is turned
  back into the DOFs in written order (:func:`~vhdsl.ir.rotations.euler_from_matrix`,
  which works for any signed permutation of x, y, z — mirrored joints — keeps to the
  DOF limits when an equivalent angle set allows it, and stays near the linearly
  interpolated angles so the result is continuous). Translations and joints with one
  rotation DOF interpolate linearly.

Velocities q̇ of a sample are central differences of the interpolant (h = 1e-6 s),
one-sided at the ends of a ``once`` motion; for a slerped joint they come from the
orientation's angular velocity instead, so that a switch between equivalent angle sets
(to stay inside the limits) does not show up as a spike.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from vhdsl.ir import rotations as rot
from vhdsl.ir import sampling
from vhdsl.ir.skeleton import SkeletonIR
from vhdsl.source import Span

if TYPE_CHECKING:  # the semantic model is read, never imported at run time: importing
    # vhdsl.semantic would load the parser, which the IR must not depend on
    from vhdsl.ir.kinematics import ForwardResult
    from vhdsl.semantic import model as sem

VELOCITY_STEP = 1e-6  # s; central differences of a C² curve: error ~ h² · q''' ≈ 1e-12


@dataclass(frozen=True)
class KeyIR:
    """One key: ``time`` s (cycle fractions already scaled by the duration);
    ``values`` "joint.dof" -> SI value; ``span`` the key; ``spans`` per assignment."""

    time: float
    values: dict[str, float]
    span: Span
    spans: dict[str, Span]


class KeyIRs(Sequence):
    """A motion's keys (:class:`KeyIR`) over a semantic :class:`KeyList` of checked
    keys, each built when asked for: a big motion's sampling reads its tracks'
    arrays, never its keys one by one. ``times`` (K,) s, in key order."""

    def __init__(self, keys):
        self.source = keys
        self.times = keys.times

    def __len__(self) -> int:
        return len(self.source)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self[i] for i in range(*index.indices(len(self))))
        k = self.source[index]
        return KeyIR(float(k.time), dict(k.values), k.span, dict(k.spans))

    def __iter__(self):
        for k in self.source:
            yield KeyIR(float(k.time), dict(k.values), k.span, dict(k.spans))

    def __eq__(self, other) -> bool:
        if isinstance(other, (KeyIRs, tuple, list)):
            return tuple(self) == tuple(other)
        return NotImplemented

    __hash__ = None

    def span(self, index: int) -> Span:
        return self.source.span(index)

    def spans_at(self, times: np.ndarray, loop: bool, duration: float) -> "KeySpans":
        """The span of the key at each time (None where no key is), the first key
        at a (folded) time being the one kept."""
        folded = sampling.fold_times(self.times, duration) if loop else self.times
        unique, first = np.unique(folded, return_index=True)
        times = np.asarray(times, dtype=float)
        at = np.clip(np.searchsorted(unique, times), 0, max(len(unique) - 1, 0))
        hit = unique[at] == times if len(unique) else np.zeros(len(times), dtype=bool)
        return KeySpans(self, np.where(hit, first[at] if len(unique) else -1, -1))


class KeySpans(Sequence):
    """The source span of each key of a track (None where none is), from the keys'
    indices ``index`` (-1: none), each span made when asked for."""

    def __init__(self, keys: KeyIRs, index: np.ndarray):
        self.keys, self.index = keys, index

    def __len__(self) -> int:
        return len(self.index)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        k = int(self.index[i])
        return self.keys.span(k) if k >= 0 else None

    def __eq__(self, other) -> bool:
        if isinstance(other, (KeySpans, tuple, list)):
            return tuple(self) == tuple(other)
        return NotImplemented

    __hash__ = None


@dataclass(frozen=True)
class Track:
    """Keys shared by several DOFs: ``dofs`` (m,) indices into the skeleton's DOFs,
    ``times`` (K,) increasing s (folded into [0, duration) for a loop), ``values``
    (K, m) SI, ``second`` (K, m) the spline's second derivatives (bspline only), and
    ``spans`` (K,) the source of each key (a frame table's span for every row; a
    :class:`KeySpans` for keys lowered from columns)."""

    dofs: np.ndarray
    times: np.ndarray
    values: np.ndarray
    second: np.ndarray | None = None
    spans: tuple = ()


@dataclass(frozen=True)
class SlerpJoint:
    """A joint interpolated by orientation: ``dofs`` (2 or 3,) its rotation DOFs in
    order, ``axes`` (k, 3), ``limits`` (k, 2), ``times`` (K,) the union of their key
    times, ``angles`` (K, k) the DOF values there, ``quaternions`` (K, 4), ``spans``
    (K,) the key each time comes from. Three DOFs only: ``principal`` (K,) whether
    each key's angles lie on the branch with cos q2 ≥ 0, and ``switch`` (I,) for every
    interval the sampler brackets (K − 1, or K + 1 for a loop, whose first and last
    wrap around) the fraction at which the angles move to the next key's branch
    (+inf when both keys share one)."""

    joint: int
    dofs: np.ndarray
    axes: np.ndarray
    limits: np.ndarray
    times: np.ndarray
    angles: np.ndarray
    quaternions: np.ndarray
    spans: tuple = ()
    principal: np.ndarray | None = None
    switch: np.ndarray | None = None


@dataclass(frozen=True)
class MotionSample:
    """``times`` (N,) s as asked (before looping/clamping); ``values`` (N, D) one
    column per ``dof_names`` entry, SI; ``velocities`` (N, D) per second, or None."""

    times: np.ndarray
    values: np.ndarray
    dof_names: list[str]
    velocities: np.ndarray | None = None

    def forward(self, skeleton: SkeletonIR) -> ForwardResult:
        """Forward kinematics of these poses (with velocities when sampled)."""
        return skeleton.forward(self.values, self.velocities)


@dataclass(frozen=True, eq=False)
class MotionIR:
    """A motion ready to sample. ``skeleton`` the lowered skeleton it drives;
    ``duration`` s (> 0 except for a one-row frame table); ``loop``; ``interpolation``
    "step" | "linear" | "slerp" | "bspline"; ``keys`` the keys (a tuple of
    :class:`KeyIR`, or :class:`KeyIRs` for keys checked as columns; None for a frame
    table, which keeps ``rate`` Hz and ``channels``); ``tracks`` / ``slerp_joints`` the
    lowered form that :meth:`sample` evaluates."""

    name: str
    skeleton: SkeletonIR
    duration: float
    loop: bool
    interpolation: str
    span: Span
    tracks: tuple[Track, ...]
    slerp_joints: tuple[SlerpJoint, ...]
    keys: tuple[KeyIR, ...] | KeyIRs | None = None
    rate: float | None = None
    channels: tuple[str, ...] | None = None
    frames_span: Span | None = None

    @property
    def skeleton_name(self) -> str:
        return self.skeleton.name

    @property
    def dof_names(self) -> list[str]:
        return self.skeleton.dof_names

    def key_times(self) -> np.ndarray:
        """The motion's own sample times: its key times, or a frame table's rows."""
        if isinstance(self.keys, KeyIRs):
            return np.unique(self.keys.times)
        if self.keys is not None:
            return np.array(sorted({k.time for k in self.keys}), dtype=float)
        n = int(round(self.duration * self.rate)) + 1
        return np.arange(n) / self.rate

    def times_at(self, fps: float) -> np.ndarray:
        """0, 1/fps, 2/fps, … up to and including the duration when it falls on a step."""
        if not fps > 0:
            raise ValueError(f"fps must be positive, not {fps}")
        n = int(np.floor(self.duration * fps + 1e-9)) + 1
        return np.arange(n) / fps

    def sample(self, times=None, fps: float | None = None, *, velocities: bool = False) -> MotionSample:
        """Poses at ``times`` (s, any shape flattened to (N,)), or every 1/``fps`` s
        over [0, duration], or (neither given) at the motion's own key/frame times."""
        if times is not None and fps is not None:
            raise ValueError("give times or fps, not both")
        if times is not None:
            t = np.atleast_1d(np.asarray(times, dtype=float)).ravel()
        elif fps is not None:
            t = self.times_at(fps)
        else:
            t = self.key_times()
        values = self.values_at(t)
        rates = self._rates(t, values) if velocities else None
        return MotionSample(t, values, self.dof_names, rates)

    def _rates(self, t: np.ndarray, values: np.ndarray) -> np.ndarray:
        """q̇ (N, D) by central differences (one-sided at the ends of a once motion)."""
        h = VELOCITY_STEP
        if self.loop:
            lo, hi = t - h, t + h
        else:
            lo = np.clip(t - h, 0.0, self.duration)
            hi = np.clip(t + h, 0.0, self.duration)
        span = np.where(hi > lo, hi - lo, 1.0)
        before, after = self.values_at(lo), self.values_at(hi)
        rates = (after - before) / span[:, None]
        for joint in self.slerp_joints:
            # A slerped joint's angles may switch between equivalent sets (to stay in
            # the limits) or wrap by 2π where the orientation moves smoothly, so its
            # rates come from the orientation: ω = Rᵀ Ṙ in the joint frame, solved for
            # q̇ through the angles' Jacobian (least squares: exact off gimbal lock).
            axes = joint.axes
            r_lo = rot.dof_rotation(axes, before[:, joint.dofs])
            r_hi = rot.dof_rotation(axes, after[:, joint.dofs])
            here = values[:, joint.dofs]
            skew = np.swapaxes(rot.dof_rotation(axes, here), -1, -2) @ ((r_hi - r_lo) / span[:, None, None])
            omega = 0.5 * np.stack([skew[:, 2, 1] - skew[:, 1, 2], skew[:, 0, 2] - skew[:, 2, 0], skew[:, 1, 0] - skew[:, 0, 1]], axis=-1)
            jac = _angle_jacobian(axes, here)
            # Least squares through the normal equations, damped by 1e-12 so that gimbal
            # lock (a singular JᵀJ) still gives the smallest-norm rates; batched solves
            # are ~20x cheaper than a batched pinv.
            normal = np.einsum("nci,ncj->nij", jac, jac) + 1e-12 * np.eye(len(joint.dofs))
            rates[:, joint.dofs] = np.linalg.solve(normal, np.einsum("nci,nc->ni", jac, omega)[..., None])[..., 0]
        if not self.loop:
            # Past the ends the pose is held: it does not move.
            rates[(t < 0.0) | (t > self.duration)] = 0.0
        return rates

    def values_at(self, t: np.ndarray) -> np.ndarray:
        """(N, D) poses at absolute times ``t`` (looped or clamped here)."""
        t = sampling.motion_time(np.asarray(t, dtype=float).ravel(), self.duration, self.loop)
        out = np.zeros((len(t), len(self.skeleton.dofs)))
        kind = self.interpolation
        for track in self.tracks:  # one per group of DOFs sharing key times
            if kind == "step":
                out[:, track.dofs] = sampling.sample_step(track.times, track.values, t, self.loop, self.duration)
            elif kind == "bspline":
                out[:, track.dofs] = sampling.sample_spline(track.times, track.values, track.second, t, self.loop, self.duration)
            else:
                out[:, track.dofs] = sampling.sample_linear(track.times, track.values, t, self.loop, self.duration)
        for joint in self.slerp_joints:
            out[:, joint.dofs] = _sample_slerp(joint, t, self.loop, self.duration)
        return out


def _sample_slerp(joint: SlerpJoint, t: np.ndarray, loop: bool, period: float) -> np.ndarray:
    times, quats, angles = joint.times, joint.quaternions, joint.angles
    if len(times) == 1:
        return np.broadcast_to(angles[0], (len(t), len(joint.dofs))).copy()
    if loop:
        times, quats = sampling._extended(times, quats, period)
        _, angles = sampling._extended(joint.times, angles, period)
    i, u = sampling.locate(times, t)
    matrices = rot.quaternion_to_matrix(rot.slerp(quats[i], quats[i + 1], u))
    # The linear interpolation of the angles picks the 2π shifts that continue the
    # keys (and agree with them exactly at the keys).
    reference = angles[i] * (1.0 - u[:, None]) + angles[i + 1] * u[:, None]
    if len(joint.dofs) == 3:
        # The branch continues the interval's first key up to the switch point, then
        # the next key's (a jump only where the two keys' branches differ, placed
        # where it is smallest); the limits may still override it.
        principal = joint.principal
        if loop:
            principal = np.concatenate([principal[-1:], principal, principal[:1]])
        prefer = np.where(u < joint.switch[i], principal[i], principal[i + 1])
        return rot.euler_from_matrix(matrices, joint.axes, joint.limits, reference, prefer)
    return rot.two_axis_from_matrix(matrices, joint.axes, joint.limits, reference)


def _branch_switches(quaternions: np.ndarray, principal: np.ndarray, axes: np.ndarray, loop: bool, period: float, times: np.ndarray):
    """SlerpJoint.switch: per sampled interval, where to change branch (see there)."""
    if len(quaternions) < 2:
        return np.zeros(0)
    if loop:
        _, quaternions = sampling._extended(times, quaternions, period)
        principal = np.concatenate([principal[-1:], principal, principal[:1]])
    at = rot.branch_switch(quaternions[:-1], quaternions[1:], axes)
    return np.where(principal[:-1] == principal[1:], np.inf, at)


def _angle_jacobian(axes: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(N, 3, k): column k maps q̇_k to the angular velocity of Π Rot(a_m, q_m) in the
    joint's own frame: (Π_{m>k} Rot_m)ᵀ a_k."""
    n, k = angles.shape
    out = np.empty((n, 3, k))
    tail = np.broadcast_to(np.eye(3), (n, 3, 3))
    for m in range(k - 1, -1, -1):  # a loop over the joint's DOFs, not over frames
        out[:, :, m] = np.swapaxes(tail, -1, -2) @ axes[m]
        tail = rot.axis_angle_matrix(axes[m], angles[:, m]) @ tail
    return out


def _orthonormal(axes: np.ndarray) -> bool:
    return bool(np.allclose(axes @ axes.T, np.eye(len(axes)), atol=1e-12))



def key_times_by_dof(motion) -> dict[int, list[np.ndarray]]:
    """DOF index -> the key-time arrays (s) of every track and slerp joint that moves
    it, in the IR's order: what the back ends and the motion algebra both read."""
    out: dict[int, list[np.ndarray]] = {}
    for track in motion.tracks:
        for d in np.asarray(track.dofs).tolist():
            out.setdefault(d, []).append(np.asarray(track.times, dtype=float))
    for joint in motion.slerp_joints:
        for d in np.asarray(joint.dofs).tolist():
            out.setdefault(d, []).append(np.asarray(joint.times, dtype=float))
    return out


def lower_motion(motion: sem.Motion, skeleton: SkeletonIR) -> MotionIR:
    """Lower a checked motion onto its lowered ``skeleton`` (the same skeleton,
    lowered with :func:`~vhdsl.ir.skeleton.lower_skeleton`)."""
    duration = float(motion.duration)
    loop = bool(motion.loop) and duration > 0.0
    per_dof: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    keys = None
    channels = None
    if motion.keys is not None and hasattr(motion.keys, "tracks"):
        # Keys checked as columns (semantic.motion.KeyList): their tracks are arrays
        # already, and each KeyIR is only built if something asks for it.
        keys = KeyIRs(motion.keys)
        for name, (times, values) in motion.keys.tracks().items():
            per_dof[skeleton.dof_index(name)] = (times, values[:, None])
    elif motion.keys is not None:
        keys = tuple(KeyIR(float(k.time), dict(k.values), k.span, dict(k.spans)) for k in motion.keys)
        collected: dict[int, tuple[list[float], list[float]]] = {}
        for key in motion.keys:
            for name, value in key.values.items():
                times, values = collected.setdefault(skeleton.dof_index(name), ([], []))
                times.append(float(key.time))
                values.append(float(value))
        for d, (times, values) in collected.items():
            per_dof[d] = (np.array(times), np.array(values)[:, None])
    else:
        channels = tuple(motion.channels)
        frames = np.asarray(motion.frames, dtype=float)
        times = np.arange(frames.shape[0]) / float(motion.rate)
        for c, name in enumerate(channels):
            per_dof[skeleton.dof_index(name)] = (times, frames[:, c : c + 1])
    if loop:
        per_dof = {d: sampling.periodic_keys(t, v, duration) for d, (t, v) in per_dof.items()}

    def spans_at(times: np.ndarray) -> tuple:
        """The source of the key at each (folded) time: keys have distinct times."""
        if keys is None:
            return (motion.frames_span,) * len(times)
        if isinstance(keys, KeyIRs):
            return keys.spans_at(times, loop, duration)
        key_times = [k.time for k in keys]
        folded = sampling.fold_times(key_times, duration).tolist() if loop else key_times
        by_time: dict[float, Span] = {}
        for when, key in zip(folded, keys):  # the first key at a folded time is the one kept
            by_time.setdefault(when, key.span)
        return tuple(by_time.get(float(t)) for t in times)

    slerp_joints: list[SlerpJoint] = []
    handled: set[int] = set()
    if motion.interpolation == "slerp":
        for joint in skeleton.joints:
            dofs = [d for d in joint.dofs if skeleton.dofs[d].kind == "rotation"]
            axes = skeleton.dof_axis[dofs] if dofs else None
            if len(dofs) < 2 or not any(d in per_dof for d in dofs) or not _orthonormal(axes):
                continue
            times = np.unique(np.concatenate([per_dof[d][0] for d in dofs if d in per_dof]))
            angles = np.zeros((len(times), len(dofs)))
            for k, d in enumerate(dofs):
                if d in per_dof:
                    angles[:, k] = sampling.sample_linear(per_dof[d][0], per_dof[d][1], times, loop, duration)[:, 0]
            quaternions = rot.matrix_to_quaternion(rot.dof_rotation(axes, angles))
            principal = switch = None
            if len(dofs) == 3:
                principal = np.cos(angles[:, 1]) >= 0.0
                switch = _branch_switches(quaternions, principal, np.array(axes), loop, duration, times)
            slerp_joints.append(
                SlerpJoint(
                    joint.index,
                    np.array(dofs),
                    np.array(axes),
                    np.array(skeleton.dof_limits[dofs]),
                    times,
                    angles,
                    quaternions,
                    spans_at(times),
                    principal,
                    switch,
                )
            )
            handled.update(dofs)

    # Group the other DOFs by identical key times: one searchsorted per group.
    groups: dict[bytes, list[int]] = {}
    for d in sorted(per_dof):
        if d not in handled:
            groups.setdefault(per_dof[d][0].tobytes(), []).append(d)
    tracks: list[Track] = []
    for members in groups.values():
        times = per_dof[members[0]][0]
        values = np.concatenate([per_dof[d][1] for d in members], axis=1)
        second = None
        if motion.interpolation == "bspline":
            second = sampling.spline_second_derivatives(times, values, loop, duration)
        tracks.append(Track(np.array(members), times, values, second, spans_at(times)))
    return MotionIR(
        motion.name,
        skeleton,
        duration,
        loop,
        motion.interpolation,
        motion.span,
        tuple(tracks),
        tuple(slerp_joints),
        keys,
        float(motion.rate) if motion.rate is not None else None,
        channels,
        motion.frames_span,
    )
