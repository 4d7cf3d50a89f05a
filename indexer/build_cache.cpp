#include "indexer/build_cache.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "storage/checksum.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"

namespace choreo::indexer {
namespace fs = std::filesystem;

namespace {

// Size and modification time (ns) of a file, the fingerprint that decides whether its cached
// checksum still holds.
bool Stat(const std::string& path, std::int64_t* size, std::int64_t* mtime_ns) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return false;
  *size = static_cast<std::int64_t>(st.st_size);
  *mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return true;
}

// A temporary name no other thread or process uses at the same time (two tracks may share a
// motion file, so two threads may store the same entry at once; the last rename wins).
std::string UniqueTemporary(const std::string& entry) {
  static std::atomic<std::uint64_t> counter{0};
  return entry + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

void Publish(const std::string& temporary, const std::string& entry) {
  std::error_code ec;
  fs::rename(temporary, entry, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw Error(ErrorKind::kIo, entry + ": cannot write cache entry");
  }
}

void WriteEntry(const std::string& entry, const std::string& bytes) {
  storage::EnsureParentFolder(entry);
  const std::string temporary = UniqueTemporary(entry);
  {
    std::ofstream out(temporary, std::ios::binary);
    out << bytes;
    out.close();
    Require(out.good(), ErrorKind::kIo, entry + ": cannot write cache entry (disk full?)");
  }
  Publish(temporary, entry);
}

// Cache entry names: a digest, so any key (a path, a checksum) makes a safe file name.
std::string Digest(const std::string& text) {
  return storage::BytesChecksum(text).substr(6);
}

}  // namespace

BuildCache::BuildCache(std::string folder, bool enabled)
    : folder_(std::move(folder)), enabled_(enabled) {}

std::string BuildCache::Entry(const std::string& kind, const std::string& key,
                              const char* extension) const {
  return (fs::path(folder_) / kind / (Digest(key) + extension)).string();
}

std::string BuildCache::FileChecksum(const std::string& path) const {
  std::int64_t size = 0, mtime = 0;
  const bool have_stat = Stat(path, &size, &mtime);
  if (!enabled_ || !have_stat) return storage::FileChecksum(path);
  const std::string absolute = fs::absolute(path).lexically_normal().string();
  const std::string entry = Entry("files", absolute, ".json");
  try {
    if (fs::is_regular_file(entry)) {
      const nlohmann::json j = nlohmann::json::parse(storage::ReadFile(entry));
      if (j.at("path") == absolute && j.at("size") == size && j.at("mtime_ns") == mtime) {
        return j.at("checksum").get<std::string>();
      }
    }
  } catch (const std::exception&) {
    // A damaged entry: recompute below.
  }
  const std::string checksum = storage::FileChecksum(path);
  const nlohmann::json j = {
      {"path", absolute}, {"size", size}, {"mtime_ns", mtime}, {"checksum", checksum}};
  WriteEntry(entry, j.dump() + "\n");
  return checksum;
}

std::optional<audio::MusicFeatures> BuildCache::LoadMusic(const std::string& key) const {
  if (!enabled_) return std::nullopt;
  const std::string entry = Entry("music", key, ".h5");
  if (!fs::is_regular_file(entry)) return std::nullopt;
  try {
    const storage::H5File file = storage::H5File::OpenReadOnly(entry);
    if (file.AttributeString("/", "key") != key) return std::nullopt;
    audio::MusicFeatures f;
    f.fps = file.AttributeDouble("/", "fps");
    f.duration_seconds = file.AttributeDouble("/", "duration_seconds");
    f.tempo_bpm = file.AttributeDouble("/", "tempo_bpm");
    storage::Dims dims;
    f.frames = file.Read<float>("/frames", &dims);
    if (dims.size() != 2 || dims[1] != audio::kMusicFeatureDim) return std::nullopt;
    f.frame_count = static_cast<int>(dims[0]);
    for (std::int32_t b : file.Read<std::int32_t>("/beats")) f.beat_frames.push_back(b);
    return f;
  } catch (const Error&) {
    return std::nullopt;
  }
}

void BuildCache::StoreMusic(const std::string& key, const audio::MusicFeatures& f) const {
  if (!enabled_) return;
  const std::string entry = Entry("music", key, ".h5");
  storage::EnsureParentFolder(entry);
  const std::string temporary = UniqueTemporary(entry);
  {
    storage::H5File file = storage::H5File::Create(temporary);
    file.SetAttribute("/", "key", key);
    file.SetAttribute("/", "fps", f.fps);
    file.SetAttribute("/", "duration_seconds", f.duration_seconds);
    file.SetAttribute("/", "tempo_bpm", f.tempo_bpm);
    file.Write("/frames", f.frames,
               storage::Dims{std::uint64_t(f.frame_count), std::uint64_t(audio::kMusicFeatureDim)});
    const std::vector<std::int32_t> beats(f.beat_frames.begin(), f.beat_frames.end());
    file.Write("/beats", beats);
    file.Close();
  }
  Publish(temporary, entry);
}

std::optional<MotionSummary> BuildCache::LoadMotion(const std::string& key) const {
  if (!enabled_) return std::nullopt;
  const std::string entry = Entry("motion", key, ".json");
  if (!fs::is_regular_file(entry)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(storage::ReadFile(entry));
    if (j.at("key") != key) return std::nullopt;
    return MotionSummary{j.at("frames").get<int>(), j.at("fps").get<double>()};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void BuildCache::StoreMotion(const std::string& key, const MotionSummary& summary) const {
  if (!enabled_) return;
  const nlohmann::json j = {{"key", key}, {"frames", summary.frames}, {"fps", summary.fps}};
  WriteEntry(Entry("motion", key, ".json"), j.dump() + "\n");
}

}  // namespace choreo::indexer
