// Thread control. TBB is the one threading runtime (docs/architecture.md, "Threads"): `-j N`
// becomes a ThreadLimit for the whole process. Results never depend on the thread count: parallel
// code partitions work deterministically and reduces in a fixed order.
#pragma once

#include <memory>

namespace choreo {

// The number of hardware threads.
int HardwareThreads();

// Limits TBB to `threads` worker threads while alive (0 = all hardware threads).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;
  int threads() const { return threads_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int threads_;
};

}  // namespace choreo
