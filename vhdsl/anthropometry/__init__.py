"""Anthropometric tables as data, with their sources.

The numbers live in ``data/*.json`` beside this module, one file per table, each with a
``source`` citation and ``notes`` saying where every number came from. A skeleton
selects its table with ``table NAME`` (``seed``, ``winter``, ``de_leva``,
``de_leva_female``); the linter can compare a skeleton against any of them.

A table maps segment *kinds* (``hand``, ``forearm``, ``upper_arm``, ``thigh``,
``shank``, ``foot``, ``toes``, ``head_neck``, ``thorax_abdomen``, ``pelvis``,
``trunk``) to :class:`SegmentNorm` values: length as a fraction of the body height,
mass as a fraction of the body mass, and the centre of mass and radii of gyration as
fractions of the segment's own length, the COM measured from the proximal end.

A skeleton's segment gets its kind from its name (:func:`segment_kind`: ``l_thigh`` ->
``thigh``, ``l_calf`` -> ``shank``, ``l_carpal`` -> ``hand``; see :data:`SEGMENT_KINDS`),
and a joint its range-of-motion kind the same way (:func:`joint_kind`:
``l_talocrural`` -> ``ankle``; :data:`JOINT_KINDS`). Both mappings can be overridden
in the configuration (``[tool.vhc.segment-kinds]`` / ``[tool.vhc.joint-kinds]``).

Example::

    >>> from vhdsl.anthropometry import load_table, segment_kind
    >>> load_table("winter").segments["thigh"].gyration_com
    0.323
    >>> segment_kind("r_upperarm")
    'upper_arm'
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

DATA = Path(__file__).resolve().parent / "data"

#: Table files that are anthropometric tables (not the ROM or profile data).
TABLES = ("seed", "winter", "de_leva", "de_leva_female")

#: Name (without its l_/r_ prefix) -> segment kind. H-Anim 2.0 segment names first,
#: then common names. Matching is exact on the whole name after the prefix.
SEGMENT_KINDS: dict[str, str] = {
    # legs
    "thigh": "thigh", "femur": "thigh", "upperleg": "thigh", "upper_leg": "thigh",
    "calf": "shank", "shank": "shank", "shin": "shank", "lowerleg": "shank", "lower_leg": "shank", "tibia": "shank", "leg": "shank",
    "talus": "foot", "hindfoot": "foot", "foot": "foot",
    "tarsal_proximal_phalanx_2": "toes", "middistal": "toes", "forefoot": "toes", "toes": "toes", "toe": "toes",
    # arms
    "upperarm": "upper_arm", "upper_arm": "upper_arm", "humerus": "upper_arm",
    "forearm": "forearm", "lowerarm": "forearm", "lower_arm": "forearm",
    "carpal": "hand", "hand": "hand",
    # trunk
    "skull": "head_neck", "head": "head_neck", "head_neck": "head_neck", "neck": "head_neck",
    "l5": "thorax_abdomen", "thorax": "thorax_abdomen", "thorax_abdomen": "thorax_abdomen", "chest": "thorax_abdomen", "torso": "thorax_abdomen", "spine": "thorax_abdomen",
    "pelvis": "pelvis", "sacrum": "pelvis", "hips": "pelvis",
    "trunk": "trunk",
}

#: The kinds that make up the trunk (hip to vertex) for the stature check.
TRUNK_KINDS = ("pelvis", "thorax_abdomen", "head_neck", "trunk")

#: Joint name (without its l_/r_ prefix) -> range-of-motion kind in ``rom.json``.
JOINT_KINDS: dict[str, str] = {
    "hip": "hip", "knee": "knee",
    "talocrural": "ankle", "ankle": "ankle",
    "midtarsal": "toes", "metatarsophalangeal_1": "toes", "metatarsophalangeal_2": "toes", "toe": "toes", "toes": "toes",
    "shoulder": "shoulder", "elbow": "elbow",
    "radiocarpal": "wrist", "wrist": "wrist",
    "vl5": "thoracolumbar", "lumbar": "thoracolumbar",
    "skullbase": "cervical", "neck": "cervical",
}


@dataclass(frozen=True)
class SegmentNorm:
    """One row of a table. ``length`` fraction of height; ``mass`` fraction of body
    mass; ``com`` fraction of the segment length from the proximal end;
    ``gyration_com`` / ``gyration_proximal`` / ``gyration_distal`` radii of gyration as
    fractions of the segment length, about the COM / the proximal / the distal end.
    Any of them may be None (the source gives none)."""

    length: float | None = None
    mass: float | None = None
    com: float | None = None
    gyration_com: float | None = None
    gyration_proximal: float | None = None
    gyration_distal: float | None = None


@dataclass(frozen=True)
class Table:
    """An anthropometric table: ``name`` as written after ``table``; ``title``;
    ``source`` the citation; ``notes``; ``segments`` kind -> :class:`SegmentNorm`;
    ``whole_body_com_height`` as a fraction of the height, when the source gives one."""

    name: str
    title: str
    source: str
    segments: dict[str, SegmentNorm]
    notes: tuple[str, ...] = ()
    whole_body_com_height: float | None = None
    extra: dict = field(default_factory=dict)


def _read(name: str) -> dict:
    return json.loads((DATA / f"{name}.json").read_text(encoding="utf-8"))


@lru_cache(maxsize=None)
def load_table(name: str) -> Table:
    """The table ``name``; raises KeyError for an unknown name (see :data:`TABLES`)."""
    if name not in TABLES:
        raise KeyError(name)
    raw = _read(name)
    segments = {kind: SegmentNorm(**values) for kind, values in raw["segments"].items()}
    known = {"name", "title", "source", "notes", "segments", "whole_body_com_height"}
    return Table(
        raw["name"],
        raw["title"],
        raw["source"],
        segments,
        tuple(raw.get("notes", ())),
        raw.get("whole_body_com_height"),
        {k: v for k, v in raw.items() if k not in known},
    )


@lru_cache(maxsize=None)
def rom_table() -> dict:
    """The range-of-motion norms (``rom.json``): ``joints`` kind -> axis -> {"positive":
    [motion, deg], "negative": [motion, deg]}, for a left-side joint."""
    return _read("rom")


@lru_cache(maxsize=None)
def profiles() -> dict:
    """Articulation profiles and the H-Anim joint names (``profiles.json``)."""
    return _read("profiles")


@lru_cache(maxsize=None)
def hanim_joint_names() -> frozenset[str]:
    """Every H-Anim joint name, 2.0 (ISO/IEC 19774-1:2019) and 1.1."""
    names = profiles()["hanim_joint_names"]
    return frozenset(names["2.0"]) | frozenset(names["1.1"])


def strip_side(name: str) -> tuple[str | None, str]:
    """("l" | "r" | None, the name without its side prefix)."""
    if name[:2] in ("l_", "r_") and len(name) > 2:
        return name[0], name[2:]
    return None, name


def _kind(name: str, kinds: dict[str, str], overrides: dict[str, str] | None) -> str | None:
    """``overrides`` (full name first, then the name without its side prefix; an
    empty kind means none), else ``kinds`` of the bare name."""
    overrides = overrides or {}
    _, bare = strip_side(name)
    for key in (name, bare):
        if key in overrides:
            return overrides[key] or None
    return kinds.get(bare)


def segment_kind(name: str, overrides: dict[str, str] | None = None) -> str | None:
    """The kind of the segment called ``name`` (None when no kind fits). ``overrides``
    map a full name or a name without its side prefix to a kind, and win."""
    return _kind(name, SEGMENT_KINDS, overrides)


def joint_kind(name: str, overrides: dict[str, str] | None = None) -> str | None:
    """The range-of-motion kind of the joint called ``name``, like :func:`segment_kind`."""
    return _kind(name, JOINT_KINDS, overrides)


def parallel_axis_gap(com: float, gyration_com: float, gyration_end: float, end: str = "proximal") -> float:
    """Relative error of the parallel-axis identity ρ_end² = ρ_cg² + d², d the COM's
    distance from that end (``com`` for the proximal end, ``1 - com`` for the distal):
    ``sqrt(ρ_cg² + d²) / ρ_end - 1`` (0 when the three agree; all fractions of length)."""
    d = com if end == "proximal" else 1.0 - com
    return math.sqrt(gyration_com**2 + d**2) / gyration_end - 1.0


__all__ = [
    "DATA", "JOINT_KINDS", "SEGMENT_KINDS", "TABLES", "TRUNK_KINDS", "SegmentNorm", "Table",
    "hanim_joint_names", "joint_kind", "load_table", "parallel_axis_gap", "profiles", "rom_table",
    "segment_kind", "strip_side",
]
