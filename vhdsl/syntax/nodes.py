"""Building trusted AST nodes, shared by the builder (:mod:`.parser`) and the
statement readers (:mod:`.parser`'s key reader, :mod:`.joints`).

The parser's output is well typed by construction, so its nodes are built without
pydantic validation: :func:`make` and the generated :func:`maker` constructors set a
node's ``__dict__`` and pydantic's three slots directly (``model_construct`` costs about
four times as much per node). A node built here is an ordinary node: equal to the
validating constructor's, with the same fields set, dumpable and copyable
(tests/syntax/test_fast_path.py).
"""

from __future__ import annotations

from vhdsl.syntax import ast

_set = object.__setattr__
_new = object.__new__
new_span = tuple.__new__
"""``new_span(Span, (path, start, end))``: a Span without the namedtuple's Python-level
``__new__`` (one per node)."""

# One shared fields-set per class: every field is always given by the parser.
FIELDS = {
    cls: set(cls.model_fields)
    for cls in vars(ast).values()
    if isinstance(cls, type) and issubclass(cls, ast.Node)
}


def make(cls, **fields):
    """Build a trusted ``cls`` node from every one of its fields, by name (no defaults
    are filled in)."""
    node = _new(cls)
    _set(node, "__dict__", fields)
    _set(node, "__pydantic_fields_set__", FIELDS[cls])
    _set(node, "__pydantic_extra__", None)
    _set(node, "__pydantic_private__", None)
    return node


def maker(cls):
    """A function building a trusted ``cls`` node as :func:`make` does, from the
    fields in declaration order (positional or by name): for the hot paths, where the
    ``**fields`` call of :func:`make` is a fifth of a node's cost. Generated from
    ``cls.model_fields``, so it cannot miss or misname a field."""
    names = list(cls.model_fields)
    fields = ", ".join(f"{name!r}: {name}" for name in names)
    code = (
        f"def make({', '.join(names)}):\n"
        "    node = _new_(cls_)\n"
        f"    _set_(node, '__dict__', {{{fields}}})\n"
        "    _set_(node, '__pydantic_fields_set__', fields_set_)\n"
        "    _set_(node, '__pydantic_extra__', None)\n"
        "    _set_(node, '__pydantic_private__', None)\n"
        "    return node\n"
    )
    namespace = {"_new_": _new, "_set_": _set, "cls_": cls, "fields_set_": FIELDS[cls]}
    exec(code, namespace)  # noqa: S102 - the code is built from the class's field names only
    built = namespace["make"]
    built.__name__ = built.__qualname__ = f"make_{cls.__name__}"
    return built


def unquote(text: str) -> str:
    """The text of a quoted STRING token (``"..."``): `\\"` and `\\\\` are escapes, any
    other backslash is kept as written (so Windows-style paths survive)."""
    body = text[1:-1]
    if "\\" not in body:
        return body
    out, i = [], 0
    while i < len(body):
        if body[i] == "\\" and i + 1 < len(body) and body[i + 1] in '"\\':
            out.append(body[i + 1])
            i += 2
        else:
            out.append(body[i])
            i += 1
    return "".join(out)


def recode(text: str) -> str:
    """``text`` read from UTF-8 bytes taken for Latin-1 (the fast loop's view of a file
    that is not ASCII), as the characters the bytes encode."""
    return text.encode("latin-1").decode("utf-8")
