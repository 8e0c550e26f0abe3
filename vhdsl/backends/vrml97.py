"""The VRML97 backend: one ``Transform`` per joint, nested as the tree.

Mapping (docs/backends.md has the full table):

* joint j -> ``DEF <j> Transform { translation offset rotation rest_rotation }``
  (nested as the tree; the template loops over :func:`vhdsl.backends.tree.walk`'s
  order, so no depth recurses):
  VRML's Transform applies T(translation)·R(rotation) to its children, which is the
  IR's local joint transform [rest_rotation | offset] at the rest pose, and the
  interpolators write the full local transform (DOFs included) while a motion plays.
  The Transform's origin is therefore the joint's FK position, in the FK IR's world
  frame: nothing above the root transforms it.
* segment -> a child ``Transform`` turning +x onto the segment's direction, scaled to
  its length, that USEs the shared bone shape; site -> an empty ``Transform`` at its
  offset (so a browser can report its position).
* motion -> ``TimeSensor`` (cycleInterval = duration, loop as declared) plus, per
  animated joint, an ``OrientationInterpolator`` (rotations as axis–angle) and/or a
  ``PositionInterpolator``, and the ROUTEs; keys from :mod:`.animation`.

**H-Anim 1.1** (:func:`emit_hanim`, ``vhc compile --vrml-hanim``): the same figure as
the X3D back end's HAnimHumanoid (:func:`vhdsl.backends.x3d.build`: joint ``center``s
at the rest positions, limits in ``llimit``/``ulimit``/``limitOrientation``, masses in
the segments, the motions ROUTEd to the joints' ``set_rotation``/``set_translation``),
written as instances of the H-Anim 1.1 ``Humanoid``/``Joint``/``Segment``/``Site``
PROTOs, which the file declares (VRML97 has no H-Anim nodes of its own):

* ``name`` = the joint's or segment's H-Anim 1.1 name (ISO/IEC 19774:2006 kept
  H-Anim 1.1's names: :func:`vhdsl.hanim.name_2006`) where it has one, else its .vh
  name; DEF = ``hanim_<.vh name>``, as in the X3D output;
* VRML97 has no metadata nodes, so the Humanoid's ``info`` says
  ``vhdsl_names=hanim_DEF``: the .vh name of every node DEF'd ``hanim_<n>`` is ``n``
  (the H-Anim importer reads it, so vhc's own file comes back with its own names).
"""

from __future__ import annotations

from markupsafe import Markup

from vhdsl.backends import numbers
from vhdsl.backends.animation import axis_angle
from vhdsl.backends.scene import Options, bone_rotation, bone_scale, build_world, motion_contexts, vrml_string, world_context
from vhdsl.backends.templating import render
from vhdsl.backends.tree import walk


def _original(name: str | None) -> str:
    """VRML97 has no metadata nodes: an imported element's original name goes into
    the comment beside it, quoted as a VRML string."""
    return "" if name is None else f' (original "{vrml_string(name)}")'


def build(skeleton, motion_irs, *, source: str, title: str, sources=None, options: Options = Options(), enabled_first=True) -> dict:
    """The template context for ``skeleton`` and its motions."""
    world = build_world(skeleton, motion_irs, sources=sources, options=options)
    fmt, where, bone = world.fmt, world.where, world.bone
    # Every joint's offset and rest rotation as text at once: the same shortest
    # round-trip text as Format.exact_vec / exact_rotation, without numpy calls per joint.
    translations = numbers.shortest_rows(skeleton.offsets)
    rotations = numbers.shortest_rows(axis_angle(skeleton.rest_rotations)) if len(skeleton.joints) else []

    def joint_context(index: int, depth: int) -> dict:
        j = skeleton.joints[index]
        segs = []
        for s in world.segments_of.get(index, []):
            mass = f" (mass {numbers.general([s.mass])} kg)" if s.mass > 0 else ""
            segs.append(
                {
                    "name": s.name,
                    "comment": f"segment {s.name}{_original(s.original)}, from {where.where(s.span)}{mass}",
                    "bone": bone is not None and s.length > 0,
                    "rotation": fmt.rotation(bone_rotation(s.direction)),
                    "scale": fmt.vec(bone_scale(s.length, options.bone)),
                    "sites": [
                        {"name": site.name + _original(site.original), "where": where.where(site.span), "translation": fmt.exact_vec(site.offset)}
                        for site in world.sites_of.get(s.name, [])
                    ],
                }
            )
        return {
            "name": j.name + _original(j.original),
            "def": j.name,
            "where": where.where(j.span),
            "pad": "    " * depth,
            "translation": Markup(translations[index]),
            "rotation": Markup(rotations[index]),
            "segments": segs,
            "close": False,
        }

    # The tree as a flat list in document order (see vhdsl.backends.tree): a joint's
    # context where its node opens, {"close": True, "pad"} where it closes.
    nodes = [
        {"close": True, "pad": "    " * depth} if closing else joint_context(j, depth)
        for j, depth, closing in walk(world.children, world.children[-1][:1])
    ]
    motions = motion_contexts(world.keys, fmt, where, enabled_first=enabled_first)
    return {
        **world_context(world, skeleton, title=title, source=source),
        "root": nodes[0],
        "nodes": nodes,
        "motions": motions,
    }


def emit(skeleton, motion_irs, **kw) -> str:
    """VRML97 text for ``skeleton`` animated by ``motion_irs`` (see :func:`build`)."""
    return render("vrml97.wrl.j2", build(skeleton, motion_irs, **kw), xml=False)


#: the Humanoid ``info`` entry saying that DEF ``hanim_<n>`` names the .vh node ``n``
NAMES_BY_DEF = "vhdsl_names=hanim_DEF"


def hanim_11_name(kind: str, name: str) -> str:
    """The ``name`` field of the .vh ``kind`` ("joint", "segment", "site") ``name`` in
    the H-Anim 1.1 output: its 1.1 (= 19774:2006) name where it has one, else itself."""
    from vhdsl import hanim

    return (hanim.name_2006(kind, name) if kind in hanim.KINDS else None) or name


def build_hanim(skeleton, motion_irs, **kw) -> dict:
    """The template context of the H-Anim 1.1 figure (see the module docstring)."""
    from vhdsl.backends import x3d

    context = x3d.build(skeleton, motion_irs, version="3.3", name_of=hanim_11_name, **kw)
    for j in context["nodes"]:
        if j["close"]:
            continue
        j["original_note"] = _original(j["original"])
        for s in j["segments"]:
            s["original_note"] = _original(s["original"])
            for site in s["sites"]:
                site["original_note"] = _original(site["original"])
    h = context["humanoid"]
    h["info"] = f'{h["info"]} "{NAMES_BY_DEF}"'
    return context


def emit_hanim(skeleton, motion_irs, **kw) -> str:
    """VRML97 text of ``skeleton`` as an H-Anim 1.1 figure animated by ``motion_irs``."""
    return render("vrml97_hanim.wrl.j2", build_hanim(skeleton, motion_irs, **kw), xml=False)


__all__ = ["NAMES_BY_DEF", "build", "build_hanim", "emit", "emit_hanim", "hanim_11_name"]
