"""Helpers shared by choreo's Blender scripts (to_fbx.py, blender_joints.py): import a motion file
into an empty scene and read its keys. Runs inside Blender (bpy), not as a program of its own.

Axis conventions: choreo's files are Y up, metres, facing +Z. Blender is Z up; its BVH importer
(Forward -Z, Up Y, the defaults), its glTF importer (always) and its FBX importer (the file's
axes) all map file (x, y, z) to Blender (x, -z, y), so `to_y_up` maps back.
"""
import builtins
import math
import os

import bpy
import numpy


def _patch_importers():
    """Debian's Blender 3.4 runs on a newer Python and numpy than its add-ons were written for:
    the BVH importer opens files in mode 'rU' (gone in Python 3.11) and the glTF importer uses
    `numpy.bool` (gone in numpy 1.24). Both meant the plain modes and types, which stand in."""
    if not hasattr(numpy, "bool"):
        numpy.bool = numpy.bool_
    import io_anim_bvh.import_bvh as bvh_importer

    def open_without_u(file, mode="r", *args, **kwargs):
        return builtins.open(file, mode.replace("U", ""), *args, **kwargs)

    bvh_importer.open = open_without_u


_patch_importers()


def clear_scene():
    """Removes every object, armature, mesh, material and action (a fresh scene for the next file)."""
    for collection in (bpy.data.objects, bpy.data.armatures, bpy.data.meshes, bpy.data.materials,
                       bpy.data.actions):
        for item in list(collection):
            collection.remove(item)


def _import(path):
    extension = os.path.splitext(path)[1].lower()
    if extension == ".bvh":
        bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
    elif extension in (".gltf", ".glb"):
        # Bone heads sit on the joints whatever the bone direction heuristic; BLENDER keeps the
        # nodes' own orientation, so rotations come through unchanged.
        bpy.ops.import_scene.gltf(filepath=path, bone_heuristic="BLENDER")
    elif extension == ".fbx":
        bpy.ops.import_scene.fbx(filepath=path, automatic_bone_orientation=False,
                                 ignore_leaf_bones=False)
    else:
        raise SystemExit(f"{path}: not a motion file Blender imports here (.bvh .gltf .glb .fbx)")
    armatures = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise SystemExit(f"{path}: expected one armature, found {len(armatures)}")
    armature = armatures[0]
    if armature.animation_data is None or armature.animation_data.action is None:
        raise SystemExit(f"{path}: the armature has no animation")
    return armature


def scene_fps():
    render = bpy.context.scene.render
    return render.fps / render.fps_base


def key_times(armature):
    """The key times (in scene frames) of the armature's action: those of its curve with the most
    keys (every channel of choreo's files has a key per frame)."""
    curves = armature.animation_data.action.fcurves
    longest = max(curves, key=lambda c: len(c.keyframe_points))
    return [k.co.x for k in longest.keyframe_points]


def motion_rate(times):
    """Frames per second of keys at `times` (scene frames): the scene rate over the mean spacing."""
    if len(times) < 2:
        return scene_fps()
    return scene_fps() * (len(times) - 1) / (times[-1] - times[0])


def set_scene_rate(rate):
    """Sets the scene's frame rate to `rate` (fps, fps_base for rates that are not whole)."""
    render = bpy.context.scene.render
    render.fps = max(1, round(rate))
    render.fps_base = render.fps / rate


def import_motion(path):
    """Imports `path` into an empty scene whose frame rate is the motion's and whose frame range
    covers its keys, so that every key falls on a scene frame. Returns the armature object.

    glTF stores seconds, and Blender's glTF importer places them at the scene's current rate, so a
    glTF is imported once to measure its rate, then again at that rate."""
    clear_scene()
    armature = _import(path)
    rate = motion_rate(key_times(armature))
    if abs(rate - scene_fps()) > 1e-6 * rate:
        clear_scene()
        set_scene_rate(rate)
        armature = _import(path)
    times = key_times(armature)
    scene = bpy.context.scene
    scene.frame_start = int(math.floor(times[0] + 0.5))
    scene.frame_end = int(math.floor(times[-1] + 0.5))
    return armature


def go_to(time):
    """Evaluates the scene at `time` (scene frames, fractional allowed)."""
    whole = math.floor(time)
    bpy.context.scene.frame_set(int(whole), subframe=time - whole)


def to_y_up(v):
    """Blender world (Z up) to choreo's frame (Y up, facing +Z)."""
    return [v[0], v[2], -v[1]]


def script_arguments():
    """The arguments after `--` on Blender's command line."""
    import sys
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
