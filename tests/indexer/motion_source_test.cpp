#include "indexer/motion_source.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.h"
#include "storage/motion_io.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {

TEST(MotionSource, PicklesMatchReadMotionAndBadValuesAreNamed) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteDancePickle(dir + "/a.pkl", 90, 4);
  const MotionInfo info = ProbeMotionFile(dir + "/a.pkl", 60.0);
  EXPECT_EQ(info.frames, 90);
  EXPECT_EQ(info.fps, 60.0);
  const motion::Motion mine = LoadMotionFile(dir + "/a.pkl", 60.0);
  const motion::Motion theirs = storage::ReadMotion(dir + "/a.pkl");
  ASSERT_EQ(mine.FrameCount(), theirs.FrameCount());
  for (int f = 0; f < 90; ++f) {
    ASSERT_EQ(mine.root_positions[f], theirs.root_positions[f]);
    for (int j = 0; j < motion::kJointCount; ++j)
      ASSERT_EQ(mine.Rotation(f, j).coeffs(), theirs.Rotation(f, j).coeffs());
  }

  storage::SmplPickle bad = storage::ReadSmplPickle(dir + "/a.pkl");
  bad.poses[100] = std::numeric_limits<double>::quiet_NaN();
  storage::WriteSmplPickle(dir + "/nan.pkl", bad);
  for (const auto& call : {+[](const std::string& p) { ProbeMotionFile(p, 60.0); },
                           +[](const std::string& p) { LoadMotionFile(p, 60.0); }}) {
    try {
      call(dir + "/nan.pkl");
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("nan.pkl"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ProbeMotionFile(dir + "/missing.pkl", 60.0), Error);
}

}  // namespace
}  // namespace choreo::indexer
