// choreo <command> [options]: see `choreo --help`.
#include <cstdio>
#include <exception>

#include "cli/command.h"
#include "cli/job.h"
#include "cli/version.h"
#include "core/error.h"

int main(int argc, char** argv) {
  using namespace choreo;
  CLI::App app{
      "choreo: music-driven choreography by retrieval (Lin, Zukerman, Yan).\n"
      "Indexes dance motion capture paired with music, then makes a dance for any song.",
      "choreo"};
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", [] { return cli::VersionText(); }, "Print versions and exit");
  app.footer(
      "Run `choreo <command> --help` for a command's options.\n"
      "Exit codes: 0 success, 1 runtime failure, 2 usage error.");
  bool known_command = argc < 2 || argv[1][0] == '-';
  for (const cli::CommandSpec& spec : cli::RegisteredCommands()) {
    CLI::App* command = app.add_subcommand(spec.name, spec.summary);
    spec.setup(command);
    known_command = known_command || spec.name == argv[1];
  }
  if (!known_command) {  // CLI11 would only say "A subcommand is required"
    std::fprintf(stderr, "choreo: unknown command '%s' (see choreo --help)\n", argv[1]);
    return 2;
  }
  const auto job = cli::JoinJob();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const Error& e) {
    return cli::FailJob(e.what(), e.kind() == ErrorKind::kUsage ? 2 : 1);
  } catch (const std::exception& e) {
    return cli::FailJob(std::string("error: ") + e.what(), 1);
  }
  return cli::ExitCode();
}
