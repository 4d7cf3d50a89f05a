// choreo batch DB SONGS... -o OUTDIR [-j N] [--format F]: a dance for every song (files or
// folders of them), with a progress bar, a summary table and OUTDIR/batch-summary.json.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "cli/generate_options.h"
#include "cli/generation_preview.h"
#include "cli/progress_bar.h"
#include "core/communicator.h"
#include "core/error.h"
#include "search/batch.h"
#include "search/distributed_batch.h"
#include "storage/dance_database.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

struct BatchOptions {
  std::vector<std::string> songs;
  std::string output;
  std::string format = "bvh";
  bool force = false;
  bool preview = false;
  bool compress = false;
};

void SetupBatch(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<BatchOptions>();
  auto settings = AddGenerateSettings(command, /*paper_flag=*/true);
  command->add_option("songs", options->songs, "Song files, or folders of them")->required();
  command->add_option("-o,--output", options->output, "Output folder")->required();
  command->add_option("--format", options->format, "Motion format of the outputs")
      ->check(CLI::IsMember(storage::MotionOutputExtensions()))
      ->capture_default_str();
  command->add_flag("--force", options->force, "Generate again songs that are already done");
  command->add_flag("--preview", options->preview,
                    "Also write each dance's HTML preview beside it (OUTDIR/<song>.html)");
  command->add_flag("--compress", options->compress,
                    "Gzip the datasets of .h5 outputs (about 3x smaller, 10x slower to write)");
  command->callback([common, options, settings] {
    CommandScope scope(*common);
    search::BatchSettings batch;
    batch.generate = settings->Resolve();
    batch.skip_finished = !options->force;
    if (options->preview) {
      batch.write_preview = [](const std::string& html, const search::BatchJob& job,
                               const search::Generation& g) {
        WriteGenerationPreview(html, job.song, job.output, g);
      };
    }
    std::vector<NamedPath> inputs = {{"DB", settings->database}};
    for (const std::string& song : options->songs) inputs.push_back({"SONGS", song});
    CheckOutput(options->output, {"-o", {}, inputs});
    batch.compress = options->compress;
    const std::vector<std::string> songs = search::FindSongs(options->songs);
    Require(!songs.empty(), ErrorKind::kInvalidInput, "no songs to dance to");
    const std::vector<search::BatchJob> jobs =
        search::PlanBatch(songs, options->output, options->format);
    storage::EnsureParentFolder(jobs.front().output);
    RankPhase phase("open database");
    auto index = std::make_shared<const storage::DatabaseIndex>(
        storage::ReadDatabaseIndex(settings->database));
    phase.Next("generator");
    const search::Generator generator(index, settings->Retriever());
    phase.Next("songs");
    // Under MPI each rank makes its share of the songs; rank 0 speaks for the job.
    const bool speaks = World().rank() == 0;
    ProgressBar bar(!common->quiet && speaks);
    search::BatchSummary summary =
        search::RunBatch(generator, search::JobsOfThisRank(jobs), batch, bar);
    const bool failed_here = summary.failed > 0;
    phase.Next("gather");
    search::GatherBatchSummary(jobs, &summary);
    phase.Next("summary");
    if (!speaks) {
      if (failed_here) SetExitCode(1);
      return;
    }
    const std::string summary_path = options->output + "/batch-summary.json";
    storage::WriteFileAtomically(
        summary_path, search::BatchSummaryJson(summary, generator, batch).dump(2) + "\n");
    if (!common->quiet) {
      std::printf("%-40s %-10s %8s %9s %9s %9s %9s %9s\n", "song", "status", "frames", "analysis",
                  "retrieval", "kernel", "dp", "synthesis");
      for (const search::SongOutcome& s : summary.songs) {
        const search::PhaseTimings& t = s.timings;
        std::printf("%-40s %-10s %8d %7.1fms %7.1fms %7.1fms %7.1fms %7.1fms\n",
                    s.song.substr(s.song.size() > 40 ? s.song.size() - 40 : 0).c_str(),
                    search::ToString(s.status), s.frames, 1e3 * t.analysis, 1e3 * t.retrieval,
                    1e3 * t.kernel, 1e3 * t.dp, 1e3 * t.synthesis);
      }
      std::printf(
          "%d generated, %d skipped (already done), %d failed in %.2f s (%.2f songs/s); "
          "summary: %s\n",
          summary.generated, summary.skipped, summary.failed, summary.wall_seconds,
          summary.SongsPerSecond(), summary_path.c_str());
    }
    for (const search::SongOutcome& s : summary.songs) {
      if (s.status == search::SongOutcome::Status::kFailed) {
        std::fprintf(stderr, "choreo batch: %s failed: %s\n", s.song.c_str(), s.error.c_str());
      }
    }
    if (summary.failed > 0) SetExitCode(1);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("batch", "Make a dance for every song of a list or folder", 31, SetupBatch);

}  // namespace choreo::cli
