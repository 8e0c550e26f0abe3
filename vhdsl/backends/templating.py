"""The jinja2 environment every backend renders with.

Templates load from the package (``vhdsl/backends/templates/*.j2``, shipped as
package data). XML templates autoescape (``&``, ``<``, ``>``, both quotes), so names
and paths can never break an attribute; numeric text arrives as ``Markup`` from
:class:`~vhdsl.backends.scene.Format` (digits, signs, points, commas and white space
only), so megabytes of it are not scanned for nothing. ``keep_trailing_newline`` keeps files ending in a newline;
``trim_blocks`` / ``lstrip_blocks`` keep block tags from leaving blank lines.
"""

from __future__ import annotations

from functools import lru_cache

import jinja2
from markupsafe import Markup

from vhdsl.backends.scene import mfstring, vrml_string


#: What a template's ``x.name`` finds on a dict before its items (its methods).
_DICT_ATTRIBUTES = frozenset(dir(dict))


class _Environment(jinja2.Environment):
    """jinja2's environment with one shortcut: ``x.name`` on a plain dict whose type
    has no attribute ``name`` reads the item at once. jinja2 tries ``getattr`` first,
    and on a dict that raises and catches an AttributeError for every lookup: eight
    lookups per joint, 160,000 for 10,000 joints. The result is the same, since a
    dict has no other attributes; a missing key still goes the usual way (undefined)."""

    def getattr(self, obj, attribute):
        if type(obj) is dict and attribute not in _DICT_ATTRIBUTES:
            try:
                return obj[attribute]
            except KeyError:
                pass
        return super().getattr(obj, attribute)


@lru_cache(maxsize=2)
def environment(xml: bool) -> jinja2.Environment:
    env = _Environment(
        loader=jinja2.PackageLoader("vhdsl.backends", "templates"),
        autoescape=xml,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
    )
    env.filters["vrmlstr"] = vrml_string
    env.filters["mfstring"] = mfstring
    env.filters["xmlcomment"] = xml_comment
    env.filters["attr"] = xml_attribute
    return env


def xml_attribute(text) -> str:
    """Text for a single-quoted XML attribute: ``& < > '`` escaped, double quotes
    (MFString delimiters) kept readable."""
    text = str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace("'", "&apos;")
    return Markup(text)


def xml_comment(text) -> str:
    """Text safe inside an XML comment, which may not contain "--"."""
    text = str(text)
    while "--" in text:
        text = text.replace("--", "- -")
    return Markup(text)


def render(template: str, context: dict, *, xml: bool) -> str:
    env = environment(xml)
    return env.get_template(template).render(**context)
