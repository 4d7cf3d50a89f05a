// AIST++ SMPL motion pickles: a dict of str -> numpy array (or float), as AIST++ ships them:
// smpl_poses (N,72) axis-angle, smpl_trans (N,3), smpl_scaling (1,), smpl_loss (float).
// Root position in metres = smpl_trans / smpl_scaling (docs/motion.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "storage/numpy_array.h"

namespace choreo::storage {

struct SmplPickle {
  int frames = 0;
  std::vector<double> poses;      // frames * 72, axis-angle per joint
  std::vector<double> trans;      // frames * 3, as stored
  std::optional<double> scaling;  // smpl_scaling, absent in some third-party files
  std::optional<double> loss;     // smpl_loss, if present
  std::optional<double> fps;      // "fps" or "mocap_framerate", if present (not in AIST++ files)
};

// Reads a numpy pickle (protocol 2 to 5) with the keys above; float32 or float64, C order.
// Anything outside that subset is an Error(kFormat) naming the file, never a crash.
SmplPickle ReadSmplPickle(const std::string& path);
SmplPickle ParseSmplPickle(const std::string& bytes, const std::string& name_for_errors);

// The SMPL arrays of a numpy dict (a pickle's or an NPZ's): smpl_poses as (N,72) or (N,24,3),
// smpl_trans (N,3), optional smpl_scaling and smpl_loss (one number each) and fps. Errors name
// `name_for_errors` and the key.
SmplPickle SmplFromNumpy(const NumpyDict& dict, const std::string& name_for_errors);

// Writes the AIST++ layout exactly: protocol 4, float32 arrays, smpl_scaling (1,), smpl_loss.
// Loadable by Python's pickle with numpy. Written atomically.
void WriteSmplPickle(const std::string& path, const SmplPickle& pickle);
std::string SerializeSmplPickle(const SmplPickle& pickle);

// Conversions to and from the runtime Motion (root = trans / scaling, or trans without scaling).
motion::Motion MotionFromSmpl(const SmplPickle& pickle, double fps = 60.0);
SmplPickle SmplFromMotion(const motion::Motion& motion, double scaling = 1.0);

}  // namespace choreo::storage
