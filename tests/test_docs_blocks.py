"""The docs cannot drift: every ```vh block in README.md and docs/*.md is checked and
must be in the canonical layout, and every output they show is regenerated and compared.

Conventions (for whoever adds a block):

* a ```vh block must pass `vhc check` and `vhc fmt --check`;
* ``<!-- vhc: error -->`` on the line before it: the block must fail `vhc check`
  (exit 1); if it parses, it must still be canonical;
* ``<!-- vhc: fragment -->``: a piece of a module (not checked; say so on purpose);
* the block's file name is the ``name.vh`` in backticks on the line before it
  ("For this file, `wave.vh`:"), else the file the ``-->`` line of the output right
  after it names, else ``block.vh``;
* an output block (```text / ```json) right after an error block is that block's
  `vhc check NAME` output; one after a line that starts with a command in backticks
  ("`vhc check --format json wave.vh` (exit status 1):") is that command's output, run
  in a folder holding the section's blocks. Both are compared exactly.

``python -m pytest tests/test_docs_blocks.py --update-golden`` rewrites the blocks in
the canonical layout and the outputs as vhc prints them; review the diff. docs/rules.md
is generated from the rules (tests/rules/test_rules_docs.py) and its examples show what
each rule reports (fragments among them), so it is not part of this test.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tests.conftest import ROOT

DOCS = [ROOT / "README.md", *sorted(p for p in (ROOT / "docs").glob("*.md") if p.name != "rules.md")]
FENCE = re.compile(r"^( *)```([a-z]*)\n(.*?)^\1```\n", re.M | re.S)
MARKER = re.compile(r"<!-- vhc: (error|fragment) -->\s*$")
COMMAND = re.compile(r"^`(vhc [^`]+)`")
SUMMARY = re.compile(r"^vhc: .*\n", re.M)


@dataclass
class Block:
    doc: Path
    kind: str  # vh, text, json, ...
    body: str
    start: int  # offset of the body in the document
    line: int  # line of the opening fence
    marker: str = ""
    indented: bool = False
    name: str = "block.vh"
    command: list[str] = field(default_factory=list)  # for an output block


def blocks(doc: Path) -> list[Block]:
    text = doc.read_text(encoding="utf-8")
    out: list[Block] = []
    for m in FENCE.finditer(text):
        before = text[: m.start()].rstrip("\n").splitlines()
        previous = before[-1] if before else ""
        indent = m.group(1)
        body = m.group(3)
        if indent:  # a block inside a list item: not rewritten, so only its text matters
            body = "".join(line[len(indent) :] if line.startswith(indent) else line for line in body.splitlines(True))
        block = Block(doc, m.group(2), body, m.start(3), text[: m.start()].count("\n") + 1)
        block.indented = bool(indent)
        if block.kind == "vh":
            marker = MARKER.search(previous)
            block.marker = marker.group(1) if marker else ""
            lead = before[-2] if marker and len(before) > 1 else previous
            named = re.search(r"`([\w.-]+\.vh)`", lead) or (re.search(r"`([\w.-]+\.vh)`", before[-3]) if len(before) > 2 and marker else None)
            if named:
                block.name = named.group(1)
        else:
            command = COMMAND.match(previous)
            if command:
                block.command = shlex.split(command.group(1))[1:]
            elif out and out[-1].kind == "vh" and out[-1].marker == "error" and out[-1].start + len(out[-1].body) + 5 >= m.start():
                block.command = ["check", "@previous"]
            if block.command and out and out[-1].kind == "vh":
                arrow = re.search(r"--> ([\w.-]+\.vh):", block.body)
                if arrow and out[-1].name == "block.vh":
                    out[-1].name = arrow.group(1)
        out.append(block)
    return out


def vhc(args, cwd: Path, stdin: str | None = None):
    env = {k: v for k, v in os.environ.items() if k not in ("GITHUB_ACTIONS", "CI", "FORCE_COLOR")}
    env.update(PYTHONPATH=str(ROOT), NO_COLOR="1")
    return subprocess.run([sys.executable, "-m", "vhdsl", *args], cwd=cwd, env=env, capture_output=True, text=True, input=stdin, timeout=120)


def where(block: Block) -> str:
    return f"{block.doc.relative_to(ROOT)}:{block.line}"


def test_every_vh_block_checks_and_is_canonical(tmp_path, update_golden):
    # Each block is checked as a file of docs/ in a copy of the project (a `vhc.toml`
    # marks its top), so `use "../examples/walk.vh"` finds the walk as a reader's
    # checkout would, and stays inside the project (VH119).
    import shutil

    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    (tmp_path / "vhc.toml").write_text("", encoding="utf-8")
    here = tmp_path / "docs"
    here.mkdir()
    problems, fixes = [], {}
    for doc in DOCS:
        for block in blocks(doc):
            if block.kind != "vh" or block.marker == "fragment":
                continue
            file = here / block.name
            file.write_text(block.body, encoding="utf-8")
            checked = vhc(["check", "--format", "concise", block.name], here)
            first = (checked.stderr.splitlines() or [""])[0]
            if block.marker == "error" and checked.returncode != 1:
                problems.append(f"{where(block)}: marked `<!-- vhc: error -->` but `vhc check` exits {checked.returncode}; remove the marker or make the example wrong")
            elif block.marker != "error" and checked.returncode != 0:
                problems.append(
                    f"{where(block)}: `vhc check` fails ({first}); fix the example, or mark it `<!-- vhc: error -->` (meant to fail) "
                    "or `<!-- vhc: fragment -->` (a piece of a module) on the line before the fence"
                )
            formatted = vhc(["fmt", "-"], here, stdin=block.body)
            if formatted.returncode == 0 and formatted.stdout != block.body:
                if update_golden and not block.indented:
                    fixes[(block.doc, block.start, len(block.body))] = formatted.stdout
                else:
                    problems.append(
                        f"{where(block)}: not in the canonical layout; replace the block with `vhc fmt`'s output "
                        f"(or run `python -m pytest tests/test_docs_blocks.py --update-golden`):\n{formatted.stdout}"
                    )
    _apply(fixes)
    assert not problems, "\n\n".join(problems)


def test_every_shown_output_is_what_vhc_prints(tmp_path, update_golden):
    problems, fixes = [], {}
    for doc in DOCS:
        section: list[Block] = []
        for block in blocks(doc):
            if block.kind == "vh":
                section.append(block)
                continue
            if not block.command:
                continue
            folder = tmp_path / f"{doc.stem}-{block.line}"
            folder.mkdir()
            for vh in section:
                if vh.marker != "fragment":
                    (folder / vh.name).write_text(vh.body, encoding="utf-8")
            args = [section[-1].name if a == "@previous" else a for a in block.command]
            result = vhc(args, folder)
            shown = result.stdout + result.stderr
            if block.command[-1] == "@previous" and not SUMMARY.search(block.body):
                shown = SUMMARY.sub("", shown)
            if shown != block.body:
                if update_golden:
                    fixes[(block.doc, block.start, len(block.body))] = shown
                else:
                    problems.append(
                        f"{where(block)}: the output shown is not what `vhc {' '.join(args)}` prints; replace it with "
                        f"(or run `python -m pytest tests/test_docs_blocks.py --update-golden`):\n{shown}"
                    )
    _apply(fixes)
    assert not problems, "\n\n".join(problems)


def _apply(fixes: dict) -> None:
    """Rewrite each document's blocks, last first so the offsets stay valid."""
    by_doc: dict[Path, list] = {}
    for (doc, start, length), text in fixes.items():
        by_doc.setdefault(doc, []).append((start, length, text))
    for doc, edits in by_doc.items():
        text = doc.read_text(encoding="utf-8")
        for start, length, new in sorted(edits, reverse=True):
            text = text[:start] + new + text[start + length :]
        doc.write_text(text, encoding="utf-8")


def test_every_python_block_runs():
    """Every ```python block of the docs runs as written, from the repository's root
    (one interpreter for all of them, each block in a fresh namespace)."""
    found = [b for doc in DOCS for b in blocks(doc) if b.kind == "python"]
    assert len(found) >= 3  # api.md: the overview, composing motions, retarget and ⊖/⊕
    script = "import sys\nfor where, body in BLOCKS:\n    exec(compile(body, where, 'exec'), {'__name__': '__docs__'})\n"
    program = f"BLOCKS = {[(where(b), b.body) for b in found]!r}\n{script}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", program], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]


def test_the_conventions_are_followed_by_the_docs_themselves():
    """The test finds what it should: the README's example, cli.md's three outputs."""
    readme = [b for b in blocks(ROOT / "README.md") if b.kind == "vh"]
    assert readme, "README.md shows its example as a ```vh block"
    cli = blocks(ROOT / "docs" / "cli.md")
    commands = [b.command for b in cli if b.command]
    assert ["check", "wave.vh"] in commands and ["check", "--format", "json", "wave.vh"] in commands
    assert any(b.kind == "vh" and b.name == "wave.vh" and b.marker == "error" for b in cli)
