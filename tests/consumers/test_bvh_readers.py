"""`vhc fk FILE.bvh` against two independent BVH readers, on every real file: bvhio
(PyPI) and Blender's own BVH importer (headless, one process for all files). Joint
world positions agree to 1e-6 of the figure's size at five frames or more (both read
in float32, which is most of what differs)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import vhdsl

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "importers" / "data"
IMPORTED = sorted(DATA.glob("*.bvh"))
# Exported by `vhc compile -o x.bvh` and read back by the same readers: a keyed walk on
# the stdlib Humanoid, and a dense capture.
EXPORTED = [ROOT / "examples" / "walk.vh", ROOT / "examples" / "gymnastics.vh", ROOT / "examples" / "mocap_sample.vh"]
TOLERANCE = 1e-6  # of the figure's size


def _frames(path: Path) -> list[int]:
    model = vhdsl.load(path)
    motion = model.motion(model.motion_names[0])
    n = int(round(motion.duration * motion.rate)) + 1
    return sorted({0, 1, n // 3, n // 2, n - 2, n - 1} & set(range(n)))


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """{name: (the .bvh the readers read, the file `vhc fk` reads)}."""
    folder = tmp_path_factory.mktemp("exported")
    out = {p.name: (p, p) for p in IMPORTED}
    for source in EXPORTED:
        target = folder / (source.stem + ".bvh")
        result = subprocess.run([sys.executable, "-m", "vhdsl", "compile", str(source), "-o", str(target)], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        out[target.name] = (target, source)
    return out


NAMES = [p.name for p in IMPORTED] + [p.stem + ".bvh" for p in EXPORTED]


@pytest.fixture(scope="module")
def ours(files):
    """{file: (frames, {BVH name: (F, 3) cm}, figure size cm)} from `vhc fk`."""
    out = {}
    for name, (bvh, path) in files.items():
        model = vhdsl.load(bvh)
        motion = model.motion(model.motion_names[0])
        frames = _frames(bvh)
        times = ",".join(repr(f / motion.rate) for f in frames)
        first = vhdsl.load(path).motion_names[0]  # the motion `vhc compile` wrote
        result = subprocess.run([sys.executable, "-m", "vhdsl", "fk", str(path), "--motion", first, "--times", times], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        data = json.loads(result.stdout)
        skeleton = model.skeleton()
        names = {j.name: j.original or j.name for j in skeleton.joints}
        positions = {names[n]: np.array([f["positions"][n] for f in data["frames"]]) * 100.0 for n in data["joints"]}
        rest = skeleton.forward(np.zeros(len(skeleton.dofs))).positions[0] * 100.0
        size = float(np.ptp(rest, axis=0).max())
        out[name] = (frames, positions, size)
    return out


@pytest.fixture(scope="module")
def blender(ours, files, tmp_path_factory):
    target = tmp_path_factory.mktemp("blender") / "positions.json"
    jobs = [f"{bvh}::{','.join(map(str, ours[name][0]))}" for name, (bvh, _) in files.items()]
    script = Path(__file__).parent / "blender_bvh.py"
    result = subprocess.run(
        ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(script), "--", str(target), *jobs],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    return {Path(k).name: v for k, v in json.loads(target.read_text()).items()}


@pytest.mark.parametrize("name", NAMES)
def test_vhc_fk_agrees_with_blenders_bvh_importer(name, ours, blender):
    frames, positions, size = ours[name]
    assert len(frames) >= 5 or name == "example.bvh"  # example.bvh holds 2 frames
    theirs = blender[name]
    compared = 0
    for i, frame in enumerate(frames):
        for name, value in theirs[str(frame)].items():
            bx, by, bz = value
            np.testing.assert_allclose(positions[name][i], [bx, bz, -by], atol=TOLERANCE * size, err_msg=f"{name} at frame {frame}")
            compared += 1
    assert compared == len(frames) * len(positions)


@pytest.mark.parametrize("name", NAMES)
def test_vhc_fk_agrees_with_bvhio(name, ours, files):
    import bvhio

    frames, positions, size = ours[name]
    root = bvhio.readAsHierarchy(str(files[name][0]))
    joints = [entry[0] for entry in root.layout()]
    compared = 0
    for i, frame in enumerate(frames):
        root.loadPose(frame)
        for joint in joints:
            if joint.Name not in positions:
                continue  # bvhio's End Site joints
            p = joint.PositionWorld
            np.testing.assert_allclose(positions[joint.Name][i], [p.x, p.y, p.z], atol=TOLERANCE * size, err_msg=f"{joint.Name} at frame {frame}")
            compared += 1
    assert compared == len(frames) * len(positions)
