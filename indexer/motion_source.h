// Reading the corpus's motion files for the build. AIST++ pickles go through ReadSmplPickle
// directly: pass 1 needs only their length (no rotation conversion), and both passes check the
// values with one cheap finite test instead of a full Motion::Validate, which dominated the
// indexing time. Other formats go through ReadMotion.
#pragma once

#include <string>

#include "core/motion/motion.h"

namespace choreo::indexer {

struct MotionInfo {
  int frames = 0;
  double fps = 0.0;
};

// Length and rate of a motion file (`fps` is assumed where the format has none). Throws Error
// naming the file if it cannot be read or holds NaN/Inf.
MotionInfo ProbeMotionFile(const std::string& path, double fps);

// The whole motion, checked as ProbeMotionFile checks it.
motion::Motion LoadMotionFile(const std::string& path, double fps);

}  // namespace choreo::indexer
