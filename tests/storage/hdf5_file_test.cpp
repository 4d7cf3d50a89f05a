#include "storage/hdf5_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteSample(const std::string& path) {
  H5File file = H5File::Create(path);
  file.Write<float>("/a/floats", std::vector<float>{1.5f, -2.0f, 3.25f, 4.0f, 5.0f, 6.0f}, {2, 3});
  file.Write<std::int64_t>("/b/ints", std::vector<std::int64_t>{7, 8, 9});
  file.Write<double>("/compressed", std::vector<double>(1000, 0.5), {1000}, DatasetOptions{4, 0});
  file.WriteStrings("/names", {"gBR_sBM_cAll_d04_mBR2_ch08", "", "ümlaut"});
  file.SetAttribute("/", "fps", 60.0);
  file.SetAttribute("/", "count", std::int64_t{42});
  file.SetAttribute("/a/floats", "layout", "frames x joints");
  file.Close();
}

TEST(H5File, RoundTripsDatasetsAndAttributes) {
  const std::string path = testing::ScratchDir() + "/sample.h5";
  WriteSample(path);
  const H5File file = H5File::OpenReadOnly(path);
  Dims dims;
  EXPECT_EQ(file.Read<float>("/a/floats", &dims),
            (std::vector<float>{1.5f, -2.0f, 3.25f, 4.0f, 5.0f, 6.0f}));
  EXPECT_EQ(dims, (Dims{2, 3}));
  // Stored float, read as double: HDF5 converts.
  EXPECT_DOUBLE_EQ(file.Read<double>("/a/floats")[2], 3.25);
  EXPECT_EQ(file.Read<std::int64_t>("/b/ints"), (std::vector<std::int64_t>{7, 8, 9}));
  EXPECT_EQ(file.Read<double>("/compressed").size(), 1000u);
  EXPECT_EQ(file.ReadStrings("/names"),
            (std::vector<std::string>{"gBR_sBM_cAll_d04_mBR2_ch08", "", "ümlaut"}));
  EXPECT_DOUBLE_EQ(file.AttributeDouble("/", "fps"), 60.0);
  EXPECT_EQ(file.AttributeInt("/", "count"), 42);
  EXPECT_EQ(file.AttributeString("/a/floats", "layout"), "frames x joints");
  EXPECT_TRUE(file.Exists("/a/floats"));
  EXPECT_FALSE(file.Exists("/a/missing"));
  EXPECT_FALSE(file.Exists("/nope/deeper"));
  EXPECT_EQ(file.Children("/"), (std::vector<std::string>{"a", "b", "compressed", "names"}));
}

TEST(H5File, WritesByteIdenticalFiles) {
  const std::string dir = testing::ScratchDir();
  WriteSample(dir + "/one.h5");
  WriteSample(dir + "/two.h5");
  EXPECT_EQ(ReadBytes(dir + "/one.h5"), ReadBytes(dir + "/two.h5"));
}

TEST(H5File, ErrorsNameTheFile) {
  const std::string dir = testing::ScratchDir();
  try {
    H5File::OpenReadOnly(dir + "/missing.h5");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos);
  }
  std::ofstream(dir + "/garbage.h5") << "this is not HDF5";
  try {
    H5File::OpenReadOnly(dir + "/garbage.h5");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat);
    EXPECT_NE(std::string(e.what()).find("garbage.h5"), std::string::npos);
  }
  WriteSample(dir + "/ok.h5");
  const H5File file = H5File::OpenReadOnly(dir + "/ok.h5");
  EXPECT_THROW(file.Read<float>("/a/missing"), Error);
  EXPECT_THROW(file.AttributeDouble("/", "missing"), Error);
  EXPECT_THROW(file.ReadStrings("/a/floats"), Error);
}

TEST(H5File, ReadsTheSharedReferences) {
  CHOREO_REQUIRE_SHARED();
  const H5File file =
      H5File::OpenReadOnly(testing::SharedDir() + "/refs/librosa/click_120bpm_pad.fps60.h5");
  EXPECT_EQ(file.AttributeInt("/", "n_frames"), 1201);
  EXPECT_EQ(file.Shape("/melspec_db"), (Dims{128, 1201}));
  EXPECT_FALSE(file.AttributeString("/", "librosa_version").empty());
}

}  // namespace
}  // namespace choreo::storage
