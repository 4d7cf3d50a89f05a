// Reading ../shared/refs/motion/motion_refs.h5 (see its README.txt) for the metrics tests: the
// FK joints of the 5 reference motions and the reference values computed by the public Python
// code. Call CHOREO_REQUIRE_SHARED() first.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/metrics/joint_input.h"
#include "core/motion/motion.h"
#include "storage/hdf5_file.h"
#include "tests/support/test_support.h"

namespace choreo::metrics::refs {

inline std::string Path() {
  return testing::SharedDir() + "/refs/motion/motion_refs.h5";
}

inline storage::H5File Open() {
  return storage::H5File::OpenReadOnly(Path());
}

// The 5 group names in name-sorted order ("motion 0" first).
inline std::vector<std::string> Stems(const storage::H5File& file) {
  return file.AttributeStrings("/", "motion_order_sorted");
}

inline motion::JointPositions Joints(const storage::H5File& file, const std::string& stem) {
  storage::Dims dims;
  motion::JointPositions joints;
  joints.xyz = file.Read<double>("/" + stem + "/joints", &dims);
  EXPECT_EQ(dims.size(), 3u);
  EXPECT_EQ(dims[1], 24u);
  EXPECT_EQ(dims[2], 3u);
  joints.frames = int(dims[0]);
  return joints;
}

inline std::vector<double> Dataset(const storage::H5File& file, const std::string& stem,
                                   const std::string& name) {
  return file.Read<double>("/" + stem + "/" + name);
}

// |a - b| <= rel * max(|b|, floor): relative agreement, with a floor for values at zero.
inline ::testing::AssertionResult NearRelative(double a, double b, double rel,
                                               double floor = 1e-12) {
  const double limit = rel * std::max(std::abs(b), floor);
  if (std::abs(a - b) <= limit) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs reference " << b << ": relative difference "
         << std::abs(a - b) / std::max(std::abs(b), floor) << " > " << rel;
}

}  // namespace choreo::metrics::refs
