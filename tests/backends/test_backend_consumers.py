"""Every stdlib and example file (and the backend fixtures), compiled to every target,
read by real software.

* X_ITE (npm x_ite + x_ite-node, in Node): all outputs load in ONE batch process with
  no error and no warning, and the joint world positions it computes at several times
  agree with `vhc fk` at the same times to 1e-4 of the body height.
* Castle's tovrmlx3d: no warning, except the two HAnim 2.0 fields this version does not
  know (``loa``, ``skeletalConfiguration``) in X3D 4.0 XML output.
* view3dscene renders the walk at three times to PNGs that show a figure.

The tools come from tests/consumers/install.sh (CI runs it); a missing tool is an
error, never a skip.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.backends.conftest import vhc
from tests.conftest import ROOT, example_files

sys.path.insert(0, str(ROOT / "tests" / "consumers"))
import harness  # noqa: E402  (tests/consumers is not a package)

TARGETS = {  # suffix -> extra compile arguments
    ".wrl": [],
    "_hanim.wrl": ["--vrml-hanim"],  # VRML97 as an H-Anim 1.1 figure (PROTO instances)
    ".x3d": [],
    "_33.x3d": ["--x3d-version", "3.3"],
    ".x3dv": [],
    "_33.x3dv": ["--x3d-version", "3.3"],
    "_hm.x3d": ["--animation", "hanim-motion"],  # for cases with a motion only
    "_hm.x3dv": ["--animation", "hanim-motion"],
}
HANIM_MOTION = ("_hm.x3d", "_hm.x3dv")
TOLERATED = re.compile(r'Unknown X3D field name \(unhandled X3D XML attribute\) "(loa|skeletalConfiguration)" in node "HAnimHumanoid"')
# What this tovrmlx3d (Castle 7.0-alpha) says about HAnimMotion output: it knows
# neither the node nor the humanoid's fields for it: in XML it skips them; its classic
# parser stops reading the file at `motionsEnabled` (asserted too). X_ITE plays both,
# and the 4.0 schema validates the XML.
TOVRMLX3D_HANIM_MOTION = [
    'Unknown X3D field name (unhandled X3D XML attribute) "loa" in node "HAnimHumanoid"',
    'Unknown X3D field name (unhandled X3D XML attribute) "motionsEnabled" in node "HAnimHumanoid"',
    'Unknown X3D node type "HAnimMotion"',
    'Unknown X3D field name (indicated by containerField value) "motions" by node "HAnimMotion" inside node "HAnimHumanoid"',
]
HANIM_MOTION_FPS = 30.0  # the default --fps
AGREEMENT = 1e-4  # × height


def _sample_times(duration: float, loop: bool) -> list[float]:
    # 0 first: a `once` motion starts at the first frame after loading. The others are
    # off the keys and off the sampling grid, and a loop is also sampled past one cycle.
    fractions = [0.0, 0.137, 0.291, 0.463, 0.618, 0.777, 0.912]
    times = [f * duration for f in fractions]
    if loop:
        times.append(1.35 * duration)
    else:
        times.append(duration + 0.5)
    return [round(t, 6) for t in times]


def _frame_times(step: float, frames: int, loop: bool) -> list[float]:
    """HAnimMotion output is exact at its frames (a browser slerps between them): sample
    whole frames at about the same cycle fractions, and past the end."""
    last = frames - 1
    picks = sorted({round(f * last) for f in (0.0, 0.137, 0.291, 0.463, 0.618, 0.777, 0.912)})
    times = [i * step for i in picks]
    times.append((round(1.35 * last) if loop else last + round(0.5 / step)) * step)
    return [round(t, 9) for t in times]


FIXTURES = sorted((ROOT / "tests" / "backends" / "fixtures").glob("*.vh"))


def _cases():
    """(source file, motion or None, skeleton, duration, loop, HAnimMotion frame step)
    for every stdlib and example file, and for the backend fixtures (rest rotations
    that turn, DH, mirrored limbs). The frame step: a frame table's 1 / rate, else the
    duration over round(duration · fps)."""
    import vhdsl

    out = []
    for path in example_files() + FIXTURES:
        model = vhdsl.load(path)
        local = [n for n in model.motion_names if n in model.program.local_motions]
        if local:
            for name in local:
                m = model.motion(name)
                step = 1.0 / m.rate if m.keys is None and m.rate else m.duration / round(m.duration * HANIM_MOTION_FPS)  # a composed motion: neither keys nor a rate
                out.append((path, name, m.skeleton.name, m.duration, m.loop, step))
        else:
            for name in model.program.local_skeletons:
                out.append((path, None, name, 0.0, False, None))
    return out


CASES = _cases()


def _case_id(case):
    path, motion, skeleton = case[:3]
    return f"{path.stem}-{motion or skeleton}"


def _suffixes(case):
    return [s for s in TARGETS if case[1] or s not in HANIM_MOTION]


def _times(case, suffix) -> list[float]:
    path, motion, skeleton, duration, loop, step = case
    if not motion:
        return [0.0]
    if suffix in HANIM_MOTION:
        return _frame_times(step, int(round(duration / step)) + 1, loop)
    return _sample_times(duration, loop)


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """Every case compiled to every target: {(case id, suffix): path}."""
    from vhdsl.cli import main

    folder = tmp_path_factory.mktemp("worlds")
    out = {}
    for case in CASES:
        path, motion, skeleton = case[:3]
        for suffix in _suffixes(case):
            extra = TARGETS[suffix]
            target = folder / f"{_case_id(case)}{suffix}"
            args = ["compile", str(path), "-o", str(target), *extra]
            args += ["--motion", motion] if motion else ["--skeleton", skeleton]
            assert main(args) == 0, f"vhc {' '.join(args)} failed"
            out[(_case_id(case), suffix)] = target
    return out


@pytest.fixture(scope="module")
def expected():
    """`vhc fk` positions at the sample times: {(case id, suffix): (times, [frame ->
    {joint: xyz}], height)} (one `vhc fk` per distinct set of times)."""
    import vhdsl

    out = {}
    for case in CASES:
        path, motion, skeleton = case[:3]
        height = vhdsl.load(path).skeleton(skeleton).height
        by_times: dict[tuple, list] = {}
        for suffix in _suffixes(case):
            times = _times(case, suffix)
            if tuple(times) not in by_times:
                args = ["fk", path, "--format", "json", "--times", ",".join(repr(t) for t in times)]
                args += ["--motion", motion] if motion else ["--skeleton", skeleton]
                result = vhc(*args)
                assert result.returncode == 0, result.stderr
                by_times[tuple(times)] = [f["positions"] for f in json.loads(result.stdout)["frames"]]
            out[(_case_id(case), suffix)] = (times, by_times[tuple(times)], height)
    return out


@pytest.fixture(scope="module")
def xite(compiled, expected):
    """One X_ITE process for every output (each load costs seconds)."""
    entries = [(path, expected[key][0]) for key, path in compiled.items()]
    results = harness.xite_sample(entries)
    return {key: result for key, result in zip(compiled, results)}


KEYS = [(_case_id(c), s) for c in CASES for s in _suffixes(c)]


@pytest.mark.parametrize("key", KEYS, ids=[f"{c}{s}" for c, s in KEYS])
def test_xite_loads_without_warnings(key, xite):
    result = xite[key]
    assert result["loaded"], result["error"]
    assert harness.xite_problems(result) == []
    assert result["notes"] == []


def written_name(joint: str, suffix: str) -> str:
    """The key X_ITE reports a .vh joint under: its name, or for X3D 3.3 its
    ISO/IEC 19774:2006 name — the DEF name when 2006 has none (the harness keys an
    unnamed HAnimJoint by DEF) —, or for the H-Anim 1.1 VRML97 output its 1.1 name."""
    if suffix.startswith("_33"):
        from vhdsl import hanim

        return hanim.name_2006("joint", joint) or f"hanim_{joint}"
    if suffix == "_hanim.wrl":  # H-Anim 1.1's name where it has one (the harness reads the Joint PROTO's `name`)
        from vhdsl.backends.vrml97 import hanim_11_name

        return hanim_11_name("joint", joint)
    return joint


@pytest.mark.parametrize("key", KEYS, ids=[f"{c}{s}" for c, s in KEYS])
def test_xite_joint_positions_agree_with_vhc_fk(key, xite, expected):
    times, frames, height = expected[key]
    result = xite[key]
    assert len(result["frames"]) == len(times)
    worst = 0.0
    for time, browser, fk in zip(times, result["frames"], frames):
        fk = {written_name(name, key[1]): position for name, position in fk.items()}
        assert set(browser["joints"]) >= set(fk), f"joints missing at t={time}: {set(fk) - set(browser['joints'])}"
        for name, position in fk.items():
            worst = max(worst, float(np.linalg.norm(np.subtract(browser["joints"][name], position))))
    assert worst <= AGREEMENT * height, f"max error {worst / height:.2e} H at {key}"


@pytest.mark.parametrize("key", KEYS, ids=[f"{c}{s}" for c, s in KEYS])
def test_tovrmlx3d_strict_parser(key, compiled):
    problems = harness.tovrmlx3d_check(compiled[key])
    if key[1] == "_hm.x3dv":  # the classic parser gives up at the first HAnimMotion field
        assert len(problems) == 1 and re.search(r'Error when reading, will skip the rest of X3D file: .*inside "HAnimHumanoid": got "motionsEnabled"', problems[0]), problems
        return
    if key[1] == "_hm.x3d":  # it knows no HAnimMotion: exactly these warnings, nothing else
        assert [p.split("Warning: X3D: ", 1)[-1] for p in problems] == TOVRMLX3D_HANIM_MOTION
        return
    if key[1] == ".x3d":  # X3D 4.0 XML: only HAnim 2.0's new fields may be unknown
        problems = [p for p in problems if not TOLERATED.search(p)]
    assert problems == []


@pytest.mark.parametrize("version", ["4.0", "3.3"])
def test_x3d_xml_validates_against_the_schema_of_its_version(version, compiled):
    """Every X3D XML output against the Web3D X3D XML Schema of its version
    (tests/backends/schemas), one xmllint process per version."""
    suffixes = ("_33.x3d",) if version == "3.3" else (".x3d", "_hm.x3d")
    files = [path for (_, s), path in compiled.items() if s in suffixes]
    assert len(files) == len(CASES) * len(suffixes) - (len(suffixes) - 1) * sum(1 for c in CASES if not c[1])
    problems = {f: p for f, p in harness.xsd_validate(files, version).items() if p}
    assert problems == {}


def test_every_example_motion_is_covered():
    motions = {c[1] for c in CASES if c[1]}
    assert {"walk", "gymnastics", "seed_right_leg", "mocap_sample"} <= motions
    assert len(_sample_times(1.0, True)) >= 5


RENDER_TIMES = (0.0, 0.3, 0.6)


def test_view3dscene_renders_the_walk(compiled, tmp_path_factory):
    """Screenshots of the walk at three times: each shows a figure, and they differ.
    Set VHDSL_RENDER_DIR to keep the PNGs."""
    import os

    folder = Path(os.environ.get("VHDSL_RENDER_DIR") or tmp_path_factory.mktemp("renders"))
    world = compiled[("walk-walk", ".wrl")]
    infos = []
    for t in RENDER_TIMES:
        png = folder / f"walk_{t:.1f}s.png"
        problems = harness.view3dscene_screenshot(world, t, png, geometry="400x300")
        assert problems == [], problems
        info = harness.png_info(png)
        assert (info["width"], info["height"]) == (400, 300)
        assert info["distinct_colors"] > 3 and 0.01 < info["foreground_fraction"] < 0.6, info
        infos.append(png.read_bytes())
    assert len(set(infos)) == 3, "the three frames are identical: the walk did not move"
