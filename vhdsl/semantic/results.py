"""The check results cache: ``vhc check`` of a file checked before, with nothing it
depends on changed, prints the stored diagnostics instead of checking again.

Checking ``walk.vh`` needs the semantic stage, and with it numpy and pydantic (the
AST's classes): importing those is most of a check's 0.35 s, far more than the check
itself. A repeated check (the editor's save hook, a pre-commit run, CI) of files that
have not changed gives the same diagnostics, so, as ruff and mypy do, the answer is
kept and handed back; a hit imports neither numpy nor pydantic nor the stage.

**Key.** SHA-256 over: this cache's format number, vhdsl's version and Python's, the
code's fingerprint (size and modification time of every file of the stages a check
runs: ``source.py``, ``diagnostics/``, ``syntax/``, ``semantic/``, ``importers/``,
``hanim/``, ``ir/``, ``anthropometry/`` and the grammar, and of the ``__init__.py`` of
numpy, pydantic and lark), the working folder (shown
paths are relative to it), ``$VHPATH``, the path as given, the parameters and the
import options. One entry per key: the latest check.

**What the entry holds, and when it is a hit.** Every question the loader asked the
file system while checking, with its answer (:class:`Probes`): the SHA-256 of every
file it read (the file itself, each module it used, the stdlib's included), whether
each candidate of a `use` is a file, whether each project marker exists, what each
path resolved to. A lookup asks the same questions again; the entry is a hit only
when every answer is the same — so an edited module, a new file that shadows a
stdlib module in ``$VHPATH``, a moved project marker or a changed symlink are each a
miss. Then the diagnostics, and the sources they point into (for printing them).

**What is stored.** Only checks without errors (warnings are kept): an error's
wording may depend on more than the files read (a "did you mean" lists the folders),
and a file with errors is about to be edited anyway. Standard input is never stored.

**Where, and turning it off.** Beside the parse cache (:func:`vhdsl.syntax.cache.cache_dir`),
as ``check-<key>.result``; at most :data:`MAX_ENTRIES` are kept, least recently used
removed first. ``VHC_NO_CACHE=1`` turns both caches off, ``VHC_NO_CACHE=check`` only
this one. A read error is a miss and a write error is ignored, as for the parse cache.

This module imports only the standard library, so that a hit stays light.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
from importlib.machinery import PathFinder
from pathlib import Path

#: Bumped when what an entry holds changes shape.
FORMAT = 1

#: The most entries kept; a write that finds more removes the oldest quarter.
MAX_ENTRIES = 2000

#: The parts of vhdsl whose code a check runs (the fingerprint's files).
PARTS = ("source.py", "bulk.py", "_version.py", "diagnostics", "syntax", "semantic", "importers", "hanim", "ir", "anthropometry")

#: The libraries a check's answer may depend on (numbers in messages): an upgrade
#: changes their ``__init__.py``, found without importing them.
LIBRARIES = ("numpy", "pydantic", "pydantic_core", "lark")

SUFFIX = ".result"

_fingerprint: bytes | None = None


def folder() -> Path | None:
    """The cache's folder (the parse cache's), or None when turned off."""
    if os.environ.get("VHC_NO_CACHE", "") not in ("", "0"):
        return None
    from vhdsl.syntax.cache import cache_dir

    try:
        return cache_dir()  # Path.home() raises when there is no home to find
    except Exception:
        return None


def code_fingerprint() -> bytes:
    """What a check's answer depends on in vhdsl itself: the version and each file's
    size and modification time (a stat each, no reading)."""
    global _fingerprint
    if _fingerprint is None:
        from vhdsl._version import __version__
        from vhdsl.syntax.grammar import grammar_path

        package = Path(__file__).resolve().parent.parent
        parts = [f"{FORMAT}:{__version__}:{sys.version}"]
        files = [grammar_path()]
        for name in PARTS:
            files.extend(_files(package / name))
        for name in LIBRARIES:
            spec = PathFinder.find_spec(name)
            if spec is not None and spec.origin:
                files.append(Path(spec.origin))
        for f in files:
            st = f.stat()
            parts.append(f"{f}:{st.st_size}:{st.st_mtime_ns}")
        _fingerprint = "\n".join(parts).encode("utf-8", "surrogateescape")
    return _fingerprint


def _files(path: Path) -> list[Path]:
    """``path`` itself when it is a file, else the files below it (sorted, without
    ``__pycache__``)."""
    if path.is_file():
        return [path]
    out = []
    for entry in sorted(os.scandir(path), key=lambda e: e.name):
        if entry.is_dir():
            if entry.name != "__pycache__" and not entry.name.startswith("."):
                out.extend(_files(Path(entry.path)))
        elif not entry.name.endswith((".pyc", ".tmp")):
            out.append(Path(entry.path))
    return out


def key(path: str, params, options) -> str:
    """The key of checking ``path`` with ``params`` and import ``options``."""
    h = hashlib.sha256(code_fingerprint())
    items = sorted((params or {}).items())
    for part in (os.getcwd(), os.environ.get("VHPATH", ""), path, repr(items), repr(options)):
        h.update(b"\0" + part.encode("utf-8", "surrogateescape"))
    return h.hexdigest()


class Probes:
    """The loader's questions to the file system while checking, with its answers,
    in order: ``seen`` is a list of ``(kind, path, answer)``. Kinds: ``read`` (the
    SHA-256 of the file's bytes, None when unreadable), ``is_file``, ``exists``,
    ``resolve`` (the resolved path as text)."""

    def __init__(self) -> None:
        self.seen: list[tuple[str, str, object]] = []

    def read(self, path, data: bytes | None) -> None:
        self.seen.append(("read", os.fspath(path), None if data is None else hashlib.sha256(data).digest()))

    def is_file(self, path, answer: bool) -> None:
        self.seen.append(("is_file", os.fspath(path), answer))

    def exists(self, path, answer: bool) -> None:
        self.seen.append(("exists", os.fspath(path), answer))

    def resolve(self, path, answer) -> None:
        self.seen.append(("resolve", os.fspath(path), os.fspath(answer)))


def _answer(kind: str, path: str):
    """The file system's answer now to the question ``kind`` about ``path``."""
    p = Path(path)
    try:
        if kind == "read":
            return hashlib.sha256(p.read_bytes()).digest()
        if kind == "is_file":
            return p.is_file()
        if kind == "exists":
            return p.exists()
        if kind == "resolve":
            return os.fspath(p.resolve())
    except (OSError, ValueError):
        return None if kind in ("read", "resolve") else False
    raise ValueError(f"unknown probe {kind!r}")


def lookup(path: str, params, options):
    """(diagnostics, sources) of checking ``path`` before, when nothing it depended
    on has changed; else None."""
    where = folder()
    if where is None:
        return None
    try:
        k = key(path, params, options)
        entry = where / f"check-{k}{SUFFIX}"
        with open(entry, "rb") as f:
            stored_key, seen, diagnostics, sources = pickle.load(f)
        if stored_key != k or any(_answer(kind, p) != answer for kind, p, answer in seen):
            return None
        os.utime(entry)  # least recently used goes first when pruning
        return diagnostics, sources
    except Exception:  # a missing, truncated or foreign entry is a miss
        return None


def store(path: str, params, options, probes: Probes, diagnostics, sources) -> None:
    """Keep a check's answer, when it has no errors (see the module's docstring)."""
    if any(d.is_error for d in diagnostics):
        return
    where = folder()
    if where is None:
        return
    temporary = None
    try:
        k = key(path, params, options)
        shown = {f for d in diagnostics for f in _paths(d)}
        # Fresh copies: a SourceFile may carry the lexer's trivia, which a hit must not need.
        kept = {name: type(source)(source.path, source.text, source.data) for name, source in sources.items() if name in shown}
        where.mkdir(parents=True, exist_ok=True)
        temporary = where / f".check-{k}.{os.getpid()}.tmp"
        with open(temporary, "wb") as f:
            pickle.dump((k, probes.seen, list(diagnostics), kept), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(temporary, where / f"check-{k}{SUFFIX}")
        from vhdsl.syntax.cache import prune

        prune(where, SUFFIX, MAX_ENTRIES)
    except Exception:  # a read-only home, a full disk: no entry, same answer
        if temporary is not None:
            try:
                temporary.unlink(missing_ok=True)
            except OSError:
                pass


def _paths(d):
    if d.span is not None:
        yield d.span.path
    for label in d.labels:
        if label.span is not None:
            yield label.span.path


