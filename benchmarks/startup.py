"""Start-up cost of a command: ``vhc check examples/walk.vh`` and ``vhc --version``
beside ``python -c pass`` (the interpreter's own start), in the same run.

Run: ``python benchmarks/startup.py [RUNS]`` (default 20). Each command runs as a
fresh process RUNS times, interleaved; wall time (around the process) and CPU time
(user + system of the child, from ``resource``) are printed as medians with the load
average, and each command's cost beyond ``python -c pass``. On a shared machine the
CPU times and the difference to ``python -c pass`` are what to compare; issue 15's goal
is ``vhc check examples/walk.vh`` ≤ 200 ms wall on an idle machine.

``check`` runs twice: with the parse cache warm (its usual state: the second check of
a file and every check of the stdlib's modules; a cache folder of its own, filled by
the warm-up) and with ``VHC_NO_CACHE=1`` (every file parsed, lark imported).

Also printed: which heavy packages each command imported (``-X importtime``), so that
a command that starts importing something it does not need shows up here.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "pydantic", "lark", "jinja2", "vhdsl.backends", "vhdsl.rules", "vhdsl.ir", "vhdsl.lsp")
GOAL_MS = 200.0
WALK = str(ROOT / "examples" / "walk.vh")

COMMANDS = [
    ("python -c pass", [sys.executable, "-c", "pass"], {}),
    ("vhc --version", [sys.executable, "-m", "vhdsl", "--version"], {}),
    ("vhc check walk.vh (cache warm)", [sys.executable, "-m", "vhdsl", "check", "-q", WALK], {}),
    ("vhc check walk.vh (no cache)", [sys.executable, "-m", "vhdsl", "check", "-q", WALK], {"VHC_NO_CACHE": "1"}),
]


def run(argv, env) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(argv, env=env, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def imported(argv, env) -> list[str]:
    result = subprocess.run([argv[0], "-X", "importtime", *argv[1:]], env=env, capture_output=True, text=True, check=True)
    names = {line.rsplit("|", 1)[-1].strip() for line in result.stderr.splitlines() if line.startswith("import time:")}
    return [h for h in HEAVY if any(n == h or n.startswith(h + ".") for n in names)]


def main() -> int:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    with tempfile.TemporaryDirectory() as cache:
        base_env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_CACHE_DIR=cache)
        base_env.pop("VHC_NO_CACHE", None)
        envs = {label: dict(base_env, **extra) for label, _, extra in COMMANDS}
        for label, argv, _ in COMMANDS:  # warm the file cache, lark's table cache and the parse cache
            run(argv, envs[label])
        walls = {label: [] for label, _, _ in COMMANDS}
        cpus = {label: [] for label, _, _ in COMMANDS}
        for _ in range(runs):
            for label, argv, _ in COMMANDS:
                wall, cpu = run(argv, envs[label])
                walls[label].append(wall)
                cpus[label].append(cpu)
        heavy = {label: ", ".join(imported(argv, envs[label])) or "none" for label, argv, _ in COMMANDS}
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"goal: `vhc check examples/walk.vh` ≤ {GOAL_MS:.0f} ms wall on an idle machine; anchor: `python -c pass`, same run")
    print(f"load average {load}; {runs} runs each, interleaved; medians")
    anchor = COMMANDS[0][0]
    base_wall, base_cpu = statistics.median(walls[anchor]), statistics.median(cpus[anchor])
    print(f"{'command':32}{'wall':>10}{'CPU':>10}{'wall - anchor':>15}{'CPU - anchor':>14}{'CPU / anchor':>14}  imports")
    for label, _, _ in COMMANDS:
        wall, cpu = statistics.median(walls[label]), statistics.median(cpus[label])
        extra = ("", "", "") if label == anchor else (f"+{(wall - base_wall) * 1e3:.0f} ms", f"+{(cpu - base_cpu) * 1e3:.0f} ms", f"{cpu / base_cpu:.1f}x")
        print(f"{label:32}{wall * 1e3:7.1f} ms{cpu * 1e3:7.1f} ms{extra[0]:>15}{extra[1]:>14}{extra[2]:>14}  {heavy[label]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
