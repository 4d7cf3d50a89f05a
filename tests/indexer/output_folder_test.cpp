#include "indexer/output_folder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

TEST(OutputFolder, LocksCleansAndRefusesForeignFolders) {
  const std::string dir = testing::ScratchDir();
  const std::string db = dir + "/db";
  {
    OutputFolder folder(db);
    EXPECT_TRUE(fs::is_directory(db));
    EXPECT_THROW(OutputFolder second(db), Error);  // a concurrent build is refused
  }
  EXPECT_NO_THROW(OutputFolder again(db));  // the lock went with the first

  storage::WriteFileAtomically(db + "/shard-00000.h5", "a");
  storage::WriteFileAtomically(db + "/shard-00001.h5", "b");
  storage::WriteFileAtomically(db + "/shard-00002.h5", "c");
  storage::WriteFileAtomically(db + "/shard-00003.h5.tmp-123", "half");
  storage::WriteFileAtomically(db + "/.cache/music/x.h5.tmp-9-1", "half");
  storage::WriteFileAtomically(db + "/manifest.json", "{}");
  {
    OutputFolder folder(db);
    EXPECT_FALSE(fs::exists(db + "/shard-00003.h5.tmp-123"));
    EXPECT_FALSE(fs::exists(db + "/.cache/music/x.h5.tmp-9-1"));
    folder.RemoveShardsFrom(1);
    EXPECT_TRUE(fs::exists(db + "/shard-00000.h5"));
    EXPECT_FALSE(fs::exists(db + "/shard-00001.h5"));
    EXPECT_FALSE(fs::exists(db + "/shard-00002.h5"));
    folder.RemoveManifest();
    EXPECT_FALSE(fs::exists(db + "/manifest.json"));
  }

  storage::WriteFileAtomically(dir + "/home/thesis.tex", "precious");
  EXPECT_THROW(OutputFolder foreign(dir + "/home"), Error);
  EXPECT_TRUE(fs::exists(dir + "/home/thesis.tex"));
  storage::WriteFileAtomically(dir + "/file", "x");
  EXPECT_THROW(OutputFolder not_a_folder(dir + "/file"), Error);
}

}  // namespace
}  // namespace choreo::indexer
