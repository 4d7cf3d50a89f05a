#include "storage/file_util.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace choreo::storage {
namespace fs = std::filesystem;

std::string ReadFile(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  Require(fs::exists(path, ec), ErrorKind::kNotFound, path + ": no such file");
  Require(!fs::is_directory(path, ec), ErrorKind::kFormat, path + ": is a folder, not a file");
  const std::uint64_t size = fs::file_size(path, ec);
  Require(!ec, ErrorKind::kIo, path + ": cannot read size: " + ec.message());
  Require(size <= max_bytes, ErrorKind::kFormat,
          path + ": file too large (" + std::to_string(size) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  Require(in.good(), ErrorKind::kIo, path + ": cannot open: " + std::strerror(errno));
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  Require(static_cast<std::uint64_t>(in.gcount()) == size, ErrorKind::kIo, path + ": short read");
  return bytes;
}

std::string TemporaryPathFor(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void EnsureParentFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  Require(fs::is_directory(parent), ErrorKind::kIo,
          parent.string() + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
  Require(::access(parent.c_str(), W_OK) == 0, ErrorKind::kIo,
          parent.string() + ": folder is not writable");
}

void CommitFile(const std::string& path) {
  const std::string temporary = TemporaryPathFor(path);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Error(ErrorKind::kIo, path + ": cannot write: " + reason);
  }
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  EnsureParentFolder(path);
  const std::string temporary = TemporaryPathFor(path);
  {
    std::FILE* out = std::fopen(temporary.c_str(), "wb");
    Require(out != nullptr, ErrorKind::kIo, path + ": cannot write: " + std::strerror(errno));
    const bool ok =
        std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size() && std::fflush(out) == 0;
    const bool closed = std::fclose(out) == 0;
    if (!ok || !closed) {
      std::remove(temporary.c_str());
      throw Error(ErrorKind::kIo, path + ": cannot write (disk full?)");
    }
  }
  CommitFile(path);
}

std::string LowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  if (!extension.empty() && extension[0] == '.') extension.erase(0, 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace choreo::storage
