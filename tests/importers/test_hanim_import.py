"""H-Anim import (vhdsl/importers/hanim.py): X3D figures -> .vh, read back.

The importer is called directly (``to_text`` / ``read``); test_hanim_classic.py tests
the registry (`vhc import`, every command reading .x3d directly).

* vhc's own X3D output of every example and fixture (4.0 and 3.3, XML and classic)
  imports to a skeleton whose rest joint positions are the file's joint centres and
  vhc's own FK (≤ 1e-9 m: the rest pose is written with round-trip digits), with the
  same limits and every motion;
* the real files in tests/importers/data (the Web3D LOA-3 reference skeleton and the
  animated JinLOA4) import, compile back to X3D, and X_ITE puts every joint of the
  recompiled file where it puts the original's, at 7 times of each of JinLOA4's nine
  animations (one X_ITE process for all);
* broken files get a diagnostic at their own line and column, never a traceback.
"""

from __future__ import annotations

import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from tests.backends.conftest import FIXTURES, vhc
from tests.conftest import ROOT, example_files

sys.path.insert(0, str(ROOT / "tests" / "consumers"))
import harness  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"
JIN = DATA / "JinLOA4.x3d"
LOA3 = DATA / "HAnimSpecificationLOA3Invisible.x3d"
AGREEMENT = 1e-4  # × height


def source_of(path: Path):
    from vhdsl.source import SourceFile

    data = Path(path).read_bytes()
    return SourceFile(str(path), data.decode("utf-8"), data)


def imported(path: Path, folder: Path) -> Path:
    """``path`` imported to a .vh file in ``folder`` (what `vhc import` writes)."""
    from vhdsl.importers import hanim

    text, diagnostics = hanim.to_text(source_of(path))
    assert text is not None and not [d for d in diagnostics if d.is_error], diagnostics
    out = folder / (Path(path).stem + ".vh")
    out.write_text(text, encoding="utf-8")
    return out


def _own_outputs(tmp_path_factory):
    """(source, motion, x3d path) for every example and fixture motion, 4.0 and 3.3, in
    X3D XML (.x3d) and the classic encoding (.x3dv)."""
    import vhdsl
    from vhdsl.cli import main

    folder = tmp_path_factory.mktemp("own")
    out = []
    for path in example_files() + sorted(FIXTURES.glob("*.vh")):
        model = vhdsl.load(path)
        for motion in [n for n in model.motion_names if n in model.program.local_motions]:
            for version in ("4.0", "3.3"):
                for suffix in (".x3d", ".x3dv"):
                    target = folder / f"{path.stem}-{motion}-{version}{suffix}"
                    assert main(["compile", str(path), "-o", str(target), "--motion", motion, "--x3d-version", version]) == 0
                    out.append((path, motion, target))
            target = folder / f"{path.stem}-{motion}-hanim11.wrl"  # VRML97, H-Anim 1.1 PROTOs
            assert main(["compile", str(path), "-o", str(target), "--motion", motion, "--vrml-hanim"]) == 0
            out.append((path, motion, target))
    return out


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    folder = tmp_path_factory.mktemp("own-vh")
    return [(source, motion, x3d, imported(x3d, folder)) for source, motion, x3d in _own_outputs(tmp_path_factory)]


def test_own_output_imports_to_the_same_skeleton_and_limits(own):
    import vhdsl

    for source, motion, x3d, vh in own:
        original = vhdsl.load(source).motion(motion)
        imported = vhdsl.load(vh)
        sk, ik = original.skeleton, imported.skeleton()
        assert ik.joint_names == sk.joint_names, x3d  # vhc's names come back (vhdsl_name metadata)
        rest = ik.rest_pose().positions[0]
        if x3d.suffix == ".x3d":
            centres = {e.get("DEF"): np.array(e.get("center").split(), dtype=float) for e in ET.parse(x3d).getroot().iter("HAnimJoint") if e.get("center")}
            for name, position in zip(ik.joint_names, rest):
                assert np.abs(position - centres[f"hanim_{name}"]).max() <= 1e-9, (x3d, name)
        # the rest pose is written with round-trip digits: vhc's own FK comes back
        assert np.abs(rest - sk.rest_pose().positions[0]).max() <= 1e-9, x3d
        assert_same_limits(sk, ik, x3d)
        assert [m for m in imported.motion_names] == [motion]


def assert_same_limits(sk, ik, where, skip=()):
    """The imported skeleton ``ik`` has the limits of ``sk`` (the original), about the
    same axes, to 1e-12 rad (the joints named in ``skip`` aside)."""
    for joint in ik.joints:
        if joint.name in skip:
            continue
        mine = sorted((round(float(lo), 12), round(float(hi), 12)) for d in joint.dofs for lo, hi in [tuple(ik.dof_limits[d])] if ik.dof_kind[d] == "rotation" and np.isfinite(lo))
        dofs = [d for d in sk.joints[sk.joint_index(joint.name)].dofs if sk.dof_kind[d] == "rotation"]
        theirs = []
        if any(np.isfinite(sk.dof_limits[d][0]) or np.isfinite(sk.dof_limits[d][1]) for d in dofs):
            for d in dofs:  # an unlimited DOF beside limited ones is written as ±π; a negated axis flips
                lo, hi = (float(x) if np.isfinite(x) else float(np.sign(x)) * np.pi for x in sk.dof_limits[d])
                lo, hi = (lo, hi) if np.asarray(sk.dof_axis[d]).sum() > 0 else (-hi, -lo)
                theirs.append((round(lo, 12), round(hi, 12)))
        assert mine == sorted(theirs), (where, joint.name, mine, theirs)


def test_own_vrml_hanim_skeletons_come_back(tmp_path):
    """Every stdlib and example skeleton (with or without a motion) written as a VRML97
    H-Anim 1.1 figure (`--vrml-hanim`) imports to the same joints (its .vh names, from
    the DEF names), the same rest FK (≤ 1e-9 m), the same limits and segment masses."""
    import vhdsl
    from vhdsl.cli import main

    count = 0
    for path in example_files():
        model = vhdsl.load(path)
        for name in model.program.local_skeletons:
            target = tmp_path / f"{path.stem}-{name}.wrl"
            assert main(["compile", str(path), "-o", str(target), "--skeleton", name, "--vrml-hanim"]) == 0
            assert "PROTO Joint [" in target.read_text(encoding="utf-8")
            sk, ik = model.skeleton(name), vhdsl.load(imported(target, tmp_path)).skeleton()
            assert ik.joint_names == sk.joint_names, target
            assert np.abs(ik.rest_pose().positions[0] - sk.rest_pose().positions[0]).max() <= 1e-9, target
            assert_same_limits(sk, ik, target)
            assert [s.mass for s in ik.segments] == pytest.approx([s.mass for s in sk.segments], rel=1e-12), target
            count += 1
    assert count >= 3  # humanoid.vh, hanim_loa1.vh and the examples' own skeletons


def test_own_motions_come_back(own):
    """At the imported motion's keys (the interpolators' keys) every joint is where
    vhc's FK of the original puts it, to the 1e-4·H budget: the keys are the browser's
    (exact ones the motion's own, sampled ones vhc's pose at a joint's own key times;
    a joint between its keys is interpolated as a browser would). Measured: ≤ 2.3e-5·H
    (the walk's sampled joints), ≤ 1e-6·H on the exact ones."""
    import vhdsl

    for source, motion, x3d, vh in own:
        original = vhdsl.load(source).motion(motion)
        imported = vhdsl.load(vh).motion(motion)
        times = imported.key_times()
        times = times[times < original.duration * (1 - 1e-5)]
        a = original.skeleton.forward(original.sample(times=times).values).positions
        b = imported.skeleton.forward(imported.sample(times=times).values).positions
        assert np.abs(a - b).max() <= AGREEMENT * original.skeleton.height, x3d


@pytest.fixture(scope="module")
def real(tmp_path_factory):
    """The test-data files imported (`vhc import`) and compiled back, one X3D per
    JinLOA4 animation, plus the originals with only that animation's TimeSensor on."""
    import subprocess

    folder = tmp_path_factory.mktemp("real")
    out = {}
    for path in (LOA3, JIN):
        out[path.stem] = imported(path, folder)
    # independent classic-encoding input: Castle's converter, imported and compiled back too
    classic = folder / "JinLOA4.x3dv"
    with open(classic, "wb") as handle:
        subprocess.run(["tovrmlx3d", "--encoding", "classic", str(JIN)], stdout=handle, stderr=subprocess.DEVNULL, check=True, timeout=300)
    out["JinLOA4-classic"] = imported(classic, folder)
    text = JIN.read_text(encoding="utf-8")
    timers = re.findall(r"<TimeSensor DEF='([^']+)' cycleInterval='([^']+)'", text)
    assert len(timers) == 9
    pairs, extra = [], []
    for timer, cycle in timers:
        alone = folder / f"JinLOA4-{timer}.x3d"
        alone.write_text(re.sub(r"<TimeSensor DEF='(?!%s')" % re.escape(timer), "<TimeSensor enabled='false' DEF='", text), encoding="utf-8")
        motion = re.sub(r"(?i)[-_]?timer$", "", timer)
        back = folder / f"JinLOA4-{motion}-back.x3d"
        result = vhc("compile", out["JinLOA4"], "-o", back, "--motion", motion)
        assert result.returncode == 0, result.stderr
        times = [round(float(cycle) * f, 6) for f in (0.05, 0.21, 0.37, 0.52, 0.68, 0.83, 0.97)]
        pairs.append((alone, back, times))
        from_classic = folder / f"JinLOA4-{motion}-classic-back.x3d"
        result = vhc("compile", out["JinLOA4-classic"], "-o", from_classic, "--motion", motion)
        assert result.returncode == 0, result.stderr
        extra.append((len(pairs) - 1, from_classic, times))
    loa3 = folder / "LOA3-back.x3d"
    assert vhc("compile", out[LOA3.stem], "-o", loa3).returncode == 0
    pairs.append((LOA3, loa3, [0.0]))
    results = harness.xite_sample([(p, t) for a, b, t in pairs for p in (a, b)] + [(p, t) for _, p, t in extra])
    # each recompile of the classic import is compared with the original it comes from
    classic_results = {k: results[2 * len(pairs) + n] for n, (k, _, _) in enumerate(extra)}
    return out, pairs, results[: 2 * len(pairs)] + [classic_results]


def test_real_files_import_and_compile_back(real):
    out, pairs, results = real
    results = results[:-1]
    for a, b, _ in pairs:
        for result in (results[2 * pairs.index((a, b, _))], results[2 * pairs.index((a, b, _)) + 1]):
            assert result["loaded"], result["error"]
            assert harness.xite_problems(result) == []
    text = out["JinLOA4"].read_text(encoding="utf-8")
    assert text.count("\nmotion ") == 9 and "dof tx, ty, tz, rz, rx, ry" in text


def test_xite_agrees_on_the_original_and_the_recompiled_figure(real):
    """Every joint of the imported skeleton, read back by X_ITE from the original file
    (its own names: LOA-3's are 2006 names) and from the recompiled one (2.0 names), at
    every sample time of every animation: ≤ 1e-4·H apart (measured ≤ 1.3e-6·H). Also
    for JinLOA4 converted to the classic encoding by tovrmlx3d, imported from that
    .x3dv and compiled back."""
    import vhdsl
    from vhdsl import hanim

    out, pairs, results = real
    classic = results[-1]
    assert len(classic) == 9
    for k, (a, b, times) in enumerate(pairs):
        old_names = a.name.startswith("HAnimSpecification")
        skeleton = vhdsl.load(out[LOA3.stem if old_names else "JinLOA4"]).skeleton()
        original = results[2 * k]
        for back in [results[2 * k + 1]] + ([classic[k]] if k in classic else []):  # from the XML, from the .x3dv
            assert back["loaded"], back["error"]
            worst = 0.0
            for fa, fb in zip(original["frames"], back["frames"]):
                file_names = {(hanim.name_2_0("joint", n) or n) if old_names else n: n for n in fa["joints"]}
                for joint in skeleton.joint_names:
                    assert joint in file_names and joint in fb["joints"], (a.name, joint)
                    worst = max(worst, float(np.linalg.norm(np.subtract(fa["joints"][file_names[joint]], fb["joints"][joint]))))
            assert len(original["frames"]) == len(back["frames"]) == len(times) >= (5 if len(times) > 1 else 1)
            assert worst <= AGREEMENT * skeleton.height, f"{a.name}: {worst / skeleton.height:.2e} H"


@pytest.mark.parametrize(
    "text, code, where",
    [
        ("<X3D><Scene><HAnimHumanoid name='h'><HAnimJoint containerField='skeleton' name='r'>\n<oops></HAnimJoint></Scene></X3D>", "VH630", ":2:"),
        ("<X3D><Scene><HAnimHumanoid name='h'><HAnimJoint USE='nothere' containerField='skeleton'/></HAnimHumanoid></Scene></X3D>", "VH631", ":1:37"),
        ("<X3D><Scene><Transform/></Scene></X3D>", "VH632", ":1:"),
        ("<X3D><Scene><HAnimHumanoid name='h'/></Scene></X3D>", "VH633", ":1:13"),
    ],
)
def test_broken_files_get_a_diagnostic_at_their_position(tmp_path, text, code, where):
    from vhdsl.diagnostics.render import RENDERERS
    from vhdsl.importers import hanim

    path = tmp_path / "broken.x3d"
    path.write_text(text, encoding="utf-8")
    source = source_of(path)
    for result in (hanim.read(source), hanim.to_text(source)):
        assert result[0] is None and [d.code for d in result[1]] == [code]
        line = RENDERERS["concise"](result[1], {source.path: source})
        assert f"broken.x3d{where}" in line, line


def test_the_ast_points_into_the_x3d_file():
    """read(): every node's span is the X3D element it comes from, so a diagnostic
    about an imported joint underlines its <HAnimJoint> in the .x3d."""
    from vhdsl.importers import hanim
    from vhdsl.syntax import ast

    source = source_of(LOA3)
    tree, _ = hanim.read(source)
    skeleton = next(i for i in tree.items if isinstance(i, ast.SkeletonDecl))
    knee = next(j for j in skeleton.items if isinstance(j, ast.JointDecl) and j.name.value == "l_knee")
    assert source.data[knee.span.start : knee.span.end] == b"<HAnimJoint"
    assert b"name='l_knee'" in source.data[knee.span.start : knee.span.start + 200]
    assert knee.name.span == knee.span


def test_names_map_to_2_0_and_keep_the_file_s(tmp_path):
    text = imported(LOA3, tmp_path).read_text(encoding="utf-8")
    assert "joint humanoid_root root" in text and 'original "HumanoidRoot"' in text
    assert "joint l_talocrural of l_knee" in text and 'original "l_ankle"' in text
    assert "segment l_talus" in text and 'original "l_hindfoot"' in text
