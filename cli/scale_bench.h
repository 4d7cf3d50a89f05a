// choreo bench --scale (docs/scale.md): `choreo index` and `choreo batch` at 1 and 2 MPI ranks of
// one thread each against one process at -j 2, on a synthetic corpus, in one run; then a model
// from the measured parts that predicts wall time and efficiency at 16, 64 and 256 ranks.
#pragma once

#include <string>

namespace choreo::cli {

struct ScaleBenchOptions {
  std::string workdir;
  bool quick = false;
  int runs = 3;  // each configuration, median reported
  std::string json;
};

void RunScaleBench(const ScaleBenchOptions& options);

}  // namespace choreo::cli
