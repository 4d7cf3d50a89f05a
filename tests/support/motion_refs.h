// The real motions in ../shared/data/motions/ and their references in
// ../shared/refs/motion/motion_refs.h5 (see that folder's README.txt). Call CHOREO_REQUIRE_SHARED()
// before using these.
#pragma once

#include <string>
#include <vector>

namespace choreo::testing {

struct ReferenceMotion {
  std::string stem;         // group name in motion_refs.h5
  std::string pickle_path;  // the .pkl it was computed from
  int frames = 0;
  bool aist = true;  // AIST++ file (float32, smpl_scaling) or the third-party sample
};

// The 5 motions, in the name-sorted order of motion_refs.h5.
std::vector<ReferenceMotion> ReferenceMotions();
// ../shared/refs/motion/motion_refs.h5
std::string MotionRefsPath();

}  // namespace choreo::testing
