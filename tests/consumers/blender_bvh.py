"""Run inside Blender (``blender -b --factory-startup --python blender_bvh.py -- OUT.json
FILE::F1,F2,... ...``): import each BVH file with Blender's own importer and write, per file
and per frame, the world position of every bone's head (= the BVH joint) as JSON.

One Blender process for every file: starting Blender costs seconds. Debian's Blender
3.4 opens BVH files with mode 'rU', an error on Python 3.11; the wrapper below drops
the 'U'. Blender turns BVH's Y-up into its Z-up ((x, y, z) -> (x, -z, y)); the numbers
are written as Blender has them and the test turns them back.
"""

import builtins
import json
import sys

import bpy

_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u

argv = sys.argv[sys.argv.index("--") + 1 :]
out_path, jobs = argv[0], [a.rsplit("::", 1) for a in argv[1:]]
result = {}
for path, frame_list in jobs:
    frames = [int(f) for f in frame_list.split(",")]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=path, rotate_mode="NATIVE", global_scale=1.0, use_fps_scale=False, update_scene_duration=True)
    armature = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
    per_frame = {}
    for frame in frames:
        bpy.context.scene.frame_set(frame + 1)  # Blender's frame 1 is the first BVH frame
        per_frame[str(frame)] = {bone.name: list(armature.matrix_world @ bone.head) for bone in armature.pose.bones}
    result[path] = per_frame
with _open(out_path, "w") as out:
    json.dump(result, out)
