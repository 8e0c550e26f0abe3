"""A help line given as a function (vhdsl.diagnostics.model.Diagnostic.help): computed
on first read, once, and only for what is shown; everything that reads a diagnostic
sees the same string it would have been given."""

from __future__ import annotations

import copy
import dataclasses
import io
import json
import pickle

import pytest

from tests.diagnostics.shared import DIAGNOSTICS, SOURCES, span
from vhdsl.diagnostics.model import Diagnostic, Severity
from vhdsl.diagnostics.render import RENDERERS, render_text
from vhdsl.diagnostics.suggest import Suggester, Suggestion, did_you_mean, suggestion


class Counted:
    """A help function that counts its calls."""

    def __init__(self, text: str):
        self.text, self.calls = text, 0

    def __call__(self) -> str:
        self.calls += 1
        return self.text


def deferred(diagnostics):
    """The same diagnostics with each help line given as a (counting) function."""
    return [dataclasses.replace(d, help=Counted(d.help)) for d in diagnostics]


def test_the_function_runs_on_the_first_read_only():
    help = Counted("did you mean `r_hip`?")
    d = Diagnostic("VH101", Severity.ERROR, "unknown parent joint `l_hip`", None, help=help)
    assert help.calls == 0
    assert d.help == "did you mean `r_hip`?" and d.help == "did you mean `r_hip`?"
    assert help.calls == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.help = "other"  # type: ignore[misc]
    assert d.help == "did you mean `r_hip`?"


def test_a_deferred_diagnostic_is_the_diagnostic_with_its_string():
    for given in DIAGNOSTICS:
        d = deferred([given])[0]
        assert d == given and hash(d) == hash(given) and repr(d) == repr(given)
        for other in (pickle.loads(pickle.dumps(deferred([given])[0])), copy.copy(d), copy.deepcopy(d)):
            assert other == given and type(other.help) is str
        assert dataclasses.replace(deferred([given])[0], severity=Severity.NOTE).help == given.help
        assert dataclasses.asdict(d) == dataclasses.asdict(given)


def test_pickling_carries_the_string_not_the_function():
    # A lambda does not pickle: the results cache and lint's workers get the string.
    d = Diagnostic("VH101", Severity.ERROR, "m", None, help=lambda: "did you mean `a`?")
    back = pickle.loads(pickle.dumps(d))
    assert back.help == "did you mean `a`?" and back == d


@pytest.mark.parametrize("fmt", sorted(RENDERERS))
def test_every_renderer_prints_the_same_bytes(fmt):
    assert RENDERERS[fmt](deferred(DIAGNOSTICS), SOURCES) == RENDERERS[fmt](DIAGNOSTICS, SOURCES)
    if fmt == "text":
        assert render_text(deferred(DIAGNOSTICS), SOURCES, color=True) == render_text(DIAGNOSTICS, SOURCES, color=True)


@pytest.mark.parametrize("fmt,read", [("text", 200), ("github", 200), ("concise", 0), ("json", 450), ("sarif", 450)])
def test_only_the_printed_diagnostics_compute_their_help(fmt, read, monkeypatch):
    from vhdsl import cli

    monkeypatch.delenv("VHC_MAX_DIAGNOSTICS", raising=False)
    given = [
        Diagnostic("VH101", Severity.ERROR, f"unknown parent joint `j{i}`", span("l_hip"), help=f"did you mean `k{i}`?")
        for i in range(450)
    ]
    functions = [Counted(d.help) for d in given]
    lazy = [dataclasses.replace(d, help=f) for d, f in zip(given, functions)]
    out, expected = io.StringIO(), io.StringIO()
    monkeypatch.setattr("sys.stderr", io.StringIO())  # the summary line of the rest
    cli.print_diagnostics(lazy, SOURCES, fmt, out)
    cli.print_diagnostics(given, SOURCES, fmt, expected)
    assert out.getvalue() == expected.getvalue()
    assert [f.calls for f in functions] == [1] * read + [0] * (450 - read)
    if fmt in ("json", "sarif"):
        assert len(json.loads(out.getvalue()) if fmt == "json" else json.loads(out.getvalue())["runs"][0]["results"]) == 450


def test_a_suggestion_is_did_you_mean_or_the_fallback_of_the_pool_it_was_given():
    joints = {f"limb_{i:04d}": None for i in range(1000)}
    late = suggestion("lmib_0007", joints, "no such joint")
    far = suggestion("zzzz", Suggester(joints), "no such joint")
    joints["lmib_0007x"] = None  # the pool grows after: the answer is the one of then
    assert isinstance(late, Suggestion)
    assert late() == did_you_mean("lmib_0007", [f"limb_{i:04d}" for i in range(1000)]) == "did you mean `limb_0007`?"
    assert far() == "no such joint"


def _misspelt_file(n_parents: int, n_keys: int) -> str:
    joints = "".join(f"  joint limb_{i:05d} of root {{ at (0, 0.001, 0) m; dof rx }}\n" for i in range(2000))
    parents = "".join(f"  joint extra_{i} of lmib_{i:05d} {{ at (0, 0, 0) m }}\n" for i in range(n_parents))
    keys = ";\n".join(f"    lmib_{i:05d}.rx = 0 deg" for i in range(n_keys))
    return (
        "skeleton S {\n  joint root root { at (0, 1, 0) m; dof rx }\n" + joints + parents + "}\n"
        "skeleton T {\n  joint root root { at (0, 1, 0) m; dof rx }\n" + joints + "}\n"
        "motion m of T {\n  duration 1 s\n  key 0 s {\n" + keys + "\n  }\n}\n"
    )


def test_check_computes_the_suggestions_it_prints_and_prints_what_it_did(tmp_path, monkeypatch, capsys):
    from vhdsl.cli import main

    monkeypatch.setenv("VHC_NO_CACHE", "1")
    monkeypatch.delenv("VHC_MAX_DIAGNOSTICS", raising=False)
    path = tmp_path / "m.vh"
    path.write_text(_misspelt_file(150, 150), encoding="utf-8")
    asked: list[str] = []
    original = Suggester.suggest

    def counting(self, name):
        asked.append(name)
        return original(self, name)

    monkeypatch.setattr(Suggester, "suggest", counting)
    assert main(["check", str(path)]) == 1
    text = capsys.readouterr().err
    assert len(asked) == 200  # 300 unknown names, 200 shown
    blocks = [b for b in text.split("\n\n") if b.startswith("error[VH101]")]
    assert len(blocks) == 200
    for block in blocks:  # each help under its own diagnostic: the name with `mi` swapped
        wrong = block.split("\n")[0].split("`")[-2]
        helps = [line.strip() for line in block.split("\n") if "= help:" in line]
        assert helps == [f"= help: did you mean `limb_{wrong[5:]}`?"], block
    assert sorted(asked) == sorted(b.split("\n")[0].split("`")[-2] for b in blocks)
    assert "100 more diagnostic(s)" in text
    asked.clear()
    assert main(["check", "--format", "json", str(path)]) == 1
    data = json.loads(capsys.readouterr().out)
    assert len(asked) == 300 == len(data)
    assert all(d["help"] == f"did you mean `limb_{d['message'].split('`')[-2][5:]}`?" for d in data)


def test_the_language_server_sends_and_quick_fixes_a_deferred_suggestion():
    from lsprotocol import types

    from vhdsl.lsp.analysis import analyze_document
    from vhdsl.lsp.server import code_action, lsp_diagnostics

    text = _misspelt_file(1, 1)
    analysis = analyze_document(text, "/tmp/deferred.vh", lint=False)
    by_file = lsp_diagnostics(analysis, "file:///tmp/deferred.vh", "utf-16")
    sent = [d for d in by_file["file:///tmp/deferred.vh"] if d.code == "VH101"]
    assert [d.message.split("\nhelp: ")[1] for d in sent] == ["did you mean `limb_00000`?"] * 2

    class Server:
        encoding = "utf-16"

        def source_of(self, uri):
            return analysis.source

    params = types.CodeActionParams(
        text_document=types.TextDocumentIdentifier("file:///tmp/deferred.vh"),
        range=sent[0].range,
        context=types.CodeActionContext(diagnostics=sent),
    )
    actions = code_action(Server(), params)
    assert [a.title for a in actions] == ["Replace `lmib_00000` with `limb_00000`"] * 2
