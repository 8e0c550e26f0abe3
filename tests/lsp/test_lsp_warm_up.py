"""The server's warm-up (vhdsl.lsp.server.warm_up): the small document it analyses at
start-up must stay a clean document that reaches every stage, or the first document
opened pays the imports again without anything failing."""

from __future__ import annotations

import subprocess
import sys

import pygls  # noqa: F401 - a test dependency: missing means a broken set-up, not a skip

from tests.lsp.client import ROOT


def test_warm_up_document_is_clean_and_reaches_every_stage():
    from vhdsl.lsp.analysis import analyze_document
    from vhdsl.lsp.server import WARM_UP

    analysis = analyze_document(WARM_UP, "<vhc warm-up>")
    assert analysis.module is not None
    assert analysis.diagnostics == []
    assert analysis.program is not None  # checked without errors, so linted
    assert set(analysis.program.local_skeletons) == {"WarmUp"}
    assert "Humanoid" in analysis.program.skeletons
    motion = analysis.program.motions["warm_up"]
    assert len(motion.keys) == 3


def test_warm_up_imports_what_a_first_analysis_needs():
    # In a fresh interpreter: after warm_up, the parser, the lint rules, the IR and the
    # printer the outline uses are loaded (none of them by importing the server).
    probe = (
        "import sys\n"
        "import vhdsl.lsp.server as server\n"
        "wanted = ['lark', 'vhdsl.syntax.parser', 'vhdsl.rules.motion.angular_speed', 'vhdsl.ir.kinematics', 'vhdsl.semantic.loader', 'vhdsl.format.printer']\n"
        "before = [m for m in wanted if m in sys.modules]\n"
        "server.warm_up()\n"
        "after = [m for m in wanted if m in sys.modules]\n"
        "print(before, after == wanted)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[] True", out.stdout  # none loaded before, all after
