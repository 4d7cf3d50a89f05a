// File checksums for the dance database: XXH64 (Yann Collet's xxHash, 64-bit variant, written
// here from its specification), fast enough to verify every shard each time a database opens.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace choreo::storage {

// Streaming XXH64: Update() any number of times, then Digest().
class Xxh64 {
 public:
  explicit Xxh64(std::uint64_t seed = 0);
  void Update(const void* data, std::size_t size);
  std::uint64_t Digest() const;

 private:
  std::uint64_t seed_;
  std::uint64_t v_[4];
  std::uint64_t total_ = 0;
  unsigned char buffer_[32];
  std::size_t buffered_ = 0;
};

std::uint64_t Xxh64Digest(const void* data, std::size_t size, std::uint64_t seed = 0);

// "xxh64:<16 hex digits>" of a file's bytes, read in 1 MiB blocks. Throws Error naming the file.
std::string FileChecksum(const std::string& path);
// The same form for bytes in memory.
std::string BytesChecksum(const std::string& bytes);

}  // namespace choreo::storage
