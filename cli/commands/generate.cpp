// choreo generate DB SONG -o OUT.{bvh,pkl,npz,h5,gltf,glb} [--init-pose FILE[:FRAME]|random]
//   [--paper] [--n-music N] [--lambda L] [--beam B] [--seed S] [--preview OUT.html] and the
//   settings of docs/architecture.md, "Beyond the paper": one dance for one song
//   (docs/search.md).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "cli/generate_options.h"
#include "cli/generation_preview.h"
#include "core/error.h"
#include "search/generator.h"
#include "search/provenance.h"
#include "storage/dance_database.h"
#include "storage/file_util.h"

namespace choreo::cli {
namespace {

struct GenerateOptions {
  std::string song;
  std::string output;
  std::string init_pose;
  std::string preview;
  bool compress = false;
};

void PrintSummary(const std::string& output, const search::Generation& g,
                  const storage::DatabaseIndex& index) {
  const int transitions = [&] {
    int n = 0;
    for (const search::PlacedSegment& p : g.dance.segments) n += p.transition;
    return n;
  }();
  std::string music;
  for (const search::Neighbor& n : g.music) {
    music += (music.empty() ? "" : ", ") + index.music[n.index].id;
  }
  std::printf(
      "%s: %d frames (%.2f s at %g fps), %d beat intervals, %d transitions, from %d "
      "candidates of %s\n",
      output.c_str(), g.dance.motion.FrameCount(), g.dance.motion.DurationSeconds(),
      g.dance.motion.fps, static_cast<int>(g.dance.segments.size()), transitions, g.pool.size(),
      music.c_str());
  std::printf("provenance: %s\n", search::ProvenancePath(output).c_str());
  const search::PhaseTimings& t = g.timings;
  std::printf(
      "time: analysis %.1f ms, retrieval %.1f ms, kernel %.1f ms, dp %.1f ms, synthesis "
      "%.1f ms, writing %.1f ms (total %.1f ms)\n",
      1e3 * t.analysis, 1e3 * t.retrieval, 1e3 * t.kernel, 1e3 * t.dp, 1e3 * t.synthesis,
      1e3 * t.writing, 1e3 * t.Total());
}

void SetupGenerate(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<GenerateOptions>();
  auto settings = AddGenerateSettings(command, /*paper_flag=*/true);
  command->add_option("song", options->song, "Song to dance to (any format libsndfile reads)")
      ->required();
  command
      ->add_option("-o,--output", options->output,
                   "Output motion: .bvh, .pkl, .npz, .h5, .gltf or .glb")
      ->required();
  command->add_option("--init-pose", options->init_pose,
                      "Start from this pose: FILE[:FRAME] (a motion file, frame 0 by default), "
                      "or `random` (a database pose chosen with --seed)");
  command->add_option("--preview", options->preview,
                      "Also write an HTML page that plays the dance with the song (OUT.html)");
  command->add_flag("--compress", options->compress,
                    "Gzip the datasets of .h5 outputs (about 3x smaller, 10x slower to write)");
  command->callback([common, options, settings] {
    CommandScope scope(*common);
    search::GenerateSettings generate = settings->Resolve();
    generate.init_pose = options->init_pose;
    std::vector<NamedPath> inputs = {
        {"SONG", options->song},
        {"--init-pose", search::ParseInitPoseSpec(generate.init_pose).file},
        {"DB", settings->database}};
    CheckOutput(options->output, {"-o", {}, inputs});
    CheckMotionOutput(options->output);
    if (!options->preview.empty()) {
      inputs.push_back({"-o", options->output});
      CheckOutput(options->preview, {"--preview", {"html"}, inputs});
      storage::EnsureParentFolder(options->preview);
    }
    auto index = std::make_shared<const storage::DatabaseIndex>(
        storage::ReadDatabaseIndex(settings->database));
    const search::Generator generator(index, settings->Retriever());
    std::unique_ptr<search::InitialPose> initial;
    if (!options->init_pose.empty()) {
      initial = std::make_unique<search::InitialPose>(
          generator.LoadInitialPose(options->init_pose, generate.seed));
    }
    search::Generation g = generator.GenerateForFile(options->song, generate, initial.get());
    search::WriteGeneration(options->output, options->song, generate, &g, generator,
                            options->compress);
    if (!common->quiet) PrintSummary(options->output, g, *index);
    if (!options->preview.empty()) {
      const storage::PreviewSummary p =
          WriteGenerationPreview(options->preview, options->song, options->output, g);
      if (!common->quiet) {
        std::printf("preview: %s (%.1f MB; open it in a browser)\n", options->preview.c_str(),
                    p.html_bytes / 1e6);
      }
    }
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("generate", "Make a dance for a song from a dance database", 30,
                        SetupGenerate);

}  // namespace choreo::cli
