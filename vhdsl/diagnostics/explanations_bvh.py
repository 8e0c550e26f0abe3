"""Documentation of the BVH import (VH6xx) and export (VH7xx) codes, in the four
sections of :mod:`vhdsl.diagnostics.explanations`, which merges them."""

from __future__ import annotations

EXPLANATIONS_BVH: dict[str, str] = {
    "VH601": """
## What it does
Reports a BVH hierarchy that has something other than what BVH allows at that point: a keyword where a number belongs, `OFFSET` missing, a second `ROOT`, text after the hierarchy.
## Why
The importer is strict: it reads what the file says or says why it cannot, and never guesses.
## Example
```text
ROOT Hips
{
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
```
## Fix
Give every joint its `OFFSET x y z` before its `CHANNELS`, as the BVH format requires.
""",
    "VH602": """
## What it does
Reports a `{` without its `}` (or a `}` too many) in the HIERARCHY section.
## Why
The braces are the joint tree; with one missing, every joint after it would hang from the wrong parent.
## Example
A file that reaches `MOTION` with a joint still open.
## Fix
Close every joint's and End Site's block with `}` before `MOTION`.
""",
    "VH603": """
## What it does
Reports a channel name that is not one of `Xposition Yposition Zposition Xrotation Yrotation Zrotation`.
## Why
Each channel becomes a DOF (`tx` ... `rz`); an unknown name has no meaning to give it.
## Example
`CHANNELS 3 Zrotation Xrotation Wrotation`
## Fix
Use one of the six names (case does not matter).
""",
    "VH604": """
## What it does
Reports a `CHANNELS n` line that lists a different number of names than `n`.
## Why
The count fixes how many values each frame row holds per joint; a mismatch shifts every column after it.
## Example
`CHANNELS 3 Zrotation Xrotation`
## Fix
Make the count equal to the names listed.
""",
    "VH605": """
## What it does
Reports a BVH file that ends without its `MOTION` section (or without `Frames:` in it).
## Why
A BVH file is a hierarchy and its motion; without `MOTION` it is cut short.
## Example
A file whose last line is the root's closing `}`.
## Fix
Add `MOTION`, `Frames: N`, `Frame Time: T` and the rows, or re-export the file.
""",
    "VH606": """
## What it does
Reports a `Frames:` count that differs from the number of rows that follow. `--lenient` turns it into a warning and reads every row there is.
## Why
Other readers trust the header and silently drop or pad rows; vhc reads neither more nor less than the file holds without saying so.
## Example
`Frames: 3069` followed by 3,070 rows (a real test file).
## Fix
Correct the header to the number of rows, or import with `--lenient`.
""",
    "VH607": """
## What it does
Reports a frame row with more or fewer values than the hierarchy's channels.
## Why
Each row holds one value per channel, in the order the hierarchy declares them.
## Example
A row of 68 values in a file whose joints declare 69 channels.
## Fix
Repair or drop the row; check the `CHANNELS` counts.
""",
    "VH608": """
## What it does
Reports a value in an `OFFSET`, the frame count, the frame time or a frame row that is not a finite decimal number.
## Why
`nan`, `inf`, `1.#IND` and stray words have no position or angle to give.
## Example
`0.0 12.5 nan`
## Fix
Replace it with a number.
""",
    "VH609": """
## What it does
Reports a `Frame Time:` that is zero, negative or missing.
## Why
The frame time gives the motion's rate (1 / frame time); it must be a positive number of seconds.
## Example
`Frame Time: 0`
## Fix
Write the seconds between two frames, e.g. `Frame Time: 0.0083333` for 120 fps.
""",
    "VH610": """
## What it does
Warns when the figure's rest pose is under 0.5 m or over 3 m tall in the unit chosen for the file.
## Why
BVH has no unit. Most files are in centimetres, some in metres, millimetres or inches; a wrong choice scales the figure by 100 or more, which this is the usual sign of.
## Example
`vhc import walk.bvh --unit m` on a file in centimetres: a figure 170 m tall.
## Fix
Import with the `--unit` the hint suggests.
""",
    "VH611": """
## What it does
Reports a joint that lists one channel twice.
## Why
Each channel is a DOF of the joint, and a joint has each DOF at most once.
## Example
`CHANNELS 3 Zrotation Xrotation Zrotation`
## Fix
Remove the repeated channel (and its column of every row).
""",
    "VH612": """
## What it does
Reports a file that does not start with `HIERARCHY` followed by a `ROOT`.
## Why
Every BVH file opens with its hierarchy; anything else is not BVH.
## Example
An empty file, or a .bvh that is really another format.
## Fix
Check that the file is a BVH file.
""",
    "VH613": """
## What it does
Warns that a BVH file holds a single frame (a pose); the import writes it twice, one frame time apart.
## Why
A vhdsl motion lasts some time, and a frame table needs two rows; saying so keeps the extra row from being a silent change.
## Example
A T-pose file with `Frames: 1`.
## Fix
Nothing, if the pose is what you want; export writes the two frames.
""",
    "VH614": """
## What it does
Refuses an import option of `vhdsl.load` / `vhdsl.check` that is not one of its choices: a `unit` other than `"cm"`, `"mm"`, `"m"` or `"in"`, or a `lenient` that is not `True` or `False`.
## Why
BVH has no unit, so the unit chosen scales the whole figure; a misspelt one must not fall back to centimetres silently. The command line refuses the same values (`--unit`).
## Example
`vhdsl.load("capture.bvh", unit="meters")`
## Fix
Write one of the units listed: `unit="m"`.
""",
    "VH701": """
## What it does
Notes, once per compile to BVH, what the BVH file leaves out of the vhdsl model.
## Why
BVH holds a joint tree, offsets, channels and frames: limits, segments and their masses, sites other than one End Site per leaf, the interpolation and the loop flag have no place in it.
## Example
`vhc compile examples/walk.vh -o walk.bvh`
## Fix
Nothing to fix; keep the .vh as the source and treat the BVH as an export.
""",
    "VH702": """
## What it does
Warns when a joint cannot be written as BVH channels exactly: a DOF about a general axis, a translation after a rotation, or a rest rotation below a joint that moves.
## Why
BVH channels are rotations about the joint's own x, y, z axes and translations, with no rest rotation; anything else has to be baked into the frames.
## Example
A skeleton with `orient (0, 0, 1) 90 deg` on an elbow.
## Fix
The frames are baked so that the joint positions agree; check the joints it names if their local angles matter to you.
""",
    "VH703": """
## What it does
Reports a compile to BVH of a file that has no skeleton.
## Why
A BVH file is a skeleton and its motion.
## Example
`vhc compile motions_only.vh -o x.bvh`
## Fix
Compile a file that declares or uses a skeleton.
""",
}
