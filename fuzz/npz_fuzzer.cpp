// libFuzzer target: NPZ archives (storage/npz.cpp, numpy_array.cpp), then the SMPL reading of
// their members.
#include "fuzz/fuzz_support.h"
#include "storage/npz.h"
#include "storage/smpl_pickle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  choreo::fuzz::Refusing([&] {
    const choreo::storage::NumpyDict dict =
        choreo::storage::ParseNpz(choreo::fuzz::Bytes(data, size), "fuzz.npz");
    choreo::storage::MotionFromSmpl(choreo::storage::SmplFromNumpy(dict, "fuzz.npz"));
  });
  return 0;
}
