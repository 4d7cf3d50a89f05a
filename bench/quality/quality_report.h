// The quality suite's result as `choreo bench --quality` prints it (one column per set, one row
// per measure, the database's own figures in the last column) and as JSON (docs/eval.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bench/quality/quality_suite.h"

namespace choreo::bench {

std::string QualityTable(const QualityResult& result);
nlohmann::json QualityJson(const QualityResult& result);

}  // namespace choreo::bench
