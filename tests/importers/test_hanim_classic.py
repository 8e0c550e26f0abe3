"""H-Anim files read by every command, and the classic encoding / VRML97 readers.

* the registry: `vhc import` of every H-Anim suffix writes `vhc fmt`'s layout; `vhc
  check|info|fk|compile` and `vhdsl.load` read a .x3d / .x3dv / .wrl directly, with
  diagnostics at the foreign file's lines; a folder walk reads .vh and .bvh but an
  H-Anim file only when a configuration's `extend-include` names it; gzip (by its
  bytes, whatever the suffix) is expanded, a broken or cut archive is VH638;
* the classic reader on independent input: Castle's `tovrmlx3d --encoding classic`
  conversions of the two test-data figures import to the skeleton and motions the XML
  gives (tovrmlx3d writes single-precision values: ≤ 1e-6 m apart);
* hostile and broken classic files: a diagnostic with its code at line:column, never
  a traceback.
"""

from __future__ import annotations

import gzip
import re
import subprocess

import numpy as np
import pytest

from tests.backends.conftest import vhc
from tests.importers.test_hanim_import import JIN, LOA3, source_of


def import_cli(path, tmp_path, name="out.vh"):
    out = tmp_path / name
    result = vhc("import", path, "-o", out)
    assert result.returncode == 0, result.stderr
    return out


@pytest.fixture(scope="module")
def classic(tmp_path_factory):
    """tovrmlx3d's classic-encoding conversions of the test-data figures."""
    folder = tmp_path_factory.mktemp("classic")
    out = {}
    for path in (LOA3, JIN):
        target = folder / (path.stem + ".x3dv")
        with open(target, "wb") as handle:
            subprocess.run(["tovrmlx3d", "--encoding", "classic", str(path)], stdout=handle, stderr=subprocess.DEVNULL, check=True, timeout=300)
        out[path.stem] = target
    return out


def test_vhc_import_writes_the_formatter_s_layout(tmp_path):
    from vhdsl.format import format_text

    out = import_cli(LOA3, tmp_path)
    text = out.read_text(encoding="utf-8")
    assert format_text(text, "x.vh") == text
    assert "\n\n    joint sacroiliac of humanoid_root {" in text  # fmt's blank line between joints


def test_every_command_reads_an_x3d_file(tmp_path):
    import vhdsl

    vh = import_cli(LOA3, tmp_path)
    for command in (("check",), ("info",), ("fk", "--times", "0"), ("lint", "--select", "VH0")):
        result = vhc(*command, LOA3)
        assert result.returncode == 0, (command, result.stderr)
    fk = vhc("fk", LOA3, "--times", "0", "--format", "json")
    assert '"humanoid_root"' in fk.stdout
    back = tmp_path / "back.x3d"
    assert vhc("compile", LOA3, "-o", back).returncode == 0 and b"HAnimHumanoid" in back.read_bytes()
    direct, converted = vhdsl.load(LOA3).skeleton(), vhdsl.load(vh).skeleton()
    assert direct.joint_names == converted.joint_names
    assert np.abs(direct.rest_pose().positions - converted.rest_pose().positions).max() == 0.0


def test_diagnostics_point_into_the_foreign_file(tmp_path):
    """A lint finding about an imported segment is at its <HAnimSegment> line."""
    result = vhc("lint", LOA3, "--format", "concise", "--select", "VH204")
    lines = [line for line in result.stdout.splitlines() + result.stderr.splitlines() if "VH204" in line]
    assert lines, result.stdout + result.stderr
    path, line = lines[0].split(":")[0], int(lines[0].split(":")[1])
    assert path.endswith("HAnimSpecificationLOA3Invisible.x3d")
    assert "HAnimSegment" in LOA3.read_text(encoding="utf-8").splitlines()[line - 1]


def test_a_folder_walk_reads_h_anim_files_only_when_included(tmp_path):
    from vhdsl.discovery import collect_files
    from vhdsl.rules.config import ConfigFinder

    (tmp_path / "figs").mkdir()
    (tmp_path / "a.vh").write_text("skeleton A {\n    joint r root {\n        at (0, 1, 0) m\n    }\n}\n", encoding="utf-8")
    for name in ("figs/fig.x3d", "figs/out.wrl", "m.bvh"):
        (tmp_path / name).write_bytes(b"")

    def found():
        finder = ConfigFinder()
        files, _ = collect_files([str(tmp_path)], skip=finder.skip, gitignore=False, include=finder.include)
        return sorted(p.replace(str(tmp_path) + "/", "") for p in files)

    assert found() == ["a.vh", "m.bvh"]
    (tmp_path / "vhc.toml").write_text('extend-include = ["figs/*.x3d"]\n', encoding="utf-8")
    assert found() == ["a.vh", "figs/fig.x3d", "m.bvh"]


def test_gzip_is_expanded_and_a_broken_archive_is_a_diagnostic(tmp_path):
    from vhdsl.importers import import_text

    reference, _, _ = import_text(LOA3)
    data = LOA3.read_bytes()
    for name in ("fig.x3d.gz", "fig.x3dz", "fig.x3d"):  # the last: gzip bytes under a plain suffix
        path = tmp_path / name
        path.write_bytes(gzip.compress(data, mtime=0))
        text, diagnostics, _ = import_text(path)
        assert text.split("\n", 1)[1] == reference.split("\n", 1)[1], name
    cut = tmp_path / "cut.wrl.gz"
    cut.write_bytes(gzip.compress(data, mtime=0)[:2000])
    result = vhc("import", cut)
    assert result.returncode == 1 and "error[VH638]" in result.stderr and "Traceback" not in result.stderr


def _skeletons(a, b):
    import vhdsl

    return vhdsl.load(a).skeleton(), vhdsl.load(b).skeleton()


def test_tovrmlx3d_classic_conversions_import_like_the_xml(classic):
    """Independent classic-encoding input (Castle's converter): the same joints, rest
    positions (≤ 1e-6 m: it writes single precision), DOFs and motion keys."""
    import vhdsl

    for xml in (LOA3, JIN):
        a, b = _skeletons(xml, classic[xml.stem])
        assert a.joint_names == b.joint_names and a.dof_names == b.dof_names
        assert np.abs(a.rest_pose().positions - b.rest_pose().positions).max() <= 1e-6
    ma, mb = vhdsl.load(JIN), vhdsl.load(classic[JIN.stem])
    assert ma.motion_names == mb.motion_names and len(ma.motion_names) == 9
    for name in ma.motion_names:
        x, y = ma.motion(name), mb.motion(name)
        times = np.linspace(0, x.duration, 7)
        px = x.skeleton.forward(x.sample(times=times).values).positions
        py = y.skeleton.forward(y.sample(times=times).values).positions
        assert np.abs(px - py).max() <= 1e-5 * x.skeleton.height, name


VRML_FIGURE = b"""#VRML V2.0 utf8
# a tiny H-Anim 1.1 figure, as VRML97 files declare it
EXTERNPROTO Humanoid [ field SFString name exposedField MFNode humanoidBody exposedField MFNode joints exposedField SFVec3f translation ] "Humanoid.wrl#Humanoid"
PROTO Joint [ exposedField SFString name "" exposedField SFVec3f center 0 0 0 exposedField SFRotation rotation 0 0 1 0
              exposedField MFFloat llimit [ ] exposedField MFFloat ulimit [ ] exposedField MFNode children [ ] ]
{ Transform { center IS center rotation IS rotation children IS children } }
PROTO Segment [ exposedField SFString name "" exposedField SFFloat mass 0 exposedField MFNode children [ ] ] { Group { children IS children } }
PROTO Site [ exposedField SFString name "" exposedField SFVec3f translation 0 0 0 ] { Transform { translation IS translation } }
DEF Fig Humanoid {
  name "fig"
  humanoidBody [
    DEF hanim_HumanoidRoot Joint { name "HumanoidRoot" center 0 0.9 0
      children [
        Segment { name "sacrum" mass 2 children [ Shape { geometry Box { size 0.1 0.1 0.1 } } ] }
        DEF hanim_l_hip Joint { name "l_hip", center 0.1 0.85 0,
          children [ DEF hanim_l_knee Joint { name "l_knee" center 0.1 0.45 0
            llimit [ -2.5 0 0 ] ulimit [ 0 0 0 ]
            children [ Segment { name "l_calf" children [ Site { name "l_lateral_malleolus" translation 0.12 0.05 0 } ] } ] } ] }
      ]
    }
  ]
  joints [ USE hanim_HumanoidRoot USE hanim_l_hip USE hanim_l_knee ]
}
DEF Clock TimeSensor { cycleInterval 2 loop TRUE }
DEF KneeTurn OrientationInterpolator { key [ 0 0.5 1 ] keyValue [ 1 0 0 0, 1 0 0 -1.2, 1 0 0 0 ] }
ROUTE Clock.fraction_changed TO KneeTurn.set_fraction
ROUTE KneeTurn.value_changed TO hanim_l_knee.set_rotation
"""


def test_a_vrml97_h_anim_1_1_figure(tmp_path):
    """PROTO/EXTERNPROTO Humanoid/Joint/Segment/Site, DEF/USE, IS, commas, comments;
    1.1 names mapped to 2.0; the interpolator's keys come back exactly."""
    import vhdsl

    path = tmp_path / "fig.wrl"
    path.write_bytes(VRML_FIGURE)
    text = import_cli(path, tmp_path).read_text(encoding="utf-8")
    assert "joint humanoid_root root" in text and 'original "HumanoidRoot"' in text
    assert "joint l_femoral_head of humanoid_root" in text or "joint l_hip of humanoid_root" in text
    assert "rx [-2.5 rad, 0 rad]" in text and "site l_lateral_malleolus" in text
    model = vhdsl.load(path)
    skeleton = model.skeleton()
    rest = dict(zip(skeleton.joint_names, skeleton.rest_pose().positions[0]))
    assert np.allclose(rest["humanoid_root"], [0, 0.9, 0]) and np.allclose(rest[skeleton.joint_names[2]], [0.1, 0.45, 0])
    motion = model.motion("Clock")
    assert motion.duration == 2.0 and motion.loop
    pose = motion.sample(times=np.array([1.0])).values
    assert abs(pose[0, skeleton.dof_names.index(f"{skeleton.joint_names[2]}.rx")] + 1.2) < 1e-12


JOINT_TREE = b"""#VRML V2.0 utf8
# H-Anim 1.0 style: Joint and Segment PROTOs, no Humanoid node
PROTO Joint [ exposedField SFString name "" exposedField SFVec3f center 0 0 0 exposedField SFRotation rotation 0 0 1 0
  exposedField MFNode children [ ] exposedField MFFloat llimit [ ] exposedField MFFloat ulimit [ ] ]
{ Transform { center IS center rotation IS rotation children IS children } }
PROTO Segment [ exposedField SFString name "" exposedField MFNode children [ ] exposedField SFFloat mass 0 ] { Group { children IS children } }
NavigationInfo { type "EXAMINE" }
DEF hanim_HumanoidRoot Joint { name "HumanoidRoot" center 0 0.9 0 children [
  DEF hanim_l_hip Joint { name "l_hip" center 0.1 0.9 0 children [
    DEF hanim_l_knee Joint { name "l_knee" center 0.1 0.5 0 llimit [ 0 0 0 ] ulimit [ 2.5 0 0 ] children [
      DEF hanim_l_ankle Joint { name "l_ankle" center 0.1 0.08 0 }
      Segment { name "l_calf" mass 3.5 }
    ] }
  ] }
] }
DEF Bend TimeSensor { cycleInterval 2 loop TRUE }
DEF BendKnee OrientationInterpolator { key [ 0 0.5 1 ] keyValue [ 1 0 0 0, 1 0 0 1.2, 1 0 0 0 ] }
ROUTE Bend.fraction_changed TO BendKnee.set_fraction
ROUTE BendKnee.value_changed TO hanim_l_knee.set_rotation
"""


def test_a_joint_tree_without_a_humanoid(tmp_path):
    """A VRML97 H-Anim 1.0-style figure with no Humanoid node: its top Joint is the
    root, the tree, limits, masses and the motion ROUTEd to it are imported, and a note
    says there was no Humanoid."""
    import vhdsl

    path = tmp_path / "tree.wrl"
    path.write_bytes(JOINT_TREE)
    text = import_cli(path, tmp_path).read_text(encoding="utf-8")
    assert "no Humanoid node: the Joint tree of `HumanoidRoot` is the figure" in text
    model = vhdsl.load(path)
    skeleton = model.skeleton()
    assert skeleton.joint_names == ["humanoid_root", "l_hip", "l_knee", "l_talocrural"]
    rest = skeleton.rest_pose().positions[0]
    assert np.abs(rest - [[0, 0.9, 0], [0.1, 0.9, 0], [0.1, 0.5, 0], [0.1, 0.08, 0]]).max() < 1e-12
    knee = skeleton.dof_names.index("l_knee.rx")
    assert tuple(skeleton.dof_limits[knee]) == (0.0, 2.5) and skeleton.segments[0].mass == 3.5
    pose = model.motion("Bend").sample(times=np.array([1.0])).values
    assert abs(pose[0, knee] - 1.2) < 1e-12


@pytest.mark.parametrize(
    "text, code, where",
    [
        (b"#VRML V2.0 utf8\nTransform { children [\n  Shape { }\n", "VH634", ":4:1"),
        (b"#VRML V2.0 utf8\nWorldInfo { title \"never closed }\n", "VH635", ":2:19"),
        (b"#VRML V1.0 ascii\nSeparator { }\n", "VH636", ":1:1"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ USE nowhere ] }\n", "VH631", ":2:32"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ HAnimJoint { center 0 \"zero\" 0 } ] }\n", "VH634", ":2:50"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ HAnimJoint { center 0 1 } ] }\n", "VH637", ":2:28"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ HAnimJoint { center 0 1e999 0 } ] }\n", "VH637", ":2:28"),
        (b"#X3D V3.3 utf8\nGroup { children [ ] }\n", "VH632", ":"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { }\n", "VH633", ":2:1"),
        (b"#X3D V3.3 utf8\nPROTO P [ field SFFloat x 0 ] { Group { } }\nP { x IS }\n", "VH634", ":3:10"),
        (b"#X3D V3.3 utf8\n" + b"Group { children [ " * 5000, "VH639", ":2:"),
        (b"#X3D V3.3 utf8\nROUTE a.b TO\n", "VH634", ":3:1"),
        (b"#X3D V3.3 utf8\nGroup { children [ \x01 ] }\n", "VH634", ":2:20"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ DEF J HAnimJoint { } ] }\nDEF T TimeSensor { cycleInterval -1 }\nDEF I OrientationInterpolator { key [0 1] keyValue [0 0 1 0, 0 0 1 1] }\n"
         b"ROUTE T.fraction_changed TO I.set_fraction ROUTE I.value_changed TO J.set_rotation\n", "VH637", ":3:7"),
        (b"#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ DEF J HAnimJoint { } ] }\nDEF T TimeSensor { }\nDEF I OrientationInterpolator { key [0 1] keyValue [0 0 1 0, 0 0 1] }\n"
         b"ROUTE T.fraction_changed TO I.set_fraction ROUTE I.value_changed TO J.set_rotation\n", "imports", ":"),
        (b"", "VH632", ":"),
    ],
)
def test_broken_classic_files_get_a_diagnostic(tmp_path, text, code, where):
    from vhdsl.diagnostics.render import RENDERERS
    from vhdsl.importers import hanim

    path = tmp_path / "broken.x3dv"
    path.write_bytes(text)
    source = source_of(path)
    for result in (hanim.read(source), hanim.to_text(source)):
        if code == "imports":  # a track with a key value short: noted (VH640), not imported
            assert result[0] is not None and [d.code for d in result[1]] == ["VH640"] and "key values" in result[1][0].message
            continue
        assert result[0] is None and [d.code for d in result[1]] == [code], result[1]
        line = RENDERERS["concise"](result[1], {source.path: source})
        assert f"broken.x3dv{where}" in line, line
    result = vhc("import", path)
    assert "Traceback" not in result.stderr and result.returncode in (0, 1)


def test_a_big_number_list_is_read_whole(tmp_path):
    """A skin of 200,000 points in one list beside a figure (the one-match number path;
    its speed is measured by benchmarks/hanim_import.py), then a broken one."""
    from vhdsl.importers import hanim

    points = " ".join(f"{i * 1e-6:.6f} 0.5 0.25," for i in range(200_000))
    head = "#X3D V3.3 utf8\nHAnimHumanoid { skeleton [ HAnimJoint { name \"HumanoidRoot\" center 0 1 0 } ]\n"
    path = tmp_path / "big.x3dv"
    path.write_bytes(f"{head} skinCoord Coordinate {{ point [ {points} ] }} }}\n".encode())
    plan, diagnostics = hanim.plan_of(source_of(path))
    assert plan is not None and [j.name for j in plan.joints] == ["humanoid_root"]
    path.write_bytes(f"{head} skinCoord Coordinate {{ point [ {points} 1.5x ] }} }}\n".encode())
    plan, diagnostics = hanim.plan_of(source_of(path))
    assert plan is None and diagnostics[0].code == "VH634"


def test_hanim_motion_comes_back_as_a_dense_motion(tmp_path):
    """vhc's own `--animation hanim-motion` output of every example and fixture motion
    (XML and classic): one dense motion at 1 / frameDuration whose every frame puts the
    joints where vhc's FK of the original does (to the file's 6 decimals: ≤ 1e-6·H), and
    a free joint's columns are the file's own numbers, character for character. The
    limits come back, except for a joint the original's own frames take outside them
    (a slerp between in-limit keys can leave the box: the fixture `swing`'s l_shoulder,
    ~12° at 2.175 s), whose limits the importer may drop, saying so."""
    import re

    import vhdsl
    from tests.backends.conftest import FIXTURES
    from tests.conftest import example_files
    from tests.importers.test_hanim_import import assert_same_limits

    checked, left_out = 0, set()
    for path in example_files() + sorted(FIXTURES.glob("*.vh")):
        model = vhdsl.load(path)
        for name in [n for n in model.motion_names if n in model.program.local_motions]:
            for suffix in (".x3d", ".x3dv"):
                x3d = tmp_path / f"{path.stem}-{name}{suffix}"
                assert vhc("compile", path, "-o", x3d, "--motion", name, "--animation", "hanim-motion").returncode == 0
                text = import_cli(x3d, tmp_path, f"{path.stem}-{name}{suffix}.vh").read_text(encoding="utf-8")
                assert "frames {|" in text and "HAnimMotion" not in text.split("skeleton")[0]
                original, back = model.motion(name), vhdsl.load(tmp_path / f"{path.stem}-{name}{suffix}.vh").motion(name)
                data = x3d.read_text(encoding="utf-8")
                frame = float(re.search(r"frameDuration[=' ]+([0-9.e-]+)", data).group(1))
                frames = round(back.duration / frame) + 1
                assert abs(back.duration - (frames - 1) * frame) < 1e-9 and back.loop == original.loop
                # frame i: i·duration/M in the original (what was written), i·frameDuration
                # in the file (frameDuration has 12 decimals: a motion that jumps at a
                # frame time must be sampled on the same side of the jump)
                step = original.duration / (frames - 1) if frames > 1 else 0.0
                values = original.sample(times=np.arange(frames) * step).values
                a = original.skeleton.forward(values).positions
                b = back.skeleton.forward(back.sample(times=np.arange(frames) * frame).values).positions
                assert np.abs(a - b).max() <= 1e-6 * original.skeleton.height, (x3d.name, np.abs(a - b).max())
                sk = original.skeleton
                beyond = np.maximum(sk.dof_limits[:, 0] - values, 0) + np.maximum(values - sk.dof_limits[:, 1], 0)
                outside = {sk.joints[j].name for j in sk.dof_joint[(beyond > 1e-9).any(axis=0)]}
                dropped = set(re.findall(r"joint (\w+): its motions go outside its own llimit/ulimit", text))
                assert dropped <= outside, (x3d.name, dropped, outside)
                assert_same_limits(sk, back.skeleton, x3d, skip=outside)
                left_out |= {(path.stem, name, j) for j in outside}
                checked += 1
    assert checked >= 10
    assert left_out <= {("interpolations", "swing", "l_shoulder")}  # measured: the only one; every other joint's limits are checked
    values = re.search(r"values='([^']*)'", (tmp_path / "walk-walk.x3d").read_text(encoding="utf-8")).group(1).split()
    table = (tmp_path / "walk-walk.x3d.vh").read_text(encoding="utf-8").split("frames {|")[1].split("|}")[0].split()
    assert values[3:6] == table[3:6]  # humanoid_root's Z X Y rotation of frame 0, as written


def test_hanim_motion_fields_that_do_not_make_a_table_are_noted(tmp_path):
    from vhdsl.importers import hanim

    head = "<X3D version='4.0'><Scene><HAnimHumanoid name='h'><HAnimJoint DEF='r' name='r' containerField='skeleton'/>"
    cases = {
        "values='1 2 3 4'": "not whole frames",
        "values='1 2 3 4 5 6' channels='3 Zrotation Xrotation Spin'": "is not a count",
        "values='1 2 3' joints='nobody'": "not in the skeleton",
    }
    for fields, message in cases.items():
        base = "joints='r' channels='3 Zrotation Xrotation Yrotation' frameDuration='0.1'"
        given = dict(re.findall(r"(\w+)='([^']*)'", base)) | dict(re.findall(r"(\w+)='([^']*)'", fields))
        attrs = " ".join(f"{k}='{v}'" for k, v in given.items())
        path = tmp_path / "m.x3d"
        path.write_text(f"{head}<HAnimMotion containerField='motions' name='m' {attrs}/></HAnimHumanoid></Scene></X3D>", encoding="utf-8")
        tree, diagnostics = hanim.read(source_of(path))
        assert tree is not None and any(message in d.message for d in diagnostics), (fields, [d.message for d in diagnostics])
    path.write_text(f"{head}<HAnimMotion containerField='motions' joints='r' channels='1 Xrotation' values='1 2' frameDuration='-1'/></HAnimHumanoid></Scene></X3D>", encoding="utf-8")
    tree, diagnostics = hanim.read(source_of(path))
    assert tree is None and diagnostics[0].code == "VH637"


def test_a_real_vrml97_h_anim_1_1_robot(tmp_path):
    """choreonoid's SR1.wrl (tests/importers/data/SOURCES.md): Humanoid/Joint/Segment
    PROTOs, joints placed by `translation` and named by DEF only, sensors among them.
    Its 30 joints come in, where the file's translations put them (Z up), and the module
    compiles back to X3D."""
    import vhdsl
    from tests.importers.test_hanim_import import DATA

    path = DATA / "SR1.wrl"
    text = import_cli(path, tmp_path, "SR1.vh").read_text(encoding="utf-8")
    assert text.startswith("// Imported by vhc from SR1.wrl (H-Anim, VRML97)")
    skeleton = vhdsl.load(path).skeleton()
    assert len(skeleton.joint_names) == 30 and skeleton.joint_names[:4] == ["WAIST", "WAIST_P", "WAIST_R", "CHEST"]
    rest = dict(zip(skeleton.joint_names, skeleton.rest_pose().positions[0]))
    assert np.allclose(rest["WAIST"], [0, 0, 0.7135], atol=1e-12)
    assert np.allclose(rest["CHEST"], [0, 0, 0.7135 + 0.176 + 0.35], atol=1e-12)
    assert np.allclose(rest["LARM_SHOULDER_P"], [0, 0.21, 0.7135 + 0.176 + 0.35], atol=1e-12)
    assert "mass 27 kg" in text
    back = tmp_path / "SR1.x3d"
    result = vhc("compile", tmp_path / "SR1.vh", "-o", back)
    assert result.returncode == 0, result.stderr
    again = vhdsl.load(back).skeleton()
    assert again.joint_names == skeleton.joint_names
    assert np.abs(again.rest_pose().positions - skeleton.rest_pose().positions).max() <= 1e-9
