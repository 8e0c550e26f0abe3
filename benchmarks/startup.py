"""Start-up cost of a command: ``vhc check examples/walk.vh`` and ``vhc --version``
beside ``python -c pass`` (the interpreter's own start), in the same run.

Run: ``python benchmarks/startup.py [RUNS]`` (default 20) with the Python of the
install to measure: ``--installed`` first makes a throwaway venv with a normal
(not editable) ``pip install`` of this checkout and measures that, as a user's or
CI's install runs (an editable install's finder alone costs every start, the anchor's
too, about 13 ms on an idle machine). Each command runs as a fresh process RUNS
times, interleaved; wall time (around the process) and CPU time (user + system of the
child, from ``resource``) are printed as medians with the load average, and each
command's cost beyond ``python -c pass``. On a shared machine the CPU times and the
ratio to ``python -c pass`` are what to compare; issue 15's goal is ``vhc check
examples/walk.vh`` ≤ 200 ms wall on an idle machine (≈ 6.7× an anchor of 30 ms).

``check`` runs three ways, each with a cache folder of the benchmark's own, filled
by the warm-up: a repeated check, answered by the check results cache (its usual
state: the editor's save hook, pre-commit and CI re-check files that did not change);
with that cache off (``VHC_NO_CACHE=check``: the file is checked, its parse and the
stdlib's from the parse cache — the first check after an edit of another module);
**edited**: a copy of walk.vh with a new comment before each run, both caches on
(the first check after the user edits the file: its parse, with lark, and its check
are misses, the stdlib humanoid's parse a hit); and with both caches off
(``VHC_NO_CACHE=1``: every file parsed, lark imported). The
bytecode of vhdsl and of the measured Python's site-packages is compiled first, as
``pip install`` does on a user's machine (with ``PYTHONDONTWRITEBYTECODE`` set, as on
this project's machines, every run would otherwise compile numpy, pydantic, lark and
the checkout's changed modules from source again).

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


EDITED = "vhc check walk.vh (edited)"


def commands(python: str, edited: str) -> list:
    return [
        ("python -c pass", [python, "-c", "pass"], {}),
        ("vhc --version", [python, "-m", "vhdsl", "--version"], {}),
        ("vhc check walk.vh (repeated)", [python, "-m", "vhdsl", "check", "-q", WALK], {}),
        ("vhc check walk.vh (parse cache)", [python, "-m", "vhdsl", "check", "-q", WALK], {"VHC_NO_CACHE": "check"}),
        (EDITED, [python, "-m", "vhdsl", "check", "-q", edited], {}),
        ("vhc check walk.vh (no cache)", [python, "-m", "vhdsl", "check", "-q", WALK], {"VHC_NO_CACHE": "1"}),
    ]


def edit(path: str, n: int) -> None:
    """A copy of walk.vh at ``path`` with a comment of its own (``n``): bytes that no
    cache has seen, as after a user's edit (its parse and check are misses, the
    stdlib humanoid's parse a hit)."""
    Path(path).write_text(Path(WALK).read_text() + f"// edit {n}\n")


def installed_python(folder: str) -> str:
    """A throwaway venv in ``folder`` with this checkout installed normally (pip
    compiles its bytecode), and its Python."""
    subprocess.run([sys.executable, "-m", "venv", folder], check=True)
    python = str(Path(folder) / "bin" / "python")
    env = dict(os.environ, PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # pip compiles what it installs, as on a user's machine
    subprocess.run([python, "-m", "pip", "install", "-q", str(ROOT)], check=True, env=env)
    return python


def compile_everything(python: str) -> None:
    """Compile the bytecode of every module the commands may import: vhdsl and the
    measured Python's site-packages. With ``PYTHONDONTWRITEBYTECODE`` set when they
    were installed (as on this project's machines), numpy, pydantic and lark would
    otherwise be compiled from source by every run: hundreds of ms that no user's
    install pays."""
    paths = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_path('purelib')); print(sysconfig.get_path('platlib'))"], check=True, capture_output=True, text=True).stdout.split()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([python, "-m", "compileall", "-q", *sorted(set(paths)), str(ROOT / "vhdsl")], capture_output=True, env=env)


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
    args = [a for a in sys.argv[1:] if a != "--installed"]
    runs = int(args[0]) if args else 20
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as venv, tempfile.TemporaryDirectory() as work:
        edited, edits = str(Path(work) / "walk.vh"), 0
        base_env = dict(os.environ, VHC_CACHE_DIR=cache)
        base_env.pop("VHC_NO_CACHE", None)
        if "--installed" in sys.argv:
            python, where = installed_python(venv), "a normal install (throwaway venv, pip install .)"
        else:
            python, where = sys.executable, f"this checkout (PYTHONPATH), {sys.executable}"
            base_env["PYTHONPATH"] = str(ROOT)
        compile_everything(python)
        table = commands(python, edited)
        envs = {label: dict(base_env, **extra) for label, _, extra in table}
        for label, argv, _ in table:  # warm the file cache, lark's table cache and the parse cache
            edits += 1
            edit(edited, edits)
            run(argv, envs[label])
        walls = {label: [] for label, _, _ in table}
        cpus = {label: [] for label, _, _ in table}
        for _ in range(runs):
            for label, argv, _ in table:
                if label == EDITED:
                    edits += 1
                    edit(edited, edits)
                wall, cpu = run(argv, envs[label])
                walls[label].append(wall)
                cpus[label].append(cpu)
        edit(edited, edits + 1)
        heavy = {label: ", ".join(imported(argv, envs[label])) or "none" for label, argv, _ in table}
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"goal: `vhc check examples/walk.vh` ≤ {GOAL_MS:.0f} ms wall on an idle machine; anchor: `python -c pass`, same run")
    print(f"measured: {where}")
    print(f"load average {load}; {runs} runs each, interleaved; medians")
    anchor = table[0][0]
    base_wall, base_cpu = statistics.median(walls[anchor]), statistics.median(cpus[anchor])
    print(f"{'command':32}{'wall':>10}{'CPU':>10}{'wall - anchor':>15}{'CPU - anchor':>14}{'CPU / anchor':>14}  imports")
    for label, _, _ in table:
        wall, cpu = statistics.median(walls[label]), statistics.median(cpus[label])
        extra = ("", "", "") if label == anchor else (f"+{(wall - base_wall) * 1e3:.0f} ms", f"+{(cpu - base_cpu) * 1e3:.0f} ms", f"{cpu / base_cpu:.1f}x")
        print(f"{label:32}{wall * 1e3:7.1f} ms{cpu * 1e3:7.1f} ms{extra[0]:>15}{extra[1]:>14}{extra[2]:>14}  {heavy[label]}")
    for label in ("vhc check walk.vh (repeated)", "vhc check walk.vh (parse cache)", EDITED):
        wall, cpu = statistics.median(walls[label]), statistics.median(cpus[label])
        verdict = "met" if wall * 1e3 <= GOAL_MS else "not met"
        print(f"goal, {label}: {wall * 1e3:.0f} ms wall ({verdict} in this run; load decides: wall counts only on an idle machine), CPU {cpu / base_cpu:.1f}x the anchor")
    return 0


if __name__ == "__main__":
    sys.exit(main())
