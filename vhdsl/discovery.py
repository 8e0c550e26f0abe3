"""Which files a command reads: the one walker behind `check`, `compile`, `lint` and `fmt`.

:func:`collect_files` turns the paths on a command line into .vh files: a file is
taken as given (whatever its suffix), a folder means every ``*.vh`` below it, in
sorted order, skipping folders whose names start with ``.`` and ``node_modules`` /
``__pycache__``; ``-`` stands for standard input and is passed through. Each file
appears once; a path that does not exist becomes the one VH901 every command prints.
"""

from __future__ import annotations

import os
from pathlib import Path

from vhdsl.diagnostics.codes import cannot_read
from vhdsl.diagnostics.model import Diagnostic

SKIPPED_FOLDERS = {"node_modules", "__pycache__"}
STDIN = "-"


def walk(folder: Path):
    """Every ``*.vh`` file below ``folder`` (skipping hidden and tool folders), sorted
    by their path parts relative to ``folder``."""
    found = []
    for parent, subfolders, names in os.walk(folder):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith(".") and d not in SKIPPED_FOLDERS)
        found.extend(Path(parent) / n for n in names if n.endswith(".vh"))
    return sorted(found, key=lambda p: p.relative_to(folder).parts)


def collect_files(paths: list[str]) -> tuple[list[str], list[Diagnostic]]:
    """(the .vh files named by ``paths``, VH901 for each path that does not exist).

    Files keep the spelling the user gave; files found in a folder are spelt as the
    folder joined with their relative path, so diagnostics point where the user looks.
    """
    files: list[str] = []
    seen: set[Path] = set()
    problems: list[Diagnostic] = []

    def add(path: Path, shown: str) -> None:
        resolved = path.resolve()
        if resolved not in seen:
            seen.add(resolved)
            files.append(shown)

    for raw in paths:
        if raw == STDIN:
            if STDIN not in files:
                files.append(STDIN)
            continue
        path = Path(raw)
        if path.is_dir():
            for file in walk(path):
                add(file, str(file))
        elif path.is_file():
            add(path, raw)
        else:
            problems.append(cannot_read(raw))
    return files, problems
