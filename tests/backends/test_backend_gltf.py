"""glTF 2.0 output, read by real software.

Every stdlib and example file (and the backend fixtures), each skeleton with all its
motions (``--all-motions``), compiled to ``.gltf`` and ``.glb``:

* the Khronos glTF-Validator (npm ``gltf-validator``) reports zero errors and zero
  warnings;
* three.js (npm ``three``: GLTFLoader.parse, AnimationMixer.setTime,
  updateMatrixWorld) loads it without a warning, and its joint world positions at the
  rest pose and at ≥ 5 times of every motion agree with ``vhc fk`` to 1e-4 of the body
  height.

One Node process serves every file (``harness.gltf_check``); the tools come from
tests/consumers/install.sh (a missing tool is an error, never a skip). The format's
own invariants (hemispheres, bounds, bind matrices, determinism) are checked on the
files directly.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import struct
import sys

import numpy as np
import pytest

from tests.conftest import ROOT, example_files

sys.path.insert(0, str(ROOT / "tests" / "consumers"))
import harness  # noqa: E402  (tests/consumers is not a package)

AGREEMENT = 1e-4  # × height
FIXTURES = sorted((ROOT / "tests" / "backends" / "fixtures").glob("*.vh"))
SUFFIXES = (".gltf", ".glb")


def sample_times(duration: float, loop: bool) -> list[float]:
    """Off the keys and off the 30 fps grid; a loop also past one cycle, a once motion
    past its end (held)."""
    if duration <= 0:
        return [0.0]
    fractions = [0.0, 0.137, 0.291, 0.463, 0.618, 0.777, 0.912]
    times = [f * duration for f in fractions] + [1.35 * duration if loop else duration + 0.5]
    return [round(t, 6) for t in times]


def _cases():
    """(source file, skeleton, [(motion, duration, loop)]) for every file's own
    skeletons and the skeletons of its own motions, with all their motions."""
    import vhdsl

    out = []
    for path in example_files() + FIXTURES:
        model = vhdsl.load(path)
        local = [model.motion(n) for n in model.motion_names if n in model.program.local_motions]
        skeletons = list(dict.fromkeys([m.skeleton.name for m in local] + list(model.program.local_skeletons)))
        for name in skeletons:
            # What --all-motions writes: every motion of the skeleton, the file's own
            # first, then those of used modules (examples/composition.vh uses the walk).
            every = [model.motion(n) for n in model.motion_names]
            motions = [(m.name, float(m.duration), bool(m.loop)) for m in every if m.skeleton.name == name]
            out.append((path, name, motions))
    return out


CASES = _cases()
IDS = [f"{p.stem}-{s}" for p, s, _ in CASES]


def vhc_main(*args) -> tuple[int, str]:
    """`vhc ARGS` in this process: (exit status, stdout)."""
    from vhdsl.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        status = main([str(a) for a in args])
    return status, out.getvalue()


def vhc_fk(path, skeleton, motion=None, times=(0.0,)) -> list[dict]:
    """`vhc fk` joint positions, one {joint: xyz} per time."""
    args = ["fk", path, "--format", "json", "--times", ",".join(repr(float(t)) for t in times)]
    args += ["--motion", motion] if motion else ["--skeleton", skeleton]
    status, text = vhc_main(*args)
    assert status == 0
    return [f["positions"] for f in json.loads(text)["frames"]]


def read_gltf(path) -> tuple[dict, bytes]:
    """(JSON document, binary buffer) of a .gltf (data URI) or .glb file."""
    data = path.read_bytes()
    if data[:4] == b"glTF":
        magic, version, length = struct.unpack_from("<III", data, 0)
        assert (version, length) == (2, len(data))
        json_length, kind = struct.unpack_from("<II", data, 12)
        assert kind == 0x4E4F534A
        document = json.loads(data[20 : 20 + json_length])
        offset = 20 + json_length
        if offset < len(data):
            bin_length, kind = struct.unpack_from("<II", data, offset)
            assert kind == 0x004E4942
            return document, data[offset + 8 : offset + 8 + bin_length]
        return document, b""
    document = json.loads(data)
    uri = document.get("buffers", [{}])[0].get("uri", "")
    return document, base64.b64decode(uri.split(",", 1)[1]) if uri else b""


def accessor(document, buffer: bytes, index: int) -> np.ndarray:
    a = document["accessors"][index]
    view = document["bufferViews"][a["bufferView"]]
    dtype = {5126: "<f4", 5121: "u1", 5123: "<u2", 5125: "<u4"}[a["componentType"]]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[a["type"]]
    raw = np.frombuffer(buffer, dtype=dtype, count=a["count"] * width, offset=view["byteOffset"] + a.get("byteOffset", 0))
    return raw.reshape(a["count"], width)


@pytest.fixture(scope="session")
def gltf_files(tmp_path_factory):
    """{(case id, suffix): path} — every case compiled with --all-motions."""
    folder = tmp_path_factory.mktemp("gltf")
    out = {}
    for case_id, (path, skeleton, _) in zip(IDS, CASES):
        for suffix in SUFFIXES:
            target = folder / f"{case_id}{suffix}"
            status, _ = vhc_main("compile", path, "-o", target, "--skeleton", skeleton, "--all-motions")
            assert status == 0, f"vhc compile {path} -o {target} failed"
            out[(case_id, suffix)] = target
    return out


@pytest.fixture(scope="session")
def gltf_expected():
    """{case id: {"rest": {joint: xyz}, motion: (times, [frame -> {joint: xyz}])}, "height": H}."""
    import vhdsl

    out = {}
    for case_id, (path, skeleton, motions) in zip(IDS, CASES):
        ir = vhdsl.load(path).skeleton(skeleton)
        # `vhc fk` samples a file's only motion even with --skeleton: the rest pose is the IR's q = 0.
        rest = dict(zip(ir.joint_names, ir.rest_pose().positions[0].tolist()))
        entry = {"rest": rest, "height": ir.height, "motions": {}}
        for name, duration, loop in motions:
            times = sample_times(duration, loop)
            entry["motions"][name] = (times, vhc_fk(path, skeleton, name, times))
        out[case_id] = entry
    return out


@pytest.fixture(scope="session")
def gltf_consumers(gltf_files, gltf_expected):
    """One Node process: validator report and three.js read-back of every file."""
    keys = list(gltf_files)
    entries = []
    for case_id, suffix in keys:
        motions = gltf_expected[case_id]["motions"]
        entries.append({"file": gltf_files[(case_id, suffix)], "samples": [{"animation": m, "times": t} for m, (t, _) in motions.items()]})
    return dict(zip(keys, harness.gltf_check(entries)))


KEYS = [(c, s) for c in IDS for s in SUFFIXES]
KEY_IDS = [f"{c}{s}" for c, s in KEYS]


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_validator_reports_no_error_and_no_warning(key, gltf_consumers):
    report = gltf_consumers[key]["validator"]
    assert "error" not in report, report
    problems = [m for m in report["messages"] if m["severity"] <= 1]  # 0 error, 1 warning
    assert (report["numErrors"], report["numWarnings"], problems) == (0, 0, [])


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_threejs_joint_positions_agree_with_vhc_fk(key, gltf_consumers, gltf_expected):
    three = gltf_consumers[key]["three"]
    assert three["error"] is None, three["error"]
    assert three["warnings"] == []
    expected = gltf_expected[key[0]]
    height = expected["height"]
    assert {a["name"] for a in three["animations"]} == set(expected["motions"])
    worst = max(np.linalg.norm(np.subtract(three["rest"][j], p)) for j, p in expected["rest"].items())
    for sample in three["samples"]:
        times, frames = expected["motions"][sample["animation"]]
        assert len(times) >= 5 or times == [0.0]
        assert [f["time"] for f in sample["frames"]] == times
        for browser, fk in zip(sample["frames"], frames):
            assert set(browser["joints"]) == set(fk)
            worst = max(worst, max(np.linalg.norm(np.subtract(browser["joints"][j], p)) for j, p in fk.items()))
    assert worst <= AGREEMENT * height, f"max error {worst / height:.2e} H"


def test_every_example_motion_is_covered():
    motions = {m for _, _, ms in CASES for m, _, _ in ms}
    assert {"walk", "gymnastics", "seed_right_leg", "mocap_sample"} <= motions


def test_validator_and_threejs_catch_a_broken_file(gltf_files, tmp_path):
    """The checks can fail: a non-unit rotation, inputs without bounds, a channel on a
    missing node."""
    document, buffer = read_gltf(gltf_files[("walk-Humanoid", ".gltf")])
    document["nodes"][1]["rotation"] = [0.0, 0.0, 0.5, 0.5]
    for a in document["accessors"]:
        a.pop("min", None)
        a.pop("max", None)
    bad = tmp_path / "bad.gltf"
    bad.write_text(json.dumps(document))
    report = harness.gltf_check([{"file": bad}])[0]
    codes = {m["code"] for m in report["validator"]["messages"]}
    assert report["validator"]["numErrors"] > 0
    assert {"ROTATION_NON_UNIT", "ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS"} <= codes
    assert any("min/max" in w for w in report["three"]["warnings"])


# ---------------------------------------------------------------------------- the format itself


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_structure_nodes_skin_and_bind_matrices(key, gltf_files):
    import vhdsl

    path, skeleton_name, motions = CASES[IDS.index(key[0])]
    skeleton = vhdsl.load(path).skeleton(skeleton_name)
    document, buffer = read_gltf(gltf_files[key])
    J = len(skeleton.joints)
    assert [n["name"] for n in document["nodes"][:J]] == skeleton.joint_names
    assert len(document.get("animations", [])) == len(motions)
    rest = skeleton.rest_pose()
    if skeleton.segments:
        skin = document["skins"][0]
        assert skin["joints"] == list(range(J))
        ibm = accessor(document, buffer, skin["inverseBindMatrices"]).reshape(J, 4, 4).transpose(0, 2, 1)  # column-major
        world = np.zeros((J, 4, 4))
        world[:, :3, :3], world[:, :3, 3], world[:, 3, 3] = rest.rotations[0], rest.positions[0], 1.0
        assert np.abs(ibm @ world - np.eye(4)).max() < 1e-6
        mesh_node = document["nodes"][J]
        assert (mesh_node.get("mesh"), mesh_node.get("skin")) == (0, 0)
        assert document["scenes"][0]["nodes"] == [0, J]
    for j, node in zip(skeleton.joints, document["nodes"]):
        dofs = node["extras"]["dofs"]
        assert [d["name"] for d in dofs] == [skeleton.dofs[d].name for d in j.dofs]
        for entry, d in zip(dofs, j.dofs):
            lo, hi = skeleton.dofs[d].limits
            assert entry["limits"] == [lo if np.isfinite(lo) else None, hi if np.isfinite(hi) else None]
            assert np.allclose(entry["axis"], skeleton.dofs[d].axis)
            assert ".vh:" in entry["source"]
    masses = [s["mass"] for n in document["nodes"][:J] for s in n["extras"].get("segments", [])]
    assert np.isclose(sum(masses), skeleton.total_mass)


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_animations_hemispheres_bounds_and_holds(key, gltf_files):
    document, buffer = read_gltf(gltf_files[key])
    for anim in document.get("animations", []):
        duration = anim["extras"]["duration"]
        for channel in anim["channels"]:
            sampler = anim["samplers"][channel["sampler"]]
            times = accessor(document, buffer, sampler["input"])[:, 0]
            a = document["accessors"][sampler["input"]]
            assert (a["min"], a["max"]) == ([float(times.min())], [float(times.max())])
            assert np.all(np.diff(times) > 0)
            assert times[0] == 0.0 and np.isclose(times[-1], duration, rtol=1e-6)
            expected = "STEP" if anim["extras"]["interpolation"] == "step" else "LINEAR"
            assert sampler["interpolation"] == expected
            if channel["target"]["path"] == "rotation":
                q = accessor(document, buffer, sampler["output"]).astype(float)
                assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
                dots = np.einsum("ij,ij->i", q[1:], q[:-1])
                assert np.all(dots > 0), "consecutive keys on opposite hemispheres, or a half turn"


def test_output_is_deterministic_and_both_encodings_agree(gltf_files, tmp_path):
    path, skeleton, _ = CASES[IDS.index("walk-Humanoid")]
    again = tmp_path / "again.glb"
    assert vhc_main("compile", path, "-o", again, "--skeleton", skeleton, "--all-motions")[0] == 0
    assert again.read_bytes() == gltf_files[("walk-Humanoid", ".glb")].read_bytes()
    text, binary = read_gltf(gltf_files[("walk-Humanoid", ".gltf")]), read_gltf(again)
    text[0]["buffers"][0].pop("uri")
    assert text == binary


def test_step_and_linear_hinge_are_exact_with_few_keys(tmp_path):
    """A one-DOF linear track keeps its own keys (exact), a step motion its keys with
    STEP, a bspline is sampled."""
    source = tmp_path / "m.vh"
    source.write_text(
        "use humanoid\n"
        "motion bend of Humanoid { duration 2 s; interpolate linear\n"
        "  key 0 % { l_knee.rx = 0 deg }  key 50 % { l_knee.rx = 90 deg }  key 100 % { l_knee.rx = 0 deg } }\n"
        "motion hop of Humanoid { duration 2 s; interpolate step\n"
        "  key 0 % { l_knee.rx = 0 deg }  key 30 % { l_knee.rx = 40 deg; l_hip.rx = 20 deg }  key 80 % { l_knee.rx = 10 deg } }\n"
        "motion wave of Humanoid { duration 2 s; interpolate bspline\n"
        "  key 0 % { l_knee.rx = 0 deg }  key 50 % { l_knee.rx = 90 deg }  key 100 % { l_knee.rx = 0 deg } }\n"
    )
    out = tmp_path / "m.gltf"
    assert vhc_main("compile", source, "-o", out, "--all-motions")[0] == 0
    document, buffer = read_gltf(out)
    by_name = {a["name"]: a for a in document["animations"]}
    knee = document["nodes"].index(next(n for n in document["nodes"] if n["name"] == "l_knee"))

    def knee_times(anim):
        channel = next(c for c in anim["channels"] if c["target"]["node"] == knee)
        return accessor(document, buffer, anim["samplers"][channel["sampler"]]["input"])[:, 0].tolist()

    # The hinge keeps its own keys, exact; keys are added only so that a player that
    # interpolates quaternions component-wise (nlerp) stays within 1e-5 H — on the slerp.
    bend = knee_times(by_name["bend"])
    assert {0.0, 1.0, 2.0} <= set(bend) and len(bend) <= 33
    assert by_name["bend"]["extras"]["exactJoints"] == ["l_knee"]
    channel = next(c for c in by_name["bend"]["channels"] if c["target"]["node"] == knee)
    q = accessor(document, buffer, by_name["bend"]["samplers"][channel["sampler"]]["output"]).astype(float)
    angle = 2.0 * np.arctan2(np.linalg.norm(q[:, :3], axis=1), q[:, 3]) * np.sign(q[:, 0])
    assert np.allclose(angle, np.deg2rad(90.0) * (1.0 - np.abs(np.array(bend) - 1.0)), atol=1e-6)
    assert np.allclose(knee_times(by_name["hop"]), [0.0, 0.6, 1.6, 2.0])
    assert by_name["hop"]["samplers"][0]["interpolation"] == "STEP"
    assert len(knee_times(by_name["wave"])) >= 61 and by_name["wave"]["extras"]["sampledJoints"] == ["l_knee"]


# ---------------------------------------------------------------------------- X_ITE


@pytest.fixture(scope="session")
def xite_gltf(gltf_files, gltf_expected):
    """X_ITE (which imports glTF into an X3D scene) on every file, one Node process. Its
    import turns each animation into a TimeSensor (`Timer1`, …) that it does not start:
    the harness starts the first one at load, so the first motion plays."""
    keys = list(gltf_files)
    entries = []
    for key in keys:
        path, _, motions = CASES[IDS.index(key[0])]
        entry = {"file": gltf_files[key], "times": [0.0]}
        if motions:
            name, duration, loop = motions[0]
            entry.update(times=gltf_expected[key[0]]["motions"][name][0], start={"Timer1": loop})
        entries.append(entry)
    return dict(zip(keys, harness.xite_sample(entries)))


# A limit of X_ITE's glTF import to know about (no file of ours meets it today): its
# Rotation4 built from a quaternion (x_ite 15, `Rotation4.get`) takes the angle as
# 2·acos(w) and returns the identity when sin(angle/2) is 0, so a float32 quaternion of
# a turn below about 4.9e-4 rad (w rounds to 1.0) is dropped, and turns a little above
# lose accuracy (2·acos is ill-conditioned near 1). walk_hanim's retargeted pelvis once
# turned 4.4e-4 rad at t = 0 and X_ITE put its legs 2.3e-4 H off, where the file read by
# the glTF rules agreed with `vhc fk` to 1e-8 H (X_ITE's conversion reproduced its error
# to 1e-12 m). Since the displacement map fits each DOF only where a constraint moves it,
# that turn is gone and X_ITE agrees within AGREEMENT on every file, as asserted below.


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_xite_plays_it_like_vhc_fk(key, xite_gltf, gltf_expected):
    """X_ITE loads every file without a warning; with no motion its joints are at the
    rest pose, with one they follow the first motion at every sample time."""
    result = xite_gltf[key]
    assert result["loaded"], result["error"]
    assert harness.xite_problems(result) == []
    expected = gltf_expected[key[0]]
    motions = CASES[IDS.index(key[0])][2]
    if motions:
        times, frames = expected["motions"][motions[0][0]]
    else:
        times, frames = [0.0], [expected["rest"]]
    assert [f["time"] for f in result["frames"]] == times
    worst = max(np.linalg.norm(np.subtract(got["joints"][j], p)) for got, want in zip(result["frames"], frames) for j, p in want.items())
    assert worst <= AGREEMENT * expected["height"], f"max error {worst / expected['height']:.2e} H"


# ---------------------------------------------------------------------------- Blender

def blender_times(duration: float, loop: bool) -> list[float]:
    """The three.js times, less the one past a loop's first cycle: a Blender action
    plays once (a player repeats it), and holds its ends as a `once` motion does."""
    return [t for t in sample_times(duration, loop) if not (loop and t > duration)]


@pytest.fixture(scope="session")
def blender_gltf(gltf_files):
    """Blender's glTF importer on every file (one Blender start), with the vhc fk
    positions expected at the times asked: {key: (result, {motion: (times, frames)})}."""
    import vhdsl

    keys = list(gltf_files)
    entries, expected = [], []
    for case_id, suffix in keys:
        path, skeleton, motions = CASES[IDS.index(case_id)]
        samples, fk = [], {}
        for name, duration, loop in motions:
            times = blender_times(duration, loop)
            samples.append({"animation": name, "times": times})
            fk[name] = (times, vhc_fk(path, skeleton, name, times))
        joints = vhdsl.load(path).skeleton(skeleton).joint_names
        entries.append({"file": gltf_files[(case_id, suffix)], "joints": joints, "samples": samples})
        expected.append(fk)
    results = harness.blender_gltf(entries)
    return {key: (result, fk) for key, result, fk in zip(keys, results, expected)}


@pytest.mark.parametrize("key", KEYS, ids=KEY_IDS)
def test_blender_joint_positions_agree_with_vhc_fk(key, blender_gltf, gltf_expected):
    result, fk = blender_gltf[key]
    assert result["error"] is None, result["error"]
    expected = gltf_expected[key[0]]
    assert set(result["animations"]) == set(expected["motions"])
    assert set(result["rest"]) == set(expected["rest"])
    worst = max(np.linalg.norm(np.subtract(result["rest"][j], p)) for j, p in expected["rest"].items())
    for sample in result["samples"]:
        times, frames = fk[sample["animation"]]
        assert len(times) >= 5 or times == [0.0]
        for got, want in zip(sample["frames"], frames):
            assert set(got["joints"]) == set(want)
            worst = max(worst, max(np.linalg.norm(np.subtract(got["joints"][j], p)) for j, p in want.items()))
    assert worst <= AGREEMENT * expected["height"], f"max error {worst / expected['height']:.2e} H"


@pytest.mark.parametrize("bone", ["none", "box"])
def test_bone_styles_are_valid_too(bone, tmp_path):
    """--bone none writes the joint nodes and animations only (no mesh, no skin);
    --bone box a box per segment. Both validator-clean, both read back in three.js."""
    source = ROOT / "examples" / "walk.vh"
    out = tmp_path / f"walk_{bone}.glb"
    assert vhc_main("compile", source, "-o", out, "--bone", bone)[0] == 0
    document, _ = read_gltf(out)
    assert ("meshes" in document, "skins" in document) == ((bone != "none"),) * 2
    times = sample_times(1.1, True)
    result = harness.gltf_check([{"file": out, "samples": [{"animation": "walk", "times": times}]}])[0]
    assert (result["validator"]["numErrors"], result["validator"]["numWarnings"]) == (0, 0), result["validator"]["messages"]
    fk = vhc_fk(source, "Humanoid", "walk", times)
    frames = result["three"]["samples"][0]["frames"]
    worst = max(np.linalg.norm(np.subtract(f["joints"][j], p)) for f, e in zip(frames, fk) for j, p in e.items())
    assert worst <= AGREEMENT * vhdsl_height(source)


def vhdsl_height(path) -> float:
    import vhdsl

    return vhdsl.load(path).skeleton().height


def test_a_failed_compile_leaves_an_existing_output_untouched(tmp_path):
    out = tmp_path / "walk.glb"
    out.write_bytes(b"old")
    source = ROOT / "examples" / "walk.vh"
    assert vhc_main("compile", source, "-o", out, "--motion", "nope")[0] == 2
    assert vhc_main("compile", source, "-o", out, "--x3d-version", "3.3")[0] == 2
    bad = tmp_path / "bad.vh"
    bad.write_text("use humanoid\nmotion m of Humanoid { duration 1 s; key 0 % { l_knee.rx = 400 deg } }\n")
    assert vhc_main("compile", bad, "-o", out)[0] == 1
    assert out.read_bytes() == b"old"
