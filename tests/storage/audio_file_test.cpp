#include "storage/audio_file.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/audio/analysis.h"
#include "core/error.h"
#include "core/log.h"
#include "core/util/random.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

// Writes interleaved float frames with libsndfile in `format`; false if this libsndfile cannot.
bool WriteAudio(const std::string& path, int format, int rate, int channels,
                const std::vector<float>& interleaved) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  if (!sf_format_check(&info)) return false;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  if (file == nullptr) return false;
  const sf_count_t frames = static_cast<sf_count_t>(interleaved.size() / channels);
  const sf_count_t written = sf_writef_float(file, interleaved.data(), frames);
  sf_close(file);
  return written == frames;
}

// Stereo 440 Hz: left amplitude 0.5, right 0.25, so the channel mean has amplitude 0.375.
std::vector<float> StereoSine(int rate, double seconds) {
  const auto frames = static_cast<std::size_t>(rate * seconds);
  std::vector<float> y(frames * 2);
  for (std::size_t i = 0; i < frames; ++i) {
    const double s = std::sin(2 * M_PI * 440.0 * i / rate);
    y[2 * i] = static_cast<float>(0.5 * s);
    y[2 * i + 1] = static_cast<float>(0.25 * s);
  }
  return y;
}

// Amplitude of the 440 Hz component of mono samples (projection on sin and cos), from 0.25 s
// in to 0.25 s before the end (away from codec and resampler edges).
double Amplitude440(const std::vector<float>& y, double rate) {
  const auto from = static_cast<std::size_t>(0.25 * rate);
  const std::size_t to = y.size() - from;
  double s = 0, c = 0;
  for (std::size_t i = from; i < to; ++i) {
    s += y[i] * std::sin(2 * M_PI * 440.0 * i / rate);
    c += y[i] * std::cos(2 * M_PI * 440.0 * i / rate);
  }
  return 2 * std::hypot(s, c) / static_cast<double>(to - from);
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ErrorKind KindOf(const std::function<void()>& fn, std::string* message = nullptr) {
  try {
    fn();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  return ErrorKind::kInternal;
}

TEST(AudioFile, DecodesEveryFormatMixesToMonoAndResamples) {
  const std::string dir = testing::ScratchDir();
  struct Case {
    const char* name;
    int format;
    int rate;
    bool lossy;
  };
  const Case cases[] = {
      {"pcm16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, false},
      {"float.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 48000, false},
      {"pcm24.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 44100, false},
      {"vorbis.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 44100, true},
      {"opus.opus", SF_FORMAT_OGG | SF_FORMAT_OPUS, 48000, true},
      {"layer3.mp3", SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 44100, true},
  };
  for (const Case& c : cases) {
    const std::string path = dir + "/" + c.name;
    const std::vector<float> input = StereoSine(c.rate, 2.0);
    ASSERT_TRUE(WriteAudio(path, c.format, c.rate, 2, input))
        << c.name << ": libsndfile cannot write it";
    const DecodedAudio decoded = LoadAudio(path, 30720);
    EXPECT_EQ(decoded.source_sample_rate, c.rate) << c.name;
    EXPECT_EQ(decoded.source_channels, 2) << c.name;
    EXPECT_EQ(decoded.sample_rate, 30720) << c.name;
    const std::size_t frames = input.size() / 2;
    if (!c.lossy) {
      EXPECT_EQ(decoded.source_frames, frames) << c.name;
      // ceil(n * 30720 / rate), as the reference pipeline (resample_poly) has it.
      EXPECT_EQ(decoded.samples.size(), (frames * 30720 + c.rate - 1) / c.rate) << c.name;
    } else {
      // Codecs add priming/padding; the duration stays within 0.1 s.
      EXPECT_NEAR(decoded.samples.size() / 30720.0, 2.0, 0.1) << c.name;
    }
    EXPECT_NEAR(Amplitude440(decoded.samples, 30720), 0.375, c.lossy ? 0.02 : 1e-3) << c.name;
  }
}

TEST(AudioFile, NoResamplingAtTheAnalysisRateAndAnyRateFrom8To192kHz) {
  const std::string dir = testing::ScratchDir();
  std::vector<float> mono(30720);
  util::Random rng(11);
  for (float& v : mono) v = static_cast<float>((rng.Bits() % 20001) / 20000.0 - 0.5);
  ASSERT_TRUE(WriteAudio(dir + "/native.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 30720, 1, mono));
  const DecodedAudio native = LoadAudio(dir + "/native.wav", 30720);
  EXPECT_EQ(native.samples, mono);  // bit-identical: no resampler on the path
  const DecodedAudio kept = LoadAudio(dir + "/native.wav", 0);
  EXPECT_EQ(kept.sample_rate, 30720);

  for (int rate : {8000, 16000, 22050, 96000, 192000}) {
    const std::string path = dir + "/rate" + std::to_string(rate) + ".wav";
    std::vector<float> sine(static_cast<std::size_t>(rate) * 2);
    for (std::size_t i = 0; i < sine.size(); ++i)
      sine[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * 440.0 * i / rate));
    ASSERT_TRUE(WriteAudio(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, rate, 1, sine));
    for (double target : {30720.0, 15360.0}) {
      const DecodedAudio d = LoadAudio(path, target);
      EXPECT_EQ(d.samples.size(), static_cast<std::size_t>(2 * target)) << rate;
      EXPECT_NEAR(Amplitude440(d.samples, target), 0.5, 2e-3) << rate << " -> " << target;
    }
  }
  // Three channels: the mean.
  std::vector<float> three(3 * 20000);
  for (std::size_t i = 0; i < 20000; ++i) {
    three[3 * i] = 0.3f;
    three[3 * i + 1] = -0.6f;
    three[3 * i + 2] = 0.9f;
  }
  ASSERT_TRUE(WriteAudio(dir + "/three.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 30720, 3, three));
  const DecodedAudio mean = LoadAudio(dir + "/three.wav", 30720);
  ASSERT_EQ(mean.samples.size(), 20000u);
  EXPECT_NEAR(mean.samples[1000], 0.2f, 1e-7);
}

TEST(AudioFile, ResampleAudioResamplesSamplesAsLoadAudioResamplesAFile) {
  const std::string dir = testing::ScratchDir();
  std::vector<float> sine(44100 * 2);
  for (std::size_t i = 0; i < sine.size(); ++i)
    sine[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * 440.0 * i / 44100));
  ASSERT_TRUE(WriteAudio(dir + "/resample.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 44100, 1, sine));
  const DecodedAudio file = LoadAudio(dir + "/resample.wav", 30720);
  const std::vector<float> y = ResampleAudio(sine.data(), sine.size(), 44100, 30720, "sine");
  ASSERT_EQ(y.size(), file.samples.size());
  EXPECT_EQ(y.size(), 2u * 30720);
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, double(std::abs(y[i] - file.samples[i])));
  EXPECT_LE(worst, 1e-5);  // the same resampler, fed in one piece instead of in chunks
  EXPECT_NEAR(Amplitude440(y, 30720), 0.5, 2e-3);
  EXPECT_EQ(ResampleAudio(sine.data(), 1000, 30720, 30720, "sine"),
            std::vector<float>(sine.begin(), sine.begin() + 1000));
  std::string message;
  EXPECT_EQ(KindOf([&] { ResampleAudio(sine.data(), sine.size(), 10, 30720, "array"); }, &message),
            ErrorKind::kInvalidInput);
  EXPECT_NE(message.find("array: sample rate"), std::string::npos) << message;
}

TEST(AudioFile, AudioSamplesIsWhatTheHeaderDeclaresAndZeroForWhatIsNotAudio) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = dir + "/stereo.wav", flac = dir + "/stereo.flac";
  ASSERT_TRUE(WriteAudio(wav, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 22050, 2, StereoSine(22050, 1.5)));
  EXPECT_EQ(AudioSamples(wav), std::uint64_t{33075 * 2});
  // FLAC packs the same samples into fewer bytes: the samples, not the size, say its length.
  if (WriteAudio(flac, SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 22050, 2, StereoSine(22050, 1.5))) {
    EXPECT_EQ(AudioSamples(flac), std::uint64_t{33075 * 2});
  }
  const std::string text = dir + "/notes.txt";
  std::ofstream(text) << "not audio";
  EXPECT_EQ(AudioSamples(text), 0u);
  EXPECT_EQ(AudioSamples(dir + "/missing.wav"), 0u);
}

TEST(AudioFile, BadInputGetsAClearErrorNamingTheFile) {
  const std::string dir = testing::ScratchDir();
  std::string message;
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/missing.wav", 30720); }, &message),
            ErrorKind::kNotFound);
  EXPECT_NE(message.find("missing.wav"), std::string::npos) << message;

  util::Random rng(5);
  std::string garbage(20000, '\0');
  for (char& c : garbage) c = static_cast<char>(rng.Bits());
  std::ofstream(dir + "/corrupt.wav", std::ios::binary) << garbage;
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/corrupt.wav", 30720); }, &message), ErrorKind::kFormat);
  EXPECT_NE(message.find("corrupt.wav"), std::string::npos) << message;

  std::ofstream(dir + "/notes.flac") << "these are not audio samples\n";
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/notes.flac", 30720); }, &message), ErrorKind::kFormat);
  EXPECT_NE(message.find("notes.flac"), std::string::npos) << message;

  EXPECT_EQ(KindOf([&] { LoadAudio(dir, 30720); }), ErrorKind::kFormat);  // a folder

  ASSERT_TRUE(WriteAudio(dir + "/empty.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 2, {}));
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/empty.wav", 30720); }, &message),
            ErrorKind::kInvalidInput);
  EXPECT_NE(message.find("no audio samples"), std::string::npos) << message;

  for (float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::vector<float> y(44100, 0.1f);
    y[22050] = bad;
    ASSERT_TRUE(WriteAudio(dir + "/bad.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 44100, 1, y));
    EXPECT_EQ(KindOf([&] { AnalyzeAudioFile(dir + "/bad.wav"); }, &message),
              ErrorKind::kInvalidInput);
    EXPECT_NE(message.find("bad.wav"), std::string::npos) << message;
    EXPECT_NE(message.find("0.500 s"), std::string::npos) << message;
  }
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/bad.wav", 50); }), ErrorKind::kInvalidInput);
}

TEST(AudioFile, AnEmptyOrRandomMp3SaysWhatIsWrong) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/empty.mp3", std::ios::binary).flush();
  std::string message;
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/empty.mp3", 30720); }, &message), ErrorKind::kFormat);
  EXPECT_NE(message.find("empty.mp3: cannot decode audio: the file is empty"), std::string::npos)
      << message;
  util::Random rng(9);
  std::string noise(5000, '\0');
  for (char& c : noise) c = static_cast<char>(rng.Bits());
  // Named .mp3, .wav or .flac, noise is not audio, and libmpg123 (which libsndfile probes
  // unrecognised content with) prints nothing of its own.
  for (const char* name : {"noise.mp3", "noise.wav", "noise.flac"}) {
    std::ofstream(dir + "/" + name, std::ios::binary) << noise;
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/" + name, 30720); }, &message), ErrorKind::kFormat);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name;
    EXPECT_NE(message.find(std::string(name) + ": cannot decode audio: its content is not audio"),
              std::string::npos)
        << message;
    EXPECT_EQ(message.find("does not exist"), std::string::npos) << message;
  }
}

// The wav fuzzer's finding: a 73-byte WAV whose data chunk declares 4 GB. Decoding reserved
// what the header declared (a 4 GB allocation); now it reserves what the file can hold and
// reports the file as damaged. (fuzz/corpus/wav/oom-declares-4gb-data.wav is the input itself.)
TEST(AudioFile, AHeaderDeclaringGigabytesInATinyFileIsAnErrorNotAnAllocation) {
  const std::string dir = testing::ScratchDir();
  std::string wav(
      "RIFF\x24\x01\0\0WAVEfmt \x10\0\0\0\x01\0\x02\0\x44\xac\0\0\x10\xb1\x02\0"
      "\x04\0\x10\0data\0\x01\xff\xff",
      44);
  wav += std::string(29, '\x11');
  std::ofstream(dir + "/huge.wav", std::ios::binary) << wav;
  std::string message;
  EXPECT_EQ(KindOf([&] { LoadAudio(dir + "/huge.wav", 0); }, &message), ErrorKind::kFormat);
  EXPECT_NE(message.find("huge.wav: decoding stopped after"), std::string::npos) << message;
}

// A FLAC whose header declares 6 s: cut to 70% it decodes with a warning saying how much was
// read; cut to 30% (less than half), or garbled after its header, it is an error.
TEST(AudioFile, ADamagedFileIsAWarningOrBelowHalfItsLengthAnError) {
  const std::string dir = testing::ScratchDir();
  const std::vector<float> song = StereoSine(44100, 6.0);
  const std::string whole = dir + "/whole.flac";
  ASSERT_TRUE(WriteAudio(whole, SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 44100, 2, song));
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 10000u);
  const std::string cut70 = dir + "/cut70.flac", cut30 = dir + "/cut30.flac";
  std::ofstream(cut70, std::ios::binary) << bytes.substr(0, bytes.size() * 7 / 10);
  std::ofstream(cut30, std::ios::binary) << bytes.substr(0, bytes.size() * 3 / 10);
  std::string garbled = bytes;
  util::Random rng(3);
  for (std::size_t i = 2000; i < garbled.size(); ++i) garbled[i] = static_cast<char>(rng.Bits());
  const std::string garbled_path = dir + "/garbled.flac";
  std::ofstream(garbled_path, std::ios::binary) << garbled;

  const log::Level level = log::GetLevel();
  log::SetLevel(log::Level::kWarning);
  ::testing::internal::CaptureStderr();
  const DecodedAudio partial = LoadAudio(cut70, 0);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  log::SetLevel(level);
  EXPECT_NEAR(partial.samples.size() / 44100.0, 4.2, 0.3);
  EXPECT_NE(warning.find("cut70.flac: decoding stopped after 4."), std::string::npos) << warning;
  EXPECT_NE(warning.find("of the 6.000 s its header declares"), std::string::npos) << warning;
  std::string message;
  for (const std::string& path : {cut30, garbled_path}) {
    EXPECT_EQ(KindOf([&] { LoadAudio(path, 0); }, &message), ErrorKind::kFormat) << path;
    EXPECT_NE(message.find(path + ": decoding stopped after"), std::string::npos) << message;
    EXPECT_NE(message.find("6.000 s its header declares"), std::string::npos) << message;
  }
}

// Every frame of `path` as libsndfile decodes it, mixed to mono as LoadAudio mixes.
std::vector<float> MonoBySndfile(const std::string& path) {
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (file == nullptr) return {};
  std::vector<float> frames(static_cast<std::size_t>(info.frames) * info.channels);
  frames.resize(static_cast<std::size_t>(sf_readf_float(file, frames.data(), info.frames)) *
                info.channels);
  sf_close(file);
  std::vector<float> mono;
  for (std::size_t i = 0; i < frames.size(); i += info.channels) {
    double sum = 0.0;
    for (int c = 0; c < info.channels; ++c) sum += frames[i + c];
    mono.push_back(static_cast<float>(sum / info.channels));
  }
  return mono;
}

// `bytes` with 4 random bytes every 1/40 of the file from a quarter in: damaged MPEG frames.
std::string Garbled(std::string bytes) {
  util::Random rng(1);
  for (std::size_t k = 0; k < 20; ++k) {
    const std::size_t at = bytes.size() / 4 + k * bytes.size() / 40;
    for (std::size_t j = 0; j < 4; ++j) bytes[at + j] = static_cast<char>(rng.Bits());
  }
  return bytes;
}

// MP3 is decoded with libmpg123 itself (quietly), to the very samples libsndfile gives.
TEST(AudioFile, AnMp3DecodesToTheSamplesLibsndfileGivesAndTheDecoderPrintsNothing) {
  const std::string dir = testing::ScratchDir();
  const std::string mp3 = dir + "/song.mp3";
  ASSERT_TRUE(
      WriteAudio(mp3, SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 44100, 2, StereoSine(44100, 6.0)));
  const std::vector<float> reference = MonoBySndfile(mp3);
  ASSERT_GT(reference.size(), 5u * 44100u);
  const log::Level level = log::GetLevel();
  log::SetLevel(log::Level::kWarning);
  ::testing::internal::CaptureStderr();
  const DecodedAudio decoded = LoadAudio(mp3, 0);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(decoded.source_channels, 2);
  EXPECT_EQ(decoded.source_sample_rate, 44100);
  EXPECT_EQ(decoded.samples, reference) << "not the samples libsndfile decodes";
  // Named .wav, or behind an ID3v2 tag, it is still MPEG audio.
  const std::string bytes = ReadFileBytes(mp3);
  std::ofstream(dir + "/misnamed.wav", std::ios::binary) << bytes;
  std::ofstream(dir + "/tagged.mp3", std::ios::binary)
      << std::string("ID3\x03\x00\x00\x00\x00\x00\x0a", 10) << std::string(10, '\0') << bytes;
  EXPECT_EQ(LoadAudio(dir + "/misnamed.wav", 0).samples, reference);
  EXPECT_EQ(LoadAudio(dir + "/tagged.mp3", 0).samples, reference);
  // Behind a few bytes of junk (no signature of any container), the frames are still found.
  std::ofstream(dir + "/junk-first.mp3", std::ios::binary) << std::string(100, 'j') << bytes;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(LoadAudio(dir + "/junk-first.mp3", 0).source_sample_rate, 44100);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  // Damaged frames: libmpg123's own notes ("Illegal Audio-MPEG-Header", "dequantization
  // failed") reached stderr through libsndfile; now only choreo's messages do.
  std::ofstream(dir + "/garbled.mp3", std::ios::binary) << Garbled(bytes);
  ::testing::internal::CaptureStderr();
  LoadAudio(dir + "/garbled.mp3", 0);
  const std::string err = ::testing::internal::GetCapturedStderr();
  for (const char* library : {"mpg123", "Note:", "Illegal", "dequantization", "resync"}) {
    EXPECT_EQ(err.find(library), std::string::npos) << library << " in: " << err;
  }
  log::SetLevel(log::Level::kQuiet);
  ::testing::internal::CaptureStderr();
  LoadAudio(dir + "/garbled.mp3", 0);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "errors only";
  log::SetLevel(level);
}

// libsndfile reads a WAV, AIFF or AU whose data is shorter than its header says as a shorter
// file, without an error: choreo compares with what the header declares.
TEST(AudioFile, ATruncatedUncompressedFileIsAWarningOrBelowHalfItsLengthAnError) {
  const std::string dir = testing::ScratchDir();
  const std::vector<float> song = StereoSine(44100, 6.0);
  const log::Level level = log::GetLevel();
  log::SetLevel(log::Level::kWarning);
  for (const auto& [extension, format] :
       std::vector<std::pair<std::string, int>>{{"wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16},
                                                {"aiff", SF_FORMAT_AIFF | SF_FORMAT_PCM_24},
                                                {"au", SF_FORMAT_AU | SF_FORMAT_FLOAT}}) {
    const std::string whole = dir + "/whole." + extension;
    ASSERT_TRUE(WriteAudio(whole, format, 44100, 2, song));
    const std::string bytes = ReadFileBytes(whole);
    const std::string cut70 = dir + "/cut70." + extension, cut30 = dir + "/cut30." + extension;
    std::ofstream(cut70, std::ios::binary) << bytes.substr(0, bytes.size() * 7 / 10);
    std::ofstream(cut30, std::ios::binary) << bytes.substr(0, bytes.size() * 3 / 10);

    ::testing::internal::CaptureStderr();
    const DecodedAudio complete = LoadAudio(whole, 0);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "an intact file: no warning";
    EXPECT_EQ(complete.source_frames, 6u * 44100u) << extension;
    ::testing::internal::CaptureStderr();
    const DecodedAudio partial = LoadAudio(cut70, 0);
    const std::string warning = ::testing::internal::GetCapturedStderr();
    EXPECT_NEAR(partial.samples.size() / 44100.0, 4.2, 0.05) << extension;
    EXPECT_NE(warning.find(cut70 + ": decoding stopped after 4.2"), std::string::npos) << warning;
    EXPECT_NE(warning.find("of the 6.000 s its header declares (the file is damaged or truncated)"),
              std::string::npos)
        << warning;
    std::string message;
    EXPECT_EQ(KindOf([&] { LoadAudio(cut30, 0); }, &message), ErrorKind::kFormat) << extension;
    EXPECT_NE(message.find(cut30 + ": decoding stopped after 1.8"), std::string::npos) << message;
    EXPECT_NE(message.find("of the 6.000 s its header declares"), std::string::npos) << message;
  }
  log::SetLevel(level);
}

// A WAV written to a pipe declares its data size as 0xFFFFFFFF ("unknown"): read to the end.
TEST(AudioFile, AStreamedWavOfUnknownLengthIsReadWithoutAWarning) {
  const std::string dir = testing::ScratchDir();
  ASSERT_TRUE(WriteAudio(dir + "/whole.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 2,
                         StereoSine(44100, 2.0)));
  std::string bytes = ReadFileBytes(dir + "/whole.wav");
  ASSERT_EQ(bytes.substr(36, 4), "data");
  bytes.replace(4, 4, "\xff\xff\xff\xff");
  bytes.replace(40, 4, "\xff\xff\xff\xff");
  std::ofstream(dir + "/streamed.wav", std::ios::binary) << bytes;
  const log::Level level = log::GetLevel();
  log::SetLevel(log::Level::kWarning);
  ::testing::internal::CaptureStderr();
  const DecodedAudio streamed = LoadAudio(dir + "/streamed.wav", 0);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  log::SetLevel(level);
  EXPECT_EQ(streamed.source_frames, 2u * 44100u);
}

TEST(AudioFile, SilenceHasNoBeatsAndAWarningShortFilesAreDefined) {
  const std::string dir = testing::ScratchDir();
  ASSERT_TRUE(WriteAudio(dir + "/silence.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 44100, 2,
                         std::vector<float>(2 * 44100 * 3, 0.0f)));
  log::SetLevel(log::Level::kWarning);
  ::testing::internal::CaptureStderr();
  const audio::MusicFeatures silent = AnalyzeAudioFile(dir + "/silence.flac");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(silent.beat_frames.empty());
  EXPECT_EQ(silent.tempo_bpm, 0.0);
  EXPECT_EQ(silent.frame_count, 1 + 3 * 30720 / 512);
  EXPECT_NE(err.find("silence.flac"), std::string::npos) << err;
  EXPECT_NE(err.find("no beats"), std::string::npos) << err;

  // 500 samples: shorter than one 2048-sample analysis frame.
  std::vector<float> tiny(500);
  for (std::size_t i = 0; i < tiny.size(); ++i) tiny[i] = static_cast<float>(std::sin(i * 0.3));
  ASSERT_TRUE(WriteAudio(dir + "/tiny.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 1, tiny));
  const audio::MusicFeatures t = AnalyzeAudioFile(dir + "/tiny.wav");
  EXPECT_EQ(t.frame_count, 1);
  EXPECT_TRUE(t.beat_frames.empty());
  EXPECT_EQ(t.frames.size(), static_cast<std::size_t>(audio::kMusicFeatureDim));
}

// The decoder and resampler against the reference pipeline (libsndfile + resample_poly).
TEST(AudioFile, FromTheAudioFilesTempoAndBeatsAgreeWithTheReferencePipeline) {
  CHOREO_REQUIRE_SHARED();
  const std::string music = testing::SharedDir() + "/data/music/";
  int files = 0;
  int same_tempo = 0;
  for (const std::string& path : audio::testing::ReferencePaths()) {
    const audio::testing::Reference& ref = audio::testing::LoadReference(path);
    const std::string stem = ref.name.substr(0, ref.name.rfind('.'));
    std::string source = music + stem + ".wav";
    if (!std::ifstream(source)) source = music + stem + ".flac";
    const DecodedAudio decoded = LoadAudio(source, audio::AnalysisSampleRate(ref.fps));
    audio::AnalysisSettings settings;
    settings.fps = ref.fps;
    const audio::AnalysisResult a =
        audio::Analyze(decoded.samples.data(), decoded.samples.size(), settings);
    EXPECT_NEAR(a.frame_count, ref.frames, 1) << ref.name;
    ++files;
    same_tempo += a.tempo_bpm == ref.tempo;
    EXPECT_GE(audio::testing::F1(a.beats, ref.beats, 2), 0.95) << ref.name;
    EXPECT_GE(audio::testing::F1(a.beats_default, ref.beats_default, 2), 0.95) << ref.name;
  }
  ASSERT_GE(files, 20);
  EXPECT_GE(same_tempo * 10, 9 * files);
}

TEST(AudioFile, ClickTrackBeatsLandOnTheClicksAndMadmomOnItsAnnotations) {
  CHOREO_REQUIRE_SHARED();
  const std::string music = testing::SharedDir() + "/data/music/";
  std::ifstream json_file(music + "click_times.json");
  ASSERT_TRUE(json_file.good());
  const nlohmann::json clicks = nlohmann::json::parse(json_file);
  int tracks = 0;
  for (const auto& [name, entry] : clicks.items()) {
    if (!std::ifstream(music + name)) continue;  // the json lists more variants than shipped
    ++tracks;
    for (double fps : {60.0, 30.0}) {
      audio::AnalysisSettings settings;
      settings.fps = fps;
      const audio::MusicFeatures f = AnalyzeAudioFile(music + name, settings);
      std::vector<double> times = entry["click_times_s"].get<std::vector<double>>();
      ASSERT_GE(f.beat_frames.size(), times.size() * 9 / 10) << name;
      // Every beat but the last lands within one frame of the frame a click falls in. The last
      // one is librosa's end-of-sequence choice (REFERENCE.md 2.8 step 7), which can sit a few
      // frames early: the reference files have it too (e.g. 1178 for click_128bpm at 60 fps).
      std::size_t matched = 0;
      for (std::size_t i = 0; i < f.beat_frames.size(); ++i) {
        const int b = f.beat_frames[i];
        double nearest = 1e9;
        for (double t : times) nearest = std::min(nearest, std::abs(b - std::round(t * fps)));
        if (i + 1 < f.beat_frames.size()) {
          EXPECT_LE(nearest, 1.0) << name << " at " << fps << " fps, beat frame " << b;
        }
        matched += nearest <= 1.0;
      }
      EXPECT_GE(matched, times.size() * 9 / 10) << name;
    }
  }
  EXPECT_GE(tracks, 4);

  std::ifstream beats_file(music + "madmom_sample.beats");
  std::vector<double> annotations;
  std::string line;
  while (std::getline(beats_file, line)) {
    if (line.empty() || line[0] == '#') continue;
    annotations.push_back(std::stod(line));
  }
  ASSERT_EQ(annotations.size(), 4u);
  // The annotations are 88 BPM apart; librosa's tracker (and so this one, exactly) locks onto
  // 116/120 BPM for this 2.8 s clip at any start BPM from 80 to 120, so only the first and last
  // annotations get a beat within 2 frames. The beats are librosa's own: compare them with the
  // reference pipeline's, and check those two annotations.
  for (const char* ref_name : {"madmom_sample.fps60", "madmom_sample.fps30"}) {
    const audio::testing::Reference& ref =
        audio::testing::LoadReference(testing::SharedDir() + "/refs/librosa/" + ref_name + ".h5");
    audio::AnalysisSettings settings;
    settings.fps = ref.fps;
    const audio::MusicFeatures f = AnalyzeAudioFile(music + "madmom_sample.wav", settings);
    EXPECT_EQ(std::vector<std::int64_t>(f.beat_frames.begin(), f.beat_frames.end()),
              ref.beats_default)
        << ref_name;
    for (double t : {annotations.front(), annotations.back()}) {
      double nearest = 1e9;
      for (int b : f.beat_frames)
        nearest = std::min(nearest, std::abs(b - std::round(t * ref.fps)));
      EXPECT_LE(nearest, 2.0) << "annotation " << t << " s, " << ref_name;
    }
    // Given the tempo (librosa's `bpm` argument, `choreo analyze --bpm`), every annotation gets a
    // beat within 2 frames.
    settings.fixed_bpm =
        60.0 * (annotations.size() - 1) / (annotations.back() - annotations.front());
    const audio::MusicFeatures known = AnalyzeAudioFile(music + "madmom_sample.wav", settings);
    EXPECT_DOUBLE_EQ(known.tempo_bpm, settings.fixed_bpm);
    for (double t : annotations) {
      double nearest = 1e9;
      for (int b : known.beat_frames)
        nearest = std::min(nearest, std::abs(b - std::round(t * ref.fps)));
      EXPECT_LE(nearest, 2.0) << "annotation " << t << " s at " << settings.fixed_bpm << " BPM, "
                              << ref_name;
    }
  }
}

}  // namespace
}  // namespace choreo::storage
