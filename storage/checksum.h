// File checksums for the dance database: XXH64 (Yann Collet's xxHash, 64-bit variant, from
// Debian's libxxhash), fast enough to verify every shard each time a database opens.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

struct XXH64_state_s;  // xxhash.h's streaming state

namespace choreo::storage {

// Streaming XXH64: Update() any number of times, then Digest().
class Xxh64 {
 public:
  explicit Xxh64(std::uint64_t seed = 0);
  void Update(const void* data, std::size_t size);
  std::uint64_t Digest() const;

 private:
  struct FreeState {
    void operator()(XXH64_state_s* state) const;
  };
  std::unique_ptr<XXH64_state_s, FreeState> state_;
};

std::uint64_t Xxh64Digest(const void* data, std::size_t size, std::uint64_t seed = 0);

// "xxh64:<16 hex digits>" of a file's bytes, read in 1 MiB blocks. Throws Error naming the file.
std::string FileChecksum(const std::string& path);
// The same form for bytes in memory.
std::string BytesChecksum(const std::string& bytes);
// The same form for a digest computed with Xxh64.
std::string ChecksumText(std::uint64_t digest);

}  // namespace choreo::storage
