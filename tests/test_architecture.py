"""The pipeline's dependency rule, checked on every import in vhdsl/ (function-level
imports included): no stage imports one that comes after it, and back ends never see
the AST. docs/architecture.md states the same table.
"""

from __future__ import annotations

import ast
from pathlib import Path

from tests.conftest import ROOT

PACKAGE = ROOT / "vhdsl"

# What each part of vhdsl may import from vhdsl (its own part is always allowed).
ALLOWED = {
    "source": set(),
    "files": set(),
    "progress": set(),
    "bulk": set(),
    "discovery": {"source", "diagnostics", "importers"},
    "_version": set(),
    "anthropometry": set(),
    "hanim": set(),
    "editors": set(),
    "diagnostics": {"source"},
    "syntax": {"source", "diagnostics"},
    "semantic": {"source", "diagnostics", "syntax", "importers", "bulk"},
    "ir": {"source", "diagnostics", "semantic.model", "semantic.units"},
    "backends": {"source", "diagnostics", "ir", "files", "hanim", "bulk"},
    "importers": {"source", "diagnostics", "syntax", "hanim"},
    "rules": {"source", "diagnostics", "syntax", "importers", "semantic", "ir", "anthropometry", "discovery", "bulk"},
    "format": {"source", "diagnostics", "syntax", "files", "bulk"},
    "pictures": {"source", "diagnostics", "ir", "files", "backends.scene"},
    "viewer": {"source", "diagnostics", "ir", "files", "backends", "pictures"},
    "lsp": {"source", "diagnostics", "syntax", "importers", "semantic", "ir", "rules", "format", "anthropometry", "discovery"},
}
TOP = {"cli", "commands", "__init__", "__main__"}  # the top layer may import anything


def _part(path: Path) -> str:
    relative = path.relative_to(PACKAGE)
    return relative.parts[0].removesuffix(".py") if len(relative.parts) > 1 else relative.stem


def _imports(path: Path):
    """(line, names): an import is allowed when any one of ``names`` is — `from
    vhdsl.semantic import model` imports the module `semantic.model`, not all of
    `semantic`."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, [alias.name]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                yield node.lineno, [node.module, f"{node.module}.{alias.name}"]


def _allowed(target: str, allowed: set[str]) -> bool:
    return any(target == a or target.startswith(a + ".") for a in allowed)


def test_no_stage_imports_a_later_one():
    problems = []
    for path in sorted(PACKAGE.rglob("*.py")):
        part = _part(path)
        if part in TOP:
            continue
        assert part in ALLOWED, f"{path}: add its part `{part}` to the dependency table"
        for line, names in _imports(path):
            targets = [n.removeprefix("vhdsl.") for n in names if n.startswith("vhdsl.")]
            if not targets or names[0] == "vhdsl._version":
                continue
            if any(t.split(".")[0] == part or _allowed(t, ALLOWED[part]) for t in targets):
                continue
            problems.append(f"{path.relative_to(ROOT)}:{line}: {part} imports {names[-1]}")
    assert problems == []


def test_version_needs_nothing():
    """`vhc --version` reads vhdsl/_version.py and cli.py; neither imports a stage at the top."""
    for name in ("cli.py", "_version.py", "__init__.py", "__main__.py"):
        tree = ast.parse((PACKAGE / name).read_text(encoding="utf-8"))
        top_level = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
        modules = {getattr(n, "module", None) or n.names[0].name for n in top_level}
        assert not {m for m in modules if m and m.split(".")[0] in ("numpy", "pydantic", "lark", "jinja2")}, name
