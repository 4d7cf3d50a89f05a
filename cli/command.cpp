#include "cli/command.h"

#include <algorithm>

#include "core/communicator.h"
#include "core/log.h"

namespace choreo::cli {
namespace {

std::vector<CommandSpec>& Registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

int g_exit_code = 0;

}  // namespace

std::shared_ptr<CommonOptions> AddCommonOptions(CLI::App* command) {
  auto options = std::make_shared<CommonOptions>();
  command->add_option("-j,--threads", options->threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("-q,--quiet", options->quiet, "Print errors only");
  command->add_flag("-v,--verbose", options->verbose, "Print more (repeat for debug output)");
  return options;
}

CommandScope::CommandScope(const CommonOptions& options) : limit_(options.threads) {
  // One voice per MPI job: ranks other than 0 print errors only.
  if (options.quiet || World().rank() != 0) {
    log::SetLevel(log::Level::kQuiet);
  } else if (options.verbose > 1) {
    log::SetLevel(log::Level::kDebug);
  } else {
    log::SetLevel(log::Level::kInfo);
  }
}

void SetExitCode(int code) {
  g_exit_code = std::max(g_exit_code, code);
}
int ExitCode() {
  return g_exit_code;
}

bool RegisterCommand(CommandSpec spec) {
  Registry().push_back(std::move(spec));
  return true;
}

std::vector<CommandSpec> RegisteredCommands() {
  std::vector<CommandSpec> commands = Registry();
  std::sort(commands.begin(), commands.end(), [](const CommandSpec& a, const CommandSpec& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return commands;
}

}  // namespace choreo::cli
