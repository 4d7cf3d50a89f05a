#include "core/parallel.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

namespace choreo {

int HardwareThreads() {
  return tbb::info::default_concurrency();
}

struct ThreadLimit::Impl {
  explicit Impl(int threads)
      : control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads)) {}
  tbb::global_control control;
};

ThreadLimit::ThreadLimit(int threads) : threads_(threads > 0 ? threads : HardwareThreads()) {
  impl_ = std::make_unique<Impl>(threads_);
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace choreo
