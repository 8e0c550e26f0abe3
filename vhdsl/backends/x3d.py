"""The X3D backend (XML encoding): an ``HAnimHumanoid``.

``version`` "4.0" (default) writes X3D 4.0 with the HAnim 2.0 component
(``<component name='HAnim'>``, HAnimHumanoid ``version='2.0'`` and ``loa``); "3.3"
writes X3D 3.3 with its H-Anim component, ISO/IEC 19774:2006 (``name='H-Anim'``,
HAnimHumanoid ``version='2.0'`` — the value 3.3 gives that standard —, no ``loa``).

**Names** (:func:`hanim_name`). X3D 3.3's schema allows only the 19774:2006 joint and
segment names (``HumanoidRoot``, ``l_ankle``, ``l_wrist``, …): a joint or segment is
written with the 2006 name of its .vh name (:mod:`vhdsl.hanim`), and one that 2006 does
not have gets no ``name`` at all (its DEF still identifies it). X3D 4.0 writes the .vh
name, except that a humanoid claiming an LOA writes the 2.0 name of a 2006 alias
(``l_midtarsal`` -> ``l_metatarsophalangeal_2``), so that an LOA claim holds by the
2.0 list. Whenever the written name would not give the .vh name back (another name,
none, or a 2006 name that maps to another 2.0 name), a ``MetadataString`` named
``vhdsl_name`` keeps the .vh name, which the H-Anim importer reads.

Mapping (docs/backends.md, "H-Anim"):

* the skeleton -> ``HAnimHumanoid`` (name = skeleton name) with no transform of its
  own; its ``skeleton`` field holds the root joint, and its ``joints``, ``segments``
  and ``sites`` fields list every one of them (USE), as browsers need;
* joint j -> ``HAnimJoint`` DEF ``hanim_<j>``, name ``<j>``, ``center`` = its rest
  position in humanoid (= world) coordinates; translation and rotation are identity
  at rest and, while a motion plays, the values derived in
  :func:`~vhdsl.backends.animation.hanim_fields`, so that the browser's world matrix
  of every joint reproduces FK exactly — rest rotations (``orient``, DH placements)
  are folded into the ``center``s and the keyed rotations;
* ``llimit`` / ``ulimit``: per local axis x, y, z of the joint's rest frame (given by
  ``limitOrientation`` when that frame is turned), from the rotation DOFs' limits; a
  DOF on a negated (mirrored) axis flips and swaps its limits; an axis with no DOF
  is locked (0, 0), one with an unlimited DOF gets ±π; the fields are left out when
  no rotation DOF of the joint is limited;
* segment -> ``HAnimSegment`` DEF ``hanim_<s>``, with ``mass`` (kg), ``centerOfMass``
  and ``momentsOfInertia`` (kg·m², about the COM, row-major) in humanoid coordinates
  at rest, when the segment has a mass; its bone shape as a child ``Transform``;
* site -> ``HAnimSite`` DEF ``hanim_<site>`` at its rest position.
"""

from __future__ import annotations

import math

import numpy as np
from markupsafe import Markup

from vhdsl import hanim
from vhdsl.backends import names, numbers
from vhdsl.backends.animation import hanim_fields, rest_frames
from vhdsl.backends.scene import Options, bone_rotation, bone_scale, build_world, mfstring, motion_contexts, world_context
from vhdsl.backends.templating import render
from vhdsl.backends.tree import walk

VERSIONS = {
    "3.3": {"version": "3.3", "component": "H-Anim", "hanim_version": "2.0", "has_loa": False, "names": "2006"},
    "4.0": {"version": "4.0", "component": "HAnim", "hanim_version": "2.0", "has_loa": True, "names": "2.0"},
}
METADATA_NAME = "vhdsl_name"  # the MetadataString that keeps a .vh name the output changed
DEFAULT_VERSION = "4.0"
LOA_PROFILES = {"hanim_loa1": 1, "hanim_loa2": 2, "hanim_loa3": 3, "hanim_loa4": 4, "hanim_loa0": 0}


def joint_limits(skeleton, joint) -> tuple[np.ndarray, np.ndarray] | None:
    """(llimit (3,), ulimit (3,)) about the joint's own x, y, z axes, or None when no
    rotation DOF of the joint is limited (see the module docstring)."""
    lower = [0.0, 0.0, 0.0]
    upper = [0.0, 0.0, 0.0]
    limited = False
    for d in joint.dofs:  # plain floats: a few numbers per joint, on every joint
        dof = skeleton.dofs[d]
        if dof.kind != "rotation":
            continue
        axis = [float(a) for a in dof.axis]
        size = [abs(a) for a in axis]
        k = size.index(max(size))  # the first largest component, as argmax
        if abs(size[k] - 1.0) > 1e-12:
            return None  # not a coordinate axis: H-Anim's per-axis limits cannot say it
        lo, hi = dof.limits
        if axis[k] < 0:
            lo, hi = -hi, -lo
        limited |= math.isfinite(lo) or math.isfinite(hi)
        lower[k] = lo if math.isfinite(lo) else -math.pi
        upper[k] = hi if math.isfinite(hi) else math.pi
    return (np.array(lower), np.array(upper)) if limited else None


def limit_texts(skeleton) -> list[tuple[str, str] | None]:
    """Per joint, the (llimit, ulimit) text of :func:`joint_limits` or None, for every
    joint at once: the DOFs' arrays in a few numpy passes (one per rank of a rotation
    DOF within its joint, so that a later DOF on the same axis wins, as there), the
    text in one :func:`~vhdsl.backends.numbers.shortest_rows` call."""
    J = len(skeleton.joints)
    rotation = np.array([k == "rotation" for k in skeleton.dof_kind], dtype=bool)
    joint_of = np.asarray(skeleton.dof_joint, dtype=np.int64)[rotation]
    axis = np.asarray(skeleton.dof_axis, dtype=float).reshape(-1, 3)[rotation]
    limits = np.asarray(skeleton.dof_limits, dtype=float).reshape(-1, 2)[rotation]
    size = np.abs(axis)
    k = np.argmax(size, axis=1)  # the first largest component, as list.index(max)
    rows = np.arange(len(k))
    oblique = np.abs(size[rows, k] - 1.0) > 1e-12
    flip = axis[rows, k] < 0
    lo = np.where(flip, -limits[:, 1], limits[:, 0])
    hi = np.where(flip, -limits[:, 0], limits[:, 1])
    finite_lo, finite_hi = np.isfinite(lo), np.isfinite(hi)
    lo = np.where(finite_lo, lo, -math.pi)
    hi = np.where(finite_hi, hi, math.pi)
    lower, upper = np.zeros((J, 3)), np.zeros((J, 3))
    limited = np.zeros(J, dtype=bool)
    limited[joint_of[finite_lo | finite_hi]] = True
    limited[joint_of[oblique]] = False  # an oblique axis: no per-axis limits at all
    rank = np.zeros(len(k), dtype=np.int64)  # which rotation DOF of its joint each is
    seen: dict[int, int] = {}
    for i, j in enumerate(joint_of.tolist()):
        rank[i] = seen.get(j, 0)
        seen[j] = rank[i] + 1
    for r in range(int(rank.max(initial=-1)) + 1):
        at = rank == r
        lower[joint_of[at], k[at]] = lo[at]
        upper[joint_of[at], k[at]] = hi[at]
    which = np.flatnonzero(limited)
    out: list[tuple[str, str] | None] = [None] * J
    for j, low, high in zip(which.tolist(), numbers.shortest_rows(lower[which]), numbers.shortest_rows(upper[which])):
        out[j] = (low, high)
    return out


def hanim_name(kind: str, name: str, version: str, *, claims_loa: bool = False) -> str | None:
    """The ``name`` field X3D ``version`` gets for the ``kind`` ("joint" or "segment")
    whose .vh name is ``name``; None means write no ``name`` (see the module docstring)."""
    if VERSIONS[version]["names"] == "2006":
        return hanim.name_2006(kind, name)
    if claims_loa:
        return hanim.name_2_0(kind, name) or name
    return name


def unnamed_note(skeleton, unnamed: list[str]):
    """The note (VH740) that X3D 3.3 output names none of ``unnamed`` (.vh names)."""
    from vhdsl.diagnostics import diagnostic

    shown = ", ".join(f"`{n}`" for n in unnamed[:6]) + (f" and {len(unnamed) - 6} more" if len(unnamed) > 6 else "")
    return diagnostic(
        "VH740",
        f"X3D 3.3 (ISO/IEC 19774:2006) has no name for {len(unnamed)} joint(s)/segment(s) of `{skeleton.name}`: {shown}",
        skeleton.span,
        help=f"they are written without `name` (the 3.3 schema allows only the standard's names), each with a MetadataString `{METADATA_NAME}` keeping its .vh name; X3D 4.0 (the default) keeps every name",
    )


def build(skeleton, motion_irs, *, source: str, title: str, sources=None, options: Options = Options(), version: str = DEFAULT_VERSION, enabled_first=True, notes: list | None = None, name_of=None) -> dict:
    """The template context for ``skeleton`` and its motions, X3D ``version``; what
    the output cannot carry is appended to ``notes`` (diagnostics) when given.
    ``name_of(kind, .vh name)``, when given, replaces :func:`hanim_name` (the VRML97
    H-Anim 1.1 back end, :mod:`.vrml97_hanim`, names its figure by H-Anim 1.1)."""
    if version not in VERSIONS:
        raise ValueError(f"X3D version must be one of {', '.join(VERSIONS)}, not {version!r}")
    spec = VERSIONS[version]
    world = build_world(skeleton, motion_irs, sources=sources, options=options)
    fmt, where, bone = world.fmt, world.where, world.bone
    Q, c = rest_frames(skeleton)
    # np.allclose(Q[j], I, atol=1e-12) for every joint at once: |Q - I| <= 1e-12 + 1e-5 |I|
    eye = np.eye(3)
    turned_frames = ~np.all(np.abs(Q - eye) <= 1e-12 + 1e-5 * eye, axis=(1, 2))
    # Every joint's centre and limits as text at once (numbers.shortest_rows), not a
    # numpy conversion per joint.
    centres = numbers.shortest_rows(c)
    limit_text = limit_texts(skeleton)
    order = {"joints": [], "segments": [], "sites": []}
    claims_loa = spec["has_loa"] and LOA_PROFILES.get(skeleton.profile or "", -1) >= 0
    written: set[str] = set()  # names already written: one H-Anim name, one element
    unnamed: list[str] = []
    joint_names: dict[int, str | None] = {}  # joint index -> its HAnimJoint name

    def field_name(kind: str, vh_name: str) -> tuple[str | None, str | None]:
        """(the ``name`` to write or None, the .vh name for metadata or None)."""
        name = hanim_name(kind, vh_name, version, claims_loa=claims_loa) if name_of is None else name_of(kind, vh_name)
        if name is not None and (kind, name) in written:
            name = None if name_of is None else vh_name  # two .vh names for one H-Anim name: the first keeps it
        if name is None:
            unnamed.append(vh_name)
        else:
            written.add((kind, name))
        # the .vh name as metadata wherever the written name would not give it back:
        # another name, none, or a 2006 name an importer maps to another 2.0 name
        lost = name != vh_name or (VERSIONS[version]["names"] == "2006" and hanim.name_2_0(kind, name) != vh_name)
        return name, (vh_name if lost else None)

    def joint_context(index: int, depth: int) -> dict:
        j = skeleton.joints[index]
        order["joints"].append(names.hanim(j.name))
        joint_name, joint_meta = field_name("joint", j.name)
        joint_names[index] = joint_name
        Qj, cj = Q[index], c[index]
        limits = limit_text[index]
        limit_ctx = None
        if limits is not None:
            turned = bool(turned_frames[index])
            limit_ctx = {
                "lower": limits[0],
                "upper": limits[1],
                "orientation": fmt.exact_rotation(Qj) if turned else None,
            }
        segs = []
        for s in world.segments_of.get(index, []):
            order["segments"].append(names.hanim(s.name))
            seg_name, seg_meta = field_name("segment", s.name)
            seg = {
                "name": s.name,
                "field_name": seg_name,
                "metadata": seg_meta,
                "original": s.original,
                "def": names.hanim(s.name),
                "where": where.where(s.span),
                "mass": None,
                "bone": bone is not None and s.length > 0,
                "translation": fmt.vec(cj),
                "rotation": fmt.rotation(Qj @ bone_rotation(s.direction)),
                "scale": fmt.vec(bone_scale(s.length, options.bone)),
                "sites": [],
            }
            if s.mass > 0:
                seg["mass"] = numbers.general([s.mass])
                seg["com"] = fmt.exact_vec(Qj @ s.com + cj)
                seg["inertia"] = numbers.inertia(Qj @ s.inertia @ Qj.T)
            for site in world.sites_of.get(s.name, []):
                order["sites"].append(names.hanim(site.name))
                seg["sites"].append(
                    {
                        "name": site.name,
                        "def": names.hanim(site.name),
                        "where": where.where(site.span),
                        "translation": fmt.exact_vec(Qj @ site.offset + cj),
                        "original": site.original,
                    }
                )
            segs.append(seg)
        return {
            "name": j.name,
            "field_name": joint_name,
            "metadata": joint_meta,
            "original": j.original,
            "def": names.hanim(j.name),
            "where": where.where(j.span),
            "pad": "      " + "  " * depth,
            "cpad": "    " + "    " * depth,
            "center": Markup(centres[index]),
            "limits": limit_ctx,
            "segments": segs,
            "container": "skeleton" if depth == 0 else None,
            "close": False,
        }

    # The tree as a flat list in document order (see vhdsl.backends.tree): a joint's
    # context where its node opens, {"close": True, pads} where it closes.
    nodes = [
        {"close": True, "pad": "      " + "  " * depth, "cpad": "    " + "    " * depth} if closing else joint_context(j, depth)
        for j, depth, closing in walk(world.children, world.children[-1][:1])
    ]
    root = nodes[0]
    hanim_motions = []
    if options.animation == "hanim-motion":
        from vhdsl.backends import hanim_motion

        if version != "4.0":
            raise ValueError("HAnimMotion is an X3D 4.0 node (HAnim 2.0): --animation hanim-motion needs --x3d-version 4.0")
        for n, m in enumerate(motion_irs):
            ctx = hanim_motion.build(m, fps=options.fps, length_decimals=fmt.length, joint_name=lambda j: joint_names[j], enabled=n == 0 or not enabled_first)
            hanim_motions.append({**ctx, "def": f"{m.name}-MOTION", "where": where.where(m.span), "description": f"motion {m.name}: {ctx['frames']} frames at {ctx['rate']:g} Hz" + (" (its own frames)" if ctx["dense"] else " (sampled)")})
    motions = motion_contexts(
        world.keys,
        fmt,
        where,
        fields=lambda joint, r, t: hanim_fields(skeleton, joint, r, t),
        target=names.hanim,
        enabled_first=enabled_first,
    )
    loa = None
    if spec["has_loa"]:
        loa = LOA_PROFILES.get(skeleton.profile or "", -1)
    if unnamed and notes is not None and name_of is None:
        notes.append(unnamed_note(skeleton, unnamed))
    return {
        # HAnimMotion is in level 2 of the HAnim component; everything else in level 1.
        "x3d": {"version": spec["version"], "component": spec["component"], "level": 2 if hanim_motions else 1, "hanim_version": spec["hanim_version"], "loa": loa},
        "hanim_motions": hanim_motions,
        **world_context(world, skeleton, title=title, source=source),
        "humanoid": {
            "def": f"{skeleton.name}-HUMANOID",
            "info": mfstring([f"source={source}", f"height={numbers.fixed([skeleton.height], 6)} m"]),
            **order,
        },
        "root": root,
        "nodes": nodes,
        "motions": motions,
        "metadata_name": METADATA_NAME,
    }


def emit(skeleton, motion_irs, **kw) -> str:
    """X3D XML text for ``skeleton`` animated by ``motion_irs`` (see :func:`build`)."""
    from vhdsl.backends.x3d_tree import joint_tree

    context = build(skeleton, motion_irs, **kw)
    context["joint_tree"] = Markup(joint_tree(context["nodes"], context["humanoid"], context["bone"], context["metadata_name"]))
    return render("x3d.x3d.j2", context, xml=True)


def emit_classic(skeleton, motion_irs, **kw) -> str:
    """The same world in X3D's classic (VRML-style) encoding, ``.x3dv``."""
    return render("x3d.x3dv.j2", build(skeleton, motion_irs, **kw), xml=False)


__all__ = ["DEFAULT_VERSION", "METADATA_NAME", "VERSIONS", "build", "emit", "emit_classic", "hanim_name", "joint_limits"]
