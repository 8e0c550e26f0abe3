"""CI's bounded fuzz run: the coverage-guided target of fuzz/pipeline.py (atheris) on
its seed corpus for about a minute; any finding fails the test with its traceback.

The long campaign is recorded in docs/cli.md ("Fuzzing"); this run only keeps the
target working and catches what a minute finds. The corpus is copied, so CI never
changes fuzz/corpus.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SECONDS = int(os.environ.get("VHFUZZ_SECONDS", "60"))


def test_fuzz_target_for_a_minute(tmp_path):
    corpus = tmp_path / "corpus"
    shutil.copytree(ROOT / "fuzz" / "corpus", corpus)
    findings = tmp_path / "findings"
    findings.mkdir()
    run = subprocess.run(
        [sys.executable, str(ROOT / "fuzz" / "pipeline.py"), str(corpus), "-max_len=4096", "-timeout=30",
         f"-max_total_time={SECONDS}", "-print_final_stats=1", f"-artifact_prefix={findings}/"],
        capture_output=True, text=True, cwd=tmp_path, env=dict(os.environ, VHFUZZ_FINDINGS=str(findings)),
    )
    log = run.stderr[-4000:]
    assert run.returncode == 0, log
    executed = [l for l in run.stderr.splitlines() if l.startswith("stat::number_of_executed_units")]
    assert executed and int(executed[0].split()[-1]) >= 20, log
    problems = sorted(p for p in findings.glob("*.txt") if not p.name.startswith("slow-")) if findings.exists() else []
    assert not problems, "\n\n".join(p.read_text() for p in problems[:3])
