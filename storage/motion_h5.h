// choreo's motion HDF5 file (.h5): a motion with its FK joint positions, for research pipelines.
//
//   /root_positions  (N, 3)     float64  metres, y up
//   /quaternions     (N, 24, 4) float64  local joint rotations (w, x, y, z), joint 0 = global
//   /joints          (N, 24, 3) float64  FK joint positions over choreo's rest skeleton, metres
//   /skeleton/names (24) strings, /skeleton/parents (24) int64, /skeleton/offsets (24, 3) float64
//   attributes of "/": format = "choreo motion", format_version = 1, fps, frames, joint_order,
//   rotation_convention, units, and every provenance attribute the writer is given (strings).
// Datasets are stored uncompressed (writing in a few ms), or gzip-compressed when asked (about a
// third of the size, ten times the writing time); files are byte-for-byte deterministic
// (storage/hdf5_file.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::storage {

inline constexpr int kMotionH5Version = 1;

struct MotionH5 {
  motion::Motion motion;                          // quaternions as stored (not normalised)
  std::vector<double> joints;                     // N x 24 x 3 as stored; empty if absent
  std::map<std::string, std::string> attributes;  // provenance: "/" attributes not the format's
};

// Throws kNotFound, kFormat (not HDF5, missing datasets, wrong shapes) or kSchemaMismatch (a
// newer format_version), naming the file.
MotionH5 ReadMotionH5(const std::string& path);
// Writes atomically (temporary file, then rename).
void WriteMotionH5(const std::string& path, const motion::Motion& motion,
                   const std::map<std::string, std::string>& attributes = {},
                   bool compress = false);

}  // namespace choreo::storage
