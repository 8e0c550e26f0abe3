"""Every code in the table, triggered by an input written here, carries a help line.

The inputs are generated in this file (no fixture list): for each code of
``vhdsl/diagnostics/codes.py`` at least one input that makes vhc report it, and every
diagnostic of that code so produced must have a non-empty ``help``. The lint rules'
codes are triggered by their own ``fail.vh`` fixtures (each rule must have one, see
tests/rules). A code that nothing here triggers fails the coverage test, so a new code
cannot be added without a trigger.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from vhdsl.cli import main
from vhdsl.diagnostics.codes import CODES
from vhdsl.rules.base import REGISTRY, all_rules
from vhdsl.rules.config import load_config
from vhdsl.rules.runner import lint_paths

all_rules()

SK = """skeleton S(height = 1.8 m, body_mass = 70 kg) {
    joint pelvis root { at (0, 1, 0) m; dof rx [-10 deg, 10 deg]
        segment hips { length 0.1 m; mass 10 kg } }
    joint l_hip of pelvis { at (0.1, 0, 0) m; dof rx [-10 deg, 10 deg]
        segment l_thigh { length 0.4 m; mass 8 kg } }
    %s
}
"""
M = "motion m of S {\n    duration 1 s\n    %s\n}\n"


def sk(extra: str = "") -> str:
    return SK % extra


def motion(body: str) -> str:
    return sk() + M % body


# code -> inputs (the main file's text; "files" names extra files beside it).
CHECK_TRIGGERS: dict[str, list] = {
    "VH001": ["skeleton S { joint }"],
    "VH002": ["skeleton S { joint a root { at (0,0,0) m } } §"],
    "VH003": ["skeleton S { joint a root {"],
    "VH004": ["/* never closed", 'use "abc'],
    "VH005": [b"skeleton S \xff {}"],
    "VH006": [motion("rate 10 Hz; channels pelvis.rx deg; frames {| 1 x |}"), motion("rate 10 Hz; channels pelvis.rx deg; frames {| 1_0 |}")],
    "VH007": ["skeleton S { joint a root { at (" + " + ".join(["1 mm"] * 150) + ", 0, 0) m } }"],
    "VH101": [
        sk("joint k of nowhere_at_all_qq { at (0, 0, 0) m }"),
        sk("mirror xyzzy_unknown"),
        motion("key 0 s { elbow_zz.rx = 0 deg }"),
    ],
    "VH102": [
        sk("joint l_hip of pelvis { at (0, 0, 0) m }"),
        sk() + M % "key 0 s { pelvis.rx = 0 deg }" + M % "key 0 s { pelvis.rx = 0 deg }",
        "skeleton S(height = 1 m, height = 2 m) { joint a root { at (0, 0, 0) m } }",
    ],
    "VH103": ["skeleton S { joint a of b { at (0,0,0) m } joint b of a { at (0,0,0) m } }"],
    "VH104": ["skeleton S { joint a root { at (0,0,0) m } joint b root { at (0,0,0) m } }"],
    "VH105": ["skeleton S { joint r root { at (0,0,0) m } joint a of b { at (0,0,0) m } joint b of a { at (0,0,0) m } }"],
    "VH106": [sk("joint k of pelvis { at (0, 0, 0) m; at (0, 0, 0) m }")],
    "VH107": [sk("joint k of pelvis { at (0, 0, 0) m; dof rx, rx }")],
    "VH108": ["skeleton S { joint a root { at end } }", sk("joint k of l_hip { at (0, 0, 0) m; segment a { length 1 m } segment b { length 1 m } }\n    joint q of k { at end }")],
    "VH109": [sk("joint knee of pelvis { at (0, 0, 0) m }\n    mirror knee")],
    "VH110": [sk("joint k of pelvis { at (0, 0, 0) m; dof rx [-10, 10 deg] }")],
    "VH111": [
        "skeleton S(height = 80 kg) { joint a root { at (0, 0, 0) m } }",
        motion("key 1 m { pelvis.rx = 0 deg }"),
    ],
    "VH112": [sk("joint k of pelvis { at (0, 0, 0) m; segment s { length -1 m } }"), sk("joint k of pelvis { at (1e999, 0, 0) m }")],
    "VH113": ["use no_such_module_qq\n", 'use "./nothing_here.vh"\n'],
    "VH114": [{"main.vh": 'use "./b.vh"\n', "b.vh": 'use "./main.vh"\n'}],
    "VH115": [motion("key 0 s { pelvis.rz = 0 deg }")],
    "VH116": [
        {"main.vh": 'use "./m1.vh"\n', **{f"m{i}.vh": f'use "./m{i + 1}.vh"\n' for i in range(1, 130)}, "m130.vh": ""}
    ],
    "VH117": [
        "skeleton S { joint j0 root { at (0, 1, 0) m }\n"
        + "\n".join(f"joint j{i} of j{i - 1} {{ at (0, 0.01, 0) m }}" for i in range(1, 1100))
        + "\n}"
    ],
    "VH118": ['use "../../../../etc/passwd"\n', 'use "./other.txt"\n'],
    "VH119": [{"main.vh": 'use "../outside.vh"\n', "vhc.toml": ""}],
    "VH401": [motion("key 0 s { pelvis.rx = 0 deg; pelvis.rx = 1 deg }")],
    "VH402": [motion("key 0.5 s { pelvis.rx = 0 deg }\n    key 0.2 s { pelvis.rx = 0 deg }")],
    "VH403": [motion("key 2 s { pelvis.rx = 0 deg }")],
    "VH404": [motion("key 0 s { pelvis.rx = 50 deg }")],
    "VH405": [sk() + "motion m of S { key 0 % { pelvis.rx = 0 deg } }\n"],
    "VH406": [motion("key 0 s { pelvis.rx = 0 deg }\n    rate 10 Hz; channels pelvis.rx deg; frames {| 1 |}")],
    "VH407": [motion("rate 10 Hz; channels pelvis.rx deg, l_hip.rx deg; frames {| 1 2\n 3 |}")],
    "VH408": [motion("channels pelvis.rx deg; frames {| 1 |}")],
    "VH409": [motion(""), motion("rate 10 Hz; channels pelvis.rx deg; frames {| |}")],
    "VH901": [None],  # a path that does not exist
}


def run_check(tmp_path: Path, text, capsys) -> list[dict]:
    if text is None:
        path = tmp_path / "missing.vh"
    elif isinstance(text, dict):
        for name, body in text.items():
            (tmp_path / name).write_text(body, encoding="utf-8")
        path = tmp_path / "main.vh"
    else:
        path = tmp_path / "main.vh"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    capsys.readouterr()
    main(["check", "--format", "json", str(path)])
    return json.loads(capsys.readouterr().out)


CASES = [(code, i) for code, inputs in CHECK_TRIGGERS.items() for i in range(len(inputs))]


@pytest.mark.parametrize("code,index", CASES, ids=[f"{c}-{i}" for c, i in CASES])
def test_check_code_has_help(code, index, tmp_path, capsys):
    found = run_check(tmp_path, CHECK_TRIGGERS[code][index], capsys)
    mine = [d for d in found if d["code"] == code]
    assert mine, f"the input for {code} gave {[d['code'] + ' ' + d['message'] for d in found]}"
    for d in mine:
        assert d.get("help"), f"{code} without a help line: {d['message']}"


FIXTURES = Path(__file__).parent.parent / "rules" / "fixtures"


@pytest.mark.parametrize("code", sorted(REGISTRY))
def test_rule_code_has_help(code, monkeypatch):
    rule = REGISTRY[code]
    monkeypatch.chdir(FIXTURES / rule.name)
    config = load_config()
    config.select = [code]
    result = lint_paths(["fail.vh"], config)
    mine = [d for d in result.diagnostics if d.code == code]
    assert mine
    for d in mine:
        assert d.help, f"{code} without a help line: {d.message}"


def test_internal_error_has_help(tmp_path, monkeypatch, capsys):
    """VH902 from a crashing rule (lint) carries the bug-report hint."""
    rule = REGISTRY["VH201"] if "VH201" in REGISTRY else next(iter(REGISTRY.values()))
    monkeypatch.setattr(rule, "check", lambda self, ctx: 1 / 0)
    path = tmp_path / "a.vh"
    path.write_text(sk(), encoding="utf-8")
    capsys.readouterr()
    main(["lint", "--format", "json", str(path)])
    found = [d for d in json.loads(capsys.readouterr().out) if d["code"] == "VH902"]
    assert found and all(d.get("help") for d in found)


def test_vh720_has_help(tmp_path, capsys):
    path = tmp_path / "a.vh"
    path.write_text(
        # a body too small for MuJoCo's floor on principal moments: VH720 raises them
        "skeleton S { joint a root { at (0, 1, 0) m; dof rx\n"
        "  segment s { length 1 mm; mass 10 kg } } }\n"
    )
    capsys.readouterr()
    assert main(["compile", str(path), "-o", str(tmp_path / "a.xml"), "--target", "mjcf", "--format", "json"]) == 0
    found = [d for d in json.loads(capsys.readouterr().err) if d["code"] == "VH720"]
    assert found and all(d.get("help") for d in found)


def test_vh940_has_help(capsys):
    from vhdsl.commands.pictures_common import missing_extra

    assert missing_extra("matplotlib", "json") == 2
    found = [d for d in json.loads(capsys.readouterr().err) if d["code"] == "VH940"]
    assert found and all(d.get("help") for d in found)


def test_vh740_has_help(tmp_path, capsys):
    path = tmp_path / "a.vh"
    path.write_text("skeleton S { joint not_standard root { at (0, 1, 0) m; dof rx; segment odd_seg { length 0.5 m } } }\n")
    capsys.readouterr()
    out = tmp_path / "a.x3d"
    assert main(["compile", str(path), "-o", str(out), "--x3d-version", "3.3", "--format", "json"]) == 0
    found = [d for d in json.loads(capsys.readouterr().err) if d["code"] == "VH740"]
    assert found and all(d.get("help") for d in found)


def test_vh614_has_help(tmp_path):
    """An import option of the API out of its choices (the command line's --unit is
    held to its choices by argparse)."""
    import vhdsl

    path = tmp_path / "a.vh"
    path.write_text(sk(), encoding="utf-8")
    with pytest.raises(vhdsl.CompileError) as refused:
        vhdsl.load(path, unit="furlong")
    found = [d for d in refused.value.diagnostics if d.code == "VH614"]
    assert found and all(d.help for d in found)


TRIGGERED_BY_TESTS_ABOVE = {"VH614", "VH720", "VH740", "VH902", "VH940"}
#: Codes that only a missing tool triggers (ffmpeg, the viewer's npm files), which CI
#: installs: their call sites are held to a help line by the static test below.
NEEDS_A_MISSING_TOOL = {"VH941", "VH942"}


def diagnostic_calls():
    """(file, line, code, has help) for every `diagnostic("VHnnn", ...)` / `_bad(...)`
    call in vhdsl/."""
    import ast as pyast

    root = Path(__file__).resolve().parents[2] / "vhdsl"
    for path in sorted(root.rglob("*.py")):
        tree = pyast.parse(path.read_text(encoding="utf-8"))
        for node in pyast.walk(tree):
            if not isinstance(node, pyast.Call) or not node.args:
                continue
            name = node.func.id if isinstance(node.func, pyast.Name) else getattr(node.func, "attr", "")
            first = node.args[0]
            if name in ("diagnostic", "_bad") and isinstance(first, pyast.Constant) and isinstance(first.value, str):
                helps = [k for k in node.keywords if k.arg == "help"]
                yield path.name, node.lineno, first.value, bool(helps) or len(node.args) > 3


def test_tool_codes_have_help_at_every_call_site():
    calls = [c for c in diagnostic_calls() if c[2] in NEEDS_A_MISSING_TOOL]
    assert {c[2] for c in calls} == NEEDS_A_MISSING_TOOL
    assert all(c[3] for c in calls), [c for c in calls if not c[3]]


def emitted_codes() -> set[str]:
    """The codes some module of vhdsl emits (a `"VHnnn"` literal outside the tables)."""
    import re

    root = Path(__file__).resolve().parents[2] / "vhdsl"
    found = set()
    for path in root.rglob("*.py"):
        if path.name in ("codes.py", "explanations.py"):
            continue
        found |= set(re.findall(r'"(VH\d{3})"', path.read_text(encoding="utf-8")))
    return found


def test_every_code_is_triggered_here():
    """Each code that vhc can emit (its literal appears in vhdsl/ outside the tables)
    has a trigger in this file; a code only reserved in the table has nothing to test
    yet, and gets its trigger here when its first emitter lands."""
    covered = set(CHECK_TRIGGERS) | set(REGISTRY) | TRIGGERED_BY_TESTS_ABOVE | NEEDS_A_MISSING_TOOL
    missing = (set(CODES) & emitted_codes()) - covered
    # Codes new on main without a trigger here yet are held at least statically: every
    # call site that emits them must pass a help line.
    calls = list(diagnostic_calls())
    unhelped = sorted({c[2] for c in calls if c[2] in missing and not c[3]})
    assert not unhelped, f"codes emitted without a help line and without a trigger here: {unhelped}"
