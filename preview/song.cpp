// The song for the HTML preview: compressed files as they are, uncompressed ones transcoded to
// Ogg Vorbis in memory with libsndfile (a 5-minute WAV is ~50 MB, its Vorbis ~5 MB).
#include <sndfile.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "preview/html.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

// Vorbis quality: libsndfile maps compression level 0..1 onto Vorbis quality 1..0; 0.6 gives
// about 110 kbit/s stereo, plenty for watching a dance.
constexpr double kVorbisCompressionLevel = 0.6;
constexpr sf_count_t kChunkFrames = 8192;

struct MemoryFile {
  std::string data;
  sf_count_t position = 0;
};

sf_count_t MemoryLength(void* user) {
  return sf_count_t(static_cast<MemoryFile*>(user)->data.size());
}

sf_count_t MemorySeek(sf_count_t offset, int whence, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  sf_count_t base = 0;
  if (whence == SEEK_CUR) base = file->position;
  if (whence == SEEK_END) base = sf_count_t(file->data.size());
  const sf_count_t target = base + offset;
  if (target < 0) return -1;
  file->position = target;
  return target;
}

sf_count_t MemoryRead(void* out, sf_count_t count, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  const sf_count_t size = sf_count_t(file->data.size());
  const sf_count_t n = std::max<sf_count_t>(0, std::min(count, size - file->position));
  if (n > 0) std::memcpy(out, file->data.data() + file->position, std::size_t(n));
  file->position += n;
  return n;
}

sf_count_t MemoryWrite(const void* in, sf_count_t count, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  const std::size_t end = std::size_t(file->position + count);
  if (end > file->data.size()) file->data.resize(end);
  std::memcpy(file->data.data() + file->position, in, std::size_t(count));
  file->position += count;
  return count;
}

sf_count_t MemoryTell(void* user) {
  return static_cast<MemoryFile*>(user)->position;
}

// libsndfile gives each Ogg stream a random serial number; a fixed one (and each page's CRC
// recomputed) makes the same song give the same bytes, so previews are reproducible.
constexpr std::uint32_t kOggSerial = 0x63686f72;  // "chor"

std::uint32_t OggCrc(const unsigned char* data, std::size_t size) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t r = i << 24;
      for (int k = 0; k < 8; ++k) r = (r & 0x80000000u) ? (r << 1) ^ 0x04c11db7u : r << 1;
      t[i] = r;
    }
    return t;
  }();
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < size; ++i) crc = (crc << 8) ^ table[((crc >> 24) ^ data[i]) & 0xff];
  return crc;
}

void SetOggSerial(std::string& ogg, std::uint32_t serial, const std::string& name) {
  auto* bytes = reinterpret_cast<unsigned char*>(ogg.data());
  std::size_t pos = 0;
  while (pos < ogg.size()) {
    Require(pos + 27 <= ogg.size() && std::memcmp(bytes + pos, "OggS", 4) == 0,
            ErrorKind::kInternal, name + ": the Ogg encoder wrote an unexpected page");
    const std::size_t segments = bytes[pos + 26];
    Require(pos + 27 + segments <= ogg.size(), ErrorKind::kInternal, name + ": short Ogg page");
    std::size_t size = 27 + segments;
    for (std::size_t i = 0; i < segments; ++i) size += bytes[pos + 27 + i];
    Require(pos + size <= ogg.size(), ErrorKind::kInternal, name + ": short Ogg page");
    for (int b = 0; b < 4; ++b) {
      bytes[pos + 14 + b] = static_cast<unsigned char>(serial >> (8 * b));
      bytes[pos + 22 + b] = 0;
    }
    const std::uint32_t crc = OggCrc(bytes + pos, size);
    for (int b = 0; b < 4; ++b) bytes[pos + 22 + b] = static_cast<unsigned char>(crc >> (8 * b));
    pos += size;
  }
}

class SndFile {
 public:
  explicit SndFile(SNDFILE* file) : file_(file) {}
  ~SndFile() {
    if (file_) sf_close(file_);
  }
  SndFile(const SndFile&) = delete;
  SndFile& operator=(const SndFile&) = delete;
  SNDFILE* get() const { return file_; }
  // Closing flushes the encoder; its result matters for the writer.
  int Close() {
    const int result = file_ ? sf_close(file_) : 0;
    file_ = nullptr;
    return result;
  }

 private:
  SNDFILE* file_;
};

std::string TranscodeToVorbis(const std::string& path) {
  SF_INFO in_info{};
  SndFile in(sf_open(path.c_str(), SFM_READ, &in_info));
  Require(in.get() != nullptr, ErrorKind::kFormat,
          path + ": not an audio file libsndfile can read (" + sf_strerror(nullptr) + ")");
  Require(in_info.channels >= 1 && in_info.channels <= 8 && in_info.samplerate >= 8000 &&
              in_info.samplerate <= 192000,
          ErrorKind::kFormat,
          path + ": " + std::to_string(in_info.channels) + " channels at " +
              std::to_string(in_info.samplerate) + " Hz cannot be embedded as Ogg Vorbis");

  MemoryFile memory;
  SF_VIRTUAL_IO io{MemoryLength, MemorySeek, MemoryRead, MemoryWrite, MemoryTell};
  SF_INFO out_info{};
  out_info.samplerate = in_info.samplerate;
  out_info.channels = in_info.channels;
  out_info.format = SF_FORMAT_OGG | SF_FORMAT_VORBIS;
  SndFile out(sf_open_virtual(&io, SFM_WRITE, &out_info, &memory));
  Require(out.get() != nullptr, ErrorKind::kInternal,
          path + ": cannot start an Ogg Vorbis encoder (" + sf_strerror(nullptr) + ")");
  double level = kVorbisCompressionLevel;
  sf_command(out.get(), SFC_SET_COMPRESSION_LEVEL, &level, sizeof(level));

  std::vector<float> chunk(std::size_t(kChunkFrames) * in_info.channels);
  for (;;) {
    const sf_count_t got = sf_readf_float(in.get(), chunk.data(), kChunkFrames);
    if (got <= 0) break;
    const bool finite = std::all_of(chunk.begin(), chunk.begin() + got * in_info.channels,
                                    [](float v) { return std::isfinite(v); });
    Require(finite, ErrorKind::kInvalidInput,
            path + ": the audio contains NaN or infinite samples");
    Require(sf_writef_float(out.get(), chunk.data(), got) == got, ErrorKind::kInternal,
            path + ": the Ogg Vorbis encoder refused samples (" + sf_strerror(out.get()) + ")");
  }
  Require(sf_error(in.get()) == SF_ERR_NO_ERROR, ErrorKind::kFormat,
          path + ": decoding failed (" + sf_strerror(in.get()) + ")");
  Require(out.Close() == 0, ErrorKind::kInternal, path + ": the Ogg Vorbis encoder failed");
  SetOggSerial(memory.data, kOggSerial, path);
  return std::move(memory.data);
}

}  // namespace

PreviewSong LoadPreviewSong(const std::string& path, bool as_is) {
  namespace fs = std::filesystem;
  std::error_code ec;
  Require(fs::is_regular_file(path, ec), ErrorKind::kNotFound, path + ": song file not found");
  PreviewSong song;
  song.name = fs::path(path).filename().string();
  const std::string ext = LowerExtension(path);
  static const std::pair<const char*, const char*> kEmbedded[] = {
      {"mp3", "audio/mpeg"}, {"ogg", "audio/ogg"},   {"oga", "audio/ogg"},
      {"opus", "audio/ogg"}, {"flac", "audio/flac"}, {"wav", "audio/wav"},
      {"m4a", "audio/mp4"},  {"aac", "audio/aac"},   {"webm", "audio/webm"},
  };
  const bool compressed =
      ext == "mp3" || ext == "ogg" || ext == "oga" || ext == "opus" || ext == "flac";
  if (compressed || as_is) {
    song.mime = "application/octet-stream";
    for (const auto& [e, mime] : kEmbedded) {
      if (ext == e) song.mime = mime;
    }
    song.bytes = ReadFile(path);
    Require(!song.bytes.empty(), ErrorKind::kFormat, path + ": the song file is empty");
    return song;
  }
  song.mime = "audio/ogg";
  song.bytes = TranscodeToVorbis(path);
  song.transcoded = true;
  song.name += " (as Ogg Vorbis)";
  return song;
}

}  // namespace choreo::storage
