// How a `choreo` command plugs in: commands/<name>.cpp defines a Setup function that adds the
// command's options to its CLI11 subcommand and sets its callback, and registers it with
// CHOREO_REGISTER_COMMAND. main.cpp owns parsing, error handling and exit codes:
// 0 success, 1 runtime failure (choreo::Error or a failed item), 2 usage error.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/parallel.h"

namespace choreo::cli {

// Options every command accepts: -j N, -q, -v.
struct CommonOptions {
  int threads = 0;  // 0 = all hardware threads
  bool quiet = false;
  int verbose = 0;
};

// Adds -j/--threads, -q/--quiet and -v/--verbose to `command`.
std::shared_ptr<CommonOptions> AddCommonOptions(CLI::App* command);

// Applies CommonOptions for the life of a command: log level and the TBB thread limit.
class CommandScope {
 public:
  explicit CommandScope(const CommonOptions& options);
  int threads() const { return limit_.threads(); }

 private:
  ThreadLimit limit_;
};

// A command that wants exit code 1 without throwing (e.g. `batch` with a failed song) sets it.
void SetExitCode(int code);
int ExitCode();

using CommandSetup = void (*)(CLI::App* command);

struct CommandSpec {
  std::string name;
  std::string summary;
  int order;  // position in `choreo --help`
  CommandSetup setup;
};

bool RegisterCommand(CommandSpec spec);
std::vector<CommandSpec> RegisteredCommands();  // sorted by order, then name

#define CHOREO_REGISTER_COMMAND(name, summary, order, setup) \
  static const bool choreo_registered_##setup =              \
      ::choreo::cli::RegisterCommand({name, summary, order, setup})

}  // namespace choreo::cli
