"""Semantic analysis: imports, name resolution, units and structural checks.

Entry points: :func:`analyze_file` and :func:`analyze_text` return
``(Program | None, diagnostics, sources)``; the Program holds checked skeletons and
motions in SI units (:mod:`.model`).

They are loaded on first use (PEP 562), so that importing a light submodule
(:mod:`.results`, the check results cache) does not import the whole stage, and with
it numpy and pydantic.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from vhdsl.semantic.loader import analyze_file, analyze_text

__all__ = ["analyze_file", "analyze_text"]


def __getattr__(name: str):
    if name in __all__:
        from vhdsl.semantic import loader

        return getattr(loader, name)
    raise AttributeError(f"module 'vhdsl.semantic' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
