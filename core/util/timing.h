// Timing for benchmarks and the phase figures commands print: wall seconds since a start, and
// the CPU seconds this process has used. Figures only, never part of an output.
#pragma once

#include <chrono>
#include <ctime>

namespace choreo::util {

using Clock = std::chrono::steady_clock;

// Wall seconds from `start` to now.
inline double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// User + system CPU seconds of this process so far (all threads).
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace choreo::util
