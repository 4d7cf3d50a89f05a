// Kinematic beats against Bailando's calc_db (scipy gaussian_filter + argrelextrema) on the
// reference motions, and the filter's scipy semantics.
#include "core/metrics/kinematic_beats.h"

#include <gtest/gtest.h>

#include <numeric>

#include "core/error.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

TEST(KinematicBeats, IdenticalToBailandoOnAllReferenceMotions) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const motion::JointPositions joints = refs::Joints(file, stem);
    const KinematicBeats beats = DetectKinematicBeats(joints);
    const std::vector<std::int64_t> expected =
        file.Read<std::int64_t>("/" + stem + "/kinematic_beats");
    EXPECT_EQ(std::vector<std::int64_t>(beats.beats.begin(), beats.beats.end()), expected) << stem;
    const std::vector<double> smoothed = refs::Dataset(file, stem, "kinematic_vel_smoothed");
    ASSERT_EQ(beats.smoothed_speed.size(), smoothed.size()) << stem;
    for (std::size_t t = 0; t < smoothed.size(); ++t) {
      EXPECT_TRUE(refs::NearRelative(beats.smoothed_speed[t], smoothed[t], 1e-12)) << stem << t;
    }
  }
}

TEST(KinematicBeats, MotionZeroBeatsAreTheDocumentedOnes) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const KinematicBeats beats = DetectKinematicBeats(refs::Joints(file, refs::Stems(file)[0]));
  EXPECT_EQ(beats.beats, (std::vector<int>{41, 66, 113, 188, 214, 260, 331, 357, 402, 472, 498}));
}

TEST(GaussianFilterReflect, KeepsConstantsAndMassAndMatchesScipyAtTheEdges) {
  const std::vector<double> constant(50, 2.5);
  for (double v : GaussianFilterReflect(constant, 5.0, 4.0)) EXPECT_NEAR(v, 2.5, 1e-14);
  // An impulse at 0 in reflect mode: output[i] = w[i] + w[i+1] (its mirror image at -1).
  std::vector<double> impulse(60, 0.0);
  impulse[0] = 1.0;
  const std::vector<double> out = GaussianFilterReflect(impulse, 2.0, 4.0);
  std::vector<double> w(9);
  for (int k = 0; k < 9; ++k) w[std::size_t(k)] = std::exp(-0.5 * k * k / 4.0);
  const double total = w[0] + 2 * std::accumulate(w.begin() + 1, w.end(), 0.0);
  EXPECT_NEAR(out[0], (w[0] + w[1]) / total, 1e-15);
  EXPECT_NEAR(out[3], (w[3] + w[4]) / total, 1e-15);
  EXPECT_NEAR(out[8], w[8] / total, 1e-15);
  EXPECT_EQ(out[9], 0.0);
  EXPECT_NEAR(std::accumulate(out.begin(), out.end(), 0.0), 1.0, 1e-14);  // reflect keeps mass
}

TEST(GaussianFilterReflect, HandlesSignalsShorterThanTheKernel) {
  // radius 20 > 3 samples: scipy keeps reflecting (abc|cba|abc|...), i.e. the signal extended with
  // period 2n. So the short signal filters like the middle of a long periodic one.
  const std::vector<double> x = {3.0, 1.0, 0.5};
  std::vector<double> periodic;
  for (int copy = 0; copy < 40; ++copy) {
    periodic.insert(periodic.end(), x.begin(), x.end());
    periodic.insert(periodic.end(), x.rbegin(), x.rend());
  }
  const std::vector<double> short_out = GaussianFilterReflect(x, 5.0, 4.0);
  const std::vector<double> long_out = GaussianFilterReflect(periodic, 5.0, 4.0);
  const std::size_t middle = 20 * 6;  // a period boundary far from both ends
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(short_out[i], long_out[middle + i], 1e-15);
  for (double v : GaussianFilterReflect({1.0, 1.0, 1.0}, 5.0, 4.0)) EXPECT_NEAR(v, 1.0, 1e-14);
  EXPECT_TRUE(GaussianFilterReflect({}, 5.0, 4.0).empty());
}

TEST(StrictLocalMinima, ExcludesPlateausAndEnds) {
  EXPECT_EQ(StrictLocalMinima({0, 1, 0, 2, 2, 3, 1, 1, 4, 3, 5}), (std::vector<int>{2, 9}));
  EXPECT_TRUE(StrictLocalMinima({3, 2}).empty());
}

TEST(KinematicBeats, RejectsASinglePose) {
  motion::JointPositions joints;
  joints.frames = 1;
  joints.xyz.assign(72, 0.0);
  EXPECT_THROW(DetectKinematicBeats(joints), Error);
}

}  // namespace
}  // namespace choreo::metrics
