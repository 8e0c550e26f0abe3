"""`vhc lsp` features beyond the basics, each with the real client over stdio:
hover on units and `use`, references and rename across a workspace, quick fixes from
"did you mean", folding, a broken configuration, and requests answered from the last
good analysis while a new one runs.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from tests.lsp.client import ROOT, LspClient
from tests.lsp.test_lsp import LEG, find, uri

HUMANOID = ROOT / "stdlib" / "humanoid.vh"


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A workspace folder with a skeleton module and two files that use it, and a
    server whose workspace it is."""
    root = tmp_path_factory.mktemp("project")
    (root / "vhc.toml").write_text("# the project's root: `use \"../leg.vh\"` stays inside it\n", encoding="utf-8")
    (root / "leg.vh").write_text(LEG.split("motion")[0], encoding="utf-8")
    (root / "walk.vh").write_text(
        'use "./leg.vh"\n\nmotion walk of Leg {\n    duration 1 s\n\n    key 0 s { knee.rx = 10 deg; hip.rz = 5 deg }\n    key 1 s { knee.rx = 20 deg }\n}\n',
        encoding="utf-8",
    )
    (root / "sub").mkdir()
    (root / "sub" / "kick.vh").write_text(
        'use "../leg.vh"\n\nmotion kick of Leg {\n    duration 1 s\n\n    key 0 s { knee.rx = 5 deg }\n}\n', encoding="utf-8"
    )
    client = LspClient()
    try:
        client.initialize(root=root)
        yield client, root
    finally:
        client.kill()


def opened(client, path: Path) -> tuple[str, str]:
    text = path.read_text(encoding="utf-8")
    doc = path.resolve().as_uri()
    client.open(doc, text)
    client.diagnostics(doc)
    return doc, text


# ---------------------------------------------------------------------- hover


def test_hover_on_units(project, tmp_path):
    client, _ = project
    doc = uri(tmp_path)
    client.open(doc, LEG)
    client.diagnostics(doc)
    deg = client.at("textDocument/hover", doc, *find(LEG, "deg, 30", shift=1))
    assert deg["contents"]["value"].startswith("**unit** `deg` — degree, an angle")
    assert "1 deg = 0.01745329252 rad" in deg["contents"]["value"]
    line, character = find(LEG, "deg, 30")
    assert deg["range"] == {"start": {"line": line, "character": character}, "end": {"line": line, "character": character + 3}}
    height = client.at("textDocument/hover", doc, *find(LEG, "0.211 H", shift=6))["contents"]["value"]
    assert "fraction of the body height" in height and "1 H = 1.75 m in `Leg`" in height
    seconds = client.at("textDocument/hover", doc, *find(LEG, "1 s", shift=2))["contents"]["value"]
    assert seconds.startswith("**unit** `s` — second, a time")
    assert client.at("textDocument/hover", doc, *find(LEG, "0.211 H", shift=1)) is None  # on the number
    client.close(doc)  # the project's references must not see this Leg


def test_hover_on_use_shows_the_path_and_the_skeletons(project, tmp_path):
    client, _ = project
    doc = uri(tmp_path)
    text = "use humanoid\n"
    client.open(doc, text)
    client.diagnostics(doc)
    value = client.at("textDocument/hover", doc, 0, 6)["contents"]["value"]
    assert value.startswith("**module** `humanoid`")
    assert f"`{HUMANOID.resolve()}`" in value
    assert "- skeleton `Humanoid` — 17 joints, 37 DOFs" in value
    client.close(doc)


def test_hover_on_a_used_path(project):
    client, root = project
    doc, text = opened(client, root / "walk.vh")
    value = client.at("textDocument/hover", doc, *find(text, "leg.vh"))["contents"]["value"]
    assert f"`{(root / 'leg.vh').resolve()}`" in value and "- skeleton `Leg` — 2 joints, 3 DOFs" in value
    (location,) = client.at("textDocument/definition", doc, *find(text, "leg.vh"))
    assert location["uri"] == (root / "leg.vh").resolve().as_uri()


# ---------------------------------------------------------------------- references and rename


def test_references_of_a_joint_across_the_workspace(project):
    client, root = project
    doc, text = opened(client, root / "walk.vh")
    found = client.request(
        "textDocument/references",
        {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "knee.rx"))), "context": {"includeDeclaration": True}},
    )
    by_file = sorted((Path(r["uri"]).name, r["range"]["start"]["line"]) for r in found)
    leg = (root / "leg.vh").read_text()
    kick = (root / "sub" / "kick.vh").read_text()
    assert by_file == sorted(
        [
            ("leg.vh", find(leg, "joint knee")[0]),
            ("walk.vh", find(text, "knee.rx")[0]),
            ("walk.vh", find(text, "knee.rx", 1)[0]),
            ("kick.vh", find(kick, "knee.rx")[0]),
        ]
    )
    without = client.request(
        "textDocument/references",
        {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "knee.rx"))), "context": {"includeDeclaration": False}},
    )
    assert len(without) == 3
    skeleton = client.request(
        "textDocument/references",
        {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "of Leg", shift=4))), "context": {"includeDeclaration": True}},
    )
    assert sorted((Path(r["uri"]).name, r["range"]["start"]["line"]) for r in skeleton) == sorted(
        [("leg.vh", find(leg, "skeleton Leg")[0]), ("walk.vh", find(text, "of Leg")[0]), ("kick.vh", find(kick, "of Leg")[0])]
    )


def test_references_of_a_dof_and_a_parameter(project, tmp_path):
    client, root = project
    doc, text = opened(client, root / "walk.vh")
    found = client.request(
        "textDocument/references",
        {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "knee.rx", shift=5))), "context": {"includeDeclaration": True}},
    )
    assert sorted(Path(r["uri"]).name for r in found) == ["kick.vh", "leg.vh", "walk.vh", "walk.vh"]
    assert all(r["range"]["end"]["character"] - r["range"]["start"]["character"] == 2 for r in found)
    (rz,) = [
        r
        for r in client.request(
            "textDocument/references",
            {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "hip.rz", shift=4))), "context": {"includeDeclaration": False}},
        )
    ]
    assert rz["uri"] == doc
    param_doc = uri(tmp_path, "param.vh")
    param_text = "skeleton P(reach = 1 m) {\n    joint a root {\n        at (0, reach, 0)\n        dof ty [-reach, reach]\n    }\n}\n"
    client.open(param_doc, param_text)
    client.diagnostics(param_doc)
    found = client.request(
        "textDocument/references",
        {"textDocument": {"uri": param_doc}, "position": dict(zip(("line", "character"), find(param_text, "reach ="))), "context": {"includeDeclaration": True}},
    )
    assert len(found) == 4 and all(r["uri"] == param_doc for r in found)


def test_rename_a_joint_everywhere_in_the_workspace(project):
    client, root = project
    doc, text = opened(client, root / "walk.vh")
    at = dict(zip(("line", "character"), find(text, "knee.rx", shift=2)))
    prepared = client.request("textDocument/prepareRename", {"textDocument": {"uri": doc}, "position": at})
    line, character = find(text, "knee.rx")
    assert prepared == {"range": {"start": {"line": line, "character": character}, "end": {"line": line, "character": character + 4}}, "placeholder": "knee"}
    assert client.request("textDocument/prepareRename", {"textDocument": {"uri": doc}, "position": {"line": 3, "character": 5}}) is None
    edit = client.request(
        "textDocument/rename",
        {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, "knee.rx"))), "newName": "genu"},
    )
    changes = edit["changes"]
    assert {Path(u).name: len(e) for u, e in changes.items()} == {"walk.vh": 2, "leg.vh": 1, "kick.vh": 1}
    assert all(e["newText"] == "genu" for edits in changes.values() for e in edits)
    # Applying the edits gives files that still check, with the new name.
    import vhdsl

    originals = {}
    for file_uri, edits in changes.items():
        path = Path(file_uri.removeprefix("file://"))
        originals[path] = path.read_text()
        lines = originals[path].split("\n")
        for e in sorted(edits, key=lambda e: (e["range"]["start"]["line"], e["range"]["start"]["character"]), reverse=True):
            start, end = e["range"]["start"], e["range"]["end"]
            assert start["line"] == end["line"]
            line = lines[start["line"]]
            lines[start["line"]] = line[: start["character"]] + e["newText"] + line[end["character"] :]
        path.write_text("\n".join(lines))
    try:
        model = vhdsl.load(root / "walk.vh")
        assert "genu" in [j.name for j in model.program.skeletons["Leg"].joints]
        vhdsl.load(root / "sub" / "kick.vh")
    finally:
        for path, original in originals.items():
            path.write_text(original)


def test_rename_refuses_what_it_cannot_do(project, tmp_path):
    client, root = project
    doc, text = opened(client, root / "walk.vh")

    def refused(needle, new, shift=0):
        return client.error(
            "textDocument/rename",
            {"textDocument": {"uri": doc}, "position": dict(zip(("line", "character"), find(text, needle, shift=shift))), "newName": new},
        )["message"]

    assert "already declared" in refused("knee.rx", "hip")
    assert "not a name" in refused("knee.rx", "two words")
    assert "named by its axis" in refused("knee.rx", "flex", shift=5)
    walk = uri(tmp_path, "humanoid_walk.vh")
    walk_text = "use humanoid\n\nmotion m of Humanoid {\n    key 0 s { l_knee.rx = 10 deg; r_knee.rx = 5 deg }\n}\n"
    client.open(walk, walk_text)
    client.diagnostics(walk)
    message = client.error(
        "textDocument/rename",
        {"textDocument": {"uri": walk}, "position": dict(zip(("line", "character"), find(walk_text, "r_knee"))), "newName": "knee2"},
    )["message"]
    assert "mirror" in message


# ---------------------------------------------------------------------- code actions and folding


def test_quick_fix_from_did_you_mean(project, tmp_path):
    client, _ = project
    doc = uri(tmp_path)
    text = LEG.replace("key 0 s { knee.rx", "key 0 s { kneee.rx")
    client.open(doc, text)
    diagnostics = [d for d in client.diagnostics(doc) if "did you mean" in d["message"]]
    assert diagnostics, "the misspelt joint gets a did-you-mean"
    (diagnostic,) = diagnostics
    actions = client.request(
        "textDocument/codeAction",
        {"textDocument": {"uri": doc}, "range": diagnostic["range"], "context": {"diagnostics": [diagnostic]}},
    )
    (action,) = actions
    assert action["title"] == "Replace `kneee` with `knee`" and action["kind"] == "quickfix" and action["isPreferred"]
    (edit,) = action["edit"]["changes"][doc]
    assert edit["newText"] == "knee" and edit["range"] == diagnostic["range"]
    # A diagnostic without a suggestion offers nothing.
    plain = {"range": diagnostic["range"], "message": "something else", "source": "vhc", "code": "VH101"}
    assert client.request(
        "textDocument/codeAction", {"textDocument": {"uri": doc}, "range": diagnostic["range"], "context": {"diagnostics": [plain]}}
    ) == []


def test_folding_ranges(project, tmp_path):
    client, _ = project
    doc = uri(tmp_path)
    text = "// one\n// two\n// three\n" + LEG + "/* a\n   block */\n"
    client.open(doc, text)
    client.diagnostics(doc)
    folds = client.request("textDocument/foldingRange", {"textDocument": {"uri": doc}})
    got = {(f["startLine"], f["endLine"], f.get("kind")) for f in folds}
    lines = text.split("\n")

    def line(needle):
        return next(i for i, l in enumerate(lines) if needle in l)

    assert (0, 2, "comment") in got
    assert (line("skeleton Leg"), line("motion m") - 2, "region") in got
    assert (line("joint hip"), line("joint knee") - 2, "region") in got
    assert (line("segment thigh"), line("site knee_mark") + 1, "region") in got
    assert (line("motion m"), line("/* a") - 1, "region") in got
    assert (line("/* a"), line("block */"), "comment") in got
    assert all(f["endLine"] > f["startLine"] for f in folds)


# ---------------------------------------------------------------------- configuration


def test_a_broken_config_is_reported_not_replaced_by_defaults(tmp_path):
    (tmp_path / "pyproject.toml").write_text('[tool.vhc]\nselect = "VH2\n', encoding="utf-8")
    client = LspClient()
    try:
        client.initialize(root=tmp_path)
        doc = uri(tmp_path)
        client.open(doc, LEG)
        diagnostics = client.diagnostics(doc)
        (config,) = [d for d in diagnostics if d["code"] == "VH920"]
        assert "is not valid TOML" in config["message"] and "pyproject.toml" in config["message"]
        assert config["severity"] == 1
        message = client.wait_for("window/showMessage")
        assert "is not valid TOML" in message["message"]
        assert not any(d["code"] == "VH203" for d in diagnostics), "no lint under a config that cannot be read"
        (tmp_path / "pyproject.toml").write_text('[tool.vhc]\nselect = ["VH2"]\n', encoding="utf-8")
        client.notify("textDocument/didSave", {"textDocument": {"uri": doc}})
        codes = {d["code"] for d in client.diagnostics(doc)}
        assert "VH920" not in codes and "VH203" in codes and "VH502" not in codes
    finally:
        client.kill()


# ---------------------------------------------------------------------- while an analysis runs


def big_text(lines: int = 5000) -> str:
    from benchmarks.lsp import generate

    return generate(lines)


def test_requests_are_answered_from_the_last_good_analysis_while_one_runs(project, tmp_path):
    client, _ = project
    doc = uri(tmp_path)
    client.open(doc, LEG, version=1)
    client.diagnostics(doc, version=1)
    # A broken text keeps serving the last text that parsed.
    client.change(doc, LEG.replace("joint knee of hip {", "joint knee of hip {{"), version=2)
    assert any(d["code"].startswith("VH0") for d in client.diagnostics(doc, version=2))
    value = client.at("textDocument/hover", doc, *find(LEG, "knee of", shift=1))["contents"]["value"]
    assert "**joint `knee`** of `hip`" in value
    # A big text takes the worker a while; a hover sent while it analyses is answered
    # at once, from the analysis of version 1, before version 3's diagnostics appear.
    # 40,000 lines: about a second of analysis on an idle machine (5,000 lines took
    # 0.13 s there, so their analysis could end before the hover was sent).
    client.change(doc, big_text(40000), version=3)
    time.sleep(0.15)  # past the debounce: the analysis of version 3 is running
    value = client.at("textDocument/hover", doc, *find(LEG, "knee of", shift=1))["contents"]["value"]
    assert "**joint `knee`** of `hip`" in value
    assert not [n for n in client.notifications if n.get("params", {}).get("version") == 3], "answered before the analysis ended"
    client.diagnostics(doc, version=3, timeout=60)
    # The outline of version 3 is prepared in the side thread; until it is ready the
    # outline of version 1 (the last one ready) is the answer, never an empty one.
    deadline = time.monotonic() + 60
    while True:
        names = [s["name"] for s in client.request("textDocument/documentSymbol", {"textDocument": {"uri": doc}})]
        if names[:2] == ["Rig", "take1"]:
            break
        assert names == ["Leg", "m"] and time.monotonic() < deadline
        time.sleep(0.1)


@pytest.mark.parametrize("runs", [True, False])
def test_the_outline_scans_the_file_once_however_many_keys(runs, monkeypatch):
    """Document symbols were quadratic: each key's time was printed by a printer that
    rescanned the whole file's comments. The file's trivia is now scanned once when a
    key node's time is printed, and not at all for keys the parser kept as runs (their
    times are read from the columns: ``runs``); with runs off, every key is a node."""
    import vhdsl.syntax.parser as parser
    from vhdsl.lsp import server
    from vhdsl.lsp.analysis import Analysis
    from vhdsl.source import SourceFile
    from vhdsl.syntax import lexer

    if not runs:
        monkeypatch.setitem(parser._SHORTCUTS, "KEY", ("key_decl", parser._read_key))
    source = SourceFile(str(ROOT / "big.vh"), big_text(1500))
    module, problems = parser.parse_source(source)
    assert not problems
    analysis = Analysis(source.path, source, module)
    scans = []
    real = lexer.scan_trivia
    monkeypatch.setattr(lexer, "scan_trivia", lambda data: scans.append(len(data)) or real(data))
    symbols = server.symbols_answer(analysis, "utf-16")
    keys = sum(len(s.get("children", [])) for s in symbols.value if s["kind"] == 12)
    once = [] if runs else [len(source.data)]
    assert keys > 100 and scans == once
    assert server.symbols_answer(analysis, "utf-16") is symbols, "kept on the analysis"
    assert scans == once
