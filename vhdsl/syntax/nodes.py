"""Building trusted AST nodes, shared by the builder (:mod:`.parser`) and the
statement readers (:mod:`.parser`'s key reader, :mod:`.joints`).

The parser's output is well typed by construction, so its nodes are built without
pydantic validation: the generated :func:`maker` constructors (:func:`make` calls them
by name) set a node's fields and pydantic's three slots directly (``model_construct``
costs about four times as much per node). A node built here is an ordinary node: equal to the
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
    are filled in), through the class's generated constructor (:func:`maker`)."""
    return MAKERS[cls](**fields)


def maker(cls):
    """A function building a trusted ``cls`` node from the fields in declaration order
    (positional or by name). Generated from ``cls.model_fields``, so it cannot miss or
    misname a field.

    It sets each field as an attribute, in declaration order, rather than giving the
    node a ``__dict__`` of its own: so every node of a class shares one table of keys
    (CPython's key-sharing instance dictionaries) and holds only its values — about
    120 bytes a node instead of 264 (the AST of a big skeleton file is millions of
    nodes), and no slower. A node built so is an ordinary node in every respect (its
    ``__dict__`` is made when something asks for it)."""
    names = list(cls.model_fields)
    slots = [("__pydantic_fields_set__", "fields_set_"), ("__pydantic_extra__", "None"), ("__pydantic_private__", "None")]
    if cls.__setattr__ is object.__setattr__:
        # A plain attribute store (ast.Node's __setattr__ is object's): the
        # interpreter's specialised store, not a call of object.__setattr__.
        sets = "".join(f"    _node_.{name} = {value}\n" for name, value in [*((n, n) for n in names), *slots])
    else:
        sets = "".join(f"    _set_(_node_, {name!r}, {value})\n" for name, value in [*((n, n) for n in names), *slots])
    code = f"def make({', '.join(names)}):\n    _node_ = _new_(cls_)\n{sets}    return _node_\n"
    namespace = {"_new_": _new, "_set_": _set, "cls_": cls, "fields_set_": FIELDS[cls]}
    exec(code, namespace)  # noqa: S102 - the code is built from the class's field names only
    built = namespace["make"]
    built.__name__ = built.__qualname__ = f"make_{cls.__name__}"
    return built


class _Makers(dict):
    """``MAKERS[cls]``: the :func:`maker` of ``cls``, generated on its first use (a
    check whose ASTs come from the parse cache builds no node, and generating all 74
    at import was a third of this module's import)."""

    def __missing__(self, cls):
        if cls not in FIELDS:
            raise KeyError(cls)
        built = self[cls] = maker(cls)
        return built


MAKERS = _Makers()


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
