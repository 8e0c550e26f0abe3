"""Import glTF files with Blender's own glTF importer and read joint world positions.

Run by Blender (``harness.blender_gltf``), many files per start:

    blender -b --factory-startup --python blender_gltf.py -- LIST.json OUT.json

LIST = ``[{"file": path, "joints": [names], "samples": [{"animation": name,
"times": [s, ...]}]}]``. OUT gets one result per entry::

    {"file", "error": None | "...", "animations": [track names], "fps": scene fps,
     "rest": {joint: [x, y, z]},
     "samples": [{"animation", "frames": [{"time", "joints": {joint: [x, y, z]}}]}]}

Positions are in glTF's frame (+Y up): Blender's importer turns glTF (x, y, z) into
its Z-up (x, −z, y), and this script turns them back. A joint is a bone of the
imported armature (the world position of its head) or, when the file has no skin, an
object of that name. Each glTF animation becomes an NLA track of that name holding one
action per object; to play one, its strips' actions are made the active actions and
the NLA is switched off, from the rest pose (a bone the action does not animate
would keep the pose the previous one left). Blender puts a key at frame = t × scene fps (the importer
sets no offset), so a time t is frame t × fps, with the fraction as a subframe.

Debian's Blender 3.4 quirk: its glTF importer uses ``numpy.bool``, which numpy ≥ 1.24
removed; it is set back to ``bool`` first.
"""

import json
import sys
import traceback

import numpy

if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402  (Blender's own module, only inside Blender)


def _to_gltf(v):
    return [float(v[0]), float(v[2]), float(-v[1])]


def _positions(names):
    """{joint: glTF-frame world position} of the named bones (or objects)."""
    out = {}
    bones = {}
    for obj in bpy.data.objects:
        if obj.type == "ARMATURE":
            for bone in obj.pose.bones:
                bones[bone.name] = (obj, bone)
    for name in names:
        if name in bones:
            obj, bone = bones[name]
            out[name] = _to_gltf(obj.matrix_world @ bone.head)
        elif name in bpy.data.objects:
            out[name] = _to_gltf(bpy.data.objects[name].matrix_world.translation)
    return out


def _tracks():
    """{track name: [(object, action)]} of every object's NLA tracks."""
    out = {}
    for obj in bpy.data.objects:
        data = obj.animation_data
        if data is None:
            continue
        for track in data.nla_tracks:
            for strip in track.strips:
                out.setdefault(track.name, []).append((obj, strip.action))
    return out


def _play(tracks, name):
    # A property the new action does not animate keeps whatever the last one left in
    # it: start every animation from the rest pose.
    _reset_pose()
    for obj, action in tracks.get(name, []):
        obj.animation_data.action = action


def _reset_pose():
    for obj in bpy.data.objects:
        if obj.animation_data is not None:
            obj.animation_data.action = None
            obj.animation_data.use_nla = False
        if obj.type == "ARMATURE":
            for bone in obj.pose.bones:
                bone.location = (0.0, 0.0, 0.0)
                bone.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
                bone.scale = (1.0, 1.0, 1.0)


def check(entry):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = {"file": entry["file"], "error": None, "animations": [], "rest": {}, "samples": []}
    bpy.ops.import_scene.gltf(filepath=entry["file"])
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base
    result["fps"] = fps
    tracks = _tracks()
    result["animations"] = sorted(tracks)
    names = entry["joints"]
    _reset_pose()
    scene.frame_set(0)
    bpy.context.view_layer.update()
    result["rest"] = _positions(names)
    for request in entry.get("samples", []):
        _play(tracks, request["animation"])
        frames = []
        for t in request["times"]:
            frame = t * fps
            whole = int(frame // 1)
            scene.frame_set(whole, subframe=frame - whole)
            bpy.context.view_layer.update()
            frames.append({"time": t, "joints": _positions(names)})
        result["samples"].append({"animation": request["animation"], "frames": frames})
    return result


def main():
    argv = sys.argv[sys.argv.index("--") + 1 :]
    entries = json.load(open(argv[0]))
    results = []
    for entry in entries:
        try:
            results.append(check(entry))
        except Exception:
            results.append({"file": entry["file"], "error": traceback.format_exc(), "animations": [], "rest": {}, "samples": []})
    with open(argv[1], "w") as out:
        json.dump(results, out)


main()
