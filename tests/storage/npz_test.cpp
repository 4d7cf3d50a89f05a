#include "storage/npz.h"

#include <gtest/gtest.h>
#include <zip.h>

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

// numpy's stored and deflated archives, and two zip features numpy.load reads that choreo's writer
// never uses: zip64 extra fields on stored members (Python's force_zip64) and data descriptors (an
// archive written to a stream that cannot seek back).
TEST(Npz, ReadsWhatNumpyAndZipfileWrite) {
  const std::string dir = testing::ScratchDir();
  RunNumpy(
      dir,
      "import io, sys, zipfile, numpy as np\n"
      "d = sys.argv[1]\n"
      "a = (np.arange(5 * 72) * 0.01).reshape(5, 72)\n"
      "kw = dict(smpl_poses=a.astype(np.float32), smpl_trans=np.asfortranarray(np.ones((5, "
      "3)) * 2),\n"
      "          smpl_scaling=np.array([2.0], np.float32), fps=np.float64(30), "
      "gender=np.array('female'))\n"
      "np.savez(d + '/stored.npz', **kw)\n"
      "np.savez_compressed(d + '/deflated.npz', **kw)\n"
      "def npy(a):\n"
      "    b = io.BytesIO(); np.save(b, a); return b.getvalue()\n"
      "with zipfile.ZipFile(d + '/zip64.npz', 'w', zipfile.ZIP_STORED) as z:\n"
      "    for k, a in kw.items():\n"
      "        with z.open(k + '.npy', 'w', force_zip64=True) as f: f.write(npy(a))\n"
      "class Stream(io.RawIOBase):\n"
      "    def __init__(self): self.b = bytearray()\n"
      "    def writable(self): return True\n"
      "    def write(self, x): self.b += x; return len(x)\n"
      "s = Stream()\n"
      "with zipfile.ZipFile(s, 'w', zipfile.ZIP_DEFLATED) as z:\n"
      "    for k, a in kw.items(): z.writestr(k + '.npy', npy(a))\n"
      "open(d + '/descriptor.npz', 'wb').write(bytes(s.b))\n"
      "assert all(i.flag_bits & 8 for i in zipfile.ZipFile(d + '/descriptor.npz').infolist())\n");
  for (const std::string name : {"stored", "deflated", "zip64", "descriptor"}) {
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
  const std::string one = SerializeNpz({{"a", NumpyArray{{'f', 8, false}, {2}, {1.0, 2.0}}}});
  EXPECT_EQ(one, SerializeNpz({{"a", NumpyArray{{'f', 8, false}, {2}, {1.0, 2.0}}}}));
  // Stored, dated 1980-01-01 00:00 as numpy.savez dates members, not by the clock.
  EXPECT_EQ(one.substr(8, 6), std::string("\0\0\0\0\x21\0", 6));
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

void PutLe(std::string* s, std::size_t at, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) (*s)[at + i] = static_cast<char>(v >> (8 * i));
}

// Sets a field of the one member's local header (offset `local_field` from its start) and the
// same field of its central directory entry (2 bytes further on, after "version made by"), so the
// archive stays self-consistent and reaches the reader's checks of the member itself.
std::string WithMemberField(const std::string& zip, std::size_t local_field, std::uint32_t value,
                            int bytes) {
  const std::size_t directory = zip.size() - 22 - 46 - 5;  // central entry of "x.npy"
  std::string out = zip;
  PutLe(&out, local_field, value, bytes);
  PutLe(&out, directory + local_field + 2, value, bytes);
  return out;
}

TEST(Npz, CorruptAndHostileArchivesGiveClearErrors) {
  const std::string good = OneMember();
  ASSERT_EQ(ParseNpz(good, "good.npz").arrays.at("x").values, (std::vector<double>{1, 2, 3}));
  const std::size_t directory = good.size() - 22 - 46 - 5;
  ASSERT_EQ(good.substr(directory, 4), std::string("PK\x01\x02", 4));
  constexpr std::size_t kFlags = 6, kMethod = 8, kUncompressedSize = 22;

  std::string flipped = good;
  flipped[30 + 5 + 64 + 2] ^= 0x40;  // a data byte
  EXPECT_NE(NpzErrorOf(flipped).find("CRC-32"), std::string::npos) << NpzErrorOf(flipped);

  // A deflated member claiming 2^32-16 bytes from a handful: refused before allocating them.
  const std::string huge =
      WithMemberField(WithMemberField(good, kMethod, 8, 2), kUncompressedSize, 0xfffffff0u, 4);
  EXPECT_NE(NpzErrorOf(huge).find("claims 4294967280 bytes"), std::string::npos)
      << NpzErrorOf(huge);

  // Sizes overflowed to the zip64 field that is not there.
  const std::string zip64 = WithMemberField(good, kUncompressedSize, 0xffffffffu, 4);
  EXPECT_NE(NpzErrorOf(zip64).find("zip64 record it lacks"), std::string::npos)
      << NpzErrorOf(zip64);

  const std::string encrypted = WithMemberField(good, kFlags, 1, 2);
  EXPECT_NE(NpzErrorOf(encrypted).find("'x.npy' is encrypted"), std::string::npos)
      << NpzErrorOf(encrypted);

  const std::string bzip2 = WithMemberField(good, kMethod, 12, 2);
  EXPECT_NE(NpzErrorOf(bzip2).find("compression method 12"), std::string::npos)
      << NpzErrorOf(bzip2);

  std::string central_only = good;  // the central entry's size differs from the local header's
  PutLe(&central_only, directory + 24, 13, 4);
  EXPECT_NE(NpzErrorOf(central_only).find("contradict"), std::string::npos)
      << NpzErrorOf(central_only);

  std::string far = good;  // central directory offset past the end
  PutLe(&far, good.size() - 6, 0x7fffffffu, 4);
  EXPECT_NE(NpzErrorOf(far).find("past the end"), std::string::npos) << NpzErrorOf(far);

  std::string many = good;  // 65535 members in a directory of one
  PutLe(&many, good.size() - 12, 0xffff, 2);
  EXPECT_NE(NpzErrorOf(many).find("end-of-central-directory"), std::string::npos)
      << NpzErrorOf(many);

  EXPECT_NE(
      NpzErrorOf("PK\x03\x04 this is not really a zip archive").find("end-of-central-directory"),
      std::string::npos);
  EXPECT_NE(NpzErrorOf("").find("empty"), std::string::npos);  // libzip alone opens it
}

// A one-member stored zip around a hand-made .npy, written by libzip.
std::string StoredZip(const std::string& npy) {
  zip_source_t* buffer = zip_source_buffer_create(nullptr, 0, 0, nullptr);
  zip_t* archive = zip_open_from_source(buffer, ZIP_TRUNCATE, nullptr);
  EXPECT_NE(archive, nullptr);
  zip_source_keep(buffer);
  zip_source_t* member = zip_source_buffer(archive, npy.data(), npy.size(), 0);
  EXPECT_EQ(zip_file_add(archive, "x.npy", member, 0), 0);
  EXPECT_EQ(zip_close(archive), 0);
  zip_stat_t st;
  EXPECT_EQ(zip_source_stat(buffer, &st), 0);
  std::string zip(st.size, '\0');
  EXPECT_EQ(zip_source_open(buffer), 0);
  EXPECT_EQ(zip_source_read(buffer, zip.data(), zip.size()), static_cast<zip_int64_t>(st.size));
  zip_source_close(buffer);
  zip_source_free(buffer);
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
