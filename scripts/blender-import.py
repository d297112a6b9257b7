"""Imports a glTF binary into an empty Blender scene (PyPI package `bpy`) and prints what came in
as JSON: per mesh object its vertex count, shape keys and the keyframes of its animation.
Usage: python scripts/blender-import.py FILE.glb"""
import json
import os
import sys

import bpy

path = sys.argv[1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
objects = {}
for obj in bpy.data.objects:
    if obj.type != "MESH":
        continue
    keys = obj.data.shape_keys
    frames = set()
    if keys is not None and keys.animation_data is not None and keys.animation_data.action is not None:
        for curve in keys.animation_data.action.fcurves:
            frames.update(round(k.co[0], 3) for k in curve.keyframe_points)
    objects[obj.name] = {
        "vertices": len(obj.data.vertices),
        "shape_keys": 0 if keys is None else len(keys.key_blocks),
        "keyframes": len(frames),
        "first_frame": min(frames) if frames else None,
        "last_frame": max(frames) if frames else None,
    }
scene = bpy.context.scene
print(json.dumps({"objects": objects, "fps": scene.render.fps}))
sys.stdout.flush()
# bpy can crash while tearing down at interpreter exit; the answer is already out.
os._exit(0)
