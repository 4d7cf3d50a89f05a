#include "indexer/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "storage/database_schema.h"

namespace choreo::indexer {
namespace fs = std::filesystem;

namespace {

constexpr const char* kLockFile = ".lock";
constexpr const char* kCacheFolder = ".cache";

// "shard-" then five or more digits then ".h5".
bool IsShardName(const std::string& name) {
  const std::string prefix = "shard-", suffix = ".h5";
  if (name.size() < prefix.size() + 5 + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  return std::all_of(name.begin() + prefix.size(), name.end() - suffix.size(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

bool IsTemporaryName(const std::string& name) {
  return name.find(".tmp-") != std::string::npos;
}

// A folder is ours if it is empty or holds what a build writes.
bool LooksLikeDatabase(const fs::path& folder) {
  bool empty = true;
  for (const auto& entry : fs::directory_iterator(folder)) {
    empty = false;
    const std::string name = entry.path().filename().string();
    if (name == storage::schema::kManifestFile || name == kCacheFolder || name == kLockFile ||
        IsShardName(name)) {
      return true;
    }
  }
  return empty;
}

}  // namespace

OutputFolder::OutputFolder(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  Require(!fs::exists(path_, ec) || fs::is_directory(path_, ec), ErrorKind::kInvalidInput,
          path_ + ": exists and is not a folder");
  fs::create_directories(path_, ec);
  Require(fs::is_directory(path_), ErrorKind::kIo,
          path_ + ": cannot create the database folder" + (ec ? ": " + ec.message() : ""));
  Require(LooksLikeDatabase(path_), ErrorKind::kInvalidInput,
          path_ +
              ": exists and is not a choreo database (nothing was written); choose a new or "
              "empty folder");
  const std::string lock = (fs::path(path_) / kLockFile).string();
  lock_fd_ = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  Require(lock_fd_ >= 0, ErrorKind::kIo, lock + ": cannot create the build lock");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw Error(ErrorKind::kIo, path_ + ": another `choreo index` is building this database");
  }
  // Holding the lock, no other build is running: every temporary is a leftover.
  for (const auto& entry : fs::recursive_directory_iterator(path_)) {
    if (entry.is_regular_file() && IsTemporaryName(entry.path().filename().string())) {
      fs::remove(entry.path(), ec);
    }
  }
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) {
    ::flock(lock_fd_, LOCK_UN);
    ::close(lock_fd_);
  }
}

std::string OutputFolder::CacheFolderOf(const std::string& database_folder) {
  return (fs::path(database_folder) / kCacheFolder).string();
}

void OutputFolder::RemoveManifest() const {
  std::error_code ec;
  fs::remove(fs::path(path_) / storage::schema::kManifestFile, ec);
  Require(!ec, ErrorKind::kIo, path_ + ": cannot replace the old manifest: " + ec.message());
}

void OutputFolder::RemoveShardsFrom(int count) const {
  for (const auto& entry : fs::directory_iterator(path_)) {
    const std::string name = entry.path().filename().string();
    if (IsShardName(name) && std::stoi(name.substr(6)) >= count) {
      std::error_code ec;
      fs::remove(entry.path(), ec);
    }
  }
}

}  // namespace choreo::indexer
