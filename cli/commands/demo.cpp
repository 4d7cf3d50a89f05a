// choreo demo [-o WORKDIR] [--song FILE] [--preview OUT.html]: the whole pipeline on a small
// synthetic corpus: synth -> index -> generate (a dance, its provenance, an HTML preview and a
// contact sheet). The demo is a list of steps (kSteps below); each prints what it made.
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/generation_preview.h"
#include "cli/progress_bar.h"
#include "core/error.h"
#include "indexer/index_builder.h"
#include "preview/contact_sheet.h"
#include "search/generator.h"
#include "search/provenance.h"
#include "storage/dance_database.h"
#include "synth/corpus_writer.h"

namespace choreo::cli {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string workdir = "choreo-demo";
  std::string song;     // empty: the corpus's first test song
  std::string preview;  // empty: WORKDIR/preview.html
};

// What the steps share: where things are, and what the user should look at afterwards.
struct DemoContext {
  fs::path workdir;
  fs::path corpus;    // workdir/corpus
  fs::path database;  // workdir/db
  std::string song;
  fs::path preview;  // the HTML page of the dance
  ProgressSink* progress = nullptr;
  bool quiet = false;                // -q: errors only
  std::vector<std::string> outputs;  // "what: path" lines printed at the end
};

// What the demo tells the user on stdout; -q silences it (errors still reach stderr).
__attribute__((format(printf, 2, 3))) void Say(const DemoContext& c, const char* format, ...) {
  if (c.quiet) return;
  std::va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
}

// Step 1: a small synthetic corpus, one song per style and then some.
void SynthStep(DemoContext& c) {
  synth::SyntheticCorpusSettings settings;
  settings.plan.songs = 20;
  settings.plan.dances_per_song = 3;
  settings.plan.seconds = 12.0;
  settings.plan.seed = 1;
  const synth::SyntheticCorpusSummary s =
      synth::WriteSyntheticCorpus(c.corpus.string(), settings, *c.progress);
  Say(c, "      %d songs, %d dances (%.1f min of motion) in %s\n", s.songs, s.dances,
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

// Step 2: a dance database of the corpus's training split, so the test song is new to it.
void IndexStep(DemoContext& c) {
  indexer::IndexSettings settings;
  settings.corpus.corpus = c.corpus.string();
  settings.corpus.split = "train";
  settings.output = c.database.string();
  settings.aist_tempo_hints = true;  // the synthetic music ids carry AIST++'s tempo rule
  const indexer::IndexSummary s = indexer::BuildDatabase(settings, *c.progress);
  Say(c, "      %d dances to %d songs, %d beat segments, in %s\n", s.tracks, s.music, s.segments,
      c.database.string().c_str());
  c.outputs.push_back("dance database: " + c.database.string());
}

// Step 3: the dance for the song, as `choreo generate DB SONG -o WORKDIR/dance.bvh --preview`
// would make it, plus the dance as a contact sheet.
void GenerateStep(DemoContext& c) {
  auto index = std::make_shared<const storage::DatabaseIndex>(
      storage::ReadDatabaseIndex(c.database.string()));
  const search::Generator generator(index);
  search::GenerateSettings settings;
  search::Generation g = generator.GenerateForFile(c.song, settings);
  const std::string dance = (c.workdir / "dance.bvh").string();
  search::WriteGeneration(dance, c.song, settings, &g, generator);
  const search::PhaseTimings& t = g.timings;
  Say(c, "      %.1f s of dance, %d beat intervals, from the dances to %s, in %.0f ms\n",
      g.dance.motion.DurationSeconds(), static_cast<int>(g.dance.segments.size()),
      g.music.empty() ? "?" : index->music[g.music.front().index].id.c_str(), 1e3 * t.Total());
  c.outputs.push_back("dance (BVH, opens in Blender): " + dance);
  c.outputs.push_back("where each beat's dance comes from: " + search::ProvenancePath(dance));
  const storage::PreviewSummary p = WriteGenerationPreview(c.preview.string(), c.song, dance, g);
  Say(c, "      preview page: %.1f MB\n", p.html_bytes / 1e6);
  const std::string sheet = (c.workdir / "dance.png").string();
  storage::ContactSheetOptions sheet_options;
  sheet_options.title = fs::path(c.song).filename().string();
  storage::WriteContactSheet(sheet, g.dance.motion, sheet_options, dance);
  c.outputs.push_back("contact sheet: " + sheet);
  c.outputs.push_back("open in a browser to watch the dance with its song: " + c.preview.string());
}

struct DemoStep {
  const char* name;
  void (*run)(DemoContext&);
};

const DemoStep kSteps[] = {
    {"synth", SynthStep},
    {"index", IndexStep},
    {"generate", GenerateStep},
};

void SetupDemo(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<DemoOptions>();
  command->add_option("-o,--output", options->workdir, "Work folder")->capture_default_str();
  command->add_option("--song", options->song,
                      "Song to make a dance for (default: a test song of the synthetic corpus)");
  command->add_option("--preview", options->preview,
                      "HTML page of the dance (default: WORKDIR/preview.html)");
  command->callback([common, options] {
    CommandScope scope(*common);
    ProgressBar bar(!common->quiet);
    DemoContext context;
    context.workdir = options->workdir;
    context.corpus = context.workdir / "corpus";
    context.database = context.workdir / "db";
    context.preview =
        options->preview.empty() ? context.workdir / "preview.html" : fs::path(options->preview);
    context.progress = &bar;
    context.quiet = common->quiet;
    if (!options->song.empty()) {
      Require(fs::is_regular_file(options->song), ErrorKind::kNotFound,
              options->song + ": no such song file");
      context.song = options->song;
    }
    Say(context, "choreo demo: work folder %s\n", context.workdir.string().c_str());
    const int count = static_cast<int>(std::size(kSteps));
    for (int i = 0; i < count; ++i) {
      const DemoStep& step = kSteps[i];
      const auto start = std::chrono::steady_clock::now();
      Say(context, "[%d/%d] %s\n", i + 1, count, step.name);
      std::fflush(stdout);
      step.run(context);
      Say(context, "      done in %.1f s\n",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    storage::ReleaseContactSheetCaches();  // nothing draws after the last step
    Say(context, "outputs:\n");
    for (const std::string& line : context.outputs) Say(context, "  %s\n", line.c_str());
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("demo", "Run the whole pipeline on a small synthetic corpus", 0, SetupDemo);

}  // namespace choreo::cli
