"""Documentation of the codes the parser and the semantic stage emit.

The lint rules (:mod:`vhdsl.rules`) document themselves in their docstrings; the
syntax, structure, motion and tool codes of :mod:`vhdsl.diagnostics.codes` are
emitted from inside the front end, so their documentation lives here, in the same
four sections (What it does / Why / Example / Fix), and ``docs/rules.md`` is
generated from both (``python -m vhdsl.rules.docs``). Every code in the table has an
entry; a test checks it.
"""

from __future__ import annotations

EXPLANATIONS: dict[str, str] = {
    # ------------------------------------------------------------------ syntax
    "VH001": """
## What it does
Reports a token that the grammar does not allow at that point, and lists what could stand there.
## Why
The file is not a .vh module until it parses; nothing after the first syntax error is checked.
## Example
```vh
skeleton S {
    joint hip of pelvis { dof rx [-120 deg 30 deg] }
}
```
## Fix
Write what the message expects — here the comma between the limits: `[-120 deg, 30 deg]`.
""",
    "VH002": """
## What it does
Reports a character that starts no token of the language (e.g. `@`, `#`, a typographic quote).
## Why
The lexer cannot go on; such characters usually come from pasting text from elsewhere.
## Example
```vh
skeleton S { joint pelvis root { at (0, 0.9, 0) m } }  # a shell comment
```
## Fix
Remove the character; comments are `// ...` or `/* ... */`.
""",
    "VH003": """
## What it does
Reports a file that ends inside a construct, and names the block that is still open.
## Why
A missing `}` or `)` would otherwise swallow the rest of the file silently.
## Example
```vh
skeleton S {
    joint pelvis root { at (0, 0.9, 0) m
```
## Fix
Close the block the message names.
""",
    "VH004": """
## What it does
Reports a block comment, a string or a frame table `{| ... |}` that is never closed.
## Why
Everything after the opening would be taken as part of it.
## Example
```vh
/* the humanoid
skeleton S { joint pelvis root {} }
```
## Fix
Close it with `*/`, `"` or `|}`.
""",
    "VH005": """
## What it does
Reports a file that is not valid UTF-8, pointing at the first invalid byte.
## Why
.vh files are UTF-8; names and spans are computed on the decoded text.
## Example
A file saved as Latin-1 with `// Gelenkwinkel für das Knie` in a comment.
## Fix
Save the file as UTF-8.
""",
    "VH006": """
## What it does
Reports a frame table that holds something other than numbers.
## Why
Frame tables are read as a plain numeric matrix; units are given once per channel.
## Example
```vh
frames {| 0 deg 10 deg |}
```
## Fix
Write bare numbers in the table and give the unit in `channels`.
""",
    # ------------------------------------------------------------------ structure
    "VH007": """
## What it does
Reports an expression that nests more than 100 levels deep: a chain of more than 100
operators and signs, such as `1 mm + 1 mm + …` with 101 terms or 101 unary minus signs.
## Why
Every stage that reads an expression (units, the formatter, `vhc parse`) walks it once
per level; the limit keeps each of them bounded, so no input can make vhc fail.
## Example
```vh
at (1 mm + 1 mm + 1 mm + … + 1 mm, 0, 0) m   // 150 terms
```
## Fix
Split the expression, for example into skeleton parameters, or write its value.
""",
    "VH101": """
## What it does
Reports a name that is not declared: a parent joint, a skeleton, a joint or DOF in a key, a segment in `at end of`, a parameter.
## Why
An unresolved name leaves the model incomplete; the message suggests the closest declared name.
## Example
```vh
joint l_knee of l_hp { at end  dof rx }
```
## Fix
Use the declared name (`did you mean` names it), or declare it.
""",
    "VH102": """
## What it does
Reports a name declared twice in one scope: joints, segments and sites of a skeleton share one namespace; skeletons and motions of a module another.
## Why
Every joint, segment and site becomes a DEF name in the emitted VRML/X3D, where names must be unique.
## Example
```vh
joint knee of hip { segment knee { length 0.4 m } }
```
## Fix
Rename one of them (the label points at the first declaration).
""",
    "VH103": """
## What it does
Reports a skeleton without a root joint (or without any joint).
## Why
Forward kinematics starts at the root; a skeleton without one cannot be posed.
## Example
```vh
skeleton S { joint hip of pelvis { dof rx } }
```
## Fix
Mark one joint as the root: `joint pelvis root { dof tx, ty, tz, rx, ry, rz }`.
""",
    "VH104": """
## What it does
Reports a skeleton with more than one root joint.
## Why
A skeleton is one tree; two roots would be two unconnected bodies.
## Example
```vh
skeleton S { joint pelvis root {}  joint chest root {} }
```
## Fix
Give the second root a parent with `of`.
""",
    "VH105": """
## What it does
Reports joints whose parents form a cycle, naming every joint in it.
## Why
A cycle has no root to start forward kinematics from.
## Example
```vh
joint a of b {}
joint b of a {}
```
## Fix
Break the cycle so that every joint leads to the root through its parents.
""",
    "VH106": """
## What it does
Reports a property given twice (e.g. two `length`s in one segment, `at` and `dh` on one joint, `orient` with `dh`).
## Why
Only one value can hold; silently taking the first or the last hides a mistake.
## Example
```vh
segment l_thigh { length 0.211 H  length 0.245 H }
```
## Fix
Keep one of them.
""",
    "VH107": """
## What it does
Reports the same DOF declared twice on one joint.
## Why
A joint has at most one DOF per axis and kind; two `rx` would be ambiguous in keys.
## Example
```vh
joint l_knee of l_hip { dof rx, rx [0 deg, 135 deg] }
```
## Fix
Remove one of them.
""",
    "VH108": """
## What it does
Reports a joint whose rest offset cannot be found: `at end` when the parent has no segment or several, or an `at end` on the root.
## Why
Without an offset the joint has no place in the rest pose.
## Example
```vh
joint l_knee of l_hip { dof rx }    // l_hip has no segment
```
## Fix
Give the offset as a vector, `at end of SEGMENT`, or add a segment to the parent.
""",
    "VH109": """
## What it does
Reports a `mirror` that cannot rename a joint, segment or site because its name has no `l_`/`r_` prefix, or that mirrors the root.
## Why
Mirroring renames `l_` to `r_` (and back); without a prefix the copy would clash with the original.
## Example
```vh
joint hip of pelvis { segment thigh { length 0.211 H } }
mirror hip
```
## Fix
Rename the subtree with side prefixes (`l_hip`, `l_thigh`).
""",
    "VH110": """
## What it does
Reports a bare number where a unit is required (lengths, angles, masses, times).
## Why
`0.4` could be metres or a fraction of the height; the language never guesses a unit.
## Example
```vh
segment l_thigh { length 0.4 }
```
## Fix
Write the unit: `length 0.4 m` or `length 0.211 H`.
""",
    "VH111": """
## What it does
Reports a quantity of the wrong kind, e.g. a length where an angle is expected.
## Why
A unit mistake changes the value by orders of magnitude.
## Example
```vh
dof rx [-120 cm, 30 deg]
```
## Fix
Use a unit of the kind the message names.
""",
    "VH112": """
## What it does
Reports a value outside what the property allows: a non-positive length, mass or duration, a COM fraction outside [0, 1], a zero direction, limits written upper-first.
## Why
Such values make the model physically meaningless.
## Example
```vh
segment l_thigh { length 0.211 H  com 1.4 }
```
## Fix
Give a value in the allowed range (the message names it).
""",
    "VH113": """
## What it does
Reports a `use` that names no module or file.
## Why
The skeletons the file relies on would be missing.
## Example
```vh
use humanid
```
## Fix
Use a module from $VHPATH or the stdlib (`did you mean` names it), or a path relative to the file.
""",
    "VH114": """
## What it does
Reports modules that use each other, with the chain.
## Why
A cycle of imports has no order in which the modules can be checked.
## Example
`a.vh` has `use "./b.vh"` and `b.vh` has `use "./a.vh"`.
## Fix
Move the shared declarations into a third module that both use.
""",
    "VH115": """
## What it does
Reports a DOF that the joint does not declare, in a key or a channel.
## Why
A value for a DOF that does not exist would be dropped silently.
## Example
```vh
key 0 s { l_knee.rz = 10 deg }     // l_knee declares only rx
```
## Fix
Use one of the joint's DOFs (the message lists them), or declare the DOF.
""",
    # ------------------------------------------------------------------ motion
    "VH116": """
## What it does
Reports a `use` that makes a chain of more than 100 modules, each using the next.
## Why
Loading follows a chain of `use` one module inside the other; the limit keeps that
bounded. Real module graphs are wide, not 100 deep.
## Example
```vh
use "./m101.vh"   // in m100.vh, itself used by m99.vh, … used by main.vh
```
## Fix
Let one module use several others instead of chaining them.
""",
    "VH117": """
## What it does
Reports a joint that lies more than 1,000 joints below the root of its skeleton.
## Why
The back ends write the joint tree as nested nodes (VRML, X3D, MJCF), one level per
joint; the limit bounds what they must nest. A human skeleton is a few dozen deep.
## Example
```vh
joint j1001 of j1000 { at (0, 0.01, 0) m }   // the 1,001st joint of one chain
```
## Fix
Shorten the chain, or split the figure into several skeletons.
""",
    "VH118": """
## What it does
Reports a `use` whose quoted path does not end in `.vh`.
## Why
Only .vh modules can be used; refusing other names before reading them means no other
file's content is ever read, parsed or shown in a diagnostic (`use "../../etc/passwd"`).
## Example
```vh
use "./limbs"
```
## Fix
Name the module's file with its extension: `use "./limbs.vh"`.
""",
    "VH119": """
## What it does
Reports a relative `use` that resolves outside the project: the folder of the nearest
`pyproject.toml`, `vhc.toml` or `.git` above the file that uses it (without one, the
folder of the file the command was given).
## Why
A module should not reach out of its repository by `../..`; what a build reads stays
inside what is checked in.
## Example
```vh
use "../../other_project/arms.vh"
```
## Fix
Put the other folder on `VHPATH` and `use` the module by name, or give an absolute path.
""",
    "VH401": """
## What it does
Reports one DOF set twice in one key (or two channels for the same DOF).
## Why
Only one value can hold at one time.
## Example
```vh
key 0 s { l_knee.rx = 10 deg; l_knee.rx = 20 deg }
```
## Fix
Keep one assignment.
""",
    "VH402": """
## What it does
Reports a key earlier than the key before it.
## Why
Keys are written in time order; a key out of order is usually a typo in its time, and reordering silently would hide it.
## Example
```vh
key 1 s { l_knee.rx = 10 deg }
key 0.5 s { l_knee.rx = 20 deg }
```
## Fix
Put the keys in time order, or correct the time.
""",
    "VH403": """
## What it does
Reports a key before 0 or after the motion's duration.
## Why
The key would never be played.
## Example
```vh
motion m of Humanoid { duration 1 s  key 1.5 s { l_knee.rx = 10 deg } }
```
## Fix
Move the key inside [0, duration], or lengthen the duration.
""",
    "VH404": """
## What it does
Reports a key or frame value outside its DOF's declared limits, pointing at the value.
## Why
A keyframe that bends a knee backwards (or past any declared limit) produces a pose the skeleton itself declares impossible; shipped motions that violate their own joint ranges go unnoticed otherwise.
## Example
```vh
// l_knee: dof rx [0 deg, 135 deg]
key 0.5 s { l_knee.rx = -20 deg }
```
## Fix
Bring the value inside the limits, or widen the limits if the skeleton was wrong.
""",
    "VH405": """
## What it does
Reports a motion whose duration cannot be known: key times in % or cycles without a `duration`.
## Why
Relative key times need a cycle length to become seconds.
## Example
```vh
motion m of Humanoid { key 50 % { l_knee.rx = 10 deg } }
```
## Fix
Add `duration 1.1 s`.
""",
    "VH406": """
## What it does
Reports a motion with both keys and frames.
## Why
The two forms cannot be combined into one time line unambiguously.
## Example
```vh
motion m of Humanoid { key 0 s { l_knee.rx = 0 deg }  rate 30 Hz  channels l_knee.rx deg  frames {| 0 |} }
```
## Fix
Split it into two motions, or convert one form to the other.
""",
    "VH407": """
## What it does
Reports a frame row with the wrong number of values for the declared channels.
## Why
A short or long row shifts every value after it into the wrong channel.
## Example
```vh
channels l_knee.rx deg, l_hip.rx deg
frames {| 0 0
          10 |}
```
## Fix
Give every row one value per channel.
""",
    "VH408": """
## What it does
Reports frames without a `rate` or without `channels`.
## Why
Without them the numbers have no times or no DOFs.
## Example
```vh
motion m of Humanoid { frames {| 0 10 |} }
```
## Fix
Add `rate 30 Hz` and `channels ...`.
""",
    "VH409": """
## What it does
Reports a motion with no keys and no frames (or an empty frame table).
## Why
An empty motion is almost always unfinished work.
## Example
```vh
motion idle of Humanoid { duration 1 s }
```
## Fix
Add keys or frames, or remove the motion.
""",
    # ------------------------------------------------------------------ motion algebra
    "VH450": """
## What it does
Reports a name in a `from` expression that is no motion of this module or of a module it uses.
## Why
A composed motion is made of other motions; an unknown name is usually a typo or a missing `use`.
## Example
```vh
motion stroll of Humanoid { from wlak repeat 2 }
```
## Fix
Spell the motion's name as declared (the hint suggests the nearest), or `use` the module that declares it.
""",
    "VH451": """
## What it does
Reports composed motions that are made of each other, directly or through others (`a` from `b`, `b` from `a`).
## Why
Such a motion has no definition: evaluating it would never end.
## Example
```vh
motion a of Humanoid { from b }
motion b of Humanoid { from a speed 2 }
```
## Fix
Make one of them from written motions (keys or frames) only.
""",
    "VH452": """
## What it does
Reports a motion of another skeleton in a composition — a blend, a sequence, a mask, any operation — or composed into a motion declared `of` another skeleton.
## Why
DOFs are matched by position in the skeleton; mixing skeletons would pair unrelated joints.
## Example
```vh
motion mix of Humanoid { from blend(walk, hop_of_tiny) }
```
## Fix
Compose motions of one skeleton; retarget the other motion first.
""",
    "VH453": """
## What it does
Reports keys, frames, `duration`, `loop`/`once` or `interpolate` in a motion made with `from`.
## Why
A composed motion's timing follows from its expression (`then` adds the durations, `speed` divides them, ...); a second, written timing would contradict it.
## Example
```vh
motion m of Humanoid { from walk repeat 2; duration 3 s }
```
## Fix
Remove the setting and say it in the expression (`speed`, `trim`, `repeat`), or put the keys into a motion of their own and compose it.
""",
    "VH454": """
## What it does
Reports a crossfade that is negative or longer than either clip of the sequence.
## Why
During the crossfade both clips play; it cannot start before the first clip starts or outlast the second.
## Example
```vh
motion m of Humanoid { from bow then walk crossfade 3 s }   // walk lasts 1.1 s
```
## Fix
Use a crossfade no longer than the shorter clip.
""",
    "VH455": """
## What it does
Reports a repeat count that is not a whole number of at least 1, or the repeat of a motion that lasts 0 s.
## Why
A repeat plays whole cycles; a fraction of a cycle is a `trim`.
## Example
```vh
motion m of Humanoid { from walk repeat 2.5 }
```
## Fix
Give a whole number (`repeat 2`), and `trim` for the part of a cycle: `(walk repeat 3) trim 0 s to 2.75 s`.
""",
    "VH456": """
## What it does
Reports a trim whose start is not before its end or lies outside the motion (only a loop may be trimmed past its end), and a motion that does not loop offset to start earlier.
## Why
There is no motion outside [0, duration] of a motion that plays once, so the warp would be empty or undefined.
## Example
```vh
motion m of Humanoid { from bow trim 1 s to 3 s }   // bow lasts 1.5 s
```
## Fix
Keep the interval inside the motion, or trim a loop; use `trim` instead of a negative `offset`.
""",
    "VH457": """
## What it does
Reports a speed factor that is not above 0 and a blend weight below 0.
## Why
Speed 0 stops time and a negative speed is `reverse`; a blend weight is a share of the mix.
## Example
```vh
motion m of Humanoid { from walk speed 0 }
```
## Fix
Use a positive factor (`speed 50 %` for half speed, `reverse` for backwards) and weights of 0 or more.
""",
    "VH458": """
## What it does
Reports a sequence or repeat that carries the root over when the root cannot express it, and a `stride` with a vertical component.
## Why
Carrying over moves the root horizontally (and turns it about the vertical): its translation DOFs must come before its rotations and move it along x and z, and for the heading its rotations must turn it about +Y. A stride is a step over the floor.
## Example
```vh
skeleton Arm { joint base root { dof rz } joint hand of base { at (0, 0.3, 0) m; dof rx } }
motion lift of Arm { key 0 s { hand.rx = 0 deg } key 1 s { hand.rx = 40 deg } }
motion twice of Arm { from lift then lift }
```
## Fix
Write `carry position` or `carry none`, or give the root translation DOFs before its rotation DOFs; make the stride horizontal (`stride (0, 0, 1.3) m`).
""",
    "VH459": """
## What it does
Reports `mirror` on a skeleton with a joint on the midline (in no `mirror` pair) whose DOF axis is neither along nor across the mirror plane x = 0.
## Why
Such a rotation has no mirror image among the joint's own DOFs, so the mirrored motion cannot be written in them.
## Example
```vh
skeleton Arm { joint base root { dof tx, tz, ry } joint hand of base { at (0, 0.3, 0) m; orient (0, 0, 1) 30 deg; dof rx } }
motion lift of Arm { key 0 s { hand.rx = 0 deg } key 1 s { hand.rx = 40 deg } }
motion other of Arm { from mirror lift }
```
## Fix
Build left and right sides with `mirror` and keep midline joints' axes along x, y or z.
""",
    "VH460": """
## What it does
Reports blend weight keys that are not in increasing time, and blend weights that are all 0 at some time.
## Why
Weights are normalised at every time: with all of them 0 there is nothing to mix.
## Example
```vh
motion m of Humanoid { from blend(walk { 0 s = 1, 1 s = 0 }, run { 0 s = 0, 1 s = 0 }) }
```
## Fix
Keep some weight above 0 at every time, and write weight keys in increasing time.
""",
    # ------------------------------------------------------------------ formats
    "VH720": """
## What it does
Warns, when compiling to MJCF (`--target mjcf`), that a body's principal moments of
inertia (its segments' combined inertia about their centre of mass) were not all
positive or did not satisfy A + B ≥ C, and says what was written instead: each moment
at least 1e-6 kg·m² per kg of the body's mass, and the smallest raised until A + B ≥ C,
about the same principal axes.
## Why
MuJoCo refuses such a model. A segment whose radius of gyration about its proximal end
is not larger than its centre-of-mass offset has a zero or negative moment about its
centre of mass — not a rigid body.
## Example
`vhc compile walk.vh -o walk.xml --target mjcf` with the seed's upper arm (radius of
gyration 0.542 of the length about the shoulder, centre of mass at 0.5506: the data
gives it no moment about its centre of mass): moments (0, 0, 0) kg·m² are written as
(1.96e-06, 1.96e-06, 1.96e-06).
## Fix
Give the segment a `gyration` at least its centre-of-mass fraction (or data from a
table that has one), or accept the raised moments: the masses and centres of mass, and
so the kinematics and the centre of mass, are unchanged.
""",
    # ------------------------------------------------------------------ tool
    "VH630": """
## What it does
Reports an X3D XML file (`.x3d`) that is not well-formed XML, at the first place the XML parser stops.
## Why
vhc reads X3D XML with a strict XML parser; nothing can be imported from a file that does not parse.
## Example
`<HAnimJoint name='r'><oops></HAnimJoint>`
## Fix
Close or fix the tag the message points at.
""",
    "VH631": """
## What it does
Reports a `USE` that names no node `DEF`ined in the file.
## Why
A USE can only repeat a node defined before; the joint or segment it stands for is unknown.
## Example
`<HAnimJoint USE='hanim_l_hip'/>` with no `DEF='hanim_l_hip'`
## Fix
DEF the node where it is first written, or correct the name.
""",
    "VH632": """
## What it does
Reports an X3D file with no `HAnimHumanoid`.
## Why
The H-Anim importer reads H-Anim figures: a humanoid with its joint tree; other X3D scenes have no skeleton to import.
## Example
`<X3D><Scene><Transform/></Scene></X3D>`
## Fix
Import a file with an HAnimHumanoid, or author the skeleton in .vh.
""",
    "VH633": """
## What it does
Reports an `HAnimHumanoid` whose `skeleton` field holds no `HAnimJoint`.
## Why
The root joint of the figure goes in the humanoid's `skeleton` field (containerField='skeleton'); without it there is no tree.
## Example
`<HAnimHumanoid name='h'/>`
## Fix
Put the root HAnimJoint inside the humanoid with containerField='skeleton'.
""",
    "VH640": """
## What it does
Lists, once per import, what the H-Anim file holds that the .vh module does not: geometry, skins, sensors, other ROUTEs, moments of inertia, nodes outside the humanoid, a jump at a loop's wrap.
## Why
An import never drops anything silently; the skeleton and its motions are imported, the rest of the scene stays in the X3D file.
## Example
Importing JinLOA4.x3d notes its 83 sensor ROUTEs and the geometry under its segments.
## Fix
Nothing, unless the module needs what is listed; keep the X3D file for the scene.
""",
    "VH740": """
## What it does
Notes, when compiling with `--x3d-version 3.3`, the joints and segments whose names ISO/IEC 19774:2006 (the H-Anim of X3D 3.3) does not define.
## Why
The X3D 3.3 schema allows only the standard's names in an `HAnimJoint`'s or `HAnimSegment`'s `name` (`HumanoidRoot`, `l_ankle`, `l_hand`, ...). vhc writes the 2006 name of every HAnim 2.0 name it knows and leaves `name` out for the others, keeping the .vh name in a `MetadataString` named `vhdsl_name`; a 3.3 browser still animates them (ROUTEs use the DEF names), but a tool that finds joints by name will not see them.
## Example
`vhc compile arm.vh -o arm.x3d --x3d-version 3.3` where `arm.vh` has `joint base root { ... }`.
## Fix
Nothing, if the figure is not an H-Anim humanoid; otherwise name the joints and segments as HAnim 2.0 does (`l_talocrural`, `l_carpal`, ...), or write X3D 4.0 (the default), which keeps every name.
""",
    "VH901": """
## What it does
Reports a file or folder that could not be read or written.
## Why
vhc cannot check what it cannot read; with no file at all the exit status is 2.
## Example
`vhc lint missing.vh`
## Fix
Check the path and its permissions.
""",
    "VH902": """
## What it does
Reports a bug in vhc itself.
## Why
An internal error must never pass as "no problems"; the exit status is 2.
## Example
Any input that makes vhc raise an unexpected exception.
## Fix
Report it with the input that caused it (set `VHC_DEBUG=1` for a traceback).
""",
    "VH920": """
## What it does
Reports, in the language server, a configuration file that cannot be used: a
`vhc.toml` or a `pyproject.toml` that is not valid TOML, or a `[tool.vhc]` table with
an unknown key or a bad value. `vhc lint` stops with exit status 2 on the same file.
## Why
Falling back to the defaults silently would show findings the project turned off (or
hide ones it turned on) with no hint why.
## Example
A `pyproject.toml` beside the file with `[tool.vhc]` and `select = "VH2` (an unclosed string).
## Fix
Correct the file the message names; the lint findings come back once it parses.
""",
    "VH940": """
## What it does
Reports that `vhc plot` or `vhc render` needs a package that is an optional extra
(matplotlib, or Pillow for a `.gif`) and it is not installed.
## Why
The core compiler stays small; pictures are an extra. The exit status is 2 and nothing is written.
## Example
`vhc plot examples/walk.vh -o walk.png` without matplotlib installed.
## Fix
`pip install "vhdsl[plot]"`.
""",
    "VH941": """
## What it does
Reports that `vhc view` cannot find the X_ITE browser files it serves to the page.
## Why
The page plays the compiled X3D in X_ITE, served from this machine; nothing is fetched
from the internet at run time, so X_ITE must be installed once with npm.
## Example
`vhc view examples/walk.vh` before the viewer's assets were installed.
## Fix
Run `bash vhdsl/viewer/install.sh` (npm ci of the pinned X_ITE), or point `VHC_XITE_DIR`
at the `dist` folder of an installed `x_ite` package.
""",
    "VH942": """
## What it does
Reports that `vhc render -o out.mp4` found no video writer (ffmpeg) for matplotlib.
## Why
An `.mp4` needs an encoder that vhc does not ship; `.gif` needs only Pillow.
## Example
`vhc render examples/walk.vh -o walk.mp4` on a machine without ffmpeg.
## Fix
Write a `.gif` instead, or install ffmpeg.
""",
}

from vhdsl.diagnostics.explanations_bvh import EXPLANATIONS_BVH  # noqa: E402  (VH6xx, VH7xx)

EXPLANATIONS.update(EXPLANATIONS_BVH)
from vhdsl.diagnostics.explanations_hanim import EXPLANATIONS_HANIM  # noqa: E402  (VH634-VH639)

EXPLANATIONS.update(EXPLANATIONS_HANIM)
