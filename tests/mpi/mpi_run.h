// Running `choreo` under mpirun in tests: the launcher (or a clear skip, a failure under CI=true),
// the command line CI needs (root, more ranks than cores, no shared-memory single copy in
// containers), and the comparison of two output folders byte for byte.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/test_support.h"

namespace choreo::testing {

inline bool HaveMpirun() {
  return RunShell("command -v mpirun").exit_code == 0;
}

inline bool UnderCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

#define CHOREO_REQUIRE_MPIRUN()                                                  \
  do {                                                                           \
    if (!::choreo::testing::HaveMpirun()) {                                      \
      if (::choreo::testing::UnderCi()) FAIL() << "mpirun not found (CI=true)";  \
      GTEST_SKIP() << "mpirun not found (install openmpi-bin: setup-debian.sh)"; \
    }                                                                            \
  } while (0)

// "mpirun ... -n R choreo", ready for choreo's arguments.
inline std::string MpirunChoreo(int ranks) {
  return "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 "
         "mpirun --allow-run-as-root --oversubscribe -n " +
         std::to_string(ranks) + " '" + ChoreoBinary() + "'";
}

inline std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Every regular file of `expected` outside hidden folders (.cache, .lock) has an identical twin
// in `actual`, and `actual` has no other such file.
inline void ExpectSameFiles(const std::string& expected, const std::string& actual) {
  namespace fs = std::filesystem;
  const auto listed = [](const std::string& root) {
    std::vector<std::string> names;
    for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
         ++it) {
      const std::string name = it->path().filename().string();
      if (!name.empty() && name[0] == '.') {
        if (it->is_directory()) it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file()) names.push_back(fs::relative(it->path(), root).string());
    }
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> names = listed(expected);
  ASSERT_FALSE(names.empty()) << expected << " is empty";
  EXPECT_EQ(names, listed(actual)) << actual;
  for (const std::string& name : names) {
    EXPECT_TRUE(FileBytes(fs::path(expected) / name) == FileBytes(fs::path(actual) / name))
        << actual << "/" << name << " differs from " << expected << "/" << name;
  }
}

}  // namespace choreo::testing
