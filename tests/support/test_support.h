// Helpers shared by the test suites: where ../shared is, scratch folders, running the binary.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace choreo::testing {

// ../shared beside the repository root, or $CHOREO_SHARED; empty if neither exists.
std::string SharedDir();
// The repository root.
std::string SourceDir();
// A fresh empty folder for one test, under the build tree: build/test-tmp/<suite>.<test>.
std::string ScratchDir();
// The folder that holds every test's scratch folder, for data shared between tests; unlike
// ScratchDir(), it empties nothing.
std::string ScratchRoot();
// Path of the built `choreo` executable.
std::string ChoreoBinary();

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs `choreo args...` and captures its exit code and output.
RunResult RunChoreo(const std::vector<std::string>& args);
// Runs a shell command line (through /bin/sh) and captures its exit code and output.
RunResult RunShell(const std::string& command_line);
// True if `program` is an executable on PATH (or an executable path).
bool ProgramAvailable(const std::string& program);
// True under CI (the environment variable CI is "true"): there a missing tool fails the test.
bool UnderCi();

// Runs a Python script with /usr/bin/python3 (which has numpy and h5py): sys.argv[1:] = args.
RunResult RunPython(const std::string& script, const std::vector<std::string>& args = {});

}  // namespace choreo::testing

// Skips the current test, saying why, when ../shared is not available.
#define CHOREO_REQUIRE_SHARED()                                                       \
  do {                                                                                \
    if (::choreo::testing::SharedDir().empty())                                       \
      GTEST_SKIP() << "../shared not found (set CHOREO_SHARED to the shared folder)"; \
  } while (0)

// Skips the current test with `why` when `available` is false, except under CI (CI=true), where
// it fails: CI must run the tests that drive outside programs (Blender, node, ...).
#define CHOREO_REQUIRE_TOOL(available, why)                                            \
  do {                                                                                 \
    if (!(available)) {                                                                \
      if (::choreo::testing::UnderCi()) FAIL() << (why) << " (required when CI=true)"; \
      GTEST_SKIP() << (why);                                                           \
    }                                                                                  \
  } while (0)
