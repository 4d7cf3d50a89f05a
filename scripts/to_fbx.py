"""Converts a choreo motion (.bvh, .gltf or .glb) to FBX, for Unity and Unreal:

    blender -b --factory-startup -P scripts/to_fbx.py -- IN OUT.fbx [IN OUT.fbx ...]

(several pairs in one run save Blender's start-up time.) Imports IN into an empty scene at the motion's own frame rate, then exports the armature (and the
glTF's skinned body, if any) with the animation baked at every frame, unsimplified: one key per
frame, so the FBX plays exactly the frames choreo wrote. Axes: FBX Y up, -Z forward (Blender's
defaults, which Unity and Unreal import upright); units metres (Blender's unit scale 1, written as
FBX centimetres with a unit scale factor, as Blender always does). Leaf bones are not added
(choreo's skeleton is SMPL's 24 joints). Exit status 1 with a message if IN cannot be imported.
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_motion  # noqa: E402


def convert(source, target):
    if not os.path.isfile(source):
        print(f"to_fbx: {source}: no such file", file=sys.stderr)
        sys.exit(1)
    armature = blender_motion.import_motion(source)
    frames = len(blender_motion.key_times(armature))
    bpy.ops.export_scene.fbx(
        filepath=target,
        use_selection=False,
        object_types={"ARMATURE", "MESH"},
        add_leaf_bones=False,
        bake_anim=True,
        bake_anim_use_all_bones=True,
        bake_anim_use_nla_strips=False,
        bake_anim_use_all_actions=False,
        bake_anim_force_startend_keying=True,
        bake_anim_step=1.0,
        bake_anim_simplify_factor=0.0,
        axis_forward="-Z",
        axis_up="Y",
    )
    print(f"to_fbx: {source} ({frames} frames, {blender_motion.scene_fps():g} fps) -> {target}")


def main():
    arguments = blender_motion.script_arguments()
    if (not arguments or len(arguments) % 2 != 0 or
            not all(out.lower().endswith(".fbx") for out in arguments[1::2])):
        print("usage: blender -b --factory-startup -P scripts/to_fbx.py -- IN OUT.fbx "
              "[IN OUT.fbx ...]", file=sys.stderr)
        sys.exit(2)
    for source, target in zip(arguments[0::2], arguments[1::2]):
        convert(source, target)


try:
    main()
except SystemExit:
    raise
except Exception as error:  # a Blender operator's RuntimeError: say which file, exit 1
    print(f"to_fbx: {error}", file=sys.stderr)
    sys.exit(1)
