#include "storage/analysis_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/audio/analysis.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

std::vector<float> Clicks(double sr, double seconds) {
  std::vector<float> y(static_cast<std::size_t>(sr * seconds), 0.0f);
  for (double t = 0.5; t < seconds; t += 0.5) {
    for (int i = 0; i < 300; ++i)
      y[static_cast<std::size_t>(t * sr) + i] = static_cast<float>(0.5 * std::sin(i * 0.2));
  }
  return y;
}

TEST(AnalysisFile, WritesTheLibrosaDatasetsAndAttributes) {
  const std::string dir = testing::ScratchDir();
  const std::vector<float> y = Clicks(30720, 6.0);
  audio::AnalysisSettings settings;
  const audio::AnalysisResult a = audio::Analyze(y.data(), y.size(), settings, true);
  AnalysisSource source{"song.wav", 44100, 2, 264600};
  const std::string path = dir + "/out/song.h5";
  WriteAnalysisFile(path, a, y, source, settings);
  for (const auto& e : std::filesystem::directory_iterator(dir + "/out")) {
    EXPECT_EQ(e.path().filename(), "song.h5") << "left behind";
  }
  const H5File file = H5File::OpenReadOnly(path);
  const auto t = static_cast<std::uint64_t>(a.frame_count);
  EXPECT_EQ(file.Shape("melspec_db"), (Dims{128, t}));
  EXPECT_EQ(file.Shape("mfcc"), (Dims{20, t}));
  EXPECT_EQ(file.Shape("onset_env"), (Dims{t}));
  EXPECT_EQ(file.Shape("chroma_cens"), (Dims{12, t}));
  EXPECT_EQ(file.Shape("tempo"), (Dims{1}));
  EXPECT_EQ(file.Shape("audio_resampled"), (Dims{y.size()}));
  EXPECT_EQ(file.Read<float>("melspec_db"), a.melspec_db);
  EXPECT_EQ(file.Read<float>("chroma_cens"), a.chroma_cens);
  EXPECT_EQ(file.Read<std::int64_t>("onset_peaks"), a.onset_peaks);
  EXPECT_EQ(file.Read<std::int64_t>("beats"), a.beats);
  EXPECT_EQ(file.Read<std::int64_t>("beats_default"), a.beats_default);
  EXPECT_EQ(file.Read<double>("tempo").at(0), a.tempo_bpm);
  EXPECT_EQ(file.Read<float>("audio_resampled"), y);
  EXPECT_EQ(file.AttributeDouble("chroma_cens", "estimated_tuning"), a.estimated_tuning);
  EXPECT_EQ(file.AttributeDouble("beats_default", "returned_tempo"), a.beats_default_tempo_bpm);
  EXPECT_EQ(file.AttributeInt("/", "n_frames"), a.frame_count);
  EXPECT_EQ(file.AttributeInt("/", "sr"), 30720);
  EXPECT_EQ(file.AttributeInt("/", "source_sr"), 44100);
  EXPECT_EQ(file.AttributeString("/", "source_file"), "song.wav");
  EXPECT_NE(file.AttributeString("melspec_db", "params").find("slaney"), std::string::npos);
  // Requires the mel spectrogram.
  const audio::AnalysisResult lean = audio::Analyze(y.data(), y.size(), settings, false);
  EXPECT_THROW(WriteAnalysisFile(dir + "/lean.h5", lean, y, source, settings), std::exception);
  EXPECT_FALSE(std::filesystem::exists(dir + "/lean.h5"));
}

TEST(AnalysisFile, SameNamesRanksAndTypesAsTheReferences) {
  CHOREO_REQUIRE_SHARED();
  const std::string dir = testing::ScratchDir();
  const std::string ref_path = testing::SharedDir() + "/refs/librosa/click_120bpm_pad.fps60.h5";
  const audio::testing::Reference& ref = audio::testing::LoadReference(ref_path);
  audio::AnalysisSettings settings;
  const audio::AnalysisResult a =
      audio::Analyze(ref.audio.data(), ref.audio.size(), settings, true);
  WriteAnalysisFile(dir + "/ours.h5", a, ref.audio, AnalysisSource{"click.wav", 44100, 1, 882000},
                    settings);
  const H5File ours = H5File::OpenReadOnly(dir + "/ours.h5");
  const H5File theirs = H5File::OpenReadOnly(ref_path);
  for (const char* name : {"melspec_db", "mfcc", "onset_env", "onset_peaks", "chroma_cens", "tempo",
                           "beats", "beats_default", "audio_resampled"}) {
    ASSERT_TRUE(ours.Exists(name)) << name;
    EXPECT_EQ(ours.Shape(name), theirs.Shape(name)) << name;
    EXPECT_TRUE(ours.HasAttribute(name, "layout") || std::string(name) == "audio_resampled")
        << name;
  }
  for (const char* attr : {"fps", "sr", "hop_length", "n_frames", "duration_s", "layout"}) {
    EXPECT_TRUE(ours.HasAttribute("/", attr)) << attr;
  }
  EXPECT_EQ(ours.AttributeInt("/", "n_frames"), theirs.AttributeInt("/", "n_frames"));
}

// Uncompressed by default (choreo analyze spent more time in gzip than in the analysis); the
// same datasets with --compress's deflate, in a smaller file.
TEST(AnalysisFile, CompressesOnlyWhenAsked) {
  const std::string dir = testing::ScratchDir();
  const std::vector<float> y = Clicks(30720, 6.0);
  audio::AnalysisSettings settings;
  const audio::AnalysisResult a = audio::Analyze(y.data(), y.size(), settings, true);
  const AnalysisSource source{"song.wav", 44100, 2, 264600};
  WriteAnalysisFile(dir + "/fast.h5", a, y, source, settings);
  WriteAnalysisFile(dir + "/small.h5", a, y, source, settings, /*compress=*/true);
  const H5File fast = H5File::OpenReadOnly(dir + "/fast.h5");
  const H5File small = H5File::OpenReadOnly(dir + "/small.h5");
  for (const char* name : {"melspec_db", "mfcc", "onset_env", "chroma_cens", "audio_resampled"}) {
    EXPECT_EQ(fast.Read<float>(name), small.Read<float>(name)) << name;
  }
  EXPECT_EQ(fast.Read<std::int64_t>("beats"), small.Read<std::int64_t>("beats"));
  EXPECT_LT(std::filesystem::file_size(dir + "/small.h5"),
            std::filesystem::file_size(dir + "/fast.h5"));
}

}  // namespace
}  // namespace choreo::storage
