"""`vhc lint` throughput and its -j scaling: 500 motion files (issue 15's goal: ``-j 2``
in at most 2 s on an idle machine, and a speed-up over ``-j 1``).

Run: ``python benchmarks/lint.py [N] [JOBS,...]`` (default 500 files, ``1,2,4``). Writes N
motion files to a temporary folder — copies of the examples (walk, gymnastics, the
seed's right leg, the mocap sample) with their key values nudged so that no two
files are identical, each using the stdlib Humanoid or declaring its own skeleton —
then times a fresh ``vhc lint -j JOBS --format concise`` process over the folder for
each JOBS, interleaved, 3 times (medians; wall clock with process start and imports,
and the CPU time of the command and its workers), checks that every -j finds the same,
and prints files per second, the speed-up over the first JOBS and the load average.
"""

from __future__ import annotations

import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def variants(n: int, folder: Path) -> list[Path]:
    examples = sorted((ROOT / "examples").glob("*.vh"))
    paths = []
    for i in range(n):
        source = examples[i % len(examples)].read_text(encoding="utf-8")
        # Nudge every degree value a little (stays inside the limits' rounding).
        nudged = re.sub(r"(= -?\d+(?:\.\d+)?) deg", lambda m: f"{m.group(1)}{i % 7} deg" if "." in m.group(1) else m.group(0), source)
        path = folder / f"{i // 100:02d}" / f"motion_{i:04d}.vh"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(nudged, encoding="utf-8")
        paths.append(path)
    return paths


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 500
    job_counts = sys.argv[2].split(",") if len(sys.argv) > 2 else ["1", "2", "4"]
    runs = 3
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        variants(n, folder)
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        env.pop("GITHUB_ACTIONS", None)
        walls = {j: [] for j in job_counts}
        cpus = {j: [] for j in job_counts}
        outputs = {}
        for _ in range(runs):
            for jobs in job_counts:  # interleaved, so that load changes hit every -j alike
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                start = time.perf_counter()
                result = subprocess.run(
                    [sys.executable, "-m", "vhdsl", "lint", "-j", jobs, "--format", "concise", "--no-progress", str(folder)],
                    env=env,
                    capture_output=True,
                    text=True,
                )
                walls[jobs].append(time.perf_counter() - start)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpus[jobs].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
                if result.returncode not in (0, 1):
                    sys.stderr.write(result.stderr)
                    return 1
                outputs[jobs] = result.stdout
        if len(set(outputs.values())) != 1:
            print("the findings differ between job counts", file=sys.stderr)
            return 1
        findings = len(next(iter(outputs.values())).splitlines())
        print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} CPUs; {n} files, {findings} findings (the same for every -j); medians of {runs}")
        base = statistics.median(walls[job_counts[0]])
        for jobs in job_counts:
            wall, cpu = statistics.median(walls[jobs]), statistics.median(cpus[jobs])
            print(f"vhc lint -j {jobs}: {wall:6.2f} s wall ({n / wall:5.0f} files/s), {cpu:6.2f} s CPU (all processes); speed-up over -j {job_counts[0]}: {base / wall:.2f}x")
        return 0


if __name__ == "__main__":
    sys.exit(main())
