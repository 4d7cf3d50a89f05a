// WAV writing: readable by libsndfile with the right rate, channels and samples; clipped, not
// wrapped; atomic, with a clear error naming the file.
#include "storage/audio_writer.h"

#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {
namespace fs = std::filesystem;

std::vector<float> ReadBack(const std::string& path, SF_INFO* info) {
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, info);
  EXPECT_NE(file, nullptr) << sf_strerror(nullptr);
  if (file == nullptr) return {};
  std::vector<float> samples(static_cast<std::size_t>(info->frames * info->channels));
  EXPECT_EQ(sf_readf_float(file, samples.data(), info->frames), info->frames);
  sf_close(file);
  return samples;
}

TEST(AudioWriter, WritesA16BitWavThatReadsBack) {
  const std::string path = testing::ScratchDir() + "/tone.wav";
  std::vector<float> samples(44100);
  for (std::size_t i = 0; i < samples.size(); ++i)
    samples[i] = 0.5f * std::sin(2 * M_PI * 440 * i / 44100.0);
  WriteWav(path, samples.data(), samples.size(), 1, 44100);
  SF_INFO info{};
  const std::vector<float> back = ReadBack(path, &info);
  EXPECT_EQ(info.samplerate, 44100);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.frames, 44100);
  EXPECT_EQ(info.format, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    ASSERT_NEAR(back[i], samples[i], 1.0 / 32768 + 1e-6);
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path() << " left behind";
  }
}

TEST(AudioWriter, StereoAnd24BitAndClipping) {
  const std::string path = testing::ScratchDir() + "/loud.wav";
  const std::vector<float> samples = {0.25f, -0.25f, 1.5f, -1.5f, 0.0f, 0.999f};
  AudioWriteOptions options;
  options.bits = 24;
  WriteWav(path, samples.data(), 3, 2, 48000, options);
  SF_INFO info{};
  const std::vector<float> back = ReadBack(path, &info);
  EXPECT_EQ(info.channels, 2);
  EXPECT_EQ(info.frames, 3);
  EXPECT_EQ(info.samplerate, 48000);
  ASSERT_EQ(back.size(), 6u);
  EXPECT_NEAR(back[0], 0.25f, 1e-6);
  EXPECT_NEAR(back[1], -0.25f, 1e-6);
  EXPECT_GT(back[2], 0.99f);  // clipped to full scale, not wrapped to negative
  EXPECT_LT(back[3], -0.99f);
}

TEST(AudioWriter, UnwritablePathIsAnIoErrorNamingTheFile) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/file") << "not a folder";
  const std::string path = dir + "/file/song.wav";
  const float samples[4] = {0, 0, 0, 0};
  try {
    WriteWav(path, samples, 4, 1, 44100);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find(dir + "/file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteWav(dir + "/a.wav", samples, 4, 0, 44100), Error);
  EXPECT_THROW(WriteWav(dir + "/a.wav", samples, 4, 1, 10), Error);
  AudioWriteOptions eight;
  eight.bits = 8;
  EXPECT_THROW(WriteWav(dir + "/a.wav", samples, 4, 1, 44100, eight), Error);
  EXPECT_FALSE(fs::exists(dir + "/a.wav"));
}

TEST(AudioWriter, ReplacesAnExistingFileWhole) {
  const std::string path = testing::ScratchDir() + "/song.wav";
  std::vector<float> long_song(10000, 0.1f), short_song(100, -0.1f);
  WriteWav(path, long_song.data(), long_song.size(), 1, 44100);
  WriteWav(path, short_song.data(), short_song.size(), 1, 44100);
  SF_INFO info{};
  const std::vector<float> back = ReadBack(path, &info);
  EXPECT_EQ(info.frames, 100);
  EXPECT_NEAR(back[50], -0.1f, 1e-4);
}

}  // namespace
}  // namespace choreo::storage
