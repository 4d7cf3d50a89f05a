#include "storage/audio_file.h"

#include <mpg123.h>
#include <sndfile.h>
#include <soxr.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

constexpr std::size_t kChunkFrames = 1 << 16;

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

constexpr const char* kNotAudio =
    "its content is not audio in a format libsndfile reads (WAV, FLAC, Ogg, MP3, ...)";

// Why libsndfile could not open `path`, which exists and is a regular file. (For content it does
// not recognise, libsndfile's MPEG probe says "File does not exist or is not a regular file".)
std::string OpenFailure(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) == 0 && !ec) return "the file is empty (0 bytes)";
  const std::string said = sf_strerror(nullptr);
  if (said.find("does not exist") != std::string::npos ||
      said.find("not recognised") != said.npos) {
    return kNotAudio;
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

// A decode that stopped early (a decoder error, or fewer frames than the header declares): a
// warning naming how much was read, or an error when that is less than half of the declared
// length. `decoder_error` is "" when the decoder reached the end without one.
void CheckDecodedLength(const std::string& path, std::size_t decoded, long long declared,
                        double rate, const std::string& decoder_error) {
  const bool known = declared > 0 && declared < (1LL << 40);
  const bool short_read = known && decoded < static_cast<std::size_t>(declared);
  if (decoder_error.empty() && !short_read) return;
  const std::string what =
      path + ": decoding stopped after " + Seconds(decoded / rate) +
      (known ? " of the " + Seconds(declared / rate) + " its header declares" : "") +
      (!decoder_error.empty() ? " (" + decoder_error + ")" : " (the file is damaged or truncated)");
  const bool less_than_half =
      known ? 2 * decoded < static_cast<std::size_t>(declared) : decoded == 0;
  Require(!less_than_half, ErrorKind::kFormat, what);
  log::Warn(what);
}

// An open audio file read as interleaved float frames.
class Decoder {
 public:
  virtual ~Decoder() = default;
  // Up to `frames` frames into `out`; 0 at the end, or after an error (then Failure() says which).
  virtual std::size_t Read(float* out, std::size_t frames) = 0;
  virtual std::string Failure() const = 0;
  int channels = 0;
  int sample_rate = 0;
  long long declared_frames = 0;  // the length the file declares; <= 0 when unknown
};

class SndfileDecoder : public Decoder {
 public:
  SndfileDecoder(SNDFILE* file, const SF_INFO& info) : file_(file) {
    channels = info.channels;
    sample_rate = info.samplerate;
    declared_frames = DeclaredFrames(file, info.frames);
  }
  std::size_t Read(float* out, std::size_t frames) override {
    const sf_count_t got = sf_readf_float(file_.get(), out, static_cast<sf_count_t>(frames));
    return got > 0 ? static_cast<std::size_t>(got) : 0;
  }
  std::string Failure() const override {
    const int status = sf_error(file_.get());
    return status == SF_ERR_NO_ERROR ? "" : sf_error_number(status);
  }

 private:
  std::unique_ptr<SNDFILE, SndfileCloser> file_;
};

struct Mpg123Closer {
  void operator()(mpg123_handle* handle) const {
    mpg123_close(handle);
    mpg123_delete(handle);
  }
};

// MPEG audio (MP3, MP2) through libmpg123 itself, with the flags libsndfile gives it (so the
// samples are the ones libsndfile decoded) plus MPG123_QUIET, which libsndfile cannot set: the
// library's notes on damaged frames went to stderr, even under -q.
class Mp3Decoder : public Decoder {
 public:
  explicit Mp3Decoder(const std::string& path) {
    int status = MPG123_OK;
    handle_.reset(mpg123_new(nullptr, &status));
    Require(handle_ != nullptr, ErrorKind::kInternal,
            path + ": cannot start the MP3 decoder: " + mpg123_plain_strerror(status));
    mpg123_handle* h = handle_.get();
    mpg123_param(h, MPG123_ADD_FLAGS,
                 MPG123_QUIET | MPG123_FORCE_FLOAT | MPG123_GAPLESS | MPG123_NO_FRANKENSTEIN, 0.0);
    mpg123_param(h, MPG123_REMOVE_FLAGS, MPG123_AUTO_RESAMPLE, 0.0);
    long rate = 0;
    int encoding = 0;
    if (mpg123_open(h, path.c_str()) != MPG123_OK ||
        mpg123_getformat(h, &rate, &channels, &encoding) != MPG123_OK) {
      throw Error(ErrorKind::kFormat, path + ": cannot decode audio: no MPEG audio frame " +
                                          "could be read (" + mpg123_strerror(h) + ")");
    }
    sample_rate = static_cast<int>(rate);
    off_t length = mpg123_length(h);
    if (length <= 0 && mpg123_scan(h) == MPG123_OK) length = mpg123_length(h);
    long accurate = 0;
    double unused = 0.0;
    mpg123_getstate(h, MPG123_ACCURATE, &accurate, &unused);
    // Without a header that gives the length, it is estimated from the file's size: allow two
    // frames of slack before a decode counts as short.
    declared_frames = accurate ? length : std::max<long long>(0, length - 2 * 1152);
    if (encoding != MPG123_ENC_FLOAT_32) mpg123_format(h, rate, channels, MPG123_ENC_FLOAT_32);
  }
  std::size_t Read(float* out, std::size_t frames) override {
    if (ended_) return 0;
    const std::size_t frame_bytes = sizeof(float) * static_cast<std::size_t>(channels);
    std::size_t bytes = 0;
    const int status = mpg123_read(handle_.get(), out, frames * frame_bytes, &bytes);
    if (status == MPG123_NEW_FORMAT) {
      error_ = "the sample rate or channel count changes inside the stream";
    } else if (status != MPG123_OK && status != MPG123_DONE) {
      error_ = mpg123_strerror(handle_.get());
    }
    ended_ = status != MPG123_OK || bytes == 0;
    return bytes / frame_bytes;
  }
  std::string Failure() const override { return error_; }

 private:
  std::unique_ptr<mpg123_handle, Mpg123Closer> handle_;
  std::string error_;
  bool ended_ = false;
};

// The first 12 bytes of `path` after an ID3v2 tag if there is one (a tag can precede MP3, FLAC
// or WAV); fewer when the file is shorter.
std::string LeadingBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[12] = {};
  in.read(b, 10);
  if (in.gcount() == 10 && b[0] == 'I' && b[1] == 'D' && b[2] == '3') {
    const auto u = [&](int i) { return static_cast<unsigned char>(b[i]); };
    const std::streamoff size =
        ((u(6) & 0x7F) << 21) | ((u(7) & 0x7F) << 14) | ((u(8) & 0x7F) << 7) | (u(9) & 0x7F);
    in.seekg(10 + size + ((u(5) & 0x10) ? 10 : 0));
    in.read(b, 12);
    return std::string(b, static_cast<std::size_t>(in.gcount()));
  }
  in.read(b + 10, 2);
  return std::string(b, static_cast<std::size_t>(10 + std::max<std::streamsize>(in.gcount(), 0)));
}

// Whether the bytes begin with an MPEG audio frame header.
bool IsMpegAudio(const std::string& b) {
  if (b.size() < 4) return false;
  const auto u = [&](int i) { return static_cast<unsigned char>(b[i]); };
  const int layer = (u(1) >> 1) & 3, bitrate = u(2) >> 4, rate = (u(2) >> 2) & 3;
  return u(0) == 0xFF && (u(1) & 0xE0) == 0xE0 && layer != 0 && bitrate != 15 && rate != 3;
}

// Whether the bytes begin with the signature of a container libsndfile recognises by its content
// (its guess_file_type: RIFF/RIFX/RF64 WAVE, W64, AIFF, 8SVX, AU, PAF, NIST, VOC, IRCAM, MAT4/5,
// PVF, XI, CAF, Ogg, WVE, DWD, TXW, SDS, MPC2K, REX2, FLAC, AVR; HTK by its header's length).
// For anything else libsndfile falls back to probing for MPEG frames, and libmpg123 then prints
// notes to stderr that choreo cannot silence through libsndfile.
bool HasSndfileSignature(const std::string& b, std::uintmax_t file_size) {
  if (b.size() < 12) return false;
  const auto at = [&](int i, const char* tag) { return b.compare(i, 4, tag, 4) == 0; };
  const auto u = [&](int i) { return static_cast<unsigned char>(b[i]); };
  if ((at(0, "RIFF") || at(0, "RIFX") || at(0, "RF64")) && at(8, "WAVE")) return true;
  if (at(0, "FORM") && (at(8, "AIFF") || at(8, "AIFC") || at(8, "8SVX") || at(8, "16SV")))
    return true;
  for (const char* tag :
       {"riff", ".snd", "dns.", "fap ", " paf", "NIST", "PVF1", "OggS", "fLaC", "2BIT", "LM89"})
    if (at(0, tag)) return true;
  if (at(0, "Crea") && at(4, "tive")) return true;
  if ((u(0) == 0x64 && u(1) == 0xA3 && (u(2) & 0xF8) == 0 && u(3) == 0) ||
      (u(0) == 0 && (u(1) & 0xF8) == 0 && u(2) == 0xA3 && u(3) == 0x64))
    return true;  // IRCAM
  if (b.compare(0, 12, std::string("\0\0\x03\xE8\0\0\0\x01\0\0\0\x01", 12)) == 0 ||
      b.compare(0, 12, std::string("\0\0\0\0\x01\0\0\0\x01\0\0\0", 12)) == 0)
    return true;  // MAT4
  if (at(0, "MATL") && at(4, "AB 5")) return true;
  if (at(0, "Exte") && at(4, "nded") && at(8, " Ins")) return true;
  if (at(0, "caff") && at(8, "desc")) return true;
  if (at(0, "ALaw") && at(4, "Soun") && at(8, "dFil")) return true;
  if (at(0, "Diam") && at(4, "ondW") && at(8, "are ")) return true;
  if (u(0) == '5' && u(1) == '3' && u(2) == 0 && u(3) == 0) return true;                // TXW
  if (u(0) == 0xF0 && u(1) == 0x7E && (u(2) & 0x80) == 0 && u(3) == 0x01) return true;  // SDS
  if (u(0) == 1 && u(1) == 4) return true;                                              // MPC2K
  if (at(0, "CAT ") && at(8, "REX2")) return true;
  const std::uint32_t htk_samples = (u(0) << 24) | (u(1) << 16) | (u(2) << 8) | u(3);
  return u(8) == 0 && u(9) == 2 && u(10) == 0 && u(11) == 0 &&
         2 * std::uintmax_t(htk_samples) + 12 == file_size;
}

// The decoder for `path`: libmpg123 for MPEG audio, libsndfile for the rest. Content with no
// signature goes to libmpg123 too (quietly): libsndfile would only have probed it for MPEG frames.
std::unique_ptr<Decoder> OpenDecoder(const std::string& path) {
  const std::string leading = LeadingBytes(path);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (IsMpegAudio(leading)) return std::make_unique<Mp3Decoder>(path);
  if (size > 0 && !HasSndfileSignature(leading, ec ? 0 : size)) {
    try {
      return std::make_unique<Mp3Decoder>(path);
    } catch (const Error&) {
      throw Error(ErrorKind::kFormat, path + ": cannot decode audio: " + kNotAudio);
    }
  }
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (file == nullptr) {
    throw Error(ErrorKind::kFormat, path + ": cannot decode audio: " + OpenFailure(path));
  }
  if ((info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG) {
    sf_close(file);
    return std::make_unique<Mp3Decoder>(path);
  }
  return std::make_unique<SndfileDecoder>(file, info);
}

}  // namespace

std::uint64_t AudioSamples(const std::string& path) {
  SF_INFO info{};
  const std::unique_ptr<SNDFILE, SndfileCloser> file(sf_open(path.c_str(), SFM_READ, &info));
  if (file == nullptr || info.channels <= 0 || info.frames <= 0 ||
      info.frames >= (sf_count_t{1} << 40)) {
    return 0;
  }
  return std::uint64_t(info.frames) * std::uint64_t(info.channels);
}

namespace {

// The decoder of `path`, after the checks of the file, the requested rate and what it declares.
std::unique_ptr<Decoder> CheckedDecoder(const std::string& path, double target_rate) {
  std::error_code ec;
  Require(std::filesystem::exists(path, ec), ErrorKind::kNotFound, path + ": no such file");
  Require(!std::filesystem::is_directory(path, ec), ErrorKind::kFormat,
          path + ": is a folder, not an audio file");
  Require(target_rate <= 0 || (target_rate >= 1000 && target_rate <= 768000),
          ErrorKind::kInvalidInput,
          path + ": target sample rate " + std::to_string(target_rate) + " Hz is out of range");
  std::unique_ptr<Decoder> decoder = OpenDecoder(path);
  Require(decoder->channels >= 1, ErrorKind::kFormat, path + ": audio has no channels");
  Require(decoder->sample_rate >= 1000 && decoder->sample_rate <= 768000, ErrorKind::kFormat,
          path + ": unsupported sample rate " + std::to_string(decoder->sample_rate) + " Hz");
  return decoder;
}

// Room for the samples the header declares, but no more than the file could hold: a damaged
// header may declare gigabytes (16 frames a byte allows for any compression audio files reach).
void ReserveDeclared(const std::string& path, const Decoder& decoder, double target_rate,
                     std::vector<float>* samples) {
  if (decoder.declared_frames <= 0 || decoder.declared_frames >= (1LL << 40)) return;
  std::error_code size_error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, size_error);
  const long long plausible =
      size_error ? 0 : static_cast<long long>(std::min<std::uintmax_t>(bytes, 1ULL << 36)) * 16;
  const long long frames = std::min(decoder.declared_frames, plausible);
  samples->reserve(
      ResampledLength(static_cast<std::size_t>(frames), decoder.sample_rate, target_rate) + 512);
}

// The mean of each frame's channels into mono[0 .. frames); a NaN or infinite one is an error
// naming its sample (frame `first` of the file is interleaved[0]).
void MixToMono(const std::string& path, const std::vector<float>& interleaved, std::size_t frames,
               int channels, std::size_t first, double source_rate, std::vector<float>* mono) {
  for (std::size_t i = 0; i < frames; ++i) {
    const float* frame = interleaved.data() + i * channels;
    float value;
    if (channels == 1) {
      value = frame[0];
    } else {
      double sum = 0.0;
      for (int c = 0; c < channels; ++c) sum += frame[c];
      value = static_cast<float>(sum / channels);
    }
    if (!std::isfinite(value)) {
      throw Error(ErrorKind::kInvalidInput, path + ": sample " + std::to_string(first + i) +
                                                " (at " + Seconds((first + i) / source_rate) +
                                                ") is " + (std::isnan(value) ? "NaN" : "infinite"));
    }
    (*mono)[i] = value;
  }
}

}  // namespace

DecodedAudio LoadAudio(const std::string& path, double target_rate) {
  const std::unique_ptr<Decoder> decoder = CheckedDecoder(path, target_rate);
  DecodedAudio decoded;
  decoded.source_sample_rate = decoder->sample_rate;
  decoded.source_channels = decoder->channels;
  const double source_rate = decoder->sample_rate;
  if (target_rate <= 0) target_rate = source_rate;
  decoded.sample_rate = target_rate;
  ReserveDeclared(path, *decoder, target_rate, &decoded.samples);
  std::unique_ptr<Resampler> resampler;
  if (source_rate != target_rate) {
    resampler = std::make_unique<Resampler>(path, source_rate, target_rate);
  }

  const int channels = decoder->channels;
  std::vector<float> interleaved(kChunkFrames * static_cast<std::size_t>(channels));
  std::vector<float> mono(kChunkFrames);
  std::size_t total_frames = 0;
  for (;;) {
    const std::size_t got = decoder->Read(interleaved.data(), kChunkFrames);
    if (got == 0) break;
    MixToMono(path, interleaved, got, channels, total_frames, source_rate, &mono);
    if (resampler) {
      resampler->Process(mono.data(), got, decoded.samples);
    } else {
      decoded.samples.insert(decoded.samples.end(), mono.begin(),
                             mono.begin() + static_cast<std::ptrdiff_t>(got));
    }
    total_frames += got;
  }
  CheckDecodedLength(path, total_frames, decoder->declared_frames, source_rate, decoder->Failure());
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
