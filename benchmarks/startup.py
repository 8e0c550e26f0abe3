"""Start-up cost of a command: ``vhc check examples/walk.vh`` and ``vhc --version``
beside ``python -c pass`` (the interpreter's own start), in the same run.

Run: ``python benchmarks/startup.py [RUNS]`` (default 20). Each command runs as a
fresh process RUNS times, interleaved; wall time (around the process) and CPU time
(user + system of the child, from ``resource``) are printed as medians with the load
average, and each command's cost beyond ``python -c pass``. On a shared machine the
CPU times and the difference to ``python -c pass`` are what to compare; issue 15's goal
is ``vhc check examples/walk.vh`` ≤ 200 ms wall on an idle machine.

Also printed: which heavy packages each command imported (``-X importtime``), so that
a command that starts importing something it does not need shows up here.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "pydantic", "lark", "jinja2", "vhdsl.backends", "vhdsl.rules", "vhdsl.ir", "vhdsl.lsp")

COMMANDS = [
    ("python -c pass", [sys.executable, "-c", "pass"]),
    ("vhc --version", [sys.executable, "-m", "vhdsl", "--version"]),
    ("vhc check examples/walk.vh", [sys.executable, "-m", "vhdsl", "check", "-q", str(ROOT / "examples" / "walk.vh")]),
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
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for _, argv in COMMANDS:  # warm the file cache and lark's table cache
        run(argv, env)
    walls = {label: [] for label, _ in COMMANDS}
    cpus = {label: [] for label, _ in COMMANDS}
    for _ in range(runs):
        for label, argv in COMMANDS:
            wall, cpu = run(argv, env)
            walls[label].append(wall)
            cpus[label].append(cpu)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {runs} runs each, interleaved; medians")
    base_wall, base_cpu = statistics.median(walls[COMMANDS[0][0]]), statistics.median(cpus[COMMANDS[0][0]])
    for label, argv in COMMANDS:
        wall, cpu = statistics.median(walls[label]), statistics.median(cpus[label])
        extra = "" if label == COMMANDS[0][0] else f"  (+{(wall - base_wall) * 1e3:.0f} ms wall, +{(cpu - base_cpu) * 1e3:.0f} ms CPU over python -c pass)"
        heavy = ", ".join(imported(argv, env)) or "none"
        print(f"{label:28} {wall * 1e3:7.1f} ms wall {cpu * 1e3:7.1f} ms CPU{extra}; imports: {heavy}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
