// storage/aist_layout: AIST++'s sequence names, music ids, tempo hints and name lists.
#include "storage/aist_layout.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::storage::aist {
namespace {

TEST(AistLayout, MusicIdIsTheFifthFieldWhenItIsOne) {
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_mBR0_ch01"), "mBR0");
  EXPECT_EQ(MusicId("gHO_sFM_c01_d20_mHO5_ch13"), "mHO5");
  EXPECT_EQ(MusicGenre(MusicId("gHO_sFM_c01_d20_mHO5_ch13")), "HO");
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_mBR12_ch01"), "") << "one digit: AIST++ has mXX0..mXX5";
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_mbr0_ch01"), "");
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_mBRx_ch01"), "");
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_xBR0_ch01"), "");
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04"), "");
  EXPECT_EQ(MusicId("gBR_sBM_cAll_d04_mBR0"), "mBR0");
  EXPECT_EQ(MusicId("softcat_sample"), "");
  EXPECT_EQ(MusicId(""), "");
}

// REFERENCE.md section 5: int(name[3]) * 10 + 80, or * 5 + 110 for mHO.
TEST(AistLayout, SequenceStyleIsTheGenreAndSituationFields) {
  const auto style = SequenceStyleOf("gBR_sBM_cAll_d04_mBR0_ch01");
  ASSERT_TRUE(style.has_value());
  EXPECT_EQ(style->genre, "gBR");
  EXPECT_EQ(style->situation, "sBM");
  EXPECT_EQ(SequenceStyleOf("gJS_sFM_cAll_d02_mJS4_ch09")->situation, "sFM");
  EXPECT_EQ(SequenceStyleOf("gJS_sFM")->genre, "gJS");
  EXPECT_FALSE(SequenceStyleOf("gJS").has_value()) << "no situation";
  EXPECT_FALSE(SequenceStyleOf("gbr_sBM_cAll").has_value());
  EXPECT_FALSE(SequenceStyleOf("gBR_xBM_cAll").has_value());
  EXPECT_FALSE(SequenceStyleOf("gBRK_sBM_cAll").has_value());
  EXPECT_FALSE(SequenceStyleOf("softcat_sample").has_value());
  EXPECT_FALSE(SequenceStyleOf("").has_value());
}

TEST(AistLayout, StartBpmFromTheMusicId) {
  EXPECT_EQ(StartBpm("mBR0"), 80.0);
  EXPECT_EQ(StartBpm("mBR5"), 130.0);
  EXPECT_EQ(StartBpm("mKR9"), 170.0);
  EXPECT_EQ(StartBpm("mHO0"), 110.0);
  EXPECT_EQ(StartBpm("mHO3"), 125.0);
  EXPECT_FALSE(StartBpm("song").has_value());
  EXPECT_FALSE(StartBpm("mBRx").has_value());
  EXPECT_FALSE(StartBpm("mBR10").has_value());
}

TEST(AistLayout, NameListsAndTheIgnoreList) {
  const std::string root = testing::ScratchDir();
  EXPECT_TRUE(ReadIgnoreList(root).empty()) << "no ignore list: nothing ignored";
  WriteFileAtomically(root + "/ignore_list.txt", " x_1 \n\n# a comment\ny_2\r\n");
  EXPECT_EQ(ReadIgnoreList(root), (std::set<std::string>{"x_1", "y_2"}));
  EXPECT_EQ(SplitFile(root, "train"), root + "/splits/crossmodal_train.txt");
  try {
    ReadNameList(SplitFile(root, "val"));
    FAIL() << "a missing list read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("crossmodal_val.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace choreo::storage::aist
