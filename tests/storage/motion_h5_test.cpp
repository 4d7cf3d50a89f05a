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
  // Datasets of a billion frames with no chunk written: a few KB on disk.
  const auto python = testing::RunPython(
      "import h5py, sys\n"
      "f = h5py.File(sys.argv[1], 'w')\n"
      "f.attrs['format'] = 'choreo motion'; f.attrs['format_version'] = 1; f.attrs['fps'] = 60.0\n"
      "f.create_dataset('root_positions', shape=(10**9, 3), chunks=(1024, 3), dtype='f8')\n"
      "f.create_dataset('quaternions', shape=(10**9, 24, 4), chunks=(64, 24, 4), dtype='f8')\n",
      {dir + "/empty.h5"});
  ASSERT_EQ(python.exit_code, 0) << python.err;
  try {
    ReadMotionH5(dir + "/empty.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than the file can hold"), std::string::npos)
        << e.what();
  }
  WriteFileAtomically(dir + "/text.h5", "not hdf5 at all");
  EXPECT_THROW(ReadMotionH5(dir + "/text.h5"), Error);
}

// Uncompressed by default (fast), gzip when asked: the same datasets either way, and the
// compressed file is the smaller one.
TEST(MotionH5, CompressesOnlyWhenAsked) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::RandomMotion(300, 12);
  WriteMotionH5(dir + "/fast.h5", m, {{"k", "v"}});
  WriteMotionH5(dir + "/small.h5", m, {{"k", "v"}}, /*compress=*/true);
  const MotionH5 fast = ReadMotionH5(dir + "/fast.h5");
  const MotionH5 small = ReadMotionH5(dir + "/small.h5");
  EXPECT_EQ(fast.motion.root_positions, small.motion.root_positions);
  for (std::size_t i = 0; i < m.local_rotations.size(); ++i) {
    ASSERT_EQ(fast.motion.local_rotations[i].coeffs(), small.motion.local_rotations[i].coeffs());
  }
  EXPECT_EQ(fast.joints, small.joints);
  EXPECT_LT(std::filesystem::file_size(dir + "/small.h5"),
            std::filesystem::file_size(dir + "/fast.h5"));
  const auto filters = testing::RunShell(
      "/usr/bin/python3 -c \"import h5py, sys; print(*(h5py.File(p, "
      "'r')['quaternions'].compression "
      "for p in sys.argv[1:]))\" " +
      dir + "/fast.h5 " + dir + "/small.h5");
  EXPECT_EQ(filters.exit_code, 0) << filters.err;
  EXPECT_EQ(filters.out, "None gzip\n");
}

}  // namespace
}  // namespace choreo::storage
