// Reading and writing motion files by extension: .pkl (AIST++ SMPL pickle), .npz (the same keys),
// .bvh (SMPL skeleton, Y up), .h5 (choreo's motion HDF5 file, with FK joint positions).
// Contract shared by convert/info/generate/eval/preview; implemented in storage/motion_*.cpp.
#pragma once

#include <map>
#include <string>

#include "core/motion/motion.h"

namespace choreo::storage {

struct MotionReadOptions {
  double fps = 0.0;  // frame rate to assume where the file does not say (pkl, npz); 0 = 60
};

struct MotionWriteOptions {
  // Provenance attributes stored where the format has room for them (HDF5 attributes).
  std::map<std::string, std::string> attributes;
};

// Throws Error naming the file: kNotFound, kFormat (malformed, unsupported extension), or
// kInvalidInput (wrong skeleton, NaN).
motion::Motion ReadMotion(const std::string& path, const MotionReadOptions& options = {});
// Writes atomically; the format follows the extension.
void WriteMotion(const std::string& path, const motion::Motion& motion,
                 const MotionWriteOptions& options = {});

// True if `path` has an extension ReadMotion understands.
bool IsMotionFile(const std::string& path);

}  // namespace choreo::storage
