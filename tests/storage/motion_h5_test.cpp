#include "storage/motion_h5.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "tests/support/motion_refs.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

TEST(MotionH5, RoundTripWithJointsAndProvenance) {
  const std::string path = testing::ScratchDir() + "/m.h5";
  motion::Motion m = testing::RandomMotion(50, 8);
  m.fps = 30.0;
  WriteMotionH5(path, m, {{"source", "gBR_x.pkl"}, {"beats", "[1, 2, 3]"}});
  const MotionH5 back = ReadMotionH5(path);
  ASSERT_EQ(back.motion.FrameCount(), 50);
  EXPECT_EQ(back.motion.fps, 30.0);
  EXPECT_EQ(back.motion.root_positions, m.root_positions);
  for (std::size_t i = 0; i < m.local_rotations.size(); ++i) {
    ASSERT_EQ(back.motion.local_rotations[i].coeffs(), m.local_rotations[i].coeffs());
  }
  EXPECT_EQ(back.joints, motion::ForwardKinematics(m).xyz);
  EXPECT_EQ(back.attributes.at("source"), "gBR_x.pkl");
  EXPECT_EQ(back.attributes.at("beats"), "[1, 2, 3]");
  EXPECT_EQ(back.attributes.size(), 2u);  // the format's own attributes are not provenance
}

TEST(MotionH5, IsDeterministicAndReadableByH5py) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::RandomMotion(20, 9);
  WriteMotionH5(dir + "/a.h5", m, {{"k", "v"}});
  WriteMotionH5(dir + "/b.h5", m, {{"k", "v"}});
  EXPECT_EQ(ReadFile(dir + "/a.h5"), ReadFile(dir + "/b.h5"));
  const auto result = testing::RunShell(
      "/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
      "print(f['joints'].shape, f['quaternions'].shape, f['root_positions'].shape, "
      "f.attrs['fps'], f.attrs['k'])\" " +
      dir + "/a.h5");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "(20, 24, 3) (20, 24, 4) (20, 3) 60.0 v\n");
}

TEST(MotionH5, RefusesOtherFiles) {
  const std::string dir = testing::ScratchDir();
  EXPECT_THROW(WriteMotionH5(dir + "/r.h5", testing::RandomMotion(2, 1), {{"fps", "x"}}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.h5"));
  {
    H5File f = H5File::Create(dir + "/other.h5");
    f.SetAttribute("/", "format", "something else");
    f.Close();
  }
  try {
    ReadMotionH5(dir + "/other.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat);
    EXPECT_NE(std::string(e.what()).find("not a choreo motion file"), std::string::npos);
  }
  {
    H5File f = H5File::Create(dir + "/future.h5");
    f.SetAttribute("/", "format", "choreo motion");
    f.SetAttribute("/", "format_version", std::int64_t{99});
    f.Close();
  }
  try {
    ReadMotionH5(dir + "/future.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kSchemaMismatch);
  }
  WriteFileAtomically(dir + "/text.h5", "not hdf5 at all");
  EXPECT_THROW(ReadMotionH5(dir + "/text.h5"), Error);
}

}  // namespace
}  // namespace choreo::storage
