"""Comparing two ASTs as ``vhc fmt``'s meaning check does, in time linear in the tree.

:func:`same_ast` is ``a == b`` for :class:`vhdsl.syntax.ast.Node` trees (type and
fields equal, spans ignored), walked with an explicit stack instead of one recursive
``__eq__`` per node, and reading each node's fields from its ``__dict__`` through a
per-class list of field names (pydantic's ``model_fields`` costs a descriptor call per
node). :func:`child_nodes` gives a node's child nodes the same way, for the printer.
"""

from __future__ import annotations

import numpy as np

from vhdsl.syntax import ast

_NAMES: dict[type, tuple[str, ...]] = {}


def field_names(cls: type) -> tuple[str, ...]:
    """The fields of node class ``cls`` that ``==`` compares (all but ``span``), in
    declaration order; computed once per class."""
    names = _NAMES.get(cls)
    if names is None:
        names = _NAMES[cls] = tuple(name for name in cls.model_fields if name != "span")
    return names


def field_values(node: ast.Node) -> list:
    """The values of ``node``'s compared fields, in :func:`field_names` order."""
    values = ast.node_dict(node)
    return [values[name] for name in field_names(type(node))]


def child_nodes(node: ast.Node) -> list[ast.Node]:
    """The nodes directly below ``node``: its node fields and the nodes in its list fields."""
    out = []
    for value in field_values(node):
        if isinstance(value, list):
            out.extend(item for item in value if isinstance(item, ast.Node))
        elif isinstance(value, ast.Node):
            out.append(value)
    return out


def same_ast(a, b) -> bool:
    """Whether ``a`` and ``b`` (nodes, lists of them, or field values) are equal as
    ``==`` on nodes defines it: same node types, equal fields, spans aside; arrays
    equal in shape and values."""
    stack = [(a, b)]
    pop, push = stack.pop, stack.append
    while stack:
        x, y = pop()
        if isinstance(x, ast.Node):
            if type(x) is not type(y):
                return False
            dx, dy = ast.node_dict(x), ast.node_dict(y)
            for name in field_names(type(x)):
                push((dx[name], dy[name]))
        elif isinstance(x, list):
            if not isinstance(y, list) or len(x) != len(y):
                return False
            stack.extend(zip(x, y))
        elif isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if not (isinstance(x, np.ndarray) and isinstance(y, np.ndarray) and x.shape == y.shape and np.array_equal(x, y)):
                return False
        elif isinstance(y, ast.Node) or isinstance(y, list) or x != y:
            return False
    return True
