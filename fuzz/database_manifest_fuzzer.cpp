// libFuzzer target: a dance database's manifest.json (storage/dance_database.cpp,
// database_settings.cpp). The folder holds no shards, so a manifest that parses fails at its
// first shard, after every table of the manifest itself has been read.
#include "fuzz/fuzz_support.h"
#include "storage/dance_database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  choreo::fuzz::WriteInput("manifest.json", choreo::fuzz::Bytes(data, size));
  choreo::fuzz::Refusing(
      [] { choreo::storage::ReadDatabaseIndex(choreo::fuzz::ScratchFolder().string()); });
  return 0;
}
