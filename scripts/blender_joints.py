"""Imports motion files into Blender and writes the world position of every joint at several
frames, for the tests that check what Blender makes of choreo's outputs:

    blender -b --factory-startup -P scripts/blender_joints.py -- OUT.json IN...

IN: .bvh, .gltf, .glb or .fbx (one Blender run for many files: Blender starts slowly). For each
file, OUT.json holds {"frames": key count, "fps": rate of the keys, "samples": [{"frame": k,
"joints": {bone name: [x, y, z]}}]}: bone heads in metres, converted back to choreo's frame (Y up,
facing +Z), at frames 0, N/4, N/2, 3N/4 and N-1 (0-based, counted in the file's own keys).
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_motion  # noqa: E402


def sample(path):
    armature = blender_motion.import_motion(path)
    times = blender_motion.key_times(armature)
    frames = len(times)
    picks = sorted({0, frames // 4, frames // 2, (3 * frames) // 4, frames - 1})
    samples = []
    for k in picks:
        blender_motion.go_to(times[k])
        joints = {bone.name: blender_motion.to_y_up(armature.matrix_world @ bone.head)
                  for bone in armature.pose.bones}
        samples.append({"frame": k, "joints": joints})
    return {"frames": frames, "fps": blender_motion.motion_rate(times), "samples": samples}


def main():
    arguments = blender_motion.script_arguments()
    if len(arguments) < 2:
        print("usage: blender -b --factory-startup -P scripts/blender_joints.py -- OUT.json IN...",
              file=sys.stderr)
        sys.exit(2)
    report = {path: sample(path) for path in arguments[1:]}
    with open(arguments[0], "w") as out:
        json.dump(report, out, indent=1)


try:
    main()
except SystemExit:
    raise
except Exception as error:
    print(f"blender_joints: {error}", file=sys.stderr)
    sys.exit(1)
