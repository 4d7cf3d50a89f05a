// choreo info on motion files: the description, its JSON, and the warnings.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "storage/bvh.h"
#include "storage/file_util.h"
#include "storage/motion_h5.h"
#include "storage/motion_io.h"
#include "tests/support/motion_refs.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

using testing::RunChoreo;

TEST(CliInfo, DescribesARealPickle) {
  CHOREO_REQUIRE_SHARED();
  const std::string path = testing::ReferenceMotions()[0].pickle_path;
  const auto text = RunChoreo({"info", path});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("frames        576"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("60 fps (assumed"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("warning"), std::string::npos) << text.out;
  const auto json = RunChoreo({"info", path, "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["frames"], 576);
  EXPECT_EQ(j["fps"], 60.0);
  EXPECT_EQ(j["fps_from_file"], false);
  EXPECT_NEAR(j["duration_s"].get<double>(), 9.6, 1e-12);
  EXPECT_EQ(j["joints"], 24);
  EXPECT_TRUE(j["warnings"].empty());
  EXPECT_LT(j["root_y_m"][0].get<double>(), j["root_y_m"][1].get<double>());
}

TEST(CliInfo, WarnsAboutNanNonUnitQuaternionsAndBoneLengths) {
  const std::string dir = testing::ScratchDir();
  motion::Motion m = testing::RandomMotion(10, 15);
  m.root_positions[4].x() = std::nan("");
  m.Rotation(7, 3).coeffs() *= 1.1;
  storage::WriteMotionH5(dir + "/bad.h5", m);  // the format writer itself does not refuse them
  const auto result = RunChoreo({"info", dir + "/bad.h5"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("warning: 1 frames hold NaN"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("warning: 1 joint rotations are not unit quaternions (worst norm 1.1"),
            std::string::npos)
      << result.out;
  // (The FK joints stored beside a non-unit quaternion are off too, so bone warnings may follow.)
  // ReadMotion refuses what info only warns about.
  EXPECT_EQ(RunChoreo({"convert", dir + "/bad.h5", dir + "/bad.bvh"}).exit_code, 1);

  // A BVH whose left shin is 5 cm longer than choreo's.
  std::string bvh = storage::SerializeBvh(testing::RandomMotion(3, 16));
  const std::size_t knee = bvh.find("OFFSET", bvh.find("JOINT L_Ankle"));
  const std::size_t end = bvh.find('\n', knee);
  const Eigen::Vector3d o = motion::RestOffsets()[motion::kLeftAnkle];
  const Eigen::Vector3d longer = o * (o.norm() + 0.05) / o.norm();
  bvh.replace(knee, end - knee,
              "OFFSET " + std::to_string(longer.x()) + " " + std::to_string(longer.y()) + " " +
                  std::to_string(longer.z()));
  storage::WriteFileAtomically(dir + "/long.bvh", bvh);
  const auto long_info = RunChoreo({"info", dir + "/long.bvh"});
  EXPECT_EQ(long_info.exit_code, 0) << long_info.err;
  EXPECT_NE(long_info.out.find("1 bone lengths differ"), std::string::npos) << long_info.out;
  EXPECT_NE(long_info.out.find("lankle"), std::string::npos) << long_info.out;
}

TEST(CliInfo, UnknownPathsAreErrors) {
  const std::string dir = testing::ScratchDir();
  EXPECT_EQ(RunChoreo({"info", dir + "/nothing.pkl"}).exit_code, 1);
  EXPECT_EQ(RunChoreo({"info", dir}).exit_code, 1);
  storage::WriteFileAtomically(dir + "/song.wav", "RIFF");
  const auto result = RunChoreo({"info", dir + "/song.wav"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("song.wav"), std::string::npos);
  EXPECT_EQ(RunChoreo({"info"}).exit_code, 2);
}

TEST(CliInfo, AFolderWithoutAManifestOrAnOverlongNameIsSaidSo) {
  const std::string dir = testing::ScratchDir();
  auto result = RunChoreo({"info", dir});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find(dir + ": a folder without a manifest.json"), std::string::npos)
      << result.err;
  for (const std::string& name : {std::string(300, 'a') + ".pkl", std::string(300, 'b')}) {
    result = RunChoreo({"info", dir + "/" + name});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(result.err.find("filesystem error"), std::string::npos) << result.err;
  }
}

}  // namespace
}  // namespace choreo
