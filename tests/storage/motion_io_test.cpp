#include "storage/motion_io.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "storage/hdf5_file.h"
#include "tests/support/motion_refs.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

TEST(MotionIo, ReadsRealPicklesAsRootAndQuaternionsMatchingTheReferences) {
  CHOREO_REQUIRE_SHARED();
  const H5File refs = H5File::OpenReadOnly(testing::MotionRefsPath());
  for (const testing::ReferenceMotion& m : testing::ReferenceMotions()) {
    SCOPED_TRACE(m.stem);
    const motion::Motion motion = ReadMotion(m.pickle_path);
    ASSERT_EQ(motion.FrameCount(), m.frames);
    EXPECT_EQ(motion.fps, 60.0);
    const std::vector<double> quat = refs.Read<double>("/" + m.stem + "/quat");
    const std::vector<double> trans = refs.Read<double>("/" + m.stem + "/trans");
    for (int f = 0; f < m.frames; ++f) {
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(motion.root_positions[f][k], trans[3 * f + k], 1e-6);
      for (int j = 0; j < motion::kJointCount; ++j) {
        const double* q = &quat[(std::size_t(f) * motion::kJointCount + j) * 4];
        const Eigen::Quaterniond& r = motion.Rotation(f, j);
        const double dot = q[0] * r.w() + q[1] * r.x() + q[2] * r.y() + q[3] * r.z();
        ASSERT_NEAR(std::abs(dot), 1.0, 1e-12) << "frame " << f << " joint " << j;
      }
    }
  }
}

// The largest rotation difference of any joint in any frame, radians.
double WorstRotation(const motion::Motion& a, const motion::Motion& b) {
  EXPECT_EQ(a.FrameCount(), b.FrameCount());
  double worst = 0;
  for (std::size_t i = 0; i < a.local_rotations.size(); ++i) {
    worst = std::max(worst, a.local_rotations[i].angularDistance(b.local_rotations[i]));
  }
  return worst;
}

TEST(MotionIo, RealPicklesRoundTripThroughBvhNpzAndH5) {
  CHOREO_REQUIRE_SHARED();
  const std::string dir = testing::ScratchDir();
  for (const testing::ReferenceMotion& m : testing::ReferenceMotions()) {
    SCOPED_TRACE(m.stem);
    const motion::Motion original = ReadMotion(m.pickle_path);
    for (const std::string via : {"bvh", "npz", "h5"}) {
      const std::string middle = dir + "/" + m.stem + "." + via;
      WriteMotion(middle, ReadMotion(m.pickle_path));
      const std::string back = dir + "/" + m.stem + "_" + via + ".pkl";
      WriteMotion(back, ReadMotion(middle));
      const motion::Motion result = ReadMotion(back);
      EXPECT_LT(WorstRotation(original, result), 1e-4) << via;
      double root = 0;
      for (int f = 0; f < original.FrameCount(); ++f) {
        root = std::max(root, (original.root_positions[f] - result.root_positions[f]).norm());
      }
      EXPECT_LT(root, 1e-5) << via;
    }
  }
}

TEST(MotionIo, InspectReportsWhatTheFormatSays) {
  CHOREO_REQUIRE_SHARED();
  const MotionFileDetails softcat = InspectMotionFile(testing::ReferenceMotions()[4].pickle_path);
  EXPECT_EQ(softcat.format, "AIST++ SMPL pickle");
  EXPECT_FALSE(softcat.fps_from_file);
  EXPECT_TRUE(softcat.bone_lengths.empty());
  ASSERT_EQ(softcat.notes.size(), 1u);
  EXPECT_NE(softcat.notes[0].find("smpl_scaling"), std::string::npos);
  const std::string path = testing::ScratchDir() + "/x.bvh";
  WriteMotion(path, ReadMotion(testing::ReferenceMotions()[0].pickle_path));
  const MotionFileDetails bvh = InspectMotionFile(path);
  EXPECT_EQ(bvh.format, "BVH");
  ASSERT_EQ(bvh.bone_lengths.size(), 24u);
  for (int j = 1; j < 24; ++j) EXPECT_NEAR(bvh.bone_lengths[j], motion::BoneLength(j), 1e-7);
}

TEST(MotionIo, AssumedFrameRateComesFromTheOptions) {
  CHOREO_REQUIRE_SHARED();
  MotionReadOptions options;
  options.fps = 30.0;
  EXPECT_EQ(ReadMotion(testing::ReferenceMotions()[4].pickle_path, options).fps, 30.0);
}

TEST(MotionIo, PickleRoundTrip) {
  motion::Motion m;
  m.Resize(3);
  for (int f = 0; f < 3; ++f) {
    m.root_positions[f] = Eigen::Vector3d(0.1 * f, 1.0, -0.5 * f);
    for (int j = 0; j < motion::kJointCount; ++j) {
      m.Rotation(f, j) = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.05 * (f + j), Eigen::Vector3d(0, 1, 1).normalized()));
    }
  }
  const std::string path = testing::ScratchDir() + "/m.pkl";
  WriteMotion(path, m);
  const motion::Motion back = ReadMotion(path);
  ASSERT_EQ(back.FrameCount(), 3);
  for (int f = 0; f < 3; ++f) {
    EXPECT_LT((back.root_positions[f] - m.root_positions[f]).norm(), 1e-6);
    for (int j = 0; j < motion::kJointCount; ++j) {
      EXPECT_LT(back.Rotation(f, j).angularDistance(m.Rotation(f, j)), 1e-6);
    }
  }
}

TEST(MotionIo, ExtensionsAndErrors) {
  EXPECT_TRUE(IsMotionFile("a/b.PKL"));
  EXPECT_TRUE(IsMotionFile("x.npz"));
  EXPECT_TRUE(IsMotionFile("x.bvh"));
  EXPECT_TRUE(IsMotionFile("x.h5"));
  EXPECT_FALSE(IsMotionFile("x.wav"));
  EXPECT_FALSE(IsMotionFile("pkl"));
  try {
    ReadMotion(testing::ScratchDir() + "/song.wav");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat);
    EXPECT_NE(std::string(e.what()).find("song.wav"), std::string::npos);
  }
  try {
    ReadMotion(testing::ScratchDir() + "/absent.pkl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
  }
}

}  // namespace
}  // namespace choreo::storage
