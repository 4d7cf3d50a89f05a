#include "tests/support/test_support.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace choreo::testing {
namespace fs = std::filesystem;

std::string SourceDir() {
  return CHOREO_SOURCE_DIR;
}

std::string SharedDir() {
  if (const char* env = std::getenv("CHOREO_SHARED"); env && *env) {
    return fs::is_directory(env) ? std::string(env) : std::string();
  }
  const fs::path shared = fs::path(SourceDir()).parent_path() / "shared";
  return fs::is_directory(shared / "data") ? shared.string() : std::string();
}

std::string ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "scratch";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const fs::path dir = fs::path(CHOREO_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string ScratchRoot() {
  fs::create_directories(CHOREO_TEST_TMP);
  return CHOREO_TEST_TMP;
}

std::string ChoreoBinary() {
  return CHOREO_BINARY_PATH;
}

namespace {

std::string Quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

bool ProgramAvailable(const std::string& program) {
  return RunShell("command -v " + Quote(program)).exit_code == 0;
}

bool UnderCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

RunResult RunShell(const std::string& command_line) {
  static int counter = 0;
  const fs::path dir = fs::path(CHOREO_TEST_TMP) / "run-output";
  fs::create_directories(dir);
  const std::string stem = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const fs::path out_path = dir / (stem + ".out");
  const fs::path err_path = dir / (stem + ".err");
  const std::string full = command_line + " >" + Quote(out_path.string()) + " 2>" +
                           Quote(err_path.string()) + " </dev/null";
  const int status = std::system(full.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = Slurp(out_path);
  result.err = Slurp(err_path);
  fs::remove(out_path);
  fs::remove(err_path);
  return result;
}

RunResult RunChoreo(const std::vector<std::string>& args) {
  std::string command = Quote(ChoreoBinary());
  for (const std::string& arg : args) command += " " + Quote(arg);
  return RunShell(command);
}

RunResult RunPython(const std::string& script, const std::vector<std::string>& args) {
  std::string line = "/usr/bin/python3 -c \"$(cat <<'CHOREO_PY'\n" + script + "\nCHOREO_PY\n)\"";
  for (const std::string& arg : args) line += " " + Quote(arg);
  return RunShell(line);
}

}  // namespace choreo::testing
