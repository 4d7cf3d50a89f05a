// choreo <command> [options]: see `choreo --help`.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "cli/command.h"
#include "cli/job.h"
#include "cli/version.h"
#include "core/error.h"

namespace {

// On this kind of virtual machine a page fault costs tens of microseconds, and a command touches
// thousands of fresh 4 kB pages (audio, spectra, CQT blocks): most of a short `choreo analyze`.
// So the main heap is grown once by 64 MB of address space marked for transparent huge pages
// (one fault per 2 MB, where the kernel allows it), big buffers come from it instead of fresh
// mmaps, and freed memory stays for the next buffer. Untouched address space costs nothing.
void GrowHeapOnHugePages() {
  constexpr std::size_t kHeap = std::size_t{64} << 20;
  constexpr std::size_t kFirstBlock = std::size_t{16} << 20;  // more than the heap has spare
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: buffers up to 32 MB from the heap
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kHeap - kFirstBlock));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* volatile first_block = std::malloc(kFirstBlock);  // grows the heap by kHeap
  std::free(first_block);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default
  const std::uintptr_t first = (before + kHugePage - 1) & ~(kHugePage - 1);
  if (after > first) madvise(reinterpret_cast<void*>(first), after - first, MADV_HUGEPAGE);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace choreo;
  GrowHeapOnHugePages();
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
