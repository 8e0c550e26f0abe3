"""H-Anim joint and segment names across versions, as data (``names.json``, with its
source).

Two versions of the H-Anim standard name the same joints differently: ISO/IEC
19774:2006 (the H-Anim component of X3D 3.3; its names are H-Anim 1.1's, e.g.
``HumanoidRoot``, ``l_ankle``, ``l_wrist``) and ISO/IEC 19774-1:2019, HAnim 2.0 (X3D
4.0; ``humanoid_root``, ``l_talocrural``, ``l_radiocarpal``). The table pairs every
2006 joint and segment with its 2.0 name. Sites are not in it: neither X3D schema
restricts a site's name, and the stdlib's sites use the 2006 names, which 2.0 keeps
in use.

A ``kind`` is ``"joint"`` or ``"segment"``. :mod:`.rotations` holds the rotation
conventions H-Anim content uses (SFRotation axis–angle, HAnimMotion's Z-X-Y Euler
angles). Imports nothing from vhdsl (the back ends and the importers both read it).
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

DATA = Path(__file__).resolve().parent / "names.json"
KINDS = ("joint", "segment")


@lru_cache(maxsize=None)
def _table() -> dict:
    """{kind: (2.0 -> 2006, 2006 -> 2.0)}, both dicts in the table's order."""
    data = json.loads(DATA.read_text(encoding="utf-8"))
    out = {}
    for kind in KINDS:
        rows = data[kind + "s"]
        out[kind] = ({new: old for new, old in rows}, {old: new for new, old in rows})
    return out


def name_2006(kind: str, name: str) -> str | None:
    """The ISO/IEC 19774:2006 name of the ``kind`` called ``name`` (a 2.0 name or
    already a 2006 one), or None when 2006 has no such joint or segment."""
    to_old, to_new = _table()[kind]
    if name in to_old:
        return to_old[name]
    return name if name in to_new else None


def name_2_0(kind: str, name: str) -> str | None:
    """The HAnim 2.0 name of the ``kind`` called ``name`` (a 2006 / H-Anim 1.1 name or
    already a 2.0 one that 2006 also has), or None when ``name`` is in neither column."""
    to_old, to_new = _table()[kind]
    if name in to_new:
        return to_new[name]
    return name if name in to_old else None


def names_2006(kind: str) -> tuple[str, ...]:
    """Every 19774:2006 name of ``kind``, in the standard's order."""
    return tuple(_table()[kind][1])


__all__ = ["KINDS", "name_2006", "name_2_0", "names_2006"]
