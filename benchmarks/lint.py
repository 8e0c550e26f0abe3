"""`vhc lint` throughput and its -j scaling: 500 motion files (issue 15's goal: ``-j 2``
in at most 2 s on an idle machine, and a speed-up over ``-j 1``).

Run: ``python benchmarks/lint.py [N] [JOBS,...] [M]`` (default 500 files, ``1,2,4``, 24).

**What the 500 files are.** The goal was set when every example was a keyed or dense
motion. Since then some examples carry constraints (``plant``, ``pin``, ``reach``,
``floor``) that every check solves — seconds of IK per file — and one is made of other
motions (``composition.vh``: a dozen ``from`` motions lowered and sampled through the
motion algebra, about 0.4 s of CPU a file at load 11, 30 times a keyed file), so a copy
of all the examples measures the solver and the algebra, not linting. The N files are
therefore copies of the examples whose motions are all keyed or dense (found by
checking each: no constraint to solve, no composition — walk, the seed's right leg,
the mocap sample; each uses the stdlib Humanoid or declares its own skeleton), their
key values nudged so that no two files are identical: a project's ordinary motion
files. The other examples (gymnastics, walk_hanim, walk_retargeted, composition) are
timed as well, on M copies of their own, with the ``walk.vh`` they use beside them:
that cost is real and is printed, not hidden.

Each row is a fresh ``vhc lint -j JOBS --format concise`` process over the folder,
interleaved, 3 times (medians; once for the constrained files): wall clock with
process start and imports, and the CPU time of the command and its workers. Every -j
must find the same (checked); printed: files per second, the speed-up over the first
JOBS, the load average, and whether the goal was met in this run.

The bytecode of vhdsl and of the Python's site-packages is compiled first, as ``pip
install`` does on a user's machine: with ``PYTHONDONTWRITEBYTECODE`` set (as on this
project's machines) every run's parent process would otherwise compile vhdsl's
modules from source before forking its workers (about 0.3 s of CPU at load 20, all of
it before the workers start).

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
GOAL_S = 2.0
GOAL_FILES = 500


def solves(path: Path) -> bool:
    """Whether checking ``path`` solves constraints or lowers a composed motion (in a
    fresh process: the benchmark itself imports nothing of vhdsl)."""
    code = (
        "import sys, vhdsl\nfrom vhdsl.ir.model import needs_solving\np = vhdsl.check(sys.argv[1])\n"
        "print(needs_solving(p) or any(m.composition is not None for m in p.motions.values()))"
    )
    out = subprocess.run([sys.executable, "-c", code, str(path)], env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True, text=True, check=True)
    return out.stdout.strip() == "True"


def variants(n: int, folder: Path, examples: list[Path]) -> list[Path]:
    paths = []
    for i in range(n):
        source = examples[i % len(examples)].read_text(encoding="utf-8")
        # Nudge every degree value a little (stays inside the limits' rounding).
        nudged = re.sub(r"(= -?\d+(?:\.\d+)?) deg", lambda m: f"{m.group(1)}{i % 7} deg" if "." in m.group(1) else m.group(0), source)
        path = folder / f"{i // 100:02d}" / f"motion_{i:04d}.vh"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(nudged, encoding="utf-8")
        paths.append(path)
    for sub in {p.parent for p in paths}:  # the module `use "walk.vh"` names, beside its users
        if any('"walk.vh"' in p.read_text(encoding="utf-8") or '"./walk.vh"' in p.read_text(encoding="utf-8") for p in paths if p.parent == sub):
            (sub / "walk.vh").write_bytes((ROOT / "examples" / "walk.vh").read_bytes())
    return paths


def compile_bytecode() -> None:
    """Compile vhdsl's and site-packages' bytecode (as benchmarks/startup.py does)."""
    import sysconfig

    paths = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([sys.executable, "-m", "compileall", "-q", *sorted(paths), str(ROOT / "vhdsl")], capture_output=True, env=env)


def lint(folder: Path, jobs: str, env) -> tuple[float, float, str, int]:
    """(wall s, CPU s of the process and its workers, stdout, exit status)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "vhdsl", "lint", "-j", jobs, "--format", "concise", "--no-progress", str(folder)],
        env=env,
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode not in (0, 1):
        sys.stderr.write(result.stderr)
    return wall, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, result.stdout, result.returncode


def table(title: str, n: int, rows, walls, cpus, base_row: str) -> None:
    print(title)
    base = statistics.median(walls[base_row])
    print(f"{'command':34}{'wall':>9}{'files/s':>9}{'CPU (all processes)':>21}{'CPU / file':>12}{'speed-up':>10}")
    for row in rows:
        wall, cpu = statistics.median(walls[row]), statistics.median(cpus[row])
        print(f"{'vhc lint -j ' + row:34}{wall:7.2f} s{n / wall:9.0f}{cpu:19.2f} s{cpu / n * 1e3:9.1f} ms{base / wall:9.2f}x")


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else GOAL_FILES
    job_counts = sys.argv[2].split(",") if len(sys.argv) > 2 else ["1", "2", "4"]
    m = int(sys.argv[3]) if len(sys.argv) > 3 else 24
    runs = 3
    compile_bytecode()
    examples = sorted((ROOT / "examples").glob("*.vh"))
    solving = {p: solves(p) for p in examples}
    plain = [p for p in examples if not solving[p]]
    constrained = [p for p in examples if solving[p]]
    with tempfile.TemporaryDirectory() as tmp:
        folder, heavy = Path(tmp) / "plain", Path(tmp) / "constrained"
        variants(n, folder, plain)
        n_heavy = len(variants(m, heavy, constrained)) if constrained and m else 0
        cache = Path(tmp) / ".cache"
        env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_CACHE_DIR=str(cache), VHC_NO_CACHE="1")
        env.pop("GITHUB_ACTIONS", None)
        warm = f"{job_counts[min(1, len(job_counts) - 1)]} (cache warm)"
        rows = job_counts + [warm]
        envs = {j: env for j in job_counts}
        envs[warm] = dict(env, VHC_NO_CACHE="0")
        lint(folder, "1", envs[warm])  # fills the cache of the warm row
        walls = {j: [] for j in rows}
        cpus = {j: [] for j in rows}
        outputs = {}
        for _ in range(runs):
            for row in rows:  # interleaved, so that load changes hit every -j alike
                wall, cpu, out, status = lint(folder, row.split()[0], envs[row])
                if status not in (0, 1):
                    return 1
                walls[row].append(wall)
                cpus[row].append(cpu)
                outputs[row] = out
        if len(set(outputs.values())) != 1:
            print("the findings differ between job counts", file=sys.stderr)
            return 1
        heavy_rows = job_counts[:2]
        heavy_walls = {j: [] for j in heavy_rows}
        heavy_cpus = {j: [] for j in heavy_rows}
        heavy_outputs = {}
        for row in heavy_rows if n_heavy else []:
            wall, cpu, out, status = lint(heavy, row, env)
            if status not in (0, 1):
                return 1
            heavy_walls[row].append(wall)
            heavy_cpus[row].append(cpu)
            heavy_outputs[row] = out
        if len(set(heavy_outputs.values())) > 1:
            print("the findings on the constrained files differ between job counts", file=sys.stderr)
            return 1
    findings = len(next(iter(outputs.values())).splitlines())
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"goal: `vhc lint -j 2` on {GOAL_FILES} files ≤ {GOAL_S:g} s wall on an idle machine, and a speed-up over -j 1; anchor: -j {job_counts[0]}, same run")
    print(f"load average {load}; {os.cpu_count()} CPUs; medians of {runs}")
    table(
        f"{n} files, copies of the keyed and dense examples ({', '.join(p.name for p in plain)}); {findings} findings, the same for every -j",
        n,
        rows,
        walls,
        cpus,
        job_counts[0],
    )
    if "2" in walls:
        wall = statistics.median(walls["2"])
        verdict = "met" if wall <= GOAL_S * n / GOAL_FILES else "not met"
        print(f"goal, -j 2 on {n} files: {wall:.2f} s wall ({verdict} in this run; wall counts only on an idle machine), speed-up {statistics.median(walls['1']) / wall:.2f}x over -j 1")
    if n_heavy:
        table(
            f"{n_heavy} files, copies of the constrained and composed examples ({', '.join(p.name for p in constrained)}), walk.vh beside them; one run each",
            n_heavy,
            heavy_rows,
            heavy_walls,
            heavy_cpus,
            heavy_rows[0],
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
