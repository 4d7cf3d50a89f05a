// XXH64 from Debian's libxxhash: the same digests as any XXH64, so the checksums manifests
// already hold stay valid.
#include "storage/checksum.h"

#include <xxhash.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace choreo::storage {
std::string ChecksumText(std::uint64_t digest) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(digest));
  return std::string("xxh64:") + text;
}

void Xxh64::FreeState::operator()(XXH64_state_s* state) const {
  XXH64_freeState(state);
}

Xxh64::Xxh64(std::uint64_t seed) : state_(XXH64_createState()) {
  Require(state_ != nullptr, ErrorKind::kInternal, "XXH64: out of memory");
  XXH64_reset(state_.get(), seed);
}

void Xxh64::Update(const void* data, std::size_t size) {
  XXH64_update(state_.get(), data, size);
}

std::uint64_t Xxh64::Digest() const {
  return XXH64_digest(state_.get());
}

std::uint64_t Xxh64Digest(const void* data, std::size_t size, std::uint64_t seed) {
  return XXH64(data, size, seed);
}

std::string FileChecksum(const std::string& path) {
  std::FILE* in = std::fopen(path.c_str(), "rb");
  Require(in != nullptr, errno == ENOENT ? ErrorKind::kNotFound : ErrorKind::kIo,
          path + ": cannot read: " + std::strerror(errno));
  Xxh64 state;
  std::vector<unsigned char> block(std::size_t{1} << 20);
  std::size_t got;
  while ((got = std::fread(block.data(), 1, block.size(), in)) > 0) state.Update(block.data(), got);
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  Require(!failed, ErrorKind::kIo, path + ": read error");
  return ChecksumText(state.Digest());
}

std::string BytesChecksum(const std::string& bytes) {
  return ChecksumText(Xxh64Digest(bytes.data(), bytes.size()));
}

}  // namespace choreo::storage
