// libFuzzer target: AIST++ SMPL pickles (storage/smpl_pickle_reader.cpp, numpy_pickle.cpp).
#include "fuzz/fuzz_support.h"
#include "storage/smpl_pickle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(choreo::fuzz::Bytes(data, size));
  choreo::fuzz::Refusing([&] {
    const choreo::storage::SmplPickle pickle = choreo::storage::ParseSmplPickle(bytes, "fuzz.pkl");
    choreo::storage::MotionFromSmpl(pickle);
  });
  return 0;
}
