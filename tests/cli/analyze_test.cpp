// choreo analyze: the command line, its outputs and its errors.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

using testing::RunChoreo;

// 8 s of clicks every 0.5 s (120 BPM) at 44.1 kHz stereo.
std::string WriteClicks(const std::string& dir) {
  const std::string path = dir + "/clicks.wav";
  SF_INFO info{};
  info.samplerate = 44100;
  info.channels = 2;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  std::vector<float> y(2 * 44100 * 8, 0.0f);
  for (double t = 0.5; t < 8; t += 0.5) {
    const auto start = static_cast<std::size_t>(t * 44100);
    for (std::size_t i = 0; i < 441; ++i) {
      const float v = static_cast<float>(0.5 * std::sin(2 * M_PI * 1000.0 * i / 44100));
      y[2 * (start + i)] = v;
      y[2 * (start + i) + 1] = v;
    }
  }
  sf_writef_float(f, y.data(), 44100 * 8);
  sf_close(f);
  return path;
}

TEST(CliAnalyze, WritesTheHdf5AndPrintsASummary) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = WriteClicks(dir);
  const auto result = RunChoreo({"analyze", wav, "-o", dir + "/clicks.h5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("8.00 s"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("120.00 BPM"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("beats"), std::string::npos) << result.out;
  const auto file = storage::H5File::OpenReadOnly(dir + "/clicks.h5");
  EXPECT_EQ(file.Shape("mfcc"), (storage::Dims{20, 1 + 8 * 30720 / 512}));
  EXPECT_EQ(file.Read<double>("tempo").at(0), 120.0);
  EXPECT_GE(file.Shape("beats_default").at(0), 14u);
}

// Fast output by default; --compress gives the same datasets in a smaller, gzipped file.
TEST(CliAnalyze, CompressIsAnOption) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = WriteClicks(dir);
  ASSERT_EQ(RunChoreo({"analyze", wav, "-o", dir + "/fast.h5"}).exit_code, 0);
  ASSERT_EQ(RunChoreo({"analyze", wav, "-o", dir + "/small.h5", "--compress"}).exit_code, 0);
  const auto fast = storage::H5File::OpenReadOnly(dir + "/fast.h5");
  const auto small = storage::H5File::OpenReadOnly(dir + "/small.h5");
  EXPECT_EQ(fast.Read<float>("audio_resampled"), small.Read<float>("audio_resampled"));
  EXPECT_EQ(fast.Read<float>("melspec_db"), small.Read<float>("melspec_db"));
  EXPECT_EQ(fast.Read<std::int64_t>("beats"), small.Read<std::int64_t>("beats"));
  EXPECT_LT(std::filesystem::file_size(dir + "/small.h5"),
            std::filesystem::file_size(dir + "/fast.h5"));
}

TEST(CliAnalyze, EitherCqtGivesTheSameBeatsAndCloseChroma) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = WriteClicks(dir);
  ASSERT_EQ(RunChoreo({"analyze", wav, "-o", dir + "/fast.h5"}).exit_code, 0);
  const auto librosa = RunChoreo({"analyze", wav, "-o", dir + "/librosa.h5", "--cqt", "librosa"});
  ASSERT_EQ(librosa.exit_code, 0) << librosa.err;
  const auto fast = storage::H5File::OpenReadOnly(dir + "/fast.h5");
  const auto exact = storage::H5File::OpenReadOnly(dir + "/librosa.h5");
  EXPECT_NE(fast.AttributeString("chroma_cens", "cqt_algorithm").find("full-rate"),
            std::string::npos);
  EXPECT_NE(exact.AttributeString("chroma_cens", "cqt_algorithm").find("librosa"),
            std::string::npos);
  EXPECT_EQ(fast.Read<std::int64_t>("beats_default"), exact.Read<std::int64_t>("beats_default"));
  const std::vector<float> a = fast.Read<float>("chroma_cens");
  const std::vector<float> b = exact.Read<float>("chroma_cens");
  ASSERT_EQ(a.size(), b.size());
  double dot = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    dot += double(a[i]) * b[i];
    aa += double(a[i]) * a[i];
    bb += double(b[i]) * b[i];
  }
  EXPECT_GT(dot / std::sqrt(aa * bb), 0.999);
}

TEST(CliAnalyze, JsonHasTempoAndBeatTimesAndFps30Works) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = WriteClicks(dir);
  const auto result = RunChoreo({"analyze", wav, "--json", "--fps", "30", "--start-bpm", "120"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["tempo_bpm"].get<double>(), 120.0);
  EXPECT_EQ(json["fps"].get<double>(), 30.0);
  const auto times = json["beat_times"].get<std::vector<double>>();
  ASSERT_GE(times.size(), 14u);
  for (std::size_t i = 0; i + 1 < times.size(); ++i)
    EXPECT_NEAR(times[i + 1] - times[i], 0.5, 0.04);
  EXPECT_FALSE(std::filesystem::exists(dir + "/clicks.h5"));  // no -o: nothing written
}

TEST(CliAnalyze, UsageAndInputErrorsHaveTheirExitCodes) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = WriteClicks(dir);
  EXPECT_EQ(RunChoreo({"analyze", "--help"}).exit_code, 0);
  EXPECT_EQ(RunChoreo({"analyze"}).exit_code, 2);
  const auto bad_fps = RunChoreo({"analyze", wav, "--fps", "45"});
  EXPECT_EQ(bad_fps.exit_code, 2);
  EXPECT_NE(bad_fps.err.find("--fps"), std::string::npos) << bad_fps.err;
  EXPECT_EQ(RunChoreo({"analyze", wav, "--start-bpm", "-3"}).exit_code, 2);
  const auto bad_cqt = RunChoreo({"analyze", wav, "--cqt", "octaves"});
  EXPECT_EQ(bad_cqt.exit_code, 2);
  EXPECT_NE(bad_cqt.err.find("--cqt"), std::string::npos) << bad_cqt.err;
  const auto missing = RunChoreo({"analyze", dir + "/nope.flac", "-o", dir + "/nope.h5"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nope.flac"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/nope.h5"));
}

TEST(CliAnalyze, ATruncatedWavIsAnErrorBelowHalfAndAWarningAbove) {
  const std::string dir = testing::ScratchDir();
  const std::string bytes = storage::ReadFile(WriteClicks(dir));
  storage::WriteFileAtomically(dir + "/cut30.wav", bytes.substr(0, bytes.size() * 3 / 10));
  storage::WriteFileAtomically(dir + "/cut70.wav", bytes.substr(0, bytes.size() * 7 / 10));
  const auto cut30 = RunChoreo({"analyze", dir + "/cut30.wav", "-o", dir + "/cut30.h5"});
  EXPECT_EQ(cut30.exit_code, 1) << cut30.err;
  EXPECT_NE(cut30.err.find(dir + "/cut30.wav: decoding stopped after 2.4"), std::string::npos)
      << cut30.err;
  EXPECT_NE(cut30.err.find("of the 8.000 s its header declares"), std::string::npos) << cut30.err;
  std::size_t left = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    left += e.path().filename().string().rfind("cut30.h5", 0) == 0;
  }
  EXPECT_EQ(left, 0u) << "nothing written for the damaged song";
  // Above half: the part that is there is analysed, with a warning.
  const auto cut70 = RunChoreo({"analyze", dir + "/cut70.wav", "-o", dir + "/cut70.h5"});
  EXPECT_EQ(cut70.exit_code, 0) << cut70.err;
  EXPECT_NE(cut70.err.find(dir + "/cut70.wav: decoding stopped after 5.6"), std::string::npos)
      << cut70.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/cut70.h5"));
}

// Issue 17: -q is errors only, libmpg123's notes on damaged frames included.
TEST(CliAnalyze, ADamagedMp3PrintsNoDecoderNotesAndNothingUnderQuiet) {
  const std::string dir = testing::ScratchDir();
  SF_INFO info{};
  info.samplerate = 44100;
  info.channels = 1;
  info.format = SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III;
  SNDFILE* f = sf_open((dir + "/song.mp3").c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  std::vector<float> y(44100 * 6);
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = static_cast<float>(0.5 * std::sin(0.0627 * i) * ((i / 11025) % 2));
  }
  sf_writef_float(f, y.data(), static_cast<sf_count_t>(y.size()));
  sf_close(f);
  std::string bytes = storage::ReadFile(dir + "/song.mp3");
  for (std::size_t k = 0; k < 20; ++k) {
    for (std::size_t j = 0; j < 4; ++j) bytes[bytes.size() / 4 + k * bytes.size() / 40 + j] ^= 0x5A;
  }
  storage::WriteFileAtomically(dir + "/garbled.mp3", bytes);
  const auto quiet = RunChoreo({"analyze", "-q", dir + "/garbled.mp3", "-o", dir + "/q.h5"});
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_TRUE(std::filesystem::exists(dir + "/q.h5"));
  const auto loud = RunChoreo({"analyze", dir + "/garbled.mp3", "-o", dir + "/l.h5"});
  EXPECT_EQ(loud.exit_code, 0) << loud.err;
  for (const char* library : {"mpg123", "Note:", "Illegal", "dequantization"}) {
    EXPECT_EQ(loud.err.find(library), std::string::npos) << library << " in: " << loud.err;
  }
}

}  // namespace
}  // namespace choreo
