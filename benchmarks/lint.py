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

The parse cache is off for these runs (``VHC_NO_CACHE=1``: every file parsed, the
cold case); one more row times the second JOBS with the cache warm (a cache folder of
the benchmark's own, filled by a first run), the state of a repeated lint.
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
        cache = folder / ".cache"  # a dot folder: the lint's walk skips it
        env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_CACHE_DIR=str(cache), VHC_NO_CACHE="1")
        env.pop("GITHUB_ACTIONS", None)
        warm = f"{job_counts[min(1, len(job_counts) - 1)]} (cache warm)"
        rows = job_counts + [warm]
        envs = {j: env for j in job_counts}
        envs[warm] = dict(env, VHC_NO_CACHE="0")
        subprocess.run([sys.executable, "-m", "vhdsl", "lint", "--format", "concise", "--no-progress", str(folder)], env=envs[warm], capture_output=True)
        walls = {j: [] for j in rows}
        cpus = {j: [] for j in rows}
        outputs = {}
        for _ in range(runs):
            for row in rows:  # interleaved, so that load changes hit every -j alike
                jobs = row.split()[0]
                env = envs[row]
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                start = time.perf_counter()
                result = subprocess.run(
                    [sys.executable, "-m", "vhdsl", "lint", "-j", jobs, "--format", "concise", "--no-progress", str(folder)],
                    env=env,
                    capture_output=True,
                    text=True,
                )
                walls[row].append(time.perf_counter() - start)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpus[row].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
                if result.returncode not in (0, 1):
                    sys.stderr.write(result.stderr)
                    return 1
                outputs[row] = result.stdout
        if len(set(outputs.values())) != 1:
            print("the findings differ between job counts", file=sys.stderr)
            return 1
        findings = len(next(iter(outputs.values())).splitlines())
        print(f"goal: `vhc lint -j 2` on 500 files ≤ 2 s wall on an idle machine, and a speed-up over -j 1; anchor: -j {job_counts[0]}, same run")
        print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} CPUs; {n} files, {findings} findings (the same for every -j); medians of {runs}")
        base = statistics.median(walls[job_counts[0]])
        print(f"{'command':34}{'wall':>9}{'files/s':>9}{'CPU (all processes)':>21}{'speed-up':>10}")
        for row in rows:
            wall, cpu = statistics.median(walls[row]), statistics.median(cpus[row])
            print(f"{'vhc lint -j ' + row:34}{wall:7.2f} s{n / wall:9.0f}{cpu:19.2f} s{base / wall:9.2f}x")
        return 0


if __name__ == "__main__":
    sys.exit(main())
