"""A parse cache: the AST of a file parsed before, unpickled instead of parsed again.

`vhc check walk.vh` parses ``walk.vh`` and the stdlib's ``humanoid.vh`` every time,
and building the parser (importing lark, loading its table) costs more than the
parse. With the cache, a file parsed before with the same bytes is one ``pickle``
load (about a millisecond for the humanoid), and a run whose files are all in the
cache never imports lark.

**Key.** SHA-256 over: this cache's format number, vhdsl's version, the parser's
fingerprint (size and modification time of every file the AST depends on: the
grammar, ``vhdsl/syntax/*.py``, ``vhdsl/source.py``), the path as displayed (spans
carry it) and the file's bytes. So a changed file, a changed grammar or parser, and
another vhdsl are each a miss; nothing is ever invalidated by hand. The parse is a
pure function of (path, text), so a hit is exactly what a fresh parse would give
(``tests/syntax/test_parse_cache.py`` checks that it is equal, spans included).

**What is cached.** Only successful parses of files read from disk (the loader's
`use`d modules and the file being checked) of at most :data:`MAX_BYTES`; text given in memory (the language
server's open buffer, standard input) is never written, so an editor does not fill
the cache with every keystroke. A syntax error is not cached: it is parsed again
and worded by the parser.

**Where.** ``$VHC_CACHE_DIR``, else ``$XDG_CACHE_HOME/vhdsl/parse``, else
``~/.cache/vhdsl/parse`` (``%LOCALAPPDATA%`` on Windows). ``VHC_NO_CACHE=1`` turns
it off (and the check results kept beside it, :mod:`vhdsl.semantic.results`;
``VHC_NO_CACHE=check`` turns off only those). At most :data:`MAX_ENTRIES` files are
kept: a write that finds more removes the least recently used (a hit touches its file).

**Safe fallback.** Any error while reading (a missing, truncated or foreign file,
a pickle from other classes) is a miss; any error while writing (a read-only home,
a full disk) is ignored. The write goes to a temporary file renamed into place, so
two processes never see half a file. Like Python's own ``__pycache__``, the cache
trusts the files in its folder: it is the user's own.
"""

from __future__ import annotations

import copyreg
import hashlib
import os
import pickle
import sys
from pathlib import Path

#: Bumped when what a cache file holds changes shape.
FORMAT = 1

#: The most files kept; a write that finds more removes the oldest quarter.
MAX_ENTRIES = 2000

#: Files bigger than this (bytes) are parsed, never cached. Reading a pickled AST back
#: costs pydantic's ``__setstate__`` per node: about 0.5 MB/s, against about 2 MB/s for
#: the parse, so the cache pays only for what a small file's check spends on importing
#: lark and loading its tables (~0.1 s), and a big file's entry would be slower to read
#: than the parse and slow to write (a 5 MB skeleton file: 7.5 s to write, 360 MB more
#: memory, 10 s to read back, against a 2.2 s parse).
MAX_BYTES = 64_000

_fingerprint: bytes | None = None


def cache_dir() -> Path | None:
    """The folder of the cache, or None when it is turned off (``VHC_NO_CACHE``; the
    value ``check`` turns off only the check results cache, :mod:`vhdsl.semantic.results`)."""
    if os.environ.get("VHC_NO_CACHE", "") not in ("", "0", "check"):
        return None
    explicit = os.environ.get("VHC_CACHE_DIR")
    if explicit:
        return Path(explicit)
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        base = Path(os.environ["LOCALAPPDATA"])
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "vhdsl" / "parse"


def parser_fingerprint() -> bytes:
    """What the parser's output depends on, cheaply: the version and each source
    file's size and modification time (a stat each, no reading)."""
    global _fingerprint
    if _fingerprint is None:
        from vhdsl._version import __version__
        from vhdsl.syntax.grammar import grammar_path

        package = Path(__file__).resolve().parent
        files = sorted(package.glob("*.py")) + [package.parent / "source.py", grammar_path()]
        parts = [f"{FORMAT}:{__version__}:{sys.version_info[:2]}"]
        for f in files:
            st = f.stat()
            parts.append(f"{f.name}:{st.st_size}:{st.st_mtime_ns}")
        _fingerprint = "\n".join(parts).encode()
    return _fingerprint


def key(path: str, data: bytes) -> str:
    """The cache key of the file displayed as ``path`` with bytes ``data``."""
    h = hashlib.sha256(parser_fingerprint())
    h.update(b"\0" + path.encode("utf-8", "surrogateescape") + b"\0")
    h.update(data)
    return h.hexdigest()


def parse(source):
    """:func:`vhdsl.syntax.parser.parse_source` of ``source`` (a SourceFile read from
    disk), from the cache when it holds it; a fresh successful parse is stored."""
    try:
        folder = cache_dir()  # Path.home() raises when there is no home to find
    except Exception:
        folder = None
    if folder is None or len(source.data) > MAX_BYTES:
        return _parse(source)
    try:
        k = key(source.path, source.data)
        entry = folder / (k + ".pickle")
    except Exception:
        return _parse(source)
    module = _read(entry, k)
    if module is not None:
        return module, []
    module, diagnostics = _parse(source)
    if module is not None:
        _write(folder, entry, k, module)
    return module, diagnostics


def _parse(source):
    from vhdsl.syntax.parser import parse_source

    return parse_source(source)


def _read(entry: Path, k: str):
    try:
        with open(entry, "rb") as f:
            stored_key, module = pickle.load(f)
        if stored_key != k or type(module).__name__ != "Module":
            return None
        os.utime(entry)  # least recently used goes first when pruning
        return module
    except Exception:
        return None


def _write(folder: Path, entry: Path, k: str, module) -> None:
    temporary = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        temporary = folder / f".{k}.{os.getpid()}.tmp"
        with open(temporary, "wb") as f:
            _Pickler(f, protocol=pickle.HIGHEST_PROTOCOL).dump((k, module))
        os.replace(temporary, entry)
        prune(folder)
    except Exception:
        if temporary is not None:
            try:
                temporary.unlink(missing_ok=True)
            except OSError:
                pass


class _Pickler(pickle.Pickler):
    """Stores the parser's span-carrying list (``_Seq``, left in a node's list
    fields) as the plain list it is to every later stage, so that reading the cache
    never imports the parser, and with it lark. A dispatch table, not
    ``reducer_override``: that would be a Python call for every object pickled."""

    def __init__(self, file, protocol):
        from vhdsl.syntax.parser import _Seq  # imported already: this file was just parsed

        super().__init__(file, protocol=protocol)
        self.dispatch_table = dict(copyreg.dispatch_table)
        self.dispatch_table[_Seq] = _as_list


def _as_list(seq):
    return list, (list(seq),)


def prune(folder: Path, suffix: str = ".pickle", most: int | None = None) -> None:
    """Keep at most ``most`` files ending in ``suffix`` in ``folder``: when there are
    more, remove the oldest quarter (by modification time), so that a busy cache prunes
    once per ``most // 4`` writes, not at every write. Never raises: another process may
    be pruning the same folder. ``most`` defaults to :data:`MAX_ENTRIES` as it is at
    the call."""
    most = MAX_ENTRIES if most is None else most
    entries = [e for e in os.scandir(folder) if e.name.endswith(suffix)]
    if len(entries) <= most:
        return
    entries.sort(key=lambda e: e.stat().st_mtime_ns)
    for e in entries[: len(entries) - most * 3 // 4]:
        try:
            os.unlink(e.path)
        except OSError:
            pass
