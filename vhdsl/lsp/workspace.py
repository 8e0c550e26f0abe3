"""References and rename across the workspace: the open documents (their text as the
editor has it) and the ``.vh`` files of the workspace folders (as on disk, found by
the same walker as `vhc lint FOLDER`), plus the modules the open documents use.

Runs in the server's side thread. Files on disk are parsed once and kept until their
modification time or size changes (:class:`ParsedFiles`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from lsprotocol import types

from vhdsl.lsp.positions import offset
from vhdsl.lsp.references import Occurrence, key_at, occurrences
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.lexer import WORD_TERMINALS

DOF_AXES = dict(WORD_TERMINALS)["DOF_AXIS"]


class RenameError(Exception):
    """A rename vhc refuses, with the reason for the user."""


@dataclass
class Entry:
    """One file: its ``uri``, ``source``, ``module`` (None if it does not parse) and
    whether a rename may edit it (``editable``: open or in a workspace folder)."""

    uri: str
    source: SourceFile
    module: ast.Module | None
    editable: bool


class ParsedFiles:
    """Parsed workspace files by path, kept while (mtime, size) stay the same."""

    def __init__(self):
        self.cache: dict[str, tuple[tuple[int, int], SourceFile, ast.Module | None]] = {}

    def get(self, path: Path) -> tuple[SourceFile, ast.Module | None] | None:
        from vhdsl.syntax.parser import parse_source

        try:
            stat = path.stat()
            stamp = (stat.st_mtime_ns, stat.st_size)
            key = str(path)
            hit = self.cache.get(key)
            if hit is not None and hit[0] == stamp:
                return hit[1], hit[2]
            source = SourceFile.read(path)
        except (OSError, UnicodeDecodeError):
            return None
        module, _ = parse_source(source)
        self.cache[key] = (stamp, source, module)
        return source, module


def _folders(ls) -> list[Path]:
    from vhdsl.lsp.server import uri_to_path

    uris = [folder.uri for folder in getattr(ls.workspace, "folders", {}).values()]
    root = getattr(ls.workspace, "root_uri", None)
    if not uris and root:
        uris = [root]
    return [Path(uri_to_path(u)) for u in uris if u.startswith("file:")]


def entries(ls, uri: str) -> list[Entry]:
    """Every file of the workspace, the document ``uri`` first."""
    from vhdsl.discovery import walk
    from vhdsl.lsp.server import path_to_uri, uri_to_path
    from vhdsl.syntax.parser import parse_source

    if ls.modules is None:
        ls.modules = ParsedFiles()
    out: dict[str, Entry] = {}
    open_uris = [uri] + [u for u in list(ls.documents) if u != uri]
    used: list[Entry] = []
    for each in open_uris:
        try:
            text = ls.text_of(each)
        except Exception:  # noqa: BLE001 - closed meanwhile
            continue
        document = ls.documents.get(each)
        good = document.good if document is not None else None
        if good is not None and good.source.text == text:
            source, module = good.source, good.module
        else:
            source = SourceFile(uri_to_path(each), text)
            module, _ = parse_source(source)
        out[each] = Entry(each, source, module, True)
        if good is not None:
            for display, other in good.modules.items():
                if display != good.path:
                    used.append(Entry(path_to_uri(good.file_of(display)), good.sources[display], other, False))
    folders = _folders(ls)
    for folder in folders:
        if not folder.is_dir():
            continue
        for path in walk(folder):
            if path.suffix != ".vh":
                continue
            file_uri = path_to_uri(path)
            if file_uri in out:
                continue
            parsed = ls.modules.get(path)
            if parsed is not None:
                out[file_uri] = Entry(file_uri, parsed[0], parsed[1], True)
    for entry in used:  # modules outside the workspace (the stdlib): read, never edited
        out.setdefault(entry.uri, entry)
    return list(out.values())


def _range(source: SourceFile, span, encoding: str) -> types.Range:
    from vhdsl.lsp.server import range_of

    return range_of(source, span, encoding)


def find(ls, uri: str, where: types.Position, include_declaration: bool):
    """((the occurrence at the cursor, its range), [(uri, range) of every occurrence
    with its meaning]) or None when the cursor is on no joint, DOF, skeleton or
    parameter."""
    found = _find(ls, uri, where)
    if found is None:
        return None
    target, target_range, matches = found
    locations = [(e.uri, _range(e.source, o.span, ls.encoding)) for e, o in matches if include_declaration or not o.declaration]
    return (target, target_range), locations


def _find(ls, uri: str, where: types.Position):
    files = entries(ls, uri)
    here = files[0]
    at = offset(here.source, where.line, where.character, ls.encoding)
    target = key_at(here.module, at)
    if target is None:
        return None
    matches = [(e, o) for e in files for o in occurrences(e.module) if o.key == target.key]
    # The same file may come both as an open document and as a used module: keep one.
    seen, unique = set(), []
    for e, o in matches:
        if (e.uri, o.span.start) not in seen:
            seen.add((e.uri, o.span.start))
            unique.append((e, o))
    return target, _range(here.source, target.span, ls.encoding), unique


def rename(ls, uri: str, where: types.Position, new_name: str) -> types.WorkspaceEdit | None:
    """The edits that rename the name at the cursor everywhere it means the same.

    Refused (:class:`RenameError`) for a name that is not an identifier (or not a DOF
    axis, for a DOF), one already taken in its scope, a declaration outside the
    workspace (the stdlib), and a joint that a ``mirror`` copies or that is a mirror
    copy (its name is derived)."""
    found = _find(ls, uri, where)
    if found is None:
        return None
    target, _, matches = found
    import re

    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", new_name):
        raise RenameError(f"`{new_name}` is not a name")
    if target.kind == "dof" and new_name not in DOF_AXES:
        raise RenameError(f"a DOF is named by its axis: one of {', '.join(sorted(DOF_AXES))}")
    declarations = [(e, o) for e, o in matches if o.declaration]
    if not declarations:
        raise RenameError(f"`{target.name}` is not declared in a file of the workspace (a mirrored joint takes its name from the joint it mirrors)")
    if any(not e.editable for e, _ in declarations):
        raise RenameError(f"`{target.name}` is declared outside the workspace (in {declarations[0][0].source.path})")
    taken = {o.name for e, _ in declarations for o in occurrences(e.module) if o.declaration and o.kind == target.kind and o.skeleton == target.skeleton and o.joint == target.joint}
    if new_name in taken and new_name != target.name:
        raise RenameError(f"`{new_name}` is already declared there")
    if target.kind == "joint":
        for document in list(ls.documents.values()):
            analysis = document.good
            skeleton = analysis.skeletons.get(target.skeleton) if analysis is not None else None
            if skeleton is None:
                continue
            if any(j.mirror_of == target.name or (j.name == target.name and j.mirror_of) for j in skeleton.joints):
                raise RenameError(f"`{target.name}` is part of a `mirror`: the mirrored joints' names follow from it")
    changes: dict[str, list[types.TextEdit]] = {}
    for e, o in matches:
        if not e.editable:
            continue
        changes.setdefault(e.uri, []).append(types.TextEdit(range=_range(e.source, o.span, ls.encoding), new_text=new_name))
    return types.WorkspaceEdit(changes=changes)
