"""Malformed inputs: each must give exit 1, its code at the right line and column,
and never a traceback.

Each case marks where the primary diagnostic must point with ``»`` (removed before
checking); the expected line and column are computed from the marker, so the table
reads like the file a user would write.
"""

from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

from tests.conftest import ROOT
from tests.helpers import positions

LEG = """skeleton Leg(height = 1.75 m) {
  joint hip root { dof rx [-120 deg, 30 deg], ry, rz
    segment thigh { length 0.211 H } }
  joint knee of hip { dof rx [0 deg, 150 deg]
    segment shank { length 0.237 H } }
}
"""

M = LEG + "motion m of Leg { duration 1 s; "

CASES = [
    # ---- syntax: tokens, characters, end of file
    ("VH001", "skeleton Leg { joint hip »{ } }"),
    ("VH001", "skeleton Leg { joint hip root { dof »rq } }"),
    ("VH001", "skeleton Leg { joint hip root { dof rx [1 deg, 2 deg »} }"),
    ("VH001", "skeleton »{ }"),
    ("VH001", "skeleton Leg { »segment s { length 1 m } }"),
    ("VH001", M + "key 0 s { knee.rx = 1 deg »hip.rx = 2 deg } }"),
    ("VH001", "use »42"),
    ("VH001", "skeleton Leg(height »1.75 m) { }"),
    ("VH001", M + "interpolate »cubic }"),
    ("VH001", "skeleton Leg { joint hip root { at end »end } }"),
    ("VH001", M + "channels knee.rx », }"),
    ("VH001", "skeleton Leg { joint hip root { segment s { gyration 0.5 about »middle } } }"),
    ("VH001", "skeleton Leg { joint hip root { dh »b 1 m } }"),
    ("VH001", "motion walk »Leg { }"),
    ("VH002", "skeleton Leg »# { }"),
    ("VH002", "skeleton Leg { joint hip root { at (0, 1, 0) m »@ } }"),
    ("VH002", "skeleton Leg { joint hip root { dof rx [1 deg, 2 deg] »$ } }"),
    ("VH003", "skeleton Leg { joint hip root { dof rx »"),
    ("VH003", "skeleton Leg(height = 1.75 m »"),
    ("VH004", "skeleton Leg { »/* never closed }"),
    ("VH004", 'use »"./never-closed.vh'),
    ("VH004", LEG + "motion m of Leg { rate 10 Hz channels knee.rx deg frames »{| 1 2 3 }"),
    ("VH006", LEG + "motion m of Leg { rate 10 Hz channels knee.rx deg frames {| 1\n 2\n »x3 |} }"),
    ("VH407", LEG + "motion m of Leg { rate 10 Hz channels knee.rx deg, hip.rx deg frames {|\n 1 2\n »3 4 5\n |} }"),
    # ---- structure: names, the tree, placement
    ("VH101", "skeleton Leg { joint hip root { } joint knee of »hpi { } }"),
    ("VH101", LEG + "motion m of »Lge { key 0 s { knee.rx = 0 deg } }"),
    ("VH101", M + "key 0 s { »kne.rx = 0 deg } }"),
    ("VH101", "skeleton Leg { joint hip root { segment s { length »0.5 H } } }"),
    ("VH101", "skeleton Leg(height = 1.75 m) { joint hip root { segment s { length 0.5 * »heigth } } }"),
    ("VH102", "skeleton Leg { joint hip root { } joint »hip of hip { } }"),
    ("VH102", "skeleton Leg { joint hip root { segment s { length 1 m } } joint knee of hip { segment »s { length 1 m } } }"),
    ("VH102", "skeleton Leg { joint hip root { } }\nskeleton »Leg { joint hip root { } }"),
    ("VH103", "skeleton »Leg { joint a of b { } joint b of a { } }"),
    ("VH103", "skeleton »Empty { }"),
    ("VH104", "skeleton Leg { joint a root { } joint »b root { } }"),
    ("VH105", "skeleton Leg { joint r root { } joint a of »b { } joint b of a { } }"),
    ("VH106", "skeleton Leg { joint hip root { segment s { length 1 m; »length 2 m } } }"),
    ("VH106", "skeleton Leg { joint hip root { } joint knee of hip { at (0, 1, 0) m; »at (0, 2, 0) m } }"),
    ("VH107", "skeleton Leg { joint hip root { dof rx, ry, »rx } }"),
    ("VH108", "skeleton Leg { joint hip root { } joint knee of hip { »at end } }"),
    ("VH108", "skeleton Leg { joint hip root { } joint »knee of hip { } }"),
    ("VH109", "skeleton Leg { joint pelvis root { } joint hip of pelvis { at (0.1, 0, 0) m } mirror »hip }"),
    ("VH109", "skeleton Leg { joint pelvis root { } mirror »pelvis }"),
    ("VH113", "use »nosuchmodule\nskeleton Leg { joint hip root { } }"),
    ("VH113", 'use »"./missing-file.vh"'),
    ("VH115", M + "key 0 s { »knee.ry = 0 deg } }"),
    # ---- units and values
    ("VH110", "skeleton Leg { joint hip root { dof rx [»-120, 30 deg] } }"),
    ("VH110", "skeleton Leg { joint hip root { segment s { length »0.4 } } }"),
    ("VH110", M + "key »0.5 { knee.rx = 1 deg } }"),
    ("VH110", M + "key 0 s { knee.rx = »80 } }"),
    ("VH111", "skeleton Leg { joint hip root { dof rx [»-5 cm, 30 deg] } }"),
    ("VH111", "skeleton Leg { joint hip root { dof tx [»-5 deg, 5 cm] } }"),
    ("VH111", "skeleton Leg { joint hip root { segment s { length 1 m; com »0.5 m } } }"),
    ("VH111", LEG + "motion m of Leg { duration »3 m; key 0 s { knee.rx = 0 deg } }"),
    ("VH111", "skeleton Leg { joint hip root { at (»1 m + 2 deg, 0, 0) m } }"),
    ("VH111", LEG + "motion m of Leg { rate 10 Hz channels »knee.rx cm frames {| 1 |} }"),
    ("VH112", "skeleton Leg { joint hip root { dof rx »[30 deg, -30 deg] } }"),
    ("VH112", "skeleton Leg { joint hip root { segment s { length »-1 m } } }"),
    ("VH112", "skeleton Leg { joint hip root { segment s { length 1 m; com »1.5 } } }"),
    ("VH112", "skeleton Leg { joint hip root { segment »s { mass 3 kg } } }"),
    ("VH112", "skeleton Leg { joint hip root { orient »(0, 0, 0) 90 deg } }"),
    ("VH112", "skeleton Leg { joint hip root { at (1 m / (»1 - 1), 0 m, 0 m) } }"),
    # ---- motions
    ("VH401", M + "key 0 s { knee.rx = 1 deg; »knee.rx = 2 deg } }"),
    ("VH402", M + "key 1 s { knee.rx = 1 deg } key »0.5 s { knee.rx = 2 deg } }"),
    ("VH403", LEG + "motion m of Leg { duration 1 s; key 0 s { knee.rx = 0 deg } key »2 s { knee.rx = 1 deg } }"),
    ("VH403", LEG + "motion m of Leg { duration 1 s; key »120 % { knee.rx = 1 deg } }"),
    ("VH404", M + "key 0 s { knee.rx = »170 deg } }"),
    ("VH404", M + "key 0 s { hip.rx = »-2.5 rad } }"),
    ("VH404", LEG + "motion m of Leg { rate 10 Hz channels knee.rx deg frames {|\n 10\n 20\n »200\n |} }"),
    ("VH405", LEG + "motion m of Leg { key »50 % { knee.rx = 1 deg } }"),
    ("VH405", LEG + "motion »m of Leg { key 0 s { knee.rx = 1 deg } }"),
    ("VH406", M + "key 0 s { knee.rx = 1 deg } »rate 10 Hz }"),
    ("VH408", LEG + "motion »m of Leg { rate 10 Hz frames {| 1 |} }"),
    ("VH409", LEG + "motion »m of Leg { duration 1 s }"),
    ("VH407", LEG + "motion m of Leg { rate 10 Hz channels knee.rx deg »frames {| 1 2 |} }"),
]


def _expected(marked: str) -> tuple[str, int, int]:
    index = marked.index("»")
    text = marked[:index] + marked[index + 1 :]
    before = marked[:index]
    line = before.count("\n") + 1
    column = index - (before.rfind("\n") + 1) + 1
    return text, line, column


def test_there_are_at_least_forty_cases():
    assert len(CASES) >= 40
    assert len({code for code, _ in CASES}) >= 25


@pytest.mark.parametrize("code,marked", CASES, ids=[f"{i:02d}-{c}" for i, (c, _) in enumerate(CASES)])
def test_malformed_input_points_at_the_problem(code, marked, tmp_path, monkeypatch):
    text, line, column = _expected(marked)
    monkeypatch.chdir(tmp_path)  # relative `use` paths resolve in an empty folder
    found = positions(text, str(tmp_path / "case.vh"))
    assert found, "expected a diagnostic"
    assert found[0] == (code, line, column), f"all diagnostics: {found}"


@pytest.mark.parametrize("code,marked", CASES, ids=[f"{i:02d}-{c}" for i, (c, _) in enumerate(CASES)])
def test_every_diagnostic_carries_a_hint(code, marked, tmp_path, monkeypatch):
    from tests.helpers import check_text

    text, _, _ = _expected(marked)
    monkeypatch.chdir(tmp_path)
    _, diagnostics, _ = check_text(text, str(tmp_path / "case.vh"))
    assert diagnostics[0].help, diagnostics[0]


def test_cli_exit_status_and_no_traceback(tmp_path):
    """Every case through the real command line: exit 1, the code, no traceback."""
    files = []
    for i, (code, marked) in enumerate(CASES):
        text, line, column = _expected(marked)
        path = tmp_path / f"case{i:02d}.vh"
        path.write_text(text, encoding="utf-8")
        files.append((path, code, line, column))

    def check(path):
        return subprocess.run(
            [sys.executable, "-m", "vhdsl", "check", "--format", "concise", str(path)],
            capture_output=True,
            text=True,
            cwd=tmp_path,
            env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"},
            timeout=60,
        )

    # One process a case, two at a time (the machine has 2 cores): half a minute less
    # of the suite's wall time, the same assertions on each case.
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(check, [path for path, *_ in files]))
    for (path, code, line, column), result in zip(files, results):
        assert result.returncode == 1, (path.read_text(), result.stderr)
        assert "Traceback" not in result.stderr
        first = result.stderr.splitlines()[0]
        assert first.startswith(f"{path}:{line}:{column}: error[{code}]"), (path.read_text(), result.stderr)


def test_keywords_are_whole_words():
    """Found by the fuzzer: `of_knee` once lexed as `of` + `_knee`."""
    assert positions("skeleton S { joint a root { } joint b of_a { } }")[0] == ("VH001", 1, 39)
    assert positions("skeleton S { joint a root { dh abc 1 m } }")[0] == ("VH001", 1, 32)


def test_parent_chain_into_an_unknown_joint_is_not_a_cycle():
    """Found by the fuzzer: a chain ending at an unknown parent crashed the cycle check."""
    found = positions("skeleton S { joint r root { } joint a of b { } joint b of ghost { } }")
    assert [code for code, _, _ in found] == ["VH101"]


def test_every_terminal_has_words():
    """Syntax errors never show lark's terminal names (NAME, LBRACE, __ANON_0)."""
    from vhdsl.syntax.errors import describe
    from vhdsl.syntax.parser import lark_parser

    parser = lark_parser()
    for terminal in parser.terminals:
        if terminal.name.startswith("_"):
            continue
        phrase = describe(terminal.name, parser)
        assert terminal.name not in phrase and "ANON" not in phrase, (terminal.name, phrase)
        assert phrase.startswith(("`", "a ", "an ")), (terminal.name, phrase)
