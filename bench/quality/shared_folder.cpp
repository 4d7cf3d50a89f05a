#include "bench/quality/shared_folder.h"

#include <cstdlib>
#include <filesystem>

namespace choreo::bench {

std::string SharedFolder() {
  if (const char* env = std::getenv("CHOREO_SHARED"); env && *env) return env;
  return (std::filesystem::path(CHOREO_SOURCE_DIR).parent_path() / "shared").string();
}

}  // namespace choreo::bench
