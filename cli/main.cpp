// choreo <command> [options]: see `choreo --help`.
#include <cstdio>
#include <exception>

#include "cli/command.h"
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
  for (const cli::CommandSpec& spec : cli::RegisteredCommands()) {
    CLI::App* command = app.add_subcommand(spec.name, spec.summary);
    spec.setup(command);
  }
  // CLI11 reports a mistyped command as "A subcommand is required"; name it instead.
  const auto commands =
      app.get_subcommands([&](const CLI::App* c) { return argc > 1 && c->check_name(argv[1]); });
  if (argc > 1 && argv[1][0] != '-' && commands.empty()) {
    std::fprintf(stderr, "choreo: unknown command '%s' (see choreo --help)\n", argv[1]);
    return 2;
  }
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
    std::fprintf(stderr, "choreo: %s\n", e.what());
    return e.kind() == ErrorKind::kUsage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "choreo: error: %s\n", e.what());
    return 1;
  }
  return cli::ExitCode();
}
