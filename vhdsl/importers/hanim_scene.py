"""The scene model every H-Anim syntax is read into, before :mod:`.hanim` builds the
skeleton and its motions from it: one tree of :class:`Element` nodes.

An :class:`Element` is one X3D node (or ROUTE, or a structural element such as the
X3D file's ``Scene``) as the XML encoding spells it, whatever syntax it came from:

* ``tag``: the node type, with VRML97 H-Anim 1.1 PROTO names already mapped to X3D's
  (``Joint`` -> ``HAnimJoint``; :mod:`.hanim_classic` does that);
* ``attrs``: the field values as XML attribute text (``"0 0.82 0"``; an SFString
  unquoted; booleans ``"true"``/``"false"``), plus ``DEF``, ``USE`` and
  ``containerField`` (the field of its parent it sits in, given explicitly by the
  classic reader for every node);
* ``start``/``length``: the byte span of what names the node in the file (``<HAnimJoint``
  in XML, the type name ``Joint`` in the classic encoding), where its diagnostics point;
* ``children``: the nodes in its node fields, in file order.

The root is a ``#document`` element holding one ``X3D`` element (``version``: "3.3",
"4.0", ... or "2.0" for VRML97) and in it a ``Scene``. ROUTEs are ``ROUTE`` elements
with ``fromNode``/``fromField``/``toNode``/``toField`` wherever the file put them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vhdsl.diagnostics import Diagnostic
from vhdsl.source import Span


class X3DError(Exception):
    """Abandons the read at a structural problem (one diagnostic)."""

    def __init__(self, diagnostic: Diagnostic):
        super().__init__(diagnostic.message)
        self.diagnostic = diagnostic


@dataclass
class Element:
    """One node of the scene model (see the module docstring for the fields)."""

    tag: str
    attrs: dict
    start: int
    children: list = field(default_factory=list)
    length: int | None = None  # None: XML's ``<`` + tag

    def span(self, path: str) -> Span:
        return Span(path, self.start, self.start + (self.length if self.length is not None else 1 + len(self.tag)))
