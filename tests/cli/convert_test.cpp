// choreo convert: every format to every other, frame-rate changes, exit codes.
#include <gtest/gtest.h>

#include <filesystem>

#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/motion_io.h"
#include "tests/support/motion_refs.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

using testing::RunChoreo;

TEST(CliConvert, PickleToH5StoresTheReferenceJoints) {
  CHOREO_REQUIRE_SHARED();
  const std::string out = testing::ScratchDir() + "/m.h5";
  const testing::ReferenceMotion ref = testing::ReferenceMotions()[3];
  const auto result = RunChoreo({"convert", ref.pickle_path, out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("1919 frames"), std::string::npos) << result.out;
  const storage::H5File file = storage::H5File::OpenReadOnly(out);
  storage::Dims shape;
  const std::vector<double> joints = file.Read<double>("/joints", &shape);
  EXPECT_EQ(shape, (storage::Dims{1919, 24, 3}));
  const std::vector<double> expected = storage::H5File::OpenReadOnly(testing::MotionRefsPath())
                                           .Read<double>("/" + ref.stem + "/joints");
  ASSERT_EQ(joints.size(), expected.size());
  double worst = 0;
  for (std::size_t i = 0; i < joints.size(); ++i)
    worst = std::max(worst, std::abs(joints[i] - expected[i]));
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(file.AttributeString("/", "source"), ref.pickle_path);
}

TEST(CliConvert, EveryFormatToEveryOther) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::RandomMotion(30, 12);
  storage::WriteMotion(dir + "/start.pkl", m);
  const std::vector<std::string> formats = {"pkl", "npz", "bvh", "h5"};
  for (const std::string& from : formats) {
    const std::string source = dir + "/start." + from;
    if (from != "pkl") {
      ASSERT_EQ(RunChoreo({"convert", dir + "/start.pkl", source}).exit_code, 0);
    }
    for (const std::string& to : formats) {
      const std::string target = dir + "/" + from + "_to." + to;
      const auto result = RunChoreo({"convert", source, "-o", target});
      ASSERT_EQ(result.exit_code, 0) << from << " -> " << to << ": " << result.err;
      const motion::Motion back = storage::ReadMotion(target);
      ASSERT_EQ(back.FrameCount(), 30);
      for (std::size_t i = 0; i < m.local_rotations.size(); ++i) {
        ASSERT_LT(back.local_rotations[i].angularDistance(m.local_rotations[i]), 1e-4)
            << from << to;
      }
    }
  }
}

TEST(CliConvert, FrameRateChange) {
  const std::string dir = testing::ScratchDir();
  storage::WriteMotion(dir + "/m.h5", testing::RandomMotion(61, 13));
  ASSERT_EQ(RunChoreo({"convert", dir + "/m.h5", dir + "/half.bvh", "--fps", "30"}).exit_code, 0);
  const motion::Motion half = storage::ReadMotion(dir + "/half.bvh");
  EXPECT_EQ(half.FrameCount(), 31);
  EXPECT_EQ(half.fps, 30.0);
  // A pickle does not state its rate: --input-fps says it.
  ASSERT_EQ(RunChoreo({"convert", dir + "/half.bvh", dir + "/half.pkl"}).exit_code, 0);
  ASSERT_EQ(
      RunChoreo({"convert", dir + "/half.pkl", dir + "/back.h5", "--input-fps", "30"}).exit_code,
      0);
  EXPECT_EQ(storage::ReadMotion(dir + "/back.h5").fps, 30.0);
}

// glTF out (not in): a generated dance's provenance beside the input goes into the file.
TEST(CliConvert, WritesGltfAndGlbWithTheProvenanceBesideTheInput) {
  const std::string dir = testing::ScratchDir();
  storage::WriteMotion(dir + "/dance.bvh", testing::RandomMotion(20, 15));
  storage::WriteFileAtomically(dir + "/dance.bvh.provenance.json",
                               R"({"format": "choreo-provenance", "frames": 20})");
  for (const char* extension : {"gltf", "glb"}) {
    const std::string out = dir + "/out." + extension;
    const auto result = RunChoreo({"convert", dir + "/dance.bvh", out});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_NE(result.out.find("20 frames"), std::string::npos) << result.out;
    const std::string bytes = storage::ReadFile(out);
    // Both containers hold the JSON as text (the .glb in its first chunk).
    EXPECT_NE(bytes.find(R"("provenance":{"format":"choreo-provenance","frames":20})"),
              std::string::npos);
    EXPECT_NE(bytes.find(R"("converted_by":"choreo )"), std::string::npos);
  }
  const auto back = RunChoreo({"convert", dir + "/out.glb", dir + "/back.bvh"});
  EXPECT_EQ(back.exit_code, 1);
  EXPECT_NE(back.err.find("does not read"), std::string::npos) << back.err;
}

TEST(CliConvert, ErrorsAndExitCodes) {
  const std::string dir = testing::ScratchDir();
  auto result = RunChoreo({"convert", dir + "/missing.pkl", dir + "/out.bvh"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("missing.pkl"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.bvh"));

  storage::WriteMotion(dir + "/m.pkl", testing::RandomMotion(3, 14));
  EXPECT_EQ(RunChoreo({"convert", dir + "/m.pkl", dir + "/out.fbx"}).exit_code, 2);
  EXPECT_EQ(RunChoreo({"convert", dir + "/m.pkl"}).exit_code, 2);
  EXPECT_EQ(RunChoreo({"convert", dir + "/m.pkl", dir + "/a.bvh", "-o", dir + "/b.bvh"}).exit_code,
            2);
  EXPECT_EQ(RunChoreo({"convert", "--help"}).exit_code, 0);

  testing::RunShell("head -c 100 " + dir + "/m.pkl > " + dir + "/cut.pkl");
  result = RunChoreo({"convert", dir + "/cut.pkl", dir + "/cut.bvh"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("cut.pkl"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/cut.bvh"));
}

}  // namespace
}  // namespace choreo
