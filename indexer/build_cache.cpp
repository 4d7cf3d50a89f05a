#include "indexer/build_cache.h"

#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/log.h"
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

// JSON entries carry the checksum of the rest of their text, so a damaged one is recognised.
std::string JsonChecksum(nlohmann::json j) {
  j.erase("checksum");
  return storage::BytesChecksum(j.dump());
}

// The entry if it exists, parses and its checksum holds; nothing otherwise (recompute it).
std::optional<nlohmann::json> ReadJsonEntry(const std::string& entry) {
  std::error_code ec;
  if (!fs::is_regular_file(entry, ec)) return std::nullopt;
  try {
    nlohmann::json j = nlohmann::json::parse(storage::ReadFile(entry, 1 << 20));
    if (j.is_object() && !j.contains("checksum")) return std::nullopt;  // an older choreo's
    if (j.is_object() && j.value("checksum", "") == JsonChecksum(j)) return j;
  } catch (const std::exception&) {
  }
  log::Info(entry + ": damaged cache entry, recomputed");
  return std::nullopt;
}

// Music entries: the checksum of everything LoadMusic returns, kept as an attribute.
std::string MusicChecksum(const std::string& key, const audio::MusicFeatures& f) {
  storage::Xxh64 hash;
  hash.Update(key.data(), key.size());
  for (double value : {f.fps, f.duration_seconds, f.tempo_bpm}) hash.Update(&value, sizeof value);
  hash.Update(f.frames.data(), f.frames.size() * sizeof(float));
  hash.Update(f.beat_frames.data(), f.beat_frames.size() * sizeof(f.beat_frames[0]));
  return storage::ChecksumText(hash.Digest());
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
  if (const auto j = ReadJsonEntry(entry)) {
    if (j->value("path", "") == absolute && j->value("size", -1) == size &&
        j->value("mtime_ns", -1) == mtime && j->contains("file_checksum")) {
      return j->at("file_checksum").get<std::string>();
    }
  }
  const std::string checksum = storage::FileChecksum(path);
  WriteJsonEntry(
      entry,
      {{"path", absolute}, {"size", size}, {"mtime_ns", mtime}, {"file_checksum", checksum}});
  return checksum;
}

std::optional<audio::MusicFeatures> BuildCache::LoadMusic(const std::string& key) const {
  if (!enabled_) return std::nullopt;
  const std::string entry = Entry("music", key, ".h5");
  std::error_code ec;
  if (!fs::is_regular_file(entry, ec)) return std::nullopt;
  try {
    const storage::H5File file = storage::H5File::OpenReadOnly(entry);
    if (file.AttributeString("/", "key") != key) return std::nullopt;
    if (!file.HasAttribute("/", "checksum")) return std::nullopt;  // an older choreo's entry
    audio::MusicFeatures f;
    f.fps = file.AttributeDouble("/", "fps");
    f.duration_seconds = file.AttributeDouble("/", "duration_seconds");
    f.tempo_bpm = file.AttributeDouble("/", "tempo_bpm");
    storage::Dims dims;
    f.frames = file.Read<float>("/frames", &dims);
    if (dims.size() != 2 || dims[1] != audio::kMusicFeatureDim) return std::nullopt;
    f.frame_count = static_cast<int>(dims[0]);
    for (std::int32_t b : file.Read<std::int32_t>("/beats")) f.beat_frames.push_back(b);
    if (file.AttributeString("/", "checksum") == MusicChecksum(key, f)) return f;
  } catch (const Error&) {
  }
  log::Info(entry + ": damaged cache entry, recomputed");
  return std::nullopt;
}

void BuildCache::StoreMusic(const std::string& key, const audio::MusicFeatures& f) const {
  if (!enabled_ || !writable_) return;
  const std::string entry = Entry("music", key, ".h5");
  try {
    storage::EnsureParentFolder(entry);
    storage::TemporaryFile temporary(entry, storage::TemporaryFile::Open::kNameOnly);
    storage::H5File file = storage::H5File::Create(temporary.path(), entry);
    file.SetAttribute("/", "key", key);
    file.SetAttribute("/", "checksum", MusicChecksum(key, f));
    file.SetAttribute("/", "fps", f.fps);
    file.SetAttribute("/", "duration_seconds", f.duration_seconds);
    file.SetAttribute("/", "tempo_bpm", f.tempo_bpm);
    file.Write("/frames", f.frames,
               storage::Dims{std::uint64_t(f.frame_count), std::uint64_t(audio::kMusicFeatureDim)});
    const std::vector<std::int32_t> beats(f.beat_frames.begin(), f.beat_frames.end());
    file.Write("/beats", beats);
    file.Close();
    temporary.Commit();
  } catch (const Error& e) {
    StopWriting(e);
  }
}

std::optional<MotionSummary> BuildCache::LoadMotion(const std::string& key) const {
  if (!enabled_) return std::nullopt;
  const auto j = ReadJsonEntry(Entry("motion", key, ".json"));
  if (!j || j->value("key", "") != key) return std::nullopt;
  try {
    return MotionSummary{j->at("frames").get<int>(), j->at("fps").get<double>()};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void BuildCache::StoreMotion(const std::string& key, const MotionSummary& summary) const {
  if (!enabled_) return;
  WriteJsonEntry(Entry("motion", key, ".json"),
                 {{"key", key}, {"frames", summary.frames}, {"fps", summary.fps}});
}

void BuildCache::WriteJsonEntry(const std::string& entry, nlohmann::json j) const {
  if (!writable_) return;
  j["checksum"] = JsonChecksum(j);
  try {
    storage::WriteFileAtomically(entry, j.dump() + "\n");
  } catch (const Error& e) {
    StopWriting(e);
  }
}

void BuildCache::StopWriting(const Error& e) const {
  if (writable_.exchange(false)) {
    log::Warn(folder_ + ": cannot write the build cache, building without it (" + e.what() + ")");
  }
}

}  // namespace choreo::indexer
