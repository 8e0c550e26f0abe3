"""Front ends for foreign files: each reads one format and yields the AST of a .vh
module, with its diagnostics at the foreign file's own spans.

The registry maps a file suffix (lower case, the longest that matches wins, so
``.wrl.gz`` beats ``.gz``) to the module that reads it. An importer module has

* ``SUFFIXES``: the suffixes it reads (documentation; the table below is the truth);
* ``read(source, options) -> (ast.Module | None, list[Diagnostic])``: ``source`` is a
  :class:`~vhdsl.source.SourceFile` of the foreign file; every span of the AST and of
  the diagnostics points into it, so `vhc check walk.bvh` underlines the .bvh;
* ``to_text(source, options) -> (str | None, list[Diagnostic])``: the same module as
  .vh text, for ``vhc import``: canonical (what ``vhc fmt`` would print), unless the
  module sets ``CANONICAL = False``, when `vhc import` runs the formatter on it.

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

#: suffix -> module that reads it.
IMPORTERS: dict[str, str] = {
    ".bvh": "vhdsl.importers.bvh",
    # H-Anim figures: X3D XML, X3D classic, VRML97 (H-Anim 1.1 PROTOs); z / .gz gzipped
    **{suffix: "vhdsl.importers.hanim" for suffix in (".x3d", ".x3dz", ".x3d.gz", ".x3dv", ".x3dvz", ".x3dv.gz", ".wrl", ".wrz", ".wrl.gz")},
}

#: the foreign suffixes a folder walk (`vhc lint DIR`, `vhc check DIR`) picks up by
#: itself: motion capture is source data. H-Anim files are usually what vhc compiled
#: (a build folder of .x3d beside the .vh), so they are linted when named, or when a
#: configuration's ``extend-include`` globs name them (docs/cli.md#vhc-lint).
WALKED: tuple[str, ...] = (".bvh",)

#: the largest file a gzipped one may expand to (a hostile "zip bomb" stops here)
MAX_EXPANDED = 1 << 30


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


def walked(path: str | Path) -> bool:
    """Whether a folder walk picks up ``path`` by itself (see :data:`WALKED`)."""
    return Path(path).name.lower().endswith(WALKED)


def read_source(path: str | Path, display: str | None = None) -> tuple[SourceFile | None, Diagnostic | None]:
    """The foreign file as a SourceFile, or the VH901 / VH005 / VH638 that says why not.
    A gzipped file (by its first bytes, whatever its suffix: a .wrl often is one) is
    expanded: its spans and line:column are those of the expanded text."""
    display = display or str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        return None, diagnostic("VH901", f"cannot read `{display}`: {error.strerror or error}", None)
    return decode(data, display)


def decode(data: bytes, display: str) -> tuple[SourceFile | None, Diagnostic | None]:
    """:func:`read_source` for bytes already read."""
    if data[:2] == b"\x1f\x8b":
        data, problem = _gunzip(data, display)
        if problem is not None:
            return None, problem
    try:
        return SourceFile(display, data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile(display, data.decode("utf-8", errors="replace"), data)
        return source, diagnostic(
            "VH005", "this file is not valid UTF-8", Span(display, error.start, error.end), label="invalid byte", help="save the file as UTF-8 (or ASCII)"
        )


def _gunzip(data: bytes, display: str) -> tuple[bytes, Diagnostic | None]:
    import zlib

    inflate = zlib.decompressobj(16 + zlib.MAX_WBITS)
    out, size = [], 0
    try:
        rest = data
        while rest:
            chunk = inflate.decompress(rest, 1 << 20)
            size += len(chunk)
            out.append(chunk)
            if size > MAX_EXPANDED:
                return b"", diagnostic("VH638", f"`{display}` is gzipped and expands to more than {MAX_EXPANDED >> 20} MiB", None, help="vhc reads figures, not archives this size; expand it yourself if it is really one")
            rest = inflate.unconsumed_tail
            if inflate.eof:
                break
        if not inflate.eof:
            raise zlib.error("the compressed data ends early")
    except zlib.error as error:
        return b"", diagnostic("VH638", f"`{display}` is gzipped but does not expand: {error}", None, help="the file is cut short or damaged; copy it again")
    return b"".join(out), None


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


def canonical(path: str | Path) -> bool:
    """Whether the importer of ``path`` writes `vhc fmt`'s layout itself (its module's
    ``CANONICAL``, default True); `vhc import` formats the text of one that does not."""
    return getattr(importer_for(path), "CANONICAL", True)


__all__ = ["IMPORTERS", "LENGTH_UNITS", "ImportOptions", "import_file", "import_source", "import_text", "importer_for", "is_foreign", "canonical", "read_source", "walked"]
