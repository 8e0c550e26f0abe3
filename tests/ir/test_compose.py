"""The motion algebra in the IR (vhdsl/ir/compose.py), held to the meaning of each
operation on the real walk example and hand-written clips of the stdlib humanoid."""

from __future__ import annotations

import numpy as np
import pytest

from tests.ir.support import ROOT, compile_text
from vhdsl.ir import compose as C

CLIPS = (ROOT / "examples" / "walk.vh").read_text() + """
motion reach of Humanoid {
    duration 1.2 s; once; interpolate slerp
    key 0 s { r_shoulder.rx = 0 deg; r_shoulder.rz = 6 deg; r_elbow.rx = -20 deg; vl5.rz = 0 deg }
    key 0.7 s { r_shoulder.rx = -95 deg; r_shoulder.rz = -20 deg; r_shoulder.ry = 30 deg; r_elbow.rx = -10 deg; vl5.rz = 12 deg; r_radiocarpal.rz = 20 deg }
    key 1.2 s { r_shoulder.rx = -80 deg; r_shoulder.rz = -10 deg; r_shoulder.ry = 20 deg; r_elbow.rx = -30 deg; vl5.rz = 8 deg }
}
motion stride of Humanoid {
    duration 1 s; once; interpolate linear
    key 0 s { humanoid_root.tz = 0 m; humanoid_root.tx = 0 m; humanoid_root.ry = 0 deg; l_hip.rx = -10 deg; l_knee.rx = 20 deg }
    key 1 s { humanoid_root.tz = 0.8 m; humanoid_root.tx = 0.1 m; humanoid_root.ry = 30 deg; l_hip.rx = 10 deg; l_knee.rx = 5 deg }
}
motion breathe of Humanoid {
    duration 4 s; loop; interpolate bspline
    key 0 % { vl5.rx = 0 deg; skullbase.rx = 0 deg; l_shoulder.rz = 6 deg }
    key 50 % { vl5.rx = -3 deg; skullbase.rx = 2 deg; l_shoulder.rz = 9 deg }
    key 100 % { vl5.rx = 0 deg; skullbase.rx = 0 deg; l_shoulder.rz = 6 deg }
}
"""


@pytest.fixture(scope="module")
def clips():
    model = compile_text(CLIPS)
    return {name: model.motion(name) for name in ("walk", "reach", "stride", "breathe")}


def grid(motion, fps=240.0):
    return motion.times_at(fps)


def non_root(skeleton):
    return np.array([d for d in range(len(skeleton.dofs)) if skeleton.dofs[d].joint != 0])


def positions(motion, times):
    return motion.skeleton.forward(motion.values_at(times), rotations=False).positions


# ---------------------------------------------------------------------- sequence


def test_a_sequence_equals_its_parts_away_from_the_crossfade(clips):
    walk, reach = clips["walk"], clips["reach"]
    fade = 0.25
    seq = C.sequence(walk, reach, crossfade=fade)
    assert seq.duration == pytest.approx(walk.duration + reach.duration - fade)
    seam = walk.duration - fade
    before = np.linspace(0.0, seam, 400, endpoint=False)
    assert np.abs(seq.values_at(before) - walk.values_at(before)).max() <= 1e-12
    after = np.linspace(walk.duration + 1e-9, seq.duration, 400)
    inner = non_root(walk.skeleton)
    got, want = seq.values_at(after), reach.values_at(after - seam)
    assert np.abs(got[:, inner] - want[:, inner]).max() <= 1e-12
    # The root is carried over: same motion relative to its start, rotated and moved.
    frame = C.root_frame(walk.skeleton)
    p_seq, _ = C.root_pose(frame, got)
    p_reach, _ = C.root_pose(frame, want)
    assert np.allclose(np.diff(p_seq, axis=0), np.diff(p_reach, axis=0), atol=1e-12)


def test_joint_positions_are_continuous_through_the_seam(clips):
    walk, reach = clips["walk"], clips["reach"]
    seq = C.sequence(walk, reach, crossfade=0.3)
    own = max(np.linalg.norm(np.diff(positions(m, grid(m)), axis=0), axis=-1).max() for m in (walk, reach))
    t = grid(seq)
    steps = np.linalg.norm(np.diff(positions(seq, t), axis=0), axis=-1)
    assert steps.max() <= own
    # Without the crossfade the same seam jumps (the check can fail).
    hard = C.sequence(walk, reach)
    assert np.linalg.norm(np.diff(positions(hard, grid(hard)), axis=0), axis=-1).max() > own


def test_the_second_clip_starts_where_the_first_ended(clips):
    stride = clips["stride"]
    seq = C.sequence(stride, stride)
    frame = C.root_frame(stride.skeleton)
    end = stride.values_at(np.array([stride.duration]))
    p_end, r_end = C.root_pose(frame, end)
    p_start, r_start = C.root_pose(frame, seq.values_at(np.array([stride.duration])))
    assert np.allclose(p_start[:, [0, 2]], p_end[:, [0, 2]], atol=1e-12)
    assert np.allclose(C.heading(r_start), C.heading(r_end), atol=1e-12)
    # ... and with `carry none` it starts back at the origin.
    plain = C.sequence(stride, stride, carry="none")
    assert np.allclose(plain.values_at(np.array([stride.duration])), stride.values_at(np.array([0.0])), atol=0)
    position_only = C.sequence(stride, stride, carry="position")
    _, r = C.root_pose(frame, position_only.values_at(np.array([stride.duration])))
    assert np.allclose(C.heading(r), 0.0, atol=1e-12)


# ---------------------------------------------------------------------- repeat


def test_a_repeated_cycle_returns_to_its_pose_with_the_root_one_stride_on(clips):
    walk = clips["walk"]
    step = np.array([0.0, 0.0, 1.3])
    rep = C.repeat(walk, 4, stride=step)
    assert rep.duration == pytest.approx(4 * walk.duration)
    frame = C.root_frame(walk.skeleton)
    t = np.linspace(0.0, walk.duration, 200, endpoint=False)
    first = rep.values_at(t)
    inner = non_root(walk.skeleton)
    p0, r0 = C.root_pose(frame, first)
    for k in range(1, 4):
        later = rep.values_at(t + k * walk.duration)
        assert np.abs(later[:, inner] - first[:, inner]).max() <= 1e-12
        pk, rk = C.root_pose(frame, later)
        assert np.allclose(pk - p0, k * step, atol=1e-12)
        assert np.allclose(rk, r0, atol=1e-12)
    # The progression is spread over the cycle: no jump at a cycle boundary.
    pos = positions(rep, grid(rep))
    assert np.linalg.norm(np.diff(pos, axis=0), axis=-1).max() < 0.05


def test_a_repeat_of_a_turning_step_turns_and_advances_the_same_way_each_cycle(clips):
    stride = clips["stride"]
    rep = C.repeat(stride, 3)
    frame = C.root_frame(stride.skeleton)
    ends = rep.values_at(np.array([0.0, 1.0, 2.0, 3.0]))
    p, r = C.root_pose(frame, ends)
    yaw = C.heading(r)
    assert np.allclose(np.diff(yaw), np.radians(30.0), atol=1e-12)
    legs = np.diff(p[:, [0, 2]], axis=0)
    assert np.allclose(np.linalg.norm(legs, axis=-1), np.hypot(0.1, 0.8), atol=1e-12)
    turn = np.degrees(np.diff(np.arctan2(legs[:, 0], legs[:, 1])))
    assert np.allclose(turn, 30.0, atol=1e-9)


# ---------------------------------------------------------------------- mirror


def test_mirror_twice_is_the_identity(clips):
    for m in clips.values():
        t = grid(m, 120)
        assert np.abs(C.mirror(C.mirror(m)).values_at(t) - m.values_at(t)).max() == 0.0


def test_a_right_hand_reach_mirrors_into_a_left_hand_reach(clips):
    reach = clips["reach"]
    sk = reach.skeleton
    t = grid(reach, 60)
    original = sk.forward(reach.values_at(t), rotations=False).positions
    mirrored = sk.forward(C.mirror(reach).values_at(t), rotations=False).positions
    for name in sk.joint_names:
        other = name.replace("l_", "@").replace("r_", "l_").replace("@", "r_")
        a, b = original[:, sk.joint_index(name)], mirrored[:, sk.joint_index(other)]
        assert np.allclose(b, a * [-1.0, 1.0, 1.0], atol=1e-12), name
    # It is a left-hand reach: the left wrist goes up, the right one stays low.
    wrist = mirrored[:, sk.joint_index("l_radiocarpal")]
    assert wrist[-1, 1] > wrist[0, 1] + 0.5


# ---------------------------------------------------------------------- blend


def test_a_blend_with_weights_one_and_zero_is_the_first_motion(clips):
    walk, reach = clips["walk"], clips["reach"]
    t = np.linspace(0.0, 1.1, 300)
    assert np.abs(C.blend([walk, reach], [1.0, 0.0]).values_at(t) - walk.values_at(t)).max() <= 1e-12
    assert np.abs(C.blend([walk, reach], [0.0, 1.0]).values_at(t) - reach.values_at(t)).max() <= 1e-12
    three = C.blend([walk, reach, C.mirror(reach)], [1.0, 0.0, 0.0])
    assert np.abs(three.values_at(t) - walk.values_at(t)).max() <= 1e-12


def test_a_blend_mixes_orientations_on_the_sphere(clips):
    walk, reach = clips["walk"], clips["reach"]
    t = np.linspace(0.0, 1.1, 50)
    mix = C.blend([walk, reach], [0.7, 0.3])
    sk = walk.skeleton
    j = sk.joint_index("r_shoulder")
    rw = sk.forward(walk.values_at(t)).local_rotations[:, j]
    rr = sk.forward(reach.values_at(t)).local_rotations[:, j]
    rm = sk.forward(mix.values_at(t)).local_rotations[:, j]

    def angle(a, b):
        return np.arccos(np.clip((np.trace(np.swapaxes(a, -1, -2) @ b, axis1=-2, axis2=-1) - 1) / 2, -1, 1))

    # On the geodesic: 30 % of the way from the walk's orientation to the reach's.
    total = angle(rw, rr)
    assert np.allclose(angle(rw, rm), 0.3 * total, atol=1e-9)
    assert np.allclose(angle(rm, rr), 0.7 * total, atol=1e-9)
    # Per-Euler-angle mixing is not the same thing here (the test can tell them apart).
    q = 0.7 * walk.values_at(t) + 0.3 * reach.values_at(t)
    assert not np.allclose(angle(rw, sk.forward(q).local_rotations[:, j]), 0.3 * total, atol=1e-6)


def test_keyed_weights_move_from_one_motion_to_the_other(clips):
    walk, reach = clips["walk"], clips["reach"]
    mix = C.blend([walk, reach], [(np.array([0.0, 1.0]), np.array([1.0, 0.0])), (np.array([0.0, 1.0]), np.array([0.0, 1.0]))])
    assert np.abs(mix.values_at(np.array([0.0])) - walk.values_at(np.array([0.0]))).max() <= 1e-12
    assert np.abs(mix.values_at(np.array([1.0])) - reach.values_at(np.array([1.0]))).max() <= 1e-12
    with pytest.raises(C.CompositionError):
        C.blend([walk, reach], [0.0, 0.0]).values_at(np.array([0.5]))


# ---------------------------------------------------------------------- layer


def test_a_layer_of_a_motions_own_first_pose_is_the_identity(clips):
    walk = clips["walk"]
    first = C.trim(walk, 0.0, 0.0)  # the first pose, held
    t = grid(walk, 120)[:-1]  # the layer loops with its base: 1.1 s is 0 s again
    layered = C.layer(walk, first)
    assert np.abs(layered.values_at(t) - walk.values_at(t)).max() <= 1e-12
    # A layer adds the difference: a hinge just adds its angle.
    added = C.layer(walk, clips["breathe"], reference="rest", weight=0.5)
    d = walk.skeleton.dof_index("vl5.rx")
    assert np.allclose(added.values_at(t)[:, d], walk.values_at(t)[:, d] + 0.5 * clips["breathe"].values_at(t)[:, d], atol=1e-12)


def test_a_layer_turns_a_ball_joint_by_the_additive_rotation(clips):
    walk, reach = clips["walk"], clips["reach"]
    sk = walk.skeleton
    j = sk.joint_index("r_shoulder")
    t = np.linspace(0.0, 1.1, 40, endpoint=False)
    layered = C.layer(walk, reach, reference="first")
    r_base = sk.forward(walk.values_at(t)).local_rotations[:, j]
    r_add = sk.forward(reach.values_at(t)).local_rotations[:, j]
    r_ref = sk.forward(reach.values_at(np.zeros(len(t)))).local_rotations[:, j]
    r_out = sk.forward(layered.values_at(t)).local_rotations[:, j]
    assert np.allclose(r_out, r_base @ np.swapaxes(r_ref, -1, -2) @ r_add, atol=1e-12)


# ---------------------------------------------------------------------- mask, time warps


def test_a_mask_gives_a_subtree_to_another_motion(clips):
    walk, reach = clips["walk"], clips["reach"]
    masked = C.mask(walk, [(reach, "vl5")])
    sk = walk.skeleton
    upper = C.subtree_dofs(sk, "vl5")
    lower = np.setdiff1d(np.arange(len(sk.dofs)), upper)
    assert "r_elbow.rx" in [sk.dof_names[d] for d in upper] and "r_knee.rx" not in [sk.dof_names[d] for d in upper]
    t = np.linspace(0.0, 1.2, 100)
    assert np.array_equal(masked.values_at(t)[:, upper], reach.values_at(t)[:, upper])
    assert np.array_equal(masked.values_at(t)[:, lower], walk.values_at(t)[:, lower])


def test_time_warps(clips):
    reach = clips["reach"]
    t = np.linspace(0.0, 1.2, 97)
    fast = C.speed(reach, 1.5)
    assert fast.duration == pytest.approx(0.8)
    assert np.allclose(fast.values_at(t / 1.5), reach.values_at(t), atol=1e-12, rtol=0)
    back = C.reverse(reach)
    assert np.allclose(back.values_at(t), reach.values_at(1.2 - t), atol=1e-12, rtol=0)
    assert np.allclose(C.reverse(back).values_at(t), reach.values_at(t), atol=1e-12, rtol=0)
    part = C.trim(reach, 0.2, 0.9)
    assert part.duration == pytest.approx(0.7) and not part.loop
    assert np.allclose(part.values_at(t[t <= 0.7]), reach.values_at(t[t <= 0.7] + 0.2), atol=1e-12, rtol=0)
    late = C.offset(reach, 0.5)
    assert late.duration == pytest.approx(1.7)
    assert np.array_equal(late.values_at(np.array([0.0, 0.3])), reach.values_at(np.array([0.0, 0.0])))
    assert np.allclose(late.values_at(t + 0.5), reach.values_at(t), atol=1e-12, rtol=0)
    walk = clips["walk"]
    phase = C.offset(walk, 0.3)
    assert phase.loop and phase.duration == walk.duration
    tw = np.linspace(0.0, 3.0, 50)
    assert np.allclose(phase.values_at(tw), walk.values_at(tw - 0.3), atol=1e-12)
    across = C.trim(walk, 0.5, 2.7)  # a loop trims across its cycles
    assert np.allclose(across.values_at(np.array([2.0])), walk.values_at(np.array([2.5])), atol=1e-12)
    with pytest.raises(C.CompositionError):
        C.trim(reach, 0.5, 2.0)
    with pytest.raises(C.CompositionError):
        C.speed(reach, 0.0)


# ---------------------------------------------------------------------- lowering, tracing


def test_exact_operations_keep_the_keys_and_the_rest_add_a_grid(clips):
    reach = clips["reach"]
    key_times = np.array([0.0, 0.7, 1.2])
    fast = C.speed(reach, 2.0)
    assert np.allclose(fast.key_times(), key_times / 2)
    mirrored = C.mirror(reach)
    assert np.allclose(mirrored.key_times(), key_times)
    for track in mirrored.tracks:  # the tracks hold the exact values at their times
        assert np.array_equal(track.values, mirrored.values_at(track.times)[:, track.dofs])
    mix = C.blend([reach, mirrored])
    assert len(mix.key_times()) >= 1.2 * C.GRID_RATE


def test_each_sample_traces_back_to_its_sources(clips):
    walk, reach = clips["walk"], clips["reach"]
    seq = C.sequence(walk, reach, crossfade=0.2)
    early, fade, late = seq.sources_at([0.05, 1.0, 1.8])
    walk_keys = {k.span for k in walk.keys}
    reach_keys = {k.span for k in reach.keys}
    assert early[0] == seq.span
    assert set(early[1:]) <= walk_keys and not set(early) & reach_keys
    assert set(fade) & walk_keys and set(fade) & reach_keys
    assert set(late[1:]) <= reach_keys and late[1] == reach.keys[1].span  # 1.8 s − 0.9 s = 0.9 s: after the 0.7 s key


def test_a_long_composition_stays_vectorised(clips):
    rep = C.repeat(C.speed(clips["walk"], 0.9), 300, stride=(0.0, 0.0, 1.3))
    sample = rep.sample(fps=120, velocities=True)  # six minutes at 120 fps
    assert sample.values.shape == (int(round(rep.duration * 120)) + 1, len(rep.skeleton.dofs))
    assert np.isfinite(sample.velocities).all()
