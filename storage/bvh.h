// BVH (Biovision hierarchy) files of the SMPL 24-joint skeleton.
//
// Writer conventions (also stated in a '#' comment line after HIERARCHY, which Blender's importer
// skips): Y up, the body facing +Z, units metres, rotations in degrees. Joints carry the SMPL
// model's names (Pelvis, L_Hip, ...) and choreo's rest offsets; the root has 6 channels
// "Xposition Yposition Zposition Zrotation Yrotation Xrotation", every other joint 3 rotation
// channels in the same order. As in every BVH, the listed order is the order of multiplication:
// R = Rz(z) Ry(y) Rx(x) applied to column vectors. Euler angles are unwrapped frame to frame (the
// equivalent solution nearest the previous frame) so curves stay continuous in Blender.
// Leaf joints get an End Site half their own bone long. Loads in Blender with
// File > Import > Motion Capture (.bvh) and its defaults (docs/motion.md).
//
// The reader takes any BVH of the SMPL skeleton: joint names as choreo/AIST++ (root, lhip, ...) or
// SMPL (Pelvis, L_Hip, ...) spell them, any case, in any file order; any rotation channel order per
// joint; position channels on the root. The file's skeleton must have the SMPL topology. Root
// positions are divided by the ratio of the file's bone lengths to choreo's (so centimetre files
// come out in metres); rotations are taken as they are (choreo's one rest skeleton,
// docs/motion.md). Malformed, truncated or hostile files (including huge frame counts) are
// Error(kFormat) naming the file and line; a skeleton that is not SMPL's is Error(kInvalidInput).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::storage {

struct BvhFile {
  motion::Motion motion;
  // The file's own rest offsets, in choreo's joint order, in the file's units.
  std::array<Eigen::Vector3d, motion::kJointCount> offsets;
  double unit_scale = 1.0;  // file bone lengths / choreo bone lengths (100 for centimetres)
  std::vector<std::string> warnings;  // e.g. position channels on non-root joints (ignored)
};

BvhFile ParseBvh(std::string_view text, const std::string& name_for_errors);
BvhFile ReadBvhFile(const std::string& path);
motion::Motion ReadBvh(const std::string& path);

struct BvhWriteOptions {
  bool header_comment = true;  // the '#' line stating units, axes and rotation order
};
std::string SerializeBvh(const motion::Motion& motion, const BvhWriteOptions& options = {});
void WriteBvh(const std::string& path, const motion::Motion& motion,
              const BvhWriteOptions& options = {});

}  // namespace choreo::storage
