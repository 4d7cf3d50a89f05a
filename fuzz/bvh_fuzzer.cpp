// libFuzzer target: BVH motion files (storage/bvh.cpp).
#include "fuzz/fuzz_support.h"
#include "storage/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  choreo::fuzz::Refusing(
      [&] { choreo::storage::ParseBvh(choreo::fuzz::Bytes(data, size), "fuzz.bvh"); });
  return 0;
}
