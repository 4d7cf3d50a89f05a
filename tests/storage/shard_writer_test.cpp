#include "storage/shard_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/checksum.h"
#include "storage/database_schema.h"
#include "storage/file_util.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {
namespace fs = std::filesystem;

ShardContent OneTrackShard(int gzip_hint = 0) {
  ShardContent c;
  c.index = 3;
  c.first_track = 7;
  c.first_segment = 11;
  c.clusters = 5;
  c.build_key = "abc" + std::to_string(gzip_hint);
  c.tracks.push_back(testdata::MakeTrack("gBR_sBM_cAll_d04_mBR0_ch01", 90, 0, 7, 11, 5));
  return c;
}

TEST(ShardWriter, WritesDeterministicBytesAndReportsTheChecksum) {
  const std::string scratch = testing::ScratchDir();
  const std::string a = scratch + "/a", b = scratch + "/b", c = scratch + "/c";
  const ShardRecord ra = WriteShard(a, OneTrackShard());
  const ShardRecord rb = WriteShard(b, OneTrackShard());
  EXPECT_EQ(ra.file, "shard-00003.h5");
  EXPECT_EQ(ReadFile(a + "/shard-00003.h5"), ReadFile(b + "/shard-00003.h5"));
  EXPECT_EQ(ra.checksum, FileChecksum(a + "/shard-00003.h5"));
  EXPECT_EQ(ra.bytes, fs::file_size(a + "/shard-00003.h5"));
  EXPECT_EQ(ra.first_track, 7);
  EXPECT_EQ(ra.track_count, 1);
  EXPECT_EQ(ra.first_segment, 11);
  EXPECT_EQ(ra.segment_count, 4);  // beats 5, 25, 45, 65, 85
  EXPECT_EQ(ra.frames, 90);
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    const std::string name = fs::relative(entry.path(), a).string();
    EXPECT_TRUE(name == "shard-00003.h5" || name == ".build" || name == ".build/shard-00003.json")
        << "left behind: " << entry.path();
  }
  // Compression changes the bytes, not the content.
  ShardWriteOptions gzip;
  gzip.gzip_level = 4;
  WriteShard(c, OneTrackShard(), gzip);
  EXPECT_NE(ReadFile(a + "/shard-00003.h5"), ReadFile(c + "/shard-00003.h5"));
}

TEST(ShardWriter, FinishedShardNeedsTheSameBuildKey) {
  const std::string dir = testing::ScratchDir();
  EXPECT_FALSE(FinishedShard(dir, 3, "abc0").has_value());
  const ShardRecord written = WriteShard(dir, OneTrackShard());
  const auto found = FinishedShard(dir, 3, "abc0");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->checksum, written.checksum);
  EXPECT_EQ(found->bytes, written.bytes);
  EXPECT_EQ(found->first_segment, 11);
  EXPECT_EQ(found->segment_count, 4);
  EXPECT_EQ(found->frames, 90);
  EXPECT_FALSE(FinishedShard(dir, 3, "another key").has_value());
  WriteFileAtomically(dir + "/shard-00004.h5", "truncated junk");
  EXPECT_FALSE(FinishedShard(dir, 4, "abc0").has_value());
}

// Issue 17: a shard is finished only while it has the size and checksum its build recorded.
TEST(ShardWriter, FinishedShardMustMatchItsBuildRecord) {
  const std::string dir = testing::ScratchDir();
  WriteShard(dir, OneTrackShard());
  const std::string shard = dir + "/shard-00003.h5";
  const nlohmann::json record = nlohmann::json::parse(ReadFile(schema::BuildRecordPath(dir, 3)));
  EXPECT_EQ(record["checksum"], FileChecksum(shard));
  EXPECT_EQ(record["build_key"], "abc0");
  std::string bytes = ReadFile(shard);
  bytes[bytes.size() / 2] ^= 0x10;  // a flipped byte that HDF5 may well read without a word
  WriteFileAtomically(shard, bytes);
  EXPECT_FALSE(FinishedShard(dir, 3, "abc0").has_value());
  WriteShard(dir, OneTrackShard());
  ASSERT_TRUE(FinishedShard(dir, 3, "abc0").has_value());
  fs::remove(schema::BuildRecordPath(dir, 3));  // no record: not this build's
  EXPECT_FALSE(FinishedShard(dir, 3, "abc0").has_value());
}

TEST(ShardWriter, H5dumpOpensTheShard) {
  const std::string dir = testing::ScratchDir();
  WriteShard(dir, OneTrackShard());
  const testing::RunResult r = testing::RunShell("h5dump -H '" + dir + "/shard-00003.h5'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name :
       {"GROUP \"tracks\"", "name", "segments", "histogram", "000007", "rotation", "labels"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace choreo::storage
