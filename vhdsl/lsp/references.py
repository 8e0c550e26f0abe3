"""Every occurrence of a name in a module, for references and rename.

:func:`occurrences` walks one module's AST once and yields a :class:`Occurrence` for
every place a skeleton, joint, DOF or skeleton parameter is named — declared or used.
Two occurrences mean the same thing when their :attr:`Occurrence.key` is equal: the
kind, the skeleton, the joint (for a DOF) and the name. Skeletons are matched by name,
as `use` makes them visible; the workspace layer (:mod:`.server`) runs this over the
open documents and the files of the workspace folders.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from vhdsl.source import Span
from vhdsl.syntax import ast


@dataclass(frozen=True)
class Occurrence:
    """``kind`` "skeleton", "joint", "dof" or "param"; ``skeleton`` its skeleton;
    ``joint`` the joint of a DOF ("" otherwise); ``name`` as written at ``span``;
    ``declaration`` True where it is declared."""

    kind: str
    skeleton: str
    joint: str
    name: str
    span: Span
    declaration: bool = False

    @property
    def key(self) -> tuple[str, str, str, str]:
        return self.kind, self.skeleton, self.joint, self.name


def _axis(span: Span, at_end: bool) -> Span:
    return Span(span.path, span.end - 2, span.end) if at_end else Span(span.path, span.start, span.start + 2)


def _walk(node) -> Iterator[ast.Node]:
    """Every node under ``node`` (iteratively: deep expressions stay off the stack)."""
    stack = [node]
    while stack:
        current = stack.pop()
        yield current
        for value in ast.node_dict(current).values():
            if isinstance(value, ast.Node):
                stack.append(value)
            elif isinstance(value, list):
                stack.extend(v for v in value if isinstance(v, ast.Node))


def occurrences(module: ast.Module | None) -> Iterator[Occurrence]:
    """Every named skeleton, joint, DOF and parameter of ``module``, in no set order."""
    if module is None:
        return
    yield from _items(module.items)


def _items(items) -> Iterator[Occurrence]:
    for item in items:
        if isinstance(item, ast.SkeletonDecl):
            yield from _skeleton(item)
        elif isinstance(item, ast.MotionDecl):
            skeleton = item.skeleton.value
            yield Occurrence("skeleton", skeleton, "", skeleton, item.skeleton.span)
            for node in _walk(item):
                if isinstance(node, ast.DofRef):
                    joint = node.joint.value
                    yield Occurrence("joint", skeleton, "", joint, node.joint.span)
                    yield Occurrence("dof", skeleton, joint, node.dof, _axis(node.span, True))


def _skeleton(decl: ast.SkeletonDecl) -> Iterator[Occurrence]:
    skeleton = decl.name.value
    yield Occurrence("skeleton", skeleton, "", skeleton, decl.name.span, True)
    params = {p.name.value for p in decl.params}
    for param in decl.params:
        yield Occurrence("param", skeleton, "", param.name.value, param.name.span, True)
    for node in _walk(decl):
        if isinstance(node, ast.NameRef) and node.name in params:
            yield Occurrence("param", skeleton, "", node.name, node.span)
        elif isinstance(node, ast.MirrorDecl):
            yield Occurrence("joint", skeleton, "", node.joint.value, node.joint.span)
        elif isinstance(node, ast.JointDecl):
            joint = node.name.value
            yield Occurrence("joint", skeleton, "", joint, node.name.span, True)
            if node.parent is not None:
                yield Occurrence("joint", skeleton, "", node.parent.value, node.parent.span)
            for part in node.items:
                if isinstance(part, ast.DofDecl):
                    for dof in part.dofs:
                        yield Occurrence("dof", skeleton, joint, dof.axis, _axis(dof.span, False), True)


def key_at(module: ast.Module | None, offset: int) -> Occurrence | None:
    """The occurrence under byte ``offset``, if any."""
    if module is None:
        return None
    around = [item for item in module.items if item.span.start <= offset <= item.span.end]
    for found in _items(around):
        if found.span.start <= offset <= found.span.end:
            return found
    return None
