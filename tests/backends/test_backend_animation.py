"""vhdsl.backends.animation: which joints are exact, and that the keys reproduce the IR."""

from __future__ import annotations

import numpy as np
import pytest

from tests.helpers import check_text
from vhdsl.backends.animation import animate, axis_angle, browser_interpolate, hanim_fields, rest_frames
from vhdsl.ir.model import Model

SKELETON = """
skeleton S(height = 1 m) {
    joint root root { at (0, 1, 0) m; dof tx, ty, rx, ry
        segment s0 { length 0.2 m; direction (0, -1, 0) } }
    joint hinge of root { at (0, -0.2, 0) m; orient (1, 0, 0) 20 deg; dof rz
        segment s1 { length 0.3 m; direction (1, 0, 0) } }
    joint ball of hinge { at end; dof rx, ry, rz
        segment s2 { length 0.2 m; direction (1, 0, 0) } }
}
"""


def model(motion: str) -> Model:
    program, diagnostics, sources = check_text(SKELETON + motion)
    assert program is not None, [d.message for d in diagnostics]
    return Model(program, diagnostics, sources)


def keys_of(motion_text: str, name="m", fps=None):
    mo = model(motion_text).motion(name)
    return mo, {j.name: j for j in animate(mo, fps).joints}


def world_error(mo, keys, times):
    """Max distance between FK and the pose rebuilt from browser-interpolated keys."""
    sk = mo.skeleton
    fk = sk.forward(mo.sample(times=times).values)
    loc_r = np.array(fk.local_rotations)
    loc_p = np.array(fk.local_positions)
    for jk in keys.values():
        r, p = browser_interpolate(jk.times, jk.rotations, jk.translations, times)
        if r is not None:
            loc_r[:, jk.joint] = r
        if p is not None:
            loc_p[:, jk.joint] = p
    W = np.zeros_like(loc_r)
    X = np.zeros_like(loc_p)
    for j, parent in enumerate(sk.parents):
        if parent < 0:
            W[:, j], X[:, j] = loc_r[:, j], loc_p[:, j]
        else:
            W[:, j] = W[:, parent] @ loc_r[:, j]
            X[:, j] = X[:, parent] + np.einsum("nab,nb->na", W[:, parent], loc_p[:, j])
    return float(np.linalg.norm(X - fk.positions, axis=-1).max())


def test_linear_hinge_and_translations_are_exact_with_their_own_keys():
    mo, keys = keys_of(
        """motion m of S { duration 2 s  once  interpolate linear
            key 0 s { hinge.rz = 0 deg; root.tx = 0 m }
            key 0.7 s { hinge.rz = 100 deg; root.tx = 0.3 m }
            key 2 s { hinge.rz = -30 deg; root.tx = -0.1 m } }"""
    )
    assert keys["hinge"].exact and keys["root"].exact
    assert keys["hinge"].times.tolist() == [0.0, 0.7, 2.0]
    assert keys["root"].rotations is None and keys["root"].translations is not None
    assert world_error(mo, keys, np.linspace(0, 2, 301)) < 1e-12


def test_two_euler_angles_changing_together_are_sampled_within_tolerance():
    mo, keys = keys_of(
        """motion m of S { duration 1 s  loop  interpolate linear
            key 0 s { ball.rx = 0 deg; ball.ry = 0 deg }
            key 0.5 s { ball.rx = 80 deg; ball.ry = 70 deg } }"""
    )
    assert not keys["ball"].exact
    assert len(keys["ball"].times) > 31  # at least the 30 fps grid
    assert world_error(mo, keys, np.linspace(0, 1, 1001)) < 1e-4


def test_one_euler_angle_at_a_time_stays_exact():
    mo, keys = keys_of(
        """motion m of S { duration 3 s  once  interpolate linear
            key 0 s { ball.rx = 0 deg; ball.ry = 0 deg }
            key 1 s { ball.rx = 80 deg; ball.ry = 0 deg }
            key 3 s { ball.rx = 80 deg; ball.ry = 50 deg } }"""
    )
    assert keys["ball"].exact
    assert world_error(mo, keys, np.linspace(0, 3, 301)) < 1e-12


def test_slerp_is_exact_and_big_turns_get_a_midpoint():
    mo, keys = keys_of(
        """motion m of S { duration 2 s  once  interpolate slerp
            key 0 s { hinge.rz = 0 deg; ball.rx = 0 deg; ball.rz = 0 deg }
            key 2 s { hinge.rz = 300 deg; ball.rx = 90 deg; ball.rz = 60 deg } }"""
    )
    assert keys["ball"].exact and keys["hinge"].exact
    assert len(keys["hinge"].times) > 2  # 300 deg in one interval: split so the short arc is right
    assert world_error(mo, keys, np.linspace(0, 2, 401)) < 1e-12


def test_bspline_and_step_are_sampled():
    for kind in ("bspline", "step"):
        mo, keys = keys_of(
            f"""motion m of S {{ duration 1 s  loop  interpolate {kind}
                key 0 s {{ hinge.rz = 0 deg }}
                key 0.3 s {{ hinge.rz = 40 deg }}
                key 0.6 s {{ hinge.rz = -20 deg }} }}"""
        )
        assert not keys["hinge"].exact
        assert {0.0, 0.3, 0.6} <= set(np.round(keys["hinge"].times, 12).tolist())


def test_loop_wrap_adds_an_end_key_only_when_needed():
    _, keys = keys_of(
        """motion m of S { duration 2 s  loop  interpolate linear
            key 0.5 s { hinge.rz = 10 deg }
            key 1 s { hinge.rz = 50 deg } }"""
    )
    # The IR heads from the key at 1 s back to the key at 0.5 s + 2 s: keys at 0 and 2 s.
    assert keys["hinge"].times.tolist() == [0.0, 0.5, 1.0, 2.0]
    _, keys = keys_of(
        """motion m of S { duration 2 s  loop  interpolate linear
            key 0 s { hinge.rz = 10 deg }
            key 1 s { hinge.rz = 50 deg }
            key 1.5 s { hinge.rz = 10 deg } }"""
    )
    assert keys["hinge"].times.tolist() == [0.0, 1.0, 1.5]  # held from 1.5 s on: no key at 2 s


def test_hanim_fields_are_identity_at_rest_and_reproduce_world_transforms():
    mo, keys = keys_of(
        """motion m of S { duration 1 s  once  interpolate linear
            key 0 s { root.tx = 0.1 m; root.ry = 30 deg; hinge.rz = 20 deg; ball.rx = 10 deg }
            key 1 s { root.tx = 0.2 m; root.ry = 60 deg; hinge.rz = 70 deg; ball.rx = 10 deg } }"""
    )
    sk = mo.skeleton
    Q, c = rest_frames(sk)
    rest = sk.rest_pose()
    for j in range(len(sk.joints)):
        r, t = hanim_fields(sk, j, rest.local_rotations[:, j], rest.local_positions[:, j])
        assert np.allclose(r, np.eye(3), atol=1e-12) and np.allclose(t, 0.0, atol=1e-12)
    # Build the browser's world matrices from the H-Anim fields: W = W_p T(t) T(c) R T(-c).
    fk = sk.forward(mo.sample(times=[0.37]).values)
    world = {}
    for j, parent in enumerate(sk.parents):
        r, t = hanim_fields(sk, j, fk.local_rotations[:, j], fk.local_positions[:, j])
        M = np.eye(4)
        M[:3, :3] = r[0]
        M[:3, 3] = t[0] + c[j] - r[0] @ c[j]
        world[j] = (world[parent] if parent >= 0 else np.eye(4)) @ M
        assert np.allclose(world[j][:3, :3] @ c[j] + world[j][:3, 3], fk.positions[0, j], atol=1e-12)
        assert np.allclose(world[j][:3, :3], fk.rotations[0, j] @ Q[j].T, atol=1e-12)


def test_axis_angle():
    out = axis_angle(np.stack([np.eye(3), np.diag([1.0, -1.0, -1.0])]))
    assert np.allclose(out[0], [0, 0, 1, 0])
    assert np.allclose(out[1], [1, 0, 0, np.pi])


@pytest.mark.parametrize("fps", [10.0, 60.0])
def test_fps_is_the_base_grid(fps):
    _, keys = keys_of(
        """motion m of S { duration 1 s  once  interpolate bspline
            key 0 s { hinge.rz = 0 deg }  key 1 s { hinge.rz = 1 deg } }""",
        fps=fps,
    )
    grid = np.arange(int(fps) + 1) / fps
    assert set(np.round(grid, 9)) <= set(np.round(keys["hinge"].times, 9))


@pytest.mark.parametrize("example,motion", [("walk", "walk"), ("gymnastics", "gymnastics"), ("seed_right_leg", "seed_right_leg")])
def test_local_transforms_match_forward_kinematics(example, motion):
    import vhdsl
    from tests.conftest import ROOT
    from vhdsl.backends.local import local_transforms

    mo = vhdsl.load(ROOT / "examples" / f"{example}.vh").motion(motion)
    sk = mo.skeleton
    q = mo.sample(times=np.linspace(0, mo.duration, 37)).values
    fk = sk.forward(q)
    local = local_transforms(sk, q, range(len(sk.joints)))
    for j, (r, t) in local.items():
        assert np.allclose(r, fk.local_rotations[:, j], atol=1e-12)
        assert np.allclose(t, fk.local_positions[:, j], atol=1e-12)


def test_dh_placed_joints_compile_exactly(tmp_path):
    """DH placements become (rest rotation, offset) pairs; their keys stay exact."""
    text = """skeleton Dh {
      joint base root { dof rz }
      joint j1 of base { dh a 0.4 m, alpha 90 deg, d 0.1 m, theta 10 deg; dof rz }
      joint j2 of j1 { dh a 0.3 m, alpha -30 deg, d 0.05 m; dof rz }
      joint j3 of j2 { dh a 0.2 m, theta -20 deg; dof tz } }
    motion m of Dh { duration 1 s  loop  interpolate linear
      key 0 s { base.rz = 0 deg; j1.rz = 10 deg; j2.rz = 0 deg; j3.tz = 0 m }
      key 0.5 s { base.rz = 90 deg; j1.rz = -40 deg; j2.rz = 120 deg; j3.tz = 0.1 m } }"""
    program, diagnostics, sources = check_text(text)
    assert program is not None, [d.message for d in diagnostics]
    mo = Model(program, diagnostics, sources).motion("m")
    keys = {j.name: j for j in animate(mo).joints}
    assert all(j.exact for j in keys.values())
    assert world_error(mo, keys, np.linspace(0, 1, 201)) < 1e-12


HOSTILE = """
skeleton H(height = 1 m) {
    joint base root { at (0, 1, 0) m; dof tx, rz, ty, rx
        segment b { length 0.2 m; direction (0, -1, 0) } }
    joint l_arm of base { at (0.1, 0, 0) m; orient (1, 1, 0) 35 deg; dof ry, tx, rz, rx
        segment l_a { length 0.3 m; direction (1, 0, 0) } }
    mirror l_arm
    joint link of base { dh a 0.3 m, alpha 60 deg, d 0.05 m, theta 15 deg; dof rz, tz }
}
"""


def test_local_quaternions_are_local_transforms_without_matrices():
    """Orient, dh, mirrored (negated) axes, translations before, between and after
    rotations: the quaternion path gives the matrix path's rotations and the same
    translations, for poses far from rest."""
    from types import SimpleNamespace

    from vhdsl.backends.local import local_quaternions, local_transforms
    from vhdsl.ir import rotations as rot

    program, diagnostics, sources = check_text(HOSTILE)
    assert program is not None, [d.message for d in diagnostics]
    sk = Model(program, diagnostics, sources).skeleton("H")
    q = np.random.default_rng(5).uniform(-3.0, 3.0, (200, len(sk.dofs)))
    joints = list(range(len(sk.joints)))
    by_matrix, by_quaternion = local_transforms(sk, q, joints), local_quaternions(sk, q, joints)
    for j in joints:
        np.testing.assert_allclose(rot.quaternion_to_matrix(by_quaternion[j][0]), by_matrix[j][0], atol=1e-12)
        np.testing.assert_allclose(by_quaternion[j][1], by_matrix[j][1], atol=1e-12)
    # general axes (reachable from the IR's API, not the language) take the general product
    general = SimpleNamespace(
        joints=[SimpleNamespace(dofs=[0, 1, 2])],
        rest_rotations=[rot.axis_angle_matrix(np.array([0.0, 0.6, 0.8]), 0.7)],
        offsets=[np.array([0.1, 0.2, 0.3])],
        dof_axis=[np.array([0.48, 0.6, 0.64]), np.array([0.0, 0.0, -1.0]), np.array([0.6, 0.0, 0.8])],
        dof_kind=["rotation", "rotation", "translation"],
    )
    qg = q[:, :3]
    (mr, mt), (qr, qt) = local_transforms(general, qg, [0])[0], local_quaternions(general, qg, [0])[0]
    np.testing.assert_allclose(rot.quaternion_to_matrix(qr), mr, atol=1e-12)
    np.testing.assert_allclose(qt, mt, atol=1e-12)


def test_axis_angle_of_quaternions_is_axis_angle_of_their_matrices():
    from vhdsl.ir import rotations as rot

    rng = np.random.default_rng(8)
    quats = rng.normal(size=(500, 4))
    quats /= np.linalg.norm(quats, axis=1)[:, None]
    quats[:3] = [[1, 0, 0, 0], [-1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]]
    np.testing.assert_allclose(axis_angle(quats), axis_angle(rot.quaternion_to_matrix(quats)), atol=1e-12)
