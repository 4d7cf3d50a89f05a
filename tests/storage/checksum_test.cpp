#include "storage/checksum.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

// Reference digests from the xxHash library (libxxhash 0.8.1, XXH64).
TEST(Checksum, MatchesReferenceXxh64) {
  EXPECT_EQ(Xxh64Digest("", 0), 0xef46db3751d8e999ull);
  EXPECT_EQ(Xxh64Digest("abc", 3), 0x44bc2cf5ad770999ull);
  const std::string nobody = "Nobody inspects the spammish repetition";
  EXPECT_EQ(Xxh64Digest(nobody.data(), nobody.size()), 0xfbcea83c8a378bf1ull);
  EXPECT_EQ(Xxh64Digest(nobody.data(), nobody.size(), 7), 0x26f1aeb39b9b1f5full);
  std::string bytes;
  for (int r = 0; r < 5; ++r)
    for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  bytes += "xyz";
  EXPECT_EQ(Xxh64Digest(bytes.data(), bytes.size()), 0xafd18a3957d3670aull);
  EXPECT_EQ(BytesChecksum(bytes), "xxh64:afd18a3957d3670a");
}

TEST(Checksum, StreamingEqualsOneShotForAnySplit) {
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>((i * 37 + 11) & 0xff);
  const std::uint64_t whole = Xxh64Digest(bytes.data(), bytes.size());
  for (std::size_t step : {1, 3, 7, 31, 32, 33, 100, 999}) {
    Xxh64 state;
    for (std::size_t at = 0; at < bytes.size(); at += step) {
      state.Update(bytes.data() + at, std::min(step, bytes.size() - at));
    }
    EXPECT_EQ(state.Digest(), whole) << "step " << step;
  }
}

TEST(Checksum, FileChecksumReadsTheBytesAndNamesAMissingFile) {
  const std::string dir = testing::ScratchDir();
  std::string bytes(3 << 20, 'a');  // larger than one read block
  bytes[12345] = 'b';
  WriteFileAtomically(dir + "/f.bin", bytes);
  EXPECT_EQ(FileChecksum(dir + "/f.bin"), BytesChecksum(bytes));
  try {
    FileChecksum(dir + "/missing.bin");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("missing.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace choreo::storage
