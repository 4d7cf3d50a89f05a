#include "storage/checksum.h"

#include <gtest/gtest.h>

#include <cstdint>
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

// Bytes of a 64-bit LCG's top byte: every input length below exercises another tail path.
std::string Pattern(std::size_t n) {
  std::string s(n, '\0');
  std::uint64_t x = 0x2545F4914F6CDD1Dull;
  for (char& c : s) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    c = static_cast<char>(x >> 56);
  }
  return s;
}

// The digests choreo's earlier, hand-written XXH64 gave (the checksums of every manifest written
// before it used libxxhash), so those databases still open.
TEST(Checksum, MatchesTheDigestsOfTheEarlierImplementation) {
  const struct {
    std::size_t bytes;
    const char* checksum;
    std::uint64_t seed7;
  } expected[] = {
      {1, "xxh64:5c80c09683041123", 0xd6bd77f2dd6d3cebull},
      {4, "xxh64:7c7be356085fd50d", 0xc98ddbadbbe38567ull},
      {8, "xxh64:9b08dddf99702105", 0x023b8ad3dc49feb6ull},
      {31, "xxh64:e530efd5af8952eb", 0x7334c21f286451a4ull},
      {32, "xxh64:5cd5bdc51048fa83", 0x992e2f8db8e8b46full},
      {33, "xxh64:70ec3a3d89e0da94", 0xa7c05393d2dfcb10ull},
      {63, "xxh64:86becafcffabc686", 0x7c21a6a718ca0ef1ull},
      {100, "xxh64:44ac65192f4aeba7", 0xfc248bf42f327f7dull},
      {1000, "xxh64:7e8936d0df527f64", 0x3f76a502c48aa54full},
      {(3 << 20) + 37, "xxh64:69968b85a0ee174e", 0x98c8293a4cca4029ull},
  };
  for (const auto& e : expected) {
    const std::string bytes = Pattern(e.bytes);
    EXPECT_EQ(BytesChecksum(bytes), e.checksum) << e.bytes << " bytes";
    EXPECT_EQ(Xxh64Digest(bytes.data(), bytes.size(), 7), e.seed7) << e.bytes << " bytes";
  }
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
