// Seeded mutation fuzzing of the motion readers (pickle, NPZ, BVH). Every mutated file must either
// parse or throw choreo::Error: no crash, no other exception, and (under the ASan build of
// scripts/check.sh) no leak or out-of-bounds access.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/util/random.h"
#include "storage/bvh.h"
#include "storage/file_util.h"
#include "storage/npz.h"
#include "storage/smpl_pickle.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

constexpr int kMutationsPerSeed = 2500;

std::string Mutate(const std::string& seed, util::Random& rng, bool text) {
  std::string s = seed;
  const auto pick = [&](std::size_t n) {
    return n == 0 ? 0 : static_cast<std::size_t>(rng.Bits() % n);
  };
  const int operations = 1 + static_cast<int>(rng.Bits() % 4);
  static const std::uint64_t kInteresting[] = {
      0, 1, 0x7f, 0x80, 0xff, 0x7fffffff, 0xffffffff, std::uint64_t{1} << 62, ~std::uint64_t{0}};
  static const char* kTokens[] = {
      "999999999999", "-1",       "nan",    "1e308",      "{",         "}",
      "JOINT x",      "End Site", "MOTION", "CHANNELS 6", "Frames: 7", ""};
  for (int op = 0; op < operations; ++op) {
    const std::size_t at = pick(s.size());
    switch (rng.Bits() % (text ? 8 : 6)) {
      case 0:
        if (!s.empty()) s[at] = static_cast<char>(s[at] ^ (1 << (rng.Bits() % 8)));
        break;
      case 1:
        if (!s.empty()) s[at] = static_cast<char>(rng.Bits());
        break;
      case 2: {  // an interesting little-endian integer over the bytes here
        const std::uint64_t v = kInteresting[pick(std::size(kInteresting))];
        for (int b = 0; b < 8 && at + b < s.size(); ++b)
          s[at + b] = static_cast<char>(v >> (8 * b));
        break;
      }
      case 3: s.insert(at, std::string(1 + pick(16), static_cast<char>(rng.Bits()))); break;
      case 4: s.erase(at, 1 + pick(64)); break;
      case 5: {
        const std::size_t length = std::min<std::size_t>(1 + pick(256), s.size() - at);
        s.insert(pick(s.size()), s.substr(at, length));
        break;
      }
      case 6: s.insert(at, std::string(" ") + kTokens[pick(std::size(kTokens))] + " "); break;
      default: {  // drop or repeat a whole line
        const std::size_t begin = s.rfind('\n', at) == std::string::npos ? 0 : s.rfind('\n', at);
        const std::size_t end = s.find('\n', at) == std::string::npos ? s.size() : s.find('\n', at);
        if (rng.Bits() % 2) {
          s.erase(begin, end - begin);
        } else {
          s.insert(begin, s.substr(begin, end - begin));
        }
      }
    }
  }
  if (rng.Bits() % 8 == 0) s.resize(pick(s.size() + 1));
  return s;
}

// Returns how many mutations parsed (the rest threw choreo::Error).
template <typename Parse>
int Fuzz(const std::string& seed, std::uint64_t rng_seed, bool text, Parse parse) {
  util::Random rng(rng_seed);
  int parsed = 0;
  for (int i = 0; i < kMutationsPerSeed; ++i) {
    const std::string input = Mutate(seed, rng, text);
    try {
      parse(input);
      ++parsed;
    } catch (const Error&) {
    }
  }
  return parsed;
}

SmplPickle Small() {
  return SmplFromMotion(testing::RandomMotion(3, 21));
}

TEST(MotionFuzz, Pickles) {
  const std::string dir = testing::ScratchDir();
  const auto python = testing::RunPython(
      "import pickle, numpy as np, sys\n"
      "d = dict(smpl_poses=np.zeros((2, 72)), smpl_trans=np.ones((2, 3), np.float32),\n"
      "         smpl_scaling=np.float32(2), smpl_loss=0.5)\n"
      "for p in (2, 5): pickle.dump(d, open(f'{sys.argv[1]}/p{p}.pkl', 'wb'), p)\n",
      {dir});
  ASSERT_EQ(python.exit_code, 0) << python.err;
  const auto parse = [](const std::string& bytes) { ParseSmplPickle(bytes, "fuzz.pkl"); };
  int parsed = Fuzz(SerializeSmplPickle(Small()), 1, false, parse);
  parsed += Fuzz(ReadFile(dir + "/p2.pkl"), 2, false, parse);
  parsed += Fuzz(ReadFile(dir + "/p5.pkl"), 3, false, parse);
  EXPECT_GT(parsed, 0);  // some mutations (inside float data) still read
}

TEST(MotionFuzz, Npz) {
  const std::string dir = testing::ScratchDir();
  WriteSmplNpz(dir + "/stored.npz", Small(), 60.0);
  const auto python = testing::RunPython(
      "import numpy as np, sys\n"
      "np.savez_compressed(sys.argv[1] + '/deflated.npz', smpl_poses=np.zeros((2, 72)),\n"
      "                    smpl_trans=np.ones((2, 3)))\n",
      {dir});
  ASSERT_EQ(python.exit_code, 0) << python.err;
  const auto parse = [](const std::string& bytes) { ParseNpz(bytes, "fuzz.npz"); };
  int parsed = Fuzz(ReadFile(dir + "/stored.npz"), 4, false, parse);
  parsed += Fuzz(ReadFile(dir + "/deflated.npz"), 5, false, parse);
  EXPECT_GT(parsed, 0);
}

TEST(MotionFuzz, Bvh) {
  const std::string seed = SerializeBvh(testing::RandomMotion(2, 22));
  const int parsed =
      Fuzz(seed, 6, true, [](const std::string& text) { ParseBvh(text, "fuzz.bvh"); });
  EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace choreo::storage
