"""`vhc fk` and `vhc info`: output shapes, frames, velocities, and errors as
diagnostics or usage errors, never tracebacks."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

import vhdsl
from tests.ir.support import FIXTURES, HUMANOID, ROOT
from vhdsl.cli import main

WALK = ROOT / "examples" / "walk.vh"
TWO_MOTIONS = """
skeleton Arm(l1 = 0.5 m) {
  joint shoulder root { dof rz; segment upper { length l1; direction (1, 0, 0); mass 2 kg } }
  joint elbow of shoulder { dof rz [-90 deg, 90 deg]; segment fore { length 0.3 m; direction (1, 0, 0); site tip at end } }
}
motion up of Arm { duration 1 s; key 0 s { shoulder.rz = 0 deg } key 1 s { shoulder.rz = 90 deg } }
motion bend of Arm { duration 2 s; key 0 s { elbow.rz = 0 deg } key 2 s { elbow.rz = 90 deg } }
"""


def run(capsys, *args):
    status = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture
def arm_file(tmp_path):
    path = tmp_path / "arm.vh"
    path.write_text(TWO_MOTIONS)
    return path


def test_fk_json_has_the_documented_shape(capsys, arm_file):
    status, out, err = run(capsys, "fk", arm_file, "--motion", "up", "--times", "0,0.5,1")
    assert status == 0, err
    doc = json.loads(out)
    assert doc["joints"] == ["shoulder", "elbow"]
    assert [f["time"] for f in doc["frames"]] == [0.0, 0.5, 1.0]
    elbow = np.array([f["positions"]["elbow"] for f in doc["frames"]])
    angle = np.radians([0, 45, 90])
    assert np.allclose(elbow, np.stack([0.5 * np.cos(angle), 0.5 * np.sin(angle), 0 * angle], 1), atol=1e-15)
    tip = doc["frames"][2]["sites"]["tip"]
    assert np.allclose(tip, [0, 0.8, 0], atol=1e-15)
    assert doc["frame"] == "world" and doc["motion"] == "up"


def test_fk_matches_the_python_api(capsys):
    status, out, _ = run(capsys, "fk", WALK, "--fps", "20", "--param", "height=1.8m")
    assert status == 0
    doc = json.loads(out)
    model = vhdsl.load(WALK, {"height": 1.8})
    motion = model.motion("walk")
    sample = motion.sample(fps=20)
    fk = motion.skeleton.forward(sample.values)
    assert len(doc["frames"]) == len(sample.times) == 23  # 0 .. 1.1 s
    got = np.array([[f["positions"][n] for n in doc["joints"]] for f in doc["frames"]])
    assert np.array_equal(got, fk.positions)  # JSON floats round-trip exactly


def test_fk_frames_and_velocities(capsys, arm_file):
    _, world, _ = run(capsys, "fk", arm_file, "--motion", "bend", "--times", "1", "--velocity")
    _, body, _ = run(capsys, "fk", arm_file, "--motion", "bend", "--times", "1", "--frame", "body")
    _, local, _ = run(capsys, "fk", arm_file, "--motion", "bend", "--times", "1000ms", "--frame", "local", "--velocity")
    w, b, l = (json.loads(x)["frames"][0] for x in (world, body, local))
    assert np.allclose(w["positions"]["elbow"], [0.5, 0, 0]) and np.allclose(b["positions"]["elbow"], [0.5, 0, 0])
    assert np.allclose(l["positions"]["elbow"], [0.5, 0, 0])
    # The elbow turns at 45°/s; its tip moves at 0.3 m · π/4 /s.
    assert np.allclose(w["angular_velocities"]["elbow"], [0, 0, math.pi / 4], atol=1e-6)
    assert np.allclose(l["angular_velocities"]["elbow"], [0, 0, math.pi / 4], atol=1e-6)
    assert np.allclose(w["linear_velocities"]["shoulder"], [0, 0, 0])


def test_fk_csv(capsys, arm_file):
    status, out, _ = run(capsys, "fk", arm_file, "--motion", "up", "--fps", "2", "--format", "csv", "--velocity")
    assert status == 0
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0][:7] == ["time", "shoulder.x", "shoulder.y", "shoulder.z", "shoulder.vx", "shoulder.vy", "shoulder.vz"]
    assert len(rows) == 1 + 3 and len(rows[1]) == 1 + 2 * 9
    elbow = rows[0].index("elbow.y")
    assert float(rows[3][elbow]) == pytest.approx(0.5)


def test_fk_rest_pose_and_the_only_motion(capsys):
    status, out, _ = run(capsys, "fk", HUMANOID, "--times", "0,1")
    assert status == 0
    doc = json.loads(out)
    assert doc["motion"] is None and len(doc["frames"]) == 2
    assert doc["frames"][0]["positions"] == doc["frames"][1]["positions"]
    assert doc["frames"][0]["positions"]["humanoid_root"] == pytest.approx([0, 0.455 * 1.75, 0])
    _, out, _ = run(capsys, "fk", WALK, "--times", "0")
    assert json.loads(out)["motion"] == "walk"  # the file's only motion


@pytest.mark.parametrize(
    "args, message",
    [
        (["--motion", "up"], "--times T1,T2,... or --fps F"),
        (["--motion", "nope", "--fps", "10"], "; motions: up, bend"),
        (["--fps", "10"], "several motions; name one with --motion: up, bend"),
        (["--motion", "up", "--times", "0,x"], "`x` is not one"),
        (["--motion", "up", "--fps", "-1"], "--fps must be positive"),
        (["--motion", "up", "--fps", "1", "--times", "0"], "not both"),
        (["--motion", "up", "--fps", "1", "--param", "height"], "--param takes NAME=VALUE"),
    ],
)
def test_fk_usage_errors_exit_two(capsys, arm_file, args, message):
    status, out, err = run(capsys, "fk", arm_file, *args)
    assert status == 2 and out == ""
    assert message in err and "Traceback" not in err


def test_fk_input_errors_are_diagnostics(capsys, tmp_path):
    bad = tmp_path / "bad.vh"
    bad.write_text("skeleton S { joint a root { dof rq } }\n")
    status, out, err = run(capsys, "fk", bad, "--fps", "1")
    assert status == 1 and out == "" and "error[" in err and "Traceback" not in err
    status, _, err = run(capsys, "fk", tmp_path / "missing.vh", "--fps", "1")
    assert status == 2 and "VH901" in err


def test_info_text(capsys):
    status, out, _ = run(capsys, "info", HUMANOID)
    assert status == 0
    assert "skeleton Humanoid: 17 joints, 37 DOFs" in out
    assert "l_knee" in out and "rx [0, 135]" in out  # limits in degrees
    assert "l_thigh" in out and "0.3692" in out  # 0.211 H of 1.75 m
    assert "COM height (rest pose) 0.5603 of the height" in out


def test_info_json_and_params(capsys):
    status, out, _ = run(capsys, "info", HUMANOID, "--format", "json", "--param", "height=180cm")
    assert status == 0
    sk = json.loads(out)["skeletons"][0]
    assert sk["height"] == pytest.approx(1.8) and sk["dof_count"] == 37
    root = sk["joints"][0]
    assert root["dofs"][0] == {"name": "tx", "kind": "translation", "axis": [1.0, 0.0, 0.0], "limits": [None, None], "unit": "m"}
    knee = next(j for j in sk["joints"] if j["name"] == "l_knee")
    assert knee["dofs"][0]["limits"] == pytest.approx([0, 135])
    thigh = next(s for s in sk["segments"] if s["name"] == "l_thigh")
    assert thigh["length"] == pytest.approx(0.211 * 1.8) and thigh["mass"] == pytest.approx(7.0)
    assert sk["com_height_fraction"] == pytest.approx(5 / 9, abs=0.01)


def test_info_lists_motions_and_a_used_skeleton(capsys):
    status, out, _ = run(capsys, "info", WALK)
    assert status == 0
    assert "skeleton Humanoid" in out and "walk of Humanoid: 1.1 s, loop, bspline" in out
    status, out, _ = run(capsys, "info", FIXTURES / "dh.vh")
    assert status == 0 and "no segment has a mass" in out
    status, _, err = run(capsys, "info", WALK, "--skeleton", "Robot")
    assert status == 2 and "no skeleton `Robot`" in err


def test_version_still_imports_nothing_heavy():
    import subprocess
    import sys

    code = "import sys; from vhdsl.cli import main\ntry:\n    main(['--version'])\nexcept SystemExit:\n    pass\nprint(sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'pydantic', 'lark'}))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert result.stdout.strip().endswith("[]"), result.stdout + result.stderr
