// What every fuzz target shares: the bytes as a file (for readers that take a path) and the rule
// that a reader may refuse its input only with choreo::Error. Any other exception escapes
// LLVMFuzzerTestOneInput, aborts, and libFuzzer reports it as a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"

namespace choreo::fuzz {

inline std::string_view Bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The folder for input files: $CHOREO_FUZZ_SCRATCH (scripts/fuzz.sh makes one per run in /dev/shm
// and removes it; libFuzzer's timed exit runs no atexit handlers), else a folder of this process.
inline const std::filesystem::path& ScratchFolder() {
  static const std::filesystem::path folder = [] {
    const char* given = std::getenv("CHOREO_FUZZ_SCRATCH");
    std::filesystem::path f = given != nullptr && *given != '\0'
                                  ? std::filesystem::path(given)
                                  : std::filesystem::temp_directory_path() /
                                        ("choreo-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

// Writes the input to ScratchFolder()/name and returns its path.
inline std::string WriteInput(const std::string& name, std::string_view bytes) {
  const std::string path = (ScratchFolder() / name).string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size())
    std::abort();
  std::fclose(file);
  return path;
}

// Runs `read`; a choreo::Error is the reader refusing bad input, which is fine.
template <typename Read>
void Refusing(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

}  // namespace choreo::fuzz
