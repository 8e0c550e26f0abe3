"""The HAnimJoint tree of the X3D XML encoding, and the humanoid's USE lists, as text.

:func:`joint_tree` writes what ``x3d.x3d.j2`` wrote with a loop over
:func:`vhdsl.backends.x3d.build`'s ``nodes`` — every joint with its segments, bones,
sites and metadata, then the ``joints``, ``segments`` and ``sites`` fields' USE
lines — with one format per node instead of a template loop: for 100,000 joints the
loop's attribute look-ups, tests and escapes per node were most of the X3D output's
cost. The text is the template's, byte for byte (a test renders both): every string
field goes through the escape jinja's autoescape applies (``markupsafe.escape``),
numeric fields arrive as ``Markup`` and are written as they are, source locations go
through the template's ``xmlcomment`` filter and metadata values through ``mfstring``
and ``attr``.
"""

from __future__ import annotations

from markupsafe import Markup

from vhdsl.backends.scene import mfstring
from vhdsl.backends.templating import xml_attribute, xml_comment

#: What ``markupsafe.escape`` replaces, and with what (its C speed-up's table).
_ENTITIES = str.maketrans({"&": "&amp;", ">": "&gt;", "<": "&lt;", "'": "&#39;", '"': "&#34;"})


def escape(value) -> str:
    """``markupsafe.escape(value)`` as text: Markup as it is, anything else escaped —
    without a Markup object per field (half of the tree's cost for 100,000 joints)."""
    if isinstance(value, Markup):
        return str(value)
    return str(value).translate(_ENTITIES)


def _comment(text: str) -> str:
    """The ``xmlcomment`` filter's text; a location without "--" (every one but a
    hostile file name) as it is, without a Markup object."""
    return str(xml_comment(text)) if "--" in text else text


def _metadata(pad: str, vh_name, original, metadata_name: str) -> str:
    """The template's ``metadata`` macro: one metadata node (two strings in a set),
    without a trailing newline."""
    pad, name = escape(pad), escape(metadata_name)
    if vh_name and original is not None:
        return (
            f"{pad}<MetadataSet containerField='metadata' name='vhdsl'>\n"
            f"{pad}  <MetadataString containerField='value' name='{name}' value='{xml_attribute(mfstring([vh_name]))}'/>\n"
            f"{pad}  <MetadataString containerField='value' name='original' value='{xml_attribute(mfstring([original]))}'/>\n"
            f"{pad}</MetadataSet>"
        )
    if vh_name:
        return f"{pad}<MetadataString containerField='metadata' name='{name}' value='{xml_attribute(mfstring([vh_name]))}'/>"
    return f"{pad}<MetadataString containerField='metadata' name='original' value='{xml_attribute(mfstring([original]))}'/>"


def _segment(out: list, pad: str, s: dict, bone_def, metadata_name: str) -> None:
    out.append(f"{pad}  <!-- segment {escape(s['name'])}, from {_comment(s['where'])} -->\n")
    name = f" name='{escape(s['field_name'])}'" if s["field_name"] else ""
    mass = f" mass='{escape(s['mass'])}' centerOfMass='{escape(s['com'])}' momentsOfInertia='{escape(s['inertia'])}'" if s["mass"] else ""
    out.append(f"{pad}  <HAnimSegment DEF='{escape(s['def'])}'{name}{mass}>\n")
    if s["metadata"] or s["original"] is not None:
        out.append(_metadata(pad + "    ", s["metadata"], s["original"], metadata_name) + "\n")
    if s["bone"]:
        out.append(
            f"{pad}    <Transform translation='{escape(s['translation'])}' rotation='{escape(s['rotation'])}' scale='{escape(s['scale'])}'>\n"
            f"{pad}      <Shape USE='{escape(bone_def)}'/>\n"
            f"{pad}    </Transform>\n"
        )
    for site in s["sites"]:
        out.append(f"{pad}    <!-- site {escape(site['name'])}, from {_comment(site['where'])} -->\n")
        head = f"{pad}    <HAnimSite DEF='{escape(site['def'])}' name='{escape(site['name'])}' translation='{escape(site['translation'])}'"
        if site["original"] is not None:
            out.append(f"{head}>\n{_metadata(pad + '      ', None, site['original'], metadata_name)}\n{pad}    </HAnimSite>\n")
        else:
            out.append(f"{head}/>\n")
    out.append(f"{pad}  </HAnimSegment>\n")


def joint_tree(nodes: list[dict], humanoid: dict, bone: dict | None, metadata_name: str) -> str:
    """The tree's text (see the module docstring), without its last newline."""
    out: list[str] = []
    bone_def = bone["def"] if bone else None
    for j in nodes:
        pad = j["pad"]
        if j["close"]:
            out.append(f"{pad}</HAnimJoint>\n")
            continue
        container = f"containerField='{escape(j['container'])}' " if j["container"] else ""
        name = f" name='{escape(j['field_name'])}'" if j["field_name"] else ""
        limits = ""
        if j["limits"]:
            lim = j["limits"]
            limits = f" llimit='{escape(lim['lower'])}' ulimit='{escape(lim['upper'])}'"
            if lim["orientation"]:
                limits += f" limitOrientation='{escape(lim['orientation'])}'"
        out.append(
            f"{pad}<!-- joint {escape(j['name'])}, from {_comment(j['where'])} -->\n"
            f"{pad}<HAnimJoint {container}DEF='{escape(j['def'])}'{name} center='{escape(j['center'])}'{limits}>\n"
        )
        if j["metadata"] or j["original"] is not None:
            out.append(_metadata(pad + "  ", j["metadata"], j["original"], metadata_name) + "\n")
        for s in j["segments"]:
            _segment(out, pad, s, bone_def, metadata_name)
    for field, node in (("joints", "HAnimJoint"), ("segments", "HAnimSegment"), ("sites", "HAnimSite")):
        out.extend(f"      <{node} USE='{escape(d)}' containerField='{field}'/>\n" for d in humanoid[field])
    return "".join(out)[:-1]


__all__ = ["joint_tree"]
