"""benchmarks/scale.py splits each command's CPU time and peak memory by stage.

The split comes from wrapping each stage's entry point in a child process that runs
the real `vhc` command; these tests run it on tiny generated inputs and check that the
stages a command goes through are the ones reported, and that their CPU seconds add
up to no more than the process's own.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCALE = ROOT / "benchmarks" / "scale.py"


def _rows(*args: str) -> list[list[str]]:
    out = subprocess.run([sys.executable, str(SCALE), "--scale", "0.0005", *args], capture_output=True, text=True, timeout=300, check=True).stdout
    lines = [line for line in out.splitlines() if line.startswith("| ")]
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    return [dict(zip(header, (c.strip() for c in line.strip("|").split("|")))) for line in lines[1:]]


def test_each_command_reports_the_stages_it_runs(tmp_path):
    rows = {(r["input"], r["command"]): r for r in _rows("--only", "keys", "--keep", str(tmp_path))}
    ran = {
        ("keys", "check"): {"parse", "semantic"},
        ("keys", "lint"): {"parse", "semantic", "lint"},
        ("keys", "fmt"): {"parse", "fmt"},
        ("keys", "compile"): {"parse", "semantic", "ir", "emit"},
    }
    for key, stages in ran.items():
        row = rows[key]
        assert row["exit"] in ("0", "1"), row
        reported = {s for s in ("parse", "semantic", "ir", "lint", "fmt", "emit") if row[s]}
        assert stages <= reported, (key, reported)
        if key[1] != "lint":
            assert "lint" not in reported, key
        if key[1] != "compile":
            assert "emit" not in reported, key
        # each cell is "CPU s / peak MB": the stages' CPU is the process's, split
        cpu = sum(float(row[s].split(" / ")[0]) for s in ("parse", "semantic", "ir", "lint", "fmt", "emit", "diagnostics", "other") if row[s])
        assert cpu <= float(row["CPU s"]) + 0.15, row
        assert max(float(row[s].split(" / ")[1]) for s in stages) <= float(row["peak MB"]), row
