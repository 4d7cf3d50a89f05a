// libFuzzer target: the CSV corpus manifest of `choreo index --manifest` (indexer/corpus.cpp).
// The lines name files relative to the scratch folder, which holds none: every line is a
// problem or an error, as for a user's manifest of missing files.
#include "fuzz/fuzz_support.h"
#include "indexer/corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      choreo::fuzz::WriteInput("manifest.csv", choreo::fuzz::Bytes(data, size));
  choreo::fuzz::Refusing([&] {
    choreo::indexer::CorpusOptions options;
    options.manifest = path;
    choreo::indexer::DiscoverCorpus(options);
  });
  return 0;
}
