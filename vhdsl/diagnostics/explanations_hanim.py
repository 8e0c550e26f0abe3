"""Documentation of the H-Anim import codes of the classic encoding, field values and
gzip (VH634-VH639), in the four sections of :mod:`vhdsl.diagnostics.explanations`,
which merges them."""

from __future__ import annotations

EXPLANATIONS_HANIM: dict[str, str] = {
    "VH634": """
## What it does
Reports a VRML97 (`.wrl`) or X3D classic (`.x3dv`) file with something its syntax does not allow at that point: a node without its `{`, a list without its `]`, a field with no value, a file cut short.
## Why
The importer reads what the file says or says why it cannot; it never guesses where a broken node ends.
## Example
```text
DEF hanim_l_knee Joint { name "l_knee" center 0.1 0.5
```
## Fix
Close every `{` with `}` and every `[` with `]`; give every field a value.
""",
    "VH635": """
## What it does
Reports a string (`"..."`) that runs to the end of the file.
## Why
Everything after an open quote would be read as the string; the file cannot be read past it.
## Example
`name "l_knee`
## Fix
Close the string with `"` (a quote inside a string is written `\\"`).
""",
    "VH636": """
## What it does
Reports a `#VRML V1.0` file (or another version than VRML97's `V2.0`).
## Why
H-Anim exists from VRML97 on; VRML 1.0 has another syntax and no PROTOs.
## Example
`#VRML V1.0 ascii`
## Fix
Convert the file to VRML97 or X3D first (view3dscene can).
""",
    "VH637": """
## What it does
Reports an H-Anim field (a joint's `center`, a TimeSensor's `cycleInterval`, ...) whose value is not the numbers its X3D type needs: text, a NaN or infinity, the wrong count, a cycle that is not positive.
## Why
The skeleton is built from these numbers; a wrong one would give a wrong figure silently.
## Example
`<HAnimJoint name='l_knee' center='0.1 0.5'/>` (an SFVec3f has three numbers)
## Fix
Write the field as its type says: three numbers for a position, four for a rotation (axis and angle), one for a mass.
""",
    "VH638": """
## What it does
Reports a gzipped figure (`.wrl.gz`, `.x3dz`, or a `.wrl` that starts with gzip's bytes) that does not expand, or expands beyond 1 GiB.
## Why
A cut or damaged archive has no figure to read, and an archive that expands without end (a "zip bomb") must not fill the memory.
## Example
`head -c 1000 figure.wrl.gz > cut.wrl.gz; vhc import cut.wrl.gz`
## Fix
Copy the file again; expand a really huge one yourself.
""",
    "VH639": """
## What it does
Reports nodes nested more than 200 deep in a classic-encoding file.
## Why
An H-Anim figure nests its joints a few dozen deep; a deeper file is not a figure, and reading it would only exhaust the reader.
## Example
A generated file of `Group { children Group { children ... } }` 10,000 deep.
## Fix
Import an H-Anim figure.
""",
}
