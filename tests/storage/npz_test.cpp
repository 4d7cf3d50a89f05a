#include "storage/npz.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

void RunNumpy(const std::string& dir, const std::string& script) {
  const auto result = testing::RunPython(script, {dir});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
}

SmplPickle SamplePickle(int frames) {
  SmplPickle p;
  p.frames = frames;
  p.scaling = 1.5;
  p.loss = 0.25;
  for (int i = 0; i < frames * 72; ++i) p.poses.push_back(0.5 - 0.001 * i);
  for (int i = 0; i < frames * 3; ++i) p.trans.push_back(0.125 * i);
  return p;
}

std::string NpzErrorOf(const std::string& bytes) {
  try {
    ParseNpz(bytes, "bad.npz");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.npz"), std::string::npos) << e.what();
    return e.what();
  }
  return "no error";
}

TEST(Npz, ReadsWhatNumpyWritesStoredAndDeflated) {
  const std::string dir = testing::ScratchDir();
  RunNumpy(dir,
           "import numpy as np, sys\n"
           "d = sys.argv[1]\n"
           "a = (np.arange(5 * 72) * 0.01).reshape(5, 72)\n"
           "kw = dict(smpl_poses=a.astype(np.float32), smpl_trans=np.asfortranarray(np.ones((5, "
           "3)) * 2),\n"
           "          smpl_scaling=np.array([2.0], np.float32), fps=np.float64(30), "
           "gender=np.array('female'))\n"
           "np.savez(d + '/stored.npz', **kw)\n"
           "np.savez_compressed(d + '/deflated.npz', **kw)\n");
  for (const std::string name : {"stored", "deflated"}) {
    SCOPED_TRACE(name);
    const NumpyDict dict = ReadNpz(dir + "/" + name + ".npz");
    ASSERT_EQ(dict.arrays.count("smpl_poses"), 1u);
    EXPECT_EQ(dict.arrays.at("smpl_poses").Describe(), "(5, 72) float32");
    EXPECT_EQ(dict.other_keys, std::vector<std::string>{"gender"});
    const SmplPickle p = ReadSmplNpz(dir + "/" + name + ".npz");
    ASSERT_EQ(p.frames, 5);
    for (int i = 0; i < 5 * 72; ++i) ASSERT_NEAR(p.poses[i], i * 0.01, 1e-6);
    for (double t : p.trans) ASSERT_EQ(t, 2.0);
    EXPECT_EQ(p.scaling, 2.0);
    EXPECT_EQ(p.fps, 30.0);
  }
}

TEST(Npz, WriterOutputLoadsInNumpyAndIsDeterministic) {
  const std::string dir = testing::ScratchDir();
  WriteSmplNpz(dir + "/m.npz", SamplePickle(7), 60.0);
  RunNumpy(
      dir,
      "import numpy as np, sys\n"
      "z = np.load(sys.argv[1] + '/m.npz')\n"
      "assert sorted(z.files) == ['fps', 'smpl_loss', 'smpl_poses', 'smpl_scaling', 'smpl_trans'], "
      "z.files\n"
      "assert z['smpl_poses'].shape == (7, 72) and z['smpl_poses'].dtype == np.float32\n"
      "assert z['smpl_trans'].shape == (7, 3) and z['smpl_scaling'].shape == (1,)\n"
      "assert np.allclose(z['smpl_poses'].ravel(), 0.5 - 0.001 * np.arange(7 * 72), atol=1e-6)\n"
      "assert float(z['fps']) == 60.0 and float(z['smpl_loss']) == 0.25\n");
  EXPECT_EQ(SerializeNpz({{"a", NumpyArray{{'f', 8, false}, {2}, {1.0, 2.0}}}}),
            SerializeNpz({{"a", NumpyArray{{'f', 8, false}, {2}, {1.0, 2.0}}}}));
  const SmplPickle back = ReadSmplNpz(dir + "/m.npz");
  EXPECT_EQ(back.frames, 7);
  EXPECT_EQ(back.loss, 0.25);
}

TEST(Npz, TruncatedAtEveryByteIsAFormatError) {
  const std::string dir = testing::ScratchDir();
  WriteSmplNpz(dir + "/m.npz", SamplePickle(1), 60.0);
  const std::string bytes = ReadFile(dir + "/m.npz");
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    ASSERT_NE(NpzErrorOf(bytes.substr(0, n)), "no error") << n;
  }
}

// Offsets inside the writer's one-member archive: local header 30 + name, then data.
std::string OneMember() {
  return SerializeNpz({{"x", NumpyArray{{'f', 4, false}, {3}, {1.0, 2.0, 3.0}}}});
}

void Put32(std::string* s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*s)[at + i] = static_cast<char>(v >> (8 * i));
}

TEST(Npz, CorruptAndHostileArchivesGiveClearErrors) {
  const std::string good = OneMember();
  ASSERT_EQ(ParseNpz(good, "good.npz").arrays.at("x").values, (std::vector<double>{1, 2, 3}));
  const std::size_t directory = good.size() - 22 - 46 - 5;  // central entry of "x.npy"
  ASSERT_EQ(good.substr(directory, 4), std::string("PK\x01\x02", 4));

  std::string flipped = good;
  flipped[30 + 5 + 64 + 2] ^= 0x40;  // a data byte
  EXPECT_NE(NpzErrorOf(flipped).find("CRC-32"), std::string::npos);

  std::string huge = good;  // deflated member claiming 2^32-1 bytes from a handful
  huge[directory + 10] = 8;
  Put32(&huge, directory + 24, 0xfffffff0u);
  EXPECT_NE(NpzErrorOf(huge).find("claims"), std::string::npos) << NpzErrorOf(huge);

  std::string zip64 = good;  // sizes overflowed to the zip64 field that is not there
  Put32(&zip64, directory + 24, 0xffffffffu);
  EXPECT_NE(NpzErrorOf(zip64).find("zip64"), std::string::npos) << NpzErrorOf(zip64);

  std::string encrypted = good;
  encrypted[directory + 8] = 1;
  EXPECT_NE(NpzErrorOf(encrypted).find("encrypted"), std::string::npos);

  std::string bzip2 = good;
  bzip2[directory + 10] = 12;
  EXPECT_NE(NpzErrorOf(bzip2).find("compression method 12"), std::string::npos);

  std::string far = good;  // central directory offset past the end
  Put32(&far, good.size() - 6, 0x7fffffffu);
  EXPECT_NE(NpzErrorOf(far).find("past the end"), std::string::npos);

  std::string many = good;  // 65535 members in a directory of one
  many[good.size() - 12] = static_cast<char>(0xff),
                     many[good.size() - 11] = static_cast<char>(0xff);
  EXPECT_NE(NpzErrorOf(many).find("too many"), std::string::npos);

  EXPECT_NE(
      NpzErrorOf("PK\x03\x04 this is not really a zip archive").find("end-of-central-directory"),
      std::string::npos);
}

// A one-member stored zip around a hand-made .npy, with a correct CRC.
std::string StoredZip(const std::string& npy) {
  const auto le = [](std::string* s, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) *s += static_cast<char>(v >> (8 * i));
  };
  const auto crc =
      crc32(0L, reinterpret_cast<const Bytef*>(npy.data()), static_cast<uInt>(npy.size()));
  std::string fields, zip;
  le(&fields, 20, 2), le(&fields, 0, 2), le(&fields, 0, 2), le(&fields, 0, 2), le(&fields, 0, 2);
  le(&fields, crc, 4), le(&fields, npy.size(), 4), le(&fields, npy.size(), 4), le(&fields, 5, 2);
  le(&fields, 0, 2);
  le(&zip, 0x04034b50, 4);
  zip += fields + "x.npy" + npy;
  const std::size_t directory = zip.size();
  le(&zip, 0x02014b50, 4), le(&zip, 20, 2);
  zip += fields;
  le(&zip, 0, 2), le(&zip, 0, 2), le(&zip, 0, 2), le(&zip, 0, 4), le(&zip, 0, 4);
  zip += "x.npy";
  const std::size_t directory_size = zip.size() - directory;
  le(&zip, 0x06054b50, 4), le(&zip, 0, 4), le(&zip, 1, 2), le(&zip, 1, 2);
  le(&zip, directory_size, 4), le(&zip, directory, 4), le(&zip, 0, 2);
  return zip;
}

TEST(Npz, MalformedNpyMembers) {
  const auto archive_with = StoredZip;
  const auto npy = [](const std::string& header, const std::string& data) {
    std::string out("\x93NUMPY\x01\x00", 8);
    out += static_cast<char>(header.size()), out += '\0';
    return out + header + data;
  };
  const std::string data(12, '\0');
  EXPECT_EQ(
      ParseNpz(archive_with(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", data)),
               "ok.npz")
          .arrays.at("x")
          .size(),
      3u);
  const std::pair<std::string, std::string> cases[] = {
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", data), "needs 16 bytes"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999,), }", data),
       "needs 399999999996 bytes of data"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999,), }", data),
       "too large"},
      {npy("{'descr': '<f4', 'fortran_order': Maybe, 'shape': (3,), }", data), "True or False"},
      {npy("{'descr': '<f4', 'shape': (3,), }", data), "lacks"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), 'extra': 1}", data),
       "unknown header key"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3,", data), "expected"},
      {"\x93NUMPX" + std::string(10, '\0'), "bad magic"},
      {std::string("\x93NUMPY\x01\x00\xff\x00", 10), "runs past the end"},
  };
  for (const auto& [member, message] : cases) {
    const std::string what = NpzErrorOf(archive_with(member));
    EXPECT_NE(what.find(message), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace choreo::storage
