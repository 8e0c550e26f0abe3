"""MJCF output (`vhc compile FILE -o model.xml --target mjcf`), loaded by MuJoCo.

Every stdlib and example file and the backend fixtures, each skeleton with all its
motions: MuJoCo (PyPI ``mujoco``, a test dependency) loads the model; its joints are the
DOFs with their ranges, its bodies carry the segments' masses and centres of mass with
valid inertias, its sites sit where vhc puts them; and ``mj_kinematics`` at every
keyframe of every motion puts every joint where ``vhc fk`` does at that time, to
1e-9 m.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re

import numpy as np
import pytest

from tests.backends.test_backend_gltf import CASES, IDS

import mujoco  # noqa: E402 - a test dependency: CI installs it (no skipping)

TOLERANCE = 1e-9  # m


def vhc_main(*args) -> tuple[int, str, str]:
    from vhdsl.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main([str(a) for a in args])
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="session")
def mjcf_files(tmp_path_factory):
    """{case id: (path, stderr)} — every case compiled to MJCF with --all-motions."""
    folder = tmp_path_factory.mktemp("mjcf")
    out = {}
    for case_id, (path, skeleton, _) in zip(IDS, CASES):
        target = folder / f"{case_id}.xml"
        status, _, err = vhc_main("compile", path, "-o", target, "--target", "mjcf", "--skeleton", skeleton, "--all-motions")
        assert status == 0, err
        out[case_id] = (target, err)
    return out


def _fk(path, skeleton, motion, times) -> tuple[list[str], np.ndarray, dict]:
    """`vhc fk`: (joint names, positions (N, J, 3), {site: (N, 3)})."""
    chunks = []
    step = 400  # keep the command line short
    for i in range(0, len(times), step):
        args = ["fk", path, "--format", "json", "--times", ",".join(repr(float(t)) for t in times[i : i + step]), "--motion", motion]
        status, text, err = vhc_main(*args)
        assert status == 0, err
        chunks.append(json.loads(text))
    joints = chunks[0]["joints"]
    frames = [f for c in chunks for f in c["frames"]]
    positions = np.array([[f["positions"][j] for j in joints] for f in frames])
    sites = {s: np.array([f["sites"][s] for f in frames]) for s in frames[0].get("sites", {})}
    return joints, positions, sites


IDS_WITH_MOTIONS = [i for i, c in zip(IDS, CASES) if c[2]]


@pytest.mark.parametrize("case_id", IDS)
def test_mujoco_loads_the_model_with_dofs_ranges_masses_and_sites(case_id, mjcf_files):
    import vhdsl

    path, skeleton_name, motions = CASES[IDS.index(case_id)]
    skeleton = vhdsl.load(path).skeleton(skeleton_name)
    model = mujoco.MjModel.from_xml_path(str(mjcf_files[case_id][0]))
    assert model.nq == len(skeleton.dofs)
    assert [model.joint(i).name for i in range(model.njnt)] == skeleton.dof_names
    for i, dof in enumerate(skeleton.dofs):
        kind = mujoco.mjtJoint.mjJNT_HINGE if dof.kind == "rotation" else mujoco.mjtJoint.mjJNT_SLIDE
        assert model.jnt_type[i] == kind
        lo, hi = dof.limits
        finite = math.isfinite(lo) and math.isfinite(hi)
        assert bool(model.jnt_limited[i]) == finite
        if finite:
            assert tuple(model.jnt_range[i]) == (lo, hi)
    for j in skeleton.joints:
        body = model.body(j.name)
        mass = sum(s.mass for s in skeleton.segments if s.joint == j.index)
        assert body.mass[0] == pytest.approx(mass if mass > 0 else 1e-12, rel=1e-12, abs=1e-15)
        assert np.all(body.inertia > 0)  # MuJoCo's principal moments, positive
        a, b, c = sorted(body.inertia)
        assert a + b >= c * (1 - 1e-12)
    assert model.nsite == len(skeleton.sites)
    # The rest key is q = 0, and the whole-body COM there is vhc's.
    data = mujoco.MjData(model)
    assert model.key("rest").id == 0 and not model.key_qpos[0].any()
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    rest = skeleton.rest_pose()
    assert np.abs(data.xpos[[model.body(n).id for n in skeleton.joint_names]] - rest.positions[0]).max() <= TOLERANCE
    if skeleton.total_mass > 0:
        assert np.abs(data.subtree_com[model.body(skeleton.joint_names[0]).id] - rest.com[0]).max() <= TOLERANCE
    if skeleton.sites:
        assert np.abs(data.site_xpos[[model.site(s).id for s in skeleton.site_names]] - rest.site_positions[0]).max() <= TOLERANCE


@pytest.mark.parametrize("case_id", IDS_WITH_MOTIONS)
def test_mj_kinematics_at_every_keyframe_agrees_with_vhc_fk(case_id, mjcf_files):
    path, skeleton_name, motions = CASES[IDS.index(case_id)]
    model = mujoco.MjModel.from_xml_path(str(mjcf_files[case_id][0]))
    data = mujoco.MjData(model)
    names = [model.key(i).name for i in range(model.nkey)]
    for motion, duration, _ in motions:
        rows = [i for i, n in enumerate(names) if re.fullmatch(rf"{re.escape(motion)}-\d+", n)]
        times = model.key_time[rows]
        expected_count = int(math.floor(duration * 30 + 1e-9)) + 1
        assert len(rows) in (expected_count, expected_count + 1)  # + the duration when off the grid
        assert times[0] == 0.0 and times[-1] == pytest.approx(duration) and np.all(np.diff(times) > 0)
        joints, fk, sites = _fk(path, skeleton_name, motion, times.tolist())
        bodies = [model.body(j).id for j in joints]
        site_ids = {s: model.site(s).id for s in sites}
        worst = 0.0
        for k, row in enumerate(rows):
            data.qpos[:] = model.key_qpos[row]
            mujoco.mj_kinematics(model, data)
            worst = max(worst, np.abs(data.xpos[bodies] - fk[k]).max())
            for s, index in site_ids.items():
                worst = max(worst, np.abs(data.site_xpos[index] - sites[s][k]).max())
        assert worst <= TOLERANCE, f"{motion}: {worst:.2e} m"


def test_the_stdlib_needs_no_raised_inertia_and_a_tiny_body_gets_one(mjcf_files, tmp_path):
    """The stdlib's mass properties are valid (Winter's consistent rows, issue 15), so
    MJCF writes them as they are; a body too small for MuJoCo's floor still gets a
    positive moment, and VH720 says so at the segment."""
    _, err = mjcf_files["walk-Humanoid"]
    assert "VH720" not in err
    (tmp_path / "tiny.vh").write_text(
        "skeleton Tiny {\n    joint r root {\n        dof rx\n        segment s {\n            length 1 mm\n            mass 10 kg\n        }\n    }\n}\n"
    )
    status, _, err = vhc_main("compile", tmp_path / "tiny.vh", "-o", tmp_path / "tiny.xml", "--target", "mjcf")
    assert status == 0, err
    raised = re.findall(r"warning\[VH720\]: principal moments of inertia of body `(\w+)`", err)
    assert raised == ["r"]
    assert "tiny.vh:4" in err
    mujoco.MjModel.from_xml_path(str(tmp_path / "tiny.xml"))


def test_keyframe_rate_and_determinism(tmp_path):
    from tests.conftest import ROOT

    source = ROOT / "examples" / "walk.vh"
    a, b = tmp_path / "a.xml", tmp_path / "b.xml"
    assert vhc_main("compile", source, "-o", a, "--target", "mjcf", "--fps", "60")[0] == 0
    assert vhc_main("compile", source, "-o", b, "--target", "mjcf", "--fps", "60")[0] == 0
    assert a.read_bytes() == b.read_bytes()
    model = mujoco.MjModel.from_xml_path(str(a))
    assert model.nkey == 1 + 67  # rest + 1.1 s at 60 fps (0 … 66/60)
    assert model.opt.gravity.tolist() == [0.0, -9.81, 0.0]  # the IR's +Y up


def test_valid_inertia_keeps_valid_data_and_fixes_the_rest():
    from vhdsl.backends.mjcf import valid_inertia

    good = np.diag([0.1, 0.2, 0.25])
    assert valid_inertia(1.0, good)[1] is None and np.array_equal(valid_inertia(1.0, good)[0], good)
    bad = np.diag([-0.01, 0.05, 0.1])  # negative, and 0 + 0.05 < 0.1
    fixed, before = valid_inertia(2.0, bad)
    moments = np.linalg.eigvalsh(fixed)
    assert np.allclose(before, [-0.01, 0.05, 0.1])
    assert np.allclose(moments, [0.05, 0.05, 0.1]) and moments[0] + moments[1] >= moments[2]
    zero, _ = valid_inertia(2.0, np.zeros((3, 3)))
    assert np.allclose(np.linalg.eigvalsh(zero), 2e-6)


def test_target_needs_naming_for_xml(tmp_path):
    from tests.conftest import ROOT

    status, _, err = vhc_main("compile", ROOT / "examples" / "walk.vh", "-o", tmp_path / "m.xml")
    assert status == 2 and "mjcf" in err and not (tmp_path / "m.xml").exists()
