#include "storage/audio_file.h"

#include <sndfile.h>
#include <soxr.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

constexpr sf_count_t kChunkFrames = 1 << 16;

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};

struct SoxrDeleter {
  void operator()(soxr_t resampler) const { soxr_delete(resampler); }
};

std::string Seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f s", seconds);
  return text;
}

// ceil(n * target / source), exactly when both rates are whole numbers (as resample_poly's
// output length).
std::size_t ResampledLength(std::size_t n, double source, double target) {
  if (source == std::floor(source) && target == std::floor(target) && source < 1e7 &&
      target < 1e7) {
    const auto s = static_cast<unsigned long long>(source);
    const auto t = static_cast<unsigned long long>(target);
    return static_cast<std::size_t>((static_cast<unsigned long long>(n) * t + s - 1) / s);
  }
  return static_cast<std::size_t>(std::ceil(static_cast<double>(n) * target / source));
}

class Resampler {
 public:
  Resampler(const std::string& path, double source, double target) {
    const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
    const soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
    const soxr_runtime_spec_t runtime = soxr_runtime_spec(1);
    soxr_error_t error = nullptr;
    resampler_.reset(soxr_create(source, target, 1, &error, &io, &quality, &runtime));
    Require(error == nullptr && resampler_ != nullptr, ErrorKind::kInternal,
            path + ": cannot resample " + std::to_string(source) + " Hz to " +
                std::to_string(target) + " Hz: " + (error ? error : "soxr_create failed"));
    ratio_ = target / source;
    path_ = path;
  }

  // Feeds `count` samples (nullptr to flush) and appends the output to `out`. Output goes
  // through a small buffer, so `out` grows only by what soxr produced (its reserve holds).
  void Process(const float* in, std::size_t count, std::vector<float>& out) {
    std::size_t consumed = 0;
    for (;;) {
      const std::size_t remaining = count - consumed;
      const std::size_t room = static_cast<std::size_t>(std::ceil(remaining * ratio_)) + 256;
      if (buffer_.size() < room) buffer_.resize(room);
      std::size_t used = 0;
      std::size_t done = 0;
      const soxr_error_t error =
          soxr_process(resampler_.get(), in ? in + consumed : nullptr, in ? remaining : 0, &used,
                       buffer_.data(), room, &done);
      if (error != nullptr) throw Error(ErrorKind::kInternal, path_ + ": soxr: " + error);
      out.insert(out.end(), buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(done));
      consumed += used;
      if (in != nullptr && consumed >= count && done < room) return;
      if (in == nullptr && done == 0) return;
    }
  }

 private:
  std::unique_ptr<soxr, SoxrDeleter> resampler_;
  double ratio_ = 1.0;
  std::string path_;
  std::vector<float> buffer_;
};

// Why libsndfile could not open `path`, which exists and is a regular file. (For content it does
// not recognise, libsndfile's MPEG probe says "File does not exist or is not a regular file".)
std::string OpenFailure(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) == 0 && !ec) return "the file is empty (0 bytes)";
  const std::string said = sf_strerror(nullptr);
  if (said.find("does not exist") != std::string::npos ||
      said.find("not recognised") != said.npos) {
    return "its content is not audio in a format libsndfile reads (WAV, FLAC, Ogg, MP3, ...)";
  }
  return said;
}

// The sample frames the header of an uncompressed file (WAV, AIFF, AU) declares. libsndfile
// shrinks `frames` to what the file holds and says so only in its log, on the line of the audio
// data chunk: "data : 176400 (should be 132300)". A size of 0xFFFFFFFF is a stream's "unknown".
sf_count_t DeclaredFrames(SNDFILE* file, sf_count_t frames) {
  char log[8192] = {};
  sf_command(file, SFC_GET_LOG_INFO, log, sizeof(log));
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    line.erase(0, line.find_first_not_of(' '));
    const bool data_chunk = line.rfind("data ", 0) == 0 || line.rfind("SSND ", 0) == 0 ||
                            line.rfind("Data Size ", 0) == 0;
    const std::size_t colon = line.find(':');
    const std::size_t should = line.find("(should be ");
    if (!data_chunk || colon == std::string::npos || should == std::string::npos) continue;
    const unsigned long long declared = std::strtoull(line.c_str() + colon + 1, nullptr, 10);
    const unsigned long long held = std::strtoull(line.c_str() + should + 11, nullptr, 10);
    if (declared == 0xFFFFFFFFull || held == 0 || held >= declared || frames <= 0) continue;
    return static_cast<sf_count_t>(
        std::llround(static_cast<double>(frames) * static_cast<double>(declared) / held));
  }
  return frames;
}

// A decode that stopped early (an error, or fewer frames than the header declares): a warning
// naming how much was read, or an error when that is less than half of the declared length.
void CheckDecodedLength(const std::string& path, std::size_t decoded, sf_count_t declared,
                        double rate, int sf_status) {
  const bool known = declared > 0 && declared < (sf_count_t{1} << 40);
  const bool short_read = known && decoded < static_cast<std::size_t>(declared);
  if (sf_status == SF_ERR_NO_ERROR && !short_read) return;
  const std::string what =
      path + ": decoding stopped after " + Seconds(decoded / rate) +
      (known ? " of the " + Seconds(declared / rate) + " its header declares" : "") +
      (sf_status != SF_ERR_NO_ERROR ? " (" + std::string(sf_error_number(sf_status)) + ")"
                                    : " (the file is damaged or truncated)");
  const bool less_than_half =
      known ? 2 * decoded < static_cast<std::size_t>(declared) : decoded == 0;
  Require(!less_than_half, ErrorKind::kFormat, what);
  log::Warn(what);
}

}  // namespace

DecodedAudio LoadAudio(const std::string& path, double target_rate) {
  std::error_code ec;
  Require(std::filesystem::exists(path, ec), ErrorKind::kNotFound, path + ": no such file");
  Require(!std::filesystem::is_directory(path, ec), ErrorKind::kFormat,
          path + ": is a folder, not an audio file");
  Require(target_rate <= 0 || (target_rate >= 1000 && target_rate <= 768000),
          ErrorKind::kInvalidInput,
          path + ": target sample rate " + std::to_string(target_rate) + " Hz is out of range");
  SF_INFO info{};
  std::unique_ptr<SNDFILE, SndfileCloser> file(sf_open(path.c_str(), SFM_READ, &info));
  if (file == nullptr) {
    throw Error(ErrorKind::kFormat, path + ": cannot decode audio: " + OpenFailure(path));
  }
  Require(info.channels >= 1, ErrorKind::kFormat, path + ": audio has no channels");
  Require(info.samplerate >= 1000 && info.samplerate <= 768000, ErrorKind::kFormat,
          path + ": unsupported sample rate " + std::to_string(info.samplerate) + " Hz");

  DecodedAudio decoded;
  decoded.source_sample_rate = info.samplerate;
  decoded.source_channels = info.channels;
  const double source_rate = info.samplerate;
  if (target_rate <= 0) target_rate = source_rate;
  decoded.sample_rate = target_rate;
  const bool resample = source_rate != target_rate;
  const int channels = info.channels;
  if (info.frames > 0 && info.frames < (sf_count_t{1} << 40)) {
    decoded.samples.reserve(
        ResampledLength(static_cast<std::size_t>(info.frames), source_rate, target_rate) + 512);
  }
  std::unique_ptr<Resampler> resampler;
  if (resample) resampler = std::make_unique<Resampler>(path, source_rate, target_rate);

  std::vector<float> interleaved(static_cast<std::size_t>(kChunkFrames) * channels);
  std::vector<float> mono(static_cast<std::size_t>(kChunkFrames));
  std::size_t total_frames = 0;
  for (;;) {
    const sf_count_t got = sf_readf_float(file.get(), interleaved.data(), kChunkFrames);
    if (got <= 0) break;
    for (sf_count_t i = 0; i < got; ++i) {
      const float* frame = interleaved.data() + static_cast<std::size_t>(i) * channels;
      float value;
      if (channels == 1) {
        value = frame[0];
      } else {
        double sum = 0.0;
        for (int c = 0; c < channels; ++c) sum += frame[c];
        value = static_cast<float>(sum / channels);
      }
      if (!std::isfinite(value)) {
        throw Error(ErrorKind::kInvalidInput,
                    path + ": sample " + std::to_string(total_frames + i) + " (at " +
                        Seconds((total_frames + i) / source_rate) + ") is " +
                        (std::isnan(value) ? "NaN" : "infinite"));
      }
      mono[static_cast<std::size_t>(i)] = value;
    }
    if (resampler) {
      resampler->Process(mono.data(), static_cast<std::size_t>(got), decoded.samples);
    } else {
      decoded.samples.insert(decoded.samples.end(), mono.begin(), mono.begin() + got);
    }
    total_frames += static_cast<std::size_t>(got);
  }
  CheckDecodedLength(path, total_frames, DeclaredFrames(file.get(), info.frames), source_rate,
                     sf_error(file.get()));
  Require(total_frames > 0, ErrorKind::kInvalidInput, path + ": contains no audio samples");
  decoded.source_frames = total_frames;
  if (resampler) {
    resampler->Process(nullptr, 0, decoded.samples);
    decoded.samples.resize(ResampledLength(total_frames, source_rate, target_rate), 0.0f);
  }
  return decoded;
}

std::vector<float> ResampleAudio(const float* samples, std::size_t count, double source_rate,
                                 double target_rate, const std::string& what) {
  for (const double rate : {source_rate, target_rate}) {
    Require(rate >= 1000 && rate <= 768000, ErrorKind::kInvalidInput,
            what + ": sample rate " + std::to_string(rate) + " Hz is out of range (1000..768000)");
  }
  if (source_rate == target_rate) return std::vector<float>(samples, samples + count);
  std::vector<float> out;
  out.reserve(ResampledLength(count, source_rate, target_rate) + 512);
  Resampler resampler(what, source_rate, target_rate);
  resampler.Process(samples, count, out);
  resampler.Process(nullptr, 0, out);
  out.resize(ResampledLength(count, source_rate, target_rate), 0.0f);
  return out;
}

AudioFileAnalysis AnalyzeAudioFileFully(const std::string& path,
                                        const audio::AnalysisSettings& settings,
                                        bool keep_melspec) {
  AudioFileAnalysis out;
  out.decoded = LoadAudio(path, audio::AnalysisSampleRate(settings.fps));
  const std::vector<float>& y = out.decoded.samples;
  try {
    out.analysis = audio::Analyze(y.data(), y.size(), settings, keep_melspec);
  } catch (const Error& e) {
    throw Error(e.kind(), path + ": " + e.what());
  }
  return out;
}

audio::MusicFeatures AnalyzeAudioFile(const std::string& path,
                                      const audio::AnalysisSettings& settings) {
  const DecodedAudio decoded = LoadAudio(path, audio::AnalysisSampleRate(settings.fps));
  try {
    audio::AnalysisSettings named = settings;
    named.source_name = path;
    return audio::AnalyzeSamples(decoded.samples.data(), decoded.samples.size(), named);
  } catch (const Error& e) {
    throw Error(e.kind(), path + ": " + e.what());
  }
}

const std::vector<std::string>& AudioFileExtensions() {
  static const std::vector<std::string> extensions = {"wav", "flac", "mp3",  "ogg", "opus",
                                                      "oga", "aif",  "aiff", "au",  "w64"};
  return extensions;
}

bool HasAudioFileExtension(const std::string& path) {
  const std::string extension = LowerExtension(path);
  const std::vector<std::string>& all = AudioFileExtensions();
  return std::find(all.begin(), all.end(), extension) != all.end();
}

std::string FindAudioFile(const std::string& folder, const std::string& stem) {
  for (const std::string& extension : AudioFileExtensions()) {
    const std::filesystem::path candidate =
        std::filesystem::path(folder) / (stem + "." + extension);
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

}  // namespace choreo::storage
