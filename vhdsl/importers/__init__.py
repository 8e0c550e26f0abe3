"""Front ends for foreign files: each reads one format and yields the AST of a .vh
module, with its diagnostics at the foreign file's own spans.

The registry maps a file suffix (lower case, the longest that matches wins, so
``.wrl.gz`` beats ``.gz``) to the module that reads it. An importer module has

* ``SUFFIXES``: the suffixes it reads (documentation; the table below is the truth);
* ``read(source, options) -> (ast.Module | None, list[Diagnostic])``: ``source`` is a
  :class:`~vhdsl.source.SourceFile` of the foreign file; every span of the AST and of
  the diagnostics points into it, so `vhc check walk.bvh` underlines the .bvh;
* ``to_text(source, options) -> (str | None, list[Diagnostic])``: the same module as
  canonical .vh text (what ``vhc fmt`` would print), for ``vhc import``.

:func:`import_file` and :func:`import_source` are the entry points; the semantic
loader calls them for any path whose suffix is in :data:`IMPORTERS`, so every command
reads a foreign file directly.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.source import SourceFile, Span

#: suffix -> module that reads it. issue10b adds the H-Anim suffixes here.
IMPORTERS: dict[str, str] = {
    ".bvh": "vhdsl.importers.bvh",
}


#: The length units a unitless foreign file (BVH) may be read in (``--unit``).
LENGTH_UNITS = ("cm", "mm", "m", "in")


@dataclass(frozen=True)
class ImportOptions:
    """Choices the foreign file cannot make itself.

    ``unit``: the length unit of a unitless format (BVH): "cm" (default), "mm", "m" or
    "in". ``lenient``: accept a header that disagrees with the data it describes (a
    BVH frame count) with a warning instead of an error.
    """

    unit: str = "cm"
    lenient: bool = False

    def __post_init__(self):
        if self.unit not in LENGTH_UNITS:
            raise ValueError(f"unit must be one of {', '.join(LENGTH_UNITS)}, not {self.unit!r}")


def importer_for(path: str | Path):
    """The importer module for ``path`` by its suffix, or None for a .vh (or unknown) file."""
    name = Path(path).name.lower()
    matches = [suffix for suffix in IMPORTERS if name.endswith(suffix)]
    if not matches:
        return None
    return importlib.import_module(IMPORTERS[max(matches, key=len)])


def is_foreign(path: str | Path) -> bool:
    """Whether ``path`` is read by an importer rather than the .vh parser."""
    name = Path(path).name.lower()
    return any(name.endswith(suffix) for suffix in IMPORTERS)


def read_source(path: str | Path, display: str | None = None) -> tuple[SourceFile | None, Diagnostic | None]:
    """The foreign file as a SourceFile, or the VH901 / VH005 that says why not."""
    display = display or str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        return None, diagnostic("VH901", f"cannot read `{display}`: {error.strerror or error}", None)
    try:
        return SourceFile(display, data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile(display, data.decode("utf-8", errors="replace"), data)
        return source, diagnostic(
            "VH005", "this file is not valid UTF-8", Span(display, error.start, error.end), label="invalid byte", help="save the file as UTF-8 (or ASCII)"
        )


def import_source(source: SourceFile, options: ImportOptions | None = None):
    """``(ast.Module | None, diagnostics, {path: source})`` for an already read file."""
    module = importer_for(source.path)
    if module is None:
        raise ValueError(f"no importer reads `{source.path}`")
    tree, diagnostics = module.read(source, options or ImportOptions())
    return tree, diagnostics, {source.path: source}


def import_file(path: str | Path, options: ImportOptions | None = None, display: str | None = None):
    """Read and import ``path``: ``(ast.Module | None, diagnostics, sources)``."""
    source, problem = read_source(path, display)
    if problem is not None:
        return None, [problem], ({source.path: source} if source is not None else {})
    return import_source(source, options)


def import_text(path: str | Path, options: ImportOptions | None = None):
    """``(canonical .vh text | None, diagnostics, sources)`` for ``vhc import``."""
    source, problem = read_source(path)
    if problem is not None:
        return None, [problem], ({source.path: source} if source is not None else {})
    module = importer_for(source.path)
    text, diagnostics = module.to_text(source, options or ImportOptions())
    return text, diagnostics, {source.path: source}


__all__ = ["IMPORTERS", "LENGTH_UNITS", "ImportOptions", "import_file", "import_source", "import_text", "importer_for", "is_foreign", "read_source"]
