// glTF 2.0 export of a motion: `.gltf` (JSON with the buffer embedded as a base64 data URI) and
// `.glb` (binary container), for engines and viewers (Blender, Unity, Unreal, Godot, three.js).
//
// What the file holds (docs/motion.md):
// * Nodes 0..23: the SMPL joints in choreo's order, named as the SMPL model names them (Pelvis,
//   L_Hip, ...), each translated by its rest offset from its parent; node 0 (Pelvis) is the root.
//   Y up, metres, the body facing +Z: choreo's own frame is glTF's, so nothing is converted.
// * Node 24 "Body": a mesh of one box per bone (parent joint to joint, plus a short box past each
//   leaf joint), every vertex skinned with weight 1 to the joint that moves it (JOINTS_0,
//   WEIGHTS_0, inverseBindMatrices of the rest pose with the root at the origin).
// * One animation "dance": root translation on node 0 and every joint's rotation (quaternions,
//   kept on one hemisphere frame to frame), LINEAR, keys at frame / fps seconds; float32.
// * asset.extras: the write options' attributes (source, generator, ...); animation.extras:
//   {"fps", "frames"} and, when given, the provenance JSON under "provenance".
// Byte-for-byte deterministic.
#pragma once

#include <map>
#include <string>

#include "core/motion/motion.h"

namespace choreo::storage {

struct GltfWriteOptions {
  std::map<std::string, std::string> attributes;  // asset.extras
  std::string provenance_json;                    // animation.extras.provenance; empty: none
};

// The glTF JSON document (with the buffer as a data URI) and the binary container.
std::string SerializeGltf(const motion::Motion& motion, const GltfWriteOptions& options = {});
std::string SerializeGlb(const motion::Motion& motion, const GltfWriteOptions& options = {});
// Writes atomically; `.glb` gives the binary container, anything else the JSON document.
void WriteGltf(const std::string& path, const motion::Motion& motion,
               const GltfWriteOptions& options = {});

}  // namespace choreo::storage
