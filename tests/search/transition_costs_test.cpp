// The search's pose-alignment kernel: every entry of the C x C matrix is D_pose between
// root-relative joints as core/motion's double-precision AlignPoses measures it, laid out by
// successor, 0 where a candidate continues its predecessor, and the same at any thread count.
#include "search/transition_costs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/motion/pose_alignment.h"
#include "core/motion/pose_distance.h"
#include "core/parallel.h"
#include "tests/search/test_database.h"

namespace choreo::search {
namespace {

constexpr int kPoseFloats = motion::kPoseFloats;

CandidatePool Pool() {
  return MakeCandidatePool(*testdata::SharedDatabase().index, {0, 1}, {});
}

// Root-relative joints of one pose, in double.
std::vector<double> Relative(const float* joints) {
  std::vector<double> out(kPoseFloats);
  for (int i = 0; i < kPoseFloats; ++i) out[i] = double(joints[i]) - joints[i % 3];
  return out;
}

double Reference(const float* a, const float* b) {
  return motion::PoseDistance(Relative(a).data(), Relative(b).data());
}

TEST(TransitionCosts, RootRelativeMovesTheRootToTheOriginAndKeepsTheShape) {
  const CandidatePool pool = Pool();
  const std::vector<float> relative = RootRelative(pool.first_joints.data(), 2);
  for (int p = 0; p < 2; ++p) {
    const float* in = pool.first_joints.data() + p * kPoseFloats;
    const float* out = relative.data() + p * kPoseFloats;
    for (int a = 0; a < 3; ++a) EXPECT_EQ(out[a], 0.0f);
    for (int i = 3; i < kPoseFloats; ++i) EXPECT_NEAR(out[i], in[i] - in[i % 3], 1e-6);
  }
}

TEST(TransitionCosts, EveryEntryIsTheDoublePrecisionDistanceOrZeroForAContinuation) {
  const CandidatePool pool = Pool();
  const int C = pool.size();
  ASSERT_GT(C, 8);
  const std::vector<float> costs = TransitionCosts(pool);
  ASSERT_EQ(costs.size(), std::size_t(C) * C);
  int continuations = 0;
  for (int j = 0; j < C; ++j) {
    for (int k = 0; k < C; ++k) {
      const float got = costs[std::size_t(j) * C + k];
      if (pool.predecessor[j] == k) {
        EXPECT_EQ(got, 0.0f) << j << " continues " << k;
        ++continuations;
        continue;
      }
      const double want = Reference(pool.last_joints.data() + std::size_t(k) * kPoseFloats,
                                    pool.first_joints.data() + std::size_t(j) * kPoseFloats);
      ASSERT_NEAR(got, want, 1e-4 + 1e-4 * want) << "D(" << k << " -> " << j << ")";
    }
  }
  EXPECT_GT(continuations, 0);
}

TEST(TransitionCosts, AreByteIdenticalAtAnyThreadCount) {
  const CandidatePool pool = Pool();
  std::vector<float> one, all;
  {
    ThreadLimit limit(1);
    one = TransitionCosts(pool);
  }
  all = TransitionCosts(pool);
  EXPECT_EQ(one, all);
}

TEST(TransitionCosts, InitialCostsAreZeroForTheSamePoseAndTheDistanceOtherwise) {
  const CandidatePool pool = Pool();
  const int C = pool.size();
  const int chosen = C / 2;
  const float* pose = pool.first_joints.data() + std::size_t(chosen) * kPoseFloats;
  const std::vector<float> costs = InitialCosts(pool, pose);
  ASSERT_EQ(costs.size(), std::size_t(C));
  EXPECT_EQ(costs[chosen], 0.0f);
  for (int j = 0; j < C; ++j) {
    const double want = Reference(pose, pool.first_joints.data() + std::size_t(j) * kPoseFloats);
    EXPECT_NEAR(costs[j], want, 1e-4 + 1e-4 * want) << "candidate " << j;
  }
}

}  // namespace
}  // namespace choreo::search
