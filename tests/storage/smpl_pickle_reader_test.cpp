#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/smpl_pickle.h"
#include "tests/support/motion_refs.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

void RunPython(const std::string& dir, const std::string& script) {
  const auto result = testing::RunPython(script, {dir});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
}

ErrorKind KindOf(const std::string& bytes) {
  try {
    ParseSmplPickle(bytes, "hostile.pkl");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hostile.pkl"), std::string::npos) << e.what();
    return e.kind();
  }
  return ErrorKind::kInternal;  // no error: the caller expects one
}

std::string MessageOf(const std::string& bytes) {
  try {
    ParseSmplPickle(bytes, "hostile.pkl");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

SmplPickle Sample(int frames) {
  SmplPickle p;
  p.frames = frames;
  p.scaling = 2.0;
  p.loss = 0.5;
  for (int i = 0; i < frames * 72; ++i) p.poses.push_back(0.01 * (i % 300) - 1.0);
  for (int i = 0; i < frames * 3; ++i) p.trans.push_back(0.25 * i);
  return p;
}

TEST(SmplPickleReader, ReadsTheFiveRealMotionsLikeNumpy) {
  CHOREO_REQUIRE_SHARED();
  const H5File refs = H5File::OpenReadOnly(testing::MotionRefsPath());
  for (const testing::ReferenceMotion& m : testing::ReferenceMotions()) {
    SCOPED_TRACE(m.stem);
    const SmplPickle p = ReadSmplPickle(m.pickle_path);
    ASSERT_EQ(p.frames, m.frames);
    EXPECT_EQ(p.scaling.has_value(), m.aist);
    EXPECT_EQ(p.loss.has_value(), m.aist);
    const std::vector<double> poses = refs.Read<double>("/" + m.stem + "/poses_aa");
    const std::vector<double> trans = refs.Read<double>("/" + m.stem + "/trans");
    ASSERT_EQ(poses.size(), p.poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) ASSERT_EQ(p.poses[i], poses[i]) << i;
    // The reference divided float32 trans by float32 scaling in float64.
    const double scaling = p.scaling.value_or(1.0);
    for (std::size_t i = 0; i < trans.size(); ++i) {
      ASSERT_NEAR(p.trans[i] / scaling, trans[i], 1e-12) << i;
    }
  }
}

TEST(SmplPickleReader, SoftcatSampleHasFloat64PosesAndNoScaling) {
  CHOREO_REQUIRE_SHARED();
  const SmplPickle p = ReadSmplPickle(testing::ReferenceMotions()[4].pickle_path);
  EXPECT_FALSE(p.scaling.has_value());
  // float64 values are not all representable in float32: the reader kept full precision.
  bool beyond_float32 = false;
  for (double v : p.poses) beyond_float32 |= static_cast<double>(static_cast<float>(v)) != v;
  EXPECT_TRUE(beyond_float32);
}

TEST(SmplPickleReader, ReadsWhatTheWriterWrites) {
  const SmplPickle p = Sample(5);
  const SmplPickle back = ParseSmplPickle(SerializeSmplPickle(p), "memory");
  ASSERT_EQ(back.frames, 5);
  for (std::size_t i = 0; i < p.poses.size(); ++i) {
    EXPECT_EQ(back.poses[i], static_cast<double>(static_cast<float>(p.poses[i])));
  }
  EXPECT_EQ(back.trans, p.trans);
  EXPECT_EQ(back.scaling, 2.0);
  EXPECT_EQ(back.loss, 0.5);
}

// Every protocol numpy writes, both dtypes, both memory orders, both byte orders, numpy scalars.
TEST(SmplPickleReader, ReadsEveryProtocolAndLayoutNumpyWrites) {
  const std::string dir = testing::ScratchDir();
  RunPython(
      dir,
      "import pickle, numpy as np, sys\n"
      "d = sys.argv[1]\n"
      "poses = (np.arange(4 * 72) * 0.001 - 0.1).reshape(4, 72)\n"
      "trans = np.arange(12.0).reshape(4, 3) * 3.0\n"
      "cases = {\n"
      " 'p2': dict(smpl_poses=poses.astype(np.float32), smpl_trans=trans.astype(np.float32),\n"
      "            smpl_scaling=np.array([3.0], np.float32), smpl_loss=1.5),\n"
      " 'fortran': dict(smpl_poses=np.asfortranarray(poses), smpl_trans=np.asfortranarray(trans),\n"
      "            smpl_scaling=np.float64(3.0)),\n"
      " 'big': dict(smpl_poses=poses.astype('>f8').reshape(4, 24, 3), "
      "smpl_trans=trans.astype('>f4'),\n"
      "            smpl_scaling=3.0, name='not numeric'),\n"
      "}\n"
      "for name, value in cases.items():\n"
      "  for protocol in (2, 3, 4, 5):\n"
      "    with open(f'{d}/{name}_{protocol}.pkl', 'wb') as f: pickle.dump(value, f, protocol)\n");
  for (const std::string name : {"p2", "fortran", "big"}) {
    for (int protocol = 2; protocol <= 5; ++protocol) {
      const std::string path = dir + "/" + name + "_" + std::to_string(protocol) + ".pkl";
      SCOPED_TRACE(path);
      const SmplPickle p = ReadSmplPickle(path);
      ASSERT_EQ(p.frames, 4);
      for (int i = 0; i < 4 * 72; ++i) {
        const double expected = i * 0.001 - 0.1;
        ASSERT_NEAR(p.poses[i], expected, name == "p2" ? 1e-7 : 0.0) << i;
      }
      for (int i = 0; i < 12; ++i) ASSERT_EQ(p.trans[i], 3.0 * i) << i;
      ASSERT_TRUE(p.scaling.has_value());
      EXPECT_EQ(*p.scaling, 3.0);
      EXPECT_EQ(p.loss.has_value(), name == "p2");
    }
  }
}

TEST(SmplPickleReader, TruncatedAtEveryByteIsAFormatError) {
  const std::string bytes = SerializeSmplPickle(Sample(2));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    ASSERT_EQ(KindOf(bytes.substr(0, n)), ErrorKind::kFormat) << "prefix of " << n << " bytes";
  }
}

std::string Le(std::uint64_t v, int size) {
  std::string s;
  for (int i = 0; i < size; ++i) s += static_cast<char>(v >> (8 * i));
  return s;
}

TEST(SmplPickleReader, HugeDeclaredSizesAreRefusedBeforeAllocating) {
  const std::string proto = std::string("\x80\x04", 2);
  // BINBYTES8 / BINUNICODE8 / BYTEARRAY8 / BINUNICODE / FRAME claiming far more than is there.
  for (const std::string& op : {std::string("\x8e") + Le(std::uint64_t{1} << 62, 8),
                                std::string("\x8d") + Le(~std::uint64_t{0}, 8),
                                std::string("\x96") + Le(std::uint64_t{1} << 40, 8),
                                std::string("X") + Le(0xffffffffu, 4)}) {
    const std::string bytes = proto + op + "abc.";
    EXPECT_EQ(KindOf(bytes), ErrorKind::kFormat);
  }
  // An array whose shape claims 2^40 x 72 floats but carries 8 bytes; and one whose shape
  // product overflows 64 bits.
  const auto str = [](const std::string& text) {
    return "\x8c" + std::string(1, static_cast<char>(text.size())) + text;
  };
  const auto array_with_shape = [&](const std::string& shape) {
    return "\x80\x04}(" + str("smpl_poses") + str("numpy.core.multiarray") + str("_reconstruct") +
           "\x93" + str("numpy") + str("ndarray") + "\x93" +
           std::string(
               "K\x00\x85"
               "C\x01"
               "b\x87R(K\x01",
               11) +
           shape + str("numpy") + str("dtype") + "\x93" + str("f4") +
           std::string("K\x00K\x01\x87R(K\x03", 9) + str("<") +
           "NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xff" +
           std::string(
               "K\x00tb\x89"
               "C\x08",
               7) +
           "abcdefghtbu.";
  };
  // Control: a well-formed 2-element array reaches the layout check.
  EXPECT_NE(MessageOf(array_with_shape("K\x02\x85"))
                .find("no 'smpl_trans' in the pickle (keys: smpl_poses)"),
            std::string::npos)
      << MessageOf(array_with_shape("K\x02\x85"));
  for (const std::string& shape :
       {std::string("K\x02KH\x86"), "\x8a\x06" + Le(std::uint64_t{1} << 40, 6) + "KH\x86",
        "(\x8a\x05" + Le(std::uint64_t{1} << 33, 5) + "\x8a\x05" + Le(std::uint64_t{1} << 33, 5) +
            "\x8a\x05" + Le(std::uint64_t{1} << 33, 5) + "t"}) {
    EXPECT_NE(MessageOf(array_with_shape(shape)).find("bytes of data, found 8"), std::string::npos)
        << MessageOf(array_with_shape(shape));
  }
}

TEST(SmplPickleReader, HostilePicklesGiveClearErrors) {
  const std::string proto = std::string("\x80\x04", 2);
  const struct {
    std::string bytes;
    std::string message;
  } cases[] = {
      {"", "ends before"},
      {proto + "\x8c\x02os\x8c\x06system\x93.", "os.system"},
      {"cposix\nsystem\n(S'echo hi'\ntR.", "posix.system"},
      {"(dp0\nS'a'\np1\nI1\ns.", "unsupported opcode"},  // protocol 0 text
      {proto + "h\x05.", "never stored"},
      {proto + "u.", "no MARK"},
      {proto + "0.", "underflow"},
      {proto + "K\x01.", "not a dict"},
      {proto + "}K\x01K\x02s.", "dict key is a int"},
      {proto + std::string("}\x8c\x01"
                           "a]\x94h\x00"
                           "as.",
                           11),
       "no 'smpl_poses'"},  // list into itself
      {std::string("\x80\x09}.", 4), "protocol 9"},
      {proto + "\x97.", "out-of-band"},
      {proto + "}(\x8c\nsmpl_posesK\x01u.", "'smpl_poses' is () int64, expected floats"},
      {proto + "}(\x8c\nsmpl_poses\x8c\x01xu.", "not a numeric array"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    try {
      ParseSmplPickle(c.bytes, "hostile.pkl");
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kFormat);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("hostile.pkl"), std::string::npos) << e.what();
    }
  }
}

TEST(SmplPickleReader, ManyObjectsAndDeepMarksAreBounded) {
  const std::string proto = std::string("\x80\x04", 2);
  EXPECT_EQ(KindOf(proto + std::string(1 << 18, 'N') + "."), ErrorKind::kFormat);
  EXPECT_EQ(KindOf(proto + "N" + std::string(1 << 18, '2') + "."), ErrorKind::kFormat);
  EXPECT_NE(MessageOf(proto + std::string(1 << 18, '(') + ".").find("open MARKs"),
            std::string::npos);
  // A list appended to again and again with one memoised object: no new objects, but bounded.
  std::string appends = proto +
                        "]\x94N\x94"
                        "0";  // the list, None memoised and popped
  for (int i = 0; i < (1 << 20) + 8; ++i)
    appends += std::string(
        "h\x01"
        "a",
        3);
  EXPECT_NE(MessageOf(appends + ".").find("containers hold more than"), std::string::npos);
}

TEST(SmplPickleReader, WrongLayoutsNameTheKey) {
  const std::string dir = testing::ScratchDir();
  RunPython(dir,
            "import pickle, numpy as np, sys\n"
            "d = sys.argv[1]\n"
            "good = dict(smpl_poses=np.zeros((3, 72), np.float32), smpl_trans=np.zeros((3, 3), "
            "np.float32))\n"
            "bad = {\n"
            " 'shape': dict(good, smpl_poses=np.zeros((3, 70), np.float32)),\n"
            " 'frames': dict(good, smpl_trans=np.zeros((4, 3), np.float32)),\n"
            " 'ints': dict(good, smpl_poses=np.zeros((3, 72), np.int32)),\n"
            " 'complex': dict(good, smpl_poses=np.zeros((3, 72), np.complex64)),\n"
            " 'scaling': dict(good, smpl_scaling=np.zeros(2, np.float32)),\n"
            " 'zero': dict(good, smpl_scaling=0.0),\n"
            " 'objects': dict(good, smpl_poses=np.array([None] * 3, dtype=object)),\n"
            "}\n"
            "for name, value in bad.items():\n"
            "  with open(f'{d}/{name}.pkl', 'wb') as f: pickle.dump(value, f, 4)\n");
  const std::pair<std::string, std::string> cases[] = {
      {"shape", "smpl_poses is (3, 70) float32"},
      {"frames", "smpl_trans has 4 frames"},
      {"ints", "expected floats"},
      {"complex", "unsupported dtype 'c8'"},
      {"scaling", "expected one number"},
      {"zero", "positive"},
      {"objects", "unsupported dtype 'O8'"},
  };
  for (const auto& [name, message] : cases) {
    const std::string path = dir + "/" + name + ".pkl";
    try {
      ReadSmplPickle(path);
      ADD_FAILURE() << name << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(SmplPickleReader, MissingFileIsNotFound) {
  try {
    ReadSmplPickle(testing::ScratchDir() + "/absent.pkl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
  }
}

}  // namespace
}  // namespace choreo::storage
