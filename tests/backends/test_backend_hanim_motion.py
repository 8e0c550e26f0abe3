"""`--animation hanim-motion`: one X3D 4.0 HAnimMotion node per motion
(vhdsl/backends/hanim_motion.py). X_ITE's read-back of these files against `vhc fk`,
tovrmlx3d and the 4.0 schema are in test_backend_consumers.py (targets `_hm.x3d`,
`_hm.x3dv`)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from tests.backends.conftest import vhc
from tests.conftest import ROOT
from vhdsl.hanim.rotations import euler_zxy
from vhdsl.ir.rotations import axis_angle_matrix


def _zxy(angles: np.ndarray) -> np.ndarray:
    """R = Rz · Rx · Ry, built from axis-angle matrices (not from euler_zxy's algebra)."""
    z, x, y = angles.T
    rz = axis_angle_matrix(np.array([0.0, 0.0, 1.0]), z)
    rx = axis_angle_matrix(np.array([1.0, 0.0, 0.0]), x)
    ry = axis_angle_matrix(np.array([0.0, 1.0, 0.0]), y)
    return rz @ rx @ ry


def test_euler_zxy_reproduces_the_composed_rotation_even_at_gimbal_lock():
    rng = np.random.default_rng(7)
    q = rng.normal(size=(2000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    m = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], 1)
    locked = _zxy(np.array([[0.3, np.pi / 2, -0.7], [-1.2, -np.pi / 2, 0.4], [0.0, 0.0, 0.0]]))
    m = np.concatenate([m, locked])
    assert np.abs(_zxy(euler_zxy(m)) - m).max() < 1e-12


def _hanim_motion(path, tmp_path, *args) -> tuple[ET.Element, ET.Element, ET.Element]:
    out = tmp_path / "out.x3d"
    result = vhc("compile", path, "-o", out, "--animation", "hanim-motion", *args)
    assert result.returncode == 0, result.stderr
    root = ET.parse(out).getroot()
    return root, root.find(".//HAnimHumanoid"), root.findall(".//HAnimMotion")


def _frames(motion: ET.Element) -> np.ndarray:
    counts = [int(c) for c in motion.get("channels").split() if c.isdigit()]
    values = np.array(motion.get("values").split(), dtype=float)
    assert len(values) % sum(counts) == 0
    return values.reshape(-1, sum(counts)), counts


def test_a_keyed_motion_is_sampled_at_fps_on_whole_steps(tmp_path):
    root, humanoid, motions = _hanim_motion(ROOT / "examples" / "walk.vh", tmp_path)
    assert root.find("head/component").get("level") == "2"
    assert humanoid.get("motionsEnabled") == "true"
    assert [m.get("containerField") for m in motions] == ["motions"]
    walk = motions[0]
    assert (walk.get("name"), walk.get("loop"), walk.get("enabled")) == ("walk", "true", "true")
    frames, counts = _frames(walk)
    # duration 1.1 s at 30 fps: 33 steps, 34 frames, frameDuration = 1.1 / 33 = 1 / 30
    assert frames.shape[0] == 34 and float(walk.get("frameDuration")) == pytest.approx(1.1 / 33, abs=1e-12)
    joints = walk.get("joints").split()
    assert joints[0] == "humanoid_root" and counts[0] == 6 and set(counts[1:]) == {3}
    assert len(joints) == len(counts)
    assert walk.get("channels").startswith("6 Xposition Yposition Zposition Zrotation Xrotation Yrotation 3 Zrotation")
    assert root.find(".//TimeSensor") is None and root.find(".//OrientationInterpolator") is None
    _, _, motions = _hanim_motion(ROOT / "examples" / "walk.vh", tmp_path, "--fps", "100")
    assert _frames(motions[0])[0].shape[0] == 111


def test_a_frame_table_keeps_its_frames_and_rate(tmp_path):
    _, _, motions = _hanim_motion(ROOT / "examples" / "mocap_sample.vh", tmp_path, "--fps", "7")
    frames, _ = _frames(motions[0])
    assert frames.shape[0] == 31 and float(motions[0].get("frameDuration")) == pytest.approx(1 / 30, abs=1e-12)


def test_values_are_the_hanim_joint_fields_of_vhc_fk(tmp_path):
    """Every frame's Euler angles compose to Q_p · R_local · Q_jᵀ, and the root's
    position channels to its FK translation, for vhc's own FK at the frame times."""
    import vhdsl

    _, _, motions = _hanim_motion(ROOT / "examples" / "walk.vh", tmp_path)
    frames, counts = _frames(motions[0])
    model = vhdsl.load(ROOT / "examples" / "walk.vh")
    walk = model.motion("walk")
    sk = walk.skeleton
    times = np.arange(frames.shape[0]) * float(motions[0].get("frameDuration"))
    fk = sk.forward(walk.sample(times=times).values)
    rest = sk.rest_pose()
    Q, c = rest.rotations[0], rest.positions[0]
    column = 0
    for name, count in zip(motions[0].get("joints").split(), counts):
        j = sk.joint_index(name)
        block = frames[:, column : column + count]
        column += count
        if count == 6:
            assert np.abs(block[:, :3] - (fk.positions[:, j] - c[j])).max() < 2e-6  # the root: Q_p = I, c_p = 0
        angles = np.radians(block[:, -3:])
        p = int(sk.parents[j])
        Qp = Q[p] if p >= 0 else np.eye(3)
        want = Qp @ fk.local_rotations[:, j] @ Q[j].T
        assert np.abs(_zxy(angles) - want).max() < 1e-7


def test_all_motions_enable_only_the_first(tmp_path):
    source = tmp_path / "two.vh"
    source.write_text(
        "use humanoid\n"
        "motion a of Humanoid { duration 1 s; loop; key 0 % { l_knee.rx = 0 deg } key 100 % { l_knee.rx = 40 deg } }\n"
        "motion b of Humanoid { duration 0.5 s; key 0 % { l_elbow.rx = 0 deg } key 100 % { l_elbow.rx = -30 deg } }\n",
        encoding="utf-8",
    )
    _, humanoid, motions = _hanim_motion(source, tmp_path, "--all-motions")
    assert humanoid.get("motionsEnabled") == "true false"
    assert [(m.get("name"), m.get("enabled"), m.get("loop")) for m in motions] == [("a", "true", "true"), ("b", "false", "false")]
    assert [m.get("joints") for m in motions] == ["l_knee", "l_elbow"]


@pytest.mark.parametrize("args", [["-o", "walk.wrl"], ["-o", "walk.x3d", "--x3d-version", "3.3"]])
def test_hanim_motion_needs_x3d_4_0(tmp_path, args):
    result = vhc("compile", ROOT / "examples" / "walk.vh", *args, "--animation", "hanim-motion", cwd=tmp_path)
    assert result.returncode == 2 and "X3D 4.0" in result.stderr and "Traceback" not in result.stderr
    assert not list(tmp_path.iterdir())
