// choreo demo [-o WORKDIR] [--song FILE]: the whole pipeline on a small synthetic corpus, as far
// as this build has it. The demo is a list of steps; a step that has not landed yet stops the
// demo and says so. To extend it, fill in the step's `run` (see kSteps below).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/progress_bar.h"
#include "core/error.h"
#include "indexer/synthetic_corpus.h"

namespace choreo::cli {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string workdir = "choreo-demo";
  std::string song;  // empty: the corpus's first test song
};

// What the steps share: where things are, and what the user should look at afterwards.
struct DemoContext {
  fs::path workdir;
  fs::path corpus;  // workdir/corpus
  std::string song;
  ProgressSink* progress = nullptr;
  std::vector<std::string> outputs;  // "what: path" lines printed at the end
};

// Step 1: a small synthetic corpus, one song per style and then some.
void SynthStep(DemoContext& c) {
  indexer::SyntheticCorpusSettings settings;
  settings.plan.songs = 20;
  settings.plan.dances_per_song = 3;
  settings.plan.seconds = 15.0;
  settings.plan.seed = 1;
  const indexer::SyntheticCorpusSummary s =
      indexer::WriteSyntheticCorpus(c.corpus.string(), settings, *c.progress);
  std::printf("      %d songs, %d dances (%.1f min of motion) in %s\n", s.songs, s.dances,
              s.dance_seconds / 60.0, c.corpus.string().c_str());
  c.outputs.push_back("synthetic corpus: " + c.corpus.string() + " (see synth.json)");
  if (c.song.empty()) {
    // The first song of the test split: music the database will not have seen paired with dance.
    const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(c.corpus / "synth.json"));
    for (const auto& m : manifest["music"]) {
      if (m["split"] == "test") {
        c.song = (c.corpus / m["file"].get<std::string>()).string();
        break;
      }
    }
  }
  c.outputs.push_back("song to dance to: " + c.song);
}

struct DemoStep {
  const char* name;
  void (*run)(DemoContext&);  // nullptr: not in this build yet
  const char* pending;        // what is missing, said when the demo stops here
};

// The pipeline. When the indexer lands, `index` builds WORKDIR/db from the corpus; when search
// lands, `generate` makes WORKDIR/dance.* for the song and says where they are.
const DemoStep kSteps[] = {
    {"synth", SynthStep, nullptr},
    {"index", nullptr, "the indexer (`choreo index`) is not in this build yet"},
    {"generate", nullptr, "generation (`choreo generate`) is not in this build yet"},
};

void SetupDemo(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<DemoOptions>();
  command->add_option("-o,--output", options->workdir, "Work folder")->capture_default_str();
  command->add_option("--song", options->song,
                      "Song to make a dance for (default: a test song of the synthetic corpus)");
  command->callback([common, options] {
    CommandScope scope(*common);
    ProgressBar bar(!common->quiet);
    DemoContext context;
    context.workdir = options->workdir;
    context.corpus = context.workdir / "corpus";
    context.progress = &bar;
    if (!options->song.empty()) {
      Require(fs::is_regular_file(options->song), ErrorKind::kNotFound,
              options->song + ": no such song file");
      context.song = options->song;
    }
    std::printf("choreo demo: work folder %s\n", context.workdir.string().c_str());
    const int count = static_cast<int>(std::size(kSteps));
    for (int i = 0; i < count; ++i) {
      const DemoStep& step = kSteps[i];
      if (step.run == nullptr) {
        std::printf("[%d/%d] %s: stopping here: %s.\n", i + 1, count, step.name, step.pending);
        break;
      }
      const auto start = std::chrono::steady_clock::now();
      std::printf("[%d/%d] %s\n", i + 1, count, step.name);
      std::fflush(stdout);
      step.run(context);
      std::printf("      done in %.1f s\n",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::printf("outputs:\n");
    for (const std::string& line : context.outputs) std::printf("  %s\n", line.c_str());
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("demo", "Run the whole pipeline on a small synthetic corpus", 0, SetupDemo);

}  // namespace choreo::cli
