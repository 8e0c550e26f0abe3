"""BVH export: import -> export -> import gives the same hierarchy, names, channel
orders, frame count and frame time, and numbers equal to 1e-9 relative, for every
real file; the export of hand-written skeletons (rest rotations, general axes,
mirrored DOFs, keyed motions) puts every joint where vhdsl's FK does."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import vhdsl
from vhdsl.importers import ImportOptions, read_source
from vhdsl.importers.bvh import parse_bvh

LOCAL = Path(__file__).parent / "data"
FILES = sorted(LOCAL.glob("*.bvh"))


def _vhc(*args):
    return subprocess.run([sys.executable, "-m", "vhdsl", *args], capture_output=True, text=True)


def _read(path):
    source, problem = read_source(path)
    assert problem is None
    plan, diagnostics = parse_bvh(source, ImportOptions(lenient=False))
    assert plan is not None, diagnostics
    return plan.bvh


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bvh")
    out = {}
    for path in FILES:
        target = folder / path.name
        result = _vhc("compile", str(path), "-o", str(target))
        assert result.returncode == 0, result.stderr
        assert result.stderr.count("note[VH701]") == 1, result.stderr  # said once
        out[path.name] = target
    return out


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_import_export_import_is_the_same_file(path, exported):
    a, b = _read(path), _read(exported[path.name])
    assert [j.name for j in a.joints] == [j.name for j in b.joints]  # originals, byte for byte
    assert [j.parent for j in a.joints] == [j.parent for j in b.joints]
    assert [[c for c, _ in j.channels] for j in a.joints] == [[c for c, _ in j.channels] for j in b.joints]
    assert [j.end_site is None for j in a.joints] == [j.end_site is None for j in b.joints]
    assert a.frame_count == b.frame_count
    assert b.frame_time == pytest.approx(a.frame_time, rel=1e-9)
    np.testing.assert_allclose(np.array([j.offset for j in b.joints]), np.array([j.offset for j in a.joints]), rtol=1e-9, atol=0)
    ends = [(x.end_site[1], y.end_site[1]) for x, y in zip(a.joints, b.joints) if x.end_site is not None]
    for x, y in ends:
        np.testing.assert_allclose(y, x, rtol=1e-9, atol=0)
    assert a.values.shape == b.values.shape
    np.testing.assert_allclose(b.values, a.values, rtol=1e-9, atol=0)


def test_export_writes_an_imported_files_numbers_as_written(exported):
    original = (LOCAL / "walk01.bvh").read_text().split("Frame Time:")[1].split("\n", 1)[1].split()
    written = exported["walk01.bvh"].read_text().split("Frame Time:")[1].split("\n", 1)[1].split()
    same = sum(float(x) == float(y) for x, y in zip(original, written))
    assert len(original) == len(written) and same == len(original)


HAND = """
skeleton Arm(height = 1.8 m) {
    joint base root { at (0, 1, 0) m; dof tx, ty, tz, rz, rx, ry }
    joint l_shoulder of base {
        at (0.2, 0.3, 0) m
        orient (0, 0, 1) 30 deg
        dof rx [-90 deg, 90 deg], rz
        segment l_upper { length 0.3 m; site l_elbow_mark at end }
    }
    joint l_elbow of l_shoulder { dof rx, ty }
    joint l_wrist of l_elbow { at (0, -0.25, 0) m; dh a 0 m, alpha 20 deg; dof rz
        segment l_hand { length 0.1 m; site l_tip at end } }
    mirror l_shoulder
}
motion reach of Arm {
    duration 1 s
    interpolate bspline
    key 0 s   { base.tx = 0 m; l_shoulder.rx = 10 deg; r_shoulder.rz = 20 deg; l_elbow.ty = 1 cm }
    key 0.5 s { base.tx = 10 cm; l_shoulder.rx = 60 deg; l_wrist.rz = 30 deg; r_shoulder.rz = -20 deg }
    key 1 s   { base.tx = 20 cm; l_shoulder.rx = 0 deg; l_elbow.rx = 20 deg }
}
"""


def test_baked_joints_put_every_joint_where_vhdsl_does(tmp_path):
    source = tmp_path / "arm.vh"
    source.write_text(HAND.replace("joint l_wrist of l_elbow { at (0, -0.25, 0) m; dh", "joint l_wrist of l_elbow { dh"), encoding="utf-8")
    target = tmp_path / "arm.bvh"
    result = _vhc("compile", str(source), "-o", str(target), "--fps", "20")
    assert result.returncode == 0, result.stderr
    assert "warning[VH702]" in result.stderr and "l_shoulder" in result.stderr
    assert "limits of 2 DOF(s)" in result.stderr and "bspline" in result.stderr
    model, back = vhdsl.load(source), vhdsl.load(target)
    motion = model.motion("reach")
    times = np.arange(21) / 20.0
    expected = model.skeleton().forward(motion.sample(times=times).values)
    skeleton = back.skeleton()
    assert back.motion(back.motion_names[0]).rate == 20.0
    got = skeleton.forward(back.motion(back.motion_names[0]).sample(times=times).values)
    names = model.skeleton().joint_names
    assert skeleton.joint_names == names
    np.testing.assert_allclose(got.positions, expected.positions, atol=1e-9)
    # The leaf's site is its End Site; the shoulder's (not a leaf) is lost, and said so.
    np.testing.assert_allclose(got.site_positions[:, :2], expected.site_positions[:, [1, 3]], atol=1e-9)


def test_a_keyed_motion_with_evenly_spaced_keys_keeps_their_rate(tmp_path):
    source = tmp_path / "even.vh"
    source.write_text(
        "use humanoid\nmotion nod of Humanoid {\n  key 0 s { skullbase.rx = 0 deg }\n  key 0.25 s { skullbase.rx = 20 deg }\n"
        "  key 0.5 s { skullbase.rx = 0 deg }\n  key 0.75 s { skullbase.rx = -10 deg }\n}\n",
        encoding="utf-8",
    )
    target = tmp_path / "even.bvh"
    assert _vhc("compile", str(source), "-o", str(target)).returncode == 0
    text = target.read_text()
    assert "Frames: 4\nFrame Time: 0.25\n" in text
    rows = text.split("Frame Time: 0.25\n")[1].split("\n")
    names = vhdsl.load(source).skeleton().joint_names
    assert "ROOT humanoid_root" in text and len(names) == text.count("JOINT ") + 1
    del rows
