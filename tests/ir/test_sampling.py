"""Motion sampling: every interpolation kind, looping and clamping, cycle fractions,
dense tables, and the slerp / Euler decomposition machinery."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from tests.ir.support import compile_text, rodrigues
from vhdsl.ir import rotations as rot
from vhdsl.ir import sampling

SKELETON = """
skeleton S {
  joint root root { dof tx, ty, rx, ry, rz }
  joint l_arm of root { at (0.2, 0, 0) m; dof rz [-90 deg, 180 deg], rx [-180 deg, 60 deg], ry [-90 deg, 90 deg] }
  joint l_hand of l_arm { at (0.3, 0, 0) m; dof rx [-80 deg, 80 deg], rz [-30 deg, 30 deg] }
  joint knee of root { at (0, -0.4, 0) m; dof rx [0 deg, 150 deg] }
  mirror l_arm
}
"""


def motion(body: str, params=None):
    model = compile_text(SKELETON + "\nmotion m of S {\n" + body + "\n}\n", params)
    return model.motion("m")


def column(m, name, times):
    return m.sample(times=times).values[:, m.skeleton.dof_index(name)]


# ---------------------------------------------------------------------------- step, linear


def test_step_holds_the_latest_key():
    m = motion("duration 4 s; once; interpolate step\nkey 1 s { knee.rx = 10 deg }\nkey 3 s { knee.rx = 30 deg }")
    t = np.array([-1, 0, 0.99, 1, 2.5, 3, 3.5, 4, 9])
    assert np.allclose(np.degrees(column(m, "knee.rx", t)), [10, 10, 10, 10, 10, 30, 30, 30, 30])
    looped = motion("duration 4 s; loop; interpolate step\nkey 1 s { knee.rx = 10 deg }\nkey 3 s { knee.rx = 30 deg }")
    # Before the cycle's first key comes the previous cycle's last key.
    assert np.allclose(np.degrees(column(looped, "knee.rx", np.array([0, 0.5, 1, 3.9, 4, 5]))), [30, 30, 10, 30, 30, 10])


def test_linear_interpolates_and_clamps_a_once_motion():
    m = motion("duration 4 s; once\nkey 1 s { knee.rx = 10 deg }\nkey 3 s { knee.rx = 50 deg }")
    t = np.array([-5, 0, 1, 1.5, 2, 3, 3.5, 4, 10])
    assert np.allclose(np.degrees(column(m, "knee.rx", t)), [10, 10, 10, 20, 30, 50, 50, 50, 50])


def test_a_looping_track_heads_for_its_first_key_one_period_later():
    m = motion("duration 4 s; loop\nkey 1 s { knee.rx = 10 deg }\nkey 3 s { knee.rx = 50 deg }")
    # From 50 deg at 3 s to 10 deg at 5 s (= 1 s of the next cycle): 30 deg at 4 s = 0 s.
    t = np.array([3, 3.5, 4, 0, 0.5, 1, 2, -1, 8, 4.5])
    assert np.allclose(np.degrees(column(m, "knee.rx", t)), [50, 40, 30, 30, 20, 10, 30, 50, 30, 20])


def test_the_value_at_the_duration_is_the_value_at_zero_for_a_loop():
    m = motion("duration 2 s; loop\nkey 0 s { knee.rx = 0 deg }\nkey 1 s { knee.rx = 90 deg }\nkey 2 s { knee.rx = 40 deg }")
    # The key at the duration is the next cycle's key at 0, which the key at 0 already sets.
    v = np.degrees(column(m, "knee.rx", np.array([0, 2, 4, 1.5, 0.5])))
    assert np.allclose(v, [0, 0, 0, 45, 45])


def test_cycle_fractions_scale_with_the_duration():
    for seconds in (2, 5):
        m = motion(f"duration {seconds} s; once\nkey 0 % {{ knee.rx = 0 deg }}\nkey 50 % {{ knee.rx = 100 deg }}\nkey 1 cycle {{ knee.rx = 0 deg }}")
        assert [k.time for k in m.keys] == [0.0, seconds / 2, seconds]
        assert np.degrees(column(m, "knee.rx", np.array([seconds / 2]))) == pytest.approx([100])


def test_each_dof_is_interpolated_from_its_own_keys_and_unset_dofs_stay_at_rest():
    m = motion(
        "duration 3 s; once\n"
        "key 0 s { knee.rx = 0 deg; root.tx = 1 m }\n"
        "key 1 s { knee.rx = 60 deg }\n"
        "key 3 s { root.tx = 2 m }"
    )
    t = np.array([0.5, 1, 2, 3])
    assert np.allclose(np.degrees(column(m, "knee.rx", t)), [30, 60, 60, 60])  # held after its last key
    assert np.allclose(column(m, "root.tx", t), [1 + 0.5 / 3, 1 + 1 / 3, 1 + 2 / 3, 2])  # not kinked at 1 s
    assert np.all(column(m, "root.ty", t) == 0.0) and np.all(column(m, "l_arm.rz", t) == 0.0)
    single = motion("duration 3 s\nkey 2 s { root.ty = 0.25 m }")
    assert np.all(column(single, "root.ty", np.array([0, 1, 2, 3])) == 0.25)


def test_sample_by_fps_by_times_and_by_default():
    m = motion("duration 1 s; once\nkey 0 s { knee.rx = 0 deg }\nkey 0.4 s { knee.rx = 40 deg }\nkey 1 s { knee.rx = 10 deg }")
    assert np.allclose(m.sample(fps=5).times, [0, 0.2, 0.4, 0.6, 0.8, 1.0])
    assert np.allclose(m.sample(fps=3).times, [0, 1 / 3, 2 / 3, 1.0])
    assert np.allclose(m.sample().times, [0, 0.4, 1.0])  # the key times
    s = m.sample(times=[[0.2, 0.4]])
    assert s.values.shape == (2, len(m.skeleton.dofs)) and s.dof_names == m.skeleton.dof_names
    with pytest.raises(ValueError):
        m.sample(times=[0], fps=10)
    with pytest.raises(ValueError):
        m.sample(fps=0)


def test_sampled_velocities_are_the_interpolants_slopes():
    m = motion("duration 2 s; once\nkey 0 s { knee.rx = 0 deg }\nkey 1 s { knee.rx = 90 deg }\nkey 2 s { knee.rx = 30 deg }")
    s = m.sample(times=np.array([-1, 0, 0.5, 1.5, 2, 3]), velocities=True)
    rate = s.velocities[:, m.skeleton.dof_index("knee.rx")]
    expected = np.radians([0, 90, 90, -60, -60, 0])  # one-sided at the ends, 0 when held
    assert np.allclose(rate, expected, atol=1e-6)
    # Through FK they give the joint velocities.
    fk = s.forward(m.skeleton)
    assert fk.has_velocities


# ---------------------------------------------------------------------------- bspline


def _keys(name: str, times, degrees):
    return "\n".join(f"key {t} s {{ {name} = {d} deg }}" for t, d in zip(times, degrees))


def test_bspline_interpolates_the_keys_exactly():
    times = [0, 0.3, 0.7, 1.6, 2.0, 2.9]
    values = [0, 40, 10, 70, 20, 55]
    for mode in ("once", "loop"):
        duration = 3.2
        m = motion(f"duration {duration} s; {mode}; interpolate bspline\n" + _keys("knee.rx", times, values))
        assert np.allclose(np.degrees(column(m, "knee.rx", np.array(times))), values, atol=1e-12)


def _derivatives(m, name, t, h=1e-4):
    """One-sided first and second differences on each side of t."""
    f = lambda x: column(m, name, np.atleast_1d(x))  # noqa: E731
    left = ((f(t) - f(t - h)) / h, (f(t) - 2 * f(t - h) + f(t - 2 * h)) / h**2)
    right = ((f(t + h) - f(t)) / h, (f(t + 2 * h) - 2 * f(t + h) + f(t)) / h**2)
    return left, right


def test_bspline_is_c2_across_every_key_including_the_wrap_of_a_loop():
    times = [0.2, 0.5, 1.1, 1.4, 2.3]
    values = [10, 60, 20, 90, 35]
    m = motion("duration 3 s; loop; interpolate bspline\n" + _keys("knee.rx", times, values))
    for t in times + [3.0]:  # 3 s is the wrap (= 0 s)
        (d1l, d2l), (d1r, d2r) = _derivatives(m, "knee.rx", t)
        assert abs(d1l[0] - d1r[0]) < 1e-2  # O(h·s'') from the one-sided differences
        assert abs(d2l[0] - d2r[0]) < 5e-2 * max(1.0, abs(d2l[0]))


def test_not_a_knot_reproduces_a_cubic_and_three_keys_a_parabola(rng):
    cubic = lambda t: 0.3 - 0.8 * t + 0.5 * t**2 + 0.2 * t**3  # noqa: E731 (radians)
    times = np.array([0.0, 0.35, 0.9, 1.2, 1.75, 2.4, 3.0])
    text = "\n".join(f"key {float(t)!r} s {{ root.tx = {float(cubic(t))!r} m }}" for t in times)
    m = motion("duration 3 s; once; interpolate bspline\n" + text)
    t = rng.uniform(0, 3, 200)
    assert np.allclose(column(m, "root.tx", t), cubic(t), atol=1e-12)
    parabola = lambda t: 1 - t + 2 * t**2  # noqa: E731
    times = [0.0, 0.8, 2.0]
    m = motion("duration 2 s; once; interpolate bspline\n" + "\n".join(f"key {x} s {{ root.tx = {parabola(x)!r} m }}" for x in times))
    assert np.allclose(column(m, "root.tx", t * 2 / 3), parabola(t * 2 / 3), atol=1e-12)
    line = motion("duration 2 s; once; interpolate bspline\nkey 0 s { root.tx = 1 m }\nkey 2 s { root.tx = 2 m }")
    assert np.allclose(column(line, "root.tx", np.array([0.5, 1.0])), [1.25, 1.5])


def test_a_periodic_spline_through_a_sine_converges_to_it():
    n = 24
    times = np.arange(n) / n * 2.0
    text = "\n".join(f"key {float(t)!r} s {{ root.tx = {math.sin(math.pi * t)!r} m }}" for t in times)
    m = motion("duration 2 s; loop; interpolate bspline\n" + text)
    t = np.linspace(0, 4, 401)
    # The error of a periodic cubic spline is O(h⁴): (π/12)⁴ · (5/384) ≈ 6e-5.
    assert np.abs(column(m, "root.tx", t) - np.sin(np.pi * t)).max() < 1e-4


def test_tridiagonal_solvers_match_dense_solves(rng):
    for n in (5, 64, 65, 1000, 4097):
        lower, upper = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        diag = 2.5 + rng.uniform(0, 1, n)  # diagonally dominant, like every spline system
        rhs = rng.normal(size=(n, 3))
        dense = np.diag(diag) + np.diag(lower[1:], -1) + np.diag(upper[:-1], 1)
        x = sampling.solve_tridiagonal(lower, diag, upper, rhs)
        assert np.allclose(dense @ x, rhs, atol=1e-12), n
        cyclic = dense.copy()
        cyclic[0, -1] += lower[0]
        cyclic[-1, 0] += upper[-1]
        y = sampling.solve_cyclic_tridiagonal(lower, diag, upper, rhs)
        assert np.allclose(cyclic @ y, rhs, atol=1e-12), n


def test_a_long_table_resamples_through_every_row_with_any_interpolation(rng):
    rows = 400  # above the dense-solve limit: the spline goes through cyclic reduction
    values = np.cumsum(rng.normal(0, 1, rows))
    table = "\n".join(repr(float(v)) for v in values)
    for kind, mode in itertools.product(("linear", "bspline", "step", "slerp"), ("once", "loop")):
        m = motion(f"{mode}; interpolate {kind}; rate 100 Hz; channels root.tx cm\nframes {{|\n{table}\n|}}")
        assert m.duration == pytest.approx((rows - 1) / 100)
        at_rows = column(m, "root.tx", np.arange(rows) / 100.0)
        expected = values / 100.0
        if mode == "loop":
            expected = expected.copy()
            expected[-1] = expected[0]  # the last row is the next cycle's first
        assert np.allclose(at_rows, expected, atol=1e-12), (kind, mode)
        between = column(m, "root.tx", np.array([0.005, 1.234]))
        if kind in ("linear", "slerp"):
            assert np.allclose(between, [(values[0] + values[1]) / 200, (values[123] * 0.6 + values[124] * 0.4) / 100])
        elif kind == "step":
            assert np.allclose(between, [values[0] / 100, values[123] / 100])
    # Resampling to another rate keeps the frame values on the shared instants.
    m = motion(f"once; rate 100 Hz; channels root.tx cm\nframes {{|\n{table}\n|}}")
    at_25 = m.sample(fps=25)
    assert np.allclose(at_25.values[:, m.skeleton.dof_index("root.tx")], values[::4] / 100.0)


# ---------------------------------------------------------------------------- slerp


def _orientation(m, joint: str, times):
    sk = m.skeleton
    j = sk.joints[sk.joint_index(joint)]
    dofs = [d for d in j.dofs if sk.dofs[d].kind == "rotation"]
    values = m.sample(times=times).values[:, dofs]
    return rot.dof_rotation(sk.dof_axis[dofs], values), values


def _reference_slerp(r0, r1, u):
    """R0 · exp(u · log(R0ᵀ R1)) via axis-angle, written independently of rotations.py."""
    rel = r0.T @ r1
    angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1) / 2)))
    axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]]) / (2 * math.sin(angle))
    return r0 @ rodrigues(axis, u * angle)


@pytest.mark.parametrize("joint", ["l_arm", "r_arm"])
def test_slerp_interpolates_the_composed_orientation(joint):
    m = motion(
        "duration 2 s; once; interpolate slerp\n"
        f"key 0 s {{ {joint}.rz = 10 deg; {joint}.rx = -30 deg; {joint}.ry = 20 deg }}\n"
        f"key 2 s {{ {joint}.rz = 120 deg; {joint}.rx = 40 deg; {joint}.ry = -50 deg }}"
    )
    ends, values = _orientation(m, joint, np.array([0.0, 2.0]))
    assert np.allclose(np.degrees(values), [[10, -30, 20], [120, 40, -50]], atol=1e-9)  # exact at the keys
    for u in (0.1, 0.25, 0.5, 0.9):
        got, _ = _orientation(m, joint, np.array([2.0 * u]))
        assert np.allclose(got[0], _reference_slerp(ends[0], ends[1], u), atol=1e-12)


SLERP_KEYS = (
    "key 0 s { l_arm.rz = 0 deg; l_arm.rx = 0 deg }\n"
    "key 1 s { l_arm.rz = RZ deg }\n"
    "key 2 s { l_arm.rx = RX deg; l_arm.ry = RY deg }\n"
    "key 2.5 s { l_arm.rz = 20 deg }"
)


def _slerp_motion(rz: float, rx: float, ry: float):
    keys = SLERP_KEYS.replace("RZ", str(rz)).replace("RX", str(rx)).replace("RY", str(ry))
    return motion("duration 3 s; loop; interpolate slerp\n" + keys)


def _angular_speed_check(m, t):
    """The joint's angular velocity from the sampled q̇ (Eq. 5 through FK) against
    finite differences of its orientation: no spikes where the angles switch sets."""
    sample = m.sample(times=t, velocities=True)
    fk = sample.forward(m.skeleton)
    h = 1e-5
    plus, minus = m.skeleton.forward(m.sample(times=t + h).values), m.skeleton.forward(m.sample(times=t - h).values)
    j = m.skeleton.joint_index("l_arm")
    rdot = (plus.rotations[:, j] - minus.rotations[:, j]) / (2 * h)
    skew = rdot @ np.swapaxes(fk.rotations[:, j], -1, -2)
    omega = 0.5 * np.stack([skew[:, 2, 1] - skew[:, 1, 2], skew[:, 0, 2] - skew[:, 2, 0], skew[:, 1, 0] - skew[:, 0, 1]], -1)
    return np.abs(fk.angular_velocities[:, j] - omega).max()


def test_slerp_fills_missing_dofs_from_their_own_tracks_and_is_continuous():
    m = _slerp_motion(60, -50, 20)
    joint = m.slerp_joints[0]
    assert list(joint.times) == [0.0, 1.0, 2.0, 2.5]
    # At 1 s l_arm.rx comes from its own track (0 at 0 s, −50 at 2 s): −25; l_arm.ry
    # has one key, so it is 20 throughout.
    k = list(joint.times).index(1.0)
    assert np.degrees(joint.angles[k]) == pytest.approx([60, -25, 20])
    t = np.linspace(0, 6, 6001)
    r, values = _orientation(m, "l_arm", t)
    step = rot.matrix_to_quaternion(r)
    dots = np.abs(np.sum(step[1:] * step[:-1], axis=1))
    assert np.arccos(np.clip(dots, -1, 1)).max() * 2 < 0.02  # orientation: no jumps
    assert np.abs(np.diff(values, axis=0)).max() < 0.05  # angles: no 2π flips, no branch switches
    assert np.allclose(values[0], values[-1], atol=1e-9)  # periodic
    lo, hi = m.skeleton.dof_limits[joint.dofs].T
    assert np.all(values >= lo - 1e-9) and np.all(values <= hi + 1e-9)
    off_keys = t[np.abs(t[:, None] - np.array([0, 1, 2, 2.5, 3, 4, 5, 5.5, 6])).min(1) > 1e-3]
    assert _angular_speed_check(m, off_keys) < 1e-5


def _violation(values, lo, hi):
    return (np.maximum(lo - values, 0) + np.maximum(values - hi, 0)).sum(-1)


def test_slerp_switches_to_the_equivalent_angles_inside_the_limits():
    """Between (150°, −60°, 60°) at 1 s and (63°, −120°, 60°) at 2 s the slerp passes
    orientations whose continuing angles would need l_arm.ry > 90° (its limit); the
    equivalent set (rz + π, π − rx, ry + π) is inside the limits, so the angles switch
    to it. Near 2.2 s neither set fits; the one less outside is kept. The
    orientation — what FK and a browser show — stays continuous, and so do the
    velocities, which come from the orientation."""
    m = _slerp_motion(150, -120, 60)
    t = np.linspace(0, 3, 3001)
    r, values = _orientation(m, "l_arm", t)
    lo, hi = m.skeleton.dof_limits[m.slerp_joints[0].dofs].T
    # Brute force over both sets and their 2π shifts: wherever one of them fits the
    # limits, the chosen one does.
    other = np.stack([values[:, 0] + np.pi, np.pi - values[:, 1], values[:, 2] + np.pi], axis=1)
    assert np.allclose(rot.dof_rotation(m.skeleton.dof_axis[m.slerp_joints[0].dofs], other), r, atol=1e-12)
    best = np.full(len(t), np.inf)
    for base in (values, other):
        for shift in itertools.product((-2, -1, 0, 1, 2), repeat=3):
            best = np.minimum(best, _violation(base + 2 * np.pi * np.array(shift), lo, hi))
    fits = best < 1e-9
    assert np.all(_violation(values[fits], lo, hi) < 1e-9)
    assert np.all(_violation(values, lo, hi) <= best + 1e-9)  # and least outside elsewhere
    assert 0.9 < fits.mean() < 1.0
    jumps = np.flatnonzero(np.abs(np.diff(values, axis=0)).max(1) > 1.0)
    assert 1 <= len(jumps) <= 3  # the switches, not a flicker
    q = rot.matrix_to_quaternion(r)
    assert np.arccos(np.clip(np.abs(np.sum(q[1:] * q[:-1], 1)), -1, 1)).max() * 2 < 0.02
    off_keys = t[np.abs(t[:, None] - np.array([0, 1, 2, 2.5, 3])).min(1) > 1e-3]
    assert _angular_speed_check(m, off_keys) < 1e-5


def test_slerp_of_a_two_dof_joint_is_exact_at_keys_and_projects_between():
    m = motion(
        "duration 1 s; once; interpolate slerp\n"
        "key 0 s { l_hand.rx = 70 deg; l_hand.rz = -25 deg }\n"
        "key 1 s { l_hand.rx = -60 deg; l_hand.rz = 28 deg }"
    )
    _, values = _orientation(m, "l_hand", np.array([0.0, 1.0]))
    assert np.allclose(np.degrees(values), [[70, -25], [-60, 28]], atol=1e-9)
    t = np.linspace(0, 1, 201)
    _, values = _orientation(m, "l_hand", t)
    assert np.abs(np.diff(values, axis=0)).max() < 0.03
    # Two DOFs reach only part of all orientations, so the slerped one is projected:
    # the second axis (z) ends up where the slerp puts it, as far as the first DOF (x)
    # can follow — its direction in the plane perpendicular to x.
    sk = m.skeleton
    hand = m.slerp_joints[0]
    quats = rot.slerp(hand.quaternions[0], hand.quaternions[1], t)
    target = rot.quaternion_to_matrix(quats) @ np.array([0.0, 0.0, 1.0])
    target[:, 0] = 0.0
    target /= np.linalg.norm(target, axis=1, keepdims=True)
    got = rot.dof_rotation(sk.dof_axis[hand.dofs], values) @ np.array([0.0, 0.0, 1.0])
    assert np.allclose(got, target, atol=1e-12)


def test_one_rotation_dof_and_translations_stay_linear_under_slerp():
    m = motion("duration 2 s; once; interpolate slerp\nkey 0 s { knee.rx = 0 deg; root.tx = 0 m }\nkey 2 s { knee.rx = 150 deg; root.tx = 1 m }")
    assert [j.joint for j in m.slerp_joints] == []
    assert np.degrees(column(m, "knee.rx", np.array([1.0]))) == pytest.approx([75])  # not the 360-150 short way
    assert column(m, "root.tx", np.array([0.5])) == pytest.approx([0.25])


# ---------------------------------------------------------------------------- decomposition


SIGNED_AXES = [np.array(p) * np.array(s)[:, None] for p in itertools.permutations(np.eye(3)) for s in itertools.product((1, -1), repeat=3)]


def test_euler_decomposition_for_every_signed_axis_triple(rng):
    angles = rng.uniform(-np.pi, np.pi, (200, 3))
    angles[:20, 1] = np.pi / 2  # gimbal lock
    angles[20:40, 1] = -np.pi / 2
    for axes in SIGNED_AXES:
        matrices = rot.dof_rotation(axes, angles)
        found = rot.euler_from_matrix(matrices, axes)
        assert np.allclose(rot.dof_rotation(axes, found), matrices, atol=1e-12)
        # With the true angles as the reference the decomposition gives them back
        # (up to 2π and away from gimbal lock, where only the sum or difference counts).
        back = rot.euler_from_matrix(matrices[40:], axes, reference=angles[40:])
        assert np.allclose(back, angles[40:], atol=1e-9)


def test_euler_decomposition_prefers_the_angle_set_inside_the_limits():
    axes = np.eye(3)
    # (a, b, c) = (170°, 20°, 30°) is also (−10°, 160°, −150°): same rotation.
    true = np.radians([[170.0, 20.0, 30.0]])
    matrix = rot.dof_rotation(axes, true)
    limits = np.radians([[-30, 180], [-90, 90], [-180, 180]])
    assert np.allclose(np.degrees(rot.euler_from_matrix(matrix, axes, limits)), [[170, 20, 30]])
    limits = np.radians([[-30, 30], [0, 170], [-180, 180]])
    assert np.allclose(np.degrees(rot.euler_from_matrix(matrix, axes, limits)), [[-10, 160, -150]])
    # When neither set fits, the one less outside (205° in all, against 305°) is kept,
    # wherever the reference is.
    limits = np.radians([[-5, 5], [-5, 5], [-5, 5]])
    for reference in (np.radians([[-12, 158, -148]]), true):
        assert np.allclose(np.degrees(rot.euler_from_matrix(matrix, axes, limits, reference)), [[170, 20, 30]])
    # Inside the limits, a caller following a path picks the branch.
    for principal, expected in ((True, [170, 20, 30]), (False, [-10, 160, -150])):
        got = rot.euler_from_matrix(matrix, axes, None, np.zeros((1, 3)), np.array([principal]))
        assert np.allclose(np.degrees(got), [expected])
    # A 2π shift into the limits: rx = −200° is written as 160°.
    shifted = rot.dof_rotation(axes, np.radians([[-200.0, 10.0, 0.0]]))
    limits = np.radians([[0, 180], [-90, 90], [-90, 90]])
    assert np.allclose(np.degrees(rot.euler_from_matrix(shifted, axes, limits)), [[160, 10, 0]])


def test_two_axis_projection_is_exact_on_reachable_orientations(rng):
    for axes in SIGNED_AXES:
        pair = axes[:2]
        angles = rng.uniform(-np.pi, np.pi, (50, 2))
        matrices = rot.dof_rotation(pair, angles)
        found = rot.two_axis_from_matrix(matrices, pair, reference=angles)
        assert np.allclose(found, angles, atol=1e-12)


def test_quaternion_helpers_round_trip(rng):
    axes = rng.normal(size=(500, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = rng.uniform(-np.pi, np.pi, 500)
    m = rot.axis_angle_matrix(axes, angles)
    q = rot.matrix_to_quaternion(m)
    assert np.all(q[:, 0] >= 0)
    assert np.allclose(rot.quaternion_to_matrix(q), m, atol=1e-14)
    assert np.allclose(rot.quaternion_to_matrix(rot.quaternion_from_axis_angle(axes, angles)), m, atol=1e-14)
    a, b = q[:250], q[250:]
    assert np.allclose(rot.quaternion_to_matrix(rot.quaternion_multiply(a, b)), m[:250] @ m[250:], atol=1e-14)
    assert np.allclose(rot.slerp(a, b, 0.0), a * np.sign(np.sum(a * a, 1))[:, None], atol=1e-14)
    s, c = rot.half_angle_sincos(np.concatenate([angles, [np.pi, -np.pi, 0.0, 20.0]]))
    x = np.concatenate([angles, [np.pi, -np.pi, 0.0, 20.0]])
    assert np.abs(s - np.sin(x)).max() < 4e-16 and np.abs(c - np.cos(x)).max() < 4e-16


def test_a_branch_change_between_keys_happens_once_where_it_is_smallest():
    """(rx, ry, rz) = (0°, 170°, 0°) has cos ry < 0, (−90°, 0°, 0°) cos ry > 0: no
    continuous choice of angles joins them along the slerp, so the angles must jump
    once — where the path comes nearest gimbal lock (|cos ry| smallest), which keeps
    the jump smallest. No limits here, so nothing else decides."""
    m = motion("duration 1 s; once; interpolate slerp\nkey 0 s { root.rx = 0 deg; root.ry = 170 deg }\nkey 1 s { root.rx = -90 deg; root.ry = 0 deg }")
    t = np.linspace(0, 1, 4001)
    s = m.sample(times=t)
    dofs = [m.skeleton.dof_index(n) for n in ("root.rx", "root.ry", "root.rz")]
    values = s.values[:, dofs]
    assert np.allclose(np.degrees(values[[0, -1]]), [[0, 170, 0], [-90, 0, 0]], atol=1e-9)
    steps = np.abs(np.diff(values, axis=0)).max(1)
    jumps = np.flatnonzero(steps > 0.1)
    assert len(jumps) == 1
    gimbal = np.argmin(np.abs(np.cos(values[:, 1])))
    assert abs(jumps[0] - gimbal) <= 1
    assert abs(rot.branch_switch(m.slerp_joints[0].quaternions[0], m.slerp_joints[0].quaternions[1], np.eye(3)) - t[gimbal]) < 1e-3


def test_table_sincos_agrees_with_numpy(rng):
    """The FK kernel's sin/cos (a table and a short polynomial): within 2.3e-16 of
    numpy on ordinary angles, exact at the table's nodes, and numpy's own values
    beyond the reduction's range, for inf and for NaN."""
    x = np.concatenate([
        rng.uniform(-np.pi, np.pi, 200_000), rng.uniform(-2999, 2999, 100_000), rng.normal(0, 1e-3, 1000),
        [0.0, -0.0, np.pi, -np.pi, np.pi / 2, 2 * np.pi, 1e-300, 5e-324],
        np.arange(-8192, 8192) * (2 * np.pi / 4096),  # the table's nodes and their neighbours
    ])
    s, c = rot.sincos(x)
    assert np.abs(s - np.sin(x)).max() <= 2.3e-16 and np.abs(c - np.cos(x)).max() <= 2.3e-16
    assert np.all(s[x == 0.0] == 0.0) and np.all(c[x == 0.0] == 1.0)
    assert np.array_equal(s[x == 1e-300], [1e-300])
    far = np.array([3000.0, 6000.0, -1e6, 1e300])
    s, c = rot.sincos(far)
    assert np.array_equal(s, np.sin(far)) and np.array_equal(c, np.cos(far))
    with np.errstate(invalid="ignore"):
        s, c = rot.sincos(np.array([np.inf, np.nan, 1.0]))
    assert np.isnan(s[:2]).all() and np.isnan(c[:2]).all() and abs(s[2] - np.sin(1.0)) <= 1.2e-16
    s, c = rot.sincos(rng.uniform(-3, 3, (4, 5, 6)))
    assert s.shape == c.shape == (4, 5, 6)


def test_isclose_gives_numpys_booleans():
    """sampling.isclose (the key folding's fast comparison) against np.isclose, on
    values at and around the tolerances, signed zeros, infinities, NaN and extremes."""
    import warnings

    from vhdsl.ir.sampling import isclose

    rng = np.random.default_rng(7)
    values = np.array([0.0, -0.0, 1.0, 1.0 + 1e-12, 1.0 + 2e-12, 1.0 - 5e-13, 2.0, 1e-12, 3e-12, 1e300, 5e-324, np.inf, -np.inf, np.nan])
    nudges = np.array([0.0, 0.0, 1e-13, -1e-13, 1e-12, -1e-12])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no numpy warning on the way
        for rtol, atol in [(0.0, 1e-12), (1e-12, 1e-12)]:
            for _ in range(2000):
                x = rng.choice(values, 6) + rng.choice(nudges, 6)
                y = rng.choice(values, 6) + rng.choice(nudges, 6)
                assert np.array_equal(isclose(x, y, rtol, atol), np.isclose(x, y, rtol=rtol, atol=atol))
                for scalar in (1.0, 2.5, float(y[0])):
                    assert np.array_equal(isclose(x, scalar, rtol, atol), np.isclose(x, scalar, rtol=rtol, atol=atol))
