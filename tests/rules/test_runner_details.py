"""Runner details: the progress bar's when and where, help lines, a crashing rule."""

from __future__ import annotations

import io

from tests.conftest import ROOT
from vhdsl.rules.config import Config, parse_config
from vhdsl.rules.runner import ProgressBar, lint_file, lint_paths

FIXTURES = ROOT / "tests" / "rules" / "fixtures"


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_only_on_a_terminal_and_never_in_ci(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.delenv("GITHUB_ACTIONS", raising=False)
    assert ProgressBar.wanted(Terminal()) and not ProgressBar.wanted(io.StringIO())
    monkeypatch.setenv("GITHUB_ACTIONS", "true")
    assert not ProgressBar.wanted(Terminal())


def test_progress_bar_draws_and_clears():
    stream = Terminal()
    bar = ProgressBar(stream, delay=0.0)
    for done in range(1, 5):
        bar(done, 4)
    bar.close()
    text = stream.getvalue()
    assert "] 4/4 files" in text and text.endswith("\r")


def test_hanim_names_suggest_the_closest(monkeypatch):
    monkeypatch.chdir(FIXTURES / "kinematics.hanim-name")
    found = lint_file("fail.vh", parse_config({"target": "hanim", "select": ["VH303"]}))[0]
    assert found[0].help.startswith("did you mean `l_hip`")
    assert found[1].help == "did you mean `l_knee`?"  # LeftKnee


def test_a_crashing_rule_is_an_internal_error(monkeypatch):
    from vhdsl.rules.style.unused_site import UnusedSite

    def boom(self, ctx):
        raise RuntimeError("kaputt")
        yield

    monkeypatch.setattr(UnusedSite, "check", boom)
    found = lint_paths([str(FIXTURES / "style.unused-site" / "pass.vh")], Config()).diagnostics
    assert [d.code for d in found] == ["VH902"] and "VH502" in found[0].message


def test_workers_give_what_one_process_gives_and_leave_the_collector_as_it_was(tmp_path):
    """With -j, this process lints the first file itself (its findings first) and the
    forked workers the rest, over frozen heap: the result is -j 1's, findings, order
    and the sources they point into alike, and nothing stays frozen after."""
    import gc

    names = ["style.unused-site", "style.unused-segment", "style.unused-site", "style.unused-segment"]
    for i, name in enumerate(names):
        for kind in ("fail", "pass"):
            (tmp_path / f"{i}_{kind}.vh").write_bytes((FIXTURES / name / f"{kind}.vh").read_bytes())
    serial = lint_paths([str(tmp_path)], Config(), jobs=1)
    parallel = lint_paths([str(tmp_path)], Config(), jobs=2)
    assert serial.files == parallel.files and len(serial.files) == 8
    assert serial.diagnostics and serial.diagnostics == parallel.diagnostics
    assert serial.diagnostics[0].span.path == serial.files[0]  # the parent's own file, first
    assert set(serial.sources) == set(parallel.sources)
    assert gc.get_freeze_count() == 0 and gc.isenabled()
