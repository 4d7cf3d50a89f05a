// Where the benchmarks find the shared data (real songs and motions, librosa's reference timings):
// $CHOREO_SHARED when it is set, else ../shared beside the source tree, as CI lays it out. In the
// benchmarks' library because `choreo bench` and every bench_* program use it.
#pragma once

#include <string>

namespace choreo::bench {

std::string SharedFolder();

}  // namespace choreo::bench
