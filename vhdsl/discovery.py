"""Which files a command reads: the one walker behind `check`, `compile`, `lint` and `fmt`.

:func:`collect_files` turns the paths on a command line into .vh files: a file is
taken as given (whatever its suffix, even if excluded: naming it is asking for it), a
folder means every ``*.vh`` below it, in sorted order, skipping

* folders whose names start with ``.`` and ``node_modules`` / ``__pycache__``;
* what ``.gitignore`` files ignore — those in the folders walked and in their parents
  up to the repository's root (the folder holding ``.git``), with git's rules for
  ``!`` negation, a trailing ``/`` (folders only), a ``/`` that anchors a pattern to
  its file's folder, and ``*``, ``?``, ``[...]`` and ``**`` (see :class:`GitIgnore`);
* what the caller's ``skip(path, is_dir)`` says (the configuration's ``exclude``).

``-`` stands for standard input and is passed through. Each file appears once; a path
that does not exist becomes the one VH901 every command prints.
"""

from __future__ import annotations

import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Callable

from vhdsl.diagnostics.codes import cannot_read
from vhdsl.diagnostics.model import Diagnostic
from vhdsl.source import unreadable

SKIPPED_FOLDERS = {"node_modules", "__pycache__"}
STDIN = "-"

Skip = Callable[[Path, bool], bool]


def glob_regex(pattern: str, anchored: bool) -> re.Pattern:
    """A gitignore-style glob as a regular expression over a ``/``-separated relative
    path: ``*`` and ``?`` stay within one name, ``**`` crosses folders; an unanchored
    pattern matches at any depth."""
    out, i = [], 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out.append("(?:.*/)?")
            i += 3
        elif pattern.startswith("/**", i) and i + 3 == len(pattern):
            out.append("/.*")
            i += 3
        elif pattern.startswith("**", i):
            out.append(".*")
            i += 2
        elif pattern[i] == "*":
            out.append("[^/]*")
            i += 1
        elif pattern[i] == "?":
            out.append("[^/]")
            i += 1
        elif pattern[i] == "[":
            end = pattern.find("]", i + 1)
            if end == -1:
                out.append(re.escape("["))
                i += 1
            else:
                body = pattern[i + 1 : end].replace("\\", "\\\\")
                out.append("[" + ("^" + body[1:] if body.startswith("!") else body) + "]")
                i = end + 1
        else:
            out.append(re.escape(pattern[i]))
            i += 1
    prefix = "" if anchored else "(?:.*/)?"
    return re.compile(prefix + "".join(out) + "(?:/.*)?")


class GitIgnore:
    """The patterns of one ``.gitignore``, matched against paths relative to its folder."""

    def __init__(self, folder: Path, text: str):
        self.folder = folder
        self.rules: list[tuple[re.Pattern, bool, bool]] = []  # (regex, negated, folders only)
        for raw in text.splitlines():
            line = raw.rstrip()
            if not line or line.startswith("#"):
                continue
            negated = line.startswith("!")
            if negated:
                line = line[1:]
            line = line.replace("\\#", "#").replace("\\!", "!")
            only_dirs = line.endswith("/")
            line = line.rstrip("/")
            if not line:
                continue
            anchored = "/" in line
            self.rules.append((glob_regex(line.lstrip("/"), anchored), negated, only_dirs))

    def decision(self, path: Path, is_dir: bool) -> bool | None:
        """True: ignored; False: re-included by a ``!`` pattern; None: no pattern says."""
        try:
            relative = path.relative_to(self.folder).as_posix()
        except ValueError:
            return None
        verdict = None
        for regex, negated, only_dirs in self.rules:
            if only_dirs and not is_dir:
                continue
            if regex.fullmatch(relative):
                verdict = not negated
        return verdict


@lru_cache(maxsize=1024)
def _gitignore(folder: Path) -> GitIgnore | None:
    file = folder / ".gitignore"
    try:
        return GitIgnore(folder, file.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return None


def _ancestors_to_repository(folder: Path) -> list[Path]:
    """``folder`` and its parents up to the repository root (the folder with ``.git``),
    outermost first; just ``folder`` when it is in no repository."""
    chain = []
    for candidate in [folder, *folder.parents]:
        chain.append(candidate)
        if (candidate / ".git").exists():
            return list(reversed(chain))
    return [folder]


def ignored(path: Path, is_dir: bool, ignores: list[GitIgnore]) -> bool:
    """Whether the deepest ``.gitignore`` that has a say ignores ``path``."""
    verdict = None
    for ignore in ignores:
        decision = ignore.decision(path, is_dir)
        if decision is not None:
            verdict = decision
    return bool(verdict)


def walk(folder: Path, skip: Skip | None = None, gitignore: bool = True, include=None):
    """Every ``*.vh`` file below ``folder`` (see the module docstring for what is
    skipped), sorted by their path parts relative to ``folder``; also the foreign files
    walks pick up (``.bvh``: :data:`vhdsl.importers.WALKED`) and the other foreign files
    (``.x3d``, ``.wrl``, ...: usually vhc's own output) that ``include(path)`` accepts
    (a configuration's ``extend-include`` globs)."""
    from vhdsl.importers import is_foreign, walked  # lazily: the registry of foreign suffixes

    root = folder.resolve()
    base = [g for g in (_gitignore(f) for f in _ancestors_to_repository(root)) if g] if gitignore else []
    found = []
    stack: dict[Path, list[GitIgnore]] = {root: base}
    for parent, subfolders, names in os.walk(folder):
        here = Path(parent)
        ignores = stack.get(here.resolve(), base)
        keep = []
        for d in sorted(subfolders):
            if d.startswith(".") or d in SKIPPED_FOLDERS:
                continue
            path = here / d
            if gitignore and ignored(path.resolve(), True, ignores):
                continue
            if skip is not None and skip(path, True):
                continue
            keep.append(d)
            own = _gitignore(path.resolve()) if gitignore else None
            stack[path.resolve()] = ignores + [own] if own else ignores
        subfolders[:] = keep
        for n in names:
            if not (n.endswith(".vh") or is_foreign(n)):  # .vh and the importers' formats (.bvh, ...)
                continue
            path = here / n
            if not n.endswith(".vh") and not walked(n) and not (include is not None and include(path)):
                continue
            if gitignore and ignored(path.resolve(), False, ignores):
                continue
            if skip is not None and skip(path, False):
                continue
            found.append(path)
    return sorted(found, key=lambda p: p.relative_to(folder).parts)


def collect_files(paths: list[str], skip: Skip | None = None, gitignore=True, include=None) -> tuple[list[str], list[Diagnostic]]:
    """(the .vh files named by ``paths``, VH901 for each path that does not exist).
    ``gitignore``: whether to respect .gitignore, or a function of the folder walked
    that says so (its configuration's ``respect-gitignore``).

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
        error = unreadable(path)
        if isinstance(error, IsADirectoryError):
            respect = gitignore(path) if callable(gitignore) else gitignore
            for file in walk(path, skip, respect, include):
                add(file, str(file))
        elif error is None:
            add(path, raw)
        else:
            problems.append(cannot_read(raw, error))
    return files, problems
