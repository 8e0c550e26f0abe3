"""`vhc lsp` tested as an editor uses it: a client speaking JSON-RPC over the stdio of
`python -m vhdsl lsp` (tests/lsp/client.py). One server serves the module's tests
(each on its own documents); shutdown/exit and the position encodings get their own.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import pygls  # noqa: F401 - a test dependency (pyproject `test` extra): missing means a broken set-up, not a skip

from tests.lsp.client import ROOT, LspClient
from vhdsl.format import format_text

WALK = ROOT / "examples" / "walk.vh"
HUMANOID_URI = (ROOT / "stdlib" / "humanoid.vh").resolve().as_uri()
LEG = """skeleton Leg(height = 1.75 m) {
    joint hip root {
        dof rx [-120 deg, 30 deg], rz
        segment thigh {
            length 0.211 H
            mass 7 kg
            site knee_mark at end
        }
    }

    joint knee of hip {
        at end of thigh
        dof rx [0 deg, 170 deg]
    }
}

motion m of Leg {
    duration 1 s

    key 0 s { knee.rx = 10 deg; hip.rx = -20 deg }
}
"""


@pytest.fixture(scope="module")
def lsp():
    client = LspClient()
    try:
        client.initialize()
        yield client
    finally:
        client.kill()


def uri(tmp_path: Path, name: str = "doc.vh") -> str:
    return (tmp_path / name).resolve().as_uri()


def find(text: str, needle: str, nth: int = 0, shift: int = 0) -> tuple[int, int]:
    """(line, character) of the ``nth`` occurrence of ``needle`` (ASCII text), + shift."""
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    index += shift
    line = text.count("\n", 0, index)
    return line, index - (text.rfind("\n", 0, index) + 1)


# ---------------------------------------------------------------------- lifecycle


def test_initialize_advertises_every_feature():
    client = LspClient()
    try:
        result = client.initialize()
        capabilities = result["capabilities"]
        assert result["serverInfo"]["name"] == "vhc"
        assert capabilities["hoverProvider"] and capabilities["definitionProvider"]
        assert capabilities["documentSymbolProvider"] and capabilities["documentFormattingProvider"]
        assert capabilities["completionProvider"]["triggerCharacters"] == ["."]
        assert capabilities["referencesProvider"] and capabilities["foldingRangeProvider"]
        assert capabilities["renameProvider"]  # with prepareProvider when the client supports it
        assert capabilities["codeActionProvider"]["codeActionKinds"] == ["quickfix"]
        assert capabilities["positionEncoding"] == "utf-16"
        assert client.shutdown() == 0, "exit after shutdown ends the process cleanly"
    finally:
        client.kill()


def test_utf8_positions_when_the_client_prefers_them(tmp_path):
    client = LspClient()
    try:
        result = client.initialize({"general": {"positionEncodings": ["utf-8", "utf-16"]}})
        assert result["capabilities"]["positionEncoding"] == "utf-8"
        doc = uri(tmp_path)
        client.open(doc, "skeleton S { /* é😀 */ joint a root { dof rq } }\n")
        (diagnostic,) = client.diagnostics(doc)
        start = len("skeleton S { /* é😀 */ joint a root { dof ".encode("utf-8"))
        assert diagnostic["range"]["start"] == {"line": 0, "character": start}
    finally:
        client.kill()


def test_missing_pygls_is_a_clear_error():
    code = "import sys; sys.modules['pygls'] = None\nfrom vhdsl.cli import main\nsys.exit(main(['lsp']))\n"
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=dict(os.environ, PYTHONPATH=str(ROOT))
    )
    assert result.returncode == 2
    assert "needs the pygls package" in result.stderr and "vhdsl[lsp]" in result.stderr


# ---------------------------------------------------------------------- diagnostics


def test_diagnostics_on_open_point_at_the_error_in_utf16(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, "// ok\nskeleton S { /* é漢😀 */ joint a root { dof rq } }\n")
    (diagnostic,) = lsp.diagnostics(doc)
    assert diagnostic["code"] == "VH001" and diagnostic["severity"] == 1 and diagnostic["source"] == "vhc"
    # é and 漢 are one UTF-16 unit each, 😀 two.
    column = len("skeleton S { /* ") + 1 + 1 + 2 + len(" */ joint a root { dof ")
    assert diagnostic["range"] == {"start": {"line": 1, "character": column}, "end": {"line": 1, "character": column + 2}}
    assert "rq" in diagnostic["message"]


def test_diagnostics_follow_changes(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, "skeleton S { joint a root { dof rq } }\n", version=1)
    assert len(lsp.diagnostics(doc, version=1)) == 1
    lsp.change(doc, "skeleton S { joint a root { do", version=2)
    lsp.change(doc, "skeleton S { joint a root { dof rx } }\n", version=3)
    assert lsp.diagnostics(doc, version=3) == []
    lsp.change(doc, "skeleton S { joint a of b { } }\n", version=4)
    assert "VH101" in {d["code"] for d in lsp.diagnostics(doc, version=4)}


def test_lint_findings_are_published_with_their_labels(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, LEG)
    found = {d["code"]: d for d in lsp.diagnostics(doc)}
    assert {"VH203", "VH502"} <= set(found), found
    assert found["VH203"]["severity"] == 2
    assert found["VH203"]["range"]["start"] == {"line": find(LEG, "[0 deg")[0], "character": find(LEG, "[0 deg")[1]}
    (related,) = found["VH502"]["relatedInformation"]
    assert related["location"]["uri"] == doc and related["message"] == "this joint is already there"


def test_suppressed_findings_are_not_published(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, LEG.replace("dof rx [0 deg, 170 deg]", "dof rx [0 deg, 170 deg]  // vhc: allow VH203"))
    codes = {d["code"] for d in lsp.diagnostics(doc)}
    assert "VH203" not in codes and "VH502" in codes


def test_diagnostics_in_a_used_file_go_to_that_file_and_are_cleared(lsp, tmp_path):
    (tmp_path / "limb.vh").write_text("skeleton Limb { joint a of nowhere { } }\n")
    doc, limb = uri(tmp_path, "main.vh"), uri(tmp_path, "limb.vh")
    lsp.open(doc, 'use "./limb.vh"\n', version=1)
    errors = lsp.diagnostics(limb)
    assert "VH101" in {e["code"] for e in errors} and all(e["range"]["start"]["line"] == 0 for e in errors)
    lsp.change(doc, "use humanoid\n", version=2)
    assert lsp.diagnostics(limb) == []
    assert lsp.diagnostics(doc, version=2) == []


# ---------------------------------------------------------------------- hover and definition


@pytest.fixture(scope="module")
def walk(lsp):
    """examples/walk.vh opened under its own path (it uses the stdlib humanoid)."""
    text = WALK.read_text(encoding="utf-8")
    doc = WALK.resolve().as_uri()
    lsp.open(doc, text)
    assert lsp.diagnostics(doc) == []
    return doc, text


def test_hover_on_a_joint_in_a_key(lsp, walk):
    doc, text = walk
    result = lsp.at("textDocument/hover", doc, *find(text, "r_knee.rx", shift=2))
    value = result["contents"]["value"]
    assert "**joint `r_knee`** of `r_hip`" in value and "skeleton `Humanoid`" in value
    assert "`r_knee.rx` — rotation about x, limits 0° … 135°" in value
    assert "segment `r_calf`: length 0.4147 m" in value and "mass 3.255 kg" in value
    assert "mirror image of `l_knee`" in value
    humanoid = (ROOT / "stdlib" / "humanoid.vh").read_text(encoding="utf-8")
    assert f"declared at `<stdlib>/humanoid.vh:{find(humanoid, 'mirror l_hip')[0] + 1}`" in value
    line, character = find(text, "r_knee.rx")
    assert result["range"] == {"start": {"line": line, "character": character}, "end": {"line": line, "character": character + 6}}


def test_hover_on_a_dof_reference_gives_its_limits(lsp, walk):
    doc, text = walk
    value = lsp.at("textDocument/hover", doc, *find(text, "l_shoulder.rz", shift=12))["contents"]["value"]
    assert value.startswith("**DOF** `l_shoulder.rz` — rotation about z, limits -30° … 180°")


def test_hover_in_a_skeleton_joint_segment_and_dof(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, LEG)
    lsp.diagnostics(doc)
    joint = lsp.at("textDocument/hover", doc, *find(LEG, "knee of", shift=1))["contents"]["value"]
    assert "**joint `knee`** of `hip`" in joint and "limits 0° … 170°" in joint
    root = lsp.at("textDocument/hover", doc, *find(LEG, "hip root"))["contents"]["value"]
    assert "(root)" in root and "`hip.rz` — rotation about z, limits unlimited" in root
    segment = lsp.at("textDocument/hover", doc, *find(LEG, "thigh {", shift=2))["contents"]["value"]
    assert segment.startswith("**segment `thigh`** of joint `hip`") and "length 0.3692 m" in segment and "mass 7 kg" in segment
    dof = lsp.at("textDocument/hover", doc, *find(LEG, "rx [-120"))["contents"]["value"]
    assert "limits -120° … 30°" in dof
    assert lsp.at("textDocument/hover", doc, *find(LEG, "duration")) is None


def test_definition_of_the_skeleton_goes_into_the_stdlib(lsp, walk):
    doc, text = walk
    (location,) = lsp.at("textDocument/definition", doc, *find(text, "of Humanoid", shift=4))
    assert location["uri"] == HUMANOID_URI
    humanoid = (ROOT / "stdlib" / "humanoid.vh").read_text(encoding="utf-8")
    line, character = find(humanoid, "skeleton Humanoid", shift=len("skeleton "))
    assert location["range"]["start"] == {"line": line, "character": character}


def test_definition_of_a_joint_and_a_dof_in_a_key(lsp, walk):
    doc, text = walk
    humanoid = (ROOT / "stdlib" / "humanoid.vh").read_text(encoding="utf-8")
    (joint,) = lsp.at("textDocument/definition", doc, *find(text, "l_knee.rx"))
    assert joint["uri"] == HUMANOID_URI
    assert joint["range"]["start"]["line"] == find(humanoid, "joint l_knee")[0]
    (dof,) = lsp.at("textDocument/definition", doc, *find(text, "l_knee.rx", shift=7))
    assert dof["range"]["start"]["line"] == find(humanoid, "dof rx [0 deg, 135 deg]")[0]
    mirrored = lsp.at("textDocument/definition", doc, *find(text, "r_knee.rx"))
    assert [m["range"]["start"]["line"] for m in mirrored] == [find(humanoid, "joint l_knee")[0], find(humanoid, "mirror l_hip")[0]]


def test_definition_of_parents_segments_and_the_used_module(lsp, tmp_path):
    doc = uri(tmp_path)
    text = "use humanoid\n\n" + LEG
    lsp.open(doc, text)
    lsp.diagnostics(doc)
    (parent,) = lsp.at("textDocument/definition", doc, *find(text, "of hip", shift=3))
    assert parent["uri"] == doc and parent["range"]["start"] == dict(zip(("line", "character"), find(text, "hip root")))
    (segment,) = lsp.at("textDocument/definition", doc, *find(text, "of thigh", shift=3))
    assert segment["range"]["start"] == dict(zip(("line", "character"), find(text, "thigh {")))
    (module,) = lsp.at("textDocument/definition", doc, 0, 5)
    assert module["uri"] == HUMANOID_URI


# ---------------------------------------------------------------------- completion


def labels(result) -> list[str]:
    return [item["label"] for item in result["items"]]


def test_completion_of_joints_then_dofs_inside_a_key(lsp, tmp_path):
    doc = uri(tmp_path)
    text = "use humanoid\n\nmotion m of Humanoid {\n    key 0 % { l_knee.rx = 10 deg;  }\n}\n"
    lsp.open(doc, text)
    lsp.diagnostics(doc)
    line, character = find(text, "deg;  }", shift=5)
    joints = labels(lsp.at("textDocument/completion", doc, line, character))
    assert joints[0] == "humanoid_root" and {"l_knee", "r_shoulder", "skullbase"} <= set(joints) and len(joints) == 17
    # Typing `l_shoulder.`: the text no longer parses; completion still works.
    typed = text.replace("deg;  }", "deg; l_shoulder. }")
    lsp.change(doc, typed, version=2)
    line, character = find(typed, "l_shoulder. }", shift=len("l_shoulder."))
    result = lsp.at("textDocument/completion", doc, line, character)
    assert labels(result) == ["rx", "rz", "ry"]
    assert result["items"][0]["detail"] == "rotation, -180° … 60°"
    prefix = typed.replace("l_shoulder. }", "l_sh }")
    lsp.change(doc, prefix, version=3)
    assert labels(lsp.at("textDocument/completion", doc, *find(prefix, "l_sh }", shift=4))) == ["l_shoulder"]


def test_completion_in_channels_and_nowhere_else(lsp, tmp_path):
    doc = uri(tmp_path)
    text = "use humanoid\n\nmotion m of Humanoid {\n    rate 30 Hz\n    channels vl5.\n}\n"
    lsp.open(doc, text)
    assert labels(lsp.at("textDocument/completion", doc, *find(text, "vl5.", shift=4))) == ["rx", "rz"]
    assert labels(lsp.at("textDocument/completion", doc, *find(text, "rate", shift=2))) == []
    assert labels(lsp.at("textDocument/completion", doc, 0, 2)) == []


# ---------------------------------------------------------------------- symbols and formatting


def test_document_symbols_nest_skeletons_joints_segments_sites_and_motions_keys(lsp, tmp_path):
    doc = uri(tmp_path)
    lsp.open(doc, LEG)
    symbols = lsp.request("textDocument/documentSymbol", {"textDocument": {"uri": doc}})
    skeleton, motion = symbols
    assert (skeleton["name"], skeleton["kind"]) == ("Leg", 5)
    hip, knee = skeleton["children"]
    assert (hip["name"], hip["detail"]) == ("hip", "root; dof rx rz") and knee["detail"] == "of hip; dof rx"
    (thigh,) = hip["children"]
    assert thigh["name"] == "thigh" and [s["name"] for s in thigh["children"]] == ["knee_mark"]
    assert hip["selectionRange"]["start"] == dict(zip(("line", "character"), find(LEG, "hip root")))
    assert (motion["name"], motion["detail"]) == ("m", "of Leg")
    assert [(k["name"], k["detail"]) for k in motion["children"]] == [("key 0 s", "2 values")]


def test_formatting_returns_the_vhc_fmt_result(lsp, tmp_path):
    doc = uri(tmp_path)
    messy = "skeleton S {joint a root {at end;dof rx [-1 deg,1 deg] // c\n}}"
    lsp.open(doc, messy)
    options = {"tabSize": 4, "insertSpaces": True}
    (edit,) = lsp.request("textDocument/formatting", {"textDocument": {"uri": doc}, "options": options})
    assert edit["newText"] == format_text(messy)
    assert edit["range"] == {"start": {"line": 0, "character": 0}, "end": {"line": 1, "character": 2}}
    lsp.change(doc, format_text(messy), version=2)
    assert lsp.request("textDocument/formatting", {"textDocument": {"uri": doc}, "options": options}) == []
    lsp.change(doc, "skeleton {", version=3)
    assert lsp.request("textDocument/formatting", {"textDocument": {"uri": doc}, "options": options}) is None


def test_hover_on_the_skeleton_of_a_motion(lsp, walk):
    doc, text = walk
    value = lsp.at("textDocument/hover", doc, *find(text, "of Humanoid", shift=4))["contents"]["value"]
    assert value.startswith("**skeleton** `Humanoid(height = 1.75 m, body_mass = 70 kg)`")
    assert "17 joints, 37 DOFs, root `humanoid_root`" in value
