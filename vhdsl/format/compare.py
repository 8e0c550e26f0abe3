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
from vhdsl.syntax.keys import KeyRun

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


#: Field value types compared with ``!=`` at once when both sides have the same one
#: (most fields: names, units, numbers, absent options), rather than pushed.
_SCALARS = frozenset({str, float, int, bool, type(None)})


def same_ast(a, b) -> bool:
    """Whether ``a`` and ``b`` (nodes, lists of them, or field values) are equal as
    ``==`` on nodes defines it: same node types, equal fields, spans aside; arrays
    equal in shape and values."""
    stack = [(a, b)]
    pop, push = stack.pop, stack.append
    scalars, names_of = _SCALARS, _NAMES
    while stack:
        x, y = pop()
        if isinstance(x, ast.Node):
            kind = type(x)
            if kind is not type(y):
                return False
            if kind is ast.MotionDecl and "items" not in x.__dict__ and "items" not in y.__dict__:
                # Runs of simple keys at the same places, of the same sizes, compare
                # by their columns; any other layout of runs is compared node by node.
                xs, ys = ast.motion_items(x), ast.motion_items(y)
                if _runs_align(xs, ys):
                    for i, j in zip(xs, ys):
                        if type(i) is KeyRun:
                            if not same_keys(i, j):
                                return False
                        else:
                            push((i, j))
                    push((x.name, y.name))
                    push((x.skeleton, y.skeleton))
                    continue
            # a MotionDecl's stored key runs are built into its items first
            dx = ast.node_dict(x) if kind is ast.MotionDecl else x.__dict__
            dy = ast.node_dict(y) if kind is ast.MotionDecl else y.__dict__
            names = names_of.get(kind) or field_names(kind)
            for name in names:
                u, v = dx[name], dy[name]
                if type(u) is type(v) and type(u) in scalars:
                    if u != v:
                        return False
                else:
                    push((u, v))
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


def _runs_align(xs: list, ys: list) -> bool:
    """Whether two motions' items hold runs of simple keys at the same places, of the
    same sizes (a run against a run of another size is no verdict: the same keys may be
    split otherwise, so the nodes decide)."""
    if len(xs) != len(ys):
        return False
    for i, j in zip(xs, ys):
        if (type(i) is KeyRun) != (type(j) is KeyRun) or (type(i) is KeyRun and len(i) != len(j)):
            return False
    return True


def same_keys(a: KeyRun, b: KeyRun) -> bool:
    """Whether two runs hold equal keys as ``==`` on their KeyDecl nodes defines it
    (times, units, targets, signs and numbers; positions aside), from the columns."""
    if len(a) != len(b) or len(a.values) != len(b.values):
        return False
    ids = {name: i for i, name in enumerate(a.names)}
    joints = np.array([ids.get(name, -1) for name in b.names], dtype=np.int64)
    return bool(
        np.array_equal(a.first, b.first)
        and np.array_equal(a.times, b.times)
        and np.array_equal(a.time_units, b.time_units)
        and np.array_equal(a.axes, b.axes)
        and np.array_equal(a.units, b.units)
        and np.array_equal(a.values, b.values)
        and np.array_equal(np.signbit(a.values), np.signbit(b.values))
        and np.array_equal(joints[b.joints] if len(b.joints) else b.joints, a.joints)
    )
